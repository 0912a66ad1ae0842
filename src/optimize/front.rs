//! Advancing-front packing (Feng, Han & Owen 2003), with radii from the PSD.
//!
//! The first front grows outwards from the domain's deepest point (its maximum inscribed
//! circle's centre, the origin); when it is done, random darts look for room it left
//! (a part beyond a narrow passage) and start a new front there, its own origin. The open disc nearest the origin is taken; a new disc
//! is placed *tangent to it and to one more object* — a neighbouring disc, a boundary
//! edge or a boundary vertex — choosing among all such positions the one nearest the
//! origin, as Feng, Han and Owen do, so the front stays compact and every new disc is
//! wedged into the packing. When no position fits, the disc is closed. Each placement
//! looks only at a fixed neighbourhood (cell lists), so the run is linear in the number
//! of discs.
//!
//! Radii: a pool of `pool` radii drawn from the PSD is tried largest first; the one
//! placed is replaced by a new draw. A radius that does not fit here waits for a spot
//! where it does, so the placed radii are the drawn multiset less at most `pool` left at
//! the end: the discs sit at exactly their drawn radii (per-particle RMSPE 0) and the
//! bin fractions follow the PSD.
//!
//! Tangency is constructed with a gap of `2^-30` of the coordinates' magnitude (about
//! 3e-6 for a 3000-unit shape) so that rounding does not make a tangent pair overlap;
//! acceptance is the exact test.
//!
//! History rows: one per `history_every` placements; `porosity` so far, `loss` the
//! fraction of discs still open, `particles`.
//!
//! In a periodic cell ([`Domain::periodic`]) there are no edges: neighbours are taken at
//! their image nearest to the disc the front grows from, candidates past a seam are
//! wrapped into the cell, distances to the origin are minimum-image, and acceptance tests
//! every image exactly (`DiscGrid::periodic`).
//!
//! The sampler starts from this packing (`Start::Front`); `baselines` runs it alone as
//! the `front` baseline.

use super::{BoundaryIndex, DiscGrid, HistoryRow, Particle, Psd};
use crate::polygon::Domain;
use crate::predicates::Point2;
use rand::{Rng, SeedableRng};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Knobs of the advancing-front baseline.
#[derive(Clone, Debug, serde::Serialize)]
pub struct FrontOptions {
    /// Radii drawn ahead and tried largest first. Default: 16 (a larger pool packs
    /// denser but leaves more radii unused at the end, which shows in the bin error).
    pub pool: usize,
    /// When the fronts are done, random darts look for room left (a part a front could
    /// not reach through a narrow passage) and start a new front there; this many
    /// misses in a row end the run. Default: 3000.
    pub reseed_failures: usize,
    /// Placements per history row. Default: 50.
    pub history_every: usize,
}

impl Default for FrontOptions {
    fn default() -> Self {
        FrontOptions {
            pool: 16,
            reseed_failures: 3000,
            history_every: 50,
        }
    }
}

/// Boundary edges (interior on their left: outer ring counterclockwise, holes
/// clockwise) bucketed by the cells their boxes cover.
struct EdgeGrid {
    edges: Vec<(Point2, Point2)>,
    x0: f64,
    y0: f64,
    side: f64,
    cols: usize,
    rows: usize,
    cells: Vec<Vec<u32>>,
}

impl EdgeGrid {
    fn new(domain: &Domain, side: f64) -> EdgeGrid {
        let (lo, hi) = domain.bbox();
        let cols = (((hi.x - lo.x) / side).ceil() as usize).clamp(1, 2048);
        let rows = (((hi.y - lo.y) / side).ceil() as usize).clamp(1, 2048);
        let side = side
            .max((hi.x - lo.x) / cols as f64)
            .max((hi.y - lo.y) / rows as f64);
        let mut g = EdgeGrid {
            // A periodic cell has seams, not walls.
            edges: if domain.period().is_some() {
                Vec::new()
            } else {
                domain.edges().map(|(_, _, a, b)| (a, b)).collect()
            },
            x0: lo.x,
            y0: lo.y,
            side,
            cols,
            rows,
            cells: vec![Vec::new(); cols * rows],
        };
        for k in 0..g.edges.len() {
            let (a, b) = g.edges[k];
            let (ax, ay) = g.cell(a.x.min(b.x), a.y.min(b.y));
            let (bx, by) = g.cell(a.x.max(b.x), a.y.max(b.y));
            for gy in ay..=by {
                for gx in ax..=bx {
                    g.cells[gy * g.cols + gx].push(k as u32);
                }
            }
        }
        g
    }

