//! Syntax errors that explain the slip behind them, and loop faults
//! reported once. The rendered forms are in the fixture snapshots
//! (`tests/fixtures/invalid/syntax_*.nav`); these tests pin the codes,
//! the spans and the hint texts.

use navsim::model::{self, Diagnostic, Diagnostics};

fn errors(source: &str) -> Diagnostics {
    match model::compile("test.nav", source.as_bytes()) {
        Ok(_) => panic!("expected errors for {source:?}"),
        Err(d) => d,
    }
}

/// The only diagnostic of `source`.
fn only(source: &str) -> Diagnostic {
    let d = errors(source);
    assert_eq!(d.len(), 1, "{}", model::render_plain(&d));
    d.items()[0].clone()
}

/// The text under each label of `d`, in label order.
fn labelled<'a>(source: &'a str, d: &Diagnostic) -> Vec<&'a str> {
    d.labels
        .iter()
        .map(|(span, _)| &source[span.start..span.end])
        .collect()
}

fn help(d: &Diagnostic) -> &str {
    d.help.as_deref().unwrap_or_default()
}

const ROBOT_AND_TARGET: &str =
    "  robot point_mass { start = (1, 1) }\n  target { center = (9, 9) }\n  d_max = 1\n";

fn scenario_with(line: &str) -> String {
    format!("scenario \"a\" {{\n{ROBOT_AND_TARGET}  {line}\n}}\n")
}

#[test]
fn a_unit_apart_from_its_number_is_labelled_at_the_unit() {
    let source = scenario_with("ellipse { center = (5, 5)  axes = (2, 1)  angle = 30 deg }");
    let d = only(&source);
    assert_eq!(d.code, "navsim::spaced_unit");
    assert_eq!(labelled(&source, &d), vec!["deg"]);
    assert_eq!(help(&d), "write `30deg`");
}

#[test]
fn a_spaced_unit_before_a_line_break_is_found_too() {
    let source = scenario_with("ellipse { center = (5, 5)  axes = (2, 1)  angle = 0.5 rad\n  }");
    assert_eq!(only(&source).code, "navsim::spaced_unit");
}

#[test]
fn a_degree_sign_asks_for_deg_without_a_bracket_hint() {
    let source = scenario_with("ellipse { center = (5, 5)  axes = (2, 1)  angle = 45° }");
    let d = only(&source);
    assert_eq!(d.code, "navsim::degree_sign");
    assert_eq!(labelled(&source, &d), vec!["°"]);
    assert_eq!(help(&d), "write `45deg`");
}

#[test]
fn an_unclosed_inner_block_is_blamed_by_its_indentation() {
    let source = "scenario \"a\" {\n  robot point_mass {\n    start = (1, 1)\n  target { center = (9, 9) }\n  d_max = 1\n}\n";
    let d = only(source);
    let robot_brace = source.find("point_mass {").expect("robot") + "point_mass ".len();
    assert_eq!(d.labels[1].0.start, robot_brace, "{:?}", d.labels);
    assert!(
        d.labels[1].1.contains("`robot point_mass`"),
        "{:?}",
        d.labels
    );
    assert_eq!(help(&d), "add the `}` that closes `robot point_mass`");
    // The last `}`, indented like the scenario's, is pointed out.
    assert_eq!(d.labels[2].0.start, source.rfind('}').expect("a brace"));
}

#[test]
fn an_unclosed_block_on_one_line_falls_back_to_the_innermost_open_brace() {
    let d = only("scenario \"a\" { robot point_mass { start = (1, 1) }");
    assert_eq!(d.labels[1].0.start, 13);
}

#[test]
fn a_misspelt_keyword_gets_a_suggestion() {
    let source = format!("scenaro \"a\" {{\n{ROBOT_AND_TARGET}}}\n");
    assert_eq!(help(&only(&source)), "did you mean `scenario`?");
    let sweep = scenario_with("sweep d on [1, 2]");
    assert_eq!(help(&only(&sweep)), "did you mean `in`?");
}

#[test]
fn a_colon_instead_of_equals_says_to_use_equals() {
    let source = scenario_with("ellipse { center: (5, 5) axes = (2, 1) }");
    assert!(help(&only(&source)).starts_with("a property is set with `=`"));
}

#[test]
fn square_brackets_for_a_pair_say_pairs_use_parentheses() {
    let source = scenario_with("ellipse { center = [5, 5] axes = (2, 1) }");
    assert!(help(&only(&source)).starts_with("a pair is written in parentheses"));
}

#[test]
fn a_list_where_a_number_is_expected_is_labelled_at_the_list() {
    let source = scenario_with("circle { center = (5, 5)  radius = [(1, 2)] }");
    let d = only(&source);
    assert_eq!(d.code, "navsim::wrong_type");
    assert_eq!(labelled(&source, &d), vec!["[(1, 2)]"]);
    assert_eq!(help(&d), "write a single number, e.g. `1.5`");
}

#[test]
fn an_extra_closing_brace_says_nothing_is_open() {
    let source = format!("scenario \"a\" {{\n{ROBOT_AND_TARGET}}}\n}}\n");
    let d = only(&source);
    assert_eq!(help(&d), "remove this `}`: no block is open here");
    let scenario_close = source.find("}\n}").expect("two braces");
    assert_eq!(d.labels[1].0.start, scenario_close);
    assert!(d.labels[1].1.contains("`scenario \"a\"`"), "{:?}", d.labels);
}

#[test]
fn body_text_after_an_early_brace_names_the_block_that_brace_closed() {
    let source = "scenario \"a\" {\n  robot point_mass { start = (1, 1) } }\n  target { center = (9, 9) }\n  d_max = 1\n}\n";
    let d = only(source);
    let early = source.find("} }").expect("early brace") + 2;
    assert_eq!(d.labels[1].0.start, early);
    assert_eq!(d.labels[1].1, "this `}` closes `scenario \"a\"`");
}

#[test]
fn a_missing_property_is_quoted_once() {
    let d = only("scenario \"a\" { robot point_mass { } target { center = (9, 9) } d_max = 1 }");
    assert_eq!(d.message, "`robot point_mass` needs `start`");
}

#[test]
fn errors_that_differ_only_by_iteration_become_one_naming_the_iterations() {
    let source =
        scenario_with("for i in 0..100 { circle { center = (5, i * 0.1)  radius = 1 - i * 0.5 } }");
    let d = only(&source);
    assert_eq!(d.code, "navsim::out_of_range");
    assert_eq!(
        d.message,
        "`radius` must be > 0, but it is 0 (at i = 2); this fails for i = 2, 3, 4, …, 99 (98 iterations)"
    );
}

#[test]
fn nested_loops_name_every_variable_of_the_iterations() {
    let source = scenario_with(
        "for i in 0..2 { for j in 0..2 { circle { center = (5 + i, 5 + j)  radius = i + j - 1 } } }",
    );
    let d = only(&source);
    assert_eq!(
        d.message,
        "`radius` must be > 0, but it is -1 (at i = 0, j = 0); this fails for i = 0, j = 0; i = 0, j = 1; i = 1, j = 0 (3 iterations)"
    );
}

#[test]
fn syntax_never_imports_the_model() {
    for entry in std::fs::read_dir("src/syntax").expect("src/syntax") {
        let path = entry.expect("an entry").path();
        let text = std::fs::read_to_string(&path).expect("readable");
        assert!(
            !text.contains("model::"),
            "{} reaches into the model",
            path.display()
        );
    }
}
