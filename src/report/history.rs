//! The trend across runs (`subsim report DIR --history OLD_DIR...`): per requirement id the
//! worst margin of every run, and per key metric its spread over the cases of every run, so
//! that a slow drift is seen before it fails.
//!
//! Rules:
//! - The runs, oldest first: the `--history` folders in the order given (results.json carries
//!   no time of its own; the nightly job passes its dated folders sorted by name), then the
//!   `--baseline` folder when given and not already among them, then this run. A folder given
//!   twice counts once (the first time).
//! - A run's worst margin per requirement is the roll-up's ([`Rollup::worst`], the number the
//!   requirements section shows): a failure without a value (not reached) first, else the
//!   smallest margin of a failing case, else the tightest margin. The line chart joins the runs
//!   with a margin; a run where the requirement was not judged or was not reached has no point
//!   (the table says which).
//! - A worst margin that is a bound (its case's run ended early) reads with the requirement
//!   table's marker and CSS class (`≤ 10 m`, `bound bound-upper`); the line does not run
//!   through it (it breaks there, as at a gap) and an open triangle points the way the full
//!   run's margin lies, as in the sweep plots; a change of the worst margin from or to a bound
//!   reads `bound`, not a signed number.
//! - Key metrics are the metrics the requirements judge, one per (manoeuvre, metric): per run
//!   the median, smallest and largest of the values of the cases that reached it; a value that
//!   is a bound is left out of them (the caption counts it), since it is not the case's value.
//! - Requirements and metrics are listed in this run's roll-up order (failures first), then
//!   those only older runs had.
//! - A history folder whose results.json is missing or unreadable is an error naming the file
//!   (exit 2, as for `--baseline`). The records are read one at a time ([`Results::read_each`]).

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::error::ReportError;
use super::figure::{Figure, diamonds};
use super::record::CaseRecord;
use super::rollup::{Rollup, Worst, WorstMargin};
use crate::campaign::limit::Unit;
use crate::campaign::record::people;
use crate::campaign::results::Results;
use crate::metrics::EarlyValue;
use crate::plot::{LegendPosition, LimitLine, LineChart, LineStyle, Series};

/// Size of a trend chart [px]: two side by side in the print column.
pub const TREND_W: u32 = 380;
pub const TREND_H: u32 = 210;

/// The trend section as the template sees it.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct HistoryView {
    /// Oldest first; this run last.
    pub runs: Vec<RunView>,
    pub rows: Vec<HistoryRow>,
    /// Worst margin over the runs, one per requirement (rows order).
    pub margin_figures: Vec<Figure>,
    /// Median and range over the cases, one per key metric.
    pub metric_figures: Vec<Figure>,
}

/// One run of the trend.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RunView {
    /// 1 for the oldest.
    pub n: usize,
    /// The folder's name.
    pub label: String,
    pub dir: String,
    /// PASS, FAIL or ERROR.
    pub verdict: String,
    pub class: String,
    /// The vessel file's hash, shortened, and whether it differs from the run before.
    pub vessel_sha256: String,
    pub vessel_changed: bool,
    pub current: bool,
}

/// One requirement over the runs.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct HistoryRow {
    pub id: String,
    pub metric: String,
    pub severity: String,
    /// Per run: the worst margin with its unit (`not reached`, `-` when not judged).
    pub cells: Vec<HistoryCell>,
    /// This run's worst margin minus the oldest run's that has one, with its unit (0 when the
    /// two read the same to the digits shown).
    pub change: String,
    /// This run's class (`fail`, `advisory`, `pass`).
    pub class: String,
}

/// One requirement in one run.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct HistoryCell {
    /// The worst margin with its unit, `≤ 10 m` when it is a bound.
    pub text: String,
    /// `fail`, `advisory`, `pass` or empty (not judged).
    pub class: String,
    /// `lower` or `upper` when the worst margin is a bound (the CSS class `bound-...`), else
    /// empty.
    pub bound: String,
    /// The early end that made it a bound (`depth limit at 30.04 s`), else empty.
    pub ended: String,
}

