//! Axis formatting shared by every plot: where the ticks go, how their labels read, and which
//! unit prefix makes the numbers readable.
//!
//! - Linear axes: ticks at multiples of a "nice" step 1, 2 or 5 x 10^k chosen so that an axis
//!   carries 4 to about 8 labels; labels have exactly the decimals of the step (0.1, 0.2, 0.3;
//!   never 0.30000000000000004).
//! - Log axes: labels at the decades (every second or third decade when there are many), with 2
//!   and 5 added when the axis spans less than two decades and 2..9 when it spans less than one;
//!   light grid lines at 2..9 x 10^k. Labels read `1e-5`, `2e-5`, `0.01`, `0.2`, `100`.
//! - Units: [`si_scale`] picks the SI prefix (p, n, µ, m, none, k) that puts the largest value of
//!   the data between 1 and 1000, so 1e-9 N is drawn as 1 nN rather than 0.001 µN.
use std::ops::Range;

/// Tick positions of one axis: labelled (major) ticks and grid-only (minor) ones.
#[derive(Debug, Clone, PartialEq)]
pub struct Ticks {
    pub major: Vec<f64>,
    pub minor: Vec<f64>,
    /// Step between major ticks of a linear axis (None: log axis).
    step: Option<f64>,
}

impl Ticks {
    /// Ticks of a linear axis over `range`, about `target` labels (at least 2 when the range
    /// has width).
    pub fn linear(range: &Range<f64>, target: usize) -> Ticks {
        let (lo, hi) = (range.start.min(range.end), range.start.max(range.end));
        let width = hi - lo;
        if width.is_nan() || width <= 0.0 || !width.is_finite() {
            return Ticks {
                major: vec![lo],
                minor: Vec::new(),
                step: None,
            };
        }
        let step = nice_step(width / target.max(1) as f64);
        let minor_step = step / if leading_digit(step) == 2 { 4.0 } else { 5.0 };
        Ticks {
            major: multiples(lo, hi, step),
            minor: multiples(lo, hi, minor_step),
            step: Some(step),
        }
    }

    /// Ticks of a log axis over a positive `range`.
    pub fn log(range: &Range<f64>) -> Ticks {
        let (lo, hi) = (range.start.min(range.end), range.start.max(range.end));
        if lo.is_nan() || lo <= 0.0 || hi.is_nan() || hi <= lo || !hi.is_finite() {
            return Ticks {
                major: vec![lo.max(f64::MIN_POSITIVE)],
                minor: Vec::new(),
                step: None,
            };
        }
        let decades = (hi / lo).log10();
        let (e0, e1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
        let mantissas: &[f64] = if decades < 1.0 {
            &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
        } else if decades < 2.5 {
            &[1.0, 2.0, 5.0]
        } else {
            &[1.0]
        };
        let every = if decades > 12.0 {
            3
        } else if decades > 7.0 {
            2
        } else {
            1
        };
        let inside = |v: f64| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9);
        let mut major = Vec::new();
        let mut minor = Vec::new();
        for e in e0..=e1 {
            for m in 1..=9 {
                let v = round_sig(m as f64 * 10f64.powi(e), 12);
                if !inside(v) {
                    continue;
                }
                if mantissas.contains(&(m as f64)) && (m != 1 || e.rem_euclid(every) == 0) {
                    major.push(v);
                } else {
                    minor.push(v);
                }
            }
        }
        if major.len() < 2 {
            // Less than two labelled ticks inside: label every minor tick too.
            major.append(&mut minor);
            major.sort_by(f64::total_cmp);
        }
        Ticks {
            major,
            minor,
            step: None,
        }
    }

    /// Every tick, major and minor (for the light grid).
    pub fn all(&self) -> Vec<f64> {
        let mut v = self.major.clone();
        v.extend(&self.minor);
        v.sort_by(f64::total_cmp);
        v
    }

    /// The label of the tick at `v`.
    pub fn label(&self, v: f64) -> String {
        match self.step {
            Some(step) => linear_label(v, step),
            None => number_label(v),
        }
    }
}

/// 1, 2 or 5 x 10^k at or above `raw`.
fn nice_step(raw: f64) -> f64 {
    let e = raw.log10().floor();
    let base = 10f64.powf(e);
    let m = raw / base;
    let nice = if m <= 1.0 + 1e-9 {
        1.0
    } else if m <= 2.0 + 1e-9 {
        2.0
    } else if m <= 5.0 + 1e-9 {
        5.0
    } else {
        10.0
    };
    round_sig(nice * base, 12)
}

fn leading_digit(step: f64) -> u32 {
    (step / 10f64.powf(step.log10().floor())).round() as u32
}

/// Multiples of `step` inside [lo, hi], computed as integer multiples (no accumulated error).
fn multiples(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let k0 = (lo / step - 1e-9).ceil() as i64;
    let k1 = (hi / step + 1e-9).floor() as i64;
    (k0..=k1)
        .map(|k| {
            let v = round_sig(k as f64 * step, 12);
            if v.abs() < step * 1e-9 {
                0.0
            } else {
                v
            }
        })
        .collect()
}

/// `v` rounded to `digits` significant digits.
fn round_sig(v: f64, digits: i32) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let e = v.abs().log10().floor() as i32;
    let scale = 10f64.powi(digits - 1 - e);
    (v * scale).round() / scale
}

