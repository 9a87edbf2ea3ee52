//! The cluster path on a real Slurm: a one-node cluster (tests/slurm/local-cluster.sh:
//! munged, slurmctld and slurmd on 127.0.0.1), fig1d at the smoke scale submitted as a
//! job array through `cellsort slurm`, one task requeued in the middle of its run (it
//! resumes from its checkpoint), and the figure assembled from the shared cache equal
//! to the one made on this machine. Skipped, saying so, where there is no `sbatch` or
//! the test is not root (the daemons need it); `.ci/run` installs Slurm.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

const SCRIPT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/slurm/local-cluster.sh");

/// The cluster, stopped (exactly the daemons it started) when dropped.
struct Cluster {
    dir: PathBuf,
    conf: String,
}

impl Cluster {
    fn start(dir: &Path) -> Cluster {
        let o = Command::new(SCRIPT)
            .args(["start", dir.to_str().unwrap()])
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&o.stdout);
        let conf = stdout
            .lines()
            .find_map(|l| l.strip_prefix("SLURM_CONF="))
            .map(str::to_string);
        let cluster = Cluster {
            dir: dir.into(),
            conf: conf.clone().unwrap_or_default(),
        };
        assert!(
            o.status.success() && conf.is_some(),
            "the cluster did not start: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        cluster
    }

    /// A Slurm client command against this cluster.
    fn client(&self, program: &str, args: &[&str]) -> Output {
        Command::new(program)
            .args(args)
            .env("SLURM_CONF", &self.conf)
            .output()
            .unwrap()
    }

    /// `squeue`'s state of array task `task` (e.g. `7_3`), or None once it is gone.
    fn state(&self, task: &str) -> Option<String> {
        let o = self.client("squeue", &["-h", "-r", "-o", "%i %T"]);
        String::from_utf8_lossy(&o.stdout)
            .lines()
            .find_map(|l| l.strip_prefix(&format!("{task} ")).map(str::to_string))
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let o = Command::new(SCRIPT)
            .args(["stop", self.dir.to_str().unwrap()])
            .output()
            .unwrap();
        eprintln!("{}", String::from_utf8_lossy(&o.stderr).trim());
    }
}

