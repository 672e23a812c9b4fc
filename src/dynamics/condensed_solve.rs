//! The Newton system of the rod DAE with the auxiliary states of its terms
//! ([`crate::dynamics::contract::AuxiliaryStates`]: the unsteady fluid's memory states)
//! condensed out: a Schur complement on IDA's band iteration matrix, so that the band LU
//! ([`crate::dynamics::band_solve`]) factorizes only the rod's own unknowns. Nothing here knows
//! the fluid: the eliminated unknowns and the structure come from the rod's sparsity pattern.
//!
//! # The elimination
//! Order the unknowns as kept (a) and eliminated (e). The Newton system J dx = b reads
//!
//! ```text
//! [ A  B ] [x_a]   [b_a]
//! [ C  D ] [x_e] = [b_e]
//! ```
//!
//! with D diagonal: each memory state p of node k has the rate equation p' = -lambda (p + a w),
//! w the node's velocity component in the section frame
//! ([`crate::physics::fluid::unsteady::MemoryKernel`]), whose Jacobian row is (cj + lambda) on
//! the diagonal and couplings to node k's velocity and the angles of its segments (row C), and
//! the state enters only node k's force balance (column B). Then exactly
//!
//! ```text
//! (A - B D^-1 C) x_a = b_a - B D^-1 b_e,      x_e = D^-1 (b_e - C x_a).
//! ```
//!
//! B D^-1 C only touches entries A already has (node k's force balance against node k's
//! velocity and its segments' angles), so the reduced matrix has the bandwidths of the rod
//! without memory states, widened only by what the unsteady fluid itself couples (its reactive
//! flux reaches a node's neighbours): at 32 elements with the Fig. 9 swimmer's 26 memory states
//! per node, 1184 unknowns of half-bandwidths 39 (below) and 70 (above) become 326 of 13 and
//! 18, against 11 and 10 with body inertia alone. The condensed solve is the uncondensed one
//! up to round-off (`condensed_newton_solve_is_the_full_one` in `rod.rs` compares them on the
//! rod's Jacobian at a random state), so IDA's Newton iterates are the same.
//!
//! # Structure
//! Which entries of B and C exist is taken once from the Jacobian's sparsity pattern (every
//! entry the Jacobian writes, whatever its value: [`crate::dynamics::rod::RodModel::sparsity`]),
//! as are the reduced bandwidths (the kept entries and the fill B D^-1 C, renumbered). An
//! eliminated row that holds another eliminated unknown, or lacks its diagonal, is refused
//! ([`CondensationError`]): D would not be diagonal.
//!
//! # Real and complex shifts
//! The elimination needs only D diagonal, not real: [`CondensedBandLu`] is generic over the
//! scalar ([`BandScalar`]). IDA's iteration matrix J_y + cj J_y' and Radau's real stage system
//! (gamma/h) J_y' + J_y are real, Radau's complex one ((alpha + i beta)/h) J_y' + J_y
//! ([`crate::dynamics::radau::linear`]) is complex: a memory state's diagonal is then
//! (alpha + i beta)/h + lambda, never zero for lambda > 0, and the same structure (the pattern
//! of J_y and J_y' together) serves all three.
use std::fmt::Debug;
use std::iter::Sum;
use std::ops::{Add, Div, Mul, Sub, SubAssign};

use nalgebra::Complex;
use solver_ffi::{BandMatrixRef, CallbackError, RustBandLinearSolver, RustLinearSolver};

use faer::traits::ComplexField;

use crate::dynamics::band_solve::{BandLu, SingularBand};
use crate::dynamics::dense_lu::DenseLu;
use crate::dynamics::radau::complex_band::ComplexBandLu;

