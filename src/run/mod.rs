//! One run from a config: build the initial condition, step the simulation, record a
//! sample on schedule, and write the run's files. This is the only place (with the
//! CLI) that touches the file system for a run.
//!
//! Files written to the output directory:
//! - `timeseries.csv`: one row per sample (columns: see [`Sample`]), appended and
//!   flushed as each sample is taken, so a run in progress can be plotted;
//! - `checkpoint.json`, `checkpoint.prev.json` while the run is unfinished (see
//!   [`checkpoint`]): running again in the same directory continues from them;
//! - `initial_state.json`, `final_state.json`: the tissue at t = 0 and at t_end, or at
//!   the sample where the run stopped (`stop_when_apart`) ([`TissueState`]);
//! - with `snapshot_every`, `snapshots/state_NNNNN.json`: the tissue at t = NNNNN ·
//!   snapshot_every ([`snapshot_file`]);
//! - `run.json`: resolved config, seed, sha256 of the config, code version, digest of
//!   the final state, T1 counters. Written last: its presence marks a finished run.

mod checkpoint;
mod config;
mod guard;
pub mod initial;
mod state;
pub mod vtk;

pub use checkpoint::{Checkpoint, RunState, SelfIntersections};
pub use config::RunConfig;
pub use guard::{check_model_version, guard_digest};
pub use state::{sha256_hex, tissue_digest, TissueState};

use crate::error::{Error, Result};
use crate::forces::elastic::Elastic;
use crate::kernel::Kernel;
use crate::measure::{area_stats, largest_cluster, segregation_index, CentreTracker};
use crate::sim::{Simulation, T1Stats};
use crate::tissue::{CellType, Tissue};
use indicatif::{ProgressBar, ProgressStyle};
use rand::SeedableRng;
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The version of the model's results: part of every run's cache key. Bump it with any
/// change that alters a run's results (its trajectory, samples or saved states), and
/// record the new guard digest in expected/model-history.csv; the guard
/// ([`check_model_version`]) refuses a build whose results differ from its version's.
/// 2: fused multiply-adds, 1/ℓ by Newton steps, per-slot force sums (rounding only).
pub const MODEL_VERSION: u32 = 2;

/// The code version recorded with every output.
pub fn code_version() -> String {
    format!(
        "cellsort {} (model {MODEL_VERSION}, git {})",
        env!("CARGO_PKG_VERSION"),
        option_env!("CELLSORT_GIT_COMMIT").unwrap_or("unknown")
    )
}

/// One recorded row of `timeseries.csv`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Sample {
    /// Time.
    pub t: f64,
    /// Segregation index.
    pub si: f64,
    /// Passive energy e_VM.
    pub energy: f64,
    // Each population's measures; the columns keep Fig. 1's names (the first population
    // "extensile", the second "contractile"), whatever the populations are.
    /// Mean and standard deviation of the first population's cell areas.
    #[serde(rename = "area_mean_extensile")]
    pub area_mean_first: f64,
    #[serde(rename = "area_std_extensile")]
    pub area_std_first: f64,
    /// Of the second population's.
    #[serde(rename = "area_mean_contractile")]
    pub area_mean_second: f64,
    #[serde(rename = "area_std_contractile")]
    pub area_std_second: f64,
    /// Cells in the largest connected cluster of the first population, of the second.
    #[serde(rename = "largest_cluster_extensile")]
    pub largest_cluster_first: usize,
    #[serde(rename = "largest_cluster_contractile")]
    pub largest_cluster_second: usize,
    /// MSD of all cells since t0 (NaN before t0).
    pub msd: f64,
    /// Of the first population's cells, of the second's.
    #[serde(rename = "msd_extensile")]
    pub msd_first: f64,
    #[serde(rename = "msd_contractile")]
    pub msd_second: f64,
    /// T1s made since the start.
    pub t1_count: u64,
}

/// A random 50:50 mixture on the perturbed lattice: half the cells (chosen at random)
/// are of the first population (`CellType::FIRST`, ζ_e), the rest of the second (ζ_c).
pub fn random_mixture(config: &RunConfig, rng: &mut Pcg64) -> Result<Tissue> {
    let mixture = RunConfig {
        initial: initial::Initial::Mixture,
        polar_alpha: 0.0,
        polar_angle: initial::PolarAngle::Random,
        ..config.clone()
    };
    initial::initial_tissue(&mixture, rng)
}

