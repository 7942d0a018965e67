//! A linear pre-scan of bracket nesting, run before the grammar.
//!
//! pest is a recursive-descent parser: every nested bracket costs several
//! stack frames, so 100 000 nested `(` would overflow the stack. This scan
//! walks the text once with an explicit stack, skipping comments and labels
//! exactly as the grammar does, and refuses nesting deeper than
//! [`MAX_NESTING`] before the grammar ever recurses. It also answers, for a
//! syntax error, which bracket is still open there ("opened here").

use super::Span;

/// The deepest bracket nesting (`(`, `[` and `{` together) a file may have.
pub const MAX_NESTING: usize = 64;

/// An opening bracket and where it stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Opener {
    pub bracket: u8,
    pub offset: usize,
}

/// The outcome of scanning a prefix of the text.
pub(super) enum Scan {
    /// The brackets still open at the end of the prefix, outermost first.
    Open(Vec<Opener>),
    /// The bracket at this offset nests deeper than [`MAX_NESTING`].
    TooDeep(Span),
}

/// Scans `source[..end]`: brackets inside comments and labels don't count,
/// and a closing bracket pops its opener whatever its kind (mismatches are
/// the grammar's business).
pub(super) fn scan(source: &str, end: usize) -> Scan {
    let bytes = &source.as_bytes()[..end.min(source.len())];
    let mut open = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'#' => i = line_end(bytes, i),
            b'/' if bytes.get(i + 1) == Some(&b'/') => i = line_end(bytes, i),
            b'"' => i = label_end(bytes, i + 1),
            bracket @ (b'(' | b'[' | b'{') => {
                if open.len() == MAX_NESTING {
                    return Scan::TooDeep(Span::new(i, i + 1));
                }
                open.push(Opener { bracket, offset: i });
                i += 1;
            }
            b')' | b']' | b'}' => {
                open.pop();
                i += 1;
            }
            _ => i += 1,
        }
    }
    Scan::Open(open)
}

/// The offset of the line break ending the line that contains `from`.
fn line_end(bytes: &[u8], from: usize) -> usize {
    bytes[from..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(bytes.len(), |n| from + n)
}

/// The offset just past a label's closing quote; a label stops at a line
/// break, as in the grammar.
fn label_end(bytes: &[u8], from: usize) -> usize {
    match bytes[from..].iter().position(|&b| b == b'"' || b == b'\n') {
        Some(n) if bytes[from + n] == b'"' => from + n + 1,
        Some(n) => from + n,
        None => bytes.len(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn open_offsets(source: &str) -> Vec<usize> {
        match scan(source, source.len()) {
            Scan::Open(open) => open.iter().map(|o| o.offset).collect(),
            Scan::TooDeep(span) => panic!("unexpected depth error at {span:?}"),
        }
    }

    #[test]
    fn brackets_in_comments_and_labels_do_not_count() {
        assert_eq!(open_offsets("{ # (\n \"(\" // [\n"), vec![0]);
    }

    #[test]
    fn closing_pops_and_unclosed_stays_open() {
        assert_eq!(open_offsets("{ ( ) [ ] { }"), vec![0]);
    }

    #[test]
    fn nesting_deeper_than_the_limit_is_refused_at_the_first_extra_bracket() {
        let source = "(".repeat(100_000);
        match scan(&source, source.len()) {
            Scan::TooDeep(span) => assert_eq!(span.start, MAX_NESTING),
            Scan::Open(_) => panic!("100 000 brackets accepted"),
        }
    }
}
