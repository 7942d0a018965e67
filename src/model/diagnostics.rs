//! Every diagnostic the compiler can report, each a named constructor.
//!
//! A [`Diagnostic`] is one finding: a code (`navsim::…`), a message, a
//! primary label at the fault, secondary labels for context ("first defined
//! here"), and help phrased as an instruction. [`Diagnostics`] holds all the
//! findings of one file of one severity, with the file's text, and shows
//! them through miette's `related`, sorted by position.

use std::fmt;
use std::sync::Arc;

use miette::{LabeledSpan, NamedSource, Severity, SourceCode};

use super::{collate, Span};
use crate::number::{plural, Sig};
use crate::syntax::Hint;

/// One finding in a file.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    /// `navsim::unknown_property` and so on; stable, for scripts and tests.
    pub code: &'static str,
    pub severity: Severity,
    pub message: String,
    /// The primary label first, then secondary ones.
    pub labels: Vec<(Span, String)>,
    /// (A `Box<str>`, like `iteration`'s slice, for the size of `Result`s.)
    pub help: Option<Box<str>>,
    /// A finding shown under this one, maybe in a text of its own: the
    /// place in the file that a `--set` error concerns. (Boxed, like
    /// `source`, so that a `Diagnostic` stays small in every `Result`.)
    pub note: Option<Box<Diagnostic>>,
    /// The text the labels point into when it is not the one of the
    /// enclosing [`Diagnostics`] (a note about the file under a `--set`
    /// error).
    pub source: Option<Box<OwnSource>>,
    /// The loop iterations it was found in, outermost loop first (`i = 3`):
    /// what tells apart the copies of one fault in a loop body.
    /// (A boxed slice, not a `Vec`: every `Result` carrying a `Diagnostic`
    /// stays under clippy's `result_large_err` size.)
    pub iteration: Box<[(String, f64)]>,
    /// A count of findings not reported one by one: shown after them.
    pub summary: bool,
}

/// A named text a diagnostic's labels point into.
#[derive(Debug, Clone)]
pub struct OwnSource(NamedSource<Arc<str>>);

impl OwnSource {
    pub fn new(name: &str, text: Arc<str>) -> Self {
        OwnSource(NamedSource::new(name, text).with_language("navsim"))
    }
}

impl PartialEq for OwnSource {
    fn eq(&self, other: &Self) -> bool {
        self.0.name() == other.0.name() && self.0.inner() == other.0.inner()
    }
}

impl Diagnostic {
    fn error(code: &'static str, message: impl Into<String>) -> Self {
        Diagnostic {
            code,
            severity: Severity::Error,
            message: message.into(),
            labels: Vec::new(),
            help: None,
            note: None,
            source: None,
            iteration: Box::default(),
            summary: false,
        }
    }

    fn warning(code: &'static str, message: impl Into<String>) -> Self {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(code, message)
        }
    }

    fn label(mut self, span: Span, text: impl Into<String>) -> Self {
        self.labels.push((span, text.into()));
        self
    }

    fn help(mut self, text: impl Into<String>) -> Self {
        self.help = Some(text.into().into_boxed_str());
        self
    }

    fn summary(mut self) -> Self {
        self.summary = true;
        self
    }

    /// Records that this was found in the iteration `variable = value` of
    /// a loop around the iterations already recorded.
    pub fn found_in_iteration(&mut self, variable: &str, value: f64) {
        let mut iteration = std::mem::take(&mut self.iteration).into_vec();
        iteration.insert(0, (variable.to_owned(), value));
        self.iteration = iteration.into_boxed_slice();
    }

    /// Replaces the help text.
    pub fn with_help(self, text: impl Into<String>) -> Self {
        self.help(text)
    }

    /// The same diagnostic with its labels pointing into `source`.
    pub fn in_source(self, source: OwnSource) -> Self {
        Diagnostic {
            source: Some(Box::new(source)),
            ..self
        }
    }

    /// The primary label's span (or an empty span at 0).
    pub fn primary_span(&self) -> Span {
        self.labels.first().map_or_else(Span::default, |l| l.0)
    }

    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Diagnostic {}

impl miette::Diagnostic for Diagnostic {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        Some(Box::new(self.code))
    }
    fn severity(&self) -> Option<Severity> {
        Some(self.severity)
    }
    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.help
            .as_ref()
            .map(|h| Box::new(h) as Box<dyn fmt::Display>)
    }
    fn source_code(&self) -> Option<&dyn SourceCode> {
        self.source.as_deref().map(|s| &s.0 as &dyn SourceCode)
    }
    fn related<'a>(&'a self) -> Option<Box<dyn Iterator<Item = &'a dyn miette::Diagnostic> + 'a>> {
        let note = self.note.as_deref()?;
        Some(Box::new(std::iter::once(note as &dyn miette::Diagnostic)))
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        let labels = self.labels.iter().enumerate().map(|(i, (span, text))| {
            let label = Some(text.clone()).filter(|t| !t.is_empty());
            if i == 0 {
                LabeledSpan::new_primary_with_span(label, *span)
            } else {
                LabeledSpan::new_with_span(label, *span)
            }
        });
        Some(Box::new(labels))
    }
}

/// All the findings of one severity in one file, with the file's text.
#[derive(Debug, Clone)]
pub struct Diagnostics {
    source: NamedSource<Arc<str>>,
    text: Arc<str>,
    items: Vec<Diagnostic>,
}

impl Diagnostics {
    /// Collects `items` for the file `name` with text `text`, in report
    /// order, without repeats (see [`collate::collate`]).
    pub fn new(name: &str, text: Arc<str>, items: Vec<Diagnostic>) -> Self {
        Diagnostics {
            source: NamedSource::new(name, text.clone()).with_language("navsim"),
            text,
            items: collate::collate(items),
        }
    }

