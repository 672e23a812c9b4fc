//! `magsheet impedance SCENE.toml [--wavelength "2 mm"] [--frequencies ..] [--grid NxM]
//! [--json]`: the normal impedance per length of the scene's sheet (a flat `L x W` rectangle)
//! carrying the travelling wave `w0 e^{i(omega t - k s)}`, `k = 2 pi / wavelength`, in the scene's
//! liquid, from the 3-D unsteady Stokes solver, averaged over the middle half of the sheet
//! ([`magsheet::physics::fluid::travelling_wave`]); beside it Sader's strip law at the same
//! frequency, the ratios, and the closed-form plane sheet `W Z_plane` (the `kW -> inf` limit).
//! A floating sheet has liquid on one face: half of each (the half-space rule of normal motion).
//! `--harmonics N`: the field frequency f and its harmonics n f at wavenumber n k; with
//! `[fluid] model = "unsteady"` also the rod's normal impedance there, the scene's fitted memory
//! kernel (Sader's strip with the finite-width correction, [`magsheet::physics::fluid::finite_width`]).
use std::f64::consts::PI;

use serde_json::json;

use super::impedance::{Args, ImpedanceArgError};
use super::CliResult;
use magsheet::physics::fluid::oscillatory_resistance::Liquid;
use magsheet::physics::fluid::travelling_wave::{
    plane_sheet_impedance, sheet_wave_impedance, wave_grid, WaveImpedance,
};
use magsheet::physics::fluid::unsteady::BladeImpedance;
use magsheet::physics::surface_mesh::GridSpacing;
use magsheet::scene::{
    parse_quantity, Dimension, MagnetizationProfile, Medium, Scene, SurfaceCondition,
};

/// One frequency's result.
struct Row {
    frequency: f64,
    wave: WaveImpedance,
    wavenumber: f64,
    strip: faer::c64,
    plane: faer::c64,
    rod: Option<faer::c64>,
    reynolds: f64,
}

/// `--grid NxM` (cells along x cells across).
fn parse_grid(text: &str) -> Result<(usize, usize), ImpedanceArgError> {
    let bad = || ImpedanceArgError::Grid(text.into());
    let (a, b) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let (a, b): (usize, usize) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if a == 0 || b == 0 {
        return Err(bad());
    }
    Ok((a, b))
}

/// The wavelength from `--wavelength`, else the scene's sinusoidal magnetization's.
fn wavelength(args: &Args, scene: &Scene) -> Result<f64, ImpedanceArgError> {
    match (&args.wavelength, &scene.magnetization.profile) {
        (Some(text), _) => {
            let v = parse_quantity(text, Dimension::Length).map_err(|source| {
                ImpedanceArgError::Quantity {
                    option: "wavelength",
                    text: text.clone(),
                    source,
                }
            })?;
            if v > 0.0 && v.is_finite() {
                Ok(v)
            } else {
                Err(ImpedanceArgError::NotPositive {
                    option: "wavelength",
                    text: text.clone(),
                })
            }
        }
        (None, MagnetizationProfile::Sinusoidal { wavelength }) => Ok(*wavelength),
        (None, _) => Err(ImpedanceArgError::NoWavelength(scene.origin.clone())),
    }
}

