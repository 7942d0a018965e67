//! The view of a watched file (`navsim run --watch`), fed its compiles by
//! hand: a good compile restarts the run keeping the scenario shown and the
//! playback mode, a failed one shows its diagnostics over the last good
//! run, a missing file says so.

use std::sync::mpsc::{self, Sender};

use navsim::model::{self, Scenario};
use navsim::tui::{FileNews, FileProblem, Launcher, Mode, Theme, View, WatchState, WatchedApp};
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use crate::frames::frame;
use crate::support::{snapshot, watched_source, BROKEN_SOURCE};

fn key(code: KeyCode) -> KeyEvent {
    KeyEvent::new(code, KeyModifiers::NONE)
}

/// A watched view whose runs are computed at once (the same frames every
/// time), and the sender of its news.
fn watched(wanted: Option<&str>) -> (WatchedApp, Sender<FileNews>) {
    let (sender, news) = mpsc::channel();
    let launcher: Launcher = Box::new(navsim::tui::simulate_to_feed);
    let app = WatchedApp::new(
        "watched.nav",
        wanted.map(str::to_owned),
        Theme::plain(),
        launcher,
        news,
    );
    (app, sender)
}

/// What a compile of `source` sends.
fn compiled(source: &str) -> FileNews {
    match model::compile("watched.nav", source.as_bytes()) {
        Ok(compiled) => FileNews::Compiled {
            laws: compiled
                .file
                .scenarios
                .into_iter()
                .map(|scenario| vec![scenario])
                .collect(),
            warnings: compiled.warnings,
        },
        Err(diagnostics) => FileNews::Failed(FileProblem::Diagnostics(diagnostics)),
    }
}

fn send(app: &mut WatchedApp, sender: &Sender<FileNews>, news: FileNews) {
    sender.send(news).expect("the view is alive");
    app.pump();
}

fn shown(app: &WatchedApp) -> &Scenario {
    &app.app().expect("a run").session().scenario
}

#[test]
fn a_file_that_never_compiled_shows_the_panel_and_no_run() {
    let (mut app, sender) = watched(None);
    send(&mut app, &sender, compiled(BROKEN_SOURCE));
    assert!(app.app().is_none(), "no run yet");
    assert_eq!(app.state(), WatchState::Failed);
    let screen = frame(&app, 100, 30);
    assert!(
        screen.contains("watched.nav does not compile") && screen.contains("radius"),
        "the diagnostics are in the panel:\n{screen}"
    );
    assert!(
        screen.contains("no run yet │ ✗ compile error (e)"),
        "{screen}"
    );
    snapshot("watch_no_run_yet_100x30", &screen);
    app.handle_key(key(KeyCode::Char('q')));
    assert!(app.should_quit(), "q quits without a run too");
}

#[test]
fn an_error_shows_over_the_last_good_run_and_a_fix_restarts_it() {
    let (mut app, sender) = watched(None);
    send(&mut app, &sender, compiled(&watched_source("first")));
    assert_eq!(app.state(), WatchState::Watching);
    assert!(frame(&app, 100, 30).contains("◉ watching"));

    send(&mut app, &sender, compiled(BROKEN_SOURCE));
    assert_eq!(shown(&app).name, "first", "the last good run stays");
    let screen = frame(&app, 100, 30);
    assert!(
        screen.contains("does not compile") && screen.contains("Workspace · first"),
        "the panel over the run:\n{screen}"
    );
    assert!(screen.contains("✗ compile error (e)"), "{screen}");
    snapshot("watch_error_over_the_run_100x30", &screen);

    app.handle_key(key(KeyCode::Char('e')));
    let hidden = frame(&app, 100, 30);
    assert!(
        !hidden.contains("does not compile"),
        "e hides it:\n{hidden}"
    );
    app.handle_key(key(KeyCode::Char('e')));
    assert!(
        frame(&app, 100, 30).contains("does not compile"),
        "e shows it again"
    );

    send(&mut app, &sender, compiled(&watched_source("second")));
    assert_eq!(shown(&app).name, "second");
    let fixed = frame(&app, 100, 30);
    assert!(
        !fixed.contains("does not compile") && fixed.contains("◉ watching"),
        "the fix clears the panel:\n{fixed}"
    );
}

#[test]
fn a_reload_keeps_the_scenario_shown_by_name_and_the_playback_mode() {
    let two =
        |first: &str, second: &str| format!("{}{}", watched_source(first), watched_source(second));
    let (mut app, sender) = watched(Some("b"));
    send(&mut app, &sender, compiled(&two("a", "b")));
    assert_eq!(shown(&app).name, "b", "--scenario picks the first shown");
    app.handle_key(key(KeyCode::Char(' ')));
    let paused = app.app().expect("a run").mode();
    assert_eq!(paused, Mode::Paused);

    // `b` moves to the front: still shown, still paused, from the start.
    send(&mut app, &sender, compiled(&two("b", "c")));
    let run = app.app().expect("a run");
    assert_eq!((run.position(), run.mode()), ((0, 2), Mode::Paused));
    assert_eq!(run.session().playback.clock, 0.0);
    assert_eq!(shown(&app).name, "b");

    // `b` is gone: the first is shown.
    send(&mut app, &sender, compiled(&two("c", "d")));
    assert_eq!(shown(&app).name, "c");
}

#[test]
fn a_missing_file_is_said_over_the_run_and_its_return_runs_again() {
    let (mut app, sender) = watched(None);
    send(&mut app, &sender, compiled(&watched_source("first")));
    send(&mut app, &sender, compiled(BROKEN_SOURCE));
    send(&mut app, &sender, FileNews::Missing);
    let screen = frame(&app, 100, 30);
    assert!(
        screen.contains("watched.nav is missing: watching for it to come back")
            && screen.contains("? file missing"),
        "{screen}"
    );
    assert!(
        !screen.contains("does not compile") && screen.contains("Workspace · first"),
        "the missing file's old errors are gone, its last run stays:
{screen}"
    );
    snapshot("watch_missing_100x30", &screen);
    send(&mut app, &sender, compiled(&watched_source("back")));
    assert_eq!(app.state(), WatchState::Watching);
    assert_eq!(shown(&app).name, "back");
}

#[test]
fn a_long_report_scrolls_and_says_which_lines_are_shown() {
    // Twelve bad targets: far more report than a 24-row screen holds.
    let bad_targets: String = (0..12)
        .map(|k| format!("scenario \"s{k}\" {{ target {{ center = (1, 1)  radius = -1 }} }}\n"))
        .collect();
    let (mut app, sender) = watched(None);
    send(&mut app, &sender, compiled(&bad_targets));
    let top = frame(&app, 80, 24);
    assert!(
        top.contains("lines 1–"),
        "the panel counts its lines:\n{top}"
    );
    app.handle_key(key(KeyCode::PageDown));
    let paged = frame(&app, 80, 24);
    assert_ne!(top, paged, "PgDn scrolls");
    for _ in 0..1000 {
        app.handle_key(key(KeyCode::Down));
    }
    let bottom = frame(&app, 80, 24);
    let of = bottom
        .lines()
        .find_map(|line| line.split("lines ").nth(1))
        .expect("the line count");
    let (shown, total) = of.split_once(" of ").expect("`a–b of n`");
    let last = shown.split('–').nth(1).expect("a range");
    let total = total.trim_matches(|c: char| !c.is_ascii_digit());
    assert_eq!(last, total, "scrolling stops at the last line: {of}");
    app.handle_key(key(KeyCode::PageUp));
    assert_ne!(frame(&app, 80, 24), bottom, "PgUp scrolls back");
}
