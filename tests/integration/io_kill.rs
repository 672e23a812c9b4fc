//! `kill -9` at random moments: 50 short runs of the binary, each killed after a delay drawn
//! from a seeded generator over the whole life of a run (setup, the first frame, the frames,
//! the final rename). Whatever the moment, the final name is absent or a complete result, and a
//! `.partial` left behind is read by every reader alike: `inspect`, `magsheet.load()` (the pure
//! Python reader, no compiled extension needed), `plot` (on every tenth `.partial`: a plot
//! costs seconds) and `run --restart`, which continues from its last frame. The frames found are the
//! very frames of an uninterrupted run of the same scene (same binary and inputs: the
//! integration is deterministic, so they agree to the last bit).
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use magsheet::io::hdf5::{partial_path, ResultFile};

const KILLS: usize = 50;
/// The seed of the kill moments (any value; fixed so a failure can be replayed).
const SEED: u64 = 0x6d61_6773_6865_6574;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_magsheet")
}

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn magsheet(dir: &Path, args: &[&str]) -> Output {
    Command::new(bin())
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

/// xorshift64*: uniform numbers in [0, 1) from `state`.
fn uniform(state: &mut u64) -> f64 {
    *state ^= *state >> 12;
    *state ^= *state << 25;
    *state ^= *state >> 27;
    (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
}

/// The Table 1 floating sheet, massless (RFT), on 16 elements for 8 periods of 10 frames (81
/// frames): a run of under a second (the process start and set-up, the frames, then the
/// analysis and the final rename), so the kills land in every phase of it. (With 2 periods the
/// frames took a tenth of the run, and on a loaded machine only 9 of the 50 kills landed while
/// a `.partial` existed.)
fn short_scene(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(repo("scenes/run_floating_table1.toml")).unwrap();
    let shipped = ["model = \"unsteady\"", "elements = 64", "periods = 20"];
    for key in shipped {
        assert!(text.contains(key), "the shipped scene changed: no `{key}`");
    }
    let path = dir.join("short.toml");
    std::fs::write(
        &path,
        text.replace(shipped[0], "model = \"rft\"")
            .replace(shipped[1], "elements = 16")
            .replace(shipped[2], "periods = 8"),
    )
    .unwrap();
    path
}

/// (times, x of every frame) of a result file as the library reads it.
fn frames(path: &Path) -> (Vec<f64>, Vec<Vec<f64>>) {
    let f = ResultFile::open(path).unwrap();
    let xs = (0..f.frame_count())
        .map(|k| f.frame(k).unwrap().x)
        .collect();
    (f.times().unwrap(), xs)
}

/// Frame counts `magsheet.load()` reads from `files`, one Python process for all of them.
fn python_frame_counts(files: &[PathBuf]) -> Vec<usize> {
    let python = repo("validation/.venv/bin/python");
    assert!(
        python.exists(),
        "{} is missing: this test reads the killed runs' files with magsheet.load(); create the \
         venv as validation/README.md says",
        python.display()
    );
    let script = "import sys, magsheet\nfor p in sys.argv[1:]:\n    \
                  print(magsheet.load(p).time.size)\n";
    let o = Command::new(python)
        .env("PYTHONPATH", repo("python"))
        .arg("-c")
        .arg(script)
        .args(files)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| l.trim().parse().unwrap())
        .collect()
}

/// What one kill left: the final name is absent or complete; returns the `.partial`, if any.
fn killed_run(dir: &Path, scene: &Path, out: &Path, delay: Duration) -> Option<PathBuf> {
    let mut child = Command::new(bin())
        .args(["run", "-q", "--force", "-o"])
        .arg(out)
        .arg(scene)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(delay);
    // SIGKILL (an error only when the run already ended, which is one of the moments).
    let _ = child.kill();
    child.wait().unwrap();
    if out.exists() {
        assert!(
            ResultFile::open(out).unwrap().complete(),
            "{}",
            out.display()
        );
    }
    let partial = partial_path(out);
    partial.exists().then_some(partial)
}

/// `inspect --json` agrees with the library on the frames of `partial`; with frames, `run
/// --restart` continues from the last one, without any it is refused in words.
fn check_readers(dir: &Path, scene: &Path, partial: &Path, frame_count: usize, last: f64) {
    let o = magsheet(dir, &["inspect", "--json", partial.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["frame_count"], frame_count, "{}", partial.display());
    let restarted = dir.join("restarted.h5");
    let o = Command::new(bin())
        .args(["run", "-q", "--force", "--restart"])
        .arg(partial)
        .arg(scene)
        .arg("-o")
        .arg(&restarted)
        .current_dir(dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    if frame_count == 0 {
        assert_eq!(o.status.code(), Some(1), "{err}");
        return;
    }
    assert!(o.status.success(), "{}: {err}", partial.display());
    let (t, _) = frames(&restarted);
    assert_eq!(t[0], last, "{}", partial.display());
}

#[test]
fn fifty_kills_at_random_moments_leave_partials_every_reader_reads() {
    let dir = tempfile::tempdir().unwrap();
    let scene = short_scene(dir.path());
    let reference = dir.path().join("reference.h5");
    let started = Instant::now();
    let o = magsheet(
        dir.path(),
        &["run", "-q", "-o", "reference.h5", scene.to_str().unwrap()],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let life = started.elapsed().as_secs_f64();
    let (ref_t, ref_x) = frames(&reference);
    let mut state = SEED;
    let mut partials = Vec::new();
    for i in 0..KILLS {
        // Over 1.2 times the uninterrupted run's wall time: a few kills come after its end.
        let delay = Duration::from_secs_f64(1.2 * life * uniform(&mut state));
        let out = dir.path().join(format!("k{i}.h5"));
        if let Some(p) = killed_run(dir.path(), &scene, &out, delay) {
            partials.push(p);
        }
    }
    // The others came before the writer had made its `.partial` (the scene is read and the
    // solver set up first, and the file is made under `<final>.partial.partial` until its first
    // frame is on disk) or after the rename. 24 of the 50 left one when the file was made under
    // its `.partial` name directly; the 15th, killed before its first flush, left a file no
    // reader could open. The whole test took 10 s in release (2 cores shared by 8 builds).
    println!("{} of {KILLS} kills left a .partial", partials.len());
    // At least a tenth of the kills must have met a `.partial`, or the readers were not tested.
    assert!(partials.len() >= KILLS / 10, "{} partials", partials.len());
    let python = python_frame_counts(&partials);
    for (j, (partial, loaded)) in partials.iter().zip(python).enumerate() {
        let f = ResultFile::open(partial).unwrap();
        assert!(!f.complete());
        let n = f.frame_count();
        drop(f);
        assert_eq!(loaded, n, "magsheet.load() of {}", partial.display());
        let (t, x) = frames(partial);
        assert_eq!(t, ref_t[..n], "{}", partial.display());
        assert_eq!(x, ref_x[..n], "{}", partial.display());
        check_readers(
            dir.path(),
            &scene,
            partial,
            n,
            t.last().copied().unwrap_or(0.0),
        );
        if j % 10 == 0 && n > 0 {
            let o = magsheet(dir.path(), &["plot", partial.to_str().unwrap()]);
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        }
    }
}
