//! The map's legend, placed where it hides the least of what is drawn: the
//! drawing records its ink on a coarse grid, and the legend takes the
//! candidate spot (corners first, then edge middles) with the least ink under it.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::cells::Cells;
use super::font::FAMILY;

/// Side of an ink cell, in pixels.
const INK_CELL: f64 = 4.0;
const FONT_SIZE: u32 = 12;
const ROW_HEIGHT: i32 = 18;
const SWATCH_WIDTH: i32 = 26;
const PADDING: i32 = 6;
/// Distance kept from the plotting area's border.
const INSET: i32 = 6;

/// The colours of a lone run's collision and stall marks (several runs
/// mark theirs in their own colours).
pub(super) const COLLISION: RGBColor = RGBColor(139, 0, 0);
pub(super) const STALL: RGBColor = RGBColor(148, 103, 189);

/// How much of each cell of the plotting area is covered by something that
/// matters, with weights: a body or the path counts more than a faint zone.
#[derive(Debug, Clone)]
pub(super) struct Ink {
    cells: Cells,
    weight: Vec<f64>,
}

/// What the drawing marks: a legend over the start, the target or where the
/// run ended is the worst, then over a body or the path, then a zone or specks.
pub(super) const KEY: f64 = 100.0;
pub(super) const SOLID: f64 = 10.0;
pub(super) const FAINT: f64 = 1.0;

impl Ink {
    pub(super) fn new(size: (f64, f64)) -> Ink {
        let cells = Cells::over(size, INK_CELL);
        Ink {
            cells,
            weight: vec![0.0; cells.len()],
        }
    }

    /// Marks the cell holding pixel `(x, y)`; outside the area, nothing.
    pub(super) fn mark(&mut self, pixel: (f64, f64), weight: f64) {
        if let Some(index) = self.cells.index_of(pixel) {
            self.weight[index] = self.weight[index].max(weight);
        }
    }

    /// Marks every cell the segment from `a` to `b` crosses.
    pub(super) fn mark_segment(&mut self, a: (f64, f64), b: (f64, f64), weight: f64) {
        let length = (b.0 - a.0).hypot(b.1 - a.1);
        let steps = (length / (INK_CELL / 2.0)).ceil().clamp(1.0, 1e5) as usize;
        for i in 0..=steps {
            let s = i as f64 / steps as f64;
            self.mark((a.0 + (b.0 - a.0) * s, a.1 + (b.1 - a.1) * s), weight);
        }
    }

    /// Marks the cells whose centres `inside` accepts within the pixel box
    /// `min..max`.
    pub(super) fn mark_region(
        &mut self,
        min: (f64, f64),
        max: (f64, f64),
        weight: f64,
        inside: impl Fn((f64, f64)) -> bool,
    ) {
        let first = |v: f64| (v / INK_CELL).floor().max(0.0) as usize;
        let (column_end, row_end) = (
            ((max.0 / INK_CELL).ceil().max(0.0) as usize).min(self.cells.columns),
            ((max.1 / INK_CELL).ceil().max(0.0) as usize).min(self.cells.rows),
        );
        for row in first(min.1)..row_end {
            for column in first(min.0)..column_end {
                let center = (
                    (column as f64 + 0.5) * INK_CELL,
                    (row as f64 + 0.5) * INK_CELL,
                );
                if inside(center) {
                    let index = row * self.cells.columns + column;
                    self.weight[index] = self.weight[index].max(weight);
                }
            }
        }
    }

    /// The ink under the pixel box `top_left..bottom_right`.
    fn under(&self, top_left: (i32, i32), bottom_right: (i32, i32)) -> f64 {
        let cells = |from: i32, to: i32, count: usize| {
            let first = (f64::from(from) / INK_CELL).floor().max(0.0) as usize;
            let last = ((f64::from(to) / INK_CELL).ceil().max(0.0) as usize).min(count);
            first..last
        };
        cells(top_left.1, bottom_right.1, self.cells.rows)
            .flat_map(|row| {
                cells(top_left.0, bottom_right.0, self.cells.columns)
                    .map(move |column| row * self.cells.columns + column)
            })
            .map(|index| self.weight[index])
            .sum()
    }
}

/// The little picture before a legend line, and the marks it stands for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Swatch {
    Line(RGBColor, u32),
    Cross(RGBColor),
    Dot(RGBColor),
    Square(RGBColor),
    /// A dashed line.
    Dashed(RGBColor),
    Collision(RGBColor),
    Stall(RGBColor),
}

