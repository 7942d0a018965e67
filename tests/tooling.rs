//! Integration tests of the language's tooling, end to end: `navsim fmt`,
//! completions and manual pages, the language server driven over JSON-RPC,
//! and the editor files under `editors/`.

#[path = "tooling/cli.rs"]
mod cli;
#[path = "tooling/editors.rs"]
mod editors;
#[path = "tooling/fmt.rs"]
mod fmt;
#[path = "tooling/lsp.rs"]
mod lsp;
// The helpers `tests/batch.rs` runs the binary with; not all are used here.
#[allow(dead_code)]
#[path = "batch/support.rs"]
mod support;
