//! `[environment]`: where the sheet is (floating, seed 3.1, or submerged, seed 3.2) and the
//! liquid's properties.
use super::keys::{names, Key, Kind, Section};
use super::reader::Reader;
use super::units::Dimension as D;
use super::SceneError;

/// Where the sheet is and the liquid's properties.
#[derive(Debug, Clone, PartialEq)]
pub struct Environment {
    pub medium: Medium,
    /// Kinematic viscosity nu, m^2/s.
    pub viscosity: f64,
    /// rho, kg/m^3.
    pub fluid_density: f64,
    /// gamma, N/m.
    pub surface_tension: f64,
    /// g, m/s^2.
    pub gravity: f64,
    pub meniscus: MeniscusLaw,
}

impl Environment {
    /// mu = rho nu, Pa s.
    pub fn dynamic_viscosity(&self) -> f64 {
        self.fluid_density * self.viscosity
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Medium {
    /// Floating at the air-water interface (seed 3.1).
    OnWater,
    /// Under water, no interface (seed 3.2).
    Submerged,
}

crate::named_enum!(Medium {
    OnWater => "on-water",
    Submerged => "submerged",
});

/// Surface-tension angle against edge depth theta_t(h).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeniscusLaw {
    /// Seed Eq. 16.
    SeedLinear,
    /// Eq. 15 solved by [`crate::physics::meniscus`].
    YoungLaplace,
}

crate::named_enum!(MeniscusLaw {
    SeedLinear => "seed-linear",
    YoungLaplace => "young-laplace",
});

fn submerged(s: &super::Scene) -> bool {
    s.environment.medium == Medium::Submerged
}

pub const MEDIUM: Key = Key::new(
    "environment.medium",
    Kind::Choice(names::<Medium>),
    "floating at the air-water interface (seed 3.1) or under water (seed 3.2)",
)
.default("\"on-water\"");
pub const VISCOSITY: Key = Key::quantity(
    "environment.viscosity",
    D::KinematicViscosity,
    "kinematic viscosity nu of the liquid",
)
.positive()
.default("\"1 cSt\"")
.dynamics_only()
.plausible(1e-7, 1e-1, "cSt")
.unused_when(|s| s.fluid.model == super::FluidModel::None);
pub const FLUID_DENSITY: Key = Key::quantity(
    "environment.fluid_density",
    D::Density,
    "density rho of the liquid",
)
.positive()
.default("\"1000 kg/m^3\"")
.plausible(100.0, 3e4, "kg/m^3");
pub const SURFACE_TENSION: Key = Key::quantity(
    "environment.surface_tension",
    D::SurfaceTension,
    "surface tension gamma of the water-air interface",
)
.positive()
.default("\"0.072 N/m\"")
.plausible(1e-3, 1.0, "mN/m")
.unused_when(submerged);
pub const GRAVITY: Key = Key::quantity(
    "environment.gravity",
    D::Acceleration,
    "gravitational acceleration g (meniscus)",
)
.non_negative()
.default("\"9.8 m/s^2\"")
.unused_when(submerged);
pub const MENISCUS: Key = Key::new(
    "environment.meniscus",
    Kind::Choice(names::<MeniscusLaw>),
    "surface-tension angle against edge depth: the seed's line (Eq. 16) or Young-Laplace (Eq. 15)",
)
.default("\"seed-linear\"")
.unused_when(submerged);

pub const SECTION: Section = Section {
    name: "environment",
    doc: "Where the sheet is and the liquid's properties (default: water at room temperature).",
    required: false,
    keys: &[
        MEDIUM,
        VISCOSITY,
        FLUID_DENSITY,
        SURFACE_TENSION,
        GRAVITY,
        MENISCUS,
    ],
};

pub fn read(r: &Reader) -> Result<Environment, SceneError> {
    Ok(Environment {
        medium: r.required_choice(&MEDIUM)?,
        viscosity: r.required(&VISCOSITY)?,
        fluid_density: r.required(&FLUID_DENSITY)?,
        surface_tension: r.required(&SURFACE_TENSION)?,
        gravity: r.required(&GRAVITY)?,
        meniscus: r.required_choice(&MENISCUS)?,
    })
}
