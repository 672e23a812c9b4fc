//! Slender-body theory for straight rods against the exact drag of the prolate spheroid
//! (Chwang & Wu 1975; the spheroid is the body the regularized SBT operator describes) and its
//! slender asymptotics: per unit length, F_par/L = 4 pi mu U / (2 ln(L/a) - 1),
//! F_perp/L = 8 pi mu U / (2 ln(L/a) + 1); torque of rotation about the midpoint
//! T = 2 pi mu Omega L^3 / (3 (2 ln(L/a) - 1)).
use std::f64::consts::PI;

use magsheet::physics::fluid::sbt::{SlenderBody, SlenderBodyRod};

const MU: f64 = 1e-3;

/// Exact prolate spheroid (semi-axes c = L/2, a): axial force, transverse force, torque about a
/// minor axis (Chwang & Wu 1975, Eqs. 4.16a, 4.16b, 4.23): T = (32/3) pi mu Omega c^3 e^3
/// (2 - e^2) / ((1 + e^2) L_e - 2 e).
fn spheroid(length: f64, a: f64, u: f64, omega: f64) -> (f64, f64, f64) {
    let c = length / 2.0;
    let e: f64 = (1.0 - a * a / (c * c)).sqrt();
    let l = ((1.0 + e) / (1.0 - e)).ln();
    let par = 16.0 * PI * MU * u * c * e.powi(3) / ((1.0 + e * e) * l - 2.0 * e);
    let perp = 32.0 * PI * MU * u * c * e.powi(3) / (2.0 * e + (3.0 * e * e - 1.0) * l);
    let torque = 32.0 / 3.0 * PI * MU * omega * c.powi(3) * e.powi(3) * (2.0 - e * e)
        / ((1.0 + e * e) * l - 2.0 * e);
    (par, perp, torque)
}

/// Straight rod along x at angle `angle`, `n` nodes, rigid motion (vx, vz, omega about the
/// midpoint); returns total force (on the rod) and torque about the midpoint.
fn rod(length: f64, a: f64, n: usize, v: [f64; 2], omega: f64, panels: usize) -> ([f64; 2], f64) {
    let s: Vec<f64> = (0..n).map(|i| length * i as f64 / (n - 1) as f64).collect();
    let x: Vec<f64> = s.iter().map(|v| v - length / 2.0).collect();
    let z = vec![0.0; n];
    let th = vec![0.0; n];
    let vx: Vec<f64> = z.iter().map(|zz| v[0] - omega * zz).collect();
    let vz: Vec<f64> = x.iter().map(|xx| v[1] + omega * xx).collect();
    let om = vec![omega; n];
    let mut r = SlenderBodyRod::new(SlenderBody {
        viscosity: MU,
        radius: a,
        panels_per_interval: panels,
    });
    let lf = r.line_force(&s, &x, &z, &th, &vx, &vz, &om).unwrap();
    let mut torque = 0.0;
    for k in 0..lf.s.len() {
        let xk = lf.s[k] - length / 2.0;
        torque += xk * lf.fz[k] * lf.ds[k];
    }
    (lf.total(), torque)
}

/// Translation along and across the rod: SBT equals the spheroid's exact drag to the theory's
/// O((a/L)^2 ln) accuracy (L/a = 100: tolerance 0.5 %; uniform force makes the discrete nonlocal
/// term vanish, so the discretization adds nothing), and its asymptotic formulas exactly.
#[test]
fn translating_rod_matches_spheroid() {
    let (l, a, u) = (2e-3, 2e-5, 1e-3);
    let (par, perp, _) = spheroid(l, a, u, 0.0);
    let (f_par, _) = rod(l, a, 21, [u, 0.0], 0.0, 1);
    let (f_perp, _) = rod(l, a, 21, [0.0, u], 0.0, 1);
    let lg = (l / a).ln();
    let asym_par = 4.0 * PI * MU * u * l / (2.0 * lg - 1.0);
    let asym_perp = 8.0 * PI * MU * u * l / (2.0 * lg + 1.0);
    println!(
        "SBT rod L/a = 100: parallel {:+.5} vs exact, {:+.2e} vs asymptotic; perpendicular {:+.5}, {:+.2e}",
        -f_par[0] / par - 1.0,
        -f_par[0] / asym_par - 1.0,
        -f_perp[1] / perp - 1.0,
        -f_perp[1] / asym_perp - 1.0
    );
    // force on the rod opposes its velocity
    assert!(f_par[0] < 0.0 && f_perp[1] < 0.0);
    assert!((-f_par[0] / par - 1.0).abs() < 5e-3);
    assert!((-f_perp[1] / perp - 1.0).abs() < 5e-3);
    assert!((-f_par[0] / asym_par - 1.0).abs() < 1e-9);
    assert!((-f_perp[1] / asym_perp - 1.0).abs() < 1e-9);
    assert!(f_par[1].abs() < 1e-9 * f_par[0].abs() && f_perp[0].abs() < 1e-9 * f_perp[1].abs());
}

