//! From physical parameters to a ready model: chooses the terms the physics needs, the initial
//! shape (flat, or the buckled equilibrium of a framed sheet), and runs it.
//!
//! Buckled initial state of a framed sheet (span < L): the Euler elastica under the end-shortening
//! constraint, solved by Newton's method on the same discrete equations with all rates zero
//! (then drag vanishes and the residual is the discrete elastica: kinematics, force and moment
//! balance, end position). The starting guess is the first buckling mode with its amplitude set
//! by the span: pinned theta = A cos(pi s/L), clamped theta = A sin(2 pi s/L), with
//! mean(cos theta) = span/L solved for A by bisection. It buckles towards +z.
#![allow(clippy::needless_range_loop)] // index loops mirror the equations (node k, segment j)
use std::sync::Arc;

use crate::analysis::record::FrameRecord;
use crate::dynamics::boundary::{Boundary, EndKind};
use crate::dynamics::driver::observers::{FrameCallback, FrameCollector, Observer};
use crate::dynamics::driver::period_map::{
    DEFAULT_SCHEDULE, DEFAULT_WINDOW, PERIODIC_MEMORY_SCHEDULE,
};
use crate::dynamics::driver::{
    default_max_order, DynamicsError, IntegrationMethod, IntegrationReport, IntegrationSettings,
    Integrator, PeriodMapSettings,
};
use crate::dynamics::nonlocal_drag::NonlocalFluid;
use crate::dynamics::rod::RodModel;
use crate::dynamics::terms::unsteady_fluid::UnsteadyFluid;
use crate::dynamics::terms::{
    Buoyancy, LongEdgeTension, MagneticTorque, NodalRftDrag, ShortEdgeTension,
};
use crate::physics::fluid::rft::RftDrag;
use crate::physics::interface::Interface;
use crate::physics::magnetic_couple::MagneticCouple;
use crate::physics::magnetization::MagnetizationProfile;
use crate::physics::root_bracket::bisect;

/// The sheet as the dynamics sees it (SI).
#[derive(Debug, Clone)]
pub struct SheetParams {
    pub length: f64,
    pub width: f64,
    pub thickness: f64,
    pub youngs_modulus: f64,
    /// Magnetization magnitude, A/m.
    pub magnetization: f64,
    /// Wavelength of the sinusoidal profile (None: uniform along the tangent).
    pub wavelength: Option<f64>,
}

impl SheetParams {
    /// Cross-section A = W T, m^2.
    pub fn area(&self) -> f64 {
        self.width * self.thickness
    }
    /// EI ([`crate::physics::elasticity::bending_stiffness`]).
    pub fn bending_stiffness(&self) -> f64 {
        crate::physics::elasticity::bending_stiffness(
            self.youngs_modulus,
            self.width,
            self.thickness,
        )
    }
    /// The programmed magnetization profile (seed Eq. 1: angle 2 pi s / lambda to the tangent).
    pub fn profile(&self) -> MagnetizationProfile {
        match self.wavelength {
            Some(wavelength) => MagnetizationProfile::Sinusoidal { wavelength },
            None => MagnetizationProfile::Uniform,
        }
    }

    /// The magnetic couple law of the sheet (seed Eq. 2).
    pub fn magnetic_couple(&self) -> MagneticCouple {
        MagneticCouple::of_section(
            self.width,
            self.thickness,
            self.magnetization,
            self.profile(),
        )
    }
}

