//! The metrics of a packing, as DESIGN.md ("Metrics") defines them, and the per-iteration
//! history row of an optimizer run.
//!
//! Counts (`overlaps`, `outside`, `invalid`) come from the exact checks of
//! [`Packing::violations`]; everything else is a float construction.

use super::packing::{Packing, PackingError};
use super::psd::Psd;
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
    /// The fraction of particles (by count) in each bin of [`Psd::bins`], in order.
    pub bin_fractions: Vec<f64>,
    /// RMSPE of [`Metrics::bin_fractions`] against the bins' probabilities:
    /// `sqrt(mean_k(((f_k - p_k) / p_k)^2))`; 1 for no particles.
    pub bin_rmspe: f64,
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
    let bin_rmspe = {
        let probs = psd.bin_probabilities();
        let s: f64 = bin_fractions
            .iter()
            .zip(&probs)
            .map(|(f, p)| {
                let e = (f - p) / p;
                e * e
            })
            .sum();
        (s / probs.len() as f64).sqrt()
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
        bin_rmspe,
        bin_fractions,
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

/// One row of an optimizer's history (for `history_csv` / `history_svg` in
/// `crate::io::plots`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HistoryRow {
    pub iteration: usize,
    pub porosity: f64,
    pub loss: f64,
    pub particles: usize,
}
