//! `powerpack cells`: power cells restricted to a shape, as CSV and a picture.

use super::*;

pub(crate) fn cells(
    name: Option<&str>,
    polygon: Option<&Path>,
    sites: &Path,
    csv: Option<&Path>,
    svg: Option<&Path>,
) -> Result<(), CliError> {
    let domain = load_domain(name, polygon)?;
    let text = read_input(sites)?;
    let pts = points::parse(&text).map_err(|source| CliError::Points {
        path: sites.display().to_string(),
        source,
    })?;
    let t = RegularTriangulation::new(&pts)?;
    t.validate()?;
    let d = t.restricted_to(&domain);
    let mut out = String::from("site,area,cx,cy,pieces,neighbours\n");
    for (i, c) in d.cells.iter().enumerate() {
        match c {
            Some(c) => {
                let n: Vec<String> = c.neighbours.iter().map(|e| e.0.to_string()).collect();
                out.push_str(&format!(
                    "{i},{:?},{:?},{:?},{},{}\n",
                    c.area,
                    c.centroid_approx.x,
                    c.centroid_approx.y,
                    c.pieces,
                    n.join(";")
                ));
            }
            None => out.push_str(&format!("{i},0,,,0,\n")),
        }
    }
    eprintln!(
        "cells: {} sites, {} non-empty cells, {} clipped ({} stitched from the boundary trace)",
        pts.len(),
        d.cells.iter().flatten().count(),
        d.clipped_cells,
        d.stitched_cells
    );
    if let Some(path) = svg {
        write_output(
            Some(path),
            &powerpack::io::plots::cells_svg(&domain, &d, &pts),
        )?;
    }
    write_output(csv, &out)
}
