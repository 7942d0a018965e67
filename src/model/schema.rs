//! The block schema: every block kind of the language and every property it
//! takes — name, type, unit, range, default and a one-line doc — in one
//! table, [`BLOCKS`].
//!
//! The table is the one source of these facts: lowering reads and checks
//! properties through it (`properties.rs`), `--set` looks names up and
//! checks values against it (`overrides.rs`), the unit checks read its
//! units, and the property tables of `docs/language.md` are rendered from
//! it ([`markdown`]; a test keeps the doc equal to it). Adding a block is one
//! entry here plus a builder in `lower/`.

use super::diagnostics::quoted_words;
use super::{Law, SolverSettings};

/// What a property's value is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueType {
    Number,
    Pair,
    /// `[(x, y), …]`.
    Points,
    /// `true` or `false`.
    Bool,
    /// One of these words, written in double quotes: `turn = "gradient"`.
    Choice(&'static [&'static str]),
}

impl ValueType {
    /// How messages name the type ("a number").
    pub fn name(self) -> &'static str {
        match self {
            ValueType::Number => "a number",
            ValueType::Pair => "a pair",
            ValueType::Points => "a list of points",
            ValueType::Bool => "true or false",
            ValueType::Choice(_) => "a string",
        }
    }

    /// How the docs write the type: `number`, or the words of a choice.
    fn describe(self) -> String {
        match self {
            ValueType::Choice(words) => quoted_words(words),
            ValueType::Bool => "`true` or `false`".to_owned(),
            other => other.name().trim_start_matches("a ").to_owned(),
        }
    }
}

/// The physical quantity of a property; it decides which unit suffixes the
/// value may carry (`deg` only on angles).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    Length,
    Angle,
    Time,
    /// Length per time.
    Speed,
    /// A pure number (a relative tolerance).
    None,
}

impl Unit {
    /// How messages and the docs name the unit.
    pub fn name(self) -> &'static str {
        match self {
            Unit::Length => "length",
            Unit::Angle => "angle",
            Unit::Time => "time",
            Unit::Speed => "speed",
            Unit::None => "none",
        }
    }
}

/// What a numeric property (each component of a pair) must satisfy.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Range {
    Any,
    Positive,
    NonNegative,
    /// A semi-axis or radius of an obstacle: at least [`MIN_OBSTACLE_SIZE`].
    ObstacleSize,
}

/// The smallest semi-axis an obstacle may have. The control law evaluates
/// `1/a²`, which overflows to infinity below about 1.5e-154 and turns the
/// run into NaN; this bound keeps well clear of that.
pub const MIN_OBSTACLE_SIZE: f64 = 1e-150;

impl Range {
    pub fn admits(self, x: f64) -> bool {
        match self {
            Range::Any => true,
            Range::Positive => x > 0.0,
            Range::NonNegative => x >= 0.0,
            Range::ObstacleSize => x >= MIN_OBSTACLE_SIZE,
        }
    }

    /// What a rejected value `x` should have been.
    pub fn requirement(self, x: f64) -> &'static str {
        match self {
            Range::Any => "finite",
            Range::Positive => "> 0",
            Range::ObstacleSize if x <= 0.0 => "> 0",
            Range::ObstacleSize => {
                "≥ 1e-150 (navsim computes 1/a², which overflows below 1.5e-154)"
            }
            Range::NonNegative => "≥ 0",
        }
    }

    /// How the docs write the range.
    fn describe(self) -> &'static str {
        match self {
            Range::Any => "any",
            Range::Positive => "> 0",
            Range::NonNegative => "≥ 0",
            Range::ObstacleSize => "≥ 1e-150",
        }
    }
}

/// What an unwritten property is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DefaultValue {
    /// It must be written; `example` is the value the help suggests.
    Required {
        example: &'static str,
    },
    Value(f64),
    /// The default word of a choice.
    Word(&'static str),
    /// The default of a `true`/`false` property.
    Flag(bool),
    /// Absent is meaningful; `meaning` says what it means ("no limit").
    Absent {
        meaning: &'static str,
    },
}

/// One property of a block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Property {
    pub name: &'static str,
    pub value_type: ValueType,
    pub unit: Unit,
    pub range: Range,
    pub default: DefaultValue,
    /// One line, for the docs and for hover.
    pub doc: &'static str,
}

/// What may follow a block's kind word.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Argument {
    /// Nothing: `target { … }`.
    None,
    /// This variant's word, required: `robot point_mass { … }`.
    Variant(&'static str),
    /// An optional label in quotes: `ellipse "big" { … }`.
    Label,
}

