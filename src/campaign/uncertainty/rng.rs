//! A counter-based random stream: the uniform number of a (seed, stream, index) triple is a
//! hash of the triple, not the next state of a generator, so sample i of a design is the same
//! numbers whatever order, thread or shard computes it in (issue 12, "Deterministic").
//!
//! The hash is the 64-bit finaliser of SplitMix64 (Steele, Lea and Flood, "Fast splittable
//! pseudorandom number generators", OOPSLA 2014) applied in a chain over the three words, each
//! scrambled with an odd constant first; its output passes as independent uniform bits for
//! Monte Carlo use (the finaliser is a bijection with full avalanche).

/// The golden-ratio increment of SplitMix64.
const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// The SplitMix64 finaliser: a bijection of u64 with full avalanche.
pub fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// 64 random bits of the triple (`seed`, `stream`, `index`).
pub fn bits(seed: u64, stream: u64, index: u64) -> u64 {
    let a = mix(seed.wrapping_add(GOLDEN));
    let b = mix(a ^ stream
        .wrapping_mul(0xD6E8_FEB8_6659_FD93)
        .wrapping_add(GOLDEN));
    mix(b ^ index
        .wrapping_mul(0xA076_1D64_78BD_642F)
        .wrapping_add(GOLDEN))
}

/// A uniform number in the open interval (0, 1) of the triple: the top 53 bits, centred in
/// their cell, so that neither 0 nor 1 occurs (the inverse normal CDF is finite on it).
pub fn uniform(seed: u64, stream: u64, index: u64) -> f64 {
    ((bits(seed, stream, index) >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// A uniform integer in `0..n` (`n` > 0) of the triple, by the multiply-shift of the top
/// 32 bits (bias below 2^-32 n, negligible for the permutations of a design).
pub fn below(seed: u64, stream: u64, index: u64, n: u32) -> u32 {
    (((bits(seed, stream, index) >> 32) * u64::from(n)) >> 32) as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uncertainty_stream_is_a_function_of_its_triple_only() {
        assert_eq!(uniform(7, 3, 11), uniform(7, 3, 11));
        assert_ne!(uniform(7, 3, 11), uniform(7, 3, 12));
        assert_ne!(uniform(7, 3, 11), uniform(7, 4, 11));
        assert_ne!(uniform(7, 3, 11), uniform(8, 3, 11));
    }

    #[test]
    fn uncertainty_stream_is_uniform_in_the_open_unit_interval() {
        let n = 100_000;
        let mut sum = 0.0;
        let mut bins = [0usize; 10];
        for i in 0..n {
            let u = uniform(42, 0, i);
            assert!(u > 0.0 && u < 1.0);
            sum += u;
            bins[(u * 10.0) as usize] += 1;
        }
        assert!((sum / n as f64 - 0.5).abs() < 0.005);
        for b in bins {
            // 10 000 expected, sd 95
            assert!((b as f64 - 10_000.0).abs() < 500.0, "{bins:?}");
        }
        for i in 0..1000 {
            assert!(below(1, 2, i, 7) < 7);
        }
    }
}
