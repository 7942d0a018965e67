//! The exact solution of the CBF filter's quadratic program,
//!
//! ```text
//! min ‖u − u₀‖²  subject to  a_l · u ≥ b_l  for every l,
//! ```
//!
//! the point of a convex polygon (an intersection of half-planes) nearest to
//! `u₀`. It is Seidel's incremental algorithm (R. Seidel, "Small-dimensional
//! linear programming and convex hulls made easy", DCG 6, 1991) for this
//! strictly convex objective: the optimum over the first `i` half-planes is
//! kept; when half-plane `i + 1` cuts it off, the new optimum lies on that
//! half-plane's edge (the objective is strictly convex), which is a
//! one-dimensional problem: the foot of `u₀` on the edge, clamped to the
//! interval the earlier half-planes leave. Each inactive half-plane costs
//! one dot product; the work is `O(n²)` only in the worst case, and exact up
//! to rounding (no iteration, no step size).
//!
//! Degenerate cases:
//!
//! * A half-plane with `a_l = 0` does not depend on `u` (a CBF constraint
//!   at an obstacle's centre, where `∇R_l = 0`): no `u` can change it, so it
//!   is left out.
//! * Parallel edges are compared by their offsets, never divided by.
//! * An empty polygon (possible for the CBF filter only inside obstacles):
//!   the least-violating point, the projection of `u₀` onto the polygon
//!   grown by the smallest margin `m` that makes it non-empty,
//!   `a_l · u ≥ b_l − m ‖a_l‖` (every edge moved out by the same distance),
//!   with `m` found by bisection to 1e-12 relative.

use crate::model::Vec2;

/// The half-plane `normal · u ≥ bound` of velocities `u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfPlane {
    pub normal: Vec2,
    pub bound: f64,
}

/// A point violates a half-plane when `bound − normal · u` exceeds this
/// fraction of the size of the terms involved (see [`HalfPlane::holds`]):
/// above the rounding of the products, far below any geometry.
const FEASIBILITY: f64 = 1e-13;

/// The relative precision of the margin of the least-violating point.
const MARGIN_PRECISION: f64 = 1e-12;

impl HalfPlane {
    /// `bound − normal · u`: positive where `u` is outside.
    fn violation(&self, u: Vec2) -> f64 {
        self.bound - self.normal.dot(&u)
    }

    /// Whether `u` is inside to [`FEASIBILITY`] relative to `|b|` plus
    /// `|a|₁ (|u|₁ + |u₀|₁)`, the size of the numbers rounding acts on
    /// (every point the solver visits is within `|u| + |u₀|` of the origin).
    fn holds(&self, u: Vec2, size: f64) -> bool {
        let scale = self.bound.abs() + self.normal.lp_norm(1) * (u.lp_norm(1) + size);
        // Written so that a NaN violation fails.
        self.violation(u) <= FEASIBILITY * scale
    }

    /// The same half-plane with its edge moved out by `margin`.
    fn grown(self, margin: f64) -> HalfPlane {
        HalfPlane {
            bound: self.bound - margin * self.normal.norm(),
            ..self
        }
    }

    /// A half-plane the solver considers: one that depends on `u`.
    fn constrains(&self) -> bool {
        self.normal != Vec2::zeros()
    }
}

/// The point of `∩_l {u : a_l · u ≥ b_l}` nearest to `target`, for the
/// `count` half-planes `half_plane(0) … half_plane(count − 1)` (a closure,
/// so that callers need not store them: each is asked for again only when
/// an edge is cut); the least-violating point when the intersection is
/// empty (see the module's doc). Finite for finite input.
pub fn nearest_feasible(
    target: Vec2,
    count: usize,
    half_plane: impl Fn(usize) -> HalfPlane,
) -> Vec2 {
    if let Ok(u) = solve(target, count, &half_plane) {
        return u;
    }
    least_violating(target, count, &half_plane)
}

/// Seidel's incremental solve, or `Err` when the polygon is empty.
fn solve(target: Vec2, count: usize, half_plane: &impl Fn(usize) -> HalfPlane) -> Result<Vec2, ()> {
    let size = target.lp_norm(1);
    let mut u = target;
    for i in 0..count {
        let cut = half_plane(i);
        if cut.constrains() && !cut.holds(u, size) {
            u = nearest_on_edge(target, size, cut, (0..i).map(half_plane))?;
        }
    }
    Ok(u)
}

