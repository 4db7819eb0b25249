//! What an uncertainty campaign records per case: the samples' results as the runner hands
//! them over ([`SampleResult`], kept per sample: metrics and verdicts, never trajectories, so
//! memory is flat in N), their summary in results.json ([`UncertaintyRecord`]: per
//! requirement P(pass) with its Wilson bound, the metric's quantiles and mean, the failed
//! samples; the sensitivities), the verdicts decided by a probability target, and the
//! per-sample CSV `uncertainty/<case id>.csv`.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::design::Method;
use super::plan::UncertaintyPlan;
use super::sensitivity::{RankCorrelation, SobolIndices, rank_correlations, saltelli};
use super::stats::{mean, quantile, wilson_lower};
use crate::campaign::requirement::{Requirement, Status, Verdict};
use crate::output::{AtomicFile, OutputError};

/// The folder of the per-sample CSV files in the output folder.
pub const FOLDER: &str = "uncertainty";

/// Bootstrap resamples of the Sobol' indices' intervals.
pub const BOOTSTRAP: usize = 200;

/// One sampled run of a case.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleResult {
    /// The sampled coefficient values, in the plan's input order.
    pub values: Vec<f64>,
    /// Per requirement, the metric's value (`None`: not reached).
    pub metrics: Vec<Option<f64>>,
    /// Per requirement, the verdict.
    pub statuses: Vec<Status>,
    /// Why the run did not give a trajectory to judge (diverged, not trimmable, invalid
    /// vessel): it then fails every required criterion.
    pub failure: Option<String>,
}

/// A coefficient of the design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoefficientRecord {
    pub key: String,
    pub nominal: f64,
    pub distribution: String,
}

/// A sample whose run failed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailedRun {
    pub sample: usize,
    pub reason: String,
}

/// The quantiles and mean of a metric over the samples that reached it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    pub mean: f64,
    pub p5: f64,
    pub p50: f64,
    pub p95: f64,
}

/// One requirement over the samples of a case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RequirementProbability {
    pub id: String,
    pub metric: String,
    /// The samples that passed, of `samples`.
    pub passes: usize,
    pub samples: usize,
    /// The point estimate passes / samples.
    pub p_pass: f64,
    /// The one-sided lower Wilson bound at the campaign's confidence.
    pub p_lower: f64,
    /// The target of `probability: ">= P"`, when given (the verdict is then decided by it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<f64>,
    /// The nominal vessel's verdict.
    pub nominal: Status,
    /// Quantiles and mean of the metric, in its unit; absent when no sample reached it.
    pub spread: Option<Spread>,
    /// Samples where the metric was not reached (counted as failures).
    pub not_reached: usize,
    /// The indices of the samples that did not pass (rerun one with `--sample K`).
    pub failed_samples: Vec<usize>,
}

/// Which coefficients drive one metric.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricSensitivity {
    pub metric: String,
    /// Spearman's rank correlation with each coefficient, largest magnitude first.
    pub ranking: Vec<RankCorrelation>,
    /// With `method: sobol`: first-order and total indices, in the ranking's order of totals.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sobol: Vec<SobolIndices>,
}

/// The uncertainty summary of one case (results.json, `uncertainty` of a case).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UncertaintyRecord {
    pub samples: usize,
    pub method: Method,
    pub seed: u64,
    pub confidence: f64,
    /// Runs besides the nominal one (N, or N (k + 2) with `method: sobol`).
    pub runs: usize,
    pub coefficients: Vec<CoefficientRecord>,
    pub failed_runs: Vec<FailedRun>,
    pub requirements: Vec<RequirementProbability>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sensitivity: Vec<MetricSensitivity>,
    /// `subsim run --sample K`: this case ran sample K (its values in `values`), not N samples.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample: Option<usize>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub values: Vec<f64>,
}

fn coefficients(plan: &UncertaintyPlan) -> Vec<CoefficientRecord> {
    plan.inputs
        .iter()
        .map(|i| CoefficientRecord {
            key: i.key.clone(),
            nominal: i.nominal,
            distribution: i.text.clone(),
        })
        .collect()
}

