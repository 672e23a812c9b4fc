//! Failing callbacks end in clear, typed errors: no abort, no unwinding into C, no hang.

use solver_ffi::{CallbackError, DaeProblem, Ida, IdaError, IdaOptions, JacobianMut, Tolerance};

#[derive(Clone, Copy, PartialEq, Debug)]
enum Failure {
    None,
    PanicAfter(f64),
    NanAfter(f64),
    FatalAfter(f64),
    /// Recoverable error once, at the first call after this time.
    RecoverableOnceAfter(f64),
    JacobianPanicAfter(f64),
    JacobianOutOfBand,
    RootPanicAfter(f64),
}

/// y' = -y, y(0) = 1, with a failure injected in one callback.
struct Faulty {
    failure: Failure,
    recovered: bool,
}

impl Faulty {
    fn new(failure: Failure) -> Self {
        Faulty {
            failure,
            recovered: false,
        }
    }
}

impl DaeProblem for Faulty {
    fn size(&self) -> usize {
        2
    }
    fn residual(
        &mut self,
        t: f64,
        y: &[f64],
        yp: &[f64],
        r: &mut [f64],
    ) -> Result<(), CallbackError> {
        r[0] = yp[0] + y[0];
        r[1] = yp[1] + 2.0 * y[1];
        match self.failure {
            Failure::PanicAfter(t1) if t > t1 => panic!("residual exploded on purpose"),
            Failure::NanAfter(t1) if t > t1 => r[1] = f64::NAN,
            Failure::FatalAfter(t1) if t > t1 => {
                return Err(CallbackError::Fatal("material law undefined".into()))
            }
            Failure::RecoverableOnceAfter(t1) if t > t1 && !self.recovered => {
                self.recovered = true;
                return Err(CallbackError::Recoverable("step too large".into()));
            }
            _ => {}
        }
        Ok(())
    }
    fn jacobian(
        &mut self,
        t: f64,
        cj: f64,
        _y: &[f64],
        _yp: &[f64],
        _r: &[f64],
        jac: &mut dyn JacobianMut,
    ) -> Result<bool, CallbackError> {
        match self.failure {
            Failure::JacobianPanicAfter(t1) if t > t1 => panic!("jacobian exploded on purpose"),
            // A band of width 0 holds only the diagonal.
            Failure::JacobianOutOfBand if t > 0.0 => jac.set(0, 1, 1.0),
            _ => {}
        }
        jac.set(0, 0, 1.0 + cj);
        jac.set(1, 1, 2.0 + cj);
        Ok(true)
    }
    fn num_roots(&self) -> usize {
        1
    }
    fn roots(
        &mut self,
        t: f64,
        y: &[f64],
        _yp: &[f64],
        g: &mut [f64],
    ) -> Result<(), CallbackError> {
        if let Failure::RootPanicAfter(t1) = self.failure {
            if t > t1 {
                panic!("root function exploded on purpose");
            }
        }
        g[0] = y[0] + 1.0; // never zero
        Ok(())
    }
}

fn run(failure: Failure, opts: IdaOptions) -> (Result<(), IdaError>, Ida<Faulty>) {
    let mut ida = Ida::new(Faulty::new(failure), 0.0, &[1.0, 1.0], &[-1.0, -2.0], opts).unwrap();
    let mut result = Ok(());
    for k in 1..=10 {
        if let Err(e) = ida.solve_to(k as f64) {
            result = Err(e);
            break;
        }
    }
    (result, ida)
}

fn opts() -> IdaOptions {
    IdaOptions {
        rtol: 1e-6,
        atol: Tolerance::Scalar(1e-9),
        ..IdaOptions::default()
    }
}

#[test]
fn panicking_residual_is_reported_with_callback_and_time() {
    let (result, ida) = run(Failure::PanicAfter(2.0), opts());
    let e = result.unwrap_err();
    println!("{e}");
    match &e {
        IdaError::CallbackPanicked {
            callback,
            t,
            message,
        } => {
            assert_eq!(*callback, "residual");
            // The first residual call past t = 2 panics; IDA's step is at most ~1 here.
            assert!(*t > 2.0 && *t < 3.5, "t = {t}");
            assert!(message.contains("exploded on purpose"));
        }
        other => panic!("expected CallbackPanicked, got {other:?}"),
    }
    assert!(e.to_string().contains("residual callback panicked"));
    // The solver state is still usable for inspection after the failure.
    assert!(ida.t() <= 3.5 && ida.stats().steps > 0);
}

#[test]
fn nan_residual_ends_in_ida_error_naming_the_nan() {
    let (result, _ida) = run(Failure::NanAfter(2.0), opts());
    let e = result.unwrap_err();
    println!("{e}");
    match &e {
        IdaError::Ida {
            call,
            name,
            t,
            detail,
            ..
        } => {
            assert_eq!(*call, "IDASolve");
            // NaN is reported to IDA as a recoverable residual error, so IDA cuts the step. It
            // either gives up (REP_RES_ERR / CONV_FAIL / ERR_FAIL) or shrinks h until t + h
            // rounds back to t <= 2, where the residual is finite, and then takes steps that do
            // not advance t until max_steps (500 by default): TOO_MUCH_WORK. Either way it ends.
            assert!(
                [
                    "IDA_REP_RES_ERR",
                    "IDA_CONV_FAIL",
                    "IDA_ERR_FAIL",
                    "IDA_FIRST_RES_FAIL",
                    "IDA_TOO_MUCH_WORK",
                ]
                .contains(name),
                "{name}"
            );
            assert!(*t >= 2.0 && *t < 3.5, "t = {t}");
            assert!(detail.contains("NaN"), "detail {detail:?}");
        }
        other => panic!("expected an IDA error, got {other:?}"),
    }
}