/// A scalar of a condensed solve and its band LU: f64 ([`BandLu`]) or `Complex<f64>`
/// ([`ComplexBandLu`]).
pub trait BandScalar:
    Copy
    + Debug
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + SubAssign
    + Sum
    + ComplexField
    + 'static
{
    /// The band LU of matrices of this scalar.
    type Lu: Debug + Clone + Default;
    const ZERO: Self;
    const ONE: Self;
    fn is_finite(self) -> bool;
    /// Factorizes the n x n band matrix whose column j holds rows j - ku ..= j + kl in
    /// `band[j * (kl + ku + 1)..]` (SUNDIALS' band storage).
    fn factor_band(
        lu: &mut Self::Lu,
        shape: (usize, usize, usize),
        band: &[Self],
    ) -> Result<(), SingularBand>;
    /// Overwrites `x` with the solution for the last factorization.
    fn solve_band(lu: &mut Self::Lu, x: &mut [Self]);
}

impl BandScalar for f64 {
    type Lu = BandLu;
    const ZERO: f64 = 0.0;
    const ONE: f64 = 1.0;
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    fn factor_band(
        lu: &mut BandLu,
        (n, kl, ku): (usize, usize, usize),
        band: &[f64],
    ) -> Result<(), SingularBand> {
        let width = kl + ku + 1;
        lu.factor_columns(n, kl, ku, |j| &band[j * width..(j + 1) * width])
    }
    fn solve_band(lu: &mut BandLu, x: &mut [f64]) {
        BandLu::solve(lu, x);
    }
}

impl BandScalar for Complex<f64> {
    type Lu = ComplexBandLu;
    const ZERO: Complex<f64> = Complex::new(0.0, 0.0);
    const ONE: Complex<f64> = Complex::new(1.0, 0.0);
    fn is_finite(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
    fn factor_band(
        lu: &mut ComplexBandLu,
        (n, kl, ku): (usize, usize, usize),
        band: &[Complex<f64>],
    ) -> Result<(), SingularBand> {
        let width = kl + ku + 1;
        lu.factor_columns((n, kl, ku), |j| &band[j * width..(j + 1) * width])
            .map_err(|e| SingularBand { column: e.column })
    }
    fn solve_band(lu: &mut ComplexBandLu, x: &mut [Complex<f64>]) {
        lu.solve(x);
    }
}

/// Why a set of unknowns cannot be condensed out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum CondensationError {
    /// An eliminated row depends on another eliminated unknown: D is not diagonal.
    #[error("eliminated unknown {col} appears in the row of eliminated unknown {row}")]
    Coupled { row: usize, col: usize },
    /// An eliminated row does not hold its own unknown.
    #[error("the row of eliminated unknown {index} has no diagonal entry")]
    NoDiagonal { index: usize },
    /// An index of the pattern or of the eliminated set is outside the n x n matrix.
    #[error("entry ({row}, {col}) is outside the {n} x {n} matrix")]
    Outside { row: usize, col: usize, n: usize },
}

/// A run of consecutive eliminated unknowns that share their kept rows (column B) and kept
/// columns (row C): a node's memory states.
#[derive(Debug, Clone, PartialEq)]
struct Group {
    /// Full index of the first eliminated unknown; the run is `first..first + len`.
    first: usize,
    len: usize,
    /// Kept rows i with A(i, e), as (full, reduced) indices.
    rows: Vec<(usize, usize)>,
    /// Kept columns j with A(e, j), likewise.
    cols: Vec<(usize, usize)>,
    /// Where the group's values start in `bd_values` (rows x len, by row) and `c_values`
    /// (cols x len, by column) and its 1 / D in `inv_diag` (len).
    b_offset: usize,
    c_offset: usize,
    d_offset: usize,
}

/// Which unknowns are eliminated, where their couplings sit and the reduced band.
#[derive(Debug, Clone, PartialEq)]
pub struct Condensation {
    n: usize,
    /// Full index of reduced unknown r.
    kept: Vec<usize>,
    groups: Vec<Group>,
    /// Lower and upper bandwidths of the reduced matrix A - B D^-1 C.
    kl: usize,
    ku: usize,
}

/// The kept rows (column B) and kept columns (row C) of each eliminated unknown, in its order.
type Couplings = (Vec<Vec<(usize, usize)>>, Vec<Vec<(usize, usize)>>);

