//! Swimming observers on stored frames: centroid, mean swim velocity and rotation rate over the
//! last period, thrust on a fixed frame, periodicity, and the small-amplitude RFT prediction.
//!
//! Periodicity is detected from the frames at whole periods t_p = p T: the motion is called
//! periodic at period p when (a) the body-frame shape repeats, max_j |theta_j(t_p) -
//! theta_j(t_{p-1}) - Phi_p| < 1e-3 max_j |theta_j(t_p) - <theta(t_p)>|, with the rigid rotation
//! over the period Phi_p = <theta(t_p)> - <theta(t_{p-1})> removed, and (b) the sheet's place
//! repeats, by one of two tests:
//!
//! * A free sheet: its centroid displacement over period p, d_p = c(t_p) - c(t_{p-1}), repeats
//!   that over period p-1 in the co-rotating frame, |d_p - R(Phi_p) d_{p-1}| < 1e-2 max(|d_p|,
//!   1e-4 L), R(phi) the rotation by phi. A sheet that turns by Phi per period with a repeating
//!   body-frame shape moves as c(t + T) - o = R(Phi) (c(t) - o) about the centre o of its turn,
//!   so d_{p+1} = R(Phi) d_p exactly (rotations about one axis commute) and Phi_p = Phi (the
//!   mean tangent angle advances by the turn); without the rotation the test would fail by
//!   |R(Phi) - I| = 2 sin(Phi / 2) of the displacement, the turn itself. For a swimmer that
//!   does not turn, Phi_p = 0 once periodic and the test is the plain change of the
//!   displacement. The floor 1e-4 L keeps the test meaningful for a sheet that barely drifts.
//! * A sheet held still (a fixed frame or a cantilever, the frames carrying a `frame_force`):
//!   its periodic displacement per period is zero, and every node's position follows from the
//!   shape and the hold, x_k = x_0 + sum_{j<k} h (cos theta_j, sin theta_j) with x_0 fixed, so
//!   the test asks that every node return to where it was one period before, to 1e-2 of the
//!   largest distance any node moves from there within the period: max_k |x_k(t_p) -
//!   x_k(t_{p-1})| < 1e-2 max_{t in period p, k} |x_k(t) - x_k(t_{p-1})|. This is the shape test
//!   read in positions: it also sees the part of the shape that (a) removes as a rigid rotation
//!   (a held sheet cannot rotate rigidly; its mean angle is part of its shape), and, since
//!   |x_k(t_p) - x_k(t_{p-1})| <= L max_j |theta_j(t_p) - theta_j(t_{p-1})|, a held sheet whose
//!   angles repeat to 1e-3 of their motion meets it. (A displacement floor of 1e-4 L, as for a
//!   free sheet, would instead ask the centroid of a ringing held sheet to repeat to 1e-6 L,
//!   long after its shape does.)
//!
//! The summaries always use the last period; the report says whether and from which period the
//! motion was periodic. [`periodicity_at`] is that test at any frame of a period; `magsheet
//! response` and `magsheet mill` apply it at every frame of the last period to end each
//! frequency's run.
#![allow(clippy::needless_range_loop)] // index loops mirror the equations (node k, segment j)
use crate::analysis::record::FrameRecord;

/// Tolerance of the shape repetition test (relative to the shape's angular amplitude).
pub const SHAPE_PERIODICITY_TOL: f64 = 1e-3;
/// Tolerance of the displacement-per-period repetition test.
pub const DISPLACEMENT_PERIODICITY_TOL: f64 = 1e-2;

/// Centroid of the centreline (trapezoid mean over equally spaced nodes).
pub fn centroid(x: &[f64], z: &[f64]) -> [f64; 2] {
    let n = x.len() - 1;
    let mean = |v: &[f64]| {
        let inner: f64 = v[1..n].iter().sum();
        (inner + 0.5 * (v[0] + v[n])) / n as f64
    };
    [mean(x), mean(z)]
}

/// Mean tangent angle (continuous, unwrapped).
pub fn mean_angle(theta: &[f64]) -> f64 {
    theta.iter().sum::<f64>() / theta.len() as f64
}

