//! The (weighted) straight skeleton of a polygon with holes, by wavefront propagation.
//!
//! Every input edge moves inward along its unit normal at its weight (speed); the
//! wavefront vertices slide along the intersections of consecutive offset lines. Three
//! kinds of events change its topology: an *edge event* (a wavefront edge shrinks to a
//! point), a *split event* (a reflex vertex hits a non-adjacent wavefront edge, which
//! splits a wavefront ring in two, or joins a hole's ring with the outer one or another
//! hole's) and a *vertex event* (two reflex vertices meet head-on, where neither front
//! at the one is approached by the other so that a split would take the hit). The
//! simulation is event by event, each event found by scanning every candidate again
//! (quadratic per event): simple, and it handles many simultaneous events (regular
//! polygons) by processing them one at a time at the same time, each leaving a
//! zero-length wavefront edge that collapses next. The nodes of zero-duration arcs are
//! merged at the end.
//!
//! Exactness: every event of a wavefront vertex between two non-parallel edges is where
//! three offset lines of input edges meet, at time `T / D` (see `radical.rs`). Which
//! event comes first, exact ties, whether the lines meet at all (`D = 0`), whether an
//! edge shrinks, whether a reflex vertex approaches an edge's line, whether the hit lies
//! on the wavefront edge, the turn of every vertex and the merging of simultaneous nodes
//! are all decided by exact predicates on the input coordinates, weights and edge lengths
//! (f64 filter, double-double filter, then exact integer arithmetic with square roots).
//! Event times and node positions are float constructions (`time`, `position_approx`):
//! an event's time is its `T / D`, and its point is where the two least parallel of its
//! lines meet then (also for the nodes of a flat collapse and of a wall's takeover, from
//! a vertex's two lines), not a vertex's track, whose velocity grows without bound as
//! its edges get nearly parallel. A time is kept from the f64 or double-double filter
//! when its error bound is within a relative `2^-38`, and so is the point of two nearly
//! parallel lines (an f64 solve of lines further apart loses at most about 4 digits);
//! otherwise either is rounded to the nearest float from the exact values, by bisection
//! with exact signs (three lines nearly parallel beyond double-double precision;
//! `stress_counts_nudged_stars`, tests/skeleton.rs). `validate_exact` does not depend
//! on these constructions.
//!
//! Collinear input edges: the vertex between them moves along the perpendicular there,
//! a *wall* (an exact line of speed 0, numbered after the input edges). With equal
//! weights the wall is only the vertex's track, so its events are three-line events
//! again. With different weights the offset lines separate and the wavefront has a step:
//! the wall is a wavefront edge of its own, whose face has zero width (its two sides are
//! arcs on the wall, traced separately; the input vertex has two arcs). Parallel edges
//! of one direction that become neighbours at an event (a faster line catching up with
//! a slower one, or collinear edges after the edge between them is gone) get a wall
//! through the event point in the same way. Its line is exact: built from the event's
//! three lines, or, when the event has no point of its own (its key is *borrowed*, the
//! time of another event at the same instant: an edge whose three lines meet at all
//! times, a spike zipping up), from two lines of the vertex at the event point, which
//! meet there at that time (`WallAt::Lines` in `radical.rs`).
//!
//! A moving edge that becomes a neighbour of a wall of its direction (collinear now)
//! takes over the wall's stretch of the wavefront instead: the wall's face ends along
//! that stretch, and the vertex at the stretch's far end becomes the vertex between the
//! moving edge and its other edge (`Wavefront::settle`). With a step there the region
//! beyond the wall would be left to other fronts, which can be gone: a split then cut
//! off a ring of walls only, which never collapses. The step stays when the moving
//! edge's stretch on the other side has zero length now, or the ring collapses flat
//! along it at this instant (both exact tests).
//!
//! Known gap (weighted input only): walls that cross can still enclose a region on
//! their slow sides after every edge that would sweep it has collapsed: the walls do
//! not move, so nothing reaches it, and the build ends with the typed error
//! [`SkeletonError::EnclosedByWalls`]. This happens in 1 of the 1 000 000 stress builds
//! of seeds 1 to 10 (100 000 each): trial 85553 of seed 4. A wall that moved (a
//! positive speed for the step) would sweep it, but changes every step's skeleton.
//!
//! Faces: a fast front can be split by a hole's vertex and close again behind the hole,
//! so its face reaches around the hole and the hole's faces. The two parts of the front
//! then meet along an arc with that face on both sides, and the face's cycle runs along
//! it twice (see [`SkeletonFace`]; `faces.rs` traces the cycles from the cyclic order of
//! the arcs around every node, which the faces' labels fix).

use super::radical::{DerivedWall, EventKernel, Key, KeyDef, Wall};
use crate::predicates::domain::validate_point2;
use crate::predicates::{orient2d, InputError, Point2, Sign};
use std::cell::Cell;
use std::cmp::Ordering;

/// Relative tolerance (times the bounding-box size) of the float fallback only: the
/// events of vertices between parallel edges that no wall describes, and the flatness
/// and clustering of rings with such a vertex (see the module documentation and
/// [`FloatFallbacks`]). Every other decision is exact.
pub const MERGE_TOL: f64 = 1e-9;

/// How far the polygon's extent over a weight may be from 1 (either way): 2^960. Every
/// event time is at most the extent's diagonal over the smallest weight, and one at the
/// extent over the largest weight stays a normal float even for edges 2^52 times
/// shorter, so times never overflow and keep their precision.
pub const WEIGHT_RANGE: f64 = 9.7453140114e288;

/// The weights [`StraightSkeleton::with_weights`] accepts for this outer ring (the holes
/// lie inside it): `[extent / WEIGHT_RANGE, extent * WEIGHT_RANGE]`, each end rounded
/// to a float (0 and `f64::MAX` when beyond them).
fn weight_bounds(outer: &[Point2]) -> (f64, f64) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in outer {
        lo = [lo[0].min(p.x), lo[1].min(p.y)];
        hi = [hi[0].max(p.x), hi[1].max(p.y)];
    }
    let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    (extent / WEIGHT_RANGE, (extent * WEIGHT_RANGE).min(f64::MAX))
}

/// How often one build decided something in floats, with the tolerance [`MERGE_TOL`]
/// (see the module documentation): a diagnostic, all zero on most input.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FloatFallbacks {
    /// Wavefront vertices between parallel edges of one direction made without an
    /// exact description (no wall through their point).
    pub vertices: usize,
    /// Events chosen by a float test (a time or an end test of such a vertex).
    pub events: usize,
    /// Spike tips whose zipping front was chosen by float lengths.
    pub spike_zips: usize,
    /// Flatness tests of a ring by its float area.
    pub flatness: usize,
    /// Flat rings clustered by float positions.
    pub clusters: usize,
    /// Nodes whose arcs' cyclic order, which the faces are traced by, was taken from
    /// float positions because the faces around the node did not fix it.
    pub rotations: usize,
}

impl FloatFallbacks {
    /// Whether no decision was float.
    pub fn none(&self) -> bool {
        *self == FloatFallbacks::default()
    }
}

/// A skeleton node: an input vertex (time 0) or an event.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkeletonNode {
    /// Position (a float construction for events; the input vertex otherwise).
    pub position_approx: Point2,
    /// Offset time: for unit weights, the distance to the nearest supporting line.
    pub time: f64,
    /// The input vertex this node is (global index, outer ring first), if any.
    pub input_vertex: Option<usize>,
}

/// An arc of the skeleton, traced by a wavefront vertex between two input edges, or
/// between an input edge and a wall (an edge index at least the number of input edges;
/// see [`StraightSkeleton::wall_vertex`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SkeletonArc {
    /// Earlier endpoint (node index).
    pub from: usize,
    /// Later endpoint (node index).
    pub to: usize,
    /// Input edge on the left of the moving vertex (its incoming edge).
    pub left_edge: usize,
    /// Input edge on the right (its outgoing edge).
    pub right_edge: usize,
}

/// The face swept by one input edge: a cycle of node indices, counterclockwise, starting
/// with the edge's source and target vertices. A node can be on it twice: a face that
/// reaches around a hole (a weighted front split by the hole and closed behind it) runs
/// along the arc between its two parts once each way.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SkeletonFace {
    pub edge: usize,
    pub nodes: Vec<usize>,
}

/// The straight skeleton: nodes, arcs and the face of every input edge.
///
/// Global numbering: the outer ring's vertices (counterclockwise) come first, then each
/// hole's (clockwise), in input order; edge `i` starts at vertex `i`.
#[derive(Clone, Debug)]
pub struct StraightSkeleton {
    pub nodes: Vec<SkeletonNode>,
    pub arcs: Vec<SkeletonArc>,
    pub faces: Vec<SkeletonFace>,
    rings: Vec<Vec<Point2>>,
    weights: Vec<f64>,
    /// The exact time of every node (and, unless borrowed, the three lines it is on).
    node_keys: Vec<Key>,
    /// For a node of a borrowed time: two lines (and the sign of their turn) that meet
    /// at its point at that time, when known.
    node_lines: Vec<NodeLines>,
    /// Lines `n..` (after the `n` input edges): the perpendiculars at input vertices
    /// between collinear edges; `steps[k]` when wall `k` is a wavefront edge (the edges'
    /// weights differ), else it only carries the vertex's track.
    walls: Vec<Wall>,
    steps: Vec<bool>,
    /// Walls through event points (after `walls`): their definitions in the event
    /// kernel and float points.
    derived: Vec<DerivedWall>,
    derived_at: Vec<Point2>,
    fallbacks: FloatFallbacks,
}

/// Why a skeleton could not be built or does not validate.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SkeletonError {
    #[error("ring {ring}: {count} distinct vertices, at least 3 are needed")]
    TooFewVertices { ring: usize, count: usize },
    #[error("ring {ring}: consecutive vertices {index} and the next are equal")]
    RepeatedVertex { ring: usize, index: usize },
    #[error("ring {ring}: {source}")]
    Input {
        ring: usize,
        #[source]
        source: InputError,
    },
    #[error("ring {ring} has zero area")]
    ZeroArea { ring: usize },
    /// The rings are not a polygon with holes: a ring crosses or touches itself or
    /// another ring, a vertex repeats, or a hole lies outside the outer ring or inside
    /// another hole (the checks of [`crate::polygon::Domain::new`], whose message this
    /// is, with the input's edge and vertex numbers).
    #[error("{0}")]
    NotSimple(String),
    #[error("edge {edge}: weight {value} must be finite and positive")]
    BadWeight { edge: usize, value: f64 },
    /// Offset times are distances over weights; a weight this far from the polygon's
    /// extent makes times that are no float (see [`WEIGHT_RANGE`]).
    #[error(
        "edge {edge}: weight {value:e} is outside [{min:e}, {max:e}], where the offset \
         times of this polygon are floats"
    )]
    WeightOutOfRange {
        edge: usize,
        value: f64,
        min: f64,
        max: f64,
    },
    #[error("{expected} weights are needed (one per edge), {got} were given")]
    WeightCount { expected: usize, got: usize },
    #[error("the wavefront stopped with {active} active vertices; this is a bug")]
    NoProgress { active: usize },
    /// Collinear neighbouring edges of different weights are joined by steps whose walls
    /// do not move (see the module documentation); in rare input the walls alone
    /// enclose a region after every edge that would sweep it has collapsed.
    #[error(
        "the walls of steps between collinear edges of different weights enclose a region \
         that no edge sweeps ({active} wavefront vertices left); give collinear \
         neighbouring edges the same weight"
    )]
    EnclosedByWalls { active: usize },
    #[error("invalid skeleton: {0}")]
    Invalid(String),
}

#[derive(Clone, Copy, Debug)]
struct Edge {
    u: [f64; 2],
    b: f64,
    w: f64,
}

