//! Expressions from their flat form (operands with their unary minus
//! signs, and the binary operators between them) to a tree: the one place
//! that knows precedence, shared by the pest builder (`parser.rs`) and the
//! fast reader (`reader.rs`), so both give the same tree.

use super::ast::*;
use super::Span;

/// One operand of a flat expression: its unary minus signs and its atom.
pub(super) struct Operand {
    pub minus_count: usize,
    /// From the first minus sign (or the atom) to the end of the atom.
    pub span: Span,
    pub atom: Expr,
}

/// A binary operator as written and where.
pub(super) type Operator = (char, Span);

/// One part of a split chain: its operands, the operators between them, and
/// the operator before the part (none for the first).
type Part<T> = (Vec<T>, Vec<Operator>, Option<Operator>);

/// Splits `operands` (joined by `operators`, one fewer) where `is_split`
/// holds, giving each part's operands and operators and the operator before
/// each part but the first.
fn split<T>(
    operands: Vec<T>,
    operators: &[(char, Span)],
    is_split: fn(char) -> bool,
) -> Vec<Part<T>> {
    let mut parts = Vec::new();
    let mut current = (Vec::new(), Vec::new(), None);
    for (i, operand) in operands.into_iter().enumerate() {
        if i > 0 {
            let op = operators[i - 1];
            if is_split(op.0) {
                let finished = std::mem::replace(&mut current, (Vec::new(), Vec::new(), Some(op)));
                parts.push(finished);
            } else {
                current.1.push(op);
            }
        }
        current.0.push(operand);
    }
    parts.push(current);
    parts
}

/// The tree of a flat chain `operands[0] operators[0] operands[1] …`, with
/// the precedence of mathematics (`^` over unary minus over `* /` over
/// `+ -`), built by splitting the list level by level: no recursion per
/// operator, so a chain of any length is safe.
pub(super) fn build(operands: Vec<Operand>, operators: &[Operator]) -> Expr {
    if operators.is_empty() {
        return power(operands);
    }
    sum(operands, operators)
}

fn sum(operands: Vec<Operand>, operators: &[(char, Span)]) -> Expr {
    let terms = split(operands, operators, |op| op == '+' || op == '-')
        .into_iter()
        .map(|(operands, operators, before)| (product(operands, &operators), before));
    chain(terms)
}

fn product(operands: Vec<Operand>, operators: &[(char, Span)]) -> Expr {
    let factors = split(operands, operators, |op| op == '*' || op == '/')
        .into_iter()
        .map(|(operands, _, before)| (power(operands), before));
    chain(factors)
}

/// Joins parts with the operators before them into a [`ExprKind::Chain`]
/// (or returns the only part).
fn chain(parts: impl Iterator<Item = (Expr, Option<(char, Span)>)>) -> Expr {
    let mut first: Option<Expr> = None;
    let mut rest = Vec::new();
    for (part, before) in parts {
        match (&first, before) {
            (Some(_), Some((op, op_span))) => rest.push(Operation {
                op: binary_op(op),
                op_span,
                operand: part,
            }),
            _ => first = Some(part),
        }
    }
    let first = first.expect("a chain has a first part");
    let Some(last) = rest.last() else {
        return first;
    };
    let span = Span::new(first.span.start, last.operand.span.end);
    Expr {
        kind: ExprKind::Chain {
            first: Box::new(first),
            rest,
        },
        span,
    }
}

fn binary_op(op: char) -> BinaryOp {
    match op {
        '+' => BinaryOp::Add,
        '-' => BinaryOp::Subtract,
        '*' => BinaryOp::Multiply,
        _ => BinaryOp::Divide,
    }
}

/// Operands joined by `^`: the first one's signs negate the whole power
/// (`-2^2` is `-4`), later ones' signs belong to their exponent.
fn power(operands: Vec<Operand>) -> Expr {
    let mut operands = operands.into_iter();
    let base = operands.next().expect("a power has a base");
    let exponents: Vec<Exponent> = operands
        .map(|o| Exponent {
            negated: o.minus_count % 2 == 1,
            operand: o.atom,
        })
        .collect();
    let Some(last) = exponents.last() else {
        return lone(base);
    };
    let end = last.operand.span.end;
    let unsigned = Expr {
        span: Span::new(base.atom.span.start, end),
        kind: ExprKind::Power {
            base: Box::new(base.atom),
            exponents,
        },
    };
    negated_if_odd(base.minus_count, unsigned, Span::new(base.span.start, end))
}

/// An expression that is one operand: its atom, negated by an odd number
/// of minus signs.
pub(super) fn lone(operand: Operand) -> Expr {
    negated_if_odd(operand.minus_count, operand.atom, operand.span)
}

fn negated_if_odd(minus_count: usize, expr: Expr, span: Span) -> Expr {
    if minus_count.is_multiple_of(2) {
        return expr;
    }
    Expr {
        kind: ExprKind::Negate(Box::new(expr)),
        span,
    }
}

/// A number token (`2`, `1e-3`, `1_000`, `30deg`) as written.
pub(super) fn number(text: &str) -> ExprKind {
    let (numeral, unit) = if let Some(numeral) = text.strip_suffix("deg") {
        (numeral, Some(AngleUnit::Degrees))
    } else if let Some(numeral) = text.strip_suffix("rad") {
        (numeral, Some(AngleUnit::Radians))
    } else {
        (text, None)
    };
    // Only a numeral with `_` separators needs a copy without them.
    let parsed = if numeral.contains('_') {
        numeral.replace('_', "").parse::<f64>()
    } else {
        numeral.parse::<f64>()
    };
    let value = parsed.expect("grammar guarantees a numeral Rust can read");
    ExprKind::Number { value, unit }
}
