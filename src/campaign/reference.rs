//! Verification against a legacy simulator's output: a manoeuvre (with a single case) may name a
//! reference file, per-channel tolerances (an absolute band or a tube in value and time),
//! metric-level tolerances and, on request, a discrepancy localisation.
//!
//! ```yaml
//!   - name: sternplane
//!     kind: stern_plane_deflection
//!     with: {speed_kn: 5, stern_deg: 10}
//!     reference:
//!       file: ../reference/flipper_topolino/sternplane.legacy.txt
//!       units: {psi: deg}                    # only for files without a `#` unit header
//!       channels:
//!         z0_m: {band: 1.0}
//!         theta_deg: {tube: {dy: 0.25, dt: 1.0}}
//!       metrics:
//!         min_theta_deg: {tol: 0.1}          # reference value from the reference trace
//!       localise: {coefficients: [X_dsds, M_ds], equations: [Z], switches: true}
//! ```
//! The comparison's verdict counts as a required criterion: it flows into results.json,
//! junit.xml and the exit code.

use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_saphyr::Spanned;

use super::ordered_map::OrderedMap;
use crate::compare::{
    ChannelCheck, LegacyUnits, ReferenceSeries, Tolerance, Variant, read_reference,
};
use crate::physics::channels::Channel;
use crate::physics::coefficients::{COEFFICIENT_KEYS, UNUSED_KEYS};
use crate::physics::sample::Sample;
use crate::physics::vessel::Vessel;

/// `reference:` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSpec {
    /// Reference file (legacy whitespace matrix or trace.csv layout), relative to the campaign.
    pub file: Spanned<String>,
    /// Units of the legacy columns for a file without a unit header (`psi: rad`, `n: rps`).
    #[serde(default)]
    pub units: OrderedMap<String>,
    /// Channel (trace.csv name) -> tolerance in the channel's unit.
    #[serde(default)]
    pub channels: OrderedMap<Spanned<ToleranceSpec>>,
    /// Metric -> tolerance (and optionally the reference value itself).
    #[serde(default)]
    pub metrics: OrderedMap<Spanned<MetricToleranceSpec>>,
    /// Discrepancy localisation candidates.
    pub localise: Option<Spanned<LocaliseSpec>>,
}

/// A channel tolerance: `{band: 0.25}` or `{tube: {dy: 0.25, dt: 1.0}}`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ToleranceSpec {
    Band(f64),
    Tube { dy: f64, dt: f64 },
}

/// A metric tolerance.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricToleranceSpec {
    /// Largest allowed |subsim - reference| in the metric's unit.
    pub tol: f64,
    /// The reference value; by default the same metric computed from the reference trace.
    pub value: Option<f64>,
}

/// `localise:` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LocaliseSpec {
    /// Single coefficients to scale (data-set keys).
    #[serde(default)]
    pub coefficients: Vec<String>,
    /// Every non-zero coefficient of these equations (`X`, `Y`, `Z`, `K`, `M`, `N`).
    #[serde(default)]
    pub equations: Vec<String>,
    /// Also try the cross-flow drag off and the vortex off.
    #[serde(default = "yes")]
    pub switches: bool,
}

fn yes() -> bool {
    true
}

/// A validated reference of one manoeuvre.
#[derive(Debug, Clone)]
pub struct ReferencePlan {
    /// The file, relative to the working directory of the run (for reports).
    pub file: String,
    pub series: ReferenceSeries,
    pub checks: Vec<ChannelCheck>,
    /// (metric, tolerance, explicit reference value).
    pub metrics: Vec<(String, f64, Option<f64>)>,
    /// Localisation candidates, when requested.
    pub localise: Option<Vec<Variant>>,
}

/// One problem of a reference spec: (position, YAML key below `reference`, message).
pub type RefProblem = (serde_saphyr::Location, String, String);

