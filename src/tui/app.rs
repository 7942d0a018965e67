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

/// One scenario of the file with its run and playback.
#[derive(Debug)]
pub struct Session {
    pub scenario: Scenario,
    pub trace: Trace,
    pub playback: Playback,
    /// `None` before the run is launched and after its stream has ended.
    feed: Option<Receiver<Feed>>,
    launched: bool,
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
        let sessions: Vec<Session> = scenarios
            .into_iter()
            .map(|scenario| Session {
                playback: Playback::for_scenario(&scenario),
                scenario,
                trace: Trace::default(),
                feed: None,
                launched: false,
            })
            .collect();
        let mut app = App {
            file_label: file_label.into(),
            current: first.min(sessions.len().saturating_sub(1)),
            sessions,
            mode: Mode::Playing,
            log_scale: true,
            theme,
            launcher,
            warnings: Vec::new(),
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
        if session.playback.advance(wall.as_secs_f64(), &session.trace) {
            self.mode = Mode::Paused;
        }
    }

    /// Sets the simulated time shown, for tests and scripted captures.
    pub fn seek(&mut self, time: f64) {
        let session = &mut self.sessions[self.current];
        session.playback.clock = time.clamp(0.0, session.trace.latest_time());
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
                let end = self.session().trace.latest_time();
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
                if session.playback.at_end(&session.trace) {
                    session.playback.clock = 0.0;
                }
                Mode::Playing
            }
        };
    }

    fn step(&mut self, forward: bool) {
        self.mode = Mode::Paused;
        let session = &mut self.sessions[self.current];
        if forward {
            session.playback.step_forward(&session.trace);
        } else {
            session.playback.step_back(&session.trace);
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
            session.launched = true;
            session.receive();
        }
    }
}

impl Session {
    fn receive(&mut self) {
        let Some(feed) = &self.feed else { return };
        loop {
            match feed.try_recv() {
                Ok(message) => self.trace.push(message),
                Err(TryRecvError::Empty) => return,
                Err(TryRecvError::Disconnected) => {
                    self.feed = None;
                    if !self.trace.is_finished() {
                        // The simulation thread ended without a summary
                        // (it panicked): say so rather than wait forever.
                        self.trace.push(Feed::Finished(TraceEnd {
                            outcome: "aborted: the simulation stopped".into(),
                            severity: Severity::Problem,
                            final_time: self.trace.latest_time(),
                        }));
                    }
                    return;
                }
            }
        }
    }
}
