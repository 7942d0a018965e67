//! Plane geometry of (rotated) ellipses for validation: containment,
//! bounding boxes and a sound overlap test, plus a uniform grid so that the
//! overlap warning costs about linear time in the number of obstacles.

use super::{Obstacle, Vec2};

/// An ellipse `{p : |R(-angle)(p - center) / axes| ≤ 1}`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    pub center: Vec2,
    pub semi_axes: Vec2,
    pub angle: f64,
}

impl Obstacle {
    /// The obstacle's body as written (not inflated by the robot radius).
    pub fn ellipse(&self) -> Ellipse {
        Ellipse {
            center: self.center,
            semi_axes: self.semi_axes,
            angle: self.angle,
        }
    }
}

impl Ellipse {
    pub fn circle(center: Vec2, radius: f64) -> Ellipse {
        Ellipse {
            center,
            semi_axes: Vec2::repeat(radius),
            angle: 0.0,
        }
    }

    /// The same ellipse with both semi-axes grown by `margin` (inflation by
    /// the robot radius, or a sensing zone with `margin = r_p + d_max`).
    pub fn grown(&self, margin: f64) -> Ellipse {
        Ellipse {
            semi_axes: self.semi_axes.add_scalar(margin),
            ..*self
        }
    }

    /// `(q_x/a)² + (q_y/b)²` in the ellipse's frame: < 1 inside, 1 on the
    /// boundary.
    pub fn level(&self, p: Vec2) -> f64 {
        let (sin, cos) = self.angle.sin_cos();
        let d = p - self.center;
        let qx = cos * d.x + sin * d.y;
        let qy = -sin * d.x + cos * d.y;
        (qx / self.semi_axes.x).powi(2) + (qy / self.semi_axes.y).powi(2)
    }

    /// Whether `p` lies in the closed ellipse.
    pub fn contains(&self, p: Vec2) -> bool {
        self.level(p) <= 1.0
    }

    /// Whether the segment `a`–`b` meets the closed ellipse: the level
    /// along it is a quadratic in the segment's parameter, minimised in
    /// closed form (as the arm's body test, `EllipseShape::touches_segment`).
    pub fn meets_segment(&self, a: Vec2, b: Vec2) -> bool {
        let (sin, cos) = self.angle.sin_cos();
        let (ax, ay) = (self.semi_axes.x, self.semi_axes.y);
        let scaled =
            |d: Vec2| Vec2::new((cos * d.x + sin * d.y) / ax, (-sin * d.x + cos * d.y) / ay);
        let (d, v) = (scaled(a - self.center), scaled(b - a));
        let along = v.norm_squared();
        let s = match along > 0.0 {
            true => (-d.dot(&v) / along).clamp(0.0, 1.0),
            false => 0.0,
        };
        (d + v * s).norm_squared() <= 1.0
    }

    /// Half-widths of the axis-aligned bounding box.
    pub fn half_extent(&self) -> Vec2 {
        let (sin, cos) = self.angle.sin_cos();
        let (a, b) = (self.semi_axes.x, self.semi_axes.y);
        Vec2::new((a * cos).hypot(b * sin), (a * sin).hypot(b * cos))
    }

    /// The boundary point at parameter `t` (`t` from 0 to 2π goes round
    /// once, counter-clockwise from the end of the first semi-axis).
    pub fn boundary_point(&self, t: f64) -> Vec2 {
        let (sin, cos) = self.angle.sin_cos();
        let (x, y) = (self.semi_axes.x * t.cos(), self.semi_axes.y * t.sin());
        self.center + Vec2::new(cos * x - sin * y, sin * x + cos * y)
    }
}

