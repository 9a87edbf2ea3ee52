//! Checkpoints: everything a run carries between steps, saved so that a killed run
//! continues where it stopped and ends with the same bits as one never interrupted.
//!
//! A checkpoint file is one header line, `cellsort checkpoint <sha256>`, followed by the
//! JSON of a [`Checkpoint`]; the sha256 is of the JSON's bytes, so a truncated or edited
//! file is detected. The latest checkpoint is `checkpoint.json`, the one before it
//! `checkpoint.prev.json`. A new one is written to a temporary file, synced, and renamed
//! into place after the old one has been renamed to `.prev`, so a kill at any moment
//! leaves at least one good checkpoint (or none, before the first).

use super::state::{sha256_hex, TissueState};
use crate::error::{Error, Result};
use crate::measure::CentreTracker;
use crate::sim::{Simulation, T1Stats};
use crate::tissue::Vec2;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The latest checkpoint's file name.
pub const LATEST: &str = "checkpoint.json";
/// The one before it.
pub const PREVIOUS: &str = "checkpoint.prev.json";
const HEADER: &str = "cellsort checkpoint ";

/// A run's state at the top of its loop, before the observers look at this step.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Checkpoint {
    /// sha256 of the canonical JSON of the run's config: a checkpoint resumes only
    /// the run it was taken from.
    pub config_sha256: String,
    pub model_version: u32,
    /// The tissue (its `step` is the run's clock).
    pub state: TissueState,
    pub t1: T1Stats,
    /// The bits of the last step's largest move (sets the next T1 candidate slack).
    pub last_max_move_bits: u64,
    /// The centre tracker: last seen and unwrapped centres, and the t0 reference.
    pub tracker_last: Vec<[f64; 2]>,
    pub tracker_unwrapped: Vec<[f64; 2]>,
    pub tracker_origin: Option<Vec<[f64; 2]>>,
    /// Steps since the last sanity check.
    pub since_check: u64,
    /// Length and sha256 of timeseries.csv when the checkpoint was taken: the rows
    /// of the steps before this one.
    pub timeseries_bytes: u64,
    pub timeseries_sha256: String,
    /// Wall time spent on the run so far (seconds).
    pub wall_seconds: f64,
    #[serde(default)]
    pub self_intersections: SelfIntersections,
}

/// How often the samples of a run saw self-intersecting (bow-tie) cells. A diagnostic
/// of run.json, not part of the results: such cells are common at the paper's
/// activities (ARCHITECTURE.md, "Self-intersecting cells").
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SelfIntersections {
    pub samples: u64,
    /// Samples in which at least one cell was self-intersecting.
    pub samples_with_any: u64,
    /// The most self-intersecting cells in one sample.
    pub most_cells: u64,
}

impl SelfIntersections {
    pub fn record(&mut self, cells: usize) {
        self.samples += 1;
        self.samples_with_any += (cells > 0) as u64;
        self.most_cells = self.most_cells.max(cells as u64);
    }
}

fn pairs(v: &[Vec2]) -> Vec<[f64; 2]> {
    v.iter().map(|r| [r.x, r.y]).collect()
}

fn vectors(v: &[[f64; 2]]) -> Vec<Vec2> {
    v.iter().map(|r| Vec2::new(r[0], r[1])).collect()
}

/// The state a run carries from step to step.
#[derive(Debug, Clone)]
pub struct RunState {
    pub sim: Simulation,
    pub tracker: CentreTracker,
    pub since_check: u64,
    pub self_intersections: SelfIntersections,
}

impl Checkpoint {
    pub fn of(state: &RunState, config_sha256: &str, timeseries: &[u8], wall_seconds: f64) -> Self {
        let (last, unwrapped, origin) = state.tracker.parts();
        Checkpoint {
            config_sha256: config_sha256.to_string(),
            model_version: super::MODEL_VERSION,
            state: TissueState::of(&state.sim),
            t1: state.sim.t1_stats(),
            last_max_move_bits: state.sim.last_max_move().to_bits(),
            tracker_last: pairs(last),
            tracker_unwrapped: pairs(unwrapped),
            tracker_origin: origin.map(pairs),
            since_check: state.since_check,
            timeseries_bytes: timeseries.len() as u64,
            timeseries_sha256: sha256_hex(timeseries),
            wall_seconds,
            self_intersections: state.self_intersections,
        }
    }

