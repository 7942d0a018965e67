//! Lines tangent to two ellipses, or through a point and tangent to an
//! ellipse, and where one ellipse's boundary crosses another's: the
//! vertices of the tangent graph.
//!
//! Everything is computed in the first ellipse's local frame, where it is
//! the unit circle and its tangent at `n(t) = (cos t, sin t)` is the line
//! `n·u = 1`, the circle on its side `n·u ≤ 1`. The second ellipse there
//! has centre `c` and axes `B`, so its support along `n` is
//! `h(n) = n·c + |Bᵀn|`: the line is an outer tangent (both on one side)
//! where `h(n) = 1`, an inner one (the second on the far side) where
//! `n·c − |Bᵀn| = 1`. Two conics share at most four tangents, so each
//! function has at most four zeros in `t`; two ellipses apart have exactly
//! two outer and two inner ones, which a coarse search that refines until
//! it sees both finds cheaply.

use super::boundary::{unit, Boundary};
use nalgebra::Matrix2;

use super::roots::{periodic_root_pair, periodic_roots, sample_count};
use crate::model::Vec2;

/// A line tangent to two ellipses, by the parameters of its touching points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CommonTangent {
    pub(crate) first: f64,
    pub(crate) second: f64,
}

/// The outer and inner common tangents of two ellipses (inner ones only
/// exist when they are apart).
pub(crate) fn common_tangents(first: &Boundary, second: &Boundary) -> Vec<CommonTangent> {
    let centre = first.to_local(second.center);
    let local_axes = first.local_axes(second);
    let axes = local_axes.transpose();
    let width = |t: f64| (axes * unit(t)).norm();
    let outer_gap = |t: f64| unit(t).dot(&centre) + width(t) - 1.0;
    let inner_gap = |t: f64| unit(t).dot(&centre) - width(t) - 1.0;
    let (outer, inner) = if first.may_overlap(second) {
        let samples = sample_count(aspect(&local_axes));
        (
            periodic_roots(outer_gap, samples),
            periodic_roots(inner_gap, samples),
        )
    } else {
        (periodic_root_pair(outer_gap), periodic_root_pair(inner_gap))
    };
    let normal = |t: f64| first.inverse.transpose() * unit(t);
    let outer = outer.into_iter().map(|t| CommonTangent {
        first: t,
        second: second.support_parameter(normal(t)),
    });
    let inner = inner.into_iter().map(|t| CommonTangent {
        first: t,
        second: second.support_parameter(-normal(t)),
    });
    outer.chain(inner).collect()
}

/// The parameters of the two points where lines through `point` touch the
/// ellipse, or none when the point is not outside it: in the local frame
/// `n(t)·q = 1`, so `t = arg q ± acos(1/|q|)`.
pub(crate) fn point_tangents(point: Vec2, boundary: &Boundary) -> Vec<f64> {
    let local = boundary.to_local(point);
    let radius = local.norm();
    if radius <= 1.0 {
        return Vec::new();
    }
    let (direction, spread) = (local.y.atan2(local.x), (1.0 / radius).acos());
    vec![direction - spread, direction + spread]
}

/// The parameters where the boundary of `first` crosses that of `second`:
/// the zeros of `R_second(p_first(t))`, at most four.
pub(crate) fn crossings(first: &Boundary, second: &Boundary) -> Vec<f64> {
    let samples = sample_count(aspect(&second.local_axes(first)));
    periodic_roots(
        |t| second.to_local(first.point(t)).norm_squared() - 1.0,
        samples,
    )
}

/// The ratio of the singular values of a 2×2 matrix: the aspect ratio of
/// the ellipse it maps the unit circle to. With `F = ‖M‖²` (Frobenius) and
/// `D = |det M|`, `σ₁² = (F + √(F² − 4D²)) / 2` and `σ₁σ₂ = D`.
fn aspect(m: &Matrix2<f64>) -> f64 {
    let frobenius = m.norm_squared();
    let det = m.determinant().abs();
    let larger = 0.5 * (frobenius + (frobenius * frobenius - 4.0 * det * det).max(0.0).sqrt());
    larger / det
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::EllipseShape;
    use crate::model::{Obstacle, ObstacleShape};

    fn ellipse(x: f64, y: f64, a: f64, b: f64, angle: f64) -> Boundary {
        let obstacle = Obstacle {
            label: None,
            shape: ObstacleShape::Ellipse,
            center: Vec2::new(x, y),
            semi_axes: Vec2::new(a, b),
            angle,
            d_max: None,
            motion: None,
            span: Default::default(),
        };
        Boundary::new(&EllipseShape::new(&obstacle, 0.0, 1.0))
    }

    /// Each touching point is on its ellipse, the line through both is
    /// perpendicular to the normal there, and it enters neither ellipse.
    fn assert_tangent(first: &Boundary, second: &Boundary, tangent: CommonTangent) {
        let (p, q) = (first.point(tangent.first), second.point(tangent.second));
        let direction = q - p;
        for (boundary, touch) in [(first, p), (second, q)] {
            let local = boundary.to_local(touch);
            assert!((local.norm_squared() - 1.0).abs() < 1e-12, "{tangent:?}");
            let along = boundary.inverse * direction;
            assert!(local.dot(&along).abs() < 1e-9 * along.norm(), "{tangent:?}");
            let line = (p - direction * 10.0, q + direction * 10.0);
            assert!(!boundary.blocks(line.0, line.1), "{tangent:?}");
        }
    }

    #[test]
    fn two_apart_ellipses_have_four_common_tangents() {
        let first = ellipse(0.0, 0.0, 2.0, 0.5, 0.3);
        let second = ellipse(5.0, 1.0, 1.0, 0.7, -1.2);
        let tangents = common_tangents(&first, &second);
        assert_eq!(tangents.len(), 4, "{tangents:?}");
        for tangent in tangents {
            assert_tangent(&first, &second, tangent);
        }
    }

    #[test]
    fn overlapping_ellipses_have_only_outer_tangents() {
        let first = ellipse(0.0, 0.0, 2.0, 1.0, 0.0);
        let second = ellipse(2.5, 0.0, 1.0, 1.0, 0.0);
        assert_eq!(common_tangents(&first, &second).len(), 2);
        assert_eq!(crossings(&first, &second).len(), 2);
        let crossed = ellipse(0.0, 0.0, 1.0, 2.0, 0.0);
        assert_eq!(common_tangents(&first, &crossed).len(), 4);
        assert_eq!(crossings(&first, &crossed).len(), 4);
    }

    #[test]
    fn tangents_from_a_point_touch_a_circle_at_the_closed_form_angle() {
        let circle = ellipse(0.0, 0.0, 1.0, 1.0, 0.0);
        let tangents = point_tangents(Vec2::new(2.0, 0.0), &circle);
        let expected = std::f64::consts::FRAC_PI_3;
        assert!((tangents[0] + expected).abs() < 1e-15);
        assert!((tangents[1] - expected).abs() < 1e-15);
        assert!(point_tangents(Vec2::new(0.5, 0.0), &circle).is_empty());
    }
}
