//! Clipped cells from the boundary trace, without clipping whole domain rings.
//!
//! The trace already cut every domain edge into its shares of the cells it crosses. A
//! cell's part of the domain is bounded by those shares, chained where they meet at
//! domain vertices, and by arcs of the cell's own boundary: from each chain's exit, walk
//! counterclockwise along the cell to the next chain's entry (the domain lies on the left
//! of its boundary, so just past an exit the cell's boundary runs inside the domain).
//! This is Weiler and Atherton's clipping with the convex cell as the window. It costs
//! time linear in the cell's output, where Sutherland and Hodgman pass over every domain
//! ring once per bisector.
//!
//! It serves only cells whose trace found no exact zero. Then every chain end is a
//! crossing strictly inside a cell edge, no two coincide, and the domain touches the cell
//! nowhere else, so the pieces come out separate (no bridges, no pinches). The order of
//! two chain ends on one cell edge is exact ([`Kernel::orient_at_crossing`]). Anything
//! unexpected returns `None`, and the caller clips the cell instead.

use super::restricted::{Clipper, Support, Vertex};
use crate::predicates::kernel::Kernel;
use crate::predicates::Sign;
use std::cmp::Ordering;

/// Domain edge `e`'s share of a cell: from `from` to `to` in the edge's stored direction.
/// Each end is a domain vertex or a crossing with one of the cell's bisectors.
#[derive(Clone, Copy, Debug)]
pub(super) struct Share {
    pub(super) e: u32,
    pub(super) from: Vertex,
    pub(super) to: Vertex,
}

/// A chain end on the cell boundary: where a share enters or leaves the cell.
#[derive(Clone, Copy)]
struct End {
    /// Position of its cell edge in the counterclockwise order.
    pos: u32,
    share: u32,
    entry: bool,
}

/// Buffers kept from cell to cell.
#[derive(Default)]
pub(super) struct StitchScratch {
    ends: Vec<End>,
    used: Vec<bool>,
    /// The index into the sorted ends of each share's exit.
    exit_at: Vec<u32>,
}

