//! Where a position stands in a file, read from its tokens alone.
//!
//! Completion runs while a file is half-typed, when it does not parse, and
//! hover must answer at once even in a file of 100 000 obstacles that the
//! worker is still compiling. Both read the text with the syntax module's
//! rough tokenizer instead of the tree: the blocks that are open at the
//! position, the properties each has written, and the two tokens before.

use crate::model::schema;
use crate::syntax::tokens::{tokens, Class, Token};
use crate::syntax::Span;

/// What a `{` opened.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Opened<'a> {
    Scenario,
    /// `KIND VARIANT? LABEL? {`: `robot point_mass`, `ellipse "big"`, `target`.
    Block {
        kind: &'a str,
        variant: Option<&'a str>,
    },
    /// `for … {`.
    Loop,
    /// A `{` after something else (a typo, or a file half-typed).
    Other,
}

/// A block open at the position: what opened it, and the names written in
/// it as `NAME = …`.
#[derive(Debug, Clone)]
pub(crate) struct Frame<'a> {
    pub opened: Opened<'a>,
    pub written: Vec<&'a str>,
}

/// One token with its text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Word<'a> {
    pub class: Class,
    pub text: &'a str,
    pub span: Span,
}

/// The state of the file just before an offset.
#[derive(Debug, Clone, Default)]
pub(crate) struct Context<'a> {
    /// The blocks open there, outermost first.
    pub frames: Vec<Frame<'a>>,
    /// The last token before the offset, and the one before it.
    pub previous: Option<Word<'a>>,
    pub before_previous: Option<Word<'a>>,
}

impl<'a> Context<'a> {
    /// The innermost open block.
    pub(crate) fn innermost(&self) -> Option<&Frame<'a>> {
        self.frames.last()
    }

    /// The block whose properties are written here: the innermost block
    /// or scenario (a loop's body holds its scenario's items).
    pub(crate) fn enclosing_block(&self) -> Option<&'static schema::Block> {
        self.frames
            .iter()
            .rev()
            .find_map(|frame| match frame.opened {
                Opened::Scenario => schema::block(schema::SCENARIO, None),
                Opened::Block { kind, variant } => schema::block(kind, variant),
                Opened::Loop | Opened::Other => None,
            })
    }

    /// The text of the last token, or "" at the start of the file.
    pub(crate) fn previous_text(&self) -> &'a str {
        self.previous.map_or("", |w| w.text)
    }
}

fn word<'a>(text: &'a str, token: Token) -> Word<'a> {
    Word {
        class: token.class,
        text: &text[token.span.start..token.span.end],
        span: token.span,
    }
}

/// The context just before byte `offset` of `text`: every token that ends
/// at or before it counts.
pub(crate) fn before<'a>(text: &'a str, offset: usize) -> Context<'a> {
    let mut context = Context::default();
    let mut pending_loop = false;
    // The token before `before_previous`: `robot` in `robot point_mass "a" {`.
    let mut third_last: Option<Word> = None;
    for token in tokens(text).take_while(|t| t.span.end <= offset) {
        let current = word(text, token);
        match current.class {
            Class::Symbol('{') => {
                let opened = if std::mem::take(&mut pending_loop) {
                    Opened::Loop
                } else {
                    opened_by(third_last, context.before_previous, context.previous)
                };
                context.frames.push(Frame {
                    opened,
                    written: Vec::new(),
                });
            }
            Class::Symbol('}') => {
                context.frames.pop();
            }
            Class::Symbol('=') => {
                if let Some(name) = assigned(context.before_previous, context.previous) {
                    if let Some(frame) = context.frames.last_mut() {
                        frame.written.push(name);
                    }
                }
            }
            Class::Word if current.text == "for" => pending_loop = true,
            _ => {}
        }
        third_last = context.before_previous;
        context.before_previous = context.previous;
        context.previous = Some(current);
    }
    context
}

/// The name a `=` assigns, given the two tokens before it: a property's,
/// not a `let`'s.
fn assigned<'a>(before_name: Option<Word<'a>>, name: Option<Word<'a>>) -> Option<&'a str> {
    let name = name.filter(|n| n.class == Class::Word)?;
    let is_let = before_name.is_some_and(|w| w.text == "let");
    (!is_let).then_some(name.text)
}

