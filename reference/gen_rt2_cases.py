#!/usr/bin/env python3
"""Deterministic generator of weighted-point inputs for the rt2 (regular
triangulation) reference tests.

    gen_rt2_cases.py [--out DIR]            fixed suite -> reference/rt2/cases/*.pts
                                            (+ reference/rt2/manifest.tsv)
    gen_rt2_cases.py --random SEED --out DIR
                                            fresh batch of ~13 cases for live checks
                                            (+ DIR/manifest.tsv)
    gen_rt2_cases.py --bench MODE N --out FILE [--seed S]
                                            one benchmark input; MODE is
                                            weighted | zero | grid

Case classes (column 3 of manifest.tsv; the name prefix says the same):
    gp_*        general position: the regular triangulation and the hidden set
                are unique, so faces must match CGAL exactly (regen_rt2.sh
                verifies this exactly with `rt2 --degeneracy`).
    other       degenerate (cocircular grids, collinear, duplicates, ...): the
                vertex and hidden sets are unique, faces may differ.
    borderline_* sites with a non-empty but zero-area power cell: which of
                them are hidden depends on the symbolic perturbation, so even
                the hidden set may legitimately differ from CGAL's.

Only the Python standard library is used, and no platform-dependent float
function (no sin/cos/exp/log; only sqrt, which IEEE 754 rounds correctly), so the files are byte-identical on every
machine: a SplitMix64 generator, IEEE + - * / (correctly rounded), Fraction,
and repr() (shortest round-trip) for writing.
"""

import argparse
import math
import os
import sys
from fractions import Fraction

MASK64 = (1 << 64) - 1


