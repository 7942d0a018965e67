//! The scenario language, end to end: examples, fixtures, spans, limits,
//! sweeps, overrides, random input and the `check`/`compile` commands.

use std::path::Path;

use navsim::model::{self, CompileOptions, Compiled, Diagnostics};

/// `insta::assert_snapshot!` into `tests/snapshots/` with the others, for
/// the tests in `tests/language/`.
macro_rules! assert_rendered {
    ($text:expr) => {
        insta::with_settings!(
            { snapshot_path => concat!(env!("CARGO_MANIFEST_DIR"), "/tests/snapshots") },
            { insta::assert_snapshot!($text) }
        )
    };
}

#[path = "language/check_paths.rs"]
mod check_paths;
#[path = "language/cli.rs"]
mod cli;
#[path = "language/floods.rs"]
mod floods;
#[path = "language/laws.rs"]
mod laws;
#[path = "language/overrides.rs"]
mod overrides;
#[path = "language/random_input.rs"]
mod random_input;
#[path = "language/schema.rs"]
mod schema;
#[path = "language/set_flag.rs"]
mod set_flag;
#[path = "language/syntax_hints.rs"]
mod syntax_hints;

/// Compiles a file from disk under its bare file name, so rendered
/// diagnostics do not depend on where the repository lives.
fn compile_path(path: &Path) -> Result<Compiled, Diagnostics> {
    let bytes = std::fs::read(path).expect("fixture is readable");
    let name = path.file_name().expect("a file").to_string_lossy();
    model::compile(&name, &bytes)
}

fn compile_str(source: &str) -> Result<Compiled, Diagnostics> {
    model::compile("test.nav", source.as_bytes())
}

fn errors(source: &str) -> Diagnostics {
    match compile_str(source) {
        Ok(_) => panic!("expected errors for {source:?}"),
        Err(d) => d,
    }
}

/// Every label lies inside the text and on character boundaries.
fn assert_spans_valid(diagnostics: &Diagnostics) {
    let text = diagnostics.text();
    for d in diagnostics.items() {
        for (span, label) in &d.labels {
            assert!(
                span.start <= span.end && span.end <= text.len(),
                "{}: label {label:?} at {span:?} outside a text of {} bytes",
                d.code,
                text.len()
            );
            assert!(
                text.is_char_boundary(span.start) && text.is_char_boundary(span.end),
                "{}: label {label:?} at {span:?} splits a character",
                d.code
            );
        }
    }
}

/// The model as JSON with every number rounded to 9 significant digits, so
/// snapshots do not hang on the last bits of `30deg`.
fn rounded(value: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match value {
        Value::Number(n) => match n.as_f64() {
            Some(x) if n.is_f64() && x != 0.0 => {
                let digits = 8 - x.abs().log10().floor() as i32;
                let scale = 10f64.powi(digits);
                serde_json::json!((x * scale).round() / scale)
            }
            _ => Value::Number(n),
        },
        Value::Array(items) => Value::Array(items.into_iter().map(rounded).collect()),
        Value::Object(map) => {
            Value::Object(map.into_iter().map(|(k, v)| (k, rounded(v))).collect())
        }
        other => other,
    }
}

fn model_snapshot(compiled: &Compiled) -> serde_json::Value {
    rounded(serde_json::to_value(&compiled.file).expect("the model serialises"))
}

#[test]
fn every_example_compiles_without_warnings_and_matches_its_snapshot() {
    insta::glob!("../examples", "*.nav", |path| {
        let compiled = compile_path(path).unwrap_or_else(|d| panic!("{}", model::render_plain(&d)));
        assert!(
            compiled.warnings.is_empty(),
            "{}",
            model::render_plain(&compiled.warnings)
        );
        assert!(!compiled.file.scenarios.is_empty());
        insta::assert_yaml_snapshot!(model_snapshot(&compiled));
    });
}

