//! Drawings as domains: SVG through usvg, DXF through the dxf crate (issue 22).

use std::f64::consts::PI;
use std::path::PathBuf;
use std::process::Command;

use powerpack::polygon::{Domain, DomainError, ShapeFormat, CURVE_TOLERANCE};
use powerpack::skeleton::polygon_mic;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/drawings")
        .join(name)
}

fn read(name: &str) -> Result<Domain, DomainError> {
    Domain::from_file(fixture(name))
}

fn powerpack(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_powerpack"))
        .args(args)
        .output()
        .unwrap()
}

/// The drawing's size as the readers measure it: the bounding box diagonal.
fn tolerance(d: &Domain) -> f64 {
    let (lo, hi) = d.bbox();
    CURVE_TOLERANCE * (hi.x - lo.x).hypot(hi.y - lo.y)
}

#[test]
fn a_transformed_group_is_applied_mic_40() {
    let d = read("transformed_square.svg").unwrap();
    // translate(10,10) scale(2) of the 40-square: x and y from 10 to 90, y negated.
    let (lo, hi) = d.bbox();
    assert_eq!((lo.x, lo.y, hi.x, hi.y), (10.0, -90.0, 90.0, -10.0));
    assert_eq!(d.area(), 6400.0);
    let c = polygon_mic(d.outer(), d.holes()).unwrap();
    assert!((c.radius - 40.0).abs() < 1e-9, "r = {}", c.radius);

    // The issue's snippet as it stands: no namespace, no size.
    let bare = r#"<svg><g transform="translate(10,10) scale(2)"><path d="M0 0 L40 0 L40 40 L0 40Z"/></g></svg>"#;
    assert_eq!(Domain::from_svg(bare).unwrap().outer(), d.outer());

    let path = fixture("transformed_square.svg");
    let out = powerpack(&["mic", "--polygon", path.to_str().unwrap()]);
    assert!(out.status.success(), "{out:?}");
    let stdout = String::from_utf8(out.stdout).unwrap();
    let r: f64 = stdout.split_whitespace().nth(2).unwrap().parse().unwrap();
    assert!((r - 40.0).abs() < 1e-9, "{stdout}");
}

#[test]
fn a_rect_with_a_circle_inside_is_a_plate_with_one_hole() {
    let d = read("plate_with_hole.svg").unwrap();
    assert_eq!(d.holes().len(), 1);
    // The circle is four cubics (within 2.8e-4 r of it, outward) flattened to chords
    // within the tolerance (inward): the hole's area is pi r^2 within those bounds.
    let r = 15.0;
    let hole_area = 6000.0 - d.area();
    let (inward, outward) = (tolerance(&d) * 2.0 * PI * r, 2.8e-4 * r * 2.0 * PI * r);
    assert!(
        hole_area > PI * r * r - inward && hole_area < PI * r * r + outward,
        "hole area {hole_area}, pi r^2 {}",
        PI * r * r
    );
    let (lo, hi) = d.bbox();
    assert_eq!((lo.x, lo.y, hi.x, hi.y), (10.0, -70.0, 110.0, -10.0));
}

#[test]
fn an_inkscape_drawing_in_mm_reads_in_mm() {
    let d = read("inkscape_bracket.svg").unwrap();
    assert_eq!(d.name(), Some("inkscape_bracket"));
    // The layer's translate(10,10) puts the 100 x 60 plate at 10..110, 10..70 mm; the
    // viewBox maps mm to 96 dpi pixels and back in f32, hence 1e-4.
    let (lo, hi) = d.bbox();
    for (got, want) in [(lo.x, 10.0), (lo.y, -70.0), (hi.x, 110.0), (hi.y, -10.0)] {
        assert!((got - want).abs() < 1e-4, "bbox {lo:?} {hi:?}");
    }
    // Hidden layer ignored; two holes: the bore and the rounded slot.
    assert_eq!(d.holes().len(), 2);
    let rounded = |w: f64, h: f64, r: f64| w * h - (4.0 - PI) * r * r;
    let exact = rounded(100.0, 60.0, 5.0) - PI * 100.0 - rounded(20.0, 20.0, 5.0);
    // Curved length: 3 circles' worth (two of radius 5, one of 10).
    let curved = 2.0 * PI * (5.0 + 10.0 + 5.0);
    let bound = tolerance(&d) * curved + 2.8e-4 * 10.0 * curved;
    assert!(
        (d.area() - exact).abs() < bound,
        "area {} vs {exact} (bound {bound})",
        d.area()
    );
}

