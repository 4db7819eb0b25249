//! Manoeuvres: the command logic of each test, as a [`Control`](crate::physics::simulate::Control)
//! for the simulation loop, and their start conditions.
//!
//! A manoeuvre is read into the serde struct of its kind (one file per kind, keys carrying
//! their units: `speed_kn`, `rudder_deg`, `turn_s`), from campaign YAML through serde or from the
//! command line through [`Manoeuvre::from_pairs`]. [`Manoeuvre::prepare`] checks it against a
//! vessel and turns it into a [`PreparedRun`]: the [`RunSetup`](crate::physics::simulate::RunSetup),
//! the control, the trim it starts from (if any) and [`MetricHints`].
//!
//! | kind | file | thesis / standard |
//! |---|---|---|
//! | `straight_line` | [`straight_line`] | Sec 6.1 |
//! | `acceleration` | [`acceleration`] | Sec 6.3 |
//! | `turning_circle` | [`turning_circle`] | Sec 6.4 |
//! | `stern_plane_deflection` | [`stern_plane_deflection`] | Sec 6.5 |
//! | `step_response` | [`step_response`] | Sec 6.2, 7.5 |
//! | `meander` | [`meander`] | Sec 7.1 |
//! | `zigzag` | [`zigzag`] | Sec 7.4 |
//! | `control_system_failure` | [`control_system_failure`] | Sec 7.2 |
//! | `hydroplane_failure` | [`hydroplane_failure`] | Sec 7.3 |
//! | `pull_out` | [`pull_out`] | - |
//! | `neutral_level_flight` | [`neutral_level_flight`](mod@neutral_level_flight) | ISO 13643-5 3.3 |
//! | `depth_change` | [`depth_change`] | - (closed loop) |
//! | `course_change` | [`course_change`] | - (closed loop) |
//! | `casualty` | [`casualty`] | - (issue 10) |
//!
//! Each kind declares in its own file, beside its command logic, everything the rest of subsim
//! needs to know about it ([`registry`]): its name and keys with their units and defaults (the
//! `manoeuvre_spec!` struct and its key table `KEYS`), its metric family and its figure family
//! ([`Kind`]). The `kinds!` list below is the only list of kinds: it builds [`Manoeuvre`], its
//! [`Manoeuvre::KINDS`] and [`Manoeuvre::REGISTRY`], and the schema, the `--set` reader, the
//! metrics and the report read them from there.
//!
//! # Adding a kind
//!
//! A new kind touches three files:
//! 1. `src/manoeuvre/<kind>.rs` (new): the `manoeuvre_spec!` struct (name, keys with unit and
//!    default), `impl Plan` (checks and control) and `impl Kind` (metric and figure family);
//! 2. `src/manoeuvre/mod.rs` (this file): its `pub mod` and `pub use` lines, one line in
//!    `kinds!`, and a row in the table above;
//! 3. `README.md`: a row in the manoeuvre table naming its keys.
//!
//! A kind without `impl Kind` or `impl Plan` does not compile; one whose serde defaults disagree
//! with its key table, or that is missing from README.md, fails the registry tests
//! (`manoeuvre::registry_tests`). A new metric or figure family is a variant of [`MetricFamily`]
//! or [`FigureFamily`], and the compiler then points at the matches in `campaign::evaluate` and
//! `report::figures` that must handle it.
//!
//! Every kind also takes the start keys of [`start`] (`depth_m`, `heading_deg`, `initial_rpm`,
//! `start_trim`, `surface_limit_m`, `depth_limit_m`, `control`). Times are from the start of the run; the
//! duration is a run setting ([`RunSettings`]), not a manoeuvre key. Signs follow docs/model.md
//! Sec. 1.3: negative rudder turns to starboard, positive stern planes dive.

pub mod acceleration;
pub mod casualty;
mod check;
pub mod control_system_failure;
pub mod course_change;
pub mod depth_change;
pub mod error;
pub mod hydroplane_failure;
pub mod meander;
pub mod neutral_level_flight;
mod pairs;
mod prepare;
pub mod pull_out;
pub mod registry;
#[cfg(test)]
pub(crate) mod registry_tests;
pub mod schedule;
pub mod start;
pub mod step_response;
pub mod stern_plane_deflection;
pub mod straight_line;
pub mod thesis;
pub mod trim;
pub mod turning_circle;
pub mod zigzag;

pub use acceleration::Acceleration;
pub use casualty::Casualty;
pub use control_system_failure::ControlSystemFailure;
pub use course_change::CourseChange;
pub use depth_change::DepthChange;
pub use error::{ManoeuvreError, TrimFailure};
pub use hydroplane_failure::HydroplaneFailure;
pub use meander::Meander;
pub use neutral_level_flight::NeutralLevelFlight;
pub use prepare::{
    FinishedRun, KindSeed, MAX_SAMPLES, MetricHints, Plane, PreparedRun, RunSettings,
};
pub use pull_out::PullOut;
pub use registry::{FigureFamily, Key, KeyDefault, Kind, KindInfo, MetricFamily};
pub use start::{StartConditions, StartTrim};
pub use step_response::StepResponse;
pub use stern_plane_deflection::SternPlaneDeflection;
pub use straight_line::StraightLine;
pub use trim::{NeutralTrim, neutral_level_flight};
pub use turning_circle::TurningCircle;
pub use zigzag::{SwitchOn, Zigzag, ZigzagPlane};

registry::kinds!(
    StraightLine,
    Acceleration,
    TurningCircle,
    SternPlaneDeflection,
    StepResponse,
    Meander,
    Zigzag,
    ControlSystemFailure,
    HydroplaneFailure,
    PullOut,
    NeutralLevelFlight,
    DepthChange,
    CourseChange,
    Casualty,
);
