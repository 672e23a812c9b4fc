//! Sweeps: a point's result equals a run of the same scene written by hand (the dotted-key
//! override is the only difference), a failing point is recorded while the others finish,
//! shards merged equal the whole sweep, and merging checks the sweep identity and overlaps.
use std::path::PathBuf;

use magsheet::assemble::dynamics_setup::setup_from_scene;
use magsheet::results::sweep::{merge, SweepDefinition, SweepResult, SweepResultError};
use magsheet::run::summary::summarize_run;
use magsheet::scene::sweep_spec::{Shard, SweepSpec};
use magsheet::scene::Scene;
use magsheet::study::sweep_run::run_points;

/// The built-in default scene (floating Table 1 sheet, 9 mT, 40 Hz, RFT), 16 elements, 3 periods.
fn base() -> String {
    format!(
        "{}\n[solver]\nelements = 16\nperiods = 3\nframes_per_period = 10\n",
        crate::massless_default()
    )
}

fn spec(dir: &std::path::Path, grid: &str) -> SweepSpec {
    std::fs::write(dir.join("base.toml"), base()).unwrap();
    let text = format!("scene = \"base.toml\"\n[grid]\n{grid}");
    std::fs::write(dir.join("sweep.toml"), &text).unwrap();
    SweepSpec::from_file(&dir.join("sweep.toml")).unwrap()
}

fn run(spec: &SweepSpec, shard: Option<Shard>) -> SweepResult {
    let runs: Vec<_> = spec
        .points(shard)
        .into_iter()
        .map(|p| {
            let s = spec.scene(&p).unwrap();
            (p, s)
        })
        .collect();
    SweepResult {
        definition: SweepDefinition::new(spec, shard),
        points: run_points(&runs, 2, false, &|| false, &mut |_| Ok(())).unwrap(),
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn a_point_equals_the_hand_written_scene_and_failures_are_recorded() {
    let dir = tempfile::tempdir().unwrap();
    let s = spec(
        dir.path(),
        "\"field.frequency\" = [\"20 Hz\", 60]\n\"fluid.model\" = [\"rft\", \"none\"]\n",
    );
    let r = run(&s, None);
    assert_eq!(r.points.len(), 4);
    // Points: (20 Hz, rft), (20 Hz, none), (60, rft), (60, none) — "fluid.model" varies fastest.
    for p in &r.points {
        let none = p.values["fluid.model"] == "none";
        assert_eq!(p.error.is_some(), none, "point {p:?}");
        assert_eq!(p.swim_speed_m_s.is_some(), !none);
        if none {
            assert!(p.error.as_ref().unwrap().contains("model"), "{:?}", p.error);
        }
    }
    // Reference: the scene with the frequency written in by hand, run as `magsheet run` does.
    let text = base().replace("\"40 Hz\"", "\"60 Hz\"");
    let scene = Scene::from_toml_str(&text, "hand.toml").unwrap();
    let (mut setup, _) = setup_from_scene(&scene).unwrap();
    setup.progress = false;
    let run = setup.run(&|| false, &mut |_| Ok(())).unwrap();
    let reference = summarize_run(&setup, &run).unwrap().swim.speed_along_axis;
    // Same equations, same solver settings: the same numbers to round-off.
    let got = r.points[2].swim_speed_m_s.unwrap();
    assert!(
        (got - reference).abs() <= 1e-12 * reference.abs(),
        "{got} vs {reference}"
    );
    assert_eq!(r.points[2].frequency_hz, Some(60.0));
}

#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn shards_merge_into_the_whole_sweep_and_merging_checks_identity() {
    let dir = tempfile::tempdir().unwrap();
    let s = spec(
        dir.path(),
        "\"field.frequency\" = [\"20 Hz\", \"40 Hz\", \"80 Hz\"]\n",
    );
    let whole = run(&s, None);
    let shards: Vec<(PathBuf, SweepResult)> = (1..=2)
        .map(|i| {
            let sh = Shard { index: i, count: 2 };
            (PathBuf::from(format!("s{i}.h5")), run(&s, Some(sh)))
        })
        .collect();
    assert_eq!(shards[0].1.points.len(), 2);
    assert_eq!(shards[1].1.points.len(), 1);
    // Through HDF5 and back.
    let paths: Vec<(PathBuf, SweepResult)> = shards
        .iter()
        .map(|(name, r)| {
            let p = dir.path().join(name);
            r.write_hdf5(
                &p,
                false,
                &base(),
                &serde_json::Value::Null,
                "test".into(),
                None,
            )
            .unwrap();
            (p.clone(), SweepResult::read_hdf5(&p).unwrap())
        })
        .collect();
    assert_eq!(paths[0].1, shards[0].1);
    let merged = merge(&paths).unwrap();
    assert!(merged.missing().is_empty());
    assert_eq!(merged.points.len(), 3);
    for (a, b) in merged.points.iter().zip(&whole.points) {
        assert_eq!(a.index, b.index);
        assert_eq!(a.swim_speed_m_s, b.swim_speed_m_s);
    }
    // The same shard twice overlaps; a shard of another sweep is refused.
    let twice = [paths[0].clone(), paths[0].clone()];
    assert!(matches!(
        merge(&twice),
        Err(SweepResultError::Overlap { index: 0, .. })
    ));
    let other_dir = tempfile::tempdir().unwrap();
    let other = spec(other_dir.path(), "\"field.frequency\" = [\"20 Hz\"]\n");
    let mut foreign = paths[1].1.clone();
    foreign.definition = SweepDefinition::new(&other, None);
    assert!(matches!(
        merge(&[paths[0].clone(), (PathBuf::from("x.h5"), foreign)]),
        Err(SweepResultError::OtherSweep { .. })
    ));
    // The CSV has a header and one row per point.
    let csv = dir.path().join("m.csv");
    merged.write_csv(&csv).unwrap();
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 4);
}

