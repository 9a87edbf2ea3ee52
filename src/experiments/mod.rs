//! Experiments: one per panel of the paper, by name (SPEC §3). An experiment module only
//! *describes*: the runs (initial condition, parameters per scale), how the recorded
//! data become its plot and table, and which claims (SPEC §4) it checks. Running and
//! caching is `jobs`; drawing is `plot`; physics is the simulator's.
//!
//! **Invariant:** an experiment module never computes forces or steps a tissue.

mod cluster;
mod curves;
mod fig1;
mod fig1_map;
mod fig1_scale;
mod fig2;
mod fig3;
mod movie_s1;
mod paper;
mod paper_numbers;
mod paper_runs;
mod report;
mod s1;
mod s10;
mod s4;
mod s5;
mod s6;
mod s7;
mod s8;
mod s9;
mod scales;
mod snapshot;
mod stats;
mod sweep;
mod table;
mod target_shape;

use crate::error::{Error, Result};
use crate::jobs::{Cache, RunData};
use crate::run::{write_atomic, RunConfig};
pub use report::{checks_page, claims_document, review_page, with_experiments_table};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
pub use table::Table;

/// How big a run is (SPEC §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Scale {
    /// Seconds; for testing the plumbing, never for judging a claim.
    Smoke,
    /// The default: smaller and shorter, chosen so the claims can still be judged
    /// (CPU-hours per figure: `cellsort list`).
    Reduced,
    /// The paper's sizes, times and repeats (a cluster job).
    Full,
    /// A check of the reduced scale (`figures/checks/`): the paper's 32 × 32 tissue at the
    /// reduced t_end, with replicates of its own seeds, on the points that decide each
    /// claim part — judged by the same rules and set beside the reduced verdicts.
    Larger,
}

impl Scale {
    pub const ALL: [Scale; 4] = [Scale::Smoke, Scale::Reduced, Scale::Full, Scale::Larger];

    pub fn name(self) -> &'static str {
        match self {
            Scale::Smoke => "smoke",
            Scale::Reduced => "reduced",
            Scale::Full => "full",
            Scale::Larger => "larger",
        }
    }
}

/// PASS, FAIL, or UNDECIDED: the data can neither show the claim nor refute it (too few
/// replicates, too much spread, a grid too coarse, or a part only a longer or larger run
/// can judge), with the reason in its numbers. UNDECIDED is never counted as PASS.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum Verdict {
    Pass,
    Fail,
    Undecided,
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Verdict::Pass => "PASS",
            Verdict::Fail => "FAIL",
            Verdict::Undecided => "UNDECIDED",
        })
    }
}

impl Verdict {
    pub fn from_bool(ok: bool) -> Self {
        if ok {
            Verdict::Pass
        } else {
            Verdict::Fail
        }
    }

    /// The verdict of several together (a claim's parts, or the experiments that judge
    /// a claim): FAIL if any fails, UNDECIDED if any is undecided or there are none,
    /// PASS otherwise.
    pub fn of_all(verdicts: impl IntoIterator<Item = Verdict>) -> Verdict {
        let (mut any, mut open) = (false, false);
        for v in verdicts {
            match v {
                Verdict::Fail => return Verdict::Fail,
                Verdict::Undecided => open = true,
                Verdict::Pass => {}
            }
            any = true;
        }
        if any && !open {
            Verdict::Pass
        } else {
            Verdict::Undecided
        }
    }
}

/// One claim of the paper, checked on this experiment's data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Claim {
    /// The claim's number in SPEC §4.
    pub id: String,
    pub statement: String,
    /// The rule applied, with its tolerances, in words.
    pub rule: String,
    /// PASS only if every part passes.
    pub verdict: Verdict,
    /// Where it holds and where it fails, with the deciding numbers, in one line.
    pub numbers: String,
    /// Each curve's (or condition's) own result.
    pub parts: Vec<ClaimPart>,
}

/// The result of a claim on one curve (or one of its conditions).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClaimPart {
    /// Which curve or condition, e.g. `ζe = 0.8`.
    pub scope: String,
    pub verdict: Verdict,
    pub numbers: String,
}

impl ClaimPart {
    /// A part from a rule's finding (an undecided finding says why in its numbers).
    pub fn of(scope: impl Into<String>, finding: stats::Finding) -> ClaimPart {
        ClaimPart {
            scope: scope.into(),
            verdict: match finding.outcome {
                stats::Outcome::Holds => Verdict::Pass,
                stats::Outcome::Fails => Verdict::Fail,
                stats::Outcome::Undecided => Verdict::Undecided,
            },
            numbers: finding.numbers,
        }
    }
}

