//! `target { … }`: the target disk.

use super::{vec2, Report};
use crate::model::properties::Properties;
use crate::model::{Span, Target};

/// The target and the span of its centre, for geometry labels.
pub(super) fn target(props: &Properties, report: Report) -> Option<(Target, Span)> {
    let center = props.pair("center", report);
    let radius = props.number_or_default("radius", report);
    let target = Target {
        center: vec2(center.ok()?),
        radius: radius.ok()?,
    };
    Some((target, props.span_of("center")))
}
