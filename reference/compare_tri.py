#!/usr/bin/env python3
"""Compare / validate powerpack triangulation text files (standard library only).

    compare_tri.py EXPECTED ACTUAL [--pts CASE.pts] [--faces exact|any]
        Compares ACTUAL (e.g. powerpack's output) with EXPECTED (CGAL's).
        n_input, dimension, vertices and hidden must be identical. With
        --faces exact (general-position cases) the faces must be identical too;
        with --faces any (degenerate cases) only the face count must agree (it is
        2K - B - 2 for every triangulation of the same K vertices, B of them on the
        hull boundary) and, if --pts is given, ACTUAL is validated exactly.
    compare_tri.py --validate CASE.pts TRI
        Exact validation of one file against its input (see validate()).

Exit status: 0 equal / valid, 1 different / invalid, 2 unreadable or malformed.
All geometric checks use exact integer arithmetic on the input doubles.
"""

import sys


class Malformed(Exception):
    pass


def parse_pts(path):
    pts = []
    with open(path, "r") as f:
        for lineno, line in enumerate(f, 1):
            body = line.split("#", 1)[0].split()
            if not body:
                continue
            if len(body) != 3:
                raise Malformed("%s:%d: expected 3 numbers, found %d" % (path, lineno, len(body)))
            try:
                vals = tuple(float(t) for t in body)
            except ValueError:
                raise Malformed("%s:%d: not a number" % (path, lineno))
            if any(v != v or v in (float("inf"), float("-inf")) for v in vals):
                raise Malformed("%s:%d: non-finite value" % (path, lineno))
            pts.append(vals)
    return pts


def parse_tri(path):
    """Parses and checks the format strictly; returns a dict."""
    try:
        with open(path, "r") as f:
            lines = f.read().split("\n")
    except OSError as e:
        raise Malformed("%s: %s" % (path, e))
    if lines and lines[-1] == "":
        lines.pop()
    pos = [0]

    def take(kind):
        if pos[0] >= len(lines):
            raise Malformed("%s: unexpected end of file (wanted %s)" % (path, kind))
        s = lines[pos[0]]
        pos[0] += 1
        return s

    def header(word):
        s = take(word)
        parts = s.split(" ")
        if len(parts) != 2 or parts[0] != word:
            raise Malformed("%s:%d: expected '%s <int>', got %r" % (path, pos[0], word, s))
        try:
            return int(parts[1])
        except ValueError:
            raise Malformed("%s:%d: bad integer in %r" % (path, pos[0], s))

    def ints(k, width, what):
        out = []
        for _ in range(k):
            s = take(what)
            parts = s.split(" ")
            if len(parts) != width or not all(p.isdigit() and (p == "0" or p[0] != "0") for p in parts):
                raise Malformed("%s:%d: bad %s line %r" % (path, pos[0], what, s))
            out.append(tuple(int(p) for p in parts) if width > 1 else int(parts[0]))
        return out

    n = header("n_input")
    dim = header("dimension")
    verts = ints(header("vertices"), 1, "vertex")
    hidden = ints(header("hidden"), 1, "hidden")
    faces = ints(header("faces"), 3, "face")
    if pos[0] != len(lines):
        raise Malformed("%s:%d: trailing content" % (path, pos[0] + 1))
    if dim not in (-1, 0, 1, 2):
        raise Malformed("%s: dimension %d" % (path, dim))
    for name, seq in (("vertices", verts), ("hidden", hidden)):
        if any(b <= a for a, b in zip(seq, seq[1:])):
            raise Malformed("%s: %s not strictly ascending" % (path, name))
        if seq and (seq[0] < 0 or seq[-1] >= n):
            raise Malformed("%s: %s index out of range" % (path, name))
    if len(verts) + len(hidden) != n or set(verts) & set(hidden):
        raise Malformed("%s: vertices and hidden do not partition 0..%d" % (path, n - 1))
    for t in faces:
        if not (t[0] < t[1] and t[0] < t[2]) or t[1] == t[2]:
            raise Malformed("%s: face %s not rotated smallest-first" % (path, t))
    if any(b <= a for a, b in zip(faces, faces[1:])):
        raise Malformed("%s: faces not sorted / repeated" % path)
    if dim < 2 and faces:
        raise Malformed("%s: faces present in dimension %d" % (path, dim))
    return {"n": n, "dim": dim, "vertices": verts, "hidden": hidden, "faces": faces}


# ---------------------------------------------------------------------------
# Exact geometry on integers: every input double times a common power of two.

