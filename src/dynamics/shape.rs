//! One obstacle as the control laws see it: an ellipse inflated by the robot
//! radius and rotated, with its sensing margin. It gives the laws the
//! implicit distance `R_l`, its gradient, and the Euclidean nearest point
//! (for clearance and for the potential-field law).

use crate::model::{Obstacle, Vec2};

/// The quadratic form `Q(d) = xx·dx² + xy·dx·dy + yy·dy²` of an offset `d`
/// from an ellipse's centre, equal to `(u/a)² + (w/b)²` with `(u, w)` the
/// offset rotated into the ellipse's frame. For an axis-aligned ellipse
/// `xy = 0` and this is bit for bit the paper's expression with reciprocals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadraticForm {
    pub xx: f64,
    pub xy: f64,
    pub yy: f64,
}

impl QuadraticForm {
    /// The form of the ellipse with semi-axes `a`, `b`, rotated by `angle`.
    pub fn ellipse(a: f64, b: f64, angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        let (ia2, ib2) = (1.0 / (a * a), 1.0 / (b * b));
        QuadraticForm {
            xx: c * c * ia2 + s * s * ib2,
            xy: 2.0 * c * s * (ia2 - ib2),
            yy: s * s * ia2 + c * c * ib2,
        }
    }

    /// `Q(d)`, with the operations in the order of the field's SIMD scan.
    #[inline]
    pub fn value(&self, d: Vec2) -> f64 {
        self.xx * (d.x * d.x) + self.xy * (d.x * d.y) + self.yy * (d.y * d.y)
    }

    /// `∇Q(d) = (2 xx dx + xy dy, xy dx + 2 yy dy)`.
    #[inline]
    pub fn gradient(&self, d: Vec2) -> Vec2 {
        Vec2::new(
            2.0 * self.xx * d.x + self.xy * d.y,
            self.xy * d.x + 2.0 * self.yy * d.y,
        )
    }
}

/// An obstacle inflated by the robot radius `r_p`: semi-axes `a + r_p`,
/// `b + r_p`, rotated by `angle` about `center`, with the sensing margin
/// `d_max` (its own or the scenario's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EllipseShape {
    pub center: Vec2,
    pub semi_axes: Vec2,
    pub angle: f64,
    pub d_max: f64,
    /// The body's form: `R_l(x) = body.value(x − o_l) − 1`.
    pub body: QuadraticForm,
}

/// The boundary point of an ellipse nearest to a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nearest {
    /// `c_l` on the boundary (the point itself when it is inside).
    pub point: Vec2,
    /// `ρ_l = ‖x − c_l‖`, 0 inside.
    pub distance: f64,
}

impl EllipseShape {
    pub fn new(obstacle: &Obstacle, robot_radius: f64, scenario_d_max: f64) -> Self {
        let semi_axes = obstacle.semi_axes.add_scalar(robot_radius);
        EllipseShape {
            center: obstacle.center,
            semi_axes,
            angle: obstacle.angle,
            d_max: obstacle.effective_d_max(scenario_d_max),
            body: QuadraticForm::ellipse(semi_axes.x, semi_axes.y, obstacle.angle),
        }
    }

    /// The distance measure `R_l(x)`: > 0 outside, 0 on the boundary.
    #[inline]
    pub fn body_value(&self, x: Vec2) -> f64 {
        self.body.value(x - self.center) - 1.0
    }

    /// `∇R_l(x)`.
    #[inline]
    pub fn body_gradient(&self, x: Vec2) -> Vec2 {
        self.body.gradient(x - self.center)
    }

