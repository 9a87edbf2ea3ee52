//! The determinism guard. A run's cache key is its config and [`MODEL_VERSION`], not
//! the source text, so a change that cannot alter results (comments, docs, plotting,
//! CLI, experiments, speed work that keeps the bits) keeps every cached run. A change
//! that alters results must bump the version; the guard makes sure it does.
//!
//! The guard runs a few short runs that together exercise everything a cached run's
//! files depend on (initial condition, the three force terms, T1s, the move, batch
//! regrouping, every measure of a sample, the MSD schedule, checkpoints, the CSV and
//! JSON writers) and hashes their files. The runs come in named *parts*, each with its
//! own digest; `expected/model-history.csv`, compiled in, records the digest each part
//! gave under each model version. A build whose digest of a part differs from the one
//! recorded for its own version refuses to use a cache (and fails CI), with a message
//! saying what to do.
//!
//! When a run config gains a feature (an initial condition, a force) that no part
//! reaches, add a part for it: the earlier parts' digests do not change, which shows
//! that the results made before the feature existed are unchanged, so the new part's
//! digest is recorded under the current version (the refusal message gives the row)
//! and no cached run is lost. A part's recorded digest is never edited.

use super::{random_mixture, run_in_dir, RunConfig, RunOptions, MODEL_VERSION};
use crate::error::{Error, Result};
use crate::kernel::Kernel;
use crate::sim::Simulation;
use rand::SeedableRng;
use rand_pcg::Pcg64;
use sha2::{Digest, Sha256};

/// `model_version,part,guard_sha256`, one row per version and part, oldest first.
const HISTORY: &str = include_str!("../../expected/model-history.csv");
const HISTORY_PATH: &str = "expected/model-history.csv";

/// The guard's runs: a strongly active mixture with many T1s and an MSD origin after
/// the start, checkpointed on a schedule that does not divide the sampling one.
fn guard_configs() -> Vec<RunConfig> {
    vec![
        RunConfig {
            lattice: [8, 8],
            perturbation: 0.2,
            t_end: 150.0,
            sample_every: 10.0,
            seed: 7,
            zeta_first: 0.4,
            zeta_second: -0.6,
            msd_t0: 35.0,
            check_every: 700,
            ..RunConfig::default()
        },
        RunConfig {
            lattice: [6, 4],
            t_end: 30.0,
            sample_every: 0.5,
            seed: 11,
            ..RunConfig::default()
        },
    ]
}

/// The initial conditions other than the mixture, with polar forces both ways: a
/// contractile cluster with random polarities in a passive bulk, a polar pair pushed
/// apart, and a pure contractile tissue (with an MSD origin after the start).
fn initial_condition_configs() -> Vec<RunConfig> {
    use super::initial::{Initial, PolarAngle};
    let base = RunConfig {
        lattice: [8, 8],
        t_end: 60.0,
        sample_every: 10.0,
        zeta_first: 0.0,
        zeta_second: -0.5,
        ..RunConfig::default()
    };
    vec![
        RunConfig {
            initial: Initial::Cluster,
            cluster_cells: 16,
            polar_alpha: 0.2,
            seed: 21,
            ..base.clone()
        },
        RunConfig {
            initial: Initial::Pair,
            polar_alpha: 0.3,
            polar_angle: PolarAngle::Apart,
            seed: 22,
            ..base.clone()
        },
        RunConfig {
            initial: Initial::PureSecond,
            msd_t0: 15.0,
            seed: 23,
            ..base
        },
    ]
}

/// A pair pulled hard apart in a small passive tissue, ended when it separates
/// (`stop_when_apart`), well before its t_end.
pub(super) fn stop_config() -> RunConfig {
    use super::initial::{Initial, PolarAngle};
    RunConfig {
        lattice: [8, 8],
        t_end: 300.0,
        sample_every: 1.0,
        seed: 24,
        zeta_first: 0.0,
        zeta_second: -0.1,
        initial: Initial::Pair,
        polar_alpha: 0.3,
        polar_angle: PolarAngle::Apart,
        stop_when_apart: true,
        ..RunConfig::default()
    }
}

/// Two stripes of opposite activity, the s7 start that no earlier part reaches.
fn stripes_config() -> RunConfig {
    RunConfig {
        lattice: [8, 8],
        t_end: 60.0,
        sample_every: 10.0,
        seed: 25,
        zeta_first: 0.3,
        zeta_second: -0.5,
        initial: super::initial::Initial::Stripes,
        ..RunConfig::default()
    }
}

/// A mixture recording its tissue on a schedule (`snapshot_every`), which no earlier
/// part does, checkpointed between snapshots.
fn snapshots_config() -> RunConfig {
    RunConfig {
        lattice: [8, 8],
        t_end: 40.0,
        sample_every: 2.5,
        snapshot_every: 7.5,
        seed: 26,
        zeta_first: 0.3,
        zeta_second: -0.5,
        ..RunConfig::default()
    }
}

