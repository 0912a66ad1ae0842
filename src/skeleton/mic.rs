//! Maximum inscribed circles (MIC).
//!
//! - [`convex_mic`]: the Chebyshev centre of a convex ring as a 3-variable linear program
//!   (Seidel's algorithm, `lp.rs`), linear expected time, no allocation beyond two
//!   small buffers.
//! - [`polygon_mic`]: any simple polygon with holes. The largest empty disc centred
//!   inside, where the distance is to boundary *segments*, so reflex vertices act as
//!   point sites. Branch and bound over square cells (the signed distance is
//!   1-Lipschitz, so `f(centre) + half-diagonal` bounds a cell), then a local
//!   sequential-LP polish. The returned `gap` is the proven bound left by the search.
//!
//! Both certify the returned disc with exact arithmetic on the `f64` values (`exact.rs`):
//! the radius is the minimum of certified lower bounds of the distances, then checked
//! again by the exact clearance signs. `shrink` says how far that moved the radius below
//! the float evaluation at the same centre.

use super::exact::{
    line_clearance_ord, line_distance_lower, segment_clearance_ord, segment_distance_lower,
};
use super::lp::{self, Bounds, Line};
use crate::predicates::domain::validate_point2;
use crate::predicates::kernel::{Exact, Kernel, Naive};
use crate::predicates::{orient2d, InputError, Point2, Sign};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A disc inside a polygon: a construction, certified inside by exact arithmetic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    /// The centre (a float construction).
    pub center_approx: Point2,
    /// The radius; the disc of this radius at `center_approx` is inside, exactly.
    pub radius: f64,
    /// Upper bound on `optimal radius - radius`. For [`convex_mic`] it is the shrink plus
    /// the LP's own float rounding (the optimum itself is not exact).
    pub gap: f64,
    /// How much the certification lowered the radius below the float distance from
    /// `center_approx` to the boundary (a few ulps).
    pub shrink: f64,
}

/// Why no MIC could be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MicError {
    #[error("ring {ring}: {count} distinct vertices, at least 3 are needed")]
    TooFewVertices { ring: usize, count: usize },
    #[error("ring {ring}: {source}")]
    Input {
        ring: usize,
        #[source]
        source: InputError,
    },
    #[error(
        "vertex {index} is a reflex vertex or a spike: the ring is not convex counterclockwise"
    )]
    NotConvex { index: usize },
    #[error("the ring turns {turns} times around its interior: it is not a simple convex ring")]
    NotSimple { turns: usize },
    #[error("ring {ring} has zero area")]
    ZeroArea { ring: usize },
    #[error("no disc of positive radius could be certified (the polygon is too thin for f64)")]
    TooThin,
    #[error("the certified disc failed its exact check at edge {edge}; this is a bug")]
    CertificationFailed { edge: usize },
}

/// Options of [`polygon_mic_with`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct MicOptions {
    /// Target gap relative to the bounding-box size (default `1e-9`).
    pub rel_tolerance: f64,
    /// Cells the branch and bound may split before it stops with a larger gap
    /// (default `200_000`).
    pub max_cells: usize,
}

impl Default for MicOptions {
    fn default() -> Self {
        MicOptions {
            rel_tolerance: 1e-9,
            max_cells: 200_000,
        }
    }
}

impl MicOptions {
    pub fn with_rel_tolerance(mut self, v: f64) -> Self {
        self.rel_tolerance = v;
        self
    }
    pub fn with_max_cells(mut self, v: usize) -> Self {
        self.max_cells = v;
        self
    }
}

/// Validates coordinates and drops consecutive exact duplicates (also last == first).
fn clean_ring(ring: &[Point2], index: usize) -> Result<Vec<Point2>, MicError> {
    let mut out: Vec<Point2> = Vec::with_capacity(ring.len());
    for (i, p) in ring.iter().enumerate() {
        validate_point2(i, p).map_err(|source| MicError::Input {
            ring: index,
            source,
        })?;
        if out.last() != Some(p) {
            out.push(*p);
        }
    }
    while out.len() > 1 && out.first() == out.last() {
        out.pop();
    }
    if out.len() < 3 {
        return Err(MicError::TooFewVertices {
            ring: index,
            count: out.len(),
        });
    }
    Ok(out)
}

