//! The validated scenario model and the compiler that produces it.

mod scenario;

pub use scenario::*;
