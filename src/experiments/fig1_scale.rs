//! The Fig. 1 scale study (beyond the paper): does the reduced scale judge claims 1–3 as
//! longer and larger runs do? It runs, with 3 independent replicates (seed family
//! `fig1-scale`, so none shares a tissue with the reduced runs):
//! - **longer**: the reduced tissue (16 × 16) on the whole grid to t = 5×10⁴ (5/3 of the
//!   reduced t_end), each run also read at the earlier horizons of `horizons` — a run
//!   read at horizon h is exactly the run that would have stopped at h;
//! - **larger**: the paper's tissue (32 × 32) to the reduced t_end at the claims'
//!   critical points: the largest ζe's curve (claim 2) and the strongest ζc's (claim 3);
//!
//! and judges claims 1 (its SI at t_end), 2 and 3 on each (setup, horizon) with the
//! rules of `fig1`, next to the reduced scale itself, one claim part per (setup, curve).
//! A last claim, `ranking`, asks per setup whether any pair of grid points that the
//! reduced scale orders significantly is ordered significantly the other way there, and
//! gives Kendall's τ of the point means against the reduced scale's.
//!
//! This is how the reduced t_end was picked (fig1.rs and docs/SCALES.md give the reasons):
//! read at t ≥ 2×10⁴ the longer runs reverse no significantly ordered pair, and from
//! 3×10⁴ on hardly any pair is left unresolved.

use super::curves::mean_and_error;
use super::fig1::{self, interior_maximum_in_extensility, monotonic_in_contractility, sorted_well, SHOWCASE};
use super::scales::PerScale;
use super::stats::{ranking, Point};
use super::sweep::{curve, distinct, MixtureRow, MixtureSweep};
use super::{spot_of, Check, Claim, ClaimPart, Experiment, Figure, Planned, Scale, Verdict};
use crate::error::{Error, Result};
use crate::jobs::RunData;
use crate::plot::{line_plots, Legend, LinePlot};
use crate::run::RunConfig;
use std::path::Path;

/// The seed family of the study's own runs.
const FAMILY: &str = "fig1-scale";

/// Everything that differs between scales.
#[derive(Clone, Copy)]
struct StudyScale {
    replicates: usize,
    /// The longer runs: lattice, t_end, and the horizons they are read at.
    longer_lattice: [usize; 2],
    longer_t_end: f64,
    horizons: &'static [f64],
    /// The larger runs: lattice and t_end.
    larger_lattice: [usize; 2],
    larger_t_end: f64,
}

/// The study is defined against the reduced scale; at every other scale but smoke it is
/// the same.
const REDUCED: StudyScale = StudyScale {
    replicates: 3,
    longer_lattice: [16, 16],
    longer_t_end: 5e4,
    horizons: &[1e4, 2e4, 3e4, 4e4, 5e4],
    larger_lattice: [32, 32],
    larger_t_end: fig1::REDUCED_T_END,
};

const SCALES: PerScale<StudyScale> = PerScale {
    smoke: StudyScale {
        replicates: 3,
        longer_lattice: [6, 6],
        longer_t_end: 100.0,
        horizons: &[50.0, 100.0],
        larger_lattice: [8, 8],
        larger_t_end: 50.0,
    },
    reduced: REDUCED,
    full: REDUCED,
    larger: REDUCED,
    longer: REDUCED,
};

fn scale(s: Scale) -> StudyScale {
    SCALES.at(s)
}

/// The scale the study stands on: the reduced one (the smoke one for plumbing tests).
fn s_or_reduced(s: Scale) -> Scale {
    if s == Scale::Smoke {
        Scale::Smoke
    } else {
        Scale::Reduced
    }
}

/// The reduced scale's own runs: the fig1 grid (shared with fig1d and fig1e).
fn reduced(s: Scale) -> MixtureSweep {
    let s = s_or_reduced(s);
    let p = fig1::scale(s);
    fig1::sweep_over(s, None, MixtureSweep::grid(p.zeta_extensile, p.zeta_contractile))
}

fn study_sweep(s: Scale, lattice: [usize; 2], t_end: f64, points: Vec<(f64, f64)>) -> MixtureSweep {
    let base = reduced(s).base;
    MixtureSweep {
        family: FAMILY,
        base: RunConfig { lattice, t_end, ..base },
        points,
        replicates: scale(s).replicates,
        first_replicate: 0,
    }
}

