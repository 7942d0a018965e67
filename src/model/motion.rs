//! Moving obstacles (issue 14, part 2): the positions and angles that
//! depend on the simulation time `t`, compiled once into small expression
//! trees over `t`.
//!
//! `center = (10 + 3*sin(0.2*t), 12)` compiles to a pair of trees in which
//! every part that does not mention `t` is already a constant (`let`s, loop
//! variables and swept names folded): the run evaluates the trees, it never
//! reads the text again. Each tree has [`TimeExpr::at`], which gives to the
//! last bit what the constant evaluator gives with `t` bound to that number
//! (the same operations in the same order), and [`TimeExpr::bounds`], a
//! rigorous interval evaluation over a time window for the spatial index.
//!
//! Only the properties of [`MOVING_PROPERTIES`] may mention `t`; a `t`
//! anywhere else is the located error `navsim::only_positions_move`
//! (`eval.rs`). The model keeps every obstacle's value at `t = 0` in its
//! usual fields, so that validation and every static consumer read the
//! obstacle as it starts, and the compiled trees beside it in a [`Motion`].
//! A motion serialises as the text of its trees, which the language reads
//! back (`gen`, `explore` and the summary write it so).

use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::diagnostics::{self as diag, Diagnostic};
use super::eval::{self, Function, Scope, Value, TIME};
use super::{Curve, Obstacle, Scenario, Vec2, Wall};
use crate::syntax::ast::{BinaryOp, Expr, ExprKind};

/// The properties that may depend on `t`, by block kind.
const MOVING_PROPERTIES: &[(&str, &[&str])] = &[
    ("ellipse", &["center", "angle"]),
    ("circle", &["center"]),
    ("segment", &["from", "to"]),
    ("arc", &["center", "from", "to"]),
];

/// [`MOVING_PROPERTIES`] in words, for the diagnostic's help.
pub(crate) const MOVING_PROPERTIES_TEXT: &str = "an ellipse's `center` and `angle`, a circle's `center`, a segment's `from` and `to`, and an arc's `center`, `from` and `to`";

/// Whether property `name` of a `kind` block may depend on `t`.
pub fn may_move(kind: &str, name: &str) -> bool {
    MOVING_PROPERTIES
        .iter()
        .any(|(k, names)| *k == kind && names.contains(&name))
}

/// A number that depends on the time: a compiled expression over `t`.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeExpr(Node);

#[derive(Debug, Clone, PartialEq)]
enum Node {
    Constant(f64),
    Time,
    Negate(Box<Node>),
    Binary(BinaryOp, Box<Node>, Box<Node>),
    /// `base ^ exponent`.
    Power(Box<Node>, Box<Node>),
    /// A function of one argument, or of two (`min` and `max` of more are
    /// nested pairwise).
    Call(Function, Box<Node>, Option<Box<Node>>),
}

/// A moving property's value: a number (an angle) or a pair (a position).
#[derive(Debug, Clone, PartialEq)]
pub enum TimeValue {
    Number(TimeExpr),
    Pair(TimeExpr, TimeExpr),
}

impl TimeExpr {
    /// The expression that is `value` at every time.
    pub fn constant(value: f64) -> Self {
        TimeExpr(Node::Constant(value))
    }

    /// The value at time `t`.
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        self.0.at(t)
    }

    /// The value at time `t` (to the bit [`at`](Self::at)'s) and its rate
    /// `d/dt` there, by forward-mode differentiation of the tree: each node
    /// gives its value and derivative, combined by the chain rule. Where the
    /// expression is not differentiable at `t` the rate is the *right*
    /// derivative (the motion's from `t` on, which the step after `t`
    /// follows): `abs` at 0 moves by `|u'|`, `min`/`max` of equal operands
    /// by the lesser/greater rate, `hypot` at the origin by `hypot(u', v')`;
    /// `floor`, `ceil` and `round` have rate 0 (their jumps have none).
    /// Where the motion is unbounded at `t` (`sqrt` at 0, `asin` at ±1, a
    /// pole) the rate is infinite or NaN.
    #[inline]
    pub fn at_with_rate(&self, t: f64) -> (f64, f64) {
        self.0.jet(t)
    }

    /// An interval `[lo, hi]` holding the value at every time of
    /// `[t0, t1]`, rounding included; `(−∞, +∞)` where no finite bound is
    /// known (a pole of `tan`, a division by an interval holding 0, NaN).
    pub fn bounds(&self, t0: f64, t1: f64) -> (f64, f64) {
        let Interval { lo, hi } = self.0.bounds(Interval::new(t0.min(t1), t0.max(t1)));
        (lo, hi)
    }

    /// The expression plus `offset`, folded into its outermost added or
    /// subtracted constant when it has one (`c + f(t)` becomes
    /// `c' + f(t)`, `f(t) − c` becomes `f(t) − c'`), else `f(t) + offset`,
    /// so a shifted motion reads as the one it came from. `round` gives the
    /// new constant from the exact sum (`explore` rounds as `gen` does);
    /// the result's text reads back to the same tree like any other.
    pub fn shifted(&self, offset: f64, round: impl Fn(f64) -> f64) -> TimeExpr {
        let constant = |value: f64| Box::new(Node::Constant(round(value)));
        let value_of = |node: &Node| match node {
            Node::Constant(c) => Some(*c),
            _ => None,
        };
        let appended =
            |node: &Node| Node::Binary(BinaryOp::Add, Box::new(node.clone()), constant(offset));
        TimeExpr(match &self.0 {
            Node::Constant(c) => Node::Constant(round(c + offset)),
            Node::Binary(op @ (BinaryOp::Add | BinaryOp::Subtract), a, b) => {
                match (value_of(a), value_of(b)) {
                    (Some(c), _) => Node::Binary(*op, constant(c + offset), b.clone()),
                    (None, Some(c)) if *op == BinaryOp::Add => {
                        Node::Binary(*op, a.clone(), constant(c + offset))
                    }
                    (None, Some(c)) => Node::Binary(*op, a.clone(), constant(c - offset)),
                    (None, None) => appended(&self.0),
                }
            }
            other => appended(other),
        })
    }

    /// Whether the expression mentions `t` at all.
    pub fn is_constant(&self) -> bool {
        matches!(self.0, Node::Constant(_))
    }

    /// The tree's constants, in the order its text writes them: the
    /// numbers `explore` rounds. Changing one keeps the tree folded (no
    /// node of constants only), so its text still reads back to it.
    pub fn constants_mut(&mut self) -> Vec<&mut f64> {
        let mut constants = Vec::new();
        self.0.constants_mut(&mut constants);
        constants
    }

    /// Simpler trees, each with less motion: the value at `t = 0` held
    /// for ever, then the expression with one `t`-dependent term of its
    /// outer sum dropped, for each such term (`10 + 3·sin(0.2t) + t`
    /// gives `10 + t` and `10 + 3·sin(0.2t)`); folded, without repeats.
    pub fn simpler(&self) -> Vec<TimeExpr> {
        if self.is_constant() {
            return Vec::new();
        }
        let mut simpler = vec![Node::Constant(self.at(0.0))];
        for node in self.0.without_terms() {
            if !simpler.contains(&node) {
                simpler.push(node);
            }
        }
        simpler.into_iter().map(TimeExpr).collect()
    }

    /// `(c, a, ω)` when the expression is the swing `c + a·sin(ω·t)`
    /// that `gen` writes (`a` may be written negated).
    pub fn as_swing(&self) -> Option<(f64, f64, f64)> {
        let Node::Binary(BinaryOp::Add, offset, swing) = &self.0 else {
            return None;
        };
        let (sign, swing) = match &**swing {
            Node::Negate(inner) => (-1.0, &**inner),
            other => (1.0, other),
        };
        let Node::Binary(BinaryOp::Multiply, amplitude, sine) = swing else {
            return None;
        };
        let Node::Call(Function::Sin, argument, None) = &**sine else {
            return None;
        };
        let Node::Binary(BinaryOp::Multiply, omega, time) = &**argument else {
            return None;
        };
        match (&**offset, &**amplitude, &**omega, &**time) {
            (Node::Constant(c), Node::Constant(a), Node::Constant(w), Node::Time) => {
                Some((*c, sign * a, *w))
            }
            _ => None,
        }
    }
}

