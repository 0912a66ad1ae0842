//! The regular triangulation of weighted points: the lower hull of their lifts, built by
//! the incremental hull of [`crate::hull3d`] with the lifting oracle.

use super::cells::power_center_approx;
use super::spatial_sort::brio_order;
use crate::hull3d::lifted::{LiftedOracle, INFINITE};
use crate::hull3d::naive_lifted::{NaiveLiftedOracle, NAIVE_WALK_CAP, NAIVE_WALK_CAP_MESSAGE};
use crate::hull3d::{FaceId, FaceRecord, Hull, Oracle, VertexId, NO_FACE};
use crate::predicates::{
    domain, orient2d, perturbed, power_test, power_test_collinear, InputError, Point2, Sign,
    WeightedPoint,
};
use rayon::prelude::*;
use std::ops::Range;

/// What became of one input site.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SiteStatus {
    /// A vertex of the triangulation.
    Vertex,
    /// Redundant: its lift is on or above the lower hull of the others, so its power cell
    /// is empty.
    Hidden,
    /// At the same position as a heavier site (or an equally heavy earlier one).
    Duplicate,
}

/// Where a query point lies in the triangulation (exact).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    /// No vertices at all.
    Empty,
    /// Outside the convex hull of the vertices.
    Outside,
    /// At the position of this vertex.
    Vertex(usize),
    /// In the relative interior of this edge.
    Edge(usize, usize),
    /// Strictly inside this counterclockwise triangle.
    Triangle([usize; 3]),
}

/// Counters of one build, for `--stats` and benchmarks.
#[derive(Clone, Copy, Debug, Default)]
pub struct BuildStats {
    /// Triangles visited while locating insertions.
    pub walk_steps: u64,
    /// Faces created in total.
    pub faces_created: u64,
}

/// The dual of the triangulation as flat arrays ([`RegularTriangulation::stars`]), by
/// vertex id, so that a pass in vertex-id order reads memory nearly in sequence.
pub(crate) struct Stars<'a> {
    t: &'a RegularTriangulation,
    /// Vertex `v`'s entries are `start[v]..start[v + 1]`.
    start: Vec<u32>,
    /// Neighbours (vertex ids) counterclockwise, the infinite vertex omitted.
    nb: Vec<u32>,
    /// Beside `nb[m]`: the face `(v, nb[m], nb[m + 1])` (dimension 2 only).
    face: Vec<FaceId>,
    /// Not a hull vertex (its power cell is bounded).
    bounded: Vec<bool>,
    /// Power centre of each finite live face, by face id (a construction; NaN elsewhere).
    centres: Vec<Point2>,
}

impl Stars<'_> {
    /// Vertex ids run over `1..vertex_slots()` (0 is the infinite vertex).
    pub(crate) fn vertex_slots(&self) -> usize {
        self.start.len() - 1
    }

    /// Vertex id of input site `i`.
    #[inline]
    pub(crate) fn vertex_of(&self, i: usize) -> usize {
        self.t.vertex_of[i] as usize
    }

    /// Input index of vertex id `v`.
    #[inline]
    pub(crate) fn input_of(&self, v: usize) -> usize {
        self.t.input_of[v] as usize
    }

    /// The site of vertex id `v`.
    #[inline]
    pub(crate) fn site_of_vertex(&self, v: usize) -> &WeightedPoint {
        &self.t.by_vertex[v]
    }

    /// Neighbours of vertex id `v` (vertex ids), counterclockwise.
    #[inline]
    pub(crate) fn vertex_neighbours(&self, v: usize) -> &[u32] {
        &self.nb[self.start[v] as usize..self.start[v + 1] as usize]
    }

    /// Neighbours of input site `i` (input indices), counterclockwise; empty unless it
    /// is a vertex.
    #[inline]
    pub(crate) fn neighbours(&self, i: usize) -> impl Iterator<Item = usize> + Clone + '_ {
        self.vertex_neighbours(self.vertex_of(i))
            .iter()
            .map(|&w| self.input_of(w as usize))
    }

    /// Whether the power cell of vertex id `v` is bounded.
    #[inline]
    pub(crate) fn bounded(&self, v: usize) -> bool {
        self.bounded[v]
    }

    /// For the unbounded cell of a hull vertex `v` (dimension 2): the index `m` into its
    /// neighbours after which the infinite vertex was omitted, so that the cell's edges
    /// run counterclockwise from the bisector with `nb[m + 1]` to the one with `nb[m]`.
    /// `None` for a bounded cell.
    pub(crate) fn gap(&self, v: usize) -> Option<usize> {
        if self.bounded[v] {
            return None;
        }
        let (a, b) = (self.start[v] as usize, self.start[v + 1] as usize);
        self.face[a..b]
            .iter()
            .position(|&f| self.t.hull.face(f).contains(&INFINITE))
    }

    /// The triangulation's dimension (2 when the sites are not all collinear).
    pub(crate) fn dimension(&self) -> i32 {
        self.t.dimension
    }

    /// For the bounded cell of vertex id `v`: its vertices counterclockwise, vertex `m`
    /// the power centre of `v, nb[m], nb[m + 1]` (constructions).
    pub(crate) fn cell_vertices(&self, v: usize) -> impl ExactSizeIterator<Item = Point2> + '_ {
        let (a, b) = (self.start[v] as usize, self.start[v + 1] as usize);
        self.face[a..b].iter().map(|&f| self.centres[f as usize])
    }
}

/// A failed [`RegularTriangulation::validate`]: always a bug, never a user error.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("invalid regular triangulation (this is a bug): {0}")]
pub struct ValidationError(pub String);

/// Faces per rayon task of [`RegularTriangulation::validate`].
const VALIDATE_CHUNK: usize = 1 << 14;

/// The regular triangulation (weighted Delaunay triangulation) of weighted points.
///
/// Every decision uses exact, symbolically perturbed predicates (weights perturbed by
/// input index, see [`crate::predicates::perturbed`]), so any finite input in the
/// domain — grids, cocircular sets, collinear sets, duplicates — gives a valid result.
#[derive(Clone, Debug)]
pub struct RegularTriangulation {
    status: Vec<SiteStatus>,
    dimension: i32,
    /// The lifted hull (dimension 2); vertex id 0 is infinite.
    hull: Hull,
    /// Every site by vertex id, in insertion order (entry 0, the infinite vertex, is
    /// unused); the only copy of the input, so memory stays near 100 bytes per site.
    by_vertex: Vec<WeightedPoint>,
    /// Input index of each vertex id.
    input_of: Vec<u32>,
    /// Vertex id of each input index.
    vertex_of: Vec<u32>,
    /// Vertices in order along the line (dimension 1), or the one vertex (dimension 0).
    chain: Vec<u32>,
    hint: FaceId,
    /// All sites on the grid where float determinants are exact.
    float_exact: bool,
    /// A static error bound for power determinants of any four sites.
    static_bound: Option<f64>,
    walk_seed: u64,
    stats: BuildStats,
    /// Stability comparison only ([`RegularTriangulation::new_naive`]): plain float
    /// predicates, no perturbation, and a step cap on walks.
    naive: bool,
}

impl RegularTriangulation {
    /// Triangulates `points`; the result's indices are positions in `points`.
    ///
    /// # Errors
    /// [`InputError`] naming the first point outside the input domain (NaN, infinite,
    /// out of range).
    pub fn new(points: &[WeightedPoint]) -> Result<Self, InputError> {
        Self::build(points.to_vec(), false)
    }

    /// [`RegularTriangulation::new`] taking ownership of the points, so the input is
    /// not copied (large inputs: about 24 bytes per point less at the peak).
    ///
    /// # Errors
    /// As [`RegularTriangulation::new`].
    pub fn from_points(points: Vec<WeightedPoint>) -> Result<Self, InputError> {
        Self::build(points, false)
    }

    /// The same build with naive float predicates in place of the exact, perturbed ones
    /// ([`NaiveLiftedOracle`], naive orientations in walks and seeding). For the stress
    /// suite's stability comparison only: the result may be invalid (check it with
    /// [`RegularTriangulation::validate`], which stays exact), the build may panic on a
    /// corrupted mesh, and a walk that loops panics after [`NAIVE_WALK_CAP`] steps.
    #[doc(hidden)]
    pub fn new_naive(points: &[WeightedPoint]) -> Result<Self, InputError> {
        Self::build(points.to_vec(), true)
    }

