//! A control-barrier-function safety filter for the point mass (A. D. Ames,
//! X. Xu, J. W. Grizzle, P. Tabuada, "Control barrier function based
//! quadratic programs for safety critical systems", IEEE TAC 62(8), 2017,
//! eq. (12) with the class-K function `α(h) = γ h`): with every obstacle's
//! distance measure as a barrier, `h_l = R_l`,
//!
//! ```text
//! u_nom = k (e − x)                                   (the paper's law with S = 0)
//! u     = argmin ‖u − u_nom‖²  s.t.  ∇R_l(x) · u + γ R_l(x) ≥ 0  for every l
//! ```
//!
//! solved exactly by [`qp::nearest_feasible`]. Since `dR_l/dt = ∇R_l · ẋ ≥
//! −γ R_l`, `R_l(t) ≥ R_l(0) e^{−γt} > 0`: the set outside the obstacles is
//! forward invariant in continuous time (Ames et al., Prop. 1). The filter
//! has no potential of its own; the audit watches `½‖x − e‖²`.
//!
//! Walls are barriers like the ellipses, `h_w = R_w = δ²/w² − 1` at the
//! curve's nearest point (`super`'s doc), constrained after them. `R_w` is
//! continuous everywhere, but `∇R_w` jumps across the medial axis of a
//! concave wall (a polyline's inner corner, the inside of an arc), where
//! two curve points are equally near and the filter constrains the one the
//! tie rule picks; the integrated check below watches `R_w` itself, so a
//! step that loses the barrier there is re-done like any other.
//!
//! Every obstacle is a constraint, wherever it is: `u = 0` satisfies them
//! all outside the obstacles, so a far one is rarely cut, and an inactive
//! one costs the solver a single dot product, about what a test proving it
//! inactive would.
//!
//! **Steps that keep the barrier.** The filter's promise integrates to
//! `R_l(t + h) ≥ e^{−γh} R_l(t)` over any interval (the comparison lemma
//! applied to `dR_l/dt ≥ −γ R_l`, whatever the active set), the integrated
//! form of the discrete-time barrier condition of A. Agrawal, K. Sreenath,
//! "Discrete control barrier functions for safety-critical control of
//! discrete systems", RSS 2017. A step of the integrator is checked against
//! it for the barrier shifted by [`STEP_MARGIN`] ([`Cbf::keeps_barriers`]):
//! rk4 re-does a step that breaks it in halves. Where it holds at every step
//! end, induction gives `R_l + B ≥ e^{−γt} (R_l(0) + B) > 0`, so no step end
//! is deeper than `B`, a tenth of the collision depth. What breaks it is rk4's
//! own truncation error, `O(h⁵)` per step, whose constant grows sharply
//! with the path's curvature: sliding round the tip of a slender ellipse it
//! reaches 1e-10 per step of 0.01, while the exact flow's pull back,
//! `γ h |R_l|`, is only 1e-11 at `R_l = −1e-9` (measured: docs/laws.md).
//!
//! **Moving obstacles** make the barriers time-varying, `h_l = R_l(x, t)`,
//! and the condition becomes `dR_l/dt = ∇R_l · u + ∂R_l/∂t ≥ −γ R_l`
//! (Ames et al. 2017, Section III, for `h(x, t)`; X. Xu, "Constrained
//! control of input-output linearizable systems using control sharing
//! barrier functions", Automatica 87, 2018, for time-varying barriers):
//!
//! ```text
//! ∇R_l(x, t) · u ≥ −γ R_l(x, t) − ∂R_l/∂t(x, t)     for every moving l
//! ```
//!
//! with `∂R_l/∂t = −∇R_l · v` at fixed `x`, `v` the velocity of the
//! obstacle's point at `x`, exact from the motion's expressions
//! ([`MovingField::barrier`](crate::dynamics::moving::MovingField::barrier);
//! the right derivative where a motion has a kink). The comparison lemma gives `R_l(x(t), t) ≥ e^{−γt} R_l(x(0), 0)`
//! as before, and the step check compares `R_l(to, t + h)` with
//! `R_l(from, t)`. `u = 0` no longer satisfies a constraint whose obstacle
//! approaches (`∂R/∂t < −γR`), and the QP has no speed bound, so one
//! obstacle alone is always escaped (by running as fast as it comes); two
//! whose constraints contradict (an obstacle pushing the robot into a wall
//! or another obstacle) leave the QP empty, and the filter gives its
//! least-violating velocity ([`qp`]'s doc): the run then reports the
//! collision it cannot prevent.
//!
//! Known failures: the filter stalls at equilibria on obstacle boundaries
//! where `u_nom` is normal to the boundary (M. F. Reis, A. P. Aguiar,
//! P. Tabuada, "Control barrier function-based quadratic programs introduce
//! undesirable asymptotically stable equilibria", IEEE L-CSS 5(2), 2021).
//! Its field is defined inside obstacles too, where the constraints may
//! contradict each other; there it gives the least-violating velocity.

