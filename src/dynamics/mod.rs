//! The paper's control laws as vector fields: one file per robot kind.
//!
//! [`law`] holds the control law, written to read like the paper, and
//! [`field`] the obstacle field it sums over (storage, SIMD, spatial index). Each robot is a [`System`]: a state, the map from state to the
//! Cartesian point the law steers, and the vector field. The integrators in
//! [`crate::solver`] only ever see this trait, so a new robot kind (a
//! unicycle, say) is one new file implementing it.

pub mod field;
pub mod fleet;
pub mod grid;
pub mod laws;
pub mod moving;
mod point_mass;
mod rp_arm;
pub mod shape;
pub mod walls;

use std::fmt::Debug;
use std::ops::{Add, Mul, Sub};

use nalgebra::SVector;
use serde::Serialize;

use crate::model::Vec2;
pub use field::{ObstacleField, Probe, ZoneKey};
pub use fleet::{FleetState, FleetSystem, RobotSteering};
pub use point_mass::{ChosenLaw, PointMassSystem};
pub use rp_arm::RpArmSystem;
pub use shape::{distance_to_ellipse, EllipseShape, Nearest, QuadraticForm};

/// A state vector an integrator can combine linearly.
pub trait State:
    Copy + Debug + Add<Output = Self> + Sub<Output = Self> + Mul<f64, Output = Self>
{
    /// The components, for error norms and finiteness checks.
    fn components(&self) -> &[f64];

    /// Whether no component is infinite or NaN. `c − c` is `+0` for every
    /// finite `c` and NaN otherwise, and a sum of zeros is zero, so one
    /// subtraction per component and one comparison answer it: the drivers
    /// ask at every step, and the classification per component costs
    /// several times more.
    #[inline(always)]
    #[allow(clippy::eq_op)] // `c − c` is the test, not a slip.
    fn is_finite(&self) -> bool {
        self.components().iter().map(|c| c - c).sum::<f64>() == 0.0
    }
}

impl<const N: usize> State for SVector<f64, N> {
    fn components(&self) -> &[f64] {
        self.as_slice()
    }
}

/// Which obstacle an event or an outcome is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ObstacleId {
    /// The scenario's `l`-th ellipse (0-based, source order).
    Ellipse(usize),
    /// The scenario's `w`-th wall (0-based among walls, source order).
    Wall(usize),
    /// Robot `j` of a fleet (0-based, source order), as another robot sees
    /// it: a moving circle of radius `r_i + r_j`.
    Robot(usize),
    /// The RP arm's first link, the artificial obstacle `r ≤ 0` of Section VIII-B.
    Link,
    /// The RP arm's `max_extension`, an artificial obstacle `r ≥ r_max`.
    MaxExtension,
    /// The outside of the navigation function's workspace disk (its
    /// obstacle 0, `β_0 ≤ 0`), where that law is undefined.
    WorkspaceDisk,
}

/// The function a law decreases along its trajectories, which the run's
/// audit checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Potential {
    /// `L = ½‖x − e‖²`, which Theorem 2 says falls under the paper's law.
    Lyapunov,
    /// The same `L` under a law that does not promise it falls (the CBF
    /// filter may move away from the target to stay safe).
    LyapunovUnpromised,
    /// The same `L` under the paper's law among moving obstacles, which
    /// Theorem 2 does not cover. Its `dL/dt = −k‖x − e‖²/√(1 + S²) ≤ 0`
    /// holds pointwise whatever the obstacles do, so `L` still falls in
    /// continuous time; a rise the audit sees is the integrator's error on
    /// a field that changes in time, reported as information.
    LyapunovMovingObstacles,
    /// Khatib's `U`: the APF law is its gradient flow.
    ApfPotential,
    /// The same `U` among moving obstacles: the law descends the potential
    /// of each instant, which rises when an obstacle closes in, so its
    /// rises are information, not a broken promise.
    ApfPotentialMovingObstacles,
    /// The navigation function `φ`, which that law descends.
    NavigationFunction,
    /// The same `φ` among moving obstacles, which may rise as `U` does.
    NavigationFunctionMovingObstacles,
}

