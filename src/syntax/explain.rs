//! From pest's error to a [`SyntaxError`]: what the grammar expected, what
//! stood there, which block is still open, and — where a common slip
//! explains the fault — a [`Hint`] or a more precise kind.

use super::nesting::{self, Scan};
use super::parser::Rule;
use super::tokens::{self, Class, Token};
use super::{Closed, Hint, Span, SyntaxError, SyntaxErrorKind};

/// The longest block header quoted in a hint (`robot point_mass`).
const HEADER_CHARS: usize = 40;

pub(super) fn explain(source: &str, error: &pest::error::Error<Rule>) -> SyntaxError {
    let offset = match error.location {
        pest::error::InputLocation::Pos(pos) => pos,
        pest::error::InputLocation::Span((start, _)) => start,
    };
    if let Some(unit_error) = misplaced_unit(source, offset) {
        return unit_error;
    }
    let positives: &[Rule] = match &error.variant {
        pest::error::ErrorVariant::ParsingError { positives, .. } => positives,
        pest::error::ErrorVariant::CustomError { .. } => &[],
    };
    let expected = expected_names(positives);
    let (found, span) = token_at(source, offset);
    let end_of_text = source.trim_end().len();
    let mut error = SyntaxError {
        kind: SyntaxErrorKind::Unexpected {
            expected: expected.clone(),
            found: found.clone(),
        },
        span,
        opened: None,
        hint: None,
    };
    if offset >= end_of_text {
        // The end of the file is shown just after its last visible
        // character, so the label has a line to stand on.
        error.span = Span::new(end_of_text, end_of_text);
        let (opened, hint) = unclosed_at_end(source);
        (error.opened, error.hint) = (opened, hint.map(Box::new));
        return error;
    }
    let closes_bracket = positives.iter().any(|r| {
        matches!(
            r,
            Rule::close_brace | Rule::close_paren | Rule::close_bracket
        )
    });
    if closes_bracket {
        error.opened = innermost_open(source, offset).map(|o| bracket_span(o.offset));
    }
    let expects = |name: &str| expected.iter().any(|e| e == name);
    error.hint = match found.as_str() {
        "`:`" if expects("`=`") => Some(Hint::ColonForEquals),
        _ if expects("`scenario`") => top_level_hint(source, offset, &found),
        _ => None,
    }
    .map(Box::new);
    error
}

/// `30 deg` (a unit apart from its number) before the fault, or `45°` at it.
fn misplaced_unit(source: &str, offset: usize) -> Option<SyntaxError> {
    let mut before = tokens::tokens(source).take_while(|t| t.span.start <= offset);
    let mut previous: [Option<Token>; 2] = [None, None];
    let mut spaced = None;
    for token in before.by_ref() {
        if let [Some(number), Some(unit)] = previous {
            let is_spaced_unit = number.class == Class::Number
                && unit.class == Class::Word
                && matches!(text(source, unit.span), "deg" | "rad")
                && text(source, Span::new(number.span.end, unit.span.start))
                    .bytes()
                    .all(|b| b == b' ' || b == b'\t')
                && token.class != Class::Symbol('=');
            if is_spaced_unit {
                spaced = Some((number, unit));
            }
        }
        if token.span.start == offset && token.class == Class::Symbol('°') {
            return match previous[1] {
                Some(number) if number.class == Class::Number => Some(SyntaxError {
                    kind: SyntaxErrorKind::DegreeSign {
                        number: text(source, number.span).to_owned(),
                    },
                    span: token.span,
                    opened: None,
                    hint: None,
                }),
                _ => None,
            };
        }
        previous = [previous[1], Some(token)];
    }
    let (number, unit) = spaced?;
    Some(SyntaxError {
        kind: SyntaxErrorKind::SpacedUnit {
            number: text(source, number.span).to_owned(),
            unit: text(source, unit.span).to_owned(),
        },
        span: unit.span,
        opened: None,
        hint: None,
    })
}

fn text(source: &str, span: Span) -> &str {
    &source[span.start..span.end]
}

fn bracket_span(offset: usize) -> Span {
    Span::new(offset, offset + 1)
}

