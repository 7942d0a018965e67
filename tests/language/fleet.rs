//! Fleets in the language: the second block argument and its diagnostics.

use navsim::model;

fn codes(source: &str) -> Vec<&'static str> {
    match model::compile("fleet.nav", source.as_bytes()) {
        Ok(compiled) => compiled.warnings.codes(),
        Err(errors) => errors.codes(),
    }
}

fn scenario(body: &str) -> String {
    format!("scenario \"s\" {{\n  d_max = 1\n{body}\n}}\n")
}

const A: &str =
    r#"  robot point_mass "a" { start = (0, 0)  radius = 0.3  target { center = (5, 0) } }"#;

#[test]
fn a_labelled_robot_carries_its_own_target() {
    let source = scenario(&format!(
        "{A}\n  robot point_mass \"b\" {{ start = (5, 2)  radius = 0.2  target {{ center = (0, 2)  radius = 0.5 }} }}"
    ));
    let compiled = model::compile("fleet.nav", source.as_bytes()).expect("compiles");
    let scenario = &compiled.file.scenarios[0];
    let labels: Vec<&str> = scenario.fleet.iter().map(|r| r.label.as_str()).collect();
    assert_eq!(labels, ["a", "b"]);
    assert_eq!(scenario.fleet[1].target.radius, 0.5);
    assert_eq!(scenario.fleet[1].robot.radius, 0.2);
    // The single-robot fields hold the first robot.
    assert_eq!(scenario.target.center, scenario.fleet[0].target.center);
}

#[test]
fn the_single_robot_form_has_no_fleet() {
    let source = scenario("  robot point_mass { start = (0, 0) }\n  target { center = (3, 0) }");
    let compiled = model::compile("one.nav", source.as_bytes()).expect("compiles");
    assert!(compiled.file.scenarios[0].fleet.is_empty());
}

#[test]
fn every_fleet_mistake_has_its_diagnostic() {
    let cases: &[(&str, &str)] = &[
        (
            r#"  robot point_mass "a" { start = (0, 0)  radius = 0.3 }"#,
            "navsim::robot_without_target",
        ),
        (
            r#"  robot rp_arm "arm" { link = 1  start = (3, 3) }"#,
            "navsim::rp_arm_in_fleet",
        ),
        (
            "  robot point_mass { start = (1, 3) }",
            "navsim::unlabelled_robot_in_fleet",
        ),
        (
            "  target { center = (9, 9) }",
            "navsim::scenario_target_in_fleet",
        ),
        (
            r#"  robot point_mass "a" { start = (0, 4)  radius = 0.3  target { center = (5, 4) } }"#,
            "navsim::duplicate_robot",
        ),
        (
            r#"  robot point_mass "p" { start = (0, 4)  target { center = (5, 4) } }"#,
            "navsim::fleet_robot_without_radius",
        ),
        (
            r#"  robot point_mass "b" { start = (0.5, 0)  radius = 0.3  target { center = (5, 4) } }"#,
            "navsim::robots_overlap_at_start",
        ),
        (
            r#"  robot point_mass "b" { start = (0, 4)  radius = 0.3  target { center = (5, 0.4) } }"#,
            "navsim::targets_too_close",
        ),
        (
            r#"  robot point_mass "b" { start = (0, 4)  radius = 0.3  target { center = (5, 4) } }  ellipse "e" { center = (0, 4)  axes = (1, 1) }"#,
            "navsim::start_inside_obstacle",
        ),
        (
            r#"  robot point_mass "b" { start = (0, 4)  radius = 0.3  target { center = (5, 4) } }  solver rk4 "x" {}"#,
            "navsim::unexpected_argument",
        ),
    ];
    for (extra, code) in cases {
        let found = codes(&scenario(&format!("{A}\n{extra}")));
        assert!(found.contains(code), "{code} not in {found:?} for {extra}");
    }
}

#[test]
fn a_fleet_needs_a_radius_rendered() {
    let source = scenario(
        "  robot point_mass \"a\" { start = (0, 0)  target { center = (5, 0) } }\n  robot point_mass \"b\" { start = (5, 2)  radius = 0.2  target { center = (0, 2) } }",
    );
    let errors = model::compile("fleet.nav", source.as_bytes()).expect_err("refused");
    let text = model::render_plain(&errors);
    assert!(text.contains("robot \"a\" has no radius"), "{text}");
    assert!(text.contains("two points never collide"), "{text}");
    assert!(!text.contains("robot \"b\" has no radius"), "{text}");
}

#[test]
fn the_formatter_keeps_the_second_argument() {
    let source = scenario(A);
    let formatted = navsim::format::format_source(&source).expect("formats");
    assert!(
        formatted.contains(r#"robot point_mass "a" {"#),
        "{formatted}"
    );
}
