//! Whole-screen layout: the small-terminal message, sizes, round circles.

use navsim::model::Vec2;
use navsim::tui::{Theme, Trace, WorkspacePanel, MIN_SIZE};
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::widgets::Widget;
use ratatui::Terminal;

use crate::support::{braille_dots, circle, point_mass, rows, snapshot, two_scenario_app};

fn draw_app(width: u16, height: u16) -> Buffer {
    let (app, _) = two_scenario_app();
    let mut terminal = Terminal::new(TestBackend::new(width, height)).expect("test backend");
    terminal
        .draw(|f| f.render_widget(&app, f.area()))
        .expect("draw");
    terminal.backend().buffer().clone()
}

#[test]
fn a_tiny_terminal_gets_the_enlarge_message_and_nothing_else() {
    for (width, height) in [(10, 5), (1, 1), (MIN_SIZE.0 - 1, 40), (200, MIN_SIZE.1 - 1)] {
        let buffer = draw_app(width, height);
        let text: String = rows(&buffer).concat();
        let words: String = text.split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(
            words.starts_with("enlarge") || width < 7,
            "{width}×{height}: {words:?}"
        );
        assert!(
            words.contains("60×18") || width < 8,
            "{width}×{height}: says what size is needed"
        );
        assert!(
            braille_dots(&buffer).is_empty(),
            "{width}×{height}: no panel drawn"
        );
    }
    let buffer = draw_app(10, 5);
    snapshot("too_small_10x5", &rows(&buffer).join("\n"));
}

#[test]
fn the_smallest_and_a_huge_terminal_get_the_full_layout() {
    for (width, height) in [MIN_SIZE, (300, 100)] {
        let buffer = draw_app(width, height);
        let text = rows(&buffer).join("\n");
        assert!(!text.contains("enlarge"), "{width}×{height}");
        assert!(text.contains("Workspace") && text.contains("Lyapunov") && text.contains("Log"));
        assert!(!braille_dots(&buffer).is_empty());
    }
}

#[test]
fn circles_are_drawn_round_at_any_panel_shape() {
    // A lone circle whose sensing zone (radius 4 + d_max 1) is the outermost
    // drawing; the robot, start and target sit inside it.
    let mut scenario = point_mass(
        "round",
        (14.0, 15.0),
        (16.0, 15.0),
        vec![circle("c", (15.0, 15.0), 4.0)],
    );
    scenario.workspace.explicit = false;
    scenario.workspace.min = Vec2::new(9.0, 9.0);
    scenario.workspace.max = Vec2::new(21.0, 21.0);
    let trace = Trace::default();
    let theme = Theme::plain();
    for (width, height) in [(40, 20), (120, 20), (30, 60), (200, 70)] {
        let panel = WorkspacePanel {
            scenario: &scenario,
            trace: &trace,
            overlays: &[],
            clock: 0.0,
            theme: &theme,
        };
        let mut buffer = Buffer::empty(Rect::new(0, 0, width, height));
        panel.render(buffer.area, &mut buffer);
        let dots = braille_dots(&buffer);
        let extent = |axis: fn(&(u32, u32)) -> u32| {
            let values = dots.iter().map(axis);
            values.clone().max().unwrap_or(0) - values.min().unwrap_or(0)
        };
        let (w, h) = (extent(|d| d.0), extent(|d| d.1));
        assert!(
            w > 10,
            "{width}×{height}: the circle is drawn ({w} dots wide)"
        );
        assert!(
            w.abs_diff(h) <= 1,
            "{width}×{height}: {w} dots wide but {h} tall"
        );
    }
}

