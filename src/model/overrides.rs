//! Compile-time overrides, `navsim … --set NAME=VALUE`.
//!
//! `NAME` is a file-level `let`, a swept name (which pins the sweep to the
//! one value), or a scenario property: `d_max`, or `block.property` for the
//! scenario's `robot`, `target`, `workspace` and `solver` (`solver.dt`,
//! `robot.speed`, …; the schema lists them). `VALUE` is an expression of
//! the language evaluated without names other than constants (`30deg`,
//! `(1, 2)`, `1e-3`). An override replaces what the file writes, or supplies
//! it when the file leaves it to its default, in every scenario of a file.
//! In a fleet `robot.speed` and `target.radius` apply to every robot;
//! `robot.LABEL.speed` and `robot.LABEL.target.radius` to the robot labelled
//! `LABEL` only (`robot."my robot".speed` for a label with a space or a
//! dot), over the form for every robot.
//!
//! Every diagnostic about an override points into the overrides' own text
//! (the `--set` arguments joined by spaces, source name `--set`), with a
//! note into the file where the file is involved.

use std::sync::Arc;

use super::diagnostics::{self as diag, Diagnostic, Diagnostics, OwnSource};
use super::eval::{self, Scope, Value};
use super::law_spec::{parse_law, LAW_SOURCE_NAME};
use super::properties;
use super::schema;
use super::{Law, Span};
use crate::syntax::{self, ast};

/// One `NAME=VALUE`.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    pub name: String,
    pub value: Value,
    /// For `robot.LABEL.…`: the label and the path every robot shares.
    robot: Option<RobotPath>,
    /// The value as written, for the unit checks.
    expr: ast::Expr,
    /// Where `NAME` and `VALUE` stand in [`CompileOptions::overrides_text`];
    /// `expr`'s spans are relative to `value_span.start`.
    name_span: Span,
    value_span: Span,
}

impl Override {
    /// `NAME=VALUE` in the overrides' text.
    fn span(&self) -> Span {
        Span::new(self.name_span.start, self.value_span.end)
    }
}

/// `robot.LABEL.property` split: one robot's label and the path every
/// robot shares (`robot.property`, `target.property`).
#[derive(Debug, Clone, PartialEq)]
struct RobotPath {
    label: String,
    /// Where the label stands in the overrides' text.
    label_span: Span,
    shared: String,
}

impl RobotPath {
    /// The robot `name` addresses, when it addresses one by label; `start`
    /// is where `name` stands in the overrides' text.
    fn parse(name: &str, start: usize) -> Option<Self> {
        let rest = name.strip_prefix("robot.")?;
        let (label, tail, quotes) = match rest.strip_prefix('"') {
            Some(quoted) => {
                let end = quoted.find('"')?;
                (&quoted[..end], quoted[end + 1..].strip_prefix('.')?, 1)
            }
            None => {
                let (label, tail) = rest.split_once('.')?;
                (label, tail, 0)
            }
        };
        if label.is_empty() || tail.is_empty() {
            return None;
        }
        let shared = match tail.strip_prefix("target.") {
            Some(property) => format!("target.{property}"),
            None => format!("robot.{tail}"),
        };
        let label_start = start + "robot.".len() + quotes;
        Some(RobotPath {
            label: label.to_owned(),
            label_span: Span::new(label_start, label_start + label.len()),
            shared,
        })
    }
}

/// The path `--set NAME` reaches in the schema: `NAME` itself, or the
/// shared path of a `robot.LABEL.…`.
fn schema_path(name: &str) -> String {
    RobotPath::parse(name, 0).map_or_else(|| name.to_owned(), |path| path.shared)
}

/// What `compile_with` may change about a file; the default changes nothing.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CompileOptions {
    overrides: Vec<Override>,
    /// The overrides as one line of text (`d_max=2 solver.dt=1e-3`), the
    /// source their diagnostics point into.
    overrides_text: Arc<str>,
    /// `--law SPEC`: the law every scenario runs instead of its own.
    law: Option<LawChoice>,
}

/// A `--law` and its text, the source its diagnostics point into.
#[derive(Debug, Clone, PartialEq)]
struct LawChoice {
    law: Law,
    text: Arc<str>,
}

