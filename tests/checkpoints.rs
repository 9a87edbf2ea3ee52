//! Runs that survive: a run SIGKILLed again and again (twice in the middle of a
//! checkpoint write), each time resumed with the same command, ends bit-identical to a
//! run never interrupted; a corrupt checkpoint is reported and the previous one used;
//! a figure whose cache run was killed resumes it.

use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const EVERY: u64 = 5000;

/// A scratch directory of its own, removed when dropped.
fn scratch(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("cellsort-ckpt-{name}-"))
        .tempdir()
        .unwrap()
}

fn simulate(config: &Path, out: &Path, every: Option<u64>) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_cellsort"));
    c.args([
        "simulate",
        "--config",
        config.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    if let Some(k) = every {
        c.args(["--checkpoint-every", &k.to_string()]);
    }
    c.stdout(Stdio::null()).stderr(Stdio::piped());
    c
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The step of the latest checkpoint in `dir`, if one is readable now.
fn checkpoint_step(dir: &Path) -> Option<u64> {
    let text = std::fs::read_to_string(dir.join("checkpoint.json")).ok()?;
    let (_, json) = text.split_once('\n')?;
    let v: serde_json::Value = serde_json::from_str(json).ok()?;
    v["state"]["step"].as_u64()
}

/// Kills `child` with SIGKILL once the latest checkpoint is at least `steps` past
/// `from`, and returns its output.
fn kill_after_progress(mut child: Child, dir: &Path, from: u64, steps: u64) -> Output {
    let deadline = Instant::now() + Duration::from_secs(300);
    while checkpoint_step(dir).is_none_or(|s| s < from + steps) {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before it could be killed"
        );
        assert!(Instant::now() < deadline, "no progress");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait_with_output().unwrap()
}

fn killed(o: &Output) -> bool {
    o.status.signal() == Some(9)
}

/// Runs `command` with the kill point `point` (see `CELLSORT_KILL_AT`) and checks that
/// it was SIGKILLed there.
fn killed_at(mut command: Command, point: &str) -> Output {
    let o = command.env("CELLSORT_KILL_AT", point).output().unwrap();
    assert!(killed(&o), "not killed at {point}: {}", stderr(&o));
    o
}

#[test]
fn a_run_killed_six_times_ends_bit_identical_to_one_never_interrupted() {
    let scratch_dir = scratch("kill");
    let dir = scratch_dir.path();
    let config = dir.join("run.toml");
    std::fs::write(
        &config,
        "lattice = [12, 12]\nt_end = 3000\nsample_every = 50\nseed = 5\nzeta_extensile = 0.3\n\
         zeta_contractile = -0.5\nmsd_t0 = 500\n",
    )
    .unwrap();
    // The reference, with the default checkpoint interval (so also: where checkpoints
    // fall does not matter).
    let reference = dir.join("reference");
    let o = simulate(&config, &reference, None).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));

    let out = dir.join("interrupted");
    // 1. Killed in the middle of writing its 3rd checkpoint (half the file written).
    killed_at(simulate(&config, &out, Some(EVERY)), "torn:3");
    assert!(out.join("checkpoint.json.tmp").exists());
    assert_eq!(checkpoint_step(&out), Some(2 * EVERY));
    // 2. Resumed from the 2nd, then killed between the two renames of its 2nd write:
    // only the previous checkpoint is in place.
    let o = killed_at(simulate(&config, &out, Some(EVERY)), "between-renames:2");
    assert!(stderr(&o).contains(&format!(
        "resuming from checkpoint checkpoint.json at step {}",
        2 * EVERY
    )));
    assert!(!out.join("checkpoint.json").exists() && out.join("checkpoint.prev.json").exists());
    // 3–5. Killed from outside as it runs.
    let mut from = 0;
    for round in 0..3 {
        let child = simulate(&config, &out, Some(EVERY)).spawn().unwrap();
        let o = kill_after_progress(child, &out, from, 3 * EVERY);
        assert!(killed(&o), "round {round}: {}", stderr(&o));
        if round == 0 {
            assert!(
                stderr(&o).contains(&format!(
                    "resuming from checkpoint checkpoint.prev.json at step {}",
                    3 * EVERY
                )),
                "{}",
                stderr(&o)
            );
        }
        from = checkpoint_step(&out).unwrap();
    }
    // 6. A corrupt latest checkpoint: reported, and the previous one used.
    let latest = out.join("checkpoint.json");
    let bytes = std::fs::read(&latest).unwrap();
    std::fs::write(&latest, &bytes[..bytes.len() - 100]).unwrap();
    let child = simulate(&config, &out, Some(EVERY)).spawn().unwrap();
    let o = kill_after_progress(child, &out, from, 2 * EVERY);
    assert!(killed(&o));
    let said = stderr(&o);
    assert!(
        said.contains("checkpoint checkpoint.json is unusable: its contents do not match its sha256")
            && said.contains(&format!(
                "resuming from checkpoint checkpoint.prev.json at step {}",
                from - EVERY
            )),
        "{said}"
    );
    // Rows are on disk while the run is unfinished.
    let rows = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert!(rows.lines().count() > 10, "{rows}");
    assert!(!out.join("run.json").exists());

    let o = simulate(&config, &out, Some(EVERY)).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    for name in ["timeseries.csv", "initial_state.json", "final_state.json"] {
        assert!(
            std::fs::read(out.join(name)).unwrap() == std::fs::read(reference.join(name)).unwrap(),
            "{name} differs from the uninterrupted run's"
        );
    }
    let record = |d: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(d.join("run.json")).unwrap()).unwrap()
    };
    let (a, b) = (record(&reference), record(&out));
    assert_eq!(a["final_state_sha256"], b["final_state_sha256"]);
    assert_eq!(a["t1"], b["t1"]);
    assert!(a["t1"]["made"].as_u64().unwrap() > 100, "the run should make T1s");
    assert!(
        !out.join("checkpoint.json").exists(),
        "a finished run keeps no checkpoint"
    );
    // Finished: the same command now refuses, and changes nothing.
    let o = simulate(&config, &out, Some(EVERY)).output().unwrap();
    assert!(!o.status.success() && stderr(&o).contains("already holds finished results"));
    assert_eq!(record(&out)["final_state_sha256"], b["final_state_sha256"]);
}

#[test]
fn a_figure_killed_in_a_cache_run_resumes_it() {
    let scratch_dir = scratch("figure");
    let dir = scratch_dir.path();
    let figure = |cache: &Path, out: &Path| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_cellsort"));
        c.args([
            "figure",
            "fig1c",
            "--scale",
            "smoke",
            "--jobs",
            "1",
            "--checkpoint-every",
            "100",
        ])
        .arg("--cache")
        .arg(cache)
        .arg("--out")
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
        c
    };
    // Killed in the middle of the first cache run's 5th checkpoint.
    killed_at(figure(&dir.join("cache"), &dir.join("killed")), "torn:5");
    let in_progress: Vec<PathBuf> = std::fs::read_dir(dir.join("cache/partial"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .collect();
    assert_eq!(in_progress.len(), 1, "one run in progress");
    assert_eq!(checkpoint_step(&in_progress[0]), Some(400));
    let o = figure(&dir.join("cache"), &dir.join("resumed")).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("resuming from checkpoint checkpoint.json at step 400"),
        "{}",
        stderr(&o)
    );
    let o = figure(&dir.join("fresh-cache"), &dir.join("fresh")).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(dir.join("resumed/fig1c.csv")).unwrap(),
        std::fs::read(dir.join("fresh/fig1c.csv")).unwrap()
    );
}
