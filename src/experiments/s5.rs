//! Reproduces Fig. S5, the polar contractile cluster: 64 contractile cells (the 64
//! nearest the box centre), each with a polar force α = 0.02 along its own fixed,
//! uniformly random θ, in a passive bulk (ζ = 0). The figure: the initial condition with
//! the polar forces as arrows; the largest cluster at t_end for ζc = 0, −0.2, −0.8
//! (replicate 0), its cells coloured and the rest pale; and the largest cluster's size
//! vs t for each ζc, mean ± standard error over replicates.
//!
//! Claim 9, "in a passive bulk, a polar contractile cluster holds together better with
//! larger |ζc|": over independent replicates (distinct seeds, so distinct tissues and
//! distinct angles), the size at t_end (the largest cluster's mean over the final fifth
//! of each run) rises with |ζc| over ζc ∈ {0, −0.2, −0.4, −0.8} (stats::rising: the
//! whole-curve trend above zero and no step significantly reversed, Holm).
//!
//! The reduced scale keeps the paper's cluster, α and time (t_end = 2.5×10⁴) and
//! reduces the tissue to 256 cells (16 × 16), with 4 replicates per ζc (the paper: 10).
//! Its larger check (`--scale larger`: 1024 cells, 3 replicates per ζc of seeds of their
//! own; figures/checks/) passes as the reduced scale does, the curve rising more steeply:
//! at ζc = 0 the larger tissue breaks the cluster up further (about 4 cells left against
//! 15), and it has no dip at −0.8 (docs/SCALES.md, "The cluster figures"). No longer
//! check: the reduced runs already reach the paper's time.

use super::cluster::{cluster_rows, compared_sizes, final_curve, size_plot, traces, ClusterRow};
use super::curves::mean_series;
use super::paper::{ClaimText, Quote};
use super::scales::{why, PerScale, RunScale, CLUSTER_SMOKE};
use super::snapshot::{cluster_panel, first_where, polar_arrows, tissue_of};
use super::stats::rising;
use super::sweep::MixtureSweep;
use super::{spot_where, Check, Claim, ClaimPart, Compared, Experiment, Figure, Planned, Scale};
use crate::error::Result;
use crate::jobs::RunData;
use crate::plot::{panels, Panel, Snapshot, MARK_RED};
use crate::run::initial::Initial;
use crate::run::RunConfig;
use std::path::Path;

const FAMILY: &str = "s5";
/// The bulk's activity: passive.
const ZETA_BULK: f64 = 0.0;
/// The cluster's contractile activities (the curve of claim 9).
const ZETA_C: &[f64] = &[0.0, -0.2, -0.4, -0.8];
/// The ζc of the t_end snapshots.
const SHOWN: [f64; 3] = [0.0, -0.2, -0.8];
/// The ζc of the initial-condition panel.
const INITIAL_SHOWN: f64 = -0.2;
/// The cluster cells' polar activity.
const ALPHA: f64 = 0.02;

pub(super) const CLAIM_9: &str =
    "in a passive bulk, a polar contractile cluster holds together better with larger |ζc|";

const REDUCED: RunScale = RunScale {
    lattice: [16, 16],
    t_end: 2.5e4,
    sample_every: 250.0,
    replicates: 4,
    first_replicate: 0,
};

/// The cluster runs at each scale.
const SCALES: PerScale<RunScale> = PerScale {
    smoke: CLUSTER_SMOKE,
    reduced: REDUCED,
    full: RunScale {
        lattice: [32, 32],
        t_end: 2.5e4,
        sample_every: 250.0,
        replicates: 10,
        first_replicate: 0,
    },
    larger: REDUCED.larger(),
    longer: REDUCED.longer(),
};

fn scale(s: Scale) -> RunScale {
    SCALES.at(s)
}

fn sweep(s: Scale, seeds: Option<usize>) -> MixtureSweep {
    let p = scale(s);
    MixtureSweep {
        family: FAMILY,
        base: RunConfig {
            initial: Initial::Cluster,
            polar_alpha: ALPHA,
            ..p.config()
        },
        points: MixtureSweep::grid(&[ZETA_BULK], ZETA_C),
        replicates: p.replicates(seeds),
        first_replicate: p.first_replicate,
    }
}

/// Fig. S5.
pub(super) struct PolarCluster;

