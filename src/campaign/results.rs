//! The campaign's machine-readable outputs: `results.json` (the canonical record, byte-identical
//! from run to run: no wall times), `timings.json` (wall times) and `junit.xml` (one testsuite per
//! manoeuvre, one testcase per case x requirement). Shard outputs merge into exactly what a single
//! run writes.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::plan::Campaign;
use super::requirement::Verdict;
use super::runner::{CaseResult, Totals, totals};
use crate::output::junit::{JunitCase, JunitOutcome, JunitReport, JunitSuite, write_junit};
use crate::output::{OutputError, write_json_atomic};

/// `results.json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Results {
    pub subsim_version: String,
    pub campaign: String,
    pub campaign_file: String,
    pub campaign_sha256: String,
    pub vessel: String,
    pub vessel_file: String,
    pub vessel_sha256: String,
    /// Cases in the whole campaign (a shard holds fewer in `cases`).
    pub total_cases: usize,
    /// `K/N` for a shard, `None` for a full run or a merge.
    pub shard: Option<String>,
    pub totals: serde_json::Value,
    /// Analytic companions of the data set: linear stability criteria, stern-plane reversal
    /// speed (absent in records of older versions).
    #[serde(default)]
    pub analytic: serde_json::Value,
    /// Manoeuvre names in campaign order (JUnit suites and report sections follow it).
    pub manoeuvres: Vec<String>,
    pub cases: Vec<serde_json::Value>,
}

/// `timings.json`: wall times, which differ between runs.
#[derive(Debug, Clone, Serialize, Deserialize, Default)]
pub struct Timings {
    /// The whole `subsim run`, from start to the report written [s].
    pub wall_s: f64,
    pub jobs: usize,
    /// Rendering the report [s] (0 for a merge, which renders none).
    #[serde(default)]
    pub report_s: f64,
    pub cases: Vec<CaseTiming>,
}

/// One case's wall time and how it divides into stages.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CaseTiming {
    pub id: String,
    /// The whole case [s].
    pub wall_s: f64,
    /// Integration, sampling included [s].
    #[serde(default)]
    pub simulate_s: f64,
    /// Metrics, reference comparison and localisation, verdicts [s].
    #[serde(default)]
    pub metrics_s: f64,
    /// Writing trace.csv and trace.mcap (0 when the case keeps no trace) [s].
    #[serde(default)]
    pub write_s: f64,
}

/// The stage times of one case, kept with its result until timings.json is written.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimes {
    pub simulate_s: f64,
    pub metrics_s: f64,
    pub write_s: f64,
}

impl Results {
    /// The record of `results` (sorted by case index) of `campaign`.
    pub fn new(campaign: &Campaign, results: &[CaseResult], shard: Option<String>) -> Results {
        let cases = results
            .iter()
            .map(|r| serde_json::to_value(r).unwrap_or_default())
            .collect();
        Results {
            subsim_version: env!("CARGO_PKG_VERSION").to_string(),
            campaign: campaign.name.clone(),
            campaign_file: campaign.file.display().to_string(),
            campaign_sha256: campaign.sha256.clone(),
            vessel: campaign.vessel.vessel.data.name.clone(),
            vessel_file: campaign.vessel_file.display().to_string(),
            vessel_sha256: campaign.vessel.sha256.clone(),
            total_cases: campaign.cases.len(),
            shard,
            totals: serde_json::to_value(totals(results)).unwrap_or_default(),
            analytic: serde_json::to_value(crate::metrics::analytic(&campaign.vessel.vessel))
                .unwrap_or_default(),
            manoeuvres: campaign.manoeuvres.iter().map(|m| m.name.clone()).collect(),
            cases,
        }
    }

    /// Recomputes `totals` from the cases (after a merge).
    pub fn retotal(&mut self) {
        let mut t = Totals {
            cases: self.cases.len(),
            ..Totals::default()
        };
        for c in &self.cases {
            match case_status(c) {
                "error" => t.errors += 1,
                "fail" => t.fail += 1,
                _ => t.pass += 1,
            }
            for v in c["verdicts"].as_array().into_iter().flatten() {
                match v["status"].as_str() {
                    Some("fail") => t.verdicts_failed += 1,
                    Some("not_reached") => t.verdicts_not_reached += 1,
                    _ => {}
                }
            }
        }
        self.totals = serde_json::to_value(t).unwrap_or_default();
    }

