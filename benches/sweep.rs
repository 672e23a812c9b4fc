//! Sweep speed: a sweep of the floating (Table 1) swimmer, massless (its base scene
//! `run_floating_3cst.toml`; the grid sets the viscosity), over 3 viscosities (1, 2, 3 cSt) x
//! 30 frequencies (1 to 200 Hz, log-spaced), 20 field periods each, on 2 worker threads, through
//! the same code as `magsheet sweep` (`SweepSpec` -> `run_points`). Goal: under 10 s.
//!
//! Elements: `MAGSHEET_BENCH_ELEMENTS` (default 32; the swim speed at 32 elements is within
//! 0.2 % of 64, see the README's work-precision table). One iteration takes tens of seconds, so
//! the group uses criterion's minimum of 10 samples with a short warm-up.
use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use magsheet::scene::sweep_spec::SweepSpec;
use magsheet::study::sweep_run::run_points;

fn sweep_spec(elements: usize) -> SweepSpec {
    let freqs: Vec<String> = (0..30)
        .map(|k| {
            let f = 200f64.powf(k as f64 / 29.0);
            format!("\"{f:.4} Hz\"")
        })
        .collect();
    let text = format!(
        "scene = \"run_floating_3cst.toml\"\n[grid]\n\"field.frequency\" = [{}]\n\
         \"environment.viscosity\" = [\"1 cSt\", \"2 cSt\", \"3 cSt\"]\n\
         [solver]\nperiods = 20\nelements = {elements}\n",
        freqs.join(", ")
    );
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    SweepSpec::from_str_in(&text, "<bench sweep>", &dir).expect("bench sweep")
}

fn sweep(c: &mut Criterion) {
    let elements: usize = std::env::var("MAGSHEET_BENCH_ELEMENTS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(32);
    let spec = sweep_spec(elements);
    let runs: Vec<_> = spec
        .points(None)
        .into_iter()
        .map(|p| {
            let s = spec.scene(&p).expect("scene");
            (p, s)
        })
        .collect();
    assert_eq!(runs.len(), 90);
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(1));
    group.measurement_time(Duration::from_secs(10));
    group.bench_function(
        format!("floating_3x30_20_periods_{elements}_elements_2_threads"),
        |b| {
            b.iter(|| {
                let out = run_points(&runs, 2, false, &|| false, &mut |_| Ok(())).expect("sweep");
                assert!(out.iter().all(|p| p.error.is_none()));
                black_box(out.len())
            })
        },
    );
    group.finish();
}

criterion_group!(benches, sweep);
criterion_main!(benches);
