//! The "Uncertainty" section, from the `uncertainty` records of results.json and the per-sample
//! CSV files (`uncertainty/<case id>.csv`) alone (no record: no section): per requirement, the
//! case with the lowest lower bound of P(pass), the metric's empirical CDF over its samples
//! with the limit and P(pass), and a tornado chart of the coefficients that drive it (Spearman's
//! rank correlation, the largest first); a table of every case and requirement; and for the
//! cover, the requirements whose lower bound is below their probability target (below 0.95
//! when none is given).

use std::path::Path;

use serde::Serialize;

use super::figures::{Figure, SWEEP_H, render};
use crate::campaign::record::{CaseRecord, people};
use crate::campaign::uncertainty::record::{
    MetricSensitivity, RequirementProbability, UncertaintyRecord, csv_path,
};
use crate::campaign::uncertainty::sensitivity::Interval;
use crate::plot::{Area, LegendPosition, LimitLine, LineChart, Series};

/// The target the cover uses when a requirement gives none.
pub const DEFAULT_TARGET: f64 = 0.95;

/// Bars of a tornado chart.
const TORNADO_BARS: usize = 8;

/// The section as the template sees it.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct UncertaintyView {
    /// E.g. `200 samples (lhs, seed 2015) of 98 coefficients, confidence 95 %`.
    pub summary: String,
    pub figures: Vec<Figure>,
    pub rows: Vec<UncertaintyRow>,
    /// For the cover: `REQ-TURN-01 on <case>: P(pass) >= 0.91 (0.95) below 0.95`.
    pub below: Vec<String>,
    pub notes: Vec<String>,
}

/// One case and requirement.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct UncertaintyRow {
    pub case: String,
    pub requirement: String,
    pub metric: String,
    pub p_pass: String,
    pub p_lower: String,
    pub target: String,
    pub spread: String,
    pub drivers: String,
    pub class: String,
}

fn unit_of(metric: &str) -> &str {
    metric.rsplit('_').next().unwrap_or("")
}

/// The view of the cases' uncertainty records, `None` when no case has one.
pub fn uncertainty_view(dir: &Path, cases: &[CaseRecord]) -> Option<UncertaintyView> {
    let with: Vec<(&CaseRecord, &UncertaintyRecord)> = cases
        .iter()
        .filter_map(|c| c.uncertainty.as_deref().map(|u| (c, u)))
        .filter(|(_, u)| u.sample.is_none())
        .collect();
    let (_, first) = with.first()?;
    let summary = format!(
        "{} samples ({}, seed {}) of {} coefficients, confidence {} %, {} case(s)",
        first.samples,
        first.method.as_str(),
        first.seed,
        first.coefficients.len(),
        people(100.0 * first.confidence),
        with.len()
    );
    let mut rows = Vec::new();
    let mut below = Vec::new();
    // per requirement id, the case with the lowest lower bound
    let mut worst: Vec<(&CaseRecord, &UncertaintyRecord, &RequirementProbability)> = Vec::new();
    for &(c, u) in &with {
        for p in &u.requirements {
            let target = p.target.unwrap_or(DEFAULT_TARGET);
            let short = p.p_lower < target;
            let drivers = u
                .sensitivity
                .iter()
                .find(|s| s.metric == p.metric)
                .map(drivers)
                .unwrap_or_default();
            let unit = unit_of(&p.metric);
            rows.push(UncertaintyRow {
                case: c.id.clone(),
                requirement: p.id.clone(),
                metric: p.metric.clone(),
                p_pass: format!("{:.3}", p.p_pass),
                p_lower: format!("{:.3}", p.p_lower),
                target: p.target.map_or("-".into(), |t| format!(">= {t}")),
                spread: p.spread.map_or("not reached".into(), |s| {
                    format!(
                        "{} / {} / {} {unit}",
                        people(s.p5),
                        people(s.p50),
                        people(s.p95)
                    )
                }),
                drivers: drivers.clone(),
                class: if short { "fail".into() } else { "pass".into() },
            });
            if short {
                below.push(format!(
                    "{} on {}: P(pass) >= {:.3} (point {:.3}) below {}{}",
                    p.id,
                    c.id,
                    p.p_lower,
                    p.p_pass,
                    target,
                    if drivers.is_empty() {
                        String::new()
                    } else {
                        format!("; driven by {drivers}")
                    }
                ));
            }
            match worst.iter_mut().find(|(_, _, w)| w.id == p.id) {
                Some(slot) if p.p_lower < slot.2.p_lower => *slot = (c, u, p),
                Some(_) => {}
                None => worst.push((c, u, p)),
            }
        }
    }
    let mut figures = Vec::new();
    let mut notes = Vec::new();
    for (c, u, p) in worst {
        match cdf_figure(dir, c, p) {
            Ok(Some(f)) => figures.push(f),
            Ok(None) => {}
            Err(e) => notes.push(e),
        }
        if let Some(f) = tornado(u, p) {
            figures.push(f);
        }
    }
    Some(UncertaintyView {
        summary,
        figures,
        rows,
        below,
        notes,
    })
}

