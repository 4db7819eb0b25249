//! The safe operating envelope (issue 10): for each speed of a manoeuvre's `envelope`, the
//! band(s) of one numeric key (the start depth, an event's delay, ...) for which every required
//! criterion of the manoeuvre passes.
//!
//! - [`search`]: the search itself, blind to submarines: coarse samples, then bisection of every
//!   safe/unsafe change to the resolution.
//! - [`plan`]: the `envelope` key as written and validated, and the case of each run.
//! - [`run`]: the searches (manoeuvre x speed) in campaign order, sharded, on worker threads;
//!   a run is safe when the case fails no required criterion and did not error.
//! - [`file`]: `envelope.json` (per speed the bands, the boundaries as last safe and first
//!   unsafe value with the failed criterion, the runs against the grid), and its merge.
//!
//! An envelope is an analysis, not a requirement: it never changes the exit code of `subsim
//! run` (a bad `envelope` key is bad input, exit code 2, like any other).

pub mod file;
pub mod plan;
pub mod run;
pub mod search;
