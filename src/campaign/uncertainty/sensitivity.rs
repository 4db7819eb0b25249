//! Global sensitivity: which uncertain inputs drive an output.
//!
//! - [`rank_correlations`]: Spearman's rank correlation of the output with each input over the
//!   design's points, ranked by magnitude (any design, any N).
//! - [`saltelli`]: first-order and total Sobol' indices from the runs of the matrices A, B and
//!   AB_j (A with column j from B), N (k + 2) runs: the first-order estimator of A. Saltelli et
//!   al., "Variance based sensitivity analysis of model output", Comput. Phys. Commun. 181
//!   (2010) 259-270, Table 2 (b): V_j = mean(f(B) (f(AB_j) - f(A))); the total of M. J. W.
//!   Jansen (1999), Table 2 (f): E_j = mean((f(A) - f(AB_j))^2) / 2; both divided by the
//!   variance of f over A and B together. f(B) enters V_j centred on the mean of f over A and B
//!   (an unbiased change: f(AB_j) - f(A) has mean zero), without which the estimator's variance
//!   grows with the square of the output's mean (a tactical diameter of 200 m with a spread of
//!   10 m gave first-order intervals of +-0.9 from 256 rows). Bootstrap intervals (B. Efron, 1979) by resampling
//!   the N rows with the counter-based stream, percentile method.

use super::rng;
use super::stats::{mean, quantile, spearman};

/// One input's rank correlation with an output.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RankCorrelation {
    /// The input (a vessel-file key).
    pub coefficient: String,
    /// Spearman's rho in [-1, 1].
    pub spearman: f64,
}

/// The inputs ranked by |Spearman's rho| with `output` (largest first, ties in input order),
/// over the points where the output is defined; `inputs[j][i]` is input j at point i.
pub fn rank_correlations(
    names: &[String],
    inputs: &[Vec<f64>],
    output: &[Option<f64>],
) -> Vec<RankCorrelation> {
    let rows: Vec<usize> = (0..output.len())
        .filter(|&i| output[i].is_some_and(f64::is_finite))
        .collect();
    let y: Vec<f64> = rows.iter().filter_map(|&i| output[i]).collect();
    let mut out: Vec<RankCorrelation> = names
        .iter()
        .zip(inputs)
        .map(|(name, x)| {
            let xs: Vec<f64> = rows.iter().map(|&i| x[i]).collect();
            RankCorrelation {
                coefficient: name.clone(),
                spearman: if y.len() > 2 { spearman(&xs, &y) } else { 0.0 },
            }
        })
        .collect();
    out.sort_by(|a, b| b.spearman.abs().total_cmp(&a.spearman.abs()));
    out
}

/// An estimate with its bootstrap interval.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Interval {
    pub value: f64,
    pub lo: f64,
    pub hi: f64,
}

/// The Sobol' indices of one input.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SobolIndices {
    pub coefficient: String,
    /// First-order index S_j.
    pub first: Interval,
    /// Total index S_Tj.
    pub total: Interval,
}

/// The point estimates (S_j, S_Tj) of every input over the rows `rows` (f(B) centred on the
/// rows' mean).
fn estimate(f_a: &[f64], f_b: &[f64], f_ab: &[Vec<f64>], rows: &[usize]) -> Vec<(f64, f64)> {
    let all: Vec<f64> = rows
        .iter()
        .map(|&i| f_a[i])
        .chain(rows.iter().map(|&i| f_b[i]))
        .collect();
    let m = mean(&all);
    let var = all.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / all.len() as f64;
    let n = rows.len() as f64;
    f_ab.iter()
        .map(|ab| {
            let (mut first, mut total) = (0.0, 0.0);
            for &i in rows {
                first += (f_b[i] - m) * (ab[i] - f_a[i]);
                total += (f_a[i] - ab[i]) * (f_a[i] - ab[i]);
            }
            if var > 0.0 {
                (first / n / var, total / (2.0 * n) / var)
            } else {
                (0.0, 0.0)
            }
        })
        .collect()
}

