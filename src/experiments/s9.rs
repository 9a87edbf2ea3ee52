//! Reproduces Fig. S9, cluster dispersion: a cluster of 64 cells (the 64 nearest the box
//! centre) of activity ζcl in a bulk of activity ζbu, either sign each. The figure: the
//! largest cluster at t_end for (ζbu, ζcl) = (0.1, 0.4), (−0.1, −0.8), (−0.1, 0.4),
//! (−0.8, 0.4) (replicate 0), its cells coloured and the rest pale; and the heat map of
//! the size at t_end over (ζcl, ζbu), one run per point as in the paper.
//!
//! Claim 13, each part over independent replicates (distinct seeds, distinct tissues) of
//! its points, on the size at t_end (each run's largest cluster of the cluster's cells,
//! mean over the final fifth of the run):
//! - "an extensile cluster in an extensile bulk always disperses": at every
//!   extensile-in-extensile point of the map — (0.1, 0.1), (0.1, 0.4), (0.4, 0.1),
//!   (0.4, 0.4), each with replicates and its own part (until December 2026 only (0.1, 0.4)
//!   was judged) — the size's 95 % interval lies below half the cluster (32 cells);
//! - "a contractile cluster in a contractile bulk stays": at (−0.1, −0.8) it lies above
//!   three quarters of the cluster (48 cells);
//! - "for an extensile cluster in a contractile bulk, a more contractile bulk holds it":
//!   the size at (−0.8, 0.4) exceeds that at (−0.1, 0.4) (95 % interval of the
//!   difference above 0);
//! - "… and a more extensile cluster disperses": the size at (−0.1, 0.1) exceeds that at
//!   (−0.1, 0.4).
//!
//! (The halves and quarters are this module's reading of "disperses" and "stays"; the
//! heat map shows the sizes they cut.)
//!
//! The reduced scale keeps the paper's cluster and reduces the tissue to 256 cells
//! (16 × 16) and t_end to 5×10⁴ (the paper: 10⁵), with 4 replicates at the claim's eight
//! points and one run at every other point of the map. Its larger check (`--scale
//! larger`: the claim's eight points in 1024 cells, 3 replicates) passes every part as
//! the reduced scale does; its longer check (256 cells to the paper's 10⁵, 4 replicates)
//! FAILs "held by the more contractile bulk", and still does with 8 (`--seeds 8`,
//! figures/longer-seeds-8/), where the reduced scale with 8 passes it: by 10⁵ the cluster
//! in the −0.1 bulk has stopped dispersing in most seeds (docs/SCALES.md, "The cluster
//! figures").

use super::cluster::{cluster_rows, compared_sizes, traces, ClusterRow};
use super::curves::{point, Trace};
use super::paper::{ClaimText, Quote};
use super::scales::{why, PerScale, RunScale, CLUSTER_REDUCED, CLUSTER_SMOKE};
use super::snapshot::{final_at, final_cluster_panel, first_at};
use super::stats::{at_least, at_most, exceeds};
use super::sweep::mixture_point;
use super::{spot_where, Check, Claim, ClaimPart, Compared, Experiment, Figure, Planned, Scale};
use crate::error::Result;
use crate::jobs::RunData;
use crate::plot::{panels, HeatMap, Panel};
use crate::run::initial::Initial;
use crate::run::RunConfig;
use std::path::Path;

const FAMILY: &str = "s9";
/// The map's activities, for the bulk (rows) and for the cluster (columns).
const GRID: &[f64] = &[-0.8, -0.1, 0.1, 0.4];
/// The snapshots' (ζbu, ζcl).
const SHOWN: [(f64, f64); 4] = [(0.1, 0.4), (-0.1, -0.8), (-0.1, 0.4), (-0.8, 0.4)];
/// The points claim 13 compares, with replicates: the snapshots', (−0.1, 0.1), and the
/// map's other extensile-in-extensile points ("always disperses").
const CLAIM_POINTS: [(f64, f64); 8] = [
    (0.1, 0.4),
    (-0.1, -0.8),
    (-0.1, 0.4),
    (-0.8, 0.4),
    (-0.1, 0.1),
    (0.1, 0.1),
    (0.4, 0.1),
    (0.4, 0.4),
];
/// "Disperses": the size at t_end below this fraction of the cluster.
const DISPERSED: f64 = 0.5;
/// "Stays": above this fraction.
const STAYS: f64 = 0.75;

