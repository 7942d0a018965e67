//! `--watch` without the view: the real binary follows a file while the
//! test edits it, in place and by an editor's atomic save (a temporary file
//! renamed over it), and ends it with Ctrl-C. Every wait polls with a
//! generous deadline, so a loaded machine is slow, never a failure.

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::thread::sleep;
use std::time::{Duration, Instant};

use crate::support::{watched_source, BROKEN_SOURCE};

/// How long any one wait may last.
const PATIENCE: Duration = Duration::from_secs(60);

/// The binary running in the background, its output collected as it comes.
struct Watching {
    child: Child,
    stdout: Arc<Mutex<Vec<String>>>,
    stderr: Arc<Mutex<Vec<String>>>,
}

impl Watching {
    fn start(args: &[&str]) -> Watching {
        let mut child = Command::new(env!("CARGO_BIN_EXE_navsim"))
            .args(args)
            .env("NO_COLOR", "1")
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("navsim starts");
        let stdout = collect(child.stdout.take().expect("piped"));
        let stderr = collect(child.stderr.take().expect("piped"));
        Watching {
            child,
            stdout,
            stderr,
        }
    }

    /// Waits until the lines of `stream` satisfy `ready`; they then.
    fn wait_for(
        &self,
        stream: &Arc<Mutex<Vec<String>>>,
        ready: impl Fn(&[String]) -> bool,
    ) -> Vec<String> {
        let deadline = Instant::now() + PATIENCE;
        loop {
            let lines = stream.lock().expect("not poisoned").clone();
            if ready(&lines) || Instant::now() > deadline {
                return lines;
            }
            sleep(Duration::from_millis(100));
        }
    }

    fn stdout_until(&self, what: &str, ready: impl Fn(&[String]) -> bool) -> Vec<String> {
        let lines = self.wait_for(&self.stdout, &ready);
        assert!(ready(&lines), "{what}; stdout:\n{}", lines.join("\n"));
        lines
    }

    fn stderr_until(&self, what: &str, needle: &str) -> Vec<String> {
        let ready = |lines: &[String]| lines.iter().any(|line| line.contains(needle));
        let lines = self.wait_for(&self.stderr, ready);
        assert!(ready(&lines), "{what}; stderr:\n{}", lines.join("\n"));
        lines
    }

    /// Ctrl-C from outside; the exit status.
    fn interrupt(mut self) -> Option<i32> {
        let pid = self.child.id().to_string();
        let sent = Command::new("kill").args(["-INT", &pid]).status();
        assert!(sent.is_ok_and(|status| status.success()), "kill -INT");
        let deadline = Instant::now() + PATIENCE;
        loop {
            if let Some(status) = self.child.try_wait().expect("wait") {
                return status.code();
            }
            assert!(Instant::now() < deadline, "navsim ends on Ctrl-C");
            sleep(Duration::from_millis(100));
        }
    }
}

