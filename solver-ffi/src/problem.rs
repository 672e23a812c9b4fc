//! The problem trait: a fully implicit DAE F(t, y, y') = 0, its optional analytic Jacobian and
//! optional event (root) functions.

use crate::error::CallbackError;
use crate::jacobian::JacobianMut;

/// A DAE F(t, y, y') = 0 of fixed size, integrated by [`crate::Ida`].
///
/// Callbacks run inside `catch_unwind`: a panic ends the IDA call with
/// [`crate::IdaError::CallbackPanicked`] instead of unwinding into C.
pub trait DaeProblem {
    /// Number of unknowns.
    fn size(&self) -> usize;

    /// r = F(t, y, y'). Non-finite entries written to `r` are treated as a recoverable error
    /// (IDA retries with a smaller step).
    fn residual(
        &mut self,
        t: f64,
        y: &[f64],
        yp: &[f64],
        r: &mut [f64],
    ) -> Result<(), CallbackError>;

    /// Optional analytic Jacobian J = dF/dy + cj dF/dy'. Return Ok(false) when not provided
    /// (the default); then IDA uses its difference-quotient Jacobian. `jac` is zero on entry.
    ///
    /// [`crate::Ida::new`] calls this once with a discarding sink (at t0, y0, y'0, cj = 1,
    /// r = 0) to learn whether it is provided; the answer must not change afterwards.
    fn jacobian(
        &mut self,
        _t: f64,
        _cj: f64,
        _y: &[f64],
        _yp: &[f64],
        _r: &[f64],
        _jac: &mut dyn JacobianMut,
    ) -> Result<bool, CallbackError> {
        Ok(false)
    }

    /// Number of event functions g_i(t, y, y').
    fn num_roots(&self) -> usize {
        0
    }

    /// g = g(t, y, y'), of length [`DaeProblem::num_roots`].
    fn roots(
        &mut self,
        _t: f64,
        _y: &[f64],
        _yp: &[f64],
        _g: &mut [f64],
    ) -> Result<(), CallbackError> {
        Ok(())
    }
}
