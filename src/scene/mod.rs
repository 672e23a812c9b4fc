//! scene (to be filled).
