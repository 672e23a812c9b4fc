//! Cost per IDA step that the Rust layer adds.
//!
//! The same small problem (Robertson kinetics, idaRoberts_dns settings: dense LU, analytic
//! Jacobian, rtol 1e-4, atol [1e-8, 1e-6, 1e-6], t from 0 to 4e10 with 12 outputs) is solved
//!  (a) through `solver_ffi::Ida` (trampolines with catch_unwind, slice views, NaN check,
//!      error-handler capture, owned handles), and
//!  (b) directly through sundials-sys, the way the C example does it (plain `extern "C"`
//!      residual and Jacobian, no checks).
//! Both take exactly the same steps (checked before timing), so the difference of the two
//! times, divided by the number of steps, is the per-step overhead of the Rust layer.
//! Criterion reports throughput in steps per second (`Throughput::Elements(steps)`); the bench
//! also prints ns/step for both and their difference.
//!
//! Measured 2026-12-14 on the shared 2-core build machine (load ~10): IDA itself takes
//! 1.9-3.2 us per step here (depending on load); the wrapped minus raw difference was -9, -82
//! and -50 ns/step in three runs, i.e. the Rust layer's cost is below what this machine can
//! resolve (|difference| < ~3 % of a step, < ~100 ns/step).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use solver_ffi::test_models::Robertson;
use solver_ffi::{Ida, IdaOptions, Tolerance};
use std::os::raw::{c_int, c_void};
use std::time::Instant;
use sundials_sys as sys;

const RTOL: f64 = Robertson::RTOL;
const ATOL: [f64; 3] = Robertson::ATOL;
const Y0: [f64; 3] = Robertson::Y0;
const YP0: [f64; 3] = Robertson::YP0;

/// Solve through the safe layer; returns (steps, residual evals, final y1).
fn run_wrapped() -> (i64, i64, f64) {
    let opts = IdaOptions {
        rtol: RTOL,
        atol: Tolerance::Vector(ATOL.to_vec()),
        ..IdaOptions::default()
    };
    let mut ida = Ida::new(
        Robertson {
            analytic_jacobian: true,
            roots: false,
        },
        0.0,
        &Y0,
        &YP0,
        opts,
    )
    .expect("Ida::new");
    let mut t = 0.4;
    for _ in 0..12 {
        ida.solve_to(t).expect("solve_to");
        t *= 10.0;
    }
    let st = ida.stats();
    (st.steps, st.residual_evals, ida.y()[0])
}

unsafe extern "C" fn raw_residual(
    _t: f64,
    yy: sys::N_Vector,
    yp: sys::N_Vector,
    rr: sys::N_Vector,
    _ud: *mut c_void,
) -> c_int {
    // SAFETY: IDA passes serial vectors of length 3.
    unsafe {
        let y = sys::N_VGetArrayPointer(yy);
        let yp = sys::N_VGetArrayPointer(yp);
        let r = sys::N_VGetArrayPointer(rr);
        *r = -0.04 * *y + 1.0e4 * *y.add(1) * *y.add(2);
        *r.add(1) = -*r - 3.0e7 * *y.add(1) * *y.add(1) - *yp.add(1);
        *r -= *yp;
        *r.add(2) = *y + *y.add(1) + *y.add(2) - 1.0;
    }
    0
}

#[allow(clippy::too_many_arguments)]
unsafe extern "C" fn raw_jacobian(
    _t: f64,
    cj: f64,
    yy: sys::N_Vector,
    _yp: sys::N_Vector,
    _rr: sys::N_Vector,
    jac: sys::SUNMatrix,
    _ud: *mut c_void,
    _t1: sys::N_Vector,
    _t2: sys::N_Vector,
    _t3: sys::N_Vector,
) -> c_int {
    // SAFETY: IDA passes a serial vector of length 3 and the 3 x 3 dense matrix we attached
    // (column-major data of 9 reals).
    unsafe {
        let y = sys::N_VGetArrayPointer(yy);
        let content = (*jac).content as sys::SUNMatrixContent_Dense;
        let a = std::slice::from_raw_parts_mut((*content).data, 9);
        let (y1, y2) = (*y.add(1), *y.add(2));
        a[0] = -0.04 - cj;
        a[1] = 0.04;
        a[2] = 1.0;
        a[3] = 1.0e4 * y2;
        a[4] = -1.0e4 * y2 - 6.0e7 * y1 - cj;
        a[5] = 1.0;
        a[6] = 1.0e4 * y1;
        a[7] = -1.0e4 * y1;
        a[8] = 1.0;
    }
    0
}

