//! The shortest collision-free path (`navsim::planning`): closed forms,
//! polygon bounds computed independently, and the failures it reports.

use std::f64::consts::PI;

use navsim::dynamics::walls::WallShape;
use navsim::dynamics::EllipseShape;
use navsim::model::{Obstacle, Vec2};
use navsim::planning::{shortest_path, try_shortest_path, ShortestPathError, ERROR_BOUND};
use proptest::prelude::*;

use super::scenarios::{ellipse, v};

/// An obstacle with semi-axes `a`, `b` rotated by `angle`, inflated by a
/// robot radius of 0.2.
pub(super) fn inflated(center: Vec2, a: f64, b: f64, angle: f64) -> EllipseShape {
    let obstacle = Obstacle {
        angle,
        ..ellipse(center, a - 0.2, b - 0.2)
    };
    EllipseShape::new(&obstacle, 0.2, 1.0)
}

pub(super) fn circle(center: Vec2, r: f64) -> EllipseShape {
    inflated(center, r, r, 0.0)
}

pub(super) fn length(start: Vec2, goal: Vec2, obstacles: &[EllipseShape]) -> f64 {
    shortest_path(start, goal, obstacles, &[])
        .expect("a path exists")
        .length
}

pub(super) fn assert_close(got: f64, want: f64) {
    assert!(
        (got - want).abs() <= ERROR_BOUND * want,
        "{got} vs {want}: off by {:e}",
        (got - want) / want
    );
}

/// Around a circle of radius `r` centred between start and goal, each at
/// distance `d` from it: two tangents and the arc between their touching
/// points, which lie `acos(r/d)` from the axis.
pub(super) fn around_circle(d: f64, r: f64) -> f64 {
    2.0 * (d * d - r * r).sqrt() + r * (PI - 2.0 * (r / d).acos())
}

#[test]
fn without_obstacles_the_path_is_the_straight_line() {
    let (start, goal) = (v(1.0, -2.0), v(4.0, 2.0));
    let path = shortest_path(start, goal, &[], &[]).unwrap();
    assert_eq!(path.length, 5.0);
    assert_eq!(path.points, vec![start, goal]);
    assert_eq!(path.error_bound, ERROR_BOUND);
}

#[test]
fn an_obstacle_off_the_line_changes_nothing() {
    let (start, goal) = (v(-5.0, 0.0), v(5.0, 0.0));
    let path = shortest_path(start, goal, &[circle(v(0.0, 1.5), 1.0)], &[]).unwrap();
    assert_eq!(path.length, 10.0);
}

#[test]
fn around_one_circle_the_length_is_the_closed_form() {
    let (start, goal) = (v(-4.0, 0.0), v(4.0, 0.0));
    assert_close(
        length(start, goal, &[circle(v(0.0, 0.0), 1.5)]),
        around_circle(4.0, 1.5),
    );
}

/// Two circles of radius `r` at `(±h, 0)`, `h < r`, block like one stadium:
/// the path wraps the first, runs along the common tangent, wraps the
/// second; none slips through where they overlap.
#[test]
fn two_overlapping_circles_act_as_one_obstacle() {
    let (h, r, d) = (0.8, 1.0, 5.0);
    let obstacles = [circle(v(-h, 0.0), r), circle(v(h, 0.0), r)];
    let got = length(v(-d, 0.0), v(d, 0.0), &obstacles);
    assert_close(got, around_circle(d - h, r) + 2.0 * h);
}

