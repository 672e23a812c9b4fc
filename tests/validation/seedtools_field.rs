//! Stray field of the programmed sheet (seed Fig. 3): library properties with exact answers,
//! and the `magsheet field` command.
use magsheet::physics::stray_field::{
    dipole_field, CellModel, Pattern, ProgrammedSheet, StrayField,
};

fn sheet(pattern: Pattern) -> ProgrammedSheet {
    ProgrammedSheet {
        length: 4.59e-3,
        width: 1.31e-3,
        thickness: 0.106e-3,
        magnetization: 45e3,
        pattern,
    }
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// A uniformly magnetized sheet cut into slabs is still one uniformly magnetized prism: the
/// charges of the internal faces cancel exactly, so 37 slabs give the 1-slab field to rounding
/// (1e-9 relative allows for summing 37 x 24 logarithms and arctangents of similar size).
#[test]
fn uniform_sheet_slabs_superpose_to_one_prism() {
    let s = sheet(Pattern::Uniform);
    let one = StrayField::new(s, 1, CellModel::Prism);
    let many = StrayField::new(s, 37, CellModel::Prism);
    for p in [
        [1.0e-3, 0.2e-3, 0.3e-3],
        [-0.5e-3, 0.0, 0.1e-3],
        [5.0e-3, 1.0e-3, -0.2e-3],
    ] {
        let (a, b) = (one.b(p), many.b(p));
        let err = norm([a[0] - b[0], a[1] - b[1], a[2] - b[2]]) / norm(a);
        assert!(err < 1e-9, "{p:?}: {err}");
    }
}

/// Far away, the uniformly magnetized sheet is the dipole M L W T at its centre; the error is
/// the octupole term O((L/r)^2) (the quadrupole vanishes about the centre): below (L/r)^2 and
/// falling by about 4 when r doubles.
#[test]
fn uniform_sheet_far_field_is_its_dipole() {
    let s = sheet(Pattern::Uniform);
    let f = StrayField::new(s, 1, CellModel::Prism);
    let m = f.net_moment();
    let c = [0.5 * s.length, 0.0, 0.0];
    let dir = [0.6, 0.0, 0.8];
    let err = |r: f64| {
        let p = [c[0] + r * dir[0], c[1] + r * dir[1], c[2] + r * dir[2]];
        let (a, b) = (f.b(p), dipole_field(m, c, p));
        norm([a[0] - b[0], a[1] - b[1], a[2] - b[2]]) / norm(b)
    };
    let (e1, e2) = (err(20.0 * s.length), err(40.0 * s.length));
    assert!(
        e1 < (1.0 / 20.0f64).powi(2) && e2 < (1.0 / 40.0f64).powi(2),
        "{e1} {e2}"
    );
    assert!((e1 / e2 - 4.0).abs() < 0.5, "{e1} / {e2}");
}

/// The seed's dipole model and the exact slab model agree at the seed's 0.15 mm once the
/// dipoles are fine enough (spacing << distance): 0.5 % at 400 x 40 dipoles.
#[test]
fn dipole_model_agrees_with_prisms_at_seed_height() {
    let s = sheet(Pattern::Sinusoidal {
        wavelength: 4.59e-3,
    });
    let exact = StrayField::new(s, 400, CellModel::Prism);
    let dip = StrayField::new(s, 400, CellModel::Dipoles { ny: 40, nz: 1 });
    let xs: Vec<f64> = (0..9).map(|i| (i as f64 + 0.5) / 9.0 * s.length).collect();
    let a = exact.bz_map(0.15e-3, &xs, &[0.0, 0.3e-3]);
    let b = dip.bz_map(0.15e-3, &xs, &[0.0, 0.3e-3]);
    let scale = a.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = a
        .iter()
        .flatten()
        .zip(b.iter().flatten())
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(worst < 5e-3 * scale, "{worst} vs {scale}");
}

/// `magsheet field --json` on the default sheet: the grid it reports, the sign pattern of
/// Mz (Bz > 0 above x = L/4, < 0 above 3L/4) and agreement with the library.
#[test]
fn field_command_json() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_magsheet"))
        .args([
            "field", "--height", "0.15 mm", "--nx", "5", "--ny", "3", "--margin", "0 mm",
            "--cells", "200", "--json",
        ])
        .output()
        .expect("run magsheet");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let xs: Vec<f64> = serde_json::from_value(v["x_m"].clone()).unwrap();
    let ys: Vec<f64> = serde_json::from_value(v["y_m"].clone()).unwrap();
    let bz: Vec<Vec<f64>> = serde_json::from_value(v["bz_t"].clone()).unwrap();
    assert_eq!((xs.len(), ys.len(), bz.len(), bz[0].len()), (5, 3, 3, 5));
    let l = xs[4];
    assert!((xs[1] - 0.25 * l).abs() < 1e-15 && (xs[3] - 0.75 * l).abs() < 1e-15);
    assert!(bz[1][1] > 0.0 && bz[1][3] < 0.0, "{bz:?}");
    // same numbers as the library on the default sheet (4.59 x 1.31 x 0.106 mm, 45 kA/m)
    let f = StrayField::new(
        sheet(Pattern::Sinusoidal { wavelength: l }),
        200,
        CellModel::Prism,
    );
    let lib = f.bz_map(0.15e-3, &xs, &ys);
    let scale = lib.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    for (r1, r2) in lib.iter().zip(&bz) {
        for (a, b) in r1.iter().zip(r2) {
            // JSON round trip of f64 is exact; summation order is the same: rounding only
            assert!((a - b).abs() <= 1e-12 * scale, "{a} vs {b}");
        }
    }
}
