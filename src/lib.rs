//! powerpack: an exact-predicate computational geometry engine (power diagrams of
//! weighted points that never break on degenerate input) and, on top of it, a dense
//! multi-sized particle sampler for 2D shapes.
//!
//! Layers, each depending only on those above it:
//! - [`predicates`]: exact signs (orientation, in-circle, power tests), symbolic
//!   perturbation, the input domain.
//! - [`polygon`]: polygon domains with holes: exact validation, containment, shape formats.
//! - [`skeleton`]: weighted straight skeletons and maximum inscribed circles of cells.
//! - [`optimize`]: particle-size distributions, packings with exact validation, metrics.
//! - [`baselines`]: the peers we compare with (Poisson disk, SPH, advancing front) and
//!   the `table` / `pareto` runners.
//! - [`stress`]: adversarial stress suite, naive-predicate comparison, fuzz bodies.
//! - [`io`]: file formats, pictures, simulator exports; [`dem`]: a LIGGGHTS stability check.
//!
//! ```
//! use powerpack::predicates::{power_test, Sign, WeightedPoint};
//! let a = WeightedPoint::new(0.0, 0.0, 0.0);
//! let b = WeightedPoint::new(1.0, 0.0, 0.0);
//! let c = WeightedPoint::new(0.0, 1.0, 0.0);
//! // (1, 1) is on the circle through a, b, c; a positive weight pulls it inside.
//! assert_eq!(power_test(&a, &b, &c, &WeightedPoint::new(1.0, 1.0, 0.0)), Sign::Zero);
//! assert_eq!(power_test(&a, &b, &c, &WeightedPoint::new(1.0, 1.0, 0.5)), Sign::Positive);
//! ```

//! The front door: a polygon in, discs out.
//!
//! ```
//! use powerpack::{Domain, Psd, SampleOptions};
//! let domain = Domain::from_wkt("POLYGON ((0 0, 600 0, 600 400, 0 400, 0 0))")?;
//! let psd = Psd::parse("paper")?; // by count: 50 % in (20, 30], 40 % in (30, 80], ...
//! let run = powerpack::sample(&domain, &psd, &SampleOptions::default().with_seed(7))?;
//! run.packing.validate(&domain)?; // exact: no overlap, every disc inside
//! assert!(run.metrics.porosity < 0.3);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![forbid(unsafe_code)]

pub mod baselines;
pub mod dem;
pub mod hull3d;
pub mod io;
pub mod optimize;
pub mod polygon;
pub mod power;
pub mod predicates;
pub mod skeleton;
pub mod stress;

pub use optimize::sampler::{Method, Observer, Progress, SampleError, SampleOptions, SampleResult};
pub use optimize::{Packing, Psd};
pub use polygon::Domain;
pub use power::RegularTriangulation;

/// Samples discs in `domain` following `psd`: the packing, its metrics and its history.
/// Progress goes to [`SampleOptions::observer`], if any, which may also stop the run.
///
/// # Errors
/// [`SampleError`]: an invalid option, a domain too small for the distribution, a stop
/// by the observer.
pub fn sample(
    domain: &Domain,
    psd: &Psd,
    options: &SampleOptions,
) -> Result<SampleResult, SampleError> {
    optimize::sampler::sample_reporting(domain, psd, options, |_| {})
}
