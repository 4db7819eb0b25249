//! Discrepancy localisation: which single change to the model explains most of a mismatch with
//! a reference series (the step the thesis did by hand in Ch. 6).
//!
//! [`localise`] knows nothing of campaigns or manoeuvres: the caller passes a closure that runs
//! the manoeuvre with a [`Variant`] applied (usually through [`apply`]) and returns its samples.
//! For every candidate it measures the mismatch
//!
//! ```text
//! residual = sqrt( mean over channels c of ( RMS_t(subsim_c - reference_c) / scale_c )^2 )
//! ```
//!
//! on the reference time base ([`Resampler`]), where `scale_c` is the range (max - min) of the
//! reference channel, or its RMS when the range is 0, or 1 (SI) when both are 0, so channels of
//! different units weigh alike. A coefficient candidate is searched for its best scale factor in
//! [`FACTOR_RANGE`]: 9 points evenly spaced in log10(factor) (factor 1 is the baseline run), then
//! a golden-section search of [`GOLDEN_EVALUATIONS`] runs in the bracket around the best of them;
//! about 28 runs per coefficient. A run that fails, or whose samples do not cover the reference,
//! counts as an infinite residual, never as the end of the search.

use std::fmt;

use super::series::{ReferenceSeries, Resampler};
use super::verdict::{CompareError, reference_channel};
use crate::physics::channels::Channel;
use crate::physics::coefficients::{COEFFICIENT_KEYS, Coefficients, UNUSED_KEYS};
use crate::physics::dynamics::ModelOptions;
use crate::physics::sample::Sample;
use crate::physics::vessel::{DeriveError, Vessel, VesselData};

/// One change to the model.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Variant {
    /// The data set and options as given; [`localise`] runs it once for the baseline.
    Unmodified,
    /// Cross-flow drag off (Cd = 0, docs/model.md Sec. 6).
    CrossFlowOff,
    /// Sail vortex lift off (Cl = 0, docs/model.md Sec. 7).
    VortexOff,
    /// One hydrodynamic coefficient (data-set key such as `X_dsds`) multiplied by `factor`. As a
    /// [`localise`] candidate the factor is ignored: it is what the search finds.
    ScaleCoefficient { key: String, factor: f64 },
}

impl Variant {
    /// A coefficient candidate for [`localise`] (factor 1).
    pub fn scale(key: &str) -> Variant {
        Variant::ScaleCoefficient {
            key: key.to_string(),
            factor: 1.0,
        }
    }
}

impl fmt::Display for Variant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Variant::Unmodified => f.write_str("unmodified"),
            Variant::CrossFlowOff => f.write_str("cross-flow off"),
            Variant::VortexOff => f.write_str("vortex off"),
            Variant::ScaleCoefficient { key, factor } => write!(f, "{key} x {factor:.4}"),
        }
    }
}

/// Why a variant cannot be applied.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VariantError {
    #[error("`{0}` is not a hydrodynamic coefficient key of the data-set format")]
    UnknownCoefficient(String),
    #[error("`{0}` does not enter the model (docs/model.md Sec. 4.7), scaling it changes nothing")]
    NotInModel(String),
    #[error("`{key}`: scale factor {factor} is not a finite number")]
    InvalidFactor { key: String, factor: f64 },
    #[error("the modified data set cannot be derived: {0}")]
    Derive(#[from] DeriveError),
}

/// The data set with `variant` applied; cross-flow and vortex switches go into `options`.
/// Build the vessel with [`Vessel::new`] (or use [`apply_to_vessel`]) so that derived values
/// (the sigma-scaled stern keys, J_ss, ...) follow the change.
pub fn apply(
    variant: &Variant,
    data: &VesselData,
    options: &mut ModelOptions,
) -> Result<VesselData, VariantError> {
    let mut data = data.clone();
    match variant {
        Variant::Unmodified => {}
        Variant::CrossFlowOff => options.cross_flow = false,
        Variant::VortexOff => options.vortex = false,
        Variant::ScaleCoefficient { key, factor } => {
            if UNUSED_KEYS.contains(&key.as_str()) {
                return Err(VariantError::NotInModel(key.clone()));
            }
            if !factor.is_finite() {
                return Err(VariantError::InvalidFactor {
                    key: key.clone(),
                    factor: *factor,
                });
            }
            let value = data
                .hydro
                .get_mut(key)
                .ok_or_else(|| VariantError::UnknownCoefficient(key.clone()))?;
            *value *= factor;
        }
    }
    Ok(data)
}

