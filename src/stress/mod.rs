//! The numerical-stability stress suite.
//!
//! Adversarial generators ([`Generator`]) make small inputs; every case goes through the
//! whole pipeline — regular triangulation, restricted power diagram, MICs of the domain
//! and of a few cells — and each result is checked ([`check`]): the exact `validate()`
//! of the triangulation, the restricted diagram's partition and exact ownership checks,
//! the exact inside check of every MIC. Panics are caught and counted, not fatal.
//!
//! The same cases also go through a naive variant of each stage ([`NaiveStage`]): the
//! same code with plain float predicates — the hull ([`RegularTriangulation::new_naive`]),
//! the clipper ([`RegularTriangulation::restricted_to_naive`]), the MIC without its exact
//! certification ([`crate::skeleton::convex_mic_naive`],
//! [`crate::skeleton::polygon_mic_naive_with`]) — judged by the same exact checks. The
//! restriction runs on the naive triangulation (the naive pipeline) and on ours (its own
//! share), the MIC on our cells. Their failures against ours, per generator, make the
//! stability table ([`Report::to_markdown`]).
//!
//! Case `k` of a run with seed `s` uses generator `k mod G` (over the selected
//! generators) and a random stream derived from `(s, k)` alone, so any case can be
//! replayed with `--seed s --start k --cases 1`.

pub mod check;
pub mod fuzz;
pub mod generators;

pub use generators::{Case, Generator};

use crate::hull3d::naive_lifted::NAIVE_WALK_CAP_MESSAGE;
use crate::power::{RegularTriangulation, RestrictedDiagram};
use check::{MicFns, MicTally};
use rand::SeedableRng;
use rand_pcg::Pcg64;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;

/// Cells per case whose MIC is computed and checked.
const CELL_MICS_PER_CASE: usize = 4;

/// What a stress run does.
#[derive(Clone, Debug)]
pub struct StressOptions {
    pub cases: u64,
    pub seed: u64,
    /// Index of the first case (to replay one).
    pub start: u64,
    /// Generators to cycle through (default: all).
    pub generators: Vec<Generator>,
    /// Also run the naive-predicate variant.
    pub naive: bool,
}

impl Default for StressOptions {
    fn default() -> Self {
        StressOptions {
            cases: 10_000,
            seed: 1,
            start: 0,
            generators: Generator::ALL.to_vec(),
            naive: true,
        }
    }
}

/// How one pipeline fared on one case.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Verdict {
    Valid,
    /// A check failed (the message says which).
    Invalid(String),
    /// A panic, with its message.
    Panic(String),
    /// A naive walk or descent hit its step cap.
    Loop,
    /// The input was rejected with a typed error (a generator bug if it ever happens).
    Rejected(String),
}

impl Verdict {
    /// Invalid, a panic or a loop (a typed rejection is not a failure of the variant).
    pub fn is_failure(&self) -> bool {
        matches!(
            self,
            Verdict::Invalid(_) | Verdict::Panic(_) | Verdict::Loop
        )
    }
}

/// The stages of the naive variant, as the table's columns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NaiveStage {
    /// The naive triangulation, judged by the exact `validate()`.
    Triangulation,
    /// The naive restriction on the naive triangulation: the naive pipeline up to the
    /// restricted diagram (a failed triangulation fails it too).
    Restriction,
    /// The naive restriction on our exact triangulation: the restriction's own share.
    RestrictionOnExact,
    /// The naive MICs of the domain and of our cells, judged by the exact inside check.
    Mic,
}

impl NaiveStage {
    pub const ALL: [NaiveStage; 4] = [
        NaiveStage::Triangulation,
        NaiveStage::Restriction,
        NaiveStage::RestrictionOnExact,
        NaiveStage::Mic,
    ];

    pub fn name(self) -> &'static str {
        match self {
            NaiveStage::Triangulation => "triangulation",
            NaiveStage::Restriction => "triangulation + restriction",
            NaiveStage::RestrictionOnExact => "restriction on our triangulation",
            NaiveStage::Mic => "MIC on our cells",
        }
    }
}

