//! Predicates: naive float, filtered (default), and GMP oracle side by side, on random
//! and near-degenerate inputs. Also prints the naive kernel's wrong-sign rate and how
//! often the filter falls back to exact arithmetic. Run with
//! `cargo bench --bench predicates --features gmp`.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use powerpack::predicates::{self, filter, naive, Point2, WeightedPoint};
use rand::{Rng, SeedableRng};

const N: usize = 4096;

fn random_set(rng: &mut impl Rng) -> Vec<[WeightedPoint; 4]> {
    (0..N)
        .map(|_| {
            std::array::from_fn(|_| {
                WeightedPoint::new(
                    rng.gen_range(-1.0..1.0),
                    rng.gen_range(-1.0..1.0),
                    rng.gen_range(0.0..0.01),
                )
            })
        })
        .collect()
}

/// Four points rounded onto a circle, equal weights: the hard case of triangulations.
fn cocircular_set(rng: &mut impl Rng) -> Vec<[WeightedPoint; 4]> {
    (0..N)
        .map(|_| {
            let (cx, cy, r) = (
                rng.gen_range(-10.0..10.0),
                rng.gen_range(-10.0..10.0),
                rng.gen_range(0.5..5.0),
            );
            let mut t: [f64; 4] =
                std::array::from_fn(|_| rng.gen_range(0.0..std::f64::consts::TAU));
            t.sort_by(|a, b| a.partial_cmp(b).unwrap());
            t.map(|t: f64| WeightedPoint::new(cx + r * t.cos(), cy + r * t.sin(), 0.25))
        })
        .collect()
}

fn sets() -> Vec<(&'static str, Vec<[WeightedPoint; 4]>)> {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(42);
    vec![
        ("random", random_set(&mut rng)),
        ("cocircular", cocircular_set(&mut rng)),
    ]
}

fn report(name: &str, set: &[[WeightedPoint; 4]]) {
    let mut wrong = 0;
    let mut fallbacks = 0;
    let mut wrong_orient = 0;
    for [a, b, c, d] in set {
        let exact = predicates::power_test(a, b, c, d);
        if naive::power_test(a, b, c, d) != exact {
            wrong += 1;
        }
        if filter::power_test(a, b, c, d).is_none() {
            fallbacks += 1;
        }
        let (pa, pb, pc) = (a.position(), b.position(), c.position());
        if naive::orient2d(&pa, &pb, &pc) != predicates::orient2d(&pa, &pb, &pc) {
            wrong_orient += 1;
        }
    }
    let pct = |k: usize| 100.0 * k as f64 / set.len() as f64;
    eprintln!(
        "[{name}] power test: naive wrong sign {:.2}%, filter fallback {:.2}%; orient2d naive wrong {:.2}%",
        pct(wrong),
        pct(fallbacks),
        pct(wrong_orient)
    );
}

fn bench_power(c: &mut Criterion) {
    for (name, set) in sets() {
        report(name, &set);
        let mut g = c.benchmark_group(format!("power_test/{name}"));
        g.throughput(Throughput::Elements(set.len() as u64));
        g.bench_function("naive", |bch| {
            bch.iter(|| {
                set.iter()
                    .map(|[a, b, c, d]| naive::power_test(a, b, c, d) as i32)
                    .sum::<i32>()
            })
        });
        g.bench_function("filtered", |bch| {
            bch.iter(|| {
                set.iter()
                    .map(|[a, b, c, d]| predicates::power_test(a, b, c, d) as i32)
                    .sum::<i32>()
            })
        });
        #[cfg(feature = "gmp")]
        g.bench_function("rug", |bch| {
            bch.iter(|| {
                set.iter()
                    .map(|[a, b, c, d]| predicates::oracle::power_test(a, b, c, d) as i32)
                    .sum::<i32>()
            })
        });
        g.finish();

        let mut g = c.benchmark_group(format!("orient2d/{name}"));
        let tri: Vec<[Point2; 3]> = set
            .iter()
            .map(|q| [q[0].position(), q[1].position(), q[2].position()])
            .collect();
        g.throughput(Throughput::Elements(tri.len() as u64));
        g.bench_function("naive", |bch| {
            bch.iter(|| {
                tri.iter()
                    .map(|[a, b, c]| naive::orient2d(a, b, c) as i32)
                    .sum::<i32>()
            })
        });
        g.bench_function("filtered", |bch| {
            bch.iter(|| {
                tri.iter()
                    .map(|[a, b, c]| predicates::orient2d(a, b, c) as i32)
                    .sum::<i32>()
            })
        });
        g.finish();
    }
    black_box(());
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(2)).warm_up_time(std::time::Duration::from_millis(500));
    targets = bench_power
}
criterion_main!(benches);
