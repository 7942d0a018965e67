//! A uniform grid over the obstacles' sensing zones, so the obstacle sum of
//! eq. (5) visits only the obstacles near the robot.
//!
//! Outside its sensing zone an obstacle contributes exactly nothing
//! (`α_l = 0`, Definition 3), so summing over the obstacles whose zone box
//! contains the point, in ascending index order, adds the same terms in the
//! same order as the plain sum over all of them: the result is identical to
//! the last bit. Two things make that hold:
//!
//! - each box is the exact bounding box of the rotated, inflated zone ellipse
//!   (semi-axes `a + r_p + d_max`, `b + r_p + d_max`), padded by far more than
//!   the rounding error of any evaluation of `D_l < 1`, so no point the
//!   engine counts as inside a zone lies outside its box;
//! - zones too large for their box to mean anything in floating point
//!   (semi-axes past [`HUGE_EXTENT`], where `1/A²` underflows and `D_l`
//!   evaluates to 0 everywhere) are kept in a list returned at every point.
//!
//! The grid is built once per scenario; a query allocates nothing and costs
//! two multiplications, two comparisons and a slice lookup.

use crate::model::{Obstacle, Scenario, Vec2};

/// Half-extents above this are treated as covering the whole plane: the
/// engine's `1/A²` is then below `1e-300` and `D_l` is 0 at any distance.
pub const HUGE_EXTENT: f64 = 1e150;

/// A zone box spanning more cells than this (in x times y) is not stored in
/// the cells but in the list returned everywhere, which bounds the grid's
/// memory by `MAX_CELLS_PER_BOX · q` entries however the zones overlap.
const MAX_CELLS_PER_BOX: usize = 64;

/// Relative padding of every box: many orders of magnitude above the few
/// ulps of rounding in `D_l`, many below any geometric meaning.
const RELATIVE_PAD: f64 = 1e-9;

/// An axis-aligned box `[min, max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub min: Vec2,
    pub max: Vec2,
}

impl Aabb {
    /// The padded bounding box of the sensing zone of `obstacle` for a robot
    /// of radius `robot_radius`, with the zone margin `d_max` in force.
    ///
    /// For an ellipse with semi-axes `A`, `B` rotated by `φ`, the half-widths
    /// are `hypot(A cos φ, B sin φ)` and `hypot(A sin φ, B cos φ)`.
    pub fn of_sensing_zone(obstacle: &Obstacle, robot_radius: f64, d_max: f64) -> Aabb {
        let a = obstacle.semi_axes.x + robot_radius + d_max;
        let b = obstacle.semi_axes.y + robot_radius + d_max;
        let (sin, cos) = obstacle.angle.sin_cos();
        let half = Vec2::new((a * cos).hypot(b * sin), (a * sin).hypot(b * cos));
        let c = obstacle.center;
        let pad = |h: f64, c: f64| h * (1.0 + RELATIVE_PAD) + c.abs() * 8.0 * f64::EPSILON;
        let half = Vec2::new(pad(half.x, c.x), pad(half.y, c.y));
        Aabb {
            min: c - half,
            max: c + half,
        }
    }

    pub fn contains(&self, p: Vec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    fn width(&self) -> f64 {
        self.max.x - self.min.x
    }

    fn height(&self) -> f64 {
        self.max.y - self.min.y
    }

    /// False for boxes that cannot be placed in a grid: non-finite, or so
    /// large that the zone test no longer depends on the distance.
    fn is_gridable(&self) -> bool {
        let finite = self.min.x.is_finite()
            && self.min.y.is_finite()
            && self.max.x.is_finite()
            && self.max.y.is_finite();
        finite && self.width() <= HUGE_EXTENT && self.height() <= HUGE_EXTENT
    }
}

/// The sensing-zone boxes of every obstacle of `scenario`, in source order.
pub fn sensing_zone_boxes(scenario: &Scenario) -> Vec<Aabb> {
    let radius = scenario.robot.radius();
    scenario
        .obstacles
        .iter()
        .map(|o| Aabb::of_sensing_zone(o, radius, o.effective_d_max(scenario.d_max)))
        .collect()
}

/// Obstacle indices bucketed by grid cell (compressed rows: the entries of
/// cell `k` are `entries[cell_start[k]..cell_start[k + 1]]`, ascending).
#[derive(Debug, Clone)]
pub struct ZoneGrid {
    origin: Vec2,
    inv_cell: f64,
    cols: usize,
    rows: usize,
    cell_start: Vec<u32>,
    entries: Vec<u32>,
    /// Obstacles whose zone box is too large for the cells, ascending.
    everywhere: Vec<u32>,
}

impl ZoneGrid {
    /// The grid over the sensing zones of `scenario`.
    pub fn for_scenario(scenario: &Scenario) -> ZoneGrid {
        ZoneGrid::new(&sensing_zone_boxes(scenario))
    }

