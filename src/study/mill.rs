//! The two-swimmer mill (seed 3.2.3, Fig. S5): framed under-water swimmers on a beam that turns
//! on a vertical needle, driven by a field rotating in the vertical plane perpendicular to the
//! beam, so in each swimmer's own plane.
//!
//! Geometry. The beam lies along e_b through the needle; swimmer i sits at signed arm y_i along
//! it with its axis (s = 0 towards s = L) along sigma_i e_t, e_t = e_Z x e_b the direction of
//! positive (counter-clockwise from above) rotation, sigma_i = +1 upright, -1 flipped (turned
//! over by half a turn about the beam axis; the field then turns with the same sense in the
//! swimmer's own plane, so both swimmers deform alike in their own frames, and the flipped
//! one's wave travels the other way in the lab: their thrusts are anti-parallel, seed S5).
//!
//! Thrust. F(f) is the period-mean force a swimmer's sheet exerts on its held frame along its
//! axis (`thrust_N[0]` of `magsheet run` on the scene with `field.frequency` = f): a real dynamics
//! run of the scene (`PreparedRun`, any fluid model the scene names, `unsteady` included), over
//! its last period. The run ends at the first period whose every frame repeats the frame one
//! period before ([`UntilPeriodic`], the test of `magsheet response`), at most `[solver]
//! periods`: with the water's inertia (the shipped scene) the held sheet rings down from the
//! massless start for 3 (5 Hz) to 14 (40 Hz) periods, massless it repeats from the third. When
//! the beam turns at Omega the swimmer moves along its own axis at V_i = sigma_i Omega y_i; in
//! Stokes flow (linear in the velocities, shape unchanged to first order) its force is then
//! F - C V_i with C = xi_t L the swimmer's axial drag from the scene's RFT coefficients.
//!
//! Torque balance about the needle (the force sigma_i (F - C V_i) e_t at y_i e_b has moment
//! y_i sigma_i (F - C V_i) about e_Z):
//!
//! ```text
//!     F sum_i sigma_i y_i - C Omega sum_i y_i^2 = T_beam(Omega)     ([`crate::physics::beam_drag`])
//! ```
//!
//! solved for Omega by bisection (the left side falls and T_beam rises with Omega). Reversing the
//! field sense reverses each swimmer's wave, so F and Omega change sign. Neglected: the needle's
//! friction, the drag of the swimmer frames and fingers, the net magnetic couple on the
//! pre-deformed sheets (zero over a period in a uniform rotating field, seed 3.2.3), and the
//! flow each swimmer makes at the other (24 mm apart, 10 sheet lengths).
use crate::limits::LimitError;
use crate::names::Named;
use crate::physics::beam_drag::BeamDrag;
use crate::physics::root_bracket::bisect;
use crate::run::scene_run::{PreparedRun, SceneRunError};
use crate::scene::mill::MillSpec;
use crate::scene::{FieldKind, Scene, SceneError};
use crate::study::response::UntilPeriodic;

/// Why the mill could not be computed.
#[derive(thiserror::Error, Debug)]
pub enum MillError {
    #[error(transparent)]
    Run(#[from] SceneRunError),
    #[error("{file}: {message}")]
    Model { file: String, message: String },
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Limits(#[from] Box<LimitError>),
    #[error(
        "{file}: no [mill] section: `magsheet mill` needs the beam and the swimmers' arms (see \
         README, \"The two-swimmer mill\")"
    )]
    NoMill { file: String },
}

impl MillError {
    /// Whether the scene itself is at fault (no `[mill]`, a bad key, over a limit), before any
    /// run.
    pub fn is_scene_error(&self) -> bool {
        matches!(
            self,
            MillError::Scene(_) | MillError::Limits(_) | MillError::NoMill { .. }
        )
    }
}

/// The `[mill]` of a scene within the memory limits ([`crate::limits::check_scene`]).
pub fn mill_of(scene: &Scene) -> Result<MillSpec, MillError> {
    let spec = MillSpec::from_scene(scene)?.ok_or_else(|| MillError::NoMill {
        file: scene.origin.clone(),
    })?;
    crate::limits::check_scene(scene)?;
    Ok(spec)
}

/// The rotating field's sense (`"ccw"`, `"cw"`), "" for another field.
pub fn field_sense(scene: &Scene) -> &'static str {
    match scene.field.kind {
        FieldKind::Rotating { sense, .. } => sense.name(),
        _ => "",
    }
}

/// The `--json` object of `magsheet mill`, with the runs' warnings (and what the Python
/// package's `magsheet.mill` returns).
pub fn to_json(scene: &Scene, points: &[MillPoint], warnings: &[String]) -> serde_json::Value {
    serde_json::json!({
        "warnings": warnings,
        "frequencies_Hz": points.iter().map(|q| q.frequency).collect::<Vec<_>>(),
        "angular_velocity_rad_s": points.iter().map(|q| q.angular_velocity).collect::<Vec<_>>(),
        "thrust_N": points.iter().map(|q| q.thrust).collect::<Vec<_>>(),
        "reynolds": points.iter().map(|q| q.reynolds).collect::<Vec<_>>(),
        "drag_parts_N_m": points.iter().map(|q| q.drag_parts).collect::<Vec<_>>(),
        "shape_error": points.iter().map(|q| q.shape_error).collect::<Vec<_>>(),
        "periods": points.iter().map(|q| q.periods).collect::<Vec<_>>(),
        "sense": field_sense(scene),
    })
}

