//! The live terminal UI of `navsim run`: playback of a run as braille plots.
//!
//! The simulation runs on its own thread and streams [`Feed`] messages; the
//! [`App`] keeps them in a [`Trace`] per scenario and plays them back at a
//! chosen speed, drawing about 30 frames a second. The panels are widgets of
//! their own (`workspace`, `lyapunov`, `log`, `status`), each drawing one
//! playback instant, so tests draw them into ratatui's `TestBackend` at fixed
//! times and get the same frame every time.

mod app;
mod errors;
mod feed;
mod help;
mod keys;
mod log;
mod lyapunov;
mod number;
mod playback;
mod scale;
mod screen;
mod shapes;
mod status;
mod terminal;
mod theme;
mod trace;
mod warnings;
mod watch;
mod workspace;

use std::io;

pub use app::{App, Launcher, LawRun, Mode, Session};
pub use errors::{ErrorPanel, ErrorPanelView, FileProblem};
pub use feed::{engine_launcher, simulate_to_feed, EngineFeed};
pub use keys::KEYS;
pub use log::LogPanel;
pub use lyapunov::LyapunovPanel;
pub use number::sci;
pub use playback::{Playback, FRAMES_PER_SECOND, SPEEDS};
pub use scale::{nice_step, tick_label, ticks, Viewport, DOTS_PER_CELL};
pub use screen::{TooSmall, MIN_SIZE};
pub use status::StatusBar;
pub use terminal::{run_loop, Crossterm, EventSource, TerminalGuard, View};
pub use theme::Theme;
pub use trace::{Feed, Severity, Trace, TraceEnd, TraceEvent};
pub use warnings::{CompileWarning, WarningsOverlay};
pub use watch::{FileNews, WatchState, WatchedApp};
pub use workspace::WorkspacePanel;

use crate::model::{Diagnostics, Scenario};

/// Shows the scenarios in the terminal, starting with `first`, each
/// simulated on a background thread, until the user quits: `laws[k]` is
/// scenario `k` under every law asked for, the first law's run in front and
/// the others overlaid on its workspace. The file's compile `warnings` are
/// counted in the status bar and listed by `w`. The terminal is restored
/// however this ends.
pub fn run(
    file_label: &str,
    laws: Vec<Vec<Scenario>>,
    first: usize,
    warnings: &Diagnostics,
) -> io::Result<()> {
    if laws.iter().all(Vec::is_empty) {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "the file holds no scenario",
        ));
    }
    let theme = Theme::from_env();
    let mut app = App::with_laws(file_label, laws, first, theme, engine_launcher())
        .with_warnings(CompileWarning::from_diagnostics(warnings));
    let mut guard = TerminalGuard::enter()?;
    run_loop(&mut guard.terminal, &mut app, &mut Crossterm::new())
}

/// Shows the watched file `file_label` in the terminal until the user
/// quits: each of its compiles arrives as `news` (the first one too), and
/// restarts the run or shows why there is none; `wanted` names the
/// scenario to show first. The terminal is restored however this ends.
pub fn run_watched(
    file_label: &str,
    wanted: Option<String>,
    news: std::sync::mpsc::Receiver<FileNews>,
) -> io::Result<()> {
    let theme = Theme::from_env();
    let mut app = WatchedApp::new(file_label, wanted, theme, engine_launcher(), news);
    let mut guard = TerminalGuard::enter()?;
    run_loop(&mut guard.terminal, &mut app, &mut Crossterm::new())
}
