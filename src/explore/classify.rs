//! What kind of failure a counterexample is: whether any law that never
//! moves away from the target could have succeeded, the aspect ratio of the
//! obstacle it failed at, and whether the straight start–target segment is
//! blocked.
//!
//! Let `e` be the target centre, `x0` the start, `R0 = ‖x0 − e‖`, `D` the
//! closed disk `‖x − e‖ ≤ R0` and `F = D` minus the (inflated) obstacles and,
//! for the arm, the disk of its link. Every law with `dL/dt ≤ 0` (the
//! paper's Theorem 2) moves along a path in `F` on which `‖x − e‖` never
//! increases. Two certificates, each sound at a stated grid resolution:
//!
//! * **avoidable**: a path from `x0` to `e` on which `‖x − e‖` never
//!   increases exists. Certified on a polar grid around `e` of [`RINGS`]
//!   rings and [`SECTORS`] sectors whose cells count only when they are
//!   wholly free (the Euclidean distance from the cell's centre to every
//!   obstacle exceeds the cell's circumradius bound): a chain of such cells
//!   from the start's cell, moving inward ring by ring along a sector or
//!   sideways within a ring, into the obstacle-free disk around `e`.
//! * **forced**: `x0` and `e` lie in different connected components of `F`,
//!   so no path in `D` at all exists. Certified on a square grid of
//!   [`CELLS`]² cells over `D`'s bounding box in which a cell is blocked only
//!   when its four corners lie in the same obstacle (obstacles are convex
//!   and disjoint, so it is then wholly blocked); the start's and the
//!   target's cells are not 8-connected through unblocked cells meeting `D`.
//! * **detour**: neither certificate holds. The free disk is connected at
//!   the grid's resolution, but no distance-non-increasing path was found:
//!   success needs a move away from the target (or passes a gap narrower
//!   than a cell). A `dL/dt ≤ 0` law cannot take it either.
//! * **moving**: some obstacle moves, or other robots share the field: `F`
//!   changes with the time, and the certificates, which are about a fixed
//!   `F`, say nothing.
//!
//! Walls count like the ellipses, as the points within `w + r_p` of their
//! curve. A wall need not be convex (an arc, a polyline), so the forced
//! test blocks a cell by a wall only when the cell's centre lies deeper in
//! it than the cell's half-diagonal, which holds the whole cell.

use serde::Serialize;

use crate::dynamics::EllipseShape;
use crate::model::{Curve, Obstacle, ObstacleShape, Robot, Scenario, Vec2};

/// Rings of the polar grid of the avoidable test.
pub(super) const RINGS: usize = 200;
/// Sectors of the polar grid of the avoidable test.
pub(super) const SECTORS: usize = 720;
/// Cells per side of the square grid of the forced test.
pub(super) const CELLS: usize = 400;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Class {
    Forced,
    Avoidable,
    Detour,
    Moving,
}

impl Class {
    pub fn name(self) -> &'static str {
        match self {
            Class::Forced => "forced",
            Class::Avoidable => "avoidable",
            Class::Detour => "detour",
            Class::Moving => "moving",
        }
    }
}

/// The class and the features of one counterexample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Classification {
    pub class: Class,
    /// `max(a, b) / min(a, b)` of the (inflated) obstacle the outcome names,
    /// or the robot came closest to; `None` when there is none (the arm's link).
    pub aspect_ratio: Option<f64>,
    /// Whether the straight segment from the start to the target centre
    /// meets an (inflated) obstacle.
    pub segment_blocked: bool,
}

/// Classifies `scenario`'s failure at obstacle `obstacle` (module docs).
pub fn classify(scenario: &Scenario, obstacle: Option<usize>) -> Classification {
    let shapes = shapes(scenario);
    let start = scenario.robot.start();
    let target = scenario.target.center;
    let class = if scenario.has_moving_obstacles() || scenario.fleet.len() > 1 {
        Class::Moving
    } else if monotone_path_exists(&shapes, start, target) {
        Class::Avoidable
    } else if disconnected(&shapes, start, target) {
        Class::Forced
    } else {
        Class::Detour
    };
    let radius = scenario.robot.radius();
    let aspect_ratio = obstacle
        .filter(|&index| index < scenario.obstacles.len())
        .map(|index| {
            let axes =
                EllipseShape::new(&scenario.obstacles[index], radius, scenario.d_max).semi_axes;
            axes.max() / axes.min()
        });
    Classification {
        class,
        aspect_ratio,
        segment_blocked: shapes.iter().any(|shape| shape.meets(start, target)),
    }
}

/// An obstacle as the certificates see it.
enum Body {
    /// An ellipse inflated by the robot radius (the arm's link a circle).
    Ellipse(EllipseShape),
    /// A wall's curve and the distance from it to the inflated surface, `w + r_p`.
    Wall(Curve, f64),
}

