//! A scenario as `.nav` text written like the examples: a `#` header, the
//! blocks in the examples' order, and only the properties that differ from
//! the language's defaults (read from the schema), so that a shrunk
//! scenario shows exactly what matters. A derived workspace is left out.

use std::fmt::Write as _;

use crate::model::schema::{self, DefaultValue};
use crate::model::{
    Curve, FleetRobot, Law, Obstacle, ObstacleShape, Robot, Scenario, SolverSettings, Target, Turn,
    Vec2, Wall,
};

/// The text of `scenario` under the `#` comment `header` (none when empty).
pub fn render(header: &str, scenario: &Scenario) -> String {
    let mut text = String::new();
    for line in header.lines() {
        if line.is_empty() {
            text.push_str("#\n");
        } else {
            let _ = writeln!(text, "# {line}");
        }
    }
    if !header.is_empty() {
        text.push('\n');
    }
    let _ = writeln!(text, "scenario \"{}\" {{", scenario.name);
    if scenario.workspace.explicit {
        let workspace = &scenario.workspace;
        let _ = writeln!(
            text,
            "  workspace {{ min = {}  max = {} }}",
            pair(workspace.min),
            pair(workspace.max)
        );
    }
    if scenario.fleet.is_empty() {
        line(&mut text, &robot(&scenario.robot));
        line(&mut text, &target(&scenario.target));
    }
    for member in &scenario.fleet {
        line(&mut text, &fleet_robot(member));
    }
    let _ = writeln!(text, "  d_max = {}", number(scenario.d_max));
    if scenario.law != Law::default() {
        line(&mut text, &law(&scenario.law));
    }
    if !scenario.obstacles.is_empty() || !scenario.walls.is_empty() {
        text.push('\n');
    }
    for obstacle in &scenario.obstacles {
        line(&mut text, &obstacle_block(obstacle));
    }
    for wall in &scenario.walls {
        line(&mut text, &wall_block(wall));
    }
    let solver = solver(&scenario.solver);
    if solver.properties.is_empty() {
        text.push_str("}\n");
        return text;
    }
    text.push('\n');
    line(&mut text, &solver.finish());
    text.push_str("}\n");
    text
}

fn line(text: &mut String, block: &str) {
    let _ = writeln!(text, "  {block}");
}

fn robot(robot: &Robot) -> String {
    let mut block = Block::new("robot", Some(robot.kind_name()));
    match robot {
        Robot::PointMass(point) => {
            block.pair("start", point.start);
            block.number("speed", point.speed);
            block.number("radius", point.radius);
        }
        Robot::RpArm(arm) => {
            block.number("link", arm.link);
            block.pair("start", arm.start);
            block.number("speed", arm.speed);
            if let Some(max) = arm.max_extension {
                block.number("max_extension", max);
            }
        }
    }
    block.finish()
}

fn target(target: &Target) -> String {
    let mut block = Block::new("target", None);
    block.pair("center", target.center);
    block.number("radius", target.radius);
    block.finish()
}

/// `robot point_mass "a" { start = …  target { … } }`.
fn fleet_robot(member: &FleetRobot) -> String {
    let mut block = Block::new("robot", Some("point_mass"));
    block.label = Some(member.label.clone());
    block.pair("start", member.robot.start);
    block.number("speed", member.robot.speed);
    block.number("radius", member.robot.radius);
    block.properties.push(target(&member.target));
    block.finish()
}

/// A segment, polyline or arc block; a moving end, centre or angle is
/// written as its motion's text.
fn wall_block(wall: &Wall) -> String {
    let mut block = Block::new(wall.curve.kind_name(), None);
    block.label = wall.label.clone();
    let motion = wall.motion.as_ref();
    let moving = |name: &str| {
        motion
            .and_then(|m| m.get(name))
            .map(|value| format!("{name} = {value}"))
    };
    match &wall.curve {
        Curve::Segment { from, to } => {
            for (name, point) in [("from", from), ("to", to)] {
                match moving(name) {
                    Some(property) => block.properties.push(property),
                    None => block.pair(name, *point),
                }
            }
        }
        Curve::Polyline { points, closed } => {
            let points: Vec<String> = points.iter().map(|&point| pair(point)).collect();
            block
                .properties
                .push(format!("points = [{}]", points.join(", ")));
            if *closed {
                block.properties.push("closed = true".to_owned());
            }
        }
        Curve::Arc {
            center,
            radius,
            from,
            to,
        } => {
            match moving("center") {
                Some(property) => block.properties.push(property),
                None => block.pair("center", *center),
            }
            block
                .properties
                .push(format!("radius = {}", number(*radius)));
            for (name, angle) in [("from", from), ("to", to)] {
                match moving(name) {
                    Some(property) => block.properties.push(property),
                    None => block
                        .properties
                        .push(format!("{name} = {}", number(*angle))),
                }
            }
        }
    }
    block
        .properties
        .push(format!("width = {}", number(wall.width)));
    if let Some(d_max) = wall.d_max {
        block.number("d_max", d_max);
    }
    block.finish()
}

