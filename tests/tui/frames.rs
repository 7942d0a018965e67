//! Whole frames and single panels drawn into `TestBackend` at fixed
//! playback times.

use navsim::tui::App;
use ratatui::backend::TestBackend;
use ratatui::Terminal;

use crate::support::{rows, snapshot, two_scenario_app};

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
