//! `[field]`: the applied uniform field program (seed 2.1, 3.1.5).
use super::keys::{names, Key, Kind, Section};
use super::reader::Reader;
use super::units::Dimension as D;
use super::SceneError;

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

/// The spelling of `[field] kind` (the program without its parameters).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldKindName {
    Constant,
    Rotating,
    Oscillating,
}

crate::named_enum!(FieldKindName {
    Constant => "constant",
    Rotating => "rotating",
    Oscillating => "oscillating",
});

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
    pub fn name(&self) -> FieldKindName {
        match self {
            FieldKind::Constant { .. } => FieldKindName::Constant,
            FieldKind::Rotating { .. } => FieldKindName::Rotating,
            FieldKind::Oscillating { .. } => FieldKindName::Oscillating,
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

/// Field strengths people write: 1 uT to 2 T.
const FLUX_RANGE: (f64, f64) = (1e-6, 2.0);

pub const KIND: Key = Key::new(
    "field.kind",
    Kind::Choice(names::<FieldKindName>),
    "field program: fixed direction, rotating, or fixed direction with magnitude B0 sin(2 pi f t)",
)
.required();
pub const MAGNITUDE: Key = Key::quantity("field.magnitude", D::FluxDensity, "field magnitude B0")
    .required()
    .non_negative()
    .plausible(FLUX_RANGE.0, FLUX_RANGE.1, "mT");
pub const ANGLE: Key = Key::quantity(
    "field.angle",
    D::Angle,
    "direction of a constant or oscillating field, from +x towards +z",
)
.derived("0 (constant), 90 deg (oscillating)")
.plausible(1e-12, 7.0, "deg")
.unused_when(|s| matches!(s.field.kind, FieldKind::Rotating { .. }));
pub const FREQUENCY: Key = Key::quantity(
    "field.frequency",
    D::Frequency,
    "frequency f of a rotating or oscillating field (required for them)",
)
.positive()
.derived("required for rotating and oscillating fields")
.dynamics_only()
.unused_when(|s| matches!(s.field.kind, FieldKind::Constant { .. }));
pub const SENSE: Key = Key::new(
    "field.sense",
    Kind::Choice(names::<Sense>),
    "rotation sense of a rotating field: ccw turns from +x towards +z (not for oscillating fields)",
)
.default("\"ccw\"")
.unused_when(|s| matches!(s.field.kind, FieldKind::Constant { .. }));
pub const STEERING: Key = Key::quantity(
    "field.steering",
    D::FluxDensity,
    "constant steering field along +x added to the program (seed 3.1.5)",
)
.default("0")
.plausible(FLUX_RANGE.0, FLUX_RANGE.1, "mT");
pub const ANGLES: Key = Key::new(
    "field.angles",
    Kind::Count {
        min: 1,
        max: i64::MAX,
    },
    "statics: number of field directions evenly spaced over one turn",
)
.derived("1 (constant field), 10 (otherwise)")
.statics_only();
pub const RAMP: Key = Key::quantity(
    "field.ramp",
    D::Time,
    "linear ramp-up time of the actuation field",
)
.positive()
.derived("none (full field from t = 0)")
.dynamics_only();

pub const SECTION: Section = Section {
    name: "field",
    doc: "The applied uniform field.",
    required: true,
    keys: &[
        KIND, MAGNITUDE, ANGLE, FREQUENCY, SENSE, STEERING, ANGLES, RAMP,
    ],
};

pub fn read(r: &Reader) -> Result<FieldSpec, SceneError> {
    let kind = r.required_choice::<FieldKindName>(&KIND)?;
    if kind == FieldKindName::Oscillating {
        if let Some(v) = r.get(SENSE.key) {
            return Err(r.bad(
                SENSE.key,
                v,
                "an oscillating field keeps its direction (`field.angle`) and has no sense \
                 of rotation; remove the key, or use kind = \"rotating\"",
            ));
        }
    }
    let sense = r.required_choice::<Sense>(&SENSE)?;
    let field_kind = match kind {
        FieldKindName::Constant => FieldKind::Constant {
            angle: r.quantity(&ANGLE)?.unwrap_or(0.0),
        },
        FieldKindName::Rotating => FieldKind::Rotating {
            frequency: r
                .quantity(&FREQUENCY)?
                .ok_or_else(|| r.missing(FREQUENCY.key))?,
            sense,
        },
        FieldKindName::Oscillating => FieldKind::Oscillating {
            angle: r.quantity(&ANGLE)?.unwrap_or(std::f64::consts::FRAC_PI_2),
            frequency: r
                .quantity(&FREQUENCY)?
                .ok_or_else(|| r.missing(FREQUENCY.key))?,
        },
    };
    let default_angles = if kind == FieldKindName::Constant {
        1
    } else {
        10
    };
    Ok(FieldSpec {
        kind: field_kind,
        magnitude: r.required(&MAGNITUDE)?,
        steering: r.quantity(&STEERING)?.unwrap_or(0.0),
        angles: r.count(&ANGLES)?.unwrap_or(default_angles),
        ramp: r.quantity(&RAMP)?,
    })
}
