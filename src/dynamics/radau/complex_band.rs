//! LU factorization with partial pivoting of a complex band matrix, for the complex stage
//! system ((alpha + i beta)/h J_y' + J_y) of the Radau iteration. The storage and algorithm are
//! those of the real [`crate::dynamics::band_solve::BandLu`] (LAPACK `zgbtf2` / `zgbtrs`):
//! with lower bandwidth kl and upper ku, row interchanges widen U to kv = kl + ku, column j
//! keeps rows j - kv ..= j + kl at `ab[j * ldab + kv + i - j]`, ldab = 2 kl + ku + 1. Plain
//! loops: the complex system is factorized as often as the real one, solved as often, and the
//! rod's bands are narrow. As in the real LU, the back-substitution runs over the widest
//! non-zero part of U's columns above the diagonal (found once per factorization: with few row
//! interchanges it stays near ku, not kv); the zeros it skips change nothing (b - 0 x = b for a
//! finite x), so the solution is that of the loop over all kv rows, bit for bit.
use nalgebra::Complex;

/// A complex band LU factorization, its buffers kept between factorizations.
#[derive(Debug, Clone, Default)]
pub struct ComplexBandLu {
    n: usize,
    kl: usize,
    ku: usize,
    ab: Vec<Complex<f64>>,
    pivots: Vec<usize>,
    /// The most rows above the diagonal, up to a column's first non-zero, of any column of U.
    u_width: usize,
    /// The factors' real and imaginary parts apart (`ab` split after the elimination), and
    /// the right-hand side's: the substitutions' loops then run on plain f64 slices, which the
    /// compiler vectorizes, with the products and differences of the complex loop, bit for bit.
    re: Vec<f64>,
    im: Vec<f64>,
    x_re: Vec<f64>,
    x_im: Vec<f64>,
}

/// A zero pivot of a complex band matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("zero pivot in column {column}: the complex band matrix is singular")]
pub struct SingularComplexBand {
    pub column: usize,
}

impl ComplexBandLu {
    fn ldab(&self) -> usize {
        2 * self.kl + self.ku + 1
    }
    fn kv(&self) -> usize {
        self.kl + self.ku
    }

    /// Factorizes the n x n matrix of bandwidths (kl, ku) whose entry (i, j) inside the band is
    /// `entry(i, j)`.
    pub fn factor(
        &mut self,
        n: usize,
        kl: usize,
        ku: usize,
        entry: impl Fn(usize, usize) -> Complex<f64>,
    ) -> Result<(), SingularComplexBand> {
        (self.n, self.kl, self.ku) = (n, kl, ku);
        let (ldab, kv) = (self.ldab(), self.kv());
        self.ab.clear();
        self.ab.resize(n * ldab, Complex::new(0.0, 0.0));
        self.pivots.resize(n, 0);
        for j in 0..n {
            for i in j.saturating_sub(ku)..(j + kl + 1).min(n) {
                self.ab[j * ldab + kv + i - j] = entry(i, j);
            }
        }
        self.eliminate()
    }

