//! The engine adapter, the log's ordering and the event loop.

use std::collections::VecDeque;
use std::io;
use std::time::Duration;

use navsim::tui::{run_loop, simulate_to_feed, EventSource, Feed, LogPanel, Theme, Trace};
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::crossterm::event::{Event, KeyCode, KeyEvent, KeyModifiers};
use ratatui::layout::Rect;
use ratatui::widgets::Widget;
use ratatui::Terminal;

use crate::support::{circle, point_mass, rows, straight_run, two_scenario_app};

fn fig1_like() -> navsim::model::Scenario {
    point_mass(
        "fig1-like",
        (5.0, 5.0),
        (25.0, 25.0),
        vec![
            circle("a", (10.0, 10.5), 2.0),
            circle("big", (15.0, 14.0), 2.0),
        ],
    )
}

#[test]
fn the_engine_feed_is_thinned_ordered_and_ends_with_the_outcome() {
    let mut scenario = fig1_like();
    scenario.solver = navsim::model::SolverSettings::Rk4 {
        dt: 0.001,
        t_max: 1000.0,
        tolerance: 1e-3,
    };
    let feed: Vec<Feed> = simulate_to_feed(&scenario).into_iter().collect();
    let times: Vec<f64> = feed
        .iter()
        .map(|m| match m {
            Feed::Point(p) => p.t,
            Feed::Event(e) => e.t,
            Feed::Finished(end) => end.final_time,
        })
        .collect();
    assert!(times.windows(2).all(|w| w[0] <= w[1] + 1e-9), "time order");
    let points = feed.iter().filter(|m| matches!(m, Feed::Point(_))).count();
    // rk4 at dt = 0.001 up to ≈ 293 s is ≈ 293 000 steps; t_max 1000 over
    // at most 100 000 samples keeps one per 0.01 s.
    assert!((28_000..=31_000).contains(&points), "{points} samples kept");
    let Some(Feed::Finished(end)) = feed.last() else {
        panic!("ends with the outcome")
    };
    assert_eq!(end.outcome, "converged");
    let trace = Trace::from_feed(feed.iter().cloned());
    let last = trace.points().last().expect("samples");
    assert!(
        (last.t - end.final_time).abs() < 1e-9,
        "the last state is kept: {} vs {}",
        last.t,
        end.final_time
    );
    for event in feed.iter().filter_map(|m| match m {
        Feed::Event(e) => Some(e),
        _ => None,
    }) {
        assert!(
            trace.points().iter().any(|p| p.t == event.t),
            "the state at the event at t = {} is kept",
            event.t
        );
    }
    let events: Vec<&str> = feed
        .iter()
        .filter_map(|m| match m {
            Feed::Event(e) => Some(e.text.as_str()),
            _ => None,
        })
        .collect();
    assert!(
        events
            .iter()
            .any(|e| e.starts_with("entered the sensing zone of \"a\"")),
        "{events:?}"
    );
    assert!(
        events.last().is_some_and(|e| e.starts_with("converged")),
        "{events:?}"
    );
}

#[test]
fn the_log_interleaves_cadence_lines_and_events_newest_at_the_bottom() {
    let scenario = point_mass("s", (5.0, 5.0), (25.0, 25.0), Vec::new());
    let trace = Trace::from_feed(straight_run(&scenario, 0.5, 100.0));
    let theme = Theme::plain();
    let panel = LogPanel {
        trace: &trace,
        clock: 60.0,
        interval: 5.0,
        theme: &theme,
    };
    let mut buffer = Buffer::empty(Rect::new(0, 0, 80, 9));
    panel.render(buffer.area, &mut buffer);
    let lines = rows(&buffer);
    let body: Vec<&str> = lines[2..8]
        .iter()
        .map(|l| l.trim_matches(|c| c == '│' || c == ' '))
        .collect();
    let first_field = |l: &str| l.split_whitespace().next().unwrap_or("").to_string();
    let fields: Vec<String> = body.iter().map(|l| first_field(l)).collect();
    assert_eq!(
        fields,
        ["40.000", "45.000", "50.000", "50.000", "55.000", "60.000"],
        "{lines:#?}"
    );
    assert!(
        body[3].contains("▸ halfway"),
        "the event follows the cadence line of its time: {lines:#?}"
    );
    assert!(lines[1].contains("dL/dt"), "a column header: {lines:#?}");
}

struct Scripted(VecDeque<KeyEvent>);

impl EventSource for Scripted {
    fn next_event(&mut self, _timeout: Duration) -> io::Result<Option<Event>> {
        Ok(self.0.pop_front().map(Event::Key))
    }
}

#[test]
fn the_event_loop_draws_handles_keys_and_stops_on_q() {
    let (mut app, _) = two_scenario_app();
    let mut terminal = Terminal::new(TestBackend::new(100, 30)).expect("test backend");
    let keys = [
        KeyCode::Char('?'),
        KeyCode::Char('x'),
        KeyCode::Tab,
        KeyCode::Char('q'),
    ];
    let mut events = Scripted(
        keys.into_iter()
            .map(|k| KeyEvent::new(k, KeyModifiers::NONE))
            .collect(),
    );
    run_loop(&mut terminal, &mut app, &mut events).expect("the loop ends cleanly");
    assert!(app.should_quit());
    assert_eq!(app.session().scenario.name, "second");
    let screen = rows(terminal.backend().buffer()).join("\n");
    assert!(
        screen.contains("Workspace · first") || screen.contains("Workspace · second"),
        "{screen}"
    );
}

#[test]
fn a_run_that_stops_without_an_outcome_is_reported_not_awaited() {
    let scenario = point_mass("s", (5.0, 5.0), (25.0, 25.0), Vec::new());
    let launcher: navsim::tui::Launcher = Box::new(|scenario| {
        let (sender, receiver) = std::sync::mpsc::channel();
        // Everything but the outcome, as if the simulation thread had panicked.
        for message in straight_run(scenario, 1.0, 10.0)
            .into_iter()
            .filter(|m| !matches!(m, Feed::Finished(_)))
        {
            sender.send(message).expect("receiver alive");
        }
        receiver
    });
    let mut app = navsim::tui::App::new("s.nav", vec![scenario], 0, Theme::plain(), launcher);
    app.pump();
    let end = app.session().trace.end().expect("an end is reported");
    assert!(end.outcome.starts_with("aborted"), "{}", end.outcome);
}
