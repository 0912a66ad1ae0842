//! Finding one pair of touching edges among all rings: a Shamos–Hoey sweep with exact
//! predicates, O(n log n), and an exhaustive bounding-box scan that serves as its
//! fallback and test oracle.
//!
//! Preconditions (checked before, in `validate`): every ring has at least 3 vertices,
//! all vertices of all rings are distinct points, and consecutive edges meet only at
//! their shared vertex. Consecutive edges are therefore never tested here; every other
//! contact between closed edges counts.

use super::exact::{lex_cmp, segments_intersect};
use crate::predicates::{orient2d, Point2, Sign};

/// An edge: `ring` (0 outer, `k` hole `k - 1`) and `edge` (from vertex `edge`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct EdgeRef {
    pub ring: usize,
    pub edge: usize,
}

#[derive(Clone, Copy, Debug)]
struct Seg {
    /// Lexicographically smaller endpoint.
    l: Point2,
    r: Point2,
    ring: u32,
    edge: u32,
    ring_len: u32,
}

impl Seg {
    fn id(&self) -> EdgeRef {
        EdgeRef {
            ring: self.ring as usize,
            edge: self.edge as usize,
        }
    }
}

fn consecutive(a: &Seg, b: &Seg) -> bool {
    let n = a.ring_len;
    a.ring == b.ring && ((a.edge + 1) % n == b.edge || (b.edge + 1) % n == a.edge)
}

fn touching(a: &Seg, b: &Seg) -> bool {
    !consecutive(a, b) && segments_intersect(&a.l, &a.r, &b.l, &b.r)
}

fn ordered(a: EdgeRef, b: EdgeRef) -> (EdgeRef, EdgeRef) {
    if a <= b {
        (a, b)
    } else {
        (b, a)
    }
}

fn segments(rings: &[&[Point2]]) -> (Vec<Seg>, Vec<usize>) {
    let mut segs = Vec::new();
    let mut first = Vec::with_capacity(rings.len());
    for (r, ring) in rings.iter().enumerate() {
        first.push(segs.len());
        let n = ring.len();
        for i in 0..n {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            let (l, r_) = if lex_cmp(&a, &b).is_le() {
                (a, b)
            } else {
                (b, a)
            };
            segs.push(Seg {
                l,
                r: r_,
                ring: r as u32,
                edge: i as u32,
                ring_len: n as u32,
            });
        }
    }
    (segs, first)
}

/// One pair of non-consecutive edges that share a point, if any. `order` lists every
/// vertex `(ring, index)` in lexicographic order of position.
pub(crate) fn find_touching_pair(
    rings: &[&[Point2]],
    order: &[(usize, usize)],
) -> Option<(EdgeRef, EdgeRef)> {
    match sweep(rings, order) {
        Ok(found) => found,
        Err(Inconsistent) => {
            debug_assert!(false, "sweep status inconsistent (this is a bug)");
            exhaustive(rings)
        }
    }
}

/// The sweep lost track of a segment: impossible when the preconditions hold.
#[derive(Debug)]
struct Inconsistent;

/// Shamos–Hoey over the vertices in lexicographic order. Every pair of segments that
/// becomes adjacent in the status is tested, so the leftmost contact is found before the
/// status order could become invalid; the search stops at the first contact.
fn sweep(
    rings: &[&[Point2]],
    order: &[(usize, usize)],
) -> Result<Option<(EdgeRef, EdgeRef)>, Inconsistent> {
    let (segs, first) = segments(rings);
    let mut status = Status::default();
    let hit = |a: u32, b: u32| Some(ordered(segs[a as usize].id(), segs[b as usize].id()));
    for &(ring, v) in order {
        let p = rings[ring][v];
        let n = rings[ring].len();
        let incoming = (first[ring] + (v + n - 1) % n) as u32;
        let outgoing = (first[ring] + v) as u32;
        let incident = [incoming, outgoing];
        let ends_here = |e: u32| segs[e as usize].r == p;

        // Segments ending at p leave the status; their old neighbours meet.
        let ending: Vec<u32> = incident.iter().copied().filter(|&e| ends_here(e)).collect();
        if !ending.is_empty() {
            let side = |t: u32| {
                let s = &segs[t as usize];
                orient2d(&s.l, &s.r, &p)
            };
            let pos = status.lower_bound(|t| Ok::<_, ()>(side(t) == Sign::Positive));
            let pos = pos.map_err(|_| Inconsistent)?;
            let mut through = 0;
            for t in status.iter_from(pos) {
                if !side(t).is_zero() {
                    break;
                }
                if !ending.contains(&t) {
                    // p, a vertex of the ending edges, lies on t.
                    return Ok(hit(t, ending[0]));
                }
                through += 1;
            }
            if through != ending.len() {
                return Err(Inconsistent);
            }
            let below = status.before(pos);
            let mut at = pos;
            for _ in 0..through {
                at = status.remove(at);
            }
            if let (Some(b), Some(a)) = (below, status.get(at)) {
                if touching(&segs[b as usize], &segs[a as usize]) {
                    return Ok(hit(b, a));
                }
            }
        }

        // Segments starting at p enter; each meets its new neighbours.
        for s in incident.iter().copied().filter(|&e| !ends_here(e)) {
            let sr = segs[s as usize].r;
            let below_s = |t: u32| -> Result<bool, u32> {
                let ts = &segs[t as usize];
                match orient2d(&ts.l, &ts.r, &p) {
                    Sign::Positive => Ok(true),
                    Sign::Negative => Ok(false),
                    // Both start at p: order them by direction.
                    Sign::Zero if incident.contains(&t) => match orient2d(&p, &ts.r, &sr) {
                        Sign::Positive => Ok(true),
                        Sign::Negative => Ok(false),
                        Sign::Zero => Err(t),
                    },
                    Sign::Zero => Err(t),
                }
            };
            let pos = match status.lower_bound(below_s) {
                Ok(pos) => pos,
                Err(t) => return Ok(hit(t, s)),
            };
            let neighbours = [status.before(pos), status.get(pos)];
            status.insert(pos, s);
            for t in neighbours.into_iter().flatten() {
                if touching(&segs[t as usize], &segs[s as usize]) {
                    return Ok(hit(t, s));
                }
            }
        }
    }
    Ok(None)
}

