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
  navsim batch sweeps.nav --set solver.dt=0.001 --out results.jsonl --shard 3/8")]
pub(super) struct BatchArgs {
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
    /// Write a Markdown table of the runs to FILE.
    #[arg(long, value_name = "FILE")]
    markdown: Option<PathBuf>,
    #[command(flatten)]
    overrides: super::overrides::SetArgs,
    #[arg(long, value_name = "SPEC", help = super::overrides::LAW_HELP)]
    law: Option<String>,
    /// Run only the K-th (1..=N) of N interleaved slices of the run list.
    #[arg(long, value_name = "K/N")]
    shard: Option<Shard>,
    /// Exit 0 even when some runs did not converge.
    #[arg(long)]
    allow_failures: bool,
}

pub(super) fn run(args: BatchArgs) -> Exit {
    let config = BatchConfig {
        paths: args.paths,
        jobs: args.jobs.map_or_else(default_jobs, usize::from),
        jsonl: args.out,
        csv: args.csv,
        markdown: args.markdown,
        sets: args.overrides.sets,
        law: args.law,
        shard: args.shard.unwrap_or(Shard::WHOLE),
    };
    let interrupt = Arc::new(AtomicBool::new(false));
    let flag = interrupt.clone();
    // A second Ctrl-C stops at once, should writing what finished hang.
    let handler = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            std::process::exit(Exit::Interrupted as i32);
        }
    });
    if let Err(error) = handler {
        eprintln!(
            "navsim batch: cannot catch Ctrl-C ({error}); an interrupted batch loses its outputs"
        );
    }
    match batch::run(&config, interrupt) {
        Err(batch::BatchError::Overrides) => Exit::Usage,
        Err(error) => {
            eprintln!("navsim batch: {error}");
            Exit::Usage
        }
        Ok(report) => {
            if report.ending == Ending::Interrupted {
                eprintln!(
                    "navsim batch: interrupted; wrote the {} rows that had finished",
                    report.tally.total()
                );
                return Exit::Interrupted;
            }
            eprintln!(
                "navsim batch: {} in {:.2} s",
                report.tally,
                report.wall_time.as_secs_f64()
            );
            if report.tally.count(Status::Invalid) > 0 {
                Exit::Invalid
            } else if report.tally.failures() > 0 && !args.allow_failures {
                Exit::NotConverged
            } else {
                Exit::Success
            }
        }
    }
}

fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, usize::from)
}
