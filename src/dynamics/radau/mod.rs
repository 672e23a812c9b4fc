//! Radau IIA (3 stages, order 5) for the fully implicit DAE F(t, y, y') = 0 of a
//! [`solver_ffi::DaeProblem`]: the method of Hairer & Wanner's RADAU5 (*Solving Ordinary
//! Differential Equations II*, 2nd ed., Sec. IV.8) written for F(t, y, y') instead of
//! M y' = f(t, y). An L-stable alternative to IDA's BDF for the lightly damped inertial runs,
//! where BDF3..5 are not A-stable and BDF2 is only second order.
//!
//! # Stages
//! With Z_i = Y_i - y_n and W = A^-1 ([`tableau`]), a step of size h solves
//!
//! ```text
//!   F(t_n + c_i h,  y_n + Z_i,  (1/h) sum_j w_ij Z_j) = 0,      i = 1, 2, 3
//! ```
//!
//! and y_{n+1} = y_n + Z_3, y'_{n+1} = Y'_3 (c_3 = 1: stiffly accurate).
//!
//! # Simplified Newton
//! With J_y = dF/dy and J_y' = dF/dy' at (t_n, y_n, y'_n) (the problem's Jacobian
//! J(cj) = J_y + cj J_y' at cj = 0 and 1), the Newton matrix I x J_y + (W/h) x J_y' is
//! decoupled by Z = (T x I) V, T^-1 W T = [[gamma, 0, 0], [0, alpha, -beta], [0, beta, alpha]]:
//!
//! ```text
//!   (gamma/h J_y' + J_y) dV_1 = -G_1
//!   ((alpha + i beta)/h J_y' + J_y) (dV_2 + i dV_3) = -(G_2 + i G_3),   G = (T^-1 x I) F(stages)
//! ```
//!
//! one real and one complex band LU ([`linear`]); with [`RadauOptions::condensation`] (the
//! unsteady fluid's memory states) both are Schur complements on the rod's own band
//! ([`crate::dynamics::condensed_solve`]). The iteration stops when
//! theta/(1 - theta) |dV| <= kappa (RADAU5's FNEWT, theta the observed contraction), is
//! abandoned (step halved) when theta >= 0.99 or after `max_newton` iterations, and the step
//! shrunk early when, from the fifth iteration on, the predicted final error will not meet
//! kappa in time (RADAU5 predicts from the second; see `step::SLOW_TEST_FROM`).
//!
//! # Error estimate and step control
//! RADAU5's embedded estimate, for F(t, y, y') = M y' - f(t, y) exactly RADAU5's:
//!
//! ```text
//!   err = (gamma/h J_y' + J_y)^-1 J_y' (y'_n + (1/h) sum_i d_i Z_i)
//! ```
//!
//! (a second, filtered estimate with the residual at y_n + err replacing the linearization
//! after a rejection or on the first step), measured in the weighted RMS norm with weights
//! atol_i + rtol |y_n,i| over the unknowns the options name (all, or the differential ones as
//! IDA's suppressed algebraic error test). Tolerances are transformed as in RADAU5:
//! rtol' = 0.1 rtol^(2/3), atol' = atol rtol'/rtol. The new step h_new = h / quot,
//! quot = clamp(err^(1/4) / fac, 1/8, 5), fac = min(0.9, 0.9 (1 + 2 nit)/(newt + 2 nit)),
//! with Gustafsson's predictive controller after accepted steps. The Jacobian is re-evaluated
//! after a step unless the Newton contraction was at most `jacobian_reuse` (RADAU5's THET);
//! with the Jacobian kept, the step and its factorizations are kept when the new step would
//! differ by a factor in `keep_step` ([1, 1.2]; RADAU5's QUOT1, QUOT2), and refactorized at the
//! new step otherwise. After a Newton failure the Jacobian is re-evaluated (unless it belongs to
//! the step's start already); after a rejection by the error test it is kept when Newton
//! contracted at most `jacobian_reuse` (RADAU5 re-evaluates it after every rejection).
//!
//! # Dense output
//! The collocation polynomial ([`collocation`]) gives y and y' at output times inside the last
//! step: [`Radau::solve_to`] steps past the output time and interpolates, as IDA does.
use solver_ffi::{CallbackError, DaeProblem};

use crate::dynamics::condensed_solve::Condensation;

pub mod collocation;
pub mod complex_band;
pub mod linear;
pub(crate) mod step;
pub mod tableau;
#[cfg(test)]
mod tests;

use collocation::Collocation;
use linear::{BandMatrix, NonZeros, StageSystems};
use tableau::Tableau;

