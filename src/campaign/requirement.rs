//! Requirements: as written in a campaign ([`RequirementSpec`]), validated ([`Requirement`]),
//! and judged on one case's metric value ([`evaluate`] -> [`Verdict`]).
//!
//! ```yaml
//! requirements:
//!   - id: REQ-TURN-01
//!     metric: tactical_diameter_m
//!     limit: "<= 5 L"
//!     source: IMO MSC.137(76) 5.3.1.2
//!   - id: REQ-ZZ-01
//!     metric: first_overshoot_deg
//!     limit: "<= clamp(5 + 0.5*L/V, 10, 20) deg"
//!     severity: advisory
//! ```
//!
//! Quote limits in YAML: a plain scalar starting with `>` is a folded block scalar.
//!
//! A [`Verdict`] is data for `results.json` and the reports; [`Verdict::fails_campaign`] says
//! whether it makes the campaign fail (exit code 1).

use serde::{Deserialize, Serialize};
use serde_saphyr::Spanned;

use super::limit::{Bound, Context, Limit, Unit, format_number};
use super::outcome::{CaseOutcome, people};
use crate::metrics::{EarlyValue, Metrics, early_value, unreached_bound};

/// One entry of a campaign's `requirements` list, exactly as written.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RequirementSpec {
    /// Identifier, e.g. `REQ-TURN-01`: letters, digits, `-`, `_` and `.`.
    pub id: Spanned<String>,
    /// Metric name, e.g. `tactical_diameter_m`; its suffix gives its unit ([`Unit::of_metric`]).
    pub metric: Spanned<String>,
    /// The limit, e.g. `"<= 5 L"` (grammar in [`super::limit`]); its position places a limit
    /// error at its own character.
    pub limit: Spanned<String>,
    /// Where the requirement comes from (standard and clause).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// `required` (the default) or `advisory`.
    #[serde(default)]
    pub severity: Severity,
    /// With an uncertainty block: the verdict passes only if the lower bound of P(pass)
    /// meets this target (`">= 0.95"`, or `">= 95 %"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub probability: Option<String>,
}

impl RequirementSpec {
    /// A required requirement written in code rather than read from a file (no positions).
    pub fn new(id: &str, metric: &str, limit: &str) -> RequirementSpec {
        let unplaced = |s: &str| {
            Spanned::new(
                s.to_string(),
                serde_saphyr::Location::UNKNOWN,
                serde_saphyr::Location::UNKNOWN,
            )
        };
        RequirementSpec {
            id: unplaced(id),
            metric: unplaced(metric),
            limit: unplaced(limit),
            source: None,
            severity: Severity::Required,
            probability: None,
        }
    }
}

/// Whether a requirement that is not met fails the campaign.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Severity {
    /// Not met: the campaign fails.
    #[default]
    Required,
    /// Not met: reported, the campaign does not fail.
    Advisory,
}

/// A problem in one [`RequirementSpec`]. `field` is the YAML key it is about, so a caller can
/// write `file:line:col: requirements[2].limit: message`; `column` is the 1-based character
/// column within the limit string, for limit errors.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct RequirementError {
    pub field: &'static str,
    pub column: Option<usize>,
    pub message: String,
}

/// A validated requirement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Requirement {
    pub id: String,
    pub metric: String,
    /// Parsed, with its unit resolved against the metric's.
    pub limit: Limit,
    pub severity: Severity,
    pub source: Option<String>,
    /// The target of the lower bound of P(pass) (`probability: ">= 0.95"`), in (0, 1].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub probability: Option<f64>,
}

impl Requirement {
    /// Validates a spec, reporting every problem in it at once.
    pub fn from_spec(spec: &RequirementSpec) -> Result<Requirement, Vec<RequirementError>> {
        let mut problems = Vec::new();
        let mut problem = |field, message: String| {
            problems.push(RequirementError {
                field,
                column: None,
                message,
            });
        };
        let id_char = |c: char| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.');
        if spec.id.value.is_empty() {
            problem("id", "must not be empty".to_string());
        } else if !spec.id.value.chars().all(id_char) {
            problem(
                "id",
                format!(
                    "`{}` may contain only letters, digits, `-`, `_` and `.`",
                    spec.id.value
                ),
            );
        }
        let metric_char = |c: char| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_';
        if spec.metric.value.is_empty() {
            problem("metric", "must not be empty".to_string());
        } else if !spec.metric.value.chars().all(metric_char) {
            problem(
                "metric",
                format!(
                    "`{}` may contain only lowercase letters, digits and `_`",
                    spec.metric.value
                ),
            );
        }
        if spec.source.as_deref().is_some_and(|s| s.trim().is_empty()) {
            problem(
                "source",
                "must not be empty (leave the key out instead)".to_string(),
            );
        }
        let probability = match spec.probability.as_deref().map(parse_probability) {
            Some(Ok(p)) => Some(p),
            Some(Err(m)) => {
                problem("probability", m);
                None
            }
            None => None,
        };
        let limit = Limit::parse(&spec.limit.value, &spec.metric.value);
        if let Err(e) = &limit {
            problems.push(RequirementError {
                field: "limit",
                column: Some(e.column),
                message: e.message.clone(),
            });
        }
        match limit {
            Ok(limit) if problems.is_empty() => Ok(Requirement {
                id: spec.id.value.clone(),
                metric: spec.metric.value.clone(),
                limit,
                severity: spec.severity,
                source: spec.source.clone(),
                probability,
            }),
            _ => Err(problems),
        }
    }

