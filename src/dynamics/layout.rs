//! Where each unknown and each equation of the rod DAE lives in the vectors y, y', r.
//!
//! Without inertia, blocks of 7 per segment, in order: the optional frame reactions R_0 (2), then
//! for k = 0..N-1 `[x_k, z_k, vx_k, vz_k, theta_k, nx_k, nz_k]`, then `[x_N, z_N, vx_N, vz_N]`,
//! then the optional R_N (2). With rod inertia every node also carries its acceleration
//! `[ax_k, az_k]` (after `vz_k`) and every segment its angular rate `omega_k` (after `theta_k`):
//! blocks of 10 and a tail of 6. With a term that has auxiliary states
//! ([`crate::dynamics::contract::AuxiliaryStates`], the unsteady fluid's memory kernel) every
//! node also carries its S states `[p_k,0 .. p_k,S-1]` (after the accelerations): blocks of 10 + S,
//! a tail of 6 + S; slot p_k,i holds its own rate equation. Equations share the slots so that the
//! Jacobian is banded
//! (except for a free frame, whose force balance couples both ends):
//! - slot x_k, z_k: kinematics r_k - r_{k-1} - h t_{k-1} (k >= 1), or r_0' - v_0 (k = 0);
//! - slot vx_k, vz_k: velocity kinematics (k >= 1); for k = 0 node 0's force balance, or with
//!   inertia v_0' - a_0;
//! - slot ax_k, az_k (inertia): acceleration kinematics (k >= 1), node 0's force balance (k = 0);
//! - slot theta_k: moment balance of segment k, or with inertia theta_k' - omega_k;
//! - slot omega_k (inertia): moment balance of segment k;
//! - slot nx_k, nz_k: force balance of node k + 1;
//! - slots R_0, R_N: the frame constraints.

/// Index map of the rod DAE.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// Number of segments N.
    pub segments: usize,
    /// Whether R_0 and R_N are unknowns.
    pub reactions: bool,
    /// Whether node accelerations and segment angular rates are unknowns (rod inertia).
    pub inertia: bool,
    /// Auxiliary states per node (a term's own states, e.g. the unsteady fluid's memory
    /// kernel); 0 without such a term.
    pub memory: usize,
}

impl Layout {
    fn base(&self) -> usize {
        if self.reactions {
            2
        } else {
            0
        }
    }
    /// Unknowns of a node: x, z, vx, vz, (ax, az), memory states.
    fn node_part(&self) -> usize {
        4 + if self.inertia { 2 } else { 0 } + self.memory
    }
    fn block(&self) -> usize {
        self.node_part() + if self.inertia { 4 } else { 3 }
    }
    fn tail(&self) -> usize {
        self.node_part()
    }
    /// Total number of unknowns.
    pub fn size(&self) -> usize {
        self.base()
            + self.block() * self.segments
            + self.tail()
            + if self.reactions { 2 } else { 0 }
    }
    pub fn x(&self, k: usize) -> usize {
        self.base() + self.block() * k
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
    /// Acceleration of node k (x; z is the next index). Only with inertia.
    pub fn ax(&self, k: usize) -> usize {
        debug_assert!(self.inertia);
        self.x(k) + 4
    }
    /// Auxiliary state i of node k. Only with a term that has auxiliary states.
    pub fn memory(&self, k: usize, i: usize) -> usize {
        debug_assert!(i < self.memory);
        self.x(k) + 4 + if self.inertia { 2 } else { 0 } + i
    }
    pub fn theta(&self, j: usize) -> usize {
        self.x(j) + self.node_part()
    }
    /// Angular rate of segment j. Only with inertia.
    pub fn omega(&self, j: usize) -> usize {
        debug_assert!(self.inertia);
        self.theta(j) + 1
    }
    pub fn nx(&self, j: usize) -> usize {
        self.theta(j) + if self.inertia { 2 } else { 1 }
    }
    pub fn nz(&self, j: usize) -> usize {
        self.nx(j) + 1
    }
    /// R_0 (x component; z is the next index). Only with reactions.
    pub fn r0(&self) -> usize {
        0
    }
    /// R_N (x component; z is the next index). Only with reactions.
    pub fn rn(&self) -> usize {
        self.base() + self.block() * self.segments + self.tail()
    }
    /// Row of node k's force balance, component c (0 = x, 1 = z).
    pub fn force_row(&self, k: usize, c: usize) -> usize {
        if k == 0 {
            if self.inertia {
                self.ax(0) + c
            } else {
                self.vx(0) + c
            }
        } else {
            self.nx(k - 1) + c
        }
    }
    /// Row of segment j's moment balance.
    pub fn moment_row(&self, j: usize) -> usize {
        if self.inertia {
            self.omega(j)
        } else {
            self.theta(j)
        }
    }
    /// Which unknowns are differential: r_0 and the theta_j, and with inertia v_0 and omega_j.
    pub fn differential(&self) -> Vec<bool> {
        let mut d = vec![false; self.size()];
        d[self.x(0)] = true;
        d[self.z(0)] = true;
        for j in 0..self.segments {
            d[self.theta(j)] = true;
        }
        if self.inertia {
            d[self.vx(0)] = true;
            d[self.vz(0)] = true;
            for j in 0..self.segments {
                d[self.omega(j)] = true;
            }
        }
        for k in 0..=self.segments {
            for i in 0..self.memory {
                d[self.memory(k, i)] = true;
            }
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_slot_is_used_once() {
        for (reactions, inertia, memory) in [
            (false, false, 0),
            (true, false, 0),
            (false, true, 0),
            (true, true, 0),
            (false, true, 3),
            (true, true, 2),
        ] {
            let l = Layout {
                segments: 5,
                reactions,
                inertia,
                memory,
            };
            let mut seen = vec![0; l.size()];
            for k in 0..=5 {
                seen[l.x(k)] += 1;
                seen[l.z(k)] += 1;
                seen[l.vx(k)] += 1;
                seen[l.vz(k)] += 1;
            }
            if inertia {
                for k in 0..=5 {
                    seen[l.ax(k)] += 1;
                    seen[l.ax(k) + 1] += 1;
                }
            }
            for k in 0..=5 {
                for i in 0..memory {
                    seen[l.memory(k, i)] += 1;
                }
            }
            for j in 0..5 {
                if inertia {
                    seen[l.omega(j)] += 1;
                }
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
