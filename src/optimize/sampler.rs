//! The sampler. Method `ours` (the default) builds a valid start, jams it, and finishes
//! it; method `paper` is the paper's power-diagram optimization (`paper.rs`, with its
//! reading of the paper's ambiguities).
//!
//! The start of `ours` ([`Start`]):
//! - `front` (the default): an advancing-front packing (`optimize::front`), whose discs
//!   get stratified targets by rank of their radii. Its bulk is the densest start we have
//!   (`powerpack table` splits porosity into a boundary band and the bulk);
//! - `diagram`: a power diagram of weighted sites, optimized so that the inscribed
//!   circles of the cells are as large as their targets. Per iteration:
//!   1. the regular triangulation of the sites and its power cells restricted to the
//!      domain;
//!   2. each cell's certified maximum inscribed circle (MIC);
//!   3. a capacity step on the weights: cell `i` should cover `c t_i^2` of the area, with
//!      `c = area / sum t^2`; the weight moves by the area deficit over the derivative of
//!      the cell area in its weight, `sum_j l_ij / (2 d_ij)` (a diagonal Newton step on
//!      the concave dual of the capacity-constrained power diagram);
//!   4. each site moves towards its cell's MIC centre (rounder cells, larger discs);
//!   5. the common part of `w - t^2` is removed (power diagrams ignore it, and letting it
//!      drift is what stalls the paper's appending step);
//!   6. a site whose cell is empty is moved to a random point of the domain;
//!   7. every few iterations the target radii are handed out again by rank of the room
//!      each cell offers (the same multiset of radii).
//!
//!   Its discs are the MICs, with radius `min(MIC radius, target)`: inside their cells,
//!   hence inside the domain and apart.
//!
//!   Every cell and MIC is recomputed in every iteration, because every site moves and
//!   changes weight in every iteration. Measured on the bunny (499 sites, 60 iterations):
//!   even with sites frozen once their area was within 3 % of its share and their MIC
//!   centre within 3 % of their target radius, no site ever had itself and all its
//!   neighbours unchanged, so a cache of unchanged neighbourhoods would skip nothing.
//!
//! Then a compression (`jamming.rs`) inflates the discs towards their targets while a
//! FIRE relaxation removes the overlaps between discs and with the boundary: first with
//! one common scale, then each disc at its own pace, so one crowded spot does not hold
//! the others back. The targets are handed out again by the room each disc has and the
//! compression repeats (`swaps`). From `jamming::TILED_FROM` discs on, each compression
//! but the common-scale one runs tile by tile on every core (`jamming::compress_tiled`). A settle pass gives each disc exactly the room it has,
//! gaps (power centres of the discs' own power diagram) get extra discs drawn from the
//! distribution, and the targets are matched to the radii by rank. Several attempts with
//! different seeds (and, for the diagram start, site counts) run in parallel and the best
//! is kept.
//!
//! Target radii are stratified inverse-transform draws, so the bin fractions of the
//! targets follow the distribution to within one particle.
//!
//! Both starts are valid packings, the compression's precondition. Later positions and
//! radii are float constructions; the settle pass keeps a margin and the final packing
//! is checked with exact arithmetic before it is returned.

use super::metrics::{bin_rmspe, measure, HistoryRow, Metrics};
use super::packing::{Packing, Particle};
use super::psd::{Basis, Psd};
use crate::polygon::{Containment, Domain};
use crate::power::{RegularTriangulation, RestrictedCell};
use crate::predicates::{InputError, Point2, WeightedPoint};
use crate::skeleton::{convex_mic, polygon_mic_with, Circle, MicOptions};
use rand::{Rng, SeedableRng};
use std::ops::ControlFlow;

/// Which optimizer runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// This crate's method: a start ([`Start`]), then compression to jamming.
    Ours,
    /// Wang, Fujisawa and Mikawa's porosity optimization (Algorithm 1), see `paper.rs`.
    Paper,
}

/// Where method `ours` gets the packing its jamming stage starts from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Start {
    /// An advancing-front packing (`optimize::front`, the same construction as
    /// `--method front`), its radii matched by rank to stratified targets. Its bulk is
    /// denser than the diagram's (see `powerpack table`'s band/bulk column).
    Front,
    /// The capacity-constrained power diagram with MIC centring (`iterations` of it).
    Diagram,
}

