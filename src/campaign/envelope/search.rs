//! The search of one speed's envelope, blind to submarines: a safety function of one number on
//! a range, sampled at `coarse` evenly spaced points, every safe/unsafe change between
//! neighbours bisected to the resolution.
//!
//! The cost is `coarse` runs plus about `log2(spacing / resolution)` runs per boundary, against
//! `floor((hi - lo) / resolution) + 1` for the grid at the resolution. A boundary that falls
//! between two coarse points of the same safety (a band narrower than the coarse spacing) is
//! not seen: `coarse` is the finest feature the search is sure to find.

use serde::{Deserialize, Serialize};

/// What one run at a value said.
#[derive(Debug, Clone, PartialEq)]
pub enum Safety {
    /// Every required criterion passed and the run did not error.
    Safe,
    /// Why not: `"<requirement id>: <verdict summary>"`, or the error of the run.
    Unsafe(String),
}

impl Safety {
    /// Whether the run was safe.
    pub fn is_safe(&self) -> bool {
        matches!(self, Safety::Safe)
    }
}

/// The range and sampling of a search, in the unit of the searched key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchRange {
    pub lo: f64,
    pub hi: f64,
    /// Bisection stops when the interval is at most this wide (> 0).
    pub resolution: f64,
    /// Evenly spaced first samples, `lo` and `hi` included (>= 2).
    pub coarse: usize,
}

impl SearchRange {
    /// The `i`-th coarse point (the last one is `hi` exactly).
    pub fn coarse_point(&self, i: usize) -> f64 {
        if i + 1 >= self.coarse {
            self.hi
        } else {
            self.lo + (self.hi - self.lo) * i as f64 / (self.coarse - 1) as f64
        }
    }

    /// The runs of the grid at the resolution: `floor((hi - lo) / resolution) + 1` (a quotient
    /// within 1e-9 of an integer counts as that integer).
    pub fn grid_runs(&self) -> usize {
        let steps = (self.hi - self.lo) / self.resolution;
        (steps + 1e-9).floor() as usize + 1
    }
}

/// A change between safe and unsafe values, bracketed to the resolution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Boundary {
    /// The last safe value found.
    pub safe: f64,
    /// The first unsafe value found (above or below `safe`).
    #[serde(rename = "unsafe")]
    pub unsafe_: f64,
    /// The criterion that failed at `unsafe`: `"<requirement id>: <verdict summary>"`.
    pub failed: String,
}

/// A maximal interval of safe values: from the safe side of its lower boundary (or `lo`) to
/// the safe side of its upper boundary (or `hi`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Band {
    pub from: f64,
    pub to: f64,
}

/// What a search found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Found {
    /// Safe bands, ascending.
    pub bands: Vec<Band>,
    /// Boundaries, ascending.
    pub boundaries: Vec<Boundary>,
    /// Runs spent.
    pub runs: usize,
    /// Runs of the grid at the resolution over the range.
    pub grid_runs: usize,
    /// The first failure at a coarse point when every coarse point is unsafe (no boundary
    /// then says why), else `None`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub all_unsafe: Option<String>,
}

/// The safe/unsafe changes of a grid of (value, safe) points in order: each as (the safe
/// value, the unsafe one) of a neighbouring pair that differs (what [`search`] must find).
pub fn grid_changes(grid: &[(f64, bool)]) -> Vec<(f64, f64)> {
    grid.windows(2)
        .filter(|w| w[0].1 != w[1].1)
        .map(|w| {
            if w[0].1 {
                (w[0].0, w[1].0)
            } else {
                (w[1].0, w[0].0)
            }
        })
        .collect()
}

