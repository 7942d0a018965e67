//! Constant evaluation of expressions.
//!
//! Values are numbers, pairs, lists of points (`[(0, 0), (4, 0)]`),
//! `true` and `false`, and the words a choice property takes
//! (`turn = "gradient"`), which only a whole property value can be
//! (`properties.rs` reads them; a string anywhere else in an expression is
//! an error here). Angles become radians here (`30deg`), names
//! resolve through a [`Scope`] of `let`, `for` and `sweep` bindings, and the
//! result is checked finite wherever it is used (see `lower.rs`).

use std::sync::Arc;

use super::diagnostics::{self as diag, Diagnostic};
use super::Span;
use crate::syntax::ast::{AngleUnit, BinaryOp, Expr, ExprKind};

#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Number(f64),
    Pair(f64, f64),
    /// `[(x, y), …]`, at least one point: a list value holds points only.
    Points(Arc<[(f64, f64)]>),
    /// `true` or `false`.
    Bool(bool),
    /// One of the words of a [`super::schema::ValueType::Choice`].
    Choice(&'static str),
}

impl Value {
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Number(_) => "a number",
            Value::Pair(..) => "a pair",
            Value::Points(_) => "a list",
            Value::Bool(_) => "true or false",
            Value::Choice(_) => "a string",
        }
    }
    pub fn is_finite(&self) -> bool {
        self.components().all(f64::is_finite)
    }
    /// The first non-finite component, for the message (NaN when there is
    /// none: words and booleans have no components).
    pub fn non_finite_component(&self) -> f64 {
        self.components()
            .find(|x| !x.is_finite())
            .unwrap_or(f64::NAN)
    }
    /// The numbers the value is made of.
    fn components(&self) -> Box<dyn Iterator<Item = f64> + '_> {
        match self {
            Value::Number(x) => Box::new(std::iter::once(*x)),
            Value::Pair(x, y) => Box::new([*x, *y].into_iter()),
            Value::Points(points) => Box::new(points.iter().flat_map(|&(x, y)| [x, y])),
            Value::Bool(_) | Value::Choice(_) => Box::new(std::iter::empty()),
        }
    }
}

/// Names in scope, innermost last; lookups search from the end so inner
/// bindings shadow outer ones.
#[derive(Debug, Clone, Default)]
pub(super) struct Scope {
    /// `None` marks a name whose definition failed (and was reported).
    bindings: Vec<(String, Option<Value>)>,
}

/// The simulation time, which only an obstacle's position and angle may
/// use (`motion.rs` compiles those); a `let t` or loop variable `t` shadows it.
pub(super) const TIME: &str = "t";

/// Names the language predefines; a `let` may shadow them.
const CONSTANTS: &[(&str, f64)] = &[("pi", std::f64::consts::PI), ("tau", std::f64::consts::TAU)];

/// The two booleans, as a flag such as a polyline's `closed` takes them.
const BOOLEANS: &[(&str, bool)] = &[("false", false), ("true", true)];

impl Scope {
    pub(super) fn bind(&mut self, name: &str, value: Value) {
        self.bindings.push((name.to_owned(), Some(value)));
    }
    /// Binds a name whose definition failed, so uses of it stay quiet.
    pub(super) fn poison(&mut self, name: &str) {
        self.bindings.push((name.to_owned(), None));
    }
    /// A mark to [`Scope::truncate`] back to when a loop body ends.
    pub(super) fn mark(&self) -> usize {
        self.bindings.len()
    }
    pub(super) fn truncate(&mut self, mark: usize) {
        self.bindings.truncate(mark);
    }
    /// Whether `name` is bound (a `let`, a loop variable, a swept name or
    /// a predefined constant): a bound `t` is a constant, not the time.
    pub(super) fn binds(&self, name: &str) -> bool {
        self.lookup(name).is_some()
    }
    /// `Some(None)` for a poisoned name.
    fn lookup(&self, name: &str) -> Option<Option<Value>> {
        self.bindings
            .iter()
            .rev()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.clone())
            .or_else(|| {
                CONSTANTS
                    .iter()
                    .find(|(n, _)| *n == name)
                    .map(|&(_, v)| Some(Value::Number(v)))
            })
            .or_else(|| {
                BOOLEANS
                    .iter()
                    .find(|(n, _)| *n == name)
                    .map(|&(_, v)| Some(Value::Bool(v)))
            })
    }
    fn names(&self) -> impl Iterator<Item = &str> {
        self.bindings
            .iter()
            .map(|(n, _)| n.as_str())
            .chain(CONSTANTS.iter().map(|(n, _)| *n))
            .chain(BOOLEANS.iter().map(|(n, _)| *n))
    }
}

