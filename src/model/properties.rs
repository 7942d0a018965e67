//! Reading the properties of one leaf block (`target`, `ellipse`, …)
//! against its [`schema::Block`]: unknown and repeated names, types, units,
//! finiteness, ranges and defaults, each reported at the text it concerns.

use super::diagnostics::{self as diag, Diagnostic};
use super::eval::{self, Scope, Value};
use super::motion::{self, Motion, TimeValue};
use super::schema::{self, DefaultValue, Unit, ValueType};
use super::Span;
use crate::syntax::ast::{AngleUnit, Block, Expr, ExprKind, Item};

/// A property as written: its value (absent when evaluating it failed and
/// was reported), the span of the value and of the whole `name = value`.
#[derive(Debug, Clone)]
pub(super) struct Written {
    pub value: Option<Value>,
    /// How the value follows the time `t`, for the properties that may move
    /// (`value` is then its value at `t = 0`).
    pub motion: Option<TimeValue>,
    pub value_span: Span,
    pub span: Span,
}

/// The properties of one block, read and checked against its schema.
pub(super) struct Properties<'b> {
    block: &'b Block,
    schema: &'static schema::Block,
    context: String,
    written: Vec<Option<Written>>,
    /// Known names that an unknown one was reported as a likely typo of:
    /// their absence is not reported a second time.
    suggested: Vec<&'static str>,
}

impl<'b> Properties<'b> {
    /// Reads `block`'s properties; `context` names the block in messages
    /// ("`target`"). Anything that is not a property of `schema` is reported.
    pub(super) fn read(
        block: &'b Block,
        schema: &'static schema::Block,
        context: String,
        scope: &Scope,
        report: &mut dyn FnMut(Diagnostic),
    ) -> Self {
        let known = schema.property_names();
        let mut written: Vec<Option<Written>> = vec![None; known.len()];
        let mut suggested: Vec<&'static str> = Vec::new();
        for item in &block.body.items {
            let property = match item {
                Item::Property(property) => property,
                Item::Block(inner) => {
                    report(diag::misplaced_block(
                        inner.header_span(),
                        &inner.kind.text,
                        &context,
                    ));
                    continue;
                }
                Item::Let(l) => {
                    report(diag::misplaced_item(l.span, "a `let`", &context));
                    continue;
                }
                Item::For(f) => {
                    report(diag::misplaced_item(f.span, "a `for` loop", &context));
                    continue;
                }
                Item::Sweep(s) => {
                    report(diag::misplaced_item(s.span, "a `sweep`", &context));
                    continue;
                }
            };
            let name = property.name.text.as_str();
            let Some(index) = known.iter().position(|k| *k == name) else {
                suggested.extend(diag::closest(name, known.iter().copied()));
                report(diag::unknown_property(
                    property.name.span,
                    name,
                    &context,
                    &known,
                ));
                continue;
            };
            if let Some(first) = &written[index] {
                report(diag::duplicate_property(property.span, first.span, name));
                continue;
            }
            let spec = &schema.properties[index];
            let (value, motion) = match motion::may_move(schema.kind, name)
                && motion::mentions_time(&property.value, scope)
            {
                true => evaluate_moving(&property.value, spec, scope, report).unzip(),
                false => (evaluate(&property.value, spec, scope, report), None),
            };
            written[index] = Some(Written {
                value,
                motion,
                value_span: property.value.span,
                span: property.span,
            });
        }
        Properties {
            block,
            schema,
            context,
            written,
            suggested,
        }
    }

    /// How messages name the block ("`target`").
    pub(super) fn context(&self) -> &str {
        &self.context
    }

