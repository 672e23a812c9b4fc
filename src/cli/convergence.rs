//! `magsheet convergence SCENE [--periods P] [--json]`: error against wall time in elements and
//! in rtol for a dynamics scene, with the observed orders (see `magsheet::dynamics::convergence`).
use std::path::PathBuf;

use magsheet::dynamics::convergence::study;
use magsheet::io::interrupt;
use magsheet::scene::Scene;

use super::CliResult;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// Field periods simulated by every run.
    #[arg(long, default_value_t = 1.0)]
    pub periods: f64,
    /// Print JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> CliResult {
    interrupt::install();
    let scene = Scene::from_file(&args.scene)?;
    eprintln!(
        "convergence study of {} over {} period(s)...",
        scene.origin, args.periods
    );
    let s = study(&scene, args.periods, &interrupt::requested)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&s)?);
        return Ok(());
    }
    println!("series    elements  rtol      error(end shape)/L  wall_s    steps");
    for r in &s.rows {
        println!(
            "{:<9} {:>8}  {:<8.0e}  {:<18.3e}  {:<8.4}  {}",
            r.series, r.elements, r.rtol, r.error, r.wall_s, r.steps
        );
    }
    println!(
        "observed order: {:.2} in the element size (reference {} elements), {:.2} in rtol",
        s.order_elements, s.reference_elements, s.order_rtol
    );
    Ok(())
}
