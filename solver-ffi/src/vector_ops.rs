//! Compiled-here replacements for the serial `N_Vector` operations IDA spends its time in.
//!
//! # Why
//! Debian's libsundials 6.4 is built without optimization: in a massless run of the rod (64
//! elements, one field period) `callgrind` counted 125 M of 315 M instructions inside
//! `libsundials_nvecserial` (linear sums, scalings, weighted RMS norms on some 450 reals, a
//! load and a store around every flop). An `N_Vector` carries its own table of operations, and
//! every vector IDA makes is a clone of one we created (`N_VClone` copies the table), so
//! replacing the entries of our vectors' tables moves all of IDA's vector arithmetic here.
//!
//! # What
//! The same arithmetic as `nvector_serial.c` (same formulas, same order of summation within a
//! reduction up to the compiler's vectorization of the loops): `linearsum`, `const`, `prod`,
//! `div`, `scale`, `abs`, `inv`, `addconst`, `dotprod`, `maxnorm`, `wrmsnorm`,
//! `wrmsnormmask`, `min`, and the fused `linearcombination` and `scaleaddmulti` (which the
//! serial vector leaves unset, so that IDA's generic fallback would loop over `linearsum`).
//! Every operation works through raw pointers, because SUNDIALS passes the same vector as
//! input and output (z = a x + b z).
use std::os::raw::c_int;
use sundials_sys as sys;

/// # Safety
/// `v` must be a live serial N_Vector.
unsafe fn parts(v: sys::N_Vector) -> (*mut f64, usize) {
    let c = (*v).content as sys::N_VectorContent_Serial;
    ((*c).data, (*c).length as usize)
}

unsafe extern "C" fn linear_sum(
    a: f64,
    x: sys::N_Vector,
    b: f64,
    y: sys::N_Vector,
    z: sys::N_Vector,
) {
    let ((x, n), (y, _), (z, _)) = (parts(x), parts(y), parts(z));
    for i in 0..n {
        *z.add(i) = a * *x.add(i) + b * *y.add(i);
    }
}

unsafe extern "C" fn constant(c: f64, z: sys::N_Vector) {
    let (z, n) = parts(z);
    for i in 0..n {
        *z.add(i) = c;
    }
}

unsafe extern "C" fn prod(x: sys::N_Vector, y: sys::N_Vector, z: sys::N_Vector) {
    let ((x, n), (y, _), (z, _)) = (parts(x), parts(y), parts(z));
    for i in 0..n {
        *z.add(i) = *x.add(i) * *y.add(i);
    }
}

unsafe extern "C" fn div(x: sys::N_Vector, y: sys::N_Vector, z: sys::N_Vector) {
    let ((x, n), (y, _), (z, _)) = (parts(x), parts(y), parts(z));
    for i in 0..n {
        *z.add(i) = *x.add(i) / *y.add(i);
    }
}

unsafe extern "C" fn scale(c: f64, x: sys::N_Vector, z: sys::N_Vector) {
    let ((x, n), (z, _)) = (parts(x), parts(z));
    for i in 0..n {
        *z.add(i) = c * *x.add(i);
    }
}

unsafe extern "C" fn abs(x: sys::N_Vector, z: sys::N_Vector) {
    let ((x, n), (z, _)) = (parts(x), parts(z));
    for i in 0..n {
        *z.add(i) = (*x.add(i)).abs();
    }
}

unsafe extern "C" fn inv(x: sys::N_Vector, z: sys::N_Vector) {
    let ((x, n), (z, _)) = (parts(x), parts(z));
    for i in 0..n {
        *z.add(i) = 1.0 / *x.add(i);
    }
}

unsafe extern "C" fn add_const(x: sys::N_Vector, b: f64, z: sys::N_Vector) {
    let ((x, n), (z, _)) = (parts(x), parts(z));
    for i in 0..n {
        *z.add(i) = *x.add(i) + b;
    }
}

