//! `law paper { … }`, `law apf { … }`, `law cbf { … }` and
//! `law navigation { … }`: the navigation law, built by its variant.

use super::Report;
use crate::model::properties::Properties;
use crate::model::{Law, Turn};

/// The law the block's variant names, with its parameters.
pub(super) fn law(props: &Properties, report: Report) -> Option<Law> {
    match props.schema().variant() {
        Some("apf") => apf(props, report),
        Some("cbf") => cbf(props, report),
        Some("navigation") => navigation(props, report),
        _ => paper(props, report),
    }
}

/// The paper's law: `turn`.
fn paper(props: &Properties, report: Report) -> Option<Law> {
    let word = props.word("turn", report).ok()?;
    let turn = [Turn::Centre, Turn::Gradient]
        .into_iter()
        .find(|turn| turn.name() == word)
        .unwrap_or_default();
    Some(Law::Paper { turn })
}

/// Khatib's potential field: `eta`, and `rho0` (absent: each obstacle's `d_max`).
fn apf(props: &Properties, report: Report) -> Option<Law> {
    let eta = props.number_or_default("eta", report);
    let rho0 = props.number("rho0", report);
    Some(Law::Apf {
        eta: eta.ok()?,
        rho0: rho0.ok()?,
    })
}

/// The barrier-function filter: `gamma`.
fn cbf(props: &Properties, report: Report) -> Option<Law> {
    let gamma = props.number_or_default("gamma", report).ok()?;
    Some(Law::Cbf { gamma })
}

/// The navigation function: `kappa`.
fn navigation(props: &Properties, report: Report) -> Option<Law> {
    let kappa = props.number_or_default("kappa", report).ok()?;
    Some(Law::Navigation { kappa })
}