    /// The file name the diagnostics refer to.
    pub fn name(&self) -> &str {
        self.source.name()
    }
    /// The text the spans point into (invalid UTF-8 replaced by `U+FFFD`).
    pub fn text(&self) -> &str {
        &self.text
    }
    /// The text, shared rather than copied.
    pub(super) fn shared_text(&self) -> Arc<str> {
        self.text.clone()
    }
    pub fn items(&self) -> &[Diagnostic] {
        &self.items
    }
    pub fn len(&self) -> usize {
        self.items.len()
    }
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }
    pub fn has_errors(&self) -> bool {
        self.items.iter().any(Diagnostic::is_error)
    }
    /// The codes in report order, for tests and scripts.
    pub fn codes(&self) -> Vec<&'static str> {
        self.items.iter().map(|d| d.code).collect()
    }
}

impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let errors = self.items.iter().filter(|d| d.is_error()).count();
        let warnings = self.items.len() - errors;
        let mut parts = Vec::new();
        if errors > 0 {
            parts.push(plural(errors, "error"));
        }
        if warnings > 0 {
            parts.push(plural(warnings, "warning"));
        }
        write!(f, "{}: {}", self.name(), parts.join(" and "))
    }
}

impl std::error::Error for Diagnostics {}

impl miette::Diagnostic for Diagnostics {
    fn severity(&self) -> Option<Severity> {
        Some(if self.has_errors() {
            Severity::Error
        } else {
            Severity::Warning
        })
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

/// The closest of `candidates` to `word`, when it is close enough to be a
/// likely typo.
pub(super) fn closest<'a>(
    word: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).max(1);
    candidates
        .into_iter()
        .map(|c| (strsim::damerau_levenshtein(word, c), c))
        .filter(|&(distance, c)| distance <= limit && c != word)
        .min_by_key(|&(distance, _)| distance)
        .map(|(_, c)| c)
}

fn did_you_mean<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<String> {
    closest(word, candidates).map(|c| format!("did you mean `{c}`?"))
}

