//! Clipping of polylines to the plotting frame, in chart units.

/// The pieces of the finite, in-range parts of a polyline (Liang-Barsky clipping per segment).
pub(super) fn clipped_runs(
    points: &[(f64, f64)],
    x: (f64, f64),
    y: (f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let inside = |p: (f64, f64)| p.0 >= x.0 && p.0 <= x.1 && p.1 >= y.0 && p.1 <= y.1;
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let mut prev: Option<(f64, f64)> = None;
    let flush = |current: &mut Vec<(f64, f64)>, runs: &mut Vec<Vec<(f64, f64)>>| {
        if !current.is_empty() {
            runs.push(std::mem::take(current));
        }
    };
    for &p in points {
        if !(p.0.is_finite() && p.1.is_finite()) {
            flush(&mut current, &mut runs);
            prev = None;
            continue;
        }
        match prev {
            None => {
                if inside(p) {
                    current.push(p);
                }
            }
            Some(a) => match clip_segment(a, p, x, y) {
                None => flush(&mut current, &mut runs),
                Some((c0, c1)) => {
                    if current.last() != Some(&c0) {
                        flush(&mut current, &mut runs);
                        current.push(c0);
                    }
                    current.push(c1);
                    if c1 != p {
                        flush(&mut current, &mut runs);
                    }
                }
            },
        }
        prev = Some(p);
    }
    flush(&mut current, &mut runs);
    runs
}

type Pt = (f64, f64);

fn clip_segment(a: Pt, b: Pt, x: (f64, f64), y: (f64, f64)) -> Option<(Pt, Pt)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x.0),
        (dx, x.1 - a.0),
        (-dy, a.1 - y.0),
        (dy, y.1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    let at = |t: f64| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            b
        } else {
            (a.0 + t * dx, a.1 + t * dy)
        }
    };
    Some((at(t0), at(t1)))
}
