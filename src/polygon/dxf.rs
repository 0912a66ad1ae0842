//! DXF drawings, read with the `dxf` crate (ASCII and binary DXF).
//!
//! - **Rings**: closed `LWPOLYLINE`s and 2D `POLYLINE`s (flag 70 bit 1, or a last vertex
//!   equal to the first) and `CIRCLE`s of model space; they make the domain as
//!   [`super::drawing`] says. An open polyline is an error, since it encloses nothing
//!   and is most often a boundary left unclosed. Other entities (lines, arcs, splines,
//!   text, dimensions, hatches) and blocks placed with `INSERT` are not read.
//! - **Bulges** (group 42, `tan(θ/4)` of the arc's included angle, positive
//!   counterclockwise) and circles are flattened into chords whose sagitta is at most
//!   [`super::CURVE_TOLERANCE`] times the drawing's size; the chord ends are points of
//!   the arc (float constructions), the polyline's own vertices are kept as given.
//! - **Units**: the drawing's own (`$INSUNITS` is not applied); y points up, as in DXF.
//! - **Strictness**: the dxf crate stops reading entities at the first one it cannot
//!   parse and keeps the drawing so far. So an ASCII file's group codes and numbers
//!   are checked first, and the polylines and circles it lists are counted against
//!   those read: a bad code or number, or a shortfall, is a [`DomainError::Parse`] with
//!   its line. (Binary DXF gets only the crate's own checks.)
//! - Entities must lie in the XY plane: an extrusion direction `(0, 0, -1)` mirrors x
//!   (the arbitrary axis rule), any other than `±z` is an error.

use super::drawing::{domain_from_rings, tolerance_for, DrawnRing, RingBuilder};
use super::error::{DomainError, TextPosition};
use super::format::ShapeFormat;
use super::Domain;
use crate::predicates::Point2;

impl Domain {
    /// Reads a DXF drawing (text or binary): its closed polylines and circles.
    ///
    /// # Errors
    /// [`DomainError::Parse`] for a malformed file (with the `dxf` crate's message), an
    /// open polyline, a bad bulge or radius; [`DomainError::SeveralOuterRings`] when no
    /// ring encloses the others; or a validation error of [`Domain::new`] in a
    /// [`DomainError::InDrawing`] naming the entities.
    pub fn from_dxf(data: &[u8]) -> Result<Domain, DomainError> {
        let binary = data.starts_with(b"AutoCAD Binary DXF");
        let expected = if binary {
            None
        } else {
            Some(scan_ascii(&String::from_utf8_lossy(data))?)
        };
        let drawing = ::dxf::Drawing::load(&mut std::io::Cursor::new(data))
            .map_err(|e| parse_error(format!("not a readable DXF file: {e}")))?;
        let mut shapes = Vec::new();
        let mut read = 0;
        for e in drawing.entities() {
            if e.common.is_in_paper_space {
                continue;
            }
            if let Some(shape) = shape_of(e)? {
                shapes.push(shape);
            }
            use ::dxf::entities::EntityType as T;
            let counted = matches!(e.specific, T::LwPolyline(_) | T::Polyline(_) | T::Circle(_));
            read += usize::from(counted);
        }
        // The dxf crate ends the entity list at the first entity it cannot parse and
        // keeps the drawing so far: a shorter list than the file's is that error.
        if let Some(&(kind, line)) = expected.as_ref().and_then(|x| x.get(read)) {
            return Err(DomainError::parse(
                ShapeFormat::Dxf,
                Some(TextPosition { line, column: 1 }),
                format!("this {kind} (or an entity before it) could not be read"),
            ));
        }
        let tol = tolerance_for(shapes.iter().flat_map(Shape::extent));
        let rings = shapes
            .into_iter()
            .map(|s| s.flatten(tol))
            .collect::<Result<Vec<_>, _>>()?;
        domain_from_rings(ShapeFormat::Dxf, rings.into_iter().flatten().collect())
    }
}

/// The entity types read (in model space).
const READ_KINDS: [&str; 3] = ["LWPOLYLINE", "POLYLINE", "CIRCLE"];