/// The mill at one field frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MillPoint {
    /// Hz.
    pub frequency: f64,
    /// F, N: one swimmer's thrust along its axis on a held frame.
    pub thrust: f64,
    /// Omega, rad/s (positive: counter-clockwise from above).
    pub angular_velocity: f64,
    /// Tip Reynolds number of the beam at Omega.
    pub reynolds: f64,
    /// The beam's drag torque parts [linear, skin, form] at Omega, N m.
    pub drag_parts: [f64; 3],
    /// Shape repeat error of the swimmer run's last period.
    pub shape_error: f64,
    /// Periods the swimmer run lasted (it ends once periodic, at most `[solver] periods`).
    pub periods: usize,
}

/// Solves the torque balance of the module doc for Omega, rad/s.
pub fn angular_velocity(thrust_torque: f64, axial_drag: f64, beam: &BeamDrag) -> f64 {
    let residual = |om: f64| thrust_torque - axial_drag * om - beam.torque(om);
    if thrust_torque == 0.0 {
        return 0.0;
    }
    // Bracket: residual(0) = thrust_torque; grow until the sign changes.
    let sg = thrust_torque.signum();
    let mut hi = 1e-3 * sg;
    while residual(hi) * sg > 0.0 {
        hi *= 2.0;
    }
    bisect(0.0, hi, 200, |om| residual(om) * sg > 0.0)
}

/// Runs the swimmer's dynamics at each of the spec's frequencies and balances the torques;
/// `interrupted` is polled by each run (true: the run stops with an error). Returns the points
/// with the warnings of the runs' setups and summaries, each once (a frequency outside the
/// range the fluid model holds, "outside Stokes flow" at 1 GHz, as `magsheet run` warns).
pub fn compute(
    scene: &Scene,
    spec: &MillSpec,
    interrupted: &dyn Fn() -> bool,
) -> Result<(Vec<MillPoint>, Vec<String>), MillError> {
    let model = |message: String| MillError::Model {
        file: scene.origin.clone(),
        message,
    };
    let env = &scene.environment;
    let beam = BeamDrag::new(
        spec.beam_length,
        spec.beam_width,
        spec.beam_thickness,
        env.fluid_density,
        env.viscosity,
        spec.drag_coefficient,
    )
    .map_err(|e| model(format!("key `mill.beam_length`: {e}")))?;
    let lever: f64 = spec.swimmers.iter().map(|(y, m)| m.sign() * y).sum();
    let arm2: f64 = spec.swimmers.iter().map(|(y, _)| y * y).sum();
    let mut out = Vec::new();
    let (mut warnings, mut seen): (Vec<String>, Vec<String>) = (Vec::new(), Vec::new());
    for &f in &spec.frequencies {
        let mut sc = scene.clone();
        if let FieldKind::Rotating { frequency, .. } = &mut sc.field.kind {
            *frequency = f;
        }
        let mut prepared = PreparedRun::new(&sc, None)?;
        prepared.setup.progress = false;
        let axial = prepared
            .setup
            .effective_drag()
            .rigid_rod_resistance(prepared.setup.sheet.length)[0];
        let per = sc.solver.frames_per_period;
        let mut watch = UntilPeriodic::new(per, prepared.setup.sheet.length);
        let dynamics = prepared
            .setup
            .run_observed(None, interrupted, &mut [&mut watch])
            .map_err(SceneRunError::from)?;
        let summary = prepared.summarize(&dynamics).map_err(SceneRunError::from)?;
        for w in prepared.warnings.iter().chain(&summary.warnings) {
            if !seen.contains(w) {
                seen.push(w.clone());
                warnings.push(format!("{f} Hz: {w}"));
            }
        }
        let thrust = summary.swim.thrust.ok_or_else(|| {
            model("key `boundary.frame`: the run reports no thrust on a held frame".into())
        })?[0];
        let om = angular_velocity(thrust * lever, axial * arm2, &beam);
        out.push(MillPoint {
            frequency: f,
            thrust,
            angular_velocity: om,
            reynolds: beam.reynolds(om),
            drag_parts: beam.parts(om),
            shape_error: summary.swim.shape_error,
            periods: watch.periods(),
        });
    }
    Ok((out, warnings))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn balance_holds_at_the_solution_and_is_odd_in_the_thrust() {
        let beam = BeamDrag::new(0.05, 0.005, 0.0015, 1000.0, 1e-6, 1.0).unwrap();
        let (tt, c) = (3e-8, 1e-9);
        let om = angular_velocity(tt, c, &beam);
        assert!(om > 0.0);
        assert!((tt - c * om - beam.torque(om)).abs() < 1e-12 * tt);
        assert!((angular_velocity(-tt, c, &beam) + om).abs() < 1e-12 * om);
        assert_eq!(angular_velocity(0.0, c, &beam), 0.0);
    }
}