/// What a `{` after these three tokens opens.
fn opened_by<'a>(
    third_last: Option<Word<'a>>,
    before_last: Option<Word<'a>>,
    last: Option<Word<'a>>,
) -> Opened<'a> {
    let Some(last) = last else {
        return Opened::Other;
    };
    let as_word = |w: Option<Word<'a>>| w.filter(|w| w.class == Class::Word).map(|w| w.text);
    let kind_before = as_word(before_last);
    let block = match (last.class, kind_before) {
        // `robot point_mass "a" {`: a kind word, its variant, a label.
        (Class::Label, Some(variant))
            if as_word(third_last)
                .is_some_and(|kind| schema::variants(kind).contains(&variant)) =>
        {
            (as_word(third_last).unwrap_or_default(), Some(variant))
        }
        (Class::Label, Some(kind)) => (kind, None),
        (Class::Word, Some(kind)) if !schema::variants(kind).is_empty() => (kind, Some(last.text)),
        (Class::Word, _) => (last.text, None),
        _ => return Opened::Other,
    };
    match block {
        (schema::SCENARIO, None) => Opened::Scenario,
        (kind, variant) => Opened::Block { kind, variant },
    }
}

/// The names written as `NAME = …` in the block that is open at `offset`,
/// after `offset` up to its `}`.
pub(crate) fn written_after(text: &str, offset: usize) -> Vec<&str> {
    let mut depth = 0usize;
    let mut written = Vec::new();
    let mut previous: Option<Word> = None;
    let mut before_previous: Option<Word> = None;
    for token in tokens(text).skip_while(|t| t.span.start < offset) {
        match token.class {
            Class::Symbol('{') => depth += 1,
            Class::Symbol('}') if depth == 0 => break,
            Class::Symbol('}') => depth -= 1,
            Class::Symbol('=') if depth == 0 => written.extend(assigned(before_previous, previous)),
            _ => {}
        }
        before_previous = previous;
        previous = Some(word(text, token));
    }
    written
}

/// The identifier around byte `offset` (touching it on either side).
pub(crate) fn identifier_at(text: &str, offset: usize) -> Option<Span> {
    let bytes = text.as_bytes();
    let offset = offset.min(bytes.len());
    let continues = |b: &u8| b.is_ascii_alphanumeric() || *b == b'_';
    let start = offset
        - bytes[..offset]
            .iter()
            .rev()
            .take_while(|b| continues(b))
            .count();
    let end = offset + bytes[offset..].iter().take_while(|b| continues(b)).count();
    let starts_name = bytes
        .get(start)
        .is_some_and(|b| b.is_ascii_alphabetic() || *b == b'_');
    (start < end && starts_name).then_some(Span::new(start, end))
}

/// The first token at or after `offset`.
pub(crate) fn next_token(text: &str, offset: usize) -> Option<Word<'_>> {
    tokens(text)
        .find(|t| t.span.start >= offset)
        .map(|t| word(text, t))
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = "let n = 2\nscenario \"a\" {\n  d_max = 1\n  robot point_mass { start = (1, 1) # { not a brace\n    speed = 2 }\n  for i in 0..n { ellipse \"e\" { center = (i, 0) } }\n}\n";

    fn at<'a>(needle: &str) -> Context<'a> {
        let offset = FILE.find(needle).expect("the needle is in the file");
        before(FILE, offset)
    }

    #[test]
    fn open_blocks_are_named_by_their_headers() {
        let inside_robot = at("speed");
        let opened: Vec<&Opened> = inside_robot.frames.iter().map(|f| &f.opened).collect();
        assert_eq!(
            opened,
            [
                &Opened::Scenario,
                &Opened::Block {
                    kind: "robot",
                    variant: Some("point_mass")
                }
            ]
        );
        assert_eq!(inside_robot.innermost().expect("robot").written, ["start"]);
        let in_loop = at("center");
        let kinds: Vec<&Opened> = in_loop.frames.iter().map(|f| &f.opened).collect();
        assert_eq!(
            kinds,
            [
                &Opened::Scenario,
                &Opened::Loop,
                &Opened::Block {
                    kind: "ellipse",
                    variant: None
                }
            ]
        );
        assert!(at("let").frames.is_empty());
    }

    #[test]
    fn the_scenario_sees_its_own_properties_and_not_a_lets() {
        let context = at("  robot");
        assert_eq!(context.innermost().expect("scenario").written, ["d_max"]);
        assert_eq!(context.previous_text(), "1");
        let after = written_after(FILE, FILE.find("speed").expect("speed"));
        assert_eq!(after, ["speed"]);
    }

    #[test]
    fn identifiers_are_found_from_either_end() {
        let at = FILE.find("point_mass").expect("a variant");
        let span = Span::new(at, at + "point_mass".len());
        assert_eq!(identifier_at(FILE, at), Some(span));
        assert_eq!(identifier_at(FILE, span.end), Some(span));
        assert_eq!(
            identifier_at(FILE, FILE.find("2\n").expect("a number")),
            None
        );
        assert_eq!(identifier_at(FILE, FILE.len() + 5), None);
    }
}
