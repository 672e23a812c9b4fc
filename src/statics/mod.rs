//! statics (to be filled).
