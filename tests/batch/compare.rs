//! `navsim compare`: the law dimension of the run list, its rows and the
//! table of the laws.

use std::collections::BTreeSet;
use std::path::Path;

use serde_json::Value;

use crate::support::{crate_dir, in_snapshot_dir, jsonl_rows, navsim, stderr, stdout};

/// The five laws compare runs without `--law`, as rows name them.
const FIVE_LAWS: [&str; 5] = [
    "paper",
    "paper { turn = \"gradient\" }",
    "apf",
    "cbf",
    "navigation",
];

/// `navsim gen` fields in `dir/fields`: 10 of 5 obstacles, a fixed seed.
fn fields(dir: &Path) {
    let output = navsim(
        dir,
        &[
            "gen",
            "--count",
            "10",
            "--obstacles",
            "5",
            "--seed",
            "2027",
            "--out",
            "fields",
        ],
    );
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
}

fn text<'a>(row: &'a Value, name: &str) -> &'a str {
    row.get(name)
        .and_then(Value::as_str)
        .unwrap_or_else(|| panic!("row without a string `{name}`: {row}"))
}

fn run_number(row: &Value) -> u64 {
    row.get("run")
        .and_then(Value::as_u64)
        .expect("a run number")
}

/// The table of the five laws on ten generated fields, as printed (rounded:
/// shares to 0.1 %, SPL, ratios and gaps to 1e-3, times to 0.1).
#[test]
fn the_five_laws_on_ten_fields_make_a_stable_table() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    fields(dir.path());
    let output = navsim(dir.path(), &["compare", "fields", "--allow-failures"]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let table = stdout(&output);
    for law in FIVE_LAWS {
        assert!(table.contains(law), "{law} missing:\n{table}");
    }
    in_snapshot_dir(|| insta::assert_snapshot!("compare_five_laws", table));
}

/// Rows come scenario-major, then law in the order given, the same on one
/// or two threads; each names its law and carries the shortest path and
/// the path ratio.
#[test]
fn rows_are_scenario_major_in_law_order_on_one_or_two_threads() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    fields(dir.path());
    let laws = ["cbf { gamma = 4 }", "paper", "navigation { kappa = 8 }"];
    let mut outputs = Vec::new();
    for jobs in ["1", "2"] {
        let out = format!("j{jobs}.jsonl");
        let mut args = vec![
            "compare",
            "fields",
            "-j",
            jobs,
            "--out",
            &out,
            "--allow-failures",
        ];
        for law in laws {
            args.extend(["--law", law]);
        }
        let output = navsim(dir.path(), &args);
        assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
        outputs.push(jsonl_rows(&dir.path().join(out)));
    }
    assert_eq!(outputs[0], outputs[1]);
    let rows = &outputs[0];
    assert_eq!(rows.len(), 10 * laws.len());
    for (index, row) in rows.iter().enumerate() {
        assert_eq!(run_number(row), index as u64);
        assert_eq!(text(row, "law"), laws[index % laws.len()]);
        let first = &rows[index - index % laws.len()];
        assert_eq!(text(row, "file"), text(first, "file"));
        let summary = &row["summary"];
        let shortest = summary["shortest_path"].as_f64().expect("a shortest path");
        let path = summary["path_length"].as_f64().expect("a path length");
        match text(row, "status") {
            "converged" => {
                let ratio = summary["path_ratio"]
                    .as_f64()
                    .expect("a converged run's ratio");
                assert!((ratio - path / shortest).abs() < 1e-12, "{row}");
                assert!(ratio > 0.999, "{row}");
            }
            _ => assert!(summary["path_ratio"].is_null(), "{row}"),
        }
    }
}

