//! `navsim explore`: search for layouts where a law fails, shrink each
//! failure to a minimal scenario, classify it and write it down.
//!
//! ```text
//! search   (gen's sampler, and local mutations of near-failures and failures,
//!           in rounds evaluated in parallel and merged in run order)
//!   → shrink   (delta debugging over obstacles, defaults, fewest digits, simple values)
//!   → classify (forced / avoidable / detour, aspect ratio, straight segment)
//!   → write    (DIR/NNN_KIND.nav, DIR/summary.jsonl, DIR/summary.md)
//! ```
//!
//! Every random stream is derived from the seed and the run index, and a
//! round's runs see only what earlier rounds found, so a seed and a run
//! budget give the same directory with any number of threads. A time budget
//! stops after the round in which it runs out, which depends on the machine.

mod classify;
mod mutate;
mod search;
mod shrink;
mod text;
mod write;

use std::fmt;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use rayon::prelude::*;
use serde::Serialize;

pub use classify::{classify, Class, Classification};
pub use search::Origin;
pub use shrink::{round_significant, shrink, significant_digits, Shrunk};
pub use text::render;
pub use write::{file_name, is_explore_output, write_directory};

use crate::gen::{GenError, GenSettings, ObstacleCount, RobotKind, ShapeKind};
use crate::model::{self, Law, Scenario};
use crate::solver::{simulate_with, Limits, ObstacleKind, Outcome, Summary};
use search::Found;

/// The ways a run can fail that `explore` looks for (`numerical_error` is
/// the integrator's failure, not the law's, and is never collected).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum FailureKind {
    Collision,
    Stalled,
    Timeout,
}

impl FailureKind {
    pub const ALL: [FailureKind; 3] = [
        FailureKind::Collision,
        FailureKind::Stalled,
        FailureKind::Timeout,
    ];

    /// The kind of failure `outcome` is, if it is one.
    pub fn of(outcome: &Outcome) -> Option<FailureKind> {
        match outcome {
            Outcome::Collision { .. } => Some(FailureKind::Collision),
            Outcome::Stalled { .. } => Some(FailureKind::Stalled),
            Outcome::Timeout { .. } => Some(FailureKind::Timeout),
            Outcome::Converged { .. } | Outcome::NumericalError { .. } => None,
        }
    }

    /// `collision`, `stalled` or `timeout`: the outcome's own name.
    pub fn name(self) -> &'static str {
        match self {
            FailureKind::Collision => "collision",
            FailureKind::Stalled => "stalled",
            FailureKind::Timeout => "timeout",
        }
    }
}

impl fmt::Display for FailureKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// How long the search goes on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Budget {
    /// Exactly this many search runs (shrinking runs not counted).
    Runs(usize),
    /// Rounds of runs until this much wall time has passed.
    Time(Duration),
}

/// Everything `navsim explore` was asked to do; each default documented.
#[derive(Debug, Clone, PartialEq)]
pub struct ExploreSettings {
    /// Seed of the whole search (default 0).
    pub seed: u64,
    /// Default: 1000 runs.
    pub budget: Budget,
    /// Obstacles per sampled field (default 5 to 15).
    pub obstacles: ObstacleCount,
    /// `point_mass` (default) or `rp_arm`.
    pub robot: RobotKind,
    /// The kinds of obstacle sampled fields draw among (default: ellipses
    /// only), as `navsim gen --shapes`.
    pub shapes: Vec<ShapeKind>,
    /// The fraction of the ellipses that move (default 0), as `gen --moving`.
    pub moving: f64,
    /// Robots per field (default 1; more make a fleet), as `gen --robots`.
    pub robots: usize,
    /// The law every run uses (default: the paper's).
    pub law: Law,
    /// The failures collected (default: all three kinds).
    pub kinds: Vec<FailureKind>,
    /// Worker threads (default: all cores); never changes the results.
    pub jobs: usize,
}

impl Default for ExploreSettings {
    fn default() -> Self {
        ExploreSettings {
            seed: 0,
            budget: Budget::Runs(1000),
            obstacles: ObstacleCount { min: 5, max: 15 },
            robot: RobotKind::PointMass,
            shapes: vec![ShapeKind::Ellipse],
            moving: 0.0,
            robots: 1,
            law: Law::default(),
            kinds: FailureKind::ALL.to_vec(),
            jobs: 1,
        }
    }
}

