//! The compile errors of a watched file (`navsim run --watch`), in a panel
//! over the last good run: rendered as `navsim check` renders them, wrapped
//! to the panel, coloured by the theme, scrollable when long.

use std::cell::{Cell, RefCell};

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::Line;
use ratatui::widgets::{Block, Clear, Paragraph, Widget};

use crate::model::{self, Diagnostics};

use super::theme::Theme;

/// Why the watched file gives no run.
#[derive(Debug, Clone)]
pub enum FileProblem {
    /// It does not compile.
    Diagnostics(Diagnostics),
    /// It cannot be read, or it compiles to nothing to run.
    Message(String),
}

/// The panel's state: what it shows and where it is scrolled to.
#[derive(Debug)]
pub struct ErrorPanel {
    problem: FileProblem,
    /// The first line shown.
    scroll: usize,
    hidden: bool,
    /// The rendering at the width last drawn: miette is not redone each frame.
    rendered: RefCell<Option<(usize, Vec<String>)>>,
    /// `(lines, rows shown)` when last drawn, so keys scroll within them.
    extent: Cell<(usize, usize)>,
}

impl ErrorPanel {
    pub fn new(problem: FileProblem) -> ErrorPanel {
        ErrorPanel {
            problem,
            scroll: 0,
            hidden: false,
            rendered: RefCell::new(None),
            extent: Cell::new((0, 0)),
        }
    }

    pub fn is_hidden(&self) -> bool {
        self.hidden
    }

    pub fn toggle_hidden(&mut self) {
        self.hidden = !self.hidden;
    }

    /// Scrolls by `lines` (negative: up), within the text as last drawn.
    pub fn scroll_by(&mut self, lines: isize) {
        let (total, shown) = self.extent.get();
        let last = total.saturating_sub(shown);
        self.scroll = self.scroll.saturating_add_signed(lines).min(last);
    }

    /// The rows the panel showed when last drawn: a page.
    pub fn page(&self) -> usize {
        self.extent.get().1.max(1)
    }

    /// The report's lines at `width` columns.
    fn lines(&self, width: usize) -> Vec<String> {
        let mut rendered = self.rendered.borrow_mut();
        if let Some((at, lines)) = rendered.as_ref() {
            if *at == width {
                return lines.clone();
            }
        }
        let text = match &self.problem {
            FileProblem::Diagnostics(diagnostics) => model::render_unicode(diagnostics, width),
            FileProblem::Message(message) => message.clone(),
        };
        let lines: Vec<String> = text.lines().map(str::to_owned).collect();
        *rendered = Some((width, lines.clone()));
        lines
    }
}

/// The panel drawn in the screen `area` above the status bar.
pub struct ErrorPanelView<'a> {
    pub panel: &'a ErrorPanel,
    pub file_label: &'a str,
    pub theme: &'a Theme,
}

impl Widget for &ErrorPanelView<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let width = area.width.saturating_sub(4);
        let inner_width = usize::from(width.saturating_sub(2)).max(1);
        let lines = self.panel.lines(inner_width);
        let shown = lines
            .len()
            .min(usize::from(area.height.saturating_sub(4)))
            .max(1);
        self.panel.extent.set((lines.len(), shown));
        let first = self.panel.scroll.min(lines.len().saturating_sub(shown));
        let popup = Rect {
            x: area.x + 2,
            y: area.y + 1,
            width,
            height: shown as u16 + 2,
        };
        let visible: Vec<Line> = lines
            .iter()
            .skip(first)
            .take(shown)
            .map(|line| Line::styled(line.clone(), line_style(line, self.theme)))
            .collect();
        let title = format!(" ✗ {} does not compile ", self.file_label);
        let title_style = self
            .theme
            .fg(self.theme.problem)
            .add_modifier(Modifier::BOLD);
        let mut hint = String::from(" e hides");
        if lines.len() > shown {
            hint += &format!(
                " · ↑/↓ PgUp/PgDn scroll · lines {}–{} of {}",
                first + 1,
                first + shown,
                lines.len()
            );
        }
        Clear.render(popup, buf);
        Paragraph::new(visible)
            .block(
                Block::bordered()
                    .title(Line::styled(title, title_style))
                    .title_bottom(hint + " "),
            )
            .render(popup, buf);
    }
}

/// The colours `check` gives a report's parts: the error and warning
/// headlines, and the help.
fn line_style(line: &str, theme: &Theme) -> Style {
    let text = line.trim_start();
    let headline = |color| theme.fg(color).add_modifier(Modifier::BOLD);
    if text.starts_with('×') || text.starts_with("Error:") {
        headline(theme.problem)
    } else if text.starts_with('⚠') || text.starts_with("Warning:") {
        headline(theme.warning)
    } else if text.starts_with("help:") {
        theme.fg(theme.accent)
    } else {
        Style::default()
    }
}
