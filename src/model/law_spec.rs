//! `--law SPEC`: a `law` block without its keyword (`apf`,
//! `apf { eta = 2 }`, `paper { turn = "gradient" }`), read by the same
//! schema and builder as a block in a file, with the same diagnostics, in
//! the spec's own text (source name `--law`).

use std::sync::Arc;

use super::diagnostics::{self, Diagnostic, Diagnostics};
use super::{lower, schema, Law, Span};
use crate::syntax;

/// The name diagnostics about a `--law` give their source.
pub const LAW_SOURCE_NAME: &str = "--law";

/// The law `spec` writes, or its diagnostics (syntax, unknown law with
/// `did you mean`, unknown property, type and range).
pub fn parse_law(spec: &str) -> Result<Law, Diagnostics> {
    let fail = |items: Vec<Diagnostic>| Diagnostics::new(LAW_SOURCE_NAME, Arc::from(spec), items);
    if spec.trim().is_empty() {
        // An empty text has no line to show: the spec is shown quoted, as
        // it was typed.
        let quoted = format!("'{spec}'");
        let span = Span::new(0, quoted.len());
        let missing = diagnostics::empty_law_spec(span, &schema::variants("law"));
        return Err(Diagnostics::new(
            LAW_SOURCE_NAME,
            Arc::from(quoted),
            vec![missing],
        ));
    }
    let parsed = syntax::parse_variant_spec(spec)
        .map_err(|error| fail(vec![super::syntax_diagnostic(&error, error.span)]))?;
    let mut found = Vec::new();
    let law = lower::standalone_law(&parsed, &mut found);
    match law {
        Some(law) if !found.iter().any(Diagnostic::is_error) => Ok(law),
        _ => Err(fail(found)),
    }
}
