//! The validated scenario model and the compiler that produces it.
//!
//! ```text
//! bytes → UTF-8 text → syntax::parse → lower (names, constants, loops,
//!       sweeps, defaults) → validate (ranges, geometry) → ScenarioFile
//! ```
//!
//! The entry points:
//! - [`compile`]`(name, bytes)` and [`compile_with`]`(name, bytes,
//!   &options)` give a [`Compiled`] (the [`ScenarioFile`] and its warnings)
//!   or the file's errors as [`Diagnostics`];
//! - [`CompileOptions::with_overrides`] reads `--set NAME=VALUE` strings,
//!   [`CompileOptions::with_law`] a `--law SPEC` ([`parse_law`] reads one
//!   alone);
//! - [`schema`] is the table of every block and property (type, unit,
//!   range, default, doc) that lowering, `--set` and the docs read;
//! - [`render_plain`] renders diagnostics as fixed-width text without
//!   colour (snapshots, logs); [`eprint_diagnostics`] prints them to stderr
//!   exactly as `navsim check` does (fancy on a terminal, plain otherwise,
//!   `NO_COLOR` honoured): every front-end reports through it.
//!
//! Limits, each reported as a diagnostic rather than a crash:
//! [`MAX_FILE_BYTES`], [`crate::syntax::MAX_NESTING`], [`MAX_OBSTACLES`],
//! [`MAX_LOOP_ITERATIONS`], [`MAX_UNROLLED_ITEMS`], [`MAX_SWEEP_INSTANCES`].

mod collate;
mod curve;
mod diagnostics;
mod eval;
mod geometry;
mod law_spec;
mod lower;
mod motion;
mod overrides;
mod properties;
mod render;
mod scenario;
pub mod schema;
mod shown;
mod sweep;
mod validate;

use std::sync::Arc;

pub use diagnostics::{Diagnostic, Diagnostics};
pub use eval::{Constants, Value};
pub use geometry::{ellipses_overlap, Ellipse};
pub use law_spec::{parse_law, LAW_SOURCE_NAME};
pub use lower::{MAX_LOOP_ITERATIONS, MAX_OBSTACLES, MAX_UNROLLED_ITEMS};
pub(crate) use motion::MOVING_PROPERTIES_TEXT;
pub use motion::{may_move, Motion, TimeExpr, TimeValue};
pub use overrides::{CompileOptions, Override, OVERRIDES_SOURCE_NAME};
pub use render::{eprint_diagnostics, render_plain, render_unicode};
pub use scenario::*;
pub use sweep::MAX_SWEEP_INSTANCES;
pub use validate::law_refused;

use crate::syntax::{self, ast, SyntaxError, SyntaxErrorKind};

/// The largest file navsim reads, in bytes.
pub const MAX_FILE_BYTES: usize = 64 * 1024 * 1024;

/// A file that compiled: its scenarios and any warnings.
#[derive(Debug, Clone)]
pub struct Compiled {
    pub file: ScenarioFile,
    /// Warnings only; empty when there are none.
    pub warnings: Diagnostics,
}

/// Compiles the file `name` (used in messages) with text `bytes`.
pub fn compile(name: &str, bytes: &[u8]) -> Result<Compiled, Diagnostics> {
    compile_with(name, bytes, &CompileOptions::default())
}

/// [`compile`] with overrides. Diagnostics about the overrides themselves
/// point into the `--set` text rather than the file.
pub fn compile_with(
    name: &str,
    bytes: &[u8],
    options: &CompileOptions,
) -> Result<Compiled, Diagnostics> {
    let fail = |text: Arc<str>, d: Diagnostic| Err(Diagnostics::new(name, text, vec![d]));
    if bytes.len() > MAX_FILE_BYTES {
        return fail(Arc::from(""), diagnostics::file_too_large(MAX_FILE_BYTES));
    }
    let text: Arc<str> = match std::str::from_utf8(bytes) {
        Ok(text) => Arc::from(text),
        Err(error) => {
            let lossy = String::from_utf8_lossy(bytes);
            let offset = error.valid_up_to();
            return fail(
                Arc::from(lossy.as_ref()),
                diagnostics::invalid_utf8(offset, '\u{FFFD}'.len_utf8()),
            );
        }
    };
    let file = match syntax::parse(&text) {
        Ok(file) => file,
        Err(error) => {
            let d = syntax_diagnostic(&error, error.span);
            return fail(text, d);
        }
    };
    options.check(&file)?;
    let mut found = Found::default();
    let scenarios = scenarios(&file, text.trim_end().len(), options, &mut found);
    let Found {
        in_file: found,
        mut in_overrides,
        mut in_law,
    } = found;
    if !in_overrides.is_empty() {
        overrides::notes_in_file(&mut in_overrides, name, &text);
        return Err(options.diagnostics(in_overrides));
    }
    if !in_law.is_empty() {
        overrides::notes_in_file(&mut in_law, name, &text);
        return Err(options.law_diagnostics(in_law));
    }
    let (errors, warnings): (Vec<Diagnostic>, Vec<Diagnostic>) =
        found.into_iter().partition(Diagnostic::is_error);
    let errors = Diagnostics::new(name, text.clone(), errors);
    if !errors.is_empty() {
        return Err(errors);
    }
    Ok(Compiled {
        file: ScenarioFile { scenarios },
        warnings: Diagnostics::new(name, text, warnings),
    })
}

