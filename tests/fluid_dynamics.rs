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

fn sbt_fluid(width: f64, floating: bool, tolerance: f64) -> NonlocalFluid {
    sbt_fluid_panels(width, 4, floating, tolerance)
}

fn sbt_fluid_panels(width: f64, panels: usize, floating: bool, tolerance: f64) -> NonlocalFluid {
    NonlocalFluid::slender_body(SlenderBody::ribbon(MU, width), panels, floating, tolerance)
        .with_subgrid_drag(5e-3)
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
    .with_subgrid_drag(5e-3)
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

/// Largest eigenvalue of the symmetric part of the velocity block of the fluid Jacobian of a
/// straight rod of `n` elements, relative to the most negative one (> 0: a mode the fluid
/// feeds energy into).
fn worst_dissipation(fluid: &NonlocalFluid, n: usize, length: f64) -> f64 {
    let mut m = rod_with(fluid, n, length, Boundary::Free);
    let size = m.size();
    let y = m.state_from_angles([0.0, 0.0], &vec![0.0; n]);
    let yp = vec![0.0; size];
    let mut r = vec![0.0; size];
    m.residual(0.0, &y, &yp, &mut r);
    let mut jac = vec![0.0; size * size];
    m.jacobian(0.0, 0.0, &y, &yp, &mut |a, b, v| jac[a * size + b] += v);
    let l = m.layout;
    let idx: Vec<(usize, usize)> = (0..=n)
        .flat_map(|k| [(l.force_row(k, 0), l.vx(k)), (l.force_row(k, 1), l.vz(k))])
        .collect();
    let d = idx.len();
    let a = nalgebra::DMatrix::from_fn(d, d, |i, j| {
        0.5 * (jac[idx[i].0 * size + idx[j].1] + jac[idx[j].0 * size + idx[i].1])
    });
    let e = a.symmetric_eigen().eigenvalues;
    let mx = e.iter().cloned().fold(f64::MIN, f64::max);
    let mn = e.iter().cloned().fold(f64::MAX, f64::min);
    mx / mn.abs()
}

/// The coupled fluid only dissipates: the velocity block of its Jacobian is negative definite
/// (Galerkin Stokeslets, SBT with panels of >= 3 radii, plus the subgrid drag on what the
/// model cannot see), while SBT with panels shorter than about 3 radii is not (the reason for
/// `scene_setup::SBT_PANEL_RADII`: measured here, 4 panels of 3.5 a dissipate, 8 of 1.75 a do
/// not).
#[test]
fn coupled_fluid_is_dissipative() {
    let (l, w) = (4.59e-3, 1.31e-3);
    let n = 64;
    // Every eigenvalue negative: the largest at most round-off (1e-12) of the scale.
    for (name, fluid) in [
        ("sbt 4 panels", sbt_fluid_panels(w, 4, false, 1.0)),
        ("stokeslet 24x6", stokeslet_fluid(l, w, (24, 6), 1.0)),
    ] {
        let worst = worst_dissipation(&fluid, n, l);
        assert!(worst < -1e-6, "{name}: largest eigenvalue ratio {worst:e}");
    }
    let worst = worst_dissipation(&sbt_fluid_panels(w, 8, false, 1.0), n, l);
    assert!(worst > 0.0, "SBT with 8 panels of 1.75 a: {worst:e}");
}

/// (e) A fluid failure reaches the caller as a typed error naming the model and the time, and
/// reaches IDA as a recoverable callback error (bad trial state) or a fatal one.
#[test]
fn fluid_failure_is_a_typed_error_naming_model_and_time() {
    use magsheet::dynamics::integrate::RodProblem;
    use solver_ffi::{CallbackError, DaeProblem};
    let (l, w) = (4.59e-3, 1.31e-3);
    // Non-finite positions at a trial state: recoverable, named.
    let fluid = sbt_fluid(w, false, 0.01);
    let m = rod_with(&fluid, 8, l, Boundary::Free);
    let (mut y, yp) = wavy_state(&m, l);
    let lay = m.layout;
    y[lay.x(3)] = f64::NAN;
    let mut p = RodProblem { model: m };
    let mut r = vec![0.0; y.len()];
    match p.residual(1.5e-3, &y, &yp, &mut r) {
        Err(CallbackError::Recoverable(msg)) => {
            assert!(
                msg.contains("sbt fluid") && msg.contains("t = 1.5"),
                "{msg}"
            );
        }
        other => panic!("expected a recoverable error, got {other:?}"),
    }
    // A slender-body radius not small against the length: fatal, and a typed error out of
    // integrate() at t = 0.
    let stubby = NonlocalFluid::slender_body(SlenderBody::ribbon(MU, 4.0 * l), 2, false, 0.01);
    let m = rod_with(&stubby, 8, l, Boundary::Free);
    let settings = magsheet::dynamics::integrate::IntegrationSettings {
        rtol: 1e-6,
        atol: 1e-10,
        t_end: 1e-3,
        frame_interval: 1e-3,
        time_scale: 0.025,
        max_steps: None,
        progress: false,
    };
    let err = magsheet::dynamics::integrate::integrate(
        m,
        [0.0, 0.0],
        &[0.0; 8],
        &settings,
        &|_| [0.0, 0.0],
        &|| false,
        &mut |_| Ok(()),
    )
    .unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("sbt fluid at t = 0") && text.contains("not small"),
        "{text}"
    );
}
