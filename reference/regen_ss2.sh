#!/usr/bin/env bash
# Regenerates the straight-skeleton reference data:
#   1. builds reference/build/ss2 (if out of date),
#   2. rewrites the deterministic inputs reference/ss2/cases/*.poly,
#   3. runs the CGAL harness on every case -> reference/ss2/expected/<name>.nodes
#      (interior skeleton nodes "x y time", sorted).
# Usage: reference/regen_ss2.sh
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
"$here/build_ss2.sh"
ss2="$here/build/ss2"
cases="$here/ss2/cases"
expected="$here/ss2/expected"
rm -rf "$cases" "$expected"
mkdir -p "$cases" "$expected"

python3 - "$cases" <<'PY'
import math, random, sys
out = sys.argv[1]
rng = random.Random(20240605)

def write(name, outer, holes=()):
    with open(f"{out}/{name}.poly", "w") as f:
        f.write(f"# {name}: outer ring, then 'hole' + ring per hole\n")
        for x, y in outer:
            f.write(f"{x!r} {y!r}\n")
        for h in holes:
            f.write("hole\n")
            for x, y in h:
                f.write(f"{x!r} {y!r}\n")

def regular(n, r=1.0, phase=0.0, cx=0.0, cy=0.0):
    return [(cx + r * math.cos(phase + 2 * math.pi * i / n),
             cy + r * math.sin(phase + 2 * math.pi * i / n)) for i in range(n)]

def irregular_convex(n, cx, cy, a, b):
    while True:
        t = sorted(rng.uniform(0, 2 * math.pi) for _ in range(n))
        gaps = [(t[(i + 1) % n] - t[i]) % (2 * math.pi) for i in range(n)]
        if all(0.05 < g < 2.5 for g in gaps):
            return [(cx + a * math.cos(s), cy + b * math.sin(s)) for s in t]

def star_shaped(n, rmin, rmax):
    return [((r := rng.uniform(rmin, rmax)) * math.cos(a), r * math.sin(a))
            for a in ((i + rng.uniform(0, 0.8)) * 2 * math.pi / n for i in range(n))]

def rect(x0, y0, x1, y1):
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]

def cw(ring):
    return list(reversed(ring))

write("convex_triangle_345", [(0.0, 0.0), (3.0, 0.0), (0.0, 4.0)])
write("convex_triangle_skinny", [(0.0, 0.0), (10.0, 0.0), (5.0, 0.3)])
write("convex_square", rect(0.0, 0.0, 2.0, 2.0))
write("convex_rectangle_4x1", rect(0.0, 0.0, 4.0, 1.0))
for n in (5, 6, 8, 12):
    write(f"convex_regular_{n}", regular(n, 10.0, 0.1 * n, 3.0, -2.0))
write("convex_irregular_12", irregular_convex(12, 1500.0, 1200.0, 40.0, 25.0))
write("convex_irregular_9", irregular_convex(9, 0.0, 0.0, 30.0, 45.0))
write("convex_irregular_7", irregular_convex(7, -500.0, 20.0, 12.0, 9.0))
write("convex_collinear_vertices",
      [(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 0.0), (3.0, 1.5), (3.0, 2.0), (1.5, 2.0), (0.0, 2.0)])
write("convex_short_edge", [(0.0, 0.0), (4.0, 0.0), (4.0, 3.0), (3.999999, 3.000001), (0.0, 3.5)])
write("nonconvex_L", [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 1.0), (1.0, 2.0), (0.0, 2.0)])
write("nonconvex_L_uneven", [(0.0, 0.0), (5.0, 0.0), (5.0, 1.3), (1.1, 1.3), (1.1, 3.7), (0.0, 3.7)])
write("nonconvex_T", [(0.0, 2.0), (0.0, 3.0), (5.0, 3.0), (5.0, 2.0), (3.0, 2.0), (3.0, 0.0), (2.0, 0.0), (2.0, 2.0)][::-1])
write("nonconvex_U", [(0.0, 0.0), (5.0, 0.0), (5.0, 4.0), (3.7, 4.0), (3.7, 1.2), (1.4, 1.2), (1.4, 4.0), (0.0, 4.0)])
write("nonconvex_star_5", [((1.0 if i % 2 == 0 else 0.45) * math.cos(math.pi / 2 + i * math.pi / 5),
                            (1.0 if i % 2 == 0 else 0.45) * math.sin(math.pi / 2 + i * math.pi / 5)) for i in range(10)])
write("nonconvex_random_star_12", star_shaped(12, 0.4, 1.0))
write("nonconvex_random_star_20", star_shaped(20, 0.5, 1.0))
write("nonconvex_comb", [(0.0, 0.0), (7.0, 0.0), (7.0, 3.0), (6.0, 3.0), (6.0, 1.1), (5.0, 1.1), (5.0, 2.7),
                         (4.0, 2.7), (4.0, 1.3), (3.0, 1.3), (3.0, 3.2), (2.0, 3.2), (2.0, 1.2), (1.0, 1.2), (1.0, 2.9), (0.0, 2.9)])
write("nonconvex_chevron", [(0.0, 0.0), (2.0, 1.0), (4.0, 0.0), (4.0, 2.0), (2.0, 3.1), (0.0, 2.0)])
write("holes_square_centred", rect(0.0, 0.0, 10.0, 10.0), [cw(rect(4.0, 4.0, 6.0, 6.0))])
write("holes_square_offset", rect(0.0, 0.0, 10.0, 8.0), [cw(rect(2.5, 1.5, 4.0, 3.7))])
write("holes_two", rect(0.0, 0.0, 12.0, 6.0), [cw(rect(2.0, 2.0, 4.0, 4.5)), cw(rect(7.0, 1.5, 9.5, 3.5))])
# Integer grids: many simultaneous events (regressions named after what broke).
write("grid_plus", [(1.0, 0.0), (2.0, 0.0), (2.0, 1.0), (3.0, 1.0), (3.0, 2.0), (2.0, 2.0), (2.0, 3.0),
                    (1.0, 3.0), (1.0, 2.0), (0.0, 2.0), (0.0, 1.0), (1.0, 1.0)])
