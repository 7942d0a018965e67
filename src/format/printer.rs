//! Lays a parsed file out as [`Line`]s: the syntax tree says where items
//! and bodies begin and end, the tokens give the text, comments included.
//!
//! Every token is printed exactly once, in source order, except the
//! separators (`,` and `;` between items, a trailing `,` in a list), which
//! the grammar treats as blanks. A cursor walks the tokens; each item
//! prints the tokens up to its end, each body its braces.

use super::lexer::{Kind, Token};
use super::lines::{Key, Line};
use crate::syntax::ast::{self, Body, Item, TopItem};
use crate::syntax::Span;

/// What the last printed token was, for the blank before the next one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    /// A name or a function: a `(` right after it opens a call.
    Name,
    /// A number, string, `)` or `]`: a `-` after it subtracts.
    Operand,
    /// `in` or `step` inside a loop or sweep: a `(` after it is a bracket,
    /// a `-` a sign.
    Keyword,
    /// `(` or `[`.
    Opener,
    /// A unary minus.
    Sign,
    /// `..`.
    Dots,
    /// Anything else: `=`, an operator, `,`, a brace.
    Other,
}

pub(super) struct Printer<'s> {
    source: &'s str,
    tokens: Vec<Token>,
    /// Indices of the tokens that are the keywords `in` and `step` (a name
    /// may be spelt like them, so only the tree can tell).
    keywords: Vec<usize>,
    /// The next token to print.
    next: usize,
    previous: Option<Role>,
    lines: Vec<Line>,
    /// The lists being printed one element per line (their `[` and `]` are
    /// on different lines in the source), innermost last.
    open_lists: Vec<OpenList>,
    /// How deep the brackets around the next token are.
    nesting: usize,
    /// The depth of the line the next token starts, when a list element or
    /// a list's `]` must begin one.
    line_break: Option<usize>,
}

/// A list laid out one element per line.
#[derive(Debug, Clone, Copy)]
struct OpenList {
    /// The index of its `]`.
    close: usize,
    /// The bracket nesting inside it: a `,` at this nesting ends an element.
    nesting: usize,
}

impl<'s> Printer<'s> {
    pub(super) fn new(source: &'s str, tokens: Vec<Token>) -> Self {
        Printer {
            source,
            tokens,
            keywords: Vec::new(),
            next: 0,
            previous: None,
            lines: Vec::new(),
            open_lists: Vec::new(),
            nesting: 0,
            line_break: None,
        }
    }

    /// The lines of `file`, whose text `source` is.
    pub(super) fn file(mut self, file: &ast::File) -> Vec<Line> {
        for item in &file.items {
            let start = match item {
                TopItem::Let(binding) => binding.span.start,
                TopItem::Scenario(scenario) => scenario.span.start,
            };
            self.item_on_its_line(start, 0, 0, |printer| {
                match item {
                    TopItem::Let(binding) => printer.inline_until(binding.span.end, 0),
                    TopItem::Scenario(scenario) => {
                        printer.inline_until(scenario.body.open.start, 0);
                        printer.body(&scenario.body, scenario.span.end - 1, 0);
                    }
                }
                None
            });
        }
        self.gap(self.source.len(), 0, 0);
        self.lines
    }

    /// Prints an item of a body laid out on lines (the file's own lines at
    /// `depth` 0): the comments before it, then the item on a new line. A
    /// line that holds the whole item gets the [`Key`] `print` returns.
    fn item_on_its_line(
        &mut self,
        start: usize,
        depth: usize,
        body_start: usize,
        print: impl FnOnce(&mut Self) -> Option<Key>,
    ) {
        self.gap(start, depth, body_start);
        let blank = self.lines.len() > body_start && self.blank_line_before_next();
        self.lines.push(Line::new(depth, blank));
        let first = self.lines.len() - 1;
        let key = print(self);
        if self.lines.len() - 1 == first {
            self.lines[first].key = key;
        }
    }

