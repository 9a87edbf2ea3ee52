//! An SI map beyond the paper: where claim 2 stops holding. SI at t_end over a finer
//! (ζe, ζc) grid than Fig. 1's — ζe in steps of 0.1 up to 0.8, ζc in Fig. 1's steps and
//! their midpoints −0.3 and −0.6 — at
//! Fig. 1's scale (16 × 16 cells to the reduced t_end at the reduced scale), with
//! MAP_REPLICATES independent replicates per point. It reuses Fig. 1's runs: its seeds
//! are the `fig1` family's, so where it shares a point with the fig1 grid its replicates
//! are that point's first ones.
//!
//! The map marks, on each row of ζe > 0, the |ζc| of the highest mean SI: where that is not the
//! strongest |ζc|, SI stops rising with |ζc| there. It judges claim 2's rule on every
//! row (the paper's claim, on a finer grid than the paper's), so the verdicts say where
//! the claim stops holding; with 3 replicates a row's highest mean is only as sharp as
//! their error (the CSV holds every run for judging it by other rules).

use super::fig1::{self, FAMILY};
use super::stats::mean;
use super::sweep::{compared_si, distinct, mixture_rows, MixtureRow, MixtureSweep};
use super::{Check, Claim, Compared, Experiment, Figure, Planned, Scale, Verdict};
use crate::error::Result;
use crate::jobs::RunData;
use crate::plot::{heat_map, HeatMap};
use std::path::Path;

const MAP_ZETA_E: &[f64] = &[0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8];
/// Fig. 1's ζc and the midpoints of its wider gaps.
const MAP_ZETA_C: &[f64] = &[0.0, -0.1, -0.2, -0.3, -0.4, -0.6, -0.8];
/// Replicates per point (fewer than Fig. 1's: the map locates a boundary, it judges no claim).
const MAP_REPLICATES: usize = 3;

fn sweep(s: Scale, seeds: Option<usize>) -> MixtureSweep {
    let (zes, zcs) = match s {
        // Plumbing only, but holding the showcase point (0.1, −0.4), the spot check.
        Scale::Smoke => (&MAP_ZETA_E[..2], &[0.0, -0.2, -0.4][..]),
        Scale::Reduced | Scale::Full | Scale::Larger | Scale::Longer => (MAP_ZETA_E, MAP_ZETA_C),
    };
    fig1::sweep_over(s, Some(seeds.unwrap_or(MAP_REPLICATES)), MixtureSweep::grid(zes, zcs))
}

pub struct SiMap;

impl Experiment for SiMap {
    fn name(&self) -> &'static str {
        "fig1-map"
    }
    fn caption(&self) -> &'static str {
        "SI at t_end over a finer (ζe, ζc) grid, with where SI stops rising with |ζc| (beyond the paper)"
    }
    fn scale_note(&self, s: Scale) -> String {
        let sw = sweep(s, None);
        format!(
            "{} cells, t_end = {}, {} (ζe, ζc) points, {} replicates each (Fig. 1's scale and seeds)",
            sw.base.n_cells(),
            sw.base.t_end,
            sw.points.len(),
            sw.replicates
        )
    }
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<Planned> {
        sweep(s, seeds).runs()
    }
    fn check(&self) -> Check {
        Check::None("it locates a boundary and judges none of the paper's claims")
    }
    fn drawn(&self, _: &[Planned]) -> Vec<usize> {
        Vec::new()
    }
    fn spot_checks(&self, s: Scale, plan: &[Planned]) -> Vec<usize> {
        fig1::showcase_check(s, plan)
    }
}

impl Figure for SiMap {
    type Rows = Vec<MixtureRow>;
    fn rows(&self, _: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Self::Rows> {
        Ok(mixture_rows(FAMILY, plan, index, run))
    }
    fn plot(&self, _: &[RunData], rows: &Self::Rows, svg: &Path) -> Result<()> {
        let zes = distinct(rows, |r| r.zeta_extensile);
        // Columns by |ζc| ascending.
        let strengths = distinct(rows, |r| r.zeta_contractile.abs());
        let values: Vec<Vec<f64>> = zes
            .iter()
            .map(|&ze| {
                strengths
                    .iter()
                    .map(|&zc| {
                        let v: Vec<f64> = rows
                            .iter()
                            .filter(|r| r.zeta_extensile == ze && r.zeta_contractile.abs() == zc)
                            .map(|r| r.si_end)
                            .collect();
                        if v.is_empty() {
                            f64::NAN
                        } else {
                            mean(&v)
                        }
                    })
                    .collect()
            })
            .collect();
        // Each active row's highest mean SI.
        let marks: Vec<(usize, usize)> = values
            .iter()
            .enumerate()
            .filter(|(row, _)| zes[*row] > 0.0)
            .map(|(row, line)| {
                let col = (0..line.len())
                    .max_by(|&a, &b| line[a].total_cmp(&line[b]))
                    .expect("columns");
                (col, row)
            })
            .collect();
        let n = distinct(rows, |r| r.replicate as f64).len();
        let claim = fig1::monotonic_in_contractility(rows);
        let failing: Vec<&str> = claim
            .parts
            .iter()
            .filter(|p| p.verdict != Verdict::Pass)
            .map(|p| p.scope.as_str())
            .collect();
        let verdict = if failing.is_empty() {
            "claim 2's rule (SI non-decreasing in |ζc|) passes on every row".to_string()
        } else {
            format!(
                "claim 2's rule (SI non-decreasing in |ζc|) does not pass at {}",
                failing.join(", ")
            )
        };
        heat_map(
            svg,
            &HeatMap {
                title: format!(
                    "SI at t_end = {} ({} cells, mean of {n} replicates)",
                    rows[0].t_end, rows[0].n_cells
                ),
                x_label: "|ζc|".into(),
                y_label: "ζe".into(),
                xs: strengths,
                ys: zes,
                values,
                range: (0.45, 0.95),
                colour_label: "SI".into(),
                marks,
                marks_label: format!("highest mean SI of the row: beyond it SI stops rising with |ζc|; {verdict}"),
            },
        )
    }
    /// Claim 2's rule on every row of the map (beyond the paper's grid): where it holds.
    fn compared(&self, rows: &Self::Rows) -> Option<Compared> {
        Some(compared_si(rows))
    }
    fn judge(&self, rows: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
        Ok(vec![fig1::monotonic_in_contractility(rows)])
    }
}
