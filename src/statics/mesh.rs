//! The uniform arc-length mesh of the statics solvers and its fourth-order operators.
//!
//! Nodes s_i = i h, i = 0..n, h = L / n. All operators are O(h^4) accurate for smooth data, so
//! that 2000 elements reach ~1e-10 relative on the seed's shapes:
//!
//! - interval integrals by the cubic-interpolation (four-point) rule
//!   int_{s_i}^{s_i+1} g = h/24 (-g_{i-1} + 13 g_i + 13 g_{i+1} - g_{i+2}), one-sided
//!   h/24 (9 g_0 + 19 g_1 - 5 g_2 + g_3) in the first interval (mirrored in the last);
//!   cumulative integrals C_i = int_0^{s_i} g are their running sums;
//! - the slope at the nodes by five-point differences (one-sided near the ends);
//! - Numerov's relation between w and its second derivative kappa at interior nodes,
//!   (w_{i-1} - 2 w_i + w_{i+1}) / h^2 = (kappa_{i-1} + 10 kappa_i + kappa_{i+1}) / 12,
//!   whose null space is exactly the straight lines a + b s (the rigid motions).

/// Uniform mesh on [0, L].
#[derive(Debug, Clone)]
pub struct Mesh {
    pub length: f64,
    pub h: f64,
    /// Node positions s_i.
    pub s: Vec<f64>,
}

impl Mesh {
    /// `elements` >= 4 intervals.
    pub fn new(length: f64, elements: usize) -> Mesh {
        let n = elements.max(4);
        let h = length / n as f64;
        Mesh {
            length,
            h,
            s: (0..=n).map(|i| i as f64 * h).collect(),
        }
    }

    /// Number of intervals n.
    pub fn elements(&self) -> usize {
        self.s.len() - 1
    }

    /// Number of nodes n + 1.
    pub fn nodes(&self) -> usize {
        self.s.len()
    }

    /// Quadrature weights (index, weight / h) of interval i.
    pub fn interval_stencil(&self, i: usize) -> [(usize, f64); 4] {
        let n = self.elements();
        const C: f64 = 1.0 / 24.0;
        if i == 0 {
            [(0, 9.0 * C), (1, 19.0 * C), (2, -5.0 * C), (3, C)]
        } else if i == n - 1 {
            [
                (n - 3, C),
                (n - 2, -5.0 * C),
                (n - 1, 19.0 * C),
                (n, 9.0 * C),
            ]
        } else {
            [(i - 1, -C), (i, 13.0 * C), (i + 1, 13.0 * C), (i + 2, -C)]
        }
    }

    /// Cumulative integral C_i = int_0^{s_i} g ds.
    pub fn cumulative(&self, g: &[f64]) -> Vec<f64> {
        let n = self.elements();
        let mut c = vec![0.0; n + 1];
        for i in 0..n {
            let inc: f64 = self
                .interval_stencil(i)
                .iter()
                .map(|&(j, w)| w * g[j])
                .sum();
            c[i + 1] = c[i] + self.h * inc;
        }
        c
    }

    /// Integral over [0, L].
    pub fn integral(&self, g: &[f64]) -> f64 {
        *self.cumulative(g).last().expect("nodes")
    }

    /// Dense matrix of [`Mesh::cumulative`]: row i holds the weights of g_j in C_i.
    pub fn cumulative_matrix(&self) -> Vec<Vec<f64>> {
        let n = self.elements();
        let mut m = vec![vec![0.0; n + 1]; n + 1];
        for i in 0..n {
            let (prev, rest) = m.split_at_mut(i + 1);
            let row = &mut rest[0];
            row.copy_from_slice(&prev[i]);
            for (j, w) in self.interval_stencil(i) {
                row[j] += self.h * w;
            }
        }
        m
    }

