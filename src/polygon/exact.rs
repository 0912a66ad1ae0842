//! Exact tests on segments and rings, built from [`orient2d`] and exact coordinate
//! comparisons (the one-dimensional orientation test). No arithmetic on coordinates.

use std::cmp::Ordering;

use crate::predicates::{orient2d, Point2, Sign};

/// Where a point lies with respect to a domain or a ring.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Containment {
    /// In the open interior.
    Inside,
    /// Exactly on an edge or a vertex.
    OnBoundary,
    /// In the open exterior (holes included).
    Outside,
}

/// Lexicographic order, x then y. Inputs are finite, so `<` is total (and `-0.0 == 0.0`,
/// as for [`orient2d`]).
#[inline]
pub(crate) fn lex_cmp(p: &Point2, q: &Point2) -> Ordering {
    cmp(p.x, q.x).then_with(|| cmp(p.y, q.y))
}

#[inline]
fn cmp(a: f64, b: f64) -> Ordering {
    if a < b {
        Ordering::Less
    } else if a > b {
        Ordering::Greater
    } else {
        Ordering::Equal
    }
}

#[inline]
fn between(a: f64, b: f64, v: f64) -> bool {
    if a <= b {
        a <= v && v <= b
    } else {
        b <= v && v <= a
    }
}

/// `q` lies in the closed bounding box of `a, b`.
#[inline]
pub(crate) fn in_box(a: &Point2, b: &Point2, q: &Point2) -> bool {
    between(a.x, b.x, q.x) && between(a.y, b.y, q.y)
}

/// The closed bounding boxes of `ab` and `cd` overlap.
#[inline]
pub(crate) fn boxes_overlap(a: &Point2, b: &Point2, c: &Point2, d: &Point2) -> bool {
    a.x.max(b.x) >= c.x.min(d.x)
        && c.x.max(d.x) >= a.x.min(b.x)
        && a.y.max(b.y) >= c.y.min(d.y)
        && c.y.max(d.y) >= a.y.min(b.y)
}

/// `q` lies on the closed segment `ab`.
#[cfg(test)]
pub(crate) fn on_segment(a: &Point2, b: &Point2, q: &Point2) -> bool {
    in_box(a, b, q) && orient2d(a, b, q).is_zero()
}

/// The closed segments `p1p2` and `q1q2` share at least one point.
pub(crate) fn segments_intersect(p1: &Point2, p2: &Point2, q1: &Point2, q2: &Point2) -> bool {
    if !boxes_overlap(p1, p2, q1, q2) {
        return false;
    }
    let o1 = orient2d(p1, p2, q1);
    let o2 = orient2d(p1, p2, q2);
    let o3 = orient2d(q1, q2, p1);
    let o4 = orient2d(q1, q2, p2);
    if o1.times(o2).is_negative() && o3.times(o4).is_negative() {
        return true;
    }
    // Every remaining contact puts an endpoint on the other segment.
    (o1.is_zero() && in_box(p1, p2, q1))
        || (o2.is_zero() && in_box(p1, p2, q2))
        || (o3.is_zero() && in_box(q1, q2, p1))
        || (o4.is_zero() && in_box(q1, q2, p2))
}

/// Consecutive edges `ap` and `pc` (distinct points) overlap beyond their shared vertex:
/// `a, p, c` are collinear and `a`, `c` lie on the same side of `p`.
pub(crate) fn consecutive_overlap(a: &Point2, p: &Point2, c: &Point2) -> bool {
    if !orient2d(a, p, c).is_zero() {
        return false;
    }
    // On a line, one coordinate that differs orders the points.
    if a.x != p.x {
        (a.x > p.x) == (c.x > p.x)
    } else {
        (a.y > p.y) == (c.y > p.y)
    }
}

/// Exact position of `q` against one closed ring (either orientation).
pub(crate) fn ring_containment(ring: &[Point2], q: &Point2) -> Containment {
    let mut inside = false;
    for (a, b) in ring_edges(ring) {
        match crossing(a, b, q) {
            Crossing::OnEdge => return Containment::OnBoundary,
            Crossing::Right => inside = !inside,
            Crossing::None => {}
        }
    }
    if inside {
        Containment::Inside
    } else {
        Containment::Outside
    }
}

pub(crate) enum Crossing {
    /// `q` is on the closed edge.
    OnEdge,
    /// The edge crosses the horizontal ray from `q` to the right.
    Right,
    None,
}

