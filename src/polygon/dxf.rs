//! DXF drawings, read with the `dxf` crate (ASCII and binary DXF).
//!
//! - **Entities read** (in model space, and in blocks placed there): `LWPOLYLINE`, 2D
//!   `POLYLINE` (with bulges), `CIRCLE`, `LINE`, `ARC`, `SPLINE`, `ELLIPSE` and
//!   `INSERT`. Closed ones (a closed polyline or one whose last vertex is its first, a
//!   circle, a full arc or ellipse) are rings; open ones are pieces that are chained
//!   into rings. The rings make the domain as [`super::drawing`] says. Not read: text,
//!   dimensions, hatches, points, 3D entities, and anything in paper space.
//! - **Chaining**: piece ends closer than [`DXF_JOIN_TOLERANCE`] times the drawing's size
//!   (its bounding box diagonal) are one joint; a joint's pieces are joined, keeping the
//!   end of the piece reached first. This is input cleaning, not a topological decision:
//!   the rings that come out are validated exactly by [`Domain::new`]. Every joint must
//!   have exactly two ends. An end that meets no other is an open outline, and three or
//!   more ends at a point are a branch: both are a [`DomainError::Parse`] naming the
//!   entities (handle, layer, line) and the point. So a stray `LINE` (a centreline, a
//!   construction line) is an error too, never dropped silently: delete it or move it
//!   out of model space. Pieces whose points all lie within the join tolerance of their
//!   start (a zero-length line) are left out.
//! - **Curves**: bulges (group 42, `tan(θ/4)` of the arc's included angle, positive
//!   counterclockwise), circles and arcs (angles in degrees, counterclockwise) are
//!   flattened into chords whose sagitta is at most [`super::CURVE_TOLERANCE`] times
//!   the drawing's size; ellipses by equal parameter steps fine enough for the circle of
//!   their major radius (an ellipse is that circle shrunk along one axis, so its chords
//!   are no farther out). Splines are evaluated as NURBS from their control points,
//!   knots and weights by de Boor's algorithm over the knots' valid range `[u_p,
//!   u_n]`; each knot span is split in at least 4 pieces and halved until the curve at
//!   1/4, 1/2 and 3/4 of every piece is within half the tolerance of its chord (a test
//!   at those points, not a proof for every curve). A spline with no control points is
//!   the polyline through its fit points (not the curve CAD fits through them). A
//!   spline whose ends meet is a ring by itself; flag 70 "closed" is not needed. Chord
//!   ends are points of the curve (float constructions); a polyline's vertices and a
//!   line's ends are kept as given.
//! - **Blocks**: an `INSERT` places its block's entities by `location + R(rotation)
//!   S(x scale, y scale) (p - base point)`, with `MINSERT` columns and rows; nested
//!   blocks are followed up to 16 deep, deeper (or a block placing itself) is an error,
//!   as is an unknown block or a zero scale. Names of placed entities say which
//!   `INSERT` placed them.
//! - **Units**: the drawing's own (`$INSUNITS` is not applied); y points up, as in DXF.
//! - **Strictness**: the dxf crate stops reading entities at the first one it cannot
//!   parse and keeps the drawing so far. So an ASCII file's group codes and numbers
//!   are checked first, and the entities of the kinds above it lists (in ENTITIES, in
//!   model space, and in BLOCKS) are counted against those read: a bad code or number,
//!   or a shortfall, is a [`DomainError::Parse`] with its line. (Binary DXF gets only
//!   the crate's own checks, and its entities' names have no line.)
//! - Entities must lie in the XY plane: an extrusion direction `(0, 0, -1)` mirrors x
//!   (the arbitrary axis rule; polylines, circles, arcs and inserts are in their
//!   object coordinates, lines and splines in world ones, an ellipse's minor axis is
//!   the normal cross its major one), any other than `±z` is an error.

use super::drawing::{
    arc_pieces, domain_from_rings, tolerance_for, DrawnRing, RingBuilder, CURVE_TOLERANCE,
};
use super::error::{DomainError, TextPosition};
use super::format::ShapeFormat;
use super::Domain;
use crate::predicates::Point2;