/// Every knob of the sampler.
#[derive(Clone, Debug, serde::Serialize)]
#[non_exhaustive]
pub struct SampleOptions {
    /// The optimizer. Default: [`Method::Ours`].
    pub method: Method,
    /// What `ours` starts its jamming stage from. Default: [`Start::Front`].
    pub start: Start,
    /// For [`Start::Front`]: the radii the front draws ahead and tries largest first
    /// (`FrontOptions::pool`). Default: 48 (mean porosity over the table's shapes and
    /// seeds 1-3: 0.145 at 16, 0.142 at 32, 0.141 at 48, 0.140 at 64 with larger size
    /// errors; 0.165 at 128 with seed 1).
    pub front_pool: usize,
    /// Maximum number of iterations of the diagram stage (`ours` with [`Start::Diagram`],
    /// or `paper`). Default: 60.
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
    /// After the diagram stage: the budget of FIRE steps of each compression, which grows
    /// the discs towards their targets (first with one common scale, then each at its own
    /// pace) while relaxing overlaps between discs and with the boundary. 0 turns the
    /// compression off. Default: 60 000.
    pub jam_steps: usize,
    /// A compression's relaxation that has not cut its largest overlap by 1 % in this many
    /// FIRE steps counts as jammed (`JamOptions::stall_window`). Default: 25, since every
    /// compression here starts near jamming: on the table's shapes (seed 1) as dense as
    /// 100 (0.129 against 0.130) for about two thirds of the CPU.
    pub stall_window: usize,
    /// A compression level relaxes only around the growing discs when fewer than one in
    /// this many grow (`JamOptions::local_below`); 0: never. Default: 4. On the bunny
    /// scaled to 12 400 particles the defaults gave porosity 0.116 in 14 s of CPU, and a
    /// stall window of 100 with `local_below` 0 (`sample --thorough`) 0.111 in 57 s.
    pub local_below: usize,
    /// Rounds of handing the targets out again by the room each disc has after a
    /// compression, each followed by another compression; the best state is kept, and
    /// the rounds stop after half their number without a gain in disc area. 0 (the
    /// default) picks the count from the problem size: 40 000 / particles, between 20
    /// and 160, so small packings, where each round is cheap, get many (on the table's
    /// shapes 160 rounds gave a mean porosity about 0.01 below 20).
    pub swaps: usize,
    /// How far above its target a disc may grow where it has room, as a fraction of the
    /// target, never past the top of the target's bin. Default: 0.10.
    pub oversize: f64,
    /// Rounds of putting new discs into the largest gaps after the compression, each with
    /// a target from the bin furthest below its share of the count, followed by another
    /// compression; newcomers that do not reach 90 % of their target are taken out again.
    /// Default: 2.
    pub insert_rounds: usize,
    /// Independent attempts (seeds derived from `seed`; for the diagram start, site counts
    /// spread from `fill` to `fill_max`), run in parallel; the best packing is kept, scored
    /// by porosity plus a penalty for size errors beyond 8 % per particle or 4 % per bin.
    /// 0 (the default) picks the count from the problem size: 960 sites over all attempts,
    /// rounded down, at most 8, since small problems vary more from seed to seed and cost
    /// little; a problem over 480 sites (the default bunny has about 500) runs once, which
    /// keeps `sample bunny` on one core within its time goal. On the table's shapes this
    /// gave mean porosities 0.1279 / 0.1296 / 0.1299 over seeds 1-3, against
    /// 0.1279 / 0.1307 / 0.1299 with 600 rounded (1 000 rounded: 0.1274 / 0.1296 / 0.1291,
    /// but two attempts on the bunny, 2.4 s of CPU for the slower one).
    pub attempts: usize,
    /// The largest `fill` tried by the attempts. Default: 0.90.
    pub fill_max: f64,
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
    /// `paper` only: stop once the run is frozen (`paper.rs`: 20 iterations in a row
    /// whose appended sites were all removed at once, so nothing changed). The packing is
    /// the one a full run would end with, unless a later append got lucky. Default: true.
    pub stop_when_frozen: bool,
    /// Called with every progress event of the run (of its first attempt); returning
    /// `ControlFlow::Break(())` stops the run, which then fails with
    /// [`SampleError::Cancelled`]. Checked after each iteration and at each stage
    /// boundary. Default: none.
    #[serde(skip)]
    pub observer: Option<Observer>,
    /// Stop densifying at this porosity: the densest packing is thinned uniformly to it,
    /// keeping the PSD (`thinning.rs`). A target below the densest porosity reached is
    /// [`SampleError::Porosity`], after the run. Default: none (as dense as possible).
    pub target_porosity: Option<f64>,
    /// About this many discs: every radius of the PSD is scaled so that the estimated
    /// count (`budget.rs`, at the target porosity or the typical one) is this;
    /// [`SampleResult::psd_scale`] says by how much. Default: none (the PSD as given).
    pub target_count: Option<usize>,
    /// The most discs a run may be estimated to make before it starts
    /// ([`SampleError::OverBudget`] otherwise). Default: 2e7
    /// ([`super::budget::DEFAULT_MAX_PARTICLES`]).
    pub max_particles: usize,
}

/// A progress observer for [`SampleOptions::observer`].
#[derive(Clone)]
pub struct Observer(std::sync::Arc<dyn Fn(Progress) -> ControlFlow<()> + Send + Sync>);

impl Observer {
    pub fn new(f: impl Fn(Progress) -> ControlFlow<()> + Send + Sync + 'static) -> Self {
        Observer(std::sync::Arc::new(f))
    }
}

impl std::fmt::Debug for Observer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Observer(..)")
    }
}

impl Default for SampleOptions {
    fn default() -> Self {
        SampleOptions {
            method: Method::Ours,
            start: Start::Front,
            front_pool: 48,
            iterations: 60,
            initial: None,
            seed: 1,
            fill: 0.86,
            centering: 1.0,
            weight_step: 0.5,
            weight_cap: 0.25,
            convergence: 1e-4,
            patience: 60,
            reassign_every: 10,
            jam_steps: 60_000,
            stall_window: 25,
            local_below: 4,
            swaps: 0,
            insert_rounds: 2,
            oversize: 0.10,
            attempts: 0,
            fill_max: 0.90,
            fill_gaps: true,
            grow: true,
            stop_when_frozen: true,
            observer: None,
            target_porosity: None,
            target_count: None,
            max_particles: super::budget::DEFAULT_MAX_PARTICLES,
        }
    }
}

