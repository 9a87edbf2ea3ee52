//! Reproduces Fig. 3, the contractile cluster: a cluster of 64 contractile cells (the
//! 64 nearest the box centre) in an extensile bulk. fig3a: the largest contractile
//! cluster at t_end for (ζe, ζc) = (0.1, −0.1), (0.4, −0.1), (0.4, −0.8), its cells
//! coloured and the rest pale; fig3b, fig3c: the largest cluster's size vs t at ζe = 0.2
//! and 0.4, one curve per ζc, mean ± standard error over replicates; fig3d: the heat map
//! of the size at t_end over (ζe, ζc), one run per point as in the paper.
//!
//! Claim 5, judged in fig3b (its curve) and fig3c (its curve, and the comparison with
//! fig3b's, whose runs it shares), each over independent replicates (distinct seeds,
//! distinct tissues). A run's *size at t_end* is its largest cluster's mean over the
//! run's final fifth, its *mean size* the average over the whole run (the sooner the
//! cluster breaks up, the smaller):
//! - "stays larger with larger |ζc|": along each ζe's curve, the size at t_end rises with
//!   |ζc| (stats::rising: the whole-curve trend above zero and no significant reversal
//!   of a step, Holm-corrected);
//! - "breaks up faster with larger ζe": at each ζc, the mean size at ζe = 0.4 is below
//!   that at ζe = 0.2 (95 % interval of the difference above zero).
//!
//! fig3a is the paper's own: 1024 cells (32 × 32) to t = 5×10⁴, replicate 0 of each
//! point (three runs of 5–9 CPU-minutes here), at every scale but smoke: at (0.4, −0.1)
//! its largest component has 5 cells, the paper's "only a few". The curves and the map
//! keep the paper's cluster (64 cells) and fig3a's time (t_end = 5×10⁴), half the paper's
//! 10⁵ (the full scale runs them to 10⁵), and reduce the tissue to 256 cells (16 × 16),
//! with 4 replicates per point (the paper: 10); the map is read at the curves' t_end, so
//! that it shares their runs. A 256-cell tissue holds the cluster at a quarter of its
//! cells (the paper's: a sixteenth), so fragments meet again sooner: the broken-up sizes
//! are larger than in the paper's box (at (0.4, −0.1), 48 cells in replicate 0 at 256
//! cells, against fig3a's 5 at 1024). Shorter runs would judge less: in a probe at ζe = 0.2, ζc = −0.1
//! the cluster still held 61 of its 64 cells at t = 3×10⁴.
//!
//! The check at the paper's tissue size (`figure fig3b|fig3c --scale larger`, 1024 cells
//! to 5×10⁴, 3 replicates per point; figures/checks/): every part passes as at 256 cells,
//! with larger contrasts, but one: at ζc = −0.8 the mean size at ζe = 0.2 exceeds that at
//! 0.4 by 13.5 ± 5.3 cells (256 cells: 2.6 ± 0.5), an interval that with 3 replicates
//! still reaches below 0 (FAIL). The check at the paper's time (`--scale longer`, 256
//! cells to 10⁵, 4 replicates per point) passes every part, that one included.
//! docs/SCALES.md: "Fig. 3".

use super::cluster::{cluster_rows, compared_sizes, final_curve, size_plot, traces, ClusterRow};
use super::curves::{mean_series, point, Trace};
use super::paper::{ClaimText, Quote};
use super::scales::{self, PerScale, RunScale, CLUSTER_REDUCED, CLUSTER_SMOKE, NO_CLAIM};
use super::snapshot::{cell_rows, final_cluster_panel, tissue_of, CellRow};
use super::stats::{exceeds, rising};
use super::sweep::{distinct, MixtureSweep};
use super::{spot_where, Check, Claim, ClaimPart, Compared, Experiment, Figure, Planned, Scale, Tabled};
use crate::error::Result;
use crate::jobs::RunData;
use crate::measure::largest_cluster_cells;
use crate::plot::{heat_map, line_plot, panels, HeatMap, Panel, Series};
use crate::run::initial::Initial;
use crate::run::RunConfig;
use crate::tissue::CellType;
use std::path::Path;

