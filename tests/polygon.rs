//! Polygon domains: embedded shapes, orientation normalisation, every error variant,
//! exact containment, the four readers agreeing, SVG curve flattening, metamorphic
//! properties, and speed on 100k-edge polygons.

use powerpack::polygon::{
    embedded_names, embedded_summary, Containment, Domain, DomainError, ShapeFormat,
};
use powerpack::predicates::{InputError, Point2};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};

fn p(x: f64, y: f64) -> Point2 {
    Point2::new(x, y)
}

fn pts(coords: &[(f64, f64)]) -> Vec<Point2> {
    coords.iter().map(|&(x, y)| p(x, y)).collect()
}

/// Signed shoelace area, written independently of the crate.
fn shoelace(ring: &[Point2]) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum::<f64>()
        / 2.0
}

/// Float crossing test (pnpoly), independent of the exact one.
fn float_inside(rings: &[Vec<Point2>], q: &Point2) -> bool {
    let mut inside = false;
    for ring in rings {
        let n = ring.len();
        for i in 0..n {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            if (a.y > q.y) != (b.y > q.y) && q.x < (b.x - a.x) * (q.y - a.y) / (b.y - a.y) + a.x {
                inside = !inside;
            }
        }
    }
    inside
}

fn all_rings(d: &Domain) -> Vec<Vec<Point2>> {
    std::iter::once(d.outer().to_vec())
        .chain(d.holes().iter().cloned())
        .collect()
}

fn square(x0: f64, y0: f64, side: f64) -> Vec<Point2> {
    pts(&[
        (x0, y0),
        (x0 + side, y0),
        (x0 + side, y0 + side),
        (x0, y0 + side),
    ])
}

fn err(outer: Vec<Point2>, holes: Vec<Vec<Point2>>) -> DomainError {
    Domain::new(outer, holes).expect_err("invalid input")
}

// ---------------------------------------------------------------- embedded shapes

#[test]
fn all_embedded_shapes_load_validate_and_match_a_hand_shoelace() {
    assert_eq!(
        embedded_names(),
        ["bunny", "dragon", "horse", "woody", "teapot", "spot", "cow"]
    );
    let summary = embedded_summary();
    assert_eq!(summary.len(), 7);
    for (i, name) in embedded_names().iter().enumerate() {
        let d = Domain::embedded(name).unwrap();
        d.validate().unwrap();
        assert_eq!(d.name(), Some(*name));
        // The raw file, read without the crate's reader.
        let path = format!("{}/assets/shapes/{name}.json", env!("CARGO_MANIFEST_DIR"));
        let raw: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        let ring = |v: &serde_json::Value| -> Vec<Point2> {
            v.as_array()
                .unwrap()
                .iter()
                .map(|q| p(q[0].as_f64().unwrap(), q[1].as_f64().unwrap()))
                .collect()
        };
        let outer = ring(&raw["outer"]);
        let holes: Vec<Vec<Point2>> = raw["holes"].as_array().unwrap().iter().map(ring).collect();
        let hand = shoelace(&outer).abs() - holes.iter().map(|h| shoelace(h).abs()).sum::<f64>();
        assert!(d.area() > 0.0);
        assert!(
            (d.area() - hand).abs() <= 1e-9 * hand,
            "{name}: {} vs {hand}",
            d.area()
        );
        assert_eq!(d.holes().len(), usize::from(*name == "teapot"), "{name}");
        assert_eq!(
            d.vertex_count(),
            outer.len() + holes.iter().map(Vec::len).sum::<usize>()
        );
        assert!(shoelace(d.outer()) > 0.0);
        assert!(d.holes().iter().all(|h| shoelace(h) < 0.0));
        // The longest side is 3000.
        let (lo, hi) = d.bbox();
        assert!(
            ((hi.x - lo.x).max(hi.y - lo.y) - 3000.0).abs() < 1e-6,
            "{name}"
        );
        assert_eq!(summary[i].0, *name);
        assert_eq!(
            (summary[i].1, summary[i].2, summary[i].3),
            (d.vertex_count(), d.holes().len(), d.area())
        );
        // Shape JSON round trip.
        assert_eq!(Domain::from_shape_json(&d.to_shape_json()).unwrap(), d);
    }
}

#[test]
fn unknown_embedded_name_lists_the_known_ones() {
    let e = Domain::embedded("armadillo").unwrap_err();
    assert!(matches!(e, DomainError::UnknownShape { .. }));
    let msg = e.to_string();
    for name in embedded_names() {
        assert!(msg.contains(name), "{msg}");
    }
}