/// Starts a run from its config's initial condition.
pub fn start(config: &RunConfig) -> Result<RunState> {
    config.validate()?;
    let mut rng = Pcg64::seed_from_u64(config.seed);
    let tissue = initial::initial_tissue(config, &mut rng)?;
    let sim = Simulation::new(tissue, config.model())?;
    let tracker = CentreTracker::new(sim.tissue());
    Ok(RunState {
        sim,
        tracker,
        since_check: 0,
        self_intersections: SelfIntersections::default(),
    })
}

/// The result of a run, in memory.
#[derive(Debug, Clone)]
pub struct RunOutput {
    pub samples: Vec<Sample>,
    /// The recorded tissue states (`snapshot_every`), in time order.
    pub snapshots: Vec<TissueState>,
    pub initial_state: TissueState,
    pub simulation: Simulation,
}

fn sample(sim: &Simulation, tracker: &CentreTracker, elastic: &Elastic) -> Sample {
    let t = sim.tissue();
    let (ame, ase) = area_stats(t, CellType::FIRST);
    let (amc, asc) = area_stats(t, CellType::SECOND);
    Sample {
        t: sim.time(),
        si: segregation_index(t),
        energy: elastic.energy(t),
        area_mean_first: ame,
        area_std_first: ase,
        area_mean_second: amc,
        area_std_second: asc,
        largest_cluster_first: largest_cluster(t, CellType::FIRST),
        largest_cluster_second: largest_cluster(t, CellType::SECOND),
        msd: tracker.msd(t, None),
        msd_first: tracker.msd(t, Some(CellType::FIRST)),
        msd_second: tracker.msd(t, Some(CellType::SECOND)),
        t1_count: sim.t1_stats().made,
    }
}

/// Centres are followed at least this often (steps), so that no cell moves half a box
/// between two looks.
const TRACK_EVERY_STEPS: u64 = 1000;

/// What a run does with what it observes.
trait Recorder {
    fn sample(&mut self, sample: &Sample) -> Result<()>;
    /// Called at a checkpoint step, before the observers look at it, with a state that
    /// has just been checked sane.
    fn checkpoint(&mut self, state: &RunState) -> Result<()>;
    /// The `index`-th recorded tissue state (t = index · snapshot_every).
    fn snapshot(&mut self, index: u64, state: TissueState) -> Result<()>;
    /// The run's [`Prefix`], when it passes that step (asked for with `record_prefix`).
    fn prefix(&mut self, prefix: Prefix) -> Result<()>;
}

/// Steps a run from its current step to the config's t_end (or to the first sample
/// where its pair has separated, with `stop_when_apart`; or, with a checkpoint, to the
/// first event past `stop_at`), sampling on the config's schedule and
/// checkpointing every `checkpoint_every` steps. The samples and the
/// trajectory do not depend on where the checkpoints fall: the centre tracker is
/// updated at the same steps either way (multiples of TRACK_EVERY_STEPS and of the
/// sampling interval, t0 and t_end), so its sums are rounded alike. With
/// `record_prefix`, the recorder is given the run's [`Prefix`] as it passes that step
/// (a stop there changes nothing either).
fn drive(
    config: &RunConfig,
    state: &mut RunState,
    checkpoint_every: Option<u64>,
    stop_at: Option<Instant>,
    record_prefix: bool,
    recorder: &mut impl Recorder,
    progress: &ProgressBar,
) -> Result<()> {
    let prefix_at = record_prefix.then(|| prefix_steps(config));
    let elastic = Elastic::from(state.sim.params());
    let total = config.total_steps();
    let sample_steps = config.sample_steps();
    let t0_step = (config.msd_t0 / config.dt).round() as u64;
    let snapshot_steps = config.snapshot_steps();
    let first = state.sim.step_count();
    let next_multiple = |step: u64, k: u64| (step / k + 1) * k;
    loop {
        let step = state.sim.step_count();
        let scheduled = checkpoint_every.is_some_and(|k| step != first && step.is_multiple_of(k) && step < total);
        if scheduled {
            state.sim.check_sane()?;
            recorder.checkpoint(state)?;
        }
        if stop_at.is_some_and(|deadline| step != first && step < total && Instant::now() >= deadline) {
            if !scheduled {
                state.sim.check_sane()?;
                recorder.checkpoint(state)?;
            }
            return Err(Error::Stopped {
                step,
                time: state.sim.time(),
            });
        }
        if prefix_at == Some(step) {
            recorder.prefix(Prefix {
                steps: step,
                state_sha256: tissue_digest(state.sim.tissue()),
            })?;
        }
        if step >= t0_step && !state.tracker.has_origin() {
            state.tracker.set_origin();
        }
        if step.is_multiple_of(sample_steps) || step == total {
            let now = sample(&state.sim, &state.tracker, &elastic);
            recorder.sample(&now)?;
            if let Some(k) = snapshot_steps.filter(|&k| step.is_multiple_of(k)) {
                recorder.snapshot(step / k, TissueState::of(&state.sim))?;
            }
            state.self_intersections.record(state.sim.self_intersecting_cells());
            if config.stop_when_apart && now.largest_cluster_second <= 1 {
                progress.inc(total - step);
                break;
            }
        }
        if step >= total {
            break;
        }
        // Advance to the next event: a tracker update (a sample, t0, the end, or the
        // regular one), or a checkpoint.
        let mut tracked = next_multiple(step, TRACK_EVERY_STEPS)
            .min(next_multiple(step, sample_steps))
            .min(total);
        if step < t0_step {
            tracked = tracked.min(t0_step);
        }
        let mut next = checkpoint_every.map_or(tracked, |k| tracked.min(next_multiple(step, k)));
        if let Some(p) = prefix_at.filter(|&p| step < p) {
            next = next.min(p);
        }
        for _ in step..next {
            state.sim.step();
        }
        state.since_check += next - step;
        if state.since_check >= config.check_every {
            state.sim.check_sane()?;
            state.since_check = 0;
        }
        if next == tracked {
            state.tracker.update(state.sim.tissue());
        }
        progress.inc(next - step);
    }
    state.sim.check_sane()
}

