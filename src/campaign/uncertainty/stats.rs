//! The statistics of a set of samples: the one-sided Wilson bound of a pass probability,
//! quantiles, ranks and rank correlation.

use super::normal::inverse_cdf;

/// The one-sided lower bound at `confidence` of a binomial proportion with `passes` successes
/// in `n` trials, by the Wilson score interval (E. B. Wilson, JASA 22, 1927):
/// (p + z^2/2n - z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n), z = Phi^-1(confidence).
/// 0 when `n` is 0.
pub fn wilson_lower(passes: usize, n: usize, confidence: f64) -> f64 {
    if n == 0 {
        return 0.0;
    }
    let n_f = n as f64;
    let p = passes as f64 / n_f;
    let z = inverse_cdf(confidence);
    let z2 = z * z;
    let centre = p + z2 / (2.0 * n_f);
    let spread = z * (p * (1.0 - p) / n_f + z2 / (4.0 * n_f * n_f)).sqrt();
    ((centre - spread) / (1.0 + z2 / n_f)).clamp(0.0, 1.0)
}

/// The `q` quantile (0..=1) of ascending `sorted` values, by linear interpolation between
/// order statistics (Hyndman and Fan's definition 7, that of R and NumPy); NaN when empty.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let h = (n - 1) as f64 * q.clamp(0.0, 1.0);
            let lo = h.floor() as usize;
            let hi = (lo + 1).min(n - 1);
            sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
        }
    }
}

/// The arithmetic mean; NaN when empty.
pub fn mean(x: &[f64]) -> f64 {
    if x.is_empty() {
        f64::NAN
    } else {
        x.iter().sum::<f64>() / x.len() as f64
    }
}

/// The ranks 1..=n of `x`, ties given their average rank.
pub fn ranks(x: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut r = vec![0.0; x.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && x[order[j + 1]] == x[order[i]] {
            j += 1;
        }
        let average = (i + j) as f64 / 2.0 + 1.0;
        for &o in &order[i..=j] {
            r[o] = average;
        }
        i = j + 1;
    }
    r
}

/// Pearson's correlation of `x` and `y` (equal lengths); 0 when either is constant.
pub fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let (mx, my) = (mean(x), mean(y));
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    if sxx > 0.0 && syy > 0.0 {
        sxy / (sxx * syy).sqrt()
    } else {
        0.0
    }
}

/// Spearman's rank correlation: Pearson's of the ranks (C. Spearman, 1904).
pub fn spearman(x: &[f64], y: &[f64]) -> f64 {
    pearson(&ranks(x), &ranks(y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uncertainty_wilson_bound_matches_the_formula_and_its_limits() {
        // 95 of 100 at 95 %: z = 1.6449, bound 0.9008 (worked by hand from the formula)
        let b = wilson_lower(95, 100, 0.95);
        assert!((b - 0.900_8).abs() < 5e-4, "{b}");
        // all pass: the bound is n / (n + z^2) below 1
        let z2 = 1.644_853_626_951_472_2f64.powi(2);
        assert!((wilson_lower(200, 200, 0.95) - 200.0 / (200.0 + z2)).abs() < 1e-12);
        assert_eq!(wilson_lower(0, 50, 0.95), 0.0);
        assert_eq!(wilson_lower(0, 0, 0.95), 0.0);
        assert!(wilson_lower(50, 100, 0.99) < wilson_lower(50, 100, 0.9));
    }

    #[test]
    fn uncertainty_quantiles_ranks_and_spearman() {
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile(&x, 0.5), 3.0);
        assert_eq!(quantile(&x, 0.05), 1.2);
        assert_eq!(quantile(&x, 1.0), 5.0);
        assert_eq!(ranks(&[3.0, 1.0, 3.0, 2.0]), [3.5, 1.0, 3.5, 2.0]);
        let y: Vec<f64> = x.iter().map(|v: &f64| v.powi(3)).collect();
        assert!((spearman(&x, &y) - 1.0).abs() < 1e-15);
        let z: Vec<f64> = x.iter().map(|v| -v.exp()).collect();
        assert!((spearman(&x, &z) + 1.0).abs() < 1e-15);
        assert_eq!(pearson(&x, &[1.0; 5]), 0.0);
    }
}
