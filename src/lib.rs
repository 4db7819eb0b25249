//! subsim: a declarative test-campaign runner over a 6-DOF submarine manoeuvring simulator
//! (S. Thune, *Simulation of Submarine Manoeuvring*, KTH 2015, as restated in docs/model.md).
//!
//! Data flows one way. The modules in layer order, lowest first: a module uses only the modules
//! listed before it (tests/module_graph.rs checks this, and that no files of a module form a
//! circle):
//!
//! | stage | module |
//! |---|---|
//! | YAML reading with positions (the parse pass of vessel files and campaigns) | [`yaml`] |
//! | model (forces), integrator, simulation loop, trim, the sample and its channel table | [`physics`] |
//! | vessel data file -> validated vessel | [`dataset`] |
//! | output file formats and sinks (CSV, MCAP, JSON, JUnit XML; atomic writes) | [`output`] |
//! | linearised model (modes, LQR) | [`linear`] |
//! | autopilots (control laws designed on the linear model) | [`autopilot`] |
//! | manoeuvres (command logic, start conditions) | [`manoeuvre`] |
//! | metrics of a trajectory | [`metrics`] |
//! | reference series: reading, comparison, discrepancy localisation | [`compare`] |
//! | campaigns: spec, plan, prepare-and-run of a case, verdicts, results, JUnit mapping, safe operating envelopes | [`campaign`] |
//! | SVG line charts (verification figures, report) | [`plot`] |
//! | HTML campaign report from results.json and traces | [`report`] |
//! | subcommands of the binary | [`commands`] |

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