/// Keeps the samples and snapshots in memory.
#[derive(Default)]
struct Memory {
    samples: Vec<Sample>,
    snapshots: Vec<TissueState>,
}

impl Recorder for Memory {
    fn sample(&mut self, sample: &Sample) -> Result<()> {
        self.samples.push(sample.clone());
        Ok(())
    }
    fn checkpoint(&mut self, _: &RunState) -> Result<()> {
        Ok(())
    }
    fn snapshot(&mut self, _: u64, state: TissueState) -> Result<()> {
        self.snapshots.push(state);
        Ok(())
    }
    fn prefix(&mut self, _: Prefix) -> Result<()> {
        Ok(())
    }
}

/// Runs a config from its initial condition to t_end in memory (no files, no
/// checkpoints). `progress` (may be hidden, may be shared by several runs) is advanced
/// by the steps taken.
pub fn execute(config: &RunConfig, progress: &ProgressBar) -> Result<RunOutput> {
    let mut state = start(config)?;
    let initial_state = TissueState::of(&state.sim);
    let mut memory = Memory::default();
    drive(config, &mut state, None, None, false, &mut memory, progress)?;
    Ok(RunOutput {
        samples: memory.samples,
        snapshots: memory.snapshots,
        initial_state,
        simulation: state.sim,
    })
}

/// The state a run passes through at the end of its first fiftieth
/// ([`PREFIX_FRACTION`]): what `verify --prefixes` re-simulates to check a committed run
/// at a fiftieth of its cost, against the digest its claims file records. A run that
/// stops early (`stop_when_apart`) has one too: the state its dynamics reach at that
/// step, whether or not the run got there.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Prefix {
    pub steps: u64,
    /// [`tissue_digest`] of the tissue after `steps` steps.
    pub state_sha256: String,
}

/// A prefix is this fraction of a run's steps (rounded down).
pub const PREFIX_FRACTION: u64 = 50;

/// The steps of a config's [`Prefix`].
pub fn prefix_steps(config: &RunConfig) -> u64 {
    config.total_steps() / PREFIX_FRACTION
}

/// Simulates a config's [`Prefix`] from its initial condition (the steps alone: samples
/// and checkpoints only look at a run, so they leave its trajectory as it is).
pub fn prefix(config: &RunConfig) -> Result<Prefix> {
    let mut state = start(config)?;
    let steps = prefix_steps(config);
    for _ in 0..steps {
        state.sim.step();
    }
    Ok(Prefix {
        steps,
        state_sha256: tissue_digest(state.sim.tissue()),
    })
}

