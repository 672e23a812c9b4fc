//! Closed-loop path following of a floating sheet (seed 3.1.6, Fig. 9): a planar model of the
//! swimmer in the water plane, driven by a proportional controller that reads the swimmer's
//! position at the camera rate and lays the field along a commanded direction.
//!
//! State: the centroid (X, Y) in the water plane and the heading psi of the sheet's axis.
//! Between two camera readings the controller holds the actuation amplitude B_a and the
//! direction chi of the field's vertical plane (steering field B_s along chi, rotating field in
//! the vertical plane through chi; [`crate::physics::yaw`]). The motion is
//!
//! ```text
//!     D dpsi/dt = K(B_a) sin(chi - psi)                 (heading law, physics::yaw)
//!     d(X, Y)/dt = U(B_a) (cos psi, sin psi)            (swimming along the axis)
//! ```
//!
//! with U the period-mean swim speed along the axis (signed: negative swims towards s = 0) and K
//! the steering stiffness <m_x B_x> of the periodic shape, both from real dynamics runs of the
//! scene (`PreparedRun`, the rod dynamics of `magsheet run`) at `path.speed_levels` actuation
//! amplitudes from `path.min_field` to `field.magnitude` at the scene's frequency and steering
//! field: the table [`SpeedTable`], computed once per command (a few tenths of a second a run at
//! the scene's resolution) and interpolated linearly in B_a. D = xi_n L^3 / 12 from the scene's
//! RFT coefficients (half-space on water), whatever fluid model the rod dynamics uses.
//!
//! Validity. The period-mean law assumes the heading changes little within a field period,
//! tau = D/K >> T. For the seed's swimmer it does not: K is dominated by the rotating field's
//! part |B_a| <m_x cos a> (the sheet's moment turns with the field, so the rotating field alone
//! pulls the sheet's plane into its own plane), and tau is about 1 ms against T = 25 ms. The
//! model then says only that the heading locks onto the field's plane within about one field
//! period; the path is shaped by the controller (camera rate, lookahead, speed), not by the
//! turning. The sub-period wobble of the heading is not resolved.
//!
//! Controller (proportional, at `path.camera_rate`): on the current segment from W_i to W_i+1
//! (unit direction u, left normal n), with the reading p (plus Gaussian noise of standard
//! deviation `path.noise` when given),
//!
//! ```text
//!     e = (p - W_i) . n                                   (signed deviation)
//!     d = atan2(u) - atan(e / lookahead)                  (desired travel direction)
//!     chi = d (+ pi when U < 0: the sheet then swims tail first)
//!     B_a = clamp(field.magnitude * remaining / slowdown_distance, min_field, field.magnitude)
//! ```
//!
//! (remaining = distance left along the segment). The segment ends when the reading is within
//! `arrival_radius` of W_i+1 or past it along u; the path is complete at the last waypoint. The
//! deviation reported is the distance of the true centroid from the nearest point of the path.
//! The equations are integrated with classical Runge-Kutta, at least 8 steps a camera interval
//! and at least 40 a heading time constant.
use crate::analysis::track::{SpeedPoint, SpeedTable, Track};
use crate::limits::LimitError;
use crate::physics::ode_step::rk4_step;
use crate::physics::yaw::{net_moment_x, rft_yaw_drag, steering_stiffness, HeadingModel};
use crate::run::scene_run::{OutputRequest, PreparedRun, SceneRunError};
use crate::scene::path::PathSpec;
use crate::scene::{BoundaryKind, Scene, SceneError};

/// Why path following could not be simulated.
#[derive(thiserror::Error, Debug)]
pub enum TrackError {
    #[error(transparent)]
    Run(#[from] SceneRunError),
    #[error("{file}: {message}")]
    Model { file: String, message: String },
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Limits(#[from] Box<LimitError>),
    #[error(
        "{file}: no [path] section: `magsheet track` follows the waypoints of [path] (see README, \
         \"Path following\")"
    )]
    NoPath { file: String },
    #[error("{file}: key `boundary.kind`: path following needs a free swimmer (kind = \"free\")")]
    NotFree { file: String },
}

impl TrackError {
    /// Whether the scene itself is at fault (no `[path]`, not free, a bad key, over a limit),
    /// before any run.
    pub fn is_scene_error(&self) -> bool {
        matches!(
            self,
            TrackError::Scene(_)
                | TrackError::Limits(_)
                | TrackError::NoPath { .. }
                | TrackError::NotFree { .. }
        )
    }
}

