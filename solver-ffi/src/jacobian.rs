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
    /// Direct access to the storage when the matrix is banded: [`BandStorageMut::add`] is
    /// the same write as [`JacobianMut::add`], inlined into the caller's loops instead of a
    /// call through the trait object per entry.
    fn band(&mut self) -> Option<BandStorageMut<'_>> {
        None
    }
}

/// Panics unless (row, col) is inside the n x n matrix.
#[inline(always)]
fn check_inside(n: usize, row: usize, col: usize) {
    if row >= n || col >= n {
        outside(n, None, row, col);
    }
}

/// Where entry (row, col) sits in its column of band storage whose diagonal is `s_mu` into
/// the column; panics outside the n x n matrix or outside the band (upper, lower). One test on
/// the hot path, the messages in [`outside`].
#[inline(always)]
fn band_offset(
    n: usize,
    (upper, lower): (usize, usize),
    s_mu: usize,
    row: usize,
    col: usize,
) -> usize {
    if row >= n || col >= n || col > row + upper || row > col + lower {
        outside(n, Some((upper, lower)), row, col);
    }
    s_mu + row - col
}

/// The panic of a write outside the matrix, or outside its band.
#[cold]
#[inline(never)]
fn outside(n: usize, band: Option<(usize, usize)>, row: usize, col: usize) -> ! {
    match band {
        Some((upper, lower)) if row < n && col < n => {
            panic!("Jacobian entry ({row}, {col}) outside the band (upper {upper}, lower {lower})")
        }
        _ => panic!("Jacobian entry ({row}, {col}) outside the {n} x {n} matrix"),
    }
}

/// A band matrix's storage: entry (row, col) of the band is `data[col * ldim + s_mu + row -
/// col]` (SUNDIALS' band layout, columns of `ldim` reals, the diagonal `s_mu` into each).
pub struct BandStorageMut<'a> {
    data: &'a mut [f64],
    n: usize,
    ldim: usize,
    s_mu: usize,
    upper: usize,
    lower: usize,
}

impl BandStorageMut<'_> {
    /// Add `value` to entry (row, col); panics outside the matrix or its band, as
    /// [`JacobianMut::add`] does.
    #[inline]
    pub fn add(&mut self, row: usize, col: usize, value: f64) {
        let offset = band_offset(self.n, (self.upper, self.lower), self.s_mu, row, col);
        self.data[col * self.ldim + offset] += value;
    }
}

/// A view of an IDA-owned SUNMatrix as a [`JacobianMut`].
pub(crate) struct MatrixView<'a> {
    /// Column pointers; for band storage each points at the stored (extended) upper diagonal.
    cols: &'a [*mut f64],
    n: usize,
    layout: MatrixLayout,
    /// Band storage: offset of the main diagonal inside each column (`s_mu`).
    diagonal_offset: usize,
    /// Band storage: the contiguous data (`ldata` reals, column j at `j * ldim`), `ldim`.
    band_data: (*mut f64, usize, usize),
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
                    band_data: (std::ptr::null_mut(), 0, 0),
                }
            }
            MatrixLayout::Band { .. } => {
                let content = (*m).content as sys::SUNMatrixContent_Band;
                MatrixView {
                    cols: slice_or_empty((*content).cols, n),
                    n,
                    layout,
                    diagonal_offset: (*content).s_mu as usize,
                    band_data: (
                        (*content).data,
                        (*content).ldata as usize,
                        (*content).ldim as usize,
                    ),
                }
            }
        }
    }

    fn entry(&mut self, row: usize, col: usize) -> &mut f64 {
        let offset = match self.layout {
            MatrixLayout::Dense => {
                check_inside(self.n, row, col);
                row
            }
            MatrixLayout::Band { upper, lower } => {
                band_offset(self.n, (upper, lower), self.diagonal_offset, row, col)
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
    fn band(&mut self) -> Option<BandStorageMut<'_>> {
        let MatrixLayout::Band { upper, lower } = self.layout else {
            return None;
        };
        let (data, ldata, ldim) = self.band_data;
        if data.is_null() || ldata < self.n * ldim {
            return None;
        }
        // SAFETY: a live band SUNMatrix's `data` holds `ldata` reals (its columns are the
        // `ldim`-real runs the column pointers of `entry` point into), lent to us exclusively
        // for 'a, and `&mut self` keeps `entry` from writing while the slice lives.
        let data = unsafe { std::slice::from_raw_parts_mut(data, ldata) };
        Some(BandStorageMut {
            data,
            n: self.n,
            ldim,
            s_mu: self.diagonal_offset,
            upper,
            lower,
        })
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

#[cfg(test)]
mod tests {
    use super::{JacobianMut, MatrixView};
    use crate::handle::{Context, Matrix};
    use sundials_sys as sys;

    /// The entries of a band SUNMatrix, row-major, zero outside the band.
    fn entries(m: &Matrix, n: usize) -> Vec<f64> {
        let mut out = vec![0.0; n * n];
        let crate::handle::MatrixLayout::Band { upper, lower } = m.layout() else {
            unreachable!()
        };
        for c in 0..n {
            for r in c.saturating_sub(upper)..(c + lower + 1).min(n) {
                // SAFETY: a live band matrix, (r, c) inside its band.
                out[r * n + c] = unsafe {
                    let content = (*m.as_raw()).content as sys::SUNMatrixContent_Band;
                    *(*(*content).cols.add(c)).add((*content).s_mu as usize + r - c)
                };
            }
        }
        out
    }

    #[test]
    fn band_storage_writes_the_entries_the_trait_writes_and_refuses_the_same() {
        let ctx = Context::new().unwrap();
        let (n, upper, lower) = (9, 2, 3);
        // Storage wider than the band (as IDA's band LU keeps it) and as narrow as the band.
        for storage_upper in [upper + lower, upper] {
            let (a, b) = (
                Matrix::band_with_storage(n, upper, lower, storage_upper, &ctx).unwrap(),
                Matrix::band_with_storage(n, upper, lower, storage_upper, &ctx).unwrap(),
            );
            let writes: Vec<(usize, usize, f64)> = (0..n)
                .flat_map(|c| {
                    (c.saturating_sub(upper)..(c + lower + 1).min(n))
                        .map(move |r| (r, c, 1.0 + r as f64 * 0.5 - c as f64 * 0.25))
                })
                .chain([(4, 4, 0.125), (5, 3, -2.0)])
                .collect();
            // SAFETY: live band matrices of size n, lent to the views alone.
            let (mut va, mut vb) = unsafe {
                (
                    MatrixView::new(a.as_raw(), n, a.layout()),
                    MatrixView::new(b.as_raw(), n, b.layout()),
                )
            };
            let mut band = va.band().expect("a band view");
            for &(r, c, v) in &writes {
                band.add(r, c, v);
                vb.add(r, c, v);
            }
            assert_eq!(entries(&a, n), entries(&b, n));
            assert_eq!(entries(&a, n)[5 * n + 3], 1.0 + 2.5 - 0.75 - 2.0);
            let refused = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                va.band().unwrap().add(0, 3, 1.0)
            }));
            let message = *refused.unwrap_err().downcast::<String>().unwrap();
            assert!(
                message.contains("(0, 3) outside the band (upper 2, lower 3)"),
                "{message}"
            );
        }
    }
}