    /// The grid over `boxes`; candidate `i` stands for `boxes[i]`.
    ///
    /// # Panics
    /// With more than `u32::MAX` boxes, far beyond what fits in memory as
    /// obstacles anyway.
    pub fn new(boxes: &[Aabb]) -> ZoneGrid {
        assert!(u32::try_from(boxes.len()).is_ok(), "too many obstacles");
        let gridable: Vec<usize> = (0..boxes.len())
            .filter(|&i| boxes[i].is_gridable())
            .collect();
        let Some(extent) = union(gridable.iter().map(|&i| boxes[i])) else {
            return ZoneGrid::empty((0..boxes.len() as u32).collect());
        };
        let cell = cell_size(&extent, gridable.iter().map(|&i| boxes[i]));
        let mut grid = ZoneGrid {
            origin: extent.min,
            inv_cell: 1.0 / cell,
            cols: cell_count(extent.width(), cell),
            rows: cell_count(extent.height(), cell),
            cell_start: Vec::new(),
            entries: Vec::new(),
            everywhere: Vec::new(),
        };
        grid.fill(boxes);
        grid
    }

    fn empty(everywhere: Vec<u32>) -> ZoneGrid {
        ZoneGrid {
            origin: Vec2::zeros(),
            inv_cell: 0.0,
            cols: 0,
            rows: 0,
            cell_start: vec![0],
            entries: Vec::new(),
            everywhere,
        }
    }

    /// Buckets every box in two passes (count, then place), visiting boxes in
    /// ascending order so every cell's list comes out ascending.
    fn fill(&mut self, boxes: &[Aabb]) {
        let ncells = self.cols * self.rows;
        let mut counts = vec![0u32; ncells + 1];
        let placement: Vec<Option<CellRange>> = boxes.iter().map(|b| self.cell_range(b)).collect();
        for (i, range) in placement.iter().enumerate() {
            match range {
                Some(r) => r.for_each_cell(self.cols, |k| counts[k + 1] += 1),
                None => self.everywhere.push(i as u32),
            }
        }
        for k in 0..ncells {
            counts[k + 1] += counts[k];
        }
        let mut next = counts.clone();
        self.entries = vec![0; counts[ncells] as usize];
        for (i, range) in placement.iter().enumerate() {
            if let Some(r) = range {
                r.for_each_cell(self.cols, |k| {
                    self.entries[next[k] as usize] = i as u32;
                    next[k] += 1;
                });
            }
        }
        self.cell_start = counts;
    }

    /// The cells a box overlaps, or `None` when it belongs in `everywhere`.
    fn cell_range(&self, b: &Aabb) -> Option<CellRange> {
        if !b.is_gridable() {
            return None;
        }
        let (x0, x1) = (self.col_clamped(b.min.x), self.col_clamped(b.max.x));
        let (y0, y1) = (self.row_clamped(b.min.y), self.row_clamped(b.max.y));
        let range = CellRange { x0, x1, y0, y1 };
        (range.cell_count() <= MAX_CELLS_PER_BOX).then_some(range)
    }

    fn col_clamped(&self, x: f64) -> usize {
        clamp_index((x - self.origin.x) * self.inv_cell, self.cols)
    }

    fn row_clamped(&self, y: f64) -> usize {
        clamp_index((y - self.origin.y) * self.inv_cell, self.rows)
    }

    /// The obstacles whose sensing zone may contain `p`, ascending: a
    /// superset of those with `D_l < 1` at `p`. Allocates nothing.
    #[inline]
    pub fn candidates(&self, p: Vec2) -> Candidates<'_> {
        Candidates {
            cell: self.cell_entries(p),
            everywhere: &self.everywhere,
        }
    }

