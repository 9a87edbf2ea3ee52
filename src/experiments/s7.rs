//! Reproduces Fig. S7, the passive energy of sorted and mixed tissues: the fig1 mixture's
//! two populations (ζe = 0.1, ζc = −0.4, half the cells each) from four starts — a random
//! mix (Fig. 1's runs of the point), two parallel stripes, a contractile disk in an
//! extensile bulk, and an extensile disk in a contractile bulk (the disks are the n/2
//! cells nearest the box centre). The figure: each start at t = 0 and at t_end
//! (replicate 0), and SI(t) and the passive energy per cell e_VM(t) / N, mean ±
//! standard error over replicates.
//!
//! Claim 11, "a tissue that starts separated has a higher passive energy than one that
//! starts mixed, and the mixed one's passive energy rises as it sorts", judged over
//! independent replicates (distinct seeds, so distinct tissues). Every start begins from
//! the same perturbed hexagonal lattice, whose energy does not depend on which cell is
//! which; the activities then deform the cells within about 10³ time units (e_VM / N
//! rises from 0.8×10⁻³ to 3.6×10⁻³ by t = 10³ in every start), so every window below
//! starts after the first tenth of the run ([`ONSET`]):
//! - for each separated start, e_VM / N averaged over the run after the onset
//!   (t ≥ t_end/10) exceeds the mixed start's (Welch, 95 % interval of the difference
//!   above 0);
//! - the mixed start's e_VM / N rises: its mean over the run's final fifth less its mean
//!   over the fifth after the onset (t_end/10 … 3 t_end/10), paired per run, has its 95 %
//!   interval above 0; the same change in the stripes start, which stays sorted, is
//!   given beside it for comparison;
//! - and it rises by more than the stripes start's (the control for the drift every
//!   start shares; fixed in December 2026 before it was judged): Welch, 95 % interval of
//!   the mixed start's change less the stripes start's above 0;
//! - and the mixed start sorts over those same windows: SI's change, paired per run,
//!   has its 95 % interval above 0.
//!
//! The reduced scale is Fig. 1's: 256 cells (16 × 16), t_end = 3×10⁴, 10 replicates per
//! start — fig1c's 10 runs of the point are the mixed start's (the paper: 1024 cells,
//! 6×10⁵, 20 runs). The checks (`--scale larger`, 3 replicates; `--scale longer`, 256
//! cells to 6×10⁴, 10 replicates) fail two parts each: every estimate keeps its sign,
//! but at 1024 cells the mixed start's rise is not resolved, and by 6×10⁴ the mixed
//! tissue has sorted nearly as far as the separated starts, so the contractile disk's
//! excess and the mixed start's own rise are not resolved. With 8 replicates per start at
//! 1024 cells (`figure s7 --scale larger --seeds 8`, `figures/larger-seeds-8/`) the rise
//! is still not resolved: the separated starts' excess is resolved at about half to
//! two thirds of the reduced scale's size, the mixed start's rise is about 0.4 of it
//! (docs/SCALES.md, "Passive energy"). The paper's 6×10⁵ is not checked.

use super::curves::{mean_series, traces_of, Trace};
use super::fig1::{self, SHOWCASE};
use super::paper::{ClaimText, Quote};
use super::scales::why;
use super::snapshot::tissue_of;
use super::stats::{at_least, exceeds, Point};
use super::sweep::{mixture_point, FINAL_WINDOW};
use super::table::Record;
use super::{Check, Claim, ClaimPart, Compared, Experiment, Figure, Planned, Scale};
use crate::error::{Error, Result};
use crate::jobs::RunData;
use crate::measure::segregation_index;
use crate::plot::{panels, Legend, LinePlot, Panel, Snapshot};
use crate::run::initial::Initial;
use crate::run::RunConfig;
use serde::{Deserialize, Serialize};
use std::path::Path;

const FAMILY: &str = "s7";
/// The first fraction of a run, left out of every window: the onset of activity, in
/// which the regular lattice's cells take their active shapes whatever the start.
const ONSET: f64 = 0.1;
/// e_VM / N is tabulated and judged in units of 10⁻³ (a cell's share is a few 10⁻³).
const ENERGY_UNIT: f64 = 1e-3;

