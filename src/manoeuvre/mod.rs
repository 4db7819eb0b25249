//! Manoeuvres: the command logic of each test, as a [`Control`](crate::physics::simulate::Control)
//! for the simulation loop, and their start conditions.

mod check;
pub mod error;
mod pairs;
pub mod schedule;
pub mod start;
pub mod thesis;
pub mod trim;

pub use error::{ManoeuvreError, TrimFailure};
pub use start::{StartConditions, StartTrim};
pub use trim::{NeutralTrim, neutral_level_flight};
