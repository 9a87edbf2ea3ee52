//! Sending experiments' runs to a Slurm cluster as a job array. `cellsort slurm` writes
//! a manifest (every distinct run, with its cache key and config) and an sbatch script
//! whose task i runs `cellsort run-one --manifest M --index i` into the shared cache.
//! A task is one [`Cache::ensure_one`]: it skips a finished run, resumes an interrupted
//! one from its checkpoint, and — given a time limit — stops with a checkpoint before
//! it (exit [`EXIT_REQUEUE`]), after which the script requeues it. Nothing here
//! computes physics.

use super::{run_key, Cache, RunProgress};
use crate::error::{Error, Result};
use crate::run::{code_version, RunConfig, RunOptions, MODEL_VERSION};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The exit status of a task that stopped before its time limit with a checkpoint
/// (EX_TEMPFAIL): the script requeues it.
pub const EXIT_REQUEUE: u8 = 75;

const FORMAT: &str = "cellsort manifest 1";

/// What a job array runs: task i runs `runs[i]` into `cache`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Manifest {
    pub format: String,
    /// The build that wrote it (for the record: a task accepts a manifest of its own
    /// model version, whose keys are its keys).
    pub code_version: String,
    pub model_version: u32,
    /// The experiments and scale (its name: `reduced`, …) it was written for.
    pub experiments: Vec<String>,
    pub scale: String,
    pub seeds: Option<usize>,
    /// The shared cache (absolute).
    pub cache: PathBuf,
    pub checkpoint_every: Option<u64>,
    /// Seconds after its start at which a task checkpoints and stops (the time limit
    /// less a margin), if a time limit was given.
    pub stop_after_seconds: Option<u64>,
    pub runs: Vec<ManifestRun>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ManifestRun {
    pub key: String,
    pub config: RunConfig,
}

/// How the job array is asked for.
#[derive(Debug, Clone, Default)]
pub struct SlurmOptions {
    pub partition: Option<String>,
    /// Slurm's time format (`MM`, `MM:SS`, `HH:MM:SS`, `D-HH`, `D-HH:MM`, `D-HH:MM:SS`).
    pub time: Option<String>,
    /// Slurm's memory format (`500M`, `2G`, ...).
    pub mem: Option<String>,
    /// At most this many tasks at once (`%P`).
    pub throttle: Option<usize>,
    pub checkpoint_every: Option<u64>,
}

/// A Slurm time limit in seconds.
pub fn parse_time(text: &str) -> Result<u64> {
    let bad = || {
        Error::invalid(
            "--time",
            format!("`{text}` is not a Slurm time (MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS)"),
        )
    };
    let number = |s: &str| -> Result<u64> {
        if s.is_empty() || !s.bytes().all(|b| b.is_ascii_digit()) {
            return Err(bad());
        }
        s.parse().map_err(|_| bad())
    };
    let (days, rest) = match text.split_once('-') {
        Some((d, rest)) => (Some(number(d)?), rest),
        None => (None, text),
    };
    let parts: Vec<u64> = rest.split(':').map(number).collect::<Result<_>>()?;
    // (days, hours, minutes, seconds)
    let [d, h, m, s] = match (days, parts.as_slice()) {
        (None, &[m]) => [0, 0, m, 0],
        (None, &[m, s]) => [0, 0, m, s],
        (None, &[h, m, s]) => [0, h, m, s],
        (Some(d), &[h]) => [d, h, 0, 0],
        (Some(d), &[h, m]) => [d, h, m, 0],
        (Some(d), &[h, m, s]) => [d, h, m, s],
        _ => return Err(bad()),
    };
    let seconds = [(d, 86_400), (h, 3600), (m, 60), (s, 1)]
        .iter()
        .try_fold(0u64, |sum, &(n, unit)| {
            n.checked_mul(unit).and_then(|x| sum.checked_add(x))
        })
        .ok_or_else(|| Error::invalid("--time", format!("`{text}` is too long a time")))?;
    if seconds == 0 {
        return Err(Error::invalid("--time", "must be more than 0"));
    }
    Ok(seconds)
}

/// When a task with this time limit stops: the limit less a twentieth of it, at least
/// 30 s and at most 10 min, and never less than half the limit (startup, the last
/// checkpoint and the requeue fit in the margin).
pub fn stop_after(limit_seconds: u64) -> u64 {
    let margin = (limit_seconds / 20).clamp(30, 600).min(limit_seconds / 2);
    limit_seconds - margin
}

