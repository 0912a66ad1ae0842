//! The published input domain and its validator.
//!
//! Within these bounds every predicate is exact: squares and fourth powers of
//! coordinates neither overflow nor underflow in the float filter's fallback, and the
//! exact integer fallback ([`super::bigint`]) has room for every product it forms.

use super::{Point2, Point3, WeightedPoint};

/// Largest accepted magnitude of a coordinate: 2^500 ≈ 3.27e150.
pub const MAX_COORD: f64 = 3.273_390_607_896_142e150;
/// Smallest accepted nonzero magnitude of a coordinate: 2^-600 ≈ 2.41e-181.
pub const MIN_COORD: f64 = 2.409_919_865_102_884e-181;
/// Largest accepted magnitude of a weight: 2^1000 = MAX_COORD².
pub const MAX_WEIGHT: f64 = MAX_COORD * MAX_COORD;
/// Weights have no lower bound: any finite weight of magnitude at most [`MAX_WEIGHT`],
/// subnormal ones included, keeps the exact fallback within its capacity.
pub const MIN_WEIGHT: f64 = 0.0;

/// Which component of an input point was rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    X,
    Y,
    Z,
    W,
}

impl std::fmt::Display for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Field::X => "x",
            Field::Y => "y",
            Field::Z => "z",
            Field::W => "weight",
        })
    }
}

/// A user mistake in the input values.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum InputError {
    #[error("point {index}: {field} is {value}, but every value must be finite")]
    NotFinite {
        index: usize,
        field: Field,
        value: f64,
    },
    #[error(
        "point {index}: {field} = {value:e} is outside the input domain \
         (0 or magnitude in [{min:e}, {max:e}])"
    )]
    OutOfRange {
        index: usize,
        field: Field,
        value: f64,
        min: f64,
        max: f64,
    },
}

fn check(index: usize, field: Field, value: f64, min: f64, max: f64) -> Result<(), InputError> {
    if !value.is_finite() {
        return Err(InputError::NotFinite {
            index,
            field,
            value,
        });
    }
    let m = value.abs();
    if m != 0.0 && !(min..=max).contains(&m) {
        return Err(InputError::OutOfRange {
            index,
            field,
            value,
            min,
            max,
        });
    }
    Ok(())
}

/// Checks one coordinate against the domain.
pub fn validate_coord(index: usize, field: Field, value: f64) -> Result<(), InputError> {
    check(index, field, value, MIN_COORD, MAX_COORD)
}

/// Checks one weight against the domain.
pub fn validate_weight(index: usize, value: f64) -> Result<(), InputError> {
    check(index, Field::W, value, MIN_WEIGHT, MAX_WEIGHT)
}

/// Checks a 2D point; `index` names it in the error.
pub fn validate_point2(index: usize, p: &Point2) -> Result<(), InputError> {
    validate_coord(index, Field::X, p.x)?;
    validate_coord(index, Field::Y, p.y)
}

/// Checks a 3D point; `index` names it in the error.
pub fn validate_point3(index: usize, p: &Point3) -> Result<(), InputError> {
    validate_coord(index, Field::X, p.x)?;
    validate_coord(index, Field::Y, p.y)?;
    validate_coord(index, Field::Z, p.z)
}

/// Checks a weighted point; `index` names it in the error.
pub fn validate_weighted(index: usize, p: &WeightedPoint) -> Result<(), InputError> {
    validate_coord(index, Field::X, p.x)?;
    validate_coord(index, Field::Y, p.y)?;
    validate_weight(index, p.w)
}

/// Checks every point; the error names the first bad one.
pub fn validate_weighted_points(points: &[WeightedPoint]) -> Result<(), InputError> {
    points
        .iter()
        .enumerate()
        .try_for_each(|(i, p)| validate_weighted(i, p))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants_are_the_documented_powers_of_two() {
        assert_eq!(MAX_COORD, 2f64.powi(500));
        assert_eq!(MIN_COORD, 2f64.powi(-600));
        assert_eq!(MAX_WEIGHT, 2f64.powi(1000));
    }

    #[test]
    fn errors_name_the_index_and_field() {
        let pts = [
            WeightedPoint::new(0.0, 1.0, 0.0),
            WeightedPoint::new(f64::NAN, 1.0, 0.0),
        ];
        let e = validate_weighted_points(&pts).unwrap_err();
        assert!(matches!(
            e,
            InputError::NotFinite {
                index: 1,
                field: Field::X,
                ..
            }
        ));
        assert!(e.to_string().contains("point 1"));
        let e = validate_weighted(7, &WeightedPoint::new(1.0, 1e200, 0.0)).unwrap_err();
        assert!(matches!(
            e,
            InputError::OutOfRange {
                index: 7,
                field: Field::Y,
                ..
            }
        ));
        assert!(validate_weighted(0, &WeightedPoint::new(1e-200, 0.0, 0.0)).is_err());
        assert!(validate_weighted(0, &WeightedPoint::new(1e-170, 0.0, 1e-320)).is_ok());
        assert!(validate_weighted(0, &WeightedPoint::new(1e150, -1e-150, 1e300)).is_ok());
    }
}
