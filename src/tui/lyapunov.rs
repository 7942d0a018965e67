//! The Lyapunov panel: `L(t)` as a braille line chart (log or linear axis),
//! and the turning angle `ε(t)` below it.

use std::f64::consts::FRAC_PI_2;

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Block, Chart, Dataset, GraphType, Widget};

use super::number::sci;
use super::theme::Theme;
use super::trace::Trace;
use crate::solver::Sample;

/// `L(t)` and `ε(t)` up to one playback instant.
pub struct LyapunovPanel<'a> {
    pub trace: &'a Trace,
    pub clock: f64,
    pub log_scale: bool,
    pub theme: &'a Theme,
}

impl Widget for &LyapunovPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let [top, bottom] =
            Layout::vertical([Constraint::Percentage(62), Constraint::Percentage(38)]).areas(area);
        self.render_lyapunov(top, buf);
        self.render_epsilon(bottom, buf);
    }
}

impl LyapunovPanel<'_> {
    fn render_lyapunov(&self, area: Rect, buf: &mut Buffer) {
        let theme = self.theme;
        let current = self.trace.point_at(self.clock);
        let value = current.map_or_else(|| "–".to_string(), |p| sci(p.lyapunov, 3));
        let axis_name = if self.log_scale { "log" } else { "linear" };
        let title = Line::from(vec![
            Span::styled(" Lyapunov ", theme.strong()),
            Span::raw(format!("L = {value} ")),
            Span::styled(format!("· {axis_name} "), theme.dimmed()),
        ]);
        let block = Block::bordered().title(title);
        let axis = if self.log_scale {
            LyapunovAxis::spanning(
                self.trace.points().iter().map(|p| p.lyapunov),
                chart_rows(area),
            )
        } else {
            LyapunovAxis::linear(self.trace.points().iter().map(|p| p.lyapunov))
        };
        let data: Vec<(f64, f64)> = self
            .shown(area)
            .filter_map(|p| Some((p.t, axis.map(p.lyapunov)?)))
            .collect();
        let dataset = Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(theme.fg(theme.lyapunov))
            .data(&data);
        Chart::new(vec![dataset])
            .block(block)
            .x_axis(self.time_axis())
            .y_axis(
                Axis::default()
                    .bounds(axis.bounds)
                    .labels(fit_labels(axis.labels, chart_rows(area))),
            )
            .render(area, buf);
    }

    fn render_epsilon(&self, area: Rect, buf: &mut Buffer) {
        let theme = self.theme;
        let current = self.trace.point_at(self.clock);
        let values = current.map_or_else(
            || "–".to_string(),
            |p| format!("ε = {:+.3} rad · ‖u‖ = {:.3} ", p.epsilon, p.speed),
        );
        // The name goes first when the border is too short for it all.
        let name = " Turning ";
        let room = usize::from(area.width.saturating_sub(2));
        let title = if name.len() + values.chars().count() <= room {
            Line::from(vec![Span::styled(name, theme.strong()), Span::raw(values)])
        } else {
            Line::from(vec![Span::raw(" "), Span::raw(values)])
        };
        let data: Vec<(f64, f64)> = self
            .shown(area)
            .filter(|p| p.epsilon.is_finite())
            .map(|p| (p.t, p.epsilon))
            .collect();
        let dataset = Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(theme.fg(theme.epsilon))
            .data(&data);
        // Three labels need three rows; fewer rows would overprint them.
        let labels = fit_labels(
            ["-π/2", "0", "π/2"].map(String::from).to_vec(),
            chart_rows(area),
        );
        let y_axis = Axis::default()
            .bounds([-FRAC_PI_2, FRAC_PI_2])
            .labels(labels);
        Chart::new(vec![dataset])
            .block(Block::bordered().title(title))
            .x_axis(self.time_axis())
            .y_axis(y_axis)
            .render(area, buf);
    }

    /// The x axis spans the whole run (what is known of it), so the curve
    /// grows from the left as playback advances.
    fn time_axis(&self) -> Axis<'static> {
        let end = self.trace.latest_time().max(f64::MIN_POSITIVE);
        // About three significant digits, so short runs keep their midpoint.
        let decimals = match end {
            e if e >= 100.0 => 0,
            e if e >= 1.0 => 1,
            _ => 2,
        };
        Axis::default().bounds([0.0, end]).labels([
            "0".to_string(),
            format!("{:.decimals$}", end / 2.0),
            format!("t={end:.decimals$}"),
        ])
    }

    /// The samples up to the clock, at most a few per braille dot column.
    fn shown(&self, area: Rect) -> impl Iterator<Item = &Sample> {
        let points = self.trace.points_until(self.clock);
        let columns = usize::from(area.width) * 2 * 2;
        let stride = (self.trace.points().len() / columns.max(1)).max(1);
        let last = points.len().saturating_sub(1);
        points
            .iter()
            .enumerate()
            .filter(move |(i, _)| i.is_multiple_of(stride) || *i == last)
            .map(|(_, p)| p)
    }
}

