//! The travelling-wave normal impedance of the 3-D oscillatory solver
//! ([`magsheet::physics::fluid::travelling_wave`]) against its two limits: the closed-form
//! unbounded plane sheet (`kW -> inf`, derived in the module doc) and Sader's strip (`kW -> 0`).
//!
//! Run the tables with `cargo test --release --test validation fluid_travelling_wave:: -- --nocapture`.
use std::f64::consts::PI;

use magsheet::mesh::{GridSpacing, SurfaceMesh};
use magsheet::physics::fluid::finite_width::{compute_correction, CorrectionTable};
use magsheet::physics::fluid::oscillatory_resistance::Liquid;
use magsheet::physics::fluid::travelling_wave::{
    normal_wave_impedance, plane_sheet_impedance, sheet_wave_impedance,
};
use magsheet::physics::fluid::unsteady::BladeImpedance;

const WATER: Liquid = Liquid {
    density: 1000.0,
    viscosity: 1e-3,
};

/// A sheet three wavelengths long and 1.5 wide (12 cells per wavelength both ways), the load per
/// area averaged over its central quarter (the middle half along and across), against the plane
/// sheet's 2 mu q (q + k) / k at |lambda| / k = 0.5, 1, 2, 5, 10 (|lambda| = sqrt(omega / nu);
/// cells |lambda| h = 0.26 to 5.2). The edges perturb the pressure as e^{-k d}, d >= 0.375
/// wavelengths from the patch (10 % at its border, less on average); measured in the README;
/// 6 % allowed. At |lambda| / k = 5 and 10 the damping is a tenth of |Z| or less, the part a
/// wave-phase error of the panels would spoil (+17 % and +40 % with piecewise-constant phase):
/// 3 % allowed on it there (measured +1.1 %, -0.5 %).
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn wide_sheet_matches_the_plane_sheet() {
    let wavelength = 1e-3;
    let k = 2.0 * PI / wavelength;
    let (length, width) = (3.0 * wavelength, 1.5 * wavelength);
    let mesh = SurfaceMesh::rectangle(length, width, 36, 18);
    let (body, _) = mesh.oscillating_body().unwrap();
    let centre =
        |p: [f64; 3]| (0.25 * length..=0.75 * length).contains(&p[0]) && p[1].abs() <= 0.25 * width;
    println!("|lambda|/k  Re(Z/Z_plane)-1  Im(Z/Z_plane)-1   Z_plane (N s/m^3)");
    for ratio in [0.5, 1.0, 2.0, 5.0, 10.0] {
        let omega = (ratio * k).powi(2) * WATER.viscosity / WATER.density;
        let z = normal_wave_impedance(&body, &WATER, omega, k, 1.0, &centre)
            .unwrap()
            .per_length;
        let plane = plane_sheet_impedance(&WATER, omega, k);
        let (re, im) = (z.re / plane.re - 1.0, z.im / plane.im - 1.0);
        println!("{ratio:10} {re:+.4} {im:+.4}   {plane:.4e}");
        let damping_allowed = if ratio >= 5.0 { 0.03 } else { 0.06 };
        assert!(
            re.abs() < damping_allowed && im.abs() < 0.06,
            "|lambda|/k {ratio}: {re} {im}"
        );
    }
}

