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
//!
//! # Affine in the shift and the height
//! The trials of step 3 need no new memory states. The section velocities of node k at sample m
//! shifted by delta e are u + delta (e . t_m) and w + delta (e . n_m) (t, n the node's tangent and
//! normal at that sample, which the shift does not change), and the periodic solution of
//! p' = -lambda (p + a v) over the sampled period (v linear between samples,
//! [`crate::physics::fluid::unsteady::MemoryKernel::periodic_states`]) is a linear map of the
//! sequence v_0..v_M. So p_m(delta) = p_m(0) + delta q_m with q_m the periodic response to the
//! drive e . (t_m, n_m) alone, and every state the trials read,
//!
//!   y_m(delta, h) = y_m(0, 0) + delta dy_m/d delta + h Z,
//!
//! is affine: dy_m/d delta is e on every node's velocity and q_m on the memory states, Z is one
//! on every node's z (the height enters no memory state). Two periodic responses per balance
//! (to the motion and to the motion shifted at the drift speed, q_m their difference over it)
//! replace one per trial; `periodic_memory_states_are_affine_in_the_shift` (src/dynamics/rod.rs)
//! checks the identity against the direct response at another shift to 1e-10 of the states,
//! and `affine_samples_give_the_trial_loops_mean_load` the period-mean load against the trial
//! loop's to 1e-9 of the load.
//! Only the loads are nonlinear in delta (the boundary-layer drag's law, the reactive load's
//! quadratic flux), so F is evaluated per trial and the root found by secant steps
//! ([`balance_root`]): 3 to 7 evaluations of F a balance on the seed's sheets.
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
    /// Evaluations of the period-mean load F (the height's two and the drift root's).
    pub load_evaluations: usize,
}

/// The period's samples as functions of the drift shift delta (along `e`) and the height h:
/// y_m(delta, h) = base_m + delta slope_m + h Z, Z one on every node's z (module doc, "Affine
/// in the shift and the height").
struct AffineSamples<'a> {
    samples: &'a [Sample],
    /// y_m at delta = 0, h = 0: the sample with its periodic memory states.
    base: Vec<Vec<f64>>,
    /// d y_m / d delta: e on every node's velocity, the memory states' response to e.
    slope: Vec<Vec<f64>>,
    /// The indices of the nodes' z in y.
    heights: Vec<usize>,
}

impl<'a> AffineSamples<'a> {
    /// The base and the slope from two periodic-memory responses: to the motion as sampled and
    /// to it translated at `scale` e (scale: the drift speed, so that the difference is of the
    /// states' own size).
    fn new(model: &RodModel, samples: &'a [Sample], dt: f64, e: [f64; 2], scale: f64) -> Self {
        let l = model.layout;
        let motion: Vec<_> = samples
            .iter()
            .map(|(_, y, yp)| model.unpacked(y, yp))
            .collect();
        let mut base: Vec<Vec<f64>> = samples.iter().map(|s| s.1.clone()).collect();
        model.set_periodic_auxiliary_states(&motion, dt, [0.0, 0.0], &mut base);
        // d y / d delta: e on every node's velocity, (p(scale e) - p(0)) / scale on the memory.
        let mut slope = vec![vec![0.0; l.size()]; samples.len()];
        if scale > 0.0 {
            model.set_periodic_auxiliary_states(
                &motion,
                dt,
                [scale * e[0], scale * e[1]],
                &mut slope,
            );
            let memory: Vec<usize> = (0..=l.segments)
                .flat_map(|k| (0..l.memory).map(move |i| l.memory(k, i)))
                .collect();
            for (d, b) in slope.iter_mut().zip(&base) {
                for &i in &memory {
                    d[i] = (d[i] - b[i]) / scale;
                }
                for k in 0..=l.segments {
                    d[l.vx(k)] = e[0];
                    d[l.vz(k)] = e[1];
                }
            }
        }
        AffineSamples {
            samples,
            base,
            slope,
            heights: (0..=l.segments).map(|k| l.z(k)).collect(),
        }
    }

    /// y_m(delta, h) written into `y`.
    fn state_into(&self, m: usize, delta: f64, heave: f64, y: &mut [f64]) {
        for ((y, b), s) in y.iter_mut().zip(&self.base[m]).zip(&self.slope[m]) {
            *y = b + delta * s;
        }
        for &i in &self.heights {
            y[i] += heave;
        }
    }