    /// One item, from its first token to its last, onto the current line.
    fn item(&mut self, item: &Item, depth: usize) -> Option<Key> {
        match item {
            Item::Property(property) => {
                self.inline_until(property.name.span.end, depth);
                self.stop();
                self.inline_until(property.span.end, depth);
                Some(Key::Property)
            }
            Item::Let(binding) => {
                self.inline_until(binding.span.end, depth);
                None
            }
            Item::Sweep(sweep) => {
                self.mark_keyword_after(sweep.name.span.end);
                if let ast::SweepValues::Range { step, .. } = &sweep.values {
                    self.mark_keyword_before(step.span.start);
                }
                self.inline_until(sweep.span.end, depth);
                None
            }
            Item::For(for_loop) => {
                self.mark_keyword_after(for_loop.variable.span.end);
                self.inline_until(for_loop.body.open.start, depth);
                self.body(&for_loop.body, for_loop.span.end - 1, depth);
                None
            }
            Item::Block(block) => {
                self.inline_until(block.body.open.start, depth);
                self.stop();
                let cells = self.body(&block.body, block.span.end - 1, depth)?;
                Some(Key::Row(format!("{} {cells}", block.kind.text)))
            }
        }
    }

    /// A body from its `{` (the next token) to its `}` at `close`: on one
    /// line when it is on one line in the source (or empty), else one item
    /// per line. For a body on one line whose items are all properties,
    /// their names, which make the line a row of a table.
    fn body(&mut self, body: &Body, close: usize, depth: usize) -> Option<String> {
        let open = self.next;
        let close_index = self.index_at(close);
        let inside = &self.tokens[open + 1..close_index];
        let on_one_line = self.tokens[open].line == self.tokens[close_index].line
            || (body.items.is_empty() && inside.iter().all(|t| t.kind != Kind::Comment));
        // After a comment that ended the header, the `{` opens a line of
        // its own at the block's depth.
        let line = self.current();
        let opening = if line.text.is_empty() {
            line.depth = depth;
            "{"
        } else {
            " {"
        };
        self.brace(opening);
        if on_one_line {
            self.body_on_one_line(body, close, depth)
        } else {
            self.body_on_lines(body, close, depth);
            None
        }
    }

    /// `{ a = 1  b = 2 }`: two blanks between items, stops between them.
    fn body_on_one_line(&mut self, body: &Body, close: usize, depth: usize) -> Option<String> {
        let mut names = Some(String::new());
        for (index, item) in body.items.iter().enumerate() {
            self.skip_until(item_start(item));
            if index > 0 {
                self.stop();
            }
            self.current()
                .text
                .push_str(if index == 0 { " " } else { "  " });
            names = match (names, item) {
                (Some(names), Item::Property(property)) if names.is_empty() => {
                    Some(property.name.text.clone())
                }
                (Some(names), Item::Property(property)) => {
                    Some(format!("{names} {}", property.name.text))
                }
                _ => None,
            };
            self.item(item, depth);
        }
        self.skip_until(close);
        self.brace(if body.items.is_empty() { "}" } else { " }" });
        names
    }

    fn body_on_lines(&mut self, body: &Body, close: usize, depth: usize) {
        let body_start = self.lines.len();
        for item in &body.items {
            self.item_on_its_line(item_start(item), depth + 1, body_start, |printer| {
                printer.item(item, depth + 1)
            });
        }
        self.gap(close, depth + 1, body_start);
        self.lines.push(Line::new(depth, false));
        self.brace("}");
    }

    /// The tokens before `until` that stand between items: comments, each
    /// on its own line or after the line before when it was there in the
    /// source, and separators, which are dropped.
    fn gap(&mut self, until: usize, depth: usize, body_start: usize) {
        while let Some(token) = self.token_before(until) {
            let blank = self.lines.len() > body_start && self.blank_line_before_next();
            let trailing = self.on_line_of_previous(token)
                && self.lines.last().is_some_and(|line| line.comment.is_none());
            self.next += 1;
            if token.kind != Kind::Comment {
                continue;
            }
            if !trailing {
                self.lines.push(Line::new(depth, blank));
            }
            self.current().comment = Some(token.span);
        }
    }