impl Domain {
    /// Reads a DXF drawing (text or binary): its closed outlines, chained pieces and
    /// blocks placed in model space.
    ///
    /// # Errors
    /// [`DomainError::Parse`] for a malformed file (with the `dxf` crate's message),
    /// pieces that do not close into loops or meet three at a point, a bad bulge,
    /// radius, spline or block reference; [`DomainError::SeveralOuterRings`] when no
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
        let model: Vec<&::dxf::entities::Entity> = drawing
            .entities()
            .filter(|e| !e.common.is_in_paper_space)
            .collect();
        // The dxf crate ends an entity list at the first entity it cannot parse and
        // keeps the drawing so far: a shorter list than the file's is that error.
        let blocks: Vec<&::dxf::Block> = drawing.blocks().collect();
        let mut block_lines = Vec::new();
        if let Some(scan) = &expected {
            let read = model.iter().filter(|e| kind_of(e).is_some()).count();
            if let Some(&(kind, line)) = scan.model.get(read) {
                return Err(unread(kind, line));
            }
            let mut k = 0;
            for b in &blocks {
                let mut lines = Vec::new();
                for e in &b.entities {
                    lines.push(kind_of(e).and_then(|_| {
                        k += 1;
                        scan.blocks.get(k - 1).map(|x| x.1)
                    }));
                }
                block_lines.push(lines);
            }
            if let Some(&(kind, line)) = scan.blocks.get(k) {
                return Err(unread(kind, line));
            }
        }
        let model_lines: Vec<Option<usize>> = {
            let mut k = 0;
            model
                .iter()
                .map(|e| {
                    kind_of(e).and_then(|_| {
                        k += 1;
                        expected
                            .as_ref()
                            .and_then(|s| s.model.get(k - 1).map(|x| x.1))
                    })
                })
                .collect()
        };
        let reader = Reader {
            blocks: &blocks,
            block_lines: &block_lines,
        };
        let mut shapes = Vec::new();
        for (e, line) in model.iter().zip(&model_lines) {
            reader.collect(e, *line, Affine::IDENTITY, "", 0, &mut shapes)?;
        }
        let tol = tolerance_for(shapes.iter().flat_map(Shape::extent));
        let join = tol * (DXF_JOIN_TOLERANCE / CURVE_TOLERANCE);
        let mut rings = Vec::new();
        let mut pieces = Vec::new();
        for s in shapes {
            match s.flatten(tol)? {
                Flat::Ring(r) => rings.push(r),
                Flat::Piece(p) => pieces.push(p),
                Flat::Nothing => {}
            }
        }
        rings.extend(chain(pieces, join)?);
        domain_from_rings(ShapeFormat::Dxf, rings)
    }
}

/// How close two piece ends must be to be joined, as a fraction of the drawing's size
/// (the diagonal of its bounding box). CAD files leave gaps of about 1e-9 to 1e-6 of
/// the drawing's size between entities that the drafter meant to meet; ends closer
/// than this are one joint. This cleans the input only: the rings that come out are
/// validated exactly by [`Domain::new`].
pub const DXF_JOIN_TOLERANCE: f64 = 1e-6;

/// Nested blocks deeper than this are an error (it also stops a block that places
/// itself).
const MAX_BLOCK_DEPTH: usize = 16;

fn unread(kind: &str, line: usize) -> DomainError {
    DomainError::parse(
        ShapeFormat::Dxf,
        Some(TextPosition { line, column: 1 }),
        format!("this {kind} (or an entity before it) could not be read"),
    )
}

fn kind_of(e: &::dxf::entities::Entity) -> Option<&'static str> {
    use ::dxf::entities::EntityType as T;
    Some(match e.specific {
        T::LwPolyline(_) => "LWPOLYLINE",
        T::Polyline(_) => "POLYLINE",
        T::Circle(_) => "CIRCLE",
        T::Line(_) => "LINE",
        T::Arc(_) => "ARC",
        T::Spline(_) => "SPLINE",
        T::Ellipse(_) => "ELLIPSE",
        T::Insert(_) => "INSERT",
        _ => return None,
    })
}

/// A plane affine map `(x, y) -> (a x + b y + c, d x + e y + f)`.
#[derive(Clone, Copy, Debug)]
struct Affine([f64; 6]);

