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
                catch_up_signature(&c, &sk, &a, &b, tol).is_some(),
                "{stem}: not the catch-up difference: CGAL {a:?}\nours {b:?}"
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
    assert!(compared >= 20 && with_holes >= 2 && random >= 10 && known_diff >= 2);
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

/// Times t > 0 at which the offset lines of two parallel input edges of one direction and
/// different weights coincide: a faster front catching up with a slower one. Edge `i`
/// of a ring runs from its vertex `i` to `i + 1` and moves at `weights[start + i]`.
fn catch_up_times(c: &WeightedCase) -> Vec<f64> {
    // (direction, interior normal, offset of the line along it, weight) per edge.
    let mut lines = Vec::new();
    let mut start = 0;
    for ring in std::iter::once(&c.outer).chain(&c.holes) {
        let n = ring.len();
        for i in 0..n {
            let (p, q) = (ring[i], ring[(i + 1) % n]);
            let (dx, dy) = (q.x - p.x, q.y - p.y);
            let len = dx.hypot(dy);
            let (nx, ny) = (-dy / len, dx / len);
            lines.push((dx, dy, nx * p.x + ny * p.y, c.weights[start + i]));
        }
        start += n;
    }
    let mut out = Vec::new();
    for (i, a) in lines.iter().enumerate() {
        for b in &lines[i + 1..] {
            if a.0 * b.1 - a.1 * b.0 == 0.0 && a.0 * b.0 + a.1 * b.1 > 0.0 && a.3 != b.3 {
                let t = (b.2 - a.2) / (a.3 - b.3);
                if t > 0.0 {
                    out.push(t);
                }
            }
        }
    }
    out
}

/// The signature of the known difference (parallel edges of one direction and
/// different weights that become neighbours, see `parallel_catch_up_is_a_known_difference`),
/// the one definition that both this file and `reference/live_check_ss2w.sh` (through
/// `batch_against_cgal_outputs`) use: the first node that differs (CGAL's `a` against
/// ours `b`, distinct nodes) comes at a time when the offset lines of two parallel
/// input edges of one direction and different weights coincide ([`catch_up_times`]),
/// at that time both have a node, and that node of ours starts an arc on a wall (our
/// step between the two fronts). Returns that time.
fn catch_up_signature(
    c: &WeightedCase,
    sk: &StraightSkeleton,
    a: &[Node],
    b: &[Node],
    tol: f64,
) -> Option<f64> {
    let edges = c.weights.len();
    let first = unmatched(a, b, tol)
        .into_iter()
        .chain(unmatched(b, a, tol))
        .map(|n| n.2)
        .fold(f64::INFINITY, f64::min);
    if !catch_up_times(c).iter().any(|&t| (t - first).abs() <= tol) {
        return None;
    }
    let starts_wall = |k: usize| {
        sk.arcs
            .iter()
            .any(|arc| arc.from == k && (arc.left_edge >= edges || arc.right_edge >= edges))
    };
    let shared = |n: &Node| a.iter().any(|m| close(m, n, tol));
    (0..sk.nodes.len())
        .find(|&k| {
            let p = &sk.nodes[k];
            let n = (p.position_approx.x, p.position_approx.y, p.time);
            p.input_vertex.is_none() && (n.2 - first).abs() <= tol && shared(&n) && starts_wall(k)
        })
        .map(|_| first)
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

/// A batch of cases and CGAL outputs (`NAME.wpoly` and `NAME.cgal`, the harness's
/// output or `cgal built no skeleton`), e.g. the `cases` folder that
/// `reference/live_check_ss2w.sh` keeps when something fails:
/// `SS2W_BATCH=DIR cargo test --release --test skeleton_weighted_cgal batch -- --ignored --nocapture`.
/// Counts agreements and disagreements, split by whether our wavefront had a step (an
/// arc on a wall), and lists the disagreements. Fails unless ours builds and validates
/// on every case, with every event node checked exactly and no float decision, and every
/// disagreement is the known one ([`catch_up_signature`]). `reference/live_check_ss2w.sh`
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
    let (mut cgal_failed, mut ours_failed, mut signatures) = (0, 0, 0);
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
            let signature = catch_up_signature(&c, &sk, &a, &b, tol);
            signatures += usize::from(signature.is_some());
            eprintln!(
                "DIFFER {stem} (wall arc: {wall}, catch-up at {signature:?}, holes {}): CGAL's \
                 not in ours {missing:?}; ours not in CGAL's {extra:?}",
                c.holes.len()
            );
        }
    }
    eprintln!(
        "{} cases: agree {} ({} with a wall arc), differ {} ({} with a wall arc, {signatures} \
         with the catch-up signature); CGAL built none for {cgal_failed}; ours failed on \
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
        signatures,
        "differences without the catch-up signature"
    );
}
