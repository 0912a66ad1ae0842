#!/usr/bin/env python3
"""Weighted straight-skeleton cases (.wpoly) for the CGAL 6 harness reference/cgal/ss2w.cpp.

Format: one "x y w" line per vertex, outer ring counterclockwise, then "hole" and each
hole's vertices clockwise; w is the speed of the edge that starts at the vertex (ours:
its offset line at time t is at distance w * t). '#' starts a comment.

  gen_ss2w_cases.py --hand --out DIR
      the hand-made cases (deterministic).
  gen_ss2w_cases.py --random SEED --out DIR [--count K] [--holes FRACTION] [--prefix P]
                    [--weight-choices W1,W2,...]
      K (default 20) random integer star polygons with weights in {1, 2, 3} (or the
      given choices); about
      FRACTION of them (default 0.25) get an integer hole (square or triangle around the
      origin) with weights on its edges too. Named P_SEED_INDEX.wpoly (P = random).

Standard library only.
"""
import argparse
import math
import os
import random


def area2(ring):
    return sum(ring[i][0] * ring[(i + 1) % len(ring)][1] - ring[(i + 1) % len(ring)][0] * ring[i][1]
               for i in range(len(ring)))


def orient(a, b, c):
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def segments_cross(p, q, r, s):
    """Whether closed segments pq and rs share a point (integer coordinates: exact)."""
    d1, d2, d3, d4 = orient(r, s, p), orient(r, s, q), orient(p, q, r), orient(p, q, s)
    if ((d1 > 0) != (d2 > 0)) and d1 != 0 and d2 != 0 and ((d3 > 0) != (d4 > 0)) and d3 != 0 and d4 != 0:
        return True

    def on(a, b, c):  # c on segment ab, given collinear
        return min(a[0], b[0]) <= c[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= c[1] <= max(a[1], b[1])

    return ((d1 == 0 and on(r, s, p)) or (d2 == 0 and on(r, s, q)) or
            (d3 == 0 and on(p, q, r)) or (d4 == 0 and on(p, q, s)))


def simple(rings):
    """No two non-adjacent edges of any rings touch, adjacent ones only at their vertex."""
    edges = []
    for k, ring in enumerate(rings):
        n = len(ring)
        for i in range(n):
            edges.append((k, i, n, ring[i], ring[(i + 1) % n]))
    for a in range(len(edges)):
        ka, ia, na, p, q = edges[a]
        for b in range(a + 1, len(edges)):
            kb, ib, nb, r, s = edges[b]
            if ka == kb and (ib == (ia + 1) % na or ia == (ib + 1) % na):
                # Adjacent: they share one vertex; they must not overlap (a spike).
                shared = q if ib == (ia + 1) % na else p
                other_a = p if shared == q else q
                other_b = s if shared == r else r
                if orient(shared, other_a, other_b) == 0 and \
                        (other_a[0] - shared[0]) * (other_b[0] - shared[0]) + \
                        (other_a[1] - shared[1]) * (other_b[1] - shared[1]) > 0:
                    return False
                continue
            if segments_cross(p, q, r, s):
                return False
    return True


def write(path, name, rings, weights, note=""):
    with open(path, "w") as f:
        f.write(f"# {name}: x y w (w = speed of the edge from this vertex to the next)\n")
        if note:
            f.write(f"# {note}\n")
        for k, (ring, w) in enumerate(zip(rings, weights)):
            if k > 0:
                f.write("hole\n")
            for (x, y), s in zip(ring, w):
                f.write(f"{fmt(x)} {fmt(y)} {fmt(s)}\n")


def fmt(v):
    return str(int(v)) if float(v).is_integer() else repr(float(v))


def check(rings):
    assert area2(rings[0]) > 0, "outer ring must be counterclockwise"
    assert all(area2(h) < 0 for h in rings[1:]), "holes must be clockwise"
    assert simple(rings), "rings must be simple and disjoint"


def hand(out):
    cases = {}

    def case(name, rings, weights, note=""):
        check(rings)
        assert [len(r) for r in rings] == [len(w) for w in weights]
        cases[name] = (rings, weights, note)

    rect = lambda x0, y0, x1, y1: [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    cw = lambda r: [r[0]] + r[1:][::-1]
    # The conventions, by hand (tests/skeleton_weighted_cgal.rs asserts the answers).
    case("hand_square_fast_bottom", [rect(0, 0, 2, 2)], [[2, 1, 1, 1]],
         "bottom edge speed 2: nodes (2/3, 4/3) and (4/3, 4/3) at t = 2/3")
    case("hand_rectangle_fast_right", [rect(0, 0, 4, 2)], [[1, 2, 1, 1]],
         "right edge speed 2: nodes (1, 1) and (2, 1) at t = 1")
    case("weighted_triangle", [[(0, 0), (6, 0), (1, 5)]], [[1, 3, 2]])
    case("weighted_rectangle_all", [rect(0, 0, 7, 3)], [[1, 2, 3, 2]])
    case("weighted_L_fast_edge", [[(0, 0), (6, 0), (6, 2), (2, 2), (2, 6), (0, 6)]],
         [[1, 1, 3, 1, 1, 1]])
    case("weighted_U_fast_edge",
         [[(0, 0), (9, 0), (9, 7), (6, 7), (6, 3), (3, 3), (3, 7), (0, 7)]],
         [[2, 1, 1, 1, 3, 1, 1, 1]])
    # Collinear input edges of different weights: the wavefront gets a step.
    case("weighted_step_collinear", [[(0, 0), (3, 0), (8, 0), (8, 4), (0, 4)]],
         [[1, 2, 1, 1, 1]])
    case("weighted_step_collinear_two", [[(0, 0), (2, 0), (5, 0), (9, 0), (9, 5), (4, 5), (0, 5)]],
         [[1, 3, 1, 2, 1, 1, 1]])
    case("holes_weighted_hole_edges", [rect(0, 0, 12, 10), cw(rect(4, 3, 7, 6))],
         [[1, 1, 1, 1], [2, 1, 3, 1]])
    case("holes_weighted_both", [[(0, 0), (14, 0), (14, 9), (7, 12), (0, 9)], cw(rect(3, 3, 6, 5))],
         [[1, 2, 1, 3, 1], [1, 1, 2, 1]])
    n = 12
    reg = [(round(100 * math.cos(2 * math.pi * i / n), 6), round(100 * math.sin(2 * math.pi * i / n), 6))
           for i in range(n)]
    case("weighted_regular_12_alternating", [reg], [[1 if i % 2 == 0 else 2 for i in range(n)]])
    # Weights that are not whole numbers: the harness hands CGAL 1 / w (rounded).
    case("weighted_fractional_pentagon", [[(0, 0), (6, 0), (8, 4), (3, 7), (-1, 4)]],
         [[0.5, 1.5, 2.5, 1, 0.75]])
    case("weighted_chevron", [[(0, 0), (4, 2), (8, 0), (8, 5), (4, 7), (0, 5)]], [[3, 1, 2, 1, 1, 2]])
    # Known difference: a fast edge (speed 3) catches up with a parallel slower one
    # (x = 3t meets x = 1 + t at t = 1/2, when the edge between them collapses at
    # (1.5, 2.5)). We keep both fronts with a step (a wall) between them; CGAL ends one
    # of the two faces at t = 1/2: the fast one here, the slow one in the mirror image.
    catch_up = [(0, 0), (10, 0), (10, 6), (1, 6), (1, 3), (0, 3)]
    case("known_diff_catch_up_cgal_stops_fast", [catch_up], [[1, 1, 1, 1, 1, 3]],
         "x = 3t catches x = 1 + t at t = 1/2; CGAL ends the fast face there")
    case("known_diff_catch_up_cgal_stops_slow",
         [[(0, 0), (0, 3), (-1, 3), (-1, 6), (-10, 6), (-10, 0)]], [[3, 1, 1, 1, 1, 1]],
         "the mirror image (x -> -x); CGAL ends the slow face at t = 1/2")
    # The same catch-up, hidden by a collision: at t = 1 edge 8 (y = -5 + 3t) catches
    # edge 10 (y = -4 + 2t) just as the hole's bottom edge 14 (y = -1 - t) reaches both,
    # so the far ends of CGAL's ended face are nodes of ours too; the first node that
    # differs is the end of our wall, later (random case 294 of seed 1797939350).
    case("known_diff_catch_up_after_collision",
         [[(6, 0), (4, 2), (5, 8), (0, 8), (-3, 5), (-7, 4), (-7, 0), (-4, -2), (-3, -5),
           (0, -5), (3, -4), (7, -4)], [(-1, -1), (0, 1), (1, -1)]],
         [[1, 3, 2, 1, 3, 3, 3, 3, 3, 2, 2, 3], [3, 1, 1]],
         "catch-up at t = 1 where the hole's edge 14 meets edges 8 and 10 (seed 1797939350, case 294)")
    # The catch-up where the slow edge vanishes as it is caught: at t = 1.789 edge 9
    # (speed 3) reaches the line of edge 0 (speed 1, parallel) just as edges 10 and 0
    # vanish at (2, 0); ours needs no wall, CGAL ends face 9 there (random case 151 of
    # seed 5005).
    case("known_diff_catch_up_slow_vanishes",
         [[(4, 0), (6, 4), (4, 8), (-1, 7), (-3, 4), (-7, 2), (-5, -1), (-3, -3), (-1, -6),
           (4, -8), (6, -4)]],
         [[1, 3, 2, 2, 2, 1, 3, 1, 2, 3, 1]],
         "edge 9 catches edge 0 at t = 1.789 as edges 10 and 0 vanish (seed 5005, case 151)")
    # Collinear edges of one weight that become neighbours: edges 1 and 4 lie on one line
    # at speed 3, and the notch of edges 2 and 3 between them vanishes at t = 0.942. One
    # offset line, so one wavefront either way; only the border of faces 1 and 4 differs
    # (random case 878 of seed 1797939350).
    case("known_diff_collinear_merge",
         [[(9, 0), (8, 4), (5, 5), (2, 5), (-1, 7), (-4, 8), (-6, 5), (-7, 1), (-5, -1),
           (-6, -5), (-4, -6), (-1, -9), (2, -7), (5, -6), (8, -4)]],
         [[3, 3, 3, 1, 3, 2, 2, 1, 3, 1, 3, 2, 1, 3, 1]],
         "edges 1 and 4 on one line at one speed meet at t = 0.942 (seed 1797939350, case 878)")
    for name, (rings, weights, note) in cases.items():
        write(os.path.join(out, name + ".wpoly"), name, rings, weights, note)
    return len(cases)


def random_star(rng):
    n = rng.randrange(5, 16)
    ring = []
    for i in range(n):
        a = i * 2 * math.pi / n
        r = rng.randrange(4, 10)
        q = (round(r * math.cos(a)), round(r * math.sin(a)))
        if not ring or ring[-1] != q:
            ring.append(q)
    while len(ring) > 1 and ring[0] == ring[-1]:
        ring.pop()
    return ring


def dist_to_segment(p, a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    t = max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / float(dx * dx + dy * dy)))
    return math.hypot(a[0] + t * dx - p[0], a[1] + t * dy - p[1])


def random_cases(out, seed, count, holes, prefix, choices=(1, 2, 3)):
    rng = random.Random(seed)
    made = 0
    while made < count:
        ring = random_star(rng)
        if len(ring) < 3 or area2(ring) <= 0:
            continue
        rings = [ring]
        if rng.random() < holes:
            clearance = min(dist_to_segment((0, 0), ring[i], ring[(i + 1) % len(ring)])
                            for i in range(len(ring)))
            if clearance > 2.5:
                if rng.random() < 0.5:
                    hole = [(-1, -1), (-1, 1), (1, 1), (1, -1)]
                else:
                    hole = [(-1, -1), (0, 1), (1, -1)]
                rings.append(hole)
        if not simple(rings):
            continue
        check(rings)
        weights = [[rng.randrange(1, 4) if choices == (1, 2, 3) else rng.choice(choices) for _ in r]
                   for r in rings]
        name = f"{prefix}_{seed}_{made:04d}"
        write(os.path.join(out, name + ".wpoly"), name, rings, weights,
              f"gen_ss2w_cases.py --random {seed}, case {made}")
        made += 1
    return made


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--hand", action="store_true")
    ap.add_argument("--random", type=int, metavar="SEED")
    ap.add_argument("--count", type=int, default=20)
    ap.add_argument("--holes", type=float, default=0.25)
    ap.add_argument("--prefix", default="random")
    ap.add_argument("--weight-choices", default="1,2,3",
                    help="comma-separated weights to draw from (default 1,2,3)")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    if a.hand == (a.random is not None):
        ap.error("give exactly one of --hand and --random SEED")
    os.makedirs(a.out, exist_ok=True)
    if a.hand:
        print(f"gen_ss2w_cases: {hand(a.out)} hand-made cases -> {a.out}")
    else:
        choices = tuple(float(w) if "." in w else int(w) for w in a.weight_choices.split(","))
        if not all(w > 0 for w in choices):
            ap.error("--weight-choices must be positive")
        made = random_cases(a.out, a.random, a.count, a.holes, a.prefix, choices)
        print(f"gen_ss2w_cases: {made} random cases (seed {a.random}) -> {a.out}")


if __name__ == "__main__":
    main()
