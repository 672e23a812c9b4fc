//! Young's modulus from a synthetic probe record (seed Fig. S3c): Eq. S4 forward with noise, a
//! pre-contact dip (static attraction) and stiffening beyond the small-deflection range; the fit
//! by Eq. S5 over the first 50 um after contact must recover E.
use magsheet::analysis::modulus::{
    fit_modulus, parse_record_csv, Cantilever, FitSettings, ForceRecord,
};

/// Deterministic normal deviates (xorshift64* + Box-Muller): no rand dependency.
struct Noise(u64);
impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

const E: f64 = 0.165e6;

fn sheet() -> Cantilever {
    // seed supplement, sheet 1: 1.38 x 4.61 x 0.134 mm; load point 3 mm from the clamp
    Cantilever {
        span: 3.0e-3,
        width: 1.38e-3,
        thickness: 0.134e-3,
    }
}

/// Probe advances from 0 to 250 um and back, 0.5 um steps; contact at d_c = 80 um.
/// Before contact: baseline offset + noise, and a dip (Gaussian, depth `dip`, 4 um wide) ending
/// at contact. After contact: F = k w (1 + w / 300 um), w = d - d_c: Eq. S4 plus a stiffening
/// that stands for the large-deflection range the seed's 50 um window avoids.
fn record(noise_sigma: f64, dip: f64, seed: u64) -> (ForceRecord, f64) {
    let c = sheet();
    let i = c.width * c.thickness.powi(3) / 12.0;
    let k = 3.0 * E * i / c.span.powi(3); // Eq. S4
    let dc = 80e-6;
    let mut n = Noise(seed);
    let mut d = Vec::new();
    let mut f = Vec::new();
    let steps = 500;
    for j in 0..=2 * steps {
        let x = if j <= steps { j } else { 2 * steps - j } as f64 * 0.5e-6;
        let w = (x - dc).max(0.0);
        let mut force = 2e-8 + k * w * (1.0 + w / 300e-6);
        if x < dc && j <= steps {
            force -= dip * (-((x - (dc - 6e-6)) / 4e-6).powi(2)).exp();
        }
        force += noise_sigma * n.normal();
        d.push(x);
        f.push(force);
    }
    (
        ForceRecord {
            displacement: d,
            force: f,
        },
        k,
    )
}

#[test]
fn recovers_modulus_with_noise_and_dip() {
    // N; the force at 50 um is k * 50 um = 2.5e-7 N (k = 5.1e-3 N/m): 1 % noise, and a dip
    // of 15 sigma (the seed's Fig. S3c dip is well above its noise)
    let sigma = 2.5e-9;
    let (rec, k) = record(sigma, 4e-8, 12345);
    let fit = fit_modulus(&rec, &sheet(), &FitSettings::default()).unwrap();
    assert!(fit.dip, "the dip must be detected");
    // contact within 3 samples (1.5 um) of the truth: the dip's tail and the first rise are
    // both within a few sigma there
    assert!(
        (fit.contact_displacement - 80e-6).abs() <= 1.5e-6,
        "contact at {}",
        fit.contact_displacement
    );
    // The window's stiffening bias: the mean of d(1 + d/300um) slope over [0, 50um] is
    // 1 + 50/300 = 1.167 at the end, the least-squares slope of w + w^2/a over [0, D] is
    // 1 + D/a = 1.167: E is biased by that factor by construction. The noise error is the
    // slope's standard error (about 0.3 %); 4 of them plus the known bias are allowed.
    let bias = 1.0 + 50.0 / 300.0;
    for (name, b) in [("loading", Some(fit.loading)), ("unloading", fit.unloading)] {
        let b = b.unwrap_or_else(|| panic!("no {name} fit"));
        let e_expected = E * bias;
        let err = (b.youngs_modulus - e_expected).abs() / e_expected;
        let tol = 4.0 * b.stiffness_stderr / (k * bias) + 0.002;
        println!(
            "{name}: E = {:.5e} Pa, expected {:.5e}, rel err {:.2e} (tol {:.2e}), {} points",
            b.youngs_modulus, e_expected, err, tol, b.points
        );
        assert!(err < tol, "{name}: {err} >= {tol}");
    }
}

#[test]
fn linear_record_recovers_e_exactly_and_window_matters() {
    // Without noise and nonlinearity Eq. S5 returns E to rounding; with the nonlinearity a
    // 150 um window would give a stiffer E, which the 50 um window avoids.
    let c = sheet();
    let i = c.width * c.thickness.powi(3) / 12.0;
    let k = 3.0 * E * i / c.span.powi(3);
    let d: Vec<f64> = (0..=400).map(|j| j as f64 * 0.5e-6).collect();
    let f: Vec<f64> = d
        .iter()
        .map(|&x| {
            let w = (x - 40e-6).max(0.0);
            k * w * (1.0 + w / 100e-6)
        })
        .collect();
    let rec = ForceRecord {
        displacement: d,
        force: f,
    };
    let narrow = FitSettings {
        window: 2.1e-6,
        ..FitSettings::default()
    };
    let fit = fit_modulus(&rec, &c, &narrow).unwrap();
    assert!(!fit.dip);
    // the quadratic term's slope bias over 2 um is 1 + 2/100: check E to that
    let e = fit.loading.youngs_modulus;
    assert!((e / (E * 1.02) - 1.0).abs() < 1e-9, "{e}");
    let wide = FitSettings {
        window: 150e-6,
        ..FitSettings::default()
    };
    let e_wide = fit_modulus(&rec, &c, &wide).unwrap().loading.youngs_modulus;
    assert!(e_wide > 2.0 * E, "{e_wide}");
}

#[test]
fn csv_round_trip_in_micro_units() {
    let (rec, _) = record(2.5e-9, 4e-8, 99);
    let mut text = String::from("displacement_um,force_uN\n");
    for (d, f) in rec.displacement.iter().zip(&rec.force) {
        text.push_str(&format!("{:.6},{:.12}\n", d * 1e6, f * 1e6));
    }
    let back = parse_record_csv(&text).unwrap();
    let a = fit_modulus(&rec, &sheet(), &FitSettings::default()).unwrap();
    let b = fit_modulus(&back, &sheet(), &FitSettings::default()).unwrap();
    // printing to 1e-18 N and 1e-12 m changes E far below the noise: 1e-6 relative
    assert!((a.loading.youngs_modulus / b.loading.youngs_modulus - 1.0).abs() < 1e-6);
}