/// The study's three arms: the reduced grid (Fig. 1's runs), the longer runs and the
/// larger ones.
fn arms(s: Scale) -> [MixtureSweep; 3] {
    [reduced(s), longer(s), larger(s)]
}

fn longer(s: Scale) -> MixtureSweep {
    let p = scale(s);
    study_sweep(s, p.longer_lattice, p.longer_t_end, reduced(s).points)
}

/// The larger runs' points: the reduced grid's critical curves (`fig1::critical_points`).
fn larger(s: Scale) -> MixtureSweep {
    let p = scale(s);
    let grid = fig1::scale(s_or_reduced(s));
    let points = fig1::critical_points(grid.zeta_extensile, grid.zeta_contractile);
    study_sweep(s, p.larger_lattice, p.larger_t_end, points)
}

/// The cells and t_end of the larger arm's runs (s2's larger check is compared with them).
pub(super) fn larger_setup() -> (usize, f64) {
    let p = scale(Scale::Larger);
    (p.larger_lattice[0] * p.larger_lattice[1], p.larger_t_end)
}

pub struct ScaleStudy;

/// The rows of each setup (reduced; longer at each horizon; larger), the reduced scale first.
fn setups(rows: &[MixtureRow]) -> Vec<(String, Vec<MixtureRow>)> {
    let reduced_cells = rows.iter().find(|r| r.family == fig1::FAMILY).map(|r| r.n_cells);
    let label = |r: &MixtureRow| {
        let which = if r.family == fig1::FAMILY {
            "reduced"
        } else if Some(r.n_cells) == reduced_cells {
            "longer"
        } else {
            "larger"
        };
        format!("{which}: {} cells, t = {}", r.n_cells, r.t_end)
    };
    let mut out: Vec<(String, Vec<MixtureRow>)> = Vec::new();
    for r in rows {
        let l = label(r);
        match out.iter_mut().find(|(k, _)| *k == l) {
            Some((_, v)) => v.push(r.clone()),
            None => out.push((l, vec![r.clone()])),
        }
    }
    out.sort_by(|(a, x), (b, y)| {
        (!a.starts_with("reduced"), x[0].n_cells)
            .cmp(&(!b.starts_with("reduced"), y[0].n_cells))
            .then(x[0].t_end.total_cmp(&y[0].t_end))
    });
    out
}

/// Claims 1–3 on one setup's rows, each on the curves the setup covers completely.
/// Claim 1 only by its second half (SI at t_end): its first, SI(0), is the initial
/// tissue, the same construction in every setup (fig1c judges it on 10 replicates).
fn claims_of(rows: &[MixtureRow], full_e: &[f64], full_c: &[f64]) -> Vec<Claim> {
    let mut claims = Vec::new();
    let at = |ze: f64, zc: f64| {
        rows.iter()
            .filter(move |r| r.zeta_extensile == ze && r.zeta_contractile == zc)
    };
    if at(SHOWCASE.0, SHOWCASE.1).next().is_some() {
        let end = Point {
            x: 0.0,
            values: at(SHOWCASE.0, SHOWCASE.1).map(|r| r.si_end).collect(),
        };
        claims.push(Claim::from_parts(
            "1",
            fig1::CLAIM_1,
            format!("the second half of fig1c's rule: {}", fig1::sorted_well_rule()),
            vec![sorted_well(&end)],
        ));
    }
    let claim2 = fig1::whole_curves(rows, full_c);
    if !claim2.is_empty() {
        claims.push(monotonic_in_contractility(&claim2));
    }
    let strongest = full_c[0];
    if full_e.iter().all(|&ze| at(ze, strongest).next().is_some()) {
        claims.push(interior_maximum_in_extensility(rows));
    }
    claims
}

/// The replicates of each (ζe, ζc) point of a setup.
fn points(rows: &[MixtureRow]) -> Vec<((f64, f64), Point)> {
    let mut keys: Vec<(f64, f64)> = rows.iter().map(|r| (r.zeta_extensile, r.zeta_contractile)).collect();
    keys.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    keys.dedup();
    keys.into_iter()
        .map(|k| {
            let values = rows
                .iter()
                .filter(|r| (r.zeta_extensile, r.zeta_contractile) == k)
                .map(|r| r.si_end)
                .collect();
            (k, Point { x: 0.0, values })
        })
        .collect()
}

