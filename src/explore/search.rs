//! The search for failures: rounds of [`ROUND`] runs, each run either a
//! field sampled by `navsim gen` (run `i` is gen's file `i` of the seed) or
//! a local mutation of a run that failed or came close.
//!
//! Determinism: a round's runs depend only on the seed, their own index
//! (mutation draws come from ChaCha stream `2⁶³ + i`) and the parents that
//! earlier rounds left, and a round's results are merged in run order. So
//! the runs, and everything found, are the same for any thread count.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use super::mutate::mutate;
use super::{named_obstacle, Budget, ExploreError, ExploreSettings, FailureKind, Part, Progress};
use crate::gen::{self, GenSettings, RandomStream};
use crate::model::{Scenario, Vec2};
use crate::solver::{simulate, Outcome, Summary};

/// Runs per round: parents change only between rounds.
const ROUND: usize = 64;
/// The near failures kept as parents, the nearest first.
const POOL: usize = 32;
/// A run is a near failure below this nearness (see [`nearness`]).
const NEAR: f64 = 0.5;
/// One in this many mutations starts from a failure.
const FAILURE_PARENT_ODDS: usize = 8;
/// Mutation streams are numbered from here, apart from gen's file streams.
const MUTATION_STREAMS: u64 = 1 << 63;

/// Where a run's field came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(tag = "by", rename_all = "snake_case")]
pub enum Origin {
    /// `navsim gen --seed S` file `run`.
    Sampled,
    /// One local change of the field of run `parent`.
    Mutated { parent: usize },
}

/// A run that failed in a wanted way.
#[derive(Debug, Clone)]
pub(super) struct Found {
    pub run: usize,
    pub origin: Origin,
    pub kind: FailureKind,
    pub scenario: Scenario,
    pub summary: Summary,
}

/// What the search did.
#[derive(Debug, Clone)]
pub(super) struct Searched {
    pub runs: usize,
    /// In run order.
    pub found: Vec<Found>,
}

/// A run that may seed mutations.
#[derive(Debug, Clone)]
struct Parent {
    run: usize,
    scenario: Scenario,
    /// The part the run came closest to, which mutations prefer.
    focus: Option<Part>,
    nearness: f64,
}

/// The parents a round draws from: near failures (nearest first) and failures.
#[derive(Debug, Default)]
struct Parents {
    near: Vec<Parent>,
    failed: Vec<Parent>,
}

impl Parents {
    /// One parent for run `run`'s mutation, or `None` to sample a fresh
    /// field: every other run mutates once there are parents; one in
    /// [`FAILURE_PARENT_ODDS`] mutations starts from a failure (whose
    /// neighbours mostly shrink to the same case), the rest from the nearer
    /// of two near failures drawn at random.
    fn pick(&self, run: usize, random: &mut RandomStream) -> Option<&Parent> {
        if run.is_multiple_of(2) || (self.near.is_empty() && self.failed.is_empty()) {
            return None;
        }
        let from_failure = self.near.is_empty() || random.count(0..=FAILURE_PARENT_ODDS - 1) == 0;
        if from_failure && !self.failed.is_empty() {
            return Some(&self.failed[random.count(0..=self.failed.len() - 1)]);
        }
        let last = self.near.len() - 1;
        let nearer = random.count(0..=last).min(random.count(0..=last));
        Some(&self.near[nearer])
    }

    fn add(&mut self, parent: Parent, failed: bool) {
        if failed {
            self.failed.push(parent);
        } else if parent.nearness < NEAR {
            let position = self
                .near
                .partition_point(|kept| (kept.nearness, kept.run) < (parent.nearness, parent.run));
            self.near.insert(position, parent);
            self.near.truncate(POOL);
        }
    }
}

/// One evaluated run.
struct Evaluated {
    run: usize,
    origin: Origin,
    scenario: Scenario,
    summary: Summary,
}

/// Runs the search on the current rayon pool until the budget is spent or
/// `interrupt` is raised.
pub(super) fn search(
    settings: &ExploreSettings,
    progress: &dyn Progress,
    interrupt: &AtomicBool,
) -> Result<Searched, ExploreError> {
    let gen_settings = settings.gen_settings();
    let started = Instant::now();
    let mut parents = Parents::default();
    let mut found = Vec::new();
    let mut runs = 0;
    while let Some(size) = round_size(settings.budget, runs, started) {
        if interrupt.load(Ordering::Relaxed) {
            break;
        }
        let round: Vec<Evaluated> = (runs..runs + size)
            .into_par_iter()
            .map(|run| evaluate(run, settings, &gen_settings, &parents))
            .collect::<Result<_, _>>()?;
        for evaluated in round {
            let kind = FailureKind::of(&evaluated.summary.result.outcome)
                .filter(|kind| settings.kinds.contains(kind));
            let parent = Parent {
                run: evaluated.run,
                focus: named_obstacle(&evaluated.summary),
                nearness: nearness(&evaluated.scenario, &evaluated.summary, &settings.kinds),
                scenario: evaluated.scenario.clone(),
            };
            parents.add(parent, kind.is_some());
            if let Some(kind) = kind {
                found.push(Found {
                    run: evaluated.run,
                    origin: evaluated.origin,
                    kind,
                    scenario: evaluated.scenario,
                    summary: evaluated.summary,
                });
            }
        }
        runs += size;
        progress.searched(runs, found.len());
    }
    Ok(Searched { runs, found })
}

