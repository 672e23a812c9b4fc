//! What produced a result file (the root attribute `run_kind`) and what indexes its frames.
use crate::names::Named;

/// What produced a result file; decides what indexes the frames.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunKind {
    /// Equilibrium shapes, one frame per field direction (frames indexed by field angle).
    Statics,
    /// Time integration, one frame per output time (frames indexed by time).
    Dynamics,
    /// A parameter sweep: frames (if any) are indexed by the sweep point, results in /analysis.
    Sweep,
    /// A simulated path following (`magsheet track`): no frames, the trajectory in /analysis.
    Track,
    /// The fluid velocity on a plane around a Stokeslet run (`magsheet flow`): no frames, the
    /// velocities in /flow, indexed by the run's frame times.
    Flow,
    /// A frequency response (`magsheet response -o`): no frames, one row per drive frequency
    /// in /analysis/response.
    Response,
}

crate::named_enum!(RunKind {
    Statics => "statics",
    Dynamics => "dynamics",
    Sweep => "sweep",
    Track => "track",
    Flow => "flow",
    Response => "response",
});

impl RunKind {
    /// The value of the root attribute `run_kind` (its [`Named`] spelling).
    pub fn as_str(self) -> &'static str {
        self.name()
    }

    /// Parses the root attribute `run_kind`.
    pub fn parse(text: &str) -> Option<RunKind> {
        RunKind::from_name(text)
    }

    /// The value of the root attribute `frame_axis`: which frame dataset orders the frames.
    pub fn frame_axis(self) -> &'static str {
        match self {
            RunKind::Statics => "field_angle",
            RunKind::Dynamics => "time",
            RunKind::Sweep => "index",
            RunKind::Track => "time",
            RunKind::Flow => "time",
            RunKind::Response => "frequency",
        }
    }
}
