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

pub mod design;
pub mod normal;
pub mod plan;
pub mod rng;
pub mod sensitivity;
pub mod sobol;
pub mod stats;