    /// [`ComplexBandLu::factor`] from whole band columns: `column(j)` holds rows
    /// j - ku ..= j + kl of column j (ku + kl + 1 entries, zero outside the matrix).
    pub fn factor_columns<'c>(
        &mut self,
        (n, kl, ku): (usize, usize, usize),
        column: impl Fn(usize) -> &'c [Complex<f64>],
    ) -> Result<(), SingularComplexBand> {
        (self.n, self.kl, self.ku) = (n, kl, ku);
        let ldab = self.ldab();
        self.ab.resize(n * ldab, Complex::new(0.0, 0.0));
        self.pivots.resize(n, 0);
        for (j, col) in self.ab.chunks_exact_mut(ldab).enumerate() {
            col[..kl].fill(Complex::new(0.0, 0.0));
            col[kl..].copy_from_slice(column(j));
        }
        self.eliminate()
    }

    /// [`ComplexBandLu::factor`] of a * P + Q for real band matrices P, Q given by columns:
    /// `p(j)`, `q(j)` hold rows j - ku ..= j + kl of column j (ku + kl + 1 reals).
    pub fn factor_combination<'c>(
        &mut self,
        (n, kl, ku): (usize, usize, usize),
        a: Complex<f64>,
        columns: impl Fn(usize) -> (&'c [f64], &'c [f64]),
    ) -> Result<(), SingularComplexBand> {
        (self.n, self.kl, self.ku) = (n, kl, ku);
        let ldab = self.ldab();
        self.ab.clear();
        self.ab.resize(n * ldab, Complex::new(0.0, 0.0));
        self.pivots.resize(n, 0);
        for (j, col) in self.ab.chunks_exact_mut(ldab).enumerate() {
            let (p, q) = columns(j);
            for ((x, pv), qv) in col[kl..].iter_mut().zip(p).zip(q) {
                *x = a * pv + qv;
            }
        }
        self.eliminate()
    }

    fn eliminate(&mut self) -> Result<(), SingularComplexBand> {
        let (n, kl, ku, ldab, kv) = (self.n, self.kl, self.ku, self.ldab(), self.kv());
        // |re| + |im|, the pivot size of LAPACK's izamax (no square roots).
        let size = |z: &Complex<f64>| z.re.abs() + z.im.abs();
        let ab = &mut self.ab;
        let mut ju = 0usize;
        for j in 0..n {
            let km = kl.min(n - 1 - j);
            let dj = j * ldab + kv;
            let (mut p, mut best) = (0, size(&ab[dj]));
            for (i, v) in ab[dj + 1..dj + 1 + km].iter().enumerate() {
                if size(v) > best {
                    (p, best) = (i + 1, size(v));
                }
            }
            self.pivots[j] = j + p;
            if best == 0.0 || !best.is_finite() {
                return Err(SingularComplexBand { column: j });
            }
            ju = ju.max((j + ku + p).min(n - 1));
            if p != 0 {
                for c in j..=ju {
                    let base = c * ldab + kv - c;
                    ab.swap(base + j, base + j + p);
                }
            }
            let inv = Complex::new(1.0, 0.0) / ab[dj];
            ab[dj] = inv;
            for v in &mut ab[dj + 1..dj + 1 + km] {
                *v *= inv;
            }
            if km > 0 {
                let (done, rest) = ab.split_at_mut((j + 1) * ldab);
                let l = &done[dj + 1..dj + 1 + km];
                for (d, col) in rest.chunks_exact_mut(ldab).take(ju - j).enumerate() {
                    let at = kv - 1 - d;
                    let u = col[at];
                    if u != Complex::new(0.0, 0.0) {
                        for (x, li) in col[at + 1..at + 1 + km].iter_mut().zip(l) {
                            *x -= li * u;
                        }
                    }
                }
            }
        }
        let zero = Complex::new(0.0, 0.0);
        self.u_width = (0..n)
            .map(|j| {
                let above = &ab[j * ldab + kv - j.min(kv)..j * ldab + kv];
                above
                    .iter()
                    .position(|&u| u != zero)
                    .map_or(0, |first| above.len() - first)
            })
            .max()
            .unwrap_or(0);
        self.re.clear();
        self.re.extend(ab.iter().map(|z| z.re));
        self.im.clear();
        self.im.extend(ab.iter().map(|z| z.im));
        Ok(())
    }

    /// Overwrites `b` with the solution of A x = b for the last factorization. The complex
    /// products are written out: x - l b is (x.re - (l.re b.re - l.im b.im), x.im - (l.re b.im
    /// + l.im b.re)), as `Complex`'s operators compute it.
    pub fn solve(&mut self, b: &mut [Complex<f64>]) {
        let (n, kl, ldab, kv, width) = (self.n, self.kl, self.ldab(), self.kv(), self.u_width);
        assert_eq!(b.len(), n, "right-hand side length");
        self.x_re.clear();
        self.x_re.extend(b.iter().map(|z| z.re));
        self.x_im.clear();
        self.x_im.extend(b.iter().map(|z| z.im));
        let (re, im) = (&self.re, &self.im);
        let (xr, xi) = (&mut self.x_re[..n], &mut self.x_im[..n]);
        for j in 0..n {
            let p = self.pivots[j];
            if p != j {
                xr.swap(j, p);
                xi.swap(j, p);
            }
            let ((br, bi), km) = ((xr[j], xi[j]), kl.min(n - 1 - j));
            let at = j * ldab + kv + 1;
            let (lr, li) = (&re[at..at + km], &im[at..at + km]);
            let (yr, yi) = (&mut xr[j + 1..j + 1 + km], &mut xi[j + 1..j + 1 + km]);
            for q in 0..km {
                yr[q] -= lr[q] * br - li[q] * bi;
                yi[q] -= lr[q] * bi + li[q] * br;
            }
        }
        for j in (0..n).rev() {
            // The diagonal holds 1 / U(j, j).
            let d = j * ldab + kv;
            let (br, bi) = (xr[j], xi[j]);
            let (br, bi) = (br * re[d] - bi * im[d], br * im[d] + bi * re[d]);
            (xr[j], xi[j]) = (br, bi);
            let lo = j.saturating_sub(width);
            let (ur, ui) = (&re[d - (j - lo)..d], &im[d - (j - lo)..d]);
            let (yr, yi) = (&mut xr[lo..j], &mut xi[lo..j]);
            for q in 0..j - lo {
                yr[q] -= ur[q] * br - ui[q] * bi;
                yi[q] -= ur[q] * bi + ui[q] * br;
            }
        }
        for ((z, &r), &i) in b.iter_mut().zip(xr.iter()).zip(xi.iter()) {
            *z = Complex::new(r, i);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Dense Gaussian elimination with partial pivoting: the reference solve.
    #[allow(clippy::needless_range_loop)]
    fn dense_solve(mut a: Vec<Vec<Complex<f64>>>, mut b: Vec<Complex<f64>>) -> Vec<Complex<f64>> {
        let n = b.len();
        for k in 0..n {
            let p = (k..n)
                .max_by(|&i, &j| a[i][k].norm().total_cmp(&a[j][k].norm()))
                .unwrap();
            a.swap(k, p);
            b.swap(k, p);
            for i in k + 1..n {
                let m = a[i][k] / a[k][k];
                for j in k..n {
                    let akj = a[k][j];
                    a[i][j] -= m * akj;
                }
                let bk = b[k];
                b[i] -= m * bk;
            }
        }
        for k in (0..n).rev() {
            let s: Complex<f64> = (k + 1..n).map(|j| a[k][j] * b[j]).sum();
            b[k] = (b[k] - s) / a[k][k];
        }
        b
    }

    #[test]
    fn matches_a_dense_solve_on_band_matrices_needing_pivoting() {
        for (n, kl, ku) in [(12, 2, 3), (30, 7, 7), (20, 5, 1), (9, 0, 2), (6, 5, 5)] {
            // A small diagonal forces row interchanges wherever there is a lower band.
            let entry = |i: usize, j: usize| {
                let v = ((i * 7 + j * 3) % 5) as f64 + 0.5;
                match (i == j, kl == 0) {
                    (true, true) => Complex::new(10.0, 1.0),
                    (true, false) => Complex::new(1e-3, -2e-3),
                    _ => Complex::new(v, 0.3 * v - 0.7),
                }
            };
            let in_band = |i: usize, j: usize| i + ku >= j && j + kl >= i;
            let dense: Vec<Vec<Complex<f64>>> = (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| {
                            if in_band(i, j) {
                                entry(i, j)
                            } else {
                                Complex::new(0.0, 0.0)
                            }
                        })
                        .collect()
                })
                .collect();
            let b: Vec<Complex<f64>> = (0..n)
                .map(|i| Complex::new((i as f64 * 0.7).sin(), (i as f64 * 0.3).cos()))
                .collect();
            let want = dense_solve(dense, b.clone());
            let mut lu = ComplexBandLu::default();
            lu.factor(n, kl, ku, entry).expect("regular");
            let mut got = b;
            lu.solve(&mut got);
            let scale = want.iter().map(|v| v.norm()).fold(1.0, f64::max);
            for (g, w) in got.iter().zip(&want) {
                // Both are backward stable: differences of a few ulps of the largest entry,
                // amplified by the condition number (< 1e4 for these matrices).
                assert!(
                    (g - w).norm() < 1e-10 * scale,
                    "n {n} kl {kl} ku {ku}: {g} vs {w}"
                );
            }
        }
    }

    #[test]
    fn refuses_a_singular_matrix_naming_the_column() {
        let mut lu = ComplexBandLu::default();
        let err = lu
            .factor(4, 1, 1, |i, j| {
                if j == 2 {
                    Complex::new(0.0, 0.0)
                } else {
                    Complex::new(1.0 + (i == j) as u8 as f64, 0.0)
                }
            })
            .unwrap_err();
        assert_eq!(err, SingularComplexBand { column: 2 });
    }
}
