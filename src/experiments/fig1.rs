//! Reproduces Fig. 1: a random 50:50 mixture of extensile (ζe) and contractile (ζc)
//! cells sorts. (a) initial condition, (b) the same run at t_end, (c) its SI(t);
//! (d) SI at t_end vs ζc, one curve per ζe; (e) SI at t_end vs ζe, one curve per ζc.
//!
//! Runs: one (ζe, ζc) grid of random mixtures (SPEC §3 gives the grid) with independent
//! replicates at every point (seeds from `sweep::replicate_seed`, family `fig1`: distinct
//! seeds, distinct starting tissues). Panels a–b are replicate 0 of the (0.1, −0.4)
//! point; panel c shows that run over more replicates of its point (the first of them
//! the grid's): all five panels share one set of runs.
//!
//! Scales (every scale-dependent number is in `Fig1Scale` below):
//! - full: 32 × 32 cells, t_end = 6×10⁵ (the paper's sizes and times), with the reduced
//!   scale's replicates (the paper does not state its count for this panel);
//! - reduced: 16 × 16 cells, t_end = 3×10⁴, 5 replicates per point (10 for fig1c);
//! - smoke: 6 × 6 cells, t_end = 50, a 2 × 2 grid: plumbing only.
//!
//! Why the reduced scale judges what longer runs would (measured by the scale study,
//! `fig1_scale`, on 3 independent replicates of every grid point run to 5×10⁴ and read at
//! 1, 2, 3, 4 and 5×10⁴): of the 324 pairs of points significantly ordered at 5×10⁴, none
//! is significantly reversed at any time from 2×10⁴ on, and the pairs not yet
//! significantly ordered fall from 84 (10⁴) and 43 (2×10⁴) to 15 (3×10⁴) and 10 (4×10⁴);
//! Kendall τ of the point means against 5×10⁴ is 0.78, 0.90, 0.93, 0.99. So t_end = 3×10⁴
//! ranks where the points end rather than how fast they get there (at 2×10⁴ the strongly
//! contractile, strongly extensile points still lag: SI at (0.4, −0.8) is 0.72 at 2×10⁴
//! and 0.81 at 5×10⁴). Every claim verdict, curve by curve, is the same at the reduced
//! scale as in the longer runs at every time from 2×10⁴ to 5×10⁴ (docs/SCALES.md; the review page's fig1-scale section).
//! Why 16 × 16 cells: the study's larger arm (32 × 32, the paper's tissue, to the reduced
//! t_end, 3 replicates at the 10 points of the ζe = 0.8 and ζc = −0.8 curves) gives the
//! same verdicts on those curves (claim 2 fails at ζe = 0.8, trend −0.019 per step;
//! claim 3's peak at ζe = 0.2) and the same ranking (τ = 0.96; none of the 38 pairs the
//! reduced scale orders significantly reversed or unresolved).
//!
//! Why 5 replicates: SI at t_end varies from seed to seed by about 0.025 (pooled standard
//! deviation over the active grid points, 3 replicates each, at every horizon); the
//! differences claim 2 is about — one step of |ζc| along a rising curve — are 0.03–0.1,
//! and with 5 replicates the standard error of such a difference is 0.025·√(2/5) ≈ 0.016,
//! so a rise of one step is resolved at 2–6 standard errors while the whole-curve trend
//! (all 25 runs of a curve) is resolved far better. Claim 1 is judged on one point and
//! gets 10: SI(0) of a random 256-cell mixture varies by about 0.025, and "≈ 0.5" (±0.05)
//! needs the 95 % interval of its mean (±0.018 at n = 10, ±0.031 at n = 5) well inside.
//!
//! "SI at t_end" of a run is its mean SI over the final fifth of the run; a point's value
//! is the mean of that over its replicates, its uncertainty their standard error. Claim
//! rules (`stats` gives the tests):
//! - claim 1 (fig1c): over the replicates of (0.1, −0.4), SI(0) is ≈ 0.5 (95 % interval
//!   within 0.5 ± 0.05) and SI at t_end is well above it (95 % interval above 0.65: at
//!   least 30 % of the way to full separation);
//! - claim 2 (fig1d): for every ζe > 0, SI is non-decreasing in |ζc|, the paper's "better
//!   (or equal)" (`stats::non_decreasing`): FAIL on evidence of a decrease (the whole-curve
//!   trend significantly negative, or a step to the next larger |ζc| significantly lower),
//!   PASS when the trend's interval excludes a decline of [`SI_DECLINE_THAT_MATTERS`] per
//!   step and no step is reversed, UNDECIDED otherwise. (Until December 2026 the rule was
//!   "rises", which failed flat curves the paper's words allow.)
//! - claim 3 (fig1e): on every curve with ζc < 0, SI vs ζe has an interior maximum
//!   (`stats::interior_maximum`, each curve its own part: PASS on a significant interior
//!   peak, FAIL when the maximum is significantly at an end, UNDECIDED otherwise; until
//!   December 2026 only the strongest ζc was judged); and at ζe = 0 there is no sorting: for every
//!   ζc, SI does not rise from each run's own random start (95 % interval of
//!   SI_end − SI(0) within ±0.05; a paired measure, so the seed-to-seed spread of the
//!   random start, ≈ 0.025, does not blur it).

