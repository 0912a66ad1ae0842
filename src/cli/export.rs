//! `powerpack export`: a packing as simulator input.

use super::sample::export_files;
use super::*;

/// The particles file of a command: RUN_DIR/particles.csv or --particles FILE.
pub(crate) fn particles_path(
    run_dir: Option<&Path>,
    particles: Option<&Path>,
) -> Result<PathBuf, CliError> {
    match (run_dir, particles) {
        (Some(d), None) => Ok(d.join("particles.csv")),
        (None, Some(p)) => Ok(p.to_path_buf()),
        _ => Err(CliError::ParticlesChoice),
    }
}

pub(crate) fn read_particles(path: &Path) -> Result<powerpack::optimize::Packing, CliError> {
    powerpack::io::particles::parse_csv(&read_input(path)?).map_err(|source| CliError::Particles {
        path: path.display().to_string(),
        source,
    })
}

pub(crate) fn export(
    run_dir: Option<&Path>,
    particles: Option<&Path>,
    format: &str,
    out: Option<&Path>,
    scale: f64,
    periodic: Option<&str>,
) -> Result<(), CliError> {
    let format = format.parse()?;
    let path = particles_path(run_dir, particles)?;
    let period = period_arg(periodic, run_dir)?;
    let packing = read_particles(&path)?;
    let dir = match out {
        Some(d) => d.to_path_buf(),
        None => path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .join("export"),
    };
    let written = export_files(&packing, format, scale, period, &dir)?;
    print_lines(
        &written
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>(),
    );
    Ok(())
}
