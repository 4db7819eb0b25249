//! The hook for reference comparisons: a case of `results.json` may carry a `comparison` field,
//! written by the comparison stage (`src/compare/`):
//!
//! ```json
//! {"reference_file": "reference/turn.csv", "pass": true,
//!  "channels": [{"channel": "psi_deg", "unit": "deg", "max_abs_error": 0.1, "rms_error": 0.05,
//!                "worst_t_s": 120.0, "tolerance": 0.5, "pass": true}],
//!  "overlays": [{"channel": "psi_deg"}]}
//! ```
//!
//! Every compared case becomes a [`ComparisonView`] in [`Report::comparisons`]: a table of the
//! channel errors, a table of the metric comparisons, the largest error as a share of its
//! tolerance (for the cover's line, [`super::comparison_summary`]), the discrepancy
//! localisation's ranking when the campaign asked for one ([`super::comparison_localise`]), the
//! track over the reference's track where the section draws a track
//! ([`super::comparison_track`]), and per overlay channel (by default every compared channel) a
//! plot of the case trace against the reference file (a relative path is tried from the working
//! folder, then from the output folder) followed, for a compared channel, by its error against
//! time with the tolerance band ([`super::comparison_error`]).
//! A record that does not parse or a reference that cannot be read is a note, not a failure.
//!
//! [`Report::comparisons`]: super::model::Report::comparisons

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::comparison_localise::LocalisationView;
use super::figures::{Figure, MAX_POINTS, render};
use super::record::{CaseRecord, CaseView, num};
use crate::campaign::limit::Unit;
use crate::metrics::Metrics;
use crate::physics::channels::{CHANNELS, Channel};
use crate::physics::sample::Sample;
use crate::plot::{LineChart, LineStyle, Series, decimate};

/// A case's `comparison` field.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default)]
pub struct ComparisonRecord {
    pub reference_file: String,
    pub pass: Option<bool>,
    pub channels: Vec<ChannelRecord>,
    pub metrics: Vec<MetricRecord>,
    pub overlays: Vec<OverlayRecord>,
}

/// One metric compared with the reference's (`reference:` `metrics:` of the campaign).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default)]
pub struct MetricRecord {
    pub name: String,
    pub subsim: Option<f64>,
    pub reference: Option<f64>,
    /// subsim - reference, in the metric's unit.
    pub error: Option<f64>,
    pub tolerance: Option<f64>,
    pub pass: Option<bool>,
}

/// The error of one channel against the reference.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default)]
pub struct ChannelRecord {
    pub channel: String,
    pub unit: String,
    pub max_abs_error: Option<f64>,
    pub rms_error: Option<f64>,
    pub worst_t_s: Option<f64>,
    /// A number, or the comparison stage's `{kind: band, abs}` / `{kind: tube, dy, dt}`.
    pub tolerance: Option<serde_json::Value>,
    pub pass: Option<bool>,
}

/// A tolerance as the table shows it: `0.5`, `±0.5` (band) or `±0.25, ±1 s` (tube).
fn tolerance_text(t: Option<&serde_json::Value>) -> String {
    let f = |v: &serde_json::Value| v.as_f64().map_or("-".to_string(), num);
    match t {
        None => "-".into(),
        Some(v) if v.is_number() => f(v),
        Some(v) => match v["kind"].as_str() {
            Some("band") => format!("±{}", f(&v["abs"])),
            Some("tube") => format!("±{}, ±{} s", f(&v["dy"]), f(&v["dt"])),
            _ => v.to_string(),
        },
    }
}

/// A channel to overlay (other fields are ignored).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default)]
pub struct OverlayRecord {
    pub channel: String,
}

/// One compared case, as the template shows it.
#[derive(Debug, Clone, Serialize)]
pub struct ComparisonView {
    pub case: String,
    pub manoeuvre: String,
    pub reference_file: String,
    pub verdict: String,
    pub class: String,
    pub channels: Vec<ChannelRow>,
    pub metrics: Vec<MetricRow>,
    pub figures: Vec<Figure>,
    pub notes: Vec<String>,
    /// The discrepancy localisation, when the campaign asked for one.
    pub localisation: Option<LocalisationView>,
    /// The channel or metric whose error is the largest share of its tolerance.
    pub worst: Option<ToleranceShare>,
}

