//! Compression to jamming: every disc at `s * t_i` (its target times a common scale),
//! the overlaps between discs and with the boundary relaxed by FIRE (a damped inertial
//! minimizer of the soft overlap energy), and `s` raised while the relaxation still
//! removes every overlap. The last scale that relaxed is kept.
//!
//! Everything here is a float construction that only moves discs; the sampler's settle
//! pass and the exact check decide what is written.
//!
//! On a periodic cell ([`Domain::periodic`]) there are no boundary edges, the cell list
//! wraps around the seams, every pair distance is the minimum image, and the discs come
//! back wrapped into the cell.

use super::packing::Particle;
use crate::polygon::{Containment, Domain, Period};
use crate::predicates::Point2;

/// Knobs of the compression, with the sampler's defaults.
#[derive(Clone, Debug, serde::Serialize)]
pub struct JamOptions {
    /// Relative growth of the scale after a relaxed level. Default: 0.02.
    pub growth: f64,
    /// Stop once a failed level has halved the growth below this. Default: 0.002.
    pub min_growth: f64,
    /// Largest scale tried (1 = every disc at its target). Default: 1.
    pub max_scale: f64,
    /// A level has relaxed when no overlap exceeds this fraction of the smaller radius.
    /// Default: 0.002.
    pub tolerance: f64,
    /// FIRE steps allowed per level. Default: 800.
    pub level_steps: usize,
    /// FIRE steps allowed in all. Default: 60 000.
    pub total_steps: usize,
    /// A relaxation that has not cut its largest overlap by 1 % in this many steps is
    /// jammed. Default: 100. Short windows give up sooner: cheaper levels that suit
    /// packings already near jamming (the sampler, which starts from one, uses 25).
    pub stall_window: usize,
    /// A level of [`compress`] relaxes only the growing discs and those within two
    /// contacts of them when fewer than one disc in this many still grows; 0: every level
    /// relaxes every disc. Default: 4. Local levels are much cheaper on large packings
    /// and cost some density there (see `SampleOptions::local_below`).
    pub local_below: usize,
}

impl Default for JamOptions {
    fn default() -> Self {
        JamOptions {
            growth: 0.02,
            min_growth: 0.002,
            max_scale: 1.0,
            tolerance: 0.002,
            level_steps: 800,
            total_steps: 60_000,
            stall_window: 100,
            local_below: 4,
        }
    }
}

/// What a compression reached.
#[derive(Clone, Copy, Debug, Default)]
pub struct JamReport {
    /// The last scale whose level relaxed (0 when none did).
    pub scale: f64,
    /// FIRE steps taken.
    pub steps: usize,
    /// Levels tried.
    pub levels: usize,
    /// Of those, levels that relaxed only around the growing discs.
    pub local_levels: usize,
}

/// Boundary edges with inward normals, their vertices' pseudo-normals (the sum of the
/// two edges' normals, which tells inside from outside at a vertex), and a grid of the
/// edges by cell.
struct Boundary {
    edges: Vec<Edge>,
    grid: Grid,
    cell_edges: Vec<Vec<u32>>,
    /// For cells no edge crosses: whether the cell lies inside the domain.
    cell_inside: Vec<bool>,
    /// A periodic cell: no edges, minimum-image distances.
    period: Option<Period>,
}

#[derive(Clone, Copy)]
struct Edge {
    a: Point2,
    b: Point2,
    normal: Point2,
    /// Pseudo-normal at `a` (shared with the previous edge of the ring).
    normal_a: Point2,
    /// Pseudo-normal at `b`.
    normal_b: Point2,
}

#[derive(Clone, Copy)]
struct Grid {
    lo: Point2,
    h: f64,
    /// The rows' side: `h`, except on a periodic cell.
    hy: f64,
    cols: usize,
    rows: usize,
    /// A periodic cell: columns and rows divide its sides and wrap around.
    wrap: Option<Period>,
}

impl Grid {
    fn new(lo: Point2, hi: Point2, h: f64) -> Grid {
        let cols = (((hi.x - lo.x) / h).ceil() as usize).clamp(1, 4096);
        let rows = (((hi.y - lo.y) / h).ceil() as usize).clamp(1, 4096);
        let h = h
            .max((hi.x - lo.x) / cols as f64)
            .max((hi.y - lo.y) / rows as f64);
        Grid {
            lo,
            h,
            hy: h,
            cols,
            rows,
            wrap: None,
        }
    }
    /// Cells of at least `h` over the periodic cell, `floor(W / h)` columns of width
    /// `W / cols` (rows likewise), so the last meets the first at the seam.
    fn periodic(period: Period, h: f64) -> Grid {
        let cols = ((period.width / h).floor() as usize).clamp(1, 4096);
        let rows = ((period.height / h).floor() as usize).clamp(1, 4096);
        Grid {
            lo: Point2::new(0.0, 0.0),
            h: period.width / cols as f64,
            hy: period.height / rows as f64,
            cols,
            rows,
            wrap: Some(period),
        }
    }
    /// A grid for the cell list of `boundary`'s domain over `lo..hi` (the periodic cell
    /// itself when there is one).
    fn for_domain(boundary: &Boundary, lo: Point2, hi: Point2, h: f64) -> Grid {
        match boundary.period {
            None => Grid::new(lo, hi, h),
            Some(p) => Grid::periodic(p, h),
        }
    }
    fn cell(&self, x: f64, y: f64) -> (usize, usize) {
        let (x, y) = match &self.wrap {
            None => (x, y),
            // Discs drift past the seams while they relax: their image in the cell.
            Some(p) => (x.rem_euclid(p.width), y.rem_euclid(p.height)),
        };
        let cx = ((x - self.lo.x) / self.h).max(0.0) as usize;
        let cy = ((y - self.lo.y) / self.hy).max(0.0) as usize;
        (cx.min(self.cols - 1), cy.min(self.rows - 1))
    }
    fn index(&self, x: f64, y: f64) -> usize {
        let (cx, cy) = self.cell(x, y);
        cy * self.cols + cx
    }
}