/// One block kind (or one variant of it) and its properties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Block {
    /// The word that opens the block: `robot`, `ellipse`; `scenario` for
    /// the scenario's own properties.
    pub kind: &'static str,
    pub argument: Argument,
    /// Whether `--set KIND.PROPERTY` reaches this block's properties
    /// (`--set PROPERTY` for the scenario's).
    pub overridable: bool,
    /// A paragraph for the docs.
    pub doc: &'static str,
    pub properties: &'static [Property],
}

impl Block {
    /// The property `name`, if the block has it.
    pub fn property(&self, name: &str) -> Option<&'static Property> {
        self.properties.iter().find(|p| p.name == name)
    }

    /// The property names, in table order.
    pub fn property_names(&self) -> Vec<&'static str> {
        self.properties.iter().map(|p| p.name).collect()
    }

    /// The variant word, for blocks that take one.
    pub fn variant(&self) -> Option<&'static str> {
        match self.argument {
            Argument::Variant(word) => Some(word),
            Argument::None | Argument::Label => None,
        }
    }

    /// How messages and the docs name the block: `` `robot point_mass` ``.
    pub fn title(&self) -> String {
        match self.variant() {
            Some(variant) => format!("`{} {variant}`", self.kind),
            None => format!("`{}`", self.kind),
        }
    }

    /// The name `--set` gives `property` of this block: `solver.dt`, or
    /// just `d_max` for the scenario's own.
    pub fn override_path(&self, property: &str) -> String {
        if self.kind == SCENARIO {
            property.to_owned()
        } else {
            format!("{}.{property}", self.kind)
        }
    }
}

/// The kind word of the scenario's own properties.
pub const SCENARIO: &str = "scenario";

/// One row of the table: name, type, unit, range, default, doc.
const fn property(
    name: &'static str,
    value_type: ValueType,
    unit: Unit,
    range: Range,
    default: DefaultValue,
    doc: &'static str,
) -> Property {
    Property {
        name,
        value_type,
        unit,
        range,
        default,
        doc,
    }
}

use DefaultValue::{Absent, Flag, Required, Value, Word};
use Range::{Any, NonNegative, ObstacleSize, Positive};
use Unit::{Angle, Length, Speed, Time};
use ValueType::{Bool, Choice, Number, Pair, Points};

// The table is kept one property a line, so that it reads as a table.
#[rustfmt::skip]
const SPEED: Property = property("speed", Number, Speed, Positive, Value(1.0), "the initial speed `|v0|`");
#[rustfmt::skip]
const T_MAX: Property = property("t_max", Number, Time, Positive, Value(SolverSettings::DEFAULT_T_MAX), "the simulated time limit");
#[rustfmt::skip]
const TOLERANCE: Property = property("tolerance", Number, Length, Positive, Value(SolverSettings::DEFAULT_TOLERANCE), "the distance from the target centre that counts as converged");
#[rustfmt::skip]
const OBSTACLE_CENTER: Property = property("center", Pair, Length, Any, Required { example: "(0, 0)" }, "the obstacle's centre; may depend on the simulation time `t`");
/// The words of the paper law's `turn`, as [`super::Turn::name`] spells them.
pub const TURNS: &[&str] = &["centre", "gradient"];
#[rustfmt::skip]
const WALL_WIDTH: Property = property("width", Number, Length, ObstacleSize, Required { example: "0.2" }, "the distance `w` from the curve to the wall's surface (half its thickness)");
#[rustfmt::skip]
const OBSTACLE_D_MAX: Property = property("d_max", Number, Length, Positive, Absent { meaning: "the scenario's" }, "this obstacle's own sensing margin");

