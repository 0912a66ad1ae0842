//! The benchmark silhouettes of `assets/shapes`, compiled into the binary.

use super::error::DomainError;
use super::Domain;

/// Name and shape JSON of each embedded shape, in the paper's table order.
const SHAPES: [(&str, &str); 7] = [
    ("bunny", include_str!("../../assets/shapes/bunny.json")),
    ("dragon", include_str!("../../assets/shapes/dragon.json")),
    ("horse", include_str!("../../assets/shapes/horse.json")),
    ("woody", include_str!("../../assets/shapes/woody.json")),
    ("teapot", include_str!("../../assets/shapes/teapot.json")),
    ("spot", include_str!("../../assets/shapes/spot.json")),
    ("cow", include_str!("../../assets/shapes/cow.json")),
];

const NAMES: [&str; 7] = {
    let mut names = [""; 7];
    let mut i = 0;
    while i < SHAPES.len() {
        names[i] = SHAPES[i].0;
        i += 1;
    }
    names
};

/// The names of the embedded shapes: bunny, dragon, horse, woody, teapot, spot, cow.
pub fn embedded_names() -> &'static [&'static str] {
    &NAMES
}

/// `(name, vertices, holes, area)` of every embedded shape, for `powerpack shapes`.
///
/// # Panics
/// Never for the shipped assets (a test loads them all); a broken asset is a bug.
pub fn embedded_summary() -> Vec<(&'static str, usize, usize, f64)> {
    SHAPES
        .iter()
        .map(|&(name, _)| {
            let d = Domain::embedded(name).expect("embedded shapes are valid (this is a bug)");
            (name, d.vertex_count(), d.holes().len(), d.area())
        })
        .collect()
}

impl Domain {
    /// An embedded shape by name (ASCII case ignored), validated like any input.
    ///
    /// # Errors
    /// [`DomainError::UnknownShape`] listing the known names.
    pub fn embedded(name: &str) -> Result<Domain, DomainError> {
        let (known, json) = SHAPES
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name.trim()))
            .ok_or_else(|| DomainError::UnknownShape {
                name: name.to_string(),
                known: NAMES.to_vec(),
            })?;
        let domain = Domain::from_shape_json(json)?;
        Ok(match domain.name() {
            Some(_) => domain,
            None => domain.with_name(*known),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_match_the_files() {
        for name in embedded_names() {
            assert_eq!(Domain::embedded(name).unwrap().name(), Some(*name));
        }
        assert!(Domain::embedded("Bunny").is_ok());
        let e = Domain::embedded("rabbit").unwrap_err();
        assert!(e.to_string().contains("bunny, dragon, horse"), "{e}");
    }
}
