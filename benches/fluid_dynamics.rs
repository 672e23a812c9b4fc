//! Cost of one field period of the dynamics with a nonlocal fluid: the under-water clamped
//! swimmer (scenes/run_underwater_clamped.toml, fixed frame, 64 elements) with regularized
//! Stokeslets at grids 32x8 and 48x12, and the floating Table 1 sheet
//! (scenes/run_floating_table1.toml) with slender-body theory (SBT is not available for the
//! stubby under-water sheet, L/a = 4.2). The 96x24 grid takes minutes per period and is timed
//! by `magsheet run` instead (README). `cargo bench --bench fluid_dynamics`.
//!
//! The first period from rest is measured (the run the user waits for); default geometry
//! tolerance 0.01.
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use magsheet::dynamics::scene_setup::setup_from_scene;
use magsheet::scene::{FluidModel, Scene};

fn one_period(path: &str, model: FluidModel, grid: Option<(usize, usize)>) -> f64 {
    let mut sc = Scene::from_file(Path::new(path)).unwrap();
    sc.fluid.model = model;
    sc.fluid.grid = grid;
    sc.solver.periods = 1.0;
    let (mut setup, _) = setup_from_scene(&sc).unwrap();
    setup.progress = false;
    let run = setup.run(&|| false, &mut |_| Ok(())).unwrap();
    run.frames.last().unwrap().x[0]
}

fn period_cost(c: &mut Criterion) {
    let mut group = c.benchmark_group("fluid_dynamics_period");
    group.sample_size(10);
    for grid in [(32, 8), (48, 12)] {
        group.bench_function(format!("underwater_stokeslet_{}x{}", grid.0, grid.1), |b| {
            b.iter(|| {
                one_period(
                    "scenes/run_underwater_clamped.toml",
                    FluidModel::Stokeslet,
                    Some(grid),
                )
            })
        });
    }
    group.bench_function("floating_sbt", |b| {
        b.iter(|| one_period("scenes/run_floating_table1.toml", FluidModel::Sbt, None))
    });
    group.bench_function("underwater_rft", |b| {
        b.iter(|| one_period("scenes/run_underwater_clamped.toml", FluidModel::Rft, None))
    });
    group.finish();
}

criterion_group!(benches, period_cost);
criterion_main!(benches);
