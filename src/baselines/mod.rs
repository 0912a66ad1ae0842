//! The peers `powerpack` is compared with (DESIGN.md, layer `baselines`), each producing a
//! [`Packing`] that passes the same exact [`Packing::validate`] as the sampler:
//!
//! - [`poisson`]: Bridson's Poisson-disk sampling with radii drawn from the PSD, i.e.
//!   random sequential addition with the fair test `d >= ri + rj`, run to a maximal
//!   state within a candidate budget;
//! - [`sph`]: SPH blue-noise sampling (Jiang et al. 2015) with a per-particle smoothing
//!   length, then the paper's fix (each overlapping pair loses half its actual overlap);
//! - [`front`]: advancing-front packing (Feng, Han & Owen 2003): every new disc tangent
//!   to two discs, or a disc and the boundary, radii drawn from the PSD;
//! - [`table`]: the `powerpack table` and `powerpack pareto` runners.
//!
//! Every accept/reject decision of a disc is an exact test ([`DiscGrid`]'s
//! `disc_separation` and [`BoundaryIndex::disc_inside`]); positions and radii are float
//! constructions.

pub mod front;
pub mod poisson;
pub mod sph;
pub mod table;

pub(crate) use crate::optimize::DiscGrid;

use crate::optimize::{measure, BoundaryIndex, HistoryRow, Metrics, Packing, Particle, Psd};
use crate::polygon::Domain;
use crate::predicates::{disc_separation, Sign};

/// Which baseline runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Baseline {
    Poisson,
    Sph,
    Front,
}

impl Baseline {
    /// All baselines, in table order.
    pub const ALL: [Baseline; 3] = [Baseline::Poisson, Baseline::Sph, Baseline::Front];

    pub fn name(self) -> &'static str {
        match self {
            Baseline::Poisson => "poisson",
            Baseline::Sph => "sph",
            Baseline::Front => "front",
        }
    }

    /// The baseline of a CLI name (`poisson`, `sph`, `front`).
    pub fn from_name(name: &str) -> Option<Baseline> {
        Baseline::ALL.into_iter().find(|b| b.name() == name)
    }
}

/// Every knob of the baselines; each sub-struct documents its defaults.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct BaselineOptions {
    /// Seed of every random choice. Default: 1.
    pub seed: u64,
    pub poisson: poisson::PoissonOptions,
    pub sph: sph::SphOptions,
    pub front: front::FrontOptions,
}

impl BaselineOptions {
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
}

/// Why a baseline failed.
#[derive(Debug, thiserror::Error)]
pub enum BaselineError {
    #[error("invalid option: {0}")]
    Option(String),
    #[error("the domain is too small for the distribution: not one particle fits")]
    NothingFits,
    #[error("the final packing failed its exact check (this is a bug): {0}")]
    Invalid(String),
}

/// The outcome of a baseline run.
#[derive(Clone, Debug)]
pub struct BaselineResult {
    /// The valid packing (after the overlap fix for SPH).
    pub packing: Packing,
    pub metrics: Metrics,
    /// The packing before any fix: SPH's discs at their drawn radii, overlapping; for the
    /// other baselines the same as `packing`.
    pub unfixed: Packing,
    /// Pairs of `unfixed` failing the exact non-overlap test.
    pub overlaps_before_fix: usize,
    /// Largest `(ri + rj - d) / min(ri, rj)` over those pairs (0 if none).
    pub max_relative_overlap_before_fix: f64,
    /// Discs of `unfixed` failing the exact domain test.
    pub outside_before_fix: usize,
    /// Rounds of the overlap fix (0 when nothing needed fixing).
    pub fix_rounds: usize,
    /// Discs dropped by the fix (shrunk to nothing).
    pub dropped: usize,
    /// Discs whose radius the final ulp-level shrink reduced (should be 0: acceptance
    /// is exact).
    pub shrunk: usize,
    /// Candidates tried (Poisson, front) or steps taken (SPH).
    pub work: usize,
    /// A progress trace; see each baseline for what its rows mean.
    pub history: Vec<HistoryRow>,
}

/// Runs one baseline.
///
/// # Errors
/// Invalid options, a domain where nothing fits, or (a bug) a packing failing the exact
/// check.
pub fn run(
    baseline: Baseline,
    domain: &Domain,
    psd: &Psd,
    options: &BaselineOptions,
) -> Result<BaselineResult, BaselineError> {
    let raw = match baseline {
        Baseline::Poisson => poisson::run(domain, psd, &options.poisson, options.seed)?,
        Baseline::Sph => sph::run(domain, psd, &options.sph, options.seed)?,
        Baseline::Front => front::run(domain, psd, &options.front, options.seed)?,
    };
    finish(domain, psd, raw)
}