fn innermost_open(source: &str, offset: usize) -> Option<nesting::Opener> {
    match nesting::scan(source, offset) {
        Scan::Open(open) => open.last().copied(),
        Scan::TooDeep(_) => None,
    }
}

/// The bracket to blame when the file ends inside one. For a block, its
/// indentation is the witness: a `}` first on its line and indented no
/// deeper than the block around it belongs to that outer block, so the
/// block it seems to close is the one left open.
fn unclosed_at_end(source: &str) -> (Option<Span>, Option<Hint>) {
    let Some(innermost) = innermost_open(source, source.len()) else {
        return (None, None);
    };
    if innermost.bracket != b'{' {
        return (Some(bracket_span(innermost.offset)), None);
    }
    let walk = walk_braces(source, source.len());
    let (opener, misplaced_close) = match walk.misindented {
        Some((opener, closer)) => (opener, Some(closer)),
        None => (bracket_span(innermost.offset), None),
    };
    let hint = Hint::Unclosed {
        block: header(source, opener),
        misplaced_close,
    };
    (Some(opener), Some(hint))
}

/// What the braces before `end` show.
#[derive(Default)]
struct BraceWalk {
    /// The `{` still open at `end`, outermost first.
    open: Vec<Span>,
    /// The `}` that last closed a top-level block, and that block.
    last_closed: Option<(Span, Span)>,
    /// The first `{` … `}` pair whose `}` is indented like an outer block's.
    misindented: Option<(Span, Span)>,
}

fn walk_braces(source: &str, end: usize) -> BraceWalk {
    let mut walk = BraceWalk::default();
    for token in tokens::tokens(source).take_while(|t| t.span.start < end) {
        match token.class {
            Class::Symbol('{') => walk.open.push(token.span),
            Class::Symbol('}') => {
                let Some(opener) = walk.open.pop() else {
                    continue;
                };
                let outer_indent = walk.open.last().map(|o| indentation(source, o.start));
                let closer_indent = first_on_line(source, token.span.start)
                    .then(|| indentation(source, token.span.start));
                let looks_outer = match (closer_indent, outer_indent) {
                    (Some(closer), Some(outer)) => {
                        closer <= outer && closer < indentation(source, opener.start)
                    }
                    _ => false,
                };
                if looks_outer && walk.misindented.is_none() {
                    walk.misindented = Some((opener, token.span));
                }
                if walk.open.is_empty() {
                    walk.last_closed = Some((opener, token.span));
                }
            }
            _ => {}
        }
    }
    walk
}

fn line_start(source: &str, offset: usize) -> usize {
    source[..offset].rfind('\n').map_or(0, |n| n + 1)
}

/// The width of the blanks that begin the line holding `offset`.
fn indentation(source: &str, offset: usize) -> usize {
    let line = &source[line_start(source, offset)..];
    line.len() - line.trim_start_matches([' ', '\t']).len()
}

fn first_on_line(source: &str, offset: usize) -> bool {
    source[line_start(source, offset)..offset]
        .bytes()
        .all(|b| b == b' ' || b == b'\t')
}

/// What stands before a block's `{` on its line (`robot point_mass`,
/// `scenario "a"`), shortened to [`HEADER_CHARS`].
fn header(source: &str, opener: Span) -> String {
    let before = &source[line_start(source, opener.start)..opener.start];
    let header = before.rsplit(['{', '}', ';']).next().unwrap_or("").trim();
    if header.chars().count() <= HEADER_CHARS {
        return header.to_owned();
    }
    let mut short: String = header.chars().take(HEADER_CHARS - 1).collect();
    short.push('…');
    short
}

/// At the top level, after a `}`: either that `}` closes nothing, or an
/// earlier `}` closed the scenario before what stands here.
fn top_level_hint(source: &str, offset: usize, found: &str) -> Option<Hint> {
    let walk = walk_braces(source, offset);
    if !walk.open.is_empty() {
        return None;
    }
    let closed = walk.last_closed.map(|(opener, closer)| Closed {
        block: header(source, opener),
        opener,
        closer,
    });
    match found {
        "`}`" => Some(Hint::NothingOpen {
            last_closed: closed,
        }),
        "`let`" | "`scenario`" => None,
        _ => closed.map(Hint::ClosedEarly),
    }
}

