//! Time per optimizer iteration against the number of particles: the bunny scaled up so
//! that the paper PSD gives about 300, 3 000 and 30 000 particles, 20 iterations each,
//! without the final rearrangement. `cargo run --release --example sample_scaling`

use powerpack::optimize::psd::Psd;
use powerpack::optimize::sampler::{sample, SampleOptions};
use powerpack::polygon::Domain;
use powerpack::predicates::Point2;
use std::time::Instant;

fn main() {
    let bunny = Domain::embedded("bunny").unwrap();
    let psd = Psd::parse("paper").unwrap();
    println!("| particles | seconds per iteration | per particle (µs) |");
    println!("|---:|---:|---:|");
    for target in [300.0f64, 3_000.0, 30_000.0] {
        // The default sizing puts about 500 particles in the unscaled bunny.
        let k = (target / 500.0).sqrt();
        let scale = |r: &[Point2]| r.iter().map(|p| Point2::new(p.x * k, p.y * k)).collect();
        let domain = Domain::new(
            scale(bunny.outer()),
            bunny.holes().iter().map(|h| scale(h)).collect(),
        )
        .unwrap();
        let mut options = SampleOptions::default().with_iterations(20);
        options.jam_steps = 0;
        options.patience = 1000;
        let t0 = Instant::now();
        let r = sample(&domain, &psd, &options, |_| {}).unwrap();
        let per = t0.elapsed().as_secs_f64() / r.iterations as f64;
        let n = r.packing.particles.len();
        println!("| {n} | {per:.4} | {:.1} |", per / n as f64 * 1e6);
    }
}