/// How the naive variant fared on one case, stage by stage. The stages built on our
/// results are `None` when ours failed (there is nothing exact to build on).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NaiveVerdicts {
    pub triangulation: Verdict,
    pub restriction: Verdict,
    pub restriction_on_exact: Option<Verdict>,
    pub mic: Option<Verdict>,
    /// When a naive disc failed the inside check: how far out
    /// ([`check::OVERSHOOT_BUCKETS`]).
    pub mic_overshoot: Option<usize>,
}

impl NaiveVerdicts {
    pub fn stage(&self, s: NaiveStage) -> Option<&Verdict> {
        match s {
            NaiveStage::Triangulation => Some(&self.triangulation),
            NaiveStage::Restriction => Some(&self.restriction),
            NaiveStage::RestrictionOnExact => self.restriction_on_exact.as_ref(),
            NaiveStage::Mic => self.mic.as_ref(),
        }
    }

    /// Some stage failed.
    pub fn any_failure(&self) -> bool {
        NaiveStage::ALL
            .iter()
            .any(|&s| self.stage(s).is_some_and(Verdict::is_failure))
    }
}

/// Counters of one naive stage.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StageTally {
    /// Cases the stage ran on.
    pub runs: u64,
    pub invalid: u64,
    pub panics: u64,
    pub loops: u64,
}

impl StageTally {
    pub fn failures(&self) -> u64 {
        self.invalid + self.panics + self.loops
    }

    fn record(&mut self, v: Option<&Verdict>) {
        let Some(v) = v else { return };
        self.runs += 1;
        match v {
            Verdict::Valid | Verdict::Rejected(_) => {}
            Verdict::Invalid(_) => self.invalid += 1,
            Verdict::Panic(_) => self.panics += 1,
            Verdict::Loop => self.loops += 1,
        }
    }

    fn add(&mut self, o: &StageTally) {
        self.runs += o.runs;
        self.invalid += o.invalid;
        self.panics += o.panics;
        self.loops += o.loops;
    }
}

/// Counters of one generator.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    pub cases: u64,
    pub invalid: u64,
    pub panics: u64,
    pub rejected: u64,
    pub naive_cases: u64,
    /// Per [`NaiveStage`], in the order of [`NaiveStage::ALL`].
    pub naive: [StageTally; 4],
    /// Cases where some naive stage failed.
    pub naive_any: u64,
    /// Naive MIC failures by how far out the disc was ([`check::OVERSHOOT_BUCKETS`]).
    pub naive_mic_overshoot: [u64; 4],
    pub mic_certified: u64,
    pub mic_declined: u64,
    pub sites: u64,
}

impl Tally {
    /// Our failures of any kind.
    pub fn failures(&self) -> u64 {
        self.invalid + self.panics + self.rejected
    }

    /// Cases where the naive variant failed at some stage.
    pub fn naive_failures(&self) -> u64 {
        self.naive_any
    }

    /// The counters of one naive stage.
    pub fn naive_stage(&self, s: NaiveStage) -> &StageTally {
        &self.naive[NaiveStage::ALL
            .iter()
            .position(|&t| t == s)
            .expect("a stage")]
    }

    fn record_naive(&mut self, v: &NaiveVerdicts) {
        self.naive_cases += 1;
        for (k, &s) in NaiveStage::ALL.iter().enumerate() {
            self.naive[k].record(v.stage(s));
        }
        self.naive_any += v.any_failure() as u64;
        if let Some(b) = v.mic_overshoot {
            self.naive_mic_overshoot[b] += 1;
        }
    }

    fn add(&mut self, o: &Tally) {
        self.cases += o.cases;
        self.invalid += o.invalid;
        self.panics += o.panics;
        self.rejected += o.rejected;
        self.naive_cases += o.naive_cases;
        for k in 0..self.naive.len() {
            self.naive[k].add(&o.naive[k]);
        }
        self.naive_any += o.naive_any;
        for b in 0..4 {
            self.naive_mic_overshoot[b] += o.naive_mic_overshoot[b];
        }
        self.mic_certified += o.mic_certified;
        self.mic_declined += o.mic_declined;
        self.sites += o.sites;
    }
}

