//! The weighted straight skeleton against CGAL 6's `create_interior_weighted_straight_skeleton_2`
//! (reference/cgal/ss2w.cpp; cases and CGAL's outputs in reference/ss2w, written by
//! reference/regen_ss2w.sh). Ours: edge `i` moves at speed `weights[i]`. CGAL's weight
//! is an inverse speed on the edge ending at a vertex; the harness converts (see its
//! header and reference/README.md), and the hand cases below pin the conventions down.

use powerpack::predicates::Point2;
use powerpack::skeleton::StraightSkeleton;
use std::path::{Path, PathBuf};

#[path = "support/exact_skeleton.rs"]
mod exact_skeleton;
use exact_skeleton::assert_exact_skeleton;
#[path = "support/wpoly_case.rs"]
mod wpoly_case;
use wpoly_case::{parse_nodes, parse_wpoly, WeightedCase};

type Node = (f64, f64, f64);

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/ss2w")
}

fn case(stem: &str) -> WeightedCase {
    let path = root().join("cases").join(format!("{stem}.wpoly"));
    parse_wpoly(&std::fs::read_to_string(&path).unwrap_or_else(|_| panic!("no {path:?}")))
}

/// CGAL's output for a case: `None` when CGAL built no skeleton.
fn cgal_nodes(stem: &str) -> Option<Vec<Node>> {
    let path = root().join("expected").join(format!("{stem}.nodes"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|_| panic!("no {path:?}"));
    if text.starts_with("cgal built no skeleton") {
        return None;
    }
    Some(parse_nodes(&text))
}

/// Ours, checked as the unweighted reference test checks it.
fn build(stem: &str, c: &WeightedCase) -> StraightSkeleton {
    assert_exact_skeleton(&c.outer, &c.holes, &c.weights, stem)
}

fn event_nodes(sk: &StraightSkeleton) -> Vec<Node> {
    sk.interior_nodes()
        .map(|n| (n.position_approx.x, n.position_approx.y, n.time))
        .collect()
}

fn ours(stem: &str, c: &WeightedCase) -> Vec<Node> {
    event_nodes(&build(stem, c))
}

fn extent(c: &WeightedCase) -> f64 {
    c.outer
        .iter()
        .map(|p| p.x.abs().max(p.y.abs()))
        .fold(0.0, f64::max)
}

fn close(a: &Node, b: &Node, tol: f64) -> bool {
    (a.0 - b.0).hypot(a.1 - b.1) <= tol && (a.2 - b.2).abs() <= tol
}

/// Distinct nodes: CGAL keeps coincident nodes of simultaneous events, we merge them.
fn clusters(nodes: &[Node], tol: f64) -> Vec<Node> {
    let mut out: Vec<Node> = Vec::new();
    for n in nodes {
        if !out.iter().any(|m| close(m, n, tol)) {
            out.push(*n);
        }
    }
    out
}

/// The nodes of `a` with no partner in `b` (a one-to-one matching, greedy).
fn unmatched(a: &[Node], b: &[Node], tol: f64) -> Vec<Node> {
    let mut used = vec![false; b.len()];
    let mut out = Vec::new();
    for n in a {
        match (0..b.len()).find(|&k| !used[k] && close(&b[k], n, tol)) {
            Some(k) => used[k] = true,
            None => out.push(*n),
        }
    }
    out
}

/// Whether two consecutive edges of a ring are collinear with different weights (a
/// step in the wavefront).
fn has_step(c: &WeightedCase) -> bool {
    let mut start = 0;
    for ring in std::iter::once(&c.outer).chain(&c.holes) {
        let n = ring.len();
        for i in 0..n {
            let (a, b, d) = (ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
            let cross = (b.x - a.x) * (d.y - a.y) - (b.y - a.y) * (d.x - a.x);
            let (w_in, w_out) = (c.weights[start + (i + n - 1) % n], c.weights[start + i]);
            if cross == 0.0 && w_in != w_out {
                return true;
            }
        }
        start += n;
    }
    false
}

fn sorted(mut v: Vec<Node>) -> Vec<Node> {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v
}

/// The conventions, by hand. Square [0,2]^2 with its bottom edge (edge 0, from (0,0))
/// at speed 2: offset lines y = 2t, x = t, x = 2 - t, y = 2 - t; the left and right
/// edges (length 2 - 3t) vanish together at t = 2/3, at (2/3, 4/3) and (4/3, 4/3).
/// Rectangle [0,4]x[0,2] with its right edge (edge 1, from (4,0)) at speed 2: lines
/// y = t, y = 2 - t, x = t, x = 4 - 2t; both short edges vanish at t = 1, at (1, 1) and
/// (2, 1). (Speed 1/2, CGAL's reading of weight 2, would give (3.5, 1) instead, and the
/// weight on the edge ending at vertex 1 would make the bottom edge fast.) Both ours and
/// CGAL's committed output must give exactly these.
#[test]
fn weight_conventions_by_hand() {
    let hand: [(&str, [Node; 2]); 2] = [
        (
            "hand_square_fast_bottom",
            [
                (2.0 / 3.0, 4.0 / 3.0, 2.0 / 3.0),
                (4.0 / 3.0, 4.0 / 3.0, 2.0 / 3.0),
            ],
        ),
        (
            "hand_rectangle_fast_right",
            [(1.0, 1.0, 1.0), (2.0, 1.0, 1.0)],
        ),
    ];
    for (stem, want) in hand {
        let c = case(stem);
        // The case file is the polygon described above.
        assert_eq!(c.holes.len(), 0, "{stem}");
        assert_eq!(c.weights.iter().filter(|&&w| w == 2.0).count(), 1, "{stem}");
        let fast = c.weights.iter().position(|&w| w == 2.0).unwrap();
        let (p, q) = (c.outer[fast], c.outer[(fast + 1) % c.outer.len()]);
        let expect_edge = if stem.contains("square") {
            (Point2::new(0.0, 0.0), Point2::new(2.0, 0.0))
        } else {
            (Point2::new(4.0, 0.0), Point2::new(4.0, 2.0))
        };
        assert_eq!((p, q), expect_edge, "{stem}");
        let tol = 1e-12;
        for (who, nodes) in [
            ("ours", ours(stem, &c)),
            ("CGAL", cgal_nodes(stem).expect("CGAL built the hand case")),
        ] {
            let got = sorted(clusters(&nodes, tol));
            assert_eq!(got.len(), 2, "{stem} {who}: {got:?}");
            for (g, w) in got.iter().zip(&want) {
                assert!(close(g, w, tol), "{stem} {who}: {got:?}, want {want:?}");
            }
        }
    }
}

#[test]
fn weighted_skeleton_matches_cgal_6_reference_cases() {
    let mut names: Vec<String> = std::fs::read_dir(root().join("cases"))
        .expect("reference/ss2w/cases exists")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".wpoly"))
        .collect();
    names.sort();
    assert!(names.len() >= 20, "only {} weighted cases", names.len());
    let (mut compared, mut cgal_failed, mut with_holes, mut random) = (0, 0, 0, 0);
    let mut known_diff = 0;
    for name in &names {
        let stem = name.trim_end_matches(".wpoly");
        let c = case(stem);
        with_holes += usize::from(!c.holes.is_empty());
        random += usize::from(stem.starts_with("random_"));
        let sk = build(stem, &c);
        let ours = event_nodes(&sk);
        let Some(cgal) = cgal_nodes(stem) else {
            // CGAL 6.0.1 builds no skeleton when two consecutive edges are collinear with
            // different weights (an assertion in its builder fails), and on a few other
            // cases with a hole (`cgal_fails_*`); see reference/README.md. Ours is still
            // checked above. Any other CGAL failure is news.
            assert!(
                has_step(&c) || stem.starts_with("cgal_fails_"),
                "{stem}: CGAL failed on a case without a step"
            );
            cgal_failed += 1;
            continue;
        };
        let tol = 1e-7 * extent(&c);
        let (a, b) = (clusters(&cgal, tol), clusters(&ours, tol));
        let (missing, extra) = (unmatched(&a, &b, tol), unmatched(&b, &a, tol));
        if stem.starts_with("known_diff_") {
            // See parallel_catch_up_is_a_known_difference.
            assert!(
                !(missing.is_empty() && extra.is_empty()),
                "{stem}: agrees now"
            );
            assert!(
                known_difference(&c, &sk, &a, &b, tol).is_some(),
                "{stem}: not a known difference: CGAL {a:?}\nours {b:?}"
            );
            known_diff += 1;
            continue;
        }
        assert!(
            missing.is_empty() && extra.is_empty(),
            "{stem}: CGAL's nodes not in ours {missing:?}; ours not in CGAL's {extra:?}\n\
             CGAL {a:?}\nours {b:?}"
        );
        compared += 1;
    }
    eprintln!(
        "{compared} weighted cases agree with CGAL 6, {known_diff} known differences; CGAL \
         built no skeleton for {cgal_failed} (steps and cgal_fails_*); {with_holes} with holes, {random} random"
    );
    assert!(compared >= 20 && with_holes >= 2 && random >= 10 && known_diff >= 5);
}

