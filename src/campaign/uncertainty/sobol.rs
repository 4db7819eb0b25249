//! The unscrambled Sobol' sequence (I. M. Sobol', 1967) with the direction numbers of S. Joe
//! and F. Y. Kuo, "Constructing Sobol sequences with better two-dimensional projections", SIAM
//! J. Sci. Comput. 30 (2008) 2635-2654: the first 128 dimensions of their table
//! `new-joe-kuo-6.21201` are in `joe_kuo.txt` (same columns: d, s, a, m_1..m_s).
//!
//! Point i is computed directly, in Gray-code order (Antonov and Saleev, 1979): its coordinate
//! j is the exclusive or of the direction numbers v_{j,k} over the set bits k of
//! g(i) = i xor (i >> 1), so the first values of dimension 1 are 0, 0.5, 0.75, 0.25, 0.375,
//! 0.875, ... as published. A direct formula needs no state, so any thread can compute any
//! sample.

/// The Joe-Kuo table: `d s a m_1 .. m_s` per line, after a header line.
const TABLE: &str = include_str!("joe_kuo.txt");

/// Bits of every coordinate (points of index below 2^32).
pub const BITS: usize = 32;

/// Why a Sobol' generator cannot be built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SobolError {
    #[error("the Sobol' sequence is tabulated for at most {max} dimensions, {asked} were asked")]
    TooManyDimensions { asked: usize, max: usize },
}

/// The direction numbers of the first dimensions of the sequence.
#[derive(Debug, Clone)]
pub struct Sobol {
    /// v[j][k] = m_{j,k+1} 2^(32-k-1): the direction numbers times 2^32.
    directions: Vec<[u32; BITS]>,
}

/// The (s, a, m_1..m_s) of every tabulated dimension from 2 on.
fn table() -> impl Iterator<Item = (u32, u32, Vec<u64>)> {
    TABLE.lines().skip(1).filter_map(|line| {
        let mut words = line.split_whitespace().map(|w| w.parse::<u64>().ok());
        let _d = words.next()??;
        let s = words.next()?? as u32;
        let a = words.next()?? as u32;
        let m: Vec<u64> = words.collect::<Option<Vec<u64>>>()?;
        Some((s, a, m))
    })
}

/// How many dimensions are tabulated (the first, all m = 1, included).
pub fn max_dimensions() -> usize {
    1 + table().count()
}

impl Sobol {
    /// The first `dims` dimensions.
    pub fn new(dims: usize) -> Result<Sobol, SobolError> {
        let max = max_dimensions();
        if dims > max {
            return Err(SobolError::TooManyDimensions { asked: dims, max });
        }
        let mut directions = Vec::with_capacity(dims);
        if dims > 0 {
            // dimension 1: m_k = 1 for every k, the van der Corput sequence in base 2
            directions.push(std::array::from_fn(|k| 1u32 << (BITS - 1 - k)));
        }
        for (s, a, init) in table().take(dims.saturating_sub(1)) {
            let s = s as usize;
            let mut m: Vec<u64> = init;
            // m_k = 2 c_1 m_{k-1} ^ 4 c_2 m_{k-2} ^ ... ^ 2^(s-1) c_{s-1} m_{k-s+1}
            //       ^ 2^s m_{k-s} ^ m_{k-s}, with c_1..c_{s-1} the bits of a (first = highest)
            for k in s..BITS {
                let mut next = m[k - s] ^ (m[k - s] << s);
                for l in 1..s {
                    if (a >> (s - 1 - l)) & 1 == 1 {
                        next ^= m[k - l] << l;
                    }
                }
                m.push(next);
            }
            directions.push(std::array::from_fn(|k| (m[k] << (BITS - 1 - k)) as u32));
        }
        Ok(Sobol { directions })
    }

    /// The number of dimensions.
    pub fn dims(&self) -> usize {
        self.directions.len()
    }

    /// Coordinate `dim` (0-based) of point `index` (0-based, Gray-code order), in [0, 1).
    pub fn coordinate(&self, index: u32, dim: usize) -> f64 {
        let gray = index ^ (index >> 1);
        let v = &self.directions[dim];
        let mut x = 0u32;
        let mut bits = gray;
        let mut k = 0;
        while bits != 0 {
            if bits & 1 == 1 {
                x ^= v[k];
            }
            bits >>= 1;
            k += 1;
        }
        f64::from(x) / 4_294_967_296.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uncertainty_sobol_first_points_are_the_published_sequence() {
        let s = Sobol::new(3).unwrap();
        let first = |d: usize| (0..8).map(|i| s.coordinate(i, d)).collect::<Vec<_>>();
        assert_eq!(first(0), [0.0, 0.5, 0.75, 0.25, 0.375, 0.875, 0.625, 0.125]);
        assert_eq!(first(1), [0.0, 0.5, 0.25, 0.75, 0.375, 0.875, 0.125, 0.625]);
        assert_eq!(first(2), [0.0, 0.5, 0.25, 0.75, 0.625, 0.125, 0.875, 0.375]);
    }

    #[test]
    fn uncertainty_sobol_table_covers_128_dimensions_each_stratified() {
        assert_eq!(max_dimensions(), 128);
        let s = Sobol::new(128).unwrap();
        // every 1-D projection of the first 2^m points has one point in each 2^-m cell
        for d in 0..128 {
            let mut cells = [false; 256];
            for i in 0..256 {
                cells[(s.coordinate(i, d) * 256.0) as usize] = true;
            }
            assert!(cells.iter().all(|c| *c), "dimension {}", d + 1);
        }
        assert!(matches!(
            Sobol::new(129),
            Err(SobolError::TooManyDimensions { .. })
        ));
    }
}
