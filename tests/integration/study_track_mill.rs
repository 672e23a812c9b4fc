//! The seed's two experiments in simulation: path following (`magsheet track`, Fig. 9) and the
//! two-swimmer mill (`magsheet mill`, Fig. S5). Each check compares against a reference the
//! command does not produce itself: `magsheet run` of the same scene, the closed-form solution
//! of the heading law, the sign of the field's sense.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use magsheet::analysis::track::SpeedTable;
use magsheet::scene::path::PathSpec;
use magsheet::scene::Scene;
use magsheet::study::track::follow;

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn magsheet(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_magsheet"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("magsheet runs")
}

fn json_of(o: &Output) -> serde_json::Value {
    assert!(
        o.status.success(),
        "failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("JSON on stdout")
}

/// The UT scene with its `[path]` section replaced by `path` (TOML lines).
fn ut_scene_with(path: &str) -> String {
    let text = std::fs::read_to_string(repo("scenes/track_ut.toml")).unwrap();
    let head = text.split("[path]").next().unwrap();
    format!("{head}[path]\n{path}\n")
}

const STRAIGHT: &str = r#"waypoints = [["0 mm", "0 mm"], ["-3 mm", "0 mm"]]
workspace = [["-5 mm", "-2 mm"], ["1 mm", "2 mm"]]
camera_rate = "60 Hz"
lookahead = "0.5 mm"
slowdown_distance = "0.2 mm"
min_field = "4 mT"
arrival_radius = "0.05 mm"
max_time = "60 s"
speed_levels = 2"#;

#[test]
#[cfg_attr(debug_assertions, ignore)]
fn straight_segment_moves_at_the_speed_of_magsheet_run() {
    // A straight segment, the field (and its steering part) laid along it from the start: the
    // centroid must advance at |U| of `magsheet run` on the same scene (the [path] section is
    // ignored by run). Tolerance 1e-3 relative: the run is the same dynamics; what is checked
    // is the table, its sign handling (the swimmer swims tail first, U < 0) and the
    // integration of the position, exact for a constant heading up to rounding.
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("straight.toml");
    std::fs::write(&scene, ut_scene_with(STRAIGHT)).unwrap();
    let run = json_of(&magsheet(&["run", "straight.toml", "--json"], dir.path()));
    let u_run = run["swim_speed_m_s"].as_f64().unwrap();
    let tr = json_of(&magsheet(&["track", "straight.toml", "--json"], dir.path()));
    assert_eq!(tr["completed"], true);
    let t: Vec<f64> = serde_json::from_value(tr["time_s"].clone()).unwrap();
    let x: Vec<f64> = serde_json::from_value(tr["x_m"].clone()).unwrap();
    let v: Vec<f64> = serde_json::from_value(tr["speed_m_s"].clone()).unwrap();
    // Readings on the first 2 mm, before the slow-down (B_a = field.magnitude there).
    let k = x.iter().position(|&xi| xi < -2e-3).unwrap();
    let advance = (x[0] - x[k]) / (t[k] - t[0]);
    assert!(
        (advance - u_run.abs()).abs() < 1e-3 * u_run.abs(),
        "{advance} vs {u_run}"
    );
    assert!((v[1] - u_run.abs()).abs() < 1e-3 * u_run.abs());
    let y_max = tr["max_deviation_m"].as_f64().unwrap();
    assert!(y_max < 1e-9, "a straight aligned start deviates {y_max} m");
}

#[test]
#[cfg_attr(debug_assertions, ignore)]
fn heading_step_relaxes_with_the_linearised_time_constant() {
    // Start 0.3 rad off the segment. With a long lookahead (1 m: the cross-track term stays
    // below 1e-3 rad) the controller holds chi fixed, and the heading error must follow the
    // closed form tan(delta/2) = tan(delta0/2) exp(-t/tau) of D psi' = K sin(chi - psi), whose
    // linearisation gives tau = D/K; the decay rate fitted over the small-error tail must be
    // 1/tau within 1 % (the tail's residual nonlinearity, delta < 0.05 rad: about 0.1 %).
    let text = ut_scene_with(&STRAIGHT.replace("lookahead = \"0.5 mm\"", "lookahead = \"1 m\""));
    let scene = Scene::from_toml_str(&text, "step.toml").unwrap();
    let spec = PathSpec::from_scene(&scene).unwrap().unwrap();
    let b = scene.field.magnitude;
    let table = SpeedTable::compute(&scene, &[b], &|| false).unwrap();
    let (u, _) = table.at(b);
    let model = table.heading(b);
    let tau = model.time_constant();
    assert!(tau > 0.0);
    let chi = std::f64::consts::PI + if u < 0.0 { std::f64::consts::PI } else { 0.0 };
    let delta0 = 0.3;
    let track = follow(&spec, &table, b, chi - delta0, true);
    let mut tail = Vec::new();
    for (t, psi) in track.time.iter().zip(&track.heading) {
        let delta = chi - psi;
        assert!(
            (delta - model.error_after(delta0, *t)).abs() < 1e-3,
            "t = {t}: {delta} vs {}",
            model.error_after(delta0, *t)
        );
        if delta < 0.05 && delta > 1e-3 {
            tail.push((*t, delta.ln()));
        }
    }
    assert!(
        tail.len() > 10,
        "the tail of the relaxation was not reached"
    );
    let n = tail.len() as f64;
    let (mt, ml) = (
        tail.iter().map(|p| p.0).sum::<f64>() / n,
        tail.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let slope = tail.iter().map(|p| (p.0 - mt) * (p.1 - ml)).sum::<f64>()
        / tail.iter().map(|p| (p.0 - mt).powi(2)).sum::<f64>();
    assert!(
        (-1.0 / slope - tau).abs() < 0.01 * tau,
        "fitted {} vs D/K {tau}",
        -1.0 / slope
    );
}

#[test]
#[cfg_attr(debug_assertions, ignore)]
fn ut_path_completes_with_its_deviation_reported() {
    let dir = tempfile::tempdir().unwrap();
    let scene = repo("scenes/track_ut.toml");
    let o = magsheet(
        &[
            "track",
            scene.to_str().unwrap(),
            "--json",
            "--png",
            "ut",
            "-o",
            "ut.h5",
        ],
        dir.path(),
    );
    let j = json_of(&o);
    assert_eq!(j["completed"], true);
    let max = j["max_deviation_m"].as_f64().unwrap();
    let mean = j["mean_deviation_m"].as_f64().unwrap();
    // The deviation is reported and bounded: the swimmer stays within the lookahead-scale
    // corridor of the letters (6 mm tall) except at the corners, where it turns with
    // tau = D/K while still moving.
    assert!(
        mean > 0.0 && mean <= max && max < 1.5e-3,
        "mean {mean}, max {max}"
    );
    let segments = j["segment_start_s"].as_array().unwrap().len();
    assert_eq!(segments, 6);
    for f in ["ut_path.png", "ut_speed.png", "ut_deviation.png", "ut.h5"] {
        assert!(dir.path().join(f).is_file(), "{f} missing");
    }
    // Existing outputs are kept without --force.
    let again = magsheet(
        &["track", scene.to_str().unwrap(), "--png", "ut"],
        dir.path(),
    );
    assert!(!again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("ut_path.png"));
}

fn refused(path_section: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.toml"), ut_scene_with(path_section)).unwrap();
    let o = magsheet(&["track", "bad.toml"], dir.path());
    assert!(!o.status.success());
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn a_waypoint_outside_the_workspace_is_refused_naming_it() {
    let e = refused(&STRAIGHT.replace(
        r#"["-3 mm", "0 mm"]]"#,
        r#"["-3 mm", "0 mm"], ["-3 mm", "5 mm"]]"#,
    ));
    assert!(
        e.contains("path.waypoints[2]") && e.contains("outside the workspace"),
        "{e}"
    );
}

#[test]
#[cfg_attr(debug_assertions, ignore)]
fn an_unreachable_path_is_refused_naming_the_key() {
    // 3 mm at the unsteady swimmer's 10 mm/s takes 0.3 s; 0.2 s still holds 12 camera readings.
    let e = refused(&STRAIGHT.replace("max_time = \"60 s\"", "max_time = \"0.2 s\""));
    assert!(
        e.contains("path.waypoints") && e.contains("unreachable within path.max_time"),
        "{e}"
    );
}

#[test]
fn missing_and_unknown_path_keys_are_named() {
    let e = refused(&STRAIGHT.replace("lookahead = \"0.5 mm\"\n", ""));
    assert!(e.contains("path.lookahead"), "{e}");
    let e = refused(&format!("{STRAIGHT}\ngain = 3"));
    assert!(e.contains("path.gain"), "{e}");
}

fn mill_scene(sense: &str, frequencies: &str) -> String {
    let text = std::fs::read_to_string(repo("scenes/mill_figS5.toml")).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        let l = if line.starts_with("sense") {
            format!("sense = \"{sense}\"")
        } else if line.starts_with("frequencies") {
            format!("frequencies = {frequencies}")
        } else {
            line.to_string()
        };
        out.push_str(&l);
        out.push('\n');
    }
    out
}

#[test]
#[cfg_attr(debug_assertions, ignore)]
fn reversing_the_field_sense_reverses_the_mill() {
    // Each sense is its own dynamics run (the swimmer's wave travels the other way); nothing in
    // the model imposes the antisymmetry, so the sign change is a result of the dynamics.
    let dir = tempfile::tempdir().unwrap();
    let mut omega = Vec::new();
    for sense in ["ccw", "cw"] {
        let name = format!("mill_{sense}.toml");
        std::fs::write(dir.path().join(&name), mill_scene(sense, r#"["20 Hz"]"#)).unwrap();
        let j = json_of(&magsheet(&["mill", &name, "--json"], dir.path()));
        assert_eq!(j["frequencies_Hz"][0].as_f64(), Some(20.0));
        omega.push(j["angular_velocity_rad_s"][0].as_f64().unwrap());
    }
    assert!(
        omega[0] != 0.0 && omega[0].signum() == -omega[1].signum(),
        "{omega:?}"
    );
}

#[test]
fn mill_keys_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    let text = mill_scene("ccw", r#"["20 Hz"]"#).replace(
        "arms = [\"24 mm\", \"-24 mm\"]",
        "arms = [\"30 mm\", \"-24 mm\"]",
    );
    std::fs::write(dir.path().join("m.toml"), text).unwrap();
    let o = magsheet(&["mill", "m.toml"], dir.path());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("mill.arms[0]"), "{e}");
}

#[test]
#[cfg_attr(debug_assertions, ignore)]
fn each_mill_run_ends_once_periodic_with_the_thrust_of_a_longer_run() {
    // The shipped swimmer (the water's inertia) rings down from its massless start: with a cap
    // of 10 periods the mill's run at 20 Hz ends at the first period whose every frame repeats
    // the one before (measured: period 6), and its thrust is that of `magsheet run` over as
    // many periods (the same run: measured identical, asked to 1e-12), and within 1e-3 of the
    // 10-period run's (measured 3.2e-4: what is left of the transient once the shape repeats
    // to 1e-3).
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.toml"), mill_scene("ccw", r#"["20 Hz"]"#)).unwrap();
    let cap = ["--set", "solver.periods=10"];
    let j = json_of(&magsheet(
        &[&["mill", "m.toml", "--json"][..], &cap].concat(),
        dir.path(),
    ));
    let periods = j["periods"][0].as_u64().unwrap();
    assert!((3..10).contains(&periods), "ran {periods} periods");
    let thrust = j["thrust_N"][0].as_f64().unwrap();
    let run = |periods: &str| {
        let set = format!("solver.periods={periods}");
        let args = [
            "run",
            "m.toml",
            "--json",
            "-q",
            "--set",
            "field.frequency=20 Hz",
            "--set",
            &set,
        ];
        json_of(&magsheet(&args, dir.path()))["thrust_N"][0]
            .as_f64()
            .unwrap()
    };
    let same = run(&periods.to_string());
    eprintln!("mill: {periods} periods, thrust {thrust:e} N; run: {same:e} N");
    assert!((thrust / same - 1.0).abs() < 1e-12, "{thrust} vs {same}");
    let long = run("10");
    eprintln!("10-period run: {long:e} N");
    assert!((thrust / long - 1.0).abs() < 1e-3, "{thrust} vs {long}");
}
