//! A hand-written reader of `grammar/navsim.pest`: the fast path for files
//! that parse.
//!
//! pest needs 0.4–0.55 s for a generated file of 100 000 obstacles (7.6 MB)
//! on the project machine, even with the grammar's leanest equivalent form:
//! every named rule it enters costs a token pair and error bookkeeping, and
//! a file like that enters some ten million. This reader walks the same
//! grammar, rule for rule, in one pass over the bytes and builds the same
//! tree with the same spans, in a few tens of milliseconds.
//!
//! pest stays the definition of the language. The reader takes only the
//! unambiguous road through it: wherever the grammar would backtrack
//! (a keyword used as a property or block name, a failed operand after an
//! operator) or the text does not parse, it gives up with `None`, and the
//! file goes to pest, which builds the tree or reports the syntax error
//! exactly as before. So the reader can only ever be slower than it should,
//! never disagree: `reader_agrees_with_pest` (in `mod.rs`) checks the trees
//! are equal on every example, fixture and generated program.
//!
//! Depth: every bracket is one level of recursion here, and the nesting
//! pre-scan has already bounded brackets to [`super::MAX_NESTING`].

use super::ast::*;
use super::expression::{self, Operand, Operator};
use super::Span;

/// The tree of `source`, or `None` when pest should decide.
pub(super) fn read(source: &str) -> Option<File> {
    let mut reader = Reader {
        text: source,
        bytes: source.as_bytes(),
        pos: 0,
    };
    let items = reader.file()?;
    Some(File { items })
}

struct Reader<'s> {
    text: &'s str,
    bytes: &'s [u8],
    pos: usize,
}

/// Characters that may continue a name (`ident_char`).
fn continues_name(byte: u8) -> bool {
    byte.is_ascii_alphanumeric() || byte == b'_'
}

impl<'s> Reader<'s> {
    /// `WHITESPACE` and `COMMENT`, which the grammar allows between any two
    /// tokens.
    fn skip(&mut self) {
        while let Some(&byte) = self.bytes.get(self.pos) {
            match byte {
                b' ' | b'\t' | b'\n' | b'\r' => self.pos += 1,
                b'#' => self.skip_line(),
                b'/' if self.bytes.get(self.pos + 1) == Some(&b'/') => self.skip_line(),
                _ => return,
            }
        }
    }