#[test]
fn a_dxf_with_bulges_and_a_circle_is_read_within_the_tolerance() {
    let d = read("mounting_plate.dxf").unwrap();
    assert_eq!(d.holes().len(), 2);
    let (lo, hi) = d.bbox();
    assert_eq!((lo.x, lo.y, hi.x, hi.y), (0.0, 0.0, 120.0, 80.0));
    // Plate 120 x 80 with corners of radius 10, a bore of radius 12, a 30 x 20 slot with
    // semicircular ends. Chords lie inside each arc by at most the tolerance.
    let plate = 120.0 * 80.0 - (4.0 - PI) * 100.0;
    let bore = PI * 144.0;
    let slot = 30.0 * 20.0 + PI * 100.0;
    let exact = plate - bore - slot;
    let tol = tolerance(&d);
    let (plate_arcs, hole_arcs) = (2.0 * PI * 10.0, 2.0 * PI * 12.0 + 2.0 * PI * 10.0);
    let area = d.area();
    // The plate loses area, the holes shrink (the domain gains).
    assert!(
        area > exact - tol * plate_arcs && area < exact + tol * hole_arcs,
        "area {area}, exact {exact}, tol {tol}"
    );
    assert!(
        (area - exact).abs() > 1e-9,
        "flattening left no trace: {area}"
    );
    // The CLI reads it too.
    let path = fixture("mounting_plate.dxf");
    let out = powerpack(&["mic", "--polygon", path.to_str().unwrap()]);
    assert!(out.status.success(), "{out:?}");
}