impl SampleOptions {
    pub fn with_method(mut self, m: Method) -> Self {
        self.method = m;
        self
    }
    pub fn with_start(mut self, s: Start) -> Self {
        self.start = s;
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
    pub fn with_stop_when_frozen(mut self, stop: bool) -> Self {
        self.stop_when_frozen = stop;
        self
    }
    /// `sample --thorough`: slower and denser on large packings (every compression level
    /// relaxes every disc, and a relaxation gets 100 steps, not 25, to cut its worst
    /// overlap by 1 %).
    pub fn with_thorough(mut self, on: bool) -> Self {
        if on {
            self.stall_window = 100;
            self.local_below = 0;
        }
        self
    }
    /// `iterations` if given, else the method's own count: the paper's
    /// [`PAPER_ITERATIONS`] for [`Method::Paper`], the default otherwise.
    pub fn with_iterations_or_method_default(self, iterations: Option<usize>) -> Self {
        match (iterations, self.method) {
            (Some(n), _) => self.with_iterations(n),
            (None, Method::Paper) => self.with_iterations(PAPER_ITERATIONS),
            (None, Method::Ours) => self,
        }
    }
    /// See [`SampleOptions::target_porosity`].
    pub fn with_target_porosity(mut self, porosity: Option<f64>) -> Self {
        self.target_porosity = porosity;
        self
    }
    /// See [`SampleOptions::target_count`].
    pub fn with_target_count(mut self, count: Option<usize>) -> Self {
        self.target_count = count;
        self
    }
    /// See [`SampleOptions::max_particles`].
    pub fn with_max_particles(mut self, limit: usize) -> Self {
        self.max_particles = limit;
        self
    }
    /// Reports progress to `f`, which may stop the run (see [`SampleOptions::observer`]).
    pub fn with_observer(
        mut self,
        f: impl Fn(Progress) -> ControlFlow<()> + Send + Sync + 'static,
    ) -> Self {
        self.observer = Some(Observer::new(f));
        self
    }
}

/// The iterations the paper runs (its Section 5) and `paper` runs by default.
pub const PAPER_ITERATIONS: usize = 3000;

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
    #[error("the run was stopped by its observer")]
    Cancelled,
    #[error("{0}")]
    OverBudget(#[from] super::budget::OverBudget),
    #[error("{0}")]
    Porosity(#[from] super::thinning::ThinningError),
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
    /// `paper` only: what its appending and removal did.
    pub paper: Option<PaperReport>,
    /// The factor on the PSD's radii ([`SampleOptions::target_count`]); 1 otherwise.
    pub psd_scale: f64,
    /// What the thinning to [`SampleOptions::target_porosity`] did, if one was asked.
    pub thinning: Option<super::thinning::Thinning>,
}

/// What a `paper` run's appending, removal and freeze detection did.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct PaperReport {
    /// Sites appended over the run.
    pub appended: usize,
    /// Sites removed (empty cell, or centroid outside the domain).
    pub removed: usize,
    /// Lloyd steps that moved a site to a random point of its cell because its centroid
    /// was outside the domain.
    pub rescued: usize,
    /// The iteration from which every iteration appended sites and removed exactly those
    /// (the freeze), if the run ended frozen.
    pub frozen_at: Option<usize>,
}

/// A random point strictly inside the domain (rejection sampling, exact containment).
pub(super) fn interior_point(domain: &Domain, rng: &mut impl Rng) -> Point2 {
    interior_point_by(domain, |q| domain.contains(q), rng)
}

/// [`interior_point`] with another exact containment test of the same domain (a
/// [`super::BoundaryIndex`], say): the same draws, the same point.
pub(super) fn interior_point_by(
    domain: &Domain,
    contains: impl Fn(&Point2) -> Containment,
    rng: &mut impl Rng,
) -> Point2 {
    let (lo, hi) = domain.bbox();
    loop {
        let q = Point2::new(rng.gen_range(lo.x..hi.x), rng.gen_range(lo.y..hi.y));
        if contains(&q) == Containment::Inside {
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
    // The disc is a certified lower bound either way; a gap of 1e-4 of the cell's size
    // costs nothing visible and saves most of the branch and bound.
    let options = MicOptions::default().with_rel_tolerance(CELL_MIC_TOLERANCE);
    polygon_mic_with(outer, &holes, &options)
        .or_else(|_| polygon_mic_with(outer, &[], &options))
        .ok()
}

/// The branch-and-bound gap of non-convex cells' inscribed circles, relative to the
/// cell's size.
const CELL_MIC_TOLERANCE: f64 = 1e-4;

/// What a run reports as it goes.
#[derive(Clone, Copy, Debug)]
pub enum Progress<'a> {
    /// An iteration of the diagram stage (of the first attempt) ended.
    Iteration(&'a HistoryRow),
    /// A later stage of the first attempt began.
    Stage(&'static str),
    /// The current stage has done `done` of at most `total` steps (the hand-out
    /// rounds, which may stop early).
    Steps { done: usize, total: usize },
}

/// Samples discs in `domain` following `psd`. `progress` is called after each iteration
/// (as is [`SampleOptions::observer`], with every event). [`crate::sample`] is the same
/// without the callback.
pub fn sample(
    domain: &Domain,
    psd: &Psd,
    options: &SampleOptions,
    mut progress: impl FnMut(&HistoryRow),
) -> Result<SampleResult, SampleError> {
    sample_reporting(domain, psd, options, |p| {
        if let Progress::Iteration(row) = p {
            progress(row)
        }
    })
}

/// [`sample`], reporting the later stages too (they take most of the time of `ours`).
pub fn sample_reporting(
    domain: &Domain,
    psd: &Psd,
    options: &SampleOptions,
    mut progress: impl FnMut(Progress),
) -> Result<SampleResult, SampleError> {
    let observer = options.observer.clone();
    sample_observed(domain, psd, options, &mut |p: Progress| {
        progress(p);
        match &observer {
            Some(o) => (o.0)(p),
            None => ControlFlow::Continue(()),
        }
    })
}

/// The run: the budget check (with the PSD scaled for a target count), the densest
/// packing, then the thinning to a target porosity; `progress` may stop it at each event.
fn sample_observed(
    domain: &Domain,
    psd: &Psd,
    options: &SampleOptions,
    progress: &mut dyn FnMut(Progress) -> ControlFlow<()>,
) -> Result<SampleResult, SampleError> {
    let plan = super::budget::plan(domain, psd, options)?;
    let psd = &plan.psd;
    let mut result = sample_densest(domain, psd, options, progress)?;
    result.psd_scale = plan.psd_scale;
    if let Some(target) = options.target_porosity {
        use super::thinning::{spread_out, thin_to_porosity};
        report(progress, Progress::Stage("thinning to the target porosity"))?;
        let mut particles = std::mem::take(&mut result.packing.particles);
        let done = thin_to_porosity(&mut particles, domain, psd, target, options.seed)?;
        report(progress, Progress::Stage("spreading the thinned discs"))?;
        spread_out(&mut particles, domain, super::thinning::SPREAD_ROUNDS)?;
        settle(&mut particles, domain, false);
        let thinned = finish(particles, domain, psd, Vec::new(), 0, 0, 0)?;
        result.packing = thinned.packing;
        result.metrics = thinned.metrics;
        result.shrunk += thinned.shrunk;
        result.thinning = Some(done);
    }
    Ok(result)
}

/// The densest packing the method makes.
fn sample_densest(
    domain: &Domain,
    psd: &Psd,
    options: &SampleOptions,
    progress: &mut dyn FnMut(Progress) -> ControlFlow<()>,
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
        let settings = super::paper::PaperSettings {
            initial: options
                .initial
                .unwrap_or(super::paper::AUTHORS_INITIAL_SITES),
            iterations: options.iterations.max(1),
            stop_when_frozen: options.stop_when_frozen,
        };
        let run = super::paper::run(domain, psd, settings, &mut rng, |row: &HistoryRow| {
            progress(Progress::Iteration(row))
        })?;
        if run.cancelled {
            return Err(SampleError::Cancelled);
        }
        let mut particles = run.particles;
        let iterations = run.history.len();
        // A float margin only (the MICs of two cells can touch): no other post-processing.
        settle(&mut particles, domain, false);
        let before = particles.len();
        particles.retain(|p| p.r > 0.0);
        let dropped = before - particles.len();
        let mut result = finish(
            particles,
            domain,
            psd,
            run.history,
            iterations,
            run.appended + run.removed,
            dropped,
        )?;
        result.paper = Some(PaperReport {
            appended: run.appended,
            removed: run.removed,
            rescued: run.rescued,
            frozen_at: run.frozen_at,
        });
        return Ok(result);
    }
    let k = match options.attempts {
        0 => (AUTO_ATTEMPT_SITES / n as f64).floor().clamp(1.0, 8.0) as usize,
        k => k,
    };
    if k == 1 {
        return attempt(domain, psd, options, n, options.seed, progress);
    }
    if !(options.fill_max >= options.fill && options.fill_max < 1.0) {
        return Err(SampleError::Option(format!(
            "fill_max must be in [fill, 1), got {}",
            options.fill_max
        )));
    }
    // Attempt k: its own seed and site count. The first runs here and reports progress;
    // the others run on the thread pool. Each is deterministic, so the choice is too.
    let setup = |i: usize| {
        let fill = options.fill + (options.fill_max - options.fill) * i as f64 / (k - 1) as f64;
        let n = options
            .initial
            .unwrap_or_else(|| (fill * area / psd.mean_disc_area()).round() as usize)
            .max(1);
        (
            n,
            options
                .seed
                .wrapping_add(0x9E37_79B9_7F4A_7C15u64.wrapping_mul(i as u64)),
        )
    };
    // In place: the scope's body (attempt 0, which reports progress) runs on this thread,
    // and a pool thread that calls `sample` runs the spawned attempts itself while it
    // waits, so calling from inside rayon's pool cannot deadlock.
    let mut rest: Vec<Option<Result<SampleResult, SampleError>>> = (1..k).map(|_| None).collect();
    // A stop of the first attempt stops the others at their next event.
    let stop = std::sync::atomic::AtomicBool::new(false);
    let first = rayon::in_place_scope(|scope| {
        for (slot, i) in rest.iter_mut().zip(1..k) {
            let (setup, stop) = (&setup, &stop);
            scope.spawn(move |_| {
                let (n, seed) = setup(i);
                *slot = Some(attempt(
                    domain,
                    psd,
                    options,
                    n,
                    seed,
                    &mut |_: Progress| {
                        if stop.load(std::sync::atomic::Ordering::Relaxed) {
                            ControlFlow::Break(())
                        } else {
                            ControlFlow::Continue(())
                        }
                    },
                ));
            });
        }
        let mut first_progress = |p: Progress| {
            let flow = progress(p);
            if flow.is_break() {
                stop.store(true, std::sync::atomic::Ordering::Relaxed);
            }
            flow
        };
        let first = attempt(domain, psd, options, n, options.seed, &mut first_progress);
        if first_progress(Progress::Stage("waiting for the other attempts")).is_break() {
            return Err(SampleError::Cancelled);
        }
        first
    });
    let rest = rest
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err(SampleError::Option("an attempt did not run".into()))));
    let mut best = first?;
    for r in rest {
        let r = r?;
        if score(&r.metrics) < score(&best.metrics) {
            best = r;
        }
    }
    Ok(best)
}

/// Sites over all attempts when their count is chosen automatically.
const AUTO_ATTEMPT_SITES: f64 = 960.0;

/// Particles times rounds of [`SampleOptions::swaps`] when their count is automatic.
const AUTO_SWAP_BUDGET: f64 = 40_000.0;

/// What the attempts are ranked by: porosity, plus a steep penalty for size errors beyond
/// what the goals allow (8 % per particle, 4 % per bin, each a little inside its goal).
fn score(m: &Metrics) -> f64 {
    m.porosity + 5.0 * (m.rmspe - 0.08).max(0.0) + 5.0 * (m.bin_rmspe - 0.04).max(0.0)
}

/// One run of `ours` with `n` sites and its own seed.
fn attempt(
    domain: &Domain,
    psd: &Psd,
    options: &SampleOptions,
    n: usize,
    seed: u64,
    progress: &mut dyn FnMut(Progress) -> ControlFlow<()>,
) -> Result<SampleResult, SampleError> {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let Stage {
        mut particles,
        history,
        iterations,
        relocated,
        mut dropped,
    } = match options.start {
        Start::Diagram => diagram_stage(domain, psd, options, n, &mut rng, progress)?,
        Start::Front => front_stage(domain, psd, options, seed, &mut rng, progress)?,
    };
    jamming_stage(domain, psd, options, &mut particles, &mut rng, progress)?;
    dropped += lift_or_drop_undersized(&mut particles, domain, psd);
    repair_bins(&mut particles, domain, psd);
    if options.reassign_every > 0 {
        reassign_by_rank(&mut particles);
    }
    finish(
        particles, domain, psd, history, iterations, relocated, dropped,
    )
}

/// The start of the jamming stage: discs apart and inside the domain, with targets.
struct Stage {
    particles: Vec<Particle>,
    history: Vec<HistoryRow>,
    iterations: usize,
    relocated: usize,
    dropped: usize,
}

/// [`Start::Front`]: the advancing front's discs, with stratified targets handed out by
/// rank of their radii and each radius cut to its target.
fn front_stage(
    domain: &Domain,
    psd: &Psd,
    options: &SampleOptions,
    seed: u64,
    rng: &mut impl Rng,
    progress: &mut dyn FnMut(Progress) -> ControlFlow<()>,
) -> Result<Stage, SampleError> {
    use super::front::{self, FrontError, FrontOptions};
    report(progress, Progress::Stage("advancing front"))?;
    // A larger pool than the baseline's: a denser front, whose size error the targets
    // and the compression then take out.
    let fo = FrontOptions {
        pool: options.front_pool,
        ..Default::default()
    };
    let raw = front::run(domain, psd, &fo, seed).map_err(|e| match e {
        FrontError::NothingFits => SampleError::NothingFits,
        e => SampleError::Option(e.to_string()),
    })?;
    let mut particles = raw.discs;
    let targets = stratified_targets(psd, particles.len(), rng);
    for (p, t) in particles.iter_mut().zip(targets) {
        p.target_r = t;
    }
    reassign_by_rank(&mut particles);
    for p in &mut particles {
        p.r = p.r.min(p.target_r);
    }
    Ok(Stage {
        particles,
        history: raw.history,
        iterations: 0,
        relocated: 0,
        dropped: 0,
    })
}

/// [`Start::Diagram`]: `iterations` of the capacity-constrained power diagram; its discs
/// are the cells' MICs, cut to their targets.
fn diagram_stage(
    domain: &Domain,
    psd: &Psd,
    options: &SampleOptions,
    n: usize,
    rng: &mut impl Rng,
    progress: &mut dyn FnMut(Progress) -> ControlFlow<()>,
) -> Result<Stage, SampleError> {
    let area = domain.area();
    let mut targets = stratified_targets(psd, n, rng);
    let mut pos: Vec<Point2> = (0..n).map(|_| interior_point(domain, rng)).collect();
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
        // The cells' inscribed circles are independent: spread them over the cores.
        let mics: Vec<Option<Circle>> = {
            use rayon::prelude::*;
            diagram
                .cells
                .par_iter()
                .with_min_len(64)
                .map(|c| c.as_ref().and_then(cell_mic))
                .collect()
        };
        let mut loss = 0.0;
        for i in 0..n {
            let Some(cell) = &diagram.cells[i] else {
                discs[i] = None;
                pos[i] = interior_point(domain, rng);
                w[i] = targets[i] * targets[i];
                relocated += 1;
                continue;
            };
            discs[i] = mics[i];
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
            appended: 0,
        };
        report(progress, Progress::Iteration(&row))?;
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
    Ok(Stage {
        particles,
        history,
        iterations,
        relocated,
        dropped,
    })
}

/// Compression, hand-out rounds, gap insertion, settle and gap filling (module docs).
fn jamming_stage(
    domain: &Domain,
    psd: &Psd,
    options: &SampleOptions,
    particles: &mut Vec<Particle>,
    rng: &mut impl Rng,
    progress: &mut dyn FnMut(Progress) -> ControlFlow<()>,
) -> Result<(), SampleError> {
    if options.jam_steps > 0 {
        let jam = super::jamming::JamOptions {
            total_steps: options.jam_steps,
            stall_window: options.stall_window,
            local_below: options.local_below,
            ..Default::default()
        };
        let start =
            particles.iter().map(|p| p.r / p.target_r).sum::<f64>() / particles.len().max(1) as f64;
        report(progress, Progress::Stage("compressing"))?;
        super::jamming::compress_common(particles, domain, start, &jam);
        let c = caps(particles, psd, options.oversize);
        // Large packings are compressed tile by tile on every core (small ones whole);
        // this pass's tiles are shifted against those of the first hand-out round.
        super::jamming::compress_tiled(particles, domain, &c, &jam, 1);
        report(progress, Progress::Stage("handing out targets by room"))?;
        // Each round can undo some of the last one's gains: keep the best state, and stop
        // after half the rounds without a gain.
        let covered = |ps: &[Particle]| ps.iter().map(|p| p.r * p.r).sum::<f64>();
        let (mut best, mut best_covered, mut idle) = (particles.clone(), covered(particles), 0);
        let rounds = match options.swaps {
            0 => (AUTO_SWAP_BUDGET / particles.len().max(1) as f64)
                .round()
                .clamp(20.0, 160.0) as usize,
            k => k,
        };
        for round in 0..rounds {
            report(
                progress,
                Progress::Steps {
                    done: round,
                    total: rounds,
                },
            )?;
            swap_targets_by_room(particles, domain);
            let c = caps(particles, psd, options.oversize);
            super::jamming::compress_tiled(particles, domain, &c, &jam, round);
            let now = covered(particles);
            if now > best_covered {
                (best, best_covered, idle) = (particles.clone(), now, 0);
            } else {
                idle += 1;
                if idle >= (rounds / 2).max(2) {
                    break;
                }
            }
        }
        *particles = best;
        report(progress, Progress::Stage("inserting discs into gaps"))?;
        for _ in 0..options.insert_rounds {
            let before = particles.len();
            let added = insert_in_gaps(particles, domain, psd, rng);
            if added == 0 {
                break;
            }
            let c = caps(particles, psd, options.oversize);
            super::jamming::compress_tiled(particles, domain, &c, &jam, 0);
            // Keep the newcomers that grew close to their targets; the others would
            // only carry size error.
            let mut k = 0;
            particles.retain(|p| {
                k += 1;
                k <= before || p.r >= INSERT_KEEP * p.target_r
            });
            if particles.len() == before {
                break;
            }
        }
    }
    settle(particles, domain, options.grow);
    report(progress, Progress::Stage("filling gaps, exact check"))?;
    if options.fill_gaps {
        // New discs open new gaps next to them: a second round finds those.
        for _ in 0..2 {
            fill_gaps(particles, domain, psd, rng);
        }
    }
    Ok(())
}

/// Reports `p`; an observer's stop is [`SampleError::Cancelled`].
fn report(
    progress: &mut dyn FnMut(Progress) -> ControlFlow<()>,
    p: Progress,
) -> Result<(), SampleError> {
    match progress(p) {
        ControlFlow::Continue(()) => Ok(()),
        ControlFlow::Break(()) => Err(SampleError::Cancelled),
    }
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
        paper: None,
        psd_scale: 1.0,
        thinning: None,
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

/// `n` target radii by inverse transform of stratified uniforms (one in each of `n` equal
/// slices of [0, 1), in random order): the bin fractions of the targets then match the
/// distribution to within one particle, where independent draws would miss a 10 % bin
/// by about 13 % of its size at 500 particles.
fn stratified_targets(psd: &Psd, n: usize, rng: &mut impl Rng) -> Vec<f64> {
    let mut t: Vec<f64> = (0..n)
        .map(|k| psd.quantile((k as f64 + rng.gen::<f64>()) / n as f64))
        .collect();
    rand::seq::SliceRandom::shuffle(t.as_mut_slice(), rng);
    t
}

/// Discs that ended below the distribution's smallest radius belong to no bin: each grows
/// to that radius when its room allows, and is dropped otherwise (empty ones too).
/// Returns how many were dropped.
fn lift_or_drop_undersized(particles: &mut Vec<Particle>, domain: &Domain, psd: &Psd) -> usize {
    let least = psd.min_radius();
    let margin = settle_margin(domain);
    let grid = DiscGrid::new(domain, gap_reach(particles, psd), particles);
    for i in 0..particles.len() {
        if particles[i].r < least && grid.room_except(particles, domain, i, margin) >= least {
            particles[i].r = least;
        }
    }
    let before = particles.len();
    particles.retain(|p| p.r >= least && p.r > 0.0);
    before - particles.len()
}

/// Moves discs between neighbouring bins when one holds fewer radii than its share and
/// the other more: up, a disc whose room reaches the upper bin's lower edge grows to
/// exactly that edge, those needing the least growth first (growing into its own room
/// never creates an overlap), or, when the room falls short, the discs in its way shrink
/// within their bins to make it ([`DiscGrid::squeeze_for`]); down, a disc just above the
/// edge shrinks to just below it.
fn repair_bins(particles: &mut [Particle], domain: &Domain, psd: &Psd) {
    let bins = psd.bins();
    let probs = psd.bin_probabilities();
    let n = particles.len() as f64;
    let mut counts = vec![0usize; bins.len()];
    for p in particles.iter() {
        if let Some(b) = psd.bin_index(p.r) {
            counts[b] += 1;
        }
    }
    let fractions =
        |counts: &[usize]| -> Vec<f64> { counts.iter().map(|&c| c as f64 / n).collect() };
    let margin = settle_margin(domain);
    let grid = DiscGrid::new(domain, gap_reach(particles, psd), particles);
    for b in 1..bins.len() {
        let edge = bins[b].0;
        let mut below: Vec<usize> = (0..particles.len())
            .filter(|&i| psd.bin_index(particles[i].r) == Some(b - 1) && particles[i].r < edge)
            .collect();
        below.sort_by(|&x, &y| particles[y].r.total_cmp(&particles[x].r).then(x.cmp(&y)));
        for i in below {
            let lagging = (counts[b] as f64) < probs[b] * n - 0.5;
            let surplus = counts[b - 1] as f64 > probs[b - 1] * n + 0.5;
            if !(lagging && surplus) {
                break;
            }
            // Squeezing costs disc area: only when the bins miss by more than the
            // attempts' allowance.
            if grid.room_except(particles, domain, i, margin) >= edge
                || (bin_rmspe(&fractions(&counts), &probs) > SQUEEZE_ABOVE
                    && grid.squeeze_for(particles, domain, psd, i, edge, margin))
            {
                particles[i].r = edge;
                counts[b - 1] -= 1;
                counts[b] += 1;
            }
        }
        // The other way: a lagging lower bin takes the discs of a crowded upper bin that
        // sit just above the edge, shrunk (by at most 10 %) to just below it.
        let mut above: Vec<usize> = (0..particles.len())
            .filter(|&i| {
                let r = particles[i].r;
                psd.bin_index(r) == Some(b) && r >= edge && 0.9 * r < edge
            })
            .collect();
        above.sort_by(|&x, &y| particles[x].r.total_cmp(&particles[y].r).then(x.cmp(&y)));
        let just_below = f64::from_bits(edge.to_bits() - 1);
        for i in above {
            let lagging = (counts[b - 1] as f64) < probs[b - 1] * n - 0.5;
            let surplus = counts[b] as f64 > probs[b] * n + 0.5;
            if !(lagging && surplus) || psd.bin_index(just_below) != Some(b - 1) {
                break;
            }
            particles[i].r = just_below;
            counts[b] -= 1;
            counts[b - 1] += 1;
        }
    }
}

/// Hands the targets out again by rank of the radii obtained (the same multiset): the
/// pairing that keeps the per-particle size error smallest.
fn reassign_by_rank(particles: &mut [Particle]) {
    let mut order: Vec<usize> = (0..particles.len()).collect();
    order.sort_by(|&a, &b| particles[a].r.total_cmp(&particles[b].r).then(a.cmp(&b)));
    let mut sorted: Vec<f64> = particles.iter().map(|p| p.target_r).collect();
    sorted.sort_by(f64::total_cmp);
    for (rank, &i) in order.iter().enumerate() {
        particles[i].target_r = sorted[rank];
    }
}

/// Largest-gap insertion: the power centres of the discs' power diagram (weights r^2)
/// are the centres of the locally largest empty circles. Each gap, largest first, gets a
/// disc at its full target, with the target drawn (within the room left by all discs,
/// including those just added, and the boundary, with the settle margin) from the bin
/// furthest below its share of the count; gaps where only bins that have their share
/// would fit stay empty, so the bin fractions stay on the distribution.
fn fill_gaps(particles: &mut Vec<Particle>, domain: &Domain, psd: &Psd, rng: &mut impl Rng) {
    let mut balance = BinBalance::new(psd, particles);
    let margin = settle_margin(domain);
    let mut grid = DiscGrid::new(domain, gap_reach(particles, psd), particles);
    for (_, q) in largest_gaps(particles, domain, psd.min_radius()) {
        let room = grid.room(particles, domain, &q, margin);
        if room < psd.min_radius() {
            continue;
        }
        if let Some(t) = balance.pick(psd, room, room, rng) {
            grid.push(particles.len(), &q);
            particles.push(Particle::new(q.x, q.y, t, t));
        }
    }
}

/// The gaps of a packing with room for at least `min_room`, largest first: the power
/// centres of the discs' power diagram (weights r^2), the centres of the locally largest
/// empty circles, with the room each leaves to the three discs around it.
fn largest_gaps(particles: &[Particle], domain: &Domain, min_room: f64) -> Vec<(f64, Point2)> {
    let sites: Vec<WeightedPoint> = particles
        .iter()
        .map(|p| WeightedPoint::new(p.x, p.y, p.r * p.r))
        .collect();
    let Ok(tri) = RegularTriangulation::new(&sites) else {
        return Vec::new();
    };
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
            (g >= min_room).then_some((g, q))
        })
        .collect();
    gaps.sort_by(|a, b| b.0.total_cmp(&a.0));
    gaps
}

