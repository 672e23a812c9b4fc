//! Scene files (TOML) -> a typed, validated [`Scene`] in SI units (DESIGN.md section 5).
//!
//! Every quantity may carry a unit as a string ("4.59 mm", "9 mT", "1 cSt") or be a plain SI
//! number ([`units::parse_quantity`]). Parsing is strict: an unknown section or key, a missing
//! required key, a wrong unit, a wrong type or an unphysical value (negative length, zero modulus,
//! NaN, ...) is a [`SceneError`] naming the key and the file. Keys that the chosen physics does
//! not use (surface tension under water, a frame span on a free sheet, ...) are accepted and
//! listed in [`Scene::ignored_keys`].
//!
//! Required keys: `sheet.length`, `sheet.width`, `sheet.thickness`, `sheet.youngs_modulus`,
//! `magnetization.magnitude`, `field.kind`, `field.magnitude` (and `field.frequency` for a
//! rotating field). Everything else has a default (water at room temperature, seed-linear
//! meniscus, wavelength = length, sense ccw, free boundary, no fluid, solver settings giving
//! about 1e-6 relative accuracy).
pub mod mill;
pub mod overrides;
pub mod path;
pub mod units;

use std::path::{Path, PathBuf};

use serde_json::json;

use crate::mesh::GridSpacing;
use crate::names::Named;
use toml::{Table, Value};

pub use units::{parse_quantity, Dimension, UnitError};

/// A scene: the sheet, its magnetization, the field program, the environment, the boundary, the
/// fluid model, solver and output settings, all in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// File path or `"<builtin default>"`.
    pub origin: String,
    /// The scene text as read (kept for provenance).
    pub text: String,
    pub sheet: Sheet,
    pub magnetization: Magnetization,
    pub field: FieldSpec,
    pub environment: Environment,
    pub boundary: BoundarySpec,
    pub fluid: FluidSpec,
    pub solver: SolverSpec,
    pub output: OutputSpec,
    /// Dotted keys present in the file that the chosen physics does not use.
    pub ignored_keys: Vec<String>,
}

/// The elastomer sheet (length along x, width along y, thickness along z).
#[derive(Debug, Clone, PartialEq)]
pub struct Sheet {
    /// L, m.
    pub length: f64,
    /// W, m.
    pub width: f64,
    /// T, m.
    pub thickness: f64,
    /// E, Pa.
    pub youngs_modulus: f64,
    /// kg/m^3 (only needed with inertia).
    pub density: Option<f64>,
}

impl Sheet {
    /// Cross-section A = W T, m^2.
    pub fn area(&self) -> f64 {
        self.width * self.thickness
    }
    /// Bending stiffness EI = E W T^3 / 12, N m^2 (seed Eq. 14).
    pub fn bending_stiffness(&self) -> f64 {
        self.youngs_modulus * self.width * self.thickness.powi(3) / 12.0
    }
}

/// Magnetization profile in the material frame (seed Eq. 1).
#[derive(Debug, Clone, PartialEq)]
pub struct Magnetization {
    pub profile: MagnetizationProfile,
    /// M, A/m.
    pub magnitude: f64,
}

/// The angle of the magnetization relative to the tangent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MagnetizationProfile {
    /// Angle 2 pi s / wavelength from the tangent (seed Eq. 1).
    Sinusoidal { wavelength: f64 },
    /// Along the tangent everywhere.
    Uniform,
}

/// Applied uniform field.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldSpec {
    pub kind: FieldKind,
    /// |B_a|, T.
    pub magnitude: f64,
    /// Constant steering field along +x, T (seed 3.1.5).
    pub steering: f64,
    /// Statics: number of field directions evenly spaced over one turn (starting at the
    /// constant field's angle, or 0 for a rotating field, turning with its sense).
    pub angles: usize,
    /// Linear ramp-up time of the actuation field, s.
    pub ramp: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FieldKind {
    /// Fixed direction, rad from +x towards +z.
    Constant { angle: f64 },
    /// Rotating at `frequency` Hz in the given sense.
    Rotating { frequency: f64, sense: Sense },
    /// Fixed direction `angle` (rad from +x towards +z), magnitude B0 sin(2 pi f t).
    Oscillating { angle: f64, frequency: f64 },
}

impl FieldKind {
    /// The field's frequency, Hz (None for a constant field).
    pub fn frequency(&self) -> Option<f64> {
        match *self {
            FieldKind::Constant { .. } => None,
            FieldKind::Rotating { frequency, .. } | FieldKind::Oscillating { frequency, .. } => {
                Some(frequency)
            }
        }
    }
}

/// Rotation sense: ccw turns from +x towards +z.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sense {
    Ccw,
    Cw,
}

crate::named_enum!(Sense {
    Ccw => "ccw",
    Cw => "cw",
});

impl Sense {
    /// +1 for ccw, -1 for cw.
    pub fn sign(self) -> f64 {
        match self {
            Sense::Ccw => 1.0,
            Sense::Cw => -1.0,
        }
    }
}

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

