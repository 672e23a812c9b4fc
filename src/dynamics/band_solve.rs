//! LU factorization with partial pivoting of a band matrix in compact storage (LAPACK's
//! `dgbtf2` / `dgbtrs` layout), the linear solver of the rod DAE: IDA's Newton iteration
//! ([`BandLu`] as a [`solver_ffi::RustBandLinearSolver`]) and the consistent initial conditions
//! ([`BandLu::factor`] on the band-stored correction matrix).
//!
//! # Why not SUNDIALS' band LU
//! The rod's iteration matrix has some 450 (massless) to 700 (inertial) unknowns at 64 elements
//! and half-bandwidths <= 8. SUNDIALS' `SUNDlsMat_bandGBTRF/GBTRS` do the same arithmetic as
//! here, but the Debian build of libsundials 6.4 is compiled without optimization (every loop
//! variable lives on the stack: `perf annotate` shows a load and a store around each
//! multiply-add), and the back-substitution alone took 42 to 56 % of a run's time. This is the
//! same algorithm, compiled with the crate: the L and U columns are contiguous, the solve runs
//! over them with multiply-adds and no divisions (the reciprocal pivots are kept).
//!
//! # Storage and algorithm
//! A has lower bandwidth kl and upper bandwidth ku. Row interchanges of partial pivoting widen
//! U's upper bandwidth to kv = kl + ku, so each column j stores rows j - kv ..= j + kl:
//! `ab[j * ldab + kv + i - j]` holds A(i, j), ldab = 2 kl + ku + 1. Column j of the
//! factorization: pick the largest |A(j + p, j)|, p <= kl, swap rows j and j + p over the
//! columns the band reaches, scale the multipliers, rank-1 update of the trailing band. The
//! solve applies the interchanges and L column by column (forward), then U (backward), as
//! `dgbtrs` does. Work O(n kl (kl + ku)) to factor, O(n (2 kl + ku)) per solve.
//!
//! # Fixed lengths
//! The multiply-add loops are short (7 to 21 entries at the rod's bandwidths), so their length
//! is fixed at compile time wherever it is known: each length up to 32 has its own unrolled
//! copy of y -= a x (`sub_scaled`) for the elimination. The forward substitution of the rows
//! whose kl multipliers lie inside the matrix runs with kl fixed (`forward_window`, kl <= 16);
//! the back-substitution of the rows j >= w over a window of the fixed width w, the widest
//! non-zero part of U's columns above the diagonal (found once per factorization: with few row
//! interchanges most columns of U stay narrower than kv), so that no row jumps on its own
//! length (`backward_window`, w <= 24). Zeros inside a window change nothing (b - 0 x = b for
//! a finite x): the results are those of the plain loops (`forward_rows`, `backward_rows`, the
//! fallbacks for wider bands), bit for bit.
//!
//! # Substitutions in registers
//! A substitution is a chain: column j's update of b[j + 1] gives the next column its
//! multiplier. Through memory each link is a store, a reload and the multiply-add, and the
//! reload of entries stored a row earlier by a vector store waits for the store to complete
//! (store-to-load forwarding does not serve a load that straddles two stores); that was most of
//! a solve's time (5.8 us for the rod's 452 unknowns at kl = ku = 7, 13 ns a row). The windows
//! of the substitutions (the kl, or w, entries the next rows update) are therefore named locals
//! that the compiler keeps in registers, moved down a row per column: each entry of b is read
//! once and written once, final (3.1 us a solve).
use solver_ffi::{BandMatrixRef, CallbackError, RustBandLinearSolver};

/// A band LU factorization with partial pivoting, its buffers kept between factorizations.
#[derive(Debug, Clone, Default)]
pub struct BandLu {
    n: usize,
    kl: usize,
    ku: usize,
    /// Compact column storage, `ldab` reals per column.
    ab: Vec<f64>,
    /// Row interchanged with row j at step j.
    pivots: Vec<usize>,
    /// 1 / U(j, j).
    inv_diag: Vec<f64>,
    /// The width of U's non-zero part above the diagonal: the most rows, counted up from the
    /// diagonal to a column's first non-zero, of any column (rows j - kv.. are stored; with few
    /// row interchanges most of them stay zero).
    u_width: usize,
    ready: bool,
}

