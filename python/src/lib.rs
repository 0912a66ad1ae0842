//! `powerpack._powerpack`: the Rust side of the Python package. Every function calls the
//! same library function the CLI calls; this file only converts arrays and errors. The
//! pure-Python layer (`powerpack/__init__.py`) turns shapely geometries, GeoJSON, WKT,
//! paths and names into a [`PyDomain`] first.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use powerpack::io::export::Format;
use powerpack::optimize::sampler::{Method, Start};
use powerpack::predicates::{Point2, WeightedPoint};
use powerpack::{Domain, Psd, SampleOptions};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::ops::ControlFlow;
use std::sync::Mutex;

create_exception!(
    _powerpack,
    InputError,
    PyValueError,
    "Bad input: the message is the typed Rust error's (NaN, a self-intersecting polygon, \
     a bad size distribution, mismatched array lengths, ...)."
);

/// Any library error as an [`InputError`] with its message.
fn input_error(e: impl std::fmt::Display) -> PyErr {
    InputError::new_err(e.to_string())
}

/// The array as an (N, 2) view, or an [`InputError`] naming its shape.
fn pairs<'a>(
    name: &str,
    a: &'a PyReadonlyArray2<'_, f64>,
) -> PyResult<numpy::ndarray::ArrayView2<'a, f64>> {
    let v = a.as_array();
    if v.ncols() != 2 {
        return Err(InputError::new_err(format!(
            "{name} must have shape (N, 2), got ({}, {})",
            v.nrows(),
            v.ncols()
        )));
    }
    Ok(v)
}

/// An (N, 2) float array as points, or an [`InputError`] naming the shape.
fn points_of(name: &str, a: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<Point2>> {
    Ok(pairs(name, a)?
        .rows()
        .into_iter()
        .map(|r| Point2::new(r[0], r[1]))
        .collect())
}

/// Points (N, 2) and weights (N,) (or none: zero weights) as weighted points.
fn weighted_points(
    points: &PyReadonlyArray2<'_, f64>,
    weights: Option<&PyReadonlyArray1<'_, f64>>,
) -> PyResult<Vec<WeightedPoint>> {
    let v = pairs("points", points)?;
    let n = v.nrows();
    let w = weights.map(|w| w.as_array());
    if let Some(w) = &w {
        if w.len() != n {
            return Err(InputError::new_err(format!(
                "points and weights differ in length: {n} points, {} weights",
                w.len()
            )));
        }
    }
    // One pass, one allocation: the build takes the vector as it is. Contiguous arrays
    // (the usual case) are read as slices.
    let ws = w.as_ref().and_then(|w| w.as_slice());
    if let (Some(xy), true) = (v.as_slice(), w.is_none() || ws.is_some()) {
        let mut out = Vec::with_capacity(n);
        for (i, p) in xy.chunks_exact(2).enumerate() {
            out.push(WeightedPoint::new(p[0], p[1], ws.map_or(0.0, |ws| ws[i])));
        }
        return Ok(out);
    }
    Ok((0..n)
        .map(|i| WeightedPoint::new(v[[i, 0]], v[[i, 1]], w.as_ref().map_or(0.0, |w| w[i])))
        .collect())
}

fn array2<'py, T: numpy::Element>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    flat: Vec<T>,
) -> Bound<'py, PyArray2<T>> {
    Array2::from_shape_vec((rows, cols), flat)
        .expect("the length is rows times cols")
        .into_pyarray(py)
}

fn points_array<'py>(py: Python<'py>, pts: &[Point2]) -> Bound<'py, PyArray2<f64>> {
    array2(
        py,
        pts.len(),
        2,
        pts.iter().flat_map(|p| [p.x, p.y]).collect(),
    )
}

/// A validated polygon with holes (outer ring counterclockwise, holes clockwise).
#[pyclass(name = "Domain", module = "powerpack._powerpack", frozen)]
struct PyDomain(Domain);

