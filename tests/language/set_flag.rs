//! `--set` on `check`, `compile`, `run` and `plot`, through the real binary:
//! the same semantics and diagnostics as on `batch`.

use super::cli::{code, navsim};

const FIG1: &str = "examples/fig1.nav";

pub(super) fn stderr(output: &std::process::Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// A bad `--set` is a usage error (exit 2) whose diagnostic quotes the
/// `--set` text, on every subcommand that compiles a file.
#[test]
fn a_bad_override_is_a_usage_error_quoting_the_override_on_every_subcommand() {
    let plot_out = tempfile::tempdir().expect("a temporary directory");
    let svg = plot_out.path().join("fig1.svg");
    let svg = svg.to_str().expect("a UTF-8 path");
    for command in [
        vec!["check", FIG1],
        vec!["compile", FIG1],
        vec!["run", "--headless", FIG1],
        vec!["plot", FIG1, "-o", svg],
    ] {
        for bad in ["d_max=-1", "d_max=((", "dmax=2"] {
            let mut args = command.clone();
            args.extend(["--set", bad]);
            let output = navsim(&args, None);
            let text = stderr(&output);
            assert_eq!(code(&output), 2, "{args:?}: {text}");
            assert!(text.contains("[--set:1:"), "{args:?}: {text}");
            assert!(text.contains(bad), "{args:?}: {text}");
        }
    }
}

#[test]
fn compile_applies_an_override() {
    let output = navsim(&["compile", FIG1, "--set", "d_max=2.5"], None);
    assert_eq!(code(&output), 0, "{}", stderr(&output));
    let model: serde_json::Value = serde_json::from_slice(&output.stdout).expect("JSON");
    assert_eq!(model["scenarios"][0]["d_max"], 2.5);
}

#[test]
fn check_and_run_apply_an_override() {
    let output = navsim(&["check", FIG1, "--set", "robot.speed=2"], None);
    assert_eq!(code(&output), 0, "{}", stderr(&output));
    // Ten simulated seconds are too few to cross the field: the override
    // of `t_max` is what makes this run stop early.
    let output = navsim(
        &[
            "run",
            "--headless",
            FIG1,
            "--set",
            "solver.t_max=10",
            "--format",
            "json",
        ],
        None,
    );
    assert_eq!(code(&output), 3, "{}", stderr(&output));
    let summary = String::from_utf8_lossy(&output.stdout);
    assert!(summary.contains("timeout"), "{summary}");
}

#[test]
fn plot_applies_an_override() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let svg = dir.path().join("fig1.svg");
    let svg = svg.to_str().expect("a UTF-8 path");
    let output = navsim(&["plot", FIG1, "-o", svg, "--set", "solver.t_max=10"], None);
    assert_eq!(code(&output), 0, "{}", stderr(&output));
    assert!(std::fs::metadata(svg).is_ok_and(|m| m.len() > 0));
}

/// The defect of issue 10, item 3: `batch --set d_max=3` on `d_max = d`
/// with `d` swept ran every instance with 3 under the names `d=0.5`, ….
#[test]
fn batch_refuses_an_override_that_defeats_a_sweep_and_pins_a_swept_name() {
    let sweep = "examples/sweep_dmax.nav";
    let output = navsim(&["batch", sweep, "--set", "d_max=3"], None);
    let text = stderr(&output);
    assert_eq!(code(&output), 2, "{text}");
    assert!(text.contains("navsim::override_defeats_sweep"), "{text}");
    assert!(
        text.contains("sweep d in [0.5, 1, 1.5]"),
        "the note quotes the sweep: {text}"
    );
    let dir = tempfile::tempdir().expect("a temporary directory");
    let rows = dir.path().join("rows.jsonl");
    let rows = rows.to_str().expect("a UTF-8 path");
    let output = navsim(
        &[
            "batch",
            sweep,
            "--set",
            "d=1",
            "--set",
            "solver.t_max=1",
            "--out",
            rows,
            "--allow-failures",
        ],
        None,
    );
    assert_eq!(code(&output), 0, "{}", stderr(&output));
    let written = std::fs::read_to_string(rows).expect("rows written");
    let names: Vec<String> = written
        .lines()
        .map(|line| {
            let row: serde_json::Value = serde_json::from_str(line).expect("a JSON row");
            row["scenario"].as_str().unwrap_or_default().to_owned()
        })
        .collect();
    assert_eq!(names, vec!["fig1_sweep[d=1]"]);
}