impl Condensation {
    /// The condensation of the n x n matrix with nonzero `pattern` (row, col pairs, repeats
    /// allowed) that eliminates the unknowns marked in `eliminate` (length n).
    pub fn new(
        n: usize,
        pattern: &[(usize, usize)],
        eliminate: &[bool],
    ) -> Result<Condensation, CondensationError> {
        if eliminate.len() != n {
            return Err(CondensationError::Outside {
                row: eliminate.len(),
                col: 0,
                n,
            });
        }
        let kept: Vec<usize> = (0..n).filter(|&i| !eliminate[i]).collect();
        let eliminated: Vec<usize> = (0..n).filter(|&i| eliminate[i]).collect();
        let mut entries: Vec<(usize, usize)> = pattern.to_vec();
        entries.sort_unstable();
        entries.dedup();
        let ((b_lists, c_lists), (mut kl, mut ku)) =
            couplings(n, &entries, eliminate, &kept, &eliminated)?;
        // The fill B D^-1 C: every row of column B against every column of row C.
        for (b, c) in b_lists.iter().zip(&c_lists) {
            for &(_, ri) in b {
                for &(_, rj) in c {
                    kl = kl.max(ri.saturating_sub(rj));
                    ku = ku.max(rj.saturating_sub(ri));
                }
            }
        }
        let mut groups: Vec<Group> = Vec::new();
        let (mut b_offset, mut c_offset) = (0, 0);
        for (q, &e) in eliminated.iter().enumerate() {
            if let Some(g) = groups.last_mut() {
                if g.first + g.len == e && g.rows == b_lists[q] && g.cols == c_lists[q] {
                    g.len += 1;
                    b_offset += g.rows.len();
                    c_offset += g.cols.len();
                    continue;
                }
            }
            groups.push(Group {
                first: e,
                len: 1,
                rows: b_lists[q].clone(),
                cols: c_lists[q].clone(),
                b_offset,
                c_offset,
                d_offset: q,
            });
            b_offset += b_lists[q].len();
            c_offset += c_lists[q].len();
        }
        Ok(Condensation {
            n,
            kept,
            groups,
            kl,
            ku,
        })
    }

    /// Unknowns of the full system.
    pub fn size(&self) -> usize {
        self.n
    }

    /// Unknowns left in the factorized system.
    pub fn reduced_size(&self) -> usize {
        self.kept.len()
    }

    /// Lower and upper bandwidths of the reduced matrix.
    pub fn reduced_bandwidths(&self) -> (usize, usize) {
        (self.kl, self.ku)
    }

    /// Whether the reduced matrix is factorized dense (faer's blocked LU,
    /// [`crate::dynamics::dense_lu::DenseLu`]) rather than as a band: when its band covers half
    /// the matrix or more (a free frame couples the rod's two ends), the criterion by which IDA's
    /// options choose the dense LU for a whole matrix.
    pub fn reduced_is_dense(&self) -> bool {
        self.kl + self.ku + 1 >= self.kept.len() / 2
    }

    /// Number of eliminated unknowns.
    fn eliminated(&self) -> usize {
        self.groups.iter().map(|g| g.len).sum()
    }
}

