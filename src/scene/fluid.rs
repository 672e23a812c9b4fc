//! `[fluid]`: the fluid model of the dynamics (resistive-force theory, slender-body theory,
//! regularized Stokeslets, or the unsteady load of the water's inertia).
use std::path::PathBuf;

use super::keys::{names, Key, Kind, Section};
use super::reader::Reader;
use super::units::Dimension as D;
use super::{Scene, SceneError};
use crate::mesh::GridSpacing;
use crate::names::Named;
use crate::physics::fluid::surface_lid::SurfaceCondition;
use crate::physics::fluid::unsteady::PoleGrid;

#[derive(Debug, Clone, PartialEq)]
pub struct FluidSpec {
    pub model: FluidModel,
    /// RFT normal drag per length per speed, Pa s (default: from geometry).
    pub drag_normal: Option<f64>,
    pub drag_tangential: Option<f64>,
    /// Rod radius equivalent to the ribbon, m (default W/4).
    pub effective_radius: Option<f64>,
    /// Stokeslet grid (along length, along width).
    pub grid: Option<(usize, usize)>,
    /// Spacing of the Stokeslet grid lines (`"uniform"`, default, or `"cosine"`,
    /// edge-clustered); only with `grid`, not with `mesh`.
    pub grid_spacing: Option<GridSpacing>,
    pub mesh: Option<PathBuf>,
    /// Regularization blob size, m.
    pub blob: Option<f64>,
    /// Nonlocal models: rebuild the resistance when the shape has moved by more than this
    /// fraction of the length (dimensionless; default in `assemble::dynamics_setup`).
    pub geometry_tolerance: Option<f64>,
    /// Unsteady fluid: the end that sheds the fluid momentum.
    pub trailing_edge: TrailingEdgeSpec,
    /// Unsteady fluid: whether the leading edge feels the suction of the fluid momentum created
    /// there (default true).
    pub leading_edge_suction: bool,
    /// Unsteady fluid: whether Sader's strip damping is corrected for the sheet's finite width
    /// against its travelling wave (default true; [`crate::physics::fluid::finite_width`]).
    pub finite_width: bool,
    /// Unsteady fluid: the frequency band (Hz) its memory kernel is fitted over (default: from
    /// the field frequency f, f/2 to 40 f).
    pub band: Option<(f64, f64)>,
    /// Unsteady fluid: candidate poles per decade of its memory kernel (default 3).
    pub poles_per_decade: usize,
    /// Unsteady fluid: the steady edgewise drag law (default the boundary layer).
    pub steady_drag: SteadyDragSpec,
    /// Unsteady fluid, floating sheet: the water surface beside the sheet (default pressure
    /// release; [`crate::physics::fluid::surface_lid`]).
    pub surface: SurfaceCondition,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FluidModel {
    None,
    Rft,
    Sbt,
    /// Slender-body theory as a line of regularized Stokeslets (`"sbt-regularized"`).
    SbtRegularized,
    Stokeslet,
    /// The water's inertia: Sader's oscillating-blade load as a memory kernel plus Lighthill's
    /// reactive load (`"unsteady"`, needs `[sheet] density`).
    Unsteady,
}

crate::named_enum!(FluidModel {
    None => "none",
    Rft => "rft",
    Sbt => "sbt",
    SbtRegularized => "sbt-regularized",
    Stokeslet => "stokeslet",
    Unsteady => "unsteady",
});

/// Which end of the sheet sheds the fluid momentum (unsteady fluid).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrailingEdgeSpec {
    /// The end the bending wave travels to: s = L for a ccw field, a cantilever, an
    /// oscillating or constant field; s = 0 for a cw field.
    Auto,
    Start,
    End,
}

crate::named_enum!(TrailingEdgeSpec {
    Auto => "auto",
    Start => "start",
    End => "end",
});

