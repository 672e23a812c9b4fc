//! physics (to be filled).