    fn build(mut points: Vec<WeightedPoint>, naive: bool) -> Result<Self, InputError> {
        domain::validate_weighted_points(&points)?;
        let n = points.len();
        let float_exact = !naive && points.iter().all(crate::predicates::on_exact_float_grid);
        // Slot 0 is the infinite vertex; an exact reserve keeps a full vector from doubling.
        points.reserve_exact(1);
        points.insert(0, WeightedPoint::default());
        let by_vertex = points;
        let mut t = RegularTriangulation {
            status: vec![SiteStatus::Hidden; n],
            dimension: -1,
            hull: Hull::with_vertices(n + 1),
            by_vertex,
            input_of: std::iter::once(u32::MAX).chain(0..n as u32).collect(),
            vertex_of: (1..=n as u32).collect(),
            chain: Vec::new(),
            hint: NO_FACE,
            float_exact,
            static_bound: None,
            walk_seed: 0x9e37_79b9_7f4a_7c15,
            stats: BuildStats::default(),
            naive,
        };
        t.rebuild((0..n as u32).collect());
        Ok(t)
    }

    /// Orientation for building: exact, or plain float in naive mode.
    fn build_orient(&self, a: &Point2, b: &Point2, c: &Point2) -> Sign {
        if self.naive {
            crate::predicates::naive::orient2d(a, b, c)
        } else {
            orient2d(a, b, c)
        }
    }

    /// Adds one point and returns its index.
    ///
    /// # Errors
    /// [`InputError`] if the point is outside the input domain; the triangulation is then
    /// unchanged.
    pub fn insert(&mut self, p: WeightedPoint) -> Result<usize, InputError> {
        let i = self.vertex_of.len();
        domain::validate_weighted(i, &p)?;
        self.float_exact &= crate::predicates::on_exact_float_grid(&p);
        // A new point can widen the spans: drop the static bound (the filters still run).
        self.static_bound = None;
        self.vertex_of.push(self.by_vertex.len() as u32);
        self.by_vertex.push(p);
        self.input_of.push(i as u32);
        self.status.push(SiteStatus::Hidden);
        self.hull.reserve_vertices(self.by_vertex.len());
        if self.dimension == 2 {
            self.insert_2d(self.vid(i as u32));
        } else {
            let mut ids: Vec<u32> = (0..i as u32)
                .filter(|&k| self.status[k as usize] == SiteStatus::Vertex)
                .collect();
            ids.push(i as u32);
            self.rebuild(ids);
        }
        Ok(i)
    }

    /// Builds from scratch over `ids`; sites not in `ids` keep their status.
    fn rebuild(&mut self, ids: Vec<u32>) {
        self.chain.clear();
        self.hint = NO_FACE;
        if ids.is_empty() {
            self.dimension = -1;
            return;
        }
        // Seeds: the first point, the first at another position, the first off their line.
        // Duplicates elsewhere are resolved during insertion (the walk finds them).
        let count = ids.len();
        let slots: Vec<u32> = ids.iter().map(|&i| self.vertex_of[i as usize]).collect();
        drop(ids);
        let order: Vec<u32> = brio_order(&self.by_vertex, &slots)
            .into_iter()
            .map(|v| self.input_of[v as usize])
            .collect();
        drop(slots);
        let a = order[0];
        let pa = self.site(a as usize).position();
        let at = |i: u32| self.site(i as usize).position();
        let seeds = order.iter().position(|&b| at(b) != pa).and_then(|kb| {
            let b = order[kb];
            let pb = at(b);
            order[kb + 1..]
                .iter()
                .position(|&c| !self.build_orient(&pa, &pb, &at(c)).is_zero())
                .map(|kc| (kb, kb + 1 + kc))
        });
        let Some((kb, kc)) = seeds else {
            // Dimension 0 or 1: deduplicate, then a chain along the line.
            let reps = self.dedupe(&order);
            if reps.len() == 1 {
                self.dimension = 0;
                self.status[reps[0] as usize] = SiteStatus::Vertex;
                self.chain.push(reps[0]);
            } else {
                self.build_1d(&reps);
            }
            return;
        };
        let (b, c) = (order[kb], order[kc]);
        let (pb, pc) = (at(b), at(c));
        let (b, c) = if self.build_orient(&pa, &pb, &pc) == Sign::Positive {
            (b, c)
        } else {
            (c, b)
        };
        // Renumber: the three seeds, the rest of `ids` in insertion order, then the sites
        // outside `ids`, so that vertex ids follow insertion order and points used
        // together sit together in memory.
        let mut taking = vec![false; self.vertex_of.len()];
        let mut new_input_of = Vec::with_capacity(self.by_vertex.len());
        new_input_of.push(u32::MAX);
        for &i in [a, b, c].iter().chain(
            order
                .iter()
                .enumerate()
                .filter(|&(k, _)| k != 0 && k != kb && k != kc)
                .map(|(_, i)| i),
        ) {
            taking[i as usize] = true;
            new_input_of.push(i);
        }
        drop(order);
        let inserted = new_input_of.len() - 1;
        new_input_of.extend((0..self.vertex_of.len() as u32).filter(|&i| !taking[i as usize]));
        drop(taking);
        let mut new_points = Vec::with_capacity(self.by_vertex.len());
        new_points.push(WeightedPoint::default());
        new_points.extend(new_input_of[1..].iter().map(|&i| *self.site(i as usize)));
        self.by_vertex = new_points;
        self.input_of = new_input_of;
        for (v, &i) in self.input_of.iter().enumerate().skip(1) {
            self.vertex_of[i as usize] = v as u32;
        }
        self.dimension = 2;
        self.static_bound = crate::hull3d::lifted::static_bound_of(&self.by_vertex);
        self.hull.reserve_faces(2 * count + 8);
        self.hull.init_tetrahedron([1, 2, 3, INFINITE]);
        for v in [a, b, c] {
            self.status[v as usize] = SiteStatus::Vertex;
        }
        self.hint = 0;
        self.stats.faces_created += 4;
        for v in 4..=inserted {
            self.insert_2d(v as VertexId);
        }
    }

    /// Marks all but one site per position as duplicates; returns the survivors.
    fn dedupe(&mut self, ids: &[u32]) -> Vec<u32> {
        let (by, vo) = (&self.by_vertex, &self.vertex_of);
        let pts = |i: usize| &by[vo[i] as usize];
        let mut sorted = ids.to_vec();
        sorted.sort_unstable_by(|&i, &j| {
            let (p, q) = (pts(i as usize), pts(j as usize));
            // `+ 0.0` turns -0.0 into 0.0 so that equal positions sort together.
            (p.x + 0.0)
                .total_cmp(&(q.x + 0.0))
                .then((p.y + 0.0).total_cmp(&(q.y + 0.0)))
                .then(q.w.total_cmp(&p.w))
                .then(i.cmp(&j))
        });
        let mut reps = Vec::with_capacity(sorted.len());
        let mut last: Option<u32> = None;
        for &i in &sorted {
            let p = pts(i as usize);
            match last {
                // -0.0 == 0.0 here: positions compare as numbers.
                Some(l) if pts(l as usize).x == p.x && pts(l as usize).y == p.y => {
                    self.status[i as usize] = SiteStatus::Duplicate;
                }
                _ => {
                    reps.push(i);
                    last = Some(i);
                }
            }
        }
        reps.sort_unstable();
        reps
    }

    /// All positions collinear: the lower chain of the lifts along the line.
    fn build_1d(&mut self, reps: &[u32]) {
        let (by, vo) = (&self.by_vertex, &self.vertex_of);
        let pts = |i: usize| &by[vo[i] as usize];
        let mut sorted = reps.to_vec();
        let vertical = pts(sorted[0] as usize).x == pts(sorted[1] as usize).x;
        sorted.sort_unstable_by(|&i, &j| {
            let (p, q) = (pts(i as usize), pts(j as usize));
            if vertical {
                p.y.total_cmp(&q.y)
            } else {
                p.x.total_cmp(&q.x)
            }
        });
        let mut chain: Vec<u32> = Vec::with_capacity(sorted.len());
        for &p in &sorted {
            while chain.len() >= 2 {
                let (a, b) = (chain[chain.len() - 2], chain[chain.len() - 1]);
                let s = perturbed::power_test_collinear(
                    [pts(a as usize), pts(p as usize), pts(b as usize)],
                    [a as usize, p as usize, b as usize],
                );
                if s == Sign::Negative {
                    chain.pop();
                    self.status[b as usize] = SiteStatus::Hidden;
                } else {
                    break;
                }
            }
            chain.push(p);
            self.status[p as usize] = SiteStatus::Vertex;
        }
        self.dimension = 1;
        self.chain = chain;
    }

