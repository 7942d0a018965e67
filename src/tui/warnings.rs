//! The file's compile warnings inside the terminal view: `navsim run`
//! prints them before the view opens, where the full screen would hide
//! them, so the status bar counts them and `w` lists them in an overlay.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::Modifier;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget, Wrap};

use crate::model::Diagnostics;

use super::theme::Theme;

/// One compile warning as the overlay shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct CompileWarning {
    /// The 1-based line and column of the primary label.
    pub line: usize,
    pub column: usize,
    pub message: String,
    pub help: Option<String>,
}

impl CompileWarning {
    /// The warnings of a compiled file, in file order.
    pub fn from_diagnostics(diagnostics: &Diagnostics) -> Vec<CompileWarning> {
        let text = diagnostics.text();
        diagnostics
            .items()
            .iter()
            .map(|item| {
                let (line, column) = line_and_column(text, item.primary_span().start);
                CompileWarning {
                    line,
                    column,
                    message: item.message.clone(),
                    help: item.help.as_deref().map(str::to_owned),
                }
            })
            .collect()
    }
}

/// The 1-based line and column (in characters) of byte `offset` of `text`.
fn line_and_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text.as_bytes()[..offset.min(text.len())];
    let line_start = before
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |newline| newline + 1);
    let column = String::from_utf8_lossy(&before[line_start..])
        .chars()
        .count();
    let lines_before = before.iter().filter(|&&b| b == b'\n').count();
    (lines_before + 1, column + 1)
}

/// The overlay listing the warnings, centred over the screen.
pub struct WarningsOverlay<'a> {
    pub warnings: &'a [CompileWarning],
    pub file_label: &'a str,
    pub theme: &'a Theme,
}

impl WarningsOverlay<'_> {
    fn lines(&self) -> Vec<Line<'static>> {
        let theme = self.theme;
        let mark = theme.fg(theme.warning).add_modifier(Modifier::BOLD);
        let mut lines = Vec::new();
        for warning in self.warnings {
            lines.push(Line::from(vec![
                Span::styled("⚠ ", mark),
                Span::styled(
                    format!("{}:{}:{} ", self.file_label, warning.line, warning.column),
                    theme.strong(),
                ),
                Span::raw(warning.message.clone()),
            ]));
            if let Some(help) = &warning.help {
                lines.push(Line::styled(format!("  help: {help}"), theme.dimmed()));
            }
        }
        lines
    }
}

impl Widget for &WarningsOverlay<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let lines = self.lines();
        let widest = lines.iter().map(Line::width).max().unwrap_or(0);
        let width = (widest + 4).min(usize::from(area.width.saturating_sub(4)));
        let inner_width = width.saturating_sub(2).max(1);
        // Wrapped lines, counted as if every row were filled.
        let rows: usize = lines
            .iter()
            .map(|l| l.width().div_ceil(inner_width).max(1))
            .sum();
        let height = (rows + 2).min(usize::from(area.height.saturating_sub(2)));
        let popup = area.centered(
            Constraint::Length(width as u16),
            Constraint::Length(height as u16),
        );
        let count = self.warnings.len();
        let title = format!(
            " {count} compile warning{} ",
            if count == 1 { "" } else { "s" }
        );
        Clear.render(popup, buf);
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(
                Block::bordered()
                    .title(Line::styled(title, self.theme.strong()))
                    .title_bottom(" any key closes "),
            )
            .render(popup, buf);
    }
}
