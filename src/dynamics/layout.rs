//! Where each unknown and each equation of the rod DAE lives in the vectors y, y', r.
//!
//! Blocks of 7 per segment, in order: the optional frame reactions R_0 (2), then for k = 0..N-1
//! `[x_k, z_k, vx_k, vz_k, theta_k, nx_k, nz_k]`, then `[x_N, z_N, vx_N, vz_N]`, then the optional
//! R_N (2). Equations share the slots so that the Jacobian is banded:
//! - slot x_k, z_k: kinematics r_k - r_{k-1} - h t_{k-1} (k >= 1), or r_0' - v_0 (k = 0);
//! - slot vx_k, vz_k: velocity kinematics (k >= 1), or node 0's force balance (k = 0);
//! - slot theta_k: moment balance of segment k;
//! - slot nx_k, nz_k: force balance of node k + 1;
//! - slots R_0, R_N: the frame constraints on v_0 and v_N.

/// Index map of the rod DAE.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// Number of segments N.
    pub segments: usize,
    /// Whether R_0 and R_N are unknowns.
    pub reactions: bool,
}

impl Layout {
    fn base(&self) -> usize {
        if self.reactions {
            2
        } else {
            0
        }
    }
    /// Total number of unknowns.
    pub fn size(&self) -> usize {
        self.base() + 7 * self.segments + 4 + if self.reactions { 2 } else { 0 }
    }
    pub fn x(&self, k: usize) -> usize {
        self.base() + 7 * k
    }
    pub fn z(&self, k: usize) -> usize {
        self.x(k) + 1
    }
    pub fn vx(&self, k: usize) -> usize {
        self.x(k) + 2
    }
    pub fn vz(&self, k: usize) -> usize {
        self.x(k) + 3
    }
    pub fn theta(&self, j: usize) -> usize {
        self.x(j) + 4
    }
    pub fn nx(&self, j: usize) -> usize {
        self.x(j) + 5
    }
    pub fn nz(&self, j: usize) -> usize {
        self.x(j) + 6
    }
    /// R_0 (x component; z is the next index). Only with reactions.
    pub fn r0(&self) -> usize {
        0
    }
    /// R_N (x component; z is the next index). Only with reactions.
    pub fn rn(&self) -> usize {
        self.base() + 7 * self.segments + 4
    }
    /// Row of node k's force balance, component c (0 = x, 1 = z).
    pub fn force_row(&self, k: usize, c: usize) -> usize {
        if k == 0 {
            self.vx(0) + c
        } else {
            self.nx(k - 1) + c
        }
    }
    /// Which unknowns are differential (r_0 and the theta_j).
    pub fn differential(&self) -> Vec<bool> {
        let mut d = vec![false; self.size()];
        d[self.x(0)] = true;
        d[self.z(0)] = true;
        for j in 0..self.segments {
            d[self.theta(j)] = true;
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_slot_is_used_once() {
        for reactions in [false, true] {
            let l = Layout {
                segments: 5,
                reactions,
            };
            let mut seen = vec![0; l.size()];
            for k in 0..=5 {
                seen[l.x(k)] += 1;
                seen[l.z(k)] += 1;
                seen[l.vx(k)] += 1;
                seen[l.vz(k)] += 1;
            }
            for j in 0..5 {
                seen[l.theta(j)] += 1;
                seen[l.nx(j)] += 1;
                seen[l.nz(j)] += 1;
            }
            if reactions {
                for i in [l.r0(), l.r0() + 1, l.rn(), l.rn() + 1] {
                    seen[i] += 1;
                }
            }
            assert!(seen.iter().all(|&c| c == 1), "{seen:?}");
        }
    }
}
