//! `navsim plot`: draw a publication-style figure of a run, as SVG or PNG.

use std::path::PathBuf;

use super::overrides::{exit_for, LawArgs, SetArgs};
use super::Exit;
use crate::atomic_file::write_atomically;
use crate::model::{self, CompileOptions, Scenario};
use crate::plot::Format;

#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  navsim plot examples/fig1.nav -o fig1.svg\n  navsim plot examples/trap.nav -o trap.png\n  navsim plot sweeps.nav --scenario 'fig1[d_max=2]' -o fig1_d2.svg\n  navsim plot examples/fig1.nav --law paper --law apf --law cbf -o laws.svg"
)]
pub(super) struct PlotArgs {
    /// The scenario file (- for stdin).
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// Which scenario of the file to draw (required when it holds several).
    #[arg(long, value_name = "NAME")]
    scenario: Option<String>,
    /// Where to write the figure; its extension picks the format: `.svg` or `.png`.
    #[arg(short = 'o', long = "output", value_name = "OUT.svg|OUT.png")]
    output: PathBuf,
    /// Draw the shortest collision-free path (dashed); always drawn when
    /// several --law are overlaid.
    #[arg(long)]
    shortest_path: bool,
    #[command(flatten)]
    overrides: SetArgs,
    /// Repeat --law to overlay several laws' paths, one colour each.
    #[command(flatten)]
    law: LawArgs,
}

pub(super) fn run(args: PlotArgs) -> Exit {
    let format = match Format::from_path(&args.output) {
        Ok(format) => format,
        Err(message) => {
            eprintln!("navsim plot: {}: {message}", args.output.display());
            return Exit::Usage;
        }
    };
    let (name, bytes) = match super::check::read_input(&args.file) {
        Ok(input) => input,
        Err(message) => {
            eprintln!("navsim plot: {message}");
            return Exit::Usage;
        }
    };
    let scenarios = match args.law.each_options(&args.overrides).and_then(|each| {
        each.iter()
            .enumerate()
            .map(|(index, options)| {
                // The laws change nothing else: the file's warnings once.
                compile_scenario(&name, &bytes, options, args.scenario.as_deref(), index == 0)
            })
            .collect::<Result<Vec<Scenario>, Exit>>()
    }) {
        Ok(scenarios) => scenarios,
        Err(exit) => return exit,
    };
    let overlaid = scenarios.len() > 1;
    let figure = match crate::plot::plot_laws(&scenarios, args.shortest_path || overlaid, format) {
        Ok(figure) => figure,
        Err(message) => {
            eprintln!("navsim plot: cannot draw {}: {message}", scenarios[0].name);
            return Exit::Usage;
        }
    };
    if let Err(error) = write_atomically(&args.output, &figure.bytes) {
        eprintln!(
            "navsim plot: cannot write {}: {error}",
            args.output.display()
        );
        return Exit::Usage;
    }
    for (scenario, summary) in scenarios.iter().zip(&figure.summaries) {
        let law = if overlaid {
            format!(" under {}", scenario.law)
        } else {
            String::new()
        };
        eprintln!(
            "navsim plot: {}{law}: {}",
            scenario.name, summary.result.outcome
        );
    }
    eprintln!("navsim plot: wrote {}", args.output.display());
    Exit::Success
}

/// The scenario `wanted` (or the only one) of the file compiled with
/// `options`, printing its diagnostics, and its warnings when `warn`.
fn compile_scenario(
    name: &str,
    bytes: &[u8],
    options: &CompileOptions,
    wanted: Option<&str>,
    warn: bool,
) -> Result<Scenario, Exit> {
    let compiled = model::compile_with(name, bytes, options).map_err(|diagnostics| {
        model::eprint_diagnostics(&diagnostics);
        exit_for(&diagnostics)
    })?;
    if warn && !compiled.warnings.is_empty() {
        model::eprint_diagnostics(&compiled.warnings);
    }
    let mut scenarios = compiled.file.scenarios;
    let index = choose(&scenarios, wanted).map_err(|message| {
        eprintln!("navsim plot: {name}: {message}");
        Exit::Usage
    })?;
    Ok(scenarios.swap_remove(index))
}

/// The index of the scenario named `wanted`, or of the only one of the file.
fn choose(scenarios: &[Scenario], wanted: Option<&str>) -> Result<usize, String> {
    let names: Vec<&str> = scenarios.iter().map(|s| s.name.as_str()).collect();
    match (wanted, scenarios) {
        (None, [_]) => Ok(0),
        (None, _) => Err(format!(
            "it holds {} scenarios ({}); pick one with --scenario",
            scenarios.len(),
            names.join(", ")
        )),
        (Some(wanted), _) => names
            .iter()
            .position(|name| *name == wanted)
            .ok_or_else(|| match model::closest_name(wanted, &names) {
                Some(close) => format!("no scenario `{wanted}`; did you mean `{close}`?"),
                None => format!("no scenario `{wanted}`; it has {}", names.join(", ")),
            }),
    }
}