#[derive(Clone, Copy, Debug)]
struct Vert {
    origin: [f64; 2],
    t0: f64,
    vel: [f64; 2],
    left: usize,
    right: usize,
    prev: usize,
    next: usize,
    node: usize,
    active: bool,
    /// Exact sign of `cross(D_left, D_right)`: `Less` reflex, `Equal` parallel edges.
    turn: Ordering,
    /// Between exactly antiparallel edges: the tip of a zero-width spike, created when
    /// the two offset lines coincide; it lives for an instant only.
    spike: bool,
    /// The lines whose meeting point the vertex is, as seen from its right front (`lo`,
    /// with `right`) and from its left front (`ro`, with `left`): `left` and `right`,
    /// except at an input vertex between collinear edges of one weight, where both are
    /// the wall through it (the vertex slides along that perpendicular).
    lo: usize,
    ro: usize,
    /// `turn(lo, right)` and `turn(left, ro)`.
    tl: Ordering,
    tr: Ordering,
    /// Whether `lo`, `ro` define the vertex exactly (false: parallel edges and no wall).
    exact: bool,
}

impl Vert {
    /// A split candidate: reflex, or straight (parallel edges).
    fn reflex(&self) -> bool {
        self.turn != Ordering::Greater && !self.spike
    }
}

impl Vert {
    /// Position at time `t`: a float construction.
    fn at(&self, t: f64) -> [f64; 2] {
        [
            self.origin[0] + self.vel[0] * (t - self.t0),
            self.origin[1] + self.vel[1] * (t - self.t0),
        ]
    }
}

#[derive(Clone, Copy, Debug)]
enum Event {
    Edge {
        a: usize,
    },
    Split {
        v: usize,
        x: usize,
    },
    /// Reflex vertex `v` meets reflex vertex `z` head-on (neither front at `z` takes
    /// the hit).
    Vertex {
        v: usize,
        z: usize,
    },
}

fn mul_sign(a: Ordering, b: Ordering) -> Ordering {
    match (a, b) {
        (Ordering::Equal, _) | (_, Ordering::Equal) => Ordering::Equal,
        (x, y) if x == y => Ordering::Greater,
        _ => Ordering::Less,
    }
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Orientation of a ring: the exact turn at its lowest-leftmost vertex.
fn orientation(ring: &[Point2]) -> Sign {
    let n = ring.len();
    let k = (0..n)
        .min_by(|&i, &j| {
            (ring[i].x, ring[i].y)
                .partial_cmp(&(ring[j].x, ring[j].y))
                .unwrap()
        })
        .unwrap_or(0);
    orient2d(&ring[(k + n - 1) % n], &ring[k], &ring[(k + 1) % n])
}

/// Whether a counterclockwise ring turns strictly left at every vertex and winds once
/// (the x-component of its edges changes sign exactly twice around it), which makes it
/// simple: the fast path of the input check for the convex cells that are most input.
fn strictly_convex(ring: &[Point2]) -> bool {
    let n = ring.len();
    let left = (0..n)
        .all(|i| orient2d(&ring[(i + n - 1) % n], &ring[i], &ring[(i + 1) % n]) == Sign::Positive);
    if !left {
        return false;
    }
    // Edge directions turn monotonically, so the sign of dx flips twice per winding.
    let signs: Vec<bool> = (0..n)
        .map(|i| ring[(i + 1) % n].x - ring[i].x)
        .filter(|dx| *dx != 0.0)
        .map(|dx| dx > 0.0)
        .collect();
    let flips = (0..signs.len())
        .filter(|&i| signs[i] != signs[(i + 1) % signs.len()])
        .count();
    flips == 2
}

/// Two lines that meet at a node's point at its time, and the sign of their turn.
type NodeLines = Option<(usize, usize, Ordering)>;

/// An exact point of the wavefront now: the meeting point of two lines (with the sign
/// of their turn), or the point of a triple event at its time.
#[derive(Clone, Copy, Debug)]
enum XPt {
    Lines(usize, usize, Ordering),
    At(Key),
}

/// The clusters of coincident vertices of a flat ring: the cluster of every vertex, a
/// representative (ring position) of each, and per ring edge the chain of clusters it
/// runs over, from its start to its end.
struct Clusters {
    of: Vec<usize>,
    reps: Vec<usize>,
    chains: Vec<Vec<usize>>,
}

/// [`Clusters`] by float positions, with tolerance `tol`: the fallback when a vertex
/// has no exact description.
fn float_clusters(pos: &[[f64; 2]], tol: f64) -> Clusters {
    let m = pos.len();
    let near = |p: &[f64; 2], q: &[f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]) <= tol;
    let mut reps: Vec<usize> = Vec::new();
    let mut of = vec![0usize; m];
    for i in 0..m {
        of[i] = match reps.iter().position(|&r| near(&pos[r], &pos[i])) {
            Some(c) => c,
            None => {
                reps.push(i);
                reps.len() - 1
            }
        };
    }
    let chains = (0..m)
        .map(|i| {
            let (a, b) = (of[i], of[(i + 1) % m]);
            if a == b {
                return vec![a];
            }
            let (pa, pb) = (pos[reps[a]], pos[reps[b]]);
            let d = [pb[0] - pa[0], pb[1] - pa[1]];
            let len2 = dot(d, d);
            let mut chain: Vec<(f64, usize)> = (0..reps.len())
                .filter_map(|c| {
                    let q = pos[reps[c]];
                    let w = [q[0] - pa[0], q[1] - pa[1]];
                    let s = dot(w, d) / len2;
                    let off = cross(d, w).abs() / len2.sqrt();
                    (c == a || c == b || (off <= tol && s > 0.0 && s < 1.0)).then_some((s, c))
                })
                .collect();
            chain.sort_by(|x, y| x.0.total_cmp(&y.0));
            chain.into_iter().map(|(_, c)| c).collect()
        })
        .collect();
    Clusters { of, reps, chains }
}

struct Wavefront {
    edges: Vec<Edge>,
    verts: Vec<Vert>,
    nodes: Vec<SkeletonNode>,
    arcs: Vec<SkeletonArc>,
    /// The exact event time of every node.
    node_keys: Vec<Key>,
    /// Per node of a borrowed time: lines through its point then (see
    /// [`StraightSkeleton`]).
    node_lines: Vec<NodeLines>,
    /// Per arc: traced by a moving vertex (`true`), or the instant collapse of a
    /// zero-width region (`false`).
    arc_moving: Vec<bool>,
    kernel: EventKernel,
    /// Per wall (input walls first, then walls through event points): whether it is a
    /// step, a wavefront edge of its own.
    steps: Vec<bool>,
    /// The float point of every wall through an event point.
    derived_at: Vec<Point2>,
    scale: f64,
    /// Closing speeds below this (relative to the largest weight) count as zero: the
    /// float fallback for vertices between parallel edges only.
    speed_tol: f64,
    /// The float decisions of this build.
    fallbacks: Cell<FloatFallbacks>,
}

impl Wavefront {
    /// Counts one float decision.
    fn fell_back(&self, f: impl FnOnce(&mut FloatFallbacks)) {
        let mut c = self.fallbacks.get();
        f(&mut c);
        self.fallbacks.set(c);
    }

    /// Velocity of the vertex between offset lines `a` then `b`: the `v` with
    /// `u_a . v = w_a`, `u_b . v = w_b`, written on the orthogonal pair `u_a + u_b`,
    /// `u_a - u_b` so that nearly collinear edges (the common case) stay well
    /// conditioned: `|u_a +- u_b|^2 = 2 (1 +- u_a . u_b)` without cancellation.
    fn velocity(&self, a: usize, b: usize) -> [f64; 2] {
        let (ea, eb) = (self.edges[a], self.edges[b]);
        let s = [ea.u[0] + eb.u[0], ea.u[1] + eb.u[1]];
        let d = [ea.u[0] - eb.u[0], ea.u[1] - eb.u[1]];
        let (s2, d2) = (dot(s, s), dot(d, d));
        // Opposite parallel edges: no area left between them, their ring collapses now;
        // parallel edges at different speeds have no common point: both stay put.
        let alpha = if s2 > 0.0 { (ea.w + eb.w) / s2 } else { 0.0 };
        let beta = if d2 > 0.0 { (ea.w - eb.w) / d2 } else { 0.0 };
        [alpha * s[0] + beta * d[0], alpha * s[1] + beta * d[1]]
    }

    fn new_vertex(
        &mut self,
        at: [f64; 2],
        t: f64,
        left: usize,
        right: usize,
        node: usize,
    ) -> usize {
        let vel = self.velocity(left, right);
        let turn = self.kernel.turn(left, right);
        let spike = turn == Ordering::Equal && self.kernel.antiparallel(left, right);
        self.verts.push(Vert {
            lo: left,
            ro: right,
            tl: turn,
            tr: turn,
            exact: turn != Ordering::Equal,
            origin: at,
            t0: t,
            vel,
            left,
            right,
            prev: usize::MAX,
            next: usize::MAX,
            node,
            active: true,
            turn,
            spike,
        });
        self.verts.len() - 1
    }

    /// The wavefront vertex between `left` and `right` from the event `key` at `at`,
    /// returned as (first, last): two at a step. Between parallel edges of one direction
    /// (collinear at this time) the vertex runs along a wall through the event point:
    /// the point of the three lines of `key`, or, when the key is borrowed (the time of
    /// another event at this instant: an edge whose three lines meet at all times, a
    /// spike zipping up), where the two lines `through` meet at that time. Float only
    /// without either (a float time, or an event vertex without exact lines).
    #[allow(clippy::too_many_arguments)]
    fn new_vertices(
        &mut self,
        at: [f64; 2],
        key: &Key,
        left: usize,
        right: usize,
        node: usize,
        through: Option<(usize, usize)>,
    ) -> (usize, usize) {
        if self.takes_over(left, right) {
            // Resolved by `settle` once linked: no wall, no float vertex.
            let a = self.new_vertex(at, key.approx, left, right, node);
            return (a, a);
        }
        self.new_vertices_with_walls(at, key, left, right, node, through)
    }

    /// [`Wavefront::new_vertices`] without the takeover of a wall by a moving edge.
    #[allow(clippy::too_many_arguments)]
    fn new_vertices_with_walls(
        &mut self,
        at: [f64; 2],
        key: &Key,
        left: usize,
        right: usize,
        node: usize,
        through: Option<(usize, usize)>,
    ) -> (usize, usize) {
        let t = key.approx;
        let point = matches!(key.def, KeyDef::Triple(_)) && !key.borrowed;
        let lines = through.filter(|_| !point && key.def != KeyDef::Float);
        if !((point || lines.is_some())
            && self.kernel.turn(left, right) == Ordering::Equal
            && !self.kernel.antiparallel(left, right))
        {
            let a = self.new_vertex(at, t, left, right, node);
            if !self.verts[a].exact && !self.verts[a].spike {
                self.fell_back(|c| c.vertices += 1);
            }
            return (a, a);
        }
        let (wl, wr) = (self.edges[left].w, self.edges[right].w);
        let step = wl != wr;
        let up = !step || wr > wl;
        let g = match lines {
            Some((a, b)) => self.kernel.add_wall_lines(a, b, key, left, up),
            None => self.kernel.add_wall_at(key, left, up),
        };
        let ua = self.edges[left].u;
        let u = if up { [-ua[1], ua[0]] } else { [ua[1], -ua[0]] };
        self.edges.push(Edge {
            u,
            b: dot(u, at),
            w: 0.0,
        });
        debug_assert_eq!(self.edges.len(), g + 1);
        self.steps.push(step);
        self.derived_at.push(Point2::new(at[0], at[1]));
        if step {
            let a = self.new_vertex(at, t, left, g, node);
            let b = self.new_vertex(at, t, g, right, node);
            self.link(a, b);
            return (a, b);
        }
        let a = self.new_vertex(at, t, left, right, node);
        let (tl, tr) = (self.kernel.turn(g, right), self.kernel.turn(left, g));
        let v = &mut self.verts[a];
        (v.lo, v.ro, v.tl, v.tr, v.exact) = (g, g, tl, tr, true);
        (a, a)
    }

