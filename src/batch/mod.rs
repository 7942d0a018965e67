//! `navsim batch`: many runs in parallel, tabulated.
