//! Simulator-ready exports of a packing: LIGGGHTS (a `read_data` file and an input
//! script), Yade (`x y z r` text), VTK XML PolyData (`.vtp`), particles CSV and JSON.
//!
//! Every length (positions, radii, target radii) is multiplied by one `scale`. The
//! sampler's embedded shapes are 3000 units long, so `scale = 0.001` reads them as
//! millimetres and writes metres, the SI units the LIGGGHTS script assumes.
//!
//! A periodic packing ([`crate::polygon::Domain::periodic`], exported with
//! [`export_periodic`]) keeps its cell: the LIGGGHTS data file's box is the cell and the
//! script has `boundary p p p`, no walls and no gravity; the Yade text names the cell in
//! its header, and a `particles.yade.py` loader sets `O.periodic` and `O.cell.hSize`.
//!
//! An export is computed whole, as a list of `(file name, text)`, before anything is
//! written, so a bad input never leaves a partial file.
//!
//! ```
//! use powerpack::io::export::{export, Format};
//! use powerpack::optimize::{Packing, Particle};
//! let p = Packing::new(vec![Particle::new(10.0, 20.0, 5.0, 6.0)]);
//! let files = export(&p, Format::Yade, 0.001)?;
//! assert_eq!(files[0].0, "particles.yade.txt");
//! assert!(files[0].1.ends_with("0.01 0.02 0.0 0.005\n"));
//! # Ok::<(), powerpack::io::export::ExportError>(())
//! ```

use crate::optimize::{Packing, Particle};
use crate::polygon::Period;
use std::fmt::Write as _;

/// An export that cannot be made; nothing is written.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ExportError {
    #[error("unknown export format `{0}`: use liggghts, yade, vtk, csv or json")]
    UnknownFormat(String),
    #[error("--scale must be a finite number > 0, found {0}")]
    BadScale(f64),
    #[error("the packing has no particles")]
    Empty,
    #[error("particle {index}: a coordinate or radius is not a finite positive number after scaling by {scale}")]
    NotFinite { index: usize, scale: f64 },
    #[error(
        "particle {index}: its centre ({x}, {y}) is not in the periodic cell \
         [0, {width}) x [0, {height})"
    )]
    OutsideCell {
        index: usize,
        x: f64,
        y: f64,
        width: f64,
        height: f64,
    },
}

/// The export formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// `particles.data` (read_data, atom_style sphere) and `in.liggghts`.
    Liggghts,
    /// `particles.yade.txt`: `x y z r` per line, as Yade's `ymport.text` reads.
    Yade,
    /// `particles.vtp`: VTK XML PolyData with `radius` and `target_radius` point data.
    Vtk,
    /// `particles.csv`: the particles CSV, scaled.
    Csv,
    /// `particles.json`: `{"scale", "count", "particles": [{"x","y","r","target_r"}]}`.
    Json,
}

impl Format {
    /// All formats, in the order the CLI lists them.
    pub const ALL: [Format; 5] = [
        Format::Liggghts,
        Format::Yade,
        Format::Vtk,
        Format::Csv,
        Format::Json,
    ];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Format::Liggghts => "liggghts",
            Format::Yade => "yade",
            Format::Vtk => "vtk",
            Format::Csv => "csv",
            Format::Json => "json",
        }
    }
}

impl std::str::FromStr for Format {
    type Err = ExportError;
    fn from_str(s: &str) -> Result<Format, ExportError> {
        Format::ALL
            .into_iter()
            .find(|f| f.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| ExportError::UnknownFormat(s.to_string()))
    }
}

/// Material and run parameters of the LIGGGHTS input script (SI units).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LiggghtsSetup {
    /// Particle density, kg/m^3. In 2D LIGGGHTS gives each atom the mass of a disc
    /// 1 length unit thick: `density * pi * r^2`.
    pub density: f64,
    /// Young's modulus, Pa.
    pub youngs_modulus: f64,
    pub poisson_ratio: f64,
    pub restitution: f64,
    pub friction: f64,
    /// Time step, s.
    pub timestep: f64,
    pub steps: usize,
    /// Dump `id x y vx vy omegaz mass radius` every this many steps (0: no dump).
    pub dump_every: usize,
    pub dump_file: String,
    /// The data file the script reads.
    pub data_file: String,
    /// A periodic cell `[0, width) x [0, height)` in scaled units (metres): the box is
    /// the cell, `boundary p p p`, no walls, no gravity. Default: none (walls and
    /// gravity).
    pub period: Option<Period>,
}

