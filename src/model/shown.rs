//! What a person is shown of a file's findings, within a budget.
//!
//! miette quotes the source as it is: a control byte in the file reaches
//! the terminal, a line of 200 KB is printed whole, and a label over a
//! whole scenario quotes every line of it. [`Shown`] is a copy made for
//! rendering only: control characters (in the quoted lines and in every
//! message, label and help) are written as escapes (`\u{1b}`), long lines
//! are cut to a window around their labels, labels over many lines keep
//! their first line, long texts are shortened, and at most [`MAX_SHOWN`]
//! findings are shown, with a count of the rest. Spans are moved to the
//! copy's text, so every label stays where it was.

use std::fmt;

use miette::{MietteError, MietteSpanContents, Severity, SourceCode, SourceSpan, SpanContents};

use super::{Diagnostic, Diagnostics, Span};

/// At most this many findings of one file are shown.
pub(super) const MAX_SHOWN: usize = 50;
/// A label over more lines than this is shown on its first line only.
const MAX_LABEL_LINES: usize = 4;
/// A quoted line wider than this (escapes counted) is cut around its labels.
const MAX_LINE_WIDTH: usize = 120;
/// The width kept of a label on a line that is cut…
const LABEL_WIDTH: usize = 60;
/// …and on either side of it.
const CONTEXT_WIDTH: usize = 30;
/// Messages, labels and help are cut to this many characters.
const MAX_TEXT_CHARS: usize = 400;

/// A rendering copy of [`Diagnostics`] (see the module docs).
#[derive(Debug)]
pub(super) struct Shown {
    header: String,
    severity: Severity,
    source: QuotedSource,
    items: Vec<Diagnostic>,
}

impl Shown {
    pub(super) fn new(diagnostics: &Diagnostics) -> Self {
        let text = diagnostics.text();
        let mut items: Vec<Diagnostic> = diagnostics
            .items()
            .iter()
            .take(MAX_SHOWN)
            .cloned()
            .collect();
        for (span, _) in items.iter_mut().flat_map(|d| d.labels.iter_mut()) {
            *span = first_lines(text, *span);
        }
        let copy = Copy::of(text, &items);
        for d in &mut items {
            for (span, label) in &mut d.labels {
                *span = copy.moved(*span);
                *label = shown_text(label);
            }
            d.message = shown_text(&d.message);
            d.help = d
                .help
                .as_deref()
                .map(|help| shown_text(help).into_boxed_str());
        }
        let hidden = &diagnostics.items()[items.len()..];
        if !hidden.is_empty() {
            items.push(super::diagnostics::not_shown(
                hidden.len(),
                hidden.iter().any(Diagnostic::is_error),
            ));
        }
        let severity = if diagnostics.has_errors() {
            Severity::Error
        } else {
            Severity::Warning
        };
        Shown {
            header: shown_text(&diagnostics.to_string()),
            severity,
            source: QuotedSource {
                name: shown_text(diagnostics.name()),
                original: diagnostics.shared_text(),
                copy,
            },
            items,
        }
    }
}

impl fmt::Display for Shown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.header)
    }
}

impl std::error::Error for Shown {}

impl miette::Diagnostic for Shown {
    fn severity(&self) -> Option<Severity> {
        Some(self.severity)
    }
    fn source_code(&self) -> Option<&dyn SourceCode> {
        Some(&self.source)
    }
    fn related<'a>(&'a self) -> Option<Box<dyn Iterator<Item = &'a dyn miette::Diagnostic> + 'a>> {
        Some(Box::new(
            self.items.iter().map(|d| d as &dyn miette::Diagnostic),
        ))
    }
}

/// The copy's text, named. miette's own sources report as the line count
/// of a quoted snippet the number of the line where it ends, so two labels
/// far down a file looked close and were quoted as one snippet with every
/// line between them; this source reports the lines a snippet has. The
/// line and column it reports are those of the original text, so a label
/// on a cut line still names its place in the file.
#[derive(Debug)]
struct QuotedSource {
    name: String,
    original: std::sync::Arc<str>,
    copy: Copy,
}

