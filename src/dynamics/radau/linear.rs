//! The linear algebra of the Radau iteration: the problem's Jacobian split into J_y = dF/dy and
//! J_y' = dF/dy' (band matrices the problem writes into), and the two factorized stage systems
//!
//! ```text
//!   E1 = (gamma / h) J_y' + J_y                (real: BandLu)
//!   E2 = ((alpha + i beta) / h) J_y' + J_y     (complex: ComplexBandLu)
//! ```
//!
//! A dense Jacobian is the band of full width (upper = lower = n - 1). With the unsteady fluid's
//! memory states (diagonal and linear, see [`crate::dynamics::condensed_solve`]) both systems are
//! factorized as Schur complements on the rod's own band, E1 in reals and E2 in complex numbers:
//! a memory state of rate lambda has the diagonal gamma/h + lambda in E1 and
//! (alpha + i beta)/h + lambda in E2, exactly as IDA's c_j + lambda.
use nalgebra::Complex;
use solver_ffi::JacobianMut;

use super::complex_band::ComplexBandLu;
use crate::dynamics::band_solve::BandLu;
use crate::dynamics::condensed_solve::{Condensation, CondensedBandLu, SingularCondensed};

/// An n x n band matrix, entry (i, j) for j - upper <= i <= j + lower stored by columns at
/// `values[j * (upper + lower + 1) + upper + i - j]`.
///
/// The matrix keeps the list of the storage slots written since the last [`BandMatrix::clear`],
/// so that clearing, subtracting and gathering the non-zeros ([`NonZeros::gather`]) cost the
/// Jacobian's entries, not the n (upper + lower + 1) slots of the storage: the rod with the
/// unsteady fluid's memory states writes a few entries per row (a memory state's row: its
/// diagonal and its node's velocity and angles) into band columns of 110 slots (32 elements
/// with 26 states per node: 1184 unknowns, half-bandwidths 70 and 39), a dense Jacobian (a free frame couples the rod's ends; 2100
/// unknowns: 8.8 million slots) some 10^5 entries. A band of half the matrix or more is also
/// multiplied by its written entries ([`BandMatrix::mul_vec`]).
#[derive(Debug, Clone)]
pub struct BandMatrix {
    pub n: usize,
    pub upper: usize,
    pub lower: usize,
    values: Vec<f64>,
    written: WrittenSlots,
}

/// The storage slots written since the last clear, each once, and a flag per slot.
#[derive(Debug, Clone)]
struct WrittenSlots {
    slots: Vec<usize>,
    flag: Vec<bool>,
}

impl WrittenSlots {
    fn mark(&mut self, k: usize) {
        if !self.flag[k] {
            self.flag[k] = true;
            self.slots.push(k);
        }
    }
}

impl BandMatrix {
    pub fn zeros(n: usize, upper: usize, lower: usize) -> BandMatrix {
        let size = n * (upper + lower + 1);
        BandMatrix {
            n,
            upper,
            lower,
            values: vec![0.0; size],
            written: WrittenSlots {
                slots: Vec::new(),
                flag: vec![false; size],
            },
        }
    }

    /// A band of half the matrix or more: multiplied by its written entries, in their order.
    fn is_wide(&self) -> bool {
        self.upper + self.lower + 1 >= self.n / 2
    }

    /// Row and column of storage slot k.
    fn position(&self, k: usize) -> (usize, usize) {
        let w = self.upper + self.lower + 1;
        let j = k / w;
        (j + k % w - self.upper, j)
    }

    fn slot(&self, i: usize, j: usize) -> Option<usize> {
        (i < self.n && j < self.n && i + self.upper >= j && i <= j + self.lower)
            .then(|| j * (self.upper + self.lower + 1) + self.upper + i - j)
    }