/// `a`, `a or b`, `a, b or c`.
pub(super) fn one_of(words: &[&str]) -> String {
    match words {
        [] => String::new(),
        [only] => (*only).to_owned(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

/// `a`, `a and b`, `a, b and c`.
fn all_of(words: &[&str]) -> String {
    match words {
        [] => String::new(),
        [only] => (*only).to_owned(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

fn quoted(words: &[&str]) -> Vec<String> {
    words.iter().map(|w| format!("`{w}`")).collect()
}

fn quoted_list(words: &[&str]) -> String {
    let quoted = quoted(words);
    let refs: Vec<&str> = quoted.iter().map(String::as_str).collect();
    one_of(&refs)
}

fn quoted_all(words: &[&str]) -> String {
    let quoted = quoted(words);
    let refs: Vec<&str> = quoted.iter().map(String::as_str).collect();
    all_of(&refs)
}

/// `a` or `an` before a word shown in backticks.
fn article(word: &str) -> &'static str {
    if word.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    }
}

/// A number as a message shows it: six significant digits, in scientific
/// notation when it is too small or too large for that (`1e-300`, not three
/// hundred zeros).
fn short(x: f64) -> String {
    Sig(x).to_string()
}

// ---------------------------------------------------------------- input --

/// The code of [`already_reported`], which [`Diagnostics::new`] drops.
pub(super) const ALREADY_REPORTED: &str = "navsim::already_reported";

/// A use of a name whose definition failed and was reported already: it
/// stops evaluation without a second, confusing message.
pub(super) fn already_reported(span: Span) -> Diagnostic {
    Diagnostic::error(ALREADY_REPORTED, "").label(span, "")
}

pub(super) fn syntax_error(
    span: Span,
    expected: &[String],
    found: &str,
    opened: Option<Span>,
    hint: Option<&Hint>,
) -> Diagnostic {
    let refs: Vec<&str> = expected.iter().map(String::as_str).collect();
    let message = if refs.is_empty() {
        format!("unexpected {found}")
    } else {
        format!("expected {}, found {found}", one_of(&refs))
    };
    let label = if refs.is_empty() {
        "not expected here".to_owned()
    } else {
        format!("expected {}", one_of(&refs))
    };
    let diagnostic = Diagnostic::error("navsim::syntax", message).label(span, label);
    let diagnostic = match (opened, hint) {
        (Some(open), Some(Hint::Unclosed { block, .. })) => diagnostic
            .label(open, format!("`{block}` opened here is never closed"))
            .help(format!("add the `}}` that closes `{block}`")),
        (Some(open), _) => diagnostic
            .label(open, "opened here")
            .help("close every bracket that is opened"),
        (None, _) => diagnostic,
    };
    match hint {
        Some(hint) => syntax_hint(diagnostic, hint),
        None => match misspelt_keyword(found, &refs) {
            Some(help) => diagnostic.help(help),
            None => diagnostic,
        },
    }
}

/// Adds what `hint` shows to a syntax error.
fn syntax_hint(diagnostic: Diagnostic, hint: &Hint) -> Diagnostic {
    match hint {
        Hint::ColonForEquals => {
            diagnostic.help("a property is set with `=`: write e.g. `start = (1, 1)`")
        }
        Hint::NothingOpen { last_closed } => {
            let diagnostic = match last_closed {
                Some(closed) => diagnostic.label(
                    closed.closer,
                    format!("`{}` is closed already here", closed.block),
                ),
                None => diagnostic,
            };
            diagnostic.help("remove this `}`: no block is open here")
        }
        Hint::ClosedEarly(closed) => diagnostic
            .label(closed.closer, format!("this `}}` closes `{}`", closed.block))
            .help(format!(
                "only `let` and `scenario` stand outside a scenario: if this belongs to `{}`, remove the `}}` that closes it early",
                closed.block
            )),
        Hint::Unclosed {
            misplaced_close: Some(close),
            ..
        } => diagnostic.label(*close, "this `}` is indented like an outer block's"),
        Hint::Unclosed { .. } => diagnostic,
    }
}

/// `did you mean `scenario`?` when `found` is a word close to a keyword
/// the grammar expected.
fn misspelt_keyword(found: &str, expected: &[&str]) -> Option<String> {
    let keywords = expected
        .iter()
        .filter_map(|e| unquote(e))
        .filter(|k| k.bytes().all(|b| b.is_ascii_lowercase()));
    did_you_mean(unquote(found)?, keywords)
}

/// The word inside backticks, e.g. `scenario` of "`scenario`".
fn unquote(text: &str) -> Option<&str> {
    text.strip_prefix('`')?.strip_suffix('`')
}

pub(super) fn spaced_unit(span: Span, number: &str, unit: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::spaced_unit",
        format!("a unit is written right after its number, without a space: `{number}{unit}`"),
    )
    .label(span, "this unit stands apart from its number")
    .help(format!("write `{number}{unit}`"))
}

pub(super) fn degree_sign(span: Span, number: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::degree_sign",
        "angles in degrees are written with `deg`, not `°`",
    )
    .label(span, "not part of the language")
    .help(format!("write `{number}deg`"))
}

/// The count of findings past [`super::shown::MAX_SHOWN`], which are not
/// rendered.
pub(super) fn not_shown(count: usize, any_error: bool) -> Diagnostic {
    let message = format!("{count} more findings are not shown");
    let diagnostic = if any_error {
        Diagnostic::error("navsim::not_shown", message)
    } else {
        Diagnostic::warning("navsim::not_shown", message)
    };
    diagnostic.help("fix the findings above and check the file again")
}

pub(super) fn nesting_too_deep(span: Span, limit: usize) -> Diagnostic {
    Diagnostic::error(
        "navsim::nesting_too_deep",
        format!("brackets nest deeper than {limit} levels"),
    )
    .label(span, format!("this bracket is level {}", limit + 1))
    .help("simplify the expression: use `let` for intermediate values")
}

/// Readers stop one byte past the limit, so the size beyond it is unknown.
pub(super) fn file_too_large(limit: usize) -> Diagnostic {
    Diagnostic::error(
        "navsim::file_too_large",
        format!("the file is larger than {limit} bytes, the most navsim reads"),
    )
    .help("generate repeated obstacles with a `for` loop instead of writing them out")
}

pub(super) fn invalid_utf8(offset: usize, width: usize) -> Diagnostic {
    Diagnostic::error(
        "navsim::invalid_utf8",
        format!("the file is not valid UTF-8: bad byte at offset {offset}"),
    )
    .label(Span::new(offset, offset + width), "not UTF-8")
    .help("save the file as UTF-8")
}

pub(super) fn no_scenario(end: usize) -> Diagnostic {
    Diagnostic::error("navsim::no_scenario", "the file holds no scenario")
        .label(Span::new(end, end), "the file ends here")
        .help("add a `scenario \"name\" { … }` block with a robot, a target and `d_max`")
}

// ---------------------------------------------------------------- names --

pub(super) fn unknown_block(span: Span, kind: &str, context: &str, known: &[&str]) -> Diagnostic {
    Diagnostic::error(
        "navsim::unknown_block",
        format!("unknown block `{kind}` in {context}"),
    )
    .label(span, "unknown block")
    .help(
        did_you_mean(kind, known.iter().copied())
            .unwrap_or_else(|| format!("{context} may hold {}", quoted_list(known))),
    )
}

pub(super) fn misplaced_block(span: Span, kind: &str, context: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::misplaced_block",
        format!("{} `{kind}` block can't stand in {context}", article(kind)),
    )
    .label(span, "not allowed here")
    .help(format!("move `{kind}` to the scenario's body"))
}

pub(super) fn sweep_in_loop(span: Span) -> Diagnostic {
    Diagnostic::error(
        "navsim::misplaced_item",
        "a `sweep` can't stand in a `for` loop",
    )
    .label(span, "not allowed here")
    .help("put `sweep` at the top level of the scenario's body")
}

pub(super) fn misplaced_item(span: Span, what: &str, context: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::misplaced_item",
        format!("{what} can't stand in {context}"),
    )
    .label(span, "not allowed here")
    .help(format!(
        "{context} holds only properties; move this to the scenario's body"
    ))
}

pub(super) fn unknown_robot_kind(span: Span, kind: &str, known: &[&str]) -> Diagnostic {
    Diagnostic::error(
        "navsim::unknown_robot_kind",
        format!("unknown robot kind `{kind}`"),
    )
    .label(span, "unknown robot kind")
    .help(
        did_you_mean(kind, known.iter().copied())
            .unwrap_or_else(|| format!("write one of {}", quoted_list(known))),
    )
}

pub(super) fn unknown_solver_method(span: Span, method: &str, known: &[&str]) -> Diagnostic {
    Diagnostic::error(
        "navsim::unknown_solver_method",
        format!("unknown solver method `{method}`"),
    )
    .label(span, "unknown method")
    .help(
        did_you_mean(method, known.iter().copied())
            .unwrap_or_else(|| format!("write one of {}", quoted_list(known))),
    )
}

pub(super) fn unknown_law(span: Span, law: &str, known: &[&str]) -> Diagnostic {
    Diagnostic::error("navsim::unknown_law", format!("unknown law `{law}`"))
        .label(span, "unknown law")
        .help(
            did_you_mean(law, known.iter().copied())
                .unwrap_or_else(|| format!("write one of {}", quoted_list(known))),
        )
}