/// `q - p`, the minimum image on a periodic cell (positions may have drifted past the
/// seams).
#[inline]
fn delta(period: &Option<Period>, p: Point2, q: Point2) -> (f64, f64) {
    let (dx, dy) = (q.x - p.x, q.y - p.y);
    match period {
        None => (dx, dy),
        Some(c) => (
            dx - c.width * (dx / c.width).round(),
            dy - c.height * (dy / c.height).round(),
        ),
    }
}

/// The three cells `c - 1, c, c + 1` of `n` around a periodic axis, each once.
fn wrapped(c: usize, n: usize) -> ([usize; 3], usize) {
    if n <= 3 {
        ([0, 1, 2], n)
    } else {
        ([(c + n - 1) % n, c, (c + 1) % n], 3)
    }
}

fn unit(x: f64, y: f64) -> Point2 {
    let l = x.hypot(y);
    Point2::new(x / l, y / l)
}

impl Boundary {
    fn new(domain: &Domain, h: f64) -> Boundary {
        let period = domain.period();
        let mut edges = Vec::new();
        // A periodic cell's sides are seams, not walls.
        for ring in domain.rings().filter(|_| period.is_none()) {
            let m = ring.len();
            let normal = |k: usize| {
                let (a, b) = (ring[k], ring[(k + 1) % m]);
                // Rings are normalised so the interior lies to the left of every edge.
                unit(-(b.y - a.y), b.x - a.x)
            };
            for k in 0..m {
                let (n_prev, n, n_next) = (normal((k + m - 1) % m), normal(k), normal((k + 1) % m));
                edges.push(Edge {
                    a: ring[k],
                    b: ring[(k + 1) % m],
                    normal: n,
                    normal_a: unit(n_prev.x + n.x, n_prev.y + n.y),
                    normal_b: unit(n.x + n_next.x, n.y + n_next.y),
                });
            }
        }
        let (lo, hi) = domain.bbox();
        let grid = match period {
            None => Grid::new(lo, hi, h),
            Some(p) => Grid::periodic(p, h),
        };
        let mut cell_edges = vec![Vec::new(); grid.cols * grid.rows];
        for (k, e) in edges.iter().enumerate() {
            let (x0, y0) = grid.cell(e.a.x.min(e.b.x), e.a.y.min(e.b.y));
            let (x1, y1) = grid.cell(e.a.x.max(e.b.x), e.a.y.max(e.b.y));
            for gy in y0..=y1 {
                for gx in x0..=x1 {
                    cell_edges[gy * grid.cols + gx].push(k as u32);
                }
            }
        }
        let cell_inside = (0..grid.cols * grid.rows)
            .map(|c| {
                let (gx, gy) = (c % grid.cols, c / grid.cols);
                let centre = Point2::new(
                    grid.lo.x + (gx as f64 + 0.5) * grid.h,
                    grid.lo.y + (gy as f64 + 0.5) * grid.h,
                );
                cell_edges[c].is_empty()
                    && (period.is_some() || domain.contains(&centre) == Containment::Inside)
            })
            .collect();
        Boundary {
            edges,
            grid,
            cell_edges,
            cell_inside,
            period,
        }
    }

    fn nearest_edge(&self, c: Point2) -> u32 {
        (0..self.edges.len())
            .min_by(|&a, &b| {
                self.edges[a]
                    .nearest(c)
                    .0
                    .total_cmp(&self.edges[b].nearest(c).0)
            })
            .unwrap_or(0) as u32
    }
}

impl Edge {
    /// Squared distance from `c` to the edge, the nearest point, and the normal that
    /// tells the inner side there (the vertex pseudo-normal at an end).
    fn nearest(&self, c: Point2) -> (f64, Point2, Point2) {
        let (ex, ey) = (self.b.x - self.a.x, self.b.y - self.a.y);
        let t = ((c.x - self.a.x) * ex + (c.y - self.a.y) * ey) / (ex * ex + ey * ey);
        let (q, n) = if t <= 0.0 {
            (self.a, self.normal_a)
        } else if t >= 1.0 {
            (self.b, self.normal_b)
        } else {
            (
                Point2::new(self.a.x + t * ex, self.a.y + t * ey),
                self.normal,
            )
        };
        ((c.x - q.x).powi(2) + (c.y - q.y).powi(2), q, n)
    }
}