    fn skip_line(&mut self) {
        self.pos = self.bytes[self.pos..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(self.bytes.len(), |n| self.pos + n);
    }

    /// The next byte after blanks and comments.
    fn peek(&mut self) -> Option<u8> {
        self.skip();
        self.bytes.get(self.pos).copied()
    }

    /// Takes `byte` if it comes next; its span.
    fn eat(&mut self, byte: u8) -> Option<Span> {
        if self.peek() != Some(byte) {
            return None;
        }
        self.pos += 1;
        Some(Span::new(self.pos - 1, self.pos))
    }

    /// `name`: a letter or `_`, then letters, digits and `_`.
    fn name(&mut self) -> Option<Ident> {
        let (text, span) = self.word()?;
        Some(Ident {
            text: text.to_owned(),
            span,
        })
    }

    /// The text and span of the `name` that comes next, not yet copied:
    /// keywords are compared, not kept.
    fn word(&mut self) -> Option<(&'s str, Span)> {
        let first = self.peek()?;
        if !(first.is_ascii_alphabetic() || first == b'_') {
            return None;
        }
        let start = self.pos;
        let end = self.bytes[start..]
            .iter()
            .position(|&b| !continues_name(b))
            .map_or(self.bytes.len(), |n| start + n);
        self.pos = end;
        Some((&self.text[start..end], Span::new(start, end)))
    }

    /// A keyword (`kw_let`, …): the name that comes next must be `keyword`.
    fn keyword(&mut self, keyword: &str) -> Option<()> {
        (self.word()?.0 == keyword).then_some(())
    }

    /// `string`: a label in double quotes, on one line.
    fn label(&mut self) -> Option<Label> {
        let start = self.eat(b'"')?.start;
        let text_start = self.pos;
        let length = self.bytes[text_start..]
            .iter()
            .position(|&b| b == b'"' || b == b'\n')?;
        let text_end = text_start + length;
        if self.bytes[text_end] != b'"' {
            return None;
        }
        self.pos = text_end + 1;
        Some(Label {
            text: self.text[text_start..text_end].to_owned(),
            span: Span::new(start, self.pos),
        })
    }

    /// `file`: lets and scenarios (and separators) to the end.
    fn file(&mut self) -> Option<Vec<TopItem>> {
        let mut items = Vec::new();
        loop {
            match self.peek() {
                None => return Some(items),
                Some(b',' | b';') => self.pos += 1,
                Some(_) => {
                    let (word, span) = self.word()?;
                    items.push(match word {
                        "let" => TopItem::Let(self.let_binding(span.start)?),
                        "scenario" => TopItem::Scenario(self.scenario(span.start)?),
                        _ => return None,
                    });
                }
            }
        }
    }

    /// `let NAME = EXPRESSION`, after `let` (which began at `start`).
    fn let_binding(&mut self, start: usize) -> Option<Let> {
        let name = self.name()?;
        self.eat(b'=')?;
        let value = self.expr()?;
        Some(Let {
            span: Span::new(start, value.span.end),
            name,
            value,
        })
    }

    /// `scenario "NAME" { … }`, after `scenario`.
    fn scenario(&mut self, start: usize) -> Option<ScenarioDecl> {
        let name = self.label()?;
        let body = self.body()?;
        Some(ScenarioDecl {
            name,
            body,
            span: Span::new(start, self.pos),
        })
    }

    /// `body`: `{`, items and separators, `}`.
    fn body(&mut self) -> Option<Body> {
        let open = self.eat(b'{')?;
        let mut items = Vec::new();
        loop {
            match self.peek()? {
                b'}' => {
                    self.pos += 1;
                    return Some(Body { items, open });
                }
                b',' | b';' => self.pos += 1,
                _ => items.push(self.body_item()?),
            }
        }
    }

    /// `body_item`. A keyword commits to its rule; the grammar would fall
    /// back to a property or block named like the keyword, which is left
    /// to pest.
    fn body_item(&mut self) -> Option<Item> {
        let (word, span) = self.word()?;
        let start = span.start;
        Some(match word {
            "let" => Item::Let(self.let_binding(start)?),
            "for" => Item::For(Box::new(self.for_loop(start)?)),
            "sweep" => Item::Sweep(Box::new(self.sweep(start)?)),
            _ => {
                let name = Ident {
                    text: word.to_owned(),
                    span,
                };
                if self.peek() != Some(b'=') {
                    return Some(Item::Block(self.block(name)?));
                }
                self.pos += 1;
                let value = self.expr()?;
                Item::Property(Property {
                    span: Span::new(start, value.span.end),
                    name,
                    value,
                })
            }
        })
    }

    /// `block`, after its kind.
    fn block(&mut self, kind: Ident) -> Option<Block> {
        let (argument, label) = match self.peek()? {
            b'"' => (Some(BlockArgument::Label(self.label()?)), None),
            b'{' => (None, None),
            _ => {
                let word = Some(BlockArgument::Word(self.name()?));
                match self.peek()? {
                    b'"' => (word, Some(self.label()?)),
                    _ => (word, None),
                }
            }
        };
        let body = self.body()?;
        Some(Block {
            span: Span::new(kind.span.start, self.pos),
            kind,
            argument,
            label,
            body,
        })
    }

    /// `for NAME in A..B { … }`, after `for`.
    fn for_loop(&mut self, start: usize) -> Option<ForLoop> {
        let variable = self.name()?;
        self.keyword("in")?;
        let from = self.expr()?;
        self.range_dots()?;
        let to = self.expr()?;
        let body = self.body()?;
        Some(ForLoop {
            variable,
            start: from,
            end: to,
            body,
            span: Span::new(start, self.pos),
        })
    }

    fn range_dots(&mut self) -> Option<()> {
        self.eat(b'.')?;
        (self.bytes.get(self.pos) == Some(&b'.')).then(|| self.pos += 1)
    }

    /// `sweep NAME in [v1, …]` or `sweep NAME in A..B step S`, after `sweep`.
    fn sweep(&mut self, start: usize) -> Option<Sweep> {
        let name = self.name()?;
        self.keyword("in")?;
        let values = if self.peek()? == b'[' {
            self.sweep_list()?
        } else {
            let from = self.expr()?;
            self.range_dots()?;
            let to = self.expr()?;
            self.keyword("step")?;
            let step = self.expr()?;
            SweepValues::Range {
                start: from,
                end: to,
                step,
            }
        };
        let end = match &values {
            SweepValues::List { span, .. } => span.end,
            SweepValues::Range { step, .. } => step.span.end,
        };
        Some(Sweep {
            name,
            values,
            span: Span::new(start, end),
        })
    }

    /// A sweep's `[v1, v2, …]`.
    fn sweep_list(&mut self) -> Option<SweepValues> {
        let (items, span) = self.bracketed()?;
        Some(SweepValues::List { items, span })
    }

    /// `list`: `[e1, e2, …]`, a trailing comma allowed, as a value.
    fn list(&mut self) -> Option<Expr> {
        let (items, span) = self.bracketed()?;
        Some(Expr {
            kind: ExprKind::List(items),
            span,
        })
    }

    /// `[e1, e2, …]` (a sweep's values or a list value), a trailing comma
    /// allowed, and the span of the brackets.
    fn bracketed(&mut self) -> Option<(Vec<Expr>, Span)> {
        let start = self.eat(b'[')?.start;
        let mut items = Vec::new();
        while self.eat(b']').is_none() {
            items.push(self.expr()?);
            if self.eat(b',').is_none() {
                self.eat(b']')?;
                break;
            }
        }
        Some((items, Span::new(start, self.pos)))
    }

    /// `expr`: operands joined by binary operators, kept flat until
    /// [`expression::build`] applies precedence.
    fn expr(&mut self) -> Option<Expr> {
        let first = self.operand()?;
        let Some(op) = self.binary_op() else {
            // Most values are one operand: no lists to build.
            return Some(expression::lone(first));
        };
        let mut operands = vec![first];
        let mut operators: Vec<Operator> = vec![op];
        operands.push(self.operand()?);
        while let Some(op) = self.binary_op() {
            operators.push(op);
            operands.push(self.operand()?);
        }
        Some(expression::build(operands, &operators))
    }

    /// `binary_op`, if one comes next.
    fn binary_op(&mut self) -> Option<Operator> {
        let op @ (b'+' | b'-' | b'*' | b'/' | b'^') = self.peek()? else {
            return None;
        };
        self.pos += 1;
        Some((char::from(op), Span::new(self.pos - 1, self.pos)))
    }

    /// `operand`: unary minus signs, then an atom.
    fn operand(&mut self) -> Option<Operand> {
        let mut minus_count = 0;
        let mut minus_start = None;
        while let Some(minus) = self.eat(b'-') {
            minus_count += 1;
            minus_start.get_or_insert(minus.start);
        }
        let atom = self.atom()?;
        Some(Operand {
            minus_count,
            span: Span::new(minus_start.unwrap_or(atom.span.start), atom.span.end),
            atom,
        })
    }

    /// `atom`: a number, string, call, variable, bracket or list.
    fn atom(&mut self) -> Option<Expr> {
        match self.peek()? {
            b'0'..=b'9' => self.number(),
            b'(' => self.parenthesised(),
            b'[' => self.list(),
            b'"' => {
                let label = self.label()?;
                Some(Expr {
                    kind: ExprKind::Text(label.text),
                    span: label.span,
                })
            }
            _ => {
                let name = self.name()?;
                if self.peek() != Some(b'(') {
                    return Some(Expr {
                        span: name.span,
                        kind: ExprKind::Variable(name.text),
                    });
                }
                self.call(name)
            }
        }
    }

    /// `f(a, b)`, after `f`.
    fn call(&mut self, function: Ident) -> Option<Expr> {
        self.eat(b'(')?;
        let mut arguments = Vec::new();
        if self.eat(b')').is_none() {
            arguments.push(self.expr()?);
            while self.eat(b',').is_some() {
                arguments.push(self.expr()?);
            }
            self.eat(b')')?;
        }
        Some(Expr {
            span: Span::new(function.span.start, self.pos),
            kind: ExprKind::Call(Box::new(Call {
                function,
                arguments,
            })),
        })
    }

    /// `(e)`, whose span becomes the brackets', or the pair `(x, y)`.
    fn parenthesised(&mut self) -> Option<Expr> {
        let start = self.eat(b'(')?.start;
        let first = self.expr()?;
        let second = match self.eat(b',') {
            Some(_) => Some(self.expr()?),
            None => None,
        };
        self.eat(b')')?;
        let span = Span::new(start, self.pos);
        Some(match second {
            None => Expr { span, ..first },
            Some(second) => Expr {
                kind: ExprKind::Pair(Box::new(first), Box::new(second)),
                span,
            },
        })
    }

    /// `number`: digits (with `_` after the first), an optional fraction and
    /// exponent, each taken only when digits follow, as the grammar's
    /// optional groups do; then `deg` or `rad` when no name character follows.
    fn number(&mut self) -> Option<Expr> {
        let start = self.pos;
        let mut end = self.digits(start)?;
        if self.bytes.get(end) == Some(&b'.') {
            if let Some(fraction_end) = self.digits(end + 1) {
                end = fraction_end;
            }
        }
        if matches!(self.bytes.get(end), Some(b'e' | b'E')) {
            let sign = usize::from(matches!(self.bytes.get(end + 1), Some(b'+' | b'-')));
            if let Some(exponent_end) = self.digits(end + 1 + sign) {
                end = exponent_end;
            }
        }
        for unit in [b"deg", b"rad"] {
            if self.bytes[end..].starts_with(unit)
                && !self.bytes.get(end + 3).is_some_and(|&b| continues_name(b))
            {
                end += 3;
                break;
            }
        }
        self.pos = end;
        Some(Expr {
            kind: expression::number(&self.text[start..end]),
            span: Span::new(start, end),
        })
    }

    /// The end of `digits` starting at `from`, if a digit stands there.
    fn digits(&self, from: usize) -> Option<usize> {
        if !self.bytes.get(from)?.is_ascii_digit() {
            return None;
        }
        let length = self.bytes[from..]
            .iter()
            .position(|&b| !(b.is_ascii_digit() || b == b'_'))
            .unwrap_or(self.bytes.len() - from);
        Some(from + length)
    }
}

/// The reader's tests, and the program generators the formatter's
/// property tests share (`crate::syntax::generators`).
#[cfg(test)]
pub(crate) mod tests {
    use proptest::prelude::*;

