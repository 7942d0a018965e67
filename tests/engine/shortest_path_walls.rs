//! The shortest path among walls (`navsim::planning` with walls): closed
//! forms around a cap and an arc's outer circle, the circle case, mixed
//! fields against polygon brackets computed independently, and walled-in
//! goals.

use std::f64::consts::{PI, TAU};

use navsim::dynamics::walls::WallShape;
use navsim::dynamics::EllipseShape;
use navsim::gen::{generate, GenSettings, ObstacleCount, ShapeKind};
use navsim::model::{Curve, Robot, Scenario, Vec2, Wall};
use navsim::planning::{shortest_path, try_shortest_path, ShortestPathError};
use navsim::solver::simulate;
use proptest::prelude::*;

use super::scenarios::{compiled, v, wall};
use super::shortest_path::{
    around_circle, assert_close, assert_polyline_is_clear, circle, convex_hull, inflated, polygon,
    polygon_path, polyline_length,
};

/// The robot radius every wall here is inflated by.
const ROBOT: f64 = 0.2;

/// A wall about `curve` whose inflated width is `w`.
fn inflated_wall(curve: Curve, w: f64) -> WallShape {
    WallShape::new(&wall(curve, w - ROBOT), ROBOT, 1.0)
}

fn segment(from: Vec2, to: Vec2, w: f64) -> WallShape {
    inflated_wall(Curve::Segment { from, to }, w)
}

fn arc(center: Vec2, radius: f64, from: f64, to: f64, w: f64) -> WallShape {
    inflated_wall(
        Curve::Arc {
            center,
            radius,
            from,
            to,
        },
        w,
    )
}

/// From `start` clockwise round the circle `(center, r)` to `goal`: two
/// tangents, `√(d² − r²)` each, and the arc between their touching points,
/// the clockwise angle from `start − c` to `goal − c` less `acos(r/d)` at
/// each end.
fn clockwise_around(start: Vec2, goal: Vec2, center: Vec2, r: f64) -> f64 {
    let (to_start, to_goal) = (start - center, goal - center);
    let (d1, d2) = (to_start.norm(), to_goal.norm());
    let angle = |x: Vec2| x.y.atan2(x.x);
    let turned = (angle(to_start) - angle(to_goal)).rem_euclid(TAU);
    (d1 * d1 - r * r).sqrt()
        + (d2 * d2 - r * r).sqrt()
        + r * (turned - (r / d1).acos() - (r / d2).acos())
}

fn walled_length(start: Vec2, goal: Vec2, obstacles: &[EllipseShape], walls: &[WallShape]) -> f64 {
    let path = shortest_path(start, goal, obstacles, walls).expect("a path exists");
    assert_polyline_is_clear(&path.points, obstacles, walls);
    path.length
}

/// A segment across the line: the path passes over its upper cap.
#[test]
fn around_one_segment_the_path_wraps_its_cap() {
    let (start, goal) = (v(-4.0, 0.0), v(4.0, 0.0));
    let top = v(0.0, 1.5);
    let walls = [segment(v(0.0, -2.5), top, 0.5)];
    let got = walled_length(start, goal, &[], &walls);
    assert_close(got, clockwise_around(start, goal, top, 0.5));
}

/// An arc bulging towards the goal, its hollow towards the start: the path
/// leaves the hollow over the arc's upper end cap, and never follows the
/// outer circle, whose touching point from the goal is beyond the arc.
#[test]
fn out_of_an_arcs_hollow_over_its_end_cap() {
    let (start, goal) = (v(-5.0, 0.0), v(5.0, 0.0));
    let walls = [arc(v(0.0, 0.0), 1.5, -PI / 3.0, PI / 3.0, 0.5)];
    let end = 1.5 * v((PI / 3.0).cos(), (PI / 3.0).sin());
    let got = walled_length(start, goal, &[], &walls);
    assert_close(got, clockwise_around(start, goal, end, 0.5));
}

/// A dome: the path runs over its outer circle (radius `ρ + w`), whose
/// touching points both lie within the arc's angles.
#[test]
fn over_an_arcs_dome_the_path_follows_its_outer_circle() {
    let (start, goal) = (v(-3.5, 1.8), v(3.5, 1.8));
    let walls = [arc(v(0.0, 0.0), 2.0, PI / 6.0, 5.0 * PI / 6.0, 0.5)];
    let got = walled_length(start, goal, &[], &walls);
    assert_close(got, clockwise_around(start, goal, v(0.0, 0.0), 2.5));
}