/// A zero pivot: the matrix is singular (to working precision) at this column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("zero pivot in column {column}: the band matrix is singular")]
pub struct SingularBand {
    pub column: usize,
}

impl BandLu {
    fn ldab(&self) -> usize {
        2 * self.kl + self.ku + 1
    }
    fn kv(&self) -> usize {
        self.kl + self.ku
    }

    /// Sizes the storage for an n x n matrix of bandwidths (kl, ku), all zero.
    fn reset(&mut self, n: usize, kl: usize, ku: usize) {
        self.resize(n, kl, ku);
        self.ab.fill(0.0);
    }

    /// Sizes the storage for an n x n matrix of bandwidths (kl, ku), its entries left as they
    /// were (the caller writes every one).
    fn resize(&mut self, n: usize, kl: usize, ku: usize) {
        self.n = n;
        self.kl = kl;
        self.ku = ku;
        self.ready = false;
        let ldab = self.ldab();
        self.ab.resize(n * ldab, 0.0);
        self.pivots.resize(n, 0);
        self.inv_diag.resize(n, 0.0);
    }

    /// Factorizes the n x n matrix with lower bandwidth `kl` and upper bandwidth `ku` whose
    /// entry (i, j) inside the band is `entry(i, j)` (entries outside it are zero).
    pub fn factor(
        &mut self,
        n: usize,
        kl: usize,
        ku: usize,
        entry: impl Fn(usize, usize) -> f64,
    ) -> Result<(), SingularBand> {
        self.reset(n, kl, ku);
        let (ldab, kv) = (self.ldab(), self.kv());
        for j in 0..n {
            let col = &mut self.ab[j * ldab..(j + 1) * ldab];
            for i in j.saturating_sub(ku)..=(j + kl).min(n.saturating_sub(1)) {
                col[kv + i - j] = entry(i, j);
            }
        }
        self.eliminate()
    }