    /// Five-point derivative stencil at node i: (index, weight).
    pub fn derivative_stencil(&self, i: usize) -> [(usize, f64); 5] {
        let n = self.elements();
        let k = 1.0 / (12.0 * self.h);
        if i == 0 {
            [
                (0, -25.0 * k),
                (1, 48.0 * k),
                (2, -36.0 * k),
                (3, 16.0 * k),
                (4, -3.0 * k),
            ]
        } else if i == 1 {
            [
                (0, -3.0 * k),
                (1, -10.0 * k),
                (2, 18.0 * k),
                (3, -6.0 * k),
                (4, k),
            ]
        } else if i == n - 1 {
            [
                (n, 3.0 * k),
                (n - 1, 10.0 * k),
                (n - 2, -18.0 * k),
                (n - 3, 6.0 * k),
                (n - 4, -k),
            ]
        } else if i == n {
            [
                (n, 25.0 * k),
                (n - 1, -48.0 * k),
                (n - 2, 36.0 * k),
                (n - 3, -16.0 * k),
                (n - 4, 3.0 * k),
            ]
        } else {
            [
                (i - 2, k),
                (i - 1, -8.0 * k),
                (i, 0.0),
                (i + 1, 8.0 * k),
                (i + 2, -k),
            ]
        }
    }

    /// Slope w'(s_i) at every node.
    pub fn derivative(&self, w: &[f64]) -> Vec<f64> {
        (0..self.nodes())
            .map(|i| {
                self.derivative_stencil(i)
                    .iter()
                    .map(|&(j, c)| c * w[j])
                    .sum()
            })
            .collect()
    }

    /// The w (with w_0 = w_1 = 0) whose Numerov second derivative is kappa; add a + b s freely.
    pub fn integrate_twice(&self, kappa: &[f64]) -> Vec<f64> {
        let n = self.elements();
        let mut w = vec![0.0; n + 1];
        let h2 = self.h * self.h / 12.0;
        for i in 1..n {
            w[i + 1] = 2.0 * w[i] - w[i - 1] + h2 * (kappa[i - 1] + 10.0 * kappa[i] + kappa[i + 1]);
        }
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn operators_are_fourth_order() {
        // Errors on sin(3 s) on [0, 2] against the exact derivative/integral, halving h: the
        // ratio must approach 2^4 = 16.
        let err = |n: usize| {
            let m = Mesh::new(2.0, n);
            let g: Vec<f64> = m.s.iter().map(|s| (3.0 * s).sin()).collect();
            let c = m.cumulative(&g);
            let d = m.derivative(&g);
            let ec =
                m.s.iter()
                    .zip(&c)
                    .map(|(s, c)| (c - (1.0 - (3.0 * s).cos()) / 3.0).abs())
                    .fold(0.0, f64::max);
            let ed =
                m.s.iter()
                    .zip(&d)
                    .map(|(s, d)| (d - 3.0 * (3.0 * s).cos()).abs())
                    .fold(0.0, f64::max);
            let kappa: Vec<f64> = m.s.iter().map(|s| -9.0 * (3.0 * s).sin()).collect();
            let mut w = m.integrate_twice(&kappa);
            // Add the line through the exact values at s_0, s_1.
            let (a, b) = (0.0, (3.0 * m.h).sin() / m.h);
            for (wi, s) in w.iter_mut().zip(&m.s) {
                *wi += a + b * s;
            }
            let ew =
                m.s.iter()
                    .zip(&w)
                    .map(|(s, w)| (w - (3.0 * s).sin()).abs())
                    .fold(0.0, f64::max);
            (ec, ed, ew)
        };
        let (a, b) = (err(40), err(80));
        assert!(a.0 / b.0 > 14.0, "cumulative {}", a.0 / b.0);
        assert!(a.1 / b.1 > 14.0, "derivative {}", a.1 / b.1);
        assert!(a.2 / b.2 > 12.0, "numerov {}", a.2 / b.2);
        let m = Mesh::new(2.0, 10);
        let cm = m.cumulative_matrix();
        let g: Vec<f64> = m.s.iter().map(|s| s * s).collect();
        let c = m.cumulative(&g);
        for i in 0..=10 {
            let ci: f64 = cm[i].iter().zip(&g).map(|(a, b)| a * b).sum();
            assert!((ci - c[i]).abs() < 1e-14);
        }
    }
}