/// The steady edgewise skin drag of the unsteady fluid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SteadyDragSpec {
    /// Stokes flow: the resistive-force coefficient alone, whatever U L / nu.
    Stokes,
    /// The Stokes drag blended with a laminar boundary layer (Blasius with the trailing-edge
    /// correction) as U L / nu grows (`physics::fluid::plate_friction`).
    BoundaryLayer,
    /// The boundary-layer drag with the thinning of the layer by the sheet's normal motion
    /// (Bone-Lighthill; `physics::fluid::wave_thinning`).
    WaveThinned,
}

crate::named_enum!(SteadyDragSpec {
    Stokes => "stokes",
    BoundaryLayer => "boundary-layer",
    WaveThinned => "wave-thinned",
});

crate::named_enum!(SurfaceCondition {
    PressureRelease => "pressure-release",
    RigidLid => "rigid-lid",
});

/// Whether the field drives a travelling bending wave along the sheet: a rotating field on a
/// sinusoidal magnetization turns it into a wave running one wavelength per field period.
pub fn drives_travelling_wave(s: &Scene) -> bool {
    matches!(s.field.kind, super::FieldKind::Rotating { .. })
        && matches!(
            s.magnetization.profile,
            super::MagnetizationProfile::Sinusoidal { .. }
        )
}

fn no_fluid(s: &Scene) -> bool {
    s.fluid.model == FluidModel::None
}

fn not_stokeslet(s: &Scene) -> bool {
    s.fluid.model != FluidModel::Stokeslet
}

fn not_unsteady(s: &Scene) -> bool {
    s.fluid.model != FluidModel::Unsteady
}

/// Drag coefficients of a millimetre sheet in water are near 1e-3 Pa*s.
const DRAG_RANGE: (f64, f64) = (1e-6, 10.0);

