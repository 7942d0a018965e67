//! The UI state: which scenario is shown, its playback, the mode, and what
//! each key does. Nothing here draws or simulates.

use std::sync::mpsc::{Receiver, TryRecvError};
use std::time::Duration;

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

use crate::model::Scenario;

use super::playback::Playback;
use super::theme::Theme;
use super::trace::{Feed, Severity, Trace, TraceEnd};
use super::warnings::CompileWarning;
use super::watch::WatchState;

/// What the UI is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// The clock advances with wall time.
    Playing,
    /// The clock stands still; `←`/`→` step.
    Paused,
    /// The key list is shown over a paused playback.
    Help { resume_playing: bool },
    /// The file's compile warnings are shown over a paused playback.
    Warnings { resume_playing: bool },
    /// The loop should end.
    Quit,
}

/// Starts the simulation of a scenario and returns the stream of its run.
pub type Launcher = Box<dyn FnMut(&Scenario) -> Receiver<Feed>>;

/// One scenario of the file with its run and playback, and the runs of
/// the other laws asked for, drawn over its workspace.
#[derive(Debug)]
pub struct Session {
    /// The scenario under the first law: the Lyapunov panel and the log
    /// follow this run.
    pub scenario: Scenario,
    pub trace: Trace,
    pub playback: Playback,
    /// `None` before the run is launched and after its stream has ended.
    feed: Option<Receiver<Feed>>,
    launched: bool,
    /// The same scenario under each further `--law`, in order.
    pub overlays: Vec<LawRun>,
}

/// The session's scenario under another law, and its run.
#[derive(Debug)]
pub struct LawRun {
    pub scenario: Scenario,
    pub trace: Trace,
    feed: Option<Receiver<Feed>>,
}

/// The whole UI state.
pub struct App {
    /// The file name as given on the command line.
    pub file_label: String,
    sessions: Vec<Session>,
    current: usize,
    mode: Mode,
    /// `L(t)` on a log axis (the default: convergence is exponential).
    pub log_scale: bool,
    pub theme: Theme,
    launcher: Launcher,
    /// The file's compile warnings (`w` shows them).
    warnings: Vec<CompileWarning>,
    /// How the watched file stands (`--watch`); `None` when not watched.
    watch: Option<WatchState>,
}

impl App {
    /// The app on scenario `first` of `scenarios`, playing; runs are launched
    /// when their scenario is first shown. `scenarios` must not be empty.
    pub fn new(
        file_label: impl Into<String>,
        scenarios: Vec<Scenario>,
        first: usize,
        theme: Theme,
        launcher: Launcher,
    ) -> App {
        let laws = scenarios
            .into_iter()
            .map(|scenario| vec![scenario])
            .collect();
        App::with_laws(file_label, laws, first, theme, launcher)
    }

    /// As [`App::new`], each scenario of the file given under every law
    /// asked for (`laws[k]` is scenario `k` under each, the first law's run
    /// in front, the others overlaid); no inner list may be empty.
    pub fn with_laws(
        file_label: impl Into<String>,
        laws: Vec<Vec<Scenario>>,
        first: usize,
        theme: Theme,
        launcher: Launcher,
    ) -> App {
        let sessions: Vec<Session> = laws.into_iter().filter_map(Session::new).collect();
        let mut app = App {
            file_label: file_label.into(),
            current: first.min(sessions.len().saturating_sub(1)),
            sessions,
            mode: Mode::Playing,
            log_scale: true,
            theme,
            launcher,
            warnings: Vec::new(),
            watch: None,
        };
        app.launch_current();
        app
    }

    /// The app with the file's compile warnings to show.
    pub fn with_warnings(mut self, warnings: Vec<CompileWarning>) -> App {
        self.warnings = warnings;
        self
    }

    pub fn warnings(&self) -> &[CompileWarning] {
        &self.warnings
    }

    pub fn watch(&self) -> Option<WatchState> {
        self.watch
    }

    /// Says how the watched file stands, in the status bar.
    pub fn set_watch(&mut self, state: WatchState) {
        self.watch = Some(state);
    }

