//! Experiments: one per panel of the paper, by name (SPEC §3). An experiment module only
//! *describes*: the runs (initial condition, parameters per scale), how the recorded
//! data become its plot and table, and which claims (SPEC §4) it checks. Running and
//! caching is `jobs`; drawing is `plot`; physics is the simulator's.
//!
//! **Invariant:** an experiment module never computes forces or steps a tissue.

mod claim;
mod cluster;
mod committed;
mod curves;
mod fig1;
mod fig1_map;
mod fig1_scale;
mod fig2;
mod fig3;
mod harness;
mod movie_s1;
mod paper;
mod paper_numbers;
mod paper_runs;
mod present;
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
use crate::jobs::RunData;
use crate::run::RunConfig;
pub use claim::{Claim, ClaimPart, ClaimsFile, RunRef, Verdict};
pub use committed::{rejudge_committed, verify_committed, Redraw, Resimulate};
pub use harness::{distinct_configs, distinct_runs, make_figures, plan_command, FigureOptions};
pub use present::{claims_table, list, parse_verdict_snapshot, plan_cost, run_cost, verdict_lines, verdict_snapshot};
pub use report::{checks_page, claims_document, review_page, with_experiments_table};
use serde::{Deserialize, Serialize};
use std::path::Path;
use table::Rows as _;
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
    /// A check of the reduced scale's time (`figures/checks/longer/`), where time matters:
    /// the reduced tissue to twice the reduced t_end, with replicates of its own seeds,
    /// judged by the same rules and set beside the reduced verdicts.
    Longer,
}

impl Scale {
    pub const ALL: [Scale; 5] = [Scale::Smoke, Scale::Reduced, Scale::Full, Scale::Larger, Scale::Longer];

    /// Where a check of the reduced scale (`larger`, `longer`) keeps its committed files,
    /// under `figures/`; None for the other scales.
    pub const fn check_dir(self) -> Option<&'static str> {
        match self {
            Scale::Larger => Some("checks"),
            Scale::Longer => Some("checks/longer"),
            Scale::Smoke | Scale::Reduced | Scale::Full => None,
        }
    }

    /// Whether it is a check of the reduced scale (`larger`, `longer`).
    pub fn is_check(self) -> bool {
        self.check_dir().is_some()
    }

    pub fn name(self) -> &'static str {
        match self {
            Scale::Smoke => "smoke",
            Scale::Reduced => "reduced",
            Scale::Full => "full",
            Scale::Larger => "larger",
            Scale::Longer => "longer",
        }
    }
}

/// One run of an experiment's plan: its config, where it sits in the experiment's own
/// declaration (which series — a curve, an arm, a named run — and which point of it),
/// and which replicate of its point it is (0, 1, … in the experiment's own count), all
/// given where the run is declared so that nothing downstream has to recover them from
/// the config or the seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Planned {
    pub config: RunConfig,
    /// The experiment's index of the series the run belongs to (0 where it declares one).
    pub series: usize,
    /// The index of the run's point within its series (0 where the module needs none).
    pub point: usize,
    pub replicate: usize,
}

impl Planned {
    /// Replicate `replicate` of a run, in series 0 at point 0 (see [`Planned::at`]).
    pub fn new(config: RunConfig, replicate: usize) -> Planned {
        Planned {
            config,
            series: 0,
            point: 0,
            replicate,
        }
    }

    /// The same run, declared as point `point` of series `series`.
    pub fn at(self, series: usize, point: usize) -> Planned {
        Planned { series, point, ..self }
    }

    /// Replicates 0, 1, …, `n` − 1 of a point, replicate r's run `config(r)`.
    pub fn replicates(n: usize, config: impl Fn(usize) -> RunConfig) -> impl Iterator<Item = Planned> {
        (0..n).map(move |r| Planned::new(config(r), r))
    }
}

/// The spot check that [`Experiment::spot_checks`] names by its config: the first run of
/// `plan` that is `probe` (none if the plan does not hold it).
pub(super) fn spot_of(plan: &[Planned], probe: &RunConfig) -> Vec<usize> {
    spot_where(plan, |c| c == probe)
}

/// The first run of `plan` that `at` picks, as a spot check (none if it picks none).
pub(super) fn spot_where(plan: &[Planned], at: impl Fn(&RunConfig) -> bool) -> Vec<usize> {
    snapshot::first_where(plan, at).into_iter().collect()
}

/// The configs of a plan, in its order.
pub fn configs(plan: &[Planned]) -> Vec<RunConfig> {
    plan.iter().map(|p| p.config.clone()).collect()
}

