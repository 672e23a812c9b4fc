//! Acceleration of the period map: a run that starts from rest jumps to an extrapolated
//! periodic state instead of waiting for its slow transient to decay.
//!
//! # The period map
//! A field of period T drives the rod DAE; P maps the differential state at a period boundary
//! t_p = t0 + p T to the state one period later, x_{p+1} = P(x_p). A periodic motion is a fixed
//! point x* = P(x*). The state x is the differential unknowns of [`Layout::differential`] (segment
//! angles, the node-0 velocity and the angular rates with inertia, the memory states of the
//! unsteady fluid; the algebraic unknowns follow from them) less the components of the
//! reference node r_0 along which the physics is translation invariant
//! ([`PeriodMapSettings::drifting`]): a swimmer's position is not periodic, its velocities,
//! shape and memory states are. (Memory states are loads in the section frame and need no
//! rotation; a sheet free to turn would need the rigid rotation removed too, which this does
//! not do: such runs are not accelerated.)
//!
//! # The extrapolation: reduced rank extrapolation (RRE)
//! Near x*, x_p - x* = sum_i c_i rho_i^p v_i over the eigenvectors of the linearized map; the
//! slow part of a start from rest is a few multipliers rho_i close to 1 (the swimming speed
//! relaxing under the water's added mass against the steady drag, and the slow poles of the
//! memory kernel: 0.76 per period on the Fig. 9 swimmer). From k + 2 successive states x_0 ..
//! x_{k+1}, with the differences u_i = x_{i+1} - x_i, RRE (Sidi, "Vector Extrapolation Methods
//! with Applications", SIAM 2017, ch. 1 and 4; Sidi, J. Comput. Appl. Math. 22, 71, 1988) takes
//!
//!   gamma = argmin || sum_{i=0}^{k} gamma_i u_i ||_W  subject to  sum_i gamma_i = 1,
//!   s = sum_{i=0}^{k} gamma_i x_{i+1},
//!
//! i.e. gamma = G^-1 1 / (1^T G^-1 1) with the Gram matrix G_ij = <u_i, u_j>_W, in the weighted
//! norm of IDA's error test (w_i = 1 / (rtol |x_i| + atol_i)), from the QR factors of the
//! weighted differences (G = R^T R; where they are dependent, the equivalent unconstrained
//! least squares by the SVD). Sidi combines x_i; the images x_{i+1} = P(x_i) are
//! used here (as in Anderson acceleration): for a linear map they give the same fixed point
//! with one more application of P to the error. For a linear map with at most k slow modes s
//! is the fixed point exactly; with k = 1 (three states) it is Aitken's Delta^2 along the one
//! slow mode, s = x_2 + rho (x_2 - x_1) / (1 - rho), rho = <u_0, u_1> / <u_0, u_0>.
//!
//! The driver replaces the state at the end of each period listed in
//! [`PeriodMapSettings::extrapolate_at`] by s (the drifting coordinates of r_0 kept), makes it
//! consistent (the algebraic unknowns and y' from the differential state) and restarts IDA
//! there; the frames before the last jump are a start-up transient, and the run's summary uses
//! only the periods after it.
use crate::dynamics::layout::Layout;
use crate::dynamics::rod::RodModel;

/// A sample of the integration: (t, y, y').
pub type Sample = (f64, Vec<f64>, Vec<f64>);

/// When and how a run extrapolates its period map.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodMapSettings {
    /// Field period T, s.
    pub period: f64,
    /// The components (x, z) of the reference node r_0 along which the physics is translation
    /// invariant: left out of the periodic state, kept as integrated at a jump.
    pub drifting: [bool; 2],
    /// Periods (counted from the run's start) at whose end the state is replaced by the
    /// extrapolated fixed point, ascending. A jump is skipped when fewer than two periods
    /// remain after it (the periodicity test needs two) or fewer than three states were
    /// recorded since the previous jump.
    pub extrapolate_at: Vec<usize>,
    /// Periods at whose end the memory states of the unsteady fluid are replaced by their
    /// periodic response to that period's section velocities ([`PeriodMap::on_sample`],
    /// [`crate::physics::fluid::unsteady::MemoryKernel::periodic_states`]). A period on both
    /// lists gets the memory replacement.
    pub periodic_memory_at: Vec<usize>,
    /// Most period-boundary states an extrapolation uses (the latest ones; at least 3).
    pub window: usize,
}