/// Summary of the last period of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct SwimSummary {
    /// Mean velocity of the centroid over the last period, m/s.
    pub velocity: [f64; 2],
    /// Unit vector of the mean axis (from s = 0 towards s = L) over the last period.
    pub axis: [f64; 2],
    /// velocity . axis, m/s (positive: towards the s = L end).
    pub speed_along_axis: f64,
    /// Mean rotation rate of the mean tangent angle, rad/s.
    pub rotation_rate: f64,
    /// Centroid displacement over the last period, m.
    pub displacement_per_period: [f64; 2],
    /// Mean force on a fixed frame over the last period, N.
    pub thrust: Option<[f64; 2]>,
    /// First period after which the motion repeated (None: not periodic within the run).
    pub periodic_from: Option<usize>,
    /// Shape repetition error of the last period (relative).
    pub shape_error: f64,
    /// [`PeriodicityCheck::displacement_change`] of the last period.
    pub displacement_change: f64,
}

fn period_index(frames_per_period: usize, p: usize) -> usize {
    p * frames_per_period
}

/// Shape repetition error between two frames one period apart.
pub fn shape_error(a: &FrameRecord, b: &FrameRecord) -> f64 {
    let dm = mean_angle(&b.theta) - mean_angle(&a.theta);
    let mb = mean_angle(&b.theta);
    let amp = b
        .theta
        .iter()
        .map(|t| (t - mb).abs())
        .fold(0.0, f64::max)
        .max(1e-12);
    let err = a
        .theta
        .iter()
        .zip(&b.theta)
        .map(|(ta, tb)| (tb - ta - dm).abs())
        .fold(0.0, f64::max);
    err / amp
}

/// The two measures of the periodicity test (module doc) for one pair of periods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicityCheck {
    /// [`shape_error`] between the two frames one period apart.
    pub shape_error: f64,
    /// Relative change of the sheet's place over a period: a free sheet's displacement against
    /// the period before's (co-rotating), a held sheet's node positions against their
    /// excursion (module doc).
    pub displacement_change: f64,
}

impl PeriodicityCheck {
    /// Both measures below their tolerances ([`SHAPE_PERIODICITY_TOL`],
    /// [`DISPLACEMENT_PERIODICITY_TOL`]).
    pub fn holds(&self) -> bool {
        self.shape_error < SHAPE_PERIODICITY_TOL
            && self.displacement_change < DISPLACEMENT_PERIODICITY_TOL
    }

    /// The larger of each measure (a test that holds only when both do).
    pub fn worst(self, other: PeriodicityCheck) -> PeriodicityCheck {
        PeriodicityCheck {
            shape_error: self.shape_error.max(other.shape_error),
            displacement_change: self.displacement_change.max(other.displacement_change),
        }
    }
}

/// Centroid of `b` minus that of `a`.
fn centroid_displacement(a: &FrameRecord, b: &FrameRecord) -> [f64; 2] {
    let (ca, cb) = (centroid(&a.x, &a.z), centroid(&b.x, &b.z));
    [cb[0] - ca[0], cb[1] - ca[1]]
}

