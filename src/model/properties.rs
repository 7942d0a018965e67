//! Reading the properties of one leaf block (`target`, `ellipse`, …):
//! unknown and repeated names, types, finiteness and ranges, each reported
//! at the text it concerns.

use super::diagnostics::{self as diag, Diagnostic};
use super::eval::{self, Scope, Value};
use super::Span;
use crate::syntax::ast::{Block, Item};

/// What a numeric property must satisfy.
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
    fn admits(self, x: f64) -> bool {
        match self {
            Range::Any => true,
            Range::Positive => x > 0.0,
            Range::NonNegative => x >= 0.0,
            Range::ObstacleSize => x >= MIN_OBSTACLE_SIZE,
        }
    }
    /// What a rejected value `x` should have been.
    fn requirement(self, x: f64) -> &'static str {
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
}

/// A property as written: its value (absent when evaluating it failed and
/// was reported), the span of the value and of the whole `name = value`.
#[derive(Debug, Clone)]
pub struct Written {
    pub value: Option<Value>,
    pub value_span: Span,
    pub span: Span,
}

/// The properties of one block, read and checked against the names it knows.
pub struct Properties<'b> {
    block: &'b Block,
    context: String,
    known: &'static [&'static str],
    written: Vec<Option<Written>>,
    /// Known names that an unknown one was reported as a likely typo of:
    /// their absence is not reported a second time.
    suggested: Vec<&'static str>,
}

impl<'b> Properties<'b> {
    /// Reads `block`'s properties; `context` names the block in messages
    /// ("`target`"). Anything that is not a known property is reported.
    pub fn read(
        block: &'b Block,
        context: String,
        known: &'static [&'static str],
        scope: &Scope,
        report: &mut dyn FnMut(Diagnostic),
    ) -> Self {
        let mut written: Vec<Option<Written>> = vec![None; known.len()];
        let mut suggested: Vec<&'static str> = Vec::new();
        for item in &block.body.items {
            let property = match item {
                Item::Property(property) => property,
                Item::Block(inner) => {
                    report(diag::misplaced_block(
                        inner.header_span(),
                        &inner.kind.text,
                        &context,
                    ));
                    continue;
                }
                Item::Let(l) => {
                    report(diag::misplaced_item(l.span, "a `let`", &context));
                    continue;
                }
                Item::For(f) => {
                    report(diag::misplaced_item(f.span, "a `for` loop", &context));
                    continue;
                }
                Item::Sweep(s) => {
                    report(diag::misplaced_item(s.span, "a `sweep`", &context));
                    continue;
                }
            };
            let name = property.name.text.as_str();
            let Some(index) = known.iter().position(|k| *k == name) else {
                suggested.extend(diag::closest(name, known.iter().copied()));
                report(diag::unknown_property(
                    property.name.span,
                    name,
                    &context,
                    known,
                ));
                continue;
            };
            if let Some(first) = &written[index] {
                report(diag::duplicate_property(property.span, first.span, name));
                continue;
            }
            let value = match eval::finite(&property.value, scope) {
                Ok(value) => Some(value),
                Err(d) => {
                    report(d);
                    None
                }
            };
            written[index] = Some(Written {
                value,
                value_span: property.value.span,
                span: property.span,
            });
        }
        Properties {
            block,
            context,
            known,
            written,
            suggested,
        }
    }

    /// How messages name the block ("`target`").
    pub fn context(&self) -> &str {
        &self.context
    }

    fn index(&self, name: &str) -> usize {
        self.known
            .iter()
            .position(|k| *k == name)
            .unwrap_or_else(|| panic!("`{name}` is not a property of {}", self.context))
    }

    /// The property as written, if it was.
    pub fn written(&self, name: &str) -> Option<&Written> {
        self.written[self.index(name)].as_ref()
    }

    /// Replaces (or supplies) a property's value, for `--set` overrides; the
    /// value is checked like a written one, at `span`.
    pub fn override_value(&mut self, name: &str, value: Value, span: Span) {
        let index = self.index(name);
        let prop_span = self.written[index].as_ref().map_or(span, |w| w.span);
        self.written[index] = Some(Written {
            value: Some(value),
            value_span: span,
            span: prop_span,
        });
    }

    /// The span to point at for this property: its value if written, else
    /// the block's header.
    pub fn span_of(&self, name: &str) -> Span {
        self.written(name)
            .map_or_else(|| self.block.header_span(), |w| w.value_span)
    }

    /// `Ok(None)` when absent; `Err(())` when present but wrong (reported).
    pub fn number(
        &self,
        name: &str,
        range: Range,
        report: &mut dyn FnMut(Diagnostic),
    ) -> Result<Option<f64>, ()> {
        let Some(written) = self.written(name) else {
            return Ok(None);
        };
        let context = format!("`{name}`");
        match written.value {
            None => Err(()),
            Some(Value::Number(x)) if range.admits(x) => Ok(Some(x)),
            Some(Value::Number(x)) => {
                report(diag::out_of_range(
                    written.value_span,
                    &context,
                    range.requirement(x),
                    x,
                ));
                Err(())
            }
            Some(other) => {
                report(diag::wrong_type(
                    written.value_span,
                    "a number",
                    other.type_name(),
                    &context,
                ));
                Err(())
            }
        }
    }

    /// Like [`Properties::number`] for a pair, each component in `range`.
    pub fn pair(
        &self,
        name: &str,
        range: Range,
        report: &mut dyn FnMut(Diagnostic),
    ) -> Result<Option<(f64, f64)>, ()> {
        let Some(written) = self.written(name) else {
            return Ok(None);
        };
        let context = format!("`{name}`");
        match written.value {
            None => Err(()),
            Some(Value::Pair(x, y)) => {
                for component in [x, y] {
                    if !range.admits(component) {
                        let what = format!("each component of `{name}`");
                        report(diag::out_of_range(
                            written.value_span,
                            &what,
                            range.requirement(component),
                            component,
                        ));
                        return Err(());
                    }
                }
                Ok(Some((x, y)))
            }
            Some(other) => {
                report(diag::wrong_type(
                    written.value_span,
                    "a pair",
                    other.type_name(),
                    &context,
                ));
                Err(())
            }
        }
    }

    /// A number with a default.
    pub fn number_or(
        &self,
        name: &str,
        range: Range,
        default: f64,
        report: &mut dyn FnMut(Diagnostic),
    ) -> Result<f64, ()> {
        self.number(name, range, report)
            .map(|x| x.unwrap_or(default))
    }

    /// A required number: its absence is reported.
    pub fn required_number(
        &self,
        name: &str,
        range: Range,
        example: &str,
        report: &mut dyn FnMut(Diagnostic),
    ) -> Result<f64, ()> {
        self.number(name, range, report)?
            .ok_or_else(|| self.missing(name, example, report))
    }

    /// A required pair: its absence is reported.
    pub fn required_pair(
        &self,
        name: &str,
        range: Range,
        example: &str,
        report: &mut dyn FnMut(Diagnostic),
    ) -> Result<(f64, f64), ()> {
        self.pair(name, range, report)?
            .ok_or_else(|| self.missing(name, example, report))
    }

    fn missing(&self, name: &str, example: &str, report: &mut dyn FnMut(Diagnostic)) {
        if self.suggested.contains(&name) {
            return;
        }
        report(diag::missing_property(
            self.block.header_span(),
            &self.context,
            name,
            example,
        ));
    }
}