/// Rows of the plotting area inside the chart's border and x axis.
fn chart_rows(area: Rect) -> u16 {
    area.height.saturating_sub(4)
}

/// The labels if each gets a row of its own, else just the two ends, or
/// none: the chart spreads labels evenly and would overprint them.
fn fit_labels(mut labels: Vec<String>, rows: u16) -> Vec<String> {
    match usize::from(rows) {
        0 | 1 => Vec::new(),
        rows if rows < labels.len() => {
            labels.drain(1..labels.len() - 1);
            labels
        }
        _ => labels,
    }
}

/// A y axis for `L`: bounds, labels, and the map from `L` to chart units.
struct LyapunovAxis {
    log: bool,
    bounds: [f64; 2],
    labels: Vec<String>,
}

impl LyapunovAxis {
    /// Whole decades around every positive value, labelled evenly, at most
    /// one label every other row.
    fn spanning(values: impl Iterator<Item = f64>, rows: u16) -> LyapunovAxis {
        let (lo, hi) = values
            .filter(|v| v.is_finite() && *v > 0.0)
            .map(f64::log10)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        let (mut lo, hi) = if lo.is_finite() {
            (
                lo.floor() as i32,
                (hi.ceil() as i32).max(lo.floor() as i32 + 1),
            )
        } else {
            (-1, 1)
        };
        let max_labels = (i32::from(rows) / 2 + 1).max(2);
        let step = (hi - lo + max_labels - 2) / (max_labels - 1);
        let step = step.max(1);
        // Widen downwards so the labels split the axis evenly.
        lo -= (step - (hi - lo) % step) % step;
        LyapunovAxis {
            log: true,
            bounds: [f64::from(lo), f64::from(hi)],
            labels: (lo..=hi)
                .step_by(step as usize)
                .map(|e| format!("1e{e}"))
                .collect(),
        }
    }

    fn linear(values: impl Iterator<Item = f64>) -> LyapunovAxis {
        let hi = values.filter(|v| v.is_finite()).fold(0.0, f64::max);
        let hi = if hi > 0.0 { hi } else { 1.0 };
        LyapunovAxis {
            log: false,
            bounds: [0.0, hi],
            labels: vec!["0".into(), compact(hi / 2.0), compact(hi)],
        }
    }

    fn map(&self, value: f64) -> Option<f64> {
        if !value.is_finite() {
            None
        } else if self.log {
            (value > 0.0).then(|| value.log10())
        } else {
            Some(value)
        }
    }
}

/// A short axis label: plain decimals for moderate values, else exponent form.
fn compact(value: f64) -> String {
    if (0.01..1000.0).contains(&value.abs()) {
        format!("{value:.2}")
    } else {
        format!("{value:.1e}")
    }
}
