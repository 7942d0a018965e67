//! `navsim plot`: well-formed SVG with the expected elements, PNG with its
//! pixels, a legend that hides nothing, dopri5 paths that follow the curve,
//! a size that follows the pixels, and the committed figures of the
//! examples are what the tool draws today.

use std::path::{Path, PathBuf};

use navsim::model::{compile, Scenario, SolverSettings, Vec2};
use navsim::plot::{Format, Trace};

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
    let svg = example_svg("examples/fig1.nav");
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
    let svg = example_svg("examples/fig4_rp_arm.nav");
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
        let figure = navsim::plot::plot(&scenario, Format::Svg).expect("the example draws");
        if update {
            std::fs::create_dir_all(file.parent().expect("docs/figures"))
                .expect("docs/figures exists");
            std::fs::write(&file, &figure.bytes).expect("the figure is written");
            continue;
        }
        let committed = std::fs::read_to_string(&file)
            .unwrap_or_else(|_| panic!("{} is missing: regenerate the figures", file.display()));
        assert!(
            committed.as_bytes() == figure.bytes,
            "{} is stale: regenerate the figures",
            file.display()
        );
    }
}

/// The figure of `example` (a file under examples/) as SVG text.
fn example_svg(example: &str) -> String {
    let bytes = plot_example(example, "figure.svg");
    String::from_utf8(bytes).expect("SVG is text")
}

/// The bytes `navsim plot example -o name` writes, checking it succeeds.
fn plot_example(example: &str, name: &str) -> Vec<u8> {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let target = out(dir.path(), name);
    let output = navsim(crate_dir(), &["plot", example, "-o", &target]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    std::fs::read(&target).expect("the figure was written")
}

/// The `x,y` pixels of an SVG `points` attribute.
fn points_of(node: roxmltree::Node<'_, '_>) -> Vec<(f64, f64)> {
    node.attribute("points")
        .unwrap_or_default()
        .split_whitespace()
        .filter_map(|pair| {
            let (x, y) = pair.split_once(',')?;
            Some((x.parse().ok()?, y.parse().ok()?))
        })
        .collect()
}

fn elements<'a>(
    document: &'a roxmltree::Document<'_>,
    tag: &'a str,
) -> impl Iterator<Item = roxmltree::Node<'a, 'a>> + 'a {
    document
        .descendants()
        .filter(move |node| node.has_tag_name(tag))
}

#[test]
fn a_collision_is_marked_and_named_and_obstacle_labels_are_drawn() {
    let svg = example_svg("examples/trap.nav");
    let document = parse(&svg);
    let texts = texts(&document);
    assert!(texts.contains(&"wall"), "the wall's label: {texts:?}");
    assert!(
        texts.contains(&"collision with \"wall\""),
        "a legend line for the collision: {texts:?}"
    );
    let marker_rings = elements(&document, "circle")
        .filter(|node| node.attribute("stroke") == Some("#8B0000"))
        .count();
    assert_eq!(marker_rings, 2, "the marker on the map and in the legend");
    let fig1 = example_svg("examples/fig1.nav");
    assert!(
        texts_of(&fig1).contains(&"big".to_owned()),
        "fig1 labels `big`"
    );
}

fn texts_of(svg: &str) -> Vec<String> {
    texts(&parse(svg)).into_iter().map(str::to_owned).collect()
}

/// The legend's box: the one translucent white rectangle.
fn legend_box(document: &roxmltree::Document<'_>) -> [(f64, f64); 2] {
    let boxes: Vec<[(f64, f64); 2]> = elements(document, "rect")
        .filter(|node| node.attribute("fill") == Some("#FFFFFF"))
        .filter(|node| node.attribute("opacity") == Some("0.9"))
        .map(|node| {
            let number = |name| -> f64 {
                node.attribute(name)
                    .and_then(|value| value.parse().ok())
                    .unwrap_or_else(|| panic!("a legend rect has `{name}`"))
            };
            let (x, y) = (number("x"), number("y"));
            [(x, y), (x + number("width"), y + number("height"))]
        })
        .collect();
    assert_eq!(boxes.len(), 1, "one legend box");
    boxes[0]
}

/// Whether `p` lies inside the polygon `ring` (even–odd rule).
fn inside_polygon(p: (f64, f64), ring: &[(f64, f64)]) -> bool {
    let mut inside = false;
    for (i, &a) in ring.iter().enumerate() {
        let b = ring[(i + 1) % ring.len()];
        if (a.1 > p.1) != (b.1 > p.1) && p.0 < a.0 + (p.1 - a.1) / (b.1 - a.1) * (b.0 - a.0) {
            inside = !inside;
        }
    }
    inside
}