/// The path around one rotated ellipse lies between the paths around its
/// inscribed and its circumscribed polygons of 100 000 sides (shorter
/// chain of the convex hull of the polygon, start and goal), which are
/// within 1e-9 of each other.
#[test]
fn around_an_ellipse_the_length_is_between_polygon_bounds() {
    let shape = inflated(v(0.3, -0.2), 3.0, 1.0, 0.4);
    let (start, goal) = (v(-6.0, 0.5), v(5.0, -0.3));
    let got = length(start, goal, &[shape]);
    let around = |polygon: Vec<Vec2>| hull_path(start, goal, polygon);
    let lower = around(polygon(&shape, 100_000, false));
    let upper = around(polygon(&shape, 100_000, true));
    assert!(upper - lower < ERROR_BOUND * lower, "{lower} .. {upper}");
    assert!(lower <= got * (1.0 + 1e-12) && got <= upper * (1.0 + 1e-12));
    assert!(
        got > (goal - start).norm() + 0.4,
        "the ellipse blocks the line"
    );
}

/// The path from `start` to `goal` around one convex polygon that blocks
/// the segment between them: the shorter of the two chains joining them on
/// the convex hull of all three (Andrew's monotone chain).
fn hull_path(start: Vec2, goal: Vec2, mut points: Vec<Vec2>) -> f64 {
    points.extend([start, goal]);
    let hull = convex_hull(points);
    let index = |q: Vec2| hull.iter().position(|&p| p == q).expect("on the hull");
    let (from, to) = (index(start), index(goal));
    let n = hull.len();
    let chain = |from: usize, to: usize| -> f64 {
        let steps = (to + n - from) % n;
        (0..steps)
            .map(|k| (hull[(from + k + 1) % n] - hull[(from + k) % n]).norm())
            .sum()
    };
    chain(from, to).min(chain(to, from))
}

