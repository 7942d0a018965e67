//! navsim: planar robot motion planning with the Lyapunov-based control laws
//! of Prasad, Sharma and Vanualailai.
//!
//! Data flows one way through the stages, each a module with one job:
//!
//! ```text
//! syntax   (pest grammar, and a hand-written reader of it for speed → syntax tree with byte spans)
//!   → model    (name resolution, constant evaluation, validation → typed Scenario, diagnostics)
//!   → dynamics (the paper's control laws as vector fields)
//!   → planning (the geometric facts a law is measured against: the shortest path)
//!   → solver   (integrators, events, outcomes, Lyapunov audit, observers)
//!   → front-ends: cli, tui, batch, gen, plot, explore, lsp (the language server)
//! ```
//!
//! [`atomic_file`] is the one output helper the front-ends share, and
//! [`watch`] the one way they follow files for `--watch`.
//!
//! No stage reaches back: the solver never sees syntax, the front-ends never
//! evaluate the control law themselves.

pub mod atomic_file;
pub mod batch;
pub mod cli;
pub mod dynamics;
pub mod explore;
pub mod format;
pub mod gen;
pub mod lsp;
pub mod model;
pub mod number;
pub mod planning;
pub mod plot;
pub mod solver;
pub mod syntax;
pub mod tui;
pub mod watch;