write("grid_stairs", [(0.0, 0.0), (4.0, 0.0), (4.0, 1.0), (3.0, 1.0), (3.0, 2.0), (2.0, 2.0), (2.0, 3.0),
                      (1.0, 3.0), (1.0, 4.0), (0.0, 4.0)])
# Known difference: two parallel edges (5 and 10) become collinear neighbours in a
# 4-line event; we move their vertex along the common normal, CGAL keeps edge 6.
write("known_diff_parallel_edges_meet",
      [(7.0, 0.0), (6.0, 3.0), (5.0, 6.0), (2.0, 6.0), (-1.0, 9.0), (-4.0, 7.0), (-3.0, 2.0), (-7.0, 1.0),
       (-8.0, -2.0), (-3.0, -2.0), (-2.0, -3.0), (-1.0, -8.0), (2.0, -6.0), (6.0, -7.0), (7.0, -3.0)])
write("grid_regress_four_concurrent_lines",
      [(8.0, 0.0), (8.0, 4.0), (3.0, 4.0), (3.0, 9.0), (0.0, 4.0), (-3.0, 6.0), (-3.0, 2.0), (-5.0, 1.0),
       (-9.0, -2.0), (-3.0, -2.0), (-3.0, -5.0), (0.0, -4.0), (1.0, -4.0), (4.0, -4.0), (6.0, -3.0)])
# Mirror-symmetric tips whose two edges collapse at once (four offset lines meet):
# the zero-length edge left by the first edge event must go too, not grow again.
write("grid_regress_tip_collapse_a",
      [(24.0, 0.0), (18.0, 9.0), (12.0, 12.0), (3.0, 12.0), (-3.0, 15.0), (-9.0, 18.0), (-9.0, 6.0),
       (-24.0, 6.0), (-12.0, -3.0), (-21.0, -15.0), (-9.0, -15.0), (-3.0, -18.0), (6.0, -18.0), (9.0, -12.0),
       (21.0, -9.0)])
write("grid_regress_tip_collapse_b",
      [(4.5, 0.0), (2.0, 1.0), (2.5, 3.5), (0.5, 3.0), (-1.0, 2.5), (-2.0, 2.0), (-2.5, 0.5), (-2.5, -0.5),
       (-2.0, -1.5), (-1.5, -3.5), (0.5, -3.0), (2.5, -3.5), (2.0, -1.0)])
write("grid_regress_tip_collapse_c",
      [(12.0, 0.0), (12.0, 6.0), (9.0, 12.0), (3.0, 12.0), (-3.0, 21.0), (-9.0, 18.0), (-21.0, 15.0),
       (-12.0, 3.0), (-24.0, -6.0), (-9.0, -6.0), (-9.0, -12.0), (-3.0, -18.0), (6.0, -24.0), (18.0, -21.0),
       (24.0, -12.0)])
# Parallel edges of one direction that become neighbours at an event with a borrowed
# time (stress trials 4292, 12016, 13056): an edge whose three lines meet at all times,
# next to a spike that zips up; the vertex's wall passes where two lines meet then.
def grid(pts):
    return [(float(x), float(y)) for x, y in pts]
write("grid_regress_parallel_borrowed_a",
      grid([(4, 0), (4, 2), (2.5, 3), (1, 3.5), (-1, 4.5), (-1, 1.5), (-3, 1.5), (-3, 0), (-2, -1), (-1, -1.5),
            (-1, -3.5), (0.5, -2.5), (2, -2.5), (2.5, -1.5)]))
write("grid_regress_parallel_borrowed_b",
      grid([(12, 0), (12, 6), (15, 18), (6, 24), (-6, 24), (-6, 9), (-18, 9), (-24, 0), (-15, -9), (-6, -9),
            (-6, -21), (3, -15), (18, -21), (18, -9)]))
write("grid_regress_parallel_borrowed_c",
      grid([(5, 0), (6, 3), (2, 3), (2, 9), (-1, 6), (-3, 4), (-5, 2), (-6, 0), (-5, -3), (-3, -4), (-1, -4),
            (2, -7), (2, -3), (6, -3)]))
# Three such vertices in one build (stress seed 1, trial 12758): with float vertices the
# build failed validate() (a node off its offset line) and 2 of its 12 distinct nodes
# differed from CGAL's.
write("grid_regress_parallel_borrowed_d",
      grid([(2.5, 0), (3.5, 1.5), (2.5, 3), (1.5, 4.5), (-0.5, 4), (-1, 1.5), (-2, 1.5), (-4.5, 1), (-4.5, -1),
            (-1.5, -1), (-2, -3.5), (-0.5, -2.5), (1.5, -4.5), (2, -2), (3.5, -1.5)]))
write("holes_grid_frame", rect(0.0, 0.0, 6.0, 6.0), [cw(rect(2.0, 2.0, 4.0, 4.0))])
write("holes_hexagon_triangle", regular(6, 10.0, 0.2), [cw([(-2.0, -1.5), (2.5, -1.0), (0.3, 2.2)])])
PY

count=0
for poly in "$cases"/*.poly; do
  name="$(basename "$poly" .poly)"
  "$ss2" "$poly" >"$expected/$name.nodes"
  count=$((count + 1))
done
echo "regen_ss2: $count cases -> $expected"
