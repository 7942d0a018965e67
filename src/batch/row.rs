//! One result row per run (or per invalid file), as every output writes it.

use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

use super::plan::{Entry, Invalid, Run};
use crate::model::{SolverSettings, SweepValue};
use crate::solver::{Outcome, Summary};

/// The version written into every row, so a result can be traced back.
pub const NAVSIM_VERSION: &str = env!("CARGO_PKG_VERSION");

/// How a row ended: the run's outcome, or why there was no run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Converged,
    Collision,
    Stalled,
    Timeout,
    NumericalError,
    /// The engine panicked: a navsim bug, reported instead of aborting the batch.
    InternalError,
    /// The robot can't run the law (`navsim compare`'s other laws on an RP
    /// arm): not run, and not a failure.
    Unsupported,
    /// The file did not compile or could not be read.
    Invalid,
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Converged => "converged",
            Status::Collision => "collision",
            Status::Stalled => "stalled",
            Status::Timeout => "timeout",
            Status::NumericalError => "numerical_error",
            Status::InternalError => "internal_error",
            Status::Unsupported => "unsupported",
            Status::Invalid => "invalid",
        }
    }

    fn of(outcome: &Outcome) -> Status {
        match outcome {
            Outcome::Converged { .. } => Status::Converged,
            Outcome::Collision { .. } => Status::Collision,
            Outcome::Stalled { .. } => Status::Stalled,
            Outcome::Timeout { .. } => Status::Timeout,
            Outcome::NumericalError { .. } => Status::NumericalError,
        }
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// Position in the whole run list (0-based), whatever the shard, so the
    /// JSONL files of a sharded batch can be put back in order.
    pub run: usize,
    pub file: String,
    /// `None` for an invalid file.
    pub scenario: Option<String>,
    /// The law as `--law` takes it (`paper { turn = "gradient" }`); `None`
    /// for an invalid file.
    pub law: Option<String>,
    #[serde(serialize_with = "sweep_as_object")]
    pub sweep: Vec<SweepValue>,
    pub status: Status,
    /// The outcome in words (as `navsim run` prints it) and any warning
    /// about the run, or the first diagnostic of an invalid file.
    pub detail: String,
    pub robot: Option<&'static str>,
    /// The integrator and its settings, as `{"method": "rk4", "dt": …}`
    /// (the summary's `solver` too; here also for rows without a summary).
    pub solver: Option<SolverSettings>,
    /// Everything the engine reports about the run.
    pub summary: Option<Summary>,
    /// [`super::plan::scenario_hash`] of the compiled scenario.
    pub scenario_hash: Option<String>,
    pub navsim_version: &'static str,
}

impl Row {
    pub fn finished(run_index: usize, run: &Run, summary: Summary) -> Row {
        let status = Status::of(&summary.result.outcome);
        let detail = detail_of(&summary);
        Row::of_run(run_index, run, status, detail, Some(summary))
    }

    pub fn crashed(run_index: usize, run: &Run, message: &str) -> Row {
        let detail = format!("internal error (please report): {message}");
        Row::of_run(run_index, run, Status::InternalError, detail, None)
    }

    /// A run the robot can't make: `reason` says why.
    pub fn unsupported(run_index: usize, run: &Run, reason: &str) -> Row {
        Row::of_run(
            run_index,
            run,
            Status::Unsupported,
            reason.to_string(),
            None,
        )
    }

    pub fn invalid(run_index: usize, invalid: &Invalid) -> Row {
        Row {
            run: run_index,
            file: invalid.file.clone(),
            scenario: None,
            law: None,
            sweep: Vec::new(),
            status: Status::Invalid,
            detail: invalid.problem.summary(),
            robot: None,
            solver: None,
            summary: None,
            scenario_hash: None,
            navsim_version: NAVSIM_VERSION,
        }
    }

    fn of_run(
        run_index: usize,
        run: &Run,
        status: Status,
        detail: String,
        summary: Option<Summary>,
    ) -> Row {
        Row {
            run: run_index,
            file: run.file.clone(),
            scenario: Some(run.scenario.name.clone()),
            law: Some(run.scenario.law.to_string()),
            sweep: run.scenario.sweep.clone(),
            status,
            detail,
            robot: Some(run.scenario.robot.kind_name()),
            solver: Some(run.scenario.solver.clone()),
            summary,
            scenario_hash: Some(run.hash.clone()),
            navsim_version: NAVSIM_VERSION,
        }
    }

    /// The scenario column of tables: the instance name, or `-` for an invalid file.
    pub fn scenario_label(&self) -> &str {
        self.scenario.as_deref().unwrap_or("-")
    }

    /// The law column of tables: its spec, or `-` for an invalid file.
    pub fn law_label(&self) -> &str {
        self.law.as_deref().unwrap_or("-")
    }

    /// `d_max=2;speed=0.5`, the sweep values in one cell.
    pub fn sweep_label(&self) -> String {
        self.sweep
            .iter()
            .map(|value| format!("{}={}", value.name, value.value))
            .collect::<Vec<_>>()
            .join(";")
    }
}

/// The file, scenario and law columns an entry's row will have.
pub(super) fn entry_label(entry: &Entry) -> (&str, &str, String) {
    match entry {
        Entry::Run(run) => (&run.file, &run.scenario.name, run.scenario.law.to_string()),
        Entry::Invalid(invalid) => (&invalid.file, "-", "-".to_string()),
    }
}

/// `collision with "wall" at t = 2.9149, (1.03913, -0.994586)`, then
/// `; warning: left the workspace at …` when the robot did.
fn detail_of(summary: &Summary) -> String {
    match summary.workspace_warning() {
        Some(warning) => format!("{}; warning: {warning}", summary.result.outcome),
        None => summary.result.outcome.to_string(),
    }
}

/// The sweep values as one JSON object, in declaration order.
fn sweep_as_object<S: Serializer>(sweep: &[SweepValue], serializer: S) -> Result<S::Ok, S::Error> {
    let mut map = serializer.serialize_map(Some(sweep.len()))?;
    for value in sweep {
        map.serialize_entry(&value.name, &value.value)?;
    }
    map.end()
}
