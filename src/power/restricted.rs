//! The power diagram restricted to a polygon domain: each site's power cell intersected
//! with the domain.
//!
//! A trace walks every domain edge through the diagram and cuts it into its shares of
//! the cells it crosses. Cells no edge touches lie wholly inside or wholly outside the
//! domain and are taken as they are. A touched cell is stitched from its shares
//! ([`super::stitch`]): linear in its output. Where a trace test met an exact tie (a
//! domain vertex on a bisector, an edge along one, a crossing at a cell corner), the cell
//! is instead clipped ring by ring by its bisectors (Sutherland and Hodgman), and
//! [`super::split`] removes the zero-width bridges and pinches that clipping a
//! non-convex ring can leave, so that each piece of a split cell is its own ring.
//!
//! Vertices are kept symbolically — a domain vertex, a domain edge crossing a bisector,
//! or two bisectors meeting — so every inside/outside and ordering decision is an exact
//! predicate on the input values ([`power_compare`], [`power_compare_at_crossing`],
//! [`power_test`], [`orient_at_crossing`]); only areas, centroids and lengths are float
//! constructions. Points on a bisector count as inside (closed half-planes).
//!
//! [`orient_at_crossing`]: crate::predicates::orient_at_crossing

use super::cells::power_center_approx;
use super::split::{split_pieces, split_pinches};
use super::stitch::{stitch, Share, StitchScratch};
use super::triangulation::{RegularTriangulation, Stars};
use crate::hull3d::naive_lifted::NAIVE_WALK_CAP_MESSAGE;
use crate::polygon::Domain;
use crate::predicates::kernel::{Exact, Kernel, Naive};
use crate::predicates::{power_difference_rounded_scaled, Point2, Sign, WeightedPoint};
use rayon::prelude::*;
use std::marker::PhantomData;

/// Cells (or faces) per rayon task: small inputs stay on one thread.
pub(super) const PARALLEL_CHUNK: usize = 4096;

/// Clipped cells per rayon task (each costs a few microseconds).
const CLIPPED_CHUNK: usize = 64;

/// One site's share of the domain.
#[derive(Clone, Debug, PartialEq)]
pub struct RestrictedCell {
    pub site: usize,
    /// Area of the power cell inside the domain (construction).
    pub area: f64,
    /// Its centroid (construction); meaningless when the area is zero.
    pub centroid_approx: Point2,
    /// The cell's boundary rings: the outer boundary of each piece counterclockwise, the
    /// domain holes lying inside the cell clockwise. A cell that the domain splits has one
    /// outer ring per piece (no zero-width bridges between them).
    pub rings_approx: Vec<Vec<Point2>>,
    /// How many pieces the cell has: the connected components of its interior, each
    /// with its own outer ring in `rings_approx`. Two pieces that meet at a single point
    /// are two pieces with two rings (decided by exact predicates: see
    /// `split_pinches` in `power/split.rs`).
    pub pieces: usize,
    /// Sites whose restricted cells share boundary with this one, with the shared length.
    /// Both come from constructions, so a neighbour whose shared length is at rounding
    /// level may be listed on one side only.
    pub neighbours: Vec<(usize, f64)>,
    /// Length of this cell's boundary that lies on the domain boundary (construction).
    pub boundary_length: f64,
    /// Which edges of `rings_approx` lie on the domain boundary, and on which domain
    /// edge (decided exactly; empty for a cell wholly inside the domain).
    pub boundary_edges: Vec<BoundaryEdge>,
}

/// Whether a ray from `q` crosses `ring` an odd number of times, by float arithmetic: for
/// choosing output constructions and random points only, never for a decision of the
/// diagram (those are exact).
pub fn crosses_odd_approx(q: Point2, ring: &[Point2]) -> bool {
    let mut odd = false;
    for k in 0..ring.len() {
        let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
        if (a.y > q.y) != (b.y > q.y) && q.x < a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y) {
            odd = !odd;
        }
    }
    odd
}

