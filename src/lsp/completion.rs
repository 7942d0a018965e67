//! Completion in context: at the top of a file, `let` and `scenario`; in
//! a scenario (or a loop in one), the block kinds, `let`, `for`, `sweep`
//! and the scenario's properties not yet written; in a block, its
//! properties not yet written; after `robot`, `solver` or `law`, their
//! variants (robot kinds, solver methods, law names); after a property
//! that takes a word (or `true`/`false`), its words.

use lsp_types::{CompletionItem, CompletionItemKind, Documentation, MarkupContent, MarkupKind};

use super::context::{self, Context, Opened};
use crate::model::schema::{self, Property, ValueType};
use crate::syntax::tokens::Class;
use crate::syntax::Span;

/// The keywords that start an item in a scenario.
const SCENARIO_KEYWORDS: &[&str] = &["let", "for", "sweep"];

/// What to offer at byte `offset` of `text`.
pub(crate) fn at(text: &str, offset: usize) -> Vec<CompletionItem> {
    // The word being typed, if any: what is written before it and after it
    // counts, not the word itself.
    let typed = context::identifier_at(text, offset).unwrap_or(Span::new(offset, offset));
    let before = context::before(text, typed.start);
    if let Some(items) = after_kind(&before).or_else(|| after_equals(&before)) {
        return items;
    }
    if before.previous_text() == "=" || is_binding_name(&before) {
        return Vec::new();
    }
    match before.innermost().map(|frame| &frame.opened) {
        None => keywords(&["let", "scenario"]),
        Some(Opened::Scenario | Opened::Loop) => in_scenario(text, typed.end, &before),
        Some(Opened::Block { kind, variant }) => match schema::block(kind, *variant) {
            Some(block) => unwritten(block.properties, text, typed.end, &before),
            None => Vec::new(),
        },
        Some(Opened::Other) => Vec::new(),
    }
}

/// The variants of the kind word just before, if it is one with variants.
fn after_kind(before: &Context) -> Option<Vec<CompletionItem>> {
    let kind = before.previous.filter(|w| w.class == Class::Word)?.text;
    let value_before = before.before_previous.is_some_and(|w| w.text == "=");
    let variants = schema::variants(kind);
    if variants.is_empty() || value_before {
        return None;
    }
    let items = variants
        .into_iter()
        .filter_map(|variant| schema::block(kind, Some(variant)))
        .map(|block| {
            let variant = block.variant().unwrap_or_default();
            item(
                variant,
                CompletionItemKind::ENUM_MEMBER,
                &schema::block_markdown(block),
            )
        })
        .collect();
    Some(items)
}

/// The words of a property that takes one, right after its `=`.
fn after_equals(before: &Context) -> Option<Vec<CompletionItem>> {
    if before.previous_text() != "=" {
        return None;
    }
    let name = before.before_previous?.text;
    let block = before.enclosing_block()?;
    let words: Vec<String> = match block.property(name)?.value_type {
        ValueType::Choice(words) => words.iter().map(|w| format!("\"{w}\"")).collect(),
        ValueType::Bool => vec!["true".to_owned(), "false".to_owned()],
        ValueType::Number | ValueType::Pair if crate::model::may_move(block.kind, name) => {
            let docs = "the simulation time: a position or an angle may depend on it (`navsim::only_positions_move` anywhere else)";
            return Some(vec![item("t", CompletionItemKind::VARIABLE, docs)]);
        }
        ValueType::Number | ValueType::Pair | ValueType::Points => return None,
    };
    let items = words
        .iter()
        .map(|word| item(word, CompletionItemKind::VALUE, ""))
        .collect();
    Some(items)
}

/// Whether the position is the name of a new binding (`let |`).
fn is_binding_name(before: &Context) -> bool {
    matches!(before.previous_text(), "let" | "for" | "sweep")
}

