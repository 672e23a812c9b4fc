//! The floating sheet's added mass under both surfaces (`physics::fluid::surface_lid`) over kW,
//! with the 3-D solver's added-mass ratio at the table's highest Re_w beside the
//! pressure-release one (both relative to the strip's kW -> 0 value); 1.7932 and 2.8869 are the
//! Table 1 sheet's and the Fig. 9 swimmer's 2 pi W / L.
//! `cargo run --release -p magsheet-physics --example surface_lid`
use physics::fluid::finite_width::CorrectionTable;
use physics::fluid::surface_lid::{pressure_release_added_mass, rigid_lid_added_mass};
use std::f64::consts::PI;

fn main() {
    let table = CorrectionTable::shipped();
    let re_w = table.reynolds[table.reynolds.len() - 1];
    println!("kW, m_lid/(rho W^2), m_pr/(rho W^2), R, m_pr/m_strip, C_m(3-D, Re_w {re_w}), kW m_lid - (1 - 2/(pi kW)), kW m_pr - (1 - 1/kW)");
    for kappa in [
        0.01, 0.1, 0.3, 0.5, 1.0, 1.7932, 1.8, 2.0, 2.8869, 2.9, 3.0, 5.0, 6.0, 10.0, 20.0, 40.0,
        80.0,
    ] {
        let lid = rigid_lid_added_mass(kappa).unwrap();
        let pr = pressure_release_added_mass(kappa).unwrap();
        let c_m = table.ratios(kappa, re_w).1;
        println!(
            "{kappa}, {lid:.6}, {pr:.6}, {:.4}, {:.4}, {c_m:.4}, {:.2e}, {:.2e}",
            lid / pr,
            pr / (PI / 8.0),
            kappa * lid - (1.0 - 2.0 / (PI * kappa)),
            kappa * pr - (1.0 - 1.0 / kappa)
        );
    }
}
