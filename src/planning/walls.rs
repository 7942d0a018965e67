//! Walls as the tangent graph sees them. An inflated wall of width `w`
//! about a curve is the set within `w` of it: the union of its pieces, a
//! capsule about each segment (a polyline has one per segment) and a band
//! about an arc.
//!
//! A shortest path wraps only the convex parts of a boundary and runs along
//! common tangents otherwise. The convex parts of a wall's boundary are
//! circle arcs: the caps of radius `w` about each segment end, polyline
//! vertex and arc end, and an arc's outer circle (radius `ρ + w` about its
//! centre) within the arc's angles. Its straight sides are common tangents
//! of two caps. The concave parts (an arc's inner side, a polyline's inner
//! joint, wherever two pieces cross) are never followed: the free space
//! there is narrower than a half-plane, which a shortcut cuts. So the
//! circles ([`WallPiece::circles`]) join the ellipses as boundaries the
//! graph wraps, and every candidate edge is tested against the pieces
//! themselves ([`WallPiece::covers`], [`WallPiece::blocks`],
//! [`WallPiece::crossings`]). A piece's circles reach outside it (a cap's
//! covered half, the outer circle beyond the arc's angles): those parts are
//! rejected by the same tests, or, where they are free space, give only
//! longer feasible paths.
//!
//! Clearance is the solver's `R_w = δ²/w² − 1` with `δ` the distance to the
//! piece's curve, allowed down to `−CLEARANCE_TOLERANCE` as for ellipses.

use super::boundary::{unit, Boundary, CLEARANCE_TOLERANCE};
use super::roots::{periodic_roots, sample_count};
use crate::dynamics::walls::WallShape;
use crate::model::{Curve, Vec2};

/// `R_w` values this close to zero are taken as zero: a cap's exposed half
/// and an arc's outer circle run along their own piece, where rounding would
/// otherwise scatter `R_w` around zero and look like dips to the root search.
const ROUNDING: f64 = 1e-12;

/// A circle of a wall's boundary: `(centre, radius)`.
pub(crate) type Circle = (Vec2, f64);

/// Where an arc's outer circle meets the cap at one of its ends, a point on
/// both without a straight side between them, which a path wrapping the
/// arc's convex end passes.
pub(crate) struct Junction {
    pub(crate) point: Vec2,
    pub(crate) cap: Circle,
    pub(crate) outer: Circle,
    /// The point's parameter on both circles (they share the direction).
    pub(crate) angle: f64,
}

/// One capsule or band of an inflated wall.
#[derive(Debug, Clone)]
pub(crate) struct WallPiece {
    /// A `Curve::Segment` or a `Curve::Arc`.
    curve: Curve,
    /// `w`, inflated by the robot radius.
    width: f64,
    /// The box around the piece.
    lo: Vec2,
    hi: Vec2,
}

/// The pieces of an inflated wall, in the curve's order.
pub(crate) fn wall_pieces(wall: &WallShape) -> Vec<WallPiece> {
    pieces(&wall.curve, wall.width)
}

/// The pieces of the wall of (inflated) `width` about `curve`.
fn pieces(curve: &Curve, width: f64) -> Vec<WallPiece> {
    let curves = match curve {
        Curve::Arc { .. } => vec![curve.clone()],
        chain => chain
            .segments()
            .into_iter()
            .map(|(from, to)| Curve::Segment { from, to })
            .collect(),
    };
    curves
        .into_iter()
        .map(|curve| {
            let (lo, hi) = curve.bounds();
            let grown = Vec2::repeat(width);
            WallPiece {
                curve,
                width,
                lo: lo - grown,
                hi: hi + grown,
            }
        })
        .collect()
}

impl WallPiece {
    /// `R_w(x)`.
    pub(crate) fn value(&self, x: Vec2) -> f64 {
        self.measure((x - self.curve.nearest(x)).norm_squared())
    }

    /// `R_w` at squared distance `δ²` from the curve.
    fn measure(&self, distance_squared: f64) -> f64 {
        distance_squared / (self.width * self.width) - 1.0
    }

    /// True when `x` lies inside the piece deeper than the tolerance.
    pub(crate) fn covers(&self, x: Vec2) -> bool {
        self.overlaps_box(x, x) && self.value(x) < -CLEARANCE_TOLERANCE
    }

    /// True when the segment from `p` to `q` enters the piece deeper than
    /// the tolerance: its nearest approach to the curve, exactly.
    pub(crate) fn blocks(&self, p: Vec2, q: Vec2) -> bool {
        self.overlaps_box(p.inf(&q), p.sup(&q))
            && self.measure(self.segment_distance_squared(p, q)) < -CLEARANCE_TOLERANCE
    }

    fn overlaps_box(&self, lo: Vec2, hi: Vec2) -> bool {
        self.lo.x <= hi.x && lo.x <= self.hi.x && self.lo.y <= hi.y && lo.y <= self.hi.y
    }

    /// The parameters where the boundary of `boundary` enters or leaves the
    /// piece (`R_w = −tolerance`), found as the crossings of ellipses are.
    /// The sampling resolves features a fraction of `w` long along the
    /// boundary.
    pub(crate) fn crossings(&self, boundary: &Boundary) -> Vec<f64> {
        if !boundary.overlaps_box(self.lo, self.hi) {
            return Vec::new();
        }
        let depth = |t: f64| {
            let value = self.value(boundary.point(t));
            let value = if value.abs() < ROUNDING { 0.0 } else { value };
            value + CLEARANCE_TOLERANCE
        };
        periodic_roots(depth, sample_count(boundary.size() / self.width))
    }