/// A figure panel of the paper as a named, runnable description: its runs per scale and
/// its checks. What it derives from the runs is its [`Figure`] impl.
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
    fn runs(&self, scale: Scale, seeds: Option<usize>) -> Vec<Planned>;
    /// Whether its check of the reduced scale (`Scale::Larger`) is made: by default it is,
    /// with the runs `runs` gives there.
    fn check(&self) -> Check {
        Check::Made
    }
    /// Whether its check of the reduced scale's time (`Scale::Longer`) is made: by default
    /// it is declared (what `runs` gives there) but not made, and an experiment without a
    /// larger check has no longer one either, for the same reason.
    fn longer(&self) -> Check {
        match self.check() {
            Check::None(why) => Check::None(why),
            Check::Made | Check::Declared => Check::Declared,
        }
    }
    /// Whether its check at a check scale is made ([`Experiment::check`],
    /// [`Experiment::longer`]); None at the other scales.
    fn check_at(&self, scale: Scale) -> Option<Check> {
        match scale {
            Scale::Larger => Some(self.check()),
            Scale::Longer => Some(self.longer()),
            Scale::Smoke | Scale::Reduced | Scale::Full => None,
        }
    }
    /// The runs the harness makes at a scale: `runs`, but none at a check scale for a
    /// check that is not made ([`Experiment::check_at`]).
    fn plan(&self, scale: Scale, seeds: Option<usize>) -> Vec<Planned> {
        match self.check_at(scale) {
            Some(Check::Declared | Check::None(_)) => Vec::new(),
            _ => self.runs(scale, seeds),
        }
    }
    /// The scale note the harness shows: `scale_note`, but at a check scale for a check
    /// that is not made, why not (and for a declared one, also its runs and their
    /// estimated cost).
    fn note(&self, scale: Scale) -> String {
        match self.check_at(scale) {
            Some(Check::None(why)) => format!("no check: {why}"),
            Some(Check::Declared) => format!(
                "{} — declared, not run yet: {}",
                self.scale_note(scale),
                run_cost(&configs(&self.runs(scale, None)))
            ),
            _ => self.scale_note(scale),
        }
    }
    /// Whether it is a scan (it has `more_runs`): what is known of its runs before they
    /// run is its first stage only.
    fn scans(&self) -> bool {
        false
    }
    /// The runs (indices into `plan`) whose files `plot` reads — by default every run;
    /// none for a plot drawn from the table alone — so that `rejudge` can draw a plot
    /// again from those runs only (`--redraw`), or from nothing. `plot` is given them in
    /// plan order, each once.
    fn drawn(&self, plan: &[Planned]) -> Vec<usize> {
        (0..plan.len()).collect()
    }
    /// The runs (indices into `plan`) that `verify` simulates afresh to show that a
    /// committed table comes from the current code: by default the middle one and the
    /// last (in a sweep the first is usually a passive point, which tests little).
    fn spot_checks(&self, _scale: Scale, plan: &[Planned]) -> Vec<usize> {
        let mut v = vec![plan.len() / 2, plan.len().saturating_sub(1)];
        v.dedup();
        v.retain(|&i| i < plan.len());
        v
    }
}