/// Writes `DIR/manifest.json` and `DIR/job.sbatch` for `runs` (distinct configs), DIR
/// a new directory under `CACHE/slurm/`; returns DIR. The cache is made if absent.
pub fn write_job(
    label: &str,
    experiments: Vec<String>,
    (scale, seeds): (&str, Option<usize>),
    runs: &[RunConfig],
    cache: &Path,
    opts: &SlurmOptions,
) -> Result<PathBuf> {
    if runs.is_empty() {
        return Err(Error::invalid("NAME", "the experiment has no runs at this scale"));
    }
    if opts.throttle == Some(0) {
        return Err(Error::invalid("--throttle", "must be at least 1"));
    }
    if opts.checkpoint_every == Some(0) {
        return Err(Error::invalid("--checkpoint-every", "must be at least 1 step"));
    }
    if let Some(mem) = &opts.mem {
        let digits = mem.trim_end_matches(['K', 'M', 'G', 'T']);
        if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) || mem.len() - digits.len() > 1 {
            return Err(Error::invalid(
                "--mem",
                format!("`{mem}` is not a Slurm memory size (e.g. 500M, 2G)"),
            ));
        }
    }
    if let Some(p) = &opts.partition {
        if p.is_empty() || !p.bytes().all(|b| b.is_ascii_alphanumeric() || b"_-.,".contains(&b)) {
            return Err(Error::invalid("--partition", format!("`{p}` is not a partition name")));
        }
    }
    let limit = opts.time.as_deref().map(parse_time).transpose()?;
    std::fs::create_dir_all(cache).map_err(|e| Error::io(cache, e))?;
    let cache = std::fs::canonicalize(cache).map_err(|e| Error::io(cache, e))?;
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let base = cache.join("slurm");
    let dir = (0..)
        .map(|n| {
            base.join(format!(
                "{label}-{scale}-{stamp}{}",
                if n == 0 { String::new() } else { format!("-{n}") }
            ))
        })
        .find(|d| !d.exists())
        .expect("some name is free");
    let exe = std::env::current_exe().map_err(|e| Error::io("the cellsort executable", e))?;
    // The paths go into `#SBATCH` lines (unquoted; Slurm expands `%` there) and into
    // single quotes.
    let unfit = |p: &Path| {
        p.to_string_lossy()
            .chars()
            .any(|c| c.is_whitespace() || c == '\'' || c == '%')
    };
    if unfit(&dir) {
        return Err(Error::invalid(
            "--cache",
            format!(
                "{}: a job script needs a path without spaces, quotes or %",
                dir.display()
            ),
        ));
    }
    if unfit(&exe) {
        return Err(Error::Refused {
            message: format!(
                "the cellsort executable {}: a job script needs a path without spaces, quotes or %",
                exe.display()
            ),
        });
    }
    std::fs::create_dir_all(dir.join("logs")).map_err(|e| Error::io(&dir, e))?;
    let manifest = Manifest {
        format: FORMAT.into(),
        code_version: code_version(),
        model_version: MODEL_VERSION,
        experiments,
        scale: scale.into(),
        seeds,
        cache: cache.clone(),
        checkpoint_every: opts.checkpoint_every,
        stop_after_seconds: limit.map(stop_after),
        runs: runs
            .iter()
            .map(|c| ManifestRun {
                key: run_key(c),
                config: c.clone(),
            })
            .collect(),
    };
    let manifest_path = dir.join("manifest.json");
    crate::run::write_atomic(
        &manifest_path,
        serde_json::to_string_pretty(&manifest)
            .expect("serialisable")
            .as_bytes(),
    )?;
    let script = script(label, &manifest, &manifest_path, &exe, opts);
    crate::run::write_atomic(&dir.join("job.sbatch"), script.as_bytes())?;
    Ok(dir)
}

