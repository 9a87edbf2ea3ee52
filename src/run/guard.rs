//! The determinism guard. A run's cache key is its config and [`MODEL_VERSION`], not
//! the source text, so a change that cannot alter results (comments, docs, plotting,
//! CLI, experiments, speed work that keeps the bits) keeps every cached run. A change
//! that alters results must bump the version; the guard makes sure it does.
//!
//! The guard runs a few short runs that together exercise everything a cached run's
//! files depend on (initial condition, the three force terms, T1s, the move, batch
//! regrouping, every measure of a sample, the MSD schedule, checkpoints, the CSV and
//! JSON writers) and hashes their files. `expected/model-history.csv`, compiled in,
//! records the digest each model version gave. A build whose digest differs from the
//! one recorded for its own version refuses to use a cache (and fails CI), with a
//! message saying what to do. Extend [`guard_digest`] when a run config gains a feature
//! (an initial condition, a force) that it does not yet reach.

use super::{random_mixture, run_in_dir, RunConfig, RunOptions, MODEL_VERSION};
use crate::error::{Error, Result};
use crate::kernel::Kernel;
use crate::sim::Simulation;
use rand::SeedableRng;
use rand_pcg::Pcg64;
use sha2::{Digest, Sha256};

/// `model_version,guard_sha256`, one row per version, oldest first.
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
            zeta_extensile: 0.4,
            zeta_contractile: -0.6,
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

/// The sha256 of the guard runs' files, and of a polar mixture's final state (the
/// polar force is not yet reachable from a run config), in the chosen kernel.
pub fn guard_digest() -> Result<String> {
    guard_digest_in(crate::kernel::chosen())
}

/// [`guard_digest`] with the steps in `kernel`.
pub fn guard_digest_in(kernel: Kernel) -> Result<String> {
    super::checkpoint::quiet(|| digest(kernel))
}

fn digest(kernel: Kernel) -> Result<String> {
    let mut h = Sha256::new();
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let scratch = std::env::temp_dir().join(format!("cellsort-guard-{}-{stamp}", std::process::id()));
    for (i, config) in guard_configs().iter().enumerate() {
        let dir = scratch.join(i.to_string());
        let options = RunOptions {
            checkpoint_every: Some(333),
            kernel: Some(kernel),
            ..Default::default()
        };
        run_in_dir(&dir, config, options, &indicatif::ProgressBar::hidden())?;
        for name in super::DATA_FILES {
            let path = dir.join(name);
            h.update(name.as_bytes());
            h.update(std::fs::read(&path).map_err(|e| Error::io(&path, e))?);
        }
    }
    let _ = std::fs::remove_dir_all(&scratch);
    let config = &guard_configs()[0];
    let mut tissue = random_mixture(config, &mut Pcg64::seed_from_u64(3))?;
    for c in 0..tissue.n_cells() {
        tissue.set_polarity(c, 0.05 * (c % 3) as f64, 0.9 * c as f64);
    }
    let mut sim = Simulation::new(tissue, config.model())?;
    sim.set_kernel(kernel)?;
    sim.advance(3000, 0)?;
    h.update(super::tissue_digest(sim.tissue()).as_bytes());
    Ok(h.finalize().iter().map(|b| format!("{b:02x}")).collect())
}

/// The history's rows, checked: versions strictly increasing, digests distinct, the
/// last row this build's version.
fn history() -> std::result::Result<Vec<(u32, String)>, String> {
    let mut rows: Vec<(u32, String)> = Vec::new();
    for (i, line) in HISTORY
        .lines()
        .enumerate()
        .skip(1)
        .filter(|(_, l)| !l.trim().is_empty())
    {
        let bad = || {
            format!(
                "{HISTORY_PATH} line {}: expected `version,sha256`, found `{line}`",
                i + 1
            )
        };
        let (v, d) = line.split_once(',').ok_or_else(bad)?;
        let v: u32 = v.trim().parse().map_err(|_| bad())?;
        let d = d.trim().to_string();
        if d.len() != 64 || !d.bytes().all(|b| b.is_ascii_hexdigit()) {
            return Err(bad());
        }
        if rows.last().is_some_and(|(last, _)| *last >= v) || rows.iter().any(|(_, e)| *e == d) {
            return Err(format!(
                "{HISTORY_PATH} line {}: versions must increase and each have their own digest",
                i + 1
            ));
        }
        rows.push((v, d));
    }
    match rows.last() {
        Some((v, _)) if *v == MODEL_VERSION => Ok(rows),
        last => Err(format!(
            "{HISTORY_PATH} ends at model version {}, but this build is version {MODEL_VERSION}",
            last.map_or("(none)".into(), |(v, _)| v.to_string())
        )),
    }
}

/// Checks that this build gives the results its model version recorded; the error
/// says what to do when it does not.
pub fn check_model_version() -> Result<()> {
    let invalid = |message: String| Error::BadData {
        path: HISTORY_PATH.into(),
        message,
    };
    let rows = history().map_err(invalid)?;
    let recorded = &rows.last().expect("history() checked it is not empty").1;
    let now = guard_digest()?;
    if &now == recorded {
        return Ok(());
    }
    Err(invalid(format!(
        "this build's simulation results differ from model version {MODEL_VERSION}'s (guard digest {now}, recorded {recorded}). \
         If the change is meant to alter results, bump MODEL_VERSION in src/run/mod.rs to {} and add the row `{},{now}` \
         to {HISTORY_PATH} (every cached run is then re-run); otherwise undo it",
        MODEL_VERSION + 1,
        MODEL_VERSION + 1
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_guard_reaches_t1s_the_msd_origin_and_its_checkpoints() {
        let config = &guard_configs()[0];
        let out = super::super::execute(config, &indicatif::ProgressBar::hidden()).unwrap();
        let t1s = out.simulation.t1_stats().made;
        assert!(t1s > 50, "only {t1s} T1s");
        let with_origin = out.samples.iter().filter(|s| s.msd.is_finite()).count();
        assert!(with_origin > 1 && with_origin < out.samples.len());
        // Checkpoints every 333 steps fall between samples (every 1000 steps).
        assert!(config.total_steps() > 3 * 333 && !config.sample_steps().is_multiple_of(333));
    }

    #[test]
    fn the_history_ends_at_this_version_and_this_build_matches_it() {
        let rows = history().unwrap();
        assert_eq!(rows.last().unwrap().0, MODEL_VERSION);
        check_model_version().unwrap();
    }

    /// Every kernel this CPU has gives the recorded digest (the AVX-512 one only where
    /// the CPU has it: the test says which ran).
    #[test]
    fn every_kernel_here_gives_the_recorded_digest() {
        let recorded = history().unwrap().last().unwrap().1.clone();
        let here = Kernel::available_here();
        assert!(here.contains(&Kernel::Portable));
        for kernel in here {
            eprintln!("guard digest in kernel {kernel}");
            assert_eq!(guard_digest_in(kernel).unwrap(), recorded, "kernel {kernel}");
        }
    }
}
