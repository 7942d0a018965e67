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
    assert_eq!(summary["outcome"]["name"], "\"wall\"");
    let y = summary["outcome"]["position"][1]
        .as_f64()
        .expect("a position");
    assert!((y + 1.0).abs() < 0.01, "{y}");
}

#[test]
fn invalid_input_exits_1_with_diagnostics() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("broken.nav");
    std::fs::write(
        &path,
        "scenario \"x\" { robot point_mass { start = (0, 0) } ",
    )
    .expect("writes");
    let output = navsim(&["run", path.to_str().expect("UTF-8 path"), "--headless"]);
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
    let csv = stdout(&output);
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("t,x,y,L,dL_dt,eps,speed,min_R,event"));
    let (rows, events): (Vec<Vec<f64>>, Vec<&str>) = lines
        .map(|line| {
            let (numbers, event) = line.rsplit_once(',').expect("an event column");
            let numbers = numbers.split(',').map(|f| f.parse().expect("a number"));
            (numbers.collect(), event)
        })
        .unzip();
    assert!(rows.iter().all(|r| r.len() == 8));
    let named: Vec<&str> = events.iter().copied().filter(|e| !e.is_empty()).collect();
    assert!(named.contains(&"entered_zone:1"), "{named:?}");
    assert!(named.contains(&"entered_target"), "{named:?}");
    assert_eq!(
        named.last(),
        Some(&"converged"),
        "the run ends on its outcome"
    );
    // Every 1000th of about 29 700 steps, plus the zone and target events,
    // plus the last row at the located convergence time.
    assert!((30..60).contains(&rows.len()), "{} rows", rows.len());
    assert!(
        rows.windows(2).all(|w| w[0][0] <= w[1][0]),
        "time goes forward"
    );
    let last = rows.last().expect("rows");
    let distance = (2.0 * last[3]).sqrt();
    assert!((distance - 1e-3).abs() < 1e-9, "{distance}");
    assert!(stderr(&output).contains("converged"));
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
    let csv = stdout(&output);
    assert!(csv.starts_with("t,x,y,L,dL_dt,eps,speed,min_R,r,theta,event\n"));
    for line in csv.lines().skip(1) {
        let (numbers, _event) = line.rsplit_once(',').expect("an event column");
        let fields: Vec<f64> = numbers
            .split(',')
            .map(|f| f.parse().expect("a number"))
            .collect();
        let (x, y, r, theta) = (fields[1], fields[2], fields[8], fields[9]);
        // The end-effector is at (ℓ + r)(cos θ, sin θ) with ℓ = 5.
        assert!(((x * x + y * y).sqrt() - (5.0 + r)).abs() < 1e-9, "{line}");
        assert!((y.atan2(x) - theta).sin().abs() < 1e-9, "{line}");
    }
}
