//! The restricted power diagram against the triangulation alone, side by side in one run
//! (the goal is at most 2x): random weighted sites in the bunny scaled up to keep their
//! density fixed, at 1e3 and 1e4 sites. `cargo bench --bench restricted`. The ratios
//! at 1e3, 1e4 and 1e5 on one thread and on the pool: `cargo run --release --example
//! restricted_timing`.

#[path = "support/timing_sites.rs"]
mod timing_sites;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use powerpack::polygon::Domain;
use powerpack::power::RegularTriangulation;

fn bench(c: &mut Criterion) {
    let bunny = Domain::embedded("bunny").expect("embedded shape");
    let mut g = c.benchmark_group("restricted_diagram");
    for n in [1_000usize, 10_000] {
        let domain = bunny
            .scaled((n as f64 / 1000.0).sqrt())
            .expect("positive scale");
        let sites = timing_sites::weighted_sites_in(&domain, n);
        let t = RegularTriangulation::new(&sites).expect("valid sites");
        g.throughput(Throughput::Elements(n as u64));
        g.bench_with_input(BenchmarkId::new("triangulation", n), &sites, |b, s| {
            b.iter(|| RegularTriangulation::new(s).unwrap())
        });
        g.bench_with_input(BenchmarkId::new("restricted", n), &t, |b, t| {
            b.iter(|| t.restricted_to(&domain))
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