/// Cell size of a [`DiscGrid`] for discs up to the distribution's largest (or the largest
/// disc present, if that is larger).
fn gap_reach(particles: &[Particle], psd: &Psd) -> f64 {
    2.0 * psd
        .max_radius()
        .max(particles.iter().map(|p| p.r).fold(0.0, f64::max))
}

/// The settle margin in the domain's coordinates (see [`SETTLE_MARGIN`]).
fn settle_margin(domain: &Domain) -> f64 {
    let (lo, hi) = domain.bbox();
    SETTLE_MARGIN * lo.x.abs().max(lo.y.abs()).max(hi.x.abs()).max(hi.y.abs())
}

/// Hands the targets out again by rank of the room each disc has where it stands (the
/// largest radius it could take without moving, given the others' radii and the
/// boundary), then shrinks each disc to fit that room: large targets move to where
/// there is space, and the growth pass that follows inflates them from there.
fn swap_targets_by_room(particles: &mut [Particle], domain: &Domain) {
    let n = particles.len();
    let margin = settle_margin(domain);
    let reach = 2.0
        * particles
            .iter()
            .map(|p| p.r.max(p.target_r))
            .fold(0.0, f64::max);
    let grid = DiscGrid::new(domain, reach, particles);
    let room: Vec<f64> = {
        use rayon::prelude::*;
        (0..n)
            .into_par_iter()
            .with_min_len(1024)
            .map(|i| grid.room_except(particles, domain, i, margin))
            .collect()
    };
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| room[a].total_cmp(&room[b]).then(a.cmp(&b)));
    let mut sorted: Vec<f64> = particles.iter().map(|p| p.target_r).collect();
    sorted.sort_by(f64::total_cmp);
    for (rank, &i) in order.iter().enumerate() {
        let p = &mut particles[i];
        p.target_r = sorted[rank];
        p.r = p.r.min(p.target_r).min(room[i].max(0.0));
    }
}

