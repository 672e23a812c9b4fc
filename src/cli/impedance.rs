//! `magsheet impedance MESH.msh --frequencies "0.1 Hz,1 Hz" [--density ..] [--viscosity ..]
//! [--half-space] [--json]`: the 6x6 impedance of a rigid body oscillating in a liquid, from
//! linear unsteady Stokes flow in 3-D over the mesh surface
//! ([`magsheet::physics::fluid::oscillatory_resistance`]). For a rigid motion `V e^{i omega t}`
//! (about the mesh origin) the liquid's load on the body is `-Z V`: `Re Z` is the damping,
//! `Im Z` is omega times the added mass.
use std::f64::consts::PI;
use std::path::PathBuf;

use serde_json::json;

use super::CliResult;
use magsheet::mesh::{gmsh, Closure, MeshTopologyError};
use magsheet::physics::fluid::oscillatory_resistance::{Impedance, Liquid};
use magsheet::scene::{parse_quantity, Dimension, UnitError};

/// Arguments of `magsheet impedance`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Surface mesh, Gmsh MSH 2.2 ASCII (triangles and/or quads): a closed body or an open
    /// sheet; or a scene (`.toml`): its sheet carrying a travelling wave (`--wavelength`).
    pub mesh: PathBuf,
    /// Frequencies: a list "0.1 Hz,1 Hz" (Hz without a unit) or a range "LOW:HIGH:COUNT".
    /// Required for a mesh; for a scene the field's frequency when not given.
    #[arg(long, allow_hyphen_values = true)]
    pub frequencies: Option<String>,
    /// Scene form: the travelling wave's wavelength ("2 mm"); default the scene's sinusoidal
    /// magnetization wavelength.
    #[arg(long, allow_hyphen_values = true)]
    pub wavelength: Option<String>,
    /// Scene form: cells along x across the sheet, "NxM", cosine-spaced across (default: at most
    /// a twelfth of the wavelength and of the width along, 0.8 sqrt(Re_w) across, 16 to 32).
    #[arg(long)]
    pub grid: Option<String>,
    /// Scene form: the drive frequency f and its harmonics 2f .. N f, the n-th with wavenumber
    /// n k (a travelling wave's harmonics travel at the same phase speed); instead of
    /// `--frequencies`.
    #[arg(long)]
    pub harmonics: Option<usize>,
    /// Scene form: change a scene key (`section.key=value`), repeatable, applied in order.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Liquid density ("1000 kg/m^3", "1 g/cm^3"; a plain number is kg/m^3).
    #[arg(long, default_value = "1000 kg/m^3", allow_hyphen_values = true)]
    pub density: String,
    /// Liquid viscosity: kinematic ("1 cSt", "1e-6 m^2/s"; a plain number is m^2/s) or
    /// dynamic ("1 mPa s", "1 cP").
    #[arg(long, default_value = "1 cSt", allow_hyphen_values = true)]
    pub viscosity: String,
    /// The liquid fills only z < 0 below a sheet lying in the plane z = 0 (shear-free surface
    /// for in-plane motion, pressure-release surface for normal motion): half the full-space
    /// impedance. Refused for a mesh not lying in z = 0.
    #[arg(long)]
    pub half_space: bool,
    /// Print machine-readable JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Bad arguments or mesh of `magsheet impedance`.