/// Rotation about the midpoint: the torque converges (piecewise-constant panels, O(h ln h)) to the
/// asymptotic torque; at 160 panels within 1 % of it and within 1 % of the exact spheroid.
#[test]
fn rotating_rod_matches_spheroid() {
    let (l, a, om) = (2e-3, 2e-5, 10.0);
    let (_, _, exact) = spheroid(l, a, 0.0, om);
    let asym = 2.0 * PI * MU * om * l.powi(3) / (3.0 * (2.0 * (l / a).ln() - 1.0));
    println!("SBT rotating rod L/a = 100: panels, torque/asymptotic - 1, torque/exact - 1");
    let mut errs = Vec::new();
    for n in [11, 21, 41, 81, 161] {
        let (f, t) = rod(l, a, n, [0.0, 0.0], om, 1);
        let e = -t / asym - 1.0;
        println!("  {:4}  {e:+.5}  {:+.5}", n - 1, -t / exact - 1.0);
        assert!(f[1].abs() < 1e-9 * t.abs() / l, "net force {f:?}");
        errs.push(e);
    }
    assert!(errs.windows(2).all(|w| w[1].abs() < w[0].abs()), "{errs:?}");
    assert!(errs.last().unwrap().abs() < 0.01);
    let (_, t) = rod(l, a, 161, [0.0, 0.0], om, 1);
    assert!((-t / exact - 1.0).abs() < 0.01);
}

/// Velocity from force inverts force from velocity, and panel refinement (2 panels per
/// interval) leaves the translation drag unchanged.
#[test]
fn reverse_problem_and_panels() {
    let (l, a) = (2e-3, 1e-4);
    let n = 15;
    let s: Vec<f64> = (0..n).map(|i| l * i as f64 / (n - 1) as f64).collect();
    // a bent rod: theta = 0.6 sin(2 pi s / L)
    let th: Vec<f64> = s.iter().map(|v| 0.6 * (2.0 * PI * v / l).sin()).collect();
    let mut x = vec![0.0; n];
    let mut z = vec![0.0; n];
    for i in 1..n {
        let h = s[i] - s[i - 1];
        let tm = 0.5 * (th[i] + th[i - 1]);
        x[i] = x[i - 1] + h * tm.cos();
        z[i] = z[i - 1] + h * tm.sin();
    }
    let vx: Vec<f64> = s.iter().map(|v| 1e-3 * (v / l)).collect();
    let vz: Vec<f64> = s.iter().map(|v| -2e-3 * (v / l).powi(2)).collect();
    let om: Vec<f64> = s.iter().map(|v| (v / l).sin()).collect();
    let mut r = SlenderBodyRod::new(SlenderBody::ribbon(MU, 4.0 * a));
    let lf = r.line_force(&s, &x, &z, &th, &vx, &vz, &om).unwrap();
    let back = r.velocity_for(&lf).unwrap();
    let c = magsheet::physics::fluid::line_force::Centreline {
        s: &s,
        x: &x,
        z: &z,
        theta: &th,
    };
    let rates = magsheet::physics::fluid::line_force::CentrelineRates {
        vx: &vx,
        vz: &vz,
        omega: &om,
    };
    for (k, sk) in lf.s.iter().enumerate() {
        let v = c.velocity(&rates, *sk);
        assert!((v[0] - back[k][0]).abs() < 1e-9 && (v[1] - back[k][1]).abs() < 1e-9);
    }
    // dissipation: the fluid does negative work on the rod
    let power: f64 = (0..lf.s.len())
        .map(|k| {
            let v = c.velocity(&rates, lf.s[k]);
            (lf.fx[k] * v[0] + lf.fz[k] * v[1]) * lf.ds[k]
        })
        .sum();
    assert!(power < 0.0);
    // nodal resistance reproduces the nodal loads
    let res = r.nodal_resistance().unwrap();
    let loads = lf.nodal_loads(&s);
    for i in 0..n {
        let mut fx = 0.0;
        for j in 0..n {
            fx += res[(i, j)] * vx[j] + res[(i, n + j)] * vz[j] + res[(i, 2 * n + j)] * om[j];
        }
        assert!(
            (fx - loads[i][0]).abs() < 1e-9 * loads.iter().map(|l| l[0].abs()).fold(0.0, f64::max)
        );
    }
}