/// Human names for what the grammar would have accepted, in a fixed order
/// and without repeats.
fn expected_names(positives: &[Rule]) -> Vec<String> {
    let mut names: Vec<&'static str> = positives.iter().filter_map(|&r| human_name(r)).collect();
    if names.is_empty() {
        // pest reports nothing at the very start of a file.
        names = vec!["`let`", "`scenario`"];
    }
    if names.contains(&"`for`") {
        // Inside a body: what a user writes there is a property or a block.
        names.retain(|n| !matches!(*n, "`let`" | "`for`" | "`sweep`" | "a name"));
        names.extend(["a property", "a block"]);
    }
    if names.contains(&"an expression") {
        // The beginnings of an expression (a list's `[` among them), said once.
        names.retain(|n| !matches!(*n, "a name" | "`(`" | "`[`"));
    }
    if names.contains(&"`=`") && names.contains(&"`{`") {
        // After a name in a body: `name = value` or `name … { … }`.
        names = vec!["`=`", "`{`"];
    }
    names.sort_by_key(|name| EXPECTATION_ORDER.iter().position(|n| n == name));
    names.dedup();
    names.into_iter().map(str::to_owned).collect()
}

/// The order in which expectations are listed, most useful first.
const EXPECTATION_ORDER: &[&str] = &[
    "a property",
    "a block",
    "`let`",
    "`scenario`",
    "`for`",
    "`sweep`",
    "a name",
    "a label in double quotes",
    "an expression",
    "an operator",
    "`=`",
    "`{`",
    "`}`",
    "`(`",
    "`)`",
    "`[`",
    "`]`",
    "`,`",
    "`..`",
    "`step`",
    "`in`",
    "a closing `\"`",
    "the end of the file",
];

fn human_name(rule: Rule) -> Option<&'static str> {
    Some(match rule {
        Rule::property => "a property",
        Rule::block => "a block",
        Rule::let_binding | Rule::kw_let => "`let`",
        Rule::scenario | Rule::kw_scenario => "`scenario`",
        Rule::for_loop | Rule::kw_for => "`for`",
        Rule::sweep | Rule::kw_sweep => "`sweep`",
        Rule::name => "a name",
        Rule::string | Rule::quote => "a label in double quotes",
        Rule::expr
        | Rule::text
        | Rule::text_quote
        | Rule::call
        | Rule::variable
        | Rule::parenthesised
        | Rule::list
        | Rule::number
        | Rule::minus => "an expression",
        Rule::binary_op => "an operator",
        Rule::equals => "`=`",
        Rule::open_brace | Rule::body => "`{`",
        Rule::close_brace => "`}`",
        Rule::open_paren => "`(`",
        Rule::close_paren => "`)`",
        Rule::open_bracket | Rule::sweep_list => "`[`",
        Rule::close_bracket => "`]`",
        Rule::comma => "`,`",
        Rule::range_dots => "`..`",
        Rule::kw_step => "`step`",
        Rule::kw_in => "`in`",
        Rule::closing_quote => "a closing `\"`",
        Rule::EOI => "the end of the file",
        _ => return None,
    })
}

/// What stands at `offset`, for "found …", and its span: a whole word or
/// number, one other character, or the end of the line or file.
fn token_at(source: &str, offset: usize) -> (String, Span) {
    let rest = &source[offset..];
    let Some(first) = rest.chars().next() else {
        return ("the end of the file".to_owned(), Span::new(offset, offset));
    };
    if first == '\n' || first == '\r' {
        return ("the end of the line".to_owned(), Span::new(offset, offset));
    }
    let word_len = if first.is_ascii_alphanumeric() || first == '_' {
        rest.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '.'))
            .unwrap_or(rest.len())
    } else {
        first.len_utf8()
    };
    let word = &rest[..word_len];
    (format!("`{word}`"), Span::new(offset, offset + word_len))
}
