//! Local mutations of a field: one obstacle moved, resized or rotated, one
//! wall shifted, bent or thickened, or the start or the target (of one
//! robot of a fleet) moved, always within the rules `navsim gen` samples
//! by (our reading of the paper's Assumption 1, see `gen`): every sensing
//! disk (radius `max(a, b) + d_max` for an ellipse, gen's
//! [`sensing_disk`] for a wall) keeps `gap` from every other, from the
//! starts and the target disks, from the workspace border and from the
//! arm's link, and semi-axes and wall sizes stay in gen's ranges. Numbers
//! are rounded as gen rounds them, so the text written later is exactly
//! the model run now. A moving obstacle moves by a constant offset folded
//! into its motion ([`TimeExpr::shifted`]): `c + A·sin(ωt)` becomes
//! `c' + A·sin(ωt)`, and the file still reads like gen's.

use std::f64::consts::{PI, TAU};

use super::Part;
use crate::gen::{
    round, round_to, sensing_disk, wall_sizes_fit, wall_widths, GenSettings, RandomStream,
    ARC_SWEEPS,
};
use crate::model::{Curve, Motion, Obstacle, Robot, Scenario, TimeValue, Vec2, Wall};

/// Draws a mutation may take before it gives up on a parent.
const ATTEMPTS: usize = 32;
/// The largest shift of an obstacle's centre or a wall, per coordinate.
const OBSTACLE_SHIFT: f64 = 1.0;
/// The largest shift of the start or the target, per coordinate.
const POINT_SHIFT: f64 = 2.0;
/// The largest rotation (and turn of an arc's end), radians.
const ROTATION: f64 = 0.5;
/// A semi-axis (an arc's radius) is multiplied by a factor in this range.
const RESIZE: std::ops::Range<f64> = 0.6..1.5;

/// A valid mutant of `parent`, preferring to change `focus` (the part the
/// robot came closest to); `None` when no draw was valid.
pub(super) fn mutate(
    parent: &Scenario,
    focus: Option<Part>,
    settings: &GenSettings,
    random: &mut RandomStream,
) -> Option<Scenario> {
    (0..ATTEMPTS).find_map(|_| {
        let mut mutant = parent.clone();
        change(&mut mutant, focus, settings, random);
        (mutant != *parent && respects_assumption_1(&mutant, settings)).then_some(mutant)
    })
}

/// One change: operations 0–2 an ellipse (moved, resized, rotated), 3 and
/// 4 a start or a target, 5 (drawn only when there are walls) a wall. A
/// field without walls draws exactly as before walls existed.
fn change(
    scenario: &mut Scenario,
    focus: Option<Part>,
    settings: &GenSettings,
    random: &mut RandomStream,
) {
    let (ellipses, walls) = (scenario.obstacles.len(), scenario.walls.len());
    let operation = random.count(0..=if walls > 0 { 5 } else { 4 });
    if operation == 5 || (operation < 3 && ellipses == 0 && walls > 0) {
        let index = pick(focus, Part::Wall, walls, random);
        change_wall(&mut scenario.walls[index], settings, random);
    } else if operation >= 3 || ellipses == 0 {
        move_point(scenario, operation == 4, focus, random);
    } else {
        let index = pick(focus, Part::Obstacle, ellipses, random);
        change_ellipse(&mut scenario.obstacles[index], operation, settings, random);
    }
}

/// An index below `count`: the focus's half the time when it is a part of
/// this kind, else uniform.
fn pick(
    focus: Option<Part>,
    kind: fn(usize) -> Part,
    count: usize,
    random: &mut RandomStream,
) -> usize {
    let focused = (0..count).find(|&index| focus == Some(kind(index)));
    match focused {
        Some(index) if random.count(0..=1) == 0 => index,
        _ => random.count(0..=count - 1),
    }
}

/// The start (or the target) of the robot, or of one robot of a fleet.
fn move_point(
    scenario: &mut Scenario,
    target: bool,
    focus: Option<Part>,
    random: &mut RandomStream,
) {
    let shift = shift(random, POINT_SHIFT);
    let point = match scenario.fleet.len() {
        0 if target => &mut scenario.target.center,
        0 => start(&mut scenario.robot),
        robots => {
            let member = &mut scenario.fleet[pick(focus, Part::Robot, robots, random)];
            match target {
                true => &mut member.target.center,
                false => &mut member.robot.start,
            }
        }
    };
    *point = round(*point + shift);
    mirror_first_robot(scenario);
}

