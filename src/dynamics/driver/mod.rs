//! The solver driver: integration of the rod DAE with SUNDIALS IDA (BDF, highest order
//! [`default_max_order`]) through `solver-ffi`, or with Radau IIA
//! ([`crate::dynamics::radau`], `[solver] method = "radau5"`) behind the same seam
//! (the private `stepper` module's `TimeStepper` trait).
//!
//! [`Integrator::new`]`(model, settings)` then [`Integrator::run`]`(&mut observers)`: consistent
//! initial conditions (IDACalcIC, given r_0 and theta compute everything else; Radau starts from
//! the directly solved consistent state that IDACalcIC polishes), the banded or
//! dense analytic Jacobian ([`ida_options`]), frames at fixed intervals handed to the
//! [`observers`] in order. The frame impulse ([`observers::ThrustImpulse`]) is always the first
//! observer and the progress line ([`observers::Progress`], with `settings.progress`) the last.
//! [`Integrator::start`] instead gives an [`Integration`] that advances in steps to any later
//! time, its solver kept between them (`run` is `start`, one advance to `t_end`, `finish`).
//!
//! Period-map acceleration ([`Integrator::with_period_map`], [`period_map`]): at the period
//! boundaries on its schedule the state is replaced by the extrapolated fixed point of the period
//! map and IDA restarts there (IDAReInit, then IDACalcIC for the algebraic part); the observers
//! are told ([`Observer::on_state_replaced`]) before the frame at that time, which shows the new
//! state, and the report lists the jumps ([`IntegrationReport::extrapolations`]).
//!
//! Interrupts: the `interrupted` flag is polled before each frame interval and at every residual
//! evaluation, so that a long step (a dense Stokeslet mobility per residual) stops within one
//! residual. An interrupted residual returns IDA's unrecoverable callback error and the run ends
//! with [`DynamicsError::Interrupted`] at the time of that residual; an [`Integration`] keeps
//! the state of the last output reached and restarts from it at its next advance.
use std::time::Instant;

use solver_ffi::{CallbackError, DaeProblem, IcMode, Ida, IdaError, IdaStats, JacobianMut};

use stepper::TimeStepper;

use crate::analysis::record::FrameRecord;
use crate::dynamics::radau::{Radau, RadauError};
use crate::dynamics::rod::RodModel;

mod integration;
pub mod observers;
mod options;
pub mod period_map;
mod periodic_memory;
mod stepper;

pub use crate::analysis::summary::StartUp;
pub use integration::{AdvanceEnd, Integration};
pub use observers::Observer;
pub use options::{atol_vector, default_max_order, ida_options, radau_options, IntegrationMethod};
pub use period_map::{Extrapolation, JumpKind, PeriodMapSettings};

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
        // A non-finite entry of r is caught by solver-ffi's residual callback (a recoverable
        // failure naming the component), for every problem: no second pass over r here.
        self.model.residual(t, y, yp, r).map_err(|e| {
            if e.recoverable {
                CallbackError::Recoverable(e.to_string())
            } else {
                CallbackError::Fatal(e.to_string())
            }
        })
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
        // Band storage written directly (the writes inline); any other matrix through the trait.
        if let Some(mut band) = jac.band() {
            self.model
                .jacobian(t, cj, y, yp, &mut |row, col, v| band.add(row, col, v));
        } else {
            self.model
                .jacobian(t, cj, y, yp, &mut |row, col, v| jac.add(row, col, v));
        }
        Ok(true)
    }
}

/// Sub-samples per frame interval for the frame impulse ([`observers::ThrustImpulse`]). With 10 frames per period the mean of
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
    /// Highest BDF order IDA may use (1..=5), see [`default_max_order`].
    pub max_order: usize,
    /// IDA's BDF or Radau IIA.
    pub method: IntegrationMethod,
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
    #[error("Radau failed at t = {t:.6e} s of the dynamics run")]
    Radau {
        t: f64,
        #[source]
        source: RadauError,
    },
    #[error("interrupted at t = {t:.6e} s")]
    Interrupted { t: f64 },
    #[error("dynamics setup: {0}")]
    Setup(String),
    #[error("{0}")]
    Term(#[from] crate::dynamics::contract::TermError),
    #[error("frame output at t = {t:.6e} s failed: {message}")]
    Output { t: f64, message: String },
}

