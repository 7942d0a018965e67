//! `sweep NAME in …`: the instances of a swept scenario.
//!
//! Each `sweep` at a scenario's top level gives a list of values; the
//! instances are their product, in declaration order with the last sweep
//! varying fastest, and each is lowered like a scenario of its own with the
//! names bound at the place of their `sweep`.
//!
//! `--set NAME=VALUE` on a swept name pins its sweep to that one value; a
//! `--set` of a property whose written value varies with a sweep is an
//! error ([`defeated`]): every instance would run with the override while
//! its name promised the swept value.

use super::diagnostics::{self as diag, Diagnostic};
use super::eval::{self, Scope, Value};
use super::{CompileOptions, Span, SweepValue};
use crate::syntax::ast::{self, Item, SweepValues};

/// The most instances one scenario's sweeps may produce.
pub const MAX_SWEEP_INSTANCES: usize = 100_000;

/// One `sweep NAME in …` and its values.
#[derive(Debug, Clone)]
pub(super) struct Swept {
    pub name: String,
    pub values: Vec<f64>,
    /// The swept name in its `sweep`, for labels.
    pub span: Span,
}

/// The values of every sweep of `decl`, in order (empty when it has none);
/// `None` when something was reported. Sweep values may use file-level
/// names and the scenario's `let`s above them, not other swept names; a
/// sweep pinned by `--set` has the one value.
pub(super) fn sweeps(
    decl: &ast::ScenarioDecl,
    file_scope: &Scope,
    options: &CompileOptions,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<Vec<Swept>> {
    let mut scope = file_scope.clone();
    let mut sweeps: Vec<Swept> = Vec::new();
    let mut ok = true;
    let mut instances: usize = 1;
    for item in &decl.body.items {
        match item {
            Item::Let(binding) => match eval::evaluate(&binding.value, &scope) {
                Ok(value) => scope.bind(&binding.name.text, value),
                // Lowering reports it; here it only hides the name.
                Err(_) => scope.poison(&binding.name.text),
            },
            Item::Sweep(sweep) => {
                if let Some(first) = sweeps.iter().find(|s| s.name == sweep.name.text) {
                    diagnostics.push(diag::duplicate_sweep(
                        sweep.name.span,
                        first.span,
                        &sweep.name.text,
                    ));
                    ok = false;
                    continue;
                }
                let pinned = options.sweep_override(&sweep.name.text).map(|x| vec![x]);
                match pinned.map_or_else(|| values(sweep, &scope), Ok) {
                    Ok(values) => {
                        instances = instances.saturating_mul(values.len());
                        if instances > MAX_SWEEP_INSTANCES {
                            diagnostics
                                .push(diag::too_many_instances(sweep.span, MAX_SWEEP_INSTANCES));
                            return None;
                        }
                        sweeps.push(Swept {
                            name: sweep.name.text.clone(),
                            values,
                            span: sweep.name.span,
                        });
                    }
                    Err(d) => {
                        diagnostics.push(d);
                        ok = false;
                    }
                }
            }
            _ => {}
        }
    }
    ok.then_some(sweeps)
}

/// Every combination of the sweeps' values, the last sweep fastest.
pub(super) fn instances(sweeps: &[Swept]) -> Vec<Vec<SweepValue>> {
    let mut instances = vec![Vec::new()];
    for Swept { name, values, .. } in sweeps {
        instances = instances
            .into_iter()
            .flat_map(|prefix: Vec<SweepValue>| {
                values.iter().map(move |&value| {
                    let mut instance = prefix.clone();
                    instance.push(SweepValue {
                        name: name.clone(),
                        value,
                    });
                    instance
                })
            })
            .collect();
    }
    instances
}

/// The values each lowered instance's `--set` properties replaced.
pub(super) type Replaced = (Vec<SweepValue>, Vec<(String, Option<Value>)>);

/// An error for each `--set` property whose replaced (written) value
/// differs between two instances: the override defeats the sweep that
/// makes it differ. It points at the override, with a note at the sweep.
pub(super) fn defeated(
    sweeps: &[Swept],
    replaced: &[Replaced],
    options: &CompileOptions,
) -> Vec<Diagnostic> {
    let Some(((first_instance, first_values), rest)) = replaced.split_first() else {
        return Vec::new();
    };
    let mut found = Vec::new();
    for (index, (path, written)) in first_values.iter().enumerate() {
        let differing = rest
            .iter()
            .find(|(_, values)| values.get(index).map(|v| &v.1) != Some(written));
        let Some((instance, _)) = differing else {
            continue;
        };
        let varied = first_instance
            .iter()
            .zip(instance)
            .position(|(a, b)| a.value != b.value);
        let (Some(varied), Some(span)) = (varied, options.span_of(path)) else {
            continue;
        };
        let sweep = &sweeps[varied];
        let note = diag::file_note(
            sweep.span,
            &format!("`{path}` varies with the sweep of `{}`", sweep.name),
            "the instances are named after this sweep",
        );
        found.push(diag::with_note(
            diag::override_defeats_sweep(span, path, &sweep.name),
            note,
        ));
    }
    found
}

/// `fig1[d=0.5,speed=2]`, or just `fig1` without sweeps.
pub(super) fn instance_name(scenario: &str, instance: &[SweepValue]) -> String {
    if instance.is_empty() {
        return scenario.to_owned();
    }
    let bindings: Vec<String> = instance
        .iter()
        .map(|s| format!("{}={}", s.name, s.value))
        .collect();
    format!("{scenario}[{}]", bindings.join(","))
}

fn values(sweep: &ast::Sweep, scope: &Scope) -> Result<Vec<f64>, Diagnostic> {
    let finite = |expr: &ast::Expr| -> Result<f64, Diagnostic> {
        let x = eval::number(expr, scope, "a swept value")?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(diag::non_finite(expr.span, x))
        }
    };
    match &sweep.values {
        SweepValues::List { items, span } => {
            if items.is_empty() {
                return Err(diag::empty_sweep(*span));
            }
            items.iter().map(finite).collect()
        }
        SweepValues::Range { start, end, step } => {
            let (a, b, s) = (finite(start)?, finite(end)?, finite(step)?);
            let range_span = Span::new(start.span.start, step.span.end);
            if s == 0.0 {
                return Err(diag::out_of_range(step.span, "a sweep's `step`", "≠ 0", s));
            }
            let steps = (b - a) / s;
            if steps < -1e-9 {
                return Err(diag::empty_sweep(range_span));
            }
            // A tolerance of 1e-9 steps keeps `0..1 step 0.1` from losing
            // its end to rounding.
            let count = (steps + 1e-9).floor() + 1.0;
            if count > MAX_SWEEP_INSTANCES as f64 {
                return Err(diag::too_many_instances(range_span, MAX_SWEEP_INSTANCES));
            }
            Ok((0..count as usize)
                .map(|k| tidy(a + k as f64 * s))
                .collect())
        }
    }
}

/// Rounds away representation noise (`0.30000000000000004` → `0.3`) by
/// keeping 12 significant digits.
fn tidy(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}
