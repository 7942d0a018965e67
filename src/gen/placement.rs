//! Rejection sampling of non-overlapping disks on a uniform grid.
//!
//! Every obstacle is represented by the disk that circumscribes its sensing
//! zone (radius `max(a, b) + d_max`); start and target are disks too. Two
//! disks are compatible when their boundaries keep at least `gap` apart.
//! Because no radius exceeds `max_radius`, a conflicting disk can only sit
//! in the candidate's own grid cell or one of its eight neighbours, so each
//! test costs O(1) and placing K obstacles costs O(K), not O(K²).

use crate::model::Vec2;

/// Disks placed so far, bucketed by grid cell.
pub(super) struct DiskGrid {
    origin: Vec2,
    cell: f64,
    columns: usize,
    rows: usize,
    /// Indices into `disks`, one bucket per cell, row-major.
    buckets: Vec<Vec<u32>>,
    disks: Vec<(Vec2, f64)>,
    gap: f64,
}

impl DiskGrid {
    /// A grid over the rectangle `[min, max]` for disks of radius at most
    /// `max_radius` kept `gap` apart.
    pub(super) fn new(min: Vec2, max: Vec2, max_radius: f64, gap: f64) -> Self {
        let cell = 2.0 * max_radius + gap;
        let extent = max - min;
        let columns = cells_across(extent.x, cell);
        let rows = cells_across(extent.y, cell);
        DiskGrid {
            origin: min,
            cell,
            columns,
            rows,
            buckets: vec![Vec::new(); columns * rows],
            disks: Vec::new(),
            gap,
        }
    }

    /// Whether a disk at `center` with `radius` keeps `gap` from every disk placed so far.
    pub(super) fn fits(&self, center: Vec2, radius: f64) -> bool {
        let (column, row) = self.cell_of(center);
        let rows = row.saturating_sub(1)..=(row + 1).min(self.rows - 1);
        rows.flat_map(|r| {
            let columns = column.saturating_sub(1)..=(column + 1).min(self.columns - 1);
            columns.map(move |c| r * self.columns + c)
        })
        .flat_map(|bucket| &self.buckets[bucket])
        .all(|&index| {
            let (other, other_radius) = self.disks[index as usize];
            let reach = radius + other_radius + self.gap;
            (center - other).norm_squared() >= reach * reach
        })
    }

    pub(super) fn insert(&mut self, center: Vec2, radius: f64) {
        let (column, row) = self.cell_of(center);
        let index = u32::try_from(self.disks.len()).expect("fewer than 2^32 disks");
        self.buckets[row * self.columns + column].push(index);
        self.disks.push((center, radius));
    }

    fn cell_of(&self, point: Vec2) -> (usize, usize) {
        let offset = (point - self.origin) / self.cell;
        // Points are sampled inside the rectangle; clamping only guards rounding at its edge.
        let column = (offset.x.max(0.0) as usize).min(self.columns - 1);
        let row = (offset.y.max(0.0) as usize).min(self.rows - 1);
        (column, row)
    }
}

fn cells_across(length: f64, cell: f64) -> usize {
    ((length / cell).ceil() as usize).max(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_disk_closer_than_the_gap_does_not_fit_even_across_cells() {
        let mut grid = DiskGrid::new(Vec2::new(0.0, 0.0), Vec2::new(100.0, 100.0), 2.0, 1.0);
        // Cell size 5: (4.9, 0) and (9.8, 0) lie in neighbouring cells.
        grid.insert(Vec2::new(4.9, 2.0), 2.0);
        assert!(!grid.fits(Vec2::new(9.8, 2.0), 2.0));
        assert!(
            grid.fits(Vec2::new(9.0, 2.0), 1.0),
            "just beyond the gap fits"
        );
        assert!(grid.fits(Vec2::new(50.0, 50.0), 2.0));
    }
}
