//! The nonlocal fluid models (slender-body theory, regularized Stokeslets) coupled into the rod
//! DAE through `dynamics::nonlocal_drag::NonlocalDrag`.
mod dynamics_support;

use std::f64::consts::PI;

use magsheet::dynamics::nonlocal_drag::NonlocalFluid;
use magsheet::dynamics::rod::RodModel;
use magsheet::dynamics::terms::MagneticTorque;
use magsheet::dynamics::Boundary;
use magsheet::mesh::SurfaceMesh;
use magsheet::physics::fluid::sbt::SlenderBody;
use magsheet::physics::fluid::surface_grid::BlobRule;

const MU: f64 = 1e-3;
thread_local!(static PANELS: std::cell::Cell<usize> = const { std::cell::Cell::new(4) });

fn sbt_fluid(width: f64, floating: bool, tolerance: f64) -> NonlocalFluid {
    NonlocalFluid::slender_body(
        SlenderBody::ribbon(MU, width),
        PANELS.with(|p| p.get()),
        floating,
        tolerance,
    )
}

fn stokeslet_fluid(length: f64, width: f64, grid: (usize, usize), tol: f64) -> NonlocalFluid {
    NonlocalFluid::stokeslet(
        SurfaceMesh::rectangle(length, width, grid.0, grid.1),
        length,
        MU,
        BlobRule::default(),
        false,
        tol,
    )
    .unwrap()
}

/// A rod of `n` elements with the nonlocal drag and a sinusoidal magnetic couple.
fn rod_with(fluid: &NonlocalFluid, n: usize, length: f64, boundary: Boundary) -> RodModel {
    RodModel::new(n, length, 2e-10, boundary)
        .with_force(Box::new(fluid.drag(length)))
        .with_couple(Box::new(MagneticTorque {
            area_times_m: vec![6.2e-3; n],
            material_angle: (0..n)
                .map(|j| 2.0 * PI * (j as f64 + 0.5) / n as f64)
                .collect(),
            field: Box::new(|t: f64| [9e-3 * (250.0 * t).cos(), 9e-3 * (250.0 * t).sin()]),
        }))
}

/// A wavy state: positions from the kinematics, random-ish rates and forces.
fn wavy_state(m: &RodModel, length: f64) -> (Vec<f64>, Vec<f64>) {
    let n = m.segments();
    let theta: Vec<f64> = (0..n)
        .map(|j| 0.4 * (2.0 * PI * (j as f64 + 0.5) / n as f64).sin())
        .collect();
    let mut y = m.state_from_angles([0.0, 0.0], &theta);
    let size = y.len();
    let l = m.layout;
    for k in 0..=n {
        y[l.vx(k)] = 1e-3 * (k as f64 * 0.7).sin();
        y[l.vz(k)] = 2e-3 * (k as f64 * 1.3).cos();
    }
    for j in 0..n {
        y[l.nx(j)] = 1e-6 * (j as f64).cos();
        y[l.nz(j)] = 1e-6 * (j as f64 * 0.5).sin();
    }
    let yp: Vec<f64> = (0..size)
        .map(|i| 3.0 * (i as f64 * 0.91).cos() / length * 1e-3)
        .collect();
    (y, yp)
}

/// Max relative difference between the analytic Jacobian and central differences of the
/// residual, over the columns `cols`.
fn jacobian_error(m: &mut RodModel, y: &[f64], yp: &[f64], cols: &[usize]) -> f64 {
    let size = y.len();
    let (t, cj) = (1.3e-3, 7.5e3);
    let mut r = vec![0.0; size];
    m.residual(t, y, yp, &mut r); // builds the geometry
    let mut analytic = vec![0.0; size * size];
    m.jacobian(t, cj, y, yp, &mut |row, c, v| analytic[row * size + c] += v);
    let mut rp = vec![0.0; size];
    let mut rm = vec![0.0; size];
    let mut worst: f64 = 0.0;
    let scale = analytic.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for &c in cols {
        let eps = 1e-7 * (1.0 + y[c].abs());
        let (mut y1, mut y2) = (y.to_vec(), y.to_vec());
        let (mut p1, mut p2) = (yp.to_vec(), yp.to_vec());
        y1[c] += eps;
        y2[c] -= eps;
        p1[c] += cj * eps;
        p2[c] -= cj * eps;
        m.residual(t, &y1, &p1, &mut rp);
        m.residual(t, &y2, &p2, &mut rm);
        for row in 0..size {
            let fd = (rp[row] - rm[row]) / (2.0 * eps);
            let an = analytic[row * size + c];
            worst = worst.max((fd - an).abs() / scale);
        }
    }
    worst
}

