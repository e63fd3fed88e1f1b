//! Build script: records the git commit the binary is built from (when built from a checkout
//! with git on PATH) for the provenance section of `squeal report`.

use std::path::Path;
use std::process::Command;

/// The trimmed stdout of `git ARGS`, or `None` when git is missing or fails.
fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    if let Some(rev) = git(&["rev-parse", "HEAD"]) {
        println!("cargo:rustc-env=SQUEAL_GIT_REVISION={rev}");
    }
    // Rebuilt when HEAD moves (a commit, a checkout); only files that exist, since cargo reruns
    // a build script at every build when a watched file is missing.
    if let Some(dir) = git(&["rev-parse", "--git-dir"]) {
        for f in ["HEAD", "logs/HEAD"] {
            let p = Path::new(&dir).join(f);
            if p.exists() {
                println!("cargo:rerun-if-changed={}", p.display());
            }
        }
    }
}