/// A function of the language.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Function {
    Sqrt,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Abs,
    Exp,
    Ln,
    Hypot,
    Floor,
    Ceil,
    Round,
    Min,
    Max,
}

/// The functions of the language and how many arguments each takes
/// (`None`: one or more).
const FUNCTIONS: &[(&str, Function, Option<usize>)] = &[
    ("sqrt", Function::Sqrt, Some(1)),
    ("sin", Function::Sin, Some(1)),
    ("cos", Function::Cos, Some(1)),
    ("tan", Function::Tan, Some(1)),
    ("asin", Function::Asin, Some(1)),
    ("acos", Function::Acos, Some(1)),
    ("atan", Function::Atan, Some(1)),
    ("atan2", Function::Atan2, Some(2)),
    ("abs", Function::Abs, Some(1)),
    ("exp", Function::Exp, Some(1)),
    ("ln", Function::Ln, Some(1)),
    ("hypot", Function::Hypot, Some(2)),
    ("floor", Function::Floor, Some(1)),
    ("ceil", Function::Ceil, Some(1)),
    ("round", Function::Round, Some(1)),
    ("min", Function::Min, None),
    ("max", Function::Max, None),
];

impl Function {
    /// The function at `x` (and `y`, for those of two arguments; `min` and
    /// `max` of more fold this pairwise).
    #[inline]
    pub(super) fn apply(self, x: f64, y: f64) -> f64 {
        match self {
            Function::Sqrt => x.sqrt(),
            Function::Sin => x.sin(),
            Function::Cos => x.cos(),
            Function::Tan => x.tan(),
            Function::Asin => x.asin(),
            Function::Acos => x.acos(),
            Function::Atan => x.atan(),
            Function::Atan2 => x.atan2(y),
            Function::Abs => x.abs(),
            Function::Exp => x.exp(),
            Function::Ln => x.ln(),
            Function::Hypot => x.hypot(y),
            Function::Floor => x.floor(),
            Function::Ceil => x.ceil(),
            Function::Round => x.round(),
            Function::Min => x.min(y),
            Function::Max => x.max(y),
        }
    }

    /// How the language writes it.
    pub(super) fn name(self) -> &'static str {
        FUNCTIONS
            .iter()
            .find(|(_, f, _)| *f == self)
            .map_or("?", |(n, _, _)| n)
    }
}

pub(super) fn function_names() -> Vec<&'static str> {
    FUNCTIONS.iter().map(|(n, _, _)| *n).collect()
}

