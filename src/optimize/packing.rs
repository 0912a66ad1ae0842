//! Packings of discs and their exact validation (DESIGN.md, "Contracts", Particles).
//!
//! - [`Particle`], [`Packing`]: discs with their target radii;
//! - [`Packing::validate`]: the contract, decided exactly on the stored `f64` values:
//!   every pair `(xi-xj)^2 + (yi-yj)^2 >= (ri+rj)^2` (touching is fine), every centre
//!   strictly inside the domain, every boundary segment at distance `>= r`;
//! - [`Packing::violations`]: every failure, not only the first;
//! - [`Packing::shrink_to_valid`]: the final few-ulp shrink that turns rounding-level
//!   overlaps into touching-or-apart discs, and its [`ShrinkReport`];
//! - [`BoundaryIndex`]: a bounding-volume hierarchy over the domain's segments with
//!   the exact disc-inside test and exact containment of a point.
//!
//! In a periodic cell ([`Domain::periodic`]) the sides are seams, not walls: every
//! centre must lie in the half-open cell `[0, W) x [0, H)`, and every disc must be apart
//! from every *image* of every other disc (and of itself), by the exact
//! [`crate::predicates::disc_separation_shifted`].
//!
//! Float arithmetic here only *selects candidates* (cell lists, box tests); every
//! decision is one of [`crate::predicates::disc_separation`],
//! [`crate::skeleton::exact::segment_clearance`] or [`crate::predicates::orient2d`]
//! with exact comparisons. Each candidate filter is argued, where it lives, never to
//! drop a real violation.

use rayon::prelude::*;
use std::collections::HashMap;

use crate::polygon::exact::{crossing, Crossing};
use crate::polygon::{Containment, Domain, Period};
use crate::predicates::{
    disc_separation, disc_separation_shifted, domain as input_domain, Point2, Sign,
};
use crate::skeleton::exact::segment_clearance;

/// One disc: centre `(x, y)`, radius `r`, and the radius the sampler aimed for.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Particle {
    pub x: f64,
    pub y: f64,
    pub r: f64,
    pub target_r: f64,
}

impl Particle {
    pub fn new(x: f64, y: f64, r: f64, target_r: f64) -> Particle {
        Particle { x, y, r, target_r }
    }

    /// The centre as a point.
    pub fn centre(&self) -> Point2 {
        Point2::new(self.x, self.y)
    }

    /// `pi r^2`, a float construction.
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * self.r * self.r
    }
}

/// A set of discs, the output of a sampler.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Packing {
    pub particles: Vec<Particle>,
}

/// A violated packing contract. Indices are into [`Packing::particles`]. A sampler must
/// never return a packing that fails, so the messages say it is a bug; the same type
/// reports packings read from files.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PackingError {
    #[error(
        "particle {index}: {field} = {value:e} is invalid ({reason}); \
         this is a bug in whatever produced the packing"
    )]
    InvalidValue {
        index: usize,
        field: &'static str,
        value: f64,
        reason: &'static str,
    },
    #[error(
        "particles {first} and {second} overlap (the exact test \
         (xi-xj)^2 + (yi-yj)^2 >= (ri+rj)^2 fails); this is a bug"
    )]
    Overlap { first: usize, second: usize },
    /// A periodic cell only: disc `first` overlaps the image of disc `second` moved by
    /// `(image_x width, image_y height)` (`first == second`: a disc wider than the cell
    /// overlaps its own image).
    #[error(
        "particle {first} overlaps the image of particle {second} shifted by \
         ({image_x} width, {image_y} height) across the periodic seam (the exact test \
         |ci - (cj + shift)|^2 >= (ri+rj)^2 fails); this is a bug"
    )]
    OverlapAcrossSeam {
        first: usize,
        second: usize,
        image_x: i8,
        image_y: i8,
    },
    #[error(
        "particle {index}: its centre ({x:e}, {y:e}) is {} the domain, \
         not strictly inside; this is a bug",
        containment_words(.containment)
    )]
    CentreNotInside {
        index: usize,
        x: f64,
        y: f64,
        containment: Containment,
    },
    #[error(
        "particle {index} crosses the domain boundary: edge {edge} of ring {ring} is \
         nearer than its radius (exact test); this is a bug"
    )]
    Protrudes {
        index: usize,
        ring: usize,
        edge: usize,
    },
}

