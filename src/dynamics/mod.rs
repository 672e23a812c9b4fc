//! dynamics (to be filled).