use super::qp::{self, HalfPlane};
use super::{Barrier, Obstacles, Steering};
use crate::dynamics::moving::TimedBarrier;
use crate::dynamics::point_mass::CBF_COLLISION_DEPTH;
use crate::dynamics::walls::WallShape;
use crate::dynamics::EllipseShape;
use crate::model::Vec2;

/// The shift `B` of the barriers a step is checked against: a step end may
/// lie `B` inside an obstacle (rk4's error, kept this small), a tenth of
/// the depth the collision rule allows.
pub const STEP_MARGIN: f64 = CBF_COLLISION_DEPTH / 10.0;

/// The value above which a moving barrier's step check sees `min(R, 1)`:
/// a turning slender ellipse's constraint binds at any distance (its `R`
/// falls faster than `e^{−γt}` far away: docs/laws.md), where `R` is large
/// and the integrator's error in it, `|∇R|` times the position's, exceeds
/// the check's absolute room by orders of magnitude; dopri5 then halved
/// every step to its floor. The saturated barrier keeps the induction of
/// the module's doc (a step ending above the ceiling passes, one entering
/// below it must keep `e^{−γh}` of the ceiling), so no step end is deeper
/// than `B` still.
const MOVING_CHECK_CEILING: f64 = 1.0;

/// `law cbf { gamma = … }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cbf {
    /// The class-K gain `γ` (> 0): how fast `R_l` may shrink, `e^{−γt}`.
    pub gamma: f64,
}

impl Cbf {
    /// The filtered velocity at `x` for the target centre `e`, the speed
    /// gain `k = gain` and every obstacle of the field at its instant: the
    /// fixed ellipses' constraints, the fixed walls', then the moving ones'.
    pub fn steer(&self, x: Vec2, e: Vec2, gain: f64, obstacles: &Obstacles) -> Steering {
        let nominal = gain * (e - x);
        // Where nothing moves, the fixed slices alone, without a test of the
        // moving part at each constraint (4 % fewer instructions a step than
        // one closure for both: docs/performance.md).
        let velocity = match obstacles.moving {
            None => self.among_fixed(nominal, x, obstacles.ellipses, obstacles.walls),
            Some(_) => self.among_moving(nominal, x, obstacles),
        };
        Steering {
            velocity,
            potential: 0.5 * (x - e).norm_squared(),
        }
    }

    /// The QP's solution among fixed obstacles only.
    fn among_fixed(
        &self,
        nominal: Vec2,
        x: Vec2,
        ellipses: &[EllipseShape],
        walls: &[WallShape],
    ) -> Vec2 {
        let count = ellipses.len() + walls.len();
        // Inlined by hand: since `steer` has a second QP, LLVM no longer
        // inlines this closure by itself, and a call per constraint cost
        // the filter 7 % (docs/performance.md, session 7).
        qp::nearest_feasible(
            nominal,
            count,
            #[inline(always)]
            move |l| match ellipses.get(l) {
                Some(shape) => self.barrier(shape, x),
                None => self.barrier(&walls[l - ellipses.len()], x),
            },
        )
    }

