//! Lowering: syntax tree → typed scenarios.
//!
//! This file is the walk: it goes through each scenario's body in order
//! with a [`Scope`], evaluating `let`s, unrolling `for` loops and binding
//! the values of one sweep instance, reads every block's properties
//! against the schema (`schema.rs`) with the `--set` overrides applied, and
//! hands them to the block's builder, one file per block kind beside this
//! one. Geometry is checked afterwards, in `validate.rs`, on scenarios that
//! lowered without error.

mod law;
mod obstacle;
mod robot;
mod solver;
mod target;
mod wall;
mod workspace;

use std::collections::HashMap;

use super::diagnostics::{self as diag, Diagnostic};
use super::eval::{self, Scope, Value};
use super::properties::{self, Properties};
use super::schema;
use super::{
    CompileOptions, FleetRobot, Law, Obstacle, Robot, SolverSettings, Span, SweepValue, Target,
    Vec2, Wall, Workspace, MAX_ROBOTS,
};
use crate::syntax::ast::{self, Block, BlockArgument, Body, Ident, Item};

/// The most obstacles one scenario may have after unrolling.
pub const MAX_OBSTACLES: usize = 1_000_000;
/// The most iterations one `for` loop may run.
pub const MAX_LOOP_ITERATIONS: usize = 1_000_000;
/// The most items unrolling may visit in one scenario, over all its loops.
pub const MAX_UNROLLED_ITEMS: usize = 4_000_000;

/// Where a builder reports what is wrong.
type Report<'r> = &'r mut dyn FnMut(Diagnostic);

/// Where the robot's and target's values came from, for geometry labels.
#[derive(Debug, Clone, Copy)]
pub(super) struct RobotSpans {
    pub start: Span,
    pub link: Span,
    pub max_extension: Span,
}

/// Where the law a scenario runs was chosen, for the labels of its
/// diagnostics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum LawOrigin {
    /// No `law` block: the paper's law.
    Default,
    /// The `law` block's header.
    Written(Span),
    /// `--law`, at this span of its text.
    CommandLine(Span),
}

/// A scenario that lowered without error, with the spans validation needs.
#[derive(Debug, Clone)]
pub(super) struct Lowered {
    /// Each `--set` property path applied, with the value it replaced
    /// (`None` where the file left it to its default): the sweep check
    /// compares these across instances.
    pub replaced: Vec<(String, Option<Value>)>,
    pub robot: Robot,
    pub robot_spans: RobotSpans,
    /// The `robot` block's header.
    pub robot_header: Span,
    pub target: Target,
    pub target_span: Span,
    pub d_max: f64,
    pub obstacles: Vec<Obstacle>,
    /// Each obstacle's block header (`ellipse "big"`), for labels that
    /// should not quote the whole block.
    pub obstacle_headers: Vec<Span>,
    pub walls: Vec<Wall>,
    /// Each wall's block header.
    pub wall_headers: Vec<Span>,
    pub workspace: Option<(Workspace, Span)>,
    pub solver: SolverSettings,
    /// The `solver` block (the scenario's header when it has none).
    pub solver_span: Span,
    pub law: Law,
    pub law_origin: LawOrigin,
    /// The robots of a fleet, with their spans; empty for one robot.
    pub fleet: Vec<LoweredRobot>,
}

/// A robot of a fleet with the spans its diagnostics point at.
#[derive(Debug, Clone)]
pub(super) struct LoweredRobot {
    pub robot: FleetRobot,
    /// `robot point_mass "a"`.
    pub header: Span,
    pub start_span: Span,
    /// The centre of its target (its `target` header when not written).
    pub target_span: Span,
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
    /// Problems of the overrides with this file, pointing into `--set`.
    override_problems: &'a mut Vec<Diagnostic>,
    replaced: Vec<(String, Option<Value>)>,
    errors_before: usize,
    d_max: Option<(Option<f64>, Span)>,
    robot: Option<(Option<(Robot, RobotSpans)>, Span)>,
    target: Option<(Option<(Target, Span)>, Span)>,
    workspace: Option<(Option<Workspace>, Span)>,
    solver: Option<(Option<SolverSettings>, Span)>,
    law: Option<(Option<Law>, Span)>,
    obstacles: Vec<Obstacle>,
    obstacle_headers: Vec<Span>,
    walls: Vec<Wall>,
    wall_headers: Vec<Span>,
    fleet: Vec<LoweredRobot>,
    /// Whether a labelled robot block was written, even one that failed:
    /// then the scenario is a fleet and has no single robot to miss.
    fleet_written: bool,
    /// The label of the fleet's robot being read, whose own `--set
    /// robot.LABEL.…` overrides apply to it and its target.
    robot_label: Option<String>,
    unrolled_items: usize,
    loop_depth: usize,
}