/// Sorts the pattern's entries into the kept block (its bandwidths, renumbered), the columns B
/// and the rows C of the eliminated unknowns; refuses a D that is not diagonal.
fn couplings(
    n: usize,
    entries: &[(usize, usize)],
    eliminate: &[bool],
    kept: &[usize],
    eliminated: &[usize],
) -> Result<(Couplings, (usize, usize)), CondensationError> {
    let mut reduced = vec![usize::MAX; n];
    for (r, &i) in kept.iter().enumerate() {
        reduced[i] = r;
    }
    let mut number = vec![usize::MAX; n];
    for (q, &e) in eliminated.iter().enumerate() {
        number[e] = q;
    }
    let (mut b_lists, mut c_lists) = (
        vec![Vec::new(); eliminated.len()],
        vec![Vec::new(); eliminated.len()],
    );
    let mut diagonal = vec![false; eliminated.len()];
    let (mut kl, mut ku) = (0, 0);
    for &(i, j) in entries {
        if i >= n || j >= n {
            return Err(CondensationError::Outside { row: i, col: j, n });
        }
        match (eliminate[i], eliminate[j]) {
            (false, false) => {
                kl = kl.max(reduced[i].saturating_sub(reduced[j]));
                ku = ku.max(reduced[j].saturating_sub(reduced[i]));
            }
            (false, true) => b_lists[number[j]].push((i, reduced[i])),
            (true, false) => c_lists[number[i]].push((j, reduced[j])),
            (true, true) if i == j => diagonal[number[i]] = true,
            (true, true) => return Err(CondensationError::Coupled { row: i, col: j }),
        }
    }
    if let Some(q) = diagonal.iter().position(|&d| !d) {
        return Err(CondensationError::NoDiagonal {
            index: eliminated[q],
        });
    }
    // Entries come sorted by row, then column: each row C is in column order, and so that
    // groups compare equal, each column B is sorted by row too.
    for b in &mut b_lists {
        b.sort_unstable();
    }
    Ok(((b_lists, c_lists), (kl, ku)))
}

/// A zero pivot of the eliminated block D, or of the reduced band.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum SingularCondensed {
    #[error("zero diagonal at eliminated unknown {index}")]
    Eliminated { index: usize },
    #[error("reduced system: {0}")]
    Reduced(#[from] crate::dynamics::band_solve::SingularBand),
}

/// The condensed band solver: [`Condensation`]'s structure, the values of D, B and C of the last
/// setup and the band LU of the reduced matrix, in reals or complex numbers ([`BandScalar`]).
#[derive(Debug, Clone)]
pub struct CondensedBandLu<T: BandScalar = f64> {
    structure: Condensation,
    /// 1 / D(e, e) per eliminated unknown, in order.
    inv_diag: Vec<T>,
    /// B D^-1 and C, group by group ([`Group`]).
    bd_values: Vec<T>,
    c_values: Vec<T>,
    /// The entries a factorization reads ([`CondensedBandLu::positions`]).
    positions: Vec<(usize, usize)>,
    /// The reduced matrix in SUNDIALS' band columns (rows j - ku ..= j + kl of column j).
    band: Vec<T>,
    lu: T::Lu,
    /// With [`Condensation::reduced_is_dense`]: the reduced matrix by columns (r x r) and its
    /// dense LU, in place of `lu`.
    dense: Option<(Vec<T>, DenseLu<T>)>,
    /// The reduced right-hand side.
    rhs: Vec<T>,
    /// A group's x_e.
    scratch: Vec<T>,
}

impl<T: BandScalar> CondensedBandLu<T> {
    /// The solver of `structure`, its reduced matrix factorized dense or as a band by
    /// [`Condensation::reduced_is_dense`].
    pub fn new(structure: Condensation) -> CondensedBandLu<T> {
        let dense = structure.reduced_is_dense();
        CondensedBandLu::with_reduced_storage(structure, dense)
    }

    /// The solver of `structure` with the reduced matrix factorized dense (faer) or as a band,
    /// as asked.
    pub fn with_reduced_storage(structure: Condensation, dense: bool) -> CondensedBandLu<T> {
        let r = structure.kept.len();
        let (kl, ku) = (structure.kl, structure.ku);
        let size = |f: fn(&Group) -> usize| structure.groups.iter().map(|g| f(g) * g.len).sum();
        let longest = structure.groups.iter().map(|g| g.len).max().unwrap_or(0);
        CondensedBandLu {
            inv_diag: vec![T::ZERO; structure.eliminated()],
            bd_values: vec![T::ZERO; size(|g| g.rows.len())],
            c_values: vec![T::ZERO; size(|g| g.cols.len())],
            positions: read_positions(&structure),
            band: vec![T::ZERO; r * (kl + ku + 1)],
            lu: T::Lu::default(),
            dense: dense.then(|| (vec![T::ZERO; r * r], DenseLu::default())),
            rhs: vec![T::ZERO; r],
            scratch: vec![T::ZERO; longest],
            structure,
        }
    }