/// Checks the group codes and numbers of an ASCII DXF and lists the entities of
/// [`READ_KINDS`] in model space with their lines, for comparing with what the dxf
/// crate read. Codes and values alternate line by line.
fn scan_ascii(text: &str) -> Result<Vec<(&'static str, usize)>, DomainError> {
    let at = |line: usize, message: String| {
        DomainError::parse(
            ShapeFormat::Dxf,
            Some(TextPosition { line, column: 1 }),
            message,
        )
    };
    let mut found = Vec::new();
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim()));
    let (mut section, mut after_section) = (String::new(), false);
    // The entity being scanned: its kind, line, and whether it is in paper space.
    let mut current: Option<(&'static str, usize, bool)> = None;
    let mut finish = |current: Option<(&'static str, usize, bool)>| {
        if let Some((kind, line, false)) = current {
            found.push((kind, line));
        }
    };
    while let Some((line, code_text)) = lines.next() {
        if code_text.is_empty() && text.lines().skip(line).all(|l| l.trim().is_empty()) {
            break; // Blank lines at the end.
        }
        let code: i32 = code_text
            .parse()
            .map_err(|_| at(line, format!("expected a group code, found `{code_text}`")))?;
        let Some((_, value)) = lines.next() else {
            return Err(at(
                line,
                format!("group code {code} has no value: the file is cut short"),
            ));
        };
        let number = matches!(code, 10..=59 | 110..=149 | 210..=239 | 460..=469 | 1010..=1059);
        let integer = matches!(
            code,
            60..=99 | 170..=179 | 270..=289 | 370..=389 | 400..=409 | 420..=459 | 1060..=1071
        );
        if number && !value.parse::<f64>().is_ok_and(f64::is_finite) {
            return Err(at(
                line + 1,
                format!("group code {code} needs a finite number, found `{value}`"),
            ));
        }
        if integer && value.parse::<i64>().is_err() {
            return Err(at(
                line + 1,
                format!("group code {code} needs an integer, found `{value}`"),
            ));
        }
        match code {
            0 => {
                finish(current.take());
                after_section = value == "SECTION";
                if section == "ENTITIES" {
                    current = READ_KINDS
                        .iter()
                        .find(|k| **k == value)
                        .map(|k| (*k, line, false));
                }
                if value == "ENDSEC" {
                    section.clear();
                }
            }
            2 if after_section => {
                section = value.to_string();
                after_section = false;
            }
            67 => {
                if let Some(c) = current.as_mut() {
                    c.2 = value == "1";
                }
            }
            _ => {}
        }
    }
    finish(current);
    Ok(found)
}

fn parse_error(message: impl Into<String>) -> DomainError {
    DomainError::parse(ShapeFormat::Dxf, None, message)
}

/// A closed outline in the entity's plane: a polyline with bulges, or a circle.
enum Outline {
    Polyline(Vec<(Point2, f64)>),
    Circle(Point2, f64),
}

struct Shape {
    name: String,
    outline: Outline,
    /// The extrusion direction is -z: x is mirrored.
    mirrored: bool,
}