impl TimeValue {
    /// The number at `t` (NaN for a pair, which a number property never is).
    pub fn number_at(&self, t: f64) -> f64 {
        match self {
            TimeValue::Number(x) => x.at(t),
            TimeValue::Pair(..) => f64::NAN,
        }
    }

    /// The point at `t` (NaN for a number, which a pair property never is).
    pub fn pair_at(&self, t: f64) -> Vec2 {
        match self {
            TimeValue::Pair(x, y) => Vec2::new(x.at(t), y.at(t)),
            TimeValue::Number(_) => Vec2::repeat(f64::NAN),
        }
    }

    /// Its trees: one for a number, `x` and `y` for a pair.
    pub fn exprs_mut(&mut self) -> Vec<&mut TimeExpr> {
        match self {
            TimeValue::Number(x) => vec![x],
            TimeValue::Pair(x, y) => vec![x, y],
        }
    }

    /// Whether no tree mentions `t`: the property does not move.
    pub fn is_constant(&self) -> bool {
        match self {
            TimeValue::Number(x) => x.is_constant(),
            TimeValue::Pair(x, y) => x.is_constant() && y.is_constant(),
        }
    }

    /// The value at `t` as the constant evaluator gives it.
    pub(super) fn value_at(&self, t: f64) -> Value {
        match self {
            TimeValue::Number(x) => Value::Number(x.at(t)),
            TimeValue::Pair(x, y) => Value::Pair(x.at(t), y.at(t)),
        }
    }
}

impl Node {
    fn constants_mut<'a>(&'a mut self, out: &mut Vec<&'a mut f64>) {
        match self {
            Node::Constant(c) => out.push(c),
            Node::Time => {}
            Node::Negate(x) => x.constants_mut(out),
            Node::Binary(_, a, b) | Node::Power(a, b) => {
                a.constants_mut(out);
                b.constants_mut(out);
            }
            Node::Call(_, x, y) => {
                x.constants_mut(out);
                if let Some(y) = y {
                    y.constants_mut(out);
                }
            }
        }
    }

    /// Whether the node is a summand that [`Node::without_terms`] may
    /// drop: one that mentions `t` and is no sum itself (whose own
    /// summands are dropped one by one instead).
    fn is_term(&self) -> bool {
        match self {
            Node::Negate(x) => x.is_term(),
            Node::Binary(BinaryOp::Add | BinaryOp::Subtract, ..) | Node::Constant(_) => false,
            _ => true,
        }
    }

    /// The node with one `t`-dependent summand of its outer sum (through
    /// signs and nested sums) dropped, for each such summand.
    fn without_terms(&self) -> Vec<Node> {
        match self {
            Node::Binary(op @ (BinaryOp::Add | BinaryOp::Subtract), a, b) => {
                let mut out = Vec::new();
                if b.is_term() {
                    out.push((**a).clone());
                }
                if a.is_term() {
                    out.push(match op {
                        BinaryOp::Add => (**b).clone(),
                        _ => negate((**b).clone()),
                    });
                }
                let left = a.without_terms().into_iter();
                out.extend(left.map(|a| operation(*op, a, (**b).clone())));
                let right = b.without_terms().into_iter();
                out.extend(right.map(|b| operation(*op, (**a).clone(), b)));
                out
            }
            Node::Negate(x) => x.without_terms().into_iter().map(negate).collect(),
            _ => Vec::new(),
        }
    }

    fn at(&self, t: f64) -> f64 {
        match self {
            Node::Constant(c) => *c,
            Node::Time => t,
            Node::Negate(x) => -x.at(t),
            Node::Binary(op, a, b) => {
                let (a, b) = (a.at(t), b.at(t));
                match op {
                    BinaryOp::Add => a + b,
                    BinaryOp::Subtract => a - b,
                    BinaryOp::Multiply => a * b,
                    BinaryOp::Divide => a / b,
                }
            }
            Node::Power(base, exponent) => base.at(t).powf(exponent.at(t)),
            Node::Call(function, x, y) => {
                function.apply(x.at(t), y.as_ref().map_or(f64::NAN, |y| y.at(t)))
            }
        }
    }

    /// `(value, d/dt)` at `t`: the value by [`Node::at`]'s operations in
    /// its order, the rate by the chain rule (see [`TimeExpr::at_with_rate`]).
    fn jet(&self, t: f64) -> (f64, f64) {
        match self {
            Node::Constant(c) => (*c, 0.0),
            Node::Time => (t, 1.0),
            Node::Negate(x) => {
                let (x, dx) = x.jet(t);
                (-x, -dx)
            }
            Node::Binary(op, a, b) => {
                let ((a, da), (b, db)) = (a.jet(t), b.jet(t));
                match op {
                    BinaryOp::Add => (a + b, da + db),
                    BinaryOp::Subtract => (a - b, da - db),
                    BinaryOp::Multiply => (a * b, moved(b, da) + moved(a, db)),
                    BinaryOp::Divide => {
                        let quotient = a / b;
                        (quotient, moved(1.0 / b, da - moved(quotient, db)))
                    }
                }
            }
            Node::Power(base, exponent) => {
                let ((b, db), (e, de)) = (base.jet(t), exponent.jet(t));
                let value = b.powf(e);
                // `d(b^e) = e b^(e−1) b' + b^e ln(b) e'`, each term only
                // where its operand moves: a constant exponent takes no
                // logarithm of a negative base. `b^0` is 1 whatever `b`
                // does, even unbounded (`(sqrt(t) + t)^0` at 0).
                let along_base = match e == 0.0 {
                    true => 0.0,
                    false => moved(e * b.powf(e - 1.0), db),
                };
                let rate = along_base + moved(value * b.ln(), de);
                (value, rate)
            }
            Node::Call(function, x, y) => {
                let x = x.jet(t);
                let y = y.as_ref().map_or((f64::NAN, 0.0), |y| y.jet(t));
                let value = function.apply(x.0, y.0);
                (value, call_rate(*function, x, y, value))
            }
        }
    }

    fn bounds(&self, time: Interval) -> Interval {
        match self {
            Node::Constant(c) => Interval::new(*c, *c),
            Node::Time => time,
            Node::Negate(x) => {
                let x = x.bounds(time);
                Interval::new(-x.hi, -x.lo)
            }
            Node::Binary(op, a, b) => a.bounds(time).binary(*op, b.bounds(time)),
            Node::Power(base, exponent) => base.bounds(time).power(exponent.bounds(time)),
            Node::Call(function, x, y) => {
                let y = y.as_ref().map_or(Interval::ENTIRE, |y| y.bounds(time));
                x.bounds(time).call(*function, y)
            }
        }
    }
}

