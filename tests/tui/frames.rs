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

#[test]
fn preview_engine() {
    let mut s = crate::support::point_mass("fig1", (5.0, 5.0), (25.0, 25.0), vec![
        crate::support::circle("a", (10.0, 10.5), 2.0),
        crate::support::circle("big", (15.0, 14.0), 2.0),
        crate::support::circle("c", (20.0, 21.0), 1.5),
    ]);
    s.obstacles[0].semi_axes = navsim::model::Vec2::new(2.0, 1.0);
    s.obstacles[1].semi_axes = navsim::model::Vec2::new(1.0, 2.0);
    s.obstacles[1].angle = 0.6;
    s.target.radius = 0.5;
    let mut app = crate::support::engine_app("fig1.nav", vec![s]);
    for t in [20.0, 60.0, 1000.0] {
        app.seek(t);
        println!("{}", frame(&app, 120, 40));
    }
}

#[test]
fn preview_arm() {
    let mut s = crate::support::point_mass("fig4", (4.3, 8.4), (-9.3, -1.9), vec![]);
    s.robot = navsim::model::Robot::RpArm(navsim::model::RpArm { link: 3.0, start: navsim::model::Vec2::new(4.3, 8.4), speed: 1.0, max_extension: None });
    s.workspace = navsim::model::Workspace { min: navsim::model::Vec2::new(-12.0, -6.0), max: navsim::model::Vec2::new(8.0, 10.0), explicit: false };
    let mut app = crate::support::engine_app("fig4.nav", vec![s]);
    for t in [0.0, 12.0, 1000.0] {
        app.seek(t);
        println!("{}", frame(&app, 120, 40));
    }
}
