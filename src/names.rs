//! The spellings of enum values in scene files and result files: one table per enum, read by the
//! scene parser and written into the provenance, so that what a file says is what it was given
//! (`model = "sbt-regularized"` is recorded as `"sbt-regularized"`).

/// An enum with a fixed spelling for each value.
pub trait Named: Copy + PartialEq + Sized + 'static {
    /// Every value with its spelling, in the order the error messages list them.
    const NAMES: &'static [(&'static str, Self)];

    /// The spelling of this value.
    fn name(self) -> &'static str;

    /// The value spelled `text`, if any.
    fn from_name(text: &str) -> Option<Self> {
        Self::NAMES
            .iter()
            .find(|(name, _)| *name == text)
            .map(|(_, v)| *v)
    }
}

/// Implements [`Named`] for a field-less enum from one list `Variant => "spelling"`: the table
/// and the (exhaustive) `name` match come from the same list, so every variant has exactly one
/// spelling.
#[macro_export]
macro_rules! named_enum {
    ($ty:ty { $($variant:ident => $name:literal),+ $(,)? }) => {
        impl $crate::names::Named for $ty {
            const NAMES: &'static [(&'static str, Self)] = &[$(($name, Self::$variant)),+];
            fn name(self) -> &'static str {
                match self {
                    $(Self::$variant => $name),+
                }
            }
        }
    };
}
