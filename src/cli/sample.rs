//! `powerpack sample`: the sampler (`powerpack::sample`) or a baseline, and every output file of a run.

use super::*;
use powerpack::optimize::Basis;

pub(crate) struct SampleArgs<'a> {
    pub(crate) name: Option<&'a str>,
    pub(crate) polygon: Option<&'a Path>,
    pub(crate) periodic: Option<&'a str>,
    pub(crate) psd: &'a str,
    pub(crate) psd_basis: Option<&'a str>,
    pub(crate) method: &'a str,
    pub(crate) start: &'a str,
    pub(crate) iterations: Option<usize>,
    pub(crate) initial: Option<usize>,
    pub(crate) run_frozen: bool,
    pub(crate) seed: u64,
    pub(crate) attempts: Option<usize>,
    pub(crate) thorough: bool,
    pub(crate) out: Option<&'a Path>,
    pub(crate) porosity: Option<f64>,
    pub(crate) count: Option<usize>,
    pub(crate) max_particles: usize,
    pub(crate) quiet: bool,
    pub(crate) export: &'a [String],
    pub(crate) export_scale: f64,
}

pub(crate) fn sample(a: &SampleArgs) -> Result<(), CliError> {
    use powerpack::io::{particles, plots};
    use powerpack::optimize::budget;
    use powerpack::optimize::psd::Psd;
    use powerpack::optimize::sampler::{Method, SampleOptions, Start};

    let domain = match a.periodic {
        Some(spec) if a.name.is_none() && a.polygon.is_none() => parse_periodic(spec)?,
        Some(_) => return Err(CliError::PeriodicChoice),
        None => {
            let name = if a.polygon.is_none() {
                Some(a.name.unwrap_or("bunny"))
            } else {
                a.name
            };
            load_domain(name, a.polygon)?
        }
    };
    let period = domain.period();
    if period.is_some() && a.porosity.is_some() {
        return Err(CliError::PeriodicUnsupported("--porosity (thinning)"));
    }
    let basis = a
        .psd_basis
        .map(str::parse::<powerpack::optimize::Basis>)
        .transpose()?;
    let psd = Psd::from_arg(a.psd, basis)?;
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
            Some(_) if a.porosity.is_some() || a.count.is_some() => {
                return Err(CliError::TargetsNeedSampler(other.to_string()))
            }
            Some(_) if period.is_some() => {
                return Err(CliError::PeriodicUnsupported("a baseline method"))
            }
            Some(b) => {
                let limit = SampleOptions::default().with_max_particles(a.max_particles);
                let plan = budget::plan(&domain, &psd, &limit)?;
                say_estimate(a, &plan);
                return sample_baseline(a, &domain, &psd, b);
            }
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
    options = options
        .with_thorough(a.thorough)
        .with_iterations_or_method_default(a.iterations)
        .with_target_porosity(a.porosity)
        .with_target_count(a.count)
        .with_max_particles(a.max_particles);
    // Before any work: what the run will make, and a refusal over the limit.
    let plan = budget::plan(&domain, &psd, &options)?;
    say_estimate(a, &plan);
    let given = psd;
    let psd = plan.psd.clone();
    let label = domain.name().unwrap_or("polygon").to_string();
    let dir = a
        .out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| Path::new("powerpack-out").join(&label));
    let diagram = method == Method::Paper || start == Start::Diagram;
    let status =
        super::status::RunStatus::start(if diagram { "diagram" } else { "starting" }, a.quiet);
    if diagram {
        status.set_iterations(options.iterations);
    }
    let t0 = Instant::now();
    // The library's front door, as the Python module calls it, with the given PSD (it
    // scales it itself); progress goes to the bar or the status lines.
    let show = status.observer();
    let observed = options.clone().with_observer(move |p| {
        show(p);
        std::ops::ControlFlow::Continue(())
    });
    let result = powerpack::sample(&domain, &given, &observed);
    let stages = status.finish();
    let result = result?;
    let seconds = t0.elapsed().as_secs_f64();
    let m = &result.metrics;
    let summary = serde_json::json!({
        "version": env!("CARGO_PKG_VERSION"),
        "shape": label,
        "domain_area": domain.area(),
        "periodic": period,
        "psd": psd.to_string(),
        "psd_basis": psd.basis(),
        "psd_given": given.to_string(),
        "psd_scale": result.psd_scale,
        "estimated_particles": plan.estimate,
        "thinning": result.thinning,
        "stage_seconds": stage_json(&stages),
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
        export_files(
            &result.packing,
            f,
            a.export_scale,
            period,
            &dir.join("export"),
        )?;
    }
    let mut lines: Vec<String> = Vec::new();
    lines.push(format!(
        "powerpack sample: {label}, PSD {psd} (by {}), method {}",
        psd.basis(),
        a.method
    ));
    lines.push(format!("  particles        {}", m.count));
    lines.push(format!("  porosity         {:.4}", m.porosity));
    lines.push(format!("  size RMSPE       {:.4} (per particle)", m.rmspe));
    lines.push(format!(
        "  bin RMSPE        {:.4} (by {}, largest bin error {:.4})",
        m.bin_rmspe, m.psd_basis, m.bin_max_error
    ));
    lines.push(bin_line("by count", &m.bin_fractions, &psd, Basis::Count));
    lines.push(bin_line(
        "by mass",
        &m.bin_mass_fractions,
        &psd,
        Basis::Mass,
    ));
    lines.push(format!("  KS distance      {:.4}", m.ks));
    lines.push(format!("  overlaps         {} (exact check)", m.overlaps));
    if let Some(n) = a.count {
        lines.push(format!(
            "  PSD scale        {:.4} (--count {n}: every radius times this; {:+.1} % off)",
            result.psd_scale,
            100.0 * (m.count as f64 / n as f64 - 1.0)
        ));
    }
    if let Some(t) = &result.thinning {
        lines.push(format!(
            "  thinned          from porosity {:.4} (the densest): {} discs taken out",
            t.densest, t.removed
        ));
    }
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
    if let Some(p) = &period {
        lines.push(format!(
            "  periodic cell    [0, {}) x [0, {}): no walls, overlaps checked across the seams",
            p.width, p.height
        ));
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

/// On standard error, unless `--quiet`: the disc estimate of a run, before it starts.
fn say_estimate(a: &SampleArgs, plan: &powerpack::optimize::budget::Plan) {
    if a.quiet {
        return;
    }
    let scaled = if plan.psd_scale == 1.0 {
        String::new()
    } else {
        format!("; PSD radii times {:.4}", plan.psd_scale)
    };
    eprintln!(
        "powerpack sample: about {:.0} discs expected (at porosity {}{scaled})",
        plan.estimate, plan.porosity
    );
}

/// summary.json's `stage_seconds`: `[{"stage": ..., "seconds": ...}, ...]`, in order.
fn stage_json(stages: &[(String, f64)]) -> serde_json::Value {
    stages
        .iter()
        .map(|(stage, seconds)| serde_json::json!({ "stage": stage, "seconds": seconds }))
        .collect()
}

/// `sample --method poisson|sph|front`: the same run folder as `ours`, plus
/// particles_unfixed.csv for poisson and sph.
pub(crate) fn sample_baseline(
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
    let status = super::status::RunStatus::start(baseline.name(), a.quiet);
    let result = baselines::run(baseline, domain, psd, &options);
    let stages = status.finish();
    let result = result?;
    let seconds = t0.elapsed().as_secs_f64();
    let m = &result.metrics;
    let summary = serde_json::json!({
        "version": env!("CARGO_PKG_VERSION"),
        "shape": label,
        "domain_area": domain.area(),
        "psd": psd.to_string(),
        "psd_basis": psd.basis(),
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
        "stage_seconds": stage_json(&stages),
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
        export_files(
            &result.packing,
            f,
            a.export_scale,
            None,
            &dir.join("export"),
        )?;
    }
    print_lines(&[
        format!(
            "powerpack sample: {label}, PSD {psd} (by {}), method {}",
            psd.basis(),
            baseline.name()
        ),
        format!("  particles        {}", m.count),
        format!("  porosity         {:.4}", m.porosity),
        format!("  size RMSPE       {:.4} (per particle)", m.rmspe),
        format!(
            "  bin RMSPE        {:.4} (by {}, largest bin error {:.4})",
            m.bin_rmspe, m.psd_basis, m.bin_max_error
        ),
        bin_line("by count", &m.bin_fractions, psd, Basis::Count),
        bin_line("by mass", &m.bin_mass_fractions, psd, Basis::Mass),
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

/// `  by mass          0.301 (0.300) 0.702 (0.700)`: each bin's fraction, the PSD's in
/// brackets.
fn bin_line(
    label: &str,
    fractions: &[f64],
    psd: &powerpack::optimize::psd::Psd,
    on: powerpack::optimize::Basis,
) -> String {
    let want = psd.bin_probabilities_in(on);
    let cells: Vec<String> = fractions
        .iter()
        .zip(&want)
        .map(|(f, p)| format!("{f:.3} ({p:.3})"))
        .collect();
    format!("  {label:<16} {}", cells.join(" "))
}

pub(crate) fn parse_formats(
    specs: &[String],
) -> Result<Vec<powerpack::io::export::Format>, CliError> {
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
pub(crate) fn export_files(
    packing: &powerpack::optimize::Packing,
    format: powerpack::io::export::Format,
    scale: f64,
    period: Option<powerpack::polygon::Period>,
    dir: &Path,
) -> Result<Vec<PathBuf>, CliError> {
    let files = powerpack::io::export::export_periodic(packing, format, scale, period)?;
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
