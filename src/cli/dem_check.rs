//! `powerpack dem-check`: a packing settled in LIGGGHTS, and the verdict.

use super::export::read_particles;
use super::*;

pub(crate) struct DemArgs<'a> {
    pub(crate) run_dir: &'a Path,
    pub(crate) particles: Option<&'a Path>,
    pub(crate) unfixed: bool,
    pub(crate) steps: usize,
    pub(crate) scale: f64,
    pub(crate) liggghts: &'a str,
    pub(crate) youngs: Option<f64>,
    pub(crate) inflate: Option<f64>,
    pub(crate) compare: &'a [PathBuf],
    pub(crate) keep: Option<&'a Path>,
    pub(crate) periodic: Option<&'a str>,
}

/// An earlier dem-check result: its label and report.
pub(crate) fn read_dem_json(path: &Path) -> Result<(String, powerpack::dem::DemReport), CliError> {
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

pub(crate) fn dem_check(a: &DemArgs) -> Result<(), CliError> {
    use powerpack::dem;
    let run_dir = a.run_dir;
    let path = match (a.particles, a.unfixed) {
        (Some(p), _) => p.to_path_buf(),
        (None, true) => run_dir.join("particles_unfixed.csv"),
        (None, false) => run_dir.join("particles.csv"),
    };
    let mut packing = read_particles(&path)?;
    // The run folder's own packing carries its cell in summary.json.
    let period = period_arg(a.periodic, a.particles.is_none().then_some(run_dir))?;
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
        period,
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