use super::curves::mean_and_error;
use super::paper::{ClaimText, Quote};
use super::scales::{why, PerScale, RunScale, LARGER_REPLICATES, NO_CLAIM};
use super::snapshot::{cell_rows, tissue_of, CellRow};
use super::stats::{at_least, final_window, interior_maximum, non_decreasing, within, Point};
use super::sweep::{compared_si, curve, distinct, mixture_rows, MixtureRow, MixtureSweep, FINAL_WINDOW};
use super::table::Record;
use super::{spot_of, Check, Claim, ClaimPart, Compared, Experiment, Figure, Planned, Scale, Table, Tabled};
use crate::error::Result;
use crate::jobs::RunData;
use crate::measure::segregation_index;
use crate::plot::{line_plot, tissue_snapshot, Legend, LinePlot, Series};
use crate::run::RunConfig;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Everything that differs between scales.
#[derive(Clone, Copy)]
pub(super) struct Fig1Scale {
    pub run: RunScale,
    /// Replicates of the showcase point for fig1c (its first `run.replicates` are the grid's).
    pub showcase_replicates: usize,
    pub zeta_extensile: &'static [f64],
    pub zeta_contractile: &'static [f64],
}

pub(super) const PAPER_ZETA_E: &[f64] = &[0.0, 0.05, 0.1, 0.2, 0.4, 0.8];
pub(super) const PAPER_ZETA_C: &[f64] = &[0.0, -0.1, -0.2, -0.4, -0.8];

/// The reduced scale's time and replicates (the scale study, `fig1_scale`, measures why).
pub(super) const REDUCED_T_END: f64 = 3e4;
pub(super) const REDUCED_REPLICATES: usize = 5;
/// Claim 1 is judged on one point, so it affords more replicates: SI(0) of a random
/// 256-cell mixture varies by about 0.025 from seed to seed, and with 10 replicates the
/// 95 % interval of its mean is about ±0.018 wide, well inside "≈ 0.5" (±0.05).
pub(super) const SHOWCASE_REPLICATES: usize = 10;

const REDUCED: RunScale = RunScale {
    lattice: [16, 16],
    t_end: REDUCED_T_END,
    sample_every: 250.0,
    replicates: REDUCED_REPLICATES,
    first_replicate: 0,
};

const SCALES: PerScale<Fig1Scale> = PerScale {
    smoke: Fig1Scale {
        run: RunScale {
            lattice: [6, 6],
            t_end: 50.0,
            sample_every: 10.0,
            replicates: 3,
            first_replicate: 0,
        },
        showcase_replicates: 3,
        zeta_extensile: &[0.0, 0.1],
        zeta_contractile: &[0.0, -0.4],
    },
    reduced: Fig1Scale {
        run: REDUCED,
        showcase_replicates: SHOWCASE_REPLICATES,
        zeta_extensile: PAPER_ZETA_E,
        zeta_contractile: PAPER_ZETA_C,
    },
    full: Fig1Scale {
        run: RunScale {
            lattice: [32, 32],
            t_end: 6e5,
            sample_every: 2000.0,
            replicates: REDUCED_REPLICATES,
            first_replicate: 0,
        },
        showcase_replicates: SHOWCASE_REPLICATES,
        zeta_extensile: PAPER_ZETA_E,
        zeta_contractile: PAPER_ZETA_C,
    },
    // Claim 1's point only (fig1c; its runs are s8's at k_A = 1 too): the scale study
    // fig1-scale is claims 2 and 3's check, on larger and longer runs.
    larger: Fig1Scale {
        run: REDUCED.larger(),
        showcase_replicates: LARGER_REPLICATES,
        zeta_extensile: &[],
        zeta_contractile: &[],
    },
    // The reduced grid and replicates to twice the time (s7's, s8's and s10's runs
    // derive from these; fig1d's own longer check is fig1-scale's).
    longer: Fig1Scale {
        run: REDUCED.longer(),
        showcase_replicates: SHOWCASE_REPLICATES,
        zeta_extensile: PAPER_ZETA_E,
        zeta_contractile: PAPER_ZETA_C,
    },
};

pub(super) fn scale(scale: Scale) -> Fig1Scale {
    SCALES.at(scale)
}

/// The seed family of Fig. 1's runs (shared by every experiment that reuses them).
pub(super) const FAMILY: &str = "fig1";

/// A Fig. 1 sweep at a scale over the given points (`seeds` overrides the replicates).
pub(super) fn sweep_over(s: Scale, seeds: Option<usize>, points: Vec<(f64, f64)>) -> MixtureSweep {
    let p = scale(s);
    MixtureSweep {
        family: FAMILY,
        base: p.run.config(),
        points,
        replicates: p.run.replicates(seeds),
        first_replicate: p.run.first_replicate,
    }
}

