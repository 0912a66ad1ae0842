//! A uniform cell list of discs: the neighbour query of the advancing front and of every
//! baseline, with the
//! exact acceptance test of a candidate disc.
//!
//! Floats only *select* candidates; [`DiscGrid::fits`] decides with
//! [`disc_separation`] and [`BoundaryIndex::disc_inside`], both exact.
//!
//! A periodic grid ([`DiscGrid::periodic`]) wraps its cells around the cell's seams and
//! tests every image of a neighbour, exactly ([`disc_separation_shifted`]).

use super::{BoundaryIndex, Particle};
use crate::polygon::Period;
use crate::predicates::{disc_separation, disc_separation_shifted, Point2, Sign};

/// Disc indices bucketed by the cell of their centre.
#[derive(Clone, Debug)]
pub(crate) struct DiscGrid {
    x0: f64,
    y0: f64,
    side: f64,
    /// The rows' side: `side`, except in a periodic grid, whose columns and rows each
    /// divide their side of the cell.
    side_y: f64,
    cols: usize,
    rows: usize,
    cells: Vec<Vec<u32>>,
    /// The largest radius ever inserted: how far a neighbour's disc can reach.
    r_max: f64,
    /// A periodic grid: columns and rows wrap around, neighbours are tested with images.
    period: Option<Period>,
}

impl DiscGrid {
    /// A grid over the box `lo..hi` with cells of `side` (clamped so the grid has at most
    /// about 4 million cells).
    pub(crate) fn new(lo: Point2, hi: Point2, side: f64) -> DiscGrid {
        let (w, h) = ((hi.x - lo.x).max(0.0), (hi.y - lo.y).max(0.0));
        let side = side.max((w * h / 4.0e6).sqrt()).max(f64::MIN_POSITIVE);
        let cols = ((w / side).ceil() as usize).max(1);
        let rows = ((h / side).ceil() as usize).max(1);
        DiscGrid {
            x0: lo.x,
            y0: lo.y,
            side,
            side_y: side,
            cols,
            rows,
            cells: vec![Vec::new(); cols * rows],
            r_max: 0.0,
            period: None,
        }
    }

    /// A grid over the periodic cell `period` with cells of at least `side` (about 4
    /// million cells at most): `floor(W / side)` columns of width `W / cols`, the same
    /// for rows, so the last column meets the first at the seam.
    pub(crate) fn periodic(period: Period, side: f64) -> DiscGrid {
        let (w, h) = (period.width, period.height);
        let side = side.max((w * h / 4.0e6).sqrt()).max(f64::MIN_POSITIVE);
        let cols = ((w / side).floor() as usize).max(1);
        let rows = ((h / side).floor() as usize).max(1);
        DiscGrid {
            x0: 0.0,
            y0: 0.0,
            side: w / cols as f64,
            side_y: h / rows as f64,
            cols,
            rows,
            cells: vec![Vec::new(); cols * rows],
            r_max: 0.0,
            period: Some(period),
        }
    }

    /// The period of a periodic grid.
    pub(crate) fn period(&self) -> Option<Period> {
        self.period
    }

    /// The image of `q` nearest to `c` (minimum image; `q` itself without a period), a
    /// float construction for building candidate positions.
    pub(crate) fn image_near(&self, q: &Point2, c: &Point2) -> Point2 {
        match &self.period {
            None => *q,
            Some(p) => {
                let s = p.nearest_shift(c, q);
                Point2::new(q.x + s.x, q.y + s.y)
            }
        }
    }

    /// Whether the closed disc `(c, r)` overlaps disc `q` or, in a periodic grid, any of
    /// its images (exact: [`disc_separation`], [`disc_separation_shifted`]).
    pub(crate) fn overlaps(&self, c: &Point2, r: f64, q: &Particle) -> bool {
        match &self.period {
            None => disc_separation(c, r, &q.centre(), q.r) == Sign::Negative,
            Some(p) => p
                .shifts()
                .iter()
                .any(|s| disc_separation_shifted(c, r, &q.centre(), q.r, s) == Sign::Negative),
        }
    }

