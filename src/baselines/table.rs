//! The runners behind `powerpack table` and `powerpack pareto`: every method on every
//! shape (in parallel, one job per shape and method), the markdown tables, the contact
//! sheet and the run-time-against-error plot.

use super::{Baseline, BaselineError, BaselineOptions};
use crate::io::plots;
use crate::optimize::sampler::{self, Method, SampleError, SampleOptions, Start};
use crate::optimize::{porosity_by_depth_estimate, DepthPorosity, Metrics, Packing, Psd};
use crate::polygon::Domain;
use std::fmt::Write as _;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// A method of the table: the sampler's two optimizers or a baseline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum TableMethod {
    Sampler(Method),
    Baseline(Baseline),
}

impl TableMethod {
    /// The table's methods, in column order.
    pub const ALL: [TableMethod; 5] = [
        TableMethod::Sampler(Method::Ours),
        TableMethod::Sampler(Method::Paper),
        TableMethod::Baseline(Baseline::Poisson),
        TableMethod::Baseline(Baseline::Sph),
        TableMethod::Baseline(Baseline::Front),
    ];

    pub fn name(self) -> &'static str {
        match self {
            TableMethod::Sampler(Method::Ours) => "ours",
            TableMethod::Sampler(Method::Paper) => "paper",
            TableMethod::Baseline(b) => b.name(),
        }
    }

    /// The method of a CLI name (`ours`, `paper`, `poisson`, `sph`, `front`).
    pub fn from_name(name: &str) -> Option<TableMethod> {
        TableMethod::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// The paper's Table 1 porosities for the shapes we ship: `(poisson, sph, paper's own)`.
/// Their average over all 11 shapes of the paper is [`PAPER_TABLE1_AVERAGE`].
pub fn paper_table1(shape: &str) -> Option<(f64, f64, f64)> {
    Some(match shape {
        "dragon" => (0.677, 0.616, 0.18),
        "horse" => (0.625, 0.602, 0.16),
        "woody" => (0.703, 0.598, 0.161),
        "teapot" => (0.713, 0.635, 0.164),
        "spot" => (0.772, 0.653, 0.168),
        "cow" => (0.704, 0.649, 0.17),
        "bunny" => (0.761, 0.704, 0.124),
        _ => return None,
    })
}

/// The paper's Table 1 averages over its 11 shapes `(poisson, sph, paper's own)`.
pub const PAPER_TABLE1_AVERAGE: (f64, f64, f64) = (0.697, 0.629, 0.165);

/// The published figure beside a method on a shape, if the paper has one.
fn published(method: TableMethod, shape: &str) -> Option<f64> {
    let (p, s, o) = paper_table1(shape)?;
    match method {
        TableMethod::Baseline(Baseline::Poisson) => Some(p),
        TableMethod::Baseline(Baseline::Sph) => Some(s),
        TableMethod::Sampler(Method::Paper) => Some(o),
        _ => None,
    }
}

/// One method on one shape.
#[derive(Clone, Debug)]
pub struct RunRecord {
    pub shape: String,
    pub method: TableMethod,
    /// The seed the method ran with.
    pub seed: u64,
    /// Iteration budget given (sampler methods), if any.
    pub budget: Option<usize>,
    /// Iterations run (sampler) or steps/candidates (baselines).
    pub iterations: usize,
    pub metrics: Metrics,
    /// Overlapping pairs before the fix (0 for methods that never overlap).
    pub overlaps_before_fix: usize,
    pub max_relative_overlap_before_fix: f64,
    pub seconds: f64,
    /// Porosity of the band within one smallest diameter of the boundary and of the bulk
    /// beyond it (not part of `seconds`); `table` asks for it, `pareto` does not.
    pub depth: Option<DepthPorosity>,
    pub packing: Packing,
}

/// Grid points behind each [`RunRecord::depth`] estimate.
const DEPTH_SAMPLES: usize = 200_000;

fn depth_of(packing: &Packing, domain: &Domain, psd: &Psd) -> DepthPorosity {
    porosity_by_depth_estimate(packing, domain, 2.0 * psd.min_radius(), DEPTH_SAMPLES)
}

/// A failed job, with where it happened.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    #[error("{shape} / {method}: {source}")]
    Sample {
        shape: String,
        method: &'static str,
        source: SampleError,
    },
    #[error("{shape} / {method}: {source}")]
    Baseline {
        shape: String,
        method: &'static str,
        source: BaselineError,
    },
}

