//! subsim: a declarative test-campaign runner over a 6-DOF submarine manoeuvring simulator.
//!
//! Data flows one way: vessel data -> model (forces) -> integrator -> manoeuvres -> metrics ->
//! campaign -> comparison -> output -> report.

pub mod dataset;
pub mod physics;