/// `v` rotated by `phi` (rad, counter-clockwise in the x-z plane).
fn rotated(v: [f64; 2], phi: f64) -> [f64; 2] {
    let (s, c) = phi.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

/// The free sheet's displacement test (module doc): |d_p - R(Phi_p) d_{p-1}| / max(|d_p|,
/// 1e-4 L) from the frames at t_{p-2}, t_{p-1}, t_p.
fn co_rotating_displacement_change(
    before: &FrameRecord,
    start: &FrameRecord,
    end: &FrameRecord,
    length: f64,
) -> f64 {
    let (d0, d1) = (
        centroid_displacement(before, start),
        centroid_displacement(start, end),
    );
    let turn = mean_angle(&end.theta) - mean_angle(&start.theta);
    let expected = rotated(d0, turn);
    let change = (d1[0] - expected[0]).hypot(d1[1] - expected[1]);
    change / d1[0].hypot(d1[1]).max(1e-4 * length)
}

/// The held sheet's position test (module doc): the largest node displacement between the
/// first and last of `period` (the frames of one period, both ends included) over the largest
/// distance of a node from its first place within the period.
fn held_position_change(period: &[FrameRecord], length: f64) -> f64 {
    let start = &period[0];
    let moved = |f: &FrameRecord| {
        (0..start.x.len())
            .map(|k| (f.x[k] - start.x[k]).hypot(f.z[k] - start.z[k]))
            .fold(0.0, f64::max)
    };
    let excursion = period.iter().map(moved).fold(0.0, f64::max);
    // A sheet that does not move at all repeats: the floor (1e-9 L) only guards 0 / 0.
    moved(&period[period.len() - 1]) / excursion.max(1e-9 * length)
}

/// The periodicity test at period `p` (>= 2), `offset` frames after its start: frame
/// p fpp + offset against the frame one period before (frames at 0, `frames_per_period` per
/// period, at least up to p fpp + offset; `length` the sheet's). Its place is tested as the
/// module doc says: a free sheet's displacement over the period ending there against that over
/// the period before in the co-rotating frame, a held sheet's node positions (the frames carry
/// a `frame_force`) against their excursion over the period.
pub fn periodicity_at(
    frames: &[FrameRecord],
    frames_per_period: usize,
    p: usize,
    offset: usize,
    length: f64,
) -> PeriodicityCheck {
    let index = |q: usize| period_index(frames_per_period, q) + offset;
    let at = |q: usize| &frames[index(q)];
    let displacement_change = if at(p).frame_force.is_some() {
        held_position_change(&frames[index(p - 1)..=index(p)], length)
    } else {
        co_rotating_displacement_change(at(p - 2), at(p - 1), at(p), length)
    };
    PeriodicityCheck {
        shape_error: shape_error(at(p - 1), at(p)),
        displacement_change,
    }
}

/// Summarizes the run from its frames (frame 0 at t = 0, `frames_per_period` per period).
/// Returns None when there is less than one whole period.
pub fn summarize(
    frames: &[FrameRecord],
    frames_per_period: usize,
    period: f64,
    length: f64,
) -> Option<SwimSummary> {
    let periods = (frames.len() - 1) / frames_per_period;
    if periods == 0 {
        return None;
    }
    let mut periodic_from = None;
    let mut check = PeriodicityCheck {
        shape_error: f64::INFINITY,
        displacement_change: f64::INFINITY,
    };
    for p in 2..=periods {
        check = periodicity_at(frames, frames_per_period, p, 0, length);
        let ok = check.holds();
        if ok && periodic_from.is_none() {
            periodic_from = Some(p);
        } else if !ok {
            periodic_from = None;
        }
    }
    let last = &frames
        [period_index(frames_per_period, periods - 1)..=period_index(frames_per_period, periods)];
    let d = centroid_displacement(&last[0], &last[frames_per_period]);
    let velocity = [d[0] / period, d[1] / period];
    // Mean axis: average chord over the period's frames (the duplicate end frame left out).
    let mut ax = [0.0, 0.0];
    for f in &last[..frames_per_period] {
        let n = f.x.len() - 1;
        ax[0] += f.x[n] - f.x[0];
        ax[1] += f.z[n] - f.z[0];
    }
    let an = (ax[0] * ax[0] + ax[1] * ax[1]).sqrt().max(1e-300);
    let axis = [ax[0] / an, ax[1] / an];
    let rotation_rate =
        (mean_angle(&last[frames_per_period].theta) - mean_angle(&last[0].theta)) / period;
    // Mean thrust: the frame impulse over the period when the frames carry it (sub-sampled
    // between frames), else the mean of the frames' forces.
    let thrust = last[0].frame_force.map(|_| {
        let mut s = [0.0, 0.0];
        if last[1..].iter().all(|f| f.frame_impulse.is_some()) {
            for f in &last[1..] {
                let j = f.frame_impulse.unwrap_or([0.0, 0.0]);
                s[0] += j[0];
                s[1] += j[1];
            }
            let dt = last[frames_per_period].time - last[0].time;
            return [s[0] / dt, s[1] / dt];
        }
        for f in &last[..frames_per_period] {
            let ff = f.frame_force.unwrap_or([0.0, 0.0]);
            s[0] += ff[0];
            s[1] += ff[1];
        }
        [
            s[0] / frames_per_period as f64,
            s[1] / frames_per_period as f64,
        ]
    });
    Some(SwimSummary {
        velocity,
        axis,
        speed_along_axis: velocity[0] * axis[0] + velocity[1] * axis[1],
        rotation_rate,
        displacement_per_period: d,
        thrust,
        periodic_from,
        shape_error: check.shape_error,
        displacement_change: check.displacement_change,
    })
}

/// Deflection w(s) normal to `axis` of a frame, relative to its mean (for TWC and RFT checks).
pub fn normal_deflection(frame: &FrameRecord, axis: [f64; 2]) -> Vec<f64> {
    let nrm = [-axis[1], axis[0]];
    let w: Vec<f64> = frame
        .x
        .iter()
        .zip(&frame.z)
        .map(|(x, z)| x * nrm[0] + z * nrm[1])
        .collect();
    let c = centroid(&frame.x, &frame.z);
    let wc = c[0] * nrm[0] + c[1] * nrm[1];
    w.iter().map(|v| v - wc).collect()
}

/// Small-amplitude RFT swimming speed along `axis`,
/// U = (xi_n - xi_t) / (xi_t L) < int_0^L w_t w_s ds >, the time average taken over the given
/// frames (one whole period, end frame excluded), w the deflection normal to the axis, w_s its
/// slope and w_t the normal velocity of the material points.
pub fn rft_small_amplitude_speed(
    frames: &[FrameRecord],
    axis: [f64; 2],
    xi_t: f64,
    xi_n: f64,
    length: f64,
) -> f64 {
    let axis_angle = axis[1].atan2(axis[0]);
    let nrm = [-axis[1], axis[0]];
    let mut avg = 0.0;
    for f in frames {
        let n = f.x.len() - 1;
        let theta_node = f.node_angles();
        let cells = crate::staggered::dual_cell_lengths(n, length / n as f64);
        let mut integral = 0.0;
        for k in 0..=n {
            let ws = (theta_node[k] - axis_angle).tan();
            let wt = f.vx[k] * nrm[0] + f.vz[k] * nrm[1];
            integral += cells[k] * wt * ws;
        }
        avg += integral;
    }
    avg /= frames.len() as f64;
    (xi_n - xi_t) / (xi_t * length) * avg
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(t: f64, shift: f64, n: usize) -> FrameRecord {
        let x: Vec<f64> = (0..=n).map(|k| k as f64 / n as f64 + shift).collect();
        FrameRecord {
            time: t,
            field: [0.0, 0.0],
            z: vec![0.0; n + 1],
            vx: vec![0.0; n + 1],
            vz: vec![0.0; n + 1],
            theta: (0..n).map(|j| 0.1 * (j as f64 + t).sin()).collect(),
            x,
            frame_force: None,
            frame_impulse: None,
            load_impulse: None,
        }
    }

    #[test]
    fn centroid_of_straight_rod_is_its_middle() {
        let c = centroid(&[0.0, 1.0, 2.0, 3.0], &[1.0, 1.0, 1.0, 1.0]);
        assert_eq!(c, [1.5, 1.0]);
    }

    #[test]
    fn steady_drift_is_measured_and_periodic() {
        // A rod translating at 0.2 m/s with a shape repeating every period T = 1.
        let fpp = 4;
        let frames: Vec<FrameRecord> = (0..=3 * fpp)
            .map(|i| {
                let t = i as f64 / fpp as f64;
                let mut f = frame(2.0 * std::f64::consts::PI * t, 0.2 * t, 8);
                f.time = t;
                f
            })
            .collect();
        let s = summarize(&frames, fpp, 1.0, 1.0).unwrap();
        assert!((s.velocity[0] - 0.2).abs() < 1e-12 && s.velocity[1].abs() < 1e-12);
        assert!((s.speed_along_axis - 0.2).abs() < 1e-12);
        assert_eq!(s.periodic_from, Some(2));
    }

    /// A frame of `n` segments of length `h` from `origin`, with segment angles `theta`.
    fn chain(t: f64, origin: [f64; 2], h: f64, theta: Vec<f64>) -> FrameRecord {
        let (mut x, mut z) = (vec![origin[0]], vec![origin[1]]);
        for th in &theta {
            let k = x.len() - 1;
            x.push(x[k] + h * th.cos());
            z.push(z[k] + h * th.sin());
        }
        let n = theta.len();
        FrameRecord {
            time: t,
            field: [0.0, 0.0],
            x,
            z,
            vx: vec![0.0; n + 1],
            vz: vec![0.0; n + 1],
            theta,
            frame_force: None,
            frame_impulse: None,
            load_impulse: None,
        }
    }

    /// A swimmer turning by `turn` rad per period T = 1 about the origin on a circle of radius
    /// 2 (L = 1), its body-frame shape (a travelling wave) repeating every period, the radius
    /// growing by `spiral` per period: frames at `fpp` per period for `periods` periods.
    fn turning(turn: f64, spiral: f64, fpp: usize, periods: usize) -> Vec<FrameRecord> {
        let (n, h) = (8, 1.0 / 8.0);
        (0..=periods * fpp)
            .map(|i| {
                let t = i as f64 / fpp as f64;
                let w = 2.0 * std::f64::consts::PI * t;
                let phi = turn * t;
                // Body frame: the sheet along +x, its first node at the radius, rotated by phi.
                let body: Vec<f64> = (0..n).map(|j| 0.2 * (w - j as f64).sin()).collect();
                let radius = 2.0 * (1.0 + spiral * t);
                let origin = rotated([0.0, -radius], phi);
                chain(t, origin, h, body.iter().map(|b| b + phi).collect())
            })
            .collect()
    }

    #[test]
    fn a_turning_swimmer_is_periodic_in_its_co_rotating_frame() {
        // Turning by 0.3 rad per period, the displacement per period rotates by 0.3 rad: the
        // plain change would be 2 sin(0.15) = 0.30 of it, far over the 1e-2 asked; in the
        // co-rotating frame it is zero (round-off, asked below 1e-12).
        let (fpp, turn) = (8, 0.3);
        let frames = turning(turn, 0.0, fpp, 5);
        for p in 2..=4 {
            for offset in [0, 3] {
                let c = periodicity_at(&frames, fpp, p, offset, 1.0);
                assert!(c.displacement_change < 1e-12, "{p} {offset}: {c:?}");
                assert!(c.shape_error < 1e-12, "{p} {offset}: {c:?}");
            }
        }
        let s = summarize(&frames, fpp, 1.0, 1.0).unwrap();
        assert_eq!(s.periodic_from, Some(2));
        assert!(
            (s.rotation_rate - turn).abs() < 1e-12,
            "{}",
            s.rotation_rate
        );
        // A spiral (the radius growing by 0.04 a period) is not periodic: the displacement
        // grows as the centroid's distance from the centre, sqrt(2.16^2 + 0.5^2) = 2.22 at
        // period 4, by 0.04 / 2.22 = 1.8e-2 a period (measured 1.83e-2), which the test sees.
        let spiral = turning(turn, 0.02, fpp, 4);
        let c = periodicity_at(&spiral, fpp, 4, 0, 1.0);
        assert!(
            c.shape_error < 1e-12 && (1.6e-2..2.0e-2).contains(&c.displacement_change),
            "{c:?}"
        );
        assert_eq!(
            summarize(&spiral, fpp, 1.0, 1.0).unwrap().periodic_from,
            None
        );
    }

    /// A straight sheet of length 1 held at its end (a cantilever: frames with a frame force)
    /// rotating rigidly about the clamp by psi(t) = 0.2 sin(2 pi t) + beta(t), beta a decaying
    /// offset 0.1 exp(-t / 2): a held sheet's "rigid rotation" is part of its shape, which the
    /// shape test removes and the position test sees.
    fn held_rotation(psi: &dyn Fn(f64) -> f64, fpp: usize, periods: usize) -> Vec<FrameRecord> {
        (0..=periods * fpp)
            .map(|i| {
                let t = i as f64 / fpp as f64;
                let mut f = chain(t, [0.0, 0.0], 1.0 / 8.0, vec![psi(t); 8]);
                f.frame_force = Some([0.0, 0.0]);
                f
            })
            .collect()
    }

    #[test]
    fn a_held_sheet_is_tested_by_its_nodes_return_against_their_excursion() {
        let fpp = 8;
        let psi = |t: f64| 0.2 * (2.0 * std::f64::consts::PI * t).sin() + 0.1 * (-0.5 * t).exp();
        let frames = held_rotation(&psi, fpp, 12);
        // Closed form: every node turns about the clamp, the tip (radius 1) moves farthest, by
        // the chord 2 sin(|dpsi| / 2); over period p the tip's return is the chord of psi(p) -
        // psi(p - 1), its excursion the largest chord from psi(p - 1) over the period's frames.
        let chord = |a: f64, b: f64| 2.0 * ((a - b).abs() / 2.0).sin();
        let mut first = None;
        for p in 2..=12 {
            let start = psi((p - 1) as f64);
            let excursion = (0..=fpp)
                .map(|i| chord(psi((p - 1) as f64 + i as f64 / fpp as f64), start))
                .fold(0.0, f64::max);
            let expected = chord(psi(p as f64), start) / excursion;
            let c = periodicity_at(&frames, fpp, p, 0, 1.0);
            assert!(
                (c.displacement_change / expected - 1.0).abs() < 1e-9,
                "{p}: {c:?}"
            );
            // A straight sheet: round-off over the shape test's 1e-12 floor of the amplitude,
            // so the shape test passes every period and the position test alone decides.
            assert!(c.shape_error < 1e-5, "a rigid rotation: {c:?}");
            if c.holds() && first.is_none() {
                first = Some(p);
            }
        }
        // The return 0.1 (1 - e^-0.5) e^(-(p - 1) / 2) against an excursion near 2 sin(0.1)
        // ~ 0.2 (the largest |0.2 sin 2 pi t|, the offset's drift within the period added) is
        // 9.7e-3 at p = 7, the first below 1e-2 (1.6e-2 at p = 6).
        assert_eq!(first, Some(7));
        assert_eq!(
            summarize(&frames, fpp, 1.0, 1.0).unwrap().periodic_from,
            Some(7)
        );
    }
}
