//! Showing diagnostics to people: one rendering for snapshots and pipes,
//! one for terminals, chosen in one place so every subcommand agrees. Both
//! render the budgeted copy of `shown.rs`, never the raw text.

use std::io::IsTerminal;

use miette::{GraphicalReportHandler, GraphicalTheme};

use super::shown::Shown;
use super::Diagnostics;

/// The width diagnostics are wrapped to.
const WIDTH: usize = 100;

/// Fixed-width (100 columns), ASCII, no colour, no hyperlinks: stable for
/// snapshots, and what `check` prints when stderr is not a terminal.
pub fn render_plain(diagnostics: &Diagnostics) -> String {
    render(diagnostics, GraphicalTheme::none(), WIDTH)
}

/// As `check` prints on a terminal, wrapped to `width` columns, without
/// colour: for a panel of the terminal view, which colours lines itself.
pub fn render_unicode(diagnostics: &Diagnostics, width: usize) -> String {
    render(diagnostics, GraphicalTheme::unicode_nocolor(), width)
}

fn render(diagnostics: &Diagnostics, theme: GraphicalTheme, width: usize) -> String {
    let mut out = String::new();
    let handler = GraphicalReportHandler::new_themed(theme)
        .with_width(width)
        .with_links(false);
    let shown = Shown::new(diagnostics);
    if handler.render_report(&mut out, &shown).is_err() {
        out = format!("{shown}\n");
    }
    out
}

/// Prints `diagnostics` to stderr as `navsim check` does: unicode and colour
/// on a terminal (colour off when `NO_COLOR` is set and not empty), the
/// plain rendering otherwise. Prints nothing for an empty set.
pub fn eprint_diagnostics(diagnostics: &Diagnostics) {
    if diagnostics.is_empty() {
        return;
    }
    let stderr = std::io::stderr();
    let text = if stderr.is_terminal() {
        let no_color = std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty());
        let theme = if no_color {
            GraphicalTheme::unicode_nocolor()
        } else {
            GraphicalTheme::unicode()
        };
        render(diagnostics, theme, WIDTH)
    } else {
        render_plain(diagnostics)
    };
    eprint!("{text}");
}