/// `--shard K/N` splits compare's rows (scenario × law), each row in
/// exactly one shard, the shards together the whole.
#[test]
fn shards_partition_the_rows() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    fields(dir.path());
    let args = [
        "compare",
        "fields",
        "--law",
        "paper",
        "--law",
        "apf",
        "--allow-failures",
    ];
    let mut whole_args = args.to_vec();
    whole_args.extend(["--out", "whole.jsonl"]);
    let output = navsim(dir.path(), &whole_args);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let whole = jsonl_rows(&dir.path().join("whole.jsonl"));
    assert_eq!(whole.len(), 20);
    let mut merged = Vec::new();
    let mut seen = BTreeSet::new();
    for shard in ["1/3", "2/3", "3/3"] {
        let out = format!("shard{}.jsonl", &shard[..1]);
        let mut shard_args = args.to_vec();
        shard_args.extend(["--shard", shard, "--out", &out]);
        let output = navsim(dir.path(), &shard_args);
        assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
        for row in jsonl_rows(&dir.path().join(out)) {
            assert!(seen.insert(run_number(&row)), "{row} in two shards");
            merged.push(row);
        }
    }
    merged.sort_by_key(run_number);
    assert_eq!(merged, whole);
}

/// An RP arm under another law is an `unsupported` row with the compiler's
/// message, not a failure; under the paper's law it runs.
#[test]
fn an_rp_arm_under_another_law_is_an_unsupported_row() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let arm = crate_dir().join("examples/fig4_rp_arm.nav");
    let arm = arm.to_str().expect("a UTF-8 path");
    let output = navsim(
        dir.path(),
        &[
            "compare",
            arm,
            "--law",
            "paper",
            "--law",
            "cbf",
            "--out",
            "rows.jsonl",
        ],
    );
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let rows = jsonl_rows(&dir.path().join("rows.jsonl"));
    assert_eq!(rows.len(), 2);
    assert_eq!(text(&rows[0], "status"), "converged");
    assert_eq!(text(&rows[1], "status"), "unsupported");
    assert_eq!(
        text(&rows[1], "detail"),
        "an `rp_arm` robot can't run the `cbf` law"
    );
    let table = stdout(&output);
    assert!(table.contains("cbf: 1 scenario not run"), "{table}");
}

/// `run` and `plot` refuse one law given twice as `compare` does (it would
/// be run and drawn twice), before anything runs.
#[test]
fn run_and_plot_refuse_the_same_law_twice_as_compare_does() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let fig1 = crate_dir().join("examples/fig1.nav");
    let fig1 = fig1.to_str().expect("a UTF-8 path");
    let twice = ["--law", "cbf", "--law", "cbf { gamma = 1 }"];
    for command in [
        vec!["run", fig1, "--headless"],
        vec!["plot", fig1, "-o", "laws.svg"],
    ] {
        let output = navsim(dir.path(), &[command.as_slice(), &twice].concat());
        assert_eq!(output.status.code(), Some(2), "{command:?}");
        assert!(
            stderr(&output).contains("--law cbf is given twice"),
            "{}",
            stderr(&output)
        );
        assert!(!dir.path().join("laws.svg").exists());
    }
}

/// Bad and repeated laws are usage errors before anything runs.
#[test]
fn a_bad_or_repeated_law_is_a_usage_error() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let fig1 = crate_dir().join("examples/fig1.nav");
    let fig1 = fig1.to_str().expect("a UTF-8 path");
    for (laws, expected) in [
        (vec!["apff"], "navsim::unknown_law"),
        (vec!["apf", "apf { eta = 1 }"], "--law apf is given twice"),
    ] {
        let mut args = vec!["compare", fig1];
        for law in &laws {
            args.extend(["--law", law]);
        }
        let output = navsim(dir.path(), &args);
        assert_eq!(output.status.code(), Some(2), "{laws:?}");
        assert!(stderr(&output).contains(expected), "{}", stderr(&output));
    }
    let output = navsim(
        dir.path(),
        &["compare", fig1, "--law", "apf", "--set", "law.eta=2"],
    );
    assert_eq!(output.status.code(), Some(2));
    assert!(
        stderr(&output).contains("which `--law` replaces"),
        "{}",
        stderr(&output)
    );
}
