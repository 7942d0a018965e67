//! The real binary in a real terminal: tmux runs `navsim run`, keys are sent,
//! and the screen is read back with `capture-pane`.

use std::path::Path;
use std::process::{Command, Output};
use std::thread::sleep;
use std::time::{Duration, Instant};

/// A tmux server of our own (its own socket), killed on drop.
struct Tmux {
    socket: String,
}

impl Tmux {
    /// `None` (after saying so) when tmux is not installed.
    fn start(name: &str, command: &str) -> Option<Tmux> {
        if Command::new("tmux").arg("-V").output().is_err() {
            println!("skipped: tmux is not installed");
            return None;
        }
        let tmux = Tmux {
            socket: format!("navsim-tui-{name}-{}", std::process::id()),
        };
        // The shell keeps the pane open after navsim exits, so its status and
        // the restored screen can be read; it waits for a go, so that the
        // recording starts before navsim writes anything.
        let script = format!("read go; {command}; echo \"navsim exited with $?\"; sleep 60");
        let size = ["-x", "120", "-y", "40"];
        let mut args = vec!["new-session", "-d"];
        args.extend(size);
        args.extend(["sh", "-c", &script]);
        assert!(tmux.run(&args).status.success(), "tmux new-session failed");
        let record = format!("cat > {}", tmux.recording().display());
        assert!(tmux.run(&["pipe-pane", "-o", &record]).status.success());
        tmux.send(&["Enter"]);
        Some(tmux)
    }

    /// Every byte the pane received, escape sequences included.
    fn recording(&self) -> std::path::PathBuf {
        std::env::temp_dir().join(format!("{}.out", self.socket))
    }

    fn recorded(&self) -> String {
        String::from_utf8_lossy(&std::fs::read(self.recording()).unwrap_or_default()).into_owned()
    }

    /// The recording once it holds `needle`, or as it is after `seconds`:
    /// `pipe-pane` copies through a `cat` of its own, so the file can lag
    /// behind the screen on a loaded machine.
    fn recorded_through(&self, seconds: u64, needle: &str) -> String {
        let deadline = Instant::now() + Duration::from_secs(seconds);
        loop {
            let bytes = self.recorded();
            if bytes.contains(needle) || Instant::now() > deadline {
                return bytes;
            }
            sleep(Duration::from_millis(100));
        }
    }

    fn run(&self, args: &[&str]) -> Output {
        Command::new("tmux")
            .args(["-L", &self.socket, "-f", "/dev/null"])
            .args(args)
            .env("TERM", "xterm-256color")
            .output()
            .expect("tmux runs")
    }

    fn screen(&self) -> String {
        String::from_utf8_lossy(&self.run(&["capture-pane", "-p"]).stdout).into_owned()
    }

    fn alternate_screen_on(&self) -> bool {
        let out = self.run(&["display-message", "-p", "#{alternate_on}"]);
        String::from_utf8_lossy(&out.stdout).trim() == "1"
    }

    fn send(&self, keys: &[&str]) {
        let mut args = vec!["send-keys"];
        args.extend_from_slice(keys);
        assert!(self.run(&args).status.success());
    }

    /// Waits up to `seconds` for the screen to satisfy `ready`.
    /// Waits for the shell's "navsim exited with N" line and checks N is
    /// `code`; the screen then.
    fn assert_exits_with(&self, code: i32, why: &str) -> String {
        let after = self.wait_for(30, |s| s.contains("navsim exited with"));
        assert!(
            after.contains(&format!("navsim exited with {code}")),
            "{why}:\n{after}"
        );
        after
    }

    /// Sends `open`, waits for an overlay titled `title` holding `text`,
    /// then sends `close` and waits for it to go; the screen then.
    fn assert_overlay(&self, open: &str, title: &str, text: &str, close: &str) -> String {
        self.send(&[open]);
        let shown = self.wait_for(15, |s| s.contains(title));
        assert!(shown.contains(text), "{open} shows {text:?}:\n{shown}");
        self.send(&[close]);
        let closed = self.wait_for(15, |s| !s.contains(title));
        assert!(!closed.contains(title), "{close} closes it:\n{closed}");
        closed
    }

    /// Waits for the view's braille drawing; the screen then.
    fn assert_drawn(&self) -> String {
        let screen = self.wait_for(20, has_braille);
        assert!(has_braille(&screen), "the view is drawn:\n{screen}");
        screen
    }