    /// The QP's solution with the moving obstacles' time-varying barriers.
    #[inline(never)]
    fn among_moving(&self, nominal: Vec2, x: Vec2, obstacles: &Obstacles) -> Vec2 {
        qp::nearest_feasible(nominal, obstacles.count(), |i| {
            self.constraint(obstacles.barrier(i, x))
        })
    }

    /// Whether a step from `from` at time `t` (the obstacles' instant) to
    /// `to` at `t + h` keeps every shifted barrier: `R_l(to, t + h) + B ≥
    /// e^{−γh} (R_l(from, t) + B)`, which the exact flow keeps with room
    /// `(1 − e^{−γh}) B` to spare (see the module's doc).
    /// No allowance for rounding: one that let every step end fall short
    /// by `a` would let the bound on the depth grow to `B + a / (1 − e^{−γh})`
    /// (measured: rk4's error used all of it). The rounding of `R_l`, about
    /// 1e-15, is below the room down to sub-steps with `γh ≈ 1e-5`; a
    /// shorter one that rounding alone fails is halved to rk4's cap and kept.
    pub fn keeps_barriers(&self, obstacles: &Obstacles, from: Vec2, to: Vec2, h: f64) -> bool {
        let decay = (-self.gamma * h).exp();
        let keeps = |before: f64, after: f64| after + STEP_MARGIN >= decay * (before + STEP_MARGIN);
        let fixed = keep_all(obstacles.ellipses, from, to, keeps)
            && keep_all(obstacles.walls, from, to, keeps);
        let saturated = |r: f64| r.min(MOVING_CHECK_CEILING);
        fixed
            && obstacles.moving.is_none_or(|(field, t)| {
                (0..field.len()).all(|k| {
                    let before = saturated(field.body_value(k, t, from));
                    keeps(before, saturated(field.body_value(k, t + h, to)))
                })
            })
    }

    /// The constraint of one obstacle, `∇R · u ≥ −γ R − ∂R/∂t`.
    pub fn constraint(&self, barrier: TimedBarrier) -> HalfPlane {
        HalfPlane {
            normal: barrier.gradient,
            bound: -self.gamma * barrier.value - barrier.rate,
        }
    }

    /// The constraint of fixed obstacle `l`, `∇R_l(x) · u ≥ −γ R_l(x)`.
    /// (The fixed case of [`constraint`](Self::constraint) written out, so
    /// that the static path computes no rate.)
    pub fn barrier(&self, shape: &impl Barrier, x: Vec2) -> HalfPlane {
        let (value, gradient) = shape.value_and_gradient(x);
        HalfPlane {
            normal: gradient,
            bound: -self.gamma * value,
        }
    }
}