/// How a run in a directory is carried out (none of it changes the results).
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions {
    /// Steps between checkpoints [default: [`default_checkpoint_every`]].
    pub checkpoint_every: Option<u64>,
    /// The kernel the steps run in [default: [`crate::kernel::chosen`]].
    pub kernel: Option<Kernel>,
    /// A wall-clock deadline: once past it, the run writes a checkpoint and returns
    /// [`Error::Stopped`] (run it again to continue). Checked between events, so at
    /// least every 1000 steps.
    pub stop_at: Option<Instant>,
    /// Write the run's [`Prefix`] to [`PREFIX_FILE`] in its directory as the run passes
    /// it (the run cache does, so that `figure` need not simulate it again).
    pub record_prefix: bool,
}

/// The default checkpoint interval: a hundredth of the run, so that a kill loses at
/// most about 1 % of it, but at least [`MIN_CHECKPOINT_EVERY`] steps, so that short
/// runs are not slowed by writing them.
pub fn default_checkpoint_every(config: &RunConfig) -> u64 {
    config.total_steps().div_ceil(100).max(MIN_CHECKPOINT_EVERY)
}

/// The fewest steps between default checkpoints (about 0.1 s for 256 cells).
pub const MIN_CHECKPOINT_EVERY: u64 = 10_000;

/// Streams rows to timeseries.csv and saves checkpoints in the run's directory.
struct Directory<'a> {
    dir: &'a Path,
    config_sha256: String,
    rows: csv::Writer<std::fs::File>,
    started: Instant,
    wall_before: f64,
}

impl Directory<'_> {
    fn timeseries(&self) -> PathBuf {
        self.dir.join("timeseries.csv")
    }

    fn sync_rows(&mut self) -> Result<()> {
        let ts = self.timeseries();
        self.rows.flush().map_err(|e| Error::io(&ts, e))?;
        self.rows.get_ref().sync_data().map_err(|e| Error::io(&ts, e))
    }

    fn wall_seconds(&self) -> f64 {
        self.wall_before + self.started.elapsed().as_secs_f64()
    }
}

impl Recorder for Directory<'_> {
    fn sample(&mut self, sample: &Sample) -> Result<()> {
        let ts = self.timeseries();
        self.rows.serialize(sample).map_err(|e| Error::io(&ts, e.into()))?;
        self.rows.flush().map_err(|e| Error::io(&ts, e))
    }

    fn checkpoint(&mut self, state: &RunState) -> Result<()> {
        self.sync_rows()?;
        let ts = self.timeseries();
        let rows = std::fs::read(&ts).map_err(|e| Error::io(&ts, e))?;
        Checkpoint::of(state, &self.config_sha256, &rows, self.wall_seconds()).save(self.dir)
    }

    fn snapshot(&mut self, index: u64, state: TissueState) -> Result<()> {
        write_json(&self.dir.join(snapshot_file(index)), &state)
    }

    fn prefix(&mut self, prefix: Prefix) -> Result<()> {
        write_json(&self.dir.join(PREFIX_FILE), &prefix)
    }
}

/// Where a run directory keeps its [`Prefix`] (recorded with `record_prefix`; the run
/// cache simulates it for an entry without one).
pub const PREFIX_FILE: &str = "prefix.json";

/// The file of a run's `index`-th snapshot, relative to its directory.
pub fn snapshot_file(index: u64) -> String {
    format!("{SNAPSHOTS}/state_{index:05}.json")
}

/// The directory of a run's snapshots.
const SNAPSHOTS: &str = "snapshots";

/// A run directory's snapshot files (relative to it), in time order.
fn snapshot_files(dir: &Path) -> Result<Vec<String>> {
    let path = dir.join(SNAPSHOTS);
    if !path.exists() {
        return Ok(Vec::new());
    }
    let mut names: Vec<String> = std::fs::read_dir(&path)
        .map_err(|e| Error::io(&path, e))?
        .map(|entry| entry.map(|e| e.file_name().to_string_lossy().into_owned()))
        .collect::<std::io::Result<_>>()
        .map_err(|e| Error::io(&path, e))?;
    names.retain(|n| n.starts_with("state_") && n.ends_with(".json"));
    names.sort();
    Ok(names.into_iter().map(|n| format!("{SNAPSHOTS}/{n}")).collect())
}

