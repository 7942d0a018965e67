//! Hover: on a block kind, a variant (a robot kind, a solver method, a law
//! name) or a property, what the schema says of it (and, for a position or
//! an angle that may move, that it may depend on the time `t`); on a name
//! bound by `let`, `sweep` or `for`, how it is bound and, for a constant,
//! its value; on `t` in a value that may move, what `t` is.

use super::context::{self, Opened};
use super::documents::Document;
use super::names::Binder;
use crate::model::schema::{self, Block};
use crate::model::{may_move, Value, MOVING_PROPERTIES_TEXT};
use crate::number::Sig;
use crate::syntax::tokens::Class;
use crate::syntax::Span;

/// The markdown shown at byte `offset`, and the span it is about.
pub(crate) fn at(document: &Document, offset: usize) -> Option<(String, Span)> {
    let text = &*document.text;
    let span = context::identifier_at(text, offset)?;
    let word = &text[span.start..span.end];
    let shown = from_schema(text, span, word)
        .or_else(|| bound_name(document, span))
        .or_else(|| time(text, span, word))?;
    Some((shown, span))
}

/// What a hover on a property that may move, and on its `t`, adds.
fn moving_note() -> String {
    format!(
        "May depend on the simulation time `t`, e.g. `center = (10, -2 + 1.2*t)` or \
         `angle = 0.15*t`: the obstacle moves (docs/language.md, *Moving obstacles*). \
         Only these may: {MOVING_PROPERTIES_TEXT}; a `t` anywhere else is the error \
         `navsim::only_positions_move`."
    )
}

/// On `t` (not bound by a `let`, `sweep` or `for`) in the value of a
/// property that may move: the simulation time.
fn time(text: &str, span: Span, word: &str) -> Option<String> {
    if word != "t" {
        return None;
    }
    let before = context::before(text, span.start);
    let frame = before.innermost()?;
    let Opened::Block { kind, .. } = frame.opened else {
        return None;
    };
    let property = frame.written.last()?;
    may_move(kind, property).then(|| {
        format!(
            "**`t`**, the simulation time, here in the `{property}` of this `{kind}`\n\n{}",
            moving_note()
        )
    })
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
        let moves = match may_move(owner.kind, word) {
            true => format!("\n{}", moving_note()),
            false => String::new(),
        };
        return Some(format!(
            "**`{word}`**, a property of {}\n\n{}{}{moves}",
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

#[cfg(test)]
mod tests {
    use super::*;

    const MOVING: &str = "scenario \"s\" {\n  robot point_mass { start = (0, 0) }\n  target { center = (9, 9) }\n  ellipse { center = (4 + 0.5*t, 4)  axes = (1, 2)  angle = t }\n  segment { from = (1, 6)  to = (3, 6 + t)  width = 0.1 }\n}\n";

    /// The hover at the first character of the `nth` match of `needle`.
    fn hover(text: &str, needle: &str, nth: usize) -> String {
        let offset = text.match_indices(needle).nth(nth).expect("the needle").0;
        let document = Document::new(1, text.to_owned());
        at(&document, offset)
            .map(|(shown, _)| shown)
            .unwrap_or_default()
    }

    #[test]
    fn a_property_that_may_move_says_so_and_others_do_not() {
        for (needle, nth) in [("center", 1), ("angle", 0), ("to", 0)] {
            let shown = hover(MOVING, needle, nth);
            assert!(shown.contains("simulation time `t`"), "{needle}: {shown}");
            assert!(shown.contains("only_positions_move"), "{needle}: {shown}");
        }
        for (needle, nth) in [("axes", 0), ("width", 0), ("start", 0), ("center", 0)] {
            let shown = hover(MOVING, needle, nth);
            assert!(
                !shown.is_empty() && !shown.contains("simulation time"),
                "{needle}: {shown}"
            );
        }
    }

    /// The schema's docs, which the tables of docs/language.md and every
    /// hover show, mention `t` exactly for the properties that may move.
    #[test]
    fn the_schema_says_which_properties_may_depend_on_t() {
        for block in schema::blocks() {
            for property in block.properties {
                assert_eq!(
                    property
                        .doc
                        .contains("may depend on the simulation time `t`"),
                    may_move(block.kind, property.name),
                    "{} {}",
                    block.kind,
                    property.name
                );
            }
        }
    }

    #[test]
    fn t_in_a_moving_value_is_the_time_and_a_bound_t_is_the_binding() {
        let shown = hover(MOVING, "t,", 0);
        assert!(
            shown.contains("**`t`**, the simulation time, here in the `center` of this `ellipse`"),
            "{shown}"
        );
        let shown = hover(MOVING, "t)", 0);
        assert!(
            shown.contains("here in the `to` of this `segment`"),
            "{shown}"
        );
        let bound = "let t = 2\nscenario \"s\" {\n  robot point_mass { start = (0, 0) }\n  target { center = (9, 9) }\n  circle { center = (t, 4)  radius = 1 }\n}\n";
        let shown = hover(bound, "t, 4", 0);
        assert!(
            shown.contains("let t = 2") && !shown.contains("simulation time"),
            "{shown}"
        );
    }
}
