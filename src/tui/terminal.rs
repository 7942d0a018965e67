//! The real terminal: entering and always leaving the alternate screen, and
//! the event loop, generic over the ratatui backend so tests can drive it.

use std::io;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use ratatui::backend::Backend;
use ratatui::crossterm::event::{self, Event, KeyCode, KeyEvent, KeyModifiers};
use ratatui::widgets::Widget;
use ratatui::{DefaultTerminal, Terminal};

use super::app::App;
use super::playback::FRAMES_PER_SECOND;

/// Restores the terminal when dropped, whichever way the UI ends; ratatui's
/// panic hook (installed by [`TerminalGuard::enter`]) covers panics, which
/// may happen before the guard is dropped.
pub struct TerminalGuard {
    pub terminal: DefaultTerminal,
}

impl TerminalGuard {
    /// Raw mode and the alternate screen.
    pub fn enter() -> io::Result<TerminalGuard> {
        Ok(TerminalGuard {
            terminal: ratatui::try_init()?,
        })
    }
}

impl Drop for TerminalGuard {
    fn drop(&mut self) {
        ratatui::restore();
    }
}

/// Where the loop gets its input from.
pub trait EventSource {
    /// The next input event within `timeout`, or `None` if there was none.
    fn next_event(&mut self, timeout: Duration) -> io::Result<Option<Event>>;
}

/// Keyboard and resize events of the real terminal, plus `SIGINT` sent from
/// outside (raw mode turns the Ctrl-C key into a key event, handled by the app).
pub struct Crossterm {
    interrupted: Arc<AtomicBool>,
}

impl Crossterm {
    pub fn new() -> Crossterm {
        let interrupted = Arc::new(AtomicBool::new(false));
        let flag = Arc::clone(&interrupted);
        // Fails only if another handler is installed, which then owns SIGINT.
        let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
        Crossterm { interrupted }
    }
}

impl Default for Crossterm {
    fn default() -> Self {
        Crossterm::new()
    }
}

impl EventSource for Crossterm {
    fn next_event(&mut self, timeout: Duration) -> io::Result<Option<Event>> {
        if self.interrupted.swap(false, Ordering::SeqCst) {
            return Ok(Some(Event::Key(KeyEvent::new(
                KeyCode::Char('c'),
                KeyModifiers::CONTROL,
            ))));
        }
        if event::poll(timeout)? {
            event::read().map(Some)
        } else {
            Ok(None)
        }
    }
}

/// What the event loop drives: the view of a run ([`App`]) or of a
/// watched file ([`super::WatchedApp`]).
pub trait View {
    /// Takes in what arrived from other threads since the last call.
    fn pump(&mut self);
    /// Moves the playback by `wall` of real time.
    fn advance(&mut self, wall: Duration);
    fn handle_key(&mut self, key: KeyEvent);
    fn should_quit(&self) -> bool;
}

impl View for App {
    fn pump(&mut self) {
        App::pump(self);
    }
    fn advance(&mut self, wall: Duration) {
        App::advance(self, wall);
    }
    fn handle_key(&mut self, key: KeyEvent) {
        App::handle_key(self, key);
    }
    fn should_quit(&self) -> bool {
        App::should_quit(self)
    }
}

/// Draws and handles input at a steady frame rate until the app quits.
///
/// Each frame takes in the simulation's news, draws the whole screen (ratatui
/// sends only the cells that changed, so nothing flickers), then waits for
/// keys until the next frame is due and advances the playback by the wall
/// time that passed.
pub fn run_loop<B, V>(
    terminal: &mut Terminal<B>,
    app: &mut V,
    events: &mut impl EventSource,
) -> io::Result<()>
where
    B: Backend,
    B::Error: Send + Sync + 'static,
    V: View,
    for<'a> &'a V: Widget,
{
    let frame = Duration::from_secs(1) / FRAMES_PER_SECOND;
    let mut last = Instant::now();
    while !app.should_quit() {
        app.pump();
        terminal
            .draw(|f| f.render_widget(&*app, f.area()))
            .map_err(io::Error::other)?;
        let due = last + frame;
        while !app.should_quit() {
            let Some(wait) = due.checked_duration_since(Instant::now()) else {
                break;
            };
            // Resizes need nothing: the next draw adapts to the new size.
            if let Some(Event::Key(key)) = events.next_event(wait)? {
                app.handle_key(key);
            }
        }
        let now = Instant::now();
        app.advance(now - last);
        last = now;
    }
    Ok(())
}