/// One step of the crossing rule: the edge counts when it straddles the line `y = q.y`
/// (half-open in y, so a vertex on the ray counts once) and passes right of `q`.
#[inline]
pub(crate) fn crossing(a: &Point2, b: &Point2, q: &Point2) -> Crossing {
    let straddles = (a.y > q.y) != (b.y > q.y);
    if !straddles && !in_box(a, b, q) {
        return Crossing::None;
    }
    let o = orient2d(a, b, q);
    if o.is_zero() && in_box(a, b, q) {
        return Crossing::OnEdge;
    }
    if !straddles {
        return Crossing::None;
    }
    // Upward edge: `q` left of it means the crossing is right of `q`.
    let upward = b.y > a.y;
    if (upward && o == Sign::Positive) || (!upward && o == Sign::Negative) {
        Crossing::Right
    } else {
        Crossing::None
    }
}

/// The sign of the area of a simple ring with distinct vertices: the turn at its
/// lexicographically smallest vertex, which is a convex corner.
pub(crate) fn ring_orientation(ring: &[Point2]) -> Sign {
    let n = ring.len();
    let k = (0..n)
        .min_by(|&i, &j| lex_cmp(&ring[i], &ring[j]))
        .expect("ring is not empty");
    orient2d(&ring[(k + n - 1) % n], &ring[k], &ring[(k + 1) % n])
}

/// The edges of a ring as `(a, b)` pairs, the last one closing it.
pub(crate) fn ring_edges(ring: &[Point2]) -> impl Iterator<Item = (&Point2, &Point2)> {
    let n = ring.len();
    (0..n).map(move |i| (&ring[i], &ring[(i + 1) % n]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point2 {
        Point2::new(x, y)
    }

    #[test]
    fn segment_contacts() {
        // Proper crossing.
        assert!(segments_intersect(
            &p(0., 0.),
            &p(2., 2.),
            &p(0., 2.),
            &p(2., 0.)
        ));
        // T-junction: an endpoint in the other's interior.
        assert!(segments_intersect(
            &p(0., 0.),
            &p(2., 0.),
            &p(1., 0.),
            &p(1., 5.)
        ));
        // Shared endpoint.
        assert!(segments_intersect(
            &p(0., 0.),
            &p(2., 0.),
            &p(2., 0.),
            &p(3., 5.)
        ));
        // Collinear overlap, collinear apart, parallel.
        assert!(segments_intersect(
            &p(0., 0.),
            &p(2., 0.),
            &p(1., 0.),
            &p(3., 0.)
        ));
        assert!(!segments_intersect(
            &p(0., 0.),
            &p(1., 0.),
            &p(2., 0.),
            &p(3., 0.)
        ));
        assert!(!segments_intersect(
            &p(0., 0.),
            &p(2., 0.),
            &p(0., 1.),
            &p(2., 1.)
        ));
        // On the line of the other but beyond it.
        assert!(!segments_intersect(
            &p(0., 0.),
            &p(1., 1.),
            &p(2., 2.),
            &p(3., 0.)
        ));
        // Near miss that float rounding of an intersection point could get wrong.
        let a = p(0.1, 0.1);
        let b = p(0.3, 0.3);
        let c = p(0.2, 0.2 + 1e-17);
        assert_eq!(orient2d(&a, &b, &c).is_zero(), on_segment(&a, &b, &c));
    }

    #[test]
    fn consecutive_overlap_needs_a_spike() {
        assert!(!consecutive_overlap(&p(0., 0.), &p(1., 0.), &p(2., 0.)));
        assert!(consecutive_overlap(&p(0., 0.), &p(2., 0.), &p(1., 0.)));
        assert!(!consecutive_overlap(&p(0., 0.), &p(0., 2.), &p(0., 3.)));
        assert!(consecutive_overlap(&p(0., 0.), &p(0., 2.), &p(0., 1.)));
        assert!(!consecutive_overlap(&p(0., 0.), &p(1., 0.), &p(1., 1.)));
    }

    #[test]
    fn ring_containment_and_orientation() {
        let sq = [p(0., 0.), p(2., 0.), p(2., 2.), p(0., 2.)];
        assert_eq!(ring_orientation(&sq), Sign::Positive);
        let mut cw = sq;
        cw.reverse();
        assert_eq!(ring_orientation(&cw), Sign::Negative);
        for ring in [&sq[..], &cw[..]] {
            assert_eq!(ring_containment(ring, &p(1., 1.)), Containment::Inside);
            assert_eq!(ring_containment(ring, &p(1., 0.)), Containment::OnBoundary);
            assert_eq!(ring_containment(ring, &p(2., 2.)), Containment::OnBoundary);
            assert_eq!(ring_containment(ring, &p(3., 1.)), Containment::Outside);
            // On the ray through a vertex, outside.
            assert_eq!(ring_containment(ring, &p(-1., 2.)), Containment::Outside);
            assert_eq!(ring_containment(ring, &p(-1., 0.)), Containment::Outside);
        }
    }
}