    /// The convex circles of the piece's boundary: a capsule's caps (one
    /// when it is a point), a band's end caps and its outer circle.
    pub(crate) fn circles(&self) -> Vec<Circle> {
        let w = self.width;
        match self.curve {
            Curve::Segment { from, to } if from == to => vec![(from, w)],
            Curve::Segment { from, to } => vec![(from, w), (to, w)],
            Curve::Arc {
                center,
                radius,
                from,
                to,
            } => vec![
                (center + radius * unit(from), w),
                (center + radius * unit(to), w),
                (center, radius + w),
            ],
            Curve::Polyline { .. } => unreachable!("pieces are segments or arcs"),
        }
    }

    /// A band's two junctions (none for a capsule).
    pub(crate) fn junctions(&self) -> Vec<Junction> {
        let Curve::Arc {
            center,
            radius,
            from,
            to,
        } = self.curve
        else {
            return Vec::new();
        };
        let w = self.width;
        [from, to]
            .into_iter()
            .map(|angle| Junction {
                point: center + (radius + w) * unit(angle),
                cap: (center + radius * unit(angle), w),
                outer: (center, radius + w),
                angle,
            })
            .collect()
    }

    /// A disk holding the piece, `(centre, radius)`, for the planner's
    /// pruning by length budget.
    pub(crate) fn reach(&self) -> Circle {
        match self.curve {
            Curve::Segment { from, to } => {
                (0.5 * (from + to), 0.5 * (to - from).norm() + self.width)
            }
            Curve::Arc { center, radius, .. } => (center, radius + self.width),
            Curve::Polyline { .. } => unreachable!("pieces are segments or arcs"),
        }
    }

    /// The squared distance from the segment `p`–`q` to the piece's curve.
    fn segment_distance_squared(&self, p: Vec2, q: Vec2) -> f64 {
        self.curve.squared_distance_to_segment(p, q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The distance from a segment to a piece against the minimum over
    /// 20 001 points of the segment.
    fn assert_distance_matches_sampling(piece: &WallPiece, p: Vec2, q: Vec2) {
        let exact = piece.segment_distance_squared(p, q).sqrt();
        let sampled = (0..=20_000)
            .map(|k| {
                let x = p + (q - p) * (k as f64 / 20_000.0);
                (x - piece.curve.nearest(x)).norm()
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            exact <= sampled + 1e-12 && sampled - exact < 1e-3 * (q - p).norm(),
            "{p} {q}: {exact} vs {sampled}"
        );
    }

    #[test]
    fn segment_distances_match_sampling() {
        let segment = &pieces(
            &Curve::Segment {
                from: Vec2::new(0.0, 0.0),
                to: Vec2::new(4.0, 1.0),
            },
            0.3,
        )[0];
        let arc = &pieces(
            &Curve::Arc {
                center: Vec2::new(1.0, 1.0),
                radius: 2.0,
                from: -0.5,
                to: 2.5,
            },
            0.3,
        )[0];
        let probes = [
            (Vec2::new(-1.0, 3.0), Vec2::new(5.0, 3.5)),
            (Vec2::new(2.0, -2.0), Vec2::new(2.5, 4.0)),
            (Vec2::new(-3.0, -1.0), Vec2::new(-1.0, 0.2)),
            (Vec2::new(1.0, 1.2), Vec2::new(1.3, 0.9)),
            (Vec2::new(-2.0, -3.0), Vec2::new(6.0, -2.5)),
            (Vec2::new(5.0, 0.0), Vec2::new(5.0, 2.0)),
        ];
        for (p, q) in probes {
            assert_distance_matches_sampling(segment, p, q);
            assert_distance_matches_sampling(arc, p, q);
        }
    }

    #[test]
    fn a_polyline_has_a_capsule_per_segment_and_an_arc_three_circles() {
        let points = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
        ];
        let chain = pieces(
            &Curve::Polyline {
                points,
                closed: true,
            },
            0.2,
        );
        assert_eq!(chain.len(), 3);
        let arc = &pieces(
            &Curve::Arc {
                center: Vec2::zeros(),
                radius: 1.0,
                from: 0.0,
                to: 1.0,
            },
            0.2,
        )[0];
        assert_eq!(arc.circles().len(), 3);
        for junction in arc.junctions() {
            assert!(arc.value(junction.point).abs() < 1e-12);
            for (centre, radius) in [junction.cap, junction.outer] {
                assert!(((junction.point - centre).norm() - radius).abs() < 1e-12);
            }
        }
    }

    /// A cap's half towards its own segment is covered, the other half is
    /// its boundary: the crossings lie just inside the covered half, a
    /// hair (`√tolerance` rad) past where the straight sides begin.
    #[test]
    fn a_cap_crosses_its_own_capsule_where_the_straight_sides_begin() {
        let capsule = &pieces(
            &Curve::Segment {
                from: Vec2::zeros(),
                to: Vec2::new(3.0, 0.0),
            },
            0.5,
        )[0];
        let cap = Boundary::circle(Vec2::zeros(), 0.5);
        let crossings = capsule.crossings(&cap);
        let inside = CLEARANCE_TOLERANCE.sqrt();
        let expected = [
            std::f64::consts::FRAC_PI_2 - inside,
            3.0 * std::f64::consts::FRAC_PI_2 + inside,
        ];
        assert_eq!(crossings.len(), 2, "{crossings:?}");
        for (got, want) in crossings.iter().zip(expected) {
            assert!((got - want).abs() < 1e-6, "{got} vs {want}");
        }
        let outer = Boundary::circle(Vec2::new(1.5, 0.0), 2.5);
        assert!(capsule.crossings(&outer).is_empty());
    }
}