/// What a finished integration returns.
#[derive(Debug, Clone)]
pub struct IntegrationReport {
    /// IDA's counts summed over the restarts at the jumps (the last order and step: the last
    /// integration's).
    pub stats: IdaStats,
    pub wall_s: f64,
    pub warnings: Vec<String>,
    /// The replacements of the state by the period map's extrapolated fixed point, in order
    /// (empty without [`Integrator::with_period_map`]); the frames before the last one are a
    /// start-up transient.
    pub extrapolations: Vec<Extrapolation>,
    /// The loose-tolerance periods integrated before this run's start, when it started from
    /// their end state ([`Integrator::with_start_up`]).
    pub start_up: Option<StartUp>,
}

/// [`RodProblem`] that also polls an interrupt flag at every residual.
struct Watched<'a> {
    rod: RodProblem,
    interrupted: &'a dyn Fn() -> bool,
    /// The time of the residual that saw the interrupt.
    stopped_at: Option<f64>,
}

impl DaeProblem for Watched<'_> {
    fn size(&self) -> usize {
        self.rod.size()
    }

    fn residual(
        &mut self,
        t: f64,
        y: &[f64],
        yp: &[f64],
        r: &mut [f64],
    ) -> Result<(), CallbackError> {
        if (self.interrupted)() {
            self.stopped_at.get_or_insert(t);
            return Err(CallbackError::Fatal(format!("interrupted at t = {t:e} s")));
        }
        self.rod.residual(t, y, yp, r)
    }

    fn jacobian(
        &mut self,
        t: f64,
        cj: f64,
        y: &[f64],
        yp: &[f64],
        r: &[f64],
        jac: &mut dyn JacobianMut,
    ) -> Result<bool, CallbackError> {
        self.rod.jacobian(t, cj, y, yp, r, jac)
    }
}

/// The start of an integration: time, reference-node position and segment angles.
#[derive(Debug, Clone)]
struct Start {
    t0: f64,
    origin: [f64; 2],
    theta: Vec<f64>,
    /// The whole differential state to start from (velocities, angular rates, memory states
    /// too), when given; else they start at rest.
    state: Option<Vec<f64>>,
}

/// An integration of a rod model, configured then [`run`](Integrator::run) once.
pub struct Integrator<'a> {
    model: RodModel,
    settings: IntegrationSettings,
    start: Start,
    field: &'a dyn Fn(f64) -> [f64; 2],
    interrupted: &'a dyn Fn() -> bool,
    period_map: Option<PeriodMapSettings>,
    start_up: Option<StartUp>,
    /// The solver's first step at the start and after every restart, s (None: its own).
    initial_step: Option<f64>,
}

fn no_field(_t: f64) -> [f64; 2] {
    [0.0, 0.0]
}

fn never() -> bool {
    false
}

