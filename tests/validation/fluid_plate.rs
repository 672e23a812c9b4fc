//! Convergence of the regularized-Stokeslet resistances of flat plates (the sheet's geometry)
//! with the grid: fitted orders against the exact thin-disk resistances, Richardson
//! extrapolation with the fitted order, and uniform against edge-clustered (cosine) grids.
//!
//! Exact references (Happel & Brenner 1965, Sec. 4.30 and 5.11; zero-thickness disk of radius
//! a): broadside force 16 mu a U, edgewise (32/3) mu a U, torque for a rotation about a diameter
//! and about the axis, both (32/3) mu a^3 Omega.
//!
//! **Hypothesis tested.** A flat plate's traction is singular like d^(-1/2) at distance d from
//! its edge, so the force a uniform grid misses in the strip next to the edge is O(h^(1/2)); the
//! regularization (blob eps = 0.5 h) adds an O(eps) = O(h) error. So the observed order should lie
//! between 1/2 and 1, and an edge-clustered grid (cosine spacing, which makes the singular
//! traction smooth in the angle variable) should raise it.
//!
//! Run the tables with `cargo test --release --test validation fluid_plate:: -- --nocapture`.
use std::f64::consts::PI;

use faer::Mat;
use magsheet::mesh::GridSpacing;
use magsheet::physics::fluid::mobility::DenseMobility;
use magsheet::physics::fluid::stokeslet::{Domain, RegularizedStokeslet};
use magsheet::physics::fluid::surface_grid::{BlobRule, SurfaceGrid};

const MU: f64 = 1e-3;

/// The rigid-body resistances of a flat grid in z = 0 about the origin, per unit speed or rate:
/// broadside F_z (U along z), edgewise F_x (U along x), torque about the y axis (a rotation
/// about that diameter, u_z = -Omega x) and about the z axis (in-plane, u = Omega (-y, x)).
/// Also whether the mobility was Cholesky-factorized (symmetric positive definite).
struct Resistances {
    broadside: f64,
    edgewise: f64,
    pitch: f64,
    yaw: f64,
    cholesky: bool,
}

/// The mobility as the Stokeslet sheet builds it: one blob (`BlobRule::blob`) on equal cells,
/// per-point blobs (`BlobRule::local_blobs`, geometric-mean pairing) otherwise.
fn mobility(grid: &SurfaceGrid, rule: BlobRule) -> DenseMobility {
    if grid.has_equal_weights(1e-9) {
        let kernel = RegularizedStokeslet {
            viscosity: MU,
            blob: rule.blob(grid),
        };
        DenseMobility::regularized_stokeslets(&grid.points, &kernel, &Domain::Unbounded).unwrap()
    } else {
        DenseMobility::regularized_stokeslets_local(
            &grid.points,
            &rule.local_blobs(grid),
            MU,
            &Domain::Unbounded,
        )
        .unwrap()
    }
}

fn resistances(grid: &SurfaceGrid) -> Resistances {
    let m = mobility(grid, BlobRule::default());
    let f = m.factorize().unwrap();
    let n = grid.len();
    let mut rhs = Mat::<f64>::zeros(3 * n, 4);
    for (k, &[x, y, _]) in grid.points.iter().enumerate() {
        rhs[(3 * k + 2, 0)] = 1.0;
        rhs[(3 * k, 1)] = 1.0;
        rhs[(3 * k + 2, 2)] = -x;
        rhs[(3 * k, 3)] = -y;
        rhs[(3 * k + 1, 3)] = x;
    }
    f.solve_columns_in_place(&mut rhs).unwrap();
    let mut r = Resistances {
        broadside: 0.0,
        edgewise: 0.0,
        pitch: 0.0,
        yaw: 0.0,
        cholesky: f.is_cholesky(),
    };
    for (k, &[x, y, _]) in grid.points.iter().enumerate() {
        r.broadside += rhs[(3 * k + 2, 0)];
        r.edgewise += rhs[(3 * k, 1)];
        r.pitch += -x * rhs[(3 * k + 2, 2)];
        r.yaw += -y * rhs[(3 * k, 3)] + x * rhs[(3 * k + 1, 3)];
    }
    r
}

/// Least-squares slope of log|err| against log h: the observed order against an exact value.
fn order_against_exact(h: &[f64], err: &[f64]) -> f64 {
    let abs: Vec<f64> = err.iter().map(|e| e.abs()).collect();
    magsheet::study::convergence::log_slope(h, &abs)
}

