//! Reproduces Fig. S8, area elasticity: the fig1 mixture (ζe = 0.1, ζc = −0.4) with the
//! area stiffness k_A = 1, 2, 3, 4, 5. The figure: each type's mean cell area at t_end
//! vs k_A, and SI at t_end vs k_A (mean ± standard error over replicates). At t_end
//! means over the final fifth of each run, as for every SI at t_end.
//!
//! Claim 12, "a larger k_A shrinks the area difference between the types but leaves SI
//! about the same", in two parts over independent replicates (every (k_A, replicate)
//! its own seed, so its own tissue; at k_A = 1 they are Fig. 1's runs of the point):
//! - the area difference |Ā_e − Ā_c| at t_end falls with k_A (stats::rising on the
//!   negated values: the whole-curve trend below zero and no step significantly
//!   reversed, Holm);
//! - SI at t_end stays level (stats::level): the change over k_A = 1 … 5 that the
//!   whole-curve trend gives has its 95 % interval inside ±[`MIXED_BAND`].
//!
//! The reduced scale is Fig. 1's: 256 cells (16 × 16), t_end = 3×10⁴, 5 replicates per
//! k_A (the paper: 1024 cells, 6×10⁵). What the scale changes is measured in the
//! docs/SCALES.md, "Area elasticity".

use super::curves::mean_and_error;
use super::fig1::{self, MIXED_BAND, SHOWCASE};
use super::paper::{ClaimText, Quote};
use super::scales::{why, PerScale, LARGER_REPLICATES};
use super::stats::{final_window, level, rising, Point};
use super::sweep::{distinct, mixture_point, points_of, FINAL_WINDOW};
use super::table::Record;
use super::{Check, Claim, ClaimPart, Compared, Experiment, Figure, Planned, Scale};
use crate::error::Result;
use crate::jobs::RunData;
use crate::plot::{panels, Legend, LinePlot, Panel};
use crate::run::RunConfig;
use serde::{Deserialize, Serialize};
use std::path::Path;

const FAMILY: &str = "s8";
/// The area stiffnesses.
const K_AREA: &[f64] = &[1.0, 2.0, 3.0, 4.0, 5.0];

const CLAIM_12: &str = "a larger kA shrinks the area difference between the types but leaves SI about the same";

#[derive(Clone, Copy)]
struct S8Scale {
    replicates: usize,
    k_area: &'static [f64],
}

const REDUCED: S8Scale = S8Scale {
    replicates: 5,
    k_area: K_AREA,
};

const SCALES: PerScale<S8Scale> = PerScale {
    smoke: S8Scale {
        replicates: 3,
        k_area: &[1.0, 3.0, 5.0],
    },
    reduced: REDUCED,
    full: REDUCED,
    // At k_A = 1 these are fig1c's larger runs.
    larger: S8Scale {
        replicates: LARGER_REPLICATES,
        k_area: K_AREA,
    },
    longer: REDUCED,
};

fn scale(s: Scale) -> S8Scale {
    SCALES.at(s)
}

/// Replicate `replicate` at k_A: Fig. 1's tissue, times and activities at the scale.
/// At Fig. 1's k_A = 1 it is Fig. 1's own run of the point (shared through the cache);
/// every other k_A has seeds of its own.
pub(super) fn run(s: Scale, k_area: f64, replicate: usize) -> RunConfig {
    let fig1 = fig1::showcase_run(s, replicate);
    if k_area == fig1.k_area {
        return fig1;
    }
    let point = format!("k_area={k_area} {}", mixture_point(SHOWCASE.0, SHOWCASE.1));
    RunConfig {
        k_area,
        seed: fig1::scale(s).run.seed(FAMILY, &point, replicate),
        ..fig1
    }
}

/// One run at t_end (each value the mean over the final fifth of the run).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct AreaRow {
    k_area: f64,
    replicate: usize,
    seed: u64,
    n_cells: usize,
    t_end: f64,
    si_end: f64,
    area_extensile: f64,
    area_contractile: f64,
    /// |area_extensile − area_contractile|.
    area_difference: f64,
    final_state_sha256: String,
}

impl Record for AreaRow {}

/// The curve of `value` over k_A, one point per k_A with its replicates.
fn curve(rows: &[AreaRow], value: impl Fn(&AreaRow) -> f64) -> Vec<Point> {
    points_of(rows, |r| r.k_area, |r| value(r))
}

/// Fig. S8.
pub(super) struct AreaElasticity;