impl PackingError {
    /// The particles the error is about (one, or two for an overlap).
    pub fn particles(&self) -> Vec<usize> {
        match *self {
            PackingError::Overlap { first, second }
            | PackingError::OverlapAcrossSeam { first, second, .. } => {
                if first == second {
                    vec![first]
                } else {
                    vec![first, second]
                }
            }
            PackingError::InvalidValue { index, .. }
            | PackingError::CentreNotInside { index, .. }
            | PackingError::Protrudes { index, .. } => vec![index],
        }
    }
}

/// [`Containment`] as it reads in a sentence ("on the boundary of", "outside").
fn containment_words(c: &Containment) -> &'static str {
    match c {
        Containment::Inside => "inside",
        Containment::OnBoundary => "on the boundary of",
        Containment::Outside => "outside",
    }
}

/// What [`Packing::shrink_to_valid`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct ShrinkReport {
    /// Discs whose radius was reduced.
    pub particles_shrunk: usize,
    /// The largest `(r_before - r_after) / r_before` (0 when nothing changed).
    pub max_relative_shrink: f64,
    /// The largest number of ulps one radius was reduced by.
    pub max_ulps: u32,
    /// Whether the packing now passes [`Packing::validate`].
    pub valid: bool,
    /// Violations shrinking could not fix (0 when `valid`); the radii are then left as
    /// they were and [`Packing::validate`] names the first.
    pub unresolved: usize,
}

/// The most ulps [`Packing::shrink_to_valid`] takes off one radius before it gives up.
pub const MAX_SHRINK_ULPS: u32 = 64;

impl Packing {
    pub fn new(particles: Vec<Particle>) -> Packing {
        Packing { particles }
    }

    pub fn len(&self) -> usize {
        self.particles.len()
    }

    pub fn is_empty(&self) -> bool {
        self.particles.is_empty()
    }

    /// The radii, in particle order.
    pub fn radii(&self) -> Vec<f64> {
        self.particles.iter().map(|p| p.r).collect()
    }

    /// `sum(pi r^2)`, a float construction.
    pub fn disc_area(&self) -> f64 {
        self.particles.iter().map(Particle::area).sum()
    }