// ---------------------------------------------------------------- normalisation

#[test]
fn orientation_is_normalised_and_closing_vertex_dropped() {
    // Clockwise outer ring, counterclockwise hole, both closed explicitly.
    let outer = pts(&[(0., 0.), (0., 10.), (10., 10.), (10., 0.), (0., 0.)]);
    let hole = pts(&[(2., 2.), (4., 2.), (4., 4.), (2., 4.), (2., 2.)]);
    let d = Domain::new(outer, vec![hole]).unwrap();
    assert_eq!(
        d.outer(),
        &pts(&[(0., 0.), (10., 0.), (10., 10.), (0., 10.)])[..]
    );
    assert_eq!(d.holes()[0], pts(&[(2., 2.), (2., 4.), (4., 4.), (4., 2.)]));
    assert!(shoelace(d.outer()) > 0.0 && shoelace(&d.holes()[0]) < 0.0);
    assert_eq!(d.area(), 96.0);
    assert_eq!(d.vertex_count(), 8);
    assert_eq!(d.bbox(), (p(0., 0.), p(10., 10.)));
    d.validate().unwrap();
    // Already normalised input is kept as is.
    let again = Domain::new(d.outer().to_vec(), d.holes().to_vec()).unwrap();
    assert_eq!(again, d);
    // Edges: ring, index, and the interior on the left.
    let edges: Vec<_> = d.edges().collect();
    assert_eq!(edges.len(), 8);
    assert_eq!(edges[3], (0, 3, p(0., 10.), p(0., 0.)));
    assert_eq!(edges[4], (1, 0, p(2., 2.), p(2., 4.)));
    assert_eq!(d.rings().count(), 2);
}

// ---------------------------------------------------------------- errors

#[test]
fn invalid_coordinates_name_ring_and_vertex() {
    let e = err(
        square(0., 0., 10.),
        vec![pts(&[(1., 1.), (2., 1.), (f64::NAN, 2.)])],
    );
    assert!(
        matches!(
            e,
            DomainError::InvalidPoint {
                ring: 1,
                source: InputError::NotFinite { index: 2, .. }
            }
        ),
        "{e:?}"
    );
    assert!(
        e.to_string().starts_with("hole 0: point 2: x is NaN"),
        "{e}"
    );
    let e = err(pts(&[(0., 0.), (1e200, 0.), (0., 1.)]), vec![]);
    assert!(matches!(
        e,
        DomainError::InvalidPoint {
            ring: 0,
            source: InputError::OutOfRange { index: 1, .. }
        }
    ));
    let e = err(pts(&[(0., 0.), (f64::INFINITY, 0.), (0., 1.)]), vec![]);
    assert!(e.to_string().starts_with("outer ring: point 1"), "{e}");
}

#[test]
fn too_few_vertices() {
    let e = err(pts(&[(0., 0.), (1., 0.), (0., 0.)]), vec![]);
    assert!(
        matches!(e, DomainError::TooFewVertices { ring: 0, found: 2 }),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "outer ring: 2 vertices, but a ring needs at least 3"
    );
    let e = err(vec![], vec![]);
    assert!(matches!(
        e,
        DomainError::TooFewVertices { ring: 0, found: 0 }
    ));
    let e = err(
        square(0., 0., 9.),
        vec![square(1., 1., 1.), pts(&[(5., 5.)])],
    );
    assert!(matches!(
        e,
        DomainError::TooFewVertices { ring: 2, found: 1 }
    ));
    assert!(e.to_string().starts_with("hole 1:"), "{e}");
}