/// Whether ours has an arc on a wall (a line numbered after the input edges): the
/// wavefront had a step, from collinear input edges of different weights or from
/// parallel edges of one direction and different weights that became neighbours.
fn has_wall_arc(sk: &StraightSkeleton, edges: usize) -> bool {
    sk.arcs
        .iter()
        .any(|a| a.left_edge >= edges || a.right_edge >= edges)
}

/// Whether a face of ours reaches around a hole (its cycle visits a node twice: a fast
/// front split by the hole and closed behind it, see `SkeletonFace`).
fn has_face_around_hole(sk: &StraightSkeleton) -> bool {
    sk.faces.iter().any(|f| {
        let mut seen = f.nodes.clone();
        seen.sort_unstable();
        seen.windows(2).any(|w| w[0] == w[1])
    })
}

/// An input edge's offset line: a point of it, its direction, its unit interior normal
/// and its weight (speed). Edge `i` of a ring runs from its vertex `i` to `i + 1` and
/// moves at `weights[start + i]`.
struct OffsetLine {
    p: Point2,
    d: (f64, f64),
    n: (f64, f64),
    w: f64,
}

impl OffsetLine {
    /// The time at which this line passes through `(x, y)` (a float construction).
    fn time_at(&self, x: f64, y: f64) -> f64 {
        (self.n.0 * (x - self.p.x) + self.n.1 * (y - self.p.y)) / self.w
    }

