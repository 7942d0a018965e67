//! The terminal UI: scale mapping, key handling, layout, frames drawn into
//! ratatui's `TestBackend`, and the real binary under tmux; `--watch`, in
//! the view and headless.

#[path = "tui/support.rs"]
mod support;

#[path = "tui/frames.rs"]
mod frames;
#[path = "tui/keys.rs"]
mod keys;
#[path = "tui/log.rs"]
mod log;
#[path = "tui/playback.rs"]
mod playback;
#[path = "tui/scale.rs"]
mod scale;
#[path = "tui/screen.rs"]
mod screen;
#[path = "tui/tmux.rs"]
mod tmux;
#[path = "tui/warnings.rs"]
mod warnings;
#[path = "tui/watch.rs"]
mod watch;
#[path = "tui/watch_cli.rs"]
mod watch_cli;
