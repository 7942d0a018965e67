//! `navsim run FILE [--scenario NAME] [--headless] [--trajectory PATH|-]
//! [--every N | --every-t DT] [--format text|json]`.
//!
//! [`run`] compiles the file, picks the scenario, then [`choose_mode`]
//! decides between the live terminal view and a headless run that prints
//! the summary. An output flag only a headless run writes (`--trajectory`,
//! `--format`) implies `--headless`; `--every` and `--every-t` thin the
//! trajectory and so need `--trajectory`. Exit codes: 0 converged, 1 invalid
//! input, 2 usage or I/O error, 3 ran but did not converge. `--watch` runs
//! again on every save (see [`watch`]) until Ctrl-C.

mod watch;

use std::fs::File;
use std::io::{self, IsTerminal, Write};
use std::path::PathBuf;

use super::check::read_input;
use super::overrides::{exit_for, LawArgs, SetArgs};
use super::trajectory::TrajectoryCsv;
use super::Exit;
use crate::model::{self, Scenario, SolverSettings};
use crate::number::Sig;
use crate::solver::{simulate, ObstacleNames, Sampling, Summary};

#[derive(Debug, clap::Args)]
pub(super) struct RunArgs {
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
    /// (the summary then goes to standard error). Implies --headless.
    #[arg(long, value_name = "PATH|-")]
    trajectory: Option<PathBuf>,
    /// Write every N-th solver step to the trajectory (events and the last
    /// state always).
    #[arg(long, value_name = "N", requires = "trajectory", value_parser = clap::value_parser!(u64).range(1..))]
    every: Option<u64>,
    /// Write the trajectory at t = 0, DT, 2·DT, … (interpolated with the
    /// solver's dense output), instead of at the solver's steps (events and
    /// the last state always).
    #[arg(long, value_name = "DT", requires = "trajectory", conflicts_with = "every", value_parser = positive_time)]
    every_t: Option<f64>,
    /// How to print the summary (default text). Implies --headless.
    #[arg(long, value_enum)]
    format: Option<Format>,
    #[command(flatten)]
    overrides: SetArgs,
    #[command(flatten)]
    law: LawArgs,
    /// Run again on every save of FILE: the terminal view restarts (a
    /// compile error shows over the last good run); headless prints one
    /// summary per save. Ends with Ctrl-C.
    #[arg(long)]
    watch: bool,
}

/// `--every-t`: a positive, finite time.
fn positive_time(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(dt) if dt.is_finite() && dt > 0.0 => Ok(dt),
        Ok(_) => Err("must be a positive time, e.g. 0.1".to_owned()),
        Err(error) => Err(format!("{error}: expected a number, e.g. 0.1")),
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    Text,
    Json,
}

/// How a run is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Mode {
    /// The live terminal view.
    Interactive,
    /// Simulate, print the summary, exit.
    Headless,
}

/// Interactive only on a terminal, without `--headless`, and when no output
/// only a headless run writes (a trajectory, a summary format) was asked
/// for: such a flag implies `--headless`, never silently does nothing.
pub(super) fn choose_mode(headless: bool, headless_output: bool, stdout_is_terminal: bool) -> Mode {
    if headless || headless_output || !stdout_is_terminal {
        Mode::Headless
    } else {
        Mode::Interactive
    }
}

impl RunArgs {
    fn asks_for_headless_output(&self) -> bool {
        self.trajectory.is_some() || self.format.is_some()
    }

    fn trajectory_to_stdout(&self) -> bool {
        self.trajectory
            .as_deref()
            .is_some_and(|p| p.as_os_str() == "-")
    }

    fn sampling(&self) -> Sampling {
        self.every_t.map_or(Sampling::Steps, Sampling::Uniform)
    }
}

pub(super) fn run(args: RunArgs) -> Exit {
    let mode = choose_mode(
        args.headless,
        args.asks_for_headless_output(),
        io::stdout().is_terminal(),
    );
    if args.watch {
        return watch::run(&args, mode);
    }
    // Compiled before the terminal view opens, so diagnostics print normally.
    let (name, mut laws, index, warnings) = match load(&args, mode) {
        Ok(loaded) => loaded,
        Err(exit) => return exit,
    };
    match mode {
        Mode::Headless => headless_laws(&args, &laws.swap_remove(index), false),
        Mode::Interactive => interactive(&name, laws, index, &warnings),
    }
}

/// The live view of every scenario of the file under each law, starting
/// with `first`; the view shows the `warnings` too, which it would
/// otherwise hide.
fn interactive(
    name: &str,
    laws: Vec<Vec<Scenario>>,
    first: usize,
    warnings: &model::Diagnostics,
) -> Exit {
    // `laws[k]` is scenario `k` under every law: a fleet's robots take the
    // overlays' colours, so it is shown under one law.
    if laws.iter().any(|runs| runs.len() > 1 && runs[0].is_fleet()) {
        eprintln!(
            "navsim: a fleet runs under one law in the terminal view: give one --law at most"
        );
        return Exit::Usage;
    }
    match crate::tui::run(name, laws, first, warnings) {
        Ok(()) => Exit::Success,
        Err(error) => {
            eprintln!("navsim: the terminal view failed: {error}");
            Exit::Usage
        }
    }
}

