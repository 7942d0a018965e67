//! Validation of a lowered scenario's geometry, and the default workspace.
//!
//! Errors: the robot starting inside an (inflated) obstacle or at the
//! target, the target inside an obstacle, and the arm's reach. Warnings:
//! overlapping obstacles (the paper's Assumption 1), the target inside a
//! sensing zone, start or target outside the workspace, more rk4 steps than
//! the solver's cap.

use super::diagnostics::{self as diag, Diagnostic};
use super::geometry::{self, Ellipse};
use super::lower::{LawOrigin, Lowered};
use super::{Law, Robot, Scenario, SolverSettings, Span, Vec2, Wall, Workspace};

mod fleet;
mod walls;

/// At most this many overlapping pairs are reported one by one; the rest
/// are counted in one more warning.
pub(super) const MAX_OVERLAP_REPORTS: usize = 20;
/// At most this many "target inside a sensing zone" warnings per scenario.
pub(super) const MAX_SENSING_REPORTS: usize = 20;

/// Checks `scenario`'s geometry; returns its workspace (the written one, or
/// the default) when there is no error.
pub(super) fn check(scenario: &Lowered, report: &mut dyn FnMut(Diagnostic)) -> Option<Workspace> {
    let mut errors = 0;
    let mut error = |d: Diagnostic, report: &mut dyn FnMut(Diagnostic)| {
        errors += 1;
        report(d);
    };
    let start = scenario.robot.start();
    let target = scenario.target.center;
    let (start_span, target_span) = (scenario.robot_spans.start, scenario.target_span);
    for placed in placed_robots(scenario) {
        check_placement(scenario, &placed, &mut |d| error(d, report));
    }
    fleet::check_overlaps(scenario, &mut |d| error(d, report));
    if let Robot::RpArm(arm) = &scenario.robot {
        for (point, which, span) in [
            (start, "start", start_span),
            (target, "target", target_span),
        ] {
            let distance = point.norm();
            if distance <= arm.link {
                error(
                    diag::inside_link_disk(span, scenario.robot_spans.link, which),
                    report,
                );
            } else if let Some(max) = arm.max_extension {
                if distance - arm.link > max {
                    let needed = distance - arm.link;
                    error(
                        diag::beyond_reach(span, scenario.robot_spans.max_extension, which, needed),
                        report,
                    );
                }
            }
        }
        check_arm_base(scenario, &mut |d| error(d, report));
    }
    if errors > 0 {
        return None;
    }
    warn_overlaps(scenario, report);
    walls::warn_overlaps(scenario, report);
    warn_sensing_zones(scenario, report);
    walls::warn_sensing_zones(scenario, report);
    warn_step_cap(scenario, report);
    fleet::warn_targets(scenario, report);
    let workspace = match &scenario.workspace {
        Some((workspace, span)) => {
            for (point, which, point_span) in [
                (start, "start", start_span),
                (target, "target", target_span),
            ] {
                if !workspace.contains(point) {
                    report(diag::outside_workspace(point_span, *span, which));
                }
            }
            workspace.clone()
        }
        None => default_workspace(scenario),
    };
    Some(workspace)
}

/// Where one robot starts and ends, with its radius and the spans to label.
struct Placed {
    start: Vec2,
    radius: f64,
    target: Vec2,
    start_span: Span,
    target_span: Span,
}

/// The scenario's robot, or every robot of its fleet.
fn placed_robots(scenario: &Lowered) -> Vec<Placed> {
    if scenario.fleet.is_empty() {
        return vec![Placed {
            start: scenario.robot.start(),
            radius: scenario.robot.radius(),
            target: scenario.target.center,
            start_span: scenario.robot_spans.start,
            target_span: scenario.target_span,
        }];
    }
    scenario
        .fleet
        .iter()
        .map(|r| Placed {
            start: r.robot.robot.start,
            radius: r.robot.robot.radius,
            target: r.robot.target.center,
            start_span: r.start_span,
            target_span: r.target_span,
        })
        .collect()
}