pub(super) const CLAIM_13: &str = "an extensile cluster in an extensile bulk disperses; a contractile cluster in a \
     contractile bulk stays; for an extensile cluster in a contractile bulk, a more contractile bulk holds it and a \
     more extensile cluster disperses";

/// The cluster runs at each scale.
const SCALES: PerScale<RunScale> = PerScale {
    smoke: CLUSTER_SMOKE,
    reduced: CLUSTER_REDUCED,
    full: RunScale {
        lattice: [32, 32],
        t_end: 1e5,
        sample_every: 1000.0,
        replicates: 10,
        first_replicate: 0,
    },
    // Only the claim's points (the map's others are the reduced scale's).
    larger: CLUSTER_REDUCED.larger(),
    longer: CLUSTER_REDUCED.longer(),
};

fn scale(s: Scale) -> RunScale {
    SCALES.at(s)
}

fn run(s: Scale, (bulk, cluster): (f64, f64), replicate: usize) -> RunConfig {
    let p = scale(s);
    RunConfig {
        initial: Initial::Cluster,
        zeta_first: bulk,
        zeta_second: cluster,
        seed: p.seed(FAMILY, &mixture_point(bulk, cluster), replicate),
        ..p.config()
    }
}

/// Fig. S9.
pub(super) struct Dispersion;

fn size_at(rows: &[ClusterRow], p: (f64, f64)) -> super::stats::Point {
    point(&traces(rows, p.0, p.1), 0.0, Trace::final_mean)
}

fn parts(rows: &[ClusterRow]) -> Vec<ClaimPart> {
    let cells = rows.first().map_or(0, |r| r.cluster_cells) as f64;
    let what = |a: (f64, f64), b: (f64, f64)| format!("size at {b:?} − at {a:?}");
    // "Always disperses": every extensile-in-extensile point of the map, each its own part.
    let mut parts: Vec<ClaimPart> = GRID
        .iter()
        .filter(|&&bulk| bulk > 0.0)
        .flat_map(|&bulk| GRID.iter().filter(|&&c| c > 0.0).map(move |&c| (bulk, c)))
        .map(|point| {
            ClaimPart::of(
                format!("({}, {}) extensile in extensile: disperses", point.0, point.1),
                at_most(&size_at(rows, point), DISPERSED * cells),
            )
        })
        .collect();
    parts.extend([
        ClaimPart::of(
            "(-0.1, -0.8) contractile in contractile: stays",
            at_least(&size_at(rows, (-0.1, -0.8)), STAYS * cells),
        ),
        ClaimPart::of(
            "ζcl = 0.4: held by the more contractile bulk (-0.8 vs -0.1)",
            exceeds(
                &size_at(rows, (-0.1, 0.4)),
                &size_at(rows, (-0.8, 0.4)),
                0.0,
                &what((-0.1, 0.4), (-0.8, 0.4)),
            ),
        ),
        ClaimPart::of(
            "ζbu = -0.1: the more extensile cluster disperses (0.4 vs 0.1)",
            exceeds(
                &size_at(rows, (-0.1, 0.4)),
                &size_at(rows, (-0.1, 0.1)),
                0.0,
                &what((-0.1, 0.4), (-0.1, 0.1)),
            ),
        ),
    ]);
    parts
}

