//! `powerpack triangulate`: the regular triangulation of a points file, checked exactly, in the canonical text format.

use super::*;
use powerpack::io::triangulation_text::write_canonical;

pub(crate) fn triangulate(
    input: &Path,
    output: Option<&Path>,
    stats: bool,
    validate: bool,
) -> Result<(), CliError> {
    let t0 = Instant::now();
    let pts = read_points(input)?;
    let parse_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    // Owned: the points move into the triangulation rather than being copied.
    let t = RegularTriangulation::from_points(pts)?;
    let build_s = t1.elapsed().as_secs_f64();
    let t2 = Instant::now();
    if validate {
        t.validate()?;
    }
    let validate_s = t2.elapsed().as_secs_f64();
    if stats {
        let s = t.stats();
        let n = t.num_sites();
        let vertices = (0..n).filter(|&i| t.is_vertex(i)).count();
        eprintln!("sites {n}");
        eprintln!("dimension {}", t.dimension());
        eprintln!("vertices {vertices}");
        eprintln!("hidden {}", n - vertices);
        eprintln!("faces {}", t.num_triangles());
        eprintln!("walk_steps {}", s.walk_steps);
        eprintln!("parse_seconds {parse_s:.6}");
        eprintln!("build_seconds {build_s:.6}");
        if validate {
            eprintln!("validate_seconds {validate_s:.6}");
        }
    }
    let t3 = Instant::now();
    write_output_with(output, |w| write_canonical(t, w))?;
    if stats {
        eprintln!("write_seconds {:.6}", t3.elapsed().as_secs_f64());
    }
    Ok(())
}