/// The Fig. 1 grid at a scale.
fn sweep(s: Scale, seeds: Option<usize>) -> MixtureSweep {
    let p = scale(s);
    sweep_over(s, seeds, MixtureSweep::grid(p.zeta_extensile, p.zeta_contractile))
}

/// The (ζe, ζc) of panels a–c.
pub(super) const SHOWCASE: (f64, f64) = (0.1, -0.4);

/// Replicate `replicate` of the showcase point at a scale (replicate 0 is the fig1a/b run).
pub(super) fn showcase_run(s: Scale, replicate: usize) -> RunConfig {
    sweep_over(s, None, vec![SHOWCASE]).run(SHOWCASE, replicate)
}
/// The spot check of every Fig. 1 study whose plan holds the fig1a/b run (replicate 0
/// of the showcase point, both activities on): one re-simulation, shared through the
/// cache, checks all their tables. (Any change to the physics changes every
/// trajectory; the other runs' configs are checked by their sha256.)
pub(super) fn showcase_check(s: Scale, plan: &[Planned]) -> Vec<usize> {
    let probe = sweep(s, None).run(SHOWCASE, 0);
    spot_of(plan, &probe)
}
/// The project's one tolerance on SI, with which it reads the paper's "≈ 0.5" (a random
/// mixture's SI lies within this of 0.5), "no sorting" (claim 3: a rise within ± this),
/// "approximately the same" (claim 12, s8) and "remains similar" (claim 6, s2): a tenth
/// of the way from a random mix (0.5) to full separation (1), twice one run's
/// seed-to-seed spread of SI at t_end (about 0.025). Fixed before any of those
/// comparisons was judged.
pub(super) const MIXED_BAND: f64 = 0.05;
/// δ of "better (or equal)": the smallest decline of SI at t_end per step of a curve
/// that would matter. Fixed before the rule's verdicts were looked at: over Fig. 1's
/// four steps of |ζc| it adds up to 0.04, more than the seed-to-seed standard deviation
/// of one run's SI at t_end (about 0.025, the scale study's pooled value), so a decline
/// of δ per step is one a figure of single runs, like the paper's, would show; a smaller
/// one it could not.
pub(super) const SI_DECLINE_THAT_MATTERS: f64 = 0.01;
/// "Well above 0.5": at least this far above.
pub(super) const WELL_ABOVE: f64 = 0.15;

fn note(s: Scale) -> String {
    let why = why(
        s,
        "1/4 the cells, 1/20 the time; the scale study fig1-scale shows the ranking of the points has settled by then",
    );
    let p = scale(s);
    format!(
        "{} cells, t_end = {}, {} × {} (ζe, ζc) grid, {} replicates per point — {why}",
        p.run.cells(),
        p.run.t_end,
        p.zeta_extensile.len(),
        p.zeta_contractile.len(),
        p.run.replicates,
    )
}

struct Snapshot {
    name: &'static str,
    caption: &'static str,
    at_end: bool,
}

impl Snapshot {
    fn state<'a>(&self, run: &'a RunData) -> &'a crate::run::TissueState {
        if self.at_end {
            &run.final_state
        } else {
            &run.initial_state
        }
    }
}

impl Experiment for Snapshot {
    fn name(&self) -> &'static str {
        self.name
    }
    fn caption(&self) -> &'static str {
        self.caption
    }
    fn scale_note(&self, s: Scale) -> String {
        let p = scale(s);
        format!(
            "replicate 0 of the (ζe, ζc) = (0.1, −0.4) point of fig1d: {} cells, t_end = {}",
            p.run.cells(),
            p.run.t_end
        )
    }
    fn runs(&self, s: Scale, _: Option<usize>) -> Vec<Planned> {
        vec![Planned::new(showcase_run(s, 0), 0)]
    }
    fn check(&self) -> Check {
        Check::None(NO_CLAIM)
    }
}

impl Figure for Snapshot {
    type Rows = Vec<CellRow>;
    fn rows(&self, _: Scale, _: &[Planned], _: usize, run: &RunData) -> Result<Self::Rows> {
        let state = self.state(run);
        Ok(cell_rows(&tissue_of(run, state)?, state.time, None))
    }
    fn plot(&self, runs: &[RunData], _: &Self::Rows, svg: &Path) -> Result<()> {
        let run = &runs[0];
        let state = self.state(run);
        let tissue = tissue_of(run, state)?;
        let c = run.config();
        let title = format!(
            "ζe = {}, ζc = {}, t = {}, SI = {:.3}",
            c.zeta_first,
            c.zeta_second,
            state.time,
            segregation_index(&tissue)
        );
        tissue_snapshot(svg, &tissue, &title)
    }
    fn judge(&self, _: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
        Ok(vec![])
    }
}

/// One sample of SI(t) of one replicate.
#[derive(Debug, Serialize, Deserialize)]
struct TraceRow {
    zeta_extensile: f64,
    zeta_contractile: f64,
    replicate: usize,
    seed: u64,
    t: f64,
    si: f64,
    n_cells: usize,
    /// Cells in the largest connected cluster of extensile (contractile) cells.
    largest_extensile: usize,
    largest_contractile: usize,
}

impl Record for TraceRow {}