/// Runs one method on one domain. `iterations` overrides the sampler's budget (default:
/// `SampleOptions::default()` for ours, the paper's 3000 for paper); baselines ignore it.
///
/// # Errors
/// The method's error, with the shape and method named.
pub fn run_one(
    domain: &Domain,
    psd: &Psd,
    method: TableMethod,
    seed: u64,
    iterations: Option<usize>,
) -> Result<RunRecord, TableError> {
    let shape = domain.name().unwrap_or("polygon").to_string();
    let t0 = Instant::now();
    match method {
        TableMethod::Sampler(m) => {
            let mut o = SampleOptions::default().with_method(m).with_seed(seed);
            if let Some(n) = iterations {
                // A budget counts power-diagram iterations, which only the diagram start
                // of `ours` has.
                o = o.with_iterations(n).with_start(Start::Diagram);
            } else if m == Method::Paper {
                o = o.with_iterations(crate::optimize::sampler::PAPER_ITERATIONS);
            }
            let r =
                sampler::sample(domain, psd, &o, |_| {}).map_err(|source| TableError::Sample {
                    shape: shape.clone(),
                    method: method.name(),
                    source,
                })?;
            Ok(RunRecord {
                shape,
                method,
                seed,
                budget: Some(o.iterations),
                iterations: r.iterations,
                metrics: r.metrics,
                overlaps_before_fix: 0,
                max_relative_overlap_before_fix: 0.0,
                seconds: t0.elapsed().as_secs_f64(),
                depth: None,
                packing: r.packing,
            })
        }
        TableMethod::Baseline(b) => {
            let o = BaselineOptions::default().with_seed(seed);
            let r = super::run(b, domain, psd, &o).map_err(|source| TableError::Baseline {
                shape: shape.clone(),
                method: method.name(),
                source,
            })?;
            Ok(RunRecord {
                shape,
                method,
                seed,
                budget: None,
                iterations: r.work,
                metrics: r.metrics,
                overlaps_before_fix: r.overlaps_before_fix,
                max_relative_overlap_before_fix: r.max_relative_overlap_before_fix,
                seconds: t0.elapsed().as_secs_f64(),
                depth: None,
                packing: r.packing,
            })
        }
    }
}

/// How many jobs run at once: rayon's thread count (`RAYON_NUM_THREADS`, else the
/// number of cores).
pub fn worker_count() -> usize {
    rayon::current_num_threads()
}

/// One job of a batch: a domain index, a method, an optional iteration budget.
pub type Job = (usize, TableMethod, Option<usize>);

/// Runs `jobs` in parallel ([`worker_count`] threads), the slowest kinds first so the batch ends together,
/// and returns the records in job order. `progress(done, total, record)` is called as
/// each job ends. With `depth`, each record also gets its band / bulk porosity (about
/// 0.2-0.4 s a packing, in the job's thread).
///
/// # Errors
/// The first failed job (in job order).
pub fn run_jobs(
    domains: &[Domain],
    psd: &Psd,
    seed: u64,
    jobs: &[Job],
    depth: bool,
    progress: impl Fn(usize, usize, &RunRecord) + Sync,
) -> Result<Vec<RunRecord>, TableError> {
    // Expected cost: the paper's method by far, then ours; baselines are quick.
    let cost = |j: &Job| -> usize {
        let budget = j.2.unwrap_or(3000);
        match j.1 {
            TableMethod::Sampler(Method::Paper) => 1000 + budget,
            TableMethod::Sampler(Method::Ours) => 100 + budget.min(300),
            TableMethod::Baseline(_) => 0,
        }
    };
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    order.sort_by_key(|&k| (std::cmp::Reverse(cost(&jobs[k])), k));
    // A shared queue in that order (rayon's splitting of a parallel iterator would hand
    // one thread the expensive half): each worker takes the next job when it is free.
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<Result<RunRecord, TableError>>>> =
        (0..jobs.len()).map(|_| Mutex::new(None)).collect();
    // Plain threads, not rayon's pool: the sampler runs its own attempts on rayon's pool
    // and waits for them, so pool threads parked in a job here would deadlock it.
    std::thread::scope(|scope| {
        for _ in 0..worker_count().min(jobs.len()) {
            scope.spawn(|| loop {
                let q = next.fetch_add(1, Ordering::SeqCst);
                let Some(&k) = order.get(q) else { break };
                let (d, m, it) = jobs[k];
                let r = run_one(&domains[d], psd, m, seed, it).map(|mut rec| {
                    if depth {
                        rec.depth = Some(depth_of(&rec.packing, &domains[d], psd));
                    }
                    rec
                });
                if let Ok(rec) = &r {
                    progress(done.fetch_add(1, Ordering::SeqCst) + 1, jobs.len(), rec);
                }
                *slots[k].lock().expect("no job panicked") = Some(r);
            });
        }
    });
    slots
        .into_iter()
        .map(|s| {
            s.into_inner()
                .expect("no job panicked")
                .expect("every job ran")
        })
        .collect()
}

