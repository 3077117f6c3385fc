//! Running the `hcrg` binary from the CLI tests: one runner, the success check, the
//! one-line exit-2 refusal check and the data rows of a written CSV.
#![allow(dead_code)] // each test file uses the part it needs

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Run `hcrg` with `args` (the binary cargo built for this test).
pub fn hcrg(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hcrg"))
        .args(args)
        .output()
        .expect("run hcrg")
}

/// The words of a command line, for writing a short argument list on one line.
pub fn words(line: &str) -> Vec<&str> {
    line.split_whitespace().collect()
}

/// The short window most CLI tests run at: 20 transient and 8 sampled periods of 64 steps.
pub const SHORT_WINDOW: [&str; 6] = ["--transient", "20", "--periods", "8", "--steps", "64"];

/// `bifurcation --param param --from from --to to --points points`, the words a sweep needs;
/// a test extends them with its window and outputs.
pub fn bifurcation<'a>(
    param: &'a str,
    from: &'a str,
    to: &'a str,
    points: &'a str,
) -> Vec<&'a str> {
    vec![
        "bifurcation",
        "--param",
        param,
        "--from",
        from,
        "--to",
        to,
        "--points",
        points,
    ]
}

/// `figures --out dir --only fig10,fig19a --density density`: a response figure and a sweep
/// figure, the two the CLI tests draw.
pub fn two_figures<'a>(dir: &'a str, density: &'a str) -> Vec<&'a str> {
    vec![
        "figures",
        "--out",
        dir,
        "--only",
        "fig10,fig19a",
        "--density",
        density,
    ]
}

/// Its stdout, after asserting the run succeeded (stderr in the failure message).
pub fn stdout(o: &Output) -> String {
    assert!(
        o.status.success(),
        "hcrg failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout.clone()).unwrap()
}

/// `hcrg args` printing one JSON object.
pub fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&stdout(&hcrg(args))).expect("one JSON object")
}

/// A path `name` in this test binary's scratch directory `hcrg-<test>-<pid>` (created).
pub fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "hcrg-{}-{}",
        env!("CARGO_CRATE_NAME"),
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The bad-input rule: exit code 2 and exactly one line on stderr, no panic. Returns the line;
/// `what` (the arguments, say) goes into the failure messages.
pub fn refusal(o: &Output, what: &str) -> String {
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(2), "{what}: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{what}: one line, got {err}"
    );
    assert!(!err.contains("panicked"), "{what}: {err}");
    err
}

/// The lines of a CSV text that are not `#` comment lines (header first).
pub fn data_lines(text: &str) -> Vec<String> {
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .map(str::to_string)
        .collect()
}

/// [`data_lines`] of the file at `path`.
pub fn data_rows(path: &Path) -> Vec<String> {
    data_lines(&std::fs::read_to_string(path).unwrap())
}
