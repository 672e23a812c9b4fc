//! The `[mill]` section: two (or more) framed swimmers on a beam turning on a needle, for
//! `magsheet mill` (seed 3.2.3, Fig. S5).
//!
//! ```toml
//! [mill]
//! beam_length = "50 mm"           # tip to tip; the needle is at its centre
//! beam_width = "5 mm"             # horizontal, along the motion
//! beam_thickness = "1.5 mm"       # vertical: the edge that meets the liquid
//! arms = ["24 mm", "-24 mm"]      # signed position of each swimmer's centre along the beam
//! mountings = ["upright", "flipped"]  # per swimmer: "flipped" = turned over about the beam axis
//! frequencies = ["5 Hz", "10 Hz", "20 Hz", "40 Hz"]  # field frequencies of the sweep
//! drag_coefficient = 1.0          # optional: form drag coefficient of the beam's edge
//! ```
//!
//! The swimmer itself (sheet, magnetization, clamped frame, fluid model) and the field amplitude
//! and sense are the scene's other sections; `field.kind` must be "rotating" and
//! `boundary.frame` "fixed" (the thrust on a held frame).
use super::keys::{check_section_keys, names, Key, Kind, Section};
use super::path::{quantity_value, table_of};
use super::reader::Reader;
use super::units::Dimension;
use super::{Scene, SceneError};
use crate::names::Named;

/// How a swimmer sits on the beam.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mounting {
    /// Its s axis along the beam's direction of positive rotation at a positive arm.
    Upright,
    /// Turned over by half a turn about the beam axis: its s axis points the other way (and its
    /// normal down); the field's sense in its own plane is unchanged.
    Flipped,
}

crate::named_enum!(Mounting {
    Upright => "upright",
    Flipped => "flipped",
});

impl Mounting {
    /// +1 (upright) or -1 (flipped): the sign of the swimmer's axis along the beam's tangent.
    pub fn sign(self) -> f64 {
        match self {
            Mounting::Upright => 1.0,
            Mounting::Flipped => -1.0,
        }
    }
}

/// A validated `[mill]` section, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct MillSpec {
    pub beam_length: f64,
    pub beam_width: f64,
    pub beam_thickness: f64,
    /// (arm, mounting) per swimmer; arm in m, signed.
    pub swimmers: Vec<(f64, Mounting)>,
    /// Hz, increasing.
    pub frequencies: Vec<f64>,
    pub drag_coefficient: f64,
}

const BEAM_LENGTH: Key = Key::quantity("mill.beam_length", Dimension::Length, "beam length")
    .positive()
    .required();
const BEAM_WIDTH: Key = Key::quantity("mill.beam_width", Dimension::Length, "beam width")
    .positive()
    .required();
const BEAM_THICKNESS: Key =
    Key::quantity("mill.beam_thickness", Dimension::Length, "beam thickness")
        .positive()
        .required();
const ARMS: Key = Key::new(
    "mill.arms",
    Kind::List(Dimension::Length),
    "signed position of each swimmer's centre along the beam",
)
.required();
const MOUNTINGS: Key = Key::new(
    "mill.mountings",
    Kind::Choices(names::<Mounting>),
    "per swimmer: how it sits on the beam",
)
.required();
const FREQUENCIES: Key = Key::new(
    "mill.frequencies",
    Kind::List(Dimension::Frequency),
    "field frequencies of the sweep",
)
.required();
const DRAG_COEFFICIENT: Key = Key::quantity(
    "mill.drag_coefficient",
    Dimension::Dimensionless,
    "form-drag coefficient of the beam's edges",
)
.positive()
.default("1.0");

/// The `[mill]` section's key table.
pub const SECTION: Section = Section {
    name: "mill",
    doc: "the two-swimmer mill, read by `magsheet mill`",
    required: false,
    keys: &[
        BEAM_LENGTH,
        BEAM_WIDTH,
        BEAM_THICKNESS,
        ARMS,
        MOUNTINGS,
        FREQUENCIES,
        DRAG_COEFFICIENT,
    ],
};

