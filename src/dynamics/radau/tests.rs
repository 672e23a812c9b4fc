//! Problem tests of the Radau integrator against closed forms and IDA (an independent BDF code)
//! run at tight tolerance.
// Component loops index the solution and its reference alike.
#![allow(clippy::needless_range_loop)]
use solver_ffi::test_models::Robertson;
use solver_ffi::{CallbackError, DaeProblem, Ida, IdaOptions, JacobianMut, Tolerance};

use super::step::Newton;
use super::{Radau, RadauError, RadauOptions};

/// The oscillator y1' = y2, y2' = -y1 with the algebraic y3 = y1 + 2 y2: y = (cos t, -sin t,
/// cos t - 2 sin t) from y(0) = (1, 0, 1).
struct Oscillator;

impl Oscillator {
    fn exact(t: f64) -> [f64; 3] {
        [t.cos(), -t.sin(), t.cos() - 2.0 * t.sin()]
    }
    fn exact_rate(t: f64) -> [f64; 3] {
        [-t.sin(), -t.cos(), -t.sin() - 2.0 * t.cos()]
    }
}

impl DaeProblem for Oscillator {
    fn size(&self) -> usize {
        3
    }
    fn residual(
        &mut self,
        _t: f64,
        y: &[f64],
        yp: &[f64],
        r: &mut [f64],
    ) -> Result<(), CallbackError> {
        r[0] = yp[0] - y[1];
        r[1] = yp[1] + y[0];
        r[2] = y[2] - y[0] - 2.0 * y[1];
        Ok(())
    }
    fn jacobian(
        &mut self,
        _t: f64,
        cj: f64,
        _y: &[f64],
        _yp: &[f64],
        _r: &[f64],
        jac: &mut dyn JacobianMut,
    ) -> Result<bool, CallbackError> {
        jac.set(0, 0, cj);
        jac.set(0, 1, -1.0);
        jac.set(1, 1, cj);
        jac.set(1, 0, 1.0);
        jac.set(2, 2, 1.0);
        jac.set(2, 0, -1.0);
        jac.set(2, 1, -2.0);
        Ok(true)
    }
}

/// Van der Pol's oscillator in Hairer & Wanner's scaling, y1' = y2, y2' = mu ((1 - y1^2) y2 - y1)
/// (mu = 1/epsilon): relaxation oscillations of period about (3 - 2 ln 2) = 1.61, each with two
/// jumps of duration 1/mu.
struct VanDerPol {
    mu: f64,
}

impl DaeProblem for VanDerPol {
    fn size(&self) -> usize {
        2
    }
    fn residual(
        &mut self,
        _t: f64,
        y: &[f64],
        yp: &[f64],
        r: &mut [f64],
    ) -> Result<(), CallbackError> {
        r[0] = yp[0] - y[1];
        r[1] = yp[1] - self.mu * ((1.0 - y[0] * y[0]) * y[1] - y[0]);
        Ok(())
    }
    fn jacobian(
        &mut self,
        _t: f64,
        cj: f64,
        y: &[f64],
        _yp: &[f64],
        _r: &[f64],
        jac: &mut dyn JacobianMut,
    ) -> Result<bool, CallbackError> {
        jac.set(0, 0, cj);
        jac.set(0, 1, -1.0);
        jac.set(1, 0, self.mu * (2.0 * y[0] * y[1] + 1.0));
        jac.set(1, 1, cj - self.mu * (1.0 - y[0] * y[0]));
        Ok(true)
    }
}

/// IDA at relative tolerance `rtol` (the reference): y at each time.
fn ida_reference<P: DaeProblem>(
    problem: P,
    rtol: f64,
    y0: &[f64],
    yp0: &[f64],
    atol: &[f64],
    times: &[f64],
) -> Vec<Vec<f64>> {
    let opts = IdaOptions {
        rtol,
        atol: Tolerance::Vector(atol.to_vec()),
        max_steps: Some(1_000_000),
        ..IdaOptions::default()
    };
    let mut ida = Ida::new(problem, 0.0, y0, yp0, opts).expect("IDA set up");
    times
        .iter()
        .map(|&t| {
            ida.solve_to(t).expect("IDA reference run");
            ida.y().to_vec()
        })
        .collect()
}

/// One step of size h without error control (Jacobian at the step's start, Newton to
/// convergence).
fn fixed_step<P: DaeProblem>(radau: &mut Radau<P>, h: f64) {
    radau.evaluate_jacobian().unwrap();
    let eigen = (radau.tab.gamma, radau.tab.alpha, radau.tab.beta);
    radau
        .systems
        .factor(&radau.jy, &radau.jyp, eigen, h)
        .unwrap();
    match radau.newton(h).unwrap() {
        Newton::Converged { .. } => radau.accept(h),
        _ => panic!("Newton did not converge at t = {}", radau.t),
    }
}

