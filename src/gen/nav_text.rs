//! Writes a generated [`Scenario`] as `.nav` text, recording in the model
//! the byte spans its blocks get, as the compiler would.

use std::fmt::Write;

use crate::model::{Robot, Scenario, SolverSettings, Span, Vec2};

/// The `.nav` text of `scenario` under a `#` comment `header`; fills in
/// the scenario's and every obstacle's span.
pub(super) fn render(header: &str, scenario: &mut Scenario) -> String {
    let mut text = String::new();
    for line in header.lines() {
        line_to(&mut text, format_args!("# {line}"));
    }
    let scenario_start = text.len();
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
    robot(&mut text, &scenario.robot);
    line_to(
        &mut text,
        format_args!(
            "  target {{ center = {}  radius = {} }}",
            pair(scenario.target.center),
            scenario.target.radius
        ),
    );
    line_to(&mut text, format_args!("  d_max = {}", scenario.d_max));
    for obstacle in &mut scenario.obstacles {
        text.push_str("  ");
        let start = text.len();
        write!(
            text,
            "ellipse {{ center = {}  axes = {}  angle = {} }}",
            pair(obstacle.center),
            pair(obstacle.semi_axes),
            obstacle.angle
        )
        .expect("writing to a String cannot fail");
        obstacle.span = Span::new(start, text.len());
        text.push('\n');
    }
    solver(&mut text, &scenario.solver);
    text.push('}');
    scenario.span = Span::new(scenario_start, text.len());
    text.push('\n');
    text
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