/// Whether two closed ellipses share a point.
///
/// Exact rejections and acceptances first (bounding circles, inscribed
/// circles, one centre inside the other). Otherwise the minimum of `other`'s
/// level function over `first`'s boundary decides: both regions are convex
/// and neither contains the other's centre, so they meet exactly when some
/// boundary point of `first` lies in `other`. Along the boundary that level
/// is a trigonometric polynomial of degree 2 in the parameter, which has at
/// most two local minima; it is sampled at 64 points and every sampled local
/// minimum is refined by golden-section search to about 1e-12 in the
/// parameter. Pairs that come within a relative 1e-9 of touching count as
/// overlapping, so the test errs only towards warning.
pub fn ellipses_overlap(first: &Ellipse, other: &Ellipse) -> bool {
    let distance = (first.center - other.center).norm();
    if distance > first.semi_axes.max() + other.semi_axes.max() {
        return false;
    }
    if distance <= first.semi_axes.min() + other.semi_axes.min()
        || first.contains(other.center)
        || other.contains(first.center)
    {
        return true;
    }
    min_level_on_boundary(first, other) <= 1.0 + 1e-9
}

const SAMPLES: usize = 64;

fn min_level_on_boundary(first: &Ellipse, other: &Ellipse) -> f64 {
    let step = std::f64::consts::TAU / SAMPLES as f64;
    let level_at = |t: f64| other.level(first.boundary_point(t));
    let levels: Vec<f64> = (0..SAMPLES).map(|i| level_at(i as f64 * step)).collect();
    let mut best = f64::INFINITY;
    for i in 0..SAMPLES {
        let previous = levels[(i + SAMPLES - 1) % SAMPLES];
        let next = levels[(i + 1) % SAMPLES];
        if levels[i] <= previous && levels[i] <= next {
            let t = i as f64 * step;
            best = best.min(golden_section_min(level_at, t - step, t + step));
        }
    }
    best
}

/// The minimum of a unimodal `f` on `[lo, hi]`.
fn golden_section_min(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let mut x1 = hi - ratio * (hi - lo);
    let mut x2 = lo + ratio * (hi - lo);
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..60 {
        if f1 <= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - ratio * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + ratio * (hi - lo);
            f2 = f(x2);
        }
    }
    f1.min(f2)
}

/// Every pair `(i, j)`, `i < j`, of ellipses that overlap, in order of `j`
/// then `i`.
///
/// Candidates come from a uniform grid whose cell is twice the median
/// bounding radius: each ellipse is entered in the cells its bounding box
/// covers (ellipses covering more than [`MAX_CELLS_PER_ELLIPSE`] cells go to
/// a short list tested against all), and a pair is tested only in the cell
/// holding the lower-left corner of the intersection of their boxes, so each
/// pair is tested at most once.
pub(super) fn overlapping_pairs(ellipses: &[Ellipse]) -> Vec<(usize, usize)> {
    if ellipses.len() < 2 {
        return Vec::new();
    }
    let boxes: Vec<(Vec2, Vec2)> = ellipses
        .iter()
        .map(|e| {
            let h = e.half_extent();
            (e.center - h, e.center + h)
        })
        .collect();
    let cell = grid_cell_size(ellipses);
    let cell_of = |v: f64| (v / cell).floor() as i64;
    // One (cell, ellipse) entry per cell a box covers, sorted by cell: the
    // members of a cell are then a run of the list. (A map of cells to
    // lists cost an allocation per cell, a third of compiling 100 000
    // obstacles.)
    let mut entries: Vec<((i64, i64), usize)> = Vec::with_capacity(boxes.len());
    let mut large = Vec::new();
    for (i, (lo, hi)) in boxes.iter().enumerate() {
        let (x0, x1, y0, y1) = (cell_of(lo.x), cell_of(hi.x), cell_of(lo.y), cell_of(hi.y));
        // A huge ellipse's cells saturate at the ends of i64, where the
        // count itself would overflow: such an ellipse is large.
        let cells_across = |first: i64, last: i64| last.checked_sub(first)?.checked_add(1);
        let cells = match (cells_across(x0, x1), cells_across(y0, y1)) {
            (Some(columns), Some(rows)) => columns.saturating_mul(rows),
            _ => i64::MAX,
        };
        if cells > MAX_CELLS_PER_ELLIPSE {
            large.push(i);
            continue;
        }
        for cx in x0..=x1 {
            for cy in y0..=y1 {
                entries.push(((cx, cy), i));
            }
        }
    }
    entries.sort_unstable();
    let boxes_meet = |i: usize, j: usize| {
        let (a, b) = (&boxes[i], &boxes[j]);
        a.0.x <= b.1.x && b.0.x <= a.1.x && a.0.y <= b.1.y && b.0.y <= a.1.y
    };
    let mut pairs = Vec::new();
    for members in entries.chunk_by(|a, b| a.0 == b.0) {
        let (cx, cy) = members[0].0;
        for (k, &(_, i)) in members.iter().enumerate() {
            for &(_, j) in &members[k + 1..] {
                if !boxes_meet(i, j) {
                    continue;
                }
                let corner = (
                    cell_of(boxes[i].0.x.max(boxes[j].0.x)),
                    cell_of(boxes[i].0.y.max(boxes[j].0.y)),
                );
                if corner == (cx, cy) && ellipses_overlap(&ellipses[i], &ellipses[j]) {
                    pairs.push((i.min(j), i.max(j)));
                }
            }
        }
    }
    let mut is_large = vec![false; ellipses.len()];
    for &i in &large {
        is_large[i] = true;
    }
    for &i in &large {
        for j in 0..ellipses.len() {
            let already_tested = is_large[j] && j <= i;
            if j != i
                && !already_tested
                && boxes_meet(i, j)
                && ellipses_overlap(&ellipses[i], &ellipses[j])
            {
                pairs.push((i.min(j), i.max(j)));
            }
        }
    }
    pairs.sort_by_key(|&(i, j)| (j, i));
    pairs.dedup();
    pairs
}

