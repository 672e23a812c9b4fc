//! The unsteady fluid model's 2-D limit (`physics::fluid::plane_limit`, evaluated by
//! `magsheet::analysis::towed_sheet`) against 2-D Navier-Stokes on the same prescribed
//! kinematics: the Fig. 9 swimmer's last period (`bench/ns_swimmer/kinematics_fig9.csv`, from the
//! default unsteady run of `scenes/run_floating_fig9.toml`) towed at several speeds, and the same
//! for the Table 1 sheet (`kinematics_table1.csv`, `scenes/run_floating_table1.toml`).
//!
//! Reference: `bench/ns_swimmer/swimmer_thrust_fig9.csv` (and `swimmer_thrust_table1.csv`), written by
//! `bench/ns_swimmer/run_study.py` with FreeFem++ (ALE, P2/P1, BDF2; the body of the sheet's
//! thickness; liquid on both faces, as the limit here is taken). Each row carries its
//! uncertainty: the largest of the changes with a finer mesh, a halved time step and over the
//! last period.
//!
//! What the model can claim, and so the tolerances (README "A 2-D Navier-Stokes check of the
//! thrust"): the normal (pressure) load's thrust agrees with the plane-sheet damping at low tow
//! speed and falls below it as U grows; the Navier-Stokes viscous drag of the undulating sheet is
//! well above the boundary-layer drag of the model (the normal motion thins the boundary layer,
//! which the model's quasi-steady drag does not know), so the model's 2-D self-propelled speed
//! is an upper estimate, 3.7 times the Navier-Stokes one. For the Table 1 sheet the 2-D limit
//! is far off the other way (its tests below). The tests hold those statements, with the
//! measured numbers and margins stated at each assertion.
use magsheet::analysis::towed_sheet::{SheetKinematics, TowForce, TowedSheet};

/// U*(2-D limit) / U*(Navier-Stokes) is 3.5 (README); asserted below this bound.
const RATIO_BOUND: f64 = 4.0;
/// Up to this tow speed (2.8 body lengths/s) the plane sheet's normal-load thrust is within
/// NORMAL_TOL_LOW of the Navier-Stokes pressure thrust (measured: within 6 %).
const LOW_SPEED: f64 = 5.2e-3;
const NORMAL_TOL_LOW: f64 = 0.10;
/// At every speed the model's normal thrust is below NORMAL_BOUND times the Navier-Stokes
/// pressure thrust (measured: 1.64 at 8.4 body lengths/s).
const NORMAL_BOUND: f64 = 1.8;
/// The Navier-Stokes viscous drag is above the model's drag and below VISCOUS_BOUND times it
/// (measured: 1.1 to 4.1, the largest at the lowest speed).
const VISCOUS_BOUND: f64 = 5.0;

struct Row {
    speed: f64,
    thrust: f64,
    uncertainty: f64,
    pressure: f64,
    pressure_uncertainty: f64,
    viscous: f64,
}

/// The stored Navier-Stokes table of a sheet (`fig9`, `table1`).
fn table_of(sheet: &str) -> Vec<Row> {
    let path = format!(
        "{}/bench/ns_swimmer/swimmer_thrust_{sheet}.csv",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(&path)
        .expect(&path);
    let headers = reader.headers().unwrap().clone();
    let col = |name: &str| headers.iter().position(|h| h == name).unwrap();
    let c = [
        col("U_m_s"),
        col("thrust_N_per_m"),
        col("thrust_uncertainty_N_per_m"),
        col("pressure_thrust_N_per_m"),
        col("pressure_thrust_uncertainty_N_per_m"),
        col("viscous_thrust_N_per_m"),
    ];
    reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            let v = |k: usize| r[c[k]].parse::<f64>().unwrap();
            Row {
                speed: v(0),
                thrust: v(1),
                uncertainty: v(2),
                pressure: v(3),
                pressure_uncertainty: v(4),
                viscous: v(5),
            }
        })
        .collect()
}

fn table() -> Vec<Row> {
    table_of("fig9")
}

/// The model's 2-D limit on a sheet's stored kinematics (`fig9`, `table1`).
fn model_of(sheet: &str) -> TowedSheet {
    let path = format!(
        "{}/bench/ns_swimmer/kinematics_{sheet}.csv",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).expect(&path);
    TowedSheet::submerged(SheetKinematics::parse(&text).unwrap())
}

fn model() -> TowedSheet {
    model_of("fig9")
}