    /// Parallel to `o` and of the same direction (exact on the integer cases).
    fn same_direction(&self, o: &OffsetLine) -> bool {
        self.d.0 * o.d.1 - self.d.1 * o.d.0 == 0.0 && self.d.0 * o.d.0 + self.d.1 * o.d.1 > 0.0
    }

    /// The same line at the same speed as `o` at every time: collinear, of one
    /// direction and one weight.
    fn same_offset_line(&self, o: &OffsetLine) -> bool {
        self.same_direction(o)
            && self.w == o.w
            && self.d.0 * (o.p.y - self.p.y) - self.d.1 * (o.p.x - self.p.x) == 0.0
    }
}

fn offset_lines(c: &WeightedCase) -> Vec<OffsetLine> {
    let mut lines = Vec::new();
    let mut start = 0;
    for ring in std::iter::once(&c.outer).chain(&c.holes) {
        let n = ring.len();
        for i in 0..n {
            let (p, q) = (ring[i], ring[(i + 1) % n]);
            let d = (q.x - p.x, q.y - p.y);
            let len = d.0.hypot(d.1);
            let w = c.weights[start + i];
            lines.push(OffsetLine {
                p,
                d,
                n: (-d.1 / len, d.0 / len),
                w,
            });
        }
        start += n;
    }
    lines
}

/// The times t > 0 at which the offset lines of two parallel input edges of one
/// direction and different weights coincide, with the two edges: a faster front catching
/// up with a slower one.
fn catch_ups(c: &WeightedCase) -> Vec<(usize, usize, f64)> {
    let lines = offset_lines(c);
    let mut out = Vec::new();
    for (i, a) in lines.iter().enumerate() {
        for (j, b) in lines.iter().enumerate().skip(i + 1) {
            if a.same_direction(b) && a.w != b.w {
                // a.p is on a's line at t = 0; b's line reaches it at b.time_at(a.p).
                let t = b.time_at(a.p.x, a.p.y) / (1.0 - a.w / b.w);
                if t > 0.0 {
                    out.push((i, j, t));
                }
            }
        }
    }
    out
}

fn catch_up_times(c: &WeightedCase) -> Vec<f64> {
    catch_ups(c).into_iter().map(|(_, _, t)| t).collect()
}

/// The two known ways in which ours and CGAL's weighted skeletons differ, found by
/// [`known_difference`]; each carries the time of the first node that differs.
#[derive(Debug, Clone, Copy, PartialEq)]
enum KnownDifference {
    /// A front catching up with a parallel one (`parallel_catch_up_is_a_known_difference`).
    CatchUp(f64),
    /// Collinear edges of one weight that become neighbours (`collinear_merge_is_a_known_difference`).
    CollinearMerge(f64),
}

/// The earliest node of `a` with no partner in `b`.
fn first_unmatched(a: &[Node], b: &[Node], tol: f64) -> Option<Node> {
    unmatched(a, b, tol)
        .into_iter()
        .min_by(|m, n| m.2.total_cmp(&n.2))
}

/// The arcs of ours that end at (a node close to) `n`.
fn arcs_ending_at<'a>(
    sk: &'a StraightSkeleton,
    n: &'a Node,
    tol: f64,
) -> impl Iterator<Item = &'a powerpack::skeleton::SkeletonArc> + 'a {
    sk.arcs.iter().filter(move |arc| {
        let p = &sk.nodes[arc.to];
        close(&(p.position_approx.x, p.position_approx.y, p.time), n, tol)
    })
}

