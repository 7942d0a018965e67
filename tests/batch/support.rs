//! Running the `navsim` binary from tests.

use std::path::Path;
use std::process::{Command, Output, Stdio};

/// `navsim ARGS…` run in `dir`, with stdin closed.
pub fn navsim(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_navsim"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .env("NO_COLOR", "1")
        .output()
        .expect("the navsim binary runs")
}

pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Snapshots of this test binary live in `tests/snapshots/`, like every area's.
pub fn in_snapshot_dir(assertions: impl FnOnce()) {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/snapshots"));
    settings.set_prepend_module_to_snapshot(true);
    settings.bind(assertions);
}
