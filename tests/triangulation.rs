//! Regular triangulation: degeneracy ladder, duplicates, hidden sites, metamorphic laws,
//! incremental insertion, and the exact self-check on every result.

use powerpack::io::triangulation_text::{canonical_face, TriangulationText};
use powerpack::power::{Location, RegularTriangulation, SiteStatus};
use powerpack::predicates::{Point2, WeightedPoint};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};

fn wp(x: f64, y: f64, w: f64) -> WeightedPoint {
    WeightedPoint::new(x, y, w)
}

fn build(points: &[WeightedPoint]) -> RegularTriangulation {
    let t = RegularTriangulation::new(points).expect("valid input");
    t.validate().expect("valid triangulation");
    t
}

fn sorted_faces(t: &RegularTriangulation) -> Vec<[usize; 3]> {
    TriangulationText::of(t).faces
}

#[test]
fn degeneracy_ladder() {
    let t = build(&[]);
    assert_eq!(t.dimension(), -1);
    let t = build(&[wp(1.0, 2.0, 0.0)]);
    assert_eq!((t.dimension(), t.vertices()), (0, vec![0]));
    let t = build(&[wp(1.0, 2.0, 0.0), wp(3.0, 2.0, 0.0)]);
    assert_eq!((t.dimension(), t.vertices().len()), (1, 2));
    let t = build(&[wp(0.0, 0.0, 0.0), wp(1.0, 0.0, 0.0), wp(0.0, 1.0, 0.0)]);
    assert_eq!((t.dimension(), t.triangles().len()), (2, 1));
    assert_eq!(sorted_faces(&t), vec![[0, 1, 2]]);
    // Clockwise input still gives a counterclockwise face.
    let t = build(&[wp(0.0, 0.0, 0.0), wp(0.0, 1.0, 0.0), wp(1.0, 0.0, 0.0)]);
    assert_eq!(sorted_faces(&t), vec![[0, 2, 1]]);
    // All identical: dimension 0, the first one survives.
    let t = build(&[wp(5.0, 5.0, 1.0); 4]);
    assert_eq!((t.dimension(), t.vertices()), (0, vec![0]));
    assert_eq!(t.hidden(), vec![1, 2, 3]);
}

#[test]
fn collinear_inputs_are_dimension_one_with_hidden_sites() {
    // Equal weights on a line: all vertices.
    let pts: Vec<_> = (0..20)
        .map(|i| wp(i as f64, 2.0 * i as f64 + 1.0, 0.0))
        .collect();
    let t = build(&pts);
    assert_eq!(
        (t.dimension(), t.vertices().len(), t.triangles().len()),
        (1, 20, 0)
    );
    // A light point between two heavy ones is hidden.
    let t = build(&[wp(0.0, 0.0, 4.0), wp(1.0, 0.0, -1.0), wp(2.0, 0.0, 4.0)]);
    assert_eq!(
        (t.dimension(), t.vertices(), t.hidden()),
        (1, vec![0, 2], vec![1])
    );
    // Vertical line.
    let t = build(&[
        wp(3.0, 0.0, 4.0),
        wp(3.0, 1.0, -1.0),
        wp(3.0, 2.0, 4.0),
        wp(3.0, 7.0, 0.0),
    ]);
    assert_eq!((t.dimension(), t.hidden()), (1, vec![1]));
    assert_eq!(t.edges(), vec![(0, 2), (2, 3)]);
}

#[test]
fn collinear_points_on_the_hull_follow_their_weights() {
    // A square whose bottom edge carries a midpoint: equal weights keep it, a light one
    // is hidden (its power cell would be empty), as CGAL does.
    let mut pts = vec![
        wp(0.0, 0.0, 0.0),
        wp(2.0, 0.0, 0.0),
        wp(2.0, 2.0, 0.0),
        wp(0.0, 2.0, 0.0),
    ];
    pts.push(wp(1.0, 0.0, 0.0));
    let t = build(&pts);
    assert_eq!(t.hidden(), Vec::<usize>::new());
    assert_eq!(t.convex_hull(), vec![0, 4, 1, 2, 3]);
    pts[4].w = -2.0;
    let t = build(&pts);
    assert_eq!(t.hidden(), vec![4]);
}