impl Experiment for PolarCluster {
    fn name(&self) -> &'static str {
        "s5"
    }
    fn caption(&self) -> &'static str {
        "a 64-cell polar (α = 0.02, random fixed θ) contractile cluster in a passive bulk: the initial condition with \
         its polar forces, the largest cluster at t_end for ζc = 0, −0.2, −0.8, and its size vs t"
    }
    fn scale_note(&self, s: Scale) -> String {
        let p = scale(s);
        format!(
            "{} cells, t_end = {}, ζc ∈ {ZETA_C:?}, {} replicates per ζc — {}",
            p.cells(),
            p.t_end,
            p.replicates,
            why(
                s,
                "1/4 the cells, the paper's cluster, α and time (docs/SCALES.md: the cluster figures)"
            )
        )
    }
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<Planned> {
        sweep(s, seeds).runs()
    }
    fn longer(&self) -> Check {
        Check::None("its reduced runs already reach the paper's time, 2.5×10⁴")
    }
    /// The first run at the initial-condition panel's ζc and at each shown one.
    fn drawn(&self, plan: &[Planned]) -> Vec<usize> {
        std::iter::once(INITIAL_SHOWN)
            .chain(SHOWN)
            .filter_map(|zc| first_where(plan, |c| c.zeta_second == zc))
            .collect()
    }
    /// Replicate 0 of ζc = −0.8.
    fn spot_checks(&self, _: Scale, plan: &[Planned]) -> Vec<usize> {
        spot_where(plan, |c| c.zeta_second == -0.8)
    }
}

impl Figure for PolarCluster {
    type Rows = Vec<ClusterRow>;
    fn rows(&self, _: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Self::Rows> {
        Ok(cluster_rows(plan, index, run))
    }
    fn plot(&self, runs: &[RunData], rows: &Self::Rows, svg: &Path) -> Result<()> {
        let first = |zc: f64| runs.iter().find(|r| r.config().zeta_second == zc);
        let mut tissues = Vec::new();
        if let Some(r) = first(INITIAL_SHOWN) {
            tissues.push((tissue_of(r, &r.initial_state)?, r, true));
        }
        for zc in SHOWN {
            if let Some(r) = first(zc) {
                tissues.push((tissue_of(r, &r.final_state)?, r, false));
            }
        }
        let snapshots: Vec<Panel> = tissues
            .iter()
            .map(|(t, r, initial)| {
                let zc = r.config().zeta_second;
                Panel::Tissue(if *initial {
                    Snapshot {
                        arrows: polar_arrows(t, MARK_RED),
                        directors: false,
                        ..Snapshot::plain(t, format!("t = 0, ζc = {zc}: polar forces (α = {ALPHA}, red)"))
                    }
                } else {
                    cluster_panel(t, &format!("ζc = {zc}, t = {}", r.final_state.time))
                })
            })
            .collect();
        let series = ZETA_C
            .iter()
            .map(|&zc| {
                let ts = traces(rows, ZETA_BULK, zc);
                mean_series(format!("ζc = {zc} (n = {})", ts.len()), &ts)
            })
            .collect();
        let r = &rows[0];
        let curves = size_plot(
            format!(
                "largest contractile cluster, passive bulk, α = {ALPHA}, {} cells",
                r.n_cells
            ),
            series,
            r.cluster_cells,
        );
        let mut row = snapshots;
        row.push(Panel::Line(curves));
        panels(svg, &[row])
    }
    fn compared(&self, rows: &Self::Rows) -> Option<Compared> {
        Some(compared_sizes(rows))
    }
    fn judge(&self, rows: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
        Ok(vec![Claim::from_parts(
            "9",
            CLAIM_9,
            "over independent replicates: the size at t_end (each run's largest contractile cluster, mean over its \
             final fifth) rises with |ζc| (whole-curve trend's 95 % interval above 0, no step significantly reversed, \
             Holm)"
                .into(),
            vec![ClaimPart::of(
                "passive bulk: larger with |ζc|",
                rising(&final_curve(rows, ZETA_BULK, ZETA_C), "|ζc|"),
            )],
        )])
    }
}

/// Claim 9 as the paper states it (judged in [`PolarCluster`]'s `judge`).
pub(super) static CLAIM_TEXT_9: ClaimText = ClaimText {
    id: "9",
    title: "a polar contractile cluster in a passive bulk",
    words: &[Quote {
        place: "Results",
        words: "we simulate an alternative model in which the contractile cluster is surrounded by passive \
                    cells, but each contractile cell also experiences a polar force pointing in a constant random \
                    direction … Increasing contractile activity again improves the stability of the cluster (Fig. \
                    S5).",
    }],
    judged_by: &["s5"],
    reading: "\"Improves the stability of the cluster\" is read as the size at t_end (the largest cluster's mean \
              over the final fifth) rising with |ζc| over ζc ∈ {0, −0.2, −0.4, −0.8}.",
    scale_checks: "The paper's time is the reduced scale's; no longer runs.",
    deviations: "None beyond the scale.",
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plan_is_a_polar_cluster_in_a_passive_bulk_with_replicates() {
        let p = super::super::configs(&PolarCluster.runs(Scale::Reduced, None));
        assert_eq!(p.len(), ZETA_C.len() * 4);
        assert!(p.iter().all(|c| c.initial == Initial::Cluster
            && c.polar_alpha == ALPHA
            && c.zeta_first == 0.0
            && c.t_end == 2.5e4));
        let mut seeds: Vec<u64> = p.iter().map(|c| c.seed).collect();
        seeds.sort_unstable();
        seeds.dedup();
        assert_eq!(seeds.len(), p.len(), "distinct seeds");
    }
}
