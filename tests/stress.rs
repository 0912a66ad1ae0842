//! The stress suite as a test target: a sample of every generator through our pipeline
//! (zero invalid results, zero panics) and the naive comparison. The full run is
//! `powerpack stress --cases 1000000` (see docs/stress.md); `STRESS_CASES` and
//! `STRESS_SEED` resize and reseed this one.

use powerpack::power::RegularTriangulation;
use powerpack::stress::{self, Generator, NaiveStage, StressOptions, Verdict};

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
    // Near-collinear rows and rounded circles break plain float predicates often, tiny
    // coordinates the restriction's too; the exact checks must notice every time, and
    // the runner must survive their panics.
    let options = StressOptions {
        cases: 300,
        seed: 5,
        generators: vec![Generator::NearCollinear, Generator::Circle, Generator::Tiny],
        ..StressOptions::default()
    };
    let report = stress::run(&options, |_| {});
    assert_eq!(report.failure_count(), 0, "{}", report.summary());
    let total = report.total();
    assert!(
        total.naive_failures() > 0,
        "the naive build never failed:\n{}",
        report.summary()
    );
    for stage in NaiveStage::ALL {
        let t = total.naive_stage(stage);
        assert_eq!(t.runs, 300, "{}", stage.name());
        assert!(
            t.failures() > 0,
            "naive {} never failed:\n{}",
            stage.name(),
            report.summary()
        );
    }
    let md = report.to_markdown();
    assert!(md.contains("| near-collinear |"));
    assert!(md.contains("naive: restriction on our triangulation"));
}

