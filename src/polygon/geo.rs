//! Conversions from and to `geo-types` (feature `geo-types`).

use super::{Domain, DomainError};
use crate::power::RestrictedCell;
use crate::predicates::Point2;

fn ring_points(ring: &geo_types::LineString<f64>) -> Vec<Point2> {
    let mut pts: Vec<Point2> = ring.coords().map(|c| Point2::new(c.x, c.y)).collect();
    // geo-types rings repeat their first point at the end; ours do not.
    if pts.len() > 1 && pts.first() == pts.last() {
        pts.pop();
    }
    pts
}

fn line_string(ring: &[Point2]) -> geo_types::LineString<f64> {
    let mut coords: Vec<geo_types::Coord<f64>> = ring
        .iter()
        .map(|p| geo_types::Coord { x: p.x, y: p.y })
        .collect();
    if let Some(&first) = coords.first() {
        coords.push(first);
    }
    geo_types::LineString(coords)
}

/// A polygon with holes, validated exactly as [`Domain::new`] does.
impl TryFrom<&geo_types::Polygon<f64>> for Domain {
    type Error = DomainError;

    fn try_from(p: &geo_types::Polygon<f64>) -> Result<Self, Self::Error> {
        Domain::new(
            ring_points(p.exterior()),
            p.interiors().iter().map(ring_points).collect(),
        )
    }
}

impl From<&Domain> for geo_types::Polygon<f64> {
    fn from(d: &Domain) -> Self {
        geo_types::Polygon::new(
            line_string(d.outer()),
            d.holes().iter().map(|h| line_string(h)).collect(),
        )
    }
}

impl RestrictedCell {
    /// The cell as a `MultiPolygon`, one polygon per piece with its holes (rings closed,
    /// outer rings counterclockwise, holes clockwise); see
    /// [`RestrictedCell::polygons_approx`].
    pub fn to_multi_polygon(&self) -> geo_types::MultiPolygon<f64> {
        geo_types::MultiPolygon(
            self.polygons_approx()
                .iter()
                .map(|(outer, holes)| {
                    geo_types::Polygon::new(
                        line_string(outer),
                        holes.iter().map(|h| line_string(h)).collect(),
                    )
                })
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::power::RegularTriangulation;
    use crate::predicates::WeightedPoint;

    fn square_with_hole() -> geo_types::Polygon<f64> {
        let ring = |pts: &[(f64, f64)]| {
            geo_types::LineString(
                pts.iter()
                    .map(|&(x, y)| geo_types::Coord { x, y })
                    .collect(),
            )
        };
        geo_types::Polygon::new(
            ring(&[
                (0.0, 0.0),
                (10.0, 0.0),
                (10.0, 10.0),
                (0.0, 10.0),
                (0.0, 0.0),
            ]),
            vec![ring(&[
                (4.0, 4.0),
                (6.0, 4.0),
                (6.0, 6.0),
                (4.0, 6.0),
                (4.0, 4.0),
            ])],
        )
    }

    #[test]
    fn a_polygon_with_a_hole_round_trips() {
        let p = square_with_hole();
        let d = Domain::try_from(&p).unwrap();
        assert_eq!(d.area(), 96.0);
        assert_eq!(d.holes().len(), 1);
        let back = geo_types::Polygon::from(&d);
        assert_eq!(Domain::try_from(&back).unwrap().area(), 96.0);
    }

    #[test]
    fn a_bad_polygon_is_a_typed_error() {
        let bow = geo_types::Polygon::new(
            geo_types::LineString::from(vec![(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)]),
            vec![],
        );
        assert!(Domain::try_from(&bow).is_err());
    }

    /// One site: its cell is the whole domain, hole included.
    #[test]
    fn a_cell_with_a_hole_is_one_polygon_with_one_interior() {
        let d = Domain::try_from(&square_with_hole()).unwrap();
        let tri = RegularTriangulation::new(&[WeightedPoint::new(1.0, 1.0, 0.0)]).unwrap();
        let diagram = tri.restricted_to(&d);
        let cell = diagram.cells[0].as_ref().unwrap();
        let mp = cell.to_multi_polygon();
        assert_eq!(mp.0.len(), 1);
        assert_eq!(mp.0[0].interiors().len(), 1);
        assert_eq!(mp.0[0].exterior().0.first(), mp.0[0].exterior().0.last());
    }
}
