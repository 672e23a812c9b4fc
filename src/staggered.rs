//! The staggered grid of the discrete rod, shared by the dynamics, its stored frames and their
//! analysis: N segments of length h between N + 1 nodes s_k = k h. Segment quantities (the
//! tangent angle theta_j) live at the midpoints s = (j + 1/2) h, node quantities (positions,
//! velocities) at the nodes.
//!
//! - the tangent angle at a node is the mean of the adjacent segments' angles,
//!   theta_bar_k = (theta_{k-1} + theta_k) / 2 inside, the end segment's angle at the ends
//!   (theta_bar_0 = theta_0, theta_bar_N = theta_{N-1});
//! - a node stands for its dual cell, of length h inside and h/2 at the ends (lumping of
//!   distributed loads and the trapezoid rule).

/// The weights of `theta_bar_k = sum of c * theta[j]` over the returned `(j, c)` on a rod of
/// `segments` segments.
pub fn node_angle_weights(segments: usize, k: usize) -> [Option<(usize, f64)>; 2] {
    let n = segments;
    if k == 0 {
        [Some((0, 1.0)), None]
    } else if k == n {
        [Some((n - 1, 1.0)), None]
    } else {
        [Some((k - 1, 0.5)), Some((k, 0.5))]
    }
}

/// The tangent angle theta_bar_k at node k from the segment angles `theta`.
pub fn node_angle(theta: &[f64], k: usize) -> f64 {
    node_angle_weights(theta.len(), k)
        .iter()
        .flatten()
        .map(|&(j, c)| c * theta[j])
        .sum()
}

/// The unit tangent (cos theta_bar_k, sin theta_bar_k) at node k, from the segment angles
/// `theta` and their unit tangents `tangent` (cos theta_j, sin theta_j): an end segment's own at
/// the ends; inside, the normalized sum t_{k-1} + t_k, whose angle is the mean
/// (theta_{k-1} + theta_k) / 2 exactly while the two differ by less than pi (a square root
/// instead of a sine and a cosine). When they differ by 2 pi / 3 or more (never on a resolved
/// sheet; past pi the sum points the other way) it takes the trigonometric functions of the mean.
pub fn node_tangent(theta: &[f64], tangent: &[[f64; 2]], k: usize) -> [f64; 2] {
    match node_angle_weights(theta.len(), k) {
        [Some((j, _)), None] => tangent[j],
        [Some((a, _)), Some((b, _))] => {
            if (theta[a] - theta[b]).abs() < 2.0 * std::f64::consts::FRAC_PI_3 {
                // |t_a + t_b|^2 = 2 + 2 cos(theta_a - theta_b) >= 1 here.
                let s = [tangent[a][0] + tangent[b][0], tangent[a][1] + tangent[b][1]];
                let inv = 1.0 / (s[0] * s[0] + s[1] * s[1]).sqrt();
                [s[0] * inv, s[1] * inv]
            } else {
                let (sn, cs) = node_angle(theta, k).sin_cos();
                [cs, sn]
            }
        }
        _ => unreachable!("a node has one or two adjacent segments"),
    }
}

/// The tangent angles at all N + 1 nodes from the N segment angles.
pub fn node_angles(theta: &[f64]) -> Vec<f64> {
    (0..=theta.len()).map(|k| node_angle(theta, k)).collect()
}

/// The dual-cell lengths of the N + 1 nodes: h inside, h/2 at the ends.
pub fn dual_cell_lengths(segments: usize, h: f64) -> Vec<f64> {
    let mut weight = vec![h; segments + 1];
    weight[0] = 0.5 * h;
    weight[segments] = 0.5 * h;
    weight
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn node_angles_average_inside_and_copy_the_end_segments() {
        let theta = [0.2, 0.4, -0.6];
        assert_eq!(
            node_angles(&theta),
            vec![0.2, 0.5 * (0.2 + 0.4), 0.5 * (0.4 - 0.6), -0.6]
        );
        for k in 0..=theta.len() {
            let total: f64 = node_angle_weights(theta.len(), k)
                .iter()
                .flatten()
                .map(|&(_, c)| c)
                .sum();
            assert_eq!(total, 1.0, "the weights of node {k} must sum to one");
        }
    }

    #[test]
    fn node_tangents_are_the_unit_vectors_of_the_node_angles() {
        // Small and large bends, including one past 2 pi / 3 (the trigonometric fallback).
        let theta = [0.2, 0.4, -0.6, 2.1, 2.0, -3.0];
        let tangent: Vec<[f64; 2]> = theta.iter().map(|t: &f64| [t.cos(), t.sin()]).collect();
        for k in 0..=theta.len() {
            let a = node_angle(&theta, k);
            let t = node_tangent(&theta, &tangent, k);
            assert!(
                (t[0] - a.cos()).abs() < 1e-15 && (t[1] - a.sin()).abs() < 1e-15,
                "node {k}: {t:?} against angle {a}"
            );
        }
    }

    #[test]
    fn dual_cells_cover_the_rod() {
        let w = dual_cell_lengths(4, 0.25);
        assert_eq!(w, vec![0.125, 0.25, 0.25, 0.25, 0.125]);
        assert_eq!(w.iter().sum::<f64>(), 1.0);
    }
}