/// Where a run in a directory starts: its last usable checkpoint, or t = 0. Says on
/// stderr (through `progress`) what it found.
fn resume_point(
    dir: &Path,
    config: &RunConfig,
    config_sha256: &str,
    progress: &ProgressBar,
) -> Result<Option<(RunState, f64)>> {
    let say = |m: String| progress.suspend(|| eprintln!("{}: {m}", dir.display()));
    let found = checkpoint::candidates(dir);
    for path in &found {
        let name = path
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        let cp = match Checkpoint::load(path) {
            Ok(cp) => cp,
            Err(why) => {
                say(format!("checkpoint {name} is unusable: {why}"));
                continue;
            }
        };
        if cp.config_sha256 != config_sha256 || cp.model_version != MODEL_VERSION {
            return Err(Error::BadData {
                path: path.clone(),
                message: format!(
                    "a checkpoint of another run (config sha256 {}…, model {}; this run's is {}…, model {MODEL_VERSION}); use another --out",
                    &cp.config_sha256[..cp.config_sha256.len().min(12)],
                    cp.model_version,
                    &config_sha256[..12]
                ),
            });
        }
        let ts = dir.join("timeseries.csv");
        let rows = std::fs::read(&ts).unwrap_or_default();
        let n = cp.timeseries_bytes as usize;
        if rows.len() < n || sha256_hex(&rows[..n]) != cp.timeseries_sha256 {
            say(format!(
                "checkpoint {name} is unusable: timeseries.csv no longer holds the rows it was taken after"
            ));
            continue;
        }
        match cp.restore(config.model()) {
            Ok(state) => {
                let file = std::fs::OpenOptions::new()
                    .write(true)
                    .open(&ts)
                    .map_err(|e| Error::io(&ts, e))?;
                file.set_len(n as u64).map_err(|e| Error::io(&ts, e))?;
                say(format!(
                    "resuming from checkpoint {name} at step {} (t = {})",
                    state.sim.step_count(),
                    state.sim.time()
                ));
                return Ok(Some((state, cp.wall_seconds)));
            }
            Err(why) => say(format!("checkpoint {name} is unusable: {why}")),
        }
    }
    if !found.is_empty() {
        say("no usable checkpoint: starting again from t = 0".into());
    } else if dir.join("timeseries.csv").exists() {
        say("an unfinished run with no checkpoint yet: starting again from t = 0".into());
    }
    Ok(None)
}

/// Runs a config in `dir`, writing its files as it goes: timeseries.csv row by row,
/// checkpoints on the options' schedule, and at the end final_state.json and, last,
/// run.json. If `dir` holds an unfinished run of the same config, continues from its
/// last usable checkpoint; the result is bit-identical to a run never interrupted. A
/// directory holding a finished run is refused.
pub fn run_in_dir(dir: &Path, config: &RunConfig, options: RunOptions, progress: &ProgressBar) -> Result<RunRecord> {
    config.validate()?;
    ensure_fresh(dir)?;
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let config_sha256 = sha256_hex(config.canonical_json().as_bytes());
    let ts = dir.join("timeseries.csv");
    let (mut state, wall_before) = match resume_point(dir, config, &config_sha256, progress)? {
        Some(resumed) => resumed,
        None => {
            let state = start(config)?;
            write_json(&dir.join("initial_state.json"), &TissueState::of(&state.sim))?;
            std::fs::File::create(&ts).map_err(|e| Error::io(&ts, e))?;
            (state, 0.0)
        }
    };
    if let Some(kernel) = options.kernel {
        state.sim.set_kernel(kernel)?;
    }
    progress.inc(state.sim.step_count());
    if !dir.join("initial_state.json").exists() {
        write_json(&dir.join("initial_state.json"), &TissueState::of(&start(config)?.sim))?;
    }
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(&ts)
        .map_err(|e| Error::io(&ts, e))?;
    let fresh = file.metadata().map_err(|e| Error::io(&ts, e))?.len() == 0;
    let mut recorder = Directory {
        dir,
        config_sha256: config_sha256.clone(),
        rows: csv::WriterBuilder::new().has_headers(fresh).from_writer(file),
        started: Instant::now(),
        wall_before,
    };
    let every = options
        .checkpoint_every
        .unwrap_or_else(|| default_checkpoint_every(config));
    drive(
        config,
        &mut state,
        Some(every),
        options.stop_at,
        options.record_prefix,
        &mut recorder,
        progress,
    )?;
    recorder.sync_rows()?;
    let wall_seconds = recorder.wall_seconds();
    write_json(&dir.join("final_state.json"), &TissueState::of(&state.sim))?;
    let mut files_sha256 = BTreeMap::new();
    for name in DATA_FILES.iter().map(|n| n.to_string()).chain(snapshot_files(dir)?) {
        let sha = file_sha256(&dir.join(&name))?;
        files_sha256.insert(name, sha);
    }
    let record = RunRecord {
        config: config.clone(),
        seed: config.seed,
        config_sha256,
        code_version: code_version(),
        final_state_sha256: tissue_digest(state.sim.tissue()),
        steps: state.sim.step_count(),
        t1: state.sim.t1_stats(),
        wall_seconds,
        self_intersections: state.self_intersections,
        kernel: state.sim.kernel().name().into(),
        files_sha256,
    };
    write_json(&dir.join("run.json"), &record)?;
    checkpoint::sync_dir(dir)?;
    checkpoint::remove_all(dir)?;
    Ok(record)
}