const FAMILY: &str = "fig3";
/// The contractile activities of the curves and the map.
const ZETA_C: &[f64] = &[0.0, -0.1, -0.2, -0.4, -0.8];
/// fig3b's and fig3c's extensile activity.
const ZETA_E_B: f64 = 0.2;
const ZETA_E_C: f64 = 0.4;
/// The map's rows.
const MAP_ZETA_E: &[f64] = &[0.1, 0.2, 0.4, 0.8];
/// fig3a's panels.
const SNAPSHOTS: [(f64, f64); 3] = [(0.1, -0.1), (0.4, -0.1), (0.4, -0.8)];

pub(super) const CLAIM_5: &str =
    "a contractile cluster in an extensile bulk stays larger with larger |ζc| and breaks up faster with larger ζe";

/// fig3b–d's runs, the curves and the map (the paper runs them to 10⁵ and reads its map
/// there).
const CURVES: PerScale<RunScale> = PerScale {
    smoke: CLUSTER_SMOKE,
    reduced: CLUSTER_REDUCED,
    full: RunScale {
        lattice: [32, 32],
        t_end: 1e5,
        replicates: 10,
        ..CLUSTER_REDUCED
    },
    // fig3b's and fig3c's curves at 1024 cells.
    larger: CLUSTER_REDUCED.larger(),
    longer: CLUSTER_REDUCED.longer(),
};

/// fig3a's runs, replicate 0 of each point: the paper's tissue and time (it reads its
/// panels at 5×10⁴) at every scale but smoke, so that the panels show the paper's story
/// (a smaller box lets a broken cluster's fragments meet again).
const PAPER_TISSUE: RunScale = RunScale {
    lattice: [32, 32],
    ..CLUSTER_REDUCED
};
const SNAPSHOT_RUNS: PerScale<RunScale> = PerScale {
    smoke: CLUSTER_SMOKE,
    reduced: PAPER_TISSUE,
    full: PAPER_TISSUE,
    larger: PAPER_TISSUE.larger(),
    longer: PAPER_TISSUE.longer(),
};

/// The cluster runs of `points` at run scale `p` (`seeds` overrides the replicates).
fn sweep(p: RunScale, seeds: Option<usize>, points: Vec<(f64, f64)>) -> MixtureSweep {
    MixtureSweep {
        family: FAMILY,
        base: RunConfig {
            initial: Initial::Cluster,
            ..p.config()
        },
        points,
        replicates: p.replicates(seeds),
        first_replicate: p.first_replicate,
    }
}

/// One ζe's curves: every ζc, with replicates.
fn curve_runs(s: Scale, seeds: Option<usize>, ze: f64) -> Vec<Planned> {
    sweep(CURVES.at(s), seeds, MixtureSweep::grid(&[ze], ZETA_C)).runs()
}

/// The position of the run of `point`, replicate 0, in a plan.
fn position(plan: &[Planned], (ze, zc): (f64, f64)) -> Vec<usize> {
    spot_where(plan, |c| c.zeta_first == ze && c.zeta_second == zc)
}

fn rule(faster: bool) -> String {
    let common = "over independent replicates; a run's size at t_end is its largest contractile cluster's mean over \
                  the final fifth of the run, its mean size the average over the whole run: along the curve, the size \
                  at t_end rises with |ζc| (whole-curve trend's 95 % interval above 0, no step significantly reversed, \
                  Holm)";
    if faster {
        format!(
            "{common}; and at each ζc the mean size at ζe = {ZETA_E_C} is below that at ζe = {ZETA_E_B} (95 % interval \
             of the difference above 0; fig3b's runs)"
        )
    } else {
        format!("{common} (this panel's curve; fig3c judges the other, and the comparison of the two)")
    }
}

