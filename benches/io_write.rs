//! Cost of writing a result file: 200 frames of 101 nodes through `ResultWriter` (extendable
//! datasets, per-frame XDMF copies, flush at most once a second or after every frame), then
//! `finish` (close, rename, XDMF sidecar).
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use magsheet::io::hdf5::{Frame, ResultWriter, RunKind};

const FRAMES: usize = 200;
const NODES: usize = 101;

fn write_run(dir: &std::path::Path, flush_every_frame: bool) {
    let out = dir.join("bench.h5");
    let mut w = ResultWriter::create(&out, RunKind::Dynamics, true).unwrap();
    if flush_every_frame {
        w.set_flush_interval(Duration::ZERO);
    }
    let x: Vec<f64> = (0..NODES).map(|i| i as f64 * 1e-5).collect();
    let z: Vec<f64> = x.iter().map(|x| (x * 1e3).sin() * 1e-4).collect();
    let theta = vec![0.1; NODES];
    w.write_mesh(&x).unwrap();
    for k in 0..FRAMES {
        w.append_frame(&Frame {
            time: k as f64 * 1e-3,
            field_angle: 0.0,
            x: &x,
            z: &z,
            theta: &theta,
            velocity: None,
        })
        .unwrap();
    }
    w.finish().unwrap();
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let mut g = c.benchmark_group("result_file_200_frames_101_nodes");
    g.sample_size(10);
    g.bench_function("flush_each_second", |b| {
        b.iter(|| write_run(dir.path(), false))
    });
    g.bench_function("flush_every_frame", |b| {
        b.iter(|| write_run(dir.path(), true))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
