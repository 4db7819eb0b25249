//! Default integrator settings for the submarine model.
//!
//! Dormand-Prince 5(4) with the per-state absolute tolerances of the reference series
//! (docs/model.md Sec. 13.1) scaled down by `ATOL_SCALE`, relative tolerance `RTOL` and a largest step
//! of `H_MAX`. These meet the reference tolerances with a wide margin (see `tests/reference.rs`
//! and docs/verification.md).

use nalgebra::SVector;

use super::integrator::{Method, SolverOptions};
use super::state::N_STATES;

/// Default relative tolerance.
pub const RTOL: f64 = 1e-7;
/// Scale applied to the reference absolute tolerances.
pub const ATOL_SCALE: f64 = 0.1;
/// Default largest step [s].
pub const H_MAX: f64 = 2.0;
/// Default step budget (accepted + rejected) per run.
pub const MAX_STEPS: usize = 2_000_000;

/// Default work budget of one run: right-hand-side evaluations (a campaign's `budget:` sets
/// another). The largest run of the shipped campaigns (`campaigns/*.yaml`, the 20/20 zig-zag
/// at 12 kn of nightly.yaml) takes 7,498; the default is over 130 times that, about 3 s of
/// computing.
pub const MAX_RHS_EVALS: u64 = 1_000_000;

/// Absolute tolerances of docs/model.md Sec. 13.1 per state: u v w p q r 1e-6; phi theta psi 1e-7;
/// x0 y0 z0 1e-4; planes 1e-7; n 1e-4.
pub fn reference_atol() -> [f64; N_STATES] {
    let mut a = [0.0; N_STATES];
    for (i, x) in a.iter_mut().enumerate() {
        *x = match i {
            0..=5 => 1e-6,
            6..=8 => 1e-7,
            9..=11 => 1e-4,
            12..=16 => 1e-7,
            _ => 1e-4,
        };
    }
    a
}

/// Adaptive settings with relative tolerance `rtol` and absolute tolerances `atol_scale` times
/// the reference ones.
pub fn adaptive(rtol: f64, atol_scale: f64, h_max: f64) -> SolverOptions<N_STATES> {
    SolverOptions {
        method: Method::Adaptive {
            rtol,
            atol: SVector::from(reference_atol().map(|a| a * atol_scale)),
            h_max,
            h_init: None,
        },
        max_steps: MAX_STEPS,
        max_rhs_evals: MAX_RHS_EVALS,
        wall_limit: None,
    }
}

/// The default settings.
pub fn default_solver() -> SolverOptions<N_STATES> {
    adaptive(RTOL, ATOL_SCALE, H_MAX)
}