fn larger_with_contractility(rows: &[ClusterRow], ze: f64) -> ClaimPart {
    ClaimPart::of(
        format!("ζe = {ze}: larger with |ζc|"),
        rising(&final_curve(rows, ze, ZETA_C), "|ζc|"),
    )
}

fn faster_with_extensility(rows: &[ClusterRow], zc: f64) -> ClaimPart {
    let at = |ze: f64| point(&traces(rows, ze, zc), ze, Trace::run_mean);
    ClaimPart::of(
        format!("ζc = {zc}: faster at ζe = {ZETA_E_C}"),
        exceeds(
            &at(ZETA_E_C),
            &at(ZETA_E_B),
            0.0,
            &format!("mean size at ζe = {ZETA_E_B} − at ζe = {ZETA_E_C}"),
        ),
    )
}

/// fig3a: the three panels' largest clusters.
struct Snapshots;

/// fig3b or fig3c: the largest cluster vs t at one ζe.
struct Curves {
    zeta_e: f64,
}

/// fig3d: the map of the size at t_end.
struct Map;

const FIG3B: Curves = Curves { zeta_e: ZETA_E_B };
const FIG3C: Curves = Curves { zeta_e: ZETA_E_C };

pub(super) fn experiments() -> Vec<&'static dyn Tabled> {
    vec![&Snapshots, &FIG3B, &FIG3C, &Map]
}

fn base_note(lattice: [usize; 2]) -> String {
    format!(
        "{} cells, a 64-cell contractile cluster at the centre",
        lattice[0] * lattice[1]
    )
}

fn why(s: Scale) -> &'static str {
    match s {
        Scale::Full => "the paper's sizes, times and repeats",
        _ => scales::why(
            s,
            "1/4 the cells, the paper's cluster, and fig3a's time 5×10⁴ for every panel (the paper runs the curves \
             and the map to 10⁵); docs/SCALES.md and the larger check say why it judges claim 5",
        ),
    }
}

impl Experiment for Snapshots {
    fn name(&self) -> &'static str {
        "fig3a"
    }
    fn caption(&self) -> &'static str {
        "the largest contractile cluster at t_end from a 64-cell contractile cluster, for (ζe, ζc) = (0.1, −0.1), \
         (0.4, −0.1), (0.4, −0.8)"
    }
    fn scale_note(&self, s: Scale) -> String {
        let p = SNAPSHOT_RUNS.at(s);
        let why = match s {
            Scale::Reduced => {
                "the paper's tissue, cluster and time, so that the broken cluster's fragments do not meet again as \
                 they do in fig3b–d's 256 cells"
            }
            _ => why(s),
        };
        format!(
            "{}, t_end = {}, replicate 0 of each point — {why}",
            base_note(p.lattice),
            p.t_end,
        )
    }
    fn runs(&self, s: Scale, _: Option<usize>) -> Vec<Planned> {
        let sw = sweep(SNAPSHOT_RUNS.at(s), None, SNAPSHOTS.to_vec());
        SNAPSHOTS.iter().map(|&p| sw.planned(p, 0)).collect()
    }
    fn check(&self) -> Check {
        Check::None(NO_CLAIM)
    }
    /// The (0.1, −0.1) snapshot, the cheapest of the three at 1024 cells (the fewest
    /// T1s: 316 s against 506 and 520 s on one core here).
    fn spot_checks(&self, _: Scale, plan: &[Planned]) -> Vec<usize> {
        position(plan, SNAPSHOTS[0])
    }
}

impl Figure for Snapshots {
    type Rows = Vec<CellRow>;
    fn rows(&self, _: Scale, _: &[Planned], _: usize, run: &RunData) -> Result<Self::Rows> {
        let tissue = tissue_of(run, &run.final_state)?;
        let cluster = largest_cluster_cells(&tissue, CellType::SECOND);
        Ok(cell_rows(&tissue, run.final_state.time, Some(&cluster)))
    }
    fn plot(&self, runs: &[RunData], _: &Self::Rows, svg: &Path) -> Result<()> {
        let tissues = runs
            .iter()
            .map(|r| tissue_of(r, &r.final_state))
            .collect::<Result<Vec<_>>>()?;
        let row: Vec<Panel> = tissues
            .iter()
            .zip(runs)
            .map(|(t, r)| final_cluster_panel(t, r, ["ζe", "ζc"]))
            .collect();
        panels(svg, &[row])
    }
    fn judge(&self, _: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
        Ok(vec![])
    }
}