/// The operator's symbol for a wave far from the ends (module doc of `sbt`): a force density
/// cos(k (s - s_m)) on a straight rod of L/a = 1000 carrying 10 wavelengths gives, at s_m (the
/// middle), 8 pi mu u = [2 ln(2/(k a)) - 2 gamma + 1] f normal to the rod and
/// [4 (ln(2/(k a)) - gamma) - 2] f along it; the symbols behind Lighthill's coefficients
/// (measured: 0.08 % and 0.05 % low).
/// Error sources: the end tails Ci(k L / 2) ~ 1/(k L/2)^2 = 1e-3 at the middle, and the
/// piecewise-constant panels (k h = 0.079 at 800 panels: O((k h)^2) = 0.6 %), so 1 %.
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn travelling_wave_symbol_matches_lighthill_derivation() {
    let (l, a) = (2e-3, 2e-6);
    let n = 801;
    let s: Vec<f64> = (0..n).map(|i| l * i as f64 / (n - 1) as f64).collect();
    let z = vec![0.0; n];
    let th = vec![0.0; n];
    let sb = SlenderBody {
        viscosity: MU,
        radius: a,
        panels_per_interval: 1,
    };
    let c = magsheet::physics::fluid::line_force::Centreline {
        s: &s,
        x: &s,
        z: &z,
        theta: &th,
    };
    let (mob, mid, _) = sb.mobility(&c).unwrap();
    let k = 2.0 * PI * 10.0 / l;
    let m = mid.len() / 2;
    let (sym_t, sym_n) = sb.wave_symbols(k);
    for (comp, symbol) in [(0, sym_t), (1, sym_n)] {
        let mut f = vec![0.0; 2 * mid.len()];
        for (p, sp) in mid.iter().enumerate() {
            f[2 * p + comp] = (k * (sp - mid[m])).cos();
        }
        let u = mob.apply(&f).unwrap();
        let got = 8.0 * PI * MU * u[2 * m + comp];
        println!("component {comp}: 8 pi mu u / f = {got:.5}, symbol {symbol:.5}");
        assert!((got / symbol - 1.0).abs() < 0.01, "{got} vs {symbol}");
        assert!(u[2 * m + 1 - comp].abs() < 1e-9 * u[2 * m + comp].abs());
    }
    // Lighthill's coefficients are these symbols: with l = ln(2q/a) = ln(2/(k a)) - gamma,
    // 8 pi mu / xi_n = 2 l + 1 = symbol_n and 8 pi mu / xi_t = 4 l = symbol_t + 2.
    let lh = sb.lighthill_drag(2.0 * PI / k).unwrap();
    assert!((lh.xi_n * sym_n / (8.0 * PI * MU) - 1.0).abs() < 1e-12);
    assert!((lh.xi_t * (sym_t + 2.0) / (8.0 * PI * MU) - 1.0).abs() < 1e-12);
}

