//! Requirement limits: a comparison, a small arithmetic expression in `L` and `V`, and a unit.
//!
//! ```text
//! limit      := cmp sum unit? END                  "<= 5 L", ">= 9 kn", "< 0.5 * L / V s"
//!             | "between" sum "and" sum unit? END  "between 10 and 20 deg"
//!             | sum ".." sum unit? END             "10 .. 20 deg"
//! cmp        := "<=" | "<" | ">=" | ">"            ("≤" and "≥" are read as "<=" and ">=")
//! sum        := product (("+" | "-") product)*
//! product    := unary (("*" | "/") unary)*
//! unary      := ("-" | "+") unary | atom
//! atom       := NUMBER ("L" | "V")?                "5 L" is 5 * L (binds tighter than * and /)
//!             | "L" | "V"
//!             | ("min" | "max") "(" sum ("," sum)+ ")"
//!             | "clamp" "(" sum "," sum "," sum ")"
//!             | "(" sum ")"
//! unit       := "m" | "deg" | "s" | "kn" | "m/s" | "rpm" | "kNm" | "kN m" | "%" | "-"
//! NUMBER     := digits ("." digits)? (("e" | "E") ("+" | "-")? digits)?  or  "." digits ...
//! ```
//!
//! - `L` is the vessel length [m] and `V` the approach speed [m/s], both entering as plain
//!   numbers; there is no dimensional analysis inside the expression. The trailing unit says
//!   what unit the value of the whole expression is in: in `<= clamp(5 + 0.5*L/V, 10, 20) deg`,
//!   `L/V` is a time in s and the result is in deg.
//! - A range's bounds are both inclusive and share the one trailing unit (`10 .. 20 deg`,
//!   `between 10 and 20 deg`); a unit after the lower bound is an error.
//! - `clamp(x, lo, hi)` is `max(lo, min(x, hi))`; `lo > hi` is an error (at parse time when both
//!   are constants, else when evaluated).
//! - Units are case-sensitive (`kn` knots, `kNm` kilonewton metres). `-` says dimensionless.
//!
//! Units are resolved against the metric's unit, which its name's suffix gives
//! ([`Unit::of_metric`]): convertible units are converted once, at parse time (`kn` <-> `m/s`,
//! `%` <-> `-`); incompatible ones are an error. A limit without unit is accepted only on a
//! dimensionless metric, or when the expression is purely in `L` (then it is in m) or purely in
//! `V` (then it is in m/s).
//!
//! Every [`LimitError`] carries the 1-based column, in characters, within the limit string.
//! Parsing and evaluation never panic; nesting deeper than [`MAX_DEPTH`] is an error, and so is
//! a limit of more than [`MAX_TOKENS`] tokens (numbers, names, operators, parentheses): a long
//! operator chain such as `1+1+...+1` builds a tree as deep as it is long, which every later
//! walk of the tree (evaluation, the units check) would follow on the stack.

use std::fmt;

use serde::{Deserialize, Serialize};

mod context;
mod syntax;
mod unit;

pub use context::{Context, LimitError, MAX_DEPTH, MAX_TOKENS, format_number};
pub use syntax::{BinOp, Comparison, Expr, Func};
pub use unit::Unit;

use syntax::{Parser, or};

/// A limit that cannot be evaluated for one case (e.g. `L/V` with V = 0).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "limit `{limit}` cannot be evaluated for L = {} m, V = {} m/s: {reason}",
    format_number(*length_m),
    format_number(*approach_speed_mps)
)]
pub struct EvalError {
    pub limit: String,
    pub length_m: f64,
    pub approach_speed_mps: f64,
    pub reason: String,
}

/// An evaluated limit, in the metric's unit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "op")]
pub enum Bound {
    #[serde(rename = "<=")]
    AtMost { value: f64 },
    #[serde(rename = "<")]
    Below { value: f64 },
    #[serde(rename = ">=")]
    AtLeast { value: f64 },
    #[serde(rename = ">")]
    Above { value: f64 },
    #[serde(rename = "between")]
    Between { low: f64, high: f64 },
}

impl Bound {
    /// Whether `x` satisfies the bound (never for NaN).
    pub fn admits(&self, x: f64) -> bool {
        match *self {
            Bound::AtMost { value } => x <= value,
            Bound::Below { value } => x < value,
            Bound::AtLeast { value } => x >= value,
            Bound::Above { value } => x > value,
            Bound::Between { low, high } => low <= x && x <= high,
        }
    }

    /// By how much `x` satisfies the bound (negative: misses it by that much), in the bound's
    /// unit; for a range, the distance to the nearer end. A strict bound met with equality has
    /// margin 0 and is not admitted.
    pub fn margin(&self, x: f64) -> f64 {
        match *self {
            Bound::AtMost { value } | Bound::Below { value } => value - x,
            Bound::AtLeast { value } | Bound::Above { value } => x - value,
            Bound::Between { low, high } => (x - low).min(high - x),
        }
    }
}

