//! `navsim batch`: every scenario of many files, in parallel, tabulated.
//!
//! ```text
//! inputs (files, directories, stdin) → plan (compile, stable run list,
//!   shard) → execute (rayon pool, rows back in list order) → sinks
//!   (JSONL, CSV, Markdown, the table on stdout)
//! ```

mod execute;
pub mod inputs;
mod plan;
mod row;
mod sinks;

use std::io::{self, IsTerminal};
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Kept under its old name so the sinks' imports stay as they were.
use crate::atomic_file as atomic;
pub use crate::atomic_file::{write_atomically, AtomicFile};
pub use execute::Ending;
pub use plan::{scenario_hash, Shard};
pub use row::{Row, Status, NAVSIM_VERSION};
pub use sinks::Tally;

use crate::model::{self, CompileOptions};
use plan::Entry;
use sinks::Sink;

/// Everything `navsim batch` was asked to do.
#[derive(Debug, Clone)]
pub struct BatchConfig {
    /// Files, directories (every `.nav` below) and `-` for standard input.
    pub paths: Vec<PathBuf>,
    /// Worker threads (at least 1).
    pub jobs: usize,
    /// `--out`: one JSON object per run; `-` is standard output.
    pub jsonl: Option<PathBuf>,
    pub csv: Option<PathBuf>,
    pub markdown: Option<PathBuf>,
    /// `--set NAME=VALUE` strings.
    pub sets: Vec<String>,
    /// `--law SPEC`: the law every scenario runs instead of its own.
    pub law: Option<String>,
    pub shard: Shard,
}

/// What a finished (or interrupted) batch did.
#[derive(Debug, Clone)]
pub struct Report {
    pub tally: Tally,
    pub ending: Ending,
    pub wall_time: Duration,
}