/// Upper half of the direction circle: angle in `[0, pi)`. Exact (signs of differences).
fn upper_half(a: &Point2, b: &Point2) -> bool {
    b.y > a.y || (b.y == a.y && b.x > a.x)
}

/// `Ok` when the ring (distinct consecutive vertices) is convex and counterclockwise,
/// collinear vertices allowed; every decision is a sign of `K` (exact for the engine).
fn check_convex<K: Kernel>(ring: &[Point2]) -> Result<(), MicError> {
    let n = ring.len();
    let mut wraps = 0;
    let mut any_turn = false;
    for i in 0..n {
        let (a, b, c) = (&ring[(i + n - 1) % n], &ring[i], &ring[(i + 1) % n]);
        match K::orient2d(a, b, c) {
            Sign::Negative => return Err(MicError::NotConvex { index: i }),
            Sign::Zero => {
                // Collinear: fine when going on, a spike when turning back.
                let same = (b.x > a.x) == (c.x > b.x)
                    && (b.x < a.x) == (c.x < b.x)
                    && (b.y > a.y) == (c.y > b.y)
                    && (b.y < a.y) == (c.y < b.y);
                if !same {
                    return Err(MicError::NotConvex { index: i });
                }
            }
            Sign::Positive => any_turn = true,
        }
        // Left turns only: the edge direction angle increases; count passes through 0.
        if !upper_half(a, b) && upper_half(b, c) {
            wraps += 1;
        }
    }
    if !any_turn {
        return Err(MicError::ZeroArea { ring: 0 });
    }
    if wraps != 1 {
        return Err(MicError::NotSimple { turns: wraps });
    }
    Ok(())
}

fn bbox(points: &[Point2]) -> ([f64; 2], [f64; 2]) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in points {
        lo[0] = lo[0].min(p.x);
        lo[1] = lo[1].min(p.y);
        hi[0] = hi[0].max(p.x);
        hi[1] = hi[1].max(p.y);
    }
    (lo, hi)
}

/// The MIC (Chebyshev centre) of a convex counterclockwise ring.
///
/// Collinear consecutive vertices, very short edges and repeated vertices are accepted.
/// The result's disc lies inside the ring under an exact check.
///
/// # Errors
/// A typed [`MicError`]: bad coordinates (naming the vertex), fewer than 3 distinct
/// vertices, a reflex vertex, a ring that winds more than once, zero area, or a ring so
/// thin that no positive radius can be certified.
pub fn convex_mic(ring: &[Point2]) -> Result<Circle, MicError> {
    convex_mic_with_kernel::<Exact>(ring)
}

/// [`convex_mic`] with float orientations and no exact certification: the disc is the
/// float evaluation at the LP's centre. For the stress suite's stability comparison
/// only: the disc may poke out of the ring.
#[doc(hidden)]
pub fn convex_mic_naive(ring: &[Point2]) -> Result<Circle, MicError> {
    convex_mic_with_kernel::<Naive>(ring)
}

fn convex_mic_with_kernel<K: Kernel>(ring: &[Point2]) -> Result<Circle, MicError> {
    let ring = clean_ring(ring, 0)?;
    check_convex::<K>(&ring)?;
    convex_mic_checked::<K>(&ring)
}