    /// Prints the tokens before `end` on the current line; a comment among
    /// them ends the line, and the rest goes on a continuation line one
    /// level deeper.
    fn inline_until(&mut self, end: usize, depth: usize) {
        while let Some(token) = self.token_before(end) {
            let index = self.next;
            let trailing = self.on_line_of_previous(token);
            self.next += 1;
            let continuation = depth + self.open_lists.len().max(1);
            match token.kind {
                Kind::Comment => {
                    if !trailing && !self.current().text.is_empty() {
                        self.lines.push(Line::new(continuation, false));
                    }
                    self.current().comment = Some(token.span);
                    self.lines.push(Line::new(continuation, false));
                }
                Kind::Symbol(b',') if self.list_closes_next() => {}
                _ => self.list_token(index, token, depth),
            }
        }
    }

    /// Prints a token of an item, breaking the line inside a list written
    /// over several lines: after its `[` and after each element's `,`
    /// (one element per line, one level deeper), and before its `]` (back
    /// at the depth of the line that opened it).
    fn list_token(&mut self, index: usize, token: Token, depth: usize) {
        let open = self.open_lists.last().copied();
        if open.is_some_and(|list| list.close == index) {
            self.open_lists.pop();
            self.line_break = Some(depth + self.open_lists.len());
        }
        self.push_token(index, token);
        match token.kind {
            Kind::Symbol(b'(' | b'[') => self.nesting += 1,
            Kind::Symbol(b')' | b']') => self.nesting = self.nesting.saturating_sub(1),
            _ => {}
        }
        if token.is(b'[') {
            if let Some(close) = self.close_on_a_later_line(index) {
                self.open_lists.push(OpenList {
                    close,
                    nesting: self.nesting,
                });
                self.line_break = Some(depth + self.open_lists.len());
            }
        } else if token.is(b',') && open.is_some_and(|list| list.nesting == self.nesting) {
            self.line_break = Some(depth + self.open_lists.len());
        }
    }

    /// The index of the `]` that closes the `[` at `open`, when it stands
    /// on a later line of the source.
    fn close_on_a_later_line(&self, open: usize) -> Option<usize> {
        let mut nesting = 0usize;
        for (index, token) in self.tokens.iter().enumerate().skip(open) {
            match token.kind {
                Kind::Symbol(b'(' | b'[') => nesting += 1,
                Kind::Symbol(b')' | b']') => nesting -= 1,
                _ => continue,
            }
            if nesting == 0 {
                return (token.line > self.tokens[open].line).then_some(index);
            }
        }
        None
    }

    fn push_token(&mut self, index: usize, token: Token) {
        if let Some(depth) = self.line_break.take() {
            if self.current().text.is_empty() {
                self.current().depth = depth;
            } else {
                self.lines.push(Line::new(depth, false));
            }
        }
        let role = self.role_of(index, token);
        let blank = self
            .previous
            .is_some_and(|previous| blank_between(previous, token));
        let text = &self.source[token.span.start..token.span.end];
        let line = self.current();
        if blank && !line.text.is_empty() && !line.text.ends_with(' ') {
            line.text.push(' ');
        }
        line.text.push_str(text);
        self.previous = Some(role);
    }

    fn role_of(&self, index: usize, token: Token) -> Role {
        match token.kind {
            Kind::Word if self.keywords.contains(&index) => Role::Keyword,
            Kind::Word => Role::Name,
            Kind::Number | Kind::Quoted | Kind::Symbol(b')' | b']') => Role::Operand,
            Kind::Dots => Role::Dots,
            Kind::Symbol(b'(' | b'[') => Role::Opener,
            Kind::Symbol(b'-') if !matches!(self.previous, Some(Role::Name | Role::Operand)) => {
                Role::Sign
            }
            _ => Role::Other,
        }
    }