/// Discs bucketed by grid cell (a counting sort, rebuilt every step).
struct CellList {
    grid: Grid,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl CellList {
    fn new(grid: Grid, n: usize) -> CellList {
        CellList {
            grid,
            start: vec![0; grid.cols * grid.rows + 1],
            items: vec![0; n],
        }
    }
    /// The discs in the 3 x 3 cells around `p`, row by row (wrapped around the seams of
    /// a periodic cell, each cell once).
    fn near(&self, p: Point2) -> impl Iterator<Item = u32> + '_ {
        let g = self.grid;
        let (cx, cy) = g.cell(p.x, p.y);
        let mut ranges = [(0usize, 0usize); 9];
        let mut k = 0;
        if g.wrap.is_none() {
            for gy in cy.saturating_sub(1)..=(cy + 1).min(g.rows - 1) {
                let row = gy * g.cols;
                let (c0, c1) = (row + cx.saturating_sub(1), row + (cx + 1).min(g.cols - 1));
                ranges[k] = (self.start[c0] as usize, self.start[c1 + 1] as usize);
                k += 1;
            }
        } else {
            let ((ys, ny), (xs, nx)) = (wrapped(cy, g.rows), wrapped(cx, g.cols));
            for &gy in &ys[..ny] {
                for &gx in &xs[..nx] {
                    let c = gy * g.cols + gx;
                    ranges[k] = (self.start[c] as usize, self.start[c + 1] as usize);
                    k += 1;
                }
            }
        }
        ranges
            .into_iter()
            .take(k)
            .flat_map(move |(a, b)| self.items[a..b].iter().copied())
    }

    fn rebuild(&mut self, xs: &[Point2]) {
        self.start.iter_mut().for_each(|s| *s = 0);
        for p in xs {
            self.start[self.grid.index(p.x, p.y) + 1] += 1;
        }
        for k in 1..self.start.len() {
            self.start[k] += self.start[k - 1];
        }
        let mut fill = self.start.clone();
        for (i, p) in xs.iter().enumerate() {
            let c = self.grid.index(p.x, p.y);
            self.items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
    }
}

/// The discs a relaxation moves; the others stay put and act as obstacles.
struct Mobile {
    is: Vec<bool>,
    /// The same set as sorted indices.
    list: Vec<u32>,
}

impl Mobile {
    fn all(n: usize) -> Mobile {
        Mobile::first(n, n)
    }

    /// The first `moving` of `n` discs.
    fn first(moving: usize, n: usize) -> Mobile {
        let mut is = vec![true; moving];
        is.resize(n, false);
        Mobile {
            is,
            list: (0..moving as u32).collect(),
        }
    }