/// Every pair whose bounding boxes overlap, found by sorting on the left end.
/// Quadratic in the worst case; the oracle for the sweep.
pub(crate) fn exhaustive(rings: &[&[Point2]]) -> Option<(EdgeRef, EdgeRef)> {
    let (mut segs, _) = segments(rings);
    segs.sort_by(|a, b| lex_cmp(&a.l, &b.l));
    let mut best: Option<(EdgeRef, EdgeRef)> = None;
    for (i, a) in segs.iter().enumerate() {
        for b in &segs[i + 1..] {
            if b.l.x > a.r.x {
                break;
            }
            if touching(a, b) {
                let pair = ordered(a.id(), b.id());
                if best.map_or(true, |b| pair < b) {
                    best = Some(pair);
                }
            }
        }
    }
    best
}

/// Segments crossing the sweep line, bottom to top, in blocks so that insertion and
/// removal move at most a block (the status can hold most edges of a spiky polygon).
#[derive(Default)]
struct Status {
    /// Never empty blocks; each at most `2 * BLOCK` long.
    blocks: Vec<Vec<u32>>,
}

const BLOCK: usize = 256;

/// A slot in the status; `(last block, its length)` or `(0, 0)` is the end.
#[derive(Clone, Copy, Debug)]
struct Pos {
    block: usize,
    offset: usize,
}

