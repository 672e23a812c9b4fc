//! The outcome of a dynamics run as numbers: swim velocity and speed, rotation rate, thrust,
//! periodicity, TWC of the last period, regime numbers, IDA statistics — and its JSON form
//! (the keys of `magsheet run --json`).
//!
//! It reads the frames and the few sheet, field and fluid numbers of [`SummaryInputs`], not the
//! solver: the dynamics fills the inputs (`crate::run::summary`).
use serde_json::{json, Value};

use crate::analysis::record::FrameRecord;
use crate::analysis::regime::{RegimeInputs, RegimeNumbers};
use crate::analysis::rotation::period_mean_rotation_rate;
use crate::analysis::swim::{normal_deflection, summarize, SwimSummary};
use crate::analysis::thrust_budget::{thrust_budget, ThrustBudget};
use crate::analysis::twc::{twc_summary, twc_vector, PhaseSense, TwcSummary, TwcVector};

/// What a summary needs to know besides the frames.
#[derive(Debug, Clone)]
pub struct SummaryInputs {
    /// Sheet length L, m.
    pub length: f64,
    /// Field period T, s.
    pub period: f64,
    pub frames_per_period: usize,
    /// Kinematic viscosity nu of the liquid, m^2/s.
    pub kinematic_viscosity: f64,
    /// Normal drag coefficient actually applied (half-space on water), Pa s.
    pub xi_n: f64,
    /// EI, N m^2.
    pub bending_stiffness: f64,
    /// A M, the magnetic couple per length and field, N/T.
    pub area_times_m: f64,
    /// Whether the fluid model assumes Stokes flow (RFT, SBT, Stokeslets), so that a run outside
    /// it is warned about; false for the unsteady fluid (it carries the water's inertia) and for
    /// a vacuum (`[fluid] model = "none"`: no liquid).
    pub stokes_flow_assumed: bool,
}

/// The solver's side of a finished run.
#[derive(Debug, Clone)]
pub struct SolverRecord<'a> {
    pub stats: solver_ffi::IdaStats,
    pub wall_s: f64,
    pub warnings: &'a [String],
    /// The periods at whose end the state was replaced by the period map's extrapolated fixed
    /// point, in order (`crate::dynamics::driver::period_map`): the frames before the last one
    /// are a start-up transient and the summary reads only the periods after it.
    pub extrapolated_at: &'a [usize],
    /// The periods integrated before the run's start, when it started from their end.
    pub start_up: Option<&'a StartUp>,
}

/// The periods integrated before a run's first period to bring its start near the periodic
/// state ([`crate::dynamics::warm_start::settle`]): none of their frames are the run's, but
/// they are part of its cost.
#[derive(Debug, Clone, PartialEq)]
pub struct StartUp {
    /// Massless periods of the warm start ([`crate::dynamics::warm_start::MASSLESS_PERIODS`]).
    pub massless_periods: usize,
    /// Inertial periods integrated at the loosened tolerance `rtol`.
    pub periods: usize,
    pub rtol: f64,
    /// The solver's counts of the inertial start-up periods.
    pub stats: solver_ffi::IdaStats,
    /// Wall time of the start-up periods, s (their balances included).
    pub wall_s: f64,
    /// Of which the balances at their ends, s.
    pub balance_wall_s: f64,
    /// Each balance's evaluations of the period-mean load.
    pub load_evaluations: Vec<usize>,
    /// Wall time of the massless periods and the memory states of the start before them, s.
    pub massless_wall_s: f64,
    /// Each start-up period's drift-speed change by its balance, relative to its mean speed.
    pub speed_changes: Vec<f64>,
    /// Each start-up period's height change by its balance (a floating sheet), relative to its
    /// drift displacement.
    pub height_changes: Vec<f64>,
    /// Whether the last balance moved the speed and the height by less than
    /// [`crate::dynamics::warm_start::SETTLED_CHANGE`].
    pub settled: bool,
}

