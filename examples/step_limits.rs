//! What limits IDA's step on a scene: the order histogram, the error-test and Newton failures,
//! and which kind of unknown dominates the weighted local error of the accepted steps
//! (IDAGetEstLocalErrors times IDAGetErrWeights, the differential components: the algebraic ones
//! are left out of the error test).
//!
//! `cargo run --release --example step_limits -- SCENE [RTOL] [PERIODS] [MAX_ORDER]
//! [MEMORY_ATOL_FACTOR] [NEWTON_CONV_COEF] [DELTA_CJ_SETUP]` (defaults: the scene's tolerance and
//! period count, the default highest order, the memory states' absolute tolerance as
//! `atol_vector` sets it times 1, IDA's Newton policy: IDASetNonlinConvCoef 0.33,
//! IDASetDeltaCjLSetup 0.25). Prints one report.
use magsheet::assemble::dynamics_setup::setup_from_scene;
use magsheet::dynamics::driver::{ida_options, RodProblem};
use magsheet::dynamics::terms::unsteady_fluid::UnsteadyFluid;
use magsheet::dynamics::RodModel;
use magsheet::scene::Scene;
use solver_ffi::{IcMode, Ida, Tolerance};

/// The kind of each unknown of the rod, for the error report (`fluid`: the unsteady fluid whose
/// memory states the model's auxiliary states are).
fn kinds(model: &RodModel, fluid: Option<&UnsteadyFluid>) -> Vec<&'static str> {
    let l = model.layout;
    let mut kind = vec!["force or reaction"; model.size()];
    let normal = fluid.map_or(0, |f| f.normal.states());
    for k in 0..=l.segments {
        kind[l.x(k)] = "position";
        kind[l.z(k)] = "position";
        kind[l.vx(k)] = "velocity";
        kind[l.vz(k)] = "velocity";
        if l.inertia {
            kind[l.ax(k)] = "acceleration";
            kind[l.ax(k) + 1] = "acceleration";
        }
        for i in 0..l.memory {
            kind[l.memory(k, i)] = if i < normal {
                "memory (normal kernel)"
            } else {
                "memory (tangential kernel)"
            };
        }
    }
    for j in 0..l.segments {
        kind[l.theta(j)] = "angle";
        if l.inertia {
            kind[l.omega(j)] = "angular rate";
        }
    }
    kind
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: step_limits SCENE [RTOL] [PERIODS] [MAX_ORDER] [MEMORY_ATOL_FACTOR] \
                 [NEWTON_CONV_COEF] [DELTA_CJ_SETUP]";
    let mut sc = Scene::from_file(std::path::Path::new(args.get(1).expect(usage))).expect("scene");
    if let Some(r) = args.get(2) {
        sc.solver.rtol = r.parse().expect(usage);
    }
    if let Some(p) = args.get(3) {
        sc.solver.periods = p.parse().expect(usage);
    }
    if let Some(o) = args.get(4) {
        sc.solver.max_order = Some(o.parse().expect(usage));
    }
    let memory_factor: f64 = args.get(5).map_or(1.0, |f| f.parse().expect(usage));
    let (setup, _) = setup_from_scene(&sc).expect("setup");
    let settings = setup.integration_settings(0.0);
    let (mut model, y0, yp0) = setup.start_from_rest().expect("consistent start");
    let kind = kinds(&model, setup.unsteady.as_ref());
    print_sizes(&mut model);
    let differential = model.layout.differential();
    let mut opts = ida_options(&mut model, &settings);
    opts.stop_time = Some(settings.t_end);
    opts.adaptivity.nonlinear_convergence_coefficient =
        args.get(6).map(|c| c.parse().expect(usage));
    opts.adaptivity.delta_cj_setup = args.get(7).map(|c| c.parse().expect(usage));
    // The former tolerance of the memory states, the load scale (atol / L) EI / L^3.
    let former = settings.atol * model.bending.stiffness / model.length.powi(4);
    scale_memory_atol(&mut opts.atol, &kind, former, memory_factor);
    let clock = std::time::Instant::now();
    let mut ida = Ida::new(RodProblem { model }, 0.0, &y0, &yp0, opts).expect("IDA");
    if ida
        .calc_ic(IcMode::AlgebraicAndDerivatives, settings.frame_interval)
        .is_err()
    {
        ida.reinit(0.0, &y0, &yp0).expect("reinit");
    }
    let mut orders = [0usize; 6];
    // Which memory state (pole) dominates, when one does: pole i of any node.
    let layout = ida.problem().model.layout;
    let pole_of = |i: usize| {
        (0..layout.memory).find(|&p| (0..=layout.segments).any(|k| layout.memory(k, p) == i))
    };
    let poles: Vec<Option<usize>> = (0..kind.len())
        .map(|i| {
            if kind[i].starts_with("memory") {
                pole_of(i)
            } else {
                None
            }
        })
        .collect();
    let rates: Vec<f64> = setup.unsteady.as_ref().map_or(vec![], |f| {
        f.normal
            .rates
            .iter()
            .chain(&f.tangential.rates)
            .copied()
            .collect()
    });
    let mut tally = ErrorTally::new(&kind, layout.memory);
    while ida.t() < settings.t_end {
        ida.step_one(settings.t_end).expect("step");
        orders[ida.stats().last_order as usize] += 1;
        let (e, w) = (
            ida.local_error_estimates().expect("local errors"),
            ida.error_weights().expect("weights"),
        );
        tally.record(&e, &w, &differential, &kind, &poles);
    }
    let wall = clock.elapsed().as_secs_f64();
    let s = ida.stats();
    println!(
        "steps {} ({:.0} per period) newton {} jacobians {} err-test fails {} conv fails {} \
         wall {wall:.3} s ({:.2} us/step)",
        s.steps,
        s.steps as f64 / sc.solver.periods,
        s.nonlinear_iters,
        s.jacobian_evals,
        s.error_test_failures,
        s.nonlinear_conv_failures,
        1e6 * wall / s.steps as f64
    );
    println!("order histogram (1..5): {:?}", &orders[1..]);
    tally.print(s.steps as f64, &rates);
}

