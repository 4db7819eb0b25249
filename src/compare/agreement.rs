//! Sample-by-sample agreement of a subsim trace with a reference trace on the same time grid,
//! against the tolerances of the core issue: position within max(1 m, 0.5 % of the distance
//! run), angles (Euler angles and plane deflections) within 0.25 deg, u within 0.01 m/s, rpm
//! within 0.2. Used by `tests/reference.rs` and the verification figures
//! (`examples/verification.rs`).

use crate::physics::sample::Sample;

/// Smallest position tolerance [m].
pub const POS_TOL_MIN_M: f64 = 1.0;
/// Position tolerance as a fraction of the distance run so far.
pub const POS_TOL_FRACTION: f64 = 0.005;
/// Angle tolerance [deg].
pub const ANGLE_TOL_DEG: f64 = 0.25;
/// Surge-speed tolerance [m/s].
pub const U_TOL_MPS: f64 = 0.01;
/// Shaft-speed tolerance [rpm].
pub const RPM_TOL: f64 = 0.2;

/// Names of the compared angles, in the order of [`angles`].
pub const ANGLE_NAMES: [&str; 8] = ["phi", "theta", "psi", "d1", "d2", "d3", "d4", "db"];

/// Largest errors of one trace against its reference.
#[derive(Debug, Clone, PartialEq)]
pub struct TraceAgreement {
    pub samples: usize,
    /// Distance run along the reference track [m].
    pub distance_m: f64,
    /// Largest position error [m].
    pub position_m: f64,
    /// Largest (position error - allowed) over the samples [m]; <= 0 passes.
    pub position_excess_m: f64,
    /// Largest angle error [deg], and which angle at what time.
    pub angle_deg: f64,
    pub angle_where: String,
    /// Largest |u error| [m/s].
    pub u_mps: f64,
    /// Largest |n error| [rpm].
    pub rpm: f64,
    /// (t, position error) per sample.
    pub position_trace: Vec<(f64, f64)>,
}

impl TraceAgreement {
    /// Every tolerance met.
    pub fn pass(&self) -> bool {
        self.position_excess_m <= 0.0
            && self.angle_deg <= ANGLE_TOL_DEG
            && self.u_mps <= U_TOL_MPS
            && self.rpm <= RPM_TOL
    }
}

/// The compared angles of a sample [rad].
pub fn angles(s: &Sample) -> [f64; 8] {
    [
        s.phi, s.theta, s.psi, s.delta[0], s.delta[1], s.delta[2], s.delta[3], s.delta_b,
    ]
}

fn distance(a: &Sample, b: &Sample) -> f64 {
    ((a.x0 - b.x0).powi(2) + (a.y0 - b.y0).powi(2) + (a.z0 - b.z0).powi(2)).sqrt()
}

/// Compares `sim` with `reference` sample by sample; the two must share their time grid.
pub fn trace_agreement(sim: &[Sample], reference: &[Sample]) -> Result<TraceAgreement, String> {
    if sim.len() != reference.len() {
        return Err(format!(
            "{} samples from subsim, {} in the reference",
            sim.len(),
            reference.len()
        ));
    }
    let mut e = TraceAgreement {
        samples: sim.len(),
        distance_m: 0.0,
        position_m: 0.0,
        position_excess_m: f64::NEG_INFINITY,
        angle_deg: 0.0,
        angle_where: String::new(),
        u_mps: 0.0,
        rpm: 0.0,
        position_trace: Vec::with_capacity(sim.len()),
    };
    let mut prev: Option<&Sample> = None;
    for (s, r) in sim.iter().zip(reference) {
        if (s.t - r.t).abs() > 1e-9 {
            return Err(format!("time grids differ: {} s vs {} s", s.t, r.t));
        }
        if let Some(q) = prev {
            e.distance_m += distance(r, q);
        }
        prev = Some(r);
        let dp = distance(s, r);
        let allowed = (POS_TOL_FRACTION * e.distance_m).max(POS_TOL_MIN_M);
        e.position_excess_m = e.position_excess_m.max(dp - allowed);
        e.position_m = e.position_m.max(dp);
        e.position_trace.push((s.t, dp));
        for (k, (a, b)) in angles(s).into_iter().zip(angles(r)).enumerate() {
            let d = (a - b).abs().to_degrees();
            if d > e.angle_deg {
                e.angle_deg = d;
                e.angle_where = format!("{} at {} s", ANGLE_NAMES[k], s.t);
            }
        }
        e.u_mps = e.u_mps.max((s.u - r.u).abs());
        e.rpm = e.rpm.max((s.n - r.n).abs());
    }
    Ok(e)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(offset_m: f64, n: usize) -> Vec<Sample> {
        (0..n)
            .map(|k| Sample {
                t: k as f64,
                x0: 10.0 * k as f64 + offset_m,
                u: 10.0,
                ..Sample::default()
            })
            .collect()
    }

    #[test]
    fn position_tolerance_grows_with_the_distance_run() {
        // 1.2 m off: beyond 1 m at the start, within 0.5 % after 240 m (at t = 24 s).
        let e = trace_agreement(&line(1.2, 30), &line(0.0, 30)).unwrap();
        assert!((e.position_m - 1.2).abs() < 1e-12);
        assert!(
            (e.position_excess_m - 0.2).abs() < 1e-12,
            "{}",
            e.position_excess_m
        );
        assert!(!e.pass());
        let e = trace_agreement(&line(0.9, 30), &line(0.0, 30)).unwrap();
        assert!(e.pass());
        assert_eq!(e.distance_m, 290.0);
    }

    #[test]
    fn angle_errors_name_the_channel_and_grids_must_match() {
        let mut a = line(0.0, 3);
        a[2].delta[2] = 0.3f64.to_radians();
        let e = trace_agreement(&a, &line(0.0, 3)).unwrap();
        assert!((e.angle_deg - 0.3).abs() < 1e-12);
        assert_eq!(e.angle_where, "d3 at 2 s");
        assert!(!e.pass());
        assert!(trace_agreement(&a, &line(0.0, 4)).is_err());
    }
}