/// The run.json record.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunRecord {
    pub config: RunConfig,
    pub seed: u64,
    /// sha256 of the canonical JSON of the resolved config (which includes the seed).
    pub config_sha256: String,
    pub code_version: String,
    /// sha256 of the final state's exact bits.
    pub final_state_sha256: String,
    pub steps: u64,
    pub t1: T1Stats,
    pub wall_seconds: f64,
    /// How often the samples saw self-intersecting cells (absent in runs made before
    /// it was recorded).
    #[serde(default)]
    pub self_intersections: SelfIntersections,
    /// The kernel that ran the steps (of the last part, if the run was resumed), or ""
    /// in runs made before it was recorded. Speed only: every kernel gives the same bits.
    #[serde(default)]
    pub kernel: String,
    /// sha256 of each data file written beside run.json (the snapshots included).
    pub files_sha256: BTreeMap<String, String>,
}

impl RunRecord {
    /// The run's snapshot files (relative to its directory), in time order.
    pub fn snapshot_files(&self) -> Vec<&str> {
        self.files_sha256
            .keys()
            .map(String::as_str)
            .filter(|n| n.starts_with(SNAPSHOTS))
            .collect()
    }
}

/// The data files of a run directory (besides run.json).
pub const DATA_FILES: [&str; 3] = ["timeseries.csv", "initial_state.json", "final_state.json"];

/// Refuses an output directory that already holds a finished run.
pub fn ensure_fresh(dir: &Path) -> Result<()> {
    let marker = dir.join("run.json");
    if marker.exists() {
        return Err(Error::WouldOverwrite { path: dir.into() });
    }
    Ok(())
}

/// sha256 of a file's bytes.
pub fn file_sha256(path: &Path) -> Result<String> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    Ok(sha256_hex(&bytes))
}

/// Reads timeseries.csv.
pub fn read_samples(path: &Path) -> Result<Vec<Sample>> {
    let bad = |m: String| Error::BadData {
        path: path.into(),
        message: m,
    };
    let mut r = csv::Reader::from_path(path).map_err(|e| bad(e.to_string()))?;
    r.deserialize().map(|row| row.map_err(|e| bad(e.to_string()))).collect()
}

fn write_json(path: &Path, value: &impl Serialize) -> Result<()> {
    write_atomic(
        path,
        serde_json::to_string_pretty(value).expect("serialisable").as_bytes(),
    )
}

/// Writes `bytes` to `path` atomically: a synced temporary file, renamed into place
/// (creating the parent directory if needed).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    let tmp = path.with_extension("tmp");
    let mut f = std::fs::File::create(&tmp).map_err(|e| Error::io(&tmp, e))?;
    std::io::Write::write_all(&mut f, bytes)
        .and_then(|()| f.sync_all())
        .map_err(|e| Error::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e))
}