/// A compared channel's largest |error|, or a metric's |error|, as a share of its tolerance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToleranceShare {
    /// The channel or metric name, as the campaign writes it.
    pub what: String,
    /// |error| / tolerance (1 is on the limit).
    pub share: f64,
    /// The share for people (`0.31`).
    pub share_text: String,
}

/// The largest of the channels' and metrics' shares of their tolerances, the first on ties. A
/// tube tolerance is left out: it also allows a time shift, so its largest |error| against the
/// tube's height says nothing about the verdict; a metric not reached has no error to share.
fn worst_share(record: &ComparisonRecord) -> Option<ToleranceShare> {
    let channels = record.channels.iter().filter_map(|c| {
        let tol = match c.tolerance.as_ref()? {
            v if v.is_number() => v.as_f64(),
            v if v["kind"] == "band" => v["abs"].as_f64(),
            _ => None,
        }?;
        Some((c.channel.as_str(), c.max_abs_error? / tol))
    });
    let metrics = record
        .metrics
        .iter()
        .filter_map(|m| Some((m.name.as_str(), m.error?.abs() / m.tolerance?)));
    channels.chain(metrics).filter(|(_, s)| s.is_finite()).fold(
        None,
        |worst: Option<ToleranceShare>, (what, share)| match worst {
            Some(w) if w.share >= share => Some(w),
            _ => Some(ToleranceShare {
                what: what.to_string(),
                share,
                share_text: num(share),
            }),
        },
    )
}

/// One row of the channel table.
#[derive(Debug, Clone, Serialize)]
pub struct ChannelRow {
    pub channel: String,
    pub unit: String,
    pub max_abs_error: String,
    pub rms_error: String,
    pub worst_t_s: String,
    pub tolerance: String,
    pub verdict: String,
    pub class: String,
}

/// One row of the metric table: value, reference, difference and tolerance, each with the
/// metric's unit.
#[derive(Debug, Clone, Serialize)]
pub struct MetricRow {
    pub metric: String,
    pub subsim: String,
    pub reference: String,
    pub difference: String,
    pub tolerance: String,
    pub verdict: String,
    pub class: String,
}

impl MetricRow {
    fn of(m: &MetricRecord) -> MetricRow {
        let unit = Unit::of_metric(&m.name).symbol();
        let with_unit = |x: Option<f64>| match (x, unit) {
            (None, _) => "not reached".to_string(),
            (Some(x), "-") => num(x),
            (Some(x), u) => format!("{} {u}", num(x)),
        };
        let (verdict, class) = verdict(m.pass);
        MetricRow {
            metric: m.name.clone(),
            subsim: with_unit(m.subsim),
            reference: with_unit(m.reference),
            difference: m.error.map_or("-".into(), |e| with_unit(Some(e))),
            tolerance: m
                .tolerance
                .map_or("-".into(), |t| format!("±{}", with_unit(Some(t)))),
            verdict,
            class,
        }
    }
}

fn verdict(pass: Option<bool>) -> (String, String) {
    match pass {
        Some(true) => ("PASS".into(), "pass".into()),
        Some(false) => ("FAIL".into(), "fail".into()),
        None => ("-".into(), "advisory".into()),
    }
}