/// Validates a reference spec; `known_metrics` are the metrics of the manoeuvre's kind.
pub fn plan_reference(
    spec: &ReferenceSpec,
    base_dir: &Path,
    vessel: Option<&Vessel>,
    known_metrics: &[String],
) -> Result<ReferencePlan, Vec<RefProblem>> {
    let mut problems: Vec<RefProblem> = Vec::new();
    let units =
        match LegacyUnits::from_pairs(spec.units.0.iter().map(|(k, v)| (k.as_str(), v.as_str()))) {
            Ok(u) => Some(u),
            Err(e) => {
                problems.push((spec.file.referenced, "units".into(), e.to_string()));
                None
            }
        };
    let path = base_dir.join(&spec.file.value);
    let series = match read_reference(
        &path,
        if spec.units.0.is_empty() {
            None
        } else {
            units.as_ref()
        },
    ) {
        Ok(s) => Some(s),
        Err(e) => {
            problems.push((spec.file.referenced, "file".into(), e.to_string()));
            None
        }
    };
    let mut checks = Vec::new();
    for (channel, tol) in &spec.channels.0 {
        let at = tol.referenced;
        let key = format!("channels.{channel}");
        if Channel::by_name(channel).is_none() || channel == "t_s" {
            let names: Vec<&str> = crate::physics::channels::CHANNELS
                .iter()
                .map(|c| c.name)
                .filter(|n| *n != "t_s")
                .collect();
            let hint = crate::yaml::nearest(channel, &names)
                .map(|s| format!("; did you mean `{s}`?"))
                .unwrap_or_default();
            problems.push((at, key, format!("unknown channel `{channel}`{hint}")));
            continue;
        }
        if let Some(s) = &series
            && s.channel(channel).is_none()
        {
            problems.push((
                at,
                key,
                format!("the reference file has no `{channel}` column"),
            ));
            continue;
        }
        let tolerance = match tol.value {
            ToleranceSpec::Band(abs) => Tolerance::Band { abs },
            ToleranceSpec::Tube { dy, dt } => Tolerance::Tube { dy, dt },
        };
        let ok = match tolerance {
            Tolerance::Band { abs } => abs >= 0.0 && abs.is_finite(),
            Tolerance::Tube { dy, dt } => {
                dy >= 0.0 && dt >= 0.0 && dy.is_finite() && dt.is_finite()
            }
        };
        if !ok {
            problems.push((at, key, "expected non-negative finite tolerances".into()));
            continue;
        }
        checks.push(ChannelCheck {
            channel: channel.clone(),
            tolerance,
        });
    }
    let mut metrics = Vec::new();
    for (name, m) in &spec.metrics.0 {
        if !known_metrics.iter().any(|k| k == name) {
            let names: Vec<&str> = known_metrics.iter().map(String::as_str).collect();
            let hint = crate::yaml::nearest(name, &names)
                .map(|s| format!("; did you mean `{s}`?"))
                .unwrap_or_default();
            problems.push((
                m.referenced,
                format!("metrics.{name}"),
                format!("unknown metric `{name}`{hint}"),
            ));
            continue;
        }
        if !(m.value.tol >= 0.0 && m.value.tol.is_finite()) {
            problems.push((
                m.referenced,
                format!("metrics.{name}.tol"),
                "expected a non-negative number".into(),
            ));
            continue;
        }
        metrics.push((name.clone(), m.value.tol, m.value.value));
    }
    let localise = spec.localise.as_ref().map(|l| {
        let mut v = Vec::new();
        for key in &l.value.coefficients {
            if !COEFFICIENT_KEYS.contains(&key.as_str()) || UNUSED_KEYS.contains(&key.as_str()) {
                let hint = crate::yaml::nearest(key, COEFFICIENT_KEYS)
                    .map(|s| format!("; did you mean `{s}`?"))
                    .unwrap_or_default();
                problems.push((
                    l.referenced,
                    "localise.coefficients".into(),
                    format!("`{key}` is not a coefficient of the model{hint}"),
                ));
            } else {
                v.push(Variant::scale(key));
            }
        }
        for eq in &l.value.equations {
            match (eq.chars().next(), eq.len(), vessel) {
                (Some(c), 1, Some(vessel)) if "XYZKMN".contains(c) => {
                    for key in crate::compare::coefficients_of_equation(c, &vessel.data.hydro) {
                        if !v.iter().any(
                            |x| matches!(x, Variant::ScaleCoefficient { key: k, .. } if k == key),
                        ) {
                            v.push(Variant::scale(key));
                        }
                    }
                }
                (_, _, None) => {}
                _ => problems.push((
                    l.referenced,
                    "localise.equations".into(),
                    format!("expected one of X, Y, Z, K, M, N, found `{eq}`"),
                )),
            }
        }
        if l.value.switches {
            v.push(Variant::CrossFlowOff);
            v.push(Variant::VortexOff);
        }
        v
    });
    match (series, problems.is_empty()) {
        (Some(series), true) => Ok(ReferencePlan {
            file: path.display().to_string(),
            series,
            checks,
            metrics,
            localise,
        }),
        _ => Err(problems),
    }
}

/// The reference trace as samples (channels it lacks are 0), so the metric families can run on
/// it for metric-level comparisons.
pub fn reference_samples(series: &ReferenceSeries) -> Vec<Sample> {
    let mut out = vec![Sample::default(); series.times.len()];
    for (i, s) in out.iter_mut().enumerate() {
        s.t = series.times[i];
    }
    for (name, values) in &series.channels {
        if let Some(ch) = Channel::by_name(name) {
            for (s, v) in out.iter_mut().zip(values) {
                set_si(ch, s, *v);
            }
        }
    }
    out
}

fn set_si(ch: &Channel, s: &mut Sample, si: f64) {
    // Write the SI value through the channel's own conversion (file unit = SI scaled).
    let scale = {
        let mut probe = Sample::default();
        ch.set_value(&mut probe, 1.0);
        ch.si(&probe)
    };
    ch.set_value(s, if scale != 0.0 { si / scale } else { si });
}

/// The localisation report stored in results.json.
#[derive(Debug, Clone, Serialize)]
pub struct LocalisationReport {
    pub channels: Vec<String>,
    pub candidates: Vec<crate::compare::Candidate>,
}