fn obstacle_block(obstacle: &Obstacle) -> String {
    let circle = obstacle.shape == ObstacleShape::Circle
        && obstacle.semi_axes.x == obstacle.semi_axes.y
        && obstacle.angle == 0.0
        && obstacle
            .motion
            .as_ref()
            .is_none_or(|m| m.get("angle").is_none());
    let mut block = Block::new(if circle { "circle" } else { "ellipse" }, None);
    block.label = obstacle.label.clone();
    // A moving value is written as its motion's text, which reads back to
    // the same compiled tree.
    let moving = |name: &str| obstacle.motion.as_ref().and_then(|m| m.get(name));
    match moving("center") {
        Some(center) => block.properties.push(format!("center = {center}")),
        None => block.pair("center", obstacle.center),
    }
    if circle {
        block.number("radius", obstacle.semi_axes.x);
    } else {
        block.pair("axes", obstacle.semi_axes);
        match moving("angle") {
            Some(angle) => block.properties.push(format!("angle = {angle}")),
            None => block.number("angle", obstacle.angle),
        }
    }
    if let Some(d_max) = obstacle.d_max {
        block.number("d_max", d_max);
    }
    block.finish()
}

fn law(law: &Law) -> String {
    let mut block = Block::new("law", Some(law.name()));
    match *law {
        Law::Paper { turn } => {
            if turn != Turn::default() {
                block.properties.push(format!("turn = \"{}\"", turn.name()));
            }
        }
        Law::Apf { eta, rho0 } => {
            block.number("eta", eta);
            if let Some(rho0) = rho0 {
                block.number("rho0", rho0);
            }
        }
        Law::Cbf { gamma } => block.number("gamma", gamma),
        Law::Navigation { kappa } => block.number("kappa", kappa),
    }
    block.finish()
}

fn solver(solver: &SolverSettings) -> Block {
    let mut block = Block::new("solver", Some(solver.method_name()));
    match *solver {
        SolverSettings::Rk4 {
            dt,
            t_max,
            tolerance,
        } => {
            block.number("dt", dt);
            block.number("t_max", t_max);
            block.number("tolerance", tolerance);
        }
        SolverSettings::Dopri5 {
            rtol,
            atol,
            t_max,
            tolerance,
        } => {
            block.number("rtol", rtol);
            block.number("atol", atol);
            block.number("t_max", t_max);
            block.number("tolerance", tolerance);
        }
    }
    block
}

/// One block being written: its properties that differ from their defaults.
struct Block {
    kind: &'static str,
    variant: Option<&'static str>,
    label: Option<String>,
    properties: Vec<String>,
}

impl Block {
    fn new(kind: &'static str, variant: Option<&'static str>) -> Self {
        Block {
            kind,
            variant,
            label: None,
            properties: Vec::new(),
        }
    }

    /// Writes `name = value` unless `value` is the schema's default.
    fn number(&mut self, name: &str, value: f64) {
        if default_of(self.kind, self.variant, name) != Some(value) {
            self.properties.push(format!("{name} = {}", number(value)));
        }
    }

    /// Pairs have no defaults in the language: always written.
    fn pair(&mut self, name: &str, value: Vec2) {
        self.properties.push(format!("{name} = {}", pair(value)));
    }

    fn finish(&self) -> String {
        let mut head = self.kind.to_owned();
        if let Some(variant) = self.variant {
            let _ = write!(head, " {variant}");
        }
        if let Some(label) = &self.label {
            let _ = write!(head, " \"{label}\"");
        }
        if self.properties.is_empty() {
            return format!("{head} {{}}");
        }
        format!("{head} {{ {} }}", self.properties.join("  "))
    }
}