/// The default schedule: extrapolations at the end of periods 4 and 7, each from the (at most
/// [`DEFAULT_WINDOW`]) states since the start or the jump before.
///
/// Measured on the Fig. 9 swimmer with the water's inertia (32 elements, 12 periods; speed
/// against a 40-period run without extrapolation, -17.428 mm/s): without extrapolation -17.161
/// mm/s (1.5 % slow), periodic from period 10; jumps at 4 and 7 -17.430 mm/s (1.4e-4), periodic
/// from 9 (the periodicity test needs the two periods after the last jump). A single jump, or
/// the first jump of a schedule, from a start at rest helps little: the first periods are not
/// yet a geometric decay (successive changes of the node-0 velocity shrink by 1.68, 0.87,
/// 0.80, 0.78, ..., 0.76 from period 2 on), so RRE from them lands 8 to 14 % short of the
/// periodic speed; from the states after a first jump the sequence is close enough to linear.
/// Jumps at 2 (three states from rest) or at 2 and 4 changed nothing measurable (periodic from
/// 10), at 3 and 6 periodic from 8 but 0.8 % slow.
pub const DEFAULT_SCHEDULE: [usize; 2] = [4, 7];

/// The periodic-memory replacements of a warm start ([`crate::dynamics::warm_start`]): at the
/// end of periods 1 and 2. Measured on the Fig. 9 swimmer (32 elements, 20 periods, the
/// default unsteady physics): from rest periodic from period 6; from the massless state alone
/// 11 (its speed starts 30 times too low and the memory follows it slowly); with the
/// replacements at 1 and 2, 5 (one at 1 or at 2 alone: 7).
pub const PERIODIC_MEMORY_SCHEDULE: [usize; 2] = [1, 2];

/// Period-boundary states an extrapolation uses by default: four (k = 2 slow modes). Three
/// (Aitken along one mode) did not help: jumps at 3 and 5 from three states each left the
/// Fig. 9 speed 1.5 % short at 12 periods, as without.
pub const DEFAULT_WINDOW: usize = 4;

/// What a replacement of the state changed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JumpKind {
    /// Every periodic unknown: the RRE fixed point.
    FixedPoint,
    /// The memory states alone: their periodic response to the period's section velocities.
    PeriodicMemory,
}

/// One replacement of the state by the extrapolated fixed point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extrapolation {
    /// The period at whose end it was applied (counted from the run's start).
    pub period: usize,
    pub kind: JumpKind,
    /// The time of the jump, s.
    pub time: f64,
    /// Period-boundary states it used.
    pub states: usize,
    /// Size of the jump in IDA's weighted RMS norm (1: the size of the error test's tolerance).
    pub state_change: f64,
    /// A periodic-memory jump's drift shift |delta| relative to the period's mean drift speed
    /// (0 for a fixed point or without drift).
    pub speed_change: f64,
    /// A periodic-memory jump's height change of a floating sheet relative to the period's
    /// drift displacement |U| T (0 otherwise).
    pub height_change: f64,
    /// A periodic-memory jump's evaluations of the period-mean load (its balance's trials; 0
    /// for a fixed point).
    pub load_evaluations: usize,
    /// Wall time of computing the jump (the balance, or the extrapolation), s.
    pub wall_s: f64,
}

/// The period-boundary states of a run and its extrapolation schedule.
#[derive(Debug)]
pub struct PeriodMap {
    settings: PeriodMapSettings,
    t0: f64,
    /// Indices into y of the periodic state.
    periodic: Vec<usize>,
    /// IDA's absolute tolerances of those unknowns.
    atol: Vec<f64>,
    rtol: f64,
    /// The states recorded since the start or the last jump (oldest first).
    states: Vec<Vec<f64>>,
    /// The samples (t, y, y') of the current period, its start first (only while a
    /// periodic-memory replacement is due, with the unsteady fluid).
    samples: Vec<Sample>,
    last_sample: f64,
    /// r_0 at the last period boundary.
    origin: Option<[f64; 2]>,
}

impl PeriodMap {
    /// The period map of a run from `t0` with unknowns `layout` and IDA's tolerances (`atol`
    /// for every unknown).
    pub fn new(
        settings: PeriodMapSettings,
        layout: &Layout,
        t0: f64,
        rtol: f64,
        atol: &[f64],
    ) -> PeriodMap {
        let r0 = [layout.x(0), layout.z(0)];
        let periodic: Vec<usize> = layout
            .differential()
            .iter()
            .enumerate()
            .filter(|&(i, &d)| d && !(0..2).any(|c| settings.drifting[c] && i == r0[c]))
            .map(|(i, _)| i)
            .collect();
        PeriodMap {
            atol: periodic.iter().map(|&i| atol[i]).collect(),
            settings,
            t0,
            periodic,
            rtol,
            states: Vec::new(),
            samples: Vec::new(),
            last_sample: t0,
            origin: None,
        }
    }

