//! Gaussian elimination with partial pivoting restricted to a band (the structure of the rod
//! Jacobian): O(n kl (ku + kl)) work instead of O(n^3), on dense row-major storage. Used for the
//! consistent initial conditions; IDA's own band LU does the time stepping.

/// Solves A x = b in place (`a` row-major n x n, overwritten; `b` becomes x) for a matrix with
/// lower bandwidth `kl` and upper bandwidth `ku`. Returns false when a pivot is zero.
pub fn solve_banded(a: &mut [f64], b: &mut [f64], n: usize, kl: usize, ku: usize) -> bool {
    for k in 0..n {
        let last_row = (k + kl).min(n - 1);
        // Row swaps may widen the upper band to ku + kl.
        let last_col = (k + ku + kl).min(n - 1);
        let mut p = k;
        for r in k + 1..=last_row {
            if a[r * n + k].abs() > a[p * n + k].abs() {
                p = r;
            }
        }
        if a[p * n + k] == 0.0 {
            return false;
        }
        if p != k {
            for c in k..=last_col {
                a.swap(k * n + c, p * n + c);
            }
            b.swap(k, p);
        }
        let piv = a[k * n + k];
        for r in k + 1..=last_row {
            let f = a[r * n + k] / piv;
            if f != 0.0 {
                a[r * n + k] = 0.0;
                for c in k + 1..=last_col {
                    a[r * n + c] -= f * a[k * n + c];
                }
                b[r] -= f * b[k];
            }
        }
    }
    for k in (0..n).rev() {
        let last_col = (k + ku + kl).min(n - 1);
        let mut s = b[k];
        for c in k + 1..=last_col {
            s -= a[k * n + c] * b[c];
        }
        b[k] = s / a[k * n + k];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_a_dense_solve_on_a_banded_matrix_needing_pivoting() {
        let n = 12;
        let (kl, ku) = (2, 3);
        let mut a = vec![0.0; n * n];
        for r in 0..n {
            for c in r.saturating_sub(kl)..=(r + ku).min(n - 1) {
                // Small diagonal: pivoting is required.
                a[r * n + c] = if r == c {
                    1e-3
                } else {
                    ((r * 7 + c * 3) % 5) as f64 + 0.5
                };
            }
        }
        let x_true: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
        let mut b: Vec<f64> = (0..n)
            .map(|r| (0..n).map(|c| a[r * n + c] * x_true[c]).sum())
            .collect();
        let mut a2 = a.clone();
        assert!(solve_banded(&mut a2, &mut b, n, kl, ku));
        for i in 0..n {
            assert!(
                (b[i] - x_true[i]).abs() < 1e-10,
                "{i}: {} vs {}",
                b[i],
                x_true[i]
            );
        }
    }
}
