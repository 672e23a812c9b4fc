//! One Radau step: starting values, the simplified Newton iteration, the error estimate and
//! RADAU5's step-size and Jacobian-reuse decisions (the formulas are in the module doc of
//! [`super`]).
use nalgebra::Complex;
use solver_ffi::DaeProblem;

use super::collocation::Collocation;
use super::{Radau, RadauError};

/// RADAU5's safety factor and bounds of h_new / h.
const SAFE: f64 = 0.9;
const MIN_RATIO: f64 = 0.2;
const MAX_RATIO: f64 = 8.0;
/// The first Newton iteration whose contraction may predict a too slow convergence and shrink
/// the step (RADAU5: the second). The second iteration's theta is one ratio |dV_2| / |dV_1|,
/// set by the starting value's error, and the iteration then speeds up: on the Table 1 sheet
/// with the water's inertia (rtol 1e-6, RADAU5's options) it is 0.14 at the median (0.31 at
/// the 90th percentile) with a fresh Jacobian, the third's running estimate 0.04, and 1432 of
/// some 5000 attempts were abandoned at the second. With THET 0.1, keep_step [0.99, 2] and a
/// Newton tolerance of 0.1, judging from the third cut the Newton failures from 975 to 163 and
/// the steps from 3441 to 2849 (1.47 to 1.23 s CPU). With the rod's options
/// ([`crate::dynamics::driver::radau_options`]) judging from the third, fourth, fifth or never
/// (a failure then only when theta >= 0.99 or after `max_newton`) gave 623, 374, 325, 298
/// Newton failures on the Table 1 sheet in 3425, 3202, 3118, 3163 steps, 1513, 1283, 1197,
/// 1225 factorizations and 43814, 41145, 39891, 40635 residuals, the speed within 6e-8 of
/// Radau's at rtol 1e-9 in each: half the attempts the third iteration gave up would have
/// converged. On Fig. 9 the fifth is neutral (1801 against 1804 steps, 550 against 563
/// factorizations); never judging moved Fig. 12's speed error from 3.5e-6 to 1.0e-5, the fifth
/// to 4.3e-6.
const SLOW_TEST_FROM: usize = 5;
/// Consecutive singular stage systems before giving up.
const MAX_SINGULAR: u32 = 5;

/// How a Newton iteration ended.
pub(super) enum Newton {
    Converged {
        iterations: usize,
    },
    /// Divergent, out of iterations, or a recoverable residual failure: halve the step.
    Failed,
    /// Converging too slowly to finish in time: shrink the step by this factor.
    Slow(f64),
}

/// The work vectors of a step, kept between steps so that a step allocates nothing.
#[derive(Debug, Clone, Default)]
pub(crate) struct StepBuffers {
    /// The stages' y and y' (the first: also the error estimate's y_n + err and its
    /// linearization's argument).
    stage_y: [Vec<f64>; 3],
    stage_yp: [Vec<f64>; 3],
    /// Transformed increments V, stage residuals G (the error estimate's right-hand side,
    /// estimate and residual) and the real Newton increment dV_1.
    v: [Vec<f64>; 3],
    g: [Vec<f64>; 3],
    dv: Vec<f64>,
    /// dV_2 + i dV_3.
    complex: Vec<Complex<f64>>,
    /// The weights atol + rtol |y_n|.
    scale: Vec<f64>,
    /// 1 / scale^2: Newton's norm by multiplications.
    inv_scale_squared: Vec<f64>,
    /// Zeros: the residual handed to the problem's Jacobian.
    pub(super) zero_residual: Vec<f64>,
}

impl StepBuffers {
    pub(super) fn new(n: usize) -> StepBuffers {
        let vectors = || std::array::from_fn(|_| vec![0.0; n]);
        StepBuffers {
            stage_y: vectors(),
            stage_yp: vectors(),
            v: vectors(),
            g: vectors(),
            dv: vec![0.0; n],
            complex: vec![Complex::new(0.0, 0.0); n],
            scale: vec![0.0; n],
            inv_scale_squared: vec![0.0; n],
            zero_residual: vec![0.0; n],
        }
    }
}

