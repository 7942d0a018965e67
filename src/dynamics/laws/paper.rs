//! The paper's control law for the point mass, eq. (2)–(5) and Theorem 2 of
//! `../shared/paper.md`, one function per equation, in the paper's order.
//! Which obstacles contribute a term at a point, and how fast, is
//! [`crate::dynamics::field`]'s job; the robots apply the law in `point_mass.rs` and
//! `rp_arm.rs`.
//!
//! Notation follows the paper: the robot is at `x = (x, y)`, the target
//! centre is `e = (p1, p2)`, and for the `l`-th ellipse
//!
//! ```text
//! R_l = (x − o1l)²/a_l² + (y − o2l)²/b_l² − 1          (distance measure, > 0 outside)
//! D_l = (x − o1l)²/(a_l + d_max)² + (y − o2l)²/(b_l + d_max)²   (sensing zone: D_l < 1)
//! f_l = (x − o1l)(p2 − y) − (y − o2l)(p1 − x)
//! α_l = 1 − D_l inside the sensing zone, 0 outside
//! β_l = +1 if f_l ≤ 0, −1 if f_l > 0
//! ε   = atan( Σ_l α_l β_l / R_l )                          (5)
//! v   = |v0| ‖x − e‖ / ‖x(0) − e‖                          (2)
//! u   = v (cos(ξ + ε), sin(ξ + ε)),  ξ = atan2(p2 − y, p1 − x)   (4)
//! ```
//!
//! Two departures from the paper's text, both deliberate:
//!
//! * **The expanded controller.** Substituting (5) into (4) the paper prints
//!   `u2 = |v0| [(p2 − y) − (p1 − x) S] / (‖x(0) − e‖ √(1 + S²))` with
//!   `S = Σ α_l β_l / R_l`. Expanding `sin(ξ + ε) = sin ξ cos ε + cos ξ sin ε`
//!   gives a **plus** sign: `(p2 − y) + (p1 − x) S`. With the printed minus the
//!   velocity is no longer the goal direction rotated by `ε` (its norm is not
//!   `v`, and Theorem 2's `dL/dt` does not follow). We implement the
//!   trigonometric form (4), expanded correctly in [`velocity`].
//! * **Geometry beyond the paper.** Obstacles are inflated by the robot radius
//!   `r_p` (semi-axes `a + r_p`, `b + r_p`), may be rotated (handled by
//!   rotating `x − o_l` into the ellipse's frame, precomputed by
//!   [`crate::dynamics::field`] as a quadratic form), and may carry their own `d_max`. With `r_p = 0` and no rotation the
//!   formulas above are exactly the paper's.

use crate::model::Vec2;

/// `v = |v0| ‖x − e‖ / ‖x(0) − e‖`, eq. (2), is `k ‖x − e‖` with this
/// `k = |v0| / ‖x(0) − e‖`.
pub fn speed_gain(speed: f64, start: Vec2, e: Vec2) -> f64 {
    speed / (start - e).norm()
}

/// `f_l = (x − o1l)(p2 − y) − (y − o2l)(p1 − x)`, for the obstacle offset
/// `d = x − o_l` and the goal offset `g = e − x`: the cross product `d × g`.
pub fn side(d: Vec2, g: Vec2) -> f64 {
    d.x * g.y - d.y * g.x
}

/// `β_l = 1` if `f_l ≤ 0` (turn left), `−1` if `f_l > 0` (turn right).
pub fn beta(side: f64) -> f64 {
    if side <= 0.0 {
        1.0
    } else {
        -1.0
    }
}

/// One term `α_l β_l / R_l` of the sum in (5), for an obstacle whose
/// sensing zone holds the point (`D_l < 1`, so `α_l = 1 − D_l`).
#[inline(always)]
pub fn avoidance_term(zone: f64, beta: f64, body: f64) -> f64 {
    (1.0 - zone) * beta / body
}

/// `ε = tan⁻¹(S)` with `S = Σ_l α_l β_l / R_l`, eq. (5).
pub fn turning_angle(sum: f64) -> f64 {
    sum.atan()
}

/// `|S|` beyond which `√(1 + S²)` is replaced by `|S|` (they agree to the last
/// bit long before, and `S²` would overflow).
const HUGE_SUM: f64 = 1e150;

/// `cos ε = 1/√(1 + S²)` for `ε` of (5), guarded against overflow of `S²`;
/// exactly 1 without the square root outside every sensing zone.
#[inline]
pub fn cos_turning_angle(sum: f64) -> f64 {
    if sum == 0.0 {
        1.0
    } else if sum.abs() < HUGE_SUM {
        1.0 / (1.0 + sum * sum).sqrt()
    } else {
        1.0 / sum.abs()
    }
}

/// The controllers (4), `u = v (cos(ξ + ε), sin(ξ + ε))`, with `v` from (2)
/// and `ε` from (5), expanded as the paper does after (5), with the sign
/// corrected:
///
/// ```text
/// u1 = k [(p1 − x) − (p2 − y) S] / √(1 + S²)
/// u2 = k [(p2 − y) + (p1 − x) S] / √(1 + S²)      (the paper prints "−" here)
/// ```
///
/// with `k` = [`speed_gain`].
#[inline(always)]
pub fn velocity(x: Vec2, e: Vec2, gain: f64, sum: f64) -> Vec2 {
    let g = e - x;
    let scale = gain * cos_turning_angle(sum);
    Vec2::new(scale * (g.x - g.y * sum), scale * (g.y + g.x * sum))
}

/// The controllers (4) outside every sensing zone: there `S = 0`, so
/// `ε = 0` and `u = v (cos ξ, sin ξ) = k (e − x)`, the goal direction at the
/// speed (2). The same numbers as [`velocity`] with `sum = 0`, without the
/// work that `S` needs.
#[inline(always)]
pub fn velocity_outside_zones(x: Vec2, e: Vec2, gain: f64) -> Vec2 {
    (e - x) * gain
}

/// The Lyapunov function of Theorem 2, `L = ½ ‖x − e‖²`.
pub fn lyapunov(x: Vec2, e: Vec2) -> f64 {
    0.5 * (x - e).norm_squared()
}

/// Its rate along (1) under (4), Theorem 2:
/// `dL/dt = −v ‖x − e‖ / √(1 + S²)` with `v = k ‖x − e‖`.
pub fn lyapunov_rate(x: Vec2, e: Vec2, gain: f64, sum: f64) -> f64 {
    -gain * (x - e).norm_squared() * cos_turning_angle(sum)
}
