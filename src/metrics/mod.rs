//! Metric extraction from a trajectory: the manoeuvring figures of IMO MSC.137(76), ITTC
//! 7.5-04-02-01 and the thesis (Ch. 6-7), computed from a run's output samples
//! ([`Sample`](crate::physics::sample::Sample): SI, angles in rad, psi not wrapped) and its
//! switch records ([`SwitchRecord`](crate::physics::simulate::SwitchRecord)), and the analytic
//! companions from the data set's linear coefficients.
//!
//! Every family is one function taking the samples (in time order, normally on a uniform grid),
//! where it needs them the switch records, and a small parameter struct, and returning
//! [`Metrics`]: an ordered map from a metric name that carries its unit (`tactical_diameter_m`,
//! `time_to_90_s`, `first_overshoot_deg`, `speed_loss_pct`, `_L` for ship lengths) to a
//! [`MetricValue`]: a number, a list (overshoots per execute, peaks, per-step values), a label
//! or a flag, or [`MetricValue::NotReached`] (JSON `null`) when the defining event did not happen
//! in the run (it surfaced before the heading changed by 180 deg, the run is empty, ...). A family
//! always returns all its names, in the order of its documentation table, and never panics.
//! Values are in the unit of their name: SI inside, converted once here at the edge.
//!
//! | family | function | module (definitions) |
//! |---|---|---|
//! | turning circle (IMO 4.2.3-4.2.4) | [`turning_circle`] | [`turning`] |
//! | zig-zag, horizontal and vertical (IMO 4.2.2, ITTC) | [`zigzag()`] | [`zigzag`](mod@zigzag) |
//! | control-system / hydroplane failure | [`failure`] | [`excursion`] |
//! | acceleration | [`acceleration`] | [`excursion`] |
//! | step responses, straight line | [`steps()`] | [`steps`](mod@steps) |
//! | meander (decay of the pitch oscillation) | [`meander`] | [`steps`](mod@steps) |
//! | value at a time, min/max, successive peaks of any channel | [`at_time`], [`extrema()`], [`peak_metrics`] | [`extrema`](mod@extrema) |
//! | closed loop: depth error, plane saturation, depth/course change | [`closed_loop()`] | [`closed_loop`](mod@closed_loop) |
//! | linear stability criteria, stern-plane reversal speed | [`analytic`](fn@analytic) | [`analytic`](mod@analytic) |
//!
//! Between output samples, crossing instants and values are interpolated linearly (the
//! definition behind `thesis_reported.yaml`) or, where the state gives the signal's rate, with
//! cubic Hermite polynomials whose end slopes are the kinematics of docs/model.md Sec. 11
//! ([`Interpolation`]). Extremes and peaks are refined with the parabola through the extreme
//! sample and its neighbours ([`Series::refine`]).

pub mod analytic;
pub mod bound;
pub mod closed_loop;
pub mod excursion;
pub mod extrema;
pub mod named;
pub mod series;
pub mod steps;
pub mod turning;
mod value;
pub mod zigzag;

#[cfg(test)]
mod testing;

pub use analytic::{
    analytic, depth_rate_per_stern_plane, horizontal_stability, stern_plane_reversal_speed,
    vertical_stability,
};
pub use bound::{EarlyValue, Growth, early_value, early_values, growth, unreached_bound};
pub use closed_loop::{ClosedLoopParams, closed_loop};
pub use excursion::{AccelerationParams, FailureParams, acceleration, failure};
pub use extrema::{Quantity, at_time, extrema, peak_metrics, peaks, value_at};
pub use named::named;
pub use series::{Interpolation, Peak, Series};
pub use steps::{MeanderParams, StepParams, meander, steps};
pub use turning::{TurningCircleParams, turning_circle};
pub use value::{MetricValue, Metrics};
pub use zigzag::{Plane, ZigZagParams, zigzag};