    /// Whether a moving edge and a wall (a wavefront edge of speed 0) of its direction
    /// meet, collinear, at a vertex: the moving edge takes over the wall's stretch of
    /// the wavefront ([`Wavefront::settle`]). A step between them would leave the region
    /// beyond the wall to other fronts, and these can be gone, leaving a ring of walls
    /// that never collapses.
    fn takes_over(&self, left: usize, right: usize) -> bool {
        (self.edges[left].w == 0.0) != (self.edges[right].w == 0.0)
            && self.kernel.turn(left, right) == Ordering::Equal
            && !self.kernel.antiparallel(left, right)
    }

    /// A new vertex `c` between a wall and a moving edge of its direction (see
    /// [`Wavefront::takes_over`]), linked into its ring: the wall's stretch from `c` to
    /// the vertex `q` at its other end goes, and the moving edge runs on to `q`'s
    /// position, where the vertex between it and `q`'s other edge starts. That vertex is
    /// described exactly by its lines (the moving edge's line is the wall's now). Returns
    /// the vertex left in `c`'s place.
    ///
    /// When the moving edge's stretch on `c`'s other side has zero length now (its far
    /// end `z` is exactly at the event point `event`, whose lines are `through`), that
    /// stretch goes at this instant too, and `c` becomes a step as before: the vertex
    /// left between the wall and `z`'s other edge is then not parallel.
    fn settle(
        &mut self,
        c: usize,
        key: &Key,
        through: Option<(usize, usize)>,
        event: Option<XPt>,
    ) -> usize {
        let vc = self.verts[c];
        if !vc.active || vc.spike || !self.takes_over(vc.left, vc.right) {
            return c;
        }
        let wall_left = self.edges[vc.left].w == 0.0;
        let (q, z) = if wall_left {
            (vc.prev, vc.next)
        } else {
            (vc.next, vc.prev)
        };
        let vq = self.verts[q];
        let small = q == c || z == q || self.verts[z].spike || vq.spike;
        let vz = self.verts[z];
        let z_here = event.is_some_and(|e| {
            vz.exact
                && self.side_of(&e, vz.lo, key) == Ordering::Equal
                && self.side_of(&e, vz.right, key) == Ordering::Equal
        });
        // The front beyond the wall's stretch is antiparallel to the moving edge and on
        // its line now: the ring collapses flat at this instant along the stretch taken
        // over, and its arcs would run through `c`'s node. (A front elsewhere on that
        // line, which meets only part of it, does not stop the takeover: keeping the
        // step there left the stretch's far side to fronts already gone.)
        let moving = if wall_left { vc.right } else { vc.left };
        let beyond = if wall_left { vq.left } else { vq.right };
        let flat_now = event.is_some_and(|e| {
            self.kernel.antiparallel(moving, beyond)
                && self.side_of(&e, beyond, key) == Ordering::Equal
        });
        if small || z_here || flat_now || event.is_none() {
            self.verts[c].active = false;
            let (a, b) =
                self.new_vertices_with_walls(vc.origin, key, vc.left, vc.right, vc.node, through);
            self.link(vc.prev, a);
            self.link(b, vc.next);
            return a;
        }
        let t = key.approx;
        let at = self.vertex_point(q, key).unwrap_or_else(|| vq.at(t));
        let node = if self.kernel.cmp(&self.node_keys[vq.node], key) == Ordering::Equal {
            vq.node
        } else {
            let m = self.add_node(at, &key.borrowed_at(t));
            if vq.exact && !vq.spike {
                self.node_lines[m] = Some((vq.lo, vq.right, vq.tl));
            }
            m
        };
        self.arc(q, node);
        // The wall's stretch, now between the wall's face and the moving edge's: the
        // region a wavefront edge has swept is on its right.
        let (from, to) = if wall_left {
            (node, vc.node)
        } else {
            (vc.node, node)
        };
        let (wall, moving) = if wall_left {
            (vc.left, vc.right)
        } else {
            (vc.right, vc.left)
        };
        if from != to {
            self.arcs.push(SkeletonArc {
                from,
                to,
                left_edge: moving,
                right_edge: wall,
            });
            self.arc_moving.push(false);
        }
        self.verts[c].active = false;
        self.verts[q].active = false;
        let through = (vq.exact && !vq.spike).then_some((vq.lo, vq.right));
        let bk = if node == vq.node {
            self.node_keys[node]
        } else {
            key.borrowed_at(t)
        };
        let d = if wall_left {
            let (d0, d1) = self.new_vertices(at, &bk, vq.left, vc.right, node, through);
            self.link(vq.prev, d0);
            self.link(d1, vc.next);
            d0
        } else {
            let (d0, d1) = self.new_vertices(at, &bk, vc.left, vq.right, node, through);
            self.link(vc.prev, d0);
            self.link(d1, vq.next);
            d0
        };
        let event = self.exact_point(q, key);
        self.settle(d, &bk, through, event)
    }

    /// The float point where offset lines `a` and `b` meet at time `t`; `None` when they
    /// are parallel.
    fn meet(&self, a: usize, b: usize, t: f64) -> Option<[f64; 2]> {
        let (ea, eb) = (self.edges[a], self.edges[b]);
        let det = cross(ea.u, eb.u);
        if det == 0.0 {
            return None;
        }
        let (ra, rb) = (ea.b + ea.w * t, eb.b + eb.w * t);
        Some([
            (ra * eb.u[1] - rb * ea.u[1]) / det,
            (ea.u[0] * rb - eb.u[0] * ra) / det,
        ])
    }

    /// The float point of an event: where the two least parallel of its three lines meet
    /// at its time, or the two lines `through` its point for a borrowed time; where even
    /// those are nearly parallel, from the lines in double-double
    /// ([`EventKernel::point_approx`]). A vertex's track gives the same point, but from a
    /// velocity that grows without bound as its two edges get nearly parallel; these
    /// constructions do not. `None` for a float time or without lines (then the callers
    /// use the tracks).
    fn event_point(&self, key: &Key, through: Option<(usize, usize)>) -> Option<[f64; 2]> {
        let t = key.approx;
        let spread = |a: usize, b: usize| cross(self.edges[a].u, self.edges[b].u).abs();
        let (a, b) = match key.def {
            KeyDef::Triple(l) if !key.borrowed => {
                let l = l.map(|g| g as usize);
                [(l[0], l[1]), (l[0], l[2]), (l[1], l[2])]
                    .into_iter()
                    .max_by(|p, q| spread(p.0, p.1).total_cmp(&spread(q.0, q.1)))?
            }
            KeyDef::Triple(_) => through?,
            _ => return None,
        };
        // Unit normals this far from parallel lose at most ~4 digits in the solve; below,
        // the f64 solve is no point at all.
        if spread(a, b) < 1e-4 {
            return self.kernel.point_approx(key, through);
        }
        self.meet(a, b, t)
    }

    /// The error of a wavefront that cannot go on: [`SkeletonError::EnclosedByWalls`]
    /// when every vertex left lies between two walls, else
    /// [`SkeletonError::NoProgress`].
    fn stopped(&self) -> SkeletonError {
        let left: Vec<&Vert> = self.verts.iter().filter(|v| v.active).collect();
        let wall = |e: usize| self.edges[e].w == 0.0;
        let active = left.len();
        if left.iter().all(|v| wall(v.left) && wall(v.right)) {
            SkeletonError::EnclosedByWalls { active }
        } else {
            SkeletonError::NoProgress { active }
        }
    }

    /// The float point of vertex `v` at the time of `key`, built from the vertex's two
    /// exact lines (see [`Self::event_point`]); `None` without them.
    fn vertex_point(&self, v: usize, key: &Key) -> Option<[f64; 2]> {
        let vv = &self.verts[v];
        let through = (vv.exact && !vv.spike).then_some((vv.lo, vv.right))?;
        self.event_point(&key.borrowed_at(key.approx), Some(through))
    }

    fn add_node(&mut self, p: [f64; 2], key: &Key) -> usize {
        self.nodes.push(SkeletonNode {
            position_approx: Point2::new(p[0], p[1]),
            time: key.approx,
            input_vertex: None,
        });
        self.node_keys.push(*key);
        self.node_lines.push(None);
        self.nodes.len() - 1
    }

    fn arc(&mut self, v: usize, to: usize) {
        let vert = self.verts[v];
        if vert.node != to {
            self.arcs.push(SkeletonArc {
                from: vert.node,
                to,
                left_edge: vert.left,
                right_edge: vert.right,
            });
            self.arc_moving.push(true);
        }
    }

