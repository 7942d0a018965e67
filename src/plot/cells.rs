//! A grid of square cells over a plotting area, in pixels from its top-left
//! corner: the density raster and the legend's ink map both count per cell.

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Cells {
    pub(super) columns: usize,
    pub(super) rows: usize,
    /// Side of a cell, in pixels.
    pub(super) side: f64,
}

impl Cells {
    /// Enough cells of `side` pixels to cover `width × height` (at least one).
    pub(super) fn over((width, height): (f64, f64), side: f64) -> Cells {
        Cells {
            columns: (width / side).ceil().max(1.0) as usize,
            rows: (height / side).ceil().max(1.0) as usize,
            side,
        }
    }

    pub(super) fn len(&self) -> usize {
        self.columns * self.rows
    }

    /// The index (row after row) of the cell holding pixel `(x, y)`, or
    /// `None` outside the grid.
    pub(super) fn index_of(&self, (x, y): (f64, f64)) -> Option<usize> {
        let (column, row) = ((x / self.side).floor(), (y / self.side).floor());
        let inside = column >= 0.0
            && row >= 0.0
            && (column as usize) < self.columns
            && (row as usize) < self.rows;
        inside.then(|| row as usize * self.columns + column as usize)
    }
}
