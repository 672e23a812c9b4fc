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
    // Rebuild when HEAD moves: the HEAD file (branch switch) and the branch's ref (new commit).
    let watch = |path: &str| {
        if let Some(p) = git(&["rev-parse", "--git-path", path]) {
            println!("cargo:rerun-if-changed={p}");
        }
    };
    watch("HEAD");
    if let Some(branch) = git(&["symbolic-ref", "-q", "HEAD"]) {
        watch(&branch);
    }
    watch("packed-refs");
}