/// At each replicate's last sample, the fraction of the extensile and of the contractile
/// cells in their type's largest cluster (claim 1's contiguity), and the earliest of those
/// times.
fn contiguity_at_end(groups: &[Vec<&TraceRow>]) -> (f64, [Point; 2]) {
    let last: Vec<&TraceRow> = groups.iter().map(|g| g[g.len() - 1]).collect();
    let fractions = |largest: fn(&TraceRow) -> usize, of_type: fn(usize) -> usize| Point {
        x: 0.0,
        values: last
            .iter()
            .map(|r| largest(r) as f64 / of_type(r.n_cells) as f64)
            .collect(),
    };
    let t_end = last.iter().map(|r| r.t).fold(f64::INFINITY, f64::min);
    (
        t_end,
        [
            fractions(|r| r.largest_extensile, |n| n / 2),
            fractions(|r| r.largest_contractile, |n| n - n / 2),
        ],
    )
}

/// Claim 1's contiguity from fig1c's table: t_end, the cells of a tissue, and the
/// extensile and contractile fractions in their largest cluster over the replicates.
pub(super) fn fig1c_contiguity(table: &Table, source: &Path) -> Result<Option<(f64, usize, [Point; 2])>> {
    let rows: Vec<TraceRow> = table.records(source)?;
    let groups = by_replicate(&rows);
    let Some(n_cells) = rows.first().map(|r| r.n_cells) else {
        return Ok(None);
    };
    let (t_end, fractions) = contiguity_at_end(&groups);
    Ok(Some((t_end, n_cells, fractions)))
}

/// The rows of a table grouped by replicate, in order.
fn by_replicate(rows: &[TraceRow]) -> Vec<Vec<&TraceRow>> {
    let mut groups: Vec<Vec<&TraceRow>> = Vec::new();
    for r in rows {
        match groups.iter_mut().find(|g| g[0].replicate == r.replicate) {
            Some(g) => g.push(r),
            None => groups.push(vec![r]),
        }
    }
    groups
}

struct SiTrace;

impl Experiment for SiTrace {
    fn name(&self) -> &'static str {
        "fig1c"
    }
    fn caption(&self) -> &'static str {
        "SI(t) of the fig1a/b run (ζe = 0.1, ζc = −0.4), with more replicates of its point (pale)"
    }
    fn scale_note(&self, s: Scale) -> String {
        let p = scale(s);
        let shared = if s.is_check() {
            why(s, "").to_string()
        } else {
            format!(
                "the first {} are the grid's; replicate 0 is the fig1a/b run",
                p.run.replicates
            )
        };
        format!(
            "{} replicates of the (ζe, ζc) = (0.1, −0.4) point of fig1d ({} cells, t_end = {}; {shared})",
            p.showcase_replicates,
            p.run.cells(),
            p.run.t_end,
        )
    }
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<Planned> {
        let sw = sweep(s, seeds);
        let n = seeds.unwrap_or(scale(s).showcase_replicates);
        (0..n).map(|r| sw.planned(SHOWCASE, r)).collect()
    }
    /// Time matters here: SI rises over the run, and contiguity is read at its end.
    fn longer(&self) -> Check {
        Check::Made
    }
    fn drawn(&self, _: &[Planned]) -> Vec<usize> {
        Vec::new()
    }
    fn spot_checks(&self, s: Scale, plan: &[Planned]) -> Vec<usize> {
        showcase_check(s, plan)
    }
}