/// Ellipses whose box covers more grid cells than this are tested against
/// every other ellipse instead.
pub(super) const MAX_CELLS_PER_ELLIPSE: i64 = 64;

fn grid_cell_size(ellipses: &[Ellipse]) -> f64 {
    let mut radii: Vec<f64> = ellipses.iter().map(|e| e.semi_axes.max()).collect();
    let middle = radii.len() / 2;
    let (_, median, _) = radii.select_nth_unstable_by(middle, f64::total_cmp);
    (2.0 * *median).max(f64::MIN_POSITIVE)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ellipse(x: f64, y: f64, a: f64, b: f64, angle: f64) -> Ellipse {
        Ellipse {
            center: Vec2::new(x, y),
            semi_axes: Vec2::new(a, b),
            angle,
        }
    }

    #[test]
    fn circles_overlap_exactly_when_closer_than_their_radii() {
        let a = ellipse(0.0, 0.0, 1.0, 1.0, 0.0);
        assert!(ellipses_overlap(&a, &ellipse(1.99, 0.0, 1.0, 1.0, 0.0)));
        assert!(!ellipses_overlap(&a, &ellipse(2.01, 0.0, 1.0, 1.0, 0.0)));
    }

    #[test]
    fn rotation_decides_whether_long_ellipses_meet() {
        // Two 4×0.5 ellipses side by side, 1.5 apart: parallel they are
        // disjoint; turned 90° they cross.
        let a = ellipse(0.0, 0.0, 4.0, 0.5, 0.0);
        let parallel = ellipse(0.0, 1.5, 4.0, 0.5, 0.0);
        let crossing = ellipse(3.0, 1.5, 4.0, 0.5, std::f64::consts::FRAC_PI_2);
        assert!(!ellipses_overlap(&a, &parallel));
        assert!(ellipses_overlap(&a, &crossing));
    }

    #[test]
    fn the_grid_finds_the_same_pairs_as_testing_every_pair() {
        let ellipses: Vec<Ellipse> = (0..200)
            .map(|i| {
                let f = i as f64;
                ellipse(
                    (f * 7.3) % 20.0,
                    (f * 3.1) % 20.0,
                    0.3 + (f % 5.0) * 0.2,
                    0.4,
                    f,
                )
            })
            .chain([ellipse(10.0, 10.0, 9.0, 0.2, 0.3)])
            .collect();
        let mut brute = Vec::new();
        for j in 0..ellipses.len() {
            for i in 0..j {
                if ellipses_overlap(&ellipses[i], &ellipses[j]) {
                    brute.push((i, j));
                }
            }
        }
        assert!(!brute.is_empty());
        assert_eq!(overlapping_pairs(&ellipses), brute);
    }
}
