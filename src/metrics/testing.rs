//! Synthetic trajectories with known metrics, and the reference series, for the tests of every
//! metric family. Every synthetic sample is kinematically consistent (MODEL.md Sec. 11): the body
//! velocities and rates are the ones that produce the written positions and angles, so Hermite
//! interpolation, which uses those rates, sees the same curve.

use std::path::Path;

use crate::physics::sample::Sample;

/// A reference series of `reference/flipper_topolino/<name>.csv`.
pub fn read_reference(name: &str) -> Vec<Sample> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("reference/flipper_topolino")
        .join(format!("{name}.csv"));
    crate::output::read_trace_csv(&path).expect("reference series readable")
}
