//! Reproduces Fig. S10, the T1 thresholds: Fig. 1's mixtures and Fig. 2's tissues with
//! each of the four (ℓ_T1, ℓ'_T1) pairs of SPEC §1 — (0.01, 0.011), the default, and
//! (0.01, 0.01), (0.001, 0.0011), (0.001, 0.001). The figure, one curve per pair: SI at
//! t_end vs ζe at ζc = −0.4, SI at t_end vs ζc at ζe = 0.1 (Fig. 1's cuts through the
//! showcase point; mean ± standard error over replicates), the MSD(t − t0) of the pure
//! extensile (0.1) and pure contractile (−0.4) tissues, and of the extensile and
//! contractile cells of the (0.1 / −0.4) mixture (Fig. 2's runs, t0 = t_end / 2),
//! log–log. A point of the SI curves is drawn hollow where motion arrested: its runs'
//! MSD changed by less than [`ARRESTED`] (mean over replicates) between 2/3 of t_end
//! and t_end (the paper's 4×10⁵ and 6×10⁵ of 6×10⁵, scaled with the reduction).
//!
//! The default pair's runs are Fig. 1's and Fig. 2's own; every other pair has seeds of
//! its own (family `s10`: every (pair, point, replicate) its own random tissue).
//!
//! Claim 14, "sorting happens for all four T1 threshold pairs at suitable activities",
//! one part per pair, fixed before any s10 run was made: at some point of the pair's two
//! cuts SI at t_end is well above 0.5 — its one-sided lower bound (2.5 % / points,
//! Bonferroni over the cuts' points) is at least 0.5 + `fig1::WELL_ABOVE` (0.65, claim
//! 1's "well above"). And, fixed before it was judged (December 2026), one part per ℓ_T1
//! for "for the cases where ℓT1 = ℓ'T1, motion in the extensile-contractile mixture
//! more often arrests over time at some lower activity magnitudes": the cuts' runs of
//! that mixture (ζe > 0 and ζc < 0; until December 2026 every cut run, the passive-half
//! points included) whose own MSD change is below [`ARRESTED`] are counted under (ℓ, ℓ)
//! and (ℓ, 1.1 ℓ),
//! and Fisher's one-sided exact test at 2.5 % decides (the reverse direction at 2.5 %
//! fails it; neither leaves it undecided).
//!
//! The reduced scale is Fig. 1's and Fig. 2's: 256 cells (16 × 16), t_end = 3×10⁴, 5
//! replicates per point (the paper: 1024 cells, 6×10⁵). Fig. 1's scale study and Fig. 2's
//! module doc measure why those judge their claims. For the other pairs, the check within
//! the runs (docs/SCALES.md, "T1 thresholds"): each cut run read as if it had
//! ended at 2×10⁴ or 2.5×10⁴ gives claim 14 PASS for every pair, with the best lower
//! bounds rising with time (0.739, 0.679, 0.695, 0.709 at 2×10⁴; 0.780, 0.727, 0.729,
//! 0.737 at 3×10⁴), and the 40 cut points' means keep their order (Kendall τ = 0.92 from
//! 2×10⁴ to 3×10⁴). Its larger check (`figure s10 --scale larger`) is every cut point
//! and Fig. 2's tissues under each pair in 1024 cells to 3×10⁴, 3 replicates with seeds
//! of their own (156 runs; under the default pair, the runs Fig. 1's and Fig. 2's
//! `larger` configs give at those points); its verdicts are on the checks page.

use super::curves::{mean_and_error, mean_series, traces_of, Trace};
use super::fig1;
use super::fig2;
use super::paper::{ClaimText, Quote};
use super::scales::why;
use super::stats::{mean, more_often, some_named_at_least, Point};
use super::sweep::{distinct, mixture_point, points_of, MixtureRow};
use super::table::{Rows, Union, NO_NUMBER};
use super::{spot_of, Claim, ClaimPart, Compared, Experiment, Figure, Planned, Scale, Table};
use crate::error::Result;
use crate::jobs::RunData;
use crate::plot::{panels, Legend, LinePlot, Panel, Series};
use crate::run::initial::Initial;
use crate::run::RunConfig;
use serde::{Deserialize, Serialize};
use std::path::Path;