    /// The earliest event at or after `now`; edge events win exact ties, then the lower
    /// vertex index.
    ///
    /// An edge event of wavefront edge `e` between vertices `(l, e)` and `(e, r)` is the
    /// time the offset lines `l, e, r` meet; it is an event iff the edge shrinks, whose
    /// sign is `-sign(D) turn(l, e) turn(e, r)` (the edge length is a multiple of
    /// `D t - T`). A reflex vertex `(a, b)` hits the line of edge `e` when `a, b, e` meet;
    /// it approaches that line iff `sign(D) turn(a, b) < 0`, and the hit lies on the
    /// wavefront edge `(c, e) -> (e, d)` iff the event is on the inner side (or on) the
    /// lines `c` and `d`, up to the turn signs. All of these are exact
    /// ([`EventKernel`]). A vertex between parallel edges without a wall (see
    /// [`Wavefront::new_vertices`]) has no such description and keeps the float
    /// computation (`Key::float`, tolerance [`MERGE_TOL`]).
    fn next_event(&self, now: &Key) -> Option<(Key, Event)> {
        let k = &self.kernel;
        let tol = MERGE_TOL * self.scale;
        let nowt = now.approx;
        let mut best: Option<(Key, Event)> = None;
        // Whether `best` was chosen by a float test.
        let mut best_float = false;
        // The shortest wavefront edge at a spike tip: the spike zips up now, tip first.
        let mut spike: Option<(f64, usize)> = None;
        let better = |key: &Key, best: &Option<(Key, Event)>| {
            best.as_ref()
                .map_or(true, |(b, _)| k.cmp(key, b) == Ordering::Less)
        };
        // A float time at `now` (up to the tolerance) is `now` itself.
        let float_key = |t: f64| {
            if t <= nowt {
                now.borrowed_at(nowt)
            } else {
                Key::float(t)
            }
        };
        for (a, va) in self.verts.iter().enumerate() {
            if !va.active {
                continue;
            }
            let vb = &self.verts[va.next];
            // The float construction of the time: from the float vertex motion, which is
            // well conditioned where `T / D` is not (nearly parallel edges).
            let u = self.edges[va.right].u;
            let d = [u[1], -u[0]];
            let (pa, pb) = (va.at(nowt), vb.at(nowt));
            let len = dot([pb[0] - pa[0], pb[1] - pa[1]], d);
            let closing = dot([va.vel[0] - vb.vel[0], va.vel[1] - vb.vel[1]], d);
            if va.spike || vb.spike {
                if spike.map_or(true, |(l, _)| len.abs() < l) {
                    spike = Some((len.abs(), a));
                }
                continue;
            }
            if va.exact && vb.exact {
                let (l, e, r) = (va.lo, va.right, vb.ro);
                let key = match k.triple_or_always(l, e, r) {
                    Ok(key) => key,
                    // `D = 0`: the edge length is a constant multiple of `T`. Zero
                    // length (`T = 0`, the three lines concurrent at all times): it
                    // ends now; otherwise it never collapses.
                    Err(true) => {
                        // At the point of `now` too when two of its lines define a
                        // vertex of the edge (a walled vertex there needs the point).
                        let mut key = now.borrowed_at(nowt);
                        if let KeyDef::Triple(s) = now.def {
                            let has = |i: usize| s.contains(&(i as u32));
                            if !now.borrowed && has(e) && (has(l) || has(r)) {
                                key = now.with_approx(nowt);
                            }
                        }
                        if better(&key, &best) {
                            best = Some((key, Event::Edge { a }));
                            best_float = false;
                        }
                        continue;
                    }
                    Err(false) => continue,
                };
                let shrink = matches!(
                    (key.dsign(), va.tl == vb.tr),
                    (Ordering::Less, true) | (Ordering::Greater, false)
                );
                let when = k.cmp(&key, now);
                // An input edge of zero length now (its three lines meet now: four or
                // more offset lines concurrent, e.g. two edges of a tip collapsing at
                // once) is gone from the wavefront polygon even if it would grow again:
                // the skeleton after `now` is that of the offset polygon, which has no
                // such edge. A step wall (speed 0) born at a point grows from zero, but
                // only while it joins two parallel fronts: once a neighbour collapsed at
                // the same instant (lines `l`, `r` not parallel), it is gone too, else
                // the fronts on both sides of it turn reflex there and the ring inverts.
                let gone_now = when == Ordering::Equal
                    && (self.edges[e].w > 0.0 || k.turn(l, r) != Ordering::Equal);
                if !(shrink || gone_now) {
                    continue;
                }
                // The edge shrinks and is not shorter than zero now, so it collapses
                // at or after now; an earlier exact time would be a bug: treat it as now.
                // The time as a construction is the kernel's `T / D` (refined where it
                // lost digits), not one from the vertices' tracks: their velocities grow
                // without bound as two edges get nearly parallel.
                let key = if when == Ordering::Greater {
                    key.with_approx(key.approx.max(nowt))
                } else {
                    key.with_approx(nowt)
                };
                if better(&key, &best) {
                    best = Some((key, Event::Edge { a }));
                    best_float = false;
                }
                continue;
            }
            // A zero or negative length (left by a simultaneous event) collapses now
            // if the edge shrinks; a growing one is a real new edge.
            let t = if closing > self.speed_tol {
                nowt + len.max(0.0) / closing
            } else if len <= tol && closing >= -self.speed_tol {
                // Zero length and not growing: its two vertices move together. It ends now.
                nowt
            } else {
                continue;
            };
            let key = float_key(t);
            if t.is_finite() && better(&key, &best) {
                best = Some((key, Event::Edge { a }));
                best_float = true;
            }
        }
        if let Some((_, a)) = spike {
            // The float choice only when no spike has two neighbours with exact lines
            // (none of the 20 000 stress builds): a neighbour is then a vertex between
            // parallel edges without a wall (see `new_vertices`) or another spike.
            let a = self.spike_zip_exact(now).unwrap_or_else(|| {
                self.fell_back(|c| c.spike_zips += 1);
                a
            });
            return Some((now.borrowed_at(nowt), Event::Edge { a }));
        }
        for (v, vv) in self.verts.iter().enumerate() {
            if !(vv.active && vv.reflex()) {
                continue;
            }
            let pv = vv.at(nowt);
            for (x, vx) in self.verts.iter().enumerate() {
                if !vx.active || x == v || vx.next == v {
                    continue;
                }
                let vy = &self.verts[vx.next];
                let e = self.edges[vx.right];
                let s = dot(e.u, pv) - e.b - e.w * nowt;
                let rate = dot(e.u, vv.vel) - e.w;
                let key = if vv.exact {
                    let Some(key) = k.triple_if(vv.lo, vv.right, vx.right, vv.tl.reverse()) else {
                        continue;
                    };
                    // Approaching the line: sign(D) turn(a, b) < 0.
                    if mul_sign(key.dsign(), vv.tl) != Ordering::Less {
                        continue;
                    }
                    match k.cmp(&key, now) {
                        Ordering::Less => continue,
                        // Exactly now: keep the triple (the end tests need it).
                        Ordering::Equal => key.with_approx(nowt),
                        Ordering::Greater => key.with_approx(key.approx.max(nowt)),
                    }
                } else {
                    if rate >= 0.0 || s < -tol {
                        continue;
                    }
                    float_key(nowt + s.max(0.0) / -rate)
                };
                if !better(&key, &best) {
                    continue;
                }
                // The hit must lie on the wavefront edge x -> y at the event time. The
                // exact tests need the event's own point: a float vertex's time may be
                // borrowed from `now`, whose triple is elsewhere.
                let exact = matches!(key.def, KeyDef::Triple(_)) && !key.borrowed;
                let t = key.approx;
                let p = vv.at(t);
                let d = [e.u[1], -e.u[0]];
                let from_x = if exact && vx.exact {
                    k.side(&key, vx.lo) != vx.tl.reverse()
                } else {
                    let px = vx.at(t);
                    dot([p[0] - px[0], p[1] - px[1]], d) >= -tol
                };
                let to_y = if exact && vy.exact {
                    k.side(&key, vy.ro) != vy.tr.reverse()
                } else {
                    let py = vy.at(t);
                    dot([py[0] - p[0], py[1] - p[1]], d) >= -tol
                };
                // A vertex born now on a vertex `z` of a front (an end of the hit) was
                // never ahead of that front: it moves into the region there only if `z`
                // is reflex and the vertex goes ahead of `z`'s other line `f`. Else a
                // vertex event that split two rings would join them again, without end.
                if exact
                    && k.cmp(&key, now) == Ordering::Equal
                    && k.cmp(&self.node_keys[vv.node], now) == Ordering::Equal
                {
                    let enters = |z: &Vert, f: usize| {
                        z.turn == Ordering::Less
                            && k.triple(vv.lo, vv.right, f)
                                .is_some_and(|q| mul_sign(q.dsign(), vv.tl) == Ordering::Greater)
                    };
                    if (vx.exact && k.side(&key, vx.lo) == Ordering::Equal && !enters(vx, vx.lo))
                        || (vy.exact
                            && k.side(&key, vy.ro) == Ordering::Equal
                            && !enters(vy, vy.ro))
                    {
                        continue;
                    }
                }
                // A hit exactly at an end vertex of the front leaves a zero-length piece
                // of it next to that vertex; it must shrink (collapse next), else the
                // hit belongs to the front on the other side of that vertex.
                if exact && from_x && to_y {
                    let at_x = vx.exact && k.side(&key, vx.lo) == Ordering::Equal;
                    let at_y = vy.exact && k.side(&key, vy.ro) == Ordering::Equal;
                    let shrinks = |l: usize, r: usize, tl: Ordering, tr: Ordering| {
                        tl == Ordering::Equal
                            || tr == Ordering::Equal
                            || k.triple(l, vx.right, r).map_or(true, |q| {
                                matches!(
                                    (q.dsign(), tl == tr),
                                    (Ordering::Less, true) | (Ordering::Greater, false)
                                )
                            })
                    };
                    let e = vx.right;
                    if at_x && !at_y && !shrinks(vx.lo, vv.right, vx.tl, k.turn(e, vv.right)) {
                        continue;
                    }
                    if at_y && !at_x && !shrinks(vv.left, vy.ro, k.turn(vv.left, e), vy.tr) {
                        // Nor the front on the other side of `y` (its piece next to
                        // `y` would not shrink either): two reflex vertices meet
                        // head-on, a vertex event of `v` and `y`.
                        let z = vx.next;
                        let f = vy.right;
                        let other = self.verts[vy.next];
                        let approaches = k
                            .triple_if(vv.lo, vv.right, f, vv.tl.reverse())
                            .is_some_and(|q| mul_sign(q.dsign(), vv.tl) == Ordering::Less);
                        let takes = approaches
                            && other.exact
                            && k.side(&key, other.ro) != other.tr.reverse()
                            && shrinks(vy.lo, vv.right, vy.tl, k.turn(f, vv.right));
                        if vy.turn == Ordering::Less
                            && vy.exact
                            && !takes
                            && z != vv.prev
                            && z != vv.next
                            && vy.next != v
                        {
                            best = Some((key, Event::Vertex { v, z }));
                            best_float = false;
                        }
                        continue;
                    }
                }
                if from_x && to_y {
                    best = Some((key, Event::Split { v, x }));
                    best_float = !(exact && vx.exact && vy.exact);
                }
            }
        }
        if best_float {
            self.fell_back(|c| c.events += 1);
        }
        best
    }

    /// The sign of the offset-line function of line `g` (positive ahead of it) at the
    /// position of vertex `q` at time `now`: `q` crosses `g` at the time of the lines
    /// `q.lo`, `q.right`, `g`, and `(D t - T) / cross` is that function.
    fn side_now(&self, q: &Vert, g: usize, now: &Key) -> Ordering {
        self.kernel.side_lines(q.lo, q.right, q.tl, g, now)
    }

    /// At the first spike tip `s` with exact neighbours `p -> s -> q` (all on one line
    /// now): the front that zips up first, the shorter, as the vertex that starts it.
    /// `|p s| < |s q|` iff `q` is beyond `p`, which the side of `q` against `p`'s other
    /// line tells (along the line that side grows like `turn(p.lo, e)`).
    fn spike_zip_exact(&self, now: &Key) -> Option<usize> {
        if now.def == KeyDef::Float {
            return None;
        }
        let (s, vs) = self.verts.iter().enumerate().find(|(_, v)| {
            let (p, q) = (&self.verts[v.prev], &self.verts[v.next]);
            v.active && v.spike && p.exact && q.exact && !p.spike && !q.spike
        })?;
        let (p, q) = (&self.verts[vs.prev], &self.verts[vs.next]);
        let beyond = mul_sign(self.side_now(q, p.lo, now), p.tl);
        Some(if beyond == Ordering::Greater {
            s
        } else {
            vs.prev
        })
    }

    /// Whether a ring is flat now, decided exactly: every edge of it either has zero
    /// length or lies on the offset line of an antiparallel edge of the ring, the two
    /// lines coinciding now (the ring then covers each piece twice, once each way).
    /// `None` when a vertex has no exact lines, `now` is a float time, or an edge has
    /// spikes at both ends (no line to test the coincidence with).
    fn flat_exact(&self, ring: &[usize], now: &Key) -> Option<bool> {
        let k = &self.kernel;
        if ring.len() <= 2 {
            return Some(true);
        }
        let vs = |i: &usize| self.verts[*i].exact || self.verts[*i].spike;
        if now.def == KeyDef::Float || !ring.iter().all(vs) {
            return None;
        }
        for &i in ring {
            let (v, w) = (&self.verts[i], &self.verts[self.verts[i].next]);
            // A spike's two lines are antiparallel and coincide now (it lives for the
            // instant of its event only): its two edges cover each other.
            if v.spike || w.spike {
                continue;
            }
            let e = v.right;
            let zero = match k.triple_or_always(v.lo, e, w.ro) {
                Ok(key) => k.cmp(&key, now) == Ordering::Equal,
                Err(always) => always,
            };
            if zero {
                continue;
            }
            // A line through the edge's end, not parallel to it: the antiparallel line
            // coincides with `e` now iff it passes through that end now.
            let a = if v.tl != Ordering::Equal {
                v.lo
            } else if w.tr != Ordering::Equal {
                w.ro
            } else {
                return None;
            };
            let mut covered = false;
            for &j in ring {
                let f = self.verts[j].right;
                // Unit normals of antiparallel lines have dot product -1, up to a few
                // ulps: far from it, the exact test is not needed.
                if j == i || dot(self.edges[e].u, self.edges[f].u) > -0.5 || !k.antiparallel(e, f) {
                    continue;
                }
                // `D = 0` for antiparallel `e`, `f` only when both are walls (speed 0):
                // then they coincide at all times or never, which `T` tells.
                let on = match k.triple_or_always(a, e, f) {
                    Ok(key) => k.cmp(&key, now) == Ordering::Equal,
                    Err(always) => always,
                };
                if on {
                    covered = true;
                    break;
                }
            }
            if !covered {
                return Some(false);
            }
        }
        Some(true)
    }

    /// The exact description of a ring vertex's position now: its two lines, or, for a
    /// spike (whose lines coincide), the point of the event it was born at, now (the
    /// event's three lines, or two lines through it at a borrowed time). `None` without
    /// one (a vertex between parallel edges without a wall, a spike of a borrowed time
    /// whose node has no lines).
    fn exact_point(&self, v: usize, now: &Key) -> Option<XPt> {
        let vv = &self.verts[v];
        if vv.spike {
            let key = self.node_keys[vv.node];
            if !(matches!(key.def, KeyDef::Triple(_))
                && self.kernel.cmp(&key, now) == Ordering::Equal)
            {
                return None;
            }
            if !key.borrowed {
                return Some(XPt::At(key));
            }
            return self.node_lines[vv.node].map(|(a, b, t)| XPt::Lines(a, b, t));
        }
        vv.exact.then_some(XPt::Lines(vv.lo, vv.right, vv.tl))
    }