#[derive(Debug, Clone, PartialEq)]
pub struct BoundarySpec {
    pub kind: BoundaryKind,
    /// Distance between the frame's attachment points, m (pinned/clamped). Default: length.
    pub frame_span: Option<f64>,
    pub frame: FrameMotion,
    /// Free frame: length of the rigid slender body that models the frame's drag, m (default:
    /// the span).
    pub frame_length: Option<f64>,
    /// Free frame: its effective radius, m (default: a quarter of the sheet width, as the sheet).
    pub frame_radius: Option<f64>,
    /// Free sheets only: how the rigid rotation is fixed (an addition to the contract).
    pub orientation: Orientation,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoundaryKind {
    Free,
    Pinned,
    Clamped,
    /// Clamped at s = 0 along +x, free at s = L (no frame).
    Cantilever,
}

crate::named_enum!(BoundaryKind {
    Free => "free",
    Pinned => "pinned",
    Clamped => "clamped",
    Cantilever => "cantilever",
});

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameMotion {
    /// Held still (report thrust).
    Fixed,
    /// Free to swim.
    Free,
}

crate::named_enum!(FrameMotion {
    Fixed => "fixed",
    Free => "free",
});

/// How a free sheet's rigid rotation is chosen in statics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Orientation {
    /// The sheet turns until the net torque vanishes (the stable root nearest the previous
    /// direction). Default.
    TorqueBalance,
    /// The mean slope is held at zero, int w (s - L/2) ds = 0 (the seed's "perfect alignment");
    /// the holding couple is reported.
    Held,
}

crate::named_enum!(Orientation {
    TorqueBalance => "torque-balance",
    Held => "held",
});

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
    /// fraction of the length (dimensionless; default in `dynamics::scene_setup`).
    pub geometry_tolerance: Option<f64>,
    /// Unsteady fluid: the end that sheds the fluid momentum.
    pub trailing_edge: TrailingEdgeSpec,
    /// Unsteady fluid: the frequency band (Hz) its memory kernel is fitted over (default: from
    /// the field frequency f, f/2 to 40 f).
    pub band: Option<(f64, f64)>,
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

crate::named_enum!(FluidModel {
    None => "none",
    Rft => "rft",
    Sbt => "sbt",
    SbtRegularized => "sbt-regularized",
    Stokeslet => "stokeslet",
    Unsteady => "unsteady",
});

#[derive(Debug, Clone, PartialEq)]
pub struct SolverSpec {
    /// Number of elements along the sheet (nodes = elements + 1).
    pub elements: usize,
    pub rtol: f64,
    pub atol: f64,
    pub periods: f64,
    pub frames_per_period: usize,
    pub statics_method: StaticsMethod,
    /// Seed Algorithm 1 step size N (default: from the stability bound).
    pub step_size: Option<f64>,
    /// Seed Algorithm 1 tolerance e on the change of w between iterations, relative to the
    /// largest |w| (also Newton's tolerance).
    pub tolerance: f64,
    /// Geometrically exact statics (theta(s) unknowns).
    pub large_deflection: bool,
    pub inertia: bool,
    /// Highest BDF order IDA may use (`[solver] max_order`, 1..=5); None: the default of
    /// [`crate::dynamics::integrate::default_max_order`] (2 with rod inertia, 5 without).
    pub max_order: Option<usize>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StaticsMethod {
    Newton,
    SeedRelaxation,
}

crate::named_enum!(StaticsMethod {
    Newton => "newton",
    SeedRelaxation => "seed-relaxation",
});

#[derive(Debug, Clone, PartialEq, Default)]
pub struct OutputSpec {
    pub file: Option<PathBuf>,
}

/// A scene that cannot be used. Every variant names the file (origin) and, where there is one,
/// the dotted key.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("{file}: cannot read the scene file")]
    Io {
        file: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}: not valid TOML: {message}")]
    Syntax { file: String, message: String },
    #[error("{file}: unknown key `{key}`")]
    UnknownKey { file: String, key: String },
    #[error("{file}: missing required key `{key}`")]
    MissingKey { file: String, key: String },
    #[error("{file}: key `{key}`: {source}")]
    BadUnit {
        file: String,
        key: String,
        #[source]
        source: UnitError,
    },
    #[error("{file}: key `{key}`: expected {expected}")]
    WrongType {
        file: String,
        key: String,
        expected: &'static str,
    },
    #[error("{file}: key `{key}` = {value}: {reason}")]
    BadValue {
        file: String,
        key: String,
        value: String,
        reason: String,
    },
}

const KNOWN: &[(&str, &[&str])] = &[
    (
        "sheet",
        &["length", "width", "thickness", "youngs_modulus", "density"],
    ),
    ("magnetization", &["profile", "magnitude", "wavelength"]),
    (
        "field",
        &[
            "kind",
            "magnitude",
            "angle",
            "frequency",
            "sense",
            "steering",
            "angles",
            "ramp",
        ],
    ),
    (
        "environment",
        &[
            "medium",
            "viscosity",
            "fluid_density",
            "surface_tension",
            "gravity",
            "meniscus",
        ],
    ),
    (
        "boundary",
        &[
            "kind",
            "frame_span",
            "frame",
            "frame_length",
            "frame_radius",
            "orientation",
        ],
    ),
    (
        "fluid",
        &[
            "model",
            "drag_normal",
            "drag_tangential",
            "effective_radius",
            "grid",
            "grid_spacing",
            "mesh",
            "blob",
            "geometry_tolerance",
        ],
    ),
    (
        "solver",
        &[
            "elements",
            "rtol",
            "atol",
            "periods",
            "frames_per_period",
            "statics_method",
            "step_size",
            "tolerance",
            "large_deflection",
            "inertia",
            "max_order",
        ],
    ),
    ("output", &["file"]),
];

