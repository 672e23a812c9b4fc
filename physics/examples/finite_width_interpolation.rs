//! The shipped finite-width table's interpolation error: at points between its nodes (the
//! geometric midpoints of cells in `ln kappa`, `ln Re_w`, and the shipped sheets' drives) the
//! solver's ratios ([`compute_correction`], the table's own grid rule) against the table's
//! interpolation. `cargo run --release -p magsheet-physics --example finite_width_interpolation`.
use physics::fluid::finite_width::{compute_correction, CorrectionTable};

const POINTS: [(f64, f64, &str); 12] = [
    (0.387, 1.73, "cell midpoint"),
    (0.707, 5.48, "cell midpoint"),
    (1.414, 17.3, "cell midpoint"),
    (2.449, 54.8, "cell midpoint"),
    (3.873, 141.4, "cell midpoint"),
    (7.071, 316.2, "cell midpoint"),
    (7.071, 707.1, "cell midpoint"),
    (1.414, 707.1, "cell midpoint"),
    (2.449, 316.2, "cell midpoint"),
    (2.887, 45.4, "Fig. 9 drive"),
    (1.786, 108.0, "Table 1 drive"),
    (6.0, 277.0, "Fig. 11/12 drive"),
];

fn main() {
    let table = CorrectionTable::shipped();
    println!("kappa,re_w,solver_damping,table_damping,damping_error,solver_added_mass,table_added_mass,added_mass_error,what");
    for (kappa, re_w, what) in POINTS {
        let (d, m, _) = compute_correction(kappa, re_w).expect("a solvable sheet");
        let (td, tm) = table.ratios(kappa, re_w);
        println!(
            "{kappa},{re_w},{d:.4},{td:.4},{:+.4},{m:.4},{tm:.4},{:+.4},{what}",
            td / d - 1.0,
            tm / m - 1.0
        );
    }
}