/// `factor · rate`, the chain rule's product, and 0 where the operand does
/// not move (`rate = 0`) whatever the factor: a constant's infinite slope
/// (`sqrt` of a part that is 0 and still) is no motion.
#[inline]
fn moved(factor: f64, rate: f64) -> f64 {
    match rate == 0.0 {
        true => 0.0,
        false => factor * rate,
    }
}

/// The rate of `function(x, y) = value` for operands `(x, x')` and
/// `(y, y')` (`y` NaN for a function of one), the right derivative at a
/// kink (see [`TimeExpr::at_with_rate`]).
fn call_rate(function: Function, (x, dx): (f64, f64), (y, dy): (f64, f64), value: f64) -> f64 {
    use std::cmp::Ordering::{Equal, Greater, Less};
    let on_unit = || 1.0 / (1.0 - x * x).sqrt();
    match function {
        Function::Sqrt => moved(0.5 / value, dx),
        Function::Sin => moved(x.cos(), dx),
        Function::Cos => moved(-x.sin(), dx),
        Function::Tan => moved(1.0 + value * value, dx),
        Function::Asin => moved(on_unit(), dx),
        Function::Acos => moved(-on_unit(), dx),
        Function::Atan => moved(1.0 / (1.0 + x * x), dx),
        // `atan2(x, y)`, the angle of `(y, x)`.
        Function::Atan2 => (moved(y, dx) - moved(x, dy)) / (x * x + y * y),
        Function::Abs if x == 0.0 => dx.abs(),
        Function::Abs => moved(x.signum(), dx),
        Function::Exp => moved(value, dx),
        Function::Ln => moved(1.0 / x, dx),
        Function::Hypot if value == 0.0 => dx.hypot(dy),
        Function::Hypot => (moved(x, dx) + moved(y, dy)) / value,
        Function::Floor | Function::Ceil | Function::Round => 0.0,
        // The operand `f64::min`/`max` returns (the other one where one is
        // NaN), and at a tie the one that leads from `t` on.
        Function::Min | Function::Max => match (x.partial_cmp(&y), function == Function::Min) {
            (Some(Equal), true) => dx.min(dy),
            (Some(Equal), false) => dx.max(dy),
            (Some(Less), true) | (Some(Greater), false) => dx,
            (Some(_), _) => dy,
            (None, _) if x.is_nan() => dy,
            (None, _) => dx,
        },
    }
}

/// A closed interval of reals, `lo ≤ hi`; [`Interval::ENTIRE`] when unknown.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Interval {
    lo: f64,
    hi: f64,
}

impl Interval {
    const ENTIRE: Interval = Interval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    /// `[lo, hi]`, or the entire line when either end is NaN.
    fn new(lo: f64, hi: f64) -> Interval {
        if lo.is_nan() || hi.is_nan() {
            return Interval::ENTIRE;
        }
        Interval { lo, hi }
    }

    /// `[lo, hi]` computed in rounded arithmetic, widened outward by
    /// `ulps` units in the last place: one covers a correctly rounded
    /// operation, two the library's transcendental functions.
    fn rounded(lo: f64, hi: f64, ulps: u32) -> Interval {
        let (mut lo, mut hi) = (lo, hi);
        for _ in 0..ulps {
            (lo, hi) = (lo.next_down(), hi.next_up());
        }
        Interval::new(lo, hi)
    }

    /// The interval of the values of a function increasing on `self`.
    fn increasing(self, f: impl Fn(f64) -> f64, ulps: u32) -> Interval {
        Interval::rounded(f(self.lo), f(self.hi), ulps)
    }

