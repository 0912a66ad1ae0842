//! The validated polygon domain and its queries.

use super::error::DomainError;
use super::exact::{ring_containment, ring_orientation, Containment};
use super::periodic::Period;
use super::validate::{bbox, validate_rings};
use crate::predicates::{Point2, Sign};

/// A polygon with holes: the region a sampler fills.
///
/// Invariants (established by [`Domain::new`], checked by [`Domain::validate`]): every
/// ring has at least 3 distinct vertices and no closing duplicate, the rings are simple
/// and pairwise disjoint (not even touching), every hole lies inside the outer ring and
/// outside the other holes, the outer ring is counterclockwise and the holes clockwise.
/// All of it is decided by exact predicates on the stored `f64` values.
#[derive(Clone, Debug)]
pub struct Domain {
    outer: Vec<Point2>,
    holes: Vec<Vec<Point2>>,
    /// Per ring (outer first): whether [`Domain::new`] reversed it.
    reversed: Vec<bool>,
    name: Option<String>,
    bbox: (Point2, Point2),
    /// For a periodic cell ([`Domain::periodic`]): its period; the rectangle's sides are
    /// then glued, not walls.
    period: Option<Period>,
}

/// Equal rings, name, box and period: how the input was oriented does not matter.
impl PartialEq for Domain {
    fn eq(&self, o: &Domain) -> bool {
        (
            &self.outer,
            &self.holes,
            &self.name,
            &self.bbox,
            &self.period,
        ) == (&o.outer, &o.holes, &o.name, &o.bbox, &o.period)
    }
}

impl Domain {
    /// Validates and normalises a polygon: drops a last vertex equal to the first in each
    /// ring, checks everything [`DomainError`] lists, then reverses rings as needed so
    /// that the outer ring is counterclockwise and the holes clockwise. A reversed ring
    /// keeps its first vertex.
    ///
    /// # Errors
    /// The first failed check, naming the ring and the vertex or edge indices in the
    /// input order.
    pub fn new(outer: Vec<Point2>, holes: Vec<Vec<Point2>>) -> Result<Domain, DomainError> {
        let mut outer = outer;
        let mut holes = holes;
        drop_closing_vertex(&mut outer);
        holes.iter_mut().for_each(drop_closing_vertex);
        {
            let rings: Vec<&[Point2]> = std::iter::once(&outer[..])
                .chain(holes.iter().map(Vec::as_slice))
                .collect();
            validate_rings(&rings)?;
        }
        let mut reversed = vec![orient(&mut outer, Sign::Positive)?];
        for hole in &mut holes {
            reversed.push(orient(hole, Sign::Negative)?);
        }
        let bbox = bbox(&outer);
        Ok(Domain {
            outer,
            holes,
            reversed,
            name: None,
            bbox,
            period: None,
        })
    }

    /// The periodic cell `[0, width) x [0, height)`: opposite sides glued, no walls. Its
    /// outer ring is the rectangle (for the area, the box and pictures); everything that
    /// reads [`Domain::period`] treats the sides as seams: the sampler (minimum image),
    /// [`crate::optimize::Packing::validate`] (image pairs, exactly; a centre must lie in
    /// the half-open cell) and the exports (periodic boundaries). Named `periodic`.
    ///
    /// # Errors
    /// [`DomainError::Period`] when a side is not a finite number `> 0` in the input
    /// domain.
    pub fn periodic(width: f64, height: f64) -> Result<Domain, DomainError> {
        let period = Period::new(width, height)?;
        let corners = vec![
            Point2::new(0.0, 0.0),
            Point2::new(width, 0.0),
            Point2::new(width, height),
            Point2::new(0.0, height),
        ];
        let mut d = Domain::new(corners, Vec::new())?.with_name("periodic");
        d.period = Some(period);
        Ok(d)
    }

    /// The period of a periodic cell ([`Domain::periodic`]); `None` for a polygon with
    /// walls.
    pub fn period(&self) -> Option<Period> {
        self.period
    }