    fn cell(&self, x: f64, y: f64) -> (usize, usize) {
        let c = |v: f64, n: usize| {
            if v.is_nan() || v < 0.0 {
                0
            } else {
                (v as usize).min(n - 1)
            }
        };
        (
            c(((x - self.x0) / self.side).floor(), self.cols),
            c(((y - self.y0) / self.side).floor(), self.rows),
        )
    }

    /// Edges whose box comes within about `reach` of `c` (a candidate generator only:
    /// missing one loses a position, never validity).
    fn near(&self, c: &Point2, reach: f64, out: &mut Vec<usize>) {
        out.clear();
        let (ax, ay) = self.cell(c.x - reach, c.y - reach);
        let (bx, by) = self.cell(c.x + reach, c.y + reach);
        for gy in ay..=by {
            for gx in ax..=bx {
                out.extend(self.cells[gy * self.cols + gx].iter().map(|&k| k as usize));
            }
        }
        out.sort_unstable();
        out.dedup();
    }
}

/// The two points at distance `ra` from `a` and `rb` from `b` (float construction).
fn circle_circle(a: &Point2, ra: f64, b: &Point2, rb: f64, out: &mut Vec<Point2>) {
    circle_circle_at(a, ra, b, rb, (b.x - a.x).hypot(b.y - a.y), out);
}

/// [`circle_circle`] given the distance `d = hypot(b - a)`, computed once per neighbour
/// rather than once per radius tried.
fn circle_circle_at(a: &Point2, ra: f64, b: &Point2, rb: f64, d: f64, out: &mut Vec<Point2>) {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    if d == 0.0 || d > ra + rb || d < (ra - rb).abs() {
        return;
    }
    let along = (ra * ra - rb * rb + d * d) / (2.0 * d);
    let across = (ra * ra - along * along).max(0.0).sqrt();
    let (ux, uy) = (dx / d, dy / d);
    let m = Point2::new(a.x + along * ux, a.y + along * uy);
    out.push(Point2::new(m.x - across * uy, m.y + across * ux));
    out.push(Point2::new(m.x + across * uy, m.y - across * ux));
}

/// The points at distance `off` on the interior (left) side of the line `p0 p1` and at
/// distance `ra` from `a` (float construction).
fn line_circle(p0: &Point2, p1: &Point2, off: f64, a: &Point2, ra: f64, out: &mut Vec<Point2>) {
    let (dx, dy) = (p1.x - p0.x, p1.y - p0.y);
    let len = dx.hypot(dy);
    if len == 0.0 {
        return;
    }
    let (tx, ty) = (dx / len, dy / len);
    let (nx, ny) = (-ty, tx);
    // Signed distance of a from the offset line, then the foot and the half chord.
    let s = (a.x - p0.x) * nx + (a.y - p0.y) * ny - off;
    if s.abs() > ra {
        return;
    }
    let half = (ra * ra - s * s).sqrt();
    let foot = Point2::new(a.x - s * nx, a.y - s * ny);
    out.push(Point2::new(foot.x + half * tx, foot.y + half * ty));
    out.push(Point2::new(foot.x - half * tx, foot.y - half * ty));
}

/// The packing being built: discs, their grid, the radius pool, counters.
struct Builder<'a> {
    o: &'a FrontOptions,
    psd: &'a Psd,
    boundary: BoundaryIndex,
    edges: EdgeGrid,
    grid: DiscGrid,
    rng: rand_pcg::Pcg64,
    pool: Vec<f64>,
    discs: Vec<Particle>,
    history: Vec<HistoryRow>,
    area: f64,
    covered: f64,
    candidates_tried: usize,
    open_count: usize,
    gap: f64,
    r_max: f64,
}

