//! Dimensionless numbers that say whether a run is inside the model's range:
//!
//! - Reynolds number Re = |U| L / nu (U the swim speed; the wave speed L f when that is larger),
//! - frequency Reynolds number Re_omega = omega L^2 / nu,
//! - sperm number Sp = L (xi_n omega / EI)^(1/4) (viscous against elastic forces; Sp ~ 1..4 gives
//!   travelling waves, Sp >> 1 confines the wave to the driven end),
//! - magnetoelastic number Mn = A M B L^2 / EI (magnetic against elastic couples).
//!
//! Stokes flow (no inertia in the liquid) needs Re << 1 and Re_omega << 1; outside that the
//! resistive-force / Stokeslet drags are only indicative, and [`RegimeNumbers::warnings`] says so.
//!
//! A blade oscillating across its width (the cantilever of `magsheet response`) has its own
//! numbers, [`BladeRegime`]: with W its width, L its length, A the tip amplitude, omega the drive,
//!
//! - Sader's frequency Reynolds number Re_w = omega W^2 / (4 nu) (the width's, the law of
//!   `magsheet_physics::fluid::unsteady::BladeImpedance::reynolds`): the massless models need
//!   Re_w << 1 (warned above 0.1, where the Stokes layer sqrt(2 nu / omega) = W / sqrt(2 Re_w)
//!   is already down to about two widths, against the many widths Stokes flow assumes), and
//!   Sader's rational fit of the rectangular blade holds over 1e-6 <= Re_w <= 1e4 (Sader 1998,
//!   Eq. 21; held at its ends beyond);
//! - the aspect ratio L / W: Sader's law is a 2-D strip law, each section loaded as a section of
//!   an infinitely long blade, which needs L >> W (the flow round the tip and the ends, over
//!   about a width, is missing; warned below L / W = 3, where that end region is a third of the
//!   blade: a judgement of where "long" ends, not a measured error);
//! - the Keulegan-Carpenter number KC = 2 pi A / W: the law is linear in the motion, which needs
//!   the amplitude small against the width (the convective terms and the vortex shedding at the
//!   edges grow with KC; warned above KC = 0.5).
use crate::physics::fluid::unsteady::SADER_FIT_RANGE;
use serde::Serialize;

/// The four regime numbers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RegimeNumbers {
    pub reynolds: f64,
    pub frequency_reynolds: f64,
    pub sperm_number: f64,
    pub magnetoelastic_number: f64,
}

/// Inputs of [`RegimeNumbers::new`], SI.
#[derive(Debug, Clone, Copy)]
pub struct RegimeInputs {
    pub length: f64,
    pub kinematic_viscosity: f64,
    pub swim_speed: f64,
    /// Field angular frequency omega = 2 pi f, rad/s (0 for a constant field).
    pub omega: f64,
    pub xi_n: f64,
    pub bending_stiffness: f64,
    /// A M B: magnetic couple scale per length, N.
    pub magnetic_couple: f64,
}

impl RegimeNumbers {
    pub fn new(i: &RegimeInputs) -> RegimeNumbers {
        let wave_speed = i.length * i.omega / (2.0 * std::f64::consts::PI);
        let u = i.swim_speed.abs().max(wave_speed);
        RegimeNumbers {
            reynolds: u * i.length / i.kinematic_viscosity,
            frequency_reynolds: i.omega * i.length * i.length / i.kinematic_viscosity,
            sperm_number: i.length * (i.xi_n * i.omega / i.bending_stiffness).powf(0.25),
            magnetoelastic_number: i.magnetic_couple * i.length * i.length / i.bending_stiffness,
        }
    }

    /// Warnings when the run is outside Stokes flow and its fluid model assumes Stokes flow
    /// (`stokes_flow_assumed`: RFT, SBT, Stokeslets); the unsteady fluid is made for this regime,
    /// and a vacuum has no liquid to be outside Stokes flow.
    pub fn warnings(&self, stokes_flow_assumed: bool) -> Vec<String> {
        let mut w = Vec::new();
        if stokes_flow_assumed && (self.reynolds > 0.1 || self.frequency_reynolds > 1.0) {
            w.push(outside_stokes_flow(&format!(
                "Re = {:.3e}, omega L^2/nu = {:.3e} (both should be << 1)",
                self.reynolds, self.frequency_reynolds
            )));
        }
        w
    }
}