/// [`apply`] followed by [`Vessel::new`]; the variant keeps the vessel's contributions.
pub fn apply_to_vessel(
    variant: &Variant,
    vessel: &Vessel,
    options: &mut ModelOptions,
) -> Result<Vessel, VariantError> {
    let mut v = Vessel::new(apply(variant, &vessel.data, options)?)?;
    v.contributions = vessel.contributions.clone();
    Ok(v)
}

/// Every coefficient of one equation (`'X'`, `'Y'`, `'Z'`, `'K'`, `'M'`, `'N'`): the data-set
/// keys starting with `X_` that are non-zero in `hydro` and enter the model, in key-table order.
pub fn coefficients_of_equation(equation: char, hydro: &Coefficients) -> Vec<&'static str> {
    COEFFICIENT_KEYS
        .iter()
        .copied()
        .filter(|k| {
            let mut chars = k.chars();
            chars.next() == Some(equation) && chars.next() == Some('_')
        })
        .filter(|k| !UNUSED_KEYS.contains(k))
        .filter(|k| hydro.get(k).is_some_and(|v| v != 0.0))
        .collect()
}

/// One candidate's result.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Candidate {
    /// The change; for a coefficient, with the best factor found.
    pub variant: Variant,
    /// The best scale factor, for a coefficient candidate.
    pub best_factor: Option<f64>,
    /// The best factor is the end of [`FACTOR_RANGE`] (within 1e-3 in log10): the minimum may
    /// lie outside the range, so the factor is a bound rather than a fit.
    pub at_bound: bool,
    /// The mismatch with the change (infinite when no run of it succeeded).
    pub residual: f64,
    /// The mismatch of the unmodified run.
    pub baseline: f64,
    /// 1 - residual / baseline: the share of the mismatch the change removes (0 when the
    /// baseline already matches exactly, negative when the change makes it worse).
    pub explained: f64,
    /// Runs made for this candidate.
    pub runs: usize,
    /// The last failure of a run of this candidate, if any failed.
    pub error: Option<String>,
}

/// The search range of a scale factor.
pub const FACTOR_RANGE: (f64, f64) = (0.1, 10.0);

/// Golden-section evaluations after the coarse grid.
pub const GOLDEN_EVALUATIONS: usize = 20;

/// Points of the coarse grid in log10(factor) (spacing 0.25 over [-1, 1]).
const GRID_POINTS: usize = 9;

/// Why localisation cannot start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LocaliseError {
    #[error("no channels to compare")]
    NoChannels,
    #[error(transparent)]
    Compare(#[from] CompareError),
    #[error("the unmodified run gives no residual: {0}")]
    Baseline(String),
}

/// The reference channels with their normalisation.
struct Target<'r> {
    reference: &'r ReferenceSeries,
    channels: Vec<(&'static Channel, &'r [f64], f64)>,
}

impl<'r> Target<'r> {
    fn new(reference: &'r ReferenceSeries, names: &[String]) -> Result<Self, LocaliseError> {
        if names.is_empty() {
            return Err(LocaliseError::NoChannels);
        }
        if let Some(defect) = reference.defect() {
            return Err(CompareError::Reference(defect).into());
        }
        let channels = names
            .iter()
            .map(|name| {
                let (channel, values) = reference_channel(reference, name)?;
                Ok((channel, values, normalisation(values)))
            })
            .collect::<Result<Vec<_>, CompareError>>()?;
        Ok(Target {
            reference,
            channels,
        })
    }