/// From above a dome to below its right end: along the outer circle
/// (radius `R = ρ + w`) down to the junction at the arc's end, on round the
/// end cap (radius `w`) with no straight piece between, then to the goal.
#[test]
fn round_an_arcs_end_the_path_turns_from_its_outer_circle_onto_the_cap() {
    let (start, goal) = (v(-1.0, 4.0), v(2.5, -0.5));
    let (end, w) = (PI / 6.0, 0.5);
    let walls = [arc(v(0.0, 0.0), 2.0, end, 5.0 * PI / 6.0, w)];
    let (outer, cap) = (2.0 + w, 2.0 * v(end.cos(), end.sin()));
    let angle = |x: Vec2| x.y.atan2(x.x);
    let onto_outer = angle(start) - (outer / start.norm()).acos();
    let off_cap = angle(goal - cap) + (w / (goal - cap).norm()).acos();
    assert!(onto_outer > end && off_cap < end, "the path the test means");
    let expected = (start.norm_squared() - outer * outer).sqrt()
        + outer * (onto_outer - end)
        + w * (end - off_cap)
        + ((goal - cap).norm_squared() - w * w).sqrt();
    assert_close(walled_length(start, goal, &[], &walls), expected);
}

/// A zero-length segment is a circle: the walled planner gives the
/// ellipse planner's length for the same circle.
#[test]
fn a_zero_length_segment_is_the_circle_case() {
    let (start, goal) = (v(-4.0, 0.3), v(4.0, -0.2));
    let centre = v(0.1, 0.0);
    let walls = [segment(centre, centre, 1.5)];
    let as_wall = walled_length(start, goal, &[], &walls);
    let as_circle = walled_length(start, goal, &[circle(centre, 1.5)], &[]);
    assert!(
        (as_wall - as_circle).abs() < 1e-12 * as_circle,
        "{as_wall} vs {as_circle}"
    );
    let point = [segment(v(0.0, 0.0), v(0.0, 0.0), 1.5)];
    let symmetric = walled_length(v(-4.0, 0.0), v(4.0, 0.0), &[], &point);
    assert_close(symmetric, around_circle(4.0, 1.5));
}

/// An ellipse and a segment wall that overlap act as one obstacle; the
/// length lies within the polygon brackets.
#[test]
fn an_ellipse_and_a_wall_together_agree_with_polygon_brackets() {
    let (start, goal) = (v(-6.0, 0.2), v(6.0, -0.4));
    let obstacles = [inflated(v(-0.5, 0.0), 1.5, 0.8, 0.3)];
    let walls = [
        segment(v(0.5, -3.0), v(1.0, 1.0), 0.4),
        arc(v(3.0, 0.0), 1.2, 2.0, 4.5, 0.3),
    ];
    let got = walled_length(start, goal, &obstacles, &walls);
    assert!(
        got > (goal - start).norm() + 0.5,
        "the field blocks the line"
    );
    assert_within_brackets(start, goal, &obstacles, &walls, got);
}

/// A closed polyline round the goal leaves no path; without its closing
/// side the path goes in under the lower left corner's cap.
#[test]
fn a_goal_walled_in_by_a_closed_polyline_has_no_path() {
    let (start, goal) = (v(-6.0, 0.0), v(0.0, 0.0));
    let square = |closed| {
        let points = vec![v(2.0, -2.0), v(2.0, 2.0), v(-2.0, 2.0), v(-2.0, -2.0)];
        inflated_wall(Curve::Polyline { points, closed }, 0.3)
    };
    assert_eq!(
        try_shortest_path(start, goal, &[], &[square(true)]),
        Err(ShortestPathError::NoPath)
    );
    let open = [square(false)];
    let got = walled_length(start, goal, &[], &open);
    assert_close(got, clockwise_around(goal, start, v(-2.0, -2.0), 0.3));
    assert_within_brackets(start, goal, &[], &open, got);
}

#[test]
fn a_start_or_goal_inside_a_wall_has_no_path() {
    let walls = [segment(v(0.0, -1.0), v(0.0, 1.0), 0.5)];
    assert_eq!(
        try_shortest_path(v(0.2, 0.0), v(5.0, 0.0), &[], &walls),
        Err(ShortestPathError::StartInsideWall { wall: 0 })
    );
    assert_eq!(
        try_shortest_path(v(5.0, 0.0), v(0.0, 1.4), &[], &walls),
        Err(ShortestPathError::GoalInsideWall { wall: 0 })
    );
}

