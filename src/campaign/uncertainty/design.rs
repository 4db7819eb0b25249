//! A sampling design: N points in the space of k uncertain inputs, each input with its
//! marginal distribution, optionally correlated. Point i depends only on the design (method,
//! seed, N, marginals, correlations) and i: every case of a campaign draws the same boats
//! (common random numbers), whatever thread or shard runs it.
//!
//! - Latin hypercube (M. D. McKay, R. J. Beckman and W. J. Conover, Technometrics 21, 1979):
//!   per dimension a random permutation of the N strata (Fisher-Yates on the counter-based
//!   stream of [`super::rng`]), the point uniform inside its stratum, so each stratum
//!   [s/N, (s+1)/N) of each dimension holds exactly one point.
//! - Sobol': the unscrambled sequence of [`super::sobol`], points 1..=N (the origin, point 0,
//!   would map to an infinite normal score, and is skipped).
//! - random: independent uniforms of the stream.
//!
//! A design also has a second block of N points (block 1; block 0 is the design itself),
//! independent of the first: the B matrix of Saltelli's estimators (for Sobol', dimensions
//! k..2k of the same sequence).
//!
//! Marginals: normal (mean, sd) through the inverse normal CDF, or uniform on [lo, hi].
//! Correlation is imposed on the normal scores (a Gaussian copula, in the spirit of Iman and
//! Conover, Commun. Statist. B11, 1982, but point by point rather than by re-ranking a
//! finished design): the scores z = Phi^-1(u) of the correlated inputs are multiplied by the
//! Cholesky factor L of their correlation matrix, z' = L z, and each input takes its marginal
//! of z' (a uniform input through Phi(z')). The scores then have the asked correlation in
//! expectation (the uniforms a slightly smaller one, 6/pi asin(rho/2)); the Latin-hypercube
//! strata stay exact for every input outside the correlations and for the first of each
//! correlated group.

use super::normal::{cdf, inverse_cdf};
use super::rng;
use super::sobol::{Sobol, SobolError};

/// How the points of a design are placed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Latin hypercube (the default).
    #[default]
    Lhs,
    /// The unscrambled Sobol' sequence.
    Sobol,
    /// Independent uniforms.
    Random,
}

impl Method {
    /// The name used in campaign files.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Lhs => "lhs",
            Method::Sobol => "sobol",
            Method::Random => "random",
        }
    }
}

/// The distribution of one input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Marginal {
    /// Normal with this mean and standard deviation.
    Normal { mean: f64, sd: f64 },
    /// Uniform on [lo, hi].
    Uniform { lo: f64, hi: f64 },
}

impl Marginal {
    /// The value at the normal score `z`.
    fn at_score(self, z: f64) -> f64 {
        match self {
            Marginal::Normal { mean, sd } => mean + sd * z,
            Marginal::Uniform { lo, hi } => lo + (hi - lo) * cdf(z),
        }
    }

    /// The value at the uniform number `u` in (0, 1).
    fn at_uniform(self, u: f64) -> f64 {
        match self {
            Marginal::Normal { mean, sd } => mean + sd * inverse_cdf(u),
            Marginal::Uniform { lo, hi } => lo + (hi - lo) * u,
        }
    }
}

/// Why a design cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    #[error("a design needs at least one sample")]
    NoSamples,
    #[error(transparent)]
    Sobol(#[from] SobolError),
    #[error("the Sobol' sequence has at most 2^32 - 2 usable points, {0} were asked")]
    TooManySobolPoints(usize),
    #[error("correlation {rho} between inputs {a} and {b}: expected a number in (-1, 1)")]
    BadCorrelation { a: usize, b: usize, rho: f64 },
    #[error("the correlations given are not a valid correlation matrix (not positive definite)")]
    NotPositiveDefinite,
}

/// A design of `n` points over the marginals (see the module docs).
#[derive(Debug, Clone)]
pub struct Design {
    pub method: Method,
    pub seed: u64,
    pub n: usize,
    pub marginals: Vec<Marginal>,
    /// The correlated inputs, and the Cholesky factor of their correlation matrix (row-major,
    /// lower triangle).
    correlated: Vec<usize>,
    cholesky: Vec<Vec<f64>>,
    /// Per block and dimension, the permutation of the strata (Latin hypercube).
    strata: Vec<Vec<Vec<u32>>>,
    /// The sequence, over 2k dimensions (Sobol').
    sobol: Option<Sobol>,
}