/// A part's digest in a kernel.
type Part = fn(Kernel) -> Result<String>;

/// The guard's parts, by name, in the order the history lists them.
const PARTS: [(&str, Part); 5] = [
    ("core", core),
    ("initial-conditions", |k| digest_of(&initial_condition_configs(), k)),
    ("stop-when-apart", |k| digest_of(&[stop_config()], k)),
    ("stripes", |k| digest_of(&[stripes_config()], k)),
    ("snapshots", |k| digest_of(&[snapshots_config()], k)),
];

/// Each part's digest (the sha256 of its runs' files), in the chosen kernel.
pub fn guard_digest() -> Result<Vec<(&'static str, String)>> {
    guard_digest_in(crate::kernel::chosen())
}

/// [`guard_digest`] with the steps in `kernel`.
pub fn guard_digest_in(kernel: Kernel) -> Result<Vec<(&'static str, String)>> {
    super::checkpoint::quiet(|| PARTS.iter().map(|&(name, part)| Ok((name, part(kernel)?))).collect())
}

/// Steps between the guard runs' checkpoints: a number that divides no sampling
/// interval, so that every run resumes between samples.
const CHECKPOINT_EVERY: u64 = 333;

/// Runs `configs` through the real run path (checkpointing every [`CHECKPOINT_EVERY`]
/// steps) and hashes their files into `h` (the snapshots after
/// the data files, where there are any).
fn hash_runs(h: &mut Sha256, configs: &[RunConfig], kernel: Kernel) -> Result<()> {
    // Removed when dropped, whether the runs succeed or not.
    let scratch = tempfile::Builder::new()
        .prefix("cellsort-guard-")
        .tempdir()
        .map_err(|e| Error::io(std::env::temp_dir(), e))?;
    for (i, config) in configs.iter().enumerate() {
        let dir = scratch.path().join(i.to_string());
        let options = RunOptions {
            checkpoint_every: Some(CHECKPOINT_EVERY),
            kernel: Some(kernel),
            ..Default::default()
        };
        let record = run_in_dir(&dir, config, options, &indicatif::ProgressBar::hidden())?;
        for name in super::DATA_FILES.into_iter().chain(record.snapshot_files()) {
            let path = dir.join(name);
            h.update(name.as_bytes());
            h.update(std::fs::read(&path).map_err(|e| Error::io(&path, e))?);
        }
    }
    Ok(())
}

/// The sha256 of the files of `configs`' runs (see [`hash_runs`]).
fn digest_of(configs: &[RunConfig], kernel: Kernel) -> Result<String> {
    let mut h = Sha256::new();
    hash_runs(&mut h, configs, kernel)?;
    Ok(format!("{:x}", h.finalize()))
}

/// The mixture runs, and a polar mixture made by hand (as before polar forces were
/// reachable from a config).
fn core(kernel: Kernel) -> Result<String> {
    let mut h = Sha256::new();
    hash_runs(&mut h, &guard_configs(), kernel)?;
    let config = &guard_configs()[0];
    let mut tissue = random_mixture(config, &mut Pcg64::seed_from_u64(3))?;
    for c in 0..tissue.n_cells() {
        tissue.set_polarity(c, 0.05 * (c % 3) as f64, 0.9 * c as f64);
    }
    let mut sim = Simulation::new(tissue, config.model())?;
    sim.set_kernel(kernel)?;
    sim.advance(3000, 0)?;
    h.update(super::tissue_digest(sim.tissue()).as_bytes());
    Ok(format!("{:x}", h.finalize()))
}

/// One row of the history.
#[derive(Debug, Clone, PartialEq)]
struct Row {
    version: u32,
    part: String,
    digest: String,
}

/// The history's rows, checked: versions never decreasing, a part at most once per
/// version, no digest for two parts of one version, the last row this build's version.
/// (A part's digest may repeat across versions: a bump that changes one part records
/// the others unchanged.)
fn history() -> std::result::Result<Vec<Row>, String> {
    let mut rows: Vec<Row> = Vec::new();
    for (i, line) in HISTORY
        .lines()
        .enumerate()
        .skip(1)
        .filter(|(_, l)| !l.trim().is_empty())
    {
        let bad = || {
            format!(
                "{HISTORY_PATH} line {}: expected `version,part,sha256`, found `{line}`",
                i + 1
            )
        };
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let [v, part, d] = fields[..] else {
            return Err(bad());
        };
        let version: u32 = v.parse().map_err(|_| bad())?;
        if d.len() != 64 || !d.bytes().all(|b| b.is_ascii_hexdigit()) || part.is_empty() {
            return Err(bad());
        }
        let repeated = rows
            .iter()
            .any(|r| r.version == version && (r.part == part || r.digest == d));
        if rows.last().is_some_and(|r| r.version > version) || repeated {
            return Err(format!(
                "{HISTORY_PATH} line {}: versions must not decrease, and within a version each part and each digest appear once",
                i + 1
            ));
        }
        rows.push(Row {
            version,
            part: part.into(),
            digest: d.into(),
        });
    }
    match rows.last() {
        Some(r) if r.version == MODEL_VERSION => Ok(rows),
        last => Err(format!(
            "{HISTORY_PATH} ends at model version {}, but this build is version {MODEL_VERSION}",
            last.map_or("(none)".into(), |r| r.version.to_string())
        )),
    }
}