#[test]
fn duplicates_keep_first_or_heaviest() {
    let base = [wp(0.0, 0.0, 0.0), wp(4.0, 0.0, 0.0), wp(0.0, 4.0, 0.0)];
    // Exact duplicate of point 1 at index 3: the first one stays.
    let mut pts = base.to_vec();
    pts.push(base[1]);
    let t = build(&pts);
    assert_eq!((t.vertices(), t.hidden()), (vec![0, 1, 2], vec![3]));
    assert_eq!(t.status(3), SiteStatus::Duplicate);
    // Same position, heavier at index 3: it replaces point 1.
    pts[3].w = 1.0;
    let t = build(&pts);
    assert_eq!((t.vertices(), t.hidden()), (vec![0, 2, 3], vec![1]));
    // The same through incremental insertion.
    let mut t = build(&base);
    t.insert(wp(4.0, 0.0, 1.0)).unwrap();
    t.insert(wp(4.0, 0.0, 1.0)).unwrap();
    t.validate().unwrap();
    assert_eq!((t.vertices(), t.hidden()), (vec![0, 2, 3], vec![1, 4]));
}

#[test]
fn heavy_site_hides_its_neighbours() {
    let mut pts: Vec<_> = (0..10)
        .flat_map(|i| (0..10).map(move |j| wp(i as f64, j as f64, 0.0)))
        .collect();
    pts.push(wp(4.5, 4.5, 9.0));
    let t = build(&pts);
    let hidden = t.hidden();
    assert!(!hidden.is_empty());
    // Brute force on a dense sample: a hidden site never has the smallest power distance,
    // and every site that does is a vertex.
    let power = |p: &WeightedPoint, x: f64, y: f64| (p.x - x).powi(2) + (p.y - y).powi(2) - p.w;
    for a in 0..=180 {
        for b in 0..=180 {
            let (x, y) = (-0.5 + a as f64 * 0.055, -0.5 + b as f64 * 0.055);
            let best = (0..pts.len())
                .min_by(|&i, &j| power(&pts[i], x, y).total_cmp(&power(&pts[j], x, y)))
                .unwrap();
            let margin = (0..pts.len())
                .filter(|&j| j != best)
                .map(|j| power(&pts[j], x, y) - power(&pts[best], x, y))
                .fold(f64::MAX, f64::min);
            if margin > 1e-9 {
                assert_eq!(
                    t.status(best),
                    SiteStatus::Vertex,
                    "site {best} wins at ({x}, {y})"
                );
            }
        }
    }
}

#[test]
fn cocircular_grids_and_extreme_magnitudes() {
    for scale in [1.0, 0.5, 1e-150, 1e149, 3.0e-140, 7.0e140] {
        let pts: Vec<_> = (0..12)
            .flat_map(|i| (0..12).map(move |j| wp(i as f64 * scale, j as f64 * scale, 0.0)))
            .collect();
        let t = build(&pts);
        assert_eq!(t.vertices().len(), 144, "scale {scale}");
        assert_eq!(t.triangles().len(), 2 * 11 * 11, "scale {scale}");
    }
}

#[test]
fn invalid_input_names_the_index() {
    let e =
        RegularTriangulation::new(&[wp(0.0, 0.0, 0.0), wp(1.0, f64::INFINITY, 0.0)]).unwrap_err();
    assert!(e.to_string().contains("point 1"), "{e}");
}

#[test]
fn locate_reports_vertices_edges_and_triangles() {
    let t = build(&[wp(0.0, 0.0, 0.0), wp(2.0, 0.0, 0.0), wp(0.0, 2.0, 0.0)]);
    assert_eq!(t.locate(&Point2::new(0.0, 0.0)), Location::Vertex(0));
    assert!(matches!(
        t.locate(&Point2::new(1.0, 0.0)),
        Location::Edge(_, _)
    ));
    assert_eq!(
        t.locate(&Point2::new(0.5, 0.5)),
        Location::Triangle([0, 1, 2])
    );
    assert_eq!(t.locate(&Point2::new(3.0, 3.0)), Location::Outside);
}

#[test]
fn random_sets_of_many_sizes_validate() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
    for &n in &[5usize, 50, 500, 5000, 30000] {
        for &wscale in &[0.0, 1e-4, 1e-2] {
            let pts: Vec<_> = (0..n)
                .map(|_| wp(rng.gen(), rng.gen(), wscale * rng.gen::<f64>()))
                .collect();
            let t = build(&pts);
            let v = t.vertices().len();
            let h = t.convex_hull().len();
            // Euler for a triangulated convex polygon.
            assert_eq!(t.triangles().len(), 2 * v - h - 2, "n {n} w {wscale}");
        }
    }
}