/// Every block of the language, in the order the docs present them.
#[rustfmt::skip]
pub const BLOCKS: &[Block] = &[
    Block {
        kind: SCENARIO,
        argument: Argument::Label,
        overridable: true,
        doc: "The scenario's own property. A scenario also holds exactly one `robot` and one \
              `target`, any number of obstacles, and optionally a `workspace`, a `solver` and \
              a `law`.",
        properties: &[
            property("d_max", Number, Length, Positive, Required { example: "1" }, "the sensing margin of Definition 3, the paper's control parameter"),
        ],
    },
    Block {
        kind: "robot",
        argument: Argument::Variant("point_mass"),
        overridable: true,
        doc: "A disk-shaped point mass. Obstacles are inflated by `radius`: semi-axes \
              `a + r_p`, `b + r_p`.",
        properties: &[
            property("start", Pair, Length, Any, Required { example: "(0, 0)" }, "the start position"),
            SPEED,
            property("radius", Number, Length, NonNegative, Value(0.0), "the protective radius `r_p`"),
        ],
    },
    Block {
        kind: "robot",
        argument: Argument::Variant("rp_arm"),
        overridable: true,
        doc: "The planar RP manipulator of Section VIII, anchored at the origin.",
        properties: &[
            property("link", Number, Length, Positive, Required { example: "5" }, "the length `ℓ` of the revolute first link"),
            property("start", Pair, Length, Any, Required { example: "(0, 0)" }, "the end-effector's start; must lie outside the link's disk"),
            SPEED,
            property("max_extension", Number, Length, Positive, Absent { meaning: "none" }, "an upper bound on the prismatic extension `r`"),
        ],
    },
    Block {
        kind: "target",
        argument: Argument::None,
        overridable: true,
        doc: "The target disk.",
        properties: &[
            property("center", Pair, Length, Any, Required { example: "(0, 0)" }, "the equilibrium point `e`"),
            property("radius", Number, Length, Positive, Value(0.1), "the target disk's radius"),
        ],
    },
    Block {
        kind: "ellipse",
        argument: Argument::Label,
        overridable: false,
        doc: "A fixed elliptic obstacle. (The control law evaluates `1/a²`, which overflows \
              below about 1.5e-154; a smaller obstacle would turn the run into NaN, so it is \
              refused up front.)",
        properties: &[
            OBSTACLE_CENTER,
            property("axes", Pair, Length, ObstacleSize, Required { example: "(2, 1)" }, "the semi-axes `(a, b)`"),
            property("angle", Number, Angle, Any, Value(0.0), "the rotation of the `a` axis from the x axis (0 is the paper's case); may depend on the simulation time `t`"),
            OBSTACLE_D_MAX,
        ],
    },
    Block {
        kind: "circle",
        argument: Argument::Label,
        overridable: false,
        doc: "A fixed circular obstacle.",
        properties: &[
            OBSTACLE_CENTER,
            property("radius", Number, Length, ObstacleSize, Required { example: "1" }, "the circle's radius"),
            OBSTACLE_D_MAX,
        ],
    },
    Block {
        kind: "segment",
        argument: Argument::Label,
        overridable: false,
        doc: "A straight wall: the points within `width` of the segment from `from` to `to` \
              (a capsule). The law avoids its nearest point (see *Walls* below).",
        properties: &[
            property("from", Pair, Length, Any, Required { example: "(0, 0)" }, "one end of the segment; may depend on the simulation time `t`"),
            property("to", Pair, Length, Any, Required { example: "(4, 0)" }, "the other end; may depend on the simulation time `t`"),
            WALL_WIDTH,
            OBSTACLE_D_MAX,
        ],
    },
    Block {
        kind: "polyline",
        argument: Argument::Label,
        overridable: false,
        doc: "A chain of straight walls through two or more points, one obstacle: the law \
              avoids the nearest point of the whole chain (the earlier segment on a tie).",
        properties: &[
            property("points", Points, Length, Any, Required { example: "[(0, 0), (4, 0), (4, 3)]" }, "the vertices, in order"),
            WALL_WIDTH,
            property("closed", Bool, Unit::None, Any, Flag(false), "whether a last segment joins the last point to the first"),
            OBSTACLE_D_MAX,
        ],
    },
    Block {
        kind: "arc",
        argument: Argument::Label,
        overridable: false,
        doc: "A curved wall: the points within `width` of the arc of the circle about \
              `center`, counter-clockwise from angle `from` to angle `to` (so `from = -60deg \
              to = 60deg` crosses angle 0).",
        properties: &[
            property("center", Pair, Length, Any, Required { example: "(0, 0)" }, "the centre of the arc's circle; may depend on the simulation time `t`"),
            property("radius", Number, Length, ObstacleSize, Required { example: "3" }, "the radius of the arc's circle"),
            property("from", Number, Angle, Any, Required { example: "0deg" }, "where the arc starts; may depend on the simulation time `t`"),
            property("to", Number, Angle, Any, Required { example: "90deg" }, "where it ends, counter-clockwise from `from`; may depend on the simulation time `t`"),
            WALL_WIDTH,
            OBSTACLE_D_MAX,
        ],
    },
    Block {
        kind: "workspace",
        argument: Argument::None,
        overridable: true,
        doc: "The rectangle the robot should stay in, with `min` below `max` on both axes. \
              Without it the workspace is the bounding box of the start, the target disk, \
              every obstacle's sensing zone (and, for the arm, the disk of its link), grown \
              on every side by a tenth of its larger side and by at least 1.",
        properties: &[
            property("min", Pair, Length, Any, Required { example: "(0, 0)" }, "the lower-left corner"),
            property("max", Pair, Length, Any, Required { example: "(10, 10)" }, "the upper-right corner"),
        ],
    },
    Block {
        kind: "solver",
        argument: Argument::Variant("rk4"),
        overridable: true,
        doc: "The classical fixed-step fourth-order Runge–Kutta scheme the paper uses; the \
              default: a scenario without a `solver` block runs `rk4` with these defaults.",
        properties: &[
            property("dt", Number, Time, Positive, Value(SolverSettings::DEFAULT_DT), "the fixed step"),
            T_MAX,
            TOLERANCE,
        ],
    },
    Block {
        kind: "solver",
        argument: Argument::Variant("dopri5"),
        overridable: true,
        doc: "Dormand–Prince 5(4) with error control.",
        properties: &[
            property("rtol", Number, Unit::None, Positive, Value(SolverSettings::DEFAULT_RTOL), "the relative tolerance of a step"),
            property("atol", Number, Length, Positive, Value(SolverSettings::DEFAULT_ATOL), "the absolute tolerance of a step"),
            T_MAX,
            TOLERANCE,
        ],
    },
    Block {
        kind: "law",
        argument: Argument::Variant("paper"),
        overridable: true,
        doc: "The paper's law, eq. (2)–(5); the default: a scenario without a `law` block runs \
              `law paper {}`. The only law an `rp_arm` robot runs.",
        properties: &[
            property("turn", Choice(TURNS), Unit::None, Any, Word("centre"), "how `β_l` picks the side to turn to: `\"centre\"` from `(x − o_l) × (e − x)` (the paper), `\"gradient\"` from `∇R_l × (e − x)`"),
        ],
    },
    Block {
        kind: "law",
        argument: Argument::Variant("apf"),
        overridable: true,
        doc: "Khatib's artificial potential field (1986): the nominal velocity plus a repulsion \
              from every obstacle nearer than `rho0`.",
        properties: &[
            property("eta", Number, Unit::None, Positive, Value(Law::DEFAULT_ETA), "the repulsive gain `η`"),
            property("rho0", Number, Length, Positive, Absent { meaning: "each obstacle's `d_max`" }, "the influence distance `ρ0` from an obstacle's boundary"),
        ],
    },
    Block {
        kind: "law",
        argument: Argument::Variant("cbf"),
        overridable: true,
        doc: "A control-barrier-function safety filter (Ames et al. 2017): the velocity nearest \
              the nominal one that keeps every `R_l` from falling faster than `γ R_l`.",
        properties: &[
            property("gamma", Number, Unit::None, Positive, Value(Law::DEFAULT_GAMMA), "the class-K gain `γ`, per unit of time"),
        ],
    },
    Block {
        kind: "law",
        argument: Argument::Variant("navigation"),
        overridable: true,
        doc: "The Rimon–Koditschek navigation function (1992) followed downhill at the paper's \
              speed profile.",
        properties: &[
            property("kappa", Number, Unit::None, Positive, Value(Law::DEFAULT_KAPPA), "the exponent `κ`; larger values make the function a navigation function on more fields"),
        ],
    },
];

