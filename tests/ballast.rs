//! The ballast of docs/model.md Sec. 16 in whole runs: the casualty interface (ballast commands
//! set by scheduled switches), the mass bookkeeping of a blow that spills, the trace channels,
//! and runs that do not drive the ballast left exactly as they were.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use subsim::commands::bench::turning_circle_400s;
use subsim::manoeuvre::schedule::{CommandChange, Schedule};
use subsim::output::{CSV_HEADER, CsvTraceWriter, McapTraceWriter};
use subsim::physics::ballast::blow::{R_AIR, sea_pressure};
use subsim::physics::ballast::{Ballast, BallastAction, down, point_depth};
use subsim::physics::contribution::{Contribution, ExtraState};
use subsim::physics::dynamics::{Commands, ModelOptions};
use subsim::physics::forces::Wrench;
use subsim::physics::forces::planes::unmix;
use subsim::physics::sample::Sample;
use subsim::physics::simulate::{
    Control, Outcome, RunSetup, RunSummary, ValidityLimits, simulate, trace_channels,
};
use subsim::physics::solver::default_solver;
use subsim::physics::state::State;
use subsim::physics::trim::neutral_level_flight;
use subsim::physics::units::KNOT;
use subsim::physics::vessel::Vessel;

mod counting_alloc;
use counting_alloc::allocations;

fn shipped_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("coefficients/flipper_topolino.yaml")
}

fn flipper() -> Vessel {
    subsim::dataset::load_vessel(&shipped_path())
        .expect("vessel")
        .vessel
}

/// The shipped file without its `ballast` section.
fn flipper_without_ballast() -> Vessel {
    let text = std::fs::read_to_string(shipped_path()).unwrap();
    let start = text.find("\nballast:\n").expect("a ballast section") + 1;
    let end = start + text[start..].find("\nprovenance:\n").unwrap() + 1;
    let text = format!("{}{}", &text[..start], &text[end..]);
    subsim::dataset::parse_vessel(&text, "no_ballast.yaml")
        .expect("loads without the section")
        .vessel
}

/// The ballast contribution of the shipped data (for its bookkeeping helpers).
fn ballast_of(vessel: &Vessel) -> Ballast {
    let d = &vessel.data;
    Ballast::new(d.ballast.clone().expect("a ballast section"), d.rho, d.g)
}

/// A run from the neutral trim at `speed_kn` and `depth_m` for `duration` s, ending at the 10 m
/// surface limit, and its datum commands.
fn trimmed(vessel: &Vessel, speed_kn: f64, depth_m: f64, duration: f64) -> (RunSetup, Commands) {
    let u = speed_kn * KNOT;
    let trim = neutral_level_flight(vessel, u, 0.0, ModelOptions::default()).expect("trim");
    let config = vessel.data.control_surfaces.stern_configuration;
    let delta = unmix(config, 0.0, trim.ds_rad);
    let initial = State {
        u,
        w: trim.w_mps,
        theta: trim.theta_rad,
        phi: trim.phi_rad,
        z0: depth_m,
        delta,
        n: trim.rpm,
        ..State::default()
    }
    .to_vector();
    let setup = RunSetup {
        initial,
        duration,
        sample_interval: 0.5,
        options: ModelOptions::default(),
        solver: default_solver(),
        ndot_max: None,
        q_max: None,
        limits: ValidityLimits {
            surface_m: Some(10.0),
            depth_m: None,
        },
    };
    let commands = Commands {
        delta,
        n: trim.rpm,
        ..Commands::default()
    };
    (setup, commands)
}

fn casualty(vessel: &Vessel, datum: Commands, actions: &[(f64, BallastAction)]) -> Schedule {
    let steps = actions
        .iter()
        .map(|&(t, a)| {
            (
                t,
                CommandChange {
                    ballast: Some(a),
                    ..CommandChange::default()
                },
            )
        })
        .collect();
    Schedule::new(
        vessel.data.control_surfaces.stern_configuration,
        datum,
        steps,
    )
}

fn run(vessel: &Vessel, setup: &RunSetup, control: &mut dyn Control) -> (RunSummary, Vec<Sample>) {
    let mut out = Vec::new();
    let summary = simulate(vessel, setup, control, &mut |s| out.push(*s));
    (summary, out)
}

fn channel(summary: &RunSummary, name: &str) -> usize {
    summary
        .channels
        .iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no channel {name} in {:?}", summary.channels))
}

fn state_of(s: &Sample) -> State {
    State {
        z0: s.z0,
        theta: s.theta,
        phi: s.phi,
        ..State::default()
    }
}