impl Figure for SiTrace {
    type Rows = Vec<TraceRow>;
    fn rows(&self, _: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Self::Rows> {
        let c = run.config();
        let replicate = plan[index].replicate;
        let rows: Vec<TraceRow> = run
            .samples
            .iter()
            .map(|s| TraceRow {
                zeta_extensile: c.zeta_first,
                zeta_contractile: c.zeta_second,
                replicate,
                seed: c.seed,
                t: s.t,
                si: s.si,
                n_cells: c.n_cells(),
                largest_extensile: s.largest_cluster_first,
                largest_contractile: s.largest_cluster_second,
            })
            .collect();
        Ok(rows)
    }
    fn plot(&self, _: &[RunData], rows: &Self::Rows, svg: &Path) -> Result<()> {
        let groups = by_replicate(rows);
        // The other replicates faint, then the fig1a/b run (replicate 0) on top.
        let mut series: Vec<Series> = groups
            .iter()
            .skip(1)
            .map(|g| Series {
                points: g.iter().map(|r| (r.t, r.si)).collect(),
                faint: true,
                ..Series::default()
            })
            .collect();
        // Replicate 0 is the fig1a/b run at the scales that have one (not at `larger`,
        // whose replicates have seeds of their own).
        let first = groups[0][0].seed;
        let shown = [Scale::Smoke, Scale::Reduced, Scale::Full]
            .iter()
            .any(|&s| showcase_run(s, 0).seed == first);
        let zero = if shown { "replicate 0 (fig1a/b)" } else { "replicate 0" };
        series.push(Series {
            label: match groups.len() {
                1 => zero.into(),
                n => format!("{zero}; pale: replicates 1–{}", n - 1),
            },
            points: groups[0].iter().map(|r| (r.t, r.si)).collect(),
            ..Series::default()
        });
        line_plot(
            svg,
            &LinePlot {
                title: format!(
                    "SI(t), ζe = {}, ζc = {}",
                    rows[0].zeta_extensile, rows[0].zeta_contractile
                ),
                x_label: "t".into(),
                y_label: "SI".into(),
                series,
                dotted_y: vec![0.5],
                dashed_x: Vec::new(),
                y_range: Some((0.4, 1.0)),
                log_axes: false,
                legend: Legend::UpperRight,
            },
        )
    }
    fn judge(&self, rows: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
        let groups = by_replicate(rows);
        let start = Point {
            x: 0.0,
            values: groups.iter().map(|g| g[0].si).collect(),
        };
        let end = Point {
            x: 0.0,
            values: groups
                .iter()
                .map(|g| {
                    let (t, si): (Vec<f64>, Vec<f64>) = g.iter().map(|r| (r.t, r.si)).unzip();
                    final_window(&t, &si, FINAL_WINDOW).value
                })
                .collect(),
        };
        let mut claim = sorts(&start, &end);
        let (t_end, fractions) = contiguity_at_end(&groups);
        let parts =
            [("extensile", &fractions[0]), ("contractile", &fractions[1])].map(|(kind, f)| contiguous(kind, f, t_end));
        claim = Claim::from_parts(
            &claim.id,
            &claim.statement,
            format!("{}; {}", claim.rule, contiguity_rule()),
            claim.parts.into_iter().chain(parts).collect(),
        );
        Ok(vec![claim])
    }
}

/// "Almost all" cells of a type in one contiguous region: at least this fraction of them
/// in its largest connected cluster (fixed before the part was judged).
const ALMOST_ALL: f64 = 0.9;

fn contiguity_rule() -> String {
    format!(
        "and at t_end the fraction of each type's cells in that type's largest connected cluster has its 95 % \
         interval above {ALMOST_ALL} (\"almost all\"): PASS when it does; otherwise FAIL only in runs that reach the \
         paper's t = {}, since contiguity is reached late, and UNDECIDED in shorter ones",
        scale(Scale::Full).run.t_end
    )
}

/// Claim 1's contiguity part for one type, from each replicate's fraction at `t_end`.
fn contiguous(kind: &str, fraction: &Point, t_end: f64) -> ClaimPart {
    let scope = format!("{kind} cells contiguous at t_end");
    let finding = at_least(fraction, ALMOST_ALL);
    let paper = scale(Scale::Full).run.t_end;
    if finding.holds() || t_end >= paper {
        return ClaimPart::of(scope, finding);
    }
    ClaimPart {
        scope,
        verdict: super::Verdict::Undecided,
        numbers: format!(
            "undecided at t_end = {t_end}: the fraction in the largest cluster is {} (too low here, but contiguity is reached late: a FAIL needs runs to t = {paper})",
            finding.numbers
        ),
    }
}

pub(super) const CLAIM_1: &str = "a 50:50 mix with ζe = 0.1, ζc = −0.4 sorts: SI rises from ≈ 0.5 well above it";

/// Claim 1 from the replicates' SI(0) and SI at t_end at the showcase point.
pub(super) fn sorts(start: &Point, end: &Point) -> Claim {
    Claim::from_parts(
        "1",
        CLAIM_1,
        format!(
            "over the point's replicates: the 95 % interval of SI(0) lies within 0.5 ± {MIXED_BAND}, and {}",
            sorted_well_rule()
        ),
        vec![ClaimPart::of("SI(0)", within(start, 0.5, MIXED_BAND)), sorted_well(end)],
    )
}

/// The rule of claim 1's second half.
pub(super) fn sorted_well_rule() -> String {
    format!(
        "the 95 % interval of SI at t_end (mean over the final fifth of each run) lies above {}",
        0.5 + WELL_ABOVE
    )
}

/// Claim 1's second half: SI at t_end well above 0.5.
pub(super) fn sorted_well(end: &Point) -> ClaimPart {
    ClaimPart::of("SI at t_end", at_least(end, 0.5 + WELL_ABOVE))
}

/// fig1d (SI vs ζc per ζe) or fig1e (SI vs ζe per ζc).
struct SiGrid {
    versus_contractile: bool,
}

/// The curves of a Fig. 1 grid: SI vs ζc (x = ζc) for each ζe, or SI vs ζe for each ζc.
pub(super) fn grid_series(rows: &[MixtureRow], versus_contractile: bool) -> Vec<Series> {
    if versus_contractile {
        distinct(rows, |r| r.zeta_extensile)
            .into_iter()
            .map(|ze| {
                mean_and_error(
                    format!("ζe = {ze}"),
                    curve(rows, |r| r.zeta_extensile == ze, |r| r.zeta_contractile),
                )
            })
            .collect()
    } else {
        distinct(rows, |r| r.zeta_contractile)
            .into_iter()
            .rev()
            .map(|zc| {
                mean_and_error(
                    format!("ζc = {zc}"),
                    curve(rows, |r| r.zeta_contractile == zc, |r| r.zeta_extensile),
                )
            })
            .collect()
    }
}

/// The plot of fig1d (SI vs ζc per ζe) or fig1e (SI vs ζe per ζc) from a grid's rows.
pub(super) fn grid_plot(rows: &[MixtureRow], versus_contractile: bool) -> LinePlot {
    let n = distinct(rows, |r| r.replicate as f64).len();
    LinePlot {
        title: format!(
            "SI at t_end = {} ({} cells; mean ± s.e. of {n} replicates)",
            rows[0].t_end, rows[0].n_cells
        ),
        x_label: if versus_contractile { "ζc" } else { "ζe" }.into(),
        y_label: "SI".into(),
        series: grid_series(rows, versus_contractile),
        dotted_y: vec![0.5],
        dashed_x: Vec::new(),
        y_range: Some((0.4, 1.0)),
        log_axes: false,
        legend: Legend::UpperRight,
    }
}

impl Experiment for SiGrid {
    fn name(&self) -> &'static str {
        if self.versus_contractile {
            "fig1d"
        } else {
            "fig1e"
        }
    }
    fn caption(&self) -> &'static str {
        if self.versus_contractile {
            "SI at t_end vs ζc, one curve per ζe (mean ± standard error over replicates)"
        } else {
            "SI at t_end vs ζe, one curve per ζc (mean ± standard error over replicates)"
        }
    }
    fn scale_note(&self, s: Scale) -> String {
        note(s)
    }
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<Planned> {
        sweep(s, seeds).runs()
    }
    fn check(&self) -> Check {
        Check::None("the scale study fig1-scale is claims 2 and 3's check, on larger and longer runs")
    }
    fn drawn(&self, _: &[Planned]) -> Vec<usize> {
        Vec::new()
    }
    fn spot_checks(&self, s: Scale, plan: &[Planned]) -> Vec<usize> {
        showcase_check(s, plan)
    }
}

