//! The `extern "C"` trampolines IDA calls (residual, Jacobian, roots, error handler) and the
//! state they share with [`crate::Ida`].
//!
//! Every trampoline runs the user code inside `std::panic::catch_unwind`, so no panic crosses
//! the FFI boundary. The outcome is turned into IDA's convention: 0 success, > 0 recoverable
//! (IDA retries with a smaller step), < 0 fatal (IDA stops). A panic or a fatal error is stored,
//! with the callback name and time, in [`CallbackData::failure`]; the IDA call that triggered it
//! then returns that error instead of IDA's generic failure code. IDA's own error messages,
//! which it would print on stderr, go to [`error_handler`] and are attached to the error.

use crate::error::{CallbackError, IdaError};
use crate::handle::{borrowed_slice, borrowed_slice_mut, MatrixLayout};
use crate::jacobian::MatrixView;
use crate::problem::DaeProblem;
use std::any::Any;
use std::ffi::CStr;
use std::os::raw::{c_char, c_int, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};
use sundials_sys as sys;

/// At most this many IDA warnings are kept.
const MAX_WARNINGS: usize = 64;

/// What IDA's `user_data` (and `eh_data`) points at.
pub(crate) struct CallbackData<P> {
    pub problem: P,
    pub n: usize,
    pub nroots: usize,
    pub layout: MatrixLayout,
    /// First fatal callback error or panic since the current IDA call began.
    pub failure: Option<IdaError>,
    /// Last recoverable callback error since the current IDA call began.
    pub last_recoverable: Option<String>,
    /// Last error message IDA reported through its error handler.
    pub ida_message: Option<String>,
    /// IDA warnings (code IDA_WARNING), oldest first, at most [`MAX_WARNINGS`].
    pub warnings: Vec<String>,
}

impl<P> CallbackData<P> {
    pub fn new(problem: P, n: usize, nroots: usize, layout: MatrixLayout) -> Self {
        CallbackData {
            problem,
            n,
            nroots,
            layout,
            failure: None,
            last_recoverable: None,
            ida_message: None,
            warnings: Vec::new(),
        }
    }

    /// Forget the outcome of the previous IDA call.
    pub fn begin_call(&mut self) {
        self.failure = None;
        self.last_recoverable = None;
        self.ida_message = None;
    }

    /// IDA's message and the last recoverable callback error, for [`IdaError::Ida::detail`].
    pub fn detail(&self) -> String {
        let mut parts = Vec::new();
        if let Some(m) = &self.ida_message {
            parts.push(m.clone());
        }
        if let Some(m) = &self.last_recoverable {
            parts.push(format!("last recoverable callback error: {m}"));
        }
        parts.join("; ")
    }

    /// Run `f` on the problem, catching panics, and convert the outcome to an IDA return code.
    fn guarded(
        &mut self,
        callback: &'static str,
        t: f64,
        f: impl FnOnce(&mut P) -> Result<(), CallbackError>,
    ) -> c_int {
        let problem = &mut self.problem;
        match catch_unwind(AssertUnwindSafe(|| f(problem))) {
            Ok(Ok(())) => 0,
            Ok(Err(CallbackError::Recoverable(message))) => {
                self.last_recoverable = Some(format!("{callback} at t = {t:e}: {message}"));
                1
            }
            Ok(Err(CallbackError::Fatal(message))) => {
                self.record(IdaError::CallbackFailed {
                    callback,
                    t,
                    message,
                });
                -1
            }
            Err(payload) => {
                self.record(IdaError::CallbackPanicked {
                    callback,
                    t,
                    message: panic_message(payload.as_ref()),
                });
                -1
            }
        }
    }

    fn record(&mut self, e: IdaError) {
        if self.failure.is_none() {
            self.failure = Some(e);
        }
    }
}

/// Text of a panic payload (`&str` or `String`, as `panic!` produces).
pub(crate) fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic with a non-string payload".to_string()
    }
}

/// First non-finite entry of `values`, if any. Checked after every residual, so the common case
/// (all finite) is one vectorized pass: v * 0 is 0 for a finite v and NaN for an infinite or
/// NaN one, and a sum of such terms is NaN exactly when one of them is.
fn first_non_finite(values: &[f64]) -> Option<(usize, f64)> {
    let mut lanes = [0.0f64; 8];
    let chunks = values.chunks_exact(8);
    let rest = chunks.remainder();
    for c in chunks {
        for (l, &v) in lanes.iter_mut().zip(c) {
            // v * 0 is 0 for a finite v and NaN for an infinite or NaN one.
            *l += v * 0.0;
        }
    }
    let all_finite = lanes.iter().chain(rest).all(|v| v.is_finite());
    if all_finite {
        return None;
    }
    values
        .iter()
        .copied()
        .enumerate()
        .find(|(_, v)| !v.is_finite())
}

