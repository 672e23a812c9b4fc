//! Owners of SUNDIALS C handles. Each newtype owns exactly one handle, frees it exactly once in
//! its `Drop`, and is never `Clone`. The solver ([`crate::Ida`]) declares its fields in the
//! order they must be dropped: IDA memory, linear solver, matrix, vectors, context.

use crate::error::IdaError;
use std::os::raw::c_void;
use std::ptr::NonNull;
use sundials_sys as sys;

/// A `SUNContext` (SUNDIALS 6: every object is created in one).
pub struct Context(NonNull<sys::_SUNContext>);

impl Context {
    pub fn new() -> Result<Self, IdaError> {
        let mut ctx: sys::SUNContext = std::ptr::null_mut();
        // SAFETY: SUNContext_Create writes a fresh context to `ctx`; a NULL communicator is what
        // serial (non-MPI) builds expect.
        let rc = unsafe { sys::SUNContext_Create(std::ptr::null_mut(), &mut ctx) };
        match NonNull::new(ctx) {
            Some(p) if rc == 0 => Ok(Context(p)),
            _ => Err(IdaError::Allocation("SUNContext_Create")),
        }
    }
    pub fn as_raw(&self) -> sys::SUNContext {
        self.0.as_ptr()
    }
}

impl Drop for Context {
    fn drop(&mut self) {
        let mut p = self.0.as_ptr();
        // SAFETY: we own the context; every object created in it is dropped before (field order
        // of the owners), and SUNContext_Free is called once.
        unsafe {
            sys::SUNContext_Free(&mut p);
        }
    }
}

/// A serial `N_Vector` that owns its data.
pub struct Vector {
    raw: NonNull<sys::_generic_N_Vector>,
    len: usize,
}

impl Vector {
    /// A new serial vector holding a copy of `values`.
    pub fn from_slice(values: &[f64], ctx: &Context) -> Result<Self, IdaError> {
        let len = values.len();
        let n = sys::sunindextype::try_from(len)
            .map_err(|_| IdaError::BadInput(format!("vector length {len} too large")))?;
        // SAFETY: the context is valid; N_VNew_Serial allocates `n` reals it owns.
        let raw = unsafe { sys::N_VNew_Serial(n, ctx.as_raw()) };
        let raw = NonNull::new(raw).ok_or(IdaError::Allocation("N_VNew_Serial"))?;
        // SAFETY: a fresh serial vector with its own ops table.
        unsafe { crate::vector_ops::install(raw.as_ptr()) };
        let mut v = Vector { raw, len };
        v.as_mut_slice().copy_from_slice(values);
        Ok(v)
    }
    pub fn as_raw(&self) -> sys::N_Vector {
        self.raw.as_ptr()
    }
    pub fn as_slice(&self) -> &[f64] {
        // SAFETY: the serial vector owns `len` contiguous reals; the borrow of `self` keeps them
        // alive and IDA only writes them during calls that take `&mut` of the owner.
        unsafe { borrowed_slice(self.raw.as_ptr(), self.len) }
    }
    pub fn as_mut_slice(&mut self) -> &mut [f64] {
        // SAFETY: as above, and `&mut self` makes the access exclusive.
        unsafe { borrowed_slice_mut(self.raw.as_ptr(), self.len) }
    }
}

impl Drop for Vector {
    fn drop(&mut self) {
        // SAFETY: we own the vector and destroy it once.
        unsafe { sys::N_VDestroy(self.raw.as_ptr()) }
    }
}

/// View of the data of a serial N_Vector that IDA lends to a callback.
///
/// # Safety
/// `v` must be a live serial N_Vector of at least `len` reals, not written to while the slice is
/// alive (for `len == 0` it may be anything).
pub(crate) unsafe fn borrowed_slice<'a>(v: sys::N_Vector, len: usize) -> &'a [f64] {
    if len == 0 {
        return &[];
    }
    let p = sys::N_VGetArrayPointer(v);
    std::slice::from_raw_parts(p, len)
}

