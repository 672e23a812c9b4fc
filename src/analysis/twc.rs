//! Travelling-wave-component (TWC) analysis of a sequence of sheet shapes (seed Eqs. 17-24).
//!
//! **Per frame** (Eqs. 17-20): the deflection w(s) is fitted, in the least-squares sense on
//! [0, L] (trapezoid weights, so non-uniform nodes are fine), by
//! w ~ C + a cos(2 pi s / L) + b sin(2 pi s / L); comparing with the travelling sinusoid
//! R sin(2 pi s / L + phi) gives a = R sin(phi), b = R cos(phi): R = sqrt(a^2 + b^2),
//! phi = atan2(a, b) (Eq. 20 with the quadrant kept), in (-pi, pi].
//!
//! **Over one field turn** (Eqs. 21-24), n frames: each TWC vector i is rotated in the phase
//! propagation sense until it meets vector i+1 (cyclically, vector n meets vector 1), sweeping a
//! circular sector of radius R_i and opening dphi_i = sense * (phi_{i+1} - phi_i) wrapped into
//! [0, 2 pi). Then
//!
//! - S_swp = sum_i pi R_i^2 dphi_i / (2 pi) (Eq. 21), the swept area;
//! - the equivalent circle has area S_swp: R_e = sqrt(S_swp / pi);
//! - R_nor = R_e / L. (Eq. 22 as printed, sqrt(S_swp / (pi L)), is not dimensionless; the
//!   seed's own numbers, R_e = 166 um on the 2.2 mm sheet giving 0.075 in Table 1, are R_e / L.)
//! - epsilon = S_ovlp / S_swp (Eq. 23). S_ovlp is the overlap of the swept region with the
//!   equivalent circle (centred at the origin). The swept region is the union of the sectors;
//!   sector i covers the angles [phi_i, phi_i + dphi_i] out to radius R_i, the equivalent circle
//!   covers every angle out to R_e, so the overlap within sector i is the sector of radius
//!   min(R_i, R_e): S_ovlp = sum_i min(R_i, R_e)^2 dphi_i / 2. When the phases wind once
//!   (sum dphi_i = 2 pi) the sectors tile the turn without overlapping and this is the exact
//!   area; a travelling sinusoid (all R_i equal) gives epsilon = 1. (If the phases wind more
//!   than once the sectors overlap and, like Eq. 21, the sums count the overlaps repeatedly;
//!   `winding` reports it.)
//! - psi = sqrt( sum_i (dphi_i - 2 pi / n)^2 / (n - 1) ) / (2 pi / n) (Eq. 24, written for
//!   n = 10 as sqrt(sum/9) * 5 / pi): the phase steps' standard deviation about the uniform step,
//!   normalized by it.
use std::f64::consts::PI;

/// Amplitude R (m) and phase (rad) of a frame's first-order travelling-wave component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwcVector {
    pub r: f64,
    pub phase: f64,
}

/// Direction in which the phase propagates over the sequence.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PhaseSense {
    /// Phase increases from frame to frame.
    Ccw,
    /// Phase decreases.
    Cw,
}

crate::named_enum!(PhaseSense {
    Ccw => "ccw",
    Cw => "cw",
});

impl PhaseSense {
    fn sign(self) -> f64 {
        match self {
            PhaseSense::Ccw => 1.0,
            PhaseSense::Cw => -1.0,
        }
    }

    /// The sense in which the phases of a cyclic sequence mostly move: the sign of the sum of
    /// the frame-to-frame phase changes, each wrapped into (-pi, pi].
    pub fn detect(vectors: &[TwcVector]) -> PhaseSense {
        let n = vectors.len();
        let total: f64 = (0..n)
            .map(|i| wrap_pi(vectors[(i + 1) % n].phase - vectors[i].phase))
            .sum();
        if total >= 0.0 {
            PhaseSense::Ccw
        } else {
            PhaseSense::Cw
        }
    }
}