/// A `--law` with nothing in it.
pub(super) fn empty_law_spec(span: Span, known: &[&str]) -> Diagnostic {
    Diagnostic::error("navsim::missing_kind", "`--law` names no law")
        .label(span, "law missing here")
        .help(format!(
            "write one of {}, optionally with its parameters: `apf {{ eta = 2 }}`",
            quoted_list(known)
        ))
}

/// `robot { … }` or `solver { … }` without the word that picks its kind.
pub(super) fn missing_block_kind(span: Span, block: &str, known: &[&str]) -> Diagnostic {
    Diagnostic::error(
        "navsim::missing_kind",
        format!("`{block}` needs a kind: {}", quoted_list(known)),
    )
    .label(span, "kind missing here")
    .help(format!("write `{block} {} {{ … }}`", known[0]))
}

pub(super) fn unexpected_argument(span: Span, block: &str, what: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::unexpected_argument",
        format!("`{block}` takes no {what}"),
    )
    .label(span, format!("remove this {what}"))
    .help(format!("write `{block} {{ … }}`"))
}

pub(super) fn unknown_property(
    span: Span,
    property: &str,
    context: &str,
    known: &[&str],
) -> Diagnostic {
    Diagnostic::error(
        "navsim::unknown_property",
        format!("unknown property `{property}` in {context}"),
    )
    .label(span, "unknown property")
    .help(
        did_you_mean(property, known.iter().copied())
            .unwrap_or_else(|| format!("{context} has the properties {}", quoted_all(known))),
    )
}

pub(super) fn unknown_name<'a>(
    span: Span,
    name: &str,
    in_scope: impl IntoIterator<Item = &'a str>,
) -> Diagnostic {
    Diagnostic::error("navsim::unknown_name", format!("unknown name `{name}`"))
        .label(span, "not defined")
        .help(
            did_you_mean(name, in_scope)
                .unwrap_or_else(|| format!("define it first with `let {name} = …`")),
        )
}

/// The time `t` in a value that must be constant.
pub(super) fn only_positions_move(span: Span) -> Diagnostic {
    Diagnostic::error(
        "navsim::only_positions_move",
        "only positions and angles may move",
    )
    .label(span, "the simulation time `t` can't be used here")
    .help(format!(
        "`t` may appear in {}; everything else is constant (a `let t = …` or a loop variable `t` makes `t` a constant)",
        crate::model::motion::MOVING_PROPERTIES_TEXT
    ))
}

/// A constant inside a moving value that is not finite.
pub(super) fn non_finite_in_motion(span: Span, value: f64) -> Diagnostic {
    non_finite(span, value).with_help("every constant part of a moving value must be finite")
}

pub(super) fn unknown_function(span: Span, name: &str, known: &[&str]) -> Diagnostic {
    Diagnostic::error(
        "navsim::unknown_function",
        format!("unknown function `{name}`"),
    )
    .label(span, "unknown function")
    .help(
        did_you_mean(name, known.iter().copied())
            .unwrap_or_else(|| format!("the functions are {}", quoted_list(known))),
    )
}

pub(super) fn wrong_argument_count(
    span: Span,
    function: &str,
    expected: &str,
    found: usize,
) -> Diagnostic {
    Diagnostic::error(
        "navsim::argument_count",
        format!(
            "`{function}` takes {expected}, but {}",
            match found {
                0 => "none was given".to_owned(),
                1 => "1 was given".to_owned(),
                n => format!("{n} were given"),
            }
        ),
    )
    .label(
        span,
        match found {
            1 => "1 argument".to_owned(),
            n => format!("{n} arguments"),
        },
    )
    .help(format!("call `{function}` with {expected}"))
}

// ------------------------------------------------- missing and duplicate --

/// `context` names the block as messages show it, quotes included
/// (`` `robot point_mass` ``).
pub(super) fn missing_property(
    block_span: Span,
    context: &str,
    property: &str,
    example: &str,
) -> Diagnostic {
    Diagnostic::error(
        "navsim::missing_property",
        format!("{context} needs `{property}`"),
    )
    .label(block_span, format!("`{property}` missing"))
    .help(format!("add `{property} = {example}`"))
}

pub(super) fn missing_robot(scenario_span: Span, scenario: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::missing_robot",
        format!("scenario \"{scenario}\" has no robot"),
    )
    .label(scenario_span, "no `robot` block in this scenario")
    .help("add `robot point_mass { start = (x, y) }`")
}

pub(super) fn missing_target(scenario_span: Span, scenario: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::missing_target",
        format!("scenario \"{scenario}\" has no target"),
    )
    .label(scenario_span, "no `target` block in this scenario")
    .help("add `target { center = (x, y) }`")
}

pub(super) fn missing_d_max(scenario_span: Span, scenario: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::missing_d_max",
        format!("scenario \"{scenario}\" does not set `d_max`"),
    )
    .label(scenario_span, "`d_max` missing")
    .help("add `d_max = 1`: the sensing margin around every obstacle")
}

pub(super) fn duplicate_property(second: Span, first: Span, property: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::duplicate_property",
        format!("`{property}` is set twice"),
    )
    .label(second, "set again here")
    .label(first, "first set here")
    .help(format!("remove one of the two `{property}`"))
}

pub(super) fn duplicate_block(second: Span, first: Span, block: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::duplicate_block",
        format!("a scenario has at most one `{block}`"),
    )
    .label(second, "second one here")
    .label(first, "first defined here")
    .help(format!(
        "remove one `{block}` block (a `for` loop repeats what is inside it)"
    ))
}

pub(super) fn duplicate_scenario(second: Span, first: Span, name: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::duplicate_scenario",
        format!("two scenarios are named \"{name}\""),
    )
    .label(second, "second one here")
    .label(first, "first defined here")
    .help("give every scenario of a file its own name")
}

