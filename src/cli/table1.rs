//! `magsheet table1 [--json]`: the seed's Table 1 rows recomputed (floating on water, submerged,
//! under-water framed) beside the seed's values and the differences. The scenes are the ones in
//! scenes/ (compiled in).
use serde_json::json;

use super::CliResult;
use magsheet::scene::Scene;
use magsheet::statics::StaticsProblem;

#[derive(clap::Args)]
pub struct Args {
    /// Print machine-readable JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// (name, seed mode, scene file, scene text, seed R_nor, epsilon, psi).
pub const ROWS: &[(&str, &str, &str, &str, f64, f64, f64)] = &[
    (
        "onwater swimmer, water surface",
        "sim.",
        "scenes/floating_table1.toml",
        include_str!("../../scenes/floating_table1.toml"),
        0.047,
        0.932,
        0.093,
    ),
    (
        "onwater swimmer, under water",
        "sim.",
        "scenes/submerged_fig10.toml",
        include_str!("../../scenes/submerged_fig10.toml"),
        0.087,
        0.744,
        1.035,
    ),
    (
        "underwater swimmer, under water",
        "exp.",
        "scenes/underwater_fig11.toml",
        include_str!("../../scenes/underwater_fig11.toml"),
        0.075,
        0.937,
        0.781,
    ),
];

pub fn run(args: Args) -> CliResult {
    let mut rows = Vec::new();
    for (name, mode, file, text, r, e, p) in ROWS {
        let scene = Scene::from_toml_str(text, file)?;
        let sweep = StaticsProblem::new(&scene)?.sweep()?;
        let t = &sweep.twc;
        rows.push(json!({
            "name": name, "scene": file, "seed_mode": mode, "formulation": sweep.formulation,
            "ours": {"R_nor": t.r_nor, "epsilon": t.epsilon, "psi": t.psi, "R_e_m": t.r_e},
            "seed": {"R_nor": r, "epsilon": e, "psi": p},
            "difference": {"R_nor": t.r_nor - r, "epsilon": t.epsilon - e, "psi": t.psi - p},
        }));
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&json!({"rows": rows}))?);
        return Ok(());
    }
    println!("Table 1 (seed) against magsheet statics (ours); differences ours - seed");
    println!(
        "{:<34} {:>5} | {:>7} {:>7} {:>7} | {:>7} {:>7} {:>7} | {:>8} {:>8} {:>8}",
        "row", "seed", "R_nor", "eps", "psi", "R_nor", "eps", "psi", "dR_nor", "deps", "dpsi"
    );
    println!(
        "{:<34} {:>5} | {:^23} | {:^23} |",
        "", "mode", "seed", "ours"
    );
    for r in &rows {
        let g = |a: &str, b: &str| r[a][b].as_f64().unwrap_or(f64::NAN);
        println!(
            "{:<34} {:>5} | {:>7.3} {:>7.3} {:>7.3} | {:>7.3} {:>7.3} {:>7.3} | {:>+8.3} {:>+8.3} {:>+8.3}",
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
    Ok(())
}
