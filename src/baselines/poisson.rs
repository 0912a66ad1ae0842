//! Poisson-disk sampling with radii from the PSD: Bridson's active-list algorithm
//! (2007) extended to discs of several sizes, then a dart-throwing sweep to a maximal
//! state.
//!
//! A candidate of radius `r` (a fresh draw from the PSD each time) is accepted iff it
//! lies in the domain and `d >= r + r_j` for every accepted disc `j` (exact tests): this
//! is random sequential addition and never overlaps, so there is nothing to fix. (The
//! paper's authors' multi-radius variant tests only the neighbour's radius, so its discs
//! overlap; DESIGN.md, "Facts worth knowing".)
//!
//! 1. Seed: darts until one disc fits.
//! 2. Bridson: take a random active disc `a`; up to `attempts` times, draw `r` and a
//!    point in the annulus `[ra + r, 2 (ra + r)]` around it (Bridson's `[d, 2d]` with
//!    the pair's contact distance `d`); accept the first that fits, else retire `a`.
//! 3. Sweep: darts uniform over the bounding box, with radii from the PSD, until
//!    `sweep_failures` in a row are rejected (or the budget is spent): the packing is
//!    then maximal in the sense that a fresh candidate fits with probability about
//!    `1 / sweep_failures`.
//!
//! History rows: one per `history_every` candidates; `porosity` so far, `loss` the
//! acceptance rate over that window, `particles` so far.

use super::{BaselineError, DiscGrid, RawRun};
use crate::optimize::{BoundaryIndex, HistoryRow, Particle, Psd};
use crate::polygon::Domain;
use crate::predicates::Point2;
use rand::{Rng, SeedableRng};

/// Knobs of the Poisson-disk baseline.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PoissonOptions {
    /// Bridson's `k`: candidates around an active disc before it retires. Default: 30.
    pub attempts: usize,
    /// The sweep stops after this many rejections in a row. Default: 5000.
    pub sweep_failures: usize,
    /// Total candidates allowed (seed, Bridson and sweep together). Default: 2,000,000.
    pub max_candidates: usize,
    /// Candidates per history row. Default: 1000.
    pub history_every: usize,
}

impl Default for PoissonOptions {
    fn default() -> Self {
        PoissonOptions {
            attempts: 30,
            sweep_failures: 5000,
            max_candidates: 2_000_000,
            history_every: 1000,
        }
    }
}

/// State shared by the phases: accepted discs, their grid, the candidate counter.
struct Rsa<'a> {
    boundary: &'a BoundaryIndex,
    grid: DiscGrid,
    discs: Vec<Particle>,
    candidates: usize,
    window_accepted: usize,
    history: Vec<HistoryRow>,
    area: f64,
    covered: f64,
    history_every: usize,
}

impl Rsa<'_> {
    /// Tries one candidate; exact acceptance.
    fn try_add(&mut self, c: Point2, r: f64) -> bool {
        self.candidates += 1;
        let ok = self.grid.fits(&self.discs, self.boundary, &c, r);
        if ok {
            let p = Particle::new(c.x, c.y, r, r);
            self.grid.insert(self.discs.len(), &p);
            self.discs.push(p);
            self.covered += p.area();
            self.window_accepted += 1;
        }
        if self.candidates % self.history_every == 0 {
            self.history.push(HistoryRow {
                iteration: self.candidates,
                porosity: 1.0 - self.covered / self.area,
                loss: self.window_accepted as f64 / self.history_every as f64,
                particles: self.discs.len(),
                appended: 0,
            });
            self.window_accepted = 0;
        }
        ok
    }
}

/// Runs the Poisson-disk baseline (module documentation).
pub(crate) fn run(
    domain: &Domain,
    psd: &Psd,
    options: &PoissonOptions,
    seed: u64,
) -> Result<RawRun, BaselineError> {
    if options.attempts == 0 || options.sweep_failures == 0 || options.history_every == 0 {
        return Err(BaselineError::Option(
            "poisson: attempts, sweep_failures and history_every must be > 0".into(),
        ));
    }
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let boundary = BoundaryIndex::new(domain);
    let (lo, hi) = domain.bbox();
    let mut s = Rsa {
        boundary: &boundary,
        grid: DiscGrid::new(lo, hi, 2.0 * psd.max_radius()),
        discs: Vec::new(),
        candidates: 0,
        window_accepted: 0,
        history: Vec::new(),
        area: domain.area(),
        covered: 0.0,
        history_every: options.history_every,
    };
    let dart = |rng: &mut rand_pcg::Pcg64| {
        Point2::new(rng.gen_range(lo.x..=hi.x), rng.gen_range(lo.y..=hi.y))
    };
    // 1. Seed.
    while s.discs.is_empty() && s.candidates < options.max_candidates {
        let (c, r) = (dart(&mut rng), psd.sample(&mut rng));
        s.try_add(c, r);
    }
    // 2. Bridson's active list.
    let mut active: Vec<usize> = (0..s.discs.len()).collect();
    while !active.is_empty() && s.candidates < options.max_candidates {
        let k = rng.gen_range(0..active.len());
        let a = s.discs[active[k]];
        let mut placed = false;
        for _ in 0..options.attempts {
            let r = psd.sample(&mut rng);
            let contact = a.r + r;
            let rho = rng.gen_range(contact..=2.0 * contact);
            let theta = rng.gen_range(0.0..std::f64::consts::TAU);
            let c = Point2::new(a.x + rho * theta.cos(), a.y + rho * theta.sin());
            if s.try_add(c, r) {
                active.push(s.discs.len() - 1);
                placed = true;
                break;
            }
        }
        if !placed {
            active.swap_remove(k);
        }
    }
    // 3. Sweep to a maximal state.
    let mut failures = 0;
    while failures < options.sweep_failures && s.candidates < options.max_candidates {
        let (c, r) = (dart(&mut rng), psd.sample(&mut rng));
        if s.try_add(c, r) {
            failures = 0;
        } else {
            failures += 1;
        }
    }
    let work = s.candidates;
    Ok(RawRun {
        unfixed: s.discs.clone(),
        fixed: s.discs,
        fix_rounds: 0,
        dropped: 0,
        work,
        history: s.history,
    })
}