impl SourceCode for QuotedSource {
    fn read_span<'a>(
        &'a self,
        span: &SourceSpan,
        context_lines_before: usize,
        context_lines_after: usize,
    ) -> Result<Box<dyn SpanContents<'a> + 'a>, MietteError> {
        let inner = self
            .copy
            .text
            .read_span(span, context_lines_before, context_lines_after)?;
        let lines = inner.data().iter().filter(|&&b| b == b'\n').count() + 1;
        let original_offset = self.copy.original_offset(span.offset());
        let place =
            self.original
                .as_ref()
                .read_span(&SourceSpan::from((original_offset, 0)), 0, 0)?;
        let contents = MietteSpanContents::new_named(
            self.name.clone(),
            inner.data(),
            *inner.span(),
            inner.line(),
            place.column(),
            lines,
        )
        .with_language("navsim");
        Ok(Box::new(contents))
    }
}

/// A character a terminal must not be sent raw: controls (other than line
/// breaks and tabs) and the marks that reorder text on screen. A `\r` is
/// part of a line break only before a `\n`.
fn needs_escape(c: char) -> bool {
    (c.is_control() && !matches!(c, '\n' | '\t' | '\r'))
        || matches!(c, '\u{200e}' | '\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
}

/// Whether the character `c` at byte `i` of `text` is escaped.
fn escapes_at(text: &str, i: usize, c: char) -> bool {
    needs_escape(c) || (c == '\r' && text.as_bytes().get(i + 1) != Some(&b'\n'))
}

fn escaped(c: char) -> String {
    c.escape_unicode().to_string()
}

/// The width `c` takes once shown.
fn width(c: char) -> usize {
    if needs_escape(c) {
        escaped(c).len()
    } else {
        1
    }
}

/// `text` with controls escaped and cut to [`MAX_TEXT_CHARS`].
fn shown_text(text: &str) -> String {
    let mut out = String::new();
    for (count, (i, c)) in text.char_indices().enumerate() {
        if count == MAX_TEXT_CHARS {
            let rest = text[i..].chars().count();
            out.push_str(&format!("… ({rest} more characters)"));
            break;
        }
        if escapes_at(text, i, c) {
            out.push_str(&escaped(c));
        } else {
            out.push(c);
        }
    }
    out
}

/// `span`, or its first line when it covers more than [`MAX_LABEL_LINES`].
fn first_lines(text: &str, span: Span) -> Span {
    let covered = &text[span.start..span.end];
    if covered.matches('\n').count() < MAX_LABEL_LINES {
        return span;
    }
    let first_end = covered.find('\n').map_or(span.end, |n| span.start + n);
    Span::new(span.start, first_end)
}

/// A replacement of `text[start..end]`.
#[derive(Debug)]
struct Edit {
    start: usize,
    end: usize,
    with: String,
}

/// The copy of the text: the original with edits on the quoted lines.
#[derive(Debug)]
struct Copy {
    text: String,
    /// The edits made, in order, with the copy's offset of each edit's
    /// start.
    edits: Vec<(Edit, usize)>,
}

impl Copy {
    fn of(text: &str, items: &[Diagnostic]) -> Self {
        let labels: Vec<Span> = items
            .iter()
            .flat_map(|d| d.labels.iter().map(|(span, _)| *span))
            .collect();
        let mut lines: Vec<(usize, usize)> = labels
            .iter()
            .flat_map(|span| quoted_lines(text, *span))
            .collect();
        lines.sort_unstable();
        lines.dedup();
        let edits = lines
            .into_iter()
            .flat_map(|line| line_edits(text, line, &labels));
        let mut copy = Copy {
            text: String::with_capacity(text.len()),
            edits: Vec::new(),
        };
        let mut copied = 0;
        for edit in edits {
            copy.text.push_str(&text[copied..edit.start]);
            let at = copy.text.len();
            copy.text.push_str(&edit.with);
            copied = edit.end;
            copy.edits.push((edit, at));
        }
        copy.text.push_str(&text[copied..]);
        copy
    }

    /// Where an offset of the original stands in the copy: inside an edit,
    /// at the end of its replacement.
    fn moved_offset(&self, offset: usize) -> usize {
        let after = self.edits.partition_point(|(e, _)| e.start < offset);
        match after.checked_sub(1).map(|i| &self.edits[i]) {
            None => offset,
            Some((edit, at)) if offset < edit.end => at + edit.with.len(),
            Some((edit, at)) => at + edit.with.len() + (offset - edit.end),
        }
    }

    /// Where an offset of the copy stands in the original: inside a
    /// replacement, at the start of what it replaced.
    fn original_offset(&self, offset: usize) -> usize {
        let after = self.edits.partition_point(|(_, at)| *at <= offset);
        match after.checked_sub(1).map(|i| &self.edits[i]) {
            None => offset,
            Some((edit, at)) if offset < at + edit.with.len() => edit.start,
            Some((edit, at)) => edit.end + (offset - at - edit.with.len()),
        }
    }

    fn moved(&self, span: Span) -> Span {
        let start = self.moved_offset(span.start);
        Span::new(start, self.moved_offset(span.end).max(start))
    }
}

/// The line `[start, end)` (without its line break) holding `offset`.
fn line_around(text: &str, offset: usize) -> (usize, usize) {
    let start = text[..offset].rfind('\n').map_or(0, |n| n + 1);
    let end = text[offset..].find('\n').map_or(text.len(), |n| offset + n);
    (start, end)
}

/// The lines miette quotes for a label: its own, and one on either side.
fn quoted_lines(text: &str, span: Span) -> Vec<(usize, usize)> {
    let first = line_around(text, span.start);
    let last = line_around(text, span.end);
    let mut lines = vec![first, last];
    if first.0 > 0 {
        lines.push(line_around(text, first.0 - 1));
    }
    if last.1 < text.len() {
        lines.push(line_around(text, last.1 + 1));
    }
    let mut inner = first.1;
    while inner < last.0 {
        let line = line_around(text, inner + 1);
        lines.push(line);
        inner = line.1;
    }
    lines
}

/// The edits of one quoted line: escapes, and for a line wider than
/// [`MAX_LINE_WIDTH`], `…` for what lies outside the windows around its
/// labels (the start of the line when none stands on it).
fn line_edits(text: &str, (start, end): (usize, usize), labels: &[Span]) -> Vec<Edit> {
    let line = &text[start..end];
    let mut kept = vec![(start, end)];
    if line.chars().map(width).sum::<usize>() > MAX_LINE_WIDTH {
        kept = labels
            .iter()
            .filter(|s| s.start <= end && s.end >= start)
            .map(|s| {
                let from = s.start.max(start);
                let core_end = advance(text, from, s.end.min(end), LABEL_WIDTH);
                (
                    retreat(text, start, from, CONTEXT_WIDTH),
                    advance(text, core_end, end, CONTEXT_WIDTH),
                )
            })
            .collect();
        if kept.is_empty() {
            kept.push((start, advance(text, start, end, MAX_LINE_WIDTH / 2)));
        }
        kept.sort_unstable();
        kept.dedup_by(|next, previous| {
            let overlaps = next.0 <= previous.1;
            if overlaps {
                previous.1 = previous.1.max(next.1);
            }
            overlaps
        });
    }
    let mut edits = Vec::new();
    let mut position = start;
    for (from, to) in kept {
        if from > position {
            edits.push(Edit {
                start: position,
                end: from,
                with: "…".to_owned(),
            });
        }
        edits.extend(escapes(text, from, to));
        position = to;
    }
    if position < end {
        edits.push(Edit {
            start: position,
            end,
            with: "…".to_owned(),
        });
    }
    edits
}

fn escapes(text: &str, from: usize, to: usize) -> impl Iterator<Item = Edit> + '_ {
    text[from..to]
        .char_indices()
        .filter(move |&(i, c)| escapes_at(text, from + i, c))
        .map(move |(i, c)| Edit {
            start: from + i,
            end: from + i + c.len_utf8(),
            with: escaped(c),
        })
}

/// The offset reached from `from` towards `limit` within `budget` of width.
fn advance(text: &str, from: usize, limit: usize, budget: usize) -> usize {
    let mut used = 0;
    for (i, c) in text[from..limit].char_indices() {
        used += width(c);
        if used > budget {
            return from + i;
        }
    }
    limit
}

/// The offset reached from `from` back towards `limit` within `budget`.
fn retreat(text: &str, limit: usize, from: usize, budget: usize) -> usize {
    let mut used = 0;
    for (i, c) in text[limit..from].char_indices().rev() {
        used += width(c);
        if used > budget {
            return limit + i + c.len_utf8();
        }
    }
    limit
}