/// The point of the edge `a · u = b` of `cut` nearest to `target` among
/// those inside every `earlier` half-plane, or `Err` when there is none.
fn nearest_on_edge(
    target: Vec2,
    size: f64,
    cut: HalfPlane,
    earlier: impl Iterator<Item = HalfPlane> + Clone,
) -> Result<Vec2, ()> {
    let a = cut.normal;
    // The foot of `target` on the edge, and the edge's direction: the
    // objective along `foot + t·along` is `‖foot − target‖² + t² ‖along‖²`.
    let foot = target + (cut.violation(target) / a.norm_squared()) * a;
    let along = Vec2::new(-a.y, a.x);
    let (mut low, mut high) = (f64::NEG_INFINITY, f64::INFINITY);
    for other in earlier.clone().filter(HalfPlane::constrains) {
        // `other` holds at `foot + t·along` iff `t · slope ≥ excess`.
        let slope = other.normal.dot(&along);
        let excess = other.violation(foot);
        if slope > 0.0 {
            low = low.max(excess / slope);
        } else if slope < 0.0 {
            high = high.min(excess / slope);
        } else if !other.holds(foot, size) {
            return Err(());
        }
    }
    if low <= high {
        return Ok(foot + 0.0f64.max(low).min(high) * along);
    }
    // An interval emptied by rounding alone (edges through one vertex)
    // still has a point that every half-plane accepts.
    let u = foot + (0.5 * (low + high)) * along;
    if earlier
        .filter(HalfPlane::constrains)
        .all(|other| other.holds(u, size))
    {
        Ok(u)
    } else {
        Err(())
    }
}