    /// Whether the segment `a`–`b` meets the body (`R_l ≤ 0` somewhere on
    /// it). Along `x(s) = a + s(b − a)` the measure is a quadratic in `s`,
    /// `Q(d + s v) − 1 = Q(d) + 2 s B(d, v) + s² Q(v) − 1` with `d = a − o_l`,
    /// `v = b − a` and `B` the form's bilinear part, smallest at
    /// `s = −B(d, v)/Q(v)` clamped to `[0, 1]`.
    pub fn touches_segment(&self, a: Vec2, b: Vec2) -> bool {
        let (d, v, q) = (a - self.center, b - a, &self.body);
        let along = q.value(v);
        let cross = q.xx * d.x * v.x + 0.5 * q.xy * (d.x * v.y + d.y * v.x) + q.yy * d.y * v.y;
        let s = match along > 0.0 {
            true => (-cross / along).clamp(0.0, 1.0),
            false => 0.0,
        };
        self.body_value(a + v * s) <= 0.0
    }

    /// The boundary point nearest to `x` and the Euclidean distance to it.
    pub fn nearest(&self, x: Vec2) -> Nearest {
        let (s, c) = self.angle.sin_cos();
        let d = x - self.center;
        let local = Vec2::new(c * d.x + s * d.y, -s * d.x + c * d.y);
        let Some(on_boundary) = nearest_on_ellipse(local, self.semi_axes.x, self.semi_axes.y)
        else {
            return Nearest {
                point: x,
                distance: 0.0,
            };
        };
        let rotated = Vec2::new(
            c * on_boundary.x - s * on_boundary.y,
            s * on_boundary.x + c * on_boundary.y,
        );
        Nearest {
            point: self.center + rotated,
            distance: (local - on_boundary).norm(),
        }
    }
}

/// A bound on the iterations for the root of Eberly's distance function:
/// Newton's method needs a handful, and each fallback halving halves an
/// interval of doubles, so this is far more than either can use.
const MAX_ITERATIONS: usize = 1100;

/// The distance from `p` (in the ellipse's frame) to the ellipse with
/// semi-axes `a`, `b` centred at the origin; 0 for points inside.
pub fn distance_to_ellipse(p: Vec2, a: f64, b: f64) -> f64 {
    nearest_on_ellipse(p, a, b).map_or(0.0, |c| (p - c).norm())
}

/// The point of the ellipse with semi-axes `a`, `b` centred at the origin
/// nearest to `p` (both in the ellipse's frame), or `None` for points inside.
///
/// This is D. Eberly's robust method ("Distance from a Point to an
/// Ellipse"), reduced to the first quadrant with the major axis first.
fn nearest_on_ellipse(p: Vec2, a: f64, b: f64) -> Option<Vec2> {
    let (x, y) = (p.x.abs(), p.y.abs());
    if (x / a).powi(2) + (y / b).powi(2) <= 1.0 {
        return None;
    }
    let quadrant = if a >= b {
        quadrant_nearest(a, b, x, y)
    } else {
        let swapped = quadrant_nearest(b, a, y, x);
        Vec2::new(swapped.y, swapped.x)
    };
    Some(Vec2::new(
        quadrant.x.copysign(p.x),
        quadrant.y.copysign(p.y),
    ))
}

/// The nearest point for `e0 ≥ e1 > 0` and `y0, y1 ≥ 0` outside the ellipse.
fn quadrant_nearest(e0: f64, e1: f64, y0: f64, y1: f64) -> Vec2 {
    if y1 > 0.0 {
        if y0 > 0.0 {
            let (z0, z1) = (y0 / e0, y1 / e1);
            let g = z0 * z0 + z1 * z1 - 1.0;
            let r0 = (e0 / e1).powi(2);
            let s = root(r0, z0, z1, g);
            return Vec2::new(r0 * y0 / (s + r0), y1 / (s + 1.0));
        }
        return Vec2::new(0.0, e1);
    }
    let numer = e0 * y0;
    let denom = e0 * e0 - e1 * e1;
    if numer < denom {
        let xde = numer / denom;
        return Vec2::new(e0 * xde, e1 * (1.0 - xde * xde).sqrt());
    }
    Vec2::new(e0, 0.0)
}

