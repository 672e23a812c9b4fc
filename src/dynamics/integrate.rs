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
}

/// Tolerances and output times of a run.
#[derive(Debug, Clone)]
pub struct IntegrationSettings {
    pub rtol: f64,
    /// Absolute tolerance on positions, m; scaled for the other unknowns (see [`atol_vector`]).
    pub atol: f64,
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
/// velocities and (atol/L) EI/L^2 for forces (EI/L^2 is the rod's natural force scale).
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
    }
}

/// Integrates `model` from the shape (`origin`, `theta0`) at t = 0 to `settings.t_end`, calling
/// `on_frame` at t = 0 and every `frame_interval`. `field` gives the field stored with each frame;
/// `interrupted` is polled between output times.
pub fn integrate(
    model: RodModel,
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
    if !(settings.frame_interval > 0.0 && settings.t_end > 0.0) {
        return Err(DynamicsError::Setup(format!(
            "need positive end time and frame interval (t_end = {}, interval = {})",
            settings.t_end, settings.frame_interval
        )));
    }
    let (upper, lower) = model.bandwidths();
    let guess = model.state_from_angles(origin, theta0);
    let ic = model.consistent_initial_conditions(0.0, &guess);
    if let Some(e) = model.take_term_error() {
        return Err(e.into());
    }
    let (y0, yp0) = ic.ok_or_else(|| {
        DynamicsError::Setup("consistent initial conditions: singular system".into())
    })?;
    // A nonlocal fluid couples every node to every other: dense Jacobian, factorized by faer
    // (crate::dynamics::dense_lu; measured faster than SUNDIALS' dense LU, see benches/fluids.rs).
    let linear_solver = if model.is_banded() {
        LinearSolverKind::Band { upper, lower }
    } else {
        LinearSolverKind::Custom(Box::new(crate::dynamics::dense_lu::FaerDenseLu::default()))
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
    let mut ida = Ida::new(RodProblem { model }, 0.0, &y0, &yp0, opts).map_err(ida_err(0.0))?;
    let first = settings.frame_interval.min(settings.t_end);
    // IDACalcIC polishes the (already consistent) start; when its damped Newton gives up on the
    // badly scaled unknowns, the direct solve above stands and the run says so.
    let mut ic_warnings = Vec::new();
    if let Err(e) = ida.calc_ic(IcMode::AlgebraicAndDerivatives, first) {
        ic_warnings.push(format!(
            "IDACalcIC did not converge ({e}); using the directly solved consistent initial conditions"
        ));
        ida.reinit(0.0, &y0, &yp0).map_err(ida_err(0.0))?;
    }
    let frames = (settings.t_end / settings.frame_interval).round() as usize;
    let (y, yp) = (ida.y().to_vec(), ida.yp().to_vec());
    let rec = snapshot(&mut ida.problem_mut().model, 0.0, &y, &yp, field(0.0));
    on_frame(&rec)?;
    let mut last_progress = Instant::now();
    for i in 1..=frames {
        if interrupted() {
            return Err(DynamicsError::Interrupted { t: ida.t() });
        }
        let t_out = i as f64 * settings.frame_interval;
        let t_now = ida.t();
        ida.solve_to(t_out).map_err(|source| DynamicsError::Ida {
            t: match &source {
                IdaError::Ida { t, .. } => *t,
                _ => t_now,
            },
            source,
        })?;
        let (y, yp) = (ida.y().to_vec(), ida.yp().to_vec());
        let rec = snapshot(&mut ida.problem_mut().model, t_out, &y, &yp, field(t_out));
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
                100.0 * t_out / settings.t_end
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
