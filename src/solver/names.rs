//! The one map from the engine's obstacle ids to the names people and
//! scripts see: every output (summary, JSON, batch rows, trajectory CSV, the
//! terminal view) names an obstacle through [`ObstacleNames`].

use std::fmt::{self, Display, Formatter};

use serde::Serialize;

use crate::dynamics::ObstacleId;
use crate::model::{Curve, FleetRobot, Obstacle, ObstacleShape, Scenario, Wall};

/// The name of an unlabelled wall: `wall#0` (0-based among walls).
fn wall_name(index: usize) -> String {
    format!("wall#{index}")
}

/// What kind of obstacle an [`ObstacleRef`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ObstacleKind {
    Ellipse,
    Circle,
    /// The RP arm's first link (the artificial obstacle `r ≤ 0`).
    Link,
    /// The RP arm's `max_extension` (the artificial obstacle `r ≥ r_max`).
    MaxExtension,
    /// The navigation function's workspace disk (its obstacle 0).
    WorkspaceDisk,
    Segment,
    Polyline,
    Arc,
    /// Another robot of a fleet.
    Robot,
}

/// An obstacle as every output names it. JSON:
/// `{"kind": "ellipse", "index": 0, "label": "wall", "name": "wall"}`, the
/// same object for the arm's artificial obstacles (`"kind": "link"`, `index`
/// and `label` null).
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize)]
pub struct ObstacleRef {
    pub kind: ObstacleKind,
    /// 0-based, in source order; `None` for the arm's artificial obstacles.
    pub index: Option<usize>,
    /// The label written in the source (`ellipse "wall"`), without quotes.
    pub label: Option<String>,
    /// The label, else `#index`, else `link` / `max_extension`: the
    /// trajectory CSV's `obstacle` column and what messages quote.
    pub name: String,
}

/// In messages: `"wall"` (a label, quoted as the compiler's diagnostics
/// quote it), `#2` (no label), `the arm's link`, `the arm's max_extension`,
/// `the workspace disk`.
impl Display for ObstacleRef {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match (&self.label, self.kind) {
            (Some(label), ObstacleKind::Robot) => write!(f, "robot \"{label}\""),
            (Some(label), _) => write!(f, "\"{label}\""),
            (None, ObstacleKind::Link | ObstacleKind::MaxExtension) => {
                write!(f, "the arm's {}", self.name)
            }
            (None, ObstacleKind::WorkspaceDisk) => f.write_str("the workspace disk"),
            (None, _) => f.write_str(&self.name),
        }
    }
}

/// The names of one scenario's obstacles, read from the scenario when asked:
/// a run names a few obstacles (its events, its closest approach), so
/// nothing is copied per obstacle (100 000 of them would cost a run among
/// them more than a tenth of its time).
#[derive(Debug, Clone, Copy)]
pub struct ObstacleNames<'a> {
    ellipses: &'a [Obstacle],
    walls: &'a [Wall],
    /// A fleet's robots.
    robots: &'a [FleetRobot],
}

