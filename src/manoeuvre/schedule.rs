//! Open-loop command schedules: commanded plane angles and rpm as step functions of time
//! (the `--schedule` file of `subsim simulate` and the open-loop tests of thesis Ch. 6).

use crate::physics::ballast::BallastAction;
use crate::physics::dynamics::Commands;
use crate::physics::forces::planes::{mix, unmix};
use crate::physics::simulate::Control;
use crate::physics::state::State;
use crate::physics::vessel::SternConfiguration;

/// A change of some commands at one time; `None` leaves a command as it is. Angles in rad,
/// rpm in rpm.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CommandChange {
    /// Mixed rudder angle delta_r: sets the four stern planes, keeping the commanded delta_s.
    pub rudder: Option<f64>,
    /// Mixed stern-plane angle delta_s: sets the four stern planes, keeping the commanded delta_r.
    pub stern: Option<f64>,
    /// Bow-plane angle.
    pub bow: Option<f64>,
    /// Single stern planes 1-4 (applied after `rudder`/`stern`).
    pub planes: [Option<f64>; 4],
    /// Shaft-speed command [rpm].
    pub rpm: Option<f64>,
    /// A blow valve or a hole of the ballast opened or closed (docs/model.md Sec. 16); several
    /// at one time are several changes at that time.
    pub ballast: Option<BallastAction>,
}

impl CommandChange {
    /// Applies the change to `c` (docs/model.md Sec. 9.1 mixing for rudder and stern angles).
    pub fn apply(&self, config: SternConfiguration, c: &mut Commands) {
        if self.rudder.is_some() || self.stern.is_some() {
            let (dr, ds) = mix(config, &c.delta);
            c.delta = unmix(config, self.rudder.unwrap_or(dr), self.stern.unwrap_or(ds));
        }
        for (d, p) in c.delta.iter_mut().zip(self.planes) {
            if let Some(p) = p {
                *d = p;
            }
        }
        if let Some(b) = self.bow {
            c.delta_b = b;
        }
        if let Some(n) = self.rpm {
            c.n = n;
        }
        if let Some(a) = self.ballast {
            a.apply(&mut c.ballast);
        }
    }
}

/// Commands changed at given times. Changes at t = 0 apply from the start.
#[derive(Debug, Clone)]
pub struct Schedule {
    config: SternConfiguration,
    current: Commands,
    /// Changes after t = 0, sorted by time, with their times [s].
    steps: Vec<(f64, CommandChange)>,
    next: usize,
}

impl Schedule {
    /// A schedule starting from `initial` commands; `steps` need not be sorted (a stable sort keeps
    /// the given order of changes at equal times).
    pub fn new(
        config: SternConfiguration,
        initial: Commands,
        mut steps: Vec<(f64, CommandChange)>,
    ) -> Schedule {
        steps.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut current = initial;
        let first_later = steps.partition_point(|(t, _)| *t <= 0.0);
        for (_, ch) in &steps[..first_later] {
            ch.apply(config, &mut current);
        }
        Schedule {
            config,
            current,
            steps,
            next: first_later,
        }
    }
}

impl Control for Schedule {
    fn commands(&self) -> Commands {
        self.current
    }

    fn next_switch(&self, t: f64) -> Option<f64> {
        self.steps[self.next..]
            .iter()
            .map(|(ts, _)| *ts)
            .find(|&ts| ts > t)
    }

    fn on_switch(&mut self, t: f64, _state: &State) {
        while self.next < self.steps.len() && self.steps[self.next].0 <= t {
            self.steps[self.next]
                .1
                .apply(self.config, &mut self.current);
            self.next += 1;
        }
    }

    fn drives_ballast(&self) -> bool {
        !self.current.ballast.is_idle() || self.steps.iter().any(|(_, c)| c.ballast.is_some())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const X: SternConfiguration = SternConfiguration::Cross;

    #[test]
    fn rudder_keeps_the_stern_angle_and_single_planes_override() {
        let mut c = Commands::default();
        CommandChange {
            stern: Some(0.1),
            ..Default::default()
        }
        .apply(X, &mut c);
        CommandChange {
            rudder: Some(0.2),
            ..Default::default()
        }
        .apply(X, &mut c);
        let (dr, ds) = mix(X, &c.delta);
        assert!((dr - 0.2).abs() < 1e-15 && (ds - 0.1).abs() < 1e-15);
        CommandChange {
            planes: [None, None, Some(0.6), None],
            ..Default::default()
        }
        .apply(X, &mut c);
        assert_eq!(c.delta[2], 0.6);
        assert!((c.delta[0] - 0.1).abs() < 1e-15);
    }

    #[test]
    fn schedule_switches_in_time_order() {
        let ch = |b: f64| CommandChange {
            bow: Some(b),
            ..Default::default()
        };
        let mut s = Schedule::new(
            X,
            Commands::default(),
            vec![(200.0, ch(-5.0)), (0.0, ch(10.0)), (100.0, ch(5.0))],
        );
        assert_eq!(s.commands().delta_b, 10.0);
        assert_eq!(s.next_switch(0.0), Some(100.0));
        s.on_switch(100.0, &State::default());
        assert_eq!(s.commands().delta_b, 5.0);
        assert_eq!(s.next_switch(100.0), Some(200.0));
        s.on_switch(200.0, &State::default());
        assert_eq!(s.commands().delta_b, -5.0);
        assert_eq!(s.next_switch(200.0), None);
    }
}
