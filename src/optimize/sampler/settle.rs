//! The disc grid (the room left at a point) and the settle pass, which gives each disc
//! exactly the room it has, with a float margin.

use super::bins::*;
use crate::optimize::packing::Particle;
use crate::optimize::psd::Psd;
use crate::polygon::{Domain, Period};
use crate::predicates::Point2;

/// The settle margin in the domain's coordinates (see [`SETTLE_MARGIN`]).
pub(super) fn settle_margin(domain: &Domain) -> f64 {
    let (lo, hi) = domain.bbox();
    SETTLE_MARGIN * lo.x.abs().max(lo.y.abs()).max(hi.x.abs()).max(hi.y.abs())
}

/// Discs by grid cell, for the room left at a point. On a periodic cell the cells wrap
/// around the seams and distances are to the nearest image.
pub(super) struct DiscGrid {
    lo: Point2,
    reach: f64,
    /// The rows' side: `reach`, except on a periodic cell.
    reach_y: f64,
    cols: usize,
    rows: usize,
    cells: Vec<Vec<usize>>,
    period: Option<Period>,
}

impl DiscGrid {
    pub(super) fn new(domain: &Domain, reach: f64, particles: &[Particle]) -> DiscGrid {
        let (lo, hi) = domain.bbox();
        let period = domain.period();
        let (cols, rows, reach, reach_y) = match &period {
            None => (
                (((hi.x - lo.x) / reach).ceil() as usize).max(1),
                (((hi.y - lo.y) / reach).ceil() as usize).max(1),
                reach,
                reach,
            ),
            // Whole cells of at least `reach` dividing each side.
            Some(p) => {
                let cols = ((p.width / reach).floor() as usize).max(1);
                let rows = ((p.height / reach).floor() as usize).max(1);
                (cols, rows, p.width / cols as f64, p.height / rows as f64)
            }
        };
        let mut g = DiscGrid {
            lo,
            reach,
            reach_y,
            cols,
            rows,
            cells: vec![Vec::new(); cols * rows],
            period,
        };
        for (i, p) in particles.iter().enumerate() {
            g.push(i, &p.centre());
        }
        g
    }
    pub(super) fn cell(&self, q: &Point2) -> (usize, usize) {
        let cx = (((q.x - self.lo.x) / self.reach).max(0.0) as usize).min(self.cols - 1);
        let cy = (((q.y - self.lo.y) / self.reach_y).max(0.0) as usize).min(self.rows - 1);
        (cx, cy)
    }

    /// The distance from `q` to `p`'s centre (its nearest image on a periodic cell).
    fn distance(&self, p: &Particle, q: &Point2) -> f64 {
        match &self.period {
            None => ((p.x - q.x).powi(2) + (p.y - q.y).powi(2)).sqrt(),
            Some(c) => {
                let d = c.delta(&p.centre(), q);
                (d.x.powi(2) + d.y.powi(2)).sqrt()
            }
        }
    }

    /// The distance from `q` to the domain's boundary: none on a periodic cell.
    fn boundary_distance(&self, domain: &Domain, q: &Point2) -> f64 {
        match &self.period {
            None => domain.distance_to_boundary_approx(q),
            Some(_) => f64::INFINITY,
        }
    }
    pub(super) fn push(&mut self, i: usize, q: &Point2) {
        let (cx, cy) = self.cell(q);
        self.cells[cy * self.cols + cx].push(i);
    }