/// Each of `methods` on every domain, one job each, shape by shape.
pub fn table_jobs(domains: usize, methods: &[TableMethod]) -> Vec<Job> {
    (0..domains)
        .flat_map(|d| methods.iter().map(move |&m| (d, m, None)))
        .collect()
}

/// `ours` and `paper` at each budget on every domain.
pub fn pareto_jobs(domains: usize, budgets: &[usize]) -> Vec<Job> {
    let mut jobs = Vec::new();
    for m in [Method::Ours, Method::Paper] {
        for &b in budgets {
            for d in 0..domains {
                jobs.push((d, TableMethod::Sampler(m), Some(b)));
            }
        }
    }
    jobs
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or_else(|| "—".to_string(), |v| format!("{v:.3}"))
}

/// "seed S" (or "seeds S, T" when the records differ) for a markdown header.
fn seeds_of(records: &[RunRecord]) -> String {
    let seeds: std::collections::BTreeSet<u64> = records.iter().map(|r| r.seed).collect();
    let list: Vec<String> = seeds.iter().map(u64::to_string).collect();
    match list.len() {
        1 => format!("seed {}", list[0]),
        _ => format!("seeds {}", list.join(", ")),
    }
}

/// `table.md`: one row per shape and method, then the per-method means.
/// `context` is one more sentence for the header (say, the machine's load), or empty.
pub fn table_markdown(
    records: &[RunRecord],
    psd: &Psd,
    wall_seconds: f64,
    context: &str,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# powerpack table\n");
    let _ = writeln!(
        s,
        "PSD `{psd}`; {}; wall time {wall_seconds:.1} s on {} threads. \
         \"paper T1\" is the porosity the paper's Table 1 publishes for that method \
         (Poisson, SPH, and its own method beside `paper`). Overlaps are counted \
         before the fix (SPH only overlaps); every packing below passed the exact \
         check with 0 overlaps. \"band / bulk porosity\" splits the porosity at one \
         smallest diameter ({depth}) from the boundary, estimated on {DEPTH_SAMPLES} grid \
         points. {context}\n",
        seeds_of(records),
        worker_count(),
        depth = 2.0 * psd.min_radius(),
    );
    let _ = writeln!(
        s,
        "| shape | method | porosity | band / bulk porosity | paper T1 | RMSPE | bin RMSPE | \
         particles | overlaps before fix | max rel. overlap | time (s) |"
    );
    let _ = writeln!(s, "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for r in records {
        let m = &r.metrics;
        let _ = writeln!(
            s,
            "| {} | {} | {:.3} | {:.3} / {:.3} | {} | {:.3} | {:.3} | {} | {} | {:.3} | {:.2} |",
            r.shape,
            r.method.name(),
            m.porosity,
            r.depth.map_or(f64::NAN, |d| d.band),
            r.depth.map_or(f64::NAN, |d| d.bulk),
            fmt_opt(published(r.method, &r.shape)),
            m.rmspe,
            m.bin_rmspe,
            m.count,
            r.overlaps_before_fix,
            r.max_relative_overlap_before_fix,
            r.seconds
        );
    }
    let _ = writeln!(s, "\n## Means over the shapes\n");
    let _ = writeln!(
        s,
        "| method | porosity | band / bulk porosity | paper T1 (these shapes) | \
         paper T1 (its 11 shapes) | RMSPE | bin RMSPE | particles | overlaps before fix | \
         time (s) |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for method in TableMethod::ALL {
        let rs: Vec<&RunRecord> = records.iter().filter(|r| r.method == method).collect();
        if rs.is_empty() {
            continue;
        }
        let n = rs.len() as f64;
        let mean = |f: &dyn Fn(&RunRecord) -> f64| rs.iter().map(|r| f(r)).sum::<f64>() / n;
        let pubs: Vec<f64> = rs
            .iter()
            .filter_map(|r| published(method, &r.shape))
            .collect();
        let pub_mean = (!pubs.is_empty()).then(|| pubs.iter().sum::<f64>() / pubs.len() as f64);
        let (ap, asph, aours) = PAPER_TABLE1_AVERAGE;
        let pub_all = match method {
            TableMethod::Baseline(Baseline::Poisson) => Some(ap),
            TableMethod::Baseline(Baseline::Sph) => Some(asph),
            TableMethod::Sampler(Method::Paper) => Some(aours),
            _ => None,
        };
        let _ = writeln!(
            s,
            "| {} | {:.3} | {:.3} / {:.3} | {} | {} | {:.3} | {:.3} | {:.0} | {:.1} | {:.2} |",
            method.name(),
            mean(&|r| r.metrics.porosity),
            mean(&|r| r.depth.map_or(f64::NAN, |d| d.band)),
            mean(&|r| r.depth.map_or(f64::NAN, |d| d.bulk)),
            fmt_opt(pub_mean),
            fmt_opt(pub_all),
            mean(&|r| r.metrics.rmspe),
            mean(&|r| r.metrics.bin_rmspe),
            mean(&|r| r.metrics.count as f64),
            mean(&|r| r.overlaps_before_fix as f64),
            mean(&|r| r.seconds)
        );
    }
    s
}