    /// [`BandLu::factor`] from whole band columns: `column(j)` holds rows j - ku ..= j + kl of
    /// column j (ku + kl + 1 reals, zero outside the matrix), SUNDIALS' band storage.
    pub fn factor_columns<'c>(
        &mut self,
        n: usize,
        kl: usize,
        ku: usize,
        column: impl Fn(usize) -> &'c [f64],
    ) -> Result<(), SingularBand> {
        self.resize(n, kl, ku);
        let ldab = self.ldab();
        for (j, col) in self.ab.chunks_exact_mut(ldab).enumerate() {
            // Rows j - ku.. start kl below the top of the compact column (kv - ku = kl); the kl
            // rows above them are where the row interchanges put U's fill.
            col[..kl].fill(0.0);
            col[kl..].copy_from_slice(column(j));
        }
        self.eliminate()
    }

    fn eliminate(&mut self) -> Result<(), SingularBand> {
        let (n, kl, ku, ldab, kv) = (self.n, self.kl, self.ku, self.ldab(), self.kv());
        let ab = &mut self.ab;
        // Last column the rows touched so far reach (grows with the interchanges).
        let mut ju = 0usize;
        for j in 0..n {
            let km = kl.min(n - 1 - j);
            let dj = j * ldab + kv;
            // Half-open ranges and slices throughout: an inclusive range costs a check per turn.
            let mut p = 0;
            let mut best = ab[dj].abs();
            for (i, v) in ab[dj + 1..dj + 1 + km].iter().enumerate() {
                if v.abs() > best {
                    best = v.abs();
                    p = i + 1;
                }
            }
            self.pivots[j] = j + p;
            if best == 0.0 || !best.is_finite() {
                return Err(SingularBand { column: j });
            }
            ju = ju.max((j + ku + p).min(n - 1));
            if p != 0 {
                // Swap rows j and j + p over columns j..=ju; A(r, c) sits at c ldab + kv + r - c.
                for c in j..ju + 1 {
                    let base = c * ldab + kv - c;
                    ab.swap(base + j, base + j + p);
                }
            }
            let inv = 1.0 / ab[dj];
            self.inv_diag[j] = inv;
            for v in &mut ab[dj + 1..dj + 1 + km] {
                *v *= inv;
            }
            if km > 0 {
                // The multipliers (column j) and the columns c > j they update, borrowed apart.
                let (done, rest) = ab.split_at_mut((j + 1) * ldab);
                let l = &done[dj + 1..dj + 1 + km];
                // Column c = j + 1 + d holds A(j, c) at kv + j - c = kv - 1 - d.
                for (d, col) in rest.chunks_exact_mut(ldab).take(ju - j).enumerate() {
                    let at = kv - 1 - d;
                    let u = col[at];
                    if u != 0.0 {
                        sub_scaled(&mut col[at + 1..at + 1 + km], l, u);
                    }
                }
            }
        }
        self.u_width = (0..n)
            .map(|j| {
                let above = &self.ab[j * ldab + kv - j.min(kv)..j * ldab + kv];
                above
                    .iter()
                    .position(|&u| u != 0.0)
                    .map_or(0, |first| above.len() - first)
            })
            .max()
            .unwrap_or(0);
        self.ready = true;
        Ok(())
    }

    /// Overwrites `b` with the solution of A x = b for the last factorization.
    pub fn solve(&self, b: &mut [f64]) {
        assert!(self.ready, "BandLu::solve before a successful factor");
        assert_eq!(b.len(), self.n, "right-hand side length");
        let (n, kl, ldab, kv) = (self.n, self.kl, self.ldab(), self.kv());
        let ab = &self.ab;
        // The rows whose multipliers all lie inside the matrix, with kl fixed at compile time
        // for the common bandwidths (no per-row dispatch on the length); then the last kl.
        let interior = n.saturating_sub(kl);
        let pivots = &self.pivots[..interior];
        match kl {
            1 => forward_window_1(ab, (ldab, kv), pivots, b),
            2 => forward_window_2(ab, (ldab, kv), pivots, b),
            3 => forward_window_3(ab, (ldab, kv), pivots, b),
            4 => forward_window_4(ab, (ldab, kv), pivots, b),
            5 => forward_window_5(ab, (ldab, kv), pivots, b),
            6 => forward_window_6(ab, (ldab, kv), pivots, b),
            7 => forward_window_7(ab, (ldab, kv), pivots, b),
            8 => forward_window_8(ab, (ldab, kv), pivots, b),
            9 => forward_window_9(ab, (ldab, kv), pivots, b),
            10 => forward_window_10(ab, (ldab, kv), pivots, b),
            11 => forward_window_11(ab, (ldab, kv), pivots, b),
            12 => forward_window_12(ab, (ldab, kv), pivots, b),
            13 => forward_window_13(ab, (ldab, kv), pivots, b),
            14 => forward_window_14(ab, (ldab, kv), pivots, b),
            15 => forward_window_15(ab, (ldab, kv), pivots, b),
            16 => forward_window_16(ab, (ldab, kv), pivots, b),
            _ => forward_rows(ab, (ldab, kv, kl), pivots, b),
        }
        for j in interior..n {
            let p = self.pivots[j];
            if p != j {
                b.swap(j, p);
            }
            let km = kl.min(n - 1 - j);
            let bj = b[j];
            if bj != 0.0 {
                let l = &ab[j * ldab + kv + 1..j * ldab + kv + 1 + km];
                sub_scaled(&mut b[j + 1..j + 1 + km], l, bj);
            }
        }
        // The back-substitution of the rows j >= w over a window of the fixed width w (the widest
        // non-zero part of U's columns, known once per factorization): the zeros above a
        // column's first non-zero change nothing (b - 0 x = b), and a fixed width spares a
        // mispredicted jump on each row's length. Then the first w rows, each over all the rows
        // above it (fewer than w <= kv, all stored).
        let w = self.u_width.min(n);
        let inv_diag = &self.inv_diag;
        match w {
            1 => backward_window_1(ab, (ldab, kv), inv_diag, b),
            2 => backward_window_2(ab, (ldab, kv), inv_diag, b),
            3 => backward_window_3(ab, (ldab, kv), inv_diag, b),
            4 => backward_window_4(ab, (ldab, kv), inv_diag, b),
            5 => backward_window_5(ab, (ldab, kv), inv_diag, b),
            6 => backward_window_6(ab, (ldab, kv), inv_diag, b),
            7 => backward_window_7(ab, (ldab, kv), inv_diag, b),
            8 => backward_window_8(ab, (ldab, kv), inv_diag, b),
            9 => backward_window_9(ab, (ldab, kv), inv_diag, b),
            10 => backward_window_10(ab, (ldab, kv), inv_diag, b),
            11 => backward_window_11(ab, (ldab, kv), inv_diag, b),
            12 => backward_window_12(ab, (ldab, kv), inv_diag, b),
            13 => backward_window_13(ab, (ldab, kv), inv_diag, b),
            14 => backward_window_14(ab, (ldab, kv), inv_diag, b),
            15 => backward_window_15(ab, (ldab, kv), inv_diag, b),
            16 => backward_window_16(ab, (ldab, kv), inv_diag, b),
            17 => backward_window_17(ab, (ldab, kv), inv_diag, b),
            18 => backward_window_18(ab, (ldab, kv), inv_diag, b),
            19 => backward_window_19(ab, (ldab, kv), inv_diag, b),
            20 => backward_window_20(ab, (ldab, kv), inv_diag, b),
            21 => backward_window_21(ab, (ldab, kv), inv_diag, b),
            22 => backward_window_22(ab, (ldab, kv), inv_diag, b),
            23 => backward_window_23(ab, (ldab, kv), inv_diag, b),
            24 => backward_window_24(ab, (ldab, kv), inv_diag, b),
            _ => backward_rows(ab, (ldab, kv, w), inv_diag, b),
        }
        for j in (0..w).rev() {
            let bj = b[j] * self.inv_diag[j];
            b[j] = bj;
            if bj != 0.0 {
                sub_scaled(&mut b[..j], &ab[j * ldab + kv - j..j * ldab + kv], bj);
            }
        }
    }
}