    fn contains(self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// The smallest and largest of `values`, widened by one ulp; NaN (an
    /// `∞ · 0`) makes it the entire line.
    fn hull(values: [f64; 4]) -> Interval {
        if values.iter().any(|v| v.is_nan()) {
            return Interval::ENTIRE;
        }
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Interval::rounded(lo, hi, 1)
    }

    fn binary(self, op: BinaryOp, other: Interval) -> Interval {
        let (a, b) = (self, other);
        match op {
            BinaryOp::Add => Interval::rounded(a.lo + b.lo, a.hi + b.hi, 1),
            BinaryOp::Subtract => Interval::rounded(a.lo - b.hi, a.hi - b.lo, 1),
            BinaryOp::Multiply => {
                Interval::hull([a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi])
            }
            BinaryOp::Divide if b.contains(0.0) => Interval::ENTIRE,
            BinaryOp::Divide => {
                Interval::hull([a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi])
            }
        }
    }

    /// `self ^ exponent`: exact rules for a constant integer exponent and
    /// for a positive base (`exp(y ln x)`, both monotone); the entire line
    /// otherwise.
    fn power(self, exponent: Interval) -> Interval {
        let n = exponent.lo;
        if exponent.lo == exponent.hi && n.fract() == 0.0 && n.abs() <= 64.0 {
            let even = n % 2.0 == 0.0;
            let magnitude = self.call(Function::Abs, Interval::ENTIRE);
            return match (n >= 0.0, even) {
                (true, true) => magnitude.increasing(|x| x.powf(n), 2),
                (true, false) => self.increasing(|x| x.powf(n), 2),
                // A negative power has a pole at 0.
                _ if self.contains(0.0) => Interval::ENTIRE,
                (false, true) => Interval::rounded(magnitude.hi.powf(n), magnitude.lo.powf(n), 2),
                (false, false) => Interval::rounded(self.hi.powf(n), self.lo.powf(n), 2),
            };
        }
        if self.lo > 0.0 {
            let logarithm = self.increasing(f64::ln, 2);
            return logarithm
                .binary(BinaryOp::Multiply, exponent)
                .increasing(f64::exp, 2);
        }
        Interval::ENTIRE
    }

    fn call(self, function: Function, y: Interval) -> Interval {
        let x = self;
        match function {
            Function::Sqrt if x.hi < 0.0 => Interval::ENTIRE,
            Function::Sqrt => Interval::new(x.lo.max(0.0), x.hi).increasing(f64::sqrt, 1),
            Function::Sin => x.sine(0.0),
            Function::Cos => x.sine(std::f64::consts::FRAC_PI_2),
            Function::Tan => x.tangent(),
            Function::Asin | Function::Acos if x.hi < -1.0 || x.lo > 1.0 => Interval::ENTIRE,
            Function::Asin => Interval::new(x.lo.max(-1.0), x.hi.min(1.0)).increasing(f64::asin, 2),
            Function::Acos => {
                let x = Interval::new(x.lo.max(-1.0), x.hi.min(1.0));
                Interval::rounded(x.hi.acos(), x.lo.acos(), 2)
            }
            Function::Atan => x.increasing(f64::atan, 2),
            Function::Atan2 => Interval::rounded(-std::f64::consts::PI, std::f64::consts::PI, 1),
            Function::Abs if x.lo >= 0.0 => x,
            Function::Abs if x.hi <= 0.0 => Interval::new(-x.hi, -x.lo),
            Function::Abs => Interval::new(0.0, x.hi.max(-x.lo)),
            Function::Exp => x.increasing(f64::exp, 2),
            Function::Ln if x.hi <= 0.0 => Interval::ENTIRE,
            Function::Ln => Interval::new(x.lo.max(0.0), x.hi).increasing(f64::ln, 2),
            Function::Hypot => {
                let (a, b) = (
                    x.call(Function::Abs, Interval::ENTIRE),
                    y.call(Function::Abs, Interval::ENTIRE),
                );
                Interval::rounded(a.lo.hypot(b.lo), a.hi.hypot(b.hi), 2)
            }
            Function::Floor => x.increasing(f64::floor, 0),
            Function::Ceil => x.increasing(f64::ceil, 0),
            Function::Round => x.increasing(f64::round, 0),
            // `min` and `max` return the other operand where one is NaN
            // (`max(hypot(t, sqrt(t)), t)` is `t` for `t < 0`), and an
            // interval bounds only its operand's numbers, not where it is
            // NaN: so either operand's values may come out, and the hull of
            // both is the bound that holds.
            Function::Min | Function::Max => Interval::new(x.lo.min(y.lo), x.hi.max(y.hi)),
        }
    }

    /// `sin(x + shift)` over `x ∈ self`: the ends, and ±1 wherever the
    /// interval holds a crest or a trough.
    fn sine(self, shift: f64) -> Interval {
        use std::f64::consts::{FRAC_PI_2, TAU};
        let (lo, hi) = (self.lo + shift, self.hi + shift);
        let narrow = hi - lo < TAU;
        if !narrow {
            return Interval::new(-1.0, 1.0);
        }
        let (a, b) = match shift == 0.0 {
            true => (self.lo.sin(), self.hi.sin()),
            false => (self.lo.cos(), self.hi.cos()),
        };
        let mut out = Interval::rounded(a.min(b), a.max(b), 2);
        // Crests at π/2 + 2kπ, troughs at −π/2 + 2kπ; the shifted ends are
        // widened so that rounding can only add an extremum, never miss one.
        let (lo, hi) = (lo - 1e-9 * (1.0 + lo.abs()), hi + 1e-9 * (1.0 + hi.abs()));
        let holds = |at: f64| ((lo - at) / TAU).ceil() <= ((hi - at) / TAU).floor();
        if holds(FRAC_PI_2) {
            out.hi = 1.0;
        }
        if holds(-FRAC_PI_2) {
            out.lo = -1.0;
        }
        Interval::new(out.lo.max(-1.0), out.hi.min(1.0))
    }

    /// `tan` over `self`: increasing between poles; the entire line when a
    /// pole (π/2 + kπ) may lie inside.
    fn tangent(self) -> Interval {
        use std::f64::consts::{FRAC_PI_2, PI};
        let (lo, hi) = (
            self.lo - 1e-9 * (1.0 + self.lo.abs()),
            self.hi + 1e-9 * (1.0 + self.hi.abs()),
        );
        let pole = ((lo - FRAC_PI_2) / PI).ceil() <= ((hi - FRAC_PI_2) / PI).floor();
        let narrow = self.hi - self.lo < PI;
        if pole || !narrow {
            return Interval::ENTIRE;
        }
        self.increasing(f64::tan, 2)
    }
}

// ------------------------------------------------------------ compiling --

/// Whether `expr` mentions the time `t` (unshadowed in `scope`).
pub(super) fn mentions_time(expr: &Expr, scope: &Scope) -> bool {
    !scope.binds(TIME) && names_time(expr)
}

fn names_time(expr: &Expr) -> bool {
    match &expr.kind {
        ExprKind::Variable(name) => name == TIME,
        ExprKind::Number { .. } | ExprKind::Text(_) => false,
        ExprKind::Pair(x, y) => names_time(x) || names_time(y),
        ExprKind::List(items) => items.iter().any(names_time),
        ExprKind::Negate(inner) => names_time(inner),
        ExprKind::Chain { first, rest } => {
            names_time(first) || rest.iter().any(|link| names_time(&link.operand))
        }
        ExprKind::Power { base, exponents } => {
            names_time(base) || exponents.iter().any(|e| names_time(&e.operand))
        }
        ExprKind::Call(call) => call.arguments.iter().any(names_time),
    }
}

/// Compiles `expr`, which mentions `t`, in `scope`: the type errors are the
/// constant evaluator's, at the same spans.
pub(super) fn compile(expr: &Expr, scope: &Scope) -> Result<TimeValue, Diagnostic> {
    Ok(match part(expr, scope)? {
        Part::Number(x) => TimeValue::Number(TimeExpr(x)),
        Part::Pair(x, y) => TimeValue::Pair(TimeExpr(x), TimeExpr(y)),
    })
}

/// A compiled part of an expression.
enum Part {
    Number(Node),
    Pair(Node, Node),
}

impl Part {
    fn type_name(&self) -> &'static str {
        match self {
            Part::Number(_) => "a number",
            Part::Pair(..) => "a pair",
        }
    }
}

