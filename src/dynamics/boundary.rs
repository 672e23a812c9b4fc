//! How the rod is held: free swimmer, or mounted on a rigid frame (DESIGN.md section 2).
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
}

impl Boundary {
    /// True when the frame exerts reactions R_0, R_N (extra unknowns).
    pub fn has_reactions(&self) -> bool {
        !matches!(self, Boundary::Free)
    }

    /// True when the ends are clamped (moment boundary from the clamp angle).
    pub fn clamped(&self) -> bool {
        matches!(
            self,
            Boundary::FixedFrame {
                ends: EndKind::Clamped,
                ..
            }
        )
    }
}
