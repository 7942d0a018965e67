//! A soak of the engine: random valid scenarios from `navsim gen` (fixed
//! seed), each run to its end. Every run ends in one defined outcome, within
//! its step budget, with no panic and no NaN.
//!
//! Release builds (`cargo test --release`) run the full 10 000 scenarios of
//! issue 6; debug builds run 300 (the first 300 of the same sequence), so
//! the normal `cargo test` stays fast.

use navsim::gen::{generate, GenSettings, ObstacleCount, RobotKind};
use navsim::model::SolverSettings;
use navsim::solver::{simulate_with, Limits, Outcome, Summary};
use rayon::prelude::*;

use crate::support::{assert_summary_defined, NoNan};

const SCENARIOS: usize = if cfg!(debug_assertions) { 300 } else { 10_000 };

/// Every fourth scenario is an arm; obstacle counts vary from 0 to 24.
fn scenario_settings(index: usize) -> GenSettings {
    GenSettings {
        count: SCENARIOS,
        seed: 6,
        obstacles: ObstacleCount {
            min: index % 25,
            max: index % 25,
        },
        robot: if index % 4 == 3 {
            RobotKind::RpArm
        } else {
            RobotKind::PointMass
        },
        ..GenSettings::default()
    }
}

fn run(index: usize) -> Summary {
    let generated = generate(&scenario_settings(index), index)
        .unwrap_or_else(|e| panic!("scenario {index} could not be generated: {e}"));
    let scenario = &generated.scenario;
    let mut watch = NoNan::default();
    let limits = Limits::default();
    let summary = simulate_with(scenario, &limits, &mut watch);
    assert_summary_defined(&summary);
    let budget = match scenario.solver {
        // rk4 never steps past t_max: its budget is ⌈t_max / dt⌉ steps.
        SolverSettings::Rk4 { dt, t_max, .. } => (t_max / dt).ceil() as u64 + 1,
        SolverSettings::Dopri5 { .. } => limits.max_steps,
    };
    assert!(
        summary.stats.steps <= budget,
        "{}: {} steps, budget {budget}",
        scenario.name,
        summary.stats.steps
    );
    assert!(
        summary.final_time <= scenario.solver.t_max() * (1.0 + 1e-12),
        "{}: ran past t_max",
        scenario.name
    );
    assert!(
        watch.samples > summary.stats.steps,
        "a sample per step and one at t = 0"
    );
    summary
}

#[test]
fn random_valid_scenarios_all_end_in_a_defined_outcome() {
    let summaries: Vec<Summary> = (0..SCENARIOS).into_par_iter().map(run).collect();
    let converged = summaries
        .iter()
        .filter(|s| s.result.outcome.is_converged())
        .count();
    let numerical = summaries
        .iter()
        .filter(|s| matches!(s.result.outcome, Outcome::NumericalError { .. }))
        .count();
    // Generated scenarios respect Assumption 1, so most converge; none may
    // break the integrator.
    assert!(
        converged * 2 > SCENARIOS,
        "only {converged} of {SCENARIOS} converged"
    );
    assert_eq!(numerical, 0, "numerical errors on valid scenarios");
}
