//! Young's modulus from a cantilever force-displacement record (seed supplement, Eqs. S1-S5,
//! Fig. S3, Table S1).
//!
//! A sheet clamped at one end is pushed at distance L_p from the clamp by a force probe. Small
//! deflection (Eqs. S1-S4): w(L_p) = F L_p^3 / (3 E I), I = W T^3 / 12, hence (Eq. S5)
//! `E = 4 L_p^3 / (W T^3) * dF/dw`, with dF/dw the slope of a least-squares line through the
//! record over the first 50 um after contact (the seed's fit window; "the derivation of Eq. S5
//! requires the sheet deformation to be small").
//!
//! Contact detection (the seed does not say how it found contact; this is what we do):
//! 1. The record is split at its largest displacement into the loading branch (probe advancing,
//!    the seed's "leading") and the unloading branch ("falling"); each is fitted separately.
//! 2. The free-probe baseline is the median force over the first `baseline_fraction` (10 %) of
//!    the loading branch; its noise sigma is 1.4826 * the median absolute deviation there.
//! 3. Approaching, the sheet jumps to the probe (static attraction: the dip of Fig. S3c). If the
//!    loading branch's minimum force lies more than `threshold_sigmas` (5) sigma below the
//!    baseline, contact is the first sample after that minimum at which the force is back at the
//!    baseline (after the snap the probe pushes the sheet). Without a dip, contact is the last
//!    sample before the force first exceeds the baseline by `threshold_sigmas` sigma.
//! 4. The fit window is [d_c, d_c + 50 um] in probe displacement, d_c the contact displacement;
//!    the unloading branch uses the same window (it is the same sheet deflection).
//!
//! The slope dF/dw is what Eq. S5 needs; the line's intercept absorbs the force baseline and any
//! error in d_c. The probe is taken as rigid (its displacement is the sheet deflection).
use thiserror::Error;

/// The seed's Table S1 (MPa): rows = trial 1..5, columns = sheet 1 leading, sheet 1 falling,
/// sheet 2 leading, sheet 2 falling. Its mean is the seed's E = 0.165 MPa.
pub const TABLE_S1_MPA: [[f64; 4]; 5] = [
    [0.143, 0.122, 0.186, 0.160],
    [0.155, 0.138, 0.185, 0.159],
    [0.168, 0.150, 0.198, 0.159],
    [0.170, 0.151, 0.202, 0.174],
    [0.158, 0.154, 0.205, 0.172],
];

/// A force-displacement record: probe displacement (m) and force (N), in recording order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ForceRecord {
    pub displacement: Vec<f64>,
    pub force: Vec<f64>,
}

/// The cantilever (Eq. S5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cantilever {
    /// L_p, clamp to load point, m.
    pub span: f64,
    /// W, m.
    pub width: f64,
    /// T, m.
    pub thickness: f64,
}

impl Cantilever {
    /// E = 4 L_p^3 / (W T^3) * stiffness (Eq. S5), Pa.
    pub fn modulus_from_stiffness(&self, stiffness: f64) -> f64 {
        4.0 * self.span.powi(3) / (self.width * self.thickness.powi(3)) * stiffness
    }
}

/// Settings of the contact detection and fit (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitSettings {
    /// Fit window after contact, m (seed: 50 um).
    pub window: f64,
    pub baseline_fraction: f64,
    pub threshold_sigmas: f64,
}

impl Default for FitSettings {
    fn default() -> Self {
        FitSettings {
            window: 50e-6,
            baseline_fraction: 0.1,
            threshold_sigmas: 5.0,
        }
    }
}

/// One branch's line fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchFit {
    /// dF/dw, N/m.
    pub stiffness: f64,
    /// Standard error of the slope, N/m.
    pub stiffness_stderr: f64,
    /// E by Eq. S5, Pa.
    pub youngs_modulus: f64,
    pub r_squared: f64,
    pub points: usize,
}

