//! Lowering: syntax tree → typed scenarios.
//!
//! Walks each scenario's body in order with a [`Scope`], evaluating `let`s,
//! unrolling `for` loops and binding the values of one sweep instance, and
//! builds the robot, target, obstacles, workspace and solver with their
//! defaults. Geometry is checked afterwards, in `validate.rs`, on scenarios
//! that lowered without error.

use std::collections::HashMap;

use super::diagnostics::{self as diag, Diagnostic};
use super::eval::{self, Scope, Value};
use super::properties::{Properties, Range};
use super::{
    CompileOptions, Obstacle, ObstacleShape, PointMass, Robot, RpArm, SolverSettings, Span,
    SweepValue, Target, Vec2, Workspace,
};
use crate::syntax::ast::{self, Block, BlockArgument, Body, Ident, Item};

/// The most obstacles one scenario may have after unrolling.
pub const MAX_OBSTACLES: usize = 1_000_000;
/// The most iterations one `for` loop may run.
pub const MAX_LOOP_ITERATIONS: usize = 1_000_000;
/// The most items unrolling may visit in one scenario, over all its loops.
pub const MAX_UNROLLED_ITEMS: usize = 4_000_000;

pub const BLOCK_KINDS: &[&str] = &[
    "robot",
    "target",
    "ellipse",
    "circle",
    "workspace",
    "solver",
];
pub const ROBOT_KINDS: &[&str] = &["point_mass", "rp_arm"];
pub const SOLVER_METHODS: &[&str] = &["rk4", "dopri5"];
pub const SCENARIO_PROPERTIES: &[&str] = &["d_max"];

const POINT_MASS_PROPERTIES: &[&str] = &["start", "speed", "radius"];
const RP_ARM_PROPERTIES: &[&str] = &["link", "start", "speed", "max_extension"];
const TARGET_PROPERTIES: &[&str] = &["center", "radius"];
const ELLIPSE_PROPERTIES: &[&str] = &["center", "axes", "angle", "d_max"];
const CIRCLE_PROPERTIES: &[&str] = &["center", "radius", "d_max"];
const WORKSPACE_PROPERTIES: &[&str] = &["min", "max"];
const RK4_PROPERTIES: &[&str] = &["dt", "t_max", "tolerance"];
const DOPRI5_PROPERTIES: &[&str] = &["rtol", "atol", "t_max", "tolerance"];

/// Every `block.property` path `--set` may override, and its block's
/// property lists.
pub const OVERRIDABLE_BLOCKS: &[(&str, &[&[&str]])] = &[
    ("robot", &[POINT_MASS_PROPERTIES, RP_ARM_PROPERTIES]),
    ("target", &[TARGET_PROPERTIES]),
    ("workspace", &[WORKSPACE_PROPERTIES]),
    ("solver", &[RK4_PROPERTIES, DOPRI5_PROPERTIES]),
];

/// Where the robot's and target's values came from, for geometry labels.
#[derive(Debug, Clone, Copy)]
pub struct RobotSpans {
    pub start: Span,
    pub link: Span,
    pub max_extension: Span,
}

/// A scenario that lowered without error, with the spans validation needs.
#[derive(Debug, Clone)]
pub struct Lowered {
    pub robot: Robot,
    pub robot_spans: RobotSpans,
    pub target: Target,
    pub target_span: Span,
    pub d_max: f64,
    pub obstacles: Vec<Obstacle>,
    /// Each obstacle's block header (`ellipse "big"`), for labels that
    /// should not quote the whole block.
    pub obstacle_headers: Vec<Span>,
    pub workspace: Option<(Workspace, Span)>,
    pub solver: SolverSettings,
}

/// Something already reported stops the current item; unrolling limits stop
/// the whole scenario.
enum Stop {
    Item,
    Scenario,
}

struct Builder<'a> {
    options: &'a CompileOptions,
    diagnostics: &'a mut Vec<Diagnostic>,
    errors_before: usize,
    d_max: Option<(Option<f64>, Span)>,
    robot: Option<(Option<(Robot, RobotSpans)>, Span)>,
    target: Option<(Option<(Target, Span)>, Span)>,
    workspace: Option<(Option<Workspace>, Span)>,
    solver: Option<(Option<SolverSettings>, Span)>,
    obstacles: Vec<Obstacle>,
    obstacle_headers: Vec<Span>,
    unrolled_items: usize,
    loop_depth: usize,
}

