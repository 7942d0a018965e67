//! The log panel: Lyapunov values at a steady cadence interleaved with the
//! engine's events, newest at the bottom.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph, Widget};

use super::number::sci;
use super::theme::Theme;
use super::trace::{Severity, Trace, TraceEvent};
use crate::solver::Sample;

/// The log up to one playback instant.
pub struct LogPanel<'a> {
    pub trace: &'a Trace,
    pub clock: f64,
    /// Simulated seconds between two cadence lines.
    pub interval: f64,
    pub theme: &'a Theme,
}

enum Entry<'a> {
    Cadence(&'a Sample),
    Event(&'a TraceEvent),
}

/// How the six columns are printed: each one's width and decimals.
#[derive(Debug, Clone, Copy)]
struct Columns {
    widths: [usize; 6],
    decimals: [usize; 6],
}

impl Columns {
    const FULL: Columns = Columns {
        widths: [9, 11, 11, 8, 10, 10],
        decimals: [3, 4, 4, 4, 4, 4],
    };
    /// Fewer decimals, so that all six columns fit the smallest screen
    /// (the full line is 64 columns; at 60×18 the panel has 58 inside and
    /// `y` was cut off).
    const COMPACT: Columns = Columns {
        widths: [8, 9, 10, 7, 9, 9],
        decimals: [2, 2, 2, 3, 3, 3],
    };

    /// The full columns if they fit in `width`, the compact ones otherwise.
    fn fitting(width: usize) -> Columns {
        if Columns::FULL.line_width() <= width {
            Columns::FULL
        } else {
            Columns::COMPACT
        }
    }

    fn line_width(&self) -> usize {
        self.widths.iter().sum::<usize>() + self.widths.len() - 1
    }

    /// The cells right-aligned in their columns, one space apart.
    fn join(&self, cells: [String; 6]) -> String {
        let padded: Vec<String> = cells
            .iter()
            .zip(self.widths)
            .map(|(cell, width)| format!("{cell:>width$}"))
            .collect();
        padded.join(" ")
    }

    fn time(&self, t: f64) -> String {
        let [width, ..] = self.widths;
        let [decimals, ..] = self.decimals;
        format!("{t:>width$.decimals$}")
    }

    /// `t  L  dL/dt  ε  x  y` of one sample.
    fn sample(&self, point: &Sample) -> String {
        let [_, lyapunov, rate, epsilon, x, y] = self.decimals;
        self.join([
            self.time(point.t),
            sci(point.lyapunov, lyapunov),
            sci(point.lyapunov_rate, rate),
            format!("{:+.epsilon$}", point.epsilon),
            format!("{:.x$}", point.position.x),
            format!("{:.y$}", point.position.y),
        ])
    }
}

impl Widget for &LogPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let block = Block::bordered().title(Line::styled(" Log ", self.theme.strong()));
        let inner = block.inner(area);
        let columns = Columns::fitting(usize::from(inner.width));
        let header = columns.join(["t", "L", "dL/dt", "ε", "x", "y"].map(String::from));
        let mut lines = vec![Line::styled(header, self.theme.dimmed())];
        let entries = self.newest(usize::from(inner.height).saturating_sub(1));
        lines.extend(entries.iter().rev().map(|entry| self.line(entry, &columns)));
        Paragraph::new(lines).block(block).render(area, buf);
    }
}

impl LogPanel<'_> {
    /// The `count` newest entries up to the clock, newest first. A cadence
    /// line shows the last sample at or before a multiple of the interval;
    /// an event at the same time counts as newer.
    fn newest(&self, count: usize) -> Vec<Entry<'_>> {
        let mut events = self.trace.events_until(self.clock).iter().rev().peekable();
        let mut tick = if self.interval > 0.0 && self.clock >= 0.0 {
            (self.clock / self.interval).floor() as i64
        } else {
            -1
        };
        let mut entries = Vec::with_capacity(count);
        let mut last_cadence: Option<&Sample> = None;
        while entries.len() < count {
            let tick_time = self.interval * tick as f64;
            match events.peek() {
                Some(event) if tick < 0 || event.t >= tick_time => {
                    entries.push(Entry::Event(event));
                    events.next();
                }
                None if tick < 0 => break,
                _ => {
                    // Sample times are sums of steps: 4.999999999 counts as 5.
                    let slack = 1e-9 * tick_time.abs().max(1.0);
                    let point = self.trace.points_until(tick_time + slack).last();
                    // Sparse samples can serve several ticks: show each once.
                    if let Some(point) =
                        point.filter(|p| !last_cadence.is_some_and(|l| std::ptr::eq(l, *p)))
                    {
                        entries.push(Entry::Cadence(point));
                        last_cadence = Some(point);
                    }
                    tick -= 1;
                }
            }
        }
        entries
    }

    fn line(&self, entry: &Entry, columns: &Columns) -> Line<'static> {
        let theme = self.theme;
        match entry {
            Entry::Cadence(point) => Line::raw(columns.sample(point)),
            Entry::Event(event) => {
                let color = match event.severity {
                    Severity::Info => theme.accent,
                    Severity::Success => theme.success,
                    Severity::Problem => theme.problem,
                };
                Line::from(vec![
                    Span::raw(format!("{}  ", columns.time(event.t))),
                    Span::styled(format!("▸ {}", event.text), Style::default().fg(color)),
                ])
            }
        }
    }
}
