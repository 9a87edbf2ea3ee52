//! One run from a config: build the initial condition, step the simulation, record a
//! sample on schedule, and write the run's files. This is the only place (with the
//! CLI) that touches the file system for a run.
//!
//! Files written to the output directory:
//! - `timeseries.csv`: one row per sample (columns: see [`Sample`]);
//! - `initial_state.json`, `final_state.json`: the tissue at t = 0 and at t_end
//!   ([`TissueState`]);
//! - `run.json`: resolved config, seed, sha256 of the config, code version, digest of
//!   the final state, T1 counters. Written last: its presence marks a finished run.

mod config;
mod state;

pub use config::RunConfig;
pub use state::{sha256_hex, tissue_digest, TissueState};

use crate::error::{Error, Result};
use crate::forces::elastic::Elastic;
use crate::measure::{area_stats, largest_cluster, segregation_index, CentreTracker};
use crate::sim::{Simulation, T1Stats};
use crate::tissue::{CellType, Tissue};
use indicatif::{ProgressBar, ProgressStyle};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// The version of the physics: bump when a change alters any run's results.
/// 2: fused multiply-adds, 1/ℓ by Newton steps, per-slot force sums (rounding only).
pub const MODEL_VERSION: u32 = 2;

/// A fingerprint (sha256 prefix) of every source file a run's results depend on,
/// taken at build time (see build.rs).
pub const SOURCE_FINGERPRINT: &str = env!("CELLSORT_SOURCE_FINGERPRINT");

