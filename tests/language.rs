//! The scenario language: examples, invalid fixtures, spans, limits, CLI.

use navsim::model::{self, Diagnostics};

fn compile_example(path: &std::path::Path) -> model::Compiled {
    let bytes = std::fs::read(path).expect("example is readable");
    let name = path.file_name().unwrap().to_string_lossy().into_owned();
    model::compile(&name, &bytes).unwrap_or_else(|d| panic!("{}", model::render_plain(&d)))
}

#[test]
fn every_example_compiles_without_warnings() {
    let mut count = 0;
    for entry in std::fs::read_dir("examples").expect("examples/ exists") {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "nav") {
            let compiled = compile_example(&path);
            assert!(
                compiled.warnings.is_empty(),
                "{}",
                model::render_plain(&compiled.warnings)
            );
            assert!(!compiled.file.scenarios.is_empty());
            count += 1;
        }
    }
    assert!(count >= 3, "only {count} examples");
}

#[test]
fn fig1_holds_the_papers_six_obstacles() {
    let compiled = compile_example(std::path::Path::new("examples/fig1.nav"));
    let fig1 = &compiled.file.scenarios[0];
    assert_eq!(fig1.name, "fig1");
    assert_eq!(fig1.obstacles.len(), 6);
    assert_eq!(fig1.obstacles[0].label.as_deref(), Some("big"));
    assert_eq!(fig1.d_max, 1.0);
    assert_eq!(fig1.target.radius, 0.5);
}

fn errors(source: &str) -> Diagnostics {
    match model::compile("test.nav", source.as_bytes()) {
        Ok(_) => panic!("expected errors for {source:?}"),
        Err(d) => d,
    }
}

#[test]
fn a_misspelt_property_suggests_the_right_one() {
    let d = errors("scenario \"a\" { robot point_mass { start = (1, 1) } target { centre = (2, 2) } d_max = 1 }");
    assert_eq!(
        d.codes(),
        vec!["navsim::missing_property", "navsim::unknown_property"]
    );
    assert!(model::render_plain(&d).contains("did you mean `center`?"));
}