/// How many runs the next round makes; `None` once the budget is spent.
fn round_size(budget: Budget, runs: usize, started: Instant) -> Option<usize> {
    match budget {
        Budget::Runs(total) => (runs < total).then(|| ROUND.min(total - runs)),
        Budget::Time(limit) => (started.elapsed() < limit).then_some(ROUND),
    }
}

fn evaluate(
    run: usize,
    settings: &ExploreSettings,
    gen_settings: &GenSettings,
    parents: &Parents,
) -> Result<Evaluated, ExploreError> {
    let mut random = RandomStream::new(settings.seed, MUTATION_STREAMS | run as u64);
    let mutant = parents.pick(run, &mut random).and_then(|parent| {
        let mutant = mutate(&parent.scenario, parent.focus, gen_settings, &mut random)?;
        Some((mutant, Origin::Mutated { parent: parent.run }))
    });
    let (scenario, origin) = match mutant {
        Some(mutant) => mutant,
        None => {
            // The law runs on every field: `ExploreSettings::check` saw it.
            let mut scenario = gen::generate(gen_settings, run)?.scenario;
            scenario.law = settings.law;
            (scenario, Origin::Sampled)
        }
    };
    let summary = simulate(&scenario, &mut ());
    Ok(Evaluated {
        run,
        origin,
        scenario,
        summary,
    })
}

/// How close a run came to failing in a wanted way, from 0 (it failed) to
/// 1 (nowhere near): for collisions the smallest Euclidean gap to an
/// obstacle over `d_max`; for stalls and timeouts the undisturbed
/// convergence time `T·ln(D/tolerance)` (`T = D/|v0|`) over the time taken.
/// The smaller of the wanted kinds' measures.
/// In a fleet each measure is the nearest any robot came: the smallest gap
/// and the slowest robot's arrival against its own undisturbed time.
fn nearness(scenario: &Scenario, summary: &Summary, kinds: &[FailureKind]) -> f64 {
    if FailureKind::of(&summary.result.outcome).is_some() {
        return 0.0;
    }
    let gap = summary
        .robot_results()
        .filter_map(|result| result.clearance.as_ref()?.gap)
        .reduce(f64::min)
        .map_or(1.0, |gap| gap / scenario.d_max);
    let tolerance = scenario.solver.tolerance();
    let slowness = |start: Vec2, target: Vec2, speed: f64, outcome: &Outcome| match outcome {
        Outcome::Converged { t } => {
            let distance = (start - target).norm();
            let undisturbed = distance / speed * (distance / tolerance).ln();
            undisturbed / t
        }
        _ => 1.0,
    };
    let slowness = match scenario.is_fleet() {
        false => slowness(
            scenario.robot.start(),
            scenario.target.center,
            scenario.robot.speed(),
            &summary.result.outcome,
        ),
        true => scenario
            .fleet
            .iter()
            .zip(&summary.robots)
            .map(|(member, own)| {
                let robot = &member.robot;
                let outcome = &own.result.outcome;
                slowness(robot.start, member.target.center, robot.speed, outcome)
            })
            .fold(1.0, f64::min),
    };
    kinds
        .iter()
        .map(|kind| match kind {
            FailureKind::Collision => gap,
            FailureKind::Stalled | FailureKind::Timeout => slowness,
        })
        .fold(1.0, f64::min)
        .clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model;

    /// `robots` (`robot point_mass …` blocks) in a field whose one circle
    /// lies across the line y = 5 (the robot must swerve), far from y = 0.
    fn field(robots: &str) -> (Scenario, Summary) {
        let text = format!(
            "scenario \"near\" {{
               d_max = 1
               circle {{ center = (5, 5.8)  radius = 1 }}
               {robots}
               solver rk4 {{ dt = 0.05  t_max = 400 }}
             }}"
        );
        let compiled = model::compile("near.nav", text.as_bytes()).expect("the field compiles");
        let scenario = compiled.file.only_scenario().expect("one scenario");
        let summary = simulate(&scenario, &mut ());
        assert!(summary.result.outcome.is_converged(), "{summary}");
        (scenario, summary)
    }

    fn near(robots: &str) -> f64 {
        let (scenario, summary) = field(robots);
        nearness(&scenario, &summary, &[FailureKind::Stalled])
    }

    /// A fleet is as near to stalling as its nearest robot, whichever
    /// robot comes first: the one slowed by the circle, measured against
    /// its own undisturbed time (not robot 0's, which starts twice as far
    /// and arrives last).
    #[test]
    fn a_fleets_nearness_is_its_nearest_robots() {
        let free = r#"robot point_mass "free" { start = (-10, 0)  radius = 0.3  target { center = (10, 0) } }"#;
        let close = r#"robot point_mass "close" { start = (0, 5)  radius = 0.3  target { center = (10, 5) } }"#;
        let alone = |start: &str, target: &str| {
            near(&format!(
                "robot point_mass {{ start = {start}  radius = 0.3 }}  target {{ center = {target} }}"
            ))
        };
        let (free_alone, close_alone) = (alone("(-10, 0)", "(10, 0)"), alone("(0, 5)", "(10, 5)"));
        assert!(
            close_alone < free_alone - 0.005,
            "{close_alone} vs {free_alone}"
        );
        for fleet in [format!("{free}\n{close}"), format!("{close}\n{free}")] {
            let fleet_near = near(&fleet);
            assert!(
                (fleet_near - close_alone).abs() < 1e-6,
                "{fleet}: {fleet_near} vs the close robot alone {close_alone}"
            );
        }
    }
}