/// The root `s` of `F(s) = (r0 z0/(s + r0))² + (z1/(s + 1))² − 1` between
/// `z1 − 1` (where `F ≥ 0`) and Eberly's upper bound (where `F ≤ 0`), by
/// bracketed Newton. `F` is convex and decreasing there, so every tangent
/// lies below it and each Newton step lands at or left of the root: from
/// the left end the iterates climb to it without overshooting, in a handful
/// of steps where bisection takes up to ~1100 halvings. A step that would
/// leave the bracket (rounding) halves the bracket instead.
fn root(r0: f64, z0: f64, z1: f64, g: f64) -> f64 {
    let (n0, mut lo, mut hi) = bracket(r0, z0, z1, g);
    let mut s = lo;
    for _ in 0..MAX_ITERATIONS {
        let (value, slope) = distance_function(n0, r0, z1, s);
        if value > 0.0 {
            lo = s;
        } else if value < 0.0 {
            hi = s;
        } else {
            break;
        }
        let newton = s - value / slope;
        if newton == s {
            break;
        }
        let next = if lo < newton && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if next == lo || next == hi {
            break;
        }
        s = next;
    }
    s
}

/// `n0 = r0 z0` and Eberly's bracket `[z1 − 1, upper]` of the root of [`root`].
fn bracket(r0: f64, z0: f64, z1: f64, g: f64) -> (f64, f64, f64) {
    let n0 = r0 * z0;
    let upper = if g < 0.0 { 0.0 } else { n0.hypot(z1) - 1.0 };
    (n0, z1 - 1.0, upper)
}

