//! `navsim plot`: draw a publication-style figure of a run, as SVG or PNG.

use std::path::PathBuf;

use super::overrides::{exit_for, LawArgs, SetArgs};
use super::Exit;
use crate::atomic_file::write_atomically;
use crate::model::{self, Scenario};
use crate::plot::Format;

#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  navsim plot examples/fig1.nav -o fig1.svg\n  navsim plot examples/trap.nav -o trap.png\n  navsim plot sweeps.nav --scenario 'fig1[d_max=2]' -o fig1_d2.svg"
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
    #[command(flatten)]
    overrides: SetArgs,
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
    let options = match args.law.options(&args.overrides) {
        Ok(options) => options,
        Err(exit) => return exit,
    };
    let compiled = match model::compile_with(&name, &bytes, &options) {
        Ok(compiled) => compiled,
        Err(diagnostics) => {
            model::eprint_diagnostics(&diagnostics);
            return exit_for(&diagnostics);
        }
    };
    if !compiled.warnings.is_empty() {
        model::eprint_diagnostics(&compiled.warnings);
    }
    let scenario = match choose(&compiled.file.scenarios, args.scenario.as_deref()) {
        Ok(scenario) => scenario,
        Err(message) => {
            eprintln!("navsim plot: {name}: {message}");
            return Exit::Usage;
        }
    };
    let figure = match crate::plot::plot(scenario, format) {
        Ok(figure) => figure,
        Err(message) => {
            eprintln!("navsim plot: cannot draw {}: {message}", scenario.name);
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
    eprintln!(
        "navsim plot: {}: {}; wrote {}",
        scenario.name,
        figure.summary.outcome,
        args.output.display()
    );
    Exit::Success
}

/// The scenario named `wanted`, or the only one of the file.
fn choose<'a>(scenarios: &'a [Scenario], wanted: Option<&str>) -> Result<&'a Scenario, String> {
    let names: Vec<&str> = scenarios.iter().map(|s| s.name.as_str()).collect();
    match (wanted, scenarios) {
        (None, [only]) => Ok(only),
        (None, _) => Err(format!(
            "it holds {} scenarios ({}); pick one with --scenario",
            scenarios.len(),
            names.join(", ")
        )),
        (Some(wanted), _) => scenarios
            .iter()
            .find(|scenario| scenario.name == wanted)
            .ok_or_else(|| match model::closest_name(wanted, &names) {
                Some(close) => format!("no scenario `{wanted}`; did you mean `{close}`?"),
                None => format!("no scenario `{wanted}`; it has {}", names.join(", ")),
            }),
    }
}