    fn oracle(&self) -> LiftedOracle<'_> {
        LiftedOracle::new(
            &self.by_vertex,
            &self.input_of,
            self.float_exact,
            self.static_bound,
        )
    }

    /// Input site `i`.
    #[inline]
    fn site(&self, i: usize) -> &WeightedPoint {
        &self.by_vertex[self.vertex_of[i] as usize]
    }

    /// Input index of a finite vertex id.
    #[inline]
    fn idx(&self, v: VertexId) -> usize {
        self.input_of[v as usize] as usize
    }

    /// Vertex id of an input index that has one.
    #[inline]
    fn vid(&self, i: u32) -> VertexId {
        self.vertex_of[i as usize]
    }

    /// Inserts vertex id `p` into the 2D structure. Works by vertex id, so that the build
    /// reads the per-vertex arrays in order.
    fn insert_2d(&mut self, p: VertexId) {
        let i = self.input_of[p as usize];
        let q = self.pos(p);
        let (mut seed, mut steps) = (self.walk_seed, self.stats.walk_steps);
        let walked = self.walk(&q, self.hint, &mut seed, &mut steps);
        (self.walk_seed, self.stats.walk_steps) = (seed, steps);
        let seed = match walked {
            Walk::Outside(g) => g,
            Walk::Face(f) => {
                let visible = if self.naive {
                    let naive = NaiveLiftedOracle {
                        points: &self.by_vertex,
                    };
                    naive.visible(self.hull.face(f), p)
                } else {
                    self.oracle().visible(self.hull.face(f), p)
                };
                if visible {
                    f
                } else {
                    self.status[i as usize] = SiteStatus::Hidden;
                    return;
                }
            }
            Walk::Vertex(f, v) => {
                let heavier = perturbed::heavier(
                    &self.by_vertex[p as usize],
                    i as usize,
                    self.site(self.idx(v)),
                    self.idx(v),
                );
                if heavier != Sign::Positive {
                    self.status[i as usize] = SiteStatus::Duplicate;
                    return;
                }
                let old = self.idx(v);
                self.status[old] = SiteStatus::Duplicate;
                f
            }
        };
        let oracle = LiftedOracle::new(
            &self.by_vertex,
            &self.input_of,
            self.float_exact,
            self.static_bound,
        );
        let ins = if self.naive {
            let naive = NaiveLiftedOracle {
                points: &self.by_vertex,
            };
            self.hull.insert(&naive, p, seed)
        } else {
            self.hull.insert(&oracle, p, seed)
        };
        for v in ins.swallowed {
            debug_assert_ne!(v, INFINITE, "the infinite vertex cannot be hidden (bug)");
            let old = self.idx(v);
            if self.status[old] == SiteStatus::Vertex {
                self.status[old] = SiteStatus::Hidden;
            }
        }
        self.status[i as usize] = SiteStatus::Vertex;
        self.hint = ins.new_face;
        self.stats.faces_created += 1;
    }

    #[inline]
    fn pos(&self, v: VertexId) -> Point2 {
        self.by_vertex[v as usize].position()
    }

    /// Visibility walk towards `q` from `start`, with exact orientations. `seed` is the
    /// random state choosing the first edge to test, `steps` counts visited triangles;
    /// both live outside so that walking needs only `&self`.
    fn walk(&self, q: &Point2, start: FaceId, seed: &mut u64, steps_total: &mut u64) -> Walk {
        self.walk_with(q, start, self.naive, seed, steps_total)
    }

    /// [`Self::walk`] with naive (float, capped) or exact orientations.
    fn walk_with(
        &self,
        q: &Point2,
        start: FaceId,
        naive: bool,
        seed: &mut u64,
        steps_total: &mut u64,
    ) -> Walk {
        let mut next_random = || {
            // xorshift64*: a cheap, deterministic choice of the first edge to test.
            let mut x = *seed;
            x ^= x >> 12;
            x ^= x << 25;
            x ^= x >> 27;
            *seed = x;
            x.wrapping_mul(0x2545_f491_4f6c_dd1d)
        };
        // Plain float orientations are exact when q and every site are on the small grid.
        let fast = naive
            || self.float_exact
                && crate::predicates::on_exact_float_grid(&WeightedPoint::new(q.x, q.y, 0.0));
        let orient = |a: &Point2, b: &Point2, c: &Point2| {
            if fast {
                crate::predicates::naive::orient2d(a, b, c)
            } else {
                orient2d(a, b, c)
            }
        };
        let mut f = if start == NO_FACE || !self.hull.is_alive(start) {
            self.hull
                .live_faces()
                .next()
                .expect("a 2D triangulation has faces")
        } else {
            start
        };
        if let Some(k) = self.hull.face(f).iter().position(|&v| v == INFINITE) {
            f = self.hull.neighbours(f)[k];
        }
        let mut came_from = NO_FACE;
        let mut steps = 0u64;
        'walk: loop {
            *steps_total += 1;
            steps += 1;
            if naive && steps > NAIVE_WALK_CAP {
                panic!("{NAIVE_WALK_CAP_MESSAGE}");
            }
            let v = self.hull.face(f);
            let adj = self.hull.neighbours(f);
            let r = (next_random() % 3) as usize;
            let mut zeros = [false; 3];
            for k in 0..3 {
                let i = (r + k) % 3;
                if adj[i] == came_from {
                    continue;
                }
                let s = orient(&self.pos(v[(i + 1) % 3]), &self.pos(v[(i + 2) % 3]), q);
                match s {
                    Sign::Negative => {
                        let g = adj[i];
                        if self.hull.face(g).contains(&INFINITE) {
                            return Walk::Outside(g);
                        }
                        came_from = f;
                        f = g;
                        continue 'walk;
                    }
                    Sign::Zero => zeros[i] = true,
                    Sign::Positive => {}
                }
            }
            // Inside or on the boundary. The edge we came through was not tested: q is
            // on its inner side or on it, so test it for zero only.
            if let Some(i) = (0..3).find(|&i| adj[i] == came_from) {
                zeros[i] =
                    orient(&self.pos(v[(i + 1) % 3]), &self.pos(v[(i + 2) % 3]), q).is_zero();
            }
            let nz = zeros.iter().filter(|&&z| z).count();
            if nz >= 2 {
                let k = (0..3).find(|&k| !zeros[k]).expect("two zeros leave one");
                return Walk::Vertex(f, v[k]);
            }
            return Walk::Face(f);
        }
    }

    /// The dimension of the triangulation: 2, 1 (all vertices collinear), 0 (one vertex),
    /// or -1 (no points).
    pub fn dimension(&self) -> i32 {
        self.dimension
    }

    /// Number of input sites (vertices, hidden and duplicates).
    pub fn num_sites(&self) -> usize {
        self.vertex_of.len()
    }

    /// Input site `i` (a copy).
    pub fn site_point(&self, i: usize) -> WeightedPoint {
        *self.site(i)
    }

    /// The input sites, in input order.
    pub fn sites(&self) -> Vec<WeightedPoint> {
        (0..self.vertex_of.len()).map(|i| *self.site(i)).collect()
    }

    /// Whether site `i` is a vertex (not hidden, not a duplicate).
    pub fn is_vertex(&self, i: usize) -> bool {
        self.status[i] == SiteStatus::Vertex
    }

    /// What became of site `i`.
    pub fn status(&self, i: usize) -> SiteStatus {
        self.status[i]
    }

    /// Indices of the vertices, ascending.
    pub fn vertices(&self) -> Vec<usize> {
        (0..self.vertex_of.len())
            .filter(|&i| self.status[i] == SiteStatus::Vertex)
            .collect()
    }

    /// Indices of hidden sites and duplicates, ascending.
    pub fn hidden(&self) -> Vec<usize> {
        (0..self.vertex_of.len())
            .filter(|&i| self.status[i] != SiteStatus::Vertex)
            .collect()
    }

    /// The finite triangles, counterclockwise (empty below dimension 2).
    pub fn triangles(&self) -> Vec<[usize; 3]> {
        self.triangle_iter().collect()
    }

    /// [`Self::triangles`] without collecting them.
    pub fn triangle_iter(&self) -> impl Iterator<Item = [usize; 3]> + '_ {
        let finite = self.dimension >= 2;
        self.hull
            .live_faces()
            .filter(move |_| finite)
            .map(|f| self.hull.face(f))
            .filter(|v| !v.contains(&INFINITE))
            .map(|v| v.map(|x| self.idx(x)))
    }

    /// Number of finite triangles (0 below dimension 2).
    pub fn num_triangles(&self) -> usize {
        if self.dimension < 2 {
            return 0;
        }
        self.hull
            .live_faces()
            .filter(|&f| !self.hull.face(f).contains(&INFINITE))
            .count()
    }

    /// The finite triangles as input indices, counterclockwise with the smallest index
    /// first, sorted: the canonical faces of [`Self::triangles`] in 12 bytes each. Consumes
    /// the triangulation and frees the points first, so that at a million points this
    /// stays below the memory the build itself needed.
    pub fn into_sorted_triangles(mut self) -> Vec<[u32; 3]> {
        if self.dimension < 2 {
            return Vec::new();
        }
        self.by_vertex = Vec::new();
        self.vertex_of = Vec::new();
        self.status = Vec::new();
        self.hull.vertex_face = Vec::new();
        self.hull.shrink_scratch();
        let mut out = Vec::with_capacity(self.num_triangles());
        for f in self.hull.live_faces() {
            let v = self.hull.face(f);
            if v.contains(&INFINITE) {
                continue;
            }
            let [a, b, c] = v.map(|x| self.input_of[x as usize]);
            out.push(if a < b && a < c {
                [a, b, c]
            } else if b < c {
                [b, c, a]
            } else {
                [c, a, b]
            });
        }
        drop(self);
        // The faces are distinct, so any sort gives the same order: sort on every core.
        out.par_sort_unstable();
        out
    }

    /// The edges of the triangulation as index pairs `(i, j)` with `i < j`, sorted.
    pub fn edges(&self) -> Vec<(usize, usize)> {
        let mut out: Vec<(usize, usize)> = match self.dimension {
            2 => self
                .hull
                .live_faces()
                .flat_map(|f| {
                    let v = self.hull.face(f);
                    (0..3).map(move |i| (v[i], v[(i + 1) % 3]))
                })
                .filter(|&(a, b)| a != INFINITE && b != INFINITE && a < b)
                .map(|(a, b)| (self.idx(a), self.idx(b)))
                .collect(),
            1 => self
                .chain
                .windows(2)
                .map(|w| (w[0].min(w[1]) as usize, w[0].max(w[1]) as usize))
                .collect(),
            _ => Vec::new(),
        };
        out.sort_unstable();
        out
    }

    /// The vertices adjacent to vertex `i` (counterclockwise in dimension 2, the infinite
    /// vertex omitted); empty for hidden sites.
    pub fn vertex_neighbours(&self, i: usize) -> Vec<usize> {
        if self.status[i] != SiteStatus::Vertex {
            return Vec::new();
        }
        match self.dimension {
            2 => self
                .star(self.vid(i as u32))
                .into_iter()
                .map(|f| {
                    let v = self.hull.face(f);
                    let k = v.iter().position(|&x| x == self.vid(i as u32)).unwrap();
                    v[(k + 1) % 3]
                })
                .filter(|&v| v != INFINITE)
                .map(|x| self.idx(x))
                .collect(),
            1 => {
                let k = self.chain.iter().position(|&c| c as usize == i).unwrap();
                let mut n = Vec::new();
                if k > 0 {
                    n.push(self.chain[k - 1] as usize);
                }
                if k + 1 < self.chain.len() {
                    n.push(self.chain[k + 1] as usize);
                }
                n
            }
            _ => Vec::new(),
        }
    }

    /// Every vertex's neighbours and every finite face's power centre, read in one pass
    /// over the mesh (in vertex-id order, which follows the spatial insertion order).
    pub(crate) fn stars(&self) -> Stars<'_> {
        let nv = self.by_vertex.len();
        let mut stars = Stars {
            t: self,
            start: Vec::with_capacity(nv + 1),
            nb: Vec::with_capacity(if self.dimension == 2 { 6 * nv } else { 2 * nv }),
            face: Vec::new(),
            bounded: vec![false; nv],
            centres: Vec::new(),
        };
        stars.start.push(0);
        if self.dimension < 2 {
            // Slot 0 (the infinite vertex) stays empty, like every non-vertex.
            stars.start.push(0);
            for v in 1..nv {
                let i = self.idx(v as VertexId);
                stars.nb.extend(
                    self.vertex_neighbours(i)
                        .into_iter()
                        .map(|j| self.vertex_of[j]),
                );
                stars.start.push(stars.nb.len() as u32);
            }
            return stars;
        }
        stars.face.reserve(6 * nv);
        stars.start.push(0);
        for v in 1..nv as VertexId {
            if self.status[self.idx(v)] == SiteStatus::Vertex {
                let mut bounded = true;
                let first = self.hull.vertex_face(v);
                let mut f = first;
                loop {
                    let w = self.hull.face(f);
                    let k = w.iter().position(|&x| x == v).expect("star face holds v");
                    let next = w[(k + 1) % 3];
                    if next == INFINITE {
                        bounded = false;
                    } else {
                        stars.nb.push(next);
                        stars.face.push(f);
                    }
                    f = self.hull.neighbours(f)[(k + 1) % 3];
                    if f == first {
                        break;
                    }
                }
                stars.bounded[v as usize] = bounded;
            }
            stars.start.push(stars.nb.len() as u32);
        }
        // Each centre once; the formula is symmetric in its arguments, so every cell
        // around a face gets the same point it would compute itself.
        let slots = self.hull.face_slots();
        stars.centres = (0..slots as FaceId)
            .into_par_iter()
            .with_min_len(super::restricted::PARALLEL_CHUNK)
            .map(|f| {
                let w = self.hull.face(f);
                if !self.hull.is_alive(f) || w.contains(&INFINITE) {
                    return Point2::new(f64::NAN, f64::NAN);
                }
                let [a, b, c] = w.map(|x| &self.by_vertex[x as usize]);
                power_center_approx(a, b, c)
            })
            .collect();
        stars
    }

    /// The faces around vertex `v`, counterclockwise.
    pub(crate) fn star(&self, v: VertexId) -> Vec<FaceId> {
        let start = self.hull.vertex_face(v);
        let mut out = Vec::new();
        let mut f = start;
        loop {
            out.push(f);
            let fv = self.hull.face(f);
            let k = fv.iter().position(|&x| x == v).expect("star face holds v");
            // The next face counterclockwise around v shares the edge fv[k+2] -> v, which
            // is opposite fv[k+1].
            f = self.hull.neighbours(f)[(k + 1) % 3];
            if f == start {
                return out;
            }
        }
    }

    /// The faces around vertex site `i`, counterclockwise, each as the pair of its other
    /// two vertices in order (`None` for the infinite vertex). Dimension 2 only.
    pub(crate) fn star_of_site(&self, i: usize) -> Vec<(Option<usize>, Option<usize>)> {
        let v = self.vid(i as u32);
        let site = |x: VertexId| (x != INFINITE).then(|| self.idx(x));
        self.star(v)
            .into_iter()
            .map(|f| {
                let w = self.hull.face(f);
                let k = w.iter().position(|&x| x == v).expect("star face holds v");
                (site(w[(k + 1) % 3]), site(w[(k + 2) % 3]))
            })
            .collect()
    }

    /// The convex hull: vertex indices counterclockwise, collinear hull vertices included.
    pub fn convex_hull(&self) -> Vec<usize> {
        match self.dimension {
            2 => {
                // Each infinite face (.., u, v, INF in rotation) stands on the hull edge
                // v -> u, traversed counterclockwise.
                let mut next = std::collections::HashMap::new();
                for f in self.star(INFINITE) {
                    let v = self.hull.face(f);
                    let k = v.iter().position(|&x| x == INFINITE).unwrap();
                    next.insert(self.idx(v[(k + 2) % 3]), self.idx(v[(k + 1) % 3]));
                }
                let start = *next.keys().min().expect("a 2D hull has edges");
                let mut out = vec![start];
                let mut cur = next[&start];
                while cur != start {
                    out.push(cur);
                    cur = next[&cur];
                }
                out
            }
            1 => vec![
                self.chain[0] as usize,
                self.chain[self.chain.len() - 1] as usize,
            ],
            0 => vec![self.chain[0] as usize],
            _ => Vec::new(),
        }
    }

    /// Locates `q` exactly.
    pub fn locate(&self, q: &Point2) -> Location {
        match self.dimension {
            -1 => Location::Empty,
            0 => {
                let p = self.site(self.chain[0] as usize).position();
                if p == *q {
                    Location::Vertex(self.chain[0] as usize)
                } else {
                    Location::Outside
                }
            }
            1 => self.locate_1d(q),
            // A copy of the random state: locating changes nothing.
            _ => match self.walk(q, self.hint, &mut self.walk_seed.clone(), &mut 0) {
                Walk::Outside(_) => Location::Outside,
                Walk::Vertex(_, v) => Location::Vertex(self.idx(v)),
                Walk::Face(f) => {
                    let v = self.hull.face(f);
                    for i in 0..3 {
                        let (a, b) = (v[(i + 1) % 3], v[(i + 2) % 3]);
                        if orient2d(&self.pos(a), &self.pos(b), q).is_zero() {
                            return Location::Edge(self.idx(a), self.idx(b));
                        }
                    }
                    Location::Triangle(v.map(|x| self.idx(x)))
                }
            },
        }
    }

    fn locate_1d(&self, q: &Point2) -> Location {
        let c = &self.chain;
        let (a, b) = (
            self.site(c[0] as usize).position(),
            self.site(c[c.len() - 1] as usize).position(),
        );
        if !orient2d(&a, &b, q).is_zero() {
            return Location::Outside;
        }
        let vertical = a.x == b.x;
        let t = |p: &Point2| if vertical { p.y } else { p.x };
        let tq = t(q);
        let ts: Vec<f64> = c
            .iter()
            .map(|&i| t(&self.site(i as usize).position()))
            .collect();
        let increasing = ts[0] < ts[ts.len() - 1];
        let k = ts.partition_point(|&x| if increasing { x < tq } else { x > tq });
        if k < ts.len() && ts[k] == tq {
            return Location::Vertex(c[k] as usize);
        }
        if k == 0 || k == ts.len() {
            return Location::Outside;
        }
        Location::Edge(c[k - 1] as usize, c[k] as usize)
    }

    /// Counters of the build so far.
    pub fn stats(&self) -> BuildStats {
        self.stats
    }

    /// The checks of one live face for [`Self::validate_full`]: at most one infinite
    /// vertex, every finite vertex with an incident face on record, a finite face
    /// counterclockwise and every edge with a finite neighbour locally regular (exact
    /// predicates). `None` if it passes.
    fn check_face(&self, f: FaceId) -> Option<String> {
        let v = self.hull.face(f);
        if let Some(message) = self.check_face_vertices(f, v, false) {
            return Some(message);
        }
        if v.contains(&INFINITE) {
            return None;
        }
        for i in 0..3 {
            let g = self.hull.neighbours(f)[i];
            let w = self.hull.face(g);
            if w.contains(&INFINITE) {
                continue;
            }
            if let Some(message) = self.check_edge(v, i, w, false) {
                return Some(message);
            }
        }
        None
    }

    /// The checks of face `f` (vertices `v`) on its own: at most one infinite vertex,
    /// every finite vertex with an incident face on record, counterclockwise if finite.
    /// `grid`: every site is on the grid where plain float predicates are exact
    /// ([`crate::predicates::on_exact_float_grid`]), so they are used.
    #[inline]
    fn check_face_vertices(&self, f: FaceId, v: [VertexId; 3], grid: bool) -> Option<String> {
        if v.iter().filter(|&&x| x == INFINITE).count() > 1 {
            return Some(format!("face {f} has the infinite vertex twice"));
        }
        if let Some(&x) = v
            .iter()
            .find(|&&x| x != INFINITE && self.hull.vertex_face(x) == NO_FACE)
        {
            return Some(format!(
                "site {} is in face {f} but has no face on record",
                self.idx(x)
            ));
        }
        if v.contains(&INFINITE) {
            return None;
        }
        let [a, b, c] = v.map(|x| self.pos(x));
        let o = if grid {
            crate::predicates::naive::orient2d(&a, &b, &c)
        } else {
            orient2d(&a, &b, &c)
        };
        if o != Sign::Positive {
            return Some(format!(
                "triangle {:?} is not counterclockwise",
                v.map(|x| self.idx(x))
            ));
        }
        None
    }

    /// Local regularity of the edge opposite `v[i]` of a finite face with vertices `v`,
    /// whose finite neighbour across it has vertices `w` (exact, unperturbed; `grid` as in
    /// [`Self::check_face_vertices`]).
    #[inline]
    fn check_edge(
        &self,
        v: [VertexId; 3],
        i: usize,
        w: [VertexId; 3],
        grid: bool,
    ) -> Option<String> {
        let Some(k) = (0..3).find(|&k| !v.contains(&w[k])) else {
            return Some(format!("faces {v:?} and {w:?} have the same vertices"));
        };
        let [pa, pb, pc] = v.map(|x| &self.by_vertex[x as usize]);
        let pd = &self.by_vertex[w[k] as usize];
        let s = if grid {
            crate::predicates::naive::power_test(pa, pb, pc, pd)
        } else {
            power_test(pa, pb, pc, pd)
        };
        (s == Sign::Positive).then(|| {
            format!(
                "edge {}-{} is not locally regular",
                self.idx(v[(i + 1) % 3]),
                self.idx(v[(i + 2) % 3])
            )
        })
    }

    /// [`Self::validate`]'s pass over the live faces among `faces`, each edge seen once,
    /// from its face with the smaller id: the face's own checks
    /// ([`Self::check_face_vertices`]), its links (a live neighbour across each edge whose
    /// link comes back across the same edge reversed, as in [`Hull::check_topology`]),
    /// and the local regularity of the edges the build did not prove (see
    /// [`Self::validate`]). Returns the number of live faces, of links checked both
    /// ways (from the face with the smaller id), and of vertices (the infinite one too)
    /// whose face record is the face being looked at, or the first failure.
    fn check_faces_once(&self, faces: Range<usize>) -> Result<(usize, usize, usize), String> {
        // The faces are read in slot order, but their vertices, vertex records and
        // neighbours lie all over memory. Each batch first gathers them, in loops whose
        // loads are independent of one another (many cache misses in flight at once),
        // then runs the checks face by face, in face order, on the copies.
        const BATCH: usize = 64;
        let recs = &self.hull.faces;
        let slots = recs.len();
        // Kept up to date by every insertion; only this trusting check relies on it.
        let grid = self.float_exact;
        let no_record = FaceRecord {
            v: [INFINITE; 3],
            n: [NO_FACE; 3],
        };
        let mut ids = [0 as FaceId; BATCH];
        let mut records = [[NO_FACE; 3]; BATCH];
        let mut sites = [[WeightedPoint::default(); 3]; BATCH];
        let mut beyond = [[no_record; 3]; BATCH];
        let mut opposite = [[WeightedPoint::default(); 3]; BATCH];
        let (mut live, mut pairs, mut held) = (0, 0, 0);
        let mut first = faces.start;
        while first < faces.end {
            let last = faces.end.min(first + BATCH);
            let mut m = 0;
            for f in first..last {
                if self.hull.is_alive(f as FaceId) {
                    ids[m] = f as FaceId;
                    m += 1;
                }
            }
            first = last;
            for j in 0..m {
                let f = ids[j];
                let r = &recs[f as usize];
                for i in 0..3 {
                    let x = r.v[i] as usize;
                    records[j][i] = self.hull.vertex_face[x];
                    sites[j][i] = self.by_vertex[x];
                    // Only the neighbours with larger ids are read below; in place of the
                    // others, the face itself (no branch, no miss).
                    let g = r.n[i].max(f);
                    beyond[j][i] = recs.get(g as usize).copied().unwrap_or(no_record);
                }
            }
            for j in 0..m {
                let v = recs[ids[j] as usize].v;
                for i in 0..3 {
                    // The vertex of the face beyond that is not on the shared edge (if the
                    // link is right: checked below before it is used), read only for an
                    // edge that is tested below (else vertex 0, no miss).
                    let w = beyond[j][i].v;
                    let (a, b) = (v[(i + 1) % 3], v[(i + 2) % 3]);
                    let newest = v[0].max(v[1]).max(v[2]).max(w[0]).max(w[1]).max(w[2]);
                    let x = w[0]
                        .wrapping_add(w[1])
                        .wrapping_add(w[2])
                        .wrapping_sub(a)
                        .wrapping_sub(b);
                    let x = if newest == a || newest == b { x } else { 0 };
                    opposite[j][i] = self.by_vertex.get(x as usize).copied().unwrap_or_default();
                }
            }
            for j in 0..m {
                let f = ids[j];
                live += 1;
                let v = recs[f as usize].v;
                if v[0] == v[1] || v[1] == v[2] || v[0] == v[2] {
                    return Err(format!("face {f} repeats a vertex: {v:?}"));
                }
                held += records[j].iter().filter(|&&r| r == f).count();
                // As check_face_vertices, on the gathered records and sites.
                if v.iter().filter(|&&x| x == INFINITE).count() > 1 {
                    return Err(format!("face {f} has the infinite vertex twice"));
                }
                if let Some(i) = (0..3).find(|&i| v[i] != INFINITE && records[j][i] == NO_FACE) {
                    return Err(format!(
                        "site {} is in face {f} but has no face on record",
                        self.idx(v[i])
                    ));
                }
                let infinite = v.contains(&INFINITE);
                let [pa, pb, pc] = &sites[j];
                if !infinite {
                    let (a, b, c) = (pa.position(), pb.position(), pc.position());
                    let o = if grid {
                        crate::predicates::naive::orient2d(&a, &b, &c)
                    } else {
                        orient2d(&a, &b, &c)
                    };
                    if o != Sign::Positive {
                        return Err(format!(
                            "triangle {:?} is not counterclockwise",
                            v.map(|x| self.idx(x))
                        ));
                    }
                }
                let n = recs[f as usize].n;
                for i in 0..3 {
                    let g = n[i];
                    if g as usize >= slots {
                        return Err(format!("face {f} has a dead neighbour {g}"));
                    }
                    if g < f {
                        // Seen from g, which counts it if it comes back here.
                        continue;
                    }
                    let rg = &beyond[j][i];
                    if !self.hull.is_alive(g) {
                        return Err(format!("face {f} has a dead neighbour {g}"));
                    }
                    let (a, b) = (v[(i + 1) % 3], v[(i + 2) % 3]);
                    let w = rg.v;
                    match (0..3).find(|&k| w[(k + 1) % 3] == b && w[(k + 2) % 3] == a) {
                        Some(k) if rg.n[k] == f => pairs += 1,
                        _ => return Err(format!("edge {a}-{b} of face {f} has no twin in {g}")),
                    }
                    if infinite || w.contains(&INFINITE) {
                        continue;
                    }
                    // Proven by the build unless the newest of the four vertices is on the
                    // edge.
                    let newest = v[0].max(v[1]).max(v[2]).max(w[0]).max(w[1]).max(w[2]);
                    if newest != a && newest != b {
                        continue;
                    }
                    // As check_edge, with the gathered sites.
                    let Some(k) = (0..3).find(|&k| !v.contains(&w[k])) else {
                        return Err(format!("faces {v:?} and {w:?} have the same vertices"));
                    };
                    debug_assert_eq!(opposite[j][i], self.by_vertex[w[k] as usize]);
                    let pd = &opposite[j][i];
                    let s = if grid {
                        crate::predicates::naive::power_test(pa, pb, pc, pd)
                    } else {
                        power_test(pa, pb, pc, pd)
                    };
                    if s == Sign::Positive {
                        return Err(format!(
                            "edge {}-{} is not locally regular",
                            self.idx(a),
                            self.idx(b)
                        ));
                    }
                }
            }
        }
        Ok((live, pairs, held))
    }

    /// Checks the result with exact, unperturbed predicates: mesh topology and Euler's
    /// formula, counterclockwise triangles, every interior edge locally regular, a convex
    /// hull, every vertex's status, and every hidden site redundant (its lift on or above
    /// the triangulation's lifted surface). Runs on every core.
    ///
    /// What the build already proved is not tested again. After an exact build (not
    /// [`Self::new_naive`]) an interior edge between faces `f` and `g` is locally regular
    /// when the newest of their four vertices is not on the edge:
    /// - faces are only made by [`Hull::insert`] (and the first four by
    ///   [`Hull::init_tetrahedron`], of which one is finite), their vertices never change,
    ///   and vertex ids follow insertion order, so a face's newest vertex is the point
    ///   whose insertion made it, and a face made later holds no vertex newer than its
    ///   own newest;
    /// - two faces become neighbours only when the younger one, say `g`, is made, by the
    ///   insertion of its newest vertex `p`: either across the edge opposite `p`, and then
    ///   the older face was the horizon face beyond it, found not visible from `p` by the
    ///   exact, perturbed power test of `p` against it ([`Hull::insert`]'s search tests
    ///   every face next to the removed region); or across an edge through `p`, and then
    ///   both are new faces of that insertion (siblings), tested by nothing;
    /// - a perturbed sign is the exact sign whenever the exact one is not zero, so "not
    ///   visible" means the unperturbed test of `p` against the older face is not
    ///   positive: the very test below, of the same four points in the same order;
    /// - so the edge was proven when the newest vertex of the younger face (the newest of
    ///   all four) is the apex of one of the two faces. When it is on the edge, the two
    ///   faces are siblings that still meet, and the edge is tested, from one side: the
    ///   test from the other side is the same 4x4 lifted determinant with its rows in an
    ///   even permutation, so it has the same sign.
    ///
    /// The links between faces are what this argument reads, so they are checked in
    /// full, in the same pass (each link both ways, from the face with the smaller id,
    /// and all `3F / 2` of them); so are the orientations, the vertices' face records,
    /// Euler's formula, the statuses, the convex hull and the hidden sites. The records
    /// are checked as in [`Hull::check_topology`], but counted: the face pass counts the
    /// vertices whose record is the face at hand, and one pass in vertex-id order counts
    /// the vertices with a record and compares every site's status with it; every record
    /// names a live face holding its vertex exactly when the two counts agree. The naive
    /// build, which proves nothing, and [`Self::validate_full`] test every edge from both
    /// sides.
    ///
    /// The face pass reads each batch of faces' vertices, records and neighbours into
    /// local copies first (independent loads, many cache misses in flight at once), then
    /// checks the batch in face order; it runs on every core, and a failure is reported
    /// for the first failing face in face order, as a sequential check would.
    ///
    /// What is not checked again is a predicate's value the build relied on: the check
    /// finds any wrong mesh the code could make from right predicate values (a missed
    /// horizon face, a bad link, a lost vertex), but not points changed after the build.
    pub fn validate(&self) -> Result<(), ValidationError> {
        self.validate_with(!self.naive)
    }

    /// [`Self::validate`] trusting nothing the build did: every interior edge is tested,
    /// from both sides. For tests that change a triangulation after its build, and for
    /// measuring what the trust saves.
    #[doc(hidden)]
    pub fn validate_full(&self) -> Result<(), ValidationError> {
        self.validate_with(false)
    }

    fn validate_with(&self, trust_build: bool) -> Result<(), ValidationError> {
        let err = |s: String| Err(ValidationError(s));
        let n = self.vertex_of.len();
        match self.dimension {
            -1 => {
                if n > 0 && self.status.contains(&SiteStatus::Vertex) {
                    return err("dimension -1 with vertices".into());
                }
                if n > 0 {
                    return err("dimension -1 but there are sites".into());
                }
                return Ok(());
            }
            0 => {
                let v = self.chain[0] as usize;
                for i in 0..n {
                    if i != v && self.status[i] == SiteStatus::Vertex {
                        return err(format!("dimension 0 but site {i} is a vertex too"));
                    }
                    let (p, q) = (self.site(i), self.site(v));
                    if (p.x, p.y) != (q.x, q.y) || p.w > q.w {
                        return err(format!("site {i} is not a lighter copy of vertex {v}"));
                    }
                }
                return Ok(());
            }
            1 => return self.validate_1d(),
            _ => {}
        }
        // Each face's checks are independent: spread over the cores, reporting the first
        // failing face in face order (the same message as a sequential check).
        let faces = self.hull.face_slots();
        if trust_build {
            // One pass, each edge seen once: links, orientations, unproven edges. Links
            // checked both ways from the smaller face, 3F / 2 of them, are all the links:
            // no face has a link that does not come back.
            let chunks: Vec<Result<(usize, usize, usize), String>> = (0..faces
                .div_ceil(VALIDATE_CHUNK))
                .into_par_iter()
                .map(|c| {
                    let start = c * VALIDATE_CHUNK;
                    self.check_faces_once(start..faces.min(start + VALIDATE_CHUNK))
                })
                .collect();
            let (mut live, mut pairs, mut held) = (0, 0, 0);
            for chunk in chunks {
                let (l, p, h) = chunk.map_err(ValidationError)?;
                live += l;
                pairs += p;
                held += h;
            }
            if 2 * pairs != 3 * live {
                return err(format!(
                    "{live} faces but {pairs} links checked both ways, not {}",
                    3 * live / 2
                ));
            }
            // The vertex records and statuses in one pass in vertex-id order (memory in
            // sequence): the vertices with a record, and whether some site's status
            // disagrees with its record. Each vertex whose record is a live face holding
            // it was counted once in `held` (faces repeat no vertex), so `held` equal to
            // the number of records means every record is such a face; if not, or if a
            // status is wrong, the full checks below name the first culprit.
            let records = &self.hull.vertex_face;
            let (recorded, wrong) = (0..records.len().div_ceil(VALIDATE_CHUNK))
                .into_par_iter()
                .map(|c| {
                    let range = c * VALIDATE_CHUNK..records.len().min((c + 1) * VALIDATE_CHUNK);
                    let (mut recorded, mut wrong) = (0, false);
                    for v in range {
                        let seen = records[v] != NO_FACE;
                        recorded += usize::from(seen);
                        if v != INFINITE as usize {
                            let i = self.input_of[v] as usize;
                            wrong |= (self.status[i] == SiteStatus::Vertex) != seen;
                        }
                    }
                    (recorded, wrong)
                })
                .reduce(|| (0, false), |a, b| (a.0 + b.0, a.1 | b.1));
            if held != recorded {
                self.hull
                    .check_vertex_records(live)
                    .map_err(ValidationError)?;
                return err(format!(
                    "{recorded} vertex records but {held} point at a live face holding their vertex"
                ));
            }
            self.hull
                .check_euler(recorded, live)
                .map_err(ValidationError)?;
            if wrong {
                self.check_statuses()?;
                return err("a site's status disagrees with its vertex record".into());
            }
        } else {
            self.hull.check_topology().map_err(ValidationError)?;
            let first_failure = (0..faces)
                .into_par_iter()
                .with_min_len(VALIDATE_CHUNK)
                .filter(|&f| self.hull.is_alive(f as FaceId))
                .map(|f| self.check_face(f as FaceId))
                .find_first(Option::is_some)
                .flatten();
            if let Some(message) = first_failure {
                return err(message);
            }
            self.check_statuses()?;
        }
        // Convex hull: left turns, and collinear hull vertices not above their chord.
        let hull = self.convex_hull();
        let h = hull.len();
        for k in 0..h {
            let (a, b, c) = (hull[k], hull[(k + 1) % h], hull[(k + 2) % h]);
            let (pa, pb, pc) = (self.site(a), self.site(b), self.site(c));
            match orient2d(&pa.position(), &pb.position(), &pc.position()) {
                Sign::Negative => return err(format!("hull turns right at {b}")),
                Sign::Zero => {
                    if power_test_collinear(pa, pc, pb) == Sign::Negative {
                        return err(format!("hull vertex {b} lies above its chord"));
                    }
                }
                Sign::Positive => {}
            }
        }
        // Hidden sites are redundant, each walked to from its own start with its own
        // random state (any face holding the site decides): the first failing site in
        // input order is reported, whatever the thread count.
        // The check stays exact even for a naive build.
        let hidden_failure = (0..n)
            .into_par_iter()
            .with_min_len(VALIDATE_CHUNK)
            .filter(|&i| self.status[i] != SiteStatus::Vertex)
            .map(|i| self.check_hidden(i))
            .find_first(Option::is_some)
            .flatten();
        if let Some(message) = hidden_failure {
            return err(message);
        }
        Ok(())
    }

    /// Every site's status against its vertex record, in input order: a site is in the
    /// mesh exactly when it has an incident face on record (the topology checks proved
    /// every record holds its vertex, the face checks that every vertex of a face has a
    /// record). Reports the first wrong site.
    fn check_statuses(&self) -> Result<(), ValidationError> {
        let wrong_status = (0..self.vertex_of.len())
            .into_par_iter()
            .with_min_len(VALIDATE_CHUNK)
            .find_first(|&i| {
                let seen = self.hull.vertex_face(self.vertex_of[i]) != NO_FACE;
                (self.status[i] == SiteStatus::Vertex) != seen
            });
        if let Some(i) = wrong_status {
            let seen = self.hull.vertex_face(self.vertex_of[i]) != NO_FACE;
            return Err(ValidationError(format!(
                "site {i} is {:?} but {} in the mesh",
                self.status[i],
                if seen { "appears" } else { "does not appear" }
            )));
        }
        Ok(())
    }

    /// [`Self::validate`]'s check of hidden site `i`: inside the hull, its lift on or above
    /// the lifted surface (or no heavier than the vertex at its position).
    fn check_hidden(&self, i: usize) -> Option<String> {
        let p = *self.site(i);
        // Start next to the vertex inserted just before it: close in space (BRIO).
        let v = self.vid(i as u32) as usize;
        let start = (1..v)
            .rev()
            .chain(v + 1..self.by_vertex.len())
            .map(|u| self.hull.vertex_face(u as VertexId))
            .find(|&f| f != NO_FACE)
            .unwrap_or(self.hint);
        let mut seed = self.walk_seed ^ (i as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
        match self.walk_with(&p.position(), start, false, &mut seed, &mut 0) {
            Walk::Outside(_) => Some(format!("hidden site {i} is outside the hull")),
            Walk::Vertex(_, v) => (self.site(self.idx(v)).w < p.w)
                .then(|| format!("site {i} is heavier than the vertex at its position")),
            Walk::Face(f) => {
                let [a, b, c] = self.hull.face(f).map(|x| self.site(self.idx(x)));
                (power_test(a, b, c, &p) == Sign::Positive)
                    .then(|| format!("hidden site {i} is below the lifted surface"))
            }
        }
    }

    fn validate_1d(&self) -> Result<(), ValidationError> {
        let err = |s: String| Err(ValidationError(s));
        let c = &self.chain;
        if c.len() < 2 {
            return err("dimension 1 with fewer than two vertices".into());
        }
        let (a, b) = (
            self.site(c[0] as usize).position(),
            self.site(c[c.len() - 1] as usize).position(),
        );
        for i in 0..self.vertex_of.len() {
            if !orient2d(&a, &b, &self.site(i).position()).is_zero() {
                return err(format!("dimension 1 but site {i} is off the line"));
            }
        }
        for w in c.windows(3) {
            let [pa, pb, pc] = [w[0], w[1], w[2]].map(|k| self.site(k as usize));
            if power_test_collinear(pa, pc, pb) == Sign::Negative {
                return err(format!("chain vertex {} lies above its chord", w[1]));
            }
        }
        for i in 0..self.vertex_of.len() {
            let on_chain = c.contains(&(i as u32));
            if on_chain != (self.status[i] == SiteStatus::Vertex) {
                return err(format!("site {i} status disagrees with the chain"));
            }
            if on_chain {
                continue;
            }
            let p = self.site(i);
            match self.locate_1d(&p.position()) {
                Location::Vertex(v) => {
                    if self.site(v).w < p.w {
                        return err(format!(
                            "site {i} is heavier than the vertex at its position"
                        ));
                    }
                }
                Location::Edge(u, v) => {
                    if power_test_collinear(self.site(u), self.site(v), p) == Sign::Positive {
                        return err(format!("hidden site {i} is below the lifted chain"));
                    }
                }
                _ => return err(format!("hidden site {i} is outside the chain")),
            }
        }
        Ok(())
    }
}

