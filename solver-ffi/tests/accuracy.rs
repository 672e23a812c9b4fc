//! Accuracy against analytic solutions: error falling with rtol, consistent initial conditions
//! repaired by IDACalcIC (both modes), roots at known times, stop time and one-step mode.

use solver_ffi::{CallbackError, DaeProblem, IcMode, Ida, IdaOptions, OutcomeKind, Tolerance};

/// y1' = -y1, y2' = y1 - 2 y2, 0 = y3 - y1 - y2, with y(0) = (1, 0, 1).
/// Exact: y1 = e^-t, y2 = e^-t - e^-2t, y3 = 2 e^-t - e^-2t.
struct LinearDecay;

fn linear_decay_exact(t: f64) -> [f64; 3] {
    let (a, b) = ((-t).exp(), (-2.0 * t).exp());
    [a, a - b, 2.0 * a - b]
}

impl DaeProblem for LinearDecay {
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
        r[0] = yp[0] + y[0];
        r[1] = yp[1] - y[0] + 2.0 * y[1];
        r[2] = y[2] - y[0] - y[1];
        Ok(())
    }
}

/// Maximum over t = 0.5, 1, ..., 10 of the error relative to (|exact| + 1e-3), for one rtol.
fn linear_decay_global_error(rtol: f64) -> f64 {
    let opts = IdaOptions {
        rtol,
        // atol scales with rtol, so that the whole error control tightens with rtol.
        atol: Tolerance::Scalar(1e-3 * rtol),
        differential: Some(vec![true, true, false]),
        ..IdaOptions::default()
    };
    let mut ida = Ida::new(LinearDecay, 0.0, &[1.0, 0.0, 1.0], &[-1.0, 1.0, 0.0], opts).unwrap();
    let mut worst: f64 = 0.0;
    for k in 1..=20 {
        let t = 0.5 * k as f64;
        let out = ida.solve_to(t).unwrap();
        assert_eq!(out.kind, OutcomeKind::Reached);
        let exact = linear_decay_exact(t);
        for (y, e) in ida.y().iter().zip(exact) {
            worst = worst.max((y - e).abs() / (e.abs() + 1e-3));
        }
    }
    worst
}

/// Least-squares slope of log10(error) against log10(rtol).
fn log_log_slope(rtols: &[f64], errors: &[f64]) -> f64 {
    let x: Vec<f64> = rtols.iter().map(|v| v.log10()).collect();
    let y: Vec<f64> = errors.iter().map(|v| v.log10()).collect();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

#[test]
fn global_error_falls_in_proportion_to_rtol() {
    let rtols = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9];
    let errors: Vec<f64> = rtols
        .iter()
        .map(|&r| linear_decay_global_error(r))
        .collect();
    let slope = log_log_slope(&rtols, &errors);
    for (r, e) in rtols.iter().zip(&errors) {
        println!("rtol {r:e}: max relative global error {e:.3e}");
    }
    println!("log-log slope = {slope:.3}");
    // IDA controls the estimated local error of each step to ~rtol (error per step). For a
    // BDF method of order q that gives h ~ rtol^(1/(q+1)) and a global error ~ h^q, i.e. a
    // slope q/(q+1): 0.75 at q = 3, 0.83 at IDA's maximum q = 5; tightening rtol also raises
    // the order, and the accumulation over a variable number of steps adds scatter. So the
    // slope must be near 1 but may sit below it: [0.7, 1.1] accepts that and rejects a solver
    // that ignores rtol (slope 0) or an error stuck at round-off.
    assert!((0.7..=1.1).contains(&slope), "slope {slope}");
    // And the error is of the order of the tolerance asked for: within a factor 100 of rtol.
    for (r, e) in rtols.iter().zip(&errors) {
        assert!(*e < 100.0 * r, "rtol {r:e}: error {e:e}");
    }
}

/// Index-1 DAE: y1' = y2, 0 = y1 + y2. Exact: y1 = e^-t, y2 = -e^-t (from y1(0) = 1).
struct IndexOne;

impl DaeProblem for IndexOne {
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
        r[1] = y[0] + y[1];
        Ok(())
    }
}

