//! The workspace panel: obstacles, sensing zones, target, start, the
//! trajectory so far and the robot, on a braille canvas with equal x/y scale
//! and tick-labelled axes.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Context};
use ratatui::widgets::{Block, Widget};

use crate::model::{Robot, Scenario, Vec2};

use super::app::LawRun;
use super::scale::{nice_step, tick_label, ticks, Viewport, DOTS_PER_CELL};
use super::shapes::{Cross, Disk, EllipseOutline, Polyline, WallOutline};
use super::theme::Theme;
use super::trace::Trace;
use crate::solver::Sample;

/// Sensing zones are dashed: one dot in this many is painted.
const SENSING_DASH: usize = 3;
/// The world rectangle is widened by this fraction of its size on each side.
const MARGIN: f64 = 0.04;

/// The workspace at one playback instant.
pub struct WorkspacePanel<'a> {
    pub scenario: &'a Scenario,
    pub trace: &'a Trace,
    /// The same scenario under further laws: their paths and robots are
    /// drawn over it, one colour each.
    pub overlays: &'a [LawRun],
    pub clock: f64,
    pub theme: &'a Theme,
}

impl Widget for &WorkspacePanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let block = Block::bordered()
            .title(Line::styled(
                format!(" Workspace · {} ", self.scenario.name),
                self.theme.strong(),
            ))
            .title_bottom(self.legend(area.width));
        let inner = block.inner(area);
        block.render(area, buf);
        let (min, max) = self.world_rect();
        // Label widths depend on the ticks, and the ticks on the canvas size:
        // a first guess of the gutter is refined once.
        let mut gutter = 4;
        for _ in 0..2 {
            let Some(frame) = AxesFrame::new(inner, gutter, min, max) else {
                return;
            };
            let needed = frame
                .y_labels()
                .iter()
                .map(|(_, l)| l.len())
                .max()
                .unwrap_or(1) as u16
                + 1;
            if needed == gutter {
                break;
            }
            gutter = needed;
        }
        let Some(frame) = AxesFrame::new(inner, gutter, min, max) else {
            return;
        };
        frame.render_axes(buf, self.theme);
        Canvas::default()
            .marker(Marker::Braille)
            .x_bounds(frame.viewport.x_bounds)
            .y_bounds(frame.viewport.y_bounds)
            .paint(|ctx| self.paint(ctx, &frame.viewport))
            .render(frame.canvas, buf);
    }
}