/// Options of a Radau integration.
#[derive(Debug, Clone)]
pub struct RadauOptions {
    /// Relative tolerance (before RADAU5's transformation, see the module doc).
    pub rtol: f64,
    /// Absolute tolerance per unknown.
    pub atol: Vec<f64>,
    /// (upper, lower) half-bandwidths of the Jacobian; None: dense.
    pub bandwidths: Option<(usize, usize)>,
    /// Unknowns in the error estimate's norm (None: all).
    pub error_test: Option<Vec<bool>>,
    /// Most accepted plus rejected steps per [`Radau::solve_to`].
    pub max_steps: u64,
    /// First step size (None: 1e-6 of the first output interval, as RADAU5's 1e-6).
    pub initial_step: Option<f64>,
    /// Newton contraction up to which the Jacobian is kept for the next step, and for the
    /// retry after a rejection by the error test (RADAU5's THET, 0.001 by default: re-evaluate
    /// after almost every step; Hairer suggests 0.1 where a Jacobian is costly; negative:
    /// re-evaluate after every step).
    pub jacobian_reuse: f64,
    /// Newton's stopping tolerance kappa on theta/(1 - theta) |dV| in the weighted RMS norm
    /// (RADAU5's FNEWT; None: RADAU5's max(10 eps / rtol', min(0.03, sqrt(rtol'))) with the
    /// transformed rtol', 3.2e-3 at rtol 1e-6; Hairer & Wanner IV.8 advise kappa between 0.01
    /// and 0.1).
    pub newton_tolerance: Option<f64>,
    /// Most Newton iterations per step (RADAU5's NIT, 7).
    pub max_newton: usize,
    /// With the Jacobian kept, a new step size h_new with h_new / h in this range is not taken:
    /// the step and its factorizations stay (RADAU5's QUOT1, QUOT2: 1 and 1.2; for large
    /// systems Hairer suggests 0.99 and 2).
    pub keep_step: (f64, f64),
    /// Unknowns eliminated from both stage systems before their band LUs (the unsteady fluid's
    /// memory states, [`crate::dynamics::condensed_solve`]); None: the whole band is factorized.
    pub condensation: Option<Condensation>,
}

impl RadauOptions {
    /// RADAU5's defaults with the given tolerances.
    pub fn new(rtol: f64, atol: Vec<f64>) -> RadauOptions {
        RadauOptions {
            rtol,
            atol,
            bandwidths: None,
            error_test: None,
            max_steps: 500_000,
            initial_step: None,
            jacobian_reuse: 0.001,
            newton_tolerance: None,
            max_newton: 7,
            keep_step: (1.0, 1.2),
            condensation: None,
        }
    }
}

/// Why a Radau integration stopped.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum RadauError {
    #[error("Radau option `{option}`: {reason}")]
    BadOption {
        option: &'static str,
        reason: String,
    },
    #[error("the problem's {callback} failed at t = {t:.6e} s: {message}")]
    Callback {
        t: f64,
        callback: &'static str,
        message: String,
    },
    #[error("step size {h:.3e} s at t = {t:.6e} s below round-off ({cause})")]
    StepTooSmall { t: f64, h: f64, cause: String },
    #[error("{max} steps before reaching t = {t_out:.6e} s (at t = {t:.6e} s)")]
    TooManySteps { t: f64, t_out: f64, max: u64 },
    #[error("output time {t_out:.6e} s is before the start of the last step ({t:.6e} s)")]
    OutputBehind { t: f64, t_out: f64 },
}

/// Counts of a Radau integration.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RadauStats {
    /// Accepted steps.
    pub steps: u64,
    /// Steps rejected by the error test.
    pub error_test_failures: u64,
    /// Steps abandoned by the Newton iteration (divergent, too slow, a recoverable residual
    /// failure or a singular stage system).
    pub newton_failures: u64,
    pub newton_iterations: u64,
    /// Jacobian evaluations (each two calls of the problem's Jacobian, cj = 0 and 1).
    pub jacobian_evals: u64,
    /// Factorizations of the pair of stage systems.
    pub factorizations: u64,
    /// Residual evaluations (3 per Newton iteration, and those of the error estimate).
    pub residual_evals: u64,
    /// The last accepted step size, s.
    pub last_step: f64,
}

/// RADAU5's state between steps: controller memory and Jacobian reuse flags.
#[derive(Debug, Clone, Default)]
struct Control {
    /// No step accepted yet.
    first: bool,
    /// The last attempt was rejected.
    rejected: bool,
    /// Gustafsson's memory: the last accepted step and its error.
    accepted: Option<(f64, f64)>,
    /// The Jacobian was evaluated at the current (t_n, y_n).
    jacobian_fresh: bool,
    /// The Jacobian must be evaluated before the next factorization.
    jacobian_stale: bool,
    /// Newton's last contraction estimate, and FACCON.
    theta: f64,
    faccon: f64,
    /// Consecutive singular stage systems.
    singular: u32,
}