/// The projection of `target` onto the polygon grown by the least margin
/// that makes it non-empty. At the margin `m = max_l violation_l / ‖a_l‖`
/// `target` itself is inside; bisection lowers `m` while a solve succeeds.
fn least_violating(target: Vec2, count: usize, half_plane: &impl Fn(usize) -> HalfPlane) -> Vec2 {
    let mut high = (0..count)
        .map(half_plane)
        .filter(HalfPlane::constrains)
        .map(|h| h.violation(target) / h.normal.norm())
        .fold(0.0, f64::max);
    let mut low = 0.0;
    let mut best = target;
    while high - low > MARGIN_PRECISION * high {
        let margin = 0.5 * (low + high);
        if margin <= low || margin >= high {
            break;
        }
        match solve(target, count, &|i| half_plane(i).grown(margin)) {
            Ok(u) => (best, high) = (u, margin),
            Err(()) => low = margin,
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::dynamics::laws::testing::point;

    fn plane(nx: f64, ny: f64, bound: f64) -> HalfPlane {
        HalfPlane {
            normal: Vec2::new(nx, ny),
            bound,
        }
    }

    fn project(target: Vec2, planes: &[HalfPlane]) -> Vec2 {
        nearest_feasible(target, planes.len(), |i| planes[i])
    }

    /// The violation of `h` at `u` relative to the size of its terms.
    fn relative_violation(h: &HalfPlane, u: Vec2, target: Vec2) -> f64 {
        h.violation(u) / (h.bound.abs() + h.normal.norm() * (u.norm() + target.norm()))
    }

    /// The brute force the solver is checked against: the optimum of a
    /// strictly convex 2-D QP is the target, the foot on one edge or a
    /// vertex of two, so it is the nearest feasible one of those.
    fn brute_force(target: Vec2, planes: &[HalfPlane]) -> Option<Vec2> {
        let mut candidates = vec![target];
        for (i, p) in planes.iter().enumerate() {
            let n2 = p.normal.norm_squared();
            candidates.push(target + (p.violation(target) / n2) * p.normal);
            for q in &planes[..i] {
                let det = p.normal.x * q.normal.y - p.normal.y * q.normal.x;
                if det.abs() > 1e-9 * n2.sqrt() * q.normal.norm() {
                    candidates.push(Vec2::new(
                        (p.bound * q.normal.y - q.bound * p.normal.y) / det,
                        (p.normal.x * q.bound - q.normal.x * p.bound) / det,
                    ));
                }
            }
        }
        candidates
            .into_iter()
            .filter(|u| {
                planes
                    .iter()
                    .all(|p| relative_violation(p, *u, target) <= 1e-9)
            })
            .min_by(|u, v| (u - target).norm().total_cmp(&(v - target).norm()))
    }

    #[test]
    fn a_feasible_target_is_its_own_projection() {
        let planes = [plane(1.0, 0.0, -1.0), plane(0.0, 1.0, -2.0)];
        assert_eq!(project(Vec2::new(3.0, 4.0), &planes), Vec2::new(3.0, 4.0));
    }

    #[test]
    fn one_cut_projects_onto_its_edge() {
        let planes = [plane(1.0, 1.0, 2.0)];
        let u = project(Vec2::zeros(), &planes);
        assert!((u - Vec2::new(1.0, 1.0)).norm() < 1e-15);
    }

    #[test]
    fn two_cuts_meet_at_their_vertex() {
        let planes = [plane(1.0, 0.0, 1.0), plane(0.0, 1.0, 2.0)];
        let u = project(Vec2::new(-5.0, -5.0), &planes);
        assert!((u - Vec2::new(1.0, 2.0)).norm() < 1e-15);
    }

    /// The half-plane processed second makes the first one's edge optimum
    /// infeasible: the answer moves to their vertex.
    #[test]
    fn a_later_cut_moves_the_optimum_along_an_earlier_edge() {
        let planes = [plane(0.0, 1.0, 1.0), plane(-1.0, -1.0, -0.5)];
        let u = project(Vec2::new(0.0, 0.0), &planes);
        assert!((u - Vec2::new(-0.5, 1.0)).norm() < 1e-15, "{u:?}");
    }

    #[test]
    fn a_half_plane_without_a_normal_is_left_out() {
        let planes = [plane(0.0, 0.0, 1.0), plane(1.0, 0.0, 1.0)];
        assert_eq!(project(Vec2::zeros(), &planes), Vec2::new(1.0, 0.0));
    }

    #[test]
    fn parallel_duplicates_do_not_confuse_the_edge_interval() {
        let planes = [
            plane(1.0, 2.0, 3.0),
            plane(1.0, 2.0, 3.0),
            plane(2.0, 4.0, 6.0),
        ];
        let u = project(Vec2::zeros(), &planes);
        assert!((u - Vec2::new(0.6, 1.2)).norm() < 1e-15, "{u:?}");
    }

    /// `u_x ≥ 1` and `u_x ≤ −1`: every edge moved out by 1 meets at
    /// `u_x = 0`, and `u_y` stays the target's.
    #[test]
    fn opposite_cuts_give_the_least_violating_point() {
        let planes = [plane(1.0, 0.0, 1.0), plane(-1.0, 0.0, 1.0)];
        let u = project(Vec2::new(3.0, 7.0), &planes);
        assert!(u.x.abs() < 1e-11 && (u.y - 7.0).abs() < 1e-15, "{u:?}");
    }

    /// Three cuts around a hole: the least-violating point is the centre of
    /// the triangle's inscribed circle (all three moved out equally), here
    /// the origin of a symmetric triangle.
    #[test]
    fn a_triangle_of_cuts_meets_at_its_incentre() {
        let planes: Vec<HalfPlane> = (0..3)
            .map(|k| {
                let angle = k as f64 * std::f64::consts::TAU / 3.0;
                plane(angle.cos(), angle.sin(), 1.0)
            })
            .collect();
        let u = project(Vec2::new(0.1, 0.2), &planes);
        assert!(u.norm() < 1e-10, "{u:?}");
    }

    fn half_plane() -> impl Strategy<Value = HalfPlane> {
        (point(3.0), -3.0..3.0f64).prop_map(|(normal, bound)| HalfPlane { normal, bound })
    }

    proptest! {
        /// Against the brute force, wherever the polygon is non-empty.
        #[test]
        fn the_projection_is_the_nearest_feasible_candidate(
            target in point(5.0),
            planes in proptest::collection::vec(half_plane(), 1..8),
        ) {
            let expected = brute_force(target, &planes);
            prop_assume!(expected.is_some());
            let expected = expected.unwrap();
            let u = project(target, &planes);
            let scale = 1.0 + target.norm();
            prop_assert!((u - expected).norm() <= 1e-8 * scale, "{u:?} vs {expected:?}");
        }

        /// Empty or not, the answer is finite and moves every edge out by no
        /// more than the least margin a point of the plane needs.
        #[test]
        fn the_answer_is_finite_and_violates_no_more_than_the_target(
            target in point(5.0),
            planes in proptest::collection::vec(half_plane(), 1..12),
        ) {
            let u = project(target, &planes);
            prop_assert!(u.x.is_finite() && u.y.is_finite());
            let worst = |v: Vec2| planes
                .iter()
                .filter(|p| p.constrains())
                .map(|p| p.violation(v) / p.normal.norm())
                .fold(0.0, f64::max);
            prop_assert!(worst(u) <= worst(target) * (1.0 + 1e-9) + 1e-12);
        }
    }
}
