//! Point decimation that keeps what the eye sees.

/// Reduces `points` to at most `max_points`, keeping the shape of the drawn curve.
///
/// The points are cut into consecutive buckets of equal count (on a uniform time grid: equal
/// width, i.e. pixel columns when there are as many buckets as columns); each bucket keeps its
/// first and last point and the points with the smallest and largest y and x (the M4 scheme of
/// Jugel et al., 2014, extended to x for tracks), in their original order. A line through the
/// kept points therefore covers the same vertical and horizontal extent in every bucket and
/// joins the buckets where the original did. The first and last points and the global extrema
/// are always kept. A bucket holding a non-finite point keeps one, so a gap stays a gap.
///
/// Input that already fits is returned unchanged. With `max_points < 8` only the first, last,
/// lowest and highest points are candidates (first and last win when even those do not fit).
pub fn decimate(points: &[(f64, f64)], max_points: usize) -> Vec<(f64, f64)> {
    let n = points.len();
    if n <= max_points {
        return points.to_vec();
    }
    if max_points < 8 {
        return few(points, max_points);
    }
    let mut buckets = max_points / 4;
    loop {
        let kept = bucket_extrema(points, buckets);
        if kept.len() <= max_points {
            return kept.into_iter().map(|i| points[i]).collect();
        }
        // A bucket keeps up to 7 points; shrink the bucket count in proportion and retry.
        let next = (buckets * max_points / kept.len()).min(buckets - 1);
        buckets = next.max(1);
    }
}

fn finite(p: (f64, f64)) -> bool {
    p.0.is_finite() && p.1.is_finite()
}

/// Indices kept with `buckets` buckets, ascending.
fn bucket_extrema(points: &[(f64, f64)], buckets: usize) -> Vec<usize> {
    let n = points.len();
    let mut kept = Vec::with_capacity(buckets * 4);
    let mut bucket = Vec::with_capacity(7);
    for b in 0..buckets {
        let lo = b * n / buckets;
        let hi = (b + 1) * n / buckets;
        if lo >= hi {
            continue;
        }
        bucket.clear();
        bucket.push(lo);
        bucket.push(hi - 1);
        let mut ext: [Option<usize>; 4] = [None; 4]; // min y, max y, min x, max x
        let mut gap = None;
        for (i, &p) in points.iter().enumerate().take(hi).skip(lo) {
            if !finite(p) {
                gap.get_or_insert(i);
                continue;
            }
            let better = |e: Option<usize>, key: fn((f64, f64)) -> f64, less: bool| match e {
                None => true,
                Some(j) => {
                    let (a, b) = (key(p), key(points[j]));
                    if less { a < b } else { a > b }
                }
            };
            if better(ext[0], |q| q.1, true) {
                ext[0] = Some(i);
            }
            if better(ext[1], |q| q.1, false) {
                ext[1] = Some(i);
            }
            if better(ext[2], |q| q.0, true) {
                ext[2] = Some(i);
            }
            if better(ext[3], |q| q.0, false) {
                ext[3] = Some(i);
            }
        }
        bucket.extend(ext.into_iter().flatten());
        bucket.extend(gap);
        bucket.sort_unstable();
        bucket.dedup();
        kept.extend_from_slice(&bucket);
    }
    kept
}

/// First, lowest, highest and last points, in order, as many as fit (first and last first).
fn few(points: &[(f64, f64)], max_points: usize) -> Vec<(f64, f64)> {
    let n = points.len();
    if max_points == 0 || n == 0 {
        return Vec::new();
    }
    if max_points == 1 {
        return vec![points[0]];
    }
    let mut idx = vec![0, n - 1];
    if max_points >= 4 {
        let finite_idx = (0..n).filter(|&i| finite(points[i]));
        let lowest = finite_idx
            .clone()
            .min_by(|&a, &b| points[a].1.total_cmp(&points[b].1));
        let highest = finite_idx.max_by(|&a, &b| points[a].1.total_cmp(&points[b].1));
        idx.extend(lowest);
        idx.extend(highest);
    }
    idx.sort_unstable();
    idx.dedup();
    idx.into_iter().map(|i| points[i]).collect()
}
