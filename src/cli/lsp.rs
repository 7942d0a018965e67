//! `navsim lsp`: the language server, over standard input and output.

use super::Exit;

#[derive(Debug, clap::Args)]
#[command(after_help = "\
Speaks the Language Server Protocol on stdin/stdout; an editor starts it (see editors/README.md).
Exit status: 0 after a `shutdown` then `exit`, 1 after an `exit` without `shutdown` (as the
protocol asks), 2 if the server cannot start.")]
pub(super) struct LspArgs {
    /// Accepted for editors that pass it (VS Code's client does): stdio is the only transport.
    #[arg(long)]
    stdio: bool,
}

pub(super) fn run(_args: LspArgs) -> Exit {
    match crate::lsp::serve_stdio() {
        Ok(true) => Exit::Success,
        Ok(false) => Exit::Invalid,
        Err(error) => {
            eprintln!("navsim lsp: {error}");
            Exit::Usage
        }
    }
}
