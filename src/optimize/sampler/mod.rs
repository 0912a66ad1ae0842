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
//! On a periodic cell ([`Domain::periodic`]) every stage works on the torus: the front
//! and the compression use minimum images and have no walls, the room of a disc is
//! measured to the nearest image of each neighbour, the gaps come from the power diagram
//! of the discs and their images across the seams, and the exact check tests every image
//! pair. The largest disc must fit half the cell ([`super::periodic::CellTooSmall`]);
//! the diagram start, method `paper` and a target porosity are not offered there.
//!
//! Both starts are valid packings, the compression's precondition. Later positions and
//! radii are float constructions; the settle pass keeps a margin and the final packing
//! is checked with exact arithmetic before it is returned.

use super::metrics::{measure, HistoryRow, Metrics};
use super::packing::{Packing, Particle};
use super::psd::Psd;
use crate::polygon::Domain;
use crate::predicates::InputError;
use rand::SeedableRng;
use std::ops::ControlFlow;

mod bins;
mod compression;
mod gaps;
mod handouts;
mod settle;
mod start;

use bins::{lift_or_drop_undersized, repair_bins};
use compression::jamming_stage;
use handouts::reassign_by_rank;
use settle::settle;
use start::{diagram_stage, front_stage, Stage};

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
    /// scaled to 12 900 discs (compressed tile by tile) the defaults give porosity 0.1106
    /// in 18 s of CPU, and a stall window of 100 with `local_below` 0 (`sample
    /// --thorough`) 0.1112 in 46 s; before the tiles, 0.116 in 14 s against 0.111 in 57 s.
    pub local_below: usize,
    /// Rounds of handing the targets out again by the room each disc has after a
    /// compression, each followed by another compression; the best state is kept, and
    /// the rounds stop after half their number without a gain in disc area. 0 (the
    /// default) picks the count from the problem size: 40 000 / particles, between 20
    /// and 160, so small packings, where each round is cheap, get many (on the table's
    /// shapes 160 rounds gave a mean porosity about 0.01 below 20). On a periodic cell 0
    /// means [`PERIODIC_SWAPS`], the most the rule gives (no wall band there: the rounds
    /// keep paying).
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
    /// `sample --thorough`: slower (every compression level relaxes every disc, and a
    /// relaxation gets 100 steps, not 25, to cut its worst overlap by 1 %); no longer
    /// denser on packings that are compressed tile by tile (README, "At DEM scale").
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
    #[error("{0}")]
    CellTooSmall(#[from] super::periodic::CellTooSmall),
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

/// Rounds of [`SampleOptions::swaps`] on a periodic cell when their count is automatic:
/// the most the size rule gives. The 3000 x 3000 cell with `paper` (about 800 discs),
/// seeds 1-3: porosity 0.1030 / 0.1007 / 0.1054 with the rule's 50 rounds,
/// 0.0986 / 0.0960 / 0.0999 with 160.
pub const PERIODIC_SWAPS: usize = 160;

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
    let periodic_options;
    let options = if domain.period().is_some() {
        super::periodic::check_fits(domain, psd)?;
        let unsupported = if options.method == Method::Paper {
            Some("method paper")
        } else if options.start == Start::Diagram {
            Some("the diagram start")
        } else if options.target_porosity.is_some() {
            Some("a target porosity")
        } else {
            None
        };
        if let Some(what) = unsupported {
            return Err(SampleError::Option(format!(
                "{what} is not offered on a periodic cell (method ours, front start only)"
            )));
        }
        periodic_options = SampleOptions {
            swaps: match options.swaps {
                0 => PERIODIC_SWAPS,
                k => k,
            },
            ..options.clone()
        };
        &periodic_options
    } else {
        options
    };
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

#[cfg(test)]
mod tests {
    use super::gaps::BinBalance;
    use super::handouts::caps;
    use super::start::stratified_targets;
    use super::*;
    use crate::predicates::Point2;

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
