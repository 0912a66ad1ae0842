//! The sampler's speed goals as benchmarks: the default `sample bunny` (goal: 2 s on this
//! 2-core machine), and one power-diagram iteration (the diagram start, 20 iterations,
//! no compression) on the bunny and on the bunny scaled to about 3 000 particles, whose
//! time per particle must not grow faster than n log n. `cargo bench --bench sample`.
//! The 30 000-particle size and whole runs are `examples/sample_scaling.rs` (minutes).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use powerpack::optimize::psd::Psd;
use powerpack::optimize::sampler::{sample, SampleOptions, Start};
use powerpack::polygon::Domain;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let bunny = Domain::embedded("bunny").expect("embedded");
    let psd = Psd::parse("paper").expect("preset");
    let mut g = c.benchmark_group("sample");
    g.sample_size(10).measurement_time(Duration::from_secs(30));
    g.bench_function("bunny default", |b| {
        b.iter(|| sample(&bunny, &psd, &SampleOptions::default(), |_| {}).unwrap())
    });
    // 20 iterations with no early stop and no compression: the time is the iterations'.
    let mut diagram = SampleOptions::default()
        .with_start(Start::Diagram)
        .with_iterations(20);
    diagram.jam_steps = 0;
    diagram.patience = 1000;
    diagram.attempts = 1;
    // The unscaled bunny holds about 500 sites; area grows as k^2.
    for k in [1.0, 6f64.sqrt()] {
        let domain = bunny.scaled(k).expect("the bunny scaled up is valid");
        let sites = (500.0 * k * k).round() as u64;
        g.throughput(Throughput::Elements(20 * sites));
        g.bench_with_input(
            BenchmarkId::new("diagram 20 iterations", sites),
            &domain,
            |b, d| b.iter(|| sample(d, &psd, &diagram, |_| {}).unwrap()),
        );
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
