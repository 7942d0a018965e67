//! Local mutations of a field: one obstacle moved, resized or rotated, one
//! wall shifted, bent or thickened, or the start or the target (of one
//! robot of a fleet) moved, always within the rules `navsim gen` samples
//! by (our reading of the paper's Assumption 1, see `gen`): every sensing
//! disk (radius `max(a, b) + d_max` for an ellipse, gen's
//! [`sensing_disk`] for a wall) keeps `gap` from every other, from the
//! starts and the target disks, from the workspace border and from the
//! arm's link, and semi-axes and wall sizes stay in gen's ranges. Numbers
//! are rounded as gen rounds them, so the text written later is exactly
//! the model run now. A moving obstacle or wall moves by a constant offset
//! folded into its motion ([`TimeExpr::shifted`]): `c + A·sin(ωt)` becomes
//! `c' + A·sin(ωt)`, and the file still reads like gen's; a swing of gen's
//! form also changes its frequency, amplitude or direction within gen's
//! ranges.

use std::f64::consts::{PI, TAU};

use super::Part;
use crate::gen::{
    round, round_to, sensing_disk, swing, wall_sizes_fit, wall_widths, GenSettings, RandomStream,
    ARC_SWEEPS, SWING_FREQUENCIES,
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
        // Half the resizes of a moving ellipse change its swing instead.
        1 if obstacle.moves() && random.count(0..=1) == 0 => {
            if let Some(motion) = &mut obstacle.motion {
                change_swing(motion, settings, random);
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
            } else {
                shift_number(&mut obstacle.motion, "angle", turned - obstacle.angle);
                obstacle.angle = obstacle.pose_at(0.0).1;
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

/// Moves number property `name` of a motion by `by`, when it moves.
fn shift_number(motion: &mut Option<Motion>, name: &str, by: f64) {
    let Some(motion) = motion else { return };
    if let Some(TimeValue::Number(value)) = motion.get(name) {
        let moved = TimeValue::Number(value.shifted(by, |value| round_to(value, 1000.0)));
        motion.insert(name, moved);
    }
}

/// Changes every swing of gen's form in `motion` alike (a wall whose ends
/// swing together keeps its shape): its frequency scaled within gen's
/// [`SWING_FREQUENCIES`], its amplitude scaled within gen's semi-axes (a
/// swing's amplitude is a semi-axis), or its direction turned (up to
/// [`ROTATION`], kept in gen's `[0, π)`). The start stays where it was.
fn change_swing(motion: &mut Motion, settings: &GenSettings, random: &mut RandomStream) {
    let change = random.count(0..=2);
    let (factor, turn) = (
        random.in_range(RESIZE),
        random.in_range(-ROTATION..ROTATION),
    );
    let swings: Vec<(String, Vec2, Vec2, f64)> = motion
        .iter()
        .filter_map(|(name, value)| {
            let TimeValue::Pair(x, y) = value else {
                return None;
            };
            let ((cx, ax, omega), (cy, ay, omega_y)) = (x.as_swing()?, y.as_swing()?);
            let amplitude = Vec2::new(ax, ay);
            (omega == omega_y && amplitude.norm() > 0.0)
                .then(|| (name.to_owned(), Vec2::new(cx, cy), amplitude, omega))
        })
        .collect();
    let (smallest, largest) = settings.semi_axes;
    for (name, center, amplitude, omega) in swings {
        let (amplitude, omega) = match change {
            0 => {
                let (low, high) = (SWING_FREQUENCIES.start, SWING_FREQUENCIES.end);
                (
                    amplitude,
                    round_to((omega * factor).clamp(low, high), 100.0),
                )
            }
            1 => {
                let length = (amplitude.norm() * factor).clamp(smallest, largest);
                (amplitude * (length / amplitude.norm()), omega)
            }
            _ => {
                let direction = (amplitude.y.atan2(amplitude.x) + turn).rem_euclid(PI);
                let unit = Vec2::new(direction.cos(), direction.sin());
                (unit * amplitude.norm(), omega)
            }
        };
        let amplitude = Vec2::new(round_to(amplitude.x, 1000.0), round_to(amplitude.y, 1000.0));
        motion.insert(&name, swing(center, amplitude, omega));
    }
}

/// A wall shifted, one end (vertex) moved, an arc's radius or one end
/// turned, the width drawn again or, for a moving wall, its swing
/// changed. A moving end, centre or angle moves by its motion's offset,
/// so the wall starts where the rules were checked.
fn change_wall(wall: &mut Wall, settings: &GenSettings, random: &mut RandomStream) {
    let operation = random.count(0..=if wall.moves() { 4 } else { 3 });
    let Wall {
        curve,
        motion,
        width,
        ..
    } = wall;
    match (operation, curve) {
        (4, _) => {
            if let Some(motion) = motion {
                change_swing(motion, settings, random);
            }
        }
        (3, _) => *width = round_to(random.in_closed_range(wall_widths(settings)), 100.0),
        (0, curve) => {
            let by = shift(random, OBSTACLE_SHIFT);
            for point in points(curve) {
                *point = round(*point + by);
            }
            for name in point_names(curve) {
                shift_motion(motion, name, by);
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
            } else {
                turn_arc_end(from, to, motion, random);
            }
        }
        (_, curve) => {
            let names = point_names(curve);
            let mut ends = points(curve);
            let index = random.count(0..=ends.len() - 1);
            let by = shift(random, OBSTACLE_SHIFT);
            *ends[index] = round(*ends[index] + by);
            if let Some(name) = names.get(index) {
                shift_motion(motion, name, by);
            }
        }
    }
    wall.curve = wall.curve_at(0.0);
}

/// One end of an arc turned (up to [`ROTATION`]) when the sweep stays one
/// gen draws; else no change, and the draw is retried.
fn turn_arc_end(
    from: &mut f64,
    to: &mut f64,
    motion: &mut Option<Motion>,
    random: &mut RandomStream,
) {
    let first = random.count(0..=1) == 0;
    let (name, end, other) = match first {
        true => ("from", from, *to),
        false => ("to", to, *from),
    };
    let turned = round_to(
        (*end + random.in_range(-ROTATION..ROTATION)).rem_euclid(TAU),
        1000.0,
    );
    let sweep = match first {
        true => other - turned,
        false => turned - other,
    };
    if ARC_SWEEPS.contains(&sweep.rem_euclid(TAU)) {
        shift_number(motion, name, turned - *end);
        *end = turned;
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

/// The names of [`points`] in the language, those that may move (a
/// polyline's vertices never do).
fn point_names(curve: &Curve) -> &'static [&'static str] {
    match curve {
        Curve::Segment { .. } => &["from", "to"],
        Curve::Polyline { .. } => &[],
        Curve::Arc { .. } => &["center"],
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

    /// Gen's walls set swinging as gen swings ellipses (both ends of a
    /// segment alike, an arc's centre, and an arc's `to` wobbling).
    fn swinging_walls(field: &mut Scenario) {
        for (index, wall) in field.walls.iter_mut().enumerate() {
            let amplitude = Vec2::new(0.6, 0.8) * (1.0 + index as f64 * 0.1);
            let mut motion = Motion::default();
            match wall.curve {
                Curve::Segment { from, to } => {
                    motion.insert("from", swing(from, amplitude, 0.2));
                    motion.insert("to", swing(to, amplitude, 0.2));
                }
                Curve::Arc { center, to, .. } => {
                    motion.insert("center", swing(center, amplitude, 0.3));
                    let wobble = TimeValue::parse(&format!("{to} + 0.05*sin(0.4*t)"));
                    motion.insert("to", wobble.expect("a moving angle"));
                }
                Curve::Polyline { .. } => {}
            }
            wall.motion = Some(motion);
        }
    }

    /// A moving wall's mutations change its place, one end, an arc's
    /// radius and end, its width and its swing; every mutant reads back
    /// from its text to the walls that ran and compiles without warnings.
    #[test]
    fn moving_walls_mutate_every_kind_of_number_and_compile_cleanly() {
        let settings = GenSettings {
            obstacles: "6".parse().expect("a count"),
            shapes: vec![ShapeKind::Segment, ShapeKind::Arc],
            ..GenSettings::default()
        };
        let mut seen = std::collections::BTreeMap::<&str, usize>::new();
        for index in 0..8 {
            let mut field = generate(&settings, index).expect("a field").scenario;
            swinging_walls(&mut field);
            let mut random = RandomStream::new(13, index as u64);
            for _ in 0..40 {
                let mutant = mutate(&field, None, &settings, &mut random).expect("a mutant");
                assert!(respects_assumption_1(&mutant, &settings));
                let text = super::super::render("", &mutant);
                let compiled = crate::model::compile("mutant.nav", text.as_bytes())
                    .unwrap_or_else(|errors| panic!("{text}\n{errors:?}"));
                assert!(compiled.warnings.is_empty(), "{text}");
                let back = &compiled.file.scenarios[0].walls;
                for ((after, read), before) in mutant.walls.iter().zip(back).zip(&field.walls) {
                    assert_eq!((&read.curve, &read.motion), (&after.curve, &after.motion));
                    assert_eq!(after.curve_at(0.0), after.curve, "it starts as checked");
                    for kind in wall_changes(before, after) {
                        *seen.entry(kind).or_default() += 1;
                    }
                }
            }
        }
        let kinds = ["place", "end", "radius", "arc end", "width", "swing"];
        for kind in kinds {
            assert!(seen.get(kind).is_some_and(|&n| n > 0), "{kind}: {seen:?}");
        }
    }

    /// What a mutation changed of a moving wall.
    fn wall_changes(before: &Wall, after: &Wall) -> Vec<&'static str> {
        let mut kinds = Vec::new();
        if before.width != after.width {
            kinds.push("width");
        }
        let (Some(old), Some(new)) = (&before.motion, &after.motion) else {
            panic!("a moving wall keeps moving");
        };
        if old != new && before.curve == after.curve {
            kinds.push("swing");
        }
        match (&before.curve, &after.curve) {
            (Curve::Segment { from, to }, Curve::Segment { from: f, to: t }) => {
                let moved = (from != f, to != t);
                match moved {
                    (true, true) => kinds.push("place"),
                    (true, false) | (false, true) => kinds.push("end"),
                    _ => {}
                }
            }
            (
                Curve::Arc {
                    center,
                    radius,
                    from,
                    to,
                },
                Curve::Arc {
                    center: c,
                    radius: r,
                    from: f,
                    to: t,
                },
            ) => {
                if center != c {
                    kinds.push("place");
                }
                if radius != r {
                    kinds.push("radius");
                }
                if from != f || to != t {
                    kinds.push("arc end");
                }
            }
            _ => panic!("the kind of curve stays"),
        }
        kinds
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