/// Every block, in table order (the public way in for tools).
pub fn blocks() -> impl Iterator<Item = &'static Block> {
    BLOCKS.iter()
}

/// The block `kind` (with `variant`, for kinds that take one).
pub fn block(kind: &str, variant: Option<&str>) -> Option<&'static Block> {
    BLOCKS
        .iter()
        .find(|b| b.kind == kind && b.variant() == variant)
}

/// The property `name` of block `kind` (with `variant`).
pub fn property_of(kind: &str, variant: Option<&str>, name: &str) -> Option<&'static Property> {
    block(kind, variant)?.property(name)
}

/// The variant words of `kind` (`point_mass`, `rp_arm` for `robot`).
pub fn variants(kind: &str) -> Vec<&'static str> {
    BLOCKS
        .iter()
        .filter(|b| b.kind == kind)
        .filter_map(Block::variant)
        .collect()
}

/// The block kinds a scenario's body may hold, each once.
pub fn scenario_block_kinds() -> Vec<&'static str> {
    let mut kinds: Vec<&'static str> = Vec::new();
    for block in BLOCKS.iter().filter(|b| b.kind != SCENARIO) {
        if !kinds.contains(&block.kind) {
            kinds.push(block.kind);
        }
    }
    kinds
}

/// Every block and property `--set` reaches by `path` (`solver.t_max` is
/// in both solver variants), in table order.
pub fn overridden(path: &str) -> Vec<(&'static Block, &'static Property)> {
    BLOCKS
        .iter()
        .filter(|b| b.overridable)
        .flat_map(|b| b.properties.iter().map(move |p| (b, p)))
        .filter(|(b, p)| b.override_path(p.name) == path)
        .collect()
}

