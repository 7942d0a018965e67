//! Compile-time overrides, `navsim batch --set NAME=VALUE`.
//!
//! `NAME` is a file-level `let` or a scenario property: `d_max`, or
//! `block.property` for the scenario's `robot`, `target`, `workspace` and
//! `solver` (`solver.dt`, `robot.speed`, …). `VALUE` is an expression of the
//! language evaluated without names other than constants (`30deg`,
//! `(1, 2)`, `1e-3`). An override replaces what the file writes, or supplies
//! it when the file leaves it to its default, in every scenario of a file.

use std::sync::Arc;

use super::diagnostics::{self as diag, Diagnostic, Diagnostics};
use super::eval::{self, Scope, Value};
use super::lower::OVERRIDABLE_BLOCKS;
use super::Span;
use crate::syntax::{self, ast};

/// One `NAME=VALUE`.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    pub name: String,
    pub value: Value,
    /// Where `NAME` stands in [`CompileOptions::overrides_text`].
    name_span: Span,
}

/// What `compile_with` may change about a file; the default changes nothing.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CompileOptions {
    overrides: Vec<Override>,
    /// The overrides as one line of text (`d_max=2 solver.dt=1e-3`), the
    /// source their diagnostics point into.
    overrides_text: String,
}

/// The name diagnostics about overrides give their source.
pub const OVERRIDES_SOURCE_NAME: &str = "--set";

impl CompileOptions {
    /// Parses `NAME=VALUE` strings, as given to `--set`. Errors (no `=`, a
    /// value that does not parse or evaluate) come as diagnostics whose
    /// source is the overrides joined by spaces, named `--set`.
    pub fn with_overrides<S: AsRef<str>>(sets: &[S]) -> Result<Self, Diagnostics> {
        let text = sets.iter().map(AsRef::as_ref).collect::<Vec<_>>().join(" ");
        let mut overrides = Vec::new();
        let mut problems = Vec::new();
        let mut offset = 0;
        for set in sets {
            let set = set.as_ref();
            match parse_one(set, offset) {
                Ok(o) => overrides.push(o),
                Err(d) => problems.push(d),
            }
            offset += set.len() + 1;
        }
        if !problems.is_empty() {
            return Err(Diagnostics::new(
                OVERRIDES_SOURCE_NAME,
                Arc::from(text),
                problems,
            ));
        }
        Ok(CompileOptions {
            overrides,
            overrides_text: text,
        })
    }

    pub fn overrides(&self) -> &[Override] {
        &self.overrides
    }

    pub(super) fn property_override(&self, path: &str) -> Option<Value> {
        self.overrides
            .iter()
            .rev()
            .find(|o| o.name == path)
            .map(|o| o.value)
    }

    pub(super) fn let_override(&self, name: &str) -> Option<Value> {
        self.property_override(name)
    }

    /// The `block.property` overrides for `block` that are not among `known`.
    pub(super) fn inapplicable<'a>(
        &'a self,
        block: &'a str,
        known: &'a [&str],
    ) -> impl Iterator<Item = &'a str> + 'a {
        self.overrides.iter().filter_map(move |o| {
            let (prefix, property) = o.name.split_once('.')?;
            (prefix == block && !known.contains(&property)).then_some(o.name.as_str())
        })
    }

    /// Checks every override's name against `file`: a file-level `let`,
    /// `d_max`, or a property of an overridable block.
    pub(super) fn check_names(&self, file: &ast::File) -> Result<(), Diagnostics> {
        if self.overrides.is_empty() {
            return Ok(());
        }
        let candidates = candidates(file);
        let problems: Vec<Diagnostic> = self
            .overrides
            .iter()
            .filter(|o| !candidates.contains(&o.name))
            .map(|o| diag::unknown_override(o.name_span, &o.name, &candidates))
            .collect();
        if problems.is_empty() {
            Ok(())
        } else {
            Err(Diagnostics::new(
                OVERRIDES_SOURCE_NAME,
                Arc::from(self.overrides_text.as_str()),
                problems,
            ))
        }
    }
}

/// Every name `--set` accepts for `file`.
fn candidates(file: &ast::File) -> Vec<String> {
    let mut names: Vec<String> = file
        .items
        .iter()
        .filter_map(|item| match item {
            ast::TopItem::Let(binding) => Some(binding.name.text.clone()),
            ast::TopItem::Scenario(_) => None,
        })
        .collect();
    names.push("d_max".to_owned());
    for (block, property_lists) in OVERRIDABLE_BLOCKS {
        for property in property_lists.iter().flat_map(|list| list.iter()) {
            let path = format!("{block}.{property}");
            if !names.contains(&path) {
                names.push(path);
            }
        }
    }
    names
}

fn parse_one(set: &str, offset: usize) -> Result<Override, Diagnostic> {
    let Some(equals) = set.find('=') else {
        return Err(diag::malformed_override(Span::new(
            offset,
            offset + set.len(),
        )));
    };
    let (written_name, value_text) = (&set[..equals], &set[equals + 1..]);
    let name = written_name.trim();
    let name_start = offset + (written_name.len() - written_name.trim_start().len());
    let value_offset = offset + equals + 1;
    let expr = syntax::parse_expression(value_text).map_err(|e| {
        let span = Span::new(e.span.start + value_offset, e.span.end + value_offset);
        super::syntax_diagnostic(&e, span)
    })?;
    let value = eval::evaluate(&expr, &Scope::default()).map_err(|d| shift(d, value_offset))?;
    if !value.is_finite() {
        let span = Span::new(value_offset, value_offset + value_text.len());
        return Err(diag::non_finite(span, value.non_finite_component()));
    }
    Ok(Override {
        name: name.to_owned(),
        value,
        name_span: Span::new(name_start, name_start + name.len()),
    })
}

/// Moves a diagnostic about the value text to its place in the whole line.
fn shift(mut d: Diagnostic, offset: usize) -> Diagnostic {
    for (span, _) in &mut d.labels {
        *span = Span::new(span.start + offset, span.end + offset);
    }
    d
}
