//! `hcrg map --direction both`, `--colour coexistence` and `--curves` by running the binary,
//! over the Fig. 4 jump region (Ω 0.88–1.02 × ζ_m 0.04–0.08 at the paper's other values):
//! each way of a both-ways map is the one-way map bit for bit, its shards merge into it, two
//! attractors coexist exactly inside the fold interval `hcrg branch` finds, and the curves
//! drawn are `hcrg curve`'s.

use std::path::{Path, PathBuf};

use hcrg::analysis::curve::CurveKind;
use hcrg::analysis::engineering::IsoOptions;
use hcrg::analysis::map::{self, coexists, Axis, KindCurves, MapSpec, Shard};
use hcrg::analysis::sweep::{Direction, SweepParam};
use hcrg::analysis::Window;
use hcrg::gear::GearPairGeometry;
use hcrg::map_csv::{self, MapPair, MapSettings};
use hcrg::model::{Controls, GearPairParams};

#[path = "support/cli.rs"]
mod cli;
use cli::{data_lines, hcrg, refusal, tmp};

/// The 6 × 3 hysteresis map's axes: Ω over the jump region, ζ_m up towards the cusp.
const AXES: &[&str] = &[
    "map", "--x", "omega", "--x-from", "0.88", "--x-to", "1.02", "--nx", "6", "--y", "zeta",
    "--y-from", "0.04", "--y-to", "0.08", "--ny", "3",
];

/// A short window for the tests that only compare files.
const SHORT: &[&str] = &["--transient", "40", "--periods", "12", "--steps", "64"];

fn path(name: &str) -> PathBuf {
    tmp(name)
}

fn run(extra: &[&str]) -> std::process::Output {
    let args: Vec<&str> = AXES.iter().chain(extra).copied().collect();
    hcrg(&args)
}

fn ok(o: &std::process::Output) {
    assert!(
        o.status.success(),
        "hcrg failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap()
}

/// The map of `AXES` at the default window, `direction` given (the CLI's defaults are Fig. 4's).
fn map_file(direction: &str, extra: &[&str]) -> String {
    let f = path(&format!("{direction}-{}.csv", extra.join("_")));
    let mut args = vec!["--direction", direction, "--csv", f.to_str().unwrap()];
    args.extend(extra);
    ok(&run(&args));
    read(&f)
}

fn spec() -> MapSpec {
    MapSpec {
        x: Axis {
            param: SweepParam::Omega,
            from: 0.88,
            to: 1.02,
            count: 6,
        },
        y: Axis {
            param: SweepParam::Zeta,
            from: 0.04,
            to: 0.08,
            count: 3,
        },
        direction: Direction::Up,
    }
}

/// A both-ways file's data lines of one way, the way's column stripped.
fn way_lines(text: &str, way: &str) -> Vec<String> {
    data_lines(text)
        .iter()
        .skip(1)
        .filter_map(|l| l.strip_prefix(&format!("{way},")).map(str::to_string))
        .collect()
}

/// Each way of `--direction both` is the `--direction up` (or `down`) map bit for bit (its
/// lines after the way column, in the same order), the settings differ only in the
/// `# direction: both` line, the header starts with `direction`, every row is its up pixels
/// then its down pixels, and the file is the library's `solve_rows_both` written by
/// `map_csv::write_both`.
#[test]
fn both_ways_rows_equal_the_up_and_down_maps_bit_for_bit() {
    let both = map_file("both", &[]);
    let up = map_file("up", &[]);
    let down = map_file("down", &[]);
    assert_eq!(way_lines(&both, "up"), data_lines(&up)[1..].to_vec());
    assert_eq!(way_lines(&both, "down"), data_lines(&down)[1..].to_vec());
    assert_eq!(
        data_lines(&both)[0],
        format!("direction,{}", map_csv::HEADER)
    );
    let settings = |t: &str| -> Vec<String> {
        t.lines()
            .filter(|l| l.starts_with('#'))
            .map(str::to_string)
            .collect()
    };
    let (sb, su) = (settings(&both), settings(&up));
    assert!(sb.contains(&"# direction: both".to_string()), "{sb:?}");
    assert!(su.contains(&"# direction: up".to_string()), "{su:?}");
    let differ: Vec<_> = sb.iter().zip(&su).filter(|(a, b)| a != b).collect();
    assert_eq!(differ.len(), 1, "{differ:?}");
    let ways: Vec<&str> = data_lines(&both)[1..]
        .iter()
        .map(|l| l.split(',').next().unwrap().to_string())
        .collect::<Vec<_>>()
        .iter()
        .map(|w| if w == "up" { "u" } else { "d" })
        .collect();
    assert_eq!(ways.concat(), "uuuuuudddddd".repeat(3));

    let s = MapSettings {
        params: GearPairParams::default(),
        base: Controls::default(),
        spec: spec(),
        window: Window::default(),
        pair: MapPair::over_controls(Some(GearPairGeometry::table1())),
        iso: IsoOptions::default(),
    };
    let rows: Vec<usize> = Shard::WHOLE.rows(3).collect();
    let [u, d] =
        map::solve_rows_both(&s.params, &s.base, &s.spec, &s.window, &rows, |_| {}).unwrap();
    let lib = map_csv::write_both(
        &s,
        Shard::WHOLE,
        [&u, &d],
        hcrg::model::units::Units::Dimensionless,
        "",
        &hcrg::analysis::design::SharedTvms::new(),
    );
    assert_eq!(both, lib);
}

/// The turning points of `hcrg branch` over Ω 0.85–1.1 at ζ_m = `zeta` (sorted).
fn folds(zeta: f64) -> Vec<f64> {
    let f = path(&format!("events-{zeta}.csv"));
    let z = zeta.to_string();
    let args = [
        "branch",
        "--param",
        "omega",
        "--from",
        "0.85",
        "--to",
        "1.1",
        "--zeta",
        &z,
        "--events",
        f.to_str().unwrap(),
    ];
    ok(&hcrg(&args));
    let mut out: Vec<f64> = data_lines(&read(&f))
        .iter()
        .skip(1)
        .filter_map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (c.get(1) == Some(&"fold")).then(|| c[2].parse().unwrap())
        })
        .collect();
    out.sort_by(f64::total_cmp);
    out
}