/// Mutable view of the data of a serial N_Vector that IDA lends to a callback.
///
/// # Safety
/// As [`borrowed_slice`], and no other reference to these reals may exist while it is alive.
pub(crate) unsafe fn borrowed_slice_mut<'a>(v: sys::N_Vector, len: usize) -> &'a mut [f64] {
    if len == 0 {
        return &mut [];
    }
    let p = sys::N_VGetArrayPointer(v);
    std::slice::from_raw_parts_mut(p, len)
}

/// Storage layout of a [`Matrix`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MatrixLayout {
    Dense,
    Band { upper: usize, lower: usize },
}

/// A `SUNMatrix`, dense or banded.
pub struct Matrix {
    raw: NonNull<sys::_generic_SUNMatrix>,
    layout: MatrixLayout,
}

impl Matrix {
    pub fn dense(n: usize, ctx: &Context) -> Result<Self, IdaError> {
        let ni = index(n)?;
        // SAFETY: valid context; SUNDenseMatrix allocates an n x n matrix it owns.
        let raw = unsafe { sys::SUNDenseMatrix(ni, ni, ctx.as_raw()) };
        let raw = NonNull::new(raw).ok_or(IdaError::Allocation("SUNDenseMatrix"))?;
        // SAFETY: a fresh dense matrix with its own ops table (SUNMatNewEmpty allocates one per
        // matrix); `zero_dense` clears exactly its `ldata` reals.
        unsafe { (*(*raw.as_ptr()).ops).zero = Some(zero_dense) };
        Ok(Matrix {
            raw,
            layout: MatrixLayout::Dense,
        })
    }
    /// A band matrix with the extra `lower` upper diagonals SUNDIALS' own band LU factors into.
    pub fn band(n: usize, upper: usize, lower: usize, ctx: &Context) -> Result<Self, IdaError> {
        Self::band_with_storage(n, upper, lower, upper + lower, ctx)
    }

    /// A band matrix that stores `storage_upper` >= `upper` diagonals above the main one: `upper`
    /// for a solver that factors its own copy (nothing to zero and fill beyond the band).
    pub fn band_with_storage(
        n: usize,
        upper: usize,
        lower: usize,
        storage_upper: usize,
        ctx: &Context,
    ) -> Result<Self, IdaError> {
        if n > 0 && (upper >= n || lower >= n) {
            return Err(IdaError::BadInput(format!(
                "band widths upper {upper}, lower {lower} must be below the system size {n}"
            )));
        }
        if storage_upper < upper {
            return Err(IdaError::BadInput(format!(
                "band storage of {storage_upper} upper diagonals is narrower than the band ({upper})"
            )));
        }
        // SAFETY: valid context; SUNBandMatrixStorage allocates the band storage (storage_upper
        // diagonals above the main one, `lower` below) and owns it.
        let raw = unsafe {
            sys::SUNBandMatrixStorage(
                index(n)?,
                index(upper)?,
                index(lower)?,
                index(storage_upper)?,
                ctx.as_raw(),
            )
        };
        let raw = NonNull::new(raw).ok_or(IdaError::Allocation("SUNBandMatrix"))?;
        // SAFETY: a fresh band matrix with its own ops table (SUNMatNewEmpty allocates one per
        // matrix); `zero_band` clears exactly its `ldata` reals.
        unsafe { (*(*raw.as_ptr()).ops).zero = Some(zero_band) };
        Ok(Matrix {
            raw,
            layout: MatrixLayout::Band { upper, lower },
        })
    }
    pub fn as_raw(&self) -> sys::SUNMatrix {
        self.raw.as_ptr()
    }
    pub fn layout(&self) -> MatrixLayout {
        self.layout
    }
}

// IDA zeroes the iteration matrix before every Jacobian evaluation (`SUNMatZero`). Debian's
// libsundials 6.4 is compiled without optimization and its element-by-element loop cost 3 % of
// a massless run (`SUNMatZero_Band`, callgrind); these replace the `zero` op of our matrices
// with a fill compiled here (the same zeros).

/// # Safety
/// `a` must be a live dense SUNMatrix (IDA calls it on the matrix we attached).
unsafe extern "C" fn zero_dense(a: sys::SUNMatrix) -> std::os::raw::c_int {
    // SAFETY: a dense matrix owns `ldata` = M N contiguous reals at `data`.
    unsafe {
        let c = (*a).content as sys::SUNMatrixContent_Dense;
        fill_zero((*c).data, (*c).ldata);
    }
    0
}

