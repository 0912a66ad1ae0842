//! Removing Sutherland-Hodgman's zero-width bridges: a cell that the domain splits comes
//! out of the clipper as rings whose pieces are joined by edges walked both ways along a
//! bisector (and a hole cut by the cell overlaps the outer ring along one). Along each
//! bisector the clipped rings' edges are sorted, their coverage is counted (it is the
//! winding number just inside the cell, 0 or 1), and the edges are replaced by the
//! stretches covered once; the rings are then relinked at shared vertices.
//!
//! Every decision is an exact predicate on the input values: two points on a bisector
//! are ordered by the side of one with respect to a line through the other (another
//! bisector, or the line of a domain edge), or by their coordinates when both are
//! domain vertices.

use super::restricted::{Clipper, Support, Vertex};
use crate::polygon::Domain;
use crate::predicates::kernel::Kernel;
use crate::predicates::{Point2, Sign};
use std::cmp::Ordering;

/// A clipped ring: vertices, each with the support of the edge leaving it.
pub(super) type Ring = Vec<(Vertex, Support)>;

/// The clipped rings of one cell (`origins[p]` is the domain ring piece `p` came from, 0
/// for the outer ring) as rings without bridges, and how many of them are outer
/// boundaries of pieces (the rest are domain holes lying inside the cell). `None` when
/// no bisector is walked backwards: the rings are then right as they are.
pub(super) fn split_pieces<K: Kernel>(
    clipper: &Clipper<'_, K>,
    pieces: &[Ring],
    origins: &[usize],
    degenerate: bool,
) -> Option<(Vec<Ring>, usize)> {
    // A bisector walked backwards has a forward edge over it too: only bisectors with
    // two or more edges need looking at (most cells have none, and pay only this scan,
    // which allocates nothing). A domain edge can also lie on a bisector, but only if
    // some vertex was exactly on one (`degenerate`, from the clipper's side tests).
    if !degenerate {
        // The bisectors seen so far, on the stack; past 32 the full look below decides.
        let (mut seen, mut count) = ([0u32; 32], 0);
        let mut look = false;
        for e in pieces.iter().flatten() {
            if let Support::Bisector(k) = e.1 {
                if count == seen.len() || seen[..count].contains(&k) {
                    look = true;
                    break;
                }
                seen[count] = k;
                count += 1;
            }
        }
        if !look {
            return None;
        }
    }
    let mut lines: Vec<usize> = pieces
        .iter()
        .flatten()
        .filter_map(|e| match e.1 {
            Support::Bisector(k) => Some(k as usize),
            Support::DomainEdge(..) => None,
        })
        .collect();
    lines.sort_unstable();
    let repeated: Vec<usize> = lines
        .windows(2)
        .filter(|w| w[0] == w[1])
        .map(|w| w[0])
        .collect();
    if repeated.is_empty() && !degenerate {
        return None;
    }
    lines.dedup();
    // Edges: (from instance, to instance, support, origin ring). An instance is a
    // position in `pieces` flattened.
    let mut vertex = Vec::new();
    let mut edges: Vec<(usize, usize, Support, usize)> = Vec::new();
    for (p, piece) in pieces.iter().enumerate() {
        let base = vertex.len();
        let n = piece.len();
        for (m, &(v, s)) in piece.iter().enumerate() {
            vertex.push(v);
            edges.push((base + m, base + (m + 1) % n, s, origins[p]));
        }
    }
    // The bisector each edge lies on, if any.
    let line_of: Vec<Option<usize>> = edges
        .iter()
        .map(|&(a, b, s, _)| match s {
            Support::Bisector(k) => Some(k as usize),
            Support::DomainEdge(..) if degenerate => lines.iter().copied().find(|&k| {
                clipper.side(&vertex[a], k).is_zero() && clipper.side(&vertex[b], k).is_zero()
            }),
            Support::DomainEdge(..) => None,
        })
        .collect();
    let mut parent: Vec<usize> = (0..vertex.len()).collect();
    let mut rebuilt = false;
    let mut out_edges: Vec<(usize, usize, Support, usize)> = Vec::new();
    for &k in &lines {
        let on_k: Vec<usize> = (0..edges.len())
            .filter(|&e| line_of[e] == Some(k))
            .collect();
        if on_k.len() < 2 {
            out_edges.extend(on_k.iter().map(|&e| edges[e]));
            continue;
        }
        let along = |a: usize, b: usize| order_on_bisector(clipper, k, &vertex[a], &vertex[b]);
        // Directions: forward runs counterclockwise around the cell (inside on the left).
        let mut backward = false;
        for &e in &on_k {
            if along(edges[e].0, edges[e].1)? == Ordering::Greater {
                backward = true;
            }
        }
        if !backward {
            out_edges.extend(on_k.iter().map(|&e| edges[e]));
            continue;
        }
        rebuilt = true;
        // Endpoints sorted along the bisector, grouped where they coincide.
        let mut ends: Vec<usize> = on_k
            .iter()
            .flat_map(|&e| [edges[e].0, edges[e].1])
            .collect();
        ends.sort_unstable();
        ends.dedup();
        // Insertion sort: a handful of points, and a failed test must not reach a
        // library sort (which may panic on an inconsistent order).
        for w in 1..ends.len() {
            let mut x = w;
            while x > 0 && along(ends[x - 1], ends[x])? == Ordering::Greater {
                ends.swap(x - 1, x);
                x -= 1;
            }
        }
        let mut group = vec![0usize; vertex.len()];
        let mut reps = vec![ends[0]];
        for w in 0..ends.len() {
            if w > 0 && along(ends[w - 1], ends[w])? != Ordering::Equal {
                reps.push(ends[w]);
            }
            let g = reps.len() - 1;
            group[ends[w]] = g;
            union(&mut parent, ends[w], reps[g]);
        }
        // Coverage of each stretch between consecutive groups: +1 under forward edges,
        // -1 under backward ones.
        let mut diff = vec![0i64; reps.len() + 1];
        for &e in &on_k {
            let (a, b) = (group[edges[e].0], group[edges[e].1]);
            match a.cmp(&b) {
                Ordering::Less => {
                    diff[a] += 1;
                    diff[b] -= 1;
                }
                Ordering::Greater => {
                    diff[b] -= 1;
                    diff[a] += 1;
                }
                Ordering::Equal => {}
            }
        }
        let origin = edges[on_k[0]].3;
        let mut cover = 0;
        for g in 0..reps.len() - 1 {
            cover += diff[g];
            match cover {
                0 => {}
                1 => {
                    // On the domain boundary where a forward domain edge covers it.
                    let domain = on_k.iter().map(|&e| edges[e]).find(|e| {
                        matches!(e.2, Support::DomainEdge(..)) && group[e.0] <= g && group[e.1] > g
                    });
                    out_edges.push(match domain {
                        Some((.., s, o)) => (reps[g], reps[g + 1], s, o),
                        None => (reps[g], reps[g + 1], Support::Bisector(k as u32), origin),
                    });
                }
                // Not a winding number of a partition: leave the rings as they are.
                _ => return None,
            }
        }
    }
    if !rebuilt {
        return None;
    }
    out_edges.extend(
        (0..edges.len())
            .filter(|&e| line_of[e].is_none())
            .map(|e| edges[e]),
    );
    // Relink: from each unused edge, follow an unused edge leaving its end, until back at
    // the start. Where pieces touch at a point either continuation is a valid ring (a
    // ring pinched there is cut in two by `split_pinches` afterwards).
    let node = |parent: &mut Vec<usize>, v: usize| find(parent, v);
    // An edge between two instances of one point (a cell corner reached twice) has no
    // length: drop it.
    out_edges.retain(|e| find(&mut parent, e.0) != find(&mut parent, e.1));
    let mut leaving: Vec<Vec<usize>> = vec![Vec::new(); vertex.len()];
    for (e, &(a, ..)) in out_edges.iter().enumerate() {
        let a = node(&mut parent, a);
        leaving[a].push(e);
    }
    let mut used = vec![false; out_edges.len()];
    let mut rings = Vec::new();
    let mut outer = 0;
    for first in 0..out_edges.len() {
        if used[first] {
            continue;
        }
        let start = node(&mut parent, out_edges[first].0);
        let mut ring: Ring = Vec::new();
        let mut hole = true;
        let mut e = first;
        loop {
            used[e] = true;
            let (a, b, s, origin) = out_edges[e];
            hole &= origin > 0 && matches!(s, Support::DomainEdge(..));
            // Consecutive stretches of one bisector: drop the vertex between them.
            match ring.last() {
                Some(&(_, last)) if is_bisector(last) && same_support(last, s) => {}
                _ => ring.push((vertex[a], s)),
            }
            let b = node(&mut parent, b);
            if b == start {
                break;
            }
            let next = leaving[b].iter().copied().find(|&f| !used[f])?;
            e = next;
        }
        if ring.len() > 1
            && is_bisector(ring[0].1)
            && same_support(ring[ring.len() - 1].1, ring[0].1)
        {
            // The ring closes in the middle of a stretch: start at the last one's start.
            let last = ring.pop().expect("two or more");
            ring[0].0 = last.0;
        }
        if ring.len() < 3 {
            // Out and back along one line: no area.
            continue;
        }
        outer += usize::from(!hole);
        rings.push(ring);
    }
    Some((rings, outer))
}

