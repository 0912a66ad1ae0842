//! A DEM stability check of a packing in a real engine, LIGGGHTS 3.8 (Debian's
//! `liggghts`): the packing settles under gravity in a box (floor and side walls at its
//! bounding box), 2D with `fix enforce2d`, Hertz contacts, and the verdict comes from
//! the energy balance.
//!
//! Why energy: with no overlaps at the start, the only energy source is gravity, and
//! contacts (damped, with friction) only dissipate or store it, so
//! `E(t) = KE + KErot + PE` can never rise above `E(0)`. Overlapping discs start with
//! elastic energy stored in their contacts; releasing it pushes `E(t)` above `E(0)`.
//! The largest rise, `released = max_t (E(t) - E(0))`, is compared with
//! `E_ref = M g r_mean` (the work to lift every disc by one mean radius):
//!
//! | verdict         | rule                                                        |
//! |-----------------|-------------------------------------------------------------|
//! | `STABLE`        | `released <= 1e-3 E_ref` and no disc thrown out             |
//! | `STORED_ENERGY` | `1e-3 E_ref < released <= E_ref` and no disc thrown out     |
//! | `EXPLODES`      | `released > E_ref`, or any disc thrown out of the box       |
//!
//! Energies come from per-atom data LIGGGHTS dumps (`x y vx vy omegaz mass radius`),
//! consistently with its dynamics: masses as LIGGGHTS sets them (in 2D, a disc 1 m
//! thick: `density * pi * r^2`, so energies are per metre of thickness), and the
//! rotational inertia LIGGGHTS integrates with, a sphere's `0.4 m r^2`. Potential
//! energy `m g (y - floor)`.
//!
//! **Periodic mode** ([`DemOptions::period`]): the packing sits in its periodic cell
//! (`boundary p p p`, the box is the cell) with no gravity and no walls. The discs start
//! at rest, so `E(0) = 0` and the only energy source is the elastic energy of overlaps,
//! across the seams included: `released = max_t (KE + KErot)`. The verdicts and their
//! thresholds are the same, against the same `E_ref = M g r_mean` (g = 9.81 m/s^2 as a
//! scale only), so STABLE means no energy released beyond `1e-3 E_ref`. Nothing can be
//! thrown out of a periodic box; atoms LIGGGHTS loses still count.

pub mod dump;
pub mod plot;

use crate::io::export::{self, ExportError, LiggghtsSetup, Walls};
use crate::optimize::Packing;
use crate::polygon::Period;
use dump::{DumpError, Frame};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Standard gravity, m/s^2 (the script's `fix gravity`).
pub const G: f64 = 9.81;
/// `released / E_ref` at or below this is numerical noise: STABLE.
pub const STABLE_TOLERANCE: f64 = 1e-3;
/// `released / E_ref` above this (the energy to lift every disc one mean radius) is an
/// explosion.
pub const EXPLOSION_THRESHOLD: f64 = 1.0;
/// The early time at which kinetic energy is compared with free fall, s.
pub const EARLY_TIME: f64 = 0.005;

/// Why a check could not run.
#[derive(Debug, thiserror::Error)]
pub enum DemError {
    #[error("liggghts not installed: `{0}` is not on PATH (Debian: apt-get install -y --no-install-recommends liggghts)")]
    NotInstalled(String),
    #[error("{0}")]
    Export(#[from] ExportError),
    #[error("work directory: {0}")]
    Io(#[from] std::io::Error),
    #[error("liggghts failed ({status}): {message}")]
    Liggghts { status: String, message: String },
    #[error("{0}")]
    Dump(#[from] DumpError),
    #[error("liggghts wrote no frames")]
    NoFrames,
    #[error("--steps must be at least 1")]
    NoSteps,
}

/// The outcome.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum Verdict {
    Stable,
    StoredEnergy,
    Explodes,
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Verdict::Stable => "STABLE",
            Verdict::StoredEnergy => "STORED_ENERGY",
            Verdict::Explodes => "EXPLODES",
        })
    }
}

/// What to simulate.
#[derive(Debug, Clone, serde::Serialize)]
pub struct DemOptions {
    /// File units times this are metres.
    pub length_scale: f64,
    /// Material and time stepping; `dump_every` 0 means `steps / 200`.
    pub setup: LiggghtsSetup,
    /// The LIGGGHTS executable (a name looked up on PATH, or a path).
    pub executable: String,
    /// Copy LIGGGHTS's files (script, data, log, dump) here after the run.
    pub keep: Option<PathBuf>,
    /// The periodic cell of the packing, in file units: periodic mode (module
    /// documentation). Default: none (gravity, floor and side walls).
    pub period: Option<Period>,
}