/// What the trend keeps of one run.
struct Run {
    dir: PathBuf,
    head: Results,
    worst: Vec<Worst>,
    metrics: Vec<MetricValues>,
}

/// The values of one key metric in one run.
#[derive(Debug, Clone)]
struct MetricValues {
    manoeuvre: String,
    metric: String,
    unit: Unit,
    values: Vec<f64>,
    /// Values that were bounds (runs that ended early), left out of `values`.
    bounds: usize,
}

impl MetricValues {
    fn key(&self) -> (&str, &str) {
        (&self.manoeuvre, &self.metric)
    }
}

/// Reads one run's results file: its head, its roll-up and its key metric values.
fn read_run(dir: &Path, file: &Path) -> Result<Run, ReportError> {
    let mut rollup = Rollup::default();
    let mut metrics: Vec<MetricValues> = Vec::new();
    let head = Results::read_each(file, &mut |c: CaseRecord| {
        rollup.add(&c);
        for (j, v) in c.verdicts.iter().enumerate() {
            let at = match metrics
                .iter()
                .position(|m| m.key() == (c.manoeuvre.as_str(), v.metric.as_str()))
            {
                Some(i) => i,
                None => {
                    metrics.push(MetricValues {
                        manoeuvre: c.manoeuvre.clone(),
                        metric: v.metric.clone(),
                        unit: v.unit,
                        values: Vec::new(),
                        bounds: 0,
                    });
                    metrics.len() - 1
                }
            };
            // Two requirements on one metric of a case judge the same value: count it once.
            if let Some(x) = v.value.filter(|x| x.is_finite())
                && !c.verdicts[..j].iter().any(|w| w.metric == v.metric)
            {
                // a bound is not the case's value: counted, not used
                match v.bound {
                    Some(EarlyValue::Lower | EarlyValue::Upper) => metrics[at].bounds += 1,
                    _ => metrics[at].values.push(x),
                }
            }
        }
    })?;
    Ok(Run {
        dir: dir.to_path_buf(),
        head,
        worst: rollup.worst(),
        metrics,
    })
}

/// The results file of an output folder (a file is taken as the results file itself).
fn results_of(dir: &Path) -> PathBuf {
    if dir.is_file() {
        dir.to_path_buf()
    } else {
        dir.join("results.json")
    }
}

/// The runs of the trend in order (module doc): `history`, then `baseline` when not among them,
/// then this run (folder `dir`, results file `current`).
pub fn run_order(history: &[PathBuf], baseline: Option<&Path>) -> Vec<PathBuf> {
    let same = |a: &Path, b: &Path| match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    };
    let mut out: Vec<PathBuf> = Vec::new();
    for d in history.iter().map(PathBuf::as_path).chain(baseline) {
        if !out.iter().any(|o| same(o, d)) {
            out.push(d.to_path_buf());
        }
    }
    out
}

/// The trend over `older` (oldest first, [`run_order`]) and this run (folder `dir`, results
/// file `current`).
pub fn history_view(
    older: &[PathBuf],
    dir: &Path,
    current: &Path,
) -> Result<HistoryView, ReportError> {
    let mut runs = Vec::with_capacity(older.len() + 1);
    for d in older {
        runs.push(read_run(d, &results_of(d))?);
    }
    runs.push(read_run(dir, current)?);
    Ok(view(&runs))
}