impl Claim {
    /// A claim judged part by part: PASS if every part passes, FAIL if any fails, and
    /// otherwise UNDECIDED (nothing to judge is UNDECIDED too); the summary says where it
    /// holds and gives the numbers of every part that fails or is undecided.
    pub fn from_parts(id: &str, statement: &str, rule: String, parts: Vec<ClaimPart>) -> Claim {
        let scopes = |v: Verdict| -> Vec<&str> {
            parts
                .iter()
                .filter(|p| p.verdict == v)
                .map(|p| p.scope.as_str())
                .collect()
        };
        let (holds, fails, open) = (scopes(Verdict::Pass), scopes(Verdict::Fail), scopes(Verdict::Undecided));
        let listed = |v: Verdict| -> String {
            parts
                .iter()
                .filter(|p| p.verdict == v)
                .map(|p| format!("at {}: {}", p.scope, p.numbers))
                .collect::<Vec<_>>()
                .join("; ")
        };
        let numbers = if parts.is_empty() {
            "nothing to judge: no curve of the claim is in the data".to_string()
        } else if fails.is_empty() && open.is_empty() {
            format!("holds for {}", holds.join("; "))
        } else {
            let mut text = if holds.is_empty() {
                "holds nowhere".to_string()
            } else {
                format!("holds for {}", holds.join("; "))
            };
            if !fails.is_empty() {
                text += &format!("; fails {}", listed(Verdict::Fail));
            }
            if !open.is_empty() {
                text += &format!("; undecided {}", listed(Verdict::Undecided));
            }
            text
        };
        Claim {
            id: id.into(),
            statement: statement.into(),
            rule,
            verdict: Verdict::of_all(parts.iter().map(|p| p.verdict)),
            numbers,
            parts,
        }
    }
}

/// A figure panel of the paper as a named, runnable description.
///
/// Every experiment has a table (`NAME.csv`): rows that each come from one run, holding the
/// plotted data and everything its claims are judged on, so that its claims can be judged
/// from the committed table alone and a re-simulated run checked against its rows.
pub trait Experiment: Sync {
    /// The experiment's name (e.g. `fig1d`).
    fn name(&self) -> &'static str;
    /// The panel's caption in a line.
    fn caption(&self) -> &'static str;
    /// What a scale runs, how it is reduced from the paper, and why it can judge the claims.
    fn scale_note(&self, scale: Scale) -> String;
    /// The runs at a scale; `seeds` overrides the number of replicates per point. (The
    /// harness asks [`Experiment::plan`], which leaves out a check that is not made.)
    fn runs(&self, scale: Scale, seeds: Option<usize>) -> Vec<RunConfig>;
    /// Whether its check of the reduced scale (`Scale::Larger`) is made: by default it is,
    /// with the runs `runs` gives there.
    fn check(&self) -> Check {
        Check::Made
    }
    /// The runs the harness makes at a scale: `runs`, but none at `larger` for a check
    /// that is not made ([`Experiment::check`]).
    fn plan(&self, scale: Scale, seeds: Option<usize>) -> Vec<RunConfig> {
        match (scale, self.check()) {
            (Scale::Larger, Check::Declared | Check::None(_)) => Vec::new(),
            _ => self.runs(scale, seeds),
        }
    }
    /// The scale note the harness shows: `scale_note`, but at `larger` for a check that is
    /// not made, why not (and for a declared one, also its runs and their estimated cost).
    fn note(&self, scale: Scale) -> String {
        match (scale, self.check()) {
            (Scale::Larger, Check::None(why)) => format!("no check: {why}"),
            (Scale::Larger, Check::Declared) => format!(
                "{} — declared, not run yet: {}",
                self.scale_note(scale),
                run_cost(&self.runs(scale, None))
            ),
            _ => self.scale_note(scale),
        }
    }
    /// The table rows (without the `run` column) of run `index` of `plan` (what `runs`
    /// gave), from that finished run alone.
    fn rows(&self, scale: Scale, plan: &[RunConfig], index: usize, run: &RunData) -> Result<Table>;
    /// Draws `NAME.svg` into `out` from the finished runs (in the order of `runs`) and the table.
    fn plot(&self, runs: &[RunData], table: &Table, out: &Path) -> Result<()>;
    /// The claims, judged from the table alone (`source` names it in errors).
    fn judge(&self, table: &Table, source: &Path) -> Result<Vec<Claim>>;
    /// For a scan, whose runs depend on what earlier ones found: the runs to add to
    /// `plan` (what `runs` gave, plus what earlier calls added) now that its runs have
    /// given `table` (their rows, in plan order). Asked again after each addition until
    /// it adds none; by default it adds none. It must read the table alone, so that
    /// `verify` can replay the plan from a committed table. (`slurm` and `status` know a
    /// scan's first stage only, the runs `runs` gives.)
    fn more_runs(&self, _scale: Scale, _seeds: Option<usize>, _plan: &[RunConfig], _table: &Table) -> Vec<RunConfig> {
        Vec::new()
    }
    /// The value its claims compare between points, each point with its replicates (e.g.
    /// SI at t_end per (ζe, ζc)), read from its table: what the checks page compares
    /// between the reduced scale and its check (whether a pair of points ordered at one is
    /// reversed at the other). None by default: a figure of one point, or none to compare.
    fn compared(&self, _table: &Table, _source: &Path) -> Result<Option<Compared>> {
        Ok(None)
    }
    /// Whether `plot` reads the table alone (no run's files), so that `rejudge` can draw
    /// it again without the runs.
    fn draws_from_table_alone(&self) -> bool {
        false
    }
    /// The runs (indices into `plan`) that `verify` simulates afresh to show that a
    /// committed table comes from the current code: by default the middle one and the
    /// last (in a sweep the first is usually a passive point, which tests little).
    fn spot_checks(&self, _scale: Scale, plan: &[RunConfig]) -> Vec<usize> {
        let mut v = vec![plan.len() / 2, plan.len().saturating_sub(1)];
        v.dedup();
        v.retain(|&i| i < plan.len());
        v
    }
}