/// A Radau IIA integration of a DAE problem.
pub struct Radau<P: DaeProblem> {
    problem: P,
    tab: Tableau,
    n: usize,
    /// Transformed tolerances (module doc) and the Newton tolerance kappa.
    rtol: f64,
    atol: Vec<f64>,
    newton_tol: f64,
    opts: RadauOptions,
    /// The accepted state.
    t: f64,
    y: Vec<f64>,
    yp: Vec<f64>,
    /// The step size of the next attempt (None: not chosen yet).
    h: Option<f64>,
    jy: BandMatrix,
    jyp: BandMatrix,
    /// J_y''s non-zeros, for the error estimate's product.
    jyp_nonzeros: NonZeros,
    systems: StageSystems,
    /// Stage increments Z_i.
    z: [Vec<f64>; 3],
    /// The last accepted step's polynomial (None before the first step).
    dense: Option<Collocation>,
    control: Control,
    /// The state at the last output time.
    out: (f64, Vec<f64>, Vec<f64>),
    stats: RadauStats,
    /// Work vectors of a step ([`step::StepBuffers`]).
    buffers: step::StepBuffers,
}

impl<P: DaeProblem> Radau<P> {
    /// Starts at (t0, y0, y'0), which must be consistent (F(t0, y0, y'0) = 0).
    pub fn new(
        problem: P,
        t0: f64,
        y0: &[f64],
        yp0: &[f64],
        opts: RadauOptions,
    ) -> Result<Radau<P>, RadauError> {
        let n = problem.size();
        check_options(n, y0, yp0, &opts)?;
        let (upper, lower) = opts
            .bandwidths
            .map_or((n.saturating_sub(1), n.saturating_sub(1)), |(u, l)| {
                (u.min(n - 1), l.min(n - 1))
            });
        let rtol = 0.1 * opts.rtol.powf(2.0 / 3.0);
        let atol = opts.atol.iter().map(|a| a * rtol / opts.rtol).collect();
        let newton_tol = opts
            .newton_tolerance
            .unwrap_or_else(|| (10.0 * f64::EPSILON / rtol).max(0.03f64.min(rtol.sqrt())));
        let systems = StageSystems::new(opts.condensation.clone());
        Ok(Radau {
            problem,
            tab: Tableau::radau_iia_3(),
            n,
            rtol,
            atol,
            newton_tol,
            h: opts.initial_step,
            opts,
            t: t0,
            y: y0.to_vec(),
            yp: yp0.to_vec(),
            jy: BandMatrix::zeros(n, upper, lower),
            jyp: BandMatrix::zeros(n, upper, lower),
            jyp_nonzeros: NonZeros::default(),
            systems,
            z: std::array::from_fn(|_| vec![0.0; n]),
            dense: None,
            control: Control {
                first: true,
                jacobian_stale: true,
                faccon: 1.0,
                ..Control::default()
            },
            out: (t0, y0.to_vec(), yp0.to_vec()),
            stats: RadauStats::default(),
            buffers: step::StepBuffers::new(n),
        })
    }

    /// Continues from the consistent state (t0, y0, y'0) instead of the integrated one (a
    /// replaced state): the step history and the counts start afresh, the options are kept.
    pub fn restart(&mut self, t0: f64, y0: &[f64], yp0: &[f64]) -> Result<(), RadauError> {
        check_options(self.n, y0, yp0, &self.opts)?;
        self.t = t0;
        self.y.copy_from_slice(y0);
        self.yp.copy_from_slice(yp0);
        self.h = self.opts.initial_step;
        self.dense = None;
        self.z.iter_mut().for_each(|z| z.fill(0.0));
        self.control = Control {
            first: true,
            jacobian_stale: true,
            faccon: 1.0,
            ..Control::default()
        };
        self.out = (t0, y0.to_vec(), yp0.to_vec());
        self.stats = RadauStats::default();
        Ok(())
    }

    /// Integrates past `t_out` and interpolates y, y' there ([`Radau::y`], [`Radau::yp`]).
    pub fn solve_to(&mut self, t_out: f64) -> Result<(), RadauError> {
        let behind = self.dense.as_ref().map_or(self.t, Collocation::t0);
        if !t_out.is_finite() || t_out < behind {
            return Err(RadauError::OutputBehind { t: behind, t_out });
        }
        if self.h.is_none() {
            self.h = Some(1e-6 * (t_out - self.t).max(f64::MIN_POSITIVE));
        }
        let mut taken = 0u64;
        while self.t < t_out {
            if taken >= self.opts.max_steps {
                return Err(RadauError::TooManySteps {
                    t: self.t,
                    t_out,
                    max: self.opts.max_steps,
                });
            }
            taken += self.step()?;
        }
        let (t, y, yp) = &mut self.out;
        *t = t_out;
        match &self.dense {
            Some(poly) if t_out < self.t => poly.eval(t_out, y, yp),
            _ => {
                y.copy_from_slice(&self.y);
                yp.copy_from_slice(&self.yp);
            }
        }
        Ok(())
    }

