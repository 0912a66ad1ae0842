//! Regular triangulations and power diagrams of weighted points.
//!
//! - [`RegularTriangulation`]: the triangulation, its queries and `validate()`;
//! - [`spatial_sort`]: the BRIO insertion order.

pub mod spatial_sort;
mod triangulation;

pub use triangulation::{BuildStats, Location, RegularTriangulation, SiteStatus, ValidationError};
