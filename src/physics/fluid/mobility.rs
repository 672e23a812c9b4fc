//! Dense mobility matrices (velocity from forces) and their factorization (forces from
//! velocities), with faer.
//!
//! A discrete Stokes-flow model is linear: `u = M f` with `M` the mobility (here dense,
//! `3N x 3N` for `N` points or panels, unknowns ordered `[f_0x, f_0y, f_0z, f_1x, ...]`).
//! The resistance problem -- forces that produce prescribed surface velocities -- needs `M^-1`:
//! [`DenseMobility::factorize`] factorizes once (Cholesky when the matrix is symmetric positive
//! definite, as regularized-Stokeslet mobilities are; partial-pivoting LU otherwise, e.g. for the
//! slender-body operator) and [`FactorizedMobility`] solves for as many right-hand sides as
//! wanted at `O(N^2)` each. Rebuild (and refactorize) when the geometry changes.
use faer::linalg::solvers::{Llt, PartialPivLu, Solve};
use faer::{Mat, Side};
use rayon::prelude::*;

use super::stokeslet::{Domain, RegularizedStokeslet};

/// Why a mobility could not be built or factorized.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum MobilityError {
    /// No points or panels at all.
    #[error("mobility has no unknowns ({what})")]
    Empty {
        /// Which model asked.
        what: &'static str,
    },
    /// A matrix entry is not finite.
    #[error("mobility entry ({row}, {col}) is not finite ({value}) in {what}")]
    NotFinite {
        /// Which model asked.
        what: &'static str,
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
        /// The value.
        value: f64,
    },
    /// LU found an exactly singular pivot.
    #[error("mobility of {what} is singular (LU pivot {pivot} is zero)")]
    Singular {
        /// Which model asked.
        what: &'static str,
        /// Index of the zero pivot.
        pivot: usize,
    },
    /// Sizes of the right-hand side and the matrix differ.
    #[error("right-hand side has {got} entries, the mobility of {what} needs {expected}")]
    SizeMismatch {
        /// Which model asked.
        what: &'static str,
        /// Entries expected.
        expected: usize,
        /// Entries given.
        got: usize,
    },
}

/// A dense mobility `u = M f`.
#[derive(Debug, Clone)]
pub struct DenseMobility {
    matrix: Mat<f64>,
    symmetric: bool,
    what: &'static str,
}

impl DenseMobility {
    /// Wraps a square matrix. `symmetric` selects Cholesky (with an LU fallback if the
    /// Cholesky factorization fails) in [`DenseMobility::factorize`]; `what` names the model in
    /// errors.
    pub fn from_matrix(
        matrix: Mat<f64>,
        symmetric: bool,
        what: &'static str,
    ) -> Result<Self, MobilityError> {
        if matrix.nrows() == 0 {
            return Err(MobilityError::Empty { what });
        }
        assert_eq!(matrix.nrows(), matrix.ncols(), "mobility must be square");
        for col in 0..matrix.ncols() {
            for row in 0..matrix.nrows() {
                let value = matrix[(row, col)];
                if !value.is_finite() {
                    return Err(MobilityError::NotFinite {
                        what,
                        row,
                        col,
                        value,
                    });
                }
            }
        }
        Ok(Self {
            matrix,
            symmetric,
            what,
        })
    }

    /// Assembles the regularized-Stokeslet mobility of point forces at `points` in `domain`:
    /// block `(j, k)` is the velocity at `points[j]` per unit force at `points[k]`
    /// ([`Domain::block`]). Columns are filled in parallel (rayon).
    pub fn regularized_stokeslets(
        points: &[[f64; 3]],
        kernel: &RegularizedStokeslet,
        domain: &Domain,
    ) -> Result<Self, MobilityError> {
        let n = 3 * points.len();
        if n == 0 {
            return Err(MobilityError::Empty {
                what: "regularized Stokeslets",
            });
        }
        let mut matrix = Mat::<f64>::zeros(n, n);
        // faer matrices are column major: fill three columns (one source point) per task.
        let mut cols: Vec<_> = matrix.col_iter_mut().collect();
        cols.par_chunks_mut(3).enumerate().for_each(|(k, chunk)| {
            for (j, xj) in points.iter().enumerate() {
                let b = domain.block(kernel, *xj, points[k]);
                for (c, col) in chunk.iter_mut().enumerate() {
                    for r in 0..3 {
                        col[3 * j + r] = b[r][c];
                    }
                }
            }
        });
        Self::from_matrix(matrix, true, "regularized Stokeslets")
    }

