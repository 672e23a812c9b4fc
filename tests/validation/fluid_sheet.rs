//! The Stokeslet sheet driven by its centreline: signs, symmetry, the Jacobian block, the mesh
//! files of meshes/, the free surface, and a narrow sheet against slender-body theory.
use std::path::Path;

use magsheet::mesh::{gmsh, SurfaceMesh};
use magsheet::physics::fluid::sbt::{SlenderBody, SlenderBodyRod};
use magsheet::physics::fluid::stokeslet::Domain;
use magsheet::physics::fluid::stokeslet_sheet::StokesletSheet;
use magsheet::physics::fluid::surface_grid::BlobRule;

const MU: f64 = 1e-3;

struct Straight {
    s: Vec<f64>,
    x: Vec<f64>,
    z: Vec<f64>,
    th: Vec<f64>,
}

fn straight(length: f64, n: usize) -> Straight {
    let s: Vec<f64> = (0..n).map(|i| length * i as f64 / (n - 1) as f64).collect();
    Straight {
        x: s.iter().map(|v| v - length / 2.0).collect(),
        z: vec![-1e-3; n],
        th: vec![0.0; n],
        s,
    }
}

/// Rigid rotation of a straight sheet about its midpoint: no net force (symmetry), a torque
/// opposing the rotation, and positive dissipation; the nodal resistance reproduces the loads.
#[test]
fn rotating_sheet_symmetry_sign_and_jacobian() {
    let (l, w) = (2.2e-3, 0.6e-3);
    let g = straight(l, 11);
    let om = 5.0;
    let vx = vec![0.0; 11];
    let vz: Vec<f64> = g.x.iter().map(|x| om * x).collect();
    let omv = vec![om; 11];
    let mut sheet =
        StokesletSheet::rectangle(l, w, 22, 6, MU, BlobRule::default(), Domain::Unbounded);
    let lf = sheet
        .line_force(&g.s, &g.x, &g.z, &g.th, &vx, &vz, &omv)
        .unwrap();
    let tot = lf.total();
    let torque: f64 = (0..lf.s.len())
        .map(|k| (lf.s[k] - l / 2.0) * lf.fz[k] * lf.ds[k])
        .sum();
    assert!(torque < 0.0, "torque {torque}");
    assert!(tot[1].abs() < 1e-9 * torque.abs() / l && tot[0].abs() < 1e-9 * torque.abs() / l);
    let res = sheet.nodal_resistance().unwrap();
    let loads = lf.nodal_loads(&g.s);
    let n = 11;
    let scale = loads.iter().map(|l| l[1].abs()).fold(0.0, f64::max);
    for i in 0..n {
        let fz: f64 = (0..n)
            .map(|j| {
                res[(n + i, j)] * vx[j]
                    + res[(n + i, n + j)] * vz[j]
                    + res[(n + i, 2 * n + j)] * omv[j]
            })
            .sum();
        assert!((fz - loads[i][1]).abs() < 1e-9 * scale);
    }
}