/// Checks that this build gives the results its model version recorded, part by
/// part; the error says what to do when it does not.
pub fn check_model_version() -> Result<()> {
    let invalid = |message: String| Error::BadData {
        path: HISTORY_PATH.into(),
        message,
    };
    let rows = history().map_err(invalid)?;
    let recorded = |part: &str| {
        rows.iter()
            .find(|r| r.version == MODEL_VERSION && r.part == part)
            .map(|r| r.digest.as_str())
    };
    let now = guard_digest()?;
    if let Some(r) = rows
        .iter()
        .find(|r| r.version == MODEL_VERSION && !now.iter().any(|(p, _)| *p == r.part))
    {
        return Err(invalid(format!(
            "records guard part `{}` for model version {MODEL_VERSION}, which this build's guard does not have",
            r.part
        )));
    }
    let changed: Vec<String> = now
        .iter()
        .filter_map(|(part, d)| {
            let was = recorded(part)?;
            (was != d).then(|| format!("part `{part}`: digest {d}, recorded {was}"))
        })
        .collect();
    if !changed.is_empty() {
        let rows: Vec<String> = now
            .iter()
            .map(|(p, d)| format!("`{},{p},{d}`", MODEL_VERSION + 1))
            .collect();
        return Err(invalid(format!(
            "this build's simulation results differ from model version {MODEL_VERSION}'s ({}). \
             If the change is meant to alter results, bump MODEL_VERSION in src/run/mod.rs to {} and add the rows {} \
             to {HISTORY_PATH} (every cached run is then re-run); otherwise undo it",
            changed.join("; "),
            MODEL_VERSION + 1,
            rows.join(" ")
        )));
    }
    if let Some((part, d)) = now.iter().find(|(p, _)| recorded(p).is_none()) {
        return Err(invalid(format!(
            "guard part `{part}` has no digest recorded for model version {MODEL_VERSION}. If it covers a new feature \
             and the other parts' digests are unchanged (they are), add the row `{MODEL_VERSION},{part},{d}` to {HISTORY_PATH}"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_guard_reaches_t1s_the_msd_origin_and_checkpoints_between_samples() {
        let config = &guard_configs()[0];
        let out = super::super::execute(config, &indicatif::ProgressBar::hidden()).unwrap();
        let t1s = out.simulation.t1_stats().made;
        assert!(t1s > 50, "only {t1s} T1s");
        let with_origin = out.samples.iter().filter(|s| s.msd.is_finite()).count();
        assert!(with_origin > 1 && with_origin < out.samples.len());
        // The checkpoints fall between samples, several times in the run.
        assert!(config.total_steps() > 3 * CHECKPOINT_EVERY && !config.sample_steps().is_multiple_of(CHECKPOINT_EVERY));
    }

    #[test]
    fn the_history_ends_at_this_version_and_this_build_matches_it() {
        let rows = history().unwrap();
        assert_eq!(rows.last().unwrap().version, MODEL_VERSION);
        check_model_version().unwrap();
    }

    /// Every kernel this CPU has gives the recorded digest (the AVX-512 one only where
    /// the CPU has it: the test says which ran).
    #[test]
    fn every_kernel_here_gives_the_recorded_digests() {
        let recorded: Vec<(String, String)> = history()
            .unwrap()
            .into_iter()
            .filter(|r| r.version == MODEL_VERSION)
            .map(|r| (r.part, r.digest))
            .collect();
        let here = Kernel::available_here();
        assert!(here.contains(&Kernel::Portable));
        for kernel in here {
            eprintln!("guard digests in kernel {kernel}");
            let now: Vec<(String, String)> = guard_digest_in(kernel)
                .unwrap()
                .into_iter()
                .map(|(p, d)| (p.to_string(), d))
                .collect();
            assert_eq!(now, recorded, "kernel {kernel}");
        }
    }

    #[test]
    fn the_initial_conditions_part_reaches_polar_forces_and_the_msd() {
        for config in initial_condition_configs() {
            let out = super::super::execute(&config, &indicatif::ProgressBar::hidden()).unwrap();
            let t = out.simulation.tissue();
            let polar = t.polar_activities().iter().filter(|&&a| a != 0.0).count();
            assert_eq!(polar > 0, config.polar_alpha != 0.0, "{:?}", config.initial);
            if config.msd_t0 > 0.0 {
                assert!(out.samples.iter().any(|s| s.msd.is_finite() && s.msd > 0.0));
            }
        }
    }
}
