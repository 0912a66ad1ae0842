"""powerpack: exact power diagrams restricted to polygons with holes, and dense disc
packings that never overlap and follow a size distribution.

Every function takes numpy arrays and returns numpy arrays; a domain may be given as a
shapely Polygon (or anything with ``__geo_interface__``), a GeoJSON dict, a WKT string,
a path to a file the CLI reads, an embedded shape name (``"bunny"``), a tuple
``(exterior, [holes...])`` of (M, 2) arrays, or a :class:`Domain`.

>>> import powerpack
>>> p = powerpack.sample("POLYGON ((0 0, 600 0, 600 400, 0 400, 0 0))", seed=7)
>>> p.metrics["overlaps"]
0
"""

from __future__ import annotations

import json
import os
from typing import Any, Iterable, Sequence

import numpy as np

from ._powerpack import (
    Domain,
    InputError,
    Packing as _Packing,
    PowerCells as _PowerCells,
    RegularTriangulation,
    shapes,
)
from . import _powerpack

__all__ = [
    "Domain",
    "InputError",
    "Packing",
    "PowerCells",
    "RegularTriangulation",
    "as_domain",
    "mic",
    "power_cells",
    "regular_triangulation",
    "sample",
    "shapes",
    "straight_skeleton",
]


def _rings_from_geojson(geom: dict) -> Domain:
    kind = geom.get("type")
    if kind == "Feature":
        return _rings_from_geojson(geom["geometry"])
    if kind == "MultiPolygon" and len(geom.get("coordinates", [])) == 1:
        return _rings_from_geojson({"type": "Polygon", "coordinates": geom["coordinates"][0]})
    if kind != "Polygon":
        raise InputError(f"a domain must be one polygon (with holes), got GeoJSON type {kind!r}")
    rings = geom.get("coordinates") or []
    if not rings:
        raise InputError("the polygon has no exterior ring")
    arrays = [np.asarray(r, dtype=np.float64).reshape(-1, 2) for r in rings]
    return Domain.from_rings(arrays[0], arrays[1:])


def as_domain(obj: Any) -> Domain:
    """Any accepted domain form as a validated :class:`Domain` (raises InputError)."""
    if isinstance(obj, Domain):
        return obj
    geo = getattr(obj, "__geo_interface__", None)
    if geo is not None:
        return _rings_from_geojson(geo)
    if isinstance(obj, dict):
        return _rings_from_geojson(obj)
    if isinstance(obj, os.PathLike):
        return Domain.from_file(os.fspath(obj))
    if isinstance(obj, str):
        if obj in shapes():
            return Domain.embedded(obj)
        stripped = obj.lstrip()
        if stripped[:1] in ("{", "<") or stripped[:7].upper() in ("POLYGON", "MULTIPO"):
            return Domain.parse(obj)
        if os.path.exists(obj):
            return Domain.from_file(obj)
        raise InputError(
            f"{obj!r} is not an embedded shape ({', '.join(shapes())}), a file, WKT or GeoJSON"
        )
    if isinstance(obj, tuple) and len(obj) == 2:
        exterior, holes = obj
        return Domain.from_rings(
            np.ascontiguousarray(exterior, dtype=np.float64),
            [np.ascontiguousarray(h, dtype=np.float64) for h in holes],
        )
    raise InputError(f"cannot read a domain from {type(obj).__name__}")


