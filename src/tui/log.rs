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

impl Widget for &LogPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let block = Block::bordered().title(Line::styled(" Log ", self.theme.strong()));
        let rows = usize::from(block.inner(area).height);
        let header = columns(["t", "L", "dL/dt", "ε", "x", "y"].map(String::from));
        let mut lines = vec![Line::styled(header, self.theme.dimmed())];
        let entries = self.newest(rows.saturating_sub(1));
        lines.extend(entries.iter().rev().map(|entry| self.line(entry)));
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

    fn line(&self, entry: &Entry) -> Line<'static> {
        let theme = self.theme;
        match entry {
            Entry::Cadence(point) => Line::raw(cadence_line(point)),
            Entry::Event(event) => {
                let color = match event.severity {
                    Severity::Info => theme.accent,
                    Severity::Success => theme.success,
                    Severity::Problem => theme.problem,
                };
                Line::from(vec![
                    Span::raw(format!("{:>9.3}  ", event.t)),
                    Span::styled(format!("▸ {}", event.text), Style::default().fg(color)),
                ])
            }
        }
    }
}

/// `t  L  dL/dt  ε  x  y` of one sample.
fn cadence_line(point: &Sample) -> String {
    columns([
        format!("{:.3}", point.t),
        sci(point.lyapunov, 4),
        sci(point.lyapunov_rate, 4),
        format!("{:+.4}", point.epsilon),
        format!("{:.4}", point.position.x),
        format!("{:.4}", point.position.y),
    ])
}

/// Six right-aligned columns, shared by the header and the lines.
fn columns([t, l, rate, epsilon, x, y]: [String; 6]) -> String {
    format!("{t:>9} {l:>11} {rate:>11} {epsilon:>8} {x:>10} {y:>10}")
}