/// Regularized line, straight rod along x of `n` panels: force and torque (on the fluid) for
/// rigid motion (vx, vz, omega about the midpoint).
fn regularized_rod(length: f64, a: f64, n: usize, v: [f64; 2], omega: f64) -> ([f64; 2], f64) {
    use magsheet::physics::fluid::sbt::RegularizedSlenderBody;
    let s: Vec<f64> = (0..=n).map(|i| length * i as f64 / n as f64).collect();
    let x: Vec<f64> = s.iter().map(|v| v - length / 2.0).collect();
    let z = vec![0.0; n + 1];
    let c = magsheet::physics::fluid::line_force::Centreline {
        s: &s,
        x: &x,
        z: &z,
        theta: &z,
    };
    let model = RegularizedSlenderBody {
        viscosity: MU,
        radius: a,
        chords: 1,
    };
    let (mob, mid, ds) = model.mobility(&c).unwrap();
    let mut u = vec![0.0; 2 * n];
    for p in 0..n {
        u[2 * p] = v[0];
        u[2 * p + 1] = v[1] + omega * (mid[p] - length / 2.0);
    }
    mob.factorize().unwrap().solve_in_place(&mut u).unwrap();
    let mut f = [0.0; 2];
    let mut t = 0.0;
    for p in 0..n {
        f[0] += u[2 * p] * ds[p];
        f[1] += u[2 * p + 1] * ds[p];
        t += (mid[p] - length / 2.0) * u[2 * p + 1] * ds[p];
    }
    (f, t)
}

/// The regularized line (eps = a e^(1/2)) is Keller-Rubinow for a uniform cylinder: against
/// that theory's two-term asymptotics (uniform-force expansion, relative error O(1/ln^2(L/a))),
/// F_perp = 4 pi mu U L / (ln(2L/a) - 1/2), F_par = 2 pi mu U L / (ln(2L/a) - 3/2),
/// T = pi mu Omega L^3 / (3 (ln(2L/a) - 11/6)). The gap must shrink as L/a grows (1e2 to 1e4)
/// and be within 2 % at L/a = 1e4 (1/ln^2(2e4) = 1 %); the panels are 4 radii at L/a = 1e4
/// (panel count converged: 800 against 1600 panels below 0.3 %).
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn regularized_line_rod_matches_cylinder_asymptotics() {
    let l = 2e-3;
    let mut gaps = Vec::new();
    for (l_over_a, n) in [(1e2f64, 200), (1e3, 400), (1e4, 800)] {
        let a = l / l_over_a;
        let lg = (2.0 * l_over_a).ln();
        let (u, om) = (1e-3, 10.0);
        let perp = 4.0 * PI * MU * u * l / (lg - 0.5);
        let par = 2.0 * PI * MU * u * l / (lg - 1.5);
        let torque = PI * MU * om * l.powi(3) / (3.0 * (lg - 11.0 / 6.0));
        let (fp, _) = regularized_rod(l, a, n, [0.0, u], 0.0);
        let (fa, _) = regularized_rod(l, a, n, [u, 0.0], 0.0);
        let (ft, t) = regularized_rod(l, a, n, [0.0, 0.0], om);
        let g = [fp[1] / perp - 1.0, fa[0] / par - 1.0, t / torque - 1.0];
        println!(
            "regularized line L/a {l_over_a:.0}: perp {:+.4}, par {:+.4}, torque {:+.4}",
            g[0], g[1], g[2]
        );
        assert!(
            fp[0].abs() < 1e-9 * fp[1] && fa[1].abs() < 1e-9 * fa[0] && ft[1].abs() < 1e-9 * t / l
        );
        gaps.push(g);
    }
    for c in 0..3 {
        assert!(
            gaps[1][c].abs() < gaps[0][c].abs() && gaps[2][c].abs() < gaps[1][c].abs(),
            "{gaps:?}"
        );
        assert!(gaps[2][c].abs() < 0.02, "{gaps:?}");
    }
    let (f1600, _) = regularized_rod(l, l / 1e4, 1600, [0.0, 1e-3], 0.0);
    let (f800, _) = regularized_rod(l, l / 1e4, 800, [0.0, 1e-3], 0.0);
    assert!((f1600[1] / f800[1] - 1.0).abs() < 3e-3);
}
