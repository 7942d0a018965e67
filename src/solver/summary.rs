//! The record of a finished run, as printed by `navsim run` and written by
//! `navsim batch`: one schema for both (documented in docs/engine.md).

use serde::Serialize;

use super::audit::Audit;
use super::names::ObstacleRef;
use super::outcome::Outcome;
use crate::model::{Law, SolverSettings, Vec2};

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub scenario: String,
    /// `point_mass` or `rp_arm`.
    pub robot: String,
    /// The integrator and all its settings: `{"method": "rk4", "dt": …}`.
    pub solver: SolverSettings,
    /// The navigation law and its parameters: `{"name": "apf", "eta": 1, …}`.
    pub law: Law,
    pub outcome: Outcome,
    /// When and where the robot first left a written `workspace`: a warning,
    /// not an outcome (the law does not know the workspace, so the run goes
    /// on). `None` when it stayed inside, or when the workspace was derived.
    pub left_workspace: Option<WorkspaceExit>,
    /// When the robot first entered the target disk (radius `r_t`).
    pub time_to_target: Option<f64>,
    pub final_time: f64,
    pub final_position: Vec2,
    /// `‖x − e‖` at the end.
    pub final_distance: f64,
    pub stats: Stats,
    /// Length of the polyline through the accepted steps.
    pub path_length: f64,
    /// `None` when the robot never entered a sensing zone: outside every
    /// zone the law does not look at obstacles.
    pub clearance: Option<Clearance>,
    pub audit: Audit,
    /// Seconds spent integrating (not compiling or printing).
    pub wall_time: f64,
}

/// When the robot crossed the workspace boundary outwards, and where.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WorkspaceExit {
    pub t: f64,
    pub position: Vec2,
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
    /// whose sensing zone the robot was in.
    pub min_r: f64,
    pub obstacle: ObstacleRef,
    pub t: f64,
    pub position: Vec2,
    /// The Euclidean distance from that position to the (inflated) obstacle
    /// (`None` for the arm's artificial obstacles).
    pub gap: Option<f64>,
}