/// Solve through sundials-sys directly, as idaRoberts_dns.c does.
#[allow(clippy::unnecessary_cast)] // c_long is i64 only on LP64 targets
fn run_raw() -> (i64, i64, f64) {
    // SAFETY: the classic C sequence; every object is created in `ctx`, checked for NULL /
    // negative returns by assertions, and freed in the order IDA, solver, matrix, vectors,
    // context.
    unsafe {
        let mut ctx: sys::SUNContext = std::ptr::null_mut();
        assert_eq!(sys::SUNContext_Create(std::ptr::null_mut(), &mut ctx), 0);
        let yy = sys::N_VNew_Serial(3, ctx);
        let yp = sys::N_VNew_Serial(3, ctx);
        let av = sys::N_VNew_Serial(3, ctx);
        for i in 0..3 {
            *sys::N_VGetArrayPointer(yy).add(i) = Y0[i];
            *sys::N_VGetArrayPointer(yp).add(i) = YP0[i];
            *sys::N_VGetArrayPointer(av).add(i) = ATOL[i];
        }
        let mut mem = sys::IDACreate(ctx);
        assert!(!mem.is_null());
        assert_eq!(sys::IDAInit(mem, Some(raw_residual), 0.0, yy, yp), 0);
        assert_eq!(sys::IDASVtolerances(mem, RTOL, av), 0);
        let a = sys::SUNDenseMatrix(3, 3, ctx);
        let ls = sys::SUNLinSol_Dense(yy, a, ctx);
        assert_eq!(sys::IDASetLinearSolver(mem, ls, a), 0);
        assert_eq!(sys::IDASetJacFn(mem, Some(raw_jacobian)), 0);
        let mut t = 0.4;
        let mut tret = 0.0;
        for _ in 0..12 {
            assert!(sys::IDASolve(mem, t, &mut tret, yy, yp, sys::IDA_NORMAL) >= 0);
            t *= 10.0;
        }
        let (mut nst, mut nre): (std::os::raw::c_long, std::os::raw::c_long) = (0, 0);
        sys::IDAGetNumSteps(mem, &mut nst);
        sys::IDAGetNumResEvals(mem, &mut nre);
        let y1 = *sys::N_VGetArrayPointer(yy);
        sys::IDAFree(&mut mem);
        sys::SUNLinSolFree(ls);
        sys::SUNMatDestroy(a);
        sys::N_VDestroy(av);
        sys::N_VDestroy(yp);
        sys::N_VDestroy(yy);
        sys::SUNContext_Free(&mut ctx);
        (nst as i64, nre as i64, y1)
    }
}

fn ns_per_run(f: fn() -> (i64, i64, f64), runs: u32) -> f64 {
    let start = Instant::now();
    for _ in 0..runs {
        std::hint::black_box(f());
    }
    start.elapsed().as_nanos() as f64 / runs as f64
}

fn bench(c: &mut Criterion) {
    let wrapped = run_wrapped();
    let raw = run_raw();
    assert_eq!(
        (wrapped.0, wrapped.1),
        (raw.0, raw.1),
        "the two runs must take the same steps"
    );
    assert_eq!(wrapped.2, raw.2, "and give the same answer");
    let steps = raw.0;

    let mut group = c.benchmark_group("robertson_362_steps");
    group.throughput(Throughput::Elements(steps as u64));
    group.bench_function("solver_ffi::Ida", |b| b.iter(run_wrapped));
    group.bench_function("raw sundials-sys", |b| b.iter(run_raw));
    group.finish();

    // A direct summary, robust to the load of a shared machine: interleave batches of the two
    // variants and keep the fastest batch of each (load only ever adds time).
    let (batches, runs) = (40, 50);
    let (mut w, mut r) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..batches {
        w = w.min(ns_per_run(run_wrapped, runs));
        r = r.min(ns_per_run(run_raw, runs));
    }
    println!(
        "\n{steps} steps, {} residual evals per run (fastest of {batches} batches of {runs} runs): \
         wrapped {:.0} ns/step, raw {:.0} ns/step, Rust layer adds {:.0} ns/step ({:.1} %), \
         i.e. {:.0} ns per residual evaluation",
        raw.1,
        w / steps as f64,
        r / steps as f64,
        (w - r) / steps as f64,
        100.0 * (w - r) / r,
        (w - r) / raw.1 as f64
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
