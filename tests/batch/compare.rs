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

/// SPL's terms of one row, computed here from its JSON: one per robot of a
/// fleet (`summary.robots`), else the run's own; `None` for a robot
/// without a shortest path (left out of `N`).
fn spl_terms(row: &Value) -> Vec<Option<f64>> {
    let summary = &row["summary"];
    let robots = match summary["robots"].as_array() {
        Some(robots) => robots.iter().collect(),
        None => vec![summary],
    };
    robots
        .into_iter()
        .map(|robot| {
            let shortest = robot["shortest_path"].as_f64()?;
            let path = robot["path_length"].as_f64().expect("a path length");
            let converged = robot["outcome"]["kind"] == "converged";
            Some(if converged {
                shortest / path.max(shortest)
            } else {
                0.0
            })
        })
        .collect()
}

/// The cells of the table's line for `law` (a one-word law).
fn table_line<'a>(table: &'a str, law: &str) -> Vec<&'a str> {
    table
        .lines()
        .map(|line| line.split_whitespace().collect::<Vec<_>>())
        .find(|cells| cells.first() == Some(&law))
        .unwrap_or_else(|| panic!("no line for {law}:\n{table}"))
}

/// A fleet's robots are SPL terms and path ratios each (its top-level
/// shortest path is null): SPL over fleets (converged, collided, among
/// moving obstacles) and a single robot matches the sum over the rows'
/// robots, `N` counting robots and the robots without a shortest path
/// noted under the table.
#[test]
fn spl_and_ratios_count_every_robot_of_a_fleet() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let files = [
        "examples/robots/corridor.nav",
        "examples/robots/swap4.nav",
        "examples/robots/door.nav",
        "examples/fig1.nav",
    ]
    .map(|file| crate_dir().join(file).to_string_lossy().into_owned());
    let mut args = vec!["compare", "--law", "paper", "--law", "cbf"];
    args.extend(files.iter().map(String::as_str));
    args.extend(["--out", "rows.jsonl", "--allow-failures"]);
    let output = navsim(dir.path(), &args);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let rows = jsonl_rows(&dir.path().join("rows.jsonl"));
    let table = stdout(&output);
    for law in ["paper", "cbf"] {
        let rows: Vec<&Value> = rows.iter().filter(|row| text(row, "law") == law).collect();
        assert_eq!(rows.len(), files.len());
        let terms: Vec<Option<f64>> = rows.iter().flat_map(|row| spl_terms(row)).collect();
        let known: Vec<f64> = terms.iter().flatten().copied().collect();
        // 2 + 4 + 1 robots with a shortest path; door's 2 among moving obstacles without.
        assert_eq!((known.len(), terms.len() - known.len()), (7, 2), "{law}");
        let spl = known.iter().sum::<f64>() / known.len() as f64;
        let cells = table_line(&table, law);
        assert_eq!(cells[1], "4", "runs count runs, not robots:\n{table}");
        assert_eq!(cells[6], format!("{spl:.3}"), "{law}'s SPL:\n{table}");
        let mut ratios: Vec<f64> = rows
            .iter()
            .flat_map(|row| match row["summary"]["robots"].as_array() {
                Some(robots) => robots.iter().map(|r| r["path_ratio"].as_f64()).collect(),
                None => vec![row["summary"]["path_ratio"].as_f64()],
            })
            .flatten()
            .collect();
        ratios.sort_by(f64::total_cmp);
        assert!(
            ratios.len() >= 2,
            "{law}: the corridor's two robots converge"
        );
        let median = ratios[ratios.len().div_ceil(2) - 1];
        assert_eq!(
            cells[7],
            format!("{median:.3}"),
            "{law}'s ratio median:\n{table}"
        );
        let note = format!("{law}: SPL leaves out 2 robot runs without a shortest path");
        assert!(table.contains(&note), "{table}");
    }
    in_snapshot_dir(|| insta::assert_snapshot!("compare_fleets_and_one_robot", table));
}
