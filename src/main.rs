//! The `powerpack` command-line tool.

use clap::{Parser, Subcommand};
use powerpack::io::{points, triangulation_text::write_canonical};
use powerpack::power::RegularTriangulation;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Writes to standard output with `write!` or `writeln!`; a reader that has gone (a
/// closed pipe, as in `| head`) ends the program quietly instead of a panic. Output
/// files are complete by then.
macro_rules! emit {
    ($mac:ident, $($arg:tt)*) => {{
        if let Err(e) = $mac!(std::io::stdout().lock(), $($arg)*) {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                std::process::exit(0);
            }
            eprintln!("powerpack: cannot write to standard output: {e}");
            std::process::exit(1);
        }
    }};
}

macro_rules! out {
    ($($arg:tt)*) => { emit!(write, $($arg)*) };
}

macro_rules! outln {
    ($($arg:tt)*) => { emit!(writeln, $($arg)*) };
}

/// Exact power diagrams and dense multi-sized particle packings.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Sample non-overlapping discs that fill a shape and follow a size distribution.
    /// Writes particles.csv, summary.json, packing.svg, history.csv, porosity.svg and
    /// psd.svg into the output folder.
    Sample {
        /// An embedded shape name (see `powerpack shapes`). Default: bunny.
        name: Option<String>,
        /// A polygon file (shape JSON, GeoJSON, WKT or SVG) instead of a name.
        #[arg(long)]
        polygon: Option<PathBuf>,
        /// Size distribution: a spec `p:a-b,...`, a preset (paper, small-rich, mono40,
        /// uniform, trimodal) or a CSV file of the cumulative distribution `radius,F`.
        #[arg(long, default_value = "paper")]
        psd: String,
        /// Method: ours (default), paper, or a baseline: poisson, sph, front. The
        /// baselines poisson and sph also write particles_unfixed.csv (the packing before
        /// the overlap fix).
        #[arg(long, default_value = "ours")]
        method: String,
        /// What ours starts its jamming stage from: front (an advancing-front packing,
        /// the default and the densest) or diagram (the capacity-constrained power
        /// diagram, --iterations of it).
        #[arg(long, default_value = "front")]
        start: String,
        /// Maximum iterations of the power-diagram stage (default: 60 for ours with
        /// --start diagram, the paper's 3000 for paper; ignored by --start front and by
        /// the baselines, which have their own stopping rules).
        #[arg(long)]
        iterations: Option<usize>,
        /// Number of sites (default: sized from the distribution for ours; for paper the
        /// authors' 250).
        #[arg(long)]
        initial: Option<usize>,
        /// Paper only: keep iterating after the run froze (every iteration appending
        /// sites and removing exactly those), as the authors' code does. By default the
        /// run stops 20 iterations into the freeze and reports where it began.
        #[arg(long)]
        run_frozen: bool,
        /// Random seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Independent attempts run in parallel, the best kept (ours only; default: up to 8,
        /// fewer for larger problems).
        #[arg(long)]
        attempts: Option<usize>,
        /// Slower and denser on large packings (ours only): every compression level
        /// relaxes every disc, and a relaxation gets 100 steps, not 25, to cut its worst
        /// overlap by 1 %. The bunny scaled to 12 400 particles: porosity 0.111 in 57 s of
        /// CPU, against 0.116 in 14 s by default.
        #[arg(long)]
        thorough: bool,
        /// Output folder (default: powerpack-out/NAME).
        #[arg(long)]
        out: Option<PathBuf>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Also export the packing (liggghts, yade, vtk, csv, json; repeat or
        /// comma-separate) into OUT/export after the normal outputs.
        #[arg(long, value_name = "FORMAT")]
        export: Vec<String>,
        /// Length scale of the exports (file units times S).
        #[arg(long, default_value_t = 1.0, value_name = "S")]
        export_scale: f64,
    },
    /// Write a packing for a simulator: liggghts (read_data file and input script),
    /// yade (`x y z r` text), vtk (`.vtp` PolyData), csv or json.
    Export {
        /// A run folder: reads RUN_DIR/particles.csv.
        run_dir: Option<PathBuf>,
        /// A particles CSV instead of a run folder.
        #[arg(long)]
        particles: Option<PathBuf>,
        /// liggghts, yade, vtk, csv or json.
        #[arg(long)]
        format: String,
        /// Output folder (default: the input's folder + `/export`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Every length (positions, radii) is multiplied by S; the LIGGGHTS script is in
        /// SI units, so 0.001 reads the embedded shapes' units as millimetres.
        #[arg(long, default_value_t = 1.0, value_name = "S")]
        scale: f64,
    },
    /// Settle a packing under gravity in LIGGGHTS (2D, Hertz, density 2500) and judge
    /// it by its energy balance: STABLE, STORED_ENERGY or EXPLODES. Writes dem.json and
    /// dem_energy.svg into RUN_DIR.
    DemCheck {
        /// A run folder: reads RUN_DIR/particles.csv, writes the results there.
        run_dir: PathBuf,
        /// Check this particles CSV instead (results named dem_STEM.json).
        #[arg(long)]
        particles: Option<PathBuf>,
        /// Check RUN_DIR/particles_unfixed.csv (a baseline before its overlap fix).
        #[arg(long, conflicts_with = "particles")]
        unfixed: bool,
        /// Time steps of 5e-5 s.
        #[arg(long, default_value_t = 20_000)]
        steps: usize,
        /// File units times S are metres.
        #[arg(long, default_value_t = 0.001, value_name = "S")]
        scale: f64,
        /// The LIGGGHTS executable.
        #[arg(long, default_value = "liggghts")]
        liggghts: String,
        /// Young's modulus of the discs and walls, Pa.
        #[arg(long, value_name = "PA")]
        youngs: Option<f64>,
        /// Multiply every radius by F first (e.g. 1.15): a deliberately overlapping
        /// packing, to see what an unstable one looks like (results tagged `_inflated`).
        #[arg(long, value_name = "F")]
        inflate: Option<f64>,
        /// Also draw these earlier results (dem*.json) in the energy picture.
        #[arg(long, value_name = "JSON")]
        compare: Vec<PathBuf>,
        /// Keep LIGGGHTS's files (in.liggghts, particles.data, log, dump) in DIR.
        #[arg(long, value_name = "DIR")]
        keep: Option<PathBuf>,
    },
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
    /// Every method (ours, paper, poisson, sph, front) on every shape, in parallel:
    /// writes table.md (with the paper's Table 1 beside), table.json and
    /// contact-sheet.svg into the output folder.
    Table {
        /// Shapes, comma-separated: embedded names or polygon files (default: all
        /// embedded shapes).
        #[arg(long)]
        shapes: Option<String>,
        /// Methods, comma-separated (default: ours,paper,poisson,sph,front).
        #[arg(long)]
        methods: Option<String>,
        /// Size distribution: a spec, a preset or a CDF file (as for `sample`).
        #[arg(long, default_value = "paper")]
        psd: String,
        /// Random seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output folder (default: powerpack-out/table).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run time against error: ours (with its power-diagram start) and paper at several
    /// iteration budgets on every shape; writes pareto.md, pareto.csv and pareto.svg into
    /// the output folder.
    Pareto {
        /// Shapes, comma-separated: embedded names or polygon files (default: all
        /// embedded shapes).
        #[arg(long)]
        shapes: Option<String>,
        /// Iteration budgets, comma-separated.
        #[arg(long, default_value = "30,100,300,1000,3000")]
        budgets: String,
        /// Size distribution: a spec, a preset or a CDF file (as for `sample`).
        #[arg(long, default_value = "paper")]
        psd: String,
        /// Random seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output folder (default: powerpack-out/pareto).
        #[arg(long)]
        out: Option<PathBuf>,
    },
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
        /// Weighted skeleton: one weight (the edge's speed) per edge, as a file or a
        /// comma-separated list, numbers separated by commas or white space. Edge `i`
        /// runs from vertex `i` to the next as the polygon file lists them, outer ring
        /// first, then each hole's, whichever way each ring turns (a closing vertex equal
        /// to the first is not a vertex). A file of that name is read first; otherwise
        /// the text is the list.
        #[arg(long, value_name = "FILE_OR_LIST")]
        weights: Option<String>,
        /// Write every event node to this file: a `nodes N` line, then `x y time` per
        /// node, sorted (the format of the CGAL harnesses reference/cgal/ss2*.cpp).
        #[arg(long, value_name = "FILE")]
        nodes: Option<PathBuf>,
        /// Write the whole skeleton to this file as JSON: nodes (position, time, input
        /// vertex), arcs (endpoints, the edge or wall on each side) and the face of every
        /// edge, vertices and edges numbered as for `--weights`.
        #[arg(long, value_name = "FILE")]
        json: Option<PathBuf>,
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
        /// Draw the cells over the domain into this SVG file.
        #[arg(long)]
        svg: Option<PathBuf>,
    },
    /// Adversarial stress suite: generates degenerate and extreme inputs, runs the whole
    /// pipeline (triangulation, restricted cells, MICs) on each, checks every result
    /// exactly, and compares with naive float-predicate variants of the same stages
    /// (triangulation, restriction, MIC). Prints the stability
    /// table; exits non-zero if any of our results is invalid or panics.
    Stress {
        /// Number of cases.
        #[arg(long, default_value_t = 10_000)]
        cases: u64,
        /// Random seed (case k depends only on the seed and k).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Index of the first case (replay case K with `--start K --cases 1`).
        #[arg(long, default_value_t = 0)]
        start: u64,
        /// Only these generators (repeat or comma-separate; default all): int-grid,
        /// half-grid, circle, near-collinear, duplicates, hiding-weights, tiny, huge,
        /// domain-boundary, needle-domain.
        #[arg(long, value_delimiter = ',')]
        generator: Vec<String>,
        /// Skip the naive-predicate comparison.
        #[arg(long)]
        no_naive: bool,
        /// Also write the markdown table to this file.
        #[arg(long)]
        markdown: Option<PathBuf>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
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
    Psd(#[from] powerpack::optimize::psd::PsdError),
    #[error("{0}")]
    Sample(#[from] powerpack::optimize::sampler::SampleError),
    #[error("unknown method `{0}`: use ours, paper, poisson, sph or front")]
    Method(String),
    #[error("unknown start `{0}`: use front or diagram")]
    Start(String),
    #[error("{0}")]
    Baseline(#[from] powerpack::baselines::BaselineError),
    #[error("{0}")]
    Table(#[from] powerpack::baselines::table::TableError),
    #[error("--budgets: `{0}` is not a list of positive whole numbers")]
    Budgets(String),
    #[error("--shapes: the list is empty")]
    NoShapes,
    #[error("{0}")]
    Skeleton(#[from] powerpack::skeleton::SkeletonError),
    #[error("--weights: `{0}` is not a number")]
    Weights(String),
    #[error("unknown generator `{0}`: use one of {1}")]
    Generator(String, String),
    #[error("{0} stress cases gave an invalid result or panicked (listed above)")]
    StressFailed(u64),
    #[error("{0}")]
    Export(#[from] powerpack::io::export::ExportError),
    #[error("{path}: {source}")]
    Particles {
        path: String,
        source: powerpack::io::particles::ParticlesError,
    },
    #[error("give a run folder or --particles FILE (not both)")]
    ParticlesChoice,
    #[error("{0}")]
    Dem(#[from] powerpack::dem::DemError),
    #[error("{path}: not a dem-check result: {message}")]
    DemJson { path: String, message: String },
    #[error("--inflate must be a finite number > 0, found {0}")]
    Inflate(f64),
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
    write_output_with(path, |w| w.write_all(text.as_bytes()))
}

/// [`write_output`] for text produced piecewise by `write`, through a buffer, so large
/// outputs are never held in memory whole.
fn write_output_with(
    path: Option<&Path>,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), CliError> {
    let buffered = |inner: &mut dyn Write| {
        let mut w = std::io::BufWriter::with_capacity(1 << 16, inner);
        write(&mut w)?;
        w.flush()
    };
    let Some(path) = path else {
        let mut out = std::io::stdout().lock();
        return buffered(&mut out).map_err(|source| {
            // The reader has gone (`| head`): nothing is left to say.
            if source.kind() == std::io::ErrorKind::BrokenPipe {
                std::process::exit(0);
            }
            CliError::Write {
                path: "standard output".into(),
                source,
            }
        });
    };
    let err = |source| CliError::Write {
        path: path.display().to_string(),
        source,
    };
    if path.exists() && !path.is_file() {
        let mut f = std::fs::File::create(path).map_err(err)?;
        return buffered(&mut f).map_err(err);
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(err)?;
    buffered(tmp.as_file_mut()).map_err(err)?;
    // Temporary files are private (0600); a result file should read like any other.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        tmp.as_file()
            .set_permissions(std::fs::Permissions::from_mode(0o644))
            .map_err(err)?;
    }
    tmp.persist(path).map_err(|e| err(e.error))?;
    Ok(())
}

/// Reads a points file (`-` is standard input) line by line.
fn read_points(path: &Path) -> Result<Vec<powerpack::predicates::WeightedPoint>, CliError> {
    let name = path.display().to_string();
    let read_err = |source| CliError::Read {
        path: name.clone(),
        source,
    };
    let parsed = if name == "-" {
        points::parse_reader(std::io::stdin().lock())
    } else {
        let f = std::fs::File::open(path).map_err(read_err)?;
        points::parse_reader(std::io::BufReader::with_capacity(1 << 16, f))
    };
    parsed
        .map_err(read_err)?
        .map_err(|source| CliError::Points {
            path: name.clone(),
            source,
        })
}

fn triangulate(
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
    write_output_with(output, |w| write_canonical(t, w))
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

struct SampleArgs<'a> {
    name: Option<&'a str>,
    polygon: Option<&'a Path>,
    psd: &'a str,
    method: &'a str,
    start: &'a str,
    iterations: Option<usize>,
    initial: Option<usize>,
    run_frozen: bool,
    seed: u64,
    attempts: Option<usize>,
    thorough: bool,
    out: Option<&'a Path>,
    quiet: bool,
    export: &'a [String],
    export_scale: f64,
}

fn sample(a: &SampleArgs) -> Result<(), CliError> {
    use powerpack::io::{particles, plots};
    use powerpack::optimize::psd::Psd;
    use powerpack::optimize::sampler::{self, Method, SampleOptions, Start};
    use std::io::IsTerminal;

    let name = if a.polygon.is_none() {
        Some(a.name.unwrap_or("bunny"))
    } else {
        a.name
    };
    let domain = load_domain(name, a.polygon)?;
    let psd = if Path::new(a.psd).is_file() {
        Psd::from_file(a.psd)?
    } else {
        Psd::parse(a.psd)?
    };
    // Export formats are checked before the (long) run.
    let formats = parse_formats(a.export)?;
    let known =
        a.method == "paper" || powerpack::baselines::Baseline::from_name(a.method).is_some();
    if a.thorough && known {
        eprintln!(
            "powerpack sample: note: --thorough applies to --method ours; {} ignores it",
            a.method
        );
    }
    let method = match a.method {
        "ours" => Method::Ours,
        "paper" => Method::Paper,
        other => match powerpack::baselines::Baseline::from_name(other) {
            Some(b) => return sample_baseline(a, &domain, &psd, b),
            None => return Err(CliError::Method(other.to_string())),
        },
    };
    let start = match a.start {
        "front" => Start::Front,
        "diagram" => Start::Diagram,
        other => return Err(CliError::Start(other.to_string())),
    };
    if method == Method::Ours && start == Start::Front {
        for (given, flag) in [
            (a.iterations.is_some(), "--iterations"),
            (a.initial.is_some(), "--initial"),
        ] {
            if given {
                eprintln!(
                    "powerpack sample: note: {flag} applies to --start diagram (and --method \
                     paper); the default front start ignores it"
                );
            }
        }
    }
    let mut options = SampleOptions::default()
        .with_method(method)
        .with_start(start)
        .with_initial(a.initial)
        .with_seed(a.seed);
    if let Some(k) = a.attempts {
        options.attempts = k;
    }
    if a.run_frozen {
        if method != Method::Paper {
            eprintln!("powerpack sample: note: --run-frozen applies to --method paper only");
        }
        options = options.with_stop_when_frozen(false);
    }
    if a.thorough {
        options.stall_window = 100;
        options.local_below = 0;
    }
    if let Some(n) = a.iterations {
        options = options.with_iterations(n);
    } else if method == Method::Paper {
        // The paper's setting.
        options = options.with_iterations(3000);
    }
    let label = domain.name().unwrap_or("polygon").to_string();
    let dir = a
        .out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| Path::new("powerpack-out").join(&label));
    let bar = if a.quiet || !std::io::stderr().is_terminal() {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new(options.iterations as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} {bar:30} {pos}/{len} iterations  {msg}",
            )
            .expect("a valid template"),
        );
        b
    };
    let t0 = Instant::now();
    let result = sampler::sample_reporting(&domain, &psd, &options, |p| match p {
        sampler::Progress::Iteration(row) => {
            bar.set_position(row.iteration as u64);
            bar.set_message(format!(
                "porosity {:.4}  particles {}",
                row.porosity, row.particles
            ));
        }
        sampler::Progress::Stage(stage) => {
            // The later stages have no count: keep the bar moving while they run.
            bar.enable_steady_tick(std::time::Duration::from_millis(120));
            bar.set_message(stage.to_string());
        }
    })?;
    bar.finish_and_clear();
    let seconds = t0.elapsed().as_secs_f64();
    let m = &result.metrics;
    let summary = serde_json::json!({
        "version": env!("CARGO_PKG_VERSION"),
        "shape": label,
        "domain_area": domain.area(),
        "psd": psd.to_string(),
        "options": &options,
        "metrics": m,
        "iterations": result.iterations,
        "relocated_sites": result.relocated,
        "dropped_particles": result.dropped,
        "shrunk_particles": result.shrunk,
        "paper": result.paper,
        "seconds": seconds,
        "seconds_per_iteration": seconds / result.iterations.max(1) as f64,
    });
    // Everything is computed before anything is written; each file is written whole.
    std::fs::create_dir_all(&dir).map_err(|source| CliError::Write {
        path: dir.display().to_string(),
        source,
    })?;
    let files = [
        ("particles.csv", particles::write_csv(&result.packing)),
        (
            "summary.json",
            serde_json::to_string_pretty(&summary).expect("json") + "\n",
        ),
        ("packing.svg", plots::packing_svg(&domain, &result.packing)),
        ("history.csv", plots::history_csv(&result.history)),
        ("porosity.svg", plots::history_svg(&result.history)),
        ("psd.svg", plots::psd_svg(&psd, &result.packing)),
    ];
    for (file, text) in &files {
        write_output(Some(&dir.join(file)), text)?;
    }
    for f in formats {
        export_files(&result.packing, f, a.export_scale, &dir.join("export"))?;
    }
    let mut lines: Vec<String> = Vec::new();
    lines.push(format!(
        "powerpack sample: {label}, PSD {psd}, method {}",
        a.method
    ));
    lines.push(format!("  particles        {}", m.count));
    lines.push(format!("  porosity         {:.4}", m.porosity));
    lines.push(format!("  size RMSPE       {:.4} (per particle)", m.rmspe));
    lines.push(format!("  bin RMSPE        {:.4}", m.bin_rmspe));
    lines.push(format!("  KS distance      {:.4}", m.ks));
    lines.push(format!("  overlaps         {} (exact check)", m.overlaps));
    if method == Method::Ours && start == Start::Front {
        lines.push(format!(
            "  start            advancing front, then jamming; {seconds:.2} s"
        ));
    } else {
        lines.push(format!(
            "  iterations       {} in {seconds:.2} s",
            result.iterations
        ));
    }
    if let Some(p) = &result.paper {
        lines.push(format!(
            "  sites            {} appended, {} removed, {} moved off an outside centroid",
            p.appended, p.removed, p.rescued
        ));
        if let Some(it) = p.frozen_at {
            let stopped = if options.stop_when_frozen && result.iterations < options.iterations {
                "; stopped there, later iterations would change nothing"
            } else {
                ""
            };
            lines.push(format!(
                "  frozen           from iteration {it}: every append removed at once{stopped}"
            ));
        }
    }
    lines.push(format!("  output           {}", dir.display()));
    // A closed standard output (e.g. piped into `head`) is not an error of the run.
    let mut out = std::io::stdout().lock();
    for l in lines {
        if writeln!(out, "{l}").is_err() {
            break;
        }
    }
    Ok(())
}

fn parse_psd(spec: &str) -> Result<powerpack::optimize::psd::Psd, CliError> {
    use powerpack::optimize::psd::Psd;
    Ok(if Path::new(spec).is_file() {
        Psd::from_file(spec)?
    } else {
        Psd::parse(spec)?
    })
}

fn create_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|source| CliError::Write {
        path: dir.display().to_string(),
        source,
    })
}

/// Prints lines to standard output; a closed standard output (e.g. piped into `head`)
/// is not an error of the run.
fn print_lines(lines: &[String]) {
    let mut out = std::io::stdout().lock();
    for l in lines {
        if writeln!(out, "{l}").is_err() {
            break;
        }
    }
}

fn parse_formats(specs: &[String]) -> Result<Vec<powerpack::io::export::Format>, CliError> {
    let mut formats = Vec::new();
    for part in specs.iter().flat_map(|s| s.split(',')) {
        let f = part.parse()?;
        if !formats.contains(&f) {
            formats.push(f);
        }
    }
    Ok(formats)
}

/// Writes one export into `dir`; every file is computed before any is written.
fn export_files(
    packing: &powerpack::optimize::Packing,
    format: powerpack::io::export::Format,
    scale: f64,
    dir: &Path,
) -> Result<Vec<PathBuf>, CliError> {
    let files = powerpack::io::export::export(packing, format, scale)?;
    std::fs::create_dir_all(dir).map_err(|source| CliError::Write {
        path: dir.display().to_string(),
        source,
    })?;
    let mut written = Vec::new();
    for (name, text) in files {
        let path = dir.join(name);
        write_output(Some(&path), &text)?;
        written.push(path);
    }
    Ok(written)
}

/// The particles file of a command: RUN_DIR/particles.csv or --particles FILE.
fn particles_path(run_dir: Option<&Path>, particles: Option<&Path>) -> Result<PathBuf, CliError> {
    match (run_dir, particles) {
        (Some(d), None) => Ok(d.join("particles.csv")),
        (None, Some(p)) => Ok(p.to_path_buf()),
        _ => Err(CliError::ParticlesChoice),
    }
}

fn read_particles(path: &Path) -> Result<powerpack::optimize::Packing, CliError> {
    powerpack::io::particles::parse_csv(&read_input(path)?).map_err(|source| CliError::Particles {
        path: path.display().to_string(),
        source,
    })
}

fn export(
    run_dir: Option<&Path>,
    particles: Option<&Path>,
    format: &str,
    out: Option<&Path>,
    scale: f64,
) -> Result<(), CliError> {
    let format = format.parse()?;
    let path = particles_path(run_dir, particles)?;
    let packing = read_particles(&path)?;
    let dir = match out {
        Some(d) => d.to_path_buf(),
        None => path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .join("export"),
    };
    let written = export_files(&packing, format, scale, &dir)?;
    print_lines(
        &written
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>(),
    );
    Ok(())
}

struct DemArgs<'a> {
    run_dir: &'a Path,
    particles: Option<&'a Path>,
    unfixed: bool,
    steps: usize,
    scale: f64,
    liggghts: &'a str,
    youngs: Option<f64>,
    inflate: Option<f64>,
    compare: &'a [PathBuf],
    keep: Option<&'a Path>,
}

/// An earlier dem-check result: its label and report.
fn read_dem_json(path: &Path) -> Result<(String, powerpack::dem::DemReport), CliError> {
    #[derive(serde::Deserialize)]
    struct Saved {
        particles_file: String,
        inflate: Option<f64>,
        report: powerpack::dem::DemReport,
    }
    let saved: Saved = serde_json::from_str(&read_input(path)?).map_err(|e| CliError::DemJson {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let label = match saved.inflate {
        Some(f) => format!("{} radii x {f}", saved.particles_file),
        None => saved.particles_file,
    };
    Ok((label, saved.report))
}

fn dem_check(a: &DemArgs) -> Result<(), CliError> {
    use powerpack::dem;
    let run_dir = a.run_dir;
    let path = match (a.particles, a.unfixed) {
        (Some(p), _) => p.to_path_buf(),
        (None, true) => run_dir.join("particles_unfixed.csv"),
        (None, false) => run_dir.join("particles.csv"),
    };
    let mut packing = read_particles(&path)?;
    // Read what is compared with before the (long) run.
    let earlier = a
        .compare
        .iter()
        .map(|p| read_dem_json(p))
        .collect::<Result<Vec<_>, _>>()?;
    if let Some(f) = a.inflate {
        if !(f.is_finite() && f > 0.0) {
            return Err(CliError::Inflate(f));
        }
        for p in &mut packing.particles {
            p.r *= f;
        }
    }
    let mut options = dem::DemOptions {
        length_scale: a.scale,
        executable: a.liggghts.to_string(),
        keep: a.keep.map(Path::to_path_buf),
        ..dem::DemOptions::default()
    };
    options.setup.steps = a.steps;
    if let Some(y) = a.youngs {
        options.setup.youngs_modulus = y;
    }
    let report = dem::run(&packing, &options)?;
    // particles.csv -> dem.json; particles_unfixed.csv -> dem_unfixed.json; X -> dem_X.
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    let mut tag = match stem.strip_prefix("particles") {
        Some("") => String::new(),
        Some(rest) => rest.to_string(),
        None => format!("_{stem}"),
    };
    if a.inflate.is_some() {
        tag.push_str("_inflated");
    }
    let label = match a.inflate {
        Some(f) => format!("{} radii x {f}", path.display()),
        None => path.display().to_string(),
    };
    std::fs::create_dir_all(run_dir).map_err(|source| CliError::Write {
        path: run_dir.display().to_string(),
        source,
    })?;
    let json = serde_json::json!({
        "version": env!("CARGO_PKG_VERSION"),
        "particles_file": path.display().to_string(),
        "inflate": a.inflate,
        "options": &options,
        "report": &report,
    });
    write_output(
        Some(&run_dir.join(format!("dem{tag}.json"))),
        &(serde_json::to_string_pretty(&json).expect("json") + "\n"),
    )?;
    write_output(
        Some(&run_dir.join(format!("dem{tag}_energy.svg"))),
        &dem::plot::energy_svg(
            &std::iter::once((label.as_str(), &report))
                .chain(earlier.iter().map(|(l, r)| (l.as_str(), r)))
                .collect::<Vec<_>>(),
        ),
    )?;
    let mut lines = vec![format!("powerpack dem-check: {label}")];
    lines.extend(report.lines().into_iter().map(|l| format!("  {l}")));
    lines.push(format!(
        "  output           {}",
        run_dir.join(format!("dem{tag}.json")).display()
    ));
    print_lines(&lines);
    Ok(())
}

/// `sample --method poisson|sph|front`: the same run folder as `ours`, plus
/// particles_unfixed.csv for poisson and sph.
fn sample_baseline(
    a: &SampleArgs,
    domain: &powerpack::polygon::Domain,
    psd: &powerpack::optimize::psd::Psd,
    baseline: powerpack::baselines::Baseline,
) -> Result<(), CliError> {
    use powerpack::baselines::{self, Baseline, BaselineOptions};
    use powerpack::io::{particles, plots};
    let options = BaselineOptions::default().with_seed(a.seed);
    let label = domain.name().unwrap_or("polygon").to_string();
    let dir = a
        .out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| Path::new("powerpack-out").join(&label));
    let t0 = Instant::now();
    let result = baselines::run(baseline, domain, psd, &options)?;
    let seconds = t0.elapsed().as_secs_f64();
    let m = &result.metrics;
    let summary = serde_json::json!({
        "version": env!("CARGO_PKG_VERSION"),
        "shape": label,
        "domain_area": domain.area(),
        "psd": psd.to_string(),
        "method": baseline.name(),
        "options": &options,
        "metrics": m,
        "overlaps_before_fix": result.overlaps_before_fix,
        "max_relative_overlap_before_fix": result.max_relative_overlap_before_fix,
        "outside_before_fix": result.outside_before_fix,
        "fix_rounds": result.fix_rounds,
        "dropped_particles": result.dropped,
        "shrunk_particles": result.shrunk,
        "work": result.work,
        "seconds": seconds,
    });
    let mut files = vec![
        ("particles.csv", particles::write_csv(&result.packing)),
        (
            "summary.json",
            serde_json::to_string_pretty(&summary).expect("json") + "\n",
        ),
        ("packing.svg", plots::packing_svg(domain, &result.packing)),
        ("history.csv", plots::history_csv(&result.history)),
        ("psd.svg", plots::psd_svg(psd, &result.packing)),
    ];
    if result.history.len() >= 2 {
        files.push(("porosity.svg", plots::history_svg(&result.history)));
    }
    if matches!(baseline, Baseline::Poisson | Baseline::Sph) {
        files.push((
            "particles_unfixed.csv",
            particles::write_csv(&result.unfixed),
        ));
    }
    create_dir(&dir)?;
    for (file, text) in &files {
        write_output(Some(&dir.join(file)), text)?;
    }
    for f in parse_formats(a.export)? {
        export_files(&result.packing, f, a.export_scale, &dir.join("export"))?;
    }
    print_lines(&[
        format!(
            "powerpack sample: {label}, PSD {psd}, method {}",
            baseline.name()
        ),
        format!("  particles        {}", m.count),
        format!("  porosity         {:.4}", m.porosity),
        format!("  size RMSPE       {:.4} (per particle)", m.rmspe),
        format!("  bin RMSPE        {:.4}", m.bin_rmspe),
        format!("  KS distance      {:.4}", m.ks),
        format!(
            "  before the fix   {} overlapping pairs, max relative overlap {:.4}",
            result.overlaps_before_fix, result.max_relative_overlap_before_fix
        ),
        format!("  overlaps         {} (exact check)", m.overlaps),
        format!("  time             {seconds:.2} s"),
        format!("  output           {}", dir.display()),
    ]);
    Ok(())
}

/// Shapes named on the command line: embedded names or polygon files.
fn load_shapes(list: Option<&str>) -> Result<Vec<powerpack::polygon::Domain>, CliError> {
    use powerpack::polygon::Domain;
    let Some(list) = list else {
        return Ok(powerpack::polygon::embedded_names()
            .iter()
            .map(|n| Domain::embedded(n))
            .collect::<Result<_, _>>()?);
    };
    let domains: Vec<Domain> = list
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            let path = Path::new(s);
            if path.is_file() {
                let d = Domain::from_file(path)?;
                Ok(match d.name() {
                    Some(_) => d,
                    None => {
                        let stem = path
                            .file_stem()
                            .map_or_else(|| s.to_string(), |x| x.to_string_lossy().into_owned());
                        d.with_name(stem)
                    }
                })
            } else {
                Domain::embedded(s)
            }
        })
        .collect::<Result<_, powerpack::polygon::DomainError>>()?;
    if domains.is_empty() {
        return Err(CliError::NoShapes);
    }
    Ok(domains)
}

/// The machine's load and this process's CPU time, for the tables' header: times are
/// wall-clock per job, so other work on the machine inflates them. Empty where
/// `/proc` is missing.
fn machine_context(t0: Instant) -> String {
    let load = std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|l| l.split_whitespace().next().map(str::to_string));
    // utime + stime of this process, in clock ticks (100 per second on Linux).
    let cpu = std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            let rest = &s[s.rfind(')')? + 2..];
            let f: Vec<&str> = rest.split_whitespace().collect();
            Some((f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?) / 100.0)
        });
    match (load, cpu) {
        (Some(l), Some(c)) => format!(
            "CPU time of the whole run {c:.1} s over {:.1} s wall; 1-minute load average at \
             the end {l} (other work on the machine stretches the times).",
            t0.elapsed().as_secs_f64()
        ),
        _ => String::new(),
    }
}