impl UncertaintyRecord {
    /// The record of a `--sample K` run: which sample, with its values.
    pub fn of_sample(plan: &UncertaintyPlan, k: usize) -> UncertaintyRecord {
        UncertaintyRecord {
            samples: plan.samples,
            method: plan.method,
            seed: plan.seed,
            confidence: plan.confidence,
            runs: 1,
            coefficients: coefficients(plan),
            failed_runs: Vec::new(),
            requirements: Vec::new(),
            sensitivity: Vec::new(),
            sample: Some(k),
            values: plan.run_point(k),
        }
    }
}

/// The summary of `runs` (all [`UncertaintyPlan::runs`] of a case, the N samples first) for
/// `requirements`, whose nominal verdicts are `nominal`.
pub fn summarise(
    plan: &UncertaintyPlan,
    requirements: &[Requirement],
    nominal: &[Verdict],
    runs: &[SampleResult],
) -> UncertaintyRecord {
    let n = plan.samples.min(runs.len());
    let samples = &runs[..n];
    let reqs = requirements
        .iter()
        .enumerate()
        .map(|(r, req)| {
            let passes = samples
                .iter()
                .filter(|s| s.statuses[r] == Status::Pass)
                .count();
            let mut values: Vec<f64> = samples.iter().filter_map(|s| s.metrics[r]).collect();
            values.sort_by(f64::total_cmp);
            let spread = (!values.is_empty()).then(|| Spread {
                mean: mean(&values),
                p5: quantile(&values, 0.05),
                p50: quantile(&values, 0.5),
                p95: quantile(&values, 0.95),
            });
            RequirementProbability {
                id: req.id.clone(),
                metric: req.metric.clone(),
                passes,
                samples: n,
                p_pass: if n > 0 { passes as f64 / n as f64 } else { 0.0 },
                p_lower: wilson_lower(passes, n, plan.confidence),
                target: req.probability,
                nominal: nominal.get(r).map_or(Status::Fail, |v| v.status),
                spread,
                not_reached: n - values.len(),
                failed_samples: (0..n)
                    .filter(|&i| samples[i].statuses[r] != Status::Pass)
                    .collect(),
            }
        })
        .collect();
    UncertaintyRecord {
        samples: plan.samples,
        method: plan.method,
        seed: plan.seed,
        confidence: plan.confidence,
        runs: runs.len(),
        coefficients: coefficients(plan),
        failed_runs: samples
            .iter()
            .enumerate()
            .filter_map(|(i, s)| {
                s.failure.as_ref().map(|reason| FailedRun {
                    sample: i,
                    reason: reason.clone(),
                })
            })
            .collect(),
        requirements: reqs,
        sensitivity: sensitivity(plan, requirements, runs),
        sample: None,
        values: Vec::new(),
    }
}

/// Rank correlations of each requirement metric (once per metric) over the samples, and with
/// `method: sobol` Saltelli's indices over the rows where every run reached the metric.
fn sensitivity(
    plan: &UncertaintyPlan,
    requirements: &[Requirement],
    runs: &[SampleResult],
) -> Vec<MetricSensitivity> {
    let n = plan.samples.min(runs.len());
    let k = plan.inputs.len();
    let names = plan.keys();
    let inputs: Vec<Vec<f64>> = (0..k)
        .map(|j| runs[..n].iter().map(|s| s.values[j]).collect())
        .collect();
    let mut out: Vec<MetricSensitivity> = Vec::new();
    for (r, req) in requirements.iter().enumerate() {
        if out.iter().any(|m| m.metric == req.metric) {
            continue;
        }
        let y: Vec<Option<f64>> = runs[..n].iter().map(|s| s.metrics[r]).collect();
        let ranking = rank_correlations(&names, &inputs, &y);
        let mut sobol = Vec::new();
        if plan.method == Method::Sobol && runs.len() == n * (k + 2) {
            let at = |m: usize, i: usize| runs[m * n + i].metrics[r];
            let rows: Vec<usize> = (0..n)
                .filter(|&i| (0..k + 2).all(|m| at(m, i).is_some()))
                .collect();
            if rows.len() > 2 {
                let pick = |m: usize| -> Vec<f64> {
                    rows.iter().map(|&i| at(m, i).unwrap_or(f64::NAN)).collect()
                };
                let f_ab: Vec<Vec<f64>> = (0..k).map(|j| pick(2 + j)).collect();
                sobol = saltelli(
                    &names,
                    &pick(0),
                    &pick(1),
                    &f_ab,
                    BOOTSTRAP,
                    plan.confidence,
                    plan.seed,
                );
                sobol.sort_by(|a, b| b.total.value.total_cmp(&a.total.value));
            }
        }
        out.push(MetricSensitivity {
            metric: req.metric.clone(),
            ranking,
            sobol,
        });
    }
    out
}