/// One failure of our pipeline, enough to replay it.
#[derive(Clone, Debug)]
pub struct Failure {
    pub case: u64,
    pub generator: Generator,
    pub verdict: Verdict,
}

/// The result of a run.
#[derive(Clone, Debug)]
pub struct Report {
    pub options: StressOptions,
    /// Per generator, in the order of `options.generators`.
    pub tallies: Vec<(Generator, Tally)>,
    /// Our failures (the first 100).
    pub failures: Vec<Failure>,
    /// The first naive failure of each kind per stage, with its generator.
    pub naive_examples: Vec<(Generator, NaiveStage, Verdict)>,
    pub seconds: f64,
}

/// The random stream of case `k` under `seed` (SplitMix64 of both, so neighbouring
/// seeds and cases give unrelated streams).
pub fn case_rng(seed: u64, k: u64) -> Pcg64 {
    let mut z = seed ^ k.wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    Pcg64::seed_from_u64(z ^ (z >> 31))
}

/// The generator and input of case `k`.
pub fn case(options: &StressOptions, k: u64) -> (Generator, Case) {
    let g = options.generators[(k % options.generators.len() as u64) as usize];
    (g, g.generate(&mut case_rng(options.seed, k)))
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(non-string panic payload)".into())
}

/// Runs `f`, a panic caught: its result, or the verdict of its failure.
fn guarded<T>(f: impl FnOnce() -> Result<T, Verdict>) -> Result<T, Verdict> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(p) => {
            let m = panic_message(p.as_ref());
            Err(if m.contains(NAIVE_WALK_CAP_MESSAGE) {
                Verdict::Loop
            } else {
                Verdict::Panic(m)
            })
        }
    }
}

fn verdict<T>(r: &Result<T, Verdict>) -> Verdict {
    match r {
        Ok(_) => Verdict::Valid,
        Err(v) => v.clone(),
    }
}

/// Our whole pipeline on one case.
pub fn run_ours(case: &Case, mics: &mut MicTally) -> Verdict {
    verdict(&run_ours_keeping(case, mics))
}

/// [`run_ours`], keeping the triangulation and diagram when every check passed.
fn run_ours_keeping(
    case: &Case,
    mics: &mut MicTally,
) -> Result<(RegularTriangulation, RestrictedDiagram), Verdict> {
    let result = catch_unwind(AssertUnwindSafe(|| {
        let t =
            RegularTriangulation::new(&case.sites).map_err(|e| Verdict::Rejected(e.to_string()))?;
        check::check_triangulation(&t, case.sites.len()).map_err(Verdict::Invalid)?;
        let d = t.restricted_to(&case.domain);
        check::check_restricted(&t, &case.domain, &d).map_err(Verdict::Invalid)?;
        check::check_domain_mic(&case.domain, mics).map_err(Verdict::Invalid)?;
        check::check_cell_mics(&d, CELL_MICS_PER_CASE, mics).map_err(Verdict::Invalid)?;
        Ok((t, d))
    }));
    // Ours has no step caps: every panic is a panic.
    result.unwrap_or_else(|p| Err(Verdict::Panic(panic_message(p.as_ref()))))
}

