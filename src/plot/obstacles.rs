//! The obstacles on the map: each inflated body filled, its sensing zone
//! dashed and its label written, with outlines as fine as their size on
//! screen needs; those too small to see merge into the density raster.
//! Walls are thick strokes along their curves with round joints and ends
//! (the capsule shape), their sensing zone a pale wider stroke beneath.

use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::density::Density;
use super::font::FAMILY;
use super::legend::{Ink, FAINT, SOLID};
use super::view::View;
use crate::model::{Ellipse, Scenario, Vec2, Wall};

pub(super) const OBSTACLE_FILL: RGBColor = RGBColor(150, 150, 150);
const ZONE_STROKE: RGBColor = RGBColor(90, 90, 90);
const LABEL: RGBColor = RGBColor(20, 20, 20);
const LABEL_FONT: u32 = 12;
/// An obstacle whose inflated body is narrower than this many pixels across
/// is merged into the density raster instead of drawn.
const SMALLEST_DRAWN: f64 = 2.0;
/// A label is written on an obstacle at least this many pixels across.
const SMALLEST_LABELLED: f64 = 6.0;
/// Outline vertices: about one per this many pixels of perimeter, within bounds.
const PIXELS_PER_VERTEX: f64 = 3.0;
const MIN_VERTICES: usize = 12;
const MAX_VERTICES: usize = 120;

/// Draws every obstacle of `scenario` that is large enough, marks them in
/// `ink`, and returns the rest merged into a density raster.
pub(super) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    scenario: &Scenario,
    view: &View,
    ink: &mut Ink,
) -> Result<Density, DrawingAreaErrorKind<DB::ErrorType>> {
    let mut density = Density::new(view.size);
    let inflation = scenario.robot.radius();
    let scale = view.pixels_per_unit();
    for obstacle in &scenario.obstacles {
        let body = obstacle.ellipse().grown(inflation);
        let across = 2.0 * body.semi_axes.max() * scale;
        if across < SMALLEST_DRAWN {
            let area_in_pixels = std::f64::consts::PI * body.semi_axes.product() * scale * scale;
            let at = view.to_pixel(obstacle.center);
            density.add(at, area_in_pixels);
            // A shade, not a body: the legend may lie on specks rather
            // than on the start, the target or the path.
            ink.mark(at, FAINT);
            continue;
        }
        let zone = body.grown(obstacle.effective_d_max(scenario.d_max));
        mark(&zone, view, ink, FAINT);
        mark(&body, view, ink, SOLID);
        let vertices = vertices_for(&zone, scale);
        let body_outline = outline(&body, vertices);
        area.draw(&Polygon::new(body_outline.clone(), OBSTACLE_FILL.filled()))?;
        area.draw(&PathElement::new(body_outline, BLACK.stroke_width(1)))?;
        area.draw(&DashedPathElement::new(
            outline(&zone, vertices),
            5,
            4,
            ZONE_STROKE.stroke_width(1),
        ))?;
        if let Some(label) = obstacle
            .label
            .as_deref()
            .filter(|_| across >= SMALLEST_LABELLED)
        {
            let style = TextStyle::from((FAMILY, LABEL_FONT).into_font())
                .color(&LABEL)
                .pos(Pos::new(HPos::Center, VPos::Center));
            area.draw(&Text::new(
                label,
                (obstacle.center.x, obstacle.center.y),
                &style,
            ))?;
        }
    }
    // Every wall's zone first, so that no zone covers another wall's body.
    for wall in &scenario.walls {
        let zone = wall.width + inflation + wall.effective_d_max(scenario.d_max);
        draw_band(area, wall, zone, WALL_ZONE_FILL, view, ink, FAINT)?;
    }
    for wall in &scenario.walls {
        draw_band(
            area,
            wall,
            wall.width + inflation,
            OBSTACLE_FILL,
            view,
            ink,
            SOLID,
        )?;
        draw_wall_label(area, wall)?;
    }
    Ok(density)
}

/// How many faded copies of a moving obstacle the map draws before its
/// final position.
const EARLIER_COPIES: usize = 4;
/// The faded copies' fill: the body's grey, mostly transparent.
const EARLIER_OPACITY: f64 = 0.22;

