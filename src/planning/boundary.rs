//! An inflated ellipse's boundary as a curve: `p(t) = c + A (cos t, sin t)`
//! with `A = rotation(angle) · diag(a, b)`, the unit circle's affine image.
//! In the local frame `u = A⁻¹ (x − c)` the ellipse is the unit disk, which
//! makes tangents, segment tests and crossings short formulas.

use nalgebra::Matrix2;

use crate::dynamics::EllipseShape;
use crate::model::Vec2;

/// How far into an obstacle a segment or a point may reach, in the local
/// frame's squared radius (`|u|² − 1`), and still count as clear: segments
/// tangent to an ellipse touch it up to rounding.
pub(crate) const CLEARANCE_TOLERANCE: f64 = 1e-9;

/// The widest parameter step of a drawn arc (radians): the drawing stands
/// off the boundary by at most `1/cos(step/2) − 1 ≈ 3·10⁻⁴` of a semi-axis.
const DRAWING_STEP: f64 = std::f64::consts::TAU / 128.0;

/// Gauss–Legendre nodes and weights on `[−1, 1]`, 5 points (exact for
/// polynomials of degree 9).
const GAUSS_NODES: [f64; 5] = [
    0.0,
    -0.538_469_310_105_683,
    0.538_469_310_105_683,
    -0.906_179_845_938_664,
    0.906_179_845_938_664,
];
const GAUSS_WEIGHTS: [f64; 5] = [
    0.568_888_888_888_889,
    0.478_628_670_499_366,
    0.478_628_670_499_366,
    0.236_926_885_056_189,
    0.236_926_885_056_189,
];

/// Arc lengths are integrated to this fraction of the semi-major axis.
const ARC_TOLERANCE: f64 = 1e-13;

/// Halvings of an arc before its quadrature is accepted as it is.
const MAX_ARC_DEPTH: u32 = 24;

#[derive(Debug, Clone)]
pub(crate) struct Boundary {
    pub(crate) center: Vec2,
    /// `A`: its columns are the semi-axes as vectors.
    axes: Matrix2<f64>,
    /// `A⁻¹`, from the local frame's point of view the map to the unit disk.
    pub(crate) inverse: Matrix2<f64>,
    major: f64,
    /// Half the sides of the axis-aligned box around the ellipse.
    half_extent: Vec2,
}

impl Boundary {
    pub(crate) fn new(shape: &EllipseShape) -> Self {
        let (s, c) = shape.angle.sin_cos();
        let (a, b) = (shape.semi_axes.x, shape.semi_axes.y);
        Boundary {
            center: shape.center,
            axes: Matrix2::new(c * a, -s * b, s * a, c * b),
            inverse: Matrix2::new(c / a, s / a, -s / b, c / b),
            major: a.max(b),
            half_extent: Vec2::new((a * c).hypot(b * s), (a * s).hypot(b * c)),
        }
    }

    /// The circle about `center`: the ellipse with equal axes and no angle.
    pub(crate) fn circle(center: Vec2, radius: f64) -> Self {
        Boundary {
            center,
            axes: Matrix2::new(radius, 0.0, 0.0, radius),
            inverse: Matrix2::new(1.0 / radius, 0.0, 0.0, 1.0 / radius),
            major: radius,
            half_extent: Vec2::repeat(radius),
        }
    }

    /// The semi-major axis: how large the ellipse is.
    pub(crate) fn size(&self) -> f64 {
        self.major
    }

    /// `p(t)`.
    pub(crate) fn point(&self, t: f64) -> Vec2 {
        self.center + self.axes * unit(t)
    }

    pub(crate) fn to_local(&self, x: Vec2) -> Vec2 {
        self.inverse * (x - self.center)
    }

    /// `A⁻¹ A_other`: the other ellipse's axes seen in this local frame.
    pub(crate) fn local_axes(&self, other: &Boundary) -> Matrix2<f64> {
        self.inverse * other.axes
    }

    /// The parameter of the boundary point whose outward normal is `normal`:
    /// the support point, `u = Aᵀn / |Aᵀn|`.
    pub(crate) fn support_parameter(&self, normal: Vec2) -> f64 {
        let u = self.axes.transpose() * normal;
        u.y.atan2(u.x)
    }