/// The walls' example files: the paths are clear, the room's is the
/// straight line through the door, the bend's wraps the inner corner's
/// cap, and every one lies within the polygon brackets.
#[test]
fn the_wall_examples_have_their_shortest_paths() {
    for name in ["room", "bend", "u_trap"] {
        let scenario = example(&format!("walls/{name}"));
        let (start, goal, obstacles, walls) = inflated_field(&scenario);
        let got = walled_length(start, goal, &obstacles, &walls);
        match name {
            "room" => assert_close(got, (goal - start).norm()),
            // Counter-clockwise round the corner: clockwise from the goal.
            "bend" => assert_close(got, clockwise_around(goal, start, v(10.0, 3.0), 0.4)),
            _ => assert!(got > (goal - start).norm() + 6.0, "out over the U: {got}"),
        }
        assert_within_brackets(start, goal, &obstacles, &walls, got);
    }
}

/// Summaries carry the shortest path among walls and, for converged runs,
/// the path ratio; among moving obstacles neither (the t = 0 field is no
/// yardstick), with the reason.
#[test]
fn summaries_carry_the_shortest_path_among_walls_not_among_moving_obstacles() {
    let bend = simulate(&example("walls/bend"), &mut ());
    let shortest = bend.result.shortest_path.expect("computed among walls");
    assert!(bend.result.outcome.is_converged());
    assert_eq!(
        bend.result.path_ratio,
        Some(bend.result.path_length / shortest)
    );
    let trap = simulate(&example("walls/u_trap"), &mut ());
    assert!(trap.result.shortest_path.is_some() && trap.result.path_ratio.is_none());
    for name in ["moving/door", "moving/crossing"] {
        let summary = simulate(&example(name), &mut ());
        assert_eq!(summary.result.shortest_path, None, "{name}");
        assert_eq!(summary.result.path_ratio, None, "{name}");
        let why = summary.result.shortest_path_missing.expect("a reason");
        assert!(why.contains("moving obstacles"), "{why}");
    }
}

/// Generated fields of ellipses, segments and arcs: clear paths within the
/// polygon brackets.
#[test]
fn generated_wall_fields_agree_with_polygon_brackets() {
    let settings = GenSettings {
        seed: 14,
        obstacles: ObstacleCount { min: 4, max: 6 },
        shapes: vec![ShapeKind::Ellipse, ShapeKind::Segment, ShapeKind::Arc],
        ..GenSettings::default()
    };
    let mut with_walls = 0;
    for index in 0..6 {
        let scenario = generate(&settings, index).expect("a field").scenario;
        with_walls += usize::from(!scenario.walls.is_empty());
        let (start, goal, obstacles, walls) = inflated_field(&scenario);
        if let Some(path) = shortest_path(start, goal, &obstacles, &walls) {
            assert_polyline_is_clear(&path.points, &obstacles, &walls);
            let drawn = polyline_length(&path.points);
            assert!(drawn >= path.length * (1.0 - 1e-12) && drawn <= path.length * 1.001);
            assert_within_brackets(start, goal, &obstacles, &walls, path.length);
        } else {
            assert!(bracket(start, goal, &obstacles, &walls, true).is_none());
        }
    }
    assert!(with_walls >= 4, "{with_walls} fields with walls");
}

/// The scenario of `examples/NAME.nav`.
fn example(name: &str) -> Scenario {
    let path = format!("{}/examples/{name}.nav", env!("CARGO_MANIFEST_DIR"));
    compiled(&std::fs::read_to_string(path).expect("the example exists"))
}

fn inflated_field(scenario: &Scenario) -> (Vec2, Vec2, Vec<EllipseShape>, Vec<WallShape>) {
    let Robot::PointMass(robot) = &scenario.robot else {
        panic!("a point mass");
    };
    let obstacles = scenario
        .obstacles
        .iter()
        .map(|o| EllipseShape::new(o, robot.radius, scenario.d_max))
        .collect();
    let walls = scenario
        .walls
        .iter()
        .map(|w: &Wall| WallShape::new(w, robot.radius, scenario.d_max))
        .collect();
    (robot.start, scenario.target.center, obstacles, walls)
}

/// `length` lies between the shortest paths among polygons inscribed in
/// the obstacles and among polygons circumscribing them (each computed
/// when it exists).
fn assert_within_brackets(
    start: Vec2,
    goal: Vec2,
    obstacles: &[EllipseShape],
    walls: &[WallShape],
    length: f64,
) {
    let lower = bracket(start, goal, obstacles, walls, false).expect("the inscribed leave a path");
    assert!(length >= lower * (1.0 - 1e-9), "{length} < {lower}");
    if let Some(upper) = bracket(start, goal, obstacles, walls, true) {
        assert!(length <= upper * (1.0 + 1e-9), "{length} > {upper}");
    }
}