impl<'a> Integrator<'a> {
    /// Integrates `model` from the straight rod at the origin at t = 0 to `settings.t_end`, with
    /// no field recorded in the frames and no interrupt (see the `with_*` methods).
    pub fn new(model: RodModel, settings: IntegrationSettings) -> Integrator<'a> {
        let n = model.segments();
        Integrator {
            model,
            settings,
            start: Start {
                t0: 0.0,
                origin: [0.0, 0.0],
                theta: vec![0.0; n],
                state: None,
            },
            field: &no_field,
            interrupted: &never,
            period_map: None,
            start_up: None,
            initial_step: None,
        }
    }

    /// Starts at time `t0` (absolute: `settings.t_end` > t0) from the shape (`origin`, `theta`).
    /// A fresh run starts at t0 = 0; a restart (`magsheet run --restart`) at the time of the
    /// frame it continues, so the field program keeps its phase.
    pub fn with_start(mut self, t0: f64, origin: [f64; 2], theta: &[f64]) -> Integrator<'a> {
        self.start = Start {
            t0,
            origin,
            theta: theta.to_vec(),
            state: None,
        };
        self
    }

    /// Starts at time `t0` from the differential unknowns of `y` (a vector of the model's
    /// layout: r_0, the angles and, with inertia, v_0, the angular rates and the memory states;
    /// the other unknowns are solved for, as at any start).
    pub fn with_start_state(mut self, t0: f64, y: &[f64]) -> Integrator<'a> {
        let l = self.model.layout;
        self.start = Start {
            t0,
            origin: [y[l.x(0)], y[l.z(0)]],
            theta: (0..l.segments).map(|j| y[l.theta(j)]).collect(),
            state: Some(y.to_vec()),
        };
        self
    }

    /// The field B(t) stored with each frame.
    pub fn with_field(mut self, field: &'a dyn Fn(f64) -> [f64; 2]) -> Integrator<'a> {
        self.field = field;
        self
    }

    /// The interrupt flag, polled between frames and at every residual.
    pub fn with_interrupt(mut self, interrupted: &'a dyn Fn() -> bool) -> Integrator<'a> {
        self.interrupted = interrupted;
        self
    }

    /// Extrapolates the period map on `settings`' schedule (see [`period_map`]); `None`: never.
    pub fn with_period_map(mut self, settings: Option<PeriodMapSettings>) -> Integrator<'a> {
        self.period_map = settings;
        self
    }

    /// The solver's first step, s, at the start and at every restart after a jump of the state
    /// (IDA keeps IDASetInitStep's value across IDAReInit, Radau its `initial_step` option);
    /// `None`: the solver's own choice (IDA 1e-3 of the first output interval, limited by
    /// y'; Radau 1e-6 of it).
    pub fn with_initial_step(mut self, step: Option<f64>) -> Integrator<'a> {
        self.initial_step = step;
        self
    }

    /// The start state comes from `start_up`'s periods: their cost goes into the report.
    pub fn with_start_up(mut self, start_up: Option<StartUp>) -> Integrator<'a> {
        self.start_up = start_up;
        self
    }

    /// Integrates, handing the samples and frames (at t0 and t0 + k `frame_interval`) to the
    /// observers in order, after the built-in frame impulse and before the progress line; ends
    /// early at the first frame after which an observer has seen enough
    /// ([`Observer::has_seen_enough`]). The same as [`Self::start`], one
    /// [`Integration::advance_to`] to `settings.t_end` and [`Integration::finish`].
    pub fn run(
        self,
        observers: &mut [&mut dyn Observer],
    ) -> Result<IntegrationReport, DynamicsError> {
        let frames =
            ((self.settings.t_end - self.start.t0) / self.settings.frame_interval).round() as usize;
        let mut integration = self.start()?;
        integration.advance_frames(frames, None, observers)?;
        Ok(integration.finish(observers))
    }

    /// Sets up the integrator (consistent initial conditions) without integrating: the
    /// [`Integration`] then advances in steps and keeps its solver between them.
    pub fn start(self) -> Result<Integration<'a>, DynamicsError> {
        let clock = Instant::now();
        self.check()?;
        let Integrator {
            model,
            settings,
            start,
            field,
            interrupted,
            period_map,
            start_up,
            initial_step,
        } = self;
        let mut period_map = period_map.map(|p| {
            let atol = atol_vector(&model, settings.atol, settings.time_scale);
            period_map::PeriodMap::new(p, &model.layout, start.t0, settings.rtol, &atol)
        });
        let (solver, warnings) = start_solver(model, &settings, &start, initial_step, interrupted)?;
        if let Some(map) = period_map.as_mut() {
            // The start is the first state of the sequence (period 0: never a jump).
            let model = &solver.problem().rod.model;
            map.on_sample(start.t0, model, solver.y(), solver.yp());
            let _ = map.at_frame(start.t0, model, solver.y(), 0.0);
        }
        // The thrust budget's load impulse over the last period (the frame that opens it
        // starts the integration; half an interval of slack against rounding).
        let loads = observers::LoadImpulse::after(
            settings.t_end - settings.time_scale - 0.5 * settings.frame_interval,
        );
        let progress = settings
            .progress
            .then(|| observers::Progress::new(start.t0, settings.t_end));
        let last_good = integration::Saved {
            t: start.t0,
            y: solver.y().to_vec(),
            yp: solver.yp().to_vec(),
        };
        Ok(Integration {
            solver,
            settings,
            t0: start.t0,
            field,
            interrupted,
            period_map,
            restarts: Restarts::default(),
            warnings,
            thrust: observers::ThrustImpulse::default(),
            loads,
            progress,
            emitted: 0,
            interval: None,
            last_good,
            resume: false,
            replace_pending: false,
            clock,
            start_up,
        })
    }

    fn check(&self) -> Result<(), DynamicsError> {
        let (s, t0) = (&self.settings, self.start.t0);
        if self.start.theta.len() != self.model.segments() {
            return Err(DynamicsError::Setup(format!(
                "initial shape has {} angles, the model {} segments",
                self.start.theta.len(),
                self.model.segments()
            )));
        }
        if !(s.frame_interval > 0.0 && s.t_end > t0 && t0.is_finite()) {
            return Err(DynamicsError::Setup(format!(
                "need an end time after the start and a positive frame interval (t0 = {t0}, \
                 t_end = {}, interval = {})",
                s.t_end, s.frame_interval
            )));
        }
        Ok(())
    }
}