const CLAIM_11: &str = "a tissue that starts separated has a higher passive energy than one that starts mixed, \
     and the mixed one's passive energy rises as it sorts (sorting is not driven by the passive energy)";

/// One of the four starts.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Start {
    Mixed,
    Stripes,
    ContractileDisk,
    ExtensileDisk,
}

const STARTS: [Start; 4] = [
    Start::Mixed,
    Start::Stripes,
    Start::ContractileDisk,
    Start::ExtensileDisk,
];

impl Start {
    /// The start of a run of s7's (what [`Start::run`] made it), read from its config.
    fn of(run: &RunData) -> Result<Start> {
        let c = run.config();
        let swapped = (SHOWCASE.1, SHOWCASE.0);
        match (c.initial, (c.zeta_first, c.zeta_second)) {
            (Initial::Mixture, _) => Ok(Start::Mixed),
            (Initial::Stripes, _) => Ok(Start::Stripes),
            (Initial::Cluster, z) if z == SHOWCASE => Ok(Start::ContractileDisk),
            (Initial::Cluster, z) if z == swapped => Ok(Start::ExtensileDisk),
            _ => Err(Error::BadData {
                path: run.key.clone().into(),
                message: format!(
                    "not one of s7's starts: {:?} at {:?}",
                    c.initial,
                    (c.zeta_first, c.zeta_second)
                ),
            }),
        }
    }
    fn name(self) -> &'static str {
        match self {
            Start::Mixed => "mixed",
            Start::Stripes => "stripes",
            Start::ContractileDisk => "contractile disk",
            Start::ExtensileDisk => "extensile disk",
        }
    }

    /// Replicate `replicate` at a scale. The mixed start is Fig. 1's run of the point;
    /// the others have seeds of their own. A disk is the n/2 cells nearest the centre
    /// (`cluster` with half the cells); an extensile disk swaps the two activities, so
    /// that the disk (the second population) is the extensile one.
    fn run(self, s: Scale, replicate: usize) -> RunConfig {
        let fig1 = fig1::showcase_run(s, replicate);
        let half = fig1.n_cells() / 2;
        // The first population's ζ and the second's (the disk's, or the stripes').
        let (initial, cluster_cells, (first, second)) = match self {
            Start::Mixed => return fig1,
            Start::Stripes => (Initial::Stripes, fig1.cluster_cells, SHOWCASE),
            Start::ContractileDisk => (Initial::Cluster, half, SHOWCASE),
            Start::ExtensileDisk => (Initial::Cluster, half, (SHOWCASE.1, SHOWCASE.0)),
        };
        let point = format!("start={} {}", self.name(), mixture_point(first, second));
        RunConfig {
            initial,
            cluster_cells,
            zeta_first: first,
            zeta_second: second,
            seed: fig1::scale(s).run.seed(FAMILY, &point, replicate),
            ..fig1
        }
    }
}

fn replicates(s: Scale) -> usize {
    match s {
        Scale::Full => 20,
        Scale::Reduced | Scale::Larger | Scale::Longer => fig1::scale(s).showcase_replicates,
        Scale::Smoke => 3,
    }
}

/// One sample of one run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct EnergyRow {
    start: String,
    /// ζ of the first population (the bulk of a disk start) and of the second.
    #[serde(rename = "zeta_extensile")]
    zeta_first: f64,
    #[serde(rename = "zeta_contractile")]
    zeta_second: f64,
    replicate: usize,
    seed: u64,
    n_cells: usize,
    t_end: f64,
    t: f64,
    si: f64,
    /// e_VM / N in units of 10⁻³.
    energy_per_cell_e3: f64,
    final_state_sha256: String,
}

impl Record for EnergyRow {}

/// The traces of one start's runs of one measure, in replicate order.
fn traces(rows: &[EnergyRow], start: Start, value: fn(&EnergyRow) -> f64) -> Vec<Trace> {
    traces_of(
        rows.iter().filter(|r| r.start == start.name()),
        |r| r.replicate,
        |r| (r.t, value(r)),
    )
}

