//! `powerpack table` and `powerpack pareto`: every method on every shape.

use super::*;

/// Shapes named on the command line: embedded names or polygon files.
pub(crate) fn load_shapes(list: Option<&str>) -> Result<Vec<powerpack::polygon::Domain>, CliError> {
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
pub(crate) fn machine_context(t0: Instant) -> String {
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

pub(crate) fn progress_line(done: usize, total: usize, r: &powerpack::baselines::table::RunRecord) {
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

pub(crate) fn table(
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

pub(crate) fn pareto(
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