/// Polygon sides per circle in the brackets.
const SIDES: usize = 24;

/// Chords an arc's curve is cut into for the brackets.
const CHORDS: usize = 12;

/// The shortest path among convex polygons inscribed in (or circumscribing)
/// the obstacles: an ellipse's `SIDES`-gon, and per straight piece of a
/// wall the hull of its caps' polygons. An arc is cut into chords, each
/// within the sagitta `s` of the arc, so the capsule of width `w − s` about
/// a chord lies inside the wall and that of width `w + s` holds its part.
fn bracket(
    start: Vec2,
    goal: Vec2,
    obstacles: &[EllipseShape],
    walls: &[WallShape],
    circumscribed: bool,
) -> Option<f64> {
    let mut polygons: Vec<Vec<Vec2>> = obstacles
        .iter()
        .map(|o| polygon(o, SIDES, circumscribed))
        .collect();
    for wall in walls {
        let (chords, sagitta) = straight_pieces(&wall.curve);
        let width = if circumscribed {
            wall.width + sagitta
        } else {
            wall.width - sagitta
        };
        let cap = |c: Vec2| polygon(&circle(c, width), SIDES, circumscribed);
        polygons.extend(
            chords
                .into_iter()
                .map(|(a, b)| convex_hull(cap(a).into_iter().chain(cap(b)).collect())),
        );
    }
    polygon_path(start, goal, &polygons)
}

/// A wall's curve as segments, and how far they stray from it.
fn straight_pieces(curve: &Curve) -> (Vec<(Vec2, Vec2)>, f64) {
    match *curve {
        Curve::Arc {
            center,
            radius,
            from,
            to,
        } => {
            let step = (to - from).rem_euclid(TAU) / CHORDS as f64;
            let at = |k: usize| {
                let angle = from + step * k as f64;
                center + radius * v(angle.cos(), angle.sin())
            };
            let chords = (0..CHORDS).map(|k| (at(k), at(k + 1))).collect();
            (chords, radius * (1.0 - (0.5 * step).cos()))
        }
        _ => (curve.segments(), 0.0),
    }
}

/// An ellipse, a segment wall or an arc wall somewhere in the middle.
#[derive(Debug, Clone)]
enum Item {
    Ellipse(EllipseShape),
    Wall(WallShape),
}

fn item_strategy() -> impl Strategy<Value = Item> {
    let place = (-3.0..3.0f64, -2.0..2.0f64);
    prop_oneof![
        (place.clone(), 0.3..1.5f64, 0.25..1.0f64, -PI..PI)
            .prop_map(|((x, y), a, b, angle)| { Item::Ellipse(inflated(v(x, y), a, b, angle)) }),
        (place.clone(), 0.0..2.0f64, -PI..PI, 0.25..0.6f64).prop_map(|((x, y), half, angle, w)| {
            let along = half * v(angle.cos(), angle.sin());
            Item::Wall(segment(v(x, y) - along, v(x, y) + along, w))
        }),
        (place, 0.5..1.5f64, -PI..PI, 1.0..4.0f64, 0.3..0.6f64).prop_map(
            |((x, y), radius, from, sweep, w)| Item::Wall(arc(
                v(x, y),
                radius,
                from,
                from + sweep,
                w
            ))
        ),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// Random fields where walls and ellipses overlap and cross (which
    /// generated fields never do): the path is clear, drawn a little
    /// longer than its length, and within the polygon brackets.
    #[test]
    fn random_overlapping_fields_agree_with_polygon_brackets(
        items in prop::collection::vec(item_strategy(), 1..4),
        side in -1.0..1.0f64,
    ) {
        let (start, goal) = (v(-6.0, 2.0 * side), v(6.0, -side));
        let mut obstacles = Vec::new();
        let mut walls = Vec::new();
        for item in items {
            match item {
                Item::Ellipse(e) => obstacles.push(e),
                Item::Wall(w) => walls.push(w),
            }
        }
        match shortest_path(start, goal, &obstacles, &walls) {
            Some(path) => {
                assert_polyline_is_clear(&path.points, &obstacles, &walls);
                let drawn = polyline_length(&path.points);
                prop_assert!(drawn >= path.length * (1.0 - 1e-12) && drawn <= path.length * 1.001);
                prop_assert!(path.length >= (goal - start).norm() * (1.0 - 1e-12));
                assert_within_brackets(start, goal, &obstacles, &walls, path.length);
            }
            None => prop_assert!(bracket(start, goal, &obstacles, &walls, true).is_none()),
        }
    }
}
