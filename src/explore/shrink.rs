//! Shrinking a failing scenario to a minimal one that still fails.
//!
//! [`shrink`] is generic over the failure predicate `fails` (the explorer's
//! compiles the text and simulates it; the tests use synthetic ones). Each
//! pass keeps a change only when `fails` still holds, in the order the
//! issue gives:
//!
//! 1. **parts**: the obstacle (wall, robot) the failure names alone, else
//!    Zeller's delta debugging (ddmin) over every ellipse, wall and robot
//!    of a fleet, which ends 1-minimal (a fleet keeps one robot at least);
//! 2. **defaults**: each property reset to its language default (speed,
//!    robot radius, target radius, of every robot of a fleet too, solver
//!    settings, angle), and the written workspace dropped for the derived
//!    one;
//! 3. **motions**: each moving obstacle or wall fixed where it starts,
//!    else each moving value held at its start or stripped of one
//!    `t`-dependent term ([`TimeExpr::simpler`]);
//! 4. **digits**: every number rounded to the fewest significant digits
//!    that still fail, a motion's constants too;
//! 5. **simple values**: angles 0, starts and targets on integers.
//!
//! A moving value changed by a pass moves the fixed fields with it (they
//! hold its value at `t = 0`, as the compiler sets them). The
//! passes repeat until none changes anything, so the result is 1-minimal
//! (removing any one remaining part makes `fails` false: the last parts
//! pass tried each). Every accepted change lowers the obstacle count, a
//! digit count or a motion's terms, or sets a default, so the loop ends.

use crate::model::{Curve, Motion, Robot, Scenario, SolverSettings, TimeExpr, Vec2};

use super::mutate::{mirror_first_robot, start};
use super::text::default_of;
use super::Part;

/// A shrunk scenario and the number of times `fails` was called.
#[derive(Debug, Clone)]
pub struct Shrunk {
    pub scenario: Scenario,
    pub tests: usize,
}

/// Shrinks `scenario` (for which `fails` holds) while `fails` keeps
/// holding; `hint` holds the parts to try alone first (the obstacle the
/// failure names and, in a fleet, the robot that failed).
pub fn shrink(
    scenario: &Scenario,
    hint: &[Part],
    fails: &mut dyn FnMut(&Scenario) -> bool,
) -> Shrunk {
    let mut tests = 0;
    let mut counted = |candidate: &Scenario| {
        tests += 1;
        fails(candidate)
    };
    let mut current = scenario.clone();
    let all = parts(&current);
    let mut hint: Vec<Part> = hint
        .iter()
        .copied()
        .filter(|part| all.contains(part))
        .collect();
    loop {
        let mut changed = remove_parts(&mut current, &std::mem::take(&mut hint), &mut counted);
        changed |= reset_defaults(&mut current, &mut counted);
        changed |= simplify_motions(&mut current, &mut counted);
        changed |= round_numbers(&mut current, &mut counted);
        changed |= simplify_values(&mut current, &mut counted);
        if !changed {
            break;
        }
    }
    Shrunk {
        scenario: current,
        tests,
    }
}

/// Pass 1: the hinted parts alone, else ddmin over all parts.
fn remove_parts(
    current: &mut Scenario,
    hint: &[Part],
    fails: &mut dyn FnMut(&Scenario) -> bool,
) -> bool {
    let all = parts(current);
    let mut with =
        |kept: &[Part]| with_parts(current, kept).is_some_and(|candidate| fails(&candidate));
    let hinted = !hint.is_empty() && all.len() > hint.len() && with(hint);
    let kept = match hinted {
        true => hint.to_vec(),
        false => ddmin(all.clone(), &mut with),
    };
    match with_parts(current, &kept) {
        Some(candidate) if kept != all => {
            *current = candidate;
            true
        }
        _ => false,
    }
}

/// Every ellipse, then every wall, then every robot of a fleet.
fn parts(scenario: &Scenario) -> Vec<Part> {
    let obstacles = (0..scenario.obstacles.len()).map(Part::Obstacle);
    let walls = (0..scenario.walls.len()).map(Part::Wall);
    let robots = (0..scenario.fleet.len()).map(Part::Robot);
    obstacles.chain(walls).chain(robots).collect()
}

/// `scenario` with only the `kept` parts; `None` for a fleet left without
/// a robot, which is no scenario.
fn with_parts(scenario: &Scenario, kept: &[Part]) -> Option<Scenario> {
    let mut candidate = Scenario {
        obstacles: Vec::new(),
        walls: Vec::new(),
        fleet: Vec::new(),
        ..scenario.clone()
    };
    for &part in kept {
        match part {
            Part::Obstacle(index) => candidate.obstacles.push(scenario.obstacles[index].clone()),
            Part::Wall(index) => candidate.walls.push(scenario.walls[index].clone()),
            Part::Robot(index) => candidate.fleet.push(scenario.fleet[index].clone()),
        }
    }
    if scenario.is_fleet() && candidate.fleet.is_empty() {
        return None;
    }
    mirror_first_robot(&mut candidate);
    Some(candidate)
}

