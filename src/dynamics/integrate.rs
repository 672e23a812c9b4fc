//! Integration of the rod DAE with SUNDIALS IDA (variable-order BDF) through `solver-ffi`:
//! consistent initial conditions (IDACalcIC, given r_0 and theta compute everything else), banded
//! analytic Jacobian, frames stored at fixed intervals, interrupt polling and progress on stderr.
use std::time::Instant;

use solver_ffi::{
    CallbackError, DaeProblem, IcMode, Ida, IdaError, IdaOptions, IdaStats, JacobianMut,
    LinearSolverKind, Tolerance,
};

use crate::dynamics::rod::RodModel;

/// The rod model as an IDA problem.
pub struct RodProblem {
    pub model: RodModel,
}

impl DaeProblem for RodProblem {
    fn size(&self) -> usize {
        self.model.size()
    }

    fn residual(
        &mut self,
        t: f64,
        y: &[f64],
        yp: &[f64],
        r: &mut [f64],
    ) -> Result<(), CallbackError> {
        self.model.residual(t, y, yp, r);
        if let Some(e) = self.model.take_term_error() {
            return Err(if e.recoverable {
                CallbackError::Recoverable(e.to_string())
            } else {
                CallbackError::Fatal(e.to_string())
            });
        }
        if r.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(CallbackError::Recoverable(format!(
                "non-finite residual at t = {t:e} s"
            )))
        }
    }

    fn jacobian(
        &mut self,
        t: f64,
        cj: f64,
        y: &[f64],
        yp: &[f64],
        _r: &[f64],
        jac: &mut dyn JacobianMut,
    ) -> Result<bool, CallbackError> {
        self.model
            .jacobian(t, cj, y, yp, &mut |row, col, v| jac.add(row, col, v));
        Ok(true)
    }
}

/// A stored snapshot of the rod.
#[derive(Debug, Clone)]
pub struct FrameRecord {
    pub time: f64,
    /// Field [Bx, Bz], T.
    pub field: [f64; 2],
    pub x: Vec<f64>,
    pub z: Vec<f64>,
    pub vx: Vec<f64>,
    pub vz: Vec<f64>,
    /// Segment tangent angles (continuous in time, not wrapped).
    pub theta: Vec<f64>,
    /// Force the sheet exerts on a fixed frame, N.
    pub frame_force: Option<[f64; 2]>,
    /// Time integral of `frame_force` since the previous frame, N s (None at t = 0 and without
    /// a held frame): trapezoidal over [`THRUST_SUBSAMPLES`] points per frame interval read from
    /// IDA's interpolant, so that the mean thrust is not aliased by sharp force peaks between
    /// frames (the buckled sheet's snap between its convex and concave shapes).
    pub frame_impulse: Option<[f64; 2]>,
}

/// Sub-samples per frame interval for the frame impulse. With 10 frames per period the mean of
/// the frames alone was 7.5 % low on the under-water swimmer (3.358e-9 against 3.6305e-9 N);
/// 16 sub-samples (160 per period) agree with 200 frames per period to 1e-4.
pub const THRUST_SUBSAMPLES: usize = 16;

/// Tolerances and output times of a run.
#[derive(Debug, Clone)]
pub struct IntegrationSettings {
    pub rtol: f64,
    /// Absolute tolerance on positions, m; scaled for the other unknowns (see [`atol_vector`]).
    pub atol: f64,
    /// End time, s (absolute: a run started at t0 integrates over t0..t_end).
    pub t_end: f64,
    /// Time between stored frames, s.
    pub frame_interval: f64,
    /// Time scale used to scale velocity and force tolerances (the field period), s.
    pub time_scale: f64,
    pub max_steps: Option<i64>,
    /// Show progress on stderr once the run has lasted a second.
    pub progress: bool,
}