/// "The setup keeps the reference's ranking of the points": no pair of common points is
/// significantly ordered one way in the reference and significantly the other way in the
/// setup (each a 95 % Welch interval of the difference excluding zero). Reports Kendall's
/// τ of the point means too.
fn same_ranking(
    label: &str,
    reference_name: &str,
    reference: &[((f64, f64), Point)],
    here: &[((f64, f64), Point)],
) -> ClaimPart {
    let r = ranking(reference, here);
    ClaimPart {
        scope: label.into(),
        verdict: Verdict::from_bool(r.ordered > 0 && r.reversed == 0),
        numbers: format!(
            "Kendall τ of the mean SI of {} common points {:.2}; of {} pairs significantly ordered {reference_name}, {} significantly reversed here, {} not significantly ordered here",
            r.common, r.tau, r.ordered, r.reversed, r.unresolved
        ),
    }
}

impl Experiment for ScaleStudy {
    fn name(&self) -> &'static str {
        "fig1-scale"
    }
    fn caption(&self) -> &'static str {
        "scale study: claims 1–3 judged on longer and larger runs than the reduced scale's (beyond the paper)"
    }
    fn scale_note(&self, s: Scale) -> String {
        let p = scale(s);
        let n = |l: [usize; 2]| l[0] * l[1];
        format!(
            "the reduced fig1 grid, against {} replicates of: {} cells to t = {} on the whole grid (read at t = {}), and {} cells to t = {} at {} points{}",
            p.replicates,
            n(p.longer_lattice),
            p.longer_t_end,
            p.horizons.iter().map(f64::to_string).collect::<Vec<_>>().join(", "),
            n(p.larger_lattice),
            p.larger_t_end,
            larger(s).points.len(),
            if s == Scale::Full {
                " (defined against the reduced scale: the same at full scale)"
            } else {
                ""
            }
        )
    }
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<Planned> {
        let mut arms = arms(s);
        if let Some(k) = seeds {
            arms.iter_mut().for_each(|sw| sw.replicates = k);
        }
        arms.iter().enumerate().flat_map(|(k, arm)| arm.runs_in(k)).collect()
    }
    fn check(&self) -> Check {
        Check::None("the study is itself the check of claims 1–3, on larger and longer runs")
    }
    /// One of the study's own runs: claim 1's point among the longer runs. (A larger run
    /// costs four times as much; any change to the physics changes every trajectory, and
    /// the larger runs' configs are checked by their sha256 like every other run's.)
    fn spot_checks(&self, s: Scale, plan: &[Planned]) -> Vec<usize> {
        let probe = longer(s).run(SHOWCASE, 0);
        spot_of(plan, &probe)
    }
    fn drawn(&self, _: &[Planned]) -> Vec<usize> {
        Vec::new()
    }
}