/// How large each disc may grow: `1 + oversize` times its target, but never past the top
/// of its target's bin, so growing never moves a disc into another bin.
fn caps(particles: &[Particle], psd: &Psd, oversize: f64) -> Vec<f64> {
    let bins = psd.bins();
    particles
        .iter()
        .map(|p| {
            let t = p.target_r;
            let top = psd.bin_index(t).map_or(t, |b| bins[b].1);
            // The top edge itself counts in the next bin up, except for the last bin.
            let top = if top < psd.max_radius() && top > 0.0 {
                f64::from_bits(top.to_bits() - 1)
            } else {
                top
            };
            ((1.0 + oversize) * t).min(top).max(t)
        })
        .collect()
}

/// The count of targets per bin, to pick new discs' targets where the count lags most.
struct BinBalance {
    bins: Vec<(f64, f64, f64)>,
    probs: Vec<f64>,
    counts: Vec<usize>,
}

impl BinBalance {
    fn new(psd: &Psd, particles: &[Particle]) -> BinBalance {
        let bins = psd.bins();
        let mut counts = vec![0; bins.len()];
        for p in particles {
            if let Some(b) = psd.bin_index(p.target_r) {
                counts[b] += 1;
            }
        }
        BinBalance {
            bins,
            probs: psd.bin_probabilities(),
            counts,
        }
    }

