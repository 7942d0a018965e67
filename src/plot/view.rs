//! Where data lands in pixels: the map's equal-scale view, and thinning of
//! what would land on a pixel already drawn.

use std::ops::Range;

use crate::model::Vec2;

/// The map panel's plotting area: data ranges and the pixel rectangle they
/// fill, with pixels counted from the area's top-left corner, y down.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct View {
    pub(super) x: Range<f64>,
    pub(super) y: Range<f64>,
    /// Width and height in pixels.
    pub(super) size: (f64, f64),
}

impl View {
    /// Data ranges covering `min..max` with one scale on both axes over
    /// `size` pixels: the shorter side is widened until a unit is as many
    /// pixels across as up, so circles look round.
    pub(super) fn equal_scale(min: Vec2, max: Vec2, size: (f64, f64)) -> View {
        let span = max - min;
        let scale = (span.x / size.0).max(span.y / size.1).max(f64::EPSILON);
        let center = (min + max) / 2.0;
        let half = Vec2::new(size.0, size.1) * scale / 2.0;
        View {
            x: center.x - half.x..center.x + half.x,
            y: center.y - half.y..center.y + half.y,
            size,
        }
    }

    /// The same data ranges over the plotting area plotters actually laid out.
    pub(super) fn with_size(&self, size: (f64, f64)) -> View {
        View {
            size,
            ..self.clone()
        }
    }

    /// The smaller of the two axes' scales (they differ only by rounding).
    pub(super) fn pixels_per_unit(&self) -> f64 {
        let (x, y) = self.scales();
        x.min(y)
    }

    pub(super) fn to_pixel(&self, p: Vec2) -> (f64, f64) {
        let (x, y) = self.scales();
        ((p.x - self.x.start) * x, (self.y.end - p.y) * y)
    }

    pub(super) fn to_data(&self, (px, py): (f64, f64)) -> Vec2 {
        let (x, y) = self.scales();
        Vec2::new(self.x.start + px / x, self.y.end - py / y)
    }

    fn scales(&self) -> (f64, f64) {
        (
            self.size.0 / (self.x.end - self.x.start),
            self.size.1 / (self.y.end - self.y.start),
        )
    }
}

/// `points` without those that land on the pixel of the point kept before
/// them; the last point is always kept, so a line still ends where it did.
pub(super) fn thin(
    points: impl IntoIterator<Item = (f64, f64)>,
    pixel: impl Fn(&(f64, f64)) -> (i32, i32),
) -> Vec<(f64, f64)> {
    let mut kept: Vec<(f64, f64)> = Vec::new();
    let mut last_pixel = None;
    let mut dropped_last = None;
    for point in points {
        let at = pixel(&point);
        if last_pixel == Some(at) {
            dropped_last = Some(point);
            continue;
        }
        kept.push(point);
        last_pixel = Some(at);
        dropped_last = None;
    }
    kept.extend(dropped_last);
    kept
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_on_one_pixel_collapse_but_the_line_keeps_its_ends() {
        let points = (0..1000).map(|i| (f64::from(i) / 100.0, 0.0));
        let thinned = thin(points, |&(x, y)| (x.floor() as i32, y as i32));
        assert_eq!(thinned.first(), Some(&(0.0, 0.0)));
        assert_eq!(thinned.last(), Some(&(9.99, 0.0)));
        assert_eq!(thinned.len(), 11, "{thinned:?}");
    }

    #[test]
    fn the_view_keeps_one_scale_and_maps_both_ways() {
        let view = View::equal_scale(Vec2::new(0.0, 0.0), Vec2::new(10.0, 5.0), (200.0, 200.0));
        assert_eq!(view.x, 0.0..10.0);
        assert_eq!(view.y, -2.5..7.5);
        let p = Vec2::new(2.5, 1.0);
        let back = view.to_data(view.to_pixel(p));
        assert!((back - p).norm() < 1e-12, "{back}");
        assert_eq!(view.to_pixel(Vec2::new(0.0, 7.5)), (0.0, 0.0));
    }
}
