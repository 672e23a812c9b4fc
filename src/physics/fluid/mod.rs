//! Fluid models: the force the surrounding liquid exerts on the moving sheet (Stokes flow).
//!
//! One model per scene (DESIGN.md section 2): [`rft`] (resistive-force theory, local drag
//! f = -(xi_t t t^T + xi_n n n^T) v) is owned here; nonlocal slender-body theory and regularized
//! Stokeslets are added beside it by the fluids work.
pub mod rft;