impl Affine {
    const IDENTITY: Affine = Affine([1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    /// The arbitrary axis rule for extrusion `(0, 0, -1)`: x is mirrored.
    const MIRROR_X: Affine = Affine([-1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);

    fn apply(&self, p: Point2) -> Point2 {
        let [a, b, c, d, e, f] = self.0;
        Point2::new(a * p.x + b * p.y + c, d * p.x + e * p.y + f)
    }

    /// `outer` after `self`.
    fn then(&self, outer: &Affine) -> Affine {
        let [a, b, c, d, e, f] = self.0;
        let [p, q, r, s, t, u] = outer.0;
        Affine([
            p * a + q * d,
            p * b + q * e,
            p * c + q * f + r,
            s * a + t * d,
            s * b + t * e,
            s * c + t * f + u,
        ])
    }

    /// An upper bound of how much the map stretches a length (the Frobenius norm).
    fn stretch(&self) -> f64 {
        let [a, b, _, d, e, _] = self.0;
        (a * a + b * b + d * d + e * e).sqrt()
    }
}

/// The model-space entities and the blocks they place.
struct Reader<'a> {
    blocks: &'a [&'a ::dxf::Block],
    block_lines: &'a [Vec<Option<usize>>],
}

impl Reader<'_> {
    /// Adds the shapes of `e` (mapped by `to_world`) to `out`; an INSERT adds its
    /// block's, `depth` blocks deep. `path` says which INSERTs placed it.
    fn collect(
        &self,
        e: &::dxf::entities::Entity,
        line: Option<usize>,
        to_world: Affine,
        path: &str,
        depth: usize,
        out: &mut Vec<Shape>,
    ) -> Result<(), DomainError> {
        let ::dxf::entities::EntityType::Insert(ins) = &e.specific else {
            if let Some(mut shape) = shape_of(e, line)? {
                shape.name.push_str(path);
                shape.to_world = shape.to_world.then(&to_world);
                out.push(shape);
            }
            return Ok(());
        };
        let name = format!("{}{path}", entity_name(e, "INSERT", line));
        if depth >= MAX_BLOCK_DEPTH {
            return Err(parse_error(format!(
                "{name} nests blocks more than {MAX_BLOCK_DEPTH} deep (a block that \
                 places itself?)"
            )));
        }
        let Some(k) = self.blocks.iter().position(|b| b.name == ins.name) else {
            return Err(parse_error(format!(
                "{name} places block `{}`, which the drawing does not define",
                ins.name
            )));
        };
        let block = self.blocks[k];
        let (sx, sy) = (ins.x_scale_factor, ins.y_scale_factor);
        let rot = ins.rotation.to_radians();
        let ok = |v: f64| v.is_finite() && v != 0.0;
        if !(ok(sx) && ok(sy) && rot.is_finite()) {
            return Err(parse_error(format!(
                "{name} has scale ({sx}, {sy}) and rotation {}; scales must be finite and \
                 non-zero",
                ins.rotation
            )));
        }
        let mirror = plane_mirror(&ins.extrusion_direction, &name)?;
        let (cos, sin) = (rot.cos(), rot.sin());
        let base = &block.base_point;
        let (cols, rows) = (ins.column_count.max(1), ins.row_count.max(1));
        if i32::from(cols) * i32::from(rows) > 10_000 || out.len() > 1_000_000 {
            return Err(parse_error(format!(
                "{name} places its block {cols} x {rows} times, or the drawing has more                  than 10^6 entities placed: too many to read"
            )));
        }
        for col in 0..cols {
            for row in 0..rows {
                // Block point p: loc + R (S (p - base) + spacing offset).
                let (ox, oy) = (
                    f64::from(col) * ins.column_spacing,
                    f64::from(row) * ins.row_spacing,
                );
                let place = Affine([
                    cos * sx,
                    -sin * sy,
                    ins.location.x + cos * (ox - sx * base.x) - sin * (oy - sy * base.y),
                    sin * sx,
                    cos * sy,
                    ins.location.y + sin * (ox - sx * base.x) + cos * (oy - sy * base.y),
                ]);
                let place = if mirror {
                    place.then(&Affine::MIRROR_X)
                } else {
                    place
                };
                let to_world = place.then(&to_world);
                let inner = format!(" in block `{}` placed by {name}", block.name);
                for (i, be) in block.entities.iter().enumerate() {
                    let line = self
                        .block_lines
                        .get(k)
                        .and_then(|l| l.get(i).copied().flatten());
                    self.collect(be, line, to_world, &inner, depth + 1, out)?;
                }
            }
        }
        Ok(())
    }
}

