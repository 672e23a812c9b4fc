//! IDA's options for the rod DAE: per-unknown absolute tolerances, the linear solver (banded or
//! dense), the highest BDF order and the differential/algebraic split.
use solver_ffi::{IdaOptions, LinearSolverKind, Tolerance};

use super::IntegrationSettings;
use crate::dynamics::condensed_solve::CondensedBandLu;
use crate::dynamics::radau::RadauOptions;
use crate::dynamics::rod::RodModel;

/// The time integrator of a dynamics run (the assembly maps the scene's `[solver] method`,
/// spelled in `scene::solver::TimeIntegrator`, onto it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum IntegrationMethod {
    /// SUNDIALS IDA: variable-order BDF (highest order [`default_max_order`]).
    #[default]
    Bdf,
    /// Radau IIA of order 5 ([`crate::dynamics::radau`]): L-stable at order 5.
    Radau5,
}

/// Per-unknown absolute tolerances: `atol` (m) for positions, atol/L for angles, atol/T_s for
/// velocities, atol/T_s^2 for accelerations, atol/(L T_s) for angular rates, (atol/L) EI/L^2
/// for forces (EI/L^2 is the rod's natural force scale) and that over L for the memory states
/// of the unsteady fluid (loads per length).
pub fn atol_vector(model: &RodModel, atol: f64, time_scale: f64) -> Vec<f64> {
    let l = model.layout;
    let len = model.length;
    let force = atol / len * model.bending.stiffness / (len * len);
    let mut a = vec![force; model.size()];
    for k in 0..=l.segments {
        a[l.x(k)] = atol;
        a[l.z(k)] = atol;
        a[l.vx(k)] = atol / time_scale;
        a[l.vz(k)] = atol / time_scale;
    }
    for j in 0..l.segments {
        a[l.theta(j)] = atol / len;
    }
    if l.inertia {
        for k in 0..=l.segments {
            a[l.ax(k)] = atol / (time_scale * time_scale);
            a[l.ax(k) + 1] = atol / (time_scale * time_scale);
        }
        for j in 0..l.segments {
            a[l.omega(j)] = atol / (len * time_scale);
        }
    }
    // Memory states of the unsteady fluid are loads per length.
    for k in 0..=l.segments {
        for i in 0..l.memory {
            a[l.memory(k, i)] = force / len;
        }
    }
    a
}

/// IDA's options for `model`: tolerances ([`atol_vector`]), the linear solver (the compiled
/// band LU of [`crate::dynamics::band_solve`] for a banded Jacobian, faer's dense LU otherwise),
/// the highest order, the differential/algebraic split.
pub fn ida_options(model: &mut RodModel, settings: &IntegrationSettings) -> IdaOptions {
    let (upper, lower) = model.bandwidths();
    // A nonlocal fluid couples every node to every other, and a free frame couples both ends
    // (its force balance holds R_0 and R_N): then the Jacobian is dense and faer factorizes it
    // (crate::dynamics::dense_lu, blocked LU: faster than SUNDIALS' unblocked dense LU).
    let linear_solver = if !model.is_banded() || upper + lower + 1 >= model.size() / 2 {
        // With the unsteady fluid the memory states are condensed out of the dense matrix too
        // (crate::dynamics::condensed_solve: faer then factorizes the rod's unknowns alone).
        match model.memory_condensation() {
            Some(Ok(structure)) => {
                LinearSolverKind::Custom(Box::new(CondensedBandLu::<f64>::new(structure)))
            }
            _ => LinearSolverKind::Custom(Box::new(
                crate::dynamics::dense_lu::FaerDenseLu::default(),
            )),
        }
    } else {
        // SUNDIALS' band LU is correct but slow in the Debian build (crate::dynamics::band_solve):
        // the same algorithm compiled here. With the unsteady fluid its memory states are
        // condensed out first (crate::dynamics::condensed_solve: the same Newton iterates, the
        // band of the rod alone); a pattern that cannot be condensed keeps the plain band LU.
        let solver: Box<dyn solver_ffi::RustBandLinearSolver> = match model.memory_condensation() {
            Some(Ok(structure)) => Box::new(CondensedBandLu::<f64>::new(structure)),
            _ => Box::new(crate::dynamics::band_solve::BandLu::default()),
        };
        LinearSolverKind::CustomBand {
            upper,
            lower,
            solver,
        }
    };
    IdaOptions {
        rtol: settings.rtol,
        atol: Tolerance::Vector(atol_vector(model, settings.atol, settings.time_scale)),
        linear_solver,
        max_steps: settings.max_steps.or(Some(100_000)),
        max_order: Some(settings.max_order as i32),
        differential: Some(model.layout.differential()),
        // The algebraic unknowns (velocities, internal forces) are functions of the differential
        // state and of theta': leaving them out of the local error test keeps BDF from treating
        // the O(h) noise of the derivative estimate as an error (they stay accurate because the
        // differential unknowns are).
        suppress_algebraic_in_error_test: true,
        ..IdaOptions::default()
    }
}