    /// Entry (i, j); zero outside the band.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.slot(i, j).map_or(0.0, |k| self.values[k])
    }

    pub fn clear(&mut self) {
        let written = &mut self.written;
        for &k in &written.slots {
            self.values[k] = 0.0;
            written.flag[k] = false;
        }
        written.slots.clear();
    }

    /// self -= other (same shape). Only the slots `other` wrote are non-zero in it.
    pub fn subtract(&mut self, other: &BandMatrix) {
        for &k in &other.written.slots {
            self.written.mark(k);
            self.values[k] -= other.values[k];
        }
    }

    /// Column j's band: rows j - upper ..= j + lower (zero outside the matrix).
    pub fn column(&self, j: usize) -> &[f64] {
        let w = self.upper + self.lower + 1;
        &self.values[j * w..(j + 1) * w]
    }

    /// out = self x.
    pub fn mul_vec(&self, x: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        if self.is_wide() {
            for &k in &self.written.slots {
                let (i, j) = self.position(k);
                out[i] += self.values[k] * x[j];
            }
            return;
        }
        for (j, &xj) in x.iter().enumerate().take(self.n) {
            let lo = j.saturating_sub(self.upper);
            let hi = (j + self.lower + 1).min(self.n);
            let col = &self.column(j)[self.upper + lo - j..];
            for (o, a) in out[lo..hi].iter_mut().zip(col) {
                *o += a * xj;
            }
        }
    }

    fn entry_mut(&mut self, row: usize, col: usize) -> &mut f64 {
        match self.slot(row, col) {
            Some(k) => {
                self.written.mark(k);
                &mut self.values[k]
            }
            None => panic!(
                "Jacobian entry ({row}, {col}) outside the band (upper {}, lower {}) of the {} x {} matrix",
                self.upper, self.lower, self.n, self.n
            ),
        }
    }
}

/// The non-zero entries of a [`BandMatrix`], in the order [`BandMatrix::mul_vec`] visits them,
/// so that a product costs the non-zeros, not the band: J_y' of the rod holds a few entries per
/// row (the mass and damping terms of the differential unknowns) in a band of some 100 columns.
/// The sums are those of [`BandMatrix::mul_vec`] in the same order less the zero terms (b + 0 x =
/// b for a finite x), so the product is the band's bit for bit.
#[derive(Debug, Clone, Default)]
pub struct NonZeros {
    entries: Vec<(usize, usize, f64)>,
    /// The sorted slots of a narrow band's non-zeros.
    slots: Vec<usize>,
}

impl NonZeros {
    /// Takes the non-zeros of `m` (row, column, value) from its written slots: in their order
    /// for a wide band, sorted into the band's column order otherwise (slot k = j w + upper +
    /// i - j grows with (j, i)), as [`BandMatrix::mul_vec`] visits them.
    pub fn gather(&mut self, m: &BandMatrix) {
        self.entries.clear();
        let nonzero = m.written.slots.iter().filter(|&&k| m.values[k] != 0.0);
        if m.is_wide() {
            self.entries.extend(nonzero.map(|&k| {
                let (i, j) = m.position(k);
                (i, j, m.values[k])
            }));
            return;
        }
        self.slots.clear();
        self.slots.extend(nonzero);
        self.slots.sort_unstable();
        self.entries.extend(self.slots.iter().map(|&k| {
            let (i, j) = m.position(k);
            (i, j, m.values[k])
        }));
    }

    /// out = M x for the gathered M.
    pub fn mul_vec(&self, x: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        for &(i, j, a) in &self.entries {
            out[i] += a * x[j];
        }
    }
}

impl JacobianMut for BandMatrix {
    fn set(&mut self, row: usize, col: usize, value: f64) {
        *self.entry_mut(row, col) = value;
    }
    fn add(&mut self, row: usize, col: usize, value: f64) {
        *self.entry_mut(row, col) += value;
    }
    fn nrows(&self) -> usize {
        self.n
    }
}

/// Which stage system turned out singular.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SingularStageSystem {
    pub complex: bool,
    pub column: usize,
}

/// The factorized E1 and E2 of one step size.
#[derive(Debug, Clone, Default)]
pub struct StageSystems {
    /// E1 before factorization (band columns as [`BandMatrix`] stores them).
    e1: Vec<f64>,
    real: BandLu,
    complex: ComplexBandLu,
    /// With the unsteady fluid's memory states condensed out: E1 and E2 as Schur complements
    /// on the rod's band ([`crate::dynamics::condensed_solve`]), in place of `real` and
    /// `complex`.
    condensed: Option<Box<CondensedPair>>,
    /// The step size of the factorizations (None: none yet, or invalidated).
    pub h: Option<f64>,
}

/// The condensed E1 (real) and E2 (complex).
#[derive(Debug, Clone)]
struct CondensedPair {
    real: CondensedBandLu<f64>,
    complex: CondensedBandLu<Complex<f64>>,
    /// The band-storage index in J_y and J_y' of each entry the condensation reads (None:
    /// outside the band, zero); empty until the first factorization.
    slots: Vec<Option<usize>>,
}

