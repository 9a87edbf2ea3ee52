//! Cache keys change exactly when results can. The test copies this crate, edits the
//! copy, builds it, and points it at a cache the real binary filled:
//! - a comment added to src/forces/elastic.rs: every cached run is used as it is;
//! - the perimeter force's arithmetic rearranged (equal in exact arithmetic, rounded
//!   differently): the build refuses the cache, naming the model version to bump;
//! - with the version bumped and its guard digest recorded: every run is computed
//!   afresh under new keys, and the old entries are left alone.
//!
//! The copies are built in the dev profile without debug info, in target/edit-check
//! (kept between runs); their results must equal the release build's bit for bit, which
//! the first step also checks.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let dest = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_tree(&path, &dest);
        } else {
            std::fs::copy(&path, &dest).unwrap();
        }
    }
}

fn edit(path: &Path, from: &str, to: &str) {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.contains(from), "{} does not contain {from:?}", path.display());
    std::fs::write(path, text.replacen(from, to, 1)).unwrap();
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Checks that a figure command succeeded and said how many of its `n` runs it found
/// cached.
fn found_cached(o: &Output, n: usize, cached: usize) {
    assert!(o.status.success(), "{}", stderr(o));
    let runs = if n == 1 { "run" } else { "runs" };
    let line = format!("{n} distinct {runs}: {cached} cached, {} to compute", n - cached);
    assert!(stderr(o).contains(&line), "expected `{line}`: {}", stderr(o));
}

struct Copy {
    root: PathBuf,
    target: PathBuf,
}

impl Copy {
    fn new(work: &Path) -> Self {
        let here = Path::new(env!("CARGO_MANIFEST_DIR"));
        let root = work.join("crate");
        let _ = std::fs::remove_dir_all(&root);
        for dir in ["src", "expected"] {
            copy_tree(&here.join(dir), &root.join(dir));
        }
        for file in ["Cargo.toml", "Cargo.lock", "build.rs"] {
            std::fs::copy(here.join(file), root.join(file)).unwrap();
        }
        Copy {
            root,
            target: work.join("target"),
        }
    }

    /// Builds the copy and runs `cellsort figure fig1c --scale smoke` on `cache`.
    fn figure(&self, cache: &Path, out: &Path) -> Output {
        let build = Command::new(env!("CARGO"))
            .args(["build", "--offline", "--quiet", "--bin", "cellsort"])
            .current_dir(&self.root)
            .env("CARGO_TARGET_DIR", &self.target)
            // No debug info: a quicker build, the same arithmetic.
            .env("CARGO_PROFILE_DEV_DEBUG", "0")
            .output()
            .unwrap();
        assert!(build.status.success(), "build failed: {}", stderr(&build));
        figure(&self.target.join("debug/cellsort"), cache, out)
    }
}

fn figure(binary: &Path, cache: &Path, out: &Path) -> Output {
    Command::new(binary)
        .args(["figure", "fig1c", "--scale", "smoke"])
        .arg("--cache")
        .arg(cache)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

/// The cache's entries, with their run.json bytes.
fn entries(cache: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<_> = std::fs::read_dir(cache.join("runs"))
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            let record = std::fs::read(p.join("run.json")).unwrap();
            (p.file_name().unwrap().to_string_lossy().into_owned(), record)
        })
        .collect();
    v.sort();
    v
}

#[test]
fn a_comment_keeps_the_cache_and_a_change_in_arithmetic_does_not() {
    let work = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/edit-check");
    std::fs::create_dir_all(&work).unwrap();
    let scratch_dir = tempfile::Builder::new().prefix("run-").tempdir_in(&work).unwrap();
    let scratch = scratch_dir.path();
    let cache = scratch.join("cache");
    let o = figure(
        Path::new(env!("CARGO_BIN_EXE_cellsort")),
        &cache,
        &scratch.join("release"),
    );
    let before = entries(&cache);
    let n = before.len();
    found_cached(&o, n, 0);

    let copy = Copy::new(&work);
    let elastic = copy.root.join("src/forces/elastic.rs");
    edit(
        &elastic,
        "impl Elastic {",
        "// A comment changes no result.\nimpl Elastic {",
    );
    found_cached(&copy.figure(&cache, &scratch.join("comment")), n, n);
    assert_eq!(entries(&cache), before);
    let csv = |dir: &str| std::fs::read(scratch.join(dir).join("fig1c.csv")).unwrap();
    assert!(csv("comment") == csv("release"), "the comment changed the figure");

    edit(
        &elastic,
        "L::splat(self.k_perimeter) * (s.perimeter - L::splat(self.target_perimeter))",
        "(L::splat(self.k_perimeter) * s.perimeter - L::splat(self.k_perimeter * self.target_perimeter))",
    );
    let o = copy.figure(&cache, &scratch.join("arithmetic"));
    assert!(!o.status.success(), "the edited build used the cache");
    let said = stderr(&o);
    assert!(
        said.contains("results differ from model version 2's") && said.contains("bump MODEL_VERSION"),
        "{said}"
    );
    assert_eq!(entries(&cache), before, "a refused build touched the cache");

    // Do what the message says: bump the version and record the digests it printed,
    // one row per guard part.
    let listed = said
        .split("add the rows ")
        .nth(1)
        .unwrap()
        .split(" to ")
        .next()
        .unwrap();
    let rows: Vec<&str> = listed.split('`').map(str::trim).filter(|r| !r.is_empty()).collect();
    assert!(rows.len() >= 2 && rows.iter().all(|r| r.starts_with("3,")), "{rows:?}");
    edit(
        &copy.root.join("src/run/mod.rs"),
        "pub const MODEL_VERSION: u32 = 2;",
        "pub const MODEL_VERSION: u32 = 3;",
    );
    let history = copy.root.join("expected/model-history.csv");
    let text = std::fs::read_to_string(&history).unwrap();
    std::fs::write(&history, format!("{text}{}\n", rows.join("\n"))).unwrap();
    found_cached(&copy.figure(&cache, &scratch.join("bumped")), n, 0);
    let after = entries(&cache);
    assert_eq!(after.len(), 2 * n);
    assert!(
        before.iter().all(|e| after.contains(e)),
        "old entries must be left alone"
    );
    let digest = |record: &[u8]| -> String {
        let v: serde_json::Value = serde_json::from_slice(record).unwrap();
        v["final_state_sha256"].as_str().unwrap().to_string()
    };
    let old: Vec<String> = before.iter().map(|(_, r)| digest(r)).collect();
    let changed = after
        .iter()
        .filter(|e| !before.contains(e))
        .filter(|(_, r)| !old.contains(&digest(r)))
        .count();
    assert!(changed > 0, "the rearranged arithmetic should change some final state");
}
