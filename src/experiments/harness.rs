//! The orchestration of figures: plan an experiment's runs, have the cache make or reuse
//! them (a scan stage by stage), tabulate, draw and judge them, and write the table,
//! the plot and the claims file. (Proving committed figures is `committed`; what the
//! terminal and the snapshots show is `present`.)

use super::{configs, ClaimsFile, Planned, RunRef, Scale, Table, Tabled};
use crate::error::{Error, Result};
use crate::jobs::{Cache, RunData};
use crate::run::{write_atomic, RunConfig};
use std::path::{Path, PathBuf};

/// How to make figures.
#[derive(Debug, Clone)]
pub struct FigureOptions {
    pub scale: Scale,
    pub seeds: Option<usize>,
    pub jobs: usize,
    pub out: PathBuf,
    pub cache: PathBuf,
    pub progress: bool,
    /// Steps between the checkpoints of each run [default: a hundredth of the run].
    pub checkpoint_every: Option<u64>,
    /// At the full scale, compute missing runs here rather than stop and say how to
    /// submit them to a cluster.
    pub local: bool,
}

/// The distinct runs (by cache key) the experiments need, in the order they first
/// appear.
pub fn distinct_runs(experiments: &[&dyn Tabled], scale: Scale, seeds: Option<usize>) -> Vec<RunConfig> {
    distinct_configs(experiments.iter().flat_map(|e| e.plan(scale, seeds)))
}

/// The distinct runs (by cache key) of planned runs, in the order they first appear.
pub fn distinct_configs(plan: impl IntoIterator<Item = Planned>) -> Vec<RunConfig> {
    let mut seen = std::collections::HashSet::new();
    plan.into_iter()
        .map(|p| p.config)
        .filter(|c| seen.insert(crate::jobs::run_key(c)))
        .collect()
}

/// The command line `cellsort COMMAND NAME --scale S [--seeds K] --cache CACHE`, for
/// messages that tell what to run next.
pub fn plan_command(command: &str, name: &str, scale: Scale, seeds: Option<usize>, cache: &Path) -> String {
    format!(
        "cellsort {command} {name} --scale {}{} --cache {}",
        scale.name(),
        with_seeds(seeds),
        cache.display()
    )
}

/// " --seeds K" for a replicate override, nothing without one.
pub(super) fn with_seeds(seeds: Option<usize>) -> String {
    seeds.map_or(String::new(), |k| format!(" --seeds {k}"))
}

/// At the full scale (unless `local`), an error naming the runs not yet in the cache
/// and the commands that submit them and show their progress.
fn check_full_scale_runs(experiments: &[&dyn Tabled], opts: &FigureOptions) -> Result<()> {
    if opts.scale != Scale::Full || opts.local {
        return Ok(());
    }
    let runs = distinct_runs(experiments, opts.scale, opts.seeds);
    let standing = crate::jobs::slurm::Standing::of(&opts.cache, &runs);
    let missing = standing.not_finished();
    if missing.is_empty() {
        return Ok(());
    }
    let names: Vec<&str> = experiments.iter().map(|e| e.name()).collect();
    let name = if names.len() == 1 { names[0] } else { "all" };
    let command = |c: &str| plan_command(c, name, opts.scale, opts.seeds, &opts.cache);
    let keys: Vec<String> = missing
        .iter()
        .take(6)
        .map(|c| crate::jobs::run_key(c)[..12].to_string())
        .collect();
    let more = if missing.len() > keys.len() {
        format!(" and {} more", missing.len() - keys.len())
    } else {
        String::new()
    };
    Err(Error::Refused {
        message: format!(
            "{} of {} runs of {name} at scale full are not in the cache {} ({}{more}): submit them with `{}` and follow them with `{}`, or compute them on this machine with `--local`",
            missing.len(),
            runs.len(),
            opts.cache.display(),
            keys.join(", "),
            command("slurm"),
            command("status")
        ),
    })
}

/// An experiment's table from its finished runs (in the order of `plan`).
fn table_of(exp: &dyn Tabled, scale: Scale, plan: &[Planned], runs: &[RunData]) -> Result<Table> {
    let mut table = Table::default();
    for (i, run) in runs.iter().enumerate() {
        table.push_run(i, exp.rows_table(scale, plan, i, run)?)?;
    }
    Ok(table)
}