/// The result for a record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModulusFit {
    pub baseline_force: f64,
    pub noise_sigma: f64,
    /// Whether a pre-contact dip was found.
    pub dip: bool,
    pub contact_displacement: f64,
    pub window: (f64, f64),
    pub loading: BranchFit,
    /// `None` when the record has no unloading samples in the window.
    pub unloading: Option<BranchFit>,
}

#[derive(Debug, Error, PartialEq)]
pub enum ModulusError {
    #[error("record has {0} samples and {1} forces: columns must have equal length")]
    Lengths(usize, usize),
    #[error("record has only {0} samples: too short to find a baseline and fit a line")]
    TooShort(usize),
    #[error("record contains a non-finite value at sample {0}")]
    NotFinite(usize),
    #[error("no contact found: the force never rises {0} sigma above the baseline")]
    NoContact(f64),
    #[error("only {points} samples in the fit window [{from:.3e}, {to:.3e}] m of the {branch} branch (need 3)")]
    FewPoints {
        branch: &'static str,
        points: usize,
        from: f64,
        to: f64,
    },
    #[error("invalid cantilever: {0}")]
    Geometry(String),
    #[error("the {branch} branch carries no information on the stiffness: {reason}")]
    NoInformation {
        branch: &'static str,
        reason: String,
    },
}

/// Smallest R^2 of a branch fit that counts as a measured stiffness (see `fit_branch`).
pub const MIN_R_SQUARED: f64 = 0.5;

/// Finds contact and fits both branches (module doc).
pub fn fit_modulus(
    record: &ForceRecord,
    cantilever: &Cantilever,
    settings: &FitSettings,
) -> Result<ModulusFit, ModulusError> {
    let (d, f) = (&record.displacement, &record.force);
    if d.len() != f.len() {
        return Err(ModulusError::Lengths(d.len(), f.len()));
    }
    if let Some(i) = (0..d.len()).find(|&i| !d[i].is_finite() || !f[i].is_finite()) {
        return Err(ModulusError::NotFinite(i));
    }
    for (name, v) in [
        ("span", cantilever.span),
        ("width", cantilever.width),
        ("thickness", cantilever.thickness),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(ModulusError::Geometry(format!("{name} = {v} must be > 0")));
        }
    }
    if d.len() < 10 {
        return Err(ModulusError::TooShort(d.len()));
    }
    // 1. branches
    let turn = (0..d.len())
        .max_by(|&a, &b| d[a].total_cmp(&d[b]))
        .unwrap_or(0);
    let loading = 0..=turn;
    // 2. baseline
    let nb = ((turn + 1) as f64 * settings.baseline_fraction)
        .ceil()
        .max(3.0) as usize;
    let nb = nb.min(turn + 1);
    let mut base: Vec<f64> = f[..nb].to_vec();
    let baseline = median(&mut base);
    let mut dev: Vec<f64> = f[..nb].iter().map(|x| (x - baseline).abs()).collect();
    let sigma = (1.4826 * median(&mut dev)).max(f64::MIN_POSITIVE);
    let thr = settings.threshold_sigmas * sigma;
    // 3. contact
    let imin = loading
        .clone()
        .min_by(|&a, &b| f[a].total_cmp(&f[b]))
        .unwrap_or(0);
    let dip = f[imin] < baseline - thr;
    let contact = if dip {
        (imin..=turn)
            .find(|&i| f[i] >= baseline)
            .ok_or(ModulusError::NoContact(settings.threshold_sigmas))?
    } else {
        let first = (0..=turn)
            .find(|&i| f[i] > baseline + thr)
            .ok_or(ModulusError::NoContact(settings.threshold_sigmas))?;
        first.saturating_sub(1)
    };
    let dc = d[contact];
    let window = (dc, dc + settings.window);
    // 4. fits
    let in_window = |i: &usize| d[*i] >= window.0 && d[*i] <= window.1;
    let load_idx: Vec<usize> = (contact..=turn).filter(in_window).collect();
    let loading_fit = fit_branch(d, f, &load_idx, cantilever, "loading", window)?;
    let unload_idx: Vec<usize> = (turn + 1..d.len()).filter(in_window).collect();
    let unloading_fit = if unload_idx.len() >= 3 {
        match fit_branch(d, f, &unload_idx, cantilever, "unloading", window) {
            Ok(fit) => Some(fit),
            // An unloading branch is optional: one without information is reported as absent.
            Err(ModulusError::NoInformation { .. }) => None,
            Err(e) => return Err(e),
        }
    } else {
        None
    };
    Ok(ModulusFit {
        baseline_force: baseline,
        noise_sigma: sigma,
        dip,
        contact_displacement: dc,
        window,
        loading: loading_fit,
        unloading: unloading_fit,
    })
}