    /// The metric's unit, which the evaluated limit and the margin are in.
    pub fn unit(&self) -> Unit {
        self.limit.unit()
    }
}

/// The target of `probability: ">= 0.95"` (or `">= 95 %"`): a number in (0, 1].
pub fn parse_probability(text: &str) -> Result<f64, String> {
    let bad =
        || format!("`{text}`: expected `>= P` with P in (0, 1], e.g. \">= 0.95\" or \">= 95 %\"");
    let rest = text.trim().strip_prefix(">=").ok_or_else(bad)?.trim();
    let (number, scale) = match rest.strip_suffix('%') {
        Some(n) => (n.trim(), 0.01),
        None => (rest, 1.0),
    };
    let p = number.parse::<f64>().map_err(|_| bad())? * scale;
    if p > 0.0 && p <= 1.0 {
        Ok(p)
    } else {
        Err(bad())
    }
}

/// The outcome of one requirement on one case.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The value satisfies the limit.
    Pass,
    /// The value misses the limit, or is not a finite number.
    Fail,
    /// The run ended before the metric was reached (e.g. it surfaced before reaching the
    /// depth change): a failure for a required requirement.
    NotReached,
    /// The limit does not evaluate for this case (e.g. `L/V` with V = 0): an input error,
    /// which fails the campaign whatever the severity.
    InvalidLimit,
}

/// One requirement judged on one case; what `results.json` records.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct Verdict {
    pub id: String,
    pub metric: String,
    /// The metric's unit: of `value`, `limit` and `margin`.
    pub unit: Unit,
    /// The metric's value; `None` when not reached or not a finite number.
    pub value: Option<f64>,
    /// The evaluated limit; `None` when it does not evaluate.
    pub limit: Option<Bound>,
    /// The limit as written.
    pub limit_text: String,
    /// By how much the value satisfies the limit (negative: misses it by that much).
    pub margin: Option<f64>,
    pub status: Status,
    pub severity: Severity,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// Why there is no value or no limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// When the run ended early: `lower` (the full run's value is at least `value`) or `upper`
    /// (at most); absent when `value` is exact. The margin is then a bound too
    /// ([`Verdict::margin_bound`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bound: Option<EarlyValue>,
    /// The early end (surfaced, depth limit, diverged, budget) that made `value` a bound or
    /// not reached; absent for a completed run and for an exact value.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ended: Option<CaseOutcome>,
}

/// Judges `metric_value` (in the metric's unit; `None`: not reached) against `req` for the
/// case described by `ctx`. Never panics: NaN values and limits that do not evaluate become
/// [`Status::Fail`] and [`Status::InvalidLimit`].
pub fn evaluate(req: &Requirement, metric_value: Option<f64>, ctx: &Context) -> Verdict {
    let mut v = Verdict {
        id: req.id.clone(),
        metric: req.metric.clone(),
        unit: req.unit(),
        value: metric_value.filter(|x| x.is_finite()),
        limit: None,
        limit_text: req.limit.text().to_string(),
        margin: None,
        status: Status::Fail,
        severity: req.severity,
        source: req.source.clone(),
        note: None,
        bound: None,
        ended: None,
    };
    let bound = match req.limit.evaluate(ctx) {
        Ok(b) => b,
        Err(e) => {
            v.status = Status::InvalidLimit;
            v.note = Some(e.to_string());
            return v;
        }
    };
    v.limit = Some(bound);
    match metric_value {
        None => {
            v.status = Status::NotReached;
            v.note = Some("metric not reached before the run ended".to_string());
        }
        Some(x) if !x.is_finite() => {
            v.note = Some(format!("metric value is {x}, not a finite number"));
        }
        Some(x) => {
            v.margin = Some(bound.margin(x));
            if bound.admits(x) {
                v.status = Status::Pass;
            }
        }
    }
    v
}

