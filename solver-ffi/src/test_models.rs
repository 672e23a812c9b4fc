//! Test models that carry their reference setup, shared by the tests and the benchmarks.
//!
//! [`Robertson`] is Robertson's chemical kinetics as the index-1 DAE of SUNDIALS' example
//! `idaRoberts_dns`:
//!
//! ```text
//! y1' = -0.04 y1 + 1e4 y2 y3
//! y2' =  0.04 y1 - 1e4 y2 y3 - 3e7 y2^2
//!   0 =  y1 + y2 + y3 - 1
//! ```
//!
//! with y(0) = (1, 0, 0), y'(0) = (-0.04, 0.04, 0), rtol = 1e-4, atol = (1e-8, 1e-6, 1e-6) and
//! the event functions g1 = y1 - 1e-4, g2 = y3 - 0.01. The residual keeps the operation order of
//! `resrob()` in idaRoberts_dns.c, so that IDA takes the very same steps as the C example.
use crate::{CallbackError, DaeProblem, JacobianMut};

/// Robertson's kinetics (idaRoberts_dns), with the analytic Jacobian and the two event
/// functions each switchable.
#[derive(Debug, Clone, Copy)]
pub struct Robertson {
    /// Provide the analytic Jacobian (otherwise IDA's difference quotients are used).
    pub analytic_jacobian: bool,
    /// Provide the example's two event functions.
    pub roots: bool,
}

impl Robertson {
    /// The example's relative tolerance.
    pub const RTOL: f64 = 1e-4;
    /// The example's absolute tolerances.
    pub const ATOL: [f64; 3] = [1e-8, 1e-6, 1e-6];
    /// Consistent initial state.
    pub const Y0: [f64; 3] = [1.0, 0.0, 0.0];
    /// Consistent initial derivatives.
    pub const YP0: [f64; 3] = [-0.04, 0.04, 0.0];

    /// The example as published: analytic Jacobian and both event functions.
    pub fn example() -> Self {
        Robertson {
            analytic_jacobian: true,
            roots: true,
        }
    }
}

impl DaeProblem for Robertson {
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
        r[0] = -0.04 * y[0] + 1.0e4 * y[1] * y[2];
        r[1] = -r[0] - 3.0e7 * y[1] * y[1] - yp[1];
        r[0] -= yp[0];
        r[2] = y[0] + y[1] + y[2] - 1.0;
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
        if !self.analytic_jacobian {
            return Ok(false);
        }
        jac.set(0, 0, -0.04 - cj);
        jac.set(1, 0, 0.04);
        jac.set(2, 0, 1.0);
        jac.set(0, 1, 1.0e4 * y[2]);
        jac.set(1, 1, -1.0e4 * y[2] - 6.0e7 * y[1] - cj);
        jac.set(2, 1, 1.0);
        jac.set(0, 2, 1.0e4 * y[1]);
        jac.set(1, 2, -1.0e4 * y[1]);
        jac.set(2, 2, 1.0);
        Ok(true)
    }
    fn num_roots(&self) -> usize {
        if self.roots {
            2
        } else {
            0
        }
    }
    fn roots(
        &mut self,
        _t: f64,
        y: &[f64],
        _yp: &[f64],
        g: &mut [f64],
    ) -> Result<(), CallbackError> {
        if self.roots {
            g[0] = y[0] - 1e-4;
            g[1] = y[2] - 0.01;
        }
        Ok(())
    }
}
