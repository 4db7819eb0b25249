//! Analytic problems with known solutions, shared by the integrator's tests and benchmarks.

use nalgebra::SVector;

use super::OdeSystem;

/// An [`OdeSystem`] with a known solution on a time span.
pub trait AnalyticProblem<const N: usize>: OdeSystem<N> {
    /// A short name for reports.
    fn name(&self) -> &'static str;
    /// The time span (t0, t_end) [s] the problem is meant to be integrated over.
    fn span(&self) -> (f64, f64);
    /// The exact solution; `exact(span().0)` is the initial value.
    fn exact(&self, t: f64) -> SVector<f64, N>;
}

/// y' = -λ y, y(0) = 1: y = exp(-λ t).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExponentialDecay {
    /// Rate λ [1/s].
    pub rate: f64,
}

impl OdeSystem<1> for ExponentialDecay {
    fn rhs(&self, _t: f64, y: &SVector<f64, 1>) -> SVector<f64, 1> {
        -self.rate * y
    }
}

impl AnalyticProblem<1> for ExponentialDecay {
    fn name(&self) -> &'static str {
        "exponential decay"
    }
    fn span(&self) -> (f64, f64) {
        (0.0, 10.0)
    }
    fn exact(&self, t: f64) -> SVector<f64, 1> {
        SVector::from([(-self.rate * t).exp()])
    }
}

/// x'' = -ω² x as (x, v), x(0) = 1, v(0) = 0: x = cos ωt, v = -ω sin ωt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicOscillator {
    /// Angular frequency ω [rad/s].
    pub omega: f64,
}

impl OdeSystem<2> for HarmonicOscillator {
    fn rhs(&self, _t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        SVector::from([y[1], -self.omega * self.omega * y[0]])
    }
}

impl AnalyticProblem<2> for HarmonicOscillator {
    fn name(&self) -> &'static str {
        "harmonic oscillator"
    }
    fn span(&self) -> (f64, f64) {
        (0.0, 20.0)
    }
    fn exact(&self, t: f64) -> SVector<f64, 2> {
        let (s, c) = (self.omega * t).sin_cos();
        SVector::from([c, -self.omega * s])
    }
}

/// The non-autonomous y' = y cos t, y(0) = 1: y = exp(sin t).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ExpOfSine;

impl OdeSystem<1> for ExpOfSine {
    fn rhs(&self, t: f64, y: &SVector<f64, 1>) -> SVector<f64, 1> {
        y * t.cos()
    }
}

impl AnalyticProblem<1> for ExpOfSine {
    fn name(&self) -> &'static str {
        "exp(sin t)"
    }
    fn span(&self) -> (f64, f64) {
        (0.0, 20.0)
    }
    fn exact(&self, t: f64) -> SVector<f64, 1> {
        SVector::from([t.sin().exp()])
    }
}

/// Prothero-Robinson, y' = λ (y - sin t) + cos t, y(0) = 0: y = sin t. Stiff for λ << -1; with
/// λ = -100 an explicit method is held to steps of about 3.3/|λ| by stability, not accuracy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProtheroRobinson {
    /// Stiffness λ [1/s], < 0.
    pub lambda: f64,
}

impl OdeSystem<1> for ProtheroRobinson {
    fn rhs(&self, t: f64, y: &SVector<f64, 1>) -> SVector<f64, 1> {
        SVector::from([self.lambda * (y[0] - t.sin()) + t.cos()])
    }
}

impl AnalyticProblem<1> for ProtheroRobinson {
    fn name(&self) -> &'static str {
        "Prothero-Robinson"
    }
    fn span(&self) -> (f64, f64) {
        (0.0, 10.0)
    }
    fn exact(&self, t: f64) -> SVector<f64, 1> {
        SVector::from([t.sin()])
    }
}

/// The logistic equation y' = r y (1 - y), y(0) = y0: y = 1 / (1 + (1/y0 - 1) e^(-r t)).
/// Nonlinear in y, so it exercises every order condition (linear problems test only some).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Logistic {
    /// Growth rate r [1/s].
    pub rate: f64,
    /// Initial value y0, in (0, 1).
    pub y0: f64,
}

impl OdeSystem<1> for Logistic {
    fn rhs(&self, _t: f64, y: &SVector<f64, 1>) -> SVector<f64, 1> {
        SVector::from([self.rate * y[0] * (1.0 - y[0])])
    }
}

impl AnalyticProblem<1> for Logistic {
    fn name(&self) -> &'static str {
        "logistic"
    }
    fn span(&self) -> (f64, f64) {
        (0.0, 10.0)
    }
    fn exact(&self, t: f64) -> SVector<f64, 1> {
        SVector::from([1.0 / (1.0 + (1.0 / self.y0 - 1.0) * (-self.rate * t).exp())])
    }
}