#[derive(thiserror::Error, Debug)]
pub enum ImpedanceArgError {
    /// A quantity could not be read.
    #[error("--{option} {text:?}")]
    Quantity {
        /// The option.
        option: &'static str,
        /// Its text.
        text: String,
        /// Why.
        #[source]
        source: UnitError,
    },
    /// A quantity is not positive.
    #[error("--{option} {text:?}: must be positive")]
    NotPositive {
        /// The option.
        option: &'static str,
        /// Its text.
        text: String,
    },
    /// A mesh needs `--frequencies`.
    #[error("--frequencies is required for a mesh (a scene uses its field's frequency)")]
    MissingFrequencies,
    /// A scene without a field frequency and no `--frequencies`.
    #[error("{0}: the field has no frequency: give --frequencies")]
    NoFrequency(String),
    /// A scene without a sinusoidal magnetization and no `--wavelength`.
    #[error("{0}: the magnetization has no wavelength: give --wavelength")]
    NoWavelength(String),
    /// Both `--harmonics` and `--frequencies`.
    #[error("--harmonics and --frequencies exclude each other")]
    HarmonicsAndFrequencies,
    /// `--grid` is not "NxM" with positive counts.
    #[error("--grid {0:?}: expected NxM, two positive cell counts (along x across)")]
    Grid(String),
    /// The frequency list could not be read.
    #[error("{0}")]
    Frequencies(String),
    /// The mesh has no cells.
    #[error("mesh {0}: no triangles or quads")]
    EmptyMesh(PathBuf),
    /// The mesh is neither a closed surface nor an orientable sheet.
    #[error("mesh {path}")]
    Topology {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: MeshTopologyError,
    },
    /// `--half-space` on a mesh that does not lie in the plane z = 0.
    #[error("--half-space: mesh {path} does not lie in the plane z = 0 (|z| up to {max_z:e} m)")]
    NotInPlane {
        /// The file.
        path: PathBuf,
        /// The largest |z| of a node.
        max_z: f64,
    },
}

fn quantity(option: &'static str, text: &str, dim: Dimension) -> Result<f64, ImpedanceArgError> {
    let v = parse_quantity(text, dim).map_err(|source| ImpedanceArgError::Quantity {
        option,
        text: text.into(),
        source,
    })?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(ImpedanceArgError::NotPositive {
            option,
            text: text.into(),
        })
    }
}

/// The dynamic viscosity from `--viscosity` (kinematic, or dynamic when its unit says so).
fn dynamic_viscosity(text: &str, density: f64) -> Result<f64, ImpedanceArgError> {
    match quantity("viscosity", text, Dimension::KinematicViscosity) {
        Ok(nu) => Ok(nu * density),
        Err(ImpedanceArgError::Quantity {
            source: UnitError::WrongUnit { .. },
            ..
        }) => quantity("viscosity", text, Dimension::DynamicViscosity),
        Err(e) => Err(e),
    }
}

const ROWS: [&str; 6] = ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"];
const COLS: [&str; 6] = ["Ux", "Uy", "Uz", "Ox", "Oy", "Oz"];

/// Runs the command.
pub fn run(args: Args) -> CliResult {
    if args.mesh.extension().is_some_and(|e| e == "toml") {
        return super::wave_impedance::run(&args);
    }
    let density = quantity("density", &args.density, Dimension::Density)?;
    let viscosity = dynamic_viscosity(&args.viscosity, density)?;
    let text = args
        .frequencies
        .as_deref()
        .ok_or(ImpedanceArgError::MissingFrequencies)?;
    let frequencies =
        super::response::parse_frequencies(text).map_err(ImpedanceArgError::Frequencies)?;
    let mesh = gmsh::read_msh22(&args.mesh)?;
    if mesh.cells.is_empty() {
        return Err(ImpedanceArgError::EmptyMesh(args.mesh.clone()).into());
    }
    if args.half_space {
        let max_z = mesh.nodes.iter().fold(0.0f64, |m, p| m.max(p[2].abs()));
        let (lo, hi) = mesh.bounding_box();
        let size = (0..3).fold(0.0f64, |m, d| m.max(hi[d] - lo[d]));
        if max_z > 1e-9 * size {
            return Err(ImpedanceArgError::NotInPlane {
                path: args.mesh.clone(),
                max_z,
            }
            .into());
        }
    }
    let (body, closure) =
        mesh.oscillating_body()
            .map_err(|source| ImpedanceArgError::Topology {
                path: args.mesh.clone(),
                source,
            })?;
    // dense complex mobility (16 bytes per entry) and its LU
    let n = 3.0 * body.grid.len() as f64;
    magsheet::limits::check(
        "magsheet impedance",
        "MESH",
        args.mesh.display(),
        "the dense complex mobility and its LU factors",
        2.0 * 16.0 * n * n,
    )?;
    let liquid = Liquid { density, viscosity };
    let closed = closure == Closure::Closed;
    let mut results = Vec::with_capacity(frequencies.len());
    for f in &frequencies {
        let z = body.impedance(&liquid, 2.0 * PI * f)?;
        results.push(if args.half_space { z.half_space() } else { z });
    }
    let (lo, hi) = mesh.bounding_box();
    let size = (0..3).fold(0.0f64, |m, d| m.max(hi[d] - lo[d]));
    if args.json {
        print_json(&args, &body, closed, &liquid, &frequencies, &results);
    } else {
        print_text(&body, closed, size, &frequencies, &results, args.half_space);
    }
    Ok(())
}