#[test]
fn the_legend_covers_no_obstacle_target_or_path_where_a_free_spot_exists() {
    for example in [
        "examples/fig1.nav",
        "examples/fig2.nav",
        "examples/trap.nav",
        "examples/corridor.nav",
        "examples/rotated.nav",
    ] {
        let svg = example_svg(example);
        let document = parse(&svg);
        let [min, max] = legend_box(&document);
        let in_box = |&(x, y): &(f64, f64)| x >= min.0 && x <= max.0 && y >= min.1 && y <= max.1;
        let obstacles_and_target: Vec<Vec<(f64, f64)>> =
            elements(&document, "polygon").map(points_of).collect();
        for ring in &obstacles_and_target {
            assert!(
                !ring.iter().any(in_box),
                "{example}: the legend covers {ring:?}"
            );
            let corners = [min, max, (min.0, max.1), (max.0, min.1)];
            assert!(
                !corners.iter().any(|&corner| inside_polygon(corner, ring)),
                "{example}: the legend lies on {ring:?}"
            );
        }
        let path = elements(&document, "polyline")
            .find(|node| node.attribute("stroke") == Some("#1F77B4"))
            .map(points_of)
            .expect("the trajectory");
        let covered: Vec<_> = path.iter().filter(|point| in_box(point)).collect();
        assert!(
            covered.is_empty(),
            "{example}: the legend covers the path at {covered:?}"
        );
    }
}

#[test]
fn a_png_output_is_a_png_of_the_figure_size_and_other_extensions_are_refused() {
    let bytes = plot_example("examples/fig1.nav", "fig1.png");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG magic bytes");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be =
        |at: usize| u32::from_be_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
    assert_eq!((be(16), be(20)), (1100, 520), "width and height");
    assert!(
        bytes.len() > 20_000,
        "text and lines were drawn: {} bytes",
        bytes.len()
    );

    let dir = tempfile::tempdir().expect("a temporary directory");
    for refused in ["fig1.jpg", "fig1"] {
        let output = navsim(
            crate_dir(),
            &["plot", "examples/fig1.nav", "-o", &out(dir.path(), refused)],
        );
        assert_eq!(
            output.status.code(),
            Some(2),
            "{refused}: {}",
            stderr(&output)
        );
        assert_stderr_contains(&output, "`.svg` or `.png`");
        assert!(
            !dir.path().join(refused).exists(),
            "{refused} was not written"
        );
    }
}

