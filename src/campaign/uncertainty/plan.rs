//! The `uncertainty` block of a campaign as validated: each coefficient key or pattern
//! resolved against the vessel's perturbable keys ([`crate::dataset::keys`]), the
//! distributions checked and turned into marginals about the nominal values, and the design
//! the cases share.
//!
//! ```yaml
//! uncertainty:
//!   samples: 200
//!   method: lhs                       # lhs (default) | sobol | random
//!   seed: 7
//!   confidence: 0.95
//!   traces: 2                         # the first 2 samples keep their traces
//!   coefficients:
//!     "hydrodynamics.*": {rel_sd: 0.10}
//!     cross_flow.Cd: {rel_sd: 0.20}
//!     M_q: {rel_range: 0.3}           # bare name: hydrodynamics.M_q
//!     mass.zG: {range: [-0.40, -0.33]}
//!   correlate: [[M_q, Z_q, 0.5]]
//! ```
//!
//! A pattern (`*`, `?`) covers the matching keys whose nominal value is not 0 (a coefficient
//! at 0 is absent from the data set); an explicit key must exist, and a relative distribution
//! needs a non-zero nominal value. Later entries override earlier ones for the keys they both
//! cover, so `"hydrodynamics.*": {rel_sd: 0.1}` followed by `M_q: {rel_sd: 0.3}` widens M_q only.

use serde_saphyr::{Location, Spanned};

use super::design::{Design, Marginal, Method};
use super::sobol::max_dimensions;
use crate::campaign::spec::{DistributionSpec, UncertaintySpec};
use crate::dataset::keys::{scalar_keys, value};
use crate::physics::vessel::VesselData;

/// The most samples a block may ask for.
pub const MAX_SAMPLES: i64 = 1_000_000;

/// One problem: where, the YAML path, the message.
pub type PlanProblem = (Location, String, String);

/// One uncertain coefficient.
#[derive(Debug, Clone, PartialEq)]
pub struct Input {
    /// The vessel-file key, section-qualified (`hydrodynamics.M_q`).
    pub key: String,
    /// The data set's value.
    pub nominal: f64,
    pub marginal: Marginal,
    /// The distribution as written, for records (`rel_sd 0.1`).
    pub text: String,
}

/// A validated `uncertainty` block.
#[derive(Debug, Clone)]
pub struct UncertaintyPlan {
    /// The number of sampled vessels N (the A rows with `method: sobol`).
    pub samples: usize,
    pub method: Method,
    pub seed: u64,
    pub confidence: f64,
    /// The first K samples keep their traces.
    pub traces: usize,
    pub inputs: Vec<Input>,
    /// (key A, key B, rho) as resolved.
    pub correlations: Vec<(String, String, f64)>,
    pub design: Design,
}

impl UncertaintyPlan {
    /// The runs per case besides the nominal one: N, or N (k + 2) with `method: sobol`
    /// (Saltelli's A, B and AB_j matrices).
    pub fn runs(&self) -> usize {
        match self.method {
            Method::Sobol => self.samples * (self.inputs.len() + 2),
            _ => self.samples,
        }
    }

    /// The input values of run `r` (0..[`Self::runs`]): A rows first (the samples 0..N),
    /// then B, then AB_0, AB_1, ... (A with column j from B).
    pub fn run_point(&self, r: usize) -> Vec<f64> {
        let n = self.samples;
        match r / n {
            0 => self.design.point(0, r),
            1 => self.design.point(1, r - n),
            m => {
                let (j, i) = (m - 2, r % n);
                let mut x = self.design.point(0, i);
                x[j] = self.design.point(1, i)[j];
                x
            }
        }
    }

    /// The keys, in input order.
    pub fn keys(&self) -> Vec<String> {
        self.inputs.iter().map(|i| i.key.clone()).collect()
    }
}

/// `*` and `?` glob match over whole strings.
pub fn glob(pattern: &str, text: &str) -> bool {
    fn go(p: &[char], s: &[char]) -> bool {
        match p.first() {
            None => s.is_empty(),
            Some('*') => (0..=s.len()).any(|i| go(&p[1..], &s[i..])),
            Some('?') => !s.is_empty() && go(&p[1..], &s[1..]),
            Some(c) => s.first() == Some(c) && go(&p[1..], &s[1..]),
        }
    }
    let p: Vec<char> = pattern.chars().collect();
    let s: Vec<char> = text.chars().collect();
    go(&p, &s)
}

/// A key as written, section-qualified (a bare name is a hydrodynamic coefficient).
pub fn qualified(key: &str) -> String {
    if key.contains('.') {
        key.to_string()
    } else {
        format!("hydrodynamics.{key}")
    }
}