const FAMILY: &str = "s10";
/// (ℓ_T1, ℓ'_T1), the default first.
const PAIRS: [(f64, f64); 4] = [(0.01, 0.011), (0.01, 0.01), (0.001, 0.0011), (0.001, 0.001)];
/// The cuts through Fig. 1's grid: SI vs ζc at this ζe, SI vs ζe at this ζc.
const CUT_ZETA_E: f64 = 0.1;
const CUT_ZETA_C: f64 = -0.4;
/// Motion arrested: the MSD changes by less than this over the last third of the run.
const ARRESTED: f64 = 0.001;

const CLAIM_14: &str = "sorting happens for all four T1 threshold pairs at suitable activities";

/// The (ζe, ζc) points of the two cuts at a scale: ζe = 0.1 with each of Fig. 1's ζc,
/// then each other ζe of Fig. 1 with ζc = −0.4 (at `larger`, the reduced grid's: Fig. 1's
/// own check runs no grid).
fn cut_points(s: Scale) -> Vec<(f64, f64)> {
    let p = fig1::scale(if s == Scale::Larger { Scale::Reduced } else { s });
    let along_c = p.zeta_contractile.iter().map(|&zc| (CUT_ZETA_E, zc));
    let along_e = p
        .zeta_extensile
        .iter()
        .filter(|&&ze| ze != CUT_ZETA_E)
        .map(|&ze| (ze, CUT_ZETA_C));
    along_c.chain(along_e).collect()
}

fn pair_text((threshold, new_length): (f64, f64)) -> String {
    format!("t1_threshold={threshold} t1_new_length={new_length}")
}

/// A run of Fig. 1 or Fig. 2 with the pair's thresholds, under `point`'s seed of its own
/// (with the figure's own pair, the default, it is the figure's run).
fn with_pair(s: Scale, base: RunConfig, pair: (f64, f64), point: &str, replicate: usize) -> RunConfig {
    if (base.t1_threshold, base.t1_new_length) == pair {
        return base;
    }
    RunConfig {
        t1_threshold: pair.0,
        t1_new_length: pair.1,
        seed: fig1::scale(s)
            .run
            .seed(FAMILY, &format!("{} {point}", pair_text(pair)), replicate),
        ..base
    }
}

fn mixture_run(s: Scale, pair: (f64, f64), point: (f64, f64), replicate: usize) -> RunConfig {
    let fig1 = fig1::sweep_over(s, None, vec![point]).run(point, replicate);
    with_pair(s, fig1, pair, &mixture_point(point.0, point.1), replicate)
}

fn tissue_run(s: Scale, pair: (f64, f64), tissue: usize, replicate: usize) -> RunConfig {
    with_pair(
        s,
        fig2::run(s, tissue, replicate),
        pair,
        fig2::TISSUES[tissue].0,
        replicate,
    )
}

/// A row of a cut's mixture run: its SI, and whether it still moves over the last third.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct CutRow {
    t1_threshold: f64,
    t1_new_length: f64,
    /// `mixture`.
    tissue: String,
    zeta_extensile: f64,
    zeta_contractile: f64,
    replicate: usize,
    seed: u64,
    n_cells: usize,
    t_end: f64,
    si_start: f64,
    si_end: f64,
    /// MSD(t_end) − MSD(2 t_end / 3), the whole tissue's.
    msd_change: f64,
    final_state_sha256: String,
}

/// One sample of one population's MSD in a Fig. 2 tissue.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct MsdRow {
    t1_threshold: f64,
    t1_new_length: f64,
    /// Fig. 2's tissue: `pure extensile`, `pure contractile`, or `mixture msd` (the
    /// mixture with t0 = t_end / 2).
    tissue: String,
    /// `extensile` or `contractile`.
    population: String,
    zeta_extensile: f64,
    zeta_contractile: f64,
    replicate: usize,
    seed: u64,
    n_cells: usize,
    t_end: f64,
    lag: f64,
    msd: f64,
    final_state_sha256: String,
}

