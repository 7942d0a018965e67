//! The formatter's properties on every example, every fixture and 10 000
//! generated files: idempotent, meaning-preserving (the compiled model is
//! the same, spans aside) and keeping every comment; snapshots of a few
//! formatted files.

use std::path::{Path, PathBuf};

use navsim::batch::{inputs, scenario_hash};
use navsim::format::format_source;
use navsim::gen::{generate, GenSettings, ObstacleCount};
use navsim::model;
use rayon::prelude::*;

/// The `.nav` files below `dir`, sorted, as `check` and `batch` find them.
fn nav_files_below(dir: &Path) -> Vec<PathBuf> {
    inputs::files(&[dir.to_path_buf()])
        .map(|file| file.expect("a scenario file"))
        .collect()
}

fn crate_path(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(relative)
}

/// What compiling says, spans aside: each scenario's name and hash, or
/// the messages of the diagnostics.
fn meaning(source: &str) -> Result<Vec<(String, String)>, Vec<String>> {
    match model::compile("x.nav", source.as_bytes()) {
        Ok(compiled) => Ok(compiled
            .file
            .scenarios
            .iter()
            .map(|scenario| (scenario.name.clone(), scenario_hash(scenario)))
            .collect()),
        Err(diagnostics) => Err(diagnostics
            .items()
            .iter()
            .map(ToString::to_string)
            .collect()),
    }
}

/// The comments of `source` in order, trailing blanks aside: `#` or `//`
/// to the end of the line, outside double quotes (which never span lines).
fn comments(source: &str) -> Vec<&str> {
    let mut found = Vec::new();
    for line in source.lines() {
        let mut quoted = false;
        let bytes = line.as_bytes();
        for (at, &byte) in bytes.iter().enumerate() {
            match byte {
                b'"' => quoted = !quoted,
                b'#' if !quoted => {}
                b'/' if !quoted && bytes.get(at + 1) == Some(&b'/') => {}
                _ => continue,
            }
            if byte != b'"' {
                found.push(line[at..].trim_end());
                break;
            }
        }
    }
    found
}

fn assert_formats_faithfully(name: &str, source: &str) -> String {
    let once = format_source(source).unwrap_or_else(|_| panic!("{name} parses"));
    assert_eq!(
        format_source(&once).as_ref(),
        Ok(&once),
        "{name}: not idempotent"
    );
    assert_eq!(
        meaning(&once),
        meaning(source),
        "{name}: the meaning changed"
    );
    assert_eq!(
        comments(&once),
        comments(source),
        "{name}: comments changed"
    );
    once
}

#[test]
fn every_example_and_fixture_formats_faithfully_and_examples_are_canonical() {
    let mut files = nav_files_below(&crate_path("examples"));
    let examples = files.len();
    files.extend(nav_files_below(&crate_path("tests/fixtures")));
    assert!(examples >= 9 && files.len() > 60, "{} files", files.len());
    let mut formatted = 0;
    for (index, path) in files.iter().enumerate() {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).expect("readable");
        let Ok(source) = std::str::from_utf8(&bytes) else {
            continue;
        };
        if let Err(error) = format_source(source) {
            assert_eq!(
                Err(error),
                navsim::syntax::parse(source).map(|_| ()),
                "{name}"
            );
            continue;
        }
        let once = assert_formats_faithfully(&name, source);
        if index < examples {
            assert_eq!(once, source, "{name} is not in the canonical layout");
        }
        formatted += 1;
    }
    assert!(formatted > 40, "only {formatted} files parsed");
}

/// A tiny deterministic generator (a 64-bit LCG) for the perturbations.
struct Dice(u64);

impl Dice {
    fn roll(&mut self, sides: u64) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 33) % sides
    }
}

/// `text` with every run of blanks outside comments replaced by one to
/// three blanks or tabs, and indentation by any: what the canonical
/// layout does not depend on.
fn shaken(text: &str, dice: &mut Dice) -> String {
    let mut shaken = String::with_capacity(text.len() * 2);
    for line in text.lines() {
        if line.starts_with('#') {
            shaken.push_str(line);
        } else {
            for (index, word) in line.split(' ').filter(|w| !w.is_empty()).enumerate() {
                let blanks = if index == 0 {
                    dice.roll(4)
                } else {
                    1 + dice.roll(3)
                };
                for _ in 0..blanks {
                    shaken.push(if dice.roll(2) == 0 { ' ' } else { '\t' });
                }
                shaken.push_str(word);
            }
        }
        shaken.push('\n');
    }
    shaken
}

#[test]
fn ten_thousand_generated_files_are_canonical_and_come_back_from_any_blanks() {
    let settings = GenSettings {
        count: 10_000,
        seed: 13,
        obstacles: ObstacleCount { min: 0, max: 6 },
        ..GenSettings::default()
    };
    (0..settings.count).into_par_iter().for_each(|index| {
        let generated = generate(&settings, index).expect("generates");
        let text = &generated.text;
        assert_eq!(format_source(text).as_ref(), Ok(text), "gen file {index}");
        let shaken = shaken(text, &mut Dice(index as u64));
        assert_eq!(
            format_source(&shaken).as_ref(),
            Ok(text),
            "gen file {index} shaken:\n{shaken}"
        );
        let compiled = model::compile("gen.nav", shaken.as_bytes()).expect("compiles");
        assert_eq!(
            scenario_hash(&compiled.file.scenarios[0]),
            scenario_hash(&generated.scenario),
            "gen file {index}"
        );
    });
}

#[test]
fn the_deepest_nesting_the_language_takes_formats() {
    let depth = navsim::syntax::MAX_NESTING;
    let source = format!("let x = {}1{}", "(".repeat(depth), ")".repeat(depth));
    assert_eq!(format_source(&source), Ok(format!("{source}\n")));
}

#[test]
fn formatted_files_are_pinned() {
    crate::support::in_snapshot_dir(|| {
        for name in ["messy", "comments"] {
            let path = crate_path(&format!("tests/fixtures/format/{name}.nav"));
            let source = std::fs::read_to_string(&path).expect("readable");
            insta::assert_snapshot!(name, assert_formats_faithfully(name, &source));
        }
    });
}
