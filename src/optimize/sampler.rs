//! The sampler: a power diagram of weighted sites, optimized so that the inscribed circles
//! of the cells — the particles — are as large as their target radii and fill the domain.
//!
//! Method `ours` (the default), per iteration:
//! 1. the regular triangulation of the sites and its power cells restricted to the domain;
//! 2. each cell's certified maximum inscribed circle (MIC);
//! 3. a capacity step on the weights: cell `i` should cover `c t_i^2` of the area, with
//!    `c = area / sum t^2`; the weight moves by the area deficit over the derivative of
//!    the cell area in its weight, `sum_j l_ij / (2 d_ij)` (a diagonal Newton step on the
//!    concave dual of the capacity-constrained power diagram);
//! 4. each site moves towards its cell's MIC centre (rounder cells, larger discs);
//! 5. the common part of `w - t^2` is removed (power diagrams ignore it, and letting it
//!    drift is what stalls the paper's appending step);
//! 6. a site whose cell is empty is moved to a random point of the domain;
//! 7. every few iterations the target radii are handed out again by rank of the room
//!    each cell offers (the same multiset of radii).
//!
//! Then a collective rearrangement scales all discs together towards their targets and
//! pushes overlaps apart until they jam, and a last pass gives each disc the room it has.
//!
//! The particles are the MICs, with radius `min(MIC radius, target)`: inside their cells,
//! hence inside the domain and apart from each other. The final packing is checked with
//! exact arithmetic before it is returned.
//!
//! The paper's method (`--method paper`) lives in `paper.rs`, with its reading of the
//! paper's ambiguities.

use super::metrics::{measure, HistoryRow, Metrics};
use super::packing::{Packing, Particle};
use super::psd::Psd;
use crate::polygon::{Containment, Domain};
use crate::power::{RegularTriangulation, RestrictedCell};
use crate::predicates::{InputError, Point2, WeightedPoint};
use crate::skeleton::{convex_mic, polygon_mic, Circle};
use rand::{Rng, SeedableRng};

/// Which optimizer runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Capacity-constrained power diagram with MIC centring (this crate's method).
    Ours,
    /// Wang, Fujisawa and Mikawa's porosity optimization (Algorithm 1), see `paper.rs`.
    Paper,
}

/// Every knob of the sampler.
#[derive(Clone, Debug, serde::Serialize)]
#[non_exhaustive]
pub struct SampleOptions {
    /// The optimizer. Default: [`Method::Ours`].
    pub method: Method,
    /// Maximum number of iterations. Default: 300.
    pub iterations: usize,
    /// Number of sites; default: enough targets for their discs to cover `fill` of the area.
    pub initial: Option<usize>,
    /// Seed of every random choice (targets, positions, relocations). Default: 1.
    pub seed: u64,
    /// Disc area aimed at, as a fraction of the domain area, when choosing the number of
    /// sites. Default: 0.86 (random close packing of discs is 0.82-0.86).
    pub fill: f64,
    /// Fraction of the way a site moves to its cell's MIC centre per iteration.
    /// Default: 1.0.
    pub centering: f64,
    /// Fraction of the Newton weight step taken per iteration. Default: 0.5.
    pub weight_step: f64,
    /// Largest weight change per iteration, as a fraction of the target radius squared.
    /// Default: 0.25.
    pub weight_cap: f64,
    /// Stop when the porosity improved by less than this over `patience` iterations.
    /// Default: 1e-4.
    pub convergence: f64,
    /// See `convergence`. Default: 60.
    pub patience: usize,
    /// After the diagram stage: at most this many steps of a collective rearrangement
    /// that scales all discs together towards their targets and pushes overlapping discs
    /// apart (and back inside) between steps, stopping when they jam. 0 turns it off.
    /// Default: 400.
    pub jam_steps: usize,
    /// After the rearrangement, put new discs into the largest gaps (centred at power
    /// centres of the discs' own power diagram), each with a radius drawn from the PSD and
    /// kept only if it fits whole. Default: true.
    pub fill_gaps: bool,
    /// Every this many iterations, reassign the target radii among the sites by rank of
    /// their cells' inscribed circles (0: never). Default: 10.
    pub reassign_every: usize,
    /// After the optimization, grow each disc towards its target into the room its
    /// neighbours leave (the cells' gaps), never into another disc or out of the domain.
    /// Default: true. Either way a final pass keeps every disc a float margin clear.
    pub grow: bool,
}

