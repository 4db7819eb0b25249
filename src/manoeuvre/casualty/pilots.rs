//! The autopilots of a casualty script: the campaign's `control` (normal operation before the
//! casualty, on from t = 0) and each event's `control` block (an automatic recovery), of which
//! at most one steers at a time.
//!
//! Each autopilot is designed before the run, on the linearised model at the start speed and
//! depth (the gains of a controller are designed on the model, not re-tuned during a casualty),
//! and keeps its own integrator states in the run's extra states, at 0 until it is switched on.
//! An event's `control: off` hands the planes back to the script: they then follow the last
//! orders an event gave (the datum when none did). An event's `control` block switches its
//! autopilot on from the moment the event fires ([`Autopilot::arm`]): `hold` holds the depth or
//! heading of that moment, an ordered value is approached from there.

use crate::autopilot::{Autopilot, CHANNELS};
use crate::physics::contribution::ExtraState;
use crate::physics::dynamics::Commands;
use crate::physics::forces::planes::mix;
use crate::physics::state::State;
use crate::physics::vessel::SternConfiguration;

/// One autopilot of the script.
#[derive(Debug, Clone)]
pub(super) struct Pilot {
    pub law: Autopilot,
    /// Whether its depth (heading) order is `hold`: the depth (heading) when it is switched on.
    pub hold_depth: bool,
    pub hold_heading: bool,
}

/// The script's autopilots, with their states laid end to end.
#[derive(Debug, Clone, Default)]
pub(super) struct Pilots {
    pilots: Vec<Pilot>,
    /// Start of each autopilot's states.
    offsets: Vec<usize>,
    /// The one that steers now.
    active: Option<usize>,
    states: Vec<ExtraState>,
    channels: Vec<String>,
}

impl Pilots {
    /// The autopilots, none on.
    pub fn new(pilots: Vec<Pilot>) -> Pilots {
        let mut offsets = Vec::with_capacity(pilots.len());
        let mut states = Vec::new();
        for (k, p) in pilots.iter().enumerate() {
            offsets.push(states.len());
            for s in crate::physics::contribution::ControlLaw::states(&p.law) {
                let name = if k == 0 {
                    s.name.clone()
                } else {
                    format!("{}_{k}", s.name)
                };
                states.push(ExtraState { name, ..s.clone() });
            }
        }
        let channels = if pilots.is_empty() {
            Vec::new()
        } else {
            CHANNELS.iter().map(|c| c.to_string()).collect()
        };
        Pilots {
            pilots,
            offsets,
            active: None,
            states,
            channels,
        }
    }

    /// Whether the script has any autopilot.
    pub fn any(&self) -> bool {
        !self.pilots.is_empty()
    }

    /// Switches autopilot `to` on (every other off) at `t` in state `s`; `None`: all off.
    pub fn switch(&mut self, to: Option<usize>, t: f64, s: &State) {
        self.active = to;
        if let Some(k) = to {
            let p = &mut self.pilots[k];
            p.law.arm(t, s, p.hold_depth, p.hold_heading);
        }
    }

    pub fn states(&self) -> &[ExtraState] {
        &self.states
    }

    pub fn channels(&self) -> &[String] {
        &self.channels
    }

    fn slice(&self, k: usize) -> std::ops::Range<usize> {
        let n = crate::physics::contribution::ControlLaw::states(&self.pilots[k].law).len();
        self.offsets[k]..self.offsets[k] + n
    }

    /// The active autopilot's commands and its integrators' derivatives (the others' stay 0).
    pub fn commands(&self, t: f64, s: &State, x: &[f64], c: &mut Commands, dx: &mut [f64]) {
        if let Some(k) = self.active {
            let r = self.slice(k);
            crate::physics::contribution::ControlLaw::commands(
                &self.pilots[k].law,
                t,
                s,
                &x[r.clone()],
                c,
                &mut dx[r],
            );
        }
    }

    /// The active autopilot's channels; with none on, the script's commands as the autopilot
    /// would write them, not saturated, and no references (NaN).
    pub fn channel_values(
        &self,
        config: SternConfiguration,
        t: f64,
        s: &State,
        x: &[f64],
        c: &Commands,
        out: &mut [f64],
    ) {
        match self.active {
            Some(k) => {
                let r = self.slice(k);
                crate::physics::contribution::ControlLaw::channel_values(
                    &self.pilots[k].law,
                    t,
                    s,
                    &x[r],
                    c,
                    out,
                );
            }
            None => {
                let (dr, ds) = mix(config, &c.delta);
                out[0] = ds.to_degrees();
                out[1] = c.delta_b.to_degrees();
                out[2] = dr.to_degrees();
                out[3] = 0.0;
                out[4] = f64::NAN;
                out[5] = f64::NAN;
            }
        }
    }
}