impl Status {
    /// The first slot whose segment is not `below` (the `below` ones come first).
    fn lower_bound<E>(&self, mut below: impl FnMut(u32) -> Result<bool, E>) -> Result<Pos, E> {
        let (mut lo, mut hi) = (0, self.blocks.len());
        while lo < hi {
            let mid = (lo + hi) / 2;
            if below(*self.blocks[mid].last().expect("blocks are never empty"))? {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        if lo == self.blocks.len() {
            return Ok(self.end());
        }
        let block = &self.blocks[lo];
        // Its last segment is known not to be below.
        let (mut l, mut h) = (0, block.len() - 1);
        while l < h {
            let m = (l + h) / 2;
            if below(block[m])? {
                l = m + 1;
            } else {
                h = m;
            }
        }
        Ok(Pos {
            block: lo,
            offset: l,
        })
    }

    fn end(&self) -> Pos {
        match self.blocks.last() {
            None => Pos {
                block: 0,
                offset: 0,
            },
            Some(b) => Pos {
                block: self.blocks.len() - 1,
                offset: b.len(),
            },
        }
    }

    fn get(&self, p: Pos) -> Option<u32> {
        self.blocks.get(p.block)?.get(p.offset).copied()
    }

    fn before(&self, p: Pos) -> Option<u32> {
        if p.offset > 0 {
            Some(self.blocks[p.block][p.offset - 1])
        } else if p.block > 0 {
            self.blocks[p.block - 1].last().copied()
        } else {
            None
        }
    }

    fn iter_from(&self, p: Pos) -> impl Iterator<Item = u32> + '_ {
        let head = self.blocks.get(p.block).map_or(&[][..], |b| &b[p.offset..]);
        let tail = self.blocks.iter().skip(p.block + 1).flatten();
        head.iter().chain(tail).copied()
    }

    fn insert(&mut self, p: Pos, id: u32) {
        if self.blocks.is_empty() {
            self.blocks.push(vec![id]);
            return;
        }
        let block = &mut self.blocks[p.block];
        block.insert(p.offset, id);
        if block.len() > 2 * BLOCK {
            let tail = block.split_off(BLOCK);
            self.blocks.insert(p.block + 1, tail);
        }
    }

    /// Removes the segment at `p`; returns the slot of the one that followed it.
    fn remove(&mut self, p: Pos) -> Pos {
        let block = &mut self.blocks[p.block];
        block.remove(p.offset);
        if block.is_empty() {
            self.blocks.remove(p.block);
            return if p.block < self.blocks.len() {
                Pos {
                    block: p.block,
                    offset: 0,
                }
            } else {
                self.end()
            };
        }
        if p.offset == block.len() && p.block + 1 < self.blocks.len() {
            Pos {
                block: p.block + 1,
                offset: 0,
            }
        } else {
            p
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::exact::consecutive_overlap;
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The sweep's preconditions: distinct vertices, no spikes.
    fn preconditions_hold(rings: &[&[Point2]]) -> bool {
        let mut all: Vec<Point2> = rings.iter().flat_map(|r| r.iter().copied()).collect();
        all.sort_by(lex_cmp);
        if all.windows(2).any(|w| w[0] == w[1]) {
            return false;
        }
        rings.iter().all(|r| {
            let n = r.len();
            n >= 3
                && (0..n).all(|v| !consecutive_overlap(&r[(v + n - 1) % n], &r[v], &r[(v + 1) % n]))
        })
    }

    fn lex_order(rings: &[&[Point2]]) -> Vec<(usize, usize)> {
        let mut order: Vec<(usize, usize)> = rings
            .iter()
            .enumerate()
            .flat_map(|(r, ring)| (0..ring.len()).map(move |i| (r, i)))
            .collect();
        order.sort_by(|a, b| lex_cmp(&rings[a.0][a.1], &rings[b.0][b.1]));
        order
    }

    fn agree(rings: &[&[Point2]]) -> Option<bool> {
        if !preconditions_hold(rings) {
            return None;
        }
        let fast = sweep(rings, &lex_order(rings)).expect("consistent sweep");
        let slow = exhaustive(rings);
        assert_eq!(
            fast.is_some(),
            slow.is_some(),
            "{rings:?}: sweep {fast:?}, exhaustive {slow:?}"
        );
        if let Some((a, b)) = fast {
            // The reported pair really touches.
            let seg = |e: EdgeRef| {
                let r = rings[e.ring];
                (r[e.edge], r[(e.edge + 1) % r.len()])
            };
            let ((p1, p2), (q1, q2)) = (seg(a), seg(b));
            assert!(
                segments_intersect(&p1, &p2, &q1, &q2),
                "{rings:?}: {a:?} {b:?}"
            );
        }
        Some(fast.is_some())
    }

    #[test]
    fn sweep_agrees_with_exhaustive_on_grid_rings() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
        let (mut tested, mut clean) = (0, 0);
        for _ in 0..20_000 {
            let n = rng.gen_range(3..9);
            let grid = rng.gen_range(3..7);
            let ring: Vec<Point2> = (0..n)
                .map(|_| Point2::new(rng.gen_range(0..grid) as f64, rng.gen_range(0..grid) as f64))
                .collect();
            if let Some(ok) = agree(&[&ring]) {
                tested += 1;
                clean += usize::from(!ok);
            }
        }
        assert!(
            tested > 5000 && clean > 200,
            "{tested} tested, {clean} simple"
        );
    }

    #[test]
    fn sweep_agrees_with_exhaustive_on_grid_holes() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(12);
        let outer = [
            Point2::new(0.0, 0.0),
            Point2::new(8.0, 0.0),
            Point2::new(8.0, 8.0),
            Point2::new(0.0, 8.0),
        ];
        let (mut tested, mut clean) = (0, 0);
        for _ in 0..20_000 {
            let holes: Vec<Vec<Point2>> = (0..rng.gen_range(1..5))
                .map(|_| {
                    let (x, y) = (rng.gen_range(0..8) as f64, rng.gen_range(0..8) as f64);
                    let (w, h) = (rng.gen_range(1..4) as f64, rng.gen_range(1..4) as f64);
                    if rng.gen_bool(0.5) {
                        vec![
                            Point2::new(x, y),
                            Point2::new(x + w, y),
                            Point2::new(x + w, y + h),
                            Point2::new(x, y + h),
                        ]
                    } else {
                        vec![
                            Point2::new(x, y),
                            Point2::new(x + w, y + h),
                            Point2::new(x, y + h),
                        ]
                    }
                })
                .collect();
            let mut rings: Vec<&[Point2]> = vec![&outer];
            rings.extend(holes.iter().map(Vec::as_slice));
            if let Some(ok) = agree(&rings) {
                tested += 1;
                clean += usize::from(!ok);
            }
        }
        assert!(
            tested > 5000 && clean > 200,
            "{tested} tested, {clean} disjoint"
        );
    }

    #[test]
    fn sweep_agrees_on_large_inputs() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(13);
        // A spiky star: most edges are active at once, so the status spans many blocks.
        let n = 4000;
        let star: Vec<Point2> = (0..n)
            .map(|k| {
                let t = k as f64 * std::f64::consts::TAU / n as f64;
                let r = if k % 2 == 0 {
                    3e3
                } else {
                    rng.gen_range(5e4..1e5)
                };
                Point2::new((r * t.cos()).round(), (r * t.sin()).round())
            })
            .collect();
        assert_eq!(agree(&[&star]), Some(false));
        let mut crossed = 0;
        for _ in 0..20 {
            // Move one tip across its neighbours.
            let mut bent = star.clone();
            let k = 2 * rng.gen_range(0..n / 2) + 1;
            let shift = rng.gen_range(-3000.0..3000.0f64).round();
            bent[k] = Point2::new(bent[k].x + shift, bent[k].y - shift);
            crossed += usize::from(agree(&[&bent]) == Some(true));
        }
        assert!(crossed > 5, "{crossed}");
        // Hundreds of small holes on a grid, some touching.
        for _ in 0..4 {
            let outer = [
                Point2::new(0.0, 0.0),
                Point2::new(200.0, 0.0),
                Point2::new(200.0, 200.0),
                Point2::new(0.0, 200.0),
            ];
            let holes: Vec<Vec<Point2>> = (0..400)
                .map(|_| {
                    let (x, y) = (rng.gen_range(1..196) as f64, rng.gen_range(1..196) as f64);
                    let (w, h) = (rng.gen_range(1..4) as f64, rng.gen_range(1..4) as f64);
                    vec![
                        Point2::new(x, y),
                        Point2::new(x + w, y),
                        Point2::new(x, y + h),
                    ]
                })
                .collect();
            let mut rings: Vec<&[Point2]> = vec![&outer];
            rings.extend(holes.iter().map(Vec::as_slice));
            agree(&rings);
            // Keep only holes apart from the earlier ones: a valid domain.
            let mut kept: Vec<&[Point2]> = vec![&outer];
            for h in &holes {
                kept.push(h);
                if !preconditions_hold(&kept) || exhaustive(&kept).is_some() {
                    kept.pop();
                }
            }
            assert!(kept.len() > 50);
            assert_eq!(agree(&kept), Some(false));
        }
    }