impl Experiment for AreaElasticity {
    fn name(&self) -> &'static str {
        "s8"
    }
    fn caption(&self) -> &'static str {
        "area elasticity: each type's mean cell area at t_end and SI at t_end vs k_A, for the fig1 mixture \
         (ζe = 0.1, ζc = −0.4)"
    }
    fn scale_note(&self, s: Scale) -> String {
        let (f, p) = (fig1::scale(s), scale(s));
        format!(
            "{} cells, t_end = {}, k_A ∈ {:?}, {} replicates per k_A — {}",
            f.run.cells(),
            f.run.t_end,
            p.k_area,
            p.replicates,
            why(s, "Fig. 1's reduced scale (docs/SCALES.md: area elasticity)")
        )
    }
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<Planned> {
        let p = scale(s);
        let n = seeds.unwrap_or(p.replicates);
        p.k_area
            .iter()
            .flat_map(|&k| Planned::replicates(n, move |r| run(s, k, r)))
            .collect()
    }
    /// Whether the areas and SI read at t_end are steady: at k_A = 1 its runs are
    /// fig1c's longer ones.
    fn longer(&self) -> Check {
        Check::Made
    }
    fn drawn(&self, _: &[Planned]) -> Vec<usize> {
        Vec::new()
    }
    /// The fig1a/b run (k_A = 1, replicate 0), Fig. 1's spot check too.
    fn spot_checks(&self, s: Scale, plan: &[Planned]) -> Vec<usize> {
        fig1::showcase_check(s, plan)
    }
}

impl Figure for AreaElasticity {
    type Rows = Vec<AreaRow>;
    fn rows(&self, _: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Self::Rows> {
        let c = run.config();
        let t: Vec<f64> = run.samples.iter().map(|s| s.t).collect();
        let at_end = |v: &dyn Fn(&crate::run::Sample) -> f64| {
            final_window(&t, &run.samples.iter().map(v).collect::<Vec<_>>(), FINAL_WINDOW).value
        };
        let (e, k) = (at_end(&|s| s.area_mean_first), at_end(&|s| s.area_mean_second));
        Ok(vec![AreaRow {
            k_area: c.k_area,
            replicate: plan[index].replicate,
            seed: c.seed,
            n_cells: c.n_cells(),
            t_end: c.t_end,
            si_end: at_end(&|s| s.si),
            area_extensile: e,
            area_contractile: k,
            area_difference: (e - k).abs(),
            final_state_sha256: run.record.final_state_sha256.clone(),
        }])
    }
    fn plot(&self, _: &[RunData], rows: &Self::Rows, svg: &Path) -> Result<()> {
        let n = distinct(rows, |r| r.replicate as f64).len();
        let r = &rows[0];
        let areas = LinePlot {
            title: format!(
                "mean cell area at t_end = {} ({} cells; ± s.e. of {n})",
                r.t_end, r.n_cells
            ),
            x_label: "k_A".into(),
            y_label: "mean area".into(),
            series: vec![
                mean_and_error("extensile (ζe = 0.1)".into(), curve(rows, |r| r.area_extensile)),
                mean_and_error("contractile (ζc = −0.4)".into(), curve(rows, |r| r.area_contractile)),
            ],
            dotted_y: vec![1.0],
            dashed_x: Vec::new(),
            y_range: None,
            log_axes: false,
            legend: Legend::UpperRight,
        };
        let si = LinePlot {
            title: format!("SI at t_end ({} cells; ± s.e. of {n})", r.n_cells),
            x_label: "k_A".into(),
            y_label: "SI".into(),
            series: vec![mean_and_error("SI".into(), curve(rows, |r| r.si_end))],
            dotted_y: vec![0.5],
            dashed_x: Vec::new(),
            y_range: Some((0.4, 1.0)),
            log_axes: false,
            legend: Legend::UpperRight,
        };
        panels(svg, &[vec![Panel::Line(areas), Panel::Line(si)]])
    }
    fn compared(&self, rows: &Self::Rows) -> Option<Compared> {
        let values = rows.iter().map(|r| (format!("k_A = {}", r.k_area), r.area_difference));
        Some(Compared::of("|Ā_e − Ā_c| at t_end", values))
    }
    fn judge(&self, rows: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
        let shrinking = curve(rows, |r| -r.area_difference);
        Ok(vec![Claim::from_parts(
            "12",
            CLAIM_12,
            format!(
                "over independent replicates, values at t_end (mean over the final fifth): the area difference \
                 |Ā_e − Ā_c| falls with k_A (whole-curve trend of its negation above 0, no step significantly \
                 reversed, Holm), and SI stays level: the change over the k_A range by the whole-curve trend has its \
                 95 % interval inside ±{MIXED_BAND}"
            ),
            vec![
                ClaimPart::of(
                    "−|Ā_e − Ā_c| vs k_A (rising: the difference shrinks)",
                    rising(&shrinking, "k_A"),
                ),
                ClaimPart::of("SI vs k_A", level(&curve(rows, |r| r.si_end), MIXED_BAND, "k_A")),
            ],
        )])
    }
}

/// Claim 12 as the paper states it (judged in [`AreaElasticity`]'s `judge`).
pub(super) static CLAIM_TEXT_12: ClaimText = ClaimText {
    id: "12",
    title: "area differences do not drive sorting",
    words: &[Quote {
        place: "Supplement, Sec. V",
        words: "Increasing the area elasticity modulus to kA = 5 reduces the difference in area so that the mean \
                    and standard deviation are 0.996±0.003 for extensile vs 1.004±0.003 for contractile cells [Fig. \
                    S8(a)]. However, the final segregation index SI remains approximately the same in this range of \
                    kA [Fig. S8(b)], suggesting that differences in cell area are not the main factor behind cell \
                    sorting.",
    }],
    judged_by: &["s8"],
    reading: "\"Reduces the difference in area\" is read as |Ā_e − Ā_c| at t_end falling with kA over 1 … 5; \
              \"remains approximately the same\" as SI at t_end level: the change over the range that its trend \
              gives within ±0.05 (95 % interval). Where this is weaker than the words: it tests the trend over \
              the whole range, so one kA off the level by more than 0.05 with a flat trend would pass; read point \
              by point against kA = 1 with the same band, kA = 4 would be UNDECIDED (SI higher by 0.027, 95 % \
              interval [−0.010, +0.064], Welch over 5 + 5 replicates of figures/s8.csv).",
    scale_checks: "The paper's time 6×10⁵ is not checked.",
    deviations: "None beyond the scale; the areas the supplement prints are in the table of the paper's numbers.",
};

#[cfg(test)]
mod tests {
    use super::super::{Table, Tabled};
    use super::*;