/// The naive variant of one case, stage by stage ([`NaiveStage`]), each judged by the
/// same exact checks as ours. `ours` is our validated triangulation and diagram, the
/// input of the stages that isolate the restriction and the MIC.
pub fn run_naive(
    case: &Case,
    ours: Option<(&RegularTriangulation, &RestrictedDiagram)>,
) -> NaiveVerdicts {
    let domain = &case.domain;
    let naive_t = guarded(|| {
        let t = RegularTriangulation::new_naive(&case.sites)
            .map_err(|e| Verdict::Rejected(e.to_string()))?;
        check::check_triangulation(&t, case.sites.len()).map_err(Verdict::Invalid)?;
        Ok(t)
    });
    let triangulation = verdict(&naive_t);
    // A validated naive triangulation is a regular triangulation: the restriction is
    // judged against it (ties may have made it differ from ours).
    let restriction = match &naive_t {
        Ok(t) => verdict(&guarded(|| {
            let d = t.restricted_to_naive(domain);
            check::check_restricted(t, domain, &d).map_err(Verdict::Invalid)
        })),
        Err(v) => v.clone(),
    };
    let restriction_on_exact = ours.map(|(t, _)| {
        verdict(&guarded(|| {
            let d = t.restricted_to_naive(domain);
            check::check_restricted(t, domain, &d).map_err(Verdict::Invalid)
        }))
    });
    let mut m = MicTally::default();
    let mic = ours.map(|(_, d)| {
        verdict(&guarded(|| {
            check::check_domain_mic_with(MicFns::NAIVE, domain, &mut m)
                .map_err(Verdict::Invalid)?;
            check::check_cell_mics_with(MicFns::NAIVE, d, CELL_MICS_PER_CASE, &mut m)
                .map_err(Verdict::Invalid)
        }))
    });
    NaiveVerdicts {
        triangulation,
        restriction,
        restriction_on_exact,
        mic,
        mic_overshoot: m.overshoot.iter().position(|&k| k > 0),
    }
}

/// Runs the suite. `progress(done)` is called every 1024 cases. Panic messages are kept
/// out of standard error while it runs (they are counted and reported instead).
pub fn run(options: &StressOptions, mut progress: impl FnMut(u64)) -> Report {
    assert!(!options.generators.is_empty(), "at least one generator");
    let t0 = Instant::now();
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let mut tallies: Vec<(Generator, Tally)> = options
        .generators
        .iter()
        .map(|&g| (g, Tally::default()))
        .collect();
    let mut failures = Vec::new();
    let mut naive_examples: Vec<(Generator, NaiveStage, Verdict)> = Vec::new();
    for k in options.start..options.start + options.cases {
        let slot = (k % options.generators.len() as u64) as usize;
        let (g, c) = case(options, k);
        let tally = &mut tallies[slot].1;
        tally.cases += 1;
        tally.sites += c.sites.len() as u64;
        let mut mics = MicTally::default();
        let kept = run_ours_keeping(&c, &mut mics);
        let ours = verdict(&kept);
        tally.mic_certified += mics.certified as u64;
        tally.mic_declined += mics.declined as u64;
        match &ours {
            Verdict::Valid => {}
            Verdict::Invalid(_) => tally.invalid += 1,
            Verdict::Panic(_) | Verdict::Loop => tally.panics += 1,
            Verdict::Rejected(_) => tally.rejected += 1,
        }
        if ours != Verdict::Valid && failures.len() < 100 {
            failures.push(Failure {
                case: k,
                generator: g,
                verdict: ours,
            });
        }
        if options.naive {
            let v = run_naive(&c, kept.as_ref().ok().map(|(t, d)| (t, d)));
            tally.record_naive(&v);
            // The first example of each kind of failure per stage.
            for s in NaiveStage::ALL {
                let Some(e) = v.stage(s).filter(|e| e.is_failure()) else {
                    continue;
                };
                if s == NaiveStage::Restriction && v.triangulation.is_failure() {
                    continue; // inherited: listed under the triangulation
                }
                let kind = std::mem::discriminant(e);
                if !naive_examples
                    .iter()
                    .any(|(_, t, x)| *t == s && std::mem::discriminant(x) == kind)
                {
                    naive_examples.push((g, s, e.clone()));
                }
            }
        }
        let done = k - options.start + 1;
        if done % 1024 == 0 {
            progress(done);
        }
    }
    std::panic::set_hook(hook);
    Report {
        options: options.clone(),
        tallies,
        failures,
        naive_examples,
        seconds: t0.elapsed().as_secs_f64(),
    }
}

impl Report {
    /// All generators together.
    pub fn total(&self) -> Tally {
        let mut t = Tally::default();
        for (_, g) in &self.tallies {
            t.add(g);
        }
        t
    }

    /// Our failures over the whole run.
    pub fn failure_count(&self) -> u64 {
        self.total().failures()
    }

