//! The seed's numbers: Table 1 floating row, Fig. 7 peak-to-peak.
use magsheet::scene::Scene;
use magsheet::statics::solve_sweep;

fn scene(file: &str) -> Scene {
    let root = env!("CARGO_MANIFEST_DIR");
    Scene::from_file(&std::path::Path::new(root).join(format!("scenes/{file}.toml"))).unwrap()
}

#[test]
fn table1_floating_row() {
    // Seed Table 1, "onwater swimmer, water surface, sim.": R_nor 0.047, epsilon 0.932.
    // Tolerances from the issue: 10 % on R_nor, 0.05 on epsilon.
    let sw = solve_sweep(&scene("floating_table1")).unwrap();
    let t = &sw.twc;
    assert!((t.r_nor - 0.047).abs() < 0.1 * 0.047, "R_nor {}", t.r_nor);
    assert!((t.epsilon - 0.932).abs() < 0.05, "epsilon {}", t.epsilon);
    assert!(
        (t.winding - 1.0).abs() < 1e-9,
        "phases wind once: {}",
        t.winding
    );
}

#[test]
fn fig7_peak_to_peak_is_about_500_um() {
    // Seed 3.1.4: the average RMSD is "about 10% of the swimmer peak-to-peak deformation, which
    // is around 500 um" at 10 mT: a statement about the typical (mean) peak-to-peak over the
    // eight directions. We require the mean in 400-600 um and every direction within 400-610 um
    // (the field along -x, 180 deg, gives 600.2 um: the largest; see the statics report).
    let sw = solve_sweep(&scene("fig7")).unwrap();
    let p2p: Vec<f64> = sw.shapes.iter().map(|s| s.peak_to_peak()).collect();
    let mean = p2p.iter().sum::<f64>() / p2p.len() as f64;
    assert!(mean > 400e-6 && mean < 600e-6, "mean {} um", mean * 1e6);
    for (sh, p) in sw.shapes.iter().zip(&p2p) {
        assert!(
            *p > 400e-6 && *p < 610e-6,
            "{} deg: {} um",
            sh.field_angle.to_degrees(),
            p * 1e6
        );
    }
}