    /// Checks the packing contract exactly (module documentation): values first (every
    /// coordinate and radius finite and in the predicates' input domain, radii and
    /// target radii `> 0`), then each disc against the domain, then every pair.
    ///
    /// # Errors
    /// The first entry of [`Packing::violations`].
    pub fn validate(&self, domain: &Domain) -> Result<(), PackingError> {
        match self.violations(domain).into_iter().next() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Every violation, in a fixed order: invalid values (by particle), then disc
    /// against domain (by particle: the centre, else the smallest `(ring, edge)` the
    /// disc crosses), then overlapping pairs `(i, j)`, `i < j`, sorted. Discs with an
    /// invalid value take no part in the geometric checks.
    pub fn violations(&self, domain: &Domain) -> Vec<PackingError> {
        self.violations_with(&BoundaryIndex::new(domain))
    }

    /// [`Packing::violations`] against a prebuilt [`BoundaryIndex`].
    pub fn violations_with(&self, boundary: &BoundaryIndex) -> Vec<PackingError> {
        let mut out = Vec::new();
        let mut valid = vec![true; self.particles.len()];
        for (i, p) in self.particles.iter().enumerate() {
            if let Some(e) = check_values(i, p) {
                out.push(e);
                valid[i] = false;
            }
        }
        // Each disc's test is independent: on every core, collected in particle order.
        let against_domain: Vec<Option<DiscViolation>> = self
            .particles
            .par_iter()
            .with_min_len(PARALLEL_CHUNK)
            .enumerate()
            .map(|(i, p)| {
                if valid[i] {
                    boundary.disc_violation(&p.centre(), p.r)
                } else {
                    None
                }
            })
            .collect();
        for (i, (p, violation)) in self.particles.iter().zip(against_domain).enumerate() {
            out.extend(violation.map(|e| match e {
                DiscViolation::Centre(c) => PackingError::CentreNotInside {
                    index: i,
                    x: p.x,
                    y: p.y,
                    containment: c,
                },
                DiscViolation::Edge { ring, edge } => PackingError::Protrudes {
                    index: i,
                    ring,
                    edge,
                },
            }));
        }
        match boundary.period {
            None => out.extend(
                overlapping_pairs(&self.particles, &valid)
                    .into_iter()
                    .map(|(first, second)| PackingError::Overlap { first, second }),
            ),
            Some(period) => out.extend(
                overlapping_images(&self.particles, &valid, &period)
                    .into_iter()
                    .map(|(first, second, (i, j))| {
                        if (i, j) == (0, 0) {
                            PackingError::Overlap { first, second }
                        } else {
                            PackingError::OverlapAcrossSeam {
                                first,
                                second,
                                image_x: i,
                                image_y: j,
                            }
                        }
                    }),
            ),
        }
        out
    }

    /// Makes the packing valid when it fails only by rounding: every disc involved in an
    /// overlap or crossing the boundary loses one ulp of radius, and the check is
    /// repeated, up to [`MAX_SHRINK_ULPS`] ulps per disc. Shrinking a disc only ever
    /// removes violations, so this terminates. All or nothing: when a violation remains
    /// (a real overlap, a centre outside, an invalid value: a bug upstream) the radii are
    /// restored and the report says `valid: false`. [`Packing::try_shrink_to_valid`]
    /// returns that violation instead.
    pub fn shrink_to_valid(&mut self, domain: &Domain) -> ShrinkReport {
        let boundary = BoundaryIndex::new(domain);
        match self.shrink_with(&boundary) {
            Ok(report) => report,
            Err(_) => ShrinkReport {
                unresolved: self.violations_with(&boundary).len(),
                ..ShrinkReport::default()
            },
        }
    }

    /// [`Packing::shrink_to_valid`], with the violation it could not fix as the error.
    ///
    /// # Errors
    /// A violation shrinking cannot fix (an invalid value, a centre not strictly inside)
    /// or one still present after [`MAX_SHRINK_ULPS`] ulps: a real overlap, a bug. The
    /// radii are then restored.
    pub fn try_shrink_to_valid(&mut self, domain: &Domain) -> Result<ShrinkReport, PackingError> {
        self.shrink_with(&BoundaryIndex::new(domain))
    }

    fn shrink_with(&mut self, boundary: &BoundaryIndex) -> Result<ShrinkReport, PackingError> {
        let original: Vec<f64> = self.radii();
        let mut ulps = vec![0u32; self.particles.len()];
        loop {
            let violations = self.violations_with(boundary);
            if violations.is_empty() {
                break;
            }
            let mut involved = vec![false; self.particles.len()];
            for e in &violations {
                match e {
                    PackingError::InvalidValue { .. } | PackingError::CentreNotInside { .. } => {
                        return Err(self.restore(&original, e.clone()));
                    }
                    _ => e.particles().into_iter().for_each(|i| involved[i] = true),
                }
            }
            for (i, inv) in involved.into_iter().enumerate() {
                if !inv {
                    continue;
                }
                if ulps[i] == MAX_SHRINK_ULPS {
                    let e = violations
                        .iter()
                        .find(|e| e.particles().contains(&i))
                        .cloned()
                        .expect("particle is involved");
                    return Err(self.restore(&original, e));
                }
                let r = self.particles[i].r;
                self.particles[i].r = f64::from_bits(r.to_bits() - 1);
                ulps[i] += 1;
            }
        }
        let mut report = ShrinkReport {
            valid: true,
            ..ShrinkReport::default()
        };
        for (p, (&r0, &u)) in self.particles.iter().zip(original.iter().zip(&ulps)) {
            if u > 0 {
                report.particles_shrunk += 1;
                report.max_ulps = report.max_ulps.max(u);
                report.max_relative_shrink = report.max_relative_shrink.max((r0 - p.r) / r0);
            }
        }
        Ok(report)
    }

    fn restore(&mut self, original: &[f64], e: PackingError) -> PackingError {
        for (p, &r) in self.particles.iter_mut().zip(original) {
            p.r = r;
        }
        e
    }
}

fn check_values(index: usize, p: &Particle) -> Option<PackingError> {
    let bad = |field, value, reason| {
        Some(PackingError::InvalidValue {
            index,
            field,
            value,
            reason,
        })
    };
    for (field, value) in [("x", p.x), ("y", p.y), ("r", p.r), ("target_r", p.target_r)] {
        if !value.is_finite() {
            return bad(field, value, "not finite");
        }
    }
    if p.r <= 0.0 {
        return bad("r", p.r, "a radius must be > 0");
    }
    if p.target_r <= 0.0 {
        return bad("target_r", p.target_r, "a target radius must be > 0");
    }
    for (field, value) in [("x", p.x), ("y", p.y), ("r", p.r)] {
        let m = value.abs();
        if m != 0.0 && !(input_domain::MIN_COORD..=input_domain::MAX_COORD).contains(&m) {
            return bad(field, value, "outside the predicates' input domain");
        }
    }
    None
}

/// Overlapping pairs `(i, j)`, `i < j`, sorted, among the `valid` particles, by a
/// uniform cell list.
///
/// Why no overlap is missed: two discs overlap only if `d < ri + rj <= 2 r_max`
/// (reals, `r_max` the largest stored radius). The cell side is
/// `h = max(fl(2 r_max (1 + 2^-8)), extent / 2^30)`, so `h > 2 r_max (1 + 2^-9)` even
/// after rounding, and the cell coordinates `u = (x - x0) / h` lie in `[0, 2^30]`; each
/// is computed (one subtraction, one division, each off by at most half an ulp) with an
/// absolute error below `2 * 2^30 * 2^-53 = 2^-22`. For an overlapping pair the exact
/// `|ui - uj| <= d / h < 1 / (1 + 2^-9) < 1 - 2^-10`, so the computed difference is
/// below `1 - 2^-10 + 2^-21 < 1` and the floors differ by at most one: the pair is
/// among the 3x3 neighbouring cells. Each candidate is then decided by the exact
/// [`disc_separation`]. (Inputs are in the predicates' input domain, `|v| <= 2^500`, so
/// nothing overflows.)
/// Discs per task of the parallel checks: small packings stay on one thread.
const PARALLEL_CHUNK: usize = 4096;

fn overlapping_pairs(particles: &[Particle], valid: &[bool]) -> Vec<(usize, usize)> {
    let idx: Vec<usize> = (0..particles.len()).filter(|&i| valid[i]).collect();
    if idx.len() < 2 {
        return Vec::new();
    }
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    let mut r_max: f64 = 0.0;
    for &i in &idx {
        let p = &particles[i];
        x0 = x0.min(p.x);
        y0 = y0.min(p.y);
        x1 = x1.max(p.x);
        y1 = y1.max(p.y);
        r_max = r_max.max(p.r);
    }
    // In the input domain (|v| <= 2^500) neither difference nor product overflows.
    let extent = (x1 - x0).max(y1 - y0);
    let h = (2.0 * r_max * (1.0 + 1.0 / 256.0)).max(extent / 1_073_741_824.0);
    let key = |p: &Particle| {
        (
            ((p.x - x0) / h).floor() as i64,
            ((p.y - y0) / h).floor() as i64,
        )
    };
    let mut cells: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for &i in &idx {
        cells.entry(key(&particles[i])).or_default().push(i);
    }
    // Each disc's pairs with later discs, on every core; sorted at the end, so the
    // order of the parts does not matter.
    let mut pairs: Vec<(usize, usize)> = idx
        .par_iter()
        .with_min_len(PARALLEL_CHUNK)
        .flat_map_iter(|&i| {
            let p = &particles[i];
            let (kx, ky) = key(p);
            let cells = &cells;
            (-1..=1)
                .flat_map(move |dx| (-1..=1).map(move |dy| (kx + dx, ky + dy)))
                .filter_map(move |k| cells.get(&k))
                .flatten()
                .filter(move |&&j| {
                    j > i && {
                        let q = &particles[j];
                        disc_separation(&p.centre(), p.r, &q.centre(), q.r) == Sign::Negative
                    }
                })
                .map(move |&j| (i, j))
        })
        .collect();
    pairs.sort_unstable();
    pairs
}

/// The periodic [`overlapping_pairs`]: triples `(i, j, (a, b))`, `i <= j`, sorted, where
/// disc `i` overlaps the image of disc `j` moved by `(a width, b height)`, decided by the
/// exact [`disc_separation_shifted`] (the image is never rounded). `i == j` is a disc
/// overlapping its own image (only the shifts `(1, 0)`, `(0, 1)`, `(1, 1)`, `(1, -1)`,
/// the others being their mirrors).
///
/// Why no overlap is missed: centres lie in the cell (checked before, exactly), so
/// `xi - xj` is in `(-W, W)`; an overlap with shift `k W` has `|xi - xj - k W| < ri + rj`,
/// so `|k| <= 1` as long as `ri + rj <= W`. A disc with `2 r > W` (or `> H`) overlaps its
/// own image, which the self test finds exactly; for such packings (already invalid) the
/// search does not look beyond the nine shifts. Candidates: `cols = floor(W / h)` columns
/// of width `hx = W / cols` (rounded), `h` as in [`overlapping_pairs`], so an overlap has
/// real cell coordinates `x / hx` within 1 of each other modulo `cols` (up to a relative
/// `2^-52` on `cols <= 2^30`); the computed ones are off by at most `2^-22` each, so their
/// floors (clamped to `cols - 1`, which only pulls a value towards its real cell) are at
/// most 2 apart, cyclically. Each disc is tested against the discs of the 5 x 5
/// neighbouring cells (all of them when the cell has fewer than 5 columns or rows), with
/// all nine shifts.
fn overlapping_images(
    particles: &[Particle],
    valid: &[bool],
    period: &Period,
) -> Vec<(usize, usize, (i8, i8))> {
    let idx: Vec<usize> = (0..particles.len()).filter(|&i| valid[i]).collect();
    if idx.is_empty() {
        return Vec::new();
    }
    let r_max = idx.iter().map(|&i| particles[i].r).fold(0.0, f64::max);
    let (w, h_cell) = (period.width, period.height);
    let h = (2.0 * r_max * (1.0 + 1.0 / 256.0))
        .max(w.max(h_cell) / 1_073_741_824.0)
        .max(f64::MIN_POSITIVE);
    let axis = |len: f64| {
        let n = ((len / h).floor() as usize).clamp(1, 1 << 30);
        (n, len / n as f64)
    };
    let ((cols, hx), (rows, hy)) = (axis(w), axis(h_cell));
    let key = |p: &Particle| {
        (
            ((p.x / hx).floor().max(0.0) as usize).min(cols - 1),
            ((p.y / hy).floor().max(0.0) as usize).min(rows - 1),
        )
    };
    let mut cells: HashMap<(usize, usize), Vec<usize>> = HashMap::new();
    for &i in &idx {
        cells.entry(key(&particles[i])).or_default().push(i);
    }
    let around = |k: usize, n: usize| -> Vec<usize> {
        if n < 5 {
            (0..n).collect()
        } else {
            (0..5).map(|d| (k + n + d - 2) % n).collect()
        }
    };
    let shifts: Vec<(i8, i8)> = (-1..=1)
        .flat_map(|a| (-1..=1).map(move |b| (a, b)))
        .collect();
    let own: [(i8, i8); 4] = [(1, 0), (0, 1), (1, 1), (1, -1)];
    let shift = |(a, b): (i8, i8)| Point2::new(f64::from(a) * w, f64::from(b) * h_cell);
    let mut found: Vec<(usize, usize, (i8, i8))> = idx
        .par_iter()
        .with_min_len(PARALLEL_CHUNK)
        .flat_map_iter(|&i| {
            let p = &particles[i];
            let (kx, ky) = key(p);
            let mut out = Vec::new();
            for &s in &own {
                if disc_separation_shifted(&p.centre(), p.r, &p.centre(), p.r, &shift(s))
                    == Sign::Negative
                {
                    out.push((i, i, s));
                }
            }
            for gy in around(ky, rows) {
                for gx in around(kx, cols) {
                    let Some(list) = cells.get(&(gx, gy)) else {
                        continue;
                    };
                    for &j in list.iter().filter(|&&j| j > i) {
                        let q = &particles[j];
                        for &s in &shifts {
                            if disc_separation_shifted(
                                &p.centre(),
                                p.r,
                                &q.centre(),
                                q.r,
                                &shift(s),
                            ) == Sign::Negative
                            {
                                out.push((i, j, s));
                            }
                        }
                    }
                }
            }
            out
        })
        .collect();
    found.sort_unstable();
    found
}

/// How a disc fails the domain test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DiscViolation {
    /// The centre is not strictly inside.
    Centre(Containment),
    /// The disc crosses this boundary segment (the smallest such `(ring, edge)`).
    Edge { ring: usize, edge: usize },
}

