//! The navigation laws, one file each, each stating its formula with its
//! citation: [`paper`] (the paper's law, eq. (2)–(5)), `apf` (Khatib's
//! potential field), `cbf` (a control-barrier-function safety filter) and
//! `navigation` (the Rimon–Koditschek navigation function). `docs/laws.md`
//! compares them.

pub mod paper;