/// What an experiment derives from its runs, typed: its rows (a run's alone), and from all
/// its rows its plot, its claims and the points they compare. The harness writes the rows
/// as the experiment's table (`NAME.csv`) and reads them back from it
/// ([`table::Rows`]), so that every claim can be judged from the committed table alone.
pub trait Figure: Experiment {
    /// Its rows: `Vec` of one record type, or (rows of several kinds) a struct of them
    /// laid out in one table.
    type Rows: table::Rows;
    /// The rows of run `index` of `plan` (what `runs` gave), from that finished run alone.
    fn rows(&self, scale: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Self::Rows>;
    /// Draws the figure into `svg` (`NAME.svg` in the output directory; a figure with a
    /// movie writes it beside, as `NAME.gif`) from all its rows and the finished runs
    /// [`Experiment::drawn`] names (in plan order).
    fn plot(&self, runs: &[RunData], rows: &Self::Rows, svg: &Path) -> Result<()>;
    /// The claims, judged from the rows alone (`source`, the table they come from, names it
    /// in messages and locates tables beside it).
    fn judge(&self, rows: &Self::Rows, source: &Path) -> Result<Vec<Claim>>;
    /// The value its claims compare between points, each point with its replicates (e.g.
    /// SI at t_end per (ζe, ζc)): what the checks page compares between the reduced scale
    /// and its check (whether a pair of points ordered at one is reversed at the other).
    /// None by default: a figure of one point, or none to compare.
    fn compared(&self, _rows: &Self::Rows) -> Option<Compared> {
        None
    }
    /// For a scan, whose runs depend on what earlier ones found: the runs to add to
    /// `plan` (what `runs` gave, plus what earlier calls added) now that its runs have
    /// given `rows` (in plan order). Asked again after each addition until it adds none; by
    /// default it adds none. It reads the rows alone, so that `verify` can replay the plan
    /// from a committed table. (`slurm` and `status` know a scan's first stage only, the
    /// runs `runs` gives.)
    fn more_runs(&self, _scale: Scale, _seeds: Option<usize>, _plan: &[Planned], _rows: &Self::Rows) -> Vec<Planned> {
        Vec::new()
    }
}

/// An experiment as the harness sees it, through its table: a [`Figure`]'s methods with
/// its rows written to and read from a [`Table`]. Every `Figure` is one.
pub trait Tabled: Experiment {
    /// [`Figure::rows`] as a table (without the `run` column).
    fn rows_table(&self, scale: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Table>;
    /// [`Figure::plot`] from the table, into `NAME.svg` in `out`.
    fn plot_table(&self, runs: &[RunData], table: &Table, out: &Path) -> Result<()>;
    /// [`Figure::judge`] from the table (`source` names it).
    fn judge_table(&self, table: &Table, source: &Path) -> Result<Vec<Claim>>;
    /// [`Figure::compared`] from the table (`source` names it).
    fn compared_table(&self, table: &Table, source: &Path) -> Result<Option<Compared>>;
    /// [`Figure::more_runs`] from the table of the runs so far. A table that does not read
    /// as its rows asks for no more (the plan it then gives does not verify).
    fn more_runs_table(&self, scale: Scale, seeds: Option<usize>, plan: &[Planned], table: &Table) -> Vec<Planned>;
}

impl<F: Figure> Tabled for F {
    fn rows_table(&self, scale: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Table> {
        Ok(self.rows(scale, plan, index, run)?.to_table())
    }
    fn plot_table(&self, runs: &[RunData], table: &Table, out: &Path) -> Result<()> {
        let file = |extension: &str| out.join(format!("{}.{extension}", self.name()));
        self.plot(runs, &F::Rows::from_table(table, &file("csv"))?, &file("svg"))
    }
    fn judge_table(&self, table: &Table, source: &Path) -> Result<Vec<Claim>> {
        self.judge(&F::Rows::from_table(table, source)?, source)
    }
    fn compared_table(&self, table: &Table, source: &Path) -> Result<Option<Compared>> {
        Ok(self.compared(&F::Rows::from_table(table, source)?))
    }
    fn more_runs_table(&self, scale: Scale, seeds: Option<usize>, plan: &[Planned], table: &Table) -> Vec<Planned> {
        match F::Rows::from_table(table, Path::new("(scan)")) {
            Ok(rows) => self.more_runs(scale, seeds, plan, &rows),
            Err(_) => Vec::new(),
        }
    }
}

/// The points an experiment's claims compare, by name, each with its replicates' values
/// of `what` ([`Figure::compared`]). Points of one run are left out: a single run has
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
                None => points.push((
                    name,
                    stats::Point {
                        x: 0.0,
                        values: vec![v],
                    },
                )),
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
pub fn registry() -> Vec<&'static dyn Tabled> {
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
pub fn find(name: &str) -> Result<&'static dyn Tabled> {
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
            format!(
                "unknown experiment `{}`{near}; known: {}, all",
                shortened(name),
                known.join(", ")
            ),
        )
    })
}

