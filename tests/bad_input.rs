//! Every entry point answers bad input with one line that names the problem, a non-zero
//! exit and no panic, and never overwrites finished results: one table, each case run
//! through the real binary.

use std::path::{Path, PathBuf};
use std::process::Command;

/// What a case expects on stderr: invalid input (exit 2: the command line, a config or
/// a parameter the program cannot run with), a failure doing what was asked (exit 1),
/// or a note on a run that goes on.
enum Expect {
    Usage(&'static str),
    Error(&'static str),
    Recovers(&'static str),
}
use Expect::{Error, Recovers, Usage};

struct Case {
    name: &'static str,
    /// Files to write into the case's directory first: (name, contents).
    files: &'static [(&'static str, &'static str)],
    /// Arguments; `@` stands for the case's directory.
    args: &'static [&'static str],
    expect: Expect,
    /// Run before the case, in its directory (e.g. to make a finished run).
    setup: Option<fn(&Path)>,
}

const SMALL: &str = "lattice = [6, 6]\nt_end = 20\nsample_every = 5\n";

/// `simulate` of a small config in `dir`, into `dir/out`, checkpointing every 100 steps,
/// with an optional kill point.
fn simulate_small(dir: &Path, out: &str, kill_at: Option<&str>) -> std::process::Output {
    std::fs::write(dir.join("small.toml"), SMALL).unwrap();
    let mut c = Command::new(env!("CARGO_BIN_EXE_cellsort"));
    c.args([
        "simulate",
        "--config",
        "small.toml",
        "--out",
        out,
        "--checkpoint-every",
        "100",
    ])
    .current_dir(dir);
    if let Some(point) = kill_at {
        c.env("CELLSORT_KILL_AT", point);
    }
    c.output().unwrap()
}

/// An unfinished run with checkpoints: killed in its 5th checkpoint write.
fn unfinished(dir: &Path) {
    assert!(!simulate_small(dir, "run", Some("torn:5")).status.success());
    assert!(dir.join("run/checkpoint.json").exists());
}

fn corrupt_both_checkpoints(dir: &Path) {
    unfinished(dir);
    for name in ["checkpoint.json", "checkpoint.prev.json"] {
        std::fs::write(dir.join("run").join(name), "cellsort checkpoint 00\n{}").unwrap();
    }
}

fn finished(dir: &Path) {
    let o = simulate_small(dir, "done", None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn cached(dir: &Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_cellsort"))
        .args([
            "figure", "fig1c", "--scale", "smoke", "--cache", "cache", "--out", "figs",
        ])
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(o.status.success());
    let runs = dir.join("cache/runs");
    let entry = std::fs::read_dir(&runs).unwrap().next().unwrap().unwrap().path();
    std::fs::write(entry.join("timeseries.csv"), "t,si\n0,0.5\n").unwrap();
}

/// A job manifest for fig1c's 3 smoke runs, copied to `m.json` beside the cache.
fn manifest(dir: &Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_cellsort"))
        .args(["slurm", "fig1c", "--scale", "smoke", "--cache", "cache", "--dry-run"])
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let job = std::fs::read_dir(dir.join("cache/slurm"))
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    std::fs::copy(job.join("manifest.json"), dir.join("m.json")).unwrap();
}

fn manifest_of_another_version(dir: &Path) {
    manifest(dir);
    let text = std::fs::read_to_string(dir.join("m.json")).unwrap();
    let older = text.replace(
        &format!("\"model_version\": {}", cellsort::MODEL_VERSION),
        "\"model_version\": 1",
    );
    assert_ne!(text, older);
    std::fs::write(dir.join("m.json"), older).unwrap();
}

fn manifest_without_runs(dir: &Path) {
    manifest(dir);
    let text = std::fs::read_to_string(dir.join("m.json")).unwrap();
    let mut m: serde_json::Value = serde_json::from_str(&text).unwrap();
    m["runs"] = serde_json::json!([]);
    std::fs::write(dir.join("m.json"), m.to_string()).unwrap();
}

fn manifest_without_its_cache(dir: &Path) {
    manifest(dir);
    std::fs::remove_dir_all(dir.join("cache")).unwrap();
}

/// An `sbatch` (first on the case's PATH) that refuses the job.
fn failing_sbatch(dir: &Path) {
    use std::os::unix::fs::PermissionsExt;
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let sbatch = bin.join("sbatch");
    std::fs::write(
        &sbatch,
        "#!/bin/sh\necho 'sbatch: error: invalid partition specified: nosuch' >&2\nexit 1\n",
    )
    .unwrap();
    std::fs::set_permissions(&sbatch, std::fs::Permissions::from_mode(0o755)).unwrap();
}

fn cases() -> Vec<Case> {
    let case = |name, files, args, expect| Case {
        name,
        files,
        args,
        expect,
        setup: None,
    };
    vec![
        case(
            "unknown experiment",
            &[],
            &["figure", "fig9z"],
            Usage("unknown experiment `fig9z`"),
        ),
        case(
            "a very long unknown experiment name, quoted short",
            &[],
            &["figure", "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa"],
            Usage("unknown experiment `aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa…`"),
        ),
        case(
            "a figure --out that is a file",
            &[("file", "")],
            &["figure", "fig1c", "--scale", "smoke", "--cache", "@/c", "--out", "@/file"],
            Usage("`--out`: "),
        ),
        case(
            "a figure --cache that is a file",
            &[("file", "")],
            &["figure", "fig1c", "--scale", "smoke", "--cache", "@/file", "--out", "@/o"],
            Usage("`--cache`: "),
        ),
        case(
            "--replace without --out",
            &[],
            &["figure", "fig1c", "--scale", "smoke", "--cache", "@/c", "--replace"],
            Usage("`--replace`: needs --out DIR"),
        ),
        case(
            "a simulate --out that is a file",
            &[("file", ""), ("c.toml", SMALL)],
            &["simulate", "--config", "@/c.toml", "--out", "@/file"],
            Usage("is a file, not a directory"),
        ),
        case(
            "a lattice of three numbers",
            &[("c.toml", "lattice = [4, 4, 4]\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("expected [nx, ny], two numbers, not 3 of them"),
        ),
        case(
            "a lattice too large to hold",
            &[("c.toml", "lattice = [100000, 100000]\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("more than 16777216 cells"),
        ),
        case(
            "more steps than a run can count",
            &[("c.toml", "lattice = [4, 4]\nt_end = 1e300\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("more than a run can count exactly"),
        ),
        case(
            "export of a directory that does not exist",
            &[],
            &["export", "@/nowhere"],
            Usage("nowhere does not exist"),
        ),
        case(
            "unknown scale",
            &[],
            &["figure", "fig1d", "--scale", "huge"],
            Usage("invalid value 'huge'"),
        ),
        case(
            "an experiment with no check at the check scale",
            &[],
            &["figure", "s1", "--scale", "larger", "--cache", "@/c", "--out", "@/o"],
            Usage("s1 has no runs at scale larger: no check: it judges no claim"),
        ),
        case(
            "verify an experiment with no check at the check scale",
            &[],
            &["verify", "s5", "--scale", "longer"],
            Usage("s5 has no runs at scale longer: no check:"),
        ),
        case("unknown command", &[], &["simulat"], Usage("unrecognized subcommand")),
        case(
            "unknown flag",
            &[],
            &["simulate", "--out", "@/o", "--bogus"],
            Usage("'--bogus'"),
        ),
        case(
            "unknown config key",
            &[("c.toml", "zeta_extensil = 0.2\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("unknown field `zeta_extensil`"),
        ),
        case(
            "config value of the wrong type",
            &[("c.toml", "lattice = \"big\"\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("invalid type"),
        ),
        case(
            "a number given as text",
            &[("c.toml", "t_end = \"long\"\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("`t_end = \"long\"`"),
        ),
        case(
            "config not TOML",
            &[("c.toml", "lattice = [6, 6\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("c.toml"),
        ),
        case(
            "dt = 0",
            &[("c.toml", "dt = 0\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("`dt`"),
        ),
        case(
            "dt < 0",
            &[("c.toml", "dt = -0.01\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("`dt`"),
        ),
        case(
            "p0 = 0",
            &[("c.toml", "p0 = 0\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("`p0`"),
        ),
        case(
            "ℓ'_T1 < ℓ_T1",
            &[("c.toml", "t1_new_length = 0.005\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("`t1_new_length`"),
        ),
        case(
            "odd lattice rows",
            &[("c.toml", "lattice = [8, 7]\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("must be even"),
        ),
        case(
            "t_end < 0",
            &[("c.toml", "t_end = -5\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("`t_end`"),
        ),
        case(
            "sample_every = 0",
            &[("c.toml", "sample_every = 0\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("`sample_every`"),
        ),
        case(
            "non-finite activity",
            &[("c.toml", "zeta_extensile = nan\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("`zeta_extensile`: NaN is not a finite number"),
        ),
        case(
            "perturbation out of range",
            &[("c.toml", "perturbation = 0.7\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("`perturbation`"),
        ),
        case(
            "unreadable config",
            &[],
            &["simulate", "--config", "@/missing.toml", "--out", "@/o"],
            Usage("missing.toml: cannot read it: No such file"),
        ),
        case(
            "unwritable output",
            &[("file", ""), ("c.toml", SMALL)],
            &["simulate", "--config", "@/c.toml", "--out", "@/file/o"],
            Error("file/o"),
        ),
        case("--jobs 0", &[], &["figure", "fig1c", "--jobs", "0"], Usage("`--jobs`")),
        case(
            "--seeds 0",
            &[],
            &["figure", "fig1c", "--seeds", "0", "--cache", "@/c"],
            Usage("`--seeds`"),
        ),
        case(
            "--checkpoint-every 0",
            &[("c.toml", SMALL)],
            &["simulate", "--config", "@/c.toml", "--out", "@/o", "--checkpoint-every", "0"],
            Usage("`--checkpoint-every`"),
        ),
        case("bench --steps 0", &[], &["bench", "--steps", "0"], Usage("`--steps`")),
        case(
            "an unknown kernel",
            &[],
            &["--kernel", "sse9", "bench"],
            Usage("'sse9' for '--kernel"),
        ),
        case(
            "bench --repeats 0",
            &[],
            &["bench", "--repeats", "0"],
            Usage("`--repeats`"),
        ),
        case(
            "verify an unknown experiment",
            &[],
            &["verify", "nosuch"],
            Usage("unknown experiment `nosuch`"),
        ),
        case("verify --jobs 0", &[], &["verify", "--jobs", "0"], Usage("`--jobs`")),
        case("verify --seeds 0", &[], &["verify", "fig1c", "--seeds", "0"], Usage("`--seeds`")),
        case(
            "verify all --seeds K where no figure was made with them",
            &[],
            &["verify", "--scale", "larger", "--seeds", "3", "--figures", "@"],
            Usage("holds no claims file of any experiment"),
        ),
        case(
            "bench with odd rows",
            &[],
            &["bench", "--side", "7"],
            Usage("must be even"),
        ),
        case(
            "bench with a new junction shorter than the threshold",
            &[],
            &["bench", "--t1-threshold", "0.02"],
            Usage("0.011 is shorter than t1_threshold = 0.02"),
        ),
        case(
            "bench with a T1 threshold that is not a number",
            &[],
            &["bench", "--t1-threshold", "nan"],
            Usage("t1_threshold"),
        ),
        case(
            "verify without figures",
            &[],
            &["verify", "fig1c", "--figures", "@/nowhere"],
            Error("nowhere"),
        ),
        case(
            "export of a directory that is no run",
            &[],
            &["export", "@", "--vtp"],
            Usage("is not a finished run"),
        ),
        case(
            "export of no run, without a format (VTP is the default)",
            &[],
            &["export", "@"],
            Usage("is not a finished run"),
        ),
        case("figure without a name", &[], &["figure"], Usage("`cellsort list` shows every experiment")),
        case(
            "simulate without a config",
            &[],
            &["simulate", "--out", "@/o"],
            Usage("simulate needs a run config: --config FILE"),
        ),
        case(
            "figure --out into a directory holding figure results",
            &[("figs/fig1d.claims.json", "{}")],
            &["figure", "fig1d", "--scale", "smoke", "--out", "@/figs"],
            Usage("add --replace"),
        ),
        case(
            "report without figures",
            &[],
            &["report", "--figures", "@/nowhere"],
            Usage("`--figures`"),
        ),
        case(
            "report over a torn claims file",
            &[("fig1d.claims.json", "{\"experiment\": ")],
            &["report", "--figures", "@"],
            Error("fig1d.claims.json: not a claims file"),
        ),
        case(
            "a misspelt experiment",
            &[],
            &["figure", "fig1x", "--scale", "smoke", "--out", "@/o"],
            Usage("did you mean `fig1a`?"),
        ),
        case(
            "report into a docs directory that is not there",
            &[],
            &["report", "--figures", "@", "--docs", "@/nowhere"],
            Usage("`--docs`"),
        ),
        case(
            "rejudge of an experiment that does not exist",
            &[],
            &["rejudge", "fig9", "--figures", "@"],
            Usage("fig9"),
        ),
        case(
            "rejudge of a figure not made",
            &[],
            &["rejudge", "fig1d", "--figures", "@"],
            Error("fig1d"),
        ),
        case(
            "rejudge of a claims file made by other code",
            &[
                ("fig1c.csv", "run\n"),
                (
                    "fig1c.claims.json",
                    "{\"experiment\": \"fig1c\", \"caption\": \"\", \"scale\": \"reduced\", \"scale_note\": \"\",                      \"claims\": [], \"runs\": []}",
                ),
            ],
            &["rejudge", "fig1c", "--figures", "@"],
            Error("fig1c"),
        ),
        case(
            "a diverging run",
            &[(
                "c.toml",
                "lattice = [6, 6]\nt_end = 200\ndt = 0.1\nzeta_extensile = 40\nzeta_contractile = -40\n",
            )],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Error("run stopped at step"),
        ),
        Case {
            setup: Some(finished),
            ..case(
                "a finished run directory",
                &[],
                &["simulate", "--config", "@/small.toml", "--out", "@/done"],
                Usage("already holds finished results"),
            )
        },
        Case {
            setup: Some(unfinished),
            ..case(
                "a checkpoint of another config",
                &[(
                    "other.toml",
                    "lattice = [6, 6]\nt_end = 20\nsample_every = 5\nseed = 2\n",
                )],
                &["simulate", "--config", "@/other.toml", "--out", "@/run"],
                Error("a checkpoint of another run"),
            )
        },
        Case {
            setup: Some(corrupt_both_checkpoints),
            ..case(
                "corrupt checkpoints",
                &[],
                &["simulate", "--config", "@/small.toml", "--out", "@/run"],
                Recovers("no usable checkpoint: starting again from t = 0"),
            )
        },
        Case {
            setup: Some(manifest),
            ..case(
                "a manifest index out of range",
                &[],
                &["run-one", "--manifest", "@/m.json", "--index", "3"],
                Usage("3 is out of range: the manifest has 3 runs (indices 0 to 2)"),
            )
        },
        Case {
            setup: Some(manifest_of_another_version),
            ..case(
                "a manifest of another model version",
                &[],
                &["run-one", "--manifest", "@/m.json", "--index", "0"],
                Error("written by model version 1"),
            )
        },
        Case {
            setup: Some(manifest_without_its_cache),
            ..case(
                "a manifest whose cache is gone",
                &[],
                &["run-one", "--manifest", "@/m.json", "--index", "0"],
                Error("does not exist"),
            )
        },
        Case {
            setup: Some(manifest_without_runs),
            ..case(
                "a manifest without runs",
                &[],
                &["run-one", "--manifest", "@/m.json", "--index", "0"],
                Error("lists no runs"),
            )
        },
        case(
            "cluster_cells without a cluster",
            &[("c.toml", "cluster_cells = 10\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("`cluster_cells`: needs initial = \"cluster\""),
        ),
        case(
            "a file that is not a manifest",
            &[("m.json", "{\"runs\": 3}")],
            &["run-one", "--manifest", "@/m.json", "--index", "0"],
            Error("not a cellsort manifest"),
        ),
        Case {
            setup: Some(failing_sbatch),
            ..case(
                "sbatch failing",
                &[],
                &["slurm", "fig1c", "--scale", "smoke", "--cache", "@/cache"],
                Error("sbatch failed (exit status: 1): sbatch: error: invalid partition"),
            )
        },
        case(
            "an unknown initial condition",
            &[("c.toml", "initial = \"ring\"\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("unknown variant `ring`, expected one of"),
        ),
        case(
            "a cluster as big as the tissue",
            &[(
                "c.toml",
                "lattice = [8, 8]\ninitial = \"cluster\"\ncluster_cells = 64\n",
            )],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("`cluster_cells`"),
        ),
        case(
            "polar cells pushed apart without a pair",
            &[("c.toml", "polar_alpha = 0.1\npolar_angle = \"apart\"\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("`polar_angle`"),
        ),
        case(
            "a stop when apart without a pair",
            &[("c.toml", "initial = \"cluster\"\nstop_when_apart = true\n")],
            &["simulate", "--config", "@/c.toml", "--out", "@/o"],
            Usage("`stop_when_apart`: watches a pair: it needs initial = \"pair\""),
        ),
        case(
            "a bad Slurm time",
            &[],
            &["slurm", "fig1d", "--time", "1:2:3:4", "--cache", "@/c", "--dry-run"],
            Usage("`--time`"),
        ),
        case(
            "status of a missing cache",
            &[],
            &["status", "fig1d", "--cache", "@/nowhere"],
            Usage("nowhere: no run cache here (--cache)"),
        ),
        case(
            "a full-scale figure with runs missing",
            &[],
            &["figure", "fig1d", "--scale", "full", "--cache", "@/c"],
            Error("150 of 150 runs of fig1d at scale full are not in the cache"),
        ),
        Case {
            setup: Some(cached),
            ..case(
                "a corrupt cache entry",
                &[],
                &[
                    "figure", "fig1c", "--scale", "smoke", "--cache", "@/cache", "--out", "@/figs2",
                ],
                Recovers("does not match its recorded sha256"),
            )
        },
    ]
}

#[test]
fn every_bad_input_gets_one_line_naming_it() {
    let scratch = tempfile::Builder::new()
        .prefix("cellsort-bad-input-")
        .tempdir()
        .unwrap();
    let root = scratch.path();
    let cases = cases();
    assert!(cases.len() >= 20);
    eprintln!("{} bad inputs", cases.len());
    let mut failures = Vec::new();
    for (i, case) in cases.iter().enumerate() {
        let dir: PathBuf = root.join(i.to_string());
        std::fs::create_dir_all(&dir).unwrap();
        for (name, text) in case.files {
            let path = dir.join(name);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, text).unwrap();
        }
        if let Some(setup) = case.setup {
            setup(&dir);
        }
        let finished_before = std::fs::read(dir.join("done/run.json")).ok();
        let args: Vec<String> = case
            .args
            .iter()
            .map(|a| a.replace('@', dir.to_str().unwrap()))
            .collect();
        // A case's own programs (a fake sbatch) come first on its PATH.
        let path = format!(
            "{}:{}",
            dir.join("bin").display(),
            std::env::var("PATH").unwrap_or_default()
        );
        let o = Command::new(env!("CARGO_BIN_EXE_cellsort"))
            .args(&args)
            .env("PATH", path)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
        let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
        let problem = match &case.expect {
            _ if stderr.contains("panicked") => Some("it panicked".to_string()),
            Usage(text) if o.status.code() != Some(2) => Some(format!("exit {:?}, expected 2 ({text})", o.status)),
            Error(text) if o.status.code() != Some(1) => Some(format!("exit {:?}, expected 1 ({text})", o.status)),
            Usage(_) | Error(_) if lines.len() != 1 || !lines[0].starts_with("error: ") => {
                Some("not one `error:` line".into())
            }
            Usage(text) | Error(text) if !stderr.contains(text) => Some(format!("does not say {text:?}")),
            Recovers(text) if !o.status.success() || !stderr.contains(text) => {
                Some(format!("expected success saying {text:?}"))
            }
            _ => None,
        };
        if let Some(problem) = problem {
            failures.push(format!("{}: {problem}; stderr: {stderr}", case.name));
        }
        if let Some(before) = finished_before {
            assert_eq!(
                std::fs::read(dir.join("done/run.json")).unwrap(),
                before,
                "{}",
                case.name
            );
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}
