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
    // The fixture has a centreline through the bore: a LINE that joins nothing, which
    // is an open outline now that LINEs are read (it is not dropped silently).
    let e = read("mounting_plate.dxf").unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("is open") && msg.contains("layer `Centerlines`") && msg.contains("(30, 20)"),
        "{msg}"
    );
    let text = std::fs::read_to_string(fixture("mounting_plate.dxf")).unwrap();
    // (The file has CRLF line ends, as CAD programs on Windows write.)
    let line = text.find("  0\r\nLINE\r\n").unwrap();
    let plate_dxf = format!("{}  0\r\nENDSEC\r\n  0\r\nEOF\r\n", &text[..line]);
    let d = Domain::from_dxf(plate_dxf.as_bytes()).unwrap();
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
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("plate.dxf");
    std::fs::write(&path, plate_dxf).unwrap();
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

/// The outline of a DXF, as the CLI reads it.
fn cli_mic(path: &std::path::Path) -> f64 {
    let out = powerpack(&["mic", "--polygon", path.to_str().unwrap()]);
    assert!(out.status.success(), "{out:?}");
    let stdout = String::from_utf8(out.stdout).unwrap();
    stdout.split_whitespace().nth(2).unwrap().parse().unwrap()
}

#[test]
fn lines_and_half_circle_arcs_chain_into_a_square_with_a_bore() {
    let d = read("lines_and_arcs.dxf").unwrap();
    assert_eq!(d.holes().len(), 1);
    let (lo, hi) = d.bbox();
    assert_eq!((lo.x, lo.y, hi.x, hi.y), (0.0, 0.0, 100.0, 100.0));
    // The bore's chords lie inside its circle by at most the tolerance: the domain
    // gains at most tol times the circumference, and does gain.
    let r = 20.0;
    let exact = 10_000.0 - PI * r * r;
    let bound = tolerance(&d) * 2.0 * PI * r;
    let area = d.area();
    assert!(
        area >= exact - 1e-9 && area <= exact + bound,
        "area {area}, exact {exact}, bound {bound}"
    );
    // Every vertex of the hole is on the circle (float constructions).
    for p in &d.holes()[0] {
        assert!(((p.x - 50.0).hypot(p.y - 50.0) - r).abs() < 1e-12, "{p:?}");
    }
    // The CLI reads the file and agrees with the library.
    let c = polygon_mic(d.outer(), d.holes()).unwrap();
    assert!((cli_mic(&fixture("lines_and_arcs.dxf")) - c.radius).abs() < 1e-6);
}

#[test]
fn pieces_with_gaps_of_1e_9_of_the_size_close_but_an_open_chain_is_an_error() {
    let d = read("gapped_plate.dxf").unwrap();
    assert!(d.holes().is_empty());
    // 120 x 80 with one corner of radius 10 rounded (chords inside the arc).
    let exact = 120.0 * 80.0 - (1.0 - PI / 4.0) * 100.0;
    let bound = tolerance(&d) * PI / 2.0 * 10.0 + 1e-5;
    assert!((d.area() - exact).abs() <= bound, "{} vs {exact}", d.area());

    // Without the last LINE the chain is open: the error names the entity, its line
    // and the open end.
    let text = std::fs::read_to_string(fixture("gapped_plate.dxf")).unwrap();
    let last = text.rfind("  0\nLINE\n").unwrap();
    let end = last + text[last + 1..].find("  0\n").unwrap() + 1;
    let open = format!("{}{}", &text[..last], &text[end..]);
    let e = Domain::from_dxf(open.as_bytes()).unwrap_err();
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
    let msg = e.to_string();
    assert!(msg.contains("is open"), "{msg}");
    assert!(msg.contains("DXF LINE (handle"), "{msg}");
    assert!(msg.contains(", line "), "{msg}");
    // The open ends: the first LINE starts at (0, 0), the one before the removed one
    // ends at (0, 80).
    assert!(msg.contains("(0, 0)") || msg.contains("(0, 80)"), "{msg}");
    // A gap of 1e-3 of the size is not joined either.
    let wide = text.replacen("\n-1.4422205101855958e-07\n", "\n-0.15\n", 1);
    assert_ne!(wide, text);
    let e = Domain::from_dxf(wide.as_bytes()).unwrap_err();
    assert!(e.to_string().contains("is open"), "{e}");
    // A joint of three pieces is an error that says so.
    let branch = text.replace(
        "  0\nENDSEC\n  0\nEOF",
        "  0\nLINE\n  5\nFF\n  8\n0\n 10\n0\n 20\n0\n 11\n50\n 21\n50\n  0\nENDSEC\n  0\nEOF",
    );
    let e = Domain::from_dxf(branch.as_bytes()).unwrap_err();
    assert!(e.to_string().contains("3 piece ends meet at (0, 0)"), "{e}");
}

#[test]
fn a_closed_nurbs_spline_and_an_ellipse_are_flattened_within_the_tolerance() {
    let d = read("spline_circle.dxf").unwrap();
    assert_eq!(d.holes().len(), 1);
    // The spline is exactly the circle of radius 50: its vertices are on it (float
    // de Boor), and the chords of a convex curve lie inside it by at most tol, so the
    // area lost is at most tol times the circumference. The ellipse hole (semi-axes 20
    // and 10) shrinks likewise by at most tol times its perimeter (< 2 pi 20).
    let r = 50.0;
    for p in d.outer() {
        assert!((p.x.hypot(p.y) - r).abs() < 1e-9, "{p:?}");
    }
    let tol = tolerance(&d);
    let (disc, hole) = (PI * r * r, PI * 20.0 * 10.0);
    let lost_outer = disc - powerpack_area(d.outer());
    assert!(
        lost_outer >= 0.0 && lost_outer <= tol * 2.0 * PI * r,
        "outer ring lost {lost_outer}, bound {}",
        tol * 2.0 * PI * r
    );
    let lost_hole = hole - powerpack_area(&d.holes()[0]);
    assert!(
        lost_hole >= 0.0 && lost_hole <= tol * 2.0 * PI * 20.0,
        "hole lost {lost_hole}"
    );
    // Not a polygon of its 9 control points: far more vertices, yet not absurdly many.
    assert!(
        d.outer().len() > 20 && d.outer().len() < 2000,
        "{}",
        d.outer().len()
    );
}

