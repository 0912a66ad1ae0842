//! The sampler's building blocks: what it aims for, what it returns, how it is judged.
//!
//! - [`Psd`]: particle-size distributions (spec strings, presets, CDF files), sampling
//!   by inverse transform, CDF, quantile, `E[pi r^2]`;
//! - [`Particle`], [`Packing`]: discs with target radii; [`Packing::validate`] checks the
//!   contract exactly (non-overlap, inside the domain), [`Packing::shrink_to_valid`]
//!   removes rounding-level violations by a few ulps;
//! - [`BoundaryIndex`]: exact disc-in-domain and point containment tests over a
//!   bounding-volume hierarchy of the boundary;
//! - [`measure`], [`Metrics`]: porosity, size errors (per particle, per bin, KS),
//!   overlaps, as DESIGN.md defines them; [`HistoryRow`]: one iteration of a run;
//!   [`window_porosity_estimate`]: how evenly the solid is spread;
//! - [`budget`]: the disc count a run will make, known before it starts, and its limit;
//! - [`thinning`]: a target porosity, by thinning the densest packing uniformly;
//! - [`periodic`]: periodic cells: the size check of a PSD against the cell, the discs'
//!   images across the seams;
//! - [`front`]: the advancing-front packing the sampler starts from (also the `front`
//!   baseline), over the exact acceptance test of `DiscGrid`.

pub mod budget;
mod disc_grid;
pub mod front;
pub mod jamming;
pub mod metrics;
pub mod packing;
mod paper;
pub mod periodic;
pub mod psd;
pub mod sampler;
mod shared;
pub mod thinning;

pub(crate) use disc_grid::DiscGrid;
pub use metrics::{
    ks_distance, measure, porosity_by_depth_estimate, window_porosity_estimate, DepthPorosity,
    HistoryRow, Metrics, WindowPorosity,
};
pub use packing::{
    BoundaryIndex, DiscViolation, Packing, PackingError, Particle, ShrinkReport, MAX_SHRINK_ULPS,
};
pub use psd::{preset_names, Basis, Psd, PsdError, PRESETS};