fn fit_branch(
    d: &[f64],
    f: &[f64],
    idx: &[usize],
    cantilever: &Cantilever,
    branch: &'static str,
    window: (f64, f64),
) -> Result<BranchFit, ModulusError> {
    let n = idx.len();
    if n < 3 {
        return Err(ModulusError::FewPoints {
            branch,
            points: n,
            from: window.0,
            to: window.1,
        });
    }
    let nf = n as f64;
    let mx = idx.iter().map(|&i| d[i]).sum::<f64>() / nf;
    let my = idx.iter().map(|&i| f[i]).sum::<f64>() / nf;
    let sxx: f64 = idx.iter().map(|&i| (d[i] - mx).powi(2)).sum();
    let sxy: f64 = idx.iter().map(|&i| (d[i] - mx) * (f[i] - my)).sum();
    let syy: f64 = idx.iter().map(|&i| (f[i] - my).powi(2)).sum();
    if sxx <= 0.0 {
        return Err(ModulusError::FewPoints {
            branch,
            points: n,
            from: window.0,
            to: window.1,
        });
    }
    let slope = sxy / sxx;
    let sse = (syy - slope * sxy).max(0.0);
    let stderr = if n > 2 {
        (sse / (nf - 2.0) / sxx).sqrt()
    } else {
        0.0
    };
    let r2 = if syy > 0.0 { 1.0 - sse / syy } else { 1.0 };
    // A slope needs displacements that vary across the window and forces that follow them: a
    // record whose displacement is constant (spread below 0.1 % of the window) or whose line
    // explains less than half the force variance (R^2 < 0.5; measured records fit at R^2 > 0.9)
    // determines no stiffness, whatever number the formula gives.
    let (lo, hi) = idx
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &i| {
            (lo.min(d[i]), hi.max(d[i]))
        });
    if hi - lo < 1e-3 * (window.1 - window.0) {
        return Err(ModulusError::NoInformation {
            branch,
            reason: format!(
                "its {n} displacements span {:.3e} m of the {:.3e} m fit window (constant \
                 displacement)",
                hi - lo,
                window.1 - window.0
            ),
        });
    }
    if r2 < MIN_R_SQUARED {
        return Err(ModulusError::NoInformation {
            branch,
            reason: format!(
                "its straight-line fit explains R^2 = {r2:.3} of the force variance (at least \
                 {MIN_R_SQUARED} needed)"
            ),
        });
    }
    Ok(BranchFit {
        stiffness: slope,
        stiffness_stderr: stderr,
        youngs_modulus: cantilever.modulus_from_stiffness(slope),
        r_squared: r2,
        points: n,
    })
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return 0.0;
    }
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Reads a record from CSV text: two numeric columns, displacement then force, separated by
/// commas, semicolons, tabs or spaces; `#` starts a comment. An optional header names the
/// columns with a unit suffix, which sets the scale: `displacement_m|_mm|_um|_nm`,
/// `force_N|_mN|_uN|_nN` (e.g. `displacement_um,force_uN`). Without a header: SI (m, N).
pub fn parse_record_csv(text: &str) -> Result<ForceRecord, String> {
    let mut scale = (1.0, 1.0);
    let mut rec = ForceRecord::default();
    let mut header_seen = false;
    for (lineno, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line
            .split([',', ';', '\t', ' '])
            .filter(|s| !s.is_empty())
            .collect();
        if fields.len() < 2 {
            return Err(format!(
                "line {}: expected two columns (displacement, force), got {:?}",
                lineno + 1,
                line
            ));
        }
        let nums: Result<Vec<f64>, _> = fields[..2].iter().map(|s| s.parse::<f64>()).collect();
        match nums {
            Ok(v) => {
                rec.displacement.push(v[0] * scale.0);
                rec.force.push(v[1] * scale.1);
            }
            Err(_) if !header_seen && rec.displacement.is_empty() => {
                header_seen = true;
                scale = (
                    unit_scale(
                        fields[0],
                        &[("nm", 1e-9), ("um", 1e-6), ("mm", 1e-3), ("m", 1.0)],
                    )
                    .map_err(|e| format!("line {}: {e}", lineno + 1))?,
                    unit_scale(
                        fields[1],
                        &[("nn", 1e-9), ("un", 1e-6), ("mn", 1e-3), ("n", 1.0)],
                    )
                    .map_err(|e| format!("line {}: {e}", lineno + 1))?,
                );
            }
            Err(e) => return Err(format!("line {}: {e} in {:?}", lineno + 1, line)),
        }
    }
    Ok(rec)
}

