//! The magnetic couple per length (seed Eq. 2) on each segment, the law of
//! [`crate::physics::magnetic_couple`] at the segment midpoints s_j = (j + 1/2) h:
//! tau_j = A M |B| sin(angle(B) - theta_j - phi(s_j)).
use crate::dynamics::contract::{FieldSource, SegmentCouple};
use crate::physics::magnetic_couple::MagneticCouple;

/// The magnetic couple on every segment of the rod.
pub struct MagneticTorque {
    pub couple: MagneticCouple,
    /// Arc length of the segment midpoints, m (where the programmed angle phi is read).
    pub segment_s: Vec<f64>,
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
            segment_s: (0..segments).map(|j| (j as f64 + 0.5) * h).collect(),
            field,
        }
    }
}

impl SegmentCouple for MagneticTorque {
    fn name(&self) -> &'static str {
        "magnetic_couple"
    }
    fn add_couples(&self, t: f64, theta: &[f64], tau: &mut [f64]) {
        let b = self.field.b(t);
        for (j, &s) in self.segment_s.iter().enumerate() {
            tau[j] += self.couple.couple(s, theta[j], b);
        }
    }
    fn add_derivatives(&self, t: f64, theta: &[f64], dtau: &mut [f64]) {
        let b = self.field.b(t);
        for (j, &s) in self.segment_s.iter().enumerate() {
            dtau[j] += self.couple.dcouple_dtheta(s, theta[j], b);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::magnetization::MagnetizationProfile;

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
        m.add_couples(0.0, &[0.0], &mut tau);
        assert!((tau[0] - 1.0).abs() < 1e-15);
        // Aligned with the field: no couple, and a stable equilibrium (d tau / d theta < 0).
        let mut tau = [0.0];
        let mut d = [0.0];
        m.add_couples(0.0, &[std::f64::consts::FRAC_PI_2], &mut tau);
        m.add_derivatives(0.0, &[std::f64::consts::FRAC_PI_2], &mut d);
        assert!(tau[0].abs() < 1e-15 && (d[0] + 1.0).abs() < 1e-15);
    }
}
