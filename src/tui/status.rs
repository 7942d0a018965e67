//! The status bar: what is shown, where the playback is, how the run ended,
//! and a reminder of the keys.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use super::app::{App, Mode};
use super::keys::KEY_HINTS;
use super::trace::Severity;

/// Two lines at the bottom of the screen.
pub struct StatusBar<'a> {
    pub app: &'a App,
}

impl Widget for &StatusBar<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        Paragraph::new(vec![self.state_line(), self.key_line()]).render(area, buf);
    }
}

impl StatusBar<'_> {
    fn state_line(&self) -> Line<'static> {
        let app = self.app;
        let theme = &app.theme;
        let session = app.session();
        let scenario = &session.scenario;
        let (index, count) = app.position();
        let separator = || Span::styled(" │ ", theme.dimmed());
        let scenario_name = if count > 1 {
            format!("{} ({}/{count})", scenario.name, index + 1)
        } else {
            scenario.name.clone()
        };
        let mode = match app.mode() {
            Mode::Playing => "▶ playing",
            Mode::Paused | Mode::Help { .. } => "‖ paused",
            Mode::Quit => "quitting",
        };
        let end = session.trace.latest_time();
        let mut spans = vec![
            Span::styled(format!(" {}", app.file_label), theme.strong()),
            separator(),
            Span::raw(scenario_name),
            separator(),
            Span::raw(scenario.robot.kind_name()),
            separator(),
            Span::raw(scenario.solver.method_name()),
            separator(),
            Span::raw(format!("t={:.2}/{end:.2}", session.playback.clock)),
            separator(),
            Span::raw(format!("×{}", session.playback.speed())),
            separator(),
            Span::raw(mode),
            separator(),
        ];
        spans.push(match session.trace.end() {
            None => Span::styled("computing…", theme.dimmed()),
            Some(end) => {
                let color = match end.severity {
                    Severity::Success => theme.success,
                    Severity::Info => theme.accent,
                    Severity::Problem => theme.problem,
                };
                Span::styled(
                    end.outcome.clone(),
                    Style::default().fg(color).add_modifier(Modifier::BOLD),
                )
            }
        });
        Line::from(spans)
    }

    fn key_line(&self) -> Line<'static> {
        let theme = &self.app.theme;
        let mut spans = vec![Span::raw(" ")];
        for (key, action) in KEY_HINTS.iter().chain([("q", "quit")].iter()) {
            spans.push(Span::styled(*key, theme.strong()));
            spans.push(Span::styled(format!(" {action}  "), theme.dimmed()));
        }
        Line::from(spans)
    }
}
