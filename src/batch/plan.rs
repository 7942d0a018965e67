//! The run list: every scenario (and sweep instance) of every input, under
//! each law asked for, in a stable order (scenario-major, then law), with
//! invalid files standing in as one entry each.

use rayon::prelude::*;

use super::inputs::Input;
use crate::model::{self, CompileOptions, Diagnostics, Law, Scenario};

/// One line of the run list.
#[derive(Debug)]
pub(super) enum Entry {
    /// Boxed: a scenario is much larger than an invalid file's entry.
    Run(Box<Run>),
    /// A file that did not compile (or could not be read).
    Invalid(Invalid),
}

#[derive(Debug)]
pub struct Run {
    pub file: String,
    /// The scenario as it runs: under the law of this entry.
    pub scenario: Scenario,
    /// [`scenario_hash`] of `scenario`.
    pub hash: String,
    /// Why the robot can't run the law, when it can't (an RP arm under
    /// `navsim compare`'s `apf`): the entry is a row but no run.
    pub refused: Option<String>,
}

/// The laws each scenario runs.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Laws {
    /// Its own (`navsim batch`).
    Own,
    /// Each of these in turn, in this order (`navsim compare`).
    Each(Vec<Law>),
}

#[derive(Debug)]
pub struct Invalid {
    pub file: String,
    pub problem: Problem,
}

#[derive(Debug)]
pub enum Problem {
    Unreadable(String),
    Diagnostics(Diagnostics),
}

impl Invalid {
    /// Whether the file failed because a `--set` or the `--law` does not
    /// fit it.
    pub fn is_override_error(&self) -> bool {
        matches!(
            self.source_name(),
            model::OVERRIDES_SOURCE_NAME | model::LAW_SOURCE_NAME
        )
    }

    /// The name of the text the file's diagnostics point into: the file's,
    /// or `--set` or `--law` when one of those does not fit it.
    pub fn source_name(&self) -> &str {
        match &self.problem {
            Problem::Diagnostics(diagnostics) => diagnostics.name(),
            Problem::Unreadable(_) => &self.file,
        }
    }

    /// Prints why the file is invalid to stderr, as `navsim check` would.
    pub fn report(&self) {
        match &self.problem {
            Problem::Unreadable(error) => eprintln!("error: cannot read {}: {error}", self.file),
            Problem::Diagnostics(diagnostics) => model::eprint_diagnostics(diagnostics),
        }
    }
}

impl Problem {
    /// One line for the `invalid` row: the first error, and how many more.
    pub fn summary(&self) -> String {
        match self {
            Problem::Unreadable(error) => format!("cannot read: {error}"),
            Problem::Diagnostics(diagnostics) => {
                let first = diagnostics
                    .items()
                    .first()
                    .map_or_else(|| "invalid".to_string(), |d| d.to_string());
                match diagnostics.len() {
                    0 | 1 => first,
                    n => format!("{first} (and {} more)", n - 1),
                }
            }
        }
    }
}

/// The whole run list, and the warnings of the files that compiled.
pub(super) struct Plan {
    pub entries: Vec<Entry>,
    /// The warnings of each file that has some, with the positions of its entries.
    pub warnings: Vec<(std::ops::Range<usize>, Diagnostics)>,
}

/// A compiled file: its scenarios, each with its [`scenario_hash`], and
/// its warnings.
type Hashed = (Vec<(Scenario, String)>, Diagnostics);

/// Compiles and hashes every input (in parallel, so that no serial stage
/// holds the workers up) and lists its runs in input order, each scenario
/// once per law of `laws`.
pub(super) fn plan(inputs: Vec<Input>, options: &CompileOptions, laws: &Laws) -> Plan {
    let compiled: Vec<(String, Result<Hashed, Problem>)> = inputs
        .into_par_iter()
        .map(|input| {
            let result = match &input.bytes {
                Err(error) => Err(Problem::Unreadable(error.clone())),
                Ok(bytes) => model::compile_with(&input.name, bytes, options)
                    .map(|compiled| hashed(compiled, laws))
                    .map_err(Problem::Diagnostics),
            };
            (input.name, result)
        })
        .collect();
    let mut plan = Plan {
        entries: Vec::new(),
        warnings: Vec::new(),
    };
    for (file, result) in compiled {
        match result {
            Err(problem) => plan.entries.push(Entry::Invalid(Invalid { file, problem })),
            Ok((scenarios, warnings)) => {
                let start = plan.entries.len();
                let end = start + scenarios.len();
                if !warnings.is_empty() {
                    plan.warnings.push((start..end, warnings));
                }
                plan.entries
                    .extend(scenarios.into_iter().map(|(scenario, hash)| {
                        Entry::Run(Box::new(Run {
                            file: file.clone(),
                            refused: model::law_refused(&scenario, scenario.law),
                            scenario,
                            hash,
                        }))
                    }));
            }
        }
    }
    plan
}

fn hashed(compiled: model::Compiled, laws: &Laws) -> Hashed {
    let scenarios = compiled
        .file
        .scenarios
        .into_iter()
        .flat_map(|scenario| under_laws(scenario, laws))
        .map(|scenario| {
            let hash = scenario_hash(&scenario);
            (scenario, hash)
        })
        .collect();
    (scenarios, compiled.warnings)
}

/// `scenario` once per law of `laws`, in their order.
fn under_laws(scenario: Scenario, laws: &Laws) -> Vec<Scenario> {
    match laws {
        Laws::Own => vec![scenario],
        Laws::Each(laws) => laws
            .iter()
            .map(|&law| Scenario {
                law,
                ..scenario.clone()
            })
            .collect(),
    }
}

/// A 64-bit FNV-1a hash (16 hex digits) of the compiled scenario as JSON,
/// byte spans left out: editing comments or layout keeps the hash, any
/// change to what is simulated changes it. Stable across machines and
/// versions of Rust, unlike `std`'s hasher.
pub fn scenario_hash(scenario: &Scenario) -> String {
    let mut value = serde_json::to_value(scenario).unwrap_or_default();
    strip_spans(&mut value);
    let text = value.to_string();
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |hash, byte| {
        (hash ^ u64::from(byte)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    format!("{hash:016x}")
}

fn strip_spans(value: &mut serde_json::Value) {
    match value {
        serde_json::Value::Object(map) => {
            map.remove("span");
            map.values_mut().for_each(strip_spans);
        }
        serde_json::Value::Array(items) => items.iter_mut().for_each(strip_spans),
        _ => {}
    }
}

/// `K/N`: the K-th (1-based) of N interleaved slices of the run list.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// Whether run number `position` (0-based, in the whole list) is ours.
    pub fn owns(&self, position: usize) -> bool {
        position % self.count == self.index - 1
    }
}

impl std::str::FromStr for Shard {
    type Err = String;

    fn from_str(text: &str) -> Result<Shard, String> {
        let (index, count) = text
            .split_once('/')
            .ok_or_else(|| format!("`{text}` is not K/N (for example 2/8)"))?;
        let number = |part: &str| {
            part.trim()
                .parse::<usize>()
                .map_err(|_| format!("`{part}` in `{text}` is not a whole number"))
        };
        let (index, count) = (number(index)?, number(count)?);
        if count == 0 || index == 0 || index > count {
            return Err(format!(
                "`{text}`: K counts from 1 to N (Slurm: --array=1-N with --shard $SLURM_ARRAY_TASK_ID/N)"
            ));
        }
        Ok(Shard { index, count })
    }
}