    /// Records a sample at `t` (every sample of the integration is passed, the start and the
    /// state after a jump too) while a periodic-memory replacement is due.
    pub fn on_sample(&mut self, t: f64, model: &RodModel, y: &[f64], yp: &[f64]) {
        self.last_sample = t;
        if model.auxiliary_term.is_some() && self.memory_due() {
            self.samples.push((t, y.to_vec(), yp.to_vec()));
        }
    }

    /// Whether a periodic-memory replacement is still to come.
    fn memory_due(&self) -> bool {
        let period = ((self.last_sample - self.t0) / self.settings.period - 1e-9).floor();
        let period = period.max(0.0) as usize;
        self.settings.periodic_memory_at.iter().any(|&p| p > period)
    }

    /// Sub-samples per frame interval the memory history needs: the frame impulse's
    /// [`super::THRUST_SUBSAMPLES`] until the last period on the periodic-memory schedule, then
    /// one (the frames).
    pub fn samples_per_interval(&self) -> usize {
        if self.memory_due() {
            super::THRUST_SUBSAMPLES
        } else {
            1
        }
    }

    /// The history restarts at a jump: its state's sample opens the next period.
    pub fn restart_history(&mut self, t: f64, model: &RodModel, y: &[f64], yp: &[f64]) {
        self.samples.clear();
        self.on_sample(t, model, y, yp);
    }

    /// The whole period that ends at `t`, if `t` is a period boundary.
    fn period_ending_at(&self, t: f64) -> Option<usize> {
        let p = (t - self.t0) / self.settings.period;
        let whole = p.round();
        ((p - whole).abs() < 1e-9 && whole >= 0.0).then_some(whole as usize)
    }

    /// Records the state `y` at time `t` (every frame may be passed: only period boundaries are
    /// kept) and returns the extrapolated state to continue from when this boundary is on the
    /// schedule: a copy of `y` with the periodic unknowns replaced, and the record of the jump.
    /// `remaining` is the time left in the run, s.
    pub fn at_frame(
        &mut self,
        t: f64,
        model: &RodModel,
        y: &[f64],
        remaining: f64,
    ) -> Option<(Vec<f64>, Extrapolation)> {
        let p = self.period_ending_at(t)?;
        let l = model.layout;
        let origin = [y[l.x(0)], y[l.z(0)]];
        let velocity = self.origin.map(|o| {
            let v = |c: usize| {
                if self.settings.drifting[c] {
                    (origin[c] - o[c]) / self.settings.period
                } else {
                    0.0
                }
            };
            [v(0), v(1)]
        });
        self.origin = Some(origin);
        self.states
            .push(self.periodic.iter().map(|&i| y[i]).collect());
        let samples = std::mem::take(&mut self.samples);
        // The boundary's sample opens the next period's.
        if let (Some(last), true) = (samples.last(), self.memory_due()) {
            self.samples.push(last.clone());
        }
        let room = remaining >= 2.0 * self.settings.period * (1.0 - 1e-9);
        if let (true, Some(velocity)) = (
            room && self.settings.periodic_memory_at.contains(&p),
            velocity,
        ) {
            return self.periodic_memory(p, t, model, &samples, velocity);
        }
        let due = self.settings.extrapolate_at.contains(&p) && room && self.states.len() >= 3;
        if !due {
            return None;
        }
        let clock = std::time::Instant::now();
        let take = self.states.len().min(self.settings.window.max(3));
        let used = &self.states[self.states.len() - take..];
        let weights = self.weights(used.last()?);
        let fixed_point = reduced_rank_extrapolation(used, &weights)?;
        let mut next = y.to_vec();
        let mut change = 0.0;
        for ((&i, &v), w) in self.periodic.iter().zip(&fixed_point).zip(&weights) {
            change += ((v - y[i]) * w).powi(2);
            next[i] = v;
        }
        let jump = Extrapolation {
            period: p,
            kind: JumpKind::FixedPoint,
            time: t,
            states: take,
            state_change: (change / weights.len().max(1) as f64).sqrt(),
            speed_change: 0.0,
            height_change: 0.0,
            load_evaluations: 0,
            wall_s: clock.elapsed().as_secs_f64(),
        };
        // The jumped-to state starts the next sequence.
        self.states = vec![fixed_point];
        Some((next, jump))
    }