/// Why a dynamics run stopped early.
#[derive(thiserror::Error, Debug)]
pub enum DynamicsError {
    #[error("IDA failed at t = {t:.6e} s of the dynamics run")]
    Ida {
        t: f64,
        #[source]
        source: IdaError,
    },
    #[error("interrupted at t = {t:.6e} s")]
    Interrupted { t: f64 },
    #[error("dynamics setup: {0}")]
    Setup(String),
    #[error("{0}")]
    Term(#[from] crate::dynamics::terms::TermError),
    #[error("frame output at t = {t:.6e} s failed: {message}")]
    Output { t: f64, message: String },
}

/// What a finished integration returns.
#[derive(Debug, Clone)]
pub struct IntegrationReport {
    pub stats: IdaStats,
    pub wall_s: f64,
    pub warnings: Vec<String>,
}

/// Per-unknown absolute tolerances: `atol` (m) for positions, atol/L for angles, atol/T_s for
/// velocities, atol/T_s^2 for accelerations, atol/(L T_s) for angular rates, (atol/L) EI/L^2
/// for forces (EI/L^2 is the rod's natural force scale) and that over L for the memory states
/// of the unsteady fluid (loads per length).
pub fn atol_vector(model: &RodModel, atol: f64, time_scale: f64) -> Vec<f64> {
    let l = model.layout;
    let len = model.length;
    let force = atol / len * model.ei / (len * len);
    let mut a = vec![force; model.size()];
    for k in 0..=l.segments {
        a[l.x(k)] = atol;
        a[l.z(k)] = atol;
        a[l.vx(k)] = atol / time_scale;
        a[l.vz(k)] = atol / time_scale;
    }
    for j in 0..l.segments {
        a[l.theta(j)] = atol / len;
    }
    if l.inertia {
        for k in 0..=l.segments {
            a[l.ax(k)] = atol / (time_scale * time_scale);
            a[l.ax(k) + 1] = atol / (time_scale * time_scale);
        }
        for j in 0..l.segments {
            a[l.omega(j)] = atol / (len * time_scale);
        }
    }
    // Memory states of the unsteady fluid are loads per length.
    for k in 0..=l.segments {
        for i in 0..l.memory {
            a[l.memory(k, i)] = force / len;
        }
    }
    a
}

fn snapshot(model: &mut RodModel, t: f64, y: &[f64], yp: &[f64], field: [f64; 2]) -> FrameRecord {
    let frame_force = model.frame_force(y);
    let st = model.unpack(y, yp);
    FrameRecord {
        time: t,
        field,
        x: st.x.clone(),
        z: st.z.clone(),
        vx: st.vx.clone(),
        vz: st.vz.clone(),
        theta: st.theta.clone(),
        frame_force,
        frame_impulse: None,
    }
}

/// Integrates `model` from the shape (`origin`, `theta0`) at time `t0` to `settings.t_end`
/// (an absolute time, > t0), calling `on_frame` at t0 and at t0 + k `frame_interval`. A fresh run
/// starts at t0 = 0; a restart (`magsheet run --restart`) at the time of the frame it continues,
/// so the field program keeps its phase. `field` gives the field stored with each frame;
/// `interrupted` is polled between output times.
#[allow(clippy::too_many_arguments)]
pub fn integrate(
    model: RodModel,
    t0: f64,
    origin: [f64; 2],
    theta0: &[f64],
    settings: &IntegrationSettings,
    field: &dyn Fn(f64) -> [f64; 2],
    interrupted: &dyn Fn() -> bool,
    on_frame: &mut dyn FnMut(&FrameRecord) -> Result<(), DynamicsError>,
) -> Result<IntegrationReport, DynamicsError> {
    let start = Instant::now();
    let mut model = model;
    if theta0.len() != model.segments() {
        return Err(DynamicsError::Setup(format!(
            "initial shape has {} angles, the model {} segments",
            theta0.len(),
            model.segments()
        )));
    }
    if !(settings.frame_interval > 0.0 && settings.t_end > t0 && t0.is_finite()) {
        return Err(DynamicsError::Setup(format!(
            "need an end time after the start and a positive frame interval (t0 = {t0}, \
             t_end = {}, interval = {})",
            settings.t_end, settings.frame_interval
        )));
    }
    let (upper, lower) = model.bandwidths();
    let guess = model.state_from_angles(origin, theta0);
    let ic = model.consistent_initial_conditions(t0, &guess);
    if let Some(e) = model.take_term_error() {
        return Err(e.into());
    }
    let (y0, yp0) = ic.ok_or_else(|| {
        DynamicsError::Setup("consistent initial conditions: singular system".into())
    })?;
    // A nonlocal fluid couples every node to every other, and a free frame couples both ends
    // (its force balance holds R_0 and R_N): then the Jacobian is dense and faer factorizes it
    // (crate::dynamics::dense_lu, blocked LU: faster than SUNDIALS' unblocked dense LU).
    let linear_solver = if !model.is_banded() || upper + lower + 1 >= model.size() / 2 {
        LinearSolverKind::Custom(Box::new(crate::dynamics::dense_lu::FaerDenseLu::default()))
    } else {
        LinearSolverKind::Band { upper, lower }
    };
    let opts = IdaOptions {
        rtol: settings.rtol,
        atol: Tolerance::Vector(atol_vector(&model, settings.atol, settings.time_scale)),
        linear_solver,
        max_steps: settings.max_steps.or(Some(100_000)),
        differential: Some(model.layout.differential()),
        // The algebraic unknowns (velocities, internal forces) are functions of the differential
        // state and of theta': leaving them out of the local error test keeps BDF from treating
        // the O(h) noise of the derivative estimate as an error (they stay accurate because the
        // differential unknowns are).
        suppress_algebraic_in_error_test: true,
        ..IdaOptions::default()
    };
    let ida_err = |t: f64| move |source: IdaError| DynamicsError::Ida { t, source };
    let mut ida = Ida::new(RodProblem { model }, t0, &y0, &yp0, opts).map_err(ida_err(t0))?;
    let first = t0 + settings.frame_interval.min(settings.t_end - t0);
    // IDACalcIC polishes the (already consistent) start; when its damped Newton gives up on the
    // badly scaled unknowns, the direct solve above stands and the run says so.
    let mut ic_warnings = Vec::new();
    if let Err(e) = ida.calc_ic(IcMode::AlgebraicAndDerivatives, first) {
        ic_warnings.push(format!(
            "IDACalcIC did not converge ({e}); using the directly solved consistent initial conditions"
        ));
        ida.reinit(t0, &y0, &yp0).map_err(ida_err(t0))?;
    }
    let frames = ((settings.t_end - t0) / settings.frame_interval).round() as usize;
    let (y, yp) = (ida.y().to_vec(), ida.yp().to_vec());
    let rec = snapshot(&mut ida.problem_mut().model, t0, &y, &yp, field(t0));
    let mut prev_force = rec.frame_force;
    on_frame(&rec)?;
    let mut last_progress = Instant::now();
    for i in 1..=frames {
        if interrupted() {
            return Err(DynamicsError::Interrupted { t: ida.t() });
        }
        let t_out = t0 + i as f64 * settings.frame_interval;
        let t_prev = t_out - settings.frame_interval;
        let subsamples = if prev_force.is_some() {
            THRUST_SUBSAMPLES
        } else {
            1
        };
        let mut impulse = [0.0, 0.0];
        for q in 1..=subsamples {
            let t_q = if q == subsamples {
                t_out
            } else {
                t_prev + settings.frame_interval * q as f64 / subsamples as f64
            };
            let t_now = ida.t();
            ida.solve_to(t_q).map_err(|source| DynamicsError::Ida {
                t: match &source {
                    IdaError::Ida { t, .. } => *t,
                    _ => t_now,
                },
                source,
            })?;
            if let Some(f0) = prev_force {
                let f1 = ida.problem().model.frame_force(ida.y()).unwrap_or(f0);
                let dt = settings.frame_interval / subsamples as f64;
                impulse[0] += 0.5 * dt * (f0[0] + f1[0]);
                impulse[1] += 0.5 * dt * (f0[1] + f1[1]);
                prev_force = Some(f1);
            }
        }
        let (y, yp) = (ida.y().to_vec(), ida.yp().to_vec());
        let mut rec = snapshot(&mut ida.problem_mut().model, t_out, &y, &yp, field(t_out));
        if prev_force.is_some() {
            rec.frame_impulse = Some(impulse);
        }
        on_frame(&rec)?;
        if settings.progress
            && start.elapsed().as_secs_f64() > 1.0
            && last_progress.elapsed().as_secs_f64() > 0.5
        {
            last_progress = Instant::now();
            eprint!(
                "\r  t = {:.4e} s of {:.4e} s ({:.0}%)  ",
                t_out,
                settings.t_end,
                100.0 * (t_out - t0) / (settings.t_end - t0)
            );
        }
    }
    if settings.progress && start.elapsed().as_secs_f64() > 1.0 {
        eprintln!();
    }
    Ok(IntegrationReport {
        stats: ida.stats(),
        wall_s: start.elapsed().as_secs_f64(),
        warnings: ic_warnings
            .into_iter()
            .chain(ida.warnings().iter().cloned())
            .collect(),
    })
}