/// Zeller and Hildebrandt's ddmin (2002): a sublist of `items` for which
/// `fails` holds, such that removing any one element makes it false
/// (1-minimal), given that `fails(items)` holds. The empty list is tried first.
fn ddmin<T: Clone>(mut items: Vec<T>, fails: &mut dyn FnMut(&[T]) -> bool) -> Vec<T> {
    if items.is_empty() || fails(&[]) {
        return Vec::new();
    }
    let mut parts = 2;
    while items.len() >= 2 {
        let chunks = chunks(&items, parts);
        if let Some(chunk) = chunks.iter().find(|chunk| fails(chunk)) {
            items = chunk.clone();
            parts = 2;
            continue;
        }
        let complement = (0..chunks.len()).find_map(|skip| {
            let rest: Vec<T> = chunks
                .iter()
                .enumerate()
                .filter(|&(index, _)| index != skip)
                .flat_map(|(_, chunk)| chunk.iter().cloned())
                .collect();
            fails(&rest).then_some(rest)
        });
        if let Some(rest) = complement {
            items = rest;
            parts = (parts - 1).max(2);
            continue;
        }
        if parts >= items.len() {
            break;
        }
        parts = (2 * parts).min(items.len());
    }
    items
}

/// `items` cut into `parts` contiguous chunks of nearly equal length.
fn chunks<T: Clone>(items: &[T], parts: usize) -> Vec<Vec<T>> {
    let parts = parts.min(items.len()).max(1);
    (0..parts)
        .map(|part| {
            let (from, to) = (part * items.len() / parts, (part + 1) * items.len() / parts);
            items[from..to].to_vec()
        })
        .collect()
}

/// A number of the scenario that shrinking may change.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Knob {
    StartX,
    StartY,
    TargetX,
    TargetY,
    TargetRadius,
    DMax,
    Speed,
    RobotRadius,
    CenterX(usize),
    CenterY(usize),
    AxisA(usize),
    AxisB(usize),
    Angle(usize),
    /// Robot `i` of a fleet: its start, target, target radius, speed, radius.
    Member(usize, MemberNumber),
    /// Coordinate `axis` (0 for x) of point `point` of wall `wall`: a
    /// segment's `from` and `to`, a polyline's vertices, an arc's centre.
    WallPoint {
        wall: usize,
        point: usize,
        axis: usize,
    },
    WallWidth(usize),
    ArcRadius(usize),
    /// An arc's `from` (`to` when true).
    ArcEnd(usize, bool),
    /// Constant `constant` of tree `component` (0 for x or a number, 1
    /// for y) of moving value `value` (in name order) of a moving part.
    MotionConstant {
        part: Part,
        value: usize,
        component: usize,
        constant: usize,
    },
    Dt,
    TMax,
    Tolerance,
}

/// A number of one robot of a fleet.
#[derive(Debug, Clone, Copy, PartialEq)]
enum MemberNumber {
    StartX,
    StartY,
    TargetX,
    TargetY,
    TargetRadius,
    Speed,
    Radius,
}

impl MemberNumber {
    const ALL: [MemberNumber; 7] = [
        MemberNumber::StartX,
        MemberNumber::StartY,
        MemberNumber::TargetX,
        MemberNumber::TargetY,
        MemberNumber::TargetRadius,
        MemberNumber::Speed,
        MemberNumber::Radius,
    ];
}

impl Knob {
    /// Every knob of `scenario`: the robot's (every fleet robot's), the
    /// field's, obstacles and walls last.
    fn all(scenario: &Scenario) -> Vec<Knob> {
        let mut knobs = match scenario.fleet.len() {
            0 => vec![
                Knob::StartX,
                Knob::StartY,
                Knob::TargetX,
                Knob::TargetY,
                Knob::TargetRadius,
                Knob::DMax,
                Knob::Speed,
                Knob::RobotRadius,
            ],
            _ => vec![Knob::DMax],
        };
        for index in 0..scenario.fleet.len() {
            knobs.extend(MemberNumber::ALL.map(|number| Knob::Member(index, number)));
        }
        knobs.extend([Knob::Dt, Knob::TMax, Knob::Tolerance]);
        for index in 0..scenario.obstacles.len() {
            knobs.extend([
                Knob::CenterX(index),
                Knob::CenterY(index),
                Knob::AxisA(index),
                Knob::AxisB(index),
                Knob::Angle(index),
            ]);
            motion_knobs(
                &mut knobs,
                Part::Obstacle(index),
                &scenario.obstacles[index].motion,
            );
        }
        for (wall, shape) in scenario.walls.iter().enumerate() {
            let points = match &shape.curve {
                Curve::Segment { .. } => 2,
                Curve::Polyline { points, .. } => points.len(),
                Curve::Arc { .. } => 1,
            };
            for point in 0..points {
                knobs.extend((0..2).map(|axis| Knob::WallPoint { wall, point, axis }));
            }
            knobs.push(Knob::WallWidth(wall));
            if matches!(shape.curve, Curve::Arc { .. }) {
                knobs.extend([
                    Knob::ArcRadius(wall),
                    Knob::ArcEnd(wall, false),
                    Knob::ArcEnd(wall, true),
                ]);
            }
            motion_knobs(&mut knobs, Part::Wall(wall), &shape.motion);
        }
        knobs
    }

