//! io (to be filled).