/// Whether a vertex of our wavefront passes through `n` at its time strictly inside an
/// arc (time is linear along an arc).
fn passes_through(sk: &StraightSkeleton, n: &Node, tol: f64) -> bool {
    sk.arcs.iter().any(|arc| {
        let (u, v) = (node_of(sk, arc.from), node_of(sk, arc.to));
        if !(u.2 + tol < n.2 && n.2 < v.2 - tol) {
            return false;
        }
        let s = (n.2 - u.2) / (v.2 - u.2);
        (u.0 + s * (v.0 - u.0) - n.0).hypot(u.1 + s * (v.1 - u.1) - n.1) <= tol
    })
}

fn node_of(sk: &StraightSkeleton, k: usize) -> Node {
    let p = &sk.nodes[k];
    (p.position_approx.x, p.position_approx.y, p.time)
}

/// The signature of a known difference, the one definition that both this file and
/// `reference/live_check_ss2w.sh` (through `batch_against_cgal_outputs`) use, on CGAL's
/// distinct nodes `a` and ours `b`:
/// - **catch-up**: the offset lines of two parallel input edges of one direction and
///   different weights coincide at a time ([`catch_up_times`]) when both have a node at
///   which ours starts an arc on a wall (our step between the two fronts), and the first
///   node that differs comes at that time (CGAL's ended face) or is the far end of that
///   wall arc (when CGAL's ended face ends at nodes both have, as when another front
///   arrives at the same instant);
/// - **collinear merge**: every node that differs lies, at its time, on the offset line
///   of two or more input edges that share one line at one speed, and the first node
///   of ours that differs ends an arc between two such edges that starts at a node both
///   have: the wavefront is the same, only the border between the two faces differs.
fn known_difference(
    c: &WeightedCase,
    sk: &StraightSkeleton,
    a: &[Node],
    b: &[Node],
    tol: f64,
) -> Option<KnownDifference> {
    let edges = c.weights.len();
    let missing = first_unmatched(a, b, tol);
    let extra = first_unmatched(b, a, tol);
    let first = missing
        .iter()
        .chain(&extra)
        .map(|n| n.2)
        .fold(f64::INFINITY, f64::min);
    let shared = |n: &Node| a.iter().any(|m| close(m, n, tol));
    let is_wall =
        |arc: &powerpack::skeleton::SkeletonArc| arc.left_edge >= edges || arc.right_edge >= edges;

    // Catch-up: at a catch-up time both have a node on the two coinciding lines, and
    // either ours starts a wall there (our step between the two fronts) or CGAL's first
    // node that differs is on those lines then (the far end of the face it ends).
    let lines = offset_lines(c);
    let on_line = |k: usize, n: &Node| (lines[k].time_at(n.0, n.1) - n.2).abs() <= tol;
    let pairs = catch_ups(c);
    let at_catch_up = |n: &Node| {
        pairs
            .iter()
            .any(|&(i, _, t)| (t - n.2).abs() <= tol && on_line(i, n))
    };
    let shared_catch_up_nodes: Vec<usize> = (0..sk.nodes.len())
        .filter(|&k| {
            let n = node_of(sk, k);
            sk.nodes[k].input_vertex.is_none() && shared(&n) && at_catch_up(&n)
        })
        .collect();
    let wall_starts: Vec<&powerpack::skeleton::SkeletonArc> = sk
        .arcs
        .iter()
        .filter(|arc| is_wall(arc) && shared_catch_up_nodes.contains(&arc.from))
        .collect();
    let starts_wall_at_first = wall_starts
        .iter()
        .any(|arc| (node_of(sk, arc.from).2 - first).abs() <= tol);
    // Whether edge `e`'s face of ours closes at node `k` (no arc of it goes on).
    let face_ends_at = |e: usize, k: usize| {
        let has =
            |arc: &&powerpack::skeleton::SkeletonArc| arc.left_edge == e || arc.right_edge == e;
        sk.arcs.iter().filter(has).any(|arc| arc.to == k)
            && !sk.arcs.iter().filter(has).any(|arc| arc.from == k)
    };
    // CGAL's first node that differs is on the common line of a catch-up (i, j) at its
    // time, a vertex of our wavefront passes through it then (on an arc, not at a node:
    // ours goes on where CGAL ends a face), ours differs only later, and at a shared node on that line ours either
    // starts a wall or closes the face of i or j (the caught edge vanished then).
    let cgal_ends_face_at_first = missing.is_some_and(|m| {
        (m.2 - first).abs() <= tol
            && passes_through(sk, &m, tol)
            && extra.map_or(true, |e| e.2 > first + tol)
            && pairs.iter().any(|&(i, j, t)| {
                (t - first).abs() <= tol
                    && on_line(i, &m)
                    && shared_catch_up_nodes.iter().any(|&k| {
                        let n = node_of(sk, k);
                        (n.2 - t).abs() <= tol
                            && on_line(i, &n)
                            && (wall_starts.iter().any(|arc| arc.from == k)
                                || face_ends_at(i, k)
                                || face_ends_at(j, k))
                    })
            })
    });
    let wall_end_first = extra.is_some_and(|e| {
        e.2 <= first + tol
            && wall_starts
                .iter()
                .any(|arc| close(&node_of(sk, arc.to), &e, tol))
    });
    if starts_wall_at_first || cgal_ends_face_at_first || wall_end_first {
        return Some(KnownDifference::CatchUp(first));
    }

    // Collinear merge.
    let merged =
        |e: usize| e < edges && (0..edges).any(|f| f != e && lines[e].same_offset_line(&lines[f]));
    let on_merged_line =
        |n: &Node| (0..edges).any(|e| merged(e) && (lines[e].time_at(n.0, n.1) - n.2).abs() <= tol);
    let all_on_merged = unmatched(a, b, tol)
        .iter()
        .chain(&unmatched(b, a, tol))
        .all(on_merged_line);
    let merge_arc_ends_first = extra.is_some_and(|e| {
        arcs_ending_at(sk, &e, tol).any(|arc| {
            let (l, r) = (arc.left_edge, arc.right_edge);
            merged(l)
                && merged(r)
                && lines[l].same_offset_line(&lines[r])
                && shared(&node_of(sk, arc.from))
                && node_of(sk, arc.from).2 <= first + tol
        })
    });
    if all_on_merged && merge_arc_ends_first {
        return Some(KnownDifference::CollinearMerge(first));
    }
    None
}