/// What compiling a file found, by the text it points into.
#[derive(Default)]
struct Found {
    in_file: Vec<Diagnostic>,
    /// A `--set` that does not fit the file.
    in_overrides: Vec<Diagnostic>,
    /// A `--law` that does not fit a scenario's robot.
    in_law: Vec<Diagnostic>,
}

fn scenarios(
    file: &ast::File,
    end_of_text: usize,
    options: &CompileOptions,
    all_found: &mut Found,
) -> Vec<Scenario> {
    let Found {
        in_file: found,
        in_overrides: override_problems,
        in_law: law_problems,
    } = all_found;
    lower::duplicate_names(file, found);
    let file_scope = lower::file_scope(file, options, found);
    let decls: Vec<&ast::ScenarioDecl> = file
        .items
        .iter()
        .filter_map(|item| match item {
            ast::TopItem::Scenario(decl) => Some(decl),
            ast::TopItem::Let(_) => None,
        })
        .collect();
    if decls.is_empty() {
        found.push(diagnostics::no_scenario(end_of_text));
    }
    let mut scenarios = Vec::new();
    for decl in decls {
        let Some(sweeps) = sweep::sweeps(decl, &file_scope, options, found) else {
            continue;
        };
        let mut replaced = Vec::new();
        for instance in sweep::instances(&sweeps) {
            let mut scope = file_scope.clone();
            let lowered = lower::scenario(
                decl,
                &mut scope,
                &instance,
                options,
                found,
                override_problems,
            );
            let Some(lowered) = lowered else {
                continue;
            };
            replaced.push((instance.clone(), lowered.replaced.clone()));
            if let Some((problem, origin)) = validate::law_on_robot(&lowered) {
                match origin {
                    lower::LawOrigin::CommandLine(_) => law_problems.push(problem),
                    _ => found.push(problem),
                }
            }
            let mut report = |d| found.push(d);
            let Some(workspace) = validate::check(&lowered, &mut report) else {
                continue;
            };
            scenarios.push(Scenario {
                name: sweep::instance_name(&decl.name.text, &instance),
                sweep: instance,
                robot: lowered.robot,
                target: lowered.target,
                d_max: lowered.d_max,
                obstacles: lowered.obstacles,
                walls: lowered.walls,
                fleet: lowered.fleet.into_iter().map(|r| r.robot).collect(),
                workspace,
                solver: lowered.solver,
                law: lowered.law,
                span: decl.span,
            });
        }
        override_problems.extend(sweep::defeated(&sweeps, &replaced, options));
    }
    scenarios
}

/// The closest of `candidates` to `word`, when close enough to be a typo
/// (the same rule as every `did you mean` of the compiler).
pub fn closest_name<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    diagnostics::closest(word, candidates.iter().copied())
}

/// The diagnostic of a syntax error, labelled at `span`.
fn syntax_diagnostic(error: &SyntaxError, span: Span) -> Diagnostic {
    match &error.kind {
        SyntaxErrorKind::TooDeep => diagnostics::nesting_too_deep(span, syntax::MAX_NESTING),
        SyntaxErrorKind::Unexpected { expected, found } => {
            diagnostics::syntax_error(span, expected, found, error.opened, error.hint.as_deref())
        }
        SyntaxErrorKind::SpacedUnit { number, unit } => {
            diagnostics::spaced_unit(span, number, unit)
        }
        SyntaxErrorKind::DegreeSign { number } => diagnostics::degree_sign(span, number),
    }
}
