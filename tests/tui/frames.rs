//! Whole frames and single panels drawn into `TestBackend` at fixed
//! playback times.

use navsim::tui::{App, MIN_SIZE};
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::Terminal;

use crate::support::{engine_app, example, rows, snapshot, two_scenario_app};

pub fn frame(app: &App, width: u16, height: u16) -> String {
    let mut terminal = Terminal::new(TestBackend::new(width, height)).expect("test backend");
    terminal
        .draw(|f| f.render_widget(app, f.area()))
        .expect("draw");
    rows(terminal.backend().buffer()).join("\n")
}

#[test]
fn straight_run_at_t30_whole_frame() {
    let (mut app, _) = two_scenario_app();
    app.seek(30.0);
    snapshot("straight_run_t30_100x32", &frame(&app, 100, 32));
}

/// The three instants every example is shown at: the start, a moment in
/// the thick of the obstacles, and the end.
fn at_start_middle_end(name: &str, file: &str, middle: f64) {
    let mut app = engine_app(file, example(file));
    for (label, time) in [("start", 0.0), ("middle", middle), ("end", f64::INFINITY)] {
        app.seek(time);
        snapshot(&format!("{name}_{label}_120x40"), &frame(&app, 120, 40));
    }
}

#[test]
fn fig1_frames() {
    at_start_middle_end("fig1", "fig1.nav", 25.0);
}

#[test]
fn fig4_frames() {
    at_start_middle_end("fig4", "fig4_rp_arm.nav", 10.0);
}

#[test]
fn fig1_at_the_smallest_size_and_with_the_help_open() {
    let mut app = engine_app("fig1.nav", example("fig1.nav"));
    app.seek(25.0);
    snapshot("fig1_middle_60x18", &frame(&app, MIN_SIZE.0, MIN_SIZE.1));
    app.handle_key(KeyEvent::new(KeyCode::Char('?'), KeyModifiers::NONE));
    snapshot("fig1_help_100x30", &frame(&app, 100, 30));
}

#[test]
fn linear_scale_frame() {
    let mut app = engine_app("fig1.nav", example("fig1.nav"));
    app.handle_key(KeyEvent::new(KeyCode::Char('l'), KeyModifiers::NONE));
    app.seek(25.0);
    snapshot("fig1_linear_middle_100x30", &frame(&app, 100, 30));
}
