//! Integrators, events, outcomes, the Lyapunov audit and the observer stream.
//!
//! The whole public surface is small:
//!
//! ```no_run
//! use navsim::solver::{simulate, Recorder};
//! # fn demo(scenario: &navsim::model::Scenario) {
//! let summary = simulate(scenario, &mut ());          // just the summary
//! let mut recorder = Recorder::default();             // or watch every step
//! let summary = simulate(scenario, &mut recorder);
//! println!("{} after {} steps", summary.result.outcome.kind_name(), summary.stats.steps);
//! # }
//! ```
//!
//! * [`simulate`] runs one scenario with the integrator its `solver` block
//!   names ([`SolverSettings`]) and returns a
//!   [`Summary`] (serde-serialisable, as `navsim batch` writes it).
//! * An [`Observer`] receives the run as a stream: [`Observer::start`], a
//!   [`Sample`] per accepted step ([`Observer::step`]), each located
//!   [`Event`] in time order, and the [`Summary`] ([`Observer::finish`]).
//!   `()` observes nothing, `(A, B)` feeds two observers, `&mut O` works,
//!   [`Recorder`] keeps everything in memory (the trajectory CSV is a
//!   front-end's observer: `cli::trajectory`). [`Observer::sampling`] asks
//!   for samples at uniform times instead of at the accepted steps.
//! * Outputs name obstacles through one map, [`ObstacleNames`], as an
//!   [`ObstacleRef`]; [`Outcome`], [`NumericalIssue`] and [`ObstacleRef`]
//!   each have the one `Display` every front-end prints.
//! * Every run ends with exactly one [`Outcome`]; nothing loops forever
//!   ([`Limits::max_steps`]).

mod audit;
mod books;
mod clock;
mod dopri5;
mod driver;
mod events;
mod fleet;
mod integrator;
mod names;
mod observer;
mod outcome;
mod report;
mod rk4;
mod summary;

pub use audit::{Audit, Rise};
pub use driver::EVENT_TIME_TOLERANCE;
pub use names::{ObstacleKind, ObstacleNames, ObstacleRef};
pub use observer::{Observer, Recorder, Sampling};
pub use outcome::{Event, EventKind, Headline, NumericalIssue, Outcome, Part, Sample};
pub use summary::{Clearance, RobotResult, RobotSummary, Stats, Summary, WorkspaceExit};

use crate::dynamics::walls::WallShape;
use crate::dynamics::{ChosenLaw, EllipseShape, PointMassSystem, RpArmSystem, System};
use crate::model::{Law, PointMass, Robot, Scenario, SolverSettings, Vec2};
use crate::planning;
use dopri5::Dopri5;
use driver::Driver;
use rk4::Rk4;

/// Safety limits of a run, each with its default.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// Hard cap on integrator steps, accepted plus rejected, after which the
    /// run ends as `numerical_error` (`step_limit`). Default
    /// [`SolverSettings::MAX_STEPS`] (10⁸: ten times the largest benchmark,
    /// a few minutes at most), which `navsim check` warns about in advance.
    pub max_steps: u64,
    /// Length of the stall window, in free-space time constants
    /// `‖x(0) − e‖ / |v0|` (in free space the distance falls by a factor `e`
    /// per time constant). Default 1.
    pub stall_window: f64,
    /// A run is stalled when, over a full window spent in a sensing zone, the
    /// distance to the target fell by less than this fraction. Default 1e-3:
    /// a thousandth of the progress free space would give. Smaller values
    /// report stalls later; larger ones may flag slow but real progress.
    pub stall_progress: f64,
    /// dopri5's step-size floor. Default 1e-10 (so collisions found by
    /// shrinking the step are located to better than 1e-9).
    pub min_step: f64,
    /// Whether to compute the shortest path the summary's `path_ratio` is
    /// measured against. Default true; a search that runs thousands of
    /// variants of one field may skip it.
    pub shortest_path: bool,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_steps: SolverSettings::MAX_STEPS,
            stall_window: 1.0,
            stall_progress: 1e-3,
            min_step: 1e-10,
            shortest_path: true,
        }
    }
}

/// Runs `scenario` with default [`Limits`], streaming it to `observer`.
pub fn simulate<O: Observer>(scenario: &Scenario, observer: &mut O) -> Summary {
    simulate_with(scenario, &Limits::default(), observer)
}

