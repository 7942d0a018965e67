//! The pest grammar (`grammar/navsim.pest`) and the syntax tree with spans.
//!
//! [`parse`] turns the text of a file into an [`ast::File`] or one
//! [`SyntaxError`]: a syntax error stops the file, because what follows it
//! can't be trusted. Everything else (unknown names, types, ranges) is left
//! to `crate::model`, which can report many errors at once.
//!
//! ```text
//! text → nesting pre-scan → reader (fast path, same tree) ─────────────→ File
//!                              └ gives up → pest, fast grammar → builder → File
//!                                             └ fails → pest, named grammar → SyntaxError
//! ```

pub mod ast;
mod expression;
mod nesting;
mod parser;
mod reader;

use pest::Parser as _;

pub use nesting::MAX_NESTING;

use crate::model::Span;
use nesting::Scan;
use parser::named::{NamedParser, Rule};
use parser::NavParser;

/// Why a file could not be parsed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SyntaxErrorKind {
    /// The grammar expected one of these (human names, e.g. "`}`", "a property").
    Unexpected {
        expected: Vec<String>,
        found: String,
    },
    /// Brackets nested deeper than [`MAX_NESTING`].
    TooDeep,
}

/// A syntax error at `span`; `opened` is the bracket that is still open
/// there, when the error is about closing it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SyntaxError {
    pub kind: SyntaxErrorKind,
    pub span: Span,
    pub opened: Option<Span>,
}

/// Parses a whole file: with the hand-written reader (`reader.rs`) when it can,
/// with pest otherwise (see the module docs). Both give the same tree.
pub fn parse(source: &str) -> Result<ast::File, SyntaxError> {
    bound_nesting(source)?;
    match reader::read(source) {
        Some(file) => Ok(file),
        None => parse_with_pest(source),
    }
}

/// For `fuzz/` (cargo-fuzz builds with `--cfg fuzzing`): panics if the
/// reader gives a tree and pest a different one.
#[cfg(fuzzing)]
pub fn assert_reader_agrees_with_pest(source: &str) {
    if bound_nesting(source).is_ok() {
        if let Some(tree) = reader::read(source) {
            assert_eq!(Ok(tree), parse_with_pest(source));
        }
    }
}

/// [`parse`] without the reader: pest alone, on text whose nesting
/// [`bound_nesting`] has already accepted.
fn parse_with_pest(source: &str) -> Result<ast::File, SyntaxError> {
    parse_rule(source, (parser::Rule::file, Rule::file), parser::file)
}

/// Parses one expression alone (the value of a `--set`).
pub fn parse_expression(source: &str) -> Result<ast::Expr, SyntaxError> {
    bound_nesting(source)?;
    parse_rule(
        source,
        (parser::Rule::standalone_expr, Rule::standalone_expr),
        parser::standalone_expr,
    )
}

/// Parses `source` (nesting already bounded) as `rule` (the same rule of
/// the fast and of the named grammar) and builds the tree with `build`.
/// Only a failed parse is repeated with the named grammar, whose error
/// names the punctuation it expected.
fn parse_rule<T>(
    source: &str,
    (rule, named_rule): (parser::Rule, Rule),
    build: fn(pest::iterators::Pair<'_, parser::Rule>) -> T,
) -> Result<T, SyntaxError> {
    match NavParser::parse(rule, source) {
        Ok(mut pairs) => Ok(build(
            pairs.next().expect("a successful parse yields one pair"),
        )),
        Err(_) => match NamedParser::parse(named_rule, source) {
            Err(error) => Err(syntax_error(source, &error)),
            Ok(_) => unreachable!("silent punctuation does not change the language"),
        },
    }
}

/// Refuses brackets nested deeper than [`MAX_NESTING`], before any
/// recursive parser sees them.
fn bound_nesting(source: &str) -> Result<(), SyntaxError> {
    match nesting::scan(source, source.len()) {
        Scan::TooDeep(span) => Err(SyntaxError {
            kind: SyntaxErrorKind::TooDeep,
            span,
            opened: None,
        }),
        Scan::Open(_) => Ok(()),
    }
}

fn syntax_error(source: &str, error: &pest::error::Error<Rule>) -> SyntaxError {
    let offset = match error.location {
        pest::error::InputLocation::Pos(pos) => pos,
        pest::error::InputLocation::Span((start, _)) => start,
    };
    let positives: &[Rule] = match &error.variant {
        pest::error::ErrorVariant::ParsingError { positives, .. } => positives,
        pest::error::ErrorVariant::CustomError { .. } => &[],
    };
    let expected = expected_names(positives);
    let (found, span) = token_at(source, offset);
    // The end of the file is shown just after its last visible character,
    // so the label has a line to stand on.
    let span = if offset >= source.trim_end().len() {
        let end = source.trim_end().len();
        Span::new(end, end)
    } else {
        span
    };
    let closes_bracket = positives.iter().any(|r| {
        matches!(
            r,
            Rule::close_brace | Rule::close_paren | Rule::close_bracket
        )
    });
    let opened = if closes_bracket || offset == source.len() {
        innermost_open_bracket(source, offset)
    } else {
        None
    };
    SyntaxError {
        kind: SyntaxErrorKind::Unexpected { expected, found },
        span,
        opened,
    }
}

fn innermost_open_bracket(source: &str, offset: usize) -> Option<Span> {
    match nesting::scan(source, offset) {
        Scan::Open(open) => open.last().map(|o| Span::new(o.offset, o.offset + 1)),
        Scan::TooDeep(_) => None,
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
        // The beginnings of an expression, said once.
        names.retain(|n| !matches!(*n, "a name" | "`(`"));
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
        | Rule::call
        | Rule::variable
        | Rule::parenthesised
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
/// number, one other character, or the end of the file.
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

#[cfg(test)]
mod tests {
    use super::*;

    fn error_of(source: &str) -> SyntaxError {
        parse(source).expect_err("source should not parse")
    }

    #[test]
    fn an_unclosed_brace_is_reported_where_it_opened() {
        let error = error_of("scenario \"a\" {\n  d_max = 1\n");
        assert_eq!(error.opened, Some(Span::new(13, 14)));
    }

    #[test]
    fn deep_parentheses_are_refused_without_recursion() {
        let source = format!("let x = {}1", "(".repeat(100_000));
        assert_eq!(error_of(&source).kind, SyntaxErrorKind::TooDeep);
    }

    #[test]
    fn long_operator_chains_parse_flat() {
        let source = format!("let x = 1{}", " + 1".repeat(100_000));
        let file = parse(&source).expect("a long sum is valid");
        assert_eq!(file.items.len(), 1);
    }
}
