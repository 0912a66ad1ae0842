//! Periodic cells: the rectangle `[0, width) x [0, height)` whose opposite sides are
//! glued, the domain of representative-volume packings (Yade's periodic cell, LIGGGHTS
//! `boundary p p`).
//!
//! A disc centred at `c` stands for all its images `c + (i width, j height)`. Distances
//! use the minimum image. Every shift is a multiple of the stored `width` and `height`,
//! and the exact tests take it as an input ([`crate::predicates::disc_separation_shifted`]),
//! so no image is ever rounded where a decision depends on it.

use crate::predicates::{domain as input_domain, Point2};

/// The period of a periodic [`super::Domain`]: opposite sides of the rectangle
/// `[0, width) x [0, height)` are the same line.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Period {
    pub width: f64,
    pub height: f64,
}

/// Why a periodic cell could not be built.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum PeriodError {
    #[error(
        "periodic cell {width} x {height}: {side} must be a finite number > 0 \
         (and at most {max:e})",
        max = input_domain::MAX_COORD
    )]
    BadSide {
        side: &'static str,
        width: f64,
        height: f64,
    },
}

impl Period {
    /// A period, checked: both sides finite, `> 0` and in the predicates' input domain.
    ///
    /// # Errors
    /// [`PeriodError::BadSide`] names the first bad side.
    pub fn new(width: f64, height: f64) -> Result<Period, PeriodError> {
        for (side, v) in [("the width", width), ("the height", height)] {
            let ok = v.is_finite()
                && v > 0.0
                && (input_domain::MIN_COORD..=input_domain::MAX_COORD).contains(&v);
            if !ok {
                return Err(PeriodError::BadSide {
                    side,
                    width,
                    height,
                });
            }
        }
        Ok(Period { width, height })
    }

    /// `width * height`, a float construction.
    pub fn area(&self) -> f64 {
        self.width * self.height
    }

    /// Whether `q` lies in the half-open cell `[0, width) x [0, height)`: exact
    /// comparisons (NaN is not in it).
    pub fn holds(&self, q: &Point2) -> bool {
        q.x >= 0.0 && q.x < self.width && q.y >= 0.0 && q.y < self.height
    }

    /// The image of `q` in the cell, a float construction (`q` finite). The result
    /// passes [`Period::holds`].
    pub fn wrap(&self, q: &Point2) -> Point2 {
        Point2::new(wrap1(q.x, self.width), wrap1(q.y, self.height))
    }

    /// The shift `(i width, j height)`, `i, j` in `-1..=1`, that takes `b` nearest to
    /// `a` (minimum image, float choice; for points of the cell).
    pub fn nearest_shift(&self, a: &Point2, b: &Point2) -> Point2 {
        Point2::new(near1(a.x - b.x, self.width), near1(a.y - b.y, self.height))
    }

    /// The minimum-image difference `a - b` (a float construction).
    pub fn delta(&self, a: &Point2, b: &Point2) -> Point2 {
        let s = self.nearest_shift(a, b);
        Point2::new(a.x - b.x - s.x, a.y - b.y - s.y)
    }

    /// The nine shifts `(i width, j height)`, `i, j` in `-1..=1`, `(0, 0)` first: every
    /// image of a disc of the cell that can reach another when the discs are smaller
    /// than half the cell.
    pub fn shifts(&self) -> [Point2; 9] {
        let mut out = [Point2::new(0.0, 0.0); 9];
        let mut k = 1;
        for j in [-1.0, 0.0, 1.0] {
            for i in [-1.0, 0.0, 1.0] {
                if i != 0.0 || j != 0.0 {
                    out[k] = Point2::new(i * self.width, j * self.height);
                    k += 1;
                }
            }
        }
        out
    }
}

/// `v` taken into `[0, p)` (float construction).
fn wrap1(v: f64, p: f64) -> f64 {
    let w = v - p * (v / p).floor();
    // Rounding can land on `p` itself (for `v` just below a multiple of `p`).
    if w >= p || w < 0.0 {
        0.0
    } else {
        w
    }
}

/// The multiple of `p` in `{-p, 0, p}` nearest to `d`.
fn near1(d: f64, p: f64) -> f64 {
    if d > 0.5 * p {
        p
    } else if d < -0.5 * p {
        -p
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_sides_are_refused() {
        for (w, h) in [
            (0.0, 1.0),
            (1.0, -2.0),
            (f64::NAN, 1.0),
            (1.0, f64::INFINITY),
        ] {
            assert!(Period::new(w, h).is_err(), "{w} {h}");
        }
        assert!(Period::new(3.0, 2.0).is_ok());
    }

    #[test]
    fn wrap_lands_in_the_cell_and_min_image_is_short() {
        let p = Period::new(10.0, 4.0).unwrap();
        for (x, y) in [(-0.5, 4.0), (10.0, -1e-17), (25.25, 3.999), (-1e-300, 0.0)] {
            assert!(p.holds(&p.wrap(&Point2::new(x, y))), "{x} {y}");
        }
        let d = p.delta(&Point2::new(9.5, 0.5), &Point2::new(0.5, 3.5));
        assert_eq!((d.x, d.y), (-1.0, 1.0));
    }
}