class Rng:
    """SplitMix64; independent of Python's `random` implementation details."""

    def __init__(self, seed):
        self.state = (seed * 0x9E3779B97F4A7C15 + 0x632BE59BD9B4E5) & MASK64

    def u64(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK64
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
        return z ^ (z >> 31)

    def uniform(self, a=0.0, b=1.0):
        """Float in [a, b) (a + (b - a) * u, u a multiple of 2^-53 in [0, 1))."""
        u = (self.u64() >> 11) * (1.0 / 9007199254740992.0)
        return a + (b - a) * u

    def randint(self, lo, hi):
        """Integer in [lo, hi], unbiased."""
        span = hi - lo + 1
        limit = (1 << 64) - ((1 << 64) % span)
        while True:
            v = self.u64()
            if v < limit:
                return lo + v % span

    def shuffle(self, items):
        for i in range(len(items) - 1, 0, -1):
            j = self.randint(0, i)
            items[i], items[j] = items[j], items[i]

    def choice(self, items):
        return items[self.randint(0, len(items) - 1)]


# ---------------------------------------------------------------------------
# Building blocks. Every generator returns a list of (x, y, w) float triples.

def isqrt_spacing(n):
    """Typical point spacing for n uniform points in the unit square: 1/sqrt(n).
    (IEEE sqrt and division are correctly rounded, so this is portable.)"""
    if n <= 0:
        return 1.0
    return 1.0 / math.sqrt(n)


# Weight models relative to the point spacing h (see calibration in README).
R2_FRACTION = 0.45      # w = (0.45 h u)^2, u ~ U[0,1) -> about 1% hidden
HEAVY_FRACTION = 2.0     # w = (2.0 h u)^2              -> about 50% hidden


def uniform_points(rng, n, weights, lo=0.0, hi=1.0):
    h = isqrt_spacing(n) * (hi - lo)
    pts = []
    for _ in range(n):
        x = rng.uniform(lo, hi)
        y = rng.uniform(lo, hi)
        pts.append((x, y, weight(rng, weights, h)))
    return pts


def weight(rng, model, h):
    if model == "zero":
        return 0.0
    if model == "r2":
        r = R2_FRACTION * h * rng.uniform()
        return r * r
    if model == "heavy":
        r = HEAVY_FRACTION * h * rng.uniform()
        return r * r
    if model == "negative":
        r = R2_FRACTION * h * rng.uniform()
        return -(r * r)
    if model == "mixed_sign":
        return rng.uniform(-1.0, 1.0) * (1.2 * h) ** 2
    raise ValueError(model)


def scaled(pts, s, ws=None):
    """Multiply coordinates by s and weights by ws (default s*s). With s a
    power of two this is exact and preserves every predicate."""
    if ws is None:
        ws = s * s
    return [(x * s, y * s, w * ws) for (x, y, w) in pts]


def grid(nx, ny, step=1.0, w=0.0, x0=0.0, y0=0.0):
    return [(x0 + i * step, y0 + j * step, w) for j in range(ny) for i in range(nx)]


def checker_grid(n, w_odd):
    """n x n integer grid, weight 0 where i+j is even and w_odd where odd.
    w_odd < 1: nobody hidden; w_odd > 1: every even site but the corners is
    strictly hidden (w_odd == 1 would be borderline; never used)."""
    return [(float(i), float(j), 0.0 if (i + j) % 2 == 0 else w_odd)
            for j in range(n) for i in range(n)]


def collinear(rng, n, kind, wscale):
    """n points exactly on a line; weights random floats in [-wscale, wscale]
    so that some sites are strictly hidden in 1D (random floats never make a
    1D power cell of exactly zero width in practice)."""
    pts = []
    for _ in range(n):
        t = rng.uniform(-10.0, 10.0)
        k = rng.randint(-20, 20)
        if kind == "horizontal":
            x, y = t, 3.0
        elif kind == "vertical":
            x, y = -1.5, t
        elif kind == "diagonal":
            x, y = t, t
        elif kind == "antidiagonal_int":
            x, y = float(k), float(7 - k)
        elif kind == "slope2_int":
            x, y = float(k), float(2 * k + 1)
        else:
            raise ValueError(kind)
        pts.append((x, y, rng.uniform(-wscale, wscale)))
    return pts


def circle_points(rng, n, symmetric, radius=1.0):
    """Points on a circle of the given radius centred at the origin, each
    coordinate the correctly rounded value of an exact rational point of the
    unit circle, ((1-t^2)/(1+t^2), 2t/(1+t^2)), times radius (a second
    rounding unless radius is a power of two). So they are cocircular only up to
    rounding. With symmetric=True each point comes with its 8 images under the
    square's symmetries, which are exact in floating point: many 4-point subsets
    are then exactly cocircular."""
    out = []
    seen = set()
    def add(x, y):
        if (x, y) not in seen:
            seen.add((x, y))
            out.append((x * radius, y * radius))
    if symmetric:
        m = 1 << 20
        while len(out) < n:
            k = rng.randint(1, int(0.41421356 * m))  # t in (0, tan(pi/8)]
            t = Fraction(k, m)
            x = float((1 - t * t) / (1 + t * t))
            y = float(2 * t / (1 + t * t))
            for (a, b) in ((x, y), (y, x)):
                for sx in (1.0, -1.0):
                    for sy in (1.0, -1.0):
                        add(sx * a, sy * b)
        out = out[:n]
    else:
        m = 1 << 24
        while len(out) < n:
            t = Fraction(rng.randint(-m, m), m)  # half circle x >= 0 ...
            x = float((1 - t * t) / (1 + t * t))
            y = float(2 * t / (1 + t * t))
            if rng.randint(0, 1):
                x = -x  # ... mirrored at random to cover the whole circle
            add(x, y)
    return out


def with_duplicates(rng, base, n_exact, n_reweighted):
    """base points (gp) plus n_exact exact copies and n_reweighted same-position
    copies with other weights (lighter, heavier and equal-to-the-heaviest),
    scattered through the order (a copy may come before its original)."""
    pts = list(base)
    for _ in range(n_exact):
        p = rng.choice(base)
        pts.insert(rng.randint(0, len(pts)), p)
    for i in range(n_reweighted):
        x, y, w = rng.choice(base)
        kind = i % 3
        if kind == 0:
            w2 = w - rng.uniform(0.0, 1e-3) - 1e-6  # lighter: hidden
        elif kind == 1:
            w2 = w + rng.uniform(0.0, 1e-3) + 1e-6  # heavier: replaces the original
        else:
            w2 = w  # exact duplicate of the original
        pts.insert(rng.randint(0, len(pts)), (x, y, w2))
    return pts


def clustered(rng, n):
    """Clusters at several scales (1e-6 .. 1e3 extents) with weights
    proportional to each cluster's spacing squared."""
    pts = []
    scales = [1e-6, 1e-3, 1.0, 1e3]
    per = n // len(scales)
    for s in scales:
        cx = rng.uniform(-1e3, 1e3)
        cy = rng.uniform(-1e3, 1e3)
        h = s * isqrt_spacing(per)
        for _ in range(per):
            x = cx + rng.uniform(-s, s)
            y = cy + rng.uniform(-s, s)
            r = R2_FRACTION * h * rng.uniform()
            pts.append((x, y, r * r))
    return pts


def mixed_magnitudes(rng, n):
    """Coordinates whose magnitudes are spread over 10^-100 .. 10^100 (powers of
    ten chosen by an integer exponent, times a random mantissa), weights of
    both signs scaled to each point's own magnitude."""
    pts = []
    for _ in range(n):
        e = rng.randint(-100, 100)
        m = float(Fraction(10) ** e)
        x = m * rng.uniform(-1.0, 1.0)
        y = m * rng.uniform(-1.0, 1.0)
        w = (m * rng.uniform(-0.1, 0.1)) * abs(m * rng.uniform(0.0, 0.1))
        pts.append((x, y, w))
    return pts


def hull_edge_points(rng, n_edge, n_inner):
    """Square [0,4]^2 (weights 0) plus n_edge points on its edges and n_inner
    inside, weights random of both signs: some edge points are strictly hidden
    along the hull edge, others are kept; no exact degeneracy."""
    pts = [(0.0, 0.0, 0.0), (4.0, 0.0, 0.0), (4.0, 4.0, 0.0), (0.0, 4.0, 0.0)]
    for _ in range(n_edge):
        t = rng.uniform(0.05, 3.95)
        side = rng.randint(0, 3)
        x, y = [(t, 0.0), (4.0, t), (t, 4.0), (0.0, t)][side]
        pts.append((x, y, rng.uniform(-0.6, 0.3)))
    for _ in range(n_inner):
        pts.append((rng.uniform(0.1, 3.9), rng.uniform(0.1, 3.9), rng.uniform(-0.3, 0.3)))
    return pts


# ---------------------------------------------------------------------------
# Output.

def fmt_point(p):
    x, y, w = p
    return "%r %r %r" % (float(x), float(y), float(w))


def write_case(path, name, cls, desc, pts, raw_text=None):
    with open(path, "w", newline="\n") as f:
        f.write("# powerpack rt2 reference case: %s (%s)\n" % (name, cls))
        f.write("# %s\n" % desc)
        f.write("# generated by reference/gen_rt2_cases.py; x y w per line, power = d^2 - w\n")
        if raw_text is not None:
            f.write(raw_text)
        else:
            for p in pts:
                f.write(fmt_point(p))
                f.write("\n")


def classify(name):
    if name.startswith("gp_"):
        return "gp"
    if name.startswith("borderline_"):
        return "borderline"
    return "degenerate"


def emit(out_dir, cases, manifest_path):
    os.makedirs(out_dir, exist_ok=True)
    names = set()
    rows = []
    for (name, desc, pts, raw_text) in cases:
        assert name not in names, name
        names.add(name)
        cls = classify(name)
        write_case(os.path.join(out_dir, name + ".pts"), name, cls, desc, pts, raw_text)
        rows.append("%s\t%d\t%s\t%s" % (name, len(pts), cls, desc))
    # Remove stale cases from earlier versions of this script.
    for fn in os.listdir(out_dir):
        if fn.endswith(".pts") and fn[:-4] not in names:
            os.remove(os.path.join(out_dir, fn))
    with open(manifest_path, "w", newline="\n") as f:
        f.write("# name\tn_points\tclass\tdescription\n")
        f.write("\n".join(rows) + "\n")
    return len(cases)


# ---------------------------------------------------------------------------
# The fixed suite.

def fixed_cases():
    cases = []

    def add(name, desc, pts, raw_text=None):
        cases.append((name, desc, pts, raw_text))

    # Random uniform points in [0,1)^2 at several sizes and weight scales.
    for n in (10, 100, 1000, 5000):
        add("gp_uniform_w0_n%d" % n, "uniform in [0,1)^2, zero weights (Delaunay)",
            uniform_points(Rng(1000 + n), n, "zero"))
        add("gp_uniform_r2_n%d" % n,
            "uniform in [0,1)^2, w=(%g h u)^2, h=1/sqrt(n), u~U[0,1): about 1%% hidden" % R2_FRACTION,
            uniform_points(Rng(2000 + n), n, "r2"))
        add("gp_heavy_hidden_n%d" % n,
            "uniform in [0,1)^2, w=(%g h u)^2: heavy weights, about half hidden" % HEAVY_FRACTION,
            uniform_points(Rng(3000 + n), n, "heavy"))
    add("gp_negative_weights_n500", "uniform, w=-(%g h u)^2 (all weights <= 0)" % R2_FRACTION,
        uniform_points(Rng(41), 500, "negative"))
    add("gp_mixed_sign_weights_n500", "uniform, w uniform in [-(1.2h)^2, (1.2h)^2]",
        uniform_points(Rng(42), 500, "mixed_sign"))
    add("gp_offset_1e6_n500", "uniform in [1e6, 1e6+1)^2 (large offset, filter stress), r2 weights",
        uniform_points(Rng(43), 500, "r2", 1e6, 1e6 + 1.0))
    add("gp_tiny_w0_n300", "uniform in [0,1e-150)^2, zero weights",
        uniform_points(Rng(44), 300, "zero", 0.0, 1e-150))
    add("gp_tiny_r2_n300", "uniform in [0,1e-150)^2, r2 weights (~1e-303, one of them subnormal)",
        uniform_points(Rng(45), 300, "r2", 0.0, 1e-150))
    add("gp_huge_w0_n300", "uniform in [-1e150,1e150)^2, zero weights",
        uniform_points(Rng(46), 300, "zero", -1e150, 1e150))
    add("gp_huge_r2_n300", "uniform in [-1e150,1e150)^2, r2 weights (~1e298)",
        uniform_points(Rng(47), 300, "r2", -1e150, 1e150))
    add("gp_huge_heavy_n300", "uniform in [-1e150,1e150)^2, heavy weights (<= 1e300)",
        uniform_points(Rng(48), 300, "heavy", -1e150, 1e150))
    add("gp_mixed_magnitudes_n400",
        "coordinates spread over 1e-100..1e100, weights of both signs at each point's scale",
        mixed_magnitudes(Rng(49), 400))
    add("gp_clustered_n400", "4 clusters of extent 1e-6, 1e-3, 1, 1e3 near +-1e3, r2 weights",
        clustered(Rng(50), 400))
    add("gp_hull_edge_points_n60",
        "square [0,4]^2 plus points on its edges (some strictly hidden along the edge) and inside",
        hull_edge_points(Rng(51), 30, 26))

    # Tiny inputs (0..4 points).
    add("gp_n0", "no points: dimension -1", [])
    add("gp_n1", "one point: dimension 0", [(0.25, -0.5, 0.125)])
    add("gp_n2", "two points: dimension 1, no faces", [(0.0, 0.0, 1.0), (3.0, 1.0, -2.0)])
    add("gp_n3_ccw", "three points given in CCW order", [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)])
    add("gp_n3_cw_weighted", "three points given in CW order, distinct weights",
        [(0.0, 0.0, 0.5), (0.25, 1.5, -0.25), (2.0, 0.125, 0.0)])
    add("gp_n4_interior_hidden", "triangle plus a light interior point (strictly hidden)",
        [(0.0, 0.0, 0.0), (4.0, 0.0, 0.0), (1.0, 3.0, 0.0), (1.5, 1.0, -2.0)])
    add("gp_n4_interior_heavy", "triangle plus a heavy interior point (a vertex of degree 3)",
        [(0.0, 0.0, 0.0), (4.0, 0.0, 0.0), (1.0, 3.0, 0.0), (1.5, 1.0, 2.0)])

    # Grids (cocircular: faces not unique).
    add("grid_int_10x10_w0", "integer grid 10x10, zero weights", grid(10, 10))
    add("grid_int_32x32_w0", "integer grid 32x32, zero weights", grid(32, 32))
    add("grid_int_8x6_w1p5", "integer grid 8x6, equal weights 1.5", grid(8, 6, w=1.5))
    add("grid_int_9x9_wneg2", "integer grid 9x9, equal weights -2", grid(9, 9, w=-2.0))
    add("grid_half_int_11x11_w0", "half-integer grid (k/2) 11x11 from -2.5, zero weights",
        grid(11, 11, 0.5, 0.0, -2.5, -2.5))
    add("grid_half_int_7x7_w0p25", "half-integer grid 7x7, equal weights 0.25",
        grid(7, 7, 0.5, 0.25))
    g = grid(20, 20, w=3.0)
    Rng(60).shuffle(g)
    add("grid_int_20x20_shuffled_w3", "integer grid 20x20 in random order, equal weights 3", g)
    add("grid_checker_9x9_w0p5", "9x9 grid, weights 0/0.5 in a checkerboard: nobody hidden",
        checker_grid(9, 0.5))
    add("grid_checker_9x9_w2",
        "9x9 grid, weights 0/2 in a checkerboard: weight-0 sites strictly hidden except the 4 corners",
        checker_grid(9, 2.0))
    add("grid_tiny_6x6_w0", "integer grid 6x6 times 2^-500 (~3e-151), zero weights",
        scaled(grid(6, 6), 2.0 ** -500))
    add("grid_huge_6x6_w7", "integer grid 6x6 times 2^490 (~3e147), equal weights 7*2^980",
        scaled(grid(6, 6, w=7.0), 2.0 ** 490))
    add("grid_subnormal_5x5_w0",
        "integer grid 5x5 times 2^-1074: every nonzero coordinate is SUBNORMAL (k*5e-324)",
        scaled(grid(5, 5), 2.0 ** -1074, 1.0))

    # Collinear inputs (dimension 1).
    add("collinear_horizontal_n50", "50 points on y=3, random weights in [-2,2]: some hidden in 1D",
        collinear(Rng(70), 50, "horizontal", 2.0))
    add("collinear_vertical_n50", "50 points on x=-1.5, random weights in [-2,2]",
        collinear(Rng(71), 50, "vertical", 2.0))
    add("collinear_diagonal_n50", "50 points on y=x, random weights in [-2,2]",
        collinear(Rng(72), 50, "diagonal", 2.0))
    add("collinear_antidiagonal_int_n40",
        "40 integer points on y=7-x (with repeats), random weights in [-3,3]",
        collinear(Rng(73), 40, "antidiagonal_int", 3.0))
    add("collinear_slope2_int_n40", "40 integer points on y=2x+1 (with repeats), random weights in [-1,1]",
        collinear(Rng(74), 40, "slope2_int", 1.0))
    add("collinear_int_w0_n30", "0..29 on the x axis, zero weights", [(float(i), 0.0, 0.0) for i in range(30)])
    add("collinear_with_dups_n60", "points on y=x plus exact and reweighted duplicates",
        with_duplicates(Rng(75), collinear(Rng(76), 40, "diagonal", 1.0), 10, 10))
    add("nearly_collinear_n40", "(k, 0.1*k) for integer k: collinear up to rounding (slivers)",
        [(float(k), 0.1 * k, 0.0) for k in range(-20, 20)])

    # Identical points (dimension 0) and duplicates.
    add("identical_n10", "10 copies of one weighted point: dimension 0, index 0 is the vertex",
        [(0.5, -0.25, 1.0)] * 10)
    add("identical_pos_diff_w_n8",
        "one position, weights 1,3,2,3,-1,0,3,2: the first of the heaviest (index 1) survives",
        [(0.5, -0.25, w) for w in (1.0, 3.0, 2.0, 3.0, -1.0, 0.0, 3.0, 2.0)])
    add("dup_n2_same", "two identical points", [(1.0, 2.0, 0.5), (1.0, 2.0, 0.5)])
    add("dup_n3_heavier_later", "a point, then its heavier copy, then a lighter one",
        [(1.0, 2.0, 0.5), (1.0, 2.0, 0.75), (1.0, 2.0, 0.25)])
    add("dup_exact_random_n300", "250 uniform points plus 50 exact copies (some before their original)",
        with_duplicates(Rng(80), uniform_points(Rng(81), 250, "r2"), 50, 0))
    add("dup_same_pos_diff_w_n300",
        "240 uniform points plus 60 same-position copies: lighter, heavier, equal to the heaviest",
        with_duplicates(Rng(82), uniform_points(Rng(83), 240, "r2"), 0, 60))
    add("dup_negative_zero",
        "-0.0 and 0.0 compare equal: (+-0,+-0) copies are duplicates of each other",
        [(0.0, 0.0, 1.0), (-0.0, 0.0, 1.0), (0.0, -0.0, 1.0), (-0.0, -0.0, 2.0),
         (-0.0, 1.0, 0.0), (0.0, 1.0, 0.0), (1.0, -0.0, 0.0), (1.0, 0.0, 0.5),
         (1.0, 1.0, 0.0)])
    g = grid(7, 7) * 2
    Rng(84).shuffle(g)
    add("dup_grid_7x7_twice", "7x7 integer grid, every point twice, random order", g)

    # Cocircular up to rounding.
    add("cocircular_sym_n64", "unit circle, 8-fold symmetric (exactly cocircular 4-subsets), w=0",
        [(x, y, 0.0) for (x, y) in circle_points(Rng(90), 64, True)])
    add("cocircular_n100_r1000_w1", "radius 1000, rounded rational points, equal weights 1",
        [(x, y, 1.0) for (x, y) in circle_points(Rng(91), 100, False, 1000.0)])
    add("cocircular_sym_center_n65", "8-fold symmetric unit circle plus its centre, w=0",
        [(x, y, 0.0) for (x, y) in circle_points(Rng(92), 64, True)] + [(0.0, 0.0, 0.0)])

    # Borderline: sites with a zero-area power cell (hidden set not unique).
    add("borderline_hull_edge", "(1,0,-1) on hull edge (0,0)-(2,0): its cell is a ray",
        [(0.0, 0.0, 0.0), (2.0, 0.0, 0.0), (1.0, 5.0, 0.0), (1.0, 0.0, -1.0)])
    add("borderline_1d", "collinear: (1,0,-1) between (0,0,0) and (2,0,0) has a 1D cell of zero width",
        [(0.0, 0.0, 0.0), (2.0, 0.0, 0.0), (1.0, 0.0, -1.0)])
    add("borderline_square_center", "unit-weight-free square plus centre (1,1,-2): cell is one point",
        [(0.0, 0.0, 0.0), (2.0, 0.0, 0.0), (2.0, 2.0, 0.0), (0.0, 2.0, 0.0), (1.0, 1.0, -2.0)])
    add("borderline_grid_centers", "5x5 grid w=0 plus the 16 cell centres with w=-0.5 (cells are points)",
        grid(5, 5) + grid(4, 4, 1.0, -0.5, 0.5, 0.5))

    # Input-format robustness (the points are in general position).
    raw = ("\n"
           "  # indented comment line\n"
           "0 0 0\n"
           "\t4\t0   0.5   # trailing comment after the numbers\n"
           "\n"
           "   1.25e0  3.5 -1e-3\n"
           "2 1.5 2.5E-1\n"
           "   \t  \n"
           "0.5    0.75 0\t\n"
           "# last line without a newline follows\n"
           "3.75 3 -0.125")
    add("gp_fmt_whitespace_comments",
        "tabs, repeated spaces, blank and comment lines, trailing comments, integers, exponents, no final newline",
        [None] * 6, raw)
    return cases