impl Figure for SiGrid {
    type Rows = Vec<MixtureRow>;
    fn rows(&self, _: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Self::Rows> {
        Ok(mixture_rows(FAMILY, plan, index, run))
    }
    fn plot(&self, _: &[RunData], rows: &Self::Rows, svg: &Path) -> Result<()> {
        line_plot(svg, &grid_plot(rows, self.versus_contractile))
    }
    fn compared(&self, rows: &Self::Rows) -> Option<Compared> {
        Some(compared_si(rows))
    }
    fn judge(&self, rows: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
        Ok(vec![if self.versus_contractile {
            monotonic_in_contractility(rows)
        } else {
            interior_maximum_in_extensility(rows)
        }])
    }
}

pub(super) const CLAIM_2: &str =
    "at each ζe > 0, a higher |ζc| gives better (or equal) sorting: SI at t_end does not decrease as |ζc| grows";

/// The rule of claim 2 in words.
pub(super) fn non_decreasing_rule() -> String {
    format!(
        "per ζe > 0, SI at t_end is non-decreasing in |ζc|: FAIL on evidence of a decrease (the 95 % interval of the \
         least-squares trend of the replicate values against the rank of |ζc| below 0, or a step to the next larger \
         |ζc| significantly lower: one-sided Welch t tests, Holm over the curve's steps at 2.5 %); PASS when no step is \
         significantly lower and the trend's interval lies above −δ = −{SI_DECLINE_THAT_MATTERS} per step (the smallest \
         decline that would matter: over four steps more than one run's seed-to-seed spread); UNDECIDED otherwise"
    )
}

/// The critical curves of a grid, each point once: the largest ζe's curve over every ζc
/// (claim 2's) and the strongest ζc's over every ζe (claim 3's).
pub(super) fn critical_points(zeta_extensile: &[f64], zeta_contractile: &[f64]) -> Vec<(f64, f64)> {
    let top_e = zeta_extensile.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let top_c = zeta_contractile.iter().copied().fold(f64::INFINITY, f64::min);
    let mut points: Vec<(f64, f64)> = zeta_contractile.iter().map(|&zc| (top_e, zc)).collect();
    for &ze in zeta_extensile {
        if !points.contains(&(ze, top_c)) {
            points.push((ze, top_c));
        }
    }
    points
}

/// The rows of the ζe curves that reach every ζc of `full_c`: claim 2 judges whole
/// curves, not the single points where another curve crosses them.
pub(super) fn whole_curves(rows: &[MixtureRow], full_c: &[f64]) -> Vec<MixtureRow> {
    let whole = |ze: f64| {
        full_c
            .iter()
            .all(|&zc| rows.iter().any(|r| r.zeta_extensile == ze && r.zeta_contractile == zc))
    };
    rows.iter().filter(|r| whole(r.zeta_extensile)).cloned().collect()
}

/// Claim 2 on a grid's rows, one part per ζe > 0.
pub(super) fn monotonic_in_contractility(rows: &[MixtureRow]) -> Claim {
    let parts = distinct(rows, |r| r.zeta_extensile)
        .into_iter()
        .filter(|&ze| ze > 0.0)
        .map(|ze| {
            let c = curve(rows, |r| r.zeta_extensile == ze, |r| r.zeta_contractile.abs());
            ClaimPart::of(
                format!("ζe = {ze}"),
                non_decreasing(&c, SI_DECLINE_THAT_MATTERS, "|ζc|"),
            )
        })
        .collect();
    Claim::from_parts("2", CLAIM_2, non_decreasing_rule(), parts)
}

pub(super) const CLAIM_3: &str =
    "SI depends on ζe non-monotonically (above an optimal ζe sorting falls); with ζe = 0 there is no sorting";

/// Claim 3 on a grid's rows: an interior maximum in ζe on every curve with ζc < 0 that
/// the grid covers, and no sorting at ζe = 0 (one part per ζc).
pub(super) fn interior_maximum_in_extensility(rows: &[MixtureRow]) -> Claim {
    let mut parts = peaks_in_extensility(rows);
    // Without extensile activity: SI does not rise from each run's own start.
    for zc in distinct(rows, |r| r.zeta_contractile).into_iter().rev() {
        let rise: Vec<f64> = rows
            .iter()
            .filter(|r| r.zeta_extensile == 0.0 && r.zeta_contractile == zc)
            .map(|r| r.si_end - r.si_start)
            .collect();
        if rise.is_empty() {
            continue;
        }
        parts.push(ClaimPart::of(
            format!("ζe = 0, ζc = {zc}"),
            within(&Point { x: zc, values: rise }, 0.0, MIXED_BAND),
        ));
    }
    Claim::from_parts(
        "3",
        CLAIM_3,
        format!(
            "{}; at ζe = 0, for every ζc, the 95 % interval of the rise SI_end − SI(0) (each run from its own random start) lies within 0 ± {MIXED_BAND}",
            peak_rule()
        ),
        parts,
    )
}

/// The rule of claim 3's peak parts in words.
pub(super) fn peak_rule() -> String {
    "on every curve of SI vs ζe with ζc < 0 that the grid covers, each its own part: PASS when some interior ζe stands \
     above both ends (one-sided Welch t tests at 2.5 %, Bonferroni over the interior points); FAIL when the higher end \
     stands above every interior point (at 2.5 % / 2: the maximum is at an end); UNDECIDED otherwise"
        .into()
}

/// Claim 3's peak parts: on every curve of SI vs ζe with ζc < 0 that has every ζe of
/// the grid, an interior maximum, strongest ζc first.
pub(super) fn peaks_in_extensility(rows: &[MixtureRow]) -> Vec<ClaimPart> {
    let zes = distinct(rows, |r| r.zeta_extensile);
    distinct(rows, |r| r.zeta_contractile)
        .into_iter()
        .filter(|&zc| zc < 0.0)
        .filter_map(|zc| {
            let peak = curve(rows, |r| r.zeta_contractile == zc, |r| r.zeta_extensile);
            (peak.len() == zes.len())
                .then(|| ClaimPart::of(format!("peak at ζc = {zc}"), interior_maximum(&peak, "ζe")))
        })
        .collect()
}

static FIG1A: Snapshot = Snapshot {
    name: "fig1a",
    caption: "initial condition: random 50:50 mix, ζe = 0.1 (blue), ζc = −0.4 (orange), directors",
    at_end: false,
};
static FIG1B: Snapshot = Snapshot {
    name: "fig1b",
    caption: "the fig1a run at t_end",
    at_end: true,
};
static FIG1C: SiTrace = SiTrace;
static FIG1D: SiGrid = SiGrid {
    versus_contractile: true,
};
static FIG1E: SiGrid = SiGrid {
    versus_contractile: false,
};

pub(super) fn experiments() -> Vec<&'static dyn Tabled> {
    vec![&FIG1A, &FIG1B, &FIG1C, &FIG1D, &FIG1E]
}

