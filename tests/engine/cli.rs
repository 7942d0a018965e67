//! `navsim run` as a user runs it: exit codes, summaries, `--trajectory -`.

use std::process::{Command, Output};

fn navsim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_navsim"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("navsim runs")
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// `text` written to a file `name` in a fresh temporary directory (kept
/// while the returned guard lives).
fn scenario_file(name: &str, text: &str) -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join(name);
    std::fs::write(&path, text).expect("writes");
    let path = path.to_str().expect("UTF-8 path").to_owned();
    (dir, path)
}

/// Fails unless `text` holds `needle`, showing the start of `text` escaped
/// (it may be a terminal's bytes).
fn assert_contains(text: &str, needle: &str) {
    let opening: String = text.chars().take(300).collect();
    assert!(text.contains(needle), "no {needle:?} in {opening:?}");
}

#[test]
fn a_converging_run_exits_0_with_a_summary() {
    let output = navsim(&["run", "examples/fig1.nav", "--headless"]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let text = stdout(&output);
    for row in [
        "scenario        fig1",
        "outcome         converged at t = ",
        "clearance",
        "lyapunov        L fell monotonically",
    ] {
        assert!(text.contains(row), "missing {row:?} in\n{text}");
    }
}

#[test]
fn a_run_that_does_not_converge_exits_3_and_says_where() {
    let output = navsim(&["run", "examples/trap.nav", "--format", "json"]);
    assert_eq!(output.status.code(), Some(3), "{}", stderr(&output));
    let summary: serde_json::Value = serde_json::from_str(&stdout(&output)).expect("JSON summary");
    assert_eq!(summary["outcome"]["kind"], "collision");
    // One obstacle object everywhere: the label bare, no quotes inside.
    assert_eq!(
        summary["outcome"]["obstacle"],
        serde_json::json!({"kind": "ellipse", "index": 0, "label": "wall", "name": "wall"})
    );
    assert_eq!(
        summary["clearance"]["obstacle"],
        summary["outcome"]["obstacle"]
    );
    // The solver with its settings, as batch rows carry it.
    assert_eq!(
        summary["solver"],
        serde_json::json!({"method": "rk4", "dt": 0.01, "t_max": 100.0, "tolerance": 0.001})
    );
    let y = summary["outcome"]["position"][1]
        .as_f64()
        .expect("a position");
    assert!((y + 1.0).abs() < 0.01, "{y}");
}

#[test]
fn invalid_input_exits_1_with_diagnostics() {
    let (_dir, path) = scenario_file(
        "broken.nav",
        "scenario \"x\" { robot point_mass { start = (0, 0) } ",
    );
    let output = navsim(&["run", &path, "--headless"]);
    assert_eq!(output.status.code(), Some(1));
    assert!(!stderr(&output).is_empty());
    assert!(stdout(&output).is_empty());
}

#[test]
fn usage_and_io_errors_exit_2() {
    let missing = navsim(&["run", "examples/no-such-file.nav"]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(stderr(&missing).contains("no-such-file.nav"));
    let bad_every = navsim(&["run", "examples/fig1.nav", "--every", "0"]);
    assert_eq!(bad_every.status.code(), Some(2));
    let unknown = navsim(&["run", "examples/fig1.nav", "--scenario", "fig"]);
    assert_eq!(unknown.status.code(), Some(2));
    assert!(
        stderr(&unknown).contains("did you mean \"fig1\""),
        "{}",
        stderr(&unknown)
    );
    let unwritable = navsim(&[
        "run",
        "examples/fig1.nav",
        "--trajectory",
        "/no/such/dir/t.csv",
    ]);
    assert_eq!(unwritable.status.code(), Some(2));
}

/// A trajectory CSV: its header and its rows as maps from column to cell.
fn parse_csv(text: &str) -> (Vec<String>, Vec<std::collections::HashMap<String, String>>) {
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .expect("a header")
        .iter()
        .map(str::to_owned)
        .collect();
    let rows = reader
        .records()
        .map(|record| {
            let record = record.expect("a well-formed row");
            header
                .iter()
                .cloned()
                .zip(record.iter().map(str::to_owned))
                .collect()
        })
        .collect();
    (header, rows)
}

fn number(row: &std::collections::HashMap<String, String>, column: &str) -> f64 {
    row[column]
        .parse()
        .unwrap_or_else(|_| panic!("{column} = {:?}", row[column]))
}

#[test]
fn trajectory_to_stdout_is_csv_and_the_summary_moves_to_stderr() {
    let output = navsim(&[
        "run",
        "examples/fig1.nav",
        "--trajectory",
        "-",
        "--every",
        "1000",
    ]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let (header, rows) = parse_csv(&stdout(&output));
    assert_eq!(
        header.join(","),
        "t,x,y,L,dL_dt,eps,speed,min_R,event,obstacle,beta"
    );
    let events: Vec<(&str, &str)> = rows
        .iter()
        .filter(|row| !row["event"].is_empty())
        .map(|row| (row["event"].as_str(), row["obstacle"].as_str()))
        .collect();
    // Obstacles by label, as the messages name them, or by `#index`.
    assert!(
        events.contains(&("entered_sensing_zone", "#1")),
        "{events:?}"
    );
    assert!(
        events.contains(&("entered_sensing_zone", "big")),
        "{events:?}"
    );
    assert!(events.contains(&("entered_target", "")), "{events:?}");
    assert_eq!(
        events.last(),
        Some(&("converged", "")),
        "the run ends on its outcome"
    );
    // Every 1000th of about 29 700 steps, plus the zone and target events,
    // plus the last row at the located convergence time.
    assert!((30..60).contains(&rows.len()), "{} rows", rows.len());
    let times: Vec<f64> = rows.iter().map(|row| number(row, "t")).collect();
    assert!(
        times.windows(2).all(|w| w[0] < w[1]),
        "one row per time, in order"
    );
    // Outside every sensing zone `min_R` is empty, never `inf`.
    assert_eq!(rows[0]["min_R"], "");
    assert!(rows.iter().all(|row| row["min_R"] != "inf"));
    let last = rows.last().expect("rows");
    let distance = (2.0 * number(last, "L")).sqrt();
    assert!((distance - 1e-3).abs() < 1e-9, "{distance}");
    assert!(stderr(&output).contains("converged"));
}

#[test]
fn a_collision_is_one_row_of_the_trajectory_named_like_the_messages() {
    let output = navsim(&["run", "examples/trap.nav", "--trajectory", "-"]);
    assert_eq!(output.status.code(), Some(3), "{}", stderr(&output));
    let (_, rows) = parse_csv(&stdout(&output));
    let times: Vec<f64> = rows.iter().map(|row| number(row, "t")).collect();
    assert!(
        times.windows(2).all(|w| w[0] < w[1]),
        "the final state is written once"
    );
    let last = rows.last().expect("rows");
    assert_eq!(
        (last["event"].as_str(), last["obstacle"].as_str()),
        ("collision", "wall")
    );
    assert!(stderr(&output).contains("collision with \"wall\" at t = 2.9149"));
}

#[test]
fn every_t_samples_uniform_times_from_the_dense_output() {
    for file in ["examples/dopri5.nav", "examples/fig1.nav"] {
        let output = navsim(&["run", file, "--trajectory", "-", "--every-t", "0.5"]);
        assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
        let (_, rows) = parse_csv(&stdout(&output));
        let samples: Vec<f64> = rows
            .iter()
            .filter(|row| row["event"].is_empty())
            .map(|row| number(row, "t"))
            .collect();
        let (last, grid) = samples.split_last().expect("samples");
        for (k, t) in grid.iter().enumerate() {
            assert!(
                (t - 0.5 * k as f64).abs() < 1e-12,
                "{file}: sample {k} at t = {t}"
            );
        }
        assert!(
            *last > grid.last().copied().unwrap_or_default(),
            "{file}: the final state last"
        );
        // The interpolated states lie on the path: L = ½ ‖x − e‖² holds.
        for row in &rows {
            let (x, y) = (number(row, "x") - 25.0, number(row, "y") - 25.0);
            assert!(
                (0.5 * (x * x + y * y) - number(row, "L")).abs() < 1e-9,
                "{row:?}"
            );
        }
    }
    let conflicting = navsim(&[
        "run",
        "examples/fig1.nav",
        "--trajectory",
        "-",
        "--every",
        "2",
        "--every-t",
        "1",
    ]);
    assert_eq!(conflicting.status.code(), Some(2));
    let zero = navsim(&[
        "run",
        "examples/fig1.nav",
        "--trajectory",
        "-",
        "--every-t",
        "0",
    ]);
    assert_eq!(zero.status.code(), Some(2));
    assert!(stderr(&zero).contains("positive time"), "{}", stderr(&zero));
    let flood = navsim(&[
        "run",
        "examples/fig1.nav",
        "--trajectory",
        "-",
        "--every-t",
        "1e-9",
    ]);
    assert_eq!(flood.status.code(), Some(2));
    assert_contains(&stderr(&flood), "would write 2e12 rows");
}

#[test]
fn every_t_samples_each_robot_of_a_fleet_at_uniform_times() {
    let output = navsim(&[
        "run",
        "examples/robots/corridor.nav",
        "--trajectory",
        "-",
        "--every-t",
        "5",
    ]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let (header, rows) = parse_csv(&stdout(&output));
    assert_eq!(header[..2], ["robot", "t"]);
    let mut rows_after = Vec::new();
    for robot in ["east", "west"] {
        let own: Vec<_> = rows.iter().filter(|row| row["robot"] == robot).collect();
        let (last, rest) = own.split_last().expect("rows");
        let samples: Vec<f64> = rest
            .iter()
            .filter(|row| row["event"].is_empty())
            .map(|row| number(row, "t"))
            .collect();
        // t = 0, 5, …: every instant up to the last, then the final state.
        let final_t = number(last, "t");
        assert_eq!(
            samples.len(),
            (final_t / 5.0).floor() as usize + 1,
            "{robot}"
        );
        for (k, t) in samples.iter().enumerate() {
            assert_eq!(*t, 5.0 * k as f64, "{robot}: sample {k}");
        }
        // Parked where it converged: the rows after hold that point.
        let converged = own
            .iter()
            .position(|row| row["event"] == "converged")
            .expect("converged");
        let point =
            |row: &&std::collections::HashMap<String, String>| (number(row, "x"), number(row, "y"));
        rows_after.push(own.len() - converged - 1);
        assert!(own[converged..]
            .iter()
            .all(|row| point(row) == point(&own[converged])));
    }
    // The robot that converged first was held on; the run ended at the
    // other's convergence, its final state in that row.
    rows_after.sort();
    assert!(rows_after[0] == 0 && rows_after[1] > 0, "{rows_after:?}");
    let flood = navsim(&[
        "run",
        "examples/robots/corridor.nav",
        "--trajectory",
        "-",
        "--every-t",
        "1e-9",
    ]);
    assert_eq!(flood.status.code(), Some(2));
    // A row per robot and instant: 2 × 300 / 1e-9.
    assert_contains(&stderr(&flood), "would write 6e11 rows");
}

#[test]
fn the_arm_trajectory_has_joint_columns() {
    let output = navsim(&[
        "run",
        "examples/fig4_rp_arm.nav",
        "--trajectory",
        "-",
        "--every",
        "5000",
    ]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let (header, rows) = parse_csv(&stdout(&output));
    assert_eq!(
        header.join(","),
        "t,x,y,L,dL_dt,eps,speed,min_R,r,theta,event,obstacle,beta"
    );
    for row in &rows {
        let (x, y) = (number(row, "x"), number(row, "y"));
        let (r, theta) = (number(row, "r"), number(row, "theta"));
        // The end-effector is at (ℓ + r)(cos θ, sin θ) with ℓ = 5.
        assert!(((x * x + y * y).sqrt() - (5.0 + r)).abs() < 1e-9, "{row:?}");
        assert!((y.atan2(x) - theta).sin().abs() < 1e-9, "{row:?}");
    }
    assert!(rows.iter().any(|row| row["obstacle"] == "link"));
}

/// `navsim run ARGS` with a terminal on standard output (through
/// `script`, which gives the command a pseudo-terminal), killed after
/// `seconds`; `None` when `script` is not installed.
fn navsim_on_a_terminal(args: &str, dir: &std::path::Path, seconds: u64) -> Option<Output> {
    if Command::new("script").arg("--version").output().is_err() {
        println!("skipped: `script` (util-linux) is not installed");
        return None;
    }
    let command = format!("{} {args}", env!("CARGO_BIN_EXE_navsim"));
    let output = Command::new("timeout")
        .arg(seconds.to_string())
        .args(["script", "-qec", &command, "/dev/null"])
        .current_dir(dir)
        .stdin(std::process::Stdio::null())
        .output()
        .expect("script runs");
    Some(output)
}

#[test]
fn on_a_terminal_an_output_flag_implies_headless() {
    let dir = tempfile::tempdir().expect("temp dir");
    let example = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/trap.nav");
    let Some(output) =
        navsim_on_a_terminal(&format!("run {example} --trajectory t.csv"), dir.path(), 20)
    else {
        return;
    };
    // Before the fix the terminal view opened (and waited for a key, until
    // `timeout` killed it: 124), writing nothing.
    assert_contains(&stdout(&output), "collision with \"wall\"");
    assert_eq!(output.status.code(), Some(3));
    let csv = std::fs::read_to_string(dir.path().join("t.csv")).expect("the trajectory is written");
    assert!(csv.starts_with("t,x,y,"), "{csv}");
    let Some(json) = navsim_on_a_terminal(&format!("run {example} --format json"), dir.path(), 20)
    else {
        return;
    };
    assert_contains(&stdout(&json), "\"kind\": \"collision\"");
    assert_eq!(json.status.code(), Some(3));
}

#[test]
fn every_without_a_trajectory_is_a_usage_error() {
    for flag in ["--every", "--every-t"] {
        let output = navsim(&["run", "examples/fig1.nav", flag, "10"]);
        assert_eq!(output.status.code(), Some(2), "{flag}");
        assert_contains(&stderr(&output), "--trajectory");
    }
}

#[test]
fn leaving_a_written_workspace_is_a_warning_with_time_and_place() {
    let file = "tests/fixtures/runs/leaves_workspace.nav";
    let text = navsim(&["run", file, "--headless"]);
    assert_eq!(text.status.code(), Some(0), "a warning, not an outcome");
    let summary = stdout(&text);
    assert!(
        summary.contains("outcome         converged at t = "),
        "{summary}"
    );
    assert!(
        summary.contains("warning         left the workspace at t = 6.09896, (4.08185, 1)"),
        "{summary}"
    );
    let json = navsim(&["run", file, "--format", "json"]);
    let value: serde_json::Value = serde_json::from_str(&stdout(&json)).expect("JSON summary");
    let exit = &value["left_workspace"];
    assert!(
        (exit["t"].as_f64().expect("a time") - 6.09896).abs() < 1e-5,
        "{exit}"
    );
    assert!(
        (exit["position"][1].as_f64().expect("a place") - 1.0).abs() < 1e-6,
        "{exit}"
    );
    // A run that stays inside says nothing of the kind.
    let inside = navsim(&["run", "examples/fig1.nav", "--format", "json"]);
    let value: serde_json::Value = serde_json::from_str(&stdout(&inside)).expect("JSON summary");
    assert!(value["left_workspace"].is_null());
}

#[test]
fn a_sweep_of_ten_thousand_instances_is_named_in_one_short_line() {
    let (_dir, path) = scenario_file(
        "sweep.nav",
        "scenario \"s\" {\n  sweep i in 1..10000 step 1\n  robot point_mass { start = (0, 0) }\n  target { center = (10 + i, 0) }\n  d_max = 1\n}\n",
    );
    let path = path.as_str();
    let output = navsim(&["run", path, "--headless"]);
    assert_eq!(output.status.code(), Some(2));
    let message = stderr(&output);
    assert!(message.len() < 400, "{} bytes: {message}", message.len());
    assert!(message.contains("has 10000 scenarios"), "{message}");
    assert!(message.contains("… and 9990 more"), "{message}");
    // A script gets every name.
    let json = navsim(&["run", path, "--format", "json"]);
    assert_eq!(json.status.code(), Some(2));
    let value: serde_json::Value = serde_json::from_str(&stdout(&json)).expect("JSON list");
    let names = value["scenarios"].as_array().expect("the names");
    assert_eq!(names.len(), 10_000);
    assert_eq!(names[9999], "s[i=10000]");
}
