//! The figure itself: the workspace with the trajectory on the left, `L(t)`
//! on a log axis on the right, drawn by plotters into SVG text or PNG pixels.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::font::{self, FAMILY};
use super::format::{encode_png, Format};
use super::legend::{self, Entry, Ink, Swatch, KEY, SOLID};
use super::legend::{COLLISION, STALL};
use super::obstacles::{self, OBSTACLE_FILL};
use super::runs::Run;
use super::trace::TracePoint;
use super::view::{thin, View};
use crate::model::{Ellipse, Robot, Scenario, Vec2};
use crate::number::Sig;
use crate::planning::ShortestPath;
use crate::solver::Outcome;

/// Pixel size of the whole figure.
const SIZE: (u32, u32) = (1100, 520);
/// Width of the workspace panel (the rest holds `L(t)`).
const MAP_WIDTH: u32 = 540;
const MARGIN: u32 = 12;
const CAPTION_FONT: u32 = 18;
const X_LABEL_AREA: u32 = 42;
const Y_LABEL_AREA: u32 = 56;
/// Vertices of the target disk and the arm's reach.
const CIRCLE_VERTICES: usize = 120;
/// How many instants the RP arm is drawn at.
const ARM_POSES: usize = 5;

const SHORTEST: RGBColor = RGBColor(60, 60, 60);
const START: RGBColor = RGBColor(44, 160, 44);
const TARGET: RGBColor = RGBColor(214, 39, 40);
const ARM: RGBColor = RGBColor(255, 127, 14);

