//! What the parser ([`super::syntax`]) and the limit itself share, in a leaf file: the
//! quantities a limit refers to ([`Context`]), the size bounds of a limit, its error type and the
//! number format of its messages.

use std::fmt;

use serde::{Deserialize, Serialize};

/// Deepest nesting of parentheses, function calls and unary signs that a limit may have.
pub const MAX_DEPTH: usize = 32;

/// Most tokens (numbers, names, operators, parentheses, the comparison and the unit) a limit
/// may have; the tokenizer stops at the first one past it.
pub const MAX_TOKENS: usize = 200;

/// Vessel and run quantities a limit may refer to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Context {
    /// Vessel length `L` [m].
    pub length_m: f64,
    /// Approach speed `V` [m/s].
    pub approach_speed_mps: f64,
}

/// A problem in a limit string; `column` is 1-based, in characters, within the string, so a
/// caller can point at `file:line:(column of the string's first character + column - 1)`.
/// Syntax messages say "at column N" themselves; unit messages quote the limit and name the
/// unit instead (`column` then points at the unit, or where it is missing).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct LimitError {
    pub column: usize,
    pub message: String,
}

impl LimitError {
    /// An error whose message says "... at column N ...": `head` before, `tail` after.
    pub(super) fn at(column: usize, head: impl fmt::Display, tail: impl fmt::Display) -> Self {
        LimitError {
            column,
            message: format!("{head} at column {column}{tail}"),
        }
    }
}

/// A number for people: at most 3 decimals, trailing zeros dropped; exponent form when very
/// large or small.
pub fn format_number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{}", if x == 0.0 { 0.0 } else { x });
    }
    if (1e-3..1e12).contains(&x.abs()) {
        let s = format!("{x:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" {
            "0".to_string()
        } else {
            s.to_string()
        }
    } else {
        format!("{x:.3e}")
    }
}
