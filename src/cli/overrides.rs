//! `--set NAME=VALUE` and `--law SPEC`, shared by the subcommands that
//! compile a file.

use super::Exit;
use crate::model::{self, CompileOptions, Diagnostics, Law};
use crate::tui::Theme;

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

/// The help of every `--law`: what SPEC is, and the laws.
pub(super) const LAW_HELP: &str = "Run this law instead of each scenario's own: a `law` block \
    without the keyword, e.g. paper, 'paper { turn = \"gradient\" }', apf, 'apf { eta = 2 }', \
    cbf, navigation";

/// The most laws one run or figure overlays: as many as both the figure's
/// and the terminal's palettes tell apart.
const MAX_LAWS: usize = if crate::plot::MAX_LAWS < Theme::MAX_LAWS {
    crate::plot::MAX_LAWS
} else {
    Theme::MAX_LAWS
};

#[derive(Debug, Clone, Default, clap::Args)]
pub(super) struct LawArgs {
    #[arg(long = "law", value_name = "SPEC", help = LAW_HELP)]
    pub laws: Vec<String>,
}

impl LawArgs {
    /// The compile options of `sets`, once per law asked for (each run
    /// overlays the others), or once with each scenario's own law.
    pub(super) fn each_options(&self, sets: &SetArgs) -> Result<Vec<CompileOptions>, Exit> {
        if self.laws.len() > MAX_LAWS {
            eprintln!(
                "navsim: --law is given {} times: at most {MAX_LAWS} laws are told apart by colour",
                self.laws.len()
            );
            return Err(Exit::Usage);
        }
        let sets = sets.options()?;
        if self.laws.is_empty() {
            return Ok(vec![sets]);
        }
        // Collected before the first failure stops it: every bad spec is
        // reported, not just the first.
        let each: Vec<Result<CompileOptions, Exit>> = self
            .laws
            .iter()
            .map(|law| with_law(sets.clone(), law))
            .collect();
        let each = each.into_iter().collect::<Result<Vec<_>, Exit>>()?;
        self.refuse_the_same_law_twice()?;
        Ok(each)
    }

    /// Two `--law` naming one law (`cbf` and `'cbf { gamma = 1 }'`) would
    /// run and draw it twice: a usage error, as in `compare`. Called once
    /// every spec is known to be a law.
    fn refuse_the_same_law_twice(&self) -> Result<(), Exit> {
        let laws: Vec<Law> = self
            .laws
            .iter()
            .filter_map(|spec| model::parse_law(spec).ok())
            .collect();
        match laws
            .iter()
            .enumerate()
            .find(|(i, law)| laws[..*i].contains(law))
        {
            Some((_, law)) => {
                eprintln!("navsim: --law {law} is given twice");
                Err(Exit::Usage)
            }
            None => Ok(()),
        }
    }
}

/// `options` with the law `spec`; a bad spec is printed and is a usage error.
pub(super) fn with_law(options: CompileOptions, spec: &str) -> Result<CompileOptions, Exit> {
    options.with_law(spec).map_err(|diagnostics| {
        model::eprint_diagnostics(&diagnostics);
        Exit::Usage
    })
}

/// The exit status for a file that did not compile: a `--set` or `--law`
/// that does not fit it is a usage error (as in `batch`), anything else
/// invalid input.
pub(super) fn exit_for(diagnostics: &Diagnostics) -> Exit {
    if [model::OVERRIDES_SOURCE_NAME, model::LAW_SOURCE_NAME].contains(&diagnostics.name()) {
        Exit::Usage
    } else {
        Exit::Invalid
    }
}
