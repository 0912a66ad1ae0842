//! Exact validation of the rings of a domain (DESIGN.md, "Inputs"). Checks run in this
//! order and the first failure is returned: input domain, vertex count, distinct
//! vertices, zero area, spikes (consecutive edges folding back), touching edges (within
//! and between rings), holes outside the outer ring or inside another hole.

use super::error::DomainError;
use super::exact::{consecutive_overlap, lex_cmp, ring_containment, Containment};
use super::sweep::find_touching_pair;
use crate::predicates::{domain, orient2d, Point2};

/// Ring 0 is the outer ring, the others are holes; orientation does not matter.
pub(crate) fn validate_rings(rings: &[&[Point2]]) -> Result<(), DomainError> {
    check_rings_apart(rings)?;
    check_nesting(rings)
}

/// Every check but the nesting: the rings are valid, simple and pairwise disjoint.
/// Errors name ring 0 "outer ring" and ring `k` "hole `k - 1`".
pub(crate) fn check_rings_apart(rings: &[&[Point2]]) -> Result<(), DomainError> {
    for (ring, points) in rings.iter().enumerate() {
        for (i, p) in points.iter().enumerate() {
            domain::validate_point2(i, p)
                .map_err(|source| DomainError::InvalidPoint { ring, source })?;
        }
    }
    for (ring, points) in rings.iter().enumerate() {
        if points.len() < 3 {
            return Err(DomainError::TooFewVertices {
                ring,
                found: points.len(),
            });
        }
    }
    let order = distinct_vertices(rings)?;
    for (ring, points) in rings.iter().enumerate() {
        if all_collinear(points) {
            return Err(DomainError::ZeroArea { ring });
        }
    }
    for (ring, points) in rings.iter().enumerate() {
        let n = points.len();
        for v in 0..n {
            let (a, p, c) = (&points[(v + n - 1) % n], &points[v], &points[(v + 1) % n]);
            if consecutive_overlap(a, p, c) {
                let (edge_a, edge_b) = if v == 0 { (0, n - 1) } else { (v - 1, v) };
                return Err(DomainError::SelfIntersection {
                    ring,
                    edge_a,
                    edge_b,
                });
            }
        }
    }
    if let Some((a, b)) = find_touching_pair(rings, &order) {
        return Err(if a.ring == b.ring {
            DomainError::SelfIntersection {
                ring: a.ring,
                edge_a: a.edge,
                edge_b: b.edge,
            }
        } else {
            DomainError::RingsIntersect {
                ring_a: a.ring,
                edge_a: a.edge,
                ring_b: b.ring,
                edge_b: b.edge,
            }
        });
    }
    Ok(())
}

/// Sorts all vertices by position and rejects equal ones. Returns `(ring, index)` in
/// lexicographic order, the event order of the sweep.
fn distinct_vertices(rings: &[&[Point2]]) -> Result<Vec<(usize, usize)>, DomainError> {
    let mut order: Vec<(usize, usize)> = rings
        .iter()
        .enumerate()
        .flat_map(|(r, ring)| (0..ring.len()).map(move |i| (r, i)))
        .collect();
    let at = |&(r, i): &(usize, usize)| rings[r][i];
    order.sort_unstable_by(|a, b| lex_cmp(&at(a), &at(b)).then(a.cmp(b)));
    for w in order.windows(2) {
        let (a, b) = (w[0], w[1]);
        if lex_cmp(&at(&a), &at(&b)).is_eq() {
            let point = at(&a);
            return Err(if a.0 == b.0 {
                DomainError::RepeatedVertex {
                    ring: a.0,
                    first: a.1,
                    second: b.1,
                    point,
                }
            } else {
                DomainError::SharedVertex {
                    ring_a: a.0,
                    vertex_a: a.1,
                    ring_b: b.0,
                    vertex_b: b.1,
                    point,
                }
            });
        }
    }
    Ok(order)
}

/// All vertices on the line through the first two (which are distinct).
fn all_collinear(ring: &[Point2]) -> bool {
    ring[2..]
        .iter()
        .all(|q| orient2d(&ring[0], &ring[1], q).is_zero())
}

/// Rings are simple and pairwise disjoint here, so one vertex decides where a ring is.
fn check_nesting(rings: &[&[Point2]]) -> Result<(), DomainError> {
    let outside_bug =
        |what: &str| DomainError::Bug(format!("{what} on a boundary after the touching test"));
    for (hole, ring) in rings
        .iter()
        .enumerate()
        .skip(1)
        .map(|(r, ring)| (r - 1, ring))
    {
        match ring_containment(rings[0], &ring[0]) {
            Containment::Inside => {}
            Containment::Outside => return Err(DomainError::HoleOutside { hole }),
            Containment::OnBoundary => return Err(outside_bug("hole vertex")),
        }
    }
    let boxes: Vec<(Point2, Point2)> = rings.iter().map(|r| bbox(r)).collect();
    for h in 1..rings.len() {
        let q = rings[h][0];
        for k in 1..rings.len() {
            let (lo, hi) = boxes[k];
            if k == h || q.x < lo.x || q.x > hi.x || q.y < lo.y || q.y > hi.y {
                continue;
            }
            match ring_containment(rings[k], &q) {
                Containment::Outside => {}
                Containment::Inside => {
                    return Err(DomainError::HoleInsideHole {
                        hole: h - 1,
                        container: k - 1,
                    })
                }
                Containment::OnBoundary => return Err(outside_bug("hole vertex")),
            }
        }
    }
    Ok(())
}

/// The bounding box `(min, max)` of a non-empty point list.
pub(crate) fn bbox(points: &[Point2]) -> (Point2, Point2) {
    let mut lo = points[0];
    let mut hi = points[0];
    for p in points {
        lo.x = lo.x.min(p.x);
        lo.y = lo.y.min(p.y);
        hi.x = hi.x.max(p.x);
        hi.y = hi.y.max(p.y);
    }
    (lo, hi)
}