#[test]
fn calc_ic_repairs_algebraic_state_and_derivatives() {
    let opts = IdaOptions {
        rtol: 1e-8,
        atol: Tolerance::Scalar(1e-10),
        differential: Some(vec![true, false]),
        suppress_algebraic_in_error_test: true,
        ..IdaOptions::default()
    };
    // y2 = 0.5 and y1' = 0 are both inconsistent (the consistent values are -1 and -1).
    let mut ida = Ida::new(IndexOne, 0.0, &[1.0, 0.5], &[0.0, 0.0], opts).unwrap();
    ida.calc_ic(IcMode::AlgebraicAndDerivatives, 0.1).unwrap();
    // The problem is linear, so IDACalcIC's Newton iteration converges in one step to the
    // exact values up to its stopping test (a small fraction of the error weights, ~1e-10).
    assert_eq!(
        ida.y()[0],
        1.0,
        "the differential component must be left alone"
    );
    assert!((ida.y()[1] + 1.0).abs() < 1e-8, "y2 = {}", ida.y()[1]);
    assert!((ida.yp()[0] + 1.0).abs() < 1e-8, "y1' = {}", ida.yp()[0]);
    for t in [0.5, 1.0, 2.0, 4.0] {
        ida.solve_to(t).unwrap();
        let e = (-t).exp();
        // rtol 1e-8: the global error of this decaying problem stays within ~10 rtol |y|
        // (see the proportionality test above, where error / rtol stays below ~10).
        assert!(
            (ida.y()[0] - e).abs() < 1e-7 * e + 1e-9,
            "t {t}: y1 {}",
            ida.y()[0]
        );
        assert!(
            (ida.y()[1] + e).abs() < 1e-7 * e + 1e-9,
            "t {t}: y2 {}",
            ida.y()[1]
        );
    }
}

/// y' + y = 0: given y'(0) = -2, IDA_Y_INIT must find y(0) = 2; then y = 2 e^-t.
struct Decay;

impl DaeProblem for Decay {
    fn size(&self) -> usize {
        1
    }
    fn residual(
        &mut self,
        _t: f64,
        y: &[f64],
        yp: &[f64],
        r: &mut [f64],
    ) -> Result<(), CallbackError> {
        r[0] = yp[0] + y[0];
        Ok(())
    }
}

#[test]
fn calc_ic_states_mode_computes_y_from_yp() {
    let opts = IdaOptions {
        rtol: 1e-8,
        atol: Tolerance::Scalar(1e-10),
        ..IdaOptions::default()
    };
    let mut ida = Ida::new(Decay, 0.0, &[0.0], &[-2.0], opts).unwrap();
    ida.calc_ic(IcMode::States, 0.1).unwrap();
    assert!((ida.y()[0] - 2.0).abs() < 1e-8, "y(0) = {}", ida.y()[0]);
    assert_eq!(ida.yp()[0], -2.0, "y' is given in this mode");
    ida.solve_to(3.0).unwrap();
    let e = 2.0 * (-3.0f64).exp();
    assert!((ida.y()[0] - e).abs() < 1e-7 * e, "y(3) = {}", ida.y()[0]);
}

#[test]
fn algebraic_ic_mode_without_differential_flags_is_bad_input() {
    let mut ida = Ida::new(
        IndexOne,
        0.0,
        &[1.0, 0.5],
        &[0.0, 0.0],
        IdaOptions::default(),
    )
    .unwrap();
    let e = ida
        .calc_ic(IcMode::AlgebraicAndDerivatives, 0.1)
        .unwrap_err();
    assert!(matches!(e, solver_ffi::IdaError::BadInput(_)), "{e}");
}

/// Harmonic oscillator y1' = y2, y2' = -y1 from (1, 0): y1 = cos t. Events: g0 = y1 (zero at
/// pi/2 + k pi), g1 = t - 2 (zero at t = 2).
struct Oscillator;

impl DaeProblem for Oscillator {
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
        r[1] = yp[1] + y[0];
        Ok(())
    }
    fn num_roots(&self) -> usize {
        2
    }
    fn roots(
        &mut self,
        t: f64,
        y: &[f64],
        _yp: &[f64],
        g: &mut [f64],
    ) -> Result<(), CallbackError> {
        g[0] = y[0];
        g[1] = t - 2.0;
        Ok(())
    }
}

fn oscillator(opts: IdaOptions) -> Ida<Oscillator> {
    Ida::new(Oscillator, 0.0, &[1.0, 0.0], &[0.0, -1.0], opts).unwrap()
}

fn tight() -> IdaOptions {
    IdaOptions {
        rtol: 1e-9,
        atol: Tolerance::Scalar(1e-11),
        ..IdaOptions::default()
    }
}

