//! The open-loop tests of thesis Ch. 6 exactly as docs/model.md Sec. 14 defines them, so that the
//! reference comparisons, the other tests and the documentation run the same inputs.

use super::schedule::{CommandChange, Schedule};
use super::start::{KNOT, straight_and_level};
use crate::physics::dynamics::{Commands, ModelOptions};
use crate::physics::sample::Sample;
use crate::physics::simulate::{RunSetup, RunSummary, ValidityLimits, simulate};
use crate::physics::solver::default_solver;
use crate::physics::vessel::Vessel;

/// The open-loop thesis runs with a reference series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ThesisRun {
    /// Sec 6.1: 5 kn, planes 0, 200 s.
    StraightLine,
    /// Sec 6.2: bow plane 10/5/-5/-10 deg at 0/100/200/300 s, 400 s.
    BowplaneStep,
    /// Sec 6.3: from rest, n_c 100 rpm, 25 rpm/s, Q_max 50 kN m, 200 s.
    Acceleration,
    /// Sec 6.4: 5 kn, rudder -20 deg (starboard turn), 300 s.
    TurningCircle,
    /// Sec 6.5: 5 kn, stern planes +10 deg, 200 s.
    Sternplane,
}

impl ThesisRun {
    /// All of them.
    pub const ALL: [ThesisRun; 5] = [
        ThesisRun::StraightLine,
        ThesisRun::BowplaneStep,
        ThesisRun::Acceleration,
        ThesisRun::TurningCircle,
        ThesisRun::Sternplane,
    ];

    /// The docs/model.md Sec. 14 identifier, which names the reference series.
    pub fn id(self) -> &'static str {
        match self {
            ThesisRun::StraightLine => "straight_line",
            ThesisRun::BowplaneStep => "bowplane_step",
            ThesisRun::Acceleration => "acceleration",
            ThesisRun::TurningCircle => "turning_circle",
            ThesisRun::Sternplane => "sternplane",
        }
    }

    /// Duration [s].
    pub fn duration(self) -> f64 {
        match self {
            ThesisRun::BowplaneStep => 400.0,
            ThesisRun::TurningCircle => 300.0,
            _ => 200.0,
        }
    }
}

/// The run setup and command schedule of a thesis run (`linear`: cross-flow and vortex off).
pub fn thesis_setup(vessel: &Vessel, run: ThesisRun, linear: bool) -> (RunSetup, Schedule) {
    let config = vessel.data.control_surfaces.stern_configuration;
    let u0 = if run == ThesisRun::Acceleration {
        0.0
    } else {
        5.0 * KNOT
    };
    let n0 = if run == ThesisRun::Acceleration {
        Some(0.0)
    } else {
        None
    };
    let initial = straight_and_level(vessel, u0, 200.0, n0);
    let n_c = if run == ThesisRun::Acceleration {
        100.0
    } else {
        initial[17]
    };
    let deg = std::f64::consts::PI / 180.0;
    let at = |t: f64, ch: CommandChange| (t, ch);
    let steps = match run {
        ThesisRun::StraightLine | ThesisRun::Acceleration => vec![],
        ThesisRun::BowplaneStep => [10.0, 5.0, -5.0, -10.0]
            .iter()
            .enumerate()
            .map(|(i, b)| {
                at(
                    100.0 * i as f64,
                    CommandChange {
                        bow: Some(b * deg),
                        ..Default::default()
                    },
                )
            })
            .collect(),
        ThesisRun::TurningCircle => {
            vec![at(
                0.0,
                CommandChange {
                    rudder: Some(-20.0 * deg),
                    ..Default::default()
                },
            )]
        }
        ThesisRun::Sternplane => {
            vec![at(
                0.0,
                CommandChange {
                    stern: Some(10.0 * deg),
                    ..Default::default()
                },
            )]
        }
    };
    let initial_commands = Commands {
        n: n_c,
        ..Commands::default()
    };
    let setup = RunSetup {
        initial,
        duration: run.duration(),
        sample_interval: 0.5,
        options: ModelOptions {
            cross_flow: !linear,
            vortex: !linear,
            ..ModelOptions::default()
        },
        solver: default_solver(),
        ndot_max: None,
        q_max: if run == ThesisRun::Acceleration {
            Some(50_000.0)
        } else {
            None
        },
        limits: ValidityLimits::default(),
    };
    (setup, Schedule::new(config, initial_commands, steps))
}

/// Runs a thesis test, handing each sample to `sink`.
pub fn thesis_run(
    vessel: &Vessel,
    run: ThesisRun,
    linear: bool,
    sink: &mut dyn FnMut(&Sample),
) -> RunSummary {
    let (setup, mut schedule) = thesis_setup(vessel, run, linear);
    simulate(vessel, &setup, &mut schedule, sink)
}