fn part(expr: &Expr, scope: &Scope) -> Result<Part, Diagnostic> {
    if !mentions_time(expr, scope) {
        return constant(expr, scope);
    }
    match &expr.kind {
        ExprKind::Pair(x, y) => Ok(Part::Pair(number(x, scope)?, number(y, scope)?)),
        ExprKind::List(_) => Err(diag::wrong_type(
            expr.span,
            "a number or a pair",
            "a list",
            "a moving value",
        )),
        ExprKind::Negate(inner) => Ok(match part(inner, scope)? {
            Part::Number(x) => Part::Number(negate(x)),
            Part::Pair(x, y) => Part::Pair(negate(x), negate(y)),
        }),
        ExprKind::Chain { first, rest } => {
            let mut acc = part(first, scope)?;
            for link in rest {
                let right = part(&link.operand, scope)?;
                acc = binary(link.op, link.op_span, acc, right)?;
            }
            Ok(acc)
        }
        ExprKind::Power { base, exponents } => {
            // Right to left, a sign applying after the rest is raised, as
            // the constant evaluator does.
            let mut acc: Option<Node> = None;
            for exponent in exponents.iter().rev() {
                let value = number(&exponent.operand, scope)?;
                let raised = match acc {
                    Some(rest) => power(value, rest),
                    None => value,
                };
                acc = Some(if exponent.negated {
                    negate(raised)
                } else {
                    raised
                });
            }
            let base = number(base, scope)?;
            Ok(Part::Number(power(
                base,
                acc.unwrap_or(Node::Constant(1.0)),
            )))
        }
        ExprKind::Call(call) => {
            let name = &call.function.text;
            let function =
                eval::function(name, call.function.span, expr.span, call.arguments.len())?;
            let mut args = call
                .arguments
                .iter()
                .map(|a| number(a, scope))
                .collect::<Result<Vec<Node>, _>>()?
                .into_iter();
            let first = args.next().unwrap_or(Node::Constant(f64::NAN));
            let second = args.next();
            // `min(a, b, c)` is `min(min(a, b), c)`.
            let first_two = applied(function, first, second);
            Ok(Part::Number(args.fold(first_two, |acc, next| {
                applied(function, acc, Some(next))
            })))
        }
        ExprKind::Variable(_) => Ok(Part::Number(Node::Time)),
        ExprKind::Number { .. } | ExprKind::Text(_) => constant(expr, scope),
    }
}

/// A part that does not mention `t`, evaluated now.
fn constant(expr: &Expr, scope: &Scope) -> Result<Part, Diagnostic> {
    let value = eval::evaluate(expr, scope)?;
    if !value.is_finite() {
        return Err(diag::non_finite_in_motion(
            expr.span,
            value.non_finite_component(),
        ));
    }
    match value {
        Value::Number(x) => Ok(Part::Number(Node::Constant(x))),
        Value::Pair(x, y) => Ok(Part::Pair(Node::Constant(x), Node::Constant(y))),
        Value::Choice(_) => Err(diag::misplaced_string(expr.span)),
        other => Err(diag::wrong_type(
            expr.span,
            "a number or a pair",
            other.type_name(),
            "a moving value",
        )),
    }
}

/// A part that must be a number.
fn number(expr: &Expr, scope: &Scope) -> Result<Node, Diagnostic> {
    match part(expr, scope)? {
        Part::Number(x) => Ok(x),
        other => Err(diag::wrong_type(
            expr.span,
            "a number",
            other.type_name(),
            "this operand",
        )),
    }
}

// The constructors fold parts whose operands are constants (a pair's
// constant component inside a moving pair, `(t, 0) / 2`), so that a tree
// holds `t` in every node but its leaves and its text reads back to it.

fn negate(x: Node) -> Node {
    folded(Node::Negate(Box::new(x)))
}

fn power(base: Node, exponent: Node) -> Node {
    folded(Node::Power(Box::new(base), Box::new(exponent)))
}

fn operation(op: BinaryOp, a: Node, b: Node) -> Node {
    folded(Node::Binary(op, Box::new(a), Box::new(b)))
}

fn applied(function: Function, x: Node, y: Option<Node>) -> Node {
    folded(Node::Call(function, Box::new(x), y.map(Box::new)))
}

/// `node` as a constant when its operands are (the same operations, so the
/// same bits).
fn folded(node: Node) -> Node {
    let constant = |n: &Node| matches!(n, Node::Constant(_));
    let operands_constant = match &node {
        Node::Negate(x) => constant(x),
        Node::Binary(_, a, b) | Node::Power(a, b) => constant(a) && constant(b),
        Node::Call(_, x, y) => constant(x) && y.as_deref().is_none_or(constant),
        Node::Constant(_) | Node::Time => false,
    };
    match operands_constant {
        true => Node::Constant(node.at(f64::NAN)),
        false => node,
    }
}

/// The arithmetic of the constant evaluator (`eval::binary`) on parts.
fn binary(
    op: BinaryOp,
    span: crate::syntax::Span,
    left: Part,
    right: Part,
) -> Result<Part, Diagnostic> {
    use BinaryOp::{Add, Divide, Multiply, Subtract};
    Ok(match (op, left, right) {
        (_, Part::Number(a), Part::Number(b)) => Part::Number(operation(op, a, b)),
        (Add | Subtract, Part::Pair(a, b), Part::Pair(c, d)) => {
            Part::Pair(operation(op, a, c), operation(op, b, d))
        }
        (Multiply, Part::Pair(a, b), Part::Number(k))
        | (Multiply, Part::Number(k), Part::Pair(a, b)) => {
            Part::Pair(operation(op, a, k.clone()), operation(op, b, k))
        }
        (Divide, Part::Pair(a, b), Part::Number(k)) => {
            Part::Pair(operation(op, a, k.clone()), operation(op, b, k))
        }
        (_, left, right) => {
            return Err(diag::invalid_operands(
                span,
                op.symbol(),
                left.type_name(),
                right.type_name(),
            ))
        }
    })
}

// ------------------------------------------------------------- the text --

impl fmt::Display for TimeExpr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.write(f, false)
    }
}

impl Node {
    /// Writes the node in the language's syntax; `nested` parts that are
    /// not atoms are parenthesised, so the text reads back to the same tree.
    fn write(&self, f: &mut fmt::Formatter<'_>, nested: bool) -> fmt::Result {
        let atom = match self {
            Node::Constant(c) => *c >= 0.0,
            Node::Time | Node::Call(..) => true,
            _ => false,
        };
        let open = nested && !atom;
        if open {
            f.write_str("(")?;
        }
        match self {
            // `{:?}` writes the shortest text that reads back to the same
            // double (`0.1`, `1e-7`, `3.0`).
            Node::Constant(c) => write!(f, "{c:?}")?,
            Node::Time => f.write_str(TIME)?,
            Node::Negate(x) => {
                f.write_str("-")?;
                x.write(f, true)?;
            }
            Node::Binary(op, a, b) => {
                a.write(f, true)?;
                write!(f, " {} ", op.symbol())?;
                b.write(f, true)?;
            }
            Node::Power(base, exponent) => {
                base.write(f, true)?;
                f.write_str(" ^ ")?;
                exponent.write(f, true)?;
            }
            Node::Call(function, x, y) => {
                write!(f, "{}(", function.name())?;
                x.write(f, false)?;
                if let Some(y) = y {
                    f.write_str(", ")?;
                    y.write(f, false)?;
                }
                f.write_str(")")?;
            }
        }
        if open {
            f.write_str(")")?;
        }
        Ok(())
    }
}

impl fmt::Display for TimeValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TimeValue::Number(x) => write!(f, "{x}"),
            TimeValue::Pair(x, y) => write!(f, "({x}, {y})"),
        }
    }
}

