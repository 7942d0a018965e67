//! Byte offsets ↔ LSP positions.
//!
//! The compiler's spans are byte offsets into UTF-8 text; the protocol's
//! positions are a line and a column counted in UTF-16 code units (its
//! mandatory encoding). A [`LineIndex`] keeps where each line starts, so a
//! conversion costs a binary search and a walk along one line.

use lsp_types::{Position, Range};

use crate::syntax::Span;

/// The byte offset of every line start of one text.
#[derive(Debug, Clone)]
pub(crate) struct LineIndex {
    starts: Vec<usize>,
    len: usize,
}

impl LineIndex {
    pub(crate) fn new(text: &str) -> Self {
        let breaks = text.match_indices('\n').map(|(at, _)| at + 1);
        LineIndex {
            starts: std::iter::once(0).chain(breaks).collect(),
            len: text.len(),
        }
    }

    /// The position of byte `offset` of `text` (the text this index was
    /// built from). An offset past the end, or inside a character, is
    /// moved back to the nearest character boundary.
    pub(crate) fn position(&self, text: &str, offset: usize) -> Position {
        let mut offset = offset.min(self.len);
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.starts.partition_point(|&start| start <= offset) - 1;
        let column: usize = text[self.starts[line]..offset]
            .chars()
            .map(char::len_utf16)
            .sum();
        Position::new(to_u32(line), to_u32(column))
    }

    /// The range of `span`.
    pub(crate) fn range(&self, text: &str, span: Span) -> Range {
        Range::new(
            self.position(text, span.start),
            self.position(text, span.end),
        )
    }

    /// The byte offset of `position`. A line past the last one means the
    /// end of the text; a column past the end of its line means the end of
    /// that line (as the protocol asks); a column inside a surrogate pair
    /// means the character's start.
    pub(crate) fn offset(&self, text: &str, position: Position) -> usize {
        let Some(&start) = self.starts.get(position.line as usize) else {
            return self.len;
        };
        let end = self
            .starts
            .get(position.line as usize + 1)
            .map_or(self.len, |&next| next);
        let line = text[start..end].trim_end_matches(['\n', '\r']);
        let mut units = 0;
        for (at, c) in line.char_indices() {
            units += c.len_utf16();
            if units > position.character as usize {
                return start + at;
            }
        }
        start + line.len()
    }

    /// The span of `range`.
    pub(crate) fn span(&self, text: &str, range: Range) -> Span {
        let start = self.offset(text, range.start);
        Span::new(start, self.offset(text, range.end).max(start))
    }
}

fn to_u32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `é` is two bytes and one UTF-16 unit, `𝜅` four bytes and two units.
    const TEXT: &str = "let é = 1\n  # 𝜅 = 2, x\r\nlast";

    #[test]
    fn columns_count_utf16_units_not_bytes() {
        let index = LineIndex::new(TEXT);
        let x = TEXT.find('x').expect("an x");
        assert_eq!(index.position(TEXT, x), Position::new(1, 12));
        let after_e = TEXT.find(" = 1").expect("the first `=`");
        assert_eq!(index.position(TEXT, after_e), Position::new(0, 5));
        assert_eq!(index.position(TEXT, TEXT.len()), Position::new(2, 4));
    }

    #[test]
    fn offsets_and_positions_round_trip_on_every_character_boundary() {
        let index = LineIndex::new(TEXT);
        // (Between `\r` and `\n` is past the end of a line: clamped.)
        let boundaries = TEXT.char_indices().map(|(at, _)| at);
        for offset in boundaries.filter(|&at| !TEXT[..at].ends_with('\r')) {
            let position = index.position(TEXT, offset);
            assert_eq!(index.offset(TEXT, position), offset, "{position:?}");
        }
    }

    #[test]
    fn positions_past_the_end_are_clamped() {
        let index = LineIndex::new(TEXT);
        assert_eq!(index.offset(TEXT, Position::new(0, 99)), "let é = 1".len());
        let second = TEXT.find("  #").expect("line 2");
        let second_end = TEXT.find("\r\n").expect("a CRLF");
        assert_eq!(index.offset(TEXT, Position::new(1, 99)), second_end);
        assert!(second < second_end);
        assert_eq!(index.offset(TEXT, Position::new(7, 0)), TEXT.len());
    }

    #[test]
    fn a_column_inside_a_surrogate_pair_means_the_character() {
        let index = LineIndex::new(TEXT);
        let kappa = TEXT.find('𝜅').expect("a kappa");
        assert_eq!(index.offset(TEXT, Position::new(1, 5)), kappa);
        assert_eq!(
            index.offset(TEXT, Position::new(1, 6)),
            kappa + '𝜅'.len_utf8()
        );
        assert_eq!(index.offset(TEXT, Position::new(1, 4)), kappa);
        let inside = kappa + 1;
        assert_eq!(index.position(TEXT, inside), Position::new(1, 4));
    }
}