#[test]
fn fixed_steps_converge_at_order_five_in_differential_and_algebraic_unknowns() {
    let y0 = Oscillator::exact(0.0);
    let errors: Vec<f64> = [0.2f64, 0.1, 0.05]
        .iter()
        .map(|&h| {
            let opts = RadauOptions::new(1e-12, vec![1e-14; 3]);
            let mut radau =
                Radau::new(Oscillator, 0.0, &y0, &Oscillator::exact_rate(0.0), opts).unwrap();
            for _ in 0..(2.0 / h).round() as usize {
                fixed_step(&mut radau, h);
            }
            let exact = Oscillator::exact(radau.t);
            (0..3)
                .map(|k| (radau.y[k] - exact[k]).abs())
                .fold(0.0, f64::max)
        })
        .collect();
    // Least-squares slope of log(error) over log(h): Radau IIA (3 stages) is of order 2s - 1
    // = 5; the errors (1e-8 .. 1e-11) stay far above round-off, so the fit is within 0.3.
    let (lh, le): (Vec<f64>, Vec<f64>) = [0.2f64, 0.1, 0.05]
        .iter()
        .zip(&errors)
        .map(|(h, e)| (h.ln(), e.ln()))
        .unzip();
    let (mh, me) = (lh.iter().sum::<f64>() / 3.0, le.iter().sum::<f64>() / 3.0);
    let slope = lh
        .iter()
        .zip(&le)
        .map(|(h, e)| (h - mh) * (e - me))
        .sum::<f64>()
        / lh.iter().map(|h| (h - mh).powi(2)).sum::<f64>();
    assert!(
        (slope - 5.0).abs() < 0.3,
        "observed order {slope} (errors {errors:?})"
    );
}

#[test]
fn dense_output_follows_the_closed_form_between_steps() {
    let opts = RadauOptions::new(1e-8, vec![1e-10; 3]);
    let mut radau = Radau::new(
        Oscillator,
        0.0,
        &Oscillator::exact(0.0),
        &Oscillator::exact_rate(0.0),
        opts,
    )
    .unwrap();
    let (mut worst_y, mut worst_yp) = (0.0f64, 0.0f64);
    for q in 1..=270 {
        let t = q as f64 * 0.0371;
        radau.solve_to(t).unwrap();
        let (y, yp) = (Oscillator::exact(t), Oscillator::exact_rate(t));
        for k in 0..3 {
            worst_y = worst_y.max((radau.y()[k] - y[k]).abs());
            worst_yp = worst_yp.max((radau.yp()[k] - yp[k]).abs());
        }
    }
    let steps = radau.stats().steps;
    // Some 130 steps over 10 time units (h ~ 0.08), so most of the 270 output times fall
    // inside steps. The interpolant's error is O(h^4) in y (~1e-7 here, the steps themselves
    // ~1e-8) and O(h^3) in y' (~2e-5): bounds of 1e-6 and 1e-4 separate a working dense output
    // from a wrong one (an error of O(h) ~ 0.1).
    assert!(
        steps < 200,
        "{steps} steps: the outputs should fall inside steps"
    );
    assert!(
        worst_y < 1e-6 && worst_yp < 1e-4,
        "dense output errors y {worst_y:e}, y' {worst_yp:e} over {steps} steps"
    );
}

#[test]
fn stiff_van_der_pol_matches_ida_at_tight_tolerance_in_few_steps() {
    let mu = 1000.0;
    let (y0, yp0) = ([2.0, 0.0], [0.0, -2.0 * mu]);
    let times = [0.5, 1.0, 2.0];
    let atol = [1e-8, 1e-8];
    let reference = ida_reference(VanDerPol { mu }, 1e-11, &y0, &yp0, &atol, &times);
    let mut opts = RadauOptions::new(1e-7, atol.to_vec());
    opts.bandwidths = Some((1, 1));
    let mut radau = Radau::new(VanDerPol { mu }, 0.0, &y0, &yp0, opts).unwrap();
    for (t, want) in times.iter().zip(&reference) {
        radau.solve_to(*t).unwrap();
        // Observed: relative errors <= 5.4e-7 (5 rtol, the global error of some 460 steps
        // through two relaxation jumps); 5e-6 leaves a factor 10 and still fails a method of
        // lower order or a wrong error estimate at this tolerance.
        for k in 0..2 {
            let err = (radau.y()[k] - want[k]).abs() / want[k].abs();
            assert!(
                err < 5e-6,
                "t {t} y{k}: {} against {} (rel {err:e})",
                radau.y()[k],
                want[k]
            );
        }
    }
    let stats = radau.stats();
    // The Jacobian's fast eigenvalue is about -3 mu on the slow branches: an explicit method
    // would need h < 2/3000 on the slow branches, thousands of steps over t = 2; RADAU5 takes
    // a few hundred (461 here).
    assert!(stats.steps < 1000, "{stats:?}");
}