/// The points an experiment's claims compare, by name, each with its replicates' values
/// of `what` ([`Experiment::compared`]). Points of one run are left out: a single run has
/// no spread to order a pair by.
#[derive(Debug, Clone)]
pub struct Compared {
    pub what: &'static str,
    pub points: Vec<(String, stats::Point)>,
}

impl Compared {
    /// The points of `values` (name, value per run), grouped by name in first-seen order,
    /// those with fewer than two runs left out.
    pub fn of(what: &'static str, values: impl IntoIterator<Item = (String, f64)>) -> Compared {
        let mut points: Vec<(String, stats::Point)> = Vec::new();
        for (name, v) in values {
            match points.iter_mut().find(|(n, _)| *n == name) {
                Some((_, p)) => p.values.push(v),
                None => points.push((name, stats::Point { x: 0.0, values: vec![v] })),
            }
        }
        points.retain(|(_, p)| p.n() >= 2);
        Compared { what, points }
    }
}

/// Whether an experiment's check of the reduced scale (`--scale larger`) is made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Check {
    /// Its runs at `larger` are made and judged like any other scale's.
    Made,
    /// Its runs at `larger` are declared (what `runs` gives there) but not made yet: the
    /// harness asks for none, and the scale note says how many and their cost.
    Declared,
    /// No check, for this reason (it judges no claim, another experiment checks its
    /// claims, or its larger runs are not declared yet).
    None(&'static str),
}

/// Every experiment, in the paper's order.
pub fn registry() -> Vec<&'static dyn Experiment> {
    let mut all = fig1::experiments();
    all.push(&fig1_scale::ScaleStudy);
    all.push(&fig1_map::SiMap);
    all.extend(fig2::experiments());
    all.extend(fig3::experiments());
    all.push(&s1::T1Schematic);
    all.extend(target_shape::experiments());
    all.push(&s4::SameSign);
    all.push(&s5::PolarCluster);
    all.push(&s6::PairApart);
    all.push(&s7::PassiveEnergy);
    all.push(&s8::AreaElasticity);
    all.push(&s9::Dispersion);
    all.push(&s10::T1Thresholds);
    all.push(&movie_s1::Movie);
    all.push(&paper_runs::PaperRuns);
    all
}

/// The experiment of that name, or an error listing the known names.
pub fn find(name: &str) -> Result<&'static dyn Experiment> {
    registry().into_iter().find(|e| e.name() == name).ok_or_else(|| {
        let known: Vec<&str> = registry().iter().map(|e| e.name()).collect();
        // The nearest name, if a typo away (two edits at most).
        let near = known
            .iter()
            .map(|k| (strsim::levenshtein(name, k), k))
            .min()
            .filter(|(d, _)| *d <= 2)
            .map(|(_, k)| format!(" (did you mean `{k}`?)"))
            .unwrap_or_default();
        Error::invalid(
            "experiment",
            format!("unknown experiment `{name}`{near}; known: {}, all", known.join(", ")),
        )
    })
}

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
pub fn distinct_runs(experiments: &[&dyn Experiment], scale: Scale, seeds: Option<usize>) -> Vec<RunConfig> {
    let mut seen = std::collections::HashSet::new();
    experiments
        .iter()
        .flat_map(|e| e.plan(scale, seeds))
        .filter(|c| seen.insert(crate::jobs::run_key(c)))
        .collect()
}

/// The command line `cellsort COMMAND NAME --scale S [--seeds K] --cache CACHE`, for
/// messages that tell what to run next.
pub fn plan_command(command: &str, name: &str, scale: Scale, seeds: Option<usize>, cache: &Path) -> String {
    let seeds = seeds.map_or(String::new(), |k| format!(" --seeds {k}"));
    format!(
        "cellsort {command} {name} --scale {}{seeds} --cache {}",
        scale.name(),
        cache.display()
    )
}

