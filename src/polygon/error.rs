//! The error type of polygon domains: invalid geometry, malformed files, unknown names.

use std::fmt;
use std::path::PathBuf;

use super::format::ShapeFormat;
use crate::predicates::{InputError, Point2};

/// A 1-based line and column (in characters) of a text input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TextPosition {
    pub line: usize,
    pub column: usize,
}

impl TextPosition {
    /// The position of byte `offset` of `text` (clamped to its end).
    pub fn of_offset(text: &str, offset: usize) -> TextPosition {
        let mut end = offset.min(text.len());
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        let before = &text[..end];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = before[line_start..].chars().count() + 1;
        TextPosition { line, column }
    }
}

impl fmt::Display for TextPosition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}, column {}", self.line, self.column)
    }
}

/// Ring index 0 is the outer ring, ring `k >= 1` is hole `k - 1`.
pub(crate) fn ring_label(ring: usize) -> String {
    if ring == 0 {
        "outer ring".to_string()
    } else {
        format!("hole {}", ring - 1)
    }
}

fn at_label(at: &Option<TextPosition>) -> String {
    at.map_or(String::new(), |p| format!(", {p}"))
}

/// Why a polygon domain could not be built.
///
/// Rings are numbered as in [`super::Domain::edges`]: 0 is the outer ring, `k >= 1` is
/// hole `k - 1`. Vertex and edge indices refer to the input order (after dropping a
/// closing vertex equal to the first); edge `i` runs from vertex `i` to vertex `i + 1`,
/// the last edge closes the ring.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DomainError {
    /// A coordinate is NaN, infinite, or outside the published input domain.
    #[error("{}: {source}", ring_label(*ring))]
    InvalidPoint { ring: usize, source: InputError },
    /// A ring has fewer than 3 vertices.
    #[error("{}: {found} vertices, but a ring needs at least 3", ring_label(*ring))]
    TooFewVertices { ring: usize, found: usize },
    /// Two vertices of one ring are the same point.
    #[error(
        "{}: vertices {first} and {second} are the same point ({}, {})",
        ring_label(*ring), point.x, point.y
    )]
    RepeatedVertex {
        ring: usize,
        first: usize,
        second: usize,
        point: Point2,
    },
    /// All vertices of a ring lie on one line.
    #[error("{}: all vertices lie on one line, so the ring has zero area", ring_label(*ring))]
    ZeroArea { ring: usize },
    /// Two edges of one ring cross, touch or overlap.
    #[error(
        "{} is not simple: edges {edge_a} and {edge_b} cross or touch \
         (edge i starts at vertex i)",
        ring_label(*ring)
    )]
    SelfIntersection {
        ring: usize,
        edge_a: usize,
        edge_b: usize,
    },
    /// An edge of one ring crosses, touches or overlaps an edge of another ring.
    #[error(
        "{} edge {edge_a} and {} edge {edge_b} cross or touch; holes must lie strictly \
         inside the outer ring and apart from each other (edge i starts at vertex i)",
        ring_label(*ring_a), ring_label(*ring_b)
    )]
    RingsIntersect {
        ring_a: usize,
        edge_a: usize,
        ring_b: usize,
        edge_b: usize,
    },
    /// Two rings share a vertex.
    #[error(
        "{} vertex {vertex_a} and {} vertex {vertex_b} are the same point ({}, {}); \
         rings must not touch",
        ring_label(*ring_a), ring_label(*ring_b), point.x, point.y
    )]
    SharedVertex {
        ring_a: usize,
        vertex_a: usize,
        ring_b: usize,
        vertex_b: usize,
        point: Point2,
    },
    /// A hole lies outside the outer ring.
    #[error("hole {hole} lies outside the outer ring")]
    HoleOutside { hole: usize },
    /// A hole lies inside another hole (nested holes are not supported).
    #[error("hole {hole} lies inside hole {container}; holes must not be nested")]
    HoleInsideHole { hole: usize, container: usize },
    /// A drawing has several closed shapes, none inside another: a domain has one
    /// outer boundary.
    #[error(
        "{format}: the drawing has {count} separate outer rings ({}), but a domain has one \
         outer boundary with holes inside it; join the shapes into one outline or read \
         them from separate files",
        list_names(rings)
    )]
    SeveralOuterRings {
        format: ShapeFormat,
        count: usize,
        /// What the file calls each outer ring.
        rings: Vec<String>,
    },
    /// A validation error on the rings of a drawing (SVG, DXF), with the file's names
    /// of the rings it mentions: the outer ring is the largest, holes follow in file
    /// order.
    #[error("{source} ({})", rings.join("; "))]
    InDrawing {
        source: Box<DomainError>,
        /// "hole 2 is SVG shape `slot`", one per ring the error names.
        rings: Vec<String>,
    },
    /// A file or string is not valid in its format.
    #[error("{format}{}: {message}", at_label(at))]
    Parse {
        format: ShapeFormat,
        at: Option<TextPosition>,
        message: String,
    },
    /// Neither the extension nor the content tells the format.
    #[error(
        "cannot tell the format of {}: expected a .json, .geojson, .wkt, .svg or .dxf file \
         (shape JSON, GeoJSON, WKT POLYGON, SVG or DXF)",
        path.display()
    )]
    UnknownFormat { path: PathBuf },
    /// A file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// No embedded shape has this name.
    #[error("no embedded shape named `{name}`; known shapes: {}", known.join(", "))]
    UnknownShape {
        name: String,
        known: Vec<&'static str>,
    },
    /// A periodic cell with a bad side ([`super::Domain::periodic`]).
    #[error("{0}")]
    Period(#[from] super::PeriodError),
    /// An internal consistency check failed.
    #[error("invalid domain (this is a bug): {0}")]
    Bug(String),
}

/// At most 5 names, then how many more.
fn list_names(names: &[String]) -> String {
    let mut s = names.iter().take(5).cloned().collect::<Vec<_>>().join(", ");
    if names.len() > 5 {
        s.push_str(&format!(" and {} more", names.len() - 5));
    }
    s
}

impl DomainError {
    /// `source` about rings numbered as in a drawing whose ring `k` is `names[k]`.
    pub(crate) fn in_drawing(source: DomainError, names: &[String]) -> DomainError {
        use DomainError::*;
        let mut named: Vec<usize> = match &source {
            InvalidPoint { ring, .. }
            | TooFewVertices { ring, .. }
            | RepeatedVertex { ring, .. }
            | ZeroArea { ring }
            | SelfIntersection { ring, .. } => vec![*ring],
            RingsIntersect { ring_a, ring_b, .. } | SharedVertex { ring_a, ring_b, .. } => {
                vec![*ring_a, *ring_b]
            }
            HoleOutside { hole } => vec![0, hole + 1],
            HoleInsideHole { hole, container } => vec![container + 1, hole + 1],
            _ => vec![],
        };
        named.dedup();
        if named.is_empty() {
            return source;
        }
        InDrawing {
            rings: named
                .into_iter()
                .map(|r| super::drawing::describe(names, r))
                .collect(),
            source: Box::new(source),
        }
    }

    /// The error under any [`DomainError::InDrawing`] context.
    pub fn root(&self) -> &DomainError {
        match self {
            DomainError::InDrawing { source, .. } => source.root(),
            other => other,
        }
    }

    pub(crate) fn parse(
        format: ShapeFormat,
        at: Option<TextPosition>,
        message: impl Into<String>,
    ) -> Self {
        DomainError::Parse {
            format,
            at,
            message: message.into(),
        }
    }
}