/// The default the schema gives property `name` of a block, if it has one.
pub(super) fn default_of(kind: &str, variant: Option<&str>, name: &str) -> Option<f64> {
    match schema::property_of(kind, variant, name)?.default {
        DefaultValue::Value(value) => Some(value),
        _ => None,
    }
}

/// Rust's shortest round-trip decimal, never `-0`.
fn number(value: f64) -> String {
    format!("{}", value + 0.0)
}

fn pair(point: Vec2) -> String {
    format!("({}, {})", number(point.x), number(point.y))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::compile;

    const FIELD: &str = "scenario \"field\" {
  workspace { min = (0, 0)  max = (30, 30) }
  robot point_mass { start = (1.5, 2)  speed = 2 }
  target { center = (25, 26)  radius = 0.5 }
  d_max = 1

  ellipse \"slab\" { center = (10, 11)  axes = (3, 0.5)  angle = 0.3 }
  ellipse { center = (20, 5)  axes = (1, 2) }
  circle { center = (5, 20)  radius = 1.5 }

  solver rk4 { t_max = 2000 }
}
";

    #[test]
    fn the_text_compiles_back_to_the_same_scenario_and_leaves_defaults_out() {
        let compiled = compile("field.nav", FIELD.as_bytes()).expect("compiles");
        let scenario = &compiled.file.scenarios[0];
        let text = render("", scenario);
        assert_eq!(
            text, FIELD,
            "defaults left out, blocks in the examples' order"
        );
        let again = compile("again.nav", text.as_bytes()).expect("compiles again");
        let mut back = again.file.scenarios[0].clone();
        back.span = scenario.span;
        for (obstacle, original) in back.obstacles.iter_mut().zip(&scenario.obstacles) {
            obstacle.span = original.span;
        }
        assert_eq!(&back, scenario);
    }

    #[test]
    fn a_moving_obstacle_is_written_with_its_motion_and_read_back() {
        let source = FIELD.replace(
            "ellipse \"slab\" { center = (10, 11)  axes = (3, 0.5)  angle = 0.3 }",
            "ellipse \"slab\" { center = (10 + sin(0.2*t), 11)  axes = (3, 0.5)  angle = 0.3 + 0.1*t }",
        );
        let compiled = compile("field.nav", source.as_bytes()).expect("compiles");
        let scenario = &compiled.file.scenarios[0];
        let text = render("", scenario);
        let again = compile("again.nav", text.as_bytes()).expect("compiles again");
        let back = &again.file.scenarios[0].obstacles[0];
        assert_eq!(back.motion, scenario.obstacles[0].motion, "{text}");
        assert!(back.motion.is_some());
    }

    #[test]
    fn a_law_other_than_the_default_is_written_and_read_back() {
        let mut scenario = compile("field.nav", FIELD.as_bytes())
            .expect("compiles")
            .file
            .scenarios[0]
            .clone();
        for law in [
            Law::Paper {
                turn: Turn::Gradient,
            },
            Law::Apf {
                eta: 2.0,
                rho0: Some(1.5),
            },
            Law::Cbf {
                gamma: Law::DEFAULT_GAMMA,
            },
            Law::Navigation { kappa: 8.0 },
        ] {
            scenario.law = law;
            let text = render("", &scenario);
            let back = compile("law.nav", text.as_bytes()).expect("compiles with the law");
            assert!(back.warnings.is_empty());
            assert_eq!(back.file.scenarios[0].law, law, "{text}");
        }
        scenario.law = Law::Cbf {
            gamma: Law::DEFAULT_GAMMA,
        };
        assert!(render("", &scenario).contains("\n  law cbf {}\n"));
    }

    #[test]
    fn a_header_becomes_comment_lines_and_a_derived_workspace_is_left_out() {
        let mut scenario = compile("field.nav", FIELD.as_bytes())
            .expect("compiles")
            .file
            .scenarios[0]
            .clone();
        scenario.workspace.explicit = false;
        let text = render("first line\n\nthird line", &scenario);
        assert!(text.starts_with("# first line\n#\n# third line\n\nscenario \"field\" {\n  robot"));
    }
}