/// Fit `F(h) = F_inf + C h^p` to a ladder WITHOUT knowing the answer: for each p on a fine scan
/// of [0.2, 2] the best (F_inf, C) by linear least squares; the p of least residual wins.
/// Returns (F_inf, p). This is the Richardson extrapolation with the measured order.
fn richardson(h: &[f64], f: &[f64]) -> (f64, f64) {
    let mut best = (f64::INFINITY, 0.0, 0.0);
    for i in 0..=1800 {
        let p = 0.2 + 0.001 * i as f64;
        let x: Vec<f64> = h.iter().map(|v| v.powf(p)).collect();
        let n = x.len() as f64;
        let (mx, mf) = (x.iter().sum::<f64>() / n, f.iter().sum::<f64>() / n);
        let sxf: f64 = x.iter().zip(f).map(|(a, b)| (a - mx) * (b - mf)).sum();
        let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
        let c = sxf / sxx;
        let f_inf = mf - c * mx;
        let res: f64 = x
            .iter()
            .zip(f)
            .map(|(a, b)| (f_inf + c * a - b).powi(2))
            .sum();
        if res < best.0 {
            best = (res, f_inf, p);
        }
    }
    (best.1, best.2)
}

/// The disk on uniform rings against the exact resistances: each error falls with an order
/// between 1/2 (the edge-strip bound of the hypothesis) and 1 (the O(eps) regularization error).
/// For the broadside force and the rotation about a diameter, Richardson extrapolation with the
/// order fitted from the ladder alone (no exact value used) lands within 0.5 % of the exact value
/// and at least 4 times closer than the finest grid. Measured: orders 0.87 and 0.84, finest
/// (20 rings) errors -2.0 % and -5.2 %, extrapolated +0.07 % and +0.21 %. The edgewise force
/// (order 0.59 against the exact value, +1.3 % at 20 rings) is NOT extrapolated: its ladder is
/// not asymptotic (the fit without the exact value finds order 0.21 and lands at -3.2 %), so it
/// is only required to converge with an order in (1/2, 1).
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn disk_resistance_orders_and_richardson() {
    let a = 1e-3;
    let exact = [
        16.0 * MU * a,
        32.0 / 3.0 * MU * a,
        32.0 / 3.0 * MU * a.powi(3),
    ];
    let names = ["broadside", "edgewise", "rotation about a diameter"];
    let mut hs = Vec::new();
    let mut vals: [Vec<f64>; 3] = Default::default();
    println!("uniform disk: rings, N, errors broadside / edgewise / diameter rotation / in-plane rotation");
    for rings in [6, 8, 10, 14, 20] {
        let g = SurfaceGrid::disk(a, rings);
        let r = resistances(&g);
        let v = [r.broadside, r.edgewise, r.pitch];
        println!(
            "  {rings:3} {:5}  {:+.4} {:+.4} {:+.4} {:+.4}",
            g.len(),
            v[0] / exact[0] - 1.0,
            v[1] / exact[1] - 1.0,
            v[2] / exact[2] - 1.0,
            r.yaw / exact[2] - 1.0
        );
        assert!(r.cholesky);
        // in-plane rotation: small error at every grid (measured +0.8 .. +1.6 %)
        assert!((r.yaw / exact[2] - 1.0).abs() < 0.02);
        hs.push(a / rings as f64);
        for q in 0..3 {
            vals[q].push(v[q]);
        }
    }
    for q in 0..3 {
        let errs: Vec<f64> = vals[q].iter().map(|v| v / exact[q] - 1.0).collect();
        let p = order_against_exact(&hs, &errs);
        let (f_inf, p_fit) = richardson(&hs, &vals[q]);
        let e_inf = f_inf / exact[q] - 1.0;
        let e_fine = *errs.last().unwrap();
        println!(
            "  {}: order against exact {p:.2}; Richardson order {p_fit:.2}, extrapolated error {e_inf:+.5} (finest {e_fine:+.4})",
            names[q]
        );
        assert!(p > 0.5 && p < 1.0, "{}: order {p}", names[q]);
        if q != 1 {
            assert!(e_inf.abs() < 0.005, "{}: extrapolated {e_inf}", names[q]);
            assert!(e_inf.abs() < e_fine.abs() / 4.0, "{}", names[q]);
        }
    }
}

