//! `hcrg basins` by running the binary: the plane's CSV and PNG, the rest start's row against
//! `hcrg classify`, shards merged equal to the unsharded file byte for byte, the fractions
//! file, and every bad input as one line naming its flag with exit code 2.

#[path = "support/cli.rs"]
mod cli;
use cli::{data_lines, hcrg, json, refusal, tmp, words};

fn ok(o: &std::process::Output) {
    assert!(
        o.status.success(),
        "hcrg failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// A 3 × 3 plane centred on the rest start at `omega`: its CSV text.
fn rest_plane(omega: &str, name: &str) -> String {
    let csv = tmp(name);
    let line = format!(
        "basins --omega {omega} --u-from -4 --u-to 4 --nu 3 --du-from -4 --du-to 4 --ndu 3 --csv {}",
        csv.display()
    );
    ok(&hcrg(&words(&line)));
    std::fs::read_to_string(csv).unwrap()
}

/// The row of the rest start (0, 0) in the plane's CSV is on the motion `hcrg classify`
/// reports at that Ω, with its u range; inside the jump range (Ω = 0.95) the file lists the
/// two period-1 orbits with nonzero fractions and their kicks in m/s, outside (Ω = 0.85) one
/// attractor with fraction 1.
#[test]
fn the_rest_start_row_is_on_the_motion_classify_reports() {
    for (omega, attractors) in [("0.95", 2), ("0.85", 1)] {
        let text = rest_plane(omega, &format!("rest-{omega}.csv"));
        let rows = data_lines(&text);
        assert_eq!(rows[0], "u0,du0,attractor,motion,period,u_min,u_max");
        let rest: Vec<&str> = rows
            .iter()
            .find(|r| r.starts_with("0,0,"))
            .expect("the rest start's row")
            .split(',')
            .collect();
        let c = json(&["classify", "--omega", omega, "--json"]);
        assert_eq!(rest[3], c["motion"].as_str().unwrap(), "Ω = {omega}");
        for (col, key) in [(5, "u_min"), (6, "u_max")] {
            let v: f64 = rest[col].parse().unwrap();
            assert!(
                (v - c[key].as_f64().unwrap()).abs() < 1e-3,
                "{key}: {v} vs {c}"
            );
        }
        let lines: Vec<&str> = text
            .lines()
            .filter(|l| l.starts_with("# attractor "))
            .collect();
        assert_eq!(lines.len(), attractors, "{text}");
        for l in &lines {
            assert!(l.contains("= period-1, u "), "{l}");
            let f: f64 = l
                .split(", fraction ")
                .nth(1)
                .unwrap()
                .split(',')
                .next()
                .unwrap()
                .parse()
                .unwrap();
            assert!(f > 0.0 && f <= 1.0, "{l}");
            if attractors == 1 {
                assert_eq!(f, 1.0);
                assert!(!l.contains("kick"), "{l}");
            } else {
                assert!(l.contains(", kick ") && l.ends_with(" m/s"), "{l}");
            }
        }
    }
}

/// Three shards of a plane merged (given in any order) equal the unsharded file byte for
/// byte; the PNG of the whole plane is a PNG.
#[test]
fn shards_merged_equal_the_unsharded_file_byte_for_byte() {
    let args = "basins --omega 0.95 --nu 7 --ndu 5";
    let whole = tmp("whole.csv");
    let png = tmp("whole.png");
    ok(&hcrg(&words(&format!(
        "{args} --csv {} --png {}",
        whole.display(),
        png.display()
    ))));
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    let mut parts = Vec::new();
    for i in [3, 1, 2] {
        let part = tmp(&format!("part-{i}.csv"));
        ok(&hcrg(&words(&format!(
            "{args} --shard {i}/3 --csv {}",
            part.display()
        ))));
        parts.push(part.display().to_string());
    }
    let merged = tmp("merged.csv");
    let mut line = vec!["merge", "--csv"];
    let m = merged.display().to_string();
    line.push(&m);
    line.extend(parts.iter().map(String::as_str));
    ok(&hcrg(&line));
    let (a, b) = (
        std::fs::read_to_string(&whole).unwrap(),
        std::fs::read_to_string(&merged).unwrap(),
    );
    assert_eq!(a, b);
    // two shards only: refused, one line
    let e = refusal(&hcrg(&line[..line.len() - 1]), "a missing shard");
    assert!(e.contains("missing"), "{e}");
}

/// The fractions file: its header, one line per value and attractor with fractions summing
/// to 1 at each value, and the line where the rest start changes basin.
#[test]
fn the_fractions_file_says_where_the_rest_start_changes_basin() {
    let out = tmp("fractions.csv");
    let line = format!(
        "basins --param omega --from 0.88 --to 0.96 --points 3 --samples 60 --fractions {}",
        out.display()
    );
    ok(&hcrg(&words(&line)));
    let text = std::fs::read_to_string(&out).unwrap();
    let rows = data_lines(&text);
    assert_eq!(
        rows[0],
        "value,attractor,fraction,motion,period,u_min,u_max"
    );
    let col = |r: &String, i: usize| r.split(',').nth(i).unwrap().parse::<f64>().unwrap();
    for v in [0.88, 0.92, 0.96] {
        let sum: f64 = rows[1..]
            .iter()
            .filter(|r| (col(r, 0) - v).abs() < 1e-9)
            .map(|r| col(r, 2))
            .sum();
        assert!((sum - 1.0).abs() < 1e-12, "{v}: {text}");
    }
    let change = text
        .lines()
        .find(|l| l.starts_with("# rest start changes basin between omega = 0.88 and 0.9"))
        .unwrap_or_else(|| panic!("{text}"));
    assert!(change.ends_with("(attractor 1 -> 2)"), "{change}");
}

/// Bad input: one line naming the flag, exit code 2, no panic.
#[test]
fn bad_basins_input_is_one_line_naming_the_flag() {
    let csv = tmp("bad.csv");
    let c = csv.display().to_string();
    for (args, flag) in [
        ("--nu 0", "--nu"),
        ("--ndu 0", "--ndu"),
        ("--u-from 3 --u-to 3", "--u-from"),
        ("--du-from 5 --du-to -5", "--du-from"),
        ("--u-from NaN", "--u-from"),
        ("--du-to inf", "--du-to"),
        ("--nu 3000 --ndu 3000", "--nu"),
        ("--shard 0/3", "--shard"),
        ("--shard 1/2 --png x.png", "--png"),
        ("--omega 9", "--omega"),
        ("--param omega --from 0.9 --to 1.0", "--fractions"),
        (
            "--param omega --from 1.0 --to 0.9 --fractions f.csv",
            "--from",
        ),
        (
            "--param omega --from 0.9 --to 1.0 --samples 0 --fractions f.csv",
            "--samples",
        ),
        (
            "--param omega --from 0.9 --to 1.0 --points 0 --fractions f.csv",
            "--points",
        ),
    ] {
        let mut line = words("basins");
        line.extend(words(args));
        if !args.contains("--fractions") && !args.contains("--param") {
            line.extend(["--csv", c.as_str()]);
        }
        let e = refusal(&hcrg(&line), args);
        assert!(e.contains(flag), "{args}: {e}");
    }
}
