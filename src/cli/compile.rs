//! `navsim compile FILE [--scenario NAME] [--format json|yaml]`: print the
//! validated model, for scripts and for users' own snapshot tests.

use std::path::PathBuf;

use super::check::load;
use super::overrides::SetArgs;
use super::Exit;
use crate::model::{self, ScenarioFile};

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    Json,
    Yaml,
}

#[derive(Debug, clap::Args)]
pub(super) struct CompileArgs {
    /// The scenario file; `-` reads standard input.
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// Print only the scenario (or sweep instance) of this name.
    #[arg(long, value_name = "NAME")]
    scenario: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value = "json")]
    format: Format,
    #[command(flatten)]
    overrides: SetArgs,
}

pub(super) fn run(args: CompileArgs) -> Exit {
    let compiled = match load(&args.file, &args.overrides) {
        Ok(compiled) => compiled,
        Err(exit) => return exit,
    };
    let mut file = compiled.file;
    if let Some(wanted) = &args.scenario {
        match select(file, wanted) {
            Ok(selected) => file = selected,
            Err(message) => {
                eprintln!("navsim: {message}");
                return Exit::Usage;
            }
        }
    }
    let text = match args.format {
        Format::Json => serde_json::to_string_pretty(&file)
            .map(|t| t + "\n")
            .map_err(|e| e.to_string()),
        Format::Yaml => serde_norway::to_string(&file).map_err(|e| e.to_string()),
    };
    match text {
        Ok(text) => {
            super::print_stdout(&text);
            Exit::Success
        }
        Err(e) => {
            eprintln!("navsim: cannot serialise the model: {e}");
            Exit::Usage
        }
    }
}

/// Keeps the scenario named `wanted`, or every instance of the swept
/// scenario of that name.
fn select(file: ScenarioFile, wanted: &str) -> Result<ScenarioFile, String> {
    let names: Vec<String> = file.scenarios.iter().map(|s| s.name.clone()).collect();
    let scenarios: Vec<_> = file
        .scenarios
        .into_iter()
        .filter(|s| s.name == wanted || s.name.split('[').next() == Some(wanted))
        .collect();
    if scenarios.is_empty() {
        let bases: Vec<&str> = names
            .iter()
            .map(|n| n.split('[').next().unwrap_or(n))
            .collect();
        let hint = match model::closest_name(wanted, &bases) {
            Some(close) => format!(" (did you mean \"{close}\"?)"),
            None => format!(" (it has {})", bases.join(", ")),
        };
        return Err(format!("the file has no scenario \"{wanted}\"{hint}"));
    }
    Ok(ScenarioFile { scenarios })
}
