//! Dense linear algebra for the Newton solvers (faer's partially pivoted LU).
use faer::linalg::solvers::Solve;
use faer::Mat;

/// Solves J x = r for a row-major dense J (n x n); None when J is singular or the result is
/// not finite.
pub fn solve(jac: &[Vec<f64>], rhs: &[f64]) -> Option<Vec<f64>> {
    let n = rhs.len();
    let a = Mat::<f64>::from_fn(n, n, |i, j| jac[i][j]);
    let lu = a.partial_piv_lu();
    let mut b = Mat::<f64>::from_fn(n, 1, |i, _| rhs[i]);
    lu.solve_in_place(b.as_mut());
    let x: Vec<f64> = (0..n).map(|i| b[(i, 0)]).collect();
    x.iter().all(|v| v.is_finite()).then_some(x)
}

#[cfg(test)]
mod tests {
    #[test]
    fn solves_a_small_system() {
        let j = vec![vec![2.0, 1.0], vec![1.0, 3.0]];
        let x = super::solve(&j, &[3.0, 5.0]).unwrap();
        assert!((x[0] - 0.8).abs() < 1e-14 && (x[1] - 1.4).abs() < 1e-14);
    }
}
