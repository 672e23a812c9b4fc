//! The periodic-memory jump of the period map: the state at the end of a period with the
//! unsteady fluid's memory states replaced by their periodic response to the period's motion,
//! and its drift velocity set to the one at which that motion balances its loads.
//!
//! # Why
//! The slow part of a start-up with the water's inertia is the kernel's memory: the states of
//! its slow poles (rates down to w_lo / 10, multipliers exp(-lambda T) of 0.7 per period with
//! the default band) carry the Stokes layer's history, and the swimming speed moves with them.
//! RRE on the period-boundary states needs a geometric sequence and the first periods are not
//! one (see [`super::period_map`]); the memory states, though, are linear filters of the motion,
//! so the states a periodic motion would carry are known once the motion is.
//!
//! # What
//! Given the samples (t_m, y_m, y'_m), m = 0..M, of one period, its mean drift velocity U
//! (direction e) and the section velocities (u, w) of every node:
//!
//! 1. for a rigid translation delta e added to the motion, the memory states along the period
//!    are the periodic solution of p' = -lambda (p + a v) for v the shifted section velocity
//!    ([`crate::physics::fluid::unsteady::MemoryKernel::periodic_states`]);
//! 2. the mean load along e over the period, F(delta), is the trapezoidal mean of every load
//!    on the rod at the shifted samples (node velocities + delta e, memory states of step 1)
//!    less the body's inertia -m a and the interior reactive load -d/dt (m w n), whose means
//!    vanish in a periodic state (as do the memory parts' means, which step 1 makes periodic).
//!    A periodic free swimmer has F = 0: the speed at which the period's shape history swims;
//! 3. delta solves F(delta) = 0 (bracketed, then the Illinois variant of regula falsi);
//! 4. the new state is the period's last, with v_0 + delta e and the memory states of step 1.
//!
//! Held frames and other runs without drift get step 1 alone (delta = 0).
use super::period_map::Sample;
use crate::analysis::thrust_budget::BudgetPart;
use crate::dynamics::rod::RodModel;
use crate::physics::root_bracket::illinois;

/// The state to continue from, with what the balance changed.
pub struct Balanced {
    pub state: Vec<f64>,
    /// The drift shift delta e added to every node's velocity, m/s.
    pub shift: [f64; 2],
    /// The height added to every node (a floating sheet; else 0), m.
    pub heave: f64,
}

/// The state to continue from and the drift shift delta e applied (module doc); None without
/// auxiliary states (the unsteady fluid's memory) or with fewer than two samples.
pub fn balanced_periodic_state(
    model: &RodModel,
    samples: &[Sample],
    velocity: [f64; 2],
    floating: bool,
) -> Option<Balanced> {
    model.auxiliary_term.as_ref()?;
    let motion: Vec<_> = samples
        .iter()
        .map(|(_, y, yp)| model.unpacked(y, yp))
        .collect();
    let (dt, period) = match samples {
        [a, b, .., c] => (b.0 - a.0, c.0 - a.0),
        _ => return None,
    };
    let l = model.layout;
    // The samples raised by `heave` and translated at `shift`, with their periodic memory.
    let shifted = |shift: [f64; 2], heave: f64, all: bool| -> Vec<Vec<f64>> {
        let from = if all { 0 } else { samples.len() - 1 };
        let mut ys: Vec<Vec<f64>> = samples[from..].iter().map(|s| s.1.clone()).collect();
        for y in ys.iter_mut() {
            for k in 0..=l.segments {
                y[l.vx(k)] += shift[0];
                y[l.vz(k)] += shift[1];
                y[l.z(k)] += heave;
            }
        }
        model.set_periodic_auxiliary_states(&motion, dt, shift, &mut ys);
        ys
    };
    let mean_load = |shift: [f64; 2], heave: f64, e: [f64; 2]| {
        let ys = shifted(shift, heave, true);
        let along: Vec<f64> = ys
            .iter()
            .zip(samples)
            .map(|(y, (t, _, yp))| balance_load(model, t.to_owned(), y, yp, e))
            .collect();
        trapezoid_mean(&along)
    };
    // A floating sheet's height: the mean vertical load is linear in it (buoyancy), so the
    // root is one secant step; its mean heave velocity over the period is taken out.
    let l0 = samples[0].1[l.z(0)];
    let heave = if floating {
        let vertical = |h: f64| mean_load([0.0, 0.0], h, [0.0, 1.0]);
        let probe = 1e-3 * model.length;
        let (f0, f1) = (vertical(0.0), vertical(probe));
        if f1 != f0 {
            -f0 * probe / (f1 - f0)
        } else {
            0.0
        }
    } else {
        0.0
    };
    let speed = velocity[0].hypot(velocity[1]);
    let shift = if speed > 0.0 && speed.is_finite() {
        let e = [velocity[0] / speed, velocity[1] / speed];
        let delta = balance_root(&|d| mean_load([d * e[0], d * e[1]], heave, e), speed)?;
        [delta * e[0], delta * e[1]]
    } else {
        [0.0, 0.0]
    };
    let mut end = shifted(shift, heave, false).pop()?;
    let last = &samples.last()?.1;
    // Only v_0 is differential: the other nodes' velocities follow from it and the rates.
    end[l.vx(0)] = last[l.vx(0)] + shift[0];
    end[l.vz(0)] = last[l.vz(0)] + shift[1];
    if floating {
        end[l.vz(0)] -= (last[l.z(0)] - l0) / period;
    }
    Some(Balanced {
        state: end,
        shift,
        heave,
    })
}