impl Default for LiggghtsSetup {
    fn default() -> LiggghtsSetup {
        LiggghtsSetup {
            density: 2500.0,
            // LIGGGHTS's SI limit without `hard_particles yes`. Stiff because in 2D the
            // masses are those of 1 m thick discs, far heavier than the spheres the Hertz
            // stiffness is made for: with 5e7 Pa heavy discs punch small ones through
            // the floor. A contact still lasts well over 10 steps of 5e-5 s.
            youngs_modulus: 5e8,
            poisson_ratio: 0.3,
            restitution: 0.5,
            friction: 0.5,
            timestep: 5e-5,
            steps: 20_000,
            dump_every: 1000,
            dump_file: "dump.particles".to_string(),
            data_file: "particles.data".to_string(),
            period: None,
        }
    }
}

/// The box of a scaled packing: walls at its bounding box, room above for the fall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Walls {
    /// Left and right walls, floor, top of the packing's bounding box.
    pub left: f64,
    pub right: f64,
    pub floor: f64,
    pub top: f64,
    /// Largest radius (sets the box margins).
    pub max_r: f64,
}

impl Walls {
    /// The bounding box of the discs.
    pub fn of(particles: &[Particle]) -> Walls {
        let mut w = Walls {
            left: f64::INFINITY,
            right: f64::NEG_INFINITY,
            floor: f64::INFINITY,
            top: f64::NEG_INFINITY,
            max_r: 0.0,
        };
        for p in particles {
            w.left = w.left.min(p.x - p.r);
            w.right = w.right.max(p.x + p.r);
            w.floor = w.floor.min(p.y - p.r);
            w.top = w.top.max(p.y + p.r);
            w.max_r = w.max_r.max(p.r);
        }
        w
    }

    /// The simulation box `(xlo, xhi, ylo, yhi)`: one diameter beyond the walls and
    /// floor, and 20 packing heights above the floor, so discs thrown upwards stay in
    /// the box for a while (those leaving it are lost and counted).
    pub fn simulation_box(&self) -> (f64, f64, f64, f64) {
        let m = 2.0 * self.max_r;
        let h = (self.top - self.floor).max(m);
        (
            self.left - m,
            self.right + m,
            self.floor - m,
            self.floor + 20.0 * h,
        )
    }
}

/// Scales every length, checking the result is finite (radii stay positive).
///
/// # Errors
/// [`ExportError::BadScale`], [`ExportError::Empty`], [`ExportError::NotFinite`].
pub fn scaled(packing: &Packing, scale: f64) -> Result<Vec<Particle>, ExportError> {
    if !(scale.is_finite() && scale > 0.0) {
        return Err(ExportError::BadScale(scale));
    }
    if packing.particles.is_empty() {
        return Err(ExportError::Empty);
    }
    packing
        .particles
        .iter()
        .enumerate()
        .map(|(index, p)| {
            let q = Particle::new(p.x * scale, p.y * scale, p.r * scale, p.target_r * scale);
            let ok = [q.x, q.y, q.r, q.target_r].iter().all(|v| v.is_finite())
                && q.r > 0.0
                && q.target_r > 0.0;
            if ok {
                Ok(q)
            } else {
                Err(ExportError::NotFinite { index, scale })
            }
        })
        .collect()
}

/// The files of one export, `(file name, contents)`, with the default LIGGGHTS setup.
///
/// # Errors
/// See [`scaled`].
pub fn export(
    packing: &Packing,
    format: Format,
    scale: f64,
) -> Result<Vec<(String, String)>, ExportError> {
    export_periodic(packing, format, scale, None)
}

