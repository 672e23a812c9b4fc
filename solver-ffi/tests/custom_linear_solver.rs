//! The linear-solver seam: faer's partial-pivoting LU plugged into IDA as a custom
//! SUNLinearSolver must reproduce SUNDIALS' own dense LU on Robertson's problem (analytic and
//! difference-quotient Jacobians), and its failures must surface as typed errors.

use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{MatMut, MatRef};
use solver_ffi::test_models::Robertson;
use solver_ffi::{
    CallbackError, Ida, IdaError, IdaOptions, LinearSolverKind, OutcomeKind, RustLinearSolver,
    Tolerance,
};
use std::cell::Cell;
use std::rc::Rc;

/// faer dense LU with partial pivoting; counts its setups and solves.
struct FaerLu {
    lu: Option<PartialPivLu<f64>>,
    setups: Rc<Cell<usize>>,
    solves: Rc<Cell<usize>>,
}

impl RustLinearSolver for FaerLu {
    fn setup(&mut self, n: usize, a: &[f64]) -> Result<(), CallbackError> {
        self.setups.set(self.setups.get() + 1);
        self.lu = Some(MatRef::from_column_major_slice(a, n, n).partial_piv_lu());
        Ok(())
    }
    fn solve(&mut self, x: &mut [f64]) -> Result<(), CallbackError> {
        self.solves.set(self.solves.get() + 1);
        let lu = self
            .lu
            .as_ref()
            .ok_or_else(|| CallbackError::Fatal("solve before setup".into()))?;
        let n = x.len();
        lu.solve_in_place(MatMut::from_column_major_slice_mut(x, n, 1));
        if x.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(CallbackError::Recoverable(
                "singular iteration matrix".into(),
            ))
        }
    }
}

fn robertson_outputs(
    analytic: bool,
    linear_solver: LinearSolverKind,
    outputs: usize,
) -> (Vec<[f64; 3]>, solver_ffi::IdaStats) {
    let opts = IdaOptions {
        rtol: 1e-4,
        atol: Tolerance::Vector(vec![1e-8, 1e-6, 1e-6]),
        linear_solver,
        ..IdaOptions::default()
    };
    let mut ida = Ida::new(
        Robertson {
            analytic_jacobian: analytic,
            roots: false,
        },
        0.0,
        &[1.0, 0.0, 0.0],
        &[-0.04, 0.04, 0.0],
        opts,
    )
    .unwrap();
    let mut out = Vec::new();
    let mut t = 0.4;
    for _ in 0..outputs {
        assert_eq!(ida.solve_to(t).unwrap().kind, OutcomeKind::Reached);
        let y = ida.y();
        out.push([y[0], y[1], y[2]]);
        t *= 10.0;
    }
    (out, ida.stats())
}

fn faer_lu() -> (LinearSolverKind, Rc<Cell<usize>>, Rc<Cell<usize>>) {
    let (setups, solves) = (Rc::new(Cell::new(0)), Rc::new(Cell::new(0)));
    let kind = LinearSolverKind::Custom(Box::new(FaerLu {
        lu: None,
        setups: setups.clone(),
        solves: solves.clone(),
    }));
    (kind, setups, solves)
}

#[test]
fn faer_lu_reproduces_sundials_dense_lu() {
    for analytic in [true, false] {
        // With IDA's difference-quotient Jacobian, SUNDIALS' own dense solver gives up on
        // this problem with IDA_TOO_MUCH_WORK near t = 3e6 (500 steps); compare up to 4e5.
        let outputs = if analytic { 12 } else { 7 };
        let (reference, st_ref) = robertson_outputs(analytic, LinearSolverKind::Dense, outputs);
        let (kind, setups, solves) = faer_lu();
        let (custom, st) = robertson_outputs(analytic, kind, outputs);
        println!("analytic {analytic}: SUNDIALS dense {st_ref:?}\n  faer custom {st:?}");
        // Every linear setup and Newton iteration went through the Rust solver.
        assert_eq!(setups.get() as i64, st.linear_setups);
        assert!(solves.get() as i64 >= st.nonlinear_iters);
        // Both are LU with partial pivoting on the same matrices, so they differ only by
        // round-off in the factorization (~1e-16 relative on this 3 x 3 system), which IDA's
        // adaptive step selection may amplify but not beyond the local error tolerance:
        // agreement within rtol |y| + atol_i.
        let atol = [1e-8, 1e-6, 1e-6];
        let mut worst: f64 = 0.0;
        for (a, b) in reference.iter().zip(&custom) {
            for i in 0..3 {
                let d = (a[i] - b[i]).abs();
                worst = worst.max(d / (1e-4 * a[i].abs() + atol[i]));
                assert!(d <= 1e-4 * a[i].abs() + atol[i], "{a:?} vs {b:?}");
            }
        }
        println!("  max difference / tolerance = {worst:.2e}");
    }
}

/// A solver that panics or fails on demand.
struct Broken {
    panic: bool,
}

impl RustLinearSolver for Broken {
    fn setup(&mut self, _n: usize, _a: &[f64]) -> Result<(), CallbackError> {
        if self.panic {
            panic!("factorization exploded on purpose");
        }
        Err(CallbackError::Fatal(
            "out of memory in the factorization".into(),
        ))
    }
    fn solve(&mut self, _x: &mut [f64]) -> Result<(), CallbackError> {
        Ok(())
    }
}

#[test]
fn custom_solver_failures_are_typed_errors() {
    for panic in [true, false] {
        let opts = IdaOptions {
            linear_solver: LinearSolverKind::Custom(Box::new(Broken { panic })),
            ..IdaOptions::default()
        };
        let mut ida = Ida::new(
            Robertson {
                analytic_jacobian: true,
                roots: false,
            },
            0.0,
            &[1.0, 0.0, 0.0],
            &[-0.04, 0.04, 0.0],
            opts,
        )
        .unwrap();
        let e = ida.solve_to(1.0).unwrap_err();
        println!("{e}");
        match (panic, &e) {
            (
                true,
                IdaError::CallbackPanicked {
                    callback, message, ..
                },
            ) => {
                assert_eq!(*callback, "linear solver setup");
                assert!(message.contains("on purpose"));
            }
            (
                false,
                IdaError::CallbackFailed {
                    callback, message, ..
                },
            ) => {
                assert_eq!(*callback, "linear solver setup");
                assert!(message.contains("out of memory"));
            }
            _ => panic!("unexpected {e:?}"),
        }
    }
}