/// Lowers one scenario body in `scope` (the file's lets and this instance's
/// sweep values); `None` when something was reported.
pub fn scenario(
    decl: &ast::ScenarioDecl,
    scope: &mut Scope,
    sweep_values: &[SweepValue],
    options: &CompileOptions,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<Lowered> {
    let errors_before = diagnostics.len();
    let mut builder = Builder {
        options,
        diagnostics,
        errors_before,
        d_max: None,
        robot: None,
        target: None,
        workspace: None,
        solver: None,
        obstacles: Vec::new(),
        obstacle_headers: Vec::new(),
        unrolled_items: 0,
        loop_depth: 0,
    };
    // A swept name is visible in the whole scenario, wherever its `sweep`
    // stands.
    for swept in sweep_values {
        scope.bind(&swept.name, Value::Number(swept.value));
    }
    let completed = builder.body(&decl.body, scope);
    builder.finish(decl, completed.is_ok())
}

impl Builder<'_> {
    fn report(&mut self, diagnostic: Diagnostic) {
        self.diagnostics.push(diagnostic);
    }

    fn body(&mut self, body: &Body, scope: &mut Scope) -> Result<(), Stop> {
        for item in &body.items {
            self.unrolled_items += 1;
            if self.unrolled_items > MAX_UNROLLED_ITEMS {
                self.report(diag::unrolling_too_large(
                    item_span(item),
                    MAX_UNROLLED_ITEMS,
                ));
                return Err(Stop::Scenario);
            }
            match self.item(item, scope) {
                Ok(()) | Err(Stop::Item) => {}
                Err(Stop::Scenario) => return Err(Stop::Scenario),
            }
        }
        Ok(())
    }

    fn item(&mut self, item: &Item, scope: &mut Scope) -> Result<(), Stop> {
        match item {
            Item::Let(binding) => {
                eval::bind_let(binding, scope, &mut |d| self.diagnostics.push(d));
                Ok(())
            }
            Item::Sweep(sweep) => {
                if self.loop_depth > 0 {
                    self.report(diag::sweep_in_loop(sweep.span));
                    return Err(Stop::Item);
                }
                Ok(())
            }
            Item::For(for_loop) => self.unroll(for_loop, scope),
            Item::Property(property) => {
                self.scenario_property(property, scope);
                Ok(())
            }
            Item::Block(block) => self.block(block, scope),
        }
    }

    fn unroll(&mut self, for_loop: &ast::ForLoop, scope: &mut Scope) -> Result<(), Stop> {
        let start = self.loop_bound(&for_loop.start, scope)?;
        let end = self.loop_bound(&for_loop.end, scope)?;
        let range_span = Span::new(for_loop.start.span.start, for_loop.end.span.end);
        if end <= start {
            self.report(diag::empty_range(range_span, start, end));
            return Err(Stop::Item);
        }
        let count = end - start;
        if count > MAX_LOOP_ITERATIONS as f64 {
            self.report(diag::range_too_large(
                range_span,
                count,
                MAX_LOOP_ITERATIONS,
            ));
            return Err(Stop::Item);
        }
        self.loop_depth += 1;
        let mut result = Ok(());
        // Bounds are integers below 2^53 in magnitude here, so counting in
        // f64 is exact.
        let mut i = start;
        while i < end {
            let mark = scope.mark();
            scope.bind(&for_loop.variable.text, Value::Number(i));
            let reported = self.diagnostics.len();
            result = self.body(&for_loop.body, scope);
            for d in &mut self.diagnostics[reported..] {
                d.found_in_iteration(&for_loop.variable.text, i);
            }
            scope.truncate(mark);
            if result.is_err() {
                break;
            }
            i += 1.0;
        }
        self.loop_depth -= 1;
        result
    }

    fn loop_bound(&mut self, expr: &ast::Expr, scope: &Scope) -> Result<f64, Stop> {
        let value = eval::number(expr, scope, "a `for` bound").map_err(|d| {
            self.report(d);
            Stop::Item
        })?;
        if !value.is_finite() {
            self.report(diag::non_finite(expr.span, value));
            return Err(Stop::Item);
        }
        if value.fract() != 0.0 || value.abs() > 9.0e15 {
            self.report(diag::non_integer_range(expr.span, value));
            return Err(Stop::Item);
        }
        Ok(value)
    }

    fn scenario_property(&mut self, property: &ast::Property, scope: &Scope) {
        let name = property.name.text.as_str();
        if name != "d_max" {
            let mut known: Vec<&str> = SCENARIO_PROPERTIES.to_vec();
            known.extend(BLOCK_KINDS);
            let diagnostic = match diag::closest(name, known.iter().copied()) {
                Some(block) if BLOCK_KINDS.contains(&block) || name == block => {
                    diag::unknown_property(
                        property.name.span,
                        name,
                        "a scenario",
                        SCENARIO_PROPERTIES,
                    )
                    .with_help(format!("did you mean the block `{block} {{ … }}`?"))
                }
                _ => diag::unknown_property(
                    property.name.span,
                    name,
                    "a scenario",
                    SCENARIO_PROPERTIES,
                ),
            };
            self.report(diagnostic);
            return;
        }
        if let Some((_, first)) = self.d_max {
            self.report(diag::duplicate_property(property.span, first, name));
            return;
        }
        let value = match self.options.property_override("d_max") {
            Some(value) => Ok(value),
            None => eval::evaluate(&property.value, scope),
        };
        let d_max = self.checked_d_max(value, property.value.span);
        self.d_max = Some((d_max, property.span));
    }

    /// `d_max` must be a finite number > 0; what is wrong is reported at `span`.
    fn checked_d_max(&mut self, value: Result<Value, Diagnostic>, span: Span) -> Option<f64> {
        let diagnostic = match value {
            Ok(Value::Number(x)) if x.is_finite() && x > 0.0 => return Some(x),
            Ok(Value::Number(x)) if !x.is_finite() => diag::non_finite(span, x),
            Ok(Value::Number(x)) => diag::out_of_range(span, "`d_max`", "> 0", x),
            Ok(other) => diag::wrong_type(span, "a number", other.type_name(), "`d_max`"),
            Err(d) => d,
        };
        self.report(diagnostic);
        None
    }

    fn block(&mut self, block: &Block, scope: &Scope) -> Result<(), Stop> {
        match block.kind.text.as_str() {
            "robot" => {
                if self.once("robot", self.robot.as_ref().map(|r| r.1), block) {
                    let robot = self.robot_block(block, scope);
                    self.robot = Some((robot, block.header_span()));
                }
            }
            "target" => {
                if self.once("target", self.target.as_ref().map(|r| r.1), block) {
                    let target = self.target_block(block, scope);
                    self.target = Some((target, block.header_span()));
                }
            }
            "workspace" => {
                if self.once("workspace", self.workspace.as_ref().map(|r| r.1), block) {
                    let workspace = self.workspace_block(block, scope);
                    self.workspace = Some((workspace, block.span));
                }
            }
            "solver" => {
                if self.once("solver", self.solver.as_ref().map(|r| r.1), block) {
                    let solver = self.solver_block(block, scope);
                    self.solver = Some((solver, block.header_span()));
                }
            }
            "ellipse" | "circle" => {
                if let Some(obstacle) = self.obstacle_block(block, scope) {
                    if self.obstacles.len() == MAX_OBSTACLES {
                        self.report(diag::too_many_obstacles(block.header_span(), MAX_OBSTACLES));
                        return Err(Stop::Scenario);
                    }
                    self.obstacles.push(obstacle);
                    self.obstacle_headers.push(block.header_span());
                }
            }
            kind => {
                let diagnostic = if kind == "scenario" {
                    diag::misplaced_block(block.header_span(), kind, "a scenario")
                } else {
                    diag::unknown_block(block.kind.span, kind, "a scenario", BLOCK_KINDS)
                };
                self.report(diagnostic);
            }
        }
        Ok(())
    }

    /// Whether this is the first block of its kind; reports a second one.
    fn once(&mut self, kind: &str, first: Option<Span>, block: &Block) -> bool {
        match first {
            Some(first) => {
                self.report(diag::duplicate_block(block.header_span(), first, kind));
                false
            }
            None => true,
        }
    }

    /// Reads a block's properties and applies `--set block.property`.
    fn properties<'b>(
        &mut self,
        block: &'b Block,
        path: Option<&str>,
        context: String,
        known: &'static [&'static str],
        scope: &Scope,
    ) -> Properties<'b> {
        let mut report = |d| self.diagnostics.push(d);
        let mut properties = Properties::read(block, context, known, scope, &mut report);
        if let Some(path) = path {
            for inapplicable in self.options.inapplicable(path, known) {
                self.diagnostics.push(diag::override_not_applicable(
                    block.header_span(),
                    inapplicable,
                    properties.context(),
                ));
            }
            for name in known {
                if let Some(value) = self.options.property_override(&format!("{path}.{name}")) {
                    let span = properties.span_of(name);
                    properties.override_value(name, value, span);
                }
            }
        }
        properties
    }

    fn robot_block(&mut self, block: &Block, scope: &Scope) -> Option<(Robot, RobotSpans)> {
        let kind = self.block_kind(block, "robot", ROBOT_KINDS)?;
        let is_arm = kind == "rp_arm";
        let known = if is_arm {
            RP_ARM_PROPERTIES
        } else {
            POINT_MASS_PROPERTIES
        };
        let props = self.properties(
            block,
            Some("robot"),
            format!("`robot {kind}`"),
            known,
            scope,
        );
        let mut report = |d| self.diagnostics.push(d);
        let start = props.required_pair("start", Range::Any, "(0, 0)", &mut report);
        let speed = props.number_or("speed", Range::Positive, 1.0, &mut report);
        let start_span = props.span_of("start");
        if is_arm {
            let link = props.required_number("link", Range::Positive, "5", &mut report);
            let max_extension = props.number("max_extension", Range::Positive, &mut report);
            let spans = RobotSpans {
                start: start_span,
                link: props.span_of("link"),
                max_extension: props.span_of("max_extension"),
            };
            let arm = RpArm {
                link: link.ok()?,
                start: vec2(start.ok()?),
                speed: speed.ok()?,
                max_extension: max_extension.ok()?,
            };
            Some((Robot::RpArm(arm), spans))
        } else {
            let radius = props.number_or("radius", Range::NonNegative, 0.0, &mut report);
            let spans = RobotSpans {
                start: start_span,
                link: start_span,
                max_extension: start_span,
            };
            let point_mass = PointMass {
                start: vec2(start.ok()?),
                speed: speed.ok()?,
                radius: radius.ok()?,
            };
            Some((Robot::PointMass(point_mass), spans))
        }
    }

    /// The word after `robot` or `solver`, checked against `known`.
    fn block_kind<'b>(
        &mut self,
        block: &'b Block,
        name: &str,
        known: &[&'static str],
    ) -> Option<&'b str> {
        match &block.argument {
            Some(BlockArgument::Word(word)) if known.contains(&word.text.as_str()) => {
                Some(&word.text)
            }
            Some(BlockArgument::Word(word)) => {
                self.report(if name == "robot" {
                    diag::unknown_robot_kind(word.span, &word.text, known)
                } else {
                    diag::unknown_solver_method(word.span, &word.text, known)
                });
                None
            }
            Some(BlockArgument::Label(label)) => {
                self.report(diag::missing_block_kind(label.span, name, known));
                None
            }
            None => {
                self.report(diag::missing_block_kind(block.kind.span, name, known));
                None
            }
        }
    }

    /// Reports an argument on a block that takes none.
    fn no_argument(&mut self, block: &Block) {
        match &block.argument {
            Some(BlockArgument::Label(label)) => self.report(diag::unexpected_argument(
                label.span,
                &block.kind.text,
                "label",
            )),
            Some(BlockArgument::Word(word)) => self.report(diag::unexpected_argument(
                word.span,
                &block.kind.text,
                "kind",
            )),
            None => {}
        }
    }

    fn target_block(&mut self, block: &Block, scope: &Scope) -> Option<(Target, Span)> {
        self.no_argument(block);
        let props = self.properties(
            block,
            Some("target"),
            "`target`".to_owned(),
            TARGET_PROPERTIES,
            scope,
        );
        let mut report = |d| self.diagnostics.push(d);
        let center = props.required_pair("center", Range::Any, "(0, 0)", &mut report);
        let radius = props.number_or("radius", Range::Positive, 0.1, &mut report);
        let target = Target {
            center: vec2(center.ok()?),
            radius: radius.ok()?,
        };
        Some((target, props.span_of("center")))
    }

    fn workspace_block(&mut self, block: &Block, scope: &Scope) -> Option<Workspace> {
        self.no_argument(block);
        let props = self.properties(
            block,
            Some("workspace"),
            "`workspace`".to_owned(),
            WORKSPACE_PROPERTIES,
            scope,
        );
        let mut report = |d| self.diagnostics.push(d);
        let min = props.required_pair("min", Range::Any, "(0, 0)", &mut report);
        let max = props.required_pair("max", Range::Any, "(10, 10)", &mut report);
        let (min, max) = (vec2(min.ok()?), vec2(max.ok()?));
        let span = Span::new(
            props.span_of("min").start,
            props.span_of("max").end.max(props.span_of("min").end),
        );
        for (axis, lo, hi) in [("x", min.x, max.x), ("y", min.y, max.y)] {
            if lo >= hi {
                self.report(diag::empty_workspace(span, axis));
                return None;
            }
        }
        Some(Workspace {
            min,
            max,
            explicit: true,
        })
    }

    fn solver_block(&mut self, block: &Block, scope: &Scope) -> Option<SolverSettings> {
        let method = self.block_kind(block, "solver", SOLVER_METHODS)?;
        self.solver_settings(block, method, format!("`solver {method}`"), scope)
    }

    /// The settings of a `solver METHOD` block; `context` names it in messages.
    fn solver_settings(
        &mut self,
        block: &Block,
        method: &str,
        context: String,
        scope: &Scope,
    ) -> Option<SolverSettings> {
        let known = if method == "rk4" {
            RK4_PROPERTIES
        } else {
            DOPRI5_PROPERTIES
        };
        let props = self.properties(block, Some("solver"), context, known, scope);
        let mut report = |d| self.diagnostics.push(d);
        let defaults = SolverSettings::default();
        let t_max = props.number_or("t_max", Range::Positive, defaults.t_max(), &mut report);
        let tolerance = props.number_or(
            "tolerance",
            Range::Positive,
            defaults.tolerance(),
            &mut report,
        );
        if method == "rk4" {
            let dt = props.number_or("dt", Range::Positive, 0.01, &mut report);
            Some(SolverSettings::Rk4 {
                dt: dt.ok()?,
                t_max: t_max.ok()?,
                tolerance: tolerance.ok()?,
            })
        } else {
            let rtol = props.number_or(
                "rtol",
                Range::Positive,
                SolverSettings::DEFAULT_RTOL,
                &mut report,
            );
            let atol = props.number_or(
                "atol",
                Range::Positive,
                SolverSettings::DEFAULT_ATOL,
                &mut report,
            );
            Some(SolverSettings::Dopri5 {
                rtol: rtol.ok()?,
                atol: atol.ok()?,
                t_max: t_max.ok()?,
                tolerance: tolerance.ok()?,
            })
        }
    }

    fn obstacle_block(&mut self, block: &Block, scope: &Scope) -> Option<Obstacle> {
        let is_circle = block.kind.text == "circle";
        let label = match &block.argument {
            Some(BlockArgument::Label(label)) => Some(label.text.clone()),
            Some(BlockArgument::Word(word)) => {
                self.report(
                    diag::unexpected_argument(word.span, &block.kind.text, "kind").with_help(
                        format!(
                            "write a label in double quotes: `{} \"{}\" {{ … }}`",
                            block.kind.text, word.text
                        ),
                    ),
                );
                None
            }
            None => None,
        };
        let (known, context) = if is_circle {
            (CIRCLE_PROPERTIES, "`circle`")
        } else {
            (ELLIPSE_PROPERTIES, "`ellipse`")
        };
        let props = self.properties(block, None, context.to_owned(), known, scope);
        let mut report = |d| self.diagnostics.push(d);
        let center = props.required_pair("center", Range::Any, "(0, 0)", &mut report);
        let d_max = props.number("d_max", Range::Positive, &mut report);
        let (semi_axes, angle) = if is_circle {
            let radius = props.required_number("radius", Range::ObstacleSize, "1", &mut report);
            (radius.map(|r| (r, r)), Ok(0.0))
        } else {
            let axes = props.required_pair("axes", Range::ObstacleSize, "(2, 1)", &mut report);
            (axes, props.number_or("angle", Range::Any, 0.0, &mut report))
        };
        Some(Obstacle {
            label,
            shape: if is_circle {
                ObstacleShape::Circle
            } else {
                ObstacleShape::Ellipse
            },
            center: vec2(center.ok()?),
            semi_axes: vec2(semi_axes.ok()?),
            angle: angle.ok()?,
            d_max: d_max.ok()?,
            span: block.span,
        })
    }

    fn finish(mut self, decl: &ast::ScenarioDecl, completed: bool) -> Option<Lowered> {
        let header = Span::new(decl.span.start, decl.name.span.end);
        let name = decl.name.text.as_str();
        if completed {
            if self.robot.is_none() {
                self.report(diag::missing_robot(header, name));
            }
            if self.target.is_none() {
                self.report(diag::missing_target(header, name));
            }
            if self.d_max.is_none() {
                // `--set d_max=…` may stand in for a missing `d_max`.
                match self.options.property_override("d_max") {
                    Some(value) => {
                        let d_max = self.checked_d_max(Ok(value), header);
                        self.d_max = Some((d_max, header));
                    }
                    None => self.report(diag::missing_d_max(header, name)),
                }
            }
            if self.solver.is_none() {
                let solver = self.default_solver(header);
                self.solver = Some((solver, header));
            }
        }
        if self.diagnostics[self.errors_before..]
            .iter()
            .any(Diagnostic::is_error)
        {
            return None;
        }
        let (robot, robot_spans) = self.robot?.0?;
        let (target, target_span) = self.target?.0?;
        let d_max = self.d_max?.0?;
        let workspace = match self.workspace {
            Some((workspace, span)) => Some((workspace?, span)),
            None => None,
        };
        let solver = self.solver?.0?;
        Some(Lowered {
            robot,
            robot_spans,
            target,
            target_span,
            d_max,
            obstacles: self.obstacles,
            obstacle_headers: self.obstacle_headers,
            workspace,
            solver,
        })
    }

    /// A scenario without a `solver` block gets `solver rk4 {}` with its
    /// defaults, read as if written at the scenario's header (`header`), so
    /// that `--set solver.…` is checked exactly as for a written block.
    fn default_solver(&mut self, header: Span) -> Option<SolverSettings> {
        let unwritten = Block {
            kind: Ident {
                text: "solver".to_owned(),
                span: header,
            },
            argument: None,
            body: Body {
                items: Vec::new(),
                open: header,
            },
            span: header,
        };
        let context = "the default `solver rk4`";
        self.solver_settings(&unwritten, "rk4", context.to_owned(), &Scope::default())
    }
}

