//! The `powerpack` command-line tool.

use clap::{Parser, Subcommand};
use powerpack::io::{points, triangulation_text::TriangulationText};
use powerpack::power::RegularTriangulation;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Exact power diagrams and dense multi-sized particle packings.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Regular triangulation of weighted points (`x y w` per line), written in the
    /// canonical text format (sorted, counterclockwise faces, smallest index first).
    Triangulate {
        /// Weighted points file; `-` reads standard input.
        #[arg(long, short)]
        input: PathBuf,
        /// Output file (default: standard output). Written whole or not at all.
        #[arg(long, short)]
        output: Option<PathBuf>,
        /// Print counts and timings to standard error.
        #[arg(long)]
        stats: bool,
        /// Skip the exact self-check before writing (for benchmarks).
        #[arg(long)]
        no_validate: bool,
    },
    /// List the embedded shapes (usable by name wherever a polygon is expected).
    Shapes,
    /// Maximum inscribed circle of a polygon: prints `cx cy r`.
    Mic {
        /// An embedded shape name.
        name: Option<String>,
        /// A polygon file (shape JSON, GeoJSON, WKT or SVG).
        #[arg(long)]
        polygon: Option<PathBuf>,
        /// Print a JSON object instead (with the optimality gap and certification shrink).
        #[arg(long)]
        json: bool,
    },
    /// Straight skeleton of a polygon: prints node and arc counts and the deepest node.
    Skeleton {
        /// An embedded shape name.
        name: Option<String>,
        /// A polygon file (shape JSON, GeoJSON, WKT or SVG).
        #[arg(long)]
        polygon: Option<PathBuf>,
        /// Draw the skeleton over the polygon into this SVG file.
        #[arg(long)]
        svg: Option<PathBuf>,
    },
    /// Power cells of weighted sites restricted to a shape: one CSV row per input site,
    /// `site,area,cx,cy,pieces,neighbours` (neighbours `;`-separated; empty cells have
    /// area 0).
    Cells {
        /// An embedded shape name (see `powerpack shapes`).
        name: Option<String>,
        /// A polygon file (shape JSON, GeoJSON, WKT or SVG) instead of a name.
        #[arg(long)]
        polygon: Option<PathBuf>,
        /// Weighted sites, `x y w` per line.
        #[arg(long)]
        sites: PathBuf,
        /// CSV output file (default: standard output). Written whole or not at all.
        #[arg(long)]
        csv: Option<PathBuf>,
    },
}

