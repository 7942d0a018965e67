//! `ellipse ["LABEL"] { … }` and `circle ["LABEL"] { … }`: fixed obstacles.

use super::{vec2, Report};
use crate::model::properties::Properties;
use crate::model::{Obstacle, ObstacleShape, Span};

/// An obstacle of the block's kind: `center` and `d_max`, and an
/// ellipse's `axes` and `angle` or a circle's `radius` (an ellipse with
/// equal axes).
pub(super) fn obstacle(
    props: &Properties,
    label: Option<String>,
    span: Span,
    report: Report,
) -> Option<Obstacle> {
    let (shape, axes_and_angle) = if props.schema().kind == "circle" {
        let radius = props.number_or_default("radius", report);
        (ObstacleShape::Circle, radius.ok().map(|r| ((r, r), 0.0)))
    } else {
        let axes = props.pair("axes", report);
        let angle = props.number_or_default("angle", report);
        (ObstacleShape::Ellipse, axes.ok().zip(angle.ok()))
    };
    let center = props.pair("center", report);
    let d_max = props.number("d_max", report);
    let (semi_axes, angle) = axes_and_angle?;
    Some(Obstacle {
        label,
        shape,
        center: vec2(center.ok()?),
        semi_axes: vec2(semi_axes),
        angle,
        d_max: d_max.ok()?,
        motion: props.motion(),
        span,
    })
}