impl RestrictedCell {
    /// The cell as polygons with holes, one per piece: each outer ring of
    /// [`RestrictedCell::rings_approx`] with the hole rings inside it. A construction
    /// for output (shapely, geo-types): a hole goes to the smallest outer ring that holds
    /// its first vertex by a float crossing test (the rings are disjoint).
    pub fn polygons_approx(&self) -> Vec<(Vec<Point2>, Vec<Vec<Point2>>)> {
        let signed = |r: &[Point2]| {
            (0..r.len())
                .map(|k| {
                    let (a, b) = (r[k], r[(k + 1) % r.len()]);
                    a.x * b.y - a.y * b.x
                })
                .sum::<f64>()
        };
        let mut out: Vec<(Vec<Point2>, Vec<Vec<Point2>>)> = Vec::new();
        let mut areas = Vec::new();
        for ring in self.rings_approx.iter().filter(|r| signed(r) > 0.0) {
            out.push((ring.clone(), Vec::new()));
            areas.push(signed(ring));
        }
        for hole in self.rings_approx.iter().filter(|r| signed(r) < 0.0) {
            let holder = (0..out.len())
                .filter(|&k| {
                    hole.first()
                        .is_some_and(|&q| crosses_odd_approx(q, &out[k].0))
                })
                .min_by(|&a, &b| areas[a].total_cmp(&areas[b]));
            if let Some(k) = holder {
                out[k].1.push(hole.clone());
            }
        }
        out
    }
}

/// An edge of a restricted cell's ring that lies on the domain boundary: edge `edge` of
/// `rings_approx[ring]` (from vertex `edge` to the next) lies on edge `domain_edge` of
/// the domain's ring `domain_ring` (0 the outer ring, then the holes, as
/// [`Domain::rings`]; edge `k` runs from vertex `k` to the next).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BoundaryEdge {
    pub ring: usize,
    pub edge: usize,
    pub domain_ring: usize,
    pub domain_edge: usize,
}

/// The restricted power diagram.
#[derive(Clone, Debug)]
pub struct RestrictedDiagram {
    /// One entry per input site: `None` for hidden sites and cells that miss the domain.
    pub cells: Vec<Option<RestrictedCell>>,
    /// How many non-empty cells the domain boundary touches and that were clipped; the
    /// others lie wholly inside and are taken unclipped.
    pub clipped_cells: usize,
    /// How many of the clipped cells were stitched from the boundary trace; the others
    /// (where a trace test met an exact tie) were clipped ring by ring.
    pub stitched_cells: usize,
}

/// A vertex of a clipped ring, relative to the cell's site `i`. Domain vertices and
/// edges are indices into [`DomainTable`], sites are input indices: ring entries stay
/// small (20 bytes with their support), and the clipper copies them all the time.
#[derive(Clone, Copy, Debug)]
pub(super) enum Vertex {
    /// An input vertex of the domain.
    Domain(u32),
    /// Where domain edge `e` crosses the bisector of `i` and `j`.
    Crossing { e: u32, j: u32 },
    /// Where the bisectors of `i, j` and `i, k` meet: the power centre of `i, j, k`.
    Center { j: u32, k: u32 },
}

/// Some side test found a vertex exactly on a bisector.
#[derive(Debug)]
struct Degenerate;

/// The line an edge of a clipped ring lies on: a domain edge (by index) or a bisector.
#[derive(Clone, Copy, Debug)]
pub(super) enum Support {
    DomainEdge(u32),
    Bisector(u32),
}

/// Every ring's vertices in one table, rings in [`Domain::rings`] order: edge `e` runs
/// from vertex `e` to vertex `next[e]` (stored orientation).
pub(super) struct DomainTable {
    pts: Vec<Point2>,
    next: Vec<u32>,
    prev: Vec<u32>,
    /// Ring `r` is `start[r]..start[r + 1]`.
    start: Vec<u32>,
}

impl DomainTable {
    fn new(domain: &Domain) -> Self {
        let (mut pts, mut next, mut prev) = (Vec::new(), Vec::new(), Vec::new());
        let mut start = vec![0u32];
        for r in domain.rings() {
            let (base, n) = (pts.len() as u32, r.len() as u32);
            pts.extend_from_slice(r);
            next.extend((1..n).map(|m| base + m));
            next.push(base);
            prev.push(base + n - 1);
            prev.extend((0..n - 1).map(|m| base + m));
            start.push(pts.len() as u32);
        }
        DomainTable {
            pts,
            next,
            prev,
            start,
        }
    }

    /// Ring `r` as clipper entries: each vertex with the edge leaving it.
    fn ring(&self, r: usize) -> impl Iterator<Item = (Vertex, Support)> {
        (self.start[r]..self.start[r + 1]).map(|d| (Vertex::Domain(d), Support::DomainEdge(d)))
    }

    fn rings(&self) -> usize {
        self.start.len() - 1
    }
}

pub(super) struct Clipper<'a, K> {
    pub(super) sites: &'a [WeightedPoint],
    pub(super) domain: &'a DomainTable,
    pub(super) i: usize,
    kernel: PhantomData<K>,
}

