//! `navsim fmt PATH… [--check] [--diff]`: rewrite scenario files in the
//! canonical layout (docs/language.md, "Formatting").

use std::path::{Path, PathBuf};

use super::Exit;
use crate::atomic_file::write_atomically;
use crate::batch::inputs::{self, Input};
use crate::format::format_source;
use crate::model;

#[derive(Debug, clap::Args)]
#[command(after_help = "\
Files are rewritten in place, each whole or not at all; `-` reads standard input and
writes the formatted text to standard output. A file with a syntax error is left alone
and its diagnostics printed, as `check` prints them. Exit status: 0 all formatted (or,
with --check/--diff, already canonical), 1 some file would change or has a syntax
error, 2 some path unreadable or not a scenario file.

Examples:
  navsim fmt examples/
  navsim fmt --check examples/   # in CI: lists what would change, exit 1 if anything
  navsim fmt --diff scene.nav
  cat scene.nav | navsim fmt -")]
pub(super) struct FmtArgs {
    /// Scenario files, directories (every .nav file below) or - for stdin.
    #[arg(required = true, value_name = "PATH")]
    paths: Vec<PathBuf>,
    /// Write nothing; list the files that would change (exit 1 if any).
    #[arg(long)]
    check: bool,
    /// Write nothing; print a unified diff of what would change (exit 1 if
    /// anything would).
    #[arg(long)]
    diff: bool,
}

impl FmtArgs {
    /// Whether files are only compared, not written.
    fn writes(&self) -> bool {
        !(self.check || self.diff)
    }
}

pub(super) fn run(args: FmtArgs) -> Exit {
    let mut worst = Exit::Success;
    let mut changed = 0;
    let mut files = 0;
    for path in inputs::files(&args.paths) {
        let exit = match path {
            Ok(path) => {
                files += 1;
                format_file(&path, &args, &mut changed)
            }
            Err(missing) => {
                eprintln!("navsim fmt: {missing}");
                Exit::Usage
            }
        };
        worst = worst.max(exit);
    }
    if args.writes() && files > 1 {
        eprintln!("navsim fmt: {changed} of {files} files reformatted");
    }
    worst
}

/// Formats one file (or standard input) as `args` ask; counts it in
/// `changed` when its layout changes.
fn format_file(path: &Path, args: &FmtArgs, changed: &mut usize) -> Exit {
    let Input { name, bytes } = inputs::read(path);
    let bytes = match bytes {
        Ok(bytes) => bytes,
        Err(error) => {
            eprintln!("navsim fmt: cannot read {name}: {error}");
            return Exit::Usage;
        }
    };
    let Some(formatted) = formatted(&name, &bytes) else {
        return Exit::Invalid;
    };
    let stdin = inputs::is_stdin(path);
    if stdin && args.writes() {
        super::print_stdout(&formatted);
        return Exit::Success;
    }
    // `formatted` came from valid UTF-8, so equal bytes mean equal text.
    if formatted.as_bytes() == bytes.as_slice() {
        return Exit::Success;
    }
    *changed += 1;
    if args.writes() {
        return match write_atomically(path, formatted.as_bytes()) {
            Ok(()) => Exit::Success,
            Err(error) => {
                eprintln!("navsim fmt: cannot write {name}: {error}");
                Exit::Usage
            }
        };
    }
    if args.check {
        super::print_stdout(&format!("{name}\n"));
    }
    if args.diff {
        let original = String::from_utf8_lossy(&bytes);
        super::print_stdout(&unified_diff(&name, &original, &formatted));
    }
    Exit::Invalid
}

/// The formatted text of the file `name`, or `None` after printing the
/// diagnostics that keep it from being formatted (a syntax error, text
/// that is not UTF-8 or too large), exactly as `check` prints them.
fn formatted(name: &str, bytes: &[u8]) -> Option<String> {
    let text = std::str::from_utf8(bytes)
        .ok()
        .filter(|_| bytes.len() <= model::MAX_FILE_BYTES);
    if let Some(Ok(formatted)) = text.map(format_source) {
        return Some(formatted);
    }
    match model::compile(name, bytes) {
        Err(diagnostics) => model::eprint_diagnostics(&diagnostics),
        // Unreachable while compiling parses as the formatter does.
        Ok(_) => eprintln!("navsim fmt: cannot format {name}"),
    }
    None
}

/// `--- NAME` / `+++ NAME (formatted)` and the changed hunks, three lines
/// of context around each.
fn unified_diff(name: &str, original: &str, formatted: &str) -> String {
    similar::TextDiff::from_lines(original, formatted)
        .unified_diff()
        .context_radius(3)
        .header(name, &format!("{name} (formatted)"))
        .to_string()
}
