//! The committed record read back: a figure's files in `figures/` (or `figures/checks/`)
//! proved to be the current code's — its plan, its rows' runs, its claims from its table
//! and (in `verify`) a sample of its runs re-simulated bit for bit — and its claims judged
//! again from its table under the current rules (`rejudge`).

use super::harness::with_seeds;
use super::{ClaimsFile, Planned, RunRef, Scale, Table, Tabled};
use crate::error::{Error, Result};
use crate::jobs::{Cache, RunData};
use crate::run::{write_atomic, RunConfig};
use std::path::{Path, PathBuf};

/// The committed files of one experiment, read back.
struct Committed {
    claims_path: PathBuf,
    csv_path: PathBuf,
    file: ClaimsFile,
    table: Table,
    plan: Vec<Planned>,
}

fn mismatch(path: &Path, name: &str, scale: Scale, seeds: Option<usize>, message: String) -> Error {
    Error::BadData {
        path: path.into(),
        message: format!(
            "{message}; remake it with `cellsort figure {name} --scale {}{}` and commit the result",
            scale.name(),
            with_seeds(seeds)
        ),
    }
}

/// The columns a table row may carry that follow from its planned run (its replicate and
/// config) or its record alone: checked for every row of every run, without simulating.
fn identity_columns(planned: &Planned, run: &RunRef) -> [(&'static str, String); 6] {
    let config = &planned.config;
    [
        ("replicate", planned.replicate.to_string()),
        ("seed", config.seed.to_string()),
        ("zeta_extensile", Table::cell(config.zeta_first)),
        ("zeta_contractile", Table::cell(config.zeta_second)),
        ("n_cells", config.n_cells().to_string()),
        ("final_state_sha256", run.final_state_sha256.clone()),
    ]
}

/// Reads an experiment's committed `NAME.claims.json` and `NAME.csv` from `dir` and checks,
/// without simulating, that they are the current code's description of `scale`: the
/// claims file names this experiment at that scale, with the replicate override `seeds`
/// (`--seeds`; None: the scale's own replicates) and its current caption and scale note;
/// it lists exactly the runs the experiment asks for (by config sha256, in order); the
/// table has rows of each of them, in run order, whose replicate, seed, activities, size
/// and final-state sha256 (where the table has them) are
/// those runs'; and its claims are what the table gives.
fn read_committed(exp: &dyn Tabled, scale: Scale, seeds: Option<usize>, dir: &Path) -> Result<Committed> {
    read_committed_as(exp, scale, seeds, dir, Reading::Verify)
}

/// How strictly [`read_committed_as`] reads: `verify` demands that the description and the
/// claims are the current code's; `rejudge` only that the runs are, since it rewrites both.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Reading {
    Verify,
    Rejudge,
}

