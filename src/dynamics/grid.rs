//! A uniform grid over the obstacles' sensing zones, so the obstacle sum of
//! eq. (5) visits only the obstacles near the robot.
//!
//! Outside its sensing zone an obstacle contributes exactly nothing
//! (`α_l = 0`, Definition 3), so summing over the obstacles whose zone box
//! contains the point, in ascending index order, adds the same terms in the
//! same order as the plain sum over all of them: the result is identical to
//! the last bit. For that, no point where the engine *evaluates* `D_l < 1`
//! may lie outside obstacle `l`'s box, rounding included. So each box is
//! derived from the very coefficients the engine evaluates — the zone's
//! quadratic form `D(d) = xx·dx² + xy·dx·dy + yy·dy²` of the offset from the
//! centre, which already carries the inflation by the robot radius, the
//! obstacle's own `d_max` and its rotation — and padded by far more than the
//! rounding error of that evaluation. Forms for which that bound does not
//! hold (too elongated, non-finite, or so large that `D_l` underflows to 0 at
//! any distance) are not boxed: they are returned at every point.
//!
//! The grid is built once per scenario; a query allocates nothing and costs
//! two multiplications, four comparisons and a slice lookup.

use crate::model::Vec2;

/// Half-extents above this are treated as covering the whole plane.
pub const HUGE_EXTENT: f64 = 1e150;

/// A zone box spanning more cells than this (in x times y) is not stored in
/// the cells but in the list returned everywhere, which bounds the grid's
/// memory by `MAX_CELLS_PER_BOX · q` entries however the zones overlap.
const MAX_CELLS_PER_BOX: usize = 64;

/// Forms with `det < MIN_CONDITION · xx · yy` (a zone more than about 10⁴
/// times longer than wide) are returned everywhere: for them the rounding
/// of `D_l` is no longer small against the padding below.
const MIN_CONDITION: f64 = 1e-8;

/// Relative padding of every box. Evaluating `D_l` rounds by at most a few
/// ulps times the form's condition number (≤ 1/[`MIN_CONDITION`]), about
/// 1e-7 of `D_l`; this is ten times that, and far below geometric meaning.
const RELATIVE_PAD: f64 = 1e-6;

/// The sensing zone of one obstacle as the engine evaluates it:
/// `D_l < 1` exactly when `xx·dx² + xy·dx·dy + yy·dy² < 1` for the offset
/// `d = x − center`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZoneForm {
    pub center: Vec2,
    pub xx: f64,
    pub xy: f64,
    pub yy: f64,
}

/// An axis-aligned box `[min, max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub min: Vec2,
    pub max: Vec2,
}

impl Aabb {
    /// The padded bounding box of `{d : D(d) ≤ 1}`, or `None` when the zone
    /// cannot be boxed reliably (see the module docs).
    ///
    /// For the positive definite form `[[xx, xy/2], [xy/2, yy]]` with
    /// determinant `det`, the ellipse's half-widths are `√(yy/det)` in x and
    /// `√(xx/det)` in y.
    pub fn of_zone(zone: &ZoneForm) -> Option<Aabb> {
        let ZoneForm { center, xx, xy, yy } = *zone;
        let det = xx * yy - 0.25 * xy * xy;
        let well_conditioned = xx > 0.0 && yy > 0.0 && det > MIN_CONDITION * xx * yy;
        if !(well_conditioned && det.is_finite() && center.x.is_finite() && center.y.is_finite()) {
            return None;
        }
        let half = |coefficient: f64, c: f64| {
            (coefficient / det).sqrt() * (1.0 + RELATIVE_PAD) + c.abs() * 8.0 * f64::EPSILON
        };
        let half = Vec2::new(half(yy, center.x), half(xx, center.y));
        let huge = !(half.x <= HUGE_EXTENT && half.y <= HUGE_EXTENT);
        (!huge).then(|| Aabb {
            min: center - half,
            max: center + half,
        })
    }

