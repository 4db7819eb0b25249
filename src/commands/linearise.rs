//! `subsim linearise`: the linearised model of [`crate::linear`] at one speed or a table of
//! speeds: state and input matrices, plane modes, the vertical-plane critical speed, and the
//! signs of the high-speed modes against the linear stability criteria of results.json.

use serde::Serialize;

use super::CommandError;
use crate::linear::{INPUTS, Linearisation, Mode, Plane, STATES, critical_speed, linearise, modes};
use crate::metrics::{horizontal_stability, vertical_stability};
use crate::physics::dynamics::ModelOptions;
use crate::physics::units::KNOT;
use crate::physics::vessel::Vessel;

/// Speed from which BG's restoring moment is taken as negligible beside the speed-dependent
/// terms when comparing with the criteria (they leave BG out) [kn].
pub const CRITERIA_FROM_KN: f64 = 12.0;

/// One speed of the table.
#[derive(Debug, Clone, Serialize)]
pub struct SpeedEntry {
    pub speed_kn: f64,
    pub linearisation: Linearisation,
    pub modes: Vec<Mode>,
    /// Whether the plane's least stable mode grows, and whether that agrees with the sign of its
    /// stability criterion (only at speeds from [`CRITERIA_FROM_KN`]).
    pub vertical_unstable: bool,
    pub horizontal_unstable: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub agrees_with_criteria: Option<bool>,
}

