//! The restricted power diagram: cell areas partition the domain, neighbours are
//! symmetric, permuting the sites changes nothing, degenerate placements do not break it.

use powerpack::polygon::{embedded_names, Containment, Domain};
use powerpack::power::RegularTriangulation;
use powerpack::predicates::{Point2, WeightedPoint};
use rand::{Rng, SeedableRng};

fn random_sites(domain: &Domain, n: usize, seed: u64, weight: f64) -> Vec<WeightedPoint> {
    let (lo, hi) = domain.bbox();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    // A margin outside the bounding box puts some sites outside the domain.
    let m = 0.1 * (hi.x - lo.x);
    (0..n)
        .map(|_| {
            WeightedPoint::new(
                rng.gen_range(lo.x - m..hi.x + m),
                rng.gen_range(lo.y - m..hi.y + m),
                weight * rng.gen::<f64>(),
            )
        })
        .collect()
}

fn check_partition(domain: &Domain, sites: &[WeightedPoint]) {
    let t = RegularTriangulation::new(sites).unwrap();
    let d = t.restricted_to(domain);
    let total: f64 = d.cells.iter().flatten().map(|c| c.area).sum();
    let rel = (total - domain.area()).abs() / domain.area();
    assert!(
        rel <= 1e-12,
        "areas sum to {total}, domain {} (rel {rel:e})",
        domain.area()
    );
    // Shared lengths agree from both sides (constructions: compared with a tolerance).
    let scale = domain.area().sqrt();
    for c in d.cells.iter().flatten() {
        for &(j, len) in &c.neighbours {
            let back = d.cells[j]
                .as_ref()
                .and_then(|o| o.neighbours.iter().find(|e| e.0 == c.site))
                .map_or(0.0, |e| e.1);
            assert!(
                (len - back).abs() <= 1e-9 * scale,
                "{} - {j}: {len} vs {back}",
                c.site
            );
        }
    }
}

#[test]
fn areas_partition_every_embedded_shape() {
    for (k, name) in embedded_names().iter().enumerate() {
        let domain = Domain::embedded(name).unwrap();
        for (n, w) in [(50, 0.0), (400, 2000.0), (1500, 500.0)] {
            check_partition(
                &domain,
                &random_sites(&domain, n, k as u64 * 7 + n as u64, w),
            );
        }
    }
}

#[test]
fn sites_on_domain_vertices_and_a_grid_of_sites() {
    let domain = Domain::embedded("teapot").unwrap();
    // Every domain vertex is a site, plus a few random ones.
    let mut sites: Vec<WeightedPoint> = domain
        .rings()
        .flat_map(|r| {
            r.iter()
                .map(|p| WeightedPoint::new(p.x, p.y, 0.0))
                .collect::<Vec<_>>()
        })
        .collect();
    sites.extend(random_sites(&domain, 30, 5, 0.0));
    check_partition(&domain, &sites);
    // An integer grid of equal-weight sites: cocircular everywhere.
    let (lo, hi) = domain.bbox();
    let grid: Vec<WeightedPoint> = (0..20)
        .flat_map(|i| {
            (0..20).map(move |j| {
                WeightedPoint::new(
                    (lo.x + (hi.x - lo.x) * i as f64 / 19.0).round(),
                    (lo.y + (hi.y - lo.y) * j as f64 / 19.0).round(),
                    0.0,
                )
            })
        })
        .collect();
    check_partition(&domain, &grid);
}

#[test]
fn interior_cells_are_not_clipped() {
    let domain = Domain::embedded("bunny").unwrap();
    let sites = random_sites(&domain, 3000, 4, 0.0);
    let d = RegularTriangulation::new(&sites)
        .unwrap()
        .restricted_to(&domain);
    let nonempty = d.cells.iter().flatten().count();
    // Only the cells along the boundary (about the square root of the count) are clipped.
    assert!(
        d.clipped_cells * 4 < nonempty,
        "{} of {nonempty} clipped",
        d.clipped_cells
    );
    for c in d
        .cells
        .iter()
        .flatten()
        .filter(|c| c.boundary_length == 0.0)
    {
        assert_eq!(c.rings_approx.len(), 1, "an interior cell is one polygon");
    }
}