    fn wait_for(&self, seconds: u64, ready: impl Fn(&str) -> bool) -> String {
        let deadline = Instant::now() + Duration::from_secs(seconds);
        loop {
            let screen = self.screen();
            if ready(&screen) || Instant::now() > deadline {
                return screen;
            }
            sleep(Duration::from_millis(100));
        }
    }
}

impl Drop for Tmux {
    fn drop(&mut self) {
        let _ = self.run(&["kill-server"]);
        let _ = std::fs::remove_file(self.recording());
    }
}

const ENTER_ALTERNATE_SCREEN: &str = "\x1b[?1049h";
const LEAVE_ALTERNATE_SCREEN: &str = "\x1b[?1049l";

fn has_braille(screen: &str) -> bool {
    screen
        .chars()
        .filter(|c| ('\u{2801}'..='\u{28FF}').contains(c))
        .count()
        > 20
}

fn navsim_run(file: &str) -> String {
    let binary = env!("CARGO_BIN_EXE_navsim");
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    format!("{binary} run {}", path.display())
}

/// A cadence line of the log: `t  L  dL/dt  ε  x  y`, six numbers.
fn has_cadence_line(screen: &str) -> bool {
    screen.lines().any(|line| {
        let fields: Vec<&str> = line
            .trim_matches(|c: char| c == '│' || c.is_whitespace())
            .split_whitespace()
            .collect();
        fields.len() == 6 && (fields[1].contains("e+") || fields[1].contains("e-"))
    })
}

#[test]
fn fig1_plays_in_a_real_terminal_and_q_restores_it() {
    let Some(tmux) = Tmux::start("q", &navsim_run("examples/fig1.nav")) else {
        return;
    };
    let screen = tmux.wait_for(20, |s| has_braille(s) && has_cadence_line(s));
    assert!(has_braille(&screen), "braille plots on screen:\n{screen}");
    assert!(
        has_cadence_line(&screen),
        "the Lyapunov log is written:\n{screen}"
    );
    assert!(
        screen.contains("Lyapunov") && screen.contains("fig1"),
        "{screen}"
    );
    assert!(
        tmux.alternate_screen_on(),
        "the UI draws on the alternate screen"
    );
    // Separate sends: Escape right before a key's escape sequence would read
    // as Alt+key.
    tmux.assert_overlay("?", "Keys", "toggle log / linear", "Escape");
    tmux.send(&["End"]);
    let end = tmux.wait_for(30, |s| s.contains("converged at ("));
    assert!(
        end.contains("converged at ("),
        "End shows the end of the run:\n{end}"
    );
    tmux.send(&["q"]);
    let after = tmux.assert_exits_with(0, "q exits with status 0");
    assert!(!tmux.alternate_screen_on(), "the alternate screen is left");
    let bytes = tmux.recorded_through(30, "navsim exited with");
    let left = bytes
        .rfind(LEAVE_ALTERNATE_SCREEN)
        .expect("navsim left the alternate screen");
    assert!(bytes
        .find(ENTER_ALTERNATE_SCREEN)
        .is_some_and(|entered| entered < left));
    assert!(
        !has_braille(&after),
        "the UI is gone from the screen:\n{after}"
    );
}

#[test]
fn ctrl_c_restores_the_terminal_too() {
    let Some(tmux) = Tmux::start("ctrl-c", &navsim_run("examples/fig4_rp_arm.nav")) else {
        return;
    };
    tmux.assert_drawn();
    tmux.send(&["C-c"]);
    tmux.assert_exits_with(0, "Ctrl-C exits with status 0");
    assert!(!tmux.alternate_screen_on());
}

#[test]
fn an_invalid_file_prints_diagnostics_and_never_enters_the_alternate_screen() {
    let dir = tempfile::tempdir().expect("temp dir");
    let bad = dir.path().join("bad.nav");
    std::fs::write(
        &bad,
        "scenario \"bad\" { robot point_mass { start = (1, 1) } }\n",
    )
    .expect("write");
    let command = format!("{} run {}", env!("CARGO_BIN_EXE_navsim"), bad.display());
    let Some(tmux) = Tmux::start("invalid", &command) else {
        return;
    };
    let after = tmux.assert_exits_with(1, "an invalid file exits with 1");
    assert!(
        after.contains("bad.nav"),
        "the diagnostics name the file:\n{after}"
    );
    let bytes = tmux.recorded_through(30, "navsim exited with");
    assert!(
        bytes.contains("bad.nav"),
        "the recording holds the diagnostics: {bytes:?}"
    );
    assert!(
        !bytes.contains(ENTER_ALTERNATE_SCREEN),
        "never entered the alternate screen: {bytes:?}"
    );
}

