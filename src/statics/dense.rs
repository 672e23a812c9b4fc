//! Dense linear algebra for the Newton solvers (faer's partially pivoted LU, sequential: the
//! systems are small and run inside sweeps; nalgebra's for the 2 x 2 rigid-motion closures).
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

/// Solves the 2 x 2 system m x = rhs (row-major m; nalgebra's LU with partial pivoting); NaN
/// when m is singular, so that the caller's iteration fails as with a zero pivot.
pub fn solve_2x2(m: [[f64; 2]; 2], rhs: [f64; 2]) -> [f64; 2] {
    nalgebra::Matrix2::new(m[0][0], m[0][1], m[1][0], m[1][1])
        .lu()
        .solve(&nalgebra::Vector2::from(rhs))
        .map_or([f64::NAN; 2], |x| [x[0], x[1]])
}

#[cfg(test)]
mod tests {
    #[test]
    fn solves_a_small_system() {
        // [2 1; 1 3] x = (3, 5): x = (4/5, 7/5) by hand; both solvers within rounding.
        let j = vec![vec![2.0, 1.0], vec![1.0, 3.0]];
        let x = super::solve(&j, &[3.0, 5.0]).unwrap();
        assert!((x[0] - 0.8).abs() < 1e-14 && (x[1] - 1.4).abs() < 1e-14);
        let y = super::solve_2x2([[2.0, 1.0], [1.0, 3.0]], [3.0, 5.0]);
        assert!((y[0] - 0.8).abs() < 1e-14 && (y[1] - 1.4).abs() < 1e-14);
        // A zero first pivot needs the row swap: [0 1; 1 0] x = (2, 3) gives x = (3, 2).
        assert_eq!(
            super::solve_2x2([[0.0, 1.0], [1.0, 0.0]], [2.0, 3.0]),
            [3.0, 2.0]
        );
        assert!(super::solve_2x2([[1.0, 2.0], [2.0, 4.0]], [1.0, 1.0])[0].is_nan());
    }
}