/// Width, height and the inner markup of an SVG written by [`plots`].
fn svg_parts(svg: &str) -> (f64, f64, &str) {
    let attr = |name: &str| -> f64 {
        let key = format!(" {name}=\"");
        svg.find(&key)
            .and_then(|i| {
                let rest = &svg[i + key.len()..];
                rest[..rest.find('"')?].parse().ok()
            })
            .unwrap_or(100.0)
    };
    let start = svg.find('>').map_or(0, |i| i + 1);
    let end = svg.rfind("</svg>").unwrap_or(svg.len());
    (attr("width"), attr("height"), &svg[start..end])
}

/// A contact sheet: one row per shape, one column per method, each cell the
/// [`plots::packing_svg`] picture scaled down, labelled with method, shape and porosity.
pub fn contact_sheet_svg(records: &[RunRecord], domains: &[Domain]) -> String {
    let mut shapes: Vec<&str> = Vec::new();
    let mut methods: Vec<TableMethod> = Vec::new();
    for r in records {
        if !shapes.contains(&r.shape.as_str()) {
            shapes.push(&r.shape);
        }
        if !methods.contains(&r.method) {
            methods.push(r.method);
        }
    }
    let (cw, ch, label) = (330.0, 290.0, 22.0);
    let width = cw * methods.len() as f64;
    let height = (ch + label) * shapes.len() as f64;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" \
         viewBox=\"0 0 {width} {height}\" font-family=\"sans-serif\" font-size=\"13\">"
    );
    let _ = writeln!(
        out,
        "<rect x=\"0\" y=\"0\" width=\"{width}\" height=\"{height}\" fill=\"white\"/>"
    );
    for (row, shape) in shapes.iter().enumerate() {
        let Some(domain) = domains
            .iter()
            .find(|d| d.name().unwrap_or("polygon") == *shape)
        else {
            continue;
        };
        for (col, m) in methods.iter().enumerate() {
            let Some(r) = records.iter().find(|r| r.shape == *shape && r.method == *m) else {
                continue;
            };
            let (x, y) = (col as f64 * cw, row as f64 * (ch + label));
            let _ = writeln!(
                out,
                "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{} · {} · φ {:.3} · n {}</text>",
                x + 0.5 * cw,
                y + 16.0,
                shape,
                m.name(),
                r.metrics.porosity,
                r.metrics.count
            );
            let svg = plots::packing_svg(domain, &r.packing);
            let (w, h, inner) = svg_parts(&svg);
            let _ = writeln!(
                out,
                "<svg x=\"{x:.1}\" y=\"{:.1}\" width=\"{cw}\" height=\"{ch}\" \
                 viewBox=\"0 0 {w} {h}\" preserveAspectRatio=\"xMidYMid meet\">{inner}</svg>",
                y + label
            );
        }
    }
    out.push_str("</svg>\n");
    out
}