    /// The residual of a run (see the module docs); non-finite becomes infinite.
    fn residual(&self, samples: &[Sample]) -> Result<f64, String> {
        let resampler =
            Resampler::new(samples, &self.reference.times).map_err(|e| e.to_string())?;
        let mut sum = 0.0;
        for &(channel, expected, scale) in &self.channels {
            let got = resampler.values(samples, channel);
            let ms = got
                .iter()
                .zip(expected)
                .map(|(y, r)| (y - r).powi(2))
                .sum::<f64>()
                / got.len() as f64;
            sum += ms / (scale * scale);
        }
        let r = (sum / self.channels.len() as f64).sqrt();
        Ok(if r.is_finite() { r } else { f64::INFINITY })
    }
}

/// Range of a reference channel, else its RMS, else 1.
fn normalisation(values: &[f64]) -> f64 {
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    let range = hi - lo;
    let rms = (values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64).sqrt();
    if range > 0.0 {
        range
    } else if rms > 0.0 {
        rms
    } else {
        1.0
    }
}

/// Runs `variant` and scores it; counts the run and remembers a failure.
struct Scorer<'a, 'r> {
    run: &'a dyn Fn(&Variant) -> Result<Vec<Sample>, String>,
    target: &'a Target<'r>,
}

impl Scorer<'_, '_> {
    fn score(&self, variant: &Variant, runs: &mut usize, error: &mut Option<String>) -> f64 {
        *runs += 1;
        match (self.run)(variant).and_then(|samples| self.target.residual(&samples)) {
            Ok(r) => r,
            Err(e) => {
                *error = Some(e);
                f64::INFINITY
            }
        }
    }
}

/// Rank `candidates` by how much of the mismatch between the runs and `reference` (over
/// `channels`, trace names such as `theta_deg`) each explains, best first (see the module docs).
/// `run` is called with [`Variant::Unmodified`] once, then with each candidate (coefficient
/// candidates with the factors being tried).
pub fn localise(
    run: &dyn Fn(&Variant) -> Result<Vec<Sample>, String>,
    reference: &ReferenceSeries,
    channels: &[String],
    candidates: &[Variant],
) -> Result<Vec<Candidate>, LocaliseError> {
    let target = Target::new(reference, channels)?;
    let scorer = Scorer {
        run,
        target: &target,
    };
    let (mut runs, mut error) = (0, None);
    let baseline = scorer.score(&Variant::Unmodified, &mut runs, &mut error);
    if !baseline.is_finite() {
        return Err(LocaliseError::Baseline(
            error.unwrap_or_else(|| "infinite residual".into()),
        ));
    }
    let explained = |residual: f64| {
        if baseline > 0.0 {
            1.0 - residual / baseline
        } else {
            0.0
        }
    };
    let mut out: Vec<Candidate> = candidates
        .iter()
        .map(|candidate| {
            let (mut runs, mut error) = (0, None);
            let (variant, best_factor, residual) = match candidate {
                Variant::Unmodified => (Variant::Unmodified, None, baseline),
                Variant::CrossFlowOff | Variant::VortexOff => {
                    let r = scorer.score(candidate, &mut runs, &mut error);
                    (candidate.clone(), None, r)
                }
                Variant::ScaleCoefficient { key, .. } => {
                    let mut eval = |log_factor: f64| {
                        let v = Variant::ScaleCoefficient {
                            key: key.clone(),
                            factor: 10f64.powf(log_factor),
                        };
                        scorer.score(&v, &mut runs, &mut error)
                    };
                    let (x, r) = minimise_log_factor(&mut eval, baseline);
                    let factor = 10f64.powf(x);
                    let variant = Variant::ScaleCoefficient {
                        key: key.clone(),
                        factor,
                    };
                    (variant, Some(factor), r)
                }
            };
            let at_bound = best_factor.is_some_and(|f: f64| {
                let x = f.log10();
                (x - FACTOR_RANGE.0.log10()).abs() < 1e-3
                    || (x - FACTOR_RANGE.1.log10()).abs() < 1e-3
            });
            Candidate {
                variant,
                best_factor,
                at_bound,
                residual,
                baseline,
                explained: explained(residual),
                runs,
                error,
            }
        })
        .collect();
    out.sort_by(|a, b| b.explained.total_cmp(&a.explained));
    Ok(out)
}