impl Figure for ScaleStudy {
    type Rows = Vec<MixtureRow>;
    fn rows(&self, s: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Self::Rows> {
        let c = run.config();
        let replicate = plan[index].replicate;
        let arm = &arms(s)[plan[index].series];
        let family = arm.family;
        let p = scale(s);
        let horizons = if (c.lattice, c.t_end) == (p.longer_lattice, p.longer_t_end) {
            p.horizons.to_vec()
        } else {
            vec![c.t_end]
        };
        let rows: Vec<MixtureRow> = horizons
            .iter()
            .map(|&h| MixtureRow::of(family, run, replicate, h))
            .collect();
        Ok(rows)
    }
    fn plot(&self, _: &[RunData], rows: &Self::Rows, svg: &Path) -> Result<()> {
        let (top_e, top_c) = (
            *distinct(rows, |r| r.zeta_extensile).last().expect("rows"),
            distinct(rows, |r| r.zeta_contractile)[0],
        );
        let panel =
            |title: String, x_label: &str, fixed: &dyn Fn(&MixtureRow) -> bool, x: &dyn Fn(&MixtureRow) -> f64| {
                let series = setups(rows)
                    .into_iter()
                    .map(|(label, rows)| mean_and_error(label, curve(&rows, fixed, x)))
                    .filter(|s| s.points.len() > 1)
                    .collect();
                LinePlot {
                    title,
                    x_label: x_label.into(),
                    y_label: "SI (mean ± s.e. over replicates)".into(),
                    series,
                    dotted_y: vec![0.5],
                    dashed_x: Vec::new(),
                    y_range: Some((0.4, 1.0)),
                    log_axes: false,
                    legend: Legend::UpperRight,
                }
            };
        line_plots(
            svg,
            &[
                panel(
                    format!("claim 2: SI vs |ζc| at ζe = {top_e}"),
                    "|ζc|",
                    &|r| r.zeta_extensile == top_e,
                    &|r| r.zeta_contractile.abs(),
                ),
                panel(
                    format!("claim 3: SI vs ζe at ζc = {top_c}"),
                    "ζe",
                    &|r| r.zeta_contractile == top_c,
                    &|r| r.zeta_extensile,
                ),
            ],
        )
    }
    fn judge(&self, rows: &Self::Rows, source: &Path) -> Result<Vec<Claim>> {
        let all = setups(rows);
        let Some((_, reference)) = all.first().filter(|(label, _)| label.starts_with("reduced")) else {
            return Err(Error::BadData {
                path: source.into(),
                message: "no rows of the reduced scale (family fig1) to compare with".into(),
            });
        };
        let (full_e, full_c) = (
            distinct(reference, |r| r.zeta_extensile),
            distinct(reference, |r| r.zeta_contractile),
        );
        // Claims 1–3, one part per (setup, curve); the setups' claims side by side.
        let per_setup: Vec<(&String, Vec<Claim>)> = all
            .iter()
            .map(|(label, rows)| (label, claims_of(rows, &full_e, &full_c)))
            .collect();
        let mut claims = Vec::new();
        for id in ["1", "2", "3"] {
            let mut first: Option<&Claim> = None;
            let mut parts = Vec::new();
            for (label, setup_claims) in &per_setup {
                for c in setup_claims.iter().filter(|c| c.id == id) {
                    first.get_or_insert(c);
                    parts.extend(c.parts.iter().map(|p| ClaimPart {
                        scope: format!("{label} — {}", p.scope),
                        ..p.clone()
                    }));
                }
            }
            if let Some(c) = first {
                claims.push(Claim::from_parts(id, &c.statement, c.rule.clone(), parts));
            }
        }
        let reference_points = points(reference);
        claims.push(Claim::from_parts(
            "ranking",
            "the longer and larger runs keep the reduced scale's ranking of the grid points by SI at t_end",
            "no pair of common points significantly ordered (95 % Welch interval of the difference) at the reduced scale is significantly ordered the other way in the setup".into(),
            all.iter()
                .skip(1)
                .map(|(label, rows)| same_ranking(label, "at the reduced scale", &reference_points, &points(rows)))
                .collect(),
        ));
        // How the ranking settles with time: each horizon of the longer runs against their
        // last (the same runs, so a pair ordered there and not yet here is still sorting).
        let longer: Vec<&(String, Vec<MixtureRow>)> =
            all.iter().filter(|(label, _)| label.starts_with("longer")).collect();
        if let Some(((last_label, last_rows), earlier)) = longer.split_last() {
            let last_points = points(last_rows);
            claims.push(Claim::from_parts(
                "settled",
                &format!("the ranking of the grid points at each earlier horizon is the one at {last_label}"),
                format!("no pair of points significantly ordered (95 % Welch interval) at {last_label} is significantly ordered the other way at the earlier horizon; the pairs not yet ordered show how far the ranking has settled"),
                earlier
                    .iter()
                    .map(|(label, rows)| same_ranking(label, &format!("at {last_label}"), &last_points, &points(rows)))
                    .collect(),
            ));
        }
        Ok(claims)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each run is declared in the arm whose lattice and t_end it has (a longer run's rows
    /// are read at the horizons by those), and they differ between the arms at every scale.
    #[test]
    fn each_run_is_declared_in_the_one_arm_of_its_lattice_and_t_end() {
        for s in Scale::ALL {
            let arms = arms(s);
            for (i, a) in arms.iter().enumerate() {
                for b in &arms[i + 1..] {
                    assert_ne!((a.base.lattice, a.base.t_end), (b.base.lattice, b.base.t_end), "{s:?}");
                }
            }
            for p in ScaleStudy.runs(s, None) {
                let arm = &arms[p.series];
                assert_eq!(
                    (arm.base.lattice, arm.base.t_end),
                    (p.config.lattice, p.config.t_end),
                    "{s:?}"
                );
            }
        }
    }
}