#[test]
fn robertson_index_one_dae_matches_ida_and_keeps_the_mass_balance() {
    let times = [0.4, 40.0, 4e3, 4e5];
    let atol = [1e-10, 1e-14, 1e-10];
    let problem = Robertson {
        analytic_jacobian: true,
        roots: false,
    };
    let reference = ida_reference(
        problem,
        1e-11,
        &Robertson::Y0,
        &Robertson::YP0,
        &atol,
        &times,
    );
    let opts = RadauOptions::new(1e-7, atol.to_vec());
    let mut radau = Radau::new(problem, 0.0, &Robertson::Y0, &Robertson::YP0, opts).unwrap();
    for (t, want) in times.iter().zip(&reference) {
        radau.solve_to(*t).unwrap();
        let y = radau.y();
        for k in 0..3 {
            // A relative 1e-5 (100 rtol: the global error of a stiff run over eleven decades
            // of time), or the absolute tolerance's scale for the small y2.
            let err = (y[k] - want[k]).abs();
            assert!(
                err < 1e-5 * want[k].abs() + 100.0 * atol[k],
                "t {t} y{} = {} against {}",
                k + 1,
                y[k],
                want[k]
            );
        }
        // The algebraic equation holds to the Newton tolerance at the steps, and dense output
        // of a linear invariant keeps it.
        assert!(
            (y.iter().sum::<f64>() - 1.0).abs() < 1e-9,
            "t {t}: sum {}",
            y.iter().sum::<f64>()
        );
    }
}

/// y1' = -1000 y1 + 999 y2, y2' = -y2, 0 = y3 - y1 + y2: y = (e^-t + e^-1000t, e^-t, e^-1000t)
/// from y(0) = (2, 1, 1). Linear with constant coefficients, so J_y and J_y' never change and
/// one simplified Newton iteration with them solves a step's stages exactly. Counts its
/// Jacobian calls (two per evaluation: cj = 0 and 1).
struct StiffLinear {
    jacobian_calls: usize,
}

impl StiffLinear {
    const Y0: [f64; 3] = [2.0, 1.0, 1.0];
    const YP0: [f64; 3] = [-1001.0, -1.0, -1000.0];
    fn exact(t: f64) -> [f64; 3] {
        let (slow, fast) = ((-t).exp(), (-1000.0 * t).exp());
        [slow + fast, slow, fast]
    }
}

impl DaeProblem for StiffLinear {
    fn size(&self) -> usize {
        3
    }
    fn residual(
        &mut self,
        _t: f64,
        y: &[f64],
        yp: &[f64],
        r: &mut [f64],
    ) -> Result<(), CallbackError> {
        r[0] = yp[0] + 1000.0 * y[0] - 999.0 * y[1];
        r[1] = yp[1] + y[1];
        r[2] = y[2] - y[0] + y[1];
        Ok(())
    }
    fn jacobian(
        &mut self,
        _t: f64,
        cj: f64,
        _y: &[f64],
        _yp: &[f64],
        _r: &[f64],
        jac: &mut dyn JacobianMut,
    ) -> Result<bool, CallbackError> {
        self.jacobian_calls += 1;
        jac.set(0, 0, cj + 1000.0);
        jac.set(0, 1, -999.0);
        jac.set(1, 1, cj + 1.0);
        jac.set(2, 2, 1.0);
        jac.set(2, 0, -1.0);
        jac.set(2, 1, 1.0);
        Ok(true)
    }
}