    /// The same domain with a name (shown in listings and summaries).
    pub fn with_name(mut self, name: impl Into<String>) -> Domain {
        self.name = Some(name.into());
        self
    }

    /// Every coordinate times `k` (a float construction), validated again: scaling can
    /// round two vertices together. The name is kept.
    ///
    /// # Errors
    /// What [`Domain::new`] finds wrong with the scaled rings (`k = 0` gives zero area).
    pub fn scaled(&self, k: f64) -> Result<Domain, DomainError> {
        if let Some(p) = self.period {
            let d = Domain::periodic(p.width * k, p.height * k)?;
            return Ok(match &self.name {
                Some(n) => d.with_name(n.clone()),
                None => d,
            });
        }
        let scale = |r: &[Point2]| r.iter().map(|p| Point2::new(p.x * k, p.y * k)).collect();
        let d = Domain::new(
            scale(&self.outer),
            self.holes.iter().map(|h| scale(h)).collect(),
        )?;
        Ok(match &self.name {
            Some(n) => d.with_name(n.clone()),
            None => d,
        })
    }

    /// The outer ring, counterclockwise, without a closing vertex.
    pub fn outer(&self) -> &[Point2] {
        &self.outer
    }

    /// The holes, each clockwise, without a closing vertex.
    pub fn holes(&self) -> &[Vec<Point2>] {
        &self.holes
    }

    /// Whether [`Domain::new`] reversed ring `ring` (0 the outer ring, then the holes) to
    /// orient it, keeping its first vertex: edge `k` of the stored ring of `m` vertices is
    /// then edge `(m - 1 - k) % m` of the input ring, the other way round.
    pub fn ring_reversed(&self, ring: usize) -> bool {
        self.reversed.get(ring).copied().unwrap_or(false)
    }

    /// The input's numbers of the domain's vertices and edges, undoing the reversals of
    /// [`Domain::new`]: `(vertex, edge)` with `vertex[g]` and `edge[g]` the input's
    /// global index (outer ring first, then each hole, in input order) of the domain's
    /// vertex and edge `g` (edge `g` runs from vertex `g` to the next of its ring).
    pub fn input_numbers(&self) -> (Vec<usize>, Vec<usize>) {
        let (mut vertex, mut edge) = (Vec::new(), Vec::new());
        let mut start = 0;
        for (r, ring) in self.rings().enumerate() {
            let m = ring.len();
            let rev = self.ring_reversed(r);
            vertex.extend((0..m).map(|k| start + if rev { (m - k) % m } else { k }));
            edge.extend((0..m).map(|k| start + if rev { m - 1 - k } else { k }));
            start += m;
        }
        (vertex, edge)
    }

