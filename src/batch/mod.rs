//! `navsim batch`: many runs in parallel, tabulated.

mod atomic;

pub use atomic::{write_atomically, AtomicFile};