/// A name as an error message quotes it: at most 40 characters, then "…".
fn shortened(name: &str) -> String {
    match name.char_indices().nth(40) {
        Some((end, _)) => format!("{}…", &name[..end]),
        None => name.to_string(),
    }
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
        fn runs(&self, _: Scale, _: Option<usize>) -> Vec<Planned> {
            vec![Planned::new(tiny(1), 0)]
        }
        fn scans(&self) -> bool {
            true
        }
    }

    impl table::Record for SeedRow {}

    impl Figure for Scan {
        type Rows = Vec<SeedRow>;
        fn rows(&self, _: Scale, _: &[Planned], _: usize, run: &RunData) -> Result<Self::Rows> {
            Ok(vec![SeedRow {
                seed: run.config().seed,
            }])
        }
        fn plot(&self, _: &[RunData], _: &Self::Rows, _: &Path) -> Result<()> {
            Ok(())
        }
        fn judge(&self, _: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
            Ok(vec![])
        }
        fn more_runs(&self, _: Scale, _: Option<usize>, plan: &[Planned], rows: &Self::Rows) -> Vec<Planned> {
            match rows.last() {
                Some(last) if rows.len() == plan.len() && plan.len() < 3 => vec![Planned::new(tiny(last.seed + 1), 0)],
                _ => Vec::new(),
            }
        }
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

    /// A check draws seeds of its own: no run of the `larger` or the `longer` plan has the
    /// seed of any run at another scale (so none shares a tissue or, at the same size, a
    /// trajectory).
    #[test]
    fn the_checks_share_no_seed_with_the_other_scales() {
        let seeds = |s: Scale| -> std::collections::HashSet<u64> {
            registry()
                .into_iter()
                .filter(|e| declares(*e, s))
                .flat_map(|e| e.runs(s, None))
                .map(|p| p.config.seed)
                .collect()
        };
        let (larger, longer) = (seeds(Scale::Larger), seeds(Scale::Longer));
        assert!(
            larger.len() >= 20 && longer.len() >= 20,
            "{} and {} seeds",
            larger.len(),
            longer.len()
        );
        assert!(larger.is_disjoint(&longer));
        for s in [Scale::Smoke, Scale::Reduced, Scale::Full] {
            assert!(larger.is_disjoint(&seeds(s)), "larger, {s:?}");
            assert!(longer.is_disjoint(&seeds(s)), "longer, {s:?}");
        }
        for e in registry().into_iter().filter(|e| declares(*e, Scale::Larger)) {
            for p in e.runs(Scale::Larger, None) {
                assert_eq!(p.config.lattice, [32, 32], "{}", e.name());
            }
        }
        // The reduced tissue, to twice the reduced t_end.
        for e in registry().into_iter().filter(|e| declares(*e, Scale::Longer)) {
            let reduced = configs(&e.runs(Scale::Reduced, None));
            for p in e.runs(Scale::Longer, None) {
                let c = p.config;
                assert!(
                    reduced
                        .iter()
                        .any(|r| r.lattice == c.lattice && 2.0 * r.t_end == c.t_end),
                    "{}: {:?} to {}",
                    e.name(),
                    c.lattice,
                    c.t_end
                );
            }
        }
    }

    /// Whether `e` declares runs at `s`: every experiment at every scale but the checks,
    /// where those whose check there is made or declared.
    fn declares(e: &dyn Tabled, s: Scale) -> bool {
        !matches!(e.check_at(s), Some(Check::None(_)))
    }

    #[test]
    fn compared_points_group_by_name_and_leave_out_single_runs() {
        let c = Compared::of("v", [("a".into(), 1.0), ("b".into(), 5.0), ("a".into(), 3.0)]);
        assert_eq!(c.points.len(), 1);
        assert_eq!(
            (c.points[0].0.as_str(), c.points[0].1.values.clone()),
            ("a", vec![1.0, 3.0])
        );
    }

    /// The harness leaves out a check not made, and says why (or, declared, what it costs).
    #[test]
    fn a_check_not_made_asks_for_no_runs_and_its_note_says_why() {
        for e in registry() {
            for scale in [Scale::Larger, Scale::Longer] {
                let (plan, note) = (e.plan(scale, None), e.note(scale));
                match e.check_at(scale).expect("a check scale") {
                    Check::Made => {
                        assert!(!plan.is_empty(), "{}", e.name());
                        assert_eq!(note, e.scale_note(scale));
                    }
                    Check::Declared => {
                        assert!(plan.is_empty(), "{}", e.name());
                        let runs = e.runs(scale, None).len();
                        assert!(runs > 0, "{}", e.name());
                        assert!(note.contains(&format!("not run yet: {runs} runs, ")), "{note}");
                    }
                    Check::None(why) => {
                        assert!(plan.is_empty(), "{}", e.name());
                        assert_eq!(note, format!("no check: {why}"));
                    }
                }
            }
            for scale in [Scale::Smoke, Scale::Reduced, Scale::Full] {
                assert_eq!(e.check_at(scale), None);
                assert_eq!(e.plan(scale, None), e.runs(scale, None), "{}", e.name());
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
        let verify = || {
            verify_committed(
                &[&Scan],
                Scale::Smoke,
                None,
                &opts.out,
                2,
                false,
                Resimulate::SpotChecks,
            )
        };
        let (_, rerun) = verify().unwrap();
        assert_eq!(rerun, 2, "the default spot checks: the middle and the last run");
        // A committed table that stops after the second stage asks for a third run the
        // claims file lists, but whose rows are not there.
        let csv = opts.out.join("test-scan.csv");
        let text = std::fs::read_to_string(&csv).unwrap();
        let kept: Vec<&str> = text.lines().filter(|l| !l.starts_with("2,")).collect();
        std::fs::write(&csv, kept.join("\n") + "\n").unwrap();
        let e = verify().unwrap_err().to_string();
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