/// TWC characterization of a sequence of frames.
#[derive(Debug, Clone, PartialEq)]
pub struct TwcSummary {
    /// R_e / L.
    pub r_nor: f64,
    pub epsilon: f64,
    pub psi: f64,
    /// Equivalent-circle radius, m.
    pub r_e: f64,
    /// S_swp, m^2.
    pub swept_area: f64,
    /// S_ovlp, m^2.
    pub overlap_area: f64,
    /// dphi_i, rad.
    pub phase_steps: Vec<f64>,
    /// sum dphi_i / 2 pi (1 for a travelling wave).
    pub winding: f64,
}

fn wrap_pi(x: f64) -> f64 {
    let y = x.rem_euclid(2.0 * PI);
    if y > PI {
        y - 2.0 * PI
    } else {
        y
    }
}

/// First-order Fourier fit of w(s) on [0, length] (Eqs. 17-20).
pub fn twc_vector(s: &[f64], w: &[f64], length: f64) -> TwcVector {
    assert_eq!(s.len(), w.len(), "twc_vector: s and w differ in length");
    let n = s.len();
    let k = 2.0 * PI / length;
    // Trapezoid weights.
    let wt: Vec<f64> = (0..n)
        .map(|i| {
            let left = if i > 0 { s[i] - s[i - 1] } else { 0.0 };
            let right = if i + 1 < n { s[i + 1] - s[i] } else { 0.0 };
            0.5 * (left + right)
        })
        .collect();
    let mut g = [[0.0f64; 3]; 3];
    let mut rhs = [0.0f64; 3];
    for i in 0..n {
        let phi = [1.0, (k * s[i]).cos(), (k * s[i]).sin()];
        for p in 0..3 {
            rhs[p] += wt[i] * phi[p] * w[i];
            for q in 0..3 {
                g[p][q] += wt[i] * phi[p] * phi[q];
            }
        }
    }
    let c = solve3(g, rhs);
    let (a, b) = (c[1], c[2]);
    TwcVector {
        r: a.hypot(b),
        phase: a.atan2(b),
    }
}

/// The 3 x 3 normal equations g c = rhs of the fit (LU with partial pivoting; the Gram matrix of
/// 1, cos ks, sin ks on [0, L] is regular for three or more distinct samples).
fn solve3(g: [[f64; 3]; 3], rhs: [f64; 3]) -> [f64; 3] {
    let a = nalgebra::Matrix3::from_fn(|i, j| g[i][j]);
    let x = a
        .lu()
        .solve(&nalgebra::Vector3::from(rhs))
        .unwrap_or_else(|| nalgebra::Vector3::repeat(f64::NAN));
    [x[0], x[1], x[2]]
}

