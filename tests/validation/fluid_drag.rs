//! Drag of rigid bodies from regularized-Stokeslet surface grids against exact Stokes-flow
//! results: sphere 6 pi mu a U (Stokes 1851), thin disk broadside 16 mu a U and edgewise
//! (32/3) mu a U (Oberbeck 1876; Happel & Brenner 1965, Sec. 4.30), prolate spheroid
//! (Chwang & Wu 1975, Eqs. 4.16a-b), and the free-surface image (a disk lying in a flat
//! free-slip surface, moving in it: half the unbounded edgewise drag, by mirror symmetry).
//!
//! Run the tables with `cargo test --release --test validation fluid_drag:: -- --nocapture`.
use std::f64::consts::PI;

use magsheet::physics::fluid::mobility::DenseMobility;
use magsheet::physics::fluid::stokeslet::{Domain, RegularizedStokeslet};
use magsheet::physics::fluid::surface_grid::{BlobRule, SurfaceGrid};

const MU: f64 = 1e-3;

/// Total force on the fluid of a rigid body translating with velocity `u` (the drag).
fn drag(grid: &SurfaceGrid, ratio: f64, u: [f64; 3], domain: Domain) -> [f64; 3] {
    let kernel = RegularizedStokeslet {
        viscosity: MU,
        blob: BlobRule { ratio }.blob(grid),
    };
    let m = DenseMobility::regularized_stokeslets(&grid.points, &kernel, &domain).unwrap();
    let f = m.factorize().unwrap();
    let mut rhs: Vec<f64> = (0..grid.len()).flat_map(|_| u).collect();
    f.solve_in_place(&mut rhs).unwrap();
    let mut tot = [0.0; 3];
    for k in 0..grid.len() {
        for d in 0..3 {
            tot[d] += rhs[3 * k + d];
        }
    }
    tot
}

/// Least-squares slope of log(err) against log(h): the observed order of convergence.
fn order(h: &[f64], err: &[f64]) -> f64 {
    let abs: Vec<f64> = err.iter().map(|e| e.abs()).collect();
    magsheet::study::convergence::log_slope(h, &abs)
}

/// Sphere: error against 6 pi mu a U falls with the grid, under 2 % on the finest grid
/// (the accuracy the fluid models are held to).
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn sphere_drag_converges_to_stokes() {
    let a = 1e-3;
    let exact = 6.0 * PI * MU * a * 1e-3;
    let mut hs = Vec::new();
    let mut errs = Vec::new();
    println!("sphere  rings  N     h/a     eps/a   F/(6 pi mu a U)-1");
    for rings in [8, 12, 16, 24, 32] {
        let g = SurfaceGrid::sphere(a, rings);
        let f = drag(
            &g,
            BlobRule::DEFAULT_RATIO,
            [1e-3, 0.0, 0.0],
            Domain::Unbounded,
        );
        let err = f[0] / exact - 1.0;
        println!(
            "sphere  {rings:5}  {:5} {:.4}  {:.4}  {err:+.4}",
            g.len(),
            g.spacing() / a,
            BlobRule::default().blob(&g) / a
        );
        hs.push(g.spacing());
        errs.push(err);
    }
    let p = order(&hs, &errs);
    println!("sphere: observed order {p:.2}");
    assert!(
        errs.last().unwrap().abs() < 0.02,
        "finest sphere error {errs:?}"
    );
    assert!(
        errs.last().unwrap().abs() < errs[0].abs(),
        "no convergence {errs:?}"
    );
}

/// Blob-size study at a fixed sphere grid: the error changes sign across the default ratio
/// (which is why that ratio is the default).
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn sphere_drag_blob_study() {
    let a = 1e-3;
    let exact = 6.0 * PI * MU * a * 1e-3;
    let g = SurfaceGrid::sphere(a, 16);
    println!("blob study (sphere, N = {}): c = eps/h, error", g.len());
    let mut errs = Vec::new();
    for c in [0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5] {
        let f = drag(&g, c, [1e-3, 0.0, 0.0], Domain::Unbounded);
        let e = f[0] / exact - 1.0;
        println!("  c = {c:.2}  {e:+.4}");
        errs.push(e);
    }
    // drag grows with the blob (the blob thickens the body): monotone in c
    assert!(errs.windows(2).all(|w| w[1] > w[0]), "{errs:?}");
}