/// The warning of a massless fluid model used outside Stokes flow, `numbers` saying by how much.
fn outside_stokes_flow(numbers: &str) -> String {
    format!(
        "outside Stokes flow: {numbers}; the liquid's inertia is neglected, so speeds and forces \
         are indicative only; use [fluid] model = \"unsteady\" with [sheet] density (it moves \
         the water with the sheet: added mass, Stokes layer, Lighthill's reactive thrust; for the \
         seed's floating sheets at 40 Hz it raises the swim speed 17 to 32 times)"
    )
}

/// What a fluid model assumes of the liquid, for [`BladeRegime::warnings`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FluidAssumption {
    /// RFT, SBT, Stokeslets: no inertia in the liquid.
    StokesFlow,
    /// The unsteady fluid: Sader's 2-D strip law, linear in the motion.
    StripLaw,
    /// A vacuum: no liquid, nothing to be outside of.
    NoLiquid,
}

/// Above this Re_w the massless models are warned (module doc).
const MASSLESS_MAX_WIDTH_REYNOLDS: f64 = 0.1;
/// Below this L / W the strip law is warned (module doc).
const STRIP_MIN_ASPECT_RATIO: f64 = 3.0;
/// Above this KC the strip law is warned (module doc).
const STRIP_MAX_KEULEGAN_CARPENTER: f64 = 0.5;

/// How the strip law's warnings begin.
const STRIP: &str = "outside the strip law's range: Sader's load on a blade";

/// The numbers of a blade oscillating across its width (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BladeRegime {
    /// Re_w = omega W^2 / (4 nu).
    pub width_reynolds: f64,
    /// L / W.
    pub aspect_ratio: f64,
    /// KC = 2 pi A / W.
    pub keulegan_carpenter: f64,
}

impl BladeRegime {
    /// From Re_w (`BladeImpedance::reynolds`), the length, width and amplitude A (m).
    pub fn new(width_reynolds: f64, length: f64, width: f64, amplitude: f64) -> BladeRegime {
        BladeRegime {
            width_reynolds,
            aspect_ratio: length / width,
            keulegan_carpenter: 2.0 * std::f64::consts::PI * amplitude / width,
        }
    }

    /// Warnings when the blade's motion (Re_w, KC) is outside the range of the model that makes
    /// `assumption`; its shape is [`Self::shape_warning`].
    pub fn warnings(&self, assumption: FluidAssumption) -> Vec<String> {
        let mut w = Vec::new();
        match assumption {
            FluidAssumption::NoLiquid => {}
            FluidAssumption::StokesFlow => {
                if self.width_reynolds > MASSLESS_MAX_WIDTH_REYNOLDS {
                    w.push(outside_stokes_flow(&format!(
                        "Re_w = omega W^2/(4 nu) = {:.3e} (should be << 1)",
                        self.width_reynolds
                    )));
                }
            }
            FluidAssumption::StripLaw => self.strip_law_warnings(&mut w),
        }
        w
    }

    /// A warning when the strip law is used on a blade too short for it (L/W, module doc).
    pub fn shape_warning(&self, assumption: FluidAssumption) -> Option<String> {
        (assumption == FluidAssumption::StripLaw && self.aspect_ratio < STRIP_MIN_ASPECT_RATIO)
            .then(|| {
                format!(
                    "{STRIP} needs it long against its width (L/W >> 1), here L/W = {:.2}: the \
                     flow round its ends is missing",
                    self.aspect_ratio
                )
            })
    }

