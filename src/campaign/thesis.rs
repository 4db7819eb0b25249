//! Reproduction of the thesis's reported figures: every quantity of `thesis_reported.yaml` (the
//! thesis figure, the independent reference implementation's value and the tolerance) against
//! subsim's value for the same manoeuvre of `campaigns/thesis.yaml`.

use serde::Serialize;
use serde_json::Value;

use super::plan::Campaign;
use super::runner::run_in_memory;
use crate::metrics::{MetricValue, named};

/// One quantity of the table.
#[derive(Debug, Clone, Serialize)]
pub struct ThesisRow {
    /// docs/model.md Sec. 14 identifier (`turning_circle`).
    pub manoeuvre: String,
    pub quantity: String,
    /// The thesis's figure (number, list or null).
    pub thesis: Value,
    pub reference: Value,
    pub subsim: Value,
    /// Largest |subsim - reference| (over the list for list quantities); `None` if not reached.
    pub difference: Option<f64>,
    pub tol: f64,
    pub pass: bool,
    /// `false` when the thesis figure is known not to be reached by the model.
    pub reached: bool,
}

/// The campaign manoeuvre name of a docs/model.md identifier (`control_failure` -> `control-failure`).
pub fn manoeuvre_name(id: &str) -> String {
    id.replace('_', "-")
}

/// Compares every quantity of `reported` (the parsed `thesis_reported.yaml`) with the thesis
/// campaign's runs. A manoeuvre the campaign lacks is an error.
pub fn thesis_table(campaign: &Campaign, reported: &Value) -> Result<Vec<ThesisRow>, String> {
    let table = reported
        .as_object()
        .ok_or("thesis_reported: expected a mapping")?;
    let mut rows = Vec::new();
    for (id, quantities) in table {
        let name = manoeuvre_name(id);
        let mi = campaign
            .manoeuvres
            .iter()
            .position(|m| m.name == name)
            .ok_or_else(|| format!("the thesis campaign has no manoeuvre `{name}`"))?;
        let case = campaign
            .cases()
            .find(|c| c.manoeuvre == mi)
            .ok_or_else(|| format!("manoeuvre `{name}` has no case"))?;
        let run = run_in_memory(campaign, &case)?;
        for q in quantities.as_array().into_iter().flatten() {
            let quantity = q["quantity"].as_str().unwrap_or_default().to_string();
            let value = named(&quantity, &run.samples, &run.metrics);
            let tol = q["tol"].as_f64().unwrap_or(0.0);
            let reference = q["reference"].clone();
            let difference = difference(&value, &reference);
            rows.push(ThesisRow {
                manoeuvre: id.clone(),
                quantity,
                thesis: q["thesis"].clone(),
                reference,
                subsim: serde_json::to_value(&value).unwrap_or(Value::Null),
                difference,
                tol,
                pass: difference.is_some_and(|d| d <= tol),
                reached: q["reached"].as_bool().unwrap_or(true),
            });
        }
    }
    Ok(rows)
}

fn difference(value: &MetricValue, reference: &Value) -> Option<f64> {
    match (value, reference) {
        (MetricValue::Number(x), Value::Number(r)) => Some((x - r.as_f64()?).abs()),
        (MetricValue::List(xs), Value::Array(rs)) if xs.len() >= rs.len() => rs
            .iter()
            .zip(xs)
            .map(|(r, x)| r.as_f64().map(|r| (x - r).abs()))
            .try_fold(0.0f64, |acc, d| d.map(|d| acc.max(d))),
        _ => None,
    }
}

/// The table as Markdown.
pub fn markdown(rows: &[ThesisRow]) -> String {
    let show = |v: &Value| match v {
        Value::Null => "–".to_string(),
        Value::Number(n) => trim(n.as_f64().unwrap_or(f64::NAN)),
        Value::Array(a) => format!(
            "[{}]",
            a.iter()
                .map(|x| x.as_f64().map_or("–".into(), trim))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        other => other.to_string(),
    };
    let mut s = String::from(
        "| manoeuvre | quantity | thesis | reference | subsim | difference | tol | |\n|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let note = match (r.pass, r.reached) {
            (true, true) => "ok",
            (true, false) => "ok (thesis figure not reached by the model)",
            (false, _) => "MISS",
        };
        s.push_str(&format!(
            "| {} | `{}` | {} | {} | {} | {} | {} | {} |\n",
            r.manoeuvre,
            r.quantity,
            show(&r.thesis),
            show(&r.reference),
            show(&r.subsim),
            r.difference.map_or("–".into(), |d| format!("{d:.3}")),
            trim(r.tol),
            note
        ));
    }
    s
}

fn trim(x: f64) -> String {
    let s = format!("{x:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}
