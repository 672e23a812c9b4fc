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
//! SUNDIALS passes the same vector as input and output (z = a x + b z), so each operation first
//! sorts its vectors into "the same as z" and "another vector" (distinct `N_Vector`s never
//! overlap: each owns its own allocation) and then runs over slices, which the compiler
//! vectorizes; on raw pointers that might alias it could not (4.4 instructions per element of a
//! linear sum before, as many as `nvector_serial.c`). The arithmetic of each element is that of
//! the plain loop. The sums of squares of the weighted norms, which IDA takes several times a
//! step, run in 8 independent partial sums (`sum_of_squares`): a single running sum waits on
//! each addition's latency, 8 of them vectorize. They round differently from one running sum,
//! by a few units in the last place of the norm.
//!
//! # Vector width
//! The loops are compiled twice: for the baseline x86-64 (SSE2, two reals per instruction) and
//! for AVX2 (four), which the `*_wide` functions pick at run time when the CPU has it. The same operations
//! on each element, in the same order, and the partial sums keep their lanes: the results are
//! the same bit for bit; only the instruction count changes.
use std::os::raw::c_int;
use sundials_sys as sys;

/// # Safety
/// `v` must be a live serial N_Vector.
unsafe fn parts(v: sys::N_Vector) -> (*mut f64, usize) {
    let c = (*v).content as sys::N_VectorContent_Serial;
    ((*c).data, (*c).length as usize)
}

/// The data of `v`, read only.
///
/// # Safety
/// `v` must be a live serial N_Vector not written through another reference while the slice
/// lives.
unsafe fn read<'a>(v: sys::N_Vector) -> &'a [f64] {
    let (p, n) = parts(v);
    if n == 0 {
        return &[];
    }
    std::slice::from_raw_parts(p, n)
}

/// The data of `v`, written.
///
/// # Safety
/// `v` must be a live serial N_Vector with no other reference to its data while the slice lives.
unsafe fn write<'a>(v: sys::N_Vector) -> &'a mut [f64] {
    let (p, n) = parts(v);
    if n == 0 {
        return &mut [];
    }
    std::slice::from_raw_parts_mut(p, n)
}

/// Whether the CPU runs AVX2 (std caches the CPUID answer).
#[inline(always)]
fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Defines `$wide`, which runs `$base` (an `#[inline(always)]` loop) compiled for AVX2 when
/// the CPU has it (`$avx2`, the same body with the feature enabled), else as compiled for the
/// baseline target.
macro_rules! widened {
    ($wide:ident, $avx2:ident, $base:ident, [$($gen:tt)*] ($($arg:ident: $ty:ty),*) -> $ret:ty) => {
        /// # Safety
        /// The CPU must support AVX2; the arguments as for the baseline function.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2")]
        unsafe fn $avx2<$($gen)*>($($arg: $ty),*) -> $ret {
            $base($($arg),*)
        }

        /// # Safety
        /// As for the baseline function.
        #[inline(always)]
        unsafe fn $wide<$($gen)*>($($arg: $ty),*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            if has_avx2() {
                // SAFETY: the CPU supports AVX2, checked just above.
                return $avx2($($arg),*);
            }
            $base($($arg),*)
        }
    };
}

fn same(a: sys::N_Vector, b: sys::N_Vector) -> bool {
    std::ptr::eq(a, b)
}

/// z_i = f(x_i) for z the same vector as x or another one.
///
/// # Safety
/// Live serial vectors of one length.
#[inline(always)]
unsafe fn map1(x: sys::N_Vector, z: sys::N_Vector, f: impl Fn(f64) -> f64) {
    if same(x, z) {
        for v in write(z) {
            *v = f(*v);
        }
    } else {
        for (v, &xi) in write(z).iter_mut().zip(read(x)) {
            *v = f(xi);
        }
    }
}

