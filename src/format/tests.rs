//! The formatter on small files whose layout is spelt out, and its three
//! properties on generated programs: idempotent, meaning-preserving (the
//! same syntax tree, spans aside) and keeping every comment.

use proptest::prelude::*;

use super::format_source;
use super::lexer::{lex, Kind};
use crate::syntax::{self, generators};

fn formatted(source: &str) -> String {
    format_source(source).expect("the source parses")
}

#[test]
fn blanks_inside_items_are_canonical_and_a_body_on_one_line_stays_there() {
    assert_eq!(
        formatted("scenario \"a\"{robot point_mass{start=(1,-2)  speed=2*-x^2};target{center=f( 1 ,2 )}}"),
        "scenario \"a\" { robot point_mass { start = (1, -2)  speed = 2 * -x ^ 2 }  target { center = f(1, 2) } }\n"
    );
}

#[test]
fn a_body_on_lines_aligns_properties_rows_and_comments() {
    let source = "\
# head
let w = 4 ;

scenario \"b\" {  # opens
  d_max=1
  speed_limit = 2 # trailing


  # own line
  ellipse \"big\" {center=(1,2) axes=(3,4)}
  ellipse {center=(10,20) axes=(3,4)}
  for i in -1..(w) { circle { center = (i, 0) radius = 0.5 } }
  sweep d in [1, 2,]
}
";
    let expected = "\
# head
let w = 4

scenario \"b\" {  # opens
  d_max       = 1
  speed_limit = 2  # trailing

  # own line
  ellipse \"big\" { center = (1, 2)    axes = (3, 4) }
  ellipse       { center = (10, 20)  axes = (3, 4) }
  for i in -1..(w) { circle { center = (i, 0)  radius = 0.5 } }
  sweep d in [1, 2]
}
";
    assert_eq!(formatted(source), expected);
}

#[test]
fn a_list_written_over_lines_gets_one_element_per_line_and_one_on_a_line_stays() {
    let source = "\
scenario \"u\" {
  polyline \"U\" {
    points = [(2, 8),   # top left
   (2, 3), (8, 3),
  # the right arm
  (8, 8),
    ]
    width = 0.2
  }
  polyline { points = [(20, 20), (21, 21),]  width = 0.1 }
}
";
    let expected = "\
scenario \"u\" {
  polyline \"U\" {
    points = [
      (2, 8),  # top left
      (2, 3),
      (8, 3),
      # the right arm
      (8, 8)
    ]
    width = 0.2
  }
  polyline { points = [(20, 20), (21, 21)]  width = 0.1 }
}
";
    assert_eq!(formatted(source), expected);
    assert_eq!(formatted(expected), expected);
}

#[test]
fn consecutive_trailing_comments_share_a_column() {
    let source = "robot rp_arm {\n link = 5 # l\n start = (4.3, 8.4) # end\n speed = 1.0\n}";
    assert_eq!(
        formatted(&format!("scenario \"s\" {{\n{source}\n}}")),
        "scenario \"s\" {\n  robot rp_arm {\n    link  = 5           # l\n    start = (4.3, 8.4)  # end\n    speed = 1.0\n  }\n}\n"
    );
}

#[test]
fn a_comment_inside_an_item_breaks_it_onto_a_continuation_line() {
    let source = "scenario \"c\" {\n  center = (1, # x\n 2)\n  d_max = 1\n}\n";
    assert_eq!(
        formatted(source),
        "scenario \"c\" {\n  center = (1,  # x\n    2)\n  d_max = 1\n}\n"
    );
}

#[test]
fn keywords_and_names_spelt_alike_keep_their_meaning() {
    let source = "scenario \"k\" { for i in (0)..2 {}  x = in - 1  y = sin (x)  sweep s in -1..1 step -(1) }";
    assert_eq!(
        formatted(source),
        "scenario \"k\" { for i in (0)..2 {}  x = in - 1  y = sin(x)  sweep s in -1..1 step -(1) }\n"
    );
}

#[test]
fn lists_are_spaced_like_pairs_and_lose_a_trailing_comma() {
    assert_eq!(
        formatted(
            "scenario \"l\" {\n  points = [ (0,0),(4 ,-1), ]\n  none=[ ]\n  closed = true\n}"
        ),
        "scenario \"l\" {\n  points = [(0, 0), (4, -1)]\n  none   = []\n  closed = true\n}\n"
    );
}

#[test]
fn empty_bodies_close_on_their_line_and_blank_lines_collapse() {
    assert_eq!(formatted(""), "");
    assert_eq!(formatted("\n# a\n\n\n\n# b"), "# a\n\n# b\n");
    assert_eq!(
        formatted("scenario \"e\" {\n\n  target {\n  }\n\n}\n"),
        "scenario \"e\" {\n  target {}\n}\n"
    );
}

#[test]
fn crlf_line_ends_become_lf() {
    assert_eq!(
        formatted("scenario \"a\" {\r\n  d_max = 1 # c\r\n}\r\n"),
        "scenario \"a\" {\n  d_max = 1  # c\n}\n"
    );
}

#[test]
fn a_file_that_does_not_parse_gets_the_compilers_error() {
    for source in [
        "scenario {",
        "scenario \"a\" { d_max = 30 deg }",
        &"(".repeat(100_000),
    ] {
        assert_eq!(
            format_source(source),
            Err(syntax::parse(source).unwrap_err())
        );
    }
}

/// The syntax tree's `Debug` text with every span left out.
fn tree_without_spans(source: &str) -> String {
    let tree = format!("{:?}", syntax::parse(source).expect("the source parses"));
    let mut text = String::with_capacity(tree.len());
    let mut rest = tree.as_str();
    while let Some(start) = rest.find("Span {") {
        text.push_str(&rest[..start]);
        rest = &rest[start..];
        rest = &rest[rest.find('}').map_or(rest.len(), |end| end + 1)..];
    }
    text.push_str(rest);
    text
}

fn comments(source: &str) -> Vec<&str> {
    lex(source)
        .into_iter()
        .filter(|token| token.kind == Kind::Comment)
        .map(|token| source[token.span.start..token.span.end].trim_end())
        .collect()
}

fn assert_properties(source: &str) -> Result<(), TestCaseError> {
    let once = formatted(source);
    prop_assert_eq!(&formatted(&once), &once, "not idempotent on {:?}", source);
    // The tree is all the compiler reads (spans aside), so equal trees
    // compile to the same model; tests/tooling compiles real files too.
    prop_assert_eq!(tree_without_spans(&once), tree_without_spans(source));
    prop_assert_eq!(comments(&once), comments(source));
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// The reader's generated programs, glued with blanks, comments and
    /// separators.
    #[test]
    fn formatting_generated_programs_is_idempotent_and_keeps_meaning_and_comments(
        scenarios in prop::collection::vec(generators::items(), 1..3),
        glue in prop::collection::vec(prop::sample::select(generators::GLUE), 1..5),
    ) {
        let parts: Vec<String> = scenarios
            .into_iter()
            .map(|items| format!("scenario \"s\" {{ {} }}", generators::glued(items, glue.clone())))
            .collect();
        let source = generators::glued(parts, glue);
        if syntax::parse(&source).is_ok() {
            assert_properties(&source)?;
        }
    }
}
