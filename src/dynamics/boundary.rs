//! How the rod is held: free swimmer, or mounted on a rigid frame.
//!
//! See the module doc of [`crate::dynamics`] for the equations each boundary contributes.

/// End condition of a sheet mounted on a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndKind {
    /// Position fixed to the frame, free to turn (M = 0).
    Pinned,
    /// Position and tangent fixed to the frame (tangent angle = frame angle).
    Clamped,
}

/// How the rod is held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Boundary {
    /// Free swimmer: no external reactions, zero net force and torque.
    Free,
    /// Both ends on a rigid frame held still: node 0 at the origin, node N at (span, 0).
    FixedFrame {
        ends: EndKind,
        /// Distance between the attachment points, m (shorter than the sheet: it buckles).
        span: f64,
        /// Baumgarte rate k_b (1/s) of the velocity-level end constraint.
        stabilization_rate: f64,
    },
    /// Both ends on a rigid frame that swims with the sheet: node 0 is glued to the frame's
    /// reference point and node N to the point `span` further along +x. The frame translates;
    /// its orientation is held (the seed's Fig. 12 swimmer is kept upright by extra frames and
    /// the surface; the torque that holds it is not modelled). Its own drag is that of a rigid
    /// slender body moving with velocity V: `-diag(resistance) V`.
    FreeFrame {
        ends: EndKind,
        span: f64,
        stabilization_rate: f64,
        /// Frame resistance [c_x, c_z], N s/m (force per velocity along and across the frame).
        resistance: [f64; 2],
    },
    /// Clamped at s = 0 (node 0 at the origin, tangent along +x), free at s = L: the sheet as a
    /// cantilever (frequency response). R_0 is the clamp's reaction; R_N is kept as an unknown
    /// with the equation R_N = 0 so that the layout matches the framed sheets.
    Cantilever {
        /// Baumgarte rate k_b (1/s) of the clamp's position constraint.
        stabilization_rate: f64,
    },
}

impl Boundary {
    /// True when the frame exerts reactions R_0, R_N (extra unknowns).
    pub fn has_reactions(&self) -> bool {
        !matches!(self, Boundary::Free)
    }

    /// True when the s = 0 end is clamped (moment boundary from the clamp angle 0).
    pub fn clamped_at_start(&self) -> bool {
        matches!(self, Boundary::Cantilever { .. })
            || self
                .frame()
                .is_some_and(|(ends, _, _)| ends == EndKind::Clamped)
    }

    /// True when the s = L end is clamped.
    pub fn clamped_at_end(&self) -> bool {
        self.frame()
            .is_some_and(|(ends, _, _)| ends == EndKind::Clamped)
    }

    /// End kind, span and stabilization rate of a framed sheet (held or free frame).
    pub fn frame(&self) -> Option<(EndKind, f64, f64)> {
        match *self {
            Boundary::Free | Boundary::Cantilever { .. } => None,
            Boundary::FixedFrame {
                ends,
                span,
                stabilization_rate,
            }
            | Boundary::FreeFrame {
                ends,
                span,
                stabilization_rate,
                ..
            } => Some((ends, span, stabilization_rate)),
        }
    }
}