/// A failure the user can act on: printed as one message, exit status 2.
#[derive(Debug, thiserror::Error)]
enum CliError {
    #[error("cannot read {path}: {source}")]
    Read {
        path: String,
        source: std::io::Error,
    },
    #[error("{path}: {source}")]
    Points {
        path: String,
        source: points::PointsError,
    },
    #[error("{0}")]
    Input(#[from] powerpack::predicates::InputError),
    #[error("cannot write {path}: {source}")]
    Write {
        path: String,
        source: std::io::Error,
    },
    #[error(transparent)]
    Bug(#[from] powerpack::power::ValidationError),
    #[error("{0}")]
    Domain(#[from] powerpack::polygon::DomainError),
    #[error("give a shape name or --polygon FILE (not both)")]
    ShapeChoice,
    #[error("{0}")]
    Mic(#[from] powerpack::skeleton::MicError),
    #[error("{0}")]
    Skeleton(#[from] powerpack::skeleton::SkeletonError),
}

fn read_input(path: &Path) -> Result<String, CliError> {
    let name = path.display().to_string();
    if name == "-" {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut std::io::stdin(), &mut s)
            .map_err(|source| CliError::Read { path: name, source })?;
        return Ok(s);
    }
    std::fs::read_to_string(path).map_err(|source| CliError::Read { path: name, source })
}

/// Writes `text` to `path` atomically (a temporary file renamed into place), so a failed
/// run never leaves a partial file. Non-regular targets such as `/dev/null` are written
/// directly.
fn write_output(path: Option<&Path>, text: &str) -> Result<(), CliError> {
    let Some(path) = path else {
        let mut out = std::io::stdout().lock();
        return out
            .write_all(text.as_bytes())
            .map_err(|source| CliError::Write {
                path: "standard output".into(),
                source,
            });
    };
    let err = |source| CliError::Write {
        path: path.display().to_string(),
        source,
    };
    if path.exists() && !path.is_file() {
        return std::fs::write(path, text).map_err(err);
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(err)?;
    tmp.write_all(text.as_bytes()).map_err(err)?;
    tmp.persist(path).map_err(|e| err(e.error))?;
    Ok(())
}

fn triangulate(
    input: &Path,
    output: Option<&Path>,
    stats: bool,
    validate: bool,
) -> Result<(), CliError> {
    let text = read_input(input)?;
    let t0 = Instant::now();
    let pts = points::parse(&text).map_err(|source| CliError::Points {
        path: input.display().to_string(),
        source,
    })?;
    let parse_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let t = RegularTriangulation::new(&pts)?;
    let build_s = t1.elapsed().as_secs_f64();
    let t2 = Instant::now();
    if validate {
        t.validate()?;
    }
    let validate_s = t2.elapsed().as_secs_f64();
    let out = TriangulationText::of(&t);
    if stats {
        let s = t.stats();
        eprintln!("sites {}", t.num_sites());
        eprintln!("dimension {}", t.dimension());
        eprintln!("vertices {}", out.vertices.len());
        eprintln!("hidden {}", out.hidden.len());
        eprintln!("faces {}", out.faces.len());
        eprintln!("walk_steps {}", s.walk_steps);
        eprintln!("parse_seconds {parse_s:.6}");
        eprintln!("build_seconds {build_s:.6}");
        if validate {
            eprintln!("validate_seconds {validate_s:.6}");
        }
    }
    write_output(output, &out.to_string())
}

fn load_domain(
    name: Option<&str>,
    polygon: Option<&Path>,
) -> Result<powerpack::polygon::Domain, CliError> {
    use powerpack::polygon::Domain;
    match (name, polygon) {
        (Some(n), None) => Ok(Domain::embedded(n)?),
        (None, Some(p)) => Ok(Domain::from_file(p)?),
        _ => Err(CliError::ShapeChoice),
    }
}

fn cells(
    name: Option<&str>,
    polygon: Option<&Path>,
    sites: &Path,
    csv: Option<&Path>,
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
                    c.rings_approx.len(),
                    n.join(";")
                ));
            }
            None => out.push_str(&format!("{i},0,,,0,\n")),
        }
    }
    eprintln!(
        "cells: {} sites, {} non-empty cells, {} clipped",
        pts.len(),
        d.cells.iter().flatten().count(),
        d.clipped_cells
    );
    write_output(csv, &out)
}

fn mic(name: Option<&str>, polygon: Option<&Path>, json: bool) -> Result<(), CliError> {
    let domain = load_domain(name, polygon)?;
    let c = powerpack::skeleton::polygon_mic(domain.outer(), domain.holes())?;
    if json {
        println!(
            "{}",
            serde_json::json!({
                "cx": c.center_approx.x,
                "cy": c.center_approx.y,
                "r": c.radius,
                "gap": c.gap,
                "shrink": c.shrink,
            })
        );
    } else {
        println!(
            "{:?} {:?} {:?}",
            c.center_approx.x, c.center_approx.y, c.radius
        );
    }
    Ok(())
}

fn skeleton(
    name: Option<&str>,
    polygon: Option<&Path>,
    svg: Option<&Path>,
) -> Result<(), CliError> {
    let domain = load_domain(name, polygon)?;
    let s = powerpack::skeleton::StraightSkeleton::new(domain.outer(), domain.holes())?;
    s.validate()?;
    println!("nodes {}", s.nodes.len());
    println!("arcs {}", s.arcs.len());
    if let Some(d) = s.deepest_node() {
        println!(
            "deepest {:?} {:?} time {:?}",
            d.position_approx.x, d.position_approx.y, d.time
        );
    }
    match svg {
        Some(path) => write_output(Some(path), &s.to_svg()),
        None => Ok(()),
    }
}

fn shapes() {
    println!(
        "{:<8} {:>8} {:>6} {:>14}",
        "name", "vertices", "holes", "area"
    );
    for (name, vertices, holes, area) in powerpack::polygon::embedded_summary() {
        println!("{name:<8} {vertices:>8} {holes:>6} {area:>14.1}");
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Triangulate {
            input,
            output,
            stats,
            no_validate,
        } => triangulate(input, output.as_deref(), *stats, !*no_validate),
        Command::Cells {
            name,
            polygon,
            sites,
            csv,
        } => cells(name.as_deref(), polygon.as_deref(), sites, csv.as_deref()),
        Command::Mic {
            name,
            polygon,
            json,
        } => mic(name.as_deref(), polygon.as_deref(), *json),
        Command::Skeleton { name, polygon, svg } => {
            skeleton(name.as_deref(), polygon.as_deref(), svg.as_deref())
        }
        Command::Shapes => {
            shapes();
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("powerpack: error: {e}");
            ExitCode::from(2)
        }
    }
}