/// Checks `spec` (at YAML path `at`, e.g. `uncertainty` or `manoeuvres[2].uncertainty`)
/// against the vessel data and builds its plan; every problem is returned.
pub fn plan_uncertainty(
    spec: &Spanned<UncertaintySpec>,
    at: &str,
    data: &VesselData,
) -> Result<UncertaintyPlan, Vec<PlanProblem>> {
    let u = &spec.value;
    let mut problems: Vec<PlanProblem> = Vec::new();
    let mut bad = |loc: Location, key: &str, message: String| {
        problems.push((loc, format!("{at}.{key}"), message));
    };
    let samples = u.samples.value;
    if !(1..=MAX_SAMPLES).contains(&samples) {
        bad(
            u.samples.referenced,
            "samples",
            format!("expected an integer from 1 to {MAX_SAMPLES}, found {samples}"),
        );
    }
    let method = match u.method.as_ref().map(|m| (m, m.value.as_str())) {
        None | Some((_, "lhs")) => Method::Lhs,
        Some((_, "sobol")) => Method::Sobol,
        Some((_, "random")) => Method::Random,
        Some((m, other)) => {
            bad(
                m.referenced,
                "method",
                format!("unknown method `{other}`: expected lhs, sobol or random"),
            );
            Method::Lhs
        }
    };
    let confidence = u.confidence.as_ref().map_or(0.95, |c| c.value);
    if let Some(c) = &u.confidence
        && !(c.value > 0.5 && c.value < 1.0)
    {
        bad(
            c.referenced,
            "confidence",
            format!("expected a number in (0.5, 1), found {}", c.value),
        );
    }
    let traces = u.traces.as_ref().map_or(0, |t| t.value);
    if let Some(t) = &u.traces
        && !(0..=samples.max(0)).contains(&t.value)
    {
        bad(
            t.referenced,
            "traces",
            format!(
                "expected an integer from 0 to samples ({samples}), found {}",
                t.value
            ),
        );
    }
    // key -> (marginal, text), later entries overriding earlier ones
    let known = scalar_keys();
    let mut chosen: Vec<(String, f64, Marginal, String)> = Vec::new();
    if u.coefficients.value.0.is_empty() {
        bad(
            u.coefficients.referenced,
            "coefficients",
            "expected at least one coefficient key or pattern".into(),
        );
    }
    for (written, dist) in &u.coefficients.value.0 {
        let path = format!("coefficients.{written}");
        let pattern = qualified(written);
        let is_pattern = pattern.contains(['*', '?']);
        let keys: Vec<&String> = if is_pattern {
            known
                .iter()
                .filter(|k| glob(&pattern, k))
                .filter(|k| value(data, k).is_some_and(|v| v != 0.0))
                .collect()
        } else {
            known.iter().filter(|k| **k == pattern).collect()
        };
        if keys.is_empty() {
            let message = if is_pattern {
                format!(
                    "the pattern `{pattern}` matches no key with a non-zero value in the vessel \
                     file (keys are section-qualified: hydrodynamics.M_*, cross_flow.Cd, \
                     vortex.Cl, mass.zG)"
                )
            } else {
                let names: Vec<&str> = known.iter().map(String::as_str).collect();
                let hint = crate::yaml::nearest(&pattern, &names)
                    .map(|s| format!("; did you mean `{s}`?"))
                    .unwrap_or_default();
                format!(
                    "unknown vessel-file key `{pattern}`{hint} (uncertain keys: mass.*, hydrodynamics.*, cross_flow.Cd, vortex.Cl)"
                )
            };
            bad(dist.referenced, &path, message);
            continue;
        }
        for key in keys {
            let nominal = value(data, key).unwrap_or(0.0);
            match marginal(&dist.value, nominal) {
                Ok((m, text)) => {
                    chosen.retain(|(k, ..)| k != key);
                    chosen.push((key.clone(), nominal, m, text));
                }
                Err(message) => {
                    bad(dist.referenced, &path, format!("{key}: {message}"));
                    break;
                }
            }
        }
    }
    // file order of the keys, whatever the order of the entries
    chosen.sort_by_key(|(k, ..)| known.iter().position(|x| x == k));
    let inputs: Vec<Input> = chosen
        .into_iter()
        .map(|(key, nominal, marginal, text)| Input {
            key,
            nominal,
            marginal,
            text,
        })
        .collect();
    let mut correlations = Vec::new();
    let mut pairs = Vec::new();
    for (ci, c) in u.correlate.iter().enumerate() {
        let path = format!("correlate[{ci}]");
        let triple = match c.value.as_slice() {
            [a, b, rho] => match (a.as_str(), b.as_str(), rho.as_f64()) {
                (Some(a), Some(b), Some(rho)) => Some((qualified(a), qualified(b), rho)),
                _ => None,
            },
            _ => None,
        };
        let Some((a, b, rho)) = triple else {
            bad(c.referenced, &path, "expected [keyA, keyB, rho]".into());
            continue;
        };
        let find = |k: &str| inputs.iter().position(|i| i.key == k);
        match (find(&a), find(&b)) {
            (Some(ia), Some(ib)) if ia != ib && rho > -1.0 && rho < 1.0 => {
                if pairs
                    .iter()
                    .any(|&(x, y, _)| (x, y) == (ia, ib) || (x, y) == (ib, ia))
                {
                    bad(
                        c.referenced,
                        &path,
                        format!("{a} and {b} are correlated twice"),
                    );
                }
                pairs.push((ia, ib, rho));
                correlations.push((a, b, rho));
            }
            (Some(_), Some(_)) => bad(
                c.referenced,
                &path,
                "expected two different keys and rho in (-1, 1)".into(),
            ),
            (ia, _) => {
                let missing = if ia.is_none() { a } else { b };
                bad(
                    c.referenced,
                    &path,
                    format!("`{missing}` is not one of the uncertain coefficients"),
                );
            }
        }
    }
    if method == Method::Sobol && 2 * inputs.len() > max_dimensions() {
        let loc = u.method.as_ref().map_or(spec.referenced, |m| m.referenced);
        bad(
            loc,
            "method",
            format!(
                "sobol needs 2k = {} dimensions of the sequence for Saltelli's A and B \
                 matrices, at most {} are tabulated: use lhs, or fewer coefficients",
                2 * inputs.len(),
                max_dimensions()
            ),
        );
    }
    if !problems.is_empty() {
        return Err(problems);
    }
    let seed = u.seed.as_ref().map_or(1, |s| s.value);
    let marginals = inputs.iter().map(|i| i.marginal).collect();
    let design = Design::new(method, seed, samples as usize, marginals, &pairs)
        .map_err(|e| vec![(spec.referenced, format!("{at}.correlate"), e.to_string())])?;
    Ok(UncertaintyPlan {
        samples: samples as usize,
        method,
        seed,
        confidence,
        traces: traces as usize,
        inputs,
        correlations,
        design,
    })
}