    /// The discs in `seeds` and those within `hops` near-contacts (centres closer than
    /// the radii plus `skin`) of them, among the first `moving`.
    fn around(
        seeds: &[u32],
        hops: usize,
        pos: &[Point2],
        r: &[f64],
        cells: &mut CellList,
        skin: f64,
        moving: usize,
    ) -> Mobile {
        let n = pos.len();
        let mut is = vec![false; n];
        let mut frontier: Vec<u32> = seeds.to_vec();
        for &i in seeds {
            is[i as usize] = true;
        }
        cells.rebuild(pos);
        for _ in 0..hops {
            let mut next = Vec::new();
            for &i in &frontier {
                let (p, ri) = (pos[i as usize], r[i as usize]);
                for j in cells.near(p) {
                    if is[j as usize] || j as usize >= moving {
                        continue;
                    }
                    let (dx, dy) = delta(&cells.grid.wrap, p, pos[j as usize]);
                    let reach = ri + r[j as usize] + skin;
                    if dx.powi(2) + dy.powi(2) < reach * reach {
                        is[j as usize] = true;
                        next.push(j);
                    }
                }
            }
            frontier = next;
        }
        let list = (0..n as u32).filter(|&i| is[i as usize]).collect();
        Mobile { is, list }
    }
}

/// Verlet lists: the disc pairs and disc-edge pairs closer than the contact distance plus
/// a skin. They stay valid across levels while every disc's move plus its radius growth
/// since the build stays under half the skin, so two discs cannot close the skin between
/// them.
struct Neighbours {
    /// Pairs with at least one mobile disc.
    pairs: Vec<(u32, u32)>,
    /// Every disc in a pair or mobile: those whose forces are computed.
    touched: Vec<u32>,
    /// `(disc, edge)` for edges within reach of the disc.
    edges: Vec<(u32, u32)>,
    anchor: Vec<Point2>,
    anchor_r: Vec<f64>,
    skin: f64,
    /// The periodic cell, if any: pair distances are minimum images.
    period: Option<Period>,
}

impl Neighbours {
    fn build(
        pos: &[Point2],
        r: &[f64],
        boundary: &Boundary,
        cells: &mut CellList,
        skin: f64,
        mobile: &Mobile,
    ) -> Neighbours {
        cells.rebuild(pos);
        let mut pairs = Vec::new();
        let mut edges = Vec::new();
        for &i in &mobile.list {
            let i = i as usize;
            let (p, ri) = (pos[i], r[i]);
            for j in cells.near(p) {
                // A pair of mobile discs is listed once, from its lower index.
                if j as usize == i || (mobile.is[j as usize] && (j as usize) < i) {
                    continue;
                }
                let (dx, dy) = delta(&boundary.period, p, pos[j as usize]);
                let reach = ri + r[j as usize] + skin;
                if dx.powi(2) + dy.powi(2) < reach * reach {
                    pairs.push((i as u32, j));
                }
            }
            let before = edges.len();
            let mut nearest = (f64::MAX, p, p, 0u32);
            let (bx, by) = boundary.grid.cell(p.x, p.y);
            let bg = boundary.grid;
            for gy in by.saturating_sub(1)..=(by + 1).min(bg.rows - 1) {
                for gx in bx.saturating_sub(1)..=(bx + 1).min(bg.cols - 1) {
                    for &k in &boundary.cell_edges[gy * bg.cols + gx] {
                        let near = boundary.edges[k as usize].nearest(p);
                        if near.0 < (ri + skin).powi(2) {
                            edges.push((i as u32, k));
                        }
                        if near.0 < nearest.0 {
                            nearest = (near.0, near.1, near.2, k);
                        }
                    }
                }
            }
            // An edge can sit in several cells.
            edges[before..].sort_unstable();
            let mut w = before;
            for k in before..edges.len() {
                if k == before || edges[k] != edges[k - 1] {
                    edges[w] = edges[k];
                    w += 1;
                }
            }
            edges.truncate(w);
            if edges.len() == before {
                // No edge within reach: inside, or (only after a wild move) outside, when
                // the nearest edge must pull it back.
                let (d2, q, n, k) = nearest;
                let outside = if d2 < f64::MAX {
                    (p.x - q.x) * n.x + (p.y - q.y) * n.y < 0.0
                } else {
                    !boundary.cell_inside[boundary.grid.index(p.x, p.y)]
                };
                if outside {
                    let k = if d2 < f64::MAX {
                        k
                    } else {
                        boundary.nearest_edge(p)
                    };
                    edges.push((i as u32, k));
                }
            }
        }
        let touched = if mobile.list.len() == pos.len() {
            mobile.list.clone()
        } else {
            let mut t: Vec<u32> = mobile.list.clone();
            t.extend(pairs.iter().map(|&(_, j)| j));
            t.sort_unstable();
            t.dedup();
            t
        };
        Neighbours {
            pairs,
            touched,
            edges,
            anchor: pos.to_vec(),
            anchor_r: r.to_vec(),
            skin,
            period: boundary.period,
        }
    }

    /// Each disc's squared allowance of movement at radii `r` before the lists go stale
    /// (negative once its growth alone has used up half the skin).
    fn allowances(&self, r: &[f64], out: &mut [f64]) {
        let half = 0.5 * self.skin;
        for ((o, &ri), &r0) in out.iter_mut().zip(r).zip(&self.anchor_r) {
            let room = half - (ri - r0).max(0.0);
            *o = if room < 0.0 { -1.0 } else { room * room };
        }
    }