impl ExploreSettings {
    /// The fields are `navsim gen`'s with these obstacles, shapes, motions
    /// and robots.
    fn gen_settings(&self) -> GenSettings {
        GenSettings {
            seed: self.seed,
            obstacles: self.obstacles,
            robot: self.robot,
            shapes: self.shapes.clone(),
            moving: self.moving,
            robots: self.robots,
            ..GenSettings::default()
        }
    }

    /// Refuses what no search can run — no failure kind, fields `navsim
    /// gen` can't draw, a law the robot can't run (on the first field, as
    /// every field has the same robot) — so the CLI refuses before it
    /// creates the output directory.
    pub fn check(&self) -> Result<(), ExploreError> {
        if self.kinds.is_empty() {
            return Err(ExploreError::NoKinds);
        }
        let first = crate::gen::generate(&self.gen_settings(), 0)?.scenario;
        match model::law_refused(&first, self.law) {
            Some(reason) => Err(ExploreError::LawRefused {
                law: self.law,
                reason,
            }),
            None => Ok(()),
        }
    }

    /// The command that repeats this search exactly, given the number of
    /// runs it made (a time budget is repeated as that run count).
    pub fn command(&self, runs: usize) -> String {
        let mut command = format!(
            "navsim explore --seed {} --runs {runs} --obstacles {} --robot {}",
            self.seed,
            self.obstacles,
            self.robot.name()
        );
        if self.shapes != [ShapeKind::Ellipse] {
            let shapes: Vec<&str> = self.shapes.iter().map(|kind| kind.name()).collect();
            command.push_str(&format!(" --shapes {}", shapes.join(",")));
        }
        if self.moving > 0.0 {
            command.push_str(&format!(" --moving {}", self.moving));
        }
        if self.robots != 1 {
            command.push_str(&format!(" --robots {}", self.robots));
        }
        if self.law != Law::default() {
            command.push_str(&format!(" --law '{}'", self.law));
        }
        if self.kinds != FailureKind::ALL {
            let kinds: Vec<&str> = self.kinds.iter().map(|kind| kind.name()).collect();
            command.push_str(&format!(" --kinds {}", kinds.join(",")));
        }
        command.push_str(" --out DIR");
        command
    }
}

/// Hooks a front-end may watch the exploration through; all do nothing by default.
pub trait Progress: Sync {
    /// After each round of the search: runs made, failures found so far.
    fn searched(&self, _runs: usize, _failures: usize) {}
    /// Shrinking begins, for this many failures.
    fn shrinking(&self, _failures: usize) {}
    /// One more failure is shrunk.
    fn shrunk(&self) {}
}

impl Progress for () {}

/// One distinct failure, shrunk and classified.
#[derive(Debug, Clone)]
pub struct Counterexample {
    pub kind: FailureKind,
    /// The first run that found it (the others are in `also_found_at`).
    pub run: usize,
    pub origin: Origin,
    /// Other runs whose failures shrank to the same scenario.
    pub also_found_at: Vec<usize>,
    /// How many obstacles (ellipses and walls) the field had when it failed.
    pub obstacles_found: usize,
    /// How many robots its fleet had (0 for one robot).
    pub robots_found: usize,
    /// The shrunk scenario and its run.
    pub scenario: Scenario,
    pub summary: Summary,
    pub classification: Classification,
    /// Simulations the shrinking took.
    pub shrink_tests: usize,
}

/// What an exploration found.
#[derive(Debug, Clone)]
pub struct Report {
    pub settings: ExploreSettings,
    /// Search runs made.
    pub runs: usize,
    /// Failures of the wanted kinds among them, before shrinking.
    pub failures: usize,
    /// The distinct failures, in the order their first run was made.
    pub counterexamples: Vec<Counterexample>,
    /// Failures whose written scenario did not fail again (none expected;
    /// counted so that a discrepancy shows instead of vanishing).
    pub unreproduced: usize,
    pub search_time: Duration,
    pub shrink_time: Duration,
}

