//! analysis (to be filled).
pub mod regime;
pub mod swim;