/// Where a walk ended.
enum Walk {
    /// An infinite face that the point sees strictly.
    Outside(FaceId),
    /// A finite face holding the point (inside or on its boundary).
    Face(FaceId),
    /// A finite face with a vertex at the point's position.
    Vertex(FaceId, VertexId),
}

#[cfg(test)]
mod validate_tests {
    use super::*;

    /// A site made much lighter after the build should be hidden: the mesh that still
    /// holds it has edges that are not locally regular, and the parallel check finds
    /// them, with the message of the first failing face.
    #[test]
    fn validate_finds_a_corrupted_weight() {
        let pts: Vec<WeightedPoint> = (0..400)
            .map(|k| {
                let (i, j) = ((k % 20) as f64, (k / 20) as f64);
                WeightedPoint::new(i + 0.013 * j * j, j + 0.011 * i * i, 0.0)
            })
            .collect();
        let mut t = RegularTriangulation::new(&pts).unwrap();
        t.validate().unwrap();
        t.validate_full().unwrap();
        let v = t.vertex_of[210] as usize;
        // Changed after the build: what the build proved no longer holds, so only the
        // full check is sure to see it.
        t.by_vertex[v].w = -100.0;
        let e = t.validate_full().unwrap_err();
        assert!(e.0.contains("not locally regular"), "{e}");
        // The first failure in face order, whatever the thread count.
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        assert_eq!(one.install(|| t.validate_full().unwrap_err()), e);
    }

