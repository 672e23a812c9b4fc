//! Geometrically exact statics: Bisshopp-Drucker cantilever, end moment ->
//! circular arc, uniformly magnetized rod == rod with dead end loads A M B, and the
//! small-deflection model as its small-field limit.
use magsheet::physics::magnetic_couple::MagneticCouple;
use magsheet::scene::{MagnetizationProfile, Orientation, Scene};
use magsheet::statics::large_deflection::{EndSupport, LargeDeflection, StartSupport};
use magsheet::statics::mesh::Mesh;
use magsheet::statics::StaticsProblem;

fn cantilever(n: usize, force: [f64; 2], moment: f64) -> LargeDeflection {
    LargeDeflection {
        mesh: Mesh::new(1.0, n),
        ei: 1.0,
        couple: None,
        interface: None,
        start: StartSupport::Clamped,
        end: EndSupport::Free { force, moment },
        orientation: Orientation::TorqueBalance,
    }
}

#[test]
fn bisshopp_drucker_cantilever_tip_deflections() {
    // Bisshopp & Drucker, Q. Appl. Math. 3 (1945) 272-275, elliptic-integral solution of the
    // cantilever under a dead tip load P normal to its undeformed axis, tabulated to 5 digits
    // (as reprinted by Mattiasson, Int. J. Numer. Meth. Eng. 17 (1981) 145-153):
    // PL^2/EI -> (vertical tip deflection / L, horizontal tip displacement / L, tip angle).
    let table = [
        (1.0, 0.30172, 0.05643, 0.46135),
        (2.0, 0.49346, 0.16064, 0.78175),
        (5.0, 0.71379, 0.38763, 1.21537),
        (10.0, 0.81061, 0.55500, 1.43029),
    ];
    let mut guess: Option<Vec<f64>> = None;
    for (alpha, dv, dh, tip) in table {
        let p = cantilever(200, [0.0, -alpha], 0.0);
        let sol = p.solve(guess.as_deref(), 1e-12).expect("converges");
        let n = 200;
        // 5 table digits: tolerance 1e-5 (+ the O(h^4) discretization error, ~1e-9 here).
        assert!(
            (-sol.z[n] - dv).abs() < 1e-5,
            "alpha {alpha}: dv {} vs {dv}",
            -sol.z[n]
        );
        assert!(
            (1.0 - sol.x[n] - dh).abs() < 1e-5,
            "alpha {alpha}: dh {} vs {dh}",
            1.0 - sol.x[n]
        );
        assert!(
            (-sol.theta[n] - tip).abs() < 1e-5,
            "alpha {alpha}: tip {}",
            -sol.theta[n]
        );
        let mut g = sol.theta.clone();
        g.extend(&sol.extras);
        guess = Some(g);
    }
}

#[test]
fn end_moment_bends_a_circular_arc() {
    // M L / EI = pi: a half circle of radius EI/M = 1/pi; theta = M s / EI exactly.
    let m = std::f64::consts::PI;
    let sol = cantilever(100, [0.0, 0.0], m).solve(None, 1e-13).unwrap();
    let r = 1.0 / m;
    for (i, th) in sol.theta.iter().enumerate() {
        let s = i as f64 / 100.0;
        assert!((th - m * s).abs() < 1e-9);
        // Point on the circle centred at (0, r) (ccw moment bends the tip up).
        let d = (sol.x[i].powi(2) + (sol.z[i] - r).powi(2)).sqrt();
        assert!((d - r).abs() < 1e-8, "radius {d} vs {r}");
    }
    assert!((sol.x[100]).abs() < 1e-8 && (sol.z[100] - 2.0 * r).abs() < 1e-8);
}

#[test]
fn uniformly_magnetized_rod_equals_dead_end_loads() {
    // m(s) = A M t(s) x B integrates to A M (r(s) - r(0)) x B: the same moments as a force
    // A M B at the free end (and -A M B at the clamp, taken by the reaction). A M |B| L^2/EI = 3
    // at 120 deg: large deflection.
    let (am, bmag, ang) = (3.0, 1.0, 120f64.to_radians());
    let b = [bmag * ang.cos(), bmag * ang.sin()];
    let mut mag = cantilever(120, [0.0, 0.0], 0.0);
    mag.couple = Some((MagneticCouple::new(am, MagnetizationProfile::Uniform), b));
    let sm = mag.solve(None, 1e-13).unwrap();
    let dead = cantilever(120, [am * b[0], am * b[1]], 0.0)
        .solve(None, 1e-13)
        .unwrap();
    let diff = sm
        .theta
        .iter()
        .zip(&dead.theta)
        .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
    assert!(diff < 1e-10, "theta differs by {diff}");
    assert!(
        sm.theta[120].abs() > 0.5,
        "the test is in the large-deflection range"
    );
}

fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

#[test]
fn small_deflection_is_the_small_field_limit() {
    // Floating Table-1 sheet and the held submerged sheet at fields 100x and 200x below the
    // seed's: the geometric nonlinearity (O(slope^2) ~ 1e-8 here) is negligible, so the two
    // formulations must agree to their discretization error (both O(h^4); ~5e-7 at 80
    // elements): tolerance 1e-5. At the seed's field they differ by more (the nonlinearity).
    let root = env!("CARGO_MANIFEST_DIR");
    for (file, b1) in [("floating_table1", 9e-5), ("submerged_fig10", 4e-6)] {
        let text = std::fs::read_to_string(format!("{root}/scenes/{file}.toml")).unwrap();
        let mut diffs = Vec::new();
        for b in [b1, b1 / 2.0, b1 * 100.0] {
            let t = text
                .replace("\"9 mT\"", &format!("{b}"))
                .replace("\"0.4 mT\"", &format!("{b}"));
            let mut small = Scene::from_toml_str(&t, file).unwrap();
            small.solver.elements = 80;
            let mut large = small.clone();
            large.solver.large_deflection = true;
            let ps = StaticsProblem::new(&small).unwrap();
            let pl = StaticsProblem::new(&large).unwrap();
            let ws = ps.solve_direction(1.0, None).unwrap();
            let wl = pl.solve_direction(1.0, None).unwrap();
            diffs.push(max_rel(&wl.w, &ws.w));
        }
        assert!(diffs[0] < 1e-5 && diffs[1] < 1e-5, "{file}: {diffs:?}");
        assert!(
            diffs[2] > 3.0 * diffs[0],
            "{file}: nonlinear at the seed's field: {diffs:?}"
        );
    }
}
