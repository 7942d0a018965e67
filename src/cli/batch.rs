//! `navsim batch`: run many scenarios in parallel and tabulate the results.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use super::Exit;
use crate::batch::{self, BatchConfig, Ending, Shard, Status};

#[derive(Debug, clap::Args)]
#[command(after_help = "\
Exit status: 0 every run converged, 1 some input was invalid, 2 usage or I/O error,
3 some run did not converge (0 with --allow-failures), 130 interrupted by Ctrl-C.

Examples:
  navsim batch examples/
  navsim gen --count 200 --obstacles 8 --seed 1 --out random && navsim batch random --csv random.csv
  navsim batch sweeps.nav --set solver.dt=0.001 --out results.jsonl --shard 3/8
  navsim batch examples/ --watch")]
pub(super) struct BatchArgs {
    #[command(flatten)]
    run_list: RunListArgs,
    #[arg(long, value_name = "SPEC", help = super::overrides::LAW_HELP)]
    law: Option<String>,
    /// After the first batch, run again the files whose contents change,
    /// printing their rows (the table, or `--out -`) at each save, until
    /// Ctrl-C. Files are found once, at the start.
    #[arg(long, conflicts_with_all = ["shard", "csv", "markdown"])]
    watch: bool,
}

/// The arguments `batch` and `compare` share: the run list, its outputs
/// and the exit rule.
#[derive(Debug, clap::Args)]
pub(super) struct RunListArgs {
    /// Scenario files, directories (every .nav file below) or - for stdin.
    #[arg(required = true, value_name = "PATH")]
    paths: Vec<PathBuf>,
    /// Worker threads [default: all cores].
    #[arg(long, short = 'j', value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    jobs: Option<u16>,
    /// Write one JSON object per run to FILE (- for stdout), flushed as runs finish.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Write one CSV record per run to FILE.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Write a Markdown table of the runs (and compare's table of the laws) to FILE.
    #[arg(long, value_name = "FILE")]
    markdown: Option<PathBuf>,
    #[command(flatten)]
    overrides: super::overrides::SetArgs,
    /// Run only the K-th (1..=N) of N interleaved slices of the run list.
    #[arg(long, value_name = "K/N")]
    shard: Option<Shard>,
    /// Exit 0 even when some runs did not converge.
    #[arg(long)]
    allow_failures: bool,
}

pub(super) fn run(args: BatchArgs) -> Exit {
    if args.watch {
        return watch(args);
    }
    args.run_list.execute(args.law, Vec::new())
}

/// `--watch`: the whole batch, then the changed files' rows at each save
/// until Ctrl-C (status 130).
fn watch(args: BatchArgs) -> Exit {
    let list = &args.run_list;
    if let Some(out) = list.out.as_deref().filter(|out| out.as_os_str() != "-") {
        eprintln!(
            "navsim batch: --watch prints each save's rows; --out {} would keep only the last save's (use --out -)",
            out.display()
        );
        return Exit::Usage;
    }
    let files = match batch::inputs::files(&list.paths).collect::<Result<Vec<_>, _>>() {
        Ok(files) => files,
        Err(missing) => {
            eprintln!("navsim batch: {missing}");
            return Exit::Usage;
        }
    };
    let mut watcher = match crate::watch::FileWatcher::start(&files) {
        Ok((watcher, _)) => watcher,
        Err(error) => {
            eprintln!("navsim batch: {error}");
            return Exit::Usage;
        }
    };
    let interrupt = catch_interrupt("navsim batch", "Ctrl-C ends it at once");
    let mut config = list.config(args.law.clone(), Vec::new());
    let exit = execute_once(&config, list.allow_failures, "batch", interrupt.clone());
    if exit == Exit::Interrupted {
        return exit;
    }
    eprintln!("navsim batch: watching {} files (Ctrl-C ends)", files.len());
    while !interrupt.load(Ordering::SeqCst) {
        let changed: Vec<PathBuf> = watcher
            .wait(std::time::Duration::from_millis(100))
            .into_iter()
            .filter_map(|change| match change.state {
                crate::watch::FileState::Missing => {
                    let file = change.path.display();
                    eprintln!("navsim batch: {file} is missing; watching for it to come back");
                    None
                }
                _ => Some(change.path),
            })
            .collect();
        if changed.is_empty() {
            continue;
        }
        config.paths = changed;
        let exit = execute_once(&config, list.allow_failures, "batch", interrupt.clone());
        if exit == Exit::Interrupted {
            return exit;
        }
    }
    Exit::Interrupted
}