    /// The stability table: naive failures against ours, per generator. A naive cell
    /// counts the cases that stage failed (invalid, panic or step cap), the panics and
    /// step caps among them in parentheses; the last column is the share of cases with
    /// any naive failure.
    pub fn to_markdown(&self) -> String {
        let mut s =
            String::from("| generator | cases | mean sites | ours: invalid | ours: panics |");
        for stage in NaiveStage::ALL {
            s.push_str(&format!(" naive: {} |", stage.name()));
        }
        s.push_str(" naive: any failure |\n|---|---:|---:|---:|---:|");
        s.push_str(&"---:|".repeat(NaiveStage::ALL.len() + 1));
        s.push('\n');
        let row = |name: &str, t: &Tally| {
            let mut r = format!(
                "| {name} | {} | {:.1} | {} | {} |",
                t.cases,
                t.sites as f64 / t.cases.max(1) as f64,
                t.invalid + t.rejected,
                t.panics,
            );
            for stage in NaiveStage::ALL {
                let st = t.naive_stage(stage);
                let crashes = st.panics + st.loops;
                r.push_str(&match (st.runs, crashes) {
                    (0, _) => " — |".into(),
                    (_, 0) => format!(" {} |", st.failures()),
                    _ => format!(" {} ({crashes}) |", st.failures()),
                });
            }
            if t.naive_cases > 0 {
                r.push_str(&format!(
                    " {:.2}% |\n",
                    100.0 * t.naive_any as f64 / t.naive_cases as f64
                ));
            } else {
                r.push_str(" — |\n");
            }
            r
        };
        for (g, t) in &self.tallies {
            s.push_str(&row(g.name(), t));
        }
        s.push_str(&row("**all**", &self.total()));
        s
    }

    /// A plain summary: options, the table, MIC counts, wall time, our failures.
    pub fn summary(&self) -> String {
        let o = &self.options;
        let t = self.total();
        let mut s = format!(
            "powerpack stress: {} cases from case {} with seed {} ({:.1} s)\n\n",
            o.cases, o.start, o.seed, self.seconds
        );
        s.push_str(&self.to_markdown());
        s.push_str(&format!(
            "\nMICs certified {}, declined with a typed error {}.\n",
            t.mic_certified, t.mic_declined
        ));
        if t.naive_cases > 0 {
            s.push_str("\nNaive stages (invalid / panics / step caps):\n");
            for stage in NaiveStage::ALL {
                let st = t.naive_stage(stage);
                s.push_str(&format!(
                    "  {}: {} / {} / {} of {} runs\n",
                    stage.name(),
                    st.invalid,
                    st.panics,
                    st.loops,
                    st.runs
                ));
            }
            let o = &t.naive_mic_overshoot;
            s.push_str("  MIC discs outside, by the radius cut that puts them inside:");
            for (b, name) in check::OVERSHOOT_BUCKETS.iter().enumerate() {
                s.push_str(&format!(" {name}: {},", o[b]));
            }
            s.pop();
            s.push('\n');
        }
        if !self.naive_examples.is_empty() {
            s.push_str("\nHow the naive variant failed (first of each kind per stage):\n");
            for (g, stage, v) in &self.naive_examples {
                let text = match v {
                    Verdict::Invalid(m) => format!("invalid: {m}"),
                    Verdict::Panic(m) => format!("panic: {m}"),
                    Verdict::Loop => "hit its step cap".into(),
                    other => format!("{other:?}"),
                };
                let short: String = text.chars().take(140).collect();
                s.push_str(&format!("  {}, {}: {short}\n", stage.name(), g.name()));
            }
        }
        if self.failures.is_empty() {
            s.push_str("No invalid output and no panic in our pipeline.\n");
        } else {
            s.push_str(&format!(
                "\n{} failures in our pipeline; replay one with \
                 `powerpack stress --seed {} --start CASE --cases 1`:\n",
                t.failures(),
                o.seed
            ));
            for f in &self.failures {
                s.push_str(&format!(
                    "  case {} ({}): {:?}\n",
                    f.case,
                    f.generator.name(),
                    f.verdict
                ));
            }
        }
        s
    }
}
