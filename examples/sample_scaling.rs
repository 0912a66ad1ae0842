//! Run time against the number of particles: the bunny scaled up so that the paper PSD
//! gives about 300, 3 000 and 30 000 particles. For each size: the time per power-diagram
//! iteration (the diagram start, 20 iterations, no compression), and a whole default run
//! with one attempt (front start, compression, gap filling, exact check), skipped at
//! 30 000 particles unless `--whole` is given (it takes many minutes).
//! `cargo run --release --example sample_scaling [-- --whole]`

use powerpack::optimize::psd::Psd;
use powerpack::optimize::sampler::{sample, SampleOptions, Start};
use powerpack::polygon::Domain;
use std::time::Instant;

fn main() {
    let bunny = Domain::embedded("bunny").unwrap();
    let psd = Psd::parse("paper").unwrap();
    let whole_always = std::env::args().any(|a| a == "--whole");
    println!("| particles | s per diagram iteration | µs per particle | whole run s | µs per particle | porosity |");
    println!("|---:|---:|---:|---:|---:|---:|");
    for target in [300.0f64, 3_000.0, 30_000.0] {
        // The default sizing puts about 500 particles in the unscaled bunny.
        let k = (target / 500.0).sqrt();
        let domain = bunny.scaled(k).unwrap();
        let mut diagram_only = SampleOptions::default()
            .with_start(Start::Diagram)
            .with_iterations(20);
        diagram_only.jam_steps = 0;
        diagram_only.patience = 1000;
        diagram_only.attempts = 1;
        let t0 = Instant::now();
        let r = sample(&domain, &psd, &diagram_only, |_| {}).unwrap();
        let per = t0.elapsed().as_secs_f64() / r.iterations as f64;
        let n = r.packing.particles.len();
        if target > 10_000.0 && !whole_always {
            println!(
                "| {n} | {per:.4} | {:.1} | — | — | — |",
                per / n as f64 * 1e6
            );
            continue;
        }
        let mut whole = SampleOptions::default();
        whole.attempts = 1;
        let t1 = Instant::now();
        let w = sample(&domain, &psd, &whole, |_| {}).unwrap();
        let s = t1.elapsed().as_secs_f64();
        let m = w.packing.particles.len();
        println!(
            "| {n} | {per:.4} | {:.1} | {s:.2} | {:.1} | {:.4} |",
            per / n as f64 * 1e6,
            s / m as f64 * 1e6,
            w.metrics.porosity
        );
    }
}