impl<'a, K: Kernel> Clipper<'a, K> {
    fn new(sites: &'a [WeightedPoint], domain: &'a DomainTable, i: usize) -> Self {
        Clipper {
            sites,
            domain,
            i,
            kernel: PhantomData,
        }
    }

    /// Domain vertex `d`.
    #[inline]
    pub(super) fn vertex(&self, d: u32) -> Point2 {
        self.domain.pts[d as usize]
    }

    /// The domain vertices before and after domain vertex `d` on its ring.
    #[inline]
    pub(super) fn around(&self, d: u32) -> (u32, u32) {
        let t = self.domain;
        (t.prev[d as usize], t.next[d as usize])
    }

    /// The ends of domain edge `e`, in stored order.
    #[inline]
    pub(super) fn edge(&self, e: u32) -> (Point2, Point2) {
        let t = self.domain;
        (t.pts[e as usize], t.pts[t.next[e as usize] as usize])
    }

    /// Whether domain edge `e` lies on the outer ring.
    #[inline]
    pub(super) fn on_outer_ring(&self, e: u32) -> bool {
        e < self.domain.start[1]
    }

    /// Domain edge `e` clipped to the cell of `i` (bounded by the bisectors with `ks`):
    /// its share from start to end in stored direction, `Ok(None)` when it misses the
    /// cell, `Err(Degenerate)` when some side test found an exact zero.
    fn clip_edge(
        &self,
        e: u32,
        ks: impl Iterator<Item = usize>,
    ) -> Result<Option<(Vertex, Vertex)>, Degenerate> {
        let (mut from, mut to) = (
            Vertex::Domain(e),
            Vertex::Domain(self.domain.next[e as usize]),
        );
        for k in ks {
            let (sa, sb) = (self.side(&from, k), self.side(&to, k));
            if sa.is_zero() || sb.is_zero() {
                return Err(Degenerate);
            }
            match (sa.is_positive(), sb.is_positive()) {
                (true, true) => return Ok(None),
                (true, false) => from = Vertex::Crossing { e, j: k as u32 },
                (false, true) => to = Vertex::Crossing { e, j: k as u32 },
                (false, false) => {}
            }
        }
        Ok(Some((from, to)))
    }

    /// Side of `v` with respect to the bisector of `i` and `k`: `Negative` inside (nearer
    /// to `i`), `Zero` on it, `Positive` outside.
    pub(super) fn side(&self, v: &Vertex, k: usize) -> Sign {
        let (si, sk) = (&self.sites[self.i], &self.sites[k]);
        match *v {
            Vertex::Domain(d) => K::power_compare(&self.vertex(d), si, sk),
            Vertex::Crossing { e, j } => {
                if j as usize == k {
                    Sign::Zero
                } else {
                    let (q0, q1) = self.edge(e);
                    K::power_compare_at_crossing(&q0, &q1, si, &self.sites[j as usize], sk)
                }
            }
            Vertex::Center { j, k: l } => {
                let (j, l) = (j as usize, l as usize);
                if j == k || l == k {
                    return Sign::Zero;
                }
                // At the power centre c of i, j, l: pow_i(c) - pow_k(c) > 0 exactly when k
                // conflicts with the triangle, i.e. power_test > 0 for counterclockwise i j l.
                let (sj, sl) = (&self.sites[j], &self.sites[l]);
                let o = K::orient2d(&si.position(), &sj.position(), &sl.position());
                K::power_test(si, sj, sl, sk).times(o)
            }
        }
    }