impl StartUp {
    /// The `--json` object `start_up`.
    pub fn to_json(&self) -> Value {
        json!({
            "massless_periods": self.massless_periods,
            "periods": self.periods,
            "rtol": self.rtol,
            "steps": self.stats.steps,
            "wall_s": self.wall_s,
            "balance_wall_s": self.balance_wall_s,
            "load_evaluations": self.load_evaluations,
            "massless_wall_s": self.massless_wall_s,
            "speed_changes": self.speed_changes,
            "height_changes": self.height_changes,
            "settled": self.settled,
        })
    }
}

/// Why a run has no summary.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum SummaryError {
    #[error("the run is shorter than one field period: nothing to summarize")]
    TooShort,
}

/// Everything reported about a run.
#[derive(Debug, Clone)]
pub struct RunSummary {
    pub swim: SwimSummary,
    /// The turning rate from the mean angles of the last two periods, rad/s (None with fewer
    /// than two): the steady turn of a sheet whose stroke repeats in its co-rotating frame,
    /// without the wobble that the last period's ends add ([`crate::analysis::rotation`]).
    pub rotation_rate_period_mean: Option<f64>,
    /// TWC vectors of the last period (10 frames when frames_per_period is a multiple of 10).
    pub twc_vectors: Vec<TwcVector>,
    pub twc: TwcSummary,
    pub regime: RegimeNumbers,
    /// Where the mean force along the swimming direction comes from, over the last period
    /// (None when the frames carry no load impulse).
    pub budget: Option<ThrustBudget>,
    /// The scene's `[fluid] model` (set by the scene run; the frames do not tell it).
    pub fluid_model: Option<&'static str>,
    /// The periods at whose end the period map was extrapolated ([`SolverRecord`]).
    pub extrapolated_at: Vec<usize>,
    /// The periods integrated before the run's start ([`SolverRecord`]).
    pub start_up: Option<StartUp>,
    /// The run's whole periods (its frames', the transient before a jump included).
    pub periods_integrated: usize,
    pub warnings: Vec<String>,
    pub length: f64,
    pub period: f64,
    pub stats: solver_ffi::IdaStats,
    pub wall_s: f64,
}

/// The warning for start-up balances that had not settled (None when they had).
fn unsettled_warning(u: &StartUp) -> Option<String> {
    (!u.settled).then(|| {
        format!(
            "the start-up balances had not settled after {} periods (last drift-speed change \
             {:.1e}, height change {:.1e}; [solver] start_up_periods); the run started from \
             their last state",
            u.periods,
            u.speed_changes.last().copied().unwrap_or(f64::NAN),
            u.height_changes.last().copied().unwrap_or(f64::NAN)
        )
    })
}

