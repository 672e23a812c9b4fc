//! The time scales of a set-up run, and what they say when IDA fails: a run whose scene holds
//! an extreme but finite value (a modulus in the wrong unit, a density of 1e-9 kg/m^3) fails
//! deep inside the integrator ("IDA failed at t = 2e-17 s"), naming no key. [`TimeScales`]
//! computes, from the set-up run alone, the scales IDA must resolve and turns the ones far from
//! the field period into a hint that names the scene keys behind them.
//!
//! For a rod of length L, N elements, bending stiffness EI = E W T^3 / 12, normal drag per
//! length xi_n (Pa s) and mass per length m (kg/m: rho W T, plus the water's added mass
//! m_a = (pi/4) rho_f W^2 with the unsteady fluid), driven at f = 1/T_f:
//!
//! - the viscous bending relaxation of the whole sheet, tau_b = xi_n L^4 / EI (the sperm number
//!   is Sp = (2 pi tau_b / T_f)^(1/4)); the fastest mode the mesh holds relaxes in
//!   tau_b (1 / (pi N))^4, which IDA's implicit steps pass over without resolving;
//! - with rod inertia, the momentum relaxation tau_m = m / xi_n, and the first cantilever-like
//!   bending mode omega_1 = (beta_1 / L)^2 sqrt(EI / m), beta_1 = 1.8751 (Euler-Bernoulli).
//!   A mode that rings (omega_1 tau_m >> 1) far above the drive (omega_1 T_f >> 2 pi) must be
//!   followed step by step, about 20 steps per ring, so a run needs ~ 20 omega_1 T_f / (2 pi)
//!   steps per period; a tau_m many orders below the period makes the inertial terms
//!   negligible but the equations stiff and badly scaled (IDA's Newton then fails at the first
//!   steps).
//!
//! The thresholds (1e-6 of a period for tau_m, 1e3 drive periods per ring and a ring that lasts
//! beyond one mode period) mark where the scale is the likely cause; the hint states the numbers
//! so a user can judge.
//!
//! [`failure_advice`] is the one hint of a failed run, shared by `run`, `response`, the sweeps
//! and Python: what to change in the scene's `[solver]` section for the solver's return code,
//! with the time-scale hint above it when one stands out.
use std::f64::consts::PI;

use crate::dynamics::driver::DynamicsError;
use crate::dynamics::setup::DynamicsSetup;

/// Euler-Bernoulli first clamped-free eigenvalue beta_1 L.
const BETA_1: f64 = 1.875_104_068_711_961;

/// The time scales of a set-up run (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeScales {
    /// Field period T_f, s.
    pub period: f64,
    /// Viscous bending relaxation xi_n L^4 / EI, s.
    pub bending_relaxation: f64,
    /// Momentum relaxation m / xi_n, s (with rod inertia).
    pub momentum_relaxation: Option<f64>,
    /// First bending mode's angular frequency omega_1, rad/s (with rod inertia).
    pub first_mode: Option<f64>,
}

impl TimeScales {
    /// The scales of `setup` (its effective RFT drag stands for any fluid model's normal drag).
    pub fn of(setup: &DynamicsSetup) -> TimeScales {
        let l = setup.sheet.length;
        let ei = setup.sheet.bending_stiffness();
        let xi_n = setup.effective_drag().xi_n;
        let mass = setup
            .mass_per_length
            .map(|m| m + setup.unsteady.as_ref().map_or(0.0, |u| u.added_mass()));
        TimeScales {
            period: setup.period,
            bending_relaxation: xi_n * l.powi(4) / ei,
            momentum_relaxation: mass.map(|m| m / xi_n),
            first_mode: mass.map(|m| (BETA_1 / l).powi(2) * (ei / m).sqrt()),
        }
    }

    /// What in the scene makes the run hard to integrate, naming the keys; None when no scale
    /// stands out.
    pub fn hint(&self) -> Option<String> {
        let mut causes = Vec::new();
        if let Some(tau_m) = self.momentum_relaxation {
            if tau_m < 1e-6 * self.period {
                causes.push(format!(
                    "the sheet's momentum relaxes in m/xi_n = {tau_m:.3e} s, {:.1e} of a field \
                     period: its inertia is negligible but makes the equations stiff and badly \
                     scaled; check [sheet] density (and its unit) or set [solver] inertia = false",
                    tau_m / self.period
                ));
            }
        }
        if let (Some(w1), Some(tau_m)) = (self.first_mode, self.momentum_relaxation) {
            let drive_periods_per_ring = w1 * self.period / (2.0 * PI);
            if drive_periods_per_ring > 1e3 && w1 * tau_m > 2.0 * PI {
                causes.push(format!(
                    "the first bending mode rings at {:.3e} Hz, {drive_periods_per_ring:.1e} times \
                     the field frequency, and lasts {:.1e} of its own periods: IDA follows each \
                     ring, about {:.0e} steps per field period; check [sheet] youngs_modulus, \
                     thickness and density (and their units), or raise [solver] frames_per_period \
                     (the step cap holds per frame interval)",
                    w1 / (2.0 * PI),
                    w1 * tau_m / (2.0 * PI),
                    20.0 * drive_periods_per_ring
                ));
            }
        }
        if causes.is_empty() {
            return None;
        }
        Some(format!(
            "time scales of this scene: field period {:.3e} s, viscous bending relaxation \
             xi_n L^4/EI = {:.3e} s{}; {}",
            self.period,
            self.bending_relaxation,
            match (self.momentum_relaxation, self.first_mode) {
                (Some(t), Some(w)) => format!(
                    ", momentum relaxation m/xi_n = {t:.3e} s, first bending mode {:.3e} Hz",
                    w / (2.0 * PI)
                ),
                _ => String::new(),
            },
            causes.join("; ")
        ))
    }
}

