//! `hcrg map` and `hcrg merge` by running the binary: the CSV is the library's map, shards
//! merged (by hand, through GNU parallel, as a Slurm job array) equal the unsharded file byte
//! for byte, and every bad input is one line naming its flag with exit code 2.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use hcrg::analysis::engineering::IsoOptions;
use hcrg::analysis::map::{self, Shard};
use hcrg::analysis::sweep::Direction;
use hcrg::analysis::Window;
use hcrg::gear::GearPairGeometry;
use hcrg::map_csv::{self, MapPair, MapSettings};
use hcrg::model::{Controls, GearPairParams};

#[path = "support/cli.rs"]
mod cli;
use cli::{data_lines, hcrg, json, refusal};
#[path = "support/small_map.rs"]
mod small_map;

const HCRG: &str = env!("CARGO_BIN_EXE_hcrg");

/// A small Ω x b map at a short window (the same for every test).
const MAP: &[&str] = &[
    "map", "--x", "omega", "--x-from", "0.6", "--x-to", "2.1", "--nx", "6", "--y", "b", "--y-from",
    "0.5", "--y-to", "4", "--ny", "4",
];

/// The short window every run of these tests uses.
const WINDOW: [&str; 6] = ["--transient", "40", "--periods", "12", "--steps", "64"];

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hcrg-map-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "hcrg failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn with(extra: &[&str]) -> Vec<String> {
    MAP.iter()
        .chain(&WINDOW)
        .chain(extra)
        .map(|s| s.to_string())
        .collect()
}

/// `hcrg classify --json` with `extra` flags at the tests' window.
fn classify(extra: &[&str]) -> serde_json::Value {
    json(&[&["classify", "--json"][..], extra, &WINDOW].concat())
}

fn run(args: &[String]) -> Output {
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    hcrg(&a)
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap()
}

/// `hcrg map` at the tests' settings with `extra` flags, its CSV written to `f`.
fn write_map(f: &Path, extra: &[&str]) {
    let csv = ["--csv", f.to_str().unwrap()];
    ok(&run(&with(&[extra, &csv].concat())));
}

/// The unsharded map's file, written by the CLI into `d`.
fn whole(d: &Path) -> String {
    let f = d.join("whole.csv");
    write_map(&f, &[]);
    read(&f)
}

/// Exit code 2 and one stderr line containing `needle` (the flag).
fn refused(o: &Output, needle: &str) {
    let err = refusal(o, needle);
    assert!(err.contains(needle), "{needle:?} not in {err:?}");
}

#[test]
fn the_cli_map_is_the_library_map_at_the_same_settings() {
    let d = dir("library");
    let text = whole(&d);
    let s = MapSettings {
        params: GearPairParams::default(),
        base: Controls::default(),
        spec: small_map::spec(Direction::Up),
        window: Window {
            transient_periods: 40,
            sampled_periods: 12,
            steps_per_period: 64,
            waveform_periods: 12,
        },
        pair: MapPair::over_controls(Some(GearPairGeometry::table1())),
        iso: IsoOptions::default(),
    };
    let rows = map::solve(&s.params, &s.base, &s.spec, &s.window, Shard::WHOLE, |_| {}).unwrap();
    assert_eq!(
        data_lines(&text),
        data_lines(&map_csv::write(&s, Shard::WHOLE, &rows))
    );
    assert_eq!(text, map_csv::write(&s, Shard::WHOLE, &rows));
    assert_eq!(data_lines(&text)[0], map_csv::HEADER);
    assert_eq!(data_lines(&text).len(), 1 + 24);
    assert!(text.starts_with(map_csv::MAGIC));
    // stdout when no file is given
    let o = run(&with(&[]));
    ok(&o);
    assert_eq!(String::from_utf8(o.stdout).unwrap(), text);
}