/// Radau's Jacobian reuse and kept step for the rod (RADAU5's THET, and QUOT1 and QUOT2): THET
/// 0.1, the value Hairer & Wanner suggest for a costly Jacobian (radau5.f's comments), in place
/// of RADAU5's 0.001. With the water's inertia Newton contracts at 0.02 to 0.1 per iteration even
/// with a fresh Jacobian (the rod's large rotations), so THET 0.001 re-evaluated the Jacobian
/// after 99 % of the steps. QUOT2 = 2 as Hairer suggests for large systems; QUOT1 = 0.5, below
/// his 0.99: with the Jacobian kept, a step the controller would shrink by less than half is
/// taken again at its size (it passed the error test) and the factorizations are kept. On the
/// Fig. 9 and Table 1 runs (rtol 1e-6) QUOT1 0.99, 0.9, 0.8, 0.7, 0.5 factorized 1036, 900,
/// 725, 650, 563 (Fig. 9) and 2190, 1929, 1724, 1587, 1513 (Table 1) times, with fewer
/// steps (1864 to 1804, 3535 to 3425), about 12 % more error-test failures, and the same speeds
/// to their scatter (within 3e-8 to 8e-8 of Radau's at rtol 1e-9). Measured with
/// `bench/unsteady_cost.py` (README "The cost of a step with the water's inertia", "A cheaper
/// Radau step"). Newton's tolerance stays RADAU5's: a fixed kappa = 0.1 saved a few iterations
/// at rtol 1e-6 but moved Fig. 9's speed at rtol 1e-9 by 1.4e-6.
const ROD_JACOBIAN_REUSE: f64 = 0.1;
const ROD_KEEP_STEP: (f64, f64) = (0.5, 2.0);

/// Radau's options for `model`: IDA's tolerances ([`atol_vector`]), the Jacobian's band (dense
/// where IDA's options choose the dense LU), and the error estimate over the differential
/// unknowns alone, as IDA's test with the algebraic unknowns suppressed.
pub fn radau_options(model: &mut RodModel, settings: &IntegrationSettings) -> RadauOptions {
    let (upper, lower) = model.bandwidths();
    let banded = model.is_banded() && upper + lower + 1 < model.size() / 2;
    let mut opts = RadauOptions::new(
        settings.rtol,
        atol_vector(model, settings.atol, settings.time_scale),
    );
    opts.bandwidths = banded.then_some((upper, lower));
    // The memory states condensed out of both stage systems, as out of IDA's, banded or dense (a
    // pattern that cannot be condensed keeps the whole matrix).
    opts.condensation = match model.memory_condensation() {
        Some(Ok(structure)) => Some(structure),
        _ => None,
    };
    opts.error_test = Some(model.layout.differential());
    opts.max_steps = settings.max_steps.map_or(100_000, |m| m.max(1) as u64);
    opts.jacobian_reuse = ROD_JACOBIAN_REUSE;
    opts.keep_step = ROD_KEEP_STEP;
    opts
}

/// The default highest BDF order (`[solver] max_order`): 2 for a rod with inertia, 5 (IDA's
/// own) without.
///
/// With inertia the rod's bending modes are lightly damped: the drag is proportional to the
/// mass, so every mode decays at the same rate xi_n / (2 rho A) (51 1/s on the submerged Fig. 10
/// sheet) while the highest frequency grows as n^2 (65 N^2 rad/s there), and its damping ratio
/// falls as 1/N^2 (7.8e-4 at 32 elements). Such eigenvalues lie outside the stability region of
/// BDF3..5; IDA, free to choose, runs at order 5 and holds its step down to stay stable on them,
/// so its steps grew 9.8k, 32k, 107k at 16, 32, 64 elements (3 periods, rtol 1e-6). BDF2 is
/// A-stable and damps the unresolved modes: 15.9k, 22.1k, 24.1k steps. Without inertia the rod
/// is overdamped (real eigenvalues) and the higher orders are cheaper.
pub fn default_max_order(inertia: bool) -> usize {
    if inertia {
        2
    } else {
        5
    }
}