/// What `subsim linearise` prints and writes.
#[derive(Debug, Clone, Serialize)]
pub struct LineariseReport {
    pub states: [&'static str; 10],
    pub inputs: [&'static str; 4],
    pub method: &'static str,
    pub horizontal_criterion: f64,
    pub vertical_criterion: f64,
    /// Speeds where the least stable vertical-plane mode crosses the imaginary axis [kn].
    pub vertical_critical_speeds_kn: Vec<f64>,
    pub speeds: Vec<SpeedEntry>,
}

/// Linearises `vessel` at each of `speeds_kn` (at `depth_m`).
pub fn linearise_table(
    vessel: &Vessel,
    speeds_kn: &[f64],
    depth_m: f64,
) -> Result<LineariseReport, CommandError> {
    let options = ModelOptions::default();
    let c_h = horizontal_stability(vessel);
    let c_v = vertical_stability(vessel);
    let mut speeds = Vec::new();
    for &kn in speeds_kn {
        let lin = linearise(vessel, kn * KNOT, depth_m, options, 1e-6)
            .map_err(|e| CommandError::Input(e.to_string()))?;
        let m = modes(&lin);
        let grows = |p: Plane| m.iter().any(|x| x.plane == p && x.unstable());
        let (v_un, h_un) = (grows(Plane::Vertical), grows(Plane::Horizontal));
        speeds.push(SpeedEntry {
            speed_kn: kn,
            linearisation: lin,
            modes: m,
            vertical_unstable: v_un,
            horizontal_unstable: h_un,
            agrees_with_criteria: (kn >= CRITERIA_FROM_KN)
                .then_some(v_un == (c_v < 0.0) && h_un == (c_h < 0.0)),
        });
    }
    let (lo, hi) = speeds_kn
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let critical = if lo < hi {
        critical_speed(vessel, lo * KNOT, hi * KNOT, 0.5 * KNOT, options)
            .into_iter()
            .map(|u| u / KNOT)
            .collect()
    } else {
        Vec::new()
    };
    Ok(LineariseReport {
        states: STATES,
        inputs: INPUTS,
        method: "central differences (steps 1e-6 of each state's scale) about neutral level \
                 flight; plane and shaft lags dropped (the inputs are the plane angles and n); \
                 sail-velocity delay quasi-steady (delayed value = present value)",
        horizontal_criterion: c_h,
        vertical_criterion: c_v,
        vertical_critical_speeds_kn: critical,
        speeds,
    })
}

/// The report as text for people.
pub fn text(r: &LineariseReport) -> String {
    let mut s = String::new();
    s.push_str(&format!("linearised model: {}\n", r.method));
    s.push_str(&format!(
        "stability criteria (BG left out): C_h = {:.3e} ({}), C_v = {:.3e} ({})\n",
        r.horizontal_criterion,
        if r.horizontal_criterion > 0.0 {
            "stable"
        } else {
            "unstable"
        },
        r.vertical_criterion,
        if r.vertical_criterion > 0.0 {
            "stable"
        } else {
            "unstable"
        },
    ));
    for e in &r.speeds {
        s.push_str(&format!(
            "\n{} kn (trim: theta {:.3} deg, delta_s {:.3} deg, n {:.2} rpm)\n",
            e.speed_kn,
            e.linearisation.trim.theta_rad.to_degrees(),
            e.linearisation.trim.ds_rad.to_degrees(),
            e.linearisation.trim.rpm
        ));
        if r.speeds.len() == 1 {
            s.push_str(&format!("A (rows/columns {:?}):\n", r.states));
            for i in 0..10 {
                let row: Vec<String> = (0..10)
                    .map(|j| format!("{:11.4e}", e.linearisation.a[(i, j)]))
                    .collect();
                s.push_str(&format!("  {}\n", row.join(" ")));
            }
            s.push_str(&format!("B (columns {:?}):\n", r.inputs));
            for i in 0..10 {
                let row: Vec<String> = (0..4)
                    .map(|j| format!("{:11.4e}", e.linearisation.b[(i, j)]))
                    .collect();
                s.push_str(&format!("  {}\n", row.join(" ")));
            }
        }
        for m in &e.modes {
            let t = match (m.time_to_half_s, m.time_to_double_s) {
                (Some(t), _) => format!("time to half {t:.1} s"),
                (_, Some(t)) => format!("time to double {t:.1} s"),
                _ => "neutral".into(),
            };
            s.push_str(&format!(
                "  {:10} lambda = {:+.4e} {:+.4e}i 1/s  omega_n {:.4} rad/s  zeta {:+.3}  {t}\n",
                format!("{:?}", m.plane).to_lowercase(),
                m.re,
                m.im,
                m.natural_frequency_rad_s,
                m.damping_ratio
            ));
        }
        if let Some(a) = e.agrees_with_criteria {
            s.push_str(&format!(
                "  mode signs {} the stability criteria\n",
                if a { "agree with" } else { "DISAGREE with" }
            ));
        } else {
            s.push_str(&format!(
                "  (below {CRITERIA_FROM_KN} kn BG is not negligible: not compared with the criteria)\n"
            ));
        }
    }
    if r.speeds.len() > 1 {
        if r.vertical_critical_speeds_kn.is_empty() {
            s.push_str("\nno vertical-plane mode changes stability in the speed range\n");
        }
        for v in &r.vertical_critical_speeds_kn {
            s.push_str(&format!(
                "\ncritical speed: a vertical-plane mode changes stability at {v:.2} kn\n"
            ));
        }
    }
    s
}

/// Parses `LO:HI:STEP` [kn].
pub fn parse_speeds(text: &str) -> Result<Vec<f64>, String> {
    let parts: Vec<&str> = text.split(':').collect();
    let nums: Result<Vec<f64>, _> = parts.iter().map(|p| p.trim().parse::<f64>()).collect();
    match nums.as_deref() {
        Ok([lo, hi, step])
            if *step > 0.0 && lo > &0.0 && hi >= lo && (hi - lo) / step <= 1000.0 =>
        {
            let n = ((hi - lo) / step + 1e-9).floor() as usize;
            Ok((0..=n).map(|k| lo + k as f64 * step).collect())
        }
        _ => Err(format!(
            "--speeds `{text}`: expected LO:HI:STEP in kn with 0 < LO <= HI, STEP > 0 and at most 1000 steps"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::testing::flipper;

    #[test]
    fn speeds_parse_and_refuse_nonsense() {
        assert_eq!(parse_speeds("2:4:1").unwrap(), vec![2.0, 3.0, 4.0]);
        assert!(parse_speeds("4:2:1").is_err());
        assert!(parse_speeds("0:2:1").is_err());
        assert!(parse_speeds("1:2").is_err());
    }

    #[test]
    fn high_speed_modes_agree_with_the_criteria_signs() {
        let r = linearise_table(&flipper(), &[12.0, 16.0], 150.0).unwrap();
        for e in &r.speeds {
            assert_eq!(e.agrees_with_criteria, Some(true), "{} kn", e.speed_kn);
        }
        assert!(text(&r).contains("16 kn"));
    }
}