/// Two attractors coexist (the up and down continuations end on different ones) at exactly
/// the pixels inside the fold interval `hcrg branch` finds at their ζ_m, and at none outside
/// it: checked at every pixel at least 0.004 in Ω from a fold, with pixels both inside (the
/// S-curve's overhang near Ω = 0.903 … 1.001 at ζ_m = 0.04) and outside.
#[test]
fn coexistence_is_set_exactly_inside_the_fold_interval_of_hcrg_branch() {
    let s = spec();
    let rows: Vec<usize> = Shard::WHOLE.rows(3).collect();
    let [up, down] = map::solve_rows_both(
        &GearPairParams::default(),
        &Controls::default(),
        &s,
        &Window::default(),
        &rows,
        |_| {},
    )
    .unwrap();
    let (mut inside, mut outside) = (0, 0);
    for (r, zeta) in s.y.values().into_iter().enumerate() {
        let f = folds(zeta);
        if r == 0 {
            assert_eq!(f.len(), 2, "{f:?}");
            assert!(
                (f[0] - 0.903).abs() < 3e-3 && (f[1] - 1.001).abs() < 3e-3,
                "{f:?}"
            );
        }
        for (u, d) in up[r].iter().zip(&down[r]) {
            assert_eq!(u.x, d.x);
            if f.iter().any(|v| (v - u.x).abs() < 0.004) {
                continue;
            }
            let within = f.len() == 2 && f[0] < u.x && u.x < f[1];
            assert_eq!(
                coexists(u, d),
                within,
                "Ω = {}, ζ_m = {zeta}: folds {f:?}",
                u.x
            );
            if within {
                inside += 1;
            } else {
                outside += 1;
            }
        }
    }
    assert!(
        inside >= 4 && outside >= 4,
        "{inside} inside, {outside} outside"
    );
}

/// A both-ways map sharded and merged is the unsharded file byte for byte (a shard holds
/// whole rows, each up then down); a one-way shard does not merge with a both-ways one.
#[test]
fn shards_of_a_both_ways_map_merge_into_the_unsharded_file() {
    let whole = map_file("both", SHORT);
    let mut parts = Vec::new();
    for i in 1..=2 {
        let f = path(&format!("both-part-{i}.csv"));
        let shard = format!("{i}/2");
        let mut args = vec!["--direction", "both", "--shard", &shard, "--csv"];
        args.push(f.to_str().unwrap());
        args.extend(SHORT);
        ok(&run(&args));
        parts.push(f);
    }
    let out = path("both-merged.csv");
    let mut args = vec!["merge", "--csv", out.to_str().unwrap()];
    args.extend(parts.iter().rev().map(|p| p.to_str().unwrap()));
    ok(&hcrg(&args));
    assert_eq!(read(&out), whole);

    let one = path("up-part-2.csv");
    let mut args = vec!["--direction", "up", "--shard", "2/2", "--csv"];
    args.push(one.to_str().unwrap());
    args.extend(SHORT);
    ok(&run(&args));
    let o = hcrg(&[
        "merge",
        "--csv",
        path("mixed.csv").to_str().unwrap(),
        parts[0].to_str().unwrap(),
        one.to_str().unwrap(),
    ]);
    let err = refusal(&o, "mixed ways");
    assert!(err.contains("settings differ"), "{err}");
}