/// # Safety
/// `a` must be a live band SUNMatrix (IDA calls it on the matrix we attached).
unsafe extern "C" fn zero_band(a: sys::SUNMatrix) -> std::os::raw::c_int {
    // SAFETY: a band matrix owns `ldata` = ldim N contiguous reals at `data`.
    unsafe {
        let c = (*a).content as sys::SUNMatrixContent_Band;
        fill_zero((*c).data, (*c).ldata);
    }
    0
}

/// # Safety
/// `data` must point at `len` writable reals (or `len` be 0).
unsafe fn fill_zero(data: *mut f64, len: sys::sunindextype) {
    if len > 0 && !data.is_null() {
        // SAFETY: by the contract above.
        unsafe { std::slice::from_raw_parts_mut(data, len as usize) }.fill(0.0);
    }
}

impl Drop for Matrix {
    fn drop(&mut self) {
        // SAFETY: we own the matrix; the linear solver that references it is dropped before.
        unsafe { sys::SUNMatDestroy(self.raw.as_ptr()) }
    }
}

/// A `SUNLinearSolver`.
pub struct LinearSolver(NonNull<sys::_generic_SUNLinearSolver>);

impl LinearSolver {
    /// SUNDIALS' dense or band direct solver, matching the matrix layout.
    pub fn direct(template: &Vector, matrix: &Matrix, ctx: &Context) -> Result<Self, IdaError> {
        let (raw, name) = match matrix.layout() {
            // SAFETY: vector, matrix and context are live and the matrix layout matches.
            MatrixLayout::Dense => (
                unsafe { sys::SUNLinSol_Dense(template.as_raw(), matrix.as_raw(), ctx.as_raw()) },
                "SUNLinSol_Dense",
            ),
            // SAFETY: as above.
            MatrixLayout::Band { .. } => (
                unsafe { sys::SUNLinSol_Band(template.as_raw(), matrix.as_raw(), ctx.as_raw()) },
                "SUNLinSol_Band",
            ),
        };
        NonNull::new(raw)
            .map(LinearSolver)
            .ok_or(IdaError::Allocation(name))
    }
    /// Take ownership of a linear solver built elsewhere (the custom-solver seam).
    ///
    /// # Safety
    /// `raw` must be a valid SUNLinearSolver whose `free` op releases everything it owns, and
    /// nothing else may free it.
    pub(crate) unsafe fn from_raw(
        raw: sys::SUNLinearSolver,
        name: &'static str,
    ) -> Result<Self, IdaError> {
        NonNull::new(raw)
            .map(LinearSolver)
            .ok_or(IdaError::Allocation(name))
    }
    pub fn as_raw(&self) -> sys::SUNLinearSolver {
        self.0.as_ptr()
    }
}

impl Drop for LinearSolver {
    fn drop(&mut self) {
        // SAFETY: we own the solver; IDA memory (which references it) is dropped before.
        unsafe {
            sys::SUNLinSolFree(self.0.as_ptr());
        }
    }
}

/// The IDA integrator memory (`void *ida_mem`).
pub struct IdaMemory(NonNull<c_void>);

impl IdaMemory {
    pub fn new(ctx: &Context) -> Result<Self, IdaError> {
        // SAFETY: valid context.
        let raw = unsafe { sys::IDACreate(ctx.as_raw()) };
        NonNull::new(raw)
            .map(IdaMemory)
            .ok_or(IdaError::Allocation("IDACreate"))
    }
    pub fn as_raw(&self) -> *mut c_void {
        self.0.as_ptr()
    }
}

impl Drop for IdaMemory {
    fn drop(&mut self) {
        let mut p = self.0.as_ptr();
        // SAFETY: we own the memory and free it once; IDAFree detaches (does not free) the linear
        // solver and matrix, which are dropped after.
        unsafe { sys::IDAFree(&mut p) }
    }
}

fn index(n: usize) -> Result<sys::sunindextype, IdaError> {
    sys::sunindextype::try_from(n).map_err(|_| IdaError::BadInput(format!("size {n} too large")))
}