fn view(runs: &[Run]) -> HistoryView {
    let now = runs.last().expect("this run is always there");
    let run_views = runs
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let (verdict, class) = match r.head.totals.exit_code() {
                0 => ("PASS", "pass"),
                1 => ("FAIL", "fail"),
                _ => ("ERROR", "error"),
            };
            RunView {
                n: i + 1,
                label: r.dir.file_name().map_or_else(
                    || r.dir.display().to_string(),
                    |n| n.to_string_lossy().into_owned(),
                ),
                dir: r.dir.display().to_string(),
                verdict: verdict.into(),
                class: class.into(),
                vessel_sha256: r.head.vessel_sha256.chars().take(12).collect(),
                vessel_changed: i > 0 && runs[i - 1].head.vessel_sha256 != r.head.vessel_sha256,
                current: i + 1 == runs.len(),
            }
        })
        .collect();

    // Requirement ids: this run's roll-up order, then those only older runs judged.
    let mut ids: Vec<&Worst> = now.worst.iter().collect();
    for r in runs.iter().rev().skip(1) {
        for w in &r.worst {
            if !ids.iter().any(|x| x.id == w.id) {
                ids.push(w);
            }
        }
    }
    let mut rows = Vec::new();
    let mut margin_figures = Vec::new();
    for w in ids {
        let per_run: Vec<Option<&Worst>> = runs
            .iter()
            .map(|r| r.worst.iter().find(|x| x.id == w.id))
            .collect();
        rows.push(row(w, &per_run));
        margin_figures.extend(margin_figure(w, &per_run));
    }

    let mut keys: Vec<&MetricValues> = now.metrics.iter().collect();
    for r in runs.iter().rev().skip(1) {
        for m in &r.metrics {
            if !keys.iter().any(|k| k.key() == m.key()) {
                keys.push(m);
            }
        }
    }
    let metric_figures = keys
        .into_iter()
        .filter_map(|k| {
            let per_run: Vec<Option<&MetricValues>> = runs
                .iter()
                .map(|r| r.metrics.iter().find(|m| m.key() == k.key()))
                .collect();
            metric_figure(k, &per_run)
        })
        .collect();
    HistoryView {
        runs: run_views,
        rows,
        margin_figures,
        metric_figures,
    }
}

/// `x` with the unit (none for a dimensionless metric).
fn with_unit(x: f64, unit: Unit) -> String {
    match unit {
        Unit::Dimensionless => people(x),
        u => format!("{} {u}", people(x)),
    }
}

/// The unit as an axis label wants it: `[m]`, `[-]`.
fn bracket(unit: Unit) -> String {
    match unit {
        Unit::Dimensionless => "[-]".into(),
        u => format!("[{u}]"),
    }
}

fn class_of(w: &Worst) -> &'static str {
    match (w.failed > 0, w.advisory) {
        (false, _) => "pass",
        (true, false) => "fail",
        (true, true) => "advisory",
    }
}

fn margin_of(w: &Worst) -> Option<f64> {
    match w.margin {
        WorstMargin::Margin { margin, .. } => Some(margin),
        _ => None,
    }
}

/// What the worst margin is when its case's run ended early (a bound), with that early end.
fn bound_of(w: &Worst) -> Option<(EarlyValue, &str)> {
    match &w.margin {
        WorstMargin::Margin {
            bound: Some((b, ended)),
            ..
        } => Some((*b, ended.as_str())),
        _ => None,
    }
}

fn row(w: &Worst, per_run: &[Option<&Worst>]) -> HistoryRow {
    let cells = per_run
        .iter()
        .map(|x| match x {
            None => HistoryCell {
                text: "-".into(),
                class: String::new(),
                bound: String::new(),
                ended: String::new(),
            },
            Some(x) => HistoryCell {
                text: match (&x.margin, bound_of(x)) {
                    (WorstMargin::Margin { margin, .. }, Some((b, _))) => {
                        format!("{} {}", b.symbol(), with_unit(*margin, x.unit))
                    }
                    (WorstMargin::Margin { margin, .. }, None) => with_unit(*margin, x.unit),
                    (WorstMargin::Unvalued { why, .. }, _) => why.to_string(),
                    (WorstMargin::None, _) => "-".into(),
                },
                class: class_of(x).into(),
                bound: bound_of(x).map_or("", |(b, _)| b.as_str()).into(),
                ended: bound_of(x).map_or("", |(_, e)| e).into(),
            },
        })
        .collect();
    let first = per_run.iter().flatten().find(|x| margin_of(x).is_some());
    let last = per_run.last().copied().flatten();
    let bounded = first.and_then(|x| bound_of(x)).is_some() || last.and_then(bound_of).is_some();
    let change = match (first.and_then(|x| margin_of(x)), last.and_then(margin_of)) {
        // a bound has no exact change (module doc)
        (Some(_), Some(_)) if bounded && per_run.iter().flatten().count() > 1 => "bound".into(),
        // No change when the values read the same (a solver's last digits are not a drift).
        (Some(a), Some(b)) if per_run.iter().flatten().count() > 1 => {
            let d = if with_unit(a, w.unit) == with_unit(b, w.unit) {
                0.0
            } else {
                b - a
            };
            let sign = if d > 0.0 { "+" } else { "" };
            format!("{sign}{}", with_unit(d, w.unit))
        }
        _ => "-".into(),
    };
    HistoryRow {
        id: w.id.clone(),
        metric: w.metric.clone(),
        severity: if w.advisory { "advisory" } else { "required" }.into(),
        cells,
        change,
        class: last.map_or("", class_of).into(),
    }
}

