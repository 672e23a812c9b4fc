//! PNG plots: each function writes a PNG of the documented size, and refuses data with no finite
//! point. (Whether a plot is readable was checked by eye; set MAGSHEET_KEEP_PLOTS_DIR to keep them.)
use std::f64::consts::{PI, TAU};
use std::path::{Path, PathBuf};

use magsheet::io::figures::plot_result;
use magsheet::io::hdf5::{Frame, Provenance, ResultWriter, RunKind};
use magsheet::io::plot::{plot_lines, plot_map, plot_polar, plot_shapes, Curve, PlotError};

/// Width and height from a PNG's IHDR chunk (bytes 16..24), after checking the signature.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is not a PNG",
        path.display()
    );
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&bytes[16..20]), be(&bytes[20..24]))
}

fn keep(path: &Path) {
    if let Some(dir) = std::env::var_os("MAGSHEET_KEEP_PLOTS_DIR") {
        std::fs::copy(path, Path::new(&dir).join(path.file_name().unwrap())).unwrap();
    }
}

/// Seed-Fig.-7-like shapes: a sinusoid whose phase follows the field angle.
fn shape(angle: f64) -> (Vec<f64>, Vec<f64>) {
    let l = 4.59e-3;
    let x: Vec<f64> = (0..=40).map(|i| l * i as f64 / 40.0).collect();
    let z = x
        .iter()
        .map(|x| 2.5e-4 * (TAU * x / l - angle).sin())
        .collect();
    (x, z)
}

#[test]
fn each_plot_writes_a_png() {
    let dir = tempfile::tempdir().unwrap();
    let curves: Vec<Curve> = (0..8)
        .map(|k| {
            let a = TAU * k as f64 / 8.0;
            let (x, y) = shape(a);
            Curve {
                label: format!("field at {:.0}°", a.to_degrees()),
                x,
                y,
            }
        })
        .collect();
    let shapes = dir.path().join("shapes.png");
    plot_shapes(&shapes, "shapes per field direction", &curves).unwrap();
    assert_eq!(png_size(&shapes), (1000, 700));
    keep(&shapes);

    let f: Vec<f64> = (0..20).map(|i| 10f64.powf(i as f64 / 5.0)).collect();
    let lines = dir.path().join("lines.png");
    let speed = |nu: f64| Curve {
        label: format!("ν = {nu} cSt"),
        x: f.clone(),
        y: f.iter()
            .map(|f| 1e-4 * f / (1.0 + (f / 50.0).powi(2)) / nu)
            .collect(),
    };
    plot_lines(
        &lines,
        "speed against frequency",
        "frequency (Hz)",
        "speed (m/s)",
        &[speed(1.0), speed(10.0)],
        true,
        true,
    )
    .unwrap();
    assert_eq!(png_size(&lines), (1000, 700));
    keep(&lines);

    let pts: Vec<(f64, f64)> = (0..12)
        .map(|k| {
            (
                1.5e-4 + 2e-5 * (k as f64).cos(),
                PI / 2.0 + TAU * k as f64 / 12.0,
            )
        })
        .collect();
    let polar = dir.path().join("polar.png");
    plot_polar(&polar, "TWC vectors", &pts, Some(1.5e-4)).unwrap();
    assert_eq!(png_size(&polar), (800, 800));
    keep(&polar);

    let x: Vec<f64> = (0..30).map(|i| i as f64).collect();
    let y: Vec<f64> = (0..20).map(|i| i as f64 * 0.5).collect();
    let values: Vec<Vec<f64>> = y
        .iter()
        .map(|y| {
            x.iter()
                .map(|x| (x / 5.0).sin() * (y / 2.0).cos())
                .collect()
        })
        .collect();
    let map = dir.path().join("map.png");
    plot_map(&map, "a map", &x, &y, &values, "mm/s").unwrap();
    assert_eq!(png_size(&map), (1000, 700));
    keep(&map);
}

#[test]
fn no_finite_data_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("empty.png");
    let nan = Curve {
        label: "nan".into(),
        x: vec![f64::NAN],
        y: vec![1.0],
    };
    assert!(matches!(
        plot_shapes(&p, "t", &[nan]),
        Err(PlotError::Empty { .. })
    ));
    assert!(matches!(
        plot_polar(&p, "t", &[], None),
        Err(PlotError::Empty { .. })
    ));
    let negative = Curve {
        label: "neg".into(),
        x: vec![1.0, 2.0],
        y: vec![-1.0, -2.0],
    };
    assert!(matches!(
        plot_lines(&p, "t", "x", "y", &[negative], false, true),
        Err(PlotError::Empty { .. })
    ));
    let ragged = vec![vec![1.0, 2.0], vec![3.0]];
    assert!(matches!(
        plot_map(&p, "t", &[0.0, 1.0], &[0.0, 1.0], &ragged, "1"),
        Err(PlotError::Shape { .. })
    ));
    assert!(!p.exists());
}

fn statics_file(dir: &Path) -> PathBuf {
    let out = dir.join("fig7.h5");
    let mut w = ResultWriter::create(&out, RunKind::Statics, false).unwrap();
    let resolved = serde_json::json!({});
    w.write_provenance(&Provenance {
        scene_text: "",
        scene_origin: "<builtin default>",
        resolved: &resolved,
        command_line: "test".into(),
    })
    .unwrap();
    let (mut r, mut ph) = (Vec::new(), Vec::new());
    for k in 0..12 {
        let a = TAU * k as f64 / 12.0;
        let (x, z) = shape(a);
        let theta = vec![0.0; x.len()];
        w.append_frame(&Frame {
            time: 0.0,
            field_angle: a,
            x: &x,
            z: &z,
            theta: &theta,
            velocity: None,
        })
        .unwrap();
        r.push(2.5e-4);
        ph.push(a + PI / 2.0);
    }
    w.write_series("analysis", "twc_r", &r, "m").unwrap();
    w.write_series("analysis", "twc_phase", &ph, "rad").unwrap();
    w.write_json(
        "analysis",
        "twc_summary",
        &serde_json::json!({"R_e_m": 2.5e-4}),
    )
    .unwrap();
    w.finish().unwrap()
}

#[test]
fn result_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = statics_file(dir.path());
    let pngs = dir.path().join("png");
    let written = plot_result(&out, &pngs).unwrap();
    let names: Vec<String> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["fig7_shapes.png", "fig7_twc_polar.png"]);
    for p in &written {
        assert!(png_size(p).0 >= 800);
        keep(p);
    }
}
