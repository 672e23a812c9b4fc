//! Convergence and robustness studies: observed orders in element size and rtol, the Stokeslet
//! grid and blob study, work precision, the stability cases. One binary (each module was a test
//! binary of its own).

mod dynamics_convergence;
mod stability;
mod stokeslet_convergence;
mod work_precision;
