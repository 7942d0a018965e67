//! Integration tests of the language's tooling: `navsim fmt`, completions
//! and manual pages.

#[path = "tooling/cli.rs"]
mod cli;
#[path = "tooling/fmt.rs"]
mod fmt;
