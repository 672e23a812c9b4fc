//! `magsheet meniscus [--json]`: solves the Young-Laplace meniscus (seed Eq. 15) for a range of
//! surface-tension angles, tabulates theta_t against the edge depth h(0), fits a line and
//! compares it with the seed's Eq. 16 (slope -384.7 rad/m, intercept 7.652e-6 rad).
use serde_json::json;

use super::CliResult;
use magsheet::physics::meniscus::{
    capillary_length, fit_line, semi_infinite_depth, solve_young_laplace, SEED_FAR_DISTANCE,
    SEED_INTERCEPT, SEED_SLOPE,
};
use magsheet::physics::root_bracket::bisect;

#[derive(clap::Args)]
pub struct Args {
    /// Print machine-readable JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// Largest |theta_t| of the table, degrees.
    #[arg(long, allow_hyphen_values = true, default_value_t = 60.0)]
    pub max_angle_deg: f64,
    /// Number of table rows.
    #[arg(long, default_value_t = 25)]
    pub points: usize,
    /// Surface tension, N/m.
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.072)]
    pub surface_tension: f64,
    /// Water density, kg/m^3.
    #[arg(long, allow_hyphen_values = true, default_value_t = 1000.0)]
    pub density: f64,
    /// Gravity, m/s^2.
    #[arg(long, allow_hyphen_values = true, default_value_t = 9.8)]
    pub gravity: f64,
}

pub fn run(args: Args) -> CliResult {
    for (name, v) in [
        ("--surface-tension", args.surface_tension),
        ("--density", args.density),
        ("--gravity", args.gravity),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("{name} {v}: must be a positive finite number (SI units)").into());
        }
    }
    magsheet::limits::check(
        "magsheet meniscus",
        "--points",
        args.points,
        "the table (angle, height and text per row)",
        args.points as f64 * (2.0 * 8.0 + 64.0),
    )?;
    if args.points < 3 || !(args.max_angle_deg > 0.0 && args.max_angle_deg < 89.0) {
        return Err("need --points >= 3 and 0 < --max-angle-deg < 89".into());
    }
    let rho_g = args.density * args.gravity;
    let gamma = args.surface_tension;
    let lc = capillary_length(rho_g, gamma);
    let tm = args.max_angle_deg.to_radians();
    let thetas: Vec<f64> = (0..args.points)
        .map(|i| -tm + 2.0 * tm * i as f64 / (args.points - 1) as f64)
        .collect();
    let h0: Vec<f64> = thetas
        .iter()
        .map(|&t| solve_young_laplace(t, rho_g, gamma, SEED_FAR_DISTANCE))
        .collect();
    let (intercept, slope, r2) = fit_line(&h0, &thetas);
    // Symmetric range whose straight-line fit has the seed's slope (the law steepens with angle).
    let fit_at = |tmax: f64| {
        let th: Vec<f64> = (0..41)
            .map(|i| -tmax + 2.0 * tmax * i as f64 / 40.0)
            .collect();
        let h: Vec<f64> = th
            .iter()
            .map(|&t| semi_infinite_depth(t, rho_g, gamma))
            .collect();
        fit_line(&h, &th).1
    };
    let seed_range = bisect(0.01, 1.55, 60, |tmax| fit_at(tmax) > SEED_SLOPE);
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&json!({
                "table": thetas.iter().zip(&h0).map(|(t, h)| json!({"theta_t_rad": t, "h0_m": h})).collect::<Vec<_>>(),
                "fit": {"slope_rad_per_m": slope, "intercept_rad": intercept, "r_squared": r2,
                        "max_angle_rad": tm},
                "seed": {"slope_rad_per_m": SEED_SLOPE, "intercept_rad": SEED_INTERCEPT, "r_squared": 0.9994},
                "inverse_capillary_length_per_m": 1.0 / lc,
                "symmetric_range_giving_seed_slope_rad": seed_range,
                "far_distance_m": SEED_FAR_DISTANCE,
            }))?
        );
        return Ok(());
    }
    println!(
        "Young-Laplace meniscus (seed Eq. 15), h'(0) = tan theta_t, h({SEED_FAR_DISTANCE} m) = 0"
    );
    println!("{:>12} {:>14}", "theta_t deg", "h(0) um");
    for (t, h) in thetas.iter().zip(&h0) {
        println!("{:>12.2} {:>14.3}", t.to_degrees(), h * 1e6);
    }
    println!(
        "fit over |theta_t| <= {:.1} deg: theta_t = {:.4e} rad {:+.2} rad/m * h(0)   (R^2 {:.5})",
        args.max_angle_deg, intercept, slope, r2
    );
    println!(
        "seed Eq. 16:                theta_t = {SEED_INTERCEPT:.4e} rad {SEED_SLOPE:+.2} rad/m * h(0)   (R^2 0.9994)"
    );
    println!(
        "small-angle slope -1/l_c = {:.2} rad/m; a symmetric fit reaches the seed's slope over |theta_t| <= {:.1} deg",
        -1.0 / lc,
        seed_range.to_degrees()
    );
    Ok(())
}
