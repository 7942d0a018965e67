//! The figure itself: the workspace with the trajectory on the left, `L(t)`
//! on a log axis on the right, drawn by plotters into an SVG string.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::trace::TracePoint;
use crate::model::{Obstacle, Robot, Scenario, Vec2};

/// Pixel size of the whole figure.
const WIDTH: u32 = 1100;
const HEIGHT: u32 = 520;
/// Width of the workspace panel (the rest holds `L(t)`).
const MAP_WIDTH: u32 = 540;
const MARGIN: u32 = 12;
const CAPTION_FONT: u32 = 18;
const X_LABEL_AREA: u32 = 42;
const Y_LABEL_AREA: u32 = 56;
const FONT: &str = "sans-serif";
/// Vertices of the polygons that stand for ellipses.
const ELLIPSE_VERTICES: usize = 120;
/// How many instants the RP arm is drawn at.
const ARM_POSES: usize = 5;

const OBSTACLE_FILL: RGBColor = RGBColor(150, 150, 150);
const ZONE_STROKE: RGBColor = RGBColor(90, 90, 90);
const PATH: RGBColor = RGBColor(31, 119, 180);
const START: RGBColor = RGBColor(44, 160, 44);
const TARGET: RGBColor = RGBColor(214, 39, 40);
const ARM: RGBColor = RGBColor(255, 127, 14);

type Failure = DrawingAreaErrorKind<std::io::Error>;

/// What the figure shows besides the scenario and its trajectory.
pub struct Caption<'a> {
    /// The run's outcome, as `converged` or `collision with #2 at t = 3.1`.
    pub outcome: &'a str,
}

/// The SVG text of the figure of `scenario` along `points`.
pub fn render(
    scenario: &Scenario,
    points: &[TracePoint],
    caption: &Caption<'_>,
) -> Result<String, String> {
    let mut svg = String::new();
    draw(&mut svg, scenario, points, caption).map_err(|error| error.to_string())?;
    Ok(svg)
}

fn draw(
    svg: &mut String,
    scenario: &Scenario,
    points: &[TracePoint],
    caption: &Caption<'_>,
) -> Result<(), Failure> {
    let root = SVGBackend::with_string(svg, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE)?;
    let (map, lyapunov) = root.split_horizontally(MAP_WIDTH);
    draw_map(&map, scenario, points, caption)?;
    draw_lyapunov(&lyapunov, points)?;
    root.present()
}

fn draw_map(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    scenario: &Scenario,
    points: &[TracePoint],
    caption: &Caption<'_>,
) -> Result<(), Failure> {
    let (x_range, y_range) = equal_scale_view(scenario, points, area.dim_in_pixel());
    let title = format!("{}: {}", scenario.name, caption.outcome);
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, CAPTION_FONT))
        .margin(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(x_range, y_range)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x")
        .y_desc("y")
        .axis_desc_style((FONT, 15))
        .label_style((FONT, 12))
        .draw()?;

    let workspace = &scenario.workspace;
    chart.draw_series(std::iter::once(Rectangle::new(
        [
            (workspace.min.x, workspace.min.y),
            (workspace.max.x, workspace.max.y),
        ],
        BLACK.mix(0.3).stroke_width(1),
    )))?;
    for obstacle in &scenario.obstacles {
        let d_max = obstacle.effective_d_max(scenario.d_max);
        let inflation = scenario.robot.radius();
        let body = ellipse_outline(obstacle, inflation);
        chart.draw_series(std::iter::once(Polygon::new(
            body.clone(),
            OBSTACLE_FILL.filled(),
        )))?;
        chart.draw_series(std::iter::once(PathElement::new(
            body,
            BLACK.stroke_width(1),
        )))?;
        let zone = ellipse_outline(obstacle, inflation + d_max);
        chart.draw_series(std::iter::once(DashedPathElement::new(
            zone,
            5,
            4,
            ZONE_STROKE.stroke_width(1),
        )))?;
    }
    if let Robot::RpArm(arm) = &scenario.robot {
        draw_arm(&mut chart, arm.link, points)?;
    }
    draw_target_and_start(&mut chart, scenario)?;
    let path = points
        .iter()
        .map(|point| (point.position.x, point.position.y));
    chart
        .draw_series(LineSeries::new(path, PATH.stroke_width(2)))?
        .label("trajectory")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], PATH.stroke_width(2)));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font((FONT, 12))
        .draw()
}

type MapChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn draw_target_and_start(chart: &mut MapChart<'_, '_>, scenario: &Scenario) -> Result<(), Failure> {
    let target = &scenario.target;
    let disk = circle_outline(target.center, target.radius);
    chart.draw_series(std::iter::once(Polygon::new(
        disk,
        TARGET.mix(0.35).filled(),
    )))?;
    let (x, y) = (target.center.x, target.center.y);
    chart
        .draw_series(std::iter::once(Cross::new(
            (x, y),
            6,
            TARGET.stroke_width(2),
        )))?
        .label("target")
        .legend(|(x, y)| Cross::new((x + 9, y), 5, TARGET.stroke_width(2)));
    let start = scenario.robot.start();
    chart
        .draw_series(std::iter::once(Circle::new(
            (start.x, start.y),
            5,
            START.filled(),
        )))?
        .label("start")
        .legend(|(x, y)| Circle::new((x + 9, y), 4, START.filled()));
    Ok(())
}