    /// The number, if the scenario has it (an arm has no radius, dopri5 no
    /// dt) and it is written as a number (not a moving value's text).
    fn value(self, scenario: &mut Scenario) -> Option<&mut f64> {
        let moves = |motion: &Option<crate::model::Motion>, name: &str| {
            motion.as_ref().is_some_and(|m| m.get(name).is_some())
        };
        Some(match self {
            Knob::StartX => &mut start(&mut scenario.robot).x,
            Knob::StartY => &mut start(&mut scenario.robot).y,
            Knob::TargetX => &mut scenario.target.center.x,
            Knob::TargetY => &mut scenario.target.center.y,
            Knob::TargetRadius => &mut scenario.target.radius,
            Knob::DMax => &mut scenario.d_max,
            Knob::Speed => match &mut scenario.robot {
                Robot::PointMass(point) => &mut point.speed,
                Robot::RpArm(arm) => &mut arm.speed,
            },
            Knob::RobotRadius => match &mut scenario.robot {
                Robot::PointMass(point) => &mut point.radius,
                Robot::RpArm(_) => return None,
            },
            Knob::CenterX(index) | Knob::CenterY(index) => {
                let obstacle = scenario.obstacles.get_mut(index)?;
                if moves(&obstacle.motion, "center") {
                    return None;
                }
                match self {
                    Knob::CenterX(_) => &mut obstacle.center.x,
                    _ => &mut obstacle.center.y,
                }
            }
            Knob::AxisA(index) => &mut scenario.obstacles.get_mut(index)?.semi_axes.x,
            Knob::AxisB(index) => &mut scenario.obstacles.get_mut(index)?.semi_axes.y,
            Knob::Angle(index) => {
                let obstacle = scenario.obstacles.get_mut(index)?;
                if moves(&obstacle.motion, "angle") {
                    return None;
                }
                &mut obstacle.angle
            }
            Knob::Member(index, number) => {
                let member = scenario.fleet.get_mut(index)?;
                match number {
                    MemberNumber::StartX => &mut member.robot.start.x,
                    MemberNumber::StartY => &mut member.robot.start.y,
                    MemberNumber::TargetX => &mut member.target.center.x,
                    MemberNumber::TargetY => &mut member.target.center.y,
                    MemberNumber::TargetRadius => &mut member.target.radius,
                    MemberNumber::Speed => &mut member.robot.speed,
                    MemberNumber::Radius => &mut member.robot.radius,
                }
            }
            Knob::WallPoint { wall, point, axis } => {
                let wall = scenario.walls.get_mut(wall)?;
                let (name, coordinates): (&str, &mut Vec2) = match &mut wall.curve {
                    Curve::Segment { from, to } => {
                        [("from", from), ("to", to)].into_iter().nth(point)?
                    }
                    Curve::Polyline { points, .. } => ("points", points.get_mut(point)?),
                    Curve::Arc { center, .. } => ("center", center),
                };
                if moves(&wall.motion, name) {
                    return None;
                }
                &mut coordinates[axis]
            }
            Knob::WallWidth(index) => &mut scenario.walls.get_mut(index)?.width,
            Knob::ArcRadius(index) => match &mut scenario.walls.get_mut(index)?.curve {
                Curve::Arc { radius, .. } => radius,
                _ => return None,
            },
            Knob::ArcEnd(index, end) => {
                let wall = scenario.walls.get_mut(index)?;
                let moving = moves(&wall.motion, if end { "to" } else { "from" });
                match &mut wall.curve {
                    Curve::Arc { to, .. } if end && !moving => to,
                    Curve::Arc { from, .. } if !moving => from,
                    _ => return None,
                }
            }
            Knob::MotionConstant {
                part,
                value,
                component,
                constant,
            } => {
                let motion = motion_mut(scenario, part)?.as_mut()?;
                let value = motion.values_mut().nth(value)?;
                let tree = value.exprs_mut().into_iter().nth(component)?;
                tree.constants_mut().into_iter().nth(constant)?
            }
            Knob::Dt => match &mut scenario.solver {
                SolverSettings::Rk4 { dt, .. } => dt,
                SolverSettings::Dopri5 { .. } => return None,
            },
            Knob::TMax => match &mut scenario.solver {
                SolverSettings::Rk4 { t_max, .. } | SolverSettings::Dopri5 { t_max, .. } => t_max,
            },
            Knob::Tolerance => match &mut scenario.solver {
                SolverSettings::Rk4 { tolerance, .. }
                | SolverSettings::Dopri5 { tolerance, .. } => tolerance,
            },
        })
    }

