//! `navsim batch`: outputs, order, invalid inputs, overrides, shards, exit codes.

use std::collections::BTreeSet;
use std::path::Path;

use serde_json::Value;

use crate::support::{
    assert_stderr_contains, crate_dir, in_snapshot_dir, jsonl_rows, navsim, navsim_with_stdin,
    quick_scenario, stderr, stdout, write, WALL_SCENARIO,
};

/// A directory of small scenarios: `count` files of `per_file` scenarios each.
fn quick_batch(dir: &Path, count: usize, per_file: usize) {
    for file in 0..count {
        let text: String = (0..per_file)
            .map(|i| {
                quick_scenario(
                    &format!("q{file}_{i}"),
                    3.0 + (file * per_file + i) as f64 * 0.25,
                )
            })
            .collect();
        write(dir, &format!("in/f{file}.nav"), &text);
    }
}

fn field<'a>(row: &'a Value, name: &str) -> &'a Value {
    row.get(name)
        .unwrap_or_else(|| panic!("row without `{name}`: {row}"))
}

/// The Markdown table minus its `wall ms` column, the one that varies.
fn without_wall_column(markdown: &str) -> String {
    let header = markdown.lines().next().expect("a header line");
    let wall = header
        .split('|')
        .position(|cell| cell.trim() == "wall ms")
        .expect("a wall ms column");
    markdown
        .lines()
        .map(|line| {
            if line.starts_with('|') {
                let cells: Vec<&str> = line.split('|').collect();
                let kept: Vec<&str> = cells
                    .iter()
                    .enumerate()
                    .filter(|(index, _)| *index != wall)
                    .map(|(_, cell)| *cell)
                    .collect();
                kept.join("|")
            } else {
                line.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn the_examples_batch_into_a_stable_table() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let table = dir.path().join("examples.md");
    let table_arg = table.to_str().expect("a UTF-8 path");
    let output = navsim(
        crate_dir(),
        &[
            "batch",
            "examples",
            "--markdown",
            table_arg,
            "--allow-failures",
        ],
    );
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let markdown = std::fs::read_to_string(&table).expect("the table was written");
    in_snapshot_dir(|| insta::assert_snapshot!("examples_table", without_wall_column(&markdown)));
}

#[test]
fn rows_are_the_same_and_in_the_same_order_on_one_or_two_threads() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    quick_batch(dir.path(), 3, 2);
    write(dir.path(), "in/wall.nav", WALL_SCENARIO);
    let run = |jobs: &str| {
        let out = format!("jobs{jobs}.jsonl");
        let output = navsim(dir.path(), &["batch", "in", "--jobs", jobs, "--out", &out]);
        assert_eq!(
            output.status.code(),
            Some(3),
            "the wall never converges: {}",
            stderr(&output)
        );
        jsonl_rows(&dir.path().join(out))
    };
    let one = run("1");
    assert_eq!(one.len(), 7);
    let runs: Vec<u64> = one
        .iter()
        .map(|row| field(row, "run").as_u64().unwrap_or(99))
        .collect();
    assert_eq!(runs, (0..7).collect::<Vec<_>>());
    assert_eq!(one, run("2"));
    let files: Vec<&str> = one
        .iter()
        .map(|row| field(row, "file").as_str().unwrap_or(""))
        .collect();
    assert_eq!(
        files,
        [
            "in/f0.nav",
            "in/f0.nav",
            "in/f1.nav",
            "in/f1.nav",
            "in/f2.nav",
            "in/f2.nav",
            "in/wall.nav"
        ]
    );
}

#[test]
fn an_invalid_file_gets_diagnostics_and_a_row_while_the_rest_still_runs() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    write(dir.path(), "in/a.nav", &quick_scenario("a", 3.0));
    write(
        dir.path(),
        "in/b.nav",
        "scenario \"b\" {\n  robot point_mass { strat = (0, 0) }\n}\n",
    );
    write(dir.path(), "in/c.nav", &quick_scenario("c", 3.5));
    let output = navsim(
        dir.path(),
        &["batch", "in", "--out", "rows.jsonl", "--csv", "rows.csv"],
    );
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    assert_stderr_contains(&output, "in/b.nav");
    // The diagnostic names the bad property.
    assert_stderr_contains(&output, "strat");
    let rows = jsonl_rows(&dir.path().join("rows.jsonl"));
    let statuses: Vec<&str> = rows
        .iter()
        .map(|row| field(row, "status").as_str().unwrap_or(""))
        .collect();
    assert_eq!(statuses[1], "invalid");
    assert_ne!(statuses[0], "invalid");
    assert_ne!(statuses[2], "invalid");
    assert_eq!(field(&rows[1], "scenario"), &Value::Null);
    let csv = std::fs::read_to_string(dir.path().join("rows.csv")).expect("the CSV was written");
    assert_eq!(csv.lines().count(), 4, "a header and three records:\n{csv}");
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .expect("the directory lists")
        .filter_map(|entry| entry.ok())
        .filter(|entry| entry.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn stdin_is_read_for_a_dash_and_the_table_goes_to_stdout() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let output = navsim_with_stdin(dir.path(), &["batch", "-"], &quick_scenario("piped", 3.0));
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let table = stdout(&output);
    let row = table
        .lines()
        .find(|line| line.contains("piped"))
        .expect("a row for the scenario");
    assert!(
        row.starts_with("<stdin>") && row.contains("converged"),
        "{table}"
    );
    assert!(table.contains("1 row: 1 converged"), "{table}");
}

#[test]
fn set_overrides_every_scenario_and_changes_what_is_run() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    quick_batch(dir.path(), 1, 2);
    let rows_with = |sets: &[&str]| {
        let mut args = vec!["batch", "in", "--out", "rows.jsonl"];
        args.extend_from_slice(sets);
        let output = navsim(dir.path(), &args);
        assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
        jsonl_rows(&dir.path().join("rows.jsonl"))
    };
    let plain = rows_with(&[]);
    let changed = rows_with(&["--set", "solver.dt=0.02", "--set", "d_max=0.5"]);
    for (before, after) in plain.iter().zip(&changed) {
        assert_eq!(before["solver"]["dt"], 0.05);
        assert_eq!(after["solver"]["dt"], 0.02);
        assert_ne!(before["scenario_hash"], after["scenario_hash"]);
        assert!(
            after["summary"]["stats"]["steps"].as_u64()
                > before["summary"]["stats"]["steps"].as_u64()
        );
    }
}

#[test]
fn set_with_an_unknown_name_or_a_bad_value_is_an_error() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    quick_batch(dir.path(), 1, 1);
    let unknown = navsim(dir.path(), &["batch", "in", "--set", "dmax=2"]);
    assert_ne!(unknown.status.code(), Some(0));
    assert_stderr_contains(&unknown, "d_max");
    let malformed = navsim(dir.path(), &["batch", "in", "--set", "d_max"]);
    assert_eq!(malformed.status.code(), Some(2), "{}", stderr(&malformed));
    let not_a_number = navsim(dir.path(), &["batch", "in", "--set", "d_max=(("]);
    assert_eq!(
        not_a_number.status.code(),
        Some(2),
        "{}",
        stderr(&not_a_number)
    );
}