/// z_i = f(x_i, y_i) for z the same vector as x, y, both or neither.
///
/// # Safety
/// Live serial vectors of one length.
#[inline(always)]
unsafe fn map2(x: sys::N_Vector, y: sys::N_Vector, z: sys::N_Vector, f: impl Fn(f64, f64) -> f64) {
    match (same(x, z), same(y, z)) {
        (true, true) => {
            for v in write(z) {
                *v = f(*v, *v);
            }
        }
        (true, false) => {
            for (v, &yi) in write(z).iter_mut().zip(read(y)) {
                *v = f(*v, yi);
            }
        }
        (false, true) => {
            for (v, &xi) in write(z).iter_mut().zip(read(x)) {
                *v = f(xi, *v);
            }
        }
        (false, false) => {
            for ((v, &xi), &yi) in write(z).iter_mut().zip(read(x)).zip(read(y)) {
                *v = f(xi, yi);
            }
        }
    }
}

widened!(map1_wide, map1_avx2, map1, [F: Fn(f64) -> f64] (x: sys::N_Vector, z: sys::N_Vector, f: F) -> ());
widened!(map2_wide, map2_avx2, map2, [F: Fn(f64, f64) -> f64] (x: sys::N_Vector, y: sys::N_Vector, z: sys::N_Vector, f: F) -> ());
widened!(sum_of_squares_wide, sum_of_squares_avx2, sum_of_squares, [] (x: &[f64], w: &[f64], mask: Option<&[f64]>) -> f64);
widened!(combine_wide, combine_avx2, combine, [] (c: &[f64], x0: Option<&[f64]>, others: &[&[f64]], z: &mut [f64]) -> ());

// SAFETY (every operation below): SUNDIALS calls them only through the ops table of our vectors
// and their clones, with live serial vectors of one length, and no Rust reference to their data
// is alive during an IDA call (the owners' borrows end before it starts); the arrays of scalars
// and vectors hold `nv` entries.
unsafe extern "C" fn linear_sum(
    a: f64,
    x: sys::N_Vector,
    b: f64,
    y: sys::N_Vector,
    z: sys::N_Vector,
) {
    map2_wide(x, y, z, |xi, yi| a * xi + b * yi);
}

unsafe extern "C" fn constant(c: f64, z: sys::N_Vector) {
    write(z).fill(c);
}

unsafe extern "C" fn prod(x: sys::N_Vector, y: sys::N_Vector, z: sys::N_Vector) {
    map2_wide(x, y, z, |xi, yi| xi * yi);
}

unsafe extern "C" fn div(x: sys::N_Vector, y: sys::N_Vector, z: sys::N_Vector) {
    map2_wide(x, y, z, |xi, yi| xi / yi);
}

unsafe extern "C" fn scale(c: f64, x: sys::N_Vector, z: sys::N_Vector) {
    map1_wide(x, z, |xi| c * xi);
}

unsafe extern "C" fn abs(x: sys::N_Vector, z: sys::N_Vector) {
    map1_wide(x, z, f64::abs);
}

unsafe extern "C" fn inv(x: sys::N_Vector, z: sys::N_Vector) {
    map1_wide(x, z, |xi| 1.0 / xi);
}

unsafe extern "C" fn add_const(x: sys::N_Vector, b: f64, z: sys::N_Vector) {
    map1_wide(x, z, |xi| xi + b);
}

unsafe extern "C" fn dot_prod(x: sys::N_Vector, y: sys::N_Vector) -> f64 {
    let mut s = 0.0;
    for (&xi, &yi) in read(x).iter().zip(read(y)) {
        s += xi * yi;
    }
    s
}

unsafe extern "C" fn max_norm(x: sys::N_Vector) -> f64 {
    read(x).iter().fold(0.0, |m: f64, xi| m.max(xi.abs()))
}

