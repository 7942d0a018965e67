//! The names a file binds (`let`, `sweep`, `for`) and every use of each,
//! resolved with the compiler's scoping: the file's `let`s in order, seen
//! by every scenario; a scenario's swept names in all of it; a scenario's
//! or loop body's `let`s from where they stand to the end of the body; a
//! loop variable in its body. Inner bindings shadow outer ones.

use crate::model::{Constants, Value};
use crate::syntax::ast::{self, Body, Expr, ExprKind, Item, SweepValues, TopItem};
use crate::syntax::Span;

/// What binds a name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Binder {
    Let,
    Sweep,
    Loop,
}

/// One binding.
#[derive(Debug, Clone)]
pub(crate) struct Binding {
    pub binder: Binder,
    pub name: String,
    /// The name where it is bound.
    pub name_span: Span,
    /// The whole `let`, `sweep` or `for` header.
    pub span: Span,
    /// Its value, when it is one constant (a `let` of constants).
    pub value: Option<Value>,
}

/// Every binding of a file and every use that resolves to one.
#[derive(Debug, Default)]
pub(crate) struct Names {
    pub bindings: Vec<Binding>,
    /// Each use's span and the index of its binding.
    pub uses: Vec<(Span, usize)>,
}

impl Names {
    pub(crate) fn of(file: &ast::File) -> Self {
        let mut walk = Walk::default();
        for item in &file.items {
            if let TopItem::Let(binding) = item {
                walk.bind_let(binding);
            }
        }
        for item in &file.items {
            if let TopItem::Scenario(decl) = item {
                walk.scenario(decl);
            }
        }
        walk.names
    }

    /// The binding named or used at byte `offset`.
    pub(crate) fn binding_at(&self, offset: usize) -> Option<usize> {
        let touches = |span: &Span| span.start <= offset && offset <= span.end;
        let defined = self.bindings.iter().position(|b| touches(&b.name_span));
        defined.or_else(|| {
            self.uses
                .iter()
                .find(|(span, _)| touches(span))
                .map(|&(_, binding)| binding)
        })
    }

    /// The uses of binding `index`, in source order.
    pub(crate) fn uses_of(&self, index: usize) -> impl Iterator<Item = Span> + '_ {
        self.uses
            .iter()
            .filter(move |(_, b)| *b == index)
            .map(|&(span, _)| span)
    }
}

/// The walk: bindings in scope, innermost last, beside their values.
#[derive(Default)]
struct Walk {
    names: Names,
    scope: Vec<usize>,
    constants: Constants,
}

impl Walk {
    fn bind(&mut self, binder: Binder, name: &ast::Ident, span: Span, value: Option<Value>) {
        self.constants.bind(&name.text, value.clone());
        self.scope.push(self.names.bindings.len());
        self.names.bindings.push(Binding {
            binder,
            name: name.text.clone(),
            name_span: name.span,
            span,
            value,
        });
    }

    fn bind_let(&mut self, binding: &ast::Let) {
        self.expr(&binding.value);
        let value = self.constants.value(&binding.value);
        self.bind(Binder::Let, &binding.name, binding.span, value);
    }

    fn scenario(&mut self, decl: &ast::ScenarioDecl) {
        let mark = self.mark();
        for item in &decl.body.items {
            if let Item::Sweep(sweep) = item {
                self.bind(Binder::Sweep, &sweep.name, sweep.span, None);
            }
        }
        self.body(&decl.body);
        self.truncate(mark);
    }

    fn body(&mut self, body: &Body) {
        for item in &body.items {
            match item {
                Item::Let(binding) => self.bind_let(binding),
                Item::Sweep(sweep) => match &sweep.values {
                    SweepValues::List { items, .. } => items.iter().for_each(|e| self.expr(e)),
                    SweepValues::Range { start, end, step } => {
                        [start, end, step].into_iter().for_each(|e| self.expr(e));
                    }
                },
                Item::For(for_loop) => {
                    self.expr(&for_loop.start);
                    self.expr(&for_loop.end);
                    let mark = self.mark();
                    let header = Span::new(for_loop.span.start, for_loop.body.open.start);
                    self.bind(Binder::Loop, &for_loop.variable, header, None);
                    self.body(&for_loop.body);
                    self.truncate(mark);
                }
                Item::Property(property) => self.expr(&property.value),
                Item::Block(block) => {
                    let mark = self.mark();
                    self.body(&block.body);
                    self.truncate(mark);
                }
            }
        }
    }