/// A narrow sheet (L/W = 20) against slender-body theory with a = W/4. Not an exact reference:
/// the SBT operator describes a *spheroid* of mid-radius W/4, thinner towards the ends than a
/// uniform ribbon, and slender theories for a uniform cylinder give 7-9 % more drag per length
/// than for the spheroid at L/a = 80 (Cox 1970: perpendicular ln(L/a) + 1/2 -> ln(L/a) + ln 2 - 1/2
/// in the denominator, parallel ln(L/a) - 1/2 -> ln(L/a) + ln 2 - 3/2); the blob (eps ~ W/11)
/// thickens the ribbon further. So the Stokeslet sheet must lie above SBT, and within 20 %
/// (measured: +10 % along, +16 % broadside at 160x4).
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn narrow_sheet_agrees_with_slender_body_theory() {
    let (l, w) = (2e-3, 1e-4);
    let n = 41;
    let g = straight(l, n);
    let zero = vec![0.0; n];
    let one = vec![1e-3; n];
    let mut sheet =
        StokesletSheet::rectangle(l, w, 160, 4, MU, BlobRule::default(), Domain::Unbounded);
    let mut sbt = SlenderBodyRod::new(SlenderBody::ribbon(MU, w));
    let mut compare = |vx: &[f64], vz: &[f64], name: &str, comp: usize| {
        let a = sheet
            .line_force(&g.s, &g.x, &g.z, &g.th, vx, vz, &zero)
            .unwrap()
            .total()[comp];
        let b = sbt
            .line_force(&g.s, &g.x, &g.z, &g.th, vx, vz, &zero)
            .unwrap()
            .total()[comp];
        println!("narrow sheet {name}: stokeslet/sbt = {:.4}", a / b);
        assert!(a / b > 1.0 && a / b < 1.2, "{name}: {a} vs {b}");
    };
    compare(&one, &zero, "along", 0);
    compare(&zero, &one, "broadside", 1);
}

/// Under a flat free surface a sheet lying in the surface feels half the horizontal drag it has
/// deep under water (exactly half for a zero-thickness plate in the plane, by mirror symmetry).
/// The model keeps the Stokeslets one blob below the plane, which adds O(eps/W): the ratio must
/// approach 1/2 under grid refinement and be within 8 % of it at 32x16.
#[test]
fn floating_sheet_has_half_the_horizontal_drag() {
    let (l, w) = (2.2e-3, 1.3e-3);
    let n = 9;
    let mut g = straight(l, n);
    g.z = vec![0.0; n];
    let zero = vec![0.0; n];
    let one = vec![1e-3; n];
    let mut devs = Vec::new();
    for (nl, nw) in [(16, 8), (32, 16)] {
        let mut deep =
            StokesletSheet::rectangle(l, w, nl, nw, MU, BlobRule::default(), Domain::Unbounded);
        let mut surf = StokesletSheet::rectangle(
            l,
            w,
            nl,
            nw,
            MU,
            BlobRule::default(),
            Domain::BelowFreeSurface { level: 0.0 },
        );
        let fd = deep
            .line_force(&g.s, &g.x, &g.z, &g.th, &one, &zero, &zero)
            .unwrap()
            .total()[0];
        let fs = surf
            .line_force(&g.s, &g.x, &g.z, &g.th, &one, &zero, &zero)
            .unwrap()
            .total()[0];
        assert_eq!(surf.clamped_points(), nl * nw);
        assert!(fd < 0.0 && fs < 0.0);
        println!(
            "floating/deep horizontal drag at {nl}x{nw} = {:.4}",
            fs / fd
        );
        devs.push(fs / fd / 0.5 - 1.0);
    }
    assert!(
        devs[1].abs() < devs[0].abs() && devs[1].abs() < 0.08,
        "{devs:?}"
    );
}

/// The committed mesh file meshes/underwater_48x12.msh reads back as the 48x12 grid of the
/// 2.2 x 2.1 mm under-water sheet (and equals the in-memory rectangle).
#[test]
fn committed_mesh_reads_back() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("meshes/underwater_48x12.msh");
    let m = gmsh::read_msh22(&path).unwrap();
    let r = SurfaceMesh::rectangle(2.2e-3, 2.1e-3, 48, 12);
    assert_eq!(m.cells, r.cells);
    assert_eq!(m.nodes.len(), r.nodes.len());
    for (a, b) in m.nodes.iter().zip(&r.nodes) {
        for d in 0..3 {
            assert!((a[d] - b[d]).abs() < 1e-15);
        }
    }
    let sheet = StokesletSheet::from_mesh(&m, MU, BlobRule::default(), Domain::Unbounded).unwrap();
    assert_eq!(sheet.points(), 576);
    assert!((sheet.length() - 2.2e-3).abs() < 1e-15);
}
