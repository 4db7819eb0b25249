//! Modes of the linearised model: the eigenvalues of its vertical-plane and horizontal-plane
//! blocks with their natural frequency, damping ratio and time to half or double amplitude, and
//! the critical speed where a vertical-plane mode changes stability.

use nalgebra::SMatrix;
use serde::Serialize;

use super::{HORIZONTAL, Linearisation, VERTICAL, linearise};
use crate::physics::dynamics::ModelOptions;
use crate::physics::vessel::Vessel;

/// The plane of a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Plane {
    /// Block [u w q theta].
    Vertical,
    /// Block [v p r phi].
    Horizontal,
}

/// One eigenvalue lambda = re + i im of a block (complex pairs appear once, with im > 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Mode {
    pub plane: Plane,
    /// Real part [1/s].
    pub re: f64,
    /// Imaginary part [rad/s] (>= 0).
    pub im: f64,
    /// |lambda| [rad/s].
    pub natural_frequency_rad_s: f64,
    /// -re/|lambda| [-] (1 for a stable real mode, -1 for an unstable one).
    pub damping_ratio: f64,
    /// ln 2 / -re for a decaying mode [s].
    pub time_to_half_s: Option<f64>,
    /// ln 2 / re for a growing mode [s].
    pub time_to_double_s: Option<f64>,
}

impl Mode {
    fn new(plane: Plane, re: f64, im: f64) -> Mode {
        let wn = re.hypot(im);
        let ln2 = std::f64::consts::LN_2;
        Mode {
            plane,
            re,
            im,
            natural_frequency_rad_s: wn,
            damping_ratio: if wn > 0.0 { -re / wn } else { 0.0 },
            time_to_half_s: (re < 0.0).then(|| ln2 / -re),
            time_to_double_s: (re > 0.0).then(|| ln2 / re),
        }
    }

    /// Whether the mode grows.
    pub fn unstable(&self) -> bool {
        self.re > 0.0
    }
}

fn block_modes(lin: &Linearisation, rows: [usize; 4], plane: Plane) -> Vec<Mode> {
    let m = SMatrix::<f64, 4, 4>::from_fn(|i, j| lin.a[(rows[i], rows[j])]);
    let mut out: Vec<Mode> = m
        .complex_eigenvalues()
        .iter()
        .filter(|l| l.im >= 0.0)
        .map(|l| Mode::new(plane, l.re, l.im))
        .collect();
    out.sort_by(|a, b| b.re.total_cmp(&a.re));
    out
}

/// The vertical-plane and horizontal-plane modes of `lin`, each plane's least stable first.
pub fn modes(lin: &Linearisation) -> Vec<Mode> {
    let mut m = block_modes(lin, VERTICAL, Plane::Vertical);
    m.extend(block_modes(lin, HORIZONTAL, Plane::Horizontal));
    m
}

/// The largest real part of the vertical-plane modes at `speed_mps` [1/s].
fn vertical_growth(vessel: &Vessel, speed_mps: f64, options: ModelOptions) -> Option<f64> {
    let lin = linearise(vessel, speed_mps, 100.0, options, 1e-6).ok()?;
    block_modes(&lin, VERTICAL, Plane::Vertical)
        .first()
        .map(|m| m.re)
}

/// The speeds in [lo, hi] [m/s] where the least stable vertical-plane mode crosses the
/// imaginary axis: scanned at `step` and refined by bisection to 1e-4 m/s.
pub fn critical_speed(
    vessel: &Vessel,
    lo: f64,
    hi: f64,
    step: f64,
    options: ModelOptions,
) -> Vec<f64> {
    let mut crossings = Vec::new();
    let mut prev: Option<(f64, f64)> = None;
    let mut u = lo;
    while u <= hi + 1e-12 {
        if let Some(g) = vertical_growth(vessel, u, options) {
            if let Some((u0, g0)) = prev
                && (g0 > 0.0) != (g > 0.0)
            {
                let (mut a, mut b, mut ga) = (u0, u, g0);
                while b - a > 1e-4 {
                    let mid = 0.5 * (a + b);
                    match vertical_growth(vessel, mid, options) {
                        Some(gm) if (gm > 0.0) == (ga > 0.0) => (a, ga) = (mid, gm),
                        Some(_) => b = mid,
                        None => break,
                    }
                }
                crossings.push(0.5 * (a + b));
            }
            prev = Some((u, g));
        }
        u += step;
    }
    crossings
}