    /// The watched file compiled again: its scenarios (as for
    /// [`App::with_laws`]; none is ignored) replace the old, each run
    /// starting anew, the one shown picked by name (the first if it is
    /// gone). Whether playback plays or pauses and the scale of `L(t)` stay.
    pub fn reload(&mut self, laws: Vec<Vec<Scenario>>, warnings: Vec<CompileWarning>) {
        let sessions: Vec<Session> = laws.into_iter().filter_map(Session::new).collect();
        if sessions.is_empty() {
            return;
        }
        let shown = &self.session().scenario.name;
        self.current = sessions
            .iter()
            .position(|session| &session.scenario.name == shown)
            .unwrap_or(0);
        self.sessions = sessions;
        self.warnings = warnings;
        if let Mode::Warnings { resume_playing } = self.mode {
            if self.warnings.is_empty() {
                self.mode = if resume_playing {
                    Mode::Playing
                } else {
                    Mode::Paused
                };
            }
        }
        self.launch_current();
    }

    pub fn mode(&self) -> Mode {
        self.mode
    }

    pub fn should_quit(&self) -> bool {
        self.mode == Mode::Quit
    }

    pub fn session(&self) -> &Session {
        &self.sessions[self.current]
    }

    /// `(index, count)` of the scenario shown.
    pub fn position(&self) -> (usize, usize) {
        (self.current, self.sessions.len())
    }

    /// Takes in what the simulation threads sent since the last call.
    pub fn pump(&mut self) {
        for session in &mut self.sessions {
            session.receive();
        }
    }

    /// Moves the playback by `wall` of real time.
    pub fn advance(&mut self, wall: Duration) {
        if self.mode != Mode::Playing {
            return;
        }
        let session = &mut self.sessions[self.current];
        let timeline = timeline(&session.trace, &session.overlays);
        if session.playback.advance(wall.as_secs_f64(), timeline) {
            self.mode = Mode::Paused;
        }
    }

    /// Sets the simulated time shown, for tests and scripted captures.
    pub fn seek(&mut self, time: f64) {
        let session = &mut self.sessions[self.current];
        let end = session.timeline().latest_time();
        session.playback.clock = time.clamp(0.0, end);
    }

    pub fn handle_key(&mut self, key: KeyEvent) {
        // Terminals that report releases and repeats would act twice.
        if key.kind != KeyEventKind::Press {
            return;
        }
        let ctrl_c = key.modifiers.contains(KeyModifiers::CONTROL)
            && matches!(key.code, KeyCode::Char('c' | 'C'));
        if ctrl_c {
            self.mode = Mode::Quit;
            return;
        }
        if let Mode::Help { resume_playing } | Mode::Warnings { resume_playing } = self.mode {
            // Any key closes an overlay, as the help says: `q` and Esc
            // included, so a reader leaving it does not leave the program.
            self.mode = if resume_playing {
                Mode::Playing
            } else {
                Mode::Paused
            };
            return;
        }
        match key.code {
            KeyCode::Char('q') | KeyCode::Esc => self.mode = Mode::Quit,
            KeyCode::Char(' ') => self.toggle_pause(),
            KeyCode::Char('+' | '=') => self.playback_mut().faster(),
            KeyCode::Char('-' | '_') => self.playback_mut().slower(),
            KeyCode::Right => self.step(true),
            KeyCode::Left => self.step(false),
            KeyCode::Home => self.playback_mut().clock = 0.0,
            KeyCode::End => {
                let end = self.session().timeline().latest_time();
                self.playback_mut().clock = end;
            }
            KeyCode::Char('r') => {
                self.playback_mut().clock = 0.0;
                self.mode = Mode::Playing;
            }
            KeyCode::Char('l') => self.log_scale = !self.log_scale,
            KeyCode::Tab | KeyCode::Char('n') => self.switch(1),
            KeyCode::BackTab | KeyCode::Char('p') => self.switch(self.sessions.len() - 1),
            KeyCode::Char('?') => {
                self.mode = Mode::Help {
                    resume_playing: self.mode == Mode::Playing,
                }
            }
            KeyCode::Char('w') if !self.warnings.is_empty() => {
                self.mode = Mode::Warnings {
                    resume_playing: self.mode == Mode::Playing,
                }
            }
            _ => {}
        }
    }

