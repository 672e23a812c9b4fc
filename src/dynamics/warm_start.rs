//! The start of a run with the water's inertia from the massless periodic state instead of
//! rest.
//!
//! A run with rod inertia and the unsteady fluid that starts from rest spends its first periods
//! on a start-up transient: the shape settles within a few periods, but the memory states of the
//! kernel's slow poles (rates down to w_lo / 10, 0.3 per drive period with the default band)
//! build up the Stokes layer's drag over many (the liquid's memory of an impulsive start, the
//! Basset force), and the swimming speed follows them. A start on the periodic orbit needs no
//! transient. This module builds an approximation of it from the massless model (resistive-force
//! drag without inertia, periodic within three periods and some hundred times cheaper per
//! period):
//!
//! 1. the massless run of the same scene over [`MASSLESS_PERIODS`] periods; its state at the last
//!    period boundary has the field's phase of t = 0 (the field is periodic; a run whose field is
//!    not, e.g. ramped, starts from rest);
//! 2. its shape (the angles), node-0 velocity and angular rates theta' become the differential
//!    unknowns of the inertial model;
//! 3. the memory states are the periodic response of each pole to the section velocities of the
//!    massless run's last period ([`MemoryKernel::periodic_states`]): the states a liquid would
//!    carry after that motion had repeated for ever.
//!
//! The massless speed is far below the inertial one (30 times on the Fig. 9 swimmer), so the
//! start is not yet periodic: alone it delays the periodic state (Fig. 9: from period 11
//! instead of 6 from rest). The replacements of the memory states at the end of periods 1 and
//! 2 by their periodic response to the run's own period at the balanced drift speed
//! ([`crate::dynamics::driver::period_map`], the private `periodic_memory` module) remove most
//! of the rest (Fig. 9: periodic from 5; README "The warm start").
//!
//! # Settling at a loose tolerance ([`settle`])
//! The replacements inside the run reset the summary's periodicity test: a run that replaces at
//! the end of period 2 is periodic from period 4 at the earliest, and what the two balances
//! leave (the shape still changes with the speed, a floating sheet's heave rings) decays over
//! a few more periods. [`settle`] instead integrates the inertial model from the massless start
//! at a tolerance loosened to [`START_UP_RTOL`], with the periodic-memory balance at the end of
//! every period, until a balance moves the drift speed by less than [`SETTLED_CHANGE`] of
//! itself and the height by less than that fraction of the displacement per period (at most
//! `[solver] start_up_periods` periods). The run itself then starts from that state with no
//! replacement, so its periodicity test reads every period from the first; the start-up
//! periods are reported as such (the run's JSON `start_up`, with their steps and wall time).
//! With Radau the start-up's integrator starts, and restarts after each balance, with a first
//! step of [`START_UP_INITIAL_STEP`] of the period instead of its own, far shorter one.
//!
//! [`MemoryKernel::periodic_states`]: crate::physics::fluid::unsteady::MemoryKernel::periodic_states
use crate::dynamics::driver::observers::Observer;
use crate::dynamics::driver::period_map::JumpKind;
use crate::dynamics::driver::{
    DynamicsError, IntegrationMethod, Integrator, StartUp, THRUST_SUBSAMPLES,
};
use crate::dynamics::layout::Layout;
use crate::dynamics::rod::RodModel;
use crate::dynamics::setup::DynamicsSetup;

/// Periods of the massless run: its motion repeats from the third (the seed's sheets).
pub const MASSLESS_PERIODS: usize = 3;

/// The sub-samples of the massless run's last period, mapped onto the inertial model's layout.
struct LastPeriod {
    /// The inertial layout to map onto.
    target: Layout,
    /// Samples from this time on are kept, s.
    from: f64,
    /// (t, y, y') in the target layout.
    samples: Vec<(f64, Vec<f64>, Vec<f64>)>,
}

impl LastPeriod {
    /// The massless (y, y') as the inertial unknowns: positions, velocities, angles and internal
    /// forces copied, the angular rates the massless theta', accelerations and memory zero.
    fn map(&self, source: Layout, y: &[f64], yp: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let l = self.target;
        let mut yi = vec![0.0; l.size()];
        let mut ypi = vec![0.0; l.size()];
        for k in 0..=l.segments {
            for (a, b) in [
                (l.x(k), source.x(k)),
                (l.z(k), source.z(k)),
                (l.vx(k), source.vx(k)),
                (l.vz(k), source.vz(k)),
            ] {
                yi[a] = y[b];
            }
            ypi[l.x(k)] = yp[source.x(k)];
            ypi[l.z(k)] = yp[source.z(k)];
        }
        for j in 0..l.segments {
            yi[l.theta(j)] = y[source.theta(j)];
            ypi[l.theta(j)] = yp[source.theta(j)];
            yi[l.omega(j)] = yp[source.theta(j)];
            yi[l.nx(j)] = y[source.nx(j)];
            yi[l.nz(j)] = y[source.nz(j)];
        }
        if l.reactions && source.reactions {
            for (a, b) in [(l.r0(), source.r0()), (l.rn(), source.rn())] {
                yi[a] = y[b];
                yi[a + 1] = y[b + 1];
            }
        }
        (yi, ypi)
    }
}

