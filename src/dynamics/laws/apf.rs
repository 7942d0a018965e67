//! Khatib's artificial potential field for the point mass (O. Khatib,
//! "Real-time obstacle avoidance for manipulators and mobile robots",
//! IJRR 5(1), 1986, eq. (4)–(5) and (12)): the robot descends
//!
//! ```text
//! U = ½ k ‖x − e‖² + Σ_{l: ρ_l < ρ0_l} ½ η (1/ρ_l − 1/ρ0_l)²
//! u = −∇U = k (e − x) + η Σ_{l: ρ_l < ρ0_l} (1/ρ_l − 1/ρ0_l) (1/ρ_l²) n_l
//! ```
//!
//! with `k` the paper's speed gain (so the attraction is the paper's law
//! with `S = 0`), `ρ_l` the Euclidean distance from `x` to the inflated
//! ellipse `l`, `c_l` the boundary point nearest to `x`, `n_l = ∇ρ_l =
//! (x − c_l)/ρ_l` the outward normal there, and `ρ0_l` the distance of
//! influence (the law's `rho0`, or the obstacle's `d_max`). A wall's
//! `ρ_w = δ − w` and `n_w = d/δ` are its distance and normal at its
//! curve's nearest point (`super`'s doc); the sum runs over both kinds.
//!
//! Known failure: `U` has local minima wherever the repulsions balance the
//! attraction (behind an obstacle, between two); the robot stops there.

use std::borrow::Borrow;

use super::Steering;
use crate::dynamics::walls::WallShape;
use crate::dynamics::EllipseShape;
use crate::model::Vec2;

/// `law apf { eta = …  rho0 = … }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Apf {
    /// The repulsion gain `η` (> 0).
    pub eta: f64,
    /// The distance of influence `ρ0` of every obstacle; each obstacle's own
    /// `d_max` when absent.
    pub rho0: Option<f64>,
}

/// The distance below which `ρ_l` is taken as this instead: a point that
/// rounding puts on the boundary (`ρ_l = 0` though `R_l > 0`) is repelled
/// hard but finitely, where `1/ρ_l³` would be infinite and `n_l` undefined.
const TOUCHING: f64 = 1e-50;

impl Apf {
    /// `ρ0_l`, the distance within which obstacle `l` repels.
    pub fn influence(&self, shape: &EllipseShape) -> f64 {
        self.rho0.unwrap_or(shape.d_max)
    }

    /// `u = −∇U` and `U` at `x`, for the target centre `e` and the speed
    /// gain `k = gain`. `candidates` must hold every ellipse with
    /// `ρ_l < ρ0_l` (it may hold more: the others add nothing), and `x` must
    /// be outside all of them and every wall (`R > 0`), where `U` is
    /// defined; the walls follow the ellipses in the sum. Among moving
    /// obstacles these are the shapes of the stage's instant, and `U` that
    /// instant's potential, which the robot need not descend.
    pub fn steer(
        &self,
        x: Vec2,
        e: Vec2,
        gain: f64,
        candidates: impl IntoIterator<Item = impl Borrow<EllipseShape>>,
        walls: impl IntoIterator<Item = impl Borrow<WallShape>>,
    ) -> Steering {
        let mut steering = Steering {
            velocity: gain * (e - x),
            potential: 0.5 * gain * (x - e).norm_squared(),
        };
        self.add_repulsions(&mut steering, x, candidates, walls);
        steering
    }

    /// Adds to `steering` at `x` the repulsions of `candidates` and `walls`
    /// (as [`steer`](Self::steer) takes them): the moving obstacles at an
    /// instant, after the fixed ones.
    #[inline(always)]
    pub fn add_repulsions(
        &self,
        steering: &mut Steering,
        x: Vec2,
        candidates: impl IntoIterator<Item = impl Borrow<EllipseShape>>,
        walls: impl IntoIterator<Item = impl Borrow<WallShape>>,
    ) {
        for shape in candidates {
            let shape = shape.borrow();
            let rho0 = self.influence(shape);
            if beyond_influence(shape, x, rho0) {
                continue;
            }
            let nearest = shape.nearest(x);
            if nearest.distance < rho0 {
                let normal = outward_normal(shape, x, nearest.point, nearest.distance);
                self.repel(steering, nearest.distance, rho0, normal);
            }
        }
        for wall in walls {
            let wall = wall.borrow();
            let rho0 = self.rho0.unwrap_or(wall.d_max);
            if !wall.within(x, wall.width + rho0) {
                continue;
            }
            let (distance, normal) = wall.distance_and_normal(x);
            if distance < rho0 {
                self.repel(steering, distance, rho0, normal);
            }
        }
    }