fn print_json(
    args: &Args,
    body: &magsheet::physics::fluid::oscillatory_resistance::OscillatingBody,
    closed: bool,
    liquid: &Liquid,
    frequencies: &[f64],
    results: &[Impedance],
) {
    let part = |f: fn(faer::c64) -> f64| -> Vec<Vec<Vec<f64>>> {
        results
            .iter()
            .map(|z| {
                z.z.iter()
                    .map(|row| row.iter().map(|v| f(*v)).collect())
                    .collect()
            })
            .collect()
    };
    let out = json!({
        "mesh": args.mesh.display().to_string(),
        "points": body.grid.len(),
        "area_m2": body.grid.area(),
        "blob_ratio": body.blob_rule.ratio,
        "closed": closed,
        "enclosed_volume_m3": body.enclosed.map(|e| e.volume),
        "half_space": args.half_space,
        "density_kg_m3": liquid.density,
        "viscosity_Pa_s": liquid.viscosity,
        "frequencies_Hz": frequencies,
        "lambda_abs_per_m": results.iter().map(|z| z.lambda_abs).collect::<Vec<_>>(),
        "max_rule_points": results.iter().map(|z| z.max_rule_points).collect::<Vec<_>>(),
        "rows": ROWS,
        "columns": COLS,
        "resistance_re": part(|v| v.re),
        "resistance_im": part(|v| v.im),
    });
    println!("{out:#}");
}

fn print_text(
    body: &magsheet::physics::fluid::oscillatory_resistance::OscillatingBody,
    closed: bool,
    size: f64,
    frequencies: &[f64],
    results: &[Impedance],
    half_space: bool,
) {
    println!(
        "{} points, area {:.4e} m^2, {}{}",
        body.grid.len(),
        body.grid.area(),
        if closed { "closed" } else { "open" },
        if half_space { ", half space z < 0" } else { "" }
    );
    if let Some(e) = &body.enclosed {
        println!(
            "enclosed volume {:.4e} m^3: its inertia is removed exactly from the translation \
             columns; the rotation columns assume a rigidly rotating interior (valid for \
             |lambda| L << 1, L = {size:.3e} m the body size)",
            e.volume
        );
    }
    println!("load on the body = -Z V; rows Fx Fy Fz Tx Ty Tz, columns Ux Uy Uz Ox Oy Oz (SI)");
    for (f, z) in frequencies.iter().zip(results) {
        println!(
            "\nf = {f} Hz  |lambda| L = {:.3}  (near-cell rule up to {} points per side)",
            z.lambda_abs * size,
            z.max_rule_points
        );
        for (name, pick) in [("Re Z", 0), ("Im Z", 1)] {
            println!("{name}:");
            for (r, row) in z.z.iter().enumerate() {
                let cells: Vec<String> = row
                    .iter()
                    .map(|v| format!("{:+.4e}", if pick == 0 { v.re } else { v.im }))
                    .collect();
                println!("  {} {}", ROWS[r], cells.join(" "));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viscosity_kinematic_or_dynamic_and_positive() {
        assert!((dynamic_viscosity("1 cSt", 1000.0).unwrap() - 1e-3).abs() < 1e-15);
        assert!((dynamic_viscosity("2 mPa s", 1000.0).unwrap() - 2e-3).abs() < 1e-15);
        assert!((dynamic_viscosity("1e-6", 800.0).unwrap() - 8e-4).abs() < 1e-15);
        assert!(matches!(
            dynamic_viscosity("-1 cSt", 1000.0),
            Err(ImpedanceArgError::NotPositive {
                option: "viscosity",
                ..
            })
        ));
        assert!(matches!(
            quantity("density", "1 furlong", Dimension::Density),
            Err(ImpedanceArgError::Quantity {
                option: "density",
                ..
            })
        ));
    }
}