/// (d) The rate block of the Jacobian (velocity columns, theta' through cj) against central
/// differences, with the geometry frozen (tolerance 1: the residual is then exactly linear in
/// the rates, and R is not rebuilt by the perturbations).
#[test]
fn rate_jacobian_matches_finite_differences() {
    let (l, w) = (4.59e-3, 1.31e-3);
    for fluid in [
        sbt_fluid(w, false, 1.0),
        sbt_fluid(w, true, 1.0),
        stokeslet_fluid(l, w, (12, 3), 1.0),
    ] {
        let mut m = rod_with(&fluid, 8, l, Boundary::Free);
        let (y, yp) = wavy_state(&m, l);
        let lay = m.layout;
        let n = m.segments();
        let mut cols: Vec<usize> = (0..=n).flat_map(|k| [lay.vx(k), lay.vz(k)]).collect();
        cols.extend((0..n).map(|j| lay.theta(j)));
        let err = jacobian_error(&mut m, &y, &yp, &cols);
        // The frozen residual is linear in v and theta' (exact FD up to rounding ~1e-16/eps =
        // 1e-9 relative) and smooth in theta through the kinematics and couples (truncation
        // ~eps^2): 1e-6 of the largest entry separates these from any wrong entry.
        assert!(err < 1e-6, "{}: Jacobian error {err:e}", fluid.label());
        assert_eq!(fluid.rebuilds.load(std::sync::atomic::Ordering::Relaxed), 1);
    }
}

#[test]
fn debug_resistance_sign() {
    let (l, w) = (4.59e-3, 1.31e-3);
    for pan in [1, 2, 4, 8, 16, 32, 64] {
        PANELS.with(|p| p.set(pan));
        for (name, fluid) in [
            ("sbt", sbt_fluid(w, false, 1.0)),
            ("sbtuw", sbt_fluid(2.1e-3, false, 1.0)),
            ("st", stokeslet_fluid(l, w, (24, 6), 1.0)),
        ] {
            if name == "st" && pan > 1 {
                continue;
            }
            for n in [64] {
                let mut m = rod_with(
                    &fluid,
                    n,
                    if name == "sbtuw" { 2.2e-3 } else { l },
                    Boundary::Free,
                );
                let size = m.size();
                let y = m.state_from_angles([0.0, 0.0], &vec![0.0; n]);
                let yp = vec![0.0; size];
                let mut r = vec![0.0; size];
                m.residual(0.0, &y, &yp, &mut r);
                let mut jac = vec![0.0; size * size];
                m.jacobian(0.0, 0.0, &y, &yp, &mut |a, b, v| jac[a * size + b] += v);
                let l_ = m.layout;
                let idx: Vec<(usize, usize)> = (0..=n)
                    .flat_map(|k| {
                        [
                            (l_.force_row(k, 0), l_.vx(k)),
                            (l_.force_row(k, 1), l_.vz(k)),
                        ]
                    })
                    .collect();
                let d = idx.len();
                let mut a = nalgebra::DMatrix::<f64>::zeros(d, d);
                for i in 0..d {
                    for j in 0..d {
                        a[(i, j)] = 0.5
                            * (jac[idx[i].0 * size + idx[j].1] + jac[idx[j].0 * size + idx[i].1]);
                    }
                }
                let e = a.symmetric_eigen().eigenvalues;
                let mx = e.iter().cloned().fold(f64::MIN, f64::max);
                let mn = e.iter().cloned().fold(f64::MAX, f64::min);
                println!("{name} panels={pan} n={n}: eig sym v-block in [{mn:e}, {mx:e}]");
            }
        }
    }
}