#[test]
fn the_plain_theme_draws_no_colour_and_the_coloured_one_does() {
    use navsim::tui::App;
    use ratatui::style::Color;
    let colours = |theme: Theme| {
        let scenarios = crate::support::example("fig1.nav");
        let mut app = App::new(
            "fig1.nav",
            scenarios,
            0,
            theme,
            Box::new(navsim::tui::simulate_to_feed),
        );
        app.seek(30.0);
        let mut terminal = Terminal::new(TestBackend::new(120, 40)).expect("test backend");
        terminal
            .draw(|f| f.render_widget(&app, f.area()))
            .expect("draw");
        let buffer = terminal.backend().buffer().clone();
        let text = rows(&buffer).join("\n");
        let coloured = buffer
            .content()
            .iter()
            .filter(|cell| cell.fg != Color::Reset || cell.bg != Color::Reset)
            .count();
        (text, coloured)
    };
    let (plain_text, plain_coloured) = colours(Theme::plain());
    let (coloured_text, coloured_cells) = colours(Theme::colored());
    assert_eq!(plain_coloured, 0, "NO_COLOR: no cell has a colour");
    assert!(
        coloured_cells > 100,
        "the colour theme colours the drawing ({coloured_cells} cells)"
    );
    assert_eq!(
        plain_text, coloured_text,
        "the same layout and glyphs either way"
    );
}

#[test]
fn a_narrow_status_bar_keeps_time_speed_mode_and_outcome() {
    let buffer = draw_app(MIN_SIZE.0, 20);
    let lines = rows(&buffer);
    let status = &lines[lines.len() - 2];
    for part in ["t=0.00/100.00", "×", "▶ playing", "converged"] {
        assert!(status.contains(part), "{part:?} missing from {status:?}");
    }
    let keys = &lines[lines.len() - 1];
    assert!(
        keys.contains("? help") && keys.contains("q quit"),
        "{keys:?}"
    );
}

/// The columns of every `┬` on the workspace's x axis that has no label
/// under it (a digit within three columns).
fn unlabelled_x_ticks(rows: &[String]) -> Vec<usize> {
    let grid: Vec<Vec<char>> = rows.iter().map(|r| r.chars().collect()).collect();
    let Some(axis) = grid
        .iter()
        .position(|r| r.contains(&'└') && r.contains(&'┬'))
    else {
        return Vec::new();
    };
    let labels = &grid[axis + 1];
    (0..grid[axis].len())
        .filter(|&c| grid[axis][c] == '┬')
        .filter(|&c| {
            !(c.saturating_sub(3)..=c + 3).any(|k| labels.get(k).is_some_and(char::is_ascii_digit))
        })
        .collect()
}

/// At some sizes the arm's leftmost tick fell in the canvas's first column,
/// and its label (which would start one column left, under the corner) was
/// dropped; the rightmost one could be dropped likewise at the right edge.
#[test]
fn every_x_tick_of_the_arm_view_has_a_label_at_every_size() {
    let scenario = crate::support::example("fig4_rp_arm.nav").remove(0);
    let trace = Trace::from_feed(navsim::tui::simulate_to_feed(&scenario));
    let theme = Theme::plain();
    let panel = WorkspacePanel {
        scenario: &scenario,
        trace: &trace,
        overlays: &[],
        clock: f64::INFINITY,
        theme: &theme,
    };
    // Whole screens where the leftmost label was missing.
    let mut app = crate::support::engine_app("fig4_rp_arm.nav", vec![scenario.clone()]);
    app.seek(f64::INFINITY);
    for (width, height) in [(85, 18), (118, 21), (138, 24), (153, 33)] {
        let screen = crate::frames::frame(&app, width, height);
        let rows: Vec<String> = screen.lines().map(String::from).collect();
        let missing = unlabelled_x_ticks(&rows);
        assert!(
            missing.is_empty(),
            "{width}×{height}: {missing:?}\n{screen}"
        );
    }
    for width in 20..=100 {
        for height in (12..=42).step_by(3) {
            let mut buffer = Buffer::empty(Rect::new(0, 0, width, height));
            panel.render(buffer.area, &mut buffer);
            let rows = rows(&buffer);
            let missing = unlabelled_x_ticks(&rows);
            assert!(
                missing.is_empty(),
                "{width}×{height}: ticks at columns {missing:?} have no label\n{}",
                rows.join("\n")
            );
        }
    }
}
