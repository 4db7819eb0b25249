//! How a case's run ended ([`CaseOutcome`]) and the one number format for people
//! ([`people`]): what a case record, a verdict's early end
//! ([`super::requirement::Verdict::ended`]) and every summary line share. A file of its own
//! (re-exported by [`super::record`]) so that the requirement verdicts can name an outcome
//! without depending on the case record that holds them.

use serde::{Deserialize, Serialize};

use crate::physics::simulate::Outcome;

/// How a case ended.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum CaseOutcome {
    /// Reached the end time.
    #[default]
    Completed,
    /// Rose above the surface limit at `t` [s].
    Surfaced { t: f64 },
    /// Went below the depth limit at `t` [s].
    DepthLimit { t: f64 },
    /// The integration failed at `t` [s].
    Diverged { t: f64, reason: String },
    /// The run used up its work budget or its wall-clock limit at `t` [s] (`reason` says
    /// which).
    BudgetExceeded { t: f64, reason: String },
    /// The case could not be run (preparation or output failure).
    Error { message: String },
}

impl From<Outcome> for CaseOutcome {
    fn from(o: Outcome) -> Self {
        match o {
            Outcome::Completed => CaseOutcome::Completed,
            Outcome::Surfaced { t } => CaseOutcome::Surfaced { t },
            Outcome::DepthLimit { t } => CaseOutcome::DepthLimit { t },
            Outcome::Diverged { t, reason } => CaseOutcome::Diverged { t, reason },
            Outcome::BudgetExceeded { t, reason } => CaseOutcome::BudgetExceeded { t, reason },
        }
    }
}

impl CaseOutcome {
    /// Whether this case counts as errored (exit code 3).
    pub fn is_error(&self) -> bool {
        matches!(
            self,
            CaseOutcome::Error { .. }
                | CaseOutcome::Diverged { .. }
                | CaseOutcome::BudgetExceeded { .. }
        )
    }

    /// `surfaced at 485.7 s`: an early end as the bounds and "not reached" values it made say
    /// it; `None` for a run that completed or could not run.
    pub fn early_end(&self) -> Option<String> {
        let t = self.early_end_s()?;
        let what = match self {
            CaseOutcome::Surfaced { .. } => "surfaced",
            CaseOutcome::DepthLimit { .. } => "depth limit",
            CaseOutcome::Diverged { .. } => "diverged",
            _ => "budget exceeded",
        };
        Some(format!("{what} at {} s", people(t)))
    }

    /// When a run that ended early ended [s]; `None` for a completed run or an error.
    pub fn early_end_s(&self) -> Option<f64> {
        match self {
            CaseOutcome::Surfaced { t }
            | CaseOutcome::DepthLimit { t }
            | CaseOutcome::Diverged { t, .. }
            | CaseOutcome::BudgetExceeded { t, .. } => Some(*t),
            CaseOutcome::Completed | CaseOutcome::Error { .. } => None,
        }
    }

    /// One line for people, e.g. `surfaced at t = 272.9 s` (times to 4 significant digits).
    /// The one outcome text of subsim: summary lines, JUnit and the report all use it.
    pub fn describe(&self) -> String {
        match self {
            CaseOutcome::Completed => "completed".into(),
            CaseOutcome::Surfaced { t } => format!("surfaced at t = {} s", people(*t)),
            CaseOutcome::DepthLimit { t } => format!("depth limit at t = {} s", people(*t)),
            CaseOutcome::Diverged { t, reason } => {
                format!("diverged at t = {} s: {reason}", people(*t))
            }
            CaseOutcome::BudgetExceeded { t, reason } => {
                format!("budget exceeded at t = {} s: {reason}", people(*t))
            }
            CaseOutcome::Error { message } => format!("error: {message}"),
        }
    }
}

/// A number for people: 4 significant digits, trailing zeros dropped, exponent form outside
/// 1e-3 .. 1e7; `-` when not finite. The report formats every number this way.
pub fn people(x: f64) -> String {
    if !x.is_finite() {
        return "-".to_string();
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let a = x.abs();
    if !(1e-3..1e7).contains(&a) {
        return format!("{x:.3e}");
    }
    let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".to_string() } else { s }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_outcome_text() {
        let d = CaseOutcome::Diverged {
            t: 12.345_6,
            reason: "non-finite state".into(),
        };
        assert_eq!(d.describe(), "diverged at t = 12.35 s: non-finite state");
        assert_eq!(
            CaseOutcome::Surfaced { t: 272.9 }.describe(),
            "surfaced at t = 272.9 s"
        );
        assert_eq!(
            CaseOutcome::DepthLimit { t: 80.0 }.describe(),
            "depth limit at t = 80 s"
        );
        assert_eq!(
            CaseOutcome::Error {
                message: "boom".into()
            }
            .describe(),
            "error: boom"
        );
    }

    #[test]
    fn numbers_for_people() {
        assert_eq!(people(109.048_703), "109");
        assert_eq!(people(95.846_52), "95.85");
        assert_eq!(people(-0.000_01), "-1.000e-5");
        assert_eq!(people(f64::NAN), "-");
        assert_eq!(people(-0.0), "0");
    }
}