impl SpeedTable {
    /// Runs the scene's dynamics at each amplitude of `fields` (T), in order.
    /// `interrupted` is polled by each run (true: the run stops with an error).
    pub fn compute(
        scene: &Scene,
        fields: &[f64],
        interrupted: &dyn Fn() -> bool,
    ) -> Result<SpeedTable, TrackError> {
        let mut points = Vec::new();
        let mut drag = f64::NAN;
        for &b in fields {
            let mut sc = scene.clone();
            sc.field.magnitude = b;
            let mut prepared = PreparedRun::new(&sc, None)?;
            prepared.setup.progress = false;
            let run = prepared.execute(&OutputRequest::default(), interrupted)?;
            let setup = &prepared.setup;
            drag = rft_yaw_drag(setup.effective_drag().xi_n, setup.sheet.length);
            let couple = setup.sheet.magnetic_couple();
            let fpp = setup.frames_per_period;
            let frames = &run.run.frames;
            let last = &frames[frames.len() - 1 - fpp..frames.len() - 1];
            let samples: Vec<(f64, f64)> = last
                .iter()
                .map(|f| (net_moment_x(&couple, &run.run.node_s, &f.theta), f.field[0]))
                .collect();
            points.push(SpeedPoint {
                field: b,
                speed: run.summary.swim.speed_along_axis,
                stiffness: steering_stiffness(&samples).unwrap_or(f64::NAN),
                shape_error: run.summary.swim.shape_error,
                wall_s: run.summary.wall_s,
            });
        }
        Ok(SpeedTable { points, drag })
    }
}

/// The amplitudes of the table: `n` from `min` to `max`, equally spaced.
pub fn table_fields(min: f64, max: f64, n: usize) -> Vec<f64> {
    if n < 2 || max <= min {
        return vec![max];
    }
    (0..n)
        .map(|i| min + (max - min) * i as f64 / (n - 1) as f64)
        .collect()
}

/// SplitMix64 with Box-Muller: reproducible Gaussian reading noise from `path.seed`.
struct Noise {
    state: u64,
}

impl Noise {
    fn uniform(&mut self) -> f64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn gaussian(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}

/// Distance from `p` to the segment from `a` to `b`.
fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = ux * ux + uy * uy;
    let t = (((p[0] - a[0]) * ux + (p[1] - a[1]) * uy) / l2).clamp(0.0, 1.0);
    (p[0] - a[0] - t * ux).hypot(p[1] - a[1] - t * uy)
}

/// Distance from `p` to the nearest point of the polyline `w`.
pub fn path_distance(p: [f64; 2], w: &[[f64; 2]]) -> f64 {
    w.windows(2)
        .map(|s| segment_distance(p, s[0], s[1]))
        .fold(f64::INFINITY, f64::min)
}

/// The field amplitude the controller sets at `remaining` metres before the segment's end.
pub fn commanded_field(spec: &PathSpec, b_max: f64, remaining: f64) -> f64 {
    (b_max * remaining / spec.slowdown_distance).clamp(spec.min_field, b_max)
}

/// Simulates the path following from the first waypoint, heading `psi0` (rad), with the
/// controller of the module doc. The state is recorded at each camera reading, and with
/// `every_step` also after every integration step in between (to resolve a heading relaxation
/// faster than the camera).
pub fn follow(
    spec: &PathSpec,
    table: &SpeedTable,
    b_max: f64,
    psi0: f64,
    every_step: bool,
) -> Track {
    let w = &spec.waypoints;
    let dt_cam = 1.0 / spec.camera_rate;
    let sub = substeps(dt_cam, table);
    let h = dt_cam / sub as f64;
    let mut noise = Noise {
        state: spec.seed ^ 0x5DEE_CE66_D1CE_4E5B,
    };
    let (mut p, mut psi, mut t) = (w[0], psi0, 0.0);
    let mut seg = 0usize;
    let mut out = Track {
        time: Vec::new(),
        x: Vec::new(),
        y: Vec::new(),
        heading: Vec::new(),
        speed: Vec::new(),
        deviation: Vec::new(),
        segment_start: vec![0.0],
        completed: false,
        stopped_because: String::new(),
    };
    loop {
        // Camera reading.
        let read = if spec.noise > 0.0 {
            [
                p[0] + spec.noise * noise.gaussian(),
                p[1] + spec.noise * noise.gaussian(),
            ]
        } else {
            p
        };
        advance_segment(spec, read, &mut seg, &mut out, t);
        let command = Command::at(spec, table, b_max, seg, read);
        out.record(t, p, psi, command.speed.abs(), path_distance(p, w));
        if let Some(reason) = stop_reason(spec, p, t, seg) {
            // A reading off the workspace or at max_time does not complete the path, even when
            // it lies past the last waypoint.
            out.completed = false;
            out.stopped_because = reason;
            break;
        }
        if out.completed {
            break;
        }
        // Hold the commands until the next reading: RK4 on (X, Y, psi).
        let f = |y: &[f64; 3]| -> [f64; 3] {
            [
                command.speed * y[2].cos(),
                command.speed * y[2].sin(),
                command.model.rate(y[2], command.chi),
            ]
        };
        let mut t_step = t;
        for step in 0..sub {
            let y = rk4_step(f, &[p[0], p[1], psi], h);
            (p, psi) = ([y[0], y[1]], y[2]);
            t_step += h;
            // The last step's state is the next reading's.
            if every_step && step + 1 < sub {
                out.record(t_step, p, psi, command.speed.abs(), path_distance(p, w));
            }
        }
        t += dt_cam;
    }
    out
}

