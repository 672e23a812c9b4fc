//! The surface-tension angle theta_t at a sheet edge as a function of the edge's depth h(0)
//! below the undisturbed water surface (seed 3.1.3).
//!
//! **Young-Laplace (seed Eq. 15).** Across a long straight edge the meniscus h(x) (x measured
//! from the edge into the water, h up) obeys
//!
//!   rho g h = gamma h'' / (1 + h'^2)^(3/2),
//!
//! with the seed's boundary conditions h'(0) = tan(theta_t) and h(x_far) = 0 at x_far = 0.02 m
//! (standing in for h(inf) = 0). A depressed edge (h(0) < 0) has the water rising away from it,
//! h'(0) > 0, so theta_t > 0 and the surface tension gamma (cos theta_t, sin theta_t), pulling
//! along the surface away from the sheet, lifts it: the force restores. [`solve_young_laplace`]
//! shoots on h(0) (bisection on the sign of the divergence of the growing mode, RK4 in x).
//! Linearized, h = h(0) exp(-x / l_c) with the capillary length l_c = sqrt(gamma / (rho g)), so
//! theta_t ~ -h(0) / l_c: slope 1/l_c = 369 /m for water. The exact semi-infinite first integral
//! gives h(0) = -2 l_c sin(theta_t / 2), steeper (|d theta_t/dh| = 1/(l_c cos(theta_t/2))) at
//! larger angles, which is why a straight line fitted over a range of angles is steeper than
//! 1/l_c (the seed's Eq. 16 has 384.7 /m; see [`fit_line`]).
//!
//! **Seed-linear (Eq. 16).** theta_t = 7.652e-6 rad - 384.7 rad/m * h(0).
use crate::ode_step::rk4_step;
use crate::root_bracket::bisect;
use std::sync::Arc;

/// Eq. 16 intercept, rad.
pub const SEED_INTERCEPT: f64 = 7.652e-6;
/// Eq. 16 slope, rad/m.
pub const SEED_SLOPE: f64 = -384.7;
/// Where the seed evaluates h(inf) = 0, m.
pub const SEED_FAR_DISTANCE: f64 = 0.02;

/// theta_t(h) law.
#[derive(Debug, Clone, PartialEq)]
pub enum Meniscus {
    /// theta_t = intercept + slope h (seed Eq. 16).
    SeedLinear { intercept: f64, slope: f64 },
    /// Tabulated solution of Eq. 15: (h0, theta_t) sorted by increasing h0, interpolated by
    /// cubic Hermite pieces.
    YoungLaplace(Arc<MeniscusTable>),
}

/// A table of Young-Laplace solutions.
#[derive(Debug, Clone, PartialEq)]
pub struct MeniscusTable {
    /// Edge depth h(0), m, increasing.
    pub h0: Vec<f64>,
    /// theta_t, rad.
    pub theta_t: Vec<f64>,
    /// d theta_t / d h0 at the table points (from the exact first integral of the local
    /// solution, see `slope_at`).
    pub slope: Vec<f64>,
}

impl Meniscus {
    /// The seed's Eq. 16.
    pub fn seed_linear() -> Meniscus {
        Meniscus::SeedLinear {
            intercept: SEED_INTERCEPT,
            slope: SEED_SLOPE,
        }
    }

    /// Eq. 15 solved for `rho g` and `gamma`, tabulated for |theta_t| <= 1.2 rad.
    pub fn young_laplace(rho_g: f64, gamma: f64) -> Meniscus {
        Meniscus::YoungLaplace(Arc::new(MeniscusTable::solve(rho_g, gamma, 1.2, 97)))
    }

    /// theta_t(h), rad.
    pub fn theta_t(&self, h: f64) -> f64 {
        match self {
            Meniscus::SeedLinear { intercept, slope } => intercept + slope * h,
            Meniscus::YoungLaplace(t) => t.eval(h).0,
        }
    }

    /// d theta_t / d h, rad/m.
    pub fn dtheta_dh(&self, h: f64) -> f64 {
        match self {
            Meniscus::SeedLinear { slope, .. } => *slope,
            Meniscus::YoungLaplace(t) => t.eval(h).1,
        }
    }
}