/// Per kind of unknown: the steps at which it held the largest weighted local error and its
/// mean share of the error norm^2; per memory pole: the steps at which it held the largest.
struct ErrorTally {
    names: Vec<&'static str>,
    dominant: Vec<usize>,
    share: Vec<f64>,
    by_pole: Vec<usize>,
}

impl ErrorTally {
    fn new(kind: &[&'static str], poles: usize) -> ErrorTally {
        let mut names = kind.to_vec();
        names.sort_unstable();
        names.dedup();
        ErrorTally {
            dominant: vec![0; names.len()],
            share: vec![0.0; names.len()],
            names,
            by_pole: vec![0; poles],
        }
    }

    fn slot(&self, k: &str) -> usize {
        self.names.iter().position(|n| *n == k).unwrap()
    }

    /// One step's local error estimates `e` with weights `w` over the differential unknowns.
    fn record(
        &mut self,
        e: &[f64],
        w: &[f64],
        differential: &[bool],
        kind: &[&'static str],
        poles: &[Option<usize>],
    ) {
        let mut worst = (0.0, 0);
        let mut total = 0.0;
        let mut by_kind = vec![0.0; self.names.len()];
        for i in (0..e.len()).filter(|&i| differential[i]) {
            let v = (e[i] * w[i]).powi(2);
            total += v;
            by_kind[self.slot(kind[i])] += v;
            if v > worst.0 {
                worst = (v, i);
            }
        }
        let k = self.slot(kind[worst.1]);
        self.dominant[k] += 1;
        if let Some(p) = poles[worst.1] {
            self.by_pole[p] += 1;
        }
        if total > 0.0 {
            for (s, b) in self.share.iter_mut().zip(&by_kind) {
                *s += b / total;
            }
        }
    }

    fn print(&self, steps: f64, rates: &[f64]) {
        println!(
            "kind of unknown | steps it dominates the weighted error | mean share of the norm^2"
        );
        for (i, n) in self.names.iter().enumerate() {
            if self.share[i] > 0.0 || self.dominant[i] > 0 {
                println!("{n} | {} | {:.3}", self.dominant[i], self.share[i] / steps);
            }
        }
        print_poles(&self.by_pole, rates);
    }
}

/// The model's unknowns and half-bandwidths, and those of the condensed system.
fn print_sizes(model: &mut RodModel) {
    let (upper, lower) = model.bandwidths();
    println!(
        "{} unknowns ({} memory states per node), half-bandwidths {lower} below, {upper} above",
        model.size(),
        model.layout.memory
    );
    if let Some(Ok(c)) = model.memory_condensation() {
        let (kl, ku) = c.reduced_bandwidths();
        println!(
            "condensed: {} unknowns, half-bandwidths {kl} below, {ku} above",
            c.reduced_size()
        );
    }
}

/// Prints the memory states' atol against the former load scale `former` and multiplies them
/// by `factor`.
fn scale_memory_atol(atol: &mut Tolerance, kind: &[&str], former: f64, factor: f64) {
    if let Tolerance::Vector(atol) = atol {
        let ratios: Vec<f64> = atol
            .iter()
            .zip(kind)
            .filter(|(_, k)| k.starts_with("memory"))
            .map(|(a, _)| a / former)
            .collect();
        if !ratios.is_empty() {
            println!(
                "memory-state atol / (atol / L) EI / L^3: {:.3e} .. {:.3e}",
                ratios.iter().cloned().fold(f64::INFINITY, f64::min),
                ratios.iter().cloned().fold(0.0, f64::max)
            );
        }
        for (a, k) in atol.iter_mut().zip(kind) {
            if k.starts_with("memory") {
                *a *= factor;
            }
        }
    }
}

/// How often each memory pole (rate lambda, 1/s) dominated the weighted error.
fn print_poles(by_pole: &[usize], rates: &[f64]) {
    if by_pole.is_empty() {
        return;
    }
    println!("memory state (pole rate lambda, 1/s): steps it dominates");
    for (p, count) in by_pole.iter().enumerate().filter(|(_, c)| **c > 0) {
        println!("  pole {p} ({:.3e}): {count}", rates[p]);
    }
}
