//! Robertson's chemical kinetics as a DAE, exactly as SUNDIALS' example `idaRoberts_dns`
//! (dense solver, analytic Jacobian, two event functions, rtol = 1e-4,
//! atol = [1e-8, 1e-6, 1e-6], outputs at t = 0.4, 4, ..., 4e10).
//!
//! Reference: the output published with SUNDIALS 6.4.1, `examples/ida/serial/idaRoberts_dns.out`
//! (installed by Debian's libsundials-dev as
//! /usr/share/doc/libsundials-dev/examples/ida/serial/idaRoberts_dns.out; same file in
//! github.com/LLNL/sundials at v6.4.1), and the rtol = 1e-8 solution at t = 4e10 hard-coded in
//! that example's `check_ans`.

#![allow(clippy::excessive_precision)] // reference digits copied verbatim from SUNDIALS

use solver_ffi::test_models::Robertson;
use solver_ffi::{Ida, IdaOptions, LinearSolverKind, OutcomeKind, Tolerance};

/// (t, y1, y2, y3) at the output times, from idaRoberts_dns.out (SUNDIALS 6.4.1).
const REFERENCE_OUTPUTS: [[f64; 4]; 12] = [
    [4.0000e-01, 9.8517e-01, 3.3864e-05, 1.4794e-02],
    [4.0000e+00, 9.0553e-01, 2.2406e-05, 9.4452e-02],
    [4.0000e+01, 7.1579e-01, 9.1838e-06, 2.8420e-01],
    [4.0000e+02, 4.5044e-01, 3.2218e-06, 5.4956e-01],
    [4.0000e+03, 1.8320e-01, 8.9444e-07, 8.1680e-01],
    [4.0000e+04, 3.8992e-02, 1.6221e-07, 9.6101e-01],
    [4.0000e+05, 4.9369e-03, 1.9842e-08, 9.9506e-01],
    [4.0000e+06, 5.1674e-04, 2.0684e-09, 9.9948e-01],
    [4.0000e+07, 5.2009e-05, 2.0805e-10, 9.9995e-01],
    [4.0000e+08, 5.2012e-06, 2.0805e-11, 9.9999e-01],
    [4.0000e+09, 5.1850e-07, 2.0740e-12, 1.0000e+00],
    [4.0000e+10, 4.8641e-08, 1.9456e-13, 1.0000e+00],
];

/// Root events from idaRoberts_dns.out: (t, rootsfound).
const REFERENCE_ROOTS: [(f64, [i32; 2]); 2] = [(2.6402e-01, [0, 1]), (2.0788e+07, [-1, 0])];

const RTOL: f64 = 1e-4;
const ATOL: [f64; 3] = [1e-8, 1e-6, 1e-6];

#[test]
fn robertson_matches_sundials_published_output() {
    let opts = IdaOptions {
        rtol: RTOL,
        atol: Tolerance::Vector(ATOL.to_vec()),
        linear_solver: LinearSolverKind::Dense,
        ..IdaOptions::default()
    };
    let mut ida = Ida::new(
        Robertson::example(),
        0.0,
        &Robertson::Y0,
        &Robertson::YP0,
        opts,
    )
    .unwrap();

    let mut outputs = Vec::new();
    let mut roots = Vec::new();
    let mut t_out = 0.4;
    while outputs.len() < REFERENCE_OUTPUTS.len() {
        let outcome = ida.solve_to(t_out).unwrap();
        let y = ida.y().to_vec();
        let st = ida.stats();
        println!(
            "{:10.4e} {:12.4e} {:12.4e} {:12.4e} | {:3} {} {:12.4e} {:?}",
            outcome.t, y[0], y[1], y[2], st.steps, st.last_order, st.last_step, outcome.kind
        );
        match outcome.kind {
            OutcomeKind::Root(info) => roots.push((outcome.t, info)),
            OutcomeKind::Reached => {
                outputs.push((outcome.t, y));
                t_out *= 10.0;
            }
            OutcomeKind::StopTime => panic!("no stop time was set"),
        }
    }
    let st = ida.stats();
    println!("{st:?}");
    assert_published_statistics(&st);

    // Tolerance: both runs are IDA 6.4.1 on the same problem with the same tolerances, so they
    // agree to within the local error tolerance IDA enforces, rtol |y| + atol_i, plus the
    // rounding of the published 5-digit values (half a unit in the 5th digit, 5e-5 |ref|).
    for ((t, y), reference) in outputs.iter().zip(REFERENCE_OUTPUTS.iter()) {
        assert!((t - reference[0]).abs() <= 1e-12 * reference[0]);
        for i in 0..3 {
            let r = reference[i + 1];
            let tol = RTOL * r.abs() + ATOL[i] + 5e-5 * r.abs();
            assert!(
                (y[i] - r).abs() <= tol,
                "t = {t:e}: y{} = {:e}, reference {r:e} (tolerance {tol:e})",
                i + 1,
                y[i]
            );
        }
    }

    assert_published_roots(&roots);

    // The example's own check_ans(): the rtol = 1e-8 reference at t = 4e10 with weights
    // 1 / (rtol |ref| + 10 atol); the WRMS error must be below 1.
    let reference = [
        5.2083474251394888e-08,
        2.0833390772616859e-13,
        9.9999994791631752e-01,
    ];
    let y = &outputs.last().unwrap().1;
    let wrms = ((0..3)
        .map(|i| ((y[i] - reference[i]) / (RTOL * reference[i].abs() + 10.0 * ATOL[i])).powi(2))
        .sum::<f64>()
        / 3.0)
        .sqrt();
    println!("check_ans WRMS error = {wrms:.3}");
    assert!(wrms < 1.0, "check_ans WRMS error {wrms}");
}

/// The run's counters against the "Final Statistics" of the published .out file.
fn assert_published_statistics(st: &solver_ffi::IdaStats) {
    // "Final Statistics" of the same .out file. Linked against the very library the reference
    // was produced with, the wrapper must make IDA take exactly the same path (same options,
    // same Jacobian, same residual arithmetic); on another SUNDIALS version only the values
    // above are compared.
    if solver_ffi::sundials_version() == "6.4.1" {
        assert_eq!(
            (
                st.steps,
                st.residual_evals,
                st.jacobian_evals,
                st.nonlinear_iters
            ),
            (362, 537, 60, 537)
        );
        assert_eq!(
            (
                st.error_test_failures,
                st.nonlinear_conv_failures,
                st.root_evals
            ),
            (15, 5, 404)
        );
    }
}

/// The root events against the published ones.
fn assert_published_roots(roots: &[(f64, Vec<i32>)]) {
    // Root times: IDA locates roots to within about 100 u |t| (its root-finding tolerance) of
    // its own interpolant, which carries the integration error rtol; the published times have 5
    // digits. So |t - ref| <= (rtol + 5e-5) |ref|.
    assert_eq!(roots.len(), REFERENCE_ROOTS.len(), "roots found: {roots:?}");
    for ((t, info), (t_ref, info_ref)) in roots.iter().zip(REFERENCE_ROOTS.iter()) {
        assert_eq!(info.as_slice(), info_ref.as_slice());
        assert!(
            (t - t_ref).abs() <= (RTOL + 5e-5) * t_ref,
            "root at {t:e}, reference {t_ref:e}"
        );
    }
}
