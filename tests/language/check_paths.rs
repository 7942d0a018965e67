//! `navsim check` over many paths: every path is checked whatever fails
//! before it, directories like `batch` takes them, one summary line per
//! valid file, and standard input read with the file size limit.

use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// `navsim check ARGS…` in `dir`, without colour.
fn check_command(dir: &Path, args: &[&str]) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_navsim"));
    command
        .arg("check")
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1");
    command
}

/// `navsim check ARGS…` in `dir` with stdin closed, run to the end.
fn check(dir: &Path, args: &[&str]) -> Output {
    check_command(dir, args)
        .stdin(Stdio::null())
        .output()
        .expect("navsim runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

const VALID: &str = "scenario \"a\" {
  robot point_mass { start = (0, 0) }
  target { center = (10, 0) }
  d_max = 1
  ellipse { center = (5, 3)  axes = (1, 1) }
  ellipse { center = (5, -3)  axes = (1, 1) }
}
";

const INVALID: &str = "scenario \"b\" {
  robot point_mass { start = (0, 0) }
  target { center = (10, 0) }
  d_max = 1
  ellipse { center = (5, 3)  axes = (1, 1)  colour = 2 }
}
";

/// A directory with `a.nav` (valid) and `b.nav` (an unknown property).
fn two_files() -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("a temporary directory");
    std::fs::write(dir.path().join("a.nav"), VALID).expect("a.nav");
    std::fs::write(dir.path().join("b.nav"), INVALID).expect("b.nav");
    dir
}

#[test]
fn a_missing_file_does_not_stop_the_files_after_it() {
    let dir = two_files();
    let output = check(dir.path(), &["a.nav", "missing.nav", "b.nav"]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "the worst status: {stderr}");
    assert!(stderr.contains("missing.nav"), "{stderr}");
    assert!(
        stderr.contains("navsim::unknown_property"),
        "b.nav was checked: {stderr}"
    );
    assert_eq!(text(&output.stdout), "a.nav: ok, 1 scenario, 2 obstacles\n");
}

#[test]
fn an_invalid_file_then_a_valid_one_exits_with_1() {
    let dir = two_files();
    let output = check(dir.path(), &["b.nav", "a.nav"]);
    assert_eq!(output.status.code(), Some(1), "{}", text(&output.stderr));
    assert_eq!(text(&output.stdout), "a.nav: ok, 1 scenario, 2 obstacles\n");
}

#[test]
fn a_directory_is_checked_file_by_file_like_batch_takes_it() {
    let dir = two_files();
    std::fs::create_dir(dir.path().join("deeper")).expect("a subdirectory");
    std::fs::write(dir.path().join("deeper/c.nav"), VALID).expect("c.nav");
    std::fs::write(dir.path().join("notes.txt"), "not a scenario").expect("notes");
    let output = check(dir.path(), &["."]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(!stderr.contains("Is a directory"), "{stderr}");
    assert!(stderr.contains("navsim::unknown_property"), "{stderr}");
    assert_eq!(
        text(&output.stdout),
        "./a.nav: ok, 1 scenario, 2 obstacles\n./deeper/c.nav: ok, 1 scenario, 2 obstacles\n"
    );
}

#[test]
fn a_directory_without_scenarios_is_a_usage_error() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    std::fs::create_dir(dir.path().join("empty")).expect("a directory");
    let output = check(dir.path(), &["empty"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(text(&output.stderr).contains("no .nav files"));
}

#[test]
fn the_summary_counts_scenarios_obstacles_and_warnings() {
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    let output = check(&examples, &["fig1.nav", "sweep_dmax.nav"]);
    assert_eq!(output.status.code(), Some(0), "{}", text(&output.stderr));
    assert_eq!(
        text(&output.stdout),
        "fig1.nav: ok, 1 scenario, 6 obstacles\nsweep_dmax.nav: ok, 3 scenarios, 6 obstacles each\n"
    );
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/warnings");
    let warned = check(&fixtures, &["target_in_sensing_zone.nav"]);
    assert_eq!(warned.status.code(), Some(0));
    assert!(
        text(&warned.stdout).ends_with(", 1 warning\n"),
        "{}",
        text(&warned.stdout)
    );
}

#[test]
fn quiet_prints_nothing_for_valid_files() {
    let dir = two_files();
    let output = check(dir.path(), &["--quiet", "a.nav"]);
    assert_eq!(output.status.code(), Some(0));
    assert!(output.stdout.is_empty(), "{}", text(&output.stdout));
}

/// `yes | navsim check -`: the input never ends, so reading must stop at
/// the size limit and report it, in seconds rather than when memory runs out.
#[test]
fn an_endless_standard_input_stops_at_the_size_limit() {
    let mut child = check_command(Path::new("."), &["-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("navsim starts");
    let mut stdin = child.stdin.take().expect("a stdin pipe");
    // Writes until navsim closes the pipe (the write then fails).
    let feeder = std::thread::spawn(move || {
        let chunk = b"y\n".repeat(32 * 1024);
        while stdin.write_all(&chunk).is_ok() {}
    });
    let started = Instant::now();
    while child
        .try_wait()
        .expect("navsim can be waited for")
        .is_none()
    {
        if started.elapsed() > Duration::from_secs(60) {
            child.kill().expect("navsim can be stopped");
            panic!("navsim still reading an endless stdin after a minute");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let output = child.wait_with_output().expect("navsim's output");
    feeder.join().expect("the feeder ends when the pipe closes");
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("navsim::file_too_large"), "{stderr}");
}

/// `navsim check DIR | head -1`: the reader goes away after one line, and
/// check went on to panic on the broken pipe (exit 101, a backtrace).
#[test]
fn a_reader_that_stops_early_ends_the_output_not_the_program() {
    let dir = tempfile::tempdir().expect("a scratch directory");
    for i in 0..200 {
        std::fs::write(dir.path().join(format!("s{i:03}.nav")), VALID).expect("written");
    }
    let mut child = check_command(dir.path(), &["."])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("navsim runs");
    drop(child.stdout.take());
    let output = child.wait_with_output().expect("navsim ends");
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
