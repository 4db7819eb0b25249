//! The JUnit report of a campaign's results (`junit.xml`): one suite per manoeuvre (campaign
//! order), one testcase per case and requirement, written with the generic model and writer of
//! [`crate::output::junit`].
//!
//! How verdicts map to test cases ([`verdict_case`], [`JunitCase::errored`]):
//!
//! | verdict | test case |
//! |---|---|
//! | pass | passed; the value, limit and margin in `<system-out>` |
//! | fail or not reached, required | `<failure message="value .., limit .., margin ..">` with details |
//! | fail or not reached, advisory | `<skipped message="advisory, not met: ...">` |
//! | limit does not evaluate for the case | `<error message="...">` |
//! | the case itself errored (diverged, NaN, step budget) | `<error message="...">` for each of its requirements |
//!
//! A case without requirements is one `CASE-ID: run` testcase; a compared case has one
//! `CASE-ID: reference FILE` testcase more. Advisory misses are `<skipped>` rather than a
//! passed case with a `<system-out>` note: every JUnit viewer shows skipped cases as "not
//! passed" and counts them, while `<system-out>` is hidden in most; skipped cases never fail a
//! build. The cost is that `skipped` counts advisory misses, not cases that were not run
//! (subsim runs every case it plans).

use std::fmt::Write as _;

use serde_json::Value;

use super::limit::{Unit, format_number};
use super::record::{CaseRecord, CaseStatus};
use super::requirement::{Severity, Status, Verdict};
use super::results::Results;
use crate::output::junit::{JunitCase, JunitOutcome, JunitReport, JunitSuite};

/// The JUnit report of a results record: one suite per manoeuvre (campaign order), one testcase
/// per case x requirement; a case that errored is one `<error>` testcase per requirement (or one
/// `run` testcase when the manoeuvre has no requirement).
pub fn junit_report(results: &Results) -> JunitReport {
    let mut report = JunitReport::new(results.campaign.clone());
    for m in &results.manoeuvres {
        report.suites.push(JunitSuite {
            name: m.clone(),
            cases: Vec::new(),
        });
    }
    for c in &results.cases {
        for case in case_tests(c) {
            report.push(&c.manoeuvre, case);
        }
    }
    report
}

/// The test cases of one case record, in the order junit.xml lists them (all in the suite of
/// its manoeuvre): `run` (no requirement), the reference comparison, then one per verdict.
pub fn case_tests(c: &CaseRecord) -> Vec<JunitCase> {
    let mut tests = Vec::new();
    let (id, m) = (c.id.as_str(), c.manoeuvre.as_str());
    let errored = c.status() == CaseStatus::Error;
    let outcome_text = c.outcome.describe();
    if c.verdicts.is_empty() {
        let outcome = if errored {
            JunitOutcome::Error {
                message: outcome_text.clone(),
            }
        } else {
            JunitOutcome::Passed
        };
        tests.push(JunitCase {
            name: format!("{id}: run"),
            classname: m.to_string(),
            time_s: 0.0,
            outcome,
            system_out: Some(outcome_text.clone()),
        });
    }
    if let Some(cmp) = &c.comparison {
        let file = cmp["reference_file"].as_str().unwrap_or("");
        let name = format!("{id}: reference {file}");
        let text = comparison_text(cmp);
        let outcome = if errored {
            JunitOutcome::Error {
                message: outcome_text.clone(),
            }
        } else if cmp["pass"] == true {
            JunitOutcome::Passed
        } else {
            JunitOutcome::Failed {
                message: format!("does not match {file}"),
                text: text.clone(),
            }
        };
        tests.push(JunitCase {
            name,
            classname: m.to_string(),
            time_s: 0.0,
            outcome,
            system_out: Some(text),
        });
    }
    for v in &c.verdicts {
        tests.push(if errored {
            JunitCase::errored(id, m, &v.id, &outcome_text, 0.0)
        } else {
            verdict_case(id, m, v, 0.0)
        });
    }
    tests
}

/// One line per compared channel and metric.
fn comparison_text(cmp: &Value) -> String {
    if let Some(e) = cmp["error"].as_str() {
        return format!("comparison failed: {e}");
    }
    let mut lines = Vec::new();
    for ch in cmp["channels"].as_array().into_iter().flatten() {
        lines.push(format!(
            "{} {}: max error {} {} at t = {} s, rms {}, {} point(s) outside {}",
            ch["channel"].as_str().unwrap_or(""),
            if ch["pass"] == true { "pass" } else { "FAIL" },
            ch["max_abs_error"],
            ch["unit"].as_str().unwrap_or(""),
            ch["worst_t_s"],
            ch["rms_error"],
            ch["points_outside"],
            ch["tolerance"]
        ));
    }
    for mc in cmp["metrics"].as_array().into_iter().flatten() {
        lines.push(format!(
            "{} {}: subsim {} vs reference {} (tolerance {})",
            mc["name"].as_str().unwrap_or(""),
            if mc["pass"] == true { "pass" } else { "FAIL" },
            mc["subsim"],
            mc["reference"],
            mc["tolerance"]
        ));
    }
    lines.join("\n")
}