/// The forward substitution (interchange, then b[j + 1..=j + kl] -= l_j b_j) over the rows j of
/// `pivots`, all of whose kl multipliers lie inside the matrix: the fallback of the bands too
/// wide for a [`forward_window`].
fn forward_rows(
    ab: &[f64],
    (ldab, kv, kl): (usize, usize, usize),
    pivots: &[usize],
    b: &mut [f64],
) {
    for (j, (col, &p)) in ab.chunks_exact(ldab).zip(pivots).enumerate() {
        if p != j {
            b.swap(j, p);
        }
        let bj = b[j];
        if bj != 0.0 {
            sub_scaled(&mut b[j + 1..j + 1 + kl], &col[kv + 1..kv + 1 + kl], bj);
        }
    }
}

/// The back-substitution (b_j /= U(j, j), then b[j - w..j] -= U(j - w..j, j) b_j) of the rows
/// j = n - 1 down to w: the fallback of the U widths too wide for a [`backward_window`].
fn backward_rows(
    ab: &[f64],
    (ldab, kv, w): (usize, usize, usize),
    inv_diag: &[f64],
    b: &mut [f64],
) {
    for j in (w..b.len()).rev() {
        let bj = b[j] * inv_diag[j];
        b[j] = bj;
        if bj != 0.0 {
            sub_scaled(&mut b[j - w..j], &ab[j * ldab + kv - w..j * ldab + kv], bj);
        }
    }
}