impl Experiment for Dispersion {
    fn name(&self) -> &'static str {
        "s9"
    }
    fn caption(&self) -> &'static str {
        "cluster dispersion: a 64-cell cluster of ζcl in a bulk of ζbu; the largest cluster at t_end for four \
         (ζbu, ζcl), and its size at t_end over (ζcl, ζbu)"
    }
    fn scale_note(&self, s: Scale) -> String {
        let p = scale(s);
        let map = match s {
            Scale::Larger | Scale::Longer => "the map's other points not run".to_string(),
            _ => format!("ζbu, ζcl ∈ {GRID:?}: one run per point"),
        };
        format!(
            "{} cells, t_end = {}, {map}, {} replicates at the claim's points {:?} — {}",
            p.cells(),
            p.t_end,
            p.replicates,
            CLAIM_POINTS,
            why(
                s,
                "1/4 the cells, 1/2 the time, the paper's cluster (docs/SCALES.md: the cluster figures)"
            )
        )
    }
    /// The map (ζbu outermost, replicate 0), then the claim points' other replicates;
    /// at the checks (`larger`, `longer`) only the claim's points, replicate by replicate.
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<Planned> {
        let n = scale(s).replicates(seeds);
        if s.is_check() {
            return (0..n)
                .flat_map(|r| CLAIM_POINTS.iter().map(move |&p| Planned::new(run(s, p, r), r)))
                .collect();
        }
        let map = GRID
            .iter()
            .flat_map(|&bu| GRID.iter().map(move |&cl| Planned::new(run(s, (bu, cl), 0), 0)));
        let more = CLAIM_POINTS
            .iter()
            .flat_map(|&p| (1..n).map(move |r| Planned::new(run(s, p, r), r)));
        map.chain(more).collect()
    }
    /// Time matters here: the paper reads the clusters at 10⁵, twice the reduced t_end.
    fn longer(&self) -> Check {
        Check::Made
    }
    /// The first run at each snapshot's point.
    fn drawn(&self, plan: &[Planned]) -> Vec<usize> {
        SHOWN.iter().filter_map(|&p| first_at(plan, p)).collect()
    }
    /// Replicate 0 of (−0.1, −0.8), the contractile pair (the least T1-heavy claim point).
    fn spot_checks(&self, _: Scale, plan: &[Planned]) -> Vec<usize> {
        spot_where(plan, |c| (c.zeta_first, c.zeta_second) == (-0.1, -0.8))
    }
}

