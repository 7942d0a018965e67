//! `robot point_mass { … }` and `robot rp_arm { … }`.

use super::{vec2, Report, RobotSpans};
use crate::model::properties::Properties;
use crate::model::{PointMass, Robot, RpArm, Span};
use crate::syntax::ast::{Block, Body, Item};

/// A fleet robot's block without the `target` blocks inside it, and those
/// target blocks, in source order.
pub(super) fn split_targets(block: &Block) -> (Block, Vec<Block>) {
    let mut own = Vec::new();
    let mut targets = Vec::new();
    for item in &block.body.items {
        match item {
            Item::Block(inner) if inner.kind.text == "target" => targets.push(inner.clone()),
            other => own.push(other.clone()),
        }
    }
    let body = Body {
        items: own,
        open: block.body.open,
    };
    (
        Block {
            body,
            ..block.clone()
        },
        targets,
    )
}

/// A fleet's point mass and the span of its start.
pub(super) fn fleet_point_mass(props: &Properties, report: Report) -> Option<(PointMass, Span)> {
    match point_mass(props, report)? {
        (Robot::PointMass(robot), spans) => Some((robot, spans.start)),
        (Robot::RpArm(_), _) => None,
    }
}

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
