//! Integration tests of the language's tooling: `navsim fmt`, completions
//! and manual pages.

#[path = "tooling/cli.rs"]
mod cli;
#[path = "tooling/fmt.rs"]
mod fmt;
// The helpers `tests/batch.rs` runs the binary with; not all are used here.
#[allow(dead_code)]
#[path = "batch/support.rs"]
mod support;
