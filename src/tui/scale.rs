//! World-to-screen mapping with equal x and y scale, and axis ticks.
//!
//! A braille cell holds 2×4 dots and a terminal cell is about twice as tall
//! as it is wide, so one dot is roughly square. Giving both axes the same
//! number of world units per dot therefore keeps circles round at any
//! terminal size.

use crate::model::Vec2;

/// Braille dots per terminal cell, horizontally and vertically.
pub const DOTS_PER_CELL: (u16, u16) = (2, 4);

/// The world rectangle a canvas of a given cell size shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Viewport {
    pub x_bounds: [f64; 2],
    pub y_bounds: [f64; 2],
    /// Canvas size in dots.
    pub dots: (u16, u16),
}

impl Viewport {
    /// The smallest viewport of `cols × rows` cells that contains the world
    /// rectangle `[min, max]`, centred on it, with one world unit per dot on
    /// both axes. `None` when the canvas has no room or the rectangle is not
    /// finite.
    pub fn fit(min: Vec2, max: Vec2, cols: u16, rows: u16) -> Option<Viewport> {
        let dots = (cols * DOTS_PER_CELL.0, rows * DOTS_PER_CELL.1);
        if dots.0 < 2 || dots.1 < 2 || !(min.iter().chain(max.iter()).all(|v| v.is_finite())) {
            return None;
        }
        // ratatui maps the bounds onto the centres of the first and last dot,
        // so a span covers `dots − 1` dot pitches.
        let pitches = (f64::from(dots.0 - 1), f64::from(dots.1 - 1));
        let span = max - min;
        let unit_per_dot = (span.x / pitches.0)
            .max(span.y / pitches.1)
            .max(f64::MIN_POSITIVE);
        let centre = (min + max) / 2.0;
        let half = (
            pitches.0 * unit_per_dot / 2.0,
            pitches.1 * unit_per_dot / 2.0,
        );
        Some(Viewport {
            x_bounds: [centre.x - half.0, centre.x + half.0],
            y_bounds: [centre.y - half.1, centre.y + half.1],
            dots,
        })
    }

    /// World units per dot along x and along y (equal by construction).
    pub fn units_per_dot(&self) -> (f64, f64) {
        (
            (self.x_bounds[1] - self.x_bounds[0]) / f64::from(self.dots.0 - 1),
            (self.y_bounds[1] - self.y_bounds[0]) / f64::from(self.dots.1 - 1),
        )
    }

    /// The terminal column (from the canvas's left edge) holding world `x`.
    pub fn column_of(&self, x: f64) -> Option<u16> {
        let dot = (x - self.x_bounds[0]) / self.units_per_dot().0;
        dot_index(dot, self.dots.0).map(|d| d / DOTS_PER_CELL.0)
    }

    /// The terminal row (from the canvas's top edge) holding world `y`.
    pub fn row_of(&self, y: f64) -> Option<u16> {
        let dot = (self.y_bounds[1] - y) / self.units_per_dot().1;
        dot_index(dot, self.dots.1).map(|d| d / DOTS_PER_CELL.1)
    }
}

fn dot_index(dot: f64, dots: u16) -> Option<u16> {
    let rounded = dot.round();
    (rounded >= 0.0 && rounded < f64::from(dots)).then_some(rounded as u16)
}

/// The multiples of `step` inside `[lo, hi]`.
pub fn ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && step.is_finite() && step > 0.0) || hi < lo {
        return Vec::new();
    }
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last)
        .map(|k| k as f64 * step)
        // -0.0 would print as "-0".
        .map(|v| if v == 0.0 { 0.0 } else { v })
        .collect()
}

/// The smallest of 1, 2, 5 × 10^k that is at least `raw`.
pub fn nice_step(raw: f64) -> f64 {
    let magnitude = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * magnitude)
        .find(|&step| step >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * magnitude)
}

/// A tick label with just enough decimals for the tick step.
pub fn tick_label(value: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    format!("{value:.decimals$}")
}