    /// What the build cannot have proved is still checked by `validate`: a link between
    /// faces, a vertex's face record, a site's status.
    #[test]
    fn validate_still_checks_links_records_and_statuses() {
        let pts: Vec<WeightedPoint> = (0..400)
            .map(|k| {
                let (i, j) = ((k % 20) as f64, (k / 20) as f64);
                WeightedPoint::new(i + 0.013 * j * j, j + 0.011 * i * i, 0.0)
            })
            .collect();
        let t = RegularTriangulation::new(&pts).unwrap();
        t.validate().unwrap();
        let faces: Vec<FaceId> = t.hull.live_faces().collect();
        let (f, g) = (faces[10], faces[faces.len() - 10]);
        let mut bad = t.clone();
        bad.hull.faces[f as usize].n[1] = g;
        let e = bad.validate().unwrap_err();
        assert!(e.0.contains("twin"), "{e}");
        let mut bad = t.clone();
        bad.hull.faces[g as usize].n[2] = f;
        let e = bad.validate().unwrap_err();
        assert!(e.0.contains("twin"), "{e}");
        let v = *t.hull.face(f).iter().find(|&&x| x != INFINITE).unwrap();
        let mut bad = t.clone();
        bad.hull.vertex_face[v as usize] = NO_FACE;
        assert!(bad.validate().is_err());
        let i = t.idx(v);
        let mut bad = t.clone();
        bad.status[i] = SiteStatus::Hidden;
        let e = bad.validate().unwrap_err();
        assert!(e.0.contains("appears"), "{e}");
        // A record that names a live face without its vertex (the count of records that
        // do name such a face falls short).
        let other = faces
            .iter()
            .copied()
            .find(|&h| !t.hull.face(h).contains(&v))
            .unwrap();
        let mut bad = t.clone();
        bad.hull.vertex_face[v as usize] = other;
        let e = bad.validate().unwrap_err();
        assert!(e.0.contains("does not hold it"), "{e}");
        // A record that names a dead face slot.
        let mut bad = t.clone();
        let dead = bad.hull.faces.len() as FaceId;
        bad.hull.vertex_face[v as usize] = dead + 5;
        assert!(bad.validate().is_err());
        // Two vertices marked as not in the mesh: the message names the first in input
        // order.
        let mut bad = t.clone();
        bad.status[i] = SiteStatus::Duplicate;
        bad.status[i + 1] = SiteStatus::Hidden;
        let e = bad.validate().unwrap_err();
        assert!(
            e.0.starts_with(&format!("site {i} is Duplicate but appears")),
            "{e}"
        );
    }

