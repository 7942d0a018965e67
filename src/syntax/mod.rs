//! The pest grammar (`grammar/navsim.pest`) and the syntax tree with spans.
//!
//! [`parse`] turns the text of a file into an [`ast::File`] or one
//! [`SyntaxError`]: a syntax error stops the file, because what follows it
//! can't be trusted. Everything else (unknown names, types, ranges) is left
//! to the model, which can report many errors at once. This module imports
//! nothing from the model: [`Span`] lives here, and the model renders a
//! [`SyntaxError`] into a diagnostic.
//!
//! ```text
//! text → nesting pre-scan → reader (fast path, same tree) → File
//!                              └ gives up → pest → builder → File
//!                                             └ fails → explain → SyntaxError
//! ```

pub mod ast;
mod explain;
mod expression;
mod nesting;
mod parser;
mod reader;
mod span;
pub(crate) mod tokens;

use pest::Parser as _;

#[cfg(test)]
pub(crate) use reader::tests as generators;

pub use nesting::MAX_NESTING;
pub use span::Span;
pub(crate) use tokens::{name_end, numeral_end};

use nesting::Scan;
use parser::{NavParser, Rule};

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
    /// A unit apart from its number (`30 deg`); the span is the unit's.
    SpacedUnit { number: String, unit: String },
    /// A degree sign after a number (`45°`); the span is the sign's.
    DegreeSign { number: String },
}

/// A syntax error at `span`; `opened` is the bracket that is still open
/// there, when the error is about closing it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SyntaxError {
    pub kind: SyntaxErrorKind,
    pub span: Span,
    pub opened: Option<Span>,
    /// A likely cause, when the text around the fault shows one (boxed:
    /// most errors have none, and the error stays small to return).
    pub hint: Option<Box<Hint>>,
}

/// A likely cause of an [`SyntaxErrorKind::Unexpected`] error.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Hint {
    /// `start: (1, 1)` instead of `start = (1, 1)`.
    ColonForEquals,
    /// A `}` at the top level, where no block is open; `last_closed` is the
    /// block closed last before it.
    NothingOpen { last_closed: Option<Closed> },
    /// Body text at the top level: this `}` closed its block before it.
    ClosedEarly(Closed),
    /// The file ends inside `block` (whose `{` is the error's `opened`);
    /// `misplaced_close` is a `}` that seems to close it but, by its
    /// indentation, belongs to an outer block.
    Unclosed {
        block: String,
        misplaced_close: Option<Span>,
    },
}

/// A block and the `}` that closed it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Closed {
    /// The text before its `{` on that line, e.g. `scenario "a"`.
    pub block: String,
    pub opener: Span,
    pub closer: Span,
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
    parse_rule(source, Rule::file, parser::file)
}

/// Parses one expression alone (the value of a `--set`).
pub fn parse_expression(source: &str) -> Result<ast::Expr, SyntaxError> {
    bound_nesting(source)?;
    parse_rule(source, Rule::standalone_expr, parser::standalone_expr)
}

/// Parses a block without its kind word (the text of a `--law`): the
/// variant, then optionally its body.
pub fn parse_variant_spec(source: &str) -> Result<ast::VariantSpec, SyntaxError> {
    bound_nesting(source)?;
    parse_rule(source, Rule::standalone_variant, parser::standalone_variant)
}

/// Parses `source` (nesting already bounded) as `rule` and builds the tree
/// with `build`, or explains why it does not parse.
fn parse_rule<T>(
    source: &str,
    rule: Rule,
    build: fn(pest::iterators::Pair<'_, Rule>) -> T,
) -> Result<T, SyntaxError> {
    match NavParser::parse(rule, source) {
        Ok(mut pairs) => Ok(build(
            pairs.next().expect("a successful parse yields one pair"),
        )),
        Err(error) => Err(explain::explain(source, &error)),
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
            hint: None,
        }),
        Scan::Open(_) => Ok(()),
    }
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