#[pymethods]
impl PyDomain {
    /// From an exterior ring (M, 2) and hole rings; a closing vertex equal to the first
    /// is dropped.
    #[staticmethod]
    #[pyo3(signature = (exterior, holes=Vec::new()))]
    fn from_rings(
        exterior: PyReadonlyArray2<'_, f64>,
        holes: Vec<PyReadonlyArray2<'_, f64>>,
    ) -> PyResult<Self> {
        let open = |mut ring: Vec<Point2>| {
            if ring.len() > 1 && ring.first() == ring.last() {
                ring.pop();
            }
            ring
        };
        let outer = open(points_of("exterior", &exterior)?);
        let holes = holes
            .iter()
            .map(|h| points_of("hole", h).map(open))
            .collect::<PyResult<Vec<_>>>()?;
        Domain::new(outer, holes).map(PyDomain).map_err(input_error)
    }

    /// From text in any format the CLI reads (shape JSON, GeoJSON, WKT, SVG, ASCII DXF).
    #[staticmethod]
    fn parse(text: &str) -> PyResult<Self> {
        Domain::parse(text).map(PyDomain).map_err(input_error)
    }

    /// From a file in any format the CLI reads.
    #[staticmethod]
    fn from_file(path: std::path::PathBuf) -> PyResult<Self> {
        Domain::from_file(&path).map(PyDomain).map_err(input_error)
    }

    /// One of the embedded shapes (`powerpack.shapes()`).
    #[staticmethod]
    fn embedded(name: &str) -> PyResult<Self> {
        Domain::embedded(name).map(PyDomain).map_err(input_error)
    }

    #[getter]
    fn area(&self) -> f64 {
        self.0.area()
    }

    #[getter]
    fn name(&self) -> Option<String> {
        self.0.name().map(str::to_string)
    }

    /// The outer ring (M, 2), counterclockwise, not closed.
    #[getter]
    fn exterior<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points_array(py, self.0.outer())
    }

    /// The hole rings, each (M, 2), clockwise, not closed.
    #[getter]
    fn holes<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyArray2<f64>>> {
        self.0.holes().iter().map(|h| points_array(py, h)).collect()
    }

    /// `(xmin, ymin, xmax, ymax)`.
    #[getter]
    fn bounds(&self) -> (f64, f64, f64, f64) {
        let (lo, hi) = self.0.bbox();
        (lo.x, lo.y, hi.x, hi.y)
    }

    fn __repr__(&self) -> String {
        format!(
            "Domain({}area={}, holes={})",
            self.0
                .name()
                .map_or(String::new(), |n| format!("name={n:?}, ")),
            self.0.area(),
            self.0.holes().len()
        )
    }
}

/// The names of the embedded shapes.
#[pyfunction]
fn shapes() -> Vec<&'static str> {
    powerpack::polygon::embedded_names().to_vec()
}

/// A PSD argument: a file, a spec or a preset, on `basis` when given (`"count"` or
/// `"mass"`; `None`: count unless a file's `basis` field says mass).
fn parse_psd(psd: &str, basis: Option<&str>) -> PyResult<Psd> {
    let basis = basis
        .map(str::parse::<powerpack::optimize::Basis>)
        .transpose()
        .map_err(input_error)?;
    Psd::from_arg(psd, basis).map_err(input_error)
}

/// A packing: discs that never overlap and stay inside the domain (checked exactly).
#[pyclass(name = "Packing", module = "powerpack._powerpack", frozen)]
struct PyPacking {
    packing: powerpack::Packing,
    domain: Domain,
    metrics: String,
    history: Vec<powerpack::optimize::HistoryRow>,
    iterations: usize,
}