    fn mark(&self) -> (usize, usize) {
        (self.scope.len(), self.constants.mark())
    }

    fn truncate(&mut self, (scope, constants): (usize, usize)) {
        self.scope.truncate(scope);
        self.constants.truncate(constants);
    }

    /// Resolves every name used in `expr`.
    fn expr(&mut self, expr: &Expr) {
        match &expr.kind {
            ExprKind::Variable(name) => {
                let bindings = &self.names.bindings;
                let found = self
                    .scope
                    .iter()
                    .rev()
                    .find(|&&b| bindings[b].name == *name);
                if let Some(&binding) = found {
                    self.names.uses.push((expr.span, binding));
                }
            }
            ExprKind::Number { .. } | ExprKind::Text(_) => {}
            ExprKind::Call(call) => call.arguments.iter().for_each(|e| self.expr(e)),
            ExprKind::List(items) => items.iter().for_each(|e| self.expr(e)),
            ExprKind::Pair(x, y) => {
                self.expr(x);
                self.expr(y);
            }
            ExprKind::Chain { first, rest } => {
                self.expr(first);
                rest.iter().for_each(|link| self.expr(&link.operand));
            }
            ExprKind::Negate(inner) => self.expr(inner),
            ExprKind::Power { base, exponents } => {
                self.expr(base);
                exponents.iter().for_each(|e| self.expr(&e.operand));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = "let r = 2\nlet d = r * 2\nscenario \"a\" {\n  d_max = d + s\n  sweep s in [1, r]\n  for i in 0..3 { let r = i  circle { center = (i, r) radius = r } }\n  target { radius = r }\n}\n";

    fn names() -> Names {
        Names::of(&crate::syntax::parse(FILE).expect("the file parses"))
    }

    fn uses(names: &Names, name: &str, nth: usize) -> Vec<&'static str> {
        let index = names
            .bindings
            .iter()
            .enumerate()
            .filter(|(_, b)| b.name == name)
            .nth(nth)
            .expect("the binding")
            .0;
        names
            .uses_of(index)
            .map(|span| &FILE[span.start..span.end])
            .collect()
    }

    #[test]
    fn uses_resolve_to_the_innermost_binding_in_scope() {
        let names = names();
        let outer_r = names
            .binding_at(FILE.find("r = 2").expect("r"))
            .expect("a binding");
        let uses_of_outer: Vec<usize> = names.uses_of(outer_r).map(|s| s.start).collect();
        // `r * 2`, the sweep's `r` and the target's `r`, not the loop's.
        assert_eq!(uses_of_outer.len(), 3, "{uses_of_outer:?}");
        assert_eq!(uses(&names, "r", 1), ["r", "r"]);
        assert_eq!(uses(&names, "i", 0), ["i", "i"]);
        assert_eq!(
            uses(&names, "s", 0),
            ["s"],
            "a swept name is seen before its sweep"
        );
    }

    #[test]
    fn constant_lets_carry_their_value() {
        let names = names();
        let value_of = |name: &str| {
            names
                .bindings
                .iter()
                .find(|b| b.name == name)
                .and_then(|b| b.value.clone())
        };
        assert_eq!(value_of("d"), Some(Value::Number(4.0)));
        assert_eq!(value_of("i"), None);
        let inner_r = names
            .bindings
            .iter()
            .filter(|b| b.name == "r")
            .nth(1)
            .expect("the loop's r");
        assert_eq!(inner_r.value, None, "it depends on the loop variable");
    }
}
