//! `robot point_mass { … }` and `robot rp_arm { … }`.

use super::{vec2, Report, RobotSpans};
use crate::model::properties::Properties;
use crate::model::{PointMass, Robot, RpArm};

/// A point mass: `start`, `speed`, `radius`.
pub(super) fn point_mass(props: &Properties, report: Report) -> Option<(Robot, RobotSpans)> {
    let start = props.pair("start", report);
    let speed = props.number_or_default("speed", report);
    let radius = props.number_or_default("radius", report);
    let start_span = props.span_of("start");
    let spans = RobotSpans {
        start: start_span,
        link: start_span,
        max_extension: start_span,
    };
    let point_mass = PointMass {
        start: vec2(start.ok()?),
        speed: speed.ok()?,
        radius: radius.ok()?,
    };
    Some((Robot::PointMass(point_mass), spans))
}

/// The RP arm: `link`, `start`, `speed`, `max_extension`.
pub(super) fn rp_arm(props: &Properties, report: Report) -> Option<(Robot, RobotSpans)> {
    let link = props.number_or_default("link", report);
    let start = props.pair("start", report);
    let speed = props.number_or_default("speed", report);
    let max_extension = props.number("max_extension", report);
    let spans = RobotSpans {
        start: props.span_of("start"),
        link: props.span_of("link"),
        max_extension: props.span_of("max_extension"),
    };
    let arm = RpArm {
        link: link.ok()?,
        start: vec2(start.ok()?),
        speed: speed.ok()?,
        max_extension: max_extension.ok()?,
    };
    Some((Robot::RpArm(arm), spans))
}
