//! Comparison of subsim runs with reference series: the legacy simulator's output files and
//! subsim's own `trace.csv` (project issue 5).
//!
//! Data flow:
//!
//! 1. **Read** a reference file into a [`ReferenceSeries`], a column table in SI units keyed by
//!    trace channel name ([`read_reference`] detects the layout; [`read_legacy`],
//!    [`parse_legacy`] for the legacy matrix of thesis Sec. 6, whose units come from its `#`
//!    header line or from a [`LegacyUnits`] map; [`ReferenceSeries::from_samples`] for a trace
//!    CSV read with [`read_trace_csv`](crate::output::read_trace_csv) or for a run).
//! 2. **Compare** a run's samples with it: resampled onto the reference time base by linear
//!    interpolation, per channel max |error|, RMS error and the time of the worst point, and a
//!    verdict against a [`Tolerance`] (a band, or a csv-compare style tube) given in the
//!    channel's user unit ([`compare`], [`compare_channel`]); scalar figures with
//!    [`metric_check`]. The result types serialise into results.json.
//! 3. **Localise** a discrepancy: [`localise`] ranks candidate model changes ([`Variant`]:
//!    cross-flow off, vortex off, one coefficient scaled by a best-fit factor) by the share of the
//!    mismatch each removes. It runs the model only through a caller's closure; [`apply`] turns a
//!    variant into a modified data set and model options, and [`coefficients_of_equation`] lists
//!    the candidates of one equation.
//!
//! Nothing here panics on file input or numerics: reading errors name file, line and column;
//! comparison errors name the channel; a failed run during localisation is an infinite residual.

mod agreement;
mod legacy;
mod localise;
mod series;
mod trace_rows;
mod units;
mod verdict;

pub use agreement::{
    ANGLE_NAMES, ANGLE_TOL_DEG, POS_TOL_FRACTION, POS_TOL_MIN_M, RPM_TOL, TraceAgreement,
    U_TOL_MPS, angles, trace_agreement,
};
pub use legacy::{ReferenceError, parse_legacy, read_legacy, read_reference};
pub use localise::{
    Candidate, FACTOR_RANGE, GOLDEN_EVALUATIONS, LocaliseError, Variant, VariantError, apply,
    apply_to_vessel, coefficients_of_equation, localise,
};
pub use series::{ReferenceSeries, ResampleError, Resampler, interpolate, range_on};
pub use units::{
    LEGACY_COLUMNS, LegacyColumn, LegacyUnits, Quantity, UNITS, Unit, UnitsError, UnknownUnit,
    legacy_column_index,
};
pub use verdict::{
    ChannelCheck, ChannelComparison, CompareError, Comparison, MetricCheck, Tolerance, compare,
    compare_channel, metric_check, user_unit,
};