    /// An edge `validate` tests (not proven by the build: the newest of its four
    /// vertices is on it) made not locally regular, by making the far vertex of one of
    /// its faces much heavier: the trusting check sees it.
    #[test]
    fn validate_tests_the_edges_the_build_did_not_prove() {
        let pts: Vec<WeightedPoint> = (0..400)
            .map(|k| {
                let (i, j) = ((k % 20) as f64, (k / 20) as f64);
                WeightedPoint::new(i + 0.013 * j * j, j + 0.011 * i * i, 0.0)
            })
            .collect();
        let t = RegularTriangulation::new(&pts).unwrap();
        t.validate().unwrap();
        let mut tested = 0;
        for f in t.hull.live_faces() {
            let v = t.hull.face(f);
            if v.contains(&INFINITE) {
                continue;
            }
            for i in 0..3 {
                let g = t.hull.neighbours(f)[i];
                let w = t.hull.face(g);
                if w.contains(&INFINITE) || g < f {
                    continue;
                }
                let (a, b) = (v[(i + 1) % 3], v[(i + 2) % 3]);
                let newest = v.iter().chain(&w).copied().max().unwrap();
                if newest != a && newest != b {
                    continue;
                }
                let k = (0..3).find(|&k| !v.contains(&w[k])).unwrap();
                let mut bad = t.clone();
                bad.by_vertex[w[k] as usize].w = 1e6;
                let e = bad.validate().unwrap_err();
                assert!(e.0.contains("not locally regular"), "{e}");
                tested += 1;
                if tested == 20 {
                    return;
                }
            }
        }
        panic!("only {tested} tested edges");
    }