pub(super) fn empty_scenario_name(span: Span) -> Diagnostic {
    Diagnostic::error("navsim::empty_name", "a scenario's name can't be empty")
        .label(span, "empty name")
        .help("write a name between the quotes, e.g. `scenario \"fig1\"`")
}

// ---------------------------------------------------------------- values --

pub(super) fn wrong_type(span: Span, expected: &str, found: &str, context: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::wrong_type",
        format!("{context} must be {expected}, not {found}"),
    )
    .label(span, format!("this is {found}"))
    .help(match (expected, found) {
        ("a pair", "a list") => {
            "a pair is written in parentheses, e.g. `(1, 1)`; square brackets make a list (of a polyline's points, or of a sweep's values)"
        }
        ("a number", _) => "write a single number, e.g. `1.5`",
        ("a list of points", _) => "write the points in square brackets, e.g. `[(0, 0), (4, 0), (4, 3)]`",
        ("true or false", _) => "write `true` or `false`",
        _ => "write a pair, e.g. `(1.5, 2)`",
    })
}

/// An element of a list of points that is not a point.
pub(super) fn not_a_point(span: Span, found: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::not_a_point",
        format!("each element of a list of points must be a pair, not {found}"),
    )
    .label(span, format!("this is {found}"))
    .help("write each point as a pair in parentheses: `[(0, 0), (4, 0)]`")
}

/// `[]` where a list of points is expected.
pub(super) fn empty_list(span: Span) -> Diagnostic {
    Diagnostic::error("navsim::empty_list", "this list has no elements")
        .label(span, "an empty list")
        .help("list the points in the brackets, e.g. `[(0, 0), (4, 0)]`")
}

/// A string inside an expression, where only a whole property value may be one.
pub(super) fn misplaced_string(span: Span) -> Diagnostic {
    Diagnostic::error(
        "navsim::misplaced_string",
        "a string can only be a whole property value, not part of an expression",
    )
    .label(span, "a string here")
    .help("strings name a choice, as in `turn = \"gradient\"`; write numbers and pairs without quotes")
}

/// `words` as the docs and messages show them: `"centre"` or `"gradient"`.
pub(super) fn quoted_words(words: &[&str]) -> String {
    let quoted: Vec<String> = words.iter().map(|w| format!("\"{w}\"")).collect();
    let refs: Vec<&str> = quoted.iter().map(String::as_str).collect();
    quoted_list(&refs)
}

pub(super) fn unknown_choice(span: Span, property: &str, word: &str, words: &[&str]) -> Diagnostic {
    Diagnostic::error(
        "navsim::unknown_choice",
        format!("`{property}` can't be \"{word}\""),
    )
    .label(span, "unknown choice")
    .help(match closest(word, words.iter().copied()) {
        Some(close) => format!("did you mean `\"{close}\"`?"),
        None => format!("write one of {}", quoted_words(words)),
    })
}

/// A number or pair given to a property that takes one of `words`.
pub(super) fn not_a_choice(span: Span, property: &str, words: &[&str], found: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::wrong_type",
        format!(
            "`{property}` must be one of {}, not {found}",
            quoted_words(words)
        ),
    )
    .label(span, format!("this is {found}"))
    .help(format!(
        "write the word in double quotes, e.g. `{property} = \"{}\"`",
        words[0]
    ))
}

pub(super) fn invalid_operands(op_span: Span, op: &str, left: &str, right: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::invalid_operands",
        format!("`{op}` can't combine {left} and {right}"),
    )
    .label(op_span, format!("{left} {op} {right}"))
    .help("pairs add to pairs and scale by numbers; everything else takes numbers")
}

pub(super) fn non_finite(span: Span, value: f64) -> Diagnostic {
    let what = if value.is_nan() {
        "not a number".to_owned()
    } else {
        format!("{value}")
    };
    Diagnostic::error(
        "navsim::non_finite",
        format!("this value is not finite ({what})"),
    )
    .label(span, "evaluates to a non-finite value")
    .help("check for a division by zero, a huge exponent or a function outside its domain")
}

pub(super) fn out_of_range(span: Span, what: &str, requirement: &str, value: f64) -> Diagnostic {
    Diagnostic::error(
        "navsim::out_of_range",
        format!("{what} must be {requirement}, but it is {}", short(value)),
    )
    .label(span, format!("must be {requirement}"))
    .help(format!("give {what} a value {requirement}"))
}

pub(super) fn empty_workspace(span: Span, axis: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::empty_workspace",
        format!("the workspace's `min.{axis}` is not below its `max.{axis}`"),
    )
    .label(span, "empty workspace")
    .help("make `min` the lower-left corner and `max` the upper-right one")
}

pub(super) fn non_integer_range(span: Span, value: f64) -> Diagnostic {
    Diagnostic::error(
        "navsim::non_integer_range",
        format!("a `for` range runs over integers, but this bound is {value}"),
    )
    .label(span, "not an integer")
    .help("use integer bounds and scale inside the loop, e.g. `x = 0.5 * i`")
}

pub(super) fn empty_range(span: Span, start: f64, end: f64) -> Diagnostic {
    Diagnostic::error(
        "navsim::empty_range",
        format!("the range {start}..{end} is empty"),
    )
    .label(span, "runs zero times")
    .help("the end of a `for` range is excluded: write `A..B` with B > A")
}

pub(super) fn range_too_large(span: Span, count: f64, limit: usize) -> Diagnostic {
    Diagnostic::error(
        "navsim::range_too_large",
        format!("this loop would run {count} times; the limit is {limit}"),
    )
    .label(span, "too many iterations")
    .help("shrink the range")
}

pub(super) fn unrolling_too_large(span: Span, limit: usize) -> Diagnostic {
    Diagnostic::error(
        "navsim::unrolling_too_large",
        format!("unrolling the loops of this scenario takes more than {limit} iterations"),
    )
    .label(span, "nested loops here multiply")
    .help("shrink the ranges of the nested loops")
}