impl Experiment for Curves {
    fn name(&self) -> &'static str {
        if self.zeta_e == ZETA_E_B {
            "fig3b"
        } else {
            "fig3c"
        }
    }
    fn caption(&self) -> &'static str {
        if self.zeta_e == ZETA_E_B {
            "the largest contractile cluster vs t at ζe = 0.2, one curve per ζc, mean ± s.e. over replicates"
        } else {
            "the largest contractile cluster vs t at ζe = 0.4, one curve per ζc, mean ± s.e. over replicates (pale: \
             ζe = 0.2)"
        }
    }
    fn scale_note(&self, s: Scale) -> String {
        let p = CURVES.at(s);
        format!(
            "{}, t_end = {}, ζc ∈ {ZETA_C:?}, {} replicates per point{} — {}",
            base_note(p.lattice),
            p.t_end,
            p.replicates,
            if self.zeta_e == ZETA_E_C {
                " (and fig3b's runs, for the comparison)"
            } else {
                ""
            },
            why(s)
        )
    }
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<Planned> {
        let mut plan = curve_runs(s, seeds, self.zeta_e);
        if self.zeta_e == ZETA_E_C {
            plan.extend(curve_runs(s, seeds, ZETA_E_B));
        }
        plan
    }
    /// Time matters here: the cluster breaks up over the run, and twice the reduced
    /// time is the paper's for these curves (10⁵).
    fn longer(&self) -> Check {
        Check::Made
    }
    fn drawn(&self, _: &[Planned]) -> Vec<usize> {
        Vec::new()
    }
    /// A ζe = 0.2 run (fig3b's; fig3c's plan holds it too): one re-simulation for both.
    fn spot_checks(&self, _: Scale, plan: &[Planned]) -> Vec<usize> {
        position(plan, (ZETA_E_B, -0.4))
    }
}

impl Figure for Curves {
    type Rows = Vec<ClusterRow>;
    fn rows(&self, _: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Self::Rows> {
        Ok(cluster_rows(plan, index, run))
    }
    fn plot(&self, _: &[RunData], rows: &Self::Rows, svg: &Path) -> Result<()> {
        let mut series = Vec::new();
        for &zc in ZETA_C {
            if self.zeta_e == ZETA_E_C {
                // The same ζc at ζe = 0.2, pale, in this curve's colour.
                series.push(Series {
                    faint: true,
                    ..mean_series(String::new(), &traces(rows, ZETA_E_B, zc))
                });
            }
            let ts = traces(rows, self.zeta_e, zc);
            series.push(mean_series(format!("ζc = {zc} (n = {})", ts.len()), &ts));
        }
        let r = &rows[0];
        line_plot(
            svg,
            &size_plot(
                format!(
                    "largest contractile cluster, ζe = {}, {} cells{}",
                    self.zeta_e,
                    r.n_cells,
                    if self.zeta_e == ZETA_E_C {
                        " (pale: ζe = 0.2)"
                    } else {
                        ""
                    }
                ),
                series,
                r.cluster_cells,
            ),
        )
    }
    fn compared(&self, rows: &Self::Rows) -> Option<Compared> {
        Some(compared_sizes(rows))
    }
    fn judge(&self, rows: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
        let mut parts = vec![larger_with_contractility(rows, self.zeta_e)];
        if self.zeta_e == ZETA_E_C {
            parts.extend(ZETA_C.iter().map(|&zc| faster_with_extensility(rows, zc)));
        }
        Ok(vec![Claim::from_parts(
            "5",
            CLAIM_5,
            rule(self.zeta_e == ZETA_E_C),
            parts,
        )])
    }
}

impl Experiment for Map {
    fn name(&self) -> &'static str {
        "fig3d"
    }
    fn caption(&self) -> &'static str {
        "heat map of the largest contractile cluster at t_end over (ζe, ζc), from a 64-cell contractile cluster, one \
         run per point"
    }
    fn scale_note(&self, s: Scale) -> String {
        format!(
            "{}, t_end = {}, ζe ∈ {MAP_ZETA_E:?} × ζc ∈ {ZETA_C:?}, one run per point (replicate 0; the paper's \
             single runs; claim 5 is judged with replicates in fig3b/fig3c) — {}",
            base_note(CURVES.at(s).lattice),
            CURVES.at(s).t_end,
            match s {
                Scale::Reduced => "1/4 the cells, t_end that of the curves (the paper: 10⁵), so the runs are theirs",
                _ => why(s),
            }
        )
    }
    fn runs(&self, s: Scale, _: Option<usize>) -> Vec<Planned> {
        let sw = sweep(CURVES.at(s), None, MixtureSweep::grid(MAP_ZETA_E, ZETA_C));
        sw.points.iter().map(|&p| sw.planned(p, 0)).collect()
    }
    fn check(&self) -> Check {
        Check::None(NO_CLAIM)
    }
    fn drawn(&self, _: &[Planned]) -> Vec<usize> {
        Vec::new()
    }
    fn spot_checks(&self, _: Scale, plan: &[Planned]) -> Vec<usize> {
        position(plan, (ZETA_E_B, -0.4))
    }
}

