//! Frequency response of a driven sheet (`magsheet response`): one run per drive frequency to a
//! periodic state, the tip's harmonic at the drive frequency ([`crate::analysis::response`]),
//! and the resonance fitted to the amplitudes.
//!
//! Each frequency runs from rest until its motion repeats, by the periodicity test of the
//! dynamics run ([`crate::analysis::swim`]: the body-frame shape one period later within
//! [`SHAPE_PERIODICITY_TOL`] of the shape's angular amplitude, and, the cantilever being held,
//! every node back to its place one period before within 1e-2 of its excursion over the
//! period), or until a cap of `max_periods` periods. The test is applied at every frame of the
//! last period against the frame one period before, not only at the period's start: near a
//! resonance the start-up transient rings at nearly the drive frequency, so a test at one phase
//! of the period can meet it at a zero crossing every time. The last period then gives the
//! harmonic. The transient of a resonance of quality Q decays by exp(-pi / Q) per period; its
//! change over one period is then about (pi / Q) of what is left of it, so the test leaves a
//! remnant of about (Q / pi) 1e-3 of the shape's amplitude, and a run from rest needs about
//! (Q / pi) ln(Q / (pi 1e-3)) periods (26 for Q = 16). A frequency that reaches the cap is
//! reported as not periodic.
use rayon::prelude::*;

use crate::analysis::record::FrameRecord;
use crate::analysis::regime::{BladeRegime, FluidAssumption};
use crate::analysis::response::{
    fit_resonance, harmonic, sampled_peak, Resonance, Response, ResponsePoint,
};
use crate::analysis::swim::{
    periodicity_at, PeriodicityCheck, DISPLACEMENT_PERIODICITY_TOL, SHAPE_PERIODICITY_TOL,
};
use crate::assemble::dynamics_setup::{setup_from_scene, SceneSetupError};
use crate::dynamics::driver::observers::Observer;
use crate::dynamics::driver::DynamicsError;
use crate::dynamics::setup::DynamicsSetup;
use crate::dynamics::time_scales::failure_advice;
use crate::names::Named;
use crate::physics::fluid::unsteady::BladeImpedance;
use crate::scene::{FieldKind, Scene};

/// Periods run at most per frequency unless the caller gives another cap: enough for a
/// resonance of Q up to about 60 by the estimate of the module doc.
pub const DEFAULT_MAX_PERIODS: usize = 200;

/// The fewest periods a frequency runs: the test of the last period compares it with the one
/// before, whose displacement is compared with the one before that.
pub const MIN_PERIODS: usize = 3;

