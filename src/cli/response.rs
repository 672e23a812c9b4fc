//! `magsheet response SCENE --frequencies F1,F2,... [--json] [--png F.png] [-o F.h5]`: the
//! frequency response of a sheet driven by an oscillating field (a cantilever, typically): per
//! frequency the tip amplitude and phase against the field at the periodic state (each frequency
//! runs until its motion repeats, at most `--periods` periods), the damped oscillator fitted to
//! the amplitudes (natural frequency f0, quality factor Q), and the amplitude peak: read off the
//! samples (the vertex of a parabola in ln A through the largest amplitude and its neighbours)
//! and that of the fitted curve, f0 sqrt(1 - 1/(2 Q^2)) ([`magsheet::study::response`]).
//! `-o F.h5` writes the same numbers as a result file (`run_kind = "response"`, `docs/hdf5.md`)
//! through the results layer ([`magsheet::results::response`]), with its lock and `.partial`
//! rules.
use std::path::PathBuf;

use plotters::style::RGBColor;

use super::{CliResult, Hinted};
use magsheet::analysis::response::{Response, ResponsePoint};
use magsheet::io::axis::{max_abs, si_scale};
use magsheet::io::hdf5::ResultWriter;
use magsheet::io::interrupt;
use magsheet::io::plot::{colour, draw_stacked, svg_path, Curve, LineChart};
use magsheet::results::process_command_line;
use magsheet::study::response::{
    check_frequency_count, frequency_response, ResponseError, DEFAULT_MAX_PERIODS,
};

#[derive(clap::Args)]
pub struct Args {
    /// Change a scene key (`section.key=value`, units allowed: `field.magnitude=9 mT`,
    /// `solver.periods=2`); repeatable, applied in order.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Scene file (TOML) with `[field] kind = "oscillating"`.
    pub scene: PathBuf,
    /// Drive frequencies: a list "50,70,90" (Hz, or with units "50 Hz,0.1 kHz") or a range
    /// "LOW:HIGH:COUNT" (evenly spaced, Hz); at most 10000 frequencies.
    #[arg(long, allow_hyphen_values = true)]
    pub frequencies: String,
    /// Most field periods per frequency (default 200, at least 3). Each frequency runs until its
    /// motion is periodic (the test of `magsheet run`); one that reaches this cap first is
    /// reported as not periodic. The scene's `[solver] periods` is not used.
    #[arg(long, allow_hyphen_values = true)]
    pub periods: Option<usize>,
    /// Runs at a time (default and 0: one per core; at most 4 per core, more is refused).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Write the amplitude and phase against frequency as a PNG and, beside it, its SVG twin
    /// (`F.png` and `F.svg`, as every figure of magsheet).
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// Write the response (one row per frequency, the fit and the peak) to this HDF5 result
    /// file (`run_kind = "response"`).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Overwrite existing --png (and SVG) and -o files.
    #[arg(long)]
    pub force: bool,
    /// Print machine-readable JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Parses "a,b,c" (each a frequency, units allowed) or "low:high:count".
pub fn parse_frequencies(text: &str) -> Result<Vec<f64>, String> {
    use magsheet::scene::{parse_quantity, Dimension};
    let bad = |why: String| format!("--frequencies {text:?}: {why}");
    let value = |s: &str| -> Result<f64, String> {
        let s = s.trim();
        let v = parse_quantity(s, Dimension::Frequency).map_err(|e| bad(e.to_string()))?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(bad(format!("{s} is not a positive frequency")))
        }
    };
    if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            return Err(bad("a range is LOW:HIGH:COUNT".into()));
        }
        let (lo, hi) = (value(parts[0])?, value(parts[1])?);
        let n: usize = parts[2]
            .trim()
            .parse()
            .map_err(|_| bad(format!("COUNT {:?} is not a whole number", parts[2])))?;
        if n < 2 || hi <= lo {
            return Err(bad("a range needs LOW < HIGH and COUNT >= 2".into()));
        }
        check_frequency_count(n).map_err(bad)?;
        Ok((0..n)
            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
            .collect())
    } else {
        check_frequency_count(text.split(',').count()).map_err(bad)?;
        let f: Vec<f64> = text.split(',').map(value).collect::<Result<_, _>>()?;
        if f.is_empty() {
            return Err(bad("no frequency given".into()));
        }
        Ok(f)
    }
}

pub fn run(args: Args) -> CliResult {
    interrupt::install();
    let scene = super::load_scene(&args.scene, &args.set)?;
    let frequencies = parse_frequencies(&args.frequencies)?;
    if let Some(png) = &args.png {
        let svg = svg_path(png);
        magsheet::io::output_file::check_new_files([png.as_path(), svg.as_path()], args.force)?;
    }
    if let Some(o) = &args.output {
        ResultWriter::check_target(o, args.force)?;
    }
    let periods = args.periods.unwrap_or(DEFAULT_MAX_PERIODS);
    let jobs = magsheet::limits::worker_threads("--jobs", args.jobs.unwrap_or(0))?;
    eprintln!(
        "response: {} frequencies, each to its periodic state (at most {periods} periods), {jobs} at a time",
        frequencies.len()
    );
    let response = frequency_response(&scene, &frequencies, periods, jobs, &interrupt::requested)
        .map_err(with_advice)?;
    for w in &response.warnings {
        eprintln!("warning: {w}");
    }
    if let Some(o) = &args.output {
        let written = response.write_hdf5(o, &scene, args.force, process_command_line())?;
        eprintln!("response written to {}", written.display());
    }
    if let Some(png) = &args.png {
        plot_response(png, &scene.name(), &response)?;
        eprintln!(
            "figure written to {} and {}",
            png.display(),
            svg_path(png).display()
        );
    }
    let p = &response.points;
    if args.json {
        let out = response.to_json(&scene);
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!("scene: {}", scene.origin);
        print_table(p);
        print_resonance(&response);
    }
    Ok(())
}