impl Default for SampleOptions {
    fn default() -> Self {
        SampleOptions {
            method: Method::Ours,
            iterations: 300,
            initial: None,
            seed: 1,
            fill: 0.86,
            centering: 1.0,
            weight_step: 0.5,
            weight_cap: 0.25,
            convergence: 1e-4,
            patience: 60,
            reassign_every: 10,
            jam_steps: 400,
            fill_gaps: true,
            grow: true,
        }
    }
}

impl SampleOptions {
    pub fn with_method(mut self, m: Method) -> Self {
        self.method = m;
        self
    }
    pub fn with_iterations(mut self, n: usize) -> Self {
        self.iterations = n;
        self
    }
    pub fn with_initial(mut self, n: Option<usize>) -> Self {
        self.initial = n;
        self
    }
    pub fn with_seed(mut self, s: u64) -> Self {
        self.seed = s;
        self
    }
    pub fn with_fill(mut self, f: f64) -> Self {
        self.fill = f;
        self
    }
}

/// Why sampling failed.
#[derive(Debug, thiserror::Error)]
pub enum SampleError {
    #[error("the domain is too small for the distribution: not one particle fits")]
    NothingFits,
    #[error("invalid option: {0}")]
    Option(String),
    #[error("internal input error (this is a bug): {0}")]
    Input(#[from] InputError),
    #[error("the final packing failed its exact check (this is a bug): {0}")]
    Invalid(String),
}

/// The outcome of a run.
#[derive(Clone, Debug)]
pub struct SampleResult {
    pub packing: Packing,
    pub metrics: Metrics,
    pub history: Vec<HistoryRow>,
    pub iterations: usize,
    /// Sites moved because their cell was empty (ours), or sites appended plus removed
    /// (paper), over the whole run.
    pub relocated: usize,
    /// Particles dropped at the end because their cell admitted no disc.
    pub dropped: usize,
    /// Particles whose radius the final exact check shrank by a few ulps.
    pub shrunk: usize,
}

/// A random point strictly inside the domain (rejection sampling, exact containment).
pub(super) fn interior_point(domain: &Domain, rng: &mut impl Rng) -> Point2 {
    let (lo, hi) = domain.bbox();
    loop {
        let q = Point2::new(rng.gen_range(lo.x..hi.x), rng.gen_range(lo.y..hi.y));
        if domain.contains(&q) == Containment::Inside {
            return q;
        }
    }
}

/// The MIC of a restricted cell: the convex fast path for unclipped cells, the general one
/// (largest piece, with the hole pieces) otherwise.
pub(super) fn cell_mic(cell: &RestrictedCell) -> Option<Circle> {
    if cell.boundary_length == 0.0 && cell.rings_approx.len() == 1 {
        return convex_mic(&cell.rings_approx[0]).ok();
    }
    let signed = |r: &Vec<Point2>| {
        (0..r.len())
            .map(|k| {
                let (a, b) = (r[k], r[(k + 1) % r.len()]);
                a.x * b.y - a.y * b.x
            })
            .sum::<f64>()
    };
    let outer = cell
        .rings_approx
        .iter()
        .filter(|r| signed(r) > 0.0)
        .max_by(|a, b| signed(a).total_cmp(&signed(b)))?;
    let holes: Vec<Vec<Point2>> = cell
        .rings_approx
        .iter()
        .filter(|r| signed(r) < 0.0)
        .cloned()
        .collect();
    polygon_mic(outer, &holes)
        .or_else(|_| polygon_mic(outer, &[]))
        .ok()
}

/// Samples discs in `domain` following `psd`. `progress` is called after each iteration.
pub fn sample(
    domain: &Domain,
    psd: &Psd,
    options: &SampleOptions,
    mut progress: impl FnMut(&HistoryRow),
) -> Result<SampleResult, SampleError> {
    if !(options.fill > 0.0 && options.fill < 1.0) {
        return Err(SampleError::Option(format!(
            "fill must be in (0, 1), got {}",
            options.fill
        )));
    }
    let area = domain.area();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(options.seed);
    let n = options
        .initial
        .unwrap_or_else(|| (options.fill * area / psd.mean_disc_area()).round() as usize);
    if n == 0 {
        return Err(SampleError::NothingFits);
    }
    if options.method == Method::Paper {
        let cap = (4.0 * area / psd.mean_disc_area()).ceil() as usize;
        let initial = options.initial.unwrap_or(100);
        let (mut particles, history, appended, removed) = super::paper::run(
            domain,
            psd,
            (initial, options.iterations.max(1), cap.max(initial)),
            &mut rng,
            &mut progress,
        )?;
        let iterations = history.len();
        settle(&mut particles, domain, false);
        let before = particles.len();
        particles.retain(|p| p.r > 0.0);
        let dropped = before - particles.len();
        return finish(
            particles,
            domain,
            psd,
            history,
            iterations,
            appended + removed,
            dropped,
        );
    }
    let mut targets: Vec<f64> = (0..n).map(|_| psd.sample(&mut rng)).collect();
    let mut pos: Vec<Point2> = (0..n).map(|_| interior_point(domain, &mut rng)).collect();
    let mut w: Vec<f64> = targets.iter().map(|t| t * t).collect();
    let share = area / targets.iter().map(|t| t * t).sum::<f64>();
    let mut history = Vec::new();
    let mut relocated = 0;
    let mut discs: Vec<Option<Circle>> = vec![None; n];
    let mut iterations = 0;
    for it in 0..options.iterations.max(1) {
        iterations = it + 1;
        let sites: Vec<WeightedPoint> = (0..n)
            .map(|i| WeightedPoint::new(pos[i].x, pos[i].y, w[i]))
            .collect();
        let tri = RegularTriangulation::new(&sites)?;
        let diagram = tri.restricted_to(domain);
        let mut loss = 0.0;
        for i in 0..n {
            let Some(cell) = &diagram.cells[i] else {
                discs[i] = None;
                pos[i] = interior_point(domain, &mut rng);
                w[i] = targets[i] * targets[i];
                relocated += 1;
                continue;
            };
            discs[i] = cell_mic(cell);
            let want = share * targets[i] * targets[i];
            let deficit = want - cell.area;
            loss += (deficit / want).powi(2);
            // d area / d w = sum over neighbours of shared length / (2 distance).
            let slope: f64 = cell
                .neighbours
                .iter()
                .map(|&(j, len)| {
                    let (a, b) = (&sites[i], &sites[j]);
                    let d = ((a.x - b.x).powi(2) + (a.y - b.y).powi(2)).sqrt();
                    if d > 0.0 {
                        len.max(0.0) / (2.0 * d)
                    } else {
                        0.0
                    }
                })
                .sum();
            if slope > 0.0 {
                // A diagonal Newton step ignores how neighbours move together: cap it at
                // a fraction of the site's own scale so the diagram stays stable.
                let cap = options.weight_cap * targets[i] * targets[i];
                w[i] += (options.weight_step * deficit / slope).clamp(-cap, cap);
            }
            if let Some(c) = &discs[i] {
                let k = options.centering;
                pos[i] = Point2::new(
                    pos[i].x + k * (c.center_approx.x - pos[i].x),
                    pos[i].y + k * (c.center_approx.y - pos[i].y),
                );
            }
        }
        if options.reassign_every > 0 && (it + 1) % options.reassign_every == 0 {
            reassign_by_room(&discs, &mut targets, &mut w);
        }
        // Remove the common drift of w - t^2, which no power diagram can see.
        let drift = (0..n).map(|i| w[i] - targets[i] * targets[i]).sum::<f64>() / n as f64;
        w.iter_mut().for_each(|x| *x -= drift);
        let covered: f64 = (0..n)
            .filter_map(|i| discs[i].as_ref().map(|c| c.radius.min(targets[i])))
            .map(|r| std::f64::consts::PI * r * r)
            .sum();
        let row = HistoryRow {
            iteration: it + 1,
            porosity: 1.0 - covered / area,
            loss: loss / n as f64,
            particles: discs.iter().flatten().count(),
        };
        progress(&row);
        history.push(row);
        let k = options.patience;
        if history.len() > k {
            let past = history[history.len() - 1 - k].porosity;
            if past - history[history.len() - 1].porosity < options.convergence {
                break;
            }
        }
    }
    // The final hand-out matches the targets to the discs actually obtained.
    if options.reassign_every > 0 {
        reassign_by_room(&discs, &mut targets, &mut w);
    }
    let mut particles = Vec::with_capacity(n);
    let mut dropped = 0;
    for i in 0..n {
        match &discs[i] {
            Some(c) if c.radius > 0.0 => particles.push(Particle {
                x: c.center_approx.x,
                y: c.center_approx.y,
                r: c.radius.min(targets[i]),
                target_r: targets[i],
            }),
            _ => dropped += 1,
        }
    }
    if options.jam_steps > 0 {
        jam(&mut particles, domain, options.jam_steps);
    }
    settle(&mut particles, domain, options.grow);
    if options.fill_gaps {
        // New discs open new gaps next to them: a second round finds those.
        for _ in 0..2 {
            fill_gaps(&mut particles, domain, psd, &mut rng);
        }
    }
    let before = particles.len();
    particles.retain(|p| p.r > 0.0);
    dropped += before - particles.len();
    finish(
        particles, domain, psd, history, iterations, relocated, dropped,
    )
}

/// The exact check and the metrics of a finished run.
fn finish(
    particles: Vec<Particle>,
    domain: &Domain,
    psd: &Psd,
    history: Vec<HistoryRow>,
    iterations: usize,
    relocated: usize,
    dropped: usize,
) -> Result<SampleResult, SampleError> {
    let mut packing = Packing { particles };
    let report = packing.shrink_to_valid(domain);
    packing
        .validate(domain)
        .map_err(|e| SampleError::Invalid(e.to_string()))?;
    let metrics = measure(&packing, domain, psd);
    Ok(SampleResult {
        packing,
        metrics,
        history,
        iterations,
        relocated,
        dropped,
        shrunk: report.particles_shrunk,
    })
}

/// Hands the target radii out again by rank of the room each cell offers (its MIC): the
/// same multiset of radii, so the distribution is kept exactly, with the large ones where
/// large discs fit. Weights keep their offset from the target squared.
fn reassign_by_room(discs: &[Option<Circle>], targets: &mut [f64], w: &mut [f64]) {
    let n = targets.len();
    let room = |i: usize| discs[i].as_ref().map_or(0.0, |c| c.radius);
    let mut by_room: Vec<usize> = (0..n).collect();
    by_room.sort_by(|&a, &b| room(a).total_cmp(&room(b)).then(a.cmp(&b)));
    let mut sorted = targets.to_vec();
    sorted.sort_by(f64::total_cmp);
    for (rank, &i) in by_room.iter().enumerate() {
        let t = sorted[rank];
        w[i] += t * t - targets[i] * targets[i];
        targets[i] = t;
    }
}

/// Collective rearrangement: all discs at `scale * target`, the scale raised step by step
/// from what the diagram stage achieved; after each raise, sweeps push overlapping pairs
/// apart (each moves in proportion to the other's area) and protruding discs back inside.
/// When the sweeps cannot bring the worst overlap below a small fraction of the radii,
/// the discs have jammed and the last scale that relaxed is kept. Positions and radii are
/// float constructions; `settle` and the exact check come after.
fn jam(particles: &mut [Particle], domain: &Domain, steps: usize) {
    let n = particles.len();
    if n == 0 {
        return;
    }
    const SWEEPS: usize = 40;
    const TOLERANCE: f64 = 1e-3;
    let mut growth = 1.01;
    let mut failures = 0;
    let achieved = particles.iter().map(|p| p.r / p.target_r).sum::<f64>() / n as f64;
    let mut scale = achieved.clamp(0.3, 1.0);
    let mut best: Vec<Particle> = particles.to_vec();
    let mut best_scale = 0.0;
    let edges: Vec<(Point2, Point2)> = domain.edges().map(|(_, _, a, b)| (a, b)).collect();
    let reach = 2.0 * particles.iter().map(|p| p.target_r).fold(0.0, f64::max);
    let (lo, hi) = domain.bbox();
    let cols = (((hi.x - lo.x) / reach).ceil() as usize).max(1);
    let rows = (((hi.y - lo.y) / reach).ceil() as usize).max(1);
    // Boundary edges by grid cell (every cell their bounding box touches): a disc of
    // radius at most reach / 2 can only touch edges listed in its 3x3 block.
    let mut edge_grid: Vec<Vec<usize>> = vec![Vec::new(); cols * rows];
    let edge_grid_ref = &mut edge_grid;
    let clamp_cell = |v: f64, lo: f64, n: usize| (((v - lo) / reach).max(0.0) as usize).min(n - 1);
    for (k, (a, b)) in edges.iter().enumerate() {
        let (x0, x1) = (
            clamp_cell(a.x.min(b.x), lo.x, cols),
            clamp_cell(a.x.max(b.x), lo.x, cols),
        );
        let (y0, y1) = (
            clamp_cell(a.y.min(b.y), lo.y, rows),
            clamp_cell(a.y.max(b.y), lo.y, rows),
        );
        for gy in y0..=y1 {
            for gx in x0..=x1 {
                edge_grid_ref[gy * cols + gx].push(k);
            }
        }
    }
    for _ in 0..steps {
        for p in particles.iter_mut() {
            p.r = scale * p.target_r;
        }
        let mut worst = f64::MAX;
        let mut candidates: Vec<usize> = Vec::new();
        for _ in 0..SWEEPS {
            let mut grid: Vec<Vec<usize>> = vec![Vec::new(); cols * rows];
            let cell = |p: &Particle| {
                let cx = (((p.x - lo.x) / reach).max(0.0) as usize).min(cols - 1);
                let cy = (((p.y - lo.y) / reach).max(0.0) as usize).min(rows - 1);
                (cx, cy)
            };
            for (i, p) in particles.iter().enumerate() {
                let (cx, cy) = cell(p);
                grid[cy * cols + cx].push(i);
            }
            worst = 0.0;
            for i in 0..n {
                let (cx, cy) = cell(&particles[i]);
                for gy in cy.saturating_sub(1)..=(cy + 1).min(rows - 1) {
                    for gx in cx.saturating_sub(1)..=(cx + 1).min(cols - 1) {
                        for &j in &grid[gy * cols + gx] {
                            if j <= i {
                                continue;
                            }
                            let (p, q) = (particles[i], particles[j]);
                            let (dx, dy) = (q.x - p.x, q.y - p.y);
                            let d = (dx * dx + dy * dy).sqrt();
                            let overlap = p.r + q.r - d;
                            if overlap > 0.0 && d > 0.0 {
                                worst = worst.max(overlap / p.r.min(q.r));
                                let (ux, uy) = (dx / d, dy / d);
                                let (ap, aq) = (p.r * p.r, q.r * q.r);
                                let (fp, fq) = (aq / (ap + aq), ap / (ap + aq));
                                particles[i].x -= ux * overlap * fp;
                                particles[i].y -= uy * overlap * fp;
                                particles[j].x += ux * overlap * fq;
                                particles[j].y += uy * overlap * fq;
                            }
                        }
                    }
                }
            }
            for p in particles.iter_mut() {
                let c = Point2::new(p.x, p.y);
                let (mut d, mut q, mut inward) = (f64::MAX, c, Point2::new(0.0, 0.0));
                let (cx, cy) = (clamp_cell(p.x, lo.x, cols), clamp_cell(p.y, lo.y, rows));
                candidates.clear();
                for gy in cy.saturating_sub(1)..=(cy + 1).min(rows - 1) {
                    for gx in cx.saturating_sub(1)..=(cx + 1).min(cols - 1) {
                        candidates.extend_from_slice(&edge_grid[gy * cols + gx]);
                    }
                }
                for &(a, b) in candidates.iter().map(|&k| &edges[k]) {
                    let (ex, ey) = (b.x - a.x, b.y - a.y);
                    let len2 = ex * ex + ey * ey;
                    let t = (((c.x - a.x) * ex + (c.y - a.y) * ey) / len2).clamp(0.0, 1.0);
                    let f = Point2::new(a.x + t * ex, a.y + t * ey);
                    let df = ((c.x - f.x).powi(2) + (c.y - f.y).powi(2)).sqrt();
                    if df < d {
                        let l = len2.sqrt();
                        (d, q, inward) = (df, f, Point2::new(-ey / l, ex / l));
                    }
                }
                // No edge nearby: deep inside. Otherwise the side of the nearest edge
                // tells inside from outside (a float construction, used only to push).
                let inside =
                    d == f64::MAX || (c.x - q.x) * inward.x + (c.y - q.y) * inward.y >= 0.0;
                if d == f64::MAX {
                    continue;
                }
                if !inside || d < p.r {
                    worst = worst.max(if inside { (p.r - d) / p.r } else { 1.0 });
                    p.x = q.x + inward.x * p.r;
                    p.y = q.y + inward.y * p.r;
                }
            }
            if worst < TOLERANCE {
                break;
            }
        }
        if worst < TOLERANCE {
            best.copy_from_slice(particles);
            best_scale = scale;
            if scale >= 1.0 {
                break;
            }
        } else {
            // Did not relax: go back to the last state that did and grow more gently;
            // after a few such failures the discs have jammed.
            failures += 1;
            if failures > 6 {
                break;
            }
            if best_scale > 0.0 {
                particles.copy_from_slice(&best);
                scale = best_scale;
            }
            growth = 1.0 + (growth - 1.0) * 0.5;
        }
        scale = (scale * growth).min(1.0);
    }
    if best_scale > 0.0 {
        particles.copy_from_slice(&best);
    }
}

/// Largest-gap insertion: the power centres of the discs' power diagram (weights r^2)
/// are the centres of the locally largest empty circles. Each gap, largest first, gets a
/// radius drawn from the PSD; the disc is added at its full target if it fits in the room
/// left by all discs (including those just added) and the boundary, with the settle
/// margin. A few draws per gap keep the distribution's shape.
fn fill_gaps(particles: &mut Vec<Particle>, domain: &Domain, psd: &Psd, rng: &mut impl Rng) {
    const DRAWS: usize = 4;
    let sites: Vec<WeightedPoint> = particles
        .iter()
        .map(|p| WeightedPoint::new(p.x, p.y, p.r * p.r))
        .collect();
    let Ok(tri) = RegularTriangulation::new(&sites) else {
        return;
    };
    let (lo, hi) = domain.bbox();
    let scale = lo.x.abs().max(lo.y.abs()).max(hi.x.abs()).max(hi.y.abs());
    let margin = SETTLE_MARGIN * scale;
    let mut gaps: Vec<(f64, Point2)> = tri
        .triangles()
        .into_iter()
        .filter_map(|[a, b, c]| {
            let q = crate::power::power_center_approx(&sites[a], &sites[b], &sites[c]);
            if !q.x.is_finite() || domain.contains(&q) != Containment::Inside {
                return None;
            }
            let g = [a, b, c]
                .iter()
                .map(|&k| {
                    let p = &particles[k];
                    ((p.x - q.x).powi(2) + (p.y - q.y).powi(2)).sqrt() - p.r
                })
                .fold(f64::MAX, f64::min);
            (g >= psd.min_radius()).then_some((g, q))
        })
        .collect();
    gaps.sort_by(|a, b| b.0.total_cmp(&a.0));
    let reach = 2.0
        * psd
            .max_radius()
            .max(particles.iter().map(|p| p.r).fold(0.0, f64::max));
    let cols = (((hi.x - lo.x) / reach).ceil() as usize).max(1);
    let rows = (((hi.y - lo.y) / reach).ceil() as usize).max(1);
    let cell_of = |x: f64, y: f64| {
        let cx = (((x - lo.x) / reach).max(0.0) as usize).min(cols - 1);
        let cy = (((y - lo.y) / reach).max(0.0) as usize).min(rows - 1);
        (cx, cy)
    };
    let mut grid: Vec<Vec<usize>> = vec![Vec::new(); cols * rows];
    for (i, p) in particles.iter().enumerate() {
        let (cx, cy) = cell_of(p.x, p.y);
        grid[cy * cols + cx].push(i);
    }
    for (_, q) in gaps {
        let (cx, cy) = cell_of(q.x, q.y);
        let mut room = domain.distance_to_boundary_approx(&q) - margin;
        for gy in cy.saturating_sub(1)..=(cy + 1).min(rows - 1) {
            for gx in cx.saturating_sub(1)..=(cx + 1).min(cols - 1) {
                for &j in &grid[gy * cols + gx] {
                    let p = &particles[j];
                    let d = ((p.x - q.x).powi(2) + (p.y - q.y).powi(2)).sqrt();
                    room = room.min(d - p.r - margin);
                }
            }
        }
        if room < psd.min_radius() {
            continue;
        }
        if let Some(t) = (0..DRAWS).map(|_| psd.sample(rng)).find(|&t| t <= room) {
            grid[cy * cols + cx].push(particles.len());
            particles.push(Particle {
                x: q.x,
                y: q.y,
                r: t,
                target_r: t,
            });
        }
    }
}

/// Float margin kept below every clearance, relative to the domain's coordinate scale:
/// cell vertices are constructions whose absolute error grows with the coordinates, so a
/// small disc far from the origin needs more than a few of its own ulps.
const SETTLE_MARGIN: f64 = 1e-11;

/// Makes the discs apart and inside in floats, with a margin, one disc at a time: each
/// takes the room the others (at their current radii) and the boundary leave, capped at
/// its target when `grow` is set and at its current radius otherwise. Processing the
/// smallest radius-to-target ratio first lets the discs that lag most grow first. Because
/// each disc only ever fits into its current room, no step creates an overlap. The exact
/// check afterwards confirms it.
fn settle(particles: &mut [Particle], domain: &Domain, grow: bool) {
    let n = particles.len();
    if n == 0 {
        return;
    }
    let (lo, hi) = domain.bbox();
    let scale = lo.x.abs().max(lo.y.abs()).max(hi.x.abs()).max(hi.y.abs());
    let margin = SETTLE_MARGIN * scale;
    let reach = 2.0
        * particles
            .iter()
            .map(|p| p.target_r.max(p.r))
            .fold(0.0, f64::max);
    let cols = (((hi.x - lo.x) / reach).ceil() as usize).max(1);
    let rows = (((hi.y - lo.y) / reach).ceil() as usize).max(1);
    let cell_of = |p: &Particle| {
        let cx = (((p.x - lo.x) / reach).max(0.0) as usize).min(cols - 1);
        let cy = (((p.y - lo.y) / reach).max(0.0) as usize).min(rows - 1);
        (cx, cy)
    };
    let mut grid: Vec<Vec<usize>> = vec![Vec::new(); cols * rows];
    for (i, p) in particles.iter().enumerate() {
        let (cx, cy) = cell_of(p);
        grid[cy * cols + cx].push(i);
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| {
        let (pa, pb) = (&particles[a], &particles[b]);
        (pa.r / pa.target_r).total_cmp(&(pb.r / pb.target_r))
    });
    for i in order {
        let p = particles[i];
        let c = Point2::new(p.x, p.y);
        let cap = if grow { p.target_r } else { p.r };
        let mut room = cap.min(domain.distance_to_boundary_approx(&c) - margin);
        let (cx, cy) = cell_of(&p);
        for gy in cy.saturating_sub(1)..=(cy + 1).min(rows - 1) {
            for gx in cx.saturating_sub(1)..=(cx + 1).min(cols - 1) {
                for &j in &grid[gy * cols + gx] {
                    if j != i {
                        let q = &particles[j];
                        let d = ((q.x - p.x).powi(2) + (q.y - p.y).powi(2)).sqrt();
                        room = room.min(d - q.r - margin);
                    }
                }
            }
        }
        particles[i].r = room.max(0.0);
    }
}