    use super::read;
    use crate::syntax::{bound_nesting, parse_with_pest};

    /// The reader's tree, when it gives one, is pest's tree.
    fn assert_agrees(source: &str) -> bool {
        if bound_nesting(source).is_err() {
            return false;
        }
        let Some(tree) = read(source) else {
            return false;
        };
        assert_eq!(Ok(tree), parse_with_pest(source), "on {source:?}");
        true
    }

    fn nav_files_below(dir: &std::path::Path, found: &mut Vec<std::path::PathBuf>) {
        for entry in std::fs::read_dir(dir)
            .expect("the directory exists")
            .flatten()
        {
            let path = entry.path();
            if path.is_dir() {
                nav_files_below(&path, found);
            } else if path.extension().is_some_and(|e| e == "nav") {
                found.push(path);
            }
        }
    }

    #[test]
    fn reader_agrees_with_pest_on_every_example_and_fixture() {
        let mut files = Vec::new();
        nav_files_below("examples".as_ref(), &mut files);
        let examples = files.len();
        nav_files_below("tests/fixtures".as_ref(), &mut files);
        assert!(examples >= 9 && files.len() > 60, "{} files", files.len());
        for (index, path) in files.iter().enumerate() {
            let bytes = std::fs::read(path).expect("readable");
            let Ok(source) = std::str::from_utf8(&bytes) else {
                continue;
            };
            let read = assert_agrees(source);
            // The fast path must really be the path every example takes.
            assert!(
                read || index >= examples,
                "{} fell back to pest",
                path.display()
            );
        }
    }

