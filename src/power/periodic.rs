//! The regular triangulation of weighted points on a torus (a periodic cell), the dual of
//! their periodic power diagram, built by the exact [`RegularTriangulation`] over the
//! 3 x 3 images of the sites.
//!
//! - **Images.** Site `s` at `(x, y)` has images `(x + i W, y + j H)`, `i, j` in
//!   `-1..=1`; each image coordinate must be a float (checked exactly, by an error-free
//!   sum), so the triangulation decides on the images themselves and never on rounded
//!   ones. Images are numbered `9 s + 3 (i + 1) + (j + 1)`: the symbolic perturbation
//!   ([`crate::predicates::perturbed`]) breaks ties by the order of the indices, which
//!   this numbering keeps under every translation by the period, so all copies of a
//!   degenerate configuration (a cocircular grid) are resolved the same way.
//! - **Torus triangles.** A triangle of the images is kept when its *anchor* (the vertex
//!   of smallest site, ties by smallest image shift) is an original site: each triangle
//!   of the torus is kept once, with the image shifts of its other vertices.
//! - **Enough images.** The 3 x 3 images decide a kept triangle only if no image further
//!   out could conflict with it. A float certificate checks this (the power circle of
//!   every kept triangle stays clear of the region beyond the images, with a relative
//!   margin of `1e-9`), and the Euler count of a torus (`2 V` triangles for `V` vertex
//!   sites) is checked exactly; either failing is [`PeriodicError::NotDetermined`]
//!   (too few sites for the cell, or very heavy ones). The certificate only refuses; it
//!   never changes a triangle.

use super::{power_center_approx, RegularTriangulation};
use crate::polygon::Period;
use crate::predicates::{domain::validate_weighted_points, InputError, WeightedPoint};

/// A vertex of a torus triangle: `site`'s image shifted by `(image.0 W, image.1 H)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PeriodicVertex {
    pub site: usize,
    pub image: (i8, i8),
}

/// Why a periodic triangulation could not be built.
#[derive(Debug, thiserror::Error)]
pub enum PeriodicError {
    #[error("{0}")]
    Input(#[from] InputError),
    #[error("site {index}: ({x}, {y}) is not in the periodic cell [0, {width}) x [0, {height})")]
    OutsideCell {
        index: usize,
        x: f64,
        y: f64,
        width: f64,
        height: f64,
    },
    #[error(
        "site {index}: its image one period away along {axis} is not a float (the sum \
         rounds), so the images would not be exact; put the sites on a coarser grid"
    )]
    InexactImage { index: usize, axis: &'static str },
    #[error(
        "the 3 x 3 images do not determine the triangulation of the torus ({0}): give more \
         sites, or lighter ones, for this cell"
    )]
    NotDetermined(String),
}

/// The regular triangulation of weighted sites on the torus of a periodic cell (module
/// documentation).
#[derive(Clone, Debug)]
pub struct PeriodicTriangulation {
    period: Period,
    sites: Vec<WeightedPoint>,
    triangles: Vec<[PeriodicVertex; 3]>,
    hidden: Vec<usize>,
}

/// The image shifts in index order: `(i, j)`, `i` then `j`, each in `-1..=1`.
const SHIFTS: [(i8, i8); 9] = [
    (-1, -1),
    (-1, 0),
    (-1, 1),
    (0, -1),
    (0, 0),
    (0, 1),
    (1, -1),
    (1, 0),
    (1, 1),
];
/// The index of shift `(0, 0)` in [`SHIFTS`].
const CENTRE: usize = 4;

/// `a + b` when it is exactly a float (Knuth's error-free two-sum has a zero error).
fn exact_sum(a: f64, b: f64) -> Option<f64> {
    let s = a + b;
    let bb = s - a;
    let err = (a - (s - bb)) + (b - bb);
    (s.is_finite() && err == 0.0).then_some(s)
}

