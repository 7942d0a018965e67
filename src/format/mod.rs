//! The formatter: the text of a `.nav` file → the same file in the one
//! canonical layout (docs/language.md, "Formatting").
//!
//! ```text
//! text → syntax::parse (the tree: where items and bodies are)
//!      → lexer (every token, comments included)
//!      → printer (lines: indentation, one item per line or one body on a line)
//!      → lines::render (columns and comments lined up → text)
//! ```
//!
//! It works from the tokens of the source, not from the tree alone, since
//! the tree holds no comments, no brackets that only group, and numbers
//! as values rather than as written. So every comment stays where it was,
//! and every number, name and label keeps its exact text; only blanks,
//! line breaks and separators change. `navsim fmt`, the language server,
//! `gen` and `explore` all write through [`format_source`].

mod lexer;
mod lines;
mod printer;

use crate::syntax::{self, SyntaxError};

/// `source` in the canonical layout, or the syntax error the compiler
/// reports for it (a file that does not parse is not formatted).
pub fn format_source(source: &str) -> Result<String, SyntaxError> {
    let file = syntax::parse(source)?;
    let lines = printer::Printer::new(source, lexer::lex(source)).file(&file);
    Ok(lines::render(source, lines))
}
