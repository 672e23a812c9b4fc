//! Result files: finish renames, an unfinished writer leaves a readable `.partial` marked
//! incomplete, existing outputs are not overwritten, frames read back with shapes and units.
//! The reference values are the ones written (a round trip through HDF5 is exact for f64).
use std::path::Path;

use magsheet::io::hdf5::{
    partial_path, read_last_frame, xdmf_path, Frame, OutputError, Provenance, ResultFile,
    ResultWriter, RunKind,
};

const NODES: usize = 7;
const LENGTH: f64 = 4.59e-3;

/// A travelling-wave centreline: frame k at time t_k = k * 0.01 s.
fn centreline(k: usize) -> (f64, Vec<f64>, Vec<f64>, Vec<f64>) {
    let t = 0.01 * k as f64;
    let s: Vec<f64> = (0..NODES)
        .map(|i| LENGTH * i as f64 / (NODES - 1) as f64)
        .collect();
    let z: Vec<f64> = s
        .iter()
        .map(|s| 1e-4 * (std::f64::consts::TAU * (s / LENGTH - 40.0 * t)).sin())
        .collect();
    let theta: Vec<f64> = z.iter().map(|z| z * 10.0).collect();
    (t, s, z, theta)
}

fn write_frames(w: &mut ResultWriter, count: usize) {
    for k in 0..count {
        let (t, x, z, theta) = centreline(k);
        w.append_frame(&Frame {
            time: t,
            field_angle: 0.5 * k as f64,
            x: &x,
            z: &z,
            theta: &theta,
            velocity: None,
        })
        .unwrap();
    }
}

fn provenance(w: &mut ResultWriter) {
    let resolved = serde_json::json!({"sheet": {"length": LENGTH}});
    w.write_provenance(&Provenance {
        scene_text: "[sheet]\nlength = \"4.59 mm\"\n",
        scene_origin: "scenes/test.toml",
        resolved: &resolved,
        command_line: "magsheet dynamics scenes/test.toml -o out.h5".into(),
    })
    .unwrap();
}

#[test]
fn finish_renames_and_frames_read_back() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.h5");
    let mut w = ResultWriter::create(&out, RunKind::Dynamics, false).unwrap();
    // Made under a scratch name: the `.partial` appears once its first frame is on disk.
    let scratch = partial_path(&partial_path(&out));
    assert!(scratch.exists() && !partial_path(&out).exists());
    assert!(!out.exists());
    provenance(&mut w);
    let (_, s, _, _) = centreline(0);
    w.write_mesh(&s).unwrap();
    assert!(!partial_path(&out).exists(), "no frame yet");
    write_frames(&mut w, 20);
    assert!(partial_path(&out).exists() && !scratch.exists());
    w.write_series("analysis", "twc_r", &[1.0e-4, 2.0e-4], "m")
        .unwrap();
    w.write_scalar("analysis", "swim_speed", -3.5e-3, "m/s")
        .unwrap();
    w.write_json("solver", "ida", &serde_json::json!({"steps": 123}))
        .unwrap();
    let done = w.finish().unwrap();
    assert_eq!(done, out);
    assert!(out.exists());
    assert!(!partial_path(&out).exists() && !scratch.exists());
    assert!(xdmf_path(&out).exists());

    let f = ResultFile::open(&out).unwrap();
    assert!(f.complete());
    assert_eq!(f.kind(), RunKind::Dynamics);
    assert_eq!(f.frame_count(), 20);
    assert_eq!(f.node_count(), NODES);
    assert_eq!(f.mesh_s().unwrap().unwrap(), s);
    assert_eq!(f.units("frames/x").unwrap().as_deref(), Some("m"));
    assert_eq!(f.units("frames/theta").unwrap().as_deref(), Some("rad"));
    assert_eq!(f.units("frames/time").unwrap().as_deref(), Some("s"));
    assert_eq!(
        f.units("analysis/swim_speed").unwrap().as_deref(),
        Some("m/s")
    );
    let x = f.hdf5().dataset("frames/x").unwrap();
    assert_eq!(x.shape(), vec![20, NODES]);
    let times = f.times().unwrap();
    assert_eq!(times.len(), 20);
    for k in [0, 7, 19] {
        let (t, xk, zk, thk) = centreline(k);
        let fr = f.frame(k).unwrap();
        assert_eq!(fr.time, t);
        assert_eq!(times[k], t);
        assert_eq!(fr.field_angle, 0.5 * k as f64);
        assert_eq!((fr.x, fr.z, fr.theta), (xk, zk, thk));
    }
    assert_eq!(f.read_vec("analysis/twc_r").unwrap(), vec![1.0e-4, 2.0e-4]);
    assert_eq!(f.read_json("solver/ida").unwrap()["steps"], 123);
    let prov = f.provenance().unwrap();
    assert_eq!(prov["scene_origin"], "scenes/test.toml");
    assert_eq!(prov["resolved_parameters"]["sheet"]["length"], LENGTH);
    assert!(prov["scene_text"].as_str().unwrap().contains("4.59 mm"));
    assert!(prov["wall_time"].as_f64().unwrap() >= 0.0);
    assert!(prov["start_time"].as_str().unwrap().ends_with('Z'));

    let (t, xl, zl, thl) = read_last_frame(&out).unwrap();
    let expected = centreline(19);
    assert_eq!((t, xl, zl, thl), expected);

    // For looking at the layout (h5dump -H) or reading the sidecar with meshio by hand.
    if let Some(keep) = std::env::var_os("MAGSHEET_KEEP_EXAMPLE_DIR") {
        let keep = Path::new(&keep);
        std::fs::copy(&out, keep.join("run.h5")).unwrap();
        std::fs::copy(xdmf_path(&out), keep.join("run.h5.xdmf")).unwrap();
    }
}

