//! `[boundary]`: how the sheet is held (free, on a pinned or clamped frame, or a cantilever).
use super::keys::{names, Key, Kind, Section};
use super::reader::Reader;
use super::units::Dimension as D;
use super::{Scene, SceneError, Sheet};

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
    /// The seed's Algorithm 1 taken literally: the shape is integrated from the s = 0 end with
    /// zero deflection and slope there, w(0) = w'(0) = 0, and the rigid tilt this leaves is kept
    /// (the field keeps its direction relative to that end's tangent); a uniform holding couple
    /// takes the net torque as for `Held`; the field is aligned with the s = 0 tangent instead
    /// of the mean line (small-deflection statics only).
    StartTangent,
}

crate::named_enum!(Orientation {
    TorqueBalance => "torque-balance",
    Held => "held",
    StartTangent => "start-tangent",
});

fn free(s: &Scene) -> bool {
    s.boundary.kind == BoundaryKind::Free
}

/// Frame drag keys: only for a free frame.
fn no_free_frame(s: &Scene) -> bool {
    free(s) || s.boundary.frame == FrameMotion::Fixed
}

pub const KIND: Key = Key::new(
    "boundary.kind",
    Kind::Choice(names::<BoundaryKind>),
    "free sheet, ends pinned or clamped to a frame, or a cantilever (clamped at s = 0 along +x, \
     free at s = L; no frame keys)",
)
.default("\"free\"");
pub const FRAME_SPAN: Key = Key::quantity(
    "boundary.frame_span",
    D::Length,
    "distance between the frame's attachment points (shorter than the sheet: starts buckled)",
)
.positive()
.derived("the sheet length")
.plausible(1e-5, 0.1, "mm")
.unused_when(free);
pub const FRAME: Key = Key::new(
    "boundary.frame",
    Kind::Choice(names::<FrameMotion>),
    "the frame held still (thrust is reported) or free to swim",
)
.default("\"fixed\"")
.dynamics_only()
.unused_when(free);
pub const FRAME_LENGTH: Key = Key::quantity(
    "boundary.frame_length",
    D::Length,
    "free frame: length of the rigid slender rod that models its drag",
)
.positive()
.derived("the frame span")
.dynamics_only()
.plausible(1e-5, 0.1, "mm")
.unused_when(no_free_frame);
pub const FRAME_RADIUS: Key = Key::quantity(
    "boundary.frame_radius",
    D::Length,
    "free frame: effective radius of that rod",
)
.positive()
.derived("a quarter of the sheet width")
.dynamics_only()
.plausible(1e-7, 0.1, "mm")
.unused_when(no_free_frame);
pub const ORIENTATION: Key = Key::new(
    "boundary.orientation",
    Kind::Choice(names::<Orientation>),
    "free sheets in statics: turn until the net torque vanishes, or hold the mean slope at zero",
)
.default("\"torque-balance\"")
.unused_when(|s| !free(s));

pub const SECTION: Section = Section {
    name: "boundary",
    doc: "How the sheet is held.",
    required: false,
    keys: &[
        KIND,
        FRAME_SPAN,
        FRAME,
        FRAME_LENGTH,
        FRAME_RADIUS,
        ORIENTATION,
    ],
};

pub fn read(r: &Reader, sheet: &Sheet) -> Result<BoundarySpec, SceneError> {
    let kind = r.required_choice::<BoundaryKind>(&KIND)?;
    if kind == BoundaryKind::Cantilever {
        for key in [&FRAME_SPAN, &FRAME, &FRAME_LENGTH, &FRAME_RADIUS] {
            if let Some(v) = r.get(key.key) {
                return Err(r.bad(
                    key.key,
                    v,
                    "a cantilever is clamped at s = 0 and free at s = L: it has no frame; \
                     remove the key, or use kind = \"clamped\" for a sheet on a frame",
                ));
            }
        }
    }
    let frame_span = r.quantity(&FRAME_SPAN)?;
    if let Some(span) = frame_span {
        if span > sheet.length * (1.0 + 1e-12) {
            return Err(r.bad(
                FRAME_SPAN.key,
                span,
                format!(
                    "longer than the sheet (length {} m): an inextensible sheet cannot span it",
                    sheet.length
                ),
            ));
        }
    }
    Ok(BoundarySpec {
        kind,
        frame_span,
        frame: r.required_choice(&FRAME)?,
        frame_length: r.quantity(&FRAME_LENGTH)?,
        frame_radius: r.quantity(&FRAME_RADIUS)?,
        orientation: r.required_choice(&ORIENTATION)?,
    })
}
