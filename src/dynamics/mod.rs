//! The paper's control laws as vector fields: one file per robot kind.
pub mod grid;
