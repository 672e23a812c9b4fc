//! What the command line says, and where: results on stdout, warnings and file notes on stderr;
//! errors once, in words, blamed on what caused them (a `--set` argument, a sweep file's scene
//! key); the figures' titles and units; a vacuum without the liquid's warnings; figures that are
//! not overwritten without `--force`.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn scene(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name)
}

fn magsheet(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_magsheet"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The Fig. 10 sheet for one period at 16 elements (a fraction of a second).
fn short_run(dir: &Path, extra: &[&str]) -> Output {
    let s = scene("run_submerged_fig10.toml");
    let mut args = vec![
        "run",
        s.to_str().unwrap(),
        "--set",
        "solver.periods=1",
        "--set",
        "solver.elements=16",
        "-o",
        "run.h5",
        "--force",
    ];
    args.extend_from_slice(extra);
    magsheet(dir, &args)
}

#[test]
fn run_keeps_warnings_and_file_notes_off_stdout_and_a_vacuum_gets_no_liquid_warnings() {
    let dir = tempfile::tempdir().unwrap();
    // In water at 40 Hz the massless RFT run is outside Stokes flow (omega L^2 / nu = 1.2e3):
    // warned (the scene ships with the unsteady fluid, which carries the water's inertia).
    let water = short_run(dir.path(), &["--set", "fluid.model=rft"]);
    assert!(water.status.success(), "{}", text(&water.stderr));
    let (out, err) = (text(&water.stdout), text(&water.stderr));
    assert!(out.contains("swim velocity"), "{out}");
    assert!(
        !out.contains("warning") && !out.contains("written"),
        "{out}"
    );
    assert!(err.contains("warning: outside Stokes flow"), "{err}");
    assert!(err.contains("frames written to run.h5"), "{err}");
    // The same sheet in a vacuum (rod inertia on): no liquid, so neither the RFT range warning
    // (its drag is zero by construction) nor the Stokes-flow one.
    let vacuum = short_run(
        dir.path(),
        &[
            "--set",
            "fluid.model=none",
            "--set",
            "solver.inertia=true",
            "--set",
            "sheet.density=1100 kg/m^3",
        ],
    );
    let err = text(&vacuum.stderr);
    assert!(vacuum.status.success(), "{err}");
    assert!(text(&vacuum.stdout).contains("fluid model \"none\""));
    assert!(
        !err.contains("RFT drag") && !err.contains("Stokes flow"),
        "{err}"
    );
}

#[test]
fn a_set_typo_is_the_set_arguments_fault_on_every_scene_command() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("run", "run_submerged_fig10.toml"),
        ("track", "track_ut.toml"),
        ("mill", "mill_figS5.toml"),
        ("convergence", "run_submerged_fig10.toml"),
    ];
    for (command, file) in cases {
        let s = scene(file);
        let o = magsheet(
            dir.path(),
            &[command, s.to_str().unwrap(), "--set", "solver.periodz=2"],
        );
        let err = text(&o.stderr);
        assert!(!o.status.success(), "{command}: {err}");
        assert!(
            err.starts_with(
                "error: --set solver.periodz=2: unknown key `solver.periodz`; did you mean \
                 `solver.periods`?"
            ),
            "{command}: {err}"
        );
        assert!(
            !err.contains(file),
            "{command} blames the scene file: {err}"
        );
    }
}

#[test]
fn a_unit_error_is_printed_once_in_words() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene("run_submerged_fig10.toml");
    let o = magsheet(
        dir.path(),
        &["check", s.to_str().unwrap(), "--set", "field.magnitude=9 m"],
    );
    let err = text(&o.stderr);
    assert!(!o.status.success());
    assert_eq!(err.matches("is not a unit of").count(), 1, "{err}");
    assert!(
        err.contains("a magnetic flux density such as \"10 mT\"") && !err.contains("FluxDensity"),
        "{err}"
    );
    assert!(err.starts_with("error: --set field.magnitude=9 m: key `field.magnitude`"));
}

