//! Running many simulations: a content-addressed cache of finished runs and a parallel
//! executor. A run's key is the sha256 of the model version and its resolved config
//! (which includes the seed), so a second request for the same run is a cache hit and
//! a changed parameter re-runs only what changed. An edit that alters results bumps the
//! model version, which the determinism guard enforces (`run::check_model_version`,
//! checked before the cache is used). A run in progress lives in `partial/<key>/`,
//! checkpointed, so an interrupted sweep resumes each run where it stopped. This module
//! owns the cache directory; it never touches figure outputs.
//!
//! **Invariant:** an entry is used only if its run.json names the same config and its
//! data files match the sha256 recorded there; otherwise it is set aside and re-run.
//! **Invariant:** a partial run is computed by one process at a time (a lock file
//! beside it, released by the OS when its holder dies).

pub mod slurm;

use crate::error::{Error, Result};
use crate::run::{
    self, read_samples, RunConfig, RunOptions, RunRecord, Sample, TissueState, DATA_FILES, MODEL_VERSION,
};
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::collections::HashMap;
use std::io::IsTerminal;
use std::path::PathBuf;

/// A finished run, read back from the cache.
#[derive(Debug, Clone)]
pub struct RunData {
    pub key: String,
    pub record: RunRecord,
    pub samples: Vec<Sample>,
    pub initial_state: TissueState,
    pub final_state: TissueState,
    /// The recorded tissue states (`snapshot_every`), in time order; none by default.
    pub snapshots: Vec<TissueState>,
}

impl RunData {
    pub fn config(&self) -> &RunConfig {
        &self.record.config
    }
}

/// "1 run", "2 runs": `n` and the noun, plural but for one (for the messages).
pub(crate) fn counted(n: usize, noun: &str) -> String {
    format!("{n} {noun}{}", if n == 1 { "" } else { "s" })
}

/// The cache key of a run: the model version and the resolved config.
pub fn run_key(config: &RunConfig) -> String {
    run::sha256_hex(format!("model {MODEL_VERSION}\n{}", config.canonical_json()).as_bytes())
}

/// Runs the determinism guard once per process: a build whose results differ from
/// its model version's must not read or write the cache.
fn guard() -> Result<()> {
    static CHECKED: std::sync::OnceLock<std::result::Result<(), String>> = std::sync::OnceLock::new();
    CHECKED
        .get_or_init(|| run::check_model_version().map_err(|e| e.to_string()))
        .clone()
        .map_err(|message| Error::Refused { message })
}

/// Where a run of the cache stands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RunProgress {
    Finished,
    /// Being computed by some process; `t` is its last row's time, if any.
    Running {
        t: Option<f64>,
    },
    /// Started, and no process is on it now (it resumes from its checkpoint).
    Interrupted {
        t: Option<f64>,
    },
    Missing,
}

/// The cache of finished runs, one directory per key.
#[derive(Debug, Clone)]
pub struct Cache {
    root: PathBuf,
    options: RunOptions,
}

/// Why a cache entry was not used.
enum Miss {
    Absent,
    Invalid(String),
}

impl Cache {
    pub fn new(root: impl Into<PathBuf>) -> Self {
        Cache {
            root: root.into(),
            options: RunOptions::default(),
        }
    }

    /// How the runs it computes checkpoint (results do not depend on it).
    pub fn with_options(self, options: RunOptions) -> Self {
        Cache { options, ..self }
    }

    pub fn entry(&self, key: &str) -> PathBuf {
        self.root.join("runs").join(key)
    }

    fn load(&self, key: &str, config: &RunConfig) -> std::result::Result<RunData, Miss> {
        let dir = self.entry(key);
        let record_path = dir.join("run.json");
        if !dir.exists() {
            return Err(Miss::Absent);
        }
        let invalid = |m: String| Miss::Invalid(m);
        if !record_path.exists() {
            return Err(invalid("no run.json".into()));
        }
        let text = std::fs::read_to_string(&record_path).map_err(|e| invalid(e.to_string()))?;
        let record: RunRecord = serde_json::from_str(&text).map_err(|e| invalid(format!("run.json: {e}")))?;
        if &record.config != config || run_key(&record.config) != key {
            return Err(invalid("run.json holds a different config than its key says".into()));
        }
        if let Some(name) = DATA_FILES.iter().find(|n| !record.files_sha256.contains_key(**n)) {
            return Err(invalid(format!("no sha256 for {name}")));
        }
        for (name, expected) in &record.files_sha256 {
            let actual = run::file_sha256(&dir.join(name)).map_err(|e| invalid(e.to_string()))?;
            if &actual != expected {
                return Err(invalid(format!("{name} does not match its recorded sha256")));
            }
        }
        let samples = read_samples(&dir.join("timeseries.csv")).map_err(|e| invalid(e.to_string()))?;
        let state = |name: &str| TissueState::load(&dir.join(name)).map_err(|e| invalid(e.to_string()));
        let (initial_state, final_state) = (state("initial_state.json")?, state("final_state.json")?);
        // The record's digest is the final state's (a run.json edited or written by a
        // bug would otherwise pass its digest on to every claims file).
        let digest = final_state
            .to_tissue()
            .map(|t| run::tissue_digest(&t))
            .map_err(|e| invalid(format!("final_state.json: {e}")))?;
        if digest != record.final_state_sha256 {
            return Err(invalid(
                "final_state.json is not the state whose sha256 run.json records".into(),
            ));
        }
        let snapshots = record
            .snapshot_files()
            .into_iter()
            .map(state)
            .collect::<std::result::Result<_, _>>()?;
        Ok(RunData {
            key: key.to_string(),
            record,
            samples,
            initial_state,
            final_state,
            snapshots,
        })
    }