    /// The state at the end of `samples` (the period that ends at `t`, of mean drift velocity
    /// `velocity`) with its memory states replaced by their periodic response and its drift
    /// velocity balanced ([`super::periodic_memory::balanced_periodic_state`]); None when the
    /// samples do not cover the whole period.
    fn periodic_memory(
        &mut self,
        p: usize,
        t: f64,
        model: &RodModel,
        samples: &[Sample],
        velocity: [f64; 2],
    ) -> Option<(Vec<f64>, Extrapolation)> {
        let covered = match (samples.first(), samples.last()) {
            (Some(a), Some(b)) => b.0 - a.0,
            _ => return None,
        };
        if (covered - self.settings.period).abs() > 1e-6 * self.settings.period {
            return None;
        }
        let clock = std::time::Instant::now();
        let floating = self.settings.drifting == [true, false];
        let balanced =
            super::periodic_memory::balanced_periodic_state(model, samples, velocity, floating)?;
        let next = balanced.state;
        let speed = velocity[0].hypot(velocity[1]);
        let relative = |v: f64| if speed > 0.0 { v / speed } else { 0.0 };
        let speed_change = relative(balanced.shift[0].hypot(balanced.shift[1]));
        let height_change = relative(balanced.heave.abs() / self.settings.period);
        let y = &samples.last()?.1;
        let fixed: Vec<f64> = self.periodic.iter().map(|&i| next[i]).collect();
        let weights = self.weights(&fixed);
        let change = self
            .periodic
            .iter()
            .zip(&weights)
            .map(|(&i, w)| ((next[i] - y[i]) * w).powi(2))
            .sum::<f64>();
        self.states = vec![fixed];
        Some((
            next,
            Extrapolation {
                period: p,
                kind: JumpKind::PeriodicMemory,
                time: t,
                states: samples.len(),
                state_change: (change / weights.len().max(1) as f64).sqrt(),
                speed_change,
                height_change,
                load_evaluations: balanced.load_evaluations,
                wall_s: clock.elapsed().as_secs_f64(),
            },
        ))
    }

    /// IDA's error weights 1 / (rtol |x| + atol) at the state `x`.
    fn weights(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .zip(&self.atol)
            .map(|(v, a)| 1.0 / (self.rtol * v.abs() + a))
            .collect()
    }
}

/// RRE (module doc) of the sequence `states` (at least 3, equally long) in the norm weighted by
/// `weights`: sum_i gamma_i x_{i+1}. None when the differences vanish (a converged sequence:
/// nothing to extrapolate along) or the result is not finite.
pub fn reduced_rank_extrapolation(states: &[Vec<f64>], weights: &[f64]) -> Option<Vec<f64>> {
    if states.len() < 3 {
        return None;
    }
    let n = weights.len();
    let diffs = nalgebra::DMatrix::from_fn(n, states.len() - 1, |r, c| {
        (states[c + 1][r] - states[c][r]) * weights[r]
    });
    let gamma = gram_weights(&diffs).or_else(|| dependent_weights(&diffs))?;
    let s: Vec<f64> = (0..n)
        .map(|r| {
            gamma
                .iter()
                .enumerate()
                .map(|(i, g)| g * states[i + 1][r])
                .sum()
        })
        .collect();
    s.iter().all(|v| v.is_finite()).then_some(s)
}

/// gamma = G^-1 1 / (1^T G^-1 1), G = R^T R from the QR factors of the weighted differences
/// (columns u_i); None when R is singular to round-off (dependent differences).
fn gram_weights(diffs: &nalgebra::DMatrix<f64>) -> Option<Vec<f64>> {
    let m = diffs.ncols();
    if diffs.nrows() < m {
        return None;
    }
    let r = diffs.clone().qr().r();
    let diag_max = (0..m).map(|i| r[(i, i)].abs()).fold(0.0, f64::max);
    if !diag_max.is_finite()
        || diag_max == 0.0
        || (0..m).any(|i| r[(i, i)].abs() < 1e-12 * diag_max)
    {
        return None;
    }
    let ones = nalgebra::DVector::from_element(m, 1.0);
    let w = r.transpose().solve_lower_triangular(&ones)?;
    let z = r.solve_upper_triangular(&w)?;
    let sum: f64 = z.iter().sum();
    Some(z.iter().map(|v| v / sum).collect())
}

