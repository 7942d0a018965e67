//! The `navsim` command line: one file per subcommand, each owning its
//! arguments and returning an [`Exit`] status.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod batch;
mod check;
mod compare;
mod compile;
mod completions;
mod explore;
mod fmt;
mod gen;
mod lsp;
mod man;
mod overrides;
mod plot;
mod run;
pub mod trajectory;

/// Exit statuses shared by every subcommand, ordered as their codes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Exit {
    /// Everything valid (and, for runs, converged).
    Success = 0,
    /// Some input failed to compile.
    Invalid = 1,
    /// Bad usage or an I/O error.
    Usage = 2,
    /// A run finished without converging.
    NotConverged = 3,
    /// Interrupted by Ctrl-C after writing what had finished.
    Interrupted = 130,
}

/// Writes `text` to standard output. A reader that stopped early (`| head`)
/// closes the pipe: that ends nothing but the output, where `print!` would
/// panic; any other failure is reported.
fn print_stdout(text: &str) {
    use std::io::Write;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(error) if error.kind() != std::io::ErrorKind::BrokenPipe => {
            eprintln!("navsim: cannot write to standard output: {error}");
        }
        _ => {}
    }
}

impl From<Exit> for ExitCode {
    fn from(exit: Exit) -> Self {
        ExitCode::from(exit as u8)
    }
}

#[derive(Debug, Parser)]
#[command(
    name = "navsim",
    version,
    about = "Planar robot motion planning with the control laws of Prasad, Sharma and Vanualailai",
    after_help = "Navigation laws: paper (the default, the paper's law), apf (Khatib's potential \
                  field), cbf (a control-barrier-function filter), navigation (Rimon–Koditschek); \
                  a scenario picks one with a `law` block, and `run`, `plot`, `batch`, `compare` \
                  and `explore` take --law SPEC to replace it (see docs/laws.md).\n\n\
                  Examples:\n  navsim check examples/*.nav\n  navsim compile examples/fig1.nav --format yaml\n  \
                  navsim run examples/fig1.nav\n  navsim run examples/fig1.nav --law 'apf { eta = 2 }'"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Compile scenario files and report every diagnostic.
    Check(check::CheckArgs),
    /// Print the validated model of a scenario file as JSON or YAML.
    Compile(compile::CompileArgs),
    /// Simulate a scenario: live in the terminal, or headless with a summary.
    Run(run::RunArgs),
    /// Run every scenario of many files in parallel and tabulate the results.
    Batch(batch::BatchArgs),
    /// Run every scenario under several navigation laws and compare them (SPL, path ratio, clearance).
    Compare(compare::CompareArgs),
    /// Generate random valid scenario files.
    Gen(gen::GenArgs),
    /// Draw a publication-style SVG figure of a run.
    Plot(plot::PlotArgs),
    /// Search for fields where a law fails, and shrink each failure to a minimal scenario.
    Explore(explore::ExploreArgs),
    /// Rewrite scenario files in the canonical layout.
    Fmt(fmt::FmtArgs),
    /// Print a shell completion script.
    Completions(completions::CompletionsArgs),
    /// Write the manual pages, one per subcommand.
    Man(man::ManArgs),
    /// Serve the language server protocol on stdin/stdout, for editors.
    Lsp(lsp::LspArgs),
}

pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let exit = match cli.command {
        Command::Check(args) => check::run(args),
        Command::Compile(args) => compile::run(args),
        Command::Run(args) => run::run(args),
        Command::Batch(args) => batch::run(args),
        Command::Compare(args) => compare::run(args),
        Command::Gen(args) => gen::run(args),
        Command::Plot(args) => plot::run(args),
        Command::Explore(args) => explore::run(args),
        Command::Fmt(args) => fmt::run(args),
        Command::Completions(args) => completions::run(args),
        Command::Man(args) => man::run(args),
        Command::Lsp(args) => lsp::run(args),
    };
    exit.into()
}