    /// The period-mean load at (delta, h): the trapezoidal mean over the samples of
    /// [`balance_load`], N.
    fn mean_load(&self, model: &RodModel, delta: f64, heave: f64) -> [f64; 2] {
        let mut y = vec![0.0; model.layout.size()];
        let along: Vec<[f64; 2]> = self
            .samples
            .iter()
            .enumerate()
            .map(|(m, (t, _, yp))| {
                self.state_into(m, delta, heave, &mut y);
                balance_load(model, *t, &y, yp)
            })
            .collect();
        let component = |c: usize| trapezoid_mean(&along.iter().map(|f| f[c]).collect::<Vec<_>>());
        [component(0), component(1)]
    }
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
    let (dt, period) = match samples {
        [a, b, .., c] => (b.0 - a.0, c.0 - a.0),
        _ => return None,
    };
    let l = model.layout;
    let speed = velocity[0].hypot(velocity[1]);
    let drifts = speed > 0.0 && speed.is_finite();
    let e = if drifts {
        [velocity[0] / speed, velocity[1] / speed]
    } else {
        [0.0, 0.0]
    };
    let affine = AffineSamples::new(model, samples, dt, e, if drifts { speed } else { 0.0 });
    let evaluations = std::cell::Cell::new(0);
    let mean_load = |delta: f64, heave: f64| {
        evaluations.set(evaluations.get() + 1);
        affine.mean_load(model, delta, heave)
    };
    let along = |f: [f64; 2]| f[0] * e[0] + f[1] * e[1];
    // A floating sheet's height: the mean vertical load is linear in it (buoyancy), so the
    // root is one secant step; its mean heave velocity over the period is taken out. The two
    // evaluations give the load along e at that height too, by the same interpolation (exact
    // where the height enters only buoyancy and the interface, linear in the depth; it only
    // seeds the drift root's secant, whose later points are evaluated).
    let l0 = samples[0].1[l.z(0)];
    let (heave, seed) = if floating {
        let probe = 1e-3 * model.length;
        let (f0, f1) = (mean_load(0.0, 0.0), mean_load(0.0, probe));
        let h = if f1[1] != f0[1] {
            -f0[1] * probe / (f1[1] - f0[1])
        } else {
            0.0
        };
        (h, Some(along(f0) + (along(f1) - along(f0)) * h / probe))
    } else {
        (0.0, None)
    };
    let delta = if drifts {
        balance_root(&|d| along(mean_load(d, heave)), seed, speed)?
    } else {
        0.0
    };
    let shift = [delta * e[0], delta * e[1]];
    let mut end = vec![0.0; l.size()];
    affine.state_into(samples.len() - 1, delta, heave, &mut end);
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
        load_evaluations: evaluations.get(),
    })
}