/// Pinned cases of the default options (seed 1) on which each naive stage fails while
/// ours passes, so that the comparison cannot silently become a no-op.
#[test]
fn each_naive_stage_fails_on_a_known_bad_case() {
    let options = StressOptions::default();
    let failed = |v: Option<&Verdict>| v.expect("the stage ran").is_failure();
    let mut mics = stress::check::MicTally::default();
    // (case, generator, [triangulation, + restriction, restriction on ours, MIC])
    for (k, g, expected) in [
        // Near 1e-150: every naive stage breaks.
        (16, Generator::Tiny, [true; 4]),
        // A valid naive triangulation, but the naive restriction is wrong on it and on
        // ours.
        (6, Generator::Tiny, [false, true, true, true]),
        // Integer polygon, exact triangulation and restriction even in floats; the
        // uncertified float MIC pokes out of its cell or domain.
        (8, Generator::DomainBoundary, [false, false, false, true]),
    ] {
        let (h, case) = stress::case(&options, k);
        assert_eq!(h, g, "case {k}");
        assert_eq!(
            stress::run_ours(&case, &mut mics),
            Verdict::Valid,
            "case {k}"
        );
        let t = RegularTriangulation::new(&case.sites).unwrap();
        let d = t.restricted_to(&case.domain);
        let v = stress::run_naive(&case, Some((&t, &d)));
        let got = NaiveStage::ALL.map(|s| failed(v.stage(s)));
        assert_eq!(got, expected, "case {k}: {v:?}");
    }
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

/// Regressions found by the suite, as literal inputs (independent of the generators).
mod found {
    use powerpack::polygon::Domain;
    use powerpack::predicates::{Point2, WeightedPoint};
    use powerpack::stress::{self, Case, Verdict};

    fn wp(v: &[(f64, f64)]) -> Vec<WeightedPoint> {
        v.iter()
            .map(|&(x, y)| WeightedPoint::new(x, y, 0.0))
            .collect()
    }

    fn boxed(lo: (f64, f64), hi: (f64, f64)) -> Domain {
        Domain::new(
            vec![
                Point2::new(lo.0, lo.1),
                Point2::new(hi.0, lo.1),
                Point2::new(hi.0, hi.1),
                Point2::new(lo.0, hi.1),
            ],
            vec![],
        )
        .unwrap()
    }

    fn valid(case: &Case) {
        let mut mics = stress::check::MicTally::default();
        assert_eq!(stress::run_ours(case, &mut mics), Verdict::Valid);
    }

    /// A diagonal row with one site one ulp below another: the power centre of the
    /// sliver triangle was computed from its far vertex and came out one unit off, so
    /// neighbouring cells disagreed and the areas missed 2.4% of the domain.
    #[test]
    fn sites_one_ulp_apart_on_a_row() {
        let sites = wp(&[
            (-858.0, -1480.0),
            (-193.0, -815.0),
            (-130.0, -752.0),
            (217.0, -405.0),
            (413.0, -209.0),
            (-193.0, -815.0000000000001),
            (-859.9999999999999, -1482.0),
            (954.0, 332.0),
            (-931.0, -1553.0),
            (-673.0, -1295.0000000000002),
            (-800.0, -1421.9999999999998),
            (505.0, -117.0),
            (817.0, 195.0),
            (-270.0, 871.0000000000001),
            (593.0, 871.0),
            (75.0, 871.0),
            (31.0, 870.9999999999999),
            (-652.0, 871.0),
            (-921.0, 871.0),
            (339.0, 871.0),
        ]);
        valid(&Case {
            sites,
            domain: boxed((-931.0, -1553.0), (954.0, 871.0000000000001)),
        });
    }

    /// Two sites one ulp apart on a domain edge: the bisector's crossing with the edge
    /// was computed as a difference of two large powers and landed anywhere on it.
    #[test]
    fn sites_one_ulp_apart_on_an_edge() {
        let g = 29.893133711485078f64;
        let g1 = f64::from_bits(g.to_bits() + 1);
        let sites = wp(&[(g, 6.4), (g1, 6.4), (10.0, 30.0), (50.0, 30.0), (40.0, 2.0)]);
        valid(&Case {
            sites,
            domain: boxed((0.0, 6.4), (64.0, 64.0)),
        });
    }

    /// Coordinates near 1e150: the power centres overflowed to NaN before they were
    /// computed on rescaled offsets.
    #[test]
    fn a_grid_near_the_upper_limit() {
        let s = 1e149;
        let sites: Vec<_> = (0..5)
            .flat_map(|i| {
                (0..4).map(move |j| WeightedPoint::new(i as f64 * 3.0 * s, j as f64 * 2.0 * s, 0.0))
            })
            .collect();
        valid(&Case {
            sites,
            domain: boxed((0.0, 0.0), (12.0 * s, 6.0 * s)),
        });
    }

    /// Found by the `restricted` fuzz target: sites about 6e149 from the origin around
    /// a unit-sized domain. The topology was exact, but the bisector crossings were
    /// float constructions whose absolute error scales with the sites' magnitude (the
    /// bisector's offset is a difference of terms near 1e300): the areas summed to
    /// 1.625 instead of 1.5. Crossings now take the exact power differences, rounded,
    /// whenever the float ones are not certainly accurate.
    #[test]
    fn far_sites_small_domain() {
        let s = 6.137607389805266e149;
        let sites = vec![
            WeightedPoint::new(s, 0.0, 0.0),
            WeightedPoint::new(0.0, s, 0.0),
            WeightedPoint::new(-s, 0.0, 0.0),
            WeightedPoint::new(-5.114672824837722e149, -8.183476519740355e149, 0.0),
        ];
        let domain = Domain::new(
            vec![
                Point2::new(0.5, 3.5),
                Point2::new(-4.0, 0.5),
                Point2::new(2.0, -2.5),
                Point2::new(-3.5, 0.5),
            ],
            vec![],
        )
        .unwrap();
        valid(&Case { sites, domain });
    }

    /// A sliver a few ulps tall at 1e-149: the MIC's branch and bound asked for ~1e16 initial
    /// cells (aspect ratio) and ran out of memory.
    #[test]
    fn mic_of_a_sliver_box() {
        let y0: f64 = 1.1999999999999998e-149;
        let y1 = 1.2000000000000003e-149;
        let ym = f64::from_bits(y0.to_bits() + 1);
        // A reflex vertex in the top edge, so the general (branch and bound) path runs.
        let ring = vec![
            Point2::new(-1.2e-149, y0),
            Point2::new(1.2e-149, y0),
            Point2::new(1.2e-149, y1),
            Point2::new(0.0, ym),
            Point2::new(-1.2e-149, y1),
        ];
        // What it guards against is the out-of-memory abort. Accepted: a disc certified
        // inside, or the typed error for a polygon too thin for f64 (what it gives now:
        // the sliver is a few ulps tall); any other error fails.
        match powerpack::skeleton::polygon_mic(&ring, &[]) {
            Ok(c) => assert!(powerpack::skeleton::disc_inside_polygon(
                &ring,
                &[],
                &c.center_approx,
                c.radius
            )),
            Err(e) => assert!(matches!(e, powerpack::skeleton::MicError::TooThin), "{e:?}"),
        }
    }

    /// Seed 20261213, case 530426 of the 1e6 run (865146 is alike): a vertical row at
    /// 5e-150 with sites one ulp apart. The crossing construction's power differences
    /// were near 1e-316, subnormal, so their float values carried an absolute underflow
    /// error the relative accuracy test did not see; crossings moved by ~1e-8 of the edge
    /// and the areas missed the domain's by 1.7e-9 (tolerance 1e-9). The construction now
    /// scales its terms by a power of two first.
    #[test]
    fn sites_one_ulp_apart_near_1e_minus_150() {
        let x = 5e-150;
        let ys = [
            1.0000000000000001e-150,
            1.0000000000000003e-150,
            -1.5e-150,
            -3.5e-150,
            2.5000000000000005e-150,
            3.5e-150,
            0.0,
            9.999999999999999e-151,
            2e-150,
            0.0,
            -2e-150,
        ];
        let sites: Vec<_> = ys.iter().map(|&y| WeightedPoint::new(x, y, 0.0)).collect();
        let domain = boxed((4e-150, -3.5e-150), (6e-150, 3.5e-150));
        valid(&Case { sites, domain });
    }
}
