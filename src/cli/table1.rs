//! `magsheet table1 [--json]`: the seed's Table 1 rows recomputed (floating on water, submerged,
//! under-water framed) beside the seed's values and the differences. The scenes are the ones in
//! scenes/ (compiled in).
//!
//! Row 2 (the on-water swimmer submerged, seed Fig. 10) is printed under two readings of the
//! seed's free, "perfectly aligned" sheet: magsheet's held mean-line gauge (the deflection from
//! the sheet's mean line, `[boundary] orientation = "held"`) and the seed's Algorithm 1 taken
//! literally (the deflection from the s = 0 end's tangent, the tilt kept, `"start-tangent"`).
//! Row 3 (the under-water swimmer) is the clamped (fixed-fixed) frame the seed describes, with
//! R_e printed against the frame span, which the seed does not give.
use serde_json::json;

use super::CliResult;
use magsheet::names::Named;
use magsheet::scene::{Orientation, Scene};
use magsheet::statics::{StaticSweep, StaticsProblem};

#[derive(clap::Args)]
pub struct Args {
    /// Print machine-readable JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// One row of the table: the seed's setting and numbers, the scene that recomputes them.
pub struct Row {
    pub name: &'static str,
    /// The seed's mode column ("sim." or "exp.").
    pub seed_mode: &'static str,
    pub file: &'static str,
    pub text: &'static str,
    /// The orientation reading of a free submerged sheet, overriding the scene's.
    pub orientation: Option<Orientation>,
    /// Seed R_nor, epsilon, psi.
    pub seed: [f64; 3],
}

pub const ROWS: &[Row] = &[
    Row {
        name: "onwater swimmer, water surface",
        seed_mode: "sim.",
        file: "scenes/floating_table1.toml",
        text: include_str!("../../scenes/floating_table1.toml"),
        orientation: None,
        seed: [0.047, 0.932, 0.093],
    },
    Row {
        name: "onwater swimmer, under water (held)",
        seed_mode: "sim.",
        file: "scenes/submerged_fig10.toml",
        text: include_str!("../../scenes/submerged_fig10.toml"),
        orientation: Some(Orientation::Held),
        seed: [0.087, 0.744, 1.035],
    },
    Row {
        name: "onwater swimmer, under water (start-tangent)",
        seed_mode: "sim.",
        file: "scenes/submerged_fig10.toml",
        text: include_str!("../../scenes/submerged_fig10.toml"),
        orientation: Some(Orientation::StartTangent),
        seed: [0.087, 0.744, 1.035],
    },
    Row {
        name: "underwater swimmer, under water (clamped)",
        seed_mode: "exp.",
        file: "scenes/underwater_fig11_clamped.toml",
        text: include_str!("../../scenes/underwater_fig11_clamped.toml"),
        orientation: None,
        seed: [0.075, 0.937, 0.781],
    },
];

/// The frame spans (m) of the under-water row's R_e scan.
pub const SPANS: &[f64] = &[2.0e-3, 2.04e-3, 2.065e-3, 2.1e-3, 2.15e-3];

/// The seed's measured equivalent radius of the under-water swimmer (Fig. 11 m), m.
pub const SEED_R_E: f64 = 166e-6;

/// Why the two readings of row 2 differ (printed under the table).
pub const READINGS_NOTE: &str = "row 2 under two readings of the free, aligned sheet: \"held\" \
measures the deflection from the sheet's mean line (a uniform couple holds it, the net torque \
balanced); \"start-tangent\" is the seed's Algorithm 1 taken literally: the shape is integrated \
from the s = 0 end with zero deflection and slope there and the rigid tilt this leaves is kept. \
In both a uniform holding couple takes the net torque; the start-tangent shape carries a rigid \
tilt a + b s relative to the held one, which projects onto the TWC fit (b s has a sin(2 pi s / L) \
component): hence its larger R_nor for nearly the same bending.";

/// The scene of a row, with its orientation reading applied.
pub fn row_scene(row: &Row) -> Result<Scene, Box<dyn std::error::Error>> {
    let mut scene = Scene::from_toml_str(row.text, row.file)?;
    if let Some(o) = row.orientation {
        scene.boundary.orientation = o;
    }
    Ok(scene)
}

/// The statics sweep of a row.
pub fn solve_row(row: &Row) -> Result<StaticSweep, Box<dyn std::error::Error>> {
    let scene = row_scene(row)?;
    Ok(StaticsProblem::new(&scene)?.sweep()?)
}

/// One row of [`span_scan`]: (frame span m, R_e m, R_nor).
pub type SpanRow = (f64, f64, f64);

/// R_e (m) and R_nor of the clamped under-water row at each frame span of [`SPANS`].
pub fn span_scan() -> Result<Vec<SpanRow>, Box<dyn std::error::Error>> {
    let row = &ROWS[3];
    let mut out = Vec::new();
    for &span in SPANS {
        let mut scene = row_scene(row)?;
        scene.boundary.frame_span = Some(span);
        let sw = StaticsProblem::new(&scene)?.sweep()?;
        out.push((span, sw.twc.r_e, sw.twc.r_nor));
    }
    Ok(out)
}

pub fn run(args: Args) -> CliResult {
    let mut rows = Vec::new();
    for row in ROWS {
        let sweep = solve_row(row)?;
        let t = &sweep.twc;
        let [r, e, p] = row.seed;
        rows.push(json!({
            "name": row.name, "scene": row.file, "seed_mode": row.seed_mode,
            "formulation": sweep.formulation,
            "orientation": row.orientation.map(|o| o.name()),
            "ours": {"R_nor": t.r_nor, "epsilon": t.epsilon, "psi": t.psi, "R_e_m": t.r_e},
            "seed": {"R_nor": r, "epsilon": e, "psi": p},
            "difference": {"R_nor": t.r_nor - r, "epsilon": t.epsilon - e, "psi": t.psi - p},
        }));
    }
    let scan = span_scan()?;
    if args.json {
        let scan: Vec<_> = scan
            .iter()
            .map(|(s, re, rn)| json!({"frame_span_m": s, "R_e_m": re, "R_nor": rn}))
            .collect();
        println!(
            "{}",
            serde_json::to_string_pretty(&json!({
                "rows": rows,
                "readings_note": READINGS_NOTE,
                "underwater_span_scan": scan,
                "seed_R_e_m": SEED_R_E,
            }))?
        );
        return Ok(());
    }
    println!("Table 1 (seed) against magsheet statics (ours); differences ours - seed");
    println!(
        "{:<45} {:>5} | {:>7} {:>7} {:>7} | {:>7} {:>7} {:>7} | {:>8} {:>8} {:>8}",
        "row", "seed", "R_nor", "eps", "psi", "R_nor", "eps", "psi", "dR_nor", "deps", "dpsi"
    );
    println!(
        "{:<45} {:>5} | {:^23} | {:^23} |",
        "", "mode", "seed", "ours"
    );
    for r in &rows {
        let g = |a: &str, b: &str| r[a][b].as_f64().unwrap_or(f64::NAN);
        println!(
            "{:<45} {:>5} | {:>7.3} {:>7.3} {:>7.3} | {:>7.3} {:>7.3} {:>7.3} | {:>+8.3} {:>+8.3} {:>+8.3}",
            r["name"].as_str().unwrap_or(""),
            r["seed_mode"].as_str().unwrap_or(""),
            g("seed", "R_nor"),
            g("seed", "epsilon"),
            g("seed", "psi"),
            g("ours", "R_nor"),
            g("ours", "epsilon"),
            g("ours", "psi"),
            g("difference", "R_nor"),
            g("difference", "epsilon"),
            g("difference", "psi"),
        );
    }
    println!("travelling sinusoidal wave: epsilon 1, psi 0 by definition (unit test in src/analysis/twc.rs)");
    println!();
    println!("{READINGS_NOTE}");
    println!();
    println!(
        "under-water row, clamped frame: R_e against the frame span (seed: R_e = {:.0} um measured; \
         the span is not given)",
        SEED_R_E * 1e6
    );
    println!(
        "{:>16} {:>10} {:>8}",
        "frame span (mm)", "R_e (um)", "R_nor"
    );
    for (s, re, rn) in &scan {
        println!("{:>16.3} {:>10.1} {:>8.4}", s * 1e3, re * 1e6, rn);
    }
    Ok(())
}