fn progress_line(done: usize, total: usize, r: &powerpack::baselines::table::RunRecord) {
    let budget = r.budget.map(|b| format!(" @{b}")).unwrap_or_default();
    eprintln!(
        "[{done:>3}/{total}] {:<8} {:<8}{budget:<6} porosity {:.3}  RMSPE {:.3}  {:>5} particles  {:.2} s",
        r.shape,
        r.method.name(),
        r.metrics.porosity,
        r.metrics.rmspe,
        r.metrics.count,
        r.seconds
    );
}

fn table(
    shapes: Option<&str>,
    methods: Option<&str>,
    psd: &str,
    seed: u64,
    out: Option<&Path>,
) -> Result<(), CliError> {
    use powerpack::baselines::table as t;
    let domains = load_shapes(shapes)?;
    let methods: Vec<t::TableMethod> = match methods {
        None => t::TableMethod::ALL.to_vec(),
        Some(list) => list
            .split(',')
            .map(str::trim)
            .filter(|m| !m.is_empty())
            .map(|m| t::TableMethod::from_name(m).ok_or_else(|| CliError::Method(m.to_string())))
            .collect::<Result<_, _>>()?,
    };
    if methods.is_empty() {
        return Err(CliError::Method(String::new()));
    }
    let psd = parse_psd(psd)?;
    let dir = out.map_or_else(
        || Path::new("powerpack-out").join("table"),
        Path::to_path_buf,
    );
    let jobs = t::table_jobs(domains.len(), &methods);
    eprintln!(
        "powerpack table: {} shapes x {} methods = {} jobs on {} threads",
        domains.len(),
        methods.len(),
        jobs.len(),
        powerpack::baselines::table::worker_count()
    );
    let t0 = Instant::now();
    let records = t::run_jobs(&domains, &psd, seed, &jobs, true, progress_line)?;
    let wall = t0.elapsed().as_secs_f64();
    let md = t::table_markdown(&records, &psd, wall, &machine_context(t0));
    let json: Vec<serde_json::Value> = records
        .iter()
        .map(|r| {
            serde_json::json!({
                "shape": r.shape,
                "method": r.method.name(),
                "metrics": r.metrics,
                "overlaps_before_fix": r.overlaps_before_fix,
                "max_relative_overlap_before_fix": r.max_relative_overlap_before_fix,
                "iterations": r.iterations,
                "seconds": r.seconds,
                "depth_porosity": r.depth,
            })
        })
        .collect();
    create_dir(&dir)?;
    write_output(Some(&dir.join("table.md")), &md)?;
    write_output(
        Some(&dir.join("table.json")),
        &(serde_json::to_string_pretty(&json).expect("json") + "\n"),
    )?;
    write_output(
        Some(&dir.join("contact-sheet.svg")),
        &t::contact_sheet_svg(&records, &domains),
    )?;
    out!("{md}");
    eprintln!("wall time {wall:.1} s; written to {}", dir.display());
    Ok(())
}