/// Decides the verdicts of the requirements with a probability target by the lower bound of
/// P(pass); the others keep their nominal verdict. The note gives the probability either way.
pub fn apply_targets(verdicts: &mut [Verdict], record: &UncertaintyRecord) {
    for (v, p) in verdicts.iter_mut().zip(&record.requirements) {
        let text = format!(
            "P(pass) = {:.3} (lower bound {:.3} at {} % confidence, {} of {} samples)",
            p.p_pass,
            p.p_lower,
            100.0 * record.confidence,
            p.passes,
            p.samples
        );
        match p.target {
            Some(target) if v.status != Status::InvalidLimit => {
                let met = p.p_lower >= target;
                v.status = if met { Status::Pass } else { Status::Fail };
                v.note = Some(format!(
                    "{text} {} the target >= {target}; nominal verdict: {}",
                    if met { "meets" } else { "misses" },
                    status_word(p.nominal)
                ));
            }
            _ => {
                if v.note.is_none() {
                    v.note = Some(text);
                }
            }
        }
    }
}

fn status_word(s: Status) -> &'static str {
    match s {
        Status::Pass => "pass",
        Status::Fail => "fail",
        Status::NotReached => "not reached",
        Status::InvalidLimit => "invalid limit",
    }
}

/// The path of a case's per-sample CSV.
pub fn csv_path(out: &Path, case_id: &str) -> PathBuf {
    out.join(FOLDER).join(format!("{case_id}.csv"))
}