    /// The cell of a point, clamped to the grid (points outside the box land in the
    /// border cells, which the margin of [`DiscGrid::for_each_near`] still covers).
    fn cell(&self, x: f64, y: f64) -> (usize, usize) {
        let cx = ((x - self.x0) / self.side).floor();
        let cy = ((y - self.y0) / self.side_y).floor();
        let clamp = |v: f64, n: usize| {
            if v.is_nan() || v < 0.0 {
                0
            } else {
                (v as usize).min(n - 1)
            }
        };
        (clamp(cx, self.cols), clamp(cy, self.rows))
    }

    pub(crate) fn insert(&mut self, index: usize, p: &Particle) {
        let (cx, cy) = self.cell(p.x, p.y);
        self.cells[cy * self.cols + cx].push(index as u32);
        self.r_max = self.r_max.max(p.r);
    }

    pub(crate) fn clear(&mut self) {
        self.cells.iter_mut().for_each(Vec::clear);
        self.r_max = 0.0;
    }

    /// Calls `f` with every inserted index whose centre may lie within `reach` of `c`.
    /// One extra cell on every side absorbs the rounding of the cell coordinates, so no
    /// centre within `reach` (reals) is skipped; clamping only merges far cells in.
    ///
    /// A periodic grid wraps the range of cells around the seams (each cell at most
    /// once), so the centres within `reach` of any image of `c` are all visited.
    pub(crate) fn for_each_near(&self, c: &Point2, reach: f64, mut f: impl FnMut(usize)) {
        if self.period.is_some() {
            let range = |v: f64, side: f64, n: usize| -> Vec<usize> {
                let a = ((v - reach) / side).floor() - 1.0;
                let b = ((v + reach) / side).floor() + 1.0;
                if !(a.is_finite() && b.is_finite()) || b - a + 1.0 >= n as f64 {
                    return (0..n).collect();
                }
                let n = n as i64;
                ((a as i64)..=(b as i64))
                    .map(|k| k.rem_euclid(n) as usize)
                    .collect()
            };
            for gy in range(c.y, self.side_y, self.rows) {
                for gx in range(c.x, self.side, self.cols) {
                    for &j in &self.cells[gy * self.cols + gx] {
                        f(j as usize);
                    }
                }
            }
            return;
        }
        let (ax, ay) = self.cell(c.x - reach, c.y - reach);
        let (bx, by) = self.cell(c.x + reach, c.y + reach);
        let (ax, ay) = (ax.saturating_sub(1), ay.saturating_sub(1));
        let (bx, by) = ((bx + 1).min(self.cols - 1), (by + 1).min(self.rows - 1));
        for gy in ay..=by {
            for gx in ax..=bx {
                for &j in &self.cells[gy * self.cols + gx] {
                    f(j as usize);
                }
            }
        }
    }

    /// Whether the closed disc `(c, r)` overlaps none of `discs` (exact
    /// [`DiscGrid::overlaps`], images included in a periodic grid; touching is fine). A
    /// disc can overlap `(c, r)` only if its centre (or an image of it) is nearer than
    /// `r + r_max`, so that reach loses nothing.
    pub(crate) fn clear_of_discs(&self, discs: &[Particle], c: &Point2, r: f64) -> bool {
        let mut clear = true;
        self.for_each_near(c, r + self.r_max, |j| {
            if clear && self.overlaps(c, r, &discs[j]) {
                clear = false;
            }
        });
        clear
    }

    /// The exact acceptance test of a candidate: apart from every disc and inside the
    /// domain.
    pub(crate) fn fits(
        &self,
        discs: &[Particle],
        boundary: &BoundaryIndex,
        c: &Point2,
        r: f64,
    ) -> bool {
        c.x.is_finite()
            && c.y.is_finite()
            && self.clear_of_discs(discs, c, r)
            && boundary.disc_inside(c, r)
    }
}