fn unit_scale(name: &str, units: &[(&str, f64)]) -> Result<f64, String> {
    let lower = name.to_ascii_lowercase();
    let Some((_, suffix)) = lower.rsplit_once('_') else {
        return Err(format!(
            "header column {name:?} has no unit suffix (e.g. displacement_um, force_uN)"
        ));
    };
    units
        .iter()
        .find(|(u, _)| *u == suffix)
        .map(|(_, s)| *s)
        .ok_or_else(|| format!("header column {name:?}: unknown unit {suffix:?}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The seed's E = 0.165 MPa is the mean of its Table S1 (20 values, mean 0.16545 MPa).
    #[test]
    fn table_s1_mean_is_the_seed_modulus() {
        let all: Vec<f64> = TABLE_S1_MPA.iter().flatten().copied().collect();
        let mean = all.iter().sum::<f64>() / all.len() as f64;
        assert!((mean - 0.165).abs() < 0.0005, "{mean}"); // the seed rounds to 3 digits
    }

    /// Eq. S5 inverts Eq. S4: stiffness 3 E I / L_p^3 gives back E (rounding only).
    #[test]
    fn eq_s5_inverts_eq_s4() {
        let c = Cantilever {
            span: 3.2e-3,
            width: 1.38e-3,
            thickness: 0.134e-3,
        };
        let e = 0.165e6;
        let i = c.width * c.thickness.powi(3) / 12.0;
        let k = 3.0 * e * i / c.span.powi(3);
        assert!((c.modulus_from_stiffness(k) / e - 1.0).abs() < 1e-14);
    }

    #[test]
    fn csv_header_sets_units_and_bad_input_is_refused() {
        let r = parse_record_csv("# probe\ndisplacement_um,force_uN\n1,2\n3 ,4\n").unwrap();
        assert_eq!(r.displacement, vec![1e-6, 3e-6]);
        assert_eq!(r.force, vec![2e-6, 4e-6]);
        let r = parse_record_csv("1e-6\t2e-6\n").unwrap();
        assert_eq!(r.force, vec![2e-6]);
        assert!(parse_record_csv("displacement,force\n1,2\n").is_err());
        assert!(parse_record_csv("1,2\n3,x\n").is_err());
        assert!(parse_record_csv("1\n").is_err());
    }

    #[test]
    fn refuses_records_without_contact() {
        let d: Vec<f64> = (0..100).map(|i| i as f64 * 1e-6).collect();
        let f: Vec<f64> = (0..100).map(|i| 1e-9 * ((i * 7919) % 13) as f64).collect();
        let r = ForceRecord {
            displacement: d,
            force: f,
        };
        let c = Cantilever {
            span: 3e-3,
            width: 1e-3,
            thickness: 1e-4,
        };
        assert!(matches!(
            fit_modulus(&r, &c, &FitSettings::default()),
            Err(ModulusError::NoContact(_))
        ));
    }
}