/// Draws every moving obstacle of `scenario` faded, as it was at
/// `EARLIER_COPIES` instants from 0 to before `end` (the final position is
/// drawn solid by [`draw`] on the scenario at `end`).
pub(super) fn draw_earlier<DB: DrawingBackend>(
    area: &DrawingArea<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    scenario: &Scenario,
    end: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let inflation = scenario.robot.radius();
    let fill = OBSTACLE_FILL.mix(EARLIER_OPACITY).filled();
    let instants = (0..EARLIER_COPIES).map(|k| end * k as f64 / EARLIER_COPIES as f64);
    for t in instants {
        for obstacle in scenario.obstacles.iter().filter(|o| o.moves()) {
            let body = obstacle.at(t).ellipse().grown(inflation);
            area.draw(&Polygon::new(outline(&body, MAX_VERTICES / 2), fill))?;
        }
        for wall in scenario.walls.iter().filter(|w| w.moves()) {
            let points: Vec<(f64, f64)> = wall
                .curve_at(t)
                .sample(wall.width.max(1e-3))
                .iter()
                .map(|p| (p.x, p.y))
                .collect();
            let width =
                (2.0 * (wall.width + inflation) * area.get_x_axis_pixel_range().len() as f64
                    / (area.get_x_range().end - area.get_x_range().start))
                    .max(1.0);
            let stroke = OBSTACLE_FILL
                .mix(EARLIER_OPACITY)
                .stroke_width(width as u32);
            area.draw(&PathElement::new(points, stroke))?;
        }
    }
    Ok(())
}

/// The sensing zone of a wall, drawn beneath bodies: a pale band.
const WALL_ZONE_FILL: RGBColor = RGBColor(228, 228, 228);

/// The points within `half_width` of `wall`'s curve: a stroke along it,
/// with disks at its vertices for round joints and ends, marked in `ink`
/// with `weight`.
fn draw_band<DB: DrawingBackend>(
    area: &DrawingArea<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    wall: &Wall,
    half_width: f64,
    color: RGBColor,
    view: &View,
    ink: &mut Ink,
    weight: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let scale = view.pixels_per_unit();
    let points = wall.curve.sample((wall.width / 2.0).max(1.0 / scale));
    let path: Vec<(f64, f64)> = points.iter().map(|p| (p.x, p.y)).collect();
    let pixels = (half_width * scale).max(0.5);
    let style = color
        .filled()
        .stroke_width((2.0 * pixels).round().max(1.0) as u32);
    area.draw(&PathElement::new(path.clone(), style))?;
    for &point in &path {
        area.draw(&Circle::new(point, pixels.round() as i32, color.filled()))?;
    }
    for &point in &points {
        ink.mark(view.to_pixel(point), weight);
    }
    Ok(())
}

/// A wall's label, at the middle of its curve.
fn draw_wall_label<DB: DrawingBackend>(
    area: &DrawingArea<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    wall: &Wall,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let Some(label) = wall.label.as_deref() else {
        return Ok(());
    };
    let points = wall.curve.sample(wall.width);
    let middle = points[points.len() / 2];
    let style = TextStyle::from((FAMILY, LABEL_FONT).into_font())
        .color(&LABEL)
        .pos(Pos::new(HPos::Center, VPos::Center));
    area.draw(&Text::new(label, (middle.x, middle.y), &style))
}

/// Enough vertices for the outline of `zone` to look smooth at `scale`
/// pixels per unit.
fn vertices_for(zone: &Ellipse, scale: f64) -> usize {
    let perimeter = std::f64::consts::TAU * zone.semi_axes.max() * scale;
    ((perimeter / PIXELS_PER_VERTEX).ceil() as usize).clamp(MIN_VERTICES, MAX_VERTICES)
}

/// A closed polygon of `vertices` points of `ellipse`'s boundary, the
/// first repeated at the end.
pub(super) fn outline(ellipse: &Ellipse, vertices: usize) -> Vec<(f64, f64)> {
    (0..=vertices)
        .map(|i| {
            let p = ellipse.boundary_point(std::f64::consts::TAU * i as f64 / vertices as f64);
            (p.x, p.y)
        })
        .collect()
}

/// Marks in `ink` the cells whose centres lie inside `ellipse`, and the
/// centre's cell.
pub(super) fn mark(ellipse: &Ellipse, view: &View, ink: &mut Ink, weight: f64) {
    let corner = ellipse.half_extent();
    let (left, top) = view.to_pixel(ellipse.center + Vec2::new(-corner.x, corner.y));
    let (right, bottom) = view.to_pixel(ellipse.center + Vec2::new(corner.x, -corner.y));
    ink.mark_region((left, top), (right, bottom), weight, |pixel| {
        ellipse.contains(view.to_data(pixel))
    });
    ink.mark(view.to_pixel(ellipse.center), weight);
}