/// Defines `$name`, [`forward_rows`] with kl = K fixed at compile time (K = the number of
/// locals given) and the K entries the next columns update held in registers: the i-th local
/// is b[j + 1 + i] while column j is eliminated, `pivot` is b[j]. Each column's update then
/// feeds the next one without a store and a reload of b (that round trip's store-to-load
/// latency was most of the solve's time); b[j] is stored once, final, and b[j + 1 + K] is read
/// once, untouched. The same operations in the same order as [`forward_rows`] (the skip of a
/// zero b_j is left out: it changes at most a zero's sign).
///
/// The window is K named locals rather than an array: the row interchange picks an entry by a
/// run-time offset, and LLVM keeps an array so indexed on the stack (each column's update then
/// reloaded across stores of another width, the slow path of store-to-load forwarding), while
/// named locals stay in registers. The running index `i` of each repetition is a constant
/// after unrolling.
macro_rules! forward_window {
    ($name:ident; $($w:ident)+) => {
        #[allow(unused_assignments)]
        fn $name(ab: &[f64], (ldab, kv): (usize, usize), pivots: &[usize], b: &mut [f64]) {
            const K: usize = [$(stringify!($w)),+].len();
            let (m, n) = (pivots.len(), b.len());
            if m == 0 {
                return;
            }
            // The rows of `pivots` end K rows before the matrix does.
            assert!(n >= m + K, "forward_window: {n} rows for {m} pivots");
            let mut pivot = b[0];
            let mut i = 0;
            $(
                i += 1;
                let mut $w = b[i];
            )+
            for (j, &p) in pivots.iter().enumerate() {
                // The row interchange with row j + offset, inside the window.
                let offset = p - j;
                if offset != 0 {
                    i = 0;
                    $(
                        i += 1;
                        if offset == i {
                            std::mem::swap(&mut pivot, &mut $w);
                        }
                    )+
                }
                let l: &[f64; K] = ab[j * ldab + kv + 1..j * ldab + kv + 1 + K]
                    .try_into()
                    .unwrap();
                i = 0;
                $(
                    $w -= l[i] * pivot;
                    i += 1;
                )+
                b[j] = pivot;
                // The window moves down a row; row j + 1 + K enters it (past the last row the
                // slot is never read).
                let incoming = if j + 1 + K < n { b[j + 1 + K] } else { 0.0 };
                shift_down!(pivot; $($w)+; incoming);
            }
            b[m] = pivot;
            i = 0;
            $(
                if i + 1 < K {
                    b[m + 1 + i] = $w;
                }
                i += 1;
            )+
        }
    };
}

/// `a = b; b = c; ...; z = incoming` for the locals `a; b c ... z; incoming`, in that order.
macro_rules! shift_down {
    ($dst:ident; $next:ident $($rest:ident)*; $incoming:ident) => {
        $dst = $next;
        shift_down!($next; $($rest)*; $incoming);
    };
    ($dst:ident; ; $incoming:ident) => {
        $dst = $incoming;
    };
}

/// Defines `$name`, [`backward_rows`] with the window width w = W fixed at compile time (W =
/// the number of locals given) and the window held in registers, as in [`forward_window`]: the
/// i-th local is b[j - 1 - i] while row j is solved, `top` is b[j].
macro_rules! backward_window {
    ($name:ident; $($w:ident)+) => {
        #[allow(unused_assignments)]
        fn $name(ab: &[f64], (ldab, kv): (usize, usize), inv_diag: &[f64], b: &mut [f64]) {
            const W: usize = [$(stringify!($w)),+].len();
            let n = b.len();
            if n <= W {
                return;
            }
            let mut top = b[n - 1];
            let mut i = 0;
            $(
                i += 1;
                let mut $w = b[n - 1 - i];
            )+
            for j in (W..n).rev() {
                let bj = top * inv_diag[j];
                b[j] = bj;
                // U(j - 1 - i, j) sits at kv - 1 - i in column j.
                let u: &[f64; W] = ab[j * ldab + kv - W..j * ldab + kv].try_into().unwrap();
                i = 0;
                $(
                    $w -= u[W - 1 - i] * bj;
                    i += 1;
                )+
                // The window moves up a row; row j - 1 - W enters it (below row 0 the slot is
                // never read).
                let incoming = if j > W { b[j - 1 - W] } else { 0.0 };
                shift_down!(top; $($w)+; incoming);
            }
            // Rows W - 1 down to 0 are left: top and the first W - 1 locals.
            b[W - 1] = top;
            i = 0;
            $(
                if i + 1 < W {
                    b[W - 2 - i] = $w;
                }
                i += 1;
            )+
        }
    };
}