impl Body {
    /// The distance from `point` to the body, 0 inside.
    fn distance(&self, point: Vec2) -> f64 {
        match self {
            Body::Ellipse(shape) => shape.nearest(point).distance,
            Body::Wall(curve, depth) => ((curve.nearest(point) - point).norm() - depth).max(0.0),
        }
    }

    /// Whether every point within `reach` of `point` is outside the body.
    fn clear(&self, point: Vec2, reach: f64) -> bool {
        match self {
            Body::Ellipse(shape) => {
                (point - shape.center).norm() - shape.semi_axes.max() > reach
                    || shape.nearest(point).distance > reach
            }
            Body::Wall(..) => self.distance(point) > reach,
        }
    }

    /// Whether the body holds the whole cell from `low` to `high`: its four
    /// corners inside a convex ellipse, or its centre deeper in a wall than
    /// the half-diagonal.
    fn holds_cell(&self, low: Vec2, high: Vec2) -> bool {
        match self {
            Body::Ellipse(shape) => {
                let corners = [
                    low,
                    Vec2::new(high.x, low.y),
                    Vec2::new(low.x, high.y),
                    high,
                ];
                corners.iter().all(|&point| shape.body_value(point) <= 0.0)
            }
            Body::Wall(curve, depth) => {
                let centre = (low + high) / 2.0;
                (curve.nearest(centre) - centre).norm() + (high - low).norm() / 2.0 <= *depth
            }
        }
    }

    /// Whether the segment from `from` to `to` meets the body (exactly).
    fn meets(&self, from: Vec2, to: Vec2) -> bool {
        match self {
            Body::Ellipse(shape) => segment_meets(shape, from, to),
            Body::Wall(curve, depth) => segment_distance(curve, from, to) <= *depth,
        }
    }
}

/// The obstacles inflated by the robot radius, in order, then the walls,
/// then the arm's link disk.
fn shapes(scenario: &Scenario) -> Vec<Body> {
    let radius = scenario.robot.radius();
    let mut shapes: Vec<Body> = scenario
        .obstacles
        .iter()
        .map(|obstacle| Body::Ellipse(EllipseShape::new(obstacle, radius, scenario.d_max)))
        .collect();
    shapes.extend(
        scenario
            .walls
            .iter()
            .map(|wall| Body::Wall(wall.curve.clone(), wall.width + radius)),
    );
    if let Robot::RpArm(arm) = &scenario.robot {
        let link = Obstacle {
            label: None,
            shape: ObstacleShape::Circle,
            center: Vec2::zeros(),
            semi_axes: Vec2::repeat(arm.link),
            angle: 0.0,
            d_max: None,
            motion: None,
            span: Default::default(),
        };
        shapes.push(Body::Ellipse(EllipseShape::new(&link, 0.0, scenario.d_max)));
    }
    shapes
}

/// The avoidable certificate on the polar grid (module docs).
fn monotone_path_exists(shapes: &[Body], start: Vec2, target: Vec2) -> bool {
    let outer = (start - target).norm();
    let ring_width = outer / RINGS as f64;
    let sector_angle = std::f64::consts::TAU / SECTORS as f64;
    let clear_around_target = shapes
        .iter()
        .map(|shape| shape.distance(target))
        .fold(f64::INFINITY, f64::min);
    let offset = start - target;
    let first = (offset.y.atan2(offset.x).rem_euclid(std::f64::consts::TAU) / sector_angle)
        as usize
        % SECTORS;
    let mut reached = vec![false; SECTORS];
    reached[first] = true;
    for ring in 0..RINGS {
        let ring_outer = outer - ring as f64 * ring_width;
        let middle = ring_outer - ring_width / 2.0;
        let reach = ring_width / 2.0 + ring_outer * sector_angle / 2.0;
        let free: Vec<bool> = (0..SECTORS)
            .map(|sector| {
                let angle = (sector as f64 + 0.5) * sector_angle;
                let centre = target + middle * Vec2::new(angle.cos(), angle.sin());
                clear_of_all(shapes, centre, reach)
            })
            .collect();
        reached = spread_within_ring(&free, &reached);
        if !reached.contains(&true) {
            return false;
        }
        if ring_outer - ring_width < clear_around_target {
            return true;
        }
    }
    false
}

/// Whether every point within `reach` of `point` is outside every shape.
fn clear_of_all(shapes: &[Body], point: Vec2, reach: f64) -> bool {
    shapes.iter().all(|shape| shape.clear(point, reach))
}

