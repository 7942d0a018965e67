//! `--set` diagnostics quote the override itself (the `--set` text is their
//! source), and an override never silently defeats a sweep.

use navsim::model::{self, CompileOptions, Compiled, Diagnostics};

use super::assert_spans_valid;

const LAB: &str = "scenario \"lab\" {\n  robot point_mass { start = (0, 0) }\n  target { center = (10, 0) }\n  d_max = 0.8\n}\n";

const SWEPT: &str = "scenario \"s\" {\n  sweep d in [0.5, 1, 1.5]\n  robot point_mass { start = (0, 0) }\n  target { center = (10, 0) }\n  d_max = d\n}\n";

fn compile(source: &str, sets: &[&str]) -> Result<Compiled, Diagnostics> {
    let options = CompileOptions::with_overrides(sets)?;
    model::compile_with("lab.nav", source.as_bytes(), &options)
}

/// The override's diagnostics, which must point into the `--set` text at
/// `quoted`.
fn override_error(source: &str, sets: &[&str], quoted: &str) -> String {
    let d = compile(source, sets).expect_err("a bad override");
    assert_eq!(d.name(), model::OVERRIDES_SOURCE_NAME, "{sets:?}");
    assert_spans_valid(&d);
    let span = d.items()[0].primary_span();
    assert_eq!(&d.text()[span.start..span.end], quoted, "{sets:?}");
    model::render_plain(&d)
}

#[test]
fn an_out_of_range_override_is_labelled_at_its_value() {
    assert_rendered!(override_error(LAB, &["d_max=-1"], "-1"));
}

#[test]
fn a_wrongly_typed_override_is_labelled_at_its_value() {
    assert_rendered!(override_error(LAB, &["robot.start=5"], "5"));
}

#[test]
fn an_override_of_a_default_solver_is_labelled_at_its_value() {
    assert_rendered!(override_error(
        LAB,
        &["d_max=1", "solver.dt=(1,2)"],
        "(1,2)"
    ));
}

#[test]
fn an_unclosed_bracket_in_an_override_is_opened_where_it_was_written() {
    let d = CompileOptions::with_overrides(&["solver.dt=1", "d_max=(("]).expect_err("unclosed");
    assert_spans_valid(&d);
    let opened = d.items()[0].labels[1].0;
    assert_eq!(
        opened.start,
        "solver.dt=1 d_max=(".len(),
        "the innermost `(`"
    );
    assert_rendered!(model::render_plain(&d));
}

#[test]
fn a_unit_on_a_length_override_is_labelled_at_the_unit() {
    override_error(LAB, &["d_max=1deg"], "deg");
}

/// `--set d_max=3` on `d_max = d` with `d` swept: the instances would be
/// named `d=0.5`, `d=1`, … while all ran with 3.
#[test]
fn an_override_that_defeats_a_sweep_is_an_error_with_a_note_at_the_sweep() {
    let rendered = override_error(SWEPT, &["d_max=3"], "d_max=3");
    let d = compile(SWEPT, &["d_max=3"]).expect_err("defeats the sweep");
    assert_eq!(d.codes(), vec!["navsim::override_defeats_sweep"]);
    assert_rendered!(rendered);
}

#[test]
fn overriding_a_swept_name_pins_the_sweep() {
    let compiled = compile(SWEPT, &["d=3"]).expect("valid");
    let names: Vec<(&str, f64)> = compiled
        .file
        .scenarios
        .iter()
        .map(|s| (s.name.as_str(), s.d_max))
        .collect();
    assert_eq!(names, vec![("s[d=3]", 3.0)]);
    override_error(SWEPT, &["d=(1, 2)"], "(1, 2)");
}

/// A property that does not vary with the sweep may be overridden.
#[test]
fn an_override_of_a_property_the_sweep_does_not_touch_is_fine() {
    let compiled = compile(SWEPT, &["robot.speed=2"]).expect("valid");
    assert_eq!(compiled.file.scenarios.len(), 3);
    assert!(compiled
        .file
        .scenarios
        .iter()
        .all(|s| s.robot.speed() == 2.0));
}

#[test]
fn an_override_the_block_lacks_quotes_the_override_and_notes_the_block() {
    let source = "scenario \"lab\" {\n  robot point_mass { start = (0, 0) }\n  target { center = (10, 0) }\n  d_max = 0.8\n  solver dopri5 { }\n}\n";
    assert_rendered!(override_error(source, &["solver.dt=0.1"], "solver.dt=0.1"));
}

const PAIR: &str = "scenario \"pair\" {\n  d_max = 1\n  robot point_mass \"east\" { start = (0, 0)  radius = 0.3  target { center = (10, 0) } }\n  robot point_mass \"far west\" { start = (10, 2)  radius = 0.3  target { center = (0, 2) } }\n}\n";

/// `robot.speed` sets every robot of a fleet; `robot.LABEL.speed` (quoted
/// when the label has a space) one robot, over the form for all.
#[test]
fn a_robot_of_a_fleet_is_set_by_its_label_and_every_robot_without_one() {
    let speeds = |sets: &[&str]| -> Vec<f64> {
        let compiled = compile(PAIR, sets).expect("valid");
        let fleet = &compiled.file.scenarios[0].fleet;
        fleet.iter().map(|r| r.robot.speed).collect()
    };
    assert_eq!(speeds(&["robot.speed=2"]), [2.0, 2.0]);
    assert_eq!(speeds(&["robot.east.speed=3"]), [3.0, 1.0]);
    assert_eq!(
        speeds(&["robot.\"far west\".speed=3", "robot.speed=2"]),
        [2.0, 3.0]
    );
    let compiled =
        compile(PAIR, &["robot.east.target.radius=0.5", "target.radius=0.2"]).expect("valid");
    let radii: Vec<f64> = compiled.file.scenarios[0]
        .fleet
        .iter()
        .map(|r| r.target.radius)
        .collect();
    assert_eq!(radii, [0.5, 0.2]);
}

#[test]
fn an_unknown_robot_label_suggests_the_closest() {
    let rendered = override_error(PAIR, &["robot.eats.speed=2"], "eats");
    assert!(rendered.contains("did you mean `east`?"), "{rendered}");
    assert_rendered!(rendered);
    let alone = override_error(LAB, &["robot.east.speed=2"], "east");
    assert!(alone.contains("the file has no fleet"), "{alone}");
    // A fleet's robot is a point mass: no arm's `link`, and values are checked.
    override_error(PAIR, &["robot.east.link=2"], "robot.east.link");
    override_error(PAIR, &["robot.east.speed=-1"], "-1");
}
