//! Records the git commit the binary is built from (`MAGSHEET_GIT_COMMIT`, read by
//! `magsheet::io::hdf5::git_commit` into every result file's provenance). Outside a git checkout
//! (a source tarball) nothing is set and result files say "unknown".
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    if !out.status.success() {
        return None;
    }
    let text = String::from_utf8(out.stdout).ok()?.trim().to_owned();
    (!text.is_empty()).then_some(text)
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let Some(commit) = git(&["rev-parse", "HEAD"]) else {
        return;
    };
    println!("cargo:rustc-env=MAGSHEET_GIT_COMMIT={commit}");
    // Rebuild when HEAD moves: the HEAD file (branch switch), this worktree's HEAD log (every
    // commit, checkout or reset appends to it) and the branch's ref. Only files that exist are
    // watched: cargo reruns a build script on every build while a watched path is missing (a
    // repository without `packed-refs`), which recompiled the crate and relinked every target
    // each time. No shared directory (`refs/heads`) is watched: another worktree's commit would
    // rebuild this one.
    let watch = |path: &str| {
        if let Some(p) = git(&["rev-parse", "--git-path", path]) {
            if std::path::Path::new(&p).exists() {
                println!("cargo:rerun-if-changed={p}");
            }
        }
    };
    watch("HEAD");
    watch("logs/HEAD");
    if let Some(branch) = git(&["symbolic-ref", "-q", "HEAD"]) {
        watch(&branch);
    }
    watch("packed-refs");
}
