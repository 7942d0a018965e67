//! Colours of every element, or none at all when `NO_COLOR` is set.
//!
//! Without colour the layout stays readable because the elements also differ
//! in form: sensing zones are dashed, obstacles solid, the target filled.

use ratatui::style::{Color, Modifier, Style};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Theme {
    pub obstacle: Color,
    pub sensing_zone: Color,
    pub target: Color,
    pub target_centre: Color,
    pub start: Color,
    pub trajectory: Color,
    /// The paths of the further laws overlaid on the first's
    /// (`trajectory`), in order.
    pub law_paths: [Color; 5],
    pub robot: Color,
    pub arm_disk: Color,
    pub revolute_link: Color,
    pub prismatic_link: Color,
    pub workspace_edge: Color,
    pub lyapunov: Color,
    pub epsilon: Color,
    pub success: Color,
    pub problem: Color,
    /// Compile warnings: the status bar's count and the overlay's marks.
    pub warning: Color,
    pub accent: Color,
    pub dim: Color,
    pub colored: bool,
}

impl Theme {
    /// The most laws one workspace tells apart by colour.
    pub const MAX_LAWS: usize = 6;

    /// The path colour of the `index`-th law of a session (0 = the first).
    pub fn law_path(&self, index: usize) -> Color {
        match index.checked_sub(1) {
            None => self.trajectory,
            Some(overlay) => self.law_paths[overlay % self.law_paths.len()],
        }
    }

    /// The colour theme unless the environment asks for none (see <https://no-color.org>).
    pub fn from_env() -> Theme {
        let no_color = std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty());
        if no_color {
            Theme::plain()
        } else {
            Theme::colored()
        }
    }

    pub fn colored() -> Theme {
        Theme {
            obstacle: Color::LightRed,
            sensing_zone: Color::DarkGray,
            target: Color::Green,
            target_centre: Color::LightGreen,
            start: Color::Yellow,
            trajectory: Color::Cyan,
            law_paths: [
                Color::LightMagenta,
                Color::LightYellow,
                Color::LightBlue,
                Color::LightGreen,
                Color::Magenta,
            ],
            robot: Color::White,
            arm_disk: Color::Magenta,
            revolute_link: Color::LightBlue,
            prismatic_link: Color::LightMagenta,
            workspace_edge: Color::DarkGray,
            lyapunov: Color::LightCyan,
            epsilon: Color::LightYellow,
            success: Color::LightGreen,
            problem: Color::LightRed,
            warning: Color::Yellow,
            accent: Color::LightCyan,
            dim: Color::DarkGray,
            colored: true,
        }
    }

    /// Every colour `Reset`: the terminal's own foreground.
    pub fn plain() -> Theme {
        let none = Color::Reset;
        Theme {
            obstacle: none,
            sensing_zone: none,
            target: none,
            target_centre: none,
            start: none,
            trajectory: none,
            law_paths: [none; 5],
            robot: none,
            arm_disk: none,
            revolute_link: none,
            prismatic_link: none,
            workspace_edge: none,
            lyapunov: none,
            epsilon: none,
            success: none,
            problem: none,
            warning: none,
            accent: none,
            dim: none,
            colored: false,
        }
    }

    pub fn fg(&self, color: Color) -> Style {
        Style::default().fg(color)
    }

    /// Panel titles and key names: bold, which survives `NO_COLOR`.
    pub fn strong(&self) -> Style {
        Style::default()
            .fg(self.accent)
            .add_modifier(Modifier::BOLD)
    }

    pub fn dimmed(&self) -> Style {
        if self.colored {
            self.fg(self.dim)
        } else {
            Style::default()
        }
    }
}