/// An obstacle or wall (where it is at `t = 0`) over an RP arm's base, the
/// origin: the arm's body, from the base to the end-effector, would start
/// through it. One that the body crosses between the base and the start,
/// holding neither (the start inside one is `start_inside_obstacle`): the
/// run would be a collision at `t = 0`.
fn check_arm_base(scenario: &Lowered, error: &mut dyn FnMut(Diagnostic)) {
    let (base, start) = (Vec2::zeros(), scenario.robot.start());
    let over_base = obstacles_where(
        scenario,
        |ellipse| ellipse.contains(base),
        |wall| wall.distance_to_curve(base) <= wall.width,
    );
    for (header, name) in over_base {
        error(diag::obstacle_over_arm_base(
            header,
            scenario.robot_header,
            &name,
        ));
    }
    let across_body = obstacles_where(
        scenario,
        |ellipse| {
            let ends_inside = ellipse.contains(base) || ellipse.contains(start);
            !ends_inside && ellipse.meets_segment(base, start)
        },
        |wall| {
            let ends_inside = [base, start]
                .iter()
                .any(|&end| wall.distance_to_curve(end) <= wall.width);
            !ends_inside
                && wall.curve.squared_distance_to_segment(base, start) <= wall.width.powi(2)
        },
    );
    for (header, name) in across_body {
        let start_span = scenario.robot_spans.start;
        error(diag::arm_body_across_obstacle(start_span, header, &name));
    }
}

/// The header span and name of every obstacle whose ellipse (at `t = 0`)
/// `ellipse` accepts, then of every wall `wall` accepts.
fn obstacles_where(
    scenario: &Lowered,
    ellipse: impl Fn(&Ellipse) -> bool,
    wall: impl Fn(&Wall) -> bool,
) -> Vec<(Span, String)> {
    let ellipses = scenario.obstacles.iter().enumerate();
    let ellipses = ellipses
        .filter(|(_, obstacle)| ellipse(&obstacle.ellipse()))
        .map(|(index, obstacle)| {
            (
                scenario.obstacle_headers[index],
                obstacle.display_name(index),
            )
        });
    let walls = scenario.walls.iter().enumerate();
    let walls = walls
        .filter(|(_, w)| wall(w))
        .map(|(index, w)| (scenario.wall_headers[index], w.display_name(index)));
    ellipses.chain(walls).collect()
}

/// A robot starting at its target, or its start or target inside an
/// (inflated) obstacle or wall.
fn check_placement(scenario: &Lowered, placed: &Placed, error: &mut dyn FnMut(Diagnostic)) {
    let Placed {
        start,
        radius,
        target,
        start_span,
        target_span,
    } = *placed;
    if start == target {
        error(diag::start_at_target(start_span, target_span));
    }
    for (index, obstacle) in scenario.obstacles.iter().enumerate() {
        let inflated = obstacle.ellipse().grown(radius);
        if inflated.contains(start) {
            let name = obstacle.display_name(index);
            error(diag::start_inside_obstacle(
                start_span,
                scenario.obstacle_headers[index],
                &name,
                radius > 0.0,
            ));
        }
        if inflated.contains(target) {
            let name = obstacle.display_name(index);
            error(diag::target_inside_obstacle(
                target_span,
                scenario.obstacle_headers[index],
                &name,
            ));
        }
    }
    for (index, wall) in scenario.walls.iter().enumerate() {
        let reach = wall.width + radius;
        let header = scenario.wall_headers[index];
        if wall.distance_to_curve(start) <= reach {
            let name = wall.display_name(index);
            error(diag::start_inside_obstacle(
                start_span,
                header,
                &name,
                radius > 0.0,
            ));
        }
        if wall.distance_to_curve(target) <= reach {
            let name = wall.display_name(index);
            error(diag::target_inside_obstacle(target_span, header, &name));
        }
    }
}

/// A law other than the paper's on an RP arm, whose joint dynamics run
/// only the paper's law: the error, at the law's origin (the `law` block,
/// or the `--law` text), and that origin.
pub(super) fn law_on_robot(scenario: &Lowered) -> Option<(Diagnostic, LawOrigin)> {
    let law = scenario.law;
    let span = match scenario.law_origin {
        _ if runs_law(&scenario.robot, law) => return None,
        LawOrigin::Written(span) | LawOrigin::CommandLine(span) => span,
        // The default is the paper's law.
        LawOrigin::Default => return None,
    };
    let problem = diag::law_on_rp_arm(span, law.name(), scenario.robot_header);
    Some((problem, scenario.law_origin))
}

/// Whether `robot` can run `law`: the RP arm runs the paper's law only;
/// every law avoids walls and moving obstacles (`crate::dynamics::laws`).
fn runs_law(robot: &Robot, law: Law) -> bool {
    matches!(law, Law::Paper { .. }) || !matches!(robot, Robot::RpArm(_))
}

/// Why `scenario`'s robot can't run `law`, in the words of the compiler's
/// diagnostic, for a front-end that replaces laws after compiling
/// (`navsim compare`); `None` when it can.
pub fn law_refused(scenario: &Scenario, law: Law) -> Option<String> {
    let none = Default::default();
    (!runs_law(&scenario.robot, law))
        .then(|| diag::law_on_rp_arm(none, law.name(), none).to_string())
}