impl Builder<'_> {
    fn add(&mut self, c: Point2, pool_index: usize) -> usize {
        let r = self.pool[pool_index];
        let p = Particle::new(c.x, c.y, r, r);
        let idx = self.discs.len();
        self.grid.insert(idx, &p);
        self.discs.push(p);
        self.covered += p.area();
        self.pool[pool_index] = self.psd.sample(&mut self.rng);
        self.open_count += 1;
        if self.discs.len() % self.o.history_every == 0 {
            self.history.push(HistoryRow {
                iteration: self.discs.len(),
                porosity: 1.0 - self.covered / self.area,
                loss: self.open_count as f64 / self.discs.len() as f64,
                particles: self.discs.len(),
                appended: 0,
            });
        }
        idx
    }

    /// The largest pool radius whose disc fits at `c` (exact test), if any.
    fn seed_at(&mut self, c: &Point2) -> Option<usize> {
        self.pool.sort_by(|a, b| b.total_cmp(a));
        self.candidates_tried += 1;
        (0..self.pool.len()).find(|&k| self.grid.fits(&self.discs, &self.boundary, c, self.pool[k]))
    }

    /// Grows one front from the disc `first` (module documentation) until every disc
    /// of it is closed.
    fn grow_from(&mut self, first: usize) {
        let origin = self.discs[first].centre();
        let period = self.grid.period();
        // The minimum-image distance in a periodic cell: the front grows as a disc on the
        // torus and closes on the far side.
        let dist = |p: &Point2| match &period {
            None => (p.x - origin.x).hypot(p.y - origin.y),
            Some(t) => {
                let d = t.delta(p, &origin);
                d.x.hypot(d.y)
            }
        };
        let key = |p: &Particle| dist(&p.centre()).to_bits();
        let mut open: BinaryHeap<Reverse<(u64, usize)>> = BinaryHeap::new();
        open.push(Reverse((key(&self.discs[first]), first)));
        let mut neighbours: Vec<usize> = Vec::new();
        let mut near_edges: Vec<usize> = Vec::new();
        let mut cands: Vec<Point2> = Vec::new();
        let mut keyed: Vec<(f64, Point2)> = Vec::new();
        let mut blockers: Vec<usize> = Vec::new();
        let mut near_dist: Vec<f64> = Vec::new();
        let mut near_centre: Vec<Point2> = Vec::new();
        let mut by_gap: Vec<(f64, usize)> = Vec::new();
        let mut last_blocker = first;
        let gap = self.gap;
        while let Some(Reverse((_, a_idx))) = open.pop() {
            let a = self.discs[a_idx];
            let ac = a.centre();
            self.pool.sort_by(|x, y| y.total_cmp(x));
            let pool_max = self.pool[0];
            neighbours.clear();
            self.grid
                .for_each_near(&ac, a.r + 2.0 * pool_max + self.r_max + gap, |j| {
                    if j != a_idx {
                        neighbours.push(j);
                    }
                });
            neighbours.sort_unstable();
            // Every disc that can overlap a candidate (tangent to `a`, radius at most
            // `pool_max`) is among `neighbours` or is `a`: checked nearest first, they
            // reject most candidates at their first disc. Only a rejection by the exact
            // test counts, so the outcome is `fits` itself, which decides the rest.
            // Each neighbour's image nearest to `a` (itself without a period).
            near_centre.clear();
            near_centre.extend(
                neighbours
                    .iter()
                    .map(|&j| self.grid.image_near(&self.discs[j].centre(), &ac)),
            );
            near_dist.clear();
            near_dist.extend(near_centre.iter().map(|b| (b.x - ac.x).hypot(b.y - ac.y)));
            by_gap.clear();
            by_gap.extend(
                neighbours
                    .iter()
                    .zip(&near_dist)
                    .map(|(&j, &d)| (d - self.discs[j].r, j)),
            );
            by_gap.sort_unstable_by(|p, q| p.0.total_cmp(&q.0));
            blockers.clear();
            blockers.push(a_idx);
            blockers.extend(by_gap.iter().map(|&(_, j)| j));
            self.edges
                .near(&ac, a.r + 2.0 * pool_max + gap, &mut near_edges);
            let mut placed = None;
            for k in 0..self.pool.len() {
                let r = self.pool[k];
                if k > 0 && r == self.pool[k - 1] {
                    continue;
                }
                cands.clear();
                let ra = a.r + r + gap;
                for ((&j, &d), bc) in neighbours.iter().zip(&near_dist).zip(&near_centre) {
                    let b = &self.discs[j];
                    circle_circle_at(&ac, ra, bc, b.r + r + gap, d, &mut cands);
                }
                for &e in &near_edges {
                    let (p0, p1) = self.edges.edges[e];
                    line_circle(&p0, &p1, r + gap, &ac, ra, &mut cands);
                    circle_circle(&ac, ra, &p0, r + gap, &mut cands);
                }
                if neighbours.is_empty() {
                    // A lone disc: a few positions around it start the front.
                    for s in 0..12 {
                        let t = f64::from(s) * std::f64::consts::TAU / 12.0;
                        cands.push(Point2::new(ac.x + ra * t.cos(), ac.y + ra * t.sin()));
                    }
                }
                // Candidates that overlap a disc fail `fits`: dropping them first leaves
                // the order of the rest, nearest the origin first (a stable sort on the
                // distance, computed once), and so the first of them that fits.
                keyed.clear();
                if let Some(t) = &period {
                    // Positions past a seam stand for their image in the cell.
                    cands.iter_mut().for_each(|c| *c = t.wrap(c));
                }
                for &c in &cands {
                    self.candidates_tried += 1;
                    let blocked = |j: usize| self.grid.overlaps(&c, r, &self.discs[j]);
                    if blocked(last_blocker) {
                        continue;
                    }
                    if let Some(&j) = blockers.iter().find(|&&j| blocked(j)) {
                        last_blocker = j;
                        continue;
                    }
                    keyed.push((dist(&c), c));
                }
                keyed.sort_by(|p, q| p.0.total_cmp(&q.0));
                placed = keyed
                    .iter()
                    .find(|(_, c)| self.grid.fits(&self.discs, &self.boundary, c, r))
                    .map(|&(_, c)| (k, c));
                if placed.is_some() {
                    break;
                }
            }
            let Some((k, c)) = placed else {
                self.open_count -= 1;
                continue;
            };
            let idx = self.add(c, k);
            // The new disc joins the front; the current one stays open for another try.
            open.push(Reverse((key(&self.discs[idx]), idx)));
            open.push(Reverse((key(&a), a_idx)));
        }
    }
}

