//! `--set NAME=VALUE`, shared by every subcommand that compiles a file.

use super::Exit;
use crate::model::{self, CompileOptions, Diagnostics};

#[derive(Debug, Clone, Default, clap::Args)]
pub(super) struct SetArgs {
    /// Override a top-level `let`, a swept name or a scenario property in
    /// every scenario (d_max=2, solver.dt=0.001, robot.speed=0.5); repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub sets: Vec<String>,
}

impl SetArgs {
    /// The compile options; a malformed `--set` is printed and is a usage
    /// error.
    pub(super) fn options(&self) -> Result<CompileOptions, Exit> {
        CompileOptions::with_overrides(&self.sets).map_err(|diagnostics| {
            model::eprint_diagnostics(&diagnostics);
            Exit::Usage
        })
    }
}

/// The exit status for a file that did not compile: a `--set` that does
/// not fit it is a usage error (as in `batch`), anything else invalid input.
pub(super) fn exit_for(diagnostics: &Diagnostics) -> Exit {
    if diagnostics.name() == model::OVERRIDES_SOURCE_NAME {
        Exit::Usage
    } else {
        Exit::Invalid
    }
}