/// `s10.csv`: the cuts' rows and the MSD samples' (a cut's row with no population and
/// NaN MSD, a sample's with NaN SI).
const COLUMNS: Union = Union {
    columns: &[
        "t1_threshold",
        "t1_new_length",
        "tissue",
        "population",
        "zeta_extensile",
        "zeta_contractile",
        "replicate",
        "seed",
        "n_cells",
        "t_end",
        "si_start",
        "si_end",
        "msd_change",
        "lag",
        "msd",
        "final_state_sha256",
    ],
    fills: &[
        ("population", ""),
        ("si_start", NO_NUMBER),
        ("si_end", NO_NUMBER),
        ("msd_change", NO_NUMBER),
        ("lag", NO_NUMBER),
        ("msd", NO_NUMBER),
    ],
};

/// s10's rows: the cuts' (one per mixture run) and the MSD samples', in one table of
/// [`COLUMNS`].
#[derive(Debug, Default)]
pub(super) struct ThresholdRows {
    cuts: Vec<CutRow>,
    msd: Vec<MsdRow>,
}

impl Rows for ThresholdRows {
    fn to_table(&self) -> Table {
        Table::of_kinds(&COLUMNS, &self.cuts, &self.msd)
    }
    fn from_table(table: &Table, source: &Path) -> Result<Self> {
        let (cuts, msd) = table.kinds("tissue", |t| t == CUT, source)?;
        Ok(ThresholdRows { cuts, msd })
    }
}

const CUT: &str = "mixture";
const MIXTURE_MSD: &str = "mixture msd";

fn of_pair(r: &CutRow, pair: (f64, f64)) -> bool {
    (r.t1_threshold, r.t1_new_length) == pair
}

/// The pairs present in the rows, in [`PAIRS`] order.
fn pairs_present(cuts: &[CutRow], msd: &[MsdRow]) -> Vec<(f64, f64)> {
    let pairs = cuts
        .iter()
        .map(|r| (r.t1_threshold, r.t1_new_length))
        .chain(msd.iter().map(|r| (r.t1_threshold, r.t1_new_length)));
    let present: Vec<(f64, f64)> = pairs.collect();
    PAIRS.into_iter().filter(|p| present.contains(p)).collect()
}

/// SI at t_end of a pair's runs along one cut: vs ζc at ζe = 0.1, or vs ζe at ζc = −0.4.
fn si_cut(rows: &[CutRow], pair: (f64, f64), versus_contractile: bool, value: fn(&CutRow) -> f64) -> Vec<Point> {
    let on_cut = |r: &&CutRow| {
        of_pair(r, pair)
            && if versus_contractile {
                r.zeta_extensile == CUT_ZETA_E
            } else {
                r.zeta_contractile == CUT_ZETA_C
            }
    };
    let x = |r: &&CutRow| {
        if versus_contractile {
            r.zeta_contractile
        } else {
            r.zeta_extensile
        }
    };
    points_of(rows.iter().filter(on_cut), x, |r| value(r))
}

/// A cut point's name in the claim's numbers and the checks page.
fn point_name(zeta_e: f64, zeta_c: f64) -> String {
    format!("(ζe, ζc) = ({zeta_e}, {zeta_c})")
}

/// Every distinct point of a pair's two cuts, named by its (ζe, ζc): SI at t_end over
/// its replicates.
fn all_cut_points(rows: &[CutRow], pair: (f64, f64)) -> Vec<(String, Point)> {
    let cut: Vec<&CutRow> = rows.iter().filter(|r| of_pair(r, pair)).collect();
    let mut points = Vec::new();
    for ze in distinct(&cut, |r| r.zeta_extensile) {
        for zc in distinct(&cut, |r| r.zeta_contractile) {
            let values: Vec<f64> = cut
                .iter()
                .filter(|r| (r.zeta_extensile, r.zeta_contractile) == (ze, zc))
                .map(|r| r.si_end)
                .collect();
            if !values.is_empty() {
                points.push((point_name(ze, zc), Point { x: ze, values }));
            }
        }
    }
    points
}