/// The integrator set up at the start (IDA or Radau, `settings.method`, its first step
/// `initial_step` when given) from consistent initial conditions; the warnings of IDACalcIC.
fn start_solver<'a>(
    mut model: RodModel,
    settings: &IntegrationSettings,
    start: &Start,
    initial_step: Option<f64>,
    interrupted: &'a dyn Fn() -> bool,
) -> Result<(Box<dyn TimeStepper<'a> + 'a>, Vec<String>), DynamicsError> {
    let t0 = start.t0;
    let guess = match &start.state {
        Some(y) if y.len() == model.size() => {
            let mut y = y.clone();
            model.place_nodes(&mut y);
            y
        }
        _ => model.state_from_angles(start.origin, &start.theta),
    };
    let (y0, yp0) = model
        .consistent_initial_conditions(t0, &guess)?
        .ok_or_else(|| {
            DynamicsError::Setup("consistent initial conditions: singular system".into())
        })?;
    if settings.method == IntegrationMethod::Radau5 {
        let mut opts = radau_options(&mut model, settings);
        opts.initial_step = initial_step.or(opts.initial_step);
        let problem = Watched {
            rod: RodProblem { model },
            interrupted,
            stopped_at: None,
        };
        let radau = Radau::new(problem, t0, &y0, &yp0, opts)
            .map_err(|source| DynamicsError::Radau { t: t0, source })?;
        return Ok((Box::new(radau), Vec::new()));
    }
    let mut opts = ida_options(&mut model, settings);
    opts.init_step = initial_step.or(opts.init_step);
    let ida_err = |source: IdaError| DynamicsError::Ida { t: t0, source };
    let problem = Watched {
        rod: RodProblem { model },
        interrupted,
        stopped_at: None,
    };
    let mut ida = Ida::new(problem, t0, &y0, &yp0, opts).map_err(ida_err)?;
    let first = t0 + settings.frame_interval.min(settings.t_end - t0);
    let warnings = polish_initial_conditions(&mut ida, t0, &y0, &yp0, first)?
        .into_iter()
        .collect();
    Ok((Box::new(ida), warnings))
}

/// IDACalcIC polishes the (already consistent) (y0, y0') IDA holds at `t0`; when its damped
/// Newton gives up on the badly scaled unknowns, the direct solve stands (IDA is reset to it) and
/// the warning says so.
fn polish_initial_conditions(
    ida: &mut Ida<Watched<'_>>,
    t0: f64,
    y0: &[f64],
    yp0: &[f64],
    first_output: f64,
) -> Result<Option<String>, DynamicsError> {
    if let Err(e) = ida.calc_ic(IcMode::AlgebraicAndDerivatives, first_output) {
        ida.reinit(t0, y0, yp0)
            .map_err(|source| DynamicsError::Ida { t: t0, source })?;
        return Ok(Some(format!(
            "IDACalcIC did not converge at t = {t0:.6e} s ({e}); using the directly solved \
             consistent initial conditions"
        )));
    }
    Ok(None)
}

/// The restarts of IDA at the period map's jumps: the counts before them and what they did.
#[derive(Default)]
struct Restarts {
    /// IDA's counts up to the last restart (IDAReInit resets them).
    counts: IdaStats,
    done: Vec<Extrapolation>,
    warnings: Vec<String>,
}

impl Restarts {
    /// Continues from the differential state of `y` at the jump's time (see
    /// [`Self::restart_at`]); a state that has no consistent completion is not jumped to (a
    /// warning; the run goes on as integrated).
    fn jump_to(
        &mut self,
        solver: &mut dyn TimeStepper<'_>,
        settings: &IntegrationSettings,
        y: Vec<f64>,
        jump: Extrapolation,
        observers: &mut [&mut dyn Observer],
    ) -> Result<(), DynamicsError> {
        let t = jump.time;
        if self.restart_at(solver, settings, t, y, observers)? {
            self.done.push(jump);
        } else {
            self.warnings.push(format!(
                "the period map's extrapolated state at t = {t:.6e} s has no consistent \
                 completion; not applied"
            ));
        }
        Ok(())
    }