#[test]
fn merged_shards_equal_the_unsharded_map_and_png_is_drawn() {
    let d = dir("shards");
    let text = whole(&d);
    let mut parts = Vec::new();
    for i in 1..=3 {
        let f = d.join(format!("part-{i}.csv"));
        write_map(&f, &["--shard", &format!("{i}/3")]);
        parts.push(f);
    }
    let out = d.join("merged.csv");
    let mut args = vec!["merge", "--csv", out.to_str().unwrap()];
    // any order
    args.extend(parts.iter().rev().map(|p| p.to_str().unwrap()));
    ok(&hcrg(&args));
    assert_eq!(read(&out), text);

    let png = d.join("map.png");
    ok(&run(&with(&["--png", png.to_str().unwrap()])));
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn every_bad_map_input_is_one_line_naming_the_flag() {
    let set = |flag: &str, v: &str| {
        let mut a = with(&[]);
        let i = a.iter().position(|x| x == flag).unwrap();
        a[i + 1] = v.to_string();
        a
    };
    refused(&run(&set("--nx", "0")), "--nx");
    refused(&run(&set("--ny", "0")), "--ny");
    let mut big = set("--nx", "4000");
    let i = big.iter().position(|x| x == "--ny").unwrap();
    big[i + 1] = "1001".into();
    refused(&run(&big), "4000000");
    refused(&run(&big), "--nx");
    refused(&run(&set("--y", "omega")), "--y");
    refused(&run(&set("--x-to", "9")), "--x-to");
    refused(&run(&set("--y-from", "-1")), "--y-from");
    refused(&run(&set("--x-from", "2.5")), "--x-from");
    for bad in ["0/3", "4/3", "1/0", "two"] {
        refused(&run(&with(&["--shard", bad])), "--shard");
    }
    let d = dir("bad-png");
    let png = d.join("m.png");
    refused(
        &run(&with(&["--shard", "1/2", "--png", png.to_str().unwrap()])),
        "--png",
    );
    refused(
        &run(&with(&[
            "--colour",
            "rainbow",
            "--png",
            png.to_str().unwrap(),
        ])),
        "--colour",
    );
}

/// `--colour`: each of the page's colourings draws its own picture of the same map.
#[test]
fn the_png_takes_each_of_the_pages_colourings() {
    let d = dir("colours");
    let mut pictures = Vec::new();
    for colour in ["motion", "lle", "impact", "kv"] {
        let png = d.join(format!("{colour}.png"));
        ok(&run(&with(&[
            "--colour",
            colour,
            "--png",
            png.to_str().unwrap(),
        ])));
        let bytes = std::fs::read(&png).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{colour}");
        pictures.push(bytes);
    }
    for i in 0..pictures.len() {
        for j in i + 1..pictures.len() {
            assert_ne!(
                pictures[i], pictures[j],
                "colourings {i} and {j} draw alike"
            );
        }
    }
}

#[test]
fn merge_refuses_missing_duplicated_foreign_and_different_shards() {
    let d = dir("refusals");
    let shard = |i: usize, k: usize, extra: &[&str]| {
        let f = d.join(format!("s{i}of{k}{}.csv", extra.join("")));
        let mut a = with(&["--shard", &format!("{i}/{k}"), "--csv", f.to_str().unwrap()]);
        a.extend(extra.iter().map(|s| s.to_string()));
        ok(&run(&a));
        f.to_str().unwrap().to_string()
    };
    let (a, b) = (shard(1, 3, &[]), shard(2, 3, &[]));
    let c = shard(3, 3, &[]);
    let other = shard(3, 3, &["--zeta", "0.05"]);
    let out = d.join("out.csv");
    let out = out.to_str().unwrap();
    let merge = |files: &[&str]| {
        let mut args = vec!["merge", "--csv", out];
        args.extend(files);
        hcrg(&args)
    };
    refused(&merge(&[&a, &b]), "3/3 is missing");
    refused(&merge(&[&a, &b, &c, &b]), "already in");
    refused(&merge(&[&a, &b, &other]), "settings");
    let foreign = d.join("notes.txt");
    std::fs::write(&foreign, "hello\n").unwrap();
    refused(
        &merge(&[&a, &b, &c, foreign.to_str().unwrap()]),
        "notes.txt",
    );
    refused(&merge(&[&a, &b, "/nonexistent/part.csv"]), "part.csv");
    ok(&merge(&[&c, &a, &b]));
}

/// GNU parallel runs `cmd` with `{}` = 1..=K; `None` if parallel is not installed.
fn gnu_parallel(d: &Path, k: usize) -> Option<Output> {
    if Command::new("parallel").arg("--version").output().is_err() {
        return None;
    }
    let mut args: Vec<String> = vec!["--halt".into(), "now,fail=1".into(), HCRG.into()];
    let shard = format!("{{}}/{k}");
    args.extend(with(&["--shard", &shard, "--csv", "part-{}.csv"]));
    args.push(":::".into());
    args.extend((1..=k).map(|i| i.to_string()));
    Some(
        Command::new("parallel")
            .args(&args)
            .current_dir(d)
            .output()
            .expect("run parallel"),
    )
}

#[test]
fn gnu_parallel_shards_merge_into_the_unsharded_map() {
    let d = dir("parallel");
    let text = whole(&d);
    let Some(o) = gnu_parallel(&d, 3) else {
        println!(
            "skipped: GNU parallel is not installed (scripts/install-web-tools.sh installs it)"
        );
        return;
    };
    ok(&o);
    let mut args = vec!["merge".to_string(), "--csv".into(), "merged.csv".into()];
    args.extend((1..=3).map(|i| format!("part-{i}.csv")));
    let o = Command::new(HCRG)
        .args(&args)
        .current_dir(&d)
        .output()
        .unwrap();
    ok(&o);
    assert_eq!(read(&d.join("merged.csv")), text);
}

#[test]
fn a_slurm_job_array_merges_into_the_unsharded_map() {
    let d = dir("slurm");
    let text = whole(&d);
    // The job script of the Slurm recipe in docs/cli-and-maps.md; each array task runs it with
    // Slurm's variables.
    let map_args = with(&[]).join(" ");
    let script = format!(
        "#!/bin/sh\nset -e\nI=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1))\n\
         \"{HCRG}\" {map_args} --shard $I/$SLURM_ARRAY_TASK_COUNT --csv part-$SLURM_ARRAY_TASK_ID.csv\n"
    );
    std::fs::write(d.join("job.sh"), script).unwrap();
    // `sbatch --array=5-8 job.sh`: task ids 5..=8, min 5, count 4
    for id in 5..=8 {
        let o = Command::new("sh")
            .arg("job.sh")
            .current_dir(&d)
            .env("SLURM_ARRAY_TASK_ID", id.to_string())
            .env("SLURM_ARRAY_TASK_MIN", "5")
            .env("SLURM_ARRAY_TASK_MAX", "8")
            .env("SLURM_ARRAY_TASK_COUNT", "4")
            .output()
            .unwrap();
        ok(&o);
    }
    let mut args = vec!["merge".to_string(), "--csv".into(), "merged.csv".into()];
    args.extend((5..=8).map(|i| format!("part-{i}.csv")));
    ok(&Command::new(HCRG)
        .args(&args)
        .current_dir(&d)
        .output()
        .unwrap());
    assert_eq!(read(&d.join("merged.csv")), text);
    // each task wrote its own rows: shard files are not all the same
    assert_ne!(read(&d.join("part-5.csv")), read(&d.join("part-6.csv")));
}

/// The pair's scales, computed here from its data (not from `model::units`): b_c in µm per
/// unit u, pinion rpm per unit Ω, and ω_n (1/s per unit rate in τ).
fn scales() -> (f64, f64, f64) {
    let p = GearPairParams::default();
    let wn = (p.stiffness.k0_n_per_m / p.equivalent_mass_kg()).sqrt();
    let um = p.nominal_dimension_m * 1e6;
    let rpm = wn / p.teeth[0] as f64 * 60.0 / (2.0 * std::f64::consts::PI);
    (um, rpm, wn)
}

fn close(a: f64, b: f64) -> bool {
    (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300)
}

/// Physical units for `hcrg map`: with `--units physical` the settings end in the units
/// line, the header names the units, and every row is the dimensionless row with x as
/// pinion rpm, y (b) and the u range in µm and the exponent per second; the default is
/// today's file byte for byte.
#[test]
fn physical_map_rows_are_the_dimensionless_rows_in_physical_units() {
    let d = dir("units");
    let text = whole(&d);
    let f = d.join("default.csv");
    write_map(&f, &["--units", "dimensionless"]);
    assert_eq!(read(&f), text);
    let f = d.join("physical.csv");
    write_map(&f, &["--units", "physical"]);
    let phys = read(&f);
    let comments = |t: &str| -> Vec<String> {
        t.lines()
            .filter(|l| l.starts_with('#'))
            .map(str::to_string)
            .collect()
    };
    let (c0, c1) = (comments(&text), comments(&phys));
    assert_eq!(c1.len(), c0.len() + 1);
    assert_eq!(c1[..c0.len()], c0[..]);
    assert!(
        c1[c0.len()].starts_with("# units = physical ("),
        "{}",
        c1[c0.len()]
    );
    let (dl, pl) = (data_lines(&text), data_lines(&phys));
    assert_eq!(
        pl[0],
        "n1_rpm,b_n_um,motion,period,lle_per_s,impact,u_min_um,u_max_um,dynamic_factor,iso_kv"
    );
    assert_eq!(pl.len(), dl.len());
    let (um, rpm, wn) = scales();
    let scale = [rpm, um, 1.0, 1.0, wn, 1.0, um, um, 1.0, 1.0];
    let mut chaotic_or_lle = 0;
    for (a, b) in dl[1..].iter().zip(&pl[1..]) {
        let (a, b): (Vec<&str>, Vec<&str>) = (a.split(',').collect(), b.split(',').collect());
        assert_eq!(a.len(), 10);
        assert_eq!(b.len(), 10);
        for k in 0..10 {
            if matches!(k, 2 | 3 | 5 | 8 | 9) {
                assert_eq!(a[k], b[k], "column {k}");
                continue;
            }
            let (x, y): (f64, f64) = (a[k].parse().unwrap(), b[k].parse().unwrap());
            assert!(
                close(x * scale[k], y),
                "column {k}: {x} × {} vs {y}",
                scale[k]
            );
        }
        if a[4].parse::<f64>().unwrap() != 0.0 {
            chaotic_or_lle += 1;
        }
    }
    assert!(chaotic_or_lle > 0, "some pixel has a nonzero exponent");
    // the x range ends: Ω = 0.6 and 2.1 as rpm, b = 0.5 and 4 in µm
    let first: Vec<&str> = pl[1].split(',').collect();
    assert!(close(first[0].parse().unwrap(), 0.6 * rpm));
    assert!(close(first[1].parse().unwrap(), 0.5 * um));

    // the PNG is drawn in both units, and its axes differ (titles and ticks)
    let (p0, p1) = (d.join("d.png"), d.join("p.png"));
    ok(&run(&with(&["--png", p0.to_str().unwrap()])));
    ok(&run(&with(&[
        "--units",
        "physical",
        "--png",
        p1.to_str().unwrap(),
    ])));
    let (b0, b1) = (std::fs::read(&p0).unwrap(), std::fs::read(&p1).unwrap());
    assert_eq!(&b1[..8], b"\x89PNG\r\n\x1a\n");
    assert_ne!(b0, b1);
}

/// Every mapped parameter's physical column: F_e as `e_a_um`, b̄ as `b_bearing_um`, ζ_m a
/// ratio under its dimensionless name.
#[test]
fn physical_map_headers_name_each_parameters_unit() {
    let header = |x: &str, xr: [&str; 2], y: &str, yr: [&str; 2]| {
        let o = hcrg(&[
            "map",
            "--x",
            x,
            "--x-from",
            xr[0],
            "--x-to",
            xr[1],
            "--nx",
            "2",
            "--y",
            y,
            "--y-from",
            yr[0],
            "--y-to",
            yr[1],
            "--ny",
            "2",
            "--transient",
            "10",
            "--periods",
            "8",
            "--steps",
            "32",
            "--units",
            "physical",
        ]);
        ok(&o);
        data_lines(&String::from_utf8(o.stdout).unwrap())[0].clone()
    };
    assert_eq!(
        header("zeta", ["0.05", "0.1"], "fe", ["0.1", "0.2"]),
        "x,e_a_um,motion,period,lle_per_s,impact,u_min_um,u_max_um,dynamic_factor,iso_kv"
    );
    assert_eq!(
        header("bearing", ["0.5", "1"], "zeta", ["0.05", "0.1"]),
        "b_bearing_um,y,motion,period,lle_per_s,impact,u_min_um,u_max_um,dynamic_factor,iso_kv"
    );
}

/// Physical shards merge into exactly the unsharded physical file; shards of different
/// units are refused (one line naming the units, exit 2); an unknown unit is one line.
#[test]
fn physical_shards_merge_and_mixed_units_are_refused() {
    let d = dir("units-merge");
    let phys = d.join("whole.csv");
    write_map(&phys, &["--units", "physical"]);
    let shard = |i: usize, units: &str| {
        let f = d.join(format!("{units}-{i}.csv"));
        write_map(&f, &["--units", units, "--shard", &format!("{i}/2")]);
        f.to_str().unwrap().to_string()
    };
    let (p1, p2) = (shard(1, "physical"), shard(2, "physical"));
    let d2 = shard(2, "dimensionless");
    let out = d.join("merged.csv");
    let out = out.to_str().unwrap();
    ok(&hcrg(&["merge", "--csv", out, &p2, &p1]));
    assert_eq!(read(Path::new(out)), read(&phys));
    let o = hcrg(&["merge", "--csv", out, &p1, &d2]);
    refused(&o, "units");
    let o = hcrg(&["merge", "--csv", out, &d2, &p1]);
    refused(&o, "physical units");
    refused(&run(&with(&["--units", "si"])), "--units");
}

/// The cells of the data line of pixel (column `col`, row `row`) of a one-way map file with
/// `nx` pixels per row, by the header's column names.
fn pixel(
    text: &str,
    nx: usize,
    col: usize,
    row: usize,
) -> std::collections::HashMap<String, String> {
    let lines = data_lines(text);
    let names: Vec<String> = lines[0].split(',').map(str::to_string).collect();
    let cells = lines[1 + row * nx + col].split(',').map(str::to_string);
    names.into_iter().zip(cells).collect()
}

#[test]
fn a_pixels_iso_kv_is_classify_iso_kv_at_its_point_and_the_grade_is_a_setting() {
    let d = dir("iso");
    let text = whole(&d);
    assert!(
        text.contains("\n# iso: {") && text.contains("\"sigma_h_lim_n_per_mm2\":1500"),
        "{text}"
    );
    assert!(text.contains("\"grade\":6"), "{text}");
    let mut seen = 0;
    for (col, row) in [(0, 0), (2, 1), (5, 3)] {
        let p = pixel(&text, 6, col, row);
        let (omega, b) = (&p["x"], &p["y"]);
        let c = classify(&["--omega", omega, "--b", b]);
        let want = c["iso_kv"].as_f64().expect("classify's iso_kv");
        let got: f64 = p["iso_kv"].parse().unwrap();
        assert_eq!(got, want, "Ω = {omega}, b = {b}");
        seen += 1;
    }
    assert_eq!(seen, 3);
    // Another grade: another column and another settings line, so shards do not merge.
    let f = d.join("grade9-1.csv");
    write_map(&f, &["--iso-grade", "9", "--shard", "1/2"]);
    let g = d.join("grade6-2.csv");
    write_map(&g, &["--shard", "2/2"]);
    let nine = read(&f);
    assert!(nine.contains("\"grade\":9"));
    let p9 = pixel(&nine, 6, 0, 0);
    let c9 = classify(&["--omega", &p9["x"], "--b", &p9["y"], "--iso-grade", "9"]);
    assert_eq!(
        p9["iso_kv"].parse::<f64>().unwrap(),
        c9["iso_kv"].as_f64().unwrap()
    );
    assert_ne!(p9["iso_kv"], pixel(&text, 6, 0, 0)["iso_kv"]);
    let out = d.join("mixed.csv");
    let o = hcrg(&[
        "merge",
        "--csv",
        out.to_str().unwrap(),
        f.to_str().unwrap(),
        g.to_str().unwrap(),
    ]);
    refused(&o, "settings differ");
}
