//! The open documents: each version's text, its line index, and its
//! syntax tree with the names it binds, parsed when a request first needs
//! them.

use std::cell::OnceCell;
use std::sync::Arc;

use lsp_types::TextDocumentContentChangeEvent;

use super::line_index::LineIndex;
use super::names::Names;
use crate::syntax::{self, ast};

/// One open document.
#[derive(Debug)]
pub(crate) struct Document {
    pub version: i32,
    pub text: Arc<str>,
    pub lines: Arc<LineIndex>,
    parsed: OnceCell<Option<Arc<Parsed>>>,
}

/// A version that parses: its tree and the names it binds.
#[derive(Debug)]
pub(crate) struct Parsed {
    pub file: ast::File,
    pub names: Names,
}

impl Document {
    pub(crate) fn new(version: i32, text: String) -> Self {
        Document {
            version,
            lines: Arc::new(LineIndex::new(&text)),
            text: Arc::from(text),
            parsed: OnceCell::new(),
        }
    }

    /// Applies `changes` in order (each a range replaced, or the whole
    /// text) and takes `version`.
    pub(crate) fn change(&mut self, version: i32, changes: Vec<TextDocumentContentChangeEvent>) {
        let mut text = self.text.to_string();
        let mut lines = LineIndex::new(&text);
        for change in changes {
            match change.range {
                Some(range) => {
                    let span = lines.span(&text, range);
                    text.replace_range(span.start..span.end, &change.text);
                }
                None => text = change.text,
            }
            lines = LineIndex::new(&text);
        }
        *self = Document {
            version,
            lines: Arc::new(lines),
            text: Arc::from(text),
            parsed: OnceCell::new(),
        };
    }

    /// The tree and names of this version, `None` when it does not parse.
    pub(crate) fn parsed(&self) -> Option<Arc<Parsed>> {
        self.parsed
            .get_or_init(|| {
                let file = syntax::parse(&self.text).ok()?;
                let names = Names::of(&file);
                Some(Arc::new(Parsed { file, names }))
            })
            .clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lsp_types::{Position, Range};

    fn edit(range: Option<Range>, text: &str) -> TextDocumentContentChangeEvent {
        TextDocumentContentChangeEvent {
            range,
            range_length: None,
            text: text.to_owned(),
        }
    }

    #[test]
    fn edits_apply_in_order_at_utf16_positions() {
        let mut document = Document::new(1, "# é𝜅\nlet x = 1\n".to_owned());
        let after_kappa = Range::new(Position::new(0, 5), Position::new(0, 5));
        let the_one = Range::new(Position::new(1, 8), Position::new(1, 9));
        document.change(
            2,
            vec![edit(Some(after_kappa), "!"), edit(Some(the_one), "22")],
        );
        assert_eq!(&*document.text, "# é𝜅!\nlet x = 22\n");
        assert_eq!(document.version, 2);
        document.change(3, vec![edit(None, "let y = 3")]);
        assert_eq!(&*document.text, "let y = 3");
        assert!(document.parsed().is_some());
    }
}