    /// The claims `validate` rests on, checked on every interior edge of a few meshes
    /// (random, cocircular grid, weighted with hidden sites, duplicates): the two one-sided
    /// power tests of an edge have the same sign, and every edge whose newest vertex is an
    /// apex (the ones `validate` takes as proven by the build) is locally regular.
    #[test]
    fn what_validate_trusts_holds() {
        let h = |i: u64, k: u64| ((i * 2654435761 + k * 40503) % 10007) as f64 / 10007.0;
        let random: Vec<WeightedPoint> = (0..3000u64)
            .map(|i| WeightedPoint::new(h(i, 1), h(i, 2), 0.0))
            .collect();
        let weighted: Vec<WeightedPoint> = (0..3000u64)
            .map(|i| WeightedPoint::new(h(i, 1), h(i, 2), 0.002 * h(i, 3)))
            .collect();
        let grid: Vec<WeightedPoint> = (0..900)
            .map(|i| WeightedPoint::new((i % 30) as f64, (i / 30) as f64, 0.0))
            .collect();
        let mut dups = grid.clone();
        dups.extend(
            grid.iter()
                .step_by(7)
                .map(|p| WeightedPoint::new(p.x, p.y, 0.5)),
        );
        for pts in [random, weighted, grid, dups] {
            let t = RegularTriangulation::new(&pts).unwrap();
            t.validate().unwrap();
            t.validate_full().unwrap();
            let (mut proven, mut tested) = (0, 0);
            for f in t.hull.live_faces() {
                let v = t.hull.face(f);
                if v.contains(&INFINITE) {
                    continue;
                }
                for i in 0..3 {
                    let g = t.hull.neighbours(f)[i];
                    let w = t.hull.face(g);
                    if w.contains(&INFINITE) {
                        continue;
                    }
                    let k = (0..3).find(|&k| !v.contains(&w[k])).unwrap();
                    assert!(!w.contains(&v[i]), "the apex of f is not in g");
                    let site = |x: VertexId| &t.by_vertex[x as usize];
                    let here = power_test(site(v[0]), site(v[1]), site(v[2]), site(w[k]));
                    let there = power_test(site(w[0]), site(w[1]), site(w[2]), site(v[i]));
                    assert_eq!(here, there, "one edge, two signs");
                    let newest = v.iter().chain(&w).copied().max().unwrap();
                    if newest == v[i] || newest == w[k] {
                        proven += 1;
                        assert_ne!(here, Sign::Positive);
                    } else {
                        tested += 1;
                    }
                }
            }
            assert!(proven > 0 && tested > 0, "{proven} {tested}");
        }
    }
}