impl WorkspacePanel<'_> {
    /// What must be visible: the workspace, start, target and, for the
    /// arm, the circles around its base.
    fn world_rect(&self) -> (Vec2, Vec2) {
        let ws = &self.scenario.workspace;
        let mut min = ws.min;
        let mut max = ws.max;
        let mut include = |p: Vec2, reach: f64| {
            min = min.inf(&(p - Vec2::repeat(reach)));
            max = max.sup(&(p + Vec2::repeat(reach)));
        };
        include(self.scenario.robot.start(), 0.0);
        include(self.scenario.target.center, self.scenario.target.radius);
        if let Robot::RpArm(arm) = &self.scenario.robot {
            // The circles drawn around the base: the link's disk with its
            // sensing ring, and the reach limit (which was clipped).
            let reach = arm
                .max_extension
                .map_or(0.0, |extension| arm.link + extension);
            include(Vec2::zeros(), (arm.link + self.scenario.d_max).max(reach));
        }
        for robot in &self.scenario.fleet {
            include(robot.robot.start, robot.robot.radius);
            include(robot.target.center, robot.target.radius);
        }
        // The whole runs, not just what is shown, so the view never jumps.
        for point in self.traces().flat_map(Trace::points) {
            include(point.position, 0.0);
        }
        for robot in 1..self.trace.robot_count() {
            for point in self.trace.robot_until(robot, f64::INFINITY) {
                include(point.position, 0.0);
            }
        }
        let margin = (max - min) * MARGIN;
        (min - margin, max + margin)
    }

    /// The first law's trace, then the overlaid laws'.
    fn traces(&self) -> impl Iterator<Item = &Trace> + Clone {
        std::iter::once(self.trace).chain(self.overlays.iter().map(|o| &o.trace))
    }

    /// The panel width, in columns, at which the world fills a panel of
    /// `height` rows exactly: wider only adds empty margins.
    pub fn preferred_width(&self, height: u16) -> u16 {
        let (min, max) = self.world_rect();
        let span = max - min;
        // Borders, axis rows and label gutter, as laid out by `AxesFrame`.
        let canvas_rows = f64::from(height.saturating_sub(4));
        let dots_wide =
            canvas_rows * f64::from(DOTS_PER_CELL.1) * span.x / span.y.max(f64::MIN_POSITIVE);
        let columns = (dots_wide / f64::from(DOTS_PER_CELL.0)).ceil();
        (columns.min(f64::from(u16::MAX - 10)) as u16).saturating_add(8)
    }

    fn paint(&self, ctx: &mut Context, viewport: &Viewport) {
        let theme = self.theme;
        let dot = viewport.units_per_dot().0;
        let scenario = self.scenario;
        if scenario.workspace.explicit {
            let (lo, hi) = (scenario.workspace.min, scenario.workspace.max);
            let corners = [lo, Vec2::new(hi.x, lo.y), hi, Vec2::new(lo.x, hi.y), lo];
            ctx.draw(&Polyline {
                points: &corners,
                color: theme.workspace_edge,
            });
        }
        let inflation = scenario.robot.radius();
        // Moving obstacles are drawn where they are at the playback time.
        let poses: Vec<(Vec2, f64)> = scenario
            .obstacles
            .iter()
            .map(|obstacle| obstacle.pose_at(self.clock))
            .collect();
        for (obstacle, &(center, angle)) in scenario.obstacles.iter().zip(&poses) {
            let sensing = inflation + obstacle.effective_d_max(scenario.d_max);
            ctx.draw(&EllipseOutline {
                center,
                semi_axes: obstacle.semi_axes.add_scalar(sensing),
                angle,
                dash: SENSING_DASH,
                color: theme.sensing_zone,
            });
        }
        for (obstacle, &(center, angle)) in scenario.obstacles.iter().zip(&poses) {
            ctx.draw(&EllipseOutline {
                center,
                semi_axes: obstacle.semi_axes,
                angle,
                dash: 1,
                color: theme.obstacle,
            });
        }
        for wall in &scenario.walls {
            let sensing = inflation + wall.effective_d_max(scenario.d_max);
            let curve = wall.curve_at(self.clock);
            for (reach, dash, color) in [
                (wall.width + sensing, SENSING_DASH, theme.sensing_zone),
                (wall.width, 1, theme.obstacle),
            ] {
                ctx.draw(&WallOutline {
                    curve: &curve,
                    reach,
                    dash,
                    color,
                });
            }
        }
        if let Robot::RpArm(arm) = &scenario.robot {
            // The artificial obstacle of Section VIII.B and its sensing zone.
            let circle = |radius: f64, dash, color| EllipseOutline {
                center: Vec2::zeros(),
                semi_axes: Vec2::repeat(radius),
                angle: 0.0,
                dash,
                color,
            };
            ctx.draw(&circle(
                arm.link + scenario.d_max,
                SENSING_DASH,
                theme.sensing_zone,
            ));
            ctx.draw(&circle(arm.link, 1, theme.arm_disk));
            // The reach limit `r ≤ r_max` is an artificial obstacle too,
            // sensed from `d_max` inside it.
            if let Some(max_extension) = arm.max_extension {
                let reach = arm.link + max_extension;
                let sensed_from = (reach - scenario.d_max).max(arm.link);
                ctx.draw(&circle(sensed_from, SENSING_DASH, theme.sensing_zone));
                ctx.draw(&circle(reach, 1, theme.arm_disk));
            }
        }
        self.paint_target(ctx, &scenario.target, dot);
        self.paint_fleet(ctx, dot);
        for (index, trace) in self.traces().enumerate() {
            let path = thin_path(trace.points_until(self.clock), dot * 0.5);
            ctx.draw(&Polyline {
                points: &path,
                color: theme.law_path(index),
            });
        }
        ctx.draw(&EllipseOutline {
            center: scenario.robot.start(),
            semi_axes: Vec2::repeat(dot * 1.5),
            angle: 0.0,
            dash: 1,
            color: theme.start,
        });
        let current = self.trace.point_at(self.clock);
        let position = current.map_or(scenario.robot.start(), |p| p.position);
        if let Robot::RpArm(arm) = &scenario.robot {
            let theta = current
                .and_then(|p| p.joints)
                .map_or_else(|| arm.initial_joints().1, |(_, theta)| theta);
            let elbow = Vec2::new(theta.cos(), theta.sin()) * arm.link;
            ctx.draw(&Polyline {
                points: &[Vec2::zeros(), elbow],
                color: theme.revolute_link,
            });
            ctx.draw(&Polyline {
                points: &[elbow, position],
                color: theme.prismatic_link,
            });
        }
        let robot_radius = scenario.robot.radius().max(dot * 1.2);
        // The other laws' robots first, in their paths' colours, so the
        // first law's is on top.
        for (index, overlay) in self.overlays.iter().enumerate() {
            if let Some(point) = overlay.trace.point_at(self.clock) {
                ctx.draw(&Disk {
                    center: point.position,
                    radius: robot_radius,
                    color: theme.law_path(index + 1),
                });
            }
        }
        ctx.draw(&Disk {
            center: position,
            radius: robot_radius,
            color: theme.robot,
        });
    }

    /// A fleet's robots after the first (which is drawn as the lone robot
    /// is): each one's target, start, trail and disk in its own colour.
    fn paint_fleet(&self, ctx: &mut Context, dot: f64) {
        let theme = self.theme;
        for (index, robot) in self.scenario.fleet.iter().enumerate().skip(1) {
            self.paint_target(ctx, &robot.target, dot);
            ctx.draw(&EllipseOutline {
                center: robot.robot.start,
                semi_axes: Vec2::repeat(dot * 1.5),
                angle: 0.0,
                dash: 1,
                color: theme.start,
            });
            let shown = self.trace.robot_until(index, self.clock);
            let path = thin_path(shown, dot * 0.5);
            ctx.draw(&Polyline {
                points: &path,
                color: theme.law_path(index),
            });
            ctx.draw(&Disk {
                center: shown.last().map_or(robot.robot.start, |p| p.position),
                radius: robot.robot.radius.max(dot * 1.2),
                color: theme.law_path(index),
            });
        }
    }

    fn paint_target(&self, ctx: &mut Context, target: &crate::model::Target, dot: f64) {
        if target.radius < dot * 2.0 {
            ctx.draw(&Disk {
                center: target.center,
                radius: target.radius,
                color: self.theme.target,
            });
        } else {
            ctx.draw(&EllipseOutline {
                center: target.center,
                semi_axes: Vec2::repeat(target.radius),
                angle: 0.0,
                dash: 1,
                color: self.theme.target,
            });
        }
        ctx.draw(&Cross {
            center: target.center,
            arm: 1,
            color: self.theme.target_centre,
        });
    }

    /// As many legend entries as fit in `width` columns of border.
    fn legend(&self, width: u16) -> Line<'static> {
        let theme = self.theme;
        let mut entries: Vec<(String, Color)> = [
            ("◯ obstacle", theme.obstacle),
            ("┄ sensing", theme.sensing_zone),
            ("● target", theme.target),
            ("○ start", theme.start),
        ]
        .into_iter()
        .map(|(text, color)| (text.to_owned(), color))
        .collect();
        if self.scenario.is_fleet() {
            entries.extend(
                self.scenario
                    .fleet
                    .iter()
                    .enumerate()
                    .map(|(index, robot)| (format!("─ {}", robot.label), theme.law_path(index))),
            );
        } else if self.overlays.is_empty() {
            entries.push(("─ path".to_owned(), theme.trajectory));
        } else {
            let laws = std::iter::once(&self.scenario.law)
                .chain(self.overlays.iter().map(|o| &o.scenario.law));
            entries.extend(
                laws.enumerate()
                    .map(|(index, law)| (format!("─ {law}"), theme.law_path(index))),
            );
        }
        if matches!(self.scenario.robot, Robot::RpArm(_)) {
            entries.push(("╱ links".to_owned(), theme.revolute_link));
        }
        let mut room = usize::from(width.saturating_sub(3));
        let mut spans = Vec::new();
        for (text, color) in entries {
            let needed = text.chars().count() + 1;
            if needed > room {
                break;
            }
            room -= needed;
            spans.push(Span::styled(format!(" {text}"), theme.fg(color)));
        }
        spans.push(Span::raw(" "));
        Line::from(spans)
    }
}

