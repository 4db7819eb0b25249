//! Uncertainty campaigns (issue 12): the probability that each requirement is met when the
//! coefficients of the data set are uncertain.
//!
//! The mathematics, blind to submarines:
//! - [`rng`]: the counter-based random stream (a hash of seed, stream and index).
//! - [`normal`]: the normal CDF and its inverse.
//! - [`sobol`]: the unscrambled Sobol' sequence with the Joe-Kuo direction numbers.
//! - [`design`]: sampling designs (Latin hypercube, Sobol', random), marginals, correlation.
//! - [`stats`]: the Wilson bound of P(pass), quantiles, ranks.
//! - [`sensitivity`]: rank correlations and Saltelli's Sobol'-index estimators.
//!
//! The campaign side:
//! - [`plan`]: the `uncertainty` block validated against the vessel file, and its design.
//! - [`record`]: the samples' results, their summary in results.json (P(pass), Wilson bound,
//!   quantiles, failed samples, sensitivities), the verdicts a probability target decides,
//!   and `uncertainty/<case id>.csv`.
//!
//! The runner ([`super::runner`]) runs every case's nominal vessel as before, then the N
//! sampled vessels (N (k + 2) runs with `method: sobol`) on the worker threads, each sample's
//! vessel derived again from the data set with the sampled values
//! ([`crate::dataset::keys::with_values`]), trimmed on its own, steered by the autopilot
//! designed on the nominal vessel ([`crate::manoeuvre::Manoeuvre::prepare_designed`]).
//! Sample i's values depend only on the design and i, and each run only on them, so the
//! results are bit-identical for any `--jobs` and `--shard`.

pub mod design;
pub mod normal;
pub mod plan;
pub mod record;
pub mod rng;
pub mod sensitivity;
pub mod sobol;
pub mod stats;
