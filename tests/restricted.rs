//! The restricted power diagram: cell areas partition the domain, neighbours are
//! symmetric, permuting the sites changes nothing, degenerate placements do not break it.

use powerpack::polygon::{embedded_names, Containment, Domain};
use powerpack::power::{RegularTriangulation, RestrictedCell, RestrictedDiagram};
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
    check_diagram(domain, &t.restricted_to(domain));
}

/// The cells' areas sum to the domain's within a relative 1e-12 and every shared length
/// is the same seen from both cells.
fn check_diagram(domain: &Domain, d: &RestrictedDiagram) {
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
    let sites = teapot_vertex_sites(&domain);
    assert_eq!(
        sites.len(),
        domain.rings().map(|r| r.len()).sum::<usize>() + 30
    );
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

/// The sites of `sites_on_domain_vertices_and_a_grid_of_sites`: every teapot vertex plus
/// 30 random sites.
fn teapot_vertex_sites(domain: &Domain) -> Vec<WeightedPoint> {
    let mut sites: Vec<WeightedPoint> = domain
        .rings()
        .flat_map(|r| {
            r.iter()
                .map(|p| WeightedPoint::new(p.x, p.y, 0.0))
                .collect::<Vec<_>>()
        })
        .collect();
    sites.extend(random_sites(domain, 30, 5, 0.0));
    sites
}

// The checker itself must fail on a broken partition: the teapot-vertex diagram with one
// cell dropped, and with one shared length changed on one side only.
#[test]
#[should_panic(expected = "areas sum to")]
fn check_partition_fails_on_a_missing_cell() {
    let domain = Domain::embedded("teapot").unwrap();
    let sites = teapot_vertex_sites(&domain);
    let mut d = RegularTriangulation::new(&sites)
        .unwrap()
        .restricted_to(&domain);
    let k = d.cells.iter().position(Option::is_some).unwrap();
    d.cells[k] = None;
    check_diagram(&domain, &d);
}

#[test]
#[should_panic(expected = " vs ")]
fn check_partition_fails_on_a_one_sided_neighbour_length() {
    let domain = Domain::embedded("teapot").unwrap();
    let sites = teapot_vertex_sites(&domain);
    let mut d = RegularTriangulation::new(&sites)
        .unwrap()
        .restricted_to(&domain);
    let c = d
        .cells
        .iter_mut()
        .flatten()
        .find(|c| !c.neighbours.is_empty())
        .unwrap();
    c.neighbours[0].1 *= 1.5;
    check_diagram(&domain, &d);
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

fn p(x: f64, y: f64) -> Point2 {
    Point2::new(x, y)
}

/// The diagram of [`unit_cell_sites`] restricted to `domain`.
fn unit_cell_diagram(domain: &Domain) -> RestrictedDiagram {
    RegularTriangulation::new(&unit_cell_sites())
        .unwrap()
        .restricted_to(domain)
}

/// The signed areas of a cell's rings, smallest first.
fn sorted_ring_areas(c: &RestrictedCell) -> Vec<f64> {
    let mut areas: Vec<f64> = c.rings_approx.iter().map(|r| signed_area(r)).collect();
    areas.sort_by(f64::total_cmp);
    areas
}

/// The site at (0.5, 0.5) among its eight neighbours on a unit grid: its power cell is
/// the unit square [0, 1]^2.
fn unit_cell_sites() -> Vec<WeightedPoint> {
    let mut sites = vec![WeightedPoint::new(0.5, 0.5, 0.0)];
    for (dx, dy) in [
        (-1., -1.),
        (0., -1.),
        (1., -1.),
        (-1., 0.),
        (1., 0.),
        (-1., 1.),
        (0., 1.),
        (1., 1.),
    ] {
        sites.push(WeightedPoint::new(0.5 + dx, 0.5 + dy, 0.0));
    }
    sites
}

fn signed_area(r: &[Point2]) -> f64 {
    (0..r.len())
        .map(|k| {
            let (a, b) = (r[k], r[(k + 1) % r.len()]);
            a.x * b.y - a.y * b.x
        })
        .sum::<f64>()
        / 2.0
}

/// Two edges (of any rings of a cell) on one line, overlapping, walked opposite ways.
fn has_zero_width_pair(rings: &[Vec<Point2>]) -> bool {
    let edges: Vec<(Point2, Point2)> = rings
        .iter()
        .flat_map(|r| (0..r.len()).map(move |k| (r[k], r[(k + 1) % r.len()])))
        .collect();
    let cross =
        |o: Point2, a: Point2, b: Point2| (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    edges.iter().enumerate().any(|(x, &(a, b))| {
        edges[x + 1..].iter().any(|&(c, d)| {
            let len = ((b.x - a.x).powi(2) + (b.y - a.y).powi(2)).sqrt();
            let collinear = cross(a, b, c).abs() <= 1e-12 * len * len
                && cross(a, b, d).abs() <= 1e-12 * len * len;
            let (ux, uy) = (b.x - a.x, b.y - a.y);
            let t = |q: Point2| ((q.x - a.x) * ux + (q.y - a.y) * uy) / (len * len);
            let opposite = (d.x - c.x) * ux + (d.y - c.y) * uy < 0.0;
            let (t0, t1) = (t(c).min(t(d)), t(c).max(t(d)));
            collinear && opposite && t1 > 1e-9 && t0 < 1.0 - 1e-9
        })
    })
}

#[test]
fn a_cell_split_by_a_reflex_notch_is_two_separate_pieces() {
    // A square with a notch cut in from the right, across the whole unit cell: the cell
    // meets the domain in [0, 1] x [0, 0.4] and [0, 1] x [0.6, 1].
    let domain = Domain::new(
        vec![
            p(-1., -1.),
            p(2., -1.),
            p(2., 0.4),
            p(-0.5, 0.4),
            p(-0.5, 0.6),
            p(2., 0.6),
            p(2., 2.),
            p(-1., 2.),
        ],
        vec![],
    )
    .unwrap();
    let d = unit_cell_diagram(&domain);
    let c = d.cells[0].as_ref().unwrap();
    assert_eq!(c.pieces, 2);
    assert_eq!(c.rings_approx.len(), 2, "{:?}", c.rings_approx);
    let areas = sorted_ring_areas(c);
    for a in areas {
        assert!((a - 0.4).abs() < 1e-12, "piece area {a}");
    }
    assert!(
        !has_zero_width_pair(&c.rings_approx),
        "{:?}",
        c.rings_approx
    );
    assert!((c.area - 0.8).abs() < 1e-12);
    // The neighbour across the notch's left end meets the cell on two stretches of one
    // bisector, 0.4 long each; those to the right lie in the notch's line of sight.
    let left = c.neighbours.iter().find(|e| e.0 == 4).unwrap();
    assert!((left.1 - 0.8).abs() < 1e-12, "{left:?}");
    check_partition(&domain, &unit_cell_sites());
}

#[test]
fn a_domain_wall_on_a_bisector_leaves_no_spike() {
    // A notch from the top whose right wall x = 2 lies on the bisector of the grid sites
    // (1, 1) and (3, 1): the cell [0, 2]^2 minus the notch is one L-shaped piece.
    let domain = Domain::new(
        vec![
            p(0., 0.),
            p(4., 0.),
            p(4., 3.),
            p(2., 3.),
            p(2., 1.),
            p(1., 1.),
            p(1., 3.),
            p(0., 3.),
        ],
        vec![],
    )
    .unwrap();
    let sites: Vec<WeightedPoint> = [-1., 1., 3., 5.]
        .iter()
        .flat_map(|&x| [-1., 1., 3., 5.].map(|y| WeightedPoint::new(x, y, 0.0)))
        .collect();
    let d = RegularTriangulation::new(&sites)
        .unwrap()
        .restricted_to(&domain);
    let c = d.cells[5].as_ref().unwrap();
    assert_eq!((sites[5].x, sites[5].y), (1., 1.));
    assert_eq!((c.pieces, c.rings_approx.len()), (1, 1));
    assert!((c.area - 3.0).abs() < 1e-12);
    for c in d.cells.iter().flatten() {
        assert!(
            !has_zero_width_pair(&c.rings_approx),
            "site {}: {:?}",
            c.site,
            c.rings_approx
        );
    }
    check_partition(&domain, &unit_cell_sites());
}

#[test]
fn cells_csv_counts_the_pieces_of_a_split_cell() {
    let dir = tempfile::tempdir().unwrap();
    let (poly, sites, csv) = (
        dir.path().join("notch.wkt"),
        dir.path().join("sites.txt"),
        dir.path().join("cells.csv"),
    );
    std::fs::write(
        &poly,
        "POLYGON((-1 -1, 2 -1, 2 0.4, -0.5 0.4, -0.5 0.6, 2 0.6, 2 2, -1 2, -1 -1))",
    )
    .unwrap();
    let text: String = unit_cell_sites()
        .iter()
        .map(|s| format!("{} {} {}\n", s.x, s.y, s.w))
        .collect();
    std::fs::write(&sites, text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_powerpack"))
        .args(["cells", "--polygon"])
        .arg(&poly)
        .arg("--sites")
        .arg(&sites)
        .arg("--csv")
        .arg(&csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = std::fs::read_to_string(&csv).unwrap();
    let row: Vec<&str> = table.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(row[0], "0");
    assert_eq!(row[4], "2", "pieces of the split cell: {table}");
}

#[test]
fn holes_cut_by_a_cell_join_its_outer_ring_and_holes_inside_stay_holes() {
    let square = vec![p(-1., -1.), p(2., -1.), p(2., 2.), p(-1., 2.)];
    let sites = unit_cell_sites();
    // A hole across the cell's right edge: one piece, one ring with a notch.
    let crossing = vec![p(0.8, 0.3), p(1.3, 0.3), p(1.3, 0.7), p(0.8, 0.7)];
    let domain = Domain::new(square.clone(), vec![crossing]).unwrap();
    let d = RegularTriangulation::new(&sites)
        .unwrap()
        .restricted_to(&domain);
    let c = d.cells[0].as_ref().unwrap();
    assert_eq!(
        (c.pieces, c.rings_approx.len()),
        (1, 1),
        "{:?}",
        c.rings_approx
    );
    assert!((signed_area(&c.rings_approx[0]) - 0.92).abs() < 1e-12);
    assert!(!has_zero_width_pair(&c.rings_approx));
    // A hole wholly inside the cell: one piece with a hole.
    let inside = vec![p(0.4, 0.4), p(0.6, 0.4), p(0.6, 0.6), p(0.4, 0.6)];
    let domain = Domain::new(square.clone(), vec![inside]).unwrap();
    let d = RegularTriangulation::new(&sites)
        .unwrap()
        .restricted_to(&domain);
    let c = d.cells[0].as_ref().unwrap();
    assert_eq!((c.pieces, c.rings_approx.len()), (1, 2));
    // Two holes splitting the cell (top and bottom strips remain, joined on the left).
    let holes = vec![
        vec![p(0.2, 0.3), p(1.5, 0.3), p(1.5, 0.45), p(0.2, 0.45)],
        vec![p(-0.5, 0.55), p(0.8, 0.55), p(0.8, 0.7), p(-0.5, 0.7)],
    ];
    let domain = Domain::new(square, holes).unwrap();
    let d = RegularTriangulation::new(&sites)
        .unwrap()
        .restricted_to(&domain);
    let c = d.cells[0].as_ref().unwrap();
    assert_eq!(c.pieces, 1, "{:?}", c.rings_approx);
    assert!(
        !has_zero_width_pair(&c.rings_approx),
        "{:?}",
        c.rings_approx
    );
    check_partition(&domain, &unit_cell_sites());
}

proptest::proptest! {
    #![proptest_config(proptest::test_runner::Config::with_cases(256))]

    /// Every piece lies in its site's power region: each vertex of each ring, and each
    /// edge midpoint, is no farther in power distance from its site than from any other
    /// site (constructions, so up to a rounding tolerance). And in the domain: a bridge
    /// between the pieces of a split cell would run outside it. And stitched cells agree
    /// with the same cells clipped ring by ring.
    #[test]
    fn pieces_lie_in_their_power_region(
        shape in 0usize..7,
        n in 5usize..250,
        seed in 0u64..1_000_000,
        weight in proptest::sample::select(vec![0.0, 100.0, 5000.0, 50_000.0]),
    ) {
        let domain = Domain::embedded(embedded_names()[shape]).unwrap();
        let sites = random_sites(&domain, n, seed, weight);
        check_stitching_matches_clipping(&domain, &sites);
        let d = RegularTriangulation::new(&sites).unwrap().restricted_to(&domain);
        let (lo, hi) = domain.bbox();
        let scale = (hi.x - lo.x).max(hi.y - lo.y);
        let pow = |s: &WeightedPoint, q: &Point2| (s.x - q.x).powi(2) + (s.y - q.y).powi(2) - s.w;
        for c in d.cells.iter().flatten() {
            let own = &sites[c.site];
            proptest::prop_assert!(c.pieces >= 1 && c.pieces <= c.rings_approx.len());
            for ring in &c.rings_approx {
                proptest::prop_assert!(
                    powerpack::power::ring_in_domain_approx(&domain, ring, 1e-9 * scale),
                    "site {}: a ring leaves the domain: {ring:?}",
                    c.site
                );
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

/// The domain of the pinch tests: a square with a V notch cut down from the top, its tip
/// exactly on the bottom edge y = 0 of the unit cell of [`unit_cell_sites`].
fn notch_to_cell_bottom() -> Domain {
    Domain::new(
        vec![
            p(-1., -1.),
            p(2., -1.),
            p(2., 2.),
            p(0.75, 2.),
            p(0.5, 0.),
            p(0.25, 2.),
            p(-1., 2.),
        ],
        vec![],
    )
    .unwrap()
}

#[test]
fn pieces_meeting_at_a_single_point_are_two_pieces() {
    // The notch's tip touches the bisector y = 0: the cell minus the notch is two pieces
    // meeting only at (0.5, 0). `pieces` counts components of the interior, so two,
    // each with its own counterclockwise ring of area (1 - 1/8) / 2.
    let domain = notch_to_cell_bottom();
    let d = unit_cell_diagram(&domain);
    let c = d.cells[0].as_ref().unwrap();
    assert_eq!(c.pieces, 2, "{:?}", c.rings_approx);
    assert_eq!(c.rings_approx.len(), 2, "{:?}", c.rings_approx);
    for r in &c.rings_approx {
        let a = signed_area(r);
        assert!((a - 0.4375).abs() < 1e-12, "piece area {a}: {r:?}");
        assert!(r.contains(&p(0.5, 0.)), "{r:?}");
    }
    assert!((c.area - 0.875).abs() < 1e-12);
    // The cell below has the tip on its boundary too, but the notch lies outside it.
    let below = d.cells[2].as_ref().unwrap();
    assert_eq!(below.pieces, 1, "{:?}", below.rings_approx);
    check_partition(&domain, &unit_cell_sites());
}

#[test]
fn pieces_meeting_at_a_cell_corner_are_two_pieces() {
    // The notch's tip on the unit cell's corner (0, 0), both its edges inside the
    // corner's wedge: a piece below the notch (area 5/8) and one left of it (1/8).
    let domain = Domain::new(
        vec![
            p(-1., -1.),
            p(2., -1.),
            p(2., 2.),
            p(1.5, 2.),
            p(0., 0.),
            p(0.5, 2.),
            p(-1., 2.),
        ],
        vec![],
    )
    .unwrap();
    let d = unit_cell_diagram(&domain);
    let c = d.cells[0].as_ref().unwrap();
    assert_eq!(c.pieces, 2, "{:?}", c.rings_approx);
    let areas = sorted_ring_areas(c);
    assert_eq!(areas.len(), 2, "{:?}", c.rings_approx);
    assert!((areas[0] - 0.125).abs() < 1e-12 && (areas[1] - 0.625).abs() < 1e-12);
    // The other cells at the corner have it on their boundary, the notch outside them.
    for site in [1, 2, 4] {
        let other = d.cells[site].as_ref().unwrap();
        assert_eq!(other.pieces, 1, "site {site}: {:?}", other.rings_approx);
    }
    check_partition(&domain, &unit_cell_sites());
}

#[test]
fn a_hole_touching_the_cell_boundary_at_a_point_leaves_one_piece() {
    // The same local picture as the notch, but the wedge is a hole inside the cell: the
    // interior stays connected around it.
    let domain = Domain::new(
        vec![p(-1., -1.), p(2., -1.), p(2., 2.), p(-1., 2.)],
        vec![vec![p(0.5, 0.), p(0.4, 0.5), p(0.6, 0.5)]],
    )
    .unwrap();
    let d = unit_cell_diagram(&domain);
    let c = d.cells[0].as_ref().unwrap();
    assert_eq!(c.pieces, 1, "{:?}", c.rings_approx);
    assert_eq!(c.rings_approx.len(), 2, "{:?}", c.rings_approx);
    assert!((c.area - 0.95).abs() < 1e-12);
    check_partition(&domain, &unit_cell_sites());
}

/// Cells stitched from the boundary trace's shares against the same cells clipped ring
/// by ring: same cells, same piece counts, same neighbours, and the same areas, centroids
/// and lengths up to rounding. Returns how many clipped cells were stitched.
fn check_stitching_matches_clipping(domain: &Domain, sites: &[WeightedPoint]) -> usize {
    let t = RegularTriangulation::new(sites).unwrap();
    let (stitched, clipped) = (t.restricted_to(domain), t.restricted_to_by_clipping(domain));
    assert_eq!(stitched.clipped_cells, clipped.clipped_cells);
    assert_eq!(clipped.stitched_cells, 0);
    let scale = domain.area().sqrt();
    for (a, b) in stitched.cells.iter().zip(&clipped.cells) {
        let (a, b) = match (a, b) {
            (None, None) => continue,
            (Some(a), Some(b)) => (a, b),
            _ => panic!("one is empty: {a:?} {b:?}"),
        };
        let what = format!("site {}: {a:?}\nvs {b:?}", a.site);
        assert_eq!(a.pieces, b.pieces, "{what}");
        assert_eq!(a.boundary_edges.len(), b.boundary_edges.len(), "{what}");
        assert!((a.area - b.area).abs() <= 1e-12 * scale * scale, "{what}");
        let moved = (a.centroid_approx.x - b.centroid_approx.x)
            .abs()
            .max((a.centroid_approx.y - b.centroid_approx.y).abs());
        assert!(moved <= 1e-9 * scale, "{what}");
        assert!(
            (a.boundary_length - b.boundary_length).abs() <= 1e-9 * scale,
            "{what}"
        );
        let (na, nb): (Vec<_>, Vec<_>) = (
            a.neighbours.iter().filter(|e| e.1 > 1e-9 * scale).collect(),
            b.neighbours.iter().filter(|e| e.1 > 1e-9 * scale).collect(),
        );
        assert_eq!(na.len(), nb.len(), "{what}");
        for (x, y) in na.iter().zip(&nb) {
            assert!(x.0 == y.0 && (x.1 - y.1).abs() <= 1e-9 * scale, "{what}");
        }
    }
    stitched.stitched_cells
}

#[test]
fn stitched_cells_match_clipped_cells() {
    let mut stitched = 0;
    for (k, name) in embedded_names().iter().enumerate() {
        let domain = Domain::embedded(name).unwrap();
        for (n, w) in [(30, 0.0), (300, 5000.0), (2000, 200.0)] {
            let sites = random_sites(&domain, n, 31 * k as u64 + n as u64, w);
            stitched += check_stitching_matches_clipping(&domain, &sites);
        }
        // Degenerate placements (ties everywhere) take the clipping path where needed.
        let on_vertices: Vec<WeightedPoint> = domain
            .rings()
            .flat_map(|r| r.to_vec())
            .map(|p| WeightedPoint::new(p.x, p.y, 0.0))
            .collect();
        check_stitching_matches_clipping(&domain, &on_vertices);
    }
    // Holes: crossing cells, inside cells, and cells the holes split.
    let square = vec![p(0.0, 0.0), p(10.0, 0.0), p(10.0, 10.0), p(0.0, 10.0)];
    let holes = vec![
        vec![p(1.0, 1.0), p(1.0, 3.5), p(3.3, 3.0), p(3.0, 1.2)],
        vec![
            p(5.0, 5.0),
            p(5.1, 9.0),
            p(9.2, 9.1),
            p(8.7, 5.3),
            p(6.0, 6.0),
        ],
        vec![p(6.0, 1.0), p(6.2, 1.3), p(9.0, 1.2), p(8.5, 0.9)],
    ];
    let domain = Domain::new(square, holes).unwrap();
    for (n, seed) in [(3, 1), (12, 2), (60, 3), (400, 4)] {
        let sites = random_sites(&domain, n, seed, 0.5);
        stitched += check_stitching_matches_clipping(&domain, &sites);
    }
    // A comb whose teeth cross the cells several times.
    let mut comb = vec![p(0.0, 0.0), p(20.0, 0.0)];
    for t in (0..10).rev() {
        let x = 2.0 * t as f64;
        comb.extend([
            p(x + 2.0, 10.0),
            p(x + 1.5, 10.0),
            p(x + 1.0, 1.0),
            p(x + 0.5, 10.0),
        ]);
    }
    comb.push(p(0.0, 10.0));
    let domain = Domain::new(comb, vec![]).unwrap();
    for (n, seed) in [(2, 5), (7, 6), (40, 7)] {
        let sites = random_sites(&domain, n, seed, 1.0);
        stitched += check_stitching_matches_clipping(&domain, &sites);
    }
    // An integer grid: domain vertices on bisectors and edges along them (ties).
    let grid: Vec<WeightedPoint> = (0..21)
        .flat_map(|i| (0..11).map(move |j| WeightedPoint::new(i as f64, j as f64, 0.0)))
        .collect();
    check_stitching_matches_clipping(&domain, &grid);
    let coarse: Vec<WeightedPoint> = (0..6)
        .flat_map(|i| (0..3).map(move |j| WeightedPoint::new(4.0 * i as f64, 5.0 * j as f64, 0.0)))
        .collect();
    check_stitching_matches_clipping(&domain, &coarse);
    assert!(stitched > 1000, "only {stitched} cells stitched");
}

/// Each ring edge a cell lists on the domain boundary lies on the domain edge it names,
/// their lengths make up `boundary_length`, and with the shared lengths they make up the
/// whole perimeter (so no edge is missed).
#[test]
fn boundary_edges_lie_on_the_domain_edges_they_name() {
    let square = vec![p(0.0, 0.0), p(10.0, 0.0), p(10.0, 10.0), p(0.0, 10.0)];
    let hole = vec![p(4.0, 4.0), p(4.2, 6.0), p(6.1, 5.9), p(6.0, 4.1)];
    let holed = Domain::new(square, vec![hole]).unwrap();
    let mut listed = 0;
    for (domain, seed) in [
        (Domain::embedded("dragon").unwrap(), 1),
        (holed.clone(), 2),
        (holed, 3),
    ] {
        let sites = random_sites(&domain, 200, seed, 1.0);
        let d = RegularTriangulation::new(&sites)
            .unwrap()
            .restricted_to(&domain);
        let rings: Vec<&[Point2]> = domain.rings().collect();
        let scale = domain.area().sqrt();
        for c in d.cells.iter().flatten() {
            let len = |a: Point2, b: Point2| (b.x - a.x).hypot(b.y - a.y);
            let mut on_domain = 0.0;
            for b in &c.boundary_edges {
                let ring = &c.rings_approx[b.ring];
                let (x, y) = (ring[b.edge], ring[(b.edge + 1) % ring.len()]);
                let dr = rings[b.domain_ring];
                let (q0, q1) = (dr[b.domain_edge], dr[(b.domain_edge + 1) % dr.len()]);
                for v in [x, y] {
                    // Distance from the domain edge's line, and within its extent.
                    let off =
                        ((q1.x - q0.x) * (v.y - q0.y) - (q1.y - q0.y) * (v.x - q0.x)) / len(q0, q1);
                    let along = len(q0, v) + len(v, q1) - len(q0, q1);
                    assert!(
                        off.abs() <= 1e-9 * scale && along <= 1e-9 * scale,
                        "{b:?} {c:?}"
                    );
                }
                on_domain += len(x, y);
                listed += 1;
            }
            assert!((on_domain - c.boundary_length).abs() <= 1e-9 * scale);
            let perimeter: f64 = c
                .rings_approx
                .iter()
                .map(|r| {
                    (0..r.len())
                        .map(|k| len(r[k], r[(k + 1) % r.len()]))
                        .sum::<f64>()
                })
                .sum();
            let shared: f64 = c.neighbours.iter().map(|e| e.1).sum();
            assert!(
                (perimeter - shared - c.boundary_length).abs() <= 1e-9 * scale,
                "site {}: perimeter {perimeter}, shared {shared}, boundary {}",
                c.site,
                c.boundary_length
            );
        }
    }
    assert!(listed > 100, "{listed}");
}
