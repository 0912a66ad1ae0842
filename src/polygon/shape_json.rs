//! The shape JSON of `assets/shapes`: `{"name", "outer": [[x, y], ..], "holes":
//! [[[x, y], ..], ..]}`. `name` and `holes` are optional; other keys are ignored.

use serde::{Deserialize, Serialize};

use super::error::{DomainError, TextPosition};
use super::format::ShapeFormat;
use super::Domain;
use crate::predicates::Point2;

#[derive(Deserialize)]
struct ShapeIn {
    #[serde(default)]
    name: Option<String>,
    outer: Vec<[f64; 2]>,
    #[serde(default)]
    holes: Vec<Vec<[f64; 2]>>,
}

#[derive(Serialize)]
struct ShapeOut<'a> {
    #[serde(skip_serializing_if = "Option::is_none")]
    name: Option<&'a str>,
    outer: Vec<[f64; 2]>,
    holes: Vec<Vec<[f64; 2]>>,
}

fn points(ring: &[[f64; 2]]) -> Vec<Point2> {
    ring.iter().map(|&[x, y]| Point2::new(x, y)).collect()
}

fn pairs(ring: &[Point2]) -> Vec<[f64; 2]> {
    ring.iter().map(|p| [p.x, p.y]).collect()
}

/// A serde_json error as a parse error with its position (serde_json puts the position
/// at the end of its message; it is moved to `at`).
pub(crate) fn json_error(format: ShapeFormat, e: &serde_json::Error) -> DomainError {
    let full = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    let message = full.strip_suffix(&suffix).unwrap_or(&full).to_string();
    let at = (e.line() > 0).then_some(TextPosition {
        line: e.line(),
        column: e.column(),
    });
    DomainError::parse(format, at, message)
}

impl Domain {
    /// Reads the shape JSON format.
    ///
    /// # Errors
    /// [`DomainError::Parse`] with the line and column of malformed JSON or a missing
    /// `outer`, or any validation error of [`Domain::new`].
    pub fn from_shape_json(text: &str) -> Result<Domain, DomainError> {
        let shape: ShapeIn =
            serde_json::from_str(text).map_err(|e| json_error(ShapeFormat::ShapeJson, &e))?;
        let holes = shape.holes.iter().map(|h| points(h)).collect();
        let domain = Domain::new(points(&shape.outer), holes)?;
        Ok(match shape.name {
            Some(name) => domain.with_name(name),
            None => domain,
        })
    }

    /// Writes the shape JSON format (normalised rings, shortest round-trip decimals), so
    /// that [`Domain::from_shape_json`] gives back an equal domain.
    pub fn to_shape_json(&self) -> String {
        let out = ShapeOut {
            name: self.name(),
            outer: pairs(self.outer()),
            holes: self.holes().iter().map(|h| pairs(h)).collect(),
        };
        serde_json::to_string(&out).expect("finite coordinates always serialise")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_optional_keys_and_round_trips() {
        let d = Domain::from_shape_json(
            r#"{"outer": [[0,0],[4,0],[4,4],[0,4]], "units": "mm",
                "holes": [[[1,1],[1,2],[2,2],[2,1]]]}"#,
        )
        .unwrap();
        assert_eq!(d.name(), None);
        assert_eq!(d.area(), 15.0);
        let again = Domain::from_shape_json(&d.with_name("sq").to_shape_json()).unwrap();
        assert_eq!(again.name(), Some("sq"));
        assert_eq!(again.area(), 15.0);
    }

    #[test]
    fn errors_carry_a_position() {
        let e = Domain::from_shape_json("{\"outer\": [[0,0],\n [1,]]}").unwrap_err();
        match &e {
            DomainError::Parse { at: Some(at), .. } => assert_eq!(at.line, 2),
            other => panic!("{other:?}"),
        }
        assert!(e.to_string().starts_with("shape JSON, line 2"), "{e}");
        let e = Domain::from_shape_json(r#"{"name": "x"}"#).unwrap_err();
        assert!(e.to_string().contains("outer"), "{e}");
    }
}