/// Eqs. 21-24 over a cyclic sequence of TWC vectors (one field turn), R_nor = R_e / L.
pub fn twc_summary(vectors: &[TwcVector], length: f64, sense: PhaseSense) -> TwcSummary {
    let n = vectors.len();
    let steps: Vec<f64> = (0..n)
        .map(|i| {
            let d = (sense.sign() * (vectors[(i + 1) % n].phase - vectors[i].phase))
                .rem_euclid(2.0 * PI);
            // A phase that did not move (to round-off) is a zero step, not a full turn.
            if d > 2.0 * PI - 1e-9 {
                0.0
            } else {
                d
            }
        })
        .collect();
    let swept: f64 = vectors
        .iter()
        .zip(&steps)
        .map(|(v, d)| 0.5 * v.r * v.r * d)
        .sum();
    let r_e = (swept / PI).sqrt();
    let overlap: f64 = vectors
        .iter()
        .zip(&steps)
        .map(|(v, d)| 0.5 * v.r.min(r_e).powi(2) * d)
        .sum();
    let ideal = 2.0 * PI / n as f64;
    let psi = if n > 1 {
        (steps.iter().map(|d| (d - ideal).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt() / ideal
    } else {
        f64::NAN
    };
    TwcSummary {
        r_nor: r_e / length,
        epsilon: if swept > 0.0 {
            overlap / swept
        } else {
            f64::NAN
        },
        psi,
        r_e,
        swept_area: swept,
        overlap_area: overlap,
        winding: steps.iter().sum::<f64>() / (2.0 * PI),
        phase_steps: steps,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nodes(n: usize, l: f64) -> Vec<f64> {
        (0..=n).map(|i| l * i as f64 / n as f64).collect()
    }

    #[test]
    fn exact_travelling_sinusoid_is_a_perfect_twc() {
        // w = R sin(2 pi s/L + phi_k) + C with phi_k stepping by -2 pi/10: epsilon = 1, psi = 0,
        // R_nor = R / L exactly (independent of Eqs. 21-24 by construction of the wave).
        let (l, amp) = (4.59e-3, 2.1e-4);
        let s = nodes(200, l);
        for sense in [PhaseSense::Ccw, PhaseSense::Cw] {
            let vecs: Vec<TwcVector> = (0..10)
                .map(|k| {
                    let ph = 0.3 + sense.sign() * 2.0 * PI * k as f64 / 10.0;
                    let w: Vec<f64> = s
                        .iter()
                        .map(|&x| 1e-5 + amp * (2.0 * PI * x / l + ph).sin())
                        .collect();
                    let v = twc_vector(&s, &w, l);
                    assert!((v.r - amp).abs() < 1e-12 * amp);
                    assert!(wrap_pi(v.phase - ph).abs() < 1e-10);
                    v
                })
                .collect();
            assert_eq!(PhaseSense::detect(&vecs), sense);
            let t = twc_summary(&vecs, l, sense);
            assert!((t.epsilon - 1.0).abs() < 1e-12);
            assert!(t.psi.abs() < 1e-9);
            assert!((t.r_nor - amp / l).abs() < 1e-9 * amp / l);
            assert!((t.winding - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn two_radii_give_the_hand_computed_circularity() {
        // Ten equal phase steps, radii alternating 1 and 2: S_swp = (pi/10)(5*1 + 5*4)/2... by
        // hand: each sector pi/5 wide: S = sum R^2 (pi/5)/2 = (pi/10)(5 + 20) = 2.5 pi,
        // R_e^2 = 2.5, overlap = (pi/10)(5*1 + 5*2.5) = 1.75 pi, epsilon = 0.7.
        let vecs: Vec<TwcVector> = (0..10)
            .map(|k| TwcVector {
                r: if k % 2 == 0 { 1.0 } else { 2.0 },
                phase: wrap_pi(2.0 * PI * k as f64 / 10.0),
            })
            .collect();
        let t = twc_summary(&vecs, 1.0, PhaseSense::Ccw);
        assert!((t.swept_area - 2.5 * PI).abs() < 1e-12);
        assert!((t.epsilon - 0.7).abs() < 1e-12);
        assert!((t.r_nor - 2.5f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn uneven_steps_give_the_hand_computed_psi() {
        // Steps alternating 0.1 pi and 0.3 pi: deviations +-0.1 pi, psi = sqrt(10 (0.1 pi)^2 / 9)
        // / (0.2 pi) = 0.5 sqrt(10/9).
        let mut ph = 0.0;
        let vecs: Vec<TwcVector> = (0..10)
            .map(|k| {
                let v = TwcVector {
                    r: 1.0,
                    phase: wrap_pi(ph),
                };
                ph += if k % 2 == 0 { 0.1 * PI } else { 0.3 * PI };
                v
            })
            .collect();
        let t = twc_summary(&vecs, 1.0, PhaseSense::Ccw);
        assert!(
            (t.psi - 0.5 * (10.0f64 / 9.0).sqrt()).abs() < 1e-12,
            "{}",
            t.psi
        );
    }
}
