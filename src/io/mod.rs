//! File formats (see DESIGN.md): weighted points in, triangulation text out.
//!
//! - [`points`]: the `x y w` per line format, with errors that name the line;
//! - [`triangulation_text`]: the canonical text of a triangulation, as CGAL's harness
//!   writes it;
//! - [`export`]: LIGGGHTS, Yade, VTK, CSV and JSON exports of a packing;
//! - [`skeleton_json`]: a straight skeleton as JSON, in the polygon file's numbering.

pub mod export;
pub mod particles;
pub mod plots;
pub mod points;
pub mod skeleton_json;
pub mod triangulation_text;
