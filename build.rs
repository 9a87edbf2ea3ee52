// Records the git commit and a fingerprint of the simulation sources in the code
// version. The fingerprint is part of every run's cache key, so a change to anything
// that can alter a run's results makes the cache re-run instead of reusing old results.
use sha2::{Digest, Sha256};
use std::path::Path;

/// Everything a run's results depend on (the figure, plot, cache and CLI code do not
/// change what a simulation computes).
const SIMULATION_SOURCES: [&str; 9] = [
    "src/tissue",
    "src/forces",
    "src/sim",
    "src/measure",
    "src/run",
    "src/lanes.rs",
    "src/params.rs",
    ".cargo/config.toml",
    "Cargo.lock",
];

fn collect(path: &Path, out: &mut Vec<std::path::PathBuf>) {
    if path.is_dir() {
        let mut entries: Vec<_> = std::fs::read_dir(path).unwrap().map(|e| e.unwrap().path()).collect();
        entries.sort();
        for e in entries {
            collect(&e, out);
        }
    } else if path.is_file() {
        out.push(path.to_path_buf());
    }
}

fn main() {
    let commit = std::process::Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=CELLSORT_GIT_COMMIT={commit}");
    println!("cargo:rerun-if-changed=.git/HEAD");
    println!("cargo:rerun-if-changed=.git/refs");

    let mut files = Vec::new();
    for s in SIMULATION_SOURCES {
        collect(Path::new(s), &mut files);
        println!("cargo:rerun-if-changed={s}");
    }
    let mut h = Sha256::new();
    for f in &files {
        h.update(f.to_string_lossy().as_bytes());
        h.update([0]);
        h.update(std::fs::read(f).unwrap());
        h.update([0]);
    }
    let digest: String = h.finalize().iter().take(8).map(|b| format!("{b:02x}")).collect();
    println!("cargo:rustc-env=CELLSORT_SOURCE_FINGERPRINT={digest}");
}