/// Z = M V (or V = M Z) applied unknown by unknown for a 3 x 3 M.
fn transform(m: &[[f64; 3]; 3], v: &[Vec<f64>; 3], out: &mut [Vec<f64>; 3]) {
    let n = v[0].len();
    // Slices of one length n: the loop runs without bounds checks.
    let (v0, v1, v2) = (&v[0][..n], &v[1][..n], &v[2][..n]);
    let [o0, o1, o2] = out;
    let (o0, o1, o2) = (&mut o0[..n], &mut o1[..n], &mut o2[..n]);
    for i in 0..n {
        let x = [v0[i], v1[i], v2[i]];
        o0[i] = m[0][0] * x[0] + m[0][1] * x[1] + m[0][2] * x[2];
        o1[i] = m[1][0] * x[0] + m[1][1] * x[1] + m[1][2] * x[2];
        o2[i] = m[2][0] * x[0] + m[2][1] * x[1] + m[2][2] * x[2];
    }
}

impl<P: DaeProblem> Radau<P> {
    /// Takes one accepted step (after as many rejected attempts as it needs); returns the
    /// number of attempts.
    pub(super) fn step(&mut self) -> Result<u64, RadauError> {
        let mut attempts = 0;
        loop {
            attempts += 1;
            let h = self.h.expect("solve_to sets the first step");
            if self.t + 0.1 * h == self.t || !h.is_finite() {
                return Err(RadauError::StepTooSmall {
                    t: self.t,
                    h,
                    cause: "repeated failures".into(),
                });
            }
            if self.control.jacobian_stale {
                self.evaluate_jacobian()?;
            }
            if self.systems.h != Some(h) {
                self.stats.factorizations += 1;
                let eigen = (self.tab.gamma, self.tab.alpha, self.tab.beta);
                if let Err(e) = self.systems.factor(&self.jy, &self.jyp, eigen, h) {
                    self.control.singular += 1;
                    if self.control.singular > MAX_SINGULAR {
                        return Err(RadauError::StepTooSmall {
                            t: self.t,
                            h,
                            cause: format!(
                                "stage system singular {} times (complex: {}, column {})",
                                self.control.singular, e.complex, e.column
                            ),
                        });
                    }
                    self.stats.newton_failures += 1;
                    self.retry(h * 0.5, true);
                    continue;
                }
                self.control.singular = 0;
            }
            match self.newton(h)? {
                Newton::Failed => {
                    self.stats.newton_failures += 1;
                    self.retry(h * 0.5, true);
                }
                Newton::Slow(factor) => {
                    self.stats.newton_failures += 1;
                    self.retry(h * factor, true);
                }
                Newton::Converged { iterations } => {
                    let err = self.error_estimate(h)?;
                    if self.decide(h, err, iterations) {
                        return Ok(attempts);
                    }
                }
            }
        }
    }

    /// A new attempt from the same state with step h. With `renew_jacobian` (a Newton
    /// failure, or a rejection after slow convergence) the Jacobian is re-evaluated unless it
    /// already belongs to this state.
    fn retry(&mut self, h: f64, renew_jacobian: bool) {
        self.h = Some(h);
        self.control.rejected = true;
        if renew_jacobian && !self.control.jacobian_fresh {
            self.control.jacobian_stale = true;
        }
    }

    /// Z from the last step's collocation polynomial extrapolated (zero on the first step).
    fn starting_values(&mut self, h: f64) {
        let (t, c) = (self.t, self.tab.c);
        match (&self.dense, self.control.first) {
            (Some(poly), false) => {
                for (zi, ci) in self.z.iter_mut().zip(c) {
                    poly.increment(t + ci * h, t, zi);
                }
            }
            _ => self.z.iter_mut().for_each(|zi| zi.fill(0.0)),
        }
    }