    /// The exact sign of the offset-line function of line `g` at point `p` now
    /// (positive ahead of the line); see [`Wavefront::side_now`].
    fn side_of(&self, p: &XPt, g: usize, now: &Key) -> Ordering {
        match *p {
            XPt::Lines(a, b, tab) => self.kernel.side_lines(a, b, tab, g, now),
            XPt::At(key) => self.kernel.side(&key, g),
        }
    }

    /// Whether exact points `pts[i]` and `pts[j]` coincide now: one lies on the lines
    /// that define the other (two lines meeting at a point, or three lines meeting only
    /// there). `side(k, g)` is [`Wavefront::side_of`] of `pts[k]` (memoized).
    fn same_point(
        pts: &[XPt],
        i: usize,
        j: usize,
        side: &impl Fn(usize, usize) -> Ordering,
    ) -> bool {
        let on = |x: usize, g: usize| side(x, g) == Ordering::Equal;
        match pts[j] {
            XPt::Lines(c, d, _) => on(i, c) && on(i, d),
            XPt::At(key) => match pts[i] {
                XPt::Lines(a, b, _) => on(j, a) && on(j, b),
                XPt::At(_) => {
                    let KeyDef::Triple(t) = key.def else {
                        return false;
                    };
                    t.iter().all(|&g| on(i, g as usize))
                }
            },
        }
    }

    /// A line through exact point `p` that is not parallel to line `e`.
    fn across(&self, p: &XPt, e: usize) -> Option<usize> {
        let lines: Vec<usize> = match *p {
            // Two lines that turn: the other one when one is `e` (no parallel test,
            // which the filters cannot decide).
            XPt::Lines(a, b, _) if b == e => return Some(a),
            XPt::Lines(a, b, _) if a == e => return Some(b),
            XPt::Lines(a, b, _) => vec![a, b],
            XPt::At(key) => match key.def {
                KeyDef::Triple(t) => t.iter().map(|&g| g as usize).collect(),
                _ => vec![],
            },
        };
        lines
            .into_iter()
            .find(|&g| self.kernel.turn(g, e) != Ordering::Equal)
    }

    /// The exact clusters of a flat ring now: the cluster of every vertex, a
    /// representative vertex of each, and for every ring edge the clusters on it from
    /// its start to its end, in order. Points on the edge's line are ordered by the side
    /// of a line across it through one of them. `None` when a vertex has no exact
    /// description (then the float clustering decides).
    fn exact_clusters(&self, ring: &[usize], pos: &[[f64; 2]], now: &Key) -> Option<Clusters> {
        if now.def == KeyDef::Float {
            return None;
        }
        let pts: Vec<XPt> = ring
            .iter()
            .map(|&v| self.exact_point(v, now))
            .collect::<Option<_>>()?;
        // The same side tests recur (points against the lines of other points).
        let memo: std::cell::RefCell<Vec<((usize, usize), Ordering)>> = Default::default();
        let side = |k: usize, g: usize| {
            if let Some(&(_, r)) = memo.borrow().iter().find(|(x, _)| *x == (k, g)) {
                return r;
            }
            let r = self.side_of(&pts[k], g, now);
            memo.borrow_mut().push(((k, g), r));
            r
        };
        // Vertices born now at one node are at that node (no kernel call needed).
        let born_at = |i: usize| {
            let n = self.verts[ring[i]].node;
            (self.kernel.cmp(&self.node_keys[n], now) == Ordering::Equal).then_some(n)
        };
        let born: Vec<Option<usize>> = (0..ring.len()).map(born_at).collect();
        let mut reps: Vec<usize> = Vec::new();
        let mut of = vec![0usize; ring.len()];
        for i in 0..ring.len() {
            let same = |r: usize| {
                (born[i].is_some() && born[i] == born[r]) || Self::same_point(&pts, r, i, &side)
            };
            // The float positions only choose the order of the exact tests: nearest
            // first, so that a match is usually the first test.
            let mut order: Vec<usize> = (0..reps.len()).collect();
            let d2 = |c: &usize| {
                let (p, q) = (pos[reps[*c]], pos[i]);
                (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)
            };
            order.sort_by(|x, y| d2(x).total_cmp(&d2(y)));
            of[i] = match order.into_iter().find(|&c| same(reps[c])) {
                Some(c) => c,
                None => {
                    reps.push(i);
                    reps.len() - 1
                }
            };
        }
        let m = ring.len();
        let mut chains = Vec::with_capacity(m);
        for i in 0..m {
            let (a, b) = (of[i], of[(i + 1) % m]);
            if a == b {
                chains.push(vec![a]);
                continue;
            }
            if reps.len() == 2 {
                chains.push(vec![a, b]);
                continue;
            }
            let e = self.verts[ring[i]].right;
            let (ra, rb) = (reps[a], reps[b]);
            let (ga, gb) = (self.across(&pts[ra], e)?, self.across(&pts[rb], e)?);
            let (sb, sa) = (side(rb, ga), side(ra, gb));
            let mut inner: Vec<usize> = Vec::new();
            for c in 0..reps.len() {
                let rc = reps[c];
                // The order tests first: off the segment, one of them is a nonzero sign,
                // which the filters decide; being on the line is a zero, which they
                // cannot.
                if c == a
                    || c == b
                    || side(rc, ga) != sb
                    || side(rc, gb) != sa
                    || side(rc, e) != Ordering::Equal
                {
                    continue;
                }
                // Insert by distance from `a`: `c` goes before `x` iff it lies on `a`'s
                // side of the line across through `x`.
                let mut at = inner.len();
                for (k, &x) in inner.iter().enumerate() {
                    let gx = self.across(&pts[reps[x]], e)?;
                    if side(rc, gx) == side(ra, gx) {
                        at = k;
                        break;
                    }
                }
                inner.insert(at, c);
            }
            let mut chain = vec![a];
            chain.extend(inner);
            chain.push(b);
            chains.push(chain);
        }
        Some(Clusters { of, reps, chains })
    }

    fn ring(&self, start: usize) -> Vec<usize> {
        let mut out = vec![start];
        let mut v = self.verts[start].next;
        while v != start && out.len() <= self.verts.len() {
            out.push(v);
            v = self.verts[v].next;
        }
        out
    }

    /// A ring with no area left at time `t` (two vertices, or all on one line) ends
    /// now: its vertices join clusters of coincident positions, and consecutive
    /// clusters along the line are joined by arcs between the two edges over them.
    ///
    /// Only rings of at most two vertices or with a vertex between antiparallel edges
    /// (exact test) can be flat: a ring turns back on itself only there. The flatness
    /// test and the clustering are exact ([`Wavefront::flat_exact`],
    /// [`Wavefront::exact_clusters`]) unless a vertex of the ring has no exact
    /// description or `now` is a float time; then they are float, with tolerance
    /// [`MERGE_TOL`].
    fn collapse_if_flat(&mut self, v: usize, now: &Key) {
        if !self.verts[v].active {
            return;
        }
        let t = now.approx;
        let ring = self.ring(v);
        let antiparallel = |k: &usize| {
            let vk = &self.verts[*k];
            vk.turn == Ordering::Equal && self.kernel.antiparallel(vk.left, vk.right)
        };
        if ring.len() > 2 && !ring.iter().any(antiparallel) {
            return;
        }
        let pos: Vec<[f64; 2]> = ring.iter().map(|&k| self.verts[k].at(t)).collect();
        let m = ring.len();
        let tol = MERGE_TOL * self.scale;
        let flat = self.flat_exact(&ring, now).unwrap_or_else(|| {
            self.fell_back(|c| c.flatness += 1);
            // The float fallback: the mean width (area over perimeter) is below the
            // tolerance. A ring that runs around a loop twice (outer and hole fronts
            // meeting) is flat too.
            let area: f64 = (0..m)
                .map(|i| {
                    let (p, q) = (pos[i], pos[(i + 1) % m]);
                    (p[0] - pos[0][0]) * (q[1] - pos[0][1])
                        - (q[0] - pos[0][0]) * (p[1] - pos[0][1])
                })
                .sum::<f64>()
                * 0.5;
            let perimeter: f64 = (0..m)
                .map(|i| {
                    let (p, q) = (pos[i], pos[(i + 1) % m]);
                    (q[0] - p[0]).hypot(q[1] - p[1])
                })
                .sum();
            m <= 2 || area.abs() <= tol * perimeter
        });
        if !flat {
            return;
        }
        // Clusters of coincident vertices, each with one node (an existing node of a
        // member when it is already there at time t), and the clusters along every ring
        // edge: exact when every vertex has an exact description, else float.
        let exact = self.exact_clusters(&ring, &pos, now);
        let exact_pts = exact.is_some();
        let Clusters { of, reps, chains } = exact.unwrap_or_else(|| {
            self.fell_back(|c| c.clusters += 1);
            float_clusters(&pos, tol)
        });
        let mut clusters: Vec<([f64; 2], usize)> = Vec::with_capacity(reps.len());
        for (c, &r) in reps.iter().enumerate() {
            // From the lines of a member where it has them: a vertex between nearly
            // parallel lines races along them, and its float track is far off.
            let here = (0..m)
                .filter(|&i| of[i] == c)
                .find_map(|i| self.vertex_point(ring[i], now))
                .unwrap_or(pos[r]);
            let own = self.verts[ring[r]].node;
            // A vertex whose node is of this time has not moved: it is at that node.
            let node = if self.kernel.cmp(&self.node_keys[own], now) == Ordering::Equal {
                own
            } else {
                let n = self.add_node(here, &now.borrowed_at(t));
                let v = &self.verts[ring[r]];
                if exact_pts && v.exact && !v.spike {
                    self.node_lines[n] = Some((v.lo, v.right, v.tl));
                }
                n
            };
            clusters.push((here, node));
        }
        for i in 0..m {
            self.arc(ring[i], clusters[of[i]].1);
        }
        // Each ring edge runs over a chain of clusters; the zero-area ring covers every
        // piece twice (once each way), so each piece is one arc between two edges. The
        // region a wavefront edge has swept is on its right: the first edge over a piece
        // is its arc's right edge.
        let mut pieces: Vec<(usize, usize, usize, Option<usize>)> = Vec::new();
        for (i, chain) in chains.iter().enumerate() {
            let e = self.verts[ring[i]].right;
            for w in chain.windows(2) {
                let (x, y) = (w[0], w[1]);
                match pieces
                    .iter_mut()
                    .find(|p| (p.0 == x && p.1 == y) || (p.0 == y && p.1 == x))
                {
                    Some(p) => {
                        if p.3.is_none() && p.2 != e {
                            p.3 = Some(e);
                        }
                    }
                    None => pieces.push((x, y, e, None)),
                }
            }
        }
        for (x, y, e1, e2) in pieces {
            self.arcs.push(SkeletonArc {
                from: clusters[x].1,
                to: clusters[y].1,
                left_edge: e2.unwrap_or(e1),
                right_edge: e1,
            });
            self.arc_moving.push(false);
        }
        for k in ring {
            self.verts[k].active = false;
        }
    }

