//! Where the drawn lines run, as a grid of pixel cells, so that text can go where none passes.

/// A box in SVG pixels: top left corner and size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Rect {
    pub x: f64,
    pub y: f64,
    pub w: f64,
    pub h: f64,
}

impl Rect {
    pub fn new(x: f64, y: f64, w: f64, h: f64) -> Rect {
        Rect { x, y, w, h }
    }

    /// Whether the two boxes share any area.
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x < o.x + o.w && o.x < self.x + self.w && self.y < o.y + o.h && o.y < self.y + self.h
    }

    /// Whether `self` lies inside `o`.
    pub fn within(&self, o: &Rect) -> bool {
        self.x >= o.x
            && self.y >= o.y
            && self.x + self.w <= o.x + o.w
            && self.y + self.h <= o.y + o.h
    }

    /// The box grown by `d` on every side.
    pub fn grown(&self, d: f64) -> Rect {
        Rect::new(self.x - d, self.y - d, self.w + 2.0 * d, self.h + 2.0 * d)
    }
}

/// Side of a grid cell [px].
const CELL: f64 = 3.0;

/// The cells of a region that a stroke may touch. Marking is conservative: every cell a
/// segment (widened by its half-width) passes through is marked, so a box over unmarked cells
/// only is free of ink.
pub(super) struct Ink {
    origin: (f64, f64),
    nx: usize,
    ny: usize,
    marked: Vec<bool>,
    /// Summed-area table of `marked`, (nx + 1) x (ny + 1), built by [`Ink::finish`].
    sum: Vec<u32>,
}

impl Ink {
    /// An empty grid over `region`.
    pub fn new(region: Rect) -> Ink {
        let nx = (region.w / CELL).ceil().max(1.0) as usize;
        let ny = (region.h / CELL).ceil().max(1.0) as usize;
        Ink {
            origin: (region.x, region.y),
            nx,
            ny,
            marked: vec![false; nx * ny],
            sum: Vec::new(),
        }
    }

    /// Cell index range [lo, hi] covering the pixel interval [a, b] on one axis.
    fn cells(&self, a: f64, b: f64, origin: f64, n: usize) -> Option<(usize, usize)> {
        let lo = ((a - origin) / CELL).floor();
        let hi = ((b - origin) / CELL).floor();
        if hi < 0.0 || lo >= n as f64 || !lo.is_finite() || !hi.is_finite() {
            return None;
        }
        Some((lo.max(0.0) as usize, (hi as usize).min(n - 1)))
    }

    /// Marks the cells of the box.
    pub fn rect(&mut self, r: Rect) {
        let (Some((i0, i1)), Some((j0, j1))) = (
            self.cells(r.x, r.x + r.w, self.origin.0, self.nx),
            self.cells(r.y, r.y + r.h, self.origin.1, self.ny),
        ) else {
            return;
        };
        for j in j0..=j1 {
            for i in i0..=i1 {
                self.marked[j * self.nx + i] = true;
            }
        }
    }

    /// Marks a segment of half-width `halo` [px]: in pieces no longer than a cell, each by
    /// its bounding box widened by `halo`.
    pub fn segment(&mut self, a: (f64, f64), b: (f64, f64), halo: f64) {
        if !(a.0.is_finite() && a.1.is_finite() && b.0.is_finite() && b.1.is_finite()) {
            return;
        }
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        let pieces = ((len / CELL).ceil() as usize).clamp(1, 10_000);
        for k in 0..pieces {
            let (t0, t1) = (k as f64 / pieces as f64, (k + 1) as f64 / pieces as f64);
            let p = (a.0 + t0 * (b.0 - a.0), a.1 + t0 * (b.1 - a.1));
            let q = (a.0 + t1 * (b.0 - a.0), a.1 + t1 * (b.1 - a.1));
            let (x0, x1) = (p.0.min(q.0), p.0.max(q.0));
            let (y0, y1) = (p.1.min(q.1), p.1.max(q.1));
            self.rect(Rect::new(x0, y0, x1 - x0, y1 - y0).grown(halo));
        }
    }

    /// Marks a polyline; non-finite points break it.
    pub fn polyline(&mut self, points: &[(f64, f64)], halo: f64) {
        for w in points.windows(2) {
            self.segment(w[0], w[1], halo);
        }
        if let [p] = points {
            self.segment(*p, *p, halo);
        }
    }

    /// Builds the summed-area table; call after the last mark, before [`Ink::free`].
    pub fn finish(&mut self) {
        let w = self.nx + 1;
        self.sum = vec![0; w * (self.ny + 1)];
        for j in 0..self.ny {
            let mut row = 0;
            for i in 0..self.nx {
                row += u32::from(self.marked[j * self.nx + i]);
                self.sum[(j + 1) * w + i + 1] = self.sum[j * w + i + 1] + row;
            }
        }
    }

    /// Whether no marked cell touches the box (parts outside the grid count as free).
    pub fn free(&self, r: Rect) -> bool {
        let (Some((i0, i1)), Some((j0, j1))) = (
            self.cells(r.x, r.x + r.w, self.origin.0, self.nx),
            self.cells(r.y, r.y + r.h, self.origin.1, self.ny),
        ) else {
            return true;
        };
        let w = self.nx + 1;
        let s = |i: usize, j: usize| self.sum[j * w + i];
        s(i1 + 1, j1 + 1) + s(i0, j0) == s(i0, j1 + 1) + s(i1 + 1, j0)
    }
}