/// [`export`] of a packing of the periodic cell `period` (in file units; `None`: walls),
/// whose boundaries the files then carry (module documentation).
///
/// # Errors
/// See [`scaled`]; [`ExportError::OutsideCell`] for a centre outside the cell.
pub fn export_periodic(
    packing: &Packing,
    format: Format,
    scale: f64,
    period: Option<Period>,
) -> Result<Vec<(String, String)>, ExportError> {
    let ps = scaled(packing, scale)?;
    let period = match period {
        None => None,
        Some(p) => {
            if let Some((index, q)) = packing
                .particles
                .iter()
                .enumerate()
                .find(|(_, q)| !p.holds(&q.centre()))
            {
                return Err(ExportError::OutsideCell {
                    index,
                    x: q.x,
                    y: q.y,
                    width: p.width,
                    height: p.height,
                });
            }
            Some(
                Period::new(p.width * scale, p.height * scale)
                    .map_err(|_| ExportError::BadScale(scale))?,
            )
        }
    };
    let header = format!(
        "powerpack {} export: {} discs, lengths = file units x {scale:?}",
        env!("CARGO_PKG_VERSION"),
        ps.len()
    );
    Ok(match format {
        Format::Liggghts => {
            let setup = LiggghtsSetup {
                period,
                ..LiggghtsSetup::default()
            };
            vec![
                (setup.data_file.clone(), liggghts_data(&ps, &setup, &header)),
                (
                    "in.liggghts".to_string(),
                    liggghts_script(&ps, &setup, &header),
                ),
            ]
        }
        Format::Yade => match &period {
            None => vec![("particles.yade.txt".to_string(), yade_text(&ps, &header))],
            Some(p) => vec![
                (
                    "particles.yade.txt".to_string(),
                    yade_text(&ps, &format!("{header}\n# {}", yade_cell_line(&ps, p))),
                ),
                (
                    "particles.yade.py".to_string(),
                    yade_periodic_script(&ps, p, &header),
                ),
            ],
        },
        Format::Vtk => vec![("particles.vtp".to_string(), vtp(&ps, &header))],
        Format::Csv => vec![(
            "particles.csv".to_string(),
            crate::io::particles::write_csv(&Packing::new(ps)),
        )],
        Format::Json => vec![("particles.json".to_string(), json(&ps, scale))],
    })
}

/// A LIGGGHTS `read_data` file for `atom_style sphere`: one atom type, lines
/// `id type diameter density x y z` with z = 0, the box of [`Walls::simulation_box`].
/// `particles` are already scaled.
///
/// With [`LiggghtsSetup::period`] the box is the periodic cell `[0, W] x [0, H]`.
pub fn liggghts_data(particles: &[Particle], setup: &LiggghtsSetup, header: &str) -> String {
    let walls = Walls::of(particles);
    let (xlo, xhi, ylo, yhi) = match &setup.period {
        None => walls.simulation_box(),
        Some(p) => (0.0, p.width, 0.0, p.height),
    };
    // 2D: z is periodic and its bounds must straddle 0.
    let z = 2.0 * walls.max_r;
    let mut s = String::with_capacity(200 + 80 * particles.len());
    let _ = writeln!(s, "{header}\n");
    let _ = writeln!(s, "{} atoms", particles.len());
    let _ = writeln!(s, "1 atom types\n");
    let _ = writeln!(s, "{xlo:?} {xhi:?} xlo xhi");
    let _ = writeln!(s, "{ylo:?} {yhi:?} ylo yhi");
    let _ = writeln!(s, "{:?} {z:?} zlo zhi\n", -z);
    let _ = writeln!(s, "Atoms\n");
    for (i, p) in particles.iter().enumerate() {
        let _ = writeln!(
            s,
            "{} 1 {:?} {:?} {:?} {:?} 0",
            i + 1,
            2.0 * p.r,
            setup.density,
            p.x,
            p.y
        );
    }
    s
}