    /// A target for one more disc: from the bin furthest below its share of the count
    /// among the bins starting at or below `start_below`, drawn within that bin up to
    /// `at_most`. `None` when every such bin already has its share.
    fn pick(
        &mut self,
        psd: &Psd,
        start_below: f64,
        at_most: f64,
        rng: &mut impl Rng,
    ) -> Option<f64> {
        let total = self.counts.iter().sum::<usize>() as f64 + 1.0;
        let deficit = |b: usize| self.probs[b] * total - self.counts[b] as f64;
        let bin = (0..self.bins.len())
            .filter(|&b| self.bins[b].0 <= start_below && self.bins[b].0 <= at_most)
            .max_by(|&a, &b| deficit(a).total_cmp(&deficit(b)).then(b.cmp(&a)))?;
        if deficit(bin) <= 0.0 {
            return None;
        }
        let (lo, hi, _) = self.bins[bin];
        let below: f64 = self.probs[..bin].iter().sum();
        // The part of the bin's count up to `at_most`: linear in radius by count; by
        // mass the count density within a bin goes as 1 / r^2, and the CDF says.
        let part = if hi <= lo {
            1.0
        } else if psd.basis() == Basis::Count {
            ((at_most - lo) / (hi - lo)).clamp(0.0, 1.0)
        } else {
            ((psd.cdf(at_most) - below) / self.probs[bin]).clamp(0.0, 1.0)
        };
        let t = psd
            .quantile(below + rng.gen::<f64>() * part * self.probs[bin])
            .min(at_most);
        self.counts[bin] += 1;
        Some(t)
    }
}

