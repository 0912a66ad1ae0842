//! SVG: the first `<polygon points>` or `<path d>` element of the document.
//!
//! Path data supports every command (M L H V C S Q T A Z, absolute and relative). Curves
//! and arcs are flattened into [`CURVE_SEGMENTS`] segments each. Every subpath is a
//! ring (closed even without Z); the one with the largest area is the outer ring and the
//! others are holes, in document order. Consecutive equal points (zero-length segments) are merged and
//! subpaths with fewer than 3 points are dropped, since they enclose nothing.
//! Transforms, units and styles are ignored. SVG's y axis points down, so the domain is
//! the shape with y negated: `(x, y)` in the file becomes `(x, -y)`, and the shape is
//! not mirrored.

use super::domain::ring_area_approx;
use super::error::DomainError;
use super::format::ShapeFormat;
use super::scan::Cursor;
use super::Domain;
use crate::predicates::Point2;

/// Segments per flattened curve or arc.
pub const CURVE_SEGMENTS: usize = 16;

impl Domain {
    /// Reads the first `<polygon points>` or `<path d>` of an SVG document.
    ///
    /// # Errors
    /// [`DomainError::Parse`] with line and column (of the document), or a validation
    /// error of [`Domain::new`] on the rings as listed above.
    pub fn from_svg(text: &str) -> Result<Domain, DomainError> {
        let element = find_element(text)?;
        let mut c = Cursor::new(text, element.start, element.end, ShapeFormat::Svg);
        let rings = match element.kind {
            Kind::Polygon => vec![polygon_points(&mut c)?],
            Kind::Path => path_data(&mut c)?,
        };
        if rings.is_empty() {
            return Err(c.error_at(
                element.start,
                "no subpath has 3 distinct points, so the shape encloses no area",
            ));
        }
        let areas: Vec<f64> = rings.iter().map(|r| ring_area_approx(r).abs()).collect();
        let outer_index =
            (0..rings.len()).fold(0, |best, i| if areas[i] > areas[best] { i } else { best });
        let flip = |ring: Vec<Point2>| -> Vec<Point2> {
            // `0.0 - y` rather than `-y`: no negative zeros.
            ring.into_iter()
                .map(|p| Point2::new(p.x, 0.0 - p.y))
                .collect()
        };
        let mut outer = Vec::new();
        let mut holes = Vec::new();
        for (i, ring) in rings.into_iter().enumerate() {
            if i == outer_index {
                outer = flip(ring);
            } else {
                holes.push(flip(ring));
            }
        }
        Domain::new(outer, holes)
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Polygon,
    Path,
}

/// The attribute value to parse: byte range in the document.
struct Element {
    kind: Kind,
    start: usize,
    end: usize,
}

/// Scans tags (skipping comments, declarations and processing instructions) until a
/// `polygon` with `points` or a `path` with `d`.
fn find_element(doc: &str) -> Result<Element, DomainError> {
    let c = Cursor::new(doc, 0, doc.len(), ShapeFormat::Svg);
    let b = doc.as_bytes();
    let mut i = 0;
    while let Some(lt) = doc[i..].find('<').map(|k| k + i) {
        let rest = &doc[lt..];
        let skip_to = |end: &str| {
            rest.find(end).map(|k| lt + k + end.len()).ok_or_else(|| {
                let opening: String = rest.chars().take(4).collect();
                c.error_at(lt, format!("unterminated `{opening}`"))
            })
        };
        if rest.starts_with("<!--") {
            i = skip_to("-->")?;
            continue;
        }
        if rest.starts_with("<![CDATA[") {
            i = skip_to("]]>")?;
            continue;
        }
        if rest.starts_with("<?") {
            i = skip_to("?>")?;
            continue;
        }
        if rest.starts_with("<!") || rest.starts_with("</") {
            i = skip_to(">")?;
            continue;
        }
        // A start tag: name, then attributes up to `>`.
        let mut j = lt + 1;
        while j < b.len() && !b[j].is_ascii_whitespace() && b[j] != b'>' && b[j] != b'/' {
            j += 1;
        }
        let name = &doc[lt + 1..j];
        let local = name.rsplit(':').next().unwrap_or(name);
        let wanted = match local {
            "polygon" => Some((Kind::Polygon, "points")),
            "path" => Some((Kind::Path, "d")),
            _ => None,
        };
        loop {
            while j < b.len() && b[j].is_ascii_whitespace() {
                j += 1;
            }
            if j >= b.len() {
                return Err(c.error_at(lt, format!("unterminated tag `<{name}`")));
            }
            if b[j] == b'>' || b[j] == b'/' {
                j += 1;
                break;
            }
            let attr_start = j;
            while j < b.len() && !b[j].is_ascii_whitespace() && !b"=>/".contains(&b[j]) {
                j += 1;
            }
            let attr = &doc[attr_start..j];
            while j < b.len() && b[j].is_ascii_whitespace() {
                j += 1;
            }
            if j >= b.len() || b[j] != b'=' {
                continue; // An attribute without a value.
            }
            j += 1;
            while j < b.len() && b[j].is_ascii_whitespace() {
                j += 1;
            }
            let (value_start, value_end);
            if j < b.len() && (b[j] == b'"' || b[j] == b'\'') {
                let quote = b[j] as char;
                value_start = j + 1;
                value_end = doc[value_start..]
                    .find(quote)
                    .map(|k| value_start + k)
                    .ok_or_else(|| c.error_at(j, format!("unterminated value of `{attr}`")))?;
                j = value_end + 1;
            } else {
                value_start = j;
                while j < b.len() && !b[j].is_ascii_whitespace() && b[j] != b'>' {
                    j += 1;
                }
                value_end = j;
            }
            if let Some((kind, wanted_attr)) = wanted {
                if attr == wanted_attr {
                    return Ok(Element {
                        kind,
                        start: value_start,
                        end: value_end,
                    });
                }
            }
        }
        i = j;
    }
    Err(DomainError::parse(
        ShapeFormat::Svg,
        None,
        "no <polygon points=...> or <path d=...> element found",
    ))
}

fn polygon_points(c: &mut Cursor<'_>) -> Result<Vec<Point2>, DomainError> {
    let mut ring = Ring::default();
    loop {
        c.skip_separator();
        if c.at_end() {
            break;
        }
        let x = c.expect_number("an x coordinate")?;
        c.skip_separator();
        let y = c.expect_number("the y coordinate of the last pair")?;
        ring.push(Point2::new(x, y));
    }
    Ok(ring.finish().unwrap_or_default())
}

/// A ring being built: consecutive equal points merged.
#[derive(Default)]
struct Ring(Vec<Point2>);

impl Ring {
    fn push(&mut self, p: Point2) {
        if self.0.last() != Some(&p) {
            self.0.push(p);
        }
    }