    pub(super) fn schema(&self) -> &'static schema::Block {
        self.schema
    }

    fn index(&self, name: &str) -> usize {
        self.schema
            .properties
            .iter()
            .position(|p| p.name == name)
            .unwrap_or_else(|| panic!("`{name}` is not a property of {}", self.context))
    }

    /// The property as written, if it was.
    pub(super) fn written(&self, name: &str) -> Option<&Written> {
        self.written[self.index(name)].as_ref()
    }

    /// Replaces (or supplies) a property's value, for `--set` overrides
    /// (checked against the schema already); returns the value it replaced.
    pub(super) fn override_value(&mut self, name: &str, value: Value) -> Option<Value> {
        let index = self.index(name);
        let header = self.block.header_span();
        let (replaced, value_span, span) = match &self.written[index] {
            Some(w) => (w.value.clone(), w.value_span, w.span),
            None => (None, header, header),
        };
        self.written[index] = Some(Written {
            value: Some(value),
            motion: None,
            value_span,
            span,
        });
        replaced
    }

    /// The motions of the block's properties that move, or `None` when
    /// none does.
    pub(super) fn motion(&self) -> Option<Motion> {
        let mut motion = Motion::default();
        for (spec, written) in self.schema.properties.iter().zip(&self.written) {
            if let Some(moving) = written.as_ref().and_then(|w| w.motion.clone()) {
                motion.insert(spec.name, moving);
            }
        }
        (motion != Motion::default()).then_some(motion)
    }

    /// The span to point at for this property: its value if written, else
    /// the block's header.
    pub(super) fn span_of(&self, name: &str) -> Span {
        self.written(name)
            .map_or_else(|| self.block.header_span(), |w| w.value_span)
    }

    /// The value as written, checked against its type and range; `Ok(None)`
    /// when absent; `Err(())` when present but wrong (reported).
    fn checked(&self, name: &str, report: &mut dyn FnMut(Diagnostic)) -> Result<Option<Value>, ()> {
        let Some(written) = self.written(name) else {
            return Ok(None);
        };
        let spec = &self.schema.properties[self.index(name)];
        match &written.value {
            None => Err(()),
            Some(value) => match check_value(spec, value, written.value_span) {
                Ok(()) => Ok(Some(value.clone())),
                Err(d) => {
                    report(d);
                    Err(())
                }
            },
        }
    }

    /// What an unwritten property is: its default, or its absence reported
    /// when it is required.
    fn unwritten(&self, name: &str, report: &mut dyn FnMut(Diagnostic)) -> Result<Option<f64>, ()> {
        match self.schema.properties[self.index(name)].default {
            DefaultValue::Value(x) => Ok(Some(x)),
            DefaultValue::Absent { .. } | DefaultValue::Word(_) | DefaultValue::Flag(_) => Ok(None),
            DefaultValue::Required { example } => {
                if !self.suggested.contains(&name) {
                    report(diag::missing_property(
                        self.block.header_span(),
                        &self.context,
                        name,
                        example,
                    ));
                }
                Err(())
            }
        }
    }

    /// A number property: as written, else its default (`None` when the
    /// schema says absent is meaningful); `Err(())` when reported.
    pub(super) fn number(
        &self,
        name: &str,
        report: &mut dyn FnMut(Diagnostic),
    ) -> Result<Option<f64>, ()> {
        match self.checked(name, report)? {
            Some(Value::Number(x)) => Ok(Some(x)),
            // The schema's type was checked: a number property holds a number.
            Some(_) => Err(()),
            None => self.unwritten(name, report),
        }
    }

    /// A number property that has a default or is required.
    pub(super) fn number_or_default(
        &self,
        name: &str,
        report: &mut dyn FnMut(Diagnostic),
    ) -> Result<f64, ()> {
        self.number(name, report)?.ok_or(())
    }

    /// A pair property (pairs are required or absent).
    pub(super) fn pair(
        &self,
        name: &str,
        report: &mut dyn FnMut(Diagnostic),
    ) -> Result<(f64, f64), ()> {
        match self.checked(name, report)? {
            Some(Value::Pair(x, y)) => Ok((x, y)),
            Some(_) => Err(()),
            None => self.unwritten(name, report).and(Err(())),
        }
    }

    /// A list-of-points property (required).
    pub(super) fn points(
        &self,
        name: &str,
        report: &mut dyn FnMut(Diagnostic),
    ) -> Result<std::sync::Arc<[(f64, f64)]>, ()> {
        match self.checked(name, report)? {
            Some(Value::Points(points)) => Ok(points),
            Some(_) => Err(()),
            None => self.unwritten(name, report).and(Err(())),
        }
    }

    /// A `true`/`false` property: as written, else its default.
    pub(super) fn flag(&self, name: &str, report: &mut dyn FnMut(Diagnostic)) -> Result<bool, ()> {
        match self.checked(name, report)? {
            Some(Value::Bool(flag)) => Ok(flag),
            Some(_) => Err(()),
            None => match self.schema.properties[self.index(name)].default {
                DefaultValue::Flag(flag) => Ok(flag),
                _ => self.unwritten(name, report).and(Err(())),
            },
        }
    }

    /// A choice property: the word as written, else its default.
    pub(super) fn word(
        &self,
        name: &str,
        report: &mut dyn FnMut(Diagnostic),
    ) -> Result<&'static str, ()> {
        match self.checked(name, report)? {
            Some(Value::Choice(word)) => Ok(word),
            Some(_) => Err(()),
            None => match self.schema.properties[self.index(name)].default {
                DefaultValue::Word(word) => Ok(word),
                _ => self.unwritten(name, report).and(Err(())),
            },
        }
    }
}