/// A row of the table beside the 2-D limit at its speed: net force, pressure thrust against the
/// normal load, viscous against the tangential drag (N/m).
fn describe(row: &Row, f: &TowForce) -> String {
    let normal = f.normal_damping + f.normal_added_mass + f.normal_steady;
    let tangential = f.tangential_oscillatory + f.steady_drag;
    format!(
        "U {:.3e} m/s: net NS {:+.3e} +- {:.1e}, model {:+.3e}; NS pressure {:.3e} +- {:.1e}, \
         model normal {normal:.3e}; viscous NS {:.3e}, model {tangential:.3e}",
        row.speed,
        row.thrust,
        row.uncertainty,
        f.total,
        row.pressure,
        row.pressure_uncertainty,
        row.viscous
    )
}

/// The Navier-Stokes U*: linear interpolation between the two rows that bracket F = 0, and its
/// uncertainty, the rows' force uncertainty over the slope.
fn navier_stokes_speed(rows: &[Row]) -> (f64, f64) {
    let pair = rows
        .windows(2)
        .find(|w| w[0].thrust > 0.0 && w[1].thrust <= 0.0)
        .expect("the table brackets the self-propelled speed");
    let (a, b) = (&pair[0], &pair[1]);
    let slope = (b.thrust - a.thrust) / (b.speed - a.speed);
    let u = a.speed - a.thrust / slope;
    (u, a.uncertainty.max(b.uncertainty) / slope.abs())
}

#[test]
fn self_propelled_speed_of_the_2d_limit_against_navier_stokes() {
    let rows = table();
    assert!(rows.len() >= 3, "three or more tow speeds");
    let (u_ns, du_ns) = navier_stokes_speed(&rows);
    let sheet = model();
    let u_model = sheet
        .self_propelled_speed(0.1 * u_ns, 10.0 * u_ns)
        .expect("the 2-D limit has a self-propelled speed");
    let ratio = u_model / u_ns;
    eprintln!(
        "U* Navier-Stokes {u_ns:.4e} +- {du_ns:.1e} m/s, 2-D limit {u_model:.4e} m/s, ratio {ratio:.3}"
    );
    // An upper estimate (the model's drag is low), by no more than RATIO_BOUND, both with the
    // Navier-Stokes U*'s own uncertainty.
    let rel = du_ns / u_ns;
    assert!(
        ratio > 1.0 + rel,
        "the 2-D limit should overestimate U*: {ratio}"
    );
    assert!(ratio < RATIO_BOUND * (1.0 + rel), "{ratio}");
}

#[test]
fn the_parts_of_the_force_against_navier_stokes() {
    let sheet = model();
    for row in table() {
        let f = sheet.mean_force(row.speed);
        let normal = f.normal_damping + f.normal_added_mass + f.normal_steady;
        let tangential = f.tangential_oscillatory + f.steady_drag;
        let p_ratio = normal / row.pressure;
        let v_ratio = row.viscous / tangential;
        eprintln!(
            "{}; model normal / NS pressure {p_ratio:.3}, NS / model viscous {v_ratio:.3}",
            describe(&row, &f)
        );
        let p_rel = row.pressure_uncertainty / row.pressure;
        if row.speed <= LOW_SPEED {
            assert!(
                (p_ratio - 1.0).abs() < NORMAL_TOL_LOW + p_rel,
                "U {}: {p_ratio}",
                row.speed
            );
        }
        assert!(
            p_ratio > 1.0 - NORMAL_TOL_LOW - p_rel,
            "U {}: {p_ratio}",
            row.speed
        );
        assert!(p_ratio < NORMAL_BOUND + p_rel, "U {}: {p_ratio}", row.speed);
        assert!(
            v_ratio > 1.0 && v_ratio < VISCOUS_BOUND,
            "U {}: {v_ratio}",
            row.speed
        );
    }
}