/// A ready-to-run LIGGGHTS 3.8 input script for the data file: SI units, 2D with
/// `fix enforce2d`, Hertz contacts with tangential history, gravity along -y, a floor
/// and two side walls at the packing's bounding box. `particles` are already scaled.
///
/// With [`LiggghtsSetup::period`]: `boundary p p p`, no walls and no gravity; the box is
/// the data file's, the cell.
pub fn liggghts_script(particles: &[Particle], setup: &LiggghtsSetup, header: &str) -> String {
    let w = Walls::of(particles);
    let periodic = setup.period.is_some();
    let mut s = String::new();
    let _ = writeln!(s, "# {header}");
    let _ = writeln!(
        s,
        "# Run: liggghts -in in.liggghts   (LIGGGHTS 3.8; SI units: m, kg, s)"
    );
    let lines = [
        "atom_style sphere".to_string(),
        "atom_modify map array".to_string(),
        "dimension 2".to_string(),
        // z periodic (required in 2D); atoms leaving the box in x or y are lost, unless
        // the cell is periodic.
        if periodic {
            "boundary p p p".to_string()
        } else {
            "boundary f f p".to_string()
        },
        "newton off".to_string(),
        "communicate single vel yes".to_string(),
        "units si".to_string(),
        format!("read_data {}", setup.data_file),
        format!("neighbor {:?} bin", 0.1 * w.max_r.max(f64::MIN_POSITIVE)),
        "neigh_modify delay 0".to_string(),
        format!(
            "fix m1 all property/global youngsModulus peratomtype {:?}",
            setup.youngs_modulus
        ),
        format!(
            "fix m2 all property/global poissonsRatio peratomtype {:?}",
            setup.poisson_ratio
        ),
        format!(
            "fix m3 all property/global coefficientRestitution peratomtypepair 1 {:?}",
            setup.restitution
        ),
        format!(
            "fix m4 all property/global coefficientFriction peratomtypepair 1 {:?}",
            setup.friction
        ),
        "pair_style gran model hertz tangential history".to_string(),
        "pair_coeff * *".to_string(),
        format!("timestep {:?}", setup.timestep),
    ];
    let walls = [
        "fix gravity all gravity 9.81 vector 0.0 -1.0 0.0".to_string(),
        format!(
            "fix floor all wall/gran model hertz tangential history primitive type 1 yplane {:?}",
            w.floor
        ),
        format!(
            "fix left all wall/gran model hertz tangential history primitive type 1 xplane {:?}",
            w.left
        ),
        format!(
            "fix right all wall/gran model hertz tangential history primitive type 1 xplane {:?}",
            w.right
        ),
    ];
    let rest = [
        "fix integrate all nve/sphere".to_string(),
        "fix flat all enforce2d".to_string(),
        "compute rke all erotate/sphere".to_string(),
        "thermo_style custom step atoms ke c_rke".to_string(),
        "thermo 1000".to_string(),
        "thermo_modify lost ignore norm no".to_string(),
    ];
    let walls: &[String] = if periodic { &[] } else { &walls };
    for l in lines.iter().chain(walls).chain(&rest) {
        s.push_str(l);
        s.push('\n');
    }
    if setup.dump_every > 0 {
        let _ = writeln!(
            s,
            "dump d all custom {} {} id x y vx vy omegaz mass radius",
            setup.dump_every, setup.dump_file
        );
        // Full precision: the energy balance subtracts large, nearly equal sums.
        let _ = writeln!(
            s,
            "dump_modify d format \"%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g\""
        );
    }
    let _ = writeln!(s, "run {}", setup.steps);
    s
}

/// Yade's text sphere format: a `#` comment header, then `x y z r` per line (z = 0).
pub fn yade_text(particles: &[Particle], header: &str) -> String {
    let mut s = format!("# {header}\n# x y z r\n");
    for p in particles {
        let _ = writeln!(s, "{:?} {:?} 0.0 {:?}", p.x, p.y, p.r);
    }
    s
}

/// The periodic cell as Yade sets it: `O.periodic = True` and `O.cell.hSize` with the
/// cell's sides (scaled) and a z side of four largest diameters, so that no sphere
/// touches its own image along z.
pub fn yade_cell_line(particles: &[Particle], period: &Period) -> String {
    let z = 8.0 * particles.iter().map(|p| p.r).fold(0.0, f64::max);
    format!(
        "periodic cell: O.periodic = True; O.cell.hSize = Matrix3({:?}, 0, 0, 0, {:?}, 0, 0, 0, {z:?})",
        period.width, period.height
    )
}