impl Figure for Dispersion {
    type Rows = Vec<ClusterRow>;
    fn rows(&self, _: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Self::Rows> {
        Ok(cluster_rows(plan, index, run))
    }
    fn plot(&self, runs: &[RunData], rows: &Self::Rows, svg: &Path) -> Result<()> {
        let mut shown = Vec::new();
        for point in SHOWN {
            shown.extend(final_at(runs, point)?);
        }
        let snapshots: Vec<Panel> = shown
            .iter()
            .map(|(t, r)| final_cluster_panel(t, r, ["ζbu", "ζcl"]))
            .collect();
        let values: Vec<Vec<f64>> = GRID
            .iter()
            .map(|&bu| {
                GRID.iter()
                    .map(|&cl| traces(rows, bu, cl).first().map_or(f64::NAN, Trace::final_mean))
                    .collect()
            })
            .collect();
        let r = &rows[0];
        let map = HeatMap {
            title: format!(
                "largest cluster at t_end = {} ({} cells, replicate 0)",
                rows.iter().map(|r| r.t).fold(0.0, f64::max),
                r.n_cells
            ),
            x_label: "ζcl (cluster)".into(),
            y_label: "ζbu (bulk)".into(),
            xs: GRID.to_vec(),
            ys: GRID.to_vec(),
            values,
            range: (0.0, r.cluster_cells as f64),
            colour_label: "cells".into(),
            marks: Vec::new(),
            marks_label: String::new(),
        };
        // One row: the map beside the snapshots, not alone in a row of its own.
        let mut row = snapshots;
        row.push(Panel::Heat(map));
        panels(svg, &[row])
    }
    fn compared(&self, rows: &Self::Rows) -> Option<Compared> {
        Some(compared_sizes(rows))
    }
    fn judge(&self, rows: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
        Ok(vec![Claim::from_parts(
            "13",
            CLAIM_13,
            format!(
                "over independent replicates, on the size at t_end (each run's largest cluster of the cluster's cells, \
                 mean over its final fifth): at every (ζbu, ζcl) of the map with both activities extensile its 95 % \
                 interval lies below {DISPERSED} of the cluster's cells; at (−0.1, −0.8) above {STAYS} of them; the size at (−0.8, 0.4) exceeds that at \
                 (−0.1, 0.4), and the size at (−0.1, 0.1) exceeds that at (−0.1, 0.4) (95 % intervals of the \
                 differences above 0)"
            ),
            parts(rows),
        )])
    }
}

/// Claim 13 as the paper states it (judged by [`parts`]).
pub(super) static CLAIM_TEXT_13: ClaimText = ClaimText {
    id: "13",
    title: "cluster dispersion by activity",
    words: &[Quote {
        place: "Supplement, Sec. VI",
        words: "We find that an extensile cluster in an extensile bulk always disperses on the simulation \
                    timescale [Fig. S9(a)]. Inversely, a contractile cluster in a contractile bulk remains stable \
                    [Fig. S9(b)]. For extensile clusters in a contractile bulk, increasing the contractility of the \
                    bulk aids cluster stability, whereas increasing extensile activity aids dispersion [Figs. \
                    S9(c)-(e)].",
    }],
    judged_by: &["s9"],
    reading: "\"Disperses\" is read as the size at t_end below half the cluster's 64 cells, \"remains stable\" as \
              above three quarters, each with its 95 % interval over replicates; \"always\" as at every \
              extensile-in-extensile point of the map (each with replicates; until December 2026 only (0.1, 0.4) was \
              judged); \"aids\" as a significant difference of the size at t_end between the two points compared.",
    scale_checks: "The longer check runs the claim's eight points in 256 cells to the paper's 10⁵ (4 replicates of \
                   seeds of its own). \"Held by the more contractile bulk\" FAILs there (−1.3 ± 7.2 cells), not \
                   because the −0.8 bulk lets the cluster go but because in those seeds the cluster in the −0.1 bulk \
                   stops dispersing early. With 8 replicates each (`--seeds 8`, figures/reduced-seeds-8/ and \
                   figures/longer-seeds-8/) both verdicts stand: the reduced scale passes the part (+19.9 ± 3.9, \
                   against +29.3 ± 3.4 with 4), the longer check fails it (+7.4 ± 4.5, interval [−2.2, 17.0]). The \
                   cluster in the −0.1 bulk spreads widely from seed to seed (18–59 cells at 5×10⁴ over the 16 seeds) \
                   and in each of the 8 run to 10⁵ it is frozen from 5×10⁴ on (its size moves by at most one cell), \
                   while the −0.8 bulk's clusters break and gather again: at the paper's time the 256-cell tissue \
                   does not tell the two bulks apart (docs/SCALES.md, \"The cluster figures\").",
    deviations: "The paper runs to t = 10⁵ and draws panels (a)–(d) at 5×10⁴; here every run ends at 5×10⁴ and the \
                 map is read there. The paper's map is one run per point; here the claim's points have 4.",
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plan_has_the_map_once_and_the_claim_points_with_replicates() {
        let p = super::super::configs(&Dispersion.runs(Scale::Reduced, None));
        assert_eq!(p.len(), GRID.len() * GRID.len() + CLAIM_POINTS.len() * 3);
        for &point in &CLAIM_POINTS {
            let n = p.iter().filter(|c| (c.zeta_first, c.zeta_second) == point).count();
            assert_eq!(n, 4, "{point:?}");
        }
        let mut seeds: Vec<u64> = p.iter().map(|c| c.seed).collect();
        seeds.sort_unstable();
        seeds.dedup();
        assert_eq!(seeds.len(), p.len(), "distinct seeds");
        assert!(p.iter().all(|c| c.initial == Initial::Cluster));
    }
}
