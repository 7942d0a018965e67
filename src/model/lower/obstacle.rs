//! `ellipse ["LABEL"] { … }` and `circle ["LABEL"] { … }`: fixed obstacles.

use super::{vec2, Report};
use crate::model::properties::Properties;
use crate::model::{Obstacle, ObstacleShape, Span};

/// An ellipse: `center`, `axes`, `angle`, `d_max`.
pub(super) fn ellipse(
    props: &Properties,
    label: Option<String>,
    span: Span,
    report: Report,
) -> Option<Obstacle> {
    let center = props.pair("center", report);
    let axes = props.pair("axes", report);
    let angle = props.number_or_default("angle", report);
    let d_max = props.number("d_max", report);
    Some(Obstacle {
        label,
        shape: ObstacleShape::Ellipse,
        center: vec2(center.ok()?),
        semi_axes: vec2(axes.ok()?),
        angle: angle.ok()?,
        d_max: d_max.ok()?,
        span,
    })
}

/// A circle: `center`, `radius`, `d_max`; an ellipse with equal axes.
pub(super) fn circle(
    props: &Properties,
    label: Option<String>,
    span: Span,
    report: Report,
) -> Option<Obstacle> {
    let center = props.pair("center", report);
    let radius = props.number_or_default("radius", report);
    let d_max = props.number("d_max", report);
    let radius = radius.ok()?;
    Some(Obstacle {
        label,
        shape: ObstacleShape::Circle,
        center: vec2(center.ok()?),
        semi_axes: vec2((radius, radius)),
        angle: 0.0,
        d_max: d_max.ok()?,
        span,
    })
}
