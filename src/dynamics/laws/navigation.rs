//! The Rimon–Koditschek navigation function for the point mass (E. Rimon,
//! D. E. Koditschek, "Exact robot navigation using artificial potential
//! functions", IEEE TRA 8(5), 1992, eq. (3) and Section III), with the
//! inflated ellipses as obstacles and the disk around the workspace
//! rectangle as the world:
//!
//! ```text
//! γ   = ‖x − e‖²                                  (the target's attraction)
//! β_0 = r_0² − ‖x − q_0‖²                         (> 0 inside the world disk)
//! β   = β_0 Π_l R_l                               (> 0 in the free space)
//! φ   = γ / (γ^κ + β)^{1/κ}                       (0 at e, 1 on every boundary)
//! ```
//!
//! `−∇φ = (γ^κ + β)^{−1/κ−1} β · w` with
//!
//! ```text
//! w = −∇γ + (γ/κ) (∇β_0/β_0 + Σ_l ∇R_l/R_l)
//! ```
//!
//! so the robot follows `w`, which the product `β` cannot underflow, at the
//! paper's speed profile: `u = k ‖x − e‖ w/‖w‖` (`u = 0` at a critical
//! point, `w = 0`). `φ` itself is only the audited potential, computed in
//! logarithms for the same reason.
//!
//! Walls are obstacles like the ellipses, with `R_w = δ²/w² − 1` and
//! `∇R_w = 2d/w²` at the curve's nearest point (`super`'s doc), summed
//! after them. `R_w` is continuous, but `∇R_w` jumps across the medial axis
//! of a concave wall, so `φ` there is not smooth, let alone a navigation
//! function: the robot can stall at such a ridge as at any critical point.
//!
//! Known failures: `φ` is a navigation function (a single minimum, at `e`)
//! only for `κ` above a bound that grows as the obstacles crowd, and only in
//! sphere worlds (disk obstacles); ellipses are not disks, so with them, or
//! with `κ` too small, `φ` can have local minima the robot stalls at (see
//! also O. Arslan, D. E. Koditschek, IJRR 38(2–3), 2019).

use super::{Barrier, Obstacles, Steering};
use crate::model::Vec2;

/// `law navigation { kappa = … }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Navigation {
    /// The exponent `κ` (> 0): larger makes `φ` a navigation function in
    /// more crowded worlds, and its slopes steeper near the boundaries.
    pub kappa: f64,
}

/// The world disk `‖x − q_0‖ < r_0` that `β_0` keeps the robot in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Workspace {
    /// `q_0`.
    pub center: Vec2,
    /// `r_0`.
    pub radius: f64,
}

/// Where `φ` is not defined: an outcome of the run, not a value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum Undefined {
    /// The point is inside obstacle `l` (`R_l ≤ 0`; the first such `l`).
    #[error("the robot is inside obstacle {0} (β_l ≤ 0)")]
    InsideObstacle(usize),
    /// The point is inside wall `w` (`R_w ≤ 0`; the first such `w`).
    #[error("the robot is inside wall {0} (R_w ≤ 0)")]
    InsideWall(usize),
    /// The point is outside the world disk (`β_0 ≤ 0`).
    #[error("the robot left the navigation function's world disk (β_0 ≤ 0)")]
    OutsideWorkspace,
}

impl Workspace {
    /// The disk through the corners of the rectangle `[min, max]`: its
    /// centre, and half its diagonal as the radius.
    pub fn from_rectangle(min: Vec2, max: Vec2) -> Self {
        Workspace {
            center: 0.5 * (min + max),
            radius: 0.5 * (max - min).norm(),
        }
    }

    /// `β_0 = r_0² − ‖x − q_0‖²`.
    pub fn value(&self, x: Vec2) -> f64 {
        self.radius * self.radius - (x - self.center).norm_squared()
    }

