//! Scene -> [`DynamicsSetup`]: which terms, which drag, which boundary, which field program.
//! The physics objects themselves (interface, RFT coefficients, field program) come from
//! [`crate::assemble`]; this module chooses the dynamics' terms around them.
//!
//! - `[environment] medium = "on-water"`: buoyancy and surface tension with the scene's meniscus
//!   law, half-space RFT drag (see [`crate::physics::fluid::rft`]); `"submerged"`: full-space drag.
//! - `[fluid] model = "rft"`: xi_t, xi_n from mu = rho nu, L and the effective radius
//!   (`effective_radius`, default W/4); `drag_normal` / `drag_tangential` (Pa*s) override them.
//! - `[fluid] model = "sbt"`: slender-body theory ([`crate::physics::fluid::sbt`]) for a filament
//!   of the same effective radius, the force on [`sbt_panels`] panels (each at least
//!   [`SBT_PANEL_RADII`] radii long: the operator's symbols turn negative for shorter force
//!   modes, see [`crate::physics::fluid::sbt`]; on the seed's stubby sheets this, and L/a = 14,
//!   make SBT swim at a fraction of the local theories, README "SBT on stubby sheets");
//!   `"sbt-regularized"`: slender-body theory as a line of regularized Stokeslets with blob
//!   a e^(1/2) ([`RegularizedSlenderBody`]), dissipative at any panel count, on
//!   [`regularized_line_panels`] panels; `"stokeslet"`: regularized
//!   Stokeslets on the sheet surface, `mesh` (a Gmsh file, flat, x = arc length) or `grid =
//!   [n_length, n_width]` (default 48 x 12 cells) with `grid_spacing` "uniform" (default) or
//!   "cosine" (edge-clustered, [`crate::mesh::GridSpacing`]; the blobs then follow the local
//!   cell size, [`BlobRule::local_blobs`]), blob `blob` (m; on a cosine grid the blob of a cell
//!   of the mean size) or the default rule eps = 0.5 x spacing ([`BlobRule`]). Both go through
//!   [`crate::dynamics::nonlocal_drag::NonlocalDrag`]
//!   (`geometry_tolerance`, default [`DEFAULT_GEOMETRY_TOLERANCE`], rebuilds the resistance when
//!   the shape has moved that fraction of L). On water, both are halved (the one-sided
//!   convention of the half-space RFT; see [`crate::dynamics::nonlocal_drag`]). The RFT
//!   coefficients are still computed: they set the time unit of constant-field runs and the
//!   regime numbers.
//! - `[fluid] model = "none"`: a vacuum, no fluid load (zero drag, no interface terms); only
//!   with `[solver] inertia = true` (a massless rod without a fluid has no dynamics) and
//!   submerged. A constant field's time unit is then the period of the lowest free-free mode,
//!   2 pi L^2 sqrt(rho A / EI) / 4.730^2.
//! - `[boundary] kind = "free"`: free swimmer; `"pinned"`/`"clamped"` with `frame_span` (default
//!   L) and `frame = "fixed"`: sheet on a frame held still; `frame = "free"`: the frame swims
//!   with the sheet, its drag from `frame_length` (default the span) and `frame_radius`
//!   (default W/4) by RFT for a rigid rod.
//! - `[solver] inertia = true` with `[sheet] density`: rod inertia, mass per length rho W T.
//! - `[field]`: the statics' field program ([`assemble::field_program`]: rotating either sense
//!   or constant, steering field along +x, optional ramp). The time unit of `[solver] periods` is 1/f for a rotating field;
//!   for a constant field it is the relaxation time of the lowest free-free bending mode,
//!   xi_n L^4 / (EI 4.730^4).
use std::sync::Arc;

use crate::assemble;
use crate::dynamics::boundary::{Boundary, EndKind};
use crate::dynamics::driver::IntegrationMethod;
use crate::dynamics::nonlocal_drag::NonlocalFluid;
use crate::dynamics::setup::{DynamicsSetup, SheetParams};
use crate::dynamics::terms::unsteady_fluid::{TrailingEdge, UnsteadyFluid};
use crate::mesh::{gmsh, SurfaceMesh};
use crate::names::Named;
use crate::physics::fluid::finite_width::{CorrectionTable, WavingBlade};
use crate::physics::fluid::plate_friction::PlateFriction;
use crate::physics::fluid::rft::{RftDrag, RftError};
use crate::physics::fluid::sbt::{RegularizedSlenderBody, SlenderBody};
use crate::physics::fluid::surface_grid::{BlobRule, SurfaceGrid};
use crate::physics::fluid::surface_lid::{
    added_mass_factor, capillary_number, SurfaceBlade, SurfaceCondition, SurfaceError,
};
use crate::physics::fluid::unsteady::{
    BladeImpedance, FitRows, KernelError, MemoryKernel, PoleGrid,
};
use crate::scene::{
    BoundaryKind, FieldKind, FluidModel, FrameMotion, MagnetizationProfile, Medium as SceneMedium,
    Scene, Sense, SteadyDragSpec, TimeIntegrator, TrailingEdgeSpec,
};

