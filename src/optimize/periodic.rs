//! What the sampler needs on a periodic cell ([`crate::polygon::Domain::periodic`]):
//! the size check of the distribution against the cell, and the periodic images of the
//! discs near the seams, for the searches that look across them (gaps between discs).
//!
//! Images here are float constructions that only *find* places; every disc the sampler
//! writes is checked against the stored discs and their exact images
//! ([`super::Packing::validate`]).

use super::{Particle, Psd};
use crate::polygon::{Domain, Period};
use crate::predicates::Point2;

/// A distribution too coarse for its periodic cell.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error(
    "the PSD's largest disc (diameter {diameter}) does not fit half the periodic cell \
     {width} x {height} (at most {half}): use a larger cell or smaller discs"
)]
pub struct CellTooSmall {
    pub diameter: f64,
    pub width: f64,
    pub height: f64,
    /// `min(width, height) / 2`.
    pub half: f64,
}

/// Checks that the distribution's largest disc fits half the cell of a periodic domain
/// (its diameter at most `min(W, H) / 2`), so a disc never meets two images of another
/// nor its own; `Ok` for a domain with walls.
///
/// # Errors
/// [`CellTooSmall`].
pub fn check_fits(domain: &Domain, psd: &Psd) -> Result<(), CellTooSmall> {
    let Some(p) = domain.period() else {
        return Ok(());
    };
    let diameter = 2.0 * psd.max_radius();
    let half = 0.5 * p.width.min(p.height);
    // Written so that a NaN radius fails it.
    if diameter <= half {
        Ok(())
    } else {
        Err(CellTooSmall {
            diameter,
            width: p.width,
            height: p.height,
            half,
        })
    }
}

/// The images of the discs whose centres lie within `reach` of a seam, as
/// `(disc index, image centre)` (float constructions): with the discs themselves, every
/// disc that comes within `reach` of a point of the cell, once per image.
pub fn seam_images(particles: &[Particle], period: &Period, reach: f64) -> Vec<(usize, Point2)> {
    let mut out = Vec::new();
    for (i, p) in particles.iter().enumerate() {
        let xs: &[f64] = if p.x < reach {
            &[1.0]
        } else if p.x > period.width - reach {
            &[-1.0]
        } else {
            &[]
        };
        let ys: &[f64] = if p.y < reach {
            &[1.0]
        } else if p.y > period.height - reach {
            &[-1.0]
        } else {
            &[]
        };
        for &a in xs.iter().chain([0.0].iter()) {
            for &b in ys.iter().chain([0.0].iter()) {
                if a != 0.0 || b != 0.0 {
                    out.push((
                        i,
                        Point2::new(p.x + a * period.width, p.y + b * period.height),
                    ));
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_largest_disc_must_fit_half_the_cell() {
        let psd = Psd::parse("paper").unwrap(); // radii up to 150: diameter 300
        assert!(check_fits(&Domain::periodic(600.0, 900.0).unwrap(), &psd).is_ok());
        let e = check_fits(&Domain::periodic(599.0, 900.0).unwrap(), &psd).unwrap_err();
        assert_eq!((e.diameter, e.half), (300.0, 299.5));
        let walls = Domain::from_wkt("POLYGON ((0 0, 10 0, 10 10, 0 10))").unwrap();
        assert!(check_fits(&walls, &psd).is_ok());
    }

    #[test]
    fn seam_images_cover_sides_and_corners_once() {
        let p = Period::new(100.0, 50.0).unwrap();
        let ps = [
            Particle::new(1.0, 25.0, 1.0, 1.0),
            Particle::new(50.0, 25.0, 1.0, 1.0),
            Particle::new(99.0, 49.0, 1.0, 1.0),
        ];
        let got = seam_images(&ps, &p, 5.0);
        assert_eq!(got.len(), 1 + 3);
        assert!(got.contains(&(0, Point2::new(101.0, 25.0))));
        assert!(got.contains(&(2, Point2::new(-1.0, -1.0))));
        assert!(got.contains(&(2, Point2::new(99.0, -1.0))));
        assert!(got.contains(&(2, Point2::new(-1.0, 49.0))));
    }
}