/// Lowers one scenario body in `scope` (the file's lets and this instance's
/// sweep values); `None` when something was reported (into `diagnostics`,
/// or into `override_problems` for a `--set` that does not fit the file).
pub(super) fn scenario(
    decl: &ast::ScenarioDecl,
    scope: &mut Scope,
    sweep_values: &[SweepValue],
    options: &CompileOptions,
    diagnostics: &mut Vec<Diagnostic>,
    override_problems: &mut Vec<Diagnostic>,
) -> Option<Lowered> {
    let override_problems_before = override_problems.len();
    let mut builder = Builder::new(options, diagnostics, override_problems);
    // A swept name is visible in the whole scenario, wherever its `sweep`
    // stands.
    for swept in sweep_values {
        scope.bind(&swept.name, Value::Number(swept.value));
    }
    let completed = builder.body(&decl.body, scope);
    let lowered = builder.finish(decl, completed.is_ok());
    lowered.filter(|_| override_problems.len() == override_problems_before)
}

/// The law of a `--law` text, read as a `law` block of that variant (with
/// no overrides and no names but the constants); `None` when something
/// was reported into `diagnostics`.
pub(super) fn standalone_law(
    spec: &ast::VariantSpec,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<Law> {
    let variant = &spec.variant;
    let end = Span::new(spec.span.end, spec.span.end);
    let block = Block {
        kind: Ident {
            text: "law".to_owned(),
            span: variant.span,
        },
        argument: Some(BlockArgument::Word(variant.clone())),
        label: None,
        body: spec.body.clone().unwrap_or(Body {
            items: Vec::new(),
            open: end,
        }),
        span: spec.span,
    };
    let options = CompileOptions::default();
    let mut override_problems = Vec::new();
    let mut builder = Builder::new(&options, diagnostics, &mut override_problems);
    builder.build(&block, &Scope::default(), law::law)
}

impl<'a> Builder<'a> {
    fn new(
        options: &'a CompileOptions,
        diagnostics: &'a mut Vec<Diagnostic>,
        override_problems: &'a mut Vec<Diagnostic>,
    ) -> Self {
        Builder {
            options,
            errors_before: diagnostics.len(),
            diagnostics,
            override_problems,
            replaced: Vec::new(),
            d_max: None,
            robot: None,
            target: None,
            workspace: None,
            solver: None,
            law: None,
            obstacles: Vec::new(),
            obstacle_headers: Vec::new(),
            walls: Vec::new(),
            wall_headers: Vec::new(),
            fleet: Vec::new(),
            fleet_written: false,
            robot_label: None,
            unrolled_items: 0,
            loop_depth: 0,
        }
    }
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
        let own = scenario_schema();
        let Some(spec) = own.property(name) else {
            self.report(unknown_scenario_property(property, &own.property_names()));
            return;
        };
        if let Some((_, first)) = self.d_max {
            self.report(diag::duplicate_property(property.span, first, name));
            return;
        }
        let mut report = |d| self.diagnostics.push(d);
        let written = properties::evaluate(&property.value, spec, scope, &mut report);
        let value = match self.options.property_override(name) {
            Some(value) => {
                self.replaced.push((own.override_path(name), written));
                Some(value)
            }
            None => written,
        };
        let d_max = value.and_then(|value| self.number_in_range(spec, value, property.value.span));
        self.d_max = Some((d_max, property.span));
    }

    /// `value` as a number of `spec`'s range; what is wrong is reported at
    /// `span`.
    fn number_in_range(
        &mut self,
        spec: &schema::Property,
        value: Value,
        span: Span,
    ) -> Option<f64> {
        match (properties::check_value(spec, &value, span), value) {
            (Ok(()), Value::Number(x)) => Some(x),
            (Err(d), _) => {
                self.report(d);
                None
            }
            (Ok(()), _) => None,
        }
    }

    fn block(&mut self, block: &Block, scope: &Scope) -> Result<(), Stop> {
        if let Some(label) = &block.label {
            if block.kind.text != "robot" {
                let kind = &block.kind.text;
                self.report(diag::unexpected_argument(label.span, kind, "label"));
                return Ok(());
            }
        }
        match block.kind.text.as_str() {
            "robot" if block.label.is_some() => self.fleet_robot(block, scope),
            "robot" => {
                if self.once("robot", self.robot.as_ref().map(|r| r.1), block) {
                    let robot = self.build(block, scope, |props, report| {
                        match props.schema().variant() {
                            Some("rp_arm") => robot::rp_arm(props, report),
                            _ => robot::point_mass(props, report),
                        }
                    });
                    self.robot = Some((robot, block.header_span()));
                }
            }
            "target" => {
                if self.once("target", self.target.as_ref().map(|r| r.1), block) {
                    let target = self.build(block, scope, target::target);
                    self.target = Some((target, block.header_span()));
                }
            }
            "workspace" => {
                if self.once("workspace", self.workspace.as_ref().map(|r| r.1), block) {
                    let workspace = self.build(block, scope, workspace::workspace);
                    self.workspace = Some((workspace, block.span));
                }
            }
            "solver" => {
                if self.once("solver", self.solver.as_ref().map(|r| r.1), block) {
                    let solver = self.build(block, scope, solver_settings);
                    self.solver = Some((solver, block.header_span()));
                }
            }
            "law" => {
                if self.once("law", self.law.as_ref().map(|r| r.1), block) {
                    let law = self.build(block, scope, law::law);
                    self.law = Some((law, block.header_span()));
                }
            }
            "ellipse" | "circle" => {
                let (label, span) = (label_of(block), block.span);
                let obstacle = self.build(block, scope, |props, report| {
                    obstacle::obstacle(props, label, span, report)
                });
                if let Some(obstacle) = obstacle {
                    self.make_room_for_obstacle(block)?;
                    self.obstacles.push(obstacle);
                    self.obstacle_headers.push(block.header_span());
                }
            }
            "segment" | "polyline" | "arc" => {
                let (label, span) = (label_of(block), block.span);
                let wall = self.build(block, scope, |props, report| {
                    wall::wall(props, label, span, report)
                });
                if let Some(wall) = wall {
                    self.make_room_for_obstacle(block)?;
                    self.walls.push(wall);
                    self.wall_headers.push(block.header_span());
                }
            }
            kind => {
                let diagnostic = if kind == schema::SCENARIO {
                    diag::misplaced_block(block.header_span(), kind, "a scenario")
                } else {
                    diag::unknown_block(
                        block.kind.span,
                        kind,
                        "a scenario",
                        &schema::scenario_block_kinds(),
                    )
                };
                self.report(diagnostic);
            }
        }
        Ok(())
    }

    /// `robot point_mass "a" { … target { … } }`: a robot of a fleet, its
    /// target read from the block inside it.
    fn fleet_robot(&mut self, block: &Block, scope: &Scope) {
        self.fleet_written = true;
        if let Some(BlockArgument::Word(word)) = &block.argument {
            if word.text == "rp_arm" {
                self.report(diag::rp_arm_in_fleet(block.header_span()));
                return;
            }
        }
        let (own, targets) = robot::split_targets(block);
        self.robot_label = block.label.as_ref().map(|label| label.text.clone());
        let targets: Vec<(Option<(Target, Span)>, Span)> = targets
            .iter()
            .map(|target| {
                let built = self.build(target, scope, target::target);
                (built, target.header_span())
            })
            .collect();
        let robot = self.build(&own, scope, robot::fleet_point_mass);
        self.robot_label = None;
        if let Some(second) = targets.get(1) {
            self.report(
                diag::duplicate_block(second.1, targets[0].1, "target")
                    .with_help("a robot of a fleet has exactly one `target` block"),
            );
            return;
        }
        let Some(label) = block.label.clone() else {
            return;
        };
        let Some(first) = targets.into_iter().next() else {
            self.report(diag::robot_without_target(block.header_span(), &label.text));
            return;
        };
        let (Some((robot, start_span)), (Some((target, target_span)), _)) = (robot, first) else {
            return;
        };
        self.fleet.push(LoweredRobot {
            robot: FleetRobot {
                label: label.text,
                robot,
                target,
                span: block.span,
            },
            header: block.header_span(),
            start_span,
            target_span,
        });
    }

    /// The fleet's own errors: labels, radii, mixing with the single-robot
    /// form, its size.
    fn check_fleet(&mut self) {
        let Some(first) = self.fleet.first().map(|r| r.header) else {
            return;
        };
        if let Some((_, unlabelled)) = self.robot {
            self.report(diag::unlabelled_robot_in_fleet(unlabelled, first));
        }
        if let Some((_, shared)) = self.target {
            self.report(diag::scenario_target_in_fleet(shared, first));
        }
        if let Some(extra) = self.fleet.get(MAX_ROBOTS) {
            self.report(diag::too_many_robots(extra.header, MAX_ROBOTS));
        }
        let mut problems = Vec::new();
        for (index, robot) in self.fleet.iter().enumerate() {
            let label = &robot.robot.label;
            if let Some(earlier) = self.fleet[..index].iter().find(|r| &r.robot.label == label) {
                problems.push(diag::duplicate_robot(robot.header, earlier.header, label));
            }
            if self.fleet.len() > 1 && robot.robot.robot.radius == 0.0 {
                problems.push(diag::fleet_robot_without_radius(robot.header, label));
            }
        }
        self.diagnostics.extend(problems);
    }

    /// Stops the scenario, reported at `block`, when it already has
    /// [`MAX_OBSTACLES`] obstacles (walls included).
    fn make_room_for_obstacle(&mut self, block: &Block) -> Result<(), Stop> {
        if self.obstacles.len() + self.walls.len() < MAX_OBSTACLES {
            return Ok(());
        }
        self.report(diag::too_many_obstacles(block.header_span(), MAX_OBSTACLES));
        Err(Stop::Scenario)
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

    /// The schema of `block`: its variant's for kinds that take one
    /// (reported when missing or unknown); reports an argument on a block
    /// that takes none.
    fn schema_of(&mut self, block: &Block) -> Option<&'static schema::Block> {
        let kind = block.kind.text.as_str();
        let variants = schema::variants(kind);
        if variants.is_empty() {
            let spec = schema::block(kind, None)?;
            self.check_argument(block, spec);
            return Some(spec);
        }
        match &block.argument {
            Some(BlockArgument::Word(word)) if variants.contains(&word.text.as_str()) => {
                schema::block(kind, Some(&word.text))
            }
            Some(BlockArgument::Word(word)) => {
                self.report(match kind {
                    "robot" => diag::unknown_robot_kind(word.span, &word.text, &variants),
                    "law" => diag::unknown_law(word.span, &word.text, &variants),
                    _ => diag::unknown_solver_method(word.span, &word.text, &variants),
                });
                None
            }
            Some(BlockArgument::Label(label)) => {
                self.report(diag::missing_block_kind(label.span, kind, &variants));
                None
            }
            None => {
                self.report(diag::missing_block_kind(block.kind.span, kind, &variants));
                None
            }
        }
    }

    /// Reports an argument the block's schema does not take.
    fn check_argument(&mut self, block: &Block, spec: &schema::Block) {
        let kind = &block.kind.text;
        match (&block.argument, spec.argument) {
            (Some(BlockArgument::Label(label)), schema::Argument::None) => {
                self.report(diag::unexpected_argument(label.span, kind, "label"));
            }
            (Some(BlockArgument::Word(word)), schema::Argument::None) => {
                self.report(diag::unexpected_argument(word.span, kind, "kind"));
            }
            (Some(BlockArgument::Word(word)), schema::Argument::Label) => self.report(
                diag::unexpected_argument(word.span, kind, "kind").with_help(format!(
                    "write a label in double quotes: `{kind} \"{}\" {{ … }}`",
                    word.text
                )),
            ),
            _ => {}
        }
    }

    /// Reads a block's properties against `spec` and applies its `--set`
    /// overrides; `context` names the block in messages.
    fn properties<'b>(
        &mut self,
        block: &'b Block,
        spec: &'static schema::Block,
        context: String,
        scope: &Scope,
    ) -> Properties<'b> {
        let mut report = |d| self.diagnostics.push(d);
        let mut properties = Properties::read(block, spec, context, scope, &mut report);
        if !spec.overridable {
            return properties;
        }
        for (path, span) in self.options.inapplicable(spec) {
            let note = diag::file_note(
                block.header_span(),
                &format!("{} is written here", properties.context()),
                "this block",
            );
            let problem = diag::override_not_applicable_to(span, path, properties.context());
            self.override_problems.push(diag::with_note(problem, note));
        }
        for property in spec.properties {
            let path = spec.override_path(property.name);
            if let Some((path, value)) = self.override_of(path) {
                let replaced = properties.override_value(property.name, value);
                self.replaced.push((path, replaced));
            }
        }
        properties
    }

    /// The `--set` of `path` for the block being read, and its name: the
    /// fleet robot's own (`robot.LABEL.speed`) before every robot's
    /// (`robot.speed`).
    fn override_of(&self, path: String) -> Option<(String, Value)> {
        let label = self.robot_label.as_deref();
        let own = label.and_then(|label| self.options.robot_override(label, &path));
        own.or_else(|| {
            let value = self.options.property_override(&path)?;
            Some((path, value))
        })
    }

    /// Reads `block` against its schema and builds it with `build`.
    fn build<T>(
        &mut self,
        block: &Block,
        scope: &Scope,
        build: impl FnOnce(&Properties, Report) -> Option<T>,
    ) -> Option<T> {
        let spec = self.schema_of(block)?;
        let props = self.properties(block, spec, spec.title(), scope);
        build(&props, &mut |d| self.diagnostics.push(d))
    }

    fn finish(mut self, decl: &ast::ScenarioDecl, completed: bool) -> Option<Lowered> {
        let header = Span::new(decl.span.start, decl.name.span.end);
        let name = decl.name.text.as_str();
        let law_written = self.law.is_some();
        self.check_fleet();
        if completed {
            let fleet = self.fleet_written;
            if self.robot.is_none() && !fleet {
                self.report(diag::missing_robot(header, name));
            }
            if self.target.is_none() && !fleet {
                self.report(diag::missing_target(header, name));
            }
            if self.d_max.is_none() {
                // `--set d_max=…` may stand in for a missing `d_max`.
                let own = scenario_schema();
                match self.options.property_override("d_max") {
                    Some(value) => {
                        self.replaced.push(("d_max".to_owned(), None));
                        let spec = own.property("d_max")?;
                        let d_max = self.number_in_range(spec, value, header);
                        self.d_max = Some((d_max, header));
                    }
                    None => self.report(diag::missing_d_max(header, name)),
                }
            }
            if self.solver.is_none() {
                let solver = self.default_block(header, "solver", "rk4", solver::rk4);
                self.solver = Some((solver, header));
            }
            // `--law` replaces the law, so its default is not read then.
            if self.law.is_none() && self.options.law().is_none() {
                let law = self.default_block(header, "law", "paper", law::law);
                self.law = Some((law, header));
            }
        }
        if self.diagnostics[self.errors_before..]
            .iter()
            .any(Diagnostic::is_error)
        {
            return None;
        }
        let ((robot, robot_spans), robot_header, (target, target_span)) = match self.fleet.first() {
            Some(first) => first_of_fleet(first),
            None => {
                let (robot, robot_header) = self.robot?;
                (robot?, robot_header, self.target?.0?)
            }
        };
        let d_max = self.d_max?.0?;
        let workspace = match self.workspace {
            Some((workspace, span)) => Some((workspace?, span)),
            None => None,
        };
        let (solver, solver_span) = self.solver?;
        let solver = solver?;
        let (law, law_origin) = match (self.options.law(), self.law) {
            (Some((law, span)), _) => (law, LawOrigin::CommandLine(span)),
            (None, Some((law, span))) if law_written => (law?, LawOrigin::Written(span)),
            (None, Some((law, _))) => (law?, LawOrigin::Default),
            (None, None) => return None,
        };
        Some(Lowered {
            replaced: self.replaced,
            robot,
            robot_spans,
            robot_header,
            target,
            target_span,
            d_max,
            obstacles: self.obstacles,
            obstacle_headers: self.obstacle_headers,
            walls: self.walls,
            wall_headers: self.wall_headers,
            workspace,
            solver,
            solver_span,
            law,
            law_origin,
            fleet: self.fleet,
        })
    }

    /// A scenario without a `solver` (or `law`) block gets `solver rk4 {}`
    /// (`law paper {}`) with its defaults, read as if written at the
    /// scenario's header (`header`), so that `--set solver.…` is checked
    /// exactly as for a written block.
    fn default_block<T>(
        &mut self,
        header: Span,
        kind: &str,
        variant: &str,
        build: fn(&Properties, Report) -> Option<T>,
    ) -> Option<T> {
        let unwritten = Block {
            kind: Ident {
                text: kind.to_owned(),
                span: header,
            },
            argument: None,
            label: None,
            body: Body {
                items: Vec::new(),
                open: header,
            },
            span: header,
        };
        let spec = schema::block(kind, Some(variant))?;
        let context = format!("the default `{kind} {variant}`");
        let props = self.properties(&unwritten, spec, context, &Scope::default());
        build(&props, &mut |d| self.diagnostics.push(d))
    }
}