#[test]
fn roots_found_at_known_times_with_direction() {
    let mut ida = oscillator(tight());
    let mut events = Vec::new();
    loop {
        let out = ida.solve_to(5.0).unwrap();
        match out.kind {
            OutcomeKind::Root(info) => events.push((out.t, info)),
            OutcomeKind::Reached => break,
            OutcomeKind::StopTime => unreachable!(),
        }
    }
    let pi = std::f64::consts::PI;
    let expected = [
        (pi / 2.0, vec![-1, 0]),
        (2.0, vec![0, 1]),
        (1.5 * pi, vec![1, 0]),
    ];
    assert_eq!(events.len(), expected.len(), "{events:?}");
    // The root of g0 = y1 is off by the solution error in y1 (~10 rtol = 1e-8, slope |y1'| = 1);
    // g1 = t - 2 is exact in t, so only IDA's root tolerance (~100 u t) remains.
    for ((t, info), (te, ie)) in events.iter().zip(expected.iter()) {
        assert_eq!(info, ie, "at t = {t}");
        assert!((t - te).abs() < 1e-7, "root at {t}, expected {te}");
    }
    assert!((events[1].0 - 2.0).abs() < 1e-12);
    assert_eq!(ida.t(), 5.0);
    assert!((ida.y()[0] - 5.0f64.cos()).abs() < 1e-7);
}

#[test]
fn stop_time_is_hit_exactly_and_one_step_mode_takes_one_step() {
    let mut ida = oscillator(IdaOptions {
        stop_time: Some(1.25),
        max_step: Some(0.05),
        ..tight()
    });
    // One-step mode: each call advances by one internal step (at most max_step).
    let mut last_t = 0.0;
    for k in 1..=5 {
        let out = ida.step_one(10.0).unwrap();
        let st = ida.stats();
        assert_eq!(st.steps, k);
        assert!(
            out.t > last_t && out.t - last_t <= 0.05 + 1e-15,
            "step to {}",
            out.t
        );
        last_t = out.t;
    }
    // Normal mode to 10 stops at the first event (pi/2 > 1.25, so none) or the stop time.
    let out = ida.solve_to(10.0).unwrap();
    assert_eq!(out.kind, OutcomeKind::StopTime);
    assert_eq!(out.t, 1.25);
    assert!((ida.y()[0] - 1.25f64.cos()).abs() < 1e-7);
    let st = ida.stats();
    assert!(st.last_step <= 0.05 + 1e-15 && st.last_order >= 1);
}

#[test]
fn reinit_restarts_from_new_state() {
    let mut ida = oscillator(tight());
    ida.solve_to(1.0).unwrap();
    // Restart at t = 0 from (0, 1): y1 = sin t, no root of g0 until pi.
    ida.reinit(0.0, &[0.0, 1.0], &[1.0, 0.0]).unwrap();
    assert_eq!(ida.t(), 0.0);
    let out = ida.solve_to(1.5).unwrap();
    assert_eq!(out.kind, OutcomeKind::Reached);
    assert!((ida.y()[0] - 1.5f64.sin()).abs() < 1e-7);
}

/// The step-size controller's options reach IDA: a smaller largest growth (and a narrower band
/// of ratios that keep the step) takes more steps over the same decay, at the same accuracy.
#[test]
fn step_adaptivity_options_change_the_step_sequence() {
    let run = |adaptivity: solver_ffi::StepAdaptivity| {
        let opts = IdaOptions {
            rtol: 1e-6,
            atol: Tolerance::Scalar(1e-9),
            differential: Some(vec![true, true, false]),
            max_steps: Some(100_000),
            adaptivity,
            ..IdaOptions::default()
        };
        let mut ida =
            Ida::new(LinearDecay, 0.0, &[1.0, 0.0, 1.0], &[-1.0, 1.0, 0.0], opts).unwrap();
        ida.solve_to(10.0).unwrap();
        let exact = linear_decay_exact(10.0);
        let err = ida
            .y()
            .iter()
            .zip(exact)
            .map(|(y, e)| (y - e).abs())
            .fold(0.0, f64::max);
        (ida.stats().steps, err)
    };
    let (default_steps, default_err) = run(solver_ffi::StepAdaptivity::default());
    let (slow_steps, slow_err) = run(solver_ffi::StepAdaptivity {
        eta_max: Some(1.2),
        eta_fixed_step_bounds: Some((1.0, 1.1)),
        ..Default::default()
    });
    println!("steps {default_steps} (IDA's defaults) and {slow_steps} (growth at most 1.2)");
    assert!(
        slow_steps > default_steps + 10,
        "{slow_steps} vs {default_steps}"
    );
    // Both within the tolerance's reach of the exact solution (|y| <= 1, rtol 1e-6).
    assert!(
        default_err < 1e-4 && slow_err < 1e-4,
        "{default_err:e} {slow_err:e}"
    );
}