/// Label of a linear tick: fixed-point with the decimals of the step (exponent form for steps
/// below 1e-4 or values of 1e6 and more).
fn linear_label(v: f64, step: f64) -> String {
    let e_step = step.log10().floor() as i32;
    if e_step < -4 || v.abs() >= 1e6 {
        return number_label(v);
    }
    let decimals = (-e_step).max(0) as usize;
    format!("{v:.decimals$}")
}

/// The shortest clean text of a tick value: `0.001`, `0.25`, `100`, `25000`, `1e-5`, `2.5e-7`,
/// `1e6`; at most 6 significant digits.
pub fn number_label(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let v = round_sig(v, 6);
    let e = v.abs().log10().floor() as i32;
    if (-3..6).contains(&e) {
        let decimals = (5 - e).max(0) as usize;
        trim_zeros(format!("{v:.decimals$}"))
    } else {
        let m = round_sig(v / 10f64.powi(e), 6);
        format!("{}e{e}", trim_zeros(format!("{m:.5}")))
    }
}

fn trim_zeros(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The SI prefix for values up to `max_abs` (in the base unit `unit`): (factor to multiply the
/// values by, prefixed unit), e.g. (1e9, "nN") for 3e-9 N. Prefixes p to k; 0 or non-finite gives
/// the base unit.
pub fn si_scale(max_abs: f64, unit: &str) -> (f64, String) {
    const PREFIXES: [(i32, &str); 6] = [
        (-12, "p"),
        (-9, "n"),
        (-6, "µ"),
        (-3, "m"),
        (0, ""),
        (3, "k"),
    ];
    if max_abs.is_nan() || max_abs <= 0.0 || !max_abs.is_finite() {
        return (1.0, unit.to_string());
    }
    // The prefix whose 1..1000 band holds max_abs (a little slack so 999.9999 stays put).
    let e = (max_abs * (1.0 + 1e-9)).log10().floor() as i32;
    let (p, name) = PREFIXES
        .iter()
        .rev()
        .find(|(p, _)| *p <= e)
        .copied()
        .unwrap_or(PREFIXES[0]);
    (10f64.powi(-p), format!("{name}{unit}"))
}

/// Largest finite |value|.
pub fn max_abs<'a>(values: impl IntoIterator<Item = &'a f64>) -> f64 {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(0.0f64, |m, v| m.max(v.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(t: &Ticks) -> Vec<String> {
        t.major.iter().map(|&v| t.label(v)).collect()
    }

    #[test]
    fn linear_ticks_have_clean_labels() {
        let t = Ticks::linear(&(0.0..0.45), 6);
        assert_eq!(labels(&t), ["0.0", "0.1", "0.2", "0.3", "0.4"]);
        let t = Ticks::linear(&(-77.01..-76.93), 6);
        assert_eq!(
            labels(&t),
            ["-77.00", "-76.98", "-76.96", "-76.94"],
            "{t:?}"
        );
        let t = Ticks::linear(&(0.0..4.59), 6);
        assert_eq!(labels(&t), ["0", "1", "2", "3", "4"]);
        let t = Ticks::linear(&(-2.0e-3..2.0e-3), 4);
        assert_eq!(labels(&t), ["-0.002", "-0.001", "0.000", "0.001", "0.002"]);
    }

    #[test]
    fn log_ticks_at_decades_and_1_2_5() {
        // Four decades: the decades only, 2..9 as grid lines.
        let t = Ticks::log(&(5e-9..2e-2));
        assert_eq!(
            labels(&t),
            ["1e-8", "1e-7", "1e-6", "1e-5", "1e-4", "0.001", "0.01"]
        );
        assert!(t.minor.contains(&2e-5));
        // Less than one decade and a half: 1, 2, 5.
        let t = Ticks::log(&(0.02..0.45));
        assert_eq!(labels(&t), ["0.02", "0.05", "0.1", "0.2"]);
        // Less than a decade: every integer mantissa.
        let t = Ticks::log(&(0.15..0.45));
        assert_eq!(labels(&t), ["0.2", "0.3", "0.4"]);
    }

    #[test]
    fn number_labels() {
        assert_eq!(number_label(9.999999999999999e-5), "1e-4");
        assert_eq!(number_label(2e-5), "2e-5");
        assert_eq!(number_label(2.5e-7), "2.5e-7");
        assert_eq!(number_label(0.30000000000000004), "0.3");
        assert_eq!(number_label(100.0), "100");
        assert_eq!(number_label(1e6), "1e6");
    }

    #[test]
    fn si_prefixes() {
        assert_eq!(si_scale(3.6e-9, "N"), (1e9, "nN".to_string()));
        assert_eq!(si_scale(5.38e-8, "N"), (1e9, "nN".to_string()));
        assert_eq!(si_scale(1.54e-2, "m/s"), (1e3, "mm/s".to_string()));
        assert_eq!(si_scale(7.7e-5, "m"), (1e6, "µm".to_string()));
        assert_eq!(si_scale(2.0, "T"), (1.0, "T".to_string()));
        assert_eq!(si_scale(0.0, "N"), (1.0, "N".to_string()));
    }
}
