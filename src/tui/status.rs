//! The status bar: what is shown, where the playback is, how the run ended,
//! and a reminder of the keys.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use super::app::{App, Mode};
use super::keys::KEY_HINTS;
use super::trace::{Severity, Trace};

/// Two lines at the bottom of the screen.
pub struct StatusBar<'a> {
    pub app: &'a App,
}

impl Widget for &StatusBar<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let width = usize::from(area.width);
        Paragraph::new(vec![self.state_line(width), self.key_line(width)]).render(area, buf);
    }
}

impl StatusBar<'_> {
    /// The state, dropping the least useful parts when `width` is short.
    fn state_line(&self, width: usize) -> Line<'static> {
        let app = self.app;
        let theme = &app.theme;
        let session = app.session();
        let scenario = &session.scenario;
        let (index, count) = app.position();
        let scenario_name = if count > 1 {
            format!("{} ({}/{count})", scenario.name, index + 1)
        } else {
            scenario.name.clone()
        };
        let mode = match app.mode() {
            Mode::Playing => "▶ playing",
            Mode::Paused | Mode::Help { .. } | Mode::Warnings { .. } => "‖ paused",
            Mode::Quit => "quitting",
        };
        let end = session.timeline().latest_time();
        // (importance, part): parts of importance 2 go first when short of room.
        let mut parts = vec![
            (1, Span::styled(app.file_label.clone(), theme.strong())),
            (0, Span::raw(scenario_name)),
            (2, Span::raw(scenario.robot.kind_name())),
            (2, Span::raw(scenario.solver.method_name())),
            (
                0,
                Span::raw(format!("t={:.2}/{end:.2}", session.playback.clock)),
            ),
            (0, Span::raw(format!("×{}", session.playback.speed()))),
            (0, Span::raw(mode)),
        ];
        if let Some(watch) = app.watch() {
            parts.push((0, watch.span(theme)));
        }
        let outcomes = self.outcomes();
        let warnings = app.warnings().len();
        let warning_style = theme.fg(theme.warning).add_modifier(Modifier::BOLD);
        // The count stands before the outcomes, the parts that may run
        // long (`converged; left the workspace at …`) and be cut at the edge.
        if warnings > 0 {
            let plural = if warnings == 1 { "" } else { "s" };
            let count = format!("⚠ {warnings} warning{plural} (w)");
            parts.push((0, Span::styled(count, warning_style)));
        }
        let outcome_count = outcomes.len();
        parts.extend(outcomes.into_iter().map(|outcome| (0, outcome)));
        let separator = " │ ";
        let length = |parts: &[(u8, Span)]| {
            let separators = parts.len().saturating_sub(1) * separator.chars().count();
            1 + separators + parts.iter().map(|(_, s)| s.width()).sum::<usize>()
        };
        for importance in [2, 1] {
            while length(&parts) > width {
                let Some(drop) = parts.iter().rposition(|(i, _)| *i == importance) else {
                    break;
                };
                parts.remove(drop);
            }
        }
        // When even the essentials are too wide, the count shrinks (the key
        // line still says `w warnings`). Only parts before it are ever
        // dropped, so it still stands just before the outcome.
        if warnings > 0 && length(&parts) > width {
            let count_index = parts.len() - outcome_count - 1;
            parts[count_index] = (0, Span::styled(format!("⚠ {warnings}"), warning_style));
        }
        let mut spans = vec![Span::raw(" ")];
        for (k, (_, part)) in parts.into_iter().enumerate() {
            if k > 0 {
                spans.push(Span::styled(separator, theme.dimmed()));
            }
            spans.push(part);
        }
        Line::from(spans)
    }

    /// How the run ended (or that it is still computing); with several
    /// laws, one part per law: `apf: stalled by "post"`.
    fn outcomes(&self) -> Vec<Span<'static>> {
        let theme = &self.app.theme;
        let session = self.app.session();
        let outcome = |trace: &Trace| match trace.end() {
            None => (String::from("computing…"), theme.dimmed()),
            Some(end) => {
                let color = match end.severity {
                    Severity::Success => theme.success,
                    Severity::Info => theme.accent,
                    Severity::Problem => theme.problem,
                };
                (
                    end.outcome.clone(),
                    Style::default().fg(color).add_modifier(Modifier::BOLD),
                )
            }
        };
        if session.overlays.is_empty() {
            let (text, style) = outcome(&session.trace);
            return vec![Span::styled(text, style)];
        }
        std::iter::once((&session.scenario, &session.trace))
            .chain(session.overlays.iter().map(|o| (&o.scenario, &o.trace)))
            .map(|(scenario, trace)| {
                let (text, style) = outcome(trace);
                Span::styled(format!("{}: {text}", scenario.law), style)
            })
            .collect()
    }

    /// The key reminder; help, the warnings and quit stay when the others
    /// do not fit.
    fn key_line(&self, width: usize) -> Line<'static> {
        let theme = &self.app.theme;
        let hint_width =
            |(key, action): &(&str, &str)| key.chars().count() + action.chars().count() + 3;
        let mut always = vec![("?", "help")];
        if !self.app.warnings().is_empty() {
            always.push(("w", "warnings"));
        }
        always.push(("q", "quit"));
        let mut room = width.saturating_sub(1 + always.iter().map(hint_width).sum::<usize>());
        let mut hints: Vec<(&str, &str)> = Vec::new();
        for hint in KEY_HINTS {
            if hint_width(&hint) > room {
                break;
            }
            room -= hint_width(&hint);
            hints.push(hint);
        }
        hints.extend(always);
        let mut spans = vec![Span::raw(" ")];
        for (key, action) in hints {
            spans.push(Span::styled(key, theme.strong()));
            spans.push(Span::styled(format!(" {action}  "), theme.dimmed()));
        }
        Line::from(spans)
    }
}
