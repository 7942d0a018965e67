//! pest pairs → syntax tree.
//!
//! The grammar has already checked the shape, so a pair sequence that does
//! not match what its rule promises is a bug in this file, never a user
//! error: such places use `expect` with the rule they rely on.

use pest::iterators::Pair;
use pest_derive::Parser;

use super::ast::*;
use super::expression::{self, Operand, Operator};
use super::Span;

/// The grammar of the language, `grammar/navsim.pest`.
#[derive(Parser)]
#[grammar = "../grammar/navsim.pest"]
pub(super) struct NavParser;

/// The pair's span. A rule that ends in an expression would carry the
/// blanks and comments that pest skipped looking for another operator;
/// those rules take their end from the expression instead (see [`expr`]).
fn span_of(pair: &Pair<'_, Rule>) -> Span {
    let span = pair.as_span();
    Span::new(span.start(), span.end())
}

/// Inner pairs without the keywords and punctuation, which carry no
/// meaning here.
fn meaningful(pair: Pair<'_, Rule>) -> impl Iterator<Item = Pair<'_, Rule>> {
    pair.into_inner().filter(|p| !is_punctuation(p.as_rule()))
}

fn is_punctuation(rule: Rule) -> bool {
    matches!(
        rule,
        Rule::kw_let
            | Rule::kw_scenario
            | Rule::kw_for
            | Rule::kw_in
            | Rule::kw_sweep
            | Rule::kw_step
            | Rule::equals
            | Rule::open_brace
            | Rule::close_brace
            | Rule::open_paren
            | Rule::close_paren
            | Rule::open_bracket
            | Rule::close_bracket
            | Rule::comma
            | Rule::range_dots
            | Rule::quote
            | Rule::text_quote
            | Rule::closing_quote
            | Rule::EOI
    )
}

pub(super) fn file(pair: Pair<'_, Rule>) -> File {
    let items = meaningful(pair)
        .map(|p| match p.as_rule() {
            Rule::let_binding => TopItem::Let(let_binding(p)),
            Rule::scenario => TopItem::Scenario(scenario(p)),
            other => unreachable!("file holds lets and scenarios, not {other:?}"),
        })
        .collect();
    File { items }
}

pub(super) fn standalone_expr(pair: Pair<'_, Rule>) -> Expr {
    let mut inner = meaningful(pair);
    expr(next_of(&mut inner, "standalone_expr"))
}

pub(super) fn standalone_variant(pair: Pair<'_, Rule>) -> VariantSpec {
    let span = span_of(&pair);
    let mut inner = meaningful(pair);
    let variant = ident(next_of(&mut inner, "standalone_variant"));
    let body = inner.next().map(body);
    VariantSpec {
        span: Span::new(
            span.start,
            body.as_ref().map_or(variant.span.end, |_| span.end),
        ),
        variant,
        body,
    }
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
    let (span, name, value) = span_and_two(pair);
    let (name, value) = (ident(name), expr(value));
    Let {
        span: Span::new(span.start, value.span.end),
        name,
        value,
    }
}

/// The span and the two meaningful children of `pair` (a `let`, a
/// property or a scenario).
fn span_and_two(pair: Pair<'_, Rule>) -> (Span, Pair<'_, Rule>, Pair<'_, Rule>) {
    let span = span_of(&pair);
    let mut inner = meaningful(pair);
    let first = next_of(&mut inner, "a let, property or scenario");
    let second = next_of(&mut inner, "a let, property or scenario");
    (span, first, second)
}

fn next_of<'i>(pairs: &mut impl Iterator<Item = Pair<'i, Rule>>, rule: &str) -> Pair<'i, Rule> {
    pairs
        .next()
        .unwrap_or_else(|| panic!("grammar guarantees a child of `{rule}`"))
}

fn scenario(pair: Pair<'_, Rule>) -> ScenarioDecl {
    let (span, name, body_pair) = span_and_two(pair);
    ScenarioDecl {
        name: label(name),
        body: body(body_pair),
        span,
    }
}