fn pareto(
    shapes: Option<&str>,
    budgets: &str,
    psd: &str,
    seed: u64,
    out: Option<&Path>,
) -> Result<(), CliError> {
    use powerpack::baselines::table as t;
    let domains = load_shapes(shapes)?;
    let psd = parse_psd(psd)?;
    let budgets: Vec<usize> = budgets
        .split(',')
        .map(|b| b.trim().parse::<usize>().ok().filter(|&n| n > 0))
        .collect::<Option<_>>()
        .filter(|v: &Vec<usize>| !v.is_empty())
        .ok_or_else(|| CliError::Budgets(budgets.to_string()))?;
    let dir = out.map_or_else(
        || Path::new("powerpack-out").join("pareto"),
        Path::to_path_buf,
    );
    let jobs = t::pareto_jobs(domains.len(), &budgets);
    eprintln!(
        "powerpack pareto: {} shapes x 2 methods x {} budgets = {} jobs on {} threads",
        domains.len(),
        budgets.len(),
        jobs.len(),
        powerpack::baselines::table::worker_count()
    );
    let t0 = Instant::now();
    let records = t::run_jobs(&domains, &psd, seed, &jobs, false, progress_line)?;
    let wall = t0.elapsed().as_secs_f64();
    let md = t::pareto_markdown(&records, &psd, wall, &machine_context(t0));
    let mut csv =
        String::from("shape,method,budget,iterations,porosity,rmspe,bin_rmspe,particles,seconds\n");
    for r in &records {
        csv.push_str(&format!(
            "{},{},{},{},{:?},{:?},{:?},{},{:?}\n",
            r.shape,
            r.method.name(),
            r.budget.unwrap_or(0),
            r.iterations,
            r.metrics.porosity,
            r.metrics.rmspe,
            r.metrics.bin_rmspe,
            r.metrics.count,
            r.seconds
        ));
    }
    create_dir(&dir)?;
    write_output(Some(&dir.join("pareto.md")), &md)?;
    write_output(Some(&dir.join("pareto.csv")), &csv)?;
    write_output(Some(&dir.join("pareto.svg")), &t::pareto_svg(&records))?;
    out!("{md}");
    eprintln!("wall time {wall:.1} s; written to {}", dir.display());
    Ok(())
}

