//! The polygon case format of `reference/ss2/cases`: one `x y` vertex per line, `#`
//! comments, and a `hole` line before each hole's vertices. Shared by the skeleton tests
//! and the `skeleton_timing` example.

use powerpack::predicates::Point2;

/// The outer ring and the holes of a case file's text.
pub fn parse_poly(text: &str) -> (Vec<Point2>, Vec<Vec<Point2>>) {
    let mut rings: Vec<Vec<Point2>> = vec![Vec::new()];
    for line in text.lines() {
        let line = line.split('#').next().unwrap().trim();
        if line.is_empty() {
            continue;
        }
        if line == "hole" {
            rings.push(Vec::new());
            continue;
        }
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|t| t.parse().unwrap())
            .collect();
        rings.last_mut().unwrap().push(Point2::new(v[0], v[1]));
    }
    let outer = rings.remove(0);
    (outer, rings)
}