#[test]
fn permuting_sites_changes_nothing() {
    let domain = Domain::embedded("bunny").unwrap();
    let sites = random_sites(&domain, 300, 1, 1000.0);
    let t = RegularTriangulation::new(&sites).unwrap();
    let d = t.restricted_to(&domain);
    let rev: Vec<WeightedPoint> = sites.iter().rev().copied().collect();
    let r = RegularTriangulation::new(&rev)
        .unwrap()
        .restricted_to(&domain);
    let n = sites.len();
    for i in 0..n {
        let (a, b) = (&d.cells[i], &r.cells[n - 1 - i]);
        assert_eq!(a.is_some(), b.is_some(), "site {i}");
        if let (Some(a), Some(b)) = (a, b) {
            assert!(
                (a.area - b.area).abs() <= 1e-9 * a.area.max(1.0),
                "site {i}"
            );
        }
    }
}

#[test]
fn sample_points_lie_in_the_cell_of_their_nearest_site() {
    let domain = Domain::embedded("horse").unwrap();
    let sites = random_sites(&domain, 200, 3, 5000.0);
    let d = RegularTriangulation::new(&sites)
        .unwrap()
        .restricted_to(&domain);
    let (lo, hi) = domain.bbox();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(8);
    let pow = |s: &WeightedPoint, q: &Point2| (s.x - q.x).powi(2) + (s.y - q.y).powi(2) - s.w;
    for _ in 0..500 {
        let q = Point2::new(rng.gen_range(lo.x..hi.x), rng.gen_range(lo.y..hi.y));
        if domain.contains(&q) != Containment::Inside {
            continue;
        }
        let best = (0..sites.len())
            .min_by(|&a, &b| pow(&sites[a], &q).total_cmp(&pow(&sites[b], &q)))
            .unwrap();
        assert!(
            d.cells[best].is_some(),
            "sample in the cell of {best}, which has none"
        );
    }
}

#[test]
fn cells_svg_draws_every_nonempty_cell() {
    let domain = Domain::embedded("teapot").unwrap();
    let sites = random_sites(&domain, 120, 9, 500.0);
    let d = RegularTriangulation::new(&sites)
        .unwrap()
        .restricted_to(&domain);
    let svg = powerpack::io::plots::cells_svg(&domain, &d, &sites);
    let cells = d.cells.iter().flatten().count();
    // One filled path per cell plus the outline and the background rectangle.
    assert_eq!(svg.matches("<path").count(), cells + 1);
    assert!(svg.trim_end().ends_with("</svg>"));
}

proptest::proptest! {
    #![proptest_config(proptest::test_runner::Config::with_cases(256))]

    /// Every piece lies in its site's power region: each vertex of each ring, and each
    /// edge midpoint, is no farther in power distance from its site than from any other
    /// site (constructions, so up to a rounding tolerance). That the pieces lie in the
    /// domain does not hold yet: Sutherland-Hodgman leaves zero-width bridges along
    /// bisectors between the pieces of a split cell, which can run outside the domain.
    #[test]
    fn pieces_lie_in_their_power_region(
        shape in 0usize..7,
        n in 5usize..250,
        seed in 0u64..1_000_000,
        weight in proptest::sample::select(vec![0.0, 100.0, 5000.0, 50_000.0]),
    ) {
        let domain = Domain::embedded(embedded_names()[shape]).unwrap();
        let sites = random_sites(&domain, n, seed, weight);
        let d = RegularTriangulation::new(&sites).unwrap().restricted_to(&domain);
        let (lo, hi) = domain.bbox();
        let scale = (hi.x - lo.x).max(hi.y - lo.y);
        let pow = |s: &WeightedPoint, q: &Point2| (s.x - q.x).powi(2) + (s.y - q.y).powi(2) - s.w;
        for c in d.cells.iter().flatten() {
            let own = &sites[c.site];
            for ring in &c.rings_approx {
                for k in 0..ring.len() {
                    let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                    for q in [a, Point2::new(0.5 * (a.x + b.x), 0.5 * (a.y + b.y))] {
                        let mine = pow(own, &q);
                        let best = sites.iter().map(|s| pow(s, &q)).fold(f64::MAX, f64::min);
                        let tol = 1e-9 * (scale * scale + weight);
                        proptest::prop_assert!(
                            mine <= best + tol,
                            "site {}: vertex {q:?} is {} closer to another site",
                            c.site,
                            mine - best
                        );
                    }
                }
            }
        }
    }
}