#[derive(Clone, Copy, Debug)]
struct Segment {
    a: Point2,
    b: Point2,
    lo: Point2,
    hi: Point2,
    ring: usize,
    edge: usize,
}

#[derive(Clone, Copy, Debug)]
struct Node {
    lo: Point2,
    hi: Point2,
    /// Children (inner node) or the segment range (leaf).
    first: usize,
    second: usize,
    leaf: bool,
}

const LEAF_SIZE: usize = 4;

/// The domain's boundary segments in a bounding-volume hierarchy (boxes are exact
/// minima and maxima of the stored coordinates), for the exact per-disc tests.
#[derive(Clone, Debug)]
pub struct BoundaryIndex {
    segments: Vec<Segment>,
    nodes: Vec<Node>,
    /// A periodic cell's period: no walls, a centre must lie in the half-open cell.
    period: Option<Period>,
}

impl BoundaryIndex {
    pub fn new(domain: &Domain) -> BoundaryIndex {
        let mut segments: Vec<Segment> = domain
            .edges()
            .map(|(ring, edge, a, b)| Segment {
                a,
                b,
                lo: Point2::new(a.x.min(b.x), a.y.min(b.y)),
                hi: Point2::new(a.x.max(b.x), a.y.max(b.y)),
                ring,
                edge,
            })
            .collect();
        let mut nodes = Vec::with_capacity(2 * segments.len() / LEAF_SIZE + 1);
        let n = segments.len();
        build(&mut segments, 0, n, &mut nodes);
        BoundaryIndex {
            segments,
            nodes,
            period: domain.period(),
        }
    }

