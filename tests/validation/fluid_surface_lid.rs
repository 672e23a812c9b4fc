//! The rigid-lid surface (`[fluid] surface = "rigid-lid"`) in a run: the floating Fig. 9
//! swimmer's Lighthill trailing-edge thrust, from the run's thrust budget, divided by the
//! trailing edge's own kinematics read from the frames, is the added mass the dynamics used:
//! the strip's (pi/8) rho W^2 under pressure release, R(kW) times it under the lid
//! (`physics::fluid::surface_lid`, R(2.887) = 1.176). The kinematics differ between the two
//! runs (the heavier section moves less: measured trailing-edge thrust x1.07, not x1.18), so
//! the thrust itself is not compared with R: its ratio to the kinematic mean is.
//!
//! The kinematic mean: the trailing edge (s = L, the end the ccw field's wave runs to) sheds
//! `Phi = m (u w n - (1/2) w^2 t)`, its mean along the swimming direction taken by the
//! trapezoidal rule over the last period's 40 frames (exact for the harmonics below the 40th;
//! the budget's own mean uses 16 points per frame interval of IDA's interpolant): 1e-3 allowed
//! (measured: both ratios 1.00000, below 5e-6).
use std::f64::consts::PI;

use magsheet::analysis::thrust_budget::BudgetPart;
use magsheet::assemble::dynamics_setup::{drive_kappa, setup_from_scene};
use magsheet::physics::fluid::surface_lid::{rigid_lid_ratio, SurfaceCondition};
use magsheet::run::summary::summarize_run;
use magsheet::scene::Scene;

use crate::dynamics_support::no_interrupt;

struct TrailingEdge {
    /// The budget's trailing-edge thrust, N.
    thrust: f64,
    /// Its kinematic mean <(u w n - w^2 t / 2) . d>, m^2/s^2.
    kinematics: f64,
    /// Swim speed along d, m/s.
    speed: f64,
}

fn trailing_edge(surface: SurfaceCondition) -> TrailingEdge {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/run_floating_fig9.toml");
    let mut scene = Scene::from_file(&path).unwrap();
    scene.fluid.surface = surface;
    scene.solver.elements = 32;
    scene.solver.periods = 3.0;
    scene.solver.frames_per_period = 40;
    let (mut setup, _) = setup_from_scene(&scene).unwrap();
    setup.progress = false;
    let run = setup.run(&no_interrupt, &mut |_| Ok(())).unwrap();
    let summary = summarize_run(&setup, &run).unwrap();
    let budget = summary.budget.expect("a budget");
    let thrust = budget
        .parts
        .iter()
        .find(|(p, _)| *p == BudgetPart::ReactiveTrailingEdge)
        .expect("a trailing-edge part")
        .1;
    let d = budget.direction;
    let first = run
        .frames
        .iter()
        .position(|f| f.load_impulse.is_some())
        .unwrap()
        - 1;
    let period = &run.frames[first..];
    let along: Vec<f64> = period
        .iter()
        .map(|f| {
            let last = f.x.len() - 1;
            let theta = *f.node_angles().last().unwrap();
            let (t, n) = ([theta.cos(), theta.sin()], [-theta.sin(), theta.cos()]);
            let v = [f.vx[last], f.vz[last]];
            let (u, w) = (v[0] * t[0] + v[1] * t[1], v[0] * n[0] + v[1] * n[1]);
            (0..2)
                .map(|c| (u * w * n[c] - 0.5 * w * w * t[c]) * d[c])
                .sum::<f64>()
        })
        .collect();
    let intervals = (along.len() - 1) as f64;
    let kinematics = along.windows(2).map(|p| 0.5 * (p[0] + p[1])).sum::<f64>() / intervals;
    let speed = summary.swim.velocity[0] * d[0] + summary.swim.velocity[1] * d[1];
    TrailingEdge {
        thrust,
        kinematics,
        speed,
    }
}

/// The trailing-edge thrust over its kinematic mean is the strip's added mass under pressure
/// release and R(kW) times it under the lid (1e-3 each); the lid swims faster (measured +1.2 %
/// over 20 periods, README "The seed's sheets with the default model").
#[test]
fn rigid_lid_carries_r_times_the_added_mass_to_the_trailing_edge() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/run_floating_fig9.toml");
    let scene = Scene::from_file(&path).unwrap();
    let strip = PI / 8.0 * scene.environment.fluid_density * scene.sheet.width.powi(2);
    let r = rigid_lid_ratio(drive_kappa(&scene).unwrap()).unwrap();
    let pr = trailing_edge(SurfaceCondition::PressureRelease);
    let lid = trailing_edge(SurfaceCondition::RigidLid);
    let (m_pr, m_lid) = (pr.thrust / pr.kinematics, lid.thrust / lid.kinematics);
    eprintln!(
        "added mass from the trailing edge: {:.5} of the strip's (pressure release), {:.5} of \
         R times it (lid, R = {r:.4}); thrust ratio {:.4}, speeds {:.5e} and {:.5e} m/s",
        m_pr / strip,
        m_lid / (r * strip),
        lid.thrust / pr.thrust,
        pr.speed,
        lid.speed
    );
    assert!((m_pr / strip - 1.0).abs() < 1e-3, "{m_pr} vs {strip}");
    assert!(
        (m_lid / (r * strip) - 1.0).abs() < 1e-3,
        "{m_lid} vs {}",
        r * strip
    );
    assert!(
        lid.thrust > pr.thrust && lid.speed > pr.speed,
        "{:?}",
        (lid.speed, pr.speed)
    );
}