/// The loads on the rod at (t, y, y') along `e` that balance in a periodic state: all but the
/// body's inertia and the interior reactive load (module doc, step 2).
fn balance_load(model: &RodModel, t: f64, y: &[f64], yp: &[f64], e: [f64; 2]) -> f64 {
    model
        .load_totals(t, y, yp)
        .iter()
        .filter(|(part, _)| !matches!(part, BudgetPart::BodyInertia | BudgetPart::ReactiveInterior))
        .map(|(_, f)| f[0] * e[0] + f[1] * e[1])
        .sum()
}

/// The trapezoidal mean of equally spaced values (both ends included).
fn trapezoid_mean(v: &[f64]) -> f64 {
    match v {
        [] => 0.0,
        [only] => *only,
        [first, inner @ .., last] => {
            (0.5 * (first + last) + inner.iter().sum::<f64>()) / (v.len() - 1) as f64
        }
    }
}

/// The root of the mean load F(delta), decreasing in the drift shift delta: bracketed from 0 in
/// steps growing from a quarter of `speed`, then the Illinois variant of regula falsi to 1e-6
/// of `speed`. None when no sign change is found within -0.95 `speed` .. 20 `speed`.
fn balance_root(load: &dyn Fn(f64) -> f64, speed: f64) -> Option<f64> {
    let f0 = load(0.0);
    if f0 == 0.0 {
        return Some(0.0);
    }
    let direction = f0.signum();
    let limit = if direction > 0.0 { 20.0 } else { 0.95 } * speed;
    let (mut a, mut fa) = (0.0, f0);
    let mut step = 0.25 * speed;
    let (b, fb) = loop {
        let b = (a + direction * step).clamp(-limit, limit);
        let fb = load(b);
        if fb.signum() != direction {
            break (b, fb);
        }
        if b.abs() >= limit {
            return None;
        }
        (a, fa) = (b, fb);
        step *= 2.0;
    };
    Some(illinois((a, fa), (b, fb), 1e-6 * speed, 60, load))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_balance_root_finds_the_speed_of_a_nonlinear_balance() {
        // Thrust 5 - 0.3 U against a boundary-layer-like drag 0.2 U^1.5 (U = speed + delta).
        let speed = 2.0;
        let load = |d: f64| {
            let u: f64 = speed + d;
            5.0 - 0.3 * u - 0.2 * u.powf(1.5)
        };
        let delta = balance_root(&load, speed).unwrap();
        assert!(load(delta).abs() < 1e-9, "{delta}: {}", load(delta));
        // A load that never changes sign has no balance.
        assert!(balance_root(&|_| 1.0, speed).is_none());
    }

    #[test]
    fn trapezoid_mean_of_a_linear_ramp_is_its_midpoint() {
        assert!((trapezoid_mean(&[1.0, 2.0, 3.0, 4.0]) - 2.5).abs() < 1e-15);
    }
}