def to_integers(pts):
    """Scales coordinates by 2^E and weights by 2^(2E) so that all become
    integers; every orientation and power-test sign is unchanged."""
    e = 0
    for (x, y, w) in pts:
        for v in (x, y):
            e = max(e, v.as_integer_ratio()[1].bit_length() - 1)
        e = max(e, w.as_integer_ratio()[1].bit_length() // 2)  # ceil(k/2), den = 2^k

    def fix(v, shift):
        num, den = v.as_integer_ratio()
        return (num << shift) // den  # exact: den divides 2^shift

    return [(fix(x, e), fix(y, e), fix(w, 2 * e)) for (x, y, w) in pts]


def orient(a, b, c):
    v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return (v > 0) - (v < 0)


def power_side(a, b, c, d):
    """> 0 iff d is strictly inside the power circle of CCW (a, b, c), i.e. the
    face abc is not regular with respect to d."""
    rows = []
    for p in (a, b, c):
        dx = p[0] - d[0]
        dy = p[1] - d[1]
        rows.append((dx, dy, dx * dx + dy * dy - p[2] + d[2]))
    (a1, a2, a3), (b1, b2, b3), (c1, c2, c3) = rows
    v = a1 * (b2 * c3 - b3 * c2) - a2 * (b1 * c3 - b3 * c1) + a3 * (b1 * c2 - b2 * c1)
    return (v > 0) - (v < 0)


def power_side_1d(a, b, t):
    """For t on the line through a and b (CGAL's 3-point power test): < 0 iff t
    is strictly hidden by a and b, 0 if borderline."""
    k = 0 if a[0] != b[0] else 1  # project on x if possible, else on y
    az = (a[0] - t[0]) ** 2 + (a[1] - t[1]) ** 2 - a[2] + t[2]
    bz = (b[0] - t[0]) ** 2 + (b[1] - t[1]) ** 2 - b[2] + t[2]
    det = (a[k] - t[k]) * bz - az * (b[k] - t[k])
    cmp = (a[k] > b[k]) - (a[k] < b[k])
    return cmp * ((det > 0) - (det < 0))


def convex_hull_with_collinear(points):
    """Indices of the convex hull boundary in CCW order, keeping points that lie
    on hull edges. points: list of (idx, (x, y, w)) with distinct positions."""
    P = sorted(points, key=lambda t: (t[1][0], t[1][1]))
    if len(P) <= 2:
        return [i for i, _ in P]

    def chain(seq):
        h = []
        for item in seq:
            while len(h) >= 2 and orient(h[-2][1], h[-1][1], item[1]) < 0:
                h.pop()
            h.append(item)
        return h

    lower = chain(P)
    upper = chain(list(reversed(P)))
    return [i for i, _ in lower[:-1] + upper[:-1]]


def validate(pts, tri):
    """Exact checks of a triangulation file against its input. Returns a list of
    problems (empty = valid):
      * n_input matches, vertices/hidden partition the indices (parse_tri);
      * duplicate convention: among equal (x, y) only the heaviest, first index,
        may be a vertex, and it must be unless it is hidden by others;
      * dimension equals the affine dimension of the distinct input positions;
      * dim 2: faces use only vertices, every vertex is used, faces are CCW
        (orient > 0), every edge has at most one face on each side, the boundary
        is the convex hull (including collinear hull points) and the face areas
        sum to the hull area (so the faces tile the hull), and every interior
        edge is locally regular (no opposite vertex strictly inside a power circle);
      * dim 1: interior vertices are not strictly hidden by their neighbours.
    """
    probs = []
    n = tri["n"]
    if n != len(pts):
        return ["n_input %d but the input has %d points" % (n, len(pts))]
    Z = to_integers(pts)
    is_vertex = [False] * n
    for v in tri["vertices"]:
        is_vertex[v] = True
    # Duplicates.
    groups = {}
    for i, (x, y, w) in enumerate(pts):
        groups.setdefault((x, y), []).append(i)  # -0.0 == 0.0 as dict keys too
    for key, idx in groups.items():
        best = min(idx, key=lambda i: (-pts[i][2], i))
        for i in idx:
            if i != best and is_vertex[i]:
                probs.append("index %d is a vertex but %d is the surviving copy of %r" % (i, best, key))
    # Affine dimension of distinct positions.
    reps = [min(idx, key=lambda i: (-pts[i][2], i)) for idx in groups.values()]
    if not reps:
        adim = -1
    elif len(reps) == 1:
        adim = 0
    else:
        a = Z[reps[0]]
        b = next(Z[i] for i in reps[1:])
        adim = 2 if any(orient(a, b, Z[i]) != 0 for i in reps[2:]) else 1
    if tri["dim"] != adim:
        probs.append("dimension %d but the input positions span dimension %d" % (tri["dim"], adim))
        return probs
    if adim == 0 and len(tri["vertices"]) != 1:
        probs.append("dimension 0 needs exactly one vertex")
    if adim == 1:
        vs = sorted(tri["vertices"], key=lambda i: (pts[i][0], pts[i][1]))
        for k in range(1, len(vs) - 1):
            if power_side_1d(Z[vs[k - 1]], Z[vs[k + 1]], Z[vs[k]]) < 0:
                probs.append("1D vertex %d is strictly hidden by its neighbours" % vs[k])
        lo = min(reps, key=lambda i: (pts[i][0], pts[i][1]))
        hi = max(reps, key=lambda i: (pts[i][0], pts[i][1]))
        for rep in (lo, hi):
            if not is_vertex[rep]:
                probs.append("extreme point %d is hidden" % rep)
    if adim < 2:
        return probs
    faces = tri["faces"]
    used = set()
    directed = {}
    for t in faces:
        for v in t:
            if not is_vertex[v]:
                probs.append("face %s uses non-vertex %d" % (t, v))
        if orient(Z[t[0]], Z[t[1]], Z[t[2]]) <= 0:
            probs.append("face %s is not strictly CCW" % (t,))
        used.update(t)
        for k in range(3):
            e = (t[k], t[(k + 1) % 3])
            if e in directed:
                probs.append("directed edge %s in two faces" % (e,))
            directed[e] = t[(k + 2) % 3]
        if len(probs) > 20:
            return probs
    missing = [v for v in tri["vertices"] if v not in used]
    if missing:
        probs.append("%d vertices in no face (first: %d)" % (len(missing), missing[0]))
    boundary = [e for e in directed if (e[1], e[0]) not in directed]
    hull = convex_hull_with_collinear([(v, Z[v]) for v in tri["vertices"]])
    hull_edges = set((hull[k], hull[(k + 1) % len(hull)]) for k in range(len(hull)))
    if set(boundary) != hull_edges:
        probs.append("boundary edges (%d) are not the convex hull edges (%d)" % (len(boundary), len(hull_edges)))
    # Area: sum of twice the face areas == twice the hull area.
    def area2(a, b, c):
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    fa = sum(area2(Z[a], Z[b], Z[c]) for (a, b, c) in faces)
    o = Z[hull[0]]
    ha = sum(area2(o, Z[hull[k]], Z[hull[k + 1]]) for k in range(1, len(hull) - 1))
    if fa != ha:
        probs.append("faces do not tile the convex hull (area mismatch)")
    # Local regularity.
    bad = 0
    for (a, b), c in directed.items():
        if a < b and (b, a) in directed:
            d = directed[(b, a)]
            if power_side(Z[a], Z[b], Z[c], Z[d]) > 0:
                bad += 1
                if bad <= 5:
                    probs.append("edge (%d,%d) is not locally regular (opposite %d inside the power circle of %s)"
                                 % (a, b, d, (a, b, c)))
    if bad > 5:
        probs.append("... %d non-regular edges in total" % bad)
    return probs


def compare(exp, act, faces_mode):
    diffs = []
    for key in ("n", "dim"):
        if exp[key] != act[key]:
            diffs.append("%s: expected %s, got %s" % ({"n": "n_input", "dim": "dimension"}[key], exp[key], act[key]))
    for key in ("vertices", "hidden"):
        if exp[key] != act[key]:
            se, sa = set(exp[key]), set(act[key])
            only_e = sorted(se - sa)
            only_a = sorted(sa - se)
            diffs.append("%s differ: %d expected, %d got; only expected: %s; only got: %s"
                         % (key, len(se), len(sa), only_e[:10], only_a[:10]))
    if faces_mode == "exact":
        if exp["faces"] != act["faces"]:
            se, sa = set(exp["faces"]), set(act["faces"])
            diffs.append("faces differ: %d expected, %d got, %d missing (e.g. %s), %d extra (e.g. %s)"
                         % (len(se), len(sa), len(se - sa), sorted(se - sa)[:3], len(sa - se), sorted(sa - se)[:3]))
    elif len(exp["faces"]) != len(act["faces"]) and exp["vertices"] == act["vertices"]:
        diffs.append("face count: expected %d, got %d" % (len(exp["faces"]), len(act["faces"])))
    return diffs


def main(argv):
    try:
        if argv and argv[0] == "--validate":
            if len(argv) != 3:
                raise SystemExit(__doc__)
            pts = parse_pts(argv[1])
            probs = validate(pts, parse_tri(argv[2]))
            for p in probs:
                print("invalid: " + p)
            return 1 if probs else 0
        args = list(argv)
        pts_path = None
        faces_mode = "exact"
        if "--pts" in args:
            k = args.index("--pts")
            pts_path = args[k + 1]
            del args[k:k + 2]
        if "--faces" in args:
            k = args.index("--faces")
            faces_mode = args[k + 1]
            del args[k:k + 2]
        if len(args) != 2 or faces_mode not in ("exact", "any"):
            raise SystemExit(__doc__)
        exp = parse_tri(args[0])
        act = parse_tri(args[1])
        diffs = compare(exp, act, faces_mode)
        if pts_path and faces_mode == "any" and not diffs:
            diffs += ["invalid: " + p for p in validate(parse_pts(pts_path), act)]
        for d in diffs:
            print(d)
        return 1 if diffs else 0
    except Malformed as e:
        print("malformed: %s" % e)
        return 2
    except OSError as e:
        print("error: %s" % e)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