impl Default for DemOptions {
    fn default() -> DemOptions {
        DemOptions {
            length_scale: 0.001,
            setup: LiggghtsSetup {
                dump_every: 0,
                ..LiggghtsSetup::default()
            },
            executable: "liggghts".to_string(),
            keep: None,
            period: None,
        }
    }
}

/// Energies at one dumped step (J per metre of thickness).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EnergyRow {
    pub t: f64,
    pub ke: f64,
    pub ke_rot: f64,
    pub pe: f64,
    /// `E(t) - E(0)`.
    pub delta: f64,
    pub max_speed: f64,
    pub atoms: usize,
}

/// The figures and the verdict of one check.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct DemReport {
    pub verdict: Verdict,
    /// Periodic mode: a periodic box, no gravity, no walls (module documentation).
    #[serde(default)]
    pub periodic: bool,
    pub particles: usize,
    pub steps: usize,
    pub timestep: f64,
    pub simulated_seconds: f64,
    pub length_scale: f64,
    /// Total mass, kg per metre of thickness.
    pub mass: f64,
    /// `E_ref = M g r_mean`, J.
    pub e_ref: f64,
    /// `E(0)`, J.
    pub e0: f64,
    /// `max_t (E(t) - E(0))`, J, never negative.
    pub released: f64,
    /// `released / e_ref`.
    pub released_rel: f64,
    /// When the largest rise happened, s.
    pub released_at: f64,
    /// `E(end) - E(0)`, J.
    pub final_delta: f64,
    /// Kinetic energy (with rotation) at about [`EARLY_TIME`] over free fall's
    /// `M g^2 t^2 / 2`: at most about 1 for a packing that only falls.
    pub early_ke_ratio: f64,
    pub early_t: f64,
    /// Largest disc speed over the run, m/s.
    pub max_speed: f64,
    /// `sqrt(2 g H)`, H the packing's height: the fastest a settling disc can get.
    pub free_fall_speed: f64,
    /// Discs that ever left the box: lost by LIGGGHTS, or wholly above the packing's
    /// bounding box or beyond a side wall.
    pub thrown_out: usize,
    /// Of those, discs LIGGGHTS lost (left the simulation box).
    pub lost: usize,
    pub thresholds: Thresholds,
    /// Wall-clock time of the LIGGGHTS run, s.
    pub liggghts_seconds: f64,
    pub series: Vec<EnergyRow>,
}

/// The verdict's thresholds, recorded with each report.
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
pub struct Thresholds {
    pub stable_tolerance: f64,
    pub explosion: f64,
}

/// Finds `name` on PATH (or checks a path).
pub fn find_executable(name: &str) -> Option<PathBuf> {
    let candidate = Path::new(name);
    if name.contains('/') {
        return candidate.is_file().then(|| candidate.to_path_buf());
    }
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|d| d.join(name))
            .find(|p| p.is_file())
    })
}

/// Whether the LIGGGHTS executable of the default options is installed.
pub fn liggghts_available() -> bool {
    find_executable(&DemOptions::default().executable).is_some()
}