    /// The language's default for this number, if it has one.
    fn default(self, scenario: &Scenario) -> Option<f64> {
        let robot = Some(scenario.robot.kind_name());
        let solver = Some(scenario.solver.method_name());
        let point_mass = Some("point_mass");
        match self {
            Knob::TargetRadius | Knob::Member(_, MemberNumber::TargetRadius) => {
                default_of("target", None, "radius")
            }
            Knob::Speed => default_of("robot", robot, "speed"),
            Knob::RobotRadius => default_of("robot", robot, "radius"),
            Knob::Member(_, MemberNumber::Speed) => default_of("robot", point_mass, "speed"),
            Knob::Member(_, MemberNumber::Radius) => default_of("robot", point_mass, "radius"),
            Knob::Angle(_) => default_of("ellipse", None, "angle"),
            Knob::Dt => default_of("solver", solver, "dt"),
            Knob::TMax => default_of("solver", solver, "t_max"),
            Knob::Tolerance => default_of("solver", solver, "tolerance"),
            _ => None,
        }
    }

    /// Start and target coordinates are simplest on integers.
    fn wants_integer(self) -> bool {
        use MemberNumber::{StartX, StartY, TargetX, TargetY};
        matches!(
            self,
            Knob::StartX
                | Knob::StartY
                | Knob::TargetX
                | Knob::TargetY
                | Knob::Member(_, StartX | StartY | TargetX | TargetY)
        )
    }
}

/// A knob for each constant of each tree of `motion`, of `part`.
fn motion_knobs(knobs: &mut Vec<Knob>, part: Part, motion: &Option<Motion>) {
    let Some(motion) = motion else { return };
    for (value, (_, moving)) in motion.iter().enumerate() {
        let mut moving = moving.clone();
        for (component, tree) in moving.exprs_mut().into_iter().enumerate() {
            let constants = tree.constants_mut().len();
            knobs.extend((0..constants).map(|constant| Knob::MotionConstant {
                part,
                value,
                component,
                constant,
            }));
        }
    }
}

/// The motion of an ellipse or a wall (`None` for a robot or no part).
fn motion_mut(scenario: &mut Scenario, part: Part) -> Option<&mut Option<Motion>> {
    match part {
        Part::Obstacle(index) => Some(&mut scenario.obstacles.get_mut(index)?.motion),
        Part::Wall(index) => Some(&mut scenario.walls.get_mut(index)?.motion),
        Part::Robot(_) => None,
    }
}

/// Sets every moving part's fixed fields to its motion's values at
/// `t = 0`, as the compiler sets them; a motion left with no moving
/// value is none.
fn settle_motions(scenario: &mut Scenario) {
    for obstacle in &mut scenario.obstacles {
        if obstacle.motion.as_ref().is_some_and(Motion::is_empty) {
            obstacle.motion = None;
        }
        (obstacle.center, obstacle.angle) = obstacle.pose_at(0.0);
    }
    for wall in &mut scenario.walls {
        if wall.motion.as_ref().is_some_and(Motion::is_empty) {
            wall.motion = None;
        }
        wall.curve = wall.curve_at(0.0);
    }
}

/// Pass 3: each moving part fixed where it starts, else, one at a time
/// while `fails` holds, a moving value held at its start or stripped of
/// a term.
fn simplify_motions(current: &mut Scenario, fails: &mut dyn FnMut(&Scenario) -> bool) -> bool {
    let moving = parts(current)
        .into_iter()
        .filter(|&part| motion_mut(current, part).is_some_and(|motion| motion.is_some()));
    let mut changed = false;
    for part in moving.collect::<Vec<_>>() {
        let mut accept = |motion: Option<Motion>, current: &mut Scenario| {
            let mut candidate = current.clone();
            *motion_mut(&mut candidate, part).expect("a moving part") = motion;
            settle_motions(&mut candidate);
            let accepted = fails(&candidate);
            if accepted {
                *current = candidate;
            }
            accepted
        };
        if accept(None, current) {
            changed = true;
            continue;
        }
        while let Some(Some(motion)) = motion_mut(current, part).map(|motion| motion.clone()) {
            if !simpler_motions(&motion)
                .into_iter()
                .any(|simpler| accept(simpler, current))
            {
                break;
            }
            changed = true;
        }
    }
    changed
}

