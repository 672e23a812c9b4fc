//! Errors of the IDA layer: callback errors reported by user code, and [`IdaError`], which maps
//! every IDA return code to its name and meaning (table from SUNDIALS 6.4 `ida.h` and the IDA
//! user guide, section "IDASolve" / "Optional output").

use std::os::raw::c_int;

/// Error a user callback (residual, Jacobian, roots) reports to the solver.
#[derive(Debug, Clone, PartialEq)]
pub enum CallbackError {
    /// IDA should retry with a smaller step (the trampoline returns a positive code).
    Recoverable(String),
    /// Integration must stop (the trampoline returns a negative code); the message reaches the
    /// caller as [`IdaError::CallbackFailed`].
    Fatal(String),
}

/// Everything that can go wrong in the safe IDA layer.
#[derive(thiserror::Error, Debug)]
pub enum IdaError {
    /// An IDA function returned a negative code. `detail` is the message IDA itself reported
    /// through its error handler (IDA's own stderr printing is silenced), possibly followed by the
    /// last recoverable callback error; empty when IDA said nothing.
    #[error("{call} failed at t = {t:e} with {name} ({code}): {meaning}{}", fmt_detail(.detail))]
    Ida {
        call: &'static str,
        code: i32,
        name: &'static str,
        meaning: &'static str,
        t: f64,
        detail: String,
    },
    /// A user callback panicked; the panic was caught before it could unwind into C.
    #[error("the {callback} callback panicked at t = {t:e}: {message}")]
    CallbackPanicked {
        callback: &'static str,
        t: f64,
        message: String,
    },
    /// A user callback returned [`CallbackError::Fatal`].
    #[error("the {callback} callback failed at t = {t:e}: {message}")]
    CallbackFailed {
        callback: &'static str,
        t: f64,
        message: String,
    },
    /// Inconsistent arguments (sizes, tolerances, bandwidths) detected before calling IDA.
    #[error("bad input: {0}")]
    BadInput(String),
    /// A SUNDIALS constructor returned NULL.
    #[error("allocation failed in {0}")]
    Allocation(&'static str),
}

fn fmt_detail(detail: &str) -> String {
    if detail.is_empty() {
        String::new()
    } else {
        format!(" [{detail}]")
    }
}

impl IdaError {
    /// The error of IDA call `call` that returned the negative code `rc` at time `t`, with the
    /// name and meaning of the code ([`return_code_info`]) and what IDA reported (`detail`).
    pub fn from_return_code(call: &'static str, rc: i32, t: f64, detail: String) -> IdaError {
        let (name, meaning) = return_code_info(rc);
        IdaError::Ida {
            call,
            code: rc,
            name,
            meaning,
            t,
            detail,
        }
    }
}

/// Name and meaning of an IDA return code (IDA 6.4 `ida.h`; meanings after the IDA user guide).
pub fn return_code_info(code: i32) -> (&'static str, &'static str) {
    use sundials_sys as s;
    match code as c_int {
        s::IDA_SUCCESS => ("IDA_SUCCESS", "successful return"),
        s::IDA_TSTOP_RETURN => ("IDA_TSTOP_RETURN", "the stop time was reached"),
        s::IDA_ROOT_RETURN => ("IDA_ROOT_RETURN", "a root of the event functions was found"),
        s::IDA_WARNING => ("IDA_WARNING", "IDA succeeded but issued a warning"),
        s::IDA_TOO_MUCH_WORK => (
            "IDA_TOO_MUCH_WORK",
            "the maximum number of internal steps was taken before reaching the output time",
        ),
        s::IDA_TOO_MUCH_ACC => (
            "IDA_TOO_MUCH_ACC",
            "the requested accuracy is below what the machine precision allows",
        ),
        s::IDA_ERR_FAIL => (
            "IDA_ERR_FAIL",
            "the error test failed repeatedly or with the minimum step size",
        ),
        s::IDA_CONV_FAIL => (
            "IDA_CONV_FAIL",
            "the nonlinear solver failed to converge repeatedly or with the minimum step size",
        ),
        s::IDA_LINIT_FAIL => (
            "IDA_LINIT_FAIL",
            "the linear solver's initialization function failed",
        ),
        s::IDA_LSETUP_FAIL => (
            "IDA_LSETUP_FAIL",
            "the linear solver's setup function failed unrecoverably (e.g. singular matrix or Jacobian callback error)",
        ),
        s::IDA_LSOLVE_FAIL => (
            "IDA_LSOLVE_FAIL",
            "the linear solver's solve function failed unrecoverably",
        ),
        s::IDA_RES_FAIL => (
            "IDA_RES_FAIL",
            "the residual function failed unrecoverably",
        ),
        s::IDA_REP_RES_ERR => (
            "IDA_REP_RES_ERR",
            "the residual function repeatedly returned a recoverable error",
        ),
        s::IDA_RTFUNC_FAIL => (
            "IDA_RTFUNC_FAIL",
            "the root function failed unrecoverably",
        ),
        s::IDA_CONSTR_FAIL => (
            "IDA_CONSTR_FAIL",
            "the inequality constraints could not be met",
        ),
        s::IDA_FIRST_RES_FAIL => (
            "IDA_FIRST_RES_FAIL",
            "the residual function failed recoverably on its first call",
        ),
        s::IDA_LINESEARCH_FAIL => (
            "IDA_LINESEARCH_FAIL",
            "the line search in the initial-condition calculation failed",
        ),
        s::IDA_NO_RECOVERY => (
            "IDA_NO_RECOVERY",
            "a recoverable callback error in the initial-condition calculation could not be recovered",
        ),
        s::IDA_NLS_INIT_FAIL => (
            "IDA_NLS_INIT_FAIL",
            "the nonlinear solver's init routine failed",
        ),
        s::IDA_NLS_SETUP_FAIL => (
            "IDA_NLS_SETUP_FAIL",
            "the nonlinear solver's setup routine failed",
        ),
        s::IDA_NLS_FAIL => (
            "IDA_NLS_FAIL",
            "the nonlinear solver failed unrecoverably",
        ),
        s::IDA_MEM_NULL => ("IDA_MEM_NULL", "the IDA memory block is NULL"),
        s::IDA_MEM_FAIL => ("IDA_MEM_FAIL", "a memory allocation failed"),
        s::IDA_ILL_INPUT => (
            "IDA_ILL_INPUT",
            "an input argument has an illegal value",
        ),
        s::IDA_NO_MALLOC => (
            "IDA_NO_MALLOC",
            "the IDA memory was not initialized by IDAInit",
        ),
        s::IDA_BAD_EWT => (
            "IDA_BAD_EWT",
            "an error weight became zero or negative (a component with zero absolute tolerance vanished)",
        ),
        s::IDA_BAD_K => ("IDA_BAD_K", "the requested derivative order is out of range"),
        s::IDA_BAD_T => ("IDA_BAD_T", "the requested time is outside the last step"),
        s::IDA_BAD_DKY => ("IDA_BAD_DKY", "the output vector for the derivative is NULL"),
        s::IDA_VECTOROP_ERR => ("IDA_VECTOROP_ERR", "a vector operation failed"),
        s::IDA_CONTEXT_ERR => ("IDA_CONTEXT_ERR", "the SUNContext is missing or invalid"),
        s::IDA_UNRECOGNIZED_ERROR => ("IDA_UNRECOGNIZED_ERROR", "an unknown error was encountered"),
        _ => ("IDA_UNKNOWN_CODE", "a return code this wrapper does not know"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_documented_code_has_its_own_name() {
        // The codes of ida.h 6.4: 0, 1, 2, 99, -1..-17, -20..-29, -99.
        let codes: Vec<i32> = [0, 1, 2, 99, -99]
            .into_iter()
            .chain(-17..=-1)
            .chain(-29..=-20)
            .collect();
        let mut names: Vec<&str> = codes.iter().map(|&c| return_code_info(c).0).collect();
        assert!(names.iter().all(|n| *n != "IDA_UNKNOWN_CODE"));
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), codes.len(), "two codes share a name");
        assert_eq!(return_code_info(-4).0, "IDA_CONV_FAIL");
        assert_eq!(return_code_info(-18).0, "IDA_UNKNOWN_CODE");
    }

    #[test]
    fn display_names_call_code_meaning_and_time() {
        let (name, meaning) = return_code_info(-1);
        let e = IdaError::Ida {
            call: "IDASolve",
            code: -1,
            name,
            meaning,
            t: 2.5,
            detail: "at t = 2.5, mxstep steps taken".into(),
        };
        let s = e.to_string();
        for part in [
            "IDASolve",
            "IDA_TOO_MUCH_WORK",
            "maximum number",
            "2.5e0",
            "mxstep",
        ] {
            assert!(s.contains(part), "{s:?} lacks {part:?}");
        }
    }
}