impl Swatch {
    /// Draws the mark centred on `at`, in `area`'s coordinates.
    pub(super) fn draw<DB: DrawingBackend, CT: CoordTranslate>(
        self,
        area: &DrawingArea<DB, CT>,
        at: CT::From,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let origin = EmptyElement::at(at);
        match self {
            Swatch::Line(color, width) => area
                .draw(&(origin + PathElement::new([(-10, 0), (10, 0)], color.stroke_width(width)))),
            Swatch::Cross(color) => {
                area.draw(&(origin + Cross::new((0, 0), 6, color.stroke_width(2))))
            }
            Swatch::Dot(color) => area.draw(&(origin + Circle::new((0, 0), 5, color.filled()))),
            Swatch::Square(color) => {
                area.draw(&(origin + Rectangle::new([(-5, -5), (5, 5)], color.filled())))
            }
            Swatch::Dashed(color) => area.draw(
                &(origin
                    + DashedPathElement::new([(-11, 0), (11, 0)], 6, 4, color.stroke_width(2))),
            ),
            Swatch::Collision(color) => area.draw(
                &(origin
                    + Circle::new((0, 0), 8, color.stroke_width(2))
                    + Cross::new((0, 0), 5, color.stroke_width(3))),
            ),
            Swatch::Stall(color) => area.draw(
                &(origin
                    + Rectangle::new([(-7, -7), (7, 7)], color.stroke_width(2))
                    + Circle::new((0, 0), 3, color.filled())),
            ),
        }
    }
}

/// One line of the legend.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Entry {
    pub(super) label: String,
    pub(super) swatch: Swatch,
}

/// Draws `entries` in a box over `area` (the map's plotting area, in
/// pixels) where `ink` has the least under it; returns the box.
pub(super) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    ink: &Ink,
) -> Result<[(i32, i32); 2], DrawingAreaErrorKind<DB::ErrorType>> {
    let font = (FAMILY, FONT_SIZE).into_font();
    let text_width = entries
        .iter()
        .map(|entry| {
            font.box_size(&entry.label)
                .map_or(0, |(width, _)| width as i32)
        })
        .max()
        .unwrap_or(0);
    let size = (
        2 * PADDING + SWATCH_WIDTH + text_width,
        2 * PADDING + ROW_HEIGHT * entries.len() as i32,
    );
    let (width, height) = area.dim_in_pixel();
    let top_left = least_covered(ink, size, (width as i32, height as i32));
    let bottom_right = (top_left.0 + size.0, top_left.1 + size.1);
    area.draw(&Rectangle::new(
        [top_left, bottom_right],
        WHITE.mix(0.9).filled(),
    ))?;
    area.draw(&Rectangle::new(
        [top_left, bottom_right],
        BLACK.mix(0.4).stroke_width(1),
    ))?;
    let style = TextStyle::from(font).pos(Pos::new(HPos::Left, VPos::Center));
    for (row, entry) in entries.iter().enumerate() {
        let y = top_left.1 + PADDING + ROW_HEIGHT * row as i32 + ROW_HEIGHT / 2;
        let x = top_left.0 + PADDING;
        entry.swatch.draw(area, (x + SWATCH_WIDTH / 2 - 2, y))?;
        area.draw(&Text::new(
            entry.label.as_str(),
            (x + SWATCH_WIDTH, y),
            &style,
        ))?;
    }
    Ok([top_left, bottom_right])
}

/// The top-left corner of the candidate box of `size` with the least ink
/// under it; ties go to the earlier candidate (upper left first).
fn least_covered(ink: &Ink, size: (i32, i32), area: (i32, i32)) -> (i32, i32) {
    let left = INSET;
    let right = (area.0 - size.0 - INSET).max(INSET);
    let top = INSET;
    let bottom = (area.1 - size.1 - INSET).max(INSET);
    let (center_x, center_y) = ((left + right) / 2, (top + bottom) / 2);
    let candidates = [
        (left, top),
        (right, top),
        (left, bottom),
        (right, bottom),
        (center_x, top),
        (center_x, bottom),
        (left, center_y),
        (right, center_y),
    ];
    let mut best = candidates[0];
    let mut best_ink = f64::INFINITY;
    for candidate in candidates {
        let under = ink.under(candidate, (candidate.0 + size.0, candidate.1 + size.1));
        if under < best_ink {
            best = candidate;
            best_ink = under;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_legend_leaves_the_inked_upper_left_for_the_free_upper_right() {
        let mut ink = Ink::new((200.0, 100.0));
        ink.mark_segment((0.0, 10.0), (60.0, 10.0), SOLID);
        assert_eq!(least_covered(&ink, (50, 30), (200, 100)), (144, 6));
    }

    #[test]
    fn a_region_marks_only_the_cells_inside_it() {
        let mut ink = Ink::new((40.0, 40.0));
        ink.mark_region((0.0, 0.0), (40.0, 40.0), SOLID, |(x, y)| x < 8.0 && y < 8.0);
        assert_eq!(ink.under((0, 0), (40, 40)), 4.0 * SOLID);
        assert_eq!(ink.under((8, 8), (40, 40)), 0.0);
    }
}
