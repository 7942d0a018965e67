//! Number formats shared by the panels: the crate's one formatter.

pub use crate::number::sci;