/// What a baseline hands to [`finish`].
pub(crate) struct RawRun {
    pub unfixed: Vec<Particle>,
    pub fixed: Vec<Particle>,
    pub fix_rounds: usize,
    pub dropped: usize,
    pub work: usize,
    pub history: Vec<HistoryRow>,
}

fn finish(domain: &Domain, psd: &Psd, raw: RawRun) -> Result<BaselineResult, BaselineError> {
    if raw.fixed.is_empty() {
        return Err(BaselineError::NothingFits);
    }
    let unfixed = Packing::new(raw.unfixed);
    let before = measure(&unfixed, domain, psd);
    let mut packing = Packing::new(raw.fixed);
    let report = packing.shrink_to_valid(domain);
    packing
        .validate(domain)
        .map_err(|e| BaselineError::Invalid(e.to_string()))?;
    let metrics = measure(&packing, domain, psd);
    Ok(BaselineResult {
        packing,
        metrics,
        unfixed,
        overlaps_before_fix: before.overlaps,
        max_relative_overlap_before_fix: before.max_relative_overlap,
        outside_before_fix: before.outside,
        fix_rounds: raw.fix_rounds,
        dropped: raw.dropped,
        shrunk: report.particles_shrunk,
        work: raw.work,
        history: raw.history,
    })
}

/// The paper's fix, made exact: while some pair overlaps (exact test), each disc of an
/// overlapping pair loses half the pair's overlap `ri + rj - d` (a float construction;
/// when rounding makes it 0 the radii lose one ulp each instead, so every round makes
/// progress). Discs crossing the boundary shrink to their float distance to it, then by
/// ulps until the exact test passes. Discs whose centre is not strictly inside, or whose
/// radius would reach 0, are dropped. Returns the rounds taken and the discs dropped.
pub(crate) fn fix_overlaps(
    particles: &mut Vec<Particle>,
    domain: &Domain,
    boundary: &BoundaryIndex,
) -> (usize, usize) {
    let n0 = particles.len();
    let mut alive = vec![true; n0];
    for (i, p) in particles.iter_mut().enumerate() {
        let c = p.centre();
        if boundary.contains(&c) != crate::polygon::Containment::Inside {
            alive[i] = false;
            continue;
        }
        if !boundary.disc_inside(&c, p.r) {
            p.r = p.r.min(domain.distance_to_boundary_approx(&c));
            while p.r > 0.0 && !boundary.disc_inside(&c, p.r) {
                p.r = next_down(p.r);
            }
            if p.r <= 0.0 {
                alive[i] = false;
            }
        }
    }
    let (lo, hi) = domain.bbox();
    let r_max = particles.iter().map(|p| p.r).fold(0.0, f64::max);
    let mut rounds = 0;
    loop {
        let mut grid = DiscGrid::new(lo, hi, 2.0 * r_max);
        for (i, p) in particles.iter().enumerate() {
            if alive[i] {
                grid.insert(i, p);
            }
        }
        let mut changed = false;
        for i in 0..particles.len() {
            if !alive[i] {
                continue;
            }
            let mut near = Vec::new();
            let pi = particles[i];
            grid.for_each_near(&pi.centre(), pi.r + r_max, |j| {
                if j > i && alive[j] {
                    near.push(j);
                }
            });
            near.sort_unstable();
            for j in near {
                let (a, b) = (particles[i], particles[j]);
                if !alive[i] || a.r <= 0.0 {
                    break;
                }
                if disc_separation(&a.centre(), a.r, &b.centre(), b.r) != Sign::Negative {
                    continue;
                }
                changed = true;
                let overlap = a.r + b.r - (a.x - b.x).hypot(a.y - b.y);
                let (ra, rb) = if overlap > 0.0 {
                    (a.r - 0.5 * overlap, b.r - 0.5 * overlap)
                } else {
                    (next_down(a.r), next_down(b.r))
                };
                particles[i].r = ra;
                particles[j].r = rb;
                if ra <= 0.0 {
                    alive[i] = false;
                }
                if rb <= 0.0 {
                    alive[j] = false;
                }
            }
        }
        if !changed {
            break;
        }
        rounds += 1;
    }
    let mut k = 0;
    particles.retain(|_| {
        k += 1;
        alive[k - 1]
    });
    (rounds, n0 - particles.len())
}

/// The largest `f64` below a positive `r`.
pub(crate) fn next_down(r: f64) -> f64 {
    f64::from_bits(r.to_bits() - 1)
}