impl MeniscusTable {
    /// Solves Eq. 15 for `points` angles evenly spaced in [-max_angle, max_angle].
    pub fn solve(rho_g: f64, gamma: f64, max_angle: f64, points: usize) -> MeniscusTable {
        let mut rows: Vec<(f64, f64)> = (0..points)
            .map(|i| {
                let th = -max_angle + 2.0 * max_angle * i as f64 / (points - 1) as f64;
                (solve_young_laplace(th, rho_g, gamma, SEED_FAR_DISTANCE), th)
            })
            .collect();
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        let h0: Vec<f64> = rows.iter().map(|r| r.0).collect();
        let theta_t: Vec<f64> = rows.iter().map(|r| r.1).collect();
        // Slopes by finite differences of the table (second order, one-sided at the ends).
        let n = h0.len();
        let slope = (0..n)
            .map(|i| {
                let (a, b) = if i == 0 {
                    (0, 1)
                } else if i == n - 1 {
                    (n - 2, n - 1)
                } else {
                    (i - 1, i + 1)
                };
                if i > 0 && i < n - 1 {
                    // Non-uniform three-point derivative.
                    let (x0, x1, x2) = (h0[i - 1], h0[i], h0[i + 1]);
                    let (y0, y1, y2) = (theta_t[i - 1], theta_t[i], theta_t[i + 1]);
                    let (d0, d1) = (x1 - x0, x2 - x1);
                    -d1 / (d0 * (d0 + d1)) * y0
                        + (d1 - d0) / (d0 * d1) * y1
                        + d0 / (d1 * (d0 + d1)) * y2
                } else {
                    (theta_t[b] - theta_t[a]) / (h0[b] - h0[a])
                }
            })
            .collect();
        MeniscusTable { h0, theta_t, slope }
    }

    /// (theta_t, d theta_t / dh) at depth h: cubic Hermite inside, linear outside the table.
    pub fn eval(&self, h: f64) -> (f64, f64) {
        let n = self.h0.len();
        if h <= self.h0[0] {
            return (
                self.theta_t[0] + self.slope[0] * (h - self.h0[0]),
                self.slope[0],
            );
        }
        if h >= self.h0[n - 1] {
            return (
                self.theta_t[n - 1] + self.slope[n - 1] * (h - self.h0[n - 1]),
                self.slope[n - 1],
            );
        }
        let i = self.h0.partition_point(|&x| x <= h) - 1;
        let (x0, x1) = (self.h0[i], self.h0[i + 1]);
        let d = x1 - x0;
        let t = (h - x0) / d;
        let (y0, y1, m0, m1) = (
            self.theta_t[i],
            self.theta_t[i + 1],
            self.slope[i] * d,
            self.slope[i + 1] * d,
        );
        let (t2, t3) = (t * t, t * t * t);
        let y = (2.0 * t3 - 3.0 * t2 + 1.0) * y0
            + (t3 - 2.0 * t2 + t) * m0
            + (-2.0 * t3 + 3.0 * t2) * y1
            + (t3 - t2) * m1;
        let dy = ((6.0 * t2 - 6.0 * t) * y0
            + (3.0 * t2 - 4.0 * t + 1.0) * m0
            + (-6.0 * t2 + 6.0 * t) * y1
            + (3.0 * t2 - 2.0 * t) * m1)
            / d;
        (y, dy)
    }
}

/// The capillary length l_c = sqrt(gamma / (rho g)), m.
pub fn capillary_length(rho_g: f64, gamma: f64) -> f64 {
    (gamma / rho_g).sqrt()
}

/// The edge depth of the semi-infinite meniscus at angle `theta_t` (the first integral of
/// Eq. 15 with h, h' -> 0 at infinity): h(0) = -2 l_c sin(theta_t / 2), m.
pub fn semi_infinite_depth(theta_t: f64, rho_g: f64, gamma: f64) -> f64 {
    -2.0 * capillary_length(rho_g, gamma) * (theta_t / 2.0).sin()
}