impl Design {
    /// Builds a design; `correlations` are (input a, input b, rho) with a != b.
    pub fn new(
        method: Method,
        seed: u64,
        n: usize,
        marginals: Vec<Marginal>,
        correlations: &[(usize, usize, f64)],
    ) -> Result<Design, DesignError> {
        if n == 0 {
            return Err(DesignError::NoSamples);
        }
        let k = marginals.len();
        let mut correlated: Vec<usize> = correlations.iter().flat_map(|c| [c.0, c.1]).collect();
        correlated.sort_unstable();
        correlated.dedup();
        let m = correlated.len();
        let mut matrix = vec![vec![0.0; m]; m];
        for (i, row) in matrix.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        for &(a, b, rho) in correlations {
            if !(rho > -1.0 && rho < 1.0) || a == b {
                return Err(DesignError::BadCorrelation { a, b, rho });
            }
            let ia = correlated.binary_search(&a).unwrap_or(0);
            let ib = correlated.binary_search(&b).unwrap_or(0);
            matrix[ia][ib] = rho;
            matrix[ib][ia] = rho;
        }
        let cholesky = cholesky(&matrix).ok_or(DesignError::NotPositiveDefinite)?;
        let (strata, sobol) = match method {
            Method::Lhs => {
                let strata = (0..2u64)
                    .map(|block| {
                        (0..k)
                            .map(|j| permutation(seed, stream(block, j, 1), n))
                            .collect()
                    })
                    .collect();
                (strata, None)
            }
            Method::Sobol => {
                if n > (u32::MAX - 1) as usize {
                    return Err(DesignError::TooManySobolPoints(n));
                }
                (Vec::new(), Some(Sobol::new(2 * k)?))
            }
            Method::Random => (Vec::new(), None),
        };
        Ok(Design {
            method,
            seed,
            n,
            marginals,
            correlated,
            cholesky,
            strata,
            sobol,
        })
    }

    /// The number of inputs k.
    pub fn dims(&self) -> usize {
        self.marginals.len()
    }

    /// The uniform numbers of point `i` of `block` (0: the design, 1: its independent twin),
    /// before correlation.
    pub fn unit(&self, block: usize, i: usize) -> Vec<f64> {
        let k = self.dims();
        (0..k)
            .map(|j| match self.method {
                Method::Lhs => {
                    let s = self.strata[block][j][i];
                    let jitter = rng::uniform(self.seed, stream(block as u64, j, 2), i as u64);
                    (f64::from(s) + jitter) / self.n as f64
                }
                Method::Sobol => match &self.sobol {
                    Some(s) => s.coordinate(i as u32 + 1, block * k + j),
                    None => f64::NAN,
                },
                Method::Random => rng::uniform(self.seed, stream(block as u64, j, 3), i as u64),
            })
            .collect()
    }

    /// The input values of point `i` of `block` (0: the design).
    pub fn point(&self, block: usize, i: usize) -> Vec<f64> {
        let u = self.unit(block, i);
        let mut x: Vec<f64> = u
            .iter()
            .zip(&self.marginals)
            .map(|(u, m)| m.at_uniform(*u))
            .collect();
        if !self.correlated.is_empty() {
            let z: Vec<f64> = self.correlated.iter().map(|&j| inverse_cdf(u[j])).collect();
            for (r, &j) in self.correlated.iter().enumerate() {
                let zr: f64 = (0..=r).map(|c| self.cholesky[r][c] * z[c]).sum();
                x[j] = self.marginals[j].at_score(zr);
            }
        }
        x
    }
}

/// The stream number of (block, dimension, purpose).
fn stream(block: u64, dim: usize, purpose: u64) -> u64 {
    (block << 56) ^ (purpose << 48) ^ dim as u64
}

/// A random permutation of 0..n (Fisher-Yates, each swap drawn from the stream).
fn permutation(seed: u64, stream: u64, n: usize) -> Vec<u32> {
    let mut p: Vec<u32> = (0..n as u32).collect();
    for i in (1..n).rev() {
        let j = rng::below(seed, stream, i as u64, i as u32 + 1) as usize;
        p.swap(i, j);
    }
    p
}