fn script(label: &str, m: &Manifest, manifest: &Path, exe: &Path, opts: &SlurmOptions) -> String {
    let n = m.runs.len();
    let dir = manifest.parent().expect("the manifest is in its job directory");
    let mut s = String::from("#!/bin/bash\n");
    let _ = writeln!(s, "# Written by `cellsort slurm` ({}):", m.code_version);
    let _ = writeln!(
        s,
        "# {} at scale {}, {n} tasks. Task i runs run i of the manifest\n#   {}",
        m.experiments.join(", "),
        m.scale,
        manifest.display()
    );
    let _ = writeln!(s, "# into the shared cache {}: a finished run is", m.cache.display());
    s.push_str("# skipped, an interrupted one resumes from its checkpoint, and a task that reaches\n");
    s.push_str("# its stop time (the time limit less a margin) checkpoints, exits 75 and is\n");
    s.push_str("# requeued below.\n");
    let _ = writeln!(s, "#SBATCH --job-name=cellsort-{label}-{}", m.scale);
    let throttle = opts.throttle.map_or(String::new(), |p| format!("%{p}"));
    let _ = writeln!(s, "#SBATCH --array=0-{}{throttle}", n - 1);
    s.push_str("#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n");
    if let Some(t) = &opts.time {
        let _ = writeln!(s, "#SBATCH --time={t}");
    }
    if let Some(mem) = &opts.mem {
        let _ = writeln!(s, "#SBATCH --mem={mem}");
    }
    if let Some(p) = &opts.partition {
        let _ = writeln!(s, "#SBATCH --partition={p}");
    }
    s.push_str("#SBATCH --requeue\n#SBATCH --open-mode=append\n");
    let _ = writeln!(s, "#SBATCH --output={}/logs/%A_%a.log", dir.display());
    let _ = writeln!(
        s,
        "'{}' run-one --manifest '{}' --index \"$SLURM_ARRAY_TASK_ID\"",
        exe.display(),
        manifest.display()
    );
    s.push_str("status=$?\n");
    let _ = writeln!(s, "if [ \"$status\" -eq {EXIT_REQUEUE} ]; then");
    s.push_str("    echo \"requeueing task $SLURM_ARRAY_TASK_ID: it continues from its checkpoint\"\n");
    s.push_str("    scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"\n");
    s.push_str("fi\nexit \"$status\"\n");
    s
}

/// Submits a job script with `sbatch`; returns the job id.
pub fn submit(script: &Path) -> Result<String> {
    let out = std::process::Command::new("sbatch")
        .arg("--parsable")
        .arg(script)
        .output()
        .map_err(|e| Error::Refused {
            message: format!(
                "sbatch could not be run ({e}): is this a Slurm login node? `--dry-run` only writes the script"
            ),
        })?;
    let stderr = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        let first = stderr.lines().find(|l| !l.trim().is_empty()).unwrap_or("no message");
        return Err(Error::Refused {
            message: format!("sbatch failed ({}): {}", out.status, first.trim()),
        });
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    let id = stdout.trim().split(';').next().unwrap_or("").to_string();
    if id.is_empty() || !id.bytes().all(|b| b.is_ascii_digit()) {
        return Err(Error::Refused {
            message: format!("sbatch printed no job id (`{}`)", stdout.trim()),
        });
    }
    Ok(id)
}

impl Manifest {
    /// Reads a manifest, refusing one of another model version (its keys are not this
    /// build's) or whose keys do not match their configs, and checks its cache exists.
    pub fn load(path: &Path) -> Result<Manifest> {
        let bad = |message: String| Error::BadData {
            path: path.into(),
            message,
        };
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let m: Manifest = serde_json::from_str(&text).map_err(|e| bad(format!("not a cellsort manifest ({e})")))?;
        if m.format != FORMAT {
            return Err(bad(format!("format `{}`, expected `{FORMAT}`", m.format)));
        }
        if m.runs.is_empty() {
            return Err(bad("lists no runs".into()));
        }
        if m.model_version != MODEL_VERSION {
            return Err(bad(format!(
                "written by model version {} ({}), but this build is model version {MODEL_VERSION}: its runs are not this build's; write a new one with `cellsort slurm`",
                m.model_version, m.code_version
            )));
        }
        if let Some(i) = m.runs.iter().position(|r| run_key(&r.config) != r.key) {
            return Err(bad(format!("run {i}: its key does not match its config")));
        }
        if !m.cache.is_dir() {
            return Err(bad(format!(
                "its cache {} does not exist (is it on a filesystem this node sees?)",
                m.cache.display()
            )));
        }
        Ok(m)
    }
}

/// What `run-one` did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaskOutcome {
    AlreadyFinished,
    Finished,
}