    /// Time of the last output.
    pub fn t(&self) -> f64 {
        self.out.0
    }
    /// y at the last output time.
    pub fn y(&self) -> &[f64] {
        &self.out.1
    }
    /// y' at the last output time.
    pub fn yp(&self) -> &[f64] {
        &self.out.2
    }
    pub fn stats(&self) -> RadauStats {
        self.stats
    }
    pub fn problem(&self) -> &P {
        &self.problem
    }
    pub fn problem_mut(&mut self) -> &mut P {
        &mut self.problem
    }

    /// The residual into `r`; a recoverable failure is Ok(false).
    fn residual(
        &mut self,
        t: f64,
        y: &[f64],
        yp: &[f64],
        r: &mut [f64],
    ) -> Result<bool, RadauError> {
        self.stats.residual_evals += 1;
        match self.problem.residual(t, y, yp, r) {
            Ok(()) if r.iter().all(|v| v.is_finite()) => Ok(true),
            Ok(()) | Err(CallbackError::Recoverable(_)) => Ok(false),
            Err(CallbackError::Fatal(message)) => Err(RadauError::Callback {
                t,
                callback: "residual",
                message,
            }),
        }
    }

    /// J_y and J_y' at the accepted state.
    fn evaluate_jacobian(&mut self) -> Result<(), RadauError> {
        self.stats.jacobian_evals += 1;
        let r = &self.buffers.zero_residual;
        let fail = |t: f64, e: CallbackError| RadauError::Callback {
            t,
            callback: "jacobian",
            message: match e {
                CallbackError::Recoverable(m) | CallbackError::Fatal(m) => m,
            },
        };
        self.jy.clear();
        self.jyp.clear();
        let (t, y, yp) = (self.t, &self.y, &self.yp);
        let given = self
            .problem
            .jacobian(t, 0.0, y, yp, r, &mut self.jy)
            .map_err(|e| fail(t, e))?;
        if !given {
            return Err(RadauError::BadOption {
                option: "jacobian",
                reason: "the problem provides no analytic Jacobian (Radau needs one)".into(),
            });
        }
        self.problem
            .jacobian(t, 1.0, y, yp, r, &mut self.jyp)
            .map_err(|e| fail(t, e))?;
        self.jyp.subtract(&self.jy);
        self.jyp_nonzeros.gather(&self.jyp);
        self.control.jacobian_fresh = true;
        self.control.jacobian_stale = false;
        self.systems.h = None;
        Ok(())
    }

    /// The weights atol_i + rtol |y_i| of the accepted state into `scale`.
    fn scale_into(&self, scale: &mut [f64]) {
        for ((s, a), y) in scale.iter_mut().zip(&self.atol).zip(&self.y) {
            *s = a + self.rtol * y.abs();
        }
    }
}

/// Refuses options that do not fit the problem.
fn check_options(n: usize, y0: &[f64], yp0: &[f64], opts: &RadauOptions) -> Result<(), RadauError> {
    let bad = |option, reason: String| Err(RadauError::BadOption { option, reason });
    if n == 0 || y0.len() != n || yp0.len() != n {
        return bad(
            "y0",
            format!(
                "need {n} > 0 initial values and derivatives, got {} and {}",
                y0.len(),
                yp0.len()
            ),
        );
    }
    if !(opts.rtol > 0.0 && opts.rtol < 1.0) {
        return bad("rtol", format!("{} is not in (0, 1)", opts.rtol));
    }
    if opts.atol.len() != n || opts.atol.iter().any(|a| !(*a > 0.0 && a.is_finite())) {
        return bad("atol", format!("need {n} positive finite entries"));
    }
    if opts
        .error_test
        .as_ref()
        .is_some_and(|m| m.len() != n || !m.contains(&true))
    {
        return bad("error_test", format!("need {n} flags, at least one set"));
    }
    if opts
        .newton_tolerance
        .is_some_and(|kappa| !(kappa > 0.0 && kappa < 1.0))
    {
        return bad(
            "newton_tolerance",
            format!("{:?} is not in (0, 1)", opts.newton_tolerance),
        );
    }
    if let Some(c) = &opts.condensation {
        if c.size() != n {
            return bad(
                "condensation",
                format!("built for {} unknowns, the problem has {n}", c.size()),
            );
        }
    }
    if opts.max_newton < 2
        || opts
            .initial_step
            .is_some_and(|h| !(h > 0.0 && h.is_finite()))
    {
        return bad(
            "max_newton / initial_step",
            "need >= 2 iterations and a positive first step".into(),
        );
    }
    Ok(())
}