pub const MODEL: Key = Key::new(
    "fluid.model",
    Kind::Choice(names::<FluidModel>),
    "fluid load: none (a vacuum; the dynamics needs [solver] inertia = true), resistive-force theory, slender-body theory (plain or as regularized \
     Stokeslets), Stokeslets on the sheet surface, or the unsteady load of the water's inertia \
     (needs [sheet] density, switches rod inertia on)",
)
.default("\"none\"")
.dynamics_only();
pub const DRAG_NORMAL: Key = Key::quantity(
    "fluid.drag_normal",
    D::DragCoefficient,
    "RFT normal drag per length per speed",
)
.positive()
.derived("from the geometry")
.dynamics_only()
.plausible(DRAG_RANGE.0, DRAG_RANGE.1, "mPa*s")
.unused_when(no_fluid);
pub const DRAG_TANGENTIAL: Key = Key::quantity(
    "fluid.drag_tangential",
    D::DragCoefficient,
    "RFT tangential drag per length per speed",
)
.positive()
.derived("from the geometry")
.dynamics_only()
.plausible(DRAG_RANGE.0, DRAG_RANGE.1, "mPa*s")
.unused_when(no_fluid);
pub const EFFECTIVE_RADIUS: Key = Key::quantity(
    "fluid.effective_radius",
    D::Length,
    "radius of the slender rod equivalent to the ribbon",
)
.positive()
.derived("a quarter of the sheet width")
.dynamics_only()
.plausible(1e-7, 0.1, "mm")
.unused_when(no_fluid);
pub const GRID: Key = Key::new(
    "fluid.grid",
    Kind::Grid,
    "Stokeslet grid: cells along the length and across the width, \"NxM\" or [N, M]",
)
.derived("48x12")
.dynamics_only()
.unused_when(not_stokeslet);
pub const GRID_SPACING: Key = Key::new(
    "fluid.grid_spacing",
    Kind::Choice(names::<GridSpacing>),
    "spacing of the Stokeslet grid lines: uniform, or cosine (edge-clustered); not with mesh",
)
.derived("uniform")
.dynamics_only()
.unused_when(not_stokeslet);
pub const MESH: Key = Key::new(
    "fluid.mesh",
    Kind::Path,
    "Stokeslet surface mesh, a flat Gmsh file with x = arc length (instead of grid)",
)
.derived("none (the grid)")
.dynamics_only()
.unused_when(not_stokeslet);
pub const BLOB: Key = Key::quantity(
    "fluid.blob",
    D::Length,
    "regularization blob size of the Stokeslets",
)
.positive()
.derived("half the grid spacing")
.dynamics_only()
.plausible(1e-8, 0.1, "mm")
.unused_when(not_stokeslet);
pub const GEOMETRY_TOLERANCE: Key = Key::quantity(
    "fluid.geometry_tolerance",
    D::Dimensionless,
    "nonlocal models: rebuild the resistance when the shape has moved by more than this \
     fraction of the length",
)
.non_negative()
.derived("0.01")
.dynamics_only()
.unused_when(|s| matches!(s.fluid.model, FluidModel::None | FluidModel::Rft));
pub const TRAILING_EDGE: Key = Key::new(
    "fluid.trailing_edge",
    Kind::Choice(names::<TrailingEdgeSpec>),
    "unsteady fluid: the end that sheds the fluid momentum (auto: the end the bending wave \
     travels to)",
)
.default("\"auto\"")
.dynamics_only()
.unused_when(not_unsteady);
pub const LEADING_EDGE_SUCTION: Key = Key::new(
    "fluid.leading_edge_suction",
    Kind::Bool,
    "unsteady fluid: the leading edge feels the suction of the fluid momentum created there \
     (Lighthill's leading-edge term cancelled; false: the leading edge sheds like the trailing edge)",
)
.default("true")
.dynamics_only()
.unused_when(not_unsteady);
pub const STEADY_DRAG: Key = Key::new(
    "fluid.steady_drag",
    Kind::Choice(names::<SteadyDragSpec>),
    "unsteady fluid: the steady skin drag along the sheet (\"boundary-layer\": Stokes drag \
     blended with a laminar boundary layer as U L / nu grows; \"wave-thinned\": that layer \
     thinned by the sheet's normal motion, friction growing like its square root; \"stokes\": \
     the RFT drag alone)",
)
.default("\"boundary-layer\"")
.dynamics_only()
.unused_when(not_unsteady);
pub const FINITE_WIDTH: Key = Key::new(
    "fluid.finite_width",
    Kind::Bool,
    "unsteady fluid: correct Sader's strip damping for the sheet's width against its travelling \
     wave (3-D table C(kW, Re_w); applies under a rotating field with a sinusoidal magnetization; \
     false: the strip law)",
)
.default("true")
.dynamics_only()
.unused_when(not_unsteady);
pub const BAND: Key = Key::new(
    "fluid.band",
    Kind::Band,
    "unsteady fluid: frequency band [low, high] its memory kernel is fitted over",
)
.derived("[f/2, 40 f] from the field frequency f")
.dynamics_only()
.unused_when(not_unsteady);
/// The densest pole grid `fluid.poles_per_decade` accepts.
pub const MAX_POLES_PER_DECADE: usize = 12;
pub const POLES_PER_DECADE: Key = Key::new(
    "fluid.poles_per_decade",
    Kind::Count {
        min: 1,
        max: MAX_POLES_PER_DECADE as i64,
    },
    "unsteady fluid: candidate poles per decade of its memory kernel, log-spaced from a tenth of \
     the band's low end to ten times its high end (each pole the fit keeps is one state per node \
     and direction)",
)
.default("3")
.dynamics_only()
.unused_when(not_unsteady);

pub const SURFACE: Key = Key::new(
    "fluid.surface",
    Kind::Choice(names::<SurfaceCondition>),
    "unsteady fluid, floating sheet: the water surface beside the sheet, \"pressure-release\" \
     (p = 0, a clean surface at high frequency) or \"rigid-lid\" (w = 0, capillary-stiff: the \
     added mass times R(kW) = m_lid / m_pr at the drive's wave; needs a rotating field on a \
     sinusoidal magnetization)",
)
.default("\"pressure-release\"")
.dynamics_only()
.unused_when(|s| not_unsteady(s) || s.environment.medium != super::Medium::OnWater);

