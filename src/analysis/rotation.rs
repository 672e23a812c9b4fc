//! The turning rate of a free sheet from period-mean angles.
//!
//! # Why not the last period's ends
//! [`crate::analysis::swim::summarize`] reports the rotation rate as the change of the mean
//! tangent angle phi between the last period's first and last frames, divided by T. For a sheet
//! that turns as it swims that change holds more than the turn. Write
//! phi(t) = Omega t + w(t), Omega the mean turning rate and w the wobble of the stroke. The
//! field rotates at omega in the lab; a sheet turning at Omega in the same sense sees it
//! rotate at omega - Omega, so its stroke, and w, repeat with the co-rotating period
//! T' = 2 pi / (omega - Omega), not with T (the sheet has no other lab-fixed direction: under
//! water without a surface, a rotation of the sheet is a shift of the field's phase). Then
//!
//!   (phi(t + T) - phi(t)) / T = Omega + (w(t + T) - w(t)) / T ~ Omega - w'(t) (T' - T) / T,
//!
//! and (T' - T) / T ~ Omega / omega: a wobble harmonic a sin(n omega t) gives an error up to
//! n a Omega, a fraction n a of the rate itself, whose sign turns with the phase of the
//! period's ends on the stroke. That phase slips by n Omega T per period, so the rate read at
//! the ends beats with a period of 2 pi / (n Omega T) drive periods and never settles.
//!
//! # The period-mean rate
//! [`period_mean_rotation_rate`] differences the means of phi over the F frames of the last
//! two periods (each period's first F frames, its end frame left out), divided by T. The mean
//! of a harmonic a sin(c + n omega' t) over F equally spaced frames of one period T is
//! a (e^{-i n Omega T} - 1) / (F (e^{i beta} - 1)) in complex form, beta = 2 pi n / F - n Omega
//! T / F, so at most a n Omega T / (2 F sin(beta / 2)) (n not a multiple of F; |e^{ix} - 1| =
//! 2 |sin(x / 2)| <= |x|); between two successive periods its phase c moves by n Omega T, so the
//! difference of the two means is at most that times n Omega T, and the rate's error is at most
//!
//!   a (n Omega T)^2 / (2 F T sin(beta / 2)),
//!
//! second order in the turn per period (`the_period_mean_rate_removes_the_stroke_s_wobble`
//! checks it on a synthetic turning stroke). This is the mean of the ends' rate over the F
//! phases of the period at which the ends could be put.
use crate::analysis::record::FrameRecord;
use crate::analysis::swim::mean_angle;

/// The mean turning rate over the last two whole periods of `frames` (frame 0 at a period
/// start, `frames_per_period` frames per period of `period` s): the change of the mean tangent
/// angle averaged over each period's frames, rad/s (module doc). None with fewer than two
/// whole periods.
pub fn period_mean_rotation_rate(
    frames: &[FrameRecord],
    frames_per_period: usize,
    period: f64,
) -> Option<f64> {
    let fpp = frames_per_period;
    if fpp == 0 {
        return None;
    }
    let periods = frames.len().saturating_sub(1) / fpp;
    if periods < 2 {
        return None;
    }
    let period_mean = |p: usize| {
        let of_period = &frames[p * fpp..(p + 1) * fpp];
        of_period.iter().map(|f| mean_angle(&f.theta)).sum::<f64>() / fpp as f64
    };
    Some((period_mean(periods - 1) - period_mean(periods - 2)) / period)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::swim::summarize;
    use std::f64::consts::PI;

    /// Frames of a sheet turning at `turn` rad/s with a stroke that repeats with the
    /// co-rotating period 2 pi / (omega - turn): the mean angle's wobble a sin(n (omega - turn)
    /// t) plus a harmonic 3 of a fifth of it, and a bending wave along the segments j that
    /// averages to zero over them.
    fn turning_stroke(turn: f64, omega: f64, a: f64, n: f64, periods: usize) -> Vec<FrameRecord> {
        let (fpp, segments) = (10, 8);
        let period = 2.0 * PI / omega;
        (0..=periods * fpp)
            .map(|i| {
                let t = i as f64 * period / fpp as f64;
                let relative = (omega - turn) * t;
                let theta: Vec<f64> = (0..segments)
                    .map(|j| {
                        let lag = 2.0 * PI * j as f64 / segments as f64;
                        turn * t
                            + a * (n * relative).sin()
                            + 0.2 * a * (3.0 * relative + 1.1).sin()
                            + 0.5 * (relative - lag).sin()
                    })
                    .collect();
                FrameRecord {
                    time: t,
                    field: [0.0, 0.0],
                    x: (0..=segments).map(|k| k as f64).collect(),
                    z: vec![0.0; segments + 1],
                    vx: vec![0.0; segments + 1],
                    vz: vec![0.0; segments + 1],
                    theta,
                    frame_force: None,
                    frame_impulse: None,
                    load_impulse: None,
                }
            })
            .collect()
    }

    /// The Fig. 10 sheet's numbers with the water's inertia: 40 Hz, turning at about 1.04 rad/s,
    /// a stroke wobble of the mean angle of 0.068 rad in harmonic 2 (its peak-to-peak 0.136
    /// rad measured on the 32-element run). The period-mean rate is within the module doc's
    /// bound of the turn at every run length; the ends' rate is off by up to n a of it.
    #[test]
    fn the_period_mean_rate_removes_the_stroke_s_wobble() {
        let (omega, turn, a, n) = (2.0 * PI * 40.0, 1.04, 0.068, 2.0);
        let (period, fpp) = (2.0 * PI / omega, 10.0);
        // The module doc's bound for harmonic 2 plus that of the harmonic 3 of a / 5.
        let bound = |a: f64, n: f64| {
            let half_beta = PI * n / fpp - 0.5 * n * turn * period / fpp;
            a * (n * turn * period).powi(2) / (2.0 * fpp * period * half_beta.sin())
        };
        let tolerance = bound(a, n) + bound(0.2 * a, 3.0);
        let mut worst_ends: f64 = 0.0;
        for periods in 2..130 {
            let frames = turning_stroke(turn, omega, a, n, periods);
            let mean = period_mean_rotation_rate(&frames, 10, period).unwrap();
            assert!(
                (mean - turn).abs() <= tolerance,
                "{periods} periods: {mean} against {turn} (bound {tolerance:.2e})"
            );
            let ends = summarize(&frames, 10, period, 8.0).unwrap().rotation_rate;
            worst_ends = worst_ends.max((ends - turn).abs());
        }
        // The ends' rate beats by about n a Omega (14 % here) over 2 pi / (n Omega T) = 120
        // periods: more than ten times the period-mean rate's error bound, which is 1e-3 of the
        // rate.
        assert!(tolerance < 1e-3 * turn, "{tolerance}");
        assert!(worst_ends > 0.1 * turn, "{worst_ends}");
    }

    #[test]
    fn fewer_than_two_periods_have_no_period_mean_rate() {
        let frames = turning_stroke(1.0, 2.0 * PI * 40.0, 0.05, 2.0, 1);
        assert_eq!(period_mean_rotation_rate(&frames, 10, 0.025), None);
        assert_eq!(period_mean_rotation_rate(&frames, 0, 0.025), None);
    }
}
