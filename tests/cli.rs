//! The `cellsort` command line: its outputs (bad input: tests/bad_input.rs).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn cellsort(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cellsort"))
        .args(args)
        .output()
        .expect("runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cellsort-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write(path: &Path, text: &str) {
    std::fs::write(path, text).unwrap();
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn simulate_writes_its_three_files_and_refuses_to_overwrite() {
    let dir = scratch("simulate");
    let config = dir.join("run.toml");
    write(&config, "lattice = [8, 8]\nt_end = 50\nsample_every = 10\nseed = 3\n");
    let out = dir.join("out");
    let o = cellsort(&[
        "simulate",
        "--config",
        config.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let ts = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header = ts.lines().next().unwrap();
    for col in [
        "t",
        "si",
        "energy",
        "area_mean_extensile",
        "area_mean_contractile",
        "largest_cluster_contractile",
        "t1_count",
    ] {
        assert!(
            header.split(',').any(|c| c == col),
            "column {col} missing from {header}"
        );
    }
    assert_eq!(ts.lines().count(), 1 + 6, "samples at t = 0, 10, …, 50");
    let run: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["seed"], 3);
    assert_eq!(run["config"]["lattice"], serde_json::json!([8, 8]));
    assert_eq!(run["config_sha256"].as_str().unwrap().len(), 64);
    let state: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("final_state.json")).unwrap()).unwrap();
    assert_eq!(state["cells"].as_array().unwrap().len(), 64);
    assert_eq!(state["vertices"].as_array().unwrap().len(), 128);

    let before = std::fs::read(out.join("run.json")).unwrap();
    let again = cellsort(&[
        "simulate",
        "--config",
        config.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!again.status.success());
    assert!(
        stderr(&again).contains("already holds finished results"),
        "{}",
        stderr(&again)
    );
    assert_eq!(
        before,
        std::fs::read(out.join("run.json")).unwrap(),
        "finished results untouched"
    );
}

#[test]
fn verify_accepts_a_figure_of_this_code_and_names_what_is_wrong_otherwise() {
    let dir = scratch("verify");
    let (figs, cache) = (dir.join("figures"), dir.join("cache"));
    let (figs, cache) = (figs.to_str().unwrap(), cache.to_str().unwrap());
    let o = cellsort(&["figure", "fig1d", "--scale", "smoke", "--out", figs, "--cache", cache]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = cellsort(&["verify", "fig1d", "--scale", "smoke", "--figures", figs]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("bit for bit"), "{}", stderr(&o));
    // Verifying smoke-scale files as the reduced scale's: refused, with the reason.
    let o = cellsort(&["verify", "fig1d", "--figures", figs]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("made at scale smoke"), "{}", stderr(&o));
}