/// The distance from `p` to the polyline `line`.
fn distance_to(p: Vec2, line: &[Vec2]) -> f64 {
    line.windows(2)
        .map(|pair| {
            let (a, b) = (pair[0], pair[1]);
            let ab = b - a;
            let s = ((p - a).dot(&ab) / ab.norm_squared().max(f64::MIN_POSITIVE)).clamp(0.0, 1.0);
            (a + ab * s - p).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

fn traced(scenario: &Scenario) -> Vec<Vec2> {
    let mut trace = Trace::for_scenario(scenario);
    navsim::solver::simulate(scenario, &mut trace);
    trace.points().iter().map(|point| point.position).collect()
}

/// dopri5 at loose tolerances takes long steps; drawn as chords they stray
/// from the path a fine rk4 run traces. The dense output keeps the drawn
/// line within 0.005 units (a thirteenth of a pixel in fig1); the chords
/// stray 0.017.
#[test]
fn a_dopri5_path_is_drawn_along_the_curve_not_through_its_chords() {
    let bytes = std::fs::read(crate_dir().join("examples/dopri5.nav")).expect("the example");
    let mut scenario = compile("dopri5.nav", &bytes)
        .expect("the example compiles")
        .file
        .scenarios
        .remove(0);
    scenario.solver = SolverSettings::Dopri5 {
        rtol: 1e-6,
        atol: 1e-8,
        t_max: 2000.0,
        tolerance: 1e-3,
    };
    let drawn = traced(&scenario);
    let mut reference = scenario.clone();
    reference.solver = SolverSettings::Rk4 {
        dt: 1e-3,
        t_max: 2000.0,
        tolerance: 1e-3,
    };
    let worst = traced(&reference)
        .iter()
        .map(|&p| distance_to(p, &drawn))
        .fold(0.0, f64::max);
    assert!(
        worst < 0.005,
        "the drawn path strays {worst} from the curve"
    );
}

/// A field of 20 000 obstacles once made a 40 MB SVG, one polygon of 121
/// vertices and a dashed zone per speck; merged into a density raster it
/// costs what its pixels do.
#[test]
fn a_big_field_plots_within_a_size_budget() {
    use navsim::gen::{generate, GenSettings, ObstacleCount};
    let settings = GenSettings {
        seed: 3,
        obstacles: ObstacleCount {
            min: 20_000,
            max: 20_000,
        },
        workspace: Some(450.0),
        d_max: 0.4,
        gap: 0.1,
        semi_axes: (0.1, 0.6),
        ..GenSettings::default()
    };
    let scenario = generate(&settings, 0).expect("the field fits").scenario;
    let figure = navsim::plot::plot(&scenario, Format::Svg).expect("the field draws");
    assert!(
        figure.bytes.len() < 1_500_000,
        "{} bytes for 20 000 specks",
        figure.bytes.len()
    );
    let svg = String::from_utf8(figure.bytes).expect("SVG is text");
    let texts = texts_of(&svg);
    assert!(
        texts
            .iter()
            .any(|text| text == "20000 small obstacles (shaded)"),
        "{texts:?}"
    );
}

/// The `stroke` colours of the SVG's polylines (paths and `L(t)` curves).
fn polyline_strokes(document: &roxmltree::Document<'_>) -> Vec<String> {
    elements(document, "polyline")
        .filter_map(|node| node.attribute("stroke").map(str::to_owned))
        .collect()
}

/// `navsim plot --law A --law B`: one figure, a legend line per law (its
/// spec) and one for the dashed shortest path, each law's path and `L(t)`
/// in a colour of its own; the lone figure keeps its one path colour.
#[test]
fn two_laws_overlay_their_paths_in_distinct_colours_beside_the_shortest_path() {
    let dir = tempfile::tempdir().expect("temp dir");
    let svg = dir.path().join("laws.svg");
    let svg_arg = svg.to_string_lossy().into_owned();
    let args = [
        "plot",
        "examples/fig1.nav",
        "--law",
        "paper",
        "--law",
        "apf { eta = 2 }",
        "-o",
        &svg_arg,
    ];
    let output = navsim(crate_dir(), &args);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_stderr_contains(&output, "fig1 under apf { eta = 2 }: ");
    let text = std::fs::read_to_string(&svg).expect("the figure is written");
    let document = parse(&text);
    let texts = texts(&document);
    for label in ["paper", "apf { eta = 2 }"] {
        assert!(
            texts.contains(&label),
            "no legend line `{label}` in {texts:?}"
        );
    }
    assert!(!texts.contains(&"trajectory"), "{texts:?}");
    assert!(
        texts.iter().any(|text| text.starts_with("shortest path (")),
        "{texts:?}"
    );
    assert!(
        texts
            .iter()
            .any(|text| text.starts_with("fig1: ") && text.ends_with(" of 2 laws converged")),
        "{texts:?}"
    );
    let strokes = polyline_strokes(&document);
    let first = strokes.iter().filter(|s| *s == "#0072B2").count();
    let second = strokes.iter().filter(|s| *s == "#D55E00").count();
    assert!(
        first >= 2 && second >= 2,
        "each law's path and L(t): {strokes:?}"
    );

    let lone = example_svg("examples/fig1.nav");
    let lone_strokes = polyline_strokes(&parse(&lone));
    assert!(
        !lone_strokes
            .iter()
            .any(|s| s == "#0072B2" || s == "#D55E00"),
        "a lone run keeps its colour: {lone_strokes:?}"
    );
}

#[test]
fn a_fleet_figure_draws_every_robot_with_its_legend_line_and_outcome() {
    let svg = example_svg("examples/robots/swap4.nav");
    let texts = texts_of(&svg);
    assert!(
        texts.contains(&"swap4: 0 of 4 robots converged".to_owned()),
        "{texts:?}"
    );
    for (robot, other) in [("a", "d"), ("b", "c"), ("c", "b"), ("d", "a")] {
        assert!(texts.contains(&format!("robot \"{robot}\"")), "{texts:?}");
        let collision = format!("robot \"{robot}\": collision with robot \"{other}\"");
        assert!(texts.contains(&collision), "{collision} in {texts:?}");
    }
    // One path per robot, each in a colour of its own.
    let document = parse(&svg);
    let mut colours: Vec<&str> = elements(&document, "polyline")
        .filter(|node| node.attribute("stroke-width") == Some("2"))
        .filter_map(|node| node.attribute("stroke"))
        .collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(colours.len() >= 4, "{colours:?}");
}