#[test]
fn dropped_writer_leaves_incomplete_partial_only() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.h5");
    {
        let mut w = ResultWriter::create(&out, RunKind::Dynamics, false).unwrap();
        provenance(&mut w);
        write_frames(&mut w, 5);
        // Dropped here without finish, as after an error or an interrupt.
    }
    assert!(!out.exists(), "the final name must never be touched");
    assert!(!xdmf_path(&out).exists());
    let partial = partial_path(&out);
    let f = ResultFile::open(&partial).unwrap();
    assert!(!f.complete());
    assert_eq!(f.frame_count(), 5);
    let (t, x, _, _) = read_last_frame(&partial).unwrap();
    assert_eq!(t, centreline(4).0);
    assert_eq!(x.len(), NODES);
}

/// A child process started while a result file is being written must not inherit HDF5's
/// descriptor: it would keep HDF5's lock on the file for its whole life, and reading the
/// file back in this process would fail with "unable to lock file" (errno 11). The child is
/// a `sleep` that outlives the writer; without close-on-exec the open below fails every time.
#[test]
fn a_child_process_does_not_keep_the_file_locked() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.h5");
    let mut child;
    {
        let mut w = ResultWriter::create(&out, RunKind::Dynamics, false).unwrap();
        provenance(&mut w);
        write_frames(&mut w, 2);
        child = std::process::Command::new("sleep")
            .arg("30")
            .spawn()
            .expect("sleep(1) runs");
        w.finish().unwrap();
    }
    let read = ResultFile::open(&out).map(|f| f.frame_count());
    let _ = child.kill();
    let _ = child.wait();
    assert_eq!(read.unwrap(), 2);
}

#[test]
fn abandoned_run_records_why() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.h5");
    let mut w = ResultWriter::create(&out, RunKind::Dynamics, false).unwrap();
    write_frames(&mut w, 3);
    let partial = w.abandon("interrupted at t = 0.02 s").unwrap();
    assert_eq!(partial, partial_path(&out));
    assert!(!out.exists());
    let f = ResultFile::open(&partial).unwrap();
    assert!(!f.complete());
    assert_eq!(
        f.incomplete_reason().as_deref(),
        Some("interrupted at t = 0.02 s")
    );
    assert_eq!(f.frame_count(), 3);
    let summary = magsheet::io::inspect::inspect(&partial).unwrap();
    assert!(summary.to_text().contains("INCOMPLETE"));
    assert_eq!(
        summary.to_json()["incomplete_reason"],
        "interrupted at t = 0.02 s"
    );
}

#[test]
fn existing_outputs_are_not_overwritten_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.h5");
    std::fs::write(&out, b"precious").unwrap();
    match ResultWriter::create(&out, RunKind::Statics, false) {
        Err(e @ OutputError::Exists { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("run.h5") && msg.contains("--force"), "{msg}");
        }
        Err(e) => panic!("wrong error: {e}"),
        Ok(_) => panic!("an existing output was accepted without force"),
    }
    assert_eq!(std::fs::read(&out).unwrap(), b"precious");
    assert!(!partial_path(&out).exists());

    // With force the old file survives until finish replaces it.
    let mut w = ResultWriter::create(&out, RunKind::Statics, true).unwrap();
    write_frames(&mut w, 2);
    assert_eq!(std::fs::read(&out).unwrap(), b"precious");
    w.finish().unwrap();
    assert!(ResultFile::open(&out).unwrap().complete());

    // A stale partial of an interrupted run is an output too.
    let other = dir.path().join("other.h5");
    std::fs::write(partial_path(&other), b"stale").unwrap();
    assert!(matches!(
        ResultWriter::create(&other, RunKind::Statics, false),
        Err(OutputError::Exists { path }) if path == partial_path(&other)
    ));
}

#[test]
fn mismatched_frames_and_duplicate_entries_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.h5");
    let mut w = ResultWriter::create(&out, RunKind::Statics, false).unwrap();
    write_frames(&mut w, 1);
    let short = vec![0.0; NODES - 1];
    let full = vec![0.0; NODES];
    let err = w
        .append_frame(&Frame {
            time: 0.0,
            field_angle: 0.0,
            x: &full,
            z: &short,
            theta: &full,
            velocity: None,
        })
        .unwrap_err();
    assert!(
        matches!(err, OutputError::Shape { got, expected, .. } if got == NODES - 1 && expected == NODES)
    );
    w.write_scalar("analysis", "r_nor", 0.1, "1").unwrap();
    assert!(matches!(
        w.write_scalar("analysis", "r_nor", 0.2, "1"),
        Err(OutputError::AlreadyWritten { .. })
    ));
    assert!(matches!(
        w.write_series("frames", "x", &[1.0], "m"),
        Err(OutputError::BadName { .. })
    ));
    assert!(matches!(
        w.write_series("analysis", "a/b", &[1.0], "m"),
        Err(OutputError::BadName { .. })
    ));
    // The failed calls left the file consistent: one frame.
    let path = w.finish().unwrap();
    assert_eq!(ResultFile::open(&path).unwrap().frame_count(), 1);
}

#[test]
fn a_foreign_file_is_not_a_result() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("foreign.h5");
    hdf5::File::create(&p).unwrap();
    assert!(matches!(
        ResultFile::open(&p),
        Err(OutputError::NotAResult { .. })
    ));
    let missing = Path::new("/nonexistent/dir/x.h5");
    assert!(matches!(
        ResultFile::open(missing),
        Err(OutputError::Fs { .. })
    ));
}