/// The disk with rim-clustered (cosine) rings and per-point blobs: the mobility stays
/// symmetric positive definite (Cholesky succeeds), and at 20 rings the broadside and
/// diameter-rotation errors are smaller than on uniform rings (measured -1.1 % vs -2.0 %,
/// -2.4 % vs -5.2 %) while the edgewise one is not (+1.5 % vs +1.3 %): clustering at the edge
/// helps the normal traction, not the tangential one. Bound: every error under 3 %.
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn disk_on_cosine_rings() {
    let a = 1e-3;
    let exact = [
        16.0 * MU * a,
        32.0 / 3.0 * MU * a,
        32.0 / 3.0 * MU * a.powi(3),
    ];
    let err = |r: &Resistances| {
        [
            r.broadside / exact[0] - 1.0,
            r.edgewise / exact[1] - 1.0,
            r.pitch / exact[2] - 1.0,
        ]
    };
    let cos = resistances(&SurfaceGrid::disk_spaced(a, 20, GridSpacing::Cosine));
    let uni = resistances(&SurfaceGrid::disk(a, 20));
    let (ec, eu) = (err(&cos), err(&uni));
    println!("disk, 20 rings: cosine {ec:+.4?}, uniform {eu:+.4?}");
    assert!(cos.cholesky, "local blobs broke positive definiteness");
    assert!(ec.iter().all(|e| e.abs() < 0.03), "{ec:?}");
    assert!(ec[0].abs() < eu[0].abs() && ec[2].abs() < eu[2].abs());
}

/// The 2.2 x 2.1 mm under-water sheet as a rigid plate: no exact value, so two discretizations
/// (uniform and cosine grids, 8..24 cells a side, each Richardson-extrapolated with its own
/// fitted order) are compared. Measured limits: broadside 1.987e-5 / 1.975e-5 N s/m (gap -0.6 %,
/// orders 0.78 / 0.74); edgewise 1.280e-5 / 1.306e-5 (+2.0 %, orders 0.24 / 0.66); pitch
/// 2.153e-11 / 2.097e-11 (-2.6 %); in-plane rotation 2.233e-11 / 1.886e-11 (-16 %, the cosine
/// fit has order 0.20: no asymptotic range). Only the broadside limits agree (asserted within
/// 1.5 %): with the blob tied to the spacing (eps = 0.5 h) the tangential resistances of a plate
/// are not in an asymptotic range at these grids, and extrapolating them is not reliable
/// (README, "Stokeslet convergence").
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn square_plate_uniform_and_cosine_grids() {
    let (l, w) = (2.2e-3, 2.1e-3);
    let ns = [8, 12, 16, 24];
    let mut table: Vec<[Vec<f64>; 4]> = Vec::new();
    for spacing in [GridSpacing::Uniform, GridSpacing::Cosine] {
        let mut v: [Vec<f64>; 4] = Default::default();
        for &n in &ns {
            let mut g = SurfaceGrid::rectangle_spaced(l, w, n, n, spacing);
            for p in &mut g.points {
                p[0] -= 0.5 * l; // about the centre
            }
            let r = resistances(&g);
            assert!(r.cholesky, "{spacing:?} {n}: not positive definite");
            for (q, x) in [r.broadside, r.edgewise, r.pitch, r.yaw].iter().enumerate() {
                v[q].push(*x);
            }
        }
        table.push(v);
    }
    let h: Vec<f64> = ns.iter().map(|&n| 1.0 / n as f64).collect();
    let names = ["broadside", "edgewise", "pitch", "yaw"];
    let mut gaps = Vec::new();
    for q in 0..4 {
        let (u_inf, u_p) = richardson(&h, &table[0][q]);
        let (c_inf, c_p) = richardson(&h, &table[1][q]);
        println!(
            "  {:9}: uniform {:.5e} .. {:.5e} -> {u_inf:.5e} (order {u_p:.2}); cosine {:.5e} .. {:.5e} -> {c_inf:.5e} (order {c_p:.2}); gap {:+.4}",
            names[q], table[0][q][0], table[0][q][3], table[1][q][0], table[1][q][3],
            c_inf / u_inf - 1.0
        );
        gaps.push(c_inf / u_inf - 1.0);
    }
    assert!(gaps[0].abs() < 0.015, "broadside limits differ: {gaps:?}");
}

