//! SPH blue-noise sampling (Jiang, Zhou, Wang, Gong, Wang, Yin 2015), multi-sized, then
//! the paper's fix.
//!
//! Particles (count chosen so their discs at the drawn radii cover `fill` of the area)
//! start at random interior points and move as a compressible fluid:
//! - density `rho_i = sum_j W(d_ij / h_ij)` with the Poly6 shape `W(q) = (1 - q^2)^3`
//!   (`q < 1`, the self term included) and a per-pair smoothing length
//!   `h_ij = kernel_scale (r_i + r_j)`: each particle's own length comes from its
//!   drawn radius, so large particles keep a larger neighbourhood free;
//! - pressure `p = max(k (rho - rho0), 0)`, `rho0` the density of a hexagonal lattice
//!   of equal discs at the same fill (so the fluid spreads towards that spacing);
//! - acceleration `sum_j (p_i / rho_i^2 + p_j / rho_j^2) (1 - q)^2 u_ij (r_i + r_j) / 2`:
//!   the Spiky gradient's shape along the unit vector `u_ij` from `j` to `i`, scaled
//!   by the pair's length so the step is in units of the radii;
//! - damped explicit integration `v <- damping v + a`, `x <- x + v` with each
//!   displacement capped at `max_step r_i`;
//! - boundary: a centre that left the domain, or came nearer to the boundary than its
//!   radius, is put back at its radius from the nearest boundary point (kept where it
//!   was when that point is not inside), and its velocity is zeroed.
//!
//! The result overlaps (SPH has no hard contact); [`crate::baselines::fix_overlaps`]
//! then applies the paper's rule on the real overlaps. The normalisation constants of
//! Poly6 and Spiky cancel against `rho0` and the stiffness, so they are left out.
//!
//! History rows: one per step; `porosity` of the discs at their drawn radii (overlaps
//! counted twice, so constant), `loss` the mean `|rho - rho0| / rho0`, `particles`.

use super::{fix_overlaps, BaselineError, DiscGrid, RawRun};
use crate::optimize::{BoundaryIndex, HistoryRow, Particle, Psd};
use crate::polygon::{Containment, Domain};
use crate::predicates::Point2;
use rand::{Rng, SeedableRng};

/// Knobs of the SPH baseline.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SphOptions {
    /// Disc area at the drawn radii, as a fraction of the domain area; sets the particle
    /// count and the rest density. Default: 0.80 (of 0.6-0.85, the densest after the
    /// fix on the embedded shapes).
    pub fill: f64,
    /// Integration steps. Default: 300.
    pub steps: usize,
    /// Smoothing length over the pair's radius sum. Default: 1.2 (of 1.0-1.5, the
    /// densest after the fix on the embedded shapes).
    pub kernel_scale: f64,
    /// Pressure stiffness `k`. Default: 2.0.
    pub stiffness: f64,
    /// Fraction of the velocity kept each step. Default: 0.7.
    pub damping: f64,
    /// Largest displacement per step, as a fraction of the particle's radius.
    /// Default: 0.25.
    pub max_step: f64,
}

impl Default for SphOptions {
    fn default() -> Self {
        SphOptions {
            fill: 0.80,
            steps: 300,
            kernel_scale: 1.2,
            stiffness: 2.0,
            damping: 0.7,
            max_step: 0.25,
        }
    }
}

/// The Poly6 shape `(1 - q^2)^3` for `q < 1`.
fn poly6(q: f64) -> f64 {
    if q < 1.0 {
        let s = 1.0 - q * q;
        s * s * s
    } else {
        0.0
    }
}

/// Density of a hexagonal lattice of equal discs covering `fill` of the plane, with this
/// kernel: the rest density (scale-free, so computed for radius 1).
fn lattice_density(fill: f64, kernel_scale: f64) -> f64 {
    // Cell area of a hexagonal lattice with spacing a is (sqrt 3 / 2) a^2.
    let a = (2.0 * std::f64::consts::PI / (3f64.sqrt() * fill)).sqrt();
    let h = kernel_scale * 2.0;
    let mut rho = 0.0;
    for i in -8i32..=8 {
        for j in -8i32..=8 {
            let x = a * (f64::from(i) + 0.5 * f64::from(j));
            let y = a * 0.5 * 3f64.sqrt() * f64::from(j);
            rho += poly6(x.hypot(y) / h);
        }
    }
    rho
}

