//! The compiler's diagnostics as the protocol's: the same findings as
//! `navsim check`, each with its code, severity, message and help, its
//! primary label as the range, and every label (the primary one first) as
//! related information, so an editor shows "first defined here" too.

use lsp_types::{DiagnosticRelatedInformation, DiagnosticSeverity, Location, NumberOrString, Uri};
use miette::Severity;

use super::line_index::LineIndex;
use crate::model::{Diagnostic, Diagnostics};

/// At most this many findings of one file are published: past that an
/// editor slows down and a person reads no further anyway.
pub(crate) const MAX_PUBLISHED: usize = 1000;

/// The findings of one compile, in report order.
pub(crate) fn to_lsp(
    found: &Diagnostics,
    uri: &Uri,
    text: &str,
    lines: &LineIndex,
) -> Vec<lsp_types::Diagnostic> {
    found
        .items()
        .iter()
        .take(MAX_PUBLISHED)
        .map(|d| one(d, uri, text, lines))
        .collect()
}

fn one(d: &Diagnostic, uri: &Uri, text: &str, lines: &LineIndex) -> lsp_types::Diagnostic {
    let related = d
        .labels
        .iter()
        .filter(|(_, label)| !label.is_empty())
        .map(|(span, label)| DiagnosticRelatedInformation {
            location: Location::new(uri.clone(), lines.range(text, *span)),
            message: label.clone(),
        })
        .collect::<Vec<_>>();
    let message = match &d.help {
        Some(help) => format!("{}\nhelp: {help}", d.message),
        None => d.message.clone(),
    };
    lsp_types::Diagnostic {
        range: lines.range(text, d.primary_span()),
        severity: Some(severity(d.severity)),
        code: Some(NumberOrString::String(d.code.to_owned())),
        source: Some("navsim".to_owned()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        ..lsp_types::Diagnostic::default()
    }
}

fn severity(severity: Severity) -> DiagnosticSeverity {
    match severity {
        Severity::Error => DiagnosticSeverity::ERROR,
        Severity::Warning => DiagnosticSeverity::WARNING,
        Severity::Advice => DiagnosticSeverity::INFORMATION,
    }
}