/// The fraction of its target an inserted disc must reach to be kept.
const INSERT_KEEP: f64 = 0.9;

/// Puts new discs into the gaps of a packing, each at the radius its room allows, for the
/// compression that follows to inflate by pushing its neighbours aside. The gaps are the
/// power centres of the discs' power diagram (weights r^2), the centres of the locally
/// largest empty circles; those with room for half the smallest radius count, largest
/// first. Each gets a target from the bin furthest below its share of the count among
/// the bins that start below twice its room, so the bin fractions stay on the
/// distribution. Returns how many were added.
fn insert_in_gaps(
    particles: &mut Vec<Particle>,
    domain: &Domain,
    psd: &Psd,
    rng: &mut impl Rng,
) -> usize {
    let min_room = 0.5 * psd.min_radius();
    let gaps = largest_gaps(particles, domain, min_room);
    let margin = settle_margin(domain);
    let mut balance = BinBalance::new(psd, particles);
    let mut grid = DiscGrid::new(domain, gap_reach(particles, psd), particles);
    let mut added = 0;
    for (_, q) in gaps {
        let room = grid.room(particles, domain, &q, margin);
        if room < min_room {
            continue;
        }
        let Some(t) = balance.pick(psd, 2.0 * room, f64::INFINITY, rng) else {
            continue;
        };
        grid.push(particles.len(), &q);
        particles.push(Particle {
            x: q.x,
            y: q.y,
            r: room.min(t),
            target_r: t,
        });
        added += 1;
    }
    added
}

/// Discs by grid cell, for the room left at a point.
struct DiscGrid {
    lo: Point2,
    reach: f64,
    cols: usize,
    rows: usize,
    cells: Vec<Vec<usize>>,
}

impl DiscGrid {
    fn new(domain: &Domain, reach: f64, particles: &[Particle]) -> DiscGrid {
        let (lo, hi) = domain.bbox();
        let cols = (((hi.x - lo.x) / reach).ceil() as usize).max(1);
        let rows = (((hi.y - lo.y) / reach).ceil() as usize).max(1);
        let mut g = DiscGrid {
            lo,
            reach,
            cols,
            rows,
            cells: vec![Vec::new(); cols * rows],
        };
        for (i, p) in particles.iter().enumerate() {
            g.push(i, &p.centre());
        }
        g
    }
    fn cell(&self, q: &Point2) -> (usize, usize) {
        let cx = (((q.x - self.lo.x) / self.reach).max(0.0) as usize).min(self.cols - 1);
        let cy = (((q.y - self.lo.y) / self.reach).max(0.0) as usize).min(self.rows - 1);
        (cx, cy)
    }
    fn push(&mut self, i: usize, q: &Point2) {
        let (cx, cy) = self.cell(q);
        self.cells[cy * self.cols + cx].push(i);
    }

    /// The discs in the 3 x 3 cells around `q`: every disc that can touch a disc at `q`.
    fn near(&self, q: &Point2) -> impl Iterator<Item = usize> + '_ {
        let (cx, cy) = self.cell(q);
        (cy.saturating_sub(1)..=(cy + 1).min(self.rows - 1)).flat_map(move |gy| {
            (cx.saturating_sub(1)..=(cx + 1).min(self.cols - 1))
                .flat_map(move |gx| self.cells[gy * self.cols + gx].iter().copied())
        })
    }

    /// The radius a disc at `q` could take, the discs as they are.
    fn room(&self, particles: &[Particle], domain: &Domain, q: &Point2, margin: f64) -> f64 {
        let mut room = domain.distance_to_boundary_approx(q) - margin;
        for j in self.near(q) {
            let p = &particles[j];
            let d = ((p.x - q.x).powi(2) + (p.y - q.y).powi(2)).sqrt();
            room = room.min(d - p.r - margin);
        }
        room
    }

    /// Makes room for disc `i` to take radius `r` where it stands by shrinking the discs
    /// in its way, each by at most [`SQUEEZE`] of its radius and never out of its bin.
    /// Returns false, changing nothing, when that is not enough or the boundary is in the
    /// way. Shrinking never creates an overlap, and `i` then fits its room.
    fn squeeze_for(
        &self,
        particles: &mut [Particle],
        domain: &Domain,
        psd: &Psd,
        i: usize,
        r: f64,
        margin: f64,
    ) -> bool {
        let q = particles[i].centre();
        if domain.distance_to_boundary_approx(&q) - margin < r {
            return false;
        }
        let mut squeezed = Vec::new();
        for j in self.near(&q).filter(|&j| j != i) {
            let p = &particles[j];
            let d = ((p.x - q.x).powi(2) + (p.y - q.y).powi(2)).sqrt();
            let fits = d - r - margin;
            if fits >= p.r {
                continue;
            }
            if fits < (1.0 - SQUEEZE) * p.r || psd.bin_index(fits) != psd.bin_index(p.r) {
                return false;
            }
            squeezed.push((j, fits));
        }
        for (j, fits) in squeezed {
            particles[j].r = fits;
        }
        true
    }

    /// The radius disc `i` could take where it stands, the others as they are.
    fn room_except(&self, particles: &[Particle], domain: &Domain, i: usize, margin: f64) -> f64 {
        let q = particles[i].centre();
        let mut room = domain.distance_to_boundary_approx(&q) - margin;
        for j in self.near(&q).filter(|&j| j != i) {
            let p = &particles[j];
            let d = ((p.x - q.x).powi(2) + (p.y - q.y).powi(2)).sqrt();
            room = room.min(d - p.r - margin);
        }
        room
    }
}