    /// Restarts the solver at `t` from the differential state of `y`: node positions from the
    /// kinematics, the algebraic unknowns and y' solved (as at the start), the solver restarted
    /// there with its options kept, the observers told. False (nothing done) when the state has
    /// no consistent completion.
    fn restart_at(
        &mut self,
        solver: &mut dyn TimeStepper<'_>,
        settings: &IntegrationSettings,
        t: f64,
        mut y: Vec<f64>,
        observers: &mut [&mut dyn Observer],
    ) -> Result<bool, DynamicsError> {
        let model = &mut solver.problem_mut().rod.model;
        model.place_nodes(&mut y);
        let Ok(Some((y0, yp0))) = model.consistent_initial_conditions(t, &y) else {
            return Ok(false);
        };
        self.resume(solver, settings, t, &y0, &yp0)?;
        let model = &solver.problem().rod.model;
        for o in observers.iter_mut() {
            o.on_state_replaced(t, model, solver.y(), solver.yp());
        }
        Ok(true)
    }

    /// Restarts the solver at `t` from the consistent state (`y`, `yp`), its counts so far kept.
    fn resume(
        &mut self,
        solver: &mut dyn TimeStepper<'_>,
        settings: &IntegrationSettings,
        t: f64,
        y: &[f64],
        yp: &[f64],
    ) -> Result<(), DynamicsError> {
        self.counts = add_counts(&self.counts, &solver.stats());
        self.warnings
            .extend(solver.restart(t, y, yp, first_output(settings, t))?);
        Ok(())
    }
}

/// The first output time after `t` (IDACalcIC's direction of integration): a frame interval
/// later, or the end time when that comes first.
fn first_output(settings: &IntegrationSettings, t: f64) -> f64 {
    let left = settings.t_end - t;
    t + if left > 0.0 {
        settings.frame_interval.min(left)
    } else {
        settings.frame_interval
    }
}

/// IDA's counts of two integrations added (the last order, step and time: `later`'s).
fn add_counts(earlier: &IdaStats, later: &IdaStats) -> IdaStats {
    IdaStats {
        steps: earlier.steps + later.steps,
        residual_evals: earlier.residual_evals + later.residual_evals,
        jacobian_evals: earlier.jacobian_evals + later.jacobian_evals,
        nonlinear_iters: earlier.nonlinear_iters + later.nonlinear_iters,
        nonlinear_conv_failures: earlier.nonlinear_conv_failures + later.nonlinear_conv_failures,
        error_test_failures: earlier.error_test_failures + later.error_test_failures,
        linear_setups: earlier.linear_setups + later.linear_setups,
        jacobian_residual_evals: earlier.jacobian_residual_evals + later.jacobian_residual_evals,
        root_evals: earlier.root_evals + later.root_evals,
        ..*later
    }
}

/// The frame record at `t` of the solver's current state.
fn frame_record(
    solver: &mut dyn TimeStepper<'_>,
    t: f64,
    field: &dyn Fn(f64) -> [f64; 2],
) -> FrameRecord {
    let (y, yp) = (solver.y().to_vec(), solver.yp().to_vec());
    record_of(&mut solver.problem_mut().rod.model, t, field(t), &y, &yp)
}

/// The frame record of the state (`y`, `yp`) of `model` at `t` under the field `field` (no
/// impulses).
fn record_of(model: &mut RodModel, t: f64, field: [f64; 2], y: &[f64], yp: &[f64]) -> FrameRecord {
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
        load_impulse: None,
    }
}

/// The frame at `t` from the integrator's current state, handed to every observer.
fn emit_frame(
    solver: &mut dyn TimeStepper<'_>,
    t: f64,
    field: &dyn Fn(f64) -> [f64; 2],
    observers: &mut [&mut dyn Observer],
) -> Result<(), DynamicsError> {
    let mut rec = frame_record(solver, t, field);
    for o in observers.iter_mut() {
        o.on_frame(&mut rec)?;
    }
    Ok(())
}
