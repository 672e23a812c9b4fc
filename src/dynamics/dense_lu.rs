//! faer's partial-pivoting LU as IDA's linear solver (through `solver_ffi::RustLinearSolver`),
//! for the dense Jacobians of nonlocal fluid models: SUNDIALS' own dense LU is an unblocked
//! triple loop, faer's is blocked (and parallel), several times faster at the sizes of the rod
//! DAE (a few hundred unknowns).
//!
//! The wall time of every setup (factorization) and solve is added to process-wide counters,
//! [`DenseLuTimes::total`], for the per-phase profile of `benches/fluid_dynamics.rs`.
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{MatMut, MatRef};
use solver_ffi::{CallbackError, RustLinearSolver};

static SETUP_NANOS: AtomicU64 = AtomicU64::new(0);
static SETUP_COUNT: AtomicU64 = AtomicU64::new(0);
static SOLVE_NANOS: AtomicU64 = AtomicU64::new(0);
static SOLVE_COUNT: AtomicU64 = AtomicU64::new(0);

/// Wall time of every [`FaerDenseLu`] in this process so far.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseLuTimes {
    /// Time in factorizations of the iteration matrix.
    pub setup: Duration,
    /// Number of factorizations.
    pub setups: u64,
    /// Time in solves.
    pub solve: Duration,
    /// Number of solves.
    pub solves: u64,
}

impl DenseLuTimes {
    /// The totals so far (process-wide).
    pub fn total() -> Self {
        DenseLuTimes {
            setup: Duration::from_nanos(SETUP_NANOS.load(Ordering::Relaxed)),
            setups: SETUP_COUNT.load(Ordering::Relaxed),
            solve: Duration::from_nanos(SOLVE_NANOS.load(Ordering::Relaxed)),
            solves: SOLVE_COUNT.load(Ordering::Relaxed),
        }
    }
}

/// Dense LU of the IDA iteration matrix with faer.
#[derive(Default)]
pub struct FaerDenseLu {
    lu: Option<PartialPivLu<f64>>,
}

impl RustLinearSolver for FaerDenseLu {
    fn setup(&mut self, n: usize, a: &[f64]) -> Result<(), CallbackError> {
        let start = Instant::now();
        self.lu = Some(MatRef::from_column_major_slice(a, n, n).partial_piv_lu());
        SETUP_NANOS.fetch_add(start.elapsed().as_nanos() as u64, Ordering::Relaxed);
        SETUP_COUNT.fetch_add(1, Ordering::Relaxed);
        Ok(())
    }

    fn solve(&mut self, x: &mut [f64]) -> Result<(), CallbackError> {
        let start = Instant::now();
        let lu = self
            .lu
            .as_ref()
            .ok_or_else(|| CallbackError::Fatal("faer LU: solve before setup".into()))?;
        let n = x.len();
        lu.solve_in_place(MatMut::from_column_major_slice_mut(x, n, 1));
        SOLVE_NANOS.fetch_add(start.elapsed().as_nanos() as u64, Ordering::Relaxed);
        SOLVE_COUNT.fetch_add(1, Ordering::Relaxed);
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