/// Runs `scenario` under `limits`, streaming it to `observer`.
pub fn simulate_with<O: Observer>(
    scenario: &Scenario,
    limits: &Limits,
    observer: &mut O,
) -> Summary {
    if scenario.is_fleet() {
        return simulate_fleet(scenario, limits, observer);
    }
    match &scenario.robot {
        // The law is chosen here, once per run: the paper's law runs a
        // system whose type fixes it, with no test of the law per step.
        Robot::PointMass(robot) => match PointMassSystem::new(robot, scenario).with_law_chosen() {
            ChosenLaw::Paper(paper) => simulate_system(&paper, scenario, limits, observer),
            ChosenLaw::Other(other) => simulate_system(&other, scenario, limits, observer),
        },
        Robot::RpArm(arm) if !matches!(scenario.law, Law::Paper { .. }) => {
            let paper = Scenario {
                law: Law::default(),
                ..scenario.clone()
            };
            simulate_system(&RpArmSystem::new(arm, &paper), &paper, limits, observer)
        }
        Robot::RpArm(arm) => {
            simulate_system(&RpArmSystem::new(arm, scenario), scenario, limits, observer)
        }
    }
}

/// Runs any [`System`] with the scenario's target, solver and time span.
pub fn simulate_system<Sys: System, O: Observer>(
    sys: &Sys,
    scenario: &Scenario,
    limits: &Limits,
    observer: &mut O,
) -> Summary {
    let shortest = planned_shortest_path(limits, || scenario_shortest_path(scenario));
    let driver = Driver::new(sys, scenario, limits, shortest, observer);
    match scenario.solver {
        SolverSettings::Rk4 { dt, t_max, .. } => driver.run(&mut Rk4::new(dt, t_max)),
        SolverSettings::Dopri5 { rtol, atol, .. } => {
            driver.run(&mut Dopri5::new(rtol, atol, limits.min_step))
        }
    }
}

/// Runs every robot of `scenario`'s fleet together (see `fleet.rs`).
fn simulate_fleet<O: Observer>(scenario: &Scenario, limits: &Limits, observer: &mut O) -> Summary {
    let driver = fleet::FleetDriver::new(scenario, limits, observer);
    match scenario.solver {
        SolverSettings::Rk4 { dt, t_max, .. } => driver.run(&mut Rk4::new(dt, t_max)),
        SolverSettings::Dopri5 { rtol, atol, .. } => {
            driver.run(&mut Dopri5::new(rtol, atol, limits.min_step))
        }
    }
}

/// The length of the shortest path `plan` finds, or why there is none to
/// report (`limits` may skip it).
fn planned_shortest_path(
    limits: &Limits,
    plan: impl FnOnce() -> Result<planning::ShortestPath, String>,
) -> Result<f64, String> {
    if !limits.shortest_path {
        return Err("not computed (`Limits::shortest_path` is off)".to_owned());
    }
    plan().map(|path| path.length)
}

/// The shortest collision-free path of `scenario` (as [`Summary`]'s
/// `shortest_path` measures it), with its points for drawing, or why there
/// is none to report.
pub fn scenario_shortest_path(scenario: &Scenario) -> Result<planning::ShortestPath, String> {
    let Robot::PointMass(robot) = &scenario.robot else {
        return Err(
            "not computed for the RP arm (its link is an obstacle that moves with it)".to_owned(),
        );
    };
    robot_shortest_path(scenario, robot, scenario.target.center)
}

/// The shortest path of a point-mass `robot` from its start to `target`
/// among `scenario`'s fixed obstacles and walls inflated by its radius.
pub(crate) fn robot_shortest_path(
    scenario: &Scenario,
    robot: &PointMass,
    target: Vec2,
) -> Result<planning::ShortestPath, String> {
    if scenario.has_moving_obstacles() {
        return Err(
            "not computed among moving obstacles (a path among their t = 0 positions is no yardstick)"
                .to_owned(),
        );
    }
    let shapes: Vec<EllipseShape> = scenario
        .obstacles
        .iter()
        .map(|obstacle| EllipseShape::new(obstacle, robot.radius, scenario.d_max))
        .collect();
    let walls: Vec<WallShape> = scenario
        .walls
        .iter()
        .map(|wall| WallShape::new(wall, robot.radius, scenario.d_max))
        .collect();
    planning::try_shortest_path(robot.start, target, &shapes, &walls).map_err(|why| why.to_string())
}