#[test]
fn bad_sweep_files_fail_before_any_run_with_named_errors() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("base.toml"), base()).unwrap();
    let cases = [
        ("scene = \"base.toml\"\n[grid]\n", None, "[grid] is empty"),
        (
            "scene = \"base.toml\"\n[grid]\n\"field.frequncy\" = [\"1 Hz\"]\n",
            None,
            "unknown key `field.frequncy`",
        ),
        (
            "scene = \"base.toml\"\n[grid]\n\"field.frequency\" = [\"1 Hz\"]\n",
            Some("0/2"),
            "bad shard `0/2`",
        ),
        (
            "scene = \"missing.toml\"\n[grid]\n\"field.frequency\" = [\"1 Hz\"]\n",
            None,
            "missing.toml",
        ),
    ];
    for (text, shard, expected) in cases {
        let sweep = dir.path().join("s.toml");
        std::fs::write(&sweep, text).unwrap();
        let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_magsheet"));
        cmd.current_dir(dir.path()).arg("sweep").arg(&sweep);
        if let Some(s) = shard {
            cmd.arg("--shard").arg(s);
        }
        let o = cmd.output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{text}: must fail");
        assert!(stderr.contains(expected), "{text}: {stderr}");
        assert!(!dir.path().join("s.h5").exists(), "nothing written");
    }
}

/// `jobs` beyond the bound of `magsheet::limits::worker_threads` is refused before a thread is
/// started (the Python `sweep(jobs=10**9)` started threads until the machine ran out), with no
/// point run; 0 still means one thread per core.
#[test]
fn absurd_worker_counts_are_refused_before_any_thread() {
    let dir = tempfile::tempdir().unwrap();
    let spec = spec(dir.path(), "\"field.frequency\" = [\"40 Hz\"]\n");
    let runs: Vec<_> = spec
        .points(None)
        .into_iter()
        .map(|p| {
            let s = spec.scene(&p).unwrap();
            (p, s)
        })
        .collect();
    let err = run_points(&runs, 1_000_000_000, false, &|| false, &mut |_| Ok(())).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("jobs 1000000000 is more than 4 worker threads per core"),
        "{err}"
    );
    let done = run_points(&runs, 0, false, &|| false, &mut |_| Ok(())).unwrap();
    assert_eq!(done.len(), 1);
}
