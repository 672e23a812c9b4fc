//! `magsheet compare-fluids`: resistance of the flat sheet under each nonlocal fluid model.
//!
//! For a flat sheet (length L along x, width W) in rigid motion it prints the drag per length
//! and velocity for translation along the sheet (`xi_t = F_x / (U L)`), broadside
//! (`xi_n = F_z / (U L)`), and the torque coefficient of rotation about the midpoint
//! (`T / (Omega L^3)`), for slender-body theory (radius W/4), regularized Stokeslets in unbounded
//! fluid, the same halved (the one-sided floating-sheet model), and regularized Stokeslets one
//! blob below a flat free-slip surface (image system; note its squeeze-film broadside drag). Swim speeds
//! and frame thrust need the dynamics and are not computed here yet.
use super::CliResult;
use magsheet::physics::fluid::line_force::LineForce;
use magsheet::physics::fluid::sbt::{SlenderBody, SlenderBodyRod};
use magsheet::physics::fluid::stokeslet::Domain;
use magsheet::physics::fluid::stokeslet_sheet::StokesletSheet;
use magsheet::physics::fluid::surface_grid::BlobRule;

/// Arguments of `magsheet compare-fluids`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Sheet length ("2.2mm" or metres).
    #[arg(long, default_value = "2.2mm")]
    pub length: String,
    /// Sheet width.
    #[arg(long, default_value = "2.1mm")]
    pub width: String,
    /// Dynamic viscosity, Pa s.
    #[arg(long, default_value_t = 1e-3)]
    pub viscosity: f64,
    /// Stokeslet grid, cells along x across.
    #[arg(long, default_value = "48x12")]
    pub grid: String,
    /// Rod nodes for the centreline.
    #[arg(long, default_value_t = 41)]
    pub nodes: usize,
    /// Blob ratio eps/h.
    #[arg(long, default_value_t = BlobRule::DEFAULT_RATIO)]
    pub blob: f64,
    /// JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

struct Coefficients {
    xi_t: f64,
    xi_n: f64,
    rot: f64,
}

fn coefficients(
    length: f64,
    n: usize,
    mut force: impl FnMut(
        &[f64],
        &[f64],
        &[f64],
        &[f64],
        &[f64],
        &[f64],
        &[f64],
    ) -> Result<LineForce, Box<dyn std::error::Error>>,
) -> Result<Coefficients, Box<dyn std::error::Error>> {
    let s: Vec<f64> = (0..n).map(|i| length * i as f64 / (n - 1) as f64).collect();
    let x: Vec<f64> = s.iter().map(|v| v - 0.5 * length).collect();
    let zero = vec![0.0; n];
    let one = vec![1.0; n];
    let t = force(&s, &x, &zero, &zero, &one, &zero, &zero)?;
    let b = force(&s, &x, &zero, &zero, &zero, &one, &zero)?;
    let r = force(&s, &x, &zero, &zero, &zero, &x, &one)?;
    let torque: f64 = (0..r.s.len())
        .map(|k| (r.s[k] - 0.5 * length) * r.fz[k] * r.ds[k])
        .sum();
    Ok(Coefficients {
        xi_t: -t.total()[0] / length,
        xi_n: -b.total()[1] / length,
        rot: -torque / length.powi(3),
    })
}

/// Runs the command.
pub fn run(args: Args) -> CliResult {
    let length = super::mesh::parse_length("length", &args.length)?;
    let width = super::mesh::parse_length("width", &args.width)?;
    let (nl, nw) = super::mesh::parse_grid(&args.grid)?;
    let mu = args.viscosity;
    let n = args.nodes.max(3);
    let mut rows: Vec<(String, Coefficients)> = Vec::new();
    eprintln!("slender-body theory ...");
    let mut sbt = SlenderBodyRod::new(SlenderBody::ribbon(mu, width));
    match coefficients(length, n, |s, x, z, th, vx, vz, om| {
        Ok(sbt.line_force(s, x, z, th, vx, vz, om)?)
    }) {
        Ok(c) => rows.push(("sbt (a = W/4)".into(), c)),
        Err(e) => eprintln!("slender-body theory not applicable: {e}"),
    }
    for (name, domain) in [
        ("stokeslet, unbounded", Domain::Unbounded),
        (
            "stokeslet, free surface",
            Domain::BelowFreeSurface { level: 0.0 },
        ),
    ] {
        eprintln!("{name} ({nl}x{nw}) ...");
        let mut sheet = StokesletSheet::rectangle(
            length,
            width,
            nl,
            nw,
            mu,
            BlobRule { ratio: args.blob },
            domain,
        );
        let c = coefficients(length, n, |s, x, z, th, vx, vz, om| {
            Ok(sheet.line_force(s, x, z, th, vx, vz, om)?)
        })?;
        rows.push((name.into(), c));
    }
    if args.json {
        let v: Vec<_> = rows
            .iter()
            .map(|(m, c)| serde_json::json!({"model": m, "xi_t_Pa_s": c.xi_t, "xi_n_Pa_s": c.xi_n, "rotation_Pa_s": c.rot}))
            .collect();
        println!(
            "{}",
            serde_json::json!({"length_m": length, "width_m": width, "viscosity_Pa_s": mu, "grid": [nl, nw], "models": v})
        );
    } else {
        println!("flat sheet {length} m x {width} m, mu = {mu} Pa s (coefficients / mu)");
        println!(
            "{:<26} {:>10} {:>10} {:>12}",
            "model", "xi_t/mu", "xi_n/mu", "T/(mu L^3)"
        );
        for (m, c) in &rows {
            println!(
                "{m:<26} {:>10.4} {:>10.4} {:>12.5}",
                c.xi_t / mu,
                c.xi_n / mu,
                c.rot / mu
            );
        }
    }
    Ok(())
}