    #[test]
    fn sweep_handles_vertical_edges_and_shared_start() {
        // Two edges leaving the leftmost vertex, one of them vertical.
        let ring = [
            Point2::new(0.0, 0.0),
            Point2::new(2.0, 1.0),
            Point2::new(0.0, 3.0),
        ];
        assert_eq!(agree(&[&ring]), Some(false));
        // A vertex exactly on a vertical edge of another ring.
        let outer = [
            Point2::new(0.0, 0.0),
            Point2::new(4.0, 0.0),
            Point2::new(4.0, 4.0),
            Point2::new(0.0, 4.0),
        ];
        let hole = [
            Point2::new(4.0, 2.0),
            Point2::new(2.0, 1.0),
            Point2::new(2.0, 3.0),
        ];
        assert_eq!(agree(&[&outer, &hole]), Some(true));
    }

    #[test]
    fn status_keeps_order_across_blocks() {
        let mut s = Status::default();
        let n = 5 * BLOCK as u32;
        // Insert even numbers, then odd ones, in sorted position.
        for v in (0..n).step_by(2).chain((1..n).step_by(2)) {
            let pos = s.lower_bound(|t| Ok::<_, ()>(t < v)).expect("infallible");
            s.insert(pos, v);
        }
        assert!(s.blocks.len() > 1);
        let all: Vec<u32> = s
            .iter_from(Pos {
                block: 0,
                offset: 0,
            })
            .collect();
        assert_eq!(all, (0..n).collect::<Vec<_>>());
        // Remove a run across a block boundary.
        let first_len = s.blocks[0].len() as u32;
        let mut at = s
            .lower_bound(|t| Ok::<_, ()>(t < first_len - 2))
            .expect("infallible");
        assert_eq!(s.before(at), Some(first_len - 3));
        for _ in 0..4 {
            at = s.remove(at);
        }
        assert_eq!(s.get(at), Some(first_len + 2));
        assert_eq!(s.before(at), Some(first_len - 3));
        let left: Vec<u32> = s
            .iter_from(Pos {
                block: 0,
                offset: 0,
            })
            .collect();
        assert_eq!(left.len(), n as usize - 4);
        assert!(left.windows(2).all(|w| w[0] < w[1]));
    }
}