impl<'a> ObstacleNames<'a> {
    pub fn new(scenario: &'a Scenario) -> ObstacleNames<'a> {
        ObstacleNames {
            ellipses: &scenario.obstacles,
            walls: &scenario.walls,
            robots: &scenario.fleet,
        }
    }

    /// The reference for `id` (an index beyond the scenario's obstacles,
    /// which the engine never produces, is named `#index` all the same).
    pub fn get(&self, id: ObstacleId) -> ObstacleRef {
        let artificial = |kind, name: &str| ObstacleRef {
            kind,
            index: None,
            label: None,
            name: name.to_owned(),
        };
        match id {
            ObstacleId::Link => artificial(ObstacleKind::Link, "link"),
            ObstacleId::MaxExtension => artificial(ObstacleKind::MaxExtension, "max_extension"),
            ObstacleId::WorkspaceDisk => artificial(ObstacleKind::WorkspaceDisk, "workspace_disk"),
            ObstacleId::Wall(index) => {
                let wall = self.walls.get(index);
                let label = wall.and_then(|wall| wall.label.clone());
                ObstacleRef {
                    kind: wall.map_or(ObstacleKind::Segment, |wall| match wall.curve {
                        Curve::Segment { .. } => ObstacleKind::Segment,
                        Curve::Polyline { .. } => ObstacleKind::Polyline,
                        Curve::Arc { .. } => ObstacleKind::Arc,
                    }),
                    index: Some(index),
                    name: label.clone().unwrap_or_else(|| wall_name(index)),
                    label,
                }
            }
            ObstacleId::Robot(index) => {
                let label = self.robots.get(index).map(|robot| robot.label.clone());
                ObstacleRef {
                    kind: ObstacleKind::Robot,
                    index: Some(index),
                    name: label.clone().unwrap_or_else(|| format!("robot#{index}")),
                    label,
                }
            }
            ObstacleId::Ellipse(index) => {
                let obstacle = self.ellipses.get(index);
                let label = obstacle.and_then(|obstacle| obstacle.label.clone());
                ObstacleRef {
                    kind: match obstacle.map(|obstacle| obstacle.shape) {
                        Some(ObstacleShape::Circle) => ObstacleKind::Circle,
                        Some(ObstacleShape::Ellipse) | None => ObstacleKind::Ellipse,
                    },
                    index: Some(index),
                    name: label.clone().unwrap_or_else(|| format!("#{index}")),
                    label,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A labelled ellipse, a circle, an unlabelled polyline, a labelled arc
    /// and two robots.
    fn scenario() -> Scenario {
        let source = r#"scenario "named" {
            d_max = 0.5
            ellipse "shelf" { center = (5, 5)  axes = (1, 0.5) }
            circle { center = (9, 5)  radius = 0.5 }
            polyline { points = [(0, 9), (4, 9), (4, 12)]  width = 0.1 }
            arc "bend" { center = (12, 12)  radius = 2  from = 0deg  to = 90deg  width = 0.1 }
            robot point_mass "a" { start = (0, 0)  radius = 0.3  target { center = (14, 0) } }
            robot point_mass "b" { start = (14, 2)  radius = 0.3  target { center = (0, 2) } }
          }"#;
        let compiled = crate::model::compile("named.nav", source.as_bytes());
        compiled.expect("compiles").file.scenarios.remove(0)
    }

    fn name(id: ObstacleId) -> ObstacleRef {
        ObstacleNames::new(&scenario()).get(id)
    }

    #[test]
    fn walls_are_named_apart_from_ellipses() {
        let first = name(ObstacleId::Wall(0));
        assert_eq!(
            (first.kind, first.name.as_str()),
            (ObstacleKind::Polyline, "wall#0")
        );
        assert_eq!(first.to_string(), "wall#0");
        let bend = name(ObstacleId::Wall(1));
        assert_eq!(
            (bend.kind, bend.to_string()),
            (ObstacleKind::Arc, "\"bend\"".to_owned())
        );
    }

    #[test]
    fn robots_are_named_as_robots() {
        let robot = name(ObstacleId::Robot(0));
        assert_eq!(
            (robot.kind, robot.name.as_str(), robot.to_string()),
            (ObstacleKind::Robot, "a", "robot \"a\"".to_owned())
        );
    }

    #[test]
    fn labels_are_quoted_in_messages_and_bare_in_names() {
        let shelf = name(ObstacleId::Ellipse(0));
        assert_eq!(
            (shelf.to_string(), shelf.name.as_str()),
            ("\"shelf\"".to_owned(), "shelf")
        );
        let pillar = name(ObstacleId::Ellipse(1));
        assert_eq!(
            (pillar.to_string(), pillar.kind),
            ("#1".to_owned(), ObstacleKind::Circle)
        );
        let link = name(ObstacleId::Link);
        assert_eq!(
            (link.to_string(), link.name.as_str()),
            ("the arm's link".to_owned(), "link")
        );
    }

    #[test]
    fn every_obstacle_serialises_as_the_same_object() {
        for id in [
            ObstacleId::Ellipse(0),
            ObstacleId::Link,
            ObstacleId::MaxExtension,
        ] {
            let value = serde_json::to_value(name(id)).expect("serialises");
            let keys: Vec<&str> = value
                .as_object()
                .expect("an object")
                .keys()
                .map(String::as_str)
                .collect();
            assert_eq!(keys, ["index", "kind", "label", "name"], "{id:?}");
        }
    }
}
