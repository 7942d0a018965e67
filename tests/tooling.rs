//! The language's tooling, end to end: the language server driven over
//! JSON-RPC, and the editor files under `editors/`.

#[path = "tooling/editors.rs"]
mod editors;
#[path = "tooling/lsp.rs"]
mod lsp;