/// A fast edge catching up with a parallel slower one: x = 3t (edge 5, from (0,3) to
/// (0,0)) meets x = 1 + t (edge 3, from (1,6) to (1,3)) at t = 1/2, when edge 4 between
/// them collapses at (1.5, 2.5). We keep both fronts, with a step (a wall at y = 2.5)
/// between them: below it the fast front goes on to meet the bottom and right edges at
/// (7.5, 2.5) at t = 5/2, above it the slow front meets the top at t = 7/2. CGAL ends one
/// of the two faces at t = 1/2, so that its far end is a node then too, and which one
/// depends on the orientation: the fast one here (node (1.5, 0.5), after which the
/// slow front alone goes on, though the fast edge's offset line is ahead of it), the slow
/// one in the mirror image (node (-1.5, 5.5)). Ours is the mirror image of itself.
#[test]
fn parallel_catch_up_is_a_known_difference() {
    let tol = 1e-9;
    let fast = "known_diff_catch_up_cgal_stops_fast";
    let slow = "known_diff_catch_up_cgal_stops_slow";
    let (cf, cs) = (case(fast), case(slow));
    // The second case is the first mirrored: same edges (x -> -x), same weights.
    let edges = |c: &WeightedCase, mirror: f64| -> Vec<(i64, i64, i64, i64, i64)> {
        let n = c.outer.len();
        let mut v: Vec<_> = (0..n)
            .map(|i| {
                let (p, q) = (c.outer[i], c.outer[(i + 1) % n]);
                let (p, q) = if mirror < 0.0 { (q, p) } else { (p, q) };
                let r = |x: f64| x.round() as i64;
                (
                    r(mirror * p.x),
                    r(p.y),
                    r(mirror * q.x),
                    r(q.y),
                    r(c.weights[i]),
                )
            })
            .collect();
        v.sort();
        v
    };
    assert_eq!(edges(&cf, 1.0), edges(&cs, -1.0));
    let mirrored = |v: &[Node]| sorted(v.iter().map(|n| (-n.0, n.1, n.2)).collect());
    let (of, os) = (
        sorted(clusters(&ours(fast, &cf), tol)),
        sorted(clusters(&ours(slow, &cs), tol)),
    );
    let want = [
        (1.5, 2.5, 0.5),
        (4.5, 2.5, 3.5),
        (6.5, 2.5, 3.5),
        (7.5, 2.5, 2.5),
    ];
    assert_eq!(of.len(), want.len(), "{of:?}");
    for (g, w) in of.iter().zip(&want) {
        assert!(close(g, w, tol), "ours {of:?}, want {want:?}");
    }
    let ms = mirrored(&os);
    assert!(
        ms.iter().zip(&of).all(|(a, b)| close(a, b, tol)),
        "{ms:?} {of:?}"
    );
    // CGAL: the common event, then the far end of the face it ends, at t = 1/2.
    let (gf, gs) = (
        cgal_nodes(fast).expect("CGAL built it"),
        cgal_nodes(slow).expect("CGAL built it"),
    );
    for (g, ends) in [(&gf, (1.5, 0.5, 0.5)), (&gs, (-1.5, 5.5, 0.5))] {
        let at_half: Vec<Node> = sorted(
            g.iter()
                .filter(|n| (n.2 - 0.5).abs() <= tol)
                .copied()
                .collect(),
        );
        assert_eq!(at_half.len(), 2, "{g:?}");
        assert!(at_half.iter().any(|n| close(n, &ends, tol)), "{g:?}");
        assert!(at_half
            .iter()
            .any(|n| (n.0.abs() - 1.5).abs() <= tol && (n.1 - 2.5).abs() <= tol));
    }
    // CGAL is not symmetric: its mirrored output differs from the other.
    let mg = mirrored(&gs);
    assert!(!sorted(gf.clone())
        .iter()
        .zip(&mg)
        .all(|(a, b)| close(a, b, tol)));
}