/// The three strongest drivers of a metric: Spearman's rank correlation, and with `method:
/// sobol` the first-order and total indices with their bootstrap intervals, ranked by total.
fn drivers(s: &MetricSensitivity) -> String {
    if s.sobol.is_empty() {
        return s
            .ranking
            .iter()
            .take(3)
            .map(|r| format!("{} ({:+.2})", short_key(&r.coefficient), r.spearman))
            .collect::<Vec<_>>()
            .join(", ");
    }
    let interval = |i: &Interval| format!("{:.2} [{:.2}, {:.2}]", i.value, i.lo, i.hi);
    s.sobol
        .iter()
        .take(3)
        .map(|x| {
            format!(
                "{} (S1 {}, ST {})",
                short_key(&x.coefficient),
                interval(&x.first),
                interval(&x.total)
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// `hydrodynamics.N_r` -> `N_r`; other sections keep their name.
fn short_key(key: &str) -> &str {
    key.strip_prefix("hydrodynamics.").unwrap_or(key)
}

/// The empirical CDF of requirement `p`'s metric over the samples of case `c` (from its CSV),
/// with the limit as vertical lines.
fn cdf_figure(
    dir: &Path,
    c: &CaseRecord,
    p: &RequirementProbability,
) -> Result<Option<Figure>, String> {
    let path = csv_path(dir, &c.id);
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Err(format!(
            "{}: no per-sample file for the CDF",
            path.display()
        ));
    };
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let name = format!("{}:{}", p.id, p.metric);
    let Some(col) = header.iter().position(|h| *h == name) else {
        return Err(format!("{}: no column {name}", path.display()));
    };
    let mut values: Vec<f64> = lines
        .filter_map(|l| l.split(',').nth(col)?.parse::<f64>().ok())
        .collect();
    if values.is_empty() {
        return Ok(None);
    }
    values.sort_by(f64::total_cmp);
    let n = p.samples.max(values.len()) as f64;
    let points: Vec<(f64, f64)> = values
        .iter()
        .enumerate()
        .map(|(i, v)| (*v, (i + 1) as f64 / n))
        .collect();
    let unit = unit_of(&p.metric);
    let mut chart = LineChart::new(
        format!("{} on {}: CDF of {}", p.id, c.id, p.metric),
        format!("{} [{unit}]", p.metric),
        "fraction of samples [-]",
    )
    .with_series(Series::new(format!("{} samples", values.len()), points));
    chart.y_range = Some((0.0, 1.0));
    chart.legend = LegendPosition::LowerRight;
    if let Some(v) = c.verdicts.iter().find(|v| v.id == p.id)
        && let Some(bound) = &v.limit
        && let Ok(b) = serde_json::to_value(bound)
    {
        for key in ["value", "low", "high"] {
            if let Some(x) = b.get(key).and_then(serde_json::Value::as_f64) {
                chart
                    .x_limits
                    .push(LimitLine::new(x, format!("limit {}", v.limit_text)));
            }
        }
    }
    let caption = format!(
        "P(pass) = {:.3}, lower bound {:.3}{}; {} of {} samples reached the metric",
        p.p_pass,
        p.p_lower,
        p.target
            .map_or(String::new(), |t| format!(", target >= {t}")),
        values.len(),
        p.samples
    );
    render(&chart, SWEEP_H, caption).map(Some)
}

/// The tornado chart of the rank correlations of requirement `p`'s metric: one bar per
/// coefficient, named on the y axis, the strongest on top; the caption gives the values.
fn tornado(u: &UncertaintyRecord, p: &RequirementProbability) -> Option<Figure> {
    let s = u.sensitivity.iter().find(|s| s.metric == p.metric)?;
    let bars: Vec<_> = s.ranking.iter().take(TORNADO_BARS).collect();
    if bars.is_empty() {
        return None;
    }
    let mut chart = LineChart::new(
        format!("{}: what drives {}", p.id, p.metric),
        "Spearman's rank correlation [-]",
        "coefficient (strongest on top)",
    );
    let k = bars.len() as f64;
    for (i, b) in bars.iter().enumerate() {
        let y = k - i as f64;
        let x = b.spearman;
        chart.areas.push(Area {
            points: vec![
                (0.0, y - 0.35),
                (x, y - 0.35),
                (x, y + 0.35),
                (0.0, y + 0.35),
            ],
            colour: if x >= 0.0 { 0 } else { 1 },
        });
        chart
            .y_categories
            .push((y, short_key(&b.coefficient).to_string()));
    }
    chart.x_range = Some((-1.0, 1.0));
    chart.y_range = Some((0.4, k + 0.6));
    chart.x_limits.push(LimitLine::new(0.0, ""));
    chart.legend = LegendPosition::Hidden;
    let caption = bars
        .iter()
        .enumerate()
        .map(|(i, b)| {
            format!(
                "{} {} ({:+.2})",
                i + 1,
                short_key(&b.coefficient),
                b.spearman
            )
        })
        .collect::<Vec<_>>()
        .join(", ");
    render(&chart, SWEEP_H, caption).ok()
}