/// Per method and budget, the means over shapes: `(method, budget, porosity, rmspe,
/// bin_rmspe, seconds, iterations)`.
pub fn pareto_points(records: &[RunRecord]) -> Vec<(TableMethod, usize, [f64; 5])> {
    let mut keys: Vec<(TableMethod, usize)> = Vec::new();
    for r in records {
        let k = (r.method, r.budget.unwrap_or(0));
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .map(|(m, b)| {
            let rs: Vec<&RunRecord> = records
                .iter()
                .filter(|r| r.method == m && r.budget.unwrap_or(0) == b)
                .collect();
            let n = rs.len() as f64;
            let mean = |f: &dyn Fn(&RunRecord) -> f64| rs.iter().map(|r| f(r)).sum::<f64>() / n;
            (
                m,
                b,
                [
                    mean(&|r| r.metrics.porosity),
                    mean(&|r| r.metrics.rmspe),
                    mean(&|r| r.metrics.bin_rmspe),
                    mean(&|r| r.seconds),
                    mean(&|r| r.iterations as f64),
                ],
            )
        })
        .collect()
}

/// `pareto.md`: per method and budget, means over the shapes.
/// `context` as for [`table_markdown`].
pub fn pareto_markdown(
    records: &[RunRecord],
    psd: &Psd,
    wall_seconds: f64,
    context: &str,
) -> String {
    let shapes: std::collections::BTreeSet<&str> =
        records.iter().map(|r| r.shape.as_str()).collect();
    let mut s = String::new();
    let _ = writeln!(s, "# powerpack pareto\n");
    let _ = writeln!(
        s,
        "PSD `{psd}`; {}; means over {} shapes ({}); wall time {wall_seconds:.1} s on \
         {} threads (jobs run in parallel, so times are per job, not per batch). A budget \
         counts power-diagram iterations, so `ours` runs here with its diagram start \
         (`sample --start diagram`); its default front start has no iterations and is a \
         row of `powerpack table`. {context}\n",
        seeds_of(records),
        shapes.len(),
        shapes.into_iter().collect::<Vec<_>>().join(", "),
        worker_count()
    );
    let _ = writeln!(
        s,
        "| method | budget | iterations run | porosity | RMSPE | bin RMSPE | time (s) |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|---:|");
    for (m, b, v) in pareto_points(records) {
        let _ = writeln!(
            s,
            "| {} | {b} | {:.0} | {:.3} | {:.3} | {:.3} | {:.2} |",
            m.name(),
            v[4],
            v[0],
            v[1],
            v[2],
            v[3]
        );
    }
    s
}

/// Two panels sharing a logarithmic time axis: mean porosity and mean per-particle
/// RMSPE against mean time per run, one line per method, points labelled by budget.
pub fn pareto_svg(records: &[RunRecord]) -> String {
    let pts = pareto_points(records);
    let (left, pw, ph, top, gap) = (70.0, 420.0, 300.0, 40.0, 90.0);
    let width = left + 2.0 * pw + gap + 30.0;
    let height = top + ph + 60.0;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" \
         viewBox=\"0 0 {width} {height}\" font-family=\"sans-serif\" font-size=\"12\">"
    );
    let _ = writeln!(
        out,
        "<rect x=\"0\" y=\"0\" width=\"{width}\" height=\"{height}\" fill=\"white\"/>"
    );
    let secs: Vec<f64> = pts.iter().map(|p| p.2[3].max(1e-3)).collect();
    let (t0, t1) = secs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &t| {
            (a.min(t.log10()), b.max(t.log10()))
        });
    let (t0, t1) = (t0.floor(), t1.ceil().max(t0.floor() + 1.0));
    let colours = ["#1f77b4", "#d62728"];
    for (panel, (label, idx)) in [("mean porosity", 0usize), ("mean per-particle RMSPE", 1)]
        .into_iter()
        .enumerate()
    {
        let x0 = left + panel as f64 * (pw + gap);
        let vals: Vec<f64> = pts.iter().map(|p| p.2[idx]).collect();
        let (v0, v1) = vals
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let pad = ((v1 - v0) * 0.1).max(1e-3);
        // Porosity and RMSPE are never negative: the axis need not be either.
        let (v0, v1) = ((v0 - pad).max(0.0), v1 + pad);
        let sx = |t: f64| x0 + (t.max(1e-3).log10() - t0) / (t1 - t0) * pw;
        let sy = |v: f64| top + ph - (v - v0) / (v1 - v0) * ph;
        let _ = writeln!(
            out,
            "<rect x=\"{x0}\" y=\"{top}\" width=\"{pw}\" height=\"{ph}\" fill=\"none\" stroke=\"#222\"/>"
        );
        for k in t0 as i64..=t1 as i64 {
            let x = x0 + (k as f64 - t0) / (t1 - t0) * pw;
            let _ = writeln!(
                out,
                "<line x1=\"{x:.1}\" y1=\"{:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\" stroke=\"#222\"/>\
                 <text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\">1e{k}</text>",
                top + ph,
                top + ph + 5.0,
                top + ph + 18.0
            );
        }
        for k in 0..=4 {
            let v = v0 + (v1 - v0) * f64::from(k) / 4.0;
            let y = sy(v);
            let _ = writeln!(
                out,
                "<line x1=\"{:.1}\" y1=\"{y:.1}\" x2=\"{x0:.1}\" y2=\"{y:.1}\" stroke=\"#222\"/>\
                 <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{v:.3}</text>",
                x0 - 5.0,
                x0 - 8.0,
                y + 4.0
            );
        }
        let _ = writeln!(
            out,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">time per run (s, log scale)</text>\
             <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{label}</text>",
            x0 + 0.5 * pw,
            top + ph + 40.0,
            x0 + 0.5 * pw,
            top - 12.0
        );
        for (c, m) in [Method::Ours, Method::Paper].into_iter().enumerate() {
            let line: Vec<(f64, f64, usize)> = pts
                .iter()
                .filter(|p| p.0 == TableMethod::Sampler(m))
                .map(|p| (sx(p.2[3]), sy(p.2[idx]), p.1))
                .collect();
            if line.is_empty() {
                continue;
            }
            let d: Vec<String> = line
                .iter()
                .map(|(x, y, _)| format!("{x:.1},{y:.1}"))
                .collect();
            let _ = writeln!(
                out,
                "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\"/>",
                d.join(" "),
                colours[c]
            );
            // Budgets that land on (nearly) the same point share one label.
            let mut labels: Vec<(f64, f64, Vec<String>)> = Vec::new();
            for &(x, y, b) in &line {
                let _ = writeln!(
                    out,
                    "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"3\" fill=\"{}\"/>",
                    colours[c]
                );
                match labels
                    .iter_mut()
                    .find(|l| (l.0 - x).abs() < 40.0 && (l.1 - y).abs() < 10.0)
                {
                    Some(l) => l.2.push(b.to_string()),
                    None => labels.push((x, y, vec![b.to_string()])),
                }
            }
            for (x, y, budgets) in labels {
                let _ = writeln!(
                    out,
                    "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"10\">{}</text>",
                    x + 5.0,
                    y - 5.0,
                    budgets.join(", ")
                );
            }
            let _ = writeln!(
                out,
                "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"{}\">{}</text>",
                x0 + pw - 60.0,
                top + 18.0 + 16.0 * c as f64,
                colours[c],
                TableMethod::Sampler(m).name()
            );
        }
    }
    out.push_str("</svg>\n");
    out
}