/// The free cells of a ring reached from `entered` (cells reached in the
/// ring outside, or the start's) by moving sideways through free cells.
fn spread_within_ring(free: &[bool], entered: &[bool]) -> Vec<bool> {
    let count = free.len();
    let mut reached: Vec<bool> = (0..count).map(|i| free[i] && entered[i]).collect();
    let mut frontier: Vec<usize> = (0..count).filter(|&i| reached[i]).collect();
    while let Some(cell) = frontier.pop() {
        for next in [(cell + 1) % count, (cell + count - 1) % count] {
            if free[next] && !reached[next] {
                reached[next] = true;
                frontier.push(next);
            }
        }
    }
    reached
}

/// The forced certificate on the square grid (module docs).
fn disconnected(shapes: &[Body], start: Vec2, target: Vec2) -> bool {
    let radius = (start - target).norm();
    let corner = target - Vec2::repeat(radius);
    let side = 2.0 * radius / CELLS as f64;
    let cell_of = |point: Vec2| {
        let index = |value: f64| ((value / side) as usize).min(CELLS - 1);
        let offset = point - corner;
        (index(offset.x.max(0.0)), index(offset.y.max(0.0)))
    };
    let open = |(column, row): (usize, usize)| {
        let low = corner + Vec2::new(column as f64, row as f64) * side;
        let high = low + Vec2::repeat(side);
        let nearest_in_cell = target.sup(&low).inf(&high);
        let blocked = shapes.iter().any(|shape| shape.holds_cell(low, high));
        (nearest_in_cell - target).norm() <= radius && !blocked
    };
    let (from, to) = (cell_of(start), cell_of(target));
    let mut seen = vec![false; CELLS * CELLS];
    seen[from.1 * CELLS + from.0] = true;
    let mut frontier = vec![from];
    while let Some((column, row)) = frontier.pop() {
        if (column, row) == to {
            return false;
        }
        for (dx, dy) in NEIGHBOURS {
            let (Some(x), Some(y)) = (column.checked_add_signed(dx), row.checked_add_signed(dy))
            else {
                continue;
            };
            if x >= CELLS || y >= CELLS || seen[y * CELLS + x] {
                continue;
            }
            seen[y * CELLS + x] = true;
            if open((x, y)) {
                frontier.push((x, y));
            }
        }
    }
    true
}

const NEIGHBOURS: [(isize, isize); 8] = [
    (-1, -1),
    (0, -1),
    (1, -1),
    (-1, 0),
    (1, 0),
    (-1, 1),
    (0, 1),
    (1, 1),
];

/// Whether the segment from `from` to `to` meets the closed ellipse: in the
/// ellipse's frame scaled to a unit circle, whether the segment comes
/// within 1 of the origin.
fn segment_meets(shape: &EllipseShape, from: Vec2, to: Vec2) -> bool {
    let (sin, cos) = shape.angle.sin_cos();
    let local = |point: Vec2| {
        let d = point - shape.center;
        Vec2::new(
            (cos * d.x + sin * d.y) / shape.semi_axes.x,
            (-sin * d.x + cos * d.y) / shape.semi_axes.y,
        )
    };
    let (p, q) = (local(from), local(to));
    let along = q - p;
    let t = (-p.dot(&along) / along.norm_squared()).clamp(0.0, 1.0);
    (p + t * along).norm() <= 1.0
}

/// The distance between the segment from `a` to `b` and `curve`: the
/// least over the pairs of segments, and for an arc over the points where
/// the nearest-point distance can be least (the segment's ends, its
/// crossings of the arc's circle, the foot of the perpendicular from the
/// centre, and the points nearest to the arc's ends).
fn segment_distance(curve: &Curve, a: Vec2, b: Vec2) -> f64 {
    let Curve::Arc {
        center,
        radius,
        from,
        to,
    } = *curve
    else {
        return curve
            .segments()
            .into_iter()
            .map(|(p, q)| segments_distance(a, b, p, q))
            .fold(f64::INFINITY, f64::min);
    };
    let along = b - a;
    let length = along.norm_squared();
    let foot = ((center - a).dot(&along) / length).clamp(0.0, 1.0);
    // |a + s·along − c|² = R²: s² L − 2 s (c − a)·along + |a − c|² − R² = 0.
    let half = (center - a).dot(&along) / length;
    let discriminant = half * half - ((a - center).norm_squared() - radius * radius) / length;
    let mut on_segment = vec![0.0, 1.0, foot];
    if discriminant >= 0.0 {
        let root = discriminant.sqrt();
        on_segment.extend(
            [half - root, half + root]
                .into_iter()
                .filter(|s| (0.0..=1.0).contains(s)),
        );
    }
    let ends = [from, to].map(|angle| center + radius * Vec2::new(angle.cos(), angle.sin()));
    let near_ends = ends.map(|end| (nearest_on_segment(a, b, end) - end).norm());
    on_segment
        .into_iter()
        .filter(|s| s.is_finite())
        .map(|s| {
            let point = a + s * along;
            (curve.nearest(point) - point).norm()
        })
        .chain(near_ends)
        .fold(f64::INFINITY, f64::min)
}

