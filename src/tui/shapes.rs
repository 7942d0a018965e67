//! Canvas shapes for the workspace: ellipse outlines (rotated, optionally
//! dashed), wall outlines, filled disks and polylines, drawn dot by dot so
//! that their size follows the viewport.

use ratatui::style::Color;
use ratatui::widgets::canvas::{Painter, Shape};

use crate::model::{Curve, Vec2};

/// An ellipse outline with semi-axes `(a, b)`, its `a` axis rotated by `angle`.
#[derive(Debug, Clone, Copy)]
pub(super) struct EllipseOutline {
    pub center: Vec2,
    pub semi_axes: Vec2,
    pub angle: f64,
    /// Paint one dot out of this many along the outline (1 = solid).
    pub dash: usize,
    pub color: Color,
}

impl Shape for EllipseOutline {
    fn draw(&self, painter: &mut Painter) {
        let unit = dot_size(painter);
        // Enough samples that neighbouring ones are about half a dot apart.
        let perimeter = std::f64::consts::TAU * self.semi_axes.x.max(self.semi_axes.y);
        let samples = ((perimeter / (unit * 0.5)).ceil() as usize).clamp(16, 20_000);
        let (sin, cos) = self.angle.sin_cos();
        let mut last_dot = None;
        let mut painted = 0usize;
        for k in 0..samples {
            let phi = std::f64::consts::TAU * k as f64 / samples as f64;
            let local = Vec2::new(self.semi_axes.x * phi.cos(), self.semi_axes.y * phi.sin());
            let world = self.center
                + Vec2::new(cos * local.x - sin * local.y, sin * local.x + cos * local.y);
            let Some(dot) = painter.get_point(world.x, world.y) else {
                continue;
            };
            if last_dot == Some(dot) {
                continue;
            }
            last_dot = Some(dot);
            // Dash by dots actually painted, so the pattern is even on screen.
            if painted.is_multiple_of(self.dash.max(1)) {
                painter.paint(dot.0, dot.1, self.color);
            }
            painted += 1;
        }
    }
}

/// The outline of the points within `reach` of a wall's curve (a capsule
/// round a segment), optionally dashed: circles of radius `reach` about
/// points along the curve, keeping the dots no nearer the curve than
/// `reach`, so that only the outer boundary shows.
#[derive(Debug, Clone, Copy)]
pub(super) struct WallOutline<'a> {
    pub curve: &'a Curve,
    pub reach: f64,
    /// Paint one dot out of this many (1 = solid).
    pub dash: usize,
    pub color: Color,
}

/// At most this many points along a wall's curve are used to draw it.
const MAX_WALL_SAMPLES: usize = 2_000;

impl Shape for WallOutline<'_> {
    fn draw(&self, painter: &mut Painter) {
        let unit = dot_size(painter);
        let (lo, hi) = self.curve.bounds();
        let length = (hi - lo).norm() + self.reach;
        let spacing = (unit * 0.5).max(length / MAX_WALL_SAMPLES as f64);
        let around = ((std::f64::consts::TAU * self.reach / spacing).ceil() as usize).clamp(8, 256);
        let mut painted = 0usize;
        for center in self.curve.sample(spacing) {
            for k in 0..around {
                let phi = std::f64::consts::TAU * k as f64 / around as f64;
                let point = center + Vec2::new(phi.cos(), phi.sin()) * self.reach;
                let distance = (point - self.curve.nearest(point)).norm();
                if distance < self.reach - unit * 0.5 {
                    continue;
                }
                if painted.is_multiple_of(self.dash.max(1)) {
                    paint_world(painter, point, self.color);
                }
                painted += 1;
            }
        }
    }
}

/// A filled disk.
#[derive(Debug, Clone, Copy)]
pub(super) struct Disk {
    pub center: Vec2,
    pub radius: f64,
    pub color: Color,
}

impl Shape for Disk {
    fn draw(&self, painter: &mut Painter) {
        let unit = dot_size(painter);
        let reach = (self.radius / unit).ceil() as i64;
        for i in -reach..=reach {
            for j in -reach..=reach {
                let offset = Vec2::new(i as f64, j as f64) * unit;
                if offset.norm() <= self.radius + unit * 0.25 {
                    let world = self.center + offset;
                    if let Some((x, y)) = painter.get_point(world.x, world.y) {
                        painter.paint(x, y, self.color);
                    }
                }
            }
        }
    }
}

/// Straight segments through the given points, every dot painted.
#[derive(Debug, Clone, Copy)]
pub(super) struct Polyline<'a> {
    pub points: &'a [Vec2],
    pub color: Color,
}

impl Shape for Polyline<'_> {
    fn draw(&self, painter: &mut Painter) {
        let unit = dot_size(painter);
        if let [only] = self.points {
            paint_world(painter, *only, self.color);
        }
        for pair in self.points.windows(2) {
            let (from, to) = (pair[0], pair[1]);
            let steps = ((to - from).norm() / (unit * 0.5)).ceil().min(100_000.0) as usize;
            for k in 0..=steps {
                let s = if steps == 0 {
                    0.0
                } else {
                    k as f64 / steps as f64
                };
                paint_world(painter, from + (to - from) * s, self.color);
            }
        }
    }
}

/// A `+` of dots `arm` dots long each way, the same size at any zoom.
#[derive(Debug, Clone, Copy)]
pub(super) struct Cross {
    pub center: Vec2,
    pub arm: usize,
    pub color: Color,
}

impl Shape for Cross {
    fn draw(&self, painter: &mut Painter) {
        let (Some((x, y)), Some(last)) = (
            painter.get_point(self.center.x, self.center.y),
            last_dot(painter),
        ) else {
            return;
        };
        let arm = self.arm as isize;
        for d in -arm..=arm {
            for (dx, dy) in [(d, 0), (0, d)] {
                let (px, py) = (x as isize + dx, y as isize + dy);
                // The painter wraps out-of-range dots onto the next row, so
                // they must not reach it.
                if (0..=last.0 as isize).contains(&px) && (0..=last.1 as isize).contains(&py) {
                    painter.paint(px as usize, py as usize, self.color);
                }
            }
        }
    }
}

fn paint_world(painter: &mut Painter, point: Vec2, color: Color) {
    if let Some((x, y)) = painter.get_point(point.x, point.y) {
        painter.paint(x, y, color);
    }
}

/// The bottom-right dot of the canvas.
fn last_dot(painter: &Painter) -> Option<(usize, usize)> {
    let (x_bounds, y_bounds) = painter.bounds();
    painter.get_point(x_bounds[1], y_bounds[0])
}

/// World units per dot (the viewport has equal scale, so x is enough).
fn dot_size(painter: &Painter) -> f64 {
    let span = painter.bounds().0[1] - painter.bounds().0[0];
    match last_dot(painter) {
        Some((last, _)) if last > 0 => span / last as f64,
        _ => span.max(f64::MIN_POSITIVE),
    }
}
