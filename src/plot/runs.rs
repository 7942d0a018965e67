//! The runs one figure shows: a scenario under one law or several, each
//! simulated into a trace and given its colour and legend label.

use plotters::style::RGBColor;

use super::trace::{Trace, TracePoint};
use crate::model::{Law, Scenario};
use crate::solver::{self, Observer, Sample, Sampling, Summary};

/// A lone run's path: the colour of every figure before the laws overlaid.
pub(super) const ALONE: RGBColor = RGBColor(31, 119, 180);

/// One colour per overlaid law: Okabe and Ito's colour-blind-safe palette
/// (Wong, "Points of view: Color blindness", Nature Methods 8, 441, 2011)
/// without its yellow, too faint on white, and its black, the outlines'.
pub(super) const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
];

/// One law's run, ready to draw.
#[derive(Debug, Clone)]
pub(super) struct Run {
    /// Its legend text: `trajectory` for a lone run of the default law,
    /// else the law in `--law`'s form.
    pub(super) label: String,
    pub(super) color: RGBColor,
    pub(super) points: Vec<TracePoint>,
    pub(super) summary: Summary,
}

/// The runs of a fleet: one simulation, one run per robot (its path in a
/// colour of its own, cycling through [`PALETTE`] beyond six robots), each
/// with the fleet's summary carrying that robot's outcome.
pub(super) fn simulate_fleet(scenario: &Scenario) -> Vec<Run> {
    let mut traces: Vec<Trace> = scenario
        .fleet
        .iter()
        .map(|_| Trace::for_scenario(scenario))
        .collect();
    let summary = solver::simulate(scenario, &mut FleetTrace(&mut traces));
    scenario
        .fleet
        .iter()
        .zip(traces)
        .enumerate()
        .map(|(index, (robot, trace))| {
            let mut own = summary.clone();
            if let Some(robot) = summary.robots.get(index) {
                own.result.outcome = robot.result.outcome.clone();
            }
            Run {
                label: format!("robot \"{}\"", robot.label),
                color: PALETTE[index % PALETTE.len()],
                points: trace.points(),
                summary: own,
            }
        })
        .collect()
}

/// Routes each robot's samples to its own trace.
struct FleetTrace<'t>(&'t mut Vec<Trace>);

impl Observer for FleetTrace<'_> {
    fn sampling(&self) -> Sampling {
        self.0.first().map_or(Sampling::Steps, Observer::sampling)
    }
    fn step(&mut self, sample: &Sample) {
        if let Some(trace) = sample.robot.and_then(|i| self.0.get_mut(i)) {
            trace.step(sample);
        }
    }
}

/// Simulates every scenario of `scenarios` (the same field under different
/// laws, at most [`PALETTE`]'s length), each on a thread of its own.
pub(super) fn simulate(scenarios: &[Scenario]) -> Vec<Run> {
    let overlaid = scenarios.len() > 1;
    std::thread::scope(|scope| {
        let handles: Vec<_> = scenarios
            .iter()
            .map(|scenario| {
                scope.spawn(move || {
                    let mut trace = Trace::for_scenario(scenario);
                    let summary = solver::simulate(scenario, &mut trace);
                    (trace.points(), summary)
                })
            })
            .collect();
        handles
            .into_iter()
            .zip(scenarios)
            .enumerate()
            .map(|(index, (handle, scenario))| {
                let (points, summary) = match handle.join() {
                    Ok(run) => run,
                    Err(panic) => std::panic::resume_unwind(panic),
                };
                Run {
                    label: label(&scenario.law, overlaid),
                    color: if overlaid { PALETTE[index] } else { ALONE },
                    points,
                    summary,
                }
            })
            .collect()
    })
}

fn label(law: &Law, overlaid: bool) -> String {
    match (overlaid, *law == Law::default()) {
        (true, _) => law.to_string(),
        (false, true) => "trajectory".to_owned(),
        (false, false) => format!("trajectory: {law}"),
    }
}
