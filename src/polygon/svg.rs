//! SVG drawings, read with `usvg`: every shape of the rendered document is a set of
//! closed rings, and the rings make the domain as [`super::drawing`] says.
//!
//! - **Shapes**: `path`, `rect` (rounded too), `circle`, `ellipse`, `polygon`,
//!   `polyline`, `line`, and `use` of them. Each subpath is a ring, closed even without
//!   `Z` (as a fill closes it); subpaths with fewer than 3 distinct points enclose
//!   nothing and are dropped. Fill and stroke do not matter: an outline drawn with
//!   `fill="none"` counts. Hidden elements (`display="none"`, as Inkscape hides a
//!   layer), `defs`, clip paths, masks, text and images are not part of the shape.
//! - **Transforms** of nested groups and elements (`translate`, `scale`, `rotate`,
//!   `skewX`, `matrix`, ...) are applied.
//! - **Units**: the domain is in the user units of the root `<svg>`, the coordinates of
//!   its `viewBox` (millimetres in an Inkscape document set in mm); lengths with units
//!   (`mm`, `in`, `pt`, ...) convert to user units at 96 px per inch, as SVG defines.
//! - **y axis**: SVG's points down, so `(x, y)` in user units becomes `(x, -y)`: the
//!   shape is not mirrored.
//! - **Curves** (Béziers; arcs, circles and ellipses, which `usvg` turns into cubic
//!   Béziers within about 3·10⁻⁴ of their radius) are flattened to within
//!   [`super::CURVE_TOLERANCE`] of the drawing's size.
//! - **Precision**: `usvg` stores coordinates and transforms in `f32` (about 7
//!   significant digits). Integers up to 2²⁴ and short binary fractions pass exactly,
//!   `0.1` becomes `0.100000001…`; a `viewBox` scale (mm documents) rounds to `f32`
//!   once more. The exact predicates then work on these values as given.
//! - **Strictness**: `usvg`, like a browser, renders what it can of bad data (path data
//!   up to the first error, an unparsable length as 0). So every `d`, `points`,
//!   `transform`, `viewBox` and shape length is first parsed here, and the first bad
//!   one is a [`DomainError::Parse`] with its line and column, as are XML errors.
//!   Negative sizes are errors too.

use std::borrow::Cow;
use std::str::FromStr;

use usvg::roxmltree;

use super::drawing::{domain_from_rings, tolerance_for, DrawnRing, RingBuilder};
use super::error::{DomainError, TextPosition};
use super::format::ShapeFormat;
use super::Domain;
use crate::predicates::Point2;

const SVG_NS: &str = "http://www.w3.org/2000/svg";

impl Domain {
    /// Reads an SVG drawing: its closed shapes, transformed to the root's user units,
    /// with y negated (see the module docs of [`super`] and above).
    ///
    /// # Errors
    /// [`DomainError::Parse`] with line and column for bad XML or attribute values,
    /// [`DomainError::SeveralOuterRings`] when no shape encloses the others, or a
    /// validation error of [`Domain::new`] in a [`DomainError::InDrawing`] naming the
    /// shapes.
    pub fn from_svg(text: &str) -> Result<Domain, DomainError> {
        let options = roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        };
        let doc = roxmltree::Document::parse_with_options(text, options).map_err(|e| {
            let p = e.pos();
            DomainError::parse(
                ShapeFormat::Svg,
                Some(TextPosition {
                    line: p.row as usize,
                    column: p.col as usize,
                }),
                xml_message(&e),
            )
        })?;
        let root = doc.root_element();
        if root.tag_name().name() != "svg" {
            return Err(error_at(
                text,
                root.range().start,
                format!(
                    "the root element is <{}>, not <svg>",
                    root.tag_name().name()
                ),
            ));
        }
        check_attributes(&doc, text)?;
        let text = with_svg_namespace(text, &root);
        // Only geometry matters: no image files are opened.
        let opt = usvg::Options {
            image_href_resolver: usvg::ImageHrefResolver {
                resolve_data: Box::new(|_, _, _| None),
                resolve_string: Box::new(|_, _| None),
            },
            ..Default::default()
        };
        let tree = usvg::Tree::from_str(&text, &opt).map_err(|e| {
            DomainError::parse(ShapeFormat::Svg, None, format!("usvg refused it: {e}"))
        })?;
        let to_domain = Affine::flip_y().after(&user_from_canvas(&root, tree.size()));
        let mut shapes = Vec::new();
        collect_paths(tree.root(), &mut shapes);
        let outlines: Vec<(String, Vec<Segment>)> = shapes
            .iter()
            .map(|p| {
                let t = to_domain.after(&Affine::from(p.abs_transform()));
                (shape_name(p), segments(p.data(), &t))
            })
            .collect();
        let tol = tolerance_for(outlines.iter().flat_map(|(_, s)| s.iter().flat_map(points)));
        let mut rings = Vec::new();
        for (name, segs) in &outlines {
            flatten(name, segs, tol, &mut rings);
        }
        domain_from_rings(ShapeFormat::Svg, rings)
    }
}

