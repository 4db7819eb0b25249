//! Stern-plane mixing and unmixing (Eq 5.6-5.9, docs/model.md Sec. 9.1).

use crate::physics::vessel::SternConfiguration;

/// (delta_r, delta_s) from the four stern-plane deflections (Eq 5.6-5.9).
#[inline]
pub fn mix(config: SternConfiguration, d: &[f64; 4]) -> (f64, f64) {
    match config {
        SternConfiguration::Cross => (
            (d[0] + d[1] + d[2] + d[3]) / 4.0,
            (-d[0] + d[1] - d[2] + d[3]) / 4.0,
        ),
        SternConfiguration::Cruciform => ((d[1] + d[3]) / 2.0, (-d[0] - d[2]) / 2.0),
    }
}

/// Per-plane commands for commanded (delta_r, delta_s) (docs/model.md Sec. 9.1), the inverse of [`mix`].
#[inline]
pub fn unmix(config: SternConfiguration, dr: f64, ds: f64) -> [f64; 4] {
    match config {
        SternConfiguration::Cross => [dr - ds, dr + ds, dr - ds, dr + ds],
        SternConfiguration::Cruciform => [-ds, dr, -ds, dr],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unmix_then_mix_is_identity_for_both_sterns() {
        for config in [SternConfiguration::Cross, SternConfiguration::Cruciform] {
            for (dr, ds) in [(0.1, 0.0), (0.0, -0.2), (0.15, 0.05), (-0.3, 0.25)] {
                let (r, s) = mix(config, &unmix(config, dr, ds));
                assert!(
                    (r - dr).abs() < 1e-15 && (s - ds).abs() < 1e-15,
                    "{config:?}"
                );
            }
        }
    }

    #[test]
    fn stern_plane_command_of_the_model_text() {
        // docs/model.md Sec. 14 sternplane: ds = +10 deg gives d1 = d3 = -10, d2 = d4 = +10.
        assert_eq!(
            unmix(SternConfiguration::Cross, 0.0, 10.0),
            [-10.0, 10.0, -10.0, 10.0]
        );
        // One jammed plane: 4 X'(dr^2 + ds^2) = X' d3^2 / 2 (decision 24).
        let (dr, ds) = mix(SternConfiguration::Cross, &[0.0, 0.0, 0.6, 0.0]);
        assert!((4.0 * (dr * dr + ds * ds) - 0.36 / 2.0).abs() < 1e-15);
    }
}