fn read_committed_as(
    exp: &dyn Tabled,
    scale: Scale,
    seeds: Option<usize>,
    dir: &Path,
    reading: Reading,
) -> Result<Committed> {
    let name = exp.name();
    let claims_path = dir.join(format!("{name}.claims.json"));
    let csv_path = dir.join(format!("{name}.csv"));
    let stale = |path: &Path, message: String| mismatch(path, name, scale, seeds, message);
    let file = ClaimsFile::read(&claims_path)?;
    if file.scale != scale || file.seeds != seeds {
        let replicates =
            |k: Option<usize>| k.map_or(" with its default replicates".into(), |k| format!(" with --seeds {k}"));
        let made = format!(
            "made at scale {}{}, not at scale {}{}",
            file.scale.name(),
            replicates(file.seeds),
            scale.name(),
            replicates(seeds)
        );
        if file.scale != scale {
            return Err(stale(&claims_path, made));
        }
        // Only the replicate count differs: the file may be sound, read as it was made.
        let command = match reading {
            Reading::Verify => "verify",
            Reading::Rejudge => "rejudge",
        };
        return Err(Error::BadData {
            path: claims_path,
            message: format!(
                "{made}; read it as it was made with `cellsort {command} {name} --scale {}{}`",
                scale.name(),
                with_seeds(file.seeds)
            ),
        });
    }
    if file.experiment != name
        || (reading == Reading::Verify && (file.caption != exp.caption() || file.scale_note != exp.note(scale)))
    {
        return Err(stale(
            &claims_path,
            "its experiment name, caption or scale note is not the current code's".into(),
        ));
    }
    let table = Table::read(&csv_path)?;
    // A scan's plan replayed from the committed table, stage by stage.
    let mut plan = exp.plan(scale, seeds);
    loop {
        let more = exp.more_runs_table(scale, seeds, &plan, &table.first_runs(plan.len()));
        if more.is_empty() || plan.len() > file.runs.len() {
            break;
        }
        plan.extend(more);
    }
    if file.runs.len() != plan.len() {
        return Err(stale(
            &claims_path,
            format!(
                "lists {} runs; the current code's {name} has {}",
                file.runs.len(),
                plan.len()
            ),
        ));
    }
    if let Some(i) = (0..plan.len())
        .find(|&i| file.runs[i].config_sha256 != crate::run::sha256_hex(plan[i].config.canonical_json().as_bytes()))
    {
        return Err(stale(
            &claims_path,
            format!(
                "run {i} has another config than the current code's run {i} of {name} (seed {})",
                plan[i].config.seed
            ),
        ));
    }
    let lacking = (0..plan.len()).find(|&i| !has_prefix(&file.runs[i], &plan[i]));
    if let (Reading::Verify, Some(i)) = (reading, lacking) {
        return Err(stale(
            &claims_path,
            format!(
                "run {i} records no prefix of the current length (`cellsort rejudge {name} --scale {}{}` adds them)",
                scale.name(),
                with_seeds(seeds)
            ),
        ));
    }
    let runs = table.run_column(&csv_path)?;
    // Rows come run by run, in order: each row's run is the previous row's or the next.
    let mut previous: Option<usize> = None;
    for (row, &run) in runs.iter().enumerate() {
        let next = previous.map_or(0, |p| p + 1);
        if Some(run) != previous && run != next {
            return Err(stale(
                &csv_path,
                format!("row {}: run {run} out of order (expected run {next})", row + 2),
            ));
        }
        previous = Some(run);
    }
    let count = previous.map_or(0, |p| p + 1);
    if count != plan.len() {
        return Err(stale(
            &csv_path,
            format!("holds rows of {count} runs, not of each of the {} runs", plan.len()),
        ));
    }
    for (row, &run) in runs.iter().enumerate() {
        for (column, value) in identity_columns(&plan[run], &file.runs[run]) {
            if table.value(row, column).is_some_and(|v| v != value) {
                return Err(stale(
                    &csv_path,
                    format!("row {}: its `{column}` is not that of run {run}", row + 2),
                ));
            }
        }
    }
    // `rejudge` judges the table itself, once, to rewrite the claims.
    if reading == Reading::Verify && exp.judge_table(&table, &csv_path)? != file.claims {
        return Err(stale(
            &claims_path,
            "its claims are not what its table gives under the current rules".into(),
        ));
    }
    Ok(Committed {
        claims_path,
        csv_path,
        file,
        table,
        plan,
    })
}

/// Whether a committed run records the prefix its config has now.
fn has_prefix(run: &RunRef, planned: &Planned) -> bool {
    run.prefix
        .as_ref()
        .is_some_and(|p| p.steps == crate::run::prefix_steps(&planned.config))
}

/// Where `rejudge --redraw` finds (or makes) the runs that plots read.
#[derive(Debug, Clone)]
pub struct Redraw {
    pub cache: PathBuf,
    pub jobs: usize,
    pub progress: bool,
}

/// What [`rejudge_committed`] did.
#[derive(Debug)]
pub struct Rejudged {
    /// The rewritten claims files.
    pub files: Vec<ClaimsFile>,
    /// Runs simulated for their prefix (the first fiftieth of each).
    pub prefixes: usize,
    /// The runs the redrawn plots read (from the cache, simulated where it lacked them).
    pub drawn_runs: usize,
    /// Experiments whose plot reads runs and was left as it was (no `--redraw`).
    pub not_redrawn: Vec<&'static str>,
}

