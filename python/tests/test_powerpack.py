"""The Python package against independent references: scipy's Delaunay, shapely's
geometry, and a no-overlap check written here."""

import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import given, settings, strategies as st
from scipy.spatial import Delaunay, cKDTree

import powerpack
from powerpack import InputError

ROOT = Path(__file__).resolve().parents[2]


def triples(faces):
    return {tuple(sorted(int(i) for i in f)) for f in faces}


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(3, 400))
def test_zero_weights_give_scipy_delaunay(seed, n):
    # Random floats are in general position with probability one.
    pts = np.random.default_rng(seed).random((n, 2))
    ours = powerpack.regular_triangulation(pts)
    assert ours.dimension == 2
    assert ours.faces.dtype == np.int64 and ours.faces.shape[1] == 3
    assert triples(ours.faces) == triples(Delaunay(pts).simplices)
    assert len(ours.hidden) == 0 and len(ours.vertices) == n


def test_faces_are_counterclockwise_and_weights_hide_sites():
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0], [0.5, 0.5]])
    t = powerpack.regular_triangulation(pts, np.array([0.0, 0.0, 0.0, 0.0, -1.0]))
    assert list(t.hidden) == [4]
    for a, b, c in t.faces:
        (ax, ay), (bx, by), (cx, cy) = pts[a], pts[b], pts[c]
        assert (bx - ax) * (cy - ay) - (by - ay) * (cx - ax) > 0


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 300))
def test_cell_areas_sum_to_the_domain_area(seed, n):
    rng = np.random.default_rng(seed)
    d = powerpack.as_domain("teapot")
    x0, y0, x1, y1 = d.bounds
    pts = np.column_stack([rng.uniform(x0, x1, n), rng.uniform(y0, y1, n)])
    w = rng.uniform(0, 100.0**2, n)
    cells = powerpack.power_cells(pts, w, d)
    assert math.isclose(cells.area.sum(), d.area, rel_tol=1e-12)
    # Every cell is a valid shapely geometry with the same area.
    geoms = cells.geometries()
    assert shapely.is_valid(geoms).all()
    np.testing.assert_allclose(shapely.area(geoms), cells.area, rtol=1e-9)
    offsets, sites, lengths = cells.neighbours()
    assert offsets[0] == 0 and offsets[-1] == len(sites) == len(lengths)


def square_with_hole():
    return shapely.Polygon(
        [(0, 0), (900, 0), (900, 700), (0, 700)],
        [[(300, 250), (600, 250), (600, 450), (300, 450)]],
    )


def test_shapely_round_trip():
    poly = square_with_hole()
    d = powerpack.as_domain(poly)
    assert d.area == poly.area
    back = shapely.Polygon(d.exterior, d.holes)
    assert back.symmetric_difference(poly).area == 0
    # GeoJSON and WKT give the same domain.
    assert powerpack.as_domain(shapely.geometry.mapping(poly)).area == poly.area
    assert powerpack.as_domain(poly.wkt).area == poly.area
    assert powerpack.as_domain((np.array(poly.exterior.coords), [np.array(poly.interiors[0].coords)])).area == poly.area
    # Cells of sites inside: their union is the polygon.
    rng = np.random.default_rng(3)
    pts = rng.uniform([0, 0], [900, 700], (40, 2))
    union = shapely.union_all(powerpack.power_cells(pts, None, poly).geometries())
    assert math.isclose(union.area, poly.area, rel_tol=1e-9)
    assert union.symmetric_difference(poly).area < 1e-6 * poly.area


def overlap_free(centers, radii, poly):
    """No two discs overlap and each lies inside the polygon, by a check of our own:
    a k-d tree for pairs, shapely for the boundary distance. Floats, with a rounding
    margin of 1e-9 of the size."""
    scale = 1e-9 * max(poly.bounds[2] - poly.bounds[0], poly.bounds[3] - poly.bounds[1])
    tree = cKDTree(centers)
    for i, j in tree.query_pairs(2 * radii.max()):
        d = np.hypot(*(centers[i] - centers[j]))
        if d < radii[i] + radii[j] - scale:
            return False
    points = shapely.points(centers)
    inside = shapely.contains(poly, points)
    clear = shapely.distance(poly.boundary, points) >= radii - scale
    return bool(inside.all() and clear.all())


@pytest.mark.parametrize("method", ["ours", "paper", "front"])
def test_sample_never_overlaps(method):
    poly = square_with_hole()
    p = powerpack.sample(poly, method=method, seed=2, iterations=200 if method == "paper" else None)
    assert p.centers.shape == (len(p), 2) and p.radii.shape == p.target_radii.shape == (len(p),)
    assert len(p) > 30
    assert p.metrics["overlaps"] == 0
    assert 0 < p.metrics["porosity"] < 0.5
    assert overlap_free(p.centers, p.radii, poly)
    p.validate()


def test_the_independent_check_catches_an_overlap():
    poly = square_with_hole()
    p = powerpack.sample(poly, seed=2)
    radii = p.radii.copy()
    tree = cKDTree(p.centers)
    i, j = sorted(tree.query_pairs(2 * radii.max()))[0]
    radii[i] += np.hypot(*(p.centers[i] - p.centers[j])) - radii[i] - radii[j] + 1e-3
    assert not overlap_free(p.centers, radii, poly)