    /// True when `x` lies strictly inside, deeper than the tolerance.
    pub(crate) fn contains(&self, x: Vec2) -> bool {
        self.overlaps_box(x, x) && self.to_local(x).norm_squared() - 1.0 < -CLEARANCE_TOLERANCE
    }

    /// True when the segment from `p` to `q` enters the ellipse deeper than
    /// the tolerance: the minimum over `s ∈ [0, 1]` of `|u(s)|² − 1`, a
    /// quadratic in `s`.
    pub(crate) fn blocks(&self, p: Vec2, q: Vec2) -> bool {
        if !self.overlaps_box(p.inf(&q), p.sup(&q)) {
            return false;
        }
        let from = self.to_local(p);
        let along = self.inverse * (q - p);
        let (alpha, beta) = (along.norm_squared(), 2.0 * from.dot(&along));
        let s = if alpha > 0.0 {
            (-beta / (2.0 * alpha)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        from.norm_squared() - 1.0 + s * (beta + s * alpha) < -CLEARANCE_TOLERANCE
    }

    /// True when the axis-aligned boxes of the ellipse and of `lo..hi` meet.
    pub(crate) fn overlaps_box(&self, lo: Vec2, hi: Vec2) -> bool {
        let (own_lo, own_hi) = (
            self.center - self.half_extent,
            self.center + self.half_extent,
        );
        own_lo.x <= hi.x && lo.x <= own_hi.x && own_lo.y <= hi.y && lo.y <= own_hi.y
    }

    /// True when the boxes of two ellipses meet (a necessary condition for
    /// the ellipses to).
    pub(crate) fn may_overlap(&self, other: &Boundary) -> bool {
        other.overlaps_box(
            self.center - self.half_extent,
            self.center + self.half_extent,
        )
    }

    /// The length of the boundary from `p(from)` to `p(to)`, either way
    /// round: `∫ |A (−sin t, cos t)| dt`, by adaptive Gauss–Legendre.
    pub(crate) fn arc_length(&self, from: f64, to: f64) -> f64 {
        let (lo, hi) = (from.min(to), from.max(to));
        let whole = self.gauss(lo, hi);
        self.refine(lo, hi, whole, 0)
    }

    fn speed(&self, t: f64) -> f64 {
        (self.axes * Vec2::new(-t.sin(), t.cos())).norm()
    }

    fn gauss(&self, lo: f64, hi: f64) -> f64 {
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        let sum: f64 = GAUSS_NODES
            .iter()
            .zip(GAUSS_WEIGHTS)
            .map(|(x, w)| w * self.speed(mid + half * x))
            .sum();
        half * sum
    }

    fn refine(&self, lo: f64, hi: f64, whole: f64, depth: u32) -> f64 {
        let mid = 0.5 * (lo + hi);
        let (left, right) = (self.gauss(lo, mid), self.gauss(mid, hi));
        if (left + right - whole).abs() <= ARC_TOLERANCE * self.major || depth == MAX_ARC_DEPTH {
            return left + right;
        }
        self.refine(lo, mid, left, depth + 1) + self.refine(mid, hi, right, depth + 1)
    }

    /// Appends a drawing of the arc from `p(from)` (already drawn) to
    /// `p(to)`: the vertices of the polygon circumscribing the arc, whose
    /// sides touch it at equally spaced parameters, so the drawing stays
    /// outside the obstacle.
    pub(crate) fn draw_arc(&self, from: f64, to: f64, points: &mut Vec<Vec2>) {
        let pieces = ((to - from).abs() / DRAWING_STEP).ceil().max(1.0);
        let step = (to - from) / pieces;
        let stand_off = 1.0 / (0.5 * step).cos();
        for k in 0..pieces as usize {
            let t = from + (k as f64 + 0.5) * step;
            points.push(self.center + self.axes * (stand_off * unit(t)));
        }
        points.push(self.point(to));
    }
}

/// `(cos t, sin t)`.
pub(crate) fn unit(t: f64) -> Vec2 {
    let (s, c) = t.sin_cos();
    Vec2::new(c, s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Obstacle, ObstacleShape};
    use std::f64::consts::{PI, TAU};

    fn ellipse(a: f64, b: f64, angle: f64) -> Boundary {
        let obstacle = Obstacle {
            label: None,
            shape: ObstacleShape::Ellipse,
            center: Vec2::new(1.0, 2.0),
            semi_axes: Vec2::new(a, b),
            angle,
            d_max: None,
            motion: None,
            span: Default::default(),
        };
        Boundary::new(&EllipseShape::new(&obstacle, 0.0, 1.0))
    }

    #[test]
    fn points_lie_on_the_ellipse_the_shape_describes() {
        let obstacle = Obstacle {
            label: None,
            shape: ObstacleShape::Ellipse,
            center: Vec2::new(-1.0, 0.5),
            semi_axes: Vec2::new(2.0, 0.3),
            angle: 0.8,
            d_max: None,
            motion: None,
            span: Default::default(),
        };
        let shape = EllipseShape::new(&obstacle, 0.2, 1.0);
        let boundary = Boundary::new(&shape);
        for k in 0..32 {
            let p = boundary.point(k as f64 * TAU / 32.0);
            assert!(shape.body_value(p).abs() < 1e-12);
        }
    }

    #[test]
    fn a_circle_arc_is_radius_times_angle() {
        let circle = ellipse(1.5, 1.5, 0.3);
        assert!((circle.arc_length(0.2, 2.2) - 3.0).abs() < 1e-12);
    }

    /// The Gauss–Kummer series `π(a + b) Σ C(½, n)² hⁿ` converges fast at
    /// a/b = 4; a slender ellipse is checked against a fine polygon.
    #[test]
    fn the_perimeter_matches_independent_computations() {
        let (a, b) = (4.0f64, 1.0);
        let h = ((a - b) / (a + b)).powi(2);
        let (mut binomial, mut series) = (1.0, 1.0);
        for n in 1..60 {
            binomial *= (0.5 - (n - 1) as f64) / n as f64;
            series += binomial * binomial * h.powi(n);
        }
        let gauss_kummer = PI * (a + b) * series;
        let perimeter = ellipse(a, b, 1.0).arc_length(0.0, TAU);
        assert!((perimeter - gauss_kummer).abs() < 1e-12 * perimeter);
        let slender = ellipse(50.0, 0.05, 0.0);
        let n = 200_000;
        let polygon: f64 = (0..n)
            .map(|k| {
                let t = |k: usize| k as f64 * TAU / n as f64;
                (slender.point(t(k + 1)) - slender.point(t(k))).norm()
            })
            .sum();
        let perimeter = slender.arc_length(0.0, TAU);
        assert!(perimeter > polygon && perimeter - polygon < 1e-8 * perimeter);
    }

    #[test]
    fn a_segment_tangent_to_the_ellipse_is_clear_and_one_through_it_blocked() {
        let e = ellipse(2.0, 1.0, 0.0);
        let (p, q) = (Vec2::new(-5.0, 3.0), Vec2::new(5.0, 3.0));
        assert!(!e.blocks(p, q));
        assert!(e.blocks(Vec2::new(-5.0, 2.9), Vec2::new(5.0, 2.9)));
        assert!(!e.blocks(Vec2::new(-5.0, 2.9), Vec2::new(-1.5, 2.9)));
    }

    #[test]
    fn a_drawn_arc_stays_outside_and_ends_on_the_boundary() {
        let e = ellipse(2.0, 0.5, 0.4);
        let mut points = vec![e.point(0.3)];
        e.draw_arc(0.3, -2.0, &mut points);
        assert!((points.last().unwrap() - e.point(-2.0)).norm() < 1e-12);
        for pair in points.windows(2) {
            for s in 0..=10 {
                let x = pair[0] + (pair[1] - pair[0]) * (s as f64 / 10.0);
                assert!(e.to_local(x).norm_squared() >= 1.0 - 1e-12);
            }
        }
    }
}