/// The fitted oscillator and the two readings of the amplitude peak, each said what it is.
fn print_resonance(response: &Response) {
    match response.resonance {
        Some(r) => {
            println!(
                "natural frequency  f0 = {:.4} Hz, Q = {:.3} (undamped frequency of the damped \
                 oscillator fitted to the amplitudes, rms log residual {:.1e})",
                r.frequency, r.quality_factor, r.rms_log_residual
            );
            match r.peak_frequency() {
                Some(fp) => println!(
                    "fitted peak        {fp:.4} Hz (maximum of the fitted curve, f0 sqrt(1 - 1/(2 Q^2)))"
                ),
                None => println!("fitted peak        none (Q <= 1/sqrt(2))"),
            }
        }
        None => println!("resonance          not fitted (needs at least 4 frequencies)"),
    }
    match response.peak {
        Some(fp) => println!(
            "amplitude peak     {fp:.4} Hz (largest tip amplitude: parabola in ln A through the \
             largest sample and its neighbours)"
        ),
        None => println!("amplitude peak     not inside the frequencies run"),
    }
}

/// Per frequency: amplitude, phase, periods run (`*`: not periodic) and wall time.
fn print_table(p: &[ResponsePoint]) {
    println!(
        "{:>12}  {:>14}  {:>11}  {:>8}  {:>10}",
        "f (Hz)", "tip amp (µm)", "phase (deg)", "periods", "wall (s)"
    );
    for q in p {
        println!(
            "{:>12.4}  {:>14.6}  {:>11.2}  {:>7}{}  {:>10.2}",
            q.frequency,
            q.tip.amplitude * 1e6,
            q.tip.phase.to_degrees(),
            q.periods,
            if q.periodic { ' ' } else { '*' },
            q.wall_s
        );
    }
    if p.iter().any(|q| !q.periodic) {
        println!("(* not periodic within the cap: see the warnings)");
    }
}

/// Amplitude and phase against frequency, two panels of one figure (PNG and its SVG twin):
/// the samples, the fitted oscillator's curve and the sampled peak (a vertical guide line).
fn plot_response(path: &std::path::Path, scene_name: &str, r: &Response) -> CliResult {
    let f: Vec<f64> = r.points.iter().map(|p| p.frequency).collect();
    let amp: Vec<f64> = r.points.iter().map(|p| p.tip.amplitude).collect();
    let (amp_scale, amp_unit) = si_scale(max_abs(&amp), "m");
    let mut curves = vec![Curve {
        label: "simulated".into(),
        x: f.clone(),
        y: amp.clone(),
    }];
    let mut notes = Vec::new();
    if let Some(res) = r.resonance {
        let (lo, hi) = f
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), &x| (l.min(x), h.max(x)));
        let x: Vec<f64> = (0..=200)
            .map(|i| lo + (hi - lo) * i as f64 / 200.0)
            .collect();
        let y = x
            .iter()
            .map(|&x| {
                let q = x / res.frequency;
                res.static_amplitude
                    / ((1.0 - q * q).powi(2) + (q / res.quality_factor).powi(2)).sqrt()
            })
            .collect();
        curves.push(Curve {
            label: "oscillator fit".into(),
            x,
            y,
        });
        notes.push(format!(
            "fit: f0 = {:.2} Hz, Q = {:.2}, its peak {}",
            res.frequency,
            res.quality_factor,
            res.peak_frequency()
                .map_or("none".to_string(), |p| format!("{p:.2} Hz"))
        ));
    }
    if let Some(fp) = r.peak {
        let top = amp.iter().copied().fold(0.0, f64::max);
        curves.insert(
            0,
            Curve {
                label: String::new(),
                x: vec![fp, fp],
                y: vec![0.0, top],
            },
        );
        notes.push(format!(
            "grey line: amplitude peak of the samples, {fp:.2} Hz"
        ));
    }
    let grey = RGBColor(150, 150, 150);
    let mut colours = vec![colour(0, 2), colour(1, 2)];
    if r.peak.is_some() {
        colours.insert(0, grey);
    }
    colours.truncate(curves.len());
    let amp_label = format!("tip amplitude ({amp_unit})");
    let amp_title = format!("{scene_name}: frequency response, tip amplitude");
    let phase_title = format!("{scene_name}: tip phase against the field");
    let amplitude = LineChart {
        notes,
        colours: Some(colours),
        scale: (1.0, amp_scale),
        ..LineChart::new(&amp_title, "drive frequency (Hz)", &amp_label)
    };
    let phase = LineChart {
        colours: Some(vec![colour(0, 2)]),
        ..LineChart::new(&phase_title, "drive frequency (Hz)", "tip phase (deg)")
    };
    let phase_curve = Curve {
        label: "simulated".into(),
        x: f,
        y: r.points.iter().map(|p| p.tip.phase.to_degrees()).collect(),
    };
    Ok(draw_stacked(
        path,
        &[(amplitude, curves), (phase, vec![phase_curve])],
    )?)
}

/// A frequency whose run failed carries its hint ([`ResponseError::Run`]'s advice) to the CLI's
/// "hint:" line.
fn with_advice(e: ResponseError) -> Box<dyn std::error::Error> {
    match &e {
        ResponseError::Run {
            advice: Some(hint), ..
        } => {
            let hint = hint.clone();
            Box::new(Hinted {
                error: Box::new(e),
                hint,
            })
        }
        _ => Box::new(e),
    }
}