/// At the full scale (unless `local`), an error naming the runs not yet in the cache
/// and the commands that submit them and show their progress.
fn check_full_scale_runs(experiments: &[&dyn Experiment], opts: &FigureOptions) -> Result<()> {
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

/// One run behind a figure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRef {
    /// Its cache key (changes with the code version).
    pub key: String,
    /// sha256 of its resolved config (independent of the code version).
    pub config_sha256: String,
    /// sha256 of its final state's exact bits.
    pub final_state_sha256: String,
}

/// The claims file written beside a figure.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ClaimsFile {
    pub experiment: String,
    pub caption: String,
    pub scale: Scale,
    /// The replicate override (`--seeds`), if any.
    pub seeds: Option<usize>,
    pub scale_note: String,
    pub claims: Vec<Claim>,
    /// The runs behind the figure, in the order of the table's `run` column.
    pub runs: Vec<RunRef>,
    /// At the check scale `larger`: the CPU-hours its runs took (the sum of their
    /// recorded wall times, each run on one core), for the checks page.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cpu_hours: Option<f64>,
}

impl ClaimsFile {
    /// A claims file from disk (an error naming the file if it is not one).
    pub fn read(path: &Path) -> Result<ClaimsFile> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        serde_json::from_str(&text).map_err(|e| Error::BadData {
            path: path.into(),
            message: format!("not a claims file: {e}"),
        })
    }
}

/// An experiment's table from its finished runs (in the order of `plan`).
pub fn table_of(exp: &dyn Experiment, scale: Scale, plan: &[RunConfig], runs: &[RunData]) -> Result<Table> {
    let mut table = Table::default();
    for (i, run) in runs.iter().enumerate() {
        table.push_run(i, exp.rows(scale, plan, i, run)?)?;
    }
    Ok(table)
}