impl Figure for Map {
    type Rows = Vec<ClusterRow>;
    fn rows(&self, _: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Self::Rows> {
        Ok(cluster_rows(plan, index, run))
    }
    fn plot(&self, _: &[RunData], rows: &Self::Rows, svg: &Path) -> Result<()> {
        let zes = distinct(rows, |r| r.zeta_bulk);
        let strengths: Vec<f64> = ZETA_C.iter().map(|z| z.abs()).collect();
        let values: Vec<Vec<f64>> = zes
            .iter()
            .map(|&ze| {
                ZETA_C
                    .iter()
                    .map(|&zc| traces(rows, ze, zc).first().map_or(f64::NAN, Trace::final_mean))
                    .collect()
            })
            .collect();
        let r = &rows[0];
        heat_map(
            svg,
            &HeatMap {
                title: format!(
                    "largest contractile cluster at t_end = {} ({} cells, one run per point)",
                    rows.iter().map(|r| r.t).fold(0.0, f64::max),
                    r.n_cells
                ),
                x_label: "|ζc|".into(),
                y_label: "ζe".into(),
                xs: strengths,
                ys: zes,
                values,
                range: (0.0, r.cluster_cells as f64),
                colour_label: "cells".into(),
                marks: Vec::new(),
                marks_label: String::new(),
            },
        )
    }
    fn judge(&self, _: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
        Ok(vec![])
    }
}

/// Claim 5 as the paper states it (judged in fig3b and fig3c).
pub(super) static CLAIM_TEXT_5: ClaimText = ClaimText {
    id: "5",
    title: "a contractile cluster: held by |ζc|, broken by ζe",
    words: &[
        Quote {
            place: "Results",
            words: "This shows that while a higher extensile activity aids in breaking the cluster apart, a higher \
                    magnitude of contractile activity holds the cluster together better, suggesting an effective \
                    attraction between contractile cells. This is also supported by Figs. 3(b),(c), which show how \
                    the average size of the largest cluster of connected contractile cells changes over time for \
                    different extensile and contractile activities …",
        },
        Quote {
            place: "Results",
            words: "First selecting ζc = −0.1 for the cluster and ζe = 0.1 for the bulk, we find that the majority of \
                    the contractile cells remain connected over time. However, if extensile activity is increased to \
                    ζe = 0.4, the cluster no longer remains connected and its largest component at t = 5×10⁴ only \
                    has a few cells.",
        },
    ],
    judged_by: &["fig3b", "fig3c"],
    reading: "\"Holds the cluster together better\" is read as the size at t_end (the largest cluster's mean over \
              the final fifth) rising with |ζc| along each ζe's curve; \"aids in breaking the cluster apart\" as a \
              smaller mean size over the run at ζe = 0.4 than at 0.2, at each ζc (the sooner it breaks up, the \
              smaller). The fig3a snapshots' sentences are shown, not judged: they are single runs, as \
              the paper's (their numbers are below).",
    scale_checks: "The longer check runs the curves to the paper's time for them, 10⁵ (256 cells, 4 replicates of \
                   seeds of their own). At 1024 cells the ζc = −0.8 contrast of \"faster at ζe = 0.4\" is larger than \
                   at 256 cells, but with 3 replicates its interval still reaches below 0 (docs/SCALES.md, \"Fig. \
                   3\").",
    deviations: "The paper runs the clusters to t = 10⁵ and reads Fig. 3(a) at 5×10⁴ and Fig. 3(d) at 10⁵; here \
                 fig3a is the paper's (1024 cells to 5×10⁴, one run per point: at (0.1, −0.1) 63 of the 64 \
                 contractile cells stay in the largest component, \"the majority\", and at (0.4, −0.1) it has 5 \
                 cells, \"only a few\"), while fig3b–d's cluster runs are 256 cells and end at 5×10⁴, half the paper's \
                 time, and fig3d is read there. In 256 cells the broken cluster's fragments meet again (at (0.4, \
                 −0.1) dozens of cells stay connected), so fig3b–d's broken-up sizes are larger than the paper's; \
                 the claim is judged on the ordering, which the 1024-cell check keeps.",
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reduced_plans_share_their_runs_and_fig3c_holds_fig3b_s() {
        let s = Scale::Reduced;
        let b = super::super::configs(&FIG3B.runs(s, None));
        let c = super::super::configs(&FIG3C.runs(s, None));
        assert_eq!(b.len(), ZETA_C.len() * 4);
        assert_eq!(c.len(), 2 * b.len());
        assert_eq!(&c[b.len()..], &b[..], "fig3c ends with fig3b's runs");
        let map = super::super::configs(&Map.runs(s, None));
        let a = super::super::configs(&Snapshots.runs(s, None));
        for run in a.iter().chain(&b) {
            assert!(
                run.initial == Initial::Cluster && run.cluster_cells == 64,
                "every run starts from the 64-cell cluster"
            );
        }
        // At the reduced scale the map reads the curves' t_end: its ζe = 0.2 and 0.4 rows
        // are the curves' replicate 0. The snapshots are the paper's 1024 cells, their own
        // runs, with the seeds of the same points' replicate 0.
        for run in map.iter().filter(|r| [ZETA_E_B, ZETA_E_C].contains(&r.zeta_first)) {
            assert!(b.contains(run) || c.contains(run));
        }
        assert_eq!(a.len(), SNAPSHOTS.len());
        for run in &a {
            assert_eq!((run.lattice, run.t_end), ([32, 32], 5e4));
            let twin = map
                .iter()
                .chain(&c)
                .find(|r| (r.zeta_first, r.zeta_second) == (run.zeta_first, run.zeta_second));
            assert!(twin.is_some_and(|r| r.lattice == [16, 16] && r.t_end == run.t_end));
        }
        // Distinct seeds for distinct replicates.
        let mut seeds: Vec<u64> = c.iter().map(|r| r.seed).collect();
        seeds.sort_unstable();
        seeds.dedup();
        assert_eq!(seeds.len(), c.len());
        // At full scale the curves and the map run to the paper's 10⁵ (sharing runs), the
        // snapshots to 5×10⁴ (their own runs).
        assert!(Map.runs(Scale::Full, None).iter().all(|r| r.config.t_end == 1e5));
        assert!(FIG3B.runs(Scale::Full, None).iter().all(|r| r.config.t_end == 1e5));
        assert!(Snapshots.runs(Scale::Full, None).iter().all(|r| r.config.t_end == 5e4));
    }
}