    /// The run state this checkpoint holds, with the model parameters of its config.
    pub fn restore(&self, params: crate::params::ModelParams) -> std::result::Result<RunState, String> {
        let tissue = self
            .state
            .to_tissue()
            .map_err(|e| format!("its tissue is not valid: {e}"))?;
        let sim = Simulation::restore(
            tissue,
            params,
            self.state.step,
            self.t1,
            f64::from_bits(self.last_max_move_bits),
        )
        .map_err(|e| e.to_string())?;
        let tracker = CentreTracker::from_parts(
            vectors(&self.tracker_last),
            vectors(&self.tracker_unwrapped),
            self.tracker_origin.as_deref().map(vectors),
        )
        .filter(|_| self.tracker_last.len() == self.state.cells.len())
        .ok_or("its centre tracker does not match its tissue")?;
        Ok(RunState {
            sim,
            tracker,
            since_check: self.since_check,
            self_intersections: self.self_intersections,
        })
    }

    /// Writes the checkpoint into `dir` as the latest, keeping the current latest as
    /// the previous one.
    pub fn save(&self, dir: &Path) -> Result<()> {
        let json = serde_json::to_string(self).expect("checkpoint serialises");
        let tmp = dir.join("checkpoint.json.tmp");
        let latest = dir.join(LATEST);
        let saves = SAVES.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        {
            let mut f = std::fs::File::create(&tmp).map_err(|e| Error::io(&tmp, e))?;
            let text = format!("{HEADER}{}\n{json}", sha256_hex(json.as_bytes()));
            let (head, tail) = text.as_bytes().split_at(text.len() / 2);
            f.write_all(head).map_err(|e| Error::io(&tmp, e))?;
            f.sync_all().map_err(|e| Error::io(&tmp, e))?;
            kill_point("torn", saves);
            f.write_all(tail).map_err(|e| Error::io(&tmp, e))?;
            f.sync_all().map_err(|e| Error::io(&tmp, e))?;
        }
        if latest.exists() {
            let prev = dir.join(PREVIOUS);
            std::fs::rename(&latest, &prev).map_err(|e| Error::io(&prev, e))?;
            sync_dir(dir)?;
            kill_point("between-renames", saves);
        }
        std::fs::rename(&tmp, &latest).map_err(|e| Error::io(&latest, e))?;
        sync_dir(dir)
    }

    /// Reads a checkpoint file, checking its sha256; the error says what is wrong.
    pub fn load(path: &Path) -> std::result::Result<Self, String> {
        let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
        let text = std::str::from_utf8(&bytes).map_err(|_| "it is not text".to_string())?;
        let (header, json) = text.split_once('\n').ok_or("it is truncated (no header line)")?;
        let digest = header
            .strip_prefix(HEADER)
            .ok_or("it does not start with a cellsort checkpoint header")?;
        if sha256_hex(json.as_bytes()) != digest {
            return Err("its contents do not match its sha256 (truncated or corrupt)".into());
        }
        serde_json::from_str(json).map_err(|e| format!("it cannot be read: {e}"))
    }
}

/// Runs `f` with the kill points off and its saves not counted (the guard's own runs).
pub fn quiet<R>(f: impl FnOnce() -> R) -> R {
    QUIET.store(true, std::sync::atomic::Ordering::Relaxed);
    let r = f();
    QUIET.store(false, std::sync::atomic::Ordering::Relaxed);
    SAVES.store(0, std::sync::atomic::Ordering::Relaxed);
    r
}

static QUIET: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Checkpoints saved by this process.
static SAVES: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// For the tests that kill a run in the middle of a checkpoint write:
/// `CELLSORT_KILL_AT=POINT:N` makes this process SIGKILL itself at POINT ("torn": half
/// the file written; "between-renames": the latest moved to `.prev`, the new one not yet
/// in place) of its N-th checkpoint.
fn kill_point(point: &str, saves: u64) {
    if QUIET.load(std::sync::atomic::Ordering::Relaxed) {
        return;
    }
    let Some(wanted) = std::env::var_os("CELLSORT_KILL_AT") else {
        return;
    };
    if wanted.to_str() == Some(&format!("{point}:{saves}")) {
        let pid = std::process::id().to_string();
        let _ = std::process::Command::new("kill").args(["-KILL", &pid]).status();
        std::thread::sleep(std::time::Duration::from_secs(60));
    }
}

/// The checkpoints in `dir`, latest first, that exist.
pub fn candidates(dir: &Path) -> Vec<PathBuf> {
    [LATEST, PREVIOUS]
        .iter()
        .map(|name| dir.join(name))
        .filter(|p| p.exists())
        .collect()
}

/// Removes the checkpoint files of a finished run.
pub fn remove_all(dir: &Path) -> Result<()> {
    for name in [LATEST, PREVIOUS, "checkpoint.json.tmp"] {
        let p = dir.join(name);
        if p.exists() {
            std::fs::remove_file(&p).map_err(|e| Error::io(&p, e))?;
        }
    }
    Ok(())
}

/// Makes the renames in `dir` durable.
pub fn sync_dir(dir: &Path) -> Result<()> {
    std::fs::File::open(dir)
        .and_then(|d| d.sync_all())
        .map_err(|e| Error::io(dir, e))
}