/// The name diagnostics about overrides give their source.
pub const OVERRIDES_SOURCE_NAME: &str = "--set";

impl CompileOptions {
    /// Parses `NAME=VALUE` strings, as given to `--set`. Errors (no `=`, a
    /// value that does not parse or evaluate) come as diagnostics whose
    /// source is the overrides joined by spaces, named `--set`.
    pub fn with_overrides<S: AsRef<str>>(sets: &[S]) -> Result<Self, Diagnostics> {
        let text: Arc<str> =
            Arc::from(sets.iter().map(AsRef::as_ref).collect::<Vec<_>>().join(" "));
        let mut overrides = Vec::new();
        let mut problems = Vec::new();
        let mut offset = 0;
        for set in sets {
            let set = set.as_ref();
            match parse_one(set, offset) {
                Ok(o) => overrides.push(o),
                Err(d) => problems.push(d),
            }
            offset += set.len() + 1;
        }
        let options = CompileOptions {
            overrides,
            overrides_text: text,
            law: None,
        };
        if !problems.is_empty() {
            return Err(options.diagnostics(problems));
        }
        Ok(options)
    }

    pub fn overrides(&self) -> &[Override] {
        &self.overrides
    }

    /// These options with `spec` (a `law` block without its keyword, as
    /// given to `--law`) replacing the law of every scenario. A spec that
    /// is not a law comes back as diagnostics in its own text (source
    /// `--law`, see [`parse_law`]); a `--set law.…`, which would change
    /// the law `spec` replaces, as a diagnostic in the `--set` text.
    pub fn with_law(self, spec: &str) -> Result<Self, Diagnostics> {
        let law = parse_law(spec)?;
        let shadowed: Vec<Diagnostic> = self
            .overrides
            .iter()
            .filter(|o| o.name.starts_with("law."))
            .map(|o| diag::law_override_beside_law(o.span(), &o.name))
            .collect();
        if !shadowed.is_empty() {
            return Err(self.diagnostics(shadowed));
        }
        let text = Arc::from(spec);
        Ok(CompileOptions {
            law: Some(LawChoice { law, text }),
            ..self
        })
    }

    /// The `--law` law and the span of its whole text, if one was given.
    pub(super) fn law(&self) -> Option<(Law, Span)> {
        self.law
            .as_ref()
            .map(|choice| (choice.law, Span::new(0, choice.text.len())))
    }

    /// `items`, pointing into the `--law` text, as one set.
    pub(super) fn law_diagnostics(&self, items: Vec<Diagnostic>) -> Diagnostics {
        let text = self
            .law
            .as_ref()
            .map_or_else(|| Arc::from(""), |c| c.text.clone());
        Diagnostics::new(LAW_SOURCE_NAME, text, items)
    }

    /// `items`, pointing into the overrides' text, as one set.
    pub(super) fn diagnostics(&self, items: Vec<Diagnostic>) -> Diagnostics {
        Diagnostics::new(OVERRIDES_SOURCE_NAME, self.overrides_text.clone(), items)
    }

    fn find(&self, name: &str) -> Option<&Override> {
        self.overrides
            .iter()
            .rev()
            .find(|o| o.robot.is_none() && o.name == name)
    }

    pub(super) fn property_override(&self, path: &str) -> Option<Value> {
        self.find(path).map(|o| o.value.clone())
    }

    /// The override of `path` (`robot.speed`, `target.radius`) for the robot
    /// labelled `label` alone, and how it is written.
    pub(super) fn robot_override(&self, label: &str, path: &str) -> Option<(String, Value)> {
        self.overrides
            .iter()
            .rev()
            .find(|o| {
                o.robot
                    .as_ref()
                    .is_some_and(|r| r.label == label && r.shared == path)
            })
            .map(|o| (o.name.clone(), o.value.clone()))
    }

    pub(super) fn let_override(&self, name: &str) -> Option<Value> {
        self.property_override(name)
    }