    fn point(&self, v: &Vertex) -> Point2 {
        let si = &self.sites[self.i];
        match *v {
            Vertex::Domain(d) => self.vertex(d),
            Vertex::Crossing { e, j } => {
                let ((q0, q1), j) = (self.edge(e), j as usize);
                // Ordered by index, so that both cells of a bisector build the same point.
                let (si, sj) = if self.i < j {
                    (si, &self.sites[j])
                } else {
                    (&self.sites[j], si)
                };
                // pow_i(q) - pow_j(q), written with d = sj - si as 2 (q - si).d - d.d
                // + (wj - wi): no cancellation between two large powers when the sites
                // are close (two sites one ulp apart put their bisector anywhere on the
                // edge otherwise). Only the ratio f0 / (f0 - f1) matters, so everything
                // is scaled by a power of two that brings the largest term near 1:
                // differences of tiny coordinates (1e-150 apart by an ulp) would
                // otherwise multiply into subnormals and lose their digits.
                let (dx, dy) = (sj.x - si.x, sj.y - si.y);
                let dw = sj.w - si.w;
                let (a0, a1) = ((q0.x - si.x, q0.y - si.y), (q1.x - si.x, q1.y - si.y));
                let largest = [a0.0, a0.1, a1.0, a1.1, dx, dy, dw.abs().sqrt()]
                    .iter()
                    .fold(0.0f64, |m, v| m.max(v.abs()));
                // Minus the binary exponent (read from the bits: a log2 per crossing
                // showed in profiles); subnormals count as 2^-1023, enough to scale.
                let k = if largest > 0.0 && largest.is_finite() {
                    1023 - ((largest.to_bits() >> 52) & 0x7ff) as i32
                } else {
                    0
                };
                let (dx, dy, dw) = (ldexp(dx, k), ldexp(dy, k), ldexp(ldexp(dw, k), k));
                let f = |q: &Point2, (ax, ay): (f64, f64)| {
                    let (ax, ay) = (ldexp(ax, k), ldexp(ay, k));
                    let v = 2.0 * (ax * dx + ay * dy) - (dx * dx + dy * dy) + dw;
                    // Far sites (or q near the bisector) cancel: unless the float value
                    // is certainly accurate to 1e-9, take the exact value, rounded.
                    let size = 2.0 * (ax.abs() * dx.abs() + ay.abs() * dy.abs())
                        + (dx * dx + dy * dy)
                        + dw.abs();
                    // (The naive variant keeps the float value: no exact fallback.)
                    if !K::EXACT || v.abs() > size * (16.0 * f64::EPSILON) * 1e9 {
                        v
                    } else {
                        power_difference_rounded_scaled(q, si, sj, 2 * k)
                    }
                };
                let (f0, f1) = (f(&q0, a0), f(&q1, a1));
                let t = if f0 == f1 {
                    0.5
                } else {
                    (f0 / (f0 - f1)).clamp(0.0, 1.0)
                };
                Point2::new(q0.x + t * (q1.x - q0.x), q0.y + t * (q1.y - q0.y))
            }
            Vertex::Center { j, k } => {
                power_center_approx(si, &self.sites[j as usize], &self.sites[k as usize])
            }
        }
    }

    /// Clips `ring` (vertex, support of the edge leaving it) by the bisectors with each
    /// `k` in turn; the result is left in `s.cur`.
    fn clip_all(
        &self,
        ring: &[(Vertex, Support)],
        ks: impl Iterator<Item = usize>,
        s: &mut Scratch,
    ) {
        // Clipping reads `ring` itself until a clip changes it (no copy of a whole
        // domain ring per cell).
        let mut copied = false;
        for k in ks {
            let Scratch {
                cur,
                next,
                sides,
                degenerate,
                ..
            } = s;
            let input = if copied { &cur[..] } else { ring };
            if self.clip(k, input, sides, next, degenerate) {
                std::mem::swap(&mut s.cur, &mut s.next);
                copied = true;
                if s.cur.is_empty() {
                    return;
                }
            }
        }
        if !copied {
            s.cur.clear();
            s.cur.extend_from_slice(ring);
        }
    }

    /// Clips `ring` by the bisector with `k` into `out`; false (and `out` untouched)
    /// when no vertex lies outside. `sides` is scratch; `degenerate` is set when some
    /// vertex lies exactly on the bisector.
    fn clip(
        &self,
        k: usize,
        ring: &[(Vertex, Support)],
        sides: &mut Vec<Sign>,
        out: &mut Vec<(Vertex, Support)>,
        degenerate: &mut bool,
    ) -> bool {
        sides.clear();
        // One pass; domain vertices (most of the tests) inline rather than through a
        // call to `side`, which showed in profiles.
        let (si, sk) = (&self.sites[self.i], &self.sites[k]);
        let (mut outside, mut zero) = (false, false);
        for (v, _) in ring {
            let side = match *v {
                Vertex::Domain(d) => K::power_compare(&self.vertex(d), si, sk),
                _ => self.side(v, k),
            };
            outside |= side.is_positive();
            zero |= side.is_zero();
            sides.push(side);
        }
        *degenerate |= zero;
        if !outside {
            return false;
        }
        out.clear();
        let k = k as u32;
        // The side of the next vertex without a `%` per vertex (a division, which
        // showed in profiles).
        let next_sides = sides[1..].iter().chain(&sides[..1]);
        for ((&(a, support), &sa), &sb) in ring.iter().zip(sides.iter()).zip(next_sides) {
            let crossing = |s: Support| match s {
                Support::DomainEdge(e) => Vertex::Crossing { e, j: k },
                Support::Bisector(j) => Vertex::Center { j, k },
            };
            if !sa.is_positive() {
                out.push((a, support));
                if sb.is_positive() {
                    if sa.is_negative() {
                        out.push((crossing(support), Support::Bisector(k)));
                    } else {
                        // a is on the bisector: leave along it.
                        out.last_mut().expect("just pushed").1 = Support::Bisector(k);
                    }
                }
            } else if sb.is_negative() {
                out.push((crossing(support), support));
            }
        }
        true
    }
}

