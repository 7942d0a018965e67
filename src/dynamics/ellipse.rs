//! Euclidean distance from a point to an axis-aligned ellipse, for reporting
//! clearance (the control law itself only uses the implicit `R_l`).

use crate::model::Vec2;

/// Bisection steps for the root of Eberly's distance function: each halves
/// an interval of doubles, so this is enough to exhaust their precision.
const MAX_BISECTIONS: usize = 1100;

/// The distance from `p` (in the ellipse's frame) to the ellipse with
/// semi-axes `a`, `b` centred at the origin; 0 for points inside.
///
/// This is D. Eberly's robust method ("Distance from a Point to an
/// Ellipse"), reduced to the first quadrant with the major axis first.
pub fn distance_to_ellipse(p: Vec2, a: f64, b: f64) -> f64 {
    let (x, y) = (p.x.abs(), p.y.abs());
    if (x / a).powi(2) + (y / b).powi(2) <= 1.0 {
        return 0.0;
    }
    if a >= b {
        quadrant_distance(a, b, x, y)
    } else {
        quadrant_distance(b, a, y, x)
    }
}

/// `e0 ≥ e1 > 0`, `y0, y1 ≥ 0`, the point outside the ellipse.
fn quadrant_distance(e0: f64, e1: f64, y0: f64, y1: f64) -> f64 {
    if y1 > 0.0 {
        if y0 > 0.0 {
            let (z0, z1) = (y0 / e0, y1 / e1);
            let g = z0 * z0 + z1 * z1 - 1.0;
            let r0 = (e0 / e1).powi(2);
            let s = root(r0, z0, z1, g);
            let x0 = r0 * y0 / (s + r0);
            let x1 = y1 / (s + 1.0);
            return (x0 - y0).hypot(x1 - y1);
        }
        return (y1 - e1).abs();
    }
    let numer = e0 * y0;
    let denom = e0 * e0 - e1 * e1;
    if numer < denom {
        let xde = numer / denom;
        let x0 = e0 * xde;
        let x1 = e1 * (1.0 - xde * xde).sqrt();
        return (x0 - y0).hypot(x1);
    }
    (y0 - e0).abs()
}

/// The root `s` of `(r0 z0/(s + r0))² + (z1/(s + 1))² = 1` by bisection.
fn root(r0: f64, z0: f64, z1: f64, g: f64) -> f64 {
    let n0 = r0 * z0;
    let mut s0 = z1 - 1.0;
    let mut s1 = if g < 0.0 { 0.0 } else { n0.hypot(z1) - 1.0 };
    let mut s = 0.0;
    for _ in 0..MAX_BISECTIONS {
        s = 0.5 * (s0 + s1);
        if s == s0 || s == s1 {
            break;
        }
        let ratio0 = n0 / (s + r0);
        let ratio1 = z1 / (s + 1.0);
        let value = ratio0 * ratio0 + ratio1 * ratio1 - 1.0;
        if value > 0.0 {
            s0 = s;
        } else if value < 0.0 {
            s1 = s;
        } else {
            break;
        }
    }
    s
}