/// Keeps `robot` and `target` those of a fleet's first robot, as the
/// compiler sets them.
pub(super) fn mirror_first_robot(scenario: &mut Scenario) {
    if let Some(first) = scenario.fleet.first() {
        scenario.robot = Robot::PointMass(first.robot.clone());
        scenario.target = first.target.clone();
    }
}

fn change_ellipse(
    obstacle: &mut Obstacle,
    operation: usize,
    settings: &GenSettings,
    random: &mut RandomStream,
) {
    match operation {
        0 => {
            let by = shift(random, OBSTACLE_SHIFT);
            obstacle.center = round(obstacle.center + by);
            shift_motion(&mut obstacle.motion, "center", by);
            if let Some(motion) = &obstacle.motion {
                obstacle.center = motion.pair_at("center", 0.0, obstacle.center);
            }
        }
        1 => {
            let (smallest, largest) = settings.semi_axes;
            let factor = random.in_range(RESIZE);
            let axis = if random.count(0..=1) == 0 {
                &mut obstacle.semi_axes.x
            } else {
                &mut obstacle.semi_axes.y
            };
            *axis = round_to((*axis * factor).clamp(smallest, largest), 100.0);
        }
        _ => {
            let turned = obstacle.angle + random.in_range(-ROTATION..ROTATION);
            let moving_angle = obstacle
                .motion
                .as_ref()
                .is_some_and(|m| m.get("angle").is_some());
            // A turning ellipse's angle is its motion's: rotating it is
            // shifting that; an angle is kept in [0, π) only while fixed.
            if !moving_angle {
                obstacle.angle = round_to(turned.rem_euclid(PI), 1000.0);
            } else if let Some(motion) = &mut obstacle.motion {
                shift_angle(motion, turned - obstacle.angle);
                obstacle.angle = motion.number_at("angle", 0.0, obstacle.angle);
            }
        }
    }
}

/// Moves point property `name` of a motion by `by`, when it moves.
fn shift_motion(motion: &mut Option<Motion>, name: &str, by: Vec2) {
    let Some(motion) = motion else { return };
    if let Some(TimeValue::Pair(x, y)) = motion.get(name) {
        let moved = TimeValue::Pair(
            x.shifted(by.x, |value| round_to(value, 100.0)),
            y.shifted(by.y, |value| round_to(value, 100.0)),
        );
        motion.insert(name, moved);
    }
}

fn shift_angle(motion: &mut Motion, by: f64) {
    if let Some(TimeValue::Number(angle)) = motion.get("angle") {
        let turned = TimeValue::Number(angle.shifted(by, |value| round_to(value, 1000.0)));
        motion.insert("angle", turned);
    }
}

/// A wall shifted, one end (vertex) moved, an arc's radius or one end
/// turned, or the width drawn again; a moving wall only changes width.
fn change_wall(wall: &mut Wall, settings: &GenSettings, random: &mut RandomStream) {
    let operation = match wall.motion {
        Some(_) => 3,
        None => random.count(0..=3),
    };
    match (operation, &mut wall.curve) {
        (3, _) => wall.width = round_to(random.in_closed_range(wall_widths(settings)), 100.0),
        (0, curve) => {
            let by = shift(random, OBSTACLE_SHIFT);
            for point in points(curve) {
                *point = round(*point + by);
            }
        }
        (
            _,
            Curve::Arc {
                radius, from, to, ..
            },
        ) => {
            if operation == 1 {
                *radius = round_to(*radius * random.in_range(RESIZE), 100.0);
                return;
            }
            let turned = |end: f64, random: &mut RandomStream| {
                round_to(
                    (end + random.in_range(-ROTATION..ROTATION)).rem_euclid(TAU),
                    1000.0,
                )
            };
            let (start, end) = match random.count(0..=1) {
                0 => (turned(*from, random), *to),
                _ => (*from, turned(*to, random)),
            };
            // Only sweeps gen draws; else no change, and the draw is retried.
            if ARC_SWEEPS.contains(&(end - start).rem_euclid(TAU)) {
                (*from, *to) = (start, end);
            }
        }
        (_, curve) => {
            let mut ends = points(curve);
            let index = random.count(0..=ends.len() - 1);
            *ends[index] = round(*ends[index] + shift(random, OBSTACLE_SHIFT));
        }
    }
}