/// Why an exploration could not run.
#[derive(Debug, thiserror::Error)]
pub enum ExploreError {
    #[error("{0}")]
    Gen(#[from] GenError),
    #[error("cannot start the worker threads: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
    #[error("--kinds names no failure kind")]
    NoKinds,
    /// The law can't run the sampled fields (an RP arm under a law other
    /// than the paper's): the compiler's words.
    #[error("--law {law}: {reason}")]
    LawRefused { law: Law, reason: String },
}

/// Searches, shrinks and classifies; `interrupt` (Ctrl-C) ends the search
/// early like a spent budget.
pub fn explore(
    settings: &ExploreSettings,
    progress: &dyn Progress,
    interrupt: &AtomicBool,
) -> Result<Report, ExploreError> {
    settings.check()?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(settings.jobs.max(1))
        .thread_name(|index| format!("navsim-explore-{index}"))
        .build()?;
    let started = Instant::now();
    let searched = pool.install(|| search::search(settings, progress, interrupt))?;
    let search_time = started.elapsed();
    progress.shrinking(searched.found.len());
    let shrunk: Vec<Option<Counterexample>> = pool.install(|| {
        searched
            .found
            .par_iter()
            .map(|found| {
                let shrunk = shrink_found(found);
                progress.shrunk();
                shrunk
            })
            .collect()
    });
    let unreproduced = shrunk.iter().filter(|shrunk| shrunk.is_none()).count();
    Ok(Report {
        settings: settings.clone(),
        runs: searched.runs,
        failures: searched.found.len(),
        counterexamples: distinct(shrunk.into_iter().flatten().collect()),
        unreproduced,
        search_time,
        shrink_time: started.elapsed() - search_time,
    })
}

/// Shrinks one failure, keeping its kind; `None` if its own text does not
/// fail again.
fn shrink_found(found: &Found) -> Option<Counterexample> {
    let limits = Limits {
        max_steps: (found.summary.stats.steps + 1).saturating_mul(SHRINK_STEP_FACTOR),
        ..Limits::default()
    };
    let mut fails = |candidate: &Scenario| reproduce(candidate, found.kind, &limits).is_some();
    if !fails(&found.scenario) {
        return None;
    }
    let shrunk = shrink(&found.scenario, &hint(&found.summary), &mut fails);
    let (scenario, summary) = reproduce(&shrunk.scenario, found.kind, &Limits::default())?;
    let classification = classify(&scenario, named_obstacle(&summary).and_then(Part::obstacle));
    Some(Counterexample {
        kind: found.kind,
        run: found.run,
        origin: found.origin,
        also_found_at: Vec::new(),
        obstacles_found: obstacle_count(&found.scenario),
        robots_found: found.scenario.fleet.len(),
        scenario,
        summary,
        classification,
        shrink_tests: shrunk.tests,
    })
}

/// While shrinking, a candidate runs for at most this many times the steps
/// the original failure took. A failure within that cap is the failure the
/// full run has (the run is the same up to there), so every accepted
/// candidate fails for real; a candidate failing only later is rejected,
/// which costs some shrinking but saves running every rejected candidate
/// to convergence.
const SHRINK_STEP_FACTOR: u64 = 3;

/// Compiles `candidate` from the text a file would hold (its law block
/// included) and runs it under `limits`: the compiled scenario and its summary when it compiles with no
/// warning and fails with `kind`, exactly as `navsim run` would see it.
fn reproduce(
    candidate: &Scenario,
    kind: FailureKind,
    limits: &Limits,
) -> Option<(Scenario, Summary)> {
    let text = text::render("", candidate);
    let compiled = model::compile(&candidate.name, text.as_bytes()).ok()?;
    if !compiled.warnings.is_empty() {
        return None;
    }
    let scenario = compiled.file.scenarios.into_iter().next()?;
    let summary = simulate_with(&scenario, limits, &mut ());
    (FailureKind::of(&summary.result.outcome) == Some(kind)).then_some((scenario, summary))
}

/// A part of a field that shrinking may remove and mutations may change.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// An ellipse or circle, fixed or moving: `scenario.obstacles[i]`.
    Obstacle(usize),
    /// `scenario.walls[i]`.
    Wall(usize),
    /// `scenario.fleet[i]`.
    Robot(usize),
}

impl Part {
    /// The ellipse's index, for what concerns ellipses only.
    fn obstacle(self) -> Option<usize> {
        match self {
            Part::Obstacle(index) => Some(index),
            Part::Wall(_) | Part::Robot(_) => None,
        }
    }
}