/// Everything a dynamics run needs.
#[derive(Clone)]
pub struct DynamicsSetup {
    pub sheet: SheetParams,
    /// The air-water interface of a floating sheet (buoyancy, surface tension, seed Eqs. 3-6;
    /// with it the drag is the half-space one); None: fully immersed, drag only.
    pub interface: Option<Interface>,
    /// Full-space drag coefficients (halved here for a floating sheet).
    pub drag: RftDrag,
    /// A nonlocal fluid model (slender-body theory or Stokeslets) used instead of the RFT drag;
    /// None: RFT.
    pub nonlocal: Option<NonlocalFluid>,
    /// Kinematic viscosity nu of the liquid, m^2/s (regime numbers).
    pub kinematic_viscosity: f64,
    pub boundary: Boundary,
    pub field: Arc<dyn Fn(f64) -> [f64; 2] + Send + Sync>,
    /// Field period T (1/f; a time scale for constant fields), s.
    pub period: f64,
    pub elements: usize,
    pub rtol: f64,
    pub atol: f64,
    pub periods: f64,
    pub frames_per_period: usize,
    pub progress: bool,
    /// Mass per length rho A of the sheet, kg/m, when rod inertia is on (None: Stokes flow
    /// without inertia, the default).
    pub mass_per_length: Option<f64>,
    /// The water's inertia and memory (`[fluid] model = "unsteady"`): replaces the RFT drag
    /// (its quasi-steady limit); needs `mass_per_length`.
    pub unsteady: Option<UnsteadyFluid>,
    /// Highest BDF order (1..=5); None: [`default_max_order`] for the physics.
    pub max_order: Option<usize>,
    /// The time integrator (`[solver] method`).
    pub method: IntegrationMethod,
    /// Extrapolate the period map to its fixed point (`[solver] extrapolate_period_map`, see
    /// [`crate::dynamics::driver::period_map`]); it acts only on runs with rod inertia from rest
    /// that cannot turn freely ([`Self::period_map_settings`]).
    pub extrapolate_period_map: bool,
    /// Start a run with the unsteady fluid from the massless periodic state
    /// ([`crate::dynamics::warm_start`], `[solver] warm_start`, default true) instead of rest.
    pub warm_start: bool,
    /// With the warm start: at most this many loose-tolerance periods before the run, each
    /// ending with the periodic-memory balance, the run starting from their end state
    /// ([`crate::dynamics::warm_start::settle`], `[solver] start_up_periods`); 0: none, the
    /// balances at the end of the run's periods 1 and 2 instead.
    pub start_up_periods: usize,
}

/// A given start of a run instead of [`DynamicsSetup::initial_shape`] at t = 0: the state a
/// restart continues from (see [`crate::run::restart`]).
#[derive(Debug, Clone, PartialEq)]
pub struct InitialState {
    /// Position of the reference node r_0 (the s = 0 end), m.
    pub origin: [f64; 2],
    /// Segment tangent angles theta_j, j = 0..N-1 (continuous, not wrapped), rad.
    pub theta: Vec<f64>,
    /// Start time t0, s: the field program is evaluated at absolute times t0, t0 + dt, ...
    pub time: f64,
}

/// A finished dynamics run.
pub struct DynamicsRun {
    pub frames: Vec<FrameRecord>,
    pub report: IntegrationReport,
    pub node_s: Vec<f64>,
}

impl DynamicsSetup {
    /// The drag actually applied (half-space for a floating sheet).
    pub fn effective_drag(&self) -> RftDrag {
        match self.interface {
            Some(_) => self.drag.half_space(),
            None => self.drag,
        }
    }

    /// No liquid at all (`[fluid] model = "none"`): zero drag, no nonlocal or unsteady fluid.
    pub fn is_vacuum(&self) -> bool {
        self.drag.xi_n == 0.0
            && self.drag.xi_t == 0.0
            && self.nonlocal.is_none()
            && self.unsteady.is_none()
    }