impl Potential {
    /// `L`, `U` or `φ`, as messages write it.
    pub fn symbol(self) -> &'static str {
        match self {
            Potential::Lyapunov
            | Potential::LyapunovUnpromised
            | Potential::LyapunovMovingObstacles => "L",
            Potential::ApfPotential | Potential::ApfPotentialMovingObstacles => "U",
            Potential::NavigationFunction | Potential::NavigationFunctionMovingObstacles => "φ",
        }
    }

    /// Whether the function is `L = ½‖x − e‖²` (else the law's own `U` or
    /// `φ`, which the evaluation reports).
    pub fn is_lyapunov(self) -> bool {
        matches!(
            self,
            Potential::Lyapunov
                | Potential::LyapunovUnpromised
                | Potential::LyapunovMovingObstacles
        )
    }

    /// Whether the law guarantees that the function never rises.
    pub fn promised(self) -> bool {
        !matches!(
            self,
            Potential::LyapunovUnpromised
                | Potential::LyapunovMovingObstacles
                | Potential::ApfPotentialMovingObstacles
                | Potential::NavigationFunctionMovingObstacles
        )
    }
}

/// The vector field with everything the solver reports about it at a point.
/// It is copied once per accepted step, so it holds only what cannot be
/// derived: the law's own numbers ([`LawValue`]), not the command, `ε` or
/// `dL/dt` that follow from them (see [`LawValue`]'s methods).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation<St> {
    /// `dy/dt`.
    pub rate: St,
    /// What the law says at the point.
    pub law: LawValue,
    /// The obstacle the point is inside, if any: the law is undefined there.
    pub inside: Option<ObstacleId>,
    /// The smallest `R_l` among obstacles whose sensing zone contains the
    /// point (`+∞` when none), and which obstacle it belongs to.
    pub min_r: f64,
    pub nearest: Option<ObstacleId>,
    /// Fingerprint of the sensing zones containing the point and their `β`.
    pub zones: ZoneKey,
}

impl<St> Evaluation<St> {
    /// The paper's law at a point outside every sensing zone, where the
    /// command is `rate`: `S = 0`, nothing inside, nothing near.
    #[inline(always)]
    pub fn paper_outside_zones(rate: St) -> Self {
        Evaluation {
            rate,
            law: LawValue::Paper { sum: 0.0 },
            inside: None,
            min_r: f64::INFINITY,
            nearest: None,
            zones: ZoneKey::default(),
        }
    }
}

/// The law's own numbers at a point, as few as determine the rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LawValue {
    /// The paper's law: `S = Σ α_l β_l / R_l` (artificial obstacles
    /// included), which gives `u` by (4), `ε = atan S` by (5) and `dL/dt`
    /// by Theorem 2.
    Paper { sum: f64 },
    /// Another law: its command `u` (for the arm, the end-effector velocity
    /// the joint rates realise) and the function its audit watches (APF's
    /// `U`, the navigation function `φ`, or `L = ½‖x − e‖²` for the CBF
    /// filter).
    Other { velocity: Vec2, potential: f64 },
}

impl LawValue {
    /// The command `u` at `position`, for target `e` and speed gain `k`.
    pub fn velocity(&self, position: Vec2, e: Vec2, gain: f64) -> Vec2 {
        match *self {
            LawValue::Paper { sum } => laws::paper::velocity(position, e, gain, sum),
            LawValue::Other { velocity, .. } => velocity,
        }
    }

    /// The function the audit watches at `position`: `L = ½‖x − e‖²` for
    /// the paper's law.
    pub fn potential(&self, position: Vec2, e: Vec2) -> f64 {
        match *self {
            LawValue::Paper { .. } => laws::paper::lyapunov(position, e),
            LawValue::Other { potential, .. } => potential,
        }
    }

    /// `dL/dt = (x − e)·u` for `L = ½‖x − e‖²`; for the paper's law in the
    /// closed form of Theorem 2, `−k ‖x − e‖² / √(1 + S²)`.
    pub fn lyapunov_rate(&self, position: Vec2, e: Vec2, gain: f64) -> f64 {
        match *self {
            LawValue::Paper { sum } => laws::paper::lyapunov_rate(position, e, gain, sum),
            LawValue::Other { velocity, .. } => (position - e).dot(&velocity),
        }
    }

    /// The signed angle from the goal direction to `u`: the paper's
    /// `ε = atan S` of (5), or the same measure of turning for other laws.
    pub fn turning_angle(&self, position: Vec2, e: Vec2) -> f64 {
        match *self {
            LawValue::Paper { sum } => laws::paper::turning_angle(sum),
            LawValue::Other { velocity, .. } => laws::turning_angle(e - position, velocity),
        }
    }
}

