//! `segment`, `polyline` and `arc ["LABEL"] { … }`: walls (issue 14).

use super::{vec2, Report};
use crate::model::curve::arc_sweep;
use crate::model::diagnostics as diag;
use crate::model::properties::Properties;
use crate::model::{Curve, Span, Wall};

/// A wall of the block's kind: its curve, `width` and `d_max`. A polyline
/// of fewer than two points and an arc that sweeps no angle are reported.
pub(super) fn wall(
    props: &Properties,
    label: Option<String>,
    span: Span,
    report: Report,
) -> Option<Wall> {
    let curve = match props.schema().kind {
        "segment" => segment(props, report),
        "polyline" => polyline(props, report),
        _ => arc(props, report),
    };
    let width = props.number_or_default("width", report);
    let d_max = props.number("d_max", report);
    Some(Wall {
        label,
        curve: curve?,
        width: width.ok()?,
        d_max: d_max.ok()?,
        motion: props.motion(),
        span,
    })
}

fn segment(props: &Properties, report: Report) -> Option<Curve> {
    let from = props.pair("from", report);
    let to = props.pair("to", report);
    Some(Curve::Segment {
        from: vec2(from.ok()?),
        to: vec2(to.ok()?),
    })
}

fn polyline(props: &Properties, report: Report) -> Option<Curve> {
    let points = props.points("points", report);
    let closed = props.flag("closed", report);
    let points = points.ok()?;
    if points.len() < 2 {
        report(diag::too_few_points(props.span_of("points"), points.len()));
        return None;
    }
    Some(Curve::Polyline {
        points: points.iter().copied().map(vec2).collect(),
        closed: closed.ok()?,
    })
}

fn arc(props: &Properties, report: Report) -> Option<Curve> {
    let center = props.pair("center", report);
    let radius = props.number_or_default("radius", report);
    let from = props.number_or_default("from", report);
    let to = props.number_or_default("to", report);
    let (from, to) = (from.ok()?, to.ok()?);
    if arc_sweep(from, to) == 0.0 {
        report(diag::degenerate_arc(
            props.span_of("to"),
            props.span_of("from"),
        ));
        return None;
    }
    Some(Curve::Arc {
        center: vec2(center.ok()?),
        radius: radius.ok()?,
        from,
        to,
    })
}