/// Claim 1 as the paper states it (judged by [`sorts`] and [`contiguous`]).
pub(super) static CLAIM_TEXT_1: ClaimText = ClaimText {
    id: "1",
    title: "a 50:50 extensile–contractile mixture sorts",
    words: &[
        Quote {
            place: "Results",
            words: "The extensile and contractile cells phase separate over time [Fig. 1(b) and Movie S1].",
        },
        Quote {
            place: "Results",
            words: "While the speed of the sorting slows down over time, almost all extensile cells form a single \
                    contiguous region by the end of the simulation [Fig. 1(b)]. The same is also true for the \
                    contractile cells.",
        },
        Quote {
            place: "Fig. 1 caption",
            words: "(c) Segregation index SI as a function of time for the simulation shown on panels (a),(b).",
        },
    ],
    judged_by: &["fig1c"],
    reading: "\"Phase separate\" is read as SI rising from a random mixture's ≈ 0.5 (SI(0) within 0.5 ± 0.05) to \
              well above it (SI at t_end above 0.65, 30 % of the way to full separation); the paper prints no SI for \
              Fig. 1(c), so 0.65 is this project's threshold. \"Almost all … a single contiguous region\" is read as \
              at least 90 % of each type's cells in that type's largest connected cluster. The paper shows one run \
              (ζe = 0.1, ζc = −0.4); the rules ask it of the mean over 10 replicates, with its 95 % interval \
              (stricter). Contiguity is reached late: short of the paper's t = 6×10⁵ a low fraction is UNDECIDED, \
              not FAIL.",
    scale_checks: "fig1-scale: SI at t_end of the showcase point passes at every horizon from 2×10⁴ to 5×10⁴ in \
                   256 cells (it fails at 10⁴, a horizon shorter than the reduced scale's). fig1c's own checks: in \
                   1024 cells with 3 replicates the contiguity parts are UNDECIDED; to twice the time with 10 \
                   replicates every part passes. The Fig. 1(b) tissue at the paper's size and time, with two seeds, is \
                   paper-runs' (the table of the paper's numbers).",
    deviations: "Fig. 1(c) shows one run; fig1c draws replicate 0 (the fig1a/b run) over the other replicates, pale.",
};