/// What to change when a run fails with `e` (None for a failure no scene change mends: an
/// interrupt, an output error): the time-scale hint ([`TimeScales::hint`]) and the solver hint
/// (`solver_hint`; IDA's return code picks it, Radau's failures get the generic one).
pub fn failure_advice(e: &DynamicsError, setup: &DynamicsSetup) -> Option<String> {
    let code = match e {
        DynamicsError::Ida { source, .. } => Some(match source {
            solver_ffi::IdaError::Ida { name, .. } => *name,
            _ => "",
        }),
        DynamicsError::Radau { .. } => Some(""),
        DynamicsError::Setup(_) => None,
        _ => return None,
    };
    let scales = TimeScales::of(setup).hint();
    match (code.map(|c| solver_hint(c, setup)), scales) {
        (Some(h), Some(s)) => Some(format!("{s}\n{h}")),
        (Some(h), None) => Some(h),
        (None, s) => s,
    }
}

/// What to change when IDA stops (`code`: the name of its return code): the step cap for
/// IDA_TOO_MUCH_WORK, the tolerance and the mesh otherwise, with the scene's current values.
fn solver_hint(code: &str, setup: &DynamicsSetup) -> String {
    let current = format!(
        "now [solver] rtol = {:e}, elements = {}, frames_per_period = {}",
        setup.rtol, setup.elements, setup.frames_per_period
    );
    if setup.rtol < 1e-10 {
        format!(
            "[solver] rtol = {:e} is near round-off: IDA cannot meet it and its steps collapse; \
             1e-6 to 1e-8 is accurate for the summaries ({current})",
            setup.rtol
        )
    } else if code == "IDA_TOO_MUCH_WORK" {
        format!(
            "IDA reached its cap of steps between two frames: more [solver] frames_per_period \
             (shorter intervals, the same cap each) lets it through; if the steps are tiny \
             because the motion is stiff, more elements or a looser rtol help more ({current})"
        )
    } else {
        format!(
            "the step size collapsed: a tighter [solver] rtol (IDA then follows the motion with \
             smaller, safer steps), more [solver] elements (a coarse rod can kink), or more \
             frames_per_period (the step cap is per frame interval) usually get a run through \
             ({current})"
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scales(period: f64, tau_m: Option<f64>, w1: Option<f64>) -> TimeScales {
        TimeScales {
            period,
            bending_relaxation: 1e-2,
            momentum_relaxation: tau_m,
            first_mode: w1,
        }
    }

    #[test]
    fn an_ordinary_inertial_run_gets_no_hint() {
        // The Fig. 10 sheet at 10 Hz, density 2000 kg/m^3: tau_m ~ 1e-2 s, f_1 ~ 5 Hz.
        assert_eq!(scales(0.1, Some(1e-2), Some(30.0)).hint(), None);
        assert_eq!(scales(0.1, None, None).hint(), None);
    }

    #[test]
    fn a_vanishing_mass_names_the_density() {
        let h = scales(0.1, Some(5e-15), Some(1e12)).hint().unwrap();
        assert!(
            h.contains("[sheet] density") && h.contains("5.000e-15 s"),
            "{h}"
        );
        // a ring that dies within one of its periods is not named
        assert!(!h.contains("rings"), "{h}");
    }

    #[test]
    fn a_ringing_stiff_mode_names_the_modulus() {
        let h = scales(0.1, Some(1e-2), Some(4.4e6)).hint().unwrap();
        assert!(
            h.contains("[sheet] youngs_modulus") && h.contains("7.003e5 Hz"),
            "{h}"
        );
    }

    #[test]
    fn first_mode_is_euler_bernoulli() {
        // omega_1 = (1.8751/L)^2 sqrt(EI/m): the 2.2 mm, E = 0.165 MPa, rho = 2000 sheet.
        let (l, w, t, e, rho): (f64, f64, f64, f64, f64) =
            (2.2e-3, 0.66e-3, 0.03e-3, 0.165e6, 2000.0);
        let ei = e * w * t.powi(3) / 12.0;
        let m = rho * w * t;
        let w1 = (BETA_1 / l).powi(2) * (ei / m).sqrt();
        // f_1 = 0.5596 / L^2 sqrt(EI/m) (the textbook constant beta_1^2 / (2 pi)).
        let f1 = 0.559_6 / (l * l) * (ei / m).sqrt();
        assert!((w1 / (2.0 * PI) - f1).abs() < 1e-4 * f1);
    }
}
