//! Regular triangulations and power diagrams of weighted points.
//!
//! - [`RegularTriangulation`]: the triangulation, its queries and `validate()`;
//! - [`PowerCell`]: the power cell of a site, from the triangulation's dual;
//! - [`PeriodicTriangulation`]: the regular triangulation on the torus of a periodic
//!   cell, exact, over the 3 x 3 images of the sites;
//! - [`RestrictedDiagram`]: power cells intersected with a polygon domain;
//! - [`spatial_sort`]: the BRIO insertion order.

mod cells;
mod periodic;
mod restricted;
pub mod spatial_sort;
mod split;
mod stitch;
mod triangulation;

pub use cells::{power_center_approx, HalfPlane, PowerCell};
pub use periodic::{PeriodicError, PeriodicTriangulation, PeriodicVertex};
pub use restricted::{crosses_odd_approx, BoundaryEdge, RestrictedCell, RestrictedDiagram};
#[doc(hidden)]
pub use split::ring_in_domain_approx;
pub use triangulation::{BuildStats, Location, RegularTriangulation, SiteStatus, ValidationError};
