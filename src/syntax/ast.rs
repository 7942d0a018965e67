//! The syntax tree of a `.nav` file.
//!
//! A successful parse guarantees only the *shape* of the file: balanced
//! brackets, well-formed expressions, names in the right places. It does not
//! know which blocks or properties exist, whether a name is bound, whether a
//! value has the right type or range: `crate::model` checks all of that, and
//! reports it against the spans kept here. Every node carries the byte span
//! of its text.
//!
//! Operator chains are stored flat (`first op x op y …`), so the depth of a
//! tree is bounded by the bracket nesting of its text, which the parser has
//! already limited; walking or dropping a tree never overflows the stack.

use super::Span;

/// A whole file, in source order.
#[derive(Debug, Clone, PartialEq)]
pub struct File {
    pub items: Vec<TopItem>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum TopItem {
    Let(Let),
    Scenario(ScenarioDecl),
}

/// An identifier with its span.
#[derive(Debug, Clone, PartialEq)]
pub struct Ident {
    pub text: String,
    pub span: Span,
}

/// A double-quoted label; `span` covers the quotes.
#[derive(Debug, Clone, PartialEq)]
pub struct Label {
    pub text: String,
    pub span: Span,
}

/// `let NAME = VALUE`.
#[derive(Debug, Clone, PartialEq)]
pub struct Let {
    pub name: Ident,
    pub value: Expr,
    pub span: Span,
}

/// `scenario "NAME" { … }`.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioDecl {
    pub name: Label,
    pub body: Body,
    pub span: Span,
}

/// The items between `{` and `}`.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    pub items: Vec<Item>,
    /// The opening `{`.
    pub open: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    Let(Let),
    // Boxed: loops and sweeps are rare and three expressions big; unboxed
    // they made every item (a property, an obstacle) twice its size.
    For(Box<ForLoop>),
    Sweep(Box<Sweep>),
    Property(Property),
    Block(Block),
}

/// `NAME = VALUE`.
#[derive(Debug, Clone, PartialEq)]
pub struct Property {
    pub name: Ident,
    pub value: Expr,
    pub span: Span,
}

/// `KIND ARGUMENT? { … }`, or `KIND WORD "LABEL" { … }`.
#[derive(Debug, Clone, PartialEq)]
pub struct Block {
    pub kind: Ident,
    pub argument: Option<BlockArgument>,
    /// The label after a kind word, `robot point_mass "a"` (the block's
    /// second argument; a label standing alone is `argument`).
    pub label: Option<Label>,
    pub body: Body,
    pub span: Span,
}

impl Block {
    /// The block's header, `KIND ARGUMENT?`, for labels that point at a block
    /// without underlining its whole body.
    pub fn header_span(&self) -> Span {
        let end = match (&self.argument, &self.label) {
            (_, Some(label)) | (Some(BlockArgument::Label(label)), None) => label.span.end,
            (Some(BlockArgument::Word(word)), None) => word.span.end,
            (None, None) => self.kind.span.end,
        };
        Span::new(self.kind.span.start, end)
    }
}

/// What may follow a block's kind: `"big"` or `point_mass` (which a label
/// may follow in turn, [`Block::label`]).
#[derive(Debug, Clone, PartialEq)]
pub enum BlockArgument {
    Label(Label),
    Word(Ident),
}

/// `for VARIABLE in START..END { … }`.
#[derive(Debug, Clone, PartialEq)]
pub struct ForLoop {
    pub variable: Ident,
    pub start: Expr,
    pub end: Expr,
    pub body: Body,
    pub span: Span,
}

/// `sweep NAME in …`.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    pub name: Ident,
    pub values: SweepValues,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum SweepValues {
    /// `[v1, v2, …]`; `span` covers the brackets.
    List { items: Vec<Expr>, span: Span },
    /// `START..END step STEP`, both ends included.
    Range { start: Expr, end: Expr, step: Expr },
}

/// An expression and its span.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AngleUnit {
    Degrees,
    Radians,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinaryOp {
    Add,
    Subtract,
    Multiply,
    Divide,
}

impl BinaryOp {
    pub fn symbol(self) -> &'static str {
        match self {
            BinaryOp::Add => "+",
            BinaryOp::Subtract => "-",
            BinaryOp::Multiply => "*",
            BinaryOp::Divide => "/",
        }
    }
}

/// One `op operand` link of a flat chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Operation {
    pub op: BinaryOp,
    pub op_span: Span,
    pub operand: Expr,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ExprKind {
    /// A literal as written; it may be infinite (`1e400`), which lowering reports.
    Number {
        value: f64,
        unit: Option<AngleUnit>,
    },
    Variable(String),
    /// A double-quoted word (`"gradient"`, the quotes not included): valid
    /// only as the whole value of a property that takes a choice of words,
    /// which the model checks.
    Text(String),
    /// Boxed, so that an expression is half the size: calls are rare.
    Call(Box<Call>),
    Pair(Box<Expr>, Box<Expr>),
    /// `[e1, e2, …]`; the span covers the brackets.
    List(Vec<Expr>),
    /// `first op operand op operand …`, evaluated left to right.
    Chain {
        first: Box<Expr>,
        rest: Vec<Operation>,
    },
    /// An odd number of unary minus signs (an even number cancels out).
    Negate(Box<Expr>),
    /// `base ^ e1 ^ e2 …`, evaluated right to left.
    Power {
        base: Box<Expr>,
        exponents: Vec<Exponent>,
    },
}

/// A block written without its kind word, as `--law` takes it: `apf`,
/// `apf { eta = 2 }`. `body` is `None` when only the variant is written.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantSpec {
    pub variant: Ident,
    pub body: Option<Body>,
    pub span: Span,
}

/// `function(arguments…)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Call {
    pub function: Ident,
    pub arguments: Vec<Expr>,
}

/// One `^ -? operand` of a power; a sign here applies after the rest of the
/// chain is raised: `2 ^ -3 ^ 2` is `2 ^ -(3 ^ 2)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Exponent {
    pub negated: bool,
    pub operand: Expr,
}