#[test]
fn a_run_that_does_not_drive_the_ballast_is_the_run_without_the_section() {
    let with = flipper();
    let without = flipper_without_ballast();
    assert_eq!(with.contributions.len(), 1);
    assert!(without.contributions.is_empty() && without.data.ballast.is_none());
    let (setup, schedule) = turning_circle_400s(&with);
    assert!(trace_channels(&with, &schedule).is_empty());
    let (a, sa) = run(&with, &setup, &mut schedule.clone());
    let (b, sb) = run(&without, &setup, &mut schedule.clone());
    assert_eq!(a, b, "same outcome, counters, switches and no channels");
    assert_eq!(sa, sb, "bit-identical samples");
}

/// An aft flood from a trimmed start at 200 m, then the emergency blow of both groups with the
/// hole isolated: the boat goes down with the flood and comes up after the blow, to the surface
/// limit; the ballast channels are in the trace files.
#[test]
fn an_aft_flood_then_a_blow_brings_the_boat_up_and_is_traced() {
    let vessel = flipper();
    let (setup, datum) = trimmed(&vessel, 4.0, 200.0, 900.0);
    let t_blow = 40.0;
    let mut control = casualty(
        &vessel,
        datum,
        &[
            (
                10.0,
                BallastAction::Flood {
                    compartment: 0,
                    hole_area_m2: 0.01,
                },
            ),
            (t_blow, BallastAction::Isolate(0)),
            (t_blow, BallastAction::Blow(0)),
            (t_blow, BallastAction::Blow(1)),
        ],
    );
    assert!(control.drives_ballast());
    let expected = [
        "blown_fwd_m3",
        "air_fwd_kg",
        "blown_aft_m3",
        "air_aft_kg",
        "flooded_engine_room_m3",
        "flooded_torpedo_room_m3",
        "weight_change_kN",
    ];
    assert_eq!(trace_channels(&vessel, &control), expected);
    let (summary, samples) = run(&vessel, &setup, &mut control);
    assert_eq!(summary.channels, expected);
    let at = |t: f64| samples.iter().find(|s| s.t >= t).unwrap();
    // the flood: about 30 s of 0.377 m^3/s (a little more as the boat sinks), then isolated
    let flooded = at(t_blow).extra[channel(&summary, "flooded_engine_room_m3")];
    assert!((flooded - 30.0 * 0.3773).abs() < 0.3, "{flooded}");
    let last = samples.last().unwrap();
    assert_eq!(last.extra[4], flooded, "the water taken in stays");
    assert!(at(t_blow).z0 > 200.0, "the flood takes the boat down");
    // the blow brings it up to the surface limit
    assert!(
        matches!(summary.outcome, Outcome::Surfaced { t } if t > t_blow),
        "{:?}",
        summary.outcome
    );
    for k in ["air_fwd_kg", "air_aft_kg"] {
        let i = channel(&summary, k);
        assert!(last.extra[i] < at(t_blow).extra[i] - 100.0, "{k} delivered");
    }

    let dir = std::env::temp_dir().join(format!("subsim-ballast-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut csv =
        CsvTraceWriter::create_with_channels(dir.join("trace.csv"), &summary.channels).unwrap();
    let mut mcap =
        McapTraceWriter::create_with_channels(dir.join("trace.mcap"), &summary.channels).unwrap();
    for s in &samples {
        csv.write_sample(s).unwrap();
        mcap.write_sample(s).unwrap();
    }
    csv.commit().unwrap();
    mcap.commit().unwrap();
    let text = std::fs::read_to_string(dir.join("trace.csv")).unwrap();
    let header = text.lines().next().unwrap();
    assert_eq!(header, format!("{CSV_HEADER},{}", expected.join(",")));
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), samples.len());
    let w = 26 + channel(&summary, "weight_change_kN");
    assert_eq!(rows.last().unwrap()[w], last.extra[6]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The contribution with its raw states traced after its channels (`raw_<state>`), to see the
/// states before the clamp of docs/model.md Sec. 16.4.
#[derive(Debug)]
struct Raw {
    inner: Ballast,
    channels: Vec<String>,
}

impl Raw {
    fn new(inner: Ballast) -> Raw {
        let mut channels = inner.channels().to_vec();
        channels.extend(inner.states().iter().map(|s| format!("raw_{}", s.name)));
        Raw { inner, channels }
    }
}

impl Contribution for Raw {
    fn name(&self) -> &str {
        "raw ballast"
    }
    fn states(&self) -> &[ExtraState] {
        self.inner.states()
    }
    fn initial(&self, s: &State, x: &mut [f64]) {
        self.inner.initial(s, x)
    }
    fn evaluate(&self, t: f64, s: &State, c: &Commands, x: &[f64], f: &mut Wrench, dx: &mut [f64]) {
        self.inner.evaluate(t, s, c, x, f, dx)
    }
    fn channels(&self) -> &[String] {
        &self.channels
    }
    fn channel_values(&self, s: &State, x: &[f64], out: &mut [f64]) {
        let k = self.inner.channels().len();
        self.inner.channel_values(s, x, &mut out[..k]);
        out[k..k + x.len()].copy_from_slice(x);
    }
    fn at_rest_unless_commanded(&self) -> bool {
        true
    }
}

/// Both groups blown from 100 m until the boat reaches the surface limit: the tank air expands
/// as the boat rises until the tanks are full and spill. Air that left a bank is in its tank or
/// spilled (bank + tank + spilled = m_b0), nothing spills before the tank is full, the spilled
/// air only grows, and the blown volume never exceeds the tank.
#[test]
fn a_blow_that_spills_keeps_its_air_bookkeeping() {
    let mut vessel = flipper();
    let b = ballast_of(&vessel);
    vessel.contributions = vec![Arc::new(Raw::new(b.clone()))];
    let (mut setup, datum) = trimmed(&vessel, 4.0, 100.0, 900.0);
    setup.sample_interval = 0.1;
    let mut control = casualty(
        &vessel,
        datum,
        &[(5.0, BallastAction::Blow(0)), (5.0, BallastAction::Blow(1))],
    );
    let (summary, samples) = run(&vessel, &setup, &mut control);
    assert!(
        matches!(summary.outcome, Outcome::Surfaced { .. }),
        "{:?}",
        summary.outcome
    );
    println!("{:?} {:?}", summary.outcome, summary.counters);
    let data = vessel.data.ballast.as_ref().unwrap();
    let t_s = data.sea_temperature;
    for (k, tank) in data.tanks.iter().enumerate() {
        let m_b0 = b.full_bank(k);
        let blown = channel(&summary, &format!("blown_{}_m3", tank.name));
        let air = channel(&summary, &format!("air_{}_kg", tank.name));
        let raw_v = channel(&summary, &format!("raw_blown_{}_m3", tank.name));
        let raw_m = channel(&summary, &format!("raw_air_{}_kg", tank.name));
        let mut full_at = None;
        let mut spilled_before = 0.0f64;
        let mut largest_raw = 0.0f64;
        let mut early = 0.0f64;
        for s in &samples {
            let st = state_of(s);
            let (p_s, _) = sea_pressure(
                vessel.data.rho * vessel.data.g,
                point_depth(&st, &down(&st), &tank.at),
                0.0,
            );
            let in_tank = p_s * s.extra[blown] / (R_AIR * t_s);
            let spilled = m_b0 - s.extra[air] - in_tank;
            assert_eq!(s.extra[air], s.extra[raw_m]);
            assert!(s.extra[blown] <= tank.volume, "t {}", s.t);
            largest_raw = largest_raw.max(s.extra[raw_v]);
            assert!((spilled - b.spilled_air(k, &st, &s.extra[7..13])).abs() < 1e-9);
            if full_at.is_none() && s.extra[blown] >= tank.volume {
                full_at = Some(s.t);
            }
            if full_at.is_none() {
                early = early.max(spilled.abs());
                assert!(
                    spilled.abs() < 0.01,
                    "t {}: {spilled} kg spilled early",
                    s.t
                );
            } else {
                assert!(
                    spilled >= spilled_before - 0.01,
                    "t {}: spill went back",
                    s.t
                );
            }
            spilled_before = spilled;
        }
        let full_at = full_at.expect("the tank fills");
        println!(
            "{}: full at {full_at} s, {spilled_before:.3} kg spilled, largest raw V_a {largest_raw}, \
             bookkeeping before {early:.2e} kg",
            tank.name
        );
        assert!(full_at > 5.0);
        assert!(spilled_before > 10.0, "{spilled_before} kg spilled");
        // the state passes V_k by a fraction of the step's error where the tank fills (0.01 m^3
        // here, 100 N); forces and channels use the clamped value
        assert!(largest_raw <= tank.volume + 0.02, "{largest_raw}");
    }
    // the kinks where the tanks fill and the bank nears exhaustion cost a few rejected steps,
    // no collapse of the step size
    assert!(
        summary.counters.steps < 500 && summary.counters.rejected < summary.counters.steps,
        "{:?}",
        summary.counters
    );
}

#[test]
fn a_casualty_run_does_not_allocate_per_step() {
    let vessel = flipper();
    let (setup, datum) = trimmed(&vessel, 4.0, 200.0, 300.0);
    let mut control = casualty(
        &vessel,
        datum,
        &[
            (
                10.0,
                BallastAction::Flood {
                    compartment: 1,
                    hole_area_m2: 0.005,
                },
            ),
            (100.0, BallastAction::Blow(0)),
        ],
    );
    let mut n = 0usize;
    let before = allocations();
    let summary = simulate(&vessel, &setup, &mut control, &mut |_| n += 1);
    let during = allocations() - before;
    assert_eq!(summary.outcome, Outcome::Completed);
    assert!(summary.counters.steps > 100, "{:?}", summary.counters);
    // the run's set-up (history buffer, contribution list, channel names, switch records):
    // a handful for the whole run, none per step
    assert!(
        during <= 30,
        "{during} allocations in {} steps",
        summary.counters.steps
    );
}
