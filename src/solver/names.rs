//! The one map from the engine's obstacle ids to the names people and
//! scripts see: every output (summary, JSON, batch rows, trajectory CSV, the
//! terminal view) names an obstacle through [`ObstacleNames`].

use std::fmt::{self, Display, Formatter};

use serde::Serialize;

use crate::dynamics::ObstacleId;
use crate::model::{Curve, ObstacleShape, Scenario};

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

/// The names of one scenario's obstacles.
#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleNames {
    ellipses: Vec<(ObstacleShape, Option<String>)>,
    walls: Vec<(ObstacleKind, Option<String>)>,
    /// The labels of a fleet's robots.
    robots: Vec<String>,
}

impl ObstacleNames {
    pub fn new(scenario: &Scenario) -> ObstacleNames {
        ObstacleNames {
            ellipses: scenario
                .obstacles
                .iter()
                .map(|obstacle| (obstacle.shape, obstacle.label.clone()))
                .collect(),
            walls: scenario
                .walls
                .iter()
                .map(|wall| {
                    let kind = match wall.curve {
                        Curve::Segment { .. } => ObstacleKind::Segment,
                        Curve::Polyline { .. } => ObstacleKind::Polyline,
                        Curve::Arc { .. } => ObstacleKind::Arc,
                    };
                    (kind, wall.label.clone())
                })
                .collect(),
            robots: scenario.fleet.iter().map(|r| r.label.clone()).collect(),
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
                let (kind, label) = self
                    .walls
                    .get(index)
                    .cloned()
                    .unwrap_or((ObstacleKind::Segment, None));
                ObstacleRef {
                    kind,
                    index: Some(index),
                    name: label.clone().unwrap_or_else(|| wall_name(index)),
                    label,
                }
            }
            ObstacleId::Robot(index) => {
                let label = self.robots.get(index).cloned();
                ObstacleRef {
                    kind: ObstacleKind::Robot,
                    index: Some(index),
                    name: label.clone().unwrap_or_else(|| format!("robot#{index}")),
                    label,
                }
            }
            ObstacleId::Ellipse(index) => {
                let (shape, label) = self
                    .ellipses
                    .get(index)
                    .cloned()
                    .unwrap_or((ObstacleShape::Ellipse, None));
                ObstacleRef {
                    kind: match shape {
                        ObstacleShape::Ellipse => ObstacleKind::Ellipse,
                        ObstacleShape::Circle => ObstacleKind::Circle,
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

    fn names() -> ObstacleNames {
        ObstacleNames {
            ellipses: vec![
                (ObstacleShape::Ellipse, Some("shelf".to_owned())),
                (ObstacleShape::Circle, None),
            ],
            walls: vec![
                (ObstacleKind::Polyline, None),
                (ObstacleKind::Arc, Some("bend".to_owned())),
            ],
            robots: vec!["a".to_owned()],
        }
    }

    #[test]
    fn walls_are_named_apart_from_ellipses() {
        let first = names().get(ObstacleId::Wall(0));
        assert_eq!(
            (first.kind, first.name.as_str()),
            (ObstacleKind::Polyline, "wall#0")
        );
        assert_eq!(first.to_string(), "wall#0");
        let bend = names().get(ObstacleId::Wall(1));
        assert_eq!(
            (bend.kind, bend.to_string()),
            (ObstacleKind::Arc, "\"bend\"".to_owned())
        );
    }

    #[test]
    fn robots_are_named_as_robots() {
        let robot = names().get(ObstacleId::Robot(0));
        assert_eq!(
            (robot.kind, robot.name.as_str(), robot.to_string()),
            (ObstacleKind::Robot, "a", "robot \"a\"".to_owned())
        );
    }

    #[test]
    fn labels_are_quoted_in_messages_and_bare_in_names() {
        let shelf = names().get(ObstacleId::Ellipse(0));
        assert_eq!(
            (shelf.to_string(), shelf.name.as_str()),
            ("\"shelf\"".to_owned(), "shelf")
        );
        let pillar = names().get(ObstacleId::Ellipse(1));
        assert_eq!(
            (pillar.to_string(), pillar.kind),
            ("#1".to_owned(), ObstacleKind::Circle)
        );
        let link = names().get(ObstacleId::Link);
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
            let value = serde_json::to_value(names().get(id)).expect("serialises");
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
