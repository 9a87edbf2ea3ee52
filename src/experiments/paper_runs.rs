//! The paper's own runs: the single simulations whose numbers the paper prints, made at
//! any scale and meant for the full one (1024 cells to t = 6×10⁵, the paper's), where
//! they give the paper's numbers at the paper's size and time:
//! - **Fig. 1(b)**, (ζe, ζc) = (0.1, −0.4): the cell areas of each type (Supplement,
//!   Sec. V: 0.981 ± 0.008 and 1.019 ± 0.007), and claim 1's "almost all extensile cells
//!   form a single contiguous region by the end of the simulation" (the fraction of
//!   each type in its largest cluster);
//! - **S2(a)**, p0 = 3.85 at (0.1, −0.4): SI 0.90;
//! - **S3(a)**, p0 = 1 at (0.6, −1.2): SI 0.82;
//! - **S4(a)**, the contractile–contractile mixture −0.1 / −0.4: SI 0.49;
//! - **S4(b)**, the extensile–passive mixture 0.1 / 0: SI 0.66;
//! - **kA = 5** at (0.1, −0.4): the areas 0.996 ± 0.003 and 1.004 ± 0.003 (Fig. S8(a)).
//!
//! Each run is its figure's own (replicate r of fig1a/b's, s2's, s3's, s4's and s8's
//! point at the same scale: the same config, so the cache shares it), so at the reduced
//! scale this experiment costs nothing its figures have not made. The table has one row
//! per run, its final tissue's numbers (areas as mean ± s.d. over the cells of a type,
//! as the paper gives them; SI of the final tissue, as a snapshot's caption prints it,
//! and over the final fifth) and its final state's sha256; the figure draws each final
//! tissue. It judges no claim: the review page sets its numbers beside the paper's
//! (`paper_numbers`). One replicate per run below the full scale (the figure's own run);
//! two at the full scale, the paper's seed and a second, so the seed-to-seed spread of
//! each printed number is seen (`--seeds` sets another count).

use super::scales::NO_CLAIM;
use super::snapshot::{mixture_panel, tissue_of};
use super::stats::final_window;
use super::sweep::FINAL_WINDOW;
use super::table::Record;
use super::{fig1, s4, s8, target_shape, Check, Claim, Experiment, Figure, Planned, Scale};
use crate::error::Result;
use crate::jobs::RunData;
use crate::measure::{area_stats, largest_cluster, segregation_index};
use crate::plot::{panels, Panel};
use crate::run::RunConfig;
use crate::tissue::CellType;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One of the paper's runs: its name (the panel that shows it) and its config at a
/// scale, replicate by replicate.
struct PaperRun {
    name: &'static str,
    config: fn(Scale, usize) -> RunConfig,
}

/// The runs, in the paper's order.
const RUNS: [PaperRun; 6] = [
    PaperRun {
        name: "Fig. 1(b)",
        config: fig1::showcase_run,
    },
    PaperRun {
        name: "S2(a)",
        config: target_shape::s2_shown,
    },
    PaperRun {
        name: "S3(a)",
        config: target_shape::s3_shown,
    },
    PaperRun {
        name: "S4(a)",
        config: |s, r| s4::shown_run(s, 0, r),
    },
    PaperRun {
        name: "S4(b)",
        config: |s, r| s4::shown_run(s, 1, r),
    },
    PaperRun {
        name: "kA = 5",
        config: |s, r| s8::run(s, 5.0, r),
    },
];

/// Replicates per run: at the full scale two (the paper prints one run's numbers; a second
/// seed shows how far another run's fall from them), elsewhere one (the figure's own run).
fn replicates(s: Scale) -> usize {
    match s {
        Scale::Full => 2,
        _ => 1,
    }
}

/// One run's final tissue. "First" and "second" are the two populations (`zeta_extensile`'s
/// and `zeta_contractile`'s: the extensile and contractile cells of Fig. 1).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct PaperRunRow {
    /// The panel that shows it.
    pub paper_run: String,
    pub replicate: usize,
    pub seed: u64,
    pub n_cells: usize,
    pub t_end: f64,
    pub p0: f64,
    pub k_area: f64,
    pub zeta_extensile: f64,
    pub zeta_contractile: f64,
    /// Mean and (population) standard deviation of the area over the cells of a population.
    pub area_first: f64,
    pub area_first_sd: f64,
    pub area_second: f64,
    pub area_second_sd: f64,
    /// SI of the final tissue (what a snapshot's caption prints).
    pub si_final: f64,
    /// SI at t_end: its mean over the run's final fifth.
    pub si_end: f64,
    /// The fraction of a population's cells in its largest connected cluster, final tissue.
    pub largest_cluster_first: f64,
    pub largest_cluster_second: f64,
    pub final_state_sha256: String,
}

impl Record for PaperRunRow {}

/// The paper's runs (beyond the paper's figures: its printed numbers, run by run).
pub(super) struct PaperRuns;