/// `motion` with one tree replaced by each of its [`TimeExpr::simpler`]
/// ones; a value that no longer moves is dropped from the motion.
fn simpler_motions(motion: &Motion) -> Vec<Option<Motion>> {
    let mut simpler = Vec::new();
    for (name, value) in motion.iter() {
        let mut value = value.clone();
        let trees = value.exprs_mut().len();
        for component in 0..trees {
            let tree: TimeExpr = value.exprs_mut()[component].clone();
            for replacement in tree.simpler() {
                let mut changed = value.clone();
                *changed.exprs_mut()[component] = replacement;
                let mut candidate = motion.clone();
                match changed.is_constant() {
                    true => candidate.remove(name),
                    false => candidate.insert(name, changed),
                }
                simpler.push((!candidate.is_empty()).then_some(candidate));
            }
        }
    }
    simpler
}

/// Sets `knob` to `value` if that is a change and `fails` still holds.
fn try_value(
    current: &mut Scenario,
    knob: Knob,
    value: f64,
    fails: &mut dyn FnMut(&Scenario) -> bool,
) -> bool {
    let mut candidate = current.clone();
    let Some(slot) = knob.value(&mut candidate) else {
        return false;
    };
    if *slot == value {
        return false;
    }
    *slot = value;
    mirror_first_robot(&mut candidate);
    settle_motions(&mut candidate);
    if !fails(&candidate) {
        return false;
    }
    *current = candidate;
    true
}

/// Pass 2: every property back to its default, the workspace derived, a
/// fleet of one robot written as the single robot it is.
fn reset_defaults(current: &mut Scenario, fails: &mut dyn FnMut(&Scenario) -> bool) -> bool {
    let mut changed = false;
    let mut simpler = |change: fn(&mut Scenario)| {
        let mut candidate = current.clone();
        change(&mut candidate);
        let accepted = candidate != *current && fails(&candidate);
        if accepted {
            *current = candidate;
        }
        changed |= accepted;
    };
    simpler(|scenario| scenario.workspace.explicit = false);
    simpler(|scenario| {
        if scenario.fleet.len() == 1 {
            scenario.fleet.clear();
        }
    });
    changed
        | try_each_number(current, fails, &|knob, _, scenario| {
            knob.default(scenario).into_iter().collect()
        })
}

/// Pass 3: each number to the fewest significant digits that still fail.
fn round_numbers(current: &mut Scenario, fails: &mut dyn FnMut(&Scenario) -> bool) -> bool {
    try_each_number(current, fails, &|_, value, _| {
        (1..significant_digits(value))
            .map(|fewer| round_significant(value, fewer))
            .collect()
    })
}

/// Pass 4: angles 0 and start and target on integers.
fn simplify_values(current: &mut Scenario, fails: &mut dyn FnMut(&Scenario) -> bool) -> bool {
    try_each_number(current, fails, &|knob, value, _| match knob {
        Knob::Angle(_) => vec![0.0],
        _ if knob.wants_integer() => vec![value.round() + 0.0],
        _ => Vec::new(),
    })
}

/// For every number of the scenario, the first of `simpler(knob, value,
/// scenario)` that still fails replaces it; whether any did.
fn try_each_number(
    current: &mut Scenario,
    fails: &mut dyn FnMut(&Scenario) -> bool,
    simpler: &dyn Fn(Knob, f64, &Scenario) -> Vec<f64>,
) -> bool {
    let mut changed = false;
    for knob in Knob::all(current) {
        let Some(&mut value) = knob.value(current) else {
            continue;
        };
        let candidates = simpler(knob, value, current);
        changed |= candidates
            .into_iter()
            .any(|candidate| try_value(current, knob, candidate, fails));
    }
    changed
}

/// `value` rounded to `digits` significant decimal digits (0 for zero),
/// as the double nearest that decimal (so it prints as that decimal).
pub fn round_significant(value: f64, digits: u32) -> f64 {
    if value == 0.0 || !value.is_finite() {
        return value;
    }
    let magnitude = value.abs().log10().floor() as i32;
    let exponent = digits as i32 - 1 - magnitude;
    let rounded = if exponent >= 0 {
        let scale = 10f64.powi(exponent);
        (value * scale).round() / scale
    } else {
        let scale = 10f64.powi(-exponent);
        (value / scale).round() * scale
    };
    rounded + 0.0
}