    /// Factorizes the matrix whose entry (i, j) is `entry(i, j)` (zero outside its pattern):
    /// reads D, B and C, forms A - B D^-1 C and factorizes it.
    pub fn factor(&mut self, entry: impl Fn(usize, usize) -> T) -> Result<(), SingularCondensed> {
        let positions = std::mem::take(&mut self.positions);
        let result = self.factor_at(|k| {
            let (i, j) = positions[k];
            entry(i, j)
        });
        self.positions = positions;
        result
    }

    /// The entries (i, j) a factorization reads, in the order [`CondensedBandLu::factor_at`]
    /// numbers them.
    pub fn positions(&self) -> &[(usize, usize)] {
        &self.positions
    }

    /// [`CondensedBandLu::factor`] with the entry at `positions()[k]` given as `value(k)`: a
    /// caller that stores the matrix maps the positions to its storage once.
    pub fn factor_at(&mut self, value: impl Fn(usize) -> T) -> Result<(), SingularCondensed> {
        let s = &self.structure;
        let mut k = 0;
        let mut next = || {
            k += 1;
            value(k - 1)
        };
        // Group by group (the order of `read_positions`): D, then B D^-1 by rows, then C.
        for g in &s.groups {
            let inv = &mut self.inv_diag[g.d_offset..g.d_offset + g.len];
            for (q, v) in inv.iter_mut().enumerate() {
                let d = next();
                if d == T::ZERO || !d.is_finite() {
                    return Err(SingularCondensed::Eliminated { index: g.first + q });
                }
                *v = T::ONE / d;
            }
            let b = &mut self.bd_values[g.b_offset..g.b_offset + g.rows.len() * g.len];
            for row in b.chunks_exact_mut(g.len) {
                for (v, &inv) in row.iter_mut().zip(inv.iter()) {
                    *v = next() * inv;
                }
            }
            let c = &mut self.c_values[g.c_offset..g.c_offset + g.cols.len() * g.len];
            c.iter_mut().for_each(|v| *v = next());
        }
        let (r, kl, ku) = (s.kept.len(), s.kl, s.ku);
        let width = kl + ku + 1;
        for (rj, column) in self.band.chunks_exact_mut(width).enumerate() {
            for (offset, entry) in column.iter_mut().enumerate() {
                // Row rj - ku + offset of the reduced matrix.
                *entry = match (rj + offset).checked_sub(ku) {
                    Some(ri) if ri < r => next(),
                    _ => T::ZERO,
                };
            }
        }
        for g in &s.groups {
            let bd = &self.bd_values[g.b_offset..g.b_offset + g.rows.len() * g.len];
            let c = &self.c_values[g.c_offset..g.c_offset + g.cols.len() * g.len];
            for (&(_, ri), bd_row) in g.rows.iter().zip(bd.chunks_exact(g.len)) {
                for (&(_, rj), c_col) in g.cols.iter().zip(c.chunks_exact(g.len)) {
                    self.band[rj * width + ri + ku - rj] -= dot(bd_row, c_col);
                }
            }
        }
        match &mut self.dense {
            Some((matrix, lu)) => {
                // Column rj of the band holds rows rj - ku ..= rj + kl (all of them when dense).
                for (rj, (column, band)) in matrix
                    .chunks_exact_mut(r)
                    .zip(self.band.chunks_exact(width))
                    .enumerate()
                {
                    let first = rj.saturating_sub(ku);
                    let last = (rj + kl + 1).min(r);
                    column.fill(T::ZERO);
                    column[first..last].copy_from_slice(&band[first + ku - rj..last + ku - rj]);
                }
                lu.factor(r, matrix)
                    .map_err(|column| SingularBand { column })?;
            }
            None => T::factor_band(&mut self.lu, (r, kl, ku), &self.band)?,
        }
        Ok(())
    }

