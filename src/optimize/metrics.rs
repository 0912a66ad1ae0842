//! The metrics of a packing, as DESIGN.md ("Metrics") defines them, and the per-iteration
//! history row of an optimizer run.
//!
//! Counts (`overlaps`, `outside`, `invalid`) come from the exact checks of
//! [`Packing::violations`]; everything else is a float construction.

use super::packing::{Packing, PackingError};
use super::psd::{Basis, Psd};
use crate::polygon::Domain;

/// The metrics of one packing against its domain and PSD.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Metrics {
    /// Number of particles.
    pub count: usize,
    /// `phi = 1 - sum(pi r^2) / area(domain)` (paper eq. 1).
    pub porosity: f64,
    /// Per-particle size error `sqrt(mean(((r - t) / t)^2))`, `t` the target radius;
    /// 0 for no particles.
    pub rmspe: f64,
    /// The basis of the PSD's fractions, the one [`Metrics::bin_rmspe`] is on.
    pub psd_basis: Basis,
    /// The fraction of particles (by count) in each bin of [`Psd::bins`], in order.
    pub bin_fractions: Vec<f64>,
    /// The fraction of the mass (`r^2` per unit thickness) in each bin, in order.
    pub bin_mass_fractions: Vec<f64>,
    /// RMSPE of the bin fractions on the PSD's own basis ([`Metrics::bin_fractions`]
    /// by count, [`Metrics::bin_mass_fractions`] by mass) against the PSD's fractions:
    /// `sqrt(mean_k(((f_k - p_k) / p_k)^2))`; 1 for no particles.
    pub bin_rmspe: f64,
    /// The largest `|f_k - p_k|` over the bins, on the PSD's own basis (absolute, in
    /// fraction points); 1 for no particles.
    pub bin_max_error: f64,
    /// Kolmogorov-Smirnov distance `sup |F_n(r) - F(r)|` between the radii's empirical
    /// CDF and the PSD's; 1 for no particles.
    pub ks: f64,
    /// Pairs failing the exact non-overlap test.
    pub overlaps: usize,
    /// Largest `(ri + rj - d) / min(ri, rj)` over the overlapping pairs (0 if none).
    pub max_relative_overlap: f64,
    /// Discs failing the exact domain test (centre not strictly inside, or crossing
    /// the boundary).
    pub outside: usize,
    /// Particles with an invalid value (non-finite, non-positive radius, ...).
    pub invalid: usize,
    /// Fraction of discs whose radius is below the PSD's minimum radius.
    pub smallest_over_min: f64,
    /// Mean radius.
    pub mean_radius: f64,
}

/// RMSPE of bin fractions against the bins' probabilities (see [`Metrics::bin_rmspe`]).
pub(crate) fn bin_rmspe(fractions: &[f64], probs: &[f64]) -> f64 {
    let s: f64 = fractions
        .iter()
        .zip(probs)
        .map(|(f, p)| {
            let e = (f - p) / p;
            e * e
        })
        .sum();
    (s / probs.len() as f64).sqrt()
}

/// Computes every [`Metrics`] field (see each field's documentation).
pub fn measure(packing: &Packing, domain: &Domain, psd: &Psd) -> Metrics {
    let ps = &packing.particles;
    let n = ps.len();
    let violations = packing.violations(domain);
    let (mut overlaps, mut outside, mut invalid) = (0, 0, 0);
    let mut max_relative_overlap: f64 = 0.0;
    for e in &violations {
        match *e {
            PackingError::Overlap { first, second } => {
                overlaps += 1;
                let (a, b) = (&ps[first], &ps[second]);
                let d = (a.x - b.x).hypot(a.y - b.y);
                let rel = (a.r + b.r - d) / a.r.min(b.r);
                max_relative_overlap = max_relative_overlap.max(rel.max(0.0));
            }
            PackingError::OverlapAcrossSeam {
                first,
                second,
                image_x,
                image_y,
            } => {
                overlaps += 1;
                let (a, b) = (&ps[first], &ps[second]);
                let p = domain.period().map_or((0.0, 0.0), |p| (p.width, p.height));
                let d = (a.x - b.x - f64::from(image_x) * p.0)
                    .hypot(a.y - b.y - f64::from(image_y) * p.1);
                let rel = (a.r + b.r - d) / a.r.min(b.r);
                max_relative_overlap = max_relative_overlap.max(rel.max(0.0));
            }
            PackingError::CentreNotInside { .. } | PackingError::Protrudes { .. } => {
                outside += 1;
            }
            PackingError::InvalidValue { .. } => invalid += 1,
        }
    }
    let radii = packing.radii();
    let porosity = 1.0 - packing.disc_area() / domain.area();
    let rmspe = if n == 0 {
        0.0
    } else {
        let s: f64 = ps
            .iter()
            .map(|p| {
                let e = (p.r - p.target_r) / p.target_r;
                e * e
            })
            .sum();
        (s / n as f64).sqrt()
    };
    let bin_fractions = psd.bin_fractions(&radii);
    let bin_mass_fractions = psd.bin_fractions_in(&radii, Basis::Mass);
    let (own, probs) = match psd.basis() {
        Basis::Count => (&bin_fractions, psd.bin_probabilities()),
        Basis::Mass => (&bin_mass_fractions, psd.bin_probabilities_in(Basis::Mass)),
    };
    let (bin_rmspe, bin_max_error) = if n == 0 {
        (1.0, 1.0)
    } else {
        let max = own
            .iter()
            .zip(&probs)
            .map(|(f, p)| (f - p).abs())
            .fold(0.0, f64::max);
        (bin_rmspe(own, &probs), max)
    };
    let min_r = psd.min_radius();
    let smallest_over_min = if n == 0 {
        0.0
    } else {
        radii.iter().filter(|&&r| r < min_r).count() as f64 / n as f64
    };
    let mean_radius = if n == 0 {
        0.0
    } else {
        radii.iter().sum::<f64>() / n as f64
    };
    Metrics {
        count: n,
        porosity,
        rmspe,
        psd_basis: psd.basis(),
        bin_rmspe,
        bin_max_error,
        bin_fractions,
        bin_mass_fractions,
        ks: ks_distance(&radii, psd),
        overlaps,
        max_relative_overlap,
        outside,
        invalid,
        smallest_over_min,
        mean_radius,
    }
}