/// The test case of requirement verdict `v` on case `case_id` of manoeuvre `manoeuvre`
/// (mapping in the module docs).
pub fn verdict_case(case_id: &str, manoeuvre: &str, v: &Verdict, time_s: f64) -> JunitCase {
    let summary = v.summary();
    let (outcome, system_out) = match (v.status, v.severity) {
        (Status::Pass, _) => (JunitOutcome::Passed, Some(details(v))),
        (Status::InvalidLimit, _) => (JunitOutcome::Error { message: summary }, None),
        (Status::Fail | Status::NotReached, Severity::Required) => (
            JunitOutcome::Failed {
                message: summary,
                text: details(v),
            },
            None,
        ),
        (Status::Fail | Status::NotReached, Severity::Advisory) => (
            JunitOutcome::Skipped {
                message: format!("advisory, not met: {summary}"),
            },
            Some(details(v)),
        ),
    };
    JunitCase {
        name: format!("{case_id}: {}", v.id),
        classname: manoeuvre.to_string(),
        time_s,
        outcome,
        system_out,
    }
}

/// The lines of a verdict for people: requirement, value, limit, margin, note.
fn details(v: &Verdict) -> String {
    let quantity = |x: f64| match v.unit {
        Unit::Dimensionless => format_number(x),
        u => format!("{} {u}", format_number(x)),
    };
    let severity = match v.severity {
        Severity::Required => "required",
        Severity::Advisory => "advisory",
    };
    let mut text = format!("requirement {} ({severity})", v.id);
    if let Some(source) = &v.source {
        let _ = write!(text, ", source: {source}");
    }
    // a bound of a run that ended early reads `≥ 50 m` (and its margin `≤ -10 m`)
    let bounded = |x: f64, b: Option<crate::metrics::EarlyValue>| match b {
        Some(b) => format!("{} {}", b.symbol(), quantity(x)),
        None => quantity(x),
    };
    let value = v
        .value
        .map_or_else(|| "no value".to_string(), |x| bounded(x, v.bound));
    let _ = write!(
        text,
        "\nmetric {}: {value}\nlimit {}",
        v.metric, v.limit_text
    );
    if let Some(b) = v.limit {
        let _ = write!(text, " = {b}");
        if v.unit != Unit::Dimensionless {
            let _ = write!(text, " {}", v.unit);
        }
    }
    if let Some(m) = v.margin {
        let _ = write!(text, "\nmargin {}", bounded(m, v.margin_bound()));
    }
    if let Some(note) = &v.note {
        let _ = write!(text, "\nnote: {note}");
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::limit::Context;
    use crate::campaign::requirement::{Requirement, RequirementSpec, evaluate};
    use crate::output::junit::tests::parse;

    fn verdict(limit: &str, severity: &str, value: Option<f64>, ctx: Context) -> Verdict {
        let spec: RequirementSpec = serde_saphyr::from_str(&format!(
            "{{id: REQ-TURN-01, metric: tactical_diameter_m, limit: '{limit}', \
             source: 'IMO <MSC.137>', severity: {severity}}}"
        ))
        .expect("spec");
        evaluate(&Requirement::from_spec(&spec).expect("valid"), value, &ctx)
    }

    #[test]
    fn a_bound_of_a_run_that_ended_early_fails_with_its_symbol_and_why() {
        use crate::campaign::record::CaseOutcome;
        use crate::campaign::requirement::judge_early_end;
        let ship = Context {
            length_m: 62.0,
            approach_speed_mps: 5.0,
        };
        let mut v = [verdict("<= 310 m", "required", Some(350.0), ship)];
        v[0].metric = "max_depth_m".into();
        judge_early_end(&mut v, &CaseOutcome::DepthLimit { t: 30.04 }, false);
        match verdict_case("C1", "jam", &v[0], 1.0).outcome {
            JunitOutcome::Failed { message, text } => {
                assert!(
                    message.contains("value ≥ 350 m, depth limit at 30.04 s"),
                    "{message}"
                );
                assert!(text.contains("metric max_depth_m: ≥ 350 m"), "{text}");
                assert!(text.contains("margin ≤ -40 m"), "{text}");
            }
            o => panic!("{o:?}"),
        }
    }

    #[test]
    fn verdicts_map_to_outcomes() {
        let ship = Context {
            length_m: 62.0,
            approach_speed_mps: 5.0,
        };
        let pass = verdict_case(
            "C1",
            "turning_circle",
            &verdict("<= 5 L", "required", Some(300.0), ship),
            1.0,
        );
        assert_eq!(pass.name, "C1: REQ-TURN-01");
        assert_eq!(pass.classname, "turning_circle");
        assert_eq!(pass.outcome, JunitOutcome::Passed);
        assert!(
            pass.system_out
                .as_deref()
                .is_some_and(|s| s.contains("margin 10 m"))
        );

        let fail = verdict("<= 5 L", "required", Some(412.5), ship);
        match verdict_case("C1", "turning_circle", &fail, 1.0).outcome {
            JunitOutcome::Failed { message, text } => {
                assert_eq!(
                    message,
                    "value 412.5 m, limit <= 310 m (<= 5 L), margin -102.5 m"
                );
                assert_eq!(
                    text,
                    "requirement REQ-TURN-01 (required), source: IMO <MSC.137>\n\
                     metric tactical_diameter_m: 412.5 m\nlimit <= 5 L = <= 310 m\nmargin -102.5 m"
                );
            }
            o => panic!("{o:?}"),
        }
        let not_reached = verdict("<= 5 L", "required", None, ship);
        let c = verdict_case("C1", "turning_circle", &not_reached, 1.0);
        assert!(matches!(c.outcome, JunitOutcome::Failed { .. }), "{c:?}");

        let advisory = verdict("<= 5 L", "advisory", Some(412.5), ship);
        match verdict_case("C1", "turning_circle", &advisory, 1.0).outcome {
            JunitOutcome::Skipped { message } => {
                assert!(
                    message.starts_with("advisory, not met: value 412.5 m"),
                    "{message}"
                );
            }
            o => panic!("{o:?}"),
        }
        let still = Context {
            length_m: 62.0,
            approach_speed_mps: 0.0,
        };
        let invalid = verdict("<= L/V m", "advisory", Some(1.0), still);
        let c = verdict_case("C1", "turning_circle", &invalid, 1.0);
        assert!(matches!(c.outcome, JunitOutcome::Error { .. }), "{c:?}");

        let errored = JunitCase::errored("C9", "zigzag", "REQ-ZZ-01", "diverged at t = 3 s", 0.2);
        assert_eq!(errored.name, "C9: REQ-ZZ-01");
        assert_eq!(
            errored.outcome,
            JunitOutcome::Error {
                message: "diverged at t = 3 s".to_string()
            }
        );

        // Round trip through the writer: one of each, counted.
        let mut r = JunitReport::new("campaign");
        for (i, v) in [&fail, &not_reached, &advisory, &invalid]
            .into_iter()
            .enumerate()
        {
            r.push(
                "turning_circle",
                verdict_case(&format!("C{i}"), "turning_circle", v, 0.1),
            );
        }
        r.push("zigzag", errored);
        let root = parse(&r.to_xml());
        assert_eq!(
            (
                root.count("tests"),
                root.count("failures"),
                root.count("errors"),
                root.count("skipped")
            ),
            (5, 2, 2, 1)
        );
    }

    #[test]
    fn records_map_to_suites_in_campaign_order() {
        let verdict = serde_json::json!({"id": "R1", "metric": "advance_m", "unit": "m",
            "value": 1.0, "limit": {"op": "<=", "value": 2.0}, "limit_text": "<= 2 m",
            "margin": 1.0, "status": "pass", "severity": "required"});
        let results: Results = serde_json::from_value(serde_json::json!({
            "subsim_version": "0.1.0", "campaign": "c", "campaign_file": "c.yaml",
            "campaign_sha256": "11", "vessel": "v", "vessel_file": "v.yaml", "vessel_sha256": "aa",
            "total_cases": 3, "shard": null, "totals": {}, "manoeuvres": ["turn", "dive"],
            "cases": [
                {"index": 0, "id": "d", "manoeuvre": "dive", "outcome": {"kind": "diverged",
                    "t": 3.0, "reason": "non-finite state"}, "verdicts": [verdict.clone()]},
                {"index": 1, "id": "t", "manoeuvre": "turn", "outcome": {"kind": "completed"},
                    "verdicts": [verdict]},
                {"index": 2, "id": "s", "manoeuvre": "turn",
                    "outcome": {"kind": "surfaced", "t": 12.5}}]}))
        .expect("results");
        let report = junit_report(&results);
        let names: Vec<&str> = report.suites.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(names, ["turn", "dive"]);
        let turn = &report.suites[0].cases;
        assert_eq!(turn[0].name, "t: R1");
        assert_eq!(turn[0].outcome, JunitOutcome::Passed);
        assert_eq!(turn[1].name, "s: run");
        assert_eq!(
            turn[1].system_out.as_deref(),
            Some("surfaced at t = 12.5 s")
        );
        let dive = &report.suites[1].cases[0];
        assert_eq!(dive.name, "d: R1");
        assert_eq!(
            dive.outcome,
            JunitOutcome::Error {
                message: "diverged at t = 3 s: non-finite state".into()
            }
        );
    }
}
