//! Running the `navsim` binary from tests.

use std::path::Path;
use std::process::{Command, Output, Stdio};

/// `navsim ARGS…` run in `dir`, with stdin closed.
pub(crate) fn navsim(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_navsim"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .env("NO_COLOR", "1")
        .output()
        .expect("the navsim binary runs")
}

pub(crate) fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Fails, showing the whole stderr, unless it contains `text`.
pub(crate) fn assert_stderr_contains(output: &Output, text: &str) {
    let stderr = stderr(output);
    assert!(stderr.contains(text), "stderr lacks {text:?}:\n{stderr}");
}

/// Snapshots of this test binary live in `tests/snapshots/`, like every area's.
pub(crate) fn in_snapshot_dir(assertions: impl FnOnce()) {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/snapshots"));
    settings.set_prepend_module_to_snapshot(true);
    settings.bind(assertions);
}

/// `navsim ARGS…` in `dir` with `input` on stdin.
pub(crate) fn navsim_with_stdin(dir: &Path, args: &[&str], input: &str) -> Output {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_navsim"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .env("NO_COLOR", "1")
        .spawn()
        .expect("the navsim binary starts");
    let mut stdin = child.stdin.take().expect("a stdin pipe");
    stdin
        .write_all(input.as_bytes())
        .expect("stdin accepts the input");
    drop(stdin);
    child.wait_with_output().expect("navsim finishes")
}

pub(crate) fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// Writes `text` to `dir/name`, creating parent directories.
pub(crate) fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let path = dir.join(name);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).expect("a directory for the file");
    }
    std::fs::write(&path, text).expect("the file is written");
    path
}

/// The rows of a JSONL file, with `summary.wall_time` (the one field that
/// differs between identical runs) removed.
pub(crate) fn jsonl_rows(path: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(path).expect("the JSONL file exists");
    text.lines()
        .map(|line| {
            let mut row: serde_json::Value = serde_json::from_str(line).expect("each line is JSON");
            if let Some(summary) = row.get_mut("summary").and_then(|s| s.as_object_mut()) {
                assert!(
                    summary.remove("wall_time").is_some(),
                    "a run reports its wall time"
                );
            }
            row
        })
        .collect()
}

/// The directory of the crate, where `examples/` lives.
pub(crate) fn crate_dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A quick scenario that converges (a small ellipse beside the straight path).
pub(crate) fn quick_scenario(name: &str, target_x: f64) -> String {
    format!(
        "scenario \"{name}\" {{
  robot point_mass {{ start = (0, 0) }}
  target {{ center = ({target_x}, 3)  radius = 0.5 }}
  d_max = 1
  ellipse {{ center = (2, 0.2)  axes = (0.5, 0.4) }}
  solver rk4 {{ dt = 0.05  t_max = 300 }}
}}
"
    )
}

/// A robot that would have to move away from the target to pass a long
/// wall: the law cannot do that (dL/dt ≤ 0), so it never converges.
pub(crate) const WALL_SCENARIO: &str = "scenario \"wall\" {
  robot point_mass { start = (0, 0) }
  target { center = (10, 0)  radius = 0.5 }
  d_max = 1
  ellipse \"wall\" { center = (5, 0)  axes = (0.5, 20) }
  solver rk4 { dt = 0.05  t_max = 300 }
}
";

/// The names of the entries of `dir`, sorted.
pub(crate) fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("a directory")
        .map(|entry| {
            entry
                .expect("an entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    names.sort();
    names
}