#[test]
fn a_constant_jacobian_is_evaluated_once_and_keeping_it_keeps_the_solution() {
    let atol = vec![1e-10; 3];
    let times = [0.002, 0.01, 0.5, 2.0, 5.0];
    // jacobian_reuse = RADAU5's 0.001 (kept while Newton contracts below it), or -1 (a new
    // Jacobian and factorization after every step: the solver without reuse).
    let run = |reuse: f64| {
        let mut opts = RadauOptions::new(1e-6, atol.clone());
        opts.jacobian_reuse = reuse;
        // A first step 50 times the fast mode's time scale: rejected by the error test.
        opts.initial_step = Some(0.05);
        let problem = StiffLinear { jacobian_calls: 0 };
        let mut radau =
            Radau::new(problem, 0.0, &StiffLinear::Y0, &StiffLinear::YP0, opts).unwrap();
        let ys: Vec<Vec<f64>> = times
            .iter()
            .map(|&t| {
                radau.solve_to(t).unwrap();
                radau.y().to_vec()
            })
            .collect();
        (ys, radau.stats(), radau.problem().jacobian_calls)
    };
    let (kept, kept_stats, kept_calls) = run(0.001);
    let (renewed, renewed_stats, renewed_calls) = run(-1.0);
    // Newton converges in one exact iteration (contraction at round-off), so the first
    // Jacobian serves the whole run, rejected steps included.
    assert_eq!(
        (kept_stats.jacobian_evals, kept_calls),
        (1, 2),
        "{kept_stats:?}"
    );
    assert!(
        kept_stats.error_test_failures > 0,
        "the run should exercise a rejection: {kept_stats:?}"
    );
    assert!(
        renewed_stats.jacobian_evals >= renewed_stats.steps,
        "{renewed_stats:?}"
    );
    assert_eq!(renewed_calls as u64, 2 * renewed_stats.jacobian_evals);
    // The factorizations are kept while h_new / h stays in keep_step = [1, 1.2].
    assert!(
        kept_stats.factorizations < renewed_stats.factorizations,
        "{kept_stats:?} against {renewed_stats:?}"
    );
    for ((t, a), b) in times.iter().zip(&kept).zip(&renewed) {
        let exact = StiffLinear::exact(*t);
        for k in 0..3 {
            // The global error of rtol 1e-6 over about a hundred steps: 100 (rtol |y| + atol)
            // bounds it; a wrong kept Jacobian or factorization (another h) would leave Newton
            // unconverged or the stages wrong by O(h).
            let bound = 100.0 * (1e-6 * exact[k].abs() + atol[k]);
            assert!(
                (a[k] - exact[k]).abs() < bound && (b[k] - exact[k]).abs() < bound,
                "t {t} y{}: kept {} renewed {} exact {}",
                k + 1,
                a[k],
                b[k],
                exact[k]
            );
            // Both runs solve the same stages to the Newton tolerance.
            assert!((a[k] - b[k]).abs() < 10.0 * (1e-6 * exact[k].abs() + atol[k]));
        }
    }
}

/// A residual that fails fatally after t = 5.
struct FailsLate;

impl DaeProblem for FailsLate {
    fn size(&self) -> usize {
        1
    }
    fn residual(
        &mut self,
        t: f64,
        y: &[f64],
        yp: &[f64],
        r: &mut [f64],
    ) -> Result<(), CallbackError> {
        if t > 5.0 {
            return Err(CallbackError::Fatal("gave up".into()));
        }
        r[0] = yp[0] + y[0];
        Ok(())
    }
    fn jacobian(
        &mut self,
        _t: f64,
        cj: f64,
        _y: &[f64],
        _yp: &[f64],
        _r: &[f64],
        jac: &mut dyn JacobianMut,
    ) -> Result<bool, CallbackError> {
        jac.set(0, 0, cj + 1.0);
        Ok(true)
    }
}

#[test]
fn errors_name_the_option_or_the_time_and_callback() {
    let bad = Radau::new(
        FailsLate,
        0.0,
        &[1.0],
        &[-1.0],
        RadauOptions::new(2.0, vec![1e-8]),
    )
    .err()
    .unwrap();
    assert!(
        matches!(bad, RadauError::BadOption { option: "rtol", .. }),
        "{bad}"
    );
    let mut loose = RadauOptions::new(1e-6, vec![1e-8]);
    loose.newton_tolerance = Some(1.5);
    let bad = Radau::new(FailsLate, 0.0, &[1.0], &[-1.0], loose)
        .err()
        .unwrap();
    assert!(
        matches!(
            bad,
            RadauError::BadOption {
                option: "newton_tolerance",
                ..
            }
        ),
        "{bad}"
    );
    let mut radau = Radau::new(
        FailsLate,
        0.0,
        &[1.0],
        &[-1.0],
        RadauOptions::new(1e-6, vec![1e-8]),
    )
    .unwrap();
    radau.solve_to(0.4).unwrap();
    assert!(((radau.y()[0]) - (-0.4f64).exp()).abs() < 1e-6);
    match radau.solve_to(10.0).unwrap_err() {
        RadauError::Callback {
            t,
            callback,
            message,
        } => {
            assert!(t > 5.0 && t < 10.0 + 10.0, "t {t}");
            assert_eq!((callback, message.as_str()), ("residual", "gave up"));
        }
        other => panic!("{other}"),
    }
    let behind = radau.solve_to(0.1).unwrap_err();
    assert!(
        matches!(behind, RadauError::OutputBehind { .. }),
        "{behind}"
    );
}