/// Claim 2 as the paper states it (judged by [`monotonic_in_contractility`]).
pub(super) static CLAIM_TEXT_2: ClaimText = ClaimText {
    id: "2",
    title: "sorting is monotonic in |ζc|",
    words: &[
        Quote {
            place: "Results",
            words: "we find that the SI at the end of the simulation depends monotonically on ζc so that a higher \
                    magnitude of contractile activity results in better (or equal) phase separation [Fig. 1(d)].",
        },
        Quote {
            place: "Discussion",
            words: "the magnitude of the phase ordering at the end of the simulation depends monotonically on \
                    contractile activity with increasing magnitude of contractile activity leading to better (or \
                    equal) sorting.",
        },
    ],
    judged_by: &["fig1d"],
    reading: "\"Better (or equal)\" allows flat stretches, so the rule is non-decreasing, not rising: a curve FAILs \
              only on evidence of a decrease (its whole-curve trend significantly negative, or one step \
              significantly reversed), PASSes when it has the power to have seen a decline that matters (the \
              trend's interval above −δ, δ = 0.01 per step: over the four steps of fig1d's grid (this project's; the paper does not state its own) more than one run's \
              seed-to-seed spread of 0.025, so a decline a figure of single runs would show), and is UNDECIDED \
              otherwise. It is judged on every ζe > 0 curve of the grid, each its own part (the paper does not say \
              at which ζe it holds; ζe = 0 is claim 3's \"no sorting\"). Until December 2026 the rule was \"rises\", \
              which failed flat curves the paper's words allow.",
    scale_checks: "fig1-scale: every curve's verdict is the reduced scale's at every horizon from 10⁴ to 5×10⁴ in \
                   256 cells, and the ζe = 0.8 curve's FAIL is the same in the paper's 1024 cells at 3×10⁴ (the \
                   larger arm runs only the ζe = 0.8 and ζc = −0.8 curves). fig1-map applies the rule on a finer \
                   grid (ζe 0–0.8 by 0.1, 3 replicates): it fails at ζe = 0.8 only.",
    deviations: "The paper does not list its grid; fig1d uses ζe ∈ {0, 0.05, 0.1, 0.2, 0.4, 0.8}, ζc ∈ {0, −0.1, \
                 −0.2, −0.4, −0.8}.",
};

/// Claim 3 as the paper states it (judged by [`interior_maximum_in_extensility`]).
pub(super) static CLAIM_TEXT_3: ClaimText = ClaimText {
    id: "3",
    title: "sorting is non-monotonic in ζe and needs it",
    words: &[
        Quote {
            place: "Results",
            words: "However, although extensile activity is required for phase separation, the SI depends on it \
                    non-monotonically. Increasing ζe above an optimal value reduces sorting [Fig. 1(e)].",
        },
        Quote {
            place: "Discussion",
            words: "the dependence on extensile activity is non-monotonic, with an optimal extensile activity \
                    magnitude for phase separation at a given set of parameters (Fig. 1).",
        },
    ],
    judged_by: &["fig1e"],
    reading: "\"Non-monotonic … above an optimal value\" is read as an interior maximum of SI vs ζe, on every curve \
              with ζc < 0, each its own part: PASS when some interior ζe stands significantly above both ends \
              (Bonferroni over the interior points), FAIL when the higher end stands significantly above every \
              interior point (the maximum at an end), UNDECIDED otherwise. At ζc = 0 the mixture is \
              extensile–passive (claim 8's), so that curve is not judged here. \"Extensile activity is required\" is \
              read as no sorting at ζe = 0: for every ζc, the rise SI_end − SI(0) within 0 ± 0.05. Until December 2026 \
              only the strongest ζc's curve was judged.",
    scale_checks: "fig1-scale: the peak parts pass at every horizon from 2×10⁴ to 5×10⁴ (at 10⁴ the ζc = −0.1 \
                   curve's peak is UNDECIDED: sorting has barely started there), and the ζc = −0.8 peak passes in \
                   the paper's 1024 cells at 3×10⁴, at the same ζe (0.2); the ζe = 0 parts pass everywhere.",
    deviations: "As claim 2: the grid is this project's.",
};