/// Cuts every ring of a cell that touches itself at a single point into two rings
/// there, so that two pieces of the cell's interior that meet at a point are two outer
/// rings; `ks` are the cell's neighbours. Returns how many rings were added (each an
/// outer one: both halves run along a bisector).
///
/// The interior can pinch only at a domain vertex `d` on the cell boundary whose two
/// domain edges both leave into the open cell, with the domain reflex at `d`: the notch
/// between the edges then lies in the cell and cuts it locally in two. (Domain rings do
/// not touch; a cell corner or bisector point on a domain edge, or a convex domain
/// vertex, leaves the intersection locally convex.) The cell boundary near `d` lies in
/// the domain, so some ring runs along it through `d`. When that is the ring through `d`
/// itself, the two sides of the notch are two pieces, joined at `d` in one ring; when it
/// is another ring (a hole touching the cell boundary from inside, or pieces already
/// apart), nothing is cut. Every test is exact: sides of domain vertices, the
/// orientation of three domain vertices, and orders along a bisector.
pub(super) fn split_pinches<K: Kernel>(
    clipper: &Clipper<'_, K>,
    ks: &[usize],
    rings: &mut Vec<Ring>,
) -> usize {
    let mut added = 0;
    // A cut makes two rings that may pinch again elsewhere: look again from the start.
    'again: loop {
        for r in 0..rings.len() {
            for a in 0..rings[r].len() {
                let Vertex::Domain(d) = rings[r][a].0 else {
                    continue;
                };
                let on: Vec<usize> = ks
                    .iter()
                    .copied()
                    .filter(|&k| clipper.side(&Vertex::Domain(d), k).is_zero())
                    .collect();
                if on.is_empty() {
                    continue;
                }
                let (before, after) = clipper.around(d);
                let reflex = K::orient2d(
                    &clipper.vertex(before),
                    &clipper.vertex(d),
                    &clipper.vertex(after),
                )
                .is_negative();
                let into_cell = |k: usize| {
                    clipper.side(&Vertex::Domain(before), k).is_negative()
                        && clipper.side(&Vertex::Domain(after), k).is_negative()
                };
                if !reflex || !on.iter().all(|&k| into_cell(k)) {
                    continue;
                }
                if let Some((b, at)) = passage(clipper, &on, &rings[r], a) {
                    let (first, second) = cut_at(&rings[r], a, b, at);
                    if first.len() < 3 || second.len() < 3 {
                        continue;
                    }
                    rings[r] = first;
                    rings.push(second);
                    added += 1;
                    continue 'again;
                }
            }
        }
        return added;
    }
}