pub const SECTION: Section = Section {
    name: "fluid",
    doc: "The fluid model of the dynamics (statics uses none).",
    required: false,
    keys: &[
        MODEL,
        DRAG_NORMAL,
        DRAG_TANGENTIAL,
        EFFECTIVE_RADIUS,
        GRID,
        GRID_SPACING,
        MESH,
        BLOB,
        GEOMETRY_TOLERANCE,
        TRAILING_EDGE,
        LEADING_EDGE_SUCTION,
        STEADY_DRAG,
        FINITE_WIDTH,
        BAND,
        POLES_PER_DECADE,
        SURFACE,
    ],
};

pub fn read(r: &Reader) -> Result<FluidSpec, SceneError> {
    let grid = r.grid(&GRID)?;
    let fluid = FluidSpec {
        model: r.required_choice(&MODEL)?,
        drag_normal: r.quantity(&DRAG_NORMAL)?,
        drag_tangential: r.quantity(&DRAG_TANGENTIAL)?,
        effective_radius: r.quantity(&EFFECTIVE_RADIUS)?,
        grid,
        grid_spacing: r.choice(&GRID_SPACING)?,
        mesh: r.path(&MESH)?,
        blob: r.quantity(&BLOB)?,
        geometry_tolerance: r.quantity(&GEOMETRY_TOLERANCE)?,
        trailing_edge: r.required_choice(&TRAILING_EDGE)?,
        leading_edge_suction: r.boolean(&LEADING_EDGE_SUCTION)?.unwrap_or(true),
        finite_width: r.boolean(&FINITE_WIDTH)?.unwrap_or(true),
        band: r.band(&BAND)?,
        poles_per_decade: r
            .count(&POLES_PER_DECADE)?
            .unwrap_or(PoleGrid::default().per_decade),
        steady_drag: r.required_choice(&STEADY_DRAG)?,
        surface: r.required_choice(&SURFACE)?,
    };
    if fluid.poles_per_decade > MAX_POLES_PER_DECADE {
        return Err(r.bad(
            POLES_PER_DECADE.key,
            fluid.poles_per_decade,
            format!(
                "must be at most {MAX_POLES_PER_DECADE}: denser poles only add memory states \
                 to every node"
            ),
        ));
    }
    if let (Some(spacing), Some(mesh)) = (fluid.grid_spacing, &fluid.mesh) {
        return Err(r.bad(
            GRID_SPACING.key,
            format!("\"{}\"", spacing.name()),
            format!(
                "applies to `grid`, not to the mesh file {} (its node positions fix the spacing)",
                mesh.display()
            ),
        ));
    }
    Ok(fluid)
}

/// Refuses `surface = "rigid-lid"` where it cannot apply: the lid changes the unsteady model's
/// added mass of a floating sheet at its travelling wave (its added mass diverges without one).
pub fn check_surface(r: &Reader, scene: &Scene) -> Result<(), SceneError> {
    if scene.fluid.surface != SurfaceCondition::RigidLid {
        return Ok(());
    }
    let why = if not_unsteady(scene) {
        "applies to model = \"unsteady\" only (the other models carry no added mass)"
    } else if scene.environment.medium != super::Medium::OnWater {
        "applies to a floating sheet only ([environment] medium = \"on-water\"): a submerged \
         sheet has no surface beside it"
    } else if !drives_travelling_wave(scene) {
        "needs the sheet's travelling wave (a rotating field on a sinusoidal magnetization): the \
         rigid lid's added mass diverges like ln(1/kW) at kW -> 0"
    } else {
        return Ok(());
    };
    Err(r.bad(SURFACE.key, "\"rigid-lid\"", why))
}
