//! The 3D convex hull of points (the generic hull with the SoS `orient3d` oracle):
//! random, spherical and degenerate inputs, all checked by the exact `validate()`.

use powerpack::hull3d::points3::{ConvexHull3, Hull3Error};
use powerpack::predicates::Point3;
use rand::{Rng, SeedableRng};

fn build(points: &[Point3]) -> ConvexHull3 {
    let h = ConvexHull3::new(points).unwrap();
    h.validate().unwrap();
    h
}

#[test]
fn random_points_in_a_cube_keep_the_corners() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(9);
    let mut pts: Vec<Point3> = (0..2000)
        .map(|_| Point3::new(rng.gen(), rng.gen(), rng.gen()))
        .collect();
    let corners: Vec<Point3> = (0..8)
        .map(|k| {
            Point3::new(
                (k & 1) as f64 * 2.0 - 0.5,
                ((k >> 1) & 1) as f64 * 2.0 - 0.5,
                (k >> 2) as f64 * 2.0 - 0.5,
            )
        })
        .collect();
    pts.extend(corners);
    let h = build(&pts);
    // Only the corners are extreme; the cube's six square faces are split in two.
    assert_eq!(h.vertices(), (2000..2008).collect::<Vec<_>>());
    assert_eq!(h.faces().len(), 12);
}

#[test]
fn points_on_a_sphere_are_all_vertices() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(2);
    let pts: Vec<Point3> = (0..500)
        .map(|_| {
            let (u, v): (f64, f64) = (
                rng.gen_range(-1.0..1.0),
                rng.gen_range(0.0..std::f64::consts::TAU),
            );
            let r = (1.0 - u * u).sqrt();
            Point3::new(r * v.cos(), r * v.sin(), u)
        })
        .collect();
    let h = build(&pts);
    assert_eq!(h.vertices().len(), 500);
    assert_eq!(h.faces().len(), 2 * 500 - 4);
}

#[test]
fn degenerate_grids_duplicates_and_flat_sets_validate() {
    // A 5x5x5 integer grid: coplanar faces and collinear edges everywhere.
    let grid: Vec<Point3> = (0..125)
        .map(|i| Point3::new((i % 5) as f64, ((i / 5) % 5) as f64, (i / 25) as f64))
        .collect();
    build(&grid);
    // Every point twice.
    let mut twice = grid.clone();
    twice.extend(grid.iter().copied());
    build(&twice);
    // All points in one plane: a flat hull of the perturbed points.
    let flat: Vec<Point3> = (0..40)
        .map(|i| Point3::new((i % 7) as f64, (i / 7) as f64, 3.0))
        .collect();
    build(&flat);
    assert!(matches!(
        ConvexHull3::new(&grid[..3]),
        Err(Hull3Error::TooFewPoints(3))
    ));
}