    /// The period of a periodic domain ([`Domain::periodic`]).
    pub fn period(&self) -> Option<Period> {
        self.period
    }

    /// Exact position of `q` with respect to the domain, equal to
    /// [`Domain::contains`] (the same crossing rule), visiting only the segments whose
    /// box meets the ray from `q` to the right.
    ///
    /// In a periodic cell: `Inside` when `q` lies in the half-open cell
    /// `[0, W) x [0, H)` (exact comparisons), `Outside` otherwise.
    pub fn contains(&self, q: &Point2) -> Containment {
        if !(q.x.is_finite() && q.y.is_finite()) {
            return Containment::Outside;
        }
        if let Some(p) = &self.period {
            return if p.holds(q) {
                Containment::Inside
            } else {
                Containment::Outside
            };
        }
        let mut inside = false;
        let mut on_edge = false;
        // An edge can be `OnEdge` or `Right` only if `q.y` is in its y range and it
        // reaches `q.x`: a straddling edge wholly left of `q` has `q` on its right side
        // (`Negative` when upward, `Positive` when downward), which is not a crossing.
        // Exact comparisons; a node's box contains its children's.
        self.visit(
            |lo, hi| lo.y <= q.y && q.y <= hi.y && hi.x >= q.x,
            |s| match crossing(&s.a, &s.b, q) {
                Crossing::OnEdge => on_edge = true,
                Crossing::Right => inside = !inside,
                Crossing::None => {}
            },
        );
        if on_edge {
            Containment::OnBoundary
        } else if inside {
            Containment::Inside
        } else {
            Containment::Outside
        }
    }