/// The fewest significant digits that write `value` exactly: 0 for zero,
/// at most 17 (every double is 17 digits).
pub fn significant_digits(value: f64) -> u32 {
    if value == 0.0 {
        return 0;
    }
    (1..17)
        .find(|&digits| round_significant(value, digits) == value)
        .unwrap_or(17)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{compile, Curve, Vec2};

    /// Five obstacles, a written workspace, non-default values everywhere.
    const FIELD: &str = "scenario \"field\" {
  workspace { min = (0, 0)  max = (40, 40) }
  robot point_mass { start = (1.2345, 2.71828)  speed = 1.5  radius = 0.25 }
  target { center = (31.4159, 27.1828)  radius = 0.5 }
  d_max = 1.1
  ellipse { center = (5.55, 5.55)  axes = (1.25, 0.75)  angle = 0.3 }
  ellipse { center = (12.345, 20.5)  axes = (2.5, 0.61)  angle = 1.234 }
  ellipse { center = (20.5, 7.25)  axes = (1.5, 1.5) }
  ellipse { center = (28.25, 13.5)  axes = (0.9, 2.1)  angle = 2.5 }
  ellipse { center = (9.75, 33.5)  axes = (1.2, 0.8) }
  solver rk4 { dt = 0.02  t_max = 3000  tolerance = 0.002 }
}
";

    fn field() -> Scenario {
        scenario_of("field.nav", FIELD)
    }

    /// The one scenario of `source`, which compiles.
    fn scenario_of(name: &str, source: &str) -> Scenario {
        compile(name, source.as_bytes())
            .unwrap_or_else(|errors| panic!("{name} compiles: {errors:?}"))
            .file
            .scenarios
            .remove(0)
    }

    fn has_obstacle_near(scenario: &Scenario, x: f64, y: f64) -> bool {
        scenario
            .obstacles
            .iter()
            .any(|o| (o.center.x - x).abs() < 1.0 && (o.center.y - y).abs() < 1.0)
    }

    /// Fails while obstacles #1 and #3 (by position) are present, the start
    /// stays right of x = 1 and the second axis of #1 stays thinner than 0.7.
    fn synthetic(scenario: &Scenario) -> bool {
        let thin = scenario
            .obstacles
            .iter()
            .any(|o| (o.center.x - 12.345).abs() < 1.0 && o.semi_axes.y < 0.7);
        has_obstacle_near(scenario, 12.345, 20.5)
            && has_obstacle_near(scenario, 28.25, 13.5)
            && scenario.robot.start().x > 1.0
            && thin
    }

    #[test]
    fn a_synthetic_failure_shrinks_to_its_known_minimal_case() {
        let shrunk = shrink(&field(), &[], &mut synthetic);
        let scenario = &shrunk.scenario;
        assert!(synthetic(scenario), "the shrunk scenario still fails");
        assert_eq!(
            scenario.obstacles.len(),
            2,
            "exactly the two needed obstacles"
        );
        assert!(!scenario.workspace.explicit, "the workspace is derived");
        let Robot::PointMass(robot) = &scenario.robot else {
            panic!("the robot stays a point mass");
        };
        // x must stay above 1: 1.2345 → 1 fails the predicate, so the
        // fewest digits that still fail are 1.2; y is free: 2.71828 → 3.
        assert_eq!((robot.start.x, robot.start.y), (1.2, 3.0));
        assert_eq!((robot.speed, robot.radius), (1.0, 0.0), "defaults");
        assert_eq!(scenario.target.radius, 0.1);
        assert_eq!(scenario.target.center, crate::model::Vec2::new(30.0, 30.0));
        assert_eq!(scenario.d_max, 1.0);
        assert_eq!(scenario.solver, SolverSettings::default());
        let thin = &scenario.obstacles[0];
        // Centres may round to one digit while staying within 1 of the
        // original: 12.345 → 12 (10 is too far), 20.5 → 20.
        assert_eq!((thin.center.x, thin.center.y), (12.0, 20.0));
        assert_eq!(
            (thin.semi_axes.x, thin.semi_axes.y, thin.angle),
            (3.0, 0.6, 0.0)
        );
        let other = &scenario.obstacles[1];
        assert_eq!((other.center.x, other.center.y), (28.0, 14.0));
        assert_eq!((other.semi_axes.x, other.semi_axes.y), (0.9, 2.0));
    }

    #[test]
    fn the_result_is_one_minimal() {
        let shrunk = shrink(&field(), &[], &mut synthetic);
        for skip in 0..shrunk.scenario.obstacles.len() {
            let mut fewer = shrunk.scenario.clone();
            fewer.obstacles.remove(skip);
            assert!(!synthetic(&fewer), "obstacle {skip} is needed");
        }
    }

    #[test]
    fn a_right_hint_costs_one_test_for_the_obstacle_pass() {
        let alone = |scenario: &Scenario| has_obstacle_near(scenario, 20.5, 7.25);
        let mut with_hint = 0;
        let hinted = shrink(&field(), &[Part::Obstacle(2)], &mut |s: &Scenario| {
            with_hint += 1;
            alone(s)
        });
        let unhinted = shrink(&field(), &[], &mut |s: &Scenario| alone(s));
        assert_eq!(hinted.scenario.obstacles.len(), 1);
        assert_eq!(hinted.scenario, unhinted.scenario);
        assert!(
            hinted.tests < unhinted.tests,
            "{} vs {}",
            hinted.tests,
            unhinted.tests
        );
        assert_eq!(hinted.tests, with_hint);
    }

    /// Three walls, three robots and two ellipses.
    const CROWD: &str = "scenario \"crowd\" {
  d_max = 0.5
  robot point_mass \"a\" { start = (0, 0)  radius = 0.3  target { center = (20, 0) } }
  robot point_mass \"b\" { start = (0, 10)  radius = 0.3  target { center = (20, 10) } }
  robot point_mass \"c\" { start = (0, 20)  radius = 0.25  target { center = (20, 20)  radius = 0.5 } }
  ellipse { center = (10, 5)  axes = (1, 2) }
  circle { center = (10, 15)  radius = 1.25 }
  segment \"s\" { from = (5, -3)  to = (5.25, 3.125)  width = 0.2 }
  arc \"bow\" { center = (15, 25)  radius = 2.5  from = 0.1234  to = 2.5  width = 0.3 }
  polyline \"p\" { points = [(25, 0), (25, 20), (27.5, 21.25)]  width = 0.1 }
}
";

    fn crowd() -> Scenario {
        scenario_of("crowd.nav", CROWD)
    }

    #[test]
    fn walls_and_robots_shrink_like_obstacles_and_a_fleet_keeps_a_robot() {
        // Fails while the arc and robot "b" are there, the arc's radius
        // above 2 and b's target right of x = 19.
        let needs = |scenario: &Scenario| {
            let arc = scenario
                .walls
                .iter()
                .any(|wall| matches!(wall.curve, Curve::Arc { radius, .. } if radius > 2.0));
            let b = scenario
                .fleet
                .iter()
                .any(|member| member.label == "b" && member.target.center.x > 19.0);
            arc && b
        };
        let shrunk = shrink(&crowd(), &[], &mut |s: &Scenario| needs(s)).scenario;
        let hinted = shrink(
            &crowd(),
            &[Part::Wall(1), Part::Robot(1)],
            &mut |s: &Scenario| needs(s),
        );
        assert_eq!(hinted.scenario, shrunk, "the arc and b, hinted");
        assert!(needs(&shrunk));
        assert!(shrunk.obstacles.is_empty());
        assert_eq!(shrunk.walls.len(), 1);
        let Curve::Arc {
            center,
            radius,
            from,
            to,
        } = shrunk.walls[0].curve
        else {
            panic!("the arc stays");
        };
        assert_eq!(
            (center, radius, from, to),
            (Vec2::new(20.0, 30.0), 3.0, 0.1, 3.0)
        );
        assert_eq!(shrunk.walls[0].width, 0.3);
        assert_eq!(
            shrunk.fleet.len(),
            1,
            "b alone, still a fleet (the predicate needs its label)"
        );
        let b = &shrunk.fleet[0];
        assert_eq!((b.robot.start, b.robot.radius), (Vec2::new(0.0, 10.0), 0.0));
        assert_eq!(
            (b.target.center, b.target.radius),
            (Vec2::new(20.0, 10.0), 0.1)
        );
        assert_eq!(shrunk.robot.start(), b.robot.start, "robot 0 mirrors b");
        assert_eq!(shrunk.target, b.target);
    }

    #[test]
    fn a_fleet_is_never_emptied_and_one_robot_left_becomes_the_single_form() {
        let mut calls = 0;
        let shrunk = shrink(&crowd(), &[], &mut |s: &Scenario| {
            calls += 1;
            assert!(!s.is_fleet() || !s.fleet.is_empty());
            true
        })
        .scenario;
        assert!(calls > 0);
        assert!(shrunk.obstacles.is_empty() && shrunk.walls.is_empty());
        assert!(
            !shrunk.is_fleet(),
            "one robot left is written as the single robot"
        );
        assert_eq!(
            shrunk.robot.start(),
            Vec2::new(0.0, 0.0),
            "robot a, the first"
        );
    }

    /// A swinging ellipse (drawn numbers, as gen's) and a turning one.
    const SWINGS: &str = "scenario \"swings\" {
  robot point_mass { start = (1, 2) }
  target { center = (25, 26) }
  d_max = 1
  ellipse { center = (10.1234 + 2.345*sin(0.2371*t), 11.87 + 1.234*sin(0.2371*t))  axes = (1.5, 0.8) }
  ellipse { center = (20.5, 7.25)  axes = (1.5, 1.25)  angle = 0.3 + 0.01234*t }
}
";

    /// Shrinks the swings under a predicate on the swinging ellipse (the
    /// only one whose centre starts within 1 of `x = 10.1234`), checking
    /// on every candidate that the fixed fields hold the start.
    fn shrunk_swings(needs: &dyn Fn(&crate::model::Obstacle) -> bool) -> Scenario {
        let field = scenario_of("swings.nav", SWINGS);
        let mut fails = |scenario: &Scenario| {
            for obstacle in &scenario.obstacles {
                assert_eq!(obstacle.pose_at(0.0), (obstacle.center, obstacle.angle));
            }
            scenario
                .obstacles
                .iter()
                .any(|o| (o.center.x - 10.1234).abs() < 1.0 && needs(o))
        };
        assert!(fails(&field));
        shrink(&field, &[], &mut fails).scenario
    }

    #[test]
    fn a_swing_the_failure_needs_keeps_its_term_with_rounder_numbers() {
        // Needs the swing along x (0.3 or more by t = 5), not along y.
        let shrunk = shrunk_swings(&|o| (o.pose_at(5.0).0.x - o.center.x).abs() > 0.3);
        assert_eq!(
            shrunk.obstacles.len(),
            1,
            "the turning ellipse is not needed"
        );
        let swing = &shrunk.obstacles[0];
        let center = swing.motion.as_ref().and_then(|m| m.get("center"));
        assert_eq!(
            center.map(|c| c.to_string()).as_deref(),
            Some("(10.0 + (2.0 * sin(0.2 * t)), 10.0)"),
            "12 drawn digits down to 4, the motion along y gone"
        );
        assert_eq!(
            swing.center,
            Vec2::new(10.0, 10.0),
            "the start moved with it"
        );
    }

    #[test]
    fn a_swing_the_failure_does_not_need_becomes_a_fixed_ellipse() {
        let shrunk = shrunk_swings(&|o| (o.center.y - 11.87).abs() < 1.0);
        assert_eq!(shrunk.obstacles.len(), 1);
        let fixed = &shrunk.obstacles[0];
        assert!(fixed.motion.is_none(), "{fixed:?}");
        assert_eq!(fixed.center, Vec2::new(10.0, 12.0));
        let text = super::super::text::render("", &shrunk);
        assert!(text.contains("center = (10, 12)"), "{text}");
    }

    #[test]
    fn a_moving_walls_numbers_round_and_its_fixed_end_rounds_like_any() {
        let source = "scenario \"gate\" {
  robot point_mass { start = (1, 2) }
  target { center = (25, 26) }
  d_max = 1
  segment { from = (10.123 + 1.4142*sin(0.3183*t), 5.5)  to = (12.345, 8.765)  width = 0.25 }
}
";
        let field = scenario_of("gate.nav", source);
        // Needs `from` to swing by 0.5 or more by t = 3.
        let mut fails = |scenario: &Scenario| {
            scenario.walls.iter().any(|wall| {
                let Curve::Segment { from, .. } = wall.curve_at(3.0) else {
                    return false;
                };
                let Curve::Segment { from: start, .. } = wall.curve else {
                    return false;
                };
                assert_eq!(wall.curve_at(0.0), wall.curve, "the start is the motion's");
                (from - start).norm() > 0.5
            })
        };
        let shrunk = shrink(&field, &[], &mut fails).scenario;
        let wall = &shrunk.walls[0];
        let from = wall.motion.as_ref().and_then(|m| m.get("from"));
        assert_eq!(
            from.map(|c| c.to_string()).as_deref(),
            Some("(10.0 + (1.0 * sin(0.3 * t)), 6.0)")
        );
        assert_eq!(
            wall.curve,
            Curve::Segment {
                from: Vec2::new(10.0, 6.0),
                to: Vec2::new(10.0, 9.0),
            },
            "the fixed end rounds though the other moves"
        );
    }

    #[test]
    fn ddmin_finds_a_one_minimal_subset() {
        let needs = |items: &[u32]| [3, 7, 11].iter().all(|wanted| items.contains(wanted));
        let mut calls = 0;
        let kept = ddmin((0..16).collect(), &mut |items: &[u32]| {
            calls += 1;
            needs(items)
        });
        assert_eq!(kept, vec![3, 7, 11]);
        assert!(calls < 16 * 16, "{calls} calls");
        assert_eq!(ddmin(vec![1, 2], &mut |_: &[u32]| true), Vec::<u32>::new());
    }

    #[test]
    fn numbers_round_to_significant_digits_that_print_as_such() {
        assert_eq!(round_significant(12.345, 3), 12.3);
        assert_eq!(round_significant(12.345, 1), 10.0);
        assert_eq!(round_significant(0.012345, 2), 0.012);
        assert_eq!(round_significant(-2.71234, 2), -2.7);
        assert_eq!(round_significant(1234.5, 2), 1200.0);
        assert_eq!(round_significant(0.0, 3), 0.0);
        assert_eq!(round_significant(0.1 + 0.2, 1).to_string(), "0.3");
        assert_eq!(significant_digits(12.3), 3);
        assert_eq!(significant_digits(1200.0), 2);
        assert_eq!(significant_digits(0.0), 0);
        assert_eq!(significant_digits(0.1 + 0.2), 17);
    }
}