/// The positions of `points`, skipping those closer than `spacing` to the
/// last one kept (the last is always kept), so long runs stay cheap to draw.
fn thin_path(points: &[Sample], spacing: f64) -> Vec<Vec2> {
    let mut path: Vec<Vec2> = Vec::new();
    for point in points {
        if path
            .last()
            .is_none_or(|last| (point.position - last).norm() >= spacing)
        {
            path.push(point.position);
        }
    }
    if let (Some(last), Some(kept)) = (points.last(), path.last()) {
        if last.position != *kept {
            path.push(last.position);
        }
    }
    path
}

/// The canvas inside the axes: a gutter of y labels on the left, the x axis
/// and its labels in the two bottom rows.
struct AxesFrame {
    canvas: Rect,
    /// The first column x labels may use: the gutter is free on their row.
    label_left: u16,
    viewport: Viewport,
    step: f64,
}

impl AxesFrame {
    fn new(inner: Rect, gutter: u16, min: Vec2, max: Vec2) -> Option<AxesFrame> {
        let canvas = Rect {
            x: inner.x + gutter + 1,
            y: inner.y,
            width: inner.width.checked_sub(gutter + 2)?,
            height: inner.height.checked_sub(2)?,
        };
        let viewport = Viewport::fit(min, max, canvas.width, canvas.height)?;
        // One step for both axes keeps the tick grid square like the scale.
        let x_span = viewport.x_bounds[1] - viewport.x_bounds[0];
        let y_span = viewport.y_bounds[1] - viewport.y_bounds[0];
        let step = nice_step(
            (x_span / (f64::from(canvas.width) / 10.0).max(1.0))
                .max(y_span / (f64::from(canvas.height) / 3.0).max(1.0)),
        );
        Some(AxesFrame {
            canvas,
            label_left: inner.x,
            viewport,
            step,
        })
    }