/// A polyline with fewer than two points.
pub(super) fn too_few_points(span: Span, count: usize) -> Diagnostic {
    Diagnostic::error(
        "navsim::too_few_points",
        format!("a polyline needs at least two points, but this one has {count}"),
    )
    .label(span, "one point")
    .help("list two or more points, e.g. `[(0, 0), (4, 0)]`; a single point is `segment { from = (x, y)  to = (x, y) }`")
}

/// An arc whose `to` is its `from` (modulo a full turn): no arc at all.
pub(super) fn degenerate_arc(to: Span, from: Span) -> Diagnostic {
    Diagnostic::error(
        "navsim::degenerate_arc",
        "this arc ends where it starts, so it sweeps no angle",
    )
    .label(to, "`to` is `from` modulo a full turn")
    .label(from, "the arc starts here")
    .help("an arc runs counter-clockwise from `from` to `to`: give them different directions (a full ring is two arcs)")
}

/// An obstacle or wall over an RP arm's base, which its body always crosses.
pub(super) fn obstacle_over_arm_base(obstacle: Span, robot: Span, name: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::obstacle_over_arm_base",
        format!("obstacle {name} covers the RP arm's base at the origin"),
    )
    .label(obstacle, format!("obstacle {name} holds the origin"))
    .label(robot, "this arm is anchored at the origin")
    .help("the arm's body runs from the origin to its end-effector, so it would start inside this obstacle: move the obstacle off the origin")
}

pub(super) fn arm_body_across_obstacle(start: Span, obstacle: Span, name: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::arm_body_across_obstacle",
        format!("the RP arm's body starts across obstacle {name}"),
    )
    .label(start, "the end-effector starts here")
    .label(
        obstacle,
        "the body, from the base at the origin to the start, crosses this obstacle",
    )
    .help("move the start so that the segment from the origin to it clears the obstacle, or move the obstacle off that segment")
}

pub(super) fn too_many_obstacles(span: Span, limit: usize) -> Diagnostic {
    Diagnostic::error(
        "navsim::too_many_obstacles",
        format!("this scenario has more than {limit} obstacles"),
    )
    .label(
        span,
        format!("obstacle number {} comes from here", limit + 1),
    )
    .help("shrink the loops that generate obstacles")
}

// ---------------------------------------------------------------- sweeps --

pub(super) fn duplicate_sweep(second: Span, first: Span, name: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::duplicate_sweep",
        format!("`{name}` is swept twice"),
    )
    .label(second, "swept again here")
    .label(first, "first swept here")
    .help("sweep each name once; list all its values in one `sweep`")
}

pub(super) fn empty_sweep(span: Span) -> Diagnostic {
    Diagnostic::error("navsim::empty_sweep", "this sweep has no values")
        .label(span, "no values")
        .help("give at least one value, e.g. `[0.5, 1, 2]` or `0.5..2 step 0.5`")
}

pub(super) fn too_many_instances(span: Span, limit: usize) -> Diagnostic {
    Diagnostic::error(
        "navsim::too_many_instances",
        format!("the sweeps of this scenario make more than {limit} instances"),
    )
    .label(span, "the product of the sweeps passes the limit here")
    .help("sweep fewer values, or split the sweep over several scenarios")
}

// ------------------------------------------------------------- overrides --

pub(super) fn malformed_override(span: Span) -> Diagnostic {
    Diagnostic::error(
        "navsim::malformed_override",
        "an override must look like `NAME=VALUE`",
    )
    .label(span, "no `=` here")
    .help("write e.g. `--set d_max=2` or `--set solver.dt=0.001`")
}

pub(super) fn unknown_override(span: Span, name: &str, candidates: &[String]) -> Diagnostic {
    let refs: Vec<&str> = candidates.iter().map(String::as_str).collect();
    Diagnostic::error(
        "navsim::unknown_override",
        format!("`--set {name}` names neither a file-level `let` nor a scenario property"),
    )
    .label(span, "unknown name")
    .help(did_you_mean(name, refs.iter().copied()).unwrap_or_else(|| {
        "override a top-level `let` by its name, or a property such as `d_max`, `robot.speed` or `solver.dt`".to_owned()
    }))
}

/// `--set robot.LABEL.…` with a label no robot of the file has.
pub(super) fn unknown_robot_label(span: Span, label: &str, labels: &[String]) -> Diagnostic {
    let refs = labels.iter().map(String::as_str);
    let help = match labels.is_empty() {
        true => {
            "the file has no fleet: `robot.speed`, `robot.radius` … set its one robot".to_owned()
        }
        false => did_you_mean(label, refs).unwrap_or_else(|| {
            let quoted: Vec<String> = labels.iter().map(|l| format!("`{l}`")).collect();
            let quoted: Vec<&str> = quoted.iter().map(String::as_str).collect();
            format!("the robots are labelled {}", one_of(&quoted))
        }),
    };
    Diagnostic::error(
        "navsim::unknown_robot_label",
        format!("no robot of the file is labelled \"{label}\""),
    )
    .label(span, "no robot has this label")
    .help(help)
}

/// A note about the file under a `--set` error, labelled at `span`; its
/// source is set with [`Diagnostic::in_source`] where the file is known.
pub(super) fn file_note(span: Span, message: &str, label: &str) -> Diagnostic {
    Diagnostic {
        severity: Severity::Advice,
        ..Diagnostic::error("navsim::note", message)
    }
    .label(span, label)
}

/// Attaches `note` under `diagnostic`.
pub(super) fn with_note(diagnostic: Diagnostic, note: Diagnostic) -> Diagnostic {
    Diagnostic {
        note: Some(Box::new(note)),
        ..diagnostic
    }
}

