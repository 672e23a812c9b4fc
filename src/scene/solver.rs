//! `[solver]`: discretisation, tolerances and run length. The defaults give about 1e-6 relative
//! accuracy.
use super::boundary::BoundaryKind;
use super::keys::{names, Key, Kind, Section};
use super::reader::Reader;
use super::units::Dimension as D;
use super::{BoundarySpec, SceneError, Sheet};

#[derive(Debug, Clone, PartialEq)]
pub struct SolverSpec {
    /// Number of elements along the sheet (nodes = elements + 1).
    pub elements: usize,
    pub rtol: f64,
    pub atol: f64,
    pub periods: f64,
    pub frames_per_period: usize,
    pub statics_method: StaticsMethod,
    /// Seed Algorithm 1 step size N (default: from the stability bound).
    pub step_size: Option<f64>,
    /// Seed Algorithm 1 tolerance e on the change of w between iterations, relative to the
    /// largest |w| (also Newton's tolerance).
    pub tolerance: f64,
    /// Geometrically exact statics (theta(s) unknowns).
    pub large_deflection: bool,
    pub inertia: bool,
    /// Highest BDF order IDA may use (`[solver] max_order`, 1..=5); None: the default of
    /// [`crate::dynamics::driver::default_max_order`] (2 with rod inertia, 5 without).
    pub max_order: Option<usize>,
    /// The time integrator of a dynamics run (`[solver] method`).
    pub method: TimeIntegrator,
    /// Extrapolate the period map of a run with rod inertia to its fixed point
    /// (`[solver] extrapolate_period_map`, default false; see
    /// [`crate::dynamics::driver::period_map`]).
    pub extrapolate_period_map: bool,
    /// Start a run with the unsteady fluid from the massless periodic state and balance its
    /// memory states and drift speed in start-up periods before the run, or at the end of its
    /// periods 1 and 2 (`[solver] warm_start`, default true; see
    /// [`crate::dynamics::warm_start`]).
    pub warm_start: bool,
    /// With the warm start: at most this many loose-tolerance periods before the run, each
    /// ending with the periodic-memory balance (`[solver] start_up_periods`, default
    /// [`DEFAULT_START_UP_PERIODS`]; 0: the balances at the end of the run's periods 1 and 2
    /// instead; see [`crate::dynamics::warm_start::settle`]).
    pub start_up_periods: usize,
}

/// `[solver] method`: the time integrator a dynamics run asks for (the scene's choice; the
/// assembly hands it to the driver as its `IntegrationMethod`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TimeIntegrator {
    /// SUNDIALS IDA's variable-order BDF.
    #[default]
    Bdf,
    /// Radau IIA of order 5 (L-stable at order 5).
    Radau5,
}

crate::named_enum!(TimeIntegrator {
    Bdf => "bdf",
    Radau5 => "radau5",
});

/// `[solver] start_up_periods` when absent.
pub const DEFAULT_START_UP_PERIODS: usize = 12;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StaticsMethod {
    Newton,
    SeedRelaxation,
}

crate::named_enum!(StaticsMethod {
    Newton => "newton",
    SeedRelaxation => "seed-relaxation",
});

/// Largest accepted `[solver]` rtol, atol and tolerance (relative or scaled quantities: above
/// 0.1 an accepted step may be wrong by a tenth of the solution).
pub const MAX_TOLERANCE: f64 = 0.1;

pub const ELEMENTS: Key = Key::new(
    "solver.elements",
    Kind::Count {
        min: 8,
        max: i64::MAX,
    },
    "number of elements along the sheet (nodes = elements + 1)",
)
.default("100");
pub const RTOL: Key = Key::quantity("solver.rtol", D::Dimensionless, "IDA relative tolerance")
    .positive()
    .default("1e-6")
    .dynamics_only();