    /// `None` when the closed disc `(c, r)` lies in the domain as the contract asks
    /// (centre strictly inside, every segment at distance `>= r`), decided exactly;
    /// else the reason. Requires finite `c` and `r > 0` in the input domain.
    ///
    /// In a periodic cell there are no walls: only the centre is tested.
    pub fn disc_violation(&self, c: &Point2, r: f64) -> Option<DiscViolation> {
        let containment = self.contains(c);
        if containment != Containment::Inside {
            return Some(DiscViolation::Centre(containment));
        }
        if self.period.is_some() {
            return None;
        }
        let mut worst: Option<(usize, usize)> = None;
        // A segment with a point p at distance <= r from c has lo.x <= p.x <= hi.x and
        // |p.x - c.x| <= r, so c.x - lo.x >= -r exactly; rounding to nearest is monotone
        // and -r is representable, so the computed c.x - lo.x >= -r too (no overflow in
        // the input domain). Likewise for the other three sides, and for a node's box,
        // which contains its children's. So no segment nearer than r is skipped.
        self.visit(
            |lo, hi| c.x - lo.x >= -r && hi.x - c.x >= -r && c.y - lo.y >= -r && hi.y - c.y >= -r,
            |s| {
                if segment_clearance(&s.a, &s.b, c, r) == Sign::Negative {
                    let k = (s.ring, s.edge);
                    if !matches!(worst, Some(w) if w <= k) {
                        worst = Some(k);
                    }
                }
            },
        );
        worst.map(|(ring, edge)| DiscViolation::Edge { ring, edge })
    }