fn general_position_points() -> impl Strategy<Value = Vec<WeightedPoint>> {
    proptest::collection::vec((-1.0f64..1.0, -1.0f64..1.0, 0.0f64..0.05), 3..60)
        .prop_map(|v| v.into_iter().map(|(x, y, w)| wp(x, y, w)).collect())
}

fn grid_points() -> impl Strategy<Value = Vec<WeightedPoint>> {
    proptest::collection::vec((-5i32..5, -5i32..5, 0i32..3), 0..80).prop_map(|v| {
        v.into_iter()
            .map(|(x, y, w)| wp(x as f64, y as f64, w as f64 * 0.5))
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(300)
    ))]

    /// Degenerate integer inputs (grids, duplicates, collinear, equal weights) always give
    /// a valid triangulation, built at once or point by point.
    #[test]
    fn grids_always_validate(pts in grid_points()) {
        let t = RegularTriangulation::new(&pts).unwrap();
        prop_assert!(t.validate().is_ok(), "{:?}", t.validate());
        let mut inc = RegularTriangulation::new(&[]).unwrap();
        for p in &pts {
            inc.insert(*p).unwrap();
        }
        prop_assert!(inc.validate().is_ok(), "{:?}", inc.validate());
        prop_assert_eq!(inc.vertices(), t.vertices());
    }

    /// Permuting the input permutes the output (general position: no ties to break).
    #[test]
    fn permutation_invariance(pts in general_position_points(), seed in 0u64..1000) {
        let t = build(&pts);
        let mut perm: Vec<usize> = (0..pts.len()).collect();
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        use rand::seq::SliceRandom;
        perm.shuffle(&mut rng);
        let shuffled: Vec<_> = perm.iter().map(|&i| pts[i]).collect();
        let s = build(&shuffled);
        let mut faces: Vec<[usize; 3]> = s.triangles().into_iter()
            .map(|f| canonical_face(f.map(|k| perm[k]))).collect();
        faces.sort_unstable();
        prop_assert_eq!(faces, sorted_faces(&t));
        let mut hidden: Vec<usize> = s.hidden().into_iter().map(|k| perm[k]).collect();
        hidden.sort_unstable();
        prop_assert_eq!(hidden, t.hidden());
    }

    /// Integer translations and mirroring of dyadic grids keep the combinatorics.
    #[test]
    fn translation_and_mirror(pts in grid_points(), tx in -100i32..100, ty in -100i32..100) {
        let t = build(&pts);
        let moved: Vec<_> = pts.iter().map(|p| wp(p.x + tx as f64, p.y + ty as f64, p.w)).collect();
        let m = build(&moved);
        prop_assert_eq!(sorted_faces(&m), sorted_faces(&t));
        prop_assert_eq!(m.hidden(), t.hidden());
        let mirrored: Vec<_> = pts.iter().map(|p| wp(-p.x, p.y, p.w)).collect();
        let r = build(&mirrored);
        prop_assert_eq!(r.hidden(), t.hidden());
        prop_assert_eq!(r.triangles().len(), t.triangles().len());
    }

    /// Incremental insertion equals the batch build in general position.
    #[test]
    fn incremental_equals_batch(pts in general_position_points()) {
        let t = build(&pts);
        let mut inc = RegularTriangulation::new(&[]).unwrap();
        for p in &pts {
            inc.insert(*p).unwrap();
        }
        inc.validate().unwrap();
        prop_assert_eq!(sorted_faces(&inc), sorted_faces(&t));
        prop_assert_eq!(inc.hidden(), t.hidden());
    }
}

/// Integer grids take the plain-float path (exact there); halving every coordinate and
/// quartering every weight (exact) leaves the grid and must give the same triangulation.
#[test]
fn exact_float_grid_path_matches_the_filtered_path() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(21);
    let pts: Vec<_> = (0..2000)
        .map(|_| {
            wp(
                rng.gen_range(-40..40) as f64,
                rng.gen_range(-40..40) as f64,
                rng.gen_range(0..3) as f64,
            )
        })
        .collect();
    let half: Vec<_> = pts
        .iter()
        .map(|p| wp(p.x * 0.5, p.y * 0.5, p.w * 0.25))
        .collect();
    let (a, b) = (build(&pts), build(&half));
    assert_eq!(TriangulationText::of(&a), TriangulationText::of(&b));
}