/// Re-judges experiments' committed claims from their committed tables in `dir` under the
/// current rules: each claims file is rewritten with the current caption, scale note and
/// claims, its runs unchanged but for a prefix added where one is missing (simulating
/// the first fiftieth of each such run, on all cores), and a plot drawn from the table
/// alone is drawn again — with `redraw`, every plot, from the runs it reads
/// ([`Experiment::drawn`]: for a snapshot, the run shown), taken from the cache or
/// simulated into it. Refuses (changing nothing) when a committed file's runs or table
/// are not what the current code asks for — that takes `figure`.
pub fn rejudge_committed(
    experiments: &[&dyn Tabled],
    scale: Scale,
    seeds: Option<usize>,
    dir: &Path,
    redraw: Option<&Redraw>,
) -> Result<Rejudged> {
    use rayon::prelude::*;
    let committed: Vec<Committed> = experiments
        .iter()
        .map(|e| read_committed_as(*e, scale, seeds, dir, Reading::Rejudge))
        .collect::<Result<_>>()?;
    // The prefixes missing anywhere, each distinct run simulated once.
    let mut lacking: std::collections::BTreeMap<&str, &RunConfig> = Default::default();
    for c in &committed {
        for (run, planned) in c.file.runs.iter().zip(&c.plan) {
            if !has_prefix(run, planned) {
                lacking.insert(&run.key, &planned.config);
            }
        }
    }
    let lacking: Vec<(&str, &RunConfig)> = lacking.into_iter().collect();
    let simulated: std::collections::HashMap<String, crate::run::Prefix> = lacking
        .par_iter()
        .map(|&(key, config)| Ok((key.to_string(), crate::run::prefix(config)?)))
        .collect::<Result<_>>()?;
    // The runs each plot reads, all made (or found) before anything is written.
    let drawn: Vec<Vec<usize>> = experiments
        .iter()
        .zip(&committed)
        .map(|(e, c)| super::harness::drawn(*e, &c.plan))
        .collect();
    let mut not_redrawn = Vec::new();
    let mut shown: Vec<Option<Vec<RunData>>> = Vec::new();
    match redraw {
        Some(r) => {
            let wanted: Vec<RunConfig> = committed
                .iter()
                .zip(&drawn)
                .flat_map(|(c, d)| d.iter().map(|&i| c.plan[i].config.clone()))
                .collect();
            let mut found = Cache::new(&r.cache).ensure(&wanted, r.jobs, r.progress)?.into_iter();
            for (c, d) in committed.iter().zip(&drawn) {
                let runs: Vec<RunData> = found.by_ref().take(d.len()).collect();
                // A plot shows the committed runs, not others of the same config.
                for (run, &i) in runs.iter().zip(d) {
                    if run.record.final_state_sha256 != c.file.runs[i].final_state_sha256 {
                        return Err(Error::BadData {
                            path: c.claims_path.clone(),
                            message: format!(
                                "run {i} ({}) ends in another state in the cache {} than the committed record says",
                                &run.key[..12],
                                r.cache.display()
                            ),
                        });
                    }
                }
                shown.push(Some(runs));
            }
        }
        None => {
            for (e, d) in experiments.iter().zip(&drawn) {
                if d.is_empty() {
                    shown.push(Some(Vec::new()));
                } else {
                    not_redrawn.push(e.name());
                    shown.push(None);
                }
            }
        }
    }
    let drawn_runs = match redraw {
        Some(_) => drawn.iter().map(Vec::len).sum(),
        None => 0,
    };
    let mut files = Vec::new();
    for ((exp, mut c), shown) in experiments.iter().zip(committed).zip(shown) {
        for (run, planned) in c.file.runs.iter_mut().zip(&c.plan) {
            if !has_prefix(run, planned) {
                run.prefix = Some(simulated[&run.key].clone());
            }
        }
        let file = ClaimsFile {
            caption: exp.caption().into(),
            scale_note: exp.note(scale),
            claims: exp.judge_table(&c.table, &c.csv_path)?,
            ..c.file
        };
        write_atomic(
            &c.claims_path,
            serde_json::to_string_pretty(&file).expect("serialisable").as_bytes(),
        )?;
        if let Some(runs) = shown {
            exp.plot_table(&runs, &c.table, dir)?;
        }
        files.push(file);
    }
    Ok(Rejudged {
        files,
        prefixes: simulated.len(),
        drawn_runs,
        not_redrawn,
    })
}

/// How much of a committed figure [`verify_committed`] re-simulates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resimulate {
    /// Every experiment's spot-check runs.
    SpotChecks,
    /// Every experiment's spot-check runs to their recorded prefix only (a fiftieth of
    /// each): the same trajectory's start, for the checks' 1024-cell runs in seconds.
    Prefixes,
}