/// The MSD traces of one population of one of a pair's Fig. 2 tissues.
fn msd_traces(rows: &[MsdRow], pair: (f64, f64), tissue: &str, population: &str) -> Vec<Trace> {
    traces_of(
        rows.iter()
            .filter(|r| r.tissue == tissue && r.population == population && (r.t1_threshold, r.t1_new_length) == pair),
        |r| r.replicate,
        |r| (r.lag, r.msd),
    )
}

/// Claim 14's arrest parts: for each ℓ_T1 with both its pairs present, whether the cuts'
/// runs of the extensile–contractile mixture arrest more often with ℓ'_T1 = ℓ_T1 than
/// with ℓ'_T1 = 1.1 ℓ_T1 ("for the cases where ℓT1 = ℓ'T1, motion in the
/// extensile-contractile mixture more often arrests over time"). The cuts' points with a
/// passive population are not that mixture: at ζe = 0 the tissue makes no T1s and never
/// moves (it cannot arrest over time), at ζc = 0 it is extensile–passive. Each run counts
/// once (the showcase point is on both cuts).
fn arrests_more_often(rows: &[CutRow], present: &[(f64, f64)]) -> Vec<ClaimPart> {
    let count = |pair: (f64, f64)| {
        let runs: Vec<&CutRow> = rows
            .iter()
            .filter(|r| of_pair(r, pair) && is_extensile_contractile(r))
            .collect();
        let arrested = runs.iter().filter(|r| r.msd_change < ARRESTED).count();
        (arrested as u64, runs.len() as u64)
    };
    present
        .iter()
        .filter(|p| p.0 == p.1)
        .filter_map(|&equal| {
            let longer = *present.iter().find(|p| p.0 == equal.0 && p.1 > p.0)?;
            let ((a, n_a), (b, n_b)) = (count(equal), count(longer));
            Some(ClaimPart::of(
                format!("ℓ_T1 = {}: arrests more often with ℓ'_T1 = ℓ_T1", equal.0),
                more_often(a, n_a, b, n_b, &pair_label(equal), &pair_label(longer)),
            ))
        })
        .collect()
}

/// A run of the extensile–contractile mixture: both activities non-zero, of their signs.
fn is_extensile_contractile(r: &CutRow) -> bool {
    r.zeta_extensile > 0.0 && r.zeta_contractile < 0.0
}

fn pair_label((threshold, new_length): (f64, f64)) -> String {
    format!("ℓ_T1 = {threshold}, ℓ'_T1 = {new_length}")
}

/// Fig. S10.
pub(super) struct T1Thresholds;

impl Experiment for T1Thresholds {
    fn name(&self) -> &'static str {
        "s10"
    }
    fn caption(&self) -> &'static str {
        "T1 thresholds: for the four (ℓ_T1, ℓ'_T1) pairs, SI at t_end vs ζe (ζc = −0.4) and vs ζc (ζe = 0.1), hollow \
         where motion arrested, and the MSD of pure tissues and of the mixture's two types"
    }
    fn scale_note(&self, s: Scale) -> String {
        let f = fig1::scale(s);
        format!(
            "{} cells, t_end = {}, {} replicates per point and pair — {}",
            f.run.cells(),
            f.run.t_end,
            f.run.replicates,
            why(s, "Fig. 1's and Fig. 2's reduced scale (module doc)")
        )
    }
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<Planned> {
        let n = fig1::scale(s).run.replicates(seeds);
        let points = cut_points(s);
        PAIRS
            .iter()
            .flat_map(|&pair| {
                let cuts = points
                    .iter()
                    .flat_map(move |&p| Planned::replicates(n, move |r| mixture_run(s, pair, p, r)));
                let tissues = (0..fig2::TISSUES.len())
                    .flat_map(move |k| Planned::replicates(n, move |r| tissue_run(s, pair, k, r)));
                cuts.chain(tissues).collect::<Vec<_>>()
            })
            .collect()
    }
    fn drawn(&self, _: &[Planned]) -> Vec<usize> {
        Vec::new()
    }
    /// Replicate 0 of the showcase mixture under the last pair (the smallest thresholds,
    /// the one furthest from Fig. 1's runs); the default pair's runs are Fig. 1's and
    /// Fig. 2's, which their own spot checks re-simulate.
    fn spot_checks(&self, s: Scale, plan: &[Planned]) -> Vec<usize> {
        let probe = mixture_run(s, PAIRS[3], fig1::SHOWCASE, 0);
        spot_of(plan, &probe)
    }
}