/// Computes the summary of a finished run from its frames (at `node_s`, m).
pub fn summarize_frames(
    inputs: &SummaryInputs,
    frames: &[FrameRecord],
    node_s: &[f64],
    solver: &SolverRecord,
) -> Result<RunSummary, SummaryError> {
    let fpp = inputs.frames_per_period;
    let length = inputs.length;
    // Only the periods after the last jump: their frames start at its period boundary.
    let clean_from = solver.extrapolated_at.last().copied().unwrap_or(0);
    let periods_integrated = frames.len().saturating_sub(1) / fpp.max(1);
    let frames = frames.get(clean_from * fpp..).unwrap_or(&[]);
    if frames.is_empty() {
        return Err(SummaryError::TooShort);
    }
    let mut swim = summarize(frames, fpp, inputs.period, length).ok_or(SummaryError::TooShort)?;
    swim.periodic_from = swim.periodic_from.map(|p| p + clean_from);
    let mut warnings = solver.warnings.to_vec();
    match swim.periodic_from {
        Some(_) => {}
        None => warnings.push(format!(
            "the motion was not periodic by the end of the run (shape repeat error {:.2e}, \
             displacement change {:.2e}); the last period is reported anyway — run more periods",
            swim.shape_error, swim.displacement_change
        )),
    }
    warnings.extend(solver.start_up.and_then(unsettled_warning));
    let last_start = frames.len() - 1 - fpp;
    let stride = if fpp.is_multiple_of(10) { fpp / 10 } else { 1 };
    let twc_vectors: Vec<TwcVector> = (0..fpp)
        .step_by(stride)
        .map(|i| {
            let f = &frames[last_start + i];
            twc_vector(node_s, &normal_deflection(f, swim.axis), length)
        })
        .collect();
    let sense = PhaseSense::detect(&twc_vectors);
    let twc = twc_summary(&twc_vectors, length, sense);
    let b0 = (0..fpp)
        .map(|i| {
            let b = frames[last_start + i].field;
            (b[0] * b[0] + b[1] * b[1]).sqrt()
        })
        .fold(0.0, f64::max);
    let omega = 2.0 * std::f64::consts::PI / inputs.period;
    let regime = RegimeNumbers::new(&RegimeInputs {
        length,
        kinematic_viscosity: inputs.kinematic_viscosity,
        swim_speed: (swim.velocity[0].powi(2) + swim.velocity[1].powi(2)).sqrt(),
        omega,
        xi_n: inputs.xi_n,
        bending_stiffness: inputs.bending_stiffness,
        magnetic_couple: inputs.area_times_m * b0,
    });
    warnings.extend(regime.warnings(inputs.stokes_flow_assumed));
    let budget = thrust_budget(&frames[last_start..], swim.axis, swim.velocity, swim.thrust);
    Ok(RunSummary {
        rotation_rate_period_mean: period_mean_rotation_rate(frames, fpp, inputs.period),
        swim,
        twc_vectors,
        twc,
        regime,
        budget,
        fluid_model: None,
        extrapolated_at: solver.extrapolated_at.to_vec(),
        start_up: solver.start_up.cloned(),
        periods_integrated,
        warnings,
        length,
        period: inputs.period,
        stats: solver.stats,
        wall_s: solver.wall_s,
    })
}

impl RunSummary {
    /// The `--json` summary.
    pub fn to_json(&self) -> Value {
        let s = &self.swim;
        json!({
            "swim_velocity_m_s": s.velocity,
            "swim_speed_m_s": s.speed_along_axis,
            "swim_speed_body_lengths_s": s.speed_along_axis / self.length,
            "mean_axis": s.axis,
            "rotation_rate_rad_s": s.rotation_rate,
            "rotation_rate_period_mean_rad_s": self.rotation_rate_period_mean,
            "displacement_per_period_m": s.displacement_per_period,
            "thrust_N": s.thrust,
            "thrust_budget_N": self.budget.as_ref().map(ThrustBudget::to_json),
            "fluid_model": self.fluid_model,
            "periodic_from_period": s.periodic_from,
            "period_map_extrapolated_at_period": self.extrapolated_at,
            "start_up": self.start_up.as_ref().map(StartUp::to_json),
            "total_cost": self.total_cost_json(),
            "periodicity": {"shape_error": s.shape_error, "displacement_change": s.displacement_change},
            "period_s": self.period,
            "twc": {
                "R_nor": self.twc.r_nor,
                "epsilon": self.twc.epsilon,
                "psi": self.twc.psi,
                "R_e_m": self.twc.r_e,
                "vectors": self.twc_vectors.iter().map(|v| json!({"R_m": v.r, "phase_rad": v.phase})).collect::<Vec<_>>(),
            },
            "regime": self.regime,
            "solver": {
                "steps": self.stats.steps,
                "residual_evals": self.stats.residual_evals,
                "jacobian_evals": self.stats.jacobian_evals,
                "linear_setups": self.stats.linear_setups,
                "nonlinear_iters": self.stats.nonlinear_iters,
                "nonlinear_conv_failures": self.stats.nonlinear_conv_failures,
                "error_test_failures": self.stats.error_test_failures,
                "wall_s": self.wall_s,
            },
            "warnings": self.warnings,
        })
    }