#[test]
fn disjoint_outer_rings_are_a_typed_error() {
    let e = read("two_plates.svg").unwrap_err();
    match &e {
        DomainError::SeveralOuterRings {
            format: ShapeFormat::Svg,
            count: 2,
            rings,
        } => assert!(rings.iter().any(|r| r.contains("`left`")), "{rings:?}"),
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("2 separate outer rings"), "{e}");
    let path = fixture("two_plates.svg");
    let out = powerpack(&["mic", "--polygon", path.to_str().unwrap()]);
    assert!(!out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(stderr.contains("2 separate outer rings"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn used_symbols_rotations_and_matrices_are_placed() {
    // A plate with two bores placed by <use>, and a rotated, matrix-scaled square.
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink">
        <defs><circle id="bore" r="5"/></defs>
        <rect width="100" height="100"/>
        <use xlink:href="#bore" x="30" y="30"/><use href="#bore" x="70" y="70"/>
        <g transform="translate(50 20) rotate(45)">
          <rect width="5" height="5" transform="matrix(2 0 0 2 0 0)"/>
        </g>
    </svg>"##;
    let d = Domain::from_svg(svg).unwrap();
    assert_eq!(d.holes().len(), 3);
    let square = d.holes().iter().find(|h| h.len() == 4).unwrap();
    // The 10 x 10 square turned by 45 degrees about (50, 20): its corners at distance
    // 10 and 10 sqrt 2, in f32.
    let far = square
        .iter()
        .map(|p| (p.x - 50.0).hypot(p.y + 20.0))
        .fold(0.0, f64::max);
    assert!((far - 200f64.sqrt()).abs() < 1e-5, "{far}");
}

#[test]
fn an_island_in_a_hole_is_a_typed_error() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100">
        <rect id="plate" width="100" height="100"/>
        <rect id="pocket" x="20" y="20" width="60" height="60"/>
        <rect id="island" x="40" y="40" width="20" height="20"/>
    </svg>"#;
    let e = Domain::from_svg(svg).unwrap_err();
    assert!(
        matches!(e.root(), DomainError::HoleInsideHole { .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("`island`"), "{e}");
    assert!(e.to_string().contains("`pocket`"), "{e}");
}

#[test]
fn a_self_intersecting_shape_names_its_element() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10">
        <polygon id="bowtie" points="0,0 10,10 10,0 0,10"/></svg>"#;
    let e = Domain::from_svg(svg).unwrap_err();
    assert!(
        matches!(e.root(), DomainError::SelfIntersection { ring: 0, .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("`bowtie`"), "{e}");
}

#[test]
fn malformed_drawings_are_typed_errors_with_positions() {
    // Path data that a browser would draw up to the typo.
    let e = read("broken_path.svg").unwrap_err();
    match &e {
        DomainError::Parse {
            format: ShapeFormat::Svg,
            at: Some(at),
            message,
        } => {
            assert_eq!(at.line, 4, "{e}");
            assert!(message.contains("`d`"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    for (svg, needle) in [
        ("<svg xmlns='http://www.w3.org/2000/svg'><rect width='1O'", "line 1"),
        (
            "<svg xmlns='http://www.w3.org/2000/svg'><rect width='-5' height='5'/></svg>",
            "negative",
        ),
        (
            "<svg xmlns='http://www.w3.org/2000/svg'><g transform='scale(2'><rect width='5' height='5'/></g></svg>",
            "`transform`",
        ),
        (
            "<svg xmlns='http://www.w3.org/2000/svg'><polygon points='0 0 1 0 1'/></svg>",
            "pairs",
        ),
        ("<svg xmlns='http://www.w3.org/2000/svg'/>", "no closed shape"),
        ("<html><svg/></html>", "not <svg>"),
    ] {
        let e = Domain::from_svg(svg).unwrap_err();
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
        assert!(e.to_string().contains(needle), "{svg}: {e}");
    }
    for (dxf, needle) in [
        ("  0\nSECTION\n  2\nENTITIES\n  0\nCIRCLE\n 10\nabc\n  0\nENDSEC\n  0\nEOF\n", "DXF"),
        (
            "  0\nSECTION\n  2\nENTITIES\n  0\nLWPOLYLINE\n  5\n1F\n 90\n3\n 70\n0\n 10\n0\n 20\n0\n 10\n1\n 20\n0\n 10\n1\n 20\n1\n  0\nENDSEC\n  0\nEOF\n",
            "is open",
        ),
        ("  0\nSECTION\n  2\nENTITIES\n  0\nENDSEC\n  0\nEOF\n", "no closed shape"),
    ] {
        let e = Domain::from_dxf(dxf.as_bytes()).unwrap_err();
        assert!(
            matches!(
                e,
                DomainError::Parse {
                    format: ShapeFormat::Dxf,
                    ..
                }
            ),
            "{e:?}"
        );
        assert!(e.to_string().contains(needle), "{dxf}: {e}");
    }
    // Through the CLI: non-zero exit, the message, no panic.
    let dir = tempfile::tempdir().unwrap();
    let bad_dxf = dir.path().join("bad.dxf");
    std::fs::write(
        &bad_dxf,
        "  0\nSECTION\n  2\nENTITIES\n  0\nCIRCLE\n 40\nx\n",
    )
    .unwrap();
    for path in [fixture("broken_path.svg"), bad_dxf] {
        let out = powerpack(&["mic", "--polygon", path.to_str().unwrap()]);
        assert!(!out.status.success(), "{path:?}");
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert!(
            stderr.contains("SVG, line 4") || stderr.contains("DXF"),
            "{stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

#[test]
fn a_mirrored_dxf_circle_and_an_open_but_touching_polyline() {
    // Extrusion (0, 0, -1) mirrors x; a polyline whose last vertex is its first is
    // closed although flag 70 says open.
    let dxf = "  0\nSECTION\n  2\nENTITIES\n\
               0\nLWPOLYLINE\n  5\n10\n 90\n5\n 70\n0\n\
               10\n-50\n 20\n0\n 10\n0\n 20\n0\n 10\n0\n 20\n50\n 10\n-50\n 20\n50\n 10\n-50\n 20\n0\n\
               0\nCIRCLE\n  5\n11\n 10\n25\n 20\n25\n 40\n10\n210\n0\n220\n0\n230\n-1\n\
               0\nENDSEC\n  0\nEOF\n";
    let d = Domain::from_dxf(dxf.as_bytes()).unwrap();
    assert_eq!(d.holes().len(), 1);
    let (lo, hi) = crate_bbox(&d.holes()[0]);
    assert!(
        (lo.0 + 35.0).abs() < 1e-2 && (hi.0 + 15.0).abs() < 1e-2,
        "{lo:?} {hi:?}"
    );
}

fn crate_bbox(ring: &[powerpack::predicates::Point2]) -> ((f64, f64), (f64, f64)) {
    let xs = ring.iter().map(|p| p.x);
    let ys = ring.iter().map(|p| p.y);
    (
        (
            xs.clone().fold(f64::MAX, f64::min),
            ys.clone().fold(f64::MAX, f64::min),
        ),
        (xs.fold(f64::MIN, f64::max), ys.fold(f64::MIN, f64::max)),
    )
}

#[test]
fn what_usvg_and_the_dxf_crate_would_drop_is_an_error() {
    // Beyond f32: usvg would drop the path.
    let svg = "<svg xmlns='http://www.w3.org/2000/svg'><path d='M 0 0 L 1 0 L 1 1e39 Z'/></svg>";
    let e = Domain::from_svg(svg).unwrap_err();
    assert!(e.to_string().contains("f32"), "{e}");
    // The dxf crate stops at the circle with a bad centre and would return the first
    // polyline alone; the third entity must not be lost either.
    let good = "  0\nLWPOLYLINE\n 90\n4\n 70\n1\n 10\n0\n 20\n0\n 10\n100\n 20\n0\n 10\n100\n 20\n100\n 10\n0\n 20\n100\n";
    let dxf = format!(
        "  0\nSECTION\n  2\nENTITIES\n{good}  0\nCIRCLE\n 10\nabc\n 20\n50\n 40\n5\n  0\nCIRCLE\n 10\n20\n 20\n20\n 40\n5\n  0\nENDSEC\n  0\nEOF\n"
    );
    let e = Domain::from_dxf(dxf.as_bytes()).unwrap_err();
    match &e {
        DomainError::Parse {
            format: ShapeFormat::Dxf,
            at: Some(at),
            ..
        } => assert_eq!(at.line, 30, "{e}"),
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("`abc`"), "{e}");
    // Both circles fine: read whole.
    let dxf = dxf.replace("abc", "50");
    assert_eq!(Domain::from_dxf(dxf.as_bytes()).unwrap().holes().len(), 2);
    // A handle that is not hexadecimal, last in its entity: the crate drops the entity
    // (and would drop any after it) and ends the section cleanly; the count catches it.
    let bad_handle = dxf.replace(" 40\n5\n  0\nENDSEC", " 40\n5\n  5\nXYZ\n  0\nENDSEC");
    assert_ne!(bad_handle, dxf);
    let e = Domain::from_dxf(bad_handle.as_bytes()).unwrap_err();
    match &e {
        DomainError::Parse {
            format: ShapeFormat::Dxf,
            at: Some(at),
            message,
        } => {
            assert_eq!(at.line, 35, "{e}");
            assert!(message.contains("CIRCLE"), "{e}");
        }
        other => panic!("{other:?}"),
    }
}
