//! The log panel: cadence lines at the round times it promises, and every
//! column readable at the smallest screen.

use navsim::model::SolverSettings;
use navsim::tui::{simulate_to_feed, LogPanel, Theme, Trace, MIN_SIZE};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::widgets::Widget;

use crate::support::{example, rows};

/// The log of `trace` at `clock` with a cadence of `interval`, as text rows.
fn log_rows(trace: &Trace, clock: f64, interval: f64, width: u16, height: u16) -> Vec<String> {
    let theme = Theme::plain();
    let mut buffer = Buffer::empty(Rect::new(0, 0, width, height));
    LogPanel {
        trace,
        clock,
        interval,
        theme: &theme,
    }
    .render(buffer.area, &mut buffer);
    rows(&buffer)
}

/// The `t` of every cadence line (a line whose second field is a number).
fn cadence_times(rows: &[String]) -> Vec<String> {
    rows.iter()
        .filter_map(|row| {
            let fields: Vec<&str> = row.trim_matches('│').split_whitespace().collect();
            let is_cadence = fields.len() >= 2 && fields[1].parse::<f64>().is_ok();
            is_cadence.then(|| fields[0].to_string())
        })
        .collect()
}

/// With `t_max = 3000` the feed kept one sample per 0.06 s, and the rows
/// promised at 8 and 10 showed the samples at 7.98 and 9.96.
#[test]
fn an_arm_run_with_a_long_t_max_logs_at_round_times() {
    let mut scenario = example("fig4_rp_arm.nav").remove(0);
    scenario.solver = SolverSettings::Rk4 {
        dt: 0.01,
        t_max: 3000.0,
        tolerance: 1e-3,
    };
    let trace = Trace::from_feed(simulate_to_feed(&scenario));
    let rows = log_rows(&trace, 10.5, 2.0, 80, 12);
    assert_eq!(
        cadence_times(&rows),
        ["0.000", "2.000", "4.000", "6.000", "8.000", "10.000"],
        "{}",
        rows.join("\n")
    );
}

/// At 60×18 the log's line was 64 columns in a panel of 58: `y` was cut off.
/// The compact columns keep all six, and the last one is the sample's `y`.
#[test]
fn every_column_fits_the_smallest_screen() {
    let scenario = example("fig1.nav").remove(0);
    let trace = Trace::from_feed(simulate_to_feed(&scenario));
    let rows = log_rows(&trace, 25.0, 5.0, MIN_SIZE.0, 6);
    let header: Vec<&str> = rows[1].trim_matches('│').split_whitespace().collect();
    assert_eq!(header, ["t", "L", "dL/dt", "ε", "x", "y"], "{rows:#?}");
    let last = rows[rows.len() - 2].trim_matches('│');
    let fields: Vec<&str> = last.split_whitespace().collect();
    let shown = trace.points_until(25.0).last().expect("a sample");
    let y: f64 = fields[5].parse().expect("y is a number");
    assert!(
        fields.len() == 6 && (y - shown.position.y).abs() < 5e-4,
        "y = {} in {last:?}",
        shown.position.y
    );
}