/// The cell's part of the domain as rings in `rings[..count]` (the outer boundary of
/// each piece counterclockwise, holes clockwise), returned as `(count, pieces)`.
///
/// `edges` are the neighbours whose bisectors bound the cell, counterclockwise; `closed`
/// when the cell is bounded (the last edge meets the first), else the list runs from one
/// unbounded edge to the other. `shares` are the cell's shares, sorted by edge.
pub(super) fn stitch<K: Kernel>(
    clipper: &Clipper<'_, K>,
    edges: &[usize],
    closed: bool,
    shares: &[Share],
    s: &mut StitchScratch,
    rings: &mut Vec<Vec<(Vertex, Support)>>,
) -> Option<(usize, usize)> {
    let d = edges.len();
    if shares.is_empty() || d == 0 {
        return None;
    }
    s.ends.clear();
    for (n, sh) in shares.iter().enumerate() {
        for (v, entry) in [(sh.from, true), (sh.to, false)] {
            match v {
                Vertex::Crossing { j, .. } => {
                    let pos = edges.iter().position(|&k| k == j as usize)?;
                    s.ends.push(End {
                        pos: pos as u32,
                        share: n as u32,
                        entry,
                    });
                }
                Vertex::Domain(_) => {}
                Vertex::Center { .. } => return None,
            }
        }
    }
    if !sort_ends(clipper, edges, shares, &mut s.ends) {
        return None;
    }
    s.used.clear();
    s.used.resize(shares.len(), false);
    s.exit_at.clear();
    s.exit_at.resize(shares.len(), u32::MAX);
    for (x, end) in s.ends.iter().enumerate() {
        if !end.entry {
            s.exit_at[end.share as usize] = x as u32;
        }
    }
    let share_of_edge = |e: u32| shares.binary_search_by_key(&e, |sh| sh.e).ok();
    let mut count = 0;
    let mut pieces = 0;
    let mut take_ring = |rings: &mut Vec<Vec<(Vertex, Support)>>| {
        if rings.len() == count {
            rings.push(Vec::new());
        }
        rings[count].clear();
        count += 1;
        count - 1
    };
    // Rings through the cell boundary: chain, walk, chain, ... back to the first entry.
    let m = s.ends.len();
    for first in 0..m {
        let end = s.ends[first];
        if !end.entry || s.used[end.share as usize] {
            continue;
        }
        let r = take_ring(rings);
        let mut y = first;
        loop {
            // Along the chain that enters at y, to its exit.
            let mut n = s.ends[y].share as usize;
            let e = shares[n].e;
            rings[r].push((shares[n].from, Support::DomainEdge(e)));
            let exit = loop {
                if std::mem::replace(&mut s.used[n], true) {
                    return None;
                }
                match shares[n].to {
                    Vertex::Domain(b) => {
                        n = share_of_edge(b)?;
                        if !matches!(shares[n].from, Vertex::Domain(a) if a == b) {
                            return None;
                        }
                        rings[r].push((Vertex::Domain(b), Support::DomainEdge(b)));
                    }
                    Vertex::Crossing { j, .. } => {
                        rings[r].push((shares[n].to, Support::Bisector(j)));
                        break s.exit_at[n] as usize;
                    }
                    Vertex::Center { .. } => return None,
                }
            };
            // Along the cell boundary, to the next end: an entry.
            let mut next = exit + 1;
            let wrapped = next == m;
            if wrapped {
                if !closed {
                    return None;
                }
                next = 0;
            }
            if !s.ends[next].entry {
                return None;
            }
            let (px, py) = (s.ends[exit].pos as usize, s.ends[next].pos as usize);
            let turns = if closed {
                match (py + d - px) % d {
                    0 if wrapped => d,
                    t => t,
                }
            } else {
                py - px
            };
            for t in 0..turns {
                let (j, k) = (edges[(px + t) % d], edges[(px + t + 1) % d]);
                let center = Vertex::Center {
                    j: j as u32,
                    k: k as u32,
                };
                rings[r].push((center, Support::Bisector(k as u32)));
            }
            if next == first {
                break;
            }
            if s.used[s.ends[next].share as usize] {
                return None;
            }
            y = next;
        }
        pieces += 1;
    }
    // Rings wholly inside the cell: every share not on a chain, followed around.
    let mut outer_inside = false;
    for start in 0..shares.len() {
        if s.used[start] {
            continue;
        }
        let r = take_ring(rings);
        let mut n = start;
        loop {
            s.used[n] = true;
            let Vertex::Domain(a) = shares[n].from else {
                return None;
            };
            rings[r].push((Vertex::Domain(a), Support::DomainEdge(a)));
            let Vertex::Domain(b) = shares[n].to else {
                return None;
            };
            n = share_of_edge(b)?;
            if n == start {
                break;
            }
            if s.used[n] {
                return None;
            }
        }
        if clipper.on_outer_ring(shares[start].e) {
            outer_inside = true;
            pieces += 1;
        }
    }
    // No chain ends: the cell boundary lies wholly inside the domain or wholly outside.
    // Outside exactly when the outer ring lies inside the cell (a cell that meets the
    // domain with its boundary outside it holds the whole domain).
    if m == 0 && !outer_inside {
        if !closed {
            return None;
        }
        let r = take_ring(rings);
        for t in 0..d {
            let (j, k) = (edges[t], edges[(t + 1) % d]);
            let center = Vertex::Center {
                j: j as u32,
                k: k as u32,
            };
            rings[r].push((center, Support::Bisector(k as u32)));
        }
        pieces += 1;
    }
    Some((count, pieces))
}

/// Sorts the chain ends counterclockwise along the cell boundary: by cell edge, then
/// along it. False when two ends on one edge coincide (never without an exact zero).
fn sort_ends<K: Kernel>(
    clipper: &Clipper<'_, K>,
    edges: &[usize],
    shares: &[Share],
    ends: &mut [End],
) -> bool {
    let si = &clipper.sites[clipper.i];
    let mut tie = false;
    ends.sort_unstable_by(|x, y| {
        x.pos.cmp(&y.pos).then_with(|| {
            if (x.share, x.entry) == (y.share, y.entry) {
                return Ordering::Equal;
            }
            let (ex, ey) = (shares[x.share as usize].e, shares[y.share as usize].e);
            let sj = &clipper.sites[edges[x.pos as usize]];
            let ((a0, a1), (b0, b1)) = (clipper.edge(ex), clipper.edge(ey));
            // Where y's edge crosses the bisector, against the line of x's edge. Along
            // the cell's counterclockwise direction t on the bisector, orient(a0, a1, y) =
            // dist * ((a1 - a0) . n) with n = sj - si the outward normal: negative for
            // an entry (the edge runs inward), positive for an exit.
            let side = K::orient_at_crossing(&a0, &a1, &b0, &b1, si, sj);
            let ahead = if x.entry {
                side.times(Sign::Negative)
            } else {
                side
            };
            match ahead {
                Sign::Positive => Ordering::Less,
                Sign::Negative => Ordering::Greater,
                Sign::Zero => {
                    tie = true;
                    Ordering::Equal
                }
            }
        })
    });
    !tie
}
