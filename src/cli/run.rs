//! `navsim run FILE [--scenario NAME] [--headless] [--trajectory PATH|-]
//! [--every N] [--format text|json]`.
//!
//! [`run`] compiles the file, picks the scenario, then [`choose_mode`]
//! decides between the live terminal view and a headless run that prints
//! the summary. Exit codes: 0 converged, 1 invalid input, 2 usage or I/O
//! error, 3 ran but did not converge.

use std::fs::File;
use std::io::{self, IsTerminal, Write};
use std::path::PathBuf;

use super::check::read_input;
use super::Exit;
use crate::model::{self, Scenario};
use crate::solver::{simulate, Summary, TrajectoryCsv};

#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The scenario file; `-` reads standard input.
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// Which scenario of the file to run (required when it has several).
    #[arg(long, value_name = "NAME")]
    scenario: Option<String>,
    /// Never open the terminal view, even on a terminal.
    #[arg(long)]
    headless: bool,
    /// Write the trajectory as CSV to PATH, or to standard output with `-`
    /// (the summary then goes to standard error).
    #[arg(long, value_name = "PATH|-")]
    trajectory: Option<PathBuf>,
    /// Write every N-th step to the trajectory (events and the last state always).
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    every: u64,
    /// How to print the summary.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    Text,
    Json,
}

/// How a run is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// The live terminal view.
    Interactive,
    /// Simulate, print the summary, exit.
    Headless,
}

/// Interactive only on a terminal, without `--headless`, and when standard
/// output is not carrying the trajectory.
pub fn choose_mode(headless: bool, trajectory_to_stdout: bool, stdout_is_terminal: bool) -> Mode {
    if headless || trajectory_to_stdout || !stdout_is_terminal {
        Mode::Headless
    } else {
        Mode::Interactive
    }
}

pub fn run(args: RunArgs) -> Exit {
    let to_stdout = args
        .trajectory
        .as_deref()
        .is_some_and(|p| p.as_os_str() == "-");
    let mode = choose_mode(args.headless, to_stdout, io::stdout().is_terminal());
    // Compiled before the terminal view opens, so diagnostics print normally.
    let (name, mut scenarios, index, warnings) = match load(&args, mode) {
        Ok(loaded) => loaded,
        Err(exit) => return exit,
    };
    match mode {
        Mode::Headless => headless(&args, &scenarios.swap_remove(index)),
        Mode::Interactive => interactive(&name, scenarios, index, &warnings),
    }
}

/// The live view of every scenario of the file, starting with `first`;
/// the view shows the `warnings` too, which it would otherwise hide.
fn interactive(
    name: &str,
    scenarios: Vec<Scenario>,
    first: usize,
    warnings: &model::Diagnostics,
) -> Exit {
    match crate::tui::run(name, scenarios, first, warnings) {
        Ok(()) => Exit::Success,
        Err(error) => {
            eprintln!("navsim: the terminal view failed: {error}");
            Exit::Usage
        }
    }
}

/// Compiles the file and selects the scenario, reporting problems the way
/// `navsim check` does. The terminal view shows every scenario (`Tab`
/// switches), so it needs no `--scenario` to start.
type Loaded = (String, Vec<Scenario>, usize, model::Diagnostics);

fn load(args: &RunArgs, mode: Mode) -> Result<Loaded, Exit> {
    let (name, bytes) = read_input(&args.file).map_err(|message| {
        eprintln!("navsim: {message}");
        Exit::Usage
    })?;
    let compiled = model::compile(&name, &bytes).map_err(|diagnostics| {
        model::eprint_diagnostics(&diagnostics);
        Exit::Invalid
    })?;
    model::eprint_diagnostics(&compiled.warnings);
    let scenarios = compiled.file.scenarios;
    let names: Vec<&str> = scenarios.iter().map(|s| s.name.as_str()).collect();
    let index = match &args.scenario {
        Some(wanted) => names.iter().position(|n| n == wanted).ok_or_else(|| {
            let hint = model::closest_name(wanted, &names)
                .map(|n| format!(" (did you mean \"{n}\"?)"))
                .unwrap_or_default();
            eprintln!(
                "navsim: {name} has no scenario \"{wanted}\"{hint}; it has: {}",
                names.join(", ")
            );
            Exit::Usage
        })?,
        None if names.len() == 1 || (mode == Mode::Interactive && !names.is_empty()) => 0,
        None if names.is_empty() => {
            eprintln!("navsim: {name} declares no scenario");
            return Err(Exit::Invalid);
        }
        None => {
            eprintln!(
                "navsim: {name} has {} scenarios; choose one with --scenario NAME: {}",
                names.len(),
                names.join(", ")
            );
            return Err(Exit::Usage);
        }
    };
    Ok((name, scenarios, index, compiled.warnings))
}

fn headless(args: &RunArgs, scenario: &Scenario) -> Exit {
    let summary = match &args.trajectory {
        None => simulate(scenario, &mut ()),
        Some(path) if path.as_os_str() == "-" => {
            match simulate_to_csv(scenario, io::stdout().lock(), args.every) {
                Ok(summary) => summary,
                Err(error) => return io_error("standard output", &error),
            }
        }
        Some(path) => {
            let file = match File::create(path) {
                Ok(file) => file,
                Err(error) => return io_error(&path.display().to_string(), &error),
            };
            match simulate_to_csv(scenario, file, args.every) {
                Ok(summary) => summary,
                Err(error) => return io_error(&path.display().to_string(), &error),
            }
        }
    };
    let report = match args.format {
        Format::Text => summary.to_string(),
        Format::Json => match serde_json::to_string_pretty(&summary) {
            Ok(json) => json + "\n",
            Err(error) => {
                eprintln!("navsim: cannot write the summary as JSON: {error}");
                return Exit::Usage;
            }
        },
    };
    let written = if args
        .trajectory
        .as_deref()
        .is_some_and(|p| p.as_os_str() == "-")
    {
        io::stderr().write_all(report.as_bytes())
    } else {
        io::stdout().write_all(report.as_bytes())
    };
    if let Err(error) = written {
        if error.kind() != io::ErrorKind::BrokenPipe {
            return io_error("the summary", &error);
        }
    }
    if summary.outcome.is_converged() {
        Exit::Success
    } else {
        Exit::NotConverged
    }
}

fn simulate_to_csv(scenario: &Scenario, out: impl Write, every: u64) -> io::Result<Summary> {
    let mut csv = TrajectoryCsv::new(out, every);
    let summary = simulate(scenario, &mut csv);
    csv.close()?;
    Ok(summary)
}

fn io_error(what: &str, error: &io::Error) -> Exit {
    eprintln!("navsim: cannot write {what}: {error}");
    Exit::Usage
}