fn in_scenario(text: &str, after: usize, before: &Context) -> Vec<CompletionItem> {
    let mut items: Vec<CompletionItem> = schema::scenario_block_kinds()
        .into_iter()
        .map(|kind| {
            let docs: String = schema::blocks()
                .filter(|b| b.kind == kind)
                .map(schema::block_markdown)
                .collect();
            item(kind, CompletionItemKind::STRUCT, &docs)
        })
        .collect();
    let directly_in_scenario = before
        .innermost()
        .is_some_and(|f| f.opened == Opened::Scenario);
    let keywords_here = if directly_in_scenario {
        SCENARIO_KEYWORDS
    } else {
        &SCENARIO_KEYWORDS[..2]
    };
    items.extend(keywords(keywords_here));
    // A loop's body repeats: a scenario property written in it would be
    // written twice.
    if let Some(scenario) = schema::block(schema::SCENARIO, None).filter(|_| directly_in_scenario) {
        items.extend(unwritten(scenario.properties, text, after, before));
    }
    items
}

/// The properties of `properties` the open block has not written, before
/// the position's context or from `after` on.
fn unwritten(
    properties: &[Property],
    text: &str,
    after: usize,
    before: &Context,
) -> Vec<CompletionItem> {
    let written_before = before.innermost().map_or(&[][..], |f| &f.written[..]);
    let written_after = context::written_after(text, after);
    properties
        .iter()
        .filter(|p| !written_before.contains(&p.name) && !written_after.contains(&p.name))
        .map(|p| {
            let docs = format!("{}{}", schema::PROPERTY_TABLE_HEAD, schema::property_row(p));
            item(p.name, CompletionItemKind::PROPERTY, &docs)
        })
        .collect()
}

fn keywords(words: &[&str]) -> Vec<CompletionItem> {
    words
        .iter()
        .map(|w| item(w, CompletionItemKind::KEYWORD, ""))
        .collect()
}

fn item(label: &str, kind: CompletionItemKind, markdown: &str) -> CompletionItem {
    CompletionItem {
        label: label.to_owned(),
        kind: Some(kind),
        documentation: (!markdown.is_empty()).then(|| {
            Documentation::MarkupContent(MarkupContent {
                kind: MarkupKind::Markdown,
                value: markdown.to_owned(),
            })
        }),
        ..CompletionItem::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(text_with_cursor: &str) -> Vec<String> {
        let offset = text_with_cursor.find('|').expect("a cursor");
        let text = text_with_cursor.replace('|', "");
        at(&text, offset).into_iter().map(|i| i.label).collect()
    }

    #[test]
    fn a_block_offers_the_properties_it_has_not_written() {
        let offered = labels("scenario \"a\" { robot point_mass { speed = 1 | radius = 0 } }");
        assert_eq!(offered, ["start"]);
        let offered = labels("scenario \"a\" { solver dopri5 { rt| } }");
        assert_eq!(offered, ["rtol", "atol", "t_max", "tolerance"]);
    }

    #[test]
    fn after_a_kind_word_come_its_variants() {
        assert_eq!(
            labels("scenario \"a\" { robot | }"),
            ["point_mass", "rp_arm"]
        );
        assert_eq!(labels("scenario \"a\" { solver r| }"), ["rk4", "dopri5"]);
        assert_eq!(
            labels("scenario \"a\" { law | }"),
            ["paper", "apf", "cbf", "navigation"]
        );
    }

    #[test]
    fn a_scenario_offers_block_kinds_keywords_and_its_properties() {
        let offered = labels("scenario \"a\" { target { center = (1, 1) } | }");
        for expected in [
            "robot", "ellipse", "circle", "law", "let", "for", "sweep", "d_max",
        ] {
            assert!(
                offered.contains(&expected.to_owned()),
                "{expected} in {offered:?}"
            );
        }
        let in_loop = labels("scenario \"a\" { d_max = 1 for i in 0..2 { | } }");
        assert!(!in_loop.contains(&"sweep".to_owned()) && !in_loop.contains(&"d_max".to_owned()));
        assert_eq!(labels("|"), ["let", "scenario"]);
    }

    #[test]
    fn a_position_that_may_move_offers_the_time() {
        let text = "scenario \"a\" {\n  circle { center = | }\n}";
        assert_eq!(labels(text), vec!["t"]);
        let text = "scenario \"a\" {\n  circle { radius = | }\n}";
        assert!(labels(text).is_empty());
    }

    #[test]
    fn a_word_valued_property_offers_its_words_and_names_offer_nothing() {
        assert_eq!(
            labels("scenario \"a\" { law paper { turn = | } }"),
            ["\"centre\"", "\"gradient\""]
        );
        assert!(labels("scenario \"a\" { let | }").is_empty());
        assert!(labels("scenario \"a\" { d_max = | }").is_empty());
    }
}