/// Runs (or reuses) what the experiments need — all their runs at once, in parallel —
/// then writes each one's table, plot and claims. Returns each experiment's claims file.
pub fn make_figures(experiments: &[&dyn Experiment], opts: &FigureOptions) -> Result<Vec<ClaimsFile>> {
    if opts.seeds == Some(0) {
        return Err(Error::invalid("--seeds", "must be at least 1"));
    }
    check_full_scale_runs(experiments, opts)?;
    let mut plans: Vec<Vec<RunConfig>> = experiments.iter().map(|e| e.plan(opts.scale, opts.seeds)).collect();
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
            .flat_map(|(plan, done)| plan[done.len()..].iter().cloned())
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
            let more = exp.more_runs(opts.scale, opts.seeds, plan, &tables[i]);
            growing[i] = !more.is_empty();
            plan.extend(more);
        }
    }
    std::fs::create_dir_all(&opts.out).map_err(|e| Error::io(&opts.out, e))?;
    let mut files = Vec::new();
    for ((exp, runs), table) in experiments.iter().zip(&runs).zip(tables) {
        let csv_path = opts.out.join(format!("{}.csv", exp.name()));
        write_atomic(&csv_path, &table.to_csv())?;
        exp.plot(runs, &table, &opts.out)?;
        let file = ClaimsFile {
            experiment: exp.name().into(),
            caption: exp.caption().into(),
            scale: opts.scale,
            seeds: opts.seeds,
            scale_note: exp.note(opts.scale),
            claims: exp.judge(&table, &csv_path)?,
            runs: runs
                .iter()
                .map(|r| RunRef {
                    key: r.key.clone(),
                    config_sha256: r.record.config_sha256.clone(),
                    final_state_sha256: r.record.final_state_sha256.clone(),
                })
                .collect(),
            cpu_hours: (opts.scale == Scale::Larger)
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

/// The claims as a table, for the terminal: each claim's verdict, then each part's.
pub fn claims_table(files: &[ClaimsFile]) -> String {
    let mut s = String::new();
    for f in files.iter().filter(|f| !f.claims.is_empty()) {
        for c in &f.claims {
            s += &format!(
                "{:<10} claim {:<3} {:<5} {}\n",
                f.experiment, c.id, c.verdict, c.statement
            );
            for p in &c.parts {
                s += &format!("{:<22}{:<5} {}: {}\n", "", p.verdict, p.scope, p.numbers);
            }
        }
    }
    if s.is_empty() {
        s = "(no claims checked by these experiments)\n".into();
    }
    if files.iter().any(|f| f.scale == Scale::Smoke) {
        s += "(smoke scale: plumbing only; these verdicts judge nothing)\n";
    }
    s
}

/// `cellsort list`: every experiment with its caption and scales.
pub fn list() -> String {
    let mut s = format!(
        "Each scale: what it runs, then [distinct runs, CPU-hours at {LIST_NS_PER_CELL_STEP} ns per cell-step \
         (a 2-core AVX2 machine; strong activity costs more); a scan's first stage only, and \
         runs that stop early counted in full].\n\n"
    );
    for e in registry() {
        s += &format!("{:<8} {}\n", e.name(), e.caption());
        for scale in Scale::ALL {
            // A check not made asks for no runs (its note says why, or what it would cost).
            let cost = if e.plan(scale, None).is_empty() {
                "no runs".into()
            } else {
                plan_cost(&[e], scale)
            };
            s += &format!("{:<8}   {:<8} {} [{cost}]\n", "", scale.name(), e.note(scale));
        }
    }
    s += "all      every experiment, their shared runs once\n";
    for scale in Scale::ALL {
        s += &format!("{:<8}   {:<8} [{}]\n", "", scale.name(), plan_cost(&registry(), scale));
    }
    s
}

/// "N runs, H CPU-h": the experiments' distinct runs at `scale` (a scan's first stage)
/// and their CPU time at [`LIST_NS_PER_CELL_STEP`].
pub fn plan_cost(experiments: &[&dyn Experiment], scale: Scale) -> String {
    run_cost(&distinct_runs(experiments, scale, None))
}

/// "N runs, H CPU-h": the runs and their CPU time at [`LIST_NS_PER_CELL_STEP`].
pub(super) fn run_cost(runs: &[RunConfig]) -> String {
    let cell_steps: f64 = runs.iter().map(|r| r.n_cells() as f64 * r.total_steps() as f64).sum();
    let hours = cell_steps * LIST_NS_PER_CELL_STEP * 1e-9 / 3600.0;
    format!("{}, {}", crate::jobs::counted(runs.len(), "run"), cpu_hours(hours))
}

/// The cost per cell-step `list` estimates with: 256-cell runs on the development
/// machine (AVX2, two at a time on its two cores) took 39–48 ns per cell-step at
/// moderate activity and 55 at (ζe, ζc) = (0.8, −0.8).
const LIST_NS_PER_CELL_STEP: f64 = 48.0;

/// "0.2 CPU-h", "12 CPU-h", "< 0.01 CPU-h".
fn cpu_hours(h: f64) -> String {
    if h < 0.01 {
        "< 0.01 CPU-h".into()
    } else if h < 10.0 {
        format!("{h:.2} CPU-h")
    } else {
        format!("{h:.0} CPU-h")
    }
}

/// Verdicts as `experiment claim N: VERDICT` lines, then one per part
/// (`experiment claim N [scope]: VERDICT`), sorted: what `validate` compares.
pub fn verdict_lines(files: &[ClaimsFile]) -> Vec<String> {
    let mut v: Vec<String> = Vec::new();
    for f in files {
        for c in &f.claims {
            v.push(format!("{} claim {}: {}", f.experiment, c.id, c.verdict));
            for p in &c.parts {
                v.push(format!("{} claim {} [{}]: {}", f.experiment, c.id, p.scope, p.verdict));
            }
        }
    }
    v.sort();
    v
}

/// The verdict lines in insta's snapshot format (so `cargo insta` can review them too).
pub fn verdict_snapshot(lines: &[String]) -> String {
    format!(
        "---\nsource: cellsort validate\nexpression: verdicts\n---\n{}\n",
        lines.join("\n")
    )
}

/// The verdict lines of a snapshot file (the part after insta's header).
pub fn parse_verdict_snapshot(text: &str) -> Vec<String> {
    let body = match text.strip_prefix("---\n").and_then(|rest| rest.split_once("\n---\n")) {
        Some((_, body)) => body,
        None => text,
    };
    body.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(String::from)
        .collect()
}

/// The committed files of one experiment, read back.
struct Committed {
    claims_path: PathBuf,
    csv_path: PathBuf,
    file: ClaimsFile,
    table: Table,
    plan: Vec<RunConfig>,
}

fn mismatch(path: &Path, name: &str, scale: Scale, message: String) -> Error {
    Error::BadData {
        path: path.into(),
        message: format!(
            "{message}; remake it with `cellsort figure {name} --scale {}` and commit the result",
            scale.name()
        ),
    }
}

/// The columns a table row may carry that follow from its run's config or record alone:
/// checked for every row of every run, without simulating.
fn identity_columns(config: &RunConfig, run: &RunRef) -> [(&'static str, String); 5] {
    [
        ("seed", config.seed.to_string()),
        ("zeta_extensile", Table::cell(config.zeta_extensile)),
        ("zeta_contractile", Table::cell(config.zeta_contractile)),
        ("n_cells", config.n_cells().to_string()),
        ("final_state_sha256", run.final_state_sha256.clone()),
    ]
}

/// Reads an experiment's committed `NAME.claims.json` and `NAME.csv` from `dir` and checks,
/// without simulating, that they are the current code's description of `scale`: the
/// claims file names this experiment at that scale, without a replicate override, with
/// its current caption and scale note; it lists exactly the runs the experiment asks
/// for (by config sha256, in order); the table has rows of each of them, in run order,
/// whose seed, activities, size and final-state sha256 (where the table has them) are
/// those runs'; and its claims are what the table gives.
fn read_committed(exp: &dyn Experiment, scale: Scale, dir: &Path) -> Result<Committed> {
    read_committed_as(exp, scale, dir, Reading::Verify)
}

/// How strictly [`read_committed_as`] reads: `verify` demands that the description and the
/// claims are the current code's; `rejudge` only that the runs are, since it rewrites both.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Reading {
    Verify,
    Rejudge,
}

fn read_committed_as(exp: &dyn Experiment, scale: Scale, dir: &Path, reading: Reading) -> Result<Committed> {
    let name = exp.name();
    let claims_path = dir.join(format!("{name}.claims.json"));
    let csv_path = dir.join(format!("{name}.csv"));
    let stale = |path: &Path, message: String| mismatch(path, name, scale, message);
    let file = ClaimsFile::read(&claims_path)?;
    if file.scale != scale || file.seeds.is_some() {
        return Err(stale(
            &claims_path,
            format!(
                "made at scale {}{}, not at scale {} with its default replicates",
                file.scale.name(),
                file.seeds.map_or(String::new(), |k| format!(" with --seeds {k}")),
                scale.name()
            ),
        ));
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
    let mut plan = exp.plan(scale, None);
    loop {
        let more = exp.more_runs(scale, None, &plan, &table.first_runs(plan.len()));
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
        .find(|&i| file.runs[i].config_sha256 != crate::run::sha256_hex(plan[i].canonical_json().as_bytes()))
    {
        return Err(stale(
            &claims_path,
            format!(
                "run {i} has another config than the current code's run {i} of {name} (seed {})",
                plan[i].seed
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
    if reading == Reading::Verify && exp.judge(&table, &csv_path)? != file.claims {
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

/// Re-judges experiments' committed claims from their committed tables in `dir` under the
/// current rules, without simulating: each claims file is rewritten with the current
/// caption, scale note and claims, its runs unchanged, and a plot drawn from the table
/// alone is drawn again. Refuses (changing nothing) when a committed file's runs or table
/// are not what the current code asks for — that takes `figure`. Returns the new files.
pub fn rejudge_committed(experiments: &[&dyn Experiment], scale: Scale, dir: &Path) -> Result<Vec<ClaimsFile>> {
    let committed: Vec<Committed> = experiments
        .iter()
        .map(|e| read_committed_as(*e, scale, dir, Reading::Rejudge))
        .collect::<Result<_>>()?;
    let mut files = Vec::new();
    for (exp, c) in experiments.iter().zip(committed) {
        let file = ClaimsFile {
            caption: exp.caption().into(),
            scale_note: exp.note(scale),
            claims: exp.judge(&c.table, &c.csv_path)?,
            ..c.file
        };
        write_atomic(
            &c.claims_path,
            serde_json::to_string_pretty(&file).expect("serialisable").as_bytes(),
        )?;
        if exp.draws_from_table_alone() {
            exp.plot(&[], &c.table, dir)?;
        }
        files.push(file);
    }
    Ok(files)
}

/// How much of a committed figure [`verify_committed`] re-simulates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resimulate {
    /// Every experiment's spot-check runs.
    SpotChecks,
    /// None: only what can be checked without simulating (the plan, the rows' identity
    /// columns, the claims from the table) — for the checks' 1024-cell runs in CI, whose
    /// spot checks take minutes each (`cellsort verify --scale larger` runs them).
    Nothing,
}

/// Judges experiments from their committed files in `dir` (made at `scale`) and proves
/// that those files come from the current code: [`read_committed`]'s checks, then (with
/// [`Resimulate::SpotChecks`]) every experiment's spot-check runs are simulated afresh
/// (in a temporary cache, all at once, on `jobs` threads) and must give the committed
/// table rows and final state bit for bit. Returns the committed claims files and the
/// number of runs re-simulated.
pub fn verify_committed(
    experiments: &[&dyn Experiment],
    scale: Scale,
    dir: &Path,
    jobs: usize,
    progress: bool,
    resimulate: Resimulate,
) -> Result<(Vec<ClaimsFile>, usize)> {
    let committed: Vec<Committed> = experiments
        .iter()
        .map(|e| read_committed(*e, scale, dir))
        .collect::<Result<_>>()?;
    if resimulate == Resimulate::Nothing {
        return Ok((committed.into_iter().map(|c| c.file).collect(), 0));
    }
    let checks: Vec<(usize, usize)> = experiments
        .iter()
        .enumerate()
        .flat_map(|(k, e)| {
            e.spot_checks(scale, &committed[k].plan)
                .into_iter()
                .map(move |i| (k, i))
        })
        .collect();
    let configs: Vec<RunConfig> = checks.iter().map(|&(k, i)| committed[k].plan[i].clone()).collect();
    // Removed when dropped.
    let scratch = tempfile::Builder::new()
        .prefix("cellsort-verify-")
        .tempdir()
        .map_err(|e| Error::io(std::env::temp_dir(), e))?;
    let fresh = Cache::new(scratch.path()).ensure(&configs, jobs, progress)?;
    for (&(k, i), run) in checks.iter().zip(&fresh) {
        let c = &committed[k];
        let name = experiments[k].name();
        let stale = |path: &Path, message: String| mismatch(path, name, scale, message);
        let what = format!(
            "run {i} of {name} (ζe = {}, ζc = {}, seed {})",
            run.config().zeta_extensile,
            run.config().zeta_contractile,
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
        let rows = experiments[k].rows(scale, &c.plan, i, run)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A toy scan: one run of a tiny tissue, then, stage by stage, one more (its seed
    /// the last row's plus one) until there are three.
    struct Scan;

    #[derive(Serialize, Deserialize)]
    struct SeedRow {
        seed: u64,
    }

    fn tiny(seed: u64) -> RunConfig {
        RunConfig {
            lattice: [4, 4],
            t_end: 1.0,
            sample_every: 0.5,
            seed,
            ..RunConfig::default()
        }
    }

    impl Experiment for Scan {
        fn name(&self) -> &'static str {
            "test-scan"
        }
        fn caption(&self) -> &'static str {
            "a toy scan"
        }
        fn scale_note(&self, _: Scale) -> String {
            "three tiny runs, one per stage".into()
        }
        fn runs(&self, _: Scale, _: Option<usize>) -> Vec<RunConfig> {
            vec![tiny(1)]
        }
        fn rows(&self, _: Scale, _: &[RunConfig], _: usize, run: &RunData) -> Result<Table> {
            Ok(Table::of(&[SeedRow {
                seed: run.config().seed,
            }]))
        }
        fn plot(&self, _: &[RunData], _: &Table, _: &Path) -> Result<()> {
            Ok(())
        }
        fn judge(&self, _: &Table, _: &Path) -> Result<Vec<Claim>> {
            Ok(vec![])
        }
        fn more_runs(&self, _: Scale, _: Option<usize>, plan: &[RunConfig], table: &Table) -> Vec<RunConfig> {
            let rows: Vec<SeedRow> = table.records(Path::new("(scan)")).unwrap();
            match rows.last() {
                Some(last) if rows.len() == plan.len() && plan.len() < 3 => vec![tiny(last.seed + 1)],
                _ => Vec::new(),
            }
        }
    }

    #[test]
    fn list_costs_a_plan_as_its_cell_steps_at_the_stated_rate() {
        // Fig. 1(d) reduced: 150 runs of 256 cells, 3×10⁴ / 0.01 = 3×10⁶ steps each.
        let hours = 150.0 * 256.0 * 3e6 * LIST_NS_PER_CELL_STEP * 1e-9 / 3600.0;
        let fig1d = find("fig1d").unwrap();
        assert_eq!(
            plan_cost(&[fig1d], Scale::Reduced),
            format!("150 runs, {hours:.2} CPU-h")
        );
        assert!(list().contains(&format!("[150 runs, {hours:.2} CPU-h]")));
    }

    /// A spot check that finds no run re-simulates nothing of its experiment's table.
    #[test]
    fn every_experiment_names_spot_checks_within_its_plan() {
        for s in Scale::ALL {
            // At the check scale, every declared check (made or not).
            for e in registry().into_iter().filter(|e| declares(*e, s)) {
                let plan = e.runs(s, None);
                let checks = e.spot_checks(s, &plan);
                assert!(!checks.is_empty(), "{} at {s:?}: no spot check", e.name());
                assert!(
                    checks.iter().all(|&i| i < plan.len()),
                    "{} at {s:?}: {checks:?}",
                    e.name()
                );
            }
        }
    }

    /// A check draws seeds of its own: no run of the `larger` plan has the seed of any
    /// run at another scale (so none shares a tissue or, at the same size, a trajectory).
    #[test]
    fn the_larger_check_shares_no_seed_with_the_other_scales() {
        let seeds = |s: Scale| -> std::collections::HashSet<u64> {
            registry()
                .into_iter()
                .filter(|e| declares(*e, s))
                .flat_map(|e| e.runs(s, None))
                .map(|c| c.seed)
                .collect()
        };
        let larger = seeds(Scale::Larger);
        assert!(larger.len() >= 20, "{} seeds", larger.len());
        for s in [Scale::Smoke, Scale::Reduced, Scale::Full] {
            assert!(larger.is_disjoint(&seeds(s)), "{s:?}");
        }
        for e in registry().into_iter().filter(|e| declares(*e, Scale::Larger)) {
            for c in e.runs(Scale::Larger, None) {
                assert_eq!(c.lattice, [32, 32], "{}", e.name());
            }
        }
    }

    /// Whether `e` declares runs at `s`: every experiment at every scale but `larger`,
    /// where those whose check is made or declared.
    fn declares(e: &dyn Experiment, s: Scale) -> bool {
        s != Scale::Larger || !matches!(e.check(), Check::None(_))
    }

    #[test]
    fn compared_points_group_by_name_and_leave_out_single_runs() {
        let c = Compared::of("v", [("a".into(), 1.0), ("b".into(), 5.0), ("a".into(), 3.0)]);
        assert_eq!(c.points.len(), 1);
        assert_eq!((c.points[0].0.as_str(), c.points[0].1.values.clone()), ("a", vec![1.0, 3.0]));
    }

    /// The harness leaves out a check not made, and says why (or, declared, what it costs).
    #[test]
    fn a_check_not_made_asks_for_no_runs_and_its_note_says_why() {
        for e in registry() {
            let (plan, note) = (e.plan(Scale::Larger, None), e.note(Scale::Larger));
            match e.check() {
                Check::Made => {
                    assert!(!plan.is_empty(), "{}", e.name());
                    assert_eq!(note, e.scale_note(Scale::Larger));
                }
                Check::Declared => {
                    assert!(plan.is_empty(), "{}", e.name());
                    let runs = e.runs(Scale::Larger, None).len();
                    assert!(runs > 0, "{}", e.name());
                    assert!(note.contains(&format!("not run yet: {runs} runs, ")), "{note}");
                }
                Check::None(why) => {
                    assert!(plan.is_empty(), "{}", e.name());
                    assert_eq!(note, format!("no check: {why}"));
                }
            }
        }
    }

    #[test]
    fn a_scan_grows_stage_by_stage_and_verify_replays_it_from_the_committed_table() {
        let root = std::env::temp_dir().join(format!("cellsort-scan-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let opts = FigureOptions {
            scale: Scale::Smoke,
            seeds: None,
            jobs: 2,
            out: root.join("figures"),
            cache: root.join("cache"),
            progress: false,
            checkpoint_every: None,
            local: false,
        };
        let files = make_figures(&[&Scan], &opts).unwrap();
        assert_eq!(files[0].runs.len(), 3);
        let (_, rerun) = verify_committed(&[&Scan], Scale::Smoke, &opts.out, 2, false, Resimulate::SpotChecks).unwrap();
        assert_eq!(rerun, 2, "the default spot checks: the middle and the last run");
        // A committed table that stops after the second stage asks for a third run the
        // claims file lists, but whose rows are not there.
        let csv = opts.out.join("test-scan.csv");
        let text = std::fs::read_to_string(&csv).unwrap();
        let kept: Vec<&str> = text.lines().filter(|l| !l.starts_with("2,")).collect();
        std::fs::write(&csv, kept.join("\n") + "\n").unwrap();
        let e = verify_committed(&[&Scan], Scale::Smoke, &opts.out, 2, false, Resimulate::SpotChecks)
            .unwrap_err()
            .to_string();
        assert!(e.contains("rows of 2 runs, not of each of the 3"), "{e}");
        std::fs::remove_dir_all(&root).unwrap();
    }

    fn part(scope: &str, verdict: Verdict) -> ClaimPart {
        ClaimPart {
            scope: scope.into(),
            verdict,
            numbers: format!("numbers of {scope}"),
        }
    }

    #[test]
    fn a_claim_passes_only_if_every_part_does_and_says_where_it_fails() {
        let c = Claim::from_parts(
            "2",
            "s",
            "r".into(),
            vec![part("ζe = 0.1", Verdict::Pass), part("ζe = 0.8", Verdict::Fail)],
        );
        assert_eq!(c.verdict, Verdict::Fail);
        assert_eq!(c.numbers, "holds for ζe = 0.1; fails at ζe = 0.8: numbers of ζe = 0.8");
        let c = Claim::from_parts("2", "s", "r".into(), vec![part("ζe = 0.1", Verdict::Pass)]);
        assert_eq!(c.verdict, Verdict::Pass);
        // Nothing judged is not a pass.
        let c = Claim::from_parts("2", "s", "r".into(), vec![]);
        assert_eq!(c.verdict, Verdict::Undecided);
        assert!(c.numbers.contains("nothing to judge"));
        // An undecided part leaves the claim undecided, a failing one fails it.
        let c = Claim::from_parts(
            "2",
            "s",
            "r".into(),
            vec![part("ζe = 0.1", Verdict::Pass), part("ζe = 0.2", Verdict::Undecided)],
        );
        assert_eq!(c.verdict, Verdict::Undecided);
        assert_eq!(
            c.numbers,
            "holds for ζe = 0.1; undecided at ζe = 0.2: numbers of ζe = 0.2"
        );
        let c = Claim::from_parts(
            "2",
            "s",
            "r".into(),
            vec![part("ζe = 0.8", Verdict::Fail), part("ζe = 0.2", Verdict::Undecided)],
        );
        assert_eq!(c.verdict, Verdict::Fail);
    }
}