    /// The ring without a closing duplicate, if it has at least 3 points.
    fn finish(mut self) -> Option<Vec<Point2>> {
        if self.0.len() > 1 && self.0.first() == self.0.last() {
            self.0.pop();
        }
        (self.0.len() >= 3).then_some(self.0)
    }
}

/// Subpaths under construction, in SVG coordinates.
struct Pen {
    rings: Vec<Vec<Point2>>,
    current: Ring,
    at: Point2,
    start: Point2,
}

impl Pen {
    fn finish_subpath(&mut self) {
        if let Some(r) = std::mem::take(&mut self.current).finish() {
            self.rings.push(r);
        }
    }

    fn move_to(&mut self, p: Point2) {
        self.finish_subpath();
        self.current.push(p);
        self.at = p;
        self.start = p;
    }

    fn line_to(&mut self, p: Point2) {
        if self.current.0.is_empty() {
            // Drawing right after Z starts a new subpath where the last one began.
            self.current.push(self.at);
        }
        self.current.push(p);
        self.at = p;
    }

    fn close(&mut self) {
        self.finish_subpath();
        self.at = self.start;
    }

    fn cubic(&mut self, c1: Point2, c2: Point2, p: Point2) {
        let p0 = self.at;
        for k in 1..CURVE_SEGMENTS {
            let t = k as f64 / CURVE_SEGMENTS as f64;
            let s = 1.0 - t;
            let (w0, w1, w2, w3) = (s * s * s, 3.0 * s * s * t, 3.0 * s * t * t, t * t * t);
            self.line_to(Point2::new(
                w0 * p0.x + w1 * c1.x + w2 * c2.x + w3 * p.x,
                w0 * p0.y + w1 * c1.y + w2 * c2.y + w3 * p.y,
            ));
        }
        self.line_to(p);
    }