/// The nearest point of the boundary to `q` (float construction).
fn nearest_boundary_point(edges: &[(Point2, Point2)], q: &Point2) -> (Point2, f64) {
    let mut best = (*q, f64::INFINITY);
    for (a, b) in edges {
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 {
            (((q.x - a.x) * dx + (q.y - a.y) * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let p = Point2::new(a.x + t * dx, a.y + t * dy);
        let d2 = (q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y);
        if d2 < best.1 {
            best = (p, d2);
        }
    }
    (best.0, best.1.sqrt())
}

/// Runs the SPH baseline and the fix (module documentation).
pub(crate) fn run(
    domain: &Domain,
    psd: &Psd,
    o: &SphOptions,
    seed: u64,
) -> Result<RawRun, BaselineError> {
    if !(o.fill > 0.0 && o.fill < 0.9069) {
        return Err(BaselineError::Option(format!(
            "sph: fill must be in (0, 0.9069) (hexagonal packing), got {}",
            o.fill
        )));
    }
    let valid = o.kernel_scale > 0.5
        && o.kernel_scale.is_finite()
        && o.stiffness > 0.0
        && o.stiffness.is_finite()
        && (0.0..1.0).contains(&o.damping)
        && o.max_step > 0.0
        && o.max_step <= 1.0;
    if !valid {
        return Err(BaselineError::Option(
            "sph: need kernel_scale > 0.5, stiffness > 0, damping in [0, 1), \
             max_step in (0, 1]"
                .into(),
        ));
    }
    let area = domain.area();
    let n = (o.fill * area / psd.mean_disc_area()).round() as usize;
    if n == 0 {
        return Err(BaselineError::NothingFits);
    }
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let boundary = BoundaryIndex::new(domain);
    let edges: Vec<(Point2, Point2)> = domain.edges().map(|(_, _, a, b)| (a, b)).collect();
    let (lo, hi) = domain.bbox();
    let radii: Vec<f64> = (0..n).map(|_| psd.sample(&mut rng)).collect();
    let mut pos: Vec<Point2> = (0..n)
        .map(|_| loop {
            let q = Point2::new(rng.gen_range(lo.x..hi.x), rng.gen_range(lo.y..hi.y));
            if boundary.contains(&q) == Containment::Inside {
                break q;
            }
        })
        .collect();
    let mut vel = vec![Point2::new(0.0, 0.0); n];
    let rho0 = lattice_density(o.fill, o.kernel_scale);
    let r_max = psd.max_radius();
    // A neighbour j matters to i only within h_ij <= kernel_scale (r_i + r_max).
    let reach = |i: usize| o.kernel_scale * (radii[i] + r_max);
    let mut grid = DiscGrid::new(lo, hi, o.kernel_scale * (psd.mean_radius() + r_max));
    let mut rho = vec![0.0; n];
    let mut history = Vec::with_capacity(o.steps);
    let raw_porosity = 1.0
        - radii
            .iter()
            .map(|r| std::f64::consts::PI * r * r)
            .sum::<f64>()
            / area;
    let as_particle =
        |i: usize, pos: &[Point2]| Particle::new(pos[i].x, pos[i].y, radii[i], radii[i]);
    for step in 0..o.steps {
        grid.clear();
        for i in 0..n {
            grid.insert(i, &as_particle(i, &pos));
        }
        // Densities.
        let mut density_error = 0.0;
        for i in 0..n {
            let mut s = 0.0;
            grid.for_each_near(&pos[i], reach(i), |j| {
                let h = o.kernel_scale * (radii[i] + radii[j]);
                let (dx, dy) = (pos[i].x - pos[j].x, pos[i].y - pos[j].y);
                let d2 = dx * dx + dy * dy;
                if d2 < h * h {
                    s += poly6(d2.sqrt() / h);
                }
            });
            rho[i] = s;
            density_error += (s - rho0).abs() / rho0;
        }
        let pressure: Vec<f64> = rho
            .iter()
            .map(|r| o.stiffness * (r - rho0).max(0.0))
            .collect();
        // Pressure forces, then the damped step and the boundary.
        let mut next = pos.clone();
        for i in 0..n {
            let (mut ax, mut ay) = (0.0, 0.0);
            grid.for_each_near(&pos[i], reach(i), |j| {
                if j == i {
                    return;
                }
                let (dx, dy) = (pos[i].x - pos[j].x, pos[i].y - pos[j].y);
                let h = o.kernel_scale * (radii[i] + radii[j]);
                let d2 = dx * dx + dy * dy;
                if d2 >= h * h {
                    return;
                }
                let d = d2.sqrt();
                // Coincident centres: push along a direction fixed by the indices.
                let (ux, uy) = if d > 0.0 {
                    (dx / d, dy / d)
                } else {
                    let t = (i * 7919 + j) as f64;
                    (t.cos(), t.sin())
                };
                let q = d / h;
                let f = (pressure[i] / (rho[i] * rho[i]) + pressure[j] / (rho[j] * rho[j]))
                    * (1.0 - q)
                    * (1.0 - q)
                    * 0.5
                    * (radii[i] + radii[j]);
                ax += f * ux;
                ay += f * uy;
            });
            let v = Point2::new(o.damping * vel[i].x + ax, o.damping * vel[i].y + ay);
            let speed = v.x.hypot(v.y);
            let cap = o.max_step * radii[i];
            let v = if speed > cap {
                Point2::new(v.x * cap / speed, v.y * cap / speed)
            } else {
                v
            };
            vel[i] = v;
            let mut p = Point2::new(pos[i].x + v.x, pos[i].y + v.y);
            let inside = boundary.contains(&p) == Containment::Inside;
            let (near, dist) = nearest_boundary_point(&edges, &p);
            if !inside || dist < radii[i] {
                // Back to its radius from the boundary, along the inward direction.
                let (nx, ny) = if dist > 0.0 {
                    let s = if inside { 1.0 } else { -1.0 };
                    (s * (p.x - near.x) / dist, s * (p.y - near.y) / dist)
                } else {
                    (0.0, 0.0)
                };
                let back = Point2::new(near.x + radii[i] * nx, near.y + radii[i] * ny);
                p = if boundary.contains(&back) == Containment::Inside {
                    back
                } else {
                    pos[i]
                };
                vel[i] = Point2::new(0.0, 0.0);
            }
            next[i] = p;
        }
        pos = next;
        history.push(HistoryRow {
            iteration: step + 1,
            porosity: raw_porosity,
            loss: density_error / n as f64,
            particles: n,
            appended: 0,
        });
    }
    let unfixed: Vec<Particle> = (0..n).map(|i| as_particle(i, &pos)).collect();
    let mut fixed = unfixed.clone();
    let (fix_rounds, dropped) = fix_overlaps(&mut fixed, domain, &boundary);
    Ok(RawRun {
        unfixed,
        fixed,
        fix_rounds,
        dropped,
        work: o.steps,
        history,
    })
}
