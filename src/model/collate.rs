//! The order and the grouping of a file's findings.
//!
//! Findings are reported by position; counts of findings not reported one
//! by one ([`Diagnostic::summary`]) come after what they count. A fault in
//! a loop body is found once per iteration: copies with the same message
//! are dropped, and copies that differ only in what the iteration made of
//! the message (`it is 0`, `it is -0.5`, …) become one finding that names
//! the iterations.

use std::collections::{HashMap, HashSet};

use super::diagnostics::{Diagnostic, ALREADY_REPORTED};
use super::Span;

/// At most this many iterations are listed one by one in a message.
const LISTED_ITERATIONS: usize = 5;

/// `items` in report order, without markers and repeats, each loop fault
/// merged over its iterations.
pub(super) fn collate(mut items: Vec<Diagnostic>) -> Vec<Diagnostic> {
    items.retain(|d| d.code != ALREADY_REPORTED);
    items.sort_by_key(|d| (d.summary, d.primary_span().start, d.primary_span().end));
    let mut groups: Vec<Vec<Diagnostic>> = Vec::new();
    let mut group_of: HashMap<(&'static str, Vec<Span>), usize> = HashMap::new();
    for d in items {
        let key = (d.code, d.labels.iter().map(|(span, _)| *span).collect());
        let index = *group_of.entry(key).or_insert_with(|| {
            groups.push(Vec::new());
            groups.len() - 1
        });
        groups[index].push(d);
    }
    groups.into_iter().flat_map(merge).collect()
}

/// One group (same code, same labels): one finding when the copies differ
/// only by loop iteration, otherwise each distinct message once.
fn merge(group: Vec<Diagnostic>) -> Vec<Diagnostic> {
    let mut messages = HashSet::new();
    let distinct = group.iter().filter(|d| messages.insert(&d.message)).count();
    let all_in_loops = group.iter().all(|d| !d.iteration.is_empty());
    if distinct > 1 && all_in_loops {
        let iterations = list_iterations(&group);
        let mut first = group.into_iter().next().expect("a group is never empty");
        first.message = format!(
            "{} (at {}); this fails for {iterations}",
            first.message,
            describe(&first.iteration)
        );
        return vec![first];
    }
    let mut messages = HashSet::new();
    group
        .into_iter()
        .filter(|d| messages.insert(d.message.clone()))
        .collect()
}

/// `i = 3` or `i = 3, j = 1`.
fn describe(iteration: &[(String, f64)]) -> String {
    let parts: Vec<String> = iteration
        .iter()
        .map(|(variable, value)| format!("{variable} = {value}"))
        .collect();
    parts.join(", ")
}

/// `i = 0, 1, 2, …, 97 (98 iterations)` for one loop variable, the
/// iterations written out (`i = 0, j = 1; i = 1, j = 0`) otherwise.
fn list_iterations(group: &[Diagnostic]) -> String {
    let variable = &group[0].iteration[0].0;
    let one_variable = group
        .iter()
        .all(|d| d.iteration.len() == 1 && d.iteration[0].0 == *variable);
    let mut seen = HashSet::new();
    let (prefix, items, separator): (String, Vec<String>, &str) = if one_variable {
        let values = group
            .iter()
            .map(|d| d.iteration[0].1.to_string())
            .filter(|v| seen.insert(v.clone()))
            .collect();
        (format!("{variable} = "), values, ", ")
    } else {
        let iterations = group
            .iter()
            .map(|d| describe(&d.iteration))
            .filter(|v| seen.insert(v.clone()))
            .collect();
        (String::new(), iterations, "; ")
    };
    let count = items.len();
    let listed = if count <= LISTED_ITERATIONS {
        items.join(separator)
    } else {
        let head = items[..LISTED_ITERATIONS - 2].join(separator);
        format!("{head}{separator}…{separator}{}", items[count - 1])
    };
    format!("{prefix}{listed} ({count} iterations)")
}