/// Searches `range` with `safety`, which is called once per run, in a fixed order (coarse
/// points ascending, then each change's bisection), so the result depends only on `safety`.
pub fn search(range: &SearchRange, safety: &mut dyn FnMut(f64) -> Safety) -> Found {
    let coarse = range.coarse.max(2);
    let points: Vec<(f64, Safety)> = (0..coarse)
        .map(|i| {
            let x = range.coarse_point(i);
            (x, safety(x))
        })
        .collect();
    let mut runs = coarse;
    let mut boundaries = Vec::new();
    // The boundary between coarse points i and i + 1, when their safety differs.
    let mut between: Vec<Option<usize>> = vec![None; coarse - 1];
    for i in 0..coarse - 1 {
        let (a, sa) = &points[i];
        let (b, sb) = &points[i + 1];
        if sa.is_safe() == sb.is_safe() {
            continue;
        }
        // Invariant: `lo` has the safety of `a`, `hi` that of `b`.
        let (mut lo, mut hi) = (*a, *b);
        let mut hi_why = sb.clone();
        let mut lo_why = sa.clone();
        while hi - lo > range.resolution {
            let mid = lo + (hi - lo) / 2.0;
            if mid <= lo || mid >= hi {
                break; // no float between them
            }
            let s = safety(mid);
            runs += 1;
            if s.is_safe() == sa.is_safe() {
                lo = mid;
                lo_why = s;
            } else {
                hi = mid;
                hi_why = s;
            }
        }
        let (safe, unsafe_, why) = if sa.is_safe() {
            (lo, hi, hi_why)
        } else {
            (hi, lo, lo_why)
        };
        let failed = match why {
            Safety::Unsafe(w) => w,
            Safety::Safe => String::new(),
        };
        between[i] = Some(boundaries.len());
        boundaries.push(Boundary {
            safe,
            unsafe_,
            failed,
        });
    }
    let mut bands = Vec::new();
    let mut i = 0;
    while i < coarse {
        if !points[i].1.is_safe() {
            i += 1;
            continue;
        }
        let start = i;
        while i + 1 < coarse && points[i + 1].1.is_safe() {
            i += 1;
        }
        let from = match start.checked_sub(1).and_then(|k| between[k]) {
            Some(b) => boundaries[b].safe,
            None => range.lo,
        };
        let to = match between.get(i).copied().flatten() {
            Some(b) => boundaries[b].safe,
            None => range.hi,
        };
        bands.push(Band { from, to });
        i += 1;
    }
    let all_unsafe = bands.is_empty().then(|| match &points[0].1 {
        Safety::Unsafe(w) => w.clone(),
        Safety::Safe => String::new(),
    });
    Found {
        bands,
        boundaries,
        runs,
        grid_runs: range.grid_runs(),
        all_unsafe,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn range(lo: f64, hi: f64, resolution: f64, coarse: usize) -> SearchRange {
        SearchRange {
            lo,
            hi,
            resolution,
            coarse,
        }
    }

    /// Safe inside every `(from, to)` interval (ends included).
    fn inside(bands: &'static [(f64, f64)]) -> impl FnMut(f64) -> Safety {
        move |x| {
            if bands.iter().any(|(a, b)| x >= *a && x <= *b) {
                Safety::Safe
            } else {
                Safety::Unsafe(format!("REQ-1: value {x}"))
            }
        }
    }

    fn check_brackets(found: &Found, truth: &[f64], resolution: f64) {
        assert_eq!(found.boundaries.len(), truth.len(), "{found:?}");
        for (b, t) in found.boundaries.iter().zip(truth) {
            let (lo, hi) = (b.safe.min(b.unsafe_), b.safe.max(b.unsafe_));
            assert!(lo <= *t && *t <= hi, "{t} not in {b:?}");
            assert!(hi - lo <= resolution, "{b:?} wider than {resolution}");
            assert!(b.failed.starts_with("REQ-1: "), "{b:?}");
        }
    }

    #[test]
    fn one_band_in_the_middle_is_bracketed_on_both_sides() {
        let r = range(0.0, 400.0, 1.0, 8);
        let found = search(&r, &mut inside(&[(37.3, 301.6)]));
        check_brackets(&found, &[37.3, 301.6], 1.0);
        assert_eq!(found.bands.len(), 1);
        let band = found.bands[0];
        assert!(
            (band.from - 37.3).abs() <= 1.0 && band.from >= 37.3,
            "{band:?}"
        );
        assert!(
            (band.to - 301.6).abs() <= 1.0 && band.to <= 301.6,
            "{band:?}"
        );
        assert_eq!(found.grid_runs, 401);
    }

    #[test]
    fn two_bands_give_four_boundaries() {
        let r = range(0.0, 100.0, 0.5, 8);
        let found = search(&r, &mut inside(&[(5.2, 40.1), (62.0, 90.3)]));
        check_brackets(&found, &[5.2, 40.1, 62.0, 90.3], 0.5);
        assert_eq!(found.bands.len(), 2);
        assert!(found.bands[0].to < found.bands[1].from);
    }

    #[test]
    fn a_boundary_on_a_sample_point_is_bracketed_by_it() {
        // 50 is a bisection midpoint of the coarse pair (0, 100) with coarse = 2.
        let r = range(0.0, 100.0, 1.0, 2);
        let found = search(&r, &mut inside(&[(0.0, 50.0)]));
        check_brackets(&found, &[50.0], 1.0);
        assert_eq!(found.boundaries[0].safe, 50.0, "50 is safe (ends included)");
        assert_eq!(
            found.bands,
            vec![Band {
                from: 0.0,
                to: 50.0
            }]
        );
    }

    #[test]
    fn all_safe_costs_the_coarse_points_only() {
        let r = range(10.0, 20.0, 0.01, 8);
        let found = search(&r, &mut |_| Safety::Safe);
        assert_eq!(found.runs, 8);
        assert!(found.boundaries.is_empty());
        assert_eq!(
            found.bands,
            vec![Band {
                from: 10.0,
                to: 20.0
            }]
        );
        assert_eq!(found.all_unsafe, None);
    }

    #[test]
    fn all_unsafe_has_no_band_and_says_why() {
        let r = range(10.0, 20.0, 0.01, 5);
        let found = search(&r, &mut |_| Safety::Unsafe("REQ-2: too deep".into()));
        assert_eq!(found.runs, 5);
        assert!(found.bands.is_empty() && found.boundaries.is_empty());
        assert_eq!(found.all_unsafe.as_deref(), Some("REQ-2: too deep"));
    }

    #[test]
    fn a_hundred_steps_or_more_cost_at_most_a_fifth_of_the_grid() {
        for (steps, truth) in [
            (100usize, &[(13.0, 71.0)][..]),
            (400, &[(0.0, 123.4)][..]),
            (1000, &[(250.5, 612.25)][..]),
        ] {
            let r = range(0.0, steps as f64, 1.0, 8);
            let bands: &'static [(f64, f64)] = Box::leak(truth.to_vec().into_boxed_slice());
            let found = search(&r, &mut inside(bands));
            assert!(
                5 * found.runs <= found.grid_runs,
                "{steps} steps: {} runs for a grid of {}",
                found.runs,
                found.grid_runs
            );
        }
    }

    #[test]
    fn the_boundaries_agree_with_the_grid_to_the_resolution() {
        let r = range(0.0, 120.0, 1.0, 8);
        let truth: &[(f64, f64)] = &[(17.25, 83.7)];
        let found = search(&r, &mut inside(truth));
        let mut safety = inside(truth);
        let grid: Vec<(f64, bool)> = (0..r.grid_runs())
            .map(|k| {
                let x = r.lo + k as f64 * r.resolution;
                (x, safety(x).is_safe())
            })
            .collect();
        let changes = grid_changes(&grid);
        assert_eq!(changes.len(), found.boundaries.len());
        for (b, (safe, unsafe_)) in found.boundaries.iter().zip(changes) {
            assert!((b.safe - safe).abs() <= r.resolution, "{b:?} vs {safe}");
            assert!(
                (b.unsafe_ - unsafe_).abs() <= r.resolution,
                "{b:?} vs {unsafe_}"
            );
        }
    }

    #[test]
    fn the_grid_counts_a_range_that_is_a_whole_number_of_steps_once() {
        assert_eq!(range(0.0, 1.0, 0.1, 2).grid_runs(), 11);
        assert_eq!(range(0.0, 1.05, 0.1, 2).grid_runs(), 11);
        assert_eq!(range(10.0, 300.0, 5.0, 2).grid_runs(), 59);
    }
}