    /// Prints the brace that is the next token as `text`.
    fn brace(&mut self, text: &str) {
        self.current().text.push_str(text);
        self.next += 1;
        self.previous = Some(Role::Other);
    }

    /// Marks where the current line may be padded to line up with the
    /// lines around it.
    fn stop(&mut self) {
        let line = self.current();
        line.stops.push(line.text.len());
    }

    /// Skips the separators before `until` inside a body on one line
    /// (which cannot hold a comment: it would run to the line's end).
    fn skip_until(&mut self, until: usize) {
        while self.token_before(until).is_some() {
            self.next += 1;
        }
    }

    /// Whether the next token other than a comment is `]`: a `,` before it
    /// ends a list and is dropped.
    fn list_closes_next(&self) -> bool {
        self.tokens[self.next..]
            .iter()
            .find(|t| t.kind != Kind::Comment)
            .is_some_and(|t| t.is(b']'))
    }

    /// Marks the first token at or after `position`, comments aside, as a
    /// keyword.
    fn mark_keyword_after(&mut self, position: usize) {
        let from = self.index_at(position);
        if let Some(offset) = self.tokens[from..]
            .iter()
            .position(|t| t.kind != Kind::Comment)
        {
            self.keywords.push(from + offset);
        }
    }

    /// Marks the last token before `position`, comments aside, as a keyword.
    fn mark_keyword_before(&mut self, position: usize) {
        let until = self.index_at(position);
        if let Some(index) = self.tokens[..until]
            .iter()
            .rposition(|t| t.kind != Kind::Comment)
        {
            self.keywords.push(index);
        }
    }

    /// The next token, if it starts before `end`.
    fn token_before(&self, end: usize) -> Option<Token> {
        self.tokens
            .get(self.next)
            .copied()
            .filter(|token| token.span.start < end)
    }

    /// Whether `token` (the next one) shares a line with the token before.
    fn on_line_of_previous(&self, token: Token) -> bool {
        self.next > 0 && self.tokens[self.next - 1].line == token.line
    }

    /// Whether a blank line stands between the last token and the next.
    fn blank_line_before_next(&self) -> bool {
        match (self.next.checked_sub(1), self.tokens.get(self.next)) {
            (Some(previous), Some(next)) => next.line > self.tokens[previous].line + 1,
            _ => false,
        }
    }

    /// The index of the first token that starts at or after `position`.
    fn index_at(&self, position: usize) -> usize {
        self.tokens.partition_point(|t| t.span.start < position)
    }

    fn current(&mut self) -> &mut Line {
        if self.lines.is_empty() {
            self.lines.push(Line::new(0, false));
        }
        let last = self.lines.len() - 1;
        &mut self.lines[last]
    }
}

/// Whether a blank goes between a token printed as `previous` and `next`.
/// Dropping one is safe only where the grammar reads the glued text the
/// same way: inside brackets, around `..`, after a sign, and between a
/// function's name and its `(`.
fn blank_between(previous: Role, next: Token) -> bool {
    if matches!(next.kind, Kind::Dots | Kind::Symbol(b')' | b']' | b',')) {
        return false;
    }
    match previous {
        Role::Opener | Role::Sign | Role::Dots => false,
        Role::Name => !next.is(b'('),
        Role::Operand | Role::Keyword | Role::Other => true,
    }
}

fn item_start(item: &Item) -> usize {
    let span: Span = match item {
        Item::Let(binding) => binding.span,
        Item::For(for_loop) => for_loop.span,
        Item::Sweep(sweep) => sweep.span,
        Item::Property(property) => property.span,
        Item::Block(block) => block.span,
    };
    span.start
}