    /// The bytes the start of a run with the unsteady fluid holds at once, counted from the
    /// rod model's own layout and bandwidths (None without the unsteady fluid): its memory
    /// states (`10 + S` unknowns per node, `S` the kernels' poles) widen every band, so the
    /// scene-level estimate of [`crate::limits::check_scene`], which cannot know `S` before
    /// the kernels are fitted, stays far below it. The consistent initial conditions keep three
    /// band arrays of `n (kl + ku + 1)` doubles and a band LU of `n (2 kl + ku + 1)` at once,
    /// `n` the unknowns. The bandwidths do not depend on the element count, so they are read
    /// from a model of 8 elements; a model that is not banded counts as dense.
    pub fn unsteady_start_bytes(&self) -> Option<f64> {
        self.unsteady.as_ref()?;
        let mut probe = DynamicsSetup {
            elements: 8,
            ..self.clone()
        }
        .build_model();
        let layout = crate::dynamics::layout::Layout {
            segments: self.elements,
            ..probe.layout
        };
        let n = layout.size() as f64;
        let (kl, ku) = if probe.is_banded() {
            let (ku, kl) = probe.bandwidths();
            (kl as f64, ku as f64)
        } else {
            (n - 1.0, n - 1.0)
        };
        Some(8.0 * n * (3.0 * (kl + ku + 1.0) + (2.0 * kl + ku + 1.0)))
    }

    /// Assembles the rod model from the terms this physics needs.
    pub fn build_model(&self) -> RodModel {
        self.build_model_with(true)
    }

    /// [`DynamicsSetup::build_model`]; with `nonlocal = false` the RFT drag stands in for a
    /// nonlocal fluid (for states at rest, where any drag vanishes).
    fn build_model_with(&self, nonlocal: bool) -> RodModel {
        let n = self.elements;
        let sh = &self.sheet;
        let mut m = RodModel::new(n, sh.length, sh.bending_stiffness(), self.boundary)
            .with_inertia(self.mass_per_length);
        match (&self.nonlocal, &self.unsteady, nonlocal) {
            (_, Some(fluid), _) => m = m.with_auxiliary_term(Box::new(fluid.clone())),
            (Some(fluid), None, true) => m = m.with_force(Box::new(fluid.drag(sh.length))),
            _ => {
                m = m.with_force(Box::new(NodalRftDrag {
                    drag: self.effective_drag(),
                }))
            }
        }
        let field = self.field.clone();
        m = m.with_couple(Box::new(MagneticTorque::new(
            sh.magnetic_couple(),
            n,
            sh.length,
            Box::new(move |t: f64| field(t)),
        )));
        if let Some(interface) = &self.interface {
            m = m
                .with_force(Box::new(Buoyancy {
                    interface: interface.clone(),
                }))
                .with_force(Box::new(LongEdgeTension {
                    interface: interface.clone(),
                }))
                .with_force(Box::new(ShortEdgeTension {
                    interface: interface.clone(),
                }));
        }
        m
    }

    /// The rod model and its consistent state (y0, y0') at t = 0 from the initial shape, as a
    /// run from rest starts (for tools that drive an integrator themselves).
    pub fn start_from_rest(&self) -> Result<(RodModel, Vec<f64>, Vec<f64>), DynamicsError> {
        let mut model = self.build_model();
        let (origin, theta) = self.initial_shape()?;
        let guess = model.state_from_angles(origin, &theta);
        let (y0, yp0) = model
            .consistent_initial_conditions(0.0, &guess)?
            .ok_or_else(|| {
                DynamicsError::Setup("consistent initial conditions: singular system".into())
            })?;
        Ok((model, y0, yp0))
    }

    /// Initial reference-node position and segment angles.
    pub fn initial_shape(&self) -> Result<([f64; 2], Vec<f64>), DynamicsError> {
        let n = self.elements;
        match self.boundary {
            Boundary::Free | Boundary::Cantilever { .. } => Ok(([0.0, 0.0], vec![0.0; n])),
            Boundary::FixedFrame { .. } | Boundary::FreeFrame { .. } => {
                // At rest the drag vanishes: the RFT term stands in for a nonlocal one.
                let mut model = self.build_model_with(false);
                // The buckled state is the same whether the frame is held or free (no rates, no
                // frame drag): solve it on the held frame, without inertia.
                if let Some((ends, span, stabilization_rate)) = self.boundary.frame() {
                    model = model.with_boundary(Boundary::FixedFrame {
                        ends,
                        span,
                        stabilization_rate,
                    });
                }
                model = model.with_inertia(None);
                // No field while finding the buckled state.
                model.couples.clear();
                buckled_equilibrium(&mut model).map(|th| ([0.0, 0.0], th))
            }
        }
    }