    /// The box `[min, max]` padded by [`RELATIVE_PAD`] of its size plus a
    /// few ulps of its coordinates, so that every point a caller's own test
    /// of `[min, max]` accepts lies inside it; `None` unless finite and
    /// within [`HUGE_EXTENT`].
    pub fn padded(min: Vec2, max: Vec2) -> Option<Aabb> {
        let pad = |low: f64, high: f64| {
            (high - low) * RELATIVE_PAD + (low.abs().max(high.abs())) * 8.0 * f64::EPSILON
        };
        let margin = Vec2::new(pad(min.x, max.x), pad(min.y, max.y));
        let boxed = Aabb {
            min: min - margin,
            max: max + margin,
        };
        let finite = [boxed.min, boxed.max]
            .iter()
            .all(|corner| corner.x.abs() <= HUGE_EXTENT && corner.y.abs() <= HUGE_EXTENT);
        finite.then_some(boxed)
    }

    pub fn contains(&self, p: Vec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    /// Whether the two boxes share a point (boundaries included).
    pub fn overlaps(&self, other: &Aabb) -> bool {
        self.min.x <= other.max.x
            && other.min.x <= self.max.x
            && self.min.y <= other.max.y
            && other.min.y <= self.max.y
    }

    fn width(&self) -> f64 {
        self.max.x - self.min.x
    }

    fn height(&self) -> f64 {
        self.max.y - self.min.y
    }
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
    /// The grid over `zones`; candidate `l` stands for `zones[l]`.
    ///
    /// # Panics
    /// With more than `u32::MAX` zones, far beyond what fits in memory as
    /// obstacles anyway.
    pub fn new(zones: &[ZoneForm]) -> ZoneGrid {
        let boxes: Vec<Option<Aabb>> = zones.iter().map(Aabb::of_zone).collect();
        ZoneGrid::over_boxes(&boxes)
    }

    /// The grid over `boxes`; candidate `l` stands for `boxes[l]`, and a
    /// `None` is returned everywhere. Each box must hold every point where
    /// its obstacle can matter.
    ///
    /// # Panics
    /// With more than `u32::MAX` boxes.
    pub fn over_boxes(boxes: &[Option<Aabb>]) -> ZoneGrid {
        assert!(u32::try_from(boxes.len()).is_ok(), "too many obstacles");
        let Some(extent) = union(boxes.iter().flatten().copied()) else {
            return ZoneGrid::empty((0..boxes.len() as u32).collect());
        };
        let cell = cell_size(&extent, boxes.iter().flatten().copied());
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
    fn fill(&mut self, boxes: &[Option<Aabb>]) {
        let ncells = self.cols * self.rows;
        let mut counts = vec![0u32; ncells + 1];
        let placement: Vec<Option<CellRange>> = boxes
            .iter()
            .map(|b| b.and_then(|b| self.cell_range(&b)))
            .collect();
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

    /// The cells a box overlaps, or `None` when it spans too many.
    fn cell_range(&self, b: &Aabb) -> Option<CellRange> {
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

    /// Visits, ascending and without repeats, the candidates at `p` and at
    /// `q`.
    pub fn for_each_near_either(&self, p: Vec2, q: Vec2, mut visit: impl FnMut(usize)) {
        let (mut a, mut b) = (self.candidates(p).peekable(), self.candidates(q).peekable());
        loop {
            let next = match (a.peek(), b.peek()) {
                (Some(&x), Some(&y)) if x == y => {
                    b.next();
                    a.next()
                }
                (Some(&x), Some(&y)) if y < x => b.next(),
                (Some(_), _) => a.next(),
                (None, _) => b.next(),
            };
            match next {
                Some(l) => visit(l),
                None => return,
            }
        }
    }

    /// The edge of a cell (infinite for a grid without cells).
    pub fn cell_edge(&self) -> f64 {
        1.0 / self.inv_cell
    }

    /// Visits every obstacle whose box may overlap `square`: those stored
    /// in the cells the square overlaps (a box in several of them is
    /// visited once per cell) and those returned everywhere. A box that
    /// overlaps the square overlaps one of those cells, because cells are
    /// found for both with the same monotone rounding.
    pub fn for_each_overlapping(&self, square: &Aabb, mut visit: impl FnMut(usize)) {
        if self.cols > 0 {
            let (x0, x1) = (
                self.col_clamped(square.min.x),
                self.col_clamped(square.max.x),
            );
            let (y0, y1) = (
                self.row_clamped(square.min.y),
                self.row_clamped(square.max.y),
            );
            CellRange { x0, x1, y0, y1 }.for_each_cell(self.cols, |k| {
                let cell =
                    &self.entries[self.cell_start[k] as usize..self.cell_start[k + 1] as usize];
                cell.iter().for_each(|&l| visit(l as usize));
            });
        }
        self.everywhere.iter().for_each(|&l| visit(l as usize));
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
    use proptest::prelude::*;

    /// A zone as the engine builds it: semi-axes `(a, b)` (inflation and
    /// margin included) rotated by `angle`, as a quadratic form.
    fn zone(center: (f64, f64), axes: (f64, f64), angle: f64) -> ZoneForm {
        let (s, c) = angle.sin_cos();
        let (ia2, ib2) = (1.0 / (axes.0 * axes.0), 1.0 / (axes.1 * axes.1));
        ZoneForm {
            center: Vec2::new(center.0, center.1),
            xx: c * c * ia2 + s * s * ib2,
            xy: 2.0 * c * s * (ia2 - ib2),
            yy: s * s * ia2 + c * c * ib2,
        }
    }

    /// `D_l` at `p`, evaluated the way the engine does.
    fn zone_value(z: &ZoneForm, p: Vec2) -> f64 {
        let (dx, dy) = (p.x - z.center.x, p.y - z.center.y);
        z.xx * (dx * dx) + z.xy * (dx * dy) + z.yy * (dy * dy)
    }

    fn assert_covers(grid: &ZoneGrid, zones: &[ZoneForm], p: Vec2) {
        let candidates: Vec<usize> = grid.candidates(p).collect();
        assert!(
            candidates.windows(2).all(|w| w[0] < w[1]),
            "candidates not strictly ascending at {p:?}: {candidates:?}"
        );
        for (l, z) in zones.iter().enumerate() {
            if zone_value(z, p) < 1.0 {
                assert!(
                    candidates.binary_search(&l).is_ok(),
                    "zone {l} has D < 1 at {p:?} but is not a candidate"
                );
            }
        }
    }

    #[test]
    fn rotated_zone_box_is_tight() {
        // A 4×1 ellipse turned by 90° spans 1 in x and 4 in y.
        let b = Aabb::of_zone(&zone((10.0, -3.0), (4.0, 1.0), std::f64::consts::FRAC_PI_2))
            .expect("a plain ellipse is boxed");
        assert!((b.max.x - 11.0).abs() < 1e-5 && (b.min.x - 9.0).abs() < 1e-5);
        assert!((b.max.y - 1.0).abs() < 1e-5 && (b.min.y + 7.0).abs() < 1e-5);
        // At 45° a 4×1 ellipse spans √((16 + 1)/2) either way.
        let b = Aabb::of_zone(&zone((0.0, 0.0), (4.0, 1.0), std::f64::consts::FRAC_PI_4))
            .expect("a plain ellipse is boxed");
        let half = (8.5f64).sqrt();
        assert!((b.max.x - half).abs() < 1e-5 && (b.max.y - half).abs() < 1e-5);
    }

    #[test]
    fn far_point_and_nan_have_no_candidates() {
        let zones = [zone((0.0, 0.0), (1.5, 1.5), 0.0)];
        let grid = ZoneGrid::new(&zones);
        assert_eq!(grid.candidates(Vec2::new(100.0, 0.0)).count(), 0);
        assert_eq!(grid.candidates(Vec2::new(f64::NAN, 0.0)).count(), 0);
        assert_eq!(
            grid.candidates(Vec2::new(0.2, 0.1)).collect::<Vec<_>>(),
            [0]
        );
    }

    #[test]
    fn unboxable_zones_are_candidates_everywhere_in_index_order() {
        let zones = [
            zone((5.0, 5.0), (1.0, 1.0), 0.0),
            // So large that D underflows to 0 at any distance.
            zone((0.0, 0.0), (1e300, 1e300), 0.0),
            zone((5.5, 5.0), (1.0, 1.0), 0.0),
            // So thin that the rounding of D is not small against the padding.
            zone((-3.0, 2.0), (1e3, 1e-3), 0.3),
            // Degenerate: not an ellipse at all.
            zone((1.0, 1.0), (f64::INFINITY, 1.0), 0.0),
        ];
        let grid = ZoneGrid::new(&zones);
        assert_eq!(
            grid.candidates(Vec2::new(5.2, 5.0)).collect::<Vec<_>>(),
            [0, 1, 2, 3, 4]
        );
        assert_eq!(
            grid.candidates(Vec2::new(-1e200, 3.0)).collect::<Vec<_>>(),
            [1, 3, 4]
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
        let mut zones: Vec<ZoneForm> = (0..1000)
            .map(|i| zone((50.0 + (i % 7) as f64, 50.0), (50.0, 50.0), 0.0))
            .collect();
        zones
            .extend((0..3000).map(|i| zone(((i % 100) as f64, (i / 100) as f64), (0.2, 0.2), 0.0)));
        let grid = ZoneGrid::new(&zones);
        let (cols, rows) = grid.dimensions();
        assert!(cols * rows > 1000, "the small zones should set a fine grid");
        assert!(grid.stored_entries() <= (MAX_CELLS_PER_BOX + 2) * zones.len());
        assert_covers(&grid, &zones, Vec2::new(3.05, 7.0));
    }

    #[test]
    fn points_on_a_dense_lattice_match_brute_force() {
        let zones: Vec<ZoneForm> = (0..400)
            .map(|i| {
                let (x, y) = ((i % 20) as f64 * 5.0, (i / 20) as f64 * 5.0);
                let axes = (1.8 + (i % 3) as f64, 0.8 + (i % 5) as f64 * 0.4);
                zone((x, y), axes, i as f64 * 0.37)
            })
            .collect();
        let grid = ZoneGrid::new(&zones);
        for ix in -20..220 {
            for iy in -20..220 {
                assert_covers(&grid, &zones, Vec2::new(ix as f64 * 0.5, iy as f64 * 0.5));
            }
        }
    }

    fn zone_strategy() -> impl Strategy<Value = ZoneForm> {
        (
            (-1000.0..1000.0f64, -1000.0..1000.0f64),
            (1e-3..60.0f64, 1e-3..60.0f64),
            -7.0..7.0f64,
        )
            .prop_map(|(c, axes, angle)| zone(c, axes, angle))
    }

    /// The point at parameter `t` on the boundary of an ellipse of
    /// semi-axes `(a, b)` rotated by `angle` about `center`, scaled by `k`.
    fn on_ellipse(center: Vec2, (a, b): (f64, f64), angle: f64, t: f64, k: f64) -> Vec2 {
        let (sin, cos) = angle.sin_cos();
        let (u, v) = (k * a * t.cos(), k * b * t.sin());
        center + Vec2::new(cos * u - sin * v, sin * u + cos * v)
    }

    proptest! {
        #[test]
        fn candidates_cover_every_zone_containing_the_point(
            zones in proptest::collection::vec(zone_strategy(), 1..60),
            probes in proptest::collection::vec((0usize..60, -1.2..1.2f64, -1.2..1.2f64), 1..40),
        ) {
            let grid = ZoneGrid::new(&zones);
            for (which, s, t) in probes {
                // Probe around one zone, inside it and just outside.
                let z = &zones[which % zones.len()];
                let reach = 1.0 / z.xx.min(z.yy).sqrt();
                assert_covers(&grid, &zones, z.center + Vec2::new(s, t) * reach);
            }
        }

        #[test]
        fn candidates_cover_points_on_the_zone_boundary(
            center in (-1e6..1e6f64, -1e6..1e6f64),
            axes in (1e-3..100.0f64, 1e-3..100.0f64),
            angle in -7.0..7.0f64,
            params in proptest::collection::vec((0.0..std::f64::consts::TAU, 0.999_999..1.0f64), 1..40),
        ) {
            let zones = [zone(center, axes, angle)];
            let grid = ZoneGrid::new(&zones);
            for (t, k) in params {
                let p = on_ellipse(zones[0].center, axes, angle, t, k);
                assert_covers(&grid, &zones, p);
            }
        }
    }
}