/// The comparison view of `case`, if it was compared.
pub fn view(dir: &Path, case: &CaseRecord) -> Option<ComparisonView> {
    let field = case.comparison.as_ref().filter(|v| !v.is_null())?;
    let mut notes = Vec::new();
    let record: ComparisonRecord = match serde_json::from_value(field.clone()) {
        Ok(r) => r,
        Err(e) => {
            notes.push(format!("{}: comparison record unreadable: {e}", case.id));
            ComparisonRecord::default()
        }
    };
    let (v, class) = verdict(record.pass);
    let channels = record
        .channels
        .iter()
        .map(|c| {
            let (v, class) = verdict(c.pass);
            let n = |x: Option<f64>| x.map_or("-".to_string(), num);
            ChannelRow {
                channel: c.channel.clone(),
                unit: c.unit.clone(),
                max_abs_error: n(c.max_abs_error),
                rms_error: n(c.rms_error),
                worst_t_s: n(c.worst_t_s),
                tolerance: tolerance_text(c.tolerance.as_ref()),
                verdict: v,
                class,
            }
        })
        .collect();
    let metrics = record.metrics.iter().map(MetricRow::of).collect();
    let mut figures = Vec::new();
    // Without an explicit list, overlay every compared channel.
    let mut record = record;
    if record.overlays.is_empty() {
        record.overlays = record
            .channels
            .iter()
            .map(|c| OverlayRecord {
                channel: c.channel.clone(),
            })
            .collect();
    }
    if !record.overlays.is_empty() || !record.metrics.is_empty() {
        match overlays(dir, case, &record, &mut notes) {
            Ok(f) => figures = f,
            Err(e) => notes.push(e),
        }
    }
    let localisation = match super::comparison_localise::view(case) {
        Some(Ok(l)) => Some(l),
        Some(Err(note)) => {
            notes.push(note);
            None
        }
        None => None,
    };
    Some(ComparisonView {
        worst: worst_share(&record),
        localisation,
        case: case.id.clone(),
        manoeuvre: case.manoeuvre.clone(),
        reference_file: super::signs::tidy_path(&record.reference_file),
        verdict: v,
        class,
        channels,
        metrics,
        figures,
        notes,
    })
}

/// The trace channel named `name` (`psi_deg`, or just `psi`).
fn channel(name: &str) -> Option<&'static Channel> {
    Channel::by_name(name).or_else(|| {
        CHANNELS
            .iter()
            .find(|c| c.name.split('_').next() == Some(name))
    })
}

fn resolve(dir: &Path, file: &str) -> PathBuf {
    let p = PathBuf::from(file);
    if p.is_absolute() || p.exists() {
        p
    } else {
        dir.join(p)
    }
}

