//! Table 1 under the seed's own reading: the submerged Fig. 10 row under the held mean-line
//! gauge and under the seed's Algorithm 1 taken literally (`orientation = "start-tangent"`), and
//! the under-water row on the clamped frame the seed describes.
use magsheet::scene::{Orientation, Scene, StaticsMethod};
use magsheet::statics::{solve_sweep, StaticsProblem};

fn scene(file: &str) -> Scene {
    let root = env!("CARGO_MANIFEST_DIR");
    Scene::from_file(&std::path::Path::new(root).join(format!("scenes/{file}.toml"))).unwrap()
}

fn with_orientation(o: Orientation) -> Scene {
    let mut s = scene("submerged_fig10");
    s.boundary.orientation = o;
    s
}

/// The start-tangent reading keeps w(0) = w'(0) = 0 and differs from the held shape by a tilt
/// that is not negligible (it is not a pure rigid tilt: the couple follows the slope, and at
/// these field angles the non-rigid part of the difference is up to ~20 % of max |w|); both solvers of the discrete
/// equations (Newton, the seed's relaxation) give it: the relaxation stops when its update is
/// below the scene tolerance, 1e-4 of max |w| is its reach.
#[test]
fn start_tangent_keeps_the_start_end_flat_and_both_solvers_agree() {
    let held_scene = with_orientation(Orientation::Held);
    let held = StaticsProblem::new(&held_scene).unwrap();
    let start_scene = with_orientation(Orientation::StartTangent);
    let start = StaticsProblem::new(&start_scene).unwrap();
    for angle in [0.0, 1.3, 4.0] {
        let h = held.solve_direction(angle, None).unwrap();
        let t = start.solve_direction(angle, None).unwrap();
        let wmax = h.w.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        assert!(wmax > 1e-6, "the sheet bends ({wmax} m)");
        assert!(t.w[0].abs() < 1e-9 * wmax, "w(0) = {}", t.w[0]);
        assert!(t.theta[0].abs() < 1e-9, "slope at s = 0: {}", t.theta[0]);
        let n = h.w.len() - 1;
        let (d0, dn) = (t.w[0] - h.w[0], t.w[n] - h.w[n]);
        assert!((dn - d0).abs() > 0.05 * wmax, "the tilt is not negligible");
    }
    let mut relax = start_scene.clone();
    relax.solver.statics_method = StaticsMethod::SeedRelaxation;
    let r = StaticsProblem::new(&relax)
        .unwrap()
        .solve_direction(1.3, None)
        .unwrap();
    let t = start.solve_direction(1.3, None).unwrap();
    let wmax = t.w.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let diff =
        r.w.iter()
            .zip(&t.w)
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
    assert!(diff < 1e-4 * wmax, "relaxation vs Newton: {diff} of {wmax}");
}

/// Seed Table 1, "onwater swimmer, under water, sim.": R_nor 0.087, epsilon 0.744, psi 1.035.
/// The seed does not give its resolution, step size N or tolerance, and our floating row agrees
/// with its floating row to 4 % in R_nor and 0.06 in psi; here we ask the start-tangent reading
/// for R_nor within 20 %, epsilon within 0.1, psi within 0.1 (measured: 0.101, 0.679, 1.089),
/// and show that the held mean-line gauge (0.037) is not the seed's reading: more than 50 % off.
#[test]
fn table1_submerged_row_under_the_seed_reading() {
    let t = solve_sweep(&with_orientation(Orientation::StartTangent))
        .unwrap()
        .twc;
    assert!((t.r_nor - 0.087).abs() < 0.2 * 0.087, "R_nor {}", t.r_nor);
    assert!((t.epsilon - 0.744).abs() < 0.1, "epsilon {}", t.epsilon);
    assert!((t.psi - 1.035).abs() < 0.1, "psi {}", t.psi);
    let h = solve_sweep(&with_orientation(Orientation::Held))
        .unwrap()
        .twc;
    assert!(
        (h.r_nor - 0.087).abs() > 0.5 * 0.087,
        "held R_nor {}",
        h.r_nor
    );
}

/// Seed Table 1, "underwater swimmer, under water, exp.": R_nor 0.075, epsilon 0.937, R_e 166
/// um, on the clamped (fixed-fixed) frame at the scene's span 2.065 mm. The span was chosen for
/// R_e, so R_e is asked to 3 % (its sensitivity: 0.6 um per um of span, table1's scan) and
/// R_nor = R_e / L follows; epsilon is a prediction, asked within 0.06 (measured 0.977). The
/// seed's psi 0.781 comes from the experiment's phase lag (seed 3.2.2) that a statics sweep
/// does not have (ours 0.22): not asserted.
#[test]
#[cfg_attr(debug_assertions, ignore)]
fn table1_underwater_row_on_the_clamped_frame() {
    let t = solve_sweep(&scene("underwater_fig11_clamped")).unwrap().twc;
    assert!(
        (t.r_e - 166e-6).abs() < 0.03 * 166e-6,
        "R_e {} um",
        t.r_e * 1e6
    );
    assert!((t.r_nor - 0.075).abs() < 0.03 * 0.075, "R_nor {}", t.r_nor);
    assert!((t.epsilon - 0.937).abs() < 0.06, "epsilon {}", t.epsilon);
}

#[test]
fn start_tangent_with_large_deflection_is_refused_naming_the_key() {
    let mut s = with_orientation(Orientation::StartTangent);
    s.solver.large_deflection = true;
    let e = StaticsProblem::new(&s).err().expect("refused").to_string();
    assert!(e.contains("boundary.orientation"), "{e}");
    assert!(e.contains("large_deflection"), "{e}");
}