/// Task `index` of a manifest: its run into the manifest's cache. An
/// [`Error::Stopped`] means it checkpointed before its time limit.
pub fn run_one(manifest: &Path, index: usize) -> Result<TaskOutcome> {
    let started = Instant::now();
    let m = Manifest::load(manifest)?;
    let n = m.runs.len(); // at least 1 (`Manifest::load`)
    let run = m.runs.get(index).ok_or_else(|| {
        Error::invalid(
            "--index",
            format!(
                "{index} is out of range: the manifest has {n} runs (indices 0 to {})",
                n - 1
            ),
        )
    })?;
    let cache = Cache::new(&m.cache).with_options(RunOptions {
        checkpoint_every: m.checkpoint_every,
        stop_at: m.stop_after_seconds.map(|s| started + Duration::from_secs(s)),
        ..Default::default()
    });
    let c = &run.config;
    eprintln!(
        "task {index} of {n}: run {} ({}×{} cells, ζe = {}, ζc = {}, seed {}, t_end = {}) into {}",
        run.key,
        c.lattice[0],
        c.lattice[1],
        c.zeta_first,
        c.zeta_second,
        c.seed,
        c.t_end,
        m.cache.display()
    );
    let outcome = if cache.ensure_one(c, &indicatif::ProgressBar::hidden())? {
        TaskOutcome::Finished
    } else {
        TaskOutcome::AlreadyFinished
    };
    eprintln!(
        "task {index}: {} in {:.1} s",
        match outcome {
            TaskOutcome::Finished => "finished",
            TaskOutcome::AlreadyFinished => "already finished (skipped)",
        },
        started.elapsed().as_secs_f64()
    );
    Ok(outcome)
}

/// How the runs of a plan stand in a cache, for `cellsort status` and for the figure
/// command's message about missing runs.
pub struct Standing {
    pub runs: Vec<(RunConfig, RunProgress)>,
}

impl Standing {
    pub fn of(cache: &Path, runs: &[RunConfig]) -> Standing {
        let cache = Cache::new(cache);
        Standing {
            runs: runs.iter().map(|c| (c.clone(), cache.progress_of(c))).collect(),
        }
    }

    pub fn count(&self, which: fn(&RunProgress) -> bool) -> usize {
        self.runs.iter().filter(|(_, p)| which(p)).count()
    }

    pub fn not_finished(&self) -> Vec<&RunConfig> {
        self.runs
            .iter()
            .filter(|(_, p)| *p != RunProgress::Finished)
            .map(|(c, _)| c)
            .collect()
    }

    /// The report `cellsort status` prints.
    pub fn report(&self, what: &str, cache: &Path) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{what}: {} in {}",
            super::counted(self.runs.len(), "distinct run"),
            cache.display()
        );
        let counts = [
            ("finished", self.count(|p| *p == RunProgress::Finished)),
            ("running", self.count(|p| matches!(p, RunProgress::Running { .. }))),
            (
                "interrupted (resume by running them again)",
                self.count(|p| matches!(p, RunProgress::Interrupted { .. })),
            ),
            ("missing", self.count(|p| *p == RunProgress::Missing)),
        ];
        for (name, count) in counts {
            let _ = writeln!(s, "  {count:>6} {name}");
        }
        for (c, p) in &self.runs {
            let (state, t) = match p {
                RunProgress::Running { t } => ("running", t),
                RunProgress::Interrupted { t } => ("interrupted", t),
                _ => continue,
            };
            let at = t.map_or("no rows yet".to_string(), |t| {
                format!(
                    "t = {t} of {} ({:.0} %)",
                    c.t_end,
                    100.0 * t / c.t_end.max(f64::MIN_POSITIVE)
                )
            });
            let _ = writeln!(s, "  {state:<11} {}  {at}", &run_key(c)[..12]);
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slurm_times_parse_in_every_format_and_bad_ones_are_named() {
        for (text, seconds) in [
            ("90", 5400),
            ("5:30", 330),
            ("2:00:00", 7200),
            ("1-12", 129_600),
            ("1-00:30", 88_200),
            ("2-01:02:03", 176_523),
        ] {
            assert_eq!(parse_time(text).unwrap(), seconds, "{text}");
        }
        for text in [
            "",
            "1:2:3:4",
            "a",
            "1-",
            "-5",
            "1-2:3:4:5",
            "0",
            "1.5",
            "99999999999999999-0",
        ] {
            let e = parse_time(text).unwrap_err().to_string();
            assert!(e.contains("--time"), "{text}: {e}");
        }
    }

    #[test]
    fn a_task_stops_inside_its_limit_with_a_sane_margin() {
        for limit in [1, 59, 60, 600, 3600, 86_400, 7 * 86_400] {
            let stop = stop_after(limit);
            assert!(stop < limit || limit == 1, "{limit}");
            assert!(stop >= limit / 2, "{limit}");
            assert!(limit - stop <= 600, "{limit}");
        }
        assert_eq!(stop_after(3600), 3600 - 180);
        assert_eq!(stop_after(86_400), 86_400 - 600);
    }
}
