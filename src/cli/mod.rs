//! The commands of the `powerpack` tool, one module each, over the library's functions
//! (the Python module calls the same ones); this module holds their shared error type
//! and file helpers.

pub(crate) mod cells;
pub(crate) mod dem_check;
pub(crate) mod export;
pub(crate) mod mic;
pub(crate) mod sample;
pub(crate) mod skeleton;
pub(crate) mod status;
pub(crate) mod stress;
pub(crate) mod table;
pub(crate) mod triangulate;

pub(crate) use self::{
    cells::cells,
    dem_check::{dem_check, DemArgs},
    export::export,
    mic::mic,
    sample::{sample, SampleArgs},
    skeleton::{skeleton, SkeletonOutputs},
    stress::{stress, StressArgs},
    table::{pareto, table},
    triangulate::triangulate,
};
pub(crate) use powerpack::io::points;
pub(crate) use powerpack::power::RegularTriangulation;
pub(crate) use std::io::Write;
pub(crate) use std::path::{Path, PathBuf};
pub(crate) use std::time::Instant;

/// A failure the user can act on: printed as one message, exit status 2.
#[derive(Debug, thiserror::Error)]
pub(crate) enum CliError {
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
    #[error("--porosity and --count apply to --method ours or paper, not the baseline `{0}`")]
    TargetsNeedSampler(String),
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
    #[error("--periodic: `{0}` is not two numbers W,H (the cell [0, W) x [0, H))")]
    PeriodicSyntax(String),
    #[error("give a shape name, --polygon FILE or --periodic W,H (one of them)")]
    PeriodicChoice,
    #[error("--periodic: {0} is not supported on a periodic cell yet")]
    PeriodicUnsupported(&'static str),
}

/// `--periodic W,H`: the periodic cell, checked ([`powerpack::polygon::Domain::periodic`]).
pub(crate) fn parse_periodic(spec: &str) -> Result<powerpack::polygon::Domain, CliError> {
    let parts: Vec<&str> = spec.split(',').map(str::trim).collect();
    let [w, h] = parts[..] else {
        return Err(CliError::PeriodicSyntax(spec.to_string()));
    };
    let num = |t: &str| {
        t.parse::<f64>()
            .map_err(|_| CliError::PeriodicSyntax(spec.to_string()))
    };
    Ok(powerpack::polygon::Domain::periodic(num(w)?, num(h)?)?)
}

/// The period of a run folder's packing, from its summary.json (`"periodic": {"width",
/// "height"}`), if it has one.
pub(crate) fn run_period(run_dir: &Path) -> Option<powerpack::polygon::Period> {
    let text = std::fs::read_to_string(run_dir.join("summary.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    let p = v.get("periodic")?;
    let (w, h) = (p.get("width")?.as_f64()?, p.get("height")?.as_f64()?);
    powerpack::polygon::Period::new(w, h).ok()
}

/// `--periodic W,H` if given, else the run folder's period.
pub(crate) fn period_arg(
    spec: Option<&str>,
    run_dir: Option<&Path>,
) -> Result<Option<powerpack::polygon::Period>, CliError> {
    match spec {
        Some(s) => Ok(parse_periodic(s)?.period()),
        None => Ok(run_dir.and_then(run_period)),
    }
}

pub(crate) fn read_input(path: &Path) -> Result<String, CliError> {
    let name = path.display().to_string();
    if name == "-" {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut std::io::stdin(), &mut s)
            .map_err(|source| CliError::Read { path: name, source })?;
        return Ok(s);
    }
    let read = || -> std::io::Result<String> {
        let mut file = std::fs::File::open(path)?;
        let len = file.metadata().map_or(0, |m| m.len() as usize);
        // A large text gets room past 32 MiB (address space only: pages never written
        // are never resident). glibc raises its mmap threshold, up to 32 MiB, to the
        // size of any larger block freed; freeing a text of, say, 16 MiB would make the
        // build's arrays of a few MiB come from the heap, whose freed holes stay
        // resident (11 MB more peak at 1e6 grid points). A block over 32 MiB leaves the
        // threshold alone.
        let room = if len > 1 << 20 {
            len.max((32 << 20) + (1 << 16))
        } else {
            len
        };
        let mut s = String::with_capacity(room + 1);
        std::io::Read::read_to_string(&mut file, &mut s)?;
        Ok(s)
    };
    read().map_err(|source| CliError::Read { path: name, source })
}

/// Writes `text` to `path` atomically (a temporary file renamed into place), so a failed
/// run never leaves a partial file. Non-regular targets such as `/dev/null` are written
/// directly.
pub(crate) fn write_output(path: Option<&Path>, text: &str) -> Result<(), CliError> {
    write_output_with(path, |w| w.write_all(text.as_bytes()))
}

/// [`write_output`] for text produced piecewise by `write`, through a buffer, so large
/// outputs are never held in memory whole.
pub(crate) fn write_output_with(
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
pub(crate) fn read_points(
    path: &Path,
) -> Result<Vec<powerpack::predicates::WeightedPoint>, CliError> {
    // The whole text, parsed on every core; it is freed before the build.
    points::parse_parallel(read_input(path)?).map_err(|source| CliError::Points {
        path: path.display().to_string(),
        source,
    })
}

pub(crate) fn load_domain(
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

pub(crate) fn parse_psd(spec: &str) -> Result<powerpack::optimize::psd::Psd, CliError> {
    use powerpack::optimize::psd::Psd;
    Ok(if Path::new(spec).is_file() {
        Psd::from_file(spec)?
    } else {
        Psd::parse(spec)?
    })
}

pub(crate) fn create_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|source| CliError::Write {
        path: dir.display().to_string(),
        source,
    })
}

/// Prints lines to standard output; a closed standard output (e.g. piped into `head`)
/// is not an error of the run.
pub(crate) fn print_lines(lines: &[String]) {
    let mut out = std::io::stdout().lock();
    for l in lines {
        if writeln!(out, "{l}").is_err() {
            break;
        }
    }
}

pub(crate) fn shapes() {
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
