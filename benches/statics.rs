//! Statics speed: one floating shape at 200 nodes (goal < 1 ms) and the whole
//! Table 1 sweep (the three scenes of `magsheet table1`, goal < 20 ms), release build.
use criterion::{criterion_group, criterion_main, Criterion};
use magsheet::scene::Scene;
use magsheet::statics::StaticsProblem;

fn scene(file: &str) -> Scene {
    let root = env!("CARGO_MANIFEST_DIR");
    Scene::from_file(&std::path::Path::new(root).join(format!("scenes/{file}.toml"))).unwrap()
}

fn bench(c: &mut Criterion) {
    let mut floating = scene("floating_table1");
    floating.solver.elements = 199; // 200 nodes
    let p = StaticsProblem::new(&floating).unwrap();
    c.bench_function("floating shape, 200 nodes (Newton)", |b| {
        b.iter(|| p.solve_direction(std::hint::black_box(0.7), None).unwrap())
    });
    let scenes: Vec<Scene> = ["floating_table1", "submerged_fig10", "underwater_fig11"]
        .iter()
        .map(|f| scene(f))
        .collect();
    c.bench_function("Table 1 sweep (3 scenes x 10 directions)", |b| {
        b.iter(|| {
            for s in &scenes {
                std::hint::black_box(StaticsProblem::new(s).unwrap().sweep().unwrap());
            }
        })
    });
    c.bench_function("floating Table-1 sweep only (10 directions)", |b| {
        b.iter(|| std::hint::black_box(StaticsProblem::new(&scenes[0]).unwrap().sweep().unwrap()))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