/// Compiles the file (once per `--law`) and selects the scenario,
/// reporting problems the way `navsim check` does. The terminal view shows
/// every scenario (`Tab` switches), so it needs no `--scenario` to start.
/// The scenarios come as `laws[k]`: scenario `k` under each law.
type Loaded = (String, Vec<Vec<Scenario>>, usize, model::Diagnostics);

fn load(args: &RunArgs, mode: Mode) -> Result<Loaded, Exit> {
    let (name, bytes) = read_input(&args.file).map_err(|message| {
        eprintln!("navsim: {message}");
        Exit::Usage
    })?;
    let each_options = args.law.each_options(&args.overrides)?;
    select(args, mode, name, &bytes, &each_options)
}

/// Compiles `bytes` under each of `each_options` (one per `--law`),
/// printing the diagnostics, and selects the scenario.
fn select(
    args: &RunArgs,
    mode: Mode,
    name: String,
    bytes: &[u8],
    each_options: &[model::CompileOptions],
) -> Result<Loaded, Exit> {
    let (under_each_law, warnings) =
        compile_laws(&name, bytes, each_options).map_err(|diagnostics| {
            model::eprint_diagnostics(&diagnostics);
            exit_for(&diagnostics)
        })?;
    model::eprint_diagnostics(&warnings);
    let Some(scenarios) = under_each_law.first() else {
        return Err(Exit::Usage);
    };
    let names: Vec<&str> = scenarios.iter().map(|s| s.name.as_str()).collect();
    let index = match &args.scenario {
        Some(wanted) => names.iter().position(|n| n == wanted).ok_or_else(|| {
            let hint = model::closest_name(wanted, &names)
                .map(|n| format!(" (did you mean \"{n}\"?)"))
                .unwrap_or_default();
            eprintln!(
                "navsim: {name} has no scenario \"{wanted}\"{hint}; it has: {}",
                listed(&names)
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
                listed(&names)
            );
            if args.format == Some(Format::Json) {
                print_json(&serde_json::json!({ "file": name, "scenarios": names }));
            }
            return Err(Exit::Usage);
        }
    };
    Ok((name, by_scenario(under_each_law), index, warnings))
}

/// The scenarios of `bytes` under each of `each_options`, as `laws[l][k]`
/// (scenario `k` under law `l`), and the file's warnings (a law changes
/// nothing else: once); or the first diagnostics that stop it.
fn compile_laws(
    name: &str,
    bytes: &[u8],
    each_options: &[model::CompileOptions],
) -> Result<(Vec<Vec<Scenario>>, model::Diagnostics), model::Diagnostics> {
    let mut under_each_law = Vec::new();
    let mut warnings = None;
    for options in each_options {
        let compiled = model::compile_with(name, bytes, options)?;
        warnings.get_or_insert(compiled.warnings);
        under_each_law.push(compiled.file.scenarios);
    }
    Ok((
        under_each_law,
        warnings.unwrap_or_else(|| model::Diagnostics::new(name, "".into(), Vec::new())),
    ))
}

/// `laws[l][k]` (scenario `k` under law `l`) regrouped as `[k][l]`.
fn by_scenario(laws: Vec<Vec<Scenario>>) -> Vec<Vec<Scenario>> {
    let count = laws.first().map_or(0, Vec::len);
    let mut each_law: Vec<_> = laws.into_iter().map(Vec::into_iter).collect();
    (0..count)
        .map(|_| each_law.iter_mut().filter_map(Iterator::next).collect())
        .collect()
}

/// At most this many scenario names in a message.
const LISTED_NAMES: usize = 10;

/// `a, b, c` — or the first [`LISTED_NAMES`] and `… and 9990 more`, with
/// where the whole list is.
fn listed(names: &[&str]) -> String {
    if names.len() <= LISTED_NAMES {
        return names.join(", ");
    }
    format!(
        "{}, … and {} more (--format json prints them all)",
        names[..LISTED_NAMES].join(", "),
        names.len() - LISTED_NAMES
    )
}

/// Pretty JSON and a newline on standard output.
fn print_json(value: &impl serde::Serialize) {
    match serde_json::to_string_pretty(value) {
        Ok(json) => super::print_stdout(&format!("{json}\n")),
        Err(error) => eprintln!("navsim: cannot write JSON: {error}"),
    }
}

/// The headless run of one scenario under each law: one law as before;
/// several print one summary each, in `--law` order (text: blocks apart by
/// a blank line; JSON: one object per line), and exit with the worst status.
/// A `stream` of summaries (`--watch`) prints even a lone JSON one on a line.
fn headless_laws(args: &RunArgs, laws: &[Scenario], stream: bool) -> Exit {
    match laws {
        [scenario] if stream => headless(args, scenario, Layout::Streamed),
        [scenario] => headless(args, scenario, Layout::Alone),
        _ if args.trajectory.is_some() => {
            eprintln!(
                "navsim: --trajectory writes one run: give one --law (there are {})",
                laws.len()
            );
            Exit::Usage
        }
        _ => laws
            .iter()
            .enumerate()
            .map(|(index, scenario)| headless(args, scenario, Layout::Overlaid { index }))
            .max()
            .unwrap_or(Exit::Success),
    }
}

/// Where a summary stands among those printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Layout {
    Alone,
    /// One of a stream, one per save (`--watch`).
    Streamed,
    /// The `index`-th of several laws' summaries.
    Overlaid {
        index: usize,
    },
}