#[test]
fn fig1_holds_the_papers_six_obstacles() {
    let compiled = compile_path(Path::new("examples/fig1.nav")).expect("fig1 compiles");
    let fig1 = &compiled.file.scenarios[0];
    assert_eq!(fig1.name, "fig1");
    assert_eq!(fig1.obstacles.len(), 6);
    assert_eq!(fig1.obstacles[0].label.as_deref(), Some("big"));
    assert_eq!((fig1.d_max, fig1.target.radius), (1.0, 0.5));
    assert_eq!(
        fig1.solver,
        model::SolverSettings::Rk4 {
            dt: 0.01,
            t_max: 2000.0,
            tolerance: 1e-3
        }
    );
}

#[test]
fn every_invalid_fixture_reports_errors_with_valid_spans() {
    let mut count = 0;
    insta::glob!("fixtures/invalid/*.nav", |path| {
        count += 1;
        let diagnostics = match compile_path(path) {
            Ok(_) => panic!("{} compiled", path.display()),
            Err(d) => d,
        };
        assert!(diagnostics.has_errors());
        assert_spans_valid(&diagnostics);
        insta::assert_snapshot!(model::render_plain(&diagnostics));
    });
    assert!(count >= 30, "only {count} invalid fixtures");
}

#[test]
fn every_warning_fixture_compiles_with_warnings_only() {
    insta::glob!("fixtures/warnings/*.nav", |path| {
        let compiled = compile_path(path).unwrap_or_else(|d| panic!("{}", model::render_plain(&d)));
        assert!(!compiled.warnings.is_empty());
        assert!(!compiled.warnings.has_errors());
        assert_spans_valid(&compiled.warnings);
        insta::assert_snapshot!(model::render_plain(&compiled.warnings));
    });
}

/// The engine's bench workloads (`../shared/bench/*.nav`) compile. They
/// live beside the repository only on project machines: elsewhere the test
/// says loudly that it checked nothing (on the terminal, past the test
/// harness's capture) instead of passing in silence.
#[test]
fn the_bench_workloads_of_the_engine_compile() {
    use std::io::Write as _;
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/bench");
    let Ok(entries) = std::fs::read_dir(&dir) else {
        let note = format!(
            "SKIPPED the_bench_workloads_of_the_engine_compile: {} is missing\n",
            dir.display()
        );
        std::io::stderr()
            .write_all(note.as_bytes())
            .expect("stderr is writable");
        return;
    };
    let mut compiled = 0;
    for entry in entries {
        let path = entry.expect("a directory entry").path();
        if path.extension().is_some_and(|e| e == "nav") {
            compile_path(&path).unwrap_or_else(|d| panic!("{}", model::render_plain(&d)));
            compiled += 1;
        }
    }
    assert!(compiled > 0, "{} holds no .nav workload", dir.display());
}

const BASE: &str = "robot point_mass { start = (1, 1) }  target { center = (9, 9) }  d_max = 1";

#[test]
fn a_misspelt_property_is_reported_once_with_a_suggestion() {
    let d = errors("scenario \"a\" { robot point_mass { start = (1, 1) } target { centre = (2, 2) } d_max = 1 }");
    assert_eq!(d.codes(), vec!["navsim::unknown_property"]);
    assert!(model::render_plain(&d).contains("did you mean `center`?"));
}

#[test]
fn errors_of_all_scenarios_come_together_sorted_by_position() {
    let d = errors(&format!(
        "scenario \"a\" {{ {BASE} circle {{ center = (5, 5) radius = -1 }} }}\nscenario \"b\" {{ robot rp_arm {{ start = (1, 1) }} target {{ center = (9, 9) }} }}"
    ));
    assert_eq!(
        d.codes(),
        vec![
            "navsim::out_of_range",
            "navsim::missing_d_max",
            "navsim::missing_property"
        ]
    );
    let starts: Vec<usize> = d.items().iter().map(|i| i.primary_span().start).collect();
    assert!(starts.windows(2).all(|w| w[0] <= w[1]));
}

#[test]
fn a_fault_inside_a_loop_is_reported_once() {
    let d = errors(&format!(
        "scenario \"a\" {{ {BASE} for i in 0..50 {{ circle {{ center = (5, i) radius = 0 }} }} }}"
    ));
    assert_eq!(d.codes(), vec!["navsim::out_of_range"]);
}

#[test]
fn a_failed_let_does_not_cascade_into_unknown_names() {
    let d = errors(&format!(
        "scenario \"a\" {{ {BASE} let r = 1 / 0  circle {{ center = (5, 5) radius = r }} }}"
    ));
    assert_eq!(d.codes(), vec!["navsim::non_finite"]);
}

