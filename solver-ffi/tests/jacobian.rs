//! Analytic Jacobian checked against finite differences, and dense / band solvers with analytic
//! and difference-quotient Jacobians giving the same solution.

#![allow(clippy::needless_range_loop)] // index loops mirror the matrix formulas

use solver_ffi::{
    CallbackError, DaeProblem, DenseJacobian, Ida, IdaOptions, JacobianMut, LinearSolverKind,
    Tolerance,
};

const N: usize = 12;

/// Nonlinear reaction-diffusion chain (method of lines on [0, 1], zero Dirichlet ends):
/// F_i = y_i' - D (y_{i-1} - 2 y_i + y_{i+1}) / dx^2 + k y_i^3 - s sin(t) y_i,
/// with a last algebraic component tying the chain together: F_{N-1} = y_{N-1} - y_{N-2}^2.
/// Tridiagonal-plus-one Jacobian: lower bandwidth 1, upper bandwidth 1.
struct Chain {
    analytic: bool,
}

const D: f64 = 0.02;
const K: f64 = 3.0;
const S: f64 = 0.5;

impl DaeProblem for Chain {
    fn size(&self) -> usize {
        N
    }
    fn residual(
        &mut self,
        t: f64,
        y: &[f64],
        yp: &[f64],
        r: &mut [f64],
    ) -> Result<(), CallbackError> {
        let dx = 1.0 / N as f64;
        for i in 0..N - 1 {
            let left = if i == 0 { 0.0 } else { y[i - 1] };
            let right = y[i + 1];
            r[i] = yp[i] - D * (left - 2.0 * y[i] + right) / (dx * dx) + K * y[i].powi(3)
                - S * t.sin() * y[i];
        }
        r[N - 1] = y[N - 1] - y[N - 2] * y[N - 2];
        Ok(())
    }
    fn jacobian(
        &mut self,
        t: f64,
        cj: f64,
        y: &[f64],
        _yp: &[f64],
        _r: &[f64],
        jac: &mut dyn JacobianMut,
    ) -> Result<bool, CallbackError> {
        if !self.analytic {
            return Ok(false);
        }
        let c = D * N as f64 * N as f64;
        for i in 0..N - 1 {
            if i > 0 {
                jac.set(i, i - 1, -c);
            }
            jac.set(i, i, cj + 2.0 * c + 3.0 * K * y[i] * y[i] - S * t.sin());
            jac.set(i, i + 1, -c);
        }
        jac.set(N - 1, N - 2, -2.0 * y[N - 2]);
        jac.add(N - 1, N - 1, 1.0);
        Ok(true)
    }
}

fn initial() -> (Vec<f64>, Vec<f64>) {
    let mut y: Vec<f64> = (0..N)
        .map(|i| (std::f64::consts::PI * (i as f64 + 1.0) / N as f64).sin())
        .collect();
    y[N - 1] = y[N - 2] * y[N - 2];
    (y, vec![0.0; N])
}

#[test]
fn analytic_jacobian_matches_central_differences() {
    let (y0, _) = initial();
    let yp0: Vec<f64> = (0..N).map(|i| 0.3 * i as f64 - 1.0).collect();
    let (t, cj) = (0.7, 25.0);
    let mut p = Chain { analytic: true };
    let mut jac = DenseJacobian::zeros(N);
    let r0 = vec![0.0; N];
    assert!(p.jacobian(t, cj, &y0, &yp0, &r0, &mut jac).unwrap());

    // J e_j = dF/dy_j + cj dF/dy'_j = d/dh F(y + h e_j, y' + cj h e_j) at h = 0.
    // Central differences: truncation ~ h^2 |F'''| / 6 (F is cubic in y: |F'''| = 6 K = 18) and
    // round-off ~ u |F| / h with |F| ~ c = 2.9; h = 1e-5 gives ~2e-9 and ~3e-11, so entries
    // must agree to 1e-7 (absolute, entries are O(1..60)).
    let h = 1e-5;
    let mut worst: f64 = 0.0;
    for j in 0..N {
        let (mut yplus, mut ypplus) = (y0.clone(), yp0.clone());
        let (mut yminus, mut ypminus) = (y0.clone(), yp0.clone());
        yplus[j] += h;
        ypplus[j] += cj * h;
        yminus[j] -= h;
        ypminus[j] -= cj * h;
        let (mut rp, mut rm) = (vec![0.0; N], vec![0.0; N]);
        p.residual(t, &yplus, &ypplus, &mut rp).unwrap();
        p.residual(t, &yminus, &ypminus, &mut rm).unwrap();
        for i in 0..N {
            let fd = (rp[i] - rm[i]) / (2.0 * h);
            worst = worst.max((fd - jac.get(i, j)).abs());
            assert!(
                (fd - jac.get(i, j)).abs() < 1e-7,
                "J[{i}][{j}]: analytic {}, finite differences {fd}",
                jac.get(i, j)
            );
        }
    }
    println!("max |J_analytic - J_fd| = {worst:.2e}");
}

fn solve(analytic: bool, linear_solver: LinearSolverKind) -> (Vec<f64>, solver_ffi::IdaStats) {
    let (y0, yp0) = initial();
    let mut differential = vec![true; N];
    differential[N - 1] = false;
    let opts = IdaOptions {
        rtol: 1e-8,
        atol: Tolerance::Scalar(1e-10),
        linear_solver,
        differential: Some(differential),
        ..IdaOptions::default()
    };
    let mut ida = Ida::new(Chain { analytic }, 0.0, &y0, &yp0, opts).unwrap();
    ida.calc_ic(solver_ffi::IcMode::AlgebraicAndDerivatives, 0.01)
        .unwrap();
    ida.solve_to(2.0).unwrap();
    (ida.y().to_vec(), ida.stats())
}

#[test]
fn dense_and_band_with_analytic_and_quotient_jacobians_agree() {
    let band = LinearSolverKind::Band { upper: 1, lower: 1 };
    let (dense_a, st_da) = solve(true, LinearSolverKind::Dense);
    let (band_a, st_ba) = solve(true, band.clone());
    let (dense_q, st_dq) = solve(false, LinearSolverKind::Dense);
    let (band_q, st_bq) = solve(false, band);
    println!(
        "dense analytic {st_da:?}\nband analytic {st_ba:?}\ndense DQ {st_dq:?}\nband DQ {st_bq:?}"
    );
    assert!(st_da.jacobian_residual_evals == 0 && st_ba.jacobian_residual_evals == 0);
    assert!(st_dq.jacobian_residual_evals > 0 && st_bq.jacobian_residual_evals > 0);
    // The analytic Jacobian goes into both LU factorizations; with a tridiagonal matrix both
    // pick the same pivots, so the results agree to round-off accumulated over the run.
    let max_diff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    let d_ab = max_diff(&dense_a, &band_a);
    // Difference-quotient Jacobians change only the Newton matrix, hence the iterates; every
    // run meets the same local error test (rtol 1e-8, atol 1e-10 on O(0.1..1) values), so the
    // solutions differ by at most a few local tolerances: 1e-7 allows 10 of them.
    let d_aq = max_diff(&dense_a, &dense_q);
    let d_bq = max_diff(&band_a, &band_q);
    println!(
        "dense vs band (analytic) {d_ab:.2e}, analytic vs DQ: dense {d_aq:.2e}, band {d_bq:.2e}"
    );
    assert!(d_ab < 1e-10, "dense vs band {d_ab:e}");
    assert!(d_aq < 1e-7 && d_bq < 1e-7, "{d_aq:e} {d_bq:e}");
}