impl Figure for T1Thresholds {
    type Rows = ThresholdRows;
    fn rows(&self, _: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Self::Rows> {
        let c = run.config();
        let replicate = plan[index].replicate;
        if c.msd_t0 == 0.0 {
            // A cut's mixture: its SI, and whether it still moves over the last third.
            let si = MixtureRow::of(FAMILY, run, replicate, c.t_end);
            let msd_at = |t: f64| {
                let s = run
                    .samples
                    .iter()
                    .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
                    .expect("a run has samples");
                s.msd
            };
            let row = CutRow {
                t1_threshold: c.t1_threshold,
                t1_new_length: c.t1_new_length,
                tissue: CUT.into(),
                zeta_extensile: c.zeta_first,
                zeta_contractile: c.zeta_second,
                replicate,
                seed: c.seed,
                n_cells: c.n_cells(),
                t_end: c.t_end,
                si_start: si.si_start,
                si_end: si.si_end,
                msd_change: msd_at(c.t_end) - msd_at(2.0 * c.t_end / 3.0),
                final_state_sha256: run.record.final_state_sha256.clone(),
            };
            return Ok(ThresholdRows {
                cuts: vec![row],
                ..ThresholdRows::default()
            });
        }
        let tissue = match c.initial {
            Initial::PureFirst => fig2::TISSUES[0].0,
            Initial::PureSecond => fig2::TISSUES[1].0,
            _ => MIXTURE_MSD,
        };
        let msd = fig2::msd_samples(run)
            .into_iter()
            .map(|(population, lag, msd)| MsdRow {
                t1_threshold: c.t1_threshold,
                t1_new_length: c.t1_new_length,
                tissue: tissue.into(),
                population: population.into(),
                zeta_extensile: c.zeta_first,
                zeta_contractile: c.zeta_second,
                replicate,
                seed: c.seed,
                n_cells: c.n_cells(),
                t_end: c.t_end,
                lag,
                msd,
                final_state_sha256: run.record.final_state_sha256.clone(),
            })
            .collect();
        Ok(ThresholdRows {
            msd,
            ..ThresholdRows::default()
        })
    }
    fn plot(&self, _: &[RunData], rows: &Self::Rows, svg: &Path) -> Result<()> {
        let (cuts, msd) = (&rows.cuts, &rows.msd);
        let pairs = pairs_present(cuts, msd);
        let replicates: Vec<usize> = cuts
            .iter()
            .map(|r| r.replicate)
            .chain(msd.iter().map(|r| r.replicate))
            .collect();
        let n = distinct(&replicates, |&r| r as f64).len();
        let si_plot = |versus_contractile: bool| LinePlot {
            title: if versus_contractile {
                format!("SI at t_end vs ζc, ζe = {CUT_ZETA_E} (± s.e. of {n}; hollow: arrested)")
            } else {
                format!("SI at t_end vs ζe, ζc = {CUT_ZETA_C} (± s.e. of {n}; hollow: arrested)")
            },
            x_label: if versus_contractile { "ζc" } else { "ζe" }.into(),
            y_label: "SI".into(),
            series: pairs
                .iter()
                .map(|&pair| {
                    let changes = si_cut(cuts, pair, versus_contractile, |r| r.msd_change);
                    Series {
                        hollow: changes.iter().map(|p| mean(&p.values) < ARRESTED).collect(),
                        ..mean_and_error(pair_label(pair), si_cut(cuts, pair, versus_contractile, |r| r.si_end))
                    }
                })
                .collect(),
            dotted_y: vec![0.5],
            dashed_x: Vec::new(),
            y_range: Some((0.4, 1.0)),
            log_axes: false,
            legend: Legend::UpperRight,
        };
        // One panel per tissue and population, one curve per pair (in the SI plots'
        // colours).
        let msd_plot = |title: &str, tissue: &str, population: &str| LinePlot {
            title: format!("{title}, t0 = t_end / 2 (mean ± s.e. of {n})"),
            x_label: "t − t0".into(),
            y_label: "MSD".into(),
            series: pairs
                .iter()
                .map(|&pair| mean_series(pair_label(pair), &msd_traces(msd, pair, tissue, population)))
                .collect(),
            dotted_y: Vec::new(),
            dashed_x: Vec::new(),
            y_range: None,
            log_axes: true,
            legend: Legend::UpperLeft,
        };
        let (pure_e, pure_c) = (fig2::TISSUES[0].0, fig2::TISSUES[1].0);
        panels(
            svg,
            &[
                vec![Panel::Line(si_plot(false)), Panel::Line(si_plot(true))],
                vec![
                    Panel::Line(msd_plot("MSD, pure extensile (ζ = 0.1)", pure_e, "extensile")),
                    Panel::Line(msd_plot("MSD, pure contractile (ζ = −0.4)", pure_c, "contractile")),
                ],
                vec![
                    Panel::Line(msd_plot("MSD, the mixture's extensile cells", MIXTURE_MSD, "extensile")),
                    Panel::Line(msd_plot(
                        "MSD, the mixture's contractile cells",
                        MIXTURE_MSD,
                        "contractile",
                    )),
                ],
            ],
        )
    }
    /// SI at t_end of every cut point under every pair: what claim 14's sorting parts
    /// read.
    fn compared(&self, rows: &Self::Rows) -> Option<Compared> {
        Some(Compared::of(
            "SI at t_end",
            rows.cuts.iter().map(|r| {
                let pair = pair_label((r.t1_threshold, r.t1_new_length));
                (
                    format!("{pair}: {}", point_name(r.zeta_extensile, r.zeta_contractile)),
                    r.si_end,
                )
            }),
        ))
    }
    fn judge(&self, rows: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
        let (rows, msd) = (&rows.cuts, &rows.msd);
        let threshold = 0.5 + fig1::WELL_ABOVE;
        let present = pairs_present(rows, msd);
        let parts = present
            .iter()
            .copied()
            .map(|pair| {
                let points = all_cut_points(rows, pair);
                let named: Vec<(String, &Point)> = points.iter().map(|(n, p)| (n.clone(), p)).collect();
                ClaimPart::of(pair_label(pair), some_named_at_least(&named, threshold))
            })
            .chain(arrests_more_often(rows, &present))
            .collect();
        Ok(vec![Claim::from_parts(
            "14",
            CLAIM_14,
            format!(
                "per (ℓ_T1, ℓ'_T1) pair, over independent replicates: at some point of its two cuts (ζe = {CUT_ZETA_E} \
                 over ζc, ζc = {CUT_ZETA_C} over ζe) SI at t_end (mean over the final fifth) has its one-sided lower \
                 bound (2.5 % / points, Bonferroni over the cuts' points) at least {threshold}; and for each ℓ_T1, \
                 the cuts' runs of the extensile–contractile mixture (ζe > 0 and ζc < 0) under ℓ'_T1 = ℓ_T1 arrest \
                 (MSD change over the last third below {ARRESTED}) more often than those under ℓ'_T1 = 1.1 ℓ_T1: \
                 PASS when Fisher's one-sided exact test on the counts of arrested runs says so at 2.5 %, FAIL when \
                 it says the reverse, UNDECIDED otherwise"
            ),
            parts,
        )])
    }
}

/// Claim 14 as the paper states it (judged in [`T1Thresholds`]'s `judge`).
pub(super) static CLAIM_TEXT_14: ClaimText = ClaimText {
    id: "14",
    title: "the T1 thresholds",
    words: &[
        Quote {
            place: "Supplement, Sec. II",
            words: "The qualitative results remain similar for all four combinations and extensile-contractile \
                    phase separation always takes place for appropriate activities.",
        },
        Quote {
            place: "Supplement, Sec. II",
            words: "In particular, for the cases where ℓT1 = ℓ'T1, motion in the extensile-contractile mixture more \
                    often arrests over time at some lower activity magnitudes.",
        },
    ],
    judged_by: &["s10"],
    reading: "\"Phase separation always takes place for appropriate activities\" is read, per pair, as some point \
              of Fig. 1's two cuts through the showcase point with SI at t_end well above 0.5 (lower bound at least \
              0.65, Bonferroni over the cuts' points); \"more often arrests\" as more of the cuts' runs of the \
              extensile–contractile mixture (ζe > 0 and ζc < 0) arrested (MSD change over the last third of the run \
              below 0.001) under ℓ'T1 = ℓT1 than under ℓ'T1 = 1.1 ℓT1, by Fisher's one-sided exact test at 2.5 % \
              (counts over all those activities, not only the lower ones: weaker than the words' \"at some lower \
              activity magnitudes\" in where it looks, stricter in asking it of the counts). Until December 2026 \
              every cut run was counted, the ζe = 0 ones (which make no T1s and never move) and the \
              extensile–passive ζc = 0 ones included, against the words' \"extensile-contractile mixture\" and \
              \"over time\"; corrected on a review's reading of the words, with the verdict UNDECIDED before and \
              after. \"The qualitative results remain similar\" — claims 2–4 under each pair — \
              is not judged yet.",
    scale_checks: "Within its runs: read as if they had ended at 2×10⁴ or 2.5×10⁴, the sorting part passes for \
                   every pair (docs/SCALES.md, \"T1 thresholds\"). The paper's 6×10⁵ is not checked.",
    deviations: "The paper repeats Figs. 1(d),(e) and 2 in full for each pair (its text says \"Figs. 1(e),(f)\", \
                 a slip: Fig. 1 has no panel (f), and the Fig. S10 caption plots SI against each activity, Fig. \
                 1(d),(e)'s content); here Fig. 1's two cuts through the showcase point and Fig. 2's tissues. The arrest threshold 0.001 is the paper's, over the last third \
                 of a 20 times shorter run.",
};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::Verdict;