fn xml_message(e: &roxmltree::Error) -> String {
    // roxmltree's messages end with "at 3:5", which our position already says.
    let s = e.to_string();
    match s.rfind(" at ") {
        Some(i) => s[..i].to_string(),
        None => s,
    }
}

fn error_at(text: &str, offset: usize, message: impl Into<String>) -> DomainError {
    DomainError::parse(
        ShapeFormat::Svg,
        Some(TextPosition::of_offset(text, offset)),
        message,
    )
}

/// A root `<svg>` without the SVG namespace (common in hand-written files) is given it,
/// since `usvg` reads only SVG-namespace elements.
fn with_svg_namespace<'t>(text: &'t str, root: &roxmltree::Node<'_, '_>) -> Cow<'t, str> {
    if root.tag_name().namespace().is_some() {
        return Cow::Borrowed(text);
    }
    let at = root.range().start + "<svg".len();
    let mut s = String::with_capacity(text.len() + 40);
    s.push_str(&text[..at]);
    s.push_str(&format!(" xmlns=\"{SVG_NS}\""));
    s.push_str(&text[at..]);
    Cow::Owned(s)
}

/// Parses every attribute whose bad value `usvg` would quietly replace: the first bad
/// one is an error at its position.
fn check_attributes(doc: &roxmltree::Document<'_>, text: &str) -> Result<(), DomainError> {
    for node in doc.descendants().filter(|n| n.is_element()) {
        let ns = node.tag_name().namespace();
        if ns.is_some() && ns != Some(SVG_NS) {
            continue; // Inkscape's sodipodi:namedview and the like.
        }
        let tag = node.tag_name().name();
        for attr in node.attributes() {
            if attr.namespace().is_some() {
                continue;
            }
            let (name, value) = (attr.name(), attr.value());
            let problem = match (tag, name) {
                (_, "transform") => usvg_transform_problem(value),
                ("svg", "viewBox") => svgtypes::ViewBox::from_str(value)
                    .err()
                    .map(|e| Problem::from(e.to_string().as_str())),
                ("svg", "preserveAspectRatio") => parsed(svgtypes::AspectRatio::from_str(value)),
                ("path", "d") => path_problem(value),
                ("polygon" | "polyline", "points") => points_problem(value),
                ("svg" | "rect", "width" | "height")
                | ("rect" | "ellipse", "rx" | "ry")
                | ("circle", "r") => length_problem(value, true),
                ("rect", "x" | "y")
                | ("circle" | "ellipse", "cx" | "cy")
                | ("line", "x1" | "y1" | "x2" | "y2") => length_problem(value, false),
                _ => None,
            };
            if let Some(problem) = problem {
                let start = attr.range_value().start;
                // svgtypes counts characters from 1 in the value as written; entities
                // or escapes in it would shift that, so then the value's start.
                let raw = &text[attr.range_value()];
                let at = match problem.at {
                    Some(k) if raw == value => {
                        start + value.char_indices().nth(k - 1).map_or(value.len(), |c| c.0)
                    }
                    _ => start,
                };
                return Err(error_at(
                    text,
                    at,
                    format!(
                        "<{tag}> attribute `{name}` = \"{value}\": {}",
                        problem.message
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// What is wrong with an attribute value, and where in it (a 1-based character
/// position, as svgtypes counts).
struct Problem {
    message: String,
    at: Option<usize>,
}

impl From<svgtypes::Error> for Problem {
    fn from(e: svgtypes::Error) -> Problem {
        use svgtypes::Error::*;
        let at = match &e {
            UnexpectedData(k) | InvalidNumber(k) | InvalidChar(_, k) | InvalidString(_, k) => {
                Some(*k)
            }
            _ => None,
        };
        let message = e.to_string();
        // The position goes into the line and column instead.
        let message = match message.rfind(" at position ") {
            Some(i) if at.is_some() => message[..i].to_string(),
            _ => message,
        };
        Problem { message, at }
    }
}

impl From<&str> for Problem {
    fn from(message: &str) -> Problem {
        Problem {
            message: message.to_string(),
            at: None,
        }
    }
}

fn parsed<T, E: Into<Problem>>(r: Result<T, E>) -> Option<Problem> {
    r.err().map(Into::into)
}

fn usvg_transform_problem(value: &str) -> Option<Problem> {
    svgtypes::TransformListParser::from(value).find_map(parsed)
}

fn path_problem(value: &str) -> Option<Problem> {
    if !value.trim_start().is_empty() && !value.trim_start().starts_with(['M', 'm']) {
        return Some("path data must start with M or m".into());
    }
    if let Some(p) = svgtypes::PathParser::from(value).find_map(parsed) {
        return Some(p);
    }
    // Absolute coordinates (relative ones summed) must fit usvg's f32.
    use svgtypes::SimplePathSegment as S;
    let too_big = svgtypes::SimplifyingPathParser::from(value)
        .flatten()
        .any(|s| match s {
            S::MoveTo { x, y } | S::LineTo { x, y } => !fits_f32(&[x, y]),
            S::Quadratic { x1, y1, x, y } => !fits_f32(&[x1, y1, x, y]),
            S::CurveTo {
                x1,
                y1,
                x2,
                y2,
                x,
                y,
            } => !fits_f32(&[x1, y1, x2, y2, x, y]),
            S::ClosePath => false,
        });
    too_big.then(|| F32_RANGE.into())
}

const F32_RANGE: &str = "a coordinate beyond the f32 range (3.4e38) that usvg works in";

fn fits_f32(values: &[f64]) -> bool {
    values.iter().all(|v| v.abs() <= f64::from(f32::MAX))
}

fn points_problem(value: &str) -> Option<Problem> {
    let mut count = 0;
    for n in svgtypes::NumberListParser::from(value) {
        match n {
            Err(e) => return Some(e.into()),
            Ok(v) if !fits_f32(&[v]) => return Some(F32_RANGE.into()),
            Ok(_) => count += 1,
        }
    }
    (count % 2 == 1).then(|| Problem {
        message: format!("{count} numbers, but points come in x, y pairs"),
        at: None,
    })
}

fn length_problem(value: &str, size: bool) -> Option<Problem> {
    if size && value.trim() == "auto" {
        return None;
    }
    match svgtypes::Length::from_str(value) {
        Err(e) => Some(e.into()),
        Ok(l) if !fits_f32(&[l.number]) => Some(F32_RANGE.into()),
        Ok(l) if size && l.number < 0.0 => Some("a size cannot be negative".into()),
        Ok(_) => None,
    }
}

/// An affine map `(x, y) -> (a x + c y + e, b x + d y + f)`, in f64.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Affine([f64; 6]);

impl From<usvg::Transform> for Affine {
    fn from(t: usvg::Transform) -> Self {
        let f = |v: f32| f64::from(v);
        Affine([f(t.sx), f(t.ky), f(t.kx), f(t.sy), f(t.tx), f(t.ty)])
    }
}

impl Affine {
    fn scale_translate(sx: f64, sy: f64, tx: f64, ty: f64) -> Affine {
        Affine([sx, 0.0, 0.0, sy, tx, ty])
    }

    fn flip_y() -> Affine {
        Affine::scale_translate(1.0, -1.0, 0.0, 0.0)
    }

    /// `self` after `first`: `p -> self(first(p))`.
    fn after(&self, first: &Affine) -> Affine {
        let [a, b, c, d, e, f] = self.0;
        let [a2, b2, c2, d2, e2, f2] = first.0;
        Affine([
            a * a2 + c * b2,
            b * a2 + d * b2,
            a * c2 + c * d2,
            b * c2 + d * d2,
            a * e2 + c * f2 + e,
            b * e2 + d * f2 + f,
        ])
    }

    fn apply(&self, x: f32, y: f32) -> Point2 {
        let [a, b, c, d, e, f] = self.0;
        let (x, y) = (f64::from(x), f64::from(y));
        // `0.0 +` turns a negative zero (from the y flip) into a positive one.
        Point2::new(0.0 + (a * x + c * y + e), 0.0 + (b * x + d * y + f))
    }
}

/// The inverse of the map `usvg` puts on the root, from the `viewBox` to the canvas
/// of size `size` (SVG's viewBox and preserveAspectRatio rules): canvas to user units.
fn user_from_canvas(root: &roxmltree::Node<'_, '_>, size: usvg::Size) -> Affine {
    let Some(vb) = root
        .attribute("viewBox")
        .and_then(|v| svgtypes::ViewBox::from_str(v).ok())
    else {
        return Affine::scale_translate(1.0, 1.0, 0.0, 0.0);
    };
    let aspect = root
        .attribute("preserveAspectRatio")
        .and_then(|v| svgtypes::AspectRatio::from_str(v).ok())
        .unwrap_or(svgtypes::AspectRatio {
            defer: false,
            align: svgtypes::Align::XMidYMid,
            slice: false,
        });
    let (w, h) = (f64::from(size.width()), f64::from(size.height()));
    let (mut sx, mut sy) = (w / vb.w, h / vb.h);
    let (mut fx, mut fy) = (0.0, 0.0);
    use svgtypes::Align::*;
    if aspect.align != None {
        let s = if aspect.slice { sx.max(sy) } else { sx.min(sy) };
        (sx, sy) = (s, s);
        fx = match aspect.align {
            XMidYMin | XMidYMid | XMidYMax => 0.5,
            XMaxYMin | XMaxYMid | XMaxYMax => 1.0,
            _ => 0.0,
        };
        fy = match aspect.align {
            XMinYMid | XMidYMid | XMaxYMid => 0.5,
            XMinYMax | XMidYMax | XMaxYMax => 1.0,
            _ => 0.0,
        };
    }
    // canvas = s * user + t, t = -s * vb.origin + f * (canvas size - s * vb size).
    let tx = -vb.x * sx + fx * (w - vb.w * sx);
    let ty = -vb.y * sy + fy * (h - vb.h * sy);
    Affine::scale_translate(1.0 / sx, 1.0 / sy, -tx / sx, -ty / sy)
}

fn collect_paths<'a>(group: &'a usvg::Group, out: &mut Vec<&'a usvg::Path>) {
    for node in group.children() {
        match node {
            usvg::Node::Group(g) => collect_paths(g, out),
            usvg::Node::Path(p) => out.push(p),
            usvg::Node::Image(_) | usvg::Node::Text(_) => {}
        }
    }
}

fn shape_name(p: &usvg::Path) -> String {
    if p.id().is_empty() {
        "an SVG shape without id".to_string()
    } else {
        format!("SVG shape `{}`", p.id())
    }
}

/// A path segment in domain coordinates.
enum Segment {
    Move(Point2),
    Line(Point2),
    Quad(Point2, Point2),
    Cubic(Point2, Point2, Point2),
    Close,
}

fn segments(path: &usvg::tiny_skia_path::Path, t: &Affine) -> Vec<Segment> {
    use usvg::tiny_skia_path::PathSegment as S;
    let p = |q: usvg::tiny_skia_path::Point| t.apply(q.x, q.y);
    path.segments()
        .map(|s| match s {
            S::MoveTo(a) => Segment::Move(p(a)),
            S::LineTo(a) => Segment::Line(p(a)),
            S::QuadTo(a, b) => Segment::Quad(p(a), p(b)),
            S::CubicTo(a, b, c) => Segment::Cubic(p(a), p(b), p(c)),
            S::Close => Segment::Close,
        })
        .collect()
}

fn points(s: &Segment) -> Vec<Point2> {
    match *s {
        Segment::Move(a) | Segment::Line(a) => vec![a],
        Segment::Quad(a, b) => vec![a, b],
        Segment::Cubic(a, b, c) => vec![a, b, c],
        Segment::Close => vec![],
    }
}

/// The subpaths of one shape as rings, named after the shape (and the subpath when it
/// has several).
fn flatten(name: &str, segs: &[Segment], tol: f64, out: &mut Vec<DrawnRing>) {
    let mut subpaths: Vec<Vec<Point2>> = Vec::new();
    let mut ring = RingBuilder::default();
    let mut start = None;
    for s in segs {
        match *s {
            Segment::Move(a) => {
                subpaths.extend(std::mem::take(&mut ring).finish());
                ring.push(a);
                start = Some(a);
            }
            Segment::Line(a) => ring.push(a),
            Segment::Quad(a, b) => ring.quadratic(a, b, tol),
            Segment::Cubic(a, b, c) => ring.cubic(a, b, c, tol),
            Segment::Close => {
                subpaths.extend(std::mem::take(&mut ring).finish());
                // Drawing on after Z starts where the subpath began.
                if let Some(a) = start {
                    ring.push(a);
                }
            }
        }
    }
    subpaths.extend(ring.finish());
    let several = subpaths.len() > 1;
    for (k, points) in subpaths.into_iter().enumerate() {
        let name = if several {
            format!("{name}, subpath {}", k + 1)
        } else {
            name.to_string()
        };
        out.push(DrawnRing { points, name });
    }
}
