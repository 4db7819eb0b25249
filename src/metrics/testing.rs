//! Synthetic trajectories with known metrics, and the reference series, for the tests of every
//! metric family. Every synthetic sample is kinematically consistent (docs/model.md Sec. 11): the body
//! velocities and rates are the ones that produce the written positions and angles, so Hermite
//! interpolation, which uses those rates, sees the same curve.

use std::f64::consts::PI;
use std::path::Path;

use crate::physics::sample::Sample;
use crate::physics::vessel::Vessel;

/// The Flipper Topolino data set of the repository.
pub fn flipper() -> Vessel {
    crate::dataset::parse_vessel(
        include_str!("../../coefficients/flipper_topolino.yaml"),
        "flipper_topolino.yaml",
    )
    .expect("the repository's data set loads")
    .vessel
}

/// A reference series of `reference/flipper_topolino/<name>.csv`.
pub fn read_reference(name: &str) -> Vec<Sample> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("reference/flipper_topolino")
        .join(format!("{name}.csv"));
    crate::output::read_trace_csv(&path).expect("reference series readable")
}

/// Sample times 0, dt, 2 dt, ..., duration.
pub fn grid(dt: f64, duration: f64) -> impl Iterator<Item = f64> {
    let n = (duration / dt).round() as usize;
    (0..=n).map(move |i| i as f64 * dt)
}

/// A straight approach at `approach_speed` on heading `psi0_deg` until `t_order`, then a steady
/// circle of `radius` at `speed`, drifting by `drift_deg` (bow in), heeled by `heel_deg` (into the
/// turn) and sinking at `sink_rate`, all from the order on.
#[derive(Debug, Clone)]
pub struct CircleRun {
    pub radius: f64,
    pub speed: f64,
    pub approach_speed: f64,
    pub psi0_deg: f64,
    pub starboard: bool,
    /// Write psi wrapped into (-180, 180] deg.
    pub wrapped: bool,
    pub t_order: f64,
    pub dt: f64,
    pub duration: f64,
    pub drift_deg: f64,
    pub heel_deg: f64,
    pub sink_rate: f64,
}

impl Default for CircleRun {
    fn default() -> Self {
        CircleRun {
            radius: 75.0,
            speed: 2.5,
            approach_speed: 2.5,
            psi0_deg: 0.0,
            starboard: true,
            wrapped: false,
            t_order: 20.0,
            dt: 0.5,
            duration: 400.0,
            drift_deg: 0.0,
            heel_deg: 0.0,
            sink_rate: 0.0,
        }
    }
}

impl CircleRun {
    pub fn samples(&self) -> Vec<Sample> {
        let s = if self.starboard { 1.0 } else { -1.0 };
        let psi0 = self.psi0_deg.to_radians();
        let (x_start, y_start, z_start) = (-30.0, 12.0, 200.0);
        let va = self.approach_speed;
        let x_order = x_start + va * self.t_order * psi0.cos();
        let y_order = y_start + va * self.t_order * psi0.sin();
        grid(self.dt, self.duration)
            .map(|t| {
                if t <= self.t_order {
                    return Sample {
                        t,
                        x0: x_start + va * t * psi0.cos(),
                        y0: y_start + va * t * psi0.sin(),
                        z0: z_start,
                        psi: wrap(psi0, self.wrapped),
                        u: va,
                        speed: va,
                        ..Sample::default()
                    };
                }
                let tau = t - self.t_order;
                let v = self.speed;
                let omega = s * v / self.radius;
                let (beta, phi) = (
                    s * self.drift_deg.to_radians(),
                    s * self.heel_deg.to_radians(),
                );
                let psi = psi0 + omega * tau;
                // Track angle chi = psi - beta; the circle is swept at omega.
                let (chi, chi0) = (psi - beta, psi0 - beta);
                let c = self.sink_rate;
                // Body velocity = Rx(phi)^T Rz(psi)^T (V cos chi, V sin chi, c), theta = 0.
                let (a, b) = (v * beta.cos(), -v * beta.sin());
                let (sf, cf) = phi.sin_cos();
                let (u, vb, w) = (a, cf * b + sf * c, -sf * b + cf * c);
                Sample {
                    t,
                    x0: x_order + v / omega * (chi.sin() - chi0.sin()),
                    y0: y_order - v / omega * (chi.cos() - chi0.cos()),
                    z0: z_start + c * tau,
                    phi,
                    psi: wrap(psi, self.wrapped),
                    u,
                    v: vb,
                    w,
                    // theta stays 0 and psi_dot = omega: q = omega sin phi, r = omega cos phi.
                    q: omega * sf,
                    r: omega * cf,
                    speed: (u * u + vb * vb + w * w).sqrt(),
                    beta: -vb.atan2(u),
                    ..Sample::default()
                }
            })
            .collect()
    }
}

fn wrap(psi: f64, wrapped: bool) -> f64 {
    if wrapped {
        let w = (psi + PI).rem_euclid(2.0 * PI) - PI;
        if w == -PI { PI } else { w }
    } else {
        psi
    }
}