/// Every `--set` path of a property, each once, in table order.
pub fn override_paths() -> Vec<String> {
    let mut paths: Vec<String> = Vec::new();
    for block in BLOCKS.iter().filter(|b| b.overridable) {
        for property in block.properties {
            let path = block.override_path(property.name);
            if !paths.contains(&path) {
                paths.push(path);
            }
        }
    }
    paths
}

/// The marker lines around the generated part of `docs/language.md`.
pub const DOC_BEGIN: &str =
    "<!-- BEGIN schema tables: generated by `navsim::model::schema::markdown`; regenerate with \
     `NAVSIM_REGENERATE_DOCS=1 cargo test --test language schema` -->";
pub const DOC_END: &str = "<!-- END schema tables -->";

/// The property tables of `docs/language.md`: one section per block.
pub fn markdown() -> String {
    BLOCKS.iter().map(block_markdown).collect()
}

/// One block's section of [`markdown`]: its heading, doc and property
/// table (also the language server's hover on a block).
pub fn block_markdown(block: &Block) -> String {
    let heading = match block.kind {
        SCENARIO => "`scenario`".to_owned(),
        _ => block.title(),
    };
    let mut out = format!("### {heading}\n\n{}\n\n{PROPERTY_TABLE_HEAD}", block.doc);
    for p in block.properties {
        out += &property_row(p);
    }
    out.push('\n');
    out
}

/// The head of a property table.
pub const PROPERTY_TABLE_HEAD: &str =
    "| property | type | unit | range | default | meaning |\n| --- | --- | --- | --- | --- | --- |\n";

/// One row of a property table, with its line break.
pub fn property_row(p: &Property) -> String {
    format!(
        "| `{}` | {} | {} | {} | {} | {} |\n",
        p.name,
        p.value_type.describe(),
        p.unit.name(),
        p.range.describe(),
        describe_default(p.default),
        p.doc.replace('|', "\\|"),
    )
}

fn describe_default(default: DefaultValue) -> String {
    match default {
        Required { .. } => "required".to_owned(),
        Value(x) => format!("{x}"),
        Word(word) => format!("`\"{word}\"`"),
        Flag(flag) => format!("`{flag}`"),
        Absent { meaning } => meaning.to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_block_variant_and_property_is_listed_once() {
        for (i, a) in BLOCKS.iter().enumerate() {
            assert!(
                BLOCKS[i + 1..]
                    .iter()
                    .all(|b| (b.kind, b.variant()) != (a.kind, a.variant())),
                "{} twice",
                a.title()
            );
            let names = a.property_names();
            for (j, name) in names.iter().enumerate() {
                assert!(
                    !names[j + 1..].contains(name),
                    "{name} twice in {}",
                    a.title()
                );
            }
        }
    }

    #[test]
    fn defaults_are_in_range_and_agree_with_the_solver_settings() {
        for block in BLOCKS {
            for p in block.properties {
                match (p.default, p.value_type) {
                    (Value(x), _) => assert!(
                        p.range.admits(x) || x == 0.0 && p.range == Range::Any,
                        "{}",
                        p.name
                    ),
                    (Word(word), Choice(words)) => assert!(words.contains(&word), "{}", p.name),
                    (Word(_), _) => {
                        panic!("{}: a word default on a property that takes none", p.name)
                    }
                    _ => {}
                }
            }
        }
        let SolverSettings::Rk4 {
            dt,
            t_max,
            tolerance,
        } = SolverSettings::default()
        else {
            panic!("rk4 is the default solver");
        };
        let rk4 = block("solver", Some("rk4")).expect("rk4");
        for (name, value) in [("dt", dt), ("t_max", t_max), ("tolerance", tolerance)] {
            assert_eq!(rk4.property(name).map(|p| p.default), Some(Value(value)));
        }
    }

    #[test]
    fn the_turn_words_are_the_names_of_the_turn_rules() {
        use super::super::Turn;
        let names: Vec<&str> = [Turn::Centre, Turn::Gradient].map(Turn::name).to_vec();
        assert_eq!(TURNS, names.as_slice());
        assert_eq!(TURNS[0], Turn::default().name());
    }

    #[test]
    fn paths_of_overrides_reach_every_variant_with_the_property() {
        assert_eq!(overridden("solver.t_max").len(), 2);
        assert_eq!(overridden("d_max").len(), 1);
        assert!(overridden("ellipse.angle").is_empty());
        assert!(override_paths().contains(&"robot.max_extension".to_owned()));
    }
}