/// A Yade script that sets the periodic cell and imports `particles.yade.txt`: run it
/// with `yade particles.yade.py` from the export's folder, then add the engines.
pub fn yade_periodic_script(particles: &[Particle], period: &Period, header: &str) -> String {
    let z = 8.0 * particles.iter().map(|p| p.r).fold(0.0, f64::max);
    format!(
        "# {header}\n\
         # The periodic cell of the packing; spheres at z = 0 from particles.yade.txt.\n\
         from yade import ymport\n\
         O.periodic = True\n\
         O.cell.hSize = Matrix3({:?}, 0, 0, 0, {:?}, 0, 0, 0, {z:?})\n\
         O.bodies.append(ymport.text('particles.yade.txt'))\n",
        period.width, period.height
    )
}

/// VTK XML PolyData: one vertex per disc (z = 0), point data `radius` and
/// `target_radius` (Float64), so ParaView can glyph the discs by radius.
pub fn vtp(particles: &[Particle], header: &str) -> String {
    let n = particles.len();
    let mut s = String::with_capacity(400 + 120 * n);
    s.push_str("<?xml version=\"1.0\"?>\n");
    let _ = writeln!(s, "<!-- {header} -->");
    s.push_str(
        "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n",
    );
    let _ = writeln!(
        s,
        "<Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" \
         NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    );
    s.push_str("<PointData Scalars=\"radius\">\n");
    for (name, get) in [
        ("radius", (|p: &Particle| p.r) as fn(&Particle) -> f64),
        ("target_radius", |p: &Particle| p.target_r),
    ] {
        let _ = writeln!(
            s,
            "<DataArray type=\"Float64\" Name=\"{name}\" format=\"ascii\">"
        );
        for p in particles {
            let _ = writeln!(s, "{:?}", get(p));
        }
        s.push_str("</DataArray>\n");
    }
    s.push_str("</PointData>\n<Points>\n");
    s.push_str(
        "<DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">\n",
    );
    for p in particles {
        let _ = writeln!(s, "{:?} {:?} 0.0", p.x, p.y);
    }
    s.push_str("</DataArray>\n</Points>\n<Verts>\n");
    s.push_str("<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for i in 0..n {
        let _ = writeln!(s, "{i}");
    }
    s.push_str("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for i in 1..=n {
        let _ = writeln!(s, "{i}");
    }
    s.push_str("</DataArray>\n</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n");
    s
}

/// `{"scale", "count", "particles": [{"x","y","r","target_r"}, ..]}`.
pub fn json(particles: &[Particle], scale: f64) -> String {
    let list: Vec<serde_json::Value> = particles
        .iter()
        .map(|p| serde_json::json!({"x": p.x, "y": p.y, "r": p.r, "target_r": p.target_r}))
        .collect();
    let v = serde_json::json!({
        "scale": scale,
        "count": particles.len(),
        "particles": list,
    });
    serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_scales_and_empty_packings_are_errors() {
        let p = Packing::new(vec![Particle::new(0.0, 0.0, 1.0, 1.0)]);
        for s in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                export(&p, Format::Csv, s),
                Err(ExportError::BadScale(_))
            ));
        }
        assert_eq!(
            export(&Packing::new(vec![]), Format::Vtk, 1.0),
            Err(ExportError::Empty)
        );
        let big = Packing::new(vec![Particle::new(1e300, 0.0, 1.0, 1.0)]);
        assert_eq!(
            export(&big, Format::Yade, 1e10),
            Err(ExportError::NotFinite {
                index: 0,
                scale: 1e10
            })
        );
        // Underflow to a zero radius is caught too.
        let tiny = Packing::new(vec![Particle::new(0.0, 0.0, 1e-10, 1e-10)]);
        assert!(export(&tiny, Format::Json, 1e-320).is_err());
        assert_eq!(
            "VTK".parse::<Format>().unwrap(),
            Format::Vtk,
            "names are case-insensitive"
        );
        assert!("stl".parse::<Format>().is_err());
    }
}