/// Why a scene cannot be run by the dynamics.
#[derive(thiserror::Error, Debug)]
pub enum SceneSetupError {
    #[error("{origin}: [fluid] model = \"{model}\" {why}")]
    FluidModel {
        origin: String,
        model: String,
        why: &'static str,
    },
    #[error("{origin}: [fluid]: {source}")]
    Drag {
        origin: String,
        #[source]
        source: RftError,
    },
    #[error("{origin}: [boundary] frame_length / frame_radius (the free frame's drag): {source}")]
    FrameDrag {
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
    #[error("{origin}: [fluid] {key}: {message}")]
    Nonlocal {
        origin: String,
        key: &'static str,
        message: String,
    },
    #[error("{origin}: [fluid] model = \"unsteady\": `{key}` = {value}: {why}")]
    Unsteady {
        origin: String,
        key: &'static str,
        value: String,
        why: String,
    },
    #[error("{origin}: missing key `{key}`: {why}")]
    MissingKey {
        origin: String,
        key: &'static str,
        why: &'static str,
    },
    #[error("{origin}: [fluid] model = \"unsteady\": {source}")]
    Kernel {
        origin: String,
        #[source]
        source: KernelError,
    },
    #[error("{origin}: [fluid] surface = \"{surface}\": {source}")]
    Surface {
        origin: String,
        surface: &'static str,
        #[source]
        source: SurfaceError,
    },
    #[error("{origin}: {what} is not implemented in the dynamics")]
    Unsupported { origin: String, what: String },
    #[error(transparent)]
    Memory(#[from] Box<crate::limits::LimitError>),
}

/// Builds the dynamics setup of a scene; returns it with the warnings the user should see.
pub fn setup_from_scene(scene: &Scene) -> Result<(DynamicsSetup, Vec<String>), SceneSetupError> {
    let mut warnings = Vec::new();
    let sheet = sheet_params(scene);
    let unsteady = scene.fluid.model == FluidModel::Unsteady;
    let mass_per_length = mass_per_length(scene, unsteady)?;
    warnings.extend(inertia_warning(scene, unsteady));
    check_fluid_model(scene)?;
    let mu = scene.environment.dynamic_viscosity();
    let radius = assemble::effective_radius(scene);
    let drag = assemble::rft_drag(scene, radius).map_err(|source| SceneSetupError::Drag {
        origin: scene.origin.clone(),
        source,
    })?;
    // A vacuum's drag is zero by construction: the RFT coefficients' range does not apply.
    if unsteady {
        warnings.extend(drag.quasi_steady_warnings());
    } else if scene.fluid.model != FluidModel::None {
        warnings.extend(drag.warnings());
    }
    warnings.extend(rtol_warning(scene));
    let interface = assemble::interface(scene);
    let period = time_unit(scene, &sheet, &drag, mass_per_length);
    let boundary = boundary(scene, period, mu)?;
    let floating = interface.is_some();
    let sub_xi = if floating { drag.half_space() } else { drag };
    let nonlocal = nonlocal_fluid(scene, mu, radius, floating, &mut warnings)?
        .map(|f| f.with_subgrid_drag(sub_xi));
    let unsteady = if unsteady {
        Some(unsteady_fluid(
            scene,
            mu,
            sub_xi,
            period,
            floating,
            &mut warnings,
        )?)
    } else {
        None
    };
    let program = assemble::field_program(&scene.field);
    let setup = DynamicsSetup {
        sheet,
        interface,
        drag,
        nonlocal,
        kinematic_viscosity: scene.environment.viscosity,
        boundary,
        field: Arc::new(move |t| program.b(t)),
        period,
        elements: scene.solver.elements,
        rtol: scene.solver.rtol,
        atol: scene.solver.atol,
        periods: scene.solver.periods,
        frames_per_period: scene.solver.frames_per_period,
        progress: true,
        mass_per_length,
        unsteady,
        max_order: scene.solver.max_order,
        method: integration_method(scene.solver.method),
        extrapolate_period_map: scene.solver.extrapolate_period_map,
        warm_start: scene.solver.warm_start,
        start_up_periods: scene.solver.start_up_periods,
    };
    if let Some(bytes) = setup.unsteady_start_bytes() {
        crate::limits::check(
            &scene.origin,
            "solver.elements",
            scene.solver.elements,
            "the start of a run with the unsteady fluid (its memory states widen the band \
             Jacobian)",
            bytes,
        )?;
    }
    Ok((setup, warnings))
}

/// The sheet as the dynamics sees it.
fn sheet_params(scene: &Scene) -> SheetParams {
    let sh = &scene.sheet;
    SheetParams {
        length: sh.length,
        width: sh.width,
        thickness: sh.thickness,
        youngs_modulus: sh.youngs_modulus,
        magnetization: scene.magnetization.magnitude,
        wavelength: match scene.magnetization.profile {
            MagnetizationProfile::Sinusoidal { wavelength } => Some(wavelength),
            MagnetizationProfile::Uniform => None,
        },
    }
}

/// The sheet's mass per length rho W T when rod inertia is on (`[solver] inertia` or the
/// unsteady fluid), None without inertia; refuses a missing density.
fn mass_per_length(scene: &Scene, unsteady: bool) -> Result<Option<f64>, SceneSetupError> {
    let sh = &scene.sheet;
    if !(scene.solver.inertia || unsteady) {
        return Ok(None);
    }
    let Some(rho) = sh.density else {
        return Err(SceneSetupError::MissingKey {
            origin: scene.origin.clone(),
            key: "sheet.density",
            why: if unsteady {
                "[fluid] model = \"unsteady\" moves the water with the sheet: it needs the sheet's density (rod inertia is switched on)"
            } else {
                "[solver] inertia = true needs the sheet's density"
            },
        });
    };
    Ok(Some(rho * sh.width * sh.thickness))
}

/// Rod inertia without the water's: the warning naming the missing added mass (the blade's
/// potential-flow added mass, [`BladeImpedance::potential_added_mass`], per the sheet's mass).
fn inertia_warning(scene: &Scene, unsteady: bool) -> Option<String> {
    if !scene.solver.inertia || unsteady || scene.fluid.model == FluidModel::None {
        return None;
    }
    let sh = &scene.sheet;
    let blade = BladeImpedance {
        fluid_density: scene.environment.fluid_density,
        viscosity: scene.environment.dynamic_viscosity(),
        width: sh.width,
        immersion: if scene.environment.medium == SceneMedium::OnWater {
            0.5
        } else {
            1.0
        },
    };
    let sheet_mass = sh.density.unwrap_or(f64::NAN) * sh.width * sh.thickness;
    Some(format!(
        "{}: [solver] inertia = true moves the sheet's mass but not the water's: the \
         added mass of the water (about {:.1} times the sheet's here) and its Stokes-layer \
         damping are missing; [fluid] model = \"unsteady\" includes them",
        scene.origin,
        blade.potential_added_mass() / sheet_mass
    ))
}

/// Refuses a fluid model the dynamics cannot run. `"none"` is the vacuum: it needs the rod's
/// inertia (a massless rod without a fluid has no dynamics: nothing sets its velocity) and a
/// submerged sheet (the interface terms of a floating one are the water's).
fn check_fluid_model(scene: &Scene) -> Result<(), SceneSetupError> {
    let refuse = |why| {
        Err(SceneSetupError::FluidModel {
            origin: scene.origin.clone(),
            model: scene.fluid.model.name().to_string(),
            why,
        })
    };
    match scene.fluid.model {
        FluidModel::None if !scene.solver.inertia => refuse(
            "(no fluid, a vacuum) needs [solver] inertia = true: a massless rod without a \
             fluid has no dynamics; choose \"rft\", \"sbt\", \"sbt-regularized\", \"stokeslet\" \
             or \"unsteady\" for a liquid",
        ),
        FluidModel::None if scene.environment.medium == SceneMedium::OnWater => refuse(
            "(no fluid, a vacuum) cannot float: [environment] medium = \"on-water\" needs a \
             fluid model",
        ),
        _ => Ok(()),
    }
}

/// IDA weighs each local error by 1 / (rtol |y| + atol): a relative tolerance below round-off
/// cannot be met and leaves the absolute one in charge (the run may still succeed).
fn rtol_warning(scene: &Scene) -> Option<String> {
    let round_off = 100.0 * f64::EPSILON;
    (scene.solver.rtol < round_off).then(|| {
        format!(
            "[solver] rtol = {:e} is below round-off ({round_off:.1e}): only atol = {:e} controls the error",
            scene.solver.rtol, scene.solver.atol
        )
    })
}

/// The time unit T of `[solver] periods`: 1/f, or for a constant field the relaxation time of
/// the lowest free-free bending mode xi_n L^4 / (EI 4.730^4); in a vacuum (no drag) that mode's
/// period 2 pi L^2 sqrt(rho A / EI) / 4.730^2 instead.
fn time_unit(
    scene: &Scene,
    sheet: &SheetParams,
    drag: &RftDrag,
    mass_per_length: Option<f64>,
) -> f64 {
    const FREE_FREE: f64 = 4.730;
    let ei = sheet.bending_stiffness();
    match (scene.field.kind.frequency(), mass_per_length) {
        (Some(frequency), _) => 1.0 / frequency,
        (None, Some(rho_a)) if drag.xi_n == 0.0 => {
            std::f64::consts::TAU * sheet.length.powi(2) * (rho_a / ei).sqrt() / FREE_FREE.powi(2)
        }
        (None, _) => drag.xi_n * sheet.length.powi(4) / (ei * FREE_FREE.powi(4)),
    }
}

/// The rod's ends: free, cantilever, or a frame (held or free) of span `frame_span`.
fn boundary(scene: &Scene, period: f64, mu: f64) -> Result<Boundary, SceneSetupError> {
    let length = scene.sheet.length;
    let stabilization_rate = 20.0 / period;
    let ends = match scene.boundary.kind {
        BoundaryKind::Free => return Ok(Boundary::Free),
        BoundaryKind::Cantilever => return Ok(Boundary::Cantilever { stabilization_rate }),
        BoundaryKind::Pinned => EndKind::Pinned,
        BoundaryKind::Clamped => EndKind::Clamped,
    };
    let span = scene.boundary.frame_span.unwrap_or(length);
    if !(span > 0.0 && span <= length) {
        return Err(SceneSetupError::Span {
            origin: scene.origin.clone(),
            span,
            length,
        });
    }
    Ok(match scene.boundary.frame {
        FrameMotion::Fixed => Boundary::FixedFrame {
            ends,
            span,
            stabilization_rate,
        },
        FrameMotion::Free => Boundary::FreeFrame {
            ends,
            span,
            stabilization_rate,
            resistance: free_frame_resistance(scene, span, mu)?,
        },
    })
}

/// The free frame's drag: a rigid slender body along x (RFT coefficients of a rod of the
/// frame's length and radius, times that length).
fn free_frame_resistance(scene: &Scene, span: f64, mu: f64) -> Result<[f64; 2], SceneSetupError> {
    let frame_length = scene.boundary.frame_length.unwrap_or(span);
    let frame_radius = scene
        .boundary
        .frame_radius
        .unwrap_or_else(|| RftDrag::ribbon_radius(scene.sheet.width));
    let fd = RftDrag::from_geometry(mu, frame_length, frame_radius).map_err(|source| {
        SceneSetupError::FrameDrag {
            origin: scene.origin.clone(),
            source,
        }
    })?;
    Ok(fd.rigid_rod_resistance(frame_length))
}

/// The nonlocal fluid of `[fluid] model` (slender-body theory, its regularized line, or
/// surface Stokeslets); None for the local models.
fn nonlocal_fluid(
    scene: &Scene,
    mu: f64,
    radius: f64,
    floating: bool,
    warnings: &mut Vec<String>,
) -> Result<Option<NonlocalFluid>, SceneSetupError> {
    let length = scene.sheet.length;
    let tolerance = scene
        .fluid
        .geometry_tolerance
        .unwrap_or(DEFAULT_GEOMETRY_TOLERANCE);
    Ok(match scene.fluid.model {
        FluidModel::Sbt => {
            let sb = SlenderBody {
                viscosity: mu,
                radius,
                panels_per_interval: 1,
            };
            if sbt_panels(length, radius) < 2 {
                return Err(SceneSetupError::Nonlocal {
                    origin: scene.origin.clone(),
                    key: "effective_radius",
                    message: format!(
                        "slender-body theory dissipates only with force panels at least {SBT_PANEL_RADII} \
                         radii long, and a wave needs at least 2 of them: L/a = {:.3} < {}; use \
                         model = \"stokeslet\" for this stubby sheet",
                        length / radius,
                        2.0 * SBT_PANEL_RADII
                    ),
                });
            }
            Some(NonlocalFluid::slender_body(
                sb,
                sbt_panels(length, radius),
                floating,
                tolerance,
            ))
        }
        FluidModel::SbtRegularized => {
            let line = RegularizedSlenderBody {
                viscosity: mu,
                radius,
                chords: 4,
            };
            Some(NonlocalFluid::regularized_line(
                line,
                regularized_line_panels(length, line.blob(), scene.solver.elements),
                floating,
                tolerance,
            ))
        }
        FluidModel::Stokeslet => Some(stokeslet_fluid(scene, mu, floating, tolerance, warnings)?),
        _ => None,
    })
}

/// Regularized Stokeslets on the sheet's surface: the `mesh` file or the `grid` rectangle.
fn stokeslet_fluid(
    scene: &Scene,
    mu: f64,
    floating: bool,
    tolerance: f64,
    warnings: &mut Vec<String>,
) -> Result<NonlocalFluid, SceneSetupError> {
    let (fl, sh, origin) = (&scene.fluid, &scene.sheet, &scene.origin);
    let nonlocal_err = |key: &'static str, message: String| SceneSetupError::Nonlocal {
        origin: origin.clone(),
        key,
        message,
    };
    let mesh = match &fl.mesh {
        Some(path) => {
            let full = resolve_mesh_path(origin, path);
            gmsh::read_msh22(&full).map_err(|e| nonlocal_err("mesh", e.to_string()))?
        }
        None => {
            let (a, b) = fl.grid.unwrap_or(DEFAULT_STOKESLET_GRID);
            let spacing = fl.grid_spacing.unwrap_or_default();
            SurfaceMesh::rectangle_spaced(sh.length, sh.width, a, b, spacing)
        }
    };
    let stations = station_count(&SurfaceGrid::from_mesh(&mesh), sh.length);
    let nodes = scene.solver.elements + 1;
    if nodes > stations {
        warnings.push(format!(
            "{origin}: {nodes} rod nodes but the Stokeslet surface has {stations} stations along \
             the length: {} velocity modes get local RFT drag instead of Stokeslets (README \
             \"Nonlocal fluids\"); use at most {} elements, or a finer grid",
            nodes - stations,
            stations - 1
        ));
    }
    let blob = match fl.blob {
        Some(eps) => BlobRule {
            ratio: eps / SurfaceGrid::from_mesh(&mesh).spacing(),
        },
        None => BlobRule::default(),
    };
    let key = if fl.mesh.is_some() { "mesh" } else { "grid" };
    NonlocalFluid::stokeslet(mesh, sh.length, mu, blob, floating, tolerance)
        .map_err(|e| nonlocal_err(key, e.to_string()))
}

/// The water's inertia and memory (`[fluid] model = "unsteady"`): memory kernels fitted to the
/// blade impedance over `[fluid] band` (default 0.5/T to 40/T), the normal one with the
/// finite-width correction of a travelling wave ([`travelling_wave_speed`]), with a warning when
/// the fit is worse than 2 % or the drive frequency lies outside the correction's table (10 % for the corrected normal kernel,
/// whose target no passive kernel follows exactly).
fn unsteady_fluid(
    scene: &Scene,
    mu: f64,
    sub_xi: RftDrag,
    period: f64,
    floating: bool,
    warnings: &mut Vec<String>,
) -> Result<UnsteadyFluid, SceneSetupError> {
    let blade = BladeImpedance {
        fluid_density: scene.environment.fluid_density,
        viscosity: mu,
        width: scene.sheet.width,
        immersion: if floating { 0.5 } else { 1.0 },
    };
    let waving = WavingBlade {
        blade,
        phase_speed: travelling_wave_speed(scene, period),
    };
    let (low, high) = match scene.fluid.band {
        Some((a, b)) => (a, b),
        None => (0.5 / period, 40.0 / period),
    };
    let (lo, hi) = (
        2.0 * std::f64::consts::PI * low,
        2.0 * std::f64::consts::PI * high,
    );
    check_unsteady_band(scene, &blade, low, high)?;
    warnings.extend(finite_width_warning(scene, &waving, period));
    let kernel_err = |source| SceneSetupError::Kernel {
        origin: scene.origin.clone(),
        source,
    };
    let section = surface_blade(scene, waving, floating, warnings)?;
    let normal_target = |w: f64| section.normal(w);
    let pressure_release_target = |w: f64| waving.normal(w);
    // The corrected target scales the damping alone, which no passive kernel follows exactly
    // (its damping and added mass are tied, Kramers-Kronig): fitted with the damping's relative
    // error weighed as the whole impedance's, and allowed 10 % of |Z| (Fig. 9 swimmer, measured:
    // damping within 3.3 % at the drive and its harmonics 2-4, added mass 7 % low at the drive).
    let (rows, allowed) = match waving.phase_speed {
        Some(_) => (FitRows::DampingRelative, 0.10),
        None => (FitRows::RelativeToMagnitude, 0.02),
    };
    let poles = PoleGrid {
        per_decade: scene.fluid.poles_per_decade,
        ..PoleGrid::default()
    };
    let normal = MemoryKernel::fit_on_poles(
        &pressure_release_target,
        (sub_xi.xi_n, blade.potential_added_mass()),
        (lo, hi),
        rows,
        poles,
    )
    .map_err(kernel_err)?;
    let normal = section.kernel(normal);
    let tangential = MemoryKernel::tangential_on_poles(&blade, sub_xi.xi_t, (lo, hi), poles)
        .map_err(kernel_err)?;
    let errors = [
        normal.max_relative_error(&normal_target, 200),
        tangential.max_relative_error(&|w| blade.tangential(w), 200),
    ];
    if errors[0] > allowed || errors[1] > 0.02 {
        warnings.push(format!(
            "{}: the unsteady fluid's memory kernel fits the blade impedance over \
             {low:.3e} to {high:.3e} Hz only to {:.1} % (normal) and {:.1} % (tangential)",
            scene.origin,
            100.0 * errors[0],
            100.0 * errors[1]
        ));
    }
    let plate = PlateFriction::new(
        tangential.drag,
        blade.fluid_density,
        mu / blade.fluid_density,
        scene.sheet.length,
        scene.sheet.width,
        if floating { 1.0 } else { 2.0 },
    );
    let (steady_drag, thinning_wavenumber) = match scene.fluid.steady_drag {
        SteadyDragSpec::Stokes => (None, None),
        SteadyDragSpec::BoundaryLayer => (Some(plate), None),
        SteadyDragSpec::WaveThinned => (Some(plate), Some(strain_wavenumber(scene))),
    };
    Ok(UnsteadyFluid {
        normal,
        tangential,
        trailing: trailing_edge(scene),
        leading_edge_suction: scene.fluid.leading_edge_suction,
        steady_drag,
        thinning_wavenumber,
    })
}

/// The floating section's normal law under `[fluid] surface` (pressure release when submerged:
/// no surface): the added mass times [`added_mass_factor`] at the drive's `kW`
/// ([`drive_kappa`]), with a warning when the rigid lid is asked for at a capillary number
/// `sigma k^3 / (rho omega^2)` below 10 (the lid is then not the surface's limit,
/// [`crate::physics::fluid::surface_lid`], "Which limit holds").
fn surface_blade(
    scene: &Scene,
    waving: WavingBlade,
    floating: bool,
    warnings: &mut Vec<String>,
) -> Result<SurfaceBlade, SceneSetupError> {
    let surface = if floating {
        scene.fluid.surface
    } else {
        SurfaceCondition::PressureRelease
    };
    let kappa = drive_kappa(scene);
    let factor = added_mass_factor(surface, kappa).map_err(|source| SceneSetupError::Surface {
        origin: scene.origin.clone(),
        surface: surface.name(),
        source,
    })?;
    let frequency = scene.field.kind.frequency();
    if let (SurfaceCondition::RigidLid, Some(kappa), Some(f)) = (surface, kappa, frequency) {
        let env = &scene.environment;
        let k = kappa / scene.sheet.width;
        let omega = 2.0 * std::f64::consts::PI * f;
        let capillary = capillary_number(env.surface_tension, env.fluid_density, k, omega);
        if capillary < 10.0 {
            warnings.push(format!(
                "{}: [fluid] surface = \"rigid-lid\" at a capillary number sigma k^3 / \
                 (rho omega^2) = {capillary:.3}: the surface is not stiff at the sheet's wave \
                 (the lid needs >> 1; \"pressure-release\" is the limit below 1)",
                scene.origin
            ));
        }
    }
    Ok(SurfaceBlade { waving, factor })
}

/// `kW = 2 pi W / wavelength` of the sheet's travelling wave (the finite-width law's
/// `omega W / c` at the drive, `c = wavelength / T`); `None` without one
/// ([`crate::scene::fluid::drives_travelling_wave`]).
pub fn drive_kappa(scene: &Scene) -> Option<f64> {
    match scene.magnetization.profile {
        MagnetizationProfile::Sinusoidal { wavelength }
            if crate::scene::fluid::drives_travelling_wave(scene) =>
        {
            Some(2.0 * std::f64::consts::PI * scene.sheet.width / wavelength)
        }
        _ => None,
    }
}

/// The wave-thinned drag's strain wavenumber kappa = k + 2 / W (`physics::fluid::wave_thinning`):
/// k = 2 pi / wavelength of the programmed magnetization, or of one wavelength along the sheet
/// for a uniform one (its first bending wave's scale).
fn strain_wavenumber(scene: &Scene) -> f64 {
    let wavelength = match scene.magnetization.profile {
        MagnetizationProfile::Sinusoidal { wavelength } => wavelength,
        MagnetizationProfile::Uniform => scene.sheet.length,
    };
    2.0 * std::f64::consts::PI / wavelength + 2.0 / scene.sheet.width
}

/// The phase speed `c = wavelength / T` of the sheet's travelling bending wave, from the
/// programmed magnetization wavelength: a rotating field turns a sinusoidal magnetization into a
/// wave travelling at one wavelength per field period. `None` (Sader's strip, `C = 1`) without
/// a travelling wave: an oscillating field (the cantilever's standing response), a uniform
/// magnetization, or `[fluid] finite_width = false`.
fn travelling_wave_speed(scene: &Scene, period: f64) -> Option<f64> {
    match scene.magnetization.profile {
        MagnetizationProfile::Sinusoidal { wavelength }
            if crate::scene::fluid::drives_travelling_wave(scene) && scene.fluid.finite_width =>
        {
            Some(wavelength / period)
        }
        _ => None,
    }
}

/// A warning when the drive frequency's `(kW, Re_w)` lies outside the finite-width table (the
/// correction is then extrapolated; [`CorrectionTable::ratios`]).
fn finite_width_warning(scene: &Scene, waving: &WavingBlade, period: f64) -> Option<String> {
    waving.phase_speed?;
    let omega = 2.0 * std::f64::consts::PI / period;
    let (kappa, re_w) = (waving.kappa(omega), waving.blade.reynolds(omega));
    let table = CorrectionTable::shipped();
    (!table.contains(kappa, re_w)).then(|| {
        format!(
            "{}: [fluid] finite_width: at the drive frequency kW = {kappa:.3} and Re_w = \
             {re_w:.3e} lie outside the 3-D table (kW {} to {}, Re_w {} to {}): the damping \
             correction is extrapolated there",
            scene.origin,
            table.kappas[0],
            table.kappas[table.kappas.len() - 1],
            table.reynolds[0],
            table.reynolds[table.reynolds.len() - 1]
        )
    })
}

/// Widest band of the unsteady fluid's memory kernel, high / low: the fit takes three poles and
/// eight samples per decade into a dense least-squares problem, and the default band spans
/// 80 (f/2 to 40 f); ten thousand is four decades beyond any drive the rod resolves.
const MAX_BAND_RATIO: f64 = 1e4;
/// Frequency Reynolds numbers rho w W^2 / (4 mu) the blade function is evaluated at: Sader's
/// rational fit holds over 1e-6 to 1e4 and is held at its ends beyond; past this range its Bessel
/// functions of sqrt(Re_w) under- or overflow, so the water's density, viscosity, the width or the
/// band are far outside any liquid and sheet.
const REYNOLDS_RANGE: (f64, f64) = (1e-12, 1e12);

/// Refuses, naming the key, a memory-kernel band [low, high] (Hz) that is empty, not finite or
/// wider than [`MAX_BAND_RATIO`], and water properties that put the band's frequency Reynolds
/// numbers outside [`REYNOLDS_RANGE`].
fn check_unsteady_band(
    scene: &Scene,
    blade: &BladeImpedance,
    low: f64,
    high: f64,
) -> Result<(), SceneSetupError> {
    let (band_key, band_value) = match scene.fluid.band {
        Some(_) => ("fluid.band", format!("[{low:.3e} Hz, {high:.3e} Hz]")),
        None => (
            "field.frequency",
            format!("{:.3e} Hz (the default band f/2 to 40 f)", 2.0 * low),
        ),
    };
    let refuse = |key, value: String, why: String| SceneSetupError::Unsteady {
        origin: scene.origin.clone(),
        key,
        value,
        why,
    };
    if !(low > 0.0 && high > low && high.is_finite()) {
        return Err(refuse(
            band_key,
            band_value,
            "the memory kernel's band needs 0 < low < high, both finite".into(),
        ));
    }
    if high / low > MAX_BAND_RATIO {
        return Err(refuse(
            band_key,
            band_value,
            format!(
                "the band spans a factor {:.1e}, more than {MAX_BAND_RATIO:e}",
                high / low
            ),
        ));
    }
    let tau = 2.0 * std::f64::consts::PI;
    let re = [blade.reynolds(tau * low), blade.reynolds(tau * high)];
    let (lo, hi) = REYNOLDS_RANGE;
    // Every load the kernels fit, at both band ends, must be a finite non-zero number (the
    // skin friction grows as sqrt(rho mu) = rho sqrt(nu), the added mass as rho W^2).
    let re_in_range = re.iter().all(|r| (lo..=hi).contains(r));
    // (Sader's function is evaluated only inside the range: at Re_w = 0 it has no value.)
    let loads_finite = re_in_range
        && [tau * low, tau * high].iter().all(|&w| {
            [
                blade.normal(w).norm(),
                blade.tangential(w).norm(),
                w * blade.potential_added_mass(),
            ]
            .iter()
            .all(|z| z.is_finite() && z.recip().is_finite())
        });
    if !loads_finite {
        return Err(refuse(
            "environment.fluid_density, environment.viscosity, sheet.width",
            format!(
                "{:.3e} kg/m^3, {:.3e} m^2/s, {:.3e} m",
                blade.fluid_density,
                blade.viscosity / blade.fluid_density,
                blade.width
            ),
            format!(
                "over the band {low:.3e} to {high:.3e} Hz the frequency Reynolds number \
                 rho w W^2 / (4 mu) runs {:.1e} to {:.1e} (the blade impedance is computed over \
                 {lo:e} to {hi:e}){}",
                re[0],
                re[1],
                if re_in_range {
                    ", but the water's load per length there is not a finite non-zero number"
                } else {
                    ""
                }
            ),
        ));
    }
    Ok(())
}

/// The trailing edge of the unsteady fluid's wake: as given, or for `"auto"` the s = 0 end when
/// a clockwise field drives a non-cantilever sheet, the s = L end otherwise.
fn trailing_edge(scene: &Scene) -> TrailingEdge {
    match (scene.fluid.trailing_edge, scene.field.kind) {
        (TrailingEdgeSpec::Start, _) => TrailingEdge::Start,
        (TrailingEdgeSpec::End, _) => TrailingEdge::End,
        (
            TrailingEdgeSpec::Auto,
            FieldKind::Rotating {
                sense: Sense::Cw, ..
            },
        ) if scene.boundary.kind != BoundaryKind::Cantilever => TrailingEdge::Start,
        (TrailingEdgeSpec::Auto, _) => TrailingEdge::End,
    }
}

/// Default `[fluid] geometry_tolerance` (fraction of L): chosen from the tolerance study in
/// `tests/validation/fluid_dynamics.rs` (swim-speed error against the every-residual rebuild).
pub const DEFAULT_GEOMETRY_TOLERANCE: f64 = 0.01;

/// Default Stokeslet grid (cells along the length, across the width).
pub const DEFAULT_STOKESLET_GRID: (usize, usize) = (48, 12);

/// A relative mesh path is taken relative to the scene file's directory (then the working
/// directory, if the file is not there).
fn resolve_mesh_path(origin: &str, path: &std::path::Path) -> std::path::PathBuf {
    if path.is_absolute() {
        return path.to_path_buf();
    }
    let beside = std::path::Path::new(origin)
        .parent()
        .map(|d| d.join(path))
        .filter(|p| p.exists());
    beside.unwrap_or_else(|| path.to_path_buf())
}

/// Force panels of slender-body theory: as many as fit with each at least
/// [`SBT_PANEL_RADII`] radii long (at least 1).
pub fn sbt_panels(length: f64, radius: f64) -> usize {
    ((length / (SBT_PANEL_RADII * radius)).floor() as usize).max(1)
}

/// Distinct arc-length stations (point positions along x, to 1e-9 L) of a reference surface.
fn station_count(grid: &SurfaceGrid, length: f64) -> usize {
    let mut x: Vec<f64> = grid.points.iter().map(|p| p[0]).collect();
    x.sort_by(f64::total_cmp);
    x.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * length);
    x.len()
}