/// Runs (or reuses) what the experiments need — all their runs at once, in parallel —
/// then writes each one's table, plot and claims. Returns each experiment's claims file.
pub fn make_figures(experiments: &[&dyn Tabled], opts: &FigureOptions) -> Result<Vec<ClaimsFile>> {
    if opts.seeds == Some(0) {
        return Err(Error::invalid("--seeds", "must be at least 1"));
    }
    check_full_scale_runs(experiments, opts)?;
    let mut plans: Vec<Vec<Planned>> = experiments.iter().map(|e| e.plan(opts.scale, opts.seeds)).collect();
    let cache = Cache::new(&opts.cache).with_options(crate::run::RunOptions {
        checkpoint_every: opts.checkpoint_every,
        ..Default::default()
    });
    // Every experiment's runs at once; then a scan's next stage, until none asks for
    // more. Each stage asks the cache for that stage's new runs only, and tabulates
    // again only the experiments that grew (an experiment that asked for nothing more
    // is done: its plan and table no longer change).
    let n = experiments.len();
    let mut runs: Vec<Vec<RunData>> = (0..n).map(|_| Vec::new()).collect();
    let mut tables: Vec<Table> = (0..n).map(|_| Table::default()).collect();
    let mut growing = vec![true; n];
    while growing.contains(&true) {
        let new: Vec<RunConfig> = plans
            .iter()
            .zip(&runs)
            .flat_map(|(plan, done)| configs(&plan[done.len()..]))
            .collect();
        let mut fresh = cache.ensure(&new, opts.jobs, opts.progress)?.into_iter();
        for (i, exp) in experiments.iter().enumerate() {
            if !growing[i] {
                continue;
            }
            let plan = &mut plans[i];
            let new_here = plan.len() - runs[i].len();
            runs[i].extend(fresh.by_ref().take(new_here));
            tables[i] = table_of(*exp, opts.scale, plan, &runs[i])?;
            let more = exp.more_runs_table(opts.scale, opts.seeds, plan, &tables[i]);
            growing[i] = !more.is_empty();
            plan.extend(more);
        }
    }
    std::fs::create_dir_all(&opts.out).map_err(|e| Error::io(&opts.out, e))?;
    let prefixes: Vec<Vec<crate::run::Prefix>> = runs
        .iter()
        .map(|r| cache.prefixes(r, opts.jobs, opts.progress))
        .collect::<Result<_>>()?;
    let mut files = Vec::new();
    for ((((exp, plan), runs), table), prefixes) in experiments.iter().zip(&plans).zip(&runs).zip(tables).zip(prefixes)
    {
        let csv_path = opts.out.join(format!("{}.csv", exp.name()));
        write_atomic(&csv_path, &table.to_csv())?;
        draw(*exp, plan, runs, &table, &opts.out)?;
        let file = ClaimsFile {
            experiment: exp.name().into(),
            caption: exp.caption().into(),
            scale: opts.scale,
            seeds: opts.seeds,
            scale_note: exp.note(opts.scale),
            claims: exp.judge_table(&table, &csv_path)?,
            runs: runs
                .iter()
                .zip(prefixes)
                .map(|(r, prefix)| RunRef {
                    key: r.key.clone(),
                    config_sha256: r.record.config_sha256.clone(),
                    final_state_sha256: r.record.final_state_sha256.clone(),
                    prefix: Some(prefix),
                })
                .collect(),
            cpu_hours: opts
                .scale
                .is_check()
                .then(|| runs.iter().map(|r| r.record.wall_seconds).sum::<f64>() / 3600.0),
        };
        let path = opts.out.join(format!("{}.claims.json", exp.name()));
        write_atomic(
            &path,
            serde_json::to_string_pretty(&file).expect("serialisable").as_bytes(),
        )?;
        files.push(file);
    }
    Ok(files)
}

/// The runs of `plan` whose files the experiment's plot reads
/// ([`Experiment::drawn`](super::Experiment::drawn)), in
/// plan order, each once.
pub(super) fn drawn(exp: &dyn Tabled, plan: &[Planned]) -> Vec<usize> {
    let mut drawn = exp.drawn(plan);
    drawn.sort_unstable();
    drawn.dedup();
    drawn
}

/// Draws an experiment's plot from its table and, of its finished runs (`runs`, in the
/// order of `plan`), those it reads.
fn draw(exp: &dyn Tabled, plan: &[Planned], runs: &[RunData], table: &Table, out: &Path) -> Result<()> {
    let drawn = drawn(exp, plan);
    if drawn.len() == runs.len() {
        exp.plot_table(runs, table, out)
    } else {
        let shown: Vec<RunData> = drawn.iter().map(|&i| runs[i].clone()).collect();
        exp.plot_table(&shown, table, out)
    }
}