    /// The number a swept name is pinned to (checked a number by
    /// [`CompileOptions::check`]).
    pub(super) fn sweep_override(&self, name: &str) -> Option<f64> {
        match self.find(name)?.value {
            Value::Number(x) => Some(x),
            _ => None,
        }
    }

    /// Where the override of `name` stands in the overrides' text.
    pub(super) fn span_of(&self, name: &str) -> Option<Span> {
        self.find(name).map(Override::span)
    }

    /// The overrides for `block`'s kind that `block` lacks, with the span
    /// of each `NAME=VALUE`.
    pub(super) fn inapplicable<'a>(
        &'a self,
        block: &'a schema::Block,
    ) -> impl Iterator<Item = (&'a str, Span)> + 'a {
        self.overrides.iter().filter_map(move |o| {
            let (prefix, property) = o.name.split_once('.').filter(|_| o.robot.is_none())?;
            (prefix == block.kind && block.property(property).is_none())
                .then_some((o.name.as_str(), o.span()))
        })
    }

    /// Checks every override against `file` and the schema: its name must
    /// be a file-level `let`, a swept name or a property path, and a
    /// property's value must have the property's type, range and unit.
    pub(super) fn check(&self, file: &ast::File) -> Result<(), Diagnostics> {
        if self.overrides.is_empty() {
            return Ok(());
        }
        let lets = file_lets(file);
        let swept = swept_names(file);
        let labels = robot_labels(file);
        let mut candidates: Vec<String> = lets.clone();
        candidates.extend(swept.iter().cloned());
        candidates.extend(schema::override_paths());
        let mut problems = Vec::new();
        for o in &self.overrides {
            if let Some(robot) = &o.robot {
                problems.extend(robot_problems(o, robot, &labels, &candidates));
                continue;
            }
            let targets = schema::overridden(&o.name);
            if targets.is_empty() {
                if lets.contains(&o.name) {
                    continue;
                }
                if swept.contains(&o.name) {
                    if !matches!(o.value, Value::Number(_)) {
                        problems.push(diag::swept_override_is_not_a_number(
                            o.value_span,
                            &o.name,
                            o.value.type_name(),
                        ));
                    }
                    continue;
                }
                problems.push(diag::unknown_override(o.name_span, &o.name, &candidates));
                continue;
            }
            problems.extend(value_problems(o, &targets));
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(self.diagnostics(problems))
        }
    }
}

