//! `navsim compare`: every scenario under several laws, side by side.

use super::batch::RunListArgs;
use super::Exit;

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
(an RP arm under apf, cbf or navigation) is an `unsupported` row, not a failure. SPL and the ratio
columns count robots: a fleet's run adds one term per robot (docs/batch.md, \"SPL\").

Exit status: 0 every run converged, 1 some input was invalid, 2 usage or I/O error,
3 some run did not converge (0 with --allow-failures), 130 interrupted by Ctrl-C.

Examples:
  navsim compare examples/ --allow-failures
  navsim gen --count 1000 --obstacles 5..15 --seed 2027 --out fields && navsim compare fields --csv laws.csv
  navsim compare fields --law cbf --law 'cbf { gamma = 4 }' --law 'navigation { kappa = 16 }'")]
pub(super) struct CompareArgs {
    /// A law to run every scenario under (a `law` block without the keyword:
    /// apf, 'apf { eta = 2 }', 'paper { turn = "gradient" }'); repeatable,
    /// in the order of the rows [default: the five laws below].
    #[arg(long = "law", value_name = "SPEC")]
    laws: Vec<String>,
    #[command(flatten)]
    run_list: RunListArgs,
}

pub(super) fn run(args: CompareArgs) -> Exit {
    let laws = if args.laws.is_empty() {
        DEFAULT_LAWS.map(str::to_string).to_vec()
    } else {
        args.laws
    };
    args.run_list.execute(None, laws)
}
