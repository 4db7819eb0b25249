//! Manoeuvres: the command logic of each test, as a [`Control`](crate::physics::simulate::Control)
//! for the simulation loop, and their start conditions.

pub mod schedule;
pub mod start;
pub mod thesis;
