//! Compile warnings inside the view: `navsim run` prints them before the
//! full screen opens, which then hides them, so the status bar counts them
//! and `w` lists them.

use navsim::tui::{CompileWarning, Mode, MIN_SIZE};
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use crate::frames::frame;
use crate::support::{engine_app, snapshot};

fn key(c: char) -> KeyEvent {
    KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE)
}

/// The warnings of a file in `tests/fixtures/warnings/`, and its scenarios.
fn fixture(file: &str) -> (Vec<navsim::model::Scenario>, Vec<CompileWarning>) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/warnings")
        .join(file);
    let bytes = std::fs::read(&path).expect("the fixture exists");
    match navsim::model::compile(file, &bytes) {
        Ok(compiled) => (
            compiled.file.scenarios,
            CompileWarning::from_diagnostics(&compiled.warnings),
        ),
        Err(diagnostics) => panic!("{file} compiles: {diagnostics:?}"),
    }
}

#[test]
fn the_status_bar_counts_the_warnings_and_w_lists_them_until_any_key() {
    let file = "outside_workspace.nav";
    let (scenarios, warnings) = fixture(file);
    assert!(!warnings.is_empty(), "the fixture warns");
    let first = warnings[0].clone();
    let mut app = engine_app(file, scenarios).with_warnings(warnings.clone());
    let count = match warnings.len() {
        1 => "⚠ 1 warning (w)".to_string(),
        n => format!("⚠ {n} warnings (w)"),
    };
    let screen = frame(&app, 120, 40);
    assert!(screen.contains(&count), "the count:\n{screen}");
    assert!(screen.contains("w warnings"), "the key hint:\n{screen}");
    app.handle_key(key('w'));
    assert_eq!(
        app.mode(),
        Mode::Warnings {
            resume_playing: true
        }
    );
    let overlay = frame(&app, 100, 30);
    let location = format!("{file}:{}:{}", first.line, first.column);
    assert!(
        overlay.contains(&location) && overlay.contains(&first.message[..20]),
        "the overlay lists {location} {}:\n{overlay}",
        first.message
    );
    snapshot("warnings_outside_workspace_100x30", &overlay);
    app.handle_key(key('q'));
    assert_eq!(
        app.mode(),
        Mode::Playing,
        "q closes the list, it does not quit"
    );
}

/// The location is the primary label's line and column in the file.
#[test]
fn a_warning_is_located_at_its_label() {
    let (_, warnings) = fixture("target_in_sensing_zone.nav");
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/fixtures/warnings/target_in_sensing_zone.nav"),
    )
    .expect("the fixture exists");
    for warning in &warnings {
        let line = text.lines().nth(warning.line - 1).expect("the line exists");
        assert!(
            warning.column <= line.chars().count(),
            "{}:{} lies on the line {line:?}",
            warning.line,
            warning.column
        );
    }
}

/// At the smallest size the count was cut off at the right edge.
#[test]
fn the_count_stays_visible_at_the_smallest_size() {
    let file = "outside_workspace.nav";
    let (scenarios, warnings) = fixture(file);
    let count = warnings.len();
    let app = engine_app(file, scenarios).with_warnings(warnings);
    let screen = frame(&app, MIN_SIZE.0, MIN_SIZE.1);
    let status = screen
        .lines()
        .nth(usize::from(MIN_SIZE.1) - 2)
        .expect("a status line");
    assert!(
        status.contains(&format!("│ ⚠ {count} │ converged")),
        "{status:?}"
    );
    let keys = screen.lines().last().expect("a key line");
    assert!(keys.contains("w warnings"), "{keys:?}");
}

#[test]
fn without_warnings_w_does_nothing_and_nothing_is_counted() {
    let (scenarios, _) = fixture("outside_workspace.nav");
    let mut app = engine_app("clean.nav", scenarios);
    app.handle_key(key('w'));
    assert_eq!(app.mode(), Mode::Playing);
    let screen = frame(&app, 120, 40);
    assert!(!screen.contains("warning"), "{screen}");
}