/// The entity types read (in model space and in blocks).
const READ_KINDS: [&str; 8] = [
    "LWPOLYLINE",
    "POLYLINE",
    "CIRCLE",
    "LINE",
    "ARC",
    "SPLINE",
    "ELLIPSE",
    "INSERT",
];

/// The entities of [`READ_KINDS`] an ASCII file lists, with their lines: those of the
/// ENTITIES section in model space, and those of the BLOCKS section.
struct Scan {
    model: Vec<(&'static str, usize)>,
    blocks: Vec<(&'static str, usize)>,
}

/// Checks the group codes and numbers of an ASCII DXF and lists the entities of
/// [`READ_KINDS`] with their lines, for comparing with what the dxf crate read. Codes
/// and values alternate line by line.
fn scan_ascii(text: &str) -> Result<Scan, DomainError> {
    let at = |line: usize, message: String| {
        DomainError::parse(
            ShapeFormat::Dxf,
            Some(TextPosition { line, column: 1 }),
            message,
        )
    };
    let mut found = Scan {
        model: Vec::new(),
        blocks: Vec::new(),
    };
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim()));
    let (mut section, mut after_section) = (String::new(), false);
    // The entity being scanned: its kind, line, whether it is in paper space, and
    // whether it is in a block.
    let mut current: Option<(&'static str, usize, bool, bool)> = None;
    let mut finish = |current: Option<(&'static str, usize, bool, bool)>| match current {
        Some((kind, line, false, false)) => found.model.push((kind, line)),
        Some((kind, line, _, true)) => found.blocks.push((kind, line)),
        _ => {}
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
                if section == "ENTITIES" || section == "BLOCKS" {
                    let in_block = section == "BLOCKS";
                    current = READ_KINDS
                        .iter()
                        .find(|k| **k == value)
                        .map(|k| (*k, line, false, in_block));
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

/// An outline in the entity's own coordinates.
enum Outline {
    /// Vertices with bulges; closed or open.
    Polyline(Vec<(Point2, f64)>, bool),
    Circle(Point2, f64),
    Line(Point2, Point2),
    /// Centre, radius, start and end angles in degrees, counterclockwise.
    Arc(Point2, f64, f64, f64),
    /// Centre, major and minor semi-axes, start and end parameters in radians.
    Ellipse(Point2, Point2, Point2, f64, f64),
    Spline(Spline),
}

struct Spline {
    degree: usize,
    knots: Vec<f64>,
    control: Vec<Point2>,
    weights: Vec<f64>,
    fit: Vec<Point2>,
}

struct Shape {
    name: String,
    outline: Outline,
    /// From the entity's coordinates (its OCS, its block's) to the drawing's.
    to_world: Affine,
}

/// What a shape flattens to: a closed ring, an open piece for the chains, or nothing
/// (a degenerate one).
enum Flat {
    Ring(DrawnRing),
    Piece(DrawnRing),
    Nothing,
}

fn entity_name(e: &::dxf::entities::Entity, kind: &str, line: Option<usize>) -> String {
    let at = line.map(|l| format!(", line {l}")).unwrap_or_default();
    format!(
        "DXF {kind} (handle {:X}, layer `{}`{at})",
        e.common.handle.0, e.common.layer
    )
}

/// Whether the extrusion direction mirrors x (`-z`); any other than `±z` is an error.
fn plane_mirror(normal: &::dxf::Vector, name: &str) -> Result<bool, DomainError> {
    match (normal.x, normal.y, normal.z) {
        (x, y, z) if x == 0.0 && y == 0.0 && z > 0.0 => Ok(false),
        (x, y, z) if x == 0.0 && y == 0.0 && z < 0.0 => Ok(true),
        (x, y, z) => Err(parse_error(format!(
            "{name} lies in a plane with normal ({x}, {y}, {z}); only entities in the \
             XY plane are read"
        ))),
    }
}

fn shape_of(
    e: &::dxf::entities::Entity,
    line: Option<usize>,
) -> Result<Option<Shape>, DomainError> {
    use ::dxf::entities::EntityType;
    let Some(kind) = kind_of(e) else {
        return Ok(None);
    };
    let name = entity_name(e, kind, line);
    let pt = |p: &::dxf::Point| Point2::new(p.x, p.y);
    // Polylines, circles and arcs are in their OCS; lines, splines and ellipses in
    // world coordinates.
    let (outline, normal) = match &e.specific {
        EntityType::LwPolyline(p) => {
            let v = p
                .vertices
                .iter()
                .map(|v| (Point2::new(v.x, v.y), v.bulge))
                .collect();
            (
                Outline::Polyline(v, p.is_closed()),
                Some(&p.extrusion_direction),
            )
        }
        EntityType::Polyline(p) => {
            if p.is_3d_polyline() || p.is_3d_polygon_mesh() || p.is_polyface_mesh() {
                return Err(parse_error(format!(
                    "{name} is a 3D polyline or mesh; only 2D polylines are read"
                )));
            }
            let v = p.vertices().map(|v| (pt(&v.location), v.bulge)).collect();
            (Outline::Polyline(v, p.is_closed()), Some(&p.normal))
        }
        EntityType::Circle(c) => (Outline::Circle(pt(&c.center), c.radius), Some(&c.normal)),
        EntityType::Arc(a) => (
            Outline::Arc(pt(&a.center), a.radius, a.start_angle, a.end_angle),
            Some(&a.normal),
        ),
        EntityType::Line(l) => (Outline::Line(pt(&l.p1), pt(&l.p2)), None),
        EntityType::Ellipse(el) => {
            let m = Point2::new(el.major_axis.x, el.major_axis.y);
            // The minor axis is the normal cross the major one, times the ratio.
            let up = if plane_mirror(&el.normal, &name)? {
                -1.0
            } else {
                1.0
            };
            let k = el.minor_axis_ratio * up;
            let minor = Point2::new(-k * m.y, k * m.x);
            let (t0, t1) = (el.start_parameter, el.end_parameter);
            if !(el.minor_axis_ratio > 0.0 && el.minor_axis_ratio <= 1.0) {
                return Err(parse_error(format!(
                    "{name} has axis ratio {}; it must be in (0, 1]",
                    el.minor_axis_ratio
                )));
            }
            (Outline::Ellipse(pt(&el.center), m, minor, t0, t1), None)
        }
        EntityType::Spline(s) => {
            let spline = Spline {
                degree: usize::try_from(s.degree_of_curve).unwrap_or(0),
                knots: s.knot_values.clone(),
                control: s.control_points.iter().map(pt).collect(),
                weights: s.weight_values.clone(),
                fit: s.fit_points.iter().map(pt).collect(),
            };
            (Outline::Spline(spline), None)
        }
        _ => return Ok(None),
    };
    let mirrored = match normal {
        Some(n) => plane_mirror(n, &name)?,
        None => false,
    };
    Ok(Some(Shape {
        name,
        outline,
        to_world: if mirrored {
            Affine::MIRROR_X
        } else {
            Affine::IDENTITY
        },
    }))
}

impl Shape {
    /// Points that span the shape (for the drawing's size), in the drawing's
    /// coordinates.
    fn extent(&self) -> Vec<Point2> {
        let around = |c: Point2, r: f64| {
            vec![
                Point2::new(c.x - r, c.y - r),
                Point2::new(c.x + r, c.y - r),
                Point2::new(c.x - r, c.y + r),
                Point2::new(c.x + r, c.y + r),
            ]
        };
        let local = match &self.outline {
            Outline::Polyline(v, _) => v.iter().map(|(p, _)| *p).collect(),
            Outline::Circle(c, r) | Outline::Arc(c, r, _, _) => around(*c, *r),
            Outline::Line(p, q) => vec![*p, *q],
            Outline::Ellipse(c, m, n, _, _) => around(*c, m.x.hypot(m.y) + n.x.hypot(n.y)),
            Outline::Spline(s) => s.control.iter().chain(&s.fit).copied().collect(),
        };
        local.into_iter().map(|p| self.to_world.apply(p)).collect()
    }

    /// Flattens the shape within `tol` (in the drawing's coordinates).
    fn flatten(self, tol: f64) -> Result<Flat, DomainError> {
        let name = &self.name;
        let stretch = self.to_world.stretch();
        let tol = if stretch > 0.0 { tol / stretch } else { tol };
        let mut ring = RingBuilder::default();
        let closed = match &self.outline {
            Outline::Circle(c, r) => {
                if !(r.is_finite() && *r > 0.0) {
                    return Err(parse_error(format!(
                        "{name} has radius {r}; a circle needs a positive one"
                    )));
                }
                let start = Point2::new(c.x + r, c.y);
                ring.push(start);
                ring.arc(*c, *r, 0.0, std::f64::consts::TAU, start, tol);
                true
            }
            Outline::Arc(c, r, a0, a1) => {
                if !(r.is_finite() && *r > 0.0) {
                    return Err(parse_error(format!(
                        "{name} has radius {r}; an arc needs a positive one"
                    )));
                }
                // Counterclockwise from a0 to a1, in (0, 360] degrees.
                let mut sweep = (a1 - a0).rem_euclid(360.0);
                if sweep == 0.0 {
                    sweep = 360.0;
                }
                let (s, w) = (a0.to_radians(), sweep.to_radians());
                let at = |a: f64| Point2::new(c.x + r * a.cos(), c.y + r * a.sin());
                let (p, q) = (at(s), at(s + w));
                ring.push(p);
                ring.arc(*c, *r, s, w, if sweep == 360.0 { p } else { q }, tol);
                sweep == 360.0
            }
            Outline::Line(p, q) => {
                ring.push(*p);
                ring.push(*q);
                false
            }
            Outline::Ellipse(c, m, n, t0, t1) => {
                let mut sweep = (t1 - t0).rem_euclid(std::f64::consts::TAU);
                if sweep == 0.0 || (t1 - t0).abs() >= std::f64::consts::TAU {
                    sweep = std::f64::consts::TAU;
                }
                let at = |t: f64| {
                    let (cos, sin) = (t.cos(), t.sin());
                    Point2::new(c.x + m.x * cos + n.x * sin, c.y + m.y * cos + n.y * sin)
                };
                // The ellipse is the image of the circle of radius |m| by a map that
                // stretches no length (it shrinks the minor axis by the ratio): chords
                // of that circle within tol stay within tol.
                let pieces = arc_pieces(m.x.hypot(m.y), sweep, tol);
                for k in 0..=pieces {
                    ring.push(at(t0 + sweep * k as f64 / pieces as f64));
                }
                sweep == std::f64::consts::TAU
            }
            Outline::Polyline(v, closed) => {
                let ends_on_start = v.len() > 2 && v.first().map(|f| f.0) == v.last().map(|l| l.0);
                let closed = *closed || ends_on_start;
                let n = if ends_on_start {
                    v.len() - 1 // The closing vertex; its bulge belongs to no segment.
                } else {
                    v.len()
                };
                for (i, &(p, bulge)) in v[..n].iter().enumerate() {
                    if !bulge.is_finite() {
                        return Err(parse_error(format!("{name}: vertex {i} has bulge {bulge}")));
                    }
                    ring.push(p);
                    if !closed && i + 1 == n {
                        break;
                    }
                    let q = v[(i + 1) % n].0;
                    if bulge != 0.0 && p != q {
                        bulge_arc(&mut ring, p, q, bulge, tol);
                    }
                }
                closed
            }
            Outline::Spline(s) => {
                s.flatten(name, tol, &mut ring)?;
                false // Closed ones close as a chain of one piece.
            }
        };
        let points: Vec<Point2> = ring.0.iter().map(|&p| self.to_world.apply(p)).collect();
        let drawn = |points| DrawnRing {
            points,
            name: self.name.clone(),
        };
        if closed {
            let mut ring = RingBuilder::default();
            points.into_iter().for_each(|p| ring.push(p));
            Ok(ring
                .finish()
                .map_or(Flat::Nothing, |p| Flat::Ring(drawn(p))))
        } else if points.len() >= 2 {
            Ok(Flat::Piece(drawn(points)))
        } else {
            Ok(Flat::Nothing)
        }
    }
}

impl Spline {
    /// Appends the spline's polyline: the NURBS curve over its knots by de Boor's
    /// algorithm, each knot span split until the curve at 1/4, 1/2 and 3/4 of every
    /// piece is within `tol / 2` of its chord; or, without control points, the
    /// polyline through the fit points.
    fn flatten(&self, name: &str, tol: f64, ring: &mut RingBuilder) -> Result<(), DomainError> {
        let bad = |why: String| Err(parse_error(format!("{name}: {why}")));
        if self.control.is_empty() {
            if self.fit.len() < 2 {
                return bad("a spline needs control points or at least 2 fit points".into());
            }
            self.fit.iter().for_each(|&p| ring.push(p));
            return Ok(());
        }
        let (p, n) = (self.degree, self.control.len());
        if p == 0 || n <= p {
            return bad(format!(
                "degree {p} with {n} control points; a spline needs degree >= 1 and more \
                 control points than its degree"
            ));
        }
        if self.knots.len() != n + p + 1 {
            return bad(format!(
                "{} knots for {n} control points of degree {p}; it needs {}",
                self.knots.len(),
                n + p + 1
            ));
        }
        if self.knots.iter().any(|k| !k.is_finite()) || self.knots.windows(2).any(|w| w[1] < w[0]) {
            return bad("its knots must be finite and non-decreasing".into());
        }
        let weights = if self.weights.is_empty() || self.weights.iter().all(|&w| w == 1.0) {
            vec![1.0; n]
        } else if self.weights.len() == n && self.weights.iter().all(|w| w.is_finite() && *w > 0.0)
        {
            self.weights.clone()
        } else {
            return bad(format!(
                "{} weights for {n} control points; it needs one positive weight each",
                self.weights.len()
            ));
        };
        let eval = |t: f64, span: usize| -> Point2 {
            let mut d: Vec<[f64; 3]> = (0..=p)
                .map(|j| {
                    let (c, w) = (self.control[span - p + j], weights[span - p + j]);
                    [c.x * w, c.y * w, w]
                })
                .collect();
            for r in 1..=p {
                for j in (r..=p).rev() {
                    let (lo, hi) = (self.knots[j + span - p], self.knots[j + 1 + span - r]);
                    let a = if hi > lo { (t - lo) / (hi - lo) } else { 0.0 };
                    let prev = d[j - 1];
                    for (x, y) in d[j].iter_mut().zip(prev) {
                        *x = (1.0 - a) * y + a * *x;
                    }
                }
            }
            Point2::new(d[p][0] / d[p][2], d[p][1] / d[p][2])
        };
        let off = |a: Point2, b: Point2, m: Point2| {
            let (dx, dy) = (b.x - a.x, b.y - a.y);
            let len = dx.hypot(dy);
            if len > 0.0 {
                ((m.x - a.x) * dy - (m.y - a.y) * dx).abs() / len
            } else {
                (m.x - a.x).hypot(m.y - a.y)
            }
        };
        let mut first = true;
        for span in p..n {
            let (k0, k1) = (self.knots[span], self.knots[span + 1]);
            if k1 <= k0 {
                continue;
            }
            if first {
                ring.push(eval(k0, span));
                first = false;
            }
            // At least 4 pieces a span, split in halves down to 2^-20 of it.
            let mut stack: Vec<(f64, f64, u32)> = (0..4)
                .rev()
                .map(|i| {
                    let f = |i: f64| k0 + (k1 - k0) * i / 4.0;
                    (f(i as f64), f(i as f64 + 1.0), 2)
                })
                .collect();
            while let Some((a, b, depth)) = stack.pop() {
                let (pa, pb) = (eval(a, span), eval(b, span));
                let far = [0.25, 0.5, 0.75]
                    .iter()
                    .any(|f| off(pa, pb, eval(a + (b - a) * f, span)) > tol / 2.0);
                if far && depth < 20 {
                    let m = (a + b) / 2.0;
                    stack.push((m, b, depth + 1));
                    stack.push((a, m, depth + 1));
                } else {
                    ring.push(pb);
                }
            }
        }
        if first {
            return bad("its knots span no parameter interval".into());
        }
        Ok(())
    }
}

/// Joins open pieces whose ends are within `join` of each other into closed rings.
/// Every joint must have exactly two ends: an end alone is an open outline, three or
/// more are a branch; both are errors naming the pieces and the point. Pieces whose
/// points all lie within `join` of their start are degenerate and left out.
fn chain(pieces: Vec<DrawnRing>, join: f64) -> Result<Vec<DrawnRing>, DomainError> {
    let pieces: Vec<DrawnRing> = pieces
        .into_iter()
        .filter(|p| {
            let s = p.points[0];
            p.points.iter().any(|q| (q.x - s.x).hypot(q.y - s.y) > join)
        })
        .collect();
    let end = |e: usize| {
        let pts = &pieces[e / 2].points;
        if e % 2 == 0 {
            pts[0]
        } else {
            pts[pts.len() - 1]
        }
    };
    let ends = 2 * pieces.len();
    // Union-find over the ends, pairs found by a sweep in x.
    let mut parent: Vec<usize> = (0..ends).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut by_x: Vec<usize> = (0..ends).collect();
    by_x.sort_by(|&a, &b| end(a).x.total_cmp(&end(b).x));
    for (i, &a) in by_x.iter().enumerate() {
        for &b in &by_x[i + 1..] {
            let (pa, pb) = (end(a), end(b));
            if pb.x - pa.x > join {
                break;
            }
            if (pb.x - pa.x).hypot(pb.y - pa.y) <= join {
                let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
                parent[ra] = rb;
            }
        }
    }
    let roots: Vec<usize> = (0..ends).map(|e| root(&mut parent, e)).collect();
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); ends];
    for e in 0..ends {
        members[roots[e]].push(e);
    }
    let joint = |e: usize| &members[roots[e]];
    let at = |p: Point2| format!("({}, {})", p.x, p.y);
    for e in 0..ends {
        let m = joint(e);
        let p = end(e);
        if m.len() == 1 {
            let nearest = (0..ends)
                .filter(|&o| o != e)
                .map(|o| (end(o).x - p.x).hypot(end(o).y - p.y))
                .fold(f64::INFINITY, f64::min);
            let near = if nearest.is_finite() {
                format!("; the nearest other end is {nearest:e} away")
            } else {
                String::new()
            };
            return Err(parse_error(format!(
                "the outline is open: {} ends at {} and no other piece ends within the \
                 join tolerance {join:e} ({DXF_JOIN_TOLERANCE:e} of the drawing's size){near}",
                pieces[e / 2].name,
                at(p)
            )));
        }
        if m.len() > 2 {
            let names: Vec<&str> = m.iter().map(|&o| pieces[o / 2].name.as_str()).collect();
            return Err(parse_error(format!(
                "{} piece ends meet at {}: {}; an outline must be a simple loop, two \
                 pieces at each joint",
                m.len(),
                at(p),
                names.join(", ")
            )));
        }
    }
    let mut used = vec![false; pieces.len()];
    let mut rings = Vec::new();
    for first in 0..pieces.len() {
        if used[first] {
            continue;
        }
        used[first] = true;
        let start = 2 * first;
        let mut points = pieces[first].points.clone();
        let mut names = vec![pieces[first].name.as_str()];
        let mut cur = start + 1;
        loop {
            let m = joint(cur);
            if m.contains(&start) {
                break;
            }
            // Checked above: two ends at every joint.
            let Some(&other) = m.iter().find(|&&o| o != cur) else {
                break;
            };
            let next = other / 2;
            if used[next] {
                break; // Not reached: every joint has two ends.
            }
            used[next] = true;
            names.push(pieces[next].name.as_str());
            let pts = &pieces[next].points;
            if other % 2 == 0 {
                points.extend_from_slice(&pts[1..]);
            } else {
                points.extend(pts[..pts.len() - 1].iter().rev());
            }
            cur = other ^ 1;
        }
        points.pop(); // The end at the first point.
        let mut ring = RingBuilder::default();
        points.into_iter().for_each(|p| ring.push(p));
        let name = if names.len() == 1 {
            names[0].to_string()
        } else {
            format!(
                "the loop of {} DXF pieces from {} to {}",
                names.len(),
                names[0],
                names[names.len() - 1]
            )
        };
        if let Some(points) = ring.finish() {
            rings.push(DrawnRing { points, name });
        }
    }
    Ok(rings)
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
