//! The whole screen: panel layout, the help overlay, and the message shown
//! instead when the terminal is too small.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::Line;
use ratatui::widgets::{Paragraph, Widget};

use super::app::{App, Mode};
use super::help::HelpOverlay;
use super::log::LogPanel;
use super::lyapunov::LyapunovPanel;
use super::status::StatusBar;
use super::warnings::WarningsOverlay;
use super::workspace::WorkspacePanel;

/// The smallest terminal the layout fits in, `(columns, rows)`.
pub const MIN_SIZE: (u16, u16) = (60, 18);

impl Widget for &App {
    fn render(self, area: Rect, buf: &mut Buffer) {
        if area.width < MIN_SIZE.0 || area.height < MIN_SIZE.1 {
            TooSmall.render(area, buf);
            return;
        }
        let log_rows = (area.height / 4).clamp(5, 14);
        let [top, log, status] = Layout::vertical([
            Constraint::Fill(1),
            Constraint::Length(log_rows),
            Constraint::Length(2),
        ])
        .areas(area);
        let session = self.session();
        let clock = session.playback.clock;
        let theme = &self.theme;
        let workspace_panel = WorkspacePanel {
            scenario: &session.scenario,
            trace: &session.trace,
            overlays: &session.overlays,
            clock,
            theme,
        };
        // As wide as the world needs, within limits that keep the charts readable.
        let width = workspace_panel
            .preferred_width(top.height)
            .clamp(top.width * 2 / 5, top.width * 7 / 10);
        let [workspace, lyapunov] =
            Layout::horizontal([Constraint::Length(width), Constraint::Fill(1)]).areas(top);
        workspace_panel.render(workspace, buf);
        LyapunovPanel {
            trace: &session.trace,
            clock,
            log_scale: self.log_scale,
            theme,
        }
        .render(lyapunov, buf);
        LogPanel {
            trace: &session.trace,
            clock,
            interval: session.playback.log_interval,
            theme,
        }
        .render(log, buf);
        StatusBar { app: self }.render(status, buf);
        match self.mode() {
            Mode::Help { .. } => HelpOverlay { theme }.render(area, buf),
            Mode::Warnings { .. } => WarningsOverlay {
                warnings: self.warnings(),
                file_label: &self.file_label,
                theme,
            }
            .render(area, buf),
            Mode::Playing | Mode::Paused | Mode::Quit => {}
        }
    }
}

/// One line asking for a bigger terminal: the longest wording that fits.
pub struct TooSmall;

impl TooSmall {
    /// The lines shown in `area`: the message, and the size wanted on a
    /// second line when only a short wording fits.
    pub fn lines(area: Rect) -> Vec<String> {
        let wanted = format!("{}×{}", MIN_SIZE.0, MIN_SIZE.1);
        let wordings = [
            format!(
                "enlarge the terminal to at least {wanted} (now {}×{})",
                area.width, area.height
            ),
            format!("enlarge the terminal to {wanted}"),
            "enlarge the terminal".to_string(),
            "enlarge".to_string(),
        ];
        let fits = |line: &String| line.chars().count() <= usize::from(area.width);
        let Some(message) = wordings.iter().find(|w| fits(w)) else {
            return vec![wordings[3].clone()];
        };
        let mut lines = vec![message.clone()];
        let size_line = format!("to {wanted}");
        if !message.contains(&wanted) && area.height >= 2 && fits(&size_line) {
            lines.push(size_line);
        }
        lines
    }
}

impl Widget for TooSmall {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let lines = TooSmall::lines(area);
        let rows = lines.len() as u16;
        let top = area.y + area.height.saturating_sub(rows) / 2;
        let area = Rect {
            y: top,
            height: area.bottom() - top,
            ..area
        };
        Paragraph::new(lines.into_iter().map(Line::raw).collect::<Vec<_>>())
            .centered()
            .render(area, buf);
    }
}