/// What a bound on a value decides of a limit: every value the bound allows passes, none does,
/// or some do and some do not.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Decision {
    Pass,
    Fail,
    Undecided,
}

/// What `limit` says of a metric whose value is `x` or more (`bound` lower) or `x` or less
/// (upper): a criterion passes on a bound only if every value the bound allows passes (a
/// lower bound on `>= L` at or above L), fails when none does (a lower bound above `<= L`).
pub fn decide(limit: &Bound, x: f64, bound: EarlyValue) -> Decision {
    // The admitted values are a ray towards the bound's open side.
    let (opens_up, opens_down) = match *limit {
        Bound::AtLeast { .. } | Bound::Above { .. } => (true, false),
        Bound::AtMost { .. } | Bound::Below { .. } => (false, true),
        Bound::Between { .. } => (false, false),
    };
    let beyond = |towards_up: bool| match *limit {
        // whether no admitted value lies on the side of x the bound allows
        Bound::AtMost { value } => towards_up && x > value,
        Bound::Below { value } => towards_up && x >= value,
        Bound::AtLeast { value } => !towards_up && x < value,
        Bound::Above { value } => !towards_up && x <= value,
        Bound::Between { low, high } => (towards_up && x > high) || (!towards_up && x < low),
    };
    let up = match bound {
        EarlyValue::Lower => true,
        EarlyValue::Upper => false,
        EarlyValue::NotReached => return Decision::Undecided,
    };
    if !x.is_finite() {
        Decision::Undecided
    } else if beyond(up) {
        Decision::Fail
    } else if limit.admits(x) && ((up && opens_up) || (!up && opens_down)) {
        Decision::Pass
    } else {
        Decision::Undecided
    }
}

/// Re-judges `verdicts` of a case whose run ended as `outcome` before its end time: each value
/// becomes what [`early_value`] says of its metric. An exact value (an event that happened) is
/// left as judged; a bound keeps its value, marks it `bound` and passes only if every value it
/// allows passes ([`decide`]; undecided is `not_reached`); any other value is withdrawn (not
/// reached). A completed run and a case that could not run are left alone. `final_on_surfacing`:
/// the casualty rule, under which a surfaced boat goes no deeper and its metrics are final.
/// Without the run's metrics, a duration not finished stays not reached
/// ([`judge_early_end_of`] bounds it from its start).
pub fn judge_early_end(verdicts: &mut [Verdict], outcome: &CaseOutcome, final_on_surfacing: bool) {
    judge_early_end_of(verdicts, outcome, final_on_surfacing, &Metrics::new());
}

/// [`judge_early_end`] with the run's `metrics`, which say when each duration started
/// ([`Metrics::start_of`]): a duration whose start event happened and whose end did not is at
/// least the end of the run less that start (`time_to_arrest_depth_rate_s <= 10 s` with 12 s
/// gone since the failure fails for sure, with 5 s gone it is not decided), a time of an event
/// not reached at least the end of the run.
pub fn judge_early_end_of(
    verdicts: &mut [Verdict],
    outcome: &CaseOutcome,
    final_on_surfacing: bool,
    metrics: &Metrics,
) {
    if final_on_surfacing && matches!(outcome, CaseOutcome::Surfaced { .. }) {
        return;
    }
    let Some(ended) = outcome.early_end() else {
        return;
    };
    for v in verdicts {
        if v.status == Status::InvalidLimit {
            continue;
        }
        // An event time not reached is at least the end of the run, a duration started and
        // not finished at least the end less its start; any other metric not reached stays so.
        let unreached = v.value.is_none().then(|| {
            outcome
                .early_end_s()
                .and_then(|t| unreached_bound(&v.metric, t, metrics))
        });
        let since = match unreached {
            Some(Some(_)) => metrics.start_of(&v.metric),
            _ => None,
        };
        if let (Some(Some((_, t))), Some(limit)) = (unreached, v.limit) {
            v.value = Some(t);
            v.margin = Some(limit.margin(t));
        }
        let early = match (v.value, unreached) {
            (_, Some(Some((bound, _)))) => Some(bound),
            (Some(_), _) => early_value(&v.metric),
            (None, _) => Some(EarlyValue::NotReached),
        };
        let (Some(early), Some(limit)) = (early, v.limit) else {
            continue;
        };
        v.ended = Some(outcome.clone());
        let x = match (early, v.value) {
            (EarlyValue::Lower | EarlyValue::Upper, Some(x)) => x,
            _ => {
                v.value = None;
                v.margin = None;
                v.status = Status::NotReached;
                v.note = Some(format!("not reached: {ended}"));
                continue;
            }
        };
        v.bound = Some(early);
        if matches!(limit, Bound::Between { .. }) {
            // the distance to the nearer end of a range says nothing of the full run's
            v.margin = None;
        }
        let shown = match since {
            Some(t0) => format!(
                "{} {} (from {} s)",
                early.symbol(),
                v.with_unit(x),
                people(t0)
            ),
            None => format!("{} {}", early.symbol(), v.with_unit(x)),
        };
        let limit_text = match v.unit {
            Unit::Dimensionless => limit.to_string(),
            u => format!("{limit} {u}"),
        };
        (v.status, v.note) = match decide(&limit, x, early) {
            Decision::Pass => (Status::Pass, Some(format!("{shown}, {ended}: passes"))),
            Decision::Fail => (
                Status::Fail,
                Some(format!(
                    "{shown}, {ended}: misses {limit_text} whatever the rest of the run"
                )),
            ),
            Decision::Undecided => (
                Status::NotReached,
                Some(format!(
                    "{shown}, {ended}: the run ended before the value was final, so {limit_text} is not decided"
                )),
            ),
        };
    }
}

