//! The pest grammar (`grammar/navsim.pest`) and the syntax tree with spans.
