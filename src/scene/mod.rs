//! Scene files (TOML) -> a typed, validated [`Scene`] in SI units.
//!
//! Every quantity may carry a unit as a string ("4.59 mm", "9 mT", "1 cSt") or be a plain SI
//! number ([`units::parse_quantity`]). Parsing is strict: an unknown section or key, a missing
//! required key, a wrong unit, a wrong type or an unphysical value (negative length, zero modulus,
//! NaN, ...) is a [`SceneError`] naming the key and the file (with a did-you-mean for a
//! misspelled key or value). Keys that the chosen physics does not use (surface tension under
//! water, a frame span on a free sheet, ...) are accepted and listed in [`Scene::ignored_keys`];
//! a plain number far outside the plausible range of its key (`magnitude = 9`, read as 9 T) is
//! accepted with a warning in [`Scene::warnings`].
//!
//! Each section has its own file (`sheet.rs`, `field.rs`, `environment.rs`, `boundary.rs`,
//! `fluid.rs`, `solver.rs`, `output.rs`) holding its types, its key table and its reader; the
//! tables (see [`keys`]) hold every key's unit, bound, default, meaning and plausible range and
//! drive the parser, the unused-key lists, `magsheet init` / `check` / `schema` and
//! docs/scene.md ([`describe`]). A sweep file ([`sweep_spec`]) is a base scene with a grid of
//! its dotted keys, each point a scene read by the same parser.
//!
//! Required keys: `sheet.length`, `sheet.width`, `sheet.thickness`, `sheet.youngs_modulus`,
//! `magnetization.magnitude`, `field.kind`, `field.magnitude` (and `field.frequency` for a
//! rotating or oscillating field). Everything else has a default (water at room temperature,
//! seed-linear meniscus, wavelength = length, sense ccw, free boundary, no fluid, solver settings
//! giving about 1e-6 relative accuracy).
pub mod boundary;
pub mod describe;
pub mod environment;
pub mod field;
pub mod fluid;
pub mod keys;
pub mod mill;
pub mod output;
pub mod overrides;
pub mod path;
mod reader;
mod resolved;
pub mod sheet;
pub mod solver;
pub mod sweep_spec;
pub mod units;

use std::path::Path;

use toml::Table;

pub use crate::physics::fluid::surface_lid::SurfaceCondition;
pub use boundary::{BoundaryKind, BoundarySpec, FrameMotion, Orientation};
pub use environment::{Environment, Medium, MeniscusLaw};
pub use field::{FieldKind, FieldKindName, FieldSpec, Sense};
pub use fluid::{FluidModel, FluidSpec, SteadyDragSpec, TrailingEdgeSpec};
pub use output::OutputSpec;
pub use sheet::{Magnetization, MagnetizationProfile, ProfileName, Sheet};
pub use solver::{SolverSpec, StaticsMethod, TimeIntegrator, MAX_TOLERANCE};
pub use units::{parse_quantity, Dimension, UnitError};

use keys::Section;
use reader::Reader;

/// Every section, in the order files, `init` and the docs list them.
pub const SECTIONS: &[&Section] = &[
    &sheet::SHEET,
    &sheet::MAGNETIZATION,
    &field::SECTION,
    &environment::SECTION,
    &boundary::SECTION,
    &fluid::SECTION,
    &solver::SECTION,
    &output::SECTION,
];