/// A progress bar on stderr for a run of `steps` steps (hidden when stderr is not a
/// terminal).
pub fn progress_bar(steps: u64) -> ProgressBar {
    let bar = ProgressBar::new(steps);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} steps ({per_sec}, ETA {eta})",
        )
        .expect("valid template"),
    );
    bar
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A run ended when its pair separates is the same run as one to t_end, up to the
    /// first sample where they are apart.
    #[test]
    fn a_run_stopped_when_its_pair_separates_is_the_full_runs_prefix() {
        let stopping = guard::stop_config();
        let full = RunConfig {
            stop_when_apart: false,
            ..stopping.clone()
        };
        let hidden = ProgressBar::hidden();
        let (full, stopped) = (execute(&full, &hidden).unwrap(), execute(&stopping, &hidden).unwrap());
        let apart = full
            .samples
            .iter()
            .position(|s| s.largest_cluster_second <= 1)
            .expect("the pair separates");
        assert!(apart > 0 && apart + 1 < full.samples.len(), "apart at sample {apart}");
        assert_eq!(stopped.samples[..], full.samples[..=apart]);
        assert_eq!(stopped.simulation.time(), full.samples[apart].t);
        assert!(stopped.simulation.step_count() < stopping.total_steps());
    }

    /// A prefix is the state the run itself passes through: the final state of the same
    /// config stopped at the prefix's time (sampled and tracked on its own schedule).
    #[test]
    fn a_prefix_is_the_state_of_the_run_at_its_first_fiftieth() {
        let config = RunConfig {
            lattice: [6, 6],
            t_end: 50.0,
            sample_every: 2.0,
            seed: 11,
            ..RunConfig::default()
        };
        let p = prefix(&config).unwrap();
        assert_eq!(p.steps, config.total_steps() / 50);
        assert!(p.steps > 0);
        let stopped = RunConfig {
            t_end: p.steps as f64 * config.dt,
            ..config.clone()
        };
        assert_eq!(stopped.total_steps(), p.steps);
        let run = execute(&stopped, &ProgressBar::hidden()).unwrap();
        assert_eq!(p.state_sha256, tissue_digest(run.simulation.tissue()));
        // Another seed, another state.
        assert_ne!(
            prefix(&RunConfig { seed: 12, ..config }).unwrap().state_sha256,
            p.state_sha256
        );
    }

    /// Recording snapshots changes nothing else; they are the tissue at t = k ·
    /// snapshot_every, the same in memory, in a run directory, and in a run stopped
    /// twice and resumed; the record lists them with their sha256.
    #[test]
    fn snapshots_are_the_tissue_on_their_schedule_wherever_and_however_the_run_is_made() {
        let plain = RunConfig {
            lattice: [6, 6],
            t_end: 47.0,
            sample_every: 2.0,
            seed: 5,
            ..RunConfig::default()
        };
        let config = RunConfig {
            snapshot_every: 10.0,
            ..plain.clone()
        };
        let hidden = ProgressBar::hidden();
        let (without, with) = (execute(&plain, &hidden).unwrap(), execute(&config, &hidden).unwrap());
        assert_eq!(with.samples, without.samples);
        assert_eq!(
            tissue_digest(with.simulation.tissue()),
            tissue_digest(without.simulation.tissue())
        );
        assert!(without.snapshots.is_empty());
        let times: Vec<f64> = with.snapshots.iter().map(|s| s.time).collect();
        assert_eq!(times, [0.0, 10.0, 20.0, 30.0, 40.0]);
        assert_eq!(with.snapshots[0], with.initial_state);

        let root = std::env::temp_dir().join(format!("cellsort-snapshots-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let files = |dir: &Path| -> Vec<Vec<u8>> {
            (0..5)
                .map(|k| std::fs::read(dir.join(snapshot_file(k))).unwrap())
                .collect()
        };
        let once = root.join("once");
        let record = run_in_dir(&once, &config, RunOptions::default(), &hidden).unwrap();
        assert_eq!(record.snapshot_files(), (0..5).map(snapshot_file).collect::<Vec<_>>());
        for (name, state) in record.snapshot_files().iter().zip(&with.snapshots) {
            assert_eq!(TissueState::load(&once.join(name)).unwrap(), *state);
            assert_eq!(record.files_sha256[*name], file_sha256(&once.join(name)).unwrap());
        }
        // Stopped at its first events, twice, then run to the end.
        let twice = root.join("twice");
        let stop = RunOptions {
            checkpoint_every: Some(1300),
            stop_at: Some(Instant::now()),
            ..Default::default()
        };
        for _ in 0..2 {
            assert!(matches!(
                run_in_dir(&twice, &config, stop, &hidden),
                Err(Error::Stopped { .. })
            ));
        }
        run_in_dir(&twice, &config, RunOptions::default(), &hidden).unwrap();
        assert_eq!(files(&twice), files(&once));
        assert!(!once.join(snapshot_file(5)).exists());
        let _ = std::fs::remove_dir_all(&root);
    }
}