/// Sections read only by one experiment command ([`path`]: `magsheet track`, [`mill`]:
/// `magsheet mill`); the other commands ignore them.
const EXPERIMENT_SECTIONS: &[&str] = &["path", "mill"];

/// Reads typed values out of the table, with the file name for errors.
struct Reader<'a> {
    table: &'a Table,
    file: &'a str,
}

/// Positivity requirement for a quantity.
#[derive(Clone, Copy)]
enum Bound {
    Positive,
    NonNegative,
    Any,
}

impl Reader<'_> {
    fn get(&self, key: &str) -> Option<&Value> {
        let (sec, name) = key.split_once('.').expect("dotted key");
        self.table.get(sec)?.as_table()?.get(name)
    }

    fn has(&self, key: &str) -> bool {
        self.get(key).is_some()
    }

    fn bad(
        &self,
        key: &str,
        value: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> SceneError {
        SceneError::BadValue {
            file: self.file.into(),
            key: key.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }

    fn missing(&self, key: &str) -> SceneError {
        SceneError::MissingKey {
            file: self.file.into(),
            key: key.into(),
        }
    }

    fn wrong(&self, key: &str, expected: &'static str) -> SceneError {
        SceneError::WrongType {
            file: self.file.into(),
            key: key.into(),
            expected,
        }
    }

    fn quantity(&self, key: &str, dim: Dimension, bound: Bound) -> Result<Option<f64>, SceneError> {
        let Some(v) = self.get(key) else {
            return Ok(None);
        };
        let x = match v {
            Value::Integer(i) => *i as f64,
            Value::Float(f) => *f,
            Value::String(s) => parse_quantity(s, dim).map_err(|source| SceneError::BadUnit {
                file: self.file.into(),
                key: key.into(),
                source,
            })?,
            _ => return Err(self.wrong(key, "a number or a quantity string such as \"4.59 mm\"")),
        };
        if !x.is_finite() {
            return Err(self.bad(key, x, "must be finite"));
        }
        match bound {
            Bound::Positive if x <= 0.0 => Err(self.bad(key, v, "must be positive")),
            Bound::NonNegative if x < 0.0 => Err(self.bad(key, v, "must not be negative")),
            _ => Ok(Some(x)),
        }
    }

    fn required(&self, key: &str, dim: Dimension, bound: Bound) -> Result<f64, SceneError> {
        self.quantity(key, dim, bound)?
            .ok_or_else(|| self.missing(key))
    }

    fn choice<T: Copy>(&self, key: &str, options: &[(&str, T)]) -> Result<Option<T>, SceneError> {
        let Some(v) = self.get(key) else {
            return Ok(None);
        };
        let s = v.as_str().ok_or_else(|| self.wrong(key, "a string"))?;
        options
            .iter()
            .find(|(name, _)| *name == s)
            .map(|(_, t)| Some(*t))
            .ok_or_else(|| {
                let names: Vec<&str> = options.iter().map(|(n, _)| *n).collect();
                self.bad(
                    key,
                    format!("\"{s}\""),
                    format!("must be one of {}", names.join(", ")),
                )
            })
    }

    fn count(&self, key: &str, min: i64) -> Result<Option<usize>, SceneError> {
        let Some(v) = self.get(key) else {
            return Ok(None);
        };
        let i = v
            .as_integer()
            .ok_or_else(|| self.wrong(key, "an integer"))?;
        if i < min {
            return Err(self.bad(key, i, format!("must be at least {min}")));
        }
        Ok(Some(i as usize))
    }

    fn boolean(&self, key: &str) -> Result<Option<bool>, SceneError> {
        let Some(v) = self.get(key) else {
            return Ok(None);
        };
        v.as_bool()
            .map(Some)
            .ok_or_else(|| self.wrong(key, "true or false"))
    }

    fn path(&self, key: &str) -> Result<Option<PathBuf>, SceneError> {
        let Some(v) = self.get(key) else {
            return Ok(None);
        };
        v.as_str()
            .map(|s| Some(PathBuf::from(s)))
            .ok_or_else(|| self.wrong(key, "a path string"))
    }
}

impl Scene {
    /// Reads and validates a scene file.
    pub fn from_file(path: &Path) -> Result<Scene, SceneError> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
            file: origin.clone(),
            source,
        })?;
        Scene::from_toml_str(&text, &origin)
    }

    /// Parses scene text; `origin` names it in errors.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Scene, SceneError> {
        let table: Table = toml::from_str(text).map_err(|e| SceneError::Syntax {
            file: origin.into(),
            message: toml_error_message(text, &e),
        })?;
        Scene::from_table(table, text.to_string(), origin)
    }

    /// Builds a scene from an already parsed table (sweeps override dotted keys in it).
    pub fn from_table(table: Table, text: String, origin: &str) -> Result<Scene, SceneError> {
        let file = origin;
        // Unknown sections and keys.
        for (sec, v) in &table {
            // Sections of one experiment, parsed (keys checked) by the command that uses them.
            if EXPERIMENT_SECTIONS.contains(&sec.as_str()) {
                continue;
            }
            let Some((_, keys)) = KNOWN.iter().find(|(s, _)| s == sec) else {
                return Err(SceneError::UnknownKey {
                    file: file.into(),
                    key: sec.clone(),
                });
            };
            let t = v.as_table().ok_or_else(|| SceneError::WrongType {
                file: file.into(),
                key: sec.clone(),
                expected: "a [section]",
            })?;
            for k in t.keys() {
                if !keys.contains(&k.as_str()) {
                    return Err(SceneError::UnknownKey {
                        file: file.into(),
                        key: format!("{sec}.{k}"),
                    });
                }
            }
        }
        let r = Reader {
            table: &table,
            file,
        };
        use Bound::*;
        use Dimension as D;

        let sheet = Sheet {
            length: r.required("sheet.length", D::Length, Positive)?,
            width: r.required("sheet.width", D::Length, Positive)?,
            thickness: r.required("sheet.thickness", D::Length, Positive)?,
            youngs_modulus: r.required("sheet.youngs_modulus", D::Stress, Positive)?,
            density: r.quantity("sheet.density", D::Density, Positive)?,
        };

        let profile = r
            .choice(
                "magnetization.profile",
                &[("sinusoidal", 0), ("uniform", 1)],
            )?
            .unwrap_or(0);
        let wavelength = r
            .quantity("magnetization.wavelength", D::Length, Positive)?
            .unwrap_or(sheet.length);
        let magnetization = Magnetization {
            profile: if profile == 0 {
                MagnetizationProfile::Sinusoidal { wavelength }
            } else {
                MagnetizationProfile::Uniform
            },
            magnitude: r.required("magnetization.magnitude", D::Magnetization, NonNegative)?,
        };

        let kind = r
            .choice(
                "field.kind",
                &[("constant", 0), ("rotating", 1), ("oscillating", 2)],
            )?
            .ok_or_else(|| r.missing("field.kind"))?;
        if kind == 2 {
            if let Some(v) = r.get("field.sense") {
                return Err(r.bad(
                    "field.sense",
                    v,
                    "an oscillating field keeps its direction (`field.angle`) and has no sense \
                     of rotation; remove the key, or use kind = \"rotating\"",
                ));
            }
        }
        let sense = r.choice("field.sense", Sense::NAMES)?.unwrap_or(Sense::Ccw);
        let field_kind = match kind {
            0 => FieldKind::Constant {
                angle: r.quantity("field.angle", D::Angle, Any)?.unwrap_or(0.0),
            },
            1 => FieldKind::Rotating {
                frequency: r.required("field.frequency", D::Frequency, Positive)?,
                sense,
            },
            _ => FieldKind::Oscillating {
                angle: r
                    .quantity("field.angle", D::Angle, Any)?
                    .unwrap_or(std::f64::consts::FRAC_PI_2),
                frequency: r.required("field.frequency", D::Frequency, Positive)?,
            },
        };
        let default_angles = if kind == 0 { 1 } else { 10 };
        let field = FieldSpec {
            kind: field_kind,
            magnitude: r.required("field.magnitude", D::FluxDensity, NonNegative)?,
            steering: r
                .quantity("field.steering", D::FluxDensity, Any)?
                .unwrap_or(0.0),
            angles: r.count("field.angles", 1)?.unwrap_or(default_angles),
            ramp: r.quantity("field.ramp", D::Time, Positive)?,
        };

        let environment = Environment {
            medium: r
                .choice("environment.medium", Medium::NAMES)?
                .unwrap_or(Medium::OnWater),
            viscosity: r
                .quantity("environment.viscosity", D::KinematicViscosity, Positive)?
                .unwrap_or(1e-6),
            fluid_density: r
                .quantity("environment.fluid_density", D::Density, Positive)?
                .unwrap_or(1000.0),
            surface_tension: r
                .quantity("environment.surface_tension", D::SurfaceTension, Positive)?
                .unwrap_or(0.072),
            gravity: r
                .quantity("environment.gravity", D::Acceleration, NonNegative)?
                .unwrap_or(9.8),
            meniscus: r
                .choice("environment.meniscus", MeniscusLaw::NAMES)?
                .unwrap_or(MeniscusLaw::SeedLinear),
        };

        let bkind = r
            .choice("boundary.kind", BoundaryKind::NAMES)?
            .unwrap_or(BoundaryKind::Free);
        if bkind == BoundaryKind::Cantilever {
            for key in [
                "boundary.frame_span",
                "boundary.frame",
                "boundary.frame_length",
                "boundary.frame_radius",
            ] {
                if let Some(v) = r.get(key) {
                    return Err(r.bad(
                        key,
                        v,
                        "a cantilever is clamped at s = 0 and free at s = L: it has no frame; \
                         remove the key, or use kind = \"clamped\" for a sheet on a frame",
                    ));
                }
            }
        }
        let frame_span = r.quantity("boundary.frame_span", D::Length, Positive)?;
        if let Some(span) = frame_span {
            if span > sheet.length * (1.0 + 1e-12) {
                return Err(r.bad(
                    "boundary.frame_span",
                    span,
                    format!(
                        "longer than the sheet (length {} m): an inextensible sheet cannot span it",
                        sheet.length
                    ),
                ));
            }
        }
        let boundary = BoundarySpec {
            kind: bkind,
            frame_span,
            frame: r
                .choice("boundary.frame", FrameMotion::NAMES)?
                .unwrap_or(FrameMotion::Fixed),
            frame_length: r.quantity("boundary.frame_length", D::Length, Positive)?,
            frame_radius: r.quantity("boundary.frame_radius", D::Length, Positive)?,
            orientation: r
                .choice("boundary.orientation", Orientation::NAMES)?
                .unwrap_or(Orientation::TorqueBalance),
        };

        let grid = match r.get("fluid.grid") {
            None => None,
            // "48x12" as well as [48, 12].
            Some(v @ toml::Value::String(text)) => {
                let mut it = text.split(['x', 'X']).map(|p| p.trim().parse::<usize>());
                match (it.next(), it.next(), it.next()) {
                    (Some(Ok(a)), Some(Ok(b)), None) if a > 0 && b > 0 => Some((a, b)),
                    _ => return Err(r.bad("fluid.grid", v, "\"NxM\" or [N, M], positive")),
                }
            }
            Some(v) => {
                let a = v
                    .as_array()
                    .filter(|a| a.len() == 2)
                    .ok_or_else(|| r.wrong("fluid.grid", "[n_length, n_width]"))?;
                let n: Vec<i64> = a.iter().filter_map(|x| x.as_integer()).collect();
                if n.len() != 2 || n.iter().any(|&k| k < 1) {
                    return Err(r.bad("fluid.grid", v, "two positive integers"));
                }
                Some((n[0] as usize, n[1] as usize))
            }
        };
        let fluid = FluidSpec {
            model: r
                .choice("fluid.model", FluidModel::NAMES)?
                .unwrap_or(FluidModel::None),
            drag_normal: r.quantity("fluid.drag_normal", D::DragCoefficient, Positive)?,
            drag_tangential: r.quantity("fluid.drag_tangential", D::DragCoefficient, Positive)?,
            effective_radius: r.quantity("fluid.effective_radius", D::Length, Positive)?,
            grid,
            grid_spacing: r.choice("fluid.grid_spacing", GridSpacing::NAMES)?,
            mesh: r.path("fluid.mesh")?,
            blob: r.quantity("fluid.blob", D::Length, Positive)?,
            geometry_tolerance: r.quantity(
                "fluid.geometry_tolerance",
                D::Dimensionless,
                Bound::NonNegative,
            )?,
            trailing_edge: r
                .choice("fluid.trailing_edge", TrailingEdgeSpec::NAMES)?
                .unwrap_or(TrailingEdgeSpec::Auto),
            band: match r.get("fluid.band") {
                None => None,
                Some(v) => {
                    let pair = v
                        .as_array()
                        .filter(|a| a.len() == 2)
                        .ok_or_else(|| r.wrong("fluid.band", "[low, high] frequencies"))?;
                    let mut f = [0.0; 2];
                    for (i, item) in pair.iter().enumerate() {
                        f[i] = match item {
                            toml::Value::String(text) => units::parse_quantity(text, D::Frequency)
                                .map_err(|source| SceneError::BadUnit {
                                    file: file.to_string(),
                                    key: "fluid.band".into(),
                                    source,
                                })?,
                            toml::Value::Float(x) => *x,
                            toml::Value::Integer(k) => *k as f64,
                            _ => return Err(r.wrong("fluid.band", "[low, high] frequencies")),
                        };
                    }
                    if !(f[0] > 0.0 && f[1] > f[0] && f[1].is_finite()) {
                        return Err(r.bad("fluid.band", v, "needs 0 < low < high"));
                    }
                    Some((f[0], f[1]))
                }
            },
        };
        if let (Some(spacing), Some(mesh)) = (fluid.grid_spacing, &fluid.mesh) {
            return Err(r.bad(
                "fluid.grid_spacing",
                format!("\"{}\"", spacing.name()),
                format!(
                    "applies to `grid`, not to the mesh file {} (its node positions fix the spacing)",
                    mesh.display()
                ),
            ));
        }

        let span_short = frame_span.is_some_and(|s| s < sheet.length * (1.0 - 1e-12))
            && bkind != BoundaryKind::Free;
        let large_deflection = r.boolean("solver.large_deflection")?.unwrap_or(span_short);
        if span_short && !large_deflection {
            return Err(r.bad(
                "solver.large_deflection",
                false,
                "a frame span shorter than the sheet starts buckled: it needs the large-deflection formulation",
            ));
        }
        let solver = SolverSpec {
            elements: r.count("solver.elements", 8)?.unwrap_or(100),
            rtol: r
                .quantity("solver.rtol", D::Dimensionless, Positive)?
                .unwrap_or(1e-6),
            atol: r
                .quantity("solver.atol", D::Dimensionless, Positive)?
                .unwrap_or(1e-10),
            periods: r
                .quantity("solver.periods", D::Dimensionless, Positive)?
                .unwrap_or(5.0),
            // The TWC analysis fits each node's first harmonic over a period: two frames alias
            // the travelling wave onto a standing one, one leaves it undefined.
            frames_per_period: r.count("solver.frames_per_period", 3)?.unwrap_or(10),
            statics_method: r
                .choice("solver.statics_method", StaticsMethod::NAMES)?
                .unwrap_or(StaticsMethod::Newton),
            step_size: r.quantity("solver.step_size", D::Dimensionless, Positive)?,
            tolerance: r
                .quantity("solver.tolerance", D::Dimensionless, Positive)?
                .unwrap_or(1e-10),
            large_deflection,
            inertia: r.boolean("solver.inertia")?.unwrap_or(false),
            max_order: match r.count("solver.max_order", 1)? {
                Some(q) if q > 5 => {
                    return Err(r.bad(
                        "solver.max_order",
                        q,
                        "IDA's BDF orders are 1 to 5 (2: A-stable, the default with inertia)",
                    ))
                }
                q => q,
            },
        };
        for (key, v) in [
            ("solver.rtol", solver.rtol),
            ("solver.atol", solver.atol),
            ("solver.tolerance", solver.tolerance),
        ] {
            if v > MAX_TOLERANCE {
                return Err(r.bad(
                    key,
                    format!("{v:e}"),
                    format!(
                        "must be at most {MAX_TOLERANCE}: a tolerance this loose lets the solver \
                         accept steps with errors of the size of the solution (results would be noise)"
                    ),
                ));
            }
        }
        let output = OutputSpec {
            file: r.path("output.file")?,
        };

        // Keys present but unused by the chosen physics.
        let mut unused: Vec<&str> = Vec::new();
        if environment.medium == Medium::Submerged {
            unused.extend([
                "environment.surface_tension",
                "environment.meniscus",
                "environment.gravity",
            ]);
        }
        if bkind == BoundaryKind::Free {
            unused.extend([
                "boundary.frame_span",
                "boundary.frame",
                "boundary.frame_length",
                "boundary.frame_radius",
            ]);
        } else {
            unused.push("boundary.orientation");
            if boundary.frame == FrameMotion::Fixed {
                unused.extend(["boundary.frame_length", "boundary.frame_radius"]);
            }
        }
        match kind {
            0 => unused.extend(["field.frequency", "field.sense"]),
            1 => unused.push("field.angle"),
            _ => {}
        }
        if fluid.model != FluidModel::Unsteady {
            unused.extend(["fluid.trailing_edge", "fluid.band"]);
        }
        if profile == 1 {
            unused.push("magnetization.wavelength");
        }
        if fluid.model == FluidModel::None {
            unused.extend([
                "environment.viscosity",
                "fluid.drag_normal",
                "fluid.drag_tangential",
                "fluid.effective_radius",
                "fluid.grid",
                "fluid.grid_spacing",
                "fluid.mesh",
                "fluid.blob",
                "fluid.geometry_tolerance",
            ]);
        }
        if !matches!(fluid.model, FluidModel::Stokeslet | FluidModel::None) {
            unused.extend([
                "fluid.grid",
                "fluid.grid_spacing",
                "fluid.mesh",
                "fluid.blob",
            ]);
        }
        if matches!(fluid.model, FluidModel::Rft) {
            unused.push("fluid.geometry_tolerance");
        }
        if !solver.inertia && fluid.model != FluidModel::Unsteady {
            unused.push("sheet.density");
        }
        let ignored_keys = unused
            .into_iter()
            .filter(|k| r.has(k))
            .map(String::from)
            .collect();

        Ok(Scene {
            origin: origin.into(),
            text,
            sheet,
            magnetization,
            field,
            environment,
            boundary,
            fluid,
            solver,
            output,
            ignored_keys,
        })
    }

    /// The floating Table-1 sheet (4.59 x 1.31 x 0.106 mm, 45 kA/m, 0.165 MPa) in a 9 mT field
    /// rotating ccw at 40 Hz, on water (1 cSt), RFT fluid, free.
    pub fn builtin_default() -> Scene {
        Scene::from_toml_str(BUILTIN_DEFAULT, "<builtin default>")
            .expect("the built-in default scene is valid")
    }

    /// Dotted keys present in the scene that a statics run does not use (fluid, viscosity,
    /// time-stepping keys), in addition to [`Scene::ignored_keys`].
    pub fn ignored_by_statics(&self) -> Vec<String> {
        let table: Table = toml::from_str(&self.text).unwrap_or_default();
        let r = Reader {
            table: &table,
            file: &self.origin,
        };
        let mut keys: Vec<String> = self.ignored_keys.clone();
        for k in [
            "environment.viscosity",
            "sheet.density",
            "field.frequency",
            "field.ramp",
            "fluid.model",
            "fluid.drag_normal",
            "fluid.drag_tangential",
            "fluid.effective_radius",
            "fluid.grid",
            "fluid.grid_spacing",
            "fluid.mesh",
            "fluid.blob",
            "fluid.geometry_tolerance",
            "boundary.frame",
            "boundary.frame_length",
            "boundary.frame_radius",
            "solver.rtol",
            "solver.atol",
            "solver.periods",
            "solver.frames_per_period",
            "solver.inertia",
            "solver.max_order",
        ] {
            if r.has(k) && !keys.iter().any(|x| x == k) {
                keys.push(k.into());
            }
        }
        keys
    }

    /// Every resolved parameter in SI units.
    pub fn resolved_json(&self) -> serde_json::Value {
        let s = &self.sheet;
        let (profile, wavelength) = match self.magnetization.profile {
            MagnetizationProfile::Sinusoidal { wavelength } => ("sinusoidal", Some(wavelength)),
            MagnetizationProfile::Uniform => ("uniform", None),
        };
        let field_kind = match self.field.kind {
            FieldKind::Constant { angle } => json!({"kind": "constant", "angle_rad": angle}),
            FieldKind::Rotating { frequency, sense } => json!({"kind": "rotating",
                "frequency_hz": frequency, "sense": sense.name()}),
            FieldKind::Oscillating { angle, frequency } => json!({"kind": "oscillating",
                "angle_rad": angle, "frequency_hz": frequency}),
        };
        let e = &self.environment;
        let b = &self.boundary;
        let f = &self.fluid;
        let v = &self.solver;
        json!({
            "origin": self.origin,
            "sheet": {"length_m": s.length, "width_m": s.width, "thickness_m": s.thickness,
                      "youngs_modulus_pa": s.youngs_modulus, "density_kg_m3": s.density,
                      "area_m2": s.area(), "bending_stiffness_nm2": s.bending_stiffness()},
            "magnetization": {"profile": profile, "magnitude_a_m": self.magnetization.magnitude,
                              "wavelength_m": wavelength},
            "field": {"program": field_kind, "magnitude_t": self.field.magnitude,
                      "steering_t": self.field.steering, "angles": self.field.angles,
                      "ramp_s": self.field.ramp},
            "environment": {"medium": e.medium.name(),
                            "viscosity_m2_s": e.viscosity, "fluid_density_kg_m3": e.fluid_density,
                            "dynamic_viscosity_pa_s": e.dynamic_viscosity(),
                            "surface_tension_n_m": e.surface_tension, "gravity_m_s2": e.gravity,
                            "meniscus": e.meniscus.name()},
            "boundary": {"kind": b.kind.name(), "frame_span_m": b.frame_span,
                         "frame": b.frame.name(),
                         "frame_length_m": b.frame_length, "frame_radius_m": b.frame_radius,
                         "orientation": b.orientation.name()},
            "fluid": {"model": f.model.name(), "drag_normal_pa_s": f.drag_normal,
                      "drag_tangential_pa_s": f.drag_tangential, "effective_radius_m": f.effective_radius,
                      "grid": f.grid.map(|(a, b)| vec![a, b]),
                      "grid_spacing": f.grid_spacing.map(GridSpacing::name), "mesh": f.mesh.as_ref().map(|p| p.display().to_string()),
                      "blob_m": f.blob, "geometry_tolerance": f.geometry_tolerance,
                      "trailing_edge": f.trailing_edge.name(),
                      "band_hz": f.band.map(|(a, b)| vec![a, b])},
            "solver": {"elements": v.elements, "rtol": v.rtol, "atol": v.atol, "periods": v.periods,
                       "frames_per_period": v.frames_per_period,
                       "statics_method": v.statics_method.name(),
                       "step_size": v.step_size, "tolerance": v.tolerance,
                       "large_deflection": v.large_deflection, "inertia": v.inertia,
                       "max_order": v.max_order},
            "output": {"file": self.output.file.as_ref().map(|p| p.display().to_string())},
            "ignored_keys": self.ignored_keys,
        })
    }

    /// The field directions of a statics sweep, rad: `angles` directions over one turn, starting
    /// at the constant field's angle (or 0), turning with the field's sense.
    pub fn statics_directions(&self) -> Vec<f64> {
        let n = self.field.angles.max(1);
        let (start, sign) = match self.field.kind {
            FieldKind::Constant { angle } => (angle, 1.0),
            FieldKind::Rotating { sense, .. } => (0.0, sense.sign()),
            FieldKind::Oscillating { angle, .. } => (angle, 1.0),
        };
        (0..n)
            .map(|k| start + sign * 2.0 * std::f64::consts::PI * k as f64 / n as f64)
            .collect()
    }
}