/// `2^k` such that dividing every coordinate by it is exact and brings the largest
/// magnitude near 1, when the ring is so large or small that float bounds would overflow
/// or underflow. Scaling every input and output by a power of two changes no exact sign.
fn normalising_scale(ring: &[Point2]) -> Option<f64> {
    let m = ring
        .iter()
        .map(|p| p.x.abs().max(p.y.abs()))
        .fold(0.0, f64::max);
    if (1e-60..=1e60).contains(&m) {
        return None;
    }
    let s = 2f64.powi(m.log2().floor() as i32);
    let exact = |v: f64| {
        let t = v / s;
        t * s == v && (t == 0.0 || t.abs() >= f64::MIN_POSITIVE)
    };
    ring.iter().all(|p| exact(p.x) && exact(p.y)).then_some(s)
}

/// [`convex_mic`] on a ring already cleaned and checked.
fn convex_mic_checked<K: Kernel>(ring: &[Point2]) -> Result<Circle, MicError> {
    if let Some(s) = normalising_scale(ring) {
        let scaled: Vec<Point2> = ring.iter().map(|p| Point2::new(p.x / s, p.y / s)).collect();
        let c = convex_mic_core::<K>(&scaled)?;
        let back = Circle {
            center_approx: Point2::new(c.center_approx.x * s, c.center_approx.y * s),
            radius: c.radius * s,
            gap: c.gap * s,
            shrink: c.shrink * s,
        };
        // Exact when nothing underflowed; otherwise certify again in the original frame.
        if !K::EXACT
            || back.radius / s == c.radius
                && back.center_approx.x / s == c.center_approx.x
                && back.center_approx.y / s == c.center_approx.y
        {
            return Ok(back);
        }
        let r = shrink_until(back.radius, |r| {
            (0..ring.len()).find(|&i| {
                line_clearance_ord(
                    &ring[i],
                    &ring[(i + 1) % ring.len()],
                    &back.center_approx,
                    r,
                ) == Ordering::Less
            })
        })?;
        return Ok(Circle { radius: r, ..back });
    }
    convex_mic_core::<K>(ring)
}

fn convex_mic_core<K: Kernel>(ring: &[Point2]) -> Result<Circle, MicError> {
    let (lo, hi) = bbox(ring);
    // Work relative to the box centre: small magnitudes, better conditioned lines.
    let o = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
    // The LP's lines: a run of nearly collinear edges is one line, from the run's first
    // vertex to its last. Two lines of almost one direction meet at a badly placed
    // bisector (the difference of two nearly equal unit normals), which can cut the
    // optimum off (seen: 8e-6 of the radius lost on a ring with edges bent by 1e-13).
    // The chord moves the optimum by about the bend, far below that; the disc is then
    // certified against every edge of the ring.
    let corners = lp_corners(ring);
    let m = corners.len();
    let mut lines = Vec::with_capacity(m);
    for k in 0..m {
        let (p, q) = (&ring[corners[k]], &ring[corners[(k + 1) % m]]);
        let (dx, dy) = (q.x - p.x, q.y - p.y);
        let len = dx.hypot(dy);
        let u = [-dy / len, dx / len];
        lines.push(Line {
            u,
            b: u[0] * (p.x - o[0]) + u[1] * (p.y - o[1]),
        });
    }
    let bounds = Bounds {
        lo: [lo[0] - o[0], lo[1] - o[1]],
        hi: [hi[0] - o[0], hi[1] - o[1]],
        r_max: (hi[0] - lo[0]).max(hi[1] - lo[1]),
    };
    let mut order = Vec::with_capacity(m);
    lp::shuffled(m, &mut order);
    let mut scratch = Vec::with_capacity(m + 1);
    let (x, r_lp) = lp::chebyshev(&lines, &order, &bounds, &mut scratch);
    let center = Point2::new(x[0] + o[0], x[1] + o[1]);
    if K::EXACT {
        certify_convex(ring, center, r_lp)
    } else {
        float_convex(ring, center, r_lp)
    }
}

