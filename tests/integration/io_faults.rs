//! Writer faults inside one process: a second writer on the same output is refused before it
//! touches the first one's `.partial` (with or without force), and the frame count a reader sees
//! never exceeds the frames whose data were flushed.
use std::path::Path;

use magsheet::io::hdf5::{partial_path, Frame, OutputError, ResultFile, ResultWriter, RunKind};

/// Frame k: time k ms, the given x, z = k um at every node.
fn frame(k: usize, x: &[f64]) -> (f64, Vec<f64>, Vec<f64>) {
    (k as f64 * 1e-3, x.to_vec(), vec![k as f64 * 1e-6; x.len()])
}

#[test]
fn second_writer_is_refused_and_the_first_finishes_intact() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.h5");
    let x: Vec<f64> = (0..11).map(|i| i as f64 * 1e-4).collect();
    let zeros = vec![0.0; 11];
    let mut a = ResultWriter::create(&out, RunKind::Dynamics, false).unwrap();
    for k in 0..5 {
        let (t, x, z) = frame(k, &x);
        a.append_frame(&Frame {
            time: t,
            field_angle: 0.0,
            x: &x,
            z: &z,
            theta: &zeros,
            velocity: None,
        })
        .unwrap();
    }
    let before = std::fs::metadata(partial_path(&out)).unwrap().len();
    // Without force the existing `.partial` already refuses it; with force the lock does.
    match ResultWriter::create(&out, RunKind::Dynamics, false) {
        Err(OutputError::Exists { path }) => assert_eq!(path, partial_path(&out)),
        Err(e) => panic!("expected Exists, got {e}"),
        Ok(_) => panic!("a second writer was allowed"),
    }
    match ResultWriter::create(&out, RunKind::Dynamics, true) {
        Err(OutputError::Busy { path, .. }) => assert_eq!(path, out),
        Err(e) => panic!("expected Busy, got {e}"),
        Ok(_) => panic!("a second writer was allowed with force"),
    }
    // Not truncated by the refused writers (HDF5's create would have truncated it to 0).
    assert!(std::fs::metadata(partial_path(&out)).unwrap().len() >= before);
    let final_path = a.finish().unwrap();
    let f = ResultFile::open(&final_path).unwrap();
    assert!(f.complete());
    assert_eq!(f.frame_count(), 5);
    assert_eq!(f.frame(4).unwrap().z[0], 4e-6);
    assert!(!Path::new(&format!("{}.lock", out.display())).exists());
    // The lock is gone with the writer: a new writer may now replace the result.
    let b = ResultWriter::create(&out, RunKind::Dynamics, true).unwrap();
    drop(b);
}

#[test]
fn frame_count_covers_only_flushed_frames() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.h5");
    let x: Vec<f64> = (0..6).map(|i| i as f64 * 1e-4).collect();
    let zeros = vec![0.0; 6];
    let mut w = ResultWriter::create(&out, RunKind::Dynamics, false).unwrap();
    // A long flush interval: after the first frame (always flushed) nothing more is flushed.
    w.set_flush_interval(std::time::Duration::from_secs(3600));
    for k in 0..4 {
        let (t, x, z) = frame(k, &x);
        w.append_frame(&Frame {
            time: t,
            field_angle: 0.0,
            x: &x,
            z: &z,
            theta: &zeros,
            velocity: None,
        })
        .unwrap();
    }
    // The attribute is written only by a flush, after the flushed frames' data: if the process
    // died now, a reader would count the one flushed frame, not the three still in HDF5's caches.
    let f = ResultFile::open(&partial_path(&out)).unwrap();
    let on_disk: u64 = f.hdf5().attr("frame_count").unwrap().read_scalar().unwrap();
    assert_eq!(on_disk, 1);
    assert_eq!(f.frame_count(), 1);
    drop(f);
    drop(w); // drop flushes: all four are whole now
    let f = ResultFile::open(&partial_path(&out)).unwrap();
    assert_eq!(f.frame_count(), 4);
    assert!(!f.complete());
}