/// The arm at a few evenly spaced kept instants: the revolute link from the
/// base, then the prismatic link out to the end-effector; the link's disk
/// (the arm's artificial obstacle) dashed.
fn draw_arm(chart: &mut MapChart<'_, '_>, link: f64, points: &[TracePoint]) -> Result<(), Failure> {
    let reach = circle_outline(Vec2::zeros(), link);
    chart.draw_series(std::iter::once(DashedPathElement::new(
        reach,
        3,
        4,
        ARM.mix(0.6).stroke_width(1),
    )))?;
    let poses: Vec<(f64, f64)> = arm_pose_indices(points)
        .into_iter()
        .filter_map(|index| points[index].joints)
        .collect();
    for (r, theta) in &poses {
        let (sin, cos) = theta.sin_cos();
        let elbow = (link * cos, link * sin);
        let tip = ((link + r) * cos, (link + r) * sin);
        chart.draw_series(std::iter::once(PathElement::new(
            [(0.0, 0.0), elbow],
            BLACK.stroke_width(3),
        )))?;
        chart.draw_series(std::iter::once(PathElement::new(
            [elbow, tip],
            ARM.stroke_width(3),
        )))?;
    }
    if !poses.is_empty() {
        chart
            .draw_series(std::iter::once(Circle::new((0.0, 0.0), 4, BLACK.filled())))?
            .label(format!("arm at {} instants", poses.len()))
            .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], ARM.stroke_width(3)));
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

fn draw_lyapunov(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    points: &[TracePoint],
) -> Result<(), Failure> {
    let curve: Vec<(f64, f64)> = points
        .iter()
        .filter(|point| point.lyapunov > 0.0 && point.lyapunov.is_finite())
        .map(|point| (point.t, point.lyapunov))
        .collect();
    let t_end = curve.last().map_or(1.0, |&(t, _)| t).max(f64::MIN_POSITIVE);
    let (low, high) = curve
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(low, high), &(_, l)| {
            (low.min(l), high.max(l))
        });
    let (low, high) = if curve.is_empty() {
        (1e-6, 1.0)
    } else {
        (low / 2.0, high * 2.0)
    };
    let mut chart = ChartBuilder::on(area)
        .caption("Lyapunov function L(t) = ½‖x − e‖²", (FONT, CAPTION_FONT))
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
        .axis_desc_style((FONT, 15))
        .label_style((FONT, 12))
        .draw()?;
    chart.draw_series(LineSeries::new(curve, PATH.stroke_width(2)))?;
    Ok(())
}

/// Data ranges covering the workspace and the path with one scale on both
/// axes: the shorter side is widened until a unit is as many pixels across
/// as up, so circles look round.
fn equal_scale_view(
    scenario: &Scenario,
    points: &[TracePoint],
    (width, height): (u32, u32),
) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let workspace = &scenario.workspace;
    let (min, max) = points
        .iter()
        .fold((workspace.min, workspace.max), |(min, max), point| {
            let p = point.position;
            if p.x.is_finite() && p.y.is_finite() {
                (min.inf(&p), max.sup(&p))
            } else {
                (min, max)
            }
        });
    let plot_width = f64::from(width - 2 * MARGIN - Y_LABEL_AREA);
    let plot_height = f64::from(height - 2 * MARGIN - X_LABEL_AREA - CAPTION_FONT - 8);
    let span = max - min;
    let scale = (span.x / plot_width)
        .max(span.y / plot_height)
        .max(f64::EPSILON);
    let center = (min + max) / 2.0;
    let half = Vec2::new(plot_width, plot_height) * scale / 2.0;
    (
        center.x - half.x..center.x + half.x,
        center.y - half.y..center.y + half.y,
    )
}

/// The outline of `obstacle` with both semi-axes grown by `grow`, rotated.
fn ellipse_outline(obstacle: &Obstacle, grow: f64) -> Vec<(f64, f64)> {
    let (sin, cos) = obstacle.angle.sin_cos();
    let a = obstacle.semi_axes.x + grow;
    let b = obstacle.semi_axes.y + grow;
    outline(|phi| {
        let (along, across) = (a * phi.cos(), b * phi.sin());
        (
            obstacle.center.x + cos * along - sin * across,
            obstacle.center.y + sin * along + cos * across,
        )
    })
}

fn circle_outline(center: Vec2, radius: f64) -> Vec<(f64, f64)> {
    outline(|phi| (center.x + radius * phi.cos(), center.y + radius * phi.sin()))
}

/// A closed polygon: the first vertex repeated at the end.
fn outline(at: impl Fn(f64) -> (f64, f64)) -> Vec<(f64, f64)> {
    (0..=ELLIPSE_VERTICES)
        .map(|i| at(std::f64::consts::TAU * i as f64 / ELLIPSE_VERTICES as f64))
        .collect()
}
