//! `navsim compare`: every scenario under several laws, side by side.

use std::path::PathBuf;

use super::batch::{default_jobs, execute};
use super::Exit;
use crate::batch::{BatchConfig, Shard};

/// The laws of the headline table, compared when no `--law` is given.
const DEFAULT_LAWS: [&str; 5] = [
    "paper",
    "paper { turn = \"gradient\" }",
    "apf",
    "cbf",
    "navigation",
];

#[derive(Debug, clap::Args)]
#[command(after_help = "\
Without --law, compares the five laws: paper, 'paper { turn = \"gradient\" }', apf, cbf, navigation.
Rows (one per scenario and law, scenario-major, laws in the order given) go to --out, --csv and
--markdown; the table of the laws goes to stdout (stderr with --out -). A law the robot can't run
(an RP arm under apf, cbf or navigation) is an `unsupported` row, not a failure.

Exit status: 0 every run converged, 1 some input was invalid, 2 usage or I/O error,
3 some run did not converge (0 with --allow-failures), 130 interrupted by Ctrl-C.

Examples:
  navsim compare examples/ --allow-failures
  navsim gen --count 1000 --obstacles 5..15 --seed 2027 --out fields && navsim compare fields --csv laws.csv
  navsim compare fields --law cbf --law 'cbf { gamma = 4 }' --law 'navigation { kappa = 16 }'")]
pub(super) struct CompareArgs {
    /// Scenario files, directories (every .nav file below) or - for stdin.
    #[arg(required = true, value_name = "PATH")]
    paths: Vec<PathBuf>,
    /// A law to run every scenario under (a `law` block without the keyword:
    /// apf, 'apf { eta = 2 }', 'paper { turn = "gradient" }'); repeatable,
    /// in the order of the rows [default: the five laws below].
    #[arg(long = "law", value_name = "SPEC")]
    laws: Vec<String>,
    /// Worker threads [default: all cores].
    #[arg(long, short = 'j', value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    jobs: Option<u16>,
    /// Write one JSON object per run to FILE (- for stdout), flushed as runs finish.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Write one CSV record per run to FILE.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Write a Markdown table of the runs, then the table of the laws, to FILE.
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

pub(super) fn run(args: CompareArgs) -> Exit {
    let laws = if args.laws.is_empty() {
        DEFAULT_LAWS.map(str::to_string).to_vec()
    } else {
        args.laws
    };
    let config = BatchConfig {
        paths: args.paths,
        jobs: args.jobs.map_or_else(default_jobs, usize::from),
        jsonl: args.out,
        csv: args.csv,
        markdown: args.markdown,
        sets: args.overrides.sets,
        laws,
        shard: args.shard.unwrap_or(Shard::WHOLE),
    };
    execute(&config, args.allow_failures)
}