/// The Kolmogorov-Smirnov distance `sup_r |F_n(r) - F(r)|` between the empirical CDF
/// of `radii` and the PSD's CDF; 1 for no radii. Exact for the step function: the
/// supremum is reached at a sample value, from the left or the right, so both one-sided
/// limits are compared at every distinct radius. NaN radii are ignored.
pub fn ks_distance(radii: &[f64], psd: &Psd) -> f64 {
    let mut r: Vec<f64> = radii.iter().copied().filter(|v| !v.is_nan()).collect();
    if r.is_empty() {
        return 1.0;
    }
    r.sort_by(f64::total_cmp);
    let n = r.len() as f64;
    let mut d: f64 = 0.0;
    let mut i = 0;
    while i < r.len() {
        let v = r[i];
        let mut j = i;
        while j < r.len() && r[j] == v {
            j += 1;
        }
        let below = i as f64 / n; // F_n(v-)
        let at = j as f64 / n; // F_n(v)
        d = d
            .max((below - psd.cdf_left(v)).abs())
            .max((at - psd.cdf(v)).abs());
        i = j;
    }
    d
}

/// Porosity split by depth below the domain boundary: the band of points closer than
/// `depth` to the boundary (where discs meet the wall and cannot tile) and the bulk
/// beyond it. An estimate from a regular grid of sample points.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct DepthPorosity {
    pub depth: f64,
    /// Fraction of the domain's area in the band.
    pub band_fraction: f64,
    /// Porosity of the band.
    pub band: f64,
    /// Porosity of the bulk (NaN when no sample lies that deep).
    pub bulk: f64,
}

/// Estimates [`DepthPorosity`] from about `samples` grid points over the domain's
/// bounding box: each point inside the domain counts as covered when it lies in some
/// disc. Float constructions throughout; linear in the domain's edges per point.
pub fn porosity_by_depth_estimate(
    packing: &Packing,
    domain: &Domain,
    depth: f64,
    samples: usize,
) -> DepthPorosity {
    // [points, covered] in the band and in the bulk.
    let mut count = [[0usize; 2]; 2];
    for_each_sample(packing, domain, samples, |q, inside, covered| {
        if inside {
            let k = usize::from(domain.distance_to_boundary_approx(&q) >= depth);
            count[k][0] += 1;
            count[k][1] += usize::from(covered);
        }
    });
    let porosity = |[n, c]: [usize; 2]| {
        if n == 0 {
            f64::NAN
        } else {
            1.0 - c as f64 / n as f64
        }
    };
    let total = (count[0][0] + count[1][0]).max(1) as f64;
    DepthPorosity {
        depth,
        band_fraction: count[0][0] as f64 / total,
        band: porosity(count[0]),
        bulk: porosity(count[1]),
    }
}

/// How evenly the solid is spread: the porosity of square windows of side `window`
/// tiling the domain's bounding box, over the windows that lie wholly inside the domain
/// (every sample point of the window inside), so the wall's looser band does not count.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct WindowPorosity {
    pub window: f64,
    /// Windows wholly inside the domain.
    pub windows: usize,
    pub mean: f64,
    /// Standard deviation of the windows' porosities (NaN for no window).
    pub spread: f64,
    pub min: f64,
    pub max: f64,
}