/// The points of a curve that shifting moves: a segment's ends, a
/// polyline's vertices, an arc's centre.
fn points(curve: &mut Curve) -> Vec<&mut Vec2> {
    match curve {
        Curve::Segment { from, to } => vec![from, to],
        Curve::Polyline { points, .. } => points.iter_mut().collect(),
        Curve::Arc { center, .. } => vec![center],
    }
}

fn shift(random: &mut RandomStream, largest: f64) -> Vec2 {
    Vec2::new(
        random.in_range(-largest..largest),
        random.in_range(-largest..largest),
    )
}

pub(super) fn start(robot: &mut Robot) -> &mut Vec2 {
    match robot {
        Robot::PointMass(point) => &mut point.start,
        Robot::RpArm(arm) => &mut arm.start,
    }
}

/// Whether `scenario` keeps the rules gen samples by (module docs). Pairs
/// are checked directly: explore's fields hold a few dozen disks at most.
pub(super) fn respects_assumption_1(scenario: &Scenario, settings: &GenSettings) -> bool {
    let gap = settings.gap;
    let mut disks = match scenario.fleet.is_empty() {
        true => vec![
            (scenario.robot.start(), 0.0),
            (scenario.target.center, scenario.target.radius),
        ],
        false => scenario
            .fleet
            .iter()
            .flat_map(|member| {
                [
                    (member.robot.start, member.robot.radius),
                    (member.target.center, member.target.radius),
                ]
            })
            .collect(),
    };
    disks.extend(scenario.obstacles.iter().map(|obstacle| {
        let d_max = obstacle.effective_d_max(scenario.d_max);
        (obstacle.center, obstacle.semi_axes.max() + d_max)
    }));
    disks.extend(
        scenario
            .walls
            .iter()
            .map(|wall| sensing_disk(wall, scenario.d_max)),
    );
    let workspace = &scenario.workspace;
    let inside = |&(center, radius): &(Vec2, f64)| {
        workspace.contains(center - Vec2::repeat(radius))
            && workspace.contains(center + Vec2::repeat(radius))
    };
    let link_clear = |&(center, radius): &(Vec2, f64)| match &scenario.robot {
        Robot::PointMass(_) => true,
        Robot::RpArm(arm) => center.norm() >= arm.link + scenario.d_max + radius + gap,
    };
    let apart = disks.iter().enumerate().all(|(i, &(center, radius))| {
        disks[i + 1..]
            .iter()
            .all(|&(other, other_radius)| (center - other).norm() >= radius + other_radius + gap)
    });
    let (smallest, largest) = settings.semi_axes;
    let sizes = scenario.obstacles.iter().all(|obstacle| {
        let axes = obstacle.semi_axes;
        axes.min() >= smallest && axes.max() <= largest
    }) && scenario
        .walls
        .iter()
        .all(|wall| wall_sizes_fit(wall, settings));
    apart && sizes && disks.iter().all(|disk| inside(disk) && link_clear(disk))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gen::{generate, RobotKind, ShapeKind};

    #[test]
    fn sampled_fields_respect_the_rules_and_so_do_their_mutants() {
        for robot in [RobotKind::PointMass, RobotKind::RpArm] {
            let settings = GenSettings {
                obstacles: "5..=15".parse().expect("a count"),
                robot,
                ..GenSettings::default()
            };
            for index in 0..20 {
                let field = generate(&settings, index).expect("a field").scenario;
                assert!(respects_assumption_1(&field, &settings), "field {index}");
                let mut random = RandomStream::new(7, index as u64);
                for _ in 0..20 {
                    let mutant = mutate(&field, Some(Part::Obstacle(0)), &settings, &mut random)
                        .expect("a crowded field still has valid mutants");
                    assert!(respects_assumption_1(&mutant, &settings));
                    assert_ne!(mutant, field, "a mutant differs from its parent");
                    assert_eq!(mutant.obstacles.len(), field.obstacles.len());
                }
            }
        }
    }

    /// Gen's fields with walls, moving ellipses and fleets respect the
    /// rules, and so do their mutants, which change each kind of part.
    #[test]
    fn walls_moving_ellipses_and_fleets_mutate_within_the_rules() {
        let shapes = GenSettings {
            obstacles: "8".parse().expect("a count"),
            shapes: vec![ShapeKind::Ellipse, ShapeKind::Segment, ShapeKind::Arc],
            ..GenSettings::default()
        };
        let moving = GenSettings {
            moving: 1.0,
            ..shapes.clone()
        };
        let fleet = GenSettings {
            robots: 3,
            ..shapes.clone()
        };
        let (mut walls_changed, mut motions_shifted, mut robots_moved) = (0, 0, 0);
        for settings in [&shapes, &moving, &fleet] {
            for index in 0..10 {
                let field = generate(settings, index).expect("a field").scenario;
                assert!(respects_assumption_1(&field, settings), "field {index}");
                let mut random = RandomStream::new(11, index as u64);
                for _ in 0..30 {
                    let mutant = mutate(&field, None, settings, &mut random).expect("a mutant");
                    assert!(respects_assumption_1(&mutant, settings));
                    assert_eq!(mutant.walls.len(), field.walls.len());
                    assert_eq!(mutant.fleet.len(), field.fleet.len());
                    walls_changed += usize::from(mutant.walls != field.walls);
                    robots_moved += usize::from(mutant.fleet != field.fleet);
                    for (after, before) in mutant.obstacles.iter().zip(&field.obstacles) {
                        let (Some(motion), true) = (&after.motion, after.center != before.center)
                        else {
                            continue;
                        };
                        motions_shifted += 1;
                        let center = motion.get("center").expect("a moving centre");
                        assert_eq!(center.pair_at(0.0), after.center, "the centre at t = 0");
                        assert_eq!(TimeValue::parse(&center.to_string()).as_ref(), Ok(center));
                        let moved = center.pair_at(3.0)
                            - before.motion.as_ref().expect("moves").pair_at(
                                "center",
                                3.0,
                                before.center,
                            );
                        let by = after.center - before.center;
                        assert!(
                            (moved - by).norm() < 1e-9,
                            "the whole motion shifts by {by}"
                        );
                    }
                    if let Some(first) = mutant.fleet.first() {
                        assert_eq!(
                            mutant.robot.start(),
                            first.robot.start,
                            "robot 0 mirrors the fleet's first"
                        );
                        assert_eq!(mutant.target, first.target);
                    }
                }
            }
        }
        assert!(walls_changed > 20, "{walls_changed} wall mutations");
        assert!(
            motions_shifted > 5,
            "{motions_shifted} moving ellipses shifted"
        );
        assert!(robots_moved > 20, "{robots_moved} robot mutations");
    }

    #[test]
    fn a_wall_in_an_ellipses_sensing_zone_or_too_wide_breaks_the_rules() {
        let settings = GenSettings {
            shapes: vec![ShapeKind::Ellipse, ShapeKind::Segment],
            obstacles: "6".parse().expect("a count"),
            ..GenSettings::default()
        };
        let field = (0..)
            .map(|index| generate(&settings, index).expect("a field").scenario)
            .find(|field| !field.walls.is_empty() && !field.obstacles.is_empty())
            .expect("a field with both");
        let mut crowded = field.clone();
        let center = crowded.obstacles[0].center;
        crowded.walls[0].curve = Curve::Segment {
            from: center + Vec2::new(0.0, 3.0),
            to: center + Vec2::new(1.0, 3.0),
        };
        assert!(!respects_assumption_1(&crowded, &settings));
        let mut wide = field;
        wide.walls[0].width = 1.0;
        assert!(
            !respects_assumption_1(&wide, &settings),
            "width beyond gen's range"
        );
    }

    #[test]
    fn overlapping_sensing_disks_break_the_rules() {
        let settings = GenSettings::default();
        let mut field = generate(&settings, 3).expect("a field").scenario;
        let first = field.obstacles[0].center;
        field.obstacles[1].center = first + Vec2::new(0.5, 0.0);
        assert!(!respects_assumption_1(&field, &settings));
    }
}