impl MillSpec {
    /// The scene's `[mill]` section (`None` without one).
    pub fn from_scene(scene: &Scene) -> Result<Option<MillSpec>, SceneError> {
        let table = table_of(scene)?;
        if !table.contains_key("mill") {
            return Ok(None);
        }
        let file = scene.origin.as_str();
        check_section_keys(&SECTION, &table["mill"], file)?;
        let r = Reader::new(&table, file);
        use Dimension as D;
        let beam_length = r.required(&BEAM_LENGTH)?;
        let list = |key: &str| -> Result<&Vec<toml::Value>, SceneError> {
            r.get(key)
                .ok_or_else(|| r.missing(key))?
                .as_array()
                .filter(|a| !a.is_empty())
                .ok_or_else(|| r.wrong(key, "a non-empty list"))
        };
        let arms: Vec<f64> = list(ARMS.key)?
            .iter()
            .enumerate()
            .map(|(i, v)| quantity_value(v, D::Length, file, &format!("mill.arms[{i}]")))
            .collect::<Result<_, _>>()?;
        let mountings = list(MOUNTINGS.key)?;
        if mountings.len() != arms.len() {
            return Err(r.bad(
                "mill.mountings",
                mountings.len(),
                format!("needs one entry per swimmer of mill.arms ({})", arms.len()),
            ));
        }
        let mut swimmers = Vec::new();
        for (i, (arm, m)) in arms.iter().zip(mountings).enumerate() {
            let key = format!("mill.arms[{i}]");
            if arm.abs() > 0.5 * beam_length {
                return Err(r.bad(
                    &key,
                    arm,
                    format!("beyond the beam's end (mill.beam_length = {beam_length} m)"),
                ));
            }
            let Some(mounting) = m.as_str().and_then(Mounting::from_name) else {
                let spellings: Vec<String> = Mounting::NAMES
                    .iter()
                    .map(|(n, _)| format!("\"{n}\""))
                    .collect();
                return Err(r.bad(
                    &format!("{}[{i}]", MOUNTINGS.key),
                    m,
                    format!("must be {}", spellings.join(" or ")),
                ));
            };
            swimmers.push((*arm, mounting));
        }
        let frequencies: Vec<f64> = list(FREQUENCIES.key)?
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let key = format!("mill.frequencies[{i}]");
                let f = quantity_value(v, D::Frequency, file, &key)?;
                if f > 0.0 {
                    Ok(f)
                } else {
                    Err(r.bad(&key, f, "must be positive"))
                }
            })
            .collect::<Result<_, _>>()?;
        if frequencies.windows(2).any(|w| w[1] <= w[0]) {
            return Err(r.bad(
                "mill.frequencies",
                format!("{frequencies:?}"),
                "must increase",
            ));
        }
        if !matches!(scene.field.kind, super::FieldKind::Rotating { .. }) {
            return Err(r.bad(
                "field.kind",
                "not \"rotating\"",
                "the mill is driven by a rotating field (kind = \"rotating\")",
            ));
        }
        if scene.boundary.kind == super::BoundaryKind::Free
            || scene.boundary.frame != super::FrameMotion::Fixed
        {
            return Err(r.bad(
                "boundary.frame",
                "not a fixed frame",
                "the mill needs each swimmer's thrust on a held frame: boundary.kind \
                 \"clamped\" or \"pinned\" with frame = \"fixed\"",
            ));
        }
        Ok(Some(MillSpec {
            beam_length,
            beam_width: r.required(&BEAM_WIDTH)?,
            beam_thickness: r.required(&BEAM_THICKNESS)?,
            swimmers,
            frequencies,
            drag_coefficient: r.quantity(&DRAG_COEFFICIENT)?.unwrap_or(1.0),
        }))
    }
}