    /// What the run cost with its start-up periods: inertial periods integrated (the run's and
    /// the start-up's; the warm start's massless periods apart), solver steps, wall time.
    fn total_cost_json(&self) -> Value {
        let run_periods = self.periods_integrated as f64;
        let (periods, steps, wall) = match &self.start_up {
            Some(u) => (
                run_periods + u.periods as f64,
                self.stats.steps + u.stats.steps,
                self.wall_s + u.wall_s,
            ),
            None => (run_periods, self.stats.steps, self.wall_s),
        };
        json!({"inertial_periods": periods, "steps": steps, "wall_s": wall,
               "massless_periods": self.start_up.as_ref().map(|u| u.massless_periods)})
    }

    /// The text line on the start-up periods (empty without them).
    fn start_up_text(&self) -> String {
        let Some(u) = &self.start_up else {
            return String::new();
        };
        format!(
            "start-up           {} periods at rtol {:.0e} before the run ({}; {} steps, {:.3} s \
             wall), after {} massless periods\n",
            u.periods,
            u.rtol,
            if u.settled { "settled" } else { "not settled" },
            u.stats.steps,
            u.wall_s,
            u.massless_periods
        )
    }

    /// Short human summary of the results (the warnings are [`Self::warnings_text`]).
    pub fn to_text(&self) -> String {
        let s = &self.swim;
        let mut out = String::new();
        let mm = |v: f64| v * 1e3;
        out.push_str(&format!(
            "swim velocity      ({:+.4}, {:+.4}) mm/s\n\
             speed along axis   {:+.4} mm/s = {:+.3} body lengths/s (towards s = L positive)\n\
             rotation rate      {:+.4e} rad/s (last period's ends){}\n\
             displacement/period ({:+.4e}, {:+.4e}) m\n",
            mm(s.velocity[0]),
            mm(s.velocity[1]),
            mm(s.speed_along_axis),
            s.speed_along_axis / self.length,
            s.rotation_rate,
            self.rotation_rate_period_mean
                .map(|w| format!(", {w:+.4e} rad/s (period-mean angles)"))
                .unwrap_or_default(),
            s.displacement_per_period[0],
            s.displacement_per_period[1]
        ));
        if let Some(t) = s.thrust {
            out.push_str(&format!(
                "thrust on frame    ({:+.4e}, {:+.4e}) N\n",
                t[0], t[1]
            ));
        }
        if let Some(b) = &self.budget {
            out.push_str(&b.to_text());
        }
        out.push_str(&self.start_up_text());
        out.push_str(&format!(
            "periodic           {}\n\
             TWC (last period)  R_nor = {:.4}, epsilon = {:.3}, psi = {:.3}, R_e = {:.1} µm\n\
             regime             Re = {:.3e}, omega L^2/nu = {:.3e}, Sp = {:.3}, Mn = {:.3}\n\
             IDA                {} steps, {} residuals, {} Jacobians, {} Newton iterations, {} error-test failures, {:.3} s wall\n",
            match (s.periodic_from, self.extrapolated_at.last()) {
                (Some(p), None) => format!("from period {p}"),
                (Some(p), Some(e)) => format!(
                    "from period {p} (state replaced at the end of period {e}: the warm start's \
                     periodic memory or the period map's extrapolated fixed point; the periods \
                     before are a start-up transient)"
                ),
                (None, _) => "not reached".into(),
            },
            self.twc.r_nor,
            self.twc.epsilon,
            self.twc.psi,
            self.twc.r_e * 1e6,
            self.regime.reynolds,
            self.regime.frequency_reynolds,
            self.regime.sperm_number,
            self.regime.magnetoelastic_number,
            self.stats.steps,
            self.stats.residual_evals,
            self.stats.jacobian_evals,
            self.stats.nonlinear_iters,
            self.stats.error_test_failures,
            self.wall_s
        ));
        out
    }

    /// The run's warnings, one `warning: ...` line each (empty without warnings); the command
    /// line prints them on stderr, apart from the results of [`Self::to_text`].
    pub fn warnings_text(&self) -> String {
        self.warnings
            .iter()
            .map(|w| format!("warning: {w}\n"))
            .collect()
    }
}