impl Experiment for PaperRuns {
    fn name(&self) -> &'static str {
        "paper-runs"
    }
    fn caption(&self) -> &'static str {
        "the paper's single runs whose numbers it prints (Fig. 1(b), S2(a), S3(a), S4(a), S4(b), kA = 5): their final \
         tissues, areas, SI and largest clusters"
    }
    fn scale_note(&self, s: Scale) -> String {
        let c = (RUNS[0].config)(s, 0);
        format!(
            "{} cells, t_end = {}, {}, its figure's own (shared through the cache) — {}",
            c.n_cells(),
            c.t_end,
            match replicates(s) {
                1 => "one run each".to_string(),
                n => format!("{n} runs each (replicates 0 to {})", n - 1),
            },
            match s {
                Scale::Full => "the paper's sizes and times: the paper's numbers at its scale",
                Scale::Reduced => "the reduced scale's runs of the same points (no run of its own)",
                Scale::Smoke => "plumbing only",
                Scale::Larger | Scale::Longer => "",
            }
        )
    }
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<Planned> {
        let n = seeds.unwrap_or(replicates(s));
        RUNS.iter()
            .enumerate()
            .flat_map(|(k, p)| Planned::replicates(n, move |r| (p.config)(s, r)).map(move |p| p.at(k, 0)))
            .collect()
    }
    fn check(&self) -> Check {
        Check::None(NO_CLAIM)
    }
    /// The Fig. 1(b) run, which fig1a/b's own check re-simulates too.
    fn spot_checks(&self, _: Scale, _: &[Planned]) -> Vec<usize> {
        vec![0]
    }
}

impl Figure for PaperRuns {
    type Rows = Vec<PaperRunRow>;
    fn rows(&self, _: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Self::Rows> {
        let c = run.config();
        let tissue = tissue_of(run, &run.final_state)?;
        let name = RUNS[plan[index].series].name;
        let (t, si): (Vec<f64>, Vec<f64>) = run.samples.iter().map(|x| (x.t, x.si)).unzip();
        let kinds = [CellType::FIRST, CellType::SECOND];
        let [(area_first, area_first_sd), (area_second, area_second_sd)] = kinds.map(|k| area_stats(&tissue, k));
        let [largest_cluster_first, largest_cluster_second] = kinds.map(|k| {
            let all = tissue.cell_types().iter().filter(|&&t| t == k).count();
            largest_cluster(&tissue, k) as f64 / all as f64
        });
        Ok(vec![PaperRunRow {
            paper_run: name.into(),
            replicate: plan[index].replicate,
            seed: c.seed,
            n_cells: c.n_cells(),
            t_end: c.t_end,
            p0: c.p0,
            k_area: c.k_area,
            zeta_extensile: c.zeta_first,
            zeta_contractile: c.zeta_second,
            area_first,
            area_first_sd,
            area_second,
            area_second_sd,
            si_final: segregation_index(&tissue),
            si_end: final_window(&t, &si, FINAL_WINDOW).value,
            largest_cluster_first,
            largest_cluster_second,
            final_state_sha256: run.record.final_state_sha256.clone(),
        }])
    }
    fn plot(&self, runs: &[RunData], rows: &Self::Rows, svg: &Path) -> Result<()> {
        let tissues = runs
            .iter()
            .map(|r| tissue_of(r, &r.final_state))
            .collect::<Result<Vec<_>>>()?;
        let shown: Vec<Panel> = tissues
            .iter()
            .zip(rows)
            .zip(runs)
            .map(|((t, r), run)| {
                let title = format!(
                    "{} (replicate {}): {} / {}, t = {}, SI = {:.3}",
                    r.paper_run, r.replicate, r.zeta_extensile, r.zeta_contractile, r.t_end, r.si_final
                );
                Panel::Tissue(mixture_panel(t, run.config(), title))
            })
            .collect();
        let grid: Vec<Vec<Panel>> = shown.chunks(3).map(<[Panel]>::to_vec).collect();
        panels(svg, &grid)
    }
    fn judge(&self, _: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
        Ok(vec![])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each run is its figure's own, so the cache shares it (at the reduced scale this
    /// experiment asks for no run of its own), with the paper's parameters; at the full
    /// scale two replicates of each, of different seeds.
    #[test]
    fn every_run_is_its_figures_own_at_the_papers_parameters() {
        for s in [Scale::Smoke, Scale::Reduced, Scale::Full] {
            let plan = super::super::configs(&PaperRuns.runs(s, None));
            assert_eq!(plan.len(), RUNS.len() * replicates(s));
            let theirs: Vec<RunConfig> = ["fig1b", "s2", "s3", "s4", "s8"]
                .iter()
                .flat_map(|n| super::super::find(n).unwrap().runs(s, Some(replicates(s))))
                .map(|p| p.config)
                .collect();
            for c in &plan {
                assert!(theirs.contains(c), "{s:?}: {c:?}");
            }
        }
        let full = super::super::configs(&PaperRuns.runs(Scale::Full, None));
        assert!(full.iter().all(|c| c.n_cells() == 1024 && c.t_end == 6e5));
        for pair in full.chunks(2) {
            assert_ne!(pair[0].seed, pair[1].seed);
            assert_eq!(pair[0].zeta_first, pair[1].zeta_first);
        }
        let points: Vec<(f64, f64, f64, f64)> = full
            .iter()
            .step_by(2)
            .map(|c| (c.p0, c.k_area, c.zeta_first, c.zeta_second))
            .collect();
        assert_eq!(
            points,
            [
                (3.95, 1.0, 0.1, -0.4),
                (3.85, 1.0, 0.1, -0.4),
                (1.0, 1.0, 0.6, -1.2),
                (3.95, 1.0, -0.1, -0.4),
                (3.95, 1.0, 0.1, 0.0),
                (3.95, 5.0, 0.1, -0.4),
            ]
        );
        let three = super::super::configs(&PaperRuns.runs(Scale::Full, Some(3)));
        assert_eq!(three.len(), 18);
    }
}