fn shape_of(e: &::dxf::entities::Entity) -> Result<Option<Shape>, DomainError> {
    use ::dxf::entities::EntityType;
    let name = |kind: &str| {
        format!(
            "DXF {kind} (handle {:X}, layer `{}`)",
            e.common.handle.0, e.common.layer
        )
    };
    let (kind, outline, normal, closed) = match &e.specific {
        EntityType::LwPolyline(p) => {
            let v = p
                .vertices
                .iter()
                .map(|v| (Point2::new(v.x, v.y), v.bulge))
                .collect();
            (
                "LWPOLYLINE",
                Outline::Polyline(v),
                &p.extrusion_direction,
                p.is_closed(),
            )
        }
        EntityType::Polyline(p) => {
            if p.is_3d_polyline() || p.is_3d_polygon_mesh() || p.is_polyface_mesh() {
                return Err(parse_error(format!(
                    "{} is a 3D polyline or mesh; only 2D polylines are read",
                    name("POLYLINE")
                )));
            }
            let v = p
                .vertices()
                .map(|v| (Point2::new(v.location.x, v.location.y), v.bulge))
                .collect();
            ("POLYLINE", Outline::Polyline(v), &p.normal, p.is_closed())
        }
        EntityType::Circle(c) => {
            let center = Point2::new(c.center.x, c.center.y);
            ("CIRCLE", Outline::Circle(center, c.radius), &c.normal, true)
        }
        _ => return Ok(None),
    };
    let name = name(kind);
    let mirrored = match (normal.x, normal.y, normal.z) {
        (x, y, z) if x == 0.0 && y == 0.0 && z > 0.0 => false,
        (x, y, z) if x == 0.0 && y == 0.0 && z < 0.0 => true,
        (x, y, z) => {
            return Err(parse_error(format!(
                "{name} lies in a plane with normal ({x}, {y}, {z}); only entities in the \
                 XY plane are read"
            )))
        }
    };
    let mut outline = outline;
    if let Outline::Polyline(v) = &mut outline {
        let ends_on_start = v.len() > 2 && v.first().map(|f| f.0) == v.last().map(|l| l.0);
        if !closed && !ends_on_start {
            return Err(parse_error(format!(
                "{name} is open: it encloses no area. Close it in the CAD program \
                 (a closed polyline, or one whose last vertex is its first)"
            )));
        }
        if ends_on_start && !closed {
            v.pop(); // The closing vertex; its bulge belongs to no segment.
        }
    }
    Ok(Some(Shape {
        name,
        outline,
        mirrored,
    }))
}

impl Shape {
    /// Points that span the shape (for the drawing's size).
    fn extent(&self) -> Vec<Point2> {
        match &self.outline {
            Outline::Polyline(v) => v.iter().map(|(p, _)| *p).collect(),
            Outline::Circle(c, r) => {
                vec![Point2::new(c.x - r, c.y - r), Point2::new(c.x + r, c.y + r)]
            }
        }
    }

    fn flatten(self, tol: f64) -> Result<Option<DrawnRing>, DomainError> {
        let mut ring = RingBuilder::default();
        match &self.outline {
            Outline::Circle(c, r) => {
                if !(r.is_finite() && *r > 0.0) {
                    return Err(parse_error(format!(
                        "{} has radius {r}; a circle needs a positive one",
                        self.name
                    )));
                }
                let start = Point2::new(c.x + r, c.y);
                ring.push(start);
                ring.arc(*c, *r, 0.0, std::f64::consts::TAU, start, tol);
            }
            Outline::Polyline(v) => {
                for (i, &(p, bulge)) in v.iter().enumerate() {
                    if !bulge.is_finite() {
                        return Err(parse_error(format!(
                            "{}: vertex {i} has bulge {bulge}",
                            self.name
                        )));
                    }
                    ring.push(p);
                    let q = v[(i + 1) % v.len()].0;
                    if bulge != 0.0 && p != q {
                        bulge_arc(&mut ring, p, q, bulge, tol);
                    }
                }
            }
        }
        let mirror = |p: Point2| Point2::new(0.0 - p.x, p.y);
        Ok(ring.finish().map(|points| DrawnRing {
            points: if self.mirrored {
                points.into_iter().map(mirror).collect()
            } else {
                points
            },
            name: self.name,
        }))
    }
}

/// The arc from `p` to `q` with bulge `b = tan(θ/4)`: its centre is off the chord's
/// midpoint by `(1 - b²) / (4 b)` times the chord turned left, and its radius is
/// `|pq| (1 + b²) / (4 |b|)`.
fn bulge_arc(ring: &mut RingBuilder, p: Point2, q: Point2, b: f64, tol: f64) {
    let (dx, dy) = (q.x - p.x, q.y - p.y);
    let k = (1.0 - b * b) / (4.0 * b);
    let center = Point2::new((p.x + q.x) / 2.0 - k * dy, (p.y + q.y) / 2.0 + k * dx);
    let r = dx.hypot(dy) * (1.0 + b * b) / (4.0 * b.abs());
    let start = (p.y - center.y).atan2(p.x - center.x);
    ring.arc(center, r, start, 4.0 * b.atan(), q, tol);
}
