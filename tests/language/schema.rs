//! The block schema: the docs' property tables are generated from it, and
//! the unit checks it drives.

use navsim::model::schema;

use super::{assert_spans_valid, compile_str, errors};

const DOC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/language.md");

/// `docs/language.md` between the schema markers is exactly what the
/// schema renders; `NAVSIM_REGENERATE_DOCS=1` rewrites it.
#[test]
fn schema_tables_in_the_language_doc_are_generated() {
    let doc = std::fs::read_to_string(DOC).expect("docs/language.md is readable");
    let begin = doc
        .find(schema::DOC_BEGIN)
        .expect("the doc has the begin marker")
        + schema::DOC_BEGIN.len();
    let end = doc
        .find(schema::DOC_END)
        .expect("the doc has the end marker");
    let generated = format!("\n\n{}", schema::markdown());
    if std::env::var_os("NAVSIM_REGENERATE_DOCS").is_some() {
        let updated = format!("{}{generated}{}", &doc[..begin], &doc[end..]);
        std::fs::write(DOC, updated).expect("docs/language.md is writable");
        return;
    }
    assert!(
        doc[begin..end] == generated,
        "docs/language.md's property tables differ from the schema; regenerate them with \
         `NAVSIM_REGENERATE_DOCS=1 cargo test --test language schema`"
    );
}

#[test]
fn the_schema_answers_lookups_by_kind_and_name() {
    let dt = schema::property_of("solver", Some("rk4"), "dt").expect("rk4 has dt");
    assert_eq!(dt.unit, schema::Unit::Time);
    assert!(schema::property_of("solver", Some("dopri5"), "dt").is_none());
    assert_eq!(schema::variants("robot"), vec!["point_mass", "rp_arm"]);
    assert!(schema::blocks().any(|b| b.kind == "circle"));
}

const SCENARIO: &str =
    "scenario \"s\" { robot point_mass { start = (0, 0) } target { center = (10, 0) } d_max = 1 ";

fn with(extra: &str) -> String {
    format!("{SCENARIO} {extra} }}")
}

/// `deg` on a length, a time or a component of a pair is an error at the
/// unit; inside a function's argument it is the argument's own unit.
#[test]
fn degrees_on_lengths_and_times_are_errors_at_the_unit() {
    for (text, unit_at) in [
        ("scenario \"s\" { robot point_mass { start = (0, 0) } target { center = (10, 0) } d_max = 1deg }", "deg }"),
        (with("ellipse { center = (5deg, 5) axes = (1, 1) }").as_str(), "deg, 5)"),
        (with("solver rk4 { dt = 1deg }").as_str(), "deg }"),
    ] {
        let d = errors(text);
        assert_eq!(d.codes(), vec!["navsim::wrong_unit"], "{text}");
        let span = d.items()[0].primary_span();
        assert_eq!(&text[span.start..span.end], "deg", "{text}");
        assert_eq!(span.start, text.find(unit_at).expect("the unit"), "{text}");
        assert_spans_valid(&d);
    }
    let fine = with("ellipse { center = (5, 5) axes = (2 * cos(30deg), 1) angle = 30deg }");
    assert!(compile_str(&fine).is_ok());
}

#[test]
fn a_bare_angle_beyond_a_full_turn_warns_of_degrees() {
    let compiled = compile_str(&with(
        "ellipse { center = (5, 5) axes = (2, 1) angle = 45 }",
    ))
    .expect("a warning only");
    assert_eq!(compiled.warnings.codes(), vec!["navsim::angle_in_radians"]);
    assert_rendered!(navsim::model::render_plain(&compiled.warnings));
    for quiet in ["angle = 45deg", "angle = 7rad", "angle = 6"] {
        let text = with(&format!(
            "ellipse {{ center = (5, 5) axes = (2, 1) {quiet} }}"
        ));
        let compiled = compile_str(&text).expect("valid");
        assert!(compiled.warnings.is_empty(), "{quiet}");
    }
}