/// The figures of a compared case: its track over the reference's (where the section draws a
/// track; a missing position is a note in `notes`), then per overlay channel the two curves
/// and, for a compared channel, its error against time.
fn overlays(
    dir: &Path,
    case: &CaseRecord,
    record: &ComparisonRecord,
    notes: &mut Vec<String>,
) -> Result<Vec<Figure>, String> {
    let ours = case.trace(dir)?;
    let path = resolve(dir, &record.reference_file);
    // Legacy matrix or trace.csv layout, read as the comparison stage read it.
    let series = crate::compare::read_reference(&path, None)
        .map_err(|e| format!("{}: reference unreadable: {e}", case.id))?;
    let reference = crate::campaign::reference::reference_samples(&series);
    let file = super::signs::tidy_path(&record.reference_file);
    let mut figures = Vec::new();
    let reference_metrics = record.metrics.iter().fold(Metrics::default(), |mut m, r| {
        if let Some(v) = r.reference {
            m.insert(r.name.clone(), v);
        }
        m
    });
    match super::comparison_track::track_overlay(
        case,
        reference_metrics,
        &ours,
        &series,
        &reference,
        &file,
    ) {
        Some(Ok(f)) => figures.push(f),
        Some(Err(note)) => notes.push(note),
        None => {}
    }
    for o in &record.overlays {
        let Some(ch) = channel(&o.channel) else {
            return Err(format!("{}: no trace channel `{}`", case.id, o.channel));
        };
        let pts = |s: &[Sample]| {
            let p: Vec<(f64, f64)> = s.iter().map(|s| (s.t, ch.value(s))).collect();
            decimate(&p, MAX_POINTS)
        };
        let chart = LineChart::new(
            format!("{}: {} against the reference", case.id, ch.name),
            "t [s]",
            ch.description,
        )
        .with_series(Series::new("subsim", pts(&ours)))
        .with_series(
            Series::new("reference", pts(&reference))
                .with_style(LineStyle::Dashed)
                .with_colour(1),
        );
        figures.push(render(
            &chart,
            super::figures::TIME_H,
            format!("{} of {} (solid) and of {file} (dashed).", ch.name, case.id),
        )?);
        // A compared channel also gets its error against time, with the tolerance band.
        if let Some(compared) = record.channels.iter().find(|c| c.channel == o.channel) {
            figures.push(super::comparison_error::error_figure(
                &case.id,
                ch,
                &ours,
                &reference,
                compared.tolerance.as_ref(),
                &file,
            )?);
        }
    }
    Ok(figures)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channel_names_resolve_with_or_without_unit() {
        assert_eq!(channel("psi_deg").map(|c| c.name), Some("psi_deg"));
        assert_eq!(channel("z0").map(|c| c.name), Some("z0_m"));
        assert!(channel("nope").is_none());
    }

    #[test]
    fn a_comparison_field_becomes_a_table() {
        let raw = serde_json::json!({"index": 0, "id": "c", "manoeuvre": "m",
            "outcome": {"kind": "completed"}, "comparison": {"reference_file": "r.csv",
            "pass": false, "channels": [{"channel": "psi_deg", "unit": "deg",
            "max_abs_error": 1.5, "rms_error": 0.5, "worst_t_s": 10, "tolerance": 1, "pass": false}]}});
        let mut case: CaseRecord = serde_json::from_value(raw).unwrap();
        let v = view(Path::new("/nonexistent"), &case).unwrap();
        assert_eq!(v.verdict, "FAIL");
        assert_eq!(v.channels[0].max_abs_error, "1.5");
        assert_eq!(v.channels[0].tolerance, "1");
        // No overlay list: the compared channel is overlaid, and the missing trace is a note.
        assert_eq!(v.notes.len(), 1, "{:?}", v.notes);
        case.comparison = None;
        assert!(view(Path::new("."), &case).is_none());
    }

    #[test]
    fn the_worst_share_of_a_tolerance_skips_tubes_and_unreached_metrics() {
        let record: ComparisonRecord = serde_json::from_value(serde_json::json!({
            "reference_file": "r.txt",
            "channels": [
                {"channel": "psi_deg", "max_abs_error": 0.05, "tolerance": {"kind": "band", "abs": 0.25}},
                {"channel": "theta_deg", "max_abs_error": 9.0, "tolerance": {"kind": "tube", "dy": 0.25, "dt": 1.0}},
                {"channel": "u_mps", "max_abs_error": 0.004, "tolerance": 0.01}],
            "metrics": [
                {"name": "advance_m", "error": -0.3, "tolerance": 0.5},
                {"name": "time_to_90_s", "error": null, "tolerance": 1.0}]}))
        .unwrap();
        let w = worst_share(&record).unwrap();
        assert_eq!(
            (w.what.as_str(), w.share_text.as_str()),
            ("advance_m", "0.6")
        );
        assert!((w.share - 0.6).abs() < 1e-12);
        let only_tube = ComparisonRecord {
            channels: record.channels[1..2].to_vec(),
            ..ComparisonRecord::default()
        };
        assert_eq!(worst_share(&only_tube), None);
    }

    #[test]
    fn every_metric_comparison_is_a_row_with_its_unit() {
        let raw = serde_json::json!({"index": 0, "id": "c", "manoeuvre": "m",
            "outcome": {"kind": "completed"}, "comparison": {"reference_file": "campaigns/../r.txt",
            "pass": false, "channels": [], "metrics": [
                {"name": "tactical_diameter_m", "subsim": 152.7276, "reference": 152.729,
                 "error": -0.0014, "tolerance": 0.5, "pass": true},
                {"name": "final_speed_kn", "subsim": 9.9, "reference": 10.0, "error": -0.1,
                 "tolerance": 0.01, "pass": false},
                {"name": "time_to_90_s", "subsim": null, "reference": 50.0, "error": null,
                 "tolerance": 1.0, "pass": false}]}});
        let case: CaseRecord = serde_json::from_value(raw).unwrap();
        let v = view(Path::new("/nonexistent"), &case).unwrap();
        assert_eq!(v.reference_file, "r.txt");
        let rows: Vec<[&str; 6]> = v
            .metrics
            .iter()
            .map(|m| {
                [
                    m.metric.as_str(),
                    &m.subsim,
                    &m.reference,
                    &m.difference,
                    &m.tolerance,
                    &m.verdict,
                ]
            })
            .collect();
        assert_eq!(
            rows,
            [
                [
                    "tactical_diameter_m",
                    "152.7 m",
                    "152.7 m",
                    "-0.0014 m",
                    "±0.5 m",
                    "PASS"
                ],
                [
                    "final_speed_kn",
                    "9.9 kn",
                    "10 kn",
                    "-0.1 kn",
                    "±0.01 kn",
                    "FAIL"
                ],
                ["time_to_90_s", "not reached", "50 s", "-", "±1 s", "FAIL"],
            ]
        );
    }
}
