//! The rules a wall of `gen --shapes` keeps, in one place for gen's
//! sampler and for explore's mutations: its sizes (a width and a reach
//! drawn like a semi-axis) and the disk its sensing zone lies in, which is
//! placed like an ellipse's sensing disk (the module docs of `gen`).

use std::ops::RangeInclusive;

use super::GenSettings;
use crate::model::{Curve, Vec2, Wall};

/// The widths `w` of walls: 0.2 to 0.8 of the smallest semi-axis.
pub(crate) fn wall_widths(settings: &GenSettings) -> RangeInclusive<f64> {
    let smallest = settings.semi_axes.0;
    0.2 * smallest..=0.8 * smallest
}

/// The reaches (a segment's half-length, an arc's radius) of a wall of
/// `width`: those of a semi-axis less the width, so that reach plus width,
/// the wall's extent beside its curve, stays within the semi-axes.
pub(crate) fn wall_reaches(settings: &GenSettings, width: f64) -> RangeInclusive<f64> {
    let (smallest, largest) = settings.semi_axes;
    smallest - width..=largest - width
}

/// Whether `wall`'s width and reach lie in the ranges gen draws from (a
/// polyline, which gen does not draw, by its half-extent).
pub(crate) fn wall_sizes_fit(wall: &Wall, settings: &GenSettings) -> bool {
    let (_, reach) = curve_disk(&wall.curve);
    wall_widths(settings).contains(&wall.width)
        && wall_reaches(settings, wall.width).contains(&reach)
}

/// The disk `(centre, radius)` that holds `wall`'s sensing zone (the points
/// within `width + d_max` of its curve): about a segment's midpoint or an
/// arc's centre (a polyline's bounding-box centre), of radius the curve's
/// reach from there plus `width + d_max`.
pub(crate) fn sensing_disk(wall: &Wall, d_max: f64) -> (Vec2, f64) {
    let (center, reach) = curve_disk(&wall.curve);
    (center, reach + wall.width + wall.effective_d_max(d_max))
}

/// A disk holding the curve: its centre and radius.
fn curve_disk(curve: &Curve) -> (Vec2, f64) {
    match curve {
        Curve::Segment { from, to } => ((from + to) / 2.0, (from - to).norm() / 2.0),
        Curve::Arc { center, radius, .. } => (*center, *radius),
        Curve::Polyline { points, .. } => {
            let (low, high) = curve.bounds();
            let center = (low + high) / 2.0;
            let reach = points
                .iter()
                .map(|point| (point - center).norm())
                .fold(0.0, f64::max);
            (center, reach)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gen::{generate, ShapeKind};

    #[test]
    fn generated_walls_keep_the_rules_they_are_drawn_by() {
        let settings = GenSettings {
            obstacles: "8".parse().expect("a count"),
            shapes: vec![ShapeKind::Segment, ShapeKind::Arc],
            ..GenSettings::default()
        };
        let mut walls = 0;
        for index in 0..20 {
            let scenario = generate(&settings, index).expect("a field").scenario;
            for wall in &scenario.walls {
                assert!(wall_sizes_fit(wall, &settings), "file {index}: {wall:?}");
                let (center, radius) = sensing_disk(wall, scenario.d_max);
                for point in wall.curve.sample(0.05) {
                    let reach = (point - center).norm() + wall.width + scenario.d_max;
                    assert!(
                        reach <= radius + 1e-12,
                        "file {index}: the zone leaves its disk"
                    );
                }
                walls += 1;
            }
        }
        assert!(walls > 100, "{walls} walls drawn");
    }
}