impl TimeValue {
    /// Reads `text`, a value written with `t` and constants only, as
    /// [`fmt::Display`] writes it.
    pub fn parse(text: &str) -> Result<TimeValue, String> {
        let source = format!("let value = {text}");
        let file = crate::syntax::parse(&source).map_err(|e| format!("{e:?}"))?;
        let Some(crate::syntax::ast::TopItem::Let(binding)) = file.items.first() else {
            return Err(format!("not a value: {text}"));
        };
        compile(&binding.value, &Scope::default()).map_err(|d| d.to_string())
    }
}

impl Serialize for TimeValue {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for TimeValue {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        TimeValue::parse(&text).map_err(serde::de::Error::custom)
    }
}

// ------------------------------------------------------------ the model --

/// The moving properties of one obstacle or wall, by name (`center`,
/// `angle`, `from`, `to`); the others keep their value at every time.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Motion {
    properties: BTreeMap<String, TimeValue>,
}

impl Motion {
    /// Makes property `name` follow `value`.
    pub fn insert(&mut self, name: &str, value: TimeValue) {
        self.properties.insert(name.to_owned(), value);
    }

    /// Makes property `name` keep its value: it no longer moves.
    pub fn remove(&mut self, name: &str) {
        self.properties.remove(name);
    }

    /// Whether no property moves.
    pub fn is_empty(&self) -> bool {
        self.properties.is_empty()
    }

    /// The moving values, in name order (that of [`Motion::iter`]).
    pub fn values_mut(&mut self) -> impl Iterator<Item = &mut TimeValue> {
        self.properties.values_mut()
    }

    /// The motion of property `name`, when it moves.
    pub fn get(&self, name: &str) -> Option<&TimeValue> {
        self.properties.get(name)
    }

    /// The moving properties and their values as text, in name order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &TimeValue)> {
        self.properties.iter().map(|(k, v)| (k.as_str(), v))
    }

    /// The point of property `name` at `t`, `fixed` when it does not move.
    pub fn pair_at(&self, name: &str, t: f64, fixed: Vec2) -> Vec2 {
        self.get(name).map_or(fixed, |value| value.pair_at(t))
    }

    /// The number of property `name` at `t`, `fixed` when it does not move.
    pub fn number_at(&self, name: &str, t: f64, fixed: f64) -> f64 {
        self.get(name).map_or(fixed, |value| value.number_at(t))
    }

    /// The trees of the point property `name`, constant ones standing for
    /// `fixed` when it does not move.
    pub fn pair_exprs(&self, name: &str, fixed: Vec2) -> [TimeExpr; 2] {
        match self.get(name) {
            Some(TimeValue::Pair(x, y)) => [x.clone(), y.clone()],
            _ => [TimeExpr::constant(fixed.x), TimeExpr::constant(fixed.y)],
        }
    }

    /// The tree of the number property `name`, a constant one standing for
    /// `fixed` when it does not move.
    pub fn number_expr(&self, name: &str, fixed: f64) -> TimeExpr {
        match self.get(name) {
            Some(TimeValue::Number(x)) => x.clone(),
            _ => TimeExpr::constant(fixed),
        }
    }
}

impl Obstacle {
    /// Whether the obstacle moves.
    pub fn moves(&self) -> bool {
        self.motion.is_some()
    }

    /// The centre and angle at time `t` (those of the model when it does
    /// not move).
    pub fn pose_at(&self, t: f64) -> (Vec2, f64) {
        match &self.motion {
            None => (self.center, self.angle),
            Some(motion) => (
                motion.pair_at("center", t, self.center),
                motion.number_at("angle", t, self.angle),
            ),
        }
    }

    /// The obstacle as it is at time `t`, without its motion.
    pub fn at(&self, t: f64) -> Obstacle {
        let (center, angle) = self.pose_at(t);
        Obstacle {
            center,
            angle,
            motion: None,
            ..self.clone()
        }
    }
}

impl Scenario {
    /// Whether some obstacle or wall moves.
    pub fn has_moving_obstacles(&self) -> bool {
        self.obstacles.iter().any(Obstacle::moves) || self.walls.iter().any(Wall::moves)
    }

    /// The scenario with every moving obstacle where it is at time `t`
    /// (and still): what a static picture of that instant shows.
    pub fn at(&self, t: f64) -> Scenario {
        if !self.has_moving_obstacles() {
            return self.clone();
        }
        Scenario {
            obstacles: self.obstacles.iter().map(|o| o.at(t)).collect(),
            walls: self.walls.iter().map(|w| w.at(t)).collect(),
            ..self.clone()
        }
    }
}

impl Wall {
    /// Whether the wall moves.
    pub fn moves(&self) -> bool {
        self.motion.is_some()
    }

    /// The curve at time `t` (the model's when the wall does not move).
    pub fn curve_at(&self, t: f64) -> Curve {
        let Some(motion) = &self.motion else {
            return self.curve.clone();
        };
        match &self.curve {
            &Curve::Segment { from, to } => Curve::Segment {
                from: motion.pair_at("from", t, from),
                to: motion.pair_at("to", t, to),
            },
            &Curve::Arc {
                center,
                radius,
                from,
                to,
            } => Curve::Arc {
                center: motion.pair_at("center", t, center),
                radius,
                from: motion.number_at("from", t, from),
                to: motion.number_at("to", t, to),
            },
            polyline @ Curve::Polyline { .. } => polyline.clone(),
        }
    }

