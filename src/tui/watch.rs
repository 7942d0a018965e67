//! The terminal view of a watched file (`navsim run FILE --watch`): the
//! file is compiled again on every save, elsewhere, and each result arrives
//! here as [`FileNews`]. A good compile restarts the run ([`App::reload`]);
//! a failed one shows its diagnostics over the last good run, which stays
//! behind; a missing file says so. Before the first good compile there is
//! no run, only the panel.

use std::sync::mpsc::Receiver;
use std::time::Duration;

use ratatui::buffer::Buffer;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Modifier;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget};

use crate::model::{Diagnostics, Scenario};

use super::app::{App, Launcher, Mode};
use super::errors::{ErrorPanel, ErrorPanelView, FileProblem};
use super::screen::{TooSmall, MIN_SIZE};
use super::terminal::View;
use super::theme::Theme;
use super::warnings::CompileWarning;

/// What became of the watched file at a save.
#[derive(Debug)]
pub enum FileNews {
    /// It compiled: `laws[k]` is scenario `k` under each law asked for.
    Compiled {
        laws: Vec<Vec<Scenario>>,
        warnings: Diagnostics,
    },
    /// It gives no run, and why.
    Failed(FileProblem),
    /// It was deleted or renamed away; watching goes on.
    Missing,
}

/// What the status bar says of the watched file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WatchState {
    /// The run shown is the file as it is now.
    Watching,
    /// The file does not compile (its last good run is shown).
    Failed,
    Missing,
}

impl WatchState {
    /// The status bar's part.
    pub fn span(self, theme: &Theme) -> Span<'static> {
        let bold = |color| theme.fg(color).add_modifier(Modifier::BOLD);
        match self {
            WatchState::Watching => Span::styled("◉ watching", theme.dimmed()),
            WatchState::Failed => Span::styled("✗ compile error (e)", bold(theme.problem)),
            WatchState::Missing => Span::styled("? file missing", bold(theme.warning)),
        }
    }
}

/// The view of a watched file: the last good run, if any, and the news.
pub struct WatchedApp {
    file_label: String,
    theme: Theme,
    /// The scenario to show first (`--scenario`), until there is a run.
    wanted: Option<String>,
    /// The last good run; `None` until the file first compiles.
    app: Option<App>,
    /// The runs' launcher, until the first run takes it.
    launcher: Option<Launcher>,
    news: Receiver<FileNews>,
    state: WatchState,
    /// The last failure's diagnostics, while the file fails.
    errors: Option<ErrorPanel>,
    quit: bool,
}

impl WatchedApp {
    pub fn new(
        file_label: impl Into<String>,
        wanted: Option<String>,
        theme: Theme,
        launcher: Launcher,
        news: Receiver<FileNews>,
    ) -> WatchedApp {
        WatchedApp {
            file_label: file_label.into(),
            theme,
            wanted,
            app: None,
            launcher: Some(launcher),
            news,
            state: WatchState::Watching,
            errors: None,
            quit: false,
        }
    }

    /// The last good run, if the file has compiled yet.
    pub fn app(&self) -> Option<&App> {
        self.app.as_ref()
    }

    pub fn state(&self) -> WatchState {
        self.state
    }

    /// Takes in one piece of news about the file.
    fn take(&mut self, news: FileNews) {
        match news {
            FileNews::Compiled { laws, .. } if laws.iter().all(Vec::is_empty) => {
                let message = format!("{} declares no scenario", self.file_label);
                self.fail(FileProblem::Message(message));
            }
            FileNews::Compiled { laws, warnings } => {
                let warnings = CompileWarning::from_diagnostics(&warnings);
                self.show(laws, warnings);
                self.state = WatchState::Watching;
                self.errors = None;
            }
            FileNews::Failed(problem) => self.fail(problem),
            // What it held before is no longer the news.
            FileNews::Missing => {
                self.state = WatchState::Missing;
                self.errors = None;
            }
        }
        if let Some(app) = &mut self.app {
            app.set_watch(self.state);
        }
    }

    fn fail(&mut self, problem: FileProblem) {
        self.state = WatchState::Failed;
        self.errors = Some(ErrorPanel::new(problem));
    }

    /// The run of the file as it compiled now: a restart of the last.
    fn show(&mut self, laws: Vec<Vec<Scenario>>, warnings: Vec<CompileWarning>) {
        if let Some(app) = &mut self.app {
            app.reload(laws, warnings);
            return;
        }
        let Some(launcher) = self.launcher.take() else {
            return;
        };
        let wanted = self.wanted.take();
        let first = laws
            .iter()
            .position(|each_law| {
                each_law
                    .first()
                    .is_some_and(|scenario| Some(&scenario.name) == wanted.as_ref())
            })
            .unwrap_or(0);
        let app = App::with_laws(&self.file_label, laws, first, self.theme, launcher);
        self.app = Some(app.with_warnings(warnings));
    }