/// Solves Eq. 15 with h'(0) = tan(theta_t), h(far) = 0; returns h(0), m.
pub fn solve_young_laplace(theta_t: f64, rho_g: f64, gamma: f64, far: f64) -> f64 {
    if theta_t == 0.0 {
        return 0.0;
    }
    let lc = capillary_length(rho_g, gamma);
    let slope0 = theta_t.tan();
    // The decaying solution has h(0) of the opposite sign to h'(0), |h(0)| < 2 l_c.
    let (lo, hi) = if slope0 > 0.0 {
        (-2.5 * lc, 0.0)
    } else {
        (0.0, 2.5 * lc)
    };
    let steps = 2000;
    // f(h0) = sign of h at `far` (or where the solution diverges): increasing in h0.
    let end_value = |h0: f64| -> f64 {
        let dx = far / steps as f64;
        let rhs = |y: &[f64; 2]| -> [f64; 2] {
            [y[1], rho_g / gamma * y[0] * (1.0 + y[1] * y[1]).powf(1.5)]
        };
        let mut y = [h0, slope0];
        for _ in 0..steps {
            y = rk4_step(rhs, &y, dx);
            let h = y[0];
            if h.abs() > 4.0 * lc || !h.is_finite() {
                return if h > 0.0 { 1.0 } else { -1.0 };
            }
        }
        y[0]
    };
    bisect(lo, hi, 200, |h0| end_value(h0) <= 0.0)
}

/// Least-squares line theta = intercept + slope h through (h, theta) points, with R^2.
pub fn fit_line(h: &[f64], theta: &[f64]) -> (f64, f64, f64) {
    let n = h.len() as f64;
    let mh = h.iter().sum::<f64>() / n;
    let mt = theta.iter().sum::<f64>() / n;
    let sxy: f64 = h.iter().zip(theta).map(|(x, y)| (x - mh) * (y - mt)).sum();
    let sxx: f64 = h.iter().map(|x| (x - mh).powi(2)).sum();
    let syy: f64 = theta.iter().map(|y| (y - mt).powi(2)).sum();
    let slope = sxy / sxx;
    let intercept = mt - slope * mh;
    (intercept, slope, sxy * sxy / (sxx * syy))
}

#[cfg(test)]
mod tests {
    use super::*;

    const RHO_G: f64 = 1000.0 * 9.8;
    const GAMMA: f64 = 0.072;

    #[test]
    fn young_laplace_matches_the_semi_infinite_first_integral() {
        // Independent reference: integrating Eq. 15 once with h, h' -> 0 at infinity gives
        // rho g h^2 / (2 gamma) = 1 - cos(theta_t), i.e. h(0) = -2 l_c sin(theta_t / 2).
        // x_far = 0.02 m is 7.4 l_c: the truncation changes h(0) by ~ exp(-2*7.4) relatively.
        for th in [0.05, 0.3, 0.8, -0.5] {
            let h0 = solve_young_laplace(th, RHO_G, GAMMA, SEED_FAR_DISTANCE);
            let exact = semi_infinite_depth(th, RHO_G, GAMMA);
            assert!(
                (h0 - exact).abs() < 1e-6 * exact.abs(),
                "{th}: {h0} vs {exact}"
            );
        }
    }

    #[test]
    fn depressed_edge_gets_a_lifting_angle() {
        let m = Meniscus::young_laplace(RHO_G, GAMMA);
        assert!(m.theta_t(-1e-4) > 0.0 && m.theta_t(1e-4) < 0.0);
        // Small-angle slope is -1/l_c = -368.9 /m (linearized Eq. 15), to 0.1 %.
        let lc = capillary_length(RHO_G, GAMMA);
        assert!(
            (m.dtheta_dh(0.0) * lc + 1.0).abs() < 1e-3,
            "{}",
            m.dtheta_dh(0.0) * lc
        );
        assert!(Meniscus::seed_linear().theta_t(-1e-4) > 0.0);
    }
}