# ---------------------------------------------------------------------------
# Fresh random batch for live checks.

def random_cases(seed):
    rng = Rng(seed)
    cases = []

    def add(name, desc, pts):
        cases.append((name, desc, pts, None))

    def sub():
        return Rng(rng.u64())

    n = rng.randint(50, 3000)
    add("gp_rand_w0", "uniform, zero weights, n=%d" % n, uniform_points(sub(), n, "zero"))
    n = rng.randint(50, 3000)
    add("gp_rand_r2", "uniform, r2 weights (~1%% hidden), n=%d" % n, uniform_points(sub(), n, "r2"))
    n = rng.randint(50, 3000)
    add("gp_rand_heavy", "uniform, heavy weights, n=%d" % n, uniform_points(sub(), n, "heavy"))
    n = rng.randint(50, 1500)
    add("gp_rand_mixed_sign", "uniform, mixed-sign weights, n=%d" % n,
        uniform_points(sub(), n, "mixed_sign"))
    n = rng.randint(50, 1000)
    e = rng.randint(-490, 480)
    add("gp_rand_scaled", "uniform r2 weights times 2^%d (exact scaling), n=%d" % (e, n),
        scaled(uniform_points(sub(), n, "r2", -1.0, 1.0), 2.0 ** e))
    add("gp_rand_clustered", "multi-scale clusters", clustered(sub(), 4 * rng.randint(10, 200)))
    k = rng.randint(0, 3)
    r = sub()
    add("gp_rand_few", "%d random points" % k,
        [(r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-0.1, 0.1)) for _ in range(k)])
    nx, ny = rng.randint(2, 40), rng.randint(2, 40)
    e = rng.randint(-20, 20)
    g = scaled(grid(nx, ny, 1.0, rng.uniform(-2, 2), float(rng.randint(-9, 9)), float(rng.randint(-9, 9))),
               2.0 ** e)
    sub().shuffle(g)
    add("grid_rand", "%dx%d grid, step 2^%d, equal weights, random order" % (nx, ny, e), g)
    m = 2 * rng.randint(2, 12) + 1
    g = checker_grid(m, rng.choice([0.25, 0.5, 0.75, 1.5, 2.0, 3.0]))
    sub().shuffle(g)
    add("grid_checker_rand", "%dx%d checkerboard weights, random order" % (m, m), g)
    kind = rng.choice(["horizontal", "vertical", "diagonal", "antidiagonal_int", "slope2_int"])
    add("collinear_rand", "collinear (%s), random weights" % kind,
        collinear(sub(), rng.randint(3, 300), kind, rng.uniform(0.1, 4.0)))
    n = rng.randint(20, 800)
    add("dup_rand", "uniform plus exact and reweighted duplicates",
        with_duplicates(sub(), uniform_points(sub(), n, "r2"), rng.randint(1, n // 4 + 1),
                        rng.randint(1, n // 4 + 1)))
    r = sub()
    x, y = r.uniform(-5, 5), r.uniform(-5, 5)
    k = rng.randint(1, 12)
    ws = [float(r.randint(-2, 2)) for _ in range(k)]
    add("identical_rand", "%d points at one position, small integer weights" % k,
        [(x, y, w) for w in ws])
    n = rng.randint(8, 200)
    sym = rng.randint(0, 1) == 1
    add("cocircular_rand", "%d rounded points on a circle (symmetric=%s), equal weights" % (n, sym),
        [(px, py, 0.5) for (px, py) in circle_points(sub(), n, sym, rng.choice([1.0, 3.0, 1e-5, 2.0 ** 40]))])
    return cases


# ---------------------------------------------------------------------------
# Benchmark inputs.

def bench_points(mode, n, seed):
    rng = Rng(seed)
    if mode == "weighted":
        return uniform_points(rng, n, "r2")
    if mode == "zero":
        return uniform_points(rng, n, "zero")
    if mode == "grid":
        side = max(1, int(round(float(n) ** 0.5)))
        return grid(side, side, w=1.0)
    raise SystemExit("unknown bench mode %r (weighted | zero | grid)" % mode)


def main(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--random", type=int, metavar="SEED", help="write a fresh live-check batch")
    ap.add_argument("--bench", nargs=2, metavar=("MODE", "N"), help="write one benchmark input")
    ap.add_argument("--seed", type=int, default=12345, help="seed for --bench")
    ap.add_argument("--out", help="output directory (file for --bench)")
    a = ap.parse_args(argv)
    if a.bench:
        mode, n = a.bench[0], int(float(a.bench[1]))
        if not a.out:
            ap.error("--bench needs --out FILE")
        pts = bench_points(mode, n, a.seed)
        with open(a.out, "w", newline="\n") as f:
            f.write("# rt2 benchmark input: mode=%s n=%d seed=%d\n" % (mode, len(pts), a.seed))
            f.write("\n".join(map(fmt_point, pts)))
            f.write("\n")
        return 0
    if a.random is not None:
        if not a.out:
            ap.error("--random needs --out DIR")
        k = emit(a.out, random_cases(a.random), os.path.join(a.out, "manifest.tsv"))
        print("wrote %d cases (seed %d) to %s" % (k, a.random, a.out))
        return 0
    out = a.out or os.path.join(here, "rt2", "cases")
    manifest = os.path.join(os.path.dirname(out), "manifest.tsv") if a.out is None else \
        os.path.join(out, "manifest.tsv")
    k = emit(out, fixed_cases(), manifest)
    print("wrote %d cases to %s" % (k, out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