/// Estimates [`WindowPorosity`] from about `samples` grid points over the bounding box
/// (as [`porosity_by_depth_estimate`] does). A window spanning a few dozen discs
/// shows a packing dense in one part and loose in another as a large spread.
pub fn window_porosity_estimate(
    packing: &Packing,
    domain: &Domain,
    window: f64,
    samples: usize,
) -> WindowPorosity {
    let (lo, hi) = domain.bbox();
    let cols = ((hi.x - lo.x) / window).ceil().max(1.0) as usize;
    let rows = ((hi.y - lo.y) / window).ceil().max(1.0) as usize;
    // Per window: [points, covered, points outside the domain].
    let mut tally = vec![[0usize; 3]; cols * rows];
    for_each_sample(packing, domain, samples, |q, inside, covered| {
        let cx = (((q.x - lo.x) / window) as usize).min(cols - 1);
        let cy = (((q.y - lo.y) / window) as usize).min(rows - 1);
        let t = &mut tally[cy * cols + cx];
        if inside {
            t[0] += 1;
            t[1] += usize::from(covered);
        } else {
            t[2] += 1;
        }
    });
    let p: Vec<f64> = tally
        .iter()
        .filter(|t| t[2] == 0 && t[0] > 0)
        .map(|t| 1.0 - t[1] as f64 / t[0] as f64)
        .collect();
    let n = p.len() as f64;
    let mean = p.iter().sum::<f64>() / n;
    let spread = (p.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
    WindowPorosity {
        window,
        windows: p.len(),
        mean,
        spread,
        min: p.iter().copied().fold(f64::INFINITY, f64::min),
        max: p.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    }
}

/// Calls `visit(point, inside the domain, covered by a disc)` for each point of a regular
/// grid of about `samples` points over the domain's bounding box (the covered flag is
/// false outside the domain).
fn for_each_sample(
    packing: &Packing,
    domain: &Domain,
    samples: usize,
    mut visit: impl FnMut(crate::predicates::Point2, bool, bool),
) {
    let ps = &packing.particles;
    let (lo, hi) = domain.bbox();
    let (w, h) = (hi.x - lo.x, hi.y - lo.y);
    let step = (w * h / samples.max(1) as f64).sqrt();
    let r_max = ps.iter().map(|p| p.r).fold(0.0, f64::max);
    // Discs hashed by cell; a cell is at least the largest diameter wide, so a point's
    // covering disc has its centre in the point's cell or a neighbouring one.
    let cell = (2.0 * r_max).max(step);
    let (cols, rows) = (
        (w / cell).ceil().max(1.0) as usize,
        (h / cell).ceil().max(1.0) as usize,
    );
    let cell_of = |x: f64, y: f64| {
        let cx = (((x - lo.x) / cell) as usize).min(cols - 1);
        let cy = (((y - lo.y) / cell) as usize).min(rows - 1);
        (cx, cy)
    };
    let mut buckets: Vec<Vec<usize>> = vec![Vec::new(); cols * rows];
    for (i, p) in ps.iter().enumerate() {
        let (cx, cy) = cell_of(p.x, p.y);
        buckets[cy * cols + cx].push(i);
    }
    let covered = |x: f64, y: f64| {
        let (cx, cy) = cell_of(x, y);
        (cy.saturating_sub(1)..=(cy + 1).min(rows - 1)).any(|gy| {
            (cx.saturating_sub(1)..=(cx + 1).min(cols - 1)).any(|gx| {
                buckets[gy * cols + gx].iter().any(|&i| {
                    let p = &ps[i];
                    (x - p.x).powi(2) + (y - p.y).powi(2) < p.r * p.r
                })
            })
        })
    };
    let (nx, ny) = ((w / step).ceil() as usize, (h / step).ceil() as usize);
    for iy in 0..ny {
        for ix in 0..nx {
            let q = crate::predicates::Point2::new(
                lo.x + (ix as f64 + 0.5) * step,
                lo.y + (iy as f64 + 0.5) * step,
            );
            if domain.contains(&q) != crate::polygon::Containment::Inside {
                visit(q, false, false);
                continue;
            }
            visit(q, true, covered(q.x, q.y));
        }
    }
}

/// One row of an optimizer's history (for `history_csv` / `history_svg` in
/// `crate::io::plots`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HistoryRow {
    pub iteration: usize,
    pub porosity: f64,
    pub loss: f64,
    pub particles: usize,
    /// Sites appended in this iteration (the paper's dynamic appending; 0 elsewhere).
    #[serde(default)]
    pub appended: usize,
}