    /// `∇β_0 = −2 (x − q_0)`.
    pub fn gradient(&self, x: Vec2) -> Vec2 {
        -2.0 * (x - self.center)
    }
}

impl Navigation {
    /// `u` and `φ` at `x` for the target centre `e`, the speed gain
    /// `k = gain`, the world disk and every obstacle of the field at its
    /// instant, or why `φ` is undefined at `x`: inside an ellipse, then a
    /// wall (found in the same pass over them, the first in the order
    /// fixed ellipses, moving ellipses, then fixed and moving walls, each
    /// list indexed from 0 across its fixed and moving part, before the disk is
    /// judged) or outside the world disk. Among moving obstacles `φ` is
    /// that of the instant's geometry, which the robot need not descend.
    pub fn steer(
        &self,
        x: Vec2,
        e: Vec2,
        gain: f64,
        world: &Workspace,
        obstacles: &Obstacles,
    ) -> Result<Steering, Undefined> {
        let beta0 = world.value(x);
        let gamma = (x - e).norm_squared();
        let mut barriers = LogBarrier {
            gradient: world.gradient(x) / beta0,
            log: beta0.ln(),
        };
        let (ellipses, walls, moving) = (obstacles.ellipses, obstacles.walls, obstacles.moving);
        barriers
            .add(ellipses, x)
            .map_err(Undefined::InsideObstacle)?;
        if let Some((field, t)) = moving {
            let inside = |k| Undefined::InsideObstacle(ellipses.len() + k);
            barriers.add(field.ellipses_at(t), x).map_err(inside)?;
        }
        barriers.add(walls, x).map_err(Undefined::InsideWall)?;
        if let Some((field, t)) = moving {
            let inside = |k| Undefined::InsideWall(walls.len() + k);
            barriers.add(field.walls_at(t), x).map_err(inside)?;
        }
        if beta0 <= 0.0 || beta0.is_nan() {
            return Err(Undefined::OutsideWorkspace);
        }
        let w = -2.0 * (x - e) + (gamma / self.kappa) * barriers.gradient;
        let velocity = direction(w).map_or(Vec2::zeros(), |d| (gain * gamma.sqrt()) * d);
        Ok(Steering {
            velocity,
            potential: self.log_potential(gamma, barriers.log).exp(),
        })
    }

    /// `ln φ = ln γ − (1/κ) ln(γ^κ + β) = −(1/κ) ln(1 + β/γ^κ)`, as
    /// `−softplus(ln β − κ ln γ)/κ`: never positive (so `φ ≤ 1` however
    /// close to 1), `−∞` at `e`, and no `γ^κ` or `β` that could overflow
    /// or underflow.
    fn log_potential(&self, gamma: f64, log_beta: f64) -> f64 {
        -softplus(log_beta - self.kappa * gamma.ln()) / self.kappa
    }
}

/// `∇ ln β = ∇β_0/β_0 + Σ ∇R/R` and `ln β = ln β_0 + Σ ln R`, summed
/// obstacle by obstacle.
struct LogBarrier {
    gradient: Vec2,
    log: f64,
}

impl LogBarrier {
    /// Adds every barrier of `barriers`, in order, or gives the index of
    /// the first one `x` is inside (`R ≤ 0`).
    fn add<B: Barrier>(
        &mut self,
        barriers: impl IntoIterator<Item = B>,
        x: Vec2,
    ) -> Result<(), usize> {
        for (index, barrier) in barriers.into_iter().enumerate() {
            let (body, gradient) = barrier.value_and_gradient(x);
            if body <= 0.0 {
                return Err(index);
            }
            self.gradient += gradient / body;
            self.log += body.ln();
        }
        Ok(())
    }
}

/// `ln(1 + e^z)`, exact to rounding for every `z` (`+∞` at `+∞`).
fn softplus(z: f64) -> f64 {
    z.max(0.0) + (-z.abs()).exp().ln_1p()
}