pub(super) fn override_defeats_sweep(span: Span, path: &str, swept: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::override_defeats_sweep",
        format!(
            "`--set {path}` defeats the sweep of `{swept}`: every instance would run with this value while named after `{swept}`"
        ),
    )
    .label(span, format!("replaces a value that varies with `{swept}`"))
    .help(format!(
        "to run one value of the sweep, override the swept name: `--set {swept}=VALUE`"
    ))
}

pub(super) fn swept_override_is_not_a_number(span: Span, name: &str, found: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::wrong_type",
        format!("`--set {name}` pins a swept name, which takes a number, not {found}"),
    )
    .label(span, format!("this is {found}"))
    .help("write a single number, e.g. `1.5`")
}

/// `--set PATH=VALUE` that fits no block of a file: the note shows it.
pub(super) fn override_not_applicable_to(span: Span, path: &str, block: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::override_not_applicable",
        format!("`--set {path}` does not apply to {block}"),
    )
    .label(span, format!("{block} has no such property"))
    .help("drop the override for this file, or write a block of a kind that has this property")
}

// ----------------------------------------------------------------- units --

pub(super) fn angle_unit_on_quantity(
    span: Span,
    property: &str,
    unit: &str,
    quantity: &str,
) -> Diagnostic {
    Diagnostic::error(
        "navsim::wrong_unit",
        format!("`{property}` is a {quantity}, but this value is written in `{unit}`"),
    )
    .label(span, format!("`{unit}` is an angle's unit"))
    .help(format!(
        "remove `{unit}`: only angles take `deg` or `rad`; `{property}` is a plain number"
    ))
}

pub(super) fn angle_looks_like_degrees(span: Span, property: &str, radians: f64) -> Diagnostic {
    let written = short(radians);
    Diagnostic::warning(
        "navsim::angle_in_radians",
        format!("`{property}` is {written} radians, more than a full turn"),
    )
    .label(span, "read as radians")
    .help(format!(
        "did you mean `{written}deg`? Angles without a unit are radians; write `{written}rad` to keep radians"
    ))
}

// -------------------------------------------------------------- geometry --

pub(super) fn start_inside_obstacle(
    start: Span,
    obstacle: Span,
    name: &str,
    inflated: bool,
) -> Diagnostic {
    let what = if inflated {
        format!("obstacle {name}, inflated by the robot's radius")
    } else {
        format!("obstacle {name}")
    };
    Diagnostic::error(
        "navsim::start_inside_obstacle",
        format!("the robot starts inside {what}"),
    )
    .label(start, "start is here")
    .label(obstacle, "this obstacle contains it")
    .help("move the start, or shrink or move the obstacle")
}

pub(super) fn target_inside_obstacle(target: Span, obstacle: Span, name: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::target_inside_obstacle",
        format!("the target's centre lies inside obstacle {name}"),
    )
    .label(target, "target centre is here")
    .label(obstacle, "this obstacle contains it")
    .help("move the target into free space")
}

pub(super) fn start_at_target(start: Span, target: Span) -> Diagnostic {
    Diagnostic::error(
        "navsim::start_at_target",
        "the robot starts at the target's centre",
    )
    .label(start, "start")
    .label(target, "target centre")
    .help("the control law is undefined at the target: move the start away from it")
}

pub(super) fn inside_link_disk(point: Span, link: Span, which: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::inside_link_disk",
        format!("the arm's {which} lies inside the disk swept by its first link"),
    )
    .label(point, format!("{which} is here"))
    .label(link, "the link's length")
    .help(format!(
        "an RP arm reaches only points farther from the origin than its link: move the {which} out, or shorten `link`"
    ))
}

pub(super) fn beyond_reach(
    point: Span,
    max_extension: Span,
    which: &str,
    needed: f64,
) -> Diagnostic {
    Diagnostic::error(
        "navsim::beyond_reach",
        format!(
            "the arm's {which} is beyond its reach: it needs an extension of {}",
            short(needed)
        ),
    )
    .label(point, format!("{which} is here"))
    .label(max_extension, "the arm extends at most this far")
    .help(format!(
        "raise `max_extension` above {} or move the {which}",
        short(needed)
    ))
}

/// A law other than the paper's for an RP arm, labelled at the law (in the
/// file or in the `--law` text); the note shows the robot.
pub(super) fn law_on_rp_arm(law: Span, name: &str, robot: Span) -> Diagnostic {
    let problem = Diagnostic::error(
        "navsim::law_on_rp_arm",
        format!("an `rp_arm` robot can't run the `{name}` law"),
    )
    .label(law, "not the paper's law")
    .help("the RP arm runs the paper's law (either `turn`)");
    let note = file_note(robot, "the robot is an RP arm", "this robot");
    with_note(problem, note)
}

/// `--set law.…` beside `--law`, which replaces the law it would change.
pub(super) fn law_override_beside_law(span: Span, path: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::override_not_applicable",
        format!("`--set {path}` changes the file's law, which `--law` replaces"),
    )
    .label(span, "has no effect with `--law`")
    .help("give the parameter in the law itself, e.g. `--law 'apf { eta = 2 }'`")
}

// -------------------------------------------------------------- warnings --

pub(super) fn obstacles_overlap(
    second: Span,
    first: Span,
    names: (&str, &str),
    inflated: bool,
) -> Diagnostic {
    let how = if inflated {
        " once inflated by the robot's radius"
    } else {
        ""
    };
    Diagnostic::warning(
        "navsim::obstacles_overlap",
        format!("obstacles {} and {} overlap{how}", names.0, names.1),
    )
    .label(second, "this obstacle")
    .label(first, "overlaps this one")
    .help("the paper's Assumption 1 wants free space between obstacles: move them apart")
}

