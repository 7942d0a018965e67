//! Document symbols: each scenario with its blocks (obstacles named by
//! their labels), loops and bindings, and the file's `let`s.

use lsp_types::{DocumentSymbol, SymbolKind};

use super::line_index::LineIndex;
use crate::syntax::ast::{self, BlockArgument, Body, Item, TopItem};
use crate::syntax::Span;

/// The outline of `file`.
pub(crate) fn of(file: &ast::File, text: &str, lines: &LineIndex) -> Vec<DocumentSymbol> {
    let outline = Outline { text, lines };
    file.items
        .iter()
        .map(|item| match item {
            TopItem::Let(binding) => outline.binding(binding),
            TopItem::Scenario(decl) => outline.symbol(
                format!("scenario \"{}\"", decl.name.text),
                SymbolKind::MODULE,
                decl.span,
                decl.name.span,
                outline.body(&decl.body),
            ),
        })
        .collect()
}

struct Outline<'a> {
    text: &'a str,
    lines: &'a LineIndex,
}

impl Outline<'_> {
    fn body(&self, body: &Body) -> Vec<DocumentSymbol> {
        body.items
            .iter()
            .filter_map(|item| self.item(item))
            .collect()
    }

    fn item(&self, item: &Item) -> Option<DocumentSymbol> {
        let symbol = match item {
            Item::Let(binding) => self.binding(binding),
            Item::Sweep(sweep) => self.symbol(
                format!("sweep {}", sweep.name.text),
                SymbolKind::VARIABLE,
                sweep.span,
                sweep.name.span,
                Vec::new(),
            ),
            Item::For(for_loop) => {
                let header = Span::new(for_loop.span.start, for_loop.body.open.start);
                let name = self.text[header.start..header.end].trim_end().to_owned();
                self.symbol(
                    name,
                    SymbolKind::NAMESPACE,
                    for_loop.span,
                    for_loop.variable.span,
                    self.body(&for_loop.body),
                )
            }
            Item::Block(block) => {
                let name = match &block.argument {
                    Some(BlockArgument::Label(label)) => {
                        format!("{} \"{}\"", block.kind.text, label.text)
                    }
                    Some(BlockArgument::Word(word)) => match &block.label {
                        Some(label) => {
                            format!("{} {} \"{}\"", block.kind.text, word.text, label.text)
                        }
                        None => format!("{} {}", block.kind.text, word.text),
                    },
                    None => block.kind.text.clone(),
                };
                self.symbol(
                    name,
                    SymbolKind::OBJECT,
                    block.span,
                    block.header_span(),
                    Vec::new(),
                )
            }
            Item::Property(_) => return None,
        };
        Some(symbol)
    }

    fn binding(&self, binding: &ast::Let) -> DocumentSymbol {
        self.symbol(
            format!("let {}", binding.name.text),
            SymbolKind::CONSTANT,
            binding.span,
            binding.name.span,
            Vec::new(),
        )
    }

    fn symbol(
        &self,
        name: String,
        kind: SymbolKind,
        span: Span,
        selection: Span,
        children: Vec<DocumentSymbol>,
    ) -> DocumentSymbol {
        #[allow(deprecated)] // `deprecated` is a field the type still requires.
        DocumentSymbol {
            name,
            detail: None,
            kind,
            tags: None,
            deprecated: None,
            range: self.lines.range(self.text, span),
            selection_range: self.lines.range(self.text, selection),
            children: (!children.is_empty()).then_some(children),
        }
    }
}