impl Observer for LastPeriod {
    fn samples_per_interval(&self) -> usize {
        THRUST_SUBSAMPLES
    }

    fn on_sample(&mut self, t: f64, _dt: f64, model: &RodModel, y: &[f64], yp: &[f64]) {
        if t >= self.from {
            let (yi, ypi) = self.map(model.layout, y, yp);
            self.samples.push((t, yi, ypi));
        }
    }
}

/// Whether the field repeats with the period (a ramped field does not): compared at a few
/// phases one and [`MASSLESS_PERIODS`] periods apart.
fn field_is_periodic(setup: &DynamicsSetup) -> bool {
    let t = setup.period;
    (0..8).all(|i| {
        let s = (i as f64 + 0.37) * t / 8.0;
        let (a, b) = (
            (setup.field)(s),
            (setup.field)(s + MASSLESS_PERIODS as f64 * t),
        );
        let scale = a[0].hypot(a[1]).max(b[0].hypot(b[1])).max(1e-300);
        (a[0] - b[0]).hypot(a[1] - b[1]) <= 1e-9 * scale
    })
}

/// A start on (near) the periodic orbit.
#[derive(Debug, Clone)]
pub struct WarmStart {
    /// A y of the inertial model's layout, its differential unknowns set.
    pub state: Vec<f64>,
    /// Wall time of building it (the massless periods, the memory states), s.
    pub wall_s: f64,
}

/// The inertial start state from the massless periodic state (module doc); None when it does
/// not apply: no unsteady fluid, a field that does not repeat, or a massless run without
/// samples.
pub fn massless_periodic_start(
    setup: &DynamicsSetup,
    model: &RodModel,
    interrupted: &dyn Fn() -> bool,
) -> Result<Option<WarmStart>, DynamicsError> {
    if model.auxiliary_term.is_none() || !model.layout.inertia || !field_is_periodic(setup) {
        return Ok(None);
    }
    let clock = std::time::Instant::now();
    let mut massless = setup.clone();
    massless.mass_per_length = None;
    massless.unsteady = None;
    massless.max_order = None;
    massless.periods = MASSLESS_PERIODS as f64;
    massless.progress = false;
    massless.extrapolate_period_map = false;
    massless.warm_start = false;
    let mut last = LastPeriod {
        target: model.layout,
        from: (MASSLESS_PERIODS as f64 - 1.0 - 1e-9) * setup.period,
        samples: Vec::new(),
    };
    massless.run_observed(None, interrupted, &mut [&mut last])?;
    let Some((_, end, _)) = last.samples.last() else {
        return Ok(None);
    };
    let mut start = end.clone();
    // The start is at the origin's drift-free position: only the shape and the rates matter.
    let l = model.layout;
    let (x0, z0) = (start[l.x(0)], start[l.z(0)]);
    let [ox, oz] = setup.initial_shape()?.0;
    let drifting = setup.drifting();
    start[l.x(0)] = if drifting[0] { ox } else { x0 };
    start[l.z(0)] = if drifting[1] { oz } else { z0 };
    model.place_nodes(&mut start);
    let motion: Vec<_> = last
        .samples
        .iter()
        .map(|(_, y, yp)| model.unpacked(y, yp))
        .collect();
    let dt = match last.samples.as_slice() {
        [first, second, ..] => second.0 - first.0,
        _ => return Ok(None),
    };
    let mut end = vec![start];
    model.set_periodic_auxiliary_states(&motion, dt, [0.0, 0.0], &mut end);
    let start = end.pop().unwrap_or_default();
    Ok(Some(WarmStart {
        state: start,
        wall_s: clock.elapsed().as_secs_f64(),
    }))
}

/// The relative tolerance of the start-up periods (the run's own when it is looser). The
/// periodicity test asks for 1e-2 of the displacement per period and 1e-3 of the shape's
/// amplitude; measured at 32 elements, runs at rtol 1e-6 from the end state of start-up
/// periods at 1e-3 were periodic from their period 2 (Fig. 9) and 4 (Table 1), as at 1e-4, their
/// 20th-period speeds 2.4e-6 and 4.7e-5 from 40-period runs from rest (at 1e-4: 2.3e-6 and
/// 3.4e-5), the balances' speed changes the same to two digits, and a start-up period at 1e-3
/// took 196 (Fig. 9) and 297 (Table 1) steps against 438 and 787 at 1e-4 (README "The
/// start-up's cost").
pub const START_UP_RTOL: f64 = 1e-3;