/// Runs LIGGGHTS on the packing in a temporary directory and judges it.
///
/// # Errors
/// [`DemError::NotInstalled`] when the executable is missing; bad packings or scales;
/// a failed run (with LIGGGHTS's error line).
pub fn run(packing: &Packing, options: &DemOptions) -> Result<DemReport, DemError> {
    let exe = find_executable(&options.executable)
        .ok_or_else(|| DemError::NotInstalled(options.executable.clone()))?;
    if options.setup.steps == 0 {
        return Err(DemError::NoSteps);
    }
    let particles = export::scaled(packing, options.length_scale)?;
    let mut setup = options.setup.clone();
    if let Some(p) = &options.period {
        if let Some((index, q)) = packing
            .particles
            .iter()
            .enumerate()
            .find(|(_, q)| !p.holds(&q.centre()))
        {
            return Err(DemError::Export(ExportError::OutsideCell {
                index,
                x: q.x,
                y: q.y,
                width: p.width,
                height: p.height,
            }));
        }
        setup.period = Some(
            Period::new(
                p.width * options.length_scale,
                p.height * options.length_scale,
            )
            .map_err(|_| ExportError::BadScale(options.length_scale))?,
        );
    }
    if setup.dump_every == 0 {
        setup.dump_every = (setup.steps / 200).max(1);
    }
    setup.dump_file = "dump.energy".to_string();
    let header = format!("powerpack dem-check: {} discs", particles.len());
    let dir = tempfile::Builder::new().prefix("powerpack-dem").tempdir()?;
    std::fs::write(
        dir.path().join(&setup.data_file),
        export::liggghts_data(&particles, &setup, &header),
    )?;
    std::fs::write(
        dir.path().join("in.liggghts"),
        export::liggghts_script(&particles, &setup, &header),
    )?;
    let t0 = Instant::now();
    let out = std::process::Command::new(&exe)
        .args([
            "-in",
            "in.liggghts",
            "-log",
            "log.liggghts",
            "-screen",
            "none",
        ])
        .current_dir(dir.path())
        .stdin(std::process::Stdio::null())
        .output()
        .map_err(|e| match e.kind() {
            std::io::ErrorKind::NotFound => DemError::NotInstalled(options.executable.clone()),
            _ => DemError::Io(e),
        })?;
    let seconds = t0.elapsed().as_secs_f64();
    if let Some(keep) = &options.keep {
        std::fs::create_dir_all(keep)?;
        for f in [
            "in.liggghts",
            setup.data_file.as_str(),
            "log.liggghts",
            setup.dump_file.as_str(),
        ] {
            let from = dir.path().join(f);
            if from.is_file() {
                std::fs::copy(&from, keep.join(f))?;
            }
        }
    }
    let log = std::fs::read_to_string(dir.path().join("log.liggghts")).unwrap_or_default();
    // LIGGGHTS may exit 0 after an `ERROR:` line; either is a failure.
    let error_line = log
        .lines()
        .chain(std::str::from_utf8(&out.stdout).unwrap_or("").lines())
        .find(|l| l.starts_with("ERROR"))
        .map(str::to_string);
    if !out.status.success() || error_line.is_some() {
        let message = error_line.unwrap_or_else(|| {
            let tail: Vec<&str> = log.lines().rev().take(5).collect();
            tail.into_iter().rev().collect::<Vec<_>>().join(" | ")
        });
        return Err(DemError::Liggghts {
            status: out.status.to_string(),
            message,
        });
    }
    let text = std::fs::read_to_string(dir.path().join(&setup.dump_file))?;
    let frames = dump::parse(&text)?;
    let mut report = analyse(&frames, &Walls::of(&particles), &setup)?;
    report.particles = particles.len();
    report.length_scale = options.length_scale;
    report.liggghts_seconds = seconds;
    Ok(report)
}