/// Why a response could not be computed.
#[derive(thiserror::Error, Debug)]
pub enum ResponseError {
    #[error("{origin}: `magsheet response` drives the sheet with `[field] kind = \"oscillating\"` (got {kind})")]
    NotOscillating { origin: String, kind: &'static str },
    #[error("frequency {0} Hz: frequencies must be positive and finite")]
    BadFrequency(f64),
    #[error("the cap on periods per frequency must be at least {MIN_PERIODS} (got {0}): the last period is measured and compared with the two before")]
    TooFewPeriods(usize),
    #[error("{origin}: `[solver] frames_per_period` = {frames}: the harmonic of a period needs at least 3 frames per period")]
    TooFewFrames { origin: String, frames: usize },
    #[error("the set-up of the run at {frequency} Hz failed")]
    Setup {
        frequency: f64,
        #[source]
        source: SceneSetupError,
    },
    #[error("the run at {frequency} Hz failed")]
    Run {
        frequency: f64,
        #[source]
        source: Box<DynamicsError>,
        /// What to change in the scene ([`failure_advice`]), if a change can mend it.
        advice: Option<String>,
    },
}

/// Runs `scene` (an oscillating field) at each frequency to its periodic state, at most
/// `max_periods` periods, `jobs` at a time.
pub fn frequency_response(
    scene: &Scene,
    frequencies: &[f64],
    max_periods: usize,
    jobs: usize,
    interrupted: &(dyn Fn() -> bool + Sync),
) -> Result<Response, ResponseError> {
    let FieldKind::Oscillating { angle, .. } = scene.field.kind else {
        return Err(ResponseError::NotOscillating {
            origin: scene.origin.clone(),
            kind: scene.field.kind.name().name(),
        });
    };
    if let Some(&f) = frequencies.iter().find(|f| !(**f > 0.0 && f.is_finite())) {
        return Err(ResponseError::BadFrequency(f));
    }
    if max_periods < MIN_PERIODS {
        return Err(ResponseError::TooFewPeriods(max_periods));
    }
    if scene.solver.frames_per_period < 3 {
        return Err(ResponseError::TooFewFrames {
            origin: scene.origin.clone(),
            frames: scene.solver.frames_per_period,
        });
    }
    let run_one =
        |&frequency: &f64| response_point(scene, angle, frequency, max_periods, interrupted);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .expect("a thread pool of a few threads");
    let results: Vec<_> = pool.install(|| frequencies.par_iter().map(run_one).collect());
    let mut points = Vec::new();
    let mut warnings: Vec<String> = Vec::new();
    for r in results {
        let (p, w) = r?;
        for w in w {
            if !warnings.contains(&w) {
                warnings.push(w);
            }
        }
        if !p.periodic {
            warnings.push(not_periodic_warning(&p));
        }
        points.push(p);
    }
    let f: Vec<f64> = points.iter().map(|p| p.frequency).collect();
    let a: Vec<f64> = points.iter().map(|p| p.tip.amplitude).collect();
    let resonance = fit_resonance(&f, &a);
    warnings.extend(resonance.and_then(|r| outside_warning(&r, &f)));
    let peak = sampled_peak(&f, &a);
    if peak.is_none() && f.len() >= 3 {
        warnings.push(
            "the largest tip amplitude is at an end of the frequencies run: the amplitude peak \
             is not inside the sweep"
                .into(),
        );
    }
    Ok(Response {
        points,
        resonance,
        peak,
        warnings,
    })
}

fn not_periodic_warning(p: &ResponsePoint) -> String {
    format!(
        "{} Hz: not periodic after {} periods (over the last period the shape repeats to {:.1e} \
         of its amplitude, the test asks below {SHAPE_PERIODICITY_TOL:.0e}; its place by \
         {:.1e}, below {DISPLACEMENT_PERIODICITY_TOL:.0e}): its amplitude and phase still carry the start-up transient; \
         allow more periods",
        p.frequency, p.periods, p.periodicity.shape_error, p.periodicity.displacement_change
    )
}

/// Keeps the frames and ends the run at the first whole period (from [`MIN_PERIODS`] on) all
/// of whose frames pass the periodicity test against the frame one period before (also the
/// end of each run of `magsheet mill`, [`crate::study::mill`]).
pub struct UntilPeriodic {
    frames_per_period: usize,
    length: f64,
    frames: Vec<FrameRecord>,
    /// The test over the last whole period (the worst of its frames), once there is one.
    last_period: Option<PeriodicityCheck>,
}

impl UntilPeriodic {
    /// A watch of a run with `frames_per_period` frames per period of a sheet of `length` m.
    pub fn new(frames_per_period: usize, length: f64) -> UntilPeriodic {
        UntilPeriodic {
            frames_per_period,
            length,
            frames: Vec::new(),
            last_period: None,
        }
    }

    /// Whole periods seen so far.
    pub fn periods(&self) -> usize {
        self.frames.len().saturating_sub(1) / self.frames_per_period
    }

