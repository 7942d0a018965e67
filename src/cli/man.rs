//! `navsim man DIR`: one roff manual page per subcommand.

use std::path::{Path, PathBuf};

use clap::{Command, CommandFactory};

use super::{Cli, Exit};
use crate::atomic_file::write_atomically;

#[derive(Debug, clap::Args)]
#[command(after_help = "\
Writes navsim.1 and navsim-SUBCOMMAND.1 for each subcommand into DIR (created if missing).

Install:
  navsim man ~/.local/share/man/man1 && man navsim-fmt")]
pub(super) struct ManArgs {
    /// The directory to write the pages into.
    #[arg(value_name = "DIR")]
    dir: PathBuf,
}

pub(super) fn run(args: ManArgs) -> Exit {
    let mut command = Cli::command().disable_help_subcommand(true);
    command.build();
    if let Err(error) = std::fs::create_dir_all(&args.dir) {
        eprintln!("navsim man: cannot create {}: {error}", args.dir.display());
        return Exit::Usage;
    }
    match write_pages(&command, &args.dir) {
        Ok(count) => {
            eprintln!("navsim man: wrote {count} pages to {}", args.dir.display());
            Exit::Success
        }
        Err(message) => {
            eprintln!("navsim man: {message}");
            Exit::Usage
        }
    }
}

/// Writes the page of `command` and of each of its subcommands, below it;
/// how many.
fn write_pages(command: &Command, dir: &Path) -> Result<usize, String> {
    let mut count = 0;
    for subcommand in command.get_subcommands().filter(|s| !s.is_hide_set()) {
        count += write_pages(subcommand, dir)?;
    }
    let page = clap_mangen::Man::new(with_usage_as_synopsis(command.clone()));
    let path = dir.join(page.get_filename());
    let mut roff = Vec::new();
    page.render(&mut roff)
        .and_then(|()| write_atomically(&path, &roff))
        .map_err(|error| format!("cannot write {}: {error}", path.display()))?;
    Ok(count + 1)
}

/// `command` with clap's own usage line (what `--help` prints) as its
/// synopsis: clap_mangen's drops the `...` of a repeatable argument
/// (`<PATH>` for `<PATH>...`), so a reader could not tell `fmt` takes
/// several files.
fn with_usage_as_synopsis(mut command: Command) -> Command {
    let usage = command.render_usage().to_string();
    let usage = usage.strip_prefix("Usage: ").unwrap_or(&usage).to_owned();
    command.override_usage(usage)
}