#[test]
fn repeated_vertices() {
    // Consecutive.
    let e = err(pts(&[(0., 0.), (4., 0.), (4., 0.), (4., 4.)]), vec![]);
    assert!(
        matches!(
            e,
            DomainError::RepeatedVertex {
                ring: 0,
                first: 1,
                second: 2,
                ..
            }
        ),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "outer ring: vertices 1 and 2 are the same point (4, 0)"
    );
    // Not consecutive: a figure eight pinched at one vertex.
    let e = err(
        pts(&[(0., 0.), (2., 1.), (4., 0.), (4., 2.), (2., 1.), (0., 2.)]),
        vec![],
    );
    assert!(matches!(
        e,
        DomainError::RepeatedVertex {
            ring: 0,
            first: 1,
            second: 4,
            ..
        }
    ));
    // -0.0 and 0.0 are the same point (and a closing vertex is dropped, not repeated).
    let e = err(
        pts(&[(0., 0.), (1., 0.), (1., 1.), (-0.0, 0.), (0., 2.)]),
        vec![],
    );
    assert!(matches!(
        e,
        DomainError::RepeatedVertex {
            first: 0,
            second: 3,
            ..
        }
    ));
    // Shared between rings.
    let e = err(
        square(0., 0., 10.),
        vec![pts(&[(10., 10.), (5., 6.), (6., 5.)])],
    );
    assert!(
        matches!(
            e,
            DomainError::SharedVertex {
                ring_a: 0,
                vertex_a: 2,
                ring_b: 1,
                vertex_b: 0,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        e.to_string()
            .contains("outer ring vertex 2 and hole 0 vertex 0"),
        "{e}"
    );
}

#[test]
fn zero_area() {
    let e = err(pts(&[(0., 0.), (1., 1.), (3., 3.), (2., 2.)]), vec![]);
    assert!(matches!(e, DomainError::ZeroArea { ring: 0 }), "{e:?}");
    assert!(e.to_string().contains("zero area"), "{e}");
    let e = err(
        square(0., 0., 10.),
        vec![pts(&[(1., 1.), (2., 1.), (3., 1.)])],
    );
    assert!(matches!(e, DomainError::ZeroArea { ring: 1 }));
    // Collinear in floats only approximately: exact arithmetic says not collinear.
    let d = Domain::new(pts(&[(0., 0.), (0.1, 0.1), (0.3, 0.3 + 1e-16)]), vec![]);
    assert!(d.is_ok(), "{d:?}");
}

#[test]
fn bow_tie_is_a_self_intersection() {
    let e = err(pts(&[(0., 0.), (2., 2.), (2., 0.), (0., 2.)]), vec![]);
    assert!(
        matches!(
            e,
            DomainError::SelfIntersection {
                ring: 0,
                edge_a: 0,
                edge_b: 2
            }
        ),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "outer ring is not simple: edges 0 and 2 cross or touch (edge i starts at vertex i)"
    );
}

#[test]
fn touching_and_overlapping_edges_are_self_intersections() {
    // A vertex on another edge (T-junction): edge 3 ends on edge 0's interior.
    let e = err(
        pts(&[(0., 0.), (4., 0.), (4., 3.), (2., 0.), (0., 3.)]),
        vec![],
    );
    assert!(
        matches!(
            e,
            DomainError::SelfIntersection {
                ring: 0,
                edge_a: 0,
                ..
            }
        ),
        "{e:?}"
    );
    // A spike: consecutive edges 0 and 1 fold back onto each other.
    let e = err(pts(&[(0., 0.), (4., 0.), (2., 0.), (2., 3.)]), vec![]);
    assert!(
        matches!(
            e,
            DomainError::SelfIntersection {
                ring: 0,
                edge_a: 0,
                edge_b: 1
            }
        ),
        "{e:?}"
    );
    // Collinear overlap of non-consecutive edges: 0 = (0,0)-(3,0) and 4 = (6,0)-(2,0).
    let e = err(
        pts(&[
            (0., 0.),
            (3., 0.),
            (3., -2.),
            (6., -2.),
            (6., 0.),
            (2., 0.),
            (2., 3.),
            (0., 3.),
        ]),
        vec![],
    );
    assert!(
        matches!(e, DomainError::SelfIntersection { ring: 0, .. }),
        "{e:?}"
    );
    // Collinear overlap with a hole's edge lying on the outer boundary.
    let e = err(
        square(0., 0., 4.),
        vec![pts(&[(1., 0.), (3., 0.), (2., 1.)])],
    );
    assert!(
        matches!(
            e,
            DomainError::RingsIntersect {
                ring_a: 0,
                edge_a: 0,
                ring_b: 1,
                ..
            }
        ),
        "{e:?}"
    );
    // Self-intersection inside a hole.
    let e = err(
        square(0., 0., 10.),
        vec![pts(&[(1., 1.), (3., 3.), (3., 1.), (1., 3.)])],
    );
    assert!(
        matches!(
            e,
            DomainError::SelfIntersection {
                ring: 1,
                edge_a: 0,
                edge_b: 2
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().starts_with("hole 0 is not simple"), "{e}");
}

#[test]
fn holes_crossing_outside_or_nested() {
    // Crossing the outer ring: hole edge 0 crosses outer edge 1.
    let e = err(
        square(0., 0., 4.),
        vec![pts(&[(3., 1.), (5., 2.), (3., 3.)])],
    );
    assert!(
        matches!(
            e,
            DomainError::RingsIntersect {
                ring_a: 0,
                edge_a: 1,
                ring_b: 1,
                edge_b: 0
            }
        ),
        "{e:?}"
    );
    assert!(
        e.to_string()
            .starts_with("outer ring edge 1 and hole 0 edge 0 cross or touch"),
        "{e}"
    );
    // Two holes crossing each other.
    let e = err(
        square(0., 0., 10.),
        vec![square(1., 1., 3.), square(2., 2., 3.)],
    );
    assert!(
        matches!(
            e,
            DomainError::RingsIntersect {
                ring_a: 1,
                ring_b: 2,
                ..
            }
        ),
        "{e:?}"
    );
    // Outside.
    let e = err(
        square(0., 0., 4.),
        vec![square(1., 1., 1.), square(6., 6., 1.)],
    );
    assert!(matches!(e, DomainError::HoleOutside { hole: 1 }), "{e:?}");
    assert_eq!(e.to_string(), "hole 1 lies outside the outer ring");
    // The outer ring inside a "hole": still outside.
    let e = err(square(1., 1., 1.), vec![square(0., 0., 4.)]);
    assert!(matches!(e, DomainError::HoleOutside { hole: 0 }), "{e:?}");
    // Nested.
    let e = err(
        square(0., 0., 10.),
        vec![square(1., 1., 8.), square(3., 3., 2.)],
    );
    assert!(
        matches!(
            e,
            DomainError::HoleInsideHole {
                hole: 1,
                container: 0
            }
        ),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "hole 1 lies inside hole 0; holes must not be nested"
    );
    // Touching the outer ring at one point in an edge's interior.
    let e = err(
        square(0., 0., 4.),
        vec![pts(&[(2., 0.), (3., 1.), (1., 1.)])],
    );
    assert!(matches!(e, DomainError::RingsIntersect { .. }), "{e:?}");
}

// ---------------------------------------------------------------- queries

#[test]
fn vertices_and_edge_midpoints_are_on_the_boundary() {
    let mut domains = vec![Domain::new(
        square(0., 0., 10.),
        vec![pts(&[(2., 2.), (6., 3.), (2., 8.)])],
    )
    .unwrap()];
    // Embedded shapes on an integer grid (milli-units): midpoints are exact floats.
    for name in embedded_names() {
        let d = Domain::embedded(name).unwrap();
        let grid = |r: &[Point2]| -> Vec<Point2> {
            r.iter()
                .map(|q| p((q.x * 1000.0).round(), (q.y * 1000.0).round()))
                .collect()
        };
        let holes = d.holes().iter().map(|h| grid(h)).collect();
        domains.push(Domain::new(grid(d.outer()), holes).unwrap());
    }
    for d in &domains {
        for (_, _, a, b) in d.edges() {
            assert_eq!(d.contains(&a), Containment::OnBoundary);
            let mid = p((a.x + b.x) / 2.0, (a.y + b.y) / 2.0);
            assert_eq!(d.contains(&mid), Containment::OnBoundary, "{a:?} {b:?}");
        }
    }
    let d = &domains[0];
    assert_eq!(d.contains(&p(1., 1.)), Containment::Inside);
    assert_eq!(d.contains(&p(3., 4.)), Containment::Outside); // in the hole
    assert_eq!(d.contains(&p(11., 5.)), Containment::Outside);
    assert_eq!(d.contains(&p(-1., 2.)), Containment::Outside); // ray through a hole vertex
    assert_eq!(d.contains(&p(1., 2.)), Containment::Inside);
    assert_eq!(d.distance_to_boundary_approx(&p(1., 5.)), 1.0);
    assert_eq!(d.distance_to_boundary_approx(&p(13., 14.)), 5.0);
}

#[test]
fn containment_of_extreme_queries() {
    let d = Domain::new(square(0., 0., 10.), vec![]).unwrap();
    let tiny = f64::from_bits(1); // the smallest subnormal
    assert_eq!(d.contains(&p(f64::NAN, 1.)), Containment::Outside);
    assert_eq!(d.contains(&p(1., f64::INFINITY)), Containment::Outside);
    assert_eq!(d.contains(&p(1e300, 1.)), Containment::Outside);
    assert_eq!(d.contains(&p(tiny, 1.)), Containment::Inside);
    assert_eq!(d.contains(&p(-tiny, 1.)), Containment::Outside);
    assert_eq!(d.contains(&p(-0.0, 1.)), Containment::OnBoundary);
    // Just off a slanted edge, closer than any float construction could tell.
    let t = Domain::new(pts(&[(0., 0.), (3., 1.), (0., 1.)]), vec![]).unwrap();
    let on = p(1.5, 0.5);
    assert_eq!(t.contains(&on), Containment::OnBoundary);
    let above = p(1.5, f64::from_bits(0.5f64.to_bits() + 1));
    let below = p(1.5, f64::from_bits(0.5f64.to_bits() - 1));
    assert_eq!(t.contains(&above), Containment::Inside);
    assert_eq!(t.contains(&below), Containment::Outside);
}

#[test]
fn random_points_agree_with_a_float_crossing_test_away_from_the_boundary() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
    for name in embedded_names() {
        let d = Domain::embedded(name).unwrap();
        let rings = all_rings(&d);
        let (lo, hi) = d.bbox();
        let (mut inside, mut outside) = (0, 0);
        for _ in 0..3000 {
            let q = p(
                rng.gen_range(lo.x - 100.0..hi.x + 100.0),
                rng.gen_range(lo.y - 100.0..hi.y + 100.0),
            );
            if d.distance_to_boundary_approx(&q) < 1e-6 {
                continue;
            }
            let exact = d.contains(&q);
            assert_ne!(exact, Containment::OnBoundary);
            assert_eq!(
                exact == Containment::Inside,
                float_inside(&rings, &q),
                "{name} {q:?}"
            );
            if exact == Containment::Inside {
                inside += 1;
            } else {
                outside += 1;
            }
        }
        assert!(inside > 300 && outside > 300, "{name}: {inside} {outside}");
    }
}

// ---------------------------------------------------------------- readers

#[test]
fn every_format_reads_the_same_square() {
    let json = r#"{"outer": [[0,0],[10,0],[10,10],[0,10]], "holes": [[[2,2],[2,4],[4,4],[4,2]]]}"#;
    let wkt = "POLYGON ((0 0, 10 0, 10 10, 0 10, 0 0), (2 2, 2 4, 4 4, 4 2, 2 2))";
    let geojson = r#"{"type": "Polygon", "coordinates":
        [[[0,0],[10,0],[10,10],[0,10],[0,0]], [[2,2],[2,4],[4,4],[4,2],[2,2]]]}"#;
    // SVG y points down: the file holds (x, -y).
    let svg_polygon = r#"<svg><polygon points="0,0 10,0 10,-10 0,-10"/></svg>"#;
    let svg_path = r#"<?xml version="1.0"?>
        <!-- a comment with <path d="M 9 9"/> inside -->
        <svg xmlns="http://www.w3.org/2000/svg" viewBox="0 -10 10 10">
          <g><path fill="gray" d="M0 0 H10 V-10 H0 Z m2 -2 v-2 h2 v2 z"/></g>
        </svg>"#;
    let reference = Domain::from_shape_json(json).unwrap();
    assert_eq!(Domain::from_wkt(wkt).unwrap(), reference);
    assert_eq!(Domain::from_geojson(geojson).unwrap(), reference);
    assert_eq!(Domain::from_svg(svg_path).unwrap(), reference);
    let outer_only = Domain::new(reference.outer().to_vec(), vec![]).unwrap();
    assert_eq!(Domain::from_svg(svg_polygon).unwrap(), outer_only);
    for text in [json, wkt, geojson, svg_path] {
        assert_eq!(Domain::parse(text).unwrap(), reference);
    }
    // No negative zeros from the y flip.
    let d = Domain::from_svg(svg_polygon).unwrap();
    assert!(d
        .outer()
        .iter()
        .all(|q| q.y != 0.0 || q.y.is_sign_positive()));
}

#[test]
fn from_file_uses_extension_then_content() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("sq.json", r#"{"outer": [[0,0],[1,0],[1,1],[0,1]]}"#),
        (
            "sq.geojson",
            r#"{"type": "Polygon", "coordinates": [[[0,0],[1,0],[1,1],[0,1]]]}"#,
        ),
        ("sq.wkt", "POLYGON ((0 0, 1 0, 1 1, 0 1))"),
        (
            "sq.svg",
            r#"<svg><path d="M0 0 L1 0 L1 -1 L0 -1 Z"/></svg>"#,
        ),
        (
            "geo.json",
            r#"{"type": "Polygon", "coordinates": [[[0,0],[1,0],[1,1],[0,1]]]}"#,
        ),
        ("noext", "POLYGON ((0 0, 1 0, 1 1, 0 1))"),
        (
            "odd.txt",
            "<svg><polygon points='0 0 1 0 1 -1 0 -1'/></svg>",
        ),
    ];
    for (file, text) in cases {
        let path = dir.path().join(file);
        std::fs::write(&path, text).unwrap();
        let d = Domain::from_file(&path).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(d.area(), 1.0, "{file}");
        assert_eq!(d.name(), path.file_stem().unwrap().to_str());
    }
    let named = dir.path().join("x.json");
    std::fs::write(&named, r#"{"name": "plate", "outer": [[0,0],[1,0],[1,1]]}"#).unwrap();
    assert_eq!(Domain::from_file(&named).unwrap().name(), Some("plate"));
    let bad = dir.path().join("data.bin");
    std::fs::write(&bad, "12 34").unwrap();
    let e = Domain::from_file(&bad).unwrap_err();
    assert!(matches!(e, DomainError::UnknownFormat { .. }), "{e:?}");
    assert!(e.to_string().contains("data.bin"), "{e}");
    let e = Domain::from_file(dir.path().join("missing.wkt")).unwrap_err();
    assert!(matches!(e, DomainError::Io { .. }), "{e:?}");
    assert!(e.to_string().starts_with("cannot read"), "{e}");
    assert_eq!(
        ShapeFormat::sniff("POLYGON ((0 0, 1 0, 1 1))"),
        Some(ShapeFormat::Wkt)
    );
}

#[test]
fn parse_errors_name_format_and_position() {
    let e = Domain::from_wkt("POLYGON ((0 0, 1 0, 1 1)").unwrap_err();
    assert!(e.to_string().starts_with("WKT, line 1, column 25"), "{e}");
    let e = Domain::from_svg("<svg>\n  <path d=\"M 0 0 L 1 0 X 1 1\"/>\n</svg>").unwrap_err();
    assert!(
        e.to_string()
            .starts_with("SVG, line 2, column 24: <path> attribute `d`"),
        "{e}"
    );
    let e = Domain::from_svg("<svg><rect/></svg>").unwrap_err();
    assert!(e.to_string().contains("no closed shape"), "{e}");
    let e = Domain::from_svg("<svg><polygon points='0 0 1 0 1'/></svg>").unwrap_err();
    assert!(e.to_string().contains("x, y pairs"), "{e}");
    let e = Domain::from_svg("<svg><path d='L 0 0 1 0 1 1'/></svg>").unwrap_err();
    assert!(e.to_string().contains("must start with M"), "{e}");
    let e = Domain::from_geojson(r#"{"type": "MultiPolygon", "coordinates": []}"#).unwrap_err();
    assert!(e.to_string().contains("expected a Polygon"), "{e}");
    let e = Domain::from_shape_json(r#"{"outer": [[0, 0], [1, 0], [1]]}"#).unwrap_err();
    assert!(matches!(
        e,
        DomainError::Parse {
            format: ShapeFormat::ShapeJson,
            at: Some(_),
            ..
        }
    ));
    for bad in [
        "<svg><!-- 日本",
        "<svg></日",
        "<svg><path d='M 0 0 日'/>",
        "<polygon points=\"1 2",
    ] {
        let e = Domain::from_svg(bad).unwrap_err();
        assert!(
            matches!(
                e,
                DomainError::Parse {
                    format: ShapeFormat::Svg,
                    ..
                }
            ),
            "{e:?}"
        );
    }
    // Geometry errors come through the readers with their indices.
    let e = Domain::from_wkt("POLYGON ((0 0, 2 2, 2 0, 0 2))").unwrap_err();
    assert!(matches!(
        e,
        DomainError::SelfIntersection {
            ring: 0,
            edge_a: 0,
            edge_b: 2
        }
    ));
}

// ---------------------------------------------------------------- SVG curves

fn svg_path(d: &str) -> Domain {
    Domain::from_svg(&format!("<svg><path d=\"{d}\"/></svg>")).unwrap()
}

#[test]
fn svg_cubic_curves_flatten_to_the_right_area() {
    // Region under one cubic: (0,0) (0,h) (w,h) (w,0) encloses 0.6 w h.
    let d = svg_path("M 0 0 C 0 -100 100 -100 100 0 Z");
    // Flattened to CURVE_TOLERANCE of the drawing's size (box diagonal with the control points, 141.4):
    // the chords lose at most that times the curve's length (< 300).
    let tol = powerpack::polygon::CURVE_TOLERANCE * 141.5;
    assert!(
        d.area() < 6000.0 && d.area() > 6000.0 - 300.0 * tol,
        "{}",
        d.area()
    );
    // A circle of radius 50 from four cubics (relative, with S), 0.55228 kappa.
    let k = 50.0 * 0.552_284_749_8;
    let circle = format!(
        "M 50 0 c 0 {k} {} 50 -50 50 s -50 {} -50 -50 s {} -50 50 -50 s 50 {k} 50 50 z",
        k - 50.0,
        -(50.0 - k),
        50.0 - k
    );
    let d = svg_path(&circle);
    let disc = std::f64::consts::PI * 2500.0;
    assert!(
        (d.area() / disc - 1.0).abs() < 0.01,
        "{} vs {disc}",
        d.area()
    );
    // Fewer vertices than a fixed count per curve would need: 50 ... 400.
    assert!(
        (50..400).contains(&d.vertex_count()),
        "{}",
        d.vertex_count()
    );
    let (lo, hi) = d.bbox();
    assert!((lo.x + 50.0).abs() < 1e-9 && (hi.x - 50.0).abs() < 1e-9 && (hi.y - 50.0).abs() < 1e-9);
}

#[test]
fn svg_quadratics_arcs_and_subpaths() {
    // Half disc of radius 50 by an arc (sweep flag 0 from (0,0) to (100,0) goes up on
    // screen, i.e. towards negative SVG y).
    let d = svg_path("M0,0 A50,50 0 0,1 100,0 Z");
    let half = std::f64::consts::PI * 1250.0;
    assert!((d.area() / half - 1.0).abs() < 0.01, "{}", d.area());
    // Compact flags, radii too small (scaled up to a half circle).
    let d2 = svg_path("M0 0a10 10 0 01100 0z");
    assert!((d2.area() / half - 1.0).abs() < 0.01, "{}", d2.area());
    // Quadratic bump up, then its reflection (T) down by as much: the 200 x 50
    // rectangle keeps its area.
    let d = svg_path("M0 0 Q 50 -50 100 0 T 200 0 L 200 50 L 0 50 Z");
    assert!((d.area() / 10_000.0 - 1.0).abs() < 0.01, "{}", d.area());
    assert!(d.contains(&p(50.0, 20.0)) == Containment::Inside);
    assert!(d.contains(&p(150.0, -20.0)) == Containment::Outside);
    // Two subpaths: the larger is the outer ring, the other a hole, whatever the order.
    let d = svg_path("M 3 -3 h 2 v -2 h -2 z M 0 0 h 10 v -10 h -10 z");
    assert_eq!(d.holes().len(), 1);
    assert_eq!(d.area(), 96.0);
    // Not mirrored: a point below the top-left corner in the file is below it here too.
    let d = svg_path("M 0 0 L 10 0 L 0 5 Z");
    assert!(d.outer().contains(&p(0.0, -5.0)));
}

// ---------------------------------------------------------------- properties

/// A star-shaped polygon with integer vertices: increasing angles, big radii, so that
/// rounding to integers keeps it simple.
fn star(n: usize, jitter: &[f64], radii: &[f64]) -> Vec<Point2> {
    (0..n)
        .map(|k| {
            let t = (k as f64 + 0.9 * jitter[k]) * std::f64::consts::TAU / n as f64;
            let r = radii[k];
            p((r * t.cos()).round(), (r * t.sin()).round())
        })
        .collect()
}

fn star_strategy() -> impl Strategy<Value = Vec<Point2>> {
    (3usize..40).prop_flat_map(|n| {
        (
            proptest::collection::vec(0.0f64..1.0, n),
            proptest::collection::vec(2_000.0f64..100_000.0, n),
        )
            .prop_map(move |(jitter, radii)| star(n, &jitter, &radii))
    })
}

/// The error's variant and fields, comparable.
fn outcome(r: &Result<Domain, DomainError>) -> String {
    match r {
        Ok(d) => format!("ok {}", d.vertex_count()),
        // Without the coordinates that some messages quote.
        Err(e) => e.to_string().split(" (").next().unwrap_or("").to_string(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn random_stars_validate_and_match_the_shoelace(ring in star_strategy()) {
        let d = Domain::new(ring.clone(), vec![]).unwrap();
        d.validate().unwrap();
        let hand = shoelace(&ring).abs();
        prop_assert!((d.area() - hand).abs() <= 1e-9 * hand);
        // Reversed input gives the same normalised ring up to the kept first vertex.
        let mut rev = ring.clone();
        rev.reverse();
        let r = Domain::new(rev, vec![]).unwrap();
        prop_assert_eq!(r.area(), d.area());
        prop_assert!(shoelace(r.outer()) > 0.0);
    }

    #[test]
    fn integer_translation_keeps_validity_and_area(
        ring in star_strategy(), dx in -1_000_000i64..1_000_000, dy in -1_000_000i64..1_000_000
    ) {
        let d = Domain::new(ring.clone(), vec![]).unwrap();
        let moved: Vec<Point2> = ring.iter().map(|q| p(q.x + dx as f64, q.y + dy as f64)).collect();
        let m = Domain::new(moved, vec![]).unwrap();
        // The area is computed from differences, which translation keeps exactly.
        prop_assert_eq!(m.area(), d.area());
        prop_assert_eq!(m.vertex_count(), d.vertex_count());
    }

    #[test]
    fn translation_and_mirroring_keep_the_verdict_on_grid_polygons(
        ring in proptest::collection::vec((0i32..6, 0i32..6), 3..9),
        hole in proptest::collection::vec((0i32..6, 0i32..6), 3..5),
        dx in -1000i32..1000, dy in -1000i32..1000,
    ) {
        let make = |f: &dyn Fn(i32, i32) -> Point2| {
            let outer: Vec<Point2> = ring.iter().map(|&(x, y)| f(x, y)).collect();
            let holes = vec![hole.iter().map(|&(x, y)| f(x, y)).collect()];
            Domain::new(outer, holes)
        };
        let base = make(&|x, y| p(x as f64, y as f64));
        let moved = make(&|x, y| p((x + dx) as f64, (y + dy) as f64));
        let mirrored = make(&|x, y| p(-x as f64, y as f64));
        prop_assert_eq!(outcome(&base), outcome(&moved));
        // Mirroring keeps validity (the reported pair may differ).
        prop_assert_eq!(base.is_ok(), mirrored.is_ok());
        if let Ok(d) = &base {
            d.validate().unwrap();
            prop_assert_eq!(d.area(), moved.as_ref().unwrap().area());
        }
    }
}

// ---------------------------------------------------------------- size

#[test]
fn hundred_thousand_edge_polygons_validate_fast() {
    let n = 100_000;
    let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
    // A fine circle, and a spiky star whose edges reach across most of the width.
    let circle: Vec<Point2> = (0..n)
        .map(|k| {
            let t = k as f64 * std::f64::consts::TAU / n as f64;
            p(1e6 * t.cos(), 1e6 * t.sin())
        })
        .collect();
    let spiky: Vec<Point2> = (0..n)
        .map(|k| {
            let t = k as f64 * std::f64::consts::TAU / n as f64;
            let r = if k % 2 == 0 {
                1e3
            } else {
                rng.gen_range(5e5..1e6)
            };
            p(r * t.cos(), r * t.sin())
        })
        .collect();
    for (name, ring) in [("circle", circle), ("spiky star", spiky)] {
        let start = std::time::Instant::now();
        let d = Domain::new(ring, vec![]).unwrap();
        let took = start.elapsed();
        eprintln!(
            "{name}: {} vertices validated in {took:?}",
            d.vertex_count()
        );
        // Generous bound: a quadratic check would take minutes.
        assert!(took.as_secs_f64() < 5.0, "{name}: {took:?}");
    }
    // A self-intersection among 100k edges is still found.
    let mut ring: Vec<Point2> = (0..n)
        .map(|k| {
            let t = k as f64 * std::f64::consts::TAU / n as f64;
            p(1e6 * t.cos(), 1e6 * t.sin())
        })
        .collect();
    ring.swap(10, 50_000);
    let e = err(ring, vec![]);
    assert!(
        matches!(e, DomainError::SelfIntersection { ring: 0, .. }),
        "{e:?}"
    );
}

#[test]
fn scaled_domains_keep_their_name_and_scale_their_area() {
    let bunny = Domain::embedded("bunny").unwrap();
    let big = bunny.scaled(2.5).unwrap();
    assert_eq!(big.name(), Some("bunny"));
    assert!((big.area() / bunny.area() - 6.25).abs() < 1e-12);
    assert_eq!(big.holes().len(), bunny.holes().len());
    assert!(bunny.scaled(0.0).is_err());
}