    /// Moves an invalid entry out of the way (kept for inspection, never deleted).
    fn set_aside(&self, key: &str) -> Result<PathBuf> {
        let from = self.entry(key);
        let stamp = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        let to = self
            .root
            .join("invalid")
            .join(format!("{key}-{stamp}-{}", std::process::id()));
        std::fs::create_dir_all(to.parent().unwrap()).map_err(|e| Error::io(&to, e))?;
        std::fs::rename(&from, &to).map_err(|e| Error::io(&from, e))?;
        Ok(to)
    }

    /// Runs one config and stores it under its key. The run lives in `partial/<key>/`
    /// (checkpointed: a run interrupted earlier continues from its last checkpoint)
    /// and is renamed into place when finished, so an entry is always complete.
    fn compute(&self, key: &str, config: &RunConfig, progress: &ProgressBar) -> Result<()> {
        let partial = self.root.join("partial");
        std::fs::create_dir_all(&partial).map_err(|e| Error::io(&partial, e))?;
        let lock_path = partial.join(format!("{key}.lock"));
        let lock = std::fs::File::create(&lock_path).map_err(|e| Error::io(&lock_path, e))?;
        // Another process computing the same run: wait for it, then use its entry.
        lock.lock().map_err(|e| Error::io(&lock_path, e))?;
        if self.load(key, config).is_ok() {
            return Ok(());
        }
        let work = partial.join(key);
        // A run finished but not yet moved into place (killed in between) is moved now.
        if !work.join("run.json").exists() {
            let options = run::RunOptions {
                record_prefix: true,
                ..self.options
            };
            run::run_in_dir(&work, config, options, progress)?;
        }
        let dest = self.entry(key);
        std::fs::create_dir_all(dest.parent().unwrap()).map_err(|e| Error::io(&dest, e))?;
        if dest.exists() {
            self.set_aside(key)?;
        }
        std::fs::rename(&work, &dest).map_err(|e| Error::io(&dest, e))?;
        // Safe while holding the lock: a process waiting on it finds the entry.
        std::fs::remove_file(&lock_path).map_err(|e| Error::io(&lock_path, e))
    }

    /// Runs one config into the cache unless it is there already (then `Ok(false)`):
    /// what a cluster task does. Resumes a run interrupted earlier, and waits for
    /// another process computing the same run.
    pub fn ensure_one(&self, config: &RunConfig, progress: &ProgressBar) -> Result<bool> {
        guard()?;
        let key = run_key(config);
        if self.lookup(&key, config)?.is_some() {
            return Ok(false);
        }
        self.compute(&key, config, progress)?;
        Ok(true)
    }

    /// The valid entry of `key`, if any; an invalid one is set aside (and said so), to
    /// be re-run.
    fn lookup(&self, key: &str, config: &RunConfig) -> Result<Option<RunData>> {
        match self.load(key, config) {
            Ok(data) => Ok(Some(data)),
            Err(Miss::Absent) => Ok(None),
            Err(Miss::Invalid(why)) => {
                let moved = self.set_aside(key)?;
                eprintln!(
                    "cache entry {key} is invalid ({why}); moved to {} and re-running",
                    moved.display()
                );
                Ok(None)
            }
        }
    }