    /// The stage residuals F(t_n + c_i h, y_n + Z_i, (1/h) sum_j w_ij Z_j) into `buf.g`; false
    /// on a recoverable failure. The three stages' arguments are formed in one pass.
    fn stage_residuals(&mut self, h: f64, buf: &mut StepBuffers) -> Result<bool, RadauError> {
        let (n, c) = (self.n, self.tab.c);
        // W / h: multiplications in the loop, no division per unknown.
        let w = self.tab.w.map(|row| row.map(|x| x / h));
        {
            // Slices of one length n: the loop runs without bounds checks.
            let [y0, y1, y2] = &mut buf.stage_y;
            let [p0, p1, p2] = &mut buf.stage_yp;
            let (y0, y1, y2) = (&mut y0[..n], &mut y1[..n], &mut y2[..n]);
            let (p0, p1, p2) = (&mut p0[..n], &mut p1[..n], &mut p2[..n]);
            let (yn, z0, z1, z2) = (
                &self.y[..n],
                &self.z[0][..n],
                &self.z[1][..n],
                &self.z[2][..n],
            );
            for k in 0..n {
                let (a, b, d) = (z0[k], z1[k], z2[k]);
                y0[k] = yn[k] + a;
                y1[k] = yn[k] + b;
                y2[k] = yn[k] + d;
                p0[k] = w[0][0] * a + w[0][1] * b + w[0][2] * d;
                p1[k] = w[1][0] * a + w[1][1] * b + w[1][2] * d;
                p2[k] = w[2][0] * a + w[2][1] * b + w[2][2] * d;
            }
        }
        let stages = buf.stage_y.iter().zip(&buf.stage_yp).zip(&mut buf.g);
        for (((y, yp), g), ci) in stages.zip(c) {
            if !self.residual(self.t + ci * h, y, yp, g)? {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// The increments of one simplified Newton iteration from the stage residuals `buf.g`:
    /// dV_1 into `buf.dv`, dV_2 + i dV_3 into `buf.complex` (-T^-1 G formed in one pass).
    fn newton_increments(&mut self, buf: &mut StepBuffers) {
        let n = self.n;
        // -T^-1: the same products as T^-1 then negation, bit for bit.
        let m = self.tab.t_inv.map(|row| row.map(|x| -x));
        let (g0, g1, g2) = (&buf.g[0][..n], &buf.g[1][..n], &buf.g[2][..n]);
        let (dv, b) = (&mut buf.dv[..n], &mut buf.complex[..n]);
        for k in 0..n {
            let x = [g0[k], g1[k], g2[k]];
            dv[k] = m[0][0] * x[0] + m[0][1] * x[1] + m[0][2] * x[2];
            b[k] = Complex::new(
                m[1][0] * x[0] + m[1][1] * x[1] + m[1][2] * x[2],
                m[2][0] * x[0] + m[2][1] * x[1] + m[2][2] * x[2],
            );
        }
        self.systems.solve_real(&mut buf.dv);
        self.systems.solve_complex(&mut buf.complex);
    }

    /// V += dV and Z = T V in one pass; returns |dV| in Newton's weighted RMS norm.
    fn update_increments(&mut self, buf: &mut StepBuffers) -> f64 {
        let (n, t) = (self.n, self.tab.t);
        let (dv, b, weight) = (&buf.dv[..n], &buf.complex[..n], &buf.inv_scale_squared[..n]);
        let [v0, v1, v2] = &mut buf.v;
        let (v0, v1, v2) = (&mut v0[..n], &mut v1[..n], &mut v2[..n]);
        let [z0, z1, z2] = &mut self.z;
        let (z0, z1, z2) = (&mut z0[..n], &mut z1[..n], &mut z2[..n]);
        let mut sum = 0.0;
        for k in 0..n {
            let (d0, d1, d2) = (dv[k], b[k].re, b[k].im);
            sum += (d0 * d0 + d1 * d1 + d2 * d2) * weight[k];
            let x = [v0[k] + d0, v1[k] + d1, v2[k] + d2];
            (v0[k], v1[k], v2[k]) = (x[0], x[1], x[2]);
            z0[k] = t[0][0] * x[0] + t[0][1] * x[1] + t[0][2] * x[2];
            z1[k] = t[1][0] * x[0] + t[1][1] * x[1] + t[1][2] * x[2];
            z2[k] = t[2][0] * x[0] + t[2][1] * x[1] + t[2][2] * x[2];
        }
        (sum / (3 * n) as f64).sqrt()
    }

    /// RADAU5's simplified Newton iteration on the stage increments.
    pub(super) fn newton(&mut self, h: f64) -> Result<Newton, RadauError> {
        let mut buf = std::mem::take(&mut self.buffers);
        let outcome = self.newton_with(h, &mut buf);
        self.buffers = buf;
        outcome
    }

    /// [`Radau::newton`] with the step's work vectors.
    fn newton_with(&mut self, h: f64, buf: &mut StepBuffers) -> Result<Newton, RadauError> {
        let nit = self.opts.max_newton;
        self.starting_values(h);
        self.scale_into(&mut buf.scale);
        for (w, s) in buf.inv_scale_squared.iter_mut().zip(&buf.scale) {
            *w = 1.0 / (s * s);
        }
        transform(&self.tab.t_inv, &self.z, &mut buf.v);
        self.control.faccon = self.control.faccon.max(f64::EPSILON).powf(0.8);
        self.control.theta = self.opts.jacobian_reuse.abs();
        let (mut dyno_old, mut thq_old) = (0.0, 0.0);
        for k in 1..=nit {
            if !self.stage_residuals(h, buf)? {
                return Ok(Newton::Failed);
            }
            self.newton_increments(buf);
            self.stats.newton_iterations += 1;
            // Z is updated before the tests: an abandoned attempt starts afresh from the
            // polynomial, so its Z is not read again.
            let dyno = self.update_increments(buf);
            if k > 1 && k < nit {
                let thq = dyno / dyno_old;
                self.control.theta = if k == 2 { thq } else { (thq * thq_old).sqrt() };
                thq_old = thq;
                let theta = self.control.theta;
                if theta >= 0.99 || !theta.is_finite() {
                    return Ok(Newton::Failed);
                }
                self.control.faccon = theta / (1.0 - theta);
                let left = (nit - 1 - k) as f64;
                let dyth = self.control.faccon * dyno * theta.powf(left) / self.newton_tol;
                if dyth >= 1.0 && k >= SLOW_TEST_FROM {
                    let qnewt = dyth.clamp(1e-4, 20.0);
                    return Ok(Newton::Slow(0.8 * qnewt.powf(-1.0 / (4.0 + left))));
                }
            }
            dyno_old = dyno.max(f64::EPSILON);
            if !dyno.is_finite() {
                return Ok(Newton::Failed);
            }
            if self.control.faccon * dyno <= self.newton_tol {
                return Ok(Newton::Converged { iterations: k });
            }
        }
        Ok(Newton::Failed)
    }

    /// RADAU5's embedded error estimate, in the weighted RMS norm.
    fn error_estimate(&mut self, h: f64) -> Result<f64, RadauError> {
        let mut buf = std::mem::take(&mut self.buffers);
        let outcome = self.error_estimate_with(h, &mut buf);
        self.buffers = buf;
        outcome
    }

    /// [`Radau::error_estimate`] with the step's work vectors.
    fn error_estimate_with(&mut self, h: f64, buf: &mut StepBuffers) -> Result<f64, RadauError> {
        let d = self.tab.d.map(|x| x / h);
        self.scale_into(&mut buf.scale);
        let v = &mut buf.stage_yp[0];
        for (k, vk) in v.iter_mut().enumerate() {
            *vk = self.yp[k] + d[0] * self.z[0][k] + d[1] * self.z[1][k] + d[2] * self.z[2][k];
        }
        let [rhs, err, r] = &mut buf.g;
        self.jyp_nonzeros.mul_vec(v, rhs);
        err.copy_from_slice(rhs);
        self.systems.solve_real(err);
        let mut norm = self.error_norm(err, &buf.scale);
        if norm >= 1.0 && (self.control.first || self.control.rejected) {
            // The filtered estimate: the residual at y_n + err replaces the linearization.
            let y = &mut buf.stage_y[0];
            for ((yk, a), b) in y.iter_mut().zip(&self.y).zip(err.iter()) {
                *yk = a + b;
            }
            let t = self.t;
            let yp = std::mem::take(&mut self.yp);
            let fine = self.residual(t, y, &yp, r);
            self.yp = yp;
            if fine? {
                err.iter_mut()
                    .zip(rhs.iter().zip(r.iter()))
                    .for_each(|(e, (a, b))| *e = a - b);
                self.systems.solve_real(err);
                norm = self.error_norm(err, &buf.scale);
            }
        }
        Ok(norm)
    }

    fn error_norm(&self, err: &[f64], scale: &[f64]) -> f64 {
        let mask = self.opts.error_test.as_deref();
        let (mut sum, mut count) = (0.0, 0usize);
        for k in 0..self.n {
            if mask.is_none_or(|m| m[k]) {
                sum += (err[k] / scale[k]).powi(2);
                count += 1;
            }
        }
        let norm = (sum / count as f64).sqrt();
        if norm.is_nan() {
            f64::INFINITY
        } else {
            norm.max(1e-10)
        }
    }

    /// Accepts (true) or rejects the attempt of size h with error `err` after `newt` Newton
    /// iterations, choosing the next step size and whether to keep the Jacobian and factors.
    fn decide(&mut self, h: f64, err: f64, newt: usize) -> bool {
        let nit = self.opts.max_newton as f64;
        let fac = SAFE.min(SAFE * (1.0 + 2.0 * nit) / (newt as f64 + 2.0 * nit));
        let mut quot = (err.powf(0.25) / fac).clamp(1.0 / MAX_RATIO, 1.0 / MIN_RATIO);
        if err >= 1.0 {
            self.stats.error_test_failures += 1;
            let h_new = if self.control.first {
                0.1 * h
            } else {
                h / quot
            };
            // Newton converged fast with this Jacobian: the error, not the Jacobian, failed,
            // so the retry keeps it (RADAU5 re-evaluates it after every rejection).
            let jacobian_fine = self.control.theta <= self.opts.jacobian_reuse;
            self.retry(h_new, !jacobian_fine);
            return false;
        }
        if let Some((h_acc, err_acc)) = self.control.accepted {
            let gus = (h_acc / h) * (err * err / err_acc).powf(0.25) / SAFE;
            quot = quot.max(gus.clamp(1.0 / MAX_RATIO, 1.0 / MIN_RATIO));
        }
        self.control.accepted = Some((h, err.max(1e-2)));
        let mut h_new = h / quot;
        if self.control.rejected {
            h_new = h_new.min(h);
        }
        self.accept(h);
        let reuse = self.control.theta <= self.opts.jacobian_reuse;
        let ratio = h_new / h;
        let (keep_low, keep_high) = self.opts.keep_step;
        self.h = Some(if reuse && (keep_low..=keep_high).contains(&ratio) {
            h
        } else {
            h_new
        });
        self.control.jacobian_stale = !reuse;
        true
    }

    /// Moves to t_n + h: y = y_n + Z_3, y' = Y'_3, the step's polynomial for dense output.
    pub(super) fn accept(&mut self, h: f64) {
        let w = self.tab.w[2];
        let poly = self.dense.get_or_insert_with(Collocation::default);
        poly.set(self.t, h, &self.tab.c, &self.y, &self.z);
        for k in 0..self.n {
            self.yp[k] = (w[0] * self.z[0][k] + w[1] * self.z[1][k] + w[2] * self.z[2][k]) / h;
            self.y[k] += self.z[2][k];
        }
        self.t += h;
        self.stats.steps += 1;
        self.stats.last_step = h;
        self.control.first = false;
        self.control.rejected = false;
        self.control.jacobian_fresh = false;
    }
}