    /// Overwrites `x` (the right-hand side b, full length) with the solution of J x = b for
    /// the last factorization.
    pub fn solve(&mut self, x: &mut [T]) {
        let s = &self.structure;
        assert_eq!(x.len(), s.n, "right-hand side length");
        // b_a - B D^-1 b_e.
        for g in &s.groups {
            let bd = &self.bd_values[g.b_offset..g.b_offset + g.rows.len() * g.len];
            for (&(i, _), bd_row) in g.rows.iter().zip(bd.chunks_exact(g.len)) {
                let shift = dot(bd_row, &x[g.first..g.first + g.len]);
                x[i] -= shift;
            }
        }
        for (v, &i) in self.rhs.iter_mut().zip(&s.kept) {
            *v = x[i];
        }
        match &mut self.dense {
            // Solving before a factorization is the band LU's no-op on its empty factor too.
            Some((_, lu)) => {
                lu.solve(&mut self.rhs);
            }
            None => T::solve_band(&mut self.lu, &mut self.rhs),
        }
        for (&v, &i) in self.rhs.iter().zip(&s.kept) {
            x[i] = v;
        }
        // x_e = D^-1 (b_e - C x_a); b_e is still in x[e].
        for g in &s.groups {
            let v = &mut self.scratch[..g.len];
            v.copy_from_slice(&x[g.first..g.first + g.len]);
            let c = &self.c_values[g.c_offset..g.c_offset + g.cols.len() * g.len];
            for (&(j, _), c_col) in g.cols.iter().zip(c.chunks_exact(g.len)) {
                let xj = x[j];
                for (v, &c) in v.iter_mut().zip(c_col) {
                    *v -= c * xj;
                }
            }
            let inv = &self.inv_diag[g.d_offset..g.d_offset + g.len];
            for ((x, v), inv) in x[g.first..g.first + g.len]
                .iter_mut()
                .zip(v.iter())
                .zip(inv)
            {
                *x = *v * *inv;
            }
        }
    }
}

/// The entries [`CondensedBandLu::factor_at`] reads, in its order: group by group D, B by rows
/// and C by columns, then the kept block in band columns.
fn read_positions(s: &Condensation) -> Vec<(usize, usize)> {
    let mut positions = Vec::new();
    for g in &s.groups {
        let states = g.first..g.first + g.len;
        positions.extend(states.clone().map(|e| (e, e)));
        for &(i, _) in &g.rows {
            positions.extend(states.clone().map(|e| (i, e)));
        }
        for &(j, _) in &g.cols {
            positions.extend(states.clone().map(|e| (e, j)));
        }
    }
    let (r, ku, width) = (s.kept.len(), s.ku, s.kl + s.ku + 1);
    for rj in 0..r {
        for offset in 0..width {
            if let Some(ri) = (rj + offset).checked_sub(ku).filter(|&ri| ri < r) {
                positions.push((s.kept[ri], s.kept[rj]));
            }
        }
    }
    positions
}

/// sum a_q b_q over four running sums (a plain running sum is one chain of dependent adds).
fn dot<T: BandScalar>(a: &[T], b: &[T]) -> T {
    let mut sums = [T::ZERO; 4];
    let (a4, b4) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: T = a4
        .remainder()
        .iter()
        .zip(b4.remainder())
        .map(|(&x, &y)| x * y)
        .sum();
    for (x, y) in a4.zip(b4) {
        for l in 0..4 {
            sums[l] += x[l] * y[l];
        }
    }
    (sums[0] + sums[1]) + (sums[2] + sums[3]) + tail
}

impl RustBandLinearSolver for CondensedBandLu<f64> {
    fn setup(&mut self, a: BandMatrixRef<'_>) -> Result<(), CallbackError> {
        if a.n != self.structure.n {
            return Err(CallbackError::Fatal(format!(
                "condensed solver for {} unknowns given a matrix of {}",
                self.structure.n, a.n
            )));
        }
        self.factor(|i, j| a.get(i, j))
            .map_err(|e| CallbackError::Recoverable(e.to_string()))
    }
    fn solve(&mut self, x: &mut [f64]) -> Result<(), CallbackError> {
        CondensedBandLu::solve(self, x);
        Ok(())
    }
}