    /// Names that never collide with a keyword that starts an item.
    const NAMES: &[&str] = &[
        "x", "center", "axes", "ellipse", "robot", "i", "pi", "sqrt", "_a", "in", "step",
        "scenario", "deg", "e",
    ];
    const NUMBERS: &[&str] = &[
        "0",
        "1",
        "2.5",
        "1e-3",
        "1E+5",
        "1_000",
        "30deg",
        "0.5rad",
        "1e400",
        "12.25e1_0",
    ];
    /// Numerals the grammar only partly takes: the rest must start a new token.
    const TRICKY_NUMBERS: &[&str] = &["2e", "7degx", "1.", "3rad2", "0..2", "4E+"];
    /// String values, which the model accepts only as a whole property value
    /// but the grammar takes as any operand.
    const STRINGS: &[&str] = &["\"gradient\"", "\"\"", "\"a b # c\""];
    pub(crate) const GLUE: &[&str] = &[" ", "\n", "\t", " # c\n", " // c\n", ",", ";", "\r\n"];

    fn expr() -> impl Strategy<Value = String> {
        let leaf = prop_oneof![
            16 => prop::sample::select(NUMBERS).prop_map(str::to_owned),
            1 => prop::sample::select(TRICKY_NUMBERS).prop_map(str::to_owned),
            2 => prop::sample::select(STRINGS).prop_map(str::to_owned),
            16 => prop::sample::select(NAMES).prop_map(str::to_owned),
        ];
        leaf.prop_recursive(4, 24, 3, |inner| {
            prop_oneof![
                (
                    inner.clone(),
                    prop::sample::select(&["+", "-", "*", "/", "^", " - "][..]),
                    inner.clone()
                )
                    .prop_map(|(a, op, b)| format!("{a}{op}{b}")),
                inner.clone().prop_map(|a| format!("-{a}")),
                inner.clone().prop_map(|a| format!("( {a} )")),
                (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("({a},{b})")),
                (
                    prop::collection::vec(inner.clone(), 0..3),
                    prop::sample::select(&["", ","][..])
                )
                    .prop_map(|(items, trailing)| format!("[{}{trailing}]", items.join(", "))),
                (
                    prop::sample::select(NAMES),
                    prop::collection::vec(inner, 0..3)
                )
                    .prop_map(|(f, args)| format!("{f}({})", args.join(", "))),
            ]
        })
    }