/// RK4 steps per camera interval `dt_cam`: at least 8, and 40 per the fastest heading
/// relaxation time D / |K| of the table.
fn substeps(dt_cam: f64, table: &SpeedTable) -> usize {
    let tau_min = table
        .points
        .iter()
        .map(|p| table.drag / p.stiffness.abs())
        .fold(f64::INFINITY, f64::min);
    ((dt_cam * 40.0 / tau_min).ceil() as usize).max(8)
}

/// The unit direction and length of segment `seg` of the path.
fn segment(w: &[[f64; 2]], seg: usize) -> ([f64; 2], [f64; 2], f64) {
    let (a, b) = (w[seg], w[seg + 1]);
    let len = (b[0] - a[0]).hypot(b[1] - a[1]);
    (a, [(b[0] - a[0]) / len, (b[1] - a[1]) / len], len)
}

/// Segment switching on the reading `read`: past a segment's end (or within the arrival radius
/// of it) the next segment starts at time `t`; past the last one the track is completed.
fn advance_segment(spec: &PathSpec, read: [f64; 2], seg: &mut usize, out: &mut Track, t: f64) {
    let w = &spec.waypoints;
    loop {
        let (a, u, len) = segment(w, *seg);
        let b = w[*seg + 1];
        let along = (read[0] - a[0]) * u[0] + (read[1] - a[1]) * u[1];
        let near = (read[0] - b[0]).hypot(read[1] - b[1]) < spec.arrival_radius;
        if !(near || along >= len) {
            return;
        }
        if *seg + 2 == w.len() {
            out.completed = true;
            return;
        }
        *seg += 1;
        out.segment_start.push(t);
    }
}

/// The controller's commands held until the next reading.
struct Command {
    /// Swim speed at the commanded amplitude (signed), m/s.
    speed: f64,
    /// The heading law at that amplitude.
    model: HeadingModel,
    /// The direction the field is laid along, rad.
    chi: f64,
}

impl Command {
    /// The commands for the reading `read` on segment `seg`: the amplitude from the distance
    /// left ([`commanded_field`]), the heading from the segment direction and the deviation
    /// (chi = direction - atan(deviation / lookahead), turned by pi for a backward swimmer).
    fn at(spec: &PathSpec, table: &SpeedTable, b_max: f64, seg: usize, read: [f64; 2]) -> Command {
        let (a, u, len) = segment(&spec.waypoints, seg);
        let along = (read[0] - a[0]) * u[0] + (read[1] - a[1]) * u[1];
        let e = -(read[0] - a[0]) * u[1] + (read[1] - a[1]) * u[0];
        let ba = commanded_field(spec, b_max, len - along);
        let (speed, _) = table.at(ba);
        let model = table.heading(ba);
        let d = u[1].atan2(u[0]) - (e / spec.lookahead).atan();
        let chi = if speed < 0.0 {
            d + std::f64::consts::PI
        } else {
            d
        };
        Command { speed, model, chi }
    }
}

/// Why the simulation stops at position `p` and time `t` on segment `seg` (out of the
/// workspace, or out of time); None to go on.
fn stop_reason(spec: &PathSpec, p: [f64; 2], t: f64, seg: usize) -> Option<String> {
    let inside = (0..2).all(|k| p[k] >= spec.workspace[0][k] && p[k] <= spec.workspace[1][k]);
    if !inside {
        return Some(format!(
            "the swimmer left the workspace at t = {t:.2} s (x = {:.3} mm, y = {:.3} mm)",
            p[0] * 1e3,
            p[1] * 1e3
        ));
    }
    (t >= spec.max_time).then(|| {
        format!(
            "path.max_time = {} s reached on segment {} of {}",
            spec.max_time,
            seg + 1,
            spec.waypoints.len() - 1
        )
    })
}