#[test]
fn loops_unroll_with_their_variable_and_shadowing() {
    let source = format!(
        "let n = 3\nscenario \"a\" {{ {BASE} let r = 0.1 for i in 0..n {{ let r = 0.2 * (i + 1) circle {{ center = (3 + 2 * i, 6) radius = r }} }} circle {{ center = (5, 3) radius = r }} }}"
    );
    let compiled = compile_str(&source).expect("valid");
    let radii: Vec<f64> = compiled.file.scenarios[0]
        .obstacles
        .iter()
        .map(|o| o.semi_axes.x)
        .collect();
    assert_eq!(radii.len(), 4);
    for (radius, expected) in radii.iter().zip([0.2, 0.4, 0.6, 0.1]) {
        assert!((radius - expected).abs() < 1e-12, "{radii:?}");
    }
}

#[test]
fn defaults_are_applied_and_angles_are_radians() {
    let source = "scenario \"a\" { robot point_mass { start = (1, 1) } target { center = (9, 9) } d_max = 1 ellipse { center = (5, 5) axes = (2, 1) angle = 90deg } }";
    let scenario = compile_str(source).expect("valid").file.scenarios.remove(0);
    assert_eq!(scenario.robot.speed(), 1.0);
    assert_eq!(scenario.robot.radius(), 0.0);
    assert_eq!(scenario.target.radius, 0.1);
    assert_eq!(scenario.solver, model::SolverSettings::default());
    assert!((scenario.obstacles[0].angle - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    assert!(!scenario.workspace.explicit);
}

#[test]
fn the_default_workspace_covers_start_target_and_sensing_zones_with_a_margin() {
    let source = "scenario \"a\" { robot point_mass { start = (0, 0) } target { center = (10, 0) radius = 0.5 } d_max = 1 circle { center = (5, 8) radius = 1 } }";
    let workspace = compile_str(source)
        .expect("valid")
        .file
        .scenarios
        .remove(0)
        .workspace;
    // Box: x from 0 to 10.5, y from -0.5 to 10 (the zone reaches 8 + 1 + 1);
    // the margin is a tenth of the larger side, 1.05.
    let expected_min = (-1.05, -1.55);
    let expected_max = (11.55, 11.05);
    assert!(
        (workspace.min.x - expected_min.0).abs() < 1e-12
            && (workspace.min.y - expected_min.1).abs() < 1e-12
    );
    assert!(
        (workspace.max.x - expected_max.0).abs() < 1e-12
            && (workspace.max.y - expected_max.1).abs() < 1e-12
    );
}

#[test]
fn warnings_do_not_stop_compilation() {
    let source = "scenario \"a\" { robot point_mass { start = (1, 1) } target { center = (9, 9) } d_max = 2 circle { center = (10, 10) radius = 0.5 } }";
    let compiled = compile_str(source).expect("warnings only");
    assert_eq!(
        compiled.warnings.codes(),
        vec!["navsim::target_in_sensing_zone"]
    );
    assert_eq!(compiled.file.scenarios.len(), 1);
}

#[test]
fn inflation_by_the_robot_radius_counts_for_the_start() {
    let with_radius = |r: f64| {
        format!("scenario \"a\" {{ robot point_mass {{ start = (0, 1.3) radius = {r} }} target {{ center = (9, 9) }} d_max = 1 circle {{ center = (0, 0) radius = 1 }} }}")
    };
    assert!(compile_str(&with_radius(0.2)).is_ok());
    assert_eq!(
        errors(&with_radius(0.4)).codes(),
        vec!["navsim::start_inside_obstacle"]
    );
}

// ------------------------------------------------------------------ limits --

#[test]
fn a_hundred_thousand_nested_parentheses_are_refused_cleanly() {
    let source = format!("let x = {}1{}", "(".repeat(100_000), ")".repeat(100_000));
    let d = errors(&source);
    assert_eq!(d.codes(), vec!["navsim::nesting_too_deep"]);
    assert_spans_valid(&d);
}

#[test]
fn long_flat_expressions_are_fine() {
    let sum = vec!["1"; 100_000].join(" + ");
    let source = format!("let n = {sum}\nscenario \"a\" {{ {BASE} }}");
    assert!(compile_str(&source).is_ok());
}

#[test]
fn a_file_over_the_size_limit_is_refused_before_reading_it() {
    let bytes = vec![b' '; model::MAX_FILE_BYTES + 1];
    let d = model::compile("huge.nav", &bytes).expect_err("too large");
    assert_eq!(d.codes(), vec!["navsim::file_too_large"]);
}

#[test]
fn more_than_a_million_obstacles_is_an_error() {
    let source = format!(
        "scenario \"a\" {{ {BASE} for i in 0..1001 {{ for j in 0..1000 {{ circle {{ center = (100 + i, 100 + j) radius = 0.1 }} }} }} }}"
    );
    let d = errors(&source);
    assert_eq!(d.codes(), vec!["navsim::too_many_obstacles"]);
}

#[test]
fn nested_empty_loops_cannot_spin_forever() {
    let source = format!(
        "scenario \"a\" {{ {BASE} for i in 0..1000000 {{ for j in 0..1000000 {{ let k = i }} }} }}"
    );
    assert_eq!(errors(&source).codes(), vec!["navsim::unrolling_too_large"]);
}

#[test]
fn invalid_utf8_is_labelled_at_its_byte_offset() {
    let d = model::compile("bad.nav", b"let x = 1 # caf\xff\nscenario").expect_err("not UTF-8");
    assert_eq!(d.codes(), vec!["navsim::invalid_utf8"]);
    assert_eq!(d.items()[0].primary_span().start, 15);
    assert_spans_valid(&d);
}

#[test]
fn an_empty_file_has_no_scenario() {
    assert_eq!(errors("").codes(), vec!["navsim::no_scenario"]);
    assert_eq!(errors("  # nothing\n").codes(), vec!["navsim::no_scenario"]);
}

// ------------------------------------------------------------------ sweeps --

fn scenario_names(compiled: &Compiled) -> Vec<String> {
    compiled
        .file
        .scenarios
        .iter()
        .map(|s| s.name.clone())
        .collect()
}

#[test]
fn sweeps_form_a_product_named_after_their_values() {
    let source = "scenario \"s\" { robot point_mass { start = (1, 1) speed = v } target { center = (9, 9) } sweep d in [0.5, 1] sweep v in 1..2 step 0.5 d_max = d }";
    let compiled = compile_str(source).expect("valid");
    insta::assert_yaml_snapshot!(scenario_names(&compiled), @r#"
    - "s[d=0.5,v=1]"
    - "s[d=0.5,v=1.5]"
    - "s[d=0.5,v=2]"
    - "s[d=1,v=1]"
    - "s[d=1,v=1.5]"
    - "s[d=1,v=2]"
    "#);
    let last = compiled.file.scenarios.last().expect("six instances");
    assert_eq!((last.d_max, last.robot.speed()), (1.0, 2.0));
    assert_eq!(last.sweep.len(), 2);
}

#[test]
fn sweep_ranges_keep_their_end_despite_rounding() {
    let source = format!("scenario \"s\" {{ {BASE} sweep k in 0..1 step 0.1 }}");
    let compiled = compile_str(&source).expect("valid");
    let values: Vec<f64> = compiled
        .file
        .scenarios
        .iter()
        .map(|s| s.sweep[0].value)
        .collect();
    assert_eq!(
        values,
        vec![0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
    );
}

#[test]
fn sweep_diagnostics_cover_empty_lists_and_huge_products() {
    assert_eq!(
        errors(&format!("scenario \"s\" {{ {BASE} sweep k in [] }}")).codes(),
        vec!["navsim::empty_sweep"]
    );
    let huge =
        format!("scenario \"s\" {{ {BASE} sweep a in 1..1000 step 1 sweep b in 1..101 step 1 }}");
    assert_eq!(errors(&huge).codes(), vec!["navsim::too_many_instances"]);
}

// --------------------------------------------------------------- overrides --

fn compile_with_sets(source: &str, sets: &[&str]) -> Result<Compiled, Diagnostics> {
    let options = CompileOptions::with_overrides(sets)?;
    model::compile_with("test.nav", source.as_bytes(), &options)
}

const OVERRIDE_FILE: &str = "let w = 30\nscenario \"a\" { workspace { min = (0, 0) max = (w, w) } robot point_mass { start = (1, 1) } target { center = (9, 9) } d_max = 1 }\nscenario \"b\" { robot point_mass { start = (1, 1) } target { center = (5, 5) } d_max = 0.5 solver dopri5 { } }";

#[test]
fn overrides_replace_lets_and_properties_in_every_scenario() {
    let compiled = compile_with_sets(
        OVERRIDE_FILE,
        &["d_max=2", "w=50", "robot.speed=0.5", "solver.t_max=10"],
    )
    .expect("valid");
    let [a, b] = &compiled.file.scenarios[..] else {
        panic!("two scenarios");
    };
    assert_eq!((a.d_max, b.d_max), (2.0, 2.0));
    assert_eq!(a.workspace.max.x, 50.0);
    assert_eq!((a.robot.speed(), b.robot.speed()), (0.5, 0.5));
    assert_eq!((a.solver.t_max(), b.solver.t_max()), (10.0, 10.0));
}

#[test]
fn overriding_a_property_the_block_lacks_is_an_error() {
    let d = compile_with_sets(OVERRIDE_FILE, &["solver.dt=0.001"]).expect_err("dopri5 has no dt");
    assert_eq!(d.codes(), vec!["navsim::override_not_applicable"]);
}

#[test]
fn an_unknown_override_suggests_the_closest_name() {
    let d = compile_with_sets(OVERRIDE_FILE, &["d_max=2", "solver.tdt=1"]).expect_err("unknown");
    assert_eq!(d.name(), model::OVERRIDES_SOURCE_NAME);
    assert_eq!(d.codes(), vec!["navsim::unknown_override"]);
    assert_spans_valid(&d);
    insta::assert_snapshot!(model::render_plain(&d));
}

#[test]
fn a_malformed_override_is_reported_at_its_text() {
    let d = CompileOptions::with_overrides(&["d_max"]).expect_err("no `=`");
    assert_eq!(d.codes(), vec!["navsim::malformed_override"]);
    let d = CompileOptions::with_overrides(&["d_max=2", "robot.start=(1,"]).expect_err("bad value");
    assert_eq!(d.codes(), vec!["navsim::syntax"]);
    assert_spans_valid(&d);
}

/// A scenario without a `solver` block (or `d_max`) takes `--set solver.…`
/// (and `--set d_max`) checked as if it had written them: no override is
/// ignored or taken unchecked.
#[test]
fn overrides_of_defaults_are_checked_like_written_properties() {
    const BARE: &str =
        "scenario \"a\" { robot point_mass { start = (1, 1) } target { center = (9, 9) } }";
    let compiled = compile_with_sets(BARE, &["d_max=2", "solver.dt=0.02"]).expect("valid");
    let scenario = &compiled.file.scenarios[0];
    assert_eq!(scenario.d_max, 2.0);
    assert!(
        matches!(scenario.solver, model::SolverSettings::Rk4 { dt, .. } if dt == 0.02),
        "{:?}",
        scenario.solver
    );
    for (sets, code) in [
        (&["d_max=1", "solver.dt=0"][..], "navsim::out_of_range"),
        (
            &["d_max=1", "solver.rtol=1e-6"],
            "navsim::override_not_applicable",
        ),
        (&["d_max=1", "solver.t_max=(1, 2)"], "navsim::wrong_type"),
        (&["d_max=(1, 2)"], "navsim::wrong_type"),
        (&["d_max=0"], "navsim::out_of_range"),
        (&[], "navsim::missing_d_max"),
    ] {
        let d = compile_with_sets(BARE, sets).expect_err("a bad or missing value");
        assert_eq!(d.codes(), vec![code], "{sets:?}");
        assert_spans_valid(&d);
    }
}

#[test]
fn an_out_of_range_override_is_an_error() {
    let d = compile_with_sets(OVERRIDE_FILE, &["d_max=-1"]).expect_err("negative");
    assert!(d.codes().iter().all(|c| *c == "navsim::out_of_range"));
}

#[path = "language/fleet.rs"]
mod fleet;
