//! GeoJSON (RFC 7946): a `Polygon` geometry, a `Feature` with one, or a
//! `FeatureCollection` whose first feature has one. A feature's `properties.name`
//! becomes the domain's name; altitudes are dropped.

use serde_json::Value;

use super::error::DomainError;
use super::format::ShapeFormat;
use super::shape_json::json_error;
use super::Domain;
use crate::predicates::Point2;

fn err(message: String) -> DomainError {
    DomainError::parse(ShapeFormat::GeoJson, None, message)
}

fn type_of(v: &Value) -> Option<&str> {
    v.get("type").and_then(Value::as_str)
}

impl Domain {
    /// Reads a GeoJSON Polygon.
    ///
    /// # Errors
    /// [`DomainError::Parse`] (with line and column for malformed JSON, with the path of
    /// the bad member otherwise), or a validation error of [`Domain::new`].
    pub fn from_geojson(text: &str) -> Result<Domain, DomainError> {
        let root: Value =
            serde_json::from_str(text).map_err(|e| json_error(ShapeFormat::GeoJson, &e))?;
        let (geometry, name, path) = geometry_of(&root)?;
        let at = match path.trim_end_matches('.') {
            "" => String::new(),
            p => format!("{p}: "),
        };
        match type_of(geometry) {
            Some("Polygon") => {}
            Some(other) => {
                return Err(err(format!(
                    "{at}expected a Polygon geometry, found {other}"
                )))
            }
            None => return Err(err(format!("{at}no `type` member"))),
        }
        let coords = geometry
            .get("coordinates")
            .and_then(Value::as_array)
            .ok_or_else(|| err(format!("{path}coordinates: expected an array of rings")))?;
        let mut rings = Vec::with_capacity(coords.len());
        for (r, ring) in coords.iter().enumerate() {
            let here = format!("{path}coordinates[{r}]");
            let positions = ring
                .as_array()
                .ok_or_else(|| err(format!("{here}: expected an array of positions")))?;
            let mut points = Vec::with_capacity(positions.len());
            for (i, pos) in positions.iter().enumerate() {
                points.push(position(pos).ok_or_else(|| {
                    err(format!(
                        "{here}[{i}]: expected a position [x, y], found {pos}"
                    ))
                })?);
            }
            rings.push(points);
        }
        let mut rings = rings.into_iter();
        let outer = rings
            .next()
            .ok_or_else(|| err(format!("{path}coordinates: the polygon has no rings")))?;
        let domain = Domain::new(outer, rings.collect())?;
        Ok(match name {
            Some(n) => domain.with_name(n),
            None => domain,
        })
    }
}

/// The geometry, the feature's name, and the path prefix of its members in messages.
fn geometry_of(root: &Value) -> Result<(&Value, Option<String>, String), DomainError> {
    let feature_name = |f: &Value| {
        f.get("properties")
            .and_then(|p| p.get("name"))
            .and_then(Value::as_str)
            .map(str::to_string)
    };
    match type_of(root) {
        Some("FeatureCollection") => {
            let first = root
                .get("features")
                .and_then(Value::as_array)
                .and_then(|f| f.first())
                .ok_or_else(|| err("the FeatureCollection has no features".into()))?;
            let geometry = first
                .get("geometry")
                .filter(|g| !g.is_null())
                .ok_or_else(|| err("features[0] has no geometry".into()))?;
            Ok((
                geometry,
                feature_name(first),
                "features[0].geometry.".into(),
            ))
        }
        Some("Feature") => {
            let geometry = root
                .get("geometry")
                .filter(|g| !g.is_null())
                .ok_or_else(|| err("the Feature has no geometry".into()))?;
            Ok((geometry, feature_name(root), "geometry.".into()))
        }
        _ => Ok((root, None, String::new())),
    }
}

fn position(v: &Value) -> Option<Point2> {
    let a = v.as_array()?;
    if a.len() < 2 {
        return None;
    }
    Some(Point2::new(a[0].as_f64()?, a[1].as_f64()?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn feature_collection_gives_name() {
        let d = Domain::from_geojson(
            r#"{"type": "FeatureCollection", "features": [{"type": "Feature",
               "properties": {"name": "plate"},
               "geometry": {"type": "Polygon", "coordinates":
                 [[[0,0,5],[3,0,5],[3,3,5],[0,3,5],[0,0,5]]]}}]}"#,
        )
        .unwrap();
        assert_eq!(d.name(), Some("plate"));
        assert_eq!(d.area(), 9.0);
    }

    #[test]
    fn wrong_shapes_are_named() {
        let e = Domain::from_geojson(r#"{"type": "LineString", "coordinates": []}"#).unwrap_err();
        assert!(e.to_string().contains("found LineString"), "{e}");
        let e =
            Domain::from_geojson(r#"{"type": "Polygon", "coordinates": [[[0,0],[1,0],["a",1]]]}"#)
                .unwrap_err();
        assert!(
            e.to_string()
                .starts_with("GeoJSON: coordinates[0][2]: expected a position"),
            "{e}"
        );
        let e = Domain::from_geojson("{\"type\": \n\"Polygon\",,}").unwrap_err();
        assert!(e.to_string().starts_with("GeoJSON, line 2"), "{e}");
    }
}