    /// Adds one obstacle's `η (1/ρ − 1/ρ0) (1/ρ²) n` to `u` and
    /// `½ η (1/ρ − 1/ρ0)²` to `U`, for `ρ = distance < ρ0`.
    fn repel(&self, steering: &mut Steering, distance: f64, rho0: f64, normal: Vec2) {
        let rho = distance.max(TOUCHING);
        let excess = 1.0 / rho - 1.0 / rho0;
        steering.velocity += (self.eta * excess / (rho * rho)) * normal;
        steering.potential += 0.5 * self.eta * excess * excess;
    }
}

/// Whether `ρ_l ≥ ρ0` is certain without the nearest point (an iterative
/// solve): the ellipse lies in the disk of radius `max(a, b)` about its
/// centre, so `ρ_l ≥ ‖x − o_l‖ − max(a, b)`.
fn beyond_influence(shape: &EllipseShape, x: Vec2, rho0: f64) -> bool {
    let reach = shape.semi_axes.x.max(shape.semi_axes.y) + rho0;
    (x - shape.center).norm_squared() >= reach * reach
}

/// `n_l = (x − c_l)/ρ_l`, or, where rounding left no offset to normalise,
/// the direction of `∇R_l` (the same normal, from the implicit form).
fn outward_normal(shape: &EllipseShape, x: Vec2, nearest: Vec2, distance: f64) -> Vec2 {
    if distance > 0.0 {
        return (x - nearest) / distance;
    }
    let gradient = shape.body_gradient(x);
    let length = gradient.norm();
    if length > 0.0 {
        gradient / length
    } else {
        Vec2::zeros()
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::dynamics::laws::testing::{
        central_gradient, ellipse, field, near_first_obstacle, obstacle, outside_all, point,
    };

    const NO_WALLS: &[WallShape] = &[];

    fn apf(eta: f64, rho0: Option<f64>) -> Apf {
        Apf { eta, rho0 }
    }

    #[test]
    fn far_from_every_obstacle_it_is_the_nominal_law() {
        let obstacles = [ellipse((0.0, 0.0), (1.0, 0.5), 0.3, 1.0)];
        let (x, e) = (Vec2::new(5.0, 5.0), Vec2::new(8.0, 3.0));
        let steering = apf(1.0, None).steer(x, e, 0.5, obstacles, NO_WALLS);
        assert_eq!(steering.velocity, 0.5 * (e - x));
        assert_eq!(steering.potential, 0.5 * 0.5 * (x - e).norm_squared());
    }

    /// On the major axis of an axis-aligned ellipse the nearest point is the
    /// vertex, so the repulsion is along the axis with Khatib's magnitude.
    #[test]
    fn the_repulsion_has_khatibs_magnitude_along_the_normal() {
        let obstacles = [ellipse((0.0, 0.0), (2.0, 1.0), 0.0, 1.0)];
        let x = Vec2::new(2.5, 0.0);
        let steering = apf(2.0, Some(1.5)).steer(x, x, 1.0, obstacles, NO_WALLS);
        let (rho, rho0) = (0.5, 1.5);
        let push = 2.0 * (1.0 / rho - 1.0 / rho0) / (rho * rho);
        assert!((steering.velocity - Vec2::new(push, 0.0)).norm() < 1e-12 * push);
        let energy = 0.5 * 2.0 * (1.0 / rho - 1.0 / rho0).powi(2);
        assert!((steering.potential - energy).abs() < 1e-12 * energy);
    }

    #[test]
    fn rho0_defaults_to_each_obstacles_d_max() {
        let shape = ellipse((0.0, 0.0), (1.0, 1.0), 0.0, 0.75);
        assert_eq!(apf(1.0, None).influence(&shape), 0.75);
        assert_eq!(apf(1.0, Some(2.0)).influence(&shape), 2.0);
    }

    /// The repulsion fades to nothing at the edge of the zone of influence,
    /// so `U` is continuous there.
    #[test]
    fn the_repulsion_vanishes_at_rho0() {
        let obstacles = [ellipse((0.0, 0.0), (1.0, 1.0), 0.0, 1.0)];
        let e = Vec2::new(10.0, 0.0);
        let law = apf(1.0, None);
        for x in [Vec2::new(2.0 - 1e-9, 0.0), Vec2::new(2.0 + 1e-9, 0.0)] {
            let steering = law.steer(x, e, 1.0, obstacles, NO_WALLS);
            assert!((steering.potential - 0.5 * (x - e).norm_squared()).abs() < 1e-15);
            assert!((steering.velocity - (e - x)).norm() < 1e-8);
        }
    }

    #[test]
    fn a_point_rounding_puts_on_the_boundary_gets_a_finite_push() {
        let shape = ellipse((0.0, 0.0), (1.0, 1.0), 0.0, 1.0);
        let x = Vec2::new(1.0, 0.0);
        let steering = apf(1.0, None).steer(x, Vec2::new(5.0, 0.0), 1.0, [&shape], NO_WALLS);
        assert!(steering.velocity.iter().all(|c| c.is_finite()));
        assert!(steering.velocity.x > 0.0);
    }

    /// `u = −∇U` against central differences of `U`, off the edges of the
    /// zones of influence (where `∇U` is continuous but its second
    /// derivative jumps) and not too close to an obstacle (where `U`'s third
    /// derivative, `∝ 1/ρ⁵`, swamps the differences).
    fn assert_minus_gradient(
        law: Apf,
        x: Vec2,
        e: Vec2,
        gain: f64,
        obstacles: &[EllipseShape],
    ) -> Result<(), TestCaseError> {
        let h = 1e-6;
        let distances: Vec<f64> = obstacles.iter().map(|s| s.nearest(x).distance).collect();
        prop_assume!(distances.iter().all(|&d| d > 0.02));
        prop_assume!(obstacles
            .iter()
            .zip(&distances)
            .all(|(s, d)| (d - law.influence(s)).abs() > 1e-4));
        let potential = |p: Vec2| law.steer(p, e, gain, obstacles, NO_WALLS).potential;
        let velocity = law.steer(x, e, gain, obstacles, NO_WALLS).velocity;
        let descent = -central_gradient(potential, x, h);
        prop_assert!(
            (velocity - descent).norm() <= 1e-5 * (1.0 + velocity.norm()),
            "u = {velocity:?}, −∇U ≈ {descent:?}"
        );
        Ok(())
    }

    proptest! {
        /// The shortcut that skips the nearest-point solve is never wrong.
        #[test]
        fn an_obstacle_skipped_as_beyond_influence_is_beyond_it(
            shape in obstacle(),
            x in point(9.0),
            rho0 in 0.05..3.0f64,
        ) {
            if beyond_influence(&shape, x, rho0) {
                prop_assert!(shape.nearest(x).distance >= rho0);
            }
        }

        #[test]
        fn velocity_is_minus_the_gradient_of_the_potential(
            (obstacles, x) in field(1..8).prop_flat_map(outside_all),
            e in point(7.0),
            eta in 0.25..4.0f64,
            rho0 in proptest::option::of(0.5..2.0f64),
            gain in 0.1..2.0f64,
        ) {
            assert_minus_gradient(apf(eta, rho0), x, e, gain, &obstacles)?;
        }

        #[test]
        fn velocity_is_minus_the_gradient_of_the_potential_near_a_boundary(
            (obstacles, x, e) in field(1..8).prop_flat_map(|o| near_first_obstacle(o, 0.1..0.5)),
            eta in 0.25..4.0f64,
            rho0 in proptest::option::of(0.5..2.0f64),
            gain in 0.1..2.0f64,
        ) {
            assert_minus_gradient(apf(eta, rho0), x, e, gain, &obstacles)?;
        }
    }
}