    /// Integrates `periods` field periods from t = 0 and [`Self::initial_shape`], storing
    /// `frames_per_period` frames per period.
    pub fn run(
        &self,
        interrupted: &dyn Fn() -> bool,
        on_frame: &mut dyn FnMut(&FrameRecord) -> Result<(), DynamicsError>,
    ) -> Result<DynamicsRun, DynamicsError> {
        self.run_from(None, interrupted, on_frame)
    }

    /// [`Self::run`] from a given state: `start = Some(s)` integrates `periods` field periods from
    /// t = s.time (to s.time + periods T) starting from (s.origin, s.theta) instead of the
    /// initial shape; `None` is [`Self::run`].
    pub fn run_from(
        &self,
        start: Option<&InitialState>,
        interrupted: &dyn Fn() -> bool,
        on_frame: &mut dyn FnMut(&FrameRecord) -> Result<(), DynamicsError>,
    ) -> Result<DynamicsRun, DynamicsError> {
        self.run_observed(start, interrupted, &mut [&mut FrameCallback(on_frame)])
    }

    /// [`Self::run_from`] with any [`Observer`]s of the frames (after the frame impulse, before
    /// the progress line); every frame is also kept in the returned run.
    pub fn run_observed(
        &self,
        start: Option<&InitialState>,
        interrupted: &dyn Fn() -> bool,
        observers: &mut [&mut dyn Observer],
    ) -> Result<DynamicsRun, DynamicsError> {
        let field = self.field.clone();
        let field = move |t: f64| field(t);
        let mut frames = FrameCollector::default();
        let mut all: Vec<&mut dyn Observer> = vec![&mut frames];
        all.extend(observers.iter_mut().map(|o| &mut **o as &mut dyn Observer));
        let (integrator, node_s) = self.integrator(start, &field, interrupted)?;
        let report = integrator.run(&mut all)?;
        Ok(DynamicsRun {
            frames: frames.frames,
            report,
            node_s,
        })
    }

