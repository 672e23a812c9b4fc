//! The warm start of a run with the water's inertia (`[solver] warm_start`, the default) against
//! a long run from rest: the Fig. 9 swimmer (`[fluid] model = "unsteady"`, 1876 kg/m^3, the
//! default unsteady physics), 16 elements (the start-up transient is the rigid mode's and the
//! memory's, not the resolution's: at 32 elements the same scheme gives periodic from 5 too, and
//! 16 keeps the test near a second), 8 periods warm against 30 periods from rest.
//!
//! Measured (release build): warm, periodic from period 5 (the periodicity test reads the two
//! periods after the replacement at the end of period 2 onwards), speed -5.5296 body lengths/s
//! against -5.5570 from rest at 30 periods (4.9e-3), the last frame's body-frame shape 4.3e-5 of
//! its angular amplitude from the long run's; from rest, 8 periods: periodic from 7, 8.1e-3
//! off. The warm run also takes fewer steps for its 8 periods (13530 against 21593): the start
//! from rest resolves an impulsive start. Asserted: the speed within the periodicity test's 1 %
//! of the displacement per period, the shape within its 1e-3, periodic from 5 at the latest
//! (the target of 4 is not reached, see the README), and no later than the start from rest.
use magsheet::assemble::dynamics_setup::setup_from_scene;
use magsheet::dynamics::setup::DynamicsRun;
use magsheet::run::summary::{summarize_run, RunSummary};
use magsheet::scene::solver::DEFAULT_START_UP_PERIODS;
use magsheet::scene::{FluidModel, Scene};

use crate::dynamics_support::no_interrupt;

fn run(periods: f64, warm: bool, start_up_periods: usize) -> (RunSummary, DynamicsRun) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/run_floating_fig9.toml");
    let mut scene = Scene::from_file(&path).unwrap();
    scene.fluid.model = FluidModel::Unsteady;
    scene.sheet.density = Some(1876.0);
    scene.solver.elements = 16;
    scene.solver.periods = periods;
    scene.solver.warm_start = warm;
    scene.solver.start_up_periods = start_up_periods;
    let (mut setup, _warnings) = setup_from_scene(&scene).unwrap();
    setup.progress = false;
    let run = setup.run(&no_interrupt, &mut |_| Ok(())).unwrap();
    (summarize_run(&setup, &run).unwrap(), run)
}

/// The speed of `short` within the periodicity test's 1 % of `long`'s, and their last frames'
/// shapes within its 1e-3 (both runs end at whole periods from t = 0: the same field phase).
fn assert_matches_long_run(short: (&RunSummary, &DynamicsRun), long: (&RunSummary, &DynamicsRun)) {
    let (a, b) = (short.0.swim.speed_along_axis, long.0.swim.speed_along_axis);
    let speed = (a - b).abs() / b.abs();
    assert!(speed < 1e-2, "speed {a} against {b}: {speed:.2e}");
    let shape = magsheet::analysis::swim::shape_error(
        long.1.frames.last().unwrap(),
        short.1.frames.last().unwrap(),
    );
    assert!(shape < 1e-3, "shape {shape:.2e}");
}

#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn warm_start_is_periodic_sooner_and_matches_a_long_run_from_rest() {
    let (warm, warm_run) = run(8.0, true, 0);
    let (long, long_run) = run(30.0, false, 0);
    let (rest, _) = run(8.0, false, 0);
    let jumps: Vec<usize> = warm_run
        .report
        .extrapolations
        .iter()
        .map(|e| e.period)
        .collect();
    assert_eq!(jumps, vec![1, 2]);
    assert!(long_run.report.extrapolations.is_empty());
    let from = warm.swim.periodic_from.expect("periodic");
    assert!(from <= 5, "periodic from {from}");
    assert!(from <= rest.swim.periodic_from.unwrap_or(usize::MAX));
    assert_matches_long_run((&warm, &warm_run), (&long, &long_run));
}

/// The default warm start: the balances in loose-tolerance start-up periods before the run
/// (`[solver] start_up_periods`), the run from their end state without a replacement. Against
/// the same 30-period run from rest, asserted as above: the speed within the periodicity
/// test's 1 % of the displacement per period, the last frame's shape within its 1e-3, and the
/// run periodic from period 4 at the latest with the run's own test; the start-up settled
/// (its last balance moved the speed by less than 2e-3) within the default number of periods.
/// Measured (release build, the same 16 elements): 6 start-up periods at rtol 1e-3 (1080
/// steps, balances moving the speed by 3.1, 0.15, 0.074, 0.031, 7.3e-3, 1.9e-4), the run
/// periodic from period 2, its 4th-period speed -5.4953 body lengths/s against -5.4940 from
/// rest at 30 periods (2.5e-4); 5321 + 1080 steps against the long run's 50721. (At rtol 1e-4:
/// 2437 start-up steps, -5.4963, 4.3e-4.)
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn start_up_periods_make_the_run_periodic_by_period_4_at_the_long_runs_speed() {
    let (settled, settled_run) = run(4.0, true, DEFAULT_START_UP_PERIODS);
    let (long, long_run) = run(30.0, false, 0);
    assert!(settled_run.report.extrapolations.is_empty());
    let start_up = settled_run.report.start_up.as_ref().expect("start-up");
    assert!(start_up.settled, "{start_up:?}");
    let from = settled.swim.periodic_from.expect("periodic");
    assert!(from <= 4, "periodic from {from}");
    assert_matches_long_run((&settled, &settled_run), (&long, &long_run));
}
