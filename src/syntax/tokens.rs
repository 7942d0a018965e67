//! A rough tokenizer, only to explain syntax errors.
//!
//! The grammar does not tokenize, so when it fails, `explain.rs` reads the
//! text again with this to look around the fault: the word before it, the
//! braces that are open and how they are indented. It never decides what
//! parses; it skips blanks, comments and labels exactly as the grammar does.

use super::Span;

/// What a token is, roughly.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Class {
    /// A numeral with any letters glued to it (`30`, `1e-3`, `30deg`, `3x`).
    Number,
    /// A name or keyword.
    Word,
    /// A label in double quotes (closed or not).
    Label,
    /// Any other character, e.g. `{`, `=` or `°`.
    Symbol(char),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Token {
    pub class: Class,
    pub span: Span,
}

/// The tokens of `source`, in order.
pub(crate) fn tokens(source: &str) -> impl Iterator<Item = Token> + '_ {
    let bytes = source.as_bytes();
    let mut pos = 0;
    std::iter::from_fn(move || {
        pos = skip_blanks_and_comments(bytes, pos);
        let start = pos;
        let first = *bytes.get(start)?;
        let class = match first {
            b'0'..=b'9' => {
                pos = number_end(bytes, start);
                Class::Number
            }
            b'a'..=b'z' | b'A'..=b'Z' | b'_' => {
                pos = name_end(bytes, start);
                Class::Word
            }
            b'"' => {
                pos = bytes[start + 1..]
                    .iter()
                    .position(|&b| b == b'"' || b == b'\n')
                    .map_or(bytes.len(), |n| start + 1 + n);
                if bytes.get(pos) == Some(&b'"') {
                    pos += 1;
                }
                Class::Label
            }
            _ => {
                let symbol = source[start..].chars().next()?;
                pos += symbol.len_utf8();
                Class::Symbol(symbol)
            }
        };
        Some(Token {
            class,
            span: Span::new(start, pos),
        })
    })
}

fn skip_blanks_and_comments(bytes: &[u8], mut pos: usize) -> usize {
    while let Some(&byte) = bytes.get(pos) {
        let comment = byte == b'#' || (byte == b'/' && bytes.get(pos + 1) == Some(&b'/'));
        if comment {
            pos = bytes[pos..]
                .iter()
                .position(|&b| b == b'\n')
                .map_or(bytes.len(), |n| pos + n);
        } else if byte.is_ascii_whitespace() {
            pos += 1;
        } else {
            break;
        }
    }
    pos
}

fn continues_name(byte: u8) -> bool {
    byte.is_ascii_alphanumeric() || byte == b'_'
}

/// The end of the name characters from `from` (`from` itself if none).
pub(crate) fn name_end(bytes: &[u8], from: usize) -> usize {
    bytes[from..]
        .iter()
        .position(|&b| !continues_name(b))
        .map_or(bytes.len(), |n| from + n)
}

/// Digits, a fraction (but not the `..` of a range), an exponent, and the
/// letters glued on.
fn number_end(bytes: &[u8], from: usize) -> usize {
    name_end(bytes, numeral_end(bytes, from))
}

/// The grammar's `numeral` from the digit at `from`: `digits ("." digits)?
/// (e [+-]? digits)?`, each optional part taken only when its digits follow.
pub(crate) fn numeral_end(bytes: &[u8], from: usize) -> usize {
    let digits_end = |at: usize| {
        bytes[at..]
            .iter()
            .position(|&b| !(b.is_ascii_digit() || b == b'_'))
            .map_or(bytes.len(), |n| at + n)
    };
    let mut end = digits_end(from);
    if bytes.get(end) == Some(&b'.') && bytes.get(end + 1).is_some_and(u8::is_ascii_digit) {
        end = digits_end(end + 1);
    }
    if matches!(bytes.get(end), Some(b'e' | b'E')) {
        let sign = usize::from(matches!(bytes.get(end + 1), Some(b'+' | b'-')));
        if bytes.get(end + 1 + sign).is_some_and(u8::is_ascii_digit) {
            end = digits_end(end + 1 + sign);
        }
    }
    end
}

#[cfg(test)]
mod tests {
    use super::*;

    fn classes(source: &str) -> Vec<(Class, &str)> {
        tokens(source)
            .map(|t| (t.class, &source[t.span.start..t.span.end]))
            .collect()
    }

    #[test]
    fn numbers_keep_their_exponent_and_glued_unit_but_not_range_dots() {
        assert_eq!(
            classes("1e-3 30deg 0..2 # x\n\"a b\" °"),
            vec![
                (Class::Number, "1e-3"),
                (Class::Number, "30deg"),
                (Class::Number, "0"),
                (Class::Symbol('.'), "."),
                (Class::Symbol('.'), "."),
                (Class::Number, "2"),
                (Class::Label, "\"a b\""),
                (Class::Symbol('°'), "°"),
            ]
        );
    }
}