/// The vertices of a convex ring where its direction turns by more than about 1e-9
/// radians (a float construction: it only chooses the LP's lines); all of them when fewer
/// than three would be left.
fn lp_corners(ring: &[Point2]) -> Vec<usize> {
    const BEND2: f64 = 1e-18;
    let n = ring.len();
    // |u x v| <= 1e-9 |u| |v| (squared: no square roots) and u . v > 0.
    let turns = |i: usize| {
        let (a, b, c) = (&ring[(i + n - 1) % n], &ring[i], &ring[(i + 1) % n]);
        let (ux, uy, vx, vy) = (b.x - a.x, b.y - a.y, c.x - b.x, c.y - b.y);
        let cross = ux * vy - uy * vx;
        !(cross * cross <= BEND2 * (ux * ux + uy * uy) * (vx * vx + vy * vy)
            && ux * vx + uy * vy > 0.0)
    };
    let corners: Vec<usize> = (0..n).filter(|&i| turns(i)).collect();
    if corners.len() >= 3 {
        corners
    } else {
        (0..n).collect()
    }
}

/// The naive variant's result: the float distance from `center` to the nearest edge
/// line, unchecked (a NaN passes through).
fn float_convex(ring: &[Point2], center: Point2, r_lp: f64) -> Result<Circle, MicError> {
    let n = ring.len();
    let mut r = f64::INFINITY;
    for i in 0..n {
        let (p, q) = (&ring[i], &ring[(i + 1) % n]);
        let (dx, dy) = (q.x - p.x, q.y - p.y);
        let d = (dx * (center.y - p.y) - dy * (center.x - p.x)) / dx.hypot(dy);
        r = if d < r || d.is_nan() { d } else { r };
    }
    if r <= 0.0 {
        return Err(MicError::TooThin);
    }
    Ok(Circle {
        center_approx: center,
        radius: r,
        gap: (r_lp - r).max(0.0),
        shrink: 0.0,
    })
}

/// The certified radius at `center`, the shrink and the gap, or an error.
fn certify_convex(ring: &[Point2], center: Point2, r_lp: f64) -> Result<Circle, MicError> {
    let n = ring.len();
    let mut r = f64::INFINITY;
    let mut r_float = f64::INFINITY;
    for i in 0..n {
        let (p, q) = (&ring[i], &ring[(i + 1) % n]);
        let lb = line_distance_lower(p, q, &center).ok_or(MicError::TooThin)?;
        r = r.min(lb);
        let (dx, dy) = (q.x - p.x, q.y - p.y);
        r_float = r_float.min((dx * (center.y - p.y) - dy * (center.x - p.x)) / dx.hypot(dy));
    }
    let r = shrink_until(r, |r| {
        (0..n).find(|&i| {
            line_clearance_ord(&ring[i], &ring[(i + 1) % n], &center, r) == Ordering::Less
        })
    })?;
    Ok(Circle {
        center_approx: center,
        radius: r,
        gap: (r_lp.max(r_float) - r).max(0.0),
        shrink: (r_float - r).max(0.0),
    })
}

/// Lowers `r` by ulps until `failing(r)` finds no failing edge (the certified lower
/// bounds make the first try pass; the loop is a safety net).
fn shrink_until(mut r: f64, failing: impl Fn(f64) -> Option<usize>) -> Result<f64, MicError> {
    for _ in 0..64 {
        match failing(r) {
            None => return Ok(r),
            Some(edge) => {
                if r <= 0.0 {
                    return Err(MicError::CertificationFailed { edge });
                }
                r = next_down(r);
            }
        }
    }
    Err(MicError::CertificationFailed { edge: 0 })
}

fn next_down(r: f64) -> f64 {
    if r > 0.0 {
        f64::from_bits(r.to_bits() - 1)
    } else {
        0.0
    }
}

/// `true` when the closed disc `(center, r)` lies inside the convex counterclockwise
/// ring, decided exactly: the signed distance to every edge line is at least `r`.
pub fn disc_inside_convex(ring: &[Point2], center: &Point2, r: f64) -> bool {
    let n = ring.len();
    r >= 0.0
        && (0..n).all(|i| {
            let (p, q) = (&ring[i], &ring[(i + 1) % n]);
            p == q || line_clearance_ord(p, q, center, r) != Ordering::Less
        })
}

