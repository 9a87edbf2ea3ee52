//! The Fig. 1 scale study (beyond the paper): does the reduced scale judge claims 1–3 as
//! longer and larger runs do? It runs, with independent replicates (seed family
//! `fig1-scale`, so none shares a tissue with the reduced runs):
//! - **longer**: the reduced tissue (16 × 16) on the whole grid to t = 10⁵ (five times
//!   the reduced t_end), each run also read at the earlier horizons of `HORIZONS` — a run
//!   read at horizon h is exactly the run that would have stopped at h;
//! - **larger**: the paper's tissue (32 × 32) at the claims' critical points (the ζe = 0.8
//!   curve of claim 2, the ζc = −0.8 curve of claim 3, and claim 1's point);
//!
//! and judges claims 1–3 on each (setup, horizon) with the rules of `fig1`, next to the
//! reduced scale itself. Its verdict per setup: every part of claims 1–3 that both judge
//! gets the same verdict there as at the reduced scale; its numbers give the Kendall τ of
//! the grid points' ranking (by mean SI) against the reduced scale's.
//!
//! This is how the reduced t_end was picked (see the README's table): the ranking and
//! the verdicts of the longer runs read at horizon h stop changing from h = REDUCED_T_END on.

use super::fig1::{self, interior_maximum_in_extensility, monotonic_in_contractility, sorts, SHOWCASE};
use super::stats::{kendall_tau, mean, Point};
use super::sweep::{curve, distinct, mixture_point, replicate_index, replicate_seed, MixtureRow, MixtureSweep};
use super::{Claim, ClaimPart, Experiment, Scale, Table, Verdict};
use crate::error::Result;
use crate::jobs::RunData;
use crate::plot::{line_plots, LinePlot, Series};
use crate::run::RunConfig;
use std::path::Path;

/// The seed family of the study's own runs.
const FAMILY: &str = "fig1-scale";

/// Everything that differs between scales.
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

fn scale(s: Scale) -> StudyScale {
    match s {
        // The study is defined against the reduced scale; at full scale it is the same.
        Scale::Reduced | Scale::Full => StudyScale {
            replicates: 3,
            longer_lattice: [16, 16],
            longer_t_end: 5e4,
            horizons: &[1e4, 2e4, 3e4, 4e4, 5e4],
            larger_lattice: [32, 32],
            larger_t_end: 2e4,
        },
        Scale::Smoke => StudyScale {
            replicates: 3,
            longer_lattice: [6, 6],
            longer_t_end: 100.0,
            horizons: &[50.0, 100.0],
            larger_lattice: [8, 8],
            larger_t_end: 50.0,
        },
    }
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
    }
}

fn longer(s: Scale) -> MixtureSweep {
    let p = scale(s);
    study_sweep(s, p.longer_lattice, p.longer_t_end, reduced(s).points)
}

