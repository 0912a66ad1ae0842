//! A packing large enough for the tiled compression (`jamming::TILED_FROM` discs and
//! more): valid by the exact check, on the size and porosity goals, and the same bytes
//! whatever the number of threads.

use powerpack::optimize::jamming::TILED_FROM;
use powerpack::optimize::psd::Psd;
use powerpack::optimize::Particle;
use powerpack::polygon::Domain;
use powerpack::SampleOptions;

fn run(domain: &Domain, psd: &Psd, threads: usize) -> (Vec<Particle>, powerpack::SampleResult) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let options = SampleOptions::default();
    let result = pool.install(|| powerpack::sample(domain, psd, &options).unwrap());
    (result.packing.particles.clone(), result)
}

#[test]
fn a_tiled_packing_is_valid_dense_and_the_same_on_any_pool() {
    let psd = Psd::parse("paper").unwrap();
    // The default bunny holds about 466 discs: scale it to about 1.1 x TILED_FROM.
    let k = (1.1 * TILED_FROM as f64 / 466.0).sqrt();
    let domain = Domain::embedded("bunny").unwrap().scaled(k).unwrap();
    let (one, r1) = run(&domain, &psd, 1);
    let (two, _) = run(&domain, &psd, 2);
    assert!(one.len() >= TILED_FROM, "{} discs: not tiled", one.len());
    let bits = |ps: &[Particle]| -> Vec<[u64; 3]> {
        ps.iter()
            .map(|p| [p.x.to_bits(), p.y.to_bits(), p.r.to_bits()])
            .collect()
    };
    assert!(
        bits(&one) == bits(&two),
        "the pool's size changed the packing"
    );
    let m = &r1.metrics;
    assert_eq!((m.overlaps, m.outside, m.invalid), (0, 0, 0), "{m:?}");
    r1.packing.validate(&domain).unwrap();
    // The goals of issue #20 at 1e5 discs, and the sampler's size goals.
    assert!(m.porosity <= 0.115, "porosity {}", m.porosity);
    assert!(m.rmspe <= 0.10, "RMSPE {}", m.rmspe);
    assert!(m.bin_rmspe <= 0.05, "bin RMSPE {}", m.bin_rmspe);
}