/// Rings and sides reused by every clip, so that clipping allocates nothing once warm.
#[derive(Default)]
struct Scratch {
    cur: Vec<(Vertex, Support)>,
    next: Vec<(Vertex, Support)>,
    sides: Vec<Sign>,
    /// A clipped cell's pieces (the first few in use) and the domain ring of each.
    pieces: Vec<Vec<(Vertex, Support)>>,
    origins: Vec<usize>,
    /// Some side test since the last reset found a vertex exactly on a bisector.
    degenerate: bool,
    /// A stitched cell's edges' neighbours and the stitcher's buffers.
    edges: Vec<usize>,
    stitch: StitchScratch,
}

impl RegularTriangulation {
    /// Every site's power cell intersected with `domain`.
    pub fn restricted_to(&self, domain: &Domain) -> RestrictedDiagram {
        self.restricted_with::<Exact>(domain, true)
    }

    /// The same diagram with every clipped cell clipped as whole domain rings
    /// (Sutherland and Hodgman), none stitched from the trace's shares: the reference
    /// the tests compare the stitching with.
    #[doc(hidden)]
    pub fn restricted_to_by_clipping(&self, domain: &Domain) -> RestrictedDiagram {
        self.restricted_with::<Exact>(domain, false)
    }

    /// The same clipping with every sign decision in plain floats
    /// ([`crate::predicates::naive`]) and no exact fallback in constructions. For the
    /// stress suite's stability comparison only: the result may be wrong, and a descent
    /// that cycles panics with [`NAIVE_WALK_CAP_MESSAGE`].
    #[doc(hidden)]
    pub fn restricted_to_naive(&self, domain: &Domain) -> RestrictedDiagram {
        self.restricted_with::<Naive>(domain, true)
    }