/// Force panels of the regularized line: one per rod element, but none shorter than a quarter
/// of the blob (shorter panels make the smooth kernel ill-conditioned, `tests/validation/fluid_sbt_swimmer.rs`),
/// and at least 2.
pub fn regularized_line_panels(length: f64, blob: f64, elements: usize) -> usize {
    let fit = (4.0 * length / blob).floor() as usize;
    elements.min(fit).max(2)
}

/// Minimum SBT panel length in radii (dissipativity study in `tests/validation/fluid_dynamics.rs`).
pub const SBT_PANEL_RADII: f64 = 3.0;

/// The driver's integrator for the scene's `[solver] method`.
fn integration_method(choice: TimeIntegrator) -> IntegrationMethod {
    match choice {
        TimeIntegrator::Bdf => IntegrationMethod::Bdf,
        TimeIntegrator::Radau5 => IntegrationMethod::Radau5,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(extra: &str) -> Scene {
        scene_with_fluid("rft", extra)
    }

    fn scene_with_fluid(model: &str, extra: &str) -> Scene {
        let text = format!(
            "[sheet]\nlength = \"2.2 mm\"\nwidth = \"2.1 mm\"\nthickness = \"0.03 mm\"\n\
             youngs_modulus = \"0.165 MPa\"\n[magnetization]\nmagnitude = \"45 kA/m\"\n\
             [field]\nkind = \"rotating\"\nmagnitude = \"9 mT\"\nfrequency = \"40 Hz\"\n\
             [environment]\nmedium = \"submerged\"\nviscosity = \"1 cSt\"\n[fluid]\nmodel = \"{model}\"\n{extra}"
        );
        let table: toml::Table = text.parse().unwrap();
        Scene::from_table(table, text, "t.toml").unwrap()
    }

    #[test]
    fn relative_tolerance_below_round_off_is_a_warning() {
        let (_, warnings) = setup_from_scene(&scene("[solver]\nrtol = 1e-30\n")).unwrap();
        assert!(
            warnings
                .iter()
                .any(|w| w.contains("rtol = 1e-30") && w.contains("round-off")),
            "{warnings:?}"
        );
        let (_, warnings) = setup_from_scene(&scene("[solver]\nrtol = 1e-8\n")).unwrap();
        assert!(
            !warnings.iter().any(|w| w.contains("round-off")),
            "{warnings:?}"
        );
    }

    #[test]
    fn inertia_without_density_names_the_key() {
        let err = setup_from_scene(&scene("[solver]\ninertia = true\n"))
            .err()
            .expect("must fail");
        let msg = err.to_string();
        assert!(
            msg.contains("t.toml") && msg.contains("sheet.density"),
            "{msg}"
        );
    }

    #[test]
    fn free_frame_drag_is_rft_of_the_frame_rod() {
        let (setup, _) = setup_from_scene(&scene(
            "[boundary]\nkind = \"clamped\"\nframe_span = \"2.1 mm\"\nframe = \"free\"\n\
             frame_length = \"2.2 mm\"\nframe_radius = \"0.1 mm\"\n[solver]\nlarge_deflection = true\n",
        ))
        .unwrap();
        let Boundary::FreeFrame { resistance, .. } = setup.boundary else {
            panic!("free frame expected");
        };
        let rod = RftDrag::from_geometry(1e-3, 2.2e-3, 1e-4).unwrap();
        assert!((resistance[0] / (rod.xi_t * 2.2e-3) - 1.0).abs() < 1e-12);
        assert!((resistance[1] / (rod.xi_n * 2.2e-3) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn regularized_line_panels_keep_a_quarter_blob() {
        // the under-water sheet: a = W/4 = 0.525 mm, eps = a e^(1/2) = 0.866 mm, L = 2.2 mm:
        // 4 L / eps = 10.2, so 10 panels of 0.22 mm >= eps/4 = 0.216 mm at 64 elements
        let eps = 0.525e-3 * 0.5f64.exp();
        assert_eq!(regularized_line_panels(2.2e-3, eps, 64), 10);
        assert!(2.2e-3 / 10.0 >= eps / 4.0);
        assert_eq!(regularized_line_panels(2.2e-3, eps, 8), 8);
        assert_eq!(regularized_line_panels(2.2e-3, 1.0, 8), 2);
        let (setup, _) = setup_from_scene(&scene_with_fluid("sbt-regularized", "")).unwrap();
        assert!(setup.nonlocal.is_some());
    }

    #[test]
    fn more_rod_nodes_than_stokeslet_stations_is_a_warning() {
        let warn = |elements: usize| {
            let extra = format!("grid = \"24x6\"\n[solver]\nelements = {elements}\n");
            let (_, w) = setup_from_scene(&scene_with_fluid("stokeslet", &extra)).unwrap();
            w.into_iter().find(|w| w.contains("stations"))
        };
        assert_eq!(warn(23), None);
        let w = warn(32).expect("33 nodes on 24 stations must warn");
        assert!(
            w.contains("33 rod nodes")
                && w.contains("24 stations")
                && w.contains("9 velocity modes")
                && w.contains("at most 23"),
            "{w}"
        );
    }
}

#[cfg(test)]
mod finite_width_tests {
    use super::*;
    use std::f64::consts::PI;

    fn scene(field: &str, fluid_extra: &str) -> Scene {
        let text = format!(
            "[sheet]\nlength = \"1.85 mm\"\nwidth = \"0.85 mm\"\nthickness = \"0.038 mm\"\n\
             youngs_modulus = \"0.165 MPa\"\ndensity = \"1876 kg/m^3\"\n[magnetization]\n\
             magnitude = \"45 kA/m\"\n[field]\n{field}\n[environment]\nmedium = \"on-water\"\n\
             viscosity = \"1 cSt\"\n[fluid]\nmodel = \"unsteady\"\n{fluid_extra}"
        );
        let table: toml::Table = text.parse().unwrap();
        Scene::from_table(table, text, "t.toml").unwrap()
    }

    const ROTATING: &str = "kind = \"rotating\"\nmagnitude = \"10 mT\"\nfrequency = \"40 Hz\"";
    const OSCILLATING: &str =
        "kind = \"oscillating\"\nmagnitude = \"1 mT\"\nangle = \"90 deg\"\nfrequency = \"40 Hz\"";

    /// A rotating field over the sinusoidal magnetization makes a wave travelling one
    /// wavelength (here the length, 1.85 mm) per period: c = 1.85 mm x 40 Hz; an oscillating
    /// field or `finite_width = false` gives none, and then the normal kernel is fitted to
    /// Sader's strip itself (C = 1): its impedance equals the strip-law kernel's exactly.
    #[test]
    fn travelling_wave_only_under_a_rotating_field() {
        let period = 1.0 / 40.0;
        let c = travelling_wave_speed(&scene(ROTATING, ""), period).unwrap();
        assert!((c - 1.85e-3 * 40.0).abs() < 1e-15);
        assert_eq!(travelling_wave_speed(&scene(OSCILLATING, ""), period), None);
        let off = scene(ROTATING, "finite_width = false");
        assert_eq!(travelling_wave_speed(&off, period), None);
        let strip_fit = |s: &Scene| {
            let (setup, _) = setup_from_scene(s).unwrap();
            setup.unsteady.unwrap().normal
        };
        let blade = BladeImpedance {
            fluid_density: 1000.0,
            viscosity: 1e-3,
            width: 0.85e-3,
            immersion: 0.5,
        };
        let (lo, hi) = (2.0 * PI * 20.0, 2.0 * PI * 1600.0);
        let reference = MemoryKernel::normal(&blade, strip_fit(&off).drag, lo, hi).unwrap();
        assert_eq!(strip_fit(&off), reference);
        assert_eq!(strip_fit(&scene(OSCILLATING, "")), reference);
        // with the wave, the kernel's damping at the drive is the table's fraction of the strip's
        let corrected = strip_fit(&scene(ROTATING, ""));
        let w = 2.0 * PI * 40.0;
        let (d, _) = CorrectionTable::shipped().ratios(w * 0.85e-3 / c, blade.reynolds(w));
        let ratio = corrected.impedance(w).re / reference.impedance(w).re;
        // the corrected kernel follows its damping to 3.3 % at the drive (measured)
        assert!((ratio / d - 1.0).abs() < 0.05, "{ratio} vs {d}");
    }
}

#[cfg(test)]
mod steady_drag_tests {
    use super::*;
    use std::f64::consts::PI;

    fn scene(steady_drag: &str) -> Scene {
        let text = format!(
            "[sheet]\nlength = \"1.85 mm\"\nwidth = \"0.85 mm\"\nthickness = \"0.038 mm\"\n\
             youngs_modulus = \"0.165 MPa\"\ndensity = \"1876 kg/m^3\"\n[magnetization]\n\
             magnitude = \"45 kA/m\"\n[field]\nkind = \"rotating\"\nmagnitude = \"10 mT\"\n\
             frequency = \"40 Hz\"\n[environment]\nmedium = \"on-water\"\n\
             viscosity = \"1 cSt\"\n[fluid]\nmodel = \"unsteady\"\nsteady_drag = \"{steady_drag}\""
        );
        let table: toml::Table = text.parse().unwrap();
        Scene::from_table(table, text, "t.toml").unwrap()
    }

    /// `steady_drag = "wave-thinned"` keeps the flat plate's law and adds the strain wavenumber
    /// k + 2 / W (the magnetization's wavelength, here the default one sheet length); the other
    /// two choices have no thinning.
    #[test]
    fn wave_thinned_drag_has_the_strain_wavenumber_of_the_wave_and_the_width() {
        let fluid = |name: &str| setup_from_scene(&scene(name)).unwrap().0.unsteady.unwrap();
        let (plate, thinned) = (fluid("boundary-layer"), fluid("wave-thinned"));
        assert_eq!(plate.steady_drag, thinned.steady_drag);
        assert_eq!(plate.thinning_wavenumber, None);
        let kappa = thinned.thinning_wavenumber.unwrap();
        let expected = 2.0 * PI / 1.85e-3 + 2.0 / 0.85e-3;
        assert!((kappa / expected - 1.0).abs() < 1e-12, "{kappa} {expected}");
        let stokes = fluid("stokes");
        assert_eq!(
            (stokes.steady_drag, stokes.thinning_wavenumber),
            (None, None)
        );
    }
}

#[cfg(test)]
mod surface_tests {
    use super::*;
    use crate::physics::fluid::surface_lid::rigid_lid_ratio;
    use std::f64::consts::PI;

    /// The floating Fig. 9 swimmer (1.85 x 0.85 mm, one wavelength along it, 10 mT at
    /// `frequency`) with the unsteady fluid and `extra` in `[fluid]`; `medium` on-water or
    /// submerged.
    fn scene_text(medium: &str, frequency: &str, extra: &str) -> String {
        format!(
            "[sheet]\nlength = \"1.85 mm\"\nwidth = \"0.85 mm\"\nthickness = \"0.038 mm\"\n\
             youngs_modulus = \"0.165 MPa\"\ndensity = \"1876 kg/m^3\"\n[magnetization]\n\
             profile = \"sinusoidal\"\nmagnitude = \"45 kA/m\"\n[field]\nkind = \"rotating\"\n\
             magnitude = \"10 mT\"\nfrequency = \"{frequency}\"\n[environment]\n\
             medium = \"{medium}\"\nviscosity = \"1 cSt\"\n[fluid]\n{extra}"
        )
    }

    fn scene(text: String) -> Result<Scene, crate::scene::SceneError> {
        let table: toml::Table = text.parse().unwrap();
        Scene::from_table(table, text, "t.toml")
    }

    fn normal_kernel(s: &Scene) -> (MemoryKernel, Vec<String>) {
        let (setup, warnings) = setup_from_scene(s).unwrap();
        (setup.unsteady.unwrap().normal, warnings)
    }

    /// The rigid lid multiplies the strip's floating added mass (pi/8) rho W^2 by
    /// R(kW = 2 pi 0.85 / 1.85) and adds the same mass to the kernel's target, so the fitted
    /// Maxwell elements (the damping) are the pressure-release kernel's exactly; at 40 Hz the
    /// capillary number is 44.7 (no warning), at 400 Hz 0.447 (a warning).
    #[test]
    fn rigid_lid_scales_the_added_mass_and_keeps_the_damping() {
        let model = "model = \"unsteady\"\n";
        let lid = format!("{model}surface = \"rigid-lid\"\n");
        let (pr, _) = normal_kernel(&scene(scene_text("on-water", "40 Hz", model)).unwrap());
        let (rl, warnings) = normal_kernel(&scene(scene_text("on-water", "40 Hz", &lid)).unwrap());
        let kappa = 2.0 * PI * 0.85 / 1.85;
        let strip = PI / 8.0 * 1000.0 * 0.85e-3f64.powi(2);
        assert!((pr.added_mass / strip - 1.0).abs() < 1e-12);
        let r = rigid_lid_ratio(kappa).unwrap();
        assert!((rl.added_mass / (r * strip) - 1.0).abs() < 1e-12, "{r}");
        assert_eq!((&pr.rates, &pr.weights), (&rl.rates, &rl.weights));
        assert!(
            !warnings.iter().any(|w| w.contains("capillary")),
            "{warnings:?}"
        );
        let fast = scene(scene_text("on-water", "400 Hz", &lid)).unwrap();
        let (_, warnings) = normal_kernel(&fast);
        assert!(
            warnings
                .iter()
                .any(|w| w.contains("capillary number") && w.contains("0.447")),
            "{warnings:?}"
        );
    }

    /// `surface = "rigid-lid"` where no lid applies is refused naming the key: a submerged
    /// sheet, a model other than "unsteady", a sheet without a travelling wave.
    #[test]
    fn rigid_lid_is_refused_where_it_cannot_apply() {
        let lid = "surface = \"rigid-lid\"\n";
        let refused = |text: String, why: &str| {
            let msg = scene(text).expect_err("must fail").to_string();
            assert!(msg.contains("fluid.surface") && msg.contains(why), "{msg}");
        };
        let unsteady = format!("model = \"unsteady\"\n{lid}");
        refused(scene_text("submerged", "40 Hz", &unsteady), "floating");
        refused(
            scene_text("on-water", "40 Hz", &format!("model = \"rft\"\n{lid}")),
            "unsteady",
        );
        let uniform = scene_text("on-water", "40 Hz", &unsteady)
            .replace("profile = \"sinusoidal\"", "profile = \"uniform\"");
        refused(uniform, "travelling wave");
        // the default is accepted anywhere (and listed as unused off the water)
        let sub = scene(scene_text(
            "submerged",
            "40 Hz",
            "model = \"unsteady\"\nsurface = \"pressure-release\"\n",
        ));
        assert!(sub
            .unwrap()
            .ignored_keys
            .contains(&"fluid.surface".to_string()));
    }
}