def _points(points: Any) -> np.ndarray:
    a = np.ascontiguousarray(points, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 2:
        raise InputError(f"points must have shape (N, 2), got {a.shape}")
    return a


def _weights(weights: Any, n: int) -> np.ndarray | None:
    if weights is None:
        return None
    w = np.ascontiguousarray(weights, dtype=np.float64).reshape(-1)
    if w.shape[0] != n:
        raise InputError(f"points and weights differ in length: {n} points, {w.shape[0]} weights")
    return w


class Packing:
    """Discs that never overlap and stay inside the domain (checked exactly).

    ``centers`` (N, 2), ``radii`` (N,), ``target_radii`` (N,), ``metrics`` (a dict:
    porosity, rmspe, bin_rmspe, overlaps, ...), ``history`` (iterations, 5: iteration,
    porosity, loss, particles, appended).
    """

    def __init__(self, inner: _Packing):
        self._inner = inner
        self.centers: np.ndarray = inner.centers
        self.radii: np.ndarray = inner.radii
        self.target_radii: np.ndarray = inner.target_radii
        self.metrics: dict = json.loads(inner.metrics_json)
        self.history: np.ndarray = inner.history
        self.iterations: int = inner.iterations

    @property
    def domain(self) -> Domain:
        return self._inner.domain

    def export(self, format: str, path: str | os.PathLike, scale: float = 1.0) -> list[str]:
        """Writes the packing for a simulator (liggghts, yade, vtk, csv, json) into the
        folder ``path``, lengths times ``scale``; returns the files written."""
        return self._inner.export(format, os.fspath(path), scale)

    def validate(self) -> None:
        """The exact check again (raises InputError if a disc overlaps or escapes)."""
        self._inner.validate()

    def _repr_svg_(self) -> str:
        return self._inner._repr_svg_()

    def __len__(self) -> int:
        return len(self.radii)

    def __repr__(self) -> str:
        return f"Packing({len(self)} discs, porosity {self.metrics['porosity']:.4f})"


def sample(
    domain: Any = "bunny",
    psd: str = "paper",
    *,
    method: str = "ours",
    start: str = "front",
    seed: int = 1,
    iterations: int | None = None,
    initial: int | None = None,
    attempts: int | None = None,
    thorough: bool = False,
    run_frozen: bool = False,
    progress: bool = False,
    psd_basis: str | None = None,
    porosity: float | None = None,
    count: int | None = None,
    max_particles: int | None = None,
) -> Packing:
    """Discs in ``domain`` following ``psd`` (a spec ``"p:a-b,..."``, a preset such
    as ``"paper"``, or a CDF file ``radius,F`` or ``diameter,passing%``), as
    ``powerpack sample`` makes them.

    ``psd_basis``: what the PSD's fractions count, ``"count"`` or ``"mass"`` (a sieve
    curve; in 2D a disc's mass is r^2 per unit thickness), as ``--psd-basis``. ``None``
    (the default) is by count unless the PSD file has a line ``basis = mass``; presets
    are by count and refuse ``"mass"``.

    ``method``: ``"ours"`` (default), ``"paper"`` (the authors' method), or a baseline:
    ``"poisson"``, ``"sph"``, ``"front"``. The other keywords mirror the CLI's options.
    ``progress=True`` shows a progress line on stderr; Ctrl-C interrupts a run.

    ``porosity``: stop densifying at this porosity (``--porosity``): the densest
    packing thinned uniformly to it, keeping the PSD; a porosity below the densest
    reached raises ``InputError`` giving that figure. ``count``: about this many discs
    (``--count``), every radius of the PSD scaled by one factor. ``max_particles``:
    refuse a run estimated over this many discs (default 2e7, ``--max-particles``).
    """
    d = as_domain(domain)
    return Packing(
        _powerpack.sample(
            d, psd, method, start, seed, iterations, initial, attempts, thorough,
            run_frozen, progress, psd_basis, porosity, count, max_particles,
        )
    )


def regular_triangulation(points: Any, weights: Any = None) -> RegularTriangulation:
    """The regular (weighted Delaunay) triangulation: ``.faces`` (F, 3) int64 input indices
    counterclockwise, ``.vertices``, ``.hidden``, ``.dimension``. Exact on any input."""
    p = _points(points)
    return _powerpack.regular_triangulation(p, _weights(weights, len(p)))


class PowerCells:
    """Power cells restricted to a domain, the non-empty ones: ``site`` (C,), ``area`` (C,),
    ``centroid`` (C, 2), ``pieces`` (C,), ``neighbours()`` in CSR form, ``ragged()`` in
    shapely's MultiPolygon ragged layout, ``geometries()`` as shapely objects."""

    def __init__(self, inner: _PowerCells):
        self._inner = inner
        self.site: np.ndarray = inner.site
        self.area: np.ndarray = inner.area
        self.centroid: np.ndarray = inner.centroid
        self.pieces: np.ndarray = inner.pieces

    def neighbours(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(offsets, sites, lengths)``: cell k's neighbours are
        ``sites[offsets[k]:offsets[k+1]]``, with the shared boundary lengths."""
        return self._inner.neighbours()

    def ragged(self) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """``(coords, offsets)`` for ``shapely.from_ragged_array(MULTIPOLYGON, ...)``."""
        return self._inner.ragged()

    def geometries(self) -> np.ndarray:
        """The cells as shapely MultiPolygons (needs shapely >= 2)."""
        import shapely

        coords, offsets = self.ragged()
        return shapely.from_ragged_array(shapely.GeometryType.MULTIPOLYGON, coords, offsets)

    def __len__(self) -> int:
        return len(self.site)

    def __repr__(self) -> str:
        return f"PowerCells({len(self)} cells)"


def power_cells(points: Any, weights: Any, domain: Any) -> PowerCells:
    """The power cells of weighted points restricted to a domain (exact topology)."""
    p = _points(points)
    return PowerCells(_powerpack.power_cells(p, _weights(weights, len(p)), as_domain(domain)))


def mic(domain: Any) -> tuple[float, float, float]:
    """The maximum inscribed circle ``(cx, cy, r)``, certified inside exactly."""
    return _powerpack.mic(as_domain(domain))


def straight_skeleton(domain: Any, weights: Sequence[float] | None = None) -> dict:
    """The straight skeleton (one speed per edge, in the input's edge order, if given) as
    the CLI's JSON export has it: nodes, arcs and faces."""
    w = None if weights is None else [float(x) for x in weights]
    return json.loads(_powerpack.straight_skeleton_json(as_domain(domain), w))
