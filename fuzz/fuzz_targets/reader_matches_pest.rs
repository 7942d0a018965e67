//! Arbitrary text through the hand-written reader and through pest: when the
//! reader builds a tree, it must be the tree pest builds (see
//! `src/syntax/reader.rs`). A panic is a disagreement or a reader bug.

#![no_main]

use std::num::NonZeroUsize;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|bytes: &[u8]| {
    pest::set_call_limit(NonZeroUsize::new(10_000_000));
    if let Ok(source) = std::str::from_utf8(bytes) {
        navsim::syntax::assert_reader_agrees_with_pest(source);
    }
});