/// IDAResFn.
pub(crate) unsafe extern "C" fn residual_trampoline<P: DaeProblem>(
    t: f64,
    yy: sys::N_Vector,
    yp: sys::N_Vector,
    rr: sys::N_Vector,
    user_data: *mut c_void,
) -> c_int {
    // SAFETY: `user_data` is the CallbackData<P> registered with IDASetUserData; it outlives the
    // IDA memory, and no Rust reference to it is alive while an IDA call runs.
    let data = unsafe { &mut *(user_data as *mut CallbackData<P>) };
    let n = data.n;
    // SAFETY: IDA passes three distinct serial vectors of length n; rr is ours to write.
    let (y, yp, r) = unsafe {
        (
            borrowed_slice(yy, n),
            borrowed_slice(yp, n),
            borrowed_slice_mut(rr, n),
        )
    };
    data.guarded("residual", t, |p| {
        p.residual(t, y, yp, r)?;
        match first_non_finite(r) {
            None => Ok(()),
            Some((i, v)) => Err(CallbackError::Recoverable(format!(
                "residual component {i} is {v}"
            ))),
        }
    })
}

/// IDALsJacFn.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe extern "C" fn jacobian_trampoline<P: DaeProblem>(
    t: f64,
    cj: f64,
    yy: sys::N_Vector,
    yp: sys::N_Vector,
    rr: sys::N_Vector,
    jac: sys::SUNMatrix,
    user_data: *mut c_void,
    _tmp1: sys::N_Vector,
    _tmp2: sys::N_Vector,
    _tmp3: sys::N_Vector,
) -> c_int {
    // SAFETY: as in `residual_trampoline`.
    let data = unsafe { &mut *(user_data as *mut CallbackData<P>) };
    let n = data.n;
    let layout = data.layout;
    // SAFETY: IDA passes live serial vectors of length n and the matrix we attached (of this
    // layout), exclusively for the duration of the call.
    let (y, yp, r, mut view) = unsafe {
        (
            borrowed_slice(yy, n),
            borrowed_slice(yp, n),
            borrowed_slice(rr, n),
            MatrixView::new(jac, n, layout),
        )
    };
    data.guarded("jacobian", t, |p| {
        if p.jacobian(t, cj, y, yp, r, &mut view)? {
            Ok(())
        } else {
            Err(CallbackError::Fatal(
                "returned Ok(false) although it provided a Jacobian when the solver was built"
                    .into(),
            ))
        }
    })
}

/// IDARootFn.
pub(crate) unsafe extern "C" fn roots_trampoline<P: DaeProblem>(
    t: f64,
    yy: sys::N_Vector,
    yp: sys::N_Vector,
    gout: *mut f64,
    user_data: *mut c_void,
) -> c_int {
    // SAFETY: as in `residual_trampoline`.
    let data = unsafe { &mut *(user_data as *mut CallbackData<P>) };
    let n = data.n;
    let nroots = data.nroots;
    // SAFETY: IDA passes live vectors of length n and an array of nrtfn = nroots reals.
    let (y, yp, g) = unsafe {
        (
            borrowed_slice(yy, n),
            borrowed_slice(yp, n),
            if nroots == 0 {
                &mut [][..]
            } else {
                std::slice::from_raw_parts_mut(gout, nroots)
            },
        )
    };
    data.guarded("roots", t, |p| p.roots(t, y, yp, g))
}

/// IDAErrHandlerFn: keep IDA's message instead of printing it on stderr.
pub(crate) unsafe extern "C" fn error_handler<P>(
    error_code: c_int,
    _module: *const c_char,
    function: *const c_char,
    msg: *mut c_char,
    eh_data: *mut c_void,
) {
    // SAFETY: `eh_data` is the same CallbackData<P> pointer as `user_data` (registered with
    // IDASetErrHandlerFn); IDA calls the handler only inside our IDA calls.
    let data = unsafe { &mut *(eh_data as *mut CallbackData<P>) };
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: IDA passes NUL-terminated strings valid during the call.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    // Formatting cannot realistically panic, but nothing may unwind into C.
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let message = format!("{}: {}", text(function), text(msg));
        if error_code == sys::IDA_WARNING {
            if data.warnings.len() < MAX_WARNINGS {
                data.warnings.push(message);
            }
        } else {
            data.ida_message = Some(message);
        }
    }));
}

#[cfg(test)]
mod tests {
    use super::first_non_finite;

    #[test]
    fn finds_the_first_non_finite_entry_in_the_chunks_and_the_remainder() {
        let finite: Vec<f64> = (0..21).map(|i| (i as f64 - 10.0) * 1e300).collect();
        assert_eq!(first_non_finite(&finite), None);
        assert_eq!(first_non_finite(&[]), None);
        for (at, bad) in [
            (0, f64::NAN),
            (7, f64::INFINITY),
            (13, f64::NEG_INFINITY),
            (20, f64::NAN),
        ] {
            let mut v = finite.clone();
            v[at] = bad;
            if at + 1 < v.len() {
                // A later one must not be reported first.
                v[at + 1] = f64::INFINITY;
            }
            let (i, x) = first_non_finite(&v).expect("a non-finite entry");
            assert_eq!(i, at, "entry {at}");
            assert!(!x.is_finite());
        }
    }
}
