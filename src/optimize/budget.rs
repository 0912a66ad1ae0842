//! Particle budgets: how many discs a run will make, known before it starts, a limit on
//! it, and the PSD scale that makes about a given number.
//!
//! The estimate is the disc area a packing covers, `(1 - porosity) * area`, over the mean
//! disc area of the PSD (`E[pi r^2]`). The sampler's packings have porosity 0.11-0.14 on
//! the embedded shapes, so [`TYPICAL_POROSITY`] stands for them; a target porosity, when
//! one is asked for, replaces it.

use super::psd::Psd;
use super::sampler::{SampleError, SampleOptions};
use crate::polygon::Domain;

/// The porosity the estimate assumes when none is asked for: the sampler's usual figure
/// (`sample bunny`: 0.118; the 7 embedded shapes: 0.11-0.14).
pub const TYPICAL_POROSITY: f64 = 0.12;

/// The default limit on the estimated disc count ([`check`]): 2e7, 200 times the largest
/// run measured for issue #20 (109 384 discs in 171 s of wall time).
pub const DEFAULT_MAX_PARTICLES: usize = 20_000_000;

/// The estimated number of discs of a packing of `domain` following `psd` at `porosity`
/// (module docs).
pub fn estimated_count(domain: &Domain, psd: &Psd, porosity: f64) -> f64 {
    (1.0 - porosity) * domain.area() / psd.mean_disc_area()
}

/// The request is over the limit.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error(
    "about {estimate:.3e} discs asked for (domain area {area:.4e} over a mean disc area of \
     {mean_disc_area:.4e}, at porosity {porosity}), over the limit of {limit}: use larger \
     radii, --count N (library: SampleOptions::with_target_count), or raise the limit with \
     --max-particles (SampleOptions::with_max_particles)"
)]
pub struct OverBudget {
    pub estimate: f64,
    pub limit: usize,
    pub area: f64,
    pub mean_disc_area: f64,
    pub porosity: f64,
}

/// The estimate at `porosity`, or [`OverBudget`] when it exceeds `limit`.
///
/// # Errors
/// [`OverBudget`], with the estimate and its parts.
pub fn check(domain: &Domain, psd: &Psd, porosity: f64, limit: usize) -> Result<f64, OverBudget> {
    let estimate = estimated_count(domain, psd, porosity);
    // NaN (an empty domain) is not over any limit; the run itself reports it.
    if estimate > limit as f64 {
        return Err(OverBudget {
            estimate,
            limit,
            area: domain.area(),
            mean_disc_area: psd.mean_disc_area(),
            porosity,
        });
    }
    Ok(estimate)
}

/// What a run of [`super::sampler::sample`] will pack, known before it starts.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The PSD packed: the one given, its radii times `psd_scale`.
    pub psd: Psd,
    /// See [`SampleOptions::target_count`]; 1 without one.
    pub psd_scale: f64,
    /// The porosity the estimate assumes: the target, or [`TYPICAL_POROSITY`].
    pub porosity: f64,
    /// The estimated number of discs of the result.
    pub estimate: f64,
}

/// The [`Plan`] of a run with `options`: the PSD scaled for a target count, the estimate,
/// and the limit check. The densest packing, made before any thinning, holds the most
/// discs: the limit applies to its estimate.
///
/// # Errors
/// [`SampleError::Option`] for a target porosity outside (0, 1), a target count of 0 or a
/// scale that makes the radii invalid; [`SampleError::OverBudget`] over the limit.
pub fn plan(domain: &Domain, psd: &Psd, options: &SampleOptions) -> Result<Plan, SampleError> {
    let porosity = match options.target_porosity {
        None => TYPICAL_POROSITY,
        Some(p) if p > 0.0 && p < 1.0 => p,
        Some(p) => {
            return Err(SampleError::Option(format!(
                "the target porosity must be in (0, 1), got {p}"
            )))
        }
    };
    let (psd, psd_scale) = match options.target_count {
        None => (psd.clone(), 1.0),
        Some(0) => return Err(SampleError::Option("the target count must be > 0".into())),
        Some(n) => {
            let s = scale_for_count(domain, psd, porosity, n);
            let scaled = psd
                .scaled(s)
                .map_err(|e| SampleError::Option(format!("the PSD scaled by {s}: {e}")))?;
            (scaled, s)
        }
    };
    check(
        domain,
        &psd,
        porosity.min(TYPICAL_POROSITY),
        options.max_particles,
    )?;
    let estimate = estimated_count(domain, &psd, porosity);
    Ok(Plan {
        psd,
        psd_scale,
        porosity,
        estimate,
    })
}

/// The factor on every radius of `psd` that makes the estimate at `porosity` equal to
/// `count`: the disc count goes as `1 / scale^2`.
pub fn scale_for_count(domain: &Domain, psd: &Psd, porosity: f64, count: usize) -> f64 {
    (estimated_count(domain, psd, porosity) / count.max(1) as f64).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_estimate_follows_area_and_radii() {
        let domain = Domain::embedded("bunny").unwrap();
        let psd = Psd::parse("1:10-10").unwrap();
        let n = estimated_count(&domain, &psd, 0.2);
        let want = 0.8 * domain.area() / (std::f64::consts::PI * 100.0);
        assert!((n - want).abs() < 1e-9 * want, "{n} {want}");
        let s = scale_for_count(&domain, &psd, 0.2, 1000);
        let scaled = psd.scaled(s).unwrap();
        assert!((estimated_count(&domain, &scaled, 0.2) - 1000.0).abs() < 1e-6);
    }

    #[test]
    fn a_request_over_the_limit_names_the_estimate_and_the_flag() {
        let domain = Domain::embedded("bunny").unwrap();
        let psd = Psd::parse("1:0.01-0.02").unwrap();
        let e = check(&domain, &psd, TYPICAL_POROSITY, DEFAULT_MAX_PARTICLES).unwrap_err();
        assert!(e.estimate > 1e9, "{e:?}");
        let text = e.to_string();
        assert!(text.contains("--max-particles"), "{text}");
        assert!(text.contains(&format!("{:.3e}", e.estimate)), "{text}");
        let paper = Psd::parse("paper").unwrap();
        assert!(check(&domain, &paper, TYPICAL_POROSITY, DEFAULT_MAX_PARTICLES).is_ok());
    }
}