/// Writes `uncertainty/<case id>.csv` (atomically): per sample its index, the sampled
/// coefficients, per requirement the metric and the verdict, and why a run failed.
pub fn write_csv(
    out: &Path,
    case_id: &str,
    plan: &UncertaintyPlan,
    requirements: &[Requirement],
    runs: &[SampleResult],
) -> Result<crate::output::FileSum, OutputError> {
    let dir = out.join(FOLDER);
    std::fs::create_dir_all(&dir)
        .map_err(|e| OutputError::io(&dir, "create the uncertainty folder", e))?;
    let path = csv_path(out, case_id);
    let mut f = AtomicFile::create(&path)?;
    let io = |e| OutputError::io(&path, "write", e);
    let mut header: Vec<String> = vec!["sample".into()];
    header.extend(plan.keys());
    for r in requirements {
        header.push(format!("{}:{}", r.id, r.metric));
        header.push(format!("{}:verdict", r.id));
    }
    header.push("failure".into());
    writeln!(f, "{}", header.join(",")).map_err(io)?;
    for (i, s) in runs.iter().take(plan.samples).enumerate() {
        let mut row: Vec<String> = vec![i.to_string()];
        row.extend(s.values.iter().map(|v| v.to_string()));
        for (m, st) in s.metrics.iter().zip(&s.statuses) {
            row.push(m.map_or(String::new(), |v| v.to_string()));
            row.push(status_word(*st).replace(' ', "_"));
        }
        row.push(
            s.failure
                .as_deref()
                .map_or(String::new(), |t| format!("\"{}\"", t.replace('"', "'"))),
        );
        writeln!(f, "{}", row.join(",")).map_err(io)?;
    }
    f.commit_summed()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::limit::Context;
    use crate::campaign::requirement::{RequirementSpec, evaluate};
    use crate::campaign::uncertainty::design::{Design, Marginal};
    use crate::campaign::uncertainty::normal::cdf;
    use crate::campaign::uncertainty::plan::Input;

    /// A plan of one standard-normal input `x` and the runs of a metric 100 + 50 x [m]
    /// judged against `<= 150 m`: P(pass) = Phi(1) by construction.
    fn linear_case(
        n: usize,
        method: Method,
    ) -> (UncertaintyPlan, Vec<Requirement>, Vec<SampleResult>) {
        let marginal = Marginal::Normal { mean: 0.0, sd: 1.0 };
        let design = Design::new(method, 4, n, vec![marginal], &[]).unwrap();
        let plan = UncertaintyPlan {
            samples: n,
            method,
            seed: 4,
            confidence: 0.95,
            traces: 0,
            inputs: vec![Input {
                key: "hydrodynamics.M_q".into(),
                nominal: 0.0,
                marginal,
                text: "normal, sd 1".into(),
            }],
            correlations: Vec::new(),
            design,
        };
        let req = Requirement::from_spec(&RequirementSpec {
            probability: Some(">= 0.8".into()),
            ..RequirementSpec::new("REQ-LIN", "advance_m", "<= 150 m")
        })
        .unwrap();
        let ctx = Context {
            length_m: 62.0,
            approach_speed_mps: 4.0,
        };
        let runs = (0..plan.runs())
            .map(|r| {
                let x = plan.run_point(r);
                let metric = 100.0 + 50.0 * x[0];
                let v = evaluate(&req, Some(metric), &ctx);
                SampleResult {
                    values: x,
                    metrics: vec![v.value],
                    statuses: vec![v.status],
                    failure: None,
                }
            })
            .collect();
        (plan, vec![req], runs)
    }

    #[test]
    fn uncertainty_p_pass_of_a_metric_linear_in_one_coefficient() {
        let truth = cdf(1.0);
        for method in [Method::Lhs, Method::Random] {
            let (plan, reqs, runs) = linear_case(400, method);
            let nominal = vec![evaluate(
                &reqs[0],
                Some(100.0),
                &Context {
                    length_m: 62.0,
                    approach_speed_mps: 4.0,
                },
            )];
            let rec = summarise(&plan, &reqs, &nominal, &runs);
            let p = &rec.requirements[0];
            // binomial sd at n = 400: 0.018; the Latin hypercube is within a stratum or two
            let tol = if method == Method::Lhs { 0.006 } else { 0.055 };
            assert!(
                (p.p_pass - truth).abs() < tol,
                "{method:?}: {} vs {truth}",
                p.p_pass
            );
            assert_eq!(p.p_lower, wilson_lower(p.passes, 400, 0.95));
            assert!(p.p_lower < p.p_pass && p.p_pass - p.p_lower < 0.05);
            assert_eq!(p.failed_samples.len(), 400 - p.passes);
            for &i in &p.failed_samples {
                assert!(runs[i].values[0] > 1.0);
            }
            let s = p.spread.unwrap();
            assert!((s.mean - 100.0).abs() < 6.0, "{s:?}");
            assert!((s.p50 - 100.0).abs() < 6.0);
            // the 5 % and 95 % points of 100 + 50 x: 100 -+ 82.24
            assert!(
                (s.p5 - 17.76).abs() < 10.0 && (s.p95 - 182.24).abs() < 10.0,
                "{s:?}"
            );
            assert_eq!(rec.sensitivity[0].ranking[0].spearman, 1.0);
            // the target 0.8 is met by the lower bound: the verdict passes on it
            let mut verdicts = nominal.clone();
            apply_targets(&mut verdicts, &rec);
            assert_eq!(verdicts[0].status, Status::Pass, "{:?}", verdicts[0].note);
            assert!(
                verdicts[0]
                    .note
                    .as_deref()
                    .unwrap()
                    .contains("meets the target")
            );
        }
    }

    #[test]
    fn uncertainty_a_missed_target_fails_a_nominal_pass() {
        let (mut plan, mut reqs, runs) = linear_case(100, Method::Lhs);
        reqs[0].probability = Some(0.95);
        plan.confidence = 0.9;
        let ctx = Context {
            length_m: 62.0,
            approach_speed_mps: 4.0,
        };
        let nominal = vec![evaluate(&reqs[0], Some(100.0), &ctx)];
        let rec = summarise(&plan, &reqs, &nominal, &runs);
        let mut verdicts = nominal.clone();
        apply_targets(&mut verdicts, &rec);
        assert_eq!(nominal[0].status, Status::Pass);
        assert_eq!(verdicts[0].status, Status::Fail);
        assert!(
            verdicts[0]
                .note
                .as_deref()
                .unwrap()
                .contains("misses the target >= 0.95")
        );
    }
}
