//! faer's partial-pivoting LU as IDA's linear solver (through `solver_ffi::RustLinearSolver`),
//! for the dense Jacobians of nonlocal fluid models: SUNDIALS' own dense LU is an unblocked
//! triple loop, faer's is blocked (and parallel), several times faster at the sizes of the rod
//! DAE (a few hundred unknowns).
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{MatMut, MatRef};
use solver_ffi::{CallbackError, RustLinearSolver};

/// Dense LU of the IDA iteration matrix with faer.
#[derive(Default)]
pub struct FaerDenseLu {
    lu: Option<PartialPivLu<f64>>,
}

impl RustLinearSolver for FaerDenseLu {
    fn setup(&mut self, n: usize, a: &[f64]) -> Result<(), CallbackError> {
        self.lu = Some(MatRef::from_column_major_slice(a, n, n).partial_piv_lu());
        Ok(())
    }

    fn solve(&mut self, x: &mut [f64]) -> Result<(), CallbackError> {
        let lu = self
            .lu
            .as_ref()
            .ok_or_else(|| CallbackError::Fatal("faer LU: solve before setup".into()))?;
        let n = x.len();
        lu.solve_in_place(MatMut::from_column_major_slice_mut(x, n, 1));
        if x.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            // A singular iteration matrix: IDA retries with a smaller step.
            Err(CallbackError::Recoverable(
                "faer LU: singular iteration matrix".into(),
            ))
        }
    }
}