    /// `true` when the closed disc `(c, r)` lies in the domain (see
    /// [`BoundaryIndex::disc_violation`]).
    pub fn disc_inside(&self, c: &Point2, r: f64) -> bool {
        self.disc_violation(c, r).is_none()
    }

    fn visit(
        &self,
        mut enter: impl FnMut(&Point2, &Point2) -> bool,
        mut each: impl FnMut(&Segment),
    ) {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack = vec![0usize];
        while let Some(k) = stack.pop() {
            let node = &self.nodes[k];
            if !enter(&node.lo, &node.hi) {
                continue;
            }
            if node.leaf {
                self.segments[node.first..node.second]
                    .iter()
                    .for_each(&mut each);
            } else {
                stack.push(node.second);
                stack.push(node.first);
            }
        }
    }
}

/// Builds the subtree over `segments[start..end]`, returns its node index. Splits at
/// the median of the box centres along the longer side (ordering work only).
fn build(segments: &mut [Segment], start: usize, end: usize, nodes: &mut Vec<Node>) -> usize {
    let slice = &segments[start..end];
    let mut lo = Point2::new(f64::INFINITY, f64::INFINITY);
    let mut hi = Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    for s in slice {
        lo = Point2::new(lo.x.min(s.lo.x), lo.y.min(s.lo.y));
        hi = Point2::new(hi.x.max(s.hi.x), hi.y.max(s.hi.y));
    }
    let k = nodes.len();
    nodes.push(Node {
        lo,
        hi,
        first: start,
        second: end,
        leaf: true,
    });
    if end - start <= LEAF_SIZE {
        return k;
    }
    let by_x = hi.x - lo.x >= hi.y - lo.y;
    segments[start..end].sort_unstable_by(|s, t| {
        let (cs, ct) = if by_x {
            (s.lo.x + s.hi.x, t.lo.x + t.hi.x)
        } else {
            (s.lo.y + s.hi.y, t.lo.y + t.hi.y)
        };
        cs.total_cmp(&ct)
            .then((s.ring, s.edge).cmp(&(t.ring, t.edge)))
    });
    let mid = start + (end - start) / 2;
    let left = build(segments, start, mid, nodes);
    let right = build(segments, mid, end, nodes);
    nodes[k] = Node {
        lo,
        hi,
        first: left,
        second: right,
        leaf: false,
    };
    k
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn boundary_index_contains_agrees_with_domain() {
        for name in crate::polygon::embedded_names() {
            let d = Domain::embedded(name).unwrap();
            let idx = BoundaryIndex::new(&d);
            let (lo, hi) = d.bbox();
            let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
            let mut qs: Vec<Point2> = (0..2000)
                .map(|_| {
                    Point2::new(
                        rng.gen_range(lo.x - 10.0..hi.x + 10.0),
                        rng.gen_range(lo.y - 10.0..hi.y + 10.0),
                    )
                })
                .collect();
            for ring in d.rings() {
                qs.extend_from_slice(ring);
                // Points on the horizontal lines through vertices: the tie cases.
                for v in ring {
                    qs.push(Point2::new(v.x - 1.0, v.y));
                    qs.push(Point2::new(v.x + 1.0, v.y));
                }
            }
            for q in &qs {
                assert_eq!(idx.contains(q), d.contains(q), "{name} {q:?}");
            }
        }
    }
}