#[test]
fn sweep_files_a_missing_base_scene_check_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("missing.toml"),
        "scene = \"nope.toml\"\n[grid]\n\"field.frequency\" = [\"1 Hz\"]\n",
    )
    .unwrap();
    for command in ["sweep", "check"] {
        let err = text(&magsheet(dir.path(), &[command, "missing.toml"]).stderr);
        assert!(
            err.starts_with(
                "error: missing.toml: key `scene`: cannot read the base scene file nope.toml"
            ),
            "{command}: {err}"
        );
    }
    // A 2 x 3 grid: `check` validates all 6 points' scenes as the sweep would.
    let base = scene("run_submerged_fig10.toml");
    let sweep = format!(
        "scene = {:?}\n[grid]\n\"field.frequency\" = [\"20 Hz\", \"40 Hz\"]\n\
         \"solver.elements\" = [8, 12, 16]\n[solver]\nperiods = 1\n",
        base.to_str().unwrap()
    );
    std::fs::write(dir.path().join("sw.toml"), sweep).unwrap();
    let o = magsheet(dir.path(), &["check", "sw.toml", "--json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["points"], 6);
    // A --set typo on a sweep is the argument's fault too, not the first point's scene.
    for command in ["sweep", "check"] {
        let o = magsheet(
            dir.path(),
            &[command, "sw.toml", "--set", "solver.periodz=2"],
        );
        let err = text(&o.stderr);
        assert!(
            err.starts_with("error: --set solver.periodz=2: unknown key `solver.periodz`"),
            "{command}: {err}"
        );
    }
    // `plot` draws a sweep result as `sweep` does.
    let o = magsheet(
        dir.path(),
        &["sweep", "sw.toml", "-o", "sw.h5", "--no-plots", "-q"],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    // The table on stdout; where the files went on stderr.
    assert!(text(&o.stdout).contains("speed (mm/s)") && !text(&o.stdout).contains("sw.h5"));
    assert!(text(&o.stderr).contains("6 points, 0 failed; results in sw.h5 and sw.csv"));
    let o = magsheet(dir.path(), &["plot", "sw.h5", "--json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let files = j["files"].as_array().unwrap();
    assert!(!files.is_empty());
    for f in files {
        assert!(dir.path().join(f.as_str().unwrap()).is_file(), "{f}");
    }
}

#[test]
fn plot_says_which_command_draws_a_track_file() {
    use magsheet::io::hdf5::{ResultWriter, RunKind};
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("track.h5");
    ResultWriter::create(&out, RunKind::Track, false)
        .unwrap()
        .finish()
        .unwrap();
    let o = magsheet(dir.path(), &["plot", "track.h5"]);
    let err = text(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("a path-following result") && err.contains("magsheet track SCENE --png"),
        "{err}"
    );
}

#[test]
fn statics_plots_are_not_overwritten_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene("fig7.toml");
    let s = s.to_str().unwrap();
    let o = magsheet(dir.path(), &["statics", s, "--plot", "figs"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let shapes = dir.path().join("figs/statics_shapes.png");
    let before = std::fs::metadata(&shapes).unwrap().modified().unwrap();
    let svg = std::fs::read_to_string(dir.path().join("figs/statics_shapes.svg")).unwrap();
    // Titled by the scene's name, not its path.
    assert!(svg.contains("fig7: equilibrium shapes") && !svg.contains(s));
    let o = magsheet(dir.path(), &["statics", s, "--plot", "figs"]);
    let err = text(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("statics_shapes.png already exists") && err.contains("--force"));
    assert_eq!(
        std::fs::metadata(&shapes).unwrap().modified().unwrap(),
        before
    );
    let o = magsheet(dir.path(), &["statics", s, "--plot", "figs", "--force"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
}

#[test]
fn response_figure_is_the_shared_style_with_its_svg() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene("cantilever_fig10.toml");
    let o = magsheet(
        dir.path(),
        &[
            "response",
            s.to_str().unwrap(),
            "--frequencies",
            "30:60:4",
            "--set",
            "solver.elements=8",
            "--periods",
            "12",
            "--png",
            "resp.png",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(dir.path().join("resp.png").is_file());
    let svg = std::fs::read_to_string(dir.path().join("resp.svg")).unwrap();
    assert!(
        svg.contains("cantilever_fig10: frequency response"),
        "title"
    );
    assert!(!svg.contains(s.to_str().unwrap()), "no path in the figure");
    // Amplitudes of about a micrometre: the axis is in µm, spelled so; ticks without ".0".
    assert!(svg.contains("tip amplitude (µm)") && !svg.contains("(um)"));
    assert!(!svg.contains(">150.0<") && !svg.contains(">40.0<"));
}