type Failure<DB> = DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>;
type MapChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The figure of `scenario` with the paths of `runs` (the field under one
/// law or several) and the `shortest` path, encoded as `format`.
pub(super) fn render(
    scenario: &Scenario,
    runs: &[Run],
    shortest: Option<&ShortestPath>,
    format: Format,
) -> Result<Vec<u8>, String> {
    font::ensure_registered()?;
    let failed = |error: String| format!("cannot draw: {error}");
    match format {
        Format::Svg => {
            let mut svg = String::new();
            draw(
                SVGBackend::with_string(&mut svg, SIZE),
                scenario,
                runs,
                shortest,
            )
            .map_err(failed)?;
            Ok(svg.into_bytes())
        }
        Format::Png => {
            let mut rgb = vec![0; SIZE.0 as usize * SIZE.1 as usize * 3];
            draw(
                BitMapBackend::with_buffer(&mut rgb, SIZE),
                scenario,
                runs,
                shortest,
            )
            .map_err(failed)?;
            encode_png(&rgb, SIZE)
        }
    }
}

fn draw<DB: DrawingBackend>(
    backend: DB,
    scenario: &Scenario,
    runs: &[Run],
    shortest: Option<&ShortestPath>,
) -> Result<(), String> {
    let root = backend.into_drawing_area();
    let drawn = root.fill(&WHITE).and_then(|()| {
        let (map, lyapunov) = root.split_horizontally(MAP_WIDTH);
        draw_map(&map, scenario, runs, shortest)?;
        draw_lyapunov(&lyapunov, runs)?;
        root.present()
    });
    drawn.map_err(|error| error.to_string())
}

fn draw_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    scenario: &Scenario,
    runs: &[Run],
    shortest: Option<&ShortestPath>,
) -> Result<(), Failure<DB>> {
    let view = equal_scale_view(scenario, runs, area.dim_in_pixel());
    let mut chart = ChartBuilder::on(area)
        .caption(map_title(scenario, runs), (FAMILY, CAPTION_FONT))
        .margin(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(view.x.clone(), view.y.clone())?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x")
        .y_desc("y")
        .axis_desc_style((FAMILY, 15))
        .label_style((FAMILY, 12))
        .draw()?;
    let (width, height) = chart.plotting_area().dim_in_pixel();
    let view = view.with_size((f64::from(width), f64::from(height)));
    let mut ink = Ink::new(view.size);
    let mut entries = Vec::new();

    let workspace = &scenario.workspace;
    chart.draw_series(std::iter::once(Rectangle::new(
        [
            (workspace.min.x, workspace.min.y),
            (workspace.max.x, workspace.max.y),
        ],
        BLACK.mix(0.3).stroke_width(1),
    )))?;
    // Moving obstacles: faded where they were at a few instants of the
    // longest run, solid where they are at its end.
    let end = runs
        .iter()
        .map(|run| run.summary.final_time)
        .fold(0.0, f64::max);
    obstacles::draw_earlier(chart.plotting_area(), scenario, end)?;
    let shown = scenario.at(end);
    let density = obstacles::draw(chart.plotting_area(), &shown, &view, &mut ink)?;
    draw_density(&chart, &density, &mut entries)?;
    if let (Robot::RpArm(arm), Some(first)) = (&scenario.robot, runs.first()) {
        draw_arm(
            &chart,
            arm.link,
            &first.points,
            &view,
            &mut ink,
            &mut entries,
        )?;
    }
    draw_target_and_start(&chart, scenario, &view, &mut ink, &mut entries)?;
    if let Some(shortest) = shortest {
        draw_shortest_path(&chart, shortest, &view, &mut ink, &mut entries)?;
    }
    let overlaid = runs.len() > 1;
    for run in runs {
        draw_path(&chart, run, &view, &mut ink, &mut entries)?;
        draw_outcome(&chart, run, overlaid, &view, &mut ink, &mut entries)?;
    }
    legend::draw(&chart.plotting_area().strip_coord_spec(), &entries, &ink)?;
    Ok(())
}

/// The map's title: the lone run's outcome, or how many of the laws converged.
fn map_title(scenario: &Scenario, runs: &[Run]) -> String {
    match runs {
        [run] if !scenario.is_fleet() => {
            let outcome = &run.summary.result.outcome;
            format!(
                "{}: {} at t = {}",
                scenario.name,
                outcome.headline(),
                Sig(outcome.t())
            )
        }
        _ => {
            let converged = runs
                .iter()
                .filter(|run| run.summary.result.outcome.is_converged())
                .count();
            let what = if scenario.is_fleet() {
                "robots"
            } else {
                "laws"
            };
            format!(
                "{}: {converged} of {} {what} converged",
                scenario.name,
                runs.len()
            )
        }
    }
}

/// The obstacles too small to draw, as shaded cells.
fn draw_density<DB: DrawingBackend>(
    chart: &MapChart<'_, DB>,
    density: &super::density::Density,
    entries: &mut Vec<Entry>,
) -> Result<(), Failure<DB>> {
    if density.count() == 0 {
        return Ok(());
    }
    let pixels = chart.plotting_area().strip_coord_spec();
    for run in density.runs() {
        pixels.draw(&Rectangle::new(
            [run.top_left, run.bottom_right],
            OBSTACLE_FILL.mix(run.opacity).filled(),
        ))?;
    }
    entries.push(Entry {
        label: format!("{} small obstacles (shaded)", density.count()),
        swatch: Swatch::Square(OBSTACLE_FILL),
    });
    Ok(())
}

fn draw_target_and_start<DB: DrawingBackend>(
    chart: &MapChart<'_, DB>,
    scenario: &Scenario,
    view: &View,
    ink: &mut Ink,
    entries: &mut Vec<Entry>,
) -> Result<(), Failure<DB>> {
    let area = chart.plotting_area();
    // A fleet's other robots: their targets and starts, unlabelled (the
    // legend's `target` and `start` stand for all; the paths' colours tell
    // which is whose).
    for robot in scenario.fleet.iter().skip(1) {
        draw_target_disk(chart, &robot.target, view, ink)?;
        Swatch::Cross(TARGET).draw(area, (robot.target.center.x, robot.target.center.y))?;
        Swatch::Dot(START).draw(area, (robot.robot.start.x, robot.robot.start.y))?;
    }
    let target = &scenario.target;
    draw_target_disk(chart, target, view, ink)?;
    place(
        chart,
        Swatch::Cross(TARGET),
        target.center,
        "target",
        view,
        ink,
        entries,
    )?;
    place(
        chart,
        Swatch::Dot(START),
        scenario.robot.start(),
        "start",
        view,
        ink,
        entries,
    )
}

/// A target disk, filled, marked as ink.
fn draw_target_disk<DB: DrawingBackend>(
    chart: &MapChart<'_, DB>,
    target: &crate::model::Target,
    view: &View,
    ink: &mut Ink,
) -> Result<(), Failure<DB>> {
    let disk = Ellipse::circle(target.center, target.radius);
    obstacles::mark(&disk, view, ink, SOLID);
    chart.plotting_area().draw(&Polygon::new(
        obstacles::outline(&disk, CIRCLE_VERTICES),
        TARGET.mix(0.35).filled(),
    ))?;
    Ok(())
}

/// Draws `swatch` at `at`, marks it as a key point, and gives it a legend line.
fn place<DB: DrawingBackend>(
    chart: &MapChart<'_, DB>,
    swatch: Swatch,
    at: Vec2,
    label: &str,
    view: &View,
    ink: &mut Ink,
    entries: &mut Vec<Entry>,
) -> Result<(), Failure<DB>> {
    swatch.draw(chart.plotting_area(), (at.x, at.y))?;
    let (x, y) = view.to_pixel(at);
    ink.mark_segment((x - 8.0, y), (x + 8.0, y), KEY);
    ink.mark_segment((x, y - 8.0), (x, y + 8.0), KEY);
    entries.push(Entry {
        label: label.to_owned(),
        swatch,
    });
    Ok(())
}

/// The run's path through every kept point but those on the pixel of the
/// one before.
fn draw_path<DB: DrawingBackend>(
    chart: &MapChart<'_, DB>,
    run: &Run,
    view: &View,
    ink: &mut Ink,
    entries: &mut Vec<Entry>,
) -> Result<(), Failure<DB>> {
    let path = thin(
        run.points
            .iter()
            .filter(|point| point.position.iter().all(|c| c.is_finite()))
            .map(|point| (point.position.x, point.position.y)),
        |&(x, y)| chart.backend_coord(&(x, y)),
    );
    mark_polyline(&path, view, ink);
    chart
        .plotting_area()
        .draw(&PathElement::new(path, run.color.stroke_width(2)))?;
    entries.push(Entry {
        label: run.label.clone(),
        swatch: Swatch::Line(run.color, 2),
    });
    Ok(())
}

/// The shortest collision-free path, dashed, with its length in the legend.
fn draw_shortest_path<DB: DrawingBackend>(
    chart: &MapChart<'_, DB>,
    shortest: &ShortestPath,
    view: &View,
    ink: &mut Ink,
    entries: &mut Vec<Entry>,
) -> Result<(), Failure<DB>> {
    let path: Vec<(f64, f64)> = shortest.points.iter().map(|p| (p.x, p.y)).collect();
    mark_polyline(&path, view, ink);
    chart.plotting_area().draw(&DashedPathElement::new(
        path,
        6,
        4,
        SHORTEST.stroke_width(2),
    ))?;
    entries.push(Entry {
        label: format!("shortest path ({})", Sig(shortest.length)),
        swatch: Swatch::Dashed(SHORTEST),
    });
    Ok(())
}

/// Marks the segments of `path` (in data coordinates) as solid ink.
fn mark_polyline(path: &[(f64, f64)], view: &View, ink: &mut Ink) {
    let pixel = |&(x, y): &(f64, f64)| view.to_pixel(Vec2::new(x, y));
    for pair in path.windows(2) {
        ink.mark_segment(pixel(&pair[0]), pixel(&pair[1]), SOLID);
    }
}

/// Where a run that did not converge ended: the collision or the stall,
/// in the run's colour and named by its law when several are `overlaid`.
fn draw_outcome<DB: DrawingBackend>(
    chart: &MapChart<'_, DB>,
    run: &Run,
    overlaid: bool,
    view: &View,
    ink: &mut Ink,
    entries: &mut Vec<Entry>,
) -> Result<(), Failure<DB>> {
    let (collision, stall, law) = if overlaid {
        (run.color, run.color, format!("{}: ", run.label))
    } else {
        (COLLISION, STALL, String::new())
    };
    match &run.summary.result.outcome {
        Outcome::Collision { position, .. } => place(
            chart,
            Swatch::Collision(collision),
            *position,
            // `collision with …`, or `collision of the arm's body with …`
            // where the body touched (the mark is at its contact point).
            &format!("{law}{}", run.summary.result.outcome.headline()),
            view,
            ink,
            entries,
        ),
        Outcome::Stalled {
            obstacle, position, ..
        } => place(
            chart,
            Swatch::Stall(stall),
            *position,
            &match obstacle {
                Some(obstacle) => format!("{law}stalled by {obstacle}"),
                None => format!("{law}stalled"),
            },
            view,
            ink,
            entries,
        ),
        Outcome::Converged { .. } | Outcome::Timeout { .. } | Outcome::NumericalError { .. } => {
            Ok(())
        }
    }
}

/// The arm at a few evenly spaced kept instants: the revolute link from the
/// base, then the prismatic link out to the end-effector; the link's disk
/// (the arm's artificial obstacle) dashed.
fn draw_arm<DB: DrawingBackend>(
    chart: &MapChart<'_, DB>,
    link: f64,
    points: &[TracePoint],
    view: &View,
    ink: &mut Ink,
    entries: &mut Vec<Entry>,
) -> Result<(), Failure<DB>> {
    let area = chart.plotting_area();
    area.draw(&DashedPathElement::new(
        obstacles::outline(&Ellipse::circle(Vec2::zeros(), link), CIRCLE_VERTICES),
        3,
        4,
        ARM.mix(0.6).stroke_width(1),
    ))?;
    let poses: Vec<(f64, f64)> = arm_pose_indices(points)
        .into_iter()
        .filter_map(|index| points[index].joints)
        .collect();
    for (r, theta) in &poses {
        let (sin, cos) = theta.sin_cos();
        let elbow = Vec2::new(link * cos, link * sin);
        let tip = elbow * ((link + r) / link);
        for (from, to, color) in [(Vec2::zeros(), elbow, BLACK), (elbow, tip, ARM)] {
            area.draw(&PathElement::new(
                [(from.x, from.y), (to.x, to.y)],
                color.stroke_width(3),
            ))?;
            ink.mark_segment(view.to_pixel(from), view.to_pixel(to), SOLID);
        }
    }
    if !poses.is_empty() {
        area.draw(&Circle::new((0.0, 0.0), 4, BLACK.filled()))?;
        entries.push(Entry {
            label: format!("arm at {} instants", poses.len()),
            swatch: Swatch::Line(ARM, 3),
        });
    }
    Ok(())
}

/// `ARM_POSES` indices spread evenly along the path (by arc length, since
/// the robot slows down near the target), from the first to the last point.
fn arm_pose_indices(points: &[TracePoint]) -> Vec<usize> {
    let mut travelled = vec![0.0];
    for pair in points.windows(2) {
        let step = (pair[1].position - pair[0].position).norm();
        let so_far = travelled.last().copied().unwrap_or(0.0);
        travelled.push(so_far + if step.is_finite() { step } else { 0.0 });
    }
    let total = travelled.last().copied().unwrap_or(0.0);
    let mut indices: Vec<usize> = (0..ARM_POSES)
        .map(|i| {
            let wanted = total * i as f64 / (ARM_POSES - 1) as f64;
            travelled.partition_point(|&length| length < wanted)
        })
        .filter(|&index| index < points.len())
        .collect();
    indices.dedup();
    indices
}

/// `L(t)` of every run, each in its run's colour.
fn draw_lyapunov<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    runs: &[Run],
) -> Result<(), Failure<DB>> {
    let curves: Vec<Vec<(f64, f64)>> = runs
        .iter()
        .map(|run| {
            run.points
                .iter()
                .filter(|point| point.lyapunov > 0.0 && point.lyapunov.is_finite())
                .map(|point| (point.t, point.lyapunov))
                .collect()
        })
        .collect();
    let t_end = curves
        .iter()
        .filter_map(|curve| curve.last().map(|&(t, _)| t))
        .reduce(f64::max)
        .unwrap_or(1.0)
        .max(f64::MIN_POSITIVE);
    let (low, high) = curves
        .iter()
        .flatten()
        .fold((f64::INFINITY, 0.0_f64), |(low, high), &(_, l)| {
            (low.min(l), high.max(l))
        });
    let (low, high) = if curves.iter().all(Vec::is_empty) {
        (1e-6, 1.0)
    } else {
        (low / 2.0, high * 2.0)
    };
    let mut chart = ChartBuilder::on(area)
        .caption("Lyapunov function L(t) = ½‖x − e‖²", (FAMILY, CAPTION_FONT))
        .margin(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA + 8)
        .build_cartesian_2d(0.0..t_end, (low..high).log_scale())?;
    chart
        .configure_mesh()
        .light_line_style(BLACK.mix(0.06))
        .bold_line_style(BLACK.mix(0.15))
        .x_desc("t")
        .y_desc("L(t)")
        .y_label_formatter(&|value| format!("{value:.0e}"))
        .axis_desc_style((FAMILY, 15))
        .label_style((FAMILY, 12))
        .draw()?;
    for (curve, run) in curves.into_iter().zip(runs) {
        let curve = thin(curve, |point| chart.backend_coord(point));
        chart.draw_series(LineSeries::new(curve, run.color.stroke_width(2)))?;
    }
    Ok(())
}