/// Why the advancing front could not run.
#[derive(Debug, thiserror::Error)]
pub enum FrontError {
    #[error("invalid option: {0}")]
    Option(String),
    #[error("the domain is too small for the distribution: not one particle fits")]
    NothingFits,
}

/// The packing the fronts built.
#[derive(Clone, Debug)]
pub struct FrontRun {
    /// The discs, at their drawn radii, in the order they were placed.
    pub discs: Vec<Particle>,
    /// Candidate positions tested.
    pub candidates_tried: usize,
    pub history: Vec<HistoryRow>,
}

/// Runs the advancing front (module documentation).
///
/// # Errors
/// A zero option, or a domain where not one disc fits.
pub fn run(
    domain: &Domain,
    psd: &Psd,
    o: &FrontOptions,
    seed: u64,
) -> Result<FrontRun, FrontError> {
    if o.pool == 0 || o.history_every == 0 || o.reseed_failures == 0 {
        return Err(FrontError::Option(
            "front: pool, reseed_failures and history_every must be > 0".into(),
        ));
    }
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let (lo, hi) = domain.bbox();
    let r_max = psd.max_radius();
    let scale = lo.x.abs().max(lo.y.abs()).max(hi.x.abs()).max(hi.y.abs());
    let pool: Vec<f64> = (0..o.pool).map(|_| psd.sample(&mut rng)).collect();
    let mut b = Builder {
        o,
        psd,
        boundary: BoundaryIndex::new(domain),
        edges: EdgeGrid::new(domain, 2.0 * r_max),
        grid: match domain.period() {
            None => DiscGrid::new(lo, hi, 2.0 * r_max),
            Some(p) => DiscGrid::periodic(p, 2.0 * r_max),
        },
        rng,
        pool,
        discs: Vec::new(),
        history: Vec::new(),
        area: domain.area(),
        covered: 0.0,
        candidates_tried: 0,
        open_count: 0,
        gap: scale * (2f64).powi(-30),
        r_max,
    };
    // The first front starts at the domain's deepest point.
    let origin = crate::skeleton::polygon_mic(domain.outer(), domain.holes())
        .map(|c| c.center_approx)
        .map_err(|_| FrontError::NothingFits)?;
    let mut start = b.seed_at(&origin).map(|k| (origin, k));
    // Then, while random darts still find room (parts the fronts could not reach through
    // a narrow passage), a new front from there.
    loop {
        if let Some((c, k)) = start {
            let first = b.add(c, k);
            b.grow_from(first);
        }
        start = None;
        for _ in 0..o.reseed_failures {
            let c = Point2::new(b.rng.gen_range(lo.x..=hi.x), b.rng.gen_range(lo.y..=hi.y));
            if let Some(k) = b.seed_at(&c) {
                start = Some((c, k));
                break;
            }
        }
        if start.is_none() {
            break;
        }
    }
    Ok(FrontRun {
        discs: b.discs,
        candidates_tried: b.candidates_tried,
        history: b.history,
    })
}