/// `F(s)` of [`root`] and its slope `F'(s) = −2 [(n0/(s + r0))²/(s + r0) +
/// (z1/(s + 1))²/(s + 1)]`, for `n0 = r0 z0`.
fn distance_function(n0: f64, r0: f64, z1: f64, s: f64) -> (f64, f64) {
    let ratio0 = n0 / (s + r0);
    let ratio1 = z1 / (s + 1.0);
    let value = ratio0 * ratio0 + ratio1 * ratio1 - 1.0;
    let slope = -2.0 * (ratio0 * ratio0 / (s + r0) + ratio1 * ratio1 / (s + 1.0));
    (value, slope)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn rotated(angle: f64) -> EllipseShape {
        let obstacle = Obstacle {
            label: None,
            shape: crate::model::ObstacleShape::Ellipse,
            center: Vec2::new(1.0, -2.0),
            semi_axes: Vec2::new(3.0, 0.5),
            angle,
            d_max: None,
            motion: None,
            span: Default::default(),
        };
        EllipseShape::new(&obstacle, 0.25, 1.0)
    }

    proptest! {
        /// A segment touches the ellipse exactly when the least `R_l` over
        /// 2 000 points along it is ≤ 0, up to segments that graze it
        /// (least `R_l` within the sampling's reach of 0, left undecided).
        #[test]
        fn a_segment_touches_an_ellipse_when_some_point_of_it_is_inside(
            angle in -3.2f64..3.2,
            (ax, ay, bx, by) in (-6.0f64..6.0, -6.0f64..6.0, -6.0f64..6.0, -6.0f64..6.0),
        ) {
            let shape = rotated(angle);
            let (a, b) = (Vec2::new(ax, ay), Vec2::new(bx, by));
            let least = (0..=2000)
                .map(|i| shape.body_value(a + (b - a) * (i as f64 / 2000.0)))
                .fold(f64::INFINITY, f64::min);
            prop_assume!(least.abs() > 1e-3);
            prop_assert_eq!(shape.touches_segment(a, b), least <= 0.0);
        }
    }

    /// The nearest point lies on the boundary, and the offset to it is
    /// normal there (parallel to `∇R`), from every side of a rotated ellipse.
    #[test]
    fn nearest_point_is_on_the_boundary_along_the_normal() {
        let shape = rotated(0.7);
        for k in 0..64 {
            let theta = k as f64 * std::f64::consts::TAU / 64.0;
            let x = shape.center + 5.0 * Vec2::new(theta.cos(), theta.sin());
            let nearest = shape.nearest(x);
            assert!(shape.body_value(nearest.point).abs() < 1e-12, "at {theta}");
            let offset = x - nearest.point;
            let normal = shape.body_gradient(nearest.point);
            let cross = offset.x * normal.y - offset.y * normal.x;
            assert!(
                cross.abs() < 1e-9 * offset.norm() * normal.norm(),
                "at {theta}"
            );
            assert!(offset.dot(&normal) > 0.0);
            assert!((offset.norm() - nearest.distance).abs() < 1e-12);
        }
    }

    #[test]
    fn a_point_inside_is_its_own_nearest_point() {
        let shape = rotated(0.3);
        let nearest = shape.nearest(shape.center);
        assert_eq!(nearest.distance, 0.0);
        assert_eq!(nearest.point, shape.center);
    }

    /// Eberly's root by plain bisection, as this file computed it before the
    /// bracketed Newton: the reference the faster root is checked against.
    fn root_by_bisection(r0: f64, z0: f64, z1: f64, g: f64) -> f64 {
        let (n0, mut s0, mut s1) = bracket(r0, z0, z1, g);
        let mut s = 0.0;
        for _ in 0..MAX_ITERATIONS {
            s = 0.5 * (s0 + s1);
            if s == s0 || s == s1 {
                break;
            }
            match distance_function(n0, r0, z1, s).0 {
                value if value > 0.0 => s0 = s,
                value if value < 0.0 => s1 = s,
                _ => break,
            }
        }
        s
    }

    proptest::proptest! {
        /// Over random ellipses (aspect ratios up to 1000) and points at
        /// distances from 1e-6 to 1e3 semi-axes, in every quadrant, the
        /// nearest point from Newton's root is the bisection's to 1e-12
        /// relative, in distance and in position.
        #[test]
        fn newton_root_agrees_with_bisection(
            a in 0.01..100.0f64,
            aspect in 0.001..1.0f64,
            angle in 0.0..std::f64::consts::TAU,
            log_reach in -3.0..3.0f64,
        ) {
            let b = a * aspect;
            let (e0, e1) = (a, b);
            let on = Vec2::new(e0 * angle.cos(), e1 * angle.sin()).abs();
            let normal = Vec2::new(on.x / (e0 * e0), on.y / (e1 * e1)).normalize();
            let p = on + normal * (e0 * 10f64.powf(log_reach));
            prop_assume!(p.x > 0.0 && p.y > 0.0);
            let (z0, z1) = (p.x / e0, p.y / e1);
            let g = z0 * z0 + z1 * z1 - 1.0;
            let r0 = (e0 / e1).powi(2);
            let nearest = |s: f64| Vec2::new(r0 * p.x / (s + r0), p.y / (s + 1.0));
            let fast = nearest(root(r0, z0, z1, g));
            let slow = nearest(root_by_bisection(r0, z0, z1, g));
            let (d_fast, d_slow) = ((p - fast).norm(), (p - slow).norm());
            prop_assert!((d_fast - d_slow).abs() <= 1e-12 * d_slow, "{d_fast} vs {d_slow}");
            prop_assert!((fast - slow).norm() <= 1e-12 * e0, "{fast} vs {slow}");
        }
    }

    /// `∇R` against central differences of `R`.
    #[test]
    fn gradient_matches_finite_differences() {
        let shape = rotated(-1.1);
        let x = Vec2::new(4.0, 1.5);
        let h = 1e-6;
        let dx = (shape.body_value(x + Vec2::new(h, 0.0))
            - shape.body_value(x - Vec2::new(h, 0.0)))
            / (2.0 * h);
        let dy = (shape.body_value(x + Vec2::new(0.0, h))
            - shape.body_value(x - Vec2::new(0.0, h)))
            / (2.0 * h);
        let g = shape.body_gradient(x);
        assert!((g - Vec2::new(dx, dy)).norm() < 1e-6 * g.norm());
    }
}