/// The map's equal-scale view of the workspace and the runs' paths, over
/// the plotting area the chart's margins and label areas leave.
fn equal_scale_view(scenario: &Scenario, runs: &[Run], (width, height): (u32, u32)) -> View {
    let workspace = &scenario.workspace;
    let (min, max) = runs.iter().flat_map(|run| &run.points).fold(
        (workspace.min, workspace.max),
        |(min, max), point| {
            let p = point.position;
            if p.x.is_finite() && p.y.is_finite() {
                (min.inf(&p), max.sup(&p))
            } else {
                (min, max)
            }
        },
    );
    let plot_width = f64::from(width - 2 * MARGIN - Y_LABEL_AREA);
    let plot_height = f64::from(height - 2 * MARGIN - X_LABEL_AREA - CAPTION_FONT - 8);
    View::equal_scale(min, max, (plot_width, plot_height))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::{simulate_with, Limits};

    /// The target lies in the sensing zone of an obstacle beside it, and
    /// demanding 99 % progress per time constant flags the stall there (as
    /// the engine's stall test does).
    const HELD_NEAR_THE_TARGET: &str = r#"scenario "held" {
  workspace { min = (0, 0)  max = (30, 30) }
  robot point_mass { start = (5, 5) }
  target { center = (25, 25)  radius = 0.5 }
  d_max = 1
  ellipse "post" { center = (25, 22)  axes = (1, 1)  d_max = 2.5 }
  solver rk4 { dt = 0.01  t_max = 400  tolerance = 1e-3 }
}"#;

    #[test]
    fn a_stall_is_marked_where_it_happened_and_named_in_the_legend() {
        let compiled = crate::model::compile("held.nav", HELD_NEAR_THE_TARGET.as_bytes())
            .expect("the scenario compiles");
        let scenario = &compiled.file.scenarios[0];
        let strict = Limits {
            stall_progress: 0.99,
            ..Limits::default()
        };
        let mut trace = super::super::Trace::for_scenario(scenario);
        let summary = simulate_with(scenario, &strict, &mut trace);
        assert_eq!(summary.result.outcome.kind_name(), "stalled");
        let run = Run {
            label: "trajectory".to_owned(),
            color: super::super::runs::ALONE,
            points: trace.points(),
            summary,
        };
        let svg = render(scenario, &[run], None, Format::Svg).expect("it draws");
        let svg = String::from_utf8(svg).expect("SVG is text");
        assert!(svg.contains("stalled by &quot;post&quot;"), "a legend line");
        let stall_squares = svg
            .split("<rect")
            .skip(1)
            .filter(|rest| {
                rest.split('>')
                    .next()
                    .is_some_and(|tag| tag.contains("#9467BD"))
            })
            .count();
        assert_eq!(stall_squares, 2, "the marker on the map and in the legend");
    }
}
