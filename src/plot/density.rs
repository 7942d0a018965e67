//! Obstacles too small to draw one by one, merged into a raster: each cell
//! of a few pixels is shaded by the share of it they cover, so a field of
//! 100 000 specks costs as much as the pixels it spans.

use super::cells::Cells;

/// Side of a cell, in pixels.
pub(super) const CELL: f64 = 2.0;
/// Shades a cell can take; any covered cell gets at least the first, so a
/// lone speck stays visible.
const SHADES: f64 = 4.0;

/// Covered area per cell over a plotting area.
#[derive(Debug, Clone)]
pub(super) struct Density {
    cells: Cells,
    /// Covered pixels² per cell, row after row.
    covered: Vec<f64>,
    /// How many obstacles were merged in.
    count: usize,
}

/// A horizontal run of cells with one shade, in pixels of the plotting area.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Run {
    pub(super) top_left: (i32, i32),
    pub(super) bottom_right: (i32, i32),
    /// From `1 / SHADES` to 1.
    pub(super) opacity: f64,
}

impl Density {
    pub(super) fn new(size: (f64, f64)) -> Density {
        let cells = Cells::over(size, CELL);
        Density {
            cells,
            covered: vec![0.0; cells.len()],
            count: 0,
        }
    }

    /// Merges in an obstacle covering `area` pixels² around pixel `at`
    /// (one outside the area is counted but not shaded).
    pub(super) fn add(&mut self, at: (f64, f64), area: f64) {
        self.count += 1;
        if let Some(index) = self.cells.index_of(at) {
            self.covered[index] += area;
        }
    }

    pub(super) fn count(&self) -> usize {
        self.count
    }

    /// The shaded cells, runs of equal shade merged.
    pub(super) fn runs(&self) -> Vec<Run> {
        let mut runs = Vec::new();
        for (row, cells) in self.covered.chunks(self.cells.columns).enumerate() {
            let mut column = 0;
            while column < cells.len() {
                let level = shade(cells[column]);
                let start = column;
                while column < cells.len() && shade(cells[column]) == level {
                    column += 1;
                }
                if level > 0.0 {
                    runs.push(Run {
                        top_left: pixel(start, row),
                        bottom_right: pixel(column, row + 1),
                        opacity: level / SHADES,
                    });
                }
            }
        }
        runs
    }
}

/// 0 for an empty cell, else 1 to `SHADES` by the share of it covered.
fn shade(covered: f64) -> f64 {
    if covered <= 0.0 {
        return 0.0;
    }
    (covered / (CELL * CELL) * SHADES).ceil().clamp(1.0, SHADES)
}

fn pixel(column: usize, row: usize) -> (i32, i32) {
    ((column as f64 * CELL) as i32, (row as f64 * CELL) as i32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neighbouring_cells_of_one_shade_merge_and_any_speck_shows() {
        let mut density = Density::new((10.0, 4.0));
        density.add((0.5, 0.5), 0.01);
        density.add((2.5, 0.5), 0.01);
        density.add((8.5, 2.5), 100.0);
        density.add((-5.0, 1.0), 1.0);
        assert_eq!(density.count(), 4);
        assert_eq!(
            density.runs(),
            [
                Run {
                    top_left: (0, 0),
                    bottom_right: (4, 2),
                    opacity: 0.25
                },
                Run {
                    top_left: (8, 2),
                    bottom_right: (10, 4),
                    opacity: 1.0
                },
            ]
        );
    }
}