fn mic(name: Option<&str>, polygon: Option<&Path>, json: bool) -> Result<(), CliError> {
    let domain = load_domain(name, polygon)?;
    let c = powerpack::skeleton::polygon_mic(domain.outer(), domain.holes())?;
    if json {
        outln!(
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
        outln!(
            "{:?} {:?} {:?}",
            c.center_approx.x,
            c.center_approx.y,
            c.radius
        );
    }
    Ok(())
}

/// The `--weights` argument: a file's numbers if a file of that name exists, else the
/// argument's own (separated by commas or white space). Counts and values are checked
/// by `StraightSkeleton::with_weights`.
fn parse_weights(arg: &str) -> Result<Vec<f64>, CliError> {
    let path = Path::new(arg);
    let text = if path.is_file() {
        read_input(path)?
    } else {
        arg.to_string()
    };
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .map(|t| {
            t.parse::<f64>()
                .map_err(|_| CliError::Weights(t.to_string()))
        })
        .collect()
}

/// The files `powerpack skeleton` may write.
struct SkeletonOutputs<'a> {
    svg: Option<&'a Path>,
    nodes: Option<&'a Path>,
    json: Option<&'a Path>,
}

fn skeleton(
    name: Option<&str>,
    polygon: Option<&Path>,
    weights: Option<&str>,
    out: SkeletonOutputs<'_>,
) -> Result<(), CliError> {
    let domain = load_domain(name, polygon)?;
    let weights = weights.map(parse_weights).transpose()?;
    let (s, file_weights) = powerpack::skeleton::of_domain(&domain, weights.as_deref())?;
    s.validate()?;
    // Every output is made before any is written, so a failure writes none.
    let json = out
        .json
        .map(|_| powerpack::io::skeleton_json::to_json(&domain, &s, &file_weights));
    if let Some(path) = out.nodes {
        let mut events: Vec<[f64; 3]> = s
            .interior_nodes()
            .map(|n| [n.position_approx.x, n.position_approx.y, n.time])
            .collect();
        events.sort_by(|a, b| a.partial_cmp(b).expect("event nodes are finite"));
        let mut text = format!("nodes {}\n", events.len());
        for [x, y, t] in events {
            text.push_str(&format!("{x:?} {y:?} {t:?}\n"));
        }
        write_output(Some(path), &text)?;
    }
    outln!("nodes {}", s.nodes.len());
    outln!("arcs {}", s.arcs.len());
    if let Some(d) = s.deepest_node() {
        outln!(
            "deepest {:?} {:?} time {:?}",
            d.position_approx.x,
            d.position_approx.y,
            d.time
        );
    }
    if let (Some(path), Some(text)) = (out.json, json) {
        write_output(Some(path), &text)?;
    }
    match out.svg {
        Some(path) => write_output(Some(path), &s.to_svg()),
        None => Ok(()),
    }
}