    fn strip_law_warnings(&self, w: &mut Vec<String>) {
        let strip = STRIP;
        let (low, high) = SADER_FIT_RANGE;
        if !(low..=high).contains(&self.width_reynolds) {
            w.push(format!(
                "{strip} is fitted over {low:e} <= Re_w <= {high:e}, here Re_w = omega W^2/(4 nu) \
                 = {:.3e}: it is held at the end of the fit",
                self.width_reynolds
            ));
        }
        if self.keulegan_carpenter > STRIP_MAX_KEULEGAN_CARPENTER {
            w.push(format!(
                "{strip} is linear in the motion, which needs the amplitude small against the \
                 width, here KC = 2 pi A/W = {:.3} (should be << 1): the damping of the \
                 edges' vortices is missing",
                self.keulegan_carpenter
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table1_sheet_at_40_hz_is_outside_stokes_flow() {
        // omega L^2 / nu = 2 pi 40 * (4.59e-3)^2 / 1e-6 = 5295.
        let r = RegimeNumbers::new(&RegimeInputs {
            length: 4.59e-3,
            kinematic_viscosity: 1e-6,
            swim_speed: 0.0,
            omega: 2.0 * std::f64::consts::PI * 40.0,
            xi_n: 4e-3,
            bending_stiffness: 2.14e-11,
            magnetic_couple: 5.6e-5,
        });
        assert!((r.frequency_reynolds - 5295.0).abs() < 1.0);
        let w = r.warnings(true);
        assert_eq!(w.len(), 1);
        // The warning names the model to use and what it needs.
        assert!(
            w[0].contains("model = \"unsteady\"") && w[0].contains("[sheet] density"),
            "{}",
            w[0]
        );
        assert!(r.warnings(false).is_empty());
        // Mn = 5.6e-5 * 2.107e-5 / 2.14e-11 = 55.1.
        assert!((r.magnetoelastic_number - 55.14).abs() < 0.1);
    }

    #[test]
    fn blade_numbers_and_their_warnings() {
        // W = 0.66 mm, L = 2.2 mm, A = 10 um: L/W = 3.333, KC = 2 pi 1e-5 / 6.6e-4 = 0.0952.
        let b = BladeRegime::new(30.0, 2.2e-3, 0.66e-3, 1e-5);
        assert!((b.aspect_ratio - 3.3333).abs() < 1e-4);
        assert!((b.keulegan_carpenter - 0.09520).abs() < 1e-5);
        assert!(b.warnings(FluidAssumption::StripLaw).is_empty());
        assert!(b.warnings(FluidAssumption::NoLiquid).is_empty());
        let w = b.warnings(FluidAssumption::StokesFlow);
        assert!(
            w.len() == 1 && w[0].contains("outside Stokes flow: Re_w"),
            "{w:?}"
        );
        // Inside Stokes flow: Re_w = 0.01.
        let slow = BladeRegime::new(0.01, 2.2e-3, 0.66e-3, 1e-5);
        assert!(slow.warnings(FluidAssumption::StokesFlow).is_empty());
        assert!(b.shape_warning(FluidAssumption::StripLaw).is_none());
        // A square blade (L/W = 1) swinging 0.2 W (KC = 1.257) at Re_w = 2e4: all three.
        let far = BladeRegime::new(2e4, 1e-3, 1e-3, 2e-4);
        let w = far.warnings(FluidAssumption::StripLaw);
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(w
            .iter()
            .all(|m| m.contains("outside the strip law's range")));
        assert!(
            w[0].contains("2.000e4") && w[1].contains("KC = 2 pi A/W = 1.257"),
            "{w:?}"
        );
        let shape = far.shape_warning(FluidAssumption::StripLaw).unwrap();
        assert!(shape.contains("L/W = 1.00"), "{shape}");
        assert!(far.shape_warning(FluidAssumption::StokesFlow).is_none());
    }

    #[test]
    fn slow_viscous_case_is_inside() {
        let r = RegimeNumbers::new(&RegimeInputs {
            length: 1e-4,
            kinematic_viscosity: 1e-3,
            swim_speed: 1e-5,
            omega: 1.0,
            xi_n: 1.0,
            bending_stiffness: 1e-12,
            magnetic_couple: 0.0,
        });
        assert!(r.warnings(true).is_empty());
    }
}