/// A committed known-difference case: the case, our skeleton, the matching tolerance,
/// CGAL's distinct nodes and ours.
fn known_case(stem: &str) -> (WeightedCase, StraightSkeleton, f64, Vec<Node>, Vec<Node>) {
    let c = case(stem);
    let sk = build(stem, &c);
    let tol = 1e-7 * extent(&c);
    let a = clusters(&cgal_nodes(stem).expect("CGAL built it"), tol);
    let b = clusters(&event_nodes(&sk), tol);
    (c, sk, tol, a, b)
}

/// The catch-up of `parallel_catch_up_is_a_known_difference` where another front arrives
/// at the same instant: at t = 1 edge 8 (y = -5 + 3t) catches edge 10 (y = -4 + 2t) as the
/// hole's edge 14 (y = -1 - t) reaches both. Both skeletons have every node of t = 1, so
/// the first difference comes later: the far end of our wall, which starts at the node
/// where edge 9 between 8 and 10 vanishes.
#[test]
fn catch_up_behind_a_collision_is_a_known_difference() {
    let stem = "known_diff_catch_up_after_collision";
    let (c, sk, tol, a, b) = known_case(stem);
    assert!(catch_up_times(&c).iter().any(|&t| (t - 1.0).abs() <= 1e-12));
    let at_one = |v: &[Node]| v.iter().filter(|n| (n.2 - 1.0).abs() <= tol).count();
    assert_eq!((at_one(&a), at_one(&b)), (3, 3), "CGAL {a:?}\nours {b:?}");
    let Some(KnownDifference::CatchUp(first)) = known_difference(&c, &sk, &a, &b, tol) else {
        panic!("not the catch-up: CGAL {a:?}\nours {b:?}");
    };
    assert!(
        first > 1.1,
        "the first difference is after the catch-up: {first}"
    );
    // It is the end of our wall x = x(t = 1) of the vertex where edge 9 vanished.
    let e = first_unmatched(&b, &a, tol).unwrap();
    assert!((e.2 - first).abs() <= tol);
    let wall = arcs_ending_at(&sk, &e, tol)
        .find(|arc| arc.left_edge >= c.weights.len() || arc.right_edge >= c.weights.len())
        .expect("a wall arc ends at the first node that differs");
    let start = node_of(&sk, wall.from);
    assert!(
        (start.2 - 1.0).abs() <= tol && (start.0 - e.0).abs() <= tol,
        "{start:?} {e:?}"
    );
    let lines = offset_lines(&c);
    for k in [8, 9, 10, 14] {
        assert!(
            (lines[k].time_at(start.0, start.1) - 1.0).abs() <= tol,
            "edge {k}"
        );
    }
}

/// The catch-up where the slow edge vanishes as it is caught: at t = 1.789 edge 9
/// (speed 3) reaches the line of the parallel edge 0 (speed 1) just as edges 10 and 0
/// vanish at (2, 0), so ours needs no wall and edge 9 goes on. CGAL ends face 9 there
/// instead, keeping the slow edge 0, so the far end of face 9, on the common line, is a
/// node of CGAL's at that time.
#[test]
fn catch_up_as_the_slow_edge_vanishes_is_a_known_difference() {
    let stem = "known_diff_catch_up_slow_vanishes";
    let (c, sk, tol, a, b) = known_case(stem);
    assert!(!has_wall_arc(&sk, c.weights.len()));
    let (i, j, t) = catch_ups(&c)
        .into_iter()
        .find(|&(i, j, _)| (i, j) == (0, 9))
        .expect("edges 0 and 9 are parallel");
    let lines = offset_lines(&c);
    let on = |n: &Node, k: usize| (lines[k].time_at(n.0, n.1) - n.2).abs() <= tol;
    let m = first_unmatched(&a, &b, tol).expect("CGAL has a node ours lacks");
    assert!(
        (m.2 - t).abs() <= tol && on(&m, i) && on(&m, j) && on(&m, 8),
        "{m:?}"
    );
    let shared = (2.0, 0.0, t);
    assert!(
        b.iter()
            .chain(&a)
            .filter(|n| close(n, &shared, tol))
            .count()
            == 2
    );
    assert!(matches!(
        known_difference(&c, &sk, &a, &b, tol),
        Some(KnownDifference::CatchUp(f)) if (f - t).abs() <= tol
    ));
}