/// Where `ring` runs along a bisector in `on` through the point of its entry `a`: the
/// entry `b` whose edge holds it, and where on that edge (`Less`: inside, `Equal`: at
/// its start, `Greater`: at its end).
fn passage<K: Kernel>(
    clipper: &Clipper<'_, K>,
    on: &[usize],
    ring: &Ring,
    a: usize,
) -> Option<(usize, Ordering)> {
    let n = ring.len();
    let d = &ring[a].0;
    (0..n).find_map(|b| {
        let Support::Bisector(k) = ring[b].1 else {
            return None;
        };
        let (k, c) = (k as usize, (b + 1) % n);
        if !on.contains(&k) || b == a || c == a {
            return None;
        }
        let (u, w) = (&ring[b].0, &ring[c].0);
        let from = order_on_bisector(clipper, k, u, d)?;
        let to = order_on_bisector(clipper, k, d, w)?;
        match (from, to) {
            (Ordering::Less, Ordering::Less) => Some((b, Ordering::Less)),
            (Ordering::Equal, Ordering::Less) => Some((b, Ordering::Equal)),
            (Ordering::Less, Ordering::Equal) => Some((b, Ordering::Greater)),
            _ => None,
        }
    })
}

/// `ring` cut in two at the point of entry `a`, which edge `b` passes through (`at` as
/// from [`passage`]): from `a` round to that point, and from it round to `a`.
fn cut_at(ring: &Ring, a: usize, b: usize, at: Ordering) -> (Ring, Ring) {
    let n = ring.len();
    // Entries from `x` to `y` inclusive, cyclically.
    let span =
        |x: usize, y: usize| -> Ring { (0..=(y + n - x) % n).map(|m| ring[(x + m) % n]).collect() };
    let before = |x: usize| (x + n - 1) % n;
    match at {
        // Edge b ends at a's point: a..=b closes along it, b + 1.. is the rest.
        Ordering::Greater => (span(a, b), span((b + 1) % n, before(a))),
        // Edge b starts at a's point: a..b - 1 ends there, b.. is the rest.
        Ordering::Equal => (span(a, before(b)), span(b, before(a))),
        // Inside edge b: a..=b closes on it at a's point; the rest starts at that
        // point, leaving along edge b's bisector.
        Ordering::Less => {
            let mut rest = vec![(ring[a].0, ring[b].1)];
            rest.extend(span((b + 1) % n, before(a)));
            (span(a, b), rest)
        }
    }
}