#[test]
fn fatal_residual_error_is_reported_as_callback_failure() {
    let (result, _ida) = run(Failure::FatalAfter(1.5), opts());
    match result.unwrap_err() {
        IdaError::CallbackFailed {
            callback,
            t,
            message,
        } => {
            assert_eq!(callback, "residual");
            assert!(t > 1.5 && t < 3.0, "t = {t}");
            assert_eq!(message, "material law undefined");
        }
        other => panic!("expected CallbackFailed, got {other:?}"),
    }
}

#[test]
fn recoverable_residual_error_is_retried_and_the_run_succeeds() {
    let (result, ida) = run(Failure::RecoverableOnceAfter(1.5), opts());
    result.unwrap();
    assert!(ida.problem().recovered);
    // IDA's retry costs a step failure but the answer is still right (rtol 1e-6, ~10x margin).
    let e = (-10.0f64).exp();
    assert!(
        (ida.y()[0] - e).abs() < 1e-5 * e + 1e-8,
        "y = {}",
        ida.y()[0]
    );
}

#[test]
fn panicking_jacobian_and_root_function_are_caught() {
    let (result, _) = run(Failure::JacobianPanicAfter(1.0), opts());
    match result.unwrap_err() {
        IdaError::CallbackPanicked { callback, .. } => assert_eq!(callback, "jacobian"),
        other => panic!("{other:?}"),
    }
    let (result, _) = run(Failure::RootPanicAfter(1.0), opts());
    match result.unwrap_err() {
        IdaError::CallbackPanicked { callback, t, .. } => {
            assert_eq!(callback, "roots");
            assert!(t > 1.0);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn out_of_band_jacobian_entry_is_a_clear_error() {
    let band = IdaOptions {
        linear_solver: solver_ffi::LinearSolverKind::Band { upper: 0, lower: 0 },
        ..opts()
    };
    let (result, _) = run(Failure::JacobianOutOfBand, band);
    let e = result.unwrap_err();
    match &e {
        IdaError::CallbackPanicked {
            callback, message, ..
        } => {
            assert_eq!(*callback, "jacobian");
            assert!(message.contains("outside the band"), "{message}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn too_much_work_carries_idas_own_message() {
    let (result, _) = run(
        Failure::None,
        IdaOptions {
            max_steps: Some(3),
            ..opts()
        },
    );
    let e = result.unwrap_err();
    println!("{e}");
    match &e {
        IdaError::Ida {
            name, code, detail, ..
        } => {
            assert_eq!(*name, "IDA_TOO_MUCH_WORK");
            assert_eq!(*code, -1);
            // IDA's message, captured by the error handler instead of printed on stderr.
            assert!(
                detail.contains("IDASolve") && detail.contains("mxstep"),
                "{detail}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_input_is_rejected_before_calling_ida() {
    let bad = |y0: &[f64], opts: IdaOptions| {
        let e = Ida::new(Faulty::new(Failure::None), 0.0, y0, &[0.0, 0.0], opts)
            .err()
            .expect("must fail");
        assert!(matches!(e, IdaError::BadInput(_)), "{e}");
    };
    bad(&[1.0], opts());
    bad(
        &[1.0, 1.0],
        IdaOptions {
            atol: Tolerance::Vector(vec![1e-8]),
            ..opts()
        },
    );
    bad(
        &[1.0, 1.0],
        IdaOptions {
            rtol: -1.0,
            ..opts()
        },
    );
    bad(
        &[1.0, 1.0],
        IdaOptions {
            suppress_algebraic_in_error_test: true,
            ..opts()
        },
    );
    bad(
        &[1.0, 1.0],
        IdaOptions {
            linear_solver: solver_ffi::LinearSolverKind::Band { upper: 2, lower: 0 },
            ..opts()
        },
    );
    // IDA's own checks: a negative maximum step is IDA_ILL_INPUT from IDASetMaxStep.
    let e = Ida::new(
        Faulty::new(Failure::None),
        0.0,
        &[1.0, 1.0],
        &[-1.0, -2.0],
        IdaOptions {
            max_step: Some(-1.0),
            ..opts()
        },
    )
    .err()
    .expect("must fail");
    match e {
        IdaError::Ida { call, name, .. } => {
            assert_eq!(call, "IDASetMaxStep");
            assert_eq!(name, "IDA_ILL_INPUT");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn many_solvers_are_created_and_dropped_cleanly() {
    // Exercises every Drop (IDA memory, linear solver, matrix, vectors, context) in both the
    // dense and band configurations, including after a failure.
    for k in 0..200 {
        let linear_solver = if k % 2 == 0 {
            solver_ffi::LinearSolverKind::Dense
        } else {
            solver_ffi::LinearSolverKind::Band { upper: 1, lower: 1 }
        };
        let failure = if k % 3 == 0 {
            Failure::PanicAfter(0.1)
        } else {
            Failure::None
        };
        let mut ida = Ida::new(
            Faulty::new(failure),
            0.0,
            &[1.0, 1.0],
            &[-1.0, -2.0],
            IdaOptions {
                linear_solver,
                ..opts()
            },
        )
        .unwrap();
        let _ = ida.solve_to(0.2);
    }
}