/// `true` when `c` is strictly inside the polygon (outer ring and holes, any
/// orientation), by exact crossing parity. Points on the boundary count as outside only
/// if they are exactly on it — callers pair this with a positive clearance.
pub fn point_in_polygon(outer: &[Point2], holes: &[Vec<Point2>], c: &Point2) -> bool {
    let mut inside = false;
    for ring in std::iter::once(outer).chain(holes.iter().map(|h| h.as_slice())) {
        let n = ring.len();
        for i in 0..n {
            let (a, b) = (&ring[i], &ring[(i + 1) % n]);
            let up = a.y <= c.y && c.y < b.y;
            let down = b.y <= c.y && c.y < a.y;
            if (up && orient2d(a, b, c) == Sign::Positive)
                || (down && orient2d(a, b, c) == Sign::Negative)
            {
                inside = !inside;
            }
        }
    }
    inside
}

/// `true` when the closed disc `(center, r)` lies inside the polygon with holes,
/// decided exactly: the centre is inside and every boundary segment is at distance at
/// least `r`.
pub fn disc_inside_polygon(
    outer: &[Point2],
    holes: &[Vec<Point2>],
    center: &Point2,
    r: f64,
) -> bool {
    r >= 0.0
        && point_in_polygon(outer, holes, center)
        && segments(outer, holes)
            .all(|(p, q)| segment_clearance_ord(p, q, center, r) != Ordering::Less)
}

fn segments<'a>(
    outer: &'a [Point2],
    holes: &'a [Vec<Point2>],
) -> impl Iterator<Item = (&'a Point2, &'a Point2)> + 'a {
    std::iter::once(outer)
        .chain(holes.iter().map(|h| h.as_slice()))
        .flat_map(|ring| {
            let n = ring.len();
            (0..n).map(move |i| (&ring[i], &ring[(i + 1) % n]))
        })
        .filter(|(p, q)| p != q)
}

/// Orientation of a simple ring by `K` (exact for the engine): the turn at its
/// lowest-leftmost vertex.
fn ring_orientation<K: Kernel>(ring: &[Point2]) -> Sign {
    let n = ring.len();
    let mut k = 0;
    for i in 1..n {
        let (a, b) = (&ring[i], &ring[k]);
        if (a.x, a.y) < (b.x, b.y) {
            k = i;
        }
    }
    K::orient2d(&ring[(k + n - 1) % n], &ring[k], &ring[(k + 1) % n])
}

/// The MIC of a simple polygon with holes, with default [`MicOptions`].
///
/// # Errors
/// As [`convex_mic`] for each ring (the ring index is named), plus zero-area rings.
pub fn polygon_mic(outer: &[Point2], holes: &[Vec<Point2>]) -> Result<Circle, MicError> {
    polygon_mic_with(outer, holes, &MicOptions::default())
}

/// The MIC of a simple polygon with holes (orientations are normalised here). Convex
/// rings without holes take the [`convex_mic`] path.
///
/// # Errors
/// See [`polygon_mic`].
pub fn polygon_mic_with(
    outer: &[Point2],
    holes: &[Vec<Point2>],
    options: &MicOptions,
) -> Result<Circle, MicError> {
    polygon_mic_with_kernel::<Exact>(outer, holes, options)
}

/// [`polygon_mic_with`] with float orientations and no exact certification: the disc
/// is the branch and bound's float value at its best centre. For the stress suite's
/// stability comparison only: the disc may poke out of the polygon.
#[doc(hidden)]
pub fn polygon_mic_naive_with(
    outer: &[Point2],
    holes: &[Vec<Point2>],
    options: &MicOptions,
) -> Result<Circle, MicError> {
    polygon_mic_with_kernel::<Naive>(outer, holes, options)
}

