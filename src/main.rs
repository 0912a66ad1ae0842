//! The `powerpack` command-line tool: argument parsing and dispatch. Each command is a
//! module of `cli/`.

use clap::{Parser, Subcommand};
use cli::*;
use std::path::PathBuf;
use std::process::ExitCode;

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
mod cli;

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
        /// A polygon file instead of a name: shape JSON (.json), GeoJSON (.geojson), WKT
        /// (.wkt), an SVG drawing (.svg) or a DXF drawing (.dxf).
        #[arg(long)]
        polygon: Option<PathBuf>,
        /// A periodic cell instead of a shape: the rectangle [0, W) x [0, H) with opposite
        /// sides glued (minimum image, no walls; the largest disc must fit half the cell).
        /// The exports then write periodic boundaries.
        #[arg(long, value_name = "W,H", conflicts_with = "polygon")]
        periodic: Option<String>,
        /// Size distribution: a spec `p:a-b,...`, a preset (paper, small-rich, mono40,
        /// uniform, trimodal) or a CSV file of the cumulative distribution `radius,F`
        /// or `diameter,passing` (a sieve curve).
        #[arg(long, default_value = "paper")]
        psd: String,
        /// What the PSD's fractions count: `count` (default) or `mass` (a sieve curve's
        /// % passing by mass; in 2D a disc's mass is r^2 per unit thickness). A PSD
        /// file may say it with a line `basis = mass`; presets stay by count.
        #[arg(long, value_name = "count|mass")]
        psd_basis: Option<String>,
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
        /// Slower (ours only): every compression level relaxes every disc, and a
        /// relaxation gets 100 steps, not 25, to cut its worst overlap by 1 %. It was the
        /// dense choice for large packings; since those are compressed tile by tile (6000
        /// discs and more) it is not: the bunny scaled to 12 900 discs gives porosity
        /// 0.1112 in 46 s of CPU, against 0.1106 in 18 s by default.
        #[arg(long)]
        thorough: bool,
        /// Output folder (default: powerpack-out/NAME).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Stop densifying at porosity P (ours and paper): the densest packing is thinned
        /// uniformly to P, within 0.001, keeping the PSD; a P below the densest porosity
        /// reached is an error after the run, giving that figure.
        #[arg(long, value_name = "P")]
        porosity: Option<f64>,
        /// About N discs (ours and paper): every radius of the PSD is scaled by one factor
        /// (printed, and in summary.json) so that the estimated count is N.
        #[arg(long, value_name = "N")]
        count: Option<usize>,
        /// Refuse a run estimated (before it starts) to make more discs than this.
        #[arg(long, value_name = "N", default_value_t = 20_000_000)]
        max_particles: usize,
        /// No progress bar, no disc estimate, no status lines.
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
        /// The packing's periodic cell [0, W) x [0, H) (file units): periodic
        /// boundaries in the exports. Default: read from RUN_DIR/summary.json.
        #[arg(long, value_name = "W,H")]
        periodic: Option<String>,
    },
    /// Settle a packing under gravity in LIGGGHTS (2D, Hertz, density 2500) and judge
    /// it by its energy balance: STABLE, STORED_ENERGY or EXPLODES. A periodic packing
    /// sits in a periodic box without gravity instead. Writes dem.json and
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
        /// Periodic mode: the packing's periodic cell [0, W) x [0, H) (file units); it
        /// sits in a periodic box with no gravity and no walls, and STABLE means no
        /// energy released. Default: read from RUN_DIR/summary.json.
        #[arg(long, value_name = "W,H")]
        periodic: Option<String>,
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
        /// Skip the exact self-check before writing: for benchmarks only (the check is
        /// on by default and cheap, see `RegularTriangulation::validate`).
        #[arg(long, alias = "no-validate")]
        no_check: bool,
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
        /// A polygon file: shape JSON (.json), GeoJSON (.geojson), WKT (.wkt), an SVG
        /// drawing (.svg) or a DXF drawing (.dxf).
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
        /// A polygon file: shape JSON (.json), GeoJSON (.geojson), WKT (.wkt), an SVG
        /// drawing (.svg) or a DXF drawing (.dxf).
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
        /// A polygon file instead of a name: shape JSON (.json), GeoJSON (.geojson), WKT
        /// (.wkt), an SVG drawing (.svg) or a DXF drawing (.dxf).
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Sample {
            name,
            polygon,
            periodic,
            psd,
            psd_basis,
            method,
            start,
            iterations,
            initial,
            run_frozen,
            seed,
            attempts,
            thorough,
            out,
            porosity,
            count,
            max_particles,
            quiet,
            export,
            export_scale,
        } => sample(&SampleArgs {
            name: name.as_deref(),
            polygon: polygon.as_deref(),
            periodic: periodic.as_deref(),
            psd,
            psd_basis: psd_basis.as_deref(),
            method,
            start,
            iterations: *iterations,
            initial: *initial,
            run_frozen: *run_frozen,
            seed: *seed,
            attempts: *attempts,
            thorough: *thorough,
            out: out.as_deref(),
            porosity: *porosity,
            count: *count,
            max_particles: *max_particles,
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
            periodic,
        } => export(
            run_dir.as_deref(),
            particles.as_deref(),
            format,
            out.as_deref(),
            *scale,
            periodic.as_deref(),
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
            periodic,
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
            periodic: periodic.as_deref(),
        }),
        Command::Triangulate {
            input,
            output,
            stats,
            no_check,
        } => triangulate(input, output.as_deref(), *stats, !*no_check),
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
