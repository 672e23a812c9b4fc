//! Write access to the iteration matrix J = dF/dy + cj dF/dy' that IDA lends to the Jacobian
//! callback: [`JacobianMut`], implemented over SUNDIALS' dense (column-major) and band storage.
//!
//! IDA zeroes the matrix before each Jacobian call (IDALS `idaLsSetup`), so a problem only
//! writes its nonzeros. Writes outside the matrix, or outside the band of a band matrix, panic
//! with the offending entry; the panic is caught by the callback trampoline and reported as
//! [`crate::IdaError::CallbackPanicked`] naming the `jacobian` callback.

use crate::handle::MatrixLayout;
use sundials_sys as sys;

/// Where a problem writes its analytic Jacobian.
pub trait JacobianMut {
    /// Set entry (row, col) to `value`.
    fn set(&mut self, row: usize, col: usize, value: f64);
    /// Add `value` to entry (row, col).
    fn add(&mut self, row: usize, col: usize, value: f64);
    /// Number of rows (= columns = system size).
    fn nrows(&self) -> usize;
}

/// A view of an IDA-owned SUNMatrix as a [`JacobianMut`].
pub(crate) struct MatrixView<'a> {
    /// Column pointers; for band storage each points at the stored (extended) upper diagonal.
    cols: &'a [*mut f64],
    n: usize,
    layout: MatrixLayout,
    /// Band storage: offset of the main diagonal inside each column (`s_mu`).
    diagonal_offset: usize,
}

impl<'a> MatrixView<'a> {
    /// # Safety
    /// `m` must be a live dense or band SUNMatrix of size `n` with the given layout, exclusively
    /// lent to us for `'a`.
    pub(crate) unsafe fn new(m: sys::SUNMatrix, n: usize, layout: MatrixLayout) -> Self {
        match layout {
            MatrixLayout::Dense => {
                let content = (*m).content as sys::SUNMatrixContent_Dense;
                MatrixView {
                    cols: slice_or_empty((*content).cols, n),
                    n,
                    layout,
                    diagonal_offset: 0,
                }
            }
            MatrixLayout::Band { .. } => {
                let content = (*m).content as sys::SUNMatrixContent_Band;
                MatrixView {
                    cols: slice_or_empty((*content).cols, n),
                    n,
                    layout,
                    diagonal_offset: (*content).s_mu as usize,
                }
            }
        }
    }

    fn entry(&mut self, row: usize, col: usize) -> &mut f64 {
        assert!(
            row < self.n && col < self.n,
            "Jacobian entry ({row}, {col}) outside the {n} x {n} matrix",
            n = self.n
        );
        let offset = match self.layout {
            MatrixLayout::Dense => row,
            MatrixLayout::Band { upper, lower } => {
                assert!(
                    col <= row + upper && row <= col + lower,
                    "Jacobian entry ({row}, {col}) outside the band (upper {upper}, lower {lower})"
                );
                self.diagonal_offset + row - col
            }
        };
        // SAFETY: `col < n` indexes a column pointer; dense columns hold n reals and `row < n`;
        // band columns hold s_mu + lower + 1 reals and `s_mu + row - col` is in
        // [s_mu - upper, s_mu + lower] since s_mu >= upper. The matrix is exclusively ours.
        unsafe { &mut *self.cols[col].add(offset) }
    }
}

/// # Safety
/// `p` must point at `n` valid column pointers (or be anything when `n == 0`).
unsafe fn slice_or_empty<'a>(p: *mut *mut f64, n: usize) -> &'a [*mut f64] {
    if n == 0 || p.is_null() {
        &[]
    } else {
        std::slice::from_raw_parts(p, n)
    }
}

impl JacobianMut for MatrixView<'_> {
    fn set(&mut self, row: usize, col: usize, value: f64) {
        *self.entry(row, col) = value;
    }
    fn add(&mut self, row: usize, col: usize, value: f64) {
        *self.entry(row, col) += value;
    }
    fn nrows(&self) -> usize {
        self.n
    }
}

/// A [`JacobianMut`] that discards everything: used once in [`crate::Ida::new`] to learn
/// whether the problem supplies an analytic Jacobian.
pub(crate) struct DiscardingJacobian(pub usize);

impl JacobianMut for DiscardingJacobian {
    fn set(&mut self, _row: usize, _col: usize, _value: f64) {}
    fn add(&mut self, _row: usize, _col: usize, _value: f64) {}
    fn nrows(&self) -> usize {
        self.0
    }
}

/// A plain column-major dense matrix implementing [`JacobianMut`] (for checking a problem's
/// analytic Jacobian against finite differences, and for custom linear solvers).
#[derive(Debug, Clone, PartialEq)]
pub struct DenseJacobian {
    n: usize,
    /// Column-major values, `values[col * n + row]`.
    pub values: Vec<f64>,
}

impl DenseJacobian {
    pub fn zeros(n: usize) -> Self {
        DenseJacobian {
            n,
            values: vec![0.0; n * n],
        }
    }
    pub fn get(&self, row: usize, col: usize) -> f64 {
        self.values[col * self.n + row]
    }
}

impl JacobianMut for DenseJacobian {
    fn set(&mut self, row: usize, col: usize, value: f64) {
        assert!(row < self.n && col < self.n, "entry ({row}, {col}) outside");
        self.values[col * self.n + row] = value;
    }
    fn add(&mut self, row: usize, col: usize, value: f64) {
        assert!(row < self.n && col < self.n, "entry ({row}, {col}) outside");
        self.values[col * self.n + row] += value;
    }
    fn nrows(&self) -> usize {
        self.n
    }
}