impl StageSystems {
    /// Stage systems factorized whole (None) or with the unknowns of `condensation` eliminated
    /// (its pattern must hold every entry of J_y and J_y').
    pub fn new(condensation: Option<Condensation>) -> StageSystems {
        StageSystems {
            condensed: condensation.map(|c| {
                Box::new(CondensedPair {
                    real: CondensedBandLu::new(c.clone()),
                    complex: CondensedBandLu::new(c),
                    slots: Vec::new(),
                })
            }),
            ..StageSystems::default()
        }
    }

    /// Factorizes E1 and E2 from J_y and J_y' for the step size h.
    pub fn factor(
        &mut self,
        jy: &BandMatrix,
        jyp: &BandMatrix,
        (gamma, alpha, beta): (f64, f64, f64),
        h: f64,
    ) -> Result<(), SingularStageSystem> {
        self.h = None;
        if let Some(pair) = &mut self.condensed {
            let singular = |complex, e: SingularCondensed| SingularStageSystem {
                complex,
                column: match e {
                    SingularCondensed::Eliminated { index } => index,
                    SingularCondensed::Reduced(band) => band.column,
                },
            };
            if pair.slots.is_empty() {
                // Where each entry the condensation reads sits in the Jacobians' band storage
                // (the same shape for J_y and J_y'), found once.
                pair.slots = pair
                    .real
                    .positions()
                    .iter()
                    .map(|&(i, j)| jy.slot(i, j))
                    .collect();
            }
            let (slots, p, q) = (&pair.slots, &jyp.values, &jy.values);
            let g = gamma / h;
            pair.real
                .factor_at(|k| slots[k].map_or(0.0, |s| g * p[s] + q[s]))
                .map_err(|e| singular(false, e))?;
            let a = Complex::new(alpha / h, beta / h);
            let zero = Complex::new(0.0, 0.0);
            pair.complex
                .factor_at(|k| slots[k].map_or(zero, |s| a * p[s] + q[s]))
                .map_err(|e| singular(true, e))?;
            self.h = Some(h);
            return Ok(());
        }
        let (n, kl, ku) = (jy.n, jy.lower, jy.upper);
        let g = gamma / h;
        self.e1.clear();
        self.e1
            .extend(jyp.values.iter().zip(&jy.values).map(|(p, q)| g * p + q));
        let w = ku + kl + 1;
        let e1 = &self.e1;
        self.real
            .factor_columns(n, kl, ku, |j| &e1[j * w..(j + 1) * w])
            .map_err(|e| SingularStageSystem {
                complex: false,
                column: e.column,
            })?;
        self.complex
            .factor_combination((n, kl, ku), Complex::new(alpha / h, beta / h), |j| {
                (jyp.column(j), jy.column(j))
            })
            .map_err(|e| SingularStageSystem {
                complex: true,
                column: e.column,
            })?;
        self.h = Some(h);
        Ok(())
    }

    /// b <- E1^-1 b.
    pub fn solve_real(&mut self, b: &mut [f64]) {
        match &mut self.condensed {
            Some(pair) => pair.real.solve(b),
            None => self.real.solve(b),
        }
    }