/// The overlapping pairs past the ones reported one by one; `next` is an
/// obstacle of the first pair not reported.
pub(super) fn more_overlaps(next: Span, count: usize) -> Diagnostic {
    Diagnostic::warning(
        "navsim::obstacles_overlap",
        format!("{count} more pairs of obstacles overlap"),
    )
    .label(next, "the first pair not reported above")
    .help("the first pairs are reported above; move the obstacles apart")
    .summary()
}

pub(super) fn target_in_sensing_zone(target: Span, obstacle: Span, name: &str) -> Diagnostic {
    Diagnostic::warning(
        "navsim::target_in_sensing_zone",
        format!("the target's centre lies inside the sensing zone of obstacle {name}"),
    )
    .label(target, "target centre")
    .label(obstacle, "sensing zone of this obstacle")
    .help("the robot turns away from obstacles near the target; lower `d_max` or move the target")
}

pub(super) fn too_many_steps(solver: Span, dt: f64, t_max: f64, cap: u64) -> Diagnostic {
    Diagnostic::warning(
        "navsim::too_many_steps",
        format!(
            "rk4 with dt = {} needs {} steps to reach t_max = {}, more than the solver's cap of {}",
            short(dt),
            short(t_max / dt),
            short(t_max),
            short(cap as f64)
        ),
    )
    .label(solver, "this solver")
    .help(format!(
        "raise `dt` or lower `t_max` so that t_max / dt stays below {}: otherwise the run ends in a `step_limit` numerical error at t = {}",
        short(cap as f64),
        short(cap as f64 * dt)
    ))
}

pub(super) fn outside_workspace(point: Span, workspace: Span, which: &str) -> Diagnostic {
    Diagnostic::warning(
        "navsim::outside_workspace",
        format!("the {which} lies outside the workspace"),
    )
    .label(point, which.to_owned())
    .label(workspace, "the workspace")
    .help(format!("enlarge the workspace or move the {which}"))
}

// ----------------------------------------------------------------- fleets --

/// An RP arm with a label: fleets are of point masses.
pub(super) fn rp_arm_in_fleet(robot: Span) -> Diagnostic {
    Diagnostic::error(
        "navsim::rp_arm_in_fleet",
        "an `rp_arm` can't be a robot of a fleet",
    )
    .label(robot, "a labelled robot is one of several")
    .help("fleets are made of `point_mass` robots; run the arm alone: `robot rp_arm { … }` without a label")
}

/// A labelled robot without a `target` block of its own.
pub(super) fn robot_without_target(robot: Span, label: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::robot_without_target",
        format!("robot \"{label}\" has no target"),
    )
    .label(robot, "no `target` block inside this robot")
    .help(
        "each robot of a fleet carries its own: add `target { center = (x, y) }` inside its block",
    )
}

/// An unlabelled robot beside labelled ones.
pub(super) fn unlabelled_robot_in_fleet(unlabelled: Span, labelled: Span) -> Diagnostic {
    Diagnostic::error(
        "navsim::unlabelled_robot_in_fleet",
        "a scenario with labelled robots can't also have an unlabelled one",
    )
    .label(unlabelled, "this robot has no label")
    .label(labelled, "a labelled robot")
    .help("label it, `robot point_mass \"b\" { … }`, and give it its own `target` block")
}

/// The scenario-level `target` in a fleet, whose robots have their own.
pub(super) fn scenario_target_in_fleet(target: Span, labelled: Span) -> Diagnostic {
    Diagnostic::error(
        "navsim::scenario_target_in_fleet",
        "a scenario with labelled robots has no scenario-level target",
    )
    .label(target, "this target belongs to no robot")
    .label(labelled, "a labelled robot")
    .help("move the `target` block inside the robot it belongs to (two robots can't both end at one point)")
}

pub(super) fn too_many_robots(extra: Span, limit: usize) -> Diagnostic {
    Diagnostic::error(
        "navsim::too_many_robots",
        format!("a fleet has at most {limit} robots"),
    )
    .label(extra, format!("robot number {}", limit + 1))
    .help(format!("remove robots until there are {limit} at most"))
}

pub(super) fn duplicate_robot(second: Span, first: Span, label: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::duplicate_robot",
        format!("two robots are labelled \"{label}\""),
    )
    .label(second, "the second one")
    .label(first, "the first one")
    .help("give every robot its own label: outputs and events name robots by it")
}

/// A robot of a fleet of several without a radius.
pub(super) fn fleet_robot_without_radius(robot: Span, label: &str) -> Diagnostic {
    Diagnostic::error(
        "navsim::fleet_robot_without_radius",
        format!("robot \"{label}\" has no radius"),
    )
    .label(robot, "radius 0: a point")
    .help("two points never collide, so the robots could not avoid each other: add `radius = 0.3` (any radius > 0)")
}

/// Two robots that touch or overlap at the start.
pub(super) fn robots_overlap_at_start(
    second: Span,
    first: Span,
    labels: (&str, &str),
) -> Diagnostic {
    Diagnostic::error(
        "navsim::robots_overlap_at_start",
        format!(
            "robots \"{}\" and \"{}\" start inside each other",
            labels.0, labels.1
        ),
    )
    .label(second, "this robot's disk")
    .label(first, "overlaps this one's")
    .help("move the starts apart by more than the sum of the two radii")
}

/// Two robots whose target centres are closer than their radii allow: both
/// can't converge.
pub(super) fn targets_too_close(
    second: Span,
    first: Span,
    labels: (&str, &str),
    gap: (f64, f64),
) -> Diagnostic {
    Diagnostic::warning(
        "navsim::targets_too_close",
        format!(
            "robots \"{}\" and \"{}\" can't both reach their targets' centres",
            labels.0, labels.1
        ),
    )
    .label(second, "this target's centre")
    .label(
        first,
        format!(
            "is {} from this one, less than the radii's sum {}",
            Sig(gap.0),
            Sig(gap.1)
        ),
    )
    .help("move the targets apart: at their centres the two robots would overlap")
}
