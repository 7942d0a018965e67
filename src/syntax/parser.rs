//! pest pairs → syntax tree.
//!
//! The grammar has already checked the shape, so a pair sequence that does
//! not match what its rule promises is a bug in this file, never a user
//! error: such places use `expect` with the rule they rely on.

use pest::iterators::{Pair, Pairs};
use pest_derive::Parser;

use super::ast::*;
use crate::model::Span;

#[derive(Parser)]
#[grammar = "../grammar/navsim.pest"]
pub struct NavParser;

/// The pair's span without trailing white space or comments: pest lets a
/// rule's span run over the blanks it skipped looking for an optional
/// continuation, so the end is taken from the last token inside it.
fn span_of(pair: &Pair<'_, Rule>) -> Span {
    let start = pair.as_span().start();
    let end = pair
        .clone()
        .into_inner()
        .flatten()
        .next_back()
        .map_or_else(|| pair.as_span().end(), |last| last.as_span().end());
    Span::new(start, end.max(start))
}

/// The next inner pair; the grammar guarantees it exists.
fn next<'i>(pairs: &mut Pairs<'i, Rule>, rule: &str) -> Pair<'i, Rule> {
    pairs
        .next()
        .unwrap_or_else(|| panic!("grammar guarantees a child of `{rule}`"))
}

/// Inner pairs without the punctuation tokens, which carry no meaning here.
fn meaningful(pair: Pair<'_, Rule>) -> impl Iterator<Item = Pair<'_, Rule>> {
    pair.into_inner().filter(|p| !is_punctuation(p.as_rule()))
}

fn is_punctuation(rule: Rule) -> bool {
    matches!(
        rule,
        Rule::equals
            | Rule::open_brace
            | Rule::close_brace
            | Rule::open_paren
            | Rule::close_paren
            | Rule::open_bracket
            | Rule::close_bracket
            | Rule::comma
            | Rule::range_dots
            | Rule::quote
            | Rule::closing_quote
            | Rule::caret
            | Rule::kw_let
            | Rule::kw_scenario
            | Rule::kw_for
            | Rule::kw_in
            | Rule::kw_sweep
            | Rule::kw_step
            | Rule::EOI
    )
}

pub fn file(pair: Pair<'_, Rule>) -> File {
    let items = meaningful(pair)
        .map(|p| match p.as_rule() {
            Rule::let_binding => TopItem::Let(let_binding(p)),
            Rule::scenario => TopItem::Scenario(scenario(p)),
            other => unreachable!("file holds lets and scenarios, not {other:?}"),
        })
        .collect();
    File { items }
}

pub fn standalone_expr(pair: Pair<'_, Rule>) -> Expr {
    let mut inner = meaningful(pair);
    expr(next_of(&mut inner, "standalone_expr"))
}

fn ident(pair: Pair<'_, Rule>) -> Ident {
    Ident {
        text: pair.as_str().to_owned(),
        span: span_of(&pair),
    }
}

fn label(pair: Pair<'_, Rule>) -> Label {
    let span = span_of(&pair);
    let text = meaningful(pair)
        .next()
        .map_or_else(String::new, |p| p.as_str().to_owned());
    Label { text, span }
}

fn let_binding(pair: Pair<'_, Rule>) -> Let {
    let span = span_of(&pair);
    let mut inner = meaningful(pair);
    let name = ident(next_of(&mut inner, "let_binding"));
    let value = expr(next_of(&mut inner, "let_binding"));
    Let { name, value, span }
}

fn next_of<'i>(pairs: &mut impl Iterator<Item = Pair<'i, Rule>>, rule: &str) -> Pair<'i, Rule> {
    pairs
        .next()
        .unwrap_or_else(|| panic!("grammar guarantees a child of `{rule}`"))
}

fn scenario(pair: Pair<'_, Rule>) -> ScenarioDecl {
    let span = span_of(&pair);
    let mut inner = meaningful(pair);
    let name = label(next_of(&mut inner, "scenario"));
    let body = body(next_of(&mut inner, "scenario"));
    ScenarioDecl { name, body, span }
}

fn body(pair: Pair<'_, Rule>) -> Body {
    let mut inner = pair.into_inner();
    let open = span_of(&next(&mut inner, "body"));
    let items = inner
        .filter(|p| !is_punctuation(p.as_rule()))
        .map(item)
        .collect();
    Body { items, open }
}

fn item(pair: Pair<'_, Rule>) -> Item {
    match pair.as_rule() {
        Rule::let_binding => Item::Let(let_binding(pair)),
        Rule::for_loop => Item::For(for_loop(pair)),
        Rule::sweep => Item::Sweep(sweep(pair)),
        Rule::property => Item::Property(property(pair)),
        Rule::block => Item::Block(block(pair)),
        other => unreachable!("a body holds items, not {other:?}"),
    }
}

fn property(pair: Pair<'_, Rule>) -> Property {
    let span = span_of(&pair);
    let mut inner = meaningful(pair);
    let name = ident(next_of(&mut inner, "property"));
    let value = expr(next_of(&mut inner, "property"));
    Property { name, value, span }
}

fn block(pair: Pair<'_, Rule>) -> Block {
    let span = span_of(&pair);
    let mut inner = meaningful(pair);
    let kind = ident(next_of(&mut inner, "block"));
    let mut argument = None;
    let mut block_body = None;
    for p in inner {
        match p.as_rule() {
            Rule::string => argument = Some(BlockArgument::Label(label(p))),
            Rule::name => argument = Some(BlockArgument::Word(ident(p))),
            Rule::body => block_body = Some(body(p)),
            other => unreachable!("a block holds an argument and a body, not {other:?}"),
        }
    }
    Block {
        kind,
        argument,
        body: block_body.expect("grammar guarantees a block body"),
        span,
    }
}