    /// The wall as it is at time `t`, without its motion.
    pub fn at(&self, t: f64) -> Wall {
        Wall {
            curve: self.curve_at(t),
            motion: None,
            ..self.clone()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    impl TimeValue {
        fn exprs_mut_clone(&self) -> Vec<TimeExpr> {
            self.clone()
                .exprs_mut()
                .into_iter()
                .map(|x| x.clone())
                .collect()
        }
    }

    /// `text` compiled as a moving value, and evaluated by the constant
    /// evaluator with `t` bound to `t`.
    fn both(text: &str, t: f64) -> (TimeValue, Value) {
        let source = format!("let v = {text}");
        let file = crate::syntax::parse(&source).expect("the test expression parses");
        let crate::syntax::ast::TopItem::Let(binding) = &file.items[0] else {
            panic!("a let");
        };
        let compiled = compile(&binding.value, &Scope::default()).expect("it compiles");
        let mut scope = Scope::default();
        scope.bind(TIME, Value::Number(t));
        let value = eval::evaluate(&binding.value, &scope).expect("it evaluates");
        (compiled, value)
    }

    const EXPRESSIONS: &[&str] = &[
        "10 + 3*sin(0.2*t)",
        "(10 + 3*sin(0.2*t), 12)",
        "(1, 2) + 0.5*(cos(t), sin(t)) * 2",
        "-t ^ 2 / 3 - 2 ^ -t",
        "atan2(t, 1 + t^2) + hypot(t, 2) - abs(t - 1)",
        "max(t, 2, -t) + min(1, t) + floor(t) + ceil(t/3) + round(t*1.5)",
        "sqrt(1 + t*t) + exp(-t) + ln(2 + t*t) + tan(0.1*t) + 5deg*t",
        "asin(0.5*sin(t)) + acos(0.5*cos(t)) + atan(t)",
        "(t, 0) / 2 - (0, t)",
    ];

    #[test]
    fn compiled_trees_give_the_evaluators_bits() {
        for text in EXPRESSIONS {
            for t in [0.0, 0.37, 1.0, 2.5, 17.0, -3.25, 1e3] {
                let (compiled, value) = both(text, t);
                let got = compiled.value_at(t);
                let bits = |v: &Value| match v {
                    Value::Number(x) => vec![x.to_bits()],
                    Value::Pair(x, y) => vec![x.to_bits(), y.to_bits()],
                    _ => panic!("a number or a pair"),
                };
                assert_eq!(bits(&got), bits(&value), "{text} at t = {t}");
            }
        }
    }

    /// The trees of a compiled value: one for a number, two for a pair.
    fn trees(value: &TimeValue) -> Vec<&TimeExpr> {
        match value {
            TimeValue::Number(x) => vec![x],
            TimeValue::Pair(x, y) => vec![x, y],
        }
    }

    /// `f'(t)` by the sixth-order central difference of step `h` (error
    /// `h⁶/140 · |f⁽⁷⁾|`, rounding `≈ ε |f| / h`).
    fn sixth_order_rate(f: impl Fn(f64) -> f64, t: f64, h: f64) -> f64 {
        let d = |j: f64| f(t + j * h) - f(t - j * h);
        (45.0 * d(1.0) - 9.0 * d(2.0) + d(3.0)) / (60.0 * h)
    }

    #[test]
    fn the_rate_comes_with_the_values_bits() {
        for text in EXPRESSIONS {
            for t in [0.0, 0.37, 1.0, 2.5, 17.0, -3.25, 1e3] {
                let (compiled, _) = both(text, t);
                for tree in trees(&compiled) {
                    let (value, _) = tree.at_with_rate(t);
                    assert_eq!(value.to_bits(), tree.at(t).to_bits(), "{text} at {t}");
                }
            }
        }
    }

    /// Every operation and function of the language, at times away from
    /// their kinks and jumps, against the sixth-order difference.
    #[test]
    fn the_rate_is_the_derivative_of_every_operation() {
        let expressions = EXPRESSIONS.iter().chain(&[
            "t ^ 2.5 + (1 + t*t) ^ (0.5*t) + 3 ^ t - 1 / (2 + sin(t))",
            "atan2(1 + t*t, t) + hypot(0.5*t, sin(t)) + max(sin(t), cos(t)) - min(t*t, 3)",
        ]);
        for text in expressions {
            for t in [0.37, 1.3, 2.71, -3.3, 17.1] {
                let (compiled, _) = both(text, t);
                for tree in trees(&compiled) {
                    let (value, rate) = tree.at_with_rate(t);
                    if !value.is_finite() {
                        continue;
                    }
                    let expected = sixth_order_rate(|t| tree.at(t), t, 1e-3);
                    assert!(
                        (rate - expected).abs() <= 1e-8 * expected.abs().max(1.0),
                        "{text} at {t}: {rate} vs {expected}"
                    );
                }
            }
        }
    }

    /// At a kink the rate is the right derivative, `lim (f(t + h) − f(t)) / h`:
    /// here every expression is linear on each side, so the forward
    /// difference is that limit to rounding.
    #[test]
    fn at_a_kink_the_rate_is_the_right_derivative() {
        let cases = [
            ("abs(t - 1)", 1.0, 1.0),
            ("abs(1 - t)", 1.0, 1.0),
            ("min(t, 2 - t)", 1.0, -1.0),
            ("max(t, 2 - t)", 1.0, 1.0),
            ("12.5 - 0.15 * min(t, 40)", 40.0, 0.0),
            ("hypot(t - 1, 2*t - 2)", 1.0, 5f64.sqrt()),
            // Both right-continuous at 2, so flat from there on.
            ("floor(t) + round(t + 0.5)", 2.0, 0.0),
        ];
        for (text, t, right) in cases {
            let (compiled, _) = both(text, t);
            let tree = trees(&compiled)[0];
            let (_, rate) = tree.at_with_rate(t);
            assert!((rate - right).abs() < 1e-15, "{text} at {t}: {rate}");
            let h = 1e-6;
            let forward = (tree.at(t + h) - tree.at(t)) / h;
            assert!((forward - right).abs() < 1e-8, "{text}: forward {forward}");
        }
    }

    /// Where the motion is unbounded the rate says so (`MovingField::barrier`
    /// then takes a one-sided difference), and a still part of the tree adds
    /// no motion whatever its slope.
    #[test]
    fn an_unbounded_rate_is_not_finite_and_a_still_part_adds_none() {
        for (text, t) in [("sqrt(t)", 0.0), ("asin(t)", 1.0), ("ln(t)", 0.0)] {
            let (compiled, _) = both(text, t);
            let (_, rate) = trees(&compiled)[0].at_with_rate(t);
            assert!(!rate.is_finite(), "{text} at {t}: {rate}");
        }
        let (compiled, _) = both("t + sqrt(t - t)", 2.0);
        assert_eq!(trees(&compiled)[0].at_with_rate(2.0), (2.0, 1.0));
    }

    #[test]
    fn the_text_reads_back_to_the_same_tree() {
        for text in EXPRESSIONS {
            let (compiled, _) = both(text, 0.0);
            let written = compiled.to_string();
            assert_eq!(
                TimeValue::parse(&written),
                Ok(compiled.clone()),
                "{text} → {written}"
            );
            let json = serde_json::to_string(&compiled).expect("serialises");
            let back: TimeValue = serde_json::from_str(&json).expect("deserialises");
            assert_eq!(back, compiled, "{json}");
        }
    }

    #[test]
    fn a_shift_folds_into_the_outermost_constant_and_reads_back() {
        let number = |text: &str| match TimeValue::parse(text) {
            Ok(TimeValue::Number(x)) => x,
            other => panic!("{text}: {other:?}"),
        };
        let cases = [
            ("10 + 3*sin(0.2*t)", "10.5 + (3.0 * sin(0.2 * t))"),
            ("3*sin(0.2*t) + 10", "(3.0 * sin(0.2 * t)) + 10.5"),
            ("3*sin(0.2*t) - 10", "(3.0 * sin(0.2 * t)) - 9.5"),
            ("10 - 3*t", "10.5 - (3.0 * t)"),
            ("3*sin(t)", "(3.0 * sin(t)) + 0.5"),
            ("t*t + t", "((t * t) + t) + 0.5"),
        ];
        for (text, expected) in cases {
            let original = number(text);
            let shifted = original.shifted(0.5, |x| x);
            assert_eq!(shifted.to_string(), expected, "{text}");
            assert_eq!(number(&shifted.to_string()), shifted, "{text} reads back");
            for t in [0.0, 1.3, 7.0] {
                let moved = shifted.at(t) - original.at(t);
                assert!(
                    (moved - 0.5).abs() < 1e-12,
                    "{text} at {t}: moved by {moved}"
                );
            }
        }
        let rounded = number("1.234 + t").shifted(0.1, |x| (x * 100.0).round() / 100.0);
        assert_eq!(rounded.to_string(), "1.33 + t");
    }

    #[test]
    fn simpler_trees_hold_the_start_or_drop_one_term_and_read_back() {
        let number = |text: &str| match TimeValue::parse(text) {
            Ok(TimeValue::Number(x)) => x,
            other => panic!("{text}: {other:?}"),
        };
        let texts = |text: &str| -> Vec<String> {
            number(text)
                .simpler()
                .iter()
                .map(|x| x.to_string())
                .collect()
        };
        assert_eq!(
            texts("10 + 3*sin(0.2*t) + t"),
            ["10.0", "10.0 + (3.0 * sin(0.2 * t))", "10.0 + t"]
        );
        assert_eq!(
            texts("2 - (t - 3*cos(t))"),
            ["5.0", "2.0 - t", "2.0 - (-(3.0 * cos(t)))"]
        );
        assert_eq!(texts("1 + 2*cos(t)"), ["3.0", "1.0"]);
        assert_eq!(
            texts("1 + -(2*cos(t))"),
            ["-1.0", "1.0"],
            "a negated term drops"
        );
        assert_eq!(texts("sin(t)"), ["0.0"]);
        assert!(number("4").simpler().is_empty());
        for text in ["10 + 3*sin(0.2*t) + t", "2 - (t - 3*cos(t))"] {
            for simpler in number(text).simpler() {
                assert_eq!(
                    number(&simpler.to_string()),
                    simpler,
                    "{simpler} reads back"
                );
            }
        }
    }

    #[test]
    fn constants_are_listed_in_writing_order_and_a_swing_is_recognised() {
        let TimeValue::Number(mut swing) =
            TimeValue::parse("12.5 + 0.75*sin(0.23*t)").expect("parses")
        else {
            panic!("a number");
        };
        let constants: Vec<f64> = swing.constants_mut().into_iter().map(|c| *c).collect();
        assert_eq!(constants, [12.5, 0.75, 0.23]);
        assert_eq!(swing.as_swing(), Some((12.5, 0.75, 0.23)));
        *swing.constants_mut()[2] = 0.2;
        assert_eq!(swing.to_string(), "12.5 + (0.75 * sin(0.2 * t))");
        let negated = TimeValue::parse("3 + -0.5*sin(0.1*t)").expect("parses");
        assert_eq!(
            negated.exprs_mut_clone()[0].as_swing(),
            Some((3.0, -0.5, 0.1))
        );
        let other = TimeValue::parse("3 + 0.5*cos(0.1*t)").expect("parses");
        assert_eq!(other.exprs_mut_clone()[0].as_swing(), None);
    }

    #[test]
    fn lets_and_loop_variables_are_folded_and_a_bound_t_is_a_constant() {
        let source = "let a = 2\nlet v = a * t + a";
        let file = crate::syntax::parse(source).expect("parses");
        let crate::syntax::ast::TopItem::Let(binding) = &file.items[1] else {
            panic!("a let");
        };
        let mut scope = Scope::default();
        scope.bind("a", Value::Number(2.0));
        let compiled = compile(&binding.value, &scope).expect("compiles");
        assert_eq!(compiled.to_string(), "(2.0 * t) + 2.0");
        scope.bind(TIME, Value::Number(1.0));
        assert!(!mentions_time(&binding.value, &scope));
    }

    /// Random expressions over `t` of the language's operations.
    fn expression() -> impl Strategy<Value = String> {
        let leaf = prop_oneof![
            Just("t".to_owned()),
            (-5.0..5.0f64).prop_map(|c| format!("({c})")),
        ];
        leaf.prop_recursive(4, 24, 2, |inner| {
            let unary = [
                "sin", "cos", "tan", "atan", "abs", "exp", "sqrt", "ln", "floor", "asin",
            ];
            prop_oneof![
                (inner.clone(), inner.clone(), 0..4usize)
                    .prop_map(|(a, b, op)| { format!("({a} {} {b})", ["+", "-", "*", "/"][op]) }),
                (inner.clone(), 0..unary.len())
                    .prop_map(move |(a, f)| format!("{}({a})", unary[f])),
                (inner.clone(), inner.clone(), 0..4usize).prop_map(|(a, b, f)| {
                    format!("{}({a}, {b})", ["min", "max", "hypot", "atan2"][f])
                }),
                (inner.clone(), -3..4i32).prop_map(|(a, n)| format!("({a}) ^ {n}")),
                (inner, 0.1..3.0f64).prop_map(|(a, p)| format!("(1 + abs({a})) ^ {p}")),
            ]
        })
    }

    /// A random expression compiled, `None` when a constant part folds to a
    /// non-finite number (which the language refuses).
    fn random_number(text: &str) -> Option<TimeExpr> {
        let source = format!("let v = {text}");
        let file = crate::syntax::parse(&source).expect("the test expression parses");
        let crate::syntax::ast::TopItem::Let(binding) = &file.items[0] else {
            panic!("a let");
        };
        match compile(&binding.value, &Scope::default()) {
            Ok(TimeValue::Number(expr)) => Some(expr),
            Ok(TimeValue::Pair(..)) => panic!("a number"),
            Err(_) => None,
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]
        /// Every value at a time of the window lies in the window's bounds.
        #[test]
        fn bounds_hold_every_value_of_the_window(
            text in expression(),
            t0 in -20.0..20.0f64,
            width in 0.0..3.0f64,
            samples in proptest::collection::vec(0.0..=1.0f64, 1..12),
        ) {
            let expr = random_number(&text);
            prop_assume!(expr.is_some());
            let expr = expr.expect("assumed");
            let (lo, hi) = expr.bounds(t0, t0 + width);
            for s in samples.iter().chain(&[0.0, 1.0]) {
                let t = t0 + width * s;
                let value = expr.at(t);
                if value.is_finite() {
                    prop_assert!(lo <= value && value <= hi, "{text} at t = {t}: {value} outside [{lo}, {hi}]");
                }
            }
        }

        /// Wherever a random expression is smooth about `t` (the sixth-order
        /// differences of steps 2e-3 and 1e-3 agree to 1e-10), the rate is
        /// their derivative to 1e-7 (relative, or absolute below 1).
        #[test]
        fn the_rate_is_the_derivative_of_random_expressions(
            text in expression(),
            t in -20.0..20.0f64,
        ) {
            let expr = random_number(&text);
            prop_assume!(expr.is_some());
            let expr = expr.expect("assumed");
            let (coarse, fine) = (
                sixth_order_rate(|t| expr.at(t), t, 2e-3),
                sixth_order_rate(|t| expr.at(t), t, 1e-3),
            );
            prop_assume!((coarse - fine).abs() <= 1e-10 * fine.abs().max(1.0));
            let (_, rate) = expr.at_with_rate(t);
            prop_assert!(
                (rate - fine).abs() <= 1e-7 * fine.abs().max(1.0),
                "{text} at t = {t}: {rate} vs {fine}"
            );
        }
    }
}