/// The signatures are narrow: on every committed case where CGAL and ours agree,
/// moving any one of our nodes (by 1e-4 of the extent, far above the matching
/// tolerance) or dropping it is a difference that no signature accepts.
#[test]
fn known_differences_reject_a_moved_or_missing_node() {
    let mut tried = 0;
    for name in std::fs::read_dir(root().join("cases")).unwrap() {
        let name = name.unwrap().file_name().to_string_lossy().into_owned();
        let stem = name.trim_end_matches(".wpoly");
        if stem.starts_with("known_diff_") {
            continue;
        }
        let c = case(stem);
        let Some(cgal) = cgal_nodes(stem) else {
            continue;
        };
        let sk = build(stem, &c);
        let tol = 1e-7 * extent(&c);
        let (a, b) = (clusters(&cgal, tol), clusters(&event_nodes(&sk), tol));
        assert!(
            unmatched(&a, &b, tol).is_empty() && unmatched(&b, &a, tol).is_empty(),
            "{stem}"
        );
        for k in 0..b.len() {
            let mut moved = b.clone();
            moved[k].1 += 1e-4 * extent(&c);
            let mut dropped = b.clone();
            dropped.remove(k);
            for (how, v) in [("moved", moved), ("dropped", dropped)] {
                assert_eq!(
                    known_difference(&c, &sk, &a, &v, tol),
                    None,
                    "{stem}: node {k} {how}"
                );
                tried += 1;
            }
        }
    }
    assert!(tried >= 100, "{tried}");
}

/// Collinear edges of one weight that become neighbours: edges 1 and 4 lie on one line
/// and move at speed 3; the notch of edges 2 and 3 between them vanishes at t = 0.942,
/// at a node both have. The two edges are one offset line from then on, so the
/// wavefront is the same either way, and only the border of their faces can differ.
/// Ours draws it along the line's normal, as an unweighted skeleton does for collinear
/// edges, up to where it meets edge 0 (node E); CGAL goes on as if the vanished edge 2
/// were still there, along the bisector of edges 1 and 2, and meets edge 0 earlier
/// (node C, where edges 0, 1 and 2 are at one time). C and E are both on the path of the
/// wavefront vertex between edge 0 and the merged line; every other node agrees.
#[test]
fn collinear_merge_is_a_known_difference() {
    let stem = "known_diff_collinear_merge";
    let c = case(stem);
    let sk = build(stem, &c);
    let lines = offset_lines(&c);
    assert!(lines[1].same_offset_line(&lines[4]));
    let tol = 1e-7 * extent(&c);
    let (a, b) = (
        clusters(&cgal_nodes(stem).expect("CGAL built it"), tol),
        clusters(&event_nodes(&sk), tol),
    );
    let on = |n: &Node, edges: &[usize]| {
        edges
            .iter()
            .all(|&k| (lines[k].time_at(n.0, n.1) - n.2).abs() <= tol)
    };
    let (missing, extra) = (unmatched(&a, &b, tol), unmatched(&b, &a, tol));
    assert_eq!(
        (missing.len(), extra.len()),
        (1, 1),
        "CGAL {a:?}\nours {b:?}"
    );
    let (cn, e) = (missing[0], extra[0]);
    assert!(on(&cn, &[0, 1, 2]) && on(&e, &[0, 1]) && !on(&e, &[2]));
    assert!(cn.2 < e.2, "{cn:?} {e:?}");
    // Ours: E ends the arc between faces 1 and 4, which starts at the shared node where
    // edges 1 to 4 meet and runs along the line's normal.
    let arc = arcs_ending_at(&sk, &e, tol)
        .find(|arc| {
            [arc.left_edge, arc.right_edge] == [4, 1] || [arc.left_edge, arc.right_edge] == [1, 4]
        })
        .expect("an arc between faces 1 and 4 ends at E");
    let m = node_of(&sk, arc.from);
    assert!(
        on(&m, &[1, 2, 3, 4]) && a.iter().any(|n| close(n, &m, tol)),
        "{m:?}"
    );
    let (dx, dy) = (e.0 - m.0, e.1 - m.1);
    let nrm = lines[1].n;
    assert!(
        (dx * nrm.1 - dy * nrm.0).abs() <= tol * dx.hypot(dy),
        "not along the normal"
    );
    assert_eq!(
        known_difference(&c, &sk, &a, &b, tol),
        Some(KnownDifference::CollinearMerge(cn.2))
    );
}

