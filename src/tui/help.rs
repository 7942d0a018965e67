//! The `?` overlay: every key and what it does, centred over the screen.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget};

use super::keys::KEYS;
use super::theme::Theme;

pub struct HelpOverlay<'a> {
    pub theme: &'a Theme,
}

impl Widget for &HelpOverlay<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let key_width = KEYS
            .iter()
            .map(|(k, _)| k.chars().count())
            .max()
            .unwrap_or(0);
        let text_width = KEYS
            .iter()
            .map(|(_, t)| t.chars().count())
            .max()
            .unwrap_or(0);
        let width = (key_width + text_width + 6) as u16;
        let height = KEYS.len() as u16 + 2;
        let popup = area.centered(Constraint::Length(width), Constraint::Length(height));
        let lines: Vec<Line> = KEYS
            .iter()
            .map(|(key, text)| {
                Line::from(vec![
                    Span::styled(format!(" {key:>key_width$}  "), self.theme.strong()),
                    Span::raw(*text),
                ])
            })
            .collect();
        Clear.render(popup, buf);
        Paragraph::new(lines)
            .block(Block::bordered().title(" Keys "))
            .render(popup, buf);
    }
}