/// The energy balance and verdict from dumped frames; `walls` of the scaled packing.
/// With [`LiggghtsSetup::period`] set: no potential energy, nothing thrown out but what
/// LIGGGHTS lost (periodic mode, module documentation).
///
/// # Errors
/// [`DemError::NoFrames`] for an empty dump.
pub fn analyse(
    frames: &[Frame],
    walls: &Walls,
    setup: &LiggghtsSetup,
) -> Result<DemReport, DemError> {
    let first = frames.first().ok_or(DemError::NoFrames)?;
    let n0 = first.atoms.len();
    if n0 == 0 {
        return Err(DemError::NoFrames);
    }
    let mass: f64 = first.atoms.iter().map(|a| a.mass).sum();
    let r_mean = first.atoms.iter().map(|a| a.radius).sum::<f64>() / n0 as f64;
    let e_ref = mass * G * r_mean;
    let step0 = first.step;
    let mut series = Vec::with_capacity(frames.len());
    let mut thrown = std::collections::BTreeSet::new();
    let mut e0 = None;
    let periodic = setup.period.is_some();
    // No gravity in a periodic cell: no potential energy.
    let g = if periodic { 0.0 } else { G };
    for f in frames {
        let (mut ke, mut ke_rot, mut pe, mut vmax) = (0.0, 0.0, 0.0, 0.0f64);
        for a in &f.atoms {
            let v2 = a.vx * a.vx + a.vy * a.vy;
            ke += 0.5 * a.mass * v2;
            // LIGGGHTS treats 2D particles as spheres: I = 0.4 m r^2.
            ke_rot += 0.5 * 0.4 * a.mass * a.radius * a.radius * a.omegaz * a.omegaz;
            pe += a.mass * g * (a.y - walls.floor);
            vmax = vmax.max(v2.sqrt());
            let out = !periodic
                && (a.y - a.radius > walls.top
                    || a.x + a.radius < walls.left
                    || a.x - a.radius > walls.right);
            if out {
                thrown.insert(a.id);
            }
        }
        let e = ke + ke_rot + pe;
        let e0 = *e0.get_or_insert(e);
        series.push(EnergyRow {
            t: (f.step - step0) as f64 * setup.timestep,
            ke,
            ke_rot,
            pe,
            delta: e - e0,
            max_speed: vmax,
            atoms: f.atoms.len(),
        });
    }
    let last = frames.last().ok_or(DemError::NoFrames)?;
    let lost = n0.saturating_sub(last.atoms.len());
    // Lost atoms are missing from later frames; count those not seen as thrown already.
    let present: std::collections::BTreeSet<u64> = last.atoms.iter().map(|a| a.id).collect();
    let vanished = first
        .atoms
        .iter()
        .filter(|a| !present.contains(&a.id) && !thrown.contains(&a.id))
        .count();
    let thrown_out = thrown.len() + vanished;
    let (released, released_at) = series.iter().fold((0.0f64, 0.0), |(m, at), r| {
        if r.delta > m {
            (r.delta, r.t)
        } else {
            (m, at)
        }
    });
    let released_rel = released / e_ref;
    let early = series
        .iter()
        .find(|r| r.t >= EARLY_TIME)
        .or(series.last())
        .copied()
        .unwrap_or(series[0]);
    let free_fall_ke = 0.5 * mass * g * g * early.t * early.t;
    let early_ke_ratio = if free_fall_ke > 0.0 {
        (early.ke + early.ke_rot) / free_fall_ke
    } else {
        0.0
    };
    let max_speed = series.iter().map(|r| r.max_speed).fold(0.0, f64::max);
    let verdict = if released_rel > EXPLOSION_THRESHOLD || thrown_out > 0 {
        Verdict::Explodes
    } else if released_rel > STABLE_TOLERANCE {
        Verdict::StoredEnergy
    } else {
        Verdict::Stable
    };
    let end = series.last().copied().unwrap_or(series[0]);
    Ok(DemReport {
        verdict,
        periodic,
        particles: n0,
        steps: (last.step - step0) as usize,
        timestep: setup.timestep,
        simulated_seconds: end.t,
        length_scale: 1.0,
        mass,
        e_ref,
        e0: series[0].ke + series[0].ke_rot + series[0].pe,
        released,
        released_rel,
        released_at,
        final_delta: end.delta,
        early_ke_ratio,
        early_t: early.t,
        max_speed,
        free_fall_speed: (2.0 * g * (walls.top - walls.floor)).sqrt(),
        thrown_out,
        lost,
        thresholds: Thresholds {
            stable_tolerance: STABLE_TOLERANCE,
            explosion: EXPLOSION_THRESHOLD,
        },
        liggghts_seconds: 0.0,
        series,
    })
}

impl DemReport {
    /// The figures as printed by `powerpack dem-check`, one per line.
    pub fn lines(&self) -> Vec<String> {
        let mut out = vec![format!("verdict          {}", self.verdict)];
        if self.periodic {
            out.push("mode             periodic box, no gravity, no walls".to_string());
        }
        out.extend([
            format!("particles        {}", self.particles),
            format!(
                "simulated        {} steps of {:e} s = {:.3} s (LIGGGHTS {:.2} s wall)",
                self.steps, self.timestep, self.simulated_seconds, self.liggghts_seconds
            ),
            format!(
                "released energy  {:.4e} J = {:.3e} E_ref (E_ref = M g r_mean = {:.4e} J; STABLE <= {:e}, EXPLODES > {:e})",
                self.released, self.released_rel, self.e_ref, STABLE_TOLERANCE, EXPLOSION_THRESHOLD
            ),
            format!(
                "energy change    {:.4e} J at the end (E0 = {:.4e} J, per metre of thickness)",
                self.final_delta, self.e0
            ),
            format!(
                "early KE         {:.3} x free fall at t = {:.4} s",
                self.early_ke_ratio, self.early_t
            ),
            format!(
                "max speed        {:.3} m/s (free fall over the packing height: {:.3} m/s)",
                self.max_speed, self.free_fall_speed
            ),
            format!(
                "thrown out       {} (lost by LIGGGHTS: {})",
                self.thrown_out, self.lost
            ),
        ]);
        out
    }
}