fn polygon_mic_with_kernel<K: Kernel>(
    outer: &[Point2],
    holes: &[Vec<Point2>],
    options: &MicOptions,
) -> Result<Circle, MicError> {
    let mut outer = clean_ring(outer, 0)?;
    match ring_orientation::<K>(&outer) {
        Sign::Zero => return Err(MicError::ZeroArea { ring: 0 }),
        Sign::Negative => outer.reverse(),
        Sign::Positive => {}
    }
    let mut rings = Vec::with_capacity(holes.len());
    for (h, hole) in holes.iter().enumerate() {
        let mut ring = clean_ring(hole, h + 1)?;
        match ring_orientation::<K>(&ring) {
            Sign::Zero => return Err(MicError::ZeroArea { ring: h + 1 }),
            Sign::Positive => ring.reverse(),
            Sign::Negative => {}
        }
        rings.push(ring);
    }
    if rings.is_empty() && check_convex::<K>(&outer).is_ok() {
        return convex_mic_checked::<K>(&outer);
    }
    let segs: Vec<(Point2, Point2)> = segments(&outer, &rings).map(|(p, q)| (*p, *q)).collect();
    let search = Search {
        outer: &outer,
        holes: &rings,
        segs: &segs,
    };
    let (lo, hi) = bbox(&outer);
    let size = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let tol = options.rel_tolerance * size;
    let (mut best, upper) = search.branch_and_bound(lo, hi, tol, options.max_cells);
    best = search.polish(best);
    if K::EXACT {
        search.certify(best, upper)
    } else if best.d <= 0.0 {
        Err(MicError::TooThin)
    } else {
        // The float value, unchecked (a NaN passes through).
        Ok(Circle {
            center_approx: best.c,
            radius: best.d,
            gap: (upper - best.d).max(0.0),
            shrink: 0.0,
        })
    }
}

/// One cell of the branch and bound: centre, half side, value at the centre.
#[derive(Clone, Copy, Debug)]
struct Cell {
    c: Point2,
    h: f64,
    d: f64,
    max: f64,
}

impl PartialEq for Cell {
    fn eq(&self, o: &Self) -> bool {
        self.max.total_cmp(&o.max) == Ordering::Equal
    }
}
impl Eq for Cell {}
impl PartialOrd for Cell {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Cell {
    fn cmp(&self, o: &Self) -> Ordering {
        self.max.total_cmp(&o.max)
    }
}

struct Search<'a> {
    outer: &'a [Point2],
    holes: &'a [Vec<Point2>],
    segs: &'a [(Point2, Point2)],
}

fn seg_dist2(p: &Point2, q: &Point2, c: &Point2) -> f64 {
    let (dx, dy) = (q.x - p.x, q.y - p.y);
    let (wx, wy) = (c.x - p.x, c.y - p.y);
    let len2 = dx * dx + dy * dy;
    let t = ((wx * dx + wy * dy) / len2).clamp(0.0, 1.0);
    let (ex, ey) = (wx - t * dx, wy - t * dy);
    ex * ex + ey * ey
}