impl Drop for Watching {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Lines of `source` gathered on a thread as they come.
fn collect(source: impl Read + Send + 'static) -> Arc<Mutex<Vec<String>>> {
    let lines = Arc::new(Mutex::new(Vec::new()));
    let sink = Arc::clone(&lines);
    std::thread::spawn(move || {
        for line in BufReader::new(source).lines().map_while(Result::ok) {
            sink.lock().expect("not poisoned").push(line);
        }
    });
    lines
}

/// An editor's atomic save: the new text written to a temporary file in
/// the same directory, then renamed over the file.
fn save_atomically(file: &Path, text: &str) {
    let temporary = file.with_extension("nav.swp");
    std::fs::write(&temporary, text).expect("write the temporary file");
    std::fs::rename(&temporary, file).expect("rename it over the file");
}

/// The scenarios named by the JSON summaries on `lines`, each a whole object.
fn scenarios_of(lines: &[String]) -> Vec<String> {
    lines
        .iter()
        .map(|line| {
            let summary: serde_json::Value = serde_json::from_str(line)
                .unwrap_or_else(|error| panic!("one JSON object per line ({error}): {line}"));
            summary["scenario"].as_str().expect("a scenario").to_owned()
        })
        .collect()
}

/// `navsim run FILE --headless --watch` and `more` arguments on a new file
/// holding scenario `one`; the directory and the file too.
fn run_watching(more: &[&str]) -> (tempfile::TempDir, PathBuf, Watching) {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("watched.nav");
    std::fs::write(&file, watched_source("one")).expect("write");
    let path = file.to_str().expect("a UTF-8 path");
    let mut args = vec!["run", path, "--headless", "--watch"];
    args.extend(more);
    let navsim = Watching::start(&args);
    (dir, file, navsim)
}

#[test]
fn headless_watch_prints_a_summary_per_save_and_diagnostics_for_a_bad_one() {
    let (_dir, file, navsim) = run_watching(&["--format", "json"]);
    navsim.stdout_until("the first run's summary", |lines| lines.len() == 1);

    std::fs::write(&file, BROKEN_SOURCE).expect("write");
    navsim.stderr_until("the bad edit's diagnostics", "radius");

    save_atomically(&file, &watched_source("two"));
    navsim.stdout_until("a summary after the atomic save", |lines| lines.len() == 2);

    std::fs::write(&file, watched_source("three")).expect("write");
    let lines = navsim.stdout_until("a summary after the edit in place", |lines| {
        lines.len() == 3
    });
    assert_eq!(scenarios_of(&lines), ["one", "two", "three"]);

    std::fs::remove_file(&file).expect("remove");
    navsim.stderr_until("the deletion is said", "is missing; watching for it");
    std::fs::write(&file, watched_source("four")).expect("write");
    let lines = navsim.stdout_until("it runs again when it is back", |lines| lines.len() == 4);
    assert_eq!(scenarios_of(&lines)[3], "four");
    assert_eq!(navsim.interrupt(), Some(130), "Ctrl-C ends it with 130");
}

#[test]
fn headless_watch_text_summaries_stand_apart() {
    let (_dir, file, navsim) = run_watching(&[]);
    let scenario_lines = |lines: &[String]| {
        lines
            .iter()
            .filter(|line| line.starts_with("scenario"))
            .count()
    };
    navsim.stdout_until("the first summary", |lines| scenario_lines(lines) == 1);
    save_atomically(&file, &watched_source("two"));
    let lines = navsim.stdout_until("the second", |lines| scenario_lines(lines) == 2);
    let second = lines
        .iter()
        .position(|line| line.starts_with("scenario") && line.ends_with("two"))
        .expect("the second summary names its scenario");
    assert_eq!(lines[second - 1], "", "a blank line before it");
}

#[test]
fn batch_watch_runs_again_only_the_file_that_changed() {
    let dir = tempfile::tempdir().expect("temp dir");
    for name in ["a", "b"] {
        let file = dir.path().join(format!("{name}.nav"));
        std::fs::write(file, watched_source(name)).expect("write");
    }
    let path = dir.path().to_str().expect("a UTF-8 path");
    let navsim = Watching::start(&["batch", path, "--watch", "--out", "-"]);
    let rows = |lines: &[String]| scenarios_of(lines);
    navsim.stdout_until("both files' rows", |lines| lines.len() == 2);
    navsim.stderr_until("the watch begins", "watching 2 files");

    save_atomically(&dir.path().join("b.nav"), &watched_source("b2"));
    let lines = navsim.stdout_until("the changed file's row", |lines| lines.len() == 3);
    let mut first_two = rows(&lines[..2]);
    first_two.sort();
    assert_eq!(first_two, ["a", "b"]);
    assert_eq!(rows(&lines[2..]), ["b2"], "only b.nav ran again");
    assert_eq!(navsim.interrupt(), Some(130));
}

#[test]
fn watch_refuses_standard_input_and_batch_file_outputs() {
    let refused = |args: &[&str]| {
        let output = Command::new(env!("CARGO_BIN_EXE_navsim"))
            .args(args)
            .stdin(Stdio::null())
            .output()
            .expect("navsim runs");
        (
            output.status.code(),
            String::from_utf8_lossy(&output.stderr).into_owned(),
        )
    };
    let (code, stderr) = refused(&["run", "-", "--headless", "--watch"]);
    assert_eq!(code, Some(2));
    assert!(stderr.contains("standard input"), "{stderr}");
    let (code, stderr) = refused(&["batch", "examples", "--watch", "--out", "rows.jsonl"]);
    assert_eq!(code, Some(2));
    assert!(stderr.contains("--out -"), "{stderr}");
    // A file missing at the start is a typo, not a file about to appear:
    // refused at once as without --watch, instead of waiting for ever, in
    // the terminal view as headless.
    for mode in [&["--watch", "--headless"][..], &["--watch"][..]] {
        let (code, stderr) = refused(&[&["run", "examples/fig11.nav"][..], mode].concat());
        assert_eq!(code, Some(2), "{stderr}");
        assert!(
            stderr.contains("cannot read examples/fig11.nav"),
            "{stderr}"
        );
    }
}
