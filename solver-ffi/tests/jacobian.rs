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
    let (band_a, st_ba) = solve(true, LinearSolverKind::Band { upper: 1, lower: 1 });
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

/// A Rust band solver for the custom band seam: Gaussian elimination without pivoting on a
/// dense copy of the band (the chain's matrix is diagonally dominant for cj >= 1), counting its
/// setups.
struct DenseCopyOfBand {
    n: usize,
    lu: Vec<f64>,
    setups: std::rc::Rc<std::cell::Cell<usize>>,
}

impl solver_ffi::RustBandLinearSolver for DenseCopyOfBand {
    fn setup(&mut self, a: solver_ffi::BandMatrixRef<'_>) -> Result<(), CallbackError> {
        self.setups.set(self.setups.get() + 1);
        let n = a.n;
        self.n = n;
        self.lu = (0..n * n).map(|k| a.get(k / n, k % n)).collect();
        for k in 0..n {
            for i in k + 1..n {
                let f = self.lu[i * n + k] / self.lu[k * n + k];
                self.lu[i * n + k] = f;
                for j in k + 1..n {
                    self.lu[i * n + j] -= f * self.lu[k * n + j];
                }
            }
        }
        Ok(())
    }
    fn solve(&mut self, x: &mut [f64]) -> Result<(), CallbackError> {
        let n = self.n;
        for i in 0..n {
            for k in 0..i {
                x[i] -= self.lu[i * n + k] * x[k];
            }
        }
        for i in (0..n).rev() {
            for k in i + 1..n {
                x[i] -= self.lu[i * n + k] * x[k];
            }
            x[i] /= self.lu[i * n + i];
        }
        Ok(())
    }
}

#[test]
fn custom_band_solver_sees_the_band_and_reproduces_sundials_band_lu() {
    for analytic in [true, false] {
        let setups = std::rc::Rc::new(std::cell::Cell::new(0));
        let custom = LinearSolverKind::CustomBand {
            upper: 1,
            lower: 1,
            solver: Box::new(DenseCopyOfBand {
                n: 0,
                lu: Vec::new(),
                setups: setups.clone(),
            }),
        };
        let (y_custom, st) = solve(analytic, custom);
        let (y_band, st_band) = solve(analytic, LinearSolverKind::Band { upper: 1, lower: 1 });
        // Every factorization went through the Rust solver, on the band IDA filled (analytic
        // or difference quotients through the same band matrix).
        assert_eq!(setups.get() as i64, st.linear_setups);
        assert!(st.linear_setups > 0);
        assert_eq!(analytic, st.jacobian_residual_evals == 0);
        // Without pivoting (diagonally dominant) the elimination is SUNDIALS' band LU up to the
        // order of operations: the runs agree to round-off accumulated over some 100 steps.
        let d = y_custom
            .iter()
            .zip(&y_band)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        println!("analytic {analytic}: custom band vs SUNDIALS band {d:.2e}; {st:?} / {st_band:?}");
        assert!(d < 1e-10, "{d:e}");
    }
}

#[test]
fn max_order_caps_the_bdf_order() {
    let (y0, yp0) = initial();
    let mut differential = vec![true; N];
    differential[N - 1] = false;
    let highest = |max_order: Option<i32>| {
        let opts = IdaOptions {
            rtol: 1e-8,
            atol: Tolerance::Scalar(1e-10),
            linear_solver: LinearSolverKind::Band { upper: 1, lower: 1 },
            differential: Some(differential.clone()),
            max_order,
            ..IdaOptions::default()
        };
        let mut ida = Ida::new(Chain { analytic: true }, 0.0, &y0, &yp0, opts).unwrap();
        ida.calc_ic(solver_ffi::IcMode::AlgebraicAndDerivatives, 0.01)
            .unwrap();
        let mut highest = 0;
        while ida.t() < 2.0 {
            ida.step_one(2.0).unwrap();
            highest = highest.max(ida.stats().last_order);
        }
        (highest, ida.stats().steps)
    };
    let (free, steps_free) = highest(None);
    let (capped, steps_capped) = highest(Some(2));
    println!("highest order {free} in {steps_free} steps; capped at 2: {capped} in {steps_capped}");
    // At rtol 1e-8 on a smooth solution IDA climbs above order 2 when it may; capped it may not,
    // and then needs more steps for the same tolerance.
    assert!(free > 2, "{free}");
    assert_eq!(capped, 2);
    assert!(steps_capped > steps_free);
}
