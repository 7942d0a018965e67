//! `navsim compile`.

use super::Exit;

#[derive(Debug, clap::Args)]
pub struct CompileArgs {}

pub fn run(_args: CompileArgs) -> Exit {
    eprintln!("navsim compile: not built yet");
    Exit::Usage
}