struct StressArgs<'a> {
    cases: u64,
    seed: u64,
    start: u64,
    generators: &'a [String],
    naive: bool,
    markdown: Option<&'a Path>,
    quiet: bool,
}

fn stress(a: &StressArgs) -> Result<(), CliError> {
    use powerpack::stress::{self, Generator, StressOptions};
    use std::io::IsTerminal;
    let generators = if a.generators.is_empty() {
        Generator::ALL.to_vec()
    } else {
        a.generators
            .iter()
            .map(|n| {
                Generator::from_name(n).ok_or_else(|| {
                    let names: Vec<&str> = Generator::ALL.iter().map(|g| g.name()).collect();
                    CliError::Generator(n.clone(), names.join(", "))
                })
            })
            .collect::<Result<Vec<_>, _>>()?
    };
    let options = StressOptions {
        cases: a.cases,
        seed: a.seed,
        start: a.start,
        generators,
        naive: a.naive,
    };
    let bar = if a.quiet || !std::io::stderr().is_terminal() {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new(a.cases);
        b.set_style(
            indicatif::ProgressStyle::with_template("{spinner} {bar:30} {pos}/{len} cases {eta}")
                .expect("a valid template"),
        );
        b
    };
    let report = stress::run(&options, |done| bar.set_position(done));
    bar.finish_and_clear();
    out!("{}", report.summary());
    if let Some(path) = a.markdown {
        write_output(Some(path), &report.to_markdown())?;
    }
    match report.failure_count() {
        0 => Ok(()),
        n => Err(CliError::StressFailed(n)),
    }
}

