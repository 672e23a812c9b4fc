//! analysis (to be filled).