/// Largest accepted `[solver]` rtol, atol and tolerance (relative or scaled quantities: above
/// 0.1 an accepted step may be wrong by a tenth of the solution).
pub const MAX_TOLERANCE: f64 = 0.1;

/// A TOML parse error as `"line L, column C: message"` (1-based, counted in characters), from
/// the error's byte span in `text`.
pub fn toml_error_message(text: &str, e: &toml::de::Error) -> String {
    match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().unwrap_or("").chars().count() + 1;
            format!("line {line}, column {column}: {}", e.message())
        }
        None => e.message().to_string(),
    }
}

/// The built-in default scene (see [`Scene::builtin_default`]).
pub const BUILTIN_DEFAULT: &str = r#"
[sheet]
length = "4.59 mm"
width = "1.31 mm"
thickness = "0.106 mm"
youngs_modulus = "0.165 MPa"

[magnetization]
profile = "sinusoidal"
magnitude = "45 kA/m"

[field]
kind = "rotating"
magnitude = "9 mT"
frequency = "40 Hz"
sense = "ccw"

[environment]
medium = "on-water"
viscosity = "1 cSt"

[fluid]
model = "rft"

[boundary]
kind = "free"
"#;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_default_is_the_table1_sheet() {
        let s = Scene::builtin_default();
        assert!((s.sheet.length - 4.59e-3).abs() < 1e-15);
        assert!((s.sheet.thickness - 0.106e-3).abs() < 1e-15);
        assert_eq!(s.magnetization.magnitude, 45e3);
        assert!((s.field.magnitude - 9e-3).abs() < 1e-15);
        assert_eq!(s.environment.medium, Medium::OnWater);
        assert_eq!(s.fluid.model, FluidModel::Rft);
        assert_eq!(s.field.angles, 10);
        // EI = E W T^3 / 12 by hand.
        let ei = 0.165e6 * 1.31e-3 * (0.106e-3f64).powi(3) / 12.0;
        assert!((s.sheet.bending_stiffness() - ei).abs() < 1e-12 * ei);
    }

    /// Every value of `T`, set as `section.key` in the default scene, parses to itself and is
    /// recorded under `json_path` of the resolved parameters with the spelling it was given.
    fn round_trip<T: Named + std::fmt::Debug>(
        section: &str,
        key: &str,
        json_path: &[&str],
        read: fn(&Scene) -> T,
    ) {
        let base: Table = BUILTIN_DEFAULT.parse().unwrap();
        for &(name, value) in T::NAMES {
            let mut table = base.clone();
            table
                .entry(section)
                .or_insert(Value::Table(Table::new()))
                .as_table_mut()
                .unwrap()
                .insert(key.into(), Value::String(name.into()));
            let text = toml::to_string(&table).unwrap();
            let scene = Scene::from_table(table, text, "t.toml")
                .unwrap_or_else(|e| panic!("{section}.{key} = {name:?}: {e}"));
            assert_eq!(read(&scene), value, "{section}.{key} = {name:?}");
            assert_eq!(value.name(), name);
            assert_eq!(T::from_name(name), Some(value));
            let json = scene.resolved_json();
            let recorded = json_path.iter().fold(&json, |v, k| &v[*k]);
            assert_eq!(recorded.as_str(), Some(name), "{section}.{key}: {json}");
        }
    }

    #[test]
    fn every_enum_value_round_trips_through_its_printed_name() {
        round_trip(
            "field",
            "sense",
            &["field", "program", "sense"],
            |s| match s.field.kind {
                FieldKind::Rotating { sense, .. } => sense,
                _ => unreachable!("the default field rotates"),
            },
        );
        round_trip("environment", "medium", &["environment", "medium"], |s| {
            s.environment.medium
        });
        round_trip(
            "environment",
            "meniscus",
            &["environment", "meniscus"],
            |s| s.environment.meniscus,
        );
        round_trip("boundary", "kind", &["boundary", "kind"], |s| {
            s.boundary.kind
        });
        round_trip("boundary", "frame", &["boundary", "frame"], |s| {
            s.boundary.frame
        });
        round_trip(
            "boundary",
            "orientation",
            &["boundary", "orientation"],
            |s| s.boundary.orientation,
        );
        round_trip("fluid", "model", &["fluid", "model"], |s| s.fluid.model);
        round_trip("fluid", "grid_spacing", &["fluid", "grid_spacing"], |s| {
            s.fluid.grid_spacing.unwrap()
        });
        round_trip(
            "solver",
            "statics_method",
            &["solver", "statics_method"],
            |s| s.solver.statics_method,
        );
        // The spelling that `{:?}` lowercased used to record as "sbtregularized".
        assert_eq!(FluidModel::SbtRegularized.name(), "sbt-regularized");
    }

    #[test]
    fn unused_keys_are_listed() {
        let text = format!("{BUILTIN_DEFAULT}\n[output]\nfile = \"x.h5\"\n").replace(
            "medium = \"on-water\"",
            "medium = \"submerged\"\nsurface_tension = \"72 mN/m\"",
        );
        let s = Scene::from_toml_str(&text, "t.toml").unwrap();
        assert_eq!(
            s.ignored_keys,
            vec!["environment.surface_tension".to_string()]
        );
    }
}