fn energy(r: &EnergyRow) -> f64 {
    r.energy_per_cell_e3
}

fn si(r: &EnergyRow) -> f64 {
    r.si
}

/// The replicates' means after the onset.
fn after_onset(traces: &[Trace]) -> Point {
    Point {
        x: 0.0,
        values: traces.iter().map(|t| t.window_mean(ONSET, 1.0)).collect(),
    }
}

/// The replicates' change from the fifth after the onset to the final fifth.
fn change(traces: &[Trace]) -> Point {
    Point {
        x: 0.0,
        values: traces
            .iter()
            .map(|t| t.window_mean(1.0 - FINAL_WINDOW, 1.0) - t.window_mean(ONSET, ONSET + FINAL_WINDOW))
            .collect(),
    }
}

/// Fig. S7.
pub(super) struct PassiveEnergy;

impl Experiment for PassiveEnergy {
    fn name(&self) -> &'static str {
        "s7"
    }
    fn caption(&self) -> &'static str {
        "four starts of the fig1 mixture (ζe = 0.1, ζc = −0.4): random mix, two stripes, a contractile disk, an \
         extensile disk; SI(t) and the passive energy e_VM(t) per cell"
    }
    fn scale_note(&self, s: Scale) -> String {
        let f = fig1::scale(s);
        format!(
            "{} cells, t_end = {}, {} replicates per start — {}",
            f.run.cells(),
            f.run.t_end,
            replicates(s),
            why(s, "Fig. 1's reduced scale (docs/SCALES.md: passive energy)")
        )
    }
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<Planned> {
        let n = seeds.unwrap_or(replicates(s));
        STARTS
            .iter()
            .flat_map(|&start| Planned::replicates(n, move |r| start.run(s, r)))
            .collect()
    }
    /// Time matters here: the mixed start's energy is judged on its rise over the run.
    fn longer(&self) -> Check {
        Check::Made
    }
    /// The first replicate of each start.
    fn drawn(&self, plan: &[Planned]) -> Vec<usize> {
        (0..plan.len()).filter(|&i| plan[i].replicate == 0).collect()
    }
    /// The fig1a/b run (the mixed start's replicate 0), Fig. 1's spot check too.
    fn spot_checks(&self, s: Scale, plan: &[Planned]) -> Vec<usize> {
        fig1::showcase_check(s, plan)
    }
}

