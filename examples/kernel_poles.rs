//! How many poles the unsteady fluid's memory kernel needs: the fit's error against the exact
//! blade impedances per pole grid, for the sections of the given scenes.
//! `cargo run --release --example kernel_poles -- SCENE...`
//!
//! For each scene it takes the section the unsteady model fits (width W, liquid on one face when
//! floating, the RFT drag of the scene as c_0, the default band [f/2, 40 f]) and fits three
//! targets on each pole grid (poles per decade 2, 3, 4, 6; margin beyond the band 10 or 3):
//! Sader's strip impedance Z_n (relative to |Z|), the finite-width corrected normal one of the
//! travelling wave where it applies (damping relative to Re Z, as the run fits it) and the skin
//! friction Z_t. Printed: the poles kept (states per node and direction), the relative error
//! at the drive frequency and its harmonics 2-4 (for the corrected normal target the damping's,
//! Re Z, which is what that fit weighs), and the largest error over the band
//! ([`MemoryKernel::max_relative_error`], 400 points). A study, not a check: the scenes' runs
//! are the check (README "The water's inertia").
use std::f64::consts::PI;

use magsheet::assemble::{effective_radius, rft_drag};
use magsheet::physics::fluid::finite_width::WavingBlade;
use magsheet::physics::fluid::unsteady::{BladeImpedance, FitRows, MemoryKernel, PoleGrid};
use magsheet::scene::{FieldKind, MagnetizationProfile, Medium, Scene};
use nalgebra::Complex;

type C64 = Complex<f64>;

/// The drive frequency f, Hz, of a rotating or oscillating field.
fn drive_frequency(scene: &Scene) -> f64 {
    match scene.field.kind {
        FieldKind::Rotating { frequency, .. } | FieldKind::Oscillating { frequency, .. } => {
            frequency
        }
        FieldKind::Constant { .. } => panic!("the unsteady fluid needs a periodic field"),
    }
}

/// One target of the fit: its name, the impedance, (c_0, m_inf) and how its rows are weighed.
struct Target<'a> {
    name: &'static str,
    impedance: Box<dyn Fn(f64) -> C64 + 'a>,
    drag_mass: (f64, f64),
    rows: FitRows,
}

/// The error of `kernel` against `target` at w: relative to |Z|, or of the damping alone.
fn error_at(kernel: &MemoryKernel, target: &Target, w: f64) -> f64 {
    let (fit, exact) = (kernel.impedance(w), (target.impedance)(w));
    match target.rows {
        FitRows::RelativeToMagnitude => (fit - exact).norm() / exact.norm(),
        FitRows::DampingRelative => (fit.re - exact.re).abs() / exact.re.abs(),
    }
}

fn targets<'a>(scene: &Scene, blade: &'a BladeImpedance, f: f64) -> Vec<Target<'a>> {
    let floating = scene.environment.medium == Medium::OnWater;
    let xi = rft_drag(scene, effective_radius(scene)).expect("RFT drag");
    let xi = if floating { xi.half_space() } else { xi };
    let mut out = vec![
        Target {
            name: "Z_n strip",
            impedance: Box::new(|w| blade.normal(w)),
            drag_mass: (xi.xi_n, blade.potential_added_mass()),
            rows: FitRows::RelativeToMagnitude,
        },
        Target {
            name: "Z_t",
            impedance: Box::new(|w| blade.tangential(w)),
            drag_mass: (xi.xi_t, 0.0),
            rows: FitRows::RelativeToMagnitude,
        },
    ];
    if let MagnetizationProfile::Sinusoidal { wavelength } = scene.magnetization.profile {
        let waving = WavingBlade {
            blade: *blade,
            phase_speed: Some(wavelength * f),
        };
        out.insert(
            1,
            Target {
                name: "Z_n finite-width (Re)",
                impedance: Box::new(move |w| waving.normal(w)),
                drag_mass: (xi.xi_n, blade.potential_added_mass()),
                rows: FitRows::DampingRelative,
            },
        );
    }
    out
}