impl PeriodicTriangulation {
    /// Triangulates `sites` (each in the half-open cell `[0, W) x [0, H)`) on the torus
    /// of `period`.
    ///
    /// # Errors
    /// [`PeriodicError`]: a value outside the input domain, a site outside the cell, an
    /// image that is not a float, or too few images to decide (module documentation).
    pub fn new(sites: &[WeightedPoint], period: Period) -> Result<Self, PeriodicError> {
        validate_weighted_points(sites)?;
        let (w, h) = (period.width, period.height);
        let mut tiled = Vec::with_capacity(9 * sites.len());
        for (index, p) in sites.iter().enumerate() {
            if !period.holds(&p.position()) {
                return Err(PeriodicError::OutsideCell {
                    index,
                    x: p.x,
                    y: p.y,
                    width: w,
                    height: h,
                });
            }
            for &(i, j) in &SHIFTS {
                let x = exact_sum(p.x, f64::from(i) * w)
                    .ok_or(PeriodicError::InexactImage { index, axis: "x" })?;
                let y = exact_sum(p.y, f64::from(j) * h)
                    .ok_or(PeriodicError::InexactImage { index, axis: "y" })?;
                tiled.push(WeightedPoint::new(x, y, p.w));
            }
        }
        let tri = RegularTriangulation::new(&tiled)?;
        if sites.is_empty() || tri.dimension() < 2 {
            return Err(PeriodicError::NotDetermined(
                "the images are collinear".into(),
            ));
        }
        let vertex = |t: usize| PeriodicVertex {
            site: t / 9,
            image: SHIFTS[t % 9],
        };
        let w_max = sites.iter().map(|p| p.w).fold(f64::NEG_INFINITY, f64::max);
        let mut triangles = Vec::new();
        for [a, b, c] in tri.triangle_iter() {
            let v = [vertex(a), vertex(b), vertex(c)];
            let anchor = v.iter().min().expect("three vertices");
            if anchor.image != (0, 0) {
                continue;
            }
            // Beyond the images: x < -W, x >= 2W, y < -H or y >= 2H.
            let q = power_center_approx(&tiled[a], &tiled[b], &tiled[c]);
            let pa = &tiled[a];
            let rho2 = (q.x - pa.x).powi(2) + (q.y - pa.y).powi(2) - pa.w;
            let out = (q.x + w).min(2.0 * w - q.x).min(q.y + h).min(2.0 * h - q.y);
            let clear = out > 0.0 && out * out - w_max > rho2 + 1e-9 * (rho2.abs() + out * out);
            if !clear {
                return Err(PeriodicError::NotDetermined(format!(
                    "the power circle of sites {}, {}, {} reaches past the images",
                    v[0].site, v[1].site, v[2].site
                )));
            }
            triangles.push(v);
        }
        let hidden: Vec<usize> = (0..sites.len())
            .filter(|&s| !tri.is_vertex(9 * s + CENTRE))
            .collect();
        let vertices = sites.len() - hidden.len();
        if triangles.len() != 2 * vertices {
            return Err(PeriodicError::NotDetermined(format!(
                "{} triangles for {vertices} vertices, a torus has twice as many",
                triangles.len()
            )));
        }
        Ok(PeriodicTriangulation {
            period,
            sites: sites.to_vec(),
            triangles,
            hidden,
        })
    }

    /// The period.
    pub fn period(&self) -> Period {
        self.period
    }

    /// The sites, as given.
    pub fn sites(&self) -> &[WeightedPoint] {
        &self.sites
    }

    /// The triangles of the torus, each once, counterclockwise as placed by the image
    /// shifts of its vertices (the first vertex is the anchor, at shift `(0, 0)`
    /// whenever the anchor is first in the stored order).
    pub fn triangles(&self) -> &[[PeriodicVertex; 3]] {
        &self.triangles
    }

    /// Sites with no cell (redundant in the power diagram), ascending.
    pub fn hidden(&self) -> &[usize] {
        &self.hidden
    }

    /// The power-diagram neighbours of `site` on the torus: `(other site, its image
    /// shift relative to site)`, sorted, each once.
    pub fn neighbours(&self, site: usize) -> Vec<PeriodicVertex> {
        let mut out = Vec::new();
        for t in &self.triangles {
            for k in 0..3 {
                if t[k].site != site {
                    continue;
                }
                let base = t[k].image;
                for other in [t[(k + 1) % 3], t[(k + 2) % 3]] {
                    out.push(PeriodicVertex {
                        site: other.site,
                        image: (other.image.0 - base.0, other.image.1 - base.1),
                    });
                }
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }
}