/// A long slow wave (kW = 0.1, the sheet 20 W long, a third of a wavelength) is locally a
/// heaving strip: the middle half's impedance per length against Sader's strip at Re_w = 10.
/// The heave test of `fluid_oscillatory` measures the six-across plate at -7.1 % (damping) and
/// -6.4 % (added mass) against Sader there; the wave's curvature changes the load by
/// O((kW)^2) = 1 % (measured -7.7 %, -6.7 %): 12 % allowed, as there.
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn long_wave_matches_sader_strip() {
    let width = 1e-3;
    let k = 0.1 / width;
    let re_w = 10.0;
    let omega = re_w * 4.0 * WATER.viscosity / (WATER.density * width * width);
    let z = sheet_wave_impedance(
        (20.0 * width, width),
        (80, 6),
        GridSpacing::Uniform,
        &WATER,
        omega,
        k,
    )
    .unwrap()
    .per_length;
    let strip = BladeImpedance {
        fluid_density: WATER.density,
        viscosity: WATER.viscosity,
        width,
        immersion: 1.0,
    }
    .normal(omega);
    let (re, im) = (z.re / strip.re - 1.0, z.im / strip.im - 1.0);
    println!("kW 0.1, Re_w 10: damping {re:+.4}, added mass {im:+.4} against Sader's strip");
    assert!(re.abs() < 0.12 && im.abs() < 0.12, "{z} vs {strip}");
}

/// The shipped finite-width table against the solver: two table points recomputed
/// (deterministic: the stored six digits, 1e-5 relative allowed) and one point between the
/// table's nodes, the Fig. 9 swimmer's drive (kW = 2.887, Re_w = 45.4), where the difference is
/// the interpolation error (5 % allowed; measured in the README).
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn finite_width_table_matches_the_solver() {
    let table = CorrectionTable::shipped();
    for (kappa, re_w) in [(3.0, 10.0), (5.0, 3.0)] {
        let (d, m, _) = compute_correction(kappa, re_w).unwrap();
        let (td, tm) = table.ratios(kappa, re_w);
        println!("kappa {kappa} Re_w {re_w}: solver {d:.6} {m:.6}, table {td:.6} {tm:.6}");
        assert!((d / td - 1.0).abs() < 1e-5 && (m / tm - 1.0).abs() < 1e-5);
    }
    let (kappa, re_w) = (2.0 * PI * 0.85 / 1.85, 45.396);
    let (d, m, _) = compute_correction(kappa, re_w).unwrap();
    let (td, tm) = table.ratios(kappa, re_w);
    let (ed, em) = (td / d - 1.0, tm / m - 1.0);
    println!("kappa {kappa:.4} Re_w {re_w}: solver {d:.4} {m:.4}, interpolated {td:.4} {tm:.4} ({ed:+.4} {em:+.4})");
    assert!(ed.abs() < 0.05 && em.abs() < 0.05);
}

/// Grid convergence with the observed order fitted, at the drive of the Fig. 11 / Fig. 12 sheet
/// (kW = 6, Re_w = 277, L/W = 1.05, beyond the old table): 13 cells along, 12, 18, 27
/// cosine-spaced across (ratio 1.5). The order from the three damping ratios,
/// p = ln((d12 - d18) / (d18 - d27)) / ln 1.5, must show convergence (p > 1; measured 3.3), and
/// the finest grid must lie within 1 % of the Richardson limit d27 + (d27 - d18) / (1.5^p - 1)
/// (measured 0.1 %); the added mass likewise (measured p = 1.6, 0.2 %).
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn fig12_sheet_converges_with_a_fitted_order() {
    use magsheet::physics::fluid::finite_width::compute_correction_on;
    let sheet = |n: usize| {
        compute_correction_on(6.0, 277.0, (2.2 / 2.1, 13, n), GridSpacing::Cosine).unwrap()
    };
    let (a, b, c) = (sheet(12), sheet(18), sheet(27));
    for (part, (x, y, z)) in [
        ("damping", (a.0, b.0, c.0)),
        ("added mass", (a.1, b.1, c.1)),
    ] {
        let p = ((x - y) / (y - z)).ln() / 1.5f64.ln();
        let limit = z + (z - y) / (1.5f64.powf(p) - 1.0);
        println!("{part}: {x:.5} {y:.5} {z:.5}, order {p:.2}, limit {limit:.5}");
        assert!(p > 1.0, "{part}: order {p}");
        assert!((z / limit - 1.0).abs() < 0.01, "{part}: {z} vs {limit}");
    }
}
