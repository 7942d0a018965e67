//! The navigation laws, one file each, each stating its formula with its
//! citation: [`paper`] (the paper's law, eq. (2)–(5)), [`apf`] (Khatib's
//! potential field, 1986), [`cbf`] (the control-barrier-function safety
//! filter of Ames et al., 2017) and [`navigation`] (the Rimon–Koditschek
//! navigation function, 1992). The three newer ones are pure functions of
//! the geometry at one point (the point, the target centre, the speed gain
//! `k` and the inflated obstacles) returning a [`Steering`] (the CBF filter
//! solves its quadratic program exactly with [`qp`]); the robot
//! applies them in `point_mass.rs`. `docs/laws.md` compares them.
//!
//! Walls enter the newer laws as the paper's do (`super::walls`): at `x` a
//! wall of width `w` is the circle of radius `w` about its curve's nearest
//! point `c(x)`, so with `d = x − c(x)`, `δ = ‖d‖`, its barrier is
//! `R_w = δ²/w² − 1` with `∇R_w = 2d/w²` (the gradient of the squared
//! distance, valid wherever `c(x)` is unique), and its Euclidean distance
//! `ρ_w = δ − w` with normal `n_w = d/δ`. [`Barrier`] gives the CBF filter
//! and the navigation function both kinds of obstacle alike.

pub mod apf;
pub mod cbf;
pub mod navigation;
pub mod paper;
pub mod qp;
#[cfg(test)]
mod testing;

use super::walls::WallShape;
use super::EllipseShape;
use crate::model::Vec2;

/// An obstacle's distance measure `R(x)` (> 0 outside, 0 on the boundary)
/// and its gradient, for the laws built on them: an inflated ellipse's
/// `R_l`, or a wall's `R_w` at its nearest point.
pub trait Barrier {
    /// `R(x)`.
    fn value(&self, x: Vec2) -> f64;
    /// `(R(x), ∇R(x))`, from one nearest-point search for a wall.
    fn value_and_gradient(&self, x: Vec2) -> (f64, Vec2);
}

impl Barrier for EllipseShape {
    #[inline]
    fn value(&self, x: Vec2) -> f64 {
        self.body_value(x)
    }

    #[inline]
    fn value_and_gradient(&self, x: Vec2) -> (f64, Vec2) {
        (self.body_value(x), self.body_gradient(x))
    }
}

impl Barrier for WallShape {
    fn value(&self, x: Vec2) -> f64 {
        self.body_value(x)
    }

    fn value_and_gradient(&self, x: Vec2) -> (f64, Vec2) {
        self.body_value_and_gradient(x)
    }
}

/// What a law other than the paper's gives at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Steering {
    /// The commanded velocity `u` of the point mass.
    pub velocity: Vec2,
    /// The function the run's audit watches fall: APF's potential `U`, the
    /// navigation function `φ`, or the paper's `L = ½‖x − e‖²` for laws that
    /// have none of their own (the CBF filter).
    pub potential: f64,
}

/// The signed angle from the goal direction `goal = e − x` to the command
/// `u`, in `(−π, π]`: the paper's `ε` of (5) for its own law (there
/// `|ε| < π/2`), and the same measure of turning for every other law.
pub fn turning_angle(goal: Vec2, u: Vec2) -> f64 {
    let cross = goal.x * u.y - goal.y * u.x;
    cross.atan2(goal.dot(&u))
}