/// A batch of cases and CGAL outputs (`NAME.wpoly` and `NAME.cgal`, the harness's
/// output or `cgal built no skeleton`), e.g. the `cases` folder that
/// `reference/live_check_ss2w.sh` keeps when something fails:
/// `SS2W_BATCH=DIR cargo test --release --test skeleton_weighted_cgal batch -- --ignored --nocapture`.
/// Counts agreements and disagreements, split by whether our wavefront had a step (an
/// arc on a wall), and lists the disagreements. Fails unless ours builds and validates
/// on every case, with every event node checked exactly and no float decision, and every
/// disagreement is a known one ([`known_difference`]). `reference/live_check_ss2w.sh`
/// runs it on every live batch: its verdict is this test's.
#[test]
#[ignore]
fn batch_against_cgal_outputs() {
    let Some(dir) = std::env::var_os("SS2W_BATCH") else {
        panic!("set SS2W_BATCH to a folder of NAME.wpoly and NAME.cgal files");
    };
    let dir = PathBuf::from(dir);
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".wpoly"))
        .collect();
    names.sort();
    // [agree, disagree] x [no wall arc, wall arc]
    let mut tally = [[0usize; 2]; 2];
    let (mut cgal_failed, mut ours_failed) = (0, 0);
    let (mut catch_ups, mut merges) = (0, 0);
    let (mut not_exact, mut float) = (0, 0);
    for name in &names {
        let stem = name.trim_end_matches(".wpoly");
        let c = parse_wpoly(&std::fs::read_to_string(dir.join(name)).unwrap());
        let text = std::fs::read_to_string(dir.join(format!("{stem}.cgal"))).unwrap();
        let sk = match StraightSkeleton::with_weights(&c.outer, &c.holes, &c.weights) {
            Ok(sk) if sk.validate().is_ok() => sk,
            other => {
                eprintln!("OURS FAILED {stem}: {:?}", other.map(|_| "invalid"));
                ours_failed += 1;
                continue;
            }
        };
        let exact_ok = sk.validate_exact().ok() == Some(sk.interior_nodes().count());
        not_exact += usize::from(!exact_ok);
        float += usize::from(!sk.float_fallbacks().none());
        if !exact_ok {
            eprintln!("NOT EXACT {stem}: {:?}", sk.validate_exact());
        }
        if text.starts_with("cgal built no skeleton") {
            cgal_failed += 1;
            if !has_step(&c) {
                eprintln!(
                    "CGAL NONE {stem} (no step; holes {}, wall arc: {}, a face around a hole: {})",
                    c.holes.len(),
                    has_wall_arc(&sk, c.weights.len()),
                    has_face_around_hole(&sk)
                );
            }
            continue;
        }
        let tol = 1e-7 * extent(&c);
        let ours: Vec<Node> = sk
            .interior_nodes()
            .map(|n| (n.position_approx.x, n.position_approx.y, n.time))
            .collect();
        let (a, b) = (clusters(&parse_nodes(&text), tol), clusters(&ours, tol));
        let (missing, extra) = (unmatched(&a, &b, tol), unmatched(&b, &a, tol));
        let wall = has_wall_arc(&sk, c.weights.len());
        let differ = !(missing.is_empty() && extra.is_empty());
        tally[usize::from(differ)][usize::from(wall)] += 1;
        if differ {
            let signature = known_difference(&c, &sk, &a, &b, tol);
            catch_ups += usize::from(matches!(signature, Some(KnownDifference::CatchUp(_))));
            merges += usize::from(matches!(
                signature,
                Some(KnownDifference::CollinearMerge(_))
            ));
            eprintln!(
                "DIFFER {stem} (wall arc: {wall}, known difference: {signature:?}, holes {}): CGAL's \
                 not in ours {missing:?}; ours not in CGAL's {extra:?}",
                c.holes.len()
            );
        }
    }
    eprintln!(
        "{} cases: agree {} ({} with a wall arc), differ {} ({} with a wall arc; known: {catch_ups} \
         catch-ups, {merges} collinear merges); CGAL built none for {cgal_failed}; ours failed on \
         {ours_failed}, not checked exactly on {not_exact}, with float decisions on {float}",
        names.len(),
        tally[0][0] + tally[0][1],
        tally[0][1],
        tally[1][0] + tally[1][1],
        tally[1][1]
    );
    assert!(!names.is_empty(), "no NAME.wpoly in {dir:?}");
    assert_eq!(ours_failed, 0, "cases ours did not build or validate");
    assert_eq!(not_exact, 0, "cases with event nodes not checked exactly");
    assert_eq!(float, 0, "cases with float decisions");
    assert_eq!(
        tally[1][0] + tally[1][1],
        catch_ups + merges,
        "differences that are not a known one"
    );
}
