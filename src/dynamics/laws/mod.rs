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
//!
//! Moving obstacles (`super::moving`) enter every law as the obstacle they
//! are at the stage's own time `t`: [`Obstacles`] hands a law the fixed
//! slices and the moving field's geometry of that instant, borrowing the
//! former (nothing is allocated per evaluation), and each law sums the
//! moving ones after the fixed ones, so that a field where nothing moves
//! runs the fixed slices' loops alone. Only the CBF filter uses
//! more than the instant's geometry: its barriers vary in time, and it
//! reads `∂R/∂t` too ([`cbf`]'s doc). No law's guarantee covers moving
//! obstacles (docs/laws.md, "moving obstacles").

pub mod apf;
pub mod cbf;
pub mod navigation;
pub mod paper;
pub mod qp;
#[cfg(test)]
mod testing;

use super::moving::{MovingField, TimedBarrier};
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

impl<B: Barrier> Barrier for &B {
    #[inline]
    fn value(&self, x: Vec2) -> f64 {
        (*self).value(x)
    }

    #[inline]
    fn value_and_gradient(&self, x: Vec2) -> (f64, Vec2) {
        (*self).value_and_gradient(x)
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

/// Every obstacle a law avoids, as it is at one instant: the fixed
/// ellipses and walls, and the moving ones at time `t`.
#[derive(Debug, Clone, Copy)]
pub struct Obstacles<'a> {
    pub ellipses: &'a [EllipseShape],
    pub walls: &'a [WallShape],
    /// The moving obstacles and the time, when some obstacle moves.
    pub moving: Option<(&'a MovingField, f64)>,
}

impl<'a> Obstacles<'a> {
    /// Fixed obstacles only.
    pub fn fixed(ellipses: &'a [EllipseShape], walls: &'a [WallShape]) -> Self {
        Obstacles {
            ellipses,
            walls,
            moving: None,
        }
    }

    /// How many obstacles [`barrier`](Self::barrier) numbers.
    pub fn count(&self) -> usize {
        let moving = self.moving.map_or(0, |(field, _)| field.len());
        self.ellipses.len() + self.walls.len() + moving
    }

    /// `R`, `∇R` and `∂R/∂t` of obstacle `i` at `x`, numbered fixed
    /// ellipses, fixed walls, then the moving obstacles (ellipses, walls);
    /// `∂R/∂t = 0` for a fixed one.
    #[inline]
    pub fn barrier(&self, i: usize, x: Vec2) -> TimedBarrier {
        let fixed = |(value, gradient)| TimedBarrier {
            value,
            gradient,
            rate: 0.0,
        };
        if let Some(shape) = self.ellipses.get(i) {
            return fixed(shape.value_and_gradient(x));
        }
        let i = i - self.ellipses.len();
        if let Some(wall) = self.walls.get(i) {
            return fixed(wall.value_and_gradient(x));
        }
        let (field, t) = self.moving.expect("an index below `count`");
        field.barrier(i - self.walls.len(), t, x)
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

impl Steering {
    /// The command where the law is undefined because an obstacle's
    /// geometry is ([`MovingField::undefined_at`]): NaN, which the driver
    /// reports as a numerical error (not finite), as it does the paper's
    /// NaN sum.
    pub const UNDEFINED: Steering = Steering {
        velocity: Vec2::new(f64::NAN, f64::NAN),
        potential: f64::NAN,
    };
}

/// The signed angle from the goal direction `goal = e − x` to the command
/// `u`, in `(−π, π]`: the paper's `ε` of (5) for its own law (there
/// `|ε| < π/2`), and the same measure of turning for every other law.
pub fn turning_angle(goal: Vec2, u: Vec2) -> f64 {
    let cross = goal.x * u.y - goal.y * u.x;
    cross.atan2(goal.dot(&u))
}