    fn restricted_with<K: Kernel>(&self, domain: &Domain, stitching: bool) -> RestrictedDiagram {
        let sites = self.sites();
        let n = sites.len();
        // Neighbours counterclockwise, boundedness and power centres, in flat arrays.
        let stars = self.stars();
        let table = DomainTable::new(domain);
        let rings: Vec<Vec<(Vertex, Support)>> = (0..table.rings())
            .map(|r| table.ring(r).collect())
            .collect();
        let mut scratch = Scratch::default();
        // Leaves cell i ∩ ring in `scratch.cur`.
        let clip_ring = |i: usize, ring: &[(Vertex, Support)], s: &mut Scratch| {
            Clipper::<K>::new(&sites, &table, i).clip_all(ring, stars.neighbours(i), s)
        };
        // Cells the domain boundary touches: trace every domain edge through the
        // diagram, from the cell holding its start. The edge's share of a touched cell
        // ends where it leaves through a bisector, into the cell across it (a crossing
        // vertex names that cell). Other cells can touch the share only where one of its
        // points lies exactly on a bisector (a corner, or the edge along a bisector): the
        // clipper's side tests then found a zero, and every neighbour is tested instead.
        let mut on_boundary = vec![false; n];
        // Cells where some side test of the trace found an exact zero: clipped as a whole
        // ring; the others are stitched from their shares.
        let mut degenerate = vec![false; n];
        let mut shares: Vec<(u32, Share)> = Vec::new();
        let mut stack = Vec::new();
        let mut seen = Vec::new();
        let mut start = (0..n).find(|&i| self.is_vertex(i));
        for e in 0..table.pts.len() as u32 {
            let Some(s0) = start else { break };
            let c = self.nearest_site::<K>(&table.pts[e as usize], s0, &stars);
            start = Some(c);
            // Out along the edge and back: a crossing on the way back is the same point
            // as on the way out, and only which cells hold some point matters here.
            let edge = [
                (Vertex::Domain(e), Support::DomainEdge(e)),
                (
                    Vertex::Domain(table.next[e as usize]),
                    Support::DomainEdge(e),
                ),
            ];
            seen.clear();
            seen.push(c);
            stack.push(c);
            while let Some(i) = stack.pop() {
                on_boundary[i] = true;
                let clipper = Clipper::<K>::new(&sites, &table, i);
                match clipper.clip_edge(e, stars.neighbours(i)) {
                    Ok(share) => {
                        let Some((from, to)) = share else { continue };
                        shares.push((i as u32, Share { e, from, to }));
                        for v in [from, to] {
                            if let Vertex::Crossing { j, .. } = v {
                                let j = j as usize;
                                if !seen.contains(&j) {
                                    seen.push(j);
                                    stack.push(j);
                                }
                            }
                        }
                        continue;
                    }
                    Err(Degenerate) => degenerate[i] = true,
                }
                for j in stars.neighbours(i) {
                    if !seen.contains(&j) {
                        seen.push(j);
                        clip_ring(j, &edge, &mut scratch);
                        if !scratch.cur.is_empty() {
                            stack.push(j);
                        }
                    }
                }
            }
        }
        // Each cell's shares together, by edge (a cell gets at most one share per edge).
        shares.sort_unstable_by_key(|(i, sh)| (*i, sh.e));
        let (share_cells, shares): (Vec<u32>, Vec<Share>) = shares.into_iter().unzip();
        // Cells the boundary touches are clipped. Every other cell lies wholly inside or
        // wholly outside the domain, as does each connected group of them: one exact
        // containment test of a cell vertex per group decides.
        // By vertex id, like the mesh arrays, so the walk reads memory nearly in sequence.
        let ring_refs: Vec<&[Point2]> = domain.rings().collect();
        let slots = stars.vertex_slots();
        let mut decided = vec![false; slots];
        for i in (0..n).filter(|&i| on_boundary[i]) {
            decided[stars.vertex_of(i)] = true;
        }
        let mut inside = vec![false; slots];
        let mut stack_v: Vec<u32> = Vec::new();
        for v in 1..slots {
            if decided[v] || !self.is_vertex(stars.input_of(v)) {
                continue;
            }
            // An unbounded cell cannot lie inside a bounded domain.
            let nb = stars.vertex_neighbours(v);
            let group_inside = stars.bounded(v) && {
                let site = |w: u32| stars.site_of_vertex(w as usize);
                K::power_center_in_rings(&ring_refs, site(v as u32), site(nb[0]), site(nb[1]))
            };
            decided[v] = true;
            stack_v.clear();
            stack_v.push(v as u32);
            while let Some(g) = stack_v.pop() {
                inside[g as usize] = group_inside;
                for &h in stars.vertex_neighbours(g as usize) {
                    if !decided[h as usize] {
                        decided[h as usize] = true;
                        stack_v.push(h);
                    }
                }
            }
        }
        // Unclipped cells in vertex-id order, which reads the sites and the mesh nearly in
        // sequence (input order would miss the cache at every neighbour).
        // Independent cells: spread over rayon's threads (one thread for small inputs).
        let mut by_vertex: Vec<Option<RestrictedCell>> = (0..stars.vertex_slots())
            .into_par_iter()
            .with_min_len(PARALLEL_CHUNK)
            .map(|v| {
                if inside[v] {
                    unclipped_cell(v, &stars)
                } else {
                    None
                }
            })
            .collect();
        // The clipped cells, also spread over the threads (each with its own scratch).
        let boundary: Vec<usize> = (0..n).filter(|&i| on_boundary[i]).collect();
        let mut clipped: Vec<(Option<RestrictedCell>, bool)> = boundary
            .par_iter()
            .with_min_len(CLIPPED_CHUNK)
            .map_init(Scratch::default, |scratch, &i| {
                let clipper = Clipper::<K>::new(&sites, &table, i);
                if stitching && !degenerate[i] && stars.dimension() == 2 {
                    let lo = share_cells.partition_point(|&c| (c as usize) < i);
                    let hi = share_cells.partition_point(|&c| (c as usize) <= i);
                    let v = stars.vertex_of(i);
                    let nb = stars.vertex_neighbours(v);
                    // Counterclockwise from the first edge: the one after the gap of an
                    // unbounded cell.
                    let first = stars.gap(v).map_or(0, |m| m + 1);
                    scratch.edges.clear();
                    scratch.edges.extend(
                        (0..nb.len()).map(|t| stars.input_of(nb[(first + t) % nb.len()] as usize)),
                    );
                    let Scratch {
                        pieces,
                        stitch: st,
                        edges,
                        ..
                    } = scratch;
                    let cell_shares = &shares[lo..hi];
                    if let Some((count, outer)) =
                        stitch(&clipper, edges, stars.bounded(v), cell_shares, st, pieces)
                    {
                        return (summarize(&clipper, i, &pieces[..count], outer), true);
                    }
                }
                (
                    clip_cell(&clipper, &rings, stars.neighbours(i), scratch),
                    false,
                )
            })
            .collect();
        let stitched_cells = clipped.iter().filter(|(c, s)| *s && c.is_some()).count();
        let clipped_cells = clipped.iter().filter(|(c, _)| c.is_some()).count();
        let mut next_clipped = 0;
        let cells = (0..n)
            .map(|i| {
                if on_boundary[i] {
                    next_clipped += 1;
                    clipped[next_clipped - 1].0.take()
                } else if inside[stars.vertex_of(i)] {
                    by_vertex[stars.vertex_of(i)].take()
                } else {
                    None
                }
            })
            .collect();
        RestrictedDiagram {
            cells,
            clipped_cells,
            stitched_cells,
        }
    }

