//! What the laws' property tests share: obstacles built by hand, random
//! fields of them (one strategy per domain type, over bounded ranges), and
//! the central differences the potentials are checked against.

use std::ops::Range;

use proptest::prelude::*;

use crate::dynamics::{EllipseShape, QuadraticForm};
use crate::model::Vec2;

/// An inflated ellipse with the given centre, semi-axes, angle and `d_max`.
pub(crate) fn ellipse(
    center: (f64, f64),
    semi_axes: (f64, f64),
    angle: f64,
    d_max: f64,
) -> EllipseShape {
    EllipseShape {
        center: Vec2::new(center.0, center.1),
        semi_axes: Vec2::new(semi_axes.0, semi_axes.1),
        angle,
        d_max,
        body: QuadraticForm::ellipse(semi_axes.0, semi_axes.1, angle),
    }
}

/// A point of the square `[−half, half]²`.
pub(crate) fn point(half: f64) -> impl Strategy<Value = Vec2> {
    (-half..half, -half..half).prop_map(|(x, y)| Vec2::new(x, y))
}

/// One obstacle in the square `[−5, 5]²`, slender or round, at any angle.
pub(crate) fn obstacle() -> impl Strategy<Value = EllipseShape> {
    (
        point(5.0),
        0.2..1.5f64,
        0.2..1.5f64,
        0.0..std::f64::consts::PI,
        0.3..2.0f64,
    )
        .prop_map(|(center, a, b, angle, d_max)| {
            ellipse((center.x, center.y), (a, b), angle, d_max)
        })
}

/// A field of `count` obstacles (they may overlap).
pub(crate) fn field(count: Range<usize>) -> impl Strategy<Value = Vec<EllipseShape>> {
    proptest::collection::vec(obstacle(), count)
}

/// The field with a point of `[−7, 7]²` outside every obstacle of it.
pub(crate) fn outside_all(
    obstacles: Vec<EllipseShape>,
) -> impl Strategy<Value = (Vec<EllipseShape>, Vec2)> {
    (Just(obstacles), point(7.0)).prop_filter("outside every obstacle", |(obstacles, x)| {
        obstacles.iter().all(|shape| shape.body_value(*x) > 0.0)
    })
}

/// `∇f(x)` by central differences with step `h`.
pub(crate) fn central_gradient(f: impl Fn(Vec2) -> f64, x: Vec2, h: f64) -> Vec2 {
    let (dx, dy) = (Vec2::new(h, 0.0), Vec2::new(0.0, h));
    Vec2::new(
        (f(x + dx) - f(x - dx)) / (2.0 * h),
        (f(x + dy) - f(x - dy)) / (2.0 * h),
    )
}

/// The field with a point just outside its first obstacle (at relative
/// height `1 + δ` over its boundary, `δ` in `heights`) and a target beyond
/// that obstacle: the case where the laws' obstacle terms dominate, which
/// points drawn anywhere rarely reach. Obstacles holding the point are
/// dropped from the field.
pub(crate) fn near_first_obstacle(
    obstacles: Vec<EllipseShape>,
    heights: Range<f64>,
) -> impl Strategy<Value = (Vec<EllipseShape>, Vec2, Vec2)> {
    let shape = obstacles[0];
    (
        Just(obstacles),
        0.0..std::f64::consts::TAU,
        heights,
        point(0.5),
    )
        .prop_map(move |(mut obstacles, theta, height, wobble)| {
            let (s, c) = shape.angle.sin_cos();
            let local = (1.0 + height)
                * Vec2::new(
                    shape.semi_axes.x * theta.cos(),
                    shape.semi_axes.y * theta.sin(),
                );
            let offset = Vec2::new(c * local.x - s * local.y, s * local.x + c * local.y);
            let x = shape.center + offset;
            obstacles.retain(|other| other.body_value(x) > 0.0);
            (obstacles, x, shape.center - 2.0 * offset + wobble)
        })
}
