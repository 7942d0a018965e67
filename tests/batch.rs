//! Integration tests of `navsim gen`, `navsim batch` and `navsim plot`.

#[path = "batch/gen.rs"]
mod gen;
#[path = "batch/support.rs"]
mod support;
