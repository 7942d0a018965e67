//! Key handling through injected key events, and playback advance.

use std::time::Duration;

use navsim::tui::{Mode, SPEEDS};
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

use crate::support::two_scenario_app;

fn press(code: KeyCode) -> KeyEvent {
    KeyEvent::new(code, KeyModifiers::NONE)
}

fn char_key(c: char) -> KeyEvent {
    press(KeyCode::Char(c))
}

#[test]
fn space_pauses_and_resumes() {
    let (mut app, _) = two_scenario_app();
    assert_eq!(app.mode(), Mode::Playing);
    app.handle_key(char_key(' '));
    assert_eq!(app.mode(), Mode::Paused);
    app.advance(Duration::from_secs(1));
    assert_eq!(
        app.session().playback.clock,
        0.0,
        "a paused clock stands still"
    );
    app.handle_key(char_key(' '));
    assert_eq!(app.mode(), Mode::Playing);
}

#[test]
fn playing_advances_by_wall_time_times_speed_and_pauses_at_the_end() {
    let (mut app, _) = two_scenario_app();
    let speed = app.session().playback.speed();
    app.advance(Duration::from_millis(500));
    let expected = (0.5 * speed).min(100.0);
    assert!((app.session().playback.clock - expected).abs() < 1e-9);
    app.advance(Duration::from_secs(10_000));
    assert_eq!(
        app.session().playback.clock,
        100.0,
        "never past the end of the run"
    );
    assert_eq!(app.mode(), Mode::Paused, "the end of a finished run pauses");
    app.handle_key(char_key(' '));
    assert_eq!(
        (app.mode(), app.session().playback.clock),
        (Mode::Playing, 0.0),
        "space at the end replays"
    );
}

#[test]
fn plus_and_minus_change_speed_within_the_offered_range() {
    let (mut app, _) = two_scenario_app();
    let start = app.session().playback.speed_index;
    app.handle_key(char_key('+'));
    assert_eq!(app.session().playback.speed_index, start + 1);
    app.handle_key(char_key('-'));
    app.handle_key(char_key('-'));
    assert_eq!(app.session().playback.speed_index, start - 1);
    for _ in 0..SPEEDS.len() + 2 {
        app.handle_key(char_key('-'));
    }
    assert_eq!(app.session().playback.speed(), SPEEDS[0]);
    for _ in 0..SPEEDS.len() + 2 {
        app.handle_key(char_key('='));
    }
    assert_eq!(app.session().playback.speed(), SPEEDS[SPEEDS.len() - 1]);
}

#[test]
fn releases_and_repeats_are_ignored() {
    let (mut app, _) = two_scenario_app();
    for kind in [KeyEventKind::Release, KeyEventKind::Repeat] {
        app.handle_key(KeyEvent::new_with_kind(
            KeyCode::Char(' '),
            KeyModifiers::NONE,
            kind,
        ));
        app.handle_key(KeyEvent::new_with_kind(
            KeyCode::Char('q'),
            KeyModifiers::NONE,
            kind,
        ));
    }
    assert_eq!(app.mode(), Mode::Playing);
}

#[test]
fn arrows_pause_and_step_through_samples() {
    let (mut app, _) = two_scenario_app();
    app.handle_key(press(KeyCode::Right));
    assert_eq!(app.mode(), Mode::Paused);
    let after_one = app.session().playback.clock;
    assert!(
        after_one >= 0.5,
        "at least one sample forward, got {after_one}"
    );
    app.handle_key(press(KeyCode::Right));
    assert!(app.session().playback.clock > after_one);
    app.handle_key(press(KeyCode::Left));
    app.handle_key(press(KeyCode::Left));
    assert_eq!(app.session().playback.clock, 0.0);
    app.handle_key(press(KeyCode::Left));
    assert_eq!(app.session().playback.clock, 0.0, "never before the start");
}