/// x of run `i` (0-based): its number.
fn x_of(i: usize) -> f64 {
    (i + 1) as f64
}

/// Markers at `at`, sized for a trend chart spanning `runs` runs and `y` values.
fn markers(at: &[(f64, f64)], runs: usize, y: (f64, f64)) -> Vec<(f64, f64)> {
    let span = (y.1 - y.0)
        .abs()
        .max(y.1.abs().max(y.0.abs()) * 0.1)
        .max(1e-9);
    diamonds(at, (0.012 * runs.max(2) as f64, 0.03 * span))
}

fn finite_span(points: &[(f64, f64)]) -> (f64, f64) {
    super::figure::span(points.iter().map(|p| p.1))
}

fn chart(title: String, y_label: String, runs: usize) -> LineChart {
    let mut c = LineChart::new(title, "run (1 = oldest) [-]", y_label);
    c.x_range = Some((0.7, runs as f64 + 0.3));
    c.legend = LegendPosition::Hidden;
    c
}

fn small(chart: &LineChart, caption: String) -> Option<Figure> {
    let svg = chart.to_svg(TREND_W, TREND_H).ok()?;
    Some(Figure {
        title: chart.title.clone(),
        caption,
        svg,
        width: TREND_W,
        height: TREND_H,
    })
}

/// The worst margin of requirement `w` over the runs, with the limit (margin 0).
fn margin_figure(w: &Worst, per_run: &[Option<&Worst>]) -> Option<Figure> {
    let (c, caption) = margin_chart(w, per_run)?;
    small(&c, caption)
}

/// The chart and caption of [`margin_figure`]; `None` when no run has a margin.
fn margin_chart(w: &Worst, per_run: &[Option<&Worst>]) -> Option<(LineChart, String)> {
    let points: Vec<(f64, f64)> = per_run
        .iter()
        .enumerate()
        .map(|(i, x)| (x_of(i), x.and_then(margin_of).unwrap_or(f64::NAN)))
        .collect();
    if points.iter().all(|p| !p.1.is_finite()) {
        return None;
    }
    let n = per_run.len();
    let (lo, hi) = finite_span(&points);
    let y = (lo.min(0.0), hi.max(0.0));
    let mut c = chart(
        format!("{}: worst margin", w.id),
        format!("margin {}", bracket(w.unit)),
        n,
    );
    // A bound is not a value of the line: it breaks there and gets an open triangle.
    let bound_at = |i: usize| per_run[i].and_then(bound_of).map(|(b, _)| b);
    let line: Vec<(f64, f64)> = points
        .iter()
        .enumerate()
        .map(|(i, &(x, m))| (x, if bound_at(i).is_some() { f64::NAN } else { m }))
        .collect();
    let valued: Vec<(f64, f64)> = line.iter().copied().filter(|p| p.1.is_finite()).collect();
    c.series.push(Series::new("worst margin", line));
    c.series.push(Series::new("", markers(&valued, n, y)));
    let mut bounds = 0;
    for b in [EarlyValue::Lower, EarlyValue::Upper] {
        let at: Vec<(f64, f64)> = points
            .iter()
            .enumerate()
            .filter(|&(i, p)| bound_at(i) == Some(b) && p.1.is_finite())
            .map(|(_, p)| *p)
            .collect();
        if !at.is_empty() {
            bounds += at.len();
            c.series
                .push(Series::new("", bound_marks(&at, n, y, b)).with_colour(6));
        }
    }
    c.y_limits.push(LimitLine::new(0.0, "limit"));
    let missing: Vec<String> = per_run
        .iter()
        .enumerate()
        .filter(|(_, x)| x.and_then(margin_of).is_none())
        .map(|(i, x)| match x.map(|x| &x.margin) {
            Some(WorstMargin::Unvalued { why, .. }) => format!("run {}: {why}", i + 1),
            _ => format!("run {}: not judged", i + 1),
        })
        .collect();
    let bound_note = if bounds > 0 {
        format!(
            " {bounds} open triangle(s): a margin of a run that ended early, a bound pointing \
             the way the full run's margin lies, not joined by the line."
        )
    } else {
        String::new()
    };
    let caption = format!(
        "{} ({}, {}): the smallest margin over the cases of each run; below 0 it fails.{}{bound_note}",
        w.id,
        w.metric,
        if w.advisory { "advisory" } else { "required" },
        if missing.is_empty() {
            String::new()
        } else {
            format!(" No point: {}.", missing.join(", "))
        }
    );
    Some((c, caption))
}

