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
        let tmux = Tmux { socket: format!("navsim-tui-{name}-{}", std::process::id()) };
        // The shell keeps the pane open after navsim exits, so its status and
        // the restored screen can be read.
        let script = format!("{command}; echo \"navsim exited with $?\"; sleep 60");
        let status = tmux
            .run(&["new-session", "-d", "-x", "120", "-y", "40", "sh", "-c", &script])
            .status;
        assert!(status.success(), "tmux new-session failed");
        Some(tmux)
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
    }
}

fn has_braille(screen: &str) -> bool {
    screen.chars().filter(|c| ('\u{2801}'..='\u{28FF}').contains(c)).count() > 20
}

fn navsim_run(file: &str) -> String {
    let binary = env!("CARGO_BIN_EXE_navsim");
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    format!("{binary} run {}", path.display())
}

/// A cadence line of the log: `t  L  dL/dt  ε  x  y`, six numbers.
fn has_cadence_line(screen: &str) -> bool {
    screen.lines().any(|line| {
        let fields: Vec<&str> = line.trim_matches(|c: char| c == '│' || c.is_whitespace()).split_whitespace().collect();
        fields.len() == 6 && (fields[1].contains("e+") || fields[1].contains("e-"))
    })
}

#[test]
fn fig1_plays_in_a_real_terminal_and_q_restores_it() {
    let Some(tmux) = Tmux::start("q", &navsim_run("examples/fig1.nav")) else { return };
    let screen = tmux.wait_for(20, |s| has_braille(s) && has_cadence_line(s));
    assert!(has_braille(&screen), "braille plots on screen:\n{screen}");
    assert!(has_cadence_line(&screen), "the Lyapunov log is written:\n{screen}");
    assert!(screen.contains("Lyapunov") && screen.contains("fig1"), "{screen}");
    assert!(tmux.alternate_screen_on(), "the UI draws on the alternate screen");
    tmux.send(&["?"]);
    let help = tmux.wait_for(5, |s| s.contains("Keys"));
    assert!(help.contains("toggle log / linear"), "the help overlay:\n{help}");
    tmux.send(&["Escape", "End"]);
    let end = tmux.wait_for(10, |s| s.contains("converged at ("));
    assert!(end.contains("converged at ("), "End shows the end of the run:\n{end}");
    tmux.send(&["q"]);
    let after = tmux.wait_for(10, |s| s.contains("navsim exited with"));
    assert!(after.contains("navsim exited with 0"), "q exits with status 0:\n{after}");
    assert!(!tmux.alternate_screen_on(), "the alternate screen is left");
    assert!(!has_braille(&after), "the UI is gone from the screen:\n{after}");
}

#[test]
fn ctrl_c_restores_the_terminal_too() {
    let Some(tmux) = Tmux::start("ctrl-c", &navsim_run("examples/fig4_rp_arm.nav")) else { return };
    let screen = tmux.wait_for(20, has_braille);
    assert!(has_braille(&screen), "{screen}");
    tmux.send(&["C-c"]);
    let after = tmux.wait_for(10, |s| s.contains("navsim exited with"));
    assert!(after.contains("navsim exited with 0"), "{after}");
    assert!(!tmux.alternate_screen_on());
}