    /// Where a run stands, from the files alone (nothing is hash-checked; a partial
    /// run's lock is only tried, to see whether some process holds it).
    pub fn progress_of(&self, config: &RunConfig) -> RunProgress {
        let key = run_key(config);
        if self.entry(&key).join("run.json").exists() {
            return RunProgress::Finished;
        }
        let partial = self.root.join("partial");
        let work = partial.join(&key);
        if !work.exists() {
            return RunProgress::Missing;
        }
        let t = read_samples(&work.join("timeseries.csv"))
            .ok()
            .and_then(|rows| rows.last().map(|r| r.t));
        // The computing process holds the lock; a free lock means nobody is on it.
        // Opened for writing (never created): on NFS an exclusive lock needs a writable
        // descriptor, else it fails for another reason than "held".
        let held = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .open(partial.join(format!("{key}.lock")))
            .is_ok_and(|f| matches!(f.try_lock(), Err(std::fs::TryLockError::WouldBlock)));
        if held {
            RunProgress::Running { t }
        } else {
            RunProgress::Interrupted { t }
        }
    }

    /// Makes sure every config has a valid entry (running the missing ones on `jobs`
    /// threads with progress on stderr) and returns them all, in the given order.
    pub fn ensure(&self, configs: &[RunConfig], jobs: usize, show_progress: bool) -> Result<Vec<RunData>> {
        guard()?;
        let keys: Vec<String> = configs.iter().map(run_key).collect();
        // Each distinct key is loaded (and hash-checked) once, however many experiments
        // share it.
        let mut found: HashMap<&str, RunData> = HashMap::new();
        let mut missing: Vec<usize> = Vec::new();
        for (i, (key, config)) in keys.iter().zip(configs).enumerate() {
            if found.contains_key(key.as_str()) || missing.iter().any(|&j| keys[j] == *key) {
                continue;
            }
            match self.lookup(key, config)? {
                Some(data) => {
                    found.insert(key, data);
                }
                None => missing.push(i),
            }
        }
        if show_progress {
            eprintln!(
                "{}: {} cached, {} to compute in {}",
                counted(found.len() + missing.len(), "distinct run"),
                found.len(),
                missing.len(),
                self.root.display()
            );
        }
        if !missing.is_empty() {
            self.run_missing(configs, &keys, &missing, jobs, show_progress)?;
            for &i in &missing {
                let data = self.load(&keys[i], &configs[i]).map_err(|m| Error::BadData {
                    path: self.entry(&keys[i]),
                    message: match m {
                        Miss::Absent => "missing right after it was computed".into(),
                        Miss::Invalid(why) => why,
                    },
                })?;
                found.insert(&keys[i], data);
            }
        }
        Ok(keys.iter().map(|key| found[key.as_str()].clone()).collect())
    }

    /// Each run's [`run::Prefix`], kept beside it in the cache (`prefix.json`): recorded
    /// as the run passed it, or, for an entry made before runs recorded it, simulated
    /// once (a fiftieth of the run, on `jobs` threads).
    pub fn prefixes(&self, runs: &[RunData], jobs: usize, show_progress: bool) -> Result<Vec<run::Prefix>> {
        let path = |r: &RunData| self.entry(&r.key).join(run::PREFIX_FILE);
        let kept = |r: &RunData| -> Option<run::Prefix> {
            let text = std::fs::read_to_string(path(r)).ok()?;
            serde_json::from_str(&text)
                .ok()
                .filter(|p: &run::Prefix| p.steps == run::prefix_steps(r.config()))
        };
        let kept: Vec<Option<run::Prefix>> = runs.iter().map(kept).collect();
        let missing = kept.iter().filter(|p| p.is_none()).count();
        if show_progress && missing > 0 {
            eprintln!(
                "{} without a prefix: simulating the first fiftieth of each again",
                counted(missing, "run")
            );
        }
        pool(jobs)?.install(|| {
            runs.par_iter()
                .zip(kept)
                .map(|(r, kept)| match kept {
                    Some(p) => Ok(p),
                    None => {
                        let p = run::prefix(r.config())?;
                        let text = serde_json::to_string_pretty(&p).expect("serialisable");
                        run::write_atomic(&path(r), text.as_bytes())?;
                        Ok(p)
                    }
                })
                .collect()
        })
    }

    fn run_missing(
        &self,
        configs: &[RunConfig],
        keys: &[String],
        missing: &[usize],
        jobs: usize,
        show_progress: bool,
    ) -> Result<()> {
        let total_steps: u64 = missing.iter().map(|&i| configs[i].total_steps()).sum();
        let multi = MultiProgress::new();
        if !show_progress {
            multi.set_draw_target(indicatif::ProgressDrawTarget::hidden());
        }
        let overall = multi.add(ProgressBar::new(total_steps));
        overall.set_style(
            ProgressStyle::with_template("{msg} [{elapsed_precise}] {wide_bar} {percent}% (ETA {eta})")
                .expect("valid template"),
        );
        let done = std::sync::atomic::AtomicUsize::new(0);
        let message = |d: usize| format!("runs {d}/{}", missing.len());
        overall.set_message(message(0));
        // Where no bar can be drawn (a log file, a batch job), one line per finished run.
        let lines = show_progress && !std::io::stderr().is_terminal();
        let results: Vec<Result<()>> = pool(jobs)?.install(|| {
            missing
                .par_iter()
                .map(|&i| {
                    let r = self.compute(&keys[i], &configs[i], &overall);
                    let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                    overall.set_message(message(d));
                    if lines {
                        eprintln!("{}", progress_line(d, missing.len(), overall.elapsed(), overall.eta()));
                    }
                    r
                })
                .collect()
        });
        overall.finish_and_clear();
        results.into_iter().collect()
    }
}