    /// Rows of five replicates per k_A, the area difference falling by `shrink` and SI
    /// moving by `si_step` per step of k_A.
    fn rows(shrink: f64, si_step: f64) -> Table {
        let rows: Vec<AreaRow> = K_AREA
            .iter()
            .enumerate()
            .flat_map(|(k, &ka)| {
                (0..5).map(move |r| {
                    let noise = 0.002 * (r as f64 - 2.0);
                    let difference = 0.05 - shrink * k as f64 + noise;
                    AreaRow {
                        k_area: ka,
                        replicate: r,
                        seed: r as u64,
                        n_cells: 256,
                        t_end: 3e4,
                        si_end: 0.75 + si_step * k as f64 + 5.0 * noise,
                        area_extensile: 1.0 - difference / 2.0,
                        area_contractile: 1.0 + difference / 2.0,
                        area_difference: difference,
                        final_state_sha256: String::new(),
                    }
                })
            })
            .collect();
        Table::of(&rows)
    }

    fn verdicts(table: &Table) -> Vec<super::super::Verdict> {
        let claim = AreaElasticity
            .judge_table(table, Path::new("(test)"))
            .unwrap()
            .remove(0);
        claim.parts.iter().map(|p| p.verdict).collect()
    }

    #[test]
    fn the_claim_needs_the_difference_to_shrink_and_si_to_stay_level() {
        use super::super::Verdict::{Fail, Pass};
        assert_eq!(verdicts(&rows(0.01, 0.0)), [Pass, Pass]);
        assert_eq!(verdicts(&rows(0.0, 0.0)), [Fail, Pass]);
        // SI rising by 0.02 per step: 0.08 over the range, beyond "about the same".
        assert_eq!(verdicts(&rows(0.01, 0.02)), [Pass, Fail]);
    }

    #[test]
    fn every_stiffness_has_its_own_tissues_and_only_k_area_differs_from_fig1s() {
        let plan = super::super::configs(&AreaElasticity.runs(Scale::Reduced, None));
        assert_eq!(plan.len(), K_AREA.len() * 5);
        let seeds: std::collections::HashSet<u64> = plan.iter().map(|c| c.seed).collect();
        assert_eq!(seeds.len(), plan.len());
        let fig1c = super::super::configs(&fig1::experiments()[2].runs(Scale::Reduced, None));
        for (i, c) in plan.iter().enumerate() {
            let (replicate, like_fig1) = (
                i % 5,
                RunConfig {
                    k_area: 1.0,
                    ..c.clone()
                },
            );
            assert_eq!(like_fig1.seed == fig1c[replicate].seed, c.k_area == 1.0);
            assert_eq!(
                RunConfig { seed: 0, ..like_fig1 },
                RunConfig {
                    seed: 0,
                    ..fig1c[replicate].clone()
                }
            );
            c.validate().unwrap();
        }
    }
}