    /// The integrator of a run from `start` (None: [`Self::initial_shape`] at t = 0) with the
    /// frames' field `field` and the interrupt flag `interrupted`, and the nodes' arc lengths;
    /// refuses what cannot run.
    pub fn integrator<'a>(
        &self,
        start: Option<&InitialState>,
        field: &'a dyn Fn(f64) -> [f64; 2],
        interrupted: &'a dyn Fn() -> bool,
    ) -> Result<(Integrator<'a>, Vec<f64>), DynamicsError> {
        self.check_runnable(start.is_some())?;
        let (t0, origin, theta0) = match start {
            Some(s) => (s.time, s.origin, s.theta.clone()),
            None => {
                let (origin, theta) = self.initial_shape()?;
                (0.0, origin, theta)
            }
        };
        let model = self.build_model();
        let node_s = model.node_s();
        let warm = match start {
            None if self.warm_start_applies() => {
                crate::dynamics::warm_start::massless_periodic_start(self, &model, interrupted)?
            }
            _ => None,
        };
        let settled = match &warm {
            Some(w) => crate::dynamics::warm_start::settle(self, w, field, interrupted)?,
            None => None,
        };
        let mut period_map = self.period_map_settings();
        let (warm, start_up) = match settled {
            Some((w, start_up)) => {
                // The start-up periods did the balances: the run has none.
                period_map = period_map
                    .map(|mut p| {
                        p.periodic_memory_at.clear();
                        p
                    })
                    .filter(|p| !p.extrapolate_at.is_empty());
                (Some(w), Some(start_up))
            }
            None => (warm, None),
        };
        let integrator = Integrator::new(model, self.integration_settings(t0));
        let integrator = match &warm {
            Some(w) => integrator.with_start_state(t0, &w.state),
            None => integrator.with_start(t0, origin, &theta0),
        };
        let integrator = integrator
            .with_field(field)
            .with_interrupt(interrupted)
            .with_period_map(period_map)
            .with_start_up(start_up);
        Ok((integrator, node_s))
    }

    /// The period map's schedule, when [`Self::extrapolate_period_map`] or
    /// [`Self::warm_start_applies`] is on and it applies: rod inertia (a massless rod is periodic within two or three periods) and a
    /// rod that cannot turn freely (a free sheet under water turns as it swims, and its period
    /// map is not defined without the rigid rotation removed), not a cantilever (its slow
    /// transient rings near the drive frequency, a pair of complex multipliers close to the
    /// unit circle; the extrapolation was not measured there). The positions drift along x for
    /// a swimmer or a free frame, along z too when it is submerged (a floating sheet's height is
    /// held by buoyancy).
    pub fn period_map_settings(&self) -> Option<PeriodMapSettings> {
        let warm = self.warm_start_applies();
        if !(self.extrapolate_period_map || warm) || !self.period_map_applies() {
            return None;
        }
        Some(PeriodMapSettings {
            period: self.period,
            drifting: self.drifting(),
            extrapolate_at: if self.extrapolate_period_map {
                DEFAULT_SCHEDULE.to_vec()
            } else {
                Vec::new()
            },
            periodic_memory_at: if warm {
                PERIODIC_MEMORY_SCHEDULE.to_vec()
            } else {
                Vec::new()
            },
            window: DEFAULT_WINDOW,
        })
    }

    /// Rod inertia on a rod that cannot turn freely and is not a cantilever (see
    /// [`Self::period_map_settings`]).
    fn period_map_applies(&self) -> bool {
        let turns_freely = matches!(self.boundary, Boundary::Free) && self.interface.is_none();
        let cantilever = matches!(self.boundary, Boundary::Cantilever { .. });
        self.mass_per_length.is_some() && !turns_freely && !cantilever
    }

    /// [`Self::warm_start`] on a run it applies to: the unsteady fluid, where the period map
    /// applies.
    pub fn warm_start_applies(&self) -> bool {
        self.warm_start && self.unsteady.is_some() && self.period_map_applies()
    }

    /// The components (x, z) of the reference node along which the motion drifts: x for a
    /// swimmer or a free frame, z too when it is submerged (a floating sheet's height is held by
    /// buoyancy).
    pub fn drifting(&self) -> [bool; 2] {
        let free = matches!(self.boundary, Boundary::Free | Boundary::FreeFrame { .. });
        [free, free && self.interface.is_none()]
    }

    /// IDA's settings for a run from `t0`: `periods` periods, `frames_per_period` frames each.
    pub fn integration_settings(&self, t0: f64) -> IntegrationSettings {
        IntegrationSettings {
            rtol: self.rtol,
            atol: self.atol,
            t_end: t0 + self.periods * self.period,
            frame_interval: self.period / self.frames_per_period as f64,
            time_scale: self.period,
            max_steps: None,
            max_order: self
                .max_order
                .unwrap_or_else(|| default_max_order(self.mass_per_length.is_some())),
            method: self.method,
            progress: self.progress,
        }
    }

    /// Refuses what cannot run: too few elements or frames, a frame as long as the sheet, a
    /// restart (`restart`) with rod inertia.
    fn check_runnable(&self, restart: bool) -> Result<(), DynamicsError> {
        if self.elements < 2 || self.frames_per_period == 0 {
            return Err(DynamicsError::Setup(format!(
                "need at least 2 elements and 1 frame per period (elements = {}, frames_per_period = {})",
                self.elements, self.frames_per_period
            )));
        }
        if let Some((_, span, _)) = self.boundary.frame() {
            // r_N - r_0 = sum h t(theta_j) has length L only for the straight sheet: held at
            // span = L the inextensible sheet cannot move, and at the flat state the end
            // constraint's Jacobian loses rank (singular consistent initial conditions).
            if span >= self.sheet.length * (1.0 - 1e-12) {
                return Err(DynamicsError::Setup(format!(
                    "frame span {span:e} m equals the sheet length {:e} m: an inextensible sheet \
                     held at its own length cannot move; use a span shorter than the length (the \
                     sheet then starts buckled)",
                    self.sheet.length
                )));
            }
        }
        if restart && self.mass_per_length.is_some() {
            return Err(DynamicsError::Setup(
                "a restart of a run with rod inertia ([solver] inertia = true) would need the \
                 node velocities and angular rates, which result frames do not store"
                    .into(),
            ));
        }
        Ok(())
    }
}