    fn cut(pair: (f64, f64), (ze, zc): (f64, f64), replicate: usize, msd_change: f64) -> CutRow {
        CutRow {
            t1_threshold: pair.0,
            t1_new_length: pair.1,
            tissue: CUT.into(),
            zeta_extensile: ze,
            zeta_contractile: zc,
            replicate,
            seed: 0,
            n_cells: 256,
            t_end: 3e4,
            si_start: 0.5,
            si_end: 0.7,
            msd_change,
            final_state_sha256: String::new(),
        }
    }

    /// Only the extensile–contractile mixture's runs are counted: the arrested runs at
    /// ζe = 0 (which never move) and at ζc = 0 (extensile–passive) are not that mixture.
    #[test]
    fn arrests_are_counted_in_the_extensile_contractile_mixture_only() {
        let (equal, longer) = ((0.01, 0.01), (0.01, 0.011));
        let mut rows = Vec::new();
        for r in 0..10 {
            for pair in [equal, longer] {
                rows.push(cut(pair, (0.0, -0.4), r, 0.0));
                rows.push(cut(pair, (0.1, -0.4), r, 1.0));
            }
            rows.push(cut(equal, (0.1, 0.0), r, 0.0));
        }
        let parts = arrests_more_often(&rows, &[equal, longer]);
        assert_eq!(parts.len(), 1);
        assert_eq!(parts[0].verdict, Verdict::Undecided, "{}", parts[0].numbers);
        assert!(parts[0].numbers.contains("0 of 10 runs"), "{}", parts[0].numbers);

        // Arrests in the mixture itself, under ℓ'_T1 = ℓ_T1 only: more often.
        for r in 0..10 {
            rows.push(cut(equal, (0.05, -0.4), r, 0.0));
            rows.push(cut(longer, (0.05, -0.4), r, 1.0));
        }
        let parts = arrests_more_often(&rows, &[equal, longer]);
        assert_eq!(parts[0].verdict, Verdict::Pass, "{}", parts[0].numbers);
        assert!(parts[0].numbers.contains("10 of 20 runs"), "{}", parts[0].numbers);
    }
}