/// Both windows of one width (the forward ones go up to kl = 16, the backward ones to 24).
macro_rules! substitution_windows {
    ($forward:ident, $backward:ident; $($w:ident)+) => {
        forward_window!($forward; $($w)+);
        backward_window!($backward; $($w)+);
    };
}
substitution_windows!(forward_window_1, backward_window_1; w0);
substitution_windows!(forward_window_2, backward_window_2; w0 w1);
substitution_windows!(forward_window_3, backward_window_3; w0 w1 w2);
substitution_windows!(forward_window_4, backward_window_4; w0 w1 w2 w3);
substitution_windows!(forward_window_5, backward_window_5; w0 w1 w2 w3 w4);
substitution_windows!(forward_window_6, backward_window_6; w0 w1 w2 w3 w4 w5);
substitution_windows!(forward_window_7, backward_window_7; w0 w1 w2 w3 w4 w5 w6);
substitution_windows!(forward_window_8, backward_window_8; w0 w1 w2 w3 w4 w5 w6 w7);
substitution_windows!(forward_window_9, backward_window_9; w0 w1 w2 w3 w4 w5 w6 w7 w8);
substitution_windows!(forward_window_10, backward_window_10; w0 w1 w2 w3 w4 w5 w6 w7 w8 w9);
substitution_windows!(forward_window_11, backward_window_11; w0 w1 w2 w3 w4 w5 w6 w7 w8 w9 w10);
substitution_windows!(forward_window_12, backward_window_12; w0 w1 w2 w3 w4 w5 w6 w7 w8 w9 w10 w11);
substitution_windows!(forward_window_13, backward_window_13; w0 w1 w2 w3 w4 w5 w6 w7 w8 w9 w10 w11 w12);
substitution_windows!(forward_window_14, backward_window_14; w0 w1 w2 w3 w4 w5 w6 w7 w8 w9 w10 w11 w12 w13);
substitution_windows!(forward_window_15, backward_window_15; w0 w1 w2 w3 w4 w5 w6 w7 w8 w9 w10 w11 w12 w13 w14);
substitution_windows!(forward_window_16, backward_window_16; w0 w1 w2 w3 w4 w5 w6 w7 w8 w9 w10 w11 w12 w13 w14 w15);
backward_window!(backward_window_17; w0 w1 w2 w3 w4 w5 w6 w7 w8 w9 w10 w11 w12 w13 w14 w15 w16);
backward_window!(backward_window_18; w0 w1 w2 w3 w4 w5 w6 w7 w8 w9 w10 w11 w12 w13 w14 w15 w16 w17);
backward_window!(backward_window_19; w0 w1 w2 w3 w4 w5 w6 w7 w8 w9 w10 w11 w12 w13 w14 w15 w16 w17 w18);
backward_window!(backward_window_20; w0 w1 w2 w3 w4 w5 w6 w7 w8 w9 w10 w11 w12 w13 w14 w15 w16 w17 w18 w19);
backward_window!(backward_window_21; w0 w1 w2 w3 w4 w5 w6 w7 w8 w9 w10 w11 w12 w13 w14 w15 w16 w17 w18 w19 w20);
backward_window!(backward_window_22; w0 w1 w2 w3 w4 w5 w6 w7 w8 w9 w10 w11 w12 w13 w14 w15 w16 w17 w18 w19 w20 w21);
backward_window!(backward_window_23; w0 w1 w2 w3 w4 w5 w6 w7 w8 w9 w10 w11 w12 w13 w14 w15 w16 w17 w18 w19 w20 w21 w22);
backward_window!(backward_window_24; w0 w1 w2 w3 w4 w5 w6 w7 w8 w9 w10 w11 w12 w13 w14 w15 w16 w17 w18 w19 w20 w21 w22 w23);

/// y -= a x on exactly K entries (y and x of length K).
#[inline(always)]
fn sub_scaled_fixed<const K: usize>(y: &mut [f64], x: &[f64], a: f64) {
    let (y, x): (&mut [f64; K], &[f64; K]) = (y.try_into().unwrap(), x.try_into().unwrap());
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi -= xi * a;
    }
}

/// y -= a x, element by element in order (x and y of the same length). The loops of the
/// factorization and the solves run over at most kl + ku (about 10 to 25) entries: a loop of
/// unknown length that short spends most of its instructions on its bounds and remainder, so
/// each length up to 32 has its own fully unrolled (vectorized) copy. Same operations, same
/// results as the plain loop.
#[inline]
fn sub_scaled(y: &mut [f64], x: &[f64], a: f64) {
    macro_rules! unrolled {
        ($($k:literal)*) => {
            match y.len() {
                $($k => sub_scaled_fixed::<$k>(y, x, a),)*
                _ => {
                    for (yi, xi) in y.iter_mut().zip(x) {
                        *yi -= xi * a;
                    }
                }
            }
        };
    }
    unrolled!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32)
}