/// Evaluates `expr`; the error is the first fault found.
pub(super) fn evaluate(expr: &Expr, scope: &Scope) -> Result<Value, Diagnostic> {
    match &expr.kind {
        ExprKind::Number { value, unit } => Ok(Value::Number(match unit {
            Some(AngleUnit::Degrees) => value.to_radians(),
            _ => *value,
        })),
        ExprKind::Variable(name) => match scope.lookup(name) {
            Some(Some(value)) => Ok(value),
            Some(None) => Err(diag::already_reported(expr.span)),
            None if name == TIME => Err(diag::only_positions_move(expr.span)),
            None => Err(diag::unknown_name(expr.span, name, scope.names())),
        },
        ExprKind::Pair(x, y) => Ok(Value::Pair(
            number(x, scope, "a pair's component")?,
            number(y, scope, "a pair's component")?,
        )),
        ExprKind::List(items) => points(items, expr.span, scope),
        ExprKind::Negate(inner) => Ok(match evaluate(inner, scope)? {
            Value::Number(x) => Value::Number(-x),
            Value::Pair(x, y) => Value::Pair(-x, -y),
            Value::Choice(_) => return Err(diag::misplaced_string(inner.span)),
            other @ (Value::Points(_) | Value::Bool(_)) => {
                return Err(diag::wrong_type(
                    inner.span,
                    "a number or a pair",
                    other.type_name(),
                    "the operand of `-`",
                ))
            }
        }),
        // A whole property value is read before it gets here
        // (`properties::evaluate`): a string here is inside an expression.
        ExprKind::Text(_) => Err(diag::misplaced_string(expr.span)),
        ExprKind::Chain { first, rest } => {
            let mut acc = evaluate(first, scope)?;
            for link in rest {
                let right = evaluate(&link.operand, scope)?;
                acc = binary(link.op, link.op_span, acc, right)?;
            }
            Ok(acc)
        }
        ExprKind::Power { base, exponents } => {
            let mut acc: Option<f64> = None;
            for exponent in exponents.iter().rev() {
                let value = number(&exponent.operand, scope, "an exponent")?;
                let raised = acc.map_or(value, |rest| value.powf(rest));
                acc = Some(if exponent.negated { -raised } else { raised });
            }
            let base = number(base, scope, "the base of `^`")?;
            Ok(Value::Number(base.powf(acc.unwrap_or(1.0))))
        }
        ExprKind::Call(c) => call(
            &c.function.text,
            c.function.span,
            expr.span,
            &c.arguments,
            scope,
        ),
    }
}

/// The list `[items]` (spanning `span`): one or more points.
fn points(items: &[Expr], span: Span, scope: &Scope) -> Result<Value, Diagnostic> {
    if items.is_empty() {
        return Err(diag::empty_list(span));
    }
    let points = items
        .iter()
        .map(|item| match evaluate(item, scope)? {
            Value::Pair(x, y) => Ok((x, y)),
            other => Err(diag::not_a_point(item.span, other.type_name())),
        })
        .collect::<Result<Arc<[(f64, f64)]>, Diagnostic>>()?;
    Ok(Value::Points(points))
}

/// The unit suffixes written in `expr` (`30deg`), with the span of each
/// suffix, outside function arguments: an argument is a quantity of its
/// own (`sin(30deg)` is a pure number).
pub(super) fn written_units(expr: &Expr) -> Vec<(AngleUnit, Span)> {
    let mut units = Vec::new();
    collect_units(expr, &mut units);
    units
}

fn collect_units(expr: &Expr, units: &mut Vec<(AngleUnit, Span)>) {
    match &expr.kind {
        ExprKind::Number {
            unit: Some(unit), ..
        } => {
            // The suffix ends the literal: `deg` and `rad` are three bytes.
            let start = expr.span.end.saturating_sub(3).max(expr.span.start);
            units.push((*unit, Span::new(start, expr.span.end)));
        }
        ExprKind::Number { unit: None, .. }
        | ExprKind::Variable(_)
        | ExprKind::Text(_)
        | ExprKind::Call(_) => {}
        ExprKind::Pair(x, y) => {
            collect_units(x, units);
            collect_units(y, units);
        }
        ExprKind::List(items) => items.iter().for_each(|item| collect_units(item, units)),
        ExprKind::Negate(inner) => collect_units(inner, units),
        ExprKind::Chain { first, rest } => {
            collect_units(first, units);
            rest.iter()
                .for_each(|link| collect_units(&link.operand, units));
        }
        ExprKind::Power { base, exponents } => {
            collect_units(base, units);
            exponents
                .iter()
                .for_each(|e| collect_units(&e.operand, units));
        }
    }
}

/// Evaluates `expr` and requires every component to be finite.
pub(super) fn finite(expr: &Expr, scope: &Scope) -> Result<Value, Diagnostic> {
    let value = evaluate(expr, scope)?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(diag::non_finite(expr.span, value.non_finite_component()))
    }
}

/// Constant evaluation for tools (the language server's hover): names
/// bound in source order, each with its value or unknown (a loop variable,
/// a swept name), and the value of an expression when it is one constant.
#[derive(Debug, Clone, Default)]
pub struct Constants(Scope);

