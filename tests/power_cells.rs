//! Power cells against brute force: every sample point belongs to the cell of its
//! nearest site in power distance; cell vertices satisfy every half-plane; neighbours are
//! symmetric; bounded cells are counterclockwise.

use powerpack::power::{PowerCell, RegularTriangulation};
use powerpack::predicates::{Point2, WeightedPoint};
use rand::{Rng, SeedableRng};

fn power(p: &WeightedPoint, x: &Point2) -> f64 {
    (p.x - x.x).powi(2) + (p.y - x.y).powi(2) - p.w
}

fn check(pts: &[WeightedPoint], seed: u64) {
    let t = RegularTriangulation::new(pts).unwrap();
    t.validate().unwrap();
    let cells = t.power_cells();
    let scale = 1e-9;
    for (i, c) in cells.iter().enumerate() {
        let Some(c) = c else { continue };
        assert_eq!(c.site, i);
        assert_eq!(c.neighbours.len(), c.halfplanes.len());
        for &j in &c.neighbours {
            let back = cells[j].as_ref().expect("neighbour is a vertex");
            assert!(
                back.neighbours.contains(&i),
                "neighbours {i} and {j} not symmetric"
            );
        }
        for v in &c.vertices_approx {
            for h in &c.halfplanes {
                assert!(
                    h.excess_approx(v) <= scale * (1.0 + h.offset.abs()),
                    "cell {i}"
                );
            }
        }
        if c.is_bounded() {
            assert!(area(c) > 0.0, "cell {i} is not counterclockwise");
        }
    }
    // Brute force on samples: the nearest site's cell contains the sample.
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    for _ in 0..2000 {
        let x = Point2::new(rng.gen_range(-0.5..1.5), rng.gen_range(-0.5..1.5));
        let (best, _) = pts
            .iter()
            .enumerate()
            .map(|(k, p)| (k, power(p, &x)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        let cell = cells[best]
            .as_ref()
            .expect("the nearest site is a vertex (or a duplicate)");
        for h in &cell.halfplanes {
            assert!(h.excess_approx(&x) <= scale * (1.0 + h.offset.abs()));
        }
    }
}

fn area(c: &PowerCell) -> f64 {
    let v = &c.vertices_approx;
    (0..v.len())
        .map(|k| {
            let (a, b) = (v[k], v[(k + 1) % v.len()]);
            a.x * b.y - a.y * b.x
        })
        .sum::<f64>()
        / 2.0
}

#[test]
fn cells_of_random_weighted_points() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
    for (n, w) in [(10, 0.0), (200, 0.001), (1000, 0.0005), (300, 0.02)] {
        let pts: Vec<_> = (0..n)
            .map(|_| WeightedPoint::new(rng.gen(), rng.gen(), w * rng.gen::<f64>()))
            .collect();
        check(&pts, n as u64);
    }
}

#[test]
fn cells_of_a_grid_and_a_line() {
    let grid: Vec<_> = (0..8)
        .flat_map(|i| (0..8).map(move |j| WeightedPoint::new(i as f64 / 7.0, j as f64 / 7.0, 0.0)))
        .collect();
    check(&grid, 1);
    let t = RegularTriangulation::new(&grid).unwrap();
    let bounded = t
        .power_cells()
        .iter()
        .flatten()
        .filter(|c| c.is_bounded())
        .count();
    assert_eq!(bounded, 36, "interior cells of an 8x8 grid");
    // Collinear sites: strips with one or two neighbours.
    let line: Vec<_> = (0..5)
        .map(|i| WeightedPoint::new(i as f64 * 0.25, 0.5, 0.0))
        .collect();
    let t = RegularTriangulation::new(&line).unwrap();
    let cells = t.power_cells();
    assert_eq!(cells[0].as_ref().unwrap().neighbours, vec![1]);
    assert_eq!(cells[2].as_ref().unwrap().neighbours.len(), 2);
    check(&line, 2);
}

#[test]
fn hidden_sites_have_no_cell() {
    let pts = [
        WeightedPoint::new(0.0, 0.0, 0.0),
        WeightedPoint::new(1.0, 0.0, 0.0),
        WeightedPoint::new(0.0, 1.0, 0.0),
        WeightedPoint::new(0.3, 0.3, -1.0),
    ];
    let t = RegularTriangulation::new(&pts).unwrap();
    assert!(t.power_cell(3).is_none());
    let c = t.power_cell(0).unwrap();
    assert_eq!((c.neighbours.len(), c.vertices_approx.len()), (2, 1));
    assert!(!c.is_bounded());
}
