//! `navsim completions SHELL`: the shell's completion script on stdout.

use clap::{Arg, Command, CommandFactory, ValueHint};
use clap_complete::Shell;

use super::{Cli, Exit};

#[derive(Debug, clap::Args)]
#[command(after_help = "\
Install (each shell's usual place; open a new shell afterwards):
  bash        navsim completions bash > ~/.local/share/bash-completion/completions/navsim
  zsh         navsim completions zsh > ~/.zfunc/_navsim   # with fpath+=(~/.zfunc) before compinit
  fish        navsim completions fish > ~/.config/fish/completions/navsim.fish
  elvish      navsim completions elvish >> ~/.config/elvish/rc.elv
  powershell  navsim completions powershell >> $PROFILE")]
pub(super) struct CompletionsArgs {
    /// The shell to complete in.
    #[arg(value_enum)]
    shell: Shell,
}

pub(super) fn run(args: CompletionsArgs) -> Exit {
    let mut command = with_path_hints(Cli::command());
    let mut script = Vec::new();
    clap_complete::generate(args.shell, &mut command, "navsim", &mut script);
    super::print_stdout(&String::from_utf8_lossy(&script));
    Exit::Success
}

/// `command` with every argument whose value is named `PATH`, `DIR`, or
/// `FILE`, `PATH|-` or `OUT.…` completed as paths (files or directories,
/// directories, files), so the shells
/// offer `.nav` files and output directories. The value names are the
/// convention every subcommand already follows, so a new one is covered
/// without writing hints into each.
fn with_path_hints(command: Command) -> Command {
    command
        .mut_args(|arg| match path_hint(&arg) {
            Some(hint) => arg.value_hint(hint),
            None => arg,
        })
        .mut_subcommands(with_path_hints)
}

fn path_hint(arg: &Arg) -> Option<ValueHint> {
    // clap hints every `PathBuf` argument as any path; the name says which.
    if !matches!(
        arg.get_value_hint(),
        ValueHint::AnyPath | ValueHint::Unknown
    ) {
        return None;
    }
    let names = arg.get_value_names()?;
    names.iter().find_map(|name| match name.as_str() {
        "PATH" => Some(ValueHint::AnyPath),
        "DIR" => Some(ValueHint::DirPath),
        name if ["FILE", "PATH|", "OUT."]
            .iter()
            .any(|p| name.starts_with(p)) =>
        {
            Some(ValueHint::FilePath)
        }
        _ => None,
    })
}