def test_sample_is_the_cli_and_exports(tmp_path):
    p = powerpack.sample("bunny")
    binary = ROOT / "target" / "release" / "powerpack"
    assert binary.exists(), "build the CLI first: cargo build --release"
    subprocess.run([str(binary), "sample", "bunny", "--quiet", "--out", str(tmp_path / "cli")], check=True)
    rows = (tmp_path / "cli" / "particles.csv").read_text().splitlines()[1:]
    # The same library call: the same discs, to the last digit.
    cli = np.array([[float(v) for v in r.split(",")[:3]] for r in rows])
    np.testing.assert_array_equal(cli[:, :2], p.centers)
    np.testing.assert_array_equal(cli[:, 2], p.radii)
    files = p.export("yade", tmp_path / "yade", scale=0.001)
    assert files and all(os.path.exists(f) for f in files)
    assert p._repr_svg_().lstrip().startswith("<svg")
    assert p.history.shape[1] == 5


def test_mic_and_skeleton():
    cx, cy, r = powerpack.mic(shapely.box(0, 0, 40, 30))
    assert math.isclose(r, 15.0, rel_tol=1e-9)
    sk = powerpack.straight_skeleton(shapely.box(0, 0, 40, 30))
    assert {"nodes", "arcs", "faces"} <= set(sk)
    assert len(sk["faces"]) == 4
    weighted = powerpack.straight_skeleton(shapely.box(0, 0, 40, 30), weights=[1, 2, 1, 2])
    assert weighted["weights"] == [1, 2, 1, 2]


@pytest.mark.parametrize(
    "call",
    [
        lambda: powerpack.regular_triangulation(np.array([[0.0, np.nan], [1.0, 1.0]])),
        lambda: powerpack.regular_triangulation(np.zeros((4, 3))),
        lambda: powerpack.regular_triangulation(np.random.rand(5, 2), np.zeros(4)),
        lambda: powerpack.power_cells(np.random.rand(5, 2), np.zeros(3), "bunny"),
        lambda: powerpack.as_domain("POLYGON ((0 0, 1 1, 1 0, 0 1, 0 0))"),
        lambda: powerpack.as_domain(shapely.Polygon([(0, 0), (1, 1), (1, 0), (0, 1)])),
        lambda: powerpack.as_domain((np.array([[0, 0], [1, 0], [np.nan, 1]]), [])),
        lambda: powerpack.as_domain("no-such-shape"),
        lambda: powerpack.as_domain(42),
        lambda: powerpack.sample("bunny", psd="0.5:20-30,0.4:30-80"),
        lambda: powerpack.sample("bunny", psd="1:30-20"),
        lambda: powerpack.sample("bunny", method="magic"),
        lambda: powerpack.mic(shapely.MultiPolygon([shapely.box(0, 0, 1, 1), shapely.box(2, 2, 3, 3)])),
        lambda: powerpack.straight_skeleton("teapot", weights=[1.0, 2.0]),
        lambda: powerpack.sample("bunny").export("pdf", "/tmp/x"),
        lambda: powerpack.sample("woody", psd="paper", psd_basis="mass"),
        lambda: powerpack.sample("woody", psd="0.5:20-30,0.5:30-40", psd_basis="volume"),
        lambda: powerpack.sample("bunny", psd="1:0.01-0.02"),
        lambda: powerpack.sample("bunny", porosity=1.5),
        lambda: powerpack.sample("bunny", method="front", count=100),
    ],
)
def test_bad_input_raises_input_error(call):
    with pytest.raises(InputError) as e:
        call()
    assert isinstance(e.value, ValueError)
    assert str(e.value)


def test_psd_basis_mass_follows_the_mass_fractions():
    """A mass-basis PSD: the packing's mass fractions (r^2) follow it, as the CLI's."""
    p = powerpack.sample("woody", psd="0.3:20-30,0.7:30-60", psd_basis="mass")
    m = p.metrics
    assert m["psd_basis"] == "mass"
    r2 = p.radii**2
    small = r2[p.radii < 30].sum() / r2.sum()
    assert abs(small - 0.3) < 0.02 * 0.3, small
    assert m["bin_mass_fractions"][0] == pytest.approx(small)
    # By count the same PSD is mostly small discs.
    assert m["bin_fractions"][0] > 0.5


def test_target_porosity_and_budget():
    """``porosity=`` lands on its target (as ``--porosity``); a porosity below the
    densest reached and a run over ``max_particles`` raise with the figures."""
    p = powerpack.sample("teapot", porosity=0.2, attempts=1)
    assert abs(p.metrics["porosity"] - 0.2) <= 0.001
    assert p.metrics["overlaps"] == 0
    with pytest.raises(InputError, match="densest packing has porosity"):
        powerpack.sample("teapot", porosity=0.05, attempts=1)
    with pytest.raises(InputError, match="over the limit of 100"):
        powerpack.sample("bunny", max_particles=100)


def test_readme_example_runs(tmp_path, monkeypatch):
    """The README's "From Python" example, run as it is."""
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## From Python") :]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    assert len(code.strip().splitlines()) <= 12
    import matplotlib

    matplotlib.use("Agg")
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md", "exec"), {})
    assert (tmp_path / "packing.png").stat().st_size > 1000
