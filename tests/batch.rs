//! Integration tests of `navsim gen`, `navsim batch` and `navsim plot`.

#[path = "batch/compare.rs"]
mod compare;
#[path = "batch/gen.rs"]
mod gen;
#[path = "batch/plot.rs"]
mod plot;
#[path = "batch/run.rs"]
mod run;
#[path = "batch/support.rs"]
mod support;