/// Minimum of `f` over log10(factor) in [-1, 1]: coarse grid (the point 0 is `f0`, already
/// known), then golden section in the bracket around the best grid point. Returns the best
/// point evaluated and its value.
fn minimise_log_factor(f: &mut dyn FnMut(f64) -> f64, f0: f64) -> (f64, f64) {
    let (lo, hi) = (FACTOR_RANGE.0.log10(), FACTOR_RANGE.1.log10());
    let step = (hi - lo) / (GRID_POINTS - 1) as f64;
    let grid: Vec<(f64, f64)> = (0..GRID_POINTS)
        .map(|k| {
            let x = lo + step * k as f64;
            (x, if x.abs() < 1e-12 { f0 } else { f(x) })
        })
        .collect();
    let k_best = (0..GRID_POINTS)
        .min_by(|&a, &b| grid[a].1.total_cmp(&grid[b].1))
        .unwrap_or(GRID_POINTS / 2);
    let mut best = grid[k_best];
    let (mut a, mut b) = (
        grid[k_best.saturating_sub(1)].0,
        grid[(k_best + 1).min(GRID_POINTS - 1)].0,
    );
    let inv_phi = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - inv_phi * (b - a);
    let mut d = a + inv_phi * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 2..GOLDEN_EVALUATIONS {
        if fc < fd || (fc.is_finite() && !fd.is_finite()) {
            b = d;
            (d, fd) = (c, fc);
            c = b - inv_phi * (b - a);
            fc = f(c);
        } else {
            a = c;
            (c, fc) = (d, fd);
            d = a + inv_phi * (b - a);
            fd = f(d);
        }
    }
    for (x, y) in [(c, fc), (d, fd)] {
        if y < best.1 {
            best = (x, y);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_section_finds_a_minimum_inside_the_range() {
        let mut calls = 0;
        let mut f = |x: f64| {
            calls += 1;
            (x - 0.6020599913279624).abs() // log10(4)
        };
        let (x, y) = minimise_log_factor(&mut f, 0.602);
        approx::assert_relative_eq!(10f64.powf(x), 4.0, max_relative = 1e-3);
        assert!(y < 1e-3);
        assert_eq!(calls, GRID_POINTS - 1 + GOLDEN_EVALUATIONS);
    }

    #[test]
    fn minimum_at_the_edge_and_failed_runs() {
        let mut f = |x: f64| if x > 0.5 { f64::INFINITY } else { -x };
        let (x, _) = minimise_log_factor(&mut f, 0.0);
        assert!((x - 0.5).abs() < 0.01, "{x}");
        let mut g = |x: f64| x;
        let (x, _) = minimise_log_factor(&mut g, 0.0);
        assert!((x + 1.0).abs() < 1e-12, "{x}");
    }

    #[test]
    fn normalisation_prefers_the_range() {
        assert_eq!(normalisation(&[200.0, 210.0, 205.0]), 10.0);
        assert_eq!(normalisation(&[-3.0, -3.0]), 3.0);
        assert_eq!(normalisation(&[0.0, 0.0]), 1.0);
    }

    #[test]
    fn variants_display_and_serialise() {
        let v = Variant::ScaleCoefficient {
            key: "X_dsds".into(),
            factor: 4.0,
        };
        assert_eq!(v.to_string(), "X_dsds x 4.0000");
        assert_eq!(
            serde_json::to_string(&v).expect("json"),
            r#"{"kind":"scale_coefficient","key":"X_dsds","factor":4.0}"#
        );
        assert_eq!(
            serde_json::to_string(&Variant::CrossFlowOff).expect("json"),
            r#"{"kind":"cross_flow_off"}"#
        );
    }
}
