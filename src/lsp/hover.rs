//! Hover: on a block kind, a variant (a robot kind, a solver method, a law
//! name) or a property, what the schema says of it; on a name bound by
//! `let`, `sweep` or `for`, how it is bound and, for a constant, its value.

use super::context;
use super::documents::Document;
use super::names::Binder;
use crate::model::schema::{self, Block};
use crate::model::Value;
use crate::number::Sig;
use crate::syntax::tokens::Class;
use crate::syntax::Span;

/// The markdown shown at byte `offset`, and the span it is about.
pub(crate) fn at(document: &Document, offset: usize) -> Option<(String, Span)> {
    let text = &*document.text;
    let span = context::identifier_at(text, offset)?;
    let word = &text[span.start..span.end];
    let shown = from_schema(text, span, word).or_else(|| bound_name(document, span))?;
    Some((shown, span))
}

/// What the schema says of `word` where it stands, if it names a block,
/// a variant or a property there.
fn from_schema(text: &str, span: Span, word: &str) -> Option<String> {
    let before = context::before(text, span.start);
    let next = context::next_token(text, span.end);
    let assigned = next.is_some_and(|t| t.text == "=");
    let after_let = before.previous_text() == "let";
    if assigned && !after_let {
        let owner = before.enclosing_block()?;
        let property = owner.property(word)?;
        return Some(format!(
            "**`{word}`**, a property of {}\n\n{}{}",
            owner.title(),
            schema::PROPERTY_TABLE_HEAD,
            schema::property_row(property)
        ));
    }
    let previous = before
        .previous
        .filter(|w| w.class == Class::Word)
        .map(|w| w.text);
    if let Some(block) = previous.and_then(|kind| schema::block(kind, Some(word))) {
        return Some(schema::block_markdown(block));
    }
    let is_kind = schema::blocks().any(|b| b.kind == word) && !assigned;
    if !is_kind {
        return None;
    }
    let variant = next.filter(|t| t.class == Class::Word).map(|t| t.text);
    let blocks: Vec<&Block> = match variant.and_then(|v| schema::block(word, Some(v))) {
        Some(block) => vec![block],
        None => schema::blocks().filter(|b| b.kind == word).collect(),
    };
    Some(blocks.into_iter().map(schema::block_markdown).collect())
}

/// How the name at `span` is bound, from the document's tree.
fn bound_name(document: &Document, span: Span) -> Option<String> {
    let parsed = document.parsed()?;
    let binding = &parsed.names.bindings[parsed.names.binding_at(span.start)?];
    let written = &document.text[binding.span.start..binding.span.end];
    let what = match binding.binder {
        Binder::Let => "a constant",
        Binder::Sweep => "a swept value: the scenario is run once for each",
        Binder::Loop => "a loop variable",
    };
    let mut shown = format!("```navsim\n{}\n```\n{what}", written.trim_end());
    if let Some(value) = &binding.value {
        shown += &format!(", = {}", show(value));
    }
    Some(shown)
}

fn show(value: &Value) -> String {
    let pair = |&(x, y): &(f64, f64)| format!("({}, {})", Sig(x), Sig(y));
    match value {
        Value::Number(x) => Sig(*x).to_string(),
        Value::Pair(x, y) => pair(&(*x, *y)),
        Value::Points(points) => {
            let points: Vec<String> = points.iter().map(pair).collect();
            format!("[{}]", points.join(", "))
        }
        Value::Bool(flag) => flag.to_string(),
        Value::Choice(word) => format!("\"{word}\""),
    }
}