    #[inline]
    fn cell_entries(&self, p: Vec2) -> &[u32] {
        let fx = (p.x - self.origin.x) * self.inv_cell;
        let fy = (p.y - self.origin.y) * self.inv_cell;
        // Written so NaN lands outside, like any point off the grid.
        if !(fx >= 0.0 && fy >= 0.0 && fx < self.cols as f64 && fy < self.rows as f64) {
            return &[];
        }
        let k = fy as usize * self.cols + fx as usize;
        &self.entries[self.cell_start[k] as usize..self.cell_start[k + 1] as usize]
    }

    /// Grid dimensions `(columns, rows)`, for reports and tests.
    pub fn dimensions(&self) -> (usize, usize) {
        (self.cols, self.rows)
    }

    /// Stored cell entries plus the obstacles returned everywhere: the
    /// grid's memory in units of one `u32`.
    pub fn stored_entries(&self) -> usize {
        self.entries.len() + self.everywhere.len() + self.cell_start.len()
    }
}

/// Ascending obstacle indices: the merge of one cell's list with the list of
/// obstacles returned everywhere (both ascending, disjoint).
#[derive(Debug, Clone)]
pub struct Candidates<'a> {
    cell: &'a [u32],
    everywhere: &'a [u32],
}

impl Iterator for Candidates<'_> {
    type Item = usize;

    #[inline]
    fn next(&mut self) -> Option<usize> {
        let take_cell = match (self.cell.first(), self.everywhere.first()) {
            (Some(c), Some(e)) => c < e,
            (Some(_), None) => true,
            (None, Some(_)) => false,
            (None, None) => return None,
        };
        let list = if take_cell {
            &mut self.cell
        } else {
            &mut self.everywhere
        };
        let (&first, rest) = (*list).split_first()?;
        *list = rest;
        Some(first as usize)
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = self.cell.len() + self.everywhere.len();
        (n, Some(n))
    }
}

impl ExactSizeIterator for Candidates<'_> {}

/// An inclusive rectangle of cells.
#[derive(Debug, Clone, Copy)]
struct CellRange {
    x0: usize,
    x1: usize,
    y0: usize,
    y1: usize,
}

impl CellRange {
    fn cell_count(&self) -> usize {
        (self.x1 - self.x0 + 1) * (self.y1 - self.y0 + 1)
    }

    fn for_each_cell(&self, cols: usize, mut visit: impl FnMut(usize)) {
        for y in self.y0..=self.y1 {
            for x in self.x0..=self.x1 {
                visit(y * cols + x);
            }
        }
    }
}

fn union(boxes: impl Iterator<Item = Aabb>) -> Option<Aabb> {
    boxes.reduce(|u, b| Aabb {
        min: u.min.inf(&b.min),
        max: u.max.sup(&b.max),
    })
}

/// The cell edge: about one cell per box over the occupied area, never
/// smaller than the median box (so a typical zone touches at most 2×2
/// cells), and never so small that a long thin extent makes more than about
/// `2q` cells along one side.
fn cell_size(extent: &Aabb, boxes: impl Iterator<Item = Aabb>) -> f64 {
    let mut sizes: Vec<f64> = boxes.map(|b| b.width().max(b.height())).collect();
    let n = sizes.len() as f64;
    let mid = sizes.len() / 2;
    let median = *sizes.select_nth_unstable_by(mid, f64::total_cmp).1;
    let per_box = (extent.width() * extent.height() / n).sqrt();
    let longest_side = extent.width().max(extent.height());
    let cell = per_box.max(median).max(longest_side / (2.0 * n + 4.0));
    if cell > 0.0 && cell.is_finite() {
        cell
    } else {
        // Degenerate extents (zero-sized boxes at one point): one cell.
        longest_side.max(1.0)
    }
}

/// Cells needed to cover `length`; at least one.
fn cell_count(length: f64, cell: f64) -> usize {
    ((length / cell).floor() as usize).saturating_add(1)
}