/// The part the outcome names (collision, stall), else the one the robot
/// came closest to; `None` for the arm's artificial obstacles.
fn named_obstacle(summary: &Summary) -> Option<Part> {
    let named = match &summary.result.outcome {
        Outcome::Collision { obstacle, .. } => Some(obstacle),
        Outcome::Stalled {
            obstacle: Some(obstacle),
            ..
        } => Some(obstacle),
        _ => summary
            .result
            .clearance
            .as_ref()
            .map(|clearance| &clearance.obstacle),
    }?;
    let index = named.index?;
    match named.kind {
        ObstacleKind::Ellipse | ObstacleKind::Circle => Some(Part::Obstacle(index)),
        ObstacleKind::Segment | ObstacleKind::Polyline | ObstacleKind::Arc => {
            Some(Part::Wall(index))
        }
        ObstacleKind::Robot => Some(Part::Robot(index)),
        ObstacleKind::Link | ObstacleKind::MaxExtension | ObstacleKind::WorkspaceDisk => None,
    }
}

/// The parts shrinking tries alone first: the one the outcome names and,
/// in a fleet, the first robot that failed (the robot a collision or stall
/// happened to).
fn hint(summary: &Summary) -> Vec<Part> {
    let failed = summary
        .robots
        .iter()
        .position(|robot| FailureKind::of(&robot.result.outcome).is_some())
        .map(Part::Robot);
    let mut parts: Vec<Part> = named_obstacle(summary).into_iter().collect();
    parts.extend(failed.filter(|robot| !parts.contains(robot)));
    parts
}

/// The obstacles of a field as its outputs count them: ellipses and walls.
fn obstacle_count(scenario: &Scenario) -> usize {
    scenario.obstacles.len() + scenario.walls.len()
}

/// Merges failures that shrank to the same scenario text into the first.
fn distinct(shrunk: Vec<Counterexample>) -> Vec<Counterexample> {
    let mut kept: Vec<(String, Counterexample)> = Vec::new();
    for counterexample in shrunk {
        let key = text::render("", &counterexample.scenario);
        match kept.iter_mut().find(|(text, _)| *text == key) {
            Some((_, first)) => first.also_found_at.push(counterexample.run),
            None => kept.push((key, counterexample)),
        }
    }
    kept.into_iter()
        .map(|(_, counterexample)| counterexample)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::simulate;

    /// The significant digits of every constant of every moving value.
    fn motion_digits(scenario: &Scenario) -> u32 {
        let motions = scenario.obstacles.iter().filter_map(|o| o.motion.as_ref());
        let walls = scenario.walls.iter().filter_map(|w| w.motion.as_ref());
        let mut digits = 0;
        for motion in motions.chain(walls) {
            let mut motion = motion.clone();
            for value in motion.values_mut() {
                for tree in value.exprs_mut() {
                    let constants = tree.constants_mut().into_iter();
                    digits += constants.map(|c| significant_digits(*c)).sum::<u32>();
                }
            }
        }
        digits
    }

    /// The first failure among gen's swinging fields (seed 3, as the
    /// integration tests search) that needs its swing shrinks to rounder
    /// motion numbers, and its text still fails the same way.
    #[test]
    fn a_drawn_moving_failure_shrinks_to_rounder_motion_numbers_and_still_fails() {
        let settings = ExploreSettings {
            seed: 3,
            obstacles: "3..6".parse().expect("a count"),
            moving: 0.5,
            ..ExploreSettings::default()
        };
        let gen_settings = settings.gen_settings();
        let (found, shrunk) = (0..64)
            .find_map(|run| {
                let scenario = crate::gen::generate(&gen_settings, run).ok()?.scenario;
                let summary = simulate(&scenario, &mut ());
                let kind = FailureKind::of(&summary.result.outcome)?;
                let found = Found {
                    run,
                    origin: Origin::Sampled,
                    kind,
                    scenario,
                    summary,
                };
                let shrunk = shrink_found(&found)?;
                shrunk
                    .scenario
                    .has_moving_obstacles()
                    .then_some((found, shrunk))
            })
            .expect("a failure that needs a moving obstacle");
        // The obstacle the failure names, as drawn, against every motion
        // the shrunk field keeps.
        let named = named_obstacle(&found.summary).and_then(Part::obstacle);
        let mut drawn_alone = found.scenario.clone();
        drawn_alone.obstacles = named
            .map(|i| found.scenario.obstacles[i].clone())
            .into_iter()
            .collect();
        let (drawn, kept) = (motion_digits(&drawn_alone), motion_digits(&shrunk.scenario));
        assert!(
            kept < drawn,
            "{kept} digits kept of {drawn}: {}",
            render("", &shrunk.scenario)
        );
        let again = reproduce(&shrunk.scenario, found.kind, &Limits::default());
        assert!(again.is_some(), "the shrunk text fails as a {}", found.kind);
    }
}