    /// The test over the last whole period (the worst of its frames), once there is one.
    pub fn last_period(&self) -> Option<PeriodicityCheck> {
        self.last_period
    }
}

impl Observer for UntilPeriodic {
    fn on_frame(&mut self, frame: &mut FrameRecord) -> Result<(), DynamicsError> {
        self.frames.push(frame.clone());
        let (n, per) = (self.frames.len() - 1, self.frames_per_period);
        if n % per == 0 && n / per >= MIN_PERIODS {
            // Frames (P - 1) per + k, k = 1..=per, of the period P = n / per just completed.
            let p = n / per - 1;
            self.last_period = (1..=per)
                .map(|k| periodicity_at(&self.frames, per, p, k, self.length))
                .reduce(PeriodicityCheck::worst);
        }
        Ok(())
    }

    fn has_seen_enough(&self) -> bool {
        self.last_period.is_some_and(|c| c.holds())
    }
}

/// One frequency: the run from rest to its periodic state (or `max_periods`), the tip's
/// harmonic over the last period; with the run's warnings.
fn response_point(
    scene: &Scene,
    angle: f64,
    frequency: f64,
    max_periods: usize,
    interrupted: &(dyn Fn() -> bool + Sync),
) -> Result<(ResponsePoint, Vec<String>), ResponseError> {
    let mut sc = scene.clone();
    sc.field.kind = FieldKind::Oscillating { angle, frequency };
    sc.solver.periods = max_periods as f64;
    let (mut setup, mut warnings) =
        setup_from_scene(&sc).map_err(|source| ResponseError::Setup { frequency, source })?;
    setup.progress = false;
    // The watch reads every frame from rest: a jump of the state would end a period in it. (A
    // cantilever's slow transient is a ringing pair of complex multipliers near the drive
    // frequency; the period map's extrapolation was not measured on it.)
    setup.extrapolate_period_map = false;
    let per = sc.solver.frames_per_period;
    let mut watch = UntilPeriodic::new(per, setup.sheet.length);
    let run = setup
        .run_observed(None, &|| interrupted(), &mut [&mut watch])
        .map_err(|source| ResponseError::Run {
            frequency,
            advice: failure_advice(&source, &setup),
            source: Box::new(source),
        })?;
    let periods = (watch.frames.len() - 1) / per;
    let last = &watch.frames[(periods - 1) * per..periods * per];
    let times: Vec<f64> = last.iter().map(|f| f.time).collect();
    let z: Vec<f64> = last.iter().map(|f| *f.z.last().unwrap_or(&0.0)).collect();
    let (Some(tip), Some(periodicity)) = (harmonic(&times, &z, 1.0 / frequency), watch.last_period)
    else {
        return Err(ResponseError::TooFewFrames {
            origin: scene.origin.clone(),
            frames: per,
        });
    };
    let (blade, assumption) = (
        blade_regime(&sc, frequency, tip.amplitude),
        fluid_assumption(&setup),
    );
    warnings.extend(
        blade
            .warnings(assumption)
            .into_iter()
            .map(|w| format!("{frequency} Hz: {w}")),
    );
    warnings.extend(blade.shape_warning(assumption));
    Ok((
        ResponsePoint {
            frequency,
            tip,
            periods,
            periodicity,
            periodic: periodicity.holds(),
            wall_s: run.report.wall_s,
            steps: run.report.stats.steps as u64,
        },
        warnings,
    ))
}

/// The blade numbers of the sheet driven at `frequency` with a tip amplitude `amplitude` (m).
fn blade_regime(scene: &Scene, frequency: f64, amplitude: f64) -> BladeRegime {
    let sheet = &scene.sheet;
    let blade = BladeImpedance {
        fluid_density: scene.environment.fluid_density,
        viscosity: scene.environment.dynamic_viscosity(),
        width: sheet.width,
        immersion: 1.0, // Re_w does not depend on it
    };
    let omega = 2.0 * std::f64::consts::PI * frequency;
    BladeRegime::new(blade.reynolds(omega), sheet.length, sheet.width, amplitude)
}

/// What the run's fluid model assumes of the liquid (as `magsheet run` decides whether its
/// regime check applies).
fn fluid_assumption(setup: &DynamicsSetup) -> FluidAssumption {
    if setup.is_vacuum() {
        FluidAssumption::NoLiquid
    } else if setup.unsteady.is_some() {
        FluidAssumption::StripLaw
    } else {
        FluidAssumption::StokesFlow
    }
}

/// A warning when the fitted resonance lies outside the frequencies `f` that were run.
fn outside_warning(r: &Resonance, f: &[f64]) -> Option<String> {
    let (lo, hi) = f
        .iter()
        .fold((f64::MAX, 0.0f64), |(l, h), &x| (l.min(x), h.max(x)));
    (r.frequency < lo || r.frequency > hi).then(|| {
        format!(
            "the fitted resonance {:.4e} Hz lies outside the frequencies run ({lo} to {hi} Hz)",
            r.frequency
        )
    })
}

/// Refuses more than [`crate::limits::MAX_FREQUENCIES`] frequencies, before the list is built.
pub fn check_frequency_count(n: usize) -> Result<(), String> {
    let max = crate::limits::MAX_FREQUENCIES;
    if n > max {
        return Err(format!(
            "{n} frequencies, more than the {max} one command runs (each is a dynamics run of \
             several periods); split the range over several commands"
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Frames of a held rod (fixed nodes, so no displacement) whose angles are
    /// theta_j = 0.1 sin(2 pi t + j) + ring(t) sin(2 pi t) (j/7)^2 (a bending transient: a
    /// uniform one would be a rigid rotation, which the test removes), `per` frames per period
    /// T = 1.
    fn feed(watch: &mut UntilPeriodic, ring: &dyn Fn(f64) -> f64, periods: usize) -> Option<usize> {
        let per = watch.frames_per_period;
        for i in 0..=periods * per {
            let t = i as f64 / per as f64;
            let w = 2.0 * std::f64::consts::PI * t;
            let mut frame = FrameRecord {
                time: t,
                field: [0.0, 0.0],
                x: (0..=8).map(|k| k as f64 / 8.0).collect(),
                z: vec![0.0; 9],
                vx: vec![0.0; 9],
                vz: vec![0.0; 9],
                theta: (0..8)
                    .map(|j| 0.1 * (w + j as f64).sin() + ring(t) * w.sin() * (j * j) as f64 / 49.0)
                    .collect(),
                frame_force: None,
                frame_impulse: None,
                load_impulse: None,
            };
            watch.on_frame(&mut frame).unwrap();
            if watch.has_seen_enough() {
                return Some(i / per);
            }
        }
        None
    }

    fn watch() -> UntilPeriodic {
        UntilPeriodic::new(8, 1.0)
    }

    #[test]
    fn stops_at_the_first_period_that_repeats_the_one_before() {
        // A start-up disturbance that ends at t = 2: period 3 still differs from period 2 at its
        // first frames, period 4 repeats period 3 exactly.
        let ring = |t: f64| if t < 2.0 { 0.05 * (2.0 - t) } else { 0.0 };
        assert_eq!(feed(&mut watch(), &ring, 10), Some(4));
    }

    #[test]
    fn a_transient_ringing_at_the_drive_frequency_is_seen_between_whole_periods() {
        // ring(t) sin(2 pi t) vanishes at every whole period, where the run's test looks: that
        // test passes from period 2 on, the test over every frame of the period does not until
        // the ring has decayed, |ring(P) - ring(P - 1)| ~ 0.05 * 0.3 e^{-0.3 P} < 1e-3 * 0.1
        // near P = 17.
        let ring = |t: f64| 0.05 * (-0.3 * t).exp();
        let mut w = watch();
        let stop = feed(&mut w, &ring, 40).unwrap();
        assert!(
            periodicity_at(&w.frames, 8, 2, 0, 1.0).holds(),
            "at whole periods the ring is invisible"
        );
        assert!((15..=19).contains(&stop), "stopped at period {stop}");
        // The cap: not reached within 10 periods.
        assert_eq!(feed(&mut watch(), &ring, 10), None);
    }
}