    /// The discs in the 3 x 3 cells around `q`: every disc that can touch a disc at `q`
    /// (on a periodic cell the cells wrap around the seams, each once).
    pub(super) fn near(&self, q: &Point2) -> impl Iterator<Item = usize> + '_ {
        let (cx, cy) = self.cell(q);
        // Up to three cells per axis, in increasing order without a period.
        let span = |c: usize, n: usize| -> ([usize; 3], usize) {
            match self.period {
                None => {
                    let (a, b) = (c.saturating_sub(1), (c + 1).min(n - 1));
                    ([a, a + 1, a + 2], b + 1 - a)
                }
                Some(_) if n <= 3 => ([0, 1, 2], n),
                Some(_) => ([(c + n - 1) % n, c, (c + 1) % n], 3),
            }
        };
        let (xs, nx) = span(cx, self.cols);
        let (ys, ny) = span(cy, self.rows);
        ys.into_iter().take(ny).flat_map(move |gy| {
            xs.into_iter()
                .take(nx)
                .flat_map(move |gx| self.cells[gy * self.cols + gx].iter().copied())
        })
    }

    /// The radius a disc at `q` could take, the discs as they are.
    pub(super) fn room(
        &self,
        particles: &[Particle],
        domain: &Domain,
        q: &Point2,
        margin: f64,
    ) -> f64 {
        let mut room = self.boundary_distance(domain, q) - margin;
        for j in self.near(q) {
            let p = &particles[j];
            let d = self.distance(p, q);
            room = room.min(d - p.r - margin);
        }
        room
    }

    /// Makes room for disc `i` to take radius `r` where it stands by shrinking the discs
    /// in its way, each by at most [`SQUEEZE`] of its radius and never out of its bin.
    /// Returns false, changing nothing, when that is not enough or the boundary is in the
    /// way. Shrinking never creates an overlap, and `i` then fits its room.
    pub(super) fn squeeze_for(
        &self,
        particles: &mut [Particle],
        domain: &Domain,
        psd: &Psd,
        i: usize,
        r: f64,
        margin: f64,
    ) -> bool {
        let q = particles[i].centre();
        if self.boundary_distance(domain, &q) - margin < r {
            return false;
        }
        let mut squeezed = Vec::new();
        for j in self.near(&q).filter(|&j| j != i) {
            let p = &particles[j];
            let d = self.distance(p, &q);
            let fits = d - r - margin;
            if fits >= p.r {
                continue;
            }
            if fits < (1.0 - SQUEEZE) * p.r || psd.bin_index(fits) != psd.bin_index(p.r) {
                return false;
            }
            squeezed.push((j, fits));
        }
        for (j, fits) in squeezed {
            particles[j].r = fits;
        }
        true
    }

    /// The radius disc `i` could take where it stands, the others as they are.
    pub(super) fn room_except(
        &self,
        particles: &[Particle],
        domain: &Domain,
        i: usize,
        margin: f64,
    ) -> f64 {
        let q = particles[i].centre();
        let mut room = self.boundary_distance(domain, &q) - margin;
        for j in self.near(&q).filter(|&j| j != i) {
            let p = &particles[j];
            let d = self.distance(p, &q);
            room = room.min(d - p.r - margin);
        }
        room
    }
}

/// Float margin kept below every clearance, relative to the domain's coordinate scale:
/// cell vertices are constructions whose absolute error grows with the coordinates, so a
/// small disc far from the origin needs more than a few of its own ulps.
pub(super) const SETTLE_MARGIN: f64 = 1e-11;

/// Makes the discs apart and inside in floats, with a margin, one disc at a time: each
/// takes the room the others (at their current radii) and the boundary leave, capped at
/// its target when `grow` is set and at its current radius otherwise. Processing the
/// smallest radius-to-target ratio first lets the discs that lag most grow first. Because
/// each disc only ever fits into its current room, no step creates an overlap. The exact
/// check afterwards confirms it.
pub(super) fn settle(particles: &mut [Particle], domain: &Domain, grow: bool) {
    let n = particles.len();
    if n == 0 {
        return;
    }
    let margin = settle_margin(domain);
    let reach = 2.0
        * particles
            .iter()
            .map(|p| p.target_r.max(p.r))
            .fold(0.0, f64::max);
    let grid = DiscGrid::new(domain, reach, particles);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| {
        let (pa, pb) = (&particles[a], &particles[b]);
        (pa.r / pa.target_r).total_cmp(&(pb.r / pb.target_r))
    });
    for i in order {
        let p = particles[i];
        let cap = if grow { p.target_r.max(p.r) } else { p.r };
        let room = grid.room_except(particles, domain, i, margin);
        particles[i].r = cap.min(room).max(0.0);
    }
}
