//! Wang, Fujisawa and Mikawa's porosity optimization (their Algorithm 1), as faithfully
//! as the paper allows. Choices where the paper is ambiguous or inconsistent:
//!
//! - Ideal cell area: the paper prints `n r^2 / tan(pi/n)`; the regular n-gon around a
//!   circle of radius r has area `n r^2 tan(pi/n)`, which is what its authors' code uses.
//!   We use the latter.
//! - `A_i^total` in `Phi_A = (A_ideal - A_current) / A_total` is taken as the current
//!   cell area (normalizing by the domain area would make every weight step vanish).
//! - Line 10's double sum is read as: per neighbour j, the mean of `w - r^2` over the
//!   neighbours minus `w_j - r_j^2`. `sqrt(w)` of a negative weight is taken as 0.
//! - Line 15 normalizes `Phi_P^i` by the total over all sites, so the normalization is
//!   applied after the loop (inside it the total is not known yet); a zero total leaves
//!   the values unnormalized.
//! - Appending (Section 3.4.3): when the least-squares slope of the last `k = 20` porosity
//!   values is below `eps = 1e-6`, the number of sites doubles, as the authors' code does.
//!   New sites get a random interior position, a target radius from the PSD and the
//!   weight `r^2 + mean(w - r^2)`, so that they start consistent with the others instead
//!   of at weight 0 (which makes them vanish at once, see DESIGN.md). After an append,
//!   the slope test waits for 20 new values.
//! - Removal: sites whose restricted cell is empty, or whose centroid lies outside the
//!   domain, are removed.
//! - Particles are the cells' maximum inscribed circles, at full MIC radius, as in the
//!   paper; the porosity of every iteration is measured on them.

use super::metrics::HistoryRow;
use super::packing::Particle;
use super::psd::Psd;
use super::sampler::{cell_mic, interior_point};
use crate::polygon::{Containment, Domain};
use crate::power::RegularTriangulation;
use crate::predicates::{InputError, Point2, WeightedPoint};
use crate::skeleton::Circle;
use rand::Rng;

/// Least-squares slope of `ys` against 0, 1, 2, ...
fn slope(ys: &[f64]) -> f64 {
    let n = ys.len() as f64;
    let mx = (n - 1.0) / 2.0;
    let my = ys.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, y) in ys.iter().enumerate() {
        let dx = i as f64 - mx;
        sxy += dx * (y - my);
        sxx += dx * dx;
    }
    if sxx > 0.0 {
        sxy / sxx
    } else {
        0.0
    }
}

/// One paper run: returns the particles (MICs) and the per-iteration history.
/// What a paper run returns: particles, history, sites appended, sites removed.
pub(super) type PaperRun = (Vec<Particle>, Vec<HistoryRow>, usize, usize);