    fn quadratic(&mut self, q: Point2, p: Point2) {
        let p0 = self.at;
        for k in 1..CURVE_SEGMENTS {
            let t = k as f64 / CURVE_SEGMENTS as f64;
            let s = 1.0 - t;
            let (w0, w1, w2) = (s * s, 2.0 * s * t, t * t);
            self.line_to(Point2::new(
                w0 * p0.x + w1 * q.x + w2 * p.x,
                w0 * p0.y + w1 * q.y + w2 * p.y,
            ));
        }
        self.line_to(p);
    }

    /// An elliptical arc from the endpoint parameterisation (SVG 1.1, appendix F.6).
    fn arc(&mut self, radii: (f64, f64), rotation_deg: f64, large: bool, sweep: bool, p: Point2) {
        let p0 = self.at;
        if p0 == p {
            return; // The spec omits such an arc.
        }
        let (mut rx, mut ry) = (radii.0.abs(), radii.1.abs());
        if rx == 0.0 || ry == 0.0 {
            self.line_to(p);
            return;
        }
        let (sin, cos) = rotation_deg.to_radians().sin_cos();
        let (hx, hy) = ((p0.x - p.x) / 2.0, (p0.y - p.y) / 2.0);
        let x1 = cos * hx + sin * hy;
        let y1 = -sin * hx + cos * hy;
        // Radii too small to reach: scale them up just enough.
        let lambda = (x1 * x1) / (rx * rx) + (y1 * y1) / (ry * ry);
        if lambda > 1.0 {
            rx *= lambda.sqrt();
            ry *= lambda.sqrt();
        }
        let (rx2, ry2) = (rx * rx, ry * ry);
        let num = rx2 * ry2 - rx2 * y1 * y1 - ry2 * x1 * x1;
        let den = rx2 * y1 * y1 + ry2 * x1 * x1;
        let mut k = (num / den).max(0.0).sqrt();
        if large == sweep {
            k = -k;
        }
        let (cx1, cy1) = (k * rx * y1 / ry, -k * ry * x1 / rx);
        let cx = cos * cx1 - sin * cy1 + (p0.x + p.x) / 2.0;
        let cy = sin * cx1 + cos * cy1 + (p0.y + p.y) / 2.0;
        let angle =
            |ux: f64, uy: f64, vx: f64, vy: f64| (ux * vy - uy * vx).atan2(ux * vx + uy * vy);
        let (ux, uy) = ((x1 - cx1) / rx, (y1 - cy1) / ry);
        let (vx, vy) = ((-x1 - cx1) / rx, (-y1 - cy1) / ry);
        let theta = angle(1.0, 0.0, ux, uy);
        let mut delta = angle(ux, uy, vx, vy);
        let full = 2.0 * std::f64::consts::PI;
        if !sweep && delta > 0.0 {
            delta -= full;
        } else if sweep && delta < 0.0 {
            delta += full;
        }
        for step in 1..CURVE_SEGMENTS {
            let t = theta + delta * step as f64 / CURVE_SEGMENTS as f64;
            let (st, ct) = t.sin_cos();
            self.line_to(Point2::new(
                cos * rx * ct - sin * ry * st + cx,
                sin * rx * ct + cos * ry * st + cy,
            ));
        }
        self.line_to(p);
    }
}

fn reflect(control: Option<Point2>, about: Point2) -> Point2 {
    control.map_or(about, |q| {
        Point2::new(2.0 * about.x - q.x, 2.0 * about.y - q.y)
    })
}

fn path_data(c: &mut Cursor<'_>) -> Result<Vec<Vec<Point2>>, DomainError> {
    let origin = Point2::new(0.0, 0.0);
    let mut pen = Pen {
        rings: Vec::new(),
        current: Ring::default(),
        at: origin,
        start: origin,
    };
    let mut command: Option<u8> = None;
    let mut started = false;
    // Second control point of the last C/S, control point of the last Q/T.
    let mut last_cubic: Option<Point2> = None;
    let mut last_quad: Option<Point2> = None;
    loop {
        c.skip_separator();
        let Some(ch) = c.peek() else { break };
        let cmd = if ch.is_ascii_alphabetic() {
            c.i += 1;
            command = Some(ch);
            ch
        } else {
            match command {
                None => return Err(c.error("path data must start with M or m")),
                Some(b'Z' | b'z') => {
                    return Err(c.error(format!("expected a command after Z, found {}", c.found())))
                }
                // Coordinates after a moveto are implicit linetos.
                Some(b'M') => b'L',
                Some(b'm') => b'l',
                Some(other) => other,
            }
        };
        if !started && !matches!(cmd, b'M' | b'm') {
            return Err(c.error_at(c.i - 1, "path data must start with M or m"));
        }
        started = true;
        let base = if cmd.is_ascii_lowercase() {
            pen.at
        } else {
            origin
        };
        let point = |c: &mut Cursor<'_>| -> Result<Point2, DomainError> {
            c.skip_separator();
            let x = c.expect_number("an x coordinate")?;
            c.skip_separator();
            let y = c.expect_number("a y coordinate")?;
            Ok(Point2::new(base.x + x, base.y + y))
        };
        let (mut next_cubic, mut next_quad) = (None, None);
        match cmd.to_ascii_uppercase() {
            b'M' => {
                let p = point(c)?;
                pen.move_to(p);
            }
            b'L' => {
                let p = point(c)?;
                pen.line_to(p);
            }
            b'H' => {
                c.skip_separator();
                let x = c.expect_number("an x coordinate")? + base.x;
                pen.line_to(Point2::new(x, pen.at.y));
            }
            b'V' => {
                c.skip_separator();
                let y = c.expect_number("a y coordinate")? + base.y;
                pen.line_to(Point2::new(pen.at.x, y));
            }
            b'C' => {
                let (c1, c2, p) = (point(c)?, point(c)?, point(c)?);
                pen.cubic(c1, c2, p);
                next_cubic = Some(c2);
            }
            b'S' => {
                let c1 = reflect(last_cubic, pen.at);
                let (c2, p) = (point(c)?, point(c)?);
                pen.cubic(c1, c2, p);
                next_cubic = Some(c2);
            }
            b'Q' => {
                let (q, p) = (point(c)?, point(c)?);
                pen.quadratic(q, p);
                next_quad = Some(q);
            }
            b'T' => {
                let q = reflect(last_quad, pen.at);
                let p = point(c)?;
                pen.quadratic(q, p);
                next_quad = Some(q);
            }
            b'A' => {
                let mut num = |what: &str| {
                    c.skip_separator();
                    c.expect_number(what)
                };
                let rx = num("an arc x radius")?;
                let ry = num("an arc y radius")?;
                let rotation = num("an arc rotation")?;
                let large = flag(c)?;
                let sweep = flag(c)?;
                let p = point(c)?;
                pen.arc((rx, ry), rotation, large, sweep, p);
            }
            b'Z' => pen.close(),
            _ => return Err(c.error_at(c.i - 1, format!("unknown path command `{}`", cmd as char))),
        }
        last_cubic = next_cubic;
        last_quad = next_quad;
    }
    pen.finish_subpath();
    Ok(pen.rings)
}

/// An arc flag: a single `0` or `1`, separators optional.
fn flag(c: &mut Cursor<'_>) -> Result<bool, DomainError> {
    c.skip_separator();
    match c.peek() {
        Some(b'0') => {
            c.i += 1;
            Ok(false)
        }
        Some(b'1') => {
            c.i += 1;
            Ok(true)
        }
        _ => Err(c.error(format!("expected an arc flag 0 or 1, found {}", c.found()))),
    }
}