/// The larger runs' points: the largest ζe's curve (claim 2), the strongest ζc's curve
/// (claim 3), and the showcase point (claim 1).
fn larger(s: Scale) -> MixtureSweep {
    let p = scale(s);
    let grid = fig1::scale(s_or_reduced(s));
    let (top_e, top_c) = (
        *grid.zeta_extensile.last().expect("a grid"),
        *grid.zeta_contractile.last().expect("a grid"),
    );
    let mut points: Vec<(f64, f64)> = grid.zeta_contractile.iter().map(|&zc| (top_e, zc)).collect();
    let mut more: Vec<(f64, f64)> = grid.zeta_extensile.iter().map(|&ze| (ze, top_c)).collect();
    if grid.zeta_extensile.contains(&SHOWCASE.0) {
        more.push(SHOWCASE);
    }
    for p in more {
        if !points.contains(&p) {
            points.push(p);
        }
    }
    study_sweep(s, p.larger_lattice, p.larger_t_end, points)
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
fn claims_of(rows: &[MixtureRow], full_e: &[f64], full_c: &[f64]) -> Vec<Claim> {
    let mut claims = Vec::new();
    let at = |ze: f64, zc: f64| {
        rows.iter()
            .filter(move |r| r.zeta_extensile == ze && r.zeta_contractile == zc)
    };
    if at(SHOWCASE.0, SHOWCASE.1).next().is_some() {
        let point = |v: Vec<f64>| Point { x: 0.0, values: v };
        claims.push(sorts(
            &point(at(SHOWCASE.0, SHOWCASE.1).map(|r| r.si_start).collect()),
            &point(at(SHOWCASE.0, SHOWCASE.1).map(|r| r.si_end).collect()),
        ));
    }
    let complete = |ze: f64| full_c.iter().all(|&zc| at(ze, zc).next().is_some());
    let claim2: Vec<MixtureRow> = rows.iter().filter(|r| complete(r.zeta_extensile)).cloned().collect();
    if !claim2.is_empty() {
        claims.push(monotonic_in_contractility(&claim2));
    }
    let strongest = full_c[0];
    if full_e.iter().all(|&ze| at(ze, strongest).next().is_some()) {
        claims.push(interior_maximum_in_extensility(rows));
    }
    claims
}

/// Every (claim, part) verdict of a setup.
fn verdicts(claims: &[Claim]) -> Vec<(String, Verdict, String)> {
    claims
        .iter()
        .flat_map(|c| {
            c.parts
                .iter()
                .map(move |p| (format!("claim {}, {}", c.id, p.scope), p.verdict, p.numbers.clone()))
        })
        .collect()
}

/// Mean SI per (ζe, ζc) point of a setup.
fn point_means(rows: &[MixtureRow]) -> Vec<((f64, f64), f64)> {
    let mut points: Vec<(f64, f64)> = rows.iter().map(|r| (r.zeta_extensile, r.zeta_contractile)).collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    points.dedup();
    points
        .into_iter()
        .map(|p| {
            let v: Vec<f64> = rows
                .iter()
                .filter(|r| (r.zeta_extensile, r.zeta_contractile) == p)
                .map(|r| r.si_end)
                .collect();
            (p, mean(&v))
        })
        .collect()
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
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<RunConfig> {
        let mut own = [longer(s), larger(s)];
        if let Some(k) = seeds {
            own.iter_mut().for_each(|sw| sw.replicates = k);
        }
        let mut runs = reduced(s).runs();
        runs.extend(own.iter().flat_map(MixtureSweep::runs));
        runs
    }
    fn rows(&self, s: Scale, plan: &[RunConfig], index: usize, run: &RunData) -> Result<Table> {
        let c = run.config();
        let replicate = replicate_index(plan, index);
        let point = mixture_point(c.zeta_extensile, c.zeta_contractile);
        let family = if replicate_seed(fig1::FAMILY, &point, replicate) == c.seed {
            fig1::FAMILY
        } else {
            FAMILY
        };
        let p = scale(s);
        let horizons = if family == FAMILY && c.lattice == p.longer_lattice && c.t_end == p.longer_t_end {
            p.horizons.to_vec()
        } else {
            vec![c.t_end]
        };
        let rows: Vec<MixtureRow> = horizons
            .iter()
            .map(|&h| MixtureRow::of(family, run, replicate, h))
            .collect();
        Ok(Table::of(&rows))
    }
    /// One run of each of the study's own setups: claim 1's point among the longer runs,
    /// and the larger runs' ζe = 0 point (no T1s: the cheapest).
    fn spot_checks(&self, s: Scale, plan: &[RunConfig]) -> Vec<usize> {
        let strongest = *fig1::scale(s_or_reduced(s)).zeta_contractile.last().expect("a grid");
        [longer(s).run(SHOWCASE, 0), larger(s).run((0.0, strongest), 0)]
            .iter()
            .filter_map(|c| plan.iter().position(|p| p == c))
            .collect()
    }
    fn plot(&self, _: &[RunData], table: &Table, out: &Path) -> Result<()> {
        let rows: Vec<MixtureRow> = table.records(&out.join("fig1-scale.csv"))?;
        let (top_e, top_c) = (
            *distinct(&rows, |r| r.zeta_extensile).last().expect("rows"),
            distinct(&rows, |r| r.zeta_contractile)[0],
        );
        let panel =
            |title: String, x_label: &str, fixed: &dyn Fn(&MixtureRow) -> bool, x: &dyn Fn(&MixtureRow) -> f64| {
                let series = setups(&rows)
                    .into_iter()
                    .map(|(label, rows)| {
                        let points = curve(&rows, fixed, x);
                        Series {
                            label,
                            points: points.iter().map(|p| (p.x, p.mean())).collect(),
                            errors: points.iter().map(Point::se).collect(),
                            ..Series::default()
                        }
                    })
                    .filter(|s| s.points.len() > 1)
                    .collect();
                LinePlot {
                    title,
                    x_label: x_label.into(),
                    y_label: "SI (mean ± s.e. over replicates)".into(),
                    series,
                    dotted_y: vec![0.5],
                    y_range: Some((0.4, 1.0)),
                }
            };
        line_plots(
            &out.join("fig1-scale.svg"),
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
    fn judge(&self, table: &Table, source: &Path) -> Result<Vec<Claim>> {
        let rows: Vec<MixtureRow> = table.records(source)?;
        let all = setups(&rows);
        let Some((reference_label, reference_rows)) = all.first() else {
            return Ok(vec![]);
        };
        let (full_e, full_c) = (
            distinct(reference_rows, |r| r.zeta_extensile),
            distinct(reference_rows, |r| r.zeta_contractile),
        );
        let reference = verdicts(&claims_of(reference_rows, &full_e, &full_c));
        let reference_means = point_means(reference_rows);
        let mut claims = Vec::new();
        for (label, rows) in all.iter().skip(1) {
            let here = verdicts(&claims_of(rows, &full_e, &full_c));
            let parts: Vec<ClaimPart> = here
                .iter()
                .filter_map(|(scope, verdict, numbers)| {
                    let (_, ref_verdict, _) = reference.iter().find(|(s, _, _)| s == scope)?;
                    Some(ClaimPart {
                        scope: scope.clone(),
                        verdict: Verdict::from_bool(verdict == ref_verdict),
                        numbers: format!("reduced {ref_verdict}, here {verdict}: {numbers}"),
                    })
                })
                .collect();
            let means = point_means(rows);
            let (a, b): (Vec<f64>, Vec<f64>) = means
                .iter()
                .filter_map(|(p, m)| reference_means.iter().find(|(q, _)| q == p).map(|(_, r)| (*r, *m)))
                .unzip();
            let mut claim = Claim::from_parts(
                "scale",
                &format!("{label} judges claims 1–3 as the {reference_label} does"),
                "every part of claims 1–3 judged at both gets the same verdict at both (fig1's rules)".into(),
                parts,
            );
            claim.numbers = format!(
                "Kendall τ of the {} common points' mean SI against the reduced scale: {:.2}; {}",
                a.len(),
                kendall_tau(&a, &b),
                claim.numbers
            );
            claims.push(claim);
        }
        Ok(claims)
    }
}
