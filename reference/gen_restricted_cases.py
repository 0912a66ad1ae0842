#!/usr/bin/env python3
"""Deterministic generator of the restricted-power-diagram reference cases.

    gen_restricted_cases.py [--out DIR]     fixed suite -> reference/restricted/cases/*.pts
                                            (+ reference/restricted/manifest.tsv)
    gen_restricted_cases.py --random SEED --out DIR
                                            a fresh batch for live_check_restricted.sh

Every case is a weighted-points file (`x y w` per line) for one of the 7 embedded
shapes (assets/shapes/*.json). The shape is the file-name prefix before `__`
(`bunny__uniform_w0_n300.pts`) and is repeated in a `# shape: bunny` header line.
The CGAL harness (reference/cgal/restricted.cpp, run by regen_restricted.sh) writes
each site's cell area in reference/restricted/expected/<case>.areas.

Case families (the part of the name after `__`):
    uniform_w0_*        uniform in the shape's bounding box enlarged by 10% of its
                        size on every side (so some sites are outside), zero weights
    uniform_weighted_*  the same, w ~ U[0, (h/2)^2], h = sqrt(box area / n) the spacing
    uniform_negative_*  w ~ -U[0, (h/2)^2]
    clustered_*         a few Gaussian clusters (Irwin-Hall approximation) + a few
                        uniform sites
    grid_*              integer grids of equal-weight sites: every 4 neighbours
                        cocircular; the offset puts bisectors exactly on the domain's
                        extreme vertices (x = 0, x = 3000, ...)
    vertices_*          sites exactly on every vertex of the shape (outer ring and holes)
    bisector_vertices_* pairs v +- d (d a small power of two, both exact) around every
                        domain vertex v: their bisector passes exactly through v
    centres_on_vertices_* quads v + (+-d, +-d) around every domain vertex v: a
                        power-diagram vertex exactly on every domain vertex
    bisectors_on_edges_* pairs mirrored across the axis-parallel domain edges: their
                        bisectors run exactly along those edges
    hole_dense_*, sparse_* many cells wholly inside the teapot's hole; a hole inside a cell
    grid_point_cells_*  grid + square centres with w = -r^2: single-point (zero-area) cells
    one_owner_*         one heavy site owns the whole domain
    line_*              exactly collinear sites (dimension 1)
    identical_*         all sites at one position (dimension 0, one survivor)
    duplicates_*        exact duplicates and same-position different-weight copies
    mostly_outside_*    sites outside the domain except a few
    all_outside_*       every site outside the domain
    heavy_hides_*       a few heavy sites hiding many light ones
    far_sites_*         a few sites 1e6 away besides sites around the domain

Only the Python standard library is used, and no platform-dependent float function
(no sin/cos/exp/log; only + - * / and sqrt, which IEEE 754 rounds correctly), so the
files are byte-identical on every machine: SplitMix64, Fraction, repr() for writing.
"""

import argparse
import json
import math
import os
import sys
from fractions import Fraction

HERE = os.path.dirname(os.path.abspath(__file__))
SHAPES_DIR = os.path.join(HERE, "..", "assets", "shapes")
SHAPES = ["bunny", "dragon", "horse", "woody", "teapot", "spot", "cow"]
MASK64 = (1 << 64) - 1