fn for_loop(pair: Pair<'_, Rule>) -> ForLoop {
    let span = span_of(&pair);
    let mut inner = meaningful(pair);
    let variable = ident(next_of(&mut inner, "for_loop"));
    let start = expr(next_of(&mut inner, "for_loop"));
    let end = expr(next_of(&mut inner, "for_loop"));
    let body = body(next_of(&mut inner, "for_loop"));
    ForLoop {
        variable,
        start,
        end,
        body,
        span,
    }
}

fn sweep(pair: Pair<'_, Rule>) -> Sweep {
    let span = span_of(&pair);
    let mut inner = meaningful(pair);
    let name = ident(next_of(&mut inner, "sweep"));
    let values_pair = next_of(&mut inner, "sweep");
    let values = match values_pair.as_rule() {
        Rule::sweep_list => SweepValues::List {
            span: span_of(&values_pair),
            items: meaningful(values_pair).map(expr).collect(),
        },
        Rule::sweep_range => {
            let mut parts = meaningful(values_pair);
            SweepValues::Range {
                start: expr(next_of(&mut parts, "sweep_range")),
                end: expr(next_of(&mut parts, "sweep_range")),
                step: expr(next_of(&mut parts, "sweep_range")),
            }
        }
        other => unreachable!("a sweep holds a list or a range, not {other:?}"),
    };
    Sweep { name, values, span }
}

/// `expr` and `product`: a flat chain of operands joined by operators.
fn expr(pair: Pair<'_, Rule>) -> Expr {
    let span = span_of(&pair);
    let mut inner = pair.into_inner();
    let first = operand(next(&mut inner, "expression"));
    let mut rest = Vec::new();
    while let Some(op_pair) = inner.next() {
        let op = match op_pair.as_str() {
            "+" => BinaryOp::Add,
            "-" => BinaryOp::Subtract,
            "*" => BinaryOp::Multiply,
            _ => BinaryOp::Divide,
        };
        let op_span = span_of(&op_pair);
        let operand = operand(next(&mut inner, "expression"));
        rest.push(Operation {
            op,
            op_span,
            operand,
        });
    }
    if rest.is_empty() {
        return first;
    }
    Expr {
        kind: ExprKind::Chain {
            first: Box::new(first),
            rest,
        },
        span,
    }
}

/// Whatever may stand between operators of a chain.
fn operand(pair: Pair<'_, Rule>) -> Expr {
    match pair.as_rule() {
        Rule::product | Rule::expr => expr(pair),
        Rule::unary => signed(pair),
        Rule::power => power(pair),
        _ => atom(pair),
    }
}

/// `unary` and `exponent`: minus signs, then an operand.
fn signed(pair: Pair<'_, Rule>) -> Expr {
    let span = span_of(&pair);
    let mut minus_count = 0usize;
    let mut operand_pair = None;
    for p in pair.into_inner() {
        if p.as_rule() == Rule::minus {
            minus_count += 1;
        } else {
            operand_pair = Some(p);
        }
    }
    let inner = operand(operand_pair.expect("grammar guarantees an operand after minus signs"));
    if minus_count % 2 == 0 {
        return inner;
    }
    Expr {
        kind: ExprKind::Negate(Box::new(inner)),
        span,
    }
}

fn power(pair: Pair<'_, Rule>) -> Expr {
    let span = span_of(&pair);
    let mut inner = meaningful(pair);
    let base = atom(next_of(&mut inner, "power"));
    let exponents: Vec<Exponent> = inner.map(exponent).collect();
    if exponents.is_empty() {
        return base;
    }
    Expr {
        kind: ExprKind::Power {
            base: Box::new(base),
            exponents,
        },
        span,
    }
}

fn exponent(pair: Pair<'_, Rule>) -> Exponent {
    let mut minus_count = 0usize;
    let mut operand_pair = None;
    for p in pair.into_inner() {
        if p.as_rule() == Rule::minus {
            minus_count += 1;
        } else {
            operand_pair = Some(p);
        }
    }
    Exponent {
        negated: minus_count % 2 == 1,
        operand: atom(operand_pair.expect("grammar guarantees an exponent's operand")),
    }
}

fn atom(pair: Pair<'_, Rule>) -> Expr {
    let span = span_of(&pair);
    let kind = match pair.as_rule() {
        Rule::number => number(pair),
        Rule::variable => ExprKind::Variable(pair.as_str().to_owned()),
        Rule::call => {
            let mut inner = meaningful(pair);
            let function = ident(next_of(&mut inner, "call"));
            let arguments = inner.map(expr).collect();
            ExprKind::Call {
                function,
                arguments,
            }
        }
        Rule::parenthesised => {
            let mut parts: Vec<Expr> = meaningful(pair).map(expr).collect();
            if parts.len() == 1 {
                let mut only = parts.remove(0);
                only.span = span;
                return only;
            }
            let second = parts.pop().expect("grammar guarantees two pair components");
            let first = parts.pop().expect("grammar guarantees two pair components");
            ExprKind::Pair(Box::new(first), Box::new(second))
        }
        other => unreachable!("an atom is a number, call, variable or bracket, not {other:?}"),
    };
    Expr { kind, span }
}

fn number(pair: Pair<'_, Rule>) -> ExprKind {
    let mut inner = pair.into_inner();
    let numeral = next(&mut inner, "number");
    let digits: String = numeral.as_str().chars().filter(|&c| c != '_').collect();
    let value = digits
        .parse::<f64>()
        .expect("grammar guarantees a numeral Rust can read");
    let unit = inner.next().map(|u| {
        if u.as_str() == "deg" {
            AngleUnit::Degrees
        } else {
            AngleUnit::Radians
        }
    });
    ExprKind::Number { value, unit }
}