    /// [`DenseMobility::regularized_stokeslets`] with a blob per point (`blobs[k]` for
    /// `points[k]`, e.g. [`super::surface_grid::BlobRule::local_blobs`]): block `(j, k)` uses the
    /// kernel with `eps_jk = sqrt(eps_j eps_k)`, symmetric in the pair, so the matrix is
    /// symmetric (its positive definiteness is not guaranteed as for one blob;
    /// [`DenseMobility::factorize`] falls back to LU if Cholesky fails, and
    /// `tests/fluid_plate.rs` checks that Cholesky succeeds on the cosine grids).
    pub fn regularized_stokeslets_local(
        points: &[[f64; 3]],
        blobs: &[f64],
        viscosity: f64,
        domain: &Domain,
    ) -> Result<Self, MobilityError> {
        let n = 3 * points.len();
        if n == 0 {
            return Err(MobilityError::Empty {
                what: "regularized Stokeslets",
            });
        }
        assert_eq!(blobs.len(), points.len(), "one blob per point");
        let mut matrix = Mat::<f64>::zeros(n, n);
        let mut cols: Vec<_> = matrix.col_iter_mut().collect();
        cols.par_chunks_mut(3).enumerate().for_each(|(k, chunk)| {
            for (j, xj) in points.iter().enumerate() {
                let kernel = RegularizedStokeslet {
                    viscosity,
                    blob: (blobs[j] * blobs[k]).sqrt(),
                };
                let b = domain.block(&kernel, *xj, points[k]);
                for (c, col) in chunk.iter_mut().enumerate() {
                    for r in 0..3 {
                        col[3 * j + r] = b[r][c];
                    }
                }
            }
        });
        Self::from_matrix(matrix, true, "regularized Stokeslets (local blobs)")
    }

    /// Number of unknowns (rows).
    pub fn size(&self) -> usize {
        self.matrix.nrows()
    }

    /// The matrix.
    pub fn matrix(&self) -> &Mat<f64> {
        &self.matrix
    }

    /// Velocities from forces: `u = M f`.
    pub fn apply(&self, forces: &[f64]) -> Result<Vec<f64>, MobilityError> {
        let n = self.size();
        if forces.len() != n {
            return Err(MobilityError::SizeMismatch {
                what: self.what,
                expected: n,
                got: forces.len(),
            });
        }
        let f = faer::ColRef::from_slice(forces);
        let u = &self.matrix * f;
        Ok(u.iter().copied().collect())
    }

    /// Factorizes (Cholesky for symmetric matrices, LU otherwise or when Cholesky fails).
    pub fn factorize(&self) -> Result<FactorizedMobility, MobilityError> {
        if self.symmetric {
            if let Ok(llt) = self.matrix.llt(Side::Lower) {
                return Ok(FactorizedMobility {
                    factor: Factor::Cholesky(llt),
                    what: self.what,
                    n: self.size(),
                });
            }
        }
        let lu = self.matrix.partial_piv_lu();
        let u = lu.U();
        for i in 0..self.size() {
            if u[(i, i)] == 0.0 || !u[(i, i)].is_finite() {
                return Err(MobilityError::Singular {
                    what: self.what,
                    pivot: i,
                });
            }
        }
        Ok(FactorizedMobility {
            factor: Factor::Lu(lu),
            what: self.what,
            n: self.size(),
        })
    }
}