/// The distance between the segments `ab` and `pq`: 0 when they cross,
/// else the least distance from an end of one to the other.
fn segments_distance(a: Vec2, b: Vec2, p: Vec2, q: Vec2) -> f64 {
    let cross = |u: Vec2, v: Vec2| u.x * v.y - u.y * v.x;
    let straddles =
        |a: Vec2, b: Vec2, p: Vec2, q: Vec2| cross(b - a, p - a) * cross(b - a, q - a) < 0.0;
    if straddles(a, b, p, q) && straddles(p, q, a, b) {
        return 0.0;
    }
    [
        (nearest_on_segment(p, q, a) - a).norm(),
        (nearest_on_segment(p, q, b) - b).norm(),
        (nearest_on_segment(a, b, p) - p).norm(),
        (nearest_on_segment(a, b, q) - q).norm(),
    ]
    .into_iter()
    .fold(f64::INFINITY, f64::min)
}

fn nearest_on_segment(from: Vec2, to: Vec2, point: Vec2) -> Vec2 {
    Curve::Segment { from, to }.nearest(point)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::compile;

    fn scenario(body: &str) -> Scenario {
        let text = format!("scenario \"s\" {{\n{body}\n  d_max = 1\n}}\n");
        compile("s.nav", text.as_bytes())
            .expect("compiles")
            .file
            .scenarios
            .remove(0)
    }

    #[test]
    fn a_wall_wider_than_the_disk_forces_the_failure() {
        let trap = scenario(
            "robot point_mass { start = (0.5, -3) }
             target { center = (0, 3) }
             ellipse { center = (0, 0)  axes = (10, 1) }",
        );
        let found = classify(&trap, Some(0));
        assert_eq!(found.class, Class::Forced);
        assert_eq!(found.aspect_ratio, Some(10.0));
        assert!(found.segment_blocked);
    }

    #[test]
    fn an_ellipse_one_can_slide_past_is_avoidable() {
        let slab = scenario(
            "robot point_mass { start = (0, 0) }
             target { center = (20, 0) }
             ellipse { center = (10, 0.5)  axes = (1, 3)  angle = 0.2 }",
        );
        let found = classify(&slab, Some(0));
        assert_eq!(found.class, Class::Avoidable);
        assert!(found.segment_blocked);
        let aside = scenario(
            "robot point_mass { start = (0, 0) }
             target { center = (20, 0) }
             ellipse { center = (10, 5)  axes = (2, 1) }",
        );
        let found = classify(&aside, Some(0));
        assert_eq!(found.class, Class::Avoidable);
        assert!(!found.segment_blocked);
        assert_eq!(found.aspect_ratio, Some(2.0));
    }

    /// A pocket around the start: its walls `B`, `C` cross the disk's rim,
    /// `A` closes it towards the target, and the corridors under the tips of
    /// `B` and `C` end at walls `E` whose tips lie farther from the target
    /// than the corridors: the disk is connected, but only by moving away.
    #[test]
    fn a_pocket_whose_way_out_moves_away_needs_a_detour() {
        let pocket = scenario(
            "robot point_mass { start = (0, -10) }
             target { center = (0, 0) }
             ellipse \"A\" { center = (0, -6)  axes = (6, 0.4) }
             ellipse \"B\" { center = (2.5, -9.5)  axes = (0.3, 1.5) }
             ellipse \"C\" { center = (-2.5, -9.5)  axes = (0.3, 1.5) }
             ellipse \"E\" { center = (4.5, -7.35)  axes = (0.3, 1.15) }
             ellipse \"E2\" { center = (-4.5, -7.35)  axes = (0.3, 1.15) }",
        );
        assert_eq!(classify(&pocket, Some(0)).class, Class::Detour);
        let mut closed = pocket.clone();
        for wall in &mut closed.obstacles[3..] {
            wall.center.y = -7.7;
            wall.semi_axes.y = 1.5;
        }
        assert_eq!(
            classify(&closed, Some(0)).class,
            Class::Forced,
            "tips beyond the rim close the pocket"
        );
    }

    #[test]
    fn the_arm_link_counts_as_an_obstacle() {
        let arm = scenario(
            "robot rp_arm { link = 5  start = (-8, 0.1) }
             target { center = (8, 0) }",
        );
        let found = classify(&arm, None);
        assert_eq!(
            found.class,
            Class::Avoidable,
            "sliding round a disk never moves away"
        );
        assert!(found.segment_blocked);
        assert_eq!(found.aspect_ratio, None);
    }
}
