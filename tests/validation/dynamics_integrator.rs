//! The integrator for inertial rods: IDA with its BDF order capped at 2 (the default with
//! `[solver] inertia = true`) against IDA's variable order 1..5, on a small inertial case
//! converged in time; pinned step counts; the `[solver] max_order` key; Radau IIA's loose
//! tolerance of the PyElastica comparison converged in time.
use magsheet::analysis::swim::centroid;
use magsheet::assemble::dynamics_setup::setup_from_scene;
use magsheet::scene::Scene;

/// The matched problem of `scenes/run_submerged_inertia.toml` (submerged Fig. 10 sheet,
/// 2000 kg/m^3, 0.4 mT at 10 Hz, fixed RFT drag) at 8 elements over one period.
fn matched_scene_text() -> String {
    std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/run_submerged_inertia.toml"),
    )
    .unwrap()
}

fn scene(rtol: f64, max_order: usize) -> Scene {
    let text = matched_scene_text()
        .replace("elements = 32", "elements = 8")
        .replace("rtol = 1e-6", &format!("rtol = {rtol:e}"))
        .replace("periods = 3", "periods = 1")
        + &format!("max_order = {max_order}\n");
    Scene::from_toml_str(&text, "<integrator test>").unwrap()
}

/// Centroid displacement over the period, m, and IDA's step count.
fn displacement(rtol: f64, max_order: usize) -> ([f64; 2], i64) {
    let (mut setup, _) = setup_from_scene(&scene(rtol, max_order)).unwrap();
    setup.progress = false;
    let run = setup.run(&|| false, &mut |_| Ok(())).unwrap();
    let (a, b) = (&run.frames[0], run.frames.last().unwrap());
    let (ca, cb) = (centroid(&a.x, &a.z), centroid(&b.x, &b.z));
    ([cb[0] - ca[0], cb[1] - ca[1]], run.report.stats.steps)
}

fn relative(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1]) / b[0].hypot(b[1])
}

#[test]
#[cfg_attr(debug_assertions, ignore)]
fn bdf2_and_variable_order_bdf_agree_with_the_converged_displacement() {
    // Reference: IDA's own variable-order BDF at rtol 1e-9.
    let (reference, ref_steps) = displacement(1e-9, 5);
    let (bdf2_tight, _) = displacement(1e-9, 2);
    let (bdf2, steps2) = displacement(1e-6, 2);
    let (bdf5, steps5) = displacement(1e-6, 5);
    let (e2t, e2, e5) = (
        relative(bdf2_tight, reference),
        relative(bdf2, reference),
        relative(bdf5, reference),
    );
    println!(
        "reference {reference:?} ({ref_steps} steps); BDF2 at 1e-9: {e2t:.2e}; at 1e-6: BDF2 \
         {e2:.2e} ({steps2} steps), BDF1-5 {e5:.2e} ({steps5} steps)"
    );
    assert!(e2t < TIGHT, "{e2t:e}");
    assert!(e2 < LOOSE && e5 < LOOSE, "{e2:e} {e5:e}");
    // Deterministic for a given build (same arithmetic, same step sequence).
    assert_eq!((steps2, steps5), PINNED_STEPS);
}

/// BDF2 at rtol 1e-9 against BDF1..5 at rtol 1e-9: measured 1.03e-4 (BDF2's own time error at
/// that tolerance, second order); 3e-4 leaves a factor 3.
const TIGHT: f64 = 3e-4;
/// Both orders at rtol 1e-6 against the reference: measured 2.8e-3 (BDF2) and 3.8e-4 (BDF1..5)
/// on this transient-dominated first period; 1e-2 leaves a factor 3.5 over the worse.
const LOOSE: f64 = 1e-2;
/// IDA steps at rtol 1e-6, (BDF2, BDF1..5), at 8 elements over one period. On so coarse a mesh
/// the highest bending mode is slow (about 4e3 rad/s) and the variable order still wins; the
/// order cap pays from 32 elements on (README, "Rod inertia: the integrator"). A change of the
/// arithmetic moves them a little (6390 BDF2 steps before the node tangents and the moment
/// directions were computed without their own sines and cosines).
const PINNED_STEPS: (i64, i64) = (6381, 1463);

/// The centroid velocity over period 3 of the matched scene, 3 periods from rest, with Radau
/// IIA (`method = "radau5"`) at `elements` and `rtol`, m/s (frames at 10 per period: frames 20
/// and 30 end periods 2 and 3).
fn radau_period3_velocity(elements: usize, rtol: f64) -> [f64; 2] {
    let text = matched_scene_text()
        .replace("elements = 32", &format!("elements = {elements}"))
        .replace("rtol = 1e-6", &format!("rtol = {rtol:e}"))
        + "method = \"radau5\"\n";
    let scene = Scene::from_toml_str(&text, "<radau test>").unwrap();
    let (mut setup, _) = setup_from_scene(&scene).unwrap();
    setup.progress = false;
    let run = setup.run(&|| false, &mut |_| Ok(())).unwrap();
    let (a, b) = (&run.frames[20], &run.frames[30]);
    let (ca, cb) = (centroid(&a.x, &a.z), centroid(&b.x, &b.z));
    let period = b.time - a.time;
    [(cb[0] - ca[0]) / period, (cb[1] - ca[1]) / period]
}

#[test]
#[cfg_attr(debug_assertions, ignore)]
fn radau_at_rtol_1e_2_is_converged_in_time_on_the_pyelastica_comparison() {
    // The setting bench/pyelastica_peer.py compares (88 elements, rtol 1e-2) against the same
    // mesh at rtol 1e-5: Radau's time error at 1e-3 is 1e-5 (80 to 96 elements), so 1e-5 is
    // converged to well below the bound.
    let loose = radau_period3_velocity(88, 1e-2);
    let tight = radau_period3_velocity(88, 1e-5);
    let time_error = relative(loose, tight);
    println!("period-3 velocity {loose:?} m/s; time error at rtol 1e-2: {time_error:.2e}");
    assert!(time_error < RADAU_TIME_ERROR, "{time_error:e}");
}

/// The bench's bound for a run counted as converged in time: a tenth of the 0.15 % compared at.
/// Measured 6.0e-5 (the bench: 5.9e-5 against rtol 1e-6, 4.7e-5..6.7e-5 from 80 to 96 elements).
const RADAU_TIME_ERROR: f64 = 1.5e-4;

#[test]
fn max_order_outside_one_to_five_is_refused_naming_the_key() {
    for bad in ["0", "6", "2.5"] {
        let text = format!("{}max_order = {bad}\n", matched_scene_text());
        let err = Scene::from_toml_str(&text, "s.toml")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("solver.max_order") && err.contains("s.toml"),
            "{err}"
        );
    }
    let ok = Scene::from_toml_str(&(matched_scene_text() + "max_order = 3\n"), "s.toml").unwrap();
    assert_eq!(ok.solver.max_order, Some(3));
}
