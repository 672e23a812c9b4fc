//! Grid studies of the 3-D unsteady Stokes solver against closed forms:
//! `solver_convergence plane LAMBDA_OVER_K CELLS_PER_WAVELENGTH` (a sheet 3 x 1.5 wavelengths,
//! the central quarter, against the plane sheet `2 mu q (q + k) / k`) and
//! `solver_convergence sphere N BETA` (the cube sphere with `6 N^2` cells against Stokes'
//! oscillating sphere, `beta = a sqrt(omega / 2 nu)`). Prints the relative errors.
use std::f64::consts::PI;
use std::time::Instant;

use physics::fluid::oscillatory_resistance::{sphere_translation_impedance, Liquid};
use physics::fluid::travelling_wave::{normal_wave_impedance, plane_sheet_impedance};
use physics::surface_mesh::SurfaceMesh;

const WATER: Liquid = Liquid {
    density: 1000.0,
    viscosity: 1e-3,
};

fn plane(lambda_over_k: f64, per_wavelength: usize) {
    let wavelength = 1e-3;
    let k = 2.0 * PI / wavelength;
    let (length, width) = (3.0 * wavelength, 1.5 * wavelength);
    let mesh = SurfaceMesh::rectangle(length, width, 3 * per_wavelength, 3 * per_wavelength / 2);
    let (body, _) = mesh.oscillating_body().expect("a rectangle");
    let centre =
        |p: [f64; 3]| (0.25 * length..=0.75 * length).contains(&p[0]) && p[1].abs() <= 0.25 * width;
    let omega = (lambda_over_k * k).powi(2) * WATER.viscosity / WATER.density;
    let wave = normal_wave_impedance(&body, &WATER, omega, k, 1.0, &centre).expect("solvable");
    let z = wave.per_length;
    let exact = plane_sheet_impedance(&WATER, omega, k);
    let h = wavelength / per_wavelength as f64;
    println!(
        "plane |lambda|/k {lambda_over_k} cells/wavelength {per_wavelength} |lambda| h {:.2}: damping {:+.4} added mass {:+.4} (rule {} points)",
        wave.lambda_abs * h,
        z.re / exact.re - 1.0,
        z.im / exact.im - 1.0,
        wave.max_rule_points
    );
}

fn sphere(n: usize, beta: f64) {
    let a = 1e-3;
    let (body, _) = SurfaceMesh::cube_sphere(a, n)
        .oscillating_body()
        .expect("a closed sphere");
    let omega = 2.0 * WATER.viscosity / WATER.density * beta * beta / (a * a);
    let imp = body.impedance(&WATER, omega).expect("solvable");
    let z = (imp.z[0][0] + imp.z[1][1] + imp.z[2][2]) / 3.0;
    let exact = sphere_translation_impedance(&WATER, a, omega);
    println!(
        "sphere N {} beta {beta}: damping {:+.4} added mass {:+.4} (rule {} points)",
        body.grid.len(),
        z.re / exact.re - 1.0,
        z.im / exact.im - 1.0,
        imp.max_rule_points
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize| -> f64 { args[i].parse().expect("a number") };
    let start = Instant::now();
    match args.first().map(String::as_str) {
        Some("plane") => plane(num(1), num(2) as usize),
        Some("sphere") => sphere(num(1) as usize, num(2)),
        _ => eprintln!(
            "usage: solver_convergence plane LAMBDA_OVER_K CELLS_PER_WAVELENGTH | sphere N BETA"
        ),
    }
    eprintln!("{:.1} s", start.elapsed().as_secs_f64());
}