class Rng:
    """SplitMix64 (independent of Python's `random`)."""

    def __init__(self, seed):
        self.state = (seed * 0x9E3779B97F4A7C15 + 0x2545F4914F6CDD1D) & MASK64

    def u64(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK64
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
        return z ^ (z >> 31)

    def uniform(self, a=0.0, b=1.0):
        u = (self.u64() >> 11) * (1.0 / 9007199254740992.0)
        return a + (b - a) * u

    def randint(self, lo, hi):
        span = hi - lo + 1
        limit = (1 << 64) - ((1 << 64) % span)
        while True:
            v = self.u64()
            if v < limit:
                return lo + v % span

    def normal(self):
        """Approximately standard normal: Irwin-Hall sum of 12 uniforms minus 6."""
        return sum(self.uniform() for _ in range(12)) - 6.0


class Shape:
    def __init__(self, name):
        with open(os.path.join(SHAPES_DIR, name + ".json")) as f:
            d = json.load(f)
        self.name = name
        self.outer = [(float(x), float(y)) for x, y in d["outer"]]
        self.holes = [[(float(x), float(y)) for x, y in h] for h in d.get("holes", [])]
        xs = [p[0] for p in self.outer]
        ys = [p[1] for p in self.outer]
        self.lo = (min(xs), min(ys))
        self.hi = (max(xs), max(ys))

    def rings(self):
        return [self.outer] + self.holes

    def vertices(self):
        return [p for r in self.rings() for p in r]

    def contains(self, x, y):
        """Even-odd test (float; only used to place sites, never as a reference)."""
        inside = False
        for ring in self.rings():
            n = len(ring)
            for k in range(n):
                (ax, ay), (bx, by) = ring[k], ring[(k + 1) % n]
                if (ay > y) != (by > y):
                    t = (y - ay) / (by - ay)
                    if x < ax + t * (bx - ax):
                        inside = not inside
        return inside

    def enlarged_box(self, frac=0.1):
        w, h = self.hi[0] - self.lo[0], self.hi[1] - self.lo[1]
        return (self.lo[0] - frac * w, self.lo[1] - frac * h,
                self.hi[0] + frac * w, self.hi[1] + frac * h)

    def spacing(self, n, frac=0.1):
        x0, y0, x1, y1 = self.enlarged_box(frac)
        return math.sqrt((x1 - x0) * (y1 - y0) / n)


def uniform(rng, shape, n, wmax=0.0, sign=1.0):
    x0, y0, x1, y1 = shape.enlarged_box()
    return [(rng.uniform(x0, x1), rng.uniform(y0, y1), sign * wmax * rng.uniform())
            for _ in range(n)]


def quarter_spacing_sq(shape, n):
    h = shape.spacing(n)
    return (h / 2.0) ** 2


def clustered(rng, shape, n, k, wmax, sigma_frac):
    x0, y0, x1, y1 = shape.enlarged_box()
    size = max(x1 - x0, y1 - y0)
    centres = []
    while len(centres) < k:  # cluster centres inside the shape
        cx, cy = rng.uniform(x0, x1), rng.uniform(y0, y1)
        if shape.contains(cx, cy):
            centres.append((cx, cy, sigma_frac * size * rng.uniform(0.5, 1.5)))
    pts = []
    n_uniform = n // 10
    for m in range(n - n_uniform):
        cx, cy, s = centres[m % k]
        pts.append((cx + s * rng.normal(), cy + s * rng.normal(), wmax * rng.uniform()))
    pts += uniform(rng, shape, n_uniform, wmax)
    return pts


def grid(shape, step, offset, w):
    """Integer grid x = offset + i step covering the enlarged box, weight w."""
    x0, y0, x1, y1 = shape.enlarged_box(0.05)
    i0, i1 = math.floor((x0 - offset) / step), math.ceil((x1 - offset) / step)
    j0, j1 = math.floor((y0 - offset) / step), math.ceil((y1 - offset) / step)
    return [(float(offset + i * step), float(offset + j * step), w)
            for i in range(i0, i1 + 1) for j in range(j0, j1 + 1)]


def exact_shift(v, d):
    """v + d if it is exact in binary64, else None."""
    s = v + d
    return s if Fraction(s) == Fraction(v) + Fraction(d) else None


def bisector_pairs(shape, w):
    """For every domain vertex v, sites v - d and v + d with equal weights (d one of a
    few small powers of two, axis-aligned or diagonal, chosen so both are exact): their
    power bisector passes exactly through v."""
    pts = []
    dirs = [(0.25, 0.0), (0.0, 0.25), (0.125, 0.125), (0.125, -0.125)]
    for m, (vx, vy) in enumerate(shape.vertices()):
        for t in range(len(dirs)):
            dx, dy = dirs[(m + t) % len(dirs)]
            a = (exact_shift(vx, -dx), exact_shift(vy, -dy))
            b = (exact_shift(vx, dx), exact_shift(vy, dy))
            if None not in a and None not in b:
                pts.append((a[0], a[1], w))
                pts.append((b[0], b[1], w))
                break
    return pts


def outside_only(rng, shape, n, wmax):
    pts = []
    while len(pts) < n:
        (x, y, w), = uniform(rng, shape, 1, wmax)
        if not shape.contains(x, y):
            pts.append((x, y, w))
    return pts


def inside_only(rng, shape, n, wmax):
    pts = []
    while len(pts) < n:
        (x, y, w), = uniform(rng, shape, 1, wmax)
        if shape.contains(x, y):
            pts.append((x, y, w))
    return pts


def centre_quads(shape, w):
    """For every domain vertex v, sites v + (+-d, +-d) with equal weights (d a small
    power of two, all four exact): their common power-diagram vertex is exactly v."""
    pts = []
    for vx, vy in shape.vertices():
        for d in (0.125, 0.0625, 0.25):
            xs = [exact_shift(vx, -d), exact_shift(vx, d)]
            ys = [exact_shift(vy, -d), exact_shift(vy, d)]
            if None not in xs and None not in ys:
                pts += [(x, y, w) for x in xs for y in ys]
                break
    return pts


def edge_mirror_pairs(shape, step, d):
    """For every axis-parallel domain edge, pairs of equal-weight sites mirrored across
    the edge's line (exactly): their bisectors run exactly along the edge."""
    pts = []
    for ring in shape.rings():
        n = len(ring)
        for k in range(n):
            (ax, ay), (bx, by) = ring[k], ring[(k + 1) % n]
            if ay == by:
                lo, hi = min(ax, bx), max(ax, bx)
                m = math.floor((lo - 2 * step) / step)
                while m * step <= hi + 2 * step:
                    p, q = exact_shift(ay, -d), exact_shift(ay, d)
                    if p is not None and q is not None:
                        pts += [(float(m * step), p, 0.0), (float(m * step), q, 0.0)]
                    m += 1
            elif ax == bx:
                lo, hi = min(ay, by), max(ay, by)
                m = math.floor((lo - 2 * step) / step)
                while m * step <= hi + 2 * step:
                    p, q = exact_shift(ax, -d), exact_shift(ax, d)
                    if p is not None and q is not None:
                        pts += [(p, float(m * step), 0.0), (q, float(m * step), 0.0)]
                    m += 1
    return pts


def fixed_cases():
    shapes = {name: Shape(name) for name in SHAPES}
    cases = []  # (shape, name, description, points)

    def add(shape, family, desc, pts):
        cases.append((shape, f"{shape}__{family}_n{len(pts)}", desc, pts))

    box_desc = "uniform in the bounding box enlarged by 10% per side"
    # Uniform, zero weights: one per shape, sizes 20 .. 2000.
    for k, (name, n) in enumerate([("bunny", 300), ("dragon", 1000), ("horse", 50),
                                   ("woody", 2000), ("teapot", 500), ("spot", 20),
                                   ("cow", 150)]):
        add(name, "uniform_w0", f"{box_desc}, w = 0",
            uniform(Rng(100 + k), shapes[name], n))
    # Uniform, weights up to (h/2)^2.
    for k, (name, n) in enumerate([("bunny", 1000), ("dragon", 300), ("horse", 2000),
                                   ("woody", 100), ("teapot", 1500), ("spot", 400),
                                   ("cow", 20)]):
        s = shapes[name]
        add(name, "uniform_weighted", f"{box_desc}, w ~ U[0, (h/2)^2]",
            uniform(Rng(200 + k), s, n, quarter_spacing_sq(s, n)))
    s = shapes["spot"]
    add("spot", "uniform_negative", f"{box_desc}, w ~ -U[0, (h/2)^2]",
        uniform(Rng(300), s, 300, quarter_spacing_sq(s, 300), -1.0))
    # Clustered.
    add("bunny", "clustered_w0", "4 Gaussian clusters (sigma ~ 4% of the size) + 10% uniform, w = 0",
        clustered(Rng(400), shapes["bunny"], 800, 4, 0.0, 0.04))
    s = shapes["teapot"]
    add("teapot", "clustered_weighted", "5 Gaussian clusters + 10% uniform, w ~ U[0, (h/2)^2]",
        clustered(Rng(401), s, 600, 5, quarter_spacing_sq(s, 600), 0.06))
    s = shapes["cow"]
    add("cow", "clustered_tight_weighted", "3 tight clusters (sigma ~ 1%) + 10% uniform, w ~ U[0, (h/2)^2]",
        clustered(Rng(402), s, 300, 3, quarter_spacing_sq(s, 300), 0.01))
    # Degenerate: integer grids of equal weights.
    add("teapot", "grid_step100_w0", "integer grid x, y = -50 + 100 k, w = 0: cocircular; "
        "bisectors on x = 0 and x = 3000 (domain vertices)", grid(shapes["teapot"], 100, -50, 0.0))
    add("dragon", "grid_step60_w7", "integer grid x, y = -30 + 60 k, w = 7: cocircular, equal weights",
        grid(shapes["dragon"], 60, -30, 7.0))
    add("woody", "grid_step150_w0", "integer grid x, y = -75 + 150 k, w = 0",
        grid(shapes["woody"], 150, -75, 0.0))
    # Degenerate: sites on domain vertices.
    s = shapes["bunny"]
    add("bunny", "vertices_w0", "a site exactly on every domain vertex, w = 0",
        [(x, y, 0.0) for x, y in s.vertices()])
    s = shapes["teapot"]
    rng = Rng(500)
    pts = [(x, y, quarter_spacing_sq(s, 120) * rng.uniform()) for x, y in s.vertices()]
    pts += uniform(rng, s, 120 - len(pts), quarter_spacing_sq(s, 120))
    add("teapot", "vertices_weighted", "a site on every vertex (outer and hole) + uniform, "
        "w ~ U[0, (h/2)^2]", pts)
    s = shapes["spot"]
    pts = [(x, y, 0.0) for x, y in s.vertices()] + uniform(Rng(501), s, 200)
    add("spot", "vertices_plus_uniform_w0", "a site on every vertex + 200 uniform, w = 0", pts)
    add("teapot", "bisector_vertices_w0", "pairs v +- d around every domain vertex v (outer and "
        "hole), equal weights: each pair's bisector passes exactly through v",
        bisector_pairs(shapes["teapot"], 0.0))
    pts = bisector_pairs(shapes["horse"], 3.0) + inside_only(Rng(502), shapes["horse"], 40, 3.0)
    add("horse", "bisector_vertices_plus_inside_w3", "pairs v +- d around every vertex, w = 3, "
        "+ 40 sites inside with w ~ U[0, 3]", pts)
    pts = centre_quads(shapes["cow"], 0.0) + inside_only(Rng(503), shapes["cow"], 60, 0.0)
    add("cow", "centres_on_vertices_w0", "4 sites v + (+-d, +-d) around every domain vertex v, "
        "w = 0 (a power-diagram vertex exactly on every domain vertex) + 60 inside", pts)
    rng = Rng(504)
    pts = centre_quads(shapes["teapot"], 1.0)
    pts += [(x, y, 0.0) for x, y, _ in uniform(rng, shapes["teapot"], 80)]
    add("teapot", "centres_on_vertices_w1", "4 sites v + (+-d, +-d), w = 1, around every vertex "
        "(outer and hole) + 80 uniform with w = 0", pts)
    pts = edge_mirror_pairs(shapes["woody"], 8.0, 4.0) + uniform(Rng(505), shapes["woody"], 150)
    add("woody", "bisectors_on_edges_w0", "pairs mirrored across every axis-parallel domain edge "
        "(x = 0, y = 7.425, ...), w = 0: bisectors run exactly along those edges; + 150 uniform", pts)
    pts = edge_mirror_pairs(shapes["teapot"], 10.0, 2.0) + uniform(Rng(506), shapes["teapot"], 100)
    add("teapot", "bisectors_on_edges_w0", "pairs mirrored across the two horizontal domain "
        "edges, w = 0; + 100 uniform", pts)
    # Holes.
    rng = Rng(507)
    s = shapes["teapot"]
    hx = [p[0] for p in s.holes[0]]
    hy = [p[1] for p in s.holes[0]]
    mx, my = 0.3 * (max(hx) - min(hx)), 0.3 * (max(hy) - min(hy))
    pts = [(rng.uniform(min(hx) - mx, max(hx) + mx), rng.uniform(min(hy) - my, max(hy) + my), 0.0)
           for _ in range(300)]
    pts += uniform(rng, s, 100)
    add("teapot", "hole_dense_w0", "300 sites in the hole's bounding box enlarged by 30% per "
        "side (many cells wholly inside the hole) + 100 uniform, w = 0", pts)
    add("teapot", "sparse_w0", f"{box_desc}, w = 0: the hole lies inside one or two cells",
        uniform(Rng(508), shapes["teapot"], 20))
    # Zero-area cells: grid centres with weight -(r^2) make single-point cells.
    s = shapes["dragon"]
    g = grid(s, 100, 0, 0.0)
    pts = g + [(x + 50.0, y + 50.0, -5000.0) for x, y, _ in g]
    add("dragon", "grid_point_cells", "integer grid x, y = 100 k, w = 0, and every square's "
        "centre with w = -5000: the centres' cells are single points (area 0)", pts)
    # One weighted site owns the whole domain.
    rng = Rng(509)
    pts = [(1500.0, 1400.0, 1.0e8)] + uniform(rng, shapes["spot"], 49, 1.0e4)
    add("spot", "one_owner", "one site with w = 1e8 in the middle and 49 with w ~ U[0, 1e4]: "
        "it owns the whole domain", pts)
    # Degenerate: collinear sites (dimension 1).
    rng = Rng(600)
    add("horse", "line_horizontal_w0", "100 sites on y = 1250 (x uniform in the enlarged box), "
        "w = 0: the cells are vertical strips",
        [(rng.uniform(-300.0, 3300.0), 1250.0, 0.0) for _ in range(100)])
    rng = Rng(601)
    ks = sorted(set(rng.randint(-40, 420) for _ in range(260)))[:200]
    add("cow", "line_diagonal_weighted", "sites (8 k, 100 + 5 k) for 200 integers k (exactly "
        "collinear), w ~ U[0, 2000]", [(8.0 * k, 100.0 + 5.0 * k, 2000.0 * rng.uniform()) for k in ks])
    rng = Rng(602)
    add("woody", "line_vertical_w0", "20 sites on x = 1000.5, y uniform: horizontal strips",
        [(1000.5, rng.uniform(-300.0, 3300.0), 0.0) for _ in range(20)])
    # Degenerate: one position (dimension 0).
    add("dragon", "identical", "20 copies of one point (10 weights, 2 copies each): one survivor "
        "(the first of the heaviest) owns the domain",
        [(1234.5, 678.25, float(k % 10)) for k in range(20)])
    # Duplicates.
    rng = Rng(700)
    s = shapes["dragon"]
    base = uniform(rng, s, 300, quarter_spacing_sq(s, 300))
    pts = list(base)
    for _ in range(150):
        pts.append(base[rng.randint(0, len(base) - 1)])
    for _ in range(150):
        x, y, w = base[rng.randint(0, len(base) - 1)]
        pts.append((x, y, w + rng.uniform(-0.5, 0.5) * quarter_spacing_sq(s, 300)))
    order = list(range(len(pts)))
    for i in range(len(order) - 1, 0, -1):
        j = rng.randint(0, i)
        order[i], order[j] = order[j], order[i]
    add("dragon", "duplicates_weighted", "300 uniform + 150 exact duplicates + 150 same position "
        "with another weight, shuffled", [pts[i] for i in order])
    # Outside.
    rng = Rng(800)
    s = shapes["spot"]
    pts = outside_only(rng, s, 495, 0.0) + inside_only(rng, s, 5, 0.0)
    add("spot", "mostly_outside_w0", "495 sites outside the domain, 5 inside, w = 0", pts)
    rng = Rng(801)
    s = shapes["bunny"]
    add("bunny", "all_outside_weighted", "every site outside the domain (in the enlarged box), "
        "w ~ U[0, (h/2)^2]", outside_only(rng, s, 200, quarter_spacing_sq(s, 200)))
    # Heavy weights hiding many sites.
    rng = Rng(900)
    s = shapes["horse"]
    h = s.spacing(1000)
    pts = uniform(rng, s, 980, 0.0) + uniform(rng, s, 20, (3.0 * h) ** 2)
    add("horse", "heavy_hides", "980 sites with w = 0 and 20 with w ~ U[0, (3h)^2], "
        "h the spacing of 1000 sites: many hidden", pts)
    rng = Rng(901)
    s = shapes["cow"]
    h = s.spacing(2000)
    pts = [(x, y, (2.0 * h * rng.uniform()) ** 2) for x, y, _ in uniform(rng, s, 2000)]
    add("cow", "heavy_hides_mixed", "2000 uniform sites, w = (2 h u)^2: about half hidden", pts)
    # Far sites.
    rng = Rng(902)
    s = shapes["bunny"]
    pts = uniform(rng, s, 96, 0.0)
    # (1500, -1e6) with w = 1e12 + 2e6 * 300 owns about y < 300 (its power there is
    # about 2e6 (y - 300)); (1500, 1e6) with w = 1e12 - 2e6 * 2700 owns about y > 2700.
    pts += [(-1.0e6, 1500.0, 0.0), (1.0e6, 1500.0, 0.0), (1500.0, -1.0e6, 1.0e12 + 6.0e8),
            (1500.0, 1.0e6, 1.0e12 - 5.4e9)]
    add("bunny", "far_sites", "96 uniform (w = 0) + 4 sites 1e6 away; the two with weights "
        "~1e12 own strips at the bottom and top of the domain", pts)
    return cases


def random_cases(seed):
    """A fresh batch of 10 cases: random shapes, families and sizes (uniform, weighted,
    negative weights, clustered, mostly outside, and the exact-tie placements that make
    the restricted diagram clip rather than stitch)."""
    rng = Rng(seed)
    shapes = {name: Shape(name) for name in SHAPES}
    cases = []

    def add(family, shape, pts):
        cases.append((shape, f"{shape}__live{len(cases)}_{family}_n{len(pts)}",
                      f"live batch, seed {seed}", pts))

    def pick():
        return SHAPES[rng.randint(0, len(SHAPES) - 1)]

    for _ in range(2):
        name = pick()
        n = rng.randint(50, 2000)
        add("uniform_weighted", name, uniform(rng, shapes[name], n, quarter_spacing_sq(shapes[name], n)))
    name = pick()
    n = rng.randint(50, 1000)
    add("uniform_negative", name, uniform(rng, shapes[name], n, quarter_spacing_sq(shapes[name], n), -1.0))
    name = pick()
    add("uniform_w0", name, uniform(rng, shapes[name], rng.randint(20, 2000)))
    name = pick()
    n = rng.randint(100, 1500)
    add("clustered", name, clustered(rng, shapes[name], n, rng.randint(2, 6),
                                     quarter_spacing_sq(shapes[name], n), 0.01 + 0.05 * rng.uniform()))
    name = pick()
    s = shapes[name]
    add("mostly_outside", name, outside_only(rng, s, 300, 0.0) + inside_only(rng, s, rng.randint(1, 30), 0.0))
    name = pick()
    add("bisector_vertices", name, bisector_pairs(shapes[name], 0.0))
    name = pick()
    add("centres_on_vertices", name, centre_quads(shapes[name], 0.0))
    name = pick()
    step = [60, 100, 150][rng.randint(0, 2)]
    add("grid", name, grid(shapes[name], step, -step // 2, 0.0))
    add("teapot_hole", "teapot", uniform(rng, shapes["teapot"], rng.randint(20, 400)))
    return [c for c in cases if 20 <= len(c[3]) <= 4000]


def write_case(path, shape, name, desc, pts):
    with open(path, "w", newline="\n") as f:
        f.write(f"# powerpack restricted reference case: {name}\n")
        f.write(f"# shape: {shape}\n")
        f.write(f"# {desc}\n")
        f.write("# generated by reference/gen_restricted_cases.py; x y w per line, power = d^2 - w\n")
        for x, y, w in pts:
            f.write(f"{x!r} {y!r} {w!r}\n")


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(HERE, "restricted", "cases"))
    ap.add_argument("--random", type=int, metavar="SEED",
                    help="write a fresh random batch into --out instead of the fixed suite")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    if a.random is not None:
        for shape, name, desc, pts in random_cases(a.random):
            write_case(os.path.join(a.out, name + ".pts"), shape, name, desc, pts)
        return 0
    cases = fixed_cases()
    names = set()
    for shape, name, desc, pts in cases:
        assert name not in names, name
        names.add(name)
        assert 20 <= len(pts) <= 2000, (name, len(pts))
        write_case(os.path.join(a.out, name + ".pts"), shape, name, desc, pts)
    # Remove stale cases.
    for f in os.listdir(a.out):
        if f.endswith(".pts") and f[:-4] not in names:
            os.remove(os.path.join(a.out, f))
    manifest = os.path.join(os.path.dirname(os.path.abspath(a.out)), "manifest.tsv")
    with open(manifest, "w", newline="\n") as f:
        f.write("# name\tshape\tn_points\tdescription\n")
        for shape, name, desc, pts in sorted(cases, key=lambda c: c[1]):
            f.write(f"{name}\t{shape}\t{len(pts)}\t{desc}\n")
    print(f"gen_restricted_cases: {len(cases)} cases -> {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
