//! Random token sequences and random bytes: the compiler never panics and
//! always answers with a model or with diagnostics whose spans are valid.

use proptest::prelude::*;

use super::assert_spans_valid;
use navsim::model;

const TOKENS: &[&str] = &[
    "scenario",
    "\"a\"",
    "\"b\"",
    "{",
    "}",
    "(",
    ")",
    "[",
    "]",
    ",",
    ";",
    "=",
    "..",
    "+",
    "-",
    "*",
    "/",
    "^",
    "robot",
    "point_mass",
    "rp_arm",
    "target",
    "center",
    "radius",
    "start",
    "speed",
    "link",
    "max_extension",
    "ellipse",
    "circle",
    "axes",
    "angle",
    "d_max",
    "workspace",
    "min",
    "max",
    "solver",
    "rk4",
    "dopri5",
    "dt",
    "t_max",
    "tolerance",
    "rtol",
    "atol",
    "let",
    "for",
    "in",
    "sweep",
    "step",
    "i",
    "x",
    "pi",
    "sqrt",
    "atan2",
    "0",
    "1",
    "2.5",
    "-3",
    "1e-3",
    "1e400",
    "30deg",
    "0.5rad",
    "0..3",
    "#c\n",
    "\n",
    "\"",
    "é",
];

fn check(bytes: &[u8]) {
    match model::compile("random.nav", bytes) {
        Ok(compiled) => assert_spans_valid(&compiled.warnings),
        Err(diagnostics) => {
            assert!(!diagnostics.is_empty());
            assert_spans_valid(&diagnostics);
            // Rendering must not panic either.
            let _ = model::render_plain(&diagnostics);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn random_token_sequences_never_panic(tokens in prop::collection::vec(prop::sample::select(TOKENS), 0..80)) {
        check(tokens.join(" ").as_bytes());
    }

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..200)) {
        check(&bytes);
    }

    #[test]
    fn mutated_examples_never_panic(cut in 0usize..2000, insert in prop::sample::select(TOKENS)) {
        let source = std::fs::read_to_string("examples/fig1.nav").expect("fig1 exists");
        let mut cut = cut.min(source.len());
        while !source.is_char_boundary(cut) {
            cut -= 1;
        }
        let mutated = format!("{}{insert}{}", &source[..cut], &source[cut..]);
        check(mutated.as_bytes());
    }
}
