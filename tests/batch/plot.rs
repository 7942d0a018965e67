//! `navsim plot`: well-formed SVG with the expected elements, and the
//! committed figures of the examples are what the tool draws today.

use std::path::{Path, PathBuf};

use navsim::model::{compile, Scenario};

use crate::support::{assert_stderr_contains, crate_dir, navsim, quick_scenario, stderr, write};

fn parse(svg: &str) -> roxmltree::Document<'_> {
    roxmltree::Document::parse(svg).unwrap_or_else(|error| panic!("not well-formed SVG: {error}"))
}

fn texts<'a>(document: &'a roxmltree::Document<'_>) -> Vec<&'a str> {
    document
        .descendants()
        .filter(|node| node.has_tag_name("text"))
        .filter_map(|node| node.text().map(str::trim))
        .collect()
}

/// Filled polygons in the obstacles' grey.
fn obstacle_fills(document: &roxmltree::Document<'_>) -> usize {
    document
        .descendants()
        .filter(|node| node.has_tag_name("polygon"))
        .filter(|node| node.attribute("fill") == Some("#969696"))
        .count()
}

#[test]
fn a_point_mass_figure_has_obstacles_path_markers_labels_and_the_lyapunov_panel() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let output = navsim(
        crate_dir(),
        &[
            "plot",
            "examples/fig1.nav",
            "-o",
            &out(dir.path(), "fig1.svg"),
        ],
    );
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let svg = std::fs::read_to_string(dir.path().join("fig1.svg")).expect("the figure was written");
    let document = parse(&svg);
    assert_eq!(document.root_element().tag_name().name(), "svg");
    assert_eq!(obstacle_fills(&document), 6, "fig1 has six obstacles");
    let texts = texts(&document);
    for label in ["x", "y", "t", "L(t)", "trajectory", "start", "target"] {
        assert!(texts.contains(&label), "no `{label}` among {texts:?}");
    }
    assert!(
        texts.iter().any(|text| text.starts_with("fig1: ")),
        "{texts:?}"
    );
    let polylines = document
        .descendants()
        .filter(|node| node.has_tag_name("polyline"))
        .count();
    assert!(polylines >= 2, "the path and L(t) are polylines");
}

#[test]
fn an_arm_figure_draws_the_arm() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let target = out(dir.path(), "arm.svg");
    let output = navsim(
        crate_dir(),
        &["plot", "examples/fig4_rp_arm.nav", "-o", &target],
    );
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let svg = std::fs::read_to_string(&target).expect("the figure was written");
    let document = parse(&svg);
    let texts = texts(&document);
    assert!(
        texts.iter().any(|text| text.starts_with("arm at ")),
        "{texts:?}"
    );
}

#[test]
fn plot_needs_a_scenario_name_when_a_file_has_several_and_suggests_one() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let two = format!(
        "{}{}",
        quick_scenario("first", 3.0),
        quick_scenario("second", 3.5)
    );
    write(dir.path(), "two.nav", &two);
    let ambiguous = navsim(dir.path(), &["plot", "two.nav", "-o", "x.svg"]);
    assert_eq!(ambiguous.status.code(), Some(2));
    assert_stderr_contains(&ambiguous, "first, second");
    let typo = navsim(
        dir.path(),
        &["plot", "two.nav", "--scenario", "secnd", "-o", "x.svg"],
    );
    assert_stderr_contains(&typo, "did you mean `second`");
    let chosen = navsim(
        dir.path(),
        &["plot", "two.nav", "--scenario", "second", "-o", "x.svg"],
    );
    assert_eq!(chosen.status.code(), Some(0), "{}", stderr(&chosen));
    let invalid = navsim(dir.path(), &["plot", "missing.nav", "-o", "x.svg"]);
    assert_eq!(invalid.status.code(), Some(2));
}

fn out(dir: &Path, name: &str) -> String {
    dir.join(name).to_string_lossy().into_owned()
}

/// Every scenario of every example, with the figure file it is drawn in.
fn example_figures() -> Vec<(Scenario, PathBuf)> {
    let mut examples: Vec<PathBuf> = std::fs::read_dir(crate_dir().join("examples"))
        .expect("examples/ lists")
        .filter_map(|entry| entry.ok().map(|entry| entry.path()))
        .filter(|path| path.extension().is_some_and(|extension| extension == "nav"))
        .collect();
    examples.sort();
    let figures = crate_dir().join("docs/figures");
    examples
        .iter()
        .flat_map(|path| {
            let bytes = std::fs::read(path).expect("the example reads");
            let compiled =
                compile(&path.to_string_lossy(), &bytes).expect("every example compiles");
            compiled.file.scenarios
        })
        .map(|scenario| {
            let file = figures.join(format!("{}.svg", scenario.name));
            (scenario, file)
        })
        .collect()
}

/// The SVGs in docs/figures are what `navsim plot` draws now. After a
/// deliberate change, regenerate them with
/// `NAVSIM_UPDATE_FIGURES=1 cargo test --test batch figures`.
#[test]
fn committed_figures_match_what_the_tool_draws() {
    let update = std::env::var_os("NAVSIM_UPDATE_FIGURES").is_some();
    for (scenario, file) in example_figures() {
        let figure = navsim::plot::plot(&scenario).expect("the example draws");
        if update {
            std::fs::create_dir_all(file.parent().expect("docs/figures"))
                .expect("docs/figures exists");
            std::fs::write(&file, &figure.svg).expect("the figure is written");
            continue;
        }
        let committed = std::fs::read_to_string(&file)
            .unwrap_or_else(|_| panic!("{} is missing: regenerate the figures", file.display()));
        assert!(
            committed == figure.svg,
            "{} is stale: regenerate the figures",
            file.display()
        );
    }
}
