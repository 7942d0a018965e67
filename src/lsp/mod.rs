//! `navsim lsp`: a language server for `.nav` files over standard input
//! and output.
//!
//! ```text
//! stdin → transport (framing; malformed payloads answered) → server loop
//!           ├ documents (text, line index, tree parsed on demand)
//!           ├ hover · completion (tokens around the position; schema)
//!           ├ definition · references · symbols (the tree and its names)
//!           └ worker thread: debounced compiles of the newest version
//!                → diagnostics as `navsim check` reports them
//! server loop → transport → stdout
//! ```
//!
//! Built on `lsp-server` (rust-analyzer's synchronous scaffold: message
//! types and crossbeam channels, no async runtime) and `lsp-types`; see
//! docs/tooling.md for why.

mod completion;
mod context;
mod diagnostics;
mod documents;
mod hover;
mod line_index;
mod names;
mod server;
mod symbols;
mod transport;
mod worker;

pub use server::serve;
pub use worker::DEBOUNCE;

/// Serves over standard input and output until `exit`; true when the
/// client shut the server down first.
pub fn serve_stdio() -> std::io::Result<bool> {
    let (incoming, messages) = crossbeam_channel::unbounded();
    let (outgoing, to_write) = crossbeam_channel::unbounded();
    let writer = transport::stdio(incoming, to_write)?;
    let shut_down = serve(&messages, outgoing);
    // Everything is written before the process ends; the reader may still
    // wait on an input the client keeps open, and ends with the process.
    let _ = writer.join();
    Ok(shut_down)
}