/// Whether every fixed barrier `keeps` its value from `from` to `to`.
fn keep_all<B: Barrier>(
    barriers: &[B],
    from: Vec2,
    to: Vec2,
    keeps: impl Fn(f64, f64) -> bool,
) -> bool {
    barriers
        .iter()
        .all(|barrier| keeps(barrier.value(from), barrier.value(to)))
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::dynamics::laws::testing::{ellipse, field, near_first_obstacle, outside_all, point};
    use crate::dynamics::EllipseShape;

    const CBF: Cbf = Cbf { gamma: 1.0 };

    /// `(a·u − b) / (|b| + ‖a‖ (‖u‖ + ‖u_nom‖))`: a constraint's slack
    /// relative to the size of its terms.
    fn relative_slack(h: &HalfPlane, u: Vec2, nominal: Vec2) -> f64 {
        (h.normal.dot(&u) - h.bound)
            / (h.bound.abs() + h.normal.norm() * (u.norm() + nominal.norm()))
    }

    /// A point on the unit circle's x-axis where `R = x² − 1 = r`.
    fn at_depth(r: f64) -> Vec2 {
        Vec2::new((1.0 + r).sqrt(), 0.0)
    }

    /// From the boundary, a step of 0.01 may end at most `(1 − e^{−γh}) B`
    /// inside (about 1e-12): the room the exact flow leaves.
    #[test]
    fn a_step_from_the_boundary_may_end_only_the_margins_room_inside() {
        let circle = [ellipse((0.0, 0.0), (1.0, 1.0), 0.0, 1.0)];
        let h = 0.01;
        let room = (1.0 - (-CBF.gamma * h).exp()) * STEP_MARGIN;
        let keeps = |r: f64| {
            CBF.keeps_barriers(
                &Obstacles::fixed(&circle, &[]),
                at_depth(0.0),
                at_depth(r),
                h,
            )
        };
        assert!(keeps(0.0) && keeps(-0.5 * room));
        assert!(!keeps(-2.0 * room));
    }

    /// Outside, `R` may fall no faster than `e^{−γh}` (plus the room).
    #[test]
    fn a_step_outside_may_not_shrink_the_barrier_faster_than_it_decays() {
        let circle = [ellipse((0.0, 0.0), (1.0, 1.0), 0.0, 1.0)];
        let h = 0.01;
        let decayed = (-CBF.gamma * h).exp();
        let keeps = |r: f64| {
            CBF.keeps_barriers(
                &Obstacles::fixed(&circle, &[]),
                at_depth(1.0),
                at_depth(r),
                h,
            )
        };
        assert!(keeps(decayed + 1e-9));
        assert!(!keeps(decayed - 1e-9));
    }

    #[test]
    fn far_from_the_obstacles_it_is_the_nominal_law() {
        let obstacles = [ellipse((0.0, 0.0), (1.0, 0.5), 0.3, 1.0)];
        let (x, e) = (Vec2::new(5.0, 5.0), Vec2::new(8.0, 3.0));
        let steering = CBF.steer(x, e, 0.5, &Obstacles::fixed(&obstacles, &[]));
        assert_eq!(steering.velocity, 0.5 * (e - x));
        assert_eq!(steering.potential, 0.5 * (x - e).norm_squared());
    }

    /// Heading straight at a circle from the left, at `R = 0.44`: the
    /// filter keeps exactly `∇R · u = −γ R`, so the velocity is the
    /// nominal one shortened, still pointing at the centre.
    #[test]
    fn head_on_it_slows_to_the_barrier_rate() {
        let obstacles = [ellipse((0.0, 0.0), (1.0, 1.0), 0.0, 1.0)];
        let (x, e) = (Vec2::new(-1.2, 0.0), Vec2::new(5.0, 0.0));
        let u = CBF
            .steer(x, e, 1.0, &Obstacles::fixed(&obstacles, &[]))
            .velocity;
        let (r, gradient) = (0.44, Vec2::new(-2.4, 0.0));
        let expected = Vec2::new(-CBF.gamma * r / gradient.x, 0.0);
        assert!((u - expected).norm() < 1e-14, "{u:?} vs {expected:?}");
    }

    /// Inside two overlapping obstacles whose gradients oppose, no velocity
    /// satisfies both; the filter still answers, finite.
    #[test]
    fn inside_contradicting_obstacles_it_is_finite() {
        let obstacles = [
            ellipse((-0.5, 0.0), (1.0, 1.0), 0.0, 1.0),
            ellipse((0.5, 0.0), (1.0, 1.0), 0.0, 1.0),
        ];
        let u = CBF
            .steer(
                Vec2::zeros(),
                Vec2::new(0.0, 5.0),
                1.0,
                &Obstacles::fixed(&obstacles, &[]),
            )
            .velocity;
        assert!(u.x.is_finite() && u.y.is_finite());
        assert!(u.x.abs() < 1e-9, "symmetric, so no sideways push: {u:?}");
    }

    proptest! {
        /// Every constraint holds to 1e-12 relative, and the KKT conditions
        /// hold (see [`assert_feasible_and_optimal`]), anywhere.
        #[test]
        fn the_velocity_is_feasible_and_optimal(
            (obstacles, x) in field(1..16).prop_flat_map(outside_all),
            e in point(7.0),
            gamma in 0.5..4.0f64,
            gain in 0.1..2.0f64,
        ) {
            assert_feasible_and_optimal(Cbf { gamma }, x, e, gain, &obstacles)?;
        }

        /// The same close to an obstacle with the target beyond it, where
        /// one or two constraints are active.
        #[test]
        fn the_velocity_is_feasible_and_optimal_near_a_boundary(
            (obstacles, x, e) in field(1..16).prop_flat_map(|o| near_first_obstacle(o, 1e-6..0.3)),
            gamma in 0.5..4.0f64,
            gain in 0.1..2.0f64,
        ) {
            assert_feasible_and_optimal(Cbf { gamma }, x, e, gain, &obstacles)?;
        }

        /// Outside the obstacles `u = 0` is feasible, so the filtered
        /// velocity is never further from `u_nom` than `‖u_nom‖`.
        #[test]
        fn the_velocity_is_within_the_nominal_speed_of_the_nominal(
            (obstacles, x) in field(1..16).prop_flat_map(outside_all),
            e in point(7.0),
        ) {
            let nominal = e - x;
            let u = CBF.steer(x, e, 1.0, &Obstacles::fixed(&obstacles, &[])).velocity;
            prop_assert!((u - nominal).norm() <= nominal.norm() * (1.0 + 1e-12));
        }
    }

    /// Every constraint holds to 1e-12 relative, and `u − u_nom = Σ λ_l
    /// ∇R_l` over the active constraints with `λ_l ≥ 0` (in two dimensions
    /// one or two of them suffice): the KKT conditions of the QP.
    fn assert_feasible_and_optimal(
        cbf: Cbf,
        x: Vec2,
        e: Vec2,
        gain: f64,
        obstacles: &[EllipseShape],
    ) -> Result<(), TestCaseError> {
        let nominal = gain * (e - x);
        let u = cbf
            .steer(x, e, gain, &Obstacles::fixed(obstacles, &[]))
            .velocity;
        let constraints: Vec<HalfPlane> = obstacles.iter().map(|s| cbf.barrier(s, x)).collect();
        for h in &constraints {
            prop_assert!(relative_slack(h, u, nominal) >= -1e-12);
        }
        let active: Vec<Vec2> = constraints
            .iter()
            .filter(|h| relative_slack(h, u, nominal) <= 1e-10)
            .map(|h| h.normal)
            .collect();
        let residual = u - nominal;
        let tolerance = 1e-9 * (nominal.norm() + u.norm());
        prop_assert!(
            cone_contains(&active, residual, tolerance),
            "u − u_nom = {residual:?} is not a non-negative combination of {active:?}"
        );
        Ok(())
    }

    /// Whether `v` is within `tolerance` of `Σ λ_i g_i` with `λ_i ≥ 0`, for
    /// `v` and generators in the plane: zero, one generator, or a pair.
    fn cone_contains(generators: &[Vec2], v: Vec2, tolerance: f64) -> bool {
        if v.norm() <= tolerance {
            return true;
        }
        let along = |g: &Vec2| {
            let lambda = v.dot(g) / g.norm_squared();
            lambda >= 0.0 && (v - lambda * g).norm() <= tolerance
        };
        let between = |g: &Vec2, h: &Vec2| {
            let det = g.x * h.y - g.y * h.x;
            let (lg, lh) = ((v.x * h.y - v.y * h.x) / det, (g.x * v.y - g.y * v.x) / det);
            det != 0.0 && lg >= 0.0 && lh >= 0.0
        };
        generators.iter().any(along)
            || generators
                .iter()
                .enumerate()
                .any(|(i, g)| generators[..i].iter().any(|h| between(g, h)))
    }
}