/// The experiment sections: read (and their keys checked) only by the command that runs the
/// experiment (`[path]` by `magsheet track`, `[mill]` by `magsheet mill`); the other commands
/// accept them unread.
pub const EXPERIMENTS: &[&Section] = &[&path::SECTION, &mill::SECTION];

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
    /// Plain numbers outside the plausible range of their key (a field of 9 T, a sheet 4.59 m
    /// long): each names the key, the value read and the unit it was probably meant in.
    pub warnings: Vec<String>,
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
    #[error("{file}: unknown key `{key}`{}", keys::hint(.suggestion))]
    UnknownKey {
        file: String,
        key: String,
        /// The nearest known key or section (did you mean).
        suggestion: Option<String>,
    },
    #[error("{file}: missing required key `{key}`")]
    MissingKey { file: String, key: String },
    /// The unit error is part of the message, not a cause: printed once.
    #[error("{file}: key `{key}`: {reason}")]
    BadUnit {
        file: String,
        key: String,
        reason: UnitError,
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

impl SceneError {
    /// The dotted key (or section) the error is about, when there is one.
    pub fn key(&self) -> Option<&str> {
        match self {
            SceneError::UnknownKey { key, .. }
            | SceneError::MissingKey { key, .. }
            | SceneError::BadUnit { key, .. }
            | SceneError::WrongType { key, .. }
            | SceneError::BadValue { key, .. } => Some(key),
            SceneError::Io { .. } | SceneError::Syntax { .. } => None,
        }
    }

    /// The same error blamed on `file` instead (e.g. the `--set` argument that made it).
    pub fn blamed_on(mut self, origin: String) -> SceneError {
        match &mut self {
            SceneError::Io { file, .. }
            | SceneError::Syntax { file, .. }
            | SceneError::UnknownKey { file, .. }
            | SceneError::MissingKey { file, .. }
            | SceneError::BadUnit { file, .. }
            | SceneError::WrongType { file, .. }
            | SceneError::BadValue { file, .. } => *file = origin,
        }
        self
    }
}

impl Scene {
    /// The scene's name for titles and messages: its file's stem (`run_floating_table1` for
    /// `scenes/run_floating_table1.toml`), the origin itself when it has none.
    pub fn name(&self) -> String {
        Path::new(&self.origin)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| self.origin.clone())
    }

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
        check_known_keys(&table, origin)?;
        let r = Reader::new(&table, origin);
        let sheet = sheet::read_sheet(&r)?;
        let magnetization = sheet::read_magnetization(&r, &sheet)?;
        let field = field::read(&r)?;
        let environment = environment::read(&r)?;
        let boundary = boundary::read(&r, &sheet)?;
        let fluid = fluid::read(&r)?;
        let solver = solver::read(&r, &sheet, &boundary)?;
        let output = output::read(&r)?;
        let mut scene = Scene {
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
            ignored_keys: Vec::new(),
            warnings: r.warnings.take(),
        };
        fluid::check_surface(&r, &scene)?;
        // Keys present but unused by the chosen physics, in table order.
        scene.ignored_keys = keys::all_keys()
            .filter(|k| r.has(k.key) && (k.unused_when)(&scene))
            .map(|k| k.key.to_string())
            .collect();
        Ok(scene)
    }

    /// The floating Table-1 sheet (4.59 x 1.31 x 0.106 mm, 45 kA/m, 0.165 MPa, 1876 kg/m^3) in a
    /// 9 mT field rotating ccw at 40 Hz, on water (1 cSt), free, with the unsteady fluid (the
    /// water's inertia and the body's; `fluid.model = "rft"` gives the massless model).
    pub fn builtin_default() -> Scene {
        Scene::from_toml_str(BUILTIN_DEFAULT, "<builtin default>")
            .expect("the built-in default scene is valid")
    }
}

/// Refuses an unknown section or key (with the nearest known spelling) and a section that is not
/// a table. The experiment sections ([`EXPERIMENTS`]: [`path`] for `magsheet track`,
/// [`mill`] for `magsheet mill`) are left to their command, which checks their keys.
fn check_known_keys(table: &Table, file: &str) -> Result<(), SceneError> {
    for (sec, v) in table {
        if EXPERIMENTS.iter().any(|e| e.name == sec) {
            continue;
        }
        let Some(section) = keys::section(sec) else {
            return Err(SceneError::UnknownKey {
                file: file.into(),
                suggestion: keys::suggest_key(sec),
                key: sec.clone(),
            });
        };
        keys::check_section_keys(section, v, file)?;
    }
    Ok(())
}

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
density = "1876 kg/m^3"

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
# The water's inertia with the body's: at 40 Hz the sheet is far from Stokes flow. Massless
# Stokes flow: model = "rft" (or `--set fluid.model=rft`).
model = "unsteady"

[boundary]
kind = "free"

[solver]
# As scenes/run_floating_table1.toml: after its start-up periods the unsteady run is periodic
# from period 4.
elements = 64
periods = 20
"#;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::names::Named;
    use toml::Value;

    #[test]
    fn builtin_default_is_the_table1_sheet() {
        let s = Scene::builtin_default();
        assert!((s.sheet.length - 4.59e-3).abs() < 1e-15);
        assert!((s.sheet.thickness - 0.106e-3).abs() < 1e-15);
        assert_eq!(s.magnetization.magnitude, 45e3);
        assert!((s.field.magnitude - 9e-3).abs() < 1e-15);
        assert_eq!(s.environment.medium, Medium::OnWater);
        assert_eq!(s.fluid.model, FluidModel::Unsteady);
        assert_eq!(s.sheet.density, Some(1876.0));
        assert_eq!(s.field.angles, 10);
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
            let json = scene.parameters_json();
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