#[test]
fn three_shards_cover_every_run_exactly_once() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    quick_batch(dir.path(), 2, 3);
    write(dir.path(), "in/z_invalid.nav", "scenario {");
    let whole = {
        let output = navsim(dir.path(), &["batch", "in", "--out", "whole.jsonl"]);
        assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
        jsonl_rows(&dir.path().join("whole.jsonl"))
    };
    assert_eq!(whole.len(), 7);
    let mut merged = Vec::new();
    let mut seen = BTreeSet::new();
    for shard in ["1/3", "2/3", "3/3"] {
        let out = format!("shard{}.jsonl", &shard[..1]);
        let output = navsim(
            dir.path(),
            &["batch", "in", "--shard", shard, "--out", &out],
        );
        assert!(
            matches!(output.status.code(), Some(0 | 1)),
            "{}",
            stderr(&output)
        );
        for row in jsonl_rows(&dir.path().join(out)) {
            let run = field(&row, "run").as_u64().expect("a run number");
            assert!(seen.insert(run), "run {run} in two shards");
            merged.push(row);
        }
    }
    merged.sort_by_key(|row| field(row, "run").as_u64());
    assert_eq!(merged, whole);
    let bad = navsim(dir.path(), &["batch", "in", "--shard", "0/3"]);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn paths_that_name_no_scenario_are_usage_errors() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    std::fs::create_dir(dir.path().join("empty")).expect("an empty directory");
    let empty = navsim(dir.path(), &["batch", "empty"]);
    assert_eq!(empty.status.code(), Some(2));
    assert_stderr_contains(&empty, "no .nav files");
    let missing = navsim(dir.path(), &["batch", "missing.nav"]);
    assert_eq!(missing.status.code(), Some(2));
    assert_stderr_contains(&missing, "missing.nav");
    write(dir.path(), "ok.nav", &quick_scenario("ok", 3.0));
    let unwritable = navsim(
        dir.path(),
        &["batch", "ok.nav", "--out", "no/such/dir/rows.jsonl"],
    );
    assert_eq!(unwritable.status.code(), Some(2), "{}", stderr(&unwritable));
}