impl Constants {
    /// Binds `name` to `value`, or to an unknown value.
    pub fn bind(&mut self, name: &str, value: Option<Value>) {
        match value {
            Some(value) => self.0.bind(name, value),
            None => self.0.poison(name),
        }
    }
    /// A mark to [`Constants::truncate`] back to when a scope ends.
    pub fn mark(&self) -> usize {
        self.0.mark()
    }
    pub fn truncate(&mut self, mark: usize) {
        self.0.truncate(mark);
    }
    /// The value of `expr`, when it evaluates to a finite constant.
    pub fn value(&self, expr: &Expr) -> Option<Value> {
        finite(expr, &self.0).ok()
    }
}

/// Evaluates a `let` into `scope`; a failure is reported and the name
/// poisoned, so its uses stay quiet.
pub(super) fn bind_let(
    binding: &crate::syntax::ast::Let,
    scope: &mut Scope,
    report: &mut dyn FnMut(Diagnostic),
) {
    match finite(&binding.value, scope) {
        Ok(value) => scope.bind(&binding.name.text, value),
        Err(d) => {
            report(d);
            scope.poison(&binding.name.text);
        }
    }
}

/// Evaluates `expr` and requires a number.
pub(super) fn number(expr: &Expr, scope: &Scope, context: &str) -> Result<f64, Diagnostic> {
    match evaluate(expr, scope)? {
        Value::Number(x) => Ok(x),
        other => Err(diag::wrong_type(
            expr.span,
            "a number",
            other.type_name(),
            context,
        )),
    }
}

fn binary(op: BinaryOp, span: Span, left: Value, right: Value) -> Result<Value, Diagnostic> {
    use Value::{Number as N, Pair as P};
    Ok(match (op, &left, &right) {
        (BinaryOp::Add, &N(a), &N(b)) => N(a + b),
        (BinaryOp::Subtract, &N(a), &N(b)) => N(a - b),
        (BinaryOp::Multiply, &N(a), &N(b)) => N(a * b),
        (BinaryOp::Divide, &N(a), &N(b)) => N(a / b),
        (BinaryOp::Add, &P(a, b), &P(c, d)) => P(a + c, b + d),
        (BinaryOp::Subtract, &P(a, b), &P(c, d)) => P(a - c, b - d),
        (BinaryOp::Multiply, &P(a, b), &N(k)) | (BinaryOp::Multiply, &N(k), &P(a, b)) => {
            P(a * k, b * k)
        }
        (BinaryOp::Divide, &P(a, b), &N(k)) => P(a / k, b / k),
        _ => {
            return Err(diag::invalid_operands(
                span,
                op.symbol(),
                left.type_name(),
                right.type_name(),
            ))
        }
    })
}

fn call(
    name: &str,
    name_span: Span,
    span: Span,
    arguments: &[Expr],
    scope: &Scope,
) -> Result<Value, Diagnostic> {
    let function = function(name, name_span, span, arguments.len())?;
    let context = format!("an argument of `{name}`");
    let args = arguments
        .iter()
        .map(|a| number(a, scope, &context))
        .collect::<Result<Vec<f64>, _>>()?;
    Ok(Value::Number(fold(function, &args)))
}

/// `function` applied to `args` (one or more; `min` and `max` fold).
pub(super) fn fold(function: Function, args: &[f64]) -> f64 {
    match function {
        Function::Min => args.iter().copied().fold(f64::INFINITY, f64::min),
        Function::Max => args.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        _ => function.apply(args[0], args.get(1).copied().unwrap_or(f64::NAN)),
    }
}