/// Why a batch could not start or could not write its results.
#[derive(Debug, thiserror::Error)]
pub enum BatchError {
    #[error("{0}")]
    Input(#[from] inputs::MissingInput),
    /// Bad `--set` values or `--law`; their diagnostics are already printed.
    #[error("invalid --set or --law")]
    Overrides,
    #[error("{path}: {error}")]
    Output { path: String, error: io::Error },
    #[error("cannot start the worker threads: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
}

/// Runs the batch; `interrupt` is raised by Ctrl-C.
pub fn run(config: &BatchConfig, interrupt: Arc<AtomicBool>) -> Result<Report, BatchError> {
    let started = Instant::now();
    let options = CompileOptions::with_overrides(&config.sets)
        .and_then(|options| match &config.law {
            Some(spec) => options.with_law(spec),
            None => Ok(options),
        })
        .map_err(|diagnostics| {
            model::eprint_diagnostics(&diagnostics);
            BatchError::Overrides
        })?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(config.jobs)
        .thread_name(|index| format!("navsim-batch-{index}"))
        .build()?;
    // Compiling honours `--jobs` too: the plan runs on the batch's own pool.
    let inputs = inputs::collect(&config.paths)?;
    let plan = pool.install(|| plan::plan(inputs, &options));
    reject_unknown_overrides(&plan)?;
    for (positions, warnings) in &plan.warnings {
        if positions
            .clone()
            .any(|position| config.shard.owns(position))
        {
            model::eprint_diagnostics(warnings);
        }
    }
    let work: Vec<(usize, Entry)> = plan
        .entries
        .into_iter()
        .enumerate()
        .filter(|(position, _)| config.shard.owns(*position))
        .collect();
    for (_, entry) in &work {
        if let Entry::Invalid(invalid) = entry {
            invalid.report();
        }
    }
    let mut outputs = open_outputs(config, &work)?;
    let progress = progress_bar(work.len() as u64);
    let mut tally = Tally::default();
    let mut running = Tally::default();
    let ending = execute::execute(
        &pool,
        Arc::new(work),
        interrupt,
        |row| {
            running.add(row);
            progress.set_message(format!("{} failed", running.failures()));
            progress.inc(1);
        },
        |row| {
            tally.add(&row);
            outputs.iter_mut().try_for_each(|output| {
                output.sink.write(&row).map_err(|error| BatchError::Output {
                    path: output.path.clone(),
                    error,
                })
            })
        },
    )?;
    progress.finish_and_clear();
    for Output { path, sink } in outputs {
        sink.finish(&tally)
            .map_err(|error| BatchError::Output { path, error })?;
    }
    Ok(Report {
        tally,
        ending,
        wall_time: started.elapsed(),
    })
}

/// A `--set` name that some file has no `let` or property for is a usage
/// error of the whole batch, not one invalid row per file: report it once,
/// with the files it does not apply to, and run nothing.
fn reject_unknown_overrides(plan: &plan::Plan) -> Result<(), BatchError> {
    let unknown: Vec<&plan::Invalid> = plan
        .entries
        .iter()
        .filter_map(|entry| match entry {
            Entry::Invalid(invalid) if invalid.is_override_error() => Some(invalid),
            _ => None,
        })
        .collect();
    let Some(first) = unknown.first() else {
        return Ok(());
    };
    first.report();
    let files: Vec<&str> = unknown
        .iter()
        .map(|invalid| invalid.file.as_str())
        .collect();
    eprintln!(
        "navsim batch: {} does not apply to {} file{}: {}",
        first.source_name(),
        files.len(),
        if files.len() == 1 { "" } else { "s" },
        files.join(", ")
    );
    Err(BatchError::Overrides)
}

/// A sink and the name its errors give.
struct Output {
    path: String,
    sink: Box<dyn Sink>,
}

/// The sinks asked for; the table on stdout when no file output is.
fn open_outputs(config: &BatchConfig, work: &[(usize, Entry)]) -> Result<Vec<Output>, BatchError> {
    fn open<S: Sink + 'static>(
        path: &std::path::Path,
        create: impl FnOnce(&std::path::Path) -> io::Result<S>,
    ) -> Result<Output, BatchError> {
        let name = path.display().to_string();
        match create(path) {
            Ok(sink) => Ok(Output {
                path: name,
                sink: Box::new(sink),
            }),
            Err(error) => Err(BatchError::Output { path: name, error }),
        }
    }
    let mut outputs = Vec::new();
    if let Some(path) = &config.jsonl {
        outputs.push(open(path, sinks::Jsonl::create)?);
    }
    if let Some(path) = &config.csv {
        outputs.push(open(path, sinks::Csv::create)?);
    }
    if let Some(path) = &config.markdown {
        outputs.push(open(path, sinks::Markdown::create)?);
    }
    if outputs.is_empty() {
        let longest = |column: fn(&Entry) -> usize| {
            work.iter()
                .map(|(_, entry)| column(entry))
                .max()
                .unwrap_or(0)
        };
        let (file, scenario) = (
            longest(|entry| row::entry_label(entry).0.chars().count()),
            longest(|entry| row::entry_label(entry).1.chars().count()),
        );
        outputs.push(open(std::path::Path::new("stdout"), |_| {
            sinks::Table::new(io::stdout(), file, scenario)
        })?);
    }
    Ok(outputs)
}

/// Done/total, failures so far and ETA on stderr; hidden when stderr is not a terminal.
fn progress_bar(total: u64) -> ProgressBar {
    if !io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    let style = ProgressStyle::with_template(
        "{bar:30.cyan/blue} {pos}/{len} runs · {msg} · {elapsed} elapsed, ETA {eta}",
    )
    .unwrap_or_else(|_| ProgressStyle::default_bar())
    .progress_chars("█▉▊▋▌▍▎▏ ");
    bar.set_style(style);
    bar.set_message("0 failed");
    bar.enable_steady_tick(Duration::from_millis(200));
    bar
}