/// The wave-thinned steady drag (`physics::fluid::wave_thinning`) in the 2-D limit against the
/// Navier-Stokes viscous force: measured NS / model from 2.7 (0.7 body lengths/s) to 0.96 (8.4),
/// against 4.3 to 1.13 with the flat plate's drag. The law is proportional to the tow speed
/// while the wave's own streaming shear, which it leaves out, is not: it closes the drag gap
/// where the tow dominates and leaves most of it at the lowest speeds. Asserted: the thinned
/// drag above the flat plate's at every speed; NS / model within THINNED_LOW..THINNED_HIGH
/// (the measured range widened by the rows' 1-2 % viscous-force uncertainty and 5 % for the
/// law's quasi-steady, centre-line strain); within THINNED_FAST_TOL of Navier-Stokes at the
/// speeds from 5.56 body lengths/s up (measured -5 % and +4 %).
const THINNED_LOW: f64 = 0.9;
const THINNED_HIGH: f64 = 2.9;
const THINNED_FAST_SPEED: f64 = 0.010;
const THINNED_FAST_TOL: f64 = 0.10;
/// The thinned 2-D limit's U* over the Navier-Stokes one (measured 2.85, against 3.7 with the
/// flat plate's drag): asserted between 1 and this bound, and below the flat plate's U*.
const THINNED_RATIO_BOUND: f64 = 3.2;

fn thinned_model() -> TowedSheet {
    TowedSheet {
        wave_thinning: true,
        ..model()
    }
}

#[test]
fn wave_thinned_drag_against_navier_stokes() {
    let (flat, thinned) = (model(), thinned_model());
    for row in table() {
        let (f0, f1) = (flat.mean_force(row.speed), thinned.mean_force(row.speed));
        let tangential = f1.tangential_oscillatory + f1.steady_drag;
        let ratio = row.viscous / tangential;
        eprintln!(
            "U {:.3e} m/s: viscous NS {:.3e}, thinned model {:.3e} (NS / model {ratio:.3}), flat \
             plate {:.3e}; net thinned {:+.3e}",
            row.speed,
            row.viscous,
            tangential,
            f0.tangential_oscillatory + f0.steady_drag,
            f1.total
        );
        assert!(f1.steady_drag < f0.steady_drag, "U {}", row.speed);
        // the normal load does not change
        assert_eq!(f1.normal_damping, f0.normal_damping);
        assert!(
            ratio > THINNED_LOW && ratio < THINNED_HIGH,
            "U {}: {ratio}",
            row.speed
        );
        if row.speed >= THINNED_FAST_SPEED {
            assert!(
                (ratio - 1.0).abs() < THINNED_FAST_TOL,
                "U {}: {ratio}",
                row.speed
            );
        }
    }
}

#[test]
fn wave_thinned_self_propelled_speed_against_navier_stokes() {
    let rows = table();
    let (u_ns, du_ns) = navier_stokes_speed(&rows);
    let u_flat = model()
        .self_propelled_speed(0.1 * u_ns, 10.0 * u_ns)
        .expect("flat plate's U*");
    let u_thin = thinned_model()
        .self_propelled_speed(0.1 * u_ns, 10.0 * u_ns)
        .expect("the thinned 2-D limit has a self-propelled speed");
    let ratio = u_thin / u_ns;
    eprintln!(
        "U* Navier-Stokes {u_ns:.4e} +- {du_ns:.1e} m/s, thinned 2-D limit {u_thin:.4e} \
         (ratio {ratio:.3}), flat plate {u_flat:.4e}: closes {:.1} % of the gap",
        100.0 * (u_flat - u_thin) / (u_flat - u_ns)
    );
    let rel = du_ns / u_ns;
    assert!(u_thin < u_flat, "{u_thin} {u_flat}");
    assert!(ratio > 1.0 + rel, "{ratio}");
    assert!(ratio < THINNED_RATIO_BOUND * (1.0 + rel), "{ratio}");
}