#[test]
fn home_end_and_restart_jump() {
    let (mut app, _) = two_scenario_app();
    app.handle_key(press(KeyCode::End));
    assert_eq!(app.session().playback.clock, 100.0);
    app.handle_key(press(KeyCode::Home));
    assert_eq!(app.session().playback.clock, 0.0);
    app.handle_key(char_key(' '));
    app.handle_key(press(KeyCode::End));
    app.handle_key(char_key('r'));
    assert_eq!(
        (app.mode(), app.session().playback.clock),
        (Mode::Playing, 0.0)
    );
}

#[test]
fn l_toggles_the_log_scale() {
    let (mut app, _) = two_scenario_app();
    assert!(app.log_scale, "log scale is the default");
    app.handle_key(char_key('l'));
    assert!(!app.log_scale);
    app.handle_key(char_key('l'));
    assert!(app.log_scale);
}

#[test]
fn tab_n_and_p_switch_scenarios_launching_each_run_once() {
    let (mut app, launches) = two_scenario_app();
    assert_eq!(
        (app.position(), launches.get()),
        ((0, 2), 1),
        "only the shown scenario runs"
    );
    app.handle_key(press(KeyCode::Tab));
    assert_eq!(app.session().scenario.name, "second");
    assert_eq!(launches.get(), 2);
    app.handle_key(char_key('n'));
    assert_eq!(app.session().scenario.name, "first", "wraps around");
    app.handle_key(char_key('p'));
    assert_eq!(app.session().scenario.name, "second");
    app.handle_key(press(KeyCode::BackTab));
    assert_eq!(app.session().scenario.name, "first");
    assert_eq!(launches.get(), 2, "a run is launched once");
}

#[test]
fn each_scenario_keeps_its_own_playback() {
    let (mut app, _) = two_scenario_app();
    app.handle_key(press(KeyCode::End));
    app.handle_key(press(KeyCode::Tab));
    assert_eq!(app.session().playback.clock, 0.0);
    app.handle_key(press(KeyCode::Tab));
    assert_eq!(app.session().playback.clock, 100.0);
}

#[test]
fn help_opens_with_question_mark_and_any_key_closes_it() {
    let (mut app, _) = two_scenario_app();
    app.handle_key(char_key('?'));
    assert_eq!(
        app.mode(),
        Mode::Help {
            resume_playing: true
        }
    );
    app.advance(Duration::from_secs(1));
    assert_eq!(
        app.session().playback.clock,
        0.0,
        "help pauses the playback"
    );
    app.handle_key(press(KeyCode::Esc));
    assert_eq!(
        app.mode(),
        Mode::Playing,
        "Esc closes the help, it does not quit"
    );
    app.handle_key(char_key(' '));
    app.handle_key(char_key('?'));
    app.handle_key(char_key('x'));
    assert_eq!(
        app.mode(),
        Mode::Paused,
        "back to the mode help was opened from"
    );
}

#[test]
fn q_esc_and_ctrl_c_quit() {
    for key in [
        char_key('q'),
        press(KeyCode::Esc),
        KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL),
    ] {
        let (mut app, _) = two_scenario_app();
        app.handle_key(key);
        assert!(app.should_quit(), "{key:?} should quit");
    }
    let (mut app, _) = two_scenario_app();
    app.handle_key(char_key('?'));
    app.handle_key(KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL));
    assert!(app.should_quit(), "Ctrl-C quits from the help too");
}

/// The help says any key closes it: `q` there closes the help, and only a
/// second `q` quits.
#[test]
fn q_in_the_help_closes_the_help_and_a_second_q_quits() {
    let (mut app, _) = two_scenario_app();
    app.handle_key(char_key('?'));
    app.handle_key(char_key('q'));
    assert_eq!(app.mode(), Mode::Playing, "q closes the help");
    app.handle_key(char_key('q'));
    assert!(app.should_quit(), "q outside the help quits");
}
