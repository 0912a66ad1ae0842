//! `--method paper` against the authors' own code on the bunny: 3000 iterations, seed 1,
//! run past the freeze as their code runs (`--run-frozen`), on one thread and on all,
//! and the default run that stops 20 iterations into the freeze. Their code took 564 s
//! for the 3000 iterations on one core of this machine (issue 19); the goal is 50 times
//! faster. Each run is timed whole (including the exact check of the packing), best of
//! `--reps N` (default 3).
//! `cargo run --release --example paper_speed [-- --reps N]`

use powerpack::optimize::psd::Psd;
use powerpack::optimize::sampler::{sample, Method, SampleOptions};
use powerpack::polygon::Domain;
use std::time::Instant;

/// The authors' code: 3000 iterations on the bunny, one core (issue 19).
const AUTHORS_SECONDS: f64 = 564.0;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let reps: usize = args
        .iter()
        .position(|a| a == "--reps")
        .and_then(|i| args.get(i + 1))
        .map(|s| s.parse().expect("--reps N"))
        .unwrap_or(3);
    let bunny = Domain::embedded("bunny").expect("embedded");
    let psd = Psd::parse("paper").expect("preset");
    let paper = SampleOptions::default()
        .with_method(Method::Paper)
        .with_iterations(3000);
    let all = rayon::current_num_threads();
    println!("| run | threads | iterations | frozen at | particles | porosity | best s | authors' 564 s / ours |");
    println!("|---|---:|---:|---:|---:|---:|---:|---:|");
    let cases = [
        ("3000 iterations (--run-frozen)", 1, false),
        ("3000 iterations (--run-frozen)", all, false),
        ("default: stops at the freeze", 1, true),
        ("default: stops at the freeze", all, true),
    ];
    for (label, threads, stop) in cases {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        let options = paper.clone().with_stop_when_frozen(stop);
        let mut best = f64::INFINITY;
        let mut last = None;
        for _ in 0..reps {
            let t0 = Instant::now();
            let r = pool.install(|| sample(&bunny, &psd, &options, |_| {}).expect("a packing"));
            best = best.min(t0.elapsed().as_secs_f64());
            last = Some(r);
        }
        let r = last.expect("at least one repetition");
        let frozen = r
            .paper
            .and_then(|p| p.frozen_at)
            .map_or("—".to_string(), |f| f.to_string());
        println!(
            "| {label} | {threads} | {} | {frozen} | {} | {:.4} | {best:.2} | {:.0} |",
            r.iterations,
            r.metrics.count,
            r.metrics.porosity,
            AUTHORS_SECONDS / best
        );
    }
}
