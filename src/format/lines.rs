//! The formatted file as lines, and the alignment that turns them into
//! text: columns of consecutive lines of the same shape line up, and so do
//! the comments that end consecutive lines.

use crate::syntax::Span;

/// One output line before alignment.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Line {
    /// Indentation, in levels of two blanks.
    pub depth: usize,
    /// The code, without indentation; empty on a line that is a comment.
    pub text: String,
    /// Byte offsets into `text` where padding may go (before a property's
    /// `=`, after a block's header, between the cells of a row).
    pub stops: Vec<usize>,
    /// Which lines this one lines up with; `None` lines up with none.
    pub key: Option<Key>,
    /// The comment ending the line (or making it up), in the source.
    pub comment: Option<Span>,
    /// Whether one blank line goes before it.
    pub blank_before: bool,
}

/// The shape of a line that lines up with its neighbours of the same shape.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) enum Key {
    /// `NAME = VALUE`: the `=` signs line up.
    Property,
    /// `KIND ARGUMENT? { NAME = VALUE  … }` on one line, keyed by its kind
    /// and property names: the headers and the cells line up as a table.
    Row(String),
}

impl Line {
    pub(super) fn new(depth: usize, blank_before: bool) -> Line {
        Line {
            depth,
            text: String::new(),
            stops: Vec::new(),
            key: None,
            comment: None,
            blank_before,
        }
    }

    /// The columns the line takes before its comment, indentation included.
    fn width(&self) -> usize {
        2 * self.depth + self.text.chars().count()
    }

    /// Whether `next`, the line after this one, lines up with it.
    fn aligns_with(&self, next: &Line) -> bool {
        self.key.is_some()
            && !next.blank_before
            && next.key == self.key
            && next.depth == self.depth
            && next.stops.len() == self.stops.len()
    }
}

/// The text of `lines`, comments taken from `source`.
pub(super) fn render(source: &str, mut lines: Vec<Line>) -> String {
    align_columns(&mut lines);
    let comment_columns = comment_columns(&lines);
    let mut text = String::with_capacity(source.len() + source.len() / 4);
    for (line, comment_column) in lines.iter().zip(comment_columns) {
        if line.text.is_empty() && line.comment.is_none() {
            continue;
        }
        if line.blank_before {
            text.push('\n');
        }
        pad(&mut text, 2 * line.depth);
        text.push_str(&line.text);
        if let Some(span) = line.comment {
            if !line.text.is_empty() {
                pad(&mut text, comment_column - line.width());
            }
            text.push_str(source[span.start..span.end].trim_end());
        }
        text.push('\n');
    }
    text
}

/// Pads the segments between stops of each group of lines that line up,
/// so that every segment ends in the same column in all of them.
fn align_columns(lines: &mut [Line]) {
    let mut start = 0;
    while start < lines.len() {
        let mut end = start + 1;
        while end < lines.len() && lines[start].aligns_with(&lines[end]) {
            end += 1;
        }
        if end - start > 1 {
            pad_group(&mut lines[start..end]);
        }
        start = end;
    }
}

fn pad_group(group: &mut [Line]) {
    let mut widths = vec![0; group[0].stops.len()];
    for line in group.iter() {
        for (width, segment) in widths.iter_mut().zip(segments(line)) {
            *width = (*width).max(segment.chars().count());
        }
    }
    for line in group.iter_mut() {
        let mut text = String::with_capacity(line.text.len() + 16);
        for (width, segment) in widths.iter().zip(segments(line)) {
            text.push_str(segment);
            pad(&mut text, width - segment.chars().count());
        }
        let last_stop = line.stops.last().copied().unwrap_or(0);
        text.push_str(&line.text[last_stop..]);
        line.text = text;
        line.stops.clear();
    }
}

/// The text before each stop, from the stop before it.
fn segments(line: &Line) -> impl Iterator<Item = &str> {
    let starts = std::iter::once(0).chain(line.stops.iter().copied());
    starts
        .zip(line.stops.iter().copied())
        .map(|(start, end)| &line.text[start..end])
}

/// For each line, the column its comment starts in: two blanks after the
/// longest code among the consecutive lines that end in a comment.
fn comment_columns(lines: &[Line]) -> Vec<usize> {
    let ends_in_comment = |line: &Line| line.comment.is_some() && !line.text.is_empty();
    let mut columns = vec![0; lines.len()];
    let mut start = 0;
    while start < lines.len() {
        let mut end = start + 1;
        if ends_in_comment(&lines[start]) {
            while end < lines.len() && ends_in_comment(&lines[end]) && !lines[end].blank_before {
                end += 1;
            }
            let widest = lines[start..end].iter().map(Line::width).max().unwrap_or(0);
            columns[start..end].fill(widest + 2);
        }
        start = end;
    }
    columns
}

fn pad(text: &mut String, blanks: usize) {
    text.extend(std::iter::repeat_n(' ', blanks));
}
