//! The damped Newton update shared by the small- and large-deflection solvers.
//!
//! Given the state u, the Newton direction du (J du = r) and the max-norm r0 of the current
//! residual, the step u - alpha du is halved from alpha = 1 until the residual's max-norm falls
//! below r0, or alpha < 1e-3 (then the step is taken anyway), or r0 = 0.

/// The max-norm of a residual.
pub fn max_norm(r: &[f64]) -> f64 {
    r.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

/// A damped Newton step: the new state, its residual and the damping alpha used.
pub struct DampedStep {
    pub state: Vec<f64>,
    pub residual: Vec<f64>,
    pub alpha: f64,
}

/// Backtracks along -du from u (see the module doc).
pub fn damped_step(
    u: &[f64],
    du: &[f64],
    r0: f64,
    residual: impl Fn(&[f64]) -> Vec<f64>,
) -> DampedStep {
    let mut alpha = 1.0;
    loop {
        let state: Vec<f64> = u.iter().zip(du).map(|(a, d)| a - alpha * d).collect();
        let rt = residual(&state);
        if max_norm(&rt) < r0 || alpha < 1e-3 || r0 == 0.0 {
            return DampedStep {
                state,
                residual: rt,
                alpha,
            };
        }
        alpha *= 0.5;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_step_is_kept_when_it_reduces_the_residual() {
        // r(u) = u - 1 from u = 3: the Newton direction du = 2 lands exactly on the root.
        let s = damped_step(&[3.0], &[2.0], 2.0, |u| vec![u[0] - 1.0]);
        assert_eq!(s.alpha, 1.0);
        assert_eq!(s.state, vec![1.0]);
        assert_eq!(s.residual, vec![0.0]);
    }

    #[test]
    fn overshooting_step_is_halved() {
        // r(u) = u from u = 1 with a direction four times too long: alpha = 1 gives |r| = 3,
        // alpha = 0.5 gives |r| = 1 (not below r0 = 1), alpha = 0.25 gives 0.
        let s = damped_step(&[1.0], &[4.0], 1.0, |u| vec![u[0]]);
        assert_eq!(s.alpha, 0.25);
        assert_eq!(s.state, vec![0.0]);
    }
}
