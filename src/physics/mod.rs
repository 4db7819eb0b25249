//! The manoeuvring model of Thune (KTH 2015) as restated in docs/model.md: no file I/O, no threads, no
//! notion of campaigns.
//!
//! - [`vessel`]: a validated data set and its derived quantities;
//! - [`state`]: the 18 states and their flat-vector mapping;
//! - [`coefficients`]: the prime coefficients, one field per data-set key;
//! - [`roots`]: Brent's method;
//! - [`ballast`]: emergency main-ballast blow and flooding (docs/model.md Sec. 16), a contribution;
//! - [`commands`]: the commanded plane angles, shaft speed and ballast valves;
//! - [`sample`]: the 26 output channels;
//! - [`channels`]: their table (names in file order, file units, the one SI <-> file conversion),
//!   which the trace files, the metrics and the comparison all look channels up in.

pub mod ballast;
pub mod channels;
pub mod coefficients;
pub mod commands;
pub mod contribution;
pub mod dynamics;
pub mod forces;
pub mod integrator;
pub mod neutral;
pub mod roots;
pub mod sample;
pub mod simulate;
pub mod solver;
pub mod state;
pub(crate) mod testing;
pub mod trim;
pub mod units;
pub mod vessel;