/// A start-up balance that moves the drift speed by less than this fraction of itself (and a
/// floating sheet's height by less than this fraction of the displacement per period) ends the
/// start-up: a fifth of the periodicity test's 1e-2 on the displacement per period.
pub const SETTLED_CHANGE: f64 = 2e-3;

/// The first step of a Radau start-up integration and of its restarts after every balance, as
/// a fraction of the period (Radau's own: 1e-6 of the sub-sample interval, 6e-9 of the
/// period). Measured on the Fig. 9 swimmer and the Table 1 sheet (32 elements, runs at rtol
/// 1e-6): Radau's start-up steps 366 and 823 with its own, 332 and 782 with 1e-3, the same
/// periods and speed changes to two digits. IDA keeps its own (1e-3 of the output interval,
/// limited by y'): 1e-3 of the period gave 1148 and 2330 steps against 1176 and 2375, inside
/// the scatter of its balances at rtol 1e-3, and took the shipped Table 1 scene's start-up from
/// 8 to 10 periods. The restart still costs: a balance changes the state, and the first frame
/// interval after it takes 13 to 30 Radau steps against 2 to 5 later in the period whatever the
/// first step (README "The start-up's cost").
pub const START_UP_INITIAL_STEP: f64 = 1e-3;

/// The start state after the start-up periods (module doc, "Settling"), and their cost; None
/// when `setup.start_up_periods` is 0, the period map does not apply, or the run is shorter
/// than two periods (it has no periodicity test to shorten, and a short check run should not
/// pay for up to `start_up_periods` periods first).
pub fn settle(
    setup: &DynamicsSetup,
    warm: &WarmStart,
    field: &dyn Fn(f64) -> [f64; 2],
    interrupted: &dyn Fn() -> bool,
) -> Result<Option<(WarmStart, StartUp)>, DynamicsError> {
    let most = setup.start_up_periods;
    let applies = most > 0 && setup.periods >= 2.0;
    let Some(mut schedule) = setup.period_map_settings().filter(|_| applies) else {
        return Ok(None);
    };
    schedule.extrapolate_at.clear();
    schedule.periodic_memory_at = (1..=most).collect();
    let mut settings = setup.integration_settings(0.0);
    let loosen = (START_UP_RTOL / setup.rtol).max(1.0);
    settings.rtol *= loosen;
    settings.atol *= loosen;
    // Room for the balance at the end of the last period (it needs two periods after it).
    settings.t_end = (most + 2) as f64 * setup.period;
    settings.progress = false;
    let mut run = Integrator::new(setup.build_model(), settings.clone())
        .with_start_state(0.0, &warm.state)
        .with_initial_step(
            (settings.method == IntegrationMethod::Radau5)
                .then_some(START_UP_INITIAL_STEP * setup.period),
        )
        .with_field(field)
        .with_interrupt(interrupted)
        .with_period_map(Some(schedule))
        .start()?;
    let (mut speed_changes, mut height_changes) = (Vec::new(), Vec::new());
    let (mut balance_wall_s, mut load_evaluations) = (0.0, Vec::new());
    let (mut periods, mut settled) = (0, false);
    while periods < most && !settled {
        periods += 1;
        run.advance_to(periods as f64 * setup.period, &mut [])?;
        let report = run.report();
        let Some(jump) = report
            .extrapolations
            .last()
            .filter(|j| j.period == periods && j.kind == JumpKind::PeriodicMemory)
        else {
            break;
        };
        speed_changes.push(jump.speed_change);
        balance_wall_s += jump.wall_s;
        load_evaluations.push(jump.load_evaluations);
        height_changes.push(jump.height_change);
        settled = jump.speed_change < SETTLED_CHANGE && jump.height_change < SETTLED_CHANGE;
    }
    let mut state = run.unknowns().to_vec();
    let model = run.model();
    let l = model.layout;
    let [ox, oz] = setup.initial_shape()?.0;
    let drifting = setup.drifting();
    if drifting[0] {
        state[l.x(0)] = ox;
    }
    if drifting[1] {
        state[l.z(0)] = oz;
    }
    model.place_nodes(&mut state);
    let report = run.finish(&mut []);
    let start_up = StartUp {
        massless_periods: MASSLESS_PERIODS,
        periods,
        rtol: settings.rtol,
        stats: report.stats,
        wall_s: report.wall_s,
        balance_wall_s,
        load_evaluations,
        massless_wall_s: warm.wall_s,
        speed_changes,
        height_changes,
        settled,
    };
    let start = WarmStart {
        state,
        wall_s: warm.wall_s,
    };
    Ok(Some((start, start_up)))
}
