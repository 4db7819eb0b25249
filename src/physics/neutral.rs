//! The neutral level flight's result types ([`super::trim`]) and the vessel's memo of the
//! trims already solved ([`TrimCache`]), in a leaf file so that [`super::vessel`] can hold the
//! memo without importing the solver that imports the vessel.

use std::sync::Mutex;

/// No neutral level flight at this speed and bow-plane angle.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("no neutral level flight at {speed_kn} kn with the bow planes at {bow_deg} deg: {reason}")]
pub struct TrimError {
    pub speed_kn: f64,
    pub bow_deg: f64,
    pub reason: TrimFailure,
}

/// Why [`super::trim::neutral_level_flight`] found no trim.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TrimFailure {
    /// The speed is not positive: at rest no hydrodynamic force can balance anything.
    #[error("a trim needs a forward speed")]
    NoSpeed,
    /// Newton's method did not reach the tolerance.
    #[error(
        "Newton's method did not converge ({iterations} iterations, largest scaled residual {residual:.3e})"
    )]
    NotConverged { iterations: u32, residual: f64 },
    /// The solution needs the stern planes beyond their limit.
    #[error(
        "the stern planes would have to stand at {ds_deg:.2} deg, beyond the limit of {limit_deg:.2} deg"
    )]
    PlaneLimit { ds_deg: f64, limit_deg: f64 },
    /// The solution needs a shaft speed beyond the vessel's largest.
    #[error("the shaft would have to turn at {rpm:.1} rpm, beyond n_max_rpm {limit_rpm:.1}")]
    RpmLimit { rpm: f64, limit_rpm: f64 },
    /// The solution lies at a pitch where the model does not apply.
    #[error("the solution lies at a pitch of {theta_deg:.1} deg, beyond +-45 deg")]
    PitchLimit { theta_deg: f64 },
}

/// A neutral level flight.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct NeutralTrim {
    /// Surge speed u [m/s].
    pub speed_mps: f64,
    /// Bow-plane angle delta_b [rad] (given).
    pub bow_rad: f64,
    /// Mixed stern-plane angle delta_s [rad] (delta_r = 0).
    pub ds_rad: f64,
    /// Pitch theta [rad].
    pub theta_rad: f64,
    /// Heave velocity w [m/s] (= u tan theta).
    pub w_mps: f64,
    /// Shaft speed n [rpm].
    pub rpm: f64,
    /// Heel phi [rad] that balances the roll moment (the propeller torque).
    pub phi_rad: f64,
    /// Largest scaled residual of the four equations (see the module docs) [-].
    pub residual: f64,
    /// Newton iterations taken.
    pub iterations: u32,
}

/// The arguments a trim depends on besides the vessel: the bits of the speed and of the
/// bow-plane angle, and the model options as a number (`super::trim` encodes them).
pub type TrimKey = [u64; 3];

/// The trims a vessel has already solved, keyed by [`TrimKey`]: a campaign sweeping rudder
/// angles at a few speeds solves each speed's trim once instead of once per case. The solver is
/// a pure function of the vessel and the key, so a remembered trim is bit for bit the one a new
/// solve would give, whichever thread solved it first. A clone (a changed vessel is always a new
/// or cloned value) starts empty; at most [`TrimCache::CAPACITY`] entries are kept.
#[derive(Default)]
pub struct TrimCache {
    entries: Mutex<Vec<(TrimKey, Result<NeutralTrim, TrimError>)>>,
}

impl TrimCache {
    /// Entries kept; further trims are solved every time.
    pub const CAPACITY: usize = 1024;

    /// The remembered trim for `key`, or `solve()` remembered.
    pub fn get_or_solve(
        &self,
        key: TrimKey,
        solve: impl FnOnce() -> Result<NeutralTrim, TrimError>,
    ) -> Result<NeutralTrim, TrimError> {
        let lookup = |entries: &[(TrimKey, Result<NeutralTrim, TrimError>)]| {
            entries.iter().find(|(k, _)| *k == key).map(|(_, v)| *v)
        };
        if let Some(v) = self.entries.lock().ok().and_then(|e| lookup(&e)) {
            return v;
        }
        let v = solve();
        if let Ok(mut e) = self.entries.lock()
            && e.len() < Self::CAPACITY
            && lookup(&e).is_none()
        {
            e.push((key, v));
        }
        v
    }

    /// The number of remembered trims.
    pub fn len(&self) -> usize {
        self.entries.lock().map_or(0, |e| e.len())
    }

    /// Whether no trim is remembered.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl Clone for TrimCache {
    fn clone(&self) -> Self {
        TrimCache::default()
    }
}

impl std::fmt::Debug for TrimCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "TrimCache({} trims)", self.len())
    }
}
