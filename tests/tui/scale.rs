//! The equal-aspect mapping and the axis ticks.

use navsim::model::Vec2;
use navsim::tui::{nice_step, tick_label, ticks, Viewport};

#[test]
fn viewport_has_one_scale_for_both_axes_and_contains_the_world() {
    let worlds = [
        (Vec2::new(0.0, 0.0), Vec2::new(30.0, 30.0)),
        (Vec2::new(-12.0, -3.0), Vec2::new(10.0, 9.5)),
        (Vec2::new(0.0, 0.0), Vec2::new(1.0, 100.0)),
        (Vec2::new(-1e-3, 2.0), Vec2::new(1e-3, 2.001)),
    ];
    for (min, max) in worlds {
        for (cols, rows) in [(10, 5), (80, 24), (300, 100), (7, 40), (1, 1)] {
            let v = Viewport::fit(min, max, cols, rows).expect("room for a canvas");
            let (ux, uy) = v.units_per_dot();
            assert!(
                (ux - uy).abs() <= 1e-12 * ux.max(uy),
                "{cols}×{rows}: {ux} vs {uy}"
            );
            assert!(v.x_bounds[0] <= min.x + 1e-12 && v.x_bounds[1] >= max.x - 1e-12);
            assert!(v.y_bounds[0] <= min.y + 1e-12 && v.y_bounds[1] >= max.y - 1e-12);
            let tight_x =
                (v.x_bounds[1] - v.x_bounds[0] - (max.x - min.x)).abs() < 1e-9 * ux.max(1.0);
            let tight_y =
                (v.y_bounds[1] - v.y_bounds[0] - (max.y - min.y)).abs() < 1e-9 * uy.max(1.0);
            assert!(tight_x || tight_y, "the world fills one axis exactly");
            let centre = (min + max) / 2.0;
            assert!(((v.x_bounds[0] + v.x_bounds[1]) / 2.0 - centre.x).abs() < 1e-9);
            assert!(((v.y_bounds[0] + v.y_bounds[1]) / 2.0 - centre.y).abs() < 1e-9);
        }
    }
}

#[test]
fn a_cell_holds_two_by_four_dots() {
    let v = Viewport::fit(Vec2::zeros(), Vec2::new(10.0, 10.0), 40, 10).expect("canvas");
    assert_eq!(v.dots, (80, 40));
    // A square world in 40×10 cells = 80×40 dots: y is the tight axis.
    assert!((v.units_per_dot().1 - 10.0 / 39.0).abs() < 1e-12);
    assert_eq!(v.column_of(v.x_bounds[0]), Some(0));
    assert_eq!(v.column_of(v.x_bounds[1]), Some(39));
    assert_eq!(v.row_of(v.y_bounds[1]), Some(0));
    assert_eq!(v.row_of(v.y_bounds[0]), Some(9));
    assert_eq!(v.row_of(v.y_bounds[0] - 1.0), None);
}

#[test]
fn degenerate_viewports_are_refused() {
    assert_eq!(
        Viewport::fit(Vec2::zeros(), Vec2::repeat(f64::NAN), 10, 10),
        None
    );
    assert_eq!(Viewport::fit(Vec2::zeros(), Vec2::repeat(1.0), 0, 10), None);
    assert!(
        Viewport::fit(Vec2::repeat(2.0), Vec2::repeat(2.0), 10, 10).is_some(),
        "a point world still maps"
    );
}

#[test]
fn ticks_are_round_multiples() {
    assert_eq!(nice_step(0.3), 0.5);
    assert_eq!(nice_step(1.0), 1.0);
    assert_eq!(nice_step(1.1), 2.0);
    assert_eq!(nice_step(7.0), 10.0);
    assert_eq!(nice_step(0.012), 0.02);
    assert_eq!(ticks(-1.2, 3.1, 1.0), vec![-1.0, 0.0, 1.0, 2.0, 3.0]);
    assert_eq!(ticks(-0.4, 0.4, 0.5), vec![0.0]);
    assert!(ticks(1.0, 0.0, 1.0).is_empty());
    assert_eq!(tick_label(2.5, 0.5), "2.5");
    assert_eq!(tick_label(20.0, 5.0), "20");
    assert_eq!(tick_label(-0.04, 0.02), "-0.04");
}

#[test]
fn scientific_numbers_have_a_signed_two_digit_exponent() {
    use navsim::tui::sci;
    assert_eq!(sci(123.456, 4), "1.2346e+02");
    assert_eq!(sci(-0.000_12, 2), "-1.20e-04");
    assert_eq!(sci(0.0, 1), "0.0e+00");
    assert_eq!(sci(6.02e123, 1), "6.0e+123");
    assert_eq!(sci(f64::NAN, 3), "NaN");
}
