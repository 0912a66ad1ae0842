//! Exact validation of a polygon domain (`Domain::new`: the sweep for self-intersections,
//! ring nesting, orientation) on the largest embedded shape. `cargo bench --bench polygon`.
//! Was the unasserted timing test `validation_time_of_the_largest_embedded_shape` in
//! tests/polygon.rs (0.08-0.12 ms per validation of the dragon's 211 vertices there).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use powerpack::polygon::{embedded_names, Domain};

fn bench(c: &mut Criterion) {
    let largest = embedded_names()
        .iter()
        .map(|n| Domain::embedded(n).expect("embedded shape"))
        .max_by_key(Domain::vertex_count)
        .expect("some embedded shape");
    let (outer, holes) = (largest.outer().to_vec(), largest.holes().to_vec());
    let mut g = c.benchmark_group("domain_validation");
    g.throughput(Throughput::Elements(largest.vertex_count() as u64));
    g.bench_function(largest.name().unwrap_or("largest"), |b| {
        b.iter(|| Domain::new(outer.clone(), holes.clone()).unwrap())
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