/// A thread pool of `jobs` threads (at least one), for `--jobs`.
pub(crate) fn pool(jobs: usize) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| Error::invalid("--jobs", e.to_string()))
}

/// A finished run's line of progress: `runs 3/15 finished [0:21:05 elapsed, about
/// 1:02:00 to go]` (nothing to go after the last).
fn progress_line(done: usize, total: usize, elapsed: std::time::Duration, eta: std::time::Duration) -> String {
    let clock = |d: std::time::Duration| {
        let s = d.as_secs();
        format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
    };
    if done < total {
        format!(
            "runs {done}/{total} finished [{} elapsed, about {} to go]",
            clock(elapsed),
            clock(eta)
        )
    } else {
        format!("runs {done}/{total} finished [{} elapsed]", clock(elapsed))
    }
}

/// The default cache directory: `$CELLSORT_CACHE`, else `cache/` in the working directory.
pub fn default_cache_dir() -> PathBuf {
    std::env::var_os("CELLSORT_CACHE").map_or_else(|| PathBuf::from("cache"), PathBuf::from)
}

#[cfg(test)]
mod tests {
    use super::{progress_line, run_key, Cache};
    use crate::run::{self, RunConfig};
    use std::time::Duration;

    /// A run made in the cache records its prefix as it passes it: the state a fresh
    /// simulation of the first fiftieth reaches, so `figure` simulates nothing for it;
    /// and recording it leaves the trajectory as it was (the same final state as a run
    /// in memory). An entry whose run.json records another final state is not used.
    #[test]
    fn a_cache_run_records_its_prefix_and_an_entry_must_end_in_its_recorded_state() {
        let config = RunConfig {
            lattice: [6, 6],
            t_end: 130.0,
            sample_every: 10.0,
            seed: 11,
            zeta_first: 0.4,
            zeta_second: -0.8,
            ..RunConfig::default()
        };
        let scratch = tempfile::Builder::new().prefix("cellsort-prefix-").tempdir().unwrap();
        let cache = Cache::new(scratch.path());
        let runs = cache.ensure(std::slice::from_ref(&config), 1, false).unwrap();
        let text = std::fs::read_to_string(cache.entry(&run_key(&config)).join(run::PREFIX_FILE)).unwrap();
        let recorded: run::Prefix = serde_json::from_str(&text).unwrap();
        assert_eq!(recorded, run::prefix(&config).unwrap());
        assert_eq!(recorded.steps, 13000 / 50);
        assert_eq!(cache.prefixes(&runs, 1, false).unwrap(), vec![recorded]);
        let in_memory = run::execute(&config, &indicatif::ProgressBar::hidden()).unwrap();
        assert_eq!(
            runs[0].record.final_state_sha256,
            run::tissue_digest(in_memory.simulation.tissue())
        );
        // A run.json whose final-state digest is not its final state's: set aside and
        // run again, to the same state.
        let record_path = cache.entry(&run_key(&config)).join("run.json");
        let mut record: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&record_path).unwrap()).unwrap();
        record["final_state_sha256"] = "0".repeat(64).into();
        std::fs::write(&record_path, record.to_string()).unwrap();
        let again = cache.ensure(std::slice::from_ref(&config), 1, false).unwrap();
        assert_eq!(again[0].record.final_state_sha256, runs[0].record.final_state_sha256);
        assert_eq!(std::fs::read_dir(scratch.path().join("invalid")).unwrap().count(), 1);
    }

    #[test]
    fn a_progress_line_counts_runs_and_gives_hours_minutes_and_seconds() {
        assert_eq!(
            progress_line(3, 15, Duration::from_secs(21 * 60 + 5), Duration::from_secs(3720)),
            "runs 3/15 finished [0:21:05 elapsed, about 1:02:00 to go]"
        );
        assert_eq!(
            progress_line(15, 15, Duration::from_secs(90_061), Duration::ZERO),
            "runs 15/15 finished [25:01:01 elapsed]"
        );
    }
}