    /// The name, if the input gave one.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    /// All rings: the outer ring first (ring 0), then hole `k` as ring `k + 1`.
    pub fn rings(&self) -> impl Iterator<Item = &[Point2]> + '_ {
        std::iter::once(&self.outer[..]).chain(self.holes.iter().map(Vec::as_slice))
    }

    /// Every boundary segment as `(ring, edge, a, b)`: ring numbering as in
    /// [`Domain::rings`], edge `i` runs from vertex `i` to the next (stored order, so the
    /// interior is on the left of `a -> b`).
    pub fn edges(&self) -> impl Iterator<Item = (usize, usize, Point2, Point2)> + '_ {
        self.rings().enumerate().flat_map(|(r, ring)| {
            let n = ring.len();
            (0..n).map(move |i| (r, i, ring[i], ring[(i + 1) % n]))
        })
    }

    /// Vertices of all rings together (equal to the number of edges).
    pub fn vertex_count(&self) -> usize {
        self.rings().map(<[Point2]>::len).sum()
    }

    /// The bounding box `(min, max)` of the outer ring (holes lie inside it).
    pub fn bbox(&self) -> (Point2, Point2) {
        self.bbox
    }

    /// Area of the outer ring minus the holes: a float construction (shoelace relative to
    /// each ring's first vertex), not an exact value.
    pub fn area(&self) -> f64 {
        ring_area_approx(&self.outer) + self.holes.iter().map(|h| ring_area_approx(h)).sum::<f64>()
    }

    /// Exact position of `q`: the crossing rule with [`crate::predicates::orient2d`] on
    /// every edge; points on an edge or a vertex (of a hole too) are
    /// [`Containment::OnBoundary`]. Linear in the number of edges. Exact for every
    /// finite `q`; NaN and infinite points are `Outside`.
    pub fn contains(&self, q: &Point2) -> Containment {
        let (lo, hi) = self.bbox;
        // Written so that NaN fails it; it also keeps the predicates on bounded values.
        let in_bbox = q.x >= lo.x && q.x <= hi.x && q.y >= lo.y && q.y <= hi.y;
        if !in_bbox {
            return Containment::Outside;
        }
        // Inside an odd number of rings (the crossing parity over all rings).
        let mut inside = false;
        for ring in self.rings() {
            match ring_containment(ring, q) {
                Containment::OnBoundary => return Containment::OnBoundary,
                Containment::Inside => inside = !inside,
                Containment::Outside => {}
            }
        }
        if inside {
            Containment::Inside
        } else {
            Containment::Outside
        }
    }

    /// Euclidean distance from `q` to the nearest boundary point (holes included), as a
    /// float construction; unsigned, whichever side `q` is on.
    pub fn distance_to_boundary_approx(&self, q: &Point2) -> f64 {
        self.edges()
            .map(|(_, _, a, b)| segment_distance_approx(&a, &b, q))
            .fold(f64::INFINITY, f64::min)
    }

    /// Re-checks every invariant with exact predicates (see the type's documentation).
    ///
    /// # Errors
    /// What [`Domain::new`] would report, or [`DomainError::Bug`] for a wrong
    /// orientation or bounding box.
    pub fn validate(&self) -> Result<(), DomainError> {
        let rings: Vec<&[Point2]> = self.rings().collect();
        validate_rings(&rings)?;
        for (r, ring) in rings.iter().enumerate() {
            let want = if r == 0 {
                Sign::Positive
            } else {
                Sign::Negative
            };
            if ring_orientation(ring) != want {
                return Err(DomainError::Bug(format!(
                    "ring {r} has the wrong orientation"
                )));
            }
            if ring.len() > 1 && ring[0] == ring[ring.len() - 1] {
                return Err(DomainError::Bug(format!("ring {r} keeps a closing vertex")));
            }
        }
        if self.bbox != bbox(&self.outer) {
            return Err(DomainError::Bug("stale bounding box".into()));
        }
        Ok(())
    }
}

fn drop_closing_vertex(ring: &mut Vec<Point2>) {
    if ring.len() > 1 && ring[0] == ring[ring.len() - 1] {
        ring.pop();
    }
}

/// Reverses a validated ring (keeping vertex 0 first) unless it already has `want`.
/// Reverses `ring` (keeping its first vertex) unless it has orientation `want`; whether
/// it did.
fn orient(ring: &mut [Point2], want: Sign) -> Result<bool, DomainError> {
    match ring_orientation(ring) {
        Sign::Zero => Err(DomainError::Bug("a simple ring has no orientation".into())),
        s if s == want => Ok(false),
        _ => {
            ring[1..].reverse();
            Ok(true)
        }
    }
}

/// Signed area of a ring (positive when counterclockwise), a float construction.
pub(crate) fn ring_area_approx(ring: &[Point2]) -> f64 {
    // Parsers call this before validation: an empty ring (e.g. an SVG polygon whose
    // points did not parse) has no area rather than no first vertex.
    let Some(&o) = ring.first() else {
        return 0.0;
    };
    let twice: f64 = ring
        .windows(2)
        .skip(1)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
        })
        .sum();
    0.5 * twice
}

/// Distance from `q` to the closed segment `ab`, a float construction.
pub(crate) fn segment_distance_approx(a: &Point2, b: &Point2, q: &Point2) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let (qx, qy) = (q.x - a.x, q.y - a.y);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        ((qx * dx + qy * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (qx - t * dx).hypot(qy - t * dy)
}