/// `floor(f)` clamped into `0..n`.
fn clamp_index(f: f64, n: usize) -> usize {
    if f >= 0.0 {
        (f as usize).min(n - 1)
    } else {
        0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ObstacleShape, Span};
    use proptest::prelude::*;

    fn obstacle(center: (f64, f64), axes: (f64, f64), angle: f64, d_max: Option<f64>) -> Obstacle {
        Obstacle {
            label: None,
            shape: ObstacleShape::Ellipse,
            center: Vec2::new(center.0, center.1),
            semi_axes: Vec2::new(axes.0, axes.1),
            angle,
            d_max,
            span: Span::default(),
        }
    }

    /// `D_l` at `p` as the engine evaluates it: rotate into the ellipse's
    /// frame, multiply by the inverse squared zone semi-axes.
    fn zone_value(o: &Obstacle, radius: f64, d_max: f64, p: Vec2) -> f64 {
        let (sin, cos) = o.angle.sin_cos();
        let d = p - o.center;
        let (u, v) = (cos * d.x + sin * d.y, -sin * d.x + cos * d.y);
        let a = o.semi_axes.x + radius + d_max;
        let b = o.semi_axes.y + radius + d_max;
        u * u * (1.0 / (a * a)) + v * v * (1.0 / (b * b))
    }

    fn in_zone(obstacles: &[Obstacle], radius: f64, d_max: f64, p: Vec2) -> Vec<usize> {
        (0..obstacles.len())
            .filter(|&i| {
                let o = &obstacles[i];
                zone_value(o, radius, o.effective_d_max(d_max), p) < 1.0
            })
            .collect()
    }

    fn grid_of(obstacles: &[Obstacle], radius: f64, d_max: f64) -> ZoneGrid {
        let boxes: Vec<Aabb> = obstacles
            .iter()
            .map(|o| Aabb::of_sensing_zone(o, radius, o.effective_d_max(d_max)))
            .collect();
        ZoneGrid::new(&boxes)
    }

    fn assert_covers(grid: &ZoneGrid, obstacles: &[Obstacle], radius: f64, d_max: f64, p: Vec2) {
        let candidates: Vec<usize> = grid.candidates(p).collect();
        assert!(
            candidates.windows(2).all(|w| w[0] < w[1]),
            "candidates not strictly ascending at {p:?}: {candidates:?}"
        );
        for i in in_zone(obstacles, radius, d_max, p) {
            assert!(
                candidates.binary_search(&i).is_ok(),
                "obstacle {i} has D < 1 at {p:?} but is not a candidate"
            );
        }
    }

    #[test]
    fn rotated_zone_box_is_tight() {
        // A 4×1 ellipse turned by 90° spans 1 in x and 4 in y.
        let o = obstacle((10.0, -3.0), (4.0, 1.0), std::f64::consts::FRAC_PI_2, None);
        let b = Aabb::of_sensing_zone(&o, 0.0, 0.0);
        assert!((b.max.x - 11.0).abs() < 1e-6 && (b.min.x - 9.0).abs() < 1e-6);
        assert!((b.max.y - 1.0).abs() < 1e-6 && (b.min.y + 7.0).abs() < 1e-6);
    }

    #[test]
    fn zone_box_includes_robot_radius_and_own_d_max() {
        let o = obstacle((0.0, 0.0), (1.0, 2.0), 0.0, Some(3.0));
        let b = Aabb::of_sensing_zone(&o, 0.5, o.effective_d_max(0.1));
        assert!((b.max.x - 4.5).abs() < 1e-6);
        assert!((b.max.y - 5.5).abs() < 1e-6);
    }

    #[test]
    fn far_point_and_nan_have_no_candidates() {
        let obstacles = [obstacle((0.0, 0.0), (1.0, 1.0), 0.0, None)];
        let grid = grid_of(&obstacles, 0.0, 0.5);
        assert_eq!(grid.candidates(Vec2::new(100.0, 0.0)).count(), 0);
        assert_eq!(grid.candidates(Vec2::new(f64::NAN, 0.0)).count(), 0);
        assert_eq!(
            grid.candidates(Vec2::new(0.2, 0.1)).collect::<Vec<_>>(),
            [0]
        );
    }

    #[test]
    fn huge_zone_is_a_candidate_everywhere_and_order_is_kept() {
        let obstacles = [
            obstacle((5.0, 5.0), (1.0, 1.0), 0.0, None),
            obstacle((0.0, 0.0), (1e300, 1e300), 0.0, None),
            obstacle((5.5, 5.0), (1.0, 1.0), 0.0, None),
        ];
        let grid = grid_of(&obstacles, 0.0, 0.5);
        assert_eq!(
            grid.candidates(Vec2::new(5.2, 5.0)).collect::<Vec<_>>(),
            [0, 1, 2]
        );
        assert_eq!(
            grid.candidates(Vec2::new(-1e200, 3.0)).collect::<Vec<_>>(),
            [1]
        );
    }

    #[test]
    fn no_obstacles_no_candidates() {
        let grid = ZoneGrid::new(&[]);
        assert_eq!(grid.candidates(Vec2::new(0.0, 0.0)).count(), 0);
    }

    #[test]
    fn memory_stays_linear_for_overlapping_large_zones() {
        // 1 000 zones that all cover the same 100×100 square, among 3 000
        // small ones that set a fine cell size.
        let mut obstacles: Vec<Obstacle> = (0..1000)
            .map(|i| obstacle((50.0 + (i % 7) as f64, 50.0), (50.0, 50.0), 0.0, None))
            .collect();
        obstacles.extend(
            (0..3000)
                .map(|i| obstacle(((i % 100) as f64, (i / 100) as f64), (0.1, 0.1), 0.0, None)),
        );
        let grid = grid_of(&obstacles, 0.0, 0.1);
        let (cols, rows) = grid.dimensions();
        assert!(cols * rows > 1000, "the small zones should set a fine grid");
        assert!(grid.stored_entries() <= (MAX_CELLS_PER_BOX + 2) * obstacles.len());
        assert_covers(&grid, &obstacles, 0.0, 0.1, Vec2::new(3.05, 7.0));
    }

    #[test]
    fn points_on_a_dense_lattice_match_brute_force() {
        let obstacles: Vec<Obstacle> = (0..400)
            .map(|i| {
                let (x, y) = ((i % 20) as f64 * 5.0, (i / 20) as f64 * 5.0);
                obstacle(
                    (x, y),
                    (1.0 + (i % 3) as f64, 0.5),
                    i as f64 * 0.37,
                    (i % 5 == 0).then_some(2.0),
                )
            })
            .collect();
        let grid = grid_of(&obstacles, 0.3, 0.5);
        for ix in -20..220 {
            for iy in -20..220 {
                let p = Vec2::new(ix as f64 * 0.5, iy as f64 * 0.5);
                assert_covers(&grid, &obstacles, 0.3, 0.5, p);
            }
        }
    }

    fn obstacle_strategy() -> impl Strategy<Value = Obstacle> {
        (
            (-1000.0..1000.0f64, -1000.0..1000.0f64),
            (1e-3..50.0f64, 1e-3..50.0f64),
            -7.0..7.0f64,
            proptest::option::of(1e-6..20.0f64),
        )
            .prop_map(|(c, axes, angle, d)| obstacle(c, axes, angle, d))
    }

    proptest! {
        #[test]
        fn candidates_cover_every_zone_containing_the_point(
            obstacles in proptest::collection::vec(obstacle_strategy(), 1..60),
            radius in 0.0..3.0f64,
            d_max in 1e-6..10.0f64,
            probes in proptest::collection::vec((0usize..60, -1.2..1.2f64, -1.2..1.2f64), 1..40),
        ) {
            let grid = grid_of(&obstacles, radius, d_max);
            for (which, s, t) in probes {
                // Probe near an obstacle's zone, inside and just outside it.
                let o = &obstacles[which % obstacles.len()];
                let reach = o.semi_axes.max() + radius + o.effective_d_max(d_max);
                let p = o.center + Vec2::new(s, t) * reach;
                assert_covers(&grid, &obstacles, radius, d_max, p);
            }
        }

        #[test]
        fn candidates_cover_points_on_the_zone_boundary(
            o in obstacle_strategy(),
            radius in 0.0..3.0f64,
            d_max in 1e-6..10.0f64,
            params in proptest::collection::vec(0.0..std::f64::consts::TAU, 1..40),
        ) {
            let obstacles = [o];
            let grid = grid_of(&obstacles, radius, d_max);
            let o = &obstacles[0];
            let a = o.semi_axes.x + radius + o.effective_d_max(d_max);
            let b = o.semi_axes.y + radius + o.effective_d_max(d_max);
            let (sin, cos) = o.angle.sin_cos();
            for t in params {
                let (u, v) = (a * t.cos(), b * t.sin());
                let p = o.center + Vec2::new(cos * u - sin * v, sin * u + cos * v);
                assert_covers(&grid, &obstacles, radius, d_max, p);
            }
        }
    }
}