pub const ATOL: Key = Key::quantity(
    "solver.atol",
    D::Dimensionless,
    "IDA absolute tolerance on the node positions in m (atol/L on the angles, scaled alike for the other unknowns)",
)
.positive()
.default("1e-10")
.dynamics_only();
pub const PERIODS: Key = Key::quantity(
    "solver.periods",
    D::Dimensionless,
    "length of a dynamics run in field periods",
)
.positive()
.default("5")
.dynamics_only();
// The TWC analysis fits each node's first harmonic over a period: two frames alias the
// travelling wave onto a standing one, one leaves it undefined.
pub const FRAMES_PER_PERIOD: Key = Key::new(
    "solver.frames_per_period",
    Kind::Count {
        min: 3,
        max: i64::MAX,
    },
    "frames written per field period (at least 3 for the travelling-wave analysis)",
)
.default("10")
.dynamics_only();
pub const STATICS_METHOD: Key = Key::new(
    "solver.statics_method",
    Kind::Choice(names::<StaticsMethod>),
    "statics solver: Newton, or the seed's relaxation (Algorithm 1)",
)
.default("\"newton\"")
.statics_only();
pub const STEP_SIZE: Key = Key::quantity(
    "solver.step_size",
    D::Dimensionless,
    "seed Algorithm 1 step size N",
)
.positive()
.derived("from the stability bound")
.statics_only();
pub const TOLERANCE: Key = Key::quantity(
    "solver.tolerance",
    D::Dimensionless,
    "statics tolerance on the change of w between iterations, relative to the largest |w|",
)
.positive()
.default("1e-10")
.statics_only();
pub const LARGE_DEFLECTION: Key = Key::new(
    "solver.large_deflection",
    Kind::Bool,
    "geometrically exact statics (theta(s) unknowns)",
)
.derived("true for a frame span shorter than the sheet, false otherwise")
.statics_only();
pub const INERTIA: Key = Key::new(
    "solver.inertia",
    Kind::Bool,
    "rod inertia in the dynamics (needs [sheet] density)",
)
.default("false")
.dynamics_only();
pub const MAX_ORDER: Key = Key::new(
    "solver.max_order",
    Kind::Count { min: 1, max: 5 },
    "highest BDF order IDA may use",
)
.derived("2 with rod inertia, 5 without")
.dynamics_only();
pub const EXTRAPOLATE_PERIOD_MAP: Key = Key::new(
    "solver.extrapolate_period_map",
    Kind::Bool,
    "with rod inertia (a swimmer or a frame, not a cantilever), replace the state at the end of periods 4 and 7 by the extrapolated fixed point of the period map (the summary then reads only the periods after the last jump; off by default: with the default unsteady physics it delays the periodic state)",
)
.default("false")
.dynamics_only();
pub const WARM_START: Key = Key::new(
    "solver.warm_start",
    Kind::Bool,
    "with the unsteady fluid (a swimmer or a frame, not a cantilever), start from the massless run's periodic state with the memory states of its motion, and replace the memory states by their periodic response to a period's motion at the drift speed (and floating height) that balance its loads: at the end of each start-up period before the run (start_up_periods), or with start_up_periods = 0 at the end of the run's periods 1 and 2 (the summary then reads only the periods after period 2); false: start from rest",
)
.default("true")
.dynamics_only();
pub const START_UP_PERIODS: Key = Key::new(
    "solver.start_up_periods",
    Kind::Count { min: 0, max: 50 },
    "with the warm start: before the run, at most this many periods at rtol 1e-3 (the run's when looser), each ending with the periodic-memory balance, until a balance moves the drift speed (and a floating sheet's height) by less than 2e-3; the run starts from their end state with no replacement and reports them (JSON start_up); 0: the balances at the end of the run's periods 1 and 2 instead",
)
.default("12")
.dynamics_only();

pub const METHOD: Key = Key::new(
    "solver.method",
    Kind::Choice(names::<TimeIntegrator>),
    "time integrator: IDA's BDF, or Radau IIA of order 5 (L-stable; for the lightly damped inertial runs)",
)
.default("\"bdf\"")
.dynamics_only();

pub const SECTION: Section = Section {
    name: "solver",
    doc: "Discretisation, tolerances and run length (defaults: about 1e-6 relative accuracy).",
    required: false,
    keys: &[
        ELEMENTS,
        RTOL,
        ATOL,
        PERIODS,
        FRAMES_PER_PERIOD,
        STATICS_METHOD,
        STEP_SIZE,
        TOLERANCE,
        LARGE_DEFLECTION,
        INERTIA,
        MAX_ORDER,
        METHOD,
        EXTRAPOLATE_PERIOD_MAP,
        WARM_START,
        START_UP_PERIODS,
    ],
};

pub fn read(r: &Reader, sheet: &Sheet, boundary: &BoundarySpec) -> Result<SolverSpec, SceneError> {
    let span_short = boundary
        .frame_span
        .is_some_and(|s| s < sheet.length * (1.0 - 1e-12))
        && boundary.kind != BoundaryKind::Free;
    let large_deflection = r.boolean(&LARGE_DEFLECTION)?.unwrap_or(span_short);
    if span_short && !large_deflection {
        return Err(r.bad(
            LARGE_DEFLECTION.key,
            false,
            "a frame span shorter than the sheet starts buckled: it needs the large-deflection formulation",
        ));
    }
    let count = |k: &Key| r.count(k)?.ok_or_else(|| r.missing(k.key));
    let solver = SolverSpec {
        elements: count(&ELEMENTS)?,
        rtol: r.required(&RTOL)?,
        atol: r.required(&ATOL)?,
        periods: r.required(&PERIODS)?,
        frames_per_period: count(&FRAMES_PER_PERIOD)?,
        statics_method: r.required_choice(&STATICS_METHOD)?,
        step_size: r.quantity(&STEP_SIZE)?,
        tolerance: r.required(&TOLERANCE)?,
        large_deflection,
        inertia: r.boolean(&INERTIA)?.unwrap_or(false),
        max_order: match r.count(&MAX_ORDER)? {
            Some(q) if q > 5 => {
                return Err(r.bad(
                    MAX_ORDER.key,
                    q,
                    "IDA's BDF orders are 1 to 5 (2: A-stable, the default with inertia)",
                ))
            }
            q => q,
        },
        method: r.required_choice(&METHOD)?,
        extrapolate_period_map: r.boolean(&EXTRAPOLATE_PERIOD_MAP)?.unwrap_or(false),
        warm_start: r.boolean(&WARM_START)?.unwrap_or(true),
        start_up_periods: r
            .count(&START_UP_PERIODS)?
            .unwrap_or(DEFAULT_START_UP_PERIODS),
    };
    for (key, v) in [
        (&RTOL, solver.rtol),
        (&ATOL, solver.atol),
        (&TOLERANCE, solver.tolerance),
    ] {
        if v > MAX_TOLERANCE {
            return Err(r.bad(
                key.key,
                format!("{v:e}"),
                format!(
                    "must be at most {MAX_TOLERANCE}: a tolerance this loose lets the solver \
                     accept steps with errors of the size of the solution (results would be noise)"
                ),
            ));
        }
    }
    Ok(solver)
}
