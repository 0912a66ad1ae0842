//! Regular triangulation build time on random weighted, zero-weight and integer-grid
//! inputs (fixed seeds). `cargo bench --bench triangulation`. The comparison against
//! CGAL on identical files, at up to 1e6 points, is `reference/bench_rt2.sh`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use powerpack::power::RegularTriangulation;
use powerpack::predicates::WeightedPoint;
use rand::{Rng, SeedableRng};

fn inputs(n: usize) -> Vec<(&'static str, Vec<WeightedPoint>)> {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(n as u64);
    let h = 1.0 / (n as f64).sqrt();
    let weighted = (0..n)
        .map(|_| {
            let r = rng.gen_range(0.0..0.45 * h);
            WeightedPoint::new(rng.gen(), rng.gen(), r * r)
        })
        .collect();
    let zero = (0..n)
        .map(|_| WeightedPoint::new(rng.gen(), rng.gen(), 0.0))
        .collect();
    let k = (n as f64).sqrt() as usize;
    let grid = (0..k * k)
        .map(|i| WeightedPoint::new((i % k) as f64, (i / k) as f64, 0.0))
        .collect();
    vec![("weighted", weighted), ("zero", zero), ("grid", grid)]
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("regular_triangulation");
    for n in [10_000usize, 100_000] {
        for (mode, pts) in inputs(n) {
            g.throughput(Throughput::Elements(pts.len() as u64));
            g.bench_with_input(BenchmarkId::new(mode, n), &pts, |b, pts| {
                b.iter(|| RegularTriangulation::new(pts).unwrap())
            });
        }
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
