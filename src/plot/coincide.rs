//! Series that coincide on the figure (a port and a starboard run of the same depth, a design
//! and an unchanged variant): found in pixels, so that the later one gets a dash pattern and
//! both stay visible.

use std::collections::HashMap;

/// How close [px] a point must be to the other curve to count as on it.
const NEAR_PX: f64 = 1.5;
/// The share of a curve's length on another that makes the two coincide.
const SHARE: f64 = 0.6;
/// Step along a curve between two tested points [px].
const STEP_PX: f64 = 2.0;
/// Side of a bucket of the segment index [px].
const BUCKET: f64 = 8.0;

type Pt = (f64, f64);

/// The pixel runs of one curve.
pub(super) type Runs = Vec<Vec<Pt>>;

/// The segments of a curve, bucketed by position.
struct Segments(HashMap<(i64, i64), Vec<(Pt, Pt)>>);

fn bucket(p: Pt) -> (i64, i64) {
    ((p.0 / BUCKET).floor() as i64, (p.1 / BUCKET).floor() as i64)
}

impl Segments {
    fn new(runs: &[Vec<Pt>]) -> Segments {
        let mut map: HashMap<(i64, i64), Vec<(Pt, Pt)>> = HashMap::new();
        for run in runs {
            for w in run.windows(2) {
                let (a, b) = (bucket(w[0]), bucket(w[1]));
                for i in a.0.min(b.0)..=a.0.max(b.0) {
                    for j in a.1.min(b.1)..=a.1.max(b.1) {
                        map.entry((i, j)).or_default().push((w[0], w[1]));
                    }
                }
            }
        }
        Segments(map)
    }

    /// Whether `p` lies within [`NEAR_PX`] of a segment.
    fn near(&self, p: Pt) -> bool {
        let (bi, bj) = bucket(p);
        (bi - 1..=bi + 1).any(|i| {
            (bj - 1..=bj + 1).any(|j| {
                self.0
                    .get(&(i, j))
                    .is_some_and(|segs| segs.iter().any(|&(a, b)| distance(p, a, b) <= NEAR_PX))
            })
        })
    }
}

/// Distance from `p` to the segment a-b.
fn distance(p: Pt, a: Pt, b: Pt) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p.0 - a.0 - t * dx).hypot(p.1 - a.1 - t * dy)
}

/// The share of the length of `runs` that lies on `other`.
fn share_on(runs: &[Vec<Pt>], other: &Segments) -> f64 {
    let (mut on, mut all) = (0usize, 0usize);
    for run in runs {
        for w in run.windows(2) {
            let len = (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1);
            let n = ((len / STEP_PX).ceil() as usize).clamp(1, 10_000);
            for k in 0..n {
                let t = k as f64 / n as f64;
                let p = (
                    w[0].0 + t * (w[1].0 - w[0].0),
                    w[0].1 + t * (w[1].1 - w[0].1),
                );
                all += 1;
                on += usize::from(other.near(p));
            }
        }
    }
    if all == 0 {
        0.0
    } else {
        on as f64 / all as f64
    }
}

/// For each curve (its pixel runs, `None` for one that takes no part), how many coinciding
/// curves lie under it: 0 when it coincides with no earlier one, else one more than the
/// deepest earlier curve it coincides with.
pub(super) fn levels(curves: &[Option<Runs>]) -> Vec<usize> {
    let mut levels = vec![0; curves.len()];
    let mut index: Vec<Option<Segments>> = Vec::with_capacity(curves.len());
    for (j, c) in curves.iter().enumerate() {
        if let Some(runs) = c {
            for i in 0..j {
                if let Some(seg) = &index[i]
                    && share_on(runs, seg) > SHARE
                {
                    levels[j] = levels[j].max(levels[i] + 1);
                }
            }
        }
        index.push(c.as_ref().map(|r| Segments::new(r)));
    }
    levels
}