#[test]
fn a_run_that_fails_exits_3_unless_failures_are_allowed() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    write(dir.path(), "wall.nav", WALL_SCENARIO);
    let output = navsim(dir.path(), &["batch", "wall.nav", "--out", "-"]);
    assert_eq!(output.status.code(), Some(3), "{}", stderr(&output));
    let row: Value = serde_json::from_str(stdout(&output).trim()).expect("one JSON row on stdout");
    assert_ne!(row["status"], "converged");
    assert_eq!(row["navsim_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(row["scenario_hash"].as_str().map(str::len), Some(16));
    let allowed = navsim(dir.path(), &["batch", "wall.nav", "--allow-failures"]);
    assert_eq!(allowed.status.code(), Some(0), "{}", stderr(&allowed));
}

#[test]
fn ctrl_c_writes_the_rows_that_finished_and_exits_130() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    write(dir.path(), "in/a_quick.nav", &quick_scenario("quick", 3.0));
    // Far too many steps to finish before the interrupt.
    write(
        dir.path(),
        "in/b_endless.nav",
        "scenario \"endless\" {\n  robot point_mass { start = (0, 0) }\n  target { center = (1000, 0) }\n  d_max = 1\n  solver rk4 { dt = 0.00001  t_max = 100000  tolerance = 1e-9 }\n}\n",
    );
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_navsim"))
        .args(["batch", "in", "--jobs", "1", "--out", "rows.jsonl"])
        .current_dir(dir.path())
        .stdin(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("navsim starts");
    let rows = dir.path().join("rows.jsonl");
    let partial = dir.path().join(format!(".rows.jsonl.{}.tmp", child.id()));
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(20);
    while std::fs::read_to_string(&partial).map_or(true, |text| text.is_empty()) {
        assert!(
            std::time::Instant::now() < deadline,
            "the quick row never appeared"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let sent = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(sent.success());
    let output = child.wait_with_output().expect("navsim stops");
    assert_eq!(output.status.code(), Some(130), "{}", stderr(&output));
    let written = jsonl_rows(&rows);
    assert_eq!(written.len(), 1, "only the quick run had finished");
    assert_eq!(written[0]["scenario"], "quick");
    assert!(
        !partial.exists(),
        "the temporary file was renamed into place"
    );
}

#[test]
fn every_sweep_instance_is_a_row_carrying_its_values() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let swept = quick_scenario("swept", 3.0)
        .replace(
            "{\n  robot",
            "{\n  sweep m in [0.5, 1.5]\n  sweep s in [1, 2]\n  robot",
        )
        .replace("start = (0, 0)", "start = (0, 0)  speed = s")
        .replace("d_max = 1", "d_max = m");
    write(dir.path(), "sweep.nav", &swept);
    let output = navsim(
        dir.path(),
        &[
            "batch",
            "sweep.nav",
            "--out",
            "rows.jsonl",
            "--csv",
            "rows.csv",
        ],
    );
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let rows = jsonl_rows(&dir.path().join("rows.jsonl"));
    let names: Vec<&str> = rows
        .iter()
        .map(|row| row["scenario"].as_str().unwrap_or(""))
        .collect();
    assert_eq!(
        names,
        [
            "swept[m=0.5,s=1]",
            "swept[m=0.5,s=2]",
            "swept[m=1.5,s=1]",
            "swept[m=1.5,s=2]"
        ]
    );
    assert_eq!(rows[1]["sweep"], serde_json::json!({"m": 0.5, "s": 2.0}));
    let csv = std::fs::read_to_string(dir.path().join("rows.csv")).expect("the CSV was written");
    assert!(csv.contains(",m=1.5;s=1,"), "{csv}");
}

#[test]
fn a_row_says_when_the_robot_left_its_workspace_and_carries_one_solver_schema() {
    let dir = tempfile::tempdir().expect("temp dir");
    let fixture = crate_dir().join("tests/fixtures/runs/leaves_workspace.nav");
    let fixture = fixture.to_str().expect("UTF-8 path");
    let output = navsim(
        dir.path(),
        &["batch", fixture, "--out", "rows.jsonl", "--csv", "rows.csv"],
    );
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let rows = jsonl_rows(&dir.path().join("rows.jsonl"));
    let row = &rows[0];
    assert_eq!(
        field(row, "status"),
        "converged",
        "a warning, not an outcome"
    );
    let detail = field(row, "detail").as_str().expect("a detail");
    assert!(
        detail.contains("; warning: left the workspace at t = 6.09896, (4.08185, 1)"),
        "{detail}"
    );
    let summary = field(row, "summary");
    assert!(summary["left_workspace"]["t"].is_number(), "{summary}");
    // `run --format json` and batch rows write the same summary.
    assert_eq!(field(row, "solver"), &summary["solver"]);
    let mut reader = csv::Reader::from_path(dir.path().join("rows.csv")).expect("the CSV");
    let header = reader.headers().expect("a header").clone();
    let column = header
        .iter()
        .position(|name| name == "left_workspace_t")
        .expect("a left_workspace_t column");
    let record = reader.records().next().expect("a record").expect("parses");
    let t: f64 = record[column].parse().expect("a time");
    assert!((t - 6.09896).abs() < 1e-5, "{t}");
}