/// Thin disk broadside (16 mu a U) and edgewise ((32/3) mu a U): errors fall with the grid
/// (observed order ~0.6-0.9, limited by the edge singularity of the traction) and are within
/// 3 % at the finest grid (measured: -1.6 % and +1.1 % with eps = 0.5 h).
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn disk_drag_broadside_and_edgewise() {
    let a = 1e-3;
    let u = 1e-3;
    let (exact_b, exact_e) = (16.0 * MU * a * u, 32.0 / 3.0 * MU * a * u);
    println!("disk  rings  N     eps/a   broadside-1  edgewise-1");
    let mut last = (0.0, 0.0);
    let mut first = (0.0, 0.0);
    let (mut hs, mut eb, mut ee) = (Vec::new(), Vec::new(), Vec::new());
    for rings in [6, 10, 14, 20, 26] {
        let g = SurfaceGrid::disk(a, rings);
        let fb = drag(
            &g,
            BlobRule::DEFAULT_RATIO,
            [0.0, 0.0, u],
            Domain::Unbounded,
        )[2];
        let fe = drag(
            &g,
            BlobRule::DEFAULT_RATIO,
            [u, 0.0, 0.0],
            Domain::Unbounded,
        )[0];
        let e = (fb / exact_b - 1.0, fe / exact_e - 1.0);
        println!(
            "disk  {rings:5}  {:5} {:.4}  {:+.4}      {:+.4}",
            g.len(),
            BlobRule::default().blob(&g) / a,
            e.0,
            e.1
        );
        if rings == 6 {
            first = e;
        }
        last = e;
        hs.push(g.spacing());
        eb.push(e.0);
        ee.push(e.1);
    }
    println!(
        "disk: observed order broadside {:.2}, edgewise {:.2}",
        order(&hs, &eb),
        order(&hs, &ee)
    );
    assert!(last.0.abs() < 0.03 && last.1.abs() < 0.03, "{last:?}");
    assert!(last.0.abs() < first.0.abs() && last.1.abs() < first.1.abs());
}

/// A disk lying in a flat free-slip surface and moving in it feels half the unbounded edgewise
/// drag (the unbounded flow is mirror symmetric about the disk's plane). The discrete disk sits
/// one blob below the plane (the sheet model's rule), so the ratio is 1/2 + O(eps/a): halving
/// eps must roughly halve the excess (first order: factor 0.4-0.7 between 8 and 16 rings;
/// measured +9.4 % -> +5.5 %), and it is within 6 % of 1/2 at 16 rings.
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn disk_in_free_surface_has_half_the_edgewise_drag() {
    let a = 1e-3;
    let mut devs = Vec::new();
    for rings in [8, 16] {
        let g = SurfaceGrid::disk(a, rings);
        let eps = BlobRule::default().blob(&g);
        let unbounded = drag(
            &g,
            BlobRule::DEFAULT_RATIO,
            [1e-3, 0.0, 0.0],
            Domain::Unbounded,
        )[0];
        let surface = drag(
            &g,
            BlobRule::DEFAULT_RATIO,
            [1e-3, 0.0, 0.0],
            Domain::BelowFreeSurface { level: eps },
        )[0];
        let ratio = surface / unbounded;
        println!(
            "free surface / unbounded edgewise drag, {rings} rings (eps/a = {:.4}): {ratio:.4}",
            eps / a
        );
        devs.push(ratio / 0.5 - 1.0);
    }
    let reduction = devs[1] / devs[0];
    assert!(reduction > 0.4 && reduction < 0.7, "{devs:?}");
    assert!(devs[1].abs() < 0.06, "{devs:?}");
}

/// Prolate spheroid (semi-axes c = 5 a, a) broadside and axial against Chwang & Wu (1975):
/// F_par = 16 pi mu U c e^3 / ((1 + e^2) L - 2 e), F_perp = 32 pi mu U c e^3 / (2 e + (3 e^2 - 1) L),
/// L = ln((1 + e)/(1 - e)).
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn prolate_spheroid_drag() {
    let (a, c): (f64, f64) = (0.2e-3, 1e-3);
    let e: f64 = (1.0 - a * a / (c * c)).sqrt();
    let l = ((1.0 + e) / (1.0 - e)).ln();
    let u = 1e-3;
    let par = 16.0 * PI * MU * u * c * e.powi(3) / ((1.0 + e * e) * l - 2.0 * e);
    let perp = 32.0 * PI * MU * u * c * e.powi(3) / (2.0 * e + (3.0 * e * e - 1.0) * l);
    let g = SurfaceGrid::spheroid(c, a, 48);
    let fp = drag(
        &g,
        BlobRule::DEFAULT_RATIO,
        [u, 0.0, 0.0],
        Domain::Unbounded,
    )[0];
    let fn_ = drag(
        &g,
        BlobRule::DEFAULT_RATIO,
        [0.0, 0.0, u],
        Domain::Unbounded,
    )[2];
    println!(
        "spheroid c/a = 5, N = {}: axial {:+.4}, transverse {:+.4}",
        g.len(),
        fp / par - 1.0,
        fn_ / perp - 1.0
    );
    assert!((fp / par - 1.0).abs() < 0.03 && (fn_ / perp - 1.0).abs() < 0.03);
}

/// Blob-size study for the disk broadside (the flat-sheet case): drag grows with the blob.
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn disk_drag_blob_study() {
    let a = 1e-3;
    let exact = 16.0 * MU * a * 1e-3;
    println!("blob study (disk broadside): rings, c = eps/h, error");
    for rings in [10, 20] {
        let g = SurfaceGrid::disk(a, rings);
        let mut errs = Vec::new();
        for c in [0.25, 0.35, 0.5, 0.7] {
            let f = drag(&g, c, [0.0, 0.0, 1e-3], Domain::Unbounded);
            let e = f[2] / exact - 1.0;
            println!("  {rings:3}  c = {c:.2}  {e:+.4}");
            errs.push(e);
        }
        assert!(errs.windows(2).all(|w| w[1] > w[0]), "{errs:?}");
    }
}
