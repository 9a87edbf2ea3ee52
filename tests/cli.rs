//! The `cellsort` command line: its outputs (bad input: tests/bad_input.rs).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn cellsort(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cellsort"))
        .args(args)
        .output()
        .expect("runs")
}

/// A scratch directory of its own, removed when dropped.
fn scratch(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("cellsort-cli-{name}-"))
        .tempdir()
        .unwrap()
}

fn write(path: &Path, text: &str) {
    std::fs::write(path, text).unwrap();
}

/// `cellsort figure fig1c --scale smoke` with `cache` and `out`, then `more`.
fn smoke_fig1c(cache: &Path, out: &Path, more: &[&str]) -> Output {
    let (cache, out) = (cache.to_str().unwrap(), out.to_str().unwrap());
    let args = ["figure", "fig1c", "--scale", "smoke", "--cache", cache, "--out", out];
    cellsort(&[&args[..], more].concat())
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn simulate_writes_its_three_files_and_refuses_to_overwrite() {
    let scratch_dir = scratch("simulate");
    let dir = scratch_dir.path();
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
    let scratch_dir = scratch("verify");
    let dir = scratch_dir.path();
    let (figs, cache) = (dir.join("figures"), dir.join("cache"));
    let (figs, cache) = (figs.to_str().unwrap(), cache.to_str().unwrap());
    let o = cellsort(&["figure", "fig1d", "--scale", "smoke", "--out", figs, "--cache", cache]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = cellsort(&["verify", "fig1d", "--scale", "smoke", "--figures", figs]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("bit for bit"), "{}", stderr(&o));
    let o = cellsort(&["verify", "fig1d", "--scale", "smoke", "--figures", figs, "--prefixes"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("to their prefixes reached the recorded states"),
        "{}",
        stderr(&o)
    );
    // Verifying smoke-scale files as the reduced scale's: refused, with the reason.
    let o = cellsort(&["verify", "fig1d", "--figures", figs]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("made at scale smoke"), "{}", stderr(&o));
}

/// One binary, every kernel: each kernel this CPU has ends the benchmark's T1-heavy
/// steps in the same state (the same sha256, printed by `bench`), and forcing one it
/// lacks is a one-line error naming what is missing.
#[test]
fn every_kernel_this_cpu_has_gives_the_same_bits_and_a_missing_one_is_refused() {
    use cellsort::kernel::Kernel;
    let mut digests = Vec::new();
    for kernel in Kernel::ALL {
        let o = cellsort(&[
            "--kernel",
            kernel.name(),
            "bench",
            "--side",
            "8",
            "--warmup",
            "200",
            "--steps",
            "2000",
            "--repeats",
            "1",
        ]);
        if !kernel.available() {
            assert_eq!(o.status.code(), Some(2));
            let err = stderr(&o);
            assert_eq!(err.lines().count(), 1, "{err}");
            assert!(err.contains(kernel.name()) && err.contains("needs a CPU with"), "{err}");
            continue;
        }
        assert!(o.status.success(), "{kernel}: {}", stderr(&o));
        let out = String::from_utf8_lossy(&o.stdout).into_owned();
        let field = |name: &str| {
            out.lines()
                .find_map(|l| l.strip_prefix(name))
                .unwrap_or_else(|| panic!("no {name} in {out}"))
                .trim()
                .to_string()
        };
        assert_eq!(field("kernel"), kernel.name());
        let t1s: u64 = field("T1s during timed steps").parse().unwrap();
        assert!(t1s > 0, "the timed steps should make T1s");
        digests.push((kernel, field("final state sha256")));
    }
    assert!(digests.iter().any(|(k, _)| *k == Kernel::Portable));
    for (kernel, digest) in &digests {
        assert_eq!(digest, &digests[0].1, "{kernel} differs from {}", digests[0].0);
    }
    eprintln!("same final state in: {digests:?}");
}

/// A cluster task honours its time limit: with its stop time already past, `run-one`
/// checkpoints after at most one sampling interval and exits 75 (for the script to
/// requeue it); run again it continues from there; and the finished run gives the same
/// figure as runs made in one go.
#[test]
fn run_one_stops_with_a_checkpoint_at_its_time_limit_and_continues_to_the_same_result() {
    let scratch_dir = scratch("run-one");
    let dir = scratch_dir.path();
    let cache = dir.join("cache");
    let o = cellsort(&[
        "slurm",
        "fig1c",
        "--scale",
        "smoke",
        "--cache",
        cache.to_str().unwrap(),
        "--time",
        "5",
        "--checkpoint-every",
        "300",
        "--dry-run",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let script = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        script.contains("#SBATCH --array=0-2\n") && script.contains("#SBATCH --time=5\n"),
        "{script}"
    );
    let job = std::fs::read_dir(cache.join("slurm"))
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let manifest = job.join("manifest.json");
    let text = std::fs::read_to_string(&manifest).unwrap();
    assert!(text.contains("\"stop_after_seconds\": 270"), "5 min less 30 s: {text}");
    let set_stop = |stop: &str| {
        let edited = text.replace(
            "\"stop_after_seconds\": 270",
            &format!("\"stop_after_seconds\": {stop}"),
        );
        write(&manifest, &edited);
    };
    set_stop("0");
    let run_one = || cellsort(&["run-one", "--manifest", manifest.to_str().unwrap(), "--index", "1"]);
    let mut stopped_at = Vec::new();
    for _ in 0..2 {
        let o = run_one();
        assert_eq!(o.status.code(), Some(75), "{}", stderr(&o));
        let err = stderr(&o);
        let step: u64 = err
            .split("stopped at step ")
            .nth(1)
            .and_then(|rest| rest.split(' ').next())
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("{err}"));
        stopped_at.push(step);
    }
    assert!(stopped_at[0] > 0 && stopped_at[1] > stopped_at[0], "{stopped_at:?}");
    set_stop("null");
    let o = run_one();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("resuming from checkpoint"), "{}", stderr(&o));
    let o = run_one();
    assert!(stderr(&o).contains("already finished (skipped)"), "{}", stderr(&o));
    // The same figure as from a cache filled in one go.
    let figure = |cache: &Path, out: &str| {
        let out = dir.join(out);
        let o = smoke_fig1c(cache, &out, &[]);
        assert!(o.status.success(), "{}", stderr(&o));
        std::fs::read(out.join("fig1c.csv")).unwrap()
    };
    assert_eq!(figure(&cache, "stopped"), figure(&dir.join("fresh"), "fresh"));
}

/// The Python check of an exported .vtp: VTK's own XML reader, every cell's area from
/// the points it reads against the file's `area` array, and the cell count.
const VTK_CHECK: &str = r#"
import sys, vtk
r = vtk.vtkXMLPolyDataReader()
r.SetFileName(sys.argv[1])
r.Update()
pd = r.GetOutput()
area = pd.GetCellData().GetArray("area")
worst = 0.0
for c in range(pd.GetNumberOfCells()):
    cell = pd.GetCell(c)
    p = [pd.GetPoint(cell.GetPointId(k)) for k in range(cell.GetNumberOfPoints())]
    s = sum(p[k][0] * p[(k + 1) % len(p)][1] - p[(k + 1) % len(p)][0] * p[k][1] for k in range(len(p))) / 2
    worst = max(worst, abs(s - area.GetValue(c)))
print(pd.GetNumberOfCells(), worst)
"#;

/// Simulates the run of config text `toml` into `dir/run` and exports it (both must
/// succeed); returns the run's directory.
fn simulated_and_exported(dir: &Path, toml: &str) -> PathBuf {
    let config = dir.join("run.toml");
    write(&config, toml);
    let run = dir.join("run");
    let o = cellsort(&[
        "simulate",
        "--config",
        config.to_str().unwrap(),
        "--out",
        run.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = cellsort(&["export", run.to_str().unwrap(), "--vtp"]);
    assert!(o.status.success(), "{}", stderr(&o));
    run
}

#[test]
fn export_writes_a_vtp_per_state_and_a_pvd_that_a_vtk_reader_opens() {
    let scratch_dir = scratch("export");
    let dir = scratch_dir.path();
    let run = simulated_and_exported(dir, "lattice = [8, 6]\nt_end = 30\nsample_every = 10\n");
    let pvd = std::fs::read_to_string(run.join("vtk/run.pvd")).unwrap();
    assert!(
        pvd.contains(r#"timestep="0""#) && pvd.contains(r#"timestep="30""#),
        "{pvd}"
    );
    // A second export into the same place is refused, and the first is kept.
    let o = cellsort(&["export", run.to_str().unwrap(), "--vtp"]);
    assert!(!o.status.success() && stderr(&o).contains("already holds an export"));
    let vtp = run.join("vtk/final.vtp");
    let has_vtk = Command::new("python3")
        .args(["-c", "import vtk"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !has_vtk {
        // CI installs it (.ci/run) and says so: there the check must run.
        assert!(
            std::env::var_os("CELLSORT_REQUIRE_VTK").is_none(),
            "CELLSORT_REQUIRE_VTK is set, but Python's vtk is not installed (pip install vtk)"
        );
        eprintln!("skipped the VTK reader check: Python's vtk is not installed (pip install vtk)");
        return;
    }
    let o = Command::new("python3")
        .args(["-c", VTK_CHECK, vtp.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    let mut fields = text.split_whitespace();
    assert_eq!(fields.next(), Some("48"), "48 cells: {text}");
    let worst: f64 = fields.next().unwrap().parse().unwrap();
    assert!(worst < 1e-9, "areas from VTK's points differ by {worst}");
}

/// A run with snapshots exports each of them, and its final state when it is later
/// than the last, in time order.
#[test]
fn export_of_a_run_with_snapshots_writes_one_vtp_per_snapshot_and_the_later_final_state() {
    let scratch_dir = scratch("export-snapshots");
    let dir = scratch_dir.path();
    let run = simulated_and_exported(
        dir,
        "lattice = [6, 4]\nt_end = 50\nsample_every = 10\nsnapshot_every = 20\n",
    );
    let pvd = std::fs::read_to_string(run.join("vtk/run.pvd")).unwrap();
    let steps: Vec<&str> = pvd
        .lines()
        .filter_map(|l| l.split("timestep=\"").nth(1)?.split('"').next())
        .collect();
    assert_eq!(steps, ["0", "20", "40", "50"], "{pvd}");
    for file in ["state_00000", "state_00001", "state_00002", "final"] {
        assert!(run.join(format!("vtk/{file}.vtp")).is_file(), "{file}.vtp");
    }
    assert!(!run.join("vtk/initial.vtp").exists());
}

#[test]
fn a_bare_invocation_prints_the_usage_with_every_command() {
    let o = cellsort(&[]);
    assert_eq!(o.status.code(), Some(2));
    let text = format!("{}{}", String::from_utf8_lossy(&o.stdout), stderr(&o));
    assert!(text.contains("Usage: cellsort"), "{text}");
    for command in ["figure", "list", "verify", "rejudge", "report", "simulate", "bench"] {
        assert!(text.contains(command), "{command} missing from:\n{text}");
    }
}

#[test]
fn without_a_terminal_a_figure_reports_each_finished_run_on_a_line_of_its_own() {
    let scratch_dir = scratch("progress");
    let dir = scratch_dir.path();
    let (cache, out) = (dir.join("cache"), dir.join("figs"));
    let progress = |o: &Output| -> Vec<String> {
        assert!(o.status.success(), "{}", stderr(o));
        stderr(o)
            .lines()
            .filter(|l| l.starts_with("runs ") && l.contains(" finished ["))
            .map(|l| l.split(" finished").next().unwrap().to_string())
            .collect()
    };
    let o = smoke_fig1c(&cache, &out, &["--replace"]);
    let first = stderr(&o);
    let n: usize = first
        .split(" to compute")
        .next()
        .and_then(|s| s.rsplit(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no run count in: {first}"));
    assert!(n > 1, "{first}");
    let expected: Vec<String> = (1..=n).map(|k| format!("runs {k}/{n}")).collect();
    assert_eq!(progress(&o), expected, "{first}");
    // From the cache: nothing is run, so no line.
    assert!(progress(&smoke_fig1c(&cache, &out, &["--replace"])).is_empty());
}

/// `rejudge` draws again only the plots read from the table alone; with `--redraw` also
/// one that reads runs, from the runs it shows alone (s7: the first replicate of each of
/// its four starts, simulated into an empty cache), the same SVG to the byte.
#[test]
fn rejudge_redraw_draws_a_plot_again_from_the_runs_it_shows() {
    let scratch_dir = scratch("redraw");
    let dir = scratch_dir.path();
    let (figs, cache, fresh) = (dir.join("figures"), dir.join("cache"), dir.join("fresh"));
    let (figs, cache, fresh) = (figs.to_str().unwrap(), cache.to_str().unwrap(), fresh.to_str().unwrap());
    let o = cellsort(&["figure", "s7", "--scale", "smoke", "--out", figs, "--cache", cache]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = Path::new(figs).join("s7.svg");
    let drawn = std::fs::read(&svg).unwrap();
    std::fs::remove_file(&svg).unwrap();
    let o = cellsort(&["rejudge", "s7", "--scale", "smoke", "--figures", figs]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("the plots of s7 (draw them again with --redraw)"),
        "{}",
        stderr(&o)
    );
    assert!(!svg.exists());
    let redraw = || {
        cellsort(&[
            "rejudge",
            "s7",
            "--scale",
            "smoke",
            "--figures",
            figs,
            "--redraw",
            "--cache",
            fresh,
        ])
    };
    let o = redraw();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("from 4 runs of the cache"), "{}", stderr(&o));
    assert_eq!(std::fs::read(&svg).unwrap(), drawn);
    assert_eq!(std::fs::read_dir(Path::new(fresh).join("runs")).unwrap().count(), 4);
    // Runs in the cache that end elsewhere than the committed record are not drawn: one
    // entry given another entry's final state (a consistent entry, as a physics change
    // without a model version bump would leave).
    let entries: Vec<std::path::PathBuf> = std::fs::read_dir(Path::new(fresh).join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    let record = |dir: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap()
    };
    let (from, mut moved) = (record(&entries[0]), record(&entries[1]));
    moved["final_state_sha256"] = from["final_state_sha256"].clone();
    moved["files_sha256"]["final_state.json"] = from["files_sha256"]["final_state.json"].clone();
    std::fs::copy(entries[0].join("final_state.json"), entries[1].join("final_state.json")).unwrap();
    write(&entries[1].join("run.json"), &moved.to_string());
    let o = redraw();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("ends in another state in the cache"),
        "{}",
        stderr(&o)
    );
}

/// `status` follows a check that is declared and not made yet (read-only: `figure` still
/// refuses it): its declared runs, all missing from an empty cache.
#[test]
fn status_follows_a_declared_check() {
    use cellsort::{registry, Check, Scale};
    let (e, scale) = registry()
        .into_iter()
        .flat_map(|e| [Scale::Larger, Scale::Longer].map(|s| (e, s)))
        .find(|(e, s)| matches!(e.check_at(*s), Some(Check::Declared)))
        .expect("a check declared and not made (s10's longer one, say)");
    let scratch_dir = scratch("status-declared");
    let cache = scratch_dir.path().join("cache");
    std::fs::create_dir(&cache).unwrap();
    let o = cellsort(&[
        "status",
        e.name(),
        "--scale",
        scale.name(),
        "--cache",
        cache.to_str().unwrap(),
    ]);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{}", stderr(&o));
    let runs = e.runs(scale, None).len();
    assert!(runs > 0);
    assert!(
        out.contains(&format!(
            "{} at scale {} (its check: declared, not made)",
            e.name(),
            scale.name()
        )),
        "{out}"
    );
    assert!(out.contains("0 finished"), "{out}");
    assert!(out.contains(" missing"), "{out} ({runs} runs declared)");
    let o = cellsort(&[
        "figure",
        e.name(),
        "--scale",
        scale.name(),
        "--cache",
        cache.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "figure refuses a declared check: {}",
        stderr(&o)
    );
}

/// `figure --dry-run` says what a figure would compute and runs nothing: from an empty
/// cache all of it, after the figure none.
#[test]
fn figure_dry_run_counts_the_runs_to_compute_and_runs_nothing() {
    let scratch_dir = scratch("dry-run");
    let dir = scratch_dir.path();
    let (cache, out) = (dir.join("cache"), dir.join("out"));
    let o = smoke_fig1c(&cache, &out, &["--dry-run"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("fig1c at scale smoke: 3 distinct runs, 0 finished in the cache"),
        "{}",
        stderr(&o)
    );
    assert!(stderr(&o).contains("to compute: 3 runs,"), "{}", stderr(&o));
    assert!(!stderr(&o).contains("scan"), "fig1c is no scan: {}", stderr(&o));
    assert!(!cache.exists() && !out.exists(), "nothing written");
    // A scan's later stages are not known before its first has run: the count says so.
    let (c, d) = (cache.to_str().unwrap(), out.to_str().unwrap());
    let o = cellsort(&[
        "figure",
        "s6",
        "--scale",
        "smoke",
        "--cache",
        c,
        "--out",
        d,
        "--dry-run",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("(of the scans s6, the first stage only)"),
        "{}",
        stderr(&o)
    );
    assert!(!cache.exists() && !out.exists(), "nothing written");
    let o = smoke_fig1c(&cache, &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = smoke_fig1c(&cache, &dir.join("out2"), &["--dry-run"]);
    assert!(stderr(&o).contains("3 distinct runs, 3 finished"), "{}", stderr(&o));
    assert!(stderr(&o).contains("to compute: 0 runs,"), "{}", stderr(&o));
}