impl Figure for PassiveEnergy {
    type Rows = Vec<EnergyRow>;
    fn rows(&self, _: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Self::Rows> {
        let start = Start::of(run)?;
        let c = run.config();
        let n_cells = c.n_cells();
        let rows: Vec<EnergyRow> = run
            .samples
            .iter()
            .map(|s| EnergyRow {
                start: start.name().into(),
                zeta_first: c.zeta_first,
                zeta_second: c.zeta_second,
                replicate: plan[index].replicate,
                seed: c.seed,
                n_cells,
                t_end: c.t_end,
                t: s.t,
                si: s.si,
                energy_per_cell_e3: s.energy / n_cells as f64 / ENERGY_UNIT,
                final_state_sha256: run.record.final_state_sha256.clone(),
            })
            .collect();
        Ok(rows)
    }
    fn plot(&self, runs: &[RunData], rows: &Self::Rows, svg: &Path) -> Result<()> {
        let mut shown = Vec::new();
        for r in runs {
            shown.push((
                Start::of(r)?,
                tissue_of(r, &r.initial_state)?,
                tissue_of(r, &r.final_state)?,
                r,
            ));
        }
        let title = |start: &Start, t: f64, si: f64| format!("{}, t = {t}, SI = {si:.3}", start.name());
        let row = |at_end: bool| -> Vec<Panel> {
            shown
                .iter()
                .map(|(start, initial, last, r)| {
                    let (tissue, t) = if at_end {
                        (last, r.final_state.time)
                    } else {
                        (initial, 0.0)
                    };
                    Panel::Tissue(Snapshot {
                        directors: false,
                        ..Snapshot::plain(tissue, title(start, t, segregation_index(tissue)))
                    })
                })
                .collect()
        };
        let series = |value: fn(&EnergyRow) -> f64| {
            STARTS
                .iter()
                .map(|&start| {
                    let ts = traces(rows, start, value);
                    mean_series(format!("{} (n = {})", start.name(), ts.len()), &ts)
                })
                .collect()
        };
        let r = &rows[0];
        let si_plot = LinePlot {
            title: format!("SI(t), {} cells, mean ± s.e.", r.n_cells),
            x_label: "t".into(),
            y_label: "SI".into(),
            series: series(si),
            dotted_y: vec![0.5],
            dashed_x: Vec::new(),
            y_range: Some((0.2, 1.0)),
            log_axes: false,
            legend: Legend::LowerLeft,
        };
        // The energy's axis spans the curves after the onset (the climb from the
        // lattice's energy would flatten them), with room below for the legend.
        let energies = series(energy);
        let after: Vec<f64> = energies
            .iter()
            .flat_map(|s| s.points.iter().filter(|p| p.0 >= ONSET * r.t_end).map(|p| p.1))
            .collect();
        let (lo, hi) = after.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
        let span = (hi - lo).max(1e-9);
        let energy_plot = LinePlot {
            title: format!(
                "passive energy per cell, {} cells, mean ± s.e. (axis: t ≥ {})",
                r.n_cells,
                ONSET * r.t_end
            ),
            x_label: "t".into(),
            y_label: "e_VM / N (10⁻³)".into(),
            series: energies,
            dotted_y: Vec::new(),
            dashed_x: Vec::new(),
            y_range: (!after.is_empty()).then_some((lo - 0.8 * span, hi + 0.1 * span)),
            log_axes: false,
            legend: Legend::LowerLeft,
        };
        let mut starts = row(false);
        starts.push(Panel::Line(si_plot));
        let mut ends = row(true);
        ends.push(Panel::Line(energy_plot));
        panels(svg, &[starts, ends])
    }
    /// Each start's e_VM per cell after the onset, what the claim's first three parts compare.
    fn compared(&self, rows: &Self::Rows) -> Option<Compared> {
        let points = STARTS
            .iter()
            .map(|&start| (start.name().to_string(), after_onset(&traces(rows, start, energy))))
            .filter(|(_, p)| p.n() >= 2)
            .collect();
        Some(Compared {
            what: "10³ e_VM/N after the onset",
            points,
        })
    }
    fn judge(&self, rows: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
        let mixed = after_onset(&traces(rows, Start::Mixed, energy));
        let mut parts: Vec<ClaimPart> = STARTS[1..]
            .iter()
            .map(|&start| {
                ClaimPart::of(
                    format!("{} above mixed", start.name()),
                    exceeds(
                        &mixed,
                        &after_onset(&traces(rows, start, energy)),
                        0.0,
                        &format!("10³ e_VM/N after the onset, {} − mixed", start.name()),
                    ),
                )
            })
            .collect();
        let mut rise = ClaimPart::of(
            "mixed: e_VM rises",
            at_least(&change(&traces(rows, Start::Mixed, energy)), 0.0),
        );
        rise.numbers = format!(
            "10³ e_VM/N final fifth − fifth after the onset: {}; stripes, for comparison: {}",
            rise.numbers,
            change(&traces(rows, Start::Stripes, energy)).describe()
        );
        parts.push(rise);
        parts.push(ClaimPart::of(
            "mixed: e_VM rises more than the stripes' (the drift every start shares)",
            exceeds(
                &change(&traces(rows, Start::Stripes, energy)),
                &change(&traces(rows, Start::Mixed, energy)),
                0.0,
                "10³ e_VM/N change, mixed − stripes",
            ),
        ));
        let mut sorts = ClaimPart::of(
            "mixed: SI rises meanwhile",
            at_least(&change(&traces(rows, Start::Mixed, si)), 0.0),
        );
        sorts.numbers = format!("SI final fifth − fifth after the onset: {}", sorts.numbers);
        parts.push(sorts);
        Ok(vec![Claim::from_parts(
            "11",
            CLAIM_11,
            format!(
                "over independent replicates, windows after the onset of activity (the first {ONSET} of the run left \
                 out): each separated start's e_VM per cell, averaged over the rest of the run, exceeds the mixed \
                 start's (Welch, 95 % interval of the difference above 0); the mixed start's e_VM per cell rises from \
                 the fifth after the onset to the final fifth (paired per run, 95 % interval above 0), and by more than \
                 the stripes start's over the same windows, the control for the drift every start shares (Welch, 95 % \
                 interval of the difference of the changes above 0); and its SI rises over the same windows"
            ),
            parts,
        )])
    }
}

/// Claim 11 as the paper states it (judged in [`PassiveEnergy`]'s `judge`).
pub(super) static CLAIM_TEXT_11: ClaimText = ClaimText {
    id: "11",
    title: "sorting is not driven by the passive energy",
    words: &[Quote {
        place: "Results",
        words: "For, e.g., the parameter set shown in Fig. 1(b), a system that starts out fully phase separated \
                    has a higher passive energy after the start of the simulation when compared to an initially \
                    mixed system. Moreover, as the mixed system phase separates at that set of parameters, its \
                    passive energy increases (Fig. S7). This indicates that the phase separation is not primarily \
                    driven by the passive contributions of the model.",
    }],
    judged_by: &["s7"],
    reading: "\"Higher passive energy after the start\" is read as each separated start's e_VM per cell, averaged \
              after the first tenth of the run, above the mixed start's; \"its passive energy increases\" as the \
              mixed start's e_VM per cell rising from the fifth after that onset to the final fifth, by more than \
              the stripes start's over the same windows (the control for the drift every start shares, added in \
              December 2026), while its SI rises.",
    scale_checks: "Runs twice as long (the longer check) have the reduced scale's signs, but the mixed tissue has \
                   sorted nearly as far as the separated starts by then and two contrasts are no longer resolved \
                   (docs/SCALES.md, \"Passive energy\"). In 1024 cells the separated starts stay above the mixed one \
                   and the mixed start's rise keeps its sign but is not resolved, with 3 replicates per start (the \
                   larger check) or 8 (`figure s7 --scale larger --seeds 8`, figures/larger-seeds-8/): the part \
                   \"mixed: e_VM rises\" FAILs there, as a two-outcome rule does when its interval reaches below 0. \
                   The paper's 6×10⁵ is not checked.",
    deviations: "The paper averages 20 runs per start; the reduced scale 10.",
};

#[cfg(test)]
mod tests {
    use super::super::Verdict::{Fail, Pass};
    use super::super::{Table, Tabled};
    use super::*;