impl RunListArgs {
    /// Runs the list under batch's `law` (replacing each scenario's) or
    /// each of compare's `laws`.
    pub(super) fn execute(self, law: Option<String>, laws: Vec<String>) -> Exit {
        execute(&self.config(law, laws), self.allow_failures)
    }

    fn config(&self, law: Option<String>, laws: Vec<String>) -> BatchConfig {
        BatchConfig {
            paths: self.paths.clone(),
            jobs: self.jobs.map_or_else(default_jobs, usize::from),
            jsonl: self.out.clone(),
            csv: self.csv.clone(),
            markdown: self.markdown.clone(),
            sets: self.overrides.sets.clone(),
            law,
            laws,
            shard: self.shard.unwrap_or(Shard::WHOLE),
        }
    }
}

/// Runs `config` (a batch, or a comparison when it has laws) with Ctrl-C
/// caught, reports on stderr and tells the exit status: the one code path
/// of `batch` and `compare`.
fn execute(config: &BatchConfig, allow_failures: bool) -> Exit {
    let command = if config.laws.is_empty() {
        "batch"
    } else {
        "compare"
    };
    let interrupt = catch_interrupt(
        &format!("navsim {command}"),
        &format!("an interrupted {command} loses its outputs"),
    );
    execute_once(config, allow_failures, command, interrupt)
}

/// A flag Ctrl-C raises, for a command to stop at its next chance; a
/// second Ctrl-C stops at once, should that chance be long in coming.
/// When Ctrl-C cannot be caught, `who` says so and what `consequence`
/// follows.
pub(super) fn catch_interrupt(who: &str, consequence: &str) -> Arc<AtomicBool> {
    let interrupt = Arc::new(AtomicBool::new(false));
    let flag = interrupt.clone();
    let handler = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            std::process::exit(Exit::Interrupted as i32);
        }
    });
    if let Err(error) = handler {
        eprintln!("{who}: cannot catch Ctrl-C ({error}); {consequence}");
    }
    interrupt
}

/// One run of `config` (see [`execute`]) under an `interrupt` already caught.
fn execute_once(
    config: &BatchConfig,
    allow_failures: bool,
    command: &str,
    interrupt: Arc<AtomicBool>,
) -> Exit {
    match batch::run(config, interrupt) {
        Err(batch::BatchError::Overrides) => Exit::Usage,
        Err(error) => {
            eprintln!("navsim {command}: {error}");
            Exit::Usage
        }
        Ok(report) => {
            if report.ending == Ending::Interrupted {
                eprintln!(
                    "navsim {command}: interrupted; wrote the {} rows that had finished",
                    report.tally.total()
                );
                return Exit::Interrupted;
            }
            if let Some(comparison) = &report.comparison {
                print_comparison(config, comparison);
            }
            eprintln!(
                "navsim {command}: {} in {:.2} s",
                report.tally,
                report.wall_time.as_secs_f64()
            );
            if report.tally.count(Status::Invalid) > 0 {
                Exit::Invalid
            } else if report.tally.failures() > 0 && !allow_failures {
                Exit::NotConverged
            } else {
                Exit::Success
            }
        }
    }
}

/// Compare's table of the laws: on stdout, or on stderr when `--out -`
/// writes the rows there.
fn print_comparison(config: &BatchConfig, comparison: &batch::Comparison) {
    let table = comparison.text();
    if config.jsonl.as_deref() == Some(std::path::Path::new("-")) {
        eprint!("{table}");
    } else {
        super::print_stdout(&table);
    }
}

fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, usize::from)
}
