//! `solver rk4 { … }` and `solver dopri5 { … }`.

use super::Report;
use crate::model::properties::Properties;
use crate::model::SolverSettings;

/// Fixed-step RK4: `dt`, `t_max`, `tolerance`.
pub(super) fn rk4(props: &Properties, report: Report) -> Option<SolverSettings> {
    let dt = props.number_or_default("dt", report);
    let (t_max, tolerance) = limits(props, report)?;
    Some(SolverSettings::Rk4 {
        dt: dt.ok()?,
        t_max,
        tolerance,
    })
}

/// Dormand–Prince: `rtol`, `atol`, `t_max`, `tolerance`.
pub(super) fn dopri5(props: &Properties, report: Report) -> Option<SolverSettings> {
    let rtol = props.number_or_default("rtol", report);
    let atol = props.number_or_default("atol", report);
    let (t_max, tolerance) = limits(props, report)?;
    Some(SolverSettings::Dopri5 {
        rtol: rtol.ok()?,
        atol: atol.ok()?,
        t_max,
        tolerance,
    })
}

/// What ends a run, for every method: `t_max` and `tolerance`.
fn limits(props: &Properties, report: Report) -> Option<(f64, f64)> {
    let t_max = props.number_or_default("t_max", report);
    let tolerance = props.number_or_default("tolerance", report);
    Some((t_max.ok()?, tolerance.ok()?))
}