#[pymethods]
impl PyPacking {
    /// Disc centres (N, 2).
    #[getter]
    fn centers<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let p = &self.packing.particles;
        array2(py, p.len(), 2, p.iter().flat_map(|d| [d.x, d.y]).collect())
    }

    /// Disc radii (N,).
    #[getter]
    fn radii<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let r: Vec<f64> = self.packing.particles.iter().map(|d| d.r).collect();
        r.into_pyarray(py)
    }

    /// The radius each disc was aimed at (N,).
    #[getter]
    fn target_radii<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let r: Vec<f64> = self.packing.particles.iter().map(|d| d.target_r).collect();
        r.into_pyarray(py)
    }

    /// The metrics as JSON text (the Python layer makes it a dict).
    #[getter]
    fn metrics_json(&self) -> &str {
        &self.metrics
    }

    /// Iterations of the optimizer (0 for the baselines).
    #[getter]
    fn iterations(&self) -> usize {
        self.iterations
    }

    /// The history as (iterations, 5): iteration, porosity, loss, particles, appended.
    #[getter]
    fn history<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let flat = self
            .history
            .iter()
            .flat_map(|h| {
                [
                    h.iteration as f64,
                    h.porosity,
                    h.loss,
                    h.particles as f64,
                    h.appended as f64,
                ]
            })
            .collect();
        array2(py, self.history.len(), 5, flat)
    }

    #[getter]
    fn domain(&self) -> PyDomain {
        PyDomain(self.domain.clone())
    }

    /// Writes the packing for a simulator (liggghts, yade, vtk, csv, json) into the folder
    /// `path`, lengths times `scale`; returns the files written.
    #[pyo3(signature = (format, path, scale=1.0))]
    fn export(&self, format: &str, path: std::path::PathBuf, scale: f64) -> PyResult<Vec<String>> {
        let f: Format = format.parse().map_err(input_error)?;
        let files = powerpack::io::export::export(&self.packing, f, scale).map_err(input_error)?;
        std::fs::create_dir_all(&path)
            .map_err(|e| input_error(format!("{}: {e}", path.display())))?;
        let mut written = Vec::new();
        for (name, text) in files {
            let file = path.join(name);
            std::fs::write(&file, text)
                .map_err(|e| input_error(format!("{}: {e}", file.display())))?;
            written.push(file.display().to_string());
        }
        Ok(written)
    }

    /// The exact check again: no overlap, every disc inside.
    fn validate(&self) -> PyResult<()> {
        self.packing.validate(&self.domain).map_err(input_error)
    }

    fn _repr_svg_(&self) -> String {
        powerpack::io::plots::packing_svg(&self.domain, &self.packing)
    }

    fn __len__(&self) -> usize {
        self.packing.particles.len()
    }

    fn __repr__(&self) -> String {
        format!("Packing({} discs)", self.packing.particles.len())
    }
}