/// The code version recorded with every output.
pub fn code_version() -> String {
    format!(
        "cellsort {} (model {MODEL_VERSION}, simulation sources {SOURCE_FINGERPRINT}, git {})",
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
    pub area_mean_extensile: f64,
    pub area_std_extensile: f64,
    pub area_mean_contractile: f64,
    pub area_std_contractile: f64,
    pub largest_cluster_extensile: usize,
    pub largest_cluster_contractile: usize,
    /// MSD of all cells since t0 (NaN before t0).
    pub msd: f64,
    pub msd_extensile: f64,
    pub msd_contractile: f64,
    /// T1s made since the start.
    pub t1_count: u64,
}

/// A random 50:50 mixture on the perturbed lattice: half the cells (chosen at random)
/// are of type EXTENSILE with ζ_e, the rest CONTRACTILE with ζ_c.
pub fn random_mixture(config: &RunConfig, rng: &mut Pcg64) -> Result<Tissue> {
    let mut tissue = config.lattice_spec().build(rng)?;
    let mut cells: Vec<usize> = (0..tissue.n_cells()).collect();
    cells.shuffle(rng);
    let half = cells.len() / 2;
    for (rank, &c) in cells.iter().enumerate() {
        if rank < half {
            tissue.set_cell(c, CellType::EXTENSILE, config.zeta_extensile);
        } else {
            tissue.set_cell(c, CellType::CONTRACTILE, config.zeta_contractile);
        }
    }
    Ok(tissue)
}

/// The result of a run, in memory.
#[derive(Debug, Clone)]
pub struct RunOutput {
    pub samples: Vec<Sample>,
    pub initial_state: TissueState,
    pub simulation: Simulation,
}

fn sample(sim: &Simulation, tracker: &CentreTracker, elastic: &Elastic) -> Sample {
    let t = sim.tissue();
    let (ame, ase) = area_stats(t, CellType::EXTENSILE);
    let (amc, asc) = area_stats(t, CellType::CONTRACTILE);
    Sample {
        t: sim.time(),
        si: segregation_index(t),
        energy: elastic.energy(t),
        area_mean_extensile: ame,
        area_std_extensile: ase,
        area_mean_contractile: amc,
        area_std_contractile: asc,
        largest_cluster_extensile: largest_cluster(t, CellType::EXTENSILE),
        largest_cluster_contractile: largest_cluster(t, CellType::CONTRACTILE),
        msd: tracker.msd(t, None),
        msd_extensile: tracker.msd(t, Some(CellType::EXTENSILE)),
        msd_contractile: tracker.msd(t, Some(CellType::CONTRACTILE)),
        t1_count: sim.t1_stats().made,
    }
}

/// Centres are followed at least this often (steps), so that no cell moves half a box
/// between two looks.
const TRACK_EVERY_STEPS: u64 = 1000;

/// Runs a config from its initial condition to t_end. `progress` (may be hidden, may be
/// shared by several runs) is advanced by the steps taken.
pub fn execute(config: &RunConfig, progress: &ProgressBar) -> Result<RunOutput> {
    config.validate()?;
    let mut rng = Pcg64::seed_from_u64(config.seed);
    let tissue = random_mixture(config, &mut rng)?;
    execute_from(config, Simulation::new(tissue, config.model())?, progress)
}

/// Runs an already built simulation to the config's t_end, sampling on its schedule.
pub fn execute_from(config: &RunConfig, mut sim: Simulation, progress: &ProgressBar) -> Result<RunOutput> {
    let elastic = Elastic::from(sim.params());
    let total = config.total_steps();
    let sample_steps = config.sample_steps();
    let t0_step = (config.msd_t0 / config.dt).round() as u64;
    let mut tracker = CentreTracker::new(sim.tissue());
    let initial_state = TissueState::of(&sim);
    let mut samples = Vec::new();
    let mut since_check = 0;
    loop {
        let step = sim.step_count();
        if step >= t0_step && !tracker.has_origin() {
            tracker.set_origin();
        }
        if step.is_multiple_of(sample_steps) || step == total {
            samples.push(sample(&sim, &tracker, &elastic));
        }
        if step >= total {
            break;
        }
        // Advance to the next event: a sample, a tracker update, t0 or the end.
        let next_multiple = |k: u64| (step / k + 1) * k;
        let mut next = next_multiple(TRACK_EVERY_STEPS)
            .min(next_multiple(sample_steps))
            .min(total);
        if step < t0_step {
            next = next.min(t0_step);
        }
        for _ in step..next {
            sim.step();
        }
        since_check += next - step;
        if since_check >= config.check_every {
            sim.check_sane()?;
            since_check = 0;
        }
        tracker.update(sim.tissue());
        progress.inc(next - step);
    }
    sim.check_sane()?;
    Ok(RunOutput {
        samples,
        initial_state,
        simulation: sim,
    })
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
    /// sha256 of each data file written beside run.json.
    pub files_sha256: BTreeMap<String, String>,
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

/// Writes timeseries.csv, final_state.json and, last, run.json into `dir`.
pub fn write_outputs(dir: &Path, config: &RunConfig, out: &RunOutput, wall_seconds: f64) -> Result<()> {
    ensure_fresh(dir)?;
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let ts = dir.join("timeseries.csv");
    let mut w = csv::Writer::from_path(&ts).map_err(|e| Error::io(&ts, e.into()))?;
    for s in &out.samples {
        w.serialize(s).map_err(|e| Error::io(&ts, e.into()))?;
    }
    w.flush().map_err(|e| Error::io(&ts, e))?;
    write_json(&dir.join("initial_state.json"), &out.initial_state)?;
    write_json(&dir.join("final_state.json"), &TissueState::of(&out.simulation))?;
    let mut files_sha256 = BTreeMap::new();
    for name in DATA_FILES {
        files_sha256.insert(name.to_string(), file_sha256(&dir.join(name))?);
    }
    let record = RunRecord {
        config: config.clone(),
        seed: config.seed,
        config_sha256: sha256_hex(config.canonical_json().as_bytes()),
        code_version: code_version(),
        final_state_sha256: tissue_digest(out.simulation.tissue()),
        steps: out.simulation.step_count(),
        t1: out.simulation.t1_stats(),
        wall_seconds,
        files_sha256,
    };
    write_json(&dir.join("run.json"), &record)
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
    let text = serde_json::to_string_pretty(value).expect("serialisable");
    let tmp = path.with_extension("json.tmp");
    std::fs::write(&tmp, text).map_err(|e| Error::io(&tmp, e))?;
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
