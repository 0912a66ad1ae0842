//! Choosing a shape format: by file extension, else by a look at the content.

use std::fmt;
use std::path::Path;

use super::error::DomainError;
use super::Domain;

/// The polygon formats [`Domain`] reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ShapeFormat {
    /// `{"name", "outer", "holes"}`, as in `assets/shapes` ([`Domain::from_shape_json`]).
    ShapeJson,
    /// A GeoJSON Polygon, Feature or FeatureCollection ([`Domain::from_geojson`]).
    GeoJson,
    /// WKT `POLYGON ((...), (...))` ([`Domain::from_wkt`]).
    Wkt,
    /// The closed shapes of an SVG drawing ([`Domain::from_svg`]).
    Svg,
    /// The closed polylines and circles of a DXF drawing ([`Domain::from_dxf`]).
    Dxf,
}

impl fmt::Display for ShapeFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ShapeFormat::ShapeJson => "shape JSON",
            ShapeFormat::GeoJson => "GeoJSON",
            ShapeFormat::Wkt => "WKT",
            ShapeFormat::Svg => "SVG",
            ShapeFormat::Dxf => "DXF",
        })
    }
}

impl ShapeFormat {
    /// The format of a file name: `.svg`, `.dxf`, `.wkt`, `.geojson`; `.json` is looked into
    /// (shape JSON has an `outer` key, GeoJSON a `type`). `None` for other extensions.
    pub fn from_path(path: &Path, text: &str) -> Option<ShapeFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "svg" => Some(ShapeFormat::Svg),
            "dxf" => Some(ShapeFormat::Dxf),
            "wkt" => Some(ShapeFormat::Wkt),
            "geojson" => Some(ShapeFormat::GeoJson),
            "json" => Some(json_flavour(text)),
            _ => None,
        }
    }

    /// The format a text looks like: `<` starts SVG (or XML), `{` JSON, a letter WKT,
    /// the group code `0` and `SECTION` (or the binary sentinel) DXF.
    pub fn sniff(text: &str) -> Option<ShapeFormat> {
        let t = text.trim_start_matches('\u{feff}').trim_start();
        let mut lines = t.lines().map(str::trim);
        if t.starts_with("AutoCAD Binary DXF")
            || (lines.next() == Some("0") && lines.next() == Some("SECTION"))
        {
            return Some(ShapeFormat::Dxf);
        }
        match t.chars().next()? {
            '<' => Some(ShapeFormat::Svg),
            '{' => Some(json_flavour(t)),
            c if c.is_ascii_alphabetic() => Some(ShapeFormat::Wkt),
            _ => None,
        }
    }
}

/// Shape JSON unless the top-level object has `type` and no `outer`.
fn json_flavour(text: &str) -> ShapeFormat {
    match serde_json::from_str::<serde_json::Value>(text) {
        Ok(serde_json::Value::Object(map))
            if map.contains_key("type") && !map.contains_key("outer") =>
        {
            ShapeFormat::GeoJson
        }
        _ => ShapeFormat::ShapeJson,
    }
}

impl Domain {
    /// Reads `text` in the given format.
    ///
    /// # Errors
    /// The format's parse errors, or a validation error of [`Domain::new`].
    pub fn parse_as(text: &str, format: ShapeFormat) -> Result<Domain, DomainError> {
        match format {
            ShapeFormat::ShapeJson => Domain::from_shape_json(text),
            ShapeFormat::GeoJson => Domain::from_geojson(text),
            ShapeFormat::Wkt => Domain::from_wkt(text),
            ShapeFormat::Svg => Domain::from_svg(text),
            ShapeFormat::Dxf => Domain::from_dxf(text.as_bytes()),
        }
    }

    /// Reads `text` in the format [`ShapeFormat::sniff`] sees.
    ///
    /// # Errors
    /// [`DomainError::Parse`] when no format fits, else as [`Domain::parse_as`].
    pub fn parse(text: &str) -> Result<Domain, DomainError> {
        let format = ShapeFormat::sniff(text).ok_or_else(|| {
            DomainError::parse(
                ShapeFormat::ShapeJson,
                None,
                "not shape JSON, GeoJSON, WKT, SVG or DXF",
            )
        })?;
        Domain::parse_as(text, format)
    }

    /// Reads a polygon file, choosing the format by extension
    /// ([`ShapeFormat::from_path`]) and else by content ([`ShapeFormat::sniff`]). A domain
    /// without a name in the file is named after the file stem.
    ///
    /// # Errors
    /// [`DomainError::Io`], [`DomainError::UnknownFormat`], or as [`Domain::parse_as`].
    pub fn from_file(path: impl AsRef<Path>) -> Result<Domain, DomainError> {
        let path = path.as_ref();
        let io = |source| DomainError::Io {
            path: path.to_path_buf(),
            source,
        };
        let bytes = std::fs::read(path).map_err(io)?;
        // Binary DXF is not text; every other format is UTF-8.
        let text = String::from_utf8_lossy(&bytes);
        let format = ShapeFormat::from_path(path, &text)
            .or_else(|| ShapeFormat::sniff(&text))
            .ok_or_else(|| DomainError::UnknownFormat {
                path: path.to_path_buf(),
            })?;
        let domain = match format {
            ShapeFormat::Dxf => Domain::from_dxf(&bytes)?,
            _ => {
                let text = String::from_utf8(bytes)
                    .map_err(|e| io(std::io::Error::new(std::io::ErrorKind::InvalidData, e)))?;
                Domain::parse_as(&text, format)?
            }
        };
        let stem = path.file_stem().and_then(|s| s.to_str());
        Ok(match (domain.name(), stem) {
            (None, Some(stem)) => {
                let stem = stem.to_string();
                domain.with_name(stem)
            }
            _ => domain,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sniffing() {
        assert_eq!(ShapeFormat::sniff("  <svg>"), Some(ShapeFormat::Svg));
        assert_eq!(ShapeFormat::sniff("POLYGON(("), Some(ShapeFormat::Wkt));
        assert_eq!(
            ShapeFormat::sniff(r#"{"type": "Polygon", "coordinates": []}"#),
            Some(ShapeFormat::GeoJson)
        );
        assert_eq!(
            ShapeFormat::sniff(r#"{"outer": [], "type": "x"}"#),
            Some(ShapeFormat::ShapeJson)
        );
        assert_eq!(ShapeFormat::sniff("12 3"), None);
        assert_eq!(
            ShapeFormat::sniff("  0\r\nSECTION\r\n  2\r\nHEADER"),
            Some(ShapeFormat::Dxf)
        );
        assert_eq!(ShapeFormat::sniff("0\nEOF"), None);
        assert_eq!(ShapeFormat::sniff(""), None);
        let p = Path::new("a/b.GeoJSON");
        assert_eq!(ShapeFormat::from_path(p, ""), Some(ShapeFormat::GeoJson));
        assert_eq!(ShapeFormat::from_path(Path::new("x.txt"), ""), None);
    }
}