/// Samples discs in `domain` (see `powerpack.sample`).
#[pyfunction]
#[pyo3(signature = (domain, psd, method, start, seed, iterations, initial, attempts, thorough, run_frozen, progress, psd_basis=None, porosity=None, count=None, max_particles=None))]
#[allow(clippy::too_many_arguments)]
fn sample(
    py: Python<'_>,
    domain: PyRef<'_, PyDomain>,
    psd: &str,
    method: &str,
    start: &str,
    seed: u64,
    iterations: Option<usize>,
    initial: Option<usize>,
    attempts: Option<usize>,
    thorough: bool,
    run_frozen: bool,
    progress: bool,
    psd_basis: Option<&str>,
    porosity: Option<f64>,
    count: Option<usize>,
    max_particles: Option<usize>,
) -> PyResult<PyPacking> {
    let psd = parse_psd(psd, psd_basis)?;
    let domain = domain.0.clone();
    if let Some(b) = powerpack::baselines::Baseline::from_name(method) {
        if porosity.is_some() || count.is_some() {
            return Err(InputError::new_err(format!(
                "porosity and count apply to method ours or paper, not the baseline `{method}`"
            )));
        }
        let options = powerpack::baselines::BaselineOptions::default().with_seed(seed);
        let r = py
            .detach(|| powerpack::baselines::run(b, &domain, &psd, &options))
            .map_err(input_error)?;
        return Ok(PyPacking {
            metrics: serde_json::to_string(&r.metrics).expect("metrics are JSON"),
            packing: r.packing,
            domain,
            history: Vec::new(),
            iterations: 0,
        });
    }
    let method = match method {
        "ours" => Method::Ours,
        "paper" => Method::Paper,
        other => {
            return Err(InputError::new_err(format!(
                "unknown method `{other}`: use ours, paper, poisson, sph or front"
            )))
        }
    };
    let start = match start {
        "front" => Start::Front,
        "diagram" => Start::Diagram,
        other => {
            return Err(InputError::new_err(format!(
                "unknown start `{other}`: use front or diagram"
            )))
        }
    };
    let mut options = SampleOptions::default()
        .with_method(method)
        .with_start(start)
        .with_seed(seed)
        .with_initial(initial)
        .with_stop_when_frozen(!run_frozen)
        .with_thorough(thorough)
        .with_iterations_or_method_default(iterations)
        .with_target_porosity(porosity)
        .with_target_count(count);
    if let Some(limit) = max_particles {
        options = options.with_max_particles(limit);
    }
    if let Some(k) = attempts {
        options.attempts = k;
    }
    // Ctrl-C: the observer asks Python for pending signals at every event and stops the
    // run on one; the signal's exception is raised after.
    let interrupt: std::sync::Arc<Mutex<Option<PyErr>>> = Default::default();
    let bar = if progress {
        let b = indicatif::ProgressBar::new(options.iterations as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{spinner} {pos} {msg}")
                .expect("a valid template"),
        );
        Some(b)
    } else {
        None
    };
    {
        let (interrupt, bar) = (interrupt.clone(), bar.clone());
        options = options.with_observer(move |p| {
            if let Some(b) = &bar {
                match p {
                    powerpack::Progress::Iteration(row) => {
                        b.set_position(row.iteration as u64);
                        b.set_message(format!(
                            "iterations  porosity {:.4}  particles {}",
                            row.porosity, row.particles
                        ));
                    }
                    powerpack::Progress::Stage(s) => {
                        b.set_message(s.to_string());
                        b.tick();
                    }
                    powerpack::Progress::Steps { .. } => b.tick(),
                }
            }
            match Python::attach(|py| py.check_signals()) {
                Ok(()) => ControlFlow::Continue(()),
                Err(e) => {
                    *interrupt.lock().expect("not poisoned") = Some(e);
                    ControlFlow::Break(())
                }
            }
        });
    }
    let result = py.detach(|| powerpack::sample(&domain, &psd, &options));
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let r = match result {
        Ok(r) => r,
        Err(powerpack::SampleError::Cancelled) => {
            return Err(interrupt
                .lock()
                .expect("not poisoned")
                .take()
                .unwrap_or_else(|| input_error("the run was stopped")))
        }
        Err(e) => return Err(input_error(e)),
    };
    Ok(PyPacking {
        metrics: serde_json::to_string(&r.metrics).expect("metrics are JSON"),
        packing: r.packing,
        domain,
        history: r.history,
        iterations: r.iterations,
    })
}

/// The regular triangulation of weighted points.
#[pyclass(name = "RegularTriangulation", module = "powerpack._powerpack", frozen)]
struct PyTriangulation {
    /// Made once, after the build: no copy per access.
    faces: Py<PyArray2<i64>>,
    face_count: usize,
    vertices: Vec<i64>,
    hidden: Vec<i64>,
    dimension: i32,
}

#[pymethods]
impl PyTriangulation {
    /// Triangles (F, 3) as input indices, counterclockwise (in the build's order; sort
    /// them for the CLI's canonical order).
    #[getter]
    fn faces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        self.faces.bind(py).clone()
    }

    /// Input indices of the vertices (K,), ascending.
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        self.vertices.clone().into_pyarray(py)
    }

    /// Input indices of hidden sites and duplicates (H,), ascending.
    #[getter]
    fn hidden<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        self.hidden.clone().into_pyarray(py)
    }

    /// 2, 1 (collinear vertices), 0 (one vertex) or -1 (no points).
    #[getter]
    fn dimension(&self) -> i32 {
        self.dimension
    }

    fn __repr__(&self) -> String {
        format!(
            "RegularTriangulation({} faces, {} vertices, {} hidden, dimension {})",
            self.face_count,
            self.vertices.len(),
            self.hidden.len(),
            self.dimension
        )
    }
}