fn powerpack_area(ring: &[powerpack::predicates::Point2]) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|i| {
            let (p, q) = (ring[i], ring[(i + 1) % n]);
            p.x * q.y - q.x * p.y
        })
        .sum::<f64>()
        .abs()
        / 2.0
}

#[test]
fn a_block_inserted_twice_with_scale_and_rotation_gives_two_holes_in_place() {
    let d = read("inserted_blocks.dxf").unwrap();
    assert_eq!(d.holes().len(), 2);
    // The 10 x 4 slot about its base point (5, 2): scaled (2, 1), turned 90 degrees and
    // moved to (30, 50) it spans x 28..32, y 40..60.
    let near = |a: f64, b: f64| (a - b).abs() < 1e-9;
    let first = d
        .holes()
        .iter()
        .find(|h| h.iter().all(|p| p.x < 50.0))
        .expect("a hole left of x = 50");
    let (lo, hi) = crate_bbox(first);
    assert!(
        near(lo.0, 28.0) && near(hi.0, 32.0) && near(lo.1, 40.0) && near(hi.1, 60.0),
        "{lo:?} {hi:?}"
    );
    // Scaled 1.5 and turned 45 degrees about (70, 50): corners at distance
    // 1.5 hypot(5, 2) from it, area 1.5^2 * 40.
    let second = d
        .holes()
        .iter()
        .find(|h| h.iter().all(|p| p.x > 50.0))
        .expect("a hole right of x = 50");
    for p in second {
        assert!(
            near((p.x - 70.0).hypot(p.y - 50.0), 1.5 * 29f64.sqrt()),
            "{p:?}"
        );
    }
    // The corner (5, -2) of the block goes to 70 + 1.5 (5 cos 45 + 2 sin 45), ...
    let (c, s) = (PI / 4.0).sin_cos();
    let want = (
        70.0 + 1.5 * (5.0 * s + 2.0 * c),
        50.0 + 1.5 * (5.0 * c - 2.0 * s),
    );
    assert!(
        second
            .iter()
            .any(|p| near(p.x, want.0) && near(p.y, want.1)),
        "{second:?} lacks {want:?}"
    );
    assert!(near(powerpack_area(second), 2.25 * 40.0));
    assert!(near(d.area(), 10_000.0 - 80.0 - 90.0), "{}", d.area());

    // A block that places itself stops at the depth limit with an error.
    let text = std::fs::read_to_string(fixture("inserted_blocks.dxf")).unwrap();
    let looped = text.replacen(
        "  0\nENDBLK",
        "  0\nINSERT\n  5\nEE\n  8\n0\n  2\nSLOT\n 10\n0\n 20\n0\n  0\nENDBLK",
        1,
    );
    let e = Domain::from_dxf(looped.as_bytes()).unwrap_err();
    assert!(e.to_string().contains("nests blocks more than"), "{e}");
    // An unknown block is named.
    let unknown = text.replacen("  2\nSLOT\n 10\n30.0", "  2\nNOPE\n 10\n30.0", 1);
    let e = Domain::from_dxf(unknown.as_bytes()).unwrap_err();
    assert!(e.to_string().contains("`NOPE`"), "{e}");
}

#[test]
fn a_dxf_written_by_ezdxf_is_read_and_sampled() {
    // ezdxf 1.4.5 (make_ezdxf.py): a 200 x 120 gasket of LINEs and ARC corners of radius
    // 15, a BOLT block (circle r 6) INSERTed 4 times turned 30 degrees, a closed
    // uniform cubic B-spline (8 control points, the first 3 repeated, knots 0..11) and
    // an ellipse (semi-axes 15 and 6).
    let d = read("ezdxf_gasket.dxf").unwrap();
    assert_eq!(d.holes().len(), 6);
    // The spline's area (620.83333) by ezdxf's own BSpline at 2e5 points over the valid
    // knots [3, 8]; circles and ellipse exact. Chords lie inside each curve by at most
    // tol: the outline's corners (length 2 pi 15) lose area, the holes shrink; the
    // hole curves are shorter than 4 (2 pi 6) + 2 pi 15 + 100.
    let exact = 200.0 * 120.0 - (4.0 - PI) * 225.0 - 4.0 * PI * 36.0 - PI * 90.0 - 620.833_333;
    let tol = tolerance(&d);
    let (lost, gained) = (tol * 2.0 * PI * 15.0, tol * (48.0 * PI + 30.0 * PI + 100.0));
    let area = d.area();
    assert!(
        area > exact - lost && area < exact + gained,
        "area {area}, exact {exact}, -{lost} +{gained}"
    );
    let dir = tempfile::tempdir().unwrap();
    let path = fixture("ezdxf_gasket.dxf");
    let out = powerpack(&[
        "sample",
        "--polygon",
        path.to_str().unwrap(),
        "--count",
        "300",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{out:?}");
    let summary = std::fs::read_to_string(dir.path().join("summary.json")).unwrap();
    assert!(summary.contains("\"domain_area\""), "{summary}");
}