/// A robot under a navigation law.
pub trait System {
    type State: State;

    fn initial_state(&self) -> Self::State;

    /// The Cartesian point the law steers (the point mass, or the end-effector).
    fn position(&self, y: &Self::State) -> Vec2;

    /// The joint state `(r, θ)` for an arm.
    fn joints(&self, _y: &Self::State) -> Option<(f64, f64)> {
        None
    }

    /// The equilibrium point `e`.
    fn target(&self) -> Vec2;

    /// `k = |v0| / ‖x(0) − e‖` of the velocity algorithm (2).
    fn gain(&self) -> f64;

    /// Which function [`Evaluation::potential`] is.
    fn potential(&self) -> Potential;

    /// The vector field at an integrator stage at time `t` (the stage's own
    /// time: obstacles may move), or the obstacle the point is inside. This
    /// is the hot path.
    fn rate(&self, t: f64, y: &Self::State) -> Result<Self::State, ObstacleId>;

    /// The vector field and its details at time `t`, once per step.
    fn evaluate(&self, t: f64, y: &Self::State) -> Evaluation<Self::State>;

    /// Whether an integrator's step from `from` at time `t` to `to`, `h` long, keeps
    /// what the law promises in continuous time, to the margin the law
    /// states (the CBF filter's barriers, [`laws::cbf::Cbf::keeps_barriers`]);
    /// rk4 re-does a step that does not in halves. The default, for laws
    /// that promise nothing a step can check, accepts every step.
    #[inline(always)]
    fn keeps_promise(&self, _t: f64, _from: &Self::State, _to: &Self::State, _h: f64) -> bool {
        true
    }

    /// The longest step an adaptive integrator may take. Its error control
    /// sees the robot's motion only, so among moving obstacles a robot that
    /// barely moves would let an obstacle pass through it within one step;
    /// without them, unbounded.
    fn max_step(&self) -> f64 {
        f64::INFINITY
    }

    /// Every obstacle, artificial ones included, for event scans.
    fn obstacles(&self) -> Vec<ObstacleId>;

    /// Appends to `out` the obstacles that can have an event between state
    /// `a` at time `t` and state `b` at `t + h` (those whose sensing zone may
    /// contain either end at any time between), in the
    /// order of [`obstacles`](Self::obstacles). The default is all of them;
    /// systems with a spatial index return only the nearby ones, so an event
    /// scan costs the same with 10 obstacles as with 100 000.
    fn obstacles_near(
        &self,
        _t: f64,
        _h: f64,
        _a: &Self::State,
        _b: &Self::State,
        out: &mut Vec<ObstacleId>,
    ) {
        out.extend(self.obstacles());
    }

    /// `D − 1`, `f` and `R` of one obstacle at state `y` and time `t`.
    fn probe(&self, t: f64, y: &Self::State, obstacle: ObstacleId) -> Probe;

    /// The Euclidean distance from `position` to `obstacle` (inflated by the
    /// robot radius) at time `t`, when the robot has that obstacle.
    fn gap(&self, t: f64, position: Vec2, obstacle: ObstacleId) -> Option<f64>;

    /// Where a robot at state `y` (just before a collision with `obstacle`
    /// at time `t`) touches it, when that is not at its position: the
    /// point of an RP arm's body nearest the obstacle. `None` (the default:
    /// a point mass) when its position touches.
    fn body_contact(&self, _t: f64, _y: &Self::State, _obstacle: ObstacleId) -> Option<Vec2> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::State;
    use nalgebra::{Vector2, Vector4};

    #[test]
    fn a_state_is_finite_exactly_when_every_component_is() {
        let specials = [f64::INFINITY, f64::NEG_INFINITY, f64::NAN];
        let ordinary = [
            0.0,
            -0.0,
            1.0,
            -3.5,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            5e-324,
        ];
        for &a in &ordinary {
            for &b in &ordinary {
                assert!(Vector2::new(a, b).is_finite(), "({a}, {b})");
            }
            for &bad in &specials {
                assert!(!Vector2::new(a, bad).is_finite(), "({a}, {bad})");
                assert!(!Vector2::new(bad, a).is_finite(), "({bad}, {a})");
                assert!(!Vector4::new(a, a, bad, a).is_finite(), "({a}, {bad})");
            }
        }
    }
}