/// Builds the regular triangulation with the GIL released.
#[pyfunction]
#[pyo3(signature = (points, weights=None))]
fn regular_triangulation(
    py: Python<'_>,
    points: PyReadonlyArray2<'_, f64>,
    weights: Option<PyReadonlyArray1<'_, f64>>,
) -> PyResult<PyTriangulation> {
    let sites = weighted_points(&points, weights.as_ref())?;
    let (flat, vertices, hidden, dimension) = py
        .detach(move || {
            let t =
                powerpack::RegularTriangulation::from_points(sites).map_err(|e| e.to_string())?;
            let as_i64 = |v: Vec<usize>| v.into_iter().map(|i| i as i64).collect::<Vec<_>>();
            let mut flat: Vec<i64> = Vec::with_capacity(3 * t.num_triangles());
            for [a, b, c] in t.triangle_iter() {
                flat.extend_from_slice(&[a as i64, b as i64, c as i64]);
            }
            Ok((
                flat,
                as_i64(t.vertices()),
                as_i64(t.hidden()),
                t.dimension(),
            ))
        })
        .map_err(|e: String| InputError::new_err(e))?;
    let face_count = flat.len() / 3;
    Ok(PyTriangulation {
        faces: array2(py, face_count, 3, flat).unbind(),
        face_count,
        vertices,
        hidden,
        dimension,
    })
}

/// Neighbours in CSR form: offsets, sites, shared lengths.
type Csr<'py> = (
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyArray1<f64>>,
);

/// Shapely's ragged MultiPolygon layout: coordinates, then ring, polygon and
/// multipolygon offsets.
type Ragged<'py> = (
    Bound<'py, PyArray2<f64>>,
    (
        Bound<'py, PyArray1<i64>>,
        Bound<'py, PyArray1<i64>>,
        Bound<'py, PyArray1<i64>>,
    ),
);

/// The power cells of weighted points restricted to a domain: the non-empty ones.
#[pyclass(name = "PowerCells", module = "powerpack._powerpack", frozen)]
struct PyCells {
    cells: Vec<powerpack::power::RestrictedCell>,
}

#[pymethods]
impl PyCells {
    /// The site (input index) of each cell (C,).
    #[getter]
    fn site<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let v: Vec<i64> = self.cells.iter().map(|c| c.site as i64).collect();
        v.into_pyarray(py)
    }

    /// Each cell's area inside the domain (C,).
    #[getter]
    fn area<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = self.cells.iter().map(|c| c.area).collect();
        v.into_pyarray(py)
    }

    /// Each cell's centroid (C, 2).
    #[getter]
    fn centroid<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let pts: Vec<Point2> = self.cells.iter().map(|c| c.centroid_approx).collect();
        points_array(py, &pts)
    }

    /// The number of pieces of each cell (C,).
    #[getter]
    fn pieces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let v: Vec<i64> = self.cells.iter().map(|c| c.pieces as i64).collect();
        v.into_pyarray(py)
    }

    /// The neighbours in CSR form: `(offsets (C + 1,), sites (E,), shared lengths (E,))`;
    /// cell `k`'s neighbours are `sites[offsets[k]:offsets[k + 1]]`.
    fn neighbours<'py>(&self, py: Python<'py>) -> Csr<'py> {
        let mut offsets = vec![0i64];
        let (mut sites, mut lengths) = (Vec::new(), Vec::new());
        for c in &self.cells {
            for &(j, l) in &c.neighbours {
                sites.push(j as i64);
                lengths.push(l);
            }
            offsets.push(sites.len() as i64);
        }
        (
            offsets.into_pyarray(py),
            sites.into_pyarray(py),
            lengths.into_pyarray(py),
        )
    }

    /// Shapely's ragged layout of MultiPolygons, one per cell: `(coords (P, 2),
    /// (ring_offsets, polygon_offsets, multipolygon_offsets))`, rings closed, for
    /// `shapely.from_ragged_array(shapely.GeometryType.MULTIPOLYGON, coords, offsets)`.
    fn ragged<'py>(&self, py: Python<'py>) -> Ragged<'py> {
        let mut coords: Vec<f64> = Vec::new();
        let (mut rings, mut polygons, mut multis) = (vec![0i64], vec![0i64], vec![0i64]);
        for c in &self.cells {
            for (outer, holes) in c.polygons_approx() {
                for ring in std::iter::once(&outer).chain(holes.iter()) {
                    for p in ring.iter().chain(ring.first()) {
                        coords.extend([p.x, p.y]);
                    }
                    rings.push((coords.len() / 2) as i64);
                }
                polygons.push((rings.len() - 1) as i64);
            }
            multis.push((polygons.len() - 1) as i64);
        }
        let n = coords.len() / 2;
        (
            array2(py, n, 2, coords),
            (
                rings.into_pyarray(py),
                polygons.into_pyarray(py),
                multis.into_pyarray(py),
            ),
        )
    }

    fn __len__(&self) -> usize {
        self.cells.len()
    }
}