/// The cosine lines end exactly at 0 and a, are mirror symmetric about a/2, and the first
/// cell is a (1 - cos(pi/n))/2 wide.
#[test]
fn cosine_lines_are_symmetric_and_clustered() {
    let x = GridSpacing::Cosine.lines(2.0, 7);
    assert_eq!((x[0], x[7]), (0.0, 2.0));
    for i in 0..=7 {
        assert!((x[i] + x[7 - i] - 2.0).abs() < 1e-15);
    }
    assert!((x[1] - (1.0 - (PI / 7.0).cos())).abs() < 1e-15);
    let g = SurfaceGrid::rectangle_spaced(2.0, 1.0, 7, 5, GridSpacing::Cosine);
    assert!((g.area() - 2.0).abs() < 1e-14);
    assert!(!g.has_equal_weights(1e-9));
    assert!(SurfaceGrid::rectangle(2.0, 1.0, 7, 5).has_equal_weights(1e-9));
    let d = SurfaceGrid::disk_spaced(1.0, 6, GridSpacing::Cosine);
    assert!((d.area() - PI).abs() < 1e-13);
}

/// The mirror-folded mobility with per-point blobs solves the same problem as the full one: on
/// a cosine grid (mirror symmetric in y, unequal cells) the forces for a y-independent
/// velocity (vx, 0, vz) agree to round-off (1e-9 relative) with the partner's forces P f_k.
#[test]
fn mirrored_local_blobs_equal_full_problem() {
    use magsheet::physics::fluid::mobility::DenseMobility;
    let g = SurfaceGrid::rectangle_spaced(2.0e-3, 1.0e-3, 6, 4, GridSpacing::Cosine);
    let blobs = BlobRule::default().local_blobs(&g);
    // a gently bent sheet: z depends on x only
    let pts: Vec<[f64; 3]> = g
        .points
        .iter()
        .map(|p| [p[0], p[1], 1e-4 * (3000.0 * p[0]).sin()])
        .collect();
    let vel = |p: &[f64; 3]| [(2000.0 * p[0]).cos(), 0.0, 0.3 + 500.0 * p[0]];
    let full = DenseMobility::regularized_stokeslets_local(&pts, &blobs, MU, &Domain::Unbounded)
        .unwrap()
        .factorize()
        .unwrap();
    let mut u: Vec<f64> = pts.iter().flat_map(vel).collect();
    full.solve_in_place(&mut u).unwrap();
    let upper: Vec<usize> = (0..pts.len()).filter(|&k| pts[k][1] > 0.0).collect();
    let (up, ub): (Vec<[f64; 3]>, Vec<f64>) = upper.iter().map(|&k| (pts[k], blobs[k])).unzip();
    let half =
        DenseMobility::regularized_stokeslets_mirrored_local(&up, &ub, MU, &Domain::Unbounded, 0.0)
            .unwrap()
            .factorize()
            .unwrap();
    assert!(half.is_cholesky());
    let mut uh: Vec<f64> = up.iter().flat_map(vel).collect();
    half.solve_in_place(&mut uh).unwrap();
    let scale = u.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (i, &k) in upper.iter().enumerate() {
        for d in 0..3 {
            assert!((uh[3 * i + d] - u[3 * k + d]).abs() < 1e-9 * scale);
        }
    }
}

/// meshes/floating_48x12_cosine.msh (written by `magsheet mesh --spacing cosine`) is the cosine
/// grid of the scenes' `grid_spacing = "cosine"`: same nodes to the 17 digits of the file.
#[test]
fn cosine_mesh_file_is_the_scene_grid() {
    use magsheet::mesh::{gmsh, SurfaceMesh};
    let file = gmsh::read_msh22(std::path::Path::new("meshes/floating_48x12_cosine.msh")).unwrap();
    let grid = SurfaceMesh::rectangle_spaced(4.59e-3, 1.31e-3, 48, 12, GridSpacing::Cosine);
    assert_eq!(file.nodes.len(), grid.nodes.len());
    assert_eq!(file.cells, grid.cells);
    for (a, b) in file.nodes.iter().zip(&grid.nodes) {
        for d in 0..3 {
            assert!((a[d] - b[d]).abs() < 1e-18, "{a:?} {b:?}");
        }
    }
}
