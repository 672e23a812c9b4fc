//! `magsheet merge OUT.h5 SHARD1.h5 SHARD2.h5 ... [--force] [--json] [--no-plots]`: joins the
//! shard results of one sweep (`magsheet sweep --shard i/n`) into one result with its CSV summary
//! and figures. The shards must come from the same sweep (same hash of the sweep and scene text)
//! and hold no common point; grid points that no shard holds are reported.
use std::path::{Path, PathBuf};

use magsheet::io::hdf5::ResultFile;
use magsheet::results::sweep::{merge, SweepResult};
use magsheet::study::sweep_plot::plot_sweep;

use super::CliResult;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The merged HDF5 result to write.
    pub output: PathBuf,
    /// Shard results of one sweep.
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// Overwrite existing output files.
    #[arg(long)]
    pub force: bool,
    /// Print the JSON array of the points on stdout.
    #[arg(long)]
    pub json: bool,
    /// Do not write the PNG figures.
    #[arg(long)]
    pub no_plots: bool,
}

pub fn run(args: Args) -> CliResult {
    let csv = args.output.with_extension("csv");
    magsheet::io::output_file::check_new_files([args.output.as_path(), csv.as_path()], args.force)?;
    let mut shards = Vec::new();
    for p in &args.shards {
        shards.push((p.clone(), SweepResult::read_hdf5(p)?));
    }
    let merged = merge(&shards)?;
    // Provenance of the first shard (same sweep, same scene).
    let first = ResultFile::open(&shards[0].0)?;
    let prov = first.provenance()?;
    let scene_text = prov["scene_text"].as_str().unwrap_or_default().to_string();
    let resolved = prov
        .get("resolved_parameters")
        .cloned()
        .unwrap_or(serde_json::Value::Null);
    drop(first);
    let written = merged.write_hdf5(
        &args.output,
        args.force,
        &scene_text,
        &resolved,
        std::env::args().collect::<Vec<_>>().join(" "),
        None,
    )?;
    merged.write_csv(&csv)?;
    let mut plots = Vec::new();
    if !args.no_plots {
        let dir = match written.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => Path::new(".").to_path_buf(),
        };
        let stem = written
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "sweep".into());
        plots = plot_sweep(&merged, &dir, &stem)?;
    }
    super::sweep::report(&merged, args.json, &written, &csv, &plots)
}
