//! The frequency-response result file (`run_kind = "response"`, `magsheet response -o`, layout
//! in `docs/hdf5.md`): per frequency (`/analysis/response/...`) the drive frequency, tip
//! amplitude and phase, periodicity and cost; `/analysis/summary` the `--json` object
//! ([`Response::to_json`]). The response itself is [`Response`]
//! ([`crate::study::response`] computes it).
use std::path::{Path, PathBuf};

use super::create_scene_result;
use crate::analysis::response::{Response, ResponsePoint};
use crate::io::hdf5::{OutputError, RunKind};
use crate::scene::Scene;

impl Response {
    /// Writes the response of `scene` as a result file (`.partial` and locked until finished,
    /// `command_line` in `/provenance`); returns the final path.
    pub fn write_hdf5(
        &self,
        path: &Path,
        scene: &Scene,
        force: bool,
        command_line: String,
    ) -> Result<PathBuf, OutputError> {
        let mut w = create_scene_result(path, RunKind::Response, scene, force, command_line)?;
        let col =
            |f: &dyn Fn(&ResponsePoint) -> f64| -> Vec<f64> { self.points.iter().map(f).collect() };
        let group = "analysis/response";
        w.write_series(group, "frequency", &col(&|q| q.frequency), "Hz")?;
        w.write_series(group, "tip_amplitude", &col(&|q| q.tip.amplitude), "m")?;
        w.write_series(group, "tip_phase", &col(&|q| q.tip.phase), "rad")?;
        w.write_series(
            group,
            "periodic",
            &col(&|q| f64::from(u8::from(q.periodic))),
            "1",
        )?;
        w.write_series(group, "periods", &col(&|q| q.periods as f64), "1")?;
        let repeat = col(&|q| q.periodicity.shape_error);
        w.write_series(group, "shape_repeat_error", &repeat, "1")?;
        w.write_series(group, "steps", &col(&|q| q.steps as f64), "1")?;
        w.write_series(group, "wall_time", &col(&|q| q.wall_s), "s")?;
        w.write_json("analysis", "summary", &self.to_json(scene))?;
        w.finish()
    }

    /// The `--json` object of `magsheet response` (also `/analysis/summary` of its `-o` file,
    /// and what the Python package's `magsheet.response` returns).
    pub fn to_json(&self, scene: &Scene) -> serde_json::Value {
        let response = self;
        let p = &response.points;
        serde_json::json!({
            "scene": scene.origin,
            "frequencies_Hz": p.iter().map(|p| p.frequency).collect::<Vec<_>>(),
            "tip_amplitude_m": p.iter().map(|p| p.tip.amplitude).collect::<Vec<_>>(),
            "tip_phase_rad": p.iter().map(|p| p.tip.phase).collect::<Vec<_>>(),
            "periodic": p.iter().map(|p| p.periodic).collect::<Vec<_>>(),
            "periods": p.iter().map(|p| p.periods).collect::<Vec<_>>(),
            "shape_repeat_error": p.iter().map(|p| p.periodicity.shape_error).collect::<Vec<_>>(),
            "wall_s": p.iter().map(|p| p.wall_s).collect::<Vec<_>>(),
            "steps": p.iter().map(|p| p.steps).collect::<Vec<_>>(),
            "resonance_Hz": response.resonance.map(|r| r.frequency),
            "quality_factor": response.resonance.map(|r| r.quality_factor),
            "peak_Hz": response.peak,
            "fit_peak_Hz": response.resonance.and_then(|r| r.peak_frequency()),
            "resonance_Hz_stderr": response.resonance.map(|r| r.frequency_stderr),
            "quality_factor_stderr": response.resonance.map(|r| r.quality_factor_stderr),
            "fit_rms_log_residual": response.resonance.map(|r| r.rms_log_residual),
            "meaning": {
                "resonance_Hz": "f0: natural (undamped) frequency of the damped oscillator fitted to the tip amplitudes",
                "quality_factor": "Q of that oscillator",
                "resonance_Hz_stderr": "standard error of f0 from the fit's covariance (J^T J)^-1 s^2",
                "quality_factor_stderr": "standard error of Q, likewise",
                "peak_Hz": "frequency of the largest tip amplitude: vertex of the parabola in ln(amplitude) through the largest sample and its two neighbours in frequency; null when the largest sample is at an end of the sweep",
                "fit_peak_Hz": "maximum of the fitted oscillator's curve, f0 sqrt(1 - 1/(2 Q^2)); null when Q <= 1/sqrt(2); differs from peak_Hz where the load's frequency dependence bends the curve",
                "periodic": "whether the run reached the periodic state (the periodicity test of `magsheet run` at every frame of the last period) before the cap",
                "shape_repeat_error": "the test's shape measure over the last period (periodic below 1e-3)",
            },
            "warnings": response.warnings,
        })
    }
}