/// The condensed solver behind IDA's dense matrix (a free frame's Jacobian, [`Condensation`]'s
/// reduced matrix then factorized dense).
impl RustLinearSolver for CondensedBandLu<f64> {
    fn setup(&mut self, n: usize, a: &[f64]) -> Result<(), CallbackError> {
        if n != self.structure.n || a.len() != n * n {
            return Err(CallbackError::Fatal(format!(
                "condensed solver for {} unknowns given a matrix of {n}",
                self.structure.n
            )));
        }
        // SUNDIALS' dense matrix is stored by columns.
        self.factor(|i, j| a[i + j * n])
            .map_err(|e| CallbackError::Recoverable(e.to_string()))
    }
    fn solve(&mut self, x: &mut [f64]) -> Result<(), CallbackError> {
        CondensedBandLu::solve(self, x);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3-node toy: kept unknowns 0..6 in a tridiagonal band, each node k (kept 2k, 2k + 1)
    /// with two eliminated states that read both of its unknowns and feed both of its rows.
    fn toy() -> (usize, Vec<bool>, Vec<f64>) {
        let per_node = 4;
        let n = 3 * per_node;
        let eliminate: Vec<bool> = (0..n).map(|i| i % per_node >= 2).collect();
        let mut a = vec![0.0; n * n];
        let mut set = |i: usize, j: usize, v: f64| a[i * n + j] = v;
        for k in 0..3 {
            let (u0, u1, e0, e1) = (4 * k, 4 * k + 1, 4 * k + 2, 4 * k + 3);
            set(u0, u0, 0.3 + k as f64);
            set(u0, u1, 2.0);
            set(u1, u0, -1.5);
            set(u1, u1, 0.7);
            if k > 0 {
                set(u0, u0 - 3, 0.4);
                set(u0 - 3, u0, -0.9);
            }
            for (q, e) in [e0, e1].into_iter().enumerate() {
                set(e, e, 5.0 + 3.0 * q as f64);
                set(e, u0, 1.2 - q as f64);
                set(e, u1, -0.6);
                set(u0, e, 0.8 + q as f64);
                set(u1, e, -2.1);
            }
        }
        (n, eliminate, a)
    }

    fn pattern(n: usize, a: &[f64]) -> Vec<(usize, usize)> {
        (0..n * n)
            .filter(|&p| a[p] != 0.0)
            .map(|p| (p / n, p % n))
            .collect()
    }

    #[test]
    fn condensed_solve_is_the_full_solve() {
        let (n, eliminate, a) = toy();
        let structure = Condensation::new(n, &pattern(n, &a), &eliminate).unwrap();
        assert_eq!(structure.reduced_size(), 6);
        // Kept unknowns 0..6 in reduced numbering: u0 of node k (reduced 2k) couples to u1 of
        // node k - 1 (reduced 2k - 1) and the fill stays inside each node's pair.
        assert_eq!(structure.reduced_bandwidths(), (1, 1));
        // Reduced band and reduced dense LU (faer), the same system.
        for dense in [false, true] {
            let mut condensed = CondensedBandLu::with_reduced_storage(structure.clone(), dense);
            condensed.factor(|i, j| a[i * n + j]).unwrap();
            let x_true: Vec<f64> = (0..n).map(|i| (1.3 * i as f64).sin() + 0.2).collect();
            let mut x: Vec<f64> = (0..n)
                .map(|i| (0..n).map(|j| a[i * n + j] * x_true[j]).sum())
                .collect();
            condensed.solve(&mut x);
            // A well-conditioned 12 x 12 system: the exact solution to a few ulps times cond.
            for i in 0..n {
                assert!(
                    (x[i] - x_true[i]).abs() < 1e-12,
                    "dense {dense}, {i}: {} vs {}",
                    x[i],
                    x_true[i]
                );
            }
        }
    }

    /// Radau's complex stage system (alpha + i beta)/h M + J on the toy pattern: the condensed
    /// complex solve against the whole matrix factorized densely (a complex band LU of full
    /// width, no elimination) and against the exact solution it was built from.
    #[test]
    fn condensed_complex_solve_is_the_dense_complex_solve() {
        let (n, eliminate, j) = toy();
        // A "mass" matrix on the same pattern: the diagonal and a few couplings, and the shift
        // of Radau IIA's complex eigenvalue alpha + i beta at h = 1, of the size of the toy's
        // entries, so that B D^-1 C changes the reduced matrix at order one.
        let m: Vec<f64> = (0..n * n)
            .map(|p| match (p / n, p % n) {
                (i, k) if i == k => 1.0 + 0.1 * i as f64,
                (i, k) if j[p] != 0.0 && (i + k) % 3 == 0 => 0.25,
                _ => 0.0,
            })
            .collect();
        let shift = Complex::new(2.681_082_873_627_752, 3.050_430_199_247_411);
        let a: Vec<Complex<f64>> = (0..n * n).map(|p| shift * m[p] + j[p]).collect();
        let structure = Condensation::new(n, &pattern(n, &j), &eliminate).unwrap();
        let x_true: Vec<Complex<f64>> = (0..n)
            .map(|i| Complex::new((1.3 * i as f64).sin() + 0.2, (0.7 * i as f64).cos()))
            .collect();
        let b: Vec<Complex<f64>> = (0..n)
            .map(|i| (0..n).map(|k| a[i * n + k] * x_true[k]).sum())
            .collect();
        let mut whole = ComplexBandLu::default();
        whole.factor(n, n - 1, n - 1, |i, k| a[i * n + k]).unwrap();
        let mut x_whole = b.clone();
        whole.solve(&mut x_whole);
        // The reduced matrix as a complex band and factorized dense by faer.
        for reduced_dense in [false, true] {
            let mut condensed = CondensedBandLu::<Complex<f64>>::with_reduced_storage(
                structure.clone(),
                reduced_dense,
            );
            condensed.factor(|i, k| a[i * n + k]).unwrap();
            let mut x = b.clone();
            condensed.solve(&mut x);
            // A 12 x 12 system of entries of order one: both solves are backward stable, so
            // they agree with each other and with the exact solution to round-off times the
            // condition number (of order 10 to 100 here): 1e-12 for entries of order one.
            for i in 0..n {
                assert!(
                    (x[i] - x_whole[i]).norm() < 1e-12 && (x[i] - x_true[i]).norm() < 1e-12,
                    "reduced dense {reduced_dense}, {i}: condensed {} whole {} exact {}",
                    x[i],
                    x_whole[i],
                    x_true[i]
                );
            }
        }
    }

    #[test]
    fn refuses_coupled_or_undiagonal_eliminated_rows() {
        let (n, eliminate, a) = toy();
        let mut p = pattern(n, &a);
        p.push((2, 3));
        assert_eq!(
            Condensation::new(n, &p, &eliminate),
            Err(CondensationError::Coupled { row: 2, col: 3 })
        );
        let p: Vec<_> = pattern(n, &a)
            .into_iter()
            .filter(|&e| e != (7, 7))
            .collect();
        assert_eq!(
            Condensation::new(n, &p, &eliminate),
            Err(CondensationError::NoDiagonal { index: 7 })
        );
        let structure = Condensation::new(n, &pattern(n, &a), &eliminate).unwrap();
        let mut singular = CondensedBandLu::new(structure.clone());
        assert_eq!(
            singular.factor(|i, j| if i == 6 && j == 6 { 0.0 } else { a[i * n + j] }),
            Err(SingularCondensed::Eliminated { index: 6 })
        );
        // A zero reduced matrix: both storages name its first column (reduced numbering).
        for dense in [false, true] {
            let mut zero = CondensedBandLu::with_reduced_storage(structure.clone(), dense);
            let kept = |i: usize| i % 4 < 2;
            assert_eq!(
                zero.factor(|i, j| if kept(i) || kept(j) {
                    0.0
                } else {
                    a[i * n + j]
                }),
                Err(SingularCondensed::Reduced(SingularBand { column: 0 })),
                "dense {dense}"
            );
        }
    }
}