/// The loads on the rod at (t, y, y') that balance in a periodic state: all but the body's
/// inertia and the interior reactive load (module doc, step 2), N.
fn balance_load(model: &RodModel, t: f64, y: &[f64], yp: &[f64]) -> [f64; 2] {
    model
        .load_totals(t, y, yp)
        .iter()
        .filter(|(part, _)| !matches!(part, BudgetPart::BodyInertia | BudgetPart::ReactiveInterior))
        .fold([0.0, 0.0], |s, (_, f)| [s[0] + f[0], s[1] + f[1]])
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

/// The root of the mean load F(delta), decreasing in the drift shift delta, to [`ROOT_TOLERANCE`]
/// of `speed`:
/// secant steps from 0 and a probe of 1e-2 `speed` (F is smooth and nearly linear: the memory
/// states and the velocities are affine in delta, only the steady drag's law is not) until a
/// step moves by less than the tolerance. Once two points straddle the root a step must stay
/// inside their bracket, else the Illinois variant of regula falsi finishes on it; a step that
/// leaves -0.95 `speed` .. 20 `speed` or a slope that is not negative falls back to bracketing
/// from 0 ([`bracketed_root`]). `seed`: F(0) when known (else evaluated). None when no sign
/// change is found within those limits.
fn balance_root(load: &dyn Fn(f64) -> f64, seed: Option<f64>, speed: f64) -> Option<f64> {
    let f0 = seed.unwrap_or_else(|| load(0.0));
    if f0 == 0.0 {
        return Some(0.0);
    }
    let tolerance = ROOT_TOLERANCE * speed;
    let (lo, hi) = (-0.95 * speed, 20.0 * speed);
    let (mut a, mut fa) = (0.0, f0);
    let mut b = f0.signum() * 1e-2 * speed;
    let mut fb = load(b);
    // The latest pair of points of opposite signs, once there is one.
    let mut bracket: Option<((f64, f64), (f64, f64))> = None;
    for _ in 0..12 {
        if fb == 0.0 {
            return Some(b);
        }
        if fb.signum() != fa.signum() {
            bracket = Some(((a, fa), (b, fb)));
        }
        let slope = (fb - fa) / (b - a);
        let next = b - fb / slope;
        if slope >= 0.0 || !next.is_finite() || !(lo..=hi).contains(&next) {
            break;
        }
        if let Some(((p, fp), (q, fq))) = bracket {
            if !(p.min(q)..=p.max(q)).contains(&next) {
                return Some(illinois((p, fp), (q, fq), tolerance, 60, load));
            }
        }
        if (next - b).abs() < tolerance {
            return Some(next);
        }
        (a, fa) = (b, fb);
        (b, fb) = (next, load(next));
    }
    match bracket {
        Some((p, q)) => Some(illinois(p, q, tolerance, 60, load)),
        None => bracketed_root(load, f0, speed),
    }
}

/// [`balance_root`]'s fallback: bracketed from 0 in steps growing from a quarter of `speed`,
/// then the Illinois variant of regula falsi to [`ROOT_TOLERANCE`] of `speed`; None when no
/// sign change is found within -0.95 `speed` .. 20 `speed`.
fn bracketed_root(load: &dyn Fn(f64) -> f64, f0: f64, speed: f64) -> Option<f64> {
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
    Some(illinois((a, fa), (b, fb), ROOT_TOLERANCE * speed, 60, load))
}

/// The drift root's tolerance relative to the period's speed: a fifth of a percent of the
/// start-up's settling criterion [`crate::dynamics::warm_start::SETTLED_CHANGE`] (2e-3), and
/// what is left of it after the start-up decays with the run's transient (0.7 per period on
/// the seed's sheets).
const ROOT_TOLERANCE: f64 = 1e-5;

#[cfg(test)]
mod tests {
    use super::*;

    /// A mean load F(delta) as the root finders take it.
    type Load<'a> = &'a dyn Fn(f64) -> f64;

    #[test]
    fn the_balance_root_finds_the_speed_of_a_nonlinear_balance() {
        // Thrust 5 - 0.3 U against a boundary-layer-like drag 0.2 U^1.5 (U = speed + delta).
        let speed = 2.0;
        let load = |d: f64| {
            let u: f64 = speed + d;
            5.0 - 0.3 * u - 0.2 * u.powf(1.5)
        };
        let delta = balance_root(&load, None, speed).unwrap();
        // The root by bisection to round-off (F decreases: positive below it).
        let exact = crate::physics::root_bracket::bisect(0.0, 20.0 * speed, 200, |d| load(d) > 0.0);
        assert!(
            (delta - exact).abs() < ROOT_TOLERANCE * speed,
            "{delta} against {exact}"
        );
        // The secant start and the bracketing fallback find the same root (to their common
        // tolerance), the secant in fewer evaluations.
        let count = |root: &dyn Fn(Load) -> Option<f64>| {
            let n = std::cell::Cell::new(0);
            let counted = |d: f64| {
                n.set(n.get() + 1);
                load(d)
            };
            (root(&counted).unwrap(), n.get())
        };
        let (secant, secant_evaluations) = count(&|f| balance_root(f, None, speed));
        let (bracketed, bracketed_evaluations) = count(&|f| bracketed_root(f, f(0.0), speed));
        assert!(
            (secant - bracketed).abs() < 2.0 * ROOT_TOLERANCE * speed,
            "{secant} {bracketed}"
        );
        assert!(
            secant_evaluations < bracketed_evaluations,
            "{secant_evaluations} against {bracketed_evaluations}"
        );
        // A load that never changes sign has no balance.
        assert!(balance_root(&|_| 1.0, None, speed).is_none());
        // A seed of F(0) off by 1e-3 of itself (an interpolated one) costs no accuracy.
        let seeded = balance_root(&load, Some(load(0.0) * 1.001), speed).unwrap();
        assert!((seeded - exact).abs() < ROOT_TOLERANCE * speed, "{seeded}");
    }

    /// The affine samples' period-mean load against the trial loop it replaces (every trial's
    /// samples translated and raised, their periodic memory states recomputed), at shifts and
    /// heights either side of the balance's, on a bending, turning rod in the unsteady fluid
    /// with the boundary-layer drag (nonlinear in the velocity): the same to round-off.
    #[test]
    fn affine_samples_give_the_trial_loops_mean_load() {
        use crate::dynamics::boundary::Boundary;
        use crate::dynamics::terms::unsteady_fluid::{TrailingEdge, UnsteadyFluid};
        use crate::physics::fluid::plate_friction::PlateFriction;
        use crate::physics::fluid::unsteady::{BladeImpedance, MemoryKernel};
        let blade = BladeImpedance {
            fluid_density: 1000.0,
            viscosity: 1e-6 * 1000.0,
            width: 1.31e-3,
            immersion: 1.0,
        };
        let (normal, tangential) = (
            MemoryKernel::normal(&blade, 3e-3, 25.0, 2500.0).unwrap(),
            MemoryKernel::tangential(&blade, 2e-3, 25.0, 2500.0).unwrap(),
        );
        let friction = PlateFriction::new(tangential.drag, 150.0, 1e-6, 4e-3, 1.31e-3, 2.0);
        let fluid = UnsteadyFluid {
            normal,
            tangential,
            trailing: TrailingEdge::End,
            leading_edge_suction: true,
            steady_drag: Some(friction),
            thinning_wavenumber: None,
        };
        let model = RodModel::new(6, 4.59e-3, 2e-10, Boundary::Free)
            .with_inertia(Some(2.7e-4))
            .with_auxiliary_term(Box::new(fluid));
        let (l, size, count) = (model.layout, model.size(), 41);
        let dt = 2.5e-2 / (count - 1) as f64;
        let samples: Vec<Sample> = (0..count)
            .map(|i| {
                let phase = 2.0 * std::f64::consts::PI * i as f64 / (count - 1) as f64;
                let mut y = vec![0.0; size];
                for j in 0..l.segments {
                    y[l.theta(j)] = 0.6 * (phase - 0.8 * j as f64).sin();
                    y[l.omega(j)] = 150.0 * (phase - 0.8 * j as f64).cos();
                }
                for k in 0..=l.segments {
                    y[l.x(k)] = 4.59e-3 * k as f64 / l.segments as f64;
                    y[l.vx(k)] = -0.01 + 0.004 * (phase + 0.3 * k as f64).cos();
                    y[l.vz(k)] = 0.006 * (phase - 0.5 * k as f64).sin();
                }
                (i as f64 * dt, y, vec![0.0; size])
            })
            .collect();
        let e = [-1.0, 0.0];
        let affine = AffineSamples::new(&model, &samples, dt, e, 0.01);
        let motion: Vec<_> = samples
            .iter()
            .map(|(_, y, yp)| model.unpacked(y, yp))
            .collect();
        // The trial loop: each trial's samples shifted and raised, the memory recomputed.
        let trial = |delta: f64, heave: f64| -> [f64; 2] {
            let shift = [delta * e[0], delta * e[1]];
            let mut ys: Vec<Vec<f64>> = samples.iter().map(|s| s.1.clone()).collect();
            for y in ys.iter_mut() {
                for k in 0..=l.segments {
                    y[l.vx(k)] += shift[0];
                    y[l.vz(k)] += shift[1];
                    y[l.z(k)] += heave;
                }
            }
            model.set_periodic_auxiliary_states(&motion, dt, shift, &mut ys);
            let loads: Vec<[f64; 2]> = ys
                .iter()
                .zip(&samples)
                .map(|(y, (t, _, yp))| balance_load(&model, *t, y, yp))
                .collect();
            let mean = |c: usize| trapezoid_mean(&loads.iter().map(|f| f[c]).collect::<Vec<_>>());
            [mean(0), mean(1)]
        };
        let scale = trial(0.0, 0.0)[0].abs().max(trial(0.0, 0.0)[1].abs());
        assert!(scale > 0.0);
        for (delta, heave) in [(0.0, 0.0), (-0.004, 0.0), (0.013, 2e-6), (0.031, -5e-6)] {
            let (a, b) = (affine.mean_load(&model, delta, heave), trial(delta, heave));
            for c in 0..2 {
                // Round-off of the memory states' affine combination, relative to the load.
                assert!(
                    (a[c] - b[c]).abs() <= 1e-9 * scale,
                    "delta {delta}, heave {heave}, component {c}: {} against {}",
                    a[c],
                    b[c]
                );
            }
        }
    }

    #[test]
    fn trapezoid_mean_of_a_linear_ramp_is_its_midpoint() {
        assert!((trapezoid_mean(&[1.0, 2.0, 3.0, 4.0]) - 2.5).abs() < 1e-15);
    }
}
