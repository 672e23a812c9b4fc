//! Scene -> [`DynamicsSetup`]: which terms, which drag, which boundary, which field program.
//!
//! - `[environment] medium = "on-water"`: buoyancy and surface tension with the scene's meniscus
//!   law, half-space RFT drag (see [`crate::physics::fluid::rft`]); `"submerged"`: full-space drag.
//! - `[fluid] model = "rft"`: xi_t, xi_n from mu = rho nu, L and the effective radius
//!   (`effective_radius`, default W/4); `drag_normal` / `drag_tangential` (Pa*s) override them.
//! - `[boundary] kind = "free"`: free swimmer; `"pinned"`/`"clamped"` with `frame_span` (default
//!   L) and `frame = "fixed"`: sheet on a frame held still.
//! - `[field]`: the statics' [`FieldProgram`] (rotating either sense or constant, steering field
//!   along +x, optional ramp). The time unit of `[solver] periods` is 1/f for a rotating field;
//!   for a constant field it is the relaxation time of the lowest free-free bending mode,
//!   xi_n L^4 / (EI 4.730^4).
use std::sync::Arc;

use crate::dynamics::boundary::{Boundary, EndKind};
use crate::dynamics::setup::{DynamicsSetup, Medium, SheetParams};
use crate::dynamics::terms::MeniscusLaw;
use crate::physics::field::FieldProgram;
use crate::physics::fluid::rft::{RftDrag, RftError};
use crate::physics::meniscus::Meniscus;
use crate::scene::{
    BoundaryKind, FieldKind, FluidModel, FrameMotion, MagnetizationProfile, Medium as SceneMedium,
    MeniscusLaw as SceneMeniscus, Scene,
};

impl MeniscusLaw for Meniscus {
    fn theta_t(&self, h: f64) -> f64 {
        Meniscus::theta_t(self, h)
    }
    fn dtheta_dh(&self, h: f64) -> f64 {
        Meniscus::dtheta_dh(self, h)
    }
}

/// Why a scene cannot be run by the dynamics.
#[derive(thiserror::Error, Debug)]
pub enum SceneSetupError {
    #[error("{origin}: [fluid] model = \"{model}\" is not available for dynamics (use \"rft\")")]
    FluidModel { origin: String, model: String },
    #[error("{origin}: [fluid]: {source}")]
    Drag {
        origin: String,
        #[source]
        source: RftError,
    },
    #[error("{origin}: [boundary] frame_span = {span} m must be in (0, length = {length} m]")]
    Span {
        origin: String,
        span: f64,
        length: f64,
    },
    #[error("{origin}: {what} is not implemented in the dynamics")]
    Unsupported { origin: String, what: String },
}

/// Builds the dynamics setup of a scene; returns it with the warnings the user should see.
pub fn setup_from_scene(scene: &Scene) -> Result<(DynamicsSetup, Vec<String>), SceneSetupError> {
    let origin = scene.origin.clone();
    let sh = &scene.sheet;
    let mut warnings = Vec::new();
    let sheet = SheetParams {
        length: sh.length,
        width: sh.width,
        thickness: sh.thickness,
        youngs_modulus: sh.youngs_modulus,
        magnetization: scene.magnetization.magnitude,
        wavelength: match scene.magnetization.profile {
            MagnetizationProfile::Sinusoidal { wavelength } => Some(wavelength),
            MagnetizationProfile::Uniform => None,
        },
    };
    if scene.solver.inertia {
        return Err(SceneSetupError::Unsupported {
            origin,
            what: "[solver] inertia = true (rod inertia)".into(),
        });
    }
    let fl = &scene.fluid;
    match fl.model {
        FluidModel::Rft => {}
        other => {
            return Err(SceneSetupError::FluidModel {
                origin,
                model: format!("{other:?}").to_lowercase(),
            })
        }
    }
    let env = &scene.environment;
    let mu = env.dynamic_viscosity();
    let radius = fl
        .effective_radius
        .unwrap_or_else(|| RftDrag::ribbon_radius(sh.width));
    let drag_err = |source| SceneSetupError::Drag {
        origin: origin.clone(),
        source,
    };
    let drag = match (fl.drag_tangential, fl.drag_normal) {
        (Some(t), Some(n)) => RftDrag::new(t, n).map_err(drag_err)?,
        (t, n) => {
            let g = RftDrag::from_geometry(mu, sh.length, radius).map_err(drag_err)?;
            RftDrag::new(t.unwrap_or(g.xi_t), n.unwrap_or(g.xi_n)).map_err(drag_err)?
        }
    };
    warnings.extend(drag.warnings());
    let medium = match env.medium {
        SceneMedium::Submerged => Medium::Submerged,
        SceneMedium::OnWater => {
            let rho_g = env.fluid_density * env.gravity;
            let law = match env.meniscus {
                SceneMeniscus::SeedLinear => Meniscus::seed_linear(),
                SceneMeniscus::YoungLaplace => Meniscus::young_laplace(rho_g, env.surface_tension),
            };
            Medium::Floating {
                fluid_density: env.fluid_density,
                gravity: env.gravity,
                surface_tension: env.surface_tension,
                meniscus: Arc::new(move || Box::new(law.clone()) as Box<dyn MeniscusLaw>),
            }
        }
    };
    let period = match scene.field.kind {
        FieldKind::Rotating { frequency, .. } => 1.0 / frequency,
        FieldKind::Constant { .. } => {
            drag.xi_n * sh.length.powi(4) / (sheet.bending_stiffness() * 4.730f64.powi(4))
        }
    };
    let boundary = match scene.boundary.kind {
        BoundaryKind::Free => Boundary::Free,
        kind @ (BoundaryKind::Pinned | BoundaryKind::Clamped) => {
            if scene.boundary.frame == FrameMotion::Free {
                return Err(SceneSetupError::Unsupported {
                    origin,
                    what: "[boundary] frame = \"free\" (a frame swimming with the sheet)".into(),
                });
            }
            let span = scene.boundary.frame_span.unwrap_or(sh.length);
            if !(span > 0.0 && span <= sh.length) {
                return Err(SceneSetupError::Span {
                    origin,
                    span,
                    length: sh.length,
                });
            }
            Boundary::FixedFrame {
                ends: if kind == BoundaryKind::Pinned {
                    EndKind::Pinned
                } else {
                    EndKind::Clamped
                },
                span,
                stabilization_rate: 20.0 / period,
            }
        }
    };
    let program = FieldProgram::from_spec(&scene.field);
    let setup = DynamicsSetup {
        sheet,
        medium,
        drag,
        kinematic_viscosity: env.viscosity,
        boundary,
        field: Arc::new(move |t| program.b(t)),
        period,
        elements: scene.solver.elements,
        rtol: scene.solver.rtol,
        atol: scene.solver.atol,
        periods: scene.solver.periods,
        frames_per_period: scene.solver.frames_per_period,
        progress: true,
    };
    Ok((setup, warnings))
}