/// Runs the scene form of the command.
pub fn run(args: &Args) -> CliResult {
    let scene = super::load_scene(&args.mesh, &args.set)?;
    let (length, width) = (scene.sheet.length, scene.sheet.width);
    let k = 2.0 * PI / wavelength(args, &scene)?;
    let drive = scene.field.kind.frequency();
    // (frequency, wavenumber) pairs
    let waves: Vec<(f64, f64)> = match (&args.frequencies, args.harmonics, drive) {
        (Some(text), None, _) => super::response::parse_frequencies(text)
            .map_err(ImpedanceArgError::Frequencies)?
            .into_iter()
            .map(|f| (f, k))
            .collect(),
        (Some(_), Some(_), _) => return Err(ImpedanceArgError::HarmonicsAndFrequencies.into()),
        (None, Some(n), Some(f)) => (1..=n.max(1))
            .map(|i| (i as f64 * f, i as f64 * k))
            .collect(),
        (None, None, Some(f)) => vec![(f, k)],
        (None, _, None) => return Err(ImpedanceArgError::NoFrequency(scene.origin.clone()).into()),
    };
    let mut warnings = Vec::new();
    let rod_kernel = match scene.fluid.model {
        magsheet::scene::FluidModel::Unsteady => {
            let (setup, setup_warnings) =
                magsheet::assemble::dynamics_setup::setup_from_scene(&scene)?;
            warnings.extend(setup_warnings);
            setup.unsteady.map(|u| u.normal)
        }
        _ => None,
    };
    let k_max = waves.iter().fold(0.0f64, |m, w| m.max(w.1));
    let f_max = waves.iter().fold(0.0f64, |m, w| m.max(w.0));
    let liquid = Liquid {
        density: scene.environment.fluid_density,
        viscosity: scene.environment.dynamic_viscosity(),
    };
    let re_max = liquid.density * 2.0 * PI * f_max * width * width / (4.0 * liquid.viscosity);
    let grid = match &args.grid {
        Some(text) => parse_grid(text)?,
        None => wave_grid(length, width, k_max, re_max),
    };
    let n = 3.0 * (grid.0 * grid.1) as f64;
    magsheet::limits::check(
        "magsheet impedance",
        "--grid",
        format!("{}x{}", grid.0, grid.1),
        "the dense complex mobility and its LU factors",
        2.0 * 16.0 * n * n,
    )?;
    let floating = scene.environment.medium == Medium::OnWater;
    let faces = if floating { 0.5 } else { 1.0 };
    if floating && rod_kernel.is_some() && scene.fluid.surface == SurfaceCondition::RigidLid {
        warnings.push(lid_warning(&scene));
    }
    let blade = BladeImpedance {
        fluid_density: liquid.density,
        viscosity: liquid.viscosity,
        width,
        immersion: faces,
    };
    let mut rows = Vec::with_capacity(waves.len());
    for &(f, k) in &waves {
        let omega = 2.0 * PI * f;
        let mut wave = sheet_wave_impedance(
            (length, width),
            grid,
            GridSpacing::Cosine,
            &liquid,
            omega,
            k,
        )?;
        wave.per_length *= faces;
        let rod = rod_kernel.as_ref().map(|m| {
            let z = m.impedance(omega);
            faer::c64::new(z.re, z.im)
        });
        rows.push(Row {
            frequency: f,
            wave,
            wavenumber: k,
            strip: blade.normal(omega),
            plane: plane_sheet_impedance(&liquid, omega, k) * (width * faces),
            rod,
            reynolds: blade.reynolds(omega),
        });
    }
    if args.json {
        print_json(&scene, grid, floating, &rows, &warnings);
    } else {
        for w in &warnings {
            eprintln!("warning: {w}");
        }
        print_text(&scene, grid, floating, &rows);
    }
    Ok(())
}

/// The rod's kernel of a floating sheet under `[fluid] surface = "rigid-lid"` carries the lid's
/// added mass (the strip's times `R(kW)`), while the 3-D solver's half-space here is the
/// pressure-release one (half the liquid-on-both-faces load): the `rod/Z im` column then
/// compares the two surface limits, not the rod's law with its reference.
fn lid_warning(scene: &Scene) -> String {
    format!(
        "{}: [fluid] surface = \"rigid-lid\": the rod's kernel carries the rigid lid's added \
         mass, the 3-D solver's half-space is pressure-release (p = 0 on the surface); the rod \
         column's added mass compares the two surface limits (\"pressure-release\" compares \
         like with like)",
        scene.origin
    )
}

