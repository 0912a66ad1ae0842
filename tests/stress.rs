//! The stress suite as a test target: a sample of every generator through our pipeline
//! (zero invalid results, zero panics) and the naive comparison. The full run is
//! `powerpack stress --cases 1000000` (see docs/stress.md); `STRESS_CASES` and
//! `STRESS_SEED` resize and reseed this one.

use powerpack::stress::{self, Generator, StressOptions, Verdict};

fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

#[test]
fn every_generator_gives_only_valid_results() {
    let options = StressOptions {
        cases: env_u64("STRESS_CASES", 2_000),
        seed: env_u64("STRESS_SEED", 20_261_212),
        ..StressOptions::default()
    };
    let report = stress::run(&options, |_| {});
    assert_eq!(report.failure_count(), 0, "{}", report.summary());
    for (g, t) in &report.tallies {
        assert!(t.cases > 0, "{} ran no case", g.name());
    }
}

#[test]
fn the_naive_variant_fails_where_expected_and_is_caught() {
    // Near-collinear rows break plain float predicates often; the exact validate()
    // must notice every time, and the runner must survive their panics.
    let options = StressOptions {
        cases: 300,
        seed: 5,
        generators: vec![Generator::NearCollinear, Generator::Circle],
        ..StressOptions::default()
    };
    let report = stress::run(&options, |_| {});
    assert_eq!(report.failure_count(), 0, "{}", report.summary());
    let naive = report.total().naive_failures();
    assert!(
        naive > 0,
        "the naive build never failed:\n{}",
        report.summary()
    );
    assert!(report.to_markdown().contains("| near-collinear |"));
}

#[test]
fn a_case_replays_from_seed_and_index() {
    let options = StressOptions::default();
    for k in [0, 7, 123] {
        let (g1, a) = stress::case(&options, k);
        let (g2, b) = stress::case(&options, k);
        assert_eq!(g1, g2);
        assert_eq!(a.sites, b.sites);
        assert_eq!(a.domain, b.domain);
    }
}

#[test]
fn ours_is_valid_on_a_grid_the_naive_build_handles_too() {
    let sites: Vec<_> = (0..6)
        .flat_map(|i| {
            (0..6).map(move |j| powerpack::predicates::WeightedPoint::new(i as f64, j as f64, 0.0))
        })
        .collect();
    let domain = powerpack::polygon::Domain::new(
        vec![
            powerpack::predicates::Point2::new(0.0, 0.0),
            powerpack::predicates::Point2::new(5.0, 0.0),
            powerpack::predicates::Point2::new(5.0, 5.0),
            powerpack::predicates::Point2::new(0.0, 5.0),
        ],
        vec![],
    )
    .unwrap();
    let case = stress::Case { sites, domain };
    let mut mics = stress::check::MicTally::default();
    assert_eq!(stress::run_ours(&case, &mut mics), Verdict::Valid);
    assert!(mics.certified > 0);
}