/// Amplitude A of the first buckling mode with mean(cos theta) = span / L.
fn mode_amplitude(shape: &dyn Fn(f64) -> f64, n: usize, ratio: f64) -> f64 {
    let mean_cos = |a: f64| {
        (0..n)
            .map(|j| (a * shape((j as f64 + 0.5) / n as f64)).cos())
            .sum::<f64>()
            / n as f64
    };
    bisect(0.0, 2.4, 100, |a| mean_cos(a) > ratio)
}

/// Newton solve of the static elastica of a framed sheet (see the module doc).
pub fn buckled_equilibrium(model: &mut RodModel) -> Result<Vec<f64>, DynamicsError> {
    let Some((ends, span, _)) = model.boundary.frame() else {
        return Err(DynamicsError::Setup("buckling needs a frame".into()));
    };
    let n = model.segments();
    let ratio = span / model.length;
    if !(ratio > 0.0 && ratio <= 1.0) {
        return Err(DynamicsError::Setup(format!(
            "frame span {span} m must be in (0, L = {} m]",
            model.length
        )));
    }
    let shape: Box<dyn Fn(f64) -> f64> = match ends {
        EndKind::Pinned => Box::new(|u: f64| (std::f64::consts::PI * u).cos()),
        EndKind::Clamped => Box::new(|u: f64| (2.0 * std::f64::consts::PI * u).sin()),
    };
    let a = mode_amplitude(shape.as_ref(), n, ratio);
    let theta: Vec<f64> = (0..n)
        .map(|j| a * shape((j as f64 + 0.5) / n as f64))
        .collect();
    if ratio == 1.0 {
        return Ok(theta);
    }
    let mut y = model.state_from_angles([0.0, 0.0], &theta);
    let size = y.len();
    let yp = vec![0.0; size];
    let l = model.layout;
    let mut r = vec![0.0; size];
    for _iter in 0..50 {
        model.residual(0.0, &y, &yp, &mut r)?;
        // Row x(0), z(0) (r_0' = v_0) become r_0 = origin for the static problem.
        r[l.x(0)] = y[l.x(0)];
        r[l.z(0)] = y[l.z(0)];
        let mut jac = nalgebra::DMatrix::<f64>::zeros(size, size);
        model.jacobian(0.0, 0.0, &y, &yp, &mut |row, col, v| jac[(row, col)] += v);
        for c in 0..size {
            jac[(l.x(0), c)] = 0.0;
            jac[(l.z(0), c)] = 0.0;
        }
        jac[(l.x(0), l.x(0))] = 1.0;
        jac[(l.z(0), l.z(0))] = 1.0;
        let rhs = nalgebra::DVector::from_column_slice(&r);
        let dy = jac.lu().solve(&rhs).ok_or_else(|| {
            DynamicsError::Setup("buckled-state Newton: singular Jacobian".into())
        })?;
        let mut step = 0.0f64;
        for j in 0..n {
            step = step.max(dy[l.theta(j)].abs());
        }
        for i in 0..size {
            y[i] -= dy[i];
        }
        if step < 1e-13 {
            return Ok((0..n).map(|j| y[l.theta(j)]).collect());
        }
    }
    Err(DynamicsError::Setup(
        "buckled-state Newton did not converge in 50 iterations".into(),
    ))
}