// The Table 1 sheet (`kinematics_table1.csv`, 4.59 mm, 106 um thick, heave up to 0.12 L, slopes up
// to 0.5 rad) against `swimmer_thrust_table1.csv`. Here the 2-D limit is far from Navier-Stokes
// the other way round from Fig. 9: its U* is about a tenth of the Navier-Stokes one. The third
// row (16.0 body lengths/s) drifts by 0.2 % a period and is not asserted; it lies outside the
// pressure and viscous bands (README), the model's drag growing with U faster than Navier-Stokes. The tests
// hold the measured disagreement within bounds (README "A 2-D Navier-Stokes check of the
// thrust", the Table 1 sheet), so that a change to the plane-sheet impedance, the boundary-layer
// law or the kinematics' evaluation moves them; rows whose periodic state is not shown (an
// infinite uncertainty) are printed, not asserted.
/// U*(Navier-Stokes) / U*(2-D limit): measured 10.8 (10.9 with the rows' periodic remainders
/// added); asserted within TABLE1_RATIO_LOW..TABLE1_RATIO_HIGH widened by the Navier-Stokes U*'s
/// relative uncertainty. The band's 20-25 % margin is for what that uncertainty leaves out: the
/// finer-mesh and halved-step changes measured at period 8 only (+15 and +14 uN/m; at 32 steps
/// per period the halved step moved it by +152 uN/m) and the
/// straight line between the two bracketing speeds (the 2-D limit's own curve there departs
/// from its chord by 2 % of the speed step).
const TABLE1_RATIO_LOW: f64 = 8.0;
const TABLE1_RATIO_HIGH: f64 = 14.0;
/// Navier-Stokes pressure thrust minus the 2-D limit's normal-load thrust (N/m), at every
/// settled speed: measured +1.53 mN/m at 6.4 and +0.73 at 10.4 body lengths/s (the limit's
/// speed-independent added mass alone is -0.87 mN/m); asserted within these bounds widened by
/// the pressure part's uncertainty: the 2-D limit's normal load is short at every speed, by no
/// more than 2 mN/m, the lower bound leaving room for the fall with U at faster tows.
const TABLE1_EXCESS_LOW: f64 = 0.25e-3;
const TABLE1_EXCESS_HIGH: f64 = 2.0e-3;
/// Navier-Stokes viscous drag / the 2-D limit's tangential drag at every settled speed:
/// measured 1.35 at 6.4 and 0.74 at 10.4 body lengths/s (the Navier-Stokes drag nearly flat in
/// U, the boundary-layer law's growing like U^1.5); asserted within these bounds widened by the
/// row's net and pressure uncertainties over the viscous drag (the viscous part is their
/// difference): a factor 2 either way.
const TABLE1_VISCOUS_LOW: f64 = 0.5;
const TABLE1_VISCOUS_HIGH: f64 = 2.0;

fn table1_settled_rows() -> Vec<Row> {
    let rows = table_of("table1");
    assert!(rows.len() >= 2, "two or more tow speeds");
    let settled: Vec<Row> = rows
        .into_iter()
        .filter(|r| {
            let ok = r.uncertainty.is_finite() && r.pressure_uncertainty.is_finite();
            if !ok {
                eprintln!("Table 1, U {:.3e} m/s: not settled, not asserted", r.speed);
            }
            ok
        })
        .collect();
    assert!(settled.len() >= 2, "two or more settled tow speeds");
    settled
}

#[test]
fn table1_self_propelled_speed_against_navier_stokes() {
    let rows = table1_settled_rows();
    let (u_ns, du_ns) = navier_stokes_speed(&rows);
    let u_model = model_of("table1")
        .self_propelled_speed(0.01 * u_ns, 10.0 * u_ns)
        .expect("the 2-D limit has a self-propelled speed");
    let ratio = u_ns / u_model;
    eprintln!(
        "Table 1: U* Navier-Stokes {u_ns:.4e} +- {du_ns:.1e} m/s, 2-D limit {u_model:.4e} m/s, \
         NS / model {ratio:.3}"
    );
    let rel = du_ns / u_ns;
    assert!(ratio > TABLE1_RATIO_LOW * (1.0 - rel), "{ratio}");
    assert!(ratio < TABLE1_RATIO_HIGH * (1.0 + rel), "{ratio}");
}

#[test]
fn table1_parts_of_the_force_against_navier_stokes() {
    let sheet = model_of("table1");
    for row in table1_settled_rows() {
        let f = sheet.mean_force(row.speed);
        let normal = f.normal_damping + f.normal_added_mass + f.normal_steady;
        let tangential = f.tangential_oscillatory + f.steady_drag;
        let excess = row.pressure - normal;
        let v_ratio = row.viscous / tangential;
        eprintln!(
            "Table 1, {}; damping {:.3e}, NS pressure - model normal {excess:.3e}, NS / model \
             viscous {v_ratio:.3}",
            describe(&row, &f),
            f.normal_damping
        );
        let dp = row.pressure_uncertainty;
        assert!(
            excess > TABLE1_EXCESS_LOW - dp && excess < TABLE1_EXCESS_HIGH + dp,
            "U {}: {excess}",
            row.speed
        );
        let v_rel = (row.uncertainty + row.pressure_uncertainty) / row.viscous.abs();
        assert!(
            v_ratio > TABLE1_VISCOUS_LOW * (1.0 - v_rel)
                && v_ratio < TABLE1_VISCOUS_HIGH * (1.0 + v_rel),
            "U {}: {v_ratio}",
            row.speed
        );
    }
}