/// The convex hull of `points`, counter-clockwise (Andrew's monotone chain).
pub(super) fn convex_hull(mut points: Vec<Vec2>) -> Vec<Vec2> {
    points.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let mut hull: Vec<Vec2> = Vec::new();
    for pass in [points.clone(), points.into_iter().rev().collect()] {
        let floor = hull.len();
        for p in pass {
            while hull.len() >= floor + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// `(b − a) × (c − a)`.
pub(super) fn cross(a: Vec2, b: Vec2, c: Vec2) -> f64 {
    (b - a).perp(&(c - a))
}

/// The `sides`-gon inscribed in the ellipse (vertices on it), or the one
/// circumscribed about it (sides touching it), counter-clockwise.
pub(super) fn polygon(shape: &EllipseShape, sides: usize, circumscribed: bool) -> Vec<Vec2> {
    let (s, c) = shape.angle.sin_cos();
    let (a, b) = (shape.semi_axes.x, shape.semi_axes.y);
    let step = 2.0 * PI / sides as f64;
    let (radius, offset) = if circumscribed {
        (1.0 / (0.5 * step).cos(), 0.5 * step)
    } else {
        (1.0, 0.0)
    };
    (0..sides)
        .map(|k| {
            let t = k as f64 * step + offset;
            let (x, y) = (radius * a * t.cos(), radius * b * t.sin());
            shape.center + v(c * x - s * y, s * x + c * y)
        })
        .collect()
}

#[test]
fn a_goal_enclosed_by_overlapping_obstacles_has_no_path() {
    let ring: Vec<_> = (0..12)
        .map(|k| {
            let angle = k as f64 * PI / 6.0;
            inflated(2.0 * v(angle.cos(), angle.sin()), 0.7, 0.5, angle + 1.0)
        })
        .collect();
    let (start, goal) = (v(5.0, 0.3), v(0.1, 0.0));
    assert_eq!(
        try_shortest_path(start, goal, &ring, &[]),
        Err(ShortestPathError::NoPath)
    );
    let mut opened = ring.clone();
    opened.remove(6);
    let path = shortest_path(start, goal, &opened, &[]).expect("the ring has a gap");
    assert!(
        path.length > (goal - start).norm() + 4.0,
        "around to the far side"
    );
    assert_polyline_is_clear(&path.points, &opened, &[]);
}

#[test]
fn a_start_or_goal_inside_an_obstacle_has_no_path() {
    let obstacles = [circle(v(5.0, 5.0), 1.0), circle(v(0.0, 0.0), 1.0)];
    let outside = v(3.0, 0.0);
    assert_eq!(
        try_shortest_path(v(0.5, 0.0), outside, &obstacles, &[]),
        Err(ShortestPathError::StartInside { obstacle: 1 })
    );
    assert_eq!(
        try_shortest_path(outside, v(5.0, 5.5), &obstacles, &[]),
        Err(ShortestPathError::GoalInside { obstacle: 0 })
    );
    let on_the_boundary = v(1.0, 0.0);
    assert!(shortest_path(on_the_boundary, outside, &obstacles, &[]).is_none());
}

/// Obstacles no path of the length in question can reach are left out, so
/// a huge field far from the way costs nothing; too many near the way are
/// refused, which is not "no path".
#[test]
fn too_many_obstacles_near_the_way_are_refused_not_reported_as_no_path() {
    let limit = navsim::planning::MAX_OBSTACLES;
    let (start, goal) = (v(-1.0, 0.0), v(101.0, 0.0));
    let along: Vec<_> = (0..=limit)
        .map(|k| circle(v(k as f64 * 100.0 / limit as f64, 0.5), 0.05))
        .collect();
    assert_eq!(
        try_shortest_path(start, goal, &along, &[]),
        Err(ShortestPathError::TooManyObstacles {
            count: limit + 1,
            limit
        })
    );
    let far: Vec<_> = (0..100_000)
        .map(|k| circle(v((k % 1000) as f64, 1000.0 + (k / 1000) as f64), 0.3))
        .chain([circle(v(50.0, 0.0), 1.0)])
        .collect();
    let got = length(start, goal, &far);
    assert_close(got, around_circle(51.0, 1.0));
}
/// Mirroring the field in the x axis, or swapping start and goal, keeps the
/// length.
#[test]
fn symmetric_problems_have_equal_lengths() {
    let field = [
        inflated(v(-1.0, 0.4), 1.2, 0.5, 0.3),
        inflated(v(1.5, -0.2), 0.9, 0.6, -0.8),
        circle(v(0.3, 1.4), 0.7),
    ];
    let (start, goal) = (v(-4.0, 0.1), v(4.0, -0.2));
    let mirror = |x: Vec2| v(x.x, -x.y);
    let mirrored: Vec<_> = field
        .iter()
        .map(|o| inflated(mirror(o.center), o.semi_axes.x, o.semi_axes.y, -o.angle))
        .collect();
    let there = length(start, goal, &field);
    assert!(there > (goal - start).norm() + 0.1);
    let back = length(goal, start, &field);
    let mirrored = length(mirror(start), mirror(goal), &mirrored);
    assert!((there - back).abs() < 1e-12 * there, "{there} vs {back}");
    assert!(
        (there - mirrored).abs() < 1e-12 * there,
        "{there} vs {mirrored}"
    );
}

/// Every point along the polyline is outside every obstacle, up to the
/// tolerance within which a tangent touches.
pub(super) fn assert_polyline_is_clear(
    points: &[Vec2],
    obstacles: &[EllipseShape],
    walls: &[WallShape],
) {
    for pair in points.windows(2) {
        for k in 0..=32 {
            let x = pair[0] + (pair[1] - pair[0]) * (k as f64 / 32.0);
            for (l, obstacle) in obstacles.iter().enumerate() {
                let value = obstacle.body_value(x);
                assert!(value > -1e-9, "{x} is inside #{l}: R = {value:e}");
            }
            for (l, wall) in walls.iter().enumerate() {
                let value = wall.body_value(x);
                assert!(value > -1e-9, "{x} is inside wall#{l}: R = {value:e}");
            }
        }
    }
}

pub(super) fn polyline_length(points: &[Vec2]) -> f64 {
    points.windows(2).map(|p| (p[1] - p[0]).norm()).sum()
}

/// The length of the shortest path among convex polygons, by Dijkstra on
/// their visibility graph: a segment between two vertices is usable when it
/// crosses no side and its midpoint is in no polygon (deeper than rounding:
/// the midpoint of a side is on it).
pub(super) fn polygon_path(start: Vec2, goal: Vec2, polygons: &[Vec<Vec2>]) -> Option<f64> {
    let mut vertices = vec![start, goal];
    vertices.extend(polygons.iter().flatten());
    let sides: Vec<(Vec2, Vec2)> = polygons
        .iter()
        .flat_map(|p| (0..p.len()).map(|k| (p[k], p[(k + 1) % p.len()])))
        .collect();
    let inside = |x: Vec2, polygon: &Vec<Vec2>| {
        (0..polygon.len()).all(|k| cross(polygon[k], polygon[(k + 1) % polygon.len()], x) > 1e-12)
    };
    let visible = |p: Vec2, q: Vec2| {
        !sides.iter().any(|&(a, b)| crosses(p, q, a, b))
            && !polygons
                .iter()
                .any(|polygon| inside(0.5 * (p + q), polygon))
    };
    let n = vertices.len();
    let mut distance = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    distance[0] = 0.0;
    while let Some(u) = (0..n)
        .filter(|&k| !done[k] && distance[k].is_finite())
        .min_by(|&a, &b| distance[a].total_cmp(&distance[b]))
    {
        done[u] = true;
        if u == 1 {
            return Some(distance[1]);
        }
        for w in 0..n {
            let through = distance[u] + (vertices[w] - vertices[u]).norm();
            if !done[w] && through < distance[w] && visible(vertices[u], vertices[w]) {
                distance[w] = through;
            }
        }
    }
    None
}

/// True when the segments `pq` and `ab` cross at a point inside both.
fn crosses(p: Vec2, q: Vec2, a: Vec2, b: Vec2) -> bool {
    let (d1, d2) = (cross(p, q, a), cross(p, q, b));
    let (d3, d4) = (cross(a, b, p), cross(a, b, q));
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

fn field_strategy() -> impl Strategy<Value = Vec<EllipseShape>> {
    let obstacle = (
        -3.0..3.0f64,
        -2.0..2.0f64,
        0.3..1.5f64,
        0.25..1.0f64,
        -PI..PI,
    )
        .prop_map(|(x, y, a, b, angle)| inflated(v(x, y), a, b, angle));
    prop::collection::vec(obstacle, 1..5)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// On random fields, obstacles overlapping or not: the path is no
    /// shorter than the straight line, its drawing is clear of every
    /// obstacle and a little longer than it, and its length lies between
    /// the shortest paths among the inscribed and the circumscribed
    /// 48-gons (which bound it; 48 sides put them within ~0.2 % of it).
    #[test]
    fn random_fields_agree_with_polygon_bounds(field in field_strategy(), side in -1.0..1.0f64) {
        let (start, goal) = (v(-6.0, 2.0 * side), v(6.0, -side));
        let path = shortest_path(start, goal, &field, &[]);
        let polygons = |circumscribed| -> Vec<Vec<Vec2>> {
            field.iter().map(|o| polygon(o, 48, circumscribed)).collect()
        };
        let lower = polygon_path(start, goal, &polygons(false));
        let upper = polygon_path(start, goal, &polygons(true));
        if let Some(upper) = upper {
            let path = path.as_ref().expect("the circumscribed polygons leave a path");
            prop_assert!(path.length <= upper * (1.0 + 1e-9), "{} > {upper}", path.length);
        }
        if let Some(path) = path {
            let lower = lower.expect("the inscribed polygons leave a path");
            prop_assert!(path.length >= lower * (1.0 - 1e-9), "{} < {lower}", path.length);
            prop_assert!(path.length >= (goal - start).norm() * (1.0 - 1e-12));
            prop_assert_eq!(path.points[0], start);
            prop_assert_eq!(*path.points.last().unwrap(), goal);
            assert_polyline_is_clear(&path.points, &field, &[]);
            let drawn = polyline_length(&path.points);
            prop_assert!(drawn >= path.length * (1.0 - 1e-12) && drawn <= path.length * 1.001);
        }
    }
}