    /// The site whose power cell holds `q`: a descent over the triangulation from
    /// `start`, moving to any neighbour nearer in power distance. A linear function
    /// over the lifted lower hull has no other local minimum, so this finds it.
    /// Float signs can make the descent cycle: the naive variant caps it.
    fn nearest_site<K: Kernel>(&self, q: &Point2, start: usize, stars: &Stars) -> usize {
        let mut cur = start;
        let mut steps = 0u64;
        'descent: loop {
            steps += 1;
            if !K::EXACT && steps > 1 << 20 {
                panic!("{NAIVE_WALK_CAP_MESSAGE}");
            }
            let me = self.site_point(cur);
            for j in stars.neighbours(cur) {
                if K::power_compare(q, &self.site_point(j), &me) == Sign::Negative {
                    cur = j;
                    continue 'descent;
                }
            }
            return cur;
        }
    }
}

/// Cell `i` (the clipper's) intersected with every ring of the domain, each ring clipped
/// by the bisectors with `ks` in turn, then split where clipping left bridges or pinches.
fn clip_cell<K: Kernel>(
    clipper: &Clipper<'_, K>,
    rings: &[Vec<(Vertex, Support)>],
    ks: impl Iterator<Item = usize> + Clone,
    scratch: &mut Scratch,
) -> Option<RestrictedCell> {
    let i = clipper.i;
    // The pieces go into buffers kept from cell to cell.
    let mut count = 0;
    scratch.origins.clear();
    scratch.degenerate = false;
    for (r, ring) in rings.iter().enumerate() {
        clipper.clip_all(ring, ks.clone(), scratch);
        if !scratch.cur.is_empty() {
            if scratch.pieces.len() == count {
                scratch.pieces.push(Vec::new());
            }
            scratch.pieces[count].clear();
            scratch.pieces[count].extend_from_slice(&scratch.cur);
            scratch.origins.push(r);
            count += 1;
        }
    }
    let (pieces, origins) = (&scratch.pieces[..count], &scratch.origins[..]);
    let (mut split, mut outer) = match split_pieces(clipper, pieces, origins, scratch.degenerate) {
        Some((split, outer)) => (Some(split), outer),
        None => {
            // A hole piece with no bisector edge is a hole inside the cell.
            let outer = pieces
                .iter()
                .zip(origins)
                .filter(|(p, &r)| r == 0 || p.iter().any(|e| matches!(e.1, Support::Bisector(_))))
                .count();
            (None, outer)
        }
    };
    // Pieces meeting at a point need a vertex exactly on a bisector.
    if scratch.degenerate {
        let ks: Vec<usize> = ks.collect();
        let rings = split.get_or_insert_with(|| pieces.to_vec());
        outer += split_pinches(clipper, &ks, rings);
    }
    summarize(clipper, i, split.as_deref().unwrap_or(pieces), outer)
}

/// The bounded cell of vertex id `v`, wholly inside the domain: its power cell unclipped,
/// from the power centres computed once per face. The edge leaving vertex `m` borders
/// `nb[m + 1]`.
fn unclipped_cell(v: usize, stars: &Stars<'_>) -> Option<RestrictedCell> {
    let nb = stars.vertex_neighbours(v);
    let k = nb.len();
    let pts: Vec<Point2> = stars.cell_vertices(v).collect();
    let mut acc = Summary::new(1, k);
    let si = stars.site_of_vertex(v);
    acc.add_ring(pts, |m| {
        let w = nb[(m + 1) % k] as usize;
        Edge::Shared(stars.input_of(w), si, stars.site_of_vertex(w))
    });
    acc.finish(stars.input_of(v), 1)
}