/// sum_i (x_i w_i)^2 in 8 partial sums (entry i in sum i mod 8) added up in order at the end;
/// with a mask, over the entries whose mask entry is positive (the others add an exact zero).
#[inline(always)]
fn sum_of_squares(x: &[f64], w: &[f64], mask: Option<&[f64]>) -> f64 {
    let n = x.len();
    let full = n - n % 8;
    let mut lanes = [0.0f64; 8];
    for at in (0..full).step_by(8) {
        let xc: &[f64; 8] = x[at..at + 8].try_into().unwrap();
        let wc: &[f64; 8] = w[at..at + 8].try_into().unwrap();
        match mask {
            None => {
                for l in 0..8 {
                    let p = xc[l] * wc[l];
                    lanes[l] += p * p;
                }
            }
            Some(m) => {
                let mc: &[f64; 8] = m[at..at + 8].try_into().unwrap();
                for l in 0..8 {
                    let p = xc[l] * wc[l];
                    // p^2 where the mask is positive, +0 elsewhere: as a bit mask, which
                    // vectorizes (a select on the comparison compiled to a branch per entry).
                    let keep = 0u64.wrapping_sub(u64::from(mc[l] > 0.0));
                    lanes[l] += f64::from_bits((p * p).to_bits() & keep);
                }
            }
        }
    }
    for (l, i) in (full..n).enumerate() {
        if mask.is_none_or(|m| m[i] > 0.0) {
            let p = x[i] * w[i];
            lanes[l] += p * p;
        }
    }
    lanes.iter().sum()
}

unsafe extern "C" fn wrms_norm(x: sys::N_Vector, w: sys::N_Vector) -> f64 {
    let x = read(x);
    let w = read(w);
    (sum_of_squares_wide(x, w, None) / x.len() as f64).sqrt()
}

unsafe extern "C" fn wrms_norm_mask(x: sys::N_Vector, w: sys::N_Vector, id: sys::N_Vector) -> f64 {
    let (x, id) = (read(x), read(id));
    let w = read(w);
    (sum_of_squares_wide(x, w, Some(id)) / x.len() as f64).sqrt()
}

unsafe extern "C" fn min(x: sys::N_Vector) -> f64 {
    read(x).iter().fold(f64::MAX, |m, &xi| m.min(xi))
}

/// z = sum_i c_i x_i (SUNDIALS allows z to be x_0, no other x_i). Each entry is
/// c_0 x_0 + c_1 x_1 + ... added in that order; up to `FUSED` vectors it is done in one pass
/// over z, eight entries at a time, instead of one pass per vector.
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
    let (c, x) = (
        std::slice::from_raw_parts(c, nv),
        std::slice::from_raw_parts(x, nv),
    );
    if nv <= FUSED {
        let first_is_z = same(x[0], z);
        let mut others: [&[f64]; FUSED] = [&[]; FUSED];
        for (o, &xk) in others.iter_mut().zip(x).skip(1) {
            *o = read(xk);
        }
        let x0 = if first_is_z { None } else { Some(read(x[0])) };
        let z = write(z);
        combine_wide(c, x0, &others[1..nv], z);
        return 0;
    }
    map1(x[0], z, |x0| c[0] * x0);
    let z = write(z);
    for (&ck, &xk) in c.iter().zip(x).skip(1) {
        for (v, &xi) in z.iter_mut().zip(read(xk)) {
            *v += ck * xi;
        }
    }
    0
}

/// The most vectors [`linear_combination`] combines in one pass (IDA's predictor and
/// interpolation combine up to order + 1 = 6).
const FUSED: usize = 8;

/// z = c_0 x_0 + sum_k c_k others[k - 1], x_0 = z itself when `x0` is None.
#[inline(always)]
fn combine(c: &[f64], x0: Option<&[f64]>, others: &[&[f64]], z: &mut [f64]) {
    let n = z.len();
    let full = n - n % 8;
    for at in (0..full).step_by(8) {
        let zc: &mut [f64; 8] = (&mut z[at..at + 8]).try_into().unwrap();
        let base: [f64; 8] = match x0 {
            Some(x0) => x0[at..at + 8].try_into().unwrap(),
            None => *zc,
        };
        let mut acc = base.map(|v| c[0] * v);
        for (&ck, xk) in c[1..].iter().zip(others) {
            let xk: &[f64; 8] = xk[at..at + 8].try_into().unwrap();
            for (a, &xi) in acc.iter_mut().zip(xk) {
                *a += ck * xi;
            }
        }
        *zc = acc;
    }
    for i in full..n {
        let mut a = c[0] * x0.map_or(z[i], |x0| x0[i]);
        for (&ck, xk) in c[1..].iter().zip(others) {
            a += ck * xk[i];
        }
        z[i] = a;
    }
}

