//! Scale and hardening: the spatial index against the plain obstacle sum,
//! inputs at the edges of f64, fuzz regressions, and a soak of random
//! scenarios. Every run here must end in one defined outcome, without a
//! panic, a hang or a NaN.

#[path = "hardening/edges.rs"]
mod edges;
#[path = "hardening/index.rs"]
mod index;
#[path = "hardening/regressions.rs"]
mod regressions;
#[path = "hardening/soak.rs"]
mod soak;
#[path = "hardening/support.rs"]
mod support;