fn cellsort(args: &[&str], conf: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cellsort"))
        .args(args)
        .env("SLURM_CONF", conf)
        .output()
        .unwrap()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn wait_for(what: &str, timeout: Duration, mut done: impl FnMut() -> bool) {
    let start = Instant::now();
    while !done() {
        assert!(
            start.elapsed() < timeout,
            "timed out after {timeout:?} waiting for {what}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn skip_reason() -> Option<&'static str> {
    let found = |p: &str| {
        Command::new("sh")
            .args(["-c", &format!("command -v {p}")])
            .output()
            .is_ok_and(|o| o.status.success())
    };
    if !found("sbatch") {
        return Some("no sbatch on PATH (Debian: slurmctld slurmd slurm-client munge)");
    }
    let uid = Command::new("id")
        .arg("-u")
        .output()
        .map(|o| text(&o.stdout))
        .unwrap_or_default();
    if uid.trim() != "0" {
        return Some("not root (the Slurm daemons need it)");
    }
    None
}

#[test]
fn a_job_array_on_a_real_slurm_resumes_a_requeued_task_and_gives_the_local_figure() {
    if let Some(why) = skip_reason() {
        eprintln!("skipped: {why}");
        return;
    }
    let started = Instant::now();
    let scratch = tempfile::Builder::new().prefix("cellsort-slurm-").tempdir().unwrap();
    let root = scratch.path();
    let cluster = Cluster::start(&root.join("cluster"));
    let conf = cluster.conf.clone();
    let cache = root.join("cache");
    let cache_arg = cache.to_str().unwrap();

    // Checkpoints every 5 steps make each smoke run last long enough to be caught.
    let o = cellsort(
        &[
            "slurm",
            "fig1d",
            "--scale",
            "smoke",
            "--cache",
            cache_arg,
            "--checkpoint-every",
            "5",
            "--time",
            "10:00",
        ],
        &conf,
    );
    assert!(o.status.success(), "cellsort slurm: {}", text(&o.stderr));
    let job = text(&o.stdout).trim().to_string();
    assert!(
        job.bytes().all(|b| b.is_ascii_digit()) && !job.is_empty(),
        "job id `{job}`"
    );
    let job_dir = std::fs::read_dir(cache.join("slurm"))
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(job_dir.join("manifest.json")).unwrap()).unwrap();
    let keys: Vec<String> = manifest["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["key"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(keys.len(), 12, "fig1d's smoke grid: 2 × 2 points × 3 replicates");

    // Requeue a task that is running and has written a checkpoint.
    let mut requeued = None;
    wait_for("a running task with a checkpoint", Duration::from_secs(300), || {
        for (i, key) in keys.iter().enumerate() {
            let task = format!("{job}_{i}");
            let checkpointed = cache.join("partial").join(key).join("checkpoint.json").exists();
            if checkpointed && cluster.state(&task).as_deref() == Some("RUNNING") {
                let o = cluster.client("scontrol", &["requeue", &task]);
                assert!(o.status.success(), "scontrol requeue: {}", text(&o.stderr));
                requeued = Some((i, task));
                return true;
            }
        }
        false
    });
    let (index, task) = requeued.unwrap();
    eprintln!("requeued task {task} in the middle of its run");
    // Slurm holds a requeued job back for two minutes; let it go again now.
    wait_for("the requeued task to be pending", Duration::from_secs(60), || {
        cluster.state(&task).as_deref() == Some("PENDING")
    });
    let o = cluster.client("scontrol", &["update", &format!("JobId={task}"), "StartTime=now"]);
    assert!(o.status.success(), "scontrol update: {}", text(&o.stderr));

    let o = cellsort(&["status", "fig1d", "--scale", "smoke", "--cache", cache_arg], &conf);
    assert!(o.status.success(), "status: {}", text(&o.stderr));
    eprintln!("{}", text(&o.stdout));

    wait_for("the job array to finish", Duration::from_secs(900), || {
        let o = cluster.client("squeue", &["-h", "-j", &job]);
        o.status.success() && text(&o.stdout).trim().is_empty()
    });
    let log = std::fs::read_to_string(job_dir.join("logs").join(format!("{job}_{index}.log"))).unwrap();
    assert!(log.contains("DUE TO JOB REQUEUE"), "{log}");
    assert!(
        log.contains("resuming from checkpoint"),
        "the requeued task did not resume from its checkpoint:\n{log}"
    );
    let o = cellsort(&["status", "fig1d", "--scale", "smoke", "--cache", cache_arg], &conf);
    let status = text(&o.stdout);
    assert!(status.contains("    12 finished"), "{status}");

    // The figure from the cluster's cache, without computing anything, equals the one
    // made here from scratch.
    let figure = |cache: &Path, out: &Path| {
        let (cache, out) = (cache.to_str().unwrap(), out.to_str().unwrap());
        let o = cellsort(
            &["figure", "fig1d", "--scale", "smoke", "--cache", cache, "--out", out],
            &conf,
        );
        assert!(o.status.success(), "figure: {}", text(&o.stderr));
        text(&o.stderr)
    };
    let (cluster_out, local_out) = (root.join("from-cluster"), root.join("local"));
    let made = figure(&cache, &cluster_out);
    assert!(made.contains("12 cached, 0 to compute"), "{made}");
    figure(&root.join("local-cache"), &local_out);
    let csv = |dir: &Path| std::fs::read(dir.join("fig1d.csv")).unwrap();
    assert_eq!(
        csv(&cluster_out),
        csv(&local_out),
        "the cluster's fig1d.csv differs from the local one"
    );
    drop(cluster);
    eprintln!("slurm test: {:.1} s", started.elapsed().as_secs_f64());
}