impl Verdict {
    /// `412.3 m`: a number in the verdict's unit.
    fn with_unit(&self, x: f64) -> String {
        match self.unit {
            Unit::Dimensionless => format_number(x),
            u => format!("{} {u}", format_number(x)),
        }
    }

    /// `depth limit at 30.04 s`: the early end that made the value a bound or not reached.
    pub fn ended_text(&self) -> Option<String> {
        self.ended.as_ref()?.early_end()
    }

    /// What the margin is when the value is a bound: `lower` or `upper` (the margin of a lower
    /// bound on `<= L`, L - x, is the most the full run's margin can be: an upper bound).
    pub fn margin_bound(&self) -> Option<EarlyValue> {
        let bound = self.bound?;
        match (self.limit?, bound) {
            (Bound::Between { .. }, _) | (_, EarlyValue::NotReached) => None,
            (Bound::AtLeast { .. } | Bound::Above { .. }, b) => Some(b),
            (_, EarlyValue::Lower) => Some(EarlyValue::Upper),
            (_, EarlyValue::Upper) => Some(EarlyValue::Lower),
        }
    }

    /// Whether this verdict makes the campaign fail: a required requirement not passed, or a
    /// limit that does not evaluate.
    pub fn fails_campaign(&self) -> bool {
        match self.status {
            Status::Pass => false,
            Status::InvalidLimit => true,
            Status::Fail | Status::NotReached => self.severity == Severity::Required,
        }
    }