impl RustBandLinearSolver for BandLu {
    fn setup(&mut self, a: BandMatrixRef<'_>) -> Result<(), CallbackError> {
        self.factor_columns(a.n, a.lower, a.upper, |j| a.column(j))
            .map_err(|e| CallbackError::Recoverable(e.to_string()))
    }
    fn solve(&mut self, x: &mut [f64]) -> Result<(), CallbackError> {
        BandLu::solve(self, x);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn banded_matrix(n: usize, kl: usize, ku: usize) -> Vec<f64> {
        let mut a = vec![0.0; n * n];
        for r in 0..n {
            for c in r.saturating_sub(kl)..=(r + ku).min(n - 1) {
                // Small diagonal: pivoting is required, when there is a lower band to pivot
                // from. Without one (kl = 0) the matrix is triangular and a small diagonal would
                // make it ill-conditioned ((4.5 / 1e-3)^n), so it gets a dominant one.
                a[r * n + c] = if r == c {
                    if kl == 0 {
                        10.0
                    } else {
                        1e-3
                    }
                } else {
                    ((r * 7 + c * 3) % 5) as f64 + 0.5
                };
            }
        }
        a
    }

    #[test]
    fn matches_the_exact_solution_on_a_banded_matrix_needing_pivoting() {
        for (n, kl, ku) in [(12, 2, 3), (40, 8, 8), (30, 5, 1), (9, 0, 2), (5, 4, 4)] {
            let a = banded_matrix(n, kl, ku);
            let x_true: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
            let mut b: Vec<f64> = (0..n)
                .map(|r| (0..n).map(|c| a[r * n + c] * x_true[c]).sum())
                .collect();
            let mut lu = BandLu::default();
            lu.factor(n, kl, ku, |i, j| a[i * n + j])
                .expect("the matrix is regular");
            lu.solve(&mut b);
            for i in 0..n {
                // Condition numbers of these matrices are below 1e5: 1e-9 is ample.
                assert!(
                    (b[i] - x_true[i]).abs() < 1e-9,
                    "n {n} kl {kl} ku {ku} entry {i}: {} vs {}",
                    b[i],
                    x_true[i]
                );
            }
        }
    }

    /// The plain substitutions of `dgbtrs` over the stored factors: every row over its full
    /// length, no fixed windows.
    fn plain_solve(lu: &BandLu, b: &mut [f64]) {
        let (n, kl, ldab, kv) = (lu.n, lu.kl, lu.ldab(), lu.kv());
        for j in 0..n {
            b.swap(j, lu.pivots[j]);
            for r in j + 1..(j + kl + 1).min(n) {
                b[r] -= lu.ab[j * ldab + kv + r - j] * b[j];
            }
        }
        for j in (0..n).rev() {
            b[j] *= lu.inv_diag[j];
            for r in j.saturating_sub(kv)..j {
                b[r] -= lu.ab[j * ldab + kv + r - j] * b[j];
            }
        }
    }

    /// (n, kl, ku) of the bit-for-bit checks: kl = 1..=16 take the forward windows, 0 and 17
    /// the fallback; the U widths reach past the 24 of the backward windows at kl = ku = 16;
    /// n = 8 leaves a single interior row.
    const SHAPES: [(usize, usize, usize); 8] = [
        (60, 1, 1),
        (60, 3, 9),
        (80, 7, 7),
        (90, 9, 4),
        (120, 16, 16),
        (70, 17, 2),
        (8, 7, 7),
        (30, 0, 3),
    ];

    /// `dgbtf2`'s right-looking elimination, plainly: step j picks its pivot, interchanges rows
    /// j and p over the columns the band reaches, scales the multipliers and updates every
    /// column it reaches at once. Returns the compact storage, the pivots and 1 / U(j, j).
    fn right_looking(
        a: &[f64],
        n: usize,
        kl: usize,
        ku: usize,
    ) -> (Vec<f64>, Vec<usize>, Vec<f64>) {
        let (kv, ldab) = (kl + ku, 2 * kl + ku + 1);
        let at = |r: usize, c: usize| c * ldab + kv + r - c;
        let mut ab = vec![0.0; n * ldab];
        for c in 0..n {
            for r in c.saturating_sub(ku)..(c + kl + 1).min(n) {
                ab[at(r, c)] = a[r * n + c];
            }
        }
        let (mut pivots, mut inv) = (vec![0; n], vec![0.0; n]);
        for j in 0..n {
            let last = (j + kl).min(n - 1);
            let p = (j..=last).fold(j, |b, r| {
                if ab[at(r, j)].abs() > ab[at(b, j)].abs() {
                    r
                } else {
                    b
                }
            });
            pivots[j] = p;
            for c in j..(j + kv + 1).min(n) {
                ab.swap(at(j, c), at(p, c));
            }
            inv[j] = 1.0 / ab[at(j, j)];
            for r in j + 1..=last {
                ab[at(r, j)] *= inv[j];
            }
            for c in j + 1..(j + kv + 1).min(n) {
                let u = ab[at(j, c)];
                for r in j + 1..=last {
                    ab[at(r, c)] -= ab[at(r, j)] * u;
                }
            }
        }
        (ab, pivots, inv)
    }

    #[test]
    fn factors_are_the_plain_right_looking_ones_bit_for_bit() {
        for (n, kl, ku) in SHAPES {
            let a = banded_matrix(n, kl, ku);
            let mut lu = BandLu::default();
            lu.factor(n, kl, ku, |i, j| a[i * n + j]).unwrap();
            let (ab, pivots, inv) = right_looking(&a, n, kl, ku);
            assert_eq!(lu.pivots, pivots, "n {n} kl {kl} ku {ku}");
            assert_eq!(lu.inv_diag, inv, "n {n} kl {kl} ku {ku}");
            assert_eq!(lu.ab, ab, "n {n} kl {kl} ku {ku}");
        }
    }

    #[test]
    fn register_windows_give_the_plain_substitutions_bit_for_bit() {
        for (n, kl, ku) in SHAPES {
            let a = banded_matrix(n, kl, ku);
            let mut lu = BandLu::default();
            lu.factor(n, kl, ku, |i, j| a[i * n + j]).unwrap();
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin() + 0.1).collect();
            let (mut fast, mut plain) = (b.clone(), b);
            lu.solve(&mut fast);
            plain_solve(&lu, &mut plain);
            assert_eq!(
                fast, plain,
                "n {n} kl {kl} ku {ku} (U width {})",
                lu.u_width
            );
        }
    }