#[derive(Debug)]
enum Factor {
    Cholesky(Llt<f64>),
    Lu(PartialPivLu<f64>),
}

/// A factorized mobility: solves `M f = u` for `f` (the resistance problem).
#[derive(Debug)]
pub struct FactorizedMobility {
    factor: Factor,
    what: &'static str,
    n: usize,
}

impl FactorizedMobility {
    /// Number of unknowns.
    pub fn size(&self) -> usize {
        self.n
    }

    /// `true` when the factorization is Cholesky (symmetric positive definite mobility).
    pub fn is_cholesky(&self) -> bool {
        matches!(self.factor, Factor::Cholesky(_))
    }

    /// Forces from velocities: solves `M f = u` in place (`rhs` holds `u` on entry, `f` on exit).
    pub fn solve_in_place(&self, rhs: &mut [f64]) -> Result<(), MobilityError> {
        if rhs.len() != self.n {
            return Err(MobilityError::SizeMismatch {
                what: self.what,
                expected: self.n,
                got: rhs.len(),
            });
        }
        let col = faer::ColMut::from_slice_mut(rhs);
        match &self.factor {
            Factor::Cholesky(f) => f.solve_in_place(col.as_mat_mut()),
            Factor::Lu(f) => f.solve_in_place(col.as_mat_mut()),
        }
        Ok(())
    }

    /// Forces from velocities (allocating).
    pub fn solve(&self, velocities: &[f64]) -> Result<Vec<f64>, MobilityError> {
        let mut v = velocities.to_vec();
        self.solve_in_place(&mut v)?;
        Ok(v)
    }

    /// Solves for several right-hand sides at once (columns of `rhs`, overwritten).
    pub fn solve_columns_in_place(&self, rhs: &mut Mat<f64>) -> Result<(), MobilityError> {
        if rhs.nrows() != self.n {
            return Err(MobilityError::SizeMismatch {
                what: self.what,
                expected: self.n,
                got: rhs.nrows(),
            });
        }
        match &self.factor {
            Factor::Cholesky(f) => f.solve_in_place(rhs.as_mut()),
            Factor::Lu(f) => f.solve_in_place(rhs.as_mut()),
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Solving then applying gives back the right-hand side (both factorizations), and the
    /// Stokeslet mobility of a few scattered points is symmetric and Cholesky-factorizable.
    #[test]
    fn solve_inverts_apply() {
        let pts: Vec<[f64; 3]> = (0..7)
            .map(|i| {
                let t = i as f64;
                [t.cos() * 0.3, (1.7 * t).sin() * 0.2, 0.05 * t]
            })
            .collect();
        let k = RegularizedStokeslet {
            viscosity: 1e-3,
            blob: 0.05,
        };
        let m = DenseMobility::regularized_stokeslets(&pts, &k, &Domain::Unbounded).unwrap();
        let a = m.matrix();
        for i in 0..m.size() {
            for j in 0..m.size() {
                assert!((a[(i, j)] - a[(j, i)]).abs() <= 1e-12 * a[(0, 0)]);
            }
        }
        let fm = m.factorize().unwrap();
        assert!(fm.is_cholesky());
        let u: Vec<f64> = (0..m.size()).map(|i| (i as f64 * 0.37).sin()).collect();
        let f = fm.solve(&u).unwrap();
        let back = m.apply(&f).unwrap();
        for (a, b) in u.iter().zip(&back) {
            assert!((a - b).abs() < 1e-9);
        }
        let nonsym = DenseMobility::from_matrix(m.matrix().clone(), false, "test").unwrap();
        let f2 = nonsym.factorize().unwrap().solve(&u).unwrap();
        for (a, b) in f.iter().zip(&f2) {
            assert!((a - b).abs() < 1e-6 * a.abs().max(1.0));
        }
        assert!(matches!(
            fm.solve(&[1.0]),
            Err(MobilityError::SizeMismatch { .. })
        ));
    }
}