    /// Reads a `results.json`.
    pub fn read(path: &Path) -> Result<Results, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        serde_json::from_str(&text)
            .map_err(|e| format!("{}: not a subsim results.json: {e}", path.display()))
    }
}

/// pass / fail / error of a case record in results.json.
pub fn case_status(c: &serde_json::Value) -> &'static str {
    if matches!(
        c["outcome"]["kind"].as_str(),
        Some("error") | Some("diverged")
    ) {
        return "error";
    }
    if c.get("comparison").is_some_and(|r| r["pass"] != true) {
        return "fail";
    }
    // The same rule as `Verdict::fails_campaign`: an invalid limit fails whatever the severity.
    let failed = c["verdicts"].as_array().into_iter().flatten().any(|v| {
        v["status"] == "invalid_limit"
            || (v["severity"] == "required"
                && matches!(v["status"].as_str(), Some("fail") | Some("not_reached")))
    });
    if failed { "fail" } else { "pass" }
}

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
        let id = c["id"].as_str().unwrap_or("");
        let m = c["manoeuvre"].as_str().unwrap_or("");
        let errored = case_status(c) == "error";
        let verdicts: Vec<Verdict> = c["verdicts"]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(|v| serde_json::from_value(v.clone()).ok())
            .collect();
        if verdicts.is_empty() {
            let outcome = if errored {
                JunitOutcome::Error {
                    message: outcome_text(c),
                }
            } else {
                JunitOutcome::Passed
            };
            report.push(
                m,
                JunitCase {
                    name: format!("{id}: run"),
                    classname: m.to_string(),
                    time_s: 0.0,
                    outcome,
                    system_out: Some(outcome_text(c)),
                },
            );
        }
        if let Some(cmp) = c.get("comparison") {
            let file = cmp["reference_file"].as_str().unwrap_or("");
            let name = format!("{id}: reference {file}");
            let text = comparison_text(cmp);
            let outcome = if errored {
                JunitOutcome::Error {
                    message: outcome_text(c),
                }
            } else if cmp["pass"] == true {
                JunitOutcome::Passed
            } else {
                JunitOutcome::Failed {
                    message: format!("does not match {file}"),
                    text: text.clone(),
                }
            };
            report.push(
                m,
                JunitCase {
                    name,
                    classname: m.to_string(),
                    time_s: 0.0,
                    outcome,
                    system_out: Some(text),
                },
            );
        }
        for v in &verdicts {
            let case = if errored {
                JunitCase::errored(id, m, &v.id, &outcome_text(c), 0.0)
            } else {
                JunitCase::from_verdict(id, m, v, 0.0)
            };
            report.push(m, case);
        }
    }
    report
}

/// One line per compared channel and metric.
fn comparison_text(cmp: &serde_json::Value) -> String {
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

fn outcome_text(c: &serde_json::Value) -> String {
    let o = &c["outcome"];
    match o["kind"].as_str() {
        Some("error") => format!("error: {}", o["message"].as_str().unwrap_or("")),
        Some("diverged") => format!(
            "diverged at t = {} s: {}",
            o["t"].as_f64().unwrap_or(f64::NAN),
            o["reason"].as_str().unwrap_or("")
        ),
        Some(k) => k.replace('_', " "),
        None => String::new(),
    }
}

/// Writes results.json, timings.json and junit.xml into `out`.
pub fn write_all(out: &Path, results: &Results, timings: &Timings) -> Result<(), OutputError> {
    write_json_atomic(out.join("results.json"), results)?;
    write_json_atomic(out.join("timings.json"), timings)?;
    write_junit(out.join("junit.xml"), &junit_report(results))?;
    Ok(())
}

/// Whether any case of `results` errored, and whether any required verdict failed.
pub fn exit_flags(results: &Results) -> (bool, bool) {
    let statuses: Vec<&str> = results.cases.iter().map(case_status).collect();
    (statuses.contains(&"error"), statuses.contains(&"fail"))
}