    /// b <- E2^-1 b.
    pub fn solve_complex(&mut self, b: &mut [Complex<f64>]) {
        match &mut self.condensed {
            Some(pair) => pair.complex.solve(b),
            None => self.complex.solve(b),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn band_matrix_keeps_the_entries_written_and_refuses_outside_the_band() {
        let mut m = BandMatrix::zeros(5, 1, 2);
        m.set(0, 1, 2.0);
        m.add(3, 1, 1.5);
        m.add(3, 1, 1.0);
        assert_eq!((m.get(0, 1), m.get(3, 1), m.get(0, 2)), (2.0, 2.5, 0.0));
        let mut out = vec![0.0; 5];
        m.mul_vec(&[1.0, 10.0, 100.0, 0.0, 0.0], &mut out);
        assert_eq!(out, vec![20.0, 0.0, 0.0, 25.0, 0.0]);
        let refused = std::panic::catch_unwind(move || m.set(0, 2, 1.0));
        let message = *refused.unwrap_err().downcast::<String>().unwrap();
        assert!(
            message.contains("(0, 2) outside the band (upper 1, lower 2)"),
            "{message}"
        );
    }

    /// A band of full width tracks its written entries: clear, subtract and multiply read
    /// those alone, with the results of the plain band storage.
    #[test]
    fn a_full_band_clears_subtracts_and_multiplies_its_written_entries() {
        let n = 4;
        let (mut a, mut b) = (BandMatrix::zeros(n, 3, 3), BandMatrix::zeros(n, 3, 3));
        a.set(0, 3, 2.0);
        a.add(2, 1, -1.0);
        a.add(2, 1, 4.0);
        b.set(3, 0, 5.0);
        b.set(0, 3, 0.5);
        a.subtract(&b);
        let dense = |m: &BandMatrix| (0..n * n).map(|p| m.get(p / n, p % n)).collect::<Vec<_>>();
        let mut expected = vec![0.0; n * n];
        (expected[3], expected[9], expected[12]) = (1.5, 3.0, -5.0);
        assert_eq!(dense(&a), expected);
        let x = [1.0, 2.0, 3.0, 4.0];
        let mut out = vec![0.0; n];
        a.mul_vec(&x, &mut out);
        assert_eq!(out, vec![6.0, 0.0, 6.0, -5.0]);
        a.clear();
        assert_eq!(dense(&a), vec![0.0; n * n]);
        a.mul_vec(&x, &mut out);
        assert_eq!(out, vec![0.0; n]);
        a.set(1, 1, 7.0);
        assert_eq!(dense(&a)[5], 7.0);
    }

    /// The gathered non-zeros multiply as the band does, bit for bit, banded and full width.
    #[test]
    fn non_zeros_multiply_as_the_band_does() {
        for (n, upper, lower) in [(9, 2, 3), (6, 5, 5)] {
            let mut m = BandMatrix::zeros(n, upper, lower);
            // Written from the last column back: the narrow band's gather must sort them.
            for j in (0..n).rev() {
                for i in j.saturating_sub(upper)..(j + lower + 1).min(n) {
                    // About a third of the band's entries non-zero, of mixed sizes and signs.
                    if (3 * i + 5 * j) % 3 == 0 {
                        m.set(
                            i,
                            j,
                            ((i * 7 + j * 3) as f64).sin() * 10f64.powi(i as i32 % 4),
                        );
                    }
                }
            }
            let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).cos() - 0.2).collect();
            let (mut band, mut sparse) = (vec![0.0; n], vec![0.0; n]);
            m.mul_vec(&x, &mut band);
            let mut nz = NonZeros::default();
            nz.gather(&m);
            nz.mul_vec(&x, &mut sparse);
            assert!(nz.entries.len() < n * (upper + lower + 1) / 2);
            assert_eq!(band, sparse, "n {n} upper {upper} lower {lower}");
        }
    }

    #[test]
    fn the_complex_system_solves_the_real_two_by_two_block_form() {
        // (alpha I + beta K) with K = [[0, -1], [1, 0]] acting on (V2, V3) is the complex
        // system (alpha + i beta)/h M + J on V2 + i V3: check on a 3 x 3 tridiagonal problem.
        let n = 3;
        let (mut jy, mut jyp) = (BandMatrix::zeros(n, 1, 1), BandMatrix::zeros(n, 1, 1));
        for i in 0..n {
            jy.set(i, i, -2.0 - i as f64);
            jyp.set(i, i, 1.0 + 0.5 * i as f64);
            if i + 1 < n {
                jy.set(i, i + 1, 0.7);
                jy.set(i + 1, i, -0.4);
            }
        }
        let (alpha, beta, h) = (2.0, 3.0, 0.5);
        let mut sys = StageSystems::default();
        sys.factor(&jy, &jyp, (4.0, alpha, beta), h).unwrap();
        let v2 = [1.0, -0.5, 0.25];
        let v3 = [0.3, 0.9, -1.1];
        let (mut m2, mut m3, mut j2, mut j3) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        jyp.mul_vec(&v2, &mut m2);
        jyp.mul_vec(&v3, &mut m3);
        jy.mul_vec(&v2, &mut j2);
        jy.mul_vec(&v3, &mut j3);
        let mut b: Vec<Complex<f64>> = (0..n)
            .map(|i| {
                Complex::new(
                    j2[i] + (alpha * m2[i] - beta * m3[i]) / h,
                    j3[i] + (beta * m2[i] + alpha * m3[i]) / h,
                )
            })
            .collect();
        sys.solve_complex(&mut b);
        for i in 0..n {
            assert!((b[i].re - v2[i]).abs() < 1e-14 && (b[i].im - v3[i]).abs() < 1e-14);
        }
    }
}