/// Judges experiments from their committed files in `dir` (made at `scale`, with the
/// replicate override `seeds`) and proves
/// that those files come from the current code: [`read_committed`]'s checks, then (with
/// [`Resimulate::SpotChecks`]) every experiment's spot-check runs are simulated afresh
/// (in a temporary cache, all at once, on `jobs` threads) and must give the committed
/// table rows and final state bit for bit, or (with [`Resimulate::Prefixes`]) simulated
/// to their recorded prefixes only and must reach those states. Returns the committed claims files and the
/// number of runs re-simulated.
pub fn verify_committed(
    experiments: &[&dyn Tabled],
    scale: Scale,
    seeds: Option<usize>,
    dir: &Path,
    jobs: usize,
    progress: bool,
    resimulate: Resimulate,
) -> Result<(Vec<ClaimsFile>, usize)> {
    let committed: Vec<Committed> = experiments
        .iter()
        .map(|e| read_committed(*e, scale, seeds, dir))
        .collect::<Result<_>>()?;
    let checks: Vec<(usize, usize)> = experiments
        .iter()
        .enumerate()
        .flat_map(|(k, e)| {
            e.spot_checks(scale, &committed[k].plan)
                .into_iter()
                .map(move |i| (k, i))
        })
        .collect();
    if resimulate == Resimulate::Prefixes {
        return verify_prefixes(experiments, scale, &committed, &checks, jobs);
    }
    let configs: Vec<RunConfig> = checks
        .iter()
        .map(|&(k, i)| committed[k].plan[i].config.clone())
        .collect();
    // Removed when dropped.
    let scratch = tempfile::Builder::new()
        .prefix("cellsort-verify-")
        .tempdir()
        .map_err(|e| Error::io(std::env::temp_dir(), e))?;
    let fresh = Cache::new(scratch.path()).ensure(&configs, jobs, progress)?;
    for (&(k, i), run) in checks.iter().zip(&fresh) {
        let c = &committed[k];
        let name = experiments[k].name();
        let stale = |path: &Path, message: String| mismatch(path, name, scale, seeds, message);
        let what = format!(
            "run {i} of {name} (ζe = {}, ζc = {}, seed {})",
            run.config().zeta_first,
            run.config().zeta_second,
            run.config().seed
        );
        if run.record.final_state_sha256 != c.file.runs[i].final_state_sha256 {
            return Err(stale(
                &c.claims_path,
                format!(
                    "{what} re-simulated ends in another state (sha256 {}, committed {})",
                    run.record.final_state_sha256, c.file.runs[i].final_state_sha256
                ),
            ));
        }
        let rows = experiments[k].rows_table(scale, &c.plan, i, run)?;
        if rows != c.table.run_rows(i) {
            return Err(stale(
                &c.csv_path,
                format!("{what} re-simulated gives other rows than the committed ones"),
            ));
        }
    }
    let unique: std::collections::HashSet<String> = fresh.iter().map(|r| r.key.clone()).collect();
    Ok((committed.into_iter().map(|c| c.file).collect(), unique.len()))
}

/// [`verify_committed`]'s `Prefixes`: each spot check's prefix simulated afresh (on `jobs`
/// threads) must be the one its claims file records.
fn verify_prefixes(
    experiments: &[&dyn Tabled],
    scale: Scale,
    committed: &[Committed],
    checks: &[(usize, usize)],
    jobs: usize,
) -> Result<(Vec<ClaimsFile>, usize)> {
    use rayon::prelude::*;
    let fresh: Vec<crate::run::Prefix> = crate::jobs::pool(jobs)?.install(|| {
        checks
            .par_iter()
            .map(|&(k, i)| crate::run::prefix(&committed[k].plan[i].config))
            .collect::<Result<_>>()
    })?;
    for (&(k, i), p) in checks.iter().zip(&fresh) {
        let c = &committed[k];
        let recorded = c.file.runs[i].prefix.as_ref().expect("read_committed demands prefixes");
        if p != recorded {
            return Err(mismatch(
                &c.claims_path,
                experiments[k].name(),
                scale,
                c.file.seeds,
                format!(
                    "run {i} re-simulated for {} steps reaches another state (sha256 {}, committed {})",
                    p.steps, p.state_sha256, recorded.state_sha256
                ),
            ));
        }
    }
    let unique: std::collections::HashSet<&String> =
        checks.iter().map(|&(k, i)| &committed[k].file.runs[i].key).collect();
    Ok((committed.iter().map(|c| c.file.clone()).collect(), unique.len()))
}