/// The most a neighbour shrinks, as a fraction of its radius, to let a disc grow into a
/// lagging bin (the same bound as a disc shrunk into a lagging lower bin).
const SQUEEZE: f64 = 0.1;

/// The bin RMSPE above which [`repair_bins`] squeezes neighbours: the allowance of the
/// attempts' score. Squeezing always cost disc area on the table's shapes, so it is kept
/// for packings that would otherwise miss the bin goal (5 %).
const SQUEEZE_ABOVE: f64 = 0.04;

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
    let margin = settle_margin(domain);
    let reach = 2.0
        * particles
            .iter()
            .map(|p| p.target_r.max(p.r))
            .fold(0.0, f64::max);
    let grid = DiscGrid::new(domain, reach, particles);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| {
        let (pa, pb) = (&particles[a], &particles[b]);
        (pa.r / pa.target_r).total_cmp(&(pb.r / pb.target_r))
    });
    for i in order {
        let p = particles[i];
        let cap = if grow { p.target_r.max(p.r) } else { p.r };
        let room = grid.room_except(particles, domain, i, margin);
        particles[i].r = cap.min(room).max(0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stratified_targets_follow_the_bins_to_one_particle() {
        let psd = Psd::parse("paper").unwrap();
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        for n in [10, 99, 500] {
            let t = stratified_targets(&psd, n, &mut rng);
            let f = psd.bin_fractions(&t);
            for (got, want) in f.iter().zip(psd.bin_probabilities()) {
                assert!(
                    (got - want).abs() * n as f64 <= 1.0 + 1e-9,
                    "{n}: {got} {want}"
                );
            }
        }
    }

    #[test]
    fn caps_never_lift_a_disc_into_the_next_bin() {
        let psd = Psd::parse("paper").unwrap();
        let ps: Vec<Particle> = [20.0, 29.0, 29.99, 30.0, 79.0, 140.0, 150.0]
            .iter()
            .map(|&t| Particle::new(0.0, 0.0, t, t))
            .collect();
        for (p, c) in ps.iter().zip(caps(&ps, &psd, 0.1)) {
            assert!(c >= p.target_r && c <= 1.1 * p.target_r + 1e-9);
            assert_eq!(
                psd.bin_index(c),
                psd.bin_index(p.target_r),
                "{}",
                p.target_r
            );
        }
    }

    #[test]
    fn repair_moves_edge_discs_into_lagging_bins_without_overlaps() {
        let psd = Psd::parse("paper").unwrap();
        let side = 2000.0;
        let domain = Domain::new(
            vec![
                Point2::new(0.0, 0.0),
                Point2::new(side, 0.0),
                Point2::new(side, side),
                Point2::new(0.0, side),
            ],
            vec![],
        )
        .unwrap();
        // Ten discs just under the small bin's top, far apart; a pair that touches; and a
        // disc that the wall keeps from reaching the middle bin.
        let mut ps: Vec<Particle> = (0..10)
            .map(|k| Particle::new(100.0 + 150.0 * k as f64, 500.0, 29.0, 29.0))
            .collect();
        ps.push(Particle::new(1000.0, 1000.0, 29.5, 29.5));
        ps.push(Particle::new(1059.0, 1000.0, 29.5, 29.5));
        ps.push(Particle::new(29.9, 1500.0, 29.8, 29.8));
        repair_bins(&mut ps, &domain, &psd);
        let f = psd.bin_fractions(&ps.iter().map(|p| p.r).collect::<Vec<_>>());
        assert!(f[1] > 0.3, "{f:?}");
        // The first of the touching pair grows by squeezing the second, which stays in
        // its bin; the second cannot squeeze the first back out of the middle bin.
        assert_eq!(ps[10].r, 30.0);
        assert!(
            (ps[11].r - 29.0).abs() < 1e-6 && ps[11].r < 29.0,
            "{}",
            ps[11].r
        );
        // Growing the disc at the wall would cross the boundary.
        assert_eq!(ps[12].r, 29.8);
        assert!(ps[..10].iter().all(|p| p.r == 30.0 || p.r == 29.0));
        Packing::new(ps).validate(&domain).unwrap();
    }

    #[test]
    fn undersized_discs_grow_to_the_smallest_radius_or_go() {
        let psd = Psd::parse("paper").unwrap();
        let domain = Domain::new(
            vec![
                Point2::new(0.0, 0.0),
                Point2::new(1000.0, 0.0),
                Point2::new(1000.0, 1000.0),
                Point2::new(0.0, 1000.0),
            ],
            vec![],
        )
        .unwrap();
        let mut ps = vec![
            // Room to grow to 20.
            Particle::new(100.0, 100.0, 19.0, 21.0),
            // Squeezed between two discs 60 apart: no room for 20.
            Particle::new(500.0, 500.0, 19.0, 21.0),
            Particle::new(470.0, 500.0, 10.9, 21.0),
            Particle::new(530.0, 500.0, 10.9, 21.0),
            Particle::new(800.0, 800.0, 25.0, 25.0),
        ];
        let dropped = lift_or_drop_undersized(&mut ps, &domain, &psd);
        assert_eq!(ps[0].r, 20.0);
        assert_eq!(dropped, 3, "{ps:?}");
        assert!(ps.iter().all(|p| psd.bin_index(p.r).is_some()));
        Packing::new(ps).validate(&domain).unwrap();
    }

    #[test]
    fn bin_balance_fills_the_lagging_bin_within_the_room() {
        let psd = Psd::parse("paper").unwrap();
        // Ten small discs, no others: the medium bin lags most.
        let ps: Vec<Particle> = (0..10)
            .map(|_| Particle::new(0.0, 0.0, 25.0, 25.0))
            .collect();
        let mut b = BinBalance::new(&psd, &ps);
        let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
        let t = b.pick(&psd, 50.0, 50.0, &mut rng).unwrap();
        assert!((30.0..=50.0).contains(&t), "{t}");
        // Only the small bin fits, and it has more than its share: nothing.
        assert!(b.pick(&psd, 25.0, 25.0, &mut rng).is_none());
    }
}