/// The lower Cholesky factor of a symmetric matrix, `None` if it is not positive definite.
pub fn cholesky(a: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let n = a.len();
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            if i == j {
                let d = a[i][i] - s;
                if d.is_nan() || d <= 1e-12 {
                    return None;
                }
                l[i][j] = d.sqrt();
            } else {
                l[i][j] = (a[i][j] - s) / l[j][j];
            }
        }
    }
    Some(l)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::uncertainty::stats::{mean, pearson};

    fn std_normals(k: usize) -> Vec<Marginal> {
        vec![Marginal::Normal { mean: 0.0, sd: 1.0 }; k]
    }

    #[test]
    fn uncertainty_lhs_hits_each_stratum_once_per_dimension() {
        let n = 97;
        let d = Design::new(Method::Lhs, 5, n, std_normals(4), &[]).unwrap();
        for block in 0..2 {
            for j in 0..4 {
                let mut hit = vec![0; n];
                for i in 0..n {
                    let u = d.unit(block, i)[j];
                    hit[(u * n as f64) as usize] += 1;
                }
                assert!(hit.iter().all(|h| *h == 1), "block {block} dim {j}");
            }
        }
        // the two blocks and the dimensions are different permutations
        assert_ne!(d.unit(0, 3), d.unit(1, 3));
    }

    #[test]
    fn uncertainty_normal_marginals_have_their_mean_and_sd() {
        let n = 20_000;
        for method in [Method::Lhs, Method::Random, Method::Sobol] {
            let marginals = vec![
                Marginal::Normal { mean: 3.0, sd: 0.5 },
                Marginal::Uniform { lo: -1.0, hi: 2.0 },
            ];
            let d = Design::new(method, 11, n, marginals, &[]).unwrap();
            let pts: Vec<Vec<f64>> = (0..n).map(|i| d.point(0, i)).collect();
            let x: Vec<f64> = pts.iter().map(|p| p[0]).collect();
            let m = mean(&x);
            let sd = (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1) as f64).sqrt();
            // standard error of the mean 0.0035, of the sd 0.0025 (random); LHS and Sobol' closer
            assert!((m - 3.0).abs() < 0.015, "{method:?} mean {m}");
            assert!((sd - 0.5).abs() < 0.012, "{method:?} sd {sd}");
            let y: Vec<f64> = pts.iter().map(|p| p[1]).collect();
            assert!(y.iter().all(|v| (-1.0..=2.0).contains(v)));
            assert!((mean(&y) - 0.5).abs() < 0.03, "{method:?}");
        }
    }

    #[test]
    fn uncertainty_correlation_is_achieved_on_the_normal_scores() {
        let n = 10_000;
        let d = Design::new(
            Method::Lhs,
            3,
            n,
            std_normals(3),
            &[(0, 2, 0.7), (1, 2, -0.3)],
        )
        .unwrap();
        let pts: Vec<Vec<f64>> = (0..n).map(|i| d.point(0, i)).collect();
        let col = |j: usize| pts.iter().map(|p| p[j]).collect::<Vec<f64>>();
        let (a, b, c) = (col(0), col(1), col(2));
        assert!((pearson(&a, &c) - 0.7).abs() < 0.03, "{}", pearson(&a, &c));
        assert!((pearson(&b, &c) + 0.3).abs() < 0.03, "{}", pearson(&b, &c));
        assert!(pearson(&a, &b).abs() < 0.03);
        assert!(matches!(
            Design::new(
                Method::Lhs,
                3,
                10,
                std_normals(3),
                &[(0, 1, 0.9), (1, 2, 0.9), (0, 2, -0.9)]
            ),
            Err(DesignError::NotPositiveDefinite)
        ));
    }

    #[test]
    fn uncertainty_points_depend_only_on_design_and_index() {
        let a = Design::new(Method::Lhs, 9, 50, std_normals(5), &[(0, 1, 0.5)]).unwrap();
        let b = a.clone();
        let forward: Vec<Vec<f64>> = (0..50).map(|i| a.point(0, i)).collect();
        let backward: Vec<Vec<f64>> = (0..50).rev().map(|i| b.point(0, i)).collect();
        for (i, p) in forward.iter().enumerate() {
            assert_eq!(p, &backward[49 - i]);
        }
    }
}