/// The help says any key closes it: `q` there closes the help and the
/// program keeps running; a second `q` quits.
#[test]
fn q_in_the_help_closes_the_help_and_a_second_q_quits() {
    let Some(tmux) = Tmux::start("help-q", &navsim_run("examples/fig1.nav")) else {
        return;
    };
    tmux.assert_drawn();
    let closed = tmux.assert_overlay("?", "Keys", "any key closes it", "q");
    assert!(
        has_braille(&closed) && !closed.contains("navsim exited"),
        "q closed the help and the view is still up:\n{closed}"
    );
    assert!(tmux.alternate_screen_on(), "still in the view");
    tmux.send(&["q"]);
    tmux.assert_exits_with(0, "the second q quits");
}

/// A file with warnings: they are printed before the view opens (and stay
/// on the normal screen), counted in the status bar, and `w` lists them.
#[test]
fn compile_warnings_are_shown_inside_the_view() {
    let command = navsim_run("tests/fixtures/warnings/outside_workspace.nav");
    let Some(tmux) = Tmux::start("warnings", &command) else {
        return;
    };
    let screen = tmux.wait_for(20, |s| s.contains("warnings (w)"));
    assert!(screen.contains("⚠ 2 warnings (w)"), "the count:\n{screen}");
    let outside = "the start lies outside the workspace";
    tmux.assert_overlay("w", "compile warnings", outside, "q");
    tmux.send(&["q"]);
    let after = tmux.assert_exits_with(0, "q quits");
    assert!(
        after.contains(outside),
        "the printed warnings are on the screen after the view:\n{after}"
    );
}

/// `navsim run FILE --law A --law B`: both laws run, the workspace legend
/// and the status bar name each, and the bar gives each law's outcome.
#[test]
fn several_laws_are_overlaid_and_named_in_the_status_bar() {
    let command = format!("{} --law paper --law cbf", navsim_run("examples/fig1.nav"));
    let Some(tmux) = Tmux::start("laws", &command) else {
        return;
    };
    tmux.assert_drawn();
    tmux.send(&["End"]);
    let both = |s: &str| s.contains("paper: converged") && s.contains("cbf: converged");
    let screen = tmux.wait_for(60, both);
    assert!(both(&screen), "the status bar names both laws:\n{screen}");
    assert!(
        screen.contains("─ paper") && screen.contains("─ cbf"),
        "the workspace legend names both paths:\n{screen}"
    );
    tmux.send(&["q"]);
    tmux.assert_exits_with(0, "q quits");
}

/// `navsim run FILE --watch`: a bad save shows the diagnostics over the
/// last good run, and an editor's atomic save (a temporary file renamed
/// over the file) restarts the run with the new scenario, its name in the
/// workspace title and the status bar.
#[test]
fn watch_restarts_on_a_save_and_shows_a_bad_one_over_the_run() {
    use crate::support::{watched_source, BROKEN_SOURCE};
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("watched.nav");
    std::fs::write(&file, watched_source("before")).expect("write");
    let command = format!(
        "{} run {} --watch",
        env!("CARGO_BIN_EXE_navsim"),
        file.display()
    );
    let Some(tmux) = Tmux::start("watch", &command) else {
        return;
    };
    let first = |s: &str| s.contains("Workspace · before") && s.contains("◉ watching");
    let screen = tmux.wait_for(30, first);
    assert!(first(&screen), "the first run, watched:\n{screen}");

    std::fs::write(&file, BROKEN_SOURCE).expect("write");
    let failed = |s: &str| s.contains("does not compile") && s.contains("✗ compile error");
    let screen = tmux.wait_for(30, failed);
    assert!(failed(&screen), "the diagnostics panel:\n{screen}");
    assert!(
        screen.contains("radius") && screen.contains("Workspace · before"),
        "the diagnostic over the last good run:\n{screen}"
    );

    let temporary = dir.path().join(".watched.nav.swp");
    std::fs::write(&temporary, watched_source("after")).expect("write");
    std::fs::rename(&temporary, &file).expect("rename");
    let restarted = |s: &str| {
        s.contains("Workspace · after") && s.contains("◉ watching") && !s.contains("does not")
    };
    let screen = tmux.wait_for(30, restarted);
    assert!(
        restarted(&screen),
        "the new run after the atomic save:\n{screen}"
    );
    tmux.send(&["q"]);
    tmux.assert_exits_with(0, "q quits");
}