impl fmt::Display for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = format_number;
        match *self {
            Bound::AtMost { value } => write!(f, "<= {}", n(value)),
            Bound::Below { value } => write!(f, "< {}", n(value)),
            Bound::AtLeast { value } => write!(f, ">= {}", n(value)),
            Bound::Above { value } => write!(f, "> {}", n(value)),
            Bound::Between { low, high } => write!(f, "{} .. {}", n(low), n(high)),
        }
    }
}

/// Where a limit's unit came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum UnitOrigin {
    /// Written after the expression.
    Written,
    /// None written; the expression is purely in `L`, so m.
    FromLength,
    /// None written; the expression is purely in `V`, so m/s.
    FromSpeed,
    /// None written, on a dimensionless metric.
    Omitted,
}

/// A parsed limit, resolved against its metric's unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Limit {
    text: String,
    comparison: Comparison,
    limit_unit: Unit,
    origin: UnitOrigin,
    unit: Unit,
    factor: f64,
}

impl Limit {
    /// Parses `text` as a limit on `metric` and resolves its unit against the metric's
    /// ([`Unit::of_metric`]).
    pub fn parse(text: &str, metric: &str) -> Result<Limit, LimitError> {
        let syntax = Parser::new(text)?.limit()?;
        let unit = Unit::of_metric(metric);
        let (l, v) = syntax
            .comparison
            .exprs()
            .into_iter()
            .map(Expr::uses)
            .fold((false, false), or);
        let (limit_unit, origin, column) = match syntax.unit {
            Some((u, column)) => (u, UnitOrigin::Written, column),
            None if l && !v => (Unit::Metre, UnitOrigin::FromLength, syntax.expr_column),
            None if v && !l => (
                Unit::MetrePerSecond,
                UnitOrigin::FromSpeed,
                syntax.expr_column,
            ),
            None if unit == Unit::Dimensionless => {
                (Unit::Dimensionless, UnitOrigin::Omitted, syntax.end_column)
            }
            None => {
                return Err(LimitError {
                    column: syntax.end_column,
                    message: format!(
                        "limit without unit: `{text}` on metric `{metric}`, which is {}; write \
                         the unit at the end, e.g. `{} {unit}`",
                        unit.phrase(),
                        text.trim_end()
                    ),
                });
            }
        };
        let Some(factor) = limit_unit.factor_to(unit) else {
            let has = match origin {
                UnitOrigin::FromLength => "is in m (from `L`)".to_string(),
                UnitOrigin::FromSpeed => "is in m/s (from `V`)".to_string(),
                _ if limit_unit == Unit::Dimensionless => "is dimensionless (`-`)".to_string(),
                _ => format!("has unit {limit_unit}"),
            };
            return Err(LimitError {
                column,
                message: format!(
                    "limit `{text}` {has} but metric `{metric}` is {}",
                    unit.phrase()
                ),
            });
        };
        let limit = Limit {
            text: text.to_string(),
            comparison: syntax.comparison,
            limit_unit,
            origin,
            unit,
            factor,
        };
        if !l && !v {
            let constant = Context {
                length_m: f64::NAN,
                approach_speed_mps: f64::NAN,
            };
            limit.evaluate(&constant).map_err(|e| LimitError {
                column: syntax.expr_column,
                message: format!("{} at column {}", e.reason, syntax.expr_column),
            })?;
        }
        Ok(limit)
    }

    /// The bound for one case, in the metric's unit. Fails when a bound is not a finite number,
    /// when a `clamp` has `lo > hi`, or when a range is empty.
    pub fn evaluate(&self, ctx: &Context) -> Result<Bound, EvalError> {
        let error = |reason: String| EvalError {
            limit: self.text.clone(),
            length_m: ctx.length_m,
            approach_speed_mps: ctx.approach_speed_mps,
            reason,
        };
        let value = |e: &Expr| -> Result<f64, EvalError> {
            let x = e.eval(ctx).map_err(error)? * self.factor;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(error(format!("the bound is {x}, not a finite number")))
            }
        };
        Ok(match &self.comparison {
            Comparison::AtMost(e) => Bound::AtMost { value: value(e)? },
            Comparison::Below(e) => Bound::Below { value: value(e)? },
            Comparison::AtLeast(e) => Bound::AtLeast { value: value(e)? },
            Comparison::Above(e) => Bound::Above { value: value(e)? },
            Comparison::Between(lo, hi) => {
                let (low, high) = (value(lo)?, value(hi)?);
                if low > high {
                    return Err(error(format!(
                        "empty range: lower bound {} is above upper bound {}",
                        format_number(low),
                        format_number(high)
                    )));
                }
                Bound::Between { low, high }
            }
        })
    }

    /// The limit as written.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The comparison and its expressions (values in [`Limit::limit_unit`]).
    pub fn comparison(&self) -> &Comparison {
        &self.comparison
    }

    /// The unit of the evaluated bound: the metric's.
    pub fn unit(&self) -> Unit {
        self.unit
    }

    /// The unit the expression is in: written, or implied by `L`/`V` or a dimensionless metric.
    pub fn limit_unit(&self) -> Unit {
        self.limit_unit
    }

    /// Where [`Limit::limit_unit`] came from.
    pub fn unit_origin(&self) -> UnitOrigin {
        self.origin
    }
}

impl Serialize for Limit {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.text)
    }
}

#[cfg(test)]
mod tests;