fn shapes() {
    outln!(
        "{:<8} {:>8} {:>6} {:>14}",
        "name",
        "vertices",
        "holes",
        "area"
    );
    for (name, vertices, holes, area) in powerpack::polygon::embedded_summary() {
        outln!("{name:<8} {vertices:>8} {holes:>6} {area:>14.1}");
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Sample {
            name,
            polygon,
            psd,
            method,
            start,
            iterations,
            initial,
            run_frozen,
            seed,
            attempts,
            thorough,
            out,
            quiet,
            export,
            export_scale,
        } => sample(&SampleArgs {
            name: name.as_deref(),
            polygon: polygon.as_deref(),
            psd,
            method,
            start,
            iterations: *iterations,
            initial: *initial,
            run_frozen: *run_frozen,
            seed: *seed,
            attempts: *attempts,
            thorough: *thorough,
            out: out.as_deref(),
            quiet: *quiet,
            export,
            export_scale: *export_scale,
        }),
        Command::Export {
            run_dir,
            particles,
            format,
            out,
            scale,
        } => export(
            run_dir.as_deref(),
            particles.as_deref(),
            format,
            out.as_deref(),
            *scale,
        ),
        Command::DemCheck {
            run_dir,
            particles,
            unfixed,
            steps,
            scale,
            liggghts,
            youngs,
            inflate,
            compare,
            keep,
        } => dem_check(&DemArgs {
            run_dir,
            particles: particles.as_deref(),
            unfixed: *unfixed,
            steps: *steps,
            scale: *scale,
            liggghts,
            youngs: *youngs,
            inflate: *inflate,
            compare,
            keep: keep.as_deref(),
        }),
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
            svg,
        } => cells(
            name.as_deref(),
            polygon.as_deref(),
            sites,
            csv.as_deref(),
            svg.as_deref(),
        ),
        Command::Mic {
            name,
            polygon,
            json,
        } => mic(name.as_deref(), polygon.as_deref(), *json),
        Command::Skeleton {
            name,
            polygon,
            svg,
            weights,
            nodes,
            json,
        } => skeleton(
            name.as_deref(),
            polygon.as_deref(),
            weights.as_deref(),
            SkeletonOutputs {
                svg: svg.as_deref(),
                nodes: nodes.as_deref(),
                json: json.as_deref(),
            },
        ),
        Command::Stress {
            cases,
            seed,
            start,
            generator,
            no_naive,
            markdown,
            quiet,
        } => stress(&StressArgs {
            cases: *cases,
            seed: *seed,
            start: *start,
            generators: generator,
            naive: !*no_naive,
            markdown: markdown.as_deref(),
            quiet: *quiet,
        }),
        Command::Shapes => {
            shapes();
            Ok(())
        }
        Command::Table {
            shapes,
            methods,
            psd,
            seed,
            out,
        } => table(
            shapes.as_deref(),
            methods.as_deref(),
            psd,
            *seed,
            out.as_deref(),
        ),
        Command::Pareto {
            shapes,
            budgets,
            psd,
            seed,
            out,
        } => pareto(shapes.as_deref(), budgets, psd, *seed, out.as_deref()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("powerpack: error: {e}");
            ExitCode::from(2)
        }
    }
}