/// Checks that the model can follow the path: a stable heading (K > 0 at every amplitude) and
/// time enough at the largest speed. `file` names the scene in the message.
pub fn check_reachable(spec: &PathSpec, table: &SpeedTable, file: &str) -> Result<(), TrackError> {
    let model = |message: String| TrackError::Model {
        file: file.into(),
        message,
    };
    if let Some(p) = table
        .points
        .iter()
        .find(|p| p.stiffness.is_nan() || p.stiffness <= 0.0)
    {
        return Err(model(format!(
            "key `field.steering`: at B_a = {} T the steering stiffness <m_x B_x> is {:.3e} N m \
             (not positive): the field laid along the commanded direction turns the sheet away \
             from it; reverse the sign of field.steering",
            p.field, p.stiffness
        )));
    }
    let u_max = table
        .points
        .iter()
        .map(|p| p.speed.abs())
        .fold(0.0, f64::max);
    let need = spec.length() / u_max;
    if need.is_nan() || need > spec.max_time {
        return Err(model(format!(
            "key `path.waypoints`: unreachable within path.max_time = {} s: the path is {:.3} mm \
             long and the fastest speed (B_a = field.magnitude) is {:.4} mm/s, so it needs at \
             least {need:.1} s",
            spec.max_time,
            spec.length() * 1e3,
            u_max * 1e3
        )));
    }
    Ok(())
}
/// The `[path]` of a scene that can follow it: a free swimmer within the memory limits
/// ([`crate::limits::check_scene`]).
pub fn path_of(scene: &Scene) -> Result<PathSpec, TrackError> {
    let file = || scene.origin.clone();
    let spec = PathSpec::from_scene(scene)?.ok_or_else(|| TrackError::NoPath { file: file() })?;
    if scene.boundary.kind != BoundaryKind::Free {
        return Err(TrackError::NotFree { file: file() });
    }
    crate::limits::check_scene(scene)?;
    Ok(spec)
}

/// A path-following study of a scene (`magsheet track`): its `[path]`, the speed table, the
/// followed track and the heading's time constant D / K at the scene's field.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackStudy {
    pub spec: PathSpec,
    pub table: SpeedTable,
    pub track: Track,
    /// s.
    pub time_constant: f64,
}

/// The amplitudes of the speed table of `spec` for `scene` (its dynamics runs, in order).
pub fn speed_table_fields(scene: &Scene, spec: &PathSpec) -> Vec<f64> {
    table_fields(spec.min_field, scene.field.magnitude, spec.speed_levels)
}

/// Runs the speed table of `scene` ([`speed_table_fields`]), checks that the path can be
/// followed ([`check_reachable`]) and follows it from the first waypoint, heading along the first
/// segment (reversed for a sheet that swims backwards), recording at the camera readings.
pub fn track_scene(
    scene: &Scene,
    spec: PathSpec,
    interrupted: &dyn Fn() -> bool,
) -> Result<TrackStudy, TrackError> {
    let table = SpeedTable::compute(scene, &speed_table_fields(scene, &spec), interrupted)?;
    check_reachable(&spec, &table, &scene.origin)?;
    let (u_max, _) = table.at(scene.field.magnitude);
    let w = &spec.waypoints;
    let mut psi0 = (w[1][1] - w[0][1]).atan2(w[1][0] - w[0][0]);
    if u_max < 0.0 {
        psi0 += std::f64::consts::PI;
    }
    let track = follow(&spec, &table, scene.field.magnitude, psi0, false);
    let time_constant = table.heading(scene.field.magnitude).time_constant();
    Ok(TrackStudy {
        spec,
        table,
        track,
        time_constant,
    })
}

impl TrackStudy {
    /// When the last waypoint was reached, s (None: the path was not completed).
    pub fn time_to_complete(&self) -> Option<f64> {
        let t = &self.track;
        t.completed.then(|| *t.time.last().unwrap_or(&0.0))
    }

    /// The `--json` object of `magsheet track` (and what the Python package's `magsheet.track`
    /// returns).
    pub fn to_json(&self) -> serde_json::Value {
        let (track, table) = (&self.track, &self.table);
        let rows: Vec<_> = table
            .points
            .iter()
            .map(|p| {
                serde_json::json!({"field_T": p.field, "speed_m_s": p.speed,
                   "stiffness_N_m": p.stiffness, "shape_error": p.shape_error,
                   "wall_s": p.wall_s})
            })
            .collect();
        serde_json::json!({
            "time_s": track.time,
            "x_m": track.x,
            "y_m": track.y,
            "heading_rad": track.heading,
            "speed_m_s": track.speed,
            "max_deviation_m": track.max_deviation(),
            "mean_deviation_m": track.mean_deviation(),
            "completed": track.completed,
            "deviation_m": track.deviation,
            "segment_start_s": track.segment_start,
            "time_to_complete_s": self.time_to_complete(),
            "stopped_because": track.stopped_because,
            "time_constant_s": self.time_constant,
            "speed_table": {"yaw_drag_N_m_s": table.drag, "rows": rows},
        })
    }
}