/// z_j = a_j x + y_j (z_j may be y_j).
unsafe extern "C" fn scale_add_multi(
    nv: c_int,
    a: *mut f64,
    x: sys::N_Vector,
    y: *mut sys::N_Vector,
    z: *mut sys::N_Vector,
) -> c_int {
    let nv = nv.max(0) as usize;
    if nv == 0 {
        return 0;
    }
    let a = std::slice::from_raw_parts(a, nv);
    let y = std::slice::from_raw_parts(y, nv);
    let z = std::slice::from_raw_parts(z, nv);
    for j in 0..nv {
        let aj = a[j];
        map2_wide(x, y[j], z[j], |xi, yi| aj * xi + yi);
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

#[cfg(test)]
mod tests {
    use crate::handle::{Context, Vector};
    use sundials_sys as sys;

    fn values(n: usize, scale: f64) -> Vec<f64> {
        (0..n)
            .map(|i| scale * ((i as f64) * 0.37 - 2.0).sin())
            .collect()
    }

    /// The operations through SUNDIALS' dispatch (the ops table of our vectors), with the output
    /// distinct from the inputs and the same as each, against the formulas on plain slices; 19
    /// entries: two blocks of 8 and a remainder.
    #[test]
    fn operations_match_their_formulas_whether_or_not_the_output_is_an_input() {
        let ctx = Context::new().unwrap();
        let n = 19;
        let (xs, ys) = (values(n, 1.5), values(n, -0.7));
        let new = |v: &[f64]| Vector::from_slice(v, &ctx).unwrap();
        let (a, b) = (0.3, -1.7);
        let sum: Vec<f64> = xs.iter().zip(&ys).map(|(x, y)| a * x + b * y).collect();
        // SAFETY (every call below): live serial vectors of one length made in `ctx`.
        unsafe {
            let (x, y, z) = (new(&xs), new(&ys), new(&[0.0; 19]));
            sys::N_VLinearSum(a, x.as_raw(), b, y.as_raw(), z.as_raw());
            assert_eq!(z.as_slice(), &sum[..]);
            let (x, y) = (new(&xs), new(&ys));
            sys::N_VLinearSum(a, x.as_raw(), b, y.as_raw(), x.as_raw());
            assert_eq!(x.as_slice(), &sum[..]);
            let (x, y) = (new(&xs), new(&ys));
            sys::N_VLinearSum(a, x.as_raw(), b, y.as_raw(), y.as_raw());
            assert_eq!(y.as_slice(), &sum[..]);

            // z = c0 x0 + c1 x1 + c2 x2, z distinct and z = x0.
            let c = [0.5, -2.0, 3.0];
            let zs = values(n, 0.9);
            let combo: Vec<f64> = (0..n)
                .map(|i| c[0] * xs[i] + c[1] * ys[i] + c[2] * zs[i])
                .collect();
            for in_place in [false, true] {
                let (x0, x1, x2, out) = (new(&xs), new(&ys), new(&zs), new(&[0.0; 19]));
                let mut vs = [x0.as_raw(), x1.as_raw(), x2.as_raw()];
                let mut cs = c;
                let target = if in_place { x0.as_raw() } else { out.as_raw() };
                assert_eq!(
                    sys::N_VLinearCombination(3, cs.as_mut_ptr(), vs.as_mut_ptr(), target),
                    0
                );
                let got = if in_place {
                    x0.as_slice()
                } else {
                    out.as_slice()
                };
                assert_eq!(got, &combo[..], "in place: {in_place}");
            }

            // Weighted RMS norms, with and without a mask, against a plain sum.
            let (x, w) = (new(&xs), new(&values(n, 2.0)));
            let mask: Vec<f64> = (0..n).map(|i| f64::from(u8::from(i % 3 != 0))).collect();
            let id = new(&mask);
            let ws = w.as_slice();
            let plain = |keep: &dyn Fn(usize) -> bool| {
                let s: f64 = (0..n)
                    .filter(|&i| keep(i))
                    .map(|i| (xs[i] * ws[i]).powi(2))
                    .sum();
                (s / n as f64).sqrt()
            };
            let norm = sys::N_VWrmsNorm(x.as_raw(), w.as_raw());
            let masked = sys::N_VWrmsNormMask(x.as_raw(), w.as_raw(), id.as_raw());
            // Partial sums round differently from one running sum: a few units in the last place.
            assert!((norm / plain(&|_| true) - 1.0).abs() < 1e-14, "{norm}");
            assert!(
                (masked / plain(&|i| mask[i] > 0.0) - 1.0).abs() < 1e-14,
                "{masked}"
            );
        }
    }

    /// The masked sum of squares against its definition: entry i in lane i mod 8, masked-out
    /// entries adding nothing (even non-finite ones), lanes added in order; bit for bit.
    #[test]
    fn masked_sum_of_squares_is_its_lane_by_lane_definition() {
        let n = 61;
        let (mut xs, ws) = (values(n, 1.5), values(n, 3.1));
        let mask: Vec<f64> = (0..n).map(|i| f64::from(u8::from(i % 3 != 0))).collect();
        xs[3] = f64::NAN;
        xs[9] = f64::INFINITY;
        let mut lanes = [0.0f64; 8];
        for i in 0..n {
            if mask[i] > 0.0 {
                lanes[i % 8] += (xs[i] * ws[i]).powi(2);
            }
        }
        let expected: f64 = lanes.iter().sum();
        let got = super::sum_of_squares(&xs, &ws, Some(&mask));
        assert_eq!(got.to_bits(), expected.to_bits(), "{got} vs {expected}");
    }

    /// The AVX2 build of the loops against the baseline one, bit for bit (where the CPU has
    /// AVX2; elsewhere only the baseline runs and there is nothing to compare).
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn avx2_loops_give_the_baseline_bits() {
        if !super::has_avx2() {
            return;
        }
        let ctx = Context::new().unwrap();
        let n = 453;
        let (xs, ys, ws) = (values(n, 1.5), values(n, -0.7), values(n, 3.1));
        let mask: Vec<f64> = (0..n).map(|i| f64::from(u8::from(i % 3 != 0))).collect();
        let new = |v: &[f64]| Vector::from_slice(v, &ctx).unwrap();
        // SAFETY: live serial vectors of one length made in `ctx`, on a CPU with AVX2.
        unsafe {
            let (x, y) = (new(&xs), new(&ys));
            let (z_base, z_wide) = (new(&[0.0; 453]), new(&[0.0; 453]));
            super::map2(x.as_raw(), y.as_raw(), z_base.as_raw(), |a, b| {
                0.3 * a - 1.7 * b
            });
            super::map2_avx2(x.as_raw(), y.as_raw(), z_wide.as_raw(), |a, b| {
                0.3 * a - 1.7 * b
            });
            assert_eq!(z_base.as_slice(), z_wide.as_slice());
            super::map1(x.as_raw(), z_base.as_raw(), |a| 1.0 / a);
            super::map1_avx2(x.as_raw(), z_wide.as_raw(), |a| 1.0 / a);
            assert_eq!(z_base.as_slice(), z_wide.as_slice());
            for m in [None, Some(&mask[..])] {
                let base = super::sum_of_squares(&xs, &ws, m);
                let wide = super::sum_of_squares_avx2(&xs, &ws, m);
                assert_eq!(base.to_bits(), wide.to_bits(), "mask: {}", m.is_some());
            }
            let c = [0.5, -2.0, 3.0, 0.25, -1.5, 0.75];
            let others = [&ys[..], &ws[..], &mask[..], &xs[..], &ys[..]];
            let (mut base, mut wide) = (vec![0.0; n], vec![0.0; n]);
            super::combine(&c, Some(&xs), &others, &mut base);
            super::combine_avx2(&c, Some(&xs), &others, &mut wide);
            assert_eq!(base, wide);
        }
    }
}