    /// The error panel, when it is to be drawn: not under one of the
    /// run's own overlays (help, warnings), which the reader opened last.
    fn visible_errors(&self) -> Option<&ErrorPanel> {
        let panel = self.errors.as_ref().filter(|panel| !panel.is_hidden())?;
        let overlay_open = self
            .app
            .as_ref()
            .is_some_and(|app| matches!(app.mode(), Mode::Help { .. } | Mode::Warnings { .. }));
        (!overlay_open).then_some(panel)
    }
}

impl View for WatchedApp {
    fn pump(&mut self) {
        while let Ok(news) = self.news.try_recv() {
            self.take(news);
        }
        if let Some(app) = &mut self.app {
            app.pump();
        }
    }

    fn advance(&mut self, wall: Duration) {
        if let Some(app) = &mut self.app {
            app.advance(wall);
        }
    }

    fn handle_key(&mut self, key: KeyEvent) {
        if key.kind != KeyEventKind::Press {
            return;
        }
        if let Some(panel) = &mut self.errors {
            let page = panel.page() as isize;
            let scroll = match key.code {
                KeyCode::Up => Some(-1),
                KeyCode::Down => Some(1),
                KeyCode::PageUp => Some(-page),
                KeyCode::PageDown => Some(page),
                _ => None,
            };
            if let Some(lines) = scroll {
                panel.scroll_by(lines);
                return;
            }
            if key.code == KeyCode::Char('e') {
                panel.toggle_hidden();
                return;
            }
        }
        match &mut self.app {
            Some(app) => app.handle_key(key),
            None => {
                let ctrl_c = key.modifiers.contains(KeyModifiers::CONTROL)
                    && matches!(key.code, KeyCode::Char('c' | 'C'));
                self.quit |= ctrl_c || matches!(key.code, KeyCode::Char('q') | KeyCode::Esc);
            }
        }
    }

    fn should_quit(&self) -> bool {
        self.quit || self.app.as_ref().is_some_and(App::should_quit)
    }
}

impl Widget for &WatchedApp {
    fn render(self, area: Rect, buf: &mut Buffer) {
        if area.width < MIN_SIZE.0 || area.height < MIN_SIZE.1 {
            TooSmall.render(area, buf);
            return;
        }
        match &self.app {
            Some(app) => app.render(area, buf),
            None => self.render_no_run(area, buf),
        }
        let [above_status, _] =
            Layout::vertical([Constraint::Fill(1), Constraint::Length(2)]).areas(area);
        if let Some(panel) = self.visible_errors() {
            ErrorPanelView {
                panel,
                file_label: &self.file_label,
                theme: &self.theme,
            }
            .render(above_status, buf);
        } else if self.state == WatchState::Missing {
            self.render_missing(above_status, buf);
        }
    }
}

impl WatchedApp {
    /// Before the first good compile: the status bar alone, the panel or
    /// the missing note over an empty screen.
    fn render_no_run(&self, area: Rect, buf: &mut Buffer) {
        let theme = &self.theme;
        let [_, status] =
            Layout::vertical([Constraint::Fill(1), Constraint::Length(2)]).areas(area);
        let state = Line::from(vec![
            Span::raw(" "),
            Span::styled(self.file_label.clone(), theme.strong()),
            Span::styled(" │ ", theme.dimmed()),
            Span::raw("no run yet"),
            Span::styled(" │ ", theme.dimmed()),
            self.state.span(theme),
        ]);
        let mut keys = vec![Span::raw(" ")];
        for (key, action) in [("e", "errors"), ("↑/↓", "scroll"), ("q", "quit")] {
            keys.push(Span::styled(key, theme.strong()));
            keys.push(Span::styled(format!(" {action}  "), theme.dimmed()));
        }
        Paragraph::new(vec![state, Line::from(keys)]).render(status, buf);
    }

    fn render_missing(&self, area: Rect, buf: &mut Buffer) {
        let message = format!(
            " {} is missing: watching for it to come back ",
            self.file_label
        );
        let width = (message.chars().count() as u16 + 2).min(area.width);
        let popup = area.centered(Constraint::Length(width), Constraint::Length(3));
        let style = self
            .theme
            .fg(self.theme.warning)
            .add_modifier(Modifier::BOLD);
        Clear.render(popup, buf);
        Paragraph::new(Line::styled(message, style))
            .block(Block::bordered())
            .render(popup, buf);
    }
}