fn headless(args: &RunArgs, scenario: &Scenario, layout: Layout) -> Exit {
    if let Some(dt) = args.every_t {
        // A fleet writes a row per robot and instant.
        let rows = scenario.solver.t_max() / dt * scenario.fleet.len().max(1) as f64;
        if rows > SolverSettings::MAX_STEPS as f64 {
            eprintln!(
                "navsim: --every-t {} would write {} rows up to t_max = {}, more than the solver's cap of {} steps; raise --every-t",
                Sig(dt),
                Sig(rows),
                Sig(scenario.solver.t_max()),
                Sig(SolverSettings::MAX_STEPS as f64)
            );
            return Exit::Usage;
        }
    }
    let summary = match &args.trajectory {
        None => simulate(scenario, &mut ()),
        Some(path) if path.as_os_str() == "-" => {
            match simulate_to_csv(scenario, io::stdout().lock(), args) {
                Ok(summary) => summary,
                Err(error) => return io_error("standard output", &error),
            }
        }
        Some(path) => {
            let file = match File::create(path) {
                Ok(file) => file,
                Err(error) => return io_error(&path.display().to_string(), &error),
            };
            match simulate_to_csv(scenario, file, args) {
                Ok(summary) => summary,
                Err(error) => return io_error(&path.display().to_string(), &error),
            }
        }
    };
    let report = match args.format.unwrap_or(Format::Text) {
        Format::Text if matches!(layout, Layout::Overlaid { index } if index > 0) => {
            format!("\n{summary}")
        }
        Format::Text => summary.to_string(),
        Format::Json => match json_of(&summary, layout) {
            Ok(json) => json + "\n",
            Err(error) => {
                eprintln!("navsim: cannot write the summary as JSON: {error}");
                return Exit::Usage;
            }
        },
    };
    let written = if args.trajectory_to_stdout() {
        io::stderr().write_all(report.as_bytes())
    } else {
        io::stdout().write_all(report.as_bytes())
    };
    if let Err(error) = written {
        if error.kind() != io::ErrorKind::BrokenPipe {
            return io_error("the summary", &error);
        }
    }
    if summary.result.outcome.is_converged() {
        Exit::Success
    } else {
        Exit::NotConverged
    }
}

/// A lone summary pretty; one of several, or of a stream, on a line of its own.
fn json_of(summary: &Summary, layout: Layout) -> serde_json::Result<String> {
    match layout {
        Layout::Alone => serde_json::to_string_pretty(summary),
        Layout::Overlaid { .. } | Layout::Streamed => serde_json::to_string(summary),
    }
}

/// A trajectory this long (about 150 MB of CSV) gets a note on stderr while
/// the run goes on.
const ROWS_WORTH_A_NOTE: u64 = 1_000_000;

fn simulate_to_csv(scenario: &Scenario, out: impl Write, args: &RunArgs) -> io::Result<Summary> {
    let names = ObstacleNames::new(scenario);
    let mut csv = TrajectoryCsv::new(out, names, args.every.unwrap_or(1), args.sampling())
        .tell_at_rows(ROWS_WORTH_A_NOTE, |rows| {
            eprintln!(
                "navsim run: the trajectory has reached {rows} rows and the run goes on; \
                 --every N writes every N-th step, --every-t DT one row per DT of time"
            )
        });
    let summary = simulate(scenario, &mut csv);
    csv.close()?;
    Ok(summary)
}

fn io_error(what: &str, error: &io::Error) -> Exit {
    eprintln!("navsim: cannot write {what}: {error}");
    Exit::Usage
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_output_only_a_headless_run_writes_implies_headless() {
        let on_a_terminal = true;
        assert_eq!(choose_mode(false, false, on_a_terminal), Mode::Interactive);
        assert_eq!(choose_mode(false, true, on_a_terminal), Mode::Headless);
        assert_eq!(choose_mode(true, false, on_a_terminal), Mode::Headless);
        assert_eq!(choose_mode(false, false, !on_a_terminal), Mode::Headless);
    }

    #[test]
    fn long_scenario_lists_are_cut_with_a_count() {
        let names: Vec<String> = (0..10_000).map(|i| format!("s[i={i}]")).collect();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        let text = listed(&names);
        assert!(text.len() < 200, "{text}");
        assert!(
            text.ends_with("… and 9990 more (--format json prints them all)"),
            "{text}"
        );
        assert_eq!(listed(&names[..3]), "s[i=0], s[i=1], s[i=2]");
    }
}