fn summarize<K: Kernel>(
    clipper: &Clipper<'_, K>,
    site: usize,
    pieces: &[Vec<(Vertex, Support)>],
    outer: usize,
) -> Option<RestrictedCell> {
    let mut acc = Summary::new(pieces.len(), 8);
    for piece in pieces {
        let pts: Vec<Point2> = piece.iter().map(|(v, _)| clipper.point(v)).collect();
        let sites = clipper.sites;
        acc.add_ring(pts, |m| match piece[m].1 {
            Support::Bisector(j) => Edge::Shared(j as usize, &sites[site], &sites[j as usize]),
            Support::DomainEdge(e) => {
                let table = clipper.domain;
                let r = table.start.partition_point(|&s| s <= e) - 1;
                Edge::OnDomain(r, (e - table.start[r]) as usize)
            }
        });
    }
    acc.finish(site, outer)
}

/// What an edge of a ring lies on, for [`Summary::add_ring`].
enum Edge<'s> {
    /// Domain ring and edge within it.
    OnDomain(usize, usize),
    /// The bisector with neighbour `j`: its index, the cell's site and its site.
    Shared(usize, &'s WeightedPoint, &'s WeightedPoint),
}

/// Area, centroid, shared lengths and boundary length, accumulated ring by ring.
struct Summary {
    area: f64,
    cx: f64,
    cy: f64,
    rings_approx: Vec<Vec<Point2>>,
    neighbours: Vec<(usize, f64)>,
    boundary_length: f64,
    boundary_edges: Vec<BoundaryEdge>,
}

impl Summary {
    fn new(rings: usize, neighbours: usize) -> Self {
        Summary {
            area: 0.0,
            cx: 0.0,
            cy: 0.0,
            rings_approx: Vec::with_capacity(rings),
            neighbours: Vec::with_capacity(neighbours),
            boundary_length: 0.0,
            boundary_edges: Vec::new(),
        }
    }

    /// One ring; `edge(m)` says what the edge leaving vertex `m` lies on.
    fn add_ring<'s>(&mut self, pts: Vec<Point2>, edge: impl Fn(usize) -> Edge<'s>) {
        let n = pts.len();
        // Relative to the first vertex, for accuracy far from the origin.
        let o = pts[0];
        for m in 0..n {
            let (a, b) = (pts[m], pts[(m + 1) % n]);
            let (ax, ay, bx, by) = (a.x - o.x, a.y - o.y, b.x - o.x, b.y - o.y);
            let cross = ax * by - ay * bx;
            self.area += cross / 2.0;
            self.cx += (ax + bx) * cross / 6.0 + o.x * cross / 2.0;
            self.cy += (ay + by) * cross / 6.0 + o.y * cross / 2.0;
            match edge(m) {
                Edge::OnDomain(domain_ring, domain_edge) => {
                    self.boundary_length += ((b.x - a.x).powi(2) + (b.y - a.y).powi(2)).sqrt();
                    self.boundary_edges.push(BoundaryEdge {
                        ring: self.rings_approx.len(),
                        edge: m,
                        domain_ring,
                        domain_edge,
                    });
                }
                Edge::Shared(j, si, sj) => {
                    // Signed length along the bisector's counterclockwise direction: a
                    // zero-width bridge is walked both ways and cancels.
                    let (nx, ny) = (sj.x - si.x, sj.y - si.y);
                    let len = ((b.x - a.x) * -ny + (b.y - a.y) * nx) / (nx * nx + ny * ny).sqrt();
                    match self.neighbours.iter_mut().find(|e| e.0 == j) {
                        Some(e) => e.1 += len,
                        None => self.neighbours.push((j, len)),
                    }
                }
            }
        }
        self.rings_approx.push(pts);
    }

    fn finish(mut self, site: usize, pieces: usize) -> Option<RestrictedCell> {
        if self.area <= 0.0 {
            return None;
        }
        self.neighbours.retain(|e| e.1 > 0.0);
        // Keys are distinct (merged above), so an unstable sort gives the same order.
        self.neighbours.sort_unstable_by_key(|e| e.0);
        Some(RestrictedCell {
            site,
            area: self.area,
            centroid_approx: Point2::new(self.cx / self.area, self.cy / self.area),
            rings_approx: self.rings_approx,
            pieces,
            neighbours: self.neighbours,
            boundary_length: self.boundary_length,
            boundary_edges: self.boundary_edges,
        })
    }
}

/// `x * 2^k` with the factor applied in steps that stay in range (exact unless the
/// product itself leaves the normal range).
fn ldexp(mut x: f64, mut k: i32) -> f64 {
    while k > 1000 {
        x *= 2f64.powi(1000);
        k -= 1000;
    }
    while k < -1000 {
        x *= 2f64.powi(-1000);
        k += 1000;
    }
    x * 2f64.powi(k)
}
