//! subsim: a declarative test-campaign runner over a 6-DOF submarine manoeuvring simulator
//! (S. Thune, *Simulation of Submarine Manoeuvring*, KTH 2015, as restated in docs/model.md).
//!
//! Data flows one way:
//!
//! | stage | module |
//! |---|---|
//! | vessel data file -> validated vessel | [`dataset`] |
//! | model (forces), integrator, simulation loop | [`physics`] |
//! | manoeuvres (command logic, start conditions) | [`manoeuvre`] |
//! | output (CSV, MCAP, JSON; atomic writes) | [`output`] |
//! | reference series: reading, comparison, discrepancy localisation | [`compare`] |
//! | subcommands of the binary | [`commands`] |
//! | SVG line charts (verification figures, report) | [`plot`] |
//! | HTML campaign report from results.json and traces | [`report`] |

pub mod autopilot;
pub mod campaign;
pub mod commands;
pub mod compare;
pub mod dataset;
pub mod linear;
pub mod manoeuvre;
pub mod metrics;
pub mod output;
pub mod physics;
pub mod plot;
pub mod report;
pub mod yaml;
