//! The key list, shared by the help overlay, the status bar and the docs.

/// Every key binding and what it does, in the order the help shows them.
pub const KEYS: [(&str, &str); 14] = [
    ("space", "pause / resume (at the end: play again)"),
    ("+ / -", "playback speed up / down"),
    ("← / →", "step back / forward (pauses)"),
    ("Home / End", "jump to the start / the end"),
    ("r", "restart the playback"),
    ("l", "toggle log / linear scale of L(t)"),
    ("Tab / n", "next scenario of the file"),
    ("Shift-Tab / p", "previous scenario"),
    ("?", "this help (any key closes it)"),
    ("w", "the file's compile warnings, if any"),
    ("e", "--watch: show / hide the compile errors"),
    ("↑ / ↓, PgUp / PgDn", "--watch: scroll the compile errors"),
    ("q / Esc", "quit"),
    ("Ctrl-C", "quit"),
];

/// The short reminder in the status bar (`?` and `q` are always added).
pub(super) const KEY_HINTS: [(&str, &str); 7] = [
    ("space", "pause"),
    ("+/-", "speed"),
    ("←/→", "step"),
    ("Home/End", "jump"),
    ("r", "restart"),
    ("l", "log/lin"),
    ("Tab", "scenario"),
];