fn print_json(
    scene: &Scene,
    grid: (usize, usize),
    floating: bool,
    rows: &[Row],
    warnings: &[String],
) {
    let col = |f: &dyn Fn(&Row) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let rod = |f: fn(faer::c64) -> f64| {
        rows.iter()
            .map(|r| r.rod.map(f))
            .collect::<Option<Vec<f64>>>()
    };
    let out = json!({
        "scene": scene.origin,
        "length_m": scene.sheet.length,
        "width_m": scene.sheet.width,
        "wavenumber_per_m": col(&|r| r.wavenumber),
        "kappa": col(&|r| r.wavenumber * scene.sheet.width),
        "grid": [grid.0, grid.1],
        "points": rows.first().map(|r| r.wave.points),
        "half_space": floating,
        "averaged_over": "the middle half of the sheet, L/4 <= s <= 3L/4",
        "frequencies_Hz": col(&|r| r.frequency),
        "reynolds_w": col(&|r| r.reynolds),
        "lambda_abs_per_m": col(&|r| r.wave.lambda_abs),
        "max_rule_points": rows.iter().map(|r| r.wave.max_rule_points).collect::<Vec<_>>(),
        "normal_impedance_re": col(&|r| r.wave.per_length.re),
        "normal_impedance_im": col(&|r| r.wave.per_length.im),
        "strip_impedance_re": col(&|r| r.strip.re),
        "strip_impedance_im": col(&|r| r.strip.im),
        "damping_ratio": col(&|r| r.wave.per_length.re / r.strip.re),
        "added_mass_ratio": col(&|r| r.wave.per_length.im / r.strip.im),
        "plane_sheet_re": col(&|r| r.plane.re),
        "plane_sheet_im": col(&|r| r.plane.im),
        "rod_impedance_re": rod(|z| z.re),
        "rod_impedance_im": rod(|z| z.im),
        "units": "N s/m^2 (load per length per normal velocity); re damping, im omega x added mass",
        "warnings": warnings,
    });
    println!("{out:#}");
}

fn print_text(scene: &Scene, grid: (usize, usize), floating: bool, rows: &[Row]) {
    println!(
        "{}: {:.4e} x {:.4e} m sheet, travelling wave, grid {}x{}{}",
        scene.origin,
        scene.sheet.length,
        scene.sheet.width,
        grid.0,
        grid.1,
        if floating {
            ", floating (liquid on one face: Z/2)"
        } else {
            ""
        }
    );
    println!(
        "normal impedance per length (N s/m^2) over the middle half; strip = Sader's law; \
         plane = W x the unbounded plane sheet; rod = the scene's fitted normal kernel"
    );
    println!(
        "{:>9} {:>7} {:>8} {:>11} {:>11} {:>11} {:>11} {:>8} {:>8} {:>11} {:>11} {:>8} {:>8}",
        "f (Hz)",
        "kW",
        "Re_w",
        "Z re",
        "Z im",
        "strip re",
        "strip im",
        "re/strip",
        "im/strip",
        "plane re",
        "plane im",
        "rod/Z re",
        "rod/Z im"
    );
    for r in rows {
        let z = r.wave.per_length;
        let (rod_re, rod_im) = r
            .rod
            .map_or((f64::NAN, f64::NAN), |m| (m.re / z.re, m.im / z.im));
        println!(
            "{:>9.3} {:>7.3} {:>8.3} {:>11.4e} {:>11.4e} {:>11.4e} {:>11.4e} {:>8.4} {:>8.4} {:>11.4e} {:>11.4e} {:>8.4} {:>8.4}",
            r.frequency, r.wavenumber * scene.sheet.width, r.reynolds, z.re, z.im, r.strip.re,
            r.strip.im, z.re / r.strip.re, z.im / r.strip.im, r.plane.re, r.plane.im, rod_re,
            rod_im
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_is_two_positive_counts() {
        assert_eq!(parse_grid("48x12").unwrap(), (48, 12));
        assert_eq!(parse_grid(" 8 X 6").unwrap(), (8, 6));
        for bad in ["48", "0x3", "ax3", "4x-1"] {
            assert!(
                matches!(parse_grid(bad), Err(ImpedanceArgError::Grid(_))),
                "{bad}"
            );
        }
    }
}