fn vec2((x, y): (f64, f64)) -> Vec2 {
    Vec2::new(x, y)
}

fn item_span(item: &Item) -> Span {
    match item {
        Item::Let(l) => l.span,
        Item::For(f) => f.span,
        Item::Sweep(s) => s.span,
        Item::Property(p) => p.span,
        Item::Block(b) => b.header_span(),
    }
}

/// Evaluates the file-level `let`s in order (with `--set` overrides).
pub fn file_scope(
    file: &ast::File,
    options: &CompileOptions,
    diagnostics: &mut Vec<Diagnostic>,
) -> Scope {
    let mut scope = Scope::default();
    for item in &file.items {
        let ast::TopItem::Let(binding) = item else {
            continue;
        };
        if let Some(value) = options.let_override(&binding.name.text) {
            scope.bind(&binding.name.text, value);
            continue;
        }
        eval::bind_let(binding, &mut scope, &mut |d| diagnostics.push(d));
    }
    scope
}

/// Reports scenarios that share a name.
pub fn duplicate_names(file: &ast::File, diagnostics: &mut Vec<Diagnostic>) {
    let mut seen: HashMap<&str, Span> = HashMap::new();
    for item in &file.items {
        let ast::TopItem::Scenario(decl) = item else {
            continue;
        };
        if decl.name.text.is_empty() {
            diagnostics.push(diag::empty_scenario_name(decl.name.span));
        }
        if let Some(first) = seen.get(decl.name.text.as_str()) {
            diagnostics.push(diag::duplicate_scenario(
                decl.name.span,
                *first,
                &decl.name.text,
            ));
        } else {
            seen.insert(&decl.name.text, decl.name.span);
        }
    }
}