/// What the single-robot fields of a fleet's scenario hold: its first robot.
fn first_of_fleet(first: &LoweredRobot) -> ((Robot, RobotSpans), Span, (Target, Span)) {
    let spans = RobotSpans {
        start: first.start_span,
        link: first.start_span,
        max_extension: first.start_span,
    };
    (
        (Robot::PointMass(first.robot.robot.clone()), spans),
        first.header,
        (first.robot.target.clone(), first.target_span),
    )
}

/// The scenario's own properties.
fn scenario_schema() -> &'static schema::Block {
    schema::block(schema::SCENARIO, None).unwrap_or(&schema::BLOCKS[0])
}

/// A property the scenario does not have; a block's name written as a
/// property (`robot = …`) gets a hint at the block.
fn unknown_scenario_property(property: &ast::Property, known: &[&str]) -> Diagnostic {
    let name = property.name.text.as_str();
    let kinds = schema::scenario_block_kinds();
    let mut candidates: Vec<&str> = known.to_vec();
    candidates.extend(&kinds);
    let diagnostic = diag::unknown_property(property.name.span, name, "a scenario", known);
    match diag::closest(name, candidates.iter().copied()) {
        Some(block) if kinds.contains(&block) => {
            diagnostic.with_help(format!("did you mean the block `{block} {{ … }}`?"))
        }
        _ => diagnostic,
    }
}

/// A `solver` block's settings, built by its method's builder.
fn solver_settings(props: &Properties, report: Report) -> Option<SolverSettings> {
    match props.schema().variant() {
        Some("dopri5") => solver::dopri5(props, report),
        _ => solver::rk4(props, report),
    }
}

/// An obstacle's label, `ellipse "big"`, when it has one.
fn label_of(block: &Block) -> Option<String> {
    match &block.argument {
        Some(BlockArgument::Label(label)) => Some(label.text.clone()),
        _ => None,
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
pub(super) fn file_scope(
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
pub(super) fn duplicate_names(file: &ast::File, diagnostics: &mut Vec<Diagnostic>) {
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