    fn edge_event(&mut self, a: usize, key: &Key) {
        let t = key.approx;
        let b = self.verts[a].next;
        let (pa, pb) = (self.verts[a].at(t), self.verts[b].at(t));
        // A spike tip zips up to its other end.
        let (p, at) = match (self.verts[a].spike, self.verts[b].spike) {
            (true, false) => (pb, b),
            (false, true) => (pa, a),
            _ => (
                [0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])],
                if self.verts[a].exact { a } else { b },
            ),
        };
        // A spike tip whose other end is exactly at the tip now (the front it zips up
        // has zero length): the event is the tip's own node. A node of its own there
        // would be joined to the tip's by an arc between antiparallel edges, which is
        // never merged (it is the collapse of a zero-width region), though its length
        // is zero: its float ends may then cross other arcs.
        let tip = match (self.verts[a].spike, self.verts[b].spike) {
            (true, false) => Some((a, b)),
            (false, true) => Some((b, a)),
            _ => None,
        };
        let same = tip.and_then(|(s, o)| {
            let vo = &self.verts[o];
            if !vo.exact || vo.spike {
                return None;
            }
            let xp = self.exact_point(s, key)?;
            let on = |g: usize| self.side_of(&xp, g, key) == Ordering::Equal;
            (on(vo.lo) && on(vo.right)).then_some(self.verts[s].node)
        });
        // The exact lines through the event point: those of the vertex that is there.
        let va = self.verts[at];
        let through = (va.exact && !va.spike).then_some((va.lo, va.right));
        let p = self.event_point(key, through).unwrap_or(p);
        let n = same.unwrap_or_else(|| self.add_node(p, key));
        self.arc(a, n);
        self.arc(b, n);
        if key.borrowed && same.is_none() {
            self.node_lines[n] = through.map(|(l, r)| (l, r, va.tl));
        }
        let (prev, next) = (self.verts[a].prev, self.verts[b].next);
        self.verts[a].active = false;
        self.verts[b].active = false;
        if prev == next {
            // A triangle: the third vertex arrives at the same point.
            self.arc(prev, n);
            self.verts[prev].active = false;
            return;
        }
        // The new vertex's node is the event's.
        let (left, right) = (self.verts[a].left, self.verts[b].right);
        let (c0, c1) = self.new_vertices(p, key, left, right, n, through);
        self.link(prev, c0);
        self.link(c1, next);
        let event = self.exact_point(at, key);
        let c0 = self.settle(c0, key, through, event);
        self.collapse_if_flat(c0, key);
    }

    fn split_event(&mut self, v: usize, x: usize, key: &Key) {
        let t = key.approx;
        let vv = self.verts[v];
        let lines = vv.exact.then_some((vv.lo, vv.right));
        let p = self.event_point(key, lines).unwrap_or_else(|| vv.at(t));
        let n = self.add_node(p, key);
        self.arc(v, n);
        if key.borrowed && vv.exact {
            self.node_lines[n] = Some((vv.lo, vv.right, vv.tl));
        }
        let y = self.verts[x].next;
        let e = self.verts[x].right;
        self.verts[v].active = false;
        let through = vv.exact.then_some((vv.lo, vv.right));
        let (v1, v1b) = self.new_vertices(p, key, vv.left, e, n, through);
        self.link(vv.prev, v1);
        self.link(v1b, y);
        let (v2, v2b) = self.new_vertices(p, key, e, vv.right, n, through);
        self.link(x, v2);
        self.link(v2b, vv.next);
        let event = self.exact_point(v, key);
        let v1 = self.settle(v1, key, through, event);
        let v2 = self.settle(v2, key, through, event);
        self.collapse_if_flat(v1, key);
        self.collapse_if_flat(v2, key);
    }

    /// Reflex vertices `v` and `z` meet at one point: their rings are joined there (or
    /// one ring is split in two), with the vertices `(v.left, z.right)` and
    /// `(z.left, v.right)`.
    fn vertex_event(&mut self, v: usize, z: usize, key: &Key) {
        let t = key.approx;
        let (vv, vz) = (self.verts[v], self.verts[z]);
        let lines = vv.exact.then_some((vv.lo, vv.right));
        let p = self.event_point(key, lines).unwrap_or_else(|| vv.at(t));
        let n = self.add_node(p, key);
        self.arc(v, n);
        self.arc(z, n);
        if key.borrowed && vv.exact {
            self.node_lines[n] = Some((vv.lo, vv.right, vv.tl));
        }
        self.verts[v].active = false;
        self.verts[z].active = false;
        let through = vv.exact.then_some((vv.lo, vv.right));
        let (c1, c1b) = self.new_vertices(p, key, vv.left, vz.right, n, through);
        self.link(vv.prev, c1);
        self.link(c1b, vz.next);
        let (c2, c2b) = self.new_vertices(p, key, vz.left, vv.right, n, through);
        self.link(vz.prev, c2);
        self.link(c2b, vv.next);
        let event = self.exact_point(v, key);
        let c1 = self.settle(c1, key, through, event);
        let c2 = self.settle(c2, key, through, event);
        self.collapse_if_flat(c1, key);
        self.collapse_if_flat(c2, key);
    }

    fn link(&mut self, a: usize, b: usize) {
        self.verts[a].next = b;
        self.verts[b].prev = a;
    }
}

/// The weights of the input's edges in the order of the oriented rings: edge `k` of a
/// ring of `m` vertices reversed whole is its input edge `(2m - 2 - k) % m`.
fn oriented_weights(rings: &[Vec<Point2>], reversed: &[bool], weights: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(weights.len());
    let mut start = 0;
    for (ring, &flip) in rings.iter().zip(reversed) {
        let m = ring.len();
        let w = &weights[start..start + m];
        if flip {
            out.extend((0..m).map(|k| w[(2 * m - 2 - k) % m]));
        } else {
            out.extend_from_slice(w);
        }
        start += m;
    }
    out
}

impl StraightSkeleton {
    /// The unweighted straight skeleton (every edge at speed 1).
    ///
    /// # Errors
    /// Bad coordinates, repeated consecutive vertices, fewer than 3 vertices or zero
    /// area in a ring; [`SkeletonError::NotSimple`] for rings that cross, touch or lie
    /// outside each other (checked exactly); [`SkeletonError::NoProgress`] is a bug.
    pub fn new(outer: &[Point2], holes: &[Vec<Point2>]) -> Result<Self, SkeletonError> {
        let n = outer.len() + holes.iter().map(|h| h.len()).sum::<usize>();
        Self::with_weights(outer, holes, &vec![1.0; n])
    }

    /// The weighted straight skeleton: edge `i` of the input moves at `weights[i]` (from
    /// vertex `i` to the next as given, outer ring first, then each hole's). A ring of
    /// the wrong orientation is reversed, its weights with it: the skeleton's numbering
    /// (nodes' `input_vertex`, faces' `edge`) is of the oriented rings.
    ///
    /// # Errors
    /// As [`StraightSkeleton::new`], plus a wrong number of weights or a weight that is
    /// not finite and positive, and [`SkeletonError::EnclosedByWalls`] for the rare
    /// collinear edges of different weights whose steps' walls enclose a region.
    pub fn with_weights(
        outer: &[Point2],
        holes: &[Vec<Point2>],
        weights: &[f64],
    ) -> Result<Self, SkeletonError> {
        let mut rings: Vec<Vec<Point2>> = Vec::with_capacity(1 + holes.len());
        let mut reversed = Vec::with_capacity(1 + holes.len());
        for (r, ring) in std::iter::once(outer)
            .chain(holes.iter().map(|h| h.as_slice()))
            .enumerate()
        {
            if ring.len() < 3 {
                return Err(SkeletonError::TooFewVertices {
                    ring: r,
                    count: ring.len(),
                });
            }
            for (i, p) in ring.iter().enumerate() {
                validate_point2(i, p).map_err(|source| SkeletonError::Input { ring: r, source })?;
                if *p == ring[(i + 1) % ring.len()] {
                    return Err(SkeletonError::RepeatedVertex { ring: r, index: i });
                }
            }
            let mut ring = ring.to_vec();
            let want = if r == 0 {
                Sign::Positive
            } else {
                Sign::Negative
            };
            let flip = match orientation(&ring) {
                Sign::Zero => return Err(SkeletonError::ZeroArea { ring: r }),
                s => s != want,
            };
            if flip {
                ring.reverse();
            }
            reversed.push(flip);
            rings.push(ring);
        }
        // Simple rings, apart from each other, holes inside the outer ring (exact): the
        // wavefront of other input has no meaning and would stop or cross itself.
        if !(holes.is_empty() && strictly_convex(&rings[0])) {
            let views: Vec<&[Point2]> = std::iter::once(outer)
                .chain(holes.iter().map(|h| h.as_slice()))
                .collect();
            crate::polygon::validate_rings(&views)
                .map_err(|e| SkeletonError::NotSimple(e.to_string()))?;
        }
        let total: usize = rings.iter().map(|r| r.len()).sum();
        if weights.len() != total {
            return Err(SkeletonError::WeightCount {
                expected: total,
                got: weights.len(),
            });
        }
        if let Some((edge, &value)) = weights
            .iter()
            .enumerate()
            .find(|(_, w)| !(w.is_finite() && **w > 0.0))
        {
            return Err(SkeletonError::BadWeight { edge, value });
        }
        let (min, max) = weight_bounds(&rings[0]);
        if let Some((edge, &value)) = weights
            .iter()
            .enumerate()
            .find(|(_, w)| !(min..=max).contains(*w))
        {
            return Err(SkeletonError::WeightOutOfRange {
                edge,
                value,
                min,
                max,
            });
        }
        let mut sk = StraightSkeleton {
            nodes: Vec::new(),
            arcs: Vec::new(),
            faces: Vec::new(),
            weights: oriented_weights(&rings, &reversed, weights),
            rings,
            node_keys: Vec::new(),
            node_lines: Vec::new(),
            walls: Vec::new(),
            steps: Vec::new(),
            derived: Vec::new(),
            derived_at: Vec::new(),
            fallbacks: FloatFallbacks::default(),
        };
        sk.build()?;
        Ok(sk)
    }

    /// A point, the direction (interior on the left) and the speed of line `e`: an input
    /// edge, or a wall (speed 0).
    fn line_of(&self, e: usize) -> (Point2, [f64; 2], f64) {
        let pts = self.global_points();
        if e < pts.len() {
            let (p, q) = (pts[e], pts[self.next_in_ring(e)]);
            return (p, [q.x - p.x, q.y - p.y], self.weights[e]);
        }
        let (at, edge, up) = match self.walls.get(e - pts.len()) {
            Some(w) => (pts[w.vertex], w.edge, w.up),
            None => {
                let k = e - pts.len() - self.walls.len();
                (self.derived_at[k], self.derived[k].edge, self.derived[k].up)
            }
        };
        let (_, [dx, dy], _) = self.line_of(edge);
        // Normal -+(dx, dy), so direction (-+dy, +-dx).
        let d = if up { [-dy, dx] } else { [dy, -dx] };
        (at, d, 0.0)
    }

    /// The input vertex whose wall line `e` is (`e` at least the number of input edges),
    /// if any. Arcs on a wall are traced by a vertex between a wall and an input edge:
    /// at an input vertex between collinear edges of different weights the wavefront
    /// has a step, which moves along the perpendicular there.
    pub fn wall_vertex(&self, e: usize) -> Option<usize> {
        let n = self.global_points().len();
        e.checked_sub(n)
            .and_then(|k| self.walls.get(k))
            .map(|w| w.vertex)
    }

    fn global_points(&self) -> Vec<Point2> {
        self.rings.iter().flatten().copied().collect()
    }

    /// `(start, len)` of each ring in the global numbering.
    fn ring_spans(&self) -> Vec<(usize, usize)> {
        let mut s = 0;
        self.rings
            .iter()
            .map(|r| {
                let span = (s, r.len());
                s += r.len();
                span
            })
            .collect()
    }

    fn next_in_ring(&self, i: usize) -> usize {
        for (s, n) in self.ring_spans() {
            if i >= s && i < s + n {
                return s + (i - s + 1) % n;
            }
        }
        unreachable!("vertex index out of range; this is a bug")
    }

    fn prev_in_ring(&self, i: usize) -> usize {
        for (s, n) in self.ring_spans() {
            if i >= s && i < s + n {
                return s + (i - s + n - 1) % n;
            }
        }
        unreachable!("vertex index out of range; this is a bug")
    }

