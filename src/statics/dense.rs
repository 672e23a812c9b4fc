//! Dense linear algebra for the Newton solvers (faer's partially pivoted LU, sequential: the
//! systems are small and run inside sweeps).
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::Mat;

/// An LU factorization of a dense Jacobian, reusable for several right-hand sides.
pub struct Factored {
    lu: PartialPivLu<f64>,
    n: usize,
}

impl Factored {
    /// Factors a row-major dense matrix.
    pub fn new(jac: &[Vec<f64>]) -> Factored {
        faer::set_global_parallelism(faer::Par::Seq);
        let n = jac.len();
        let a = Mat::<f64>::from_fn(n, n, |i, j| jac[i][j]);
        Factored {
            lu: a.partial_piv_lu(),
            n,
        }
    }

    /// Solves J x = r; None when the result is not finite (J singular).
    pub fn solve(&self, rhs: &[f64]) -> Option<Vec<f64>> {
        let mut b = Mat::<f64>::from_fn(self.n, 1, |i, _| rhs[i]);
        self.lu.solve_in_place(b.as_mut());
        let x: Vec<f64> = (0..self.n).map(|i| b[(i, 0)]).collect();
        x.iter().all(|v| v.is_finite()).then_some(x)
    }
}

/// Solves J x = r for a row-major dense J (n x n); None when J is singular or the result is
/// not finite.
pub fn solve(jac: &[Vec<f64>], rhs: &[f64]) -> Option<Vec<f64>> {
    Factored::new(jac).solve(rhs)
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
