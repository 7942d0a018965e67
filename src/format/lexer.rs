//! The lossless tokens of a file: every byte that is not a blank belongs
//! to exactly one token, comments included.
//!
//! The formatter runs only on text that parsed, so this lexer never
//! reports errors; it only has to cut the text where the grammar
//! (`grammar/navsim.pest`) cuts it, so that every span of the syntax tree
//! starts and ends on a token boundary. That is why a number stops where
//! the grammar's `number` stops (`2e` is the number `2` and the name `e`),
//! unlike the rough tokens of `syntax::tokens`, which glue letters on.

use crate::syntax::{name_end, numeral_end, Span};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Kind {
    /// A name or keyword.
    Word,
    /// A number as the grammar reads it, with its unit (`30deg`).
    Number,
    /// A label or string value, quotes included.
    Quoted,
    /// `#` or `//` to the end of the line (the line break not included).
    Comment,
    /// The `..` of a range.
    Dots,
    /// Any other character, by its first byte (`{`, `=`, `-`, …).
    Symbol(u8),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Token {
    pub kind: Kind,
    pub span: Span,
    /// The line it is on, from 0 (no token spans a line break).
    pub line: usize,
}

impl Token {
    pub(super) fn is(&self, symbol: u8) -> bool {
        self.kind == Kind::Symbol(symbol)
    }
}

/// The tokens of `source`, in order.
pub(super) fn lex(source: &str) -> Vec<Token> {
    let bytes = source.as_bytes();
    // About one token per four bytes in generated files: one allocation.
    let mut tokens = Vec::with_capacity(bytes.len() / 4);
    let mut pos = 0;
    let mut line = 0;
    while let Some(&byte) = bytes.get(pos) {
        match byte {
            b'\n' => line += 1,
            b' ' | b'\t' | b'\r' => {}
            _ => {
                let (kind, end) = token_at(source, pos);
                tokens.push(Token {
                    kind,
                    span: Span::new(pos, end),
                    line,
                });
                pos = end;
                continue;
            }
        }
        pos += 1;
    }
    tokens
}

/// The kind and end of the token that starts at `pos` (not a blank).
fn token_at(source: &str, pos: usize) -> (Kind, usize) {
    let bytes = source.as_bytes();
    let second = bytes.get(pos + 1).copied();
    match bytes[pos] {
        b'#' => (Kind::Comment, line_end(bytes, pos)),
        b'/' if second == Some(b'/') => (Kind::Comment, line_end(bytes, pos)),
        b'0'..=b'9' => (Kind::Number, number_end(bytes, pos)),
        b'a'..=b'z' | b'A'..=b'Z' | b'_' => (Kind::Word, name_end(bytes, pos)),
        b'"' => (Kind::Quoted, quoted_end(bytes, pos)),
        b'.' if second == Some(b'.') => (Kind::Dots, pos + 2),
        byte => {
            let width = source[pos..].chars().next().map_or(1, char::len_utf8);
            (Kind::Symbol(byte), pos + width)
        }
    }
}

/// The end of the line `from` is on (the position of its `\n`).
fn line_end(bytes: &[u8], from: usize) -> usize {
    bytes[from..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(bytes.len(), |n| from + n)
}

/// After the closing quote (or at the line's end, for a quote left open).
fn quoted_end(bytes: &[u8], from: usize) -> usize {
    match bytes[from + 1..]
        .iter()
        .position(|&b| b == b'"' || b == b'\n')
    {
        Some(n) if bytes[from + 1 + n] == b'"' => from + n + 2,
        Some(n) => from + 1 + n,
        None => bytes.len(),
    }
}

/// The grammar's `number`: its numeral, then `deg` or `rad` when no name
/// character follows the unit.
fn number_end(bytes: &[u8], from: usize) -> usize {
    let end = numeral_end(bytes, from);
    let unit = [b"deg", b"rad"]
        .iter()
        .any(|unit| bytes[end..].starts_with(*unit));
    if unit && name_end(bytes, end) == end + 3 {
        end + 3
    } else {
        end
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(source: &str) -> Vec<(Kind, &str)> {
        lex(source)
            .iter()
            .map(|t| (t.kind, &source[t.span.start..t.span.end]))
            .collect()
    }

    #[test]
    fn numbers_stop_where_the_grammar_stops_them() {
        assert_eq!(
            texts("2e 7degx 30deg 1_000.5E+3 0..2"),
            vec![
                (Kind::Number, "2"),
                (Kind::Word, "e"),
                (Kind::Number, "7"),
                (Kind::Word, "degx"),
                (Kind::Number, "30deg"),
                (Kind::Number, "1_000.5E+3"),
                (Kind::Number, "0"),
                (Kind::Dots, ".."),
                (Kind::Number, "2"),
            ]
        );
    }

    #[test]
    fn comments_and_labels_are_tokens_with_their_lines() {
        let tokens = lex("a # x \"y\"\n\"b # c\" // d\n°");
        let kinds: Vec<(Kind, usize)> = tokens.iter().map(|t| (t.kind, t.line)).collect();
        assert_eq!(
            kinds,
            vec![
                (Kind::Word, 0),
                (Kind::Comment, 0),
                (Kind::Quoted, 1),
                (Kind::Comment, 1),
                (Kind::Symbol(0xC2), 2),
            ]
        );
        assert_eq!(tokens[4].span.len(), 2);
    }
}