fn is_bisector(s: Support) -> bool {
    matches!(s, Support::Bisector(_))
}

fn same_support(a: Support, b: Support) -> bool {
    matches!((a, b), (Support::Bisector(j), Support::Bisector(k)) if j == k)
}

fn find(parent: &mut [usize], mut v: usize) -> usize {
    while parent[v] != v {
        parent[v] = parent[parent[v]];
        v = parent[v];
    }
    v
}

fn union(parent: &mut [usize], a: usize, b: usize) {
    let (a, b) = (find(parent, a), find(parent, b));
    if a != b {
        parent[a] = b;
    }
}

/// The order of `p` and `q`, both on the bisector of the cell's site `i` and `k`, along
/// its counterclockwise direction around the cell (`d = rot90(s_k - s_i)`): `Less` when
/// `p` comes first. `None` only if no exact test applies (two domain edges that cross,
/// which a valid domain does not have).
pub(super) fn order_on_bisector<K: Kernel>(
    clipper: &Clipper<'_, K>,
    k: usize,
    p: &Vertex,
    q: &Vertex,
) -> Option<Ordering> {
    if let Some(s) = after_by_bisector(clipper, k, p, q) {
        return Some(ordering(s));
    }
    if let Some(s) = after_by_bisector(clipper, k, q, p) {
        return Some(ordering(s).reverse());
    }
    if let Some(s) = after_by_edge_line(clipper, k, p, q) {
        return Some(ordering(s));
    }
    if let Some(s) = after_by_edge_line(clipper, k, q, p) {
        return Some(ordering(s).reverse());
    }
    match (p, q) {
        (&Vertex::Domain(a), &Vertex::Domain(b)) => {
            let (a, b) = (clipper.vertex(a), clipper.vertex(b));
            // d = (-(ky - iy), kx - ix): order by x when d.x != 0, else by y.
            let (si, sk) = (&clipper.sites[clipper.i], &clipper.sites[k]);
            let by = |u: f64, v: f64| u.partial_cmp(&v).expect("finite");
            Some(match sk.y.partial_cmp(&si.y).expect("finite") {
                Ordering::Greater => by(b.x, a.x),
                Ordering::Less => by(a.x, b.x),
                Ordering::Equal if sk.x > si.x => by(a.y, b.y),
                Ordering::Equal => by(b.y, a.y),
            })
        }
        _ => None,
    }
}