    fn playback_mut(&mut self) -> &mut Playback {
        &mut self.sessions[self.current].playback
    }

    fn toggle_pause(&mut self) {
        self.mode = match self.mode {
            Mode::Playing => Mode::Paused,
            _ => {
                let session = &mut self.sessions[self.current];
                // At the end of a finished run, play again from the start.
                if session
                    .playback
                    .at_end(timeline(&session.trace, &session.overlays))
                {
                    session.playback.clock = 0.0;
                }
                Mode::Playing
            }
        };
    }

    fn step(&mut self, forward: bool) {
        self.mode = Mode::Paused;
        let session = &mut self.sessions[self.current];
        let timeline = timeline(&session.trace, &session.overlays);
        if forward {
            session.playback.step_forward(timeline);
        } else {
            session.playback.step_back(timeline);
        }
    }

    /// Shows the scenario `offset` places further, wrapping around.
    fn switch(&mut self, offset: usize) {
        self.current = (self.current + offset) % self.sessions.len();
        self.launch_current();
    }

    fn launch_current(&mut self) {
        let session = &mut self.sessions[self.current];
        if !session.launched {
            session.feed = Some((self.launcher)(&session.scenario));
            for overlay in &mut session.overlays {
                overlay.feed = Some((self.launcher)(&overlay.scenario));
            }
            session.launched = true;
            session.receive();
        }
    }
}

impl Session {
    /// The session of the first of `laws` (the same scenario under each
    /// law), or `None` for no law.
    fn new(laws: Vec<Scenario>) -> Option<Session> {
        let mut laws = laws.into_iter();
        let scenario = laws.next()?;
        Some(Session {
            playback: Playback::for_scenario(&scenario),
            scenario,
            trace: Trace::default(),
            feed: None,
            launched: false,
            overlays: laws
                .map(|scenario| LawRun {
                    scenario,
                    trace: Trace::default(),
                    feed: None,
                })
                .collect(),
        })
    }

    /// The trace the playback clock follows (see [`timeline`]).
    pub fn timeline(&self) -> &Trace {
        timeline(&self.trace, &self.overlays)
    }

    fn receive(&mut self) {
        receive(&mut self.feed, &mut self.trace);
        for overlay in &mut self.overlays {
            receive(&mut overlay.feed, &mut overlay.trace);
        }
    }
}

/// The trace of `first` and `overlays` the playback clock follows: while
/// a run is still being computed, the shortest such (nothing is shown
/// beyond what every run has reached); once all are finished, the longest,
/// so the clock goes on to the last law's end.
fn timeline<'a>(first: &'a Trace, overlays: &'a [LawRun]) -> &'a Trace {
    let traces = std::iter::once(first).chain(overlays.iter().map(|o| &o.trace));
    let by_time = |a: &&Trace, b: &&Trace| a.latest_time().total_cmp(&b.latest_time());
    traces
        .clone()
        .filter(|trace| !trace.is_finished())
        .min_by(by_time)
        .or_else(|| traces.max_by(by_time))
        .unwrap_or(first)
}

/// Takes what `feed` holds into `trace`; once the stream has ended, drops it.
fn receive(feed: &mut Option<Receiver<Feed>>, trace: &mut Trace) {
    let Some(receiver) = feed else { return };
    loop {
        match receiver.try_recv() {
            Ok(message) => trace.push(message),
            Err(TryRecvError::Empty) => return,
            Err(TryRecvError::Disconnected) => {
                *feed = None;
                if !trace.is_finished() {
                    // The simulation thread ended without a summary
                    // (it panicked): say so rather than wait forever.
                    trace.push(Feed::Finished(TraceEnd {
                        outcome: "aborted: the simulation stopped".into(),
                        severity: Severity::Problem,
                        final_time: trace.latest_time(),
                    }));
                }
                return;
            }
        }
    }
}