/// What is wrong with `o`'s value for the properties it reaches (the
/// variants that share a name share its type, range and unit; the first
/// finding of each is enough).
fn value_problems(
    o: &Override,
    targets: &[(&schema::Block, &'static schema::Property)],
) -> Vec<Diagnostic> {
    let mut found: Vec<Diagnostic> = Vec::new();
    for (_, spec) in targets {
        let units = properties::check_units(spec, &o.expr, &o.value, o.value_span.start);
        let mut problems: Vec<Diagnostic> = units;
        if let Err(d) = properties::check_value(spec, &o.value, o.value_span) {
            problems.push(d);
        }
        for d in problems {
            if !found.iter().any(|f| f.code == d.code) {
                found.push(d);
            }
        }
    }
    found
}

/// What is wrong with `o`, which addresses one robot of a fleet: a label no
/// robot of the file has, a path a fleet's robot (a point mass) lacks, or
/// its value.
fn robot_problems(
    o: &Override,
    robot: &RobotPath,
    labels: &[String],
    candidates: &[String],
) -> Vec<Diagnostic> {
    if !labels.contains(&robot.label) {
        return vec![diag::unknown_robot_label(
            robot.label_span,
            &robot.label,
            labels,
        )];
    }
    let mut targets = schema::overridden(&robot.shared);
    targets.retain(|(block, _)| block.argument != schema::Argument::Variant("rp_arm"));
    if targets.is_empty() {
        return vec![diag::unknown_override(o.name_span, &o.name, candidates)];
    }
    value_problems(o, &targets)
}

/// The labels of the fleets' robots, in every scenario of `file`.
fn robot_labels(file: &ast::File) -> Vec<String> {
    fn walk(body: &ast::Body, labels: &mut Vec<String>) {
        for item in &body.items {
            match item {
                ast::Item::Block(block) if block.kind.text == "robot" => {
                    labels.extend(block.label.as_ref().map(|l| l.text.clone()));
                }
                ast::Item::For(for_loop) => walk(&for_loop.body, labels),
                _ => {}
            }
        }
    }
    let mut labels = Vec::new();
    for item in &file.items {
        if let ast::TopItem::Scenario(decl) = item {
            walk(&decl.body, &mut labels);
        }
    }
    labels
}

/// The names of the file-level `let`s.
fn file_lets(file: &ast::File) -> Vec<String> {
    file.items
        .iter()
        .filter_map(|item| match item {
            ast::TopItem::Let(binding) => Some(binding.name.text.clone()),
            ast::TopItem::Scenario(_) => None,
        })
        .collect()
}

/// The names swept at the top of some scenario.
fn swept_names(file: &ast::File) -> Vec<String> {
    file.items
        .iter()
        .filter_map(|item| match item {
            ast::TopItem::Scenario(decl) => Some(decl),
            ast::TopItem::Let(_) => None,
        })
        .flat_map(|decl| decl.body.items.iter())
        .filter_map(|item| match item {
            ast::Item::Sweep(sweep) => Some(sweep.name.text.clone()),
            _ => None,
        })
        .collect()
}

/// Gives the notes of override diagnostics found while lowering the file
/// `name` (text `text`) that file as their source.
pub(super) fn notes_in_file(items: &mut [Diagnostic], name: &str, text: &Arc<str>) {
    let source = OwnSource::new(name, text.clone());
    for d in items {
        d.note = d
            .note
            .take()
            .map(|note| Box::new(note.in_source(source.clone())));
    }
}

fn parse_one(set: &str, offset: usize) -> Result<Override, Diagnostic> {
    let Some(equals) = set.find('=') else {
        return Err(diag::malformed_override(Span::new(
            offset,
            offset + set.len(),
        )));
    };
    let (written_name, value_text) = (&set[..equals], &set[equals + 1..]);
    let name = written_name.trim();
    let name_start = offset + (written_name.len() - written_name.trim_start().len());
    let value_offset = offset + equals + 1;
    let value_span = Span::new(value_offset, value_offset + value_text.len());
    let name_span = Span::new(name_start, name_start + name.len());
    // Every label of the syntax error (the fault, "opened here", a hint's
    // place) is moved from the value text to its place on the command line.
    let expr = syntax::parse_expression(value_text)
        .map_err(|e| shift(super::syntax_diagnostic(&e, e.span), value_offset))?;
    let value = match &expr.kind {
        ast::ExprKind::Text(word) => {
            word_override((name, &schema_path(name)), name_span, word, value_span)?
        }
        _ => eval::evaluate(&expr, &Scope::default()).map_err(|d| shift(d, value_offset))?,
    };
    if !value.is_finite() {
        return Err(diag::non_finite(value_span, value.non_finite_component()));
    }
    Ok(Override {
        robot: RobotPath::parse(name, name_start),
        name: name.to_owned(),
        value,
        expr,
        name_span,
        value_span,
    })
}

/// A word given to `--set NAME`: one of the choices of the property `NAME`
/// reaches through its schema path `path` (`law.turn="gradient"`).
fn word_override(
    (name, path): (&str, &str),
    name_span: Span,
    word: &str,
    span: Span,
) -> Result<Value, Diagnostic> {
    let targets = schema::overridden(path);
    let Some((_, first)) = targets.first() else {
        return Err(diag::unknown_override(
            name_span,
            name,
            &schema::override_paths(),
        ));
    };
    let spec = targets
        .iter()
        .map(|(_, spec)| *spec)
        .find(|spec| matches!(spec.value_type, schema::ValueType::Choice(_)))
        .unwrap_or(first);
    properties::choice(spec, word, span)
}

fn shift_span(span: Span, offset: usize) -> Span {
    Span::new(span.start + offset, span.end + offset)
}

/// Moves a diagnostic about the value text to its place in the whole line.
fn shift(mut d: Diagnostic, offset: usize) -> Diagnostic {
    for (span, _) in &mut d.labels {
        *span = shift_span(*span, offset);
    }
    d
}