/// The radius the obstacles are inflated by in the overlap warnings and
/// the default workspace: the robot's, or a fleet's largest (what overlaps
/// for any robot overlaps for the widest, whose zones reach farthest).
pub(super) fn widest_radius(scenario: &Lowered) -> f64 {
    match scenario.fleet.is_empty() {
        true => scenario.robot.radius(),
        false => placed_robots(scenario)
            .iter()
            .map(|placed| placed.radius)
            .fold(0.0, f64::max),
    }
}

fn warn_overlaps(scenario: &Lowered, report: &mut dyn FnMut(Diagnostic)) {
    let radius = widest_radius(scenario);
    let ellipses: Vec<Ellipse> = scenario
        .obstacles
        .iter()
        .map(|o| o.ellipse().grown(radius))
        .collect();
    let pairs = geometry::overlapping_pairs(&ellipses);
    for &(i, j) in pairs.iter().take(MAX_OVERLAP_REPORTS) {
        let (first, second) = (&scenario.obstacles[i], &scenario.obstacles[j]);
        let names = (first.display_name(i), second.display_name(j));
        report(diag::obstacles_overlap(
            scenario.obstacle_headers[j],
            scenario.obstacle_headers[i],
            (&names.0, &names.1),
            radius > 0.0,
        ));
    }
    if let Some(&(_, j)) = pairs.get(MAX_OVERLAP_REPORTS) {
        report(diag::more_overlaps(
            scenario.obstacle_headers[j],
            pairs.len() - MAX_OVERLAP_REPORTS,
        ));
    }
}

/// Each robot's target centre inside an obstacle's sensing zone, inflated
/// by that robot's radius.
fn warn_sensing_zones(scenario: &Lowered, report: &mut dyn FnMut(Diagnostic)) {
    for placed in placed_robots(scenario) {
        let (radius, target) = (placed.radius, placed.target);
        let inside = scenario.obstacles.iter().enumerate().filter(|(_, o)| {
            o.ellipse()
                .grown(radius + o.effective_d_max(scenario.d_max))
                .contains(target)
        });
        for (index, obstacle) in inside.take(MAX_SENSING_REPORTS) {
            report(diag::target_in_sensing_zone(
                placed.target_span,
                scenario.obstacle_headers[index],
                &obstacle.display_name(index),
            ));
        }
    }
}

/// rk4 takes `t_max / dt` steps to reach `t_max`: more than the solver's
/// cap means the run ends in a `step_limit` error, possibly after minutes.
fn warn_step_cap(scenario: &Lowered, report: &mut dyn FnMut(Diagnostic)) {
    if let SolverSettings::Rk4 { dt, t_max, .. } = scenario.solver {
        if t_max / dt > SolverSettings::MAX_STEPS as f64 {
            report(diag::too_many_steps(
                scenario.solver_span,
                dt,
                t_max,
                SolverSettings::MAX_STEPS,
            ));
        }
    }
}

/// The bounding box of the start, the target disk, the obstacles' sensing
/// zones (and, for the arm, its base and link disk), grown on every side by
/// a tenth of its larger side, and by at least 1.
pub(super) fn default_workspace(scenario: &Lowered) -> Workspace {
    let mut lo = scenario.robot.start();
    let mut hi = lo;
    let mut include = |center: Vec2, half: Vec2| {
        lo = lo.inf(&(center - half));
        hi = hi.sup(&(center + half));
    };
    let target = &scenario.target;
    include(target.center, Vec2::repeat(target.radius));
    for robot in &scenario.fleet {
        let (start, target) = (robot.robot.robot.start, &robot.robot.target);
        include(start, Vec2::repeat(robot.robot.robot.radius));
        include(target.center, Vec2::repeat(target.radius));
    }
    if let Robot::RpArm(arm) = &scenario.robot {
        include(Vec2::zeros(), Vec2::repeat(arm.link));
    }
    let radius = widest_radius(scenario);
    for obstacle in &scenario.obstacles {
        let zone = obstacle
            .ellipse()
            .grown(radius + obstacle.effective_d_max(scenario.d_max));
        include(zone.center, zone.half_extent());
    }
    for wall in &scenario.walls {
        let (min, max) = wall.curve.bounds();
        let reach = wall.width + radius + wall.effective_d_max(scenario.d_max);
        include((min + max) / 2.0, (max - min) / 2.0 + Vec2::repeat(reach));
    }
    let margin = (0.1 * (hi - lo).max()).max(1.0);
    Workspace {
        min: lo.add_scalar(-margin),
        max: hi.add_scalar(margin),
        explicit: false,
    }
}