    pub(crate) fn items() -> impl Strategy<Value = Vec<String>> {
        let simple = prop_oneof![
            (prop::sample::select(NAMES), expr()).prop_map(|(n, e)| format!("{n} = {e}")),
            (prop::sample::select(NAMES), expr()).prop_map(|(n, e)| format!("let {n} = {e}")),
            (
                prop::sample::select(NAMES),
                prop::collection::vec(expr(), 0..3)
            )
                .prop_map(|(n, v)| format!("sweep {n} in [{}]", v.join(", "))),
            (prop::sample::select(NAMES), expr(), expr(), expr())
                .prop_map(|(n, a, b, s)| format!("sweep {n} in {a}..{b} step {s}")),
        ];
        let item = simple.prop_recursive(3, 16, 4, |inner| {
            let body = prop::collection::vec(inner, 0..4).prop_map(|items| items.join("\n"));
            prop_oneof![
                (
                    prop::sample::select(NAMES),
                    prop::sample::select(&["", "\"big\" ", "kind ", "kind \"a\" "][..]),
                    body.clone()
                )
                    .prop_map(|(k, arg, b)| format!("{k} {arg}{{ {b} }}")),
                (prop::sample::select(NAMES), expr(), expr(), body)
                    .prop_map(|(n, a, b, body)| format!("for {n} in {a}..{b} {{ {body} }}")),
            ]
        });
        prop::collection::vec(item, 0..6)
    }

    /// Joins tokens with random blanks, comments and separators.
    pub(crate) fn glued(parts: Vec<String>, glue: Vec<&str>) -> String {
        let mut text = String::new();
        for (index, part) in parts.iter().enumerate() {
            text.push_str(part);
            text.push_str(glue[index % glue.len()]);
        }
        text
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        /// Well-formed programs: whenever pest takes one, so does the reader,
        /// and they build the same tree.
        #[test]
        fn reader_reads_what_pest_reads(
            scenarios in prop::collection::vec(items(), 1..3),
            glue in prop::collection::vec(prop::sample::select(GLUE), 1..5),
        ) {
            let parts: Vec<String> = scenarios
                .into_iter()
                .map(|items| format!("scenario \"s\" {{ {} }}", glued(items, glue.clone())))
                .collect();
            let source = glued(parts, glue);
            if parse_with_pest(&source).is_ok() {
                prop_assert!(assert_agrees(&source), "the reader gave up on {:?}", source);
            } else {
                prop_assert!(read(&source).is_none(), "the reader took {:?}", source);
            }
        }

        /// Token soup, glued with nothing in between as well, so keywords
        /// run into names (`letx`) and numbers into units (`2deg`).
        #[test]
        fn reader_never_disagrees_on_token_soup(
            tokens in prop::collection::vec(prop::sample::select(&[
                "scenario", "\"a\"", "{", "}", "(", ")", "[", "]", ",", "=", "..", "-", "+", "^",
                "/", "/", "let", "for", "sweep", "in", "step", "x", "2", "2.", "e5", "deg", "#\n", "\"",
            ][..]), 0..40),
            glue in prop::sample::select(&["", " ", "\n"][..]),
        ) {
            assert_agrees(&tokens.join(glue));
        }
    }
}
