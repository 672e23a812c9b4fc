//! The magnetic couple per length (seed Eq. 2) on each segment, the law of
//! [`crate::physics::magnetic_couple`] at the segment midpoints s_j = (j + 1/2) h:
//! tau_j = A M |B| sin(angle(B) - theta_j - phi(s_j)). The direction of the moment,
//! (cos(theta_j + phi_j), sin(theta_j + phi_j)), is the segment's tangent rotated by the
//! programmed angle, whose cosine and sine are kept per segment.
use crate::dynamics::contract::{FieldSource, RodState, SegmentCouple};
use crate::physics::magnetic_couple::MagneticCouple;

/// The magnetic couple on every segment of the rod.
pub struct MagneticTorque {
    pub couple: MagneticCouple,
    /// (cos phi, sin phi) of the programmed angle at each segment midpoint s_j.
    programmed: Vec<[f64; 2]>,
    pub field: Box<dyn FieldSource>,
}

impl MagneticTorque {
    /// The couple on the `segments` equal segments of a rod of length `length`.
    pub fn new(
        couple: MagneticCouple,
        segments: usize,
        length: f64,
        field: Box<dyn FieldSource>,
    ) -> MagneticTorque {
        let h = length / segments as f64;
        MagneticTorque {
            couple,
            programmed: (0..segments)
                .map(|j| couple.programmed_direction((j as f64 + 0.5) * h))
                .collect(),
            field,
        }
    }
}

impl SegmentCouple for MagneticTorque {
    fn name(&self) -> &'static str {
        "magnetic_couple"
    }
    fn add_couples(&self, t: f64, rod: &RodState, tau: &mut [f64]) {
        let b = self.field.b(t);
        for ((tau, &tangent), &programmed) in tau.iter_mut().zip(&rod.tangent).zip(&self.programmed)
        {
            *tau += self
                .couple
                .couple_of(MagneticCouple::direction(tangent, programmed), b);
        }
    }
    fn add_derivatives(&self, t: f64, rod: &RodState, dtau: &mut [f64]) {
        let b = self.field.b(t);
        for ((d, &tangent), &programmed) in dtau.iter_mut().zip(&rod.tangent).zip(&self.programmed)
        {
            *d += self
                .couple
                .dcouple_of(MagneticCouple::direction(tangent, programmed), b);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::magnetization::MagnetizationProfile;

    /// A one-segment rod state at angle theta.
    fn segment_at(theta: f64) -> RodState {
        let mut st = RodState::new(1, 1.0);
        st.theta[0] = theta;
        st.update_geometry();
        st
    }

    #[test]
    fn magnetic_couple_turns_magnetization_towards_field() {
        // Uniform magnetization along the tangent, rod along x, field along +z:
        // beta = +90 deg, couple = +A M B (turns theta towards +z).
        let m = MagneticTorque::new(
            MagneticCouple::new(2.0, MagnetizationProfile::Uniform),
            1,
            1.0,
            Box::new(|_t: f64| [0.0, 0.5]),
        );
        let mut tau = [0.0];
        m.add_couples(0.0, &segment_at(0.0), &mut tau);
        assert!((tau[0] - 1.0).abs() < 1e-15);
        // Aligned with the field: no couple, and a stable equilibrium (d tau / d theta < 0).
        let mut tau = [0.0];
        let mut d = [0.0];
        let aligned = segment_at(std::f64::consts::FRAC_PI_2);
        m.add_couples(0.0, &aligned, &mut tau);
        m.add_derivatives(0.0, &aligned, &mut d);
        assert!(tau[0].abs() < 1e-15 && (d[0] + 1.0).abs() < 1e-15);
    }

    #[test]
    fn rotated_tangent_gives_the_law_at_the_angle() {
        // The cached-direction path against MagneticCouple::couple at theta + phi(s) on a
        // sinusoidal profile: the same law, evaluated two ways.
        let couple = MagneticCouple::new(1.7, MagnetizationProfile::Sinusoidal { wavelength: 0.8 });
        let m = MagneticTorque::new(couple, 5, 1.0, Box::new(|_t: f64| [0.3, -0.7]));
        let mut st = RodState::new(5, 0.2);
        for (j, th) in st.theta.iter_mut().enumerate() {
            *th = 0.4 * j as f64 - 0.9;
        }
        st.update_geometry();
        let (mut tau, mut d) = ([0.0; 5], [0.0; 5]);
        m.add_couples(0.0, &st, &mut tau);
        m.add_derivatives(0.0, &st, &mut d);
        for j in 0..5 {
            let s = (j as f64 + 0.5) * 0.2;
            assert!((tau[j] - couple.couple(s, st.theta[j], [0.3, -0.7])).abs() < 1e-14);
            assert!((d[j] - couple.dcouple_dtheta(s, st.theta[j], [0.3, -0.7])).abs() < 1e-14);
        }
    }
}