/// Checks `value` against `spec`'s type and range; the diagnostic labels
/// `span` (in the file, or in the `--set` line for an override).
pub(super) fn check_value(
    spec: &schema::Property,
    value: &Value,
    span: Span,
) -> Result<(), Diagnostic> {
    // Every property of every obstacle passes here: the texts of the
    // diagnostics are made only when one is reported.
    let (components, count) = match (spec.value_type, value) {
        (ValueType::Number, &Value::Number(x)) => ([x, x], 1),
        (ValueType::Pair, &Value::Pair(x, y)) => ([x, y], 2),
        (ValueType::Bool, Value::Bool(_)) => return Ok(()),
        (ValueType::Points, Value::Points(points)) => {
            return match points
                .iter()
                .flat_map(|&(x, y)| [x, y])
                .find(|&x| !spec.range.admits(x))
            {
                Some(x) => Err(diag::out_of_range(
                    span,
                    &format!("each coordinate of `{}`", spec.name),
                    spec.range.requirement(x),
                    x,
                )),
                None => Ok(()),
            };
        }
        // Words are resolved against the choices where they are read.
        (ValueType::Choice(_), Value::Choice(_)) => return Ok(()),
        (ValueType::Choice(words), found) => {
            return Err(diag::not_a_choice(
                span,
                spec.name,
                words,
                found.type_name(),
            ))
        }
        (expected, found) => {
            return Err(diag::wrong_type(
                span,
                expected.name(),
                found.type_name(),
                &format!("`{}`", spec.name),
            ))
        }
    };
    match components[..count].iter().find(|&&x| !spec.range.admits(x)) {
        Some(&x) => {
            let what = match spec.value_type {
                ValueType::Pair => format!("each component of `{}`", spec.name),
                _ => format!("`{}`", spec.name),
            };
            Err(diag::out_of_range(
                span,
                &what,
                spec.range.requirement(x),
                x,
            ))
        }
        None => Ok(()),
    }
}

/// The word `word`, written at `span`, as the value of `spec`: one of its
/// choices, or a diagnostic (`did you mean`, or a property that takes no word).
pub(super) fn choice(spec: &schema::Property, word: &str, span: Span) -> Result<Value, Diagnostic> {
    let ValueType::Choice(words) = spec.value_type else {
        return Err(diag::wrong_type(
            span,
            spec.value_type.name(),
            "a string",
            &format!("`{}`", spec.name),
        ));
    };
    match words.iter().find(|w| **w == word) {
        Some(known) => Ok(Value::Choice(known)),
        None => Err(diag::unknown_choice(span, spec.name, word, words)),
    }
}

/// Evaluates a property's value and checks the units written in it against
/// the property's quantity (`deg` only on angles; a bare angle above 2π is
/// most likely meant in degrees). `None` when something was reported.
pub(super) fn evaluate(
    expr: &Expr,
    spec: &schema::Property,
    scope: &Scope,
    report: &mut dyn FnMut(Diagnostic),
) -> Option<Value> {
    // A string is a value only here, as the whole of it.
    if let ExprKind::Text(word) = &expr.kind {
        return choice(spec, word, expr.span).map_err(report).ok();
    }
    // `[1, 1]` for a pair: say so before its elements are judged as points.
    if matches!(expr.kind, ExprKind::List(_)) && spec.value_type != ValueType::Points {
        report(diag::wrong_type(
            expr.span,
            spec.value_type.name(),
            "a list",
            &format!("`{}`", spec.name),
        ));
        return None;
    }
    let value = match eval::finite(expr, scope) {
        Ok(value) => value,
        Err(d) => {
            report(d);
            return None;
        }
    };
    let mut found = check_units(spec, expr, &value, 0);
    let failed = found.iter().any(Diagnostic::is_error);
    found.drain(..).for_each(&mut *report);
    (!failed).then_some(value)
}

/// [`evaluate`] for a property that mentions the time `t`: its compiled
/// motion and its value at `t = 0`, which must be finite and in range like
/// any value (the run reports a non-finite value later as an outcome).
fn evaluate_moving(
    expr: &Expr,
    spec: &schema::Property,
    scope: &Scope,
    report: &mut dyn FnMut(Diagnostic),
) -> Option<(Value, TimeValue)> {
    let motion = motion::compile(expr, scope).map_err(&mut *report).ok()?;
    let value = motion.value_at(0.0);
    if !value.is_finite() {
        report(diag::non_finite(expr.span, value.non_finite_component()).with_help(
            "the value at t = 0 must be finite: check for a division by zero or a function outside its domain",
        ));
        return None;
    }
    let mut found = check_units(spec, expr, &value, 0);
    let failed = found.iter().any(Diagnostic::is_error);
    found.drain(..).for_each(&mut *report);
    (!failed).then_some((value, motion))
}

/// The unit findings of `expr` (whose spans are shifted by `offset`, for an
/// override's text) as the value of `spec`.
pub(super) fn check_units(
    spec: &schema::Property,
    expr: &Expr,
    value: &Value,
    offset: usize,
) -> Vec<Diagnostic> {
    let units = eval::written_units(expr);
    let shift = |span: Span| Span::new(span.start + offset, span.end + offset);
    if spec.unit != Unit::Angle {
        return units
            .into_iter()
            .map(|(unit, span)| {
                let written = match unit {
                    AngleUnit::Degrees => "deg",
                    AngleUnit::Radians => "rad",
                };
                let quantity = match spec.unit {
                    Unit::None => "pure number",
                    unit => unit.name(),
                };
                diag::angle_unit_on_quantity(shift(span), spec.name, written, quantity)
            })
            .collect();
    }
    match value {
        &Value::Number(x) if units.is_empty() && x.abs() > std::f64::consts::TAU => {
            vec![diag::angle_looks_like_degrees(
                shift(expr.span),
                spec.name,
                x,
            )]
        }
        _ => Vec::new(),
    }
}
