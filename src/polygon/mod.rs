//! Polygon domains: an outer ring and holes, validated with exact predicates.
//!
//! - [`Domain`]: the validated polygon (outer ring counterclockwise, holes clockwise)
//!   with `area`, exact `contains`, `distance_to_boundary_approx`, `bbox`, `edges`;
//! - [`Domain::new`]: validation (domain of the values, vertex counts, repeated vertices,
//!   zero area, self-intersections, rings touching, holes outside or nested) and
//!   orientation normalisation;
//! - [`Period`], [`Domain::periodic`]: periodic cells (opposite sides glued), minimum
//!   image and the shifts of a disc's images;
//! - [`Containment`]: inside, on the boundary, or outside, decided exactly;
//! - [`DomainError`]: every way an input can fail, naming rings, edges and vertices;
//! - [`ShapeFormat`]: the formats read, chosen by extension or content
//!   ([`Domain::from_file`], [`Domain::parse`]);
//! - [`Domain::from_shape_json`], [`Domain::from_wkt`], [`Domain::from_geojson`]: one
//!   reader per format;
//! - [`Domain::from_svg`] (with `usvg`) and [`Domain::from_dxf`] (with `dxf`): drawings,
//!   whose closed shapes become the outer ring (the one enclosing the others) and holes,
//!   curves flattened to [`CURVE_TOLERANCE`] of the drawing's size;
//! - [`embedded_names`], [`Domain::embedded`], [`embedded_summary`]: the 7 shapes compiled
//!   into the binary.
//!
//! Edges are tested against each other by a Shamos–Hoey sweep (O(n log n)), so
//! validating 100k-edge polygons is fast. Topology uses only
//! [`crate::predicates::orient2d`] and exact coordinate comparisons; `area` and
//! `distance_to_boundary_approx` are float constructions.
//!
//! ```
//! use powerpack::polygon::{Containment, Domain};
//! use powerpack::predicates::Point2;
//! let d = Domain::from_wkt("POLYGON ((0 0, 0 4, 4 4, 4 0), (1 1, 2 1, 2 2, 1 2))")?;
//! assert_eq!(d.area(), 15.0);
//! assert_eq!(d.contains(&Point2::new(3.0, 3.0)), Containment::Inside);
//! assert_eq!(d.contains(&Point2::new(1.5, 1.5)), Containment::Outside);
//! assert_eq!(d.contains(&Point2::new(4.0, 2.0)), Containment::OnBoundary);
//! # Ok::<(), powerpack::polygon::DomainError>(())
//! ```

mod domain;
mod drawing;
mod dxf;
mod embedded;
mod error;
pub(crate) mod exact;
mod format;
#[cfg(feature = "geo-types")]
mod geo;
mod geojson;
mod periodic;
mod scan;
mod shape_json;
mod svg;
mod sweep;
mod validate;
pub(crate) use validate::validate_rings;
mod wkt;

pub use domain::Domain;
pub use drawing::CURVE_TOLERANCE;
pub use dxf::DXF_JOIN_TOLERANCE;
pub use embedded::{embedded_names, embedded_summary};
pub use error::{DomainError, TextPosition};
pub use exact::Containment;
pub use format::ShapeFormat;
pub use periodic::{Period, PeriodError};