/// The marginal of a distribution about `nominal`, and its text.
fn marginal(d: &DistributionSpec, nominal: f64) -> Result<(Marginal, String), String> {
    let given = [
        d.rel_sd.is_some(),
        d.rel_range.is_some(),
        d.sd.is_some(),
        d.range.is_some(),
    ];
    if given.iter().filter(|g| **g).count() != 1 {
        return Err("expected exactly one of rel_sd, rel_range, sd, range".into());
    }
    let positive = |name: &str, x: f64| {
        if x > 0.0 && x.is_finite() {
            Ok(x)
        } else {
            Err(format!("{name} must be a finite number > 0, found {x}"))
        }
    };
    let relative = |name: &str| {
        if nominal == 0.0 {
            Err(format!(
                "its nominal value is 0, so a relative {name} is no spread: give sd or range"
            ))
        } else {
            Ok(())
        }
    };
    if let Some(r) = d.rel_sd {
        let r = positive("rel_sd", r)?;
        relative("rel_sd")?;
        let sd = r * nominal.abs();
        return Ok((
            Marginal::Normal { mean: nominal, sd },
            format!("normal, rel_sd {r}"),
        ));
    }
    if let Some(r) = d.rel_range {
        let r = positive("rel_range", r)?;
        relative("rel_range")?;
        let h = r * nominal.abs();
        return Ok((
            Marginal::Uniform {
                lo: nominal - h,
                hi: nominal + h,
            },
            format!("uniform, rel_range {r}"),
        ));
    }
    if let Some(sd) = d.sd {
        let sd = positive("sd", sd)?;
        return Ok((
            Marginal::Normal { mean: nominal, sd },
            format!("normal, sd {sd}"),
        ));
    }
    match d.range.as_deref() {
        Some(&[lo, hi]) if lo < hi && lo.is_finite() && hi.is_finite() => Ok((
            Marginal::Uniform { lo, hi },
            format!("uniform, range [{lo}, {hi}]"),
        )),
        _ => Err("range must be [lo, hi] with lo < hi".into()),
    }
}