/// Bad combinations are one line naming the flag, exit 2: the coexistence colouring of a
/// one-way map, curves without a PNG, curves over a design input, curves whose branch would
/// run outside the map's y range.
#[test]
fn bad_combinations_are_one_line_naming_the_flag() {
    let png = path("bad.png");
    let png = png.to_str().unwrap();
    for (args, needle) in [
        (vec!["--colour", "coexistence", "--png", png], "--colour"),
        (
            vec![
                "--direction",
                "down",
                "--colour",
                "coexistence",
                "--png",
                png,
            ],
            "--colour",
        ),
        (vec!["--direction", "both", "--curves"], "--curves"),
        (vec!["--curves", "--png", png, "--zeta", "0.1"], "--y-from"),
    ] {
        let mut a = args.clone();
        a.extend(SHORT);
        let err = refusal(&run(&a), &format!("{a:?}"));
        assert!(err.contains(needle), "{a:?}: {err}");
        if needle == "--colour" {
            assert!(err.contains("--direction both"), "{err}");
        }
    }
    let design = hcrg(&[
        "map",
        "--x",
        "omega",
        "--x-from",
        "0.9",
        "--x-to",
        "1.0",
        "--nx",
        "2",
        "--y",
        "addendum",
        "--y-from",
        "0.9",
        "--y-to",
        "1.1",
        "--ny",
        "2",
        "--png",
        png,
        "--curves",
        "--transient",
        "4",
        "--periods",
        "8",
        "--steps",
        "64",
    ]);
    let err = refusal(&design, "design curves");
    assert!(err.contains("--curves"), "{err}");
}

/// The curves drawn over the map are `hcrg curve`'s: for every kind the library's
/// `curves_over` (what `--curves` draws) has the points `hcrg curve --csv` writes over the
/// map's box (fold: curves through both turning points), and the PNG with
/// `--curves` differs from the one without.
#[test]
fn curves_over_the_map_are_hcrg_curves_and_change_the_png() {
    let s = spec();
    let (params, base, window) = (
        GearPairParams::default(),
        Controls::default(),
        Window::default(),
    );
    for kind in CurveKind::ALL {
        let k = map::curves_over(&params, &base, &window, &s, kind);
        let f = path(&format!("curve-{}.csv", kind.name()));
        let o = hcrg(&[
            "curve",
            "--kind",
            kind.name(),
            "--param",
            "omega",
            "--from",
            "0.88",
            "--to",
            "1.02",
            "--param2",
            "zeta",
            "--from2",
            "0.04",
            "--to2",
            "0.08",
            "--csv",
            f.to_str().unwrap(),
        ]);
        if kind == CurveKind::Fold {
            assert!(matches!(k, KindCurves::Found(_)), "{k:?}");
        }
        match &k {
            KindCurves::Found(r) => {
                ok(&o);
                let cli = data_lines(&read(&f));
                assert_eq!(cli.len() - 1, r.rows.len(), "{}", kind.name());
                for (line, row) in cli[1..].iter().zip(&r.rows) {
                    let c: Vec<&str> = line.split(',').collect();
                    let at = |name: &str| -> f64 {
                        let i = cli[0].split(',').position(|h| h == name).unwrap();
                        c[i].parse().unwrap()
                    };
                    assert_eq!([at("omega"), at("zeta")], row.params, "{line}");
                }
                if kind == CurveKind::Fold {
                    let mut ev: Vec<f64> = r.curves.iter().flat_map(|c| c.events.clone()).collect();
                    ev.sort_by(f64::total_cmp);
                    assert_eq!(ev.len(), 2, "{ev:?}");
                    assert!((ev[0] - 0.903).abs() < 3e-3 && (ev[1] - 1.001).abs() < 3e-3);
                }
            }
            KindCurves::None(_) => assert_eq!(o.status.code(), Some(2), "{}", kind.name()),
            KindCurves::Failed { message, .. } => panic!("{}: {message}", kind.name()),
        }
    }
    let (with, without) = (path("with.png"), path("without.png"));
    for (p, extra) in [(&with, vec!["--curves"]), (&without, vec![])] {
        let mut a = vec!["--direction", "both", "--colour", "coexistence", "--png"];
        a.push(p.to_str().unwrap());
        a.extend(extra);
        ok(&run(&a));
    }
    let (a, b) = (
        std::fs::read(&with).unwrap(),
        std::fs::read(&without).unwrap(),
    );
    assert_eq!(&a[..8], b"\x89PNG\r\n\x1a\n");
    assert_ne!(a, b);
}
