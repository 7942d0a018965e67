//! `workspace { … }`: the rectangle the robot should stay in.

use super::{vec2, Report};
use crate::model::diagnostics as diag;
use crate::model::properties::Properties;
use crate::model::{Span, Workspace};

/// The written workspace; `min` must lie below `max` on both axes.
pub(super) fn workspace(props: &Properties, report: Report) -> Option<Workspace> {
    let min = props.pair("min", report);
    let max = props.pair("max", report);
    let (min, max) = (vec2(min.ok()?), vec2(max.ok()?));
    let span = Span::new(
        props.span_of("min").start,
        props.span_of("max").end.max(props.span_of("min").end),
    );
    for (axis, lo, hi) in [("x", min.x, max.x), ("y", min.y, max.y)] {
        if lo >= hi {
            report(diag::empty_workspace(span, axis));
            return None;
        }
    }
    Some(Workspace {
        min,
        max,
        explicit: true,
    })
}
