//! Whole frames and single panels drawn into `TestBackend` at fixed
//! playback times.

use navsim::model::{Robot, Vec2};
use navsim::tui::{LogPanel, LyapunovPanel, StatusBar, Theme, Trace, WorkspacePanel, MIN_SIZE};
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::layout::Rect;
use ratatui::widgets::Widget;
use ratatui::Terminal;

use crate::support::{circle, engine_app, example, point_mass, rows, snapshot, two_scenario_app};

/// The screen of `app`: an `App`, or any view drawn the same way.
pub(crate) fn frame<V>(app: &V, width: u16, height: u16) -> String
where
    for<'a> &'a V: Widget,
{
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

/// One panel of fig1 at t = 25, alone in a buffer of its own.
fn panel(
    name: &str,
    width: u16,
    height: u16,
    draw: impl Fn(&navsim::tui::Session, &Theme, Rect, &mut Buffer),
) {
    let mut app = engine_app("fig1.nav", example("fig1.nav"));
    app.seek(25.0);
    let mut buffer = Buffer::empty(Rect::new(0, 0, width, height));
    draw(app.session(), &app.theme, buffer.area, &mut buffer);
    snapshot(name, &rows(&buffer).join("\n"));
}

#[test]
fn each_panel_alone() {
    panel("panel_workspace_80x30", 80, 30, |s, theme, area, buf| {
        let clock = s.playback.clock;
        WorkspacePanel {
            scenario: &s.scenario,
            trace: &s.trace,
            overlays: &[],
            clock,
            theme,
        }
        .render(area, buf);
    });
    panel("panel_lyapunov_60x24", 60, 24, |s, theme, area, buf| {
        let clock = s.playback.clock;
        LyapunovPanel {
            trace: &s.trace,
            clock,
            log_scale: true,
            theme,
        }
        .render(area, buf);
    });
    panel("panel_log_80x10", 80, 10, |s, theme, area, buf| {
        let (clock, interval) = (s.playback.clock, s.playback.log_interval);
        LogPanel {
            trace: &s.trace,
            clock,
            interval,
            theme,
        }
        .render(area, buf);
    });
    let mut app = engine_app("fig1.nav", example("fig1.nav"));
    app.seek(25.0);
    let mut buffer = Buffer::empty(Rect::new(0, 0, 110, 2));
    StatusBar { app: &app }.render(buffer.area, &mut buffer);
    snapshot("panel_status_110x2", &rows(&buffer).join("\n"));
}

/// A rotated ellipse and a robot of radius 1, which fig1 does not have.
#[test]
fn rotated_obstacle_and_robot_disk() {
    let mut scenario = point_mass(
        "rotated",
        (5.0, 5.0),
        (25.0, 25.0),
        vec![circle("tilted", (15.0, 15.0), 1.0)],
    );
    scenario.obstacles[0].semi_axes = Vec2::new(8.0, 1.5);
    scenario.obstacles[0].angle = std::f64::consts::FRAC_PI_4;
    if let Robot::PointMass(robot) = &mut scenario.robot {
        robot.radius = 1.0;
    }
    workspace_alone_70x30("panel_workspace_rotated_70x30", &scenario);
}

/// An arm with a reach limit draws it as a second artificial obstacle,
/// whole: the view was sized for the link alone and cut the limit's circle
/// at the canvas edges.
#[test]
fn arm_reach_limit() {
    let mut scenario = example("fig4_rp_arm.nav").remove(0);
    if let Robot::RpArm(arm) = &mut scenario.robot {
        arm.max_extension = Some(8.0);
    }
    let panel = workspace_alone_70x30("panel_workspace_arm_reach_70x30", &scenario);
    let canvas_edges: Vec<(usize, String)> = panel
        .iter()
        .enumerate()
        .filter_map(|(row, line)| {
            let cells: Vec<char> = line.chars().collect();
            let axis = cells.iter().position(|&c| c == '│' || c == '┤')?;
            let axis = axis
                + 1
                + cells[axis + 1..]
                    .iter()
                    .position(|&c| c == '│' || c == '┤')?;
            let (first, last) = (cells.get(axis + 1)?, cells.get(cells.len() - 3)?);
            let is_dot = |c: &char| ('\u{2801}'..='\u{28FF}').contains(c);
            (is_dot(first) || is_dot(last)).then(|| (row, line.clone()))
        })
        .collect();
    assert!(
        canvas_edges.is_empty(),
        "the drawing touches the canvas edge: {canvas_edges:#?}"
    );
}

/// The workspace panel of `scenario` before its run, at 70×30, snapshotted
/// as `name`; its rows.
fn workspace_alone_70x30(name: &str, scenario: &navsim::model::Scenario) -> Vec<String> {
    let trace = Trace::default();
    let theme = Theme::plain();
    let panel = WorkspacePanel {
        scenario,
        trace: &trace,
        overlays: &[],
        clock: 0.0,
        theme: &theme,
    };
    let mut buffer = Buffer::empty(Rect::new(0, 0, 70, 30));
    panel.render(buffer.area, &mut buffer);
    let rows = rows(&buffer);
    snapshot(name, &rows.join("\n"));
    rows
}

/// The corridor crossing, two robots: each drawn with its trail, the log
/// naming robots, the status bar counting arrivals.
#[test]
fn a_fleet_of_two_robots_frames() {
    let mut app = engine_app("corridor.nav", example("robots/corridor.nav"));
    // Just after they pass each other (closest at t ≈ 13.4).
    app.seek(15.0);
    let middle = frame(&app, 120, 40);
    assert!(
        middle.contains("─ east") && middle.contains("─ west"),
        "{middle}"
    );
    assert!(
        middle.contains("robot \"west\""),
        "the log names robots:\n{middle}"
    );
    snapshot("corridor_middle_120x40", &middle);
    app.seek(f64::INFINITY);
    let end = frame(&app, 120, 40);
    assert!(end.contains("2 of 2 robots converged"), "{end}");
    snapshot("corridor_end_120x40", &end);
}