/// The scene's section as the unsteady model takes it: liquid on one face when floating.
fn section_blade(scene: &Scene) -> BladeImpedance {
    BladeImpedance {
        fluid_density: scene.environment.fluid_density,
        viscosity: scene.environment.dynamic_viscosity(),
        width: scene.sheet.width,
        immersion: if scene.environment.medium == Medium::OnWater {
            0.5
        } else {
            1.0
        },
    }
}

fn study(path: &str) {
    let scene = Scene::from_file(std::path::Path::new(path)).expect("scene");
    let f = drive_frequency(&scene);
    let blade = section_blade(&scene);
    let band = (2.0 * PI * 0.5 * f, 2.0 * PI * 40.0 * f);
    println!(
        "{path}: f = {f} Hz, W = {:.3} mm, band [f/2, 40 f]",
        1e3 * blade.width
    );
    println!(
        "  {:<22} {:>4} {:>6} {:>5} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "target", "p/dec", "margin", "kept", "err f", "err 2f", "err 3f", "err 4f", "max band"
    );
    for target in targets(&scene, &blade, f) {
        for margin in [10.0, 3.0] {
            for per_decade in [2, 3, 4, 6, 12] {
                let poles = PoleGrid { per_decade, margin };
                let kernel = MemoryKernel::fit_on_poles(
                    &*target.impedance,
                    target.drag_mass,
                    band,
                    target.rows,
                    poles,
                )
                .expect("fit");
                let harmonics: Vec<String> = (1..=4)
                    .map(|h| {
                        format!(
                            "{:9.2e}",
                            error_at(&kernel, &target, 2.0 * PI * f * h as f64)
                        )
                    })
                    .collect();
                println!(
                    "  {:<22} {:>4} {:>6} {:>5} {} {:9.2e}",
                    target.name,
                    per_decade,
                    margin,
                    kernel.states(),
                    harmonics.join(" "),
                    kernel.max_relative_error(&*target.impedance, 400)
                );
            }
        }
    }
}

/// The default grid's fit below and at the low end of the band, per band low end (Hz, the high
/// end kept at 40 f): the error at frequencies from f/256 up to f, where the fit is an
/// extrapolation (a slow turn or a beat of the drive lives there).
fn below_band(path: &str) {
    let scene = Scene::from_file(std::path::Path::new(path)).expect("scene");
    let f = drive_frequency(&scene);
    let blade = section_blade(&scene);
    let probes: Vec<f64> = (0..=8).map(|k| f / 2f64.powi(8 - k)).collect();
    println!("{path}: default grid, error below the band (frequencies in Hz)");
    let heads: Vec<String> = probes.iter().map(|p| format!("{p:9.3}")).collect();
    println!(
        "  {:<22} {:>7} {:>5} {}",
        "target",
        "low Hz",
        "kept",
        heads.join(" ")
    );
    for target in targets(&scene, &blade, f) {
        for low in [f / 8.0, f / 4.0, f / 2.0, f] {
            let band = (2.0 * PI * low, 2.0 * PI * 40.0 * f);
            let kernel = MemoryKernel::fit_on_poles(
                &*target.impedance,
                target.drag_mass,
                band,
                target.rows,
                PoleGrid::default(),
            )
            .expect("fit");
            let errors: Vec<String> = probes
                .iter()
                .map(|&p| format!("{:9.2e}", error_at(&kernel, &target, 2.0 * PI * p)))
                .collect();
            println!(
                "  {:<22} {:>7} {:>5} {}",
                target.name,
                low,
                kernel.states(),
                errors.join(" ")
            );
        }
    }
}

fn main() {
    let scenes: Vec<String> = std::env::args().skip(1).collect();
    assert!(!scenes.is_empty(), "usage: kernel_poles SCENE...");
    for path in &scenes {
        study(path);
        below_band(path);
    }
}