    fn build(&mut self) -> Result<(), SkeletonError> {
        let pts = self.global_points();
        let n = pts.len();
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in &pts {
            lo = [lo[0].min(p.x), lo[1].min(p.y)];
            hi = [hi[0].max(p.x), hi[1].max(p.y)];
        }
        let scale = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        let mut edges = Vec::with_capacity(n);
        for i in 0..n {
            let (p, q) = (pts[i], pts[self.next_in_ring(i)]);
            let (dx, dy) = (q.x - p.x, q.y - p.y);
            let l = dx.hypot(dy);
            let u = [-dy / l, dx / l];
            edges.push(Edge {
                u,
                b: u[0] * p.x + u[1] * p.y,
                w: self.weights[i],
            });
        }
        let next: Vec<usize> = (0..n).map(|i| self.next_in_ring(i)).collect();
        // A wall at every vertex between collinear edges of one direction (exact: the
        // orientation, then coordinate comparisons).
        let mut wall_of: Vec<Option<usize>> = vec![None; n];
        for i in 0..n {
            let a = self.prev_in_ring(i);
            let (p, q, r) = (pts[a], pts[i], pts[next[i]]);
            let same_dir = q.x.partial_cmp(&p.x) == r.x.partial_cmp(&q.x)
                && q.y.partial_cmp(&p.y) == r.y.partial_cmp(&q.y);
            if orient2d(&p, &q, &r) == Sign::Zero && same_dir {
                let step = self.weights[a] != self.weights[i];
                wall_of[i] = Some(n + self.walls.len());
                self.walls.push(Wall {
                    vertex: i,
                    edge: a,
                    up: !step || self.weights[i] > self.weights[a],
                });
                self.steps.push(step);
            }
        }
        for w in &self.walls {
            let (ua, p) = (edges[w.edge].u, pts[w.vertex]);
            // The unit inward normal: -+ the edge's unit direction (ua[1], -ua[0]).
            let u = if w.up {
                [-ua[1], ua[0]]
            } else {
                [ua[1], -ua[0]]
            };
            edges.push(Edge {
                u,
                b: u[0] * p.x + u[1] * p.y,
                w: 0.0,
            });
        }
        let kernel = EventKernel::new(&pts, &next, &self.weights, &self.walls);
        let mut wf = Wavefront {
            node_keys: vec![Key::zero(); n],
            node_lines: vec![None; n],
            arc_moving: Vec::new(),
            kernel,
            edges,
            verts: Vec::with_capacity(4 * n),
            nodes: pts
                .iter()
                .enumerate()
                .map(|(i, p)| SkeletonNode {
                    position_approx: *p,
                    time: 0.0,
                    input_vertex: Some(i),
                })
                .collect(),
            arcs: Vec::new(),
            steps: self.steps.clone(),
            derived_at: Vec::new(),
            scale,
            speed_tol: 1e-12 * self.weights.iter().copied().fold(0.0, f64::max),
            fallbacks: Cell::new(FloatFallbacks::default()),
        };
        // The first and last wavefront vertex of every input vertex (two at a step).
        let mut ends = vec![(0, 0); n];
        for (i, p) in pts.iter().enumerate() {
            let prev = self.prev_in_ring(i);
            let at = [p.x, p.y];
            // Reflex or not: the exact turn of the input edges, i.e. orient2d.
            ends[i] = match wall_of[i] {
                Some(g) if self.steps[g - n] => {
                    let a = wf.new_vertex(at, 0.0, prev, g, i);
                    let b = wf.new_vertex(at, 0.0, g, i, i);
                    wf.link(a, b);
                    (a, b)
                }
                Some(g) => {
                    let a = wf.new_vertex(at, 0.0, prev, i, i);
                    let v = &mut wf.verts[a];
                    (v.lo, v.ro, v.exact) = (g, g, true);
                    v.tl = wf.kernel.turn(g, i);
                    v.tr = wf.kernel.turn(prev, g);
                    (a, a)
                }
                None => {
                    let a = wf.new_vertex(at, 0.0, prev, i, i);
                    (a, a)
                }
            };
        }
        for i in 0..n {
            wf.link(ends[i].1, ends[next[i]].0);
        }
        let mut now = Key::zero();
        let cap = 50 * n + 100;
        for _ in 0..cap {
            if !wf.verts.iter().any(|v| v.active) {
                break;
            }
            let Some((t, ev)) = wf.next_event(&now) else {
                return Err(wf.stopped());
            };
            // An event exactly now keeps now's float time (simultaneous nodes share it).
            let t = match wf.kernel.cmp(&t, &now) {
                Ordering::Less => now.borrowed_at(now.approx),
                Ordering::Equal => t.with_approx(now.approx),
                Ordering::Greater => {
                    let t = wf.kernel.refined(t);
                    t.with_approx(t.approx.max(now.approx))
                }
            };
            match ev {
                Event::Edge { a } => wf.edge_event(a, &t),
                Event::Split { v, x } => wf.split_event(v, x, &t),
                Event::Vertex { v, z } => wf.vertex_event(v, z, &t),
            }
            now = t;
        }
        if wf.verts.iter().any(|v| v.active) {
            // Out of steps with events left: a loop, whatever the vertices are between.
            let active = wf.verts.iter().filter(|v| v.active).count();
            return Err(SkeletonError::NoProgress { active });
        }
        self.nodes = wf.nodes;
        self.arcs = wf.arcs;
        self.steps = wf.steps;
        self.derived = wf.kernel.derived_walls();
        self.derived_at = wf.derived_at;
        self.fallbacks = wf.fallbacks.get();
        self.merge_coincident(&wf.node_keys, &wf.node_lines, &wf.arc_moving, &wf.kernel);
        let next: Vec<usize> = (0..n).map(|i| self.next_in_ring(i)).collect();
        let (faces, rotations) = super::faces::trace_faces(&self.nodes, &self.arcs, &next);
        self.faces = faces;
        self.fallbacks.rotations = rotations;
        Ok(())
    }

    /// Merges the two event nodes of every arc of zero duration (exactly equal event
    /// times) traced by a moving vertex: that vertex did not move, so the nodes
    /// coincide. Arcs between antiparallel edges are excluded: they are the instant
    /// collapse of a zero-width region and have a length. Then drops loops and duplicate
    /// arcs.
    fn merge_coincident(
        &mut self,
        keys: &[Key],
        lines: &[NodeLines],
        moving: &[bool],
        kernel: &EventKernel,
    ) {
        let mut parent: Vec<usize> = (0..self.nodes.len()).collect();
        fn find(p: &mut [usize], mut i: usize) -> usize {
            while p[i] != i {
                p[i] = p[p[i]];
                i = p[i];
            }
            i
        }
        for (a, &moving) in self.arcs.iter().zip(moving) {
            let (na, nb) = (self.nodes[a.from], self.nodes[a.to]);
            if moving
                && na.input_vertex.is_none()
                && nb.input_vertex.is_none()
                && !kernel.antiparallel(a.left_edge, a.right_edge)
                && kernel.cmp(&keys[a.from], &keys[a.to]) == Ordering::Equal
            {
                let (ra, rb) = (find(&mut parent, a.from), find(&mut parent, a.to));
                if ra != rb {
                    parent[ra.max(rb)] = ra.min(rb);
                }
            }
        }
        let mut remap = vec![usize::MAX; self.nodes.len()];
        let mut nodes = Vec::new();
        let mut node_keys = Vec::new();
        let mut node_lines: Vec<NodeLines> = Vec::new();
        for i in 0..self.nodes.len() {
            let r = find(&mut parent, i);
            if remap[r] == usize::MAX {
                remap[r] = nodes.len();
                nodes.push(self.nodes[r]);
                node_keys.push(keys[r]);
                node_lines.push(None);
            }
            remap[i] = remap[r];
            // Merged nodes coincide: the lines of any member describe the point, at
            // the time of the representative's key (equal to the member's).
            if node_lines[remap[i]].is_none() && keys[r].borrowed {
                node_lines[remap[i]] = lines[i].filter(|_| keys[i].def != KeyDef::Float);
            }
        }
        let mut arcs: Vec<SkeletonArc> = Vec::new();
        // Arcs on a step wall bound its zero-area face: two of them may join the same
        // nodes and both stay.
        let n = self.global_points().len();
        let wall = |a: &SkeletonArc| a.left_edge >= n || a.right_edge >= n;
        for a in &self.arcs {
            let (from, to) = (remap[a.from], remap[a.to]);
            if from == to {
                continue;
            }
            let dup = !wall(a)
                && arcs.iter().any(|b| {
                    !wall(b) && ((b.from == from && b.to == to) || (b.from == to && b.to == from))
                });
            if !dup {
                arcs.push(SkeletonArc { from, to, ..*a });
            }
        }
        self.nodes = nodes;
        self.node_keys = node_keys;
        self.node_lines = node_lines;
        self.arcs = arcs;
    }

    /// How often this build decided something in floats (see [`FloatFallbacks`]).
    pub fn float_fallbacks(&self) -> FloatFallbacks {
        self.fallbacks
    }

    /// Nodes that are events (not input vertices).
    pub fn interior_nodes(&self) -> impl Iterator<Item = &SkeletonNode> {
        self.nodes.iter().filter(|n| n.input_vertex.is_none())
    }

    /// The node with the largest offset time. For a convex polygon with unit weights
    /// its position is a Chebyshev centre and its time the MIC radius.
    pub fn deepest_node(&self) -> Option<&SkeletonNode> {
        self.interior_nodes()
            .max_by(|a, b| a.time.total_cmp(&b.time))
    }

    /// Checks the planar structure: every input vertex has one arc (two at a step); arcs go
    /// forward in time (within a relative 1e-7); `nodes - arcs = 1 - holes - steps` (Euler,
    /// a step's face counted); no two arcs cross by more than the check's tolerance `1e-7`
    /// times the polygon's extent (each endpoint that far from the other arc's line, for
    /// arcs longer than the tolerance and without endpoints that close: node positions are
    /// float constructions, and simultaneous-looking events of rounded input, such as a
    /// regular n-gon's, leave nodes far closer than their error; an arc ending on a step's
    /// zero-width face is not tested against that face's arcs); every face closes; face
    /// areas add up to the polygon's; every arc endpoint lies on the offset lines of both
    /// its edges (a wall's line does not move).
    ///
    /// # Errors
    /// [`SkeletonError::Invalid`] naming the first failed check.
    pub fn validate(&self) -> Result<(), SkeletonError> {
        // The float checks multiply coordinates, which underflows or overflows for tiny
        // or huge input: they run on a copy scaled by a power of two (exactly) to an
        // extent near 1. The weights scale with the coordinates, so the times, which
        // [`WEIGHT_RANGE`] keeps floats, stay as they are.
        let scale = self
            .global_points()
            .iter()
            .map(|p| p.x.abs().max(p.y.abs()))
            .fold(0.0, f64::max);
        // The binary exponent (input magnitudes are normal floats).
        let e = ((scale.to_bits() >> 52) & 0x7ff) as i32 - 1023;
        if (-16..=16).contains(&e) {
            return self.validate_float();
        }
        let f = 2f64.powi(-e);
        let at = |p: Point2| Point2::new(p.x * f, p.y * f);
        let mut unit = self.clone();
        for r in &mut unit.rings {
            for p in r.iter_mut() {
                *p = at(*p);
            }
        }
        for node in &mut unit.nodes {
            node.position_approx = at(node.position_approx);
        }
        for w in &mut unit.weights {
            *w *= f;
        }
        for p in &mut unit.derived_at {
            *p = at(*p);
        }
        unit.validate_float()
    }

