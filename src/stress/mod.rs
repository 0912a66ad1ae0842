//! The numerical-stability stress suite.
//!
//! Adversarial generators ([`Generator`]) make small inputs; every case goes through the
//! whole pipeline — regular triangulation, restricted power diagram, MICs of the domain
//! and of a few cells — and each result is checked ([`check`]): the exact `validate()`
//! of the triangulation, the restricted diagram's partition and exact ownership checks,
//! the exact inside check of every MIC. Panics are caught and counted, not fatal.
//!
//! The same cases also go through a naive variant: the same hull code with plain float
//! predicates ([`RegularTriangulation::new_naive`]), judged by the same exact
//! `validate()`. Its failures against ours, per generator, make the stability table
//! ([`Report::to_markdown`]).
//!
//! Case `k` of a run with seed `s` uses generator `k mod G` (over the selected
//! generators) and a random stream derived from `(s, k)` alone, so any case can be
//! replayed with `--seed s --start k --cases 1`.

pub mod check;
pub mod fuzz;
pub mod generators;

pub use generators::{Case, Generator};

use crate::hull3d::naive_lifted::NAIVE_WALK_CAP_MESSAGE;
use crate::power::RegularTriangulation;
use check::MicTally;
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
    /// A naive walk hit its step cap.
    Loop,
    /// The input was rejected with a typed error (a generator bug if it ever happens).
    Rejected(String),
}

/// Counters of one generator.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    pub cases: u64,
    pub invalid: u64,
    pub panics: u64,
    pub rejected: u64,
    pub naive_cases: u64,
    pub naive_invalid: u64,
    pub naive_panics: u64,
    pub naive_loops: u64,
    pub mic_certified: u64,
    pub mic_declined: u64,
    pub sites: u64,
}

impl Tally {
    /// Our failures of any kind.
    pub fn failures(&self) -> u64 {
        self.invalid + self.panics + self.rejected
    }

    /// The naive variant's failures of any kind.
    pub fn naive_failures(&self) -> u64 {
        self.naive_invalid + self.naive_panics + self.naive_loops
    }

    fn add(&mut self, o: &Tally) {
        self.cases += o.cases;
        self.invalid += o.invalid;
        self.panics += o.panics;
        self.rejected += o.rejected;
        self.naive_cases += o.naive_cases;
        self.naive_invalid += o.naive_invalid;
        self.naive_panics += o.naive_panics;
        self.naive_loops += o.naive_loops;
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
    /// One example message per kind of naive failure (for the docs).
    pub naive_examples: Vec<(Generator, Verdict)>,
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

/// Our whole pipeline on one case.
pub fn run_ours(case: &Case, mics: &mut MicTally) -> Verdict {
    let result = catch_unwind(AssertUnwindSafe(|| -> Result<(), Verdict> {
        let t =
            RegularTriangulation::new(&case.sites).map_err(|e| Verdict::Rejected(e.to_string()))?;
        check::check_triangulation(&t, case.sites.len()).map_err(Verdict::Invalid)?;
        let d = t.restricted_to(&case.domain);
        check::check_restricted(&t, &case.domain, &d).map_err(Verdict::Invalid)?;
        check::check_domain_mic(&case.domain, mics).map_err(Verdict::Invalid)?;
        check::check_cell_mics(&d, CELL_MICS_PER_CASE, mics).map_err(Verdict::Invalid)?;
        Ok(())
    }));
    match result {
        Ok(Ok(())) => Verdict::Valid,
        Ok(Err(v)) => v,
        Err(p) => Verdict::Panic(panic_message(p.as_ref())),
    }
}

/// The naive-predicate triangulation of one case, judged by the exact `validate()`.
pub fn run_naive(case: &Case) -> Verdict {
    let result = catch_unwind(AssertUnwindSafe(|| -> Result<(), Verdict> {
        let t = RegularTriangulation::new_naive(&case.sites)
            .map_err(|e| Verdict::Rejected(e.to_string()))?;
        check::check_triangulation(&t, case.sites.len()).map_err(Verdict::Invalid)
    }));
    match result {
        Ok(Ok(())) => Verdict::Valid,
        Ok(Err(v)) => v,
        Err(p) => {
            let m = panic_message(p.as_ref());
            if m.contains(NAIVE_WALK_CAP_MESSAGE) {
                Verdict::Loop
            } else {
                Verdict::Panic(m)
            }
        }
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
    let mut naive_examples: Vec<(Generator, Verdict)> = Vec::new();
    for k in options.start..options.start + options.cases {
        let slot = (k % options.generators.len() as u64) as usize;
        let (g, c) = case(options, k);
        let tally = &mut tallies[slot].1;
        tally.cases += 1;
        tally.sites += c.sites.len() as u64;
        let mut mics = MicTally::default();
        let ours = run_ours(&c, &mut mics);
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
            tally.naive_cases += 1;
            let v = run_naive(&c);
            match &v {
                Verdict::Valid | Verdict::Rejected(_) => {}
                Verdict::Invalid(_) => tally.naive_invalid += 1,
                Verdict::Panic(_) => tally.naive_panics += 1,
                Verdict::Loop => tally.naive_loops += 1,
            }
            let kind = std::mem::discriminant(&v);
            if v != Verdict::Valid
                && !naive_examples
                    .iter()
                    .any(|(h, e)| *h == g && std::mem::discriminant(e) == kind)
            {
                naive_examples.push((g, v));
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

    /// The stability table: naive failures against ours, per generator.
    pub fn to_markdown(&self) -> String {
        let mut s = String::new();
        s.push_str(
            "| generator | cases | mean sites | ours: invalid | ours: panics | \
             naive: invalid | naive: panics | naive: loops | naive: failure rate |\n",
        );
        s.push_str("|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
        let row = |name: &str, t: &Tally| {
            let rate = if t.naive_cases > 0 {
                format!(
                    "{:.2}%",
                    100.0 * t.naive_failures() as f64 / t.naive_cases as f64
                )
            } else {
                "—".into()
            };
            let naive = |v: u64| {
                if t.naive_cases > 0 {
                    v.to_string()
                } else {
                    "—".into()
                }
            };
            format!(
                "| {name} | {} | {:.1} | {} | {} | {} | {} | {} | {rate} |\n",
                t.cases,
                t.sites as f64 / t.cases.max(1) as f64,
                t.invalid + t.rejected,
                t.panics,
                naive(t.naive_invalid),
                naive(t.naive_panics),
                naive(t.naive_loops),
            )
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
        if !self.naive_examples.is_empty() {
            s.push_str("\nHow the naive build failed (first of each kind per generator):\n");
            for (g, v) in &self.naive_examples {
                let text = match v {
                    Verdict::Invalid(m) => format!("invalid: {m}"),
                    Verdict::Panic(m) => format!("panic: {m}"),
                    Verdict::Loop => "walk hit its step cap".into(),
                    other => format!("{other:?}"),
                };
                let short: String = text.chars().take(140).collect();
                s.push_str(&format!("  {}: {short}\n", g.name()));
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
