//! The `navsim` command line: one file per subcommand, each owning its
//! arguments and returning an [`Exit`] status.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Exit statuses shared by every subcommand.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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
    after_help = "Examples:\n  navsim check examples/*.nav\n  navsim compile examples/fig1.nav --format yaml\n  navsim run examples/fig1.nav"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {}

pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {}
}