    /// Ten replicates of each start sampled every 100 to t = 1000: e_VM / N (×10³) at
    /// `levels` per start plus `rise` × t / t_end for the mixed start (and
    /// `stripes_drift` × t / t_end for the stripes), SI from 0.6 up by `sorts`; a
    /// replicate-dependent wobble (of the level and of the slope) gives the spread.
    fn table(levels: [f64; 4], rise: f64, sorts: f64) -> Table {
        drifting(levels, rise, sorts, 0.0)
    }

    fn drifting(levels: [f64; 4], rise: f64, sorts: f64, stripes_drift: f64) -> Table {
        let mut rows = Vec::new();
        for (k, start) in STARTS.iter().enumerate() {
            for r in 0..10 {
                let wobble = 0.02 * (r as f64 - 4.5);
                for i in 0..=10 {
                    let f = i as f64 / 10.0;
                    let mixed = *start == Start::Mixed;
                    rows.push(EnergyRow {
                        start: start.name().into(),
                        zeta_first: 0.1,
                        zeta_second: -0.4,
                        replicate: r,
                        seed: r as u64,
                        n_cells: 256,
                        t_end: 1000.0,
                        t: 1000.0 * f,
                        si: if mixed {
                            0.6 + sorts * f * (1.0 + wobble) + wobble
                        } else {
                            0.9 + wobble
                        },
                        energy_per_cell_e3: levels[k]
                            + match start {
                                Start::Mixed => rise * f * (1.0 + wobble),
                                Start::Stripes => stripes_drift * f * (1.0 + wobble),
                                _ => 0.0,
                            }
                            + wobble,
                        final_state_sha256: String::new(),
                    });
                }
            }
        }
        Table::of(&rows)
    }