fn body(pair: Pair<'_, Rule>) -> Body {
    // A body starts with its `{` (no blanks are skipped before a rule's first token).
    let start = pair.as_span().start();
    let open = Span::new(start, start + 1);
    let items = meaningful(pair).map(item).collect();
    Body { items, open }
}

fn item(pair: Pair<'_, Rule>) -> Item {
    match pair.as_rule() {
        Rule::let_binding => Item::Let(let_binding(pair)),
        Rule::for_loop => Item::For(Box::new(for_loop(pair))),
        Rule::sweep => Item::Sweep(Box::new(sweep(pair))),
        Rule::property => Item::Property(property(pair)),
        Rule::block => Item::Block(block(pair)),
        other => unreachable!("a body holds items, not {other:?}"),
    }
}

fn property(pair: Pair<'_, Rule>) -> Property {
    let (_, name, value) = span_and_two(pair);
    let (name, value) = (ident(name), expr(value));
    Property {
        span: Span::new(name.span.start, value.span.end),
        name,
        value,
    }
}

fn block(pair: Pair<'_, Rule>) -> Block {
    let span = span_of(&pair);
    let mut inner = meaningful(pair);
    let kind = ident(next_of(&mut inner, "block"));
    let mut argument = None;
    let mut second_label = None;
    let mut block_body = None;
    for p in inner {
        match p.as_rule() {
            Rule::string if argument.is_some() => second_label = Some(label(p)),
            Rule::string => argument = Some(BlockArgument::Label(label(p))),
            Rule::name => argument = Some(BlockArgument::Word(ident(p))),
            Rule::body => block_body = Some(body(p)),
            other => unreachable!("a block holds an argument and a body, not {other:?}"),
        }
    }
    Block {
        kind,
        argument,
        label: second_label,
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
    let end = match &values {
        SweepValues::List { span, .. } => span.end,
        SweepValues::Range { step, .. } => step.span.end,
    };
    let span = Span::new(span.start, end);
    Sweep { name, values, span }
}

/// `expr`: its operands and binary operators, as a tree (see
/// [`expression::build`]).
fn expr(pair: Pair<'_, Rule>) -> Expr {
    let mut operands: Vec<Operand> = Vec::new();
    let mut operators: Vec<Operator> = Vec::new();
    let mut minus_count = 0;
    let mut minus_start = None;
    for p in pair.into_inner() {
        match p.as_rule() {
            Rule::minus => {
                minus_count += 1;
                minus_start.get_or_insert(p.as_span().start());
            }
            Rule::binary_op => {
                let op = p.as_str().chars().next().unwrap_or('+');
                operators.push((op, span_of(&p)));
            }
            _ => {
                let atom = atom(p);
                let start = minus_start.take().unwrap_or(atom.span.start);
                operands.push(Operand {
                    minus_count,
                    span: Span::new(start, atom.span.end),
                    atom,
                });
                minus_count = 0;
            }
        }
    }
    expression::build(operands, &operators)
}

fn atom(pair: Pair<'_, Rule>) -> Expr {
    let span = span_of(&pair);
    let kind = match pair.as_rule() {
        Rule::number => expression::number(pair.as_str()),
        Rule::variable => ExprKind::Variable(pair.as_str().to_owned()),
        Rule::text => ExprKind::Text(label(pair).text),
        Rule::call => {
            let mut inner = meaningful(pair);
            let function = ident(next_of(&mut inner, "call"));
            let arguments = inner.map(expr).collect();
            ExprKind::Call(Box::new(Call {
                function,
                arguments,
            }))
        }
        Rule::list => ExprKind::List(meaningful(pair).map(expr).collect()),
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
        other => {
            unreachable!("an atom is a number, call, variable, bracket or list, not {other:?}")
        }
    };
    Expr { kind, span }
}