/// The same minimum where the differences are dependent (fewer slow modes than differences):
/// with gamma_last = 1 - sum of the others, the plain least squares
/// min || u_last + sum_i gamma_i (u_i - u_last) ||, solved by the SVD (minimum norm).
fn dependent_weights(diffs: &nalgebra::DMatrix<f64>) -> Option<Vec<f64>> {
    let (n, m) = (diffs.nrows(), diffs.ncols() - 1);
    let last = nalgebra::DVector::from_fn(n, |r, _| -diffs[(r, m)]);
    let spread = nalgebra::DMatrix::from_fn(n, m, |r, c| diffs[(r, c)] - diffs[(r, m)]);
    let svd = spread.svd(true, true);
    let largest = svd.singular_values.max();
    if !largest.is_finite() || largest == 0.0 {
        return None;
    }
    let c = svd.solve(&last, 1e-12 * largest).ok()?;
    let mut gamma: Vec<f64> = c.iter().copied().collect();
    gamma.push(1.0 - c.iter().sum::<f64>());
    Some(gamma)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A linear map with two modes (multipliers 0.9 and 0.5): RRE from four iterates (k = 2)
    /// finds the fixed point to round-off, as it must for at most k modes (module doc).
    #[test]
    fn rre_finds_the_fixed_point_of_a_linear_map_with_two_modes() {
        // x* = (1, -2, 3); modes along (1, 1, 0) (0.9) and (0, 1, -1) (0.5).
        let fixed = [1.0, -2.0, 3.0];
        let iterate = |p: i32| -> Vec<f64> {
            let (a, b) = (0.9f64.powi(p), 0.5f64.powi(p));
            vec![
                fixed[0] + 2.0 * a,
                fixed[1] + 2.0 * a - 3.0 * b,
                fixed[2] + 3.0 * b,
            ]
        };
        let states: Vec<Vec<f64>> = (0..4).map(iterate).collect();
        let s = reduced_rank_extrapolation(&states, &[1.0; 3]).unwrap();
        for (v, f) in s.iter().zip(fixed) {
            assert!((v - f).abs() < 1e-12, "{s:?}");
        }
    }

    /// One mode: three states give Aitken's extrapolation, exact for a single geometric mode.
    #[test]
    fn rre_from_three_states_is_aitken_on_one_mode() {
        let states: Vec<Vec<f64>> = (0..3)
            .map(|p| vec![5.0 + 0.8f64.powi(p), -1.0 - 2.0 * 0.8f64.powi(p)])
            .collect();
        let s = reduced_rank_extrapolation(&states, &[1.0, 10.0]).unwrap();
        assert!(
            (s[0] - 5.0).abs() < 1e-12 && (s[1] + 1.0).abs() < 1e-12,
            "{s:?}"
        );
        // A converged sequence has no direction to extrapolate along.
        let flat = vec![vec![1.0, 2.0]; 3];
        assert!(reduced_rank_extrapolation(&flat, &[1.0, 1.0]).is_none());
    }

    /// The schedule: only period boundaries are recorded, the jump comes at the listed period
    /// and leaves the drifting coordinate (x_0) as integrated.
    #[test]
    fn the_map_jumps_at_the_scheduled_period_and_keeps_the_drift() {
        let model = RodModel::new(2, 1.0, 1.0, crate::dynamics::boundary::Boundary::Free);
        let layout = model.layout;
        let settings = PeriodMapSettings {
            period: 1.0,
            drifting: [true, false],
            extrapolate_at: vec![2],
            periodic_memory_at: vec![],
            window: 3,
        };
        let mut map = PeriodMap::new(settings, &layout, 0.0, 1e-6, &vec![1e-9; layout.size()]);
        let state = |p: usize| {
            let mut y = vec![0.0; layout.size()];
            y[layout.x(0)] = 7.0 * p as f64;
            y[layout.z(0)] = 1.0 + 0.5f64.powi(p as i32);
            y[layout.theta(0)] = 0.3 - 0.6 * 0.5f64.powi(p as i32);
            y[layout.theta(1)] = -0.2 + 0.4 * 0.5f64.powi(p as i32);
            y
        };
        assert!(map.at_frame(0.0, &model, &state(0), 10.0).is_none());
        assert!(map.at_frame(0.5, &model, &state(0), 9.5).is_none());
        assert!(map.at_frame(1.0, &model, &state(1), 9.0).is_none());
        let (y, jump) = map.at_frame(2.0, &model, &state(2), 8.0).unwrap();
        assert_eq!((jump.period, jump.states), (2, 3));
        assert_eq!(y[layout.x(0)], 14.0);
        for (i, v) in [
            (layout.z(0), 1.0),
            (layout.theta(0), 0.3),
            (layout.theta(1), -0.2),
        ] {
            assert!((y[i] - v).abs() < 1e-12, "{i}: {}", y[i]);
        }
        assert!(jump.state_change > 0.0);
    }
}