/// The power cells of `points` with `weights` restricted to `domain` (the triangulation is
/// checked exactly first), with the GIL released.
#[pyfunction]
#[pyo3(signature = (points, weights, domain))]
fn power_cells(
    py: Python<'_>,
    points: PyReadonlyArray2<'_, f64>,
    weights: Option<PyReadonlyArray1<'_, f64>>,
    domain: PyRef<'_, PyDomain>,
) -> PyResult<PyCells> {
    let sites = weighted_points(&points, weights.as_ref())?;
    let domain = domain.0.clone();
    py.detach(move || {
        let t = powerpack::RegularTriangulation::from_points(sites).map_err(|e| e.to_string())?;
        t.validate().map_err(|e| e.to_string())?;
        let d = t.restricted_to(&domain);
        Ok(PyCells {
            cells: d.cells.into_iter().flatten().collect(),
        })
    })
    .map_err(|e: String| InputError::new_err(e))
}

/// The maximum inscribed circle `(cx, cy, r)`, certified inside exactly.
#[pyfunction]
fn mic(domain: PyRef<'_, PyDomain>) -> PyResult<(f64, f64, f64)> {
    let d = &domain.0;
    let c = powerpack::skeleton::polygon_mic(d.outer(), d.holes()).map_err(input_error)?;
    Ok((c.center_approx.x, c.center_approx.y, c.radius))
}

/// The straight skeleton as the CLI's JSON export has it (text).
#[pyfunction]
#[pyo3(signature = (domain, weights=None))]
fn straight_skeleton_json(
    domain: PyRef<'_, PyDomain>,
    weights: Option<Vec<f64>>,
) -> PyResult<String> {
    let d = &domain.0;
    let (s, w) = powerpack::skeleton::of_domain(d, weights.as_deref()).map_err(input_error)?;
    s.validate().map_err(input_error)?;
    Ok(powerpack::io::skeleton_json::to_json(d, &s, &w))
}

#[pymodule]
fn _powerpack(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add_class::<PyDomain>()?;
    m.add_class::<PyPacking>()?;
    m.add_class::<PyTriangulation>()?;
    m.add_class::<PyCells>()?;
    m.add_function(wrap_pyfunction!(shapes, m)?)?;
    m.add_function(wrap_pyfunction!(sample, m)?)?;
    m.add_function(wrap_pyfunction!(regular_triangulation, m)?)?;
    m.add_function(wrap_pyfunction!(power_cells, m)?)?;
    m.add_function(wrap_pyfunction!(mic, m)?)?;
    m.add_function(wrap_pyfunction!(straight_skeleton_json, m)?)?;
    Ok(())
}
