//! The warnings of walls: overlaps with other walls and with ellipses (the
//! paper's Assumption 1, as for ellipses) and a target inside a wall's
//! sensing zone.
//!
//! Overlaps are judged on points sampled along each wall's curve, at most a
//! quarter of the thinner width apart, so a miss between samples is at
//! most that much. A polyline is one obstacle: its own segments meet at
//! its joints, and that is never an overlap.

use super::super::diagnostics::{self as diag, Diagnostic};
use super::super::geometry::Ellipse;
use super::super::lower::Lowered;
use super::super::{Vec2, Wall};
use super::{MAX_OVERLAP_REPORTS, MAX_SENSING_REPORTS};

/// One overlapping pair: the later obstacle's header, the earlier one's,
/// and their names.
type Overlap = (usize, usize, String, String);

pub(super) fn warn_overlaps(scenario: &Lowered, report: &mut dyn FnMut(Diagnostic)) {
    let radius = super::widest_radius(scenario);
    let mut pairs: Vec<Overlap> = Vec::new();
    let headers = &scenario.wall_headers;
    for (j, wall) in scenario.walls.iter().enumerate() {
        for (i, earlier) in scenario.walls[..j].iter().enumerate() {
            if walls_overlap(earlier, wall, radius) {
                pairs.push((j, i, wall.display_name(j), earlier.display_name(i)));
            }
        }
    }
    let mut with_ellipses: Vec<Overlap> = Vec::new();
    for (j, wall) in scenario.walls.iter().enumerate() {
        for (i, obstacle) in scenario.obstacles.iter().enumerate() {
            if wall_meets_ellipse(wall, &obstacle.ellipse().grown(radius), radius) {
                with_ellipses.push((j, i, wall.display_name(j), obstacle.display_name(i)));
            }
        }
    }
    let both = pairs.iter().map(|p| (p, headers[p.1])).chain(
        with_ellipses
            .iter()
            .map(|p| (p, scenario.obstacle_headers[p.1])),
    );
    for ((j, _, later, earlier), earlier_header) in both.take(MAX_OVERLAP_REPORTS) {
        report(diag::obstacles_overlap(
            headers[*j],
            earlier_header,
            (earlier, later),
            radius > 0.0,
        ));
    }
    let count = pairs.len() + with_ellipses.len();
    if count > MAX_OVERLAP_REPORTS {
        report(diag::more_overlaps(
            headers[scenario.walls.len() - 1],
            count - MAX_OVERLAP_REPORTS,
        ));
    }
}

/// Points along `wall`'s curve, spaced for the overlap tests with a wall of
/// width `other_width`.
fn samples(wall: &Wall, other_width: f64) -> Vec<Vec2> {
    wall.curve.sample(wall.width.min(other_width) / 4.0)
}

/// Whether two walls, inflated by `radius`, share a point: their curves
/// come within the sum of their inflated widths.
fn walls_overlap(first: &Wall, second: &Wall, radius: f64) -> bool {
    let reach = first.width + second.width + 2.0 * radius;
    if !boxes_meet(first, second, reach) {
        return false;
    }
    samples(second, first.width)
        .iter()
        .any(|&p| first.distance_to_curve(p) <= reach)
}

/// Whether `wall`, inflated by `radius`, meets the (inflated) `ellipse`: a
/// point of the curve within the wall's width of it, judged by the ellipse
/// grown by that width, which holds every point that near.
fn wall_meets_ellipse(wall: &Wall, ellipse: &Ellipse, radius: f64) -> bool {
    let zone = ellipse.grown(wall.width + radius);
    let (min, max) = wall.curve.bounds();
    let half = zone.half_extent();
    let apart = (zone.center - half).sup(&min) - (zone.center + half).inf(&max);
    if apart.x > 0.0 || apart.y > 0.0 {
        return false;
    }
    samples(wall, ellipse.semi_axes.min())
        .iter()
        .any(|&p| zone.contains(p))
}

/// Whether the bounding boxes of two curves come within `reach`.
fn boxes_meet(first: &Wall, second: &Wall, reach: f64) -> bool {
    let (a_min, a_max) = first.curve.bounds();
    let (b_min, b_max) = second.curve.bounds();
    let gap = a_min.sup(&b_min) - a_max.inf(&b_max);
    gap.x <= reach && gap.y <= reach
}

/// Each robot's target centre inside a wall's sensing zone, inflated by
/// that robot's radius.
pub(super) fn warn_sensing_zones(scenario: &Lowered, report: &mut dyn FnMut(Diagnostic)) {
    for placed in super::placed_robots(scenario) {
        let (radius, target) = (placed.radius, placed.target);
        let inside = scenario.walls.iter().enumerate().filter(|(_, wall)| {
            let reach = wall.width + radius + wall.effective_d_max(scenario.d_max);
            wall.distance_to_curve(target) < reach
        });
        for (index, wall) in inside.take(MAX_SENSING_REPORTS) {
            report(diag::target_in_sensing_zone(
                placed.target_span,
                scenario.wall_headers[index],
                &wall.display_name(index),
            ));
        }
    }
}