/// `w/‖w‖`, with `‖w‖` taken after scaling by the larger component so that
/// it neither overflows nor underflows; `None` where `w = 0`.
fn direction(w: Vec2) -> Option<Vec2> {
    let largest = w.x.abs().max(w.y.abs());
    if !(largest > 0.0 && largest.is_finite()) {
        return None;
    }
    let scaled = w / largest;
    Some(scaled / scaled.norm())
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::dynamics::laws::testing::{central_gradient, ellipse, field, outside_all, point};
    use crate::dynamics::EllipseShape;

    const WORLD: Workspace = Workspace {
        center: Vec2::new(0.0, 0.0),
        radius: 10.0,
    };

    #[test]
    fn the_world_disk_passes_through_the_rectangles_corners() {
        let world = Workspace::from_rectangle(Vec2::new(-1.0, 2.0), Vec2::new(5.0, 10.0));
        assert_eq!(world.center, Vec2::new(2.0, 6.0));
        assert_eq!(world.radius, 5.0);
        assert_eq!(world.value(Vec2::new(5.0, 10.0)), 0.0);
    }

    #[test]
    fn outside_the_world_disk_is_an_error() {
        let law = Navigation { kappa: 4.0 };
        let steer = |x| law.steer(x, Vec2::zeros(), 1.0, &WORLD, &Obstacles::fixed(&[], &[]));
        assert_eq!(
            steer(Vec2::new(10.0, 0.0)),
            Err(Undefined::OutsideWorkspace)
        );
        assert_eq!(steer(Vec2::new(8.0, 8.0)), Err(Undefined::OutsideWorkspace));
        assert!(steer(Vec2::new(9.0, 0.0)).is_ok());
    }

    #[test]
    fn the_potential_vanishes_at_the_target_only() {
        let obstacles = [ellipse((3.0, 1.0), (1.0, 0.5), 0.4, 1.0)];
        let law = Navigation { kappa: 4.0 };
        let e = Vec2::new(-2.0, 1.0);
        let at = |x| {
            law.steer(x, e, 1.0, &WORLD, &Obstacles::fixed(&obstacles, &[]))
                .unwrap()
        };
        let target = at(e);
        assert_eq!(target.potential, 0.0);
        assert_eq!(target.velocity, Vec2::zeros());
        assert!(at(e + Vec2::new(1e-3, 0.0)).potential > 0.0);
    }

    /// Without obstacles, at the world's centre, the gradient of `β_0`
    /// vanishes: `w = −∇γ` and the robot heads straight for `e` at `k ‖x − e‖`.
    #[test]
    fn with_nothing_in_the_way_it_heads_for_the_target_at_the_papers_speed() {
        let law = Navigation { kappa: 4.0 };
        let e = Vec2::new(3.0, 4.0);
        let steering = law
            .steer(Vec2::zeros(), e, 0.5, &WORLD, &Obstacles::fixed(&[], &[]))
            .unwrap();
        assert!((steering.velocity - 0.5 * e).norm() < 1e-15);
    }

    /// Behind a disk, on the axis through it and the target, the disk's
    /// push and the target's pull balance somewhere: a saddle of `φ`
    /// (every navigation function has one per obstacle), where the robot
    /// coming along the axis stops. The velocity flips there.
    #[test]
    fn behind_a_disk_on_the_axis_there_is_a_critical_point() {
        let law = Navigation { kappa: 4.0 };
        let disk = [ellipse((0.0, 0.0), (1.0, 1.0), 0.0, 1.0)];
        let e = Vec2::new(5.0, 0.0);
        let u = |s: f64| {
            law.steer(
                Vec2::new(-s, 0.0),
                e,
                1.0,
                &WORLD,
                &Obstacles::fixed(&disk, &[]),
            )
            .unwrap()
            .velocity
        };
        assert!(u(1.0001).x < 0.0, "pushed back near the disk");
        assert!(u(5.0).x > 0.0, "pulled on far behind it");
        assert_eq!(u(2.0).y, 0.0);
        assert_eq!(direction(Vec2::zeros()), None);
    }

    /// Thirty obstacles packed close, most a hair from the point: `β` is
    /// far below the smallest double, yet everything stays finite.
    #[test]
    fn thirty_crowded_obstacles_give_no_nan() {
        let obstacles: Vec<EllipseShape> = (0..30)
            .map(|k| {
                let angle = k as f64 * std::f64::consts::TAU / 30.0;
                let center = 1.0001 * Vec2::new(angle.cos(), angle.sin());
                ellipse((center.x, center.y), (1e-3, 1e-3), angle, 0.5)
            })
            .collect();
        for kappa in [2.0, 4.0, 16.0] {
            let law = Navigation { kappa };
            for x in [
                Vec2::new(0.99, 0.0),
                Vec2::new(0.5, 0.3),
                Vec2::new(-0.99, 0.01),
            ] {
                let steering = law
                    .steer(
                        x,
                        Vec2::new(5.0, 5.0),
                        1.0,
                        &WORLD,
                        &Obstacles::fixed(&obstacles, &[]),
                    )
                    .unwrap();
                assert_finite(steering);
                assert!((0.0..=1.0).contains(&steering.potential));
            }
        }
    }

    fn assert_finite(steering: Steering) {
        let Steering {
            velocity,
            potential,
        } = steering;
        assert!(velocity.x.is_finite() && velocity.y.is_finite() && potential.is_finite());
    }

    proptest! {
        /// `u ∥ −∇φ` by central differences of `φ`, where those are well
        /// conditioned (φ neither flat at 1 nor near a boundary), with
        /// `‖u‖ = k ‖x − e‖`.
        #[test]
        fn velocity_follows_minus_the_gradient_of_phi(
            (obstacles, x) in field(1..6).prop_flat_map(outside_all),
            e in point(7.0),
            kappa in 2.0..8.0f64,
            gain in 0.1..2.0f64,
        ) {
            let law = Navigation { kappa };
            prop_assume!(obstacles.iter().all(|s| s.body_value(e) > 0.0));
            prop_assume!(obstacles.iter().all(|s| s.body_value(x) > 0.05));
            let steering = law.steer(x, e, gain, &WORLD, &Obstacles::fixed(&obstacles, &[])).unwrap();
            prop_assume!(steering.potential < 0.999 && (x - e).norm() > 0.1);
            let phi = |p| law.steer(p, e, gain, &WORLD, &Obstacles::fixed(&obstacles, &[])).unwrap().potential;
            let descent = -central_gradient(phi, x, 1e-6);
            prop_assume!(descent.norm() > 1e-4);
            let u = steering.velocity;
            prop_assert!((u.norm() - gain * (x - e).norm()).abs() <= 1e-12 * u.norm());
            let cosine = u.dot(&descent) / (u.norm() * descent.norm());
            prop_assert!(cosine > 1.0 - 1e-6, "u = {u:?}, −∇φ ≈ {descent:?}");
        }

        /// `0 ≤ φ ≤ 1` everywhere in the free space, and `φ < 1` wherever
        /// `β/γ^κ` is large enough for the difference to show in a double.
        #[test]
        fn phi_is_between_zero_and_one(
            (obstacles, x) in field(1..16).prop_flat_map(outside_all),
            e in point(7.0),
            kappa in 1.0..16.0f64,
        ) {
            let law = Navigation { kappa };
            let phi = law.steer(x, e, 1.0, &WORLD, &Obstacles::fixed(&obstacles, &[])).unwrap().potential;
            prop_assert!((0.0..=1.0).contains(&phi));
            let beta = WORLD.value(x) * obstacles.iter().map(|s| s.body_value(x)).product::<f64>();
            if beta / (x - e).norm_squared().powf(kappa) > 1e-12 {
                prop_assert!(phi < 1.0);
            }
        }
    }
}
