//! Writes a generated [`Scenario`] as `.nav` text in the canonical layout
//! (through [`format_source`]), recording in the model the byte spans its
//! blocks get, as the compiler would.

use std::fmt::Write;

use crate::format::format_source;
use crate::model::{Curve, Robot, Scenario, SolverSettings, Span, Vec2, Wall};
use crate::syntax::{self, ast};

/// The `.nav` text of `scenario` under a `#` comment `header`, formatted;
/// fills in the scenario's and every obstacle's span.
pub(super) fn render(header: &str, scenario: &mut Scenario) -> String {
    let text = format_source(&unformatted(header, scenario))
        .expect("the generated text parses: the tests format every kind of file gen writes");
    record_spans(&text, scenario);
    text
}

/// Sets the spans of `scenario`, its fleet, its obstacles and its walls to
/// those of their blocks in `text`: the robots of a fleet follow the
/// workspace; the ellipses, then the walls, are the blocks just before the
/// last one (the solver), in order, as [`unformatted`] writes them.
fn record_spans(text: &str, scenario: &mut Scenario) {
    let Ok(file) = syntax::parse(text) else {
        return;
    };
    let Some(ast::TopItem::Scenario(decl)) = file.items.first() else {
        return;
    };
    scenario.span = decl.span;
    let blocks: Vec<Span> = decl
        .body
        .items
        .iter()
        .filter_map(|item| match item {
            ast::Item::Block(block) => Some(block.span),
            _ => None,
        })
        .collect();
    let solver = blocks.len().saturating_sub(1);
    // After the workspace, as `unformatted` writes them.
    for (robot, span) in scenario.fleet.iter_mut().zip(blocks.iter().skip(1)) {
        robot.span = *span;
    }
    let first_wall = solver.saturating_sub(scenario.walls.len());
    let first_obstacle = first_wall.saturating_sub(scenario.obstacles.len());
    for (obstacle, span) in scenario
        .obstacles
        .iter_mut()
        .zip(&blocks[first_obstacle..first_wall])
    {
        obstacle.span = *span;
    }
    for (wall, span) in scenario.walls.iter_mut().zip(&blocks[first_wall..solver]) {
        wall.span = *span;
    }
}

/// The text of `scenario`, one block per line, before formatting.
fn unformatted(header: &str, scenario: &Scenario) -> String {
    let mut text = String::new();
    for line in header.lines() {
        line_to(&mut text, format_args!("# {line}"));
    }
    line_to(&mut text, format_args!("scenario \"{}\" {{", scenario.name));
    let workspace = &scenario.workspace;
    line_to(
        &mut text,
        format_args!(
            "  workspace {{ min = {}  max = {} }}",
            pair(workspace.min),
            pair(workspace.max)
        ),
    );
    if scenario.fleet.is_empty() {
        robot(&mut text, &scenario.robot);
        line_to(
            &mut text,
            format_args!(
                "  target {{ center = {}  radius = {} }}",
                pair(scenario.target.center),
                scenario.target.radius
            ),
        );
    }
    for member in &scenario.fleet {
        line_to(
            &mut text,
            format_args!(
                "  robot point_mass \"{}\" {{ start = {}  speed = {}  radius = {}  target {{ center = {}  radius = {} }} }}",
                member.label,
                pair(member.robot.start),
                member.robot.speed,
                member.robot.radius,
                pair(member.target.center),
                member.target.radius
            ),
        );
    }
    line_to(&mut text, format_args!("  d_max = {}", scenario.d_max));
    for obstacle in &scenario.obstacles {
        line_to(
            &mut text,
            format_args!(
                "  ellipse {{ center = {}  axes = {}  angle = {} }}",
                match obstacle.motion.as_ref().and_then(|m| m.get("center")) {
                    Some(moving) => moving.to_string(),
                    None => pair(obstacle.center),
                },
                pair(obstacle.semi_axes),
                obstacle.angle
            ),
        );
    }
    for wall in &scenario.walls {
        line_to(&mut text, format_args!("  {}", wall_block(wall)));
    }
    solver(&mut text, &scenario.solver);
    text.push_str("}\n");
    text
}

/// A segment's or an arc's block (gen draws no polylines).
fn wall_block(wall: &Wall) -> String {
    let width = wall.width;
    match &wall.curve {
        Curve::Segment { from, to } => format!(
            "segment {{ from = {}  to = {}  width = {width} }}",
            pair(*from),
            pair(*to)
        ),
        Curve::Arc {
            center,
            radius,
            from,
            to,
        } => format!(
            "arc {{ center = {}  radius = {radius}  from = {from}  to = {to}  width = {width} }}",
            pair(*center)
        ),
        Curve::Polyline { .. } => unreachable!("gen draws segments and arcs only"),
    }
}

fn robot(text: &mut String, robot: &Robot) {
    match robot {
        Robot::PointMass(point) => line_to(
            text,
            format_args!(
                "  robot point_mass {{ start = {}  speed = {}  radius = {} }}",
                pair(point.start),
                point.speed,
                point.radius
            ),
        ),
        Robot::RpArm(arm) => line_to(
            text,
            format_args!(
                "  robot rp_arm {{ link = {}  start = {}  speed = {} }}",
                arm.link,
                pair(arm.start),
                arm.speed
            ),
        ),
    }
}

fn solver(text: &mut String, solver: &SolverSettings) {
    match solver {
        SolverSettings::Rk4 {
            dt,
            t_max,
            tolerance,
        } => line_to(
            text,
            format_args!("  solver rk4 {{ dt = {dt}  t_max = {t_max}  tolerance = {tolerance} }}"),
        ),
        SolverSettings::Dopri5 {
            rtol,
            atol,
            t_max,
            tolerance,
        } => line_to(
            text,
            format_args!(
                "  solver dopri5 {{ rtol = {rtol}  atol = {atol}  t_max = {t_max}  tolerance = {tolerance} }}"
            ),
        ),
    }
}

fn line_to(text: &mut String, line: std::fmt::Arguments<'_>) {
    text.write_fmt(line)
        .expect("writing to a String cannot fail");
    text.push('\n');
}

/// `(x, y)` with Rust's shortest round-trip decimals, the same on every platform.
fn pair(point: Vec2) -> String {
    format!("({}, {})", point.x, point.y)
}