/// First-order and total indices of each input from f(A), f(B) and f(AB_j) (`f_ab[j]`), with
/// `resamples` bootstrap resamples for intervals at `confidence` (two-sided); `seed` makes
/// them reproducible.
pub fn saltelli(
    names: &[String],
    f_a: &[f64],
    f_b: &[f64],
    f_ab: &[Vec<f64>],
    resamples: usize,
    confidence: f64,
    seed: u64,
) -> Vec<SobolIndices> {
    let n = f_a.len();
    let rows: Vec<usize> = (0..n).collect();
    let point = estimate(f_a, f_b, f_ab, &rows);
    let k = f_ab.len();
    let mut boot: Vec<(Vec<f64>, Vec<f64>)> = vec![(Vec::new(), Vec::new()); k];
    for r in 0..resamples {
        let pick: Vec<usize> = (0..n)
            .map(|i| rng::below(seed, 0xB007 + r as u64, i as u64, n as u32) as usize)
            .collect();
        for (j, (s, t)) in estimate(f_a, f_b, f_ab, &pick).into_iter().enumerate() {
            boot[j].0.push(s);
            boot[j].1.push(t);
        }
    }
    let tail = (1.0 - confidence) / 2.0;
    let interval = |value: f64, v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        Interval {
            value,
            lo: quantile(v, tail),
            hi: quantile(v, 1.0 - tail),
        }
    };
    names
        .iter()
        .zip(point)
        .zip(boot.iter_mut())
        .map(|((name, (s, t)), (bs, bt))| SobolIndices {
            coefficient: name.clone(),
            first: interval(s, bs),
            total: interval(t, bt),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::uncertainty::design::{Design, Marginal, Method};
    use std::f64::consts::PI;

    /// The Ishigami function, a = 7, b = 0.1 (T. Ishigami and T. Homma, 1990).
    fn ishigami(x: &[f64]) -> f64 {
        x[0].sin() + 7.0 * x[1].sin().powi(2) + 0.1 * x[2].powi(4) * x[0].sin()
    }

    /// Saltelli's indices of the Ishigami function plus `offset` over N = `n` Sobol' points,
    /// with `resamples` bootstrap resamples.
    fn ishigami_indices(n: usize, offset: f64, resamples: usize, seed: u64) -> Vec<SobolIndices> {
        let marginals = vec![Marginal::Uniform { lo: -PI, hi: PI }; 3];
        let d = Design::new(Method::Sobol, 0, n, marginals, &[]).unwrap();
        let f = |x: &[f64]| ishigami(x) + offset;
        let a: Vec<Vec<f64>> = (0..n).map(|i| d.point(0, i)).collect();
        let b: Vec<Vec<f64>> = (0..n).map(|i| d.point(1, i)).collect();
        let f_a: Vec<f64> = a.iter().map(|x| f(x)).collect();
        let f_b: Vec<f64> = b.iter().map(|x| f(x)).collect();
        let f_ab: Vec<Vec<f64>> = (0..3)
            .map(|j| {
                (0..n)
                    .map(|i| {
                        let mut x = a[i].clone();
                        x[j] = b[i][j];
                        f(&x)
                    })
                    .collect()
            })
            .collect();
        let names: Vec<String> = ["x1", "x2", "x3"].map(String::from).to_vec();
        saltelli(&names, &f_a, &f_b, &f_ab, resamples, 0.95, seed)
    }

    #[test]
    fn uncertainty_saltelli_recovers_the_ishigami_indices() {
        let idx = ishigami_indices(1 << 14, 0.0, 100, 1);
        let s1 = [0.3139, 0.4424, 0.0];
        let st = [0.5576, 0.4424, 0.2437];
        for j in 0..3 {
            let i = &idx[j];
            assert!(
                (i.first.value - s1[j]).abs() < 0.02,
                "S{} = {:?}",
                j + 1,
                i.first
            );
            assert!(
                (i.total.value - st[j]).abs() < 0.02,
                "ST{} = {:?}",
                j + 1,
                i.total
            );
            assert!(i.first.lo <= i.first.value && i.first.value <= i.first.hi);
            assert!(i.total.hi - i.total.lo < 0.1);
        }
    }

    #[test]
    fn uncertainty_saltelli_first_order_does_not_depend_on_the_output_mean() {
        // Ishigami plus a large constant (a tactical diameter is 200 m give or take 10): the
        // indices are those of Ishigami, and the first-order intervals stay as narrow.
        let plain = ishigami_indices(1 << 10, 0.0, 200, 7);
        let shifted = ishigami_indices(1 << 10, 1000.0, 200, 7);
        for (p, s) in plain.iter().zip(&shifted) {
            assert!((p.first.value - s.first.value).abs() < 1e-6, "{p:?} {s:?}");
            assert!((p.total.value - s.total.value).abs() < 1e-9, "{p:?} {s:?}");
            assert!(s.first.hi - s.first.lo < 0.3, "{s:?}");
        }
    }

    #[test]
    fn uncertainty_rank_correlations_rank_the_driving_input_first() {
        let names: Vec<String> = ["weak", "strong"].map(String::from).to_vec();
        let d = Design::new(
            Method::Lhs,
            2,
            400,
            vec![Marginal::Uniform { lo: 0.0, hi: 1.0 }; 2],
            &[],
        )
        .unwrap();
        let pts: Vec<Vec<f64>> = (0..400).map(|i| d.point(0, i)).collect();
        let inputs: Vec<Vec<f64>> = (0..2).map(|j| pts.iter().map(|p| p[j]).collect()).collect();
        let y: Vec<Option<f64>> = pts
            .iter()
            .map(|p| Some(0.1 * p[0] - 3.0 * p[1].powi(3)))
            .collect();
        let r = rank_correlations(&names, &inputs, &y);
        assert_eq!(r[0].coefficient, "strong");
        assert!(r[0].spearman < -0.95);
        assert!(r[1].spearman.abs() < 0.2);
    }
}