impl Search<'_> {
    /// Signed distance to the boundary, positive inside (a float evaluation).
    fn value(&self, c: &Point2) -> f64 {
        let mut inside = false;
        for ring in std::iter::once(self.outer).chain(self.holes.iter().map(|h| h.as_slice())) {
            let n = ring.len();
            for i in 0..n {
                let (a, b) = (&ring[i], &ring[(i + 1) % n]);
                if (a.y > c.y) != (b.y > c.y) && c.x < (b.x - a.x) * (c.y - a.y) / (b.y - a.y) + a.x
                {
                    inside = !inside;
                }
            }
        }
        let d2 = self
            .segs
            .iter()
            .map(|(p, q)| seg_dist2(p, q, c))
            .fold(f64::INFINITY, f64::min);
        if inside {
            d2.sqrt()
        } else {
            -d2.sqrt()
        }
    }

    fn cell(&self, c: Point2, h: f64) -> Cell {
        let d = self.value(&c);
        Cell {
            c,
            h,
            d,
            max: d + h * std::f64::consts::SQRT_2,
        }
    }

    /// Returns the best cell centre found and a proven upper bound of the optimum (up
    /// to the float rounding of the distance evaluations).
    fn branch_and_bound(
        &self,
        lo: [f64; 2],
        hi: [f64; 2],
        tol: f64,
        max_cells: usize,
    ) -> (Cell, f64) {
        let (w, ht) = (hi[0] - lo[0], hi[1] - lo[1]);
        // Square cells covering the box; at most 1024 along the long side, so that a
        // sliver (aspect ratio up to 1e16 in f64) does not ask for 1e16 initial cells.
        let side = w.min(ht).max(w.max(ht) / 1024.0);
        let h = side / 2.0;
        let mut heap = BinaryHeap::new();
        let nx = (w / side).ceil() as usize;
        let ny = (ht / side).ceil() as usize;
        for i in 0..nx {
            for j in 0..ny {
                let c = Point2::new(lo[0] + h + i as f64 * side, lo[1] + h + j as f64 * side);
                heap.push(self.cell(c, h));
            }
        }
        let mid = self.cell(
            Point2::new(0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])),
            0.0,
        );
        let mut best = mid;
        let mut upper = f64::NEG_INFINITY;
        let mut splits = 0;
        while let Some(cell) = heap.pop() {
            if cell.d > best.d {
                best = cell;
            }
            if cell.max - best.d <= tol || splits >= max_cells {
                // The heap is ordered by potential: nothing left can beat this one.
                upper = cell.max;
                break;
            }
            splits += 1;
            let h = cell.h / 2.0;
            for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
                let child = self.cell(Point2::new(cell.c.x + sx * h, cell.c.y + sy * h), h);
                if child.d > best.d {
                    best = child;
                }
                if child.max > best.d {
                    heap.push(child);
                }
            }
        }
        (best, upper.max(best.d))
    }

    /// Sequential LP: linearise every nearby site at the current centre (segments by
    /// their line, vertices by the tangent line of the circle, both conservative) and
    /// solve the Chebyshev LP in a box around the centre. Keeps only improvements.
    fn polish(&self, mut best: Cell) -> Cell {
        if best.d <= 0.0 {
            return best;
        }
        let mut lines = Vec::new();
        let mut order = Vec::new();
        let mut scratch = Vec::new();
        for _ in 0..8 {
            let c = best.c;
            let reach = best.d * 1.5;
            lines.clear();
            for (p, q) in self.segs {
                let (dx, dy) = (q.x - p.x, q.y - p.y);
                let (wx, wy) = (c.x - p.x, c.y - p.y);
                let t = (wx * dx + wy * dy) / (dx * dx + dy * dy);
                if seg_dist2(p, q, &c) > reach * reach {
                    continue;
                }
                // Site point (relative to c) and unit normal towards c.
                let (sx, sy, ux, uy) = if t <= 0.0 || t >= 1.0 {
                    let v = if t <= 0.0 { p } else { q };
                    let (ex, ey) = (c.x - v.x, c.y - v.y);
                    let l = ex.hypot(ey);
                    (v.x - c.x, v.y - c.y, ex / l, ey / l)
                } else {
                    let l = dx.hypot(dy);
                    let s = if dx * wy - dy * wx >= 0.0 { 1.0 } else { -1.0 };
                    (p.x - c.x, p.y - c.y, -dy / l * s, dx / l * s)
                };
                if !(ux.is_finite() && uy.is_finite()) {
                    continue;
                }
                lines.push(Line {
                    u: [ux, uy],
                    b: ux * sx + uy * sy,
                });
            }
            if lines.len() < 3 {
                break;
            }
            let s = best.d;
            let bounds = Bounds {
                lo: [-s, -s],
                hi: [s, s],
                r_max: 2.0 * s,
            };
            lp::shuffled(lines.len(), &mut order);
            let (x, _) = lp::chebyshev(&lines, &order, &bounds, &mut scratch);
            let cand = self.cell(Point2::new(c.x + x[0], c.y + x[1]), 0.0);
            if cand.d > best.d {
                let gain = cand.d - best.d;
                best = cand;
                if gain <= best.d * 1e-15 {
                    break;
                }
            } else {
                break;
            }
        }
        best
    }

    fn certify(&self, best: Cell, upper: f64) -> Result<Circle, MicError> {
        let c = best.c;
        if !point_in_polygon(self.outer, self.holes, &c) {
            return Err(MicError::TooThin);
        }
        let mut r = f64::INFINITY;
        for (p, q) in self.segs {
            r = r.min(segment_distance_lower(p, q, &c).ok_or(MicError::TooThin)?);
        }
        let r = shrink_until(r, |r| {
            self.segs
                .iter()
                .position(|(p, q)| segment_clearance_ord(p, q, &c, r) == Ordering::Less)
        })?;
        // Float rounding of the bound's distance evaluations: a few ulps of the size.
        let slack = 8.0 * f64::EPSILON * upper.abs().max(best.d.abs());
        Ok(Circle {
            center_approx: c,
            radius: r,
            gap: (upper + slack - r).max(0.0),
            shrink: (best.d - r).max(0.0),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Vec<Point2> {
        vec![
            Point2::new(0.0, 0.0),
            Point2::new(2.0, 0.0),
            Point2::new(2.0, 2.0),
            Point2::new(0.0, 2.0),
        ]
    }

    #[test]
    fn square_mic() {
        let c = convex_mic(&square()).unwrap();
        assert!((c.radius - 1.0).abs() < 1e-14);
        assert!(disc_inside_convex(&square(), &c.center_approx, c.radius));
    }

    #[test]
    fn rejects_bad_rings() {
        let mut cw = square();
        cw.reverse();
        assert!(matches!(convex_mic(&cw), Err(MicError::NotConvex { .. })));
        let line = [
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(2.0, 0.0),
        ];
        assert!(convex_mic(&line).is_err());
        let two = [
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(1.0, 0.0),
        ];
        assert!(matches!(
            convex_mic(&two),
            Err(MicError::TooFewVertices { count: 2, .. })
        ));
        let nan = [
            Point2::new(0.0, 0.0),
            Point2::new(f64::NAN, 0.0),
            Point2::new(0.0, 1.0),
        ];
        let e = convex_mic(&nan).unwrap_err();
        assert!(e.to_string().contains("point 1"), "{e}");
        // A pentagram's vertices in star order turn left but wind twice.
        let star: Vec<Point2> = (0..5)
            .map(|i| {
                let a = (2 * i) as f64 * std::f64::consts::TAU / 5.0;
                Point2::new(a.cos(), a.sin())
            })
            .collect();
        assert!(matches!(
            convex_mic(&star),
            Err(MicError::NotSimple { turns: 2 })
        ));
    }

    #[test]
    fn l_shape_touches_the_reflex_vertex() {
        // L: 2x2 square minus the top-right unit square.
        let outer = [
            Point2::new(0.0, 0.0),
            Point2::new(2.0, 0.0),
            Point2::new(2.0, 1.0),
            Point2::new(1.0, 1.0),
            Point2::new(1.0, 2.0),
            Point2::new(0.0, 2.0),
        ];
        let c = polygon_mic(&outer, &[]).unwrap();
        // Tangent to x = 0, y = 0 and the reflex vertex (1, 1): r = 2 - sqrt(2) at (r, r).
        let r = 2.0 - 2f64.sqrt();
        assert!((c.radius - r).abs() < 1e-9, "{c:?}");
        assert!(c.gap < 1e-8, "{c:?}");
        assert!(disc_inside_polygon(&outer, &[], &c.center_approx, c.radius));
    }
}
