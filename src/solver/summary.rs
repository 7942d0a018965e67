//! The record of a finished run, as printed by `navsim run` and written by
//! `navsim batch`: one schema for both (documented in docs/engine.md).

use serde::ser::SerializeStruct;
use serde::{Serialize, Serializer};

use super::audit::Audit;
use super::names::ObstacleRef;
use super::outcome::Outcome;
use crate::model::{Law, SolverSettings, Vec2};

#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    pub scenario: String,
    /// `point_mass` or `rp_arm`.
    pub robot: String,
    /// The integrator and all its settings: `{"method": "rk4", "dt": …}`.
    pub solver: SolverSettings,
    /// The navigation law and its parameters: `{"name": "apf", "eta": 1, …}`.
    pub law: Law,
    /// How the robot's run ended and went; for a fleet, the fleet summed
    /// up: `outcome` is `converged` (at the last arrival) when every robot
    /// converged, else the first robot's that did not; `time_to_target` is
    /// the last arrival; `path_length` the robots' total; `final_distance`
    /// the largest; `clearance` the smallest `R` any robot saw (the single
    /// robot's definition over all robots); `audit` all
    /// robots' rises; `final_position` robot 0's; `left_workspace` the
    /// first robot's exit; the shortest path is per robot only.
    pub result: RobotResult,
    pub final_time: f64,
    pub stats: Stats,
    /// Seconds spent integrating (not compiling or printing).
    pub wall_time: f64,
    /// Every robot of a fleet, in source order; absent for one robot.
    pub robots: Vec<RobotSummary>,
}

/// One robot of a fleet at the end of its run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobotSummary {
    pub label: String,
    /// Its own shortest path is from its start to its target centre among
    /// the fixed obstacles inflated by its radius, the other robots
    /// ignored; its audit is of `L_i = ½‖x_i − e_i‖²`, which the others'
    /// motion may raise; its clearance counts the other robots.
    #[serde(flatten)]
    pub result: RobotResult,
}

/// How one robot's run ended and went: what a single robot's summary and
/// each robot of a fleet report alike.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobotResult {
    pub outcome: Outcome,
    /// When and where the robot first left a written `workspace`: a warning,
    /// not an outcome (the law does not know the workspace, so the run goes
    /// on). `None` when it stayed inside, or when the workspace was derived.
    pub left_workspace: Option<WorkspaceExit>,
    /// When the robot first entered the target disk (radius `r_t`).
    pub time_to_target: Option<f64>,
    pub final_position: Vec2,
    /// `‖x − e‖` at the end.
    pub final_distance: f64,
    /// Length of the polyline through the accepted steps.
    pub path_length: f64,
    /// The length of the shortest collision-free path from the start to the
    /// target centre among the inflated obstacles (the workspace ignored),
    /// to 1e-3 relative; `None` when there is none or it was not computed
    /// (`shortest_path_missing` says why).
    pub shortest_path: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shortest_path_missing: Option<String>,
    /// `path_length / shortest_path`, for converged runs.
    pub path_ratio: Option<f64>,
    /// `None` when the robot never entered a sensing zone: outside every
    /// zone the law does not look at obstacles.
    pub clearance: Option<Clearance>,
    pub audit: Audit,
}

impl Summary {
    /// Each robot's result: the run's own for one robot, every robot's of a
    /// fleet (whose own sums the fleet up, with no shortest path).
    pub fn robot_results(&self) -> impl Iterator<Item = &RobotResult> {
        let single = self.robots.is_empty().then_some(&self.result);
        single
            .into_iter()
            .chain(self.robots.iter().map(|robot| &robot.result))
    }
}

/// By hand for the schema's order (docs/engine.md, "Output"): the run's
/// `final_time` and `stats` sit among the result's fields, where
/// `#[serde(flatten)]` can't put them.
impl Serialize for Summary {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let result = &self.result;
        let mut fields = serializer.serialize_struct("Summary", 19)?;
        fields.serialize_field("scenario", &self.scenario)?;
        fields.serialize_field("robot", &self.robot)?;
        fields.serialize_field("solver", &self.solver)?;
        fields.serialize_field("law", &self.law)?;
        fields.serialize_field("outcome", &result.outcome)?;
        fields.serialize_field("left_workspace", &result.left_workspace)?;
        fields.serialize_field("time_to_target", &result.time_to_target)?;
        fields.serialize_field("final_time", &self.final_time)?;
        fields.serialize_field("final_position", &result.final_position)?;
        fields.serialize_field("final_distance", &result.final_distance)?;
        fields.serialize_field("stats", &self.stats)?;
        fields.serialize_field("path_length", &result.path_length)?;
        fields.serialize_field("shortest_path", &result.shortest_path)?;
        if let Some(missing) = &result.shortest_path_missing {
            fields.serialize_field("shortest_path_missing", missing)?;
        }
        fields.serialize_field("path_ratio", &result.path_ratio)?;
        fields.serialize_field("clearance", &result.clearance)?;
        fields.serialize_field("audit", &result.audit)?;
        fields.serialize_field("wall_time", &self.wall_time)?;
        if !self.robots.is_empty() {
            fields.serialize_field("robots", &self.robots)?;
        }
        fields.end()
    }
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
