//! `navsim check FILE…`: compile files and report every diagnostic.

use std::path::PathBuf;

use super::overrides::{exit_for, SetArgs};
use super::Exit;
use crate::model;

#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// Scenario files to check; `-` reads standard input.
    #[arg(required = true, value_name = "FILE")]
    files: Vec<PathBuf>,
    /// Treat warnings as errors (exit 1 when any file has one).
    #[arg(long)]
    deny_warnings: bool,
    #[command(flatten)]
    overrides: SetArgs,
}

pub fn run(args: CheckArgs) -> Exit {
    let options = match args.overrides.options() {
        Ok(options) => options,
        Err(exit) => return exit,
    };
    let mut exit = Exit::Success;
    for path in &args.files {
        let (name, bytes) = match read_input(path) {
            Ok(input) => input,
            Err(message) => {
                eprintln!("navsim: {message}");
                return Exit::Usage;
            }
        };
        match model::compile_with(&name, &bytes, &options) {
            Ok(compiled) => {
                model::eprint_diagnostics(&compiled.warnings);
                if args.deny_warnings && !compiled.warnings.is_empty() {
                    exit = Exit::Invalid;
                }
            }
            Err(diagnostics) => {
                model::eprint_diagnostics(&diagnostics);
                if exit != Exit::Usage {
                    exit = exit_for(&diagnostics);
                }
            }
        }
    }
    exit
}

/// Reads and compiles one file for a subcommand, printing its diagnostics
/// and warnings as `check` does; the error is the exit status to return.
pub(super) fn load(path: &std::path::Path, overrides: &SetArgs) -> Result<model::Compiled, Exit> {
    let options = overrides.options()?;
    let (name, bytes) = read_input(path).map_err(|message| {
        eprintln!("navsim: {message}");
        Exit::Usage
    })?;
    match model::compile_with(&name, &bytes, &options) {
        Ok(compiled) => {
            model::eprint_diagnostics(&compiled.warnings);
            Ok(compiled)
        }
        Err(diagnostics) => {
            model::eprint_diagnostics(&diagnostics);
            Err(exit_for(&diagnostics))
        }
    }
}

/// Reads a file, or standard input for `-`; the name is what diagnostics
/// call it.
pub(super) fn read_input(path: &std::path::Path) -> Result<(String, Vec<u8>), String> {
    if path.as_os_str() == "-" {
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(&mut std::io::stdin(), &mut bytes)
            .map_err(|e| format!("cannot read standard input: {e}"))?;
        return Ok(("<stdin>".to_owned(), bytes));
    }
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    Ok((path.display().to_string(), bytes))
}