/// Open triangles at `at` pointing the way of `bound` ([`super::sweep::triangles`]), sized
/// like the [`markers`] of a chart over `runs` runs and `y` values, a little larger.
fn bound_marks(
    at: &[(f64, f64)],
    runs: usize,
    y: (f64, f64),
    bound: EarlyValue,
) -> Vec<(f64, f64)> {
    let span = (y.1 - y.0)
        .abs()
        .max(y.1.abs().max(y.0.abs()) * 0.1)
        .max(1e-9);
    super::sweep::triangles(at, (0.02 * runs.max(2) as f64, 0.05 * span), bound)
}

/// The median, smallest and largest value of a key metric over the cases of each run.
fn metric_figure(k: &MetricValues, per_run: &[Option<&MetricValues>]) -> Option<Figure> {
    let n = per_run.len();
    let stats: Vec<Option<(f64, f64, f64, usize)>> = per_run
        .iter()
        .map(|m| {
            let mut v = (*m)?.values.clone();
            if v.is_empty() {
                return None;
            }
            v.sort_by(f64::total_cmp);
            let mid = v.len() / 2;
            let median = if v.len() % 2 == 1 {
                v[mid]
            } else {
                0.5 * (v[mid - 1] + v[mid])
            };
            Some((v[0], median, v[v.len() - 1], v.len()))
        })
        .collect();
    if stats.iter().all(Option::is_none) {
        return None;
    }
    let pick = |f: fn(&(f64, f64, f64, usize)) -> f64| -> Vec<(f64, f64)> {
        stats
            .iter()
            .enumerate()
            .map(|(i, s)| (x_of(i), s.as_ref().map_or(f64::NAN, f)))
            .collect()
    };
    let (lows, medians, highs) = (pick(|s| s.0), pick(|s| s.1), pick(|s| s.2));
    let (lo, _) = finite_span(&lows);
    let (_, hi) = finite_span(&highs);
    let mut c = chart(
        format!("{}: {}", k.manoeuvre, k.metric),
        format!("{} {}", k.metric, bracket(k.unit)),
        n,
    );
    let valued: Vec<(f64, f64)> = medians
        .iter()
        .copied()
        .filter(|p| p.1.is_finite())
        .collect();
    c.series.push(
        Series::new("smallest", lows)
            .with_style(LineStyle::Dashed)
            .with_colour(5),
    );
    c.series.push(
        Series::new("largest", highs)
            .with_style(LineStyle::Dashed)
            .with_colour(5),
    );
    c.series.push(Series::new("median", medians));
    c.series
        .push(Series::new("", markers(&valued, n, (lo, hi))));
    let bounds: usize = per_run.iter().flatten().map(|m| m.bounds).sum();
    let left_out = if bounds > 0 {
        format!(
            "; {bounds} value(s) of runs that ended early are bounds, not the cases' values, and \
             are left out"
        )
    } else {
        String::new()
    };
    let last = stats.last().copied().flatten().map_or(
        "not reached in this run".to_string(),
        |(lo, med, hi, count)| {
            format!(
                "this run: median {}, {} to {} over {count} case(s)",
                with_unit(med, k.unit),
                with_unit(lo, k.unit),
                with_unit(hi, k.unit)
            )
        },
    );
    let caption = format!(
        "{} of {}: median (solid, marked) and range over the cases that reached it (dashed); {last}{left_out}.",
        k.metric, k.manoeuvre
    );
    small(&c, caption)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::{Value, json};

    /// A results file with one turning case per tactical diameter in `diameters` (limit 300 m,
    /// `None`: not reached) and the vessel hash `sha`.
    fn write(dir: &Path, sha: &str, diameters: &[Option<f64>]) {
        let cases: Vec<Value> = diameters
            .iter()
            .enumerate()
            .map(|(i, d)| {
                let (status, margin) = match d {
                    Some(d) if *d <= 300.0 => ("pass", Some(300.0 - d)),
                    Some(d) => ("fail", Some(300.0 - d)),
                    None => ("not_reached", None),
                };
                json!({"index": i, "id": format!("turn-{i}"), "manoeuvre": "turn",
                    "kind": "turning_circle", "outcome": {"kind": "completed"},
                    "verdicts": [{"id": "REQ-TD", "metric": "tactical_diameter_m", "unit": "m",
                        "value": d, "limit": {"op": "<=", "value": 300.0}, "limit_text": "<= 300 m",
                        "margin": margin, "status": status, "severity": "required"}]})
            })
            .collect();
        let failed = cases
            .iter()
            .filter(|c| c["verdicts"][0]["status"] != "pass")
            .count();
        let r = json!({"subsim_version": "0.1.0", "campaign": "c", "campaign_file": "c.yaml",
            "campaign_sha256": "11", "vessel": "v", "vessel_file": "v.yaml", "vessel_sha256": sha,
            "total_cases": cases.len(), "shard": null,
            "totals": {"cases": cases.len(), "pass": cases.len() - failed, "fail": failed,
                "errors": 0},
            "manoeuvres": ["turn"], "cases": cases});
        std::fs::create_dir_all(dir).unwrap();
        std::fs::write(dir.join("results.json"), r.to_string()).unwrap();
    }

    #[test]
    fn the_worst_margin_and_the_metric_spread_of_every_run() {
        let root = std::env::temp_dir().join(format!("subsim-history-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let (a, b, now) = (root.join("night-1"), root.join("night-2"), root.join("now"));
        write(&a, "aaaa", &[Some(200.0), Some(220.0), Some(210.0)]);
        write(&b, "aaaa", &[Some(250.0), None, Some(240.0)]);
        write(&now, "bbbb", &[Some(290.0), Some(310.0), Some(280.0)]);
        let (same_a, same_b) = (root.join("same-1"), root.join("same-2"));
        write(&same_a, "aaaa", &[Some(200.0)]);
        write(&same_b, "aaaa", &[Some(200.0 + 1e-9)]);
        let older = run_order(std::slice::from_ref(&a), Some(&b));
        assert_eq!(older, [a.clone(), b.clone()]);
        // The baseline given again as history counts once.
        assert_eq!(run_order(&[a.clone(), b.clone()], Some(&b)).len(), 2);
        let v = history_view(&older, &now, &now.join("results.json")).unwrap();
        let same = history_view(&[same_a], &same_b, &same_b.join("results.json")).unwrap();
        std::fs::remove_dir_all(&root).unwrap();
        assert_eq!(same.rows[0].change, "0 m", "the last digits are no drift");

        let labels: Vec<&str> = v.runs.iter().map(|r| r.label.as_str()).collect();
        assert_eq!(labels, ["night-1", "night-2", "now"]);
        let verdicts: Vec<&str> = v.runs.iter().map(|r| r.verdict.as_str()).collect();
        assert_eq!(verdicts, ["PASS", "FAIL", "FAIL"]);
        assert!(v.runs[2].vessel_changed && !v.runs[1].vessel_changed && v.runs[2].current);
        assert_eq!(v.rows.len(), 1);
        let cells: Vec<&str> = v.rows[0].cells.iter().map(|c| c.text.as_str()).collect();
        // 300 - 220; not reached outranks a margin; 300 - 310.
        assert_eq!(cells, ["80 m", "not reached", "-10 m"]);
        assert_eq!(v.rows[0].change, "-90 m");
        assert_eq!(v.rows[0].class, "fail");
        assert_eq!(v.margin_figures.len(), 1);
        assert!(v.margin_figures[0].svg.starts_with("<svg"));
        assert!(v.margin_figures[0].caption.contains("run 2: not reached"));
        assert_eq!(v.metric_figures.len(), 1);
        let cap = &v.metric_figures[0].caption;
        assert!(
            cap.contains("this run: median 290 m, 280 m to 310 m over 3 case(s)"),
            "{cap}"
        );
    }

    #[test]
    fn a_bound_worst_margin_is_marked_and_the_trend_line_does_not_run_through_it() {
        let root = std::env::temp_dir().join(format!("subsim-history-b-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let runs: Vec<PathBuf> = (1..=3).map(|i| root.join(format!("night-{i}"))).collect();
        for (dir, d) in runs.iter().zip([200.0, 230.0, 250.0]) {
            write(dir, "aaaa", &[Some(d), Some(100.0)]);
        }
        // Night 2's worst case stopped at the depth limit: at most 230 m (an upper bound, a
        // shallowest point say), so it passes `<= 300 m` and its margin is at least 70 m.
        let file = runs[1].join("results.json");
        let mut r: Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
        let v = &mut r["cases"][0]["verdicts"][0];
        v["bound"] = json!("upper");
        v["ended"] = json!({"kind": "depth_limit", "t": 30.0});
        r["cases"][0]["outcome"] = json!({"kind": "depth_limit", "t": 30.0});
        std::fs::write(&file, r.to_string()).unwrap();
        let v = history_view(&runs[..2], &runs[2], &runs[2].join("results.json")).unwrap();
        let bound_run = read_run(&runs[1], &file).unwrap();
        let exact = read_run(&runs[0], &runs[0].join("results.json")).unwrap();
        std::fs::remove_dir_all(&root).unwrap();

        let cells: Vec<(&str, &str)> = v.rows[0]
            .cells
            .iter()
            .map(|c| (c.text.as_str(), c.bound.as_str()))
            .collect();
        assert_eq!(cells, [("100 m", ""), ("≥ 70 m", "lower"), ("50 m", "")]);
        assert_eq!(v.rows[0].cells[1].ended, "depth limit at 30 s");
        assert_eq!(v.rows[0].change, "-50 m", "exact at both ends");
        assert!(
            v.margin_figures[0].caption.contains("1 open triangle(s)"),
            "{}",
            v.margin_figures[0].caption
        );
        // The key metric's spread leaves the bound out (night 2: only the 100 m case).
        assert!(
            v.metric_figures[0]
                .caption
                .contains("1 value(s) of runs that ended early")
        );

        // The line breaks at the bound: its point is NaN, a triangle marks it.
        let w = (&exact.worst[0], &bound_run.worst[0]);
        let (chart, _) = margin_chart(w.0, &[Some(w.0), Some(w.1)]).unwrap();
        let line = &chart.series[0].points;
        assert!(line[0].1.is_finite() && line[1].1.is_nan(), "{line:?}");
        assert_eq!(
            chart.series.len(),
            3,
            "the line, its diamonds, one triangle"
        );
        // a change from an exact margin to a bound reads `bound`
        let r = row(w.0, &[Some(w.0), Some(w.1)]);
        assert_eq!(r.change, "bound");
    }

    #[test]
    fn a_missing_history_folder_is_an_error_naming_it() {
        let e = history_view(
            &[PathBuf::from("/nonexistent/night-1")],
            Path::new("/nonexistent"),
            Path::new("/nonexistent/results.json"),
        )
        .unwrap_err();
        assert!(matches!(e, ReportError::Results(_)));
        assert!(
            e.to_string().contains("/nonexistent/night-1/results.json"),
            "{e}"
        );
    }
}
