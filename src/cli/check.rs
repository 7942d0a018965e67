//! `navsim check PATH…`: compile files and report every diagnostic.

use std::path::PathBuf;

use super::overrides::{exit_for, SetArgs};
use super::Exit;
use crate::batch::inputs::{self, Input};
use crate::model;
use crate::number::plural;

#[derive(Debug, clap::Args)]
#[command(after_help = "\
Every path is checked, whatever fails before it. Exit status: the worst of all files,
0 all valid, 1 some file invalid (or has warnings, with --deny-warnings), 2 some path
unreadable or not a scenario file.

Examples:
  navsim check examples/
  navsim check a.nav b.nav --deny-warnings
  navsim gen --count 3 --obstacles 4 --seed 1 --out g && navsim check g --quiet")]
pub(super) struct CheckArgs {
    /// Scenario files, directories (every .nav file below) or - for stdin.
    #[arg(required = true, value_name = "PATH")]
    paths: Vec<PathBuf>,
    /// Treat warnings as errors (exit 1 when any file has one).
    #[arg(long)]
    deny_warnings: bool,
    /// Print nothing for a valid file (by default one line on stdout, such as
    /// `fig1.nav: ok, 1 scenario, 6 obstacles`, terminal or not).
    #[arg(long, short = 'q')]
    quiet: bool,
    #[command(flatten)]
    overrides: SetArgs,
}

pub(super) fn run(args: CheckArgs) -> Exit {
    let options = match args.overrides.options() {
        Ok(options) => options,
        Err(exit) => return exit,
    };
    let mut worst = Exit::Success;
    for input in inputs::each(&args.paths) {
        let exit = match input {
            Ok(input) => check(input, &args, &options),
            Err(missing) => {
                eprintln!("navsim check: {missing}");
                Exit::Usage
            }
        };
        // The exit statuses rank as their codes: the worst is the highest.
        worst = worst.max(exit);
    }
    worst
}

/// Compiles one input, prints its diagnostics (and, unless quiet, its
/// summary line) and says how it went.
fn check(input: Input, args: &CheckArgs, options: &model::CompileOptions) -> Exit {
    let bytes = match input.bytes {
        Ok(bytes) => bytes,
        Err(error) => {
            eprintln!("navsim check: cannot read {}: {error}", input.name);
            return Exit::Usage;
        }
    };
    match model::compile_with(&input.name, &bytes, options) {
        Ok(compiled) => {
            model::eprint_diagnostics(&compiled.warnings);
            if args.deny_warnings && !compiled.warnings.is_empty() {
                return Exit::Invalid;
            }
            if !args.quiet {
                super::print_stdout(&format!("{}: ok, {}\n", input.name, summary(&compiled)));
            }
            Exit::Success
        }
        Err(diagnostics) => {
            model::eprint_diagnostics(&diagnostics);
            exit_for(&diagnostics)
        }
    }
}

/// `1 scenario, 6 obstacles`, `3 scenarios, 4 obstacles each`,
/// `2 scenarios, 1–5 obstacles`, then the warnings if any.
fn summary(compiled: &model::Compiled) -> String {
    let scenarios = &compiled.file.scenarios;
    let counts = scenarios
        .iter()
        .map(|scenario| scenario.obstacles.len() + scenario.walls.len());
    let (fewest, most) = (counts.clone().min().unwrap_or(0), counts.max().unwrap_or(0));
    let obstacles = match (scenarios.len(), fewest == most) {
        (1, _) => plural(most, "obstacle"),
        (_, true) => format!("{} each", plural(most, "obstacle")),
        (_, false) => format!("{fewest}–{most} obstacles"),
    };
    let mut line = format!("{}, {obstacles}", plural(scenarios.len(), "scenario"));
    if !compiled.warnings.is_empty() {
        line += &format!(", {}", plural(compiled.warnings.len(), "warning"));
    }
    line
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

/// Reads a file, or standard input for `-`, with the size limit of
/// [`inputs::read`]; the name is what diagnostics call it.
pub(super) fn read_input(path: &std::path::Path) -> Result<(String, Vec<u8>), String> {
    let Input { name, bytes } = inputs::read(path);
    match bytes {
        Ok(bytes) => Ok((name, bytes)),
        Err(error) => Err(format!("cannot read {name}: {error}")),
    }
}