    fn verdicts(t: &Table) -> Vec<super::super::Verdict> {
        let claim = PassiveEnergy.judge_table(t, Path::new("(test)")).unwrap().remove(0);
        claim.parts.iter().map(|p| p.verdict).collect()
    }

    #[test]
    fn each_separated_start_must_lie_above_the_mixed_one_which_must_rise_as_it_sorts() {
        // Parts: stripes, contractile disk, extensile disk above mixed; mixed rises; more
        // than the stripes' drift; SI rises.
        assert_eq!(verdicts(&table([3.0, 3.5, 3.5, 3.5], 0.3, 0.2)), [Pass; 6]);
        // The extensile disk no higher than the mixed start: that part alone fails.
        assert_eq!(
            verdicts(&table([3.0, 3.5, 3.5, 3.0], 0.3, 0.2)),
            [Pass, Pass, Fail, Pass, Pass, Pass]
        );
        // A mixed start whose energy and SI drift down a little.
        assert_eq!(
            verdicts(&table([3.0, 3.5, 3.5, 3.5], -0.05, -0.05)),
            [Pass, Pass, Pass, Fail, Fail, Fail]
        );
        // The stripes' energy drifts up as much as the mixed start's: the rise alone is
        // no evidence, so the control fails while the rise passes.
        assert_eq!(
            verdicts(&drifting([3.0, 3.5, 3.5, 3.5], 0.3, 0.2, 0.3)),
            [Pass, Pass, Pass, Pass, Fail, Pass]
        );
    }

    #[test]
    fn windows_leave_out_the_onset() {
        // 0, 100, …, 1000: after the onset is t ≥ 100; its first fifth 100 … 300.
        let trace = Trace {
            replicate: 0,
            points: (0..=10)
                .map(|i| (100.0 * i as f64, if i == 0 { 100.0 } else { i as f64 }))
                .collect(),
        };
        assert_eq!(trace.window_mean(ONSET, 1.0), 5.5);
        assert_eq!(trace.window_mean(ONSET, ONSET + FINAL_WINDOW), 2.0);
        assert_eq!(change(&[trace]).values, vec![9.0 - 2.0]);
    }

    #[test]
    fn the_starts_are_fig1s_mixture_and_three_separated_tissues_of_its_two_activities() {
        let plan = super::super::configs(&PassiveEnergy.runs(Scale::Reduced, None));
        assert_eq!(plan.len(), 4 * 10);
        let fig1c = super::super::configs(&fig1::experiments()[2].runs(Scale::Reduced, None));
        assert_eq!(&plan[..10], &fig1c[..]);
        let seeds: std::collections::HashSet<u64> = plan.iter().map(|c| c.seed).collect();
        assert_eq!(seeds.len(), plan.len(), "distinct seeds");
        for c in &plan[10..] {
            c.validate().unwrap();
            let activities = [c.zeta_first, c.zeta_second];
            assert!(activities == [0.1, -0.4] || activities == [-0.4, 0.1], "{activities:?}");
            assert_eq!(
                RunConfig {
                    seed: 0,
                    initial: Initial::Mixture,
                    cluster_cells: 64,
                    zeta_first: 0.1,
                    zeta_second: -0.4,
                    ..c.clone()
                },
                RunConfig {
                    seed: 0,
                    ..fig1c[0].clone()
                }
            );
        }
        assert!(plan[10..20].iter().all(|c| c.initial == Initial::Stripes));
        assert!(plan[20..]
            .iter()
            .all(|c| c.initial == Initial::Cluster && c.cluster_cells == 128));
        assert!(plan[30..].iter().all(|c| c.zeta_second == 0.1));
    }
}