    fn ticks(&self, bounds: [f64; 2]) -> Vec<f64> {
        ticks(bounds[0], bounds[1], self.step)
    }

    fn y_labels(&self) -> Vec<(u16, String)> {
        self.ticks(self.viewport.y_bounds)
            .into_iter()
            .filter_map(|y| Some((self.viewport.row_of(y)?, tick_label(y, self.step))))
            .collect()
    }

    fn render_axes(&self, buf: &mut Buffer, theme: &Theme) {
        let style = theme.dimmed();
        let axis_x = self.canvas.x - 1;
        let axis_y = self.canvas.bottom();
        for row in self.canvas.y..axis_y {
            buf.set_string(axis_x, row, "│", style);
        }
        for (row, label) in self.y_labels() {
            let y = self.canvas.y + row;
            buf.set_string(axis_x, y, "┤", style);
            let x = axis_x.saturating_sub(label.len() as u16 + 1);
            buf.set_string(x, y, &label, Style::default());
        }
        buf.set_string(axis_x, axis_y, "└", style);
        for col in self.canvas.x..self.canvas.right() {
            buf.set_string(col, axis_y, "─", style);
        }
        // Labels left to right, centred under their tick where there is room,
        // each skipped if it would touch the previous. A tick in the first
        // column has its label reach into the gutter.
        let mut free_from = self.label_left;
        for x in self.ticks(self.viewport.x_bounds) {
            let Some(col) = self.viewport.column_of(x) else {
                continue;
            };
            let col = self.canvas.x + col;
            buf.set_string(col, axis_y, "┬", style);
            let label = tick_label(x, self.step);
            let width = label.len() as u16;
            let start = col
                .saturating_sub(width / 2)
                .min((self.canvas.right() + 1).saturating_sub(width))
                .max(self.label_left);
            if start >= free_from && start + width <= self.canvas.right() + 1 {
                buf.set_string(start, axis_y + 1, &label, Style::default().fg(Color::Reset));
                free_from = start + width + 1;
            }
        }
    }
}
