//! Reproduces Fig. S2, a stiffer target shape: Fig. 1's sweep at p0 = 3.85 (Fig. 1 has
//! 3.95), nearer the passive rigidity transition (p* ≈ 3.81–3.94). The figure: the
//! (ζe, ζc) = (0.1, −0.4) mixture at t_end (replicate 0), SI at t_end vs ζc (one curve
//! per ζe) and SI at t_end vs ζe (one curve per ζc), mean ± standard error over
//! replicates of SI at t_end (the mean over the final fifth of each run). The module
//! describes a figure by its target shape, grid, snapshot point and claim, so that
//! Fig. S3 (p0 = 1, a wider grid) is the same description with other values.
//!
//! The runs are Fig. 1's grid, tissue, times and replicates with p0 changed, and seeds
//! of their own (family `s2`: every (point, replicate) its own random tissue).
//!
//! Claim 6, "claims 2–3 still hold at p0 = 3.85", is judged with claims 2 and 3's own
//! rules (`fig1::monotonic_in_contractility`, `fig1::interior_maximum_in_extensility`)
//! on this grid, each of their parts reported.
//!
//! The reduced scale is Fig. 1's: 256 cells (16 × 16), t_end = 3×10⁴, 5 replicates per
//! point (the paper: 1024 cells, 6×10⁵). Fig. 1's scale study (`fig1_scale`) measures at
//! p0 = 3.95 that the grid's ranking has settled by then. At p0 = 3.85 the measured
//! check is within the runs (a copy of this module reading each run as if it had ended
//! at 2×10⁴): every part's verdict is the same at 2×10⁴ as at 3×10⁴, and Kendall τ of
//! the 25 active points' means between the two is 0.83; no larger or longer runs of
//! its own yet (README: "A stiffer target shape at the reduced scale (s2)").

use super::fig1::{self, grid_plot, interior_maximum_in_extensility, monotonic_in_contractility};
use super::snapshot::final_at;
use super::sweep::{mixture_rows, MixtureRow, MixtureSweep};
use super::{Claim, ClaimPart, Experiment, Scale, Table};
use crate::error::Result;
use crate::jobs::RunData;
use crate::measure::segregation_index;
use crate::plot::{panels, LinePlot, Panel, Snapshot};
use crate::run::RunConfig;
use std::path::Path;

/// A Fig. 1 sweep at another target shape.
pub(super) struct TargetShape {
    name: &'static str,
    caption: &'static str,
    /// The seed family.
    family: &'static str,
    p0: f64,
    /// The (ζe, ζc) grid at a scale.
    grid: fn(Scale) -> (&'static [f64], &'static [f64]),
    /// The snapshot's point (replicate 0 at t_end).
    shown: (f64, f64),
    /// A dashed line on the ζe axis.
    threshold: Option<f64>,
    judge: fn(&[MixtureRow]) -> Claim,
}

impl TargetShape {
    /// Fig. 1's tissue, times and replicates at this p0 over this grid, with seeds of its own.
    fn sweep(&self, s: Scale, seeds: Option<usize>) -> MixtureSweep {
        let (ze, zc) = (self.grid)(s);
        let fig1 = fig1::sweep_over(s, seeds, MixtureSweep::grid(ze, zc));
        MixtureSweep {
            family: self.family,
            base: RunConfig {
                p0: self.p0,
                ..fig1.base
            },
            ..fig1
        }
    }
}

fn fig1_grid(s: Scale) -> (&'static [f64], &'static [f64]) {
    let p = fig1::scale(s);
    (p.zeta_extensile, p.zeta_contractile)
}

const CLAIM_6: &str = "claims 2–3 still hold at p0 = 3.85";

/// A claim's parts, each scope prefixed with `prefix`.
fn prefixed(claim: Claim, prefix: &str) -> impl Iterator<Item = ClaimPart> + '_ {
    claim.parts.into_iter().map(move |p| ClaimPart {
        scope: format!("{prefix}{}", p.scope),
        ..p
    })
}

/// Claim 6: claims 2 and 3 on the grid's rows, every part of each.
fn claims_2_and_3_hold(rows: &[MixtureRow]) -> Claim {
    let (two, three) = (monotonic_in_contractility(rows), interior_maximum_in_extensility(rows));
    let rule = format!("claim 2's rule: {}; claim 3's rule: {}", two.rule, three.rule);
    let parts = prefixed(two, "claim 2, ").chain(prefixed(three, "claim 3, ")).collect();
    Claim::from_parts("6", CLAIM_6, rule, parts)
}

impl Experiment for TargetShape {
    fn name(&self) -> &'static str {
        self.name
    }
    fn caption(&self) -> &'static str {
        self.caption
    }
    fn scale_note(&self, s: Scale) -> String {
        let p = fig1::scale(s);
        let (ze, zc) = (self.grid)(s);
        format!(
            "p0 = {}; {} cells, t_end = {}, {} × {} (ζe, ζc) grid, {} replicates per point — {}",
            self.p0,
            p.lattice[0] * p.lattice[1],
            p.t_end,
            ze.len(),
            zc.len(),
            p.replicates,
            match s {
                Scale::Full => "the paper's sizes and times",
                Scale::Reduced => "Fig. 1's reduced scale, whose scale study is at p0 = 3.95 (module doc)",
                Scale::Smoke => "plumbing only",
            }
        )
    }
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<RunConfig> {
        self.sweep(s, seeds).runs()
    }
    fn rows(&self, _: Scale, plan: &[RunConfig], index: usize, run: &RunData) -> Result<Table> {
        Ok(mixture_rows(self.family, plan, index, run))
    }
    fn plot(&self, runs: &[RunData], table: &Table, out: &Path) -> Result<()> {
        let rows: Vec<MixtureRow> = table.records(&out.join(format!("{}.csv", self.name)))?;
        let shown = final_at(runs, self.shown)?;
        let mut row = Vec::new();
        if let Some((t, r)) = &shown {
            row.push(Panel::Tissue(Snapshot::plain(
                t,
                format!(
                    "p0 = {}, ζe = {}, ζc = {}, t = {}, SI = {:.3}",
                    self.p0,
                    self.shown.0,
                    self.shown.1,
                    r.final_state.time,
                    segregation_index(t)
                ),
            )));
        }
        row.push(Panel::Line(grid_plot(&rows, true)));
        row.push(Panel::Line(LinePlot {
            dashed_x: self.threshold.into_iter().collect(),
            ..grid_plot(&rows, false)
        }));
        panels(&out.join(format!("{}.svg", self.name)), &[row])
    }
    fn spot_checks(&self, s: Scale, plan: &[RunConfig]) -> Vec<usize> {
        // The snapshot's run: both activities on, at the figure's target shape.
        let probe = self.sweep(s, None).run(self.shown, 0);
        plan.iter().position(|c| *c == probe).into_iter().collect()
    }
    fn judge(&self, table: &Table, source: &Path) -> Result<Vec<Claim>> {
        let rows: Vec<MixtureRow> = table.records(source)?;
        Ok(vec![(self.judge)(&rows)])
    }
}

static S2: TargetShape = TargetShape {
    name: "s2",
    caption: "p0 = 3.85: the (0.1 / −0.4) mixture at t_end, SI at t_end vs ζc (one curve per ζe) and vs ζe (one \
              curve per ζc)",
    family: "s2",
    p0: 3.85,
    grid: fig1_grid,
    shown: fig1::SHOWCASE,
    threshold: None,
    judge: claims_2_and_3_hold,
};

pub(super) fn experiments() -> Vec<&'static dyn Experiment> {
    vec![&S2]
}