    #[test]
    fn whole_band_columns_factor_as_entries_do() {
        let (n, kl, ku) = (25, 3, 5);
        let a = banded_matrix(n, kl, ku);
        // SUNDIALS' band column j: rows j - ku ..= j + kl, zero outside the matrix.
        let cols: Vec<Vec<f64>> = (0..n)
            .map(|j| {
                (0..=ku + kl)
                    .map(|r| {
                        let i = (j + r) as isize - ku as isize;
                        if i < 0 || i >= n as isize {
                            0.0
                        } else {
                            a[i as usize * n + j]
                        }
                    })
                    .collect()
            })
            .collect();
        let (mut by_entry, mut by_column) = (BandLu::default(), BandLu::default());
        by_entry.factor(n, kl, ku, |i, j| a[i * n + j]).unwrap();
        by_column.factor_columns(n, kl, ku, |j| &cols[j]).unwrap();
        let mut x: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
        let mut y = x.clone();
        by_entry.solve(&mut x);
        by_column.solve(&mut y);
        assert_eq!(x, y);
    }

    #[test]
    fn reports_a_singular_band() {
        let n = 6;
        let mut a = banded_matrix(n, 1, 1);
        for c in 0..n {
            a[3 * n + c] = 0.0;
        }
        for r in 0..n {
            a[r * n + 3] = 0.0;
        }
        let mut lu = BandLu::default();
        assert!(lu.factor(n, 1, 1, |i, j| a[i * n + j]).is_err());
    }
}