unsafe extern "C" fn dot_prod(x: sys::N_Vector, y: sys::N_Vector) -> f64 {
    let ((x, n), (y, _)) = (parts(x), parts(y));
    let mut s = 0.0;
    for i in 0..n {
        s += *x.add(i) * *y.add(i);
    }
    s
}

unsafe extern "C" fn max_norm(x: sys::N_Vector) -> f64 {
    let (x, n) = parts(x);
    let mut m: f64 = 0.0;
    for i in 0..n {
        m = m.max((*x.add(i)).abs());
    }
    m
}

unsafe extern "C" fn wrms_norm(x: sys::N_Vector, w: sys::N_Vector) -> f64 {
    let ((x, n), (w, _)) = (parts(x), parts(w));
    let mut s = 0.0;
    for i in 0..n {
        let p = *x.add(i) * *w.add(i);
        s += p * p;
    }
    (s / n as f64).sqrt()
}

unsafe extern "C" fn wrms_norm_mask(x: sys::N_Vector, w: sys::N_Vector, id: sys::N_Vector) -> f64 {
    let ((x, n), (w, _), (id, _)) = (parts(x), parts(w), parts(id));
    let mut s = 0.0;
    for i in 0..n {
        if *id.add(i) > 0.0 {
            let p = *x.add(i) * *w.add(i);
            s += p * p;
        }
    }
    (s / n as f64).sqrt()
}

unsafe extern "C" fn min(x: sys::N_Vector) -> f64 {
    let (x, n) = parts(x);
    let mut m = f64::MAX;
    for i in 0..n {
        m = m.min(*x.add(i));
    }
    m
}

/// z = sum_i c_i x_i.
unsafe extern "C" fn linear_combination(
    nv: c_int,
    c: *mut f64,
    x: *mut sys::N_Vector,
    z: sys::N_Vector,
) -> c_int {
    let nv = nv.max(0) as usize;
    if nv == 0 {
        return -1;
    }
    let (z, n) = parts(z);
    let (x0, _) = parts(*x);
    let c0 = *c;
    for i in 0..n {
        *z.add(i) = c0 * *x0.add(i);
    }
    for k in 1..nv {
        let (xk, _) = parts(*x.add(k));
        let ck = *c.add(k);
        for i in 0..n {
            *z.add(i) += ck * *xk.add(i);
        }
    }
    0
}

/// z_j = a_j x + y_j.
unsafe extern "C" fn scale_add_multi(
    nv: c_int,
    a: *mut f64,
    x: sys::N_Vector,
    y: *mut sys::N_Vector,
    z: *mut sys::N_Vector,
) -> c_int {
    let (x, n) = parts(x);
    for j in 0..nv.max(0) as usize {
        let (yj, _) = parts(*y.add(j));
        let (zj, _) = parts(*z.add(j));
        let aj = *a.add(j);
        for i in 0..n {
            *zj.add(i) = aj * *x.add(i) + *yj.add(i);
        }
    }
    0
}

/// Points the operations of the serial vector `v` (and of every clone made of it later) at the
/// functions above.
///
/// # Safety
/// `v` must be a live serial N_Vector whose ops table is its own.
pub(crate) unsafe fn install(v: sys::N_Vector) {
    let ops = &mut *(*v).ops;
    ops.nvlinearsum = Some(linear_sum);
    ops.nvconst = Some(constant);
    ops.nvprod = Some(prod);
    ops.nvdiv = Some(div);
    ops.nvscale = Some(scale);
    ops.nvabs = Some(abs);
    ops.nvinv = Some(inv);
    ops.nvaddconst = Some(add_const);
    ops.nvdotprod = Some(dot_prod);
    ops.nvmaxnorm = Some(max_norm);
    ops.nvwrmsnorm = Some(wrms_norm);
    ops.nvwrmsnormmask = Some(wrms_norm_mask);
    ops.nvmin = Some(min);
    ops.nvlinearcombination = Some(linear_combination);
    ops.nvscaleaddmulti = Some(scale_add_multi);
}