    /// One line for people: `value 412.3 m, limit <= 310 m (<= 5 L), margin -102.3 m`.
    pub fn summary(&self) -> String {
        let with_unit = |x: f64| match self.unit {
            Unit::Dimensionless => format_number(x),
            u => format!("{} {u}", format_number(x)),
        };
        let limit = match self.limit {
            Some(b) if self.unit == Unit::Dimensionless => {
                format!("limit {b} ({})", self.limit_text)
            }
            Some(b) => format!("limit {b} {} ({})", self.unit, self.limit_text),
            None => format!("limit {}", self.limit_text),
        };
        let mut parts = Vec::new();
        let ended = self.ended_text();
        let before =
            |b: Option<EarlyValue>| b.map(|b| format!("{} ", b.symbol())).unwrap_or_default();
        match (self.value, &ended) {
            (Some(x), Some(e)) if self.bound.is_some() => {
                parts.push(format!("value {}{}, {e}", before(self.bound), with_unit(x)))
            }
            (Some(x), _) => parts.push(format!("value {}", with_unit(x))),
            (None, Some(e)) => parts.push(format!("not reached: {e}")),
            (None, None) if self.status == Status::NotReached => {
                parts.push("not reached".to_string())
            }
            (None, None) => parts.push("no value".to_string()),
        }
        parts.push(limit);
        if let Some(m) = self.margin {
            parts.push(format!(
                "margin {}{}",
                before(self.margin_bound()),
                with_unit(m)
            ));
        }
        if self.bound.is_some() && self.status == Status::NotReached {
            parts.push("not decided before the run ended".to_string());
        }
        if self.status == Status::InvalidLimit
            && let Some(note) = &self.note
        {
            parts.push(note.clone());
        }
        parts.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use approx::assert_abs_diff_eq;

    use super::*;
    use crate::manoeuvre::start::KNOT;

    fn spec(id: &str, metric: &str, limit: &str) -> RequirementSpec {
        RequirementSpec::new(id, metric, limit)
    }

    #[test]
    fn uncertainty_probability_targets_parse_as_fractions() {
        assert_eq!(parse_probability(">= 0.95"), Ok(0.95));
        assert_eq!(parse_probability(">= 90 %"), Ok(0.9));
        assert!(parse_probability("<= 0.95").is_err());
        assert!(parse_probability(">= 1.5").is_err());
        assert!(parse_probability(">= 0").is_err());
        let mut s = spec("REQ-P", "advance_m", "<= 300 m");
        s.probability = Some("> 0.9".into());
        let e = Requirement::from_spec(&s).unwrap_err();
        assert_eq!(e[0].field, "probability");
    }

    fn req(metric: &str, limit: &str) -> Requirement {
        Requirement::from_spec(&spec("REQ-1", metric, limit)).expect("valid")
    }

    const SHIP: Context = Context {
        length_m: 62.0,
        approach_speed_mps: 5.0,
    };

    #[test]
    fn specs_read_from_yaml_with_defaults() {
        let yaml = "- id: REQ-TURN-01\n  metric: tactical_diameter_m\n  limit: \"<= 5 L\"\n  \
                    source: IMO MSC.137(76) 5.3.1.2\n\
                    - {id: REQ-ZZ-01, metric: first_overshoot_deg, limit: '<= 10 deg', \
                    severity: advisory}\n";
        let specs: Vec<RequirementSpec> = serde_saphyr::from_str(yaml).expect("parses");
        assert_eq!(specs[0].severity, Severity::Required);
        assert_eq!(specs[0].source.as_deref(), Some("IMO MSC.137(76) 5.3.1.2"));
        assert_eq!(specs[1].severity, Severity::Advisory);
        let r = Requirement::from_spec(&specs[0]).expect("valid");
        assert_eq!(r.unit(), Unit::Metre);
        assert_eq!(r.limit.text(), "<= 5 L");
    }

    #[test]
    fn unknown_keys_and_severities_are_rejected() {
        let e = serde_saphyr::from_str::<RequirementSpec>(
            "id: A\nmetric: x_m\nlimit: '<= 1 m'\nseverty: advisory\n",
        )
        .expect_err("typo");
        assert!(e.to_string().contains("unknown field `severty`"), "{e}");
        let e = serde_saphyr::from_str::<RequirementSpec>(
            "id: A\nmetric: x_m\nlimit: '<= 1 m'\nseverity: mandatory\n",
        )
        .expect_err("bad severity");
        assert!(e.to_string().contains("mandatory"), "{e}");
    }

    #[test]
    fn every_problem_of_a_spec_is_reported() {
        let mut s = spec("REQ TURN", "Advance_M", "<= 10 deg");
        s.source = Some(" ".into());
        let errors = Requirement::from_spec(&s).expect_err("invalid");
        let text: Vec<String> = errors.iter().map(ToString::to_string).collect();
        assert_eq!(
            text,
            [
                "id: `REQ TURN` may contain only letters, digits, `-`, `_` and `.`",
                "metric: `Advance_M` may contain only lowercase letters, digits and `_`",
                "source: must not be empty (leave the key out instead)",
                "limit: limit `<= 10 deg` has unit deg but metric `Advance_M` is dimensionless",
            ]
        );
        assert_eq!(errors[3].column, Some(7));
        let errors = Requirement::from_spec(&spec("", "", "<= 5 *")).expect_err("invalid");
        assert_eq!(errors.len(), 3);
        assert_eq!(
            errors[2].to_string(),
            "limit: expected a number, `L`, `V` or `(` at column 7, found the end of the limit"
        );
        assert_eq!(errors[2].column, Some(7));
    }

    #[test]
    fn margin_is_positive_when_satisfied() {
        let r = req("tactical_diameter_m", "<= 5 L");
        let v = evaluate(&r, Some(300.0), &SHIP);
        assert_eq!(v.status, Status::Pass);
        assert_eq!(v.limit, Some(Bound::AtMost { value: 310.0 }));
        assert_abs_diff_eq!(v.margin.expect("margin"), 10.0, epsilon = 1e-9);
        assert!(!v.fails_campaign());

        let v = evaluate(&r, Some(412.5), &SHIP);
        assert_eq!(v.status, Status::Fail);
        assert_abs_diff_eq!(v.margin.expect("margin"), -102.5, epsilon = 1e-9);
        assert!(v.fails_campaign());
        assert_eq!(
            v.summary(),
            "value 412.5 m, limit <= 310 m (<= 5 L), margin -102.5 m"
        );

        // A lower limit: the margin is value - limit.
        let r = req("final_speed_kn", ">= 9 kn");
        let v = evaluate(&r, Some(10.0), &SHIP);
        assert_eq!(v.status, Status::Pass);
        assert_abs_diff_eq!(v.margin.expect("margin"), 1.0, epsilon = 1e-12);
        let v = evaluate(&r, Some(8.5), &SHIP);
        assert_eq!(v.status, Status::Fail);
        assert_abs_diff_eq!(v.margin.expect("margin"), -0.5, epsilon = 1e-12);
    }

    #[test]
    fn limits_convert_to_the_metric_unit() {
        let r = req("final_speed_mps", ">= 9 kn");
        let v = evaluate(&r, Some(5.0), &SHIP);
        assert_eq!(v.unit, Unit::MetrePerSecond);
        assert_eq!(v.status, Status::Pass);
        assert_abs_diff_eq!(v.margin.expect("margin"), 5.0 - 9.0 * KNOT, epsilon = 1e-12);
    }

    #[test]
    fn imo_overshoot_at_l_over_v_20_s() {
        let r = req("first_overshoot_deg", "<= clamp(5 + 0.5*L/V, 10, 20) deg");
        let ctx = Context {
            length_m: 60.0,
            approach_speed_mps: 3.0,
        };
        let v = evaluate(&r, Some(12.0), &ctx);
        assert_eq!(v.status, Status::Pass);
        assert_abs_diff_eq!(v.margin.expect("margin"), 3.0, epsilon = 1e-12);
        assert_eq!(
            v.summary(),
            "value 12 deg, limit <= 15 deg (<= clamp(5 + 0.5*L/V, 10, 20) deg), margin 3 deg"
        );
    }

    #[test]
    fn not_reached_fails_only_required_requirements() {
        let r = req("max_depth_change_m", "<= 10 m");
        let v = evaluate(&r, None, &SHIP);
        assert_eq!(v.status, Status::NotReached);
        assert_eq!((v.value, v.margin), (None, None));
        assert_eq!(v.limit, Some(Bound::AtMost { value: 10.0 }));
        assert!(v.fails_campaign());
        assert_eq!(v.summary(), "not reached, limit <= 10 m (<= 10 m)");

        let mut advisory = r.clone();
        advisory.severity = Severity::Advisory;
        let v = evaluate(&advisory, None, &SHIP);
        assert_eq!(v.status, Status::NotReached);
        assert!(!v.fails_campaign());
        let v = evaluate(&advisory, Some(11.0), &SHIP);
        assert_eq!(v.status, Status::Fail);
        assert!(!v.fails_campaign());
    }

    #[test]
    fn a_bound_passes_only_if_every_value_it_allows_passes() {
        use Decision::{Fail, Pass, Undecided};
        use EarlyValue::{Lower, Upper};
        let at_most = Bound::AtMost { value: 40.0 };
        let at_least = Bound::AtLeast { value: 10.0 };
        let range = Bound::Between {
            low: 10.0,
            high: 20.0,
        };
        // at least x: fails on `<= 40` above 40, else undecided; passes `>= 10` at 10 or above
        assert_eq!(decide(&at_most, 50.0, Lower), Fail);
        assert_eq!(decide(&at_most, 30.0, Lower), Undecided);
        assert_eq!(decide(&at_least, 10.0, Lower), Pass);
        assert_eq!(decide(&at_least, 5.0, Lower), Undecided);
        // at most x: the mirror image
        assert_eq!(decide(&at_least, 5.0, Upper), Fail);
        assert_eq!(decide(&at_least, 15.0, Upper), Undecided);
        assert_eq!(decide(&at_most, 30.0, Upper), Pass);
        assert_eq!(decide(&at_most, 50.0, Upper), Undecided);
        // a strict limit met with equality is missed by every value beyond it
        assert_eq!(decide(&Bound::Below { value: 40.0 }, 40.0, Lower), Fail);
        assert_eq!(decide(&Bound::Above { value: 10.0 }, 10.0, Upper), Fail);
        // a range is never passed on a bound, failed only from beyond its ends
        assert_eq!(decide(&range, 15.0, Lower), Undecided);
        assert_eq!(decide(&range, 25.0, Lower), Fail);
        assert_eq!(decide(&range, 5.0, Upper), Fail);
        assert_eq!(decide(&at_most, f64::NAN, Lower), Undecided);
    }

    fn early(metric: &str, limit: &str, value: f64, outcome: &CaseOutcome) -> Verdict {
        let mut v = [evaluate(&req(metric, limit), Some(value), &SHIP)];
        judge_early_end(&mut v, outcome, false);
        v[0].clone()
    }

    #[test]
    fn a_run_that_ended_early_is_judged_on_bounds() {
        let surfaced = CaseOutcome::Surfaced { t: 485.7 };
        // a deepest point that passed `<= 300 m` on the shortened run is undecided
        let v = early("max_depth_m", "<= 300 m", 140.0, &surfaced);
        assert_eq!(
            (v.status, v.bound),
            (Status::NotReached, Some(EarlyValue::Lower))
        );
        assert_eq!(v.value, Some(140.0));
        assert_eq!(v.ended, Some(surfaced.clone()));
        assert!(v.fails_campaign());
        let note = v.note.as_deref().unwrap();
        assert!(note.starts_with("≥ 140 m, surfaced at 485.7 s"), "{note}");
        assert!(note.contains("<= 300 m is not decided"), "{note}");
        assert_eq!(v.margin_bound(), Some(EarlyValue::Upper));
        assert_eq!(
            v.summary(),
            "value ≥ 140 m, surfaced at 485.7 s, limit <= 300 m (<= 300 m), margin ≤ 160 m, \
             not decided before the run ended"
        );
        // one past the limit already fails whatever the rest of the run
        let v = early("max_depth_m", "<= 100 m", 140.0, &surfaced);
        assert_eq!(v.status, Status::Fail);
        assert!(v.note.unwrap().contains("misses <= 100 m whatever"));
        // a lower bound on `>= L` at or above L passes
        let v = early("max_depth_m", ">= 100 m", 140.0, &surfaced);
        assert_eq!(v.status, Status::Pass);
        assert!(!v.fails_campaign());
        // a minimum is an upper bound
        let v = early("min_depth_m", ">= 10 m", 5.0, &surfaced);
        assert_eq!((v.status, v.bound), (Status::Fail, Some(EarlyValue::Upper)));
        // a value that is neither is withdrawn: not reached, and why
        let v = early("final_depth_m", "<= 300 m", 140.0, &surfaced);
        assert_eq!(
            (v.status, v.value, v.margin, v.bound),
            (Status::NotReached, None, None, None)
        );
        assert_eq!(v.note.as_deref(), Some("not reached: surfaced at 485.7 s"));
        assert_eq!(
            v.summary(),
            "not reached: surfaced at 485.7 s, limit <= 300 m (<= 300 m)"
        );
        // an event that happened before the end is exact: judged as on a completed run
        let exact = evaluate(&req("first_overshoot_deg", "<= 10 deg"), Some(4.0), &SHIP);
        let v = early("first_overshoot_deg", "<= 10 deg", 4.0, &surfaced);
        assert_eq!(v, exact);
    }

    #[test]
    fn an_event_time_not_reached_before_an_early_end_is_at_least_that_end() {
        let ended = CaseOutcome::DepthLimit { t: 30.0 };
        let judged = |limit: &str| {
            let mut v = vec![evaluate(
                &req("depth_rate_arrested_at_s", limit),
                None,
                &SHIP,
            )];
            judge_early_end(&mut v, &ended, false);
            v.remove(0)
        };
        // arrested by 20 s: certainly missed, the run went to 30 s without arresting
        let v = judged("<= 20 s");
        assert_eq!(
            (v.status, v.value, v.bound),
            (Status::Fail, Some(30.0), Some(EarlyValue::Lower))
        );
        assert_eq!(v.margin, Some(-10.0));
        assert!(
            v.note
                .as_deref()
                .unwrap()
                .starts_with("≥ 30 s, depth limit at 30 s"),
            "{:?}",
            v.note
        );
        // arrested by 40 s: not decided
        let v = judged("<= 40 s");
        assert_eq!(
            (v.status, v.bound),
            (Status::NotReached, Some(EarlyValue::Lower))
        );
        // a duration from another event is not bounded by the end time alone
        let mut v = vec![evaluate(
            &req("time_to_arrest_depth_rate_s", "<= 20 s"),
            None,
            &SHIP,
        )];
        judge_early_end(&mut v, &ended, false);
        assert_eq!(
            (v[0].status, v[0].value, v[0].bound),
            (Status::NotReached, None, None)
        );
    }

    #[test]
    fn a_duration_started_before_an_early_end_is_at_least_the_time_since_its_start() {
        let ended = CaseOutcome::DepthLimit { t: 30.0 };
        let judged = |limit: &str, start: Option<f64>| {
            let mut m = Metrics::new();
            m.insert_duration("time_to_arrest_depth_rate_s", start, None);
            let mut v = vec![evaluate(
                &req("time_to_arrest_depth_rate_s", limit),
                None,
                &SHIP,
            )];
            judge_early_end_of(&mut v, &ended, false, &m);
            v.remove(0)
        };
        // started at 18 s: at least 12 s, which misses `<= 10 s` whatever the rest of the run
        let v = judged("<= 10 s", Some(18.0));
        assert_eq!(
            (v.status, v.value, v.bound, v.margin),
            (
                Status::Fail,
                Some(12.0),
                Some(EarlyValue::Lower),
                Some(-2.0)
            )
        );
        assert!(
            v.note
                .as_deref()
                .unwrap()
                .starts_with("≥ 12 s (from 18 s), depth limit at 30 s: misses"),
            "{:?}",
            v.note
        );
        // started at 25 s: at least 5 s, `<= 10 s` not decided; `>= 4 s` passes
        let v = judged("<= 10 s", Some(25.0));
        assert_eq!(
            (v.status, v.value, v.bound),
            (Status::NotReached, Some(5.0), Some(EarlyValue::Lower))
        );
        let v = judged(">= 4 s", Some(25.0));
        assert_eq!((v.status, v.bound), (Status::Pass, Some(EarlyValue::Lower)));
        // not started: not reached, no value
        let v = judged("<= 10 s", None);
        assert_eq!(
            (v.status, v.value, v.bound),
            (Status::NotReached, None, None)
        );
        // a completed run leaves a duration not reached as it is
        let mut m = Metrics::new();
        m.insert_duration("time_to_arrest_depth_rate_s", Some(18.0), None);
        let mut v = vec![evaluate(
            &req("time_to_arrest_depth_rate_s", "<= 10 s"),
            None,
            &SHIP,
        )];
        judge_early_end_of(&mut v, &CaseOutcome::Completed, false, &m);
        assert_eq!((v[0].value, v[0].bound), (None, None));
    }

    #[test]
    fn completed_runs_and_surfaced_casualties_keep_their_verdicts() {
        let r = req("max_depth_m", "<= 300 m");
        let judged = evaluate(&r, Some(140.0), &SHIP);
        for (outcome, final_on_surfacing) in [
            (CaseOutcome::Completed, false),
            (CaseOutcome::Surfaced { t: 485.7 }, true),
        ] {
            let mut v = [judged.clone()];
            judge_early_end(&mut v, &outcome, final_on_surfacing);
            assert_eq!(v[0], judged, "{outcome:?}");
        }
        // a casualty at the depth limit is not final: a bound
        let mut v = [judged.clone()];
        judge_early_end(&mut v, &CaseOutcome::DepthLimit { t: 30.0 }, true);
        assert_eq!(v[0].bound, Some(EarlyValue::Lower));
        let json = serde_json::to_value(&v[0]).unwrap();
        assert_eq!(json["bound"], "lower");
        assert_eq!(
            json["ended"],
            serde_json::json!({"kind": "depth_limit", "t": 30.0})
        );
        // a completed run's verdict has neither key
        let json = serde_json::to_value(&judged).unwrap();
        assert!(json.get("bound").is_none() && json.get("ended").is_none());
    }

    #[test]
    fn nan_values_and_unevaluable_limits_are_failures_not_panics() {
        let r = req("max_depth_change_m", "<= 10 m");
        let v = evaluate(&r, Some(f64::NAN), &SHIP);
        assert_eq!(v.status, Status::Fail);
        assert_eq!((v.value, v.margin), (None, None));
        assert_eq!(
            v.note.as_deref(),
            Some("metric value is NaN, not a finite number")
        );

        let mut r = req("time_to_90_s", "<= L/V s");
        r.severity = Severity::Advisory;
        let still = Context {
            length_m: 62.0,
            approach_speed_mps: 0.0,
        };
        let v = evaluate(&r, Some(20.0), &still);
        assert_eq!(v.status, Status::InvalidLimit);
        assert_eq!(v.limit, None);
        assert!(v.fails_campaign(), "an input error, whatever the severity");
        assert!(
            v.summary().contains("cannot be evaluated"),
            "{}",
            v.summary()
        );
    }

    #[test]
    fn verdicts_round_trip_through_json() {
        let mut r = req("tactical_diameter_m", "<= 5 L");
        r.source = Some("IMO MSC.137(76)".into());
        let v = evaluate(&r, Some(300.0), &SHIP);
        let json = serde_json::to_value(&v).expect("json");
        assert_eq!(
            json,
            serde_json::json!({
                "id": "REQ-1", "metric": "tactical_diameter_m", "unit": "m", "value": 300.0,
                "limit": {"op": "<=", "value": 310.0}, "limit_text": "<= 5 L",
                "margin": 10.0, "status": "pass", "severity": "required",
                "source": "IMO MSC.137(76)"
            })
        );
        let back: Verdict = serde_json::from_value(json).expect("back");
        assert_eq!(back, v);
        let v = evaluate(&r, None, &SHIP);
        let text = serde_json::to_string(&v).expect("json");
        assert!(text.contains(r#""status":"not_reached""#), "{text}");
        assert_eq!(serde_json::from_str::<Verdict>(&text).expect("back"), v);
    }
}
