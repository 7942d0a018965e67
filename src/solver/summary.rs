//! The record of a finished run, as printed by `navsim run` and written by
//! `navsim batch`.

use serde::Serialize;

use super::audit::Audit;
use super::outcome::Outcome;
use crate::dynamics::ObstacleId;
use crate::model::Vec2;

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub scenario: String,
    /// `point_mass` or `rp_arm`.
    pub robot: String,
    /// `rk4` or `dopri5`.
    pub solver: String,
    pub outcome: Outcome,
    /// When the robot first entered the target disk (radius `r_t`).
    pub time_to_target: Option<f64>,
    pub final_time: f64,
    pub final_position: Vec2,
    /// `‖x − e‖` at the end.
    pub final_distance: f64,
    pub stats: Stats,
    /// Length of the polyline through the accepted steps.
    pub path_length: f64,
    pub clearance: Clearance,
    pub audit: Audit,
    /// Seconds spent integrating (not compiling or printing).
    pub wall_time: f64,
}

/// Integrator work.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct Stats {
    pub steps: u64,
    pub rejected: u64,
    /// Right-hand-side evaluations, event location included.
    pub evaluations: u64,
}

/// How close the robot came to an obstacle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Clearance {
    /// The minimum over time and obstacles of `R_l` (for the arm's artificial
    /// obstacles: the distance measure `r`, `r_max − r`), over the obstacles
    /// whose sensing zone the robot was in. `None` when it never entered one:
    /// outside every sensing zone the law does not look at obstacles.
    pub min_r: Option<f64>,
    pub obstacle: Option<ObstacleId>,
    pub name: Option<String>,
    pub t: Option<f64>,
    pub position: Option<Vec2>,
    /// The Euclidean distance from that position to the (inflated) obstacle.
    pub gap: Option<f64>,
}