    /// [`Self::validate`] at the skeleton's own scale.
    fn validate_float(&self) -> Result<(), SkeletonError> {
        let bad = |m: String| Err(SkeletonError::Invalid(m));
        let pts = self.global_points();
        let n = pts.len();
        let holes = self.rings.len() - 1;
        let scale = pts
            .iter()
            .map(|p| p.x.abs().max(p.y.abs()))
            .fold(0.0, f64::max);
        let tol = 1e-7 * scale;
        let mut degree = vec![0usize; self.nodes.len()];
        for (k, a) in self.arcs.iter().enumerate() {
            degree[a.from] += 1;
            degree[a.to] += 1;
            let (f, t) = (self.nodes[a.from], self.nodes[a.to]);
            // Times are floats within a relative 2^-38 of the exact ones.
            if f.time > t.time + 1e-7 * f.time.max(t.time) {
                return bad(format!("arc {k} goes back in time"));
            }
            for node in [f, t] {
                for e in [a.left_edge, a.right_edge] {
                    let (p, [dx, dy], w) = self.line_of(e);
                    let d = (dx * (node.position_approx.y - p.y)
                        - dy * (node.position_approx.x - p.x))
                        / dx.hypot(dy);
                    if (d - w * node.time).abs() > tol {
                        return bad(format!(
                            "arc {k}: a node is off the offset line of edge {e}"
                        ));
                    }
                }
            }
        }
        let mut want = vec![1usize; n];
        for (w, _) in self.walls.iter().zip(&self.steps).filter(|(_, s)| **s) {
            want[w.vertex] = 2;
        }
        for (k, node) in self.nodes.iter().enumerate() {
            if node.input_vertex.is_some_and(|i| degree[k] != want[i]) {
                return bad(format!("input vertex {k} has {} arcs", degree[k]));
            }
            if node.input_vertex.is_none() && degree[k] < 2 {
                return bad(format!("event node {k} has {} arcs", degree[k]));
            }
        }
        // A step wall bounds a face of its own (of zero area), unless it lived for an
        // instant only (its arcs had no length and were dropped).
        let mut steps: Vec<usize> = self
            .arcs
            .iter()
            .map(|a| a.left_edge.max(a.right_edge))
            .filter(|&e| e >= n)
            .collect();
        steps.sort_unstable();
        steps.dedup();
        let steps = steps.len();
        if self.nodes.len() + holes + steps != self.arcs.len() + 1 {
            return bad(format!(
                "Euler: {} nodes, {} arcs, {holes} holes, {steps} steps",
                self.nodes.len(),
                self.arcs.len()
            ));
        }
        let long = |a: &SkeletonArc| {
            let (p, q) = (
                self.nodes[a.from].position_approx,
                self.nodes[a.to].position_approx,
            );
            (p.x - q.x).hypot(p.y - q.y) > tol
        };
        // The face of a step wall has zero width: its two sides are traced separately, and
        // a node of one side may lie inside an arc of the other. An arc with an endpoint
        // on that face meets the wall line there only, so such pairs are not tested.
        let wall_of = |a: &SkeletonArc| Some(a.left_edge.max(a.right_edge)).filter(|&e| e >= n);
        let mut on_wall: Vec<Vec<usize>> = vec![Vec::new(); self.nodes.len()];
        for a in &self.arcs {
            if let Some(g) = wall_of(a) {
                on_wall[a.from].push(g);
                on_wall[a.to].push(g);
            }
        }
        let touches = |a: &SkeletonArc, b: &SkeletonArc| {
            wall_of(a).is_some_and(|g| on_wall[b.from].contains(&g) || on_wall[b.to].contains(&g))
        };
        for (i, a) in self.arcs.iter().enumerate() {
            if !long(a) {
                continue;
            }
            for b in &self.arcs[i + 1..] {
                if touches(a, b) || touches(b, a) {
                    continue;
                }
                let near = |x: usize, y: usize| {
                    let (p, q) = (self.nodes[x].position_approx, self.nodes[y].position_approx);
                    (p.x - q.x).hypot(p.y - q.y) <= tol
                };
                if [a.from, a.to]
                    .iter()
                    .any(|&x| near(x, b.from) || near(x, b.to))
                    || !long(b)
                {
                    continue;
                }
                // The side of node `r` of the arc `(x, y)`, zero within the tolerance: a
                // node may lie on another arc (a near-simultaneous event), and its float
                // position then falls on either side.
                let side = |x: usize, y: usize, r: usize| {
                    let (p, q, r) = (
                        self.nodes[x].position_approx,
                        self.nodes[y].position_approx,
                        self.nodes[r].position_approx,
                    );
                    let d = ((q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x))
                        / (q.x - p.x).hypot(q.y - p.y);
                    if d.abs() <= tol {
                        Ordering::Equal
                    } else {
                        d.total_cmp(&0.0)
                    }
                };
                let o1 = side(a.from, a.to, b.from);
                let o2 = side(a.from, a.to, b.to);
                let o3 = side(b.from, b.to, a.from);
                let o4 = side(b.from, b.to, a.to);
                let zero = Ordering::Equal;
                if o1 != zero && o2 != zero && o1 != o2 && o3 != zero && o4 != zero && o3 != o4 {
                    return bad(format!("arcs {:?} and {:?} cross", a, b));
                }
            }
        }
        let area = |ring: &[Point2]| {
            let m = ring.len();
            (0..m)
                .map(|i| {
                    let (p, q) = (ring[i], ring[(i + 1) % m]);
                    (p.x - ring[0].x) * (q.y - ring[0].y) - (q.x - ring[0].x) * (p.y - ring[0].y)
                })
                .sum::<f64>()
                / 2.0
        };
        let polygon_area: f64 = self.rings.iter().map(|r| area(r)).sum();
        let mut faces_area = 0.0;
        let mut face_sides = 0;
        if self.faces.len() != n {
            return bad(format!("{} faces for {n} edges", self.faces.len()));
        }
        for f in &self.faces {
            let ring: Vec<Point2> = f
                .nodes
                .iter()
                .map(|&k| self.nodes[k].position_approx)
                .collect();
            // After the input edge, every step is along an arc with the face on its left.
            let m = f.nodes.len();
            let along = |k: usize| {
                let (p, q) = (f.nodes[k], f.nodes[(k + 1) % m]);
                self.arcs.iter().any(|a| {
                    (a.left_edge == f.edge && a.from == p && a.to == q)
                        || (a.right_edge == f.edge && a.from == q && a.to == p)
                })
            };
            if m < 3 || !(1..m).all(along) {
                return bad(format!("face of edge {} does not close", f.edge));
            }
            face_sides += m - 1;
            let a = area(&ring);
            if a < -tol * scale {
                return bad(format!("face of edge {} has negative area {a}", f.edge));
            }
            faces_area += a;
        }
        // Every side of an arc on an input edge's face is on that face: a face that
        // reaches around a hole runs along the arc between its parts twice.
        let arc_sides: usize = self
            .arcs
            .iter()
            .map(|a| usize::from(a.left_edge < n) + usize::from(a.right_edge < n))
            .sum();
        if face_sides != arc_sides {
            return bad(format!(
                "the faces run along {face_sides} sides of arcs, the arcs have {arc_sides}"
            ));
        }
        if (faces_area - polygon_area).abs() > 1e-9 * polygon_area.abs().max(scale * scale * 1e-6) {
            return bad(format!(
                "faces cover {faces_area}, the polygon {polygon_area}"
            ));
        }
        Ok(())
    }

    /// The exact counterpart of the offset-line check of [`StraightSkeleton::validate`]:
    /// every event node that three offset lines define (its time `T / D` and its point)
    /// lies exactly on the offset lines of both edges of every arc at it, at its time.
    /// That is CGAL's invariant "a node's time is its distance to its defining edges
    /// over their weights", decided by the exact predicates rather than a tolerance.
    /// A node that took the time of another event (an edge whose lines meet at all
    /// times, a spike zipping up, a flat collapse) is checked at the point where two
    /// lines of the vertex that made it meet at that time. Nodes of float events, and
    /// nodes of a borrowed time without such lines, are skipped; the result counts the
    /// checked nodes (all event nodes in the 20 000 stress builds).
    ///
    /// # Errors
    /// [`SkeletonError::Invalid`] naming the first node off a line.
    pub fn validate_exact(&self) -> Result<usize, SkeletonError> {
        let pts = self.global_points();
        let next: Vec<usize> = (0..pts.len()).map(|i| self.next_in_ring(i)).collect();
        let mut kernel = EventKernel::new(&pts, &next, &self.weights, &self.walls);
        for d in &self.derived {
            kernel.add_derived(*d);
        }
        let mut checked = vec![false; self.nodes.len()];
        for (k, a) in self.arcs.iter().enumerate() {
            for node in [a.from, a.to] {
                for e in [a.left_edge, a.right_edge] {
                    let key = &self.node_keys[node];
                    let on = kernel.on_line(key, e).or_else(|| {
                        let (l, r, t) =
                            self.node_lines[node].filter(|_| key.def != KeyDef::Float)?;
                        Some(kernel.side_lines(l, r, t, e, key) == Ordering::Equal)
                    });
                    match on {
                        Some(true) => checked[node] = true,
                        Some(false) => {
                            return Err(SkeletonError::Invalid(format!(
                                "arc {k}: node {node} is not exactly on the offset line of edge {e}"
                            )))
                        }
                        None => {}
                    }
                }
            }
        }
        Ok(checked.iter().filter(|c| **c).count())
    }

    /// An SVG picture: the polygon, its skeleton arcs and the nodes.
    pub fn to_svg(&self) -> String {
        let pts = self.global_points();
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in &pts {
            lo = [lo[0].min(p.x), lo[1].min(p.y)];
            hi = [hi[0].max(p.x), hi[1].max(p.y)];
        }
        let size = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(f64::MIN_POSITIVE);
        let s = 800.0 / size;
        let tx = |p: &Point2| (20.0 + (p.x - lo[0]) * s, 20.0 + (hi[1] - p.y) * s);
        let mut out = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0}\" height=\"{:.0}\">\n",
            40.0 + (hi[0] - lo[0]) * s,
            40.0 + (hi[1] - lo[1]) * s
        );
        for ring in &self.rings {
            let d: Vec<String> = ring
                .iter()
                .map(|p| {
                    let (x, y) = tx(p);
                    format!("{x:.2},{y:.2}")
                })
                .collect();
            out += &format!(
                "<polygon points=\"{}\" fill=\"none\" stroke=\"black\" stroke-width=\"1.5\"/>\n",
                d.join(" ")
            );
        }
        for a in &self.arcs {
            let (x1, y1) = tx(&self.nodes[a.from].position_approx);
            let (x2, y2) = tx(&self.nodes[a.to].position_approx);
            out += &format!(
                "<line x1=\"{x1:.2}\" y1=\"{y1:.2}\" x2=\"{x2:.2}\" y2=\"{y2:.2}\" stroke=\"#c0392b\" stroke-width=\"1\"/>\n"
            );
        }
        for node in self.interior_nodes() {
            let (x, y) = tx(&node.position_approx);
            out += &format!("<circle cx=\"{x:.2}\" cy=\"{y:.2}\" r=\"2\" fill=\"#2c3e50\"/>\n");
        }
        out + "</svg>\n"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(w: f64, h: f64) -> Vec<Point2> {
        vec![
            Point2::new(0.0, 0.0),
            Point2::new(w, 0.0),
            Point2::new(w, h),
            Point2::new(0.0, h),
        ]
    }

    #[test]
    fn rectangle_has_two_nodes_and_a_ridge() {
        let sk = StraightSkeleton::new(&rect(4.0, 2.0), &[]).unwrap();
        sk.validate().unwrap();
        let inner: Vec<_> = sk.interior_nodes().collect();
        assert_eq!(inner.len(), 2);
        for node in inner {
            assert!((node.time - 1.0).abs() < 1e-12);
            assert!((node.position_approx.y - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn square_has_one_centre_node() {
        let sk = StraightSkeleton::new(&rect(2.0, 2.0), &[]).unwrap();
        sk.validate().unwrap();
        assert_eq!(sk.interior_nodes().count(), 1);
        assert_eq!(sk.arcs.len(), 4);
    }

    #[test]
    fn triangle_single_node_at_incentre() {
        let t = [
            Point2::new(0.0, 0.0),
            Point2::new(3.0, 0.0),
            Point2::new(0.0, 4.0),
        ];
        let sk = StraightSkeleton::new(&t, &[]).unwrap();
        sk.validate().unwrap();
        let d = sk.deepest_node().unwrap();
        assert!((d.time - 1.0).abs() < 1e-12);
        assert!((d.position_approx.x - 1.0).abs() < 1e-12);
    }
}