/// The function `name` called with `count` arguments (the call spanning
/// `span`), or why it can't be.
pub(super) fn function(
    name: &str,
    name_span: Span,
    span: Span,
    count: usize,
) -> Result<Function, Diagnostic> {
    let Some(&(_, function, arity)) = FUNCTIONS.iter().find(|(n, _, _)| *n == name) else {
        return Err(diag::unknown_function(name_span, name, &function_names()));
    };
    let count_ok = match arity {
        Some(n) => count == n,
        None => count > 0,
    };
    if !count_ok {
        let expected = match arity {
            Some(1) => "1 argument".to_owned(),
            Some(n) => format!("{n} arguments"),
            None => "at least 1 argument".to_owned(),
        };
        return Err(diag::wrong_argument_count(span, name, &expected, count));
    }
    Ok(function)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(text: &str) -> Result<Value, Diagnostic> {
        let source = format!("let x = {text}");
        let file = crate::syntax::parse(&source).expect("test expression parses");
        let crate::syntax::ast::TopItem::Let(binding) = &file.items[0] else {
            panic!("a let");
        };
        evaluate(&binding.value, &Scope::default())
    }

    #[test]
    fn precedence_follows_mathematics() {
        assert_eq!(eval("1 + 2 * 3 ^ 2"), Ok(Value::Number(19.0)));
        assert_eq!(eval("-2 ^ 2"), Ok(Value::Number(-4.0)));
        assert_eq!(eval("2 ^ 3 ^ 2"), Ok(Value::Number(512.0)));
        assert_eq!(eval("2 ^ -1"), Ok(Value::Number(0.5)));
        assert_eq!(eval("8 / 2 / 2"), Ok(Value::Number(2.0)));
        assert_eq!(eval("- - 3"), Ok(Value::Number(3.0)));
    }

    #[test]
    fn angles_become_radians() {
        assert_eq!(eval("180deg"), Ok(Value::Number(std::f64::consts::PI)));
        assert_eq!(eval("0.5rad"), Ok(Value::Number(0.5)));
    }

    #[test]
    fn pairs_add_and_scale() {
        assert_eq!(eval("(1, 2) + 2 * (1, 1)"), Ok(Value::Pair(3.0, 4.0)));
        assert_eq!(
            eval("(1, 2) * (1, 1)").map_err(|d| d.code),
            Err("navsim::invalid_operands")
        );
    }

    #[test]
    fn a_string_inside_an_expression_is_an_error_at_the_string() {
        for text in ["\"a\" + 1", "-\"a\"", "(\"a\", 1)", "sqrt(\"a\")", "\"a\""] {
            let error = eval(text).expect_err(text);
            assert_eq!(error.code, "navsim::misplaced_string", "{text}");
            let span = error.primary_span();
            let source = format!("let x = {text}");
            assert_eq!(&source[span.start..span.end], "\"a\"", "{text}");
        }
    }

    #[test]
    fn a_list_holds_points_and_refuses_anything_else_at_the_element() {
        assert_eq!(
            eval("[(1, 2), (3, 4) * 2,]"),
            Ok(Value::Points(Arc::from([(1.0, 2.0), (6.0, 8.0)])))
        );
        let source = "let x = [(1, 2), 3]";
        let error = eval("[(1, 2), 3]").expect_err("a number in a list");
        assert_eq!(error.code, "navsim::not_a_point");
        let span = error.primary_span();
        assert_eq!(&source[span.start..span.end], "3");
        assert_eq!(eval("[]").map_err(|d| d.code), Err("navsim::empty_list"));
        assert_eq!(
            eval("[(1, 2)] + (1, 1)").map_err(|d| d.code),
            Err("navsim::invalid_operands")
        );
        assert_eq!(
            eval("sqrt([(1, 2)])").map_err(|d| d.code),
            Err("navsim::wrong_type")
        );
        assert_eq!(
            eval("-[(1, 2)]").map_err(|d| d.code),
            Err("navsim::wrong_type")
        );
    }

    #[test]
    fn true_and_false_are_booleans_that_take_no_arithmetic() {
        assert_eq!(eval("true"), Ok(Value::Bool(true)));
        assert_eq!(eval("false"), Ok(Value::Bool(false)));
        assert_eq!(
            eval("true + 1").map_err(|d| d.code),
            Err("navsim::invalid_operands")
        );
    }

    #[test]
    fn functions_check_their_arity() {
        assert_eq!(eval("max(1, 5, 3)"), Ok(Value::Number(5.0)));
        assert_eq!(
            eval("atan2(1)").map_err(|d| d.code),
            Err("navsim::argument_count")
        );
        assert_eq!(
            eval("sqr(1)").map_err(|d| d.code),
            Err("navsim::unknown_function")
        );
    }
}