/// `Positive` when `p` comes after `q`.
fn ordering(after: Sign) -> Ordering {
    match after {
        Sign::Positive => Ordering::Greater,
        Sign::Negative => Ordering::Less,
        Sign::Zero => Ordering::Equal,
    }
}

/// Whether `p` comes after `q` on the bisector with `k`, judged by the side of `p` of a
/// second bisector (with `m`) through `q`: along `d`, `pow_i - pow_m` grows at the rate
/// `2 (s_m - s_i) . d`, whose sign is `orient2d(s_i, s_k, s_m)`.
fn after_by_bisector<K: Kernel>(
    clipper: &Clipper<'_, K>,
    k: usize,
    p: &Vertex,
    q: &Vertex,
) -> Option<Sign> {
    let si = clipper.sites[clipper.i].position();
    let sk = clipper.sites[k].position();
    let through: [Option<usize>; 2] = match *q {
        Vertex::Center { j, k: l } => [Some(j as usize), Some(l as usize)],
        Vertex::Crossing { j, .. } => [Some(j as usize), None],
        Vertex::Domain(_) => [None, None],
    };
    through.into_iter().flatten().find_map(|m| {
        if m == k {
            return None;
        }
        let rate = K::orient2d(&si, &sk, &clipper.sites[m].position());
        (!rate.is_zero()).then(|| clipper.side(p, m).times(rate))
    })
}

/// Whether `p` comes after `q` on the bisector with `k`, where `q` is a crossing of a
/// domain edge `q0 q1` with it, judged by the side of `p` of that edge's line: along
/// `d`, `orient2d(q0, q1, .)` grows at the rate `(q1 - q0) . (s_k - s_i)`, the sign of
/// `pow_i - pow_k` at `q1` (the edge crosses the bisector).
fn after_by_edge_line<K: Kernel>(
    clipper: &Clipper<'_, K>,
    k: usize,
    p: &Vertex,
    q: &Vertex,
) -> Option<Sign> {
    let Vertex::Crossing { e, j } = *q else {
        return None;
    };
    if j as usize != k {
        return None;
    }
    let (q0, q1) = clipper.edge(e);
    let (si, sk) = (&clipper.sites[clipper.i], &clipper.sites[k]);
    let rate = K::power_compare(&q1, si, sk);
    let side = match *p {
        Vertex::Domain(a) => K::orient2d(&q0, &q1, &clipper.vertex(a)),
        // A point of the segment a b is on the side both ends share (if they do).
        Vertex::Crossing { e: f, .. } => {
            let (a, b) = clipper.edge(f);
            let (ga, gb) = (K::orient2d(&q0, &q1, &a), K::orient2d(&q0, &q1, &b));
            if ga.times(gb).is_negative() {
                return None;
            }
            if ga.is_zero() {
                gb
            } else {
                ga
            }
        }
        Vertex::Center { .. } => return None,
    };
    Some(side.times(rate))
}

/// Whether every vertex and edge midpoint of `ring` lies in the closed domain, up to
/// `tol` (constructions). For tests.
#[doc(hidden)]
pub fn ring_in_domain_approx(domain: &Domain, ring: &[Point2], tol: f64) -> bool {
    use crate::polygon::Containment;
    let n = ring.len();
    (0..n).all(|m| {
        let (a, b) = (ring[m], ring[(m + 1) % n]);
        [a, Point2::new(0.5 * (a.x + b.x), 0.5 * (a.y + b.y))]
            .iter()
            .all(|q| {
                domain.contains(q) != Containment::Outside
                    || domain.distance_to_boundary_approx(q) <= tol
            })
    })
}