    fn moved(&self, i: usize, p: Point2) -> f64 {
        let a = self.anchor[i];
        (p.x - a.x).powi(2) + (p.y - a.y).powi(2)
    }
}

/// Forces of the energy `sum overlap^2` (pairs and boundary) at radii `r`, and, when
/// `excess` is given, each disc's largest overlap relative to the smaller radius; returns
/// the largest of all.
fn forces(
    pos: &[Point2],
    r: &[f64],
    boundary: &Boundary,
    lists: &Neighbours,
    f: &mut [Point2],
    mut excess: Option<&mut [f64]>,
) -> f64 {
    for &i in &lists.touched {
        f[i as usize] = Point2::new(0.0, 0.0);
    }
    if let Some(e) = excess.as_deref_mut() {
        e.iter_mut().for_each(|e| *e = 0.0);
    }
    let mut worst: f64 = 0.0;
    for &(i, j) in &lists.pairs {
        let (i, j) = (i as usize, j as usize);
        let (dx, dy) = delta(&lists.period, pos[i], pos[j]);
        let sum = r[i] + r[j];
        let d2 = dx * dx + dy * dy;
        if d2 >= sum * sum {
            continue;
        }
        let d = d2.sqrt();
        let overlap = sum - d;
        let rel = overlap / r[i].min(r[j]);
        if rel > worst {
            worst = rel;
        }
        if let Some(e) = excess.as_deref_mut() {
            e[i] = e[i].max(rel);
            e[j] = e[j].max(rel);
        }
        // Coincident centres: any direction separates them.
        let (ux, uy) = if d > 0.0 {
            (dx / d, dy / d)
        } else {
            (1.0, 0.0)
        };
        let k = 2.0 * overlap;
        f[i].x -= k * ux;
        f[i].y -= k * uy;
        f[j].x += k * ux;
        f[j].y += k * uy;
    }
    // Each disc's edges are consecutive in the list: the nearest of them decides.
    let mut k = 0;
    while k < lists.edges.len() {
        let i = lists.edges[k].0;
        let c = pos[i as usize];
        let mut best = (f64::MAX, c, Point2::new(0.0, 0.0));
        while k < lists.edges.len() && lists.edges[k].0 == i {
            let near = boundary.edges[lists.edges[k].1 as usize].nearest(c);
            if near.0 < best.0 {
                best = near;
            }
            k += 1;
        }
        let i = i as usize;
        let (d2, q, n) = best;
        let d = d2.sqrt();
        let inside = (c.x - q.x) * n.x + (c.y - q.y) * n.y >= 0.0;
        let sd = if inside { d } else { -d };
        let overlap = r[i] - sd;
        if overlap > 0.0 {
            let grad = if d > 0.0 {
                let s = if inside { 1.0 } else { -1.0 };
                Point2::new(s * (c.x - q.x) / d, s * (c.y - q.y) / d)
            } else {
                n
            };
            let rel = overlap / r[i];
            if rel > worst {
                worst = rel;
            }
            if let Some(e) = excess.as_deref_mut() {
                e[i] = e[i].max(rel);
            }
            f[i].x += 2.0 * overlap * grad.x;
            f[i].y += 2.0 * overlap * grad.y;
        }
    }
    worst
}

/// The Verlet skin at radii `r`: 0.3 of the mean radius.
fn skin(r: &[f64]) -> f64 {
    0.3 * (r.iter().sum::<f64>() / r.len() as f64)
}

/// FIRE minimization of the overlap energy at radii `r`. Returns whether every overlap
/// fell below `tolerance` and the steps taken; when it did not, `excess` holds each
/// disc's overlaps. `lists` carries the Verlet lists from one call to the next.
#[allow(clippy::too_many_arguments)]
fn relax(
    pos: &mut [Point2],
    r: &[f64],
    boundary: &Boundary,
    cells: &mut CellList,
    lists: &mut Option<Neighbours>,
    mobile: &Mobile,
    tolerance: f64,
    (max_steps, stall_window): (usize, usize),
    excess: &mut [f64],
) -> (bool, usize) {
    const DT_START: f64 = 0.05;
    const DT_MAX: f64 = 0.4;
    const ALPHA_START: f64 = 0.1;
    let n = pos.len();
    let mut v = vec![Point2::new(0.0, 0.0); n];
    let mut f = vec![Point2::new(0.0, 0.0); n];
    let (mut dt, mut alpha, mut since_reset) = (DT_START, ALPHA_START, 0usize);
    let scale = r.iter().sum::<f64>() / n as f64;
    let skin = skin(r);
    let mut last_worst = f64::MAX;
    let jammed = |pos: &[Point2], lists: &Neighbours, f: &mut [Point2], excess: &mut [f64]| {
        forces(pos, r, boundary, lists, f, Some(excess));
        mark_pressing(pos, r, lists, tolerance, excess);
    };
    // Squared moves each disc may make before the lists must be rebuilt.
    let mut allowance = vec![0.0; n];
    let mut stale = match lists {
        Some(l) => {
            l.allowances(r, &mut allowance);
            mobile
                .list
                .iter()
                .any(|&i| l.moved(i as usize, pos[i as usize]) > allowance[i as usize])
        }
        None => true,
    };
    for step in 0..max_steps {
        if stale {
            let l = lists.insert(Neighbours::build(pos, r, boundary, cells, skin, mobile));
            l.allowances(r, &mut allowance);
            stale = false;
        }
        let lists = lists.as_ref().expect("built above");
        let worst = forces(pos, r, boundary, lists, &mut f, None);
        if worst < tolerance {
            return (true, step);
        }
        // No progress for a while: jammed at these radii.
        if step % stall_window == 0 {
            if worst > 0.99 * last_worst {
                jammed(pos, lists, &mut f, excess);
                return (false, step);
            }
            last_worst = worst;
        }
        let (mut power, mut vv, mut ff) = (0.0, 0.0, 0.0);
        for &i in &mobile.list {
            let i = i as usize;
            power += f[i].x * v[i].x + f[i].y * v[i].y;
            vv += v[i].x * v[i].x + v[i].y * v[i].y;
            ff += f[i].x * f[i].x + f[i].y * f[i].y;
        }
        // At a local minimum with overlaps left the discs are jammed at these radii.
        if ff.sqrt() < 1e-9 * scale * (mobile.list.len() as f64).sqrt() {
            jammed(pos, lists, &mut f, excess);
            return (false, step);
        }
        if power > 0.0 {
            let mix = alpha * (vv / ff).sqrt();
            for &i in &mobile.list {
                let i = i as usize;
                v[i].x = (1.0 - alpha) * v[i].x + mix * f[i].x;
                v[i].y = (1.0 - alpha) * v[i].y + mix * f[i].y;
            }
            since_reset += 1;
            if since_reset > 5 {
                dt = (dt * 1.1).min(DT_MAX);
                alpha *= 0.99;
            }
        } else {
            v.iter_mut().for_each(|x| *x = Point2::new(0.0, 0.0));
            dt *= 0.5;
            alpha = ALPHA_START;
            since_reset = 0;
        }
        for &i in &mobile.list {
            let i = i as usize;
            v[i].x += dt * f[i].x;
            v[i].y += dt * f[i].y;
            pos[i].x += dt * v[i].x;
            pos[i].y += dt * v[i].y;
            stale |= lists.moved(i, pos[i]) > allowance[i];
        }
    }
    if stale {
        *lists = Some(Neighbours::build(pos, r, boundary, cells, skin, mobile));
    }
    jammed(pos, lists.as_ref().expect("built above"), &mut f, excess);
    (false, max_steps)
}

/// Contacts away from a growing disc that a local level still moves.
const MOBILE_HOPS: usize = 2;

/// Marks (with `excess = tolerance`) the discs touching a disc whose overlap is above the
/// tolerance: a disc squeezed against the boundary by its neighbours can be the only one
/// over the tolerance while the neighbours are the ones that must stop growing.
fn mark_pressing(
    pos: &[Point2],
    r: &[f64],
    lists: &Neighbours,
    tolerance: f64,
    excess: &mut [f64],
) {
    let over: Vec<bool> = excess.iter().map(|&e| e >= tolerance).collect();
    for &(i, j) in &lists.pairs {
        let (i, j) = (i as usize, j as usize);
        if over[i] == over[j] {
            continue;
        }
        let d2 = match &lists.period {
            None => (pos[i].x - pos[j].x).powi(2) + (pos[i].y - pos[j].y).powi(2),
            Some(_) => {
                let (dx, dy) = delta(&lists.period, pos[i], pos[j]);
                dx.powi(2) + dy.powi(2)
            }
        };
        if d2 < (r[i] + r[j]).powi(2) {
            let k = if over[i] { j } else { i };
            excess[k] = excess[k].max(tolerance);
        }
    }
}

/// Compresses `particles` with one common scale (radii `scale * target`) until they jam,
/// starting from `start`. Positions and radii of the last relaxed level are left in
/// `particles`.
pub fn compress_common(
    particles: &mut [Particle],
    domain: &Domain,
    start: f64,
    options: &JamOptions,
) -> JamReport {
    let n = particles.len();
    let mut report = JamReport {
        scale: 0.0,
        steps: 0,
        levels: 0,
        local_levels: 0,
    };
    if n == 0 {
        return report;
    }
    let t_max = particles.iter().map(|p| p.target_r).fold(0.0, f64::max);
    let reach = 2.0 * options.max_scale.max(1.0) * t_max;
    let boundary = Boundary::new(domain, reach);
    let (lo, hi) = domain.bbox();
    // Cells wider than any contact distance plus the skin (at most 0.3 of the largest
    // radius), so the pairs of a list are in neighbouring cells.
    let mut cells = CellList::new(Grid::for_domain(&boundary, lo, hi, 1.2 * reach), n);
    let mut pos: Vec<Point2> = particles.iter().map(|p| Point2::new(p.x, p.y)).collect();
    let mut best = pos.clone();
    let mut excess = vec![0.0; n];
    let mut lists = None;
    let everyone = Mobile::all(n);
    let mut scale = start.clamp(0.1, options.max_scale);
    let mut growth = options.growth;
    let mut r = vec![0.0; n];
    while report.steps < options.total_steps {
        report.levels += 1;
        for (ri, p) in r.iter_mut().zip(particles.iter()) {
            *ri = scale * p.target_r;
        }
        let budget = options.level_steps.min(options.total_steps - report.steps);
        let (relaxed, steps) = relax(
            &mut pos,
            &r,
            &boundary,
            &mut cells,
            &mut lists,
            &everyone,
            options.tolerance,
            (budget, options.stall_window.max(1)),
            &mut excess,
        );
        report.steps += steps;
        if relaxed {
            best.copy_from_slice(&pos);
            report.scale = scale;
            if scale >= options.max_scale {
                break;
            }
        } else {
            pos.copy_from_slice(&best);
            if report.scale == 0.0 {
                // Not even the start relaxed: shrink until a level does.
                if scale < 0.2 {
                    break;
                }
                scale *= 0.9;
                continue;
            }
            growth *= 0.5;
            if growth < options.min_growth {
                break;
            }
            scale = report.scale;
        }
        scale = (scale * (1.0 + growth)).min(options.max_scale);
    }
    for (p, q) in particles.iter_mut().zip(&best) {
        p.x = q.x;
        p.y = q.y;
        p.r = report.scale * p.target_r;
    }
    wrap_into_cell(particles, &boundary);
    report
}

/// On a periodic cell, each disc's centre back in the cell (a float construction).
fn wrap_into_cell(particles: &mut [Particle], boundary: &Boundary) {
    if let Some(c) = &boundary.period {
        for p in particles {
            let q = c.wrap(&Point2::new(p.x, p.y));
            (p.x, p.y) = (q.x, q.y);
        }
    }
}

/// Grows every disc towards `max_scale` times its target from its current radius (which
/// must leave the discs apart and inside), each at its own pace: all discs that are not
/// blocked grow by a common factor, FIRE relaxes the overlaps, and when a level does not
/// relax the discs still overlapping are blocked and the level retried without them.
/// When every disc is blocked or at its cap the factor halves and all are free again.
/// Disc `i` grows to at most `caps[i]` (a radius). Positions and radii of the last
/// relaxed level are left in `particles`.
pub fn compress(
    particles: &mut [Particle],
    domain: &Domain,
    caps: &[f64],
    options: &JamOptions,
) -> JamReport {
    if particles.is_empty() {
        return JamReport::default();
    }
    let boundary = Boundary::new(domain, 2.0 * reach_radius(particles, caps));
    let (lo, hi) = domain.bbox();
    let n = particles.len();
    compress_part(particles, n, &boundary, (lo, hi), caps, options)
}

/// The largest radius a disc has, aims at or may grow to.
fn reach_radius(particles: &[Particle], caps: &[f64]) -> f64 {
    particles
        .iter()
        .zip(caps)
        .map(|(p, &c)| p.target_r.max(p.r).max(c))
        .fold(0.0, f64::max)
}

/// Packings with fewer discs than this are compressed whole by [`compress_tiled`].
pub const TILED_FROM: usize = 6000;

/// Discs a tile of [`compress_tiled`] holds on average: about 32 tiles, so that each
/// colour has work for several cores, but from 400 to 1500 discs a tile (smaller tiles
/// cost as much CPU time per disc, measured on the bunny at 11 000 discs).
fn discs_per_tile(n: usize) -> usize {
    (n / 32).clamp(400, 1500)
}

/// [`compress`] on large packings, tile by tile on every core: the bounding box is cut
/// into square tiles of about [`discs_per_tile`] discs, coloured like a 2 x 2
/// checkerboard. The tiles of one colour are compressed at once, each with the discs
/// within reach of it held fixed (tiles of one colour are a whole tile apart, so none
/// moves a disc another sees), and the colours run one after the other. `round` shifts
/// the tiles by half a tile on odd rounds, so the seams of one round lie inside the
/// tiles of the next. The result does not depend on the number of threads.
/// Below [`TILED_FROM`] discs this is [`compress`].
pub fn compress_tiled(
    particles: &mut [Particle],
    domain: &Domain,
    caps: &[f64],
    options: &JamOptions,
    round: usize,
) -> JamReport {
    use rayon::prelude::*;
    let n = particles.len();
    // The tiles do not wrap around a periodic cell's seams: it is compressed whole.
    if n < TILED_FROM || domain.period().is_some() {
        return compress(particles, domain, caps, options);
    }
    let reach = 2.0 * reach_radius(particles, caps);
    let boundary = Boundary::new(domain, reach);
    let (lo, hi) = domain.bbox();
    // Discs held fixed around a tile: every disc a tile's disc can touch, with room for
    // the tile's discs to drift a little past its edge.
    let halo = 1.5 * reach;
    let side = (discs_per_tile(n) as f64 * domain.area() / n as f64)
        .sqrt()
        .max(3.0 * halo);
    let shift = if round % 2 == 1 { 0.5 * side } else { 0.0 };
    let origin = Point2::new(lo.x - shift, lo.y - shift);
    let cols = ((hi.x - origin.x) / side).floor() as usize + 1;
    let rows = ((hi.y - origin.y) / side).floor() as usize + 1;
    let tile_of = |p: &Particle| {
        let tx = (((p.x - origin.x) / side).max(0.0) as usize).min(cols - 1);
        let ty = (((p.y - origin.y) / side).max(0.0) as usize).min(rows - 1);
        (tx, ty)
    };
    let mut report = JamReport::default();
    for colour in 0..4 {
        let (cx, cy) = (colour % 2, colour / 2);
        let mut by_tile: Vec<Vec<u32>> = vec![Vec::new(); cols * rows];
        for (i, p) in particles.iter().enumerate() {
            let (tx, ty) = tile_of(p);
            by_tile[ty * cols + tx].push(i as u32);
        }
        let jobs: Vec<usize> = (0..cols * rows)
            .filter(|&t| (t % cols) % 2 == cx && (t / cols) % 2 == cy && !by_tile[t].is_empty())
            .collect();
        let shared: &[Particle] = particles;
        let done: Vec<(usize, Vec<Particle>, JamReport)> = jobs
            .into_par_iter()
            .map(|t| {
                let (tx, ty) = (t % cols, t / cols);
                let tile_lo = Point2::new(
                    origin.x + tx as f64 * side - halo,
                    origin.y + ty as f64 * side - halo,
                );
                let tile_hi = Point2::new(
                    origin.x + (tx + 1) as f64 * side + halo,
                    origin.y + (ty + 1) as f64 * side + halo,
                );
                let inside = &by_tile[t];
                // The tile's own discs first (they move), then the fixed ones around it,
                // which lie in the neighbouring tiles (the halo is narrower than a tile).
                let mut local: Vec<Particle> = inside.iter().map(|&i| shared[i as usize]).collect();
                let mut local_caps: Vec<f64> = inside.iter().map(|&i| caps[i as usize]).collect();
                for ny in ty.saturating_sub(1)..=(ty + 1).min(rows - 1) {
                    for nx in tx.saturating_sub(1)..=(tx + 1).min(cols - 1) {
                        if (nx, ny) == (tx, ty) {
                            continue;
                        }
                        for &j in &by_tile[ny * cols + nx] {
                            let p = &shared[j as usize];
                            if p.x >= tile_lo.x
                                && p.x <= tile_hi.x
                                && p.y >= tile_lo.y
                                && p.y <= tile_hi.y
                            {
                                local.push(*p);
                                local_caps.push(p.r);
                            }
                        }
                    }
                }
                let moving = inside.len();
                let rep = compress_part(
                    &mut local,
                    moving,
                    &boundary,
                    (tile_lo, tile_hi),
                    &local_caps,
                    options,
                );
                local.truncate(moving);
                (t, local, rep)
            })
            .collect();
        for (t, local, rep) in done {
            for (&i, p) in by_tile[t].iter().zip(local) {
                particles[i as usize] = p;
            }
            report.steps += rep.steps;
            report.levels += rep.levels;
            report.local_levels += rep.local_levels;
        }
    }
    report.scale = particles.iter().map(|p| p.r / p.target_r).sum::<f64>() / n as f64;
    report
}

/// [`compress`] of the first `moving` discs of `particles`; the others are obstacles
/// that neither move nor grow. `extent` bounds the cell list (discs outside it share its
/// border cells).
fn compress_part(
    particles: &mut [Particle],
    moving: usize,
    boundary: &Boundary,
    extent: (Point2, Point2),
    caps: &[f64],
    options: &JamOptions,
) -> JamReport {
    let n = particles.len();
    let mut report = JamReport::default();
    if moving == 0 {
        return report;
    }
    let reach = 2.0 * reach_radius(particles, caps);
    // Cells wider than any contact distance plus the skin (at most 0.3 of the largest
    // radius), so the pairs of a list are in neighbouring cells.
    let mut cells = CellList::new(
        Grid::for_domain(boundary, extent.0, extent.1, 1.2 * reach),
        n,
    );
    let mut pos: Vec<Point2> = particles.iter().map(|p| Point2::new(p.x, p.y)).collect();
    let mut best = pos.clone();
    let mut scale: Vec<f64> = particles.iter().map(|p| p.r / p.target_r).collect();
    let mut trial = scale.clone();
    let mut blocked = vec![false; n];
    let mut excess = vec![0.0; n];
    let mut lists = None;
    let mut lists_local = false;
    let mut r = vec![0.0; n];
    let mut growth = options.growth;
    let everyone = Mobile::first(moving, n);
    let mut growing: Vec<u32> = Vec::with_capacity(moving);
    while report.steps < options.total_steps {
        growing.clear();
        for i in 0..n {
            trial[i] = if blocked[i] || i >= moving {
                scale[i]
            } else {
                (scale[i] * (1.0 + growth)).min(caps[i] / particles[i].target_r)
            };
            if trial[i] > scale[i] {
                growing.push(i as u32);
            }
        }
        if growing.is_empty() {
            growth *= 0.5;
            if growth < options.min_growth {
                break;
            }
            blocked.iter_mut().for_each(|b| *b = false);
            continue;
        }
        report.levels += 1;
        for i in 0..n {
            r[i] = trial[i] * particles[i].target_r;
        }
        // When few discs grow, only their neighbourhood needs relaxing.
        let local = options.local_below > 0 && growing.len() * options.local_below < moving;
        report.local_levels += local as usize;
        let around;
        let mobile = if local {
            around = Mobile::around(
                &growing,
                MOBILE_HOPS,
                &pos,
                &r,
                &mut cells,
                skin(&r),
                moving,
            );
            &around
        } else {
            &everyone
        };
        // Lists built for one mobile set serve only the global levels that follow.
        if local || lists_local {
            lists = None;
        }
        lists_local = local;
        let budget = options.level_steps.min(options.total_steps - report.steps);
        let (relaxed, steps) = relax(
            &mut pos,
            &r,
            boundary,
            &mut cells,
            &mut lists,
            mobile,
            options.tolerance,
            (budget, options.stall_window.max(1)),
            &mut excess,
        );
        report.steps += steps;
        if relaxed {
            best.copy_from_slice(&pos);
            scale.copy_from_slice(&trial);
        } else {
            let mut any = false;
            for i in 0..moving {
                if excess[i] >= options.tolerance && trial[i] > scale[i] {
                    blocked[i] = true;
                    any = true;
                }
            }
            if !any {
                blocked.iter_mut().for_each(|b| *b = true);
            }
            pos.copy_from_slice(&best);
        }
    }
    for i in 0..moving {
        let p = &mut particles[i];
        p.x = best[i].x;
        p.y = best[i].y;
        p.r = scale[i] * p.target_r;
    }
    wrap_into_cell(&mut particles[..moving], boundary);
    report.scale = scale[..moving].iter().sum::<f64>() / moving as f64;
    report
}