pub(super) fn run(
    domain: &Domain,
    psd: &Psd,
    (initial, iterations, max_sites): (usize, usize, usize),
    rng: &mut impl Rng,
    mut progress: impl FnMut(&HistoryRow),
) -> Result<PaperRun, InputError> {
    const K: usize = 20;
    const EPS: f64 = 1e-6;
    let area = domain.area();
    let mut pos: Vec<Point2> = (0..initial).map(|_| interior_point(domain, rng)).collect();
    let mut r: Vec<f64> = (0..initial).map(|_| psd.sample(rng)).collect();
    let mut w: Vec<f64> = r.iter().map(|t| t * t).collect();
    let mut history: Vec<HistoryRow> = Vec::new();
    let mut since_append = 0;
    let (mut appended, mut removed) = (0, 0);
    let mut discs: Vec<Option<Circle>> = Vec::new();
    for it in 1..=iterations {
        let n = pos.len();
        let sites: Vec<WeightedPoint> = (0..n)
            .map(|i| WeightedPoint::new(pos[i].x, pos[i].y, w[i]))
            .collect();
        let diagram = RegularTriangulation::new(&sites)?.restricted_to(domain);
        let sigma = (it * it) as f64;
        let mut phi_a = vec![0.0; n];
        let mut phi_p = vec![0.0; n];
        for i in 0..n {
            let Some(cell) = &diagram.cells[i] else {
                continue;
            };
            let nb: Vec<usize> = cell.neighbours.iter().map(|e| e.0).collect();
            let ni = nb.len().max(3) as f64;
            let mean_offset =
                nb.iter().map(|&j| w[j] - r[j] * r[j]).sum::<f64>() / nb.len().max(1) as f64;
            let sw = |k: usize| w[k].max(0.0).sqrt();
            for &j in &nb {
                let d = ((pos[i].x - pos[j].x).powi(2) + (pos[i].y - pos[j].y).powi(2)).sqrt();
                if d < (sw(i) - sw(j)).abs() || sw(i) + sw(j) < d {
                    phi_p[i] += sigma * (d * d - w[i]);
                } else {
                    phi_p[i] += mean_offset - (w[j] - r[j] * r[j]);
                }
            }
            let ideal = ni * r[i] * r[i] * (std::f64::consts::PI / ni).tan();
            phi_a[i] = (ideal - cell.area) / cell.area;
        }
        let total: f64 = phi_p.iter().sum();
        if total != 0.0 && total.is_finite() {
            phi_p.iter_mut().for_each(|p| *p /= total);
        }
        let mut loss = 0.0;
        for i in 0..n {
            let wa = 1.0 - (phi_a[i] - 1.0).powi(2);
            let wp = 1.0 - (phi_p[i] - 1.0).powi(2);
            loss += phi_a[i].abs() + phi_p[i].abs();
            // alpha = beta = 1.
            w[i] += wa + wp;
        }
        // Recompute, then Lloyd: every site to its cell's centroid; remove the others.
        let sites: Vec<WeightedPoint> = (0..n)
            .map(|i| WeightedPoint::new(pos[i].x, pos[i].y, w[i]))
            .collect();
        let diagram = RegularTriangulation::new(&sites)?.restricted_to(domain);
        let mut keep = Vec::with_capacity(n);
        discs.clear();
        for (i, cell) in diagram.cells.iter().enumerate() {
            match cell {
                Some(c) if domain.contains(&c.centroid_approx) == Containment::Inside => {
                    keep.push(i);
                    discs.push(cell_mic(c));
                }
                _ => removed += 1,
            }
        }
        pos = keep
            .iter()
            .map(|&i| diagram.cells[i].as_ref().expect("kept").centroid_approx)
            .collect();
        r = keep.iter().map(|&i| r[i]).collect();
        w = keep.iter().map(|&i| w[i]).collect();
        let covered: f64 = discs
            .iter()
            .flatten()
            .map(|c| std::f64::consts::PI * c.radius * c.radius)
            .sum();
        let row = HistoryRow {
            iteration: it,
            porosity: 1.0 - covered / area,
            loss: loss / n.max(1) as f64,
            particles: discs.iter().flatten().count(),
        };
        progress(&row);
        history.push(row);
        since_append += 1;
        // Dynamic appending: double the sites when the porosity stops falling.
        if since_append >= K && pos.len() < max_sites {
            let tail: Vec<f64> = history[history.len() - K..]
                .iter()
                .map(|h| h.porosity)
                .collect();
            if slope(&tail) > -EPS {
                let m = pos.len();
                let offset = (0..m).map(|i| w[i] - r[i] * r[i]).sum::<f64>() / m.max(1) as f64;
                for _ in 0..m.min(max_sites - m) {
                    let t = psd.sample(rng);
                    pos.push(interior_point(domain, rng));
                    r.push(t);
                    w.push(t * t + offset);
                    discs.push(None);
                    appended += 1;
                }
                since_append = 0;
            }
        }
    }
    let particles = discs
        .iter()
        .zip(&r)
        .filter_map(|(c, &t)| {
            c.as_ref().filter(|c| c.radius > 0.0).map(|c| Particle {
                x: c.center_approx.x,
                y: c.center_approx.y,
                r: c.radius,
                target_r: t,
            })
        })
        .collect();
    Ok((particles, history, appended, removed))
}
