//! Reproduces Figs. S2 and S3, Fig. 1's sweep at another target shape index p0 (Fig. 1
//! has 3.95, on the fluid side of the passive rigidity transition p* ≈ 3.81–3.94):
//! - **s2**, p0 = 3.85, nearer the transition: the (ζe, ζc) = (0.1, −0.4) mixture at
//!   t_end, SI at t_end vs ζc (one curve per ζe) and vs ζe (one curve per ζc), on
//!   Fig. 1's grid;
//! - **s3**, p0 = 1, a solid: the (0.6, −1.2) mixture at t_end and the same two plots on
//!   a grid reaching higher activities, ζe ∈ {0, 0.1, 0.2, 0.4, 0.6, 0.8, 1.0} and
//!   ζc ∈ {0, −0.2, −0.4, −0.8, −1.2}, with a dashed line at ζe = 0.37, the
//!   fluidisation threshold of a pure extensile tissue at p0 = 1 (Lin et al. 2023).
//!
//! The runs are Fig. 1's tissue, times and replicates with p0 changed, and seeds of
//! their own (families `s2`, `s3`: every (point, replicate) its own random tissue). Every
//! value is mean ± standard error over replicates of SI at t_end (the mean over the
//! final fifth of each run).
//!
//! Claim 6 (s2), "the sorting remains similar at p0 = 3.85", is judged with claims 2 and
//! 3's own rules (`fig1::monotonic_in_contractility`, `fig1::interior_maximum_in_extensility`)
//! on s2's grid, each of their parts reported, and point by point against Fig. 1: per ζe
//! curve, s2's SI at t_end within ±[`MIXED_BAND`] of Fig. 1's at every ζc (`stats::similar`),
//! Fig. 1's values read from fig1d's committed table beside s2's (the one judge that reads
//! a table other than its own; that table is itself verified run by run).
//!
//! Claim 7 (s3), "at p0 = 1, sorting needs ζe above the fluidisation threshold;
//! monotonic in |ζc|, non-monotonic in ζe", in parts fixed before any s3 run was made,
//! with SI's rise SI_end − SI(0) taken per run from its own random start:
//! - *needs ζe above the threshold*: for every ζe below [`THRESHOLD`] (0, 0.1, 0.2), the
//!   rise's 95 % interval lies within 0 ± [`MIXED_BAND`] at every ζc (`stats::all_within`);
//!   and at the strongest ζc some ζe above the threshold sorts: its rise stands above
//!   [`MIXED_BAND`] (`stats::some_at_least`, Bonferroni over those ζe);
//! - *monotonic in |ζc|*: claim 2's rule on every ζe above the threshold (below it
//!   nothing sorts, and a flat curve is not a rising one);
//! - *non-monotonic in ζe*: claim 3's interior-maximum rule on every ζc < 0 curve.
//!
//! The reduced scale is Fig. 1's: 256 cells (16 × 16), t_end = 3×10⁴, 5 replicates per
//! point (the paper: 1024 cells, 6×10⁵). Fig. 1's scale study (`fig1_scale`) measures at
//! p0 = 3.95 that the grid's ranking has settled by then. s2's longer check runs its
//! whole grid to 6×10⁴: every part of claims 2 and 3 keeps its verdict; the comparison
//! with Fig. 1 is undecided there (no run of Fig. 1's grid is that long). Its larger
//! check is Fig. 1's critical curves (`fig1::critical_points`) in 1024 cells, claim 2
//! judged on the whole ζe curve among them, each point compared with
//! fig1-scale's larger arm (docs/SCALES.md: "A stiffer target shape"). s3's checks are its
//! whole grid in 1024 cells (larger, 3 replicates) and to 6×10⁴ (longer, 5 replicates):
//! claim 7 is UNDECIDED at all three scales. Its ζe = 0.4 mixture jams just above the pure
//! tissue's threshold — SI stops changing by t ≈ 10⁴ though the runs make 18–23 T1s per
//! step, back and forth, and halving Δt does not change that — so its flat curve passes
//! claim 2's rule as non-decreasing at 3×10⁴ and at 1024 cells and is undecided at 6×10⁴;
//! the peaks at the two strongest ζc, undecided at 3×10⁴ and at 1024 cells, pass at 6×10⁴
//! (docs/SCALES.md: "A solid target shape").

use super::fig1::{self, grid_plot, interior_maximum_in_extensility, monotonic_in_contractility, MIXED_BAND};
use super::fig1_scale;
use super::paper::{ClaimText, Quote};
use super::scales::why;
use super::snapshot::{final_at, first_at};
use super::stats::{all_within, similar, some_at_least, Point};
use super::sweep::{compared_si, curve, distinct, mixture_rows, points_of, MixtureRow, MixtureSweep};
use super::{Check, Claim, ClaimPart, Compared, Experiment, Figure, Planned, Scale, Table, Tabled, Verdict};
use crate::error::Result;
use crate::jobs::RunData;
use crate::measure::segregation_index;
use crate::plot::{panels, LinePlot, Panel, Snapshot};
use crate::run::RunConfig;
use std::path::Path;

/// The fluidisation threshold of a pure extensile tissue at p0 = 1 (Lin et al. 2023).
const THRESHOLD: f64 = 0.37;
/// "Approximately matching" the threshold: the onset of sorting lies within this of it
/// (a quarter of its value; fixed before the onset was judged).
const ONSET_TOLERANCE: f64 = 0.1;

const S3_ZETA_E: &[f64] = &[0.0, 0.1, 0.2, 0.4, 0.6, 0.8, 1.0];
const S3_ZETA_C: &[f64] = &[0.0, -0.2, -0.4, -0.8, -1.2];

/// One of the two figures.
pub(super) struct TargetShape {
    name: &'static str,
    caption: &'static str,
    /// The seed family.
    family: &'static str,
    p0: f64,
    /// The (ζe, ζc) grid at a scale.
    grid: fn(Scale) -> (&'static [f64], &'static [f64]),
    /// The larger check runs the reduced grid's critical curves only
    /// (`fig1::critical_points`: the scale study's larger arm, which s2 is compared with),
    /// not the whole grid.
    larger_on_critical_curves: bool,
    /// Whether its larger check is made.
    check: Check,
    /// Whether its longer check is made.
    longer: Check,
    /// The snapshot's point (replicate 0 at t_end).
    shown: (f64, f64),
    /// A dashed line on the ζe axis.
    threshold: Option<f64>,
    /// The claim, from the figure's rows and its table's path (s2 reads Fig. 1's table
    /// beside it).
    judge: fn(&[MixtureRow], &Path) -> Result<Claim>,
}

impl TargetShape {
    /// Whether the scale runs the reduced grid's critical curves, not a whole grid.
    fn on_critical_curves(&self, s: Scale) -> bool {
        self.larger_on_critical_curves && s == Scale::Larger
    }

    /// The (ζe, ζc) points at a scale: its grid, or the reduced grid's critical curves.
    fn points(&self, s: Scale) -> Vec<(f64, f64)> {
        if self.on_critical_curves(s) {
            let (ze, zc) = (self.grid)(Scale::Reduced);
            fig1::critical_points(ze, zc)
        } else {
            let (ze, zc) = (self.grid)(s);
            MixtureSweep::grid(ze, zc)
        }
    }

    /// Fig. 1's tissue, times and replicates at this p0 over this grid, with seeds of its own.
    fn sweep(&self, s: Scale, seeds: Option<usize>) -> MixtureSweep {
        let fig1 = fig1::sweep_over(s, seeds, self.points(s));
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

fn s3_grid(s: Scale) -> (&'static [f64], &'static [f64]) {
    match s {
        Scale::Smoke => (&[0.0, 0.6], &[0.0, -1.2]),
        _ => (S3_ZETA_E, S3_ZETA_C),
    }
}

const CLAIM_6: &str = "the sorting remains similar at p0 = 3.85: claims 2–3 still hold, and SI at t_end is close to \
                       Fig. 1's (p0 = 3.95) at every point";

/// The experiment whose committed table holds Fig. 1's grid (read beside s2's own).
const FIG1_TABLE: &str = "fig1d";
/// The experiment whose committed table holds Fig. 1's critical curves at the larger
/// check's tissue (its larger arm).
const FIG1_LARGER: &str = "fig1-scale";
const CLAIM_7: &str =
    "at p0 = 1, sorting needs ζe above the fluidisation threshold; monotonic in |ζc|, non-monotonic in ζe";

/// A claim's parts, each scope prefixed with `prefix`.
fn prefixed(claim: Claim, prefix: &str) -> impl Iterator<Item = ClaimPart> + '_ {
    claim.parts.into_iter().map(move |p| ClaimPart {
        scope: format!("{prefix}{}", p.scope),
        ..p
    })
}

/// Fig. 1's rows of s2's tissue and time, or why there are none to compare with: at the
/// tissue and time of the scale study's larger arm (s2's larger check, written to
/// figures/checks/), that arm's rows in fig1-scale's committed table, in the directory
/// that holds checks/; at the longer check's, none (fig1d makes no runs that long);
/// otherwise fig1d's committed table beside s2's.
fn fig1_beside(source: &Path, rows: &[MixtureRow]) -> Result<std::result::Result<Vec<MixtureRow>, String>> {
    let setup = |r: &MixtureRow| (r.n_cells, r.t_end);
    let Some(ours) = rows.first().map(setup) else {
        return Ok(Err("undecided: s2 has no rows".into()));
    };
    let (path, made_by) = if ours == fig1_scale::larger_setup() {
        let record = source.parent().and_then(Path::parent).unwrap_or(Path::new(""));
        (record.join(format!("{FIG1_LARGER}.csv")), FIG1_LARGER)
    } else {
        (source.with_file_name(format!("{FIG1_TABLE}.csv")), FIG1_TABLE)
    };
    // At the longer check's tissue and time, fig1d's table is there only if fig1d declares
    // that check; if it has none, say why (its own reason).
    let longer = fig1::scale(Scale::Longer).run;
    if made_by == FIG1_TABLE && ours == (longer.cells(), longer.t_end) {
        if let Some(Check::None(why)) = super::find(FIG1_TABLE)?.check_at(Scale::Longer) {
            return Ok(Err(format!(
                "undecided: no run of Fig. 1's grid is {} cells to t = {} ({FIG1_TABLE} makes no longer check: {why})",
                ours.0, ours.1
            )));
        }
    }
    if !path.exists() {
        return Ok(Err(format!(
            "undecided: {} is not made (`cargo run --release -- figure {made_by}`)",
            path.display()
        )));
    }
    let mut fig1: Vec<MixtureRow> = Table::read(&path)?.records(&path)?;
    fig1.retain(|r| setup(r) == ours);
    match fig1.is_empty() {
        false => Ok(Ok(fig1)),
        true => Ok(Err(format!(
            "undecided: {} has no rows of s2's {} cells to t = {}",
            path.display(),
            ours.0,
            ours.1
        ))),
    }
}

/// "Remains similar", per ζe curve: at every ζc of the curve, s2's SI at t_end against
/// Fig. 1's (`stats::similar` with [`MIXED_BAND`]: "remains similar").
fn similar_to_fig1(rows: &[MixtureRow], fig1: &std::result::Result<Vec<MixtureRow>, String>) -> Vec<ClaimPart> {
    distinct(rows, |r| r.zeta_extensile)
        .into_iter()
        .map(|ze| {
            let scope = format!("similar to Fig. 1, ζe = {ze}");
            let fig1 = match fig1 {
                Ok(f) => f,
                Err(why) => {
                    return ClaimPart {
                        scope,
                        verdict: Verdict::Undecided,
                        numbers: why.clone(),
                    }
                }
            };
            let on = |rs: &[MixtureRow]| curve(rs, |r| r.zeta_extensile == ze, |r| r.zeta_contractile.abs());
            let (ours, theirs) = (on(rows), on(fig1));
            let pairs: Vec<(&Point, &Point)> = ours
                .iter()
                .filter_map(|b| theirs.iter().find(|a| a.x == b.x).map(|a| (a, b)))
                .collect();
            if pairs.len() < ours.len() {
                return ClaimPart {
                    scope,
                    verdict: Verdict::Undecided,
                    numbers: format!(
                        "undecided: Fig. 1's table lacks some of the curve's {} points",
                        ours.len()
                    ),
                };
            }
            ClaimPart::of(scope, similar(&pairs, MIXED_BAND, "|ζc|"))
        })
        .collect()
}

fn similarity_rule() -> String {
    format!(
        "per ζe, at every ζc: SI at t_end at p0 = 3.85 minus Fig. 1's at p0 = 3.95 ({FIG1_TABLE}'s committed table of \
         the same grid, tissue and time; Welch over the replicates of each): PASS when every point's 95 % interval \
         lies within ±{MIXED_BAND}; FAIL when some point's difference lies beyond ±{MIXED_BAND} (one-sided at 2.5 %, \
         Bonferroni over the curve's points); UNDECIDED otherwise"
    )
}

/// Claim 6: claims 2 and 3 on the grid's rows, every part of each (claim 2 on the whole
/// ζe curves: the larger check's critical curves cross the others at single points), and
/// the comparison with Fig. 1's grid point by point.
fn claims_2_and_3_hold_and_similar(rows: &[MixtureRow], source: &Path) -> Result<Claim> {
    let whole = fig1::whole_curves(rows, &distinct(rows, |r| r.zeta_contractile));
    let (two, three) = (
        monotonic_in_contractility(&whole),
        interior_maximum_in_extensility(rows),
    );
    let rule = format!(
        "claim 2's rule: {}; claim 3's rule: {}; similar: {}",
        two.rule,
        three.rule,
        similarity_rule()
    );
    let fig1 = fig1_beside(source, rows)?;
    let parts = prefixed(two, "claim 2, ")
        .chain(prefixed(three, "claim 3, "))
        .chain(similar_to_fig1(rows, &fig1))
        .collect();
    Ok(Claim::from_parts("6", CLAIM_6, rule, parts))
}

/// Claim 7 has no sibling table to read.
fn sorting_above_the_threshold_from(rows: &[MixtureRow], _: &Path) -> Result<Claim> {
    Ok(sorting_above_the_threshold(rows))
}

/// The rise SI_end − SI(0) over ζe (or ζc) along the rows that `keep` selects.
fn rises(rows: &[MixtureRow], keep: impl Fn(&MixtureRow) -> bool, x: fn(&MixtureRow) -> f64) -> Vec<Point> {
    points_of(rows.iter().filter(|r| keep(r)), |r| x(r), |r| r.si_end - r.si_start)
}

/// Claim 7 on s3's rows.
fn sorting_above_the_threshold(rows: &[MixtureRow]) -> Claim {
    let zes = distinct(rows, |r| r.zeta_extensile);
    let strongest = distinct(rows, |r| r.zeta_contractile)[0];
    let mut parts: Vec<ClaimPart> = zes
        .iter()
        .filter(|&&ze| ze < THRESHOLD)
        .map(|&ze| {
            let along = rises(rows, |r| r.zeta_extensile == ze, |r| r.zeta_contractile);
            ClaimPart::of(
                format!("ζe = {ze} (below {THRESHOLD}): no sorting at any ζc"),
                all_within(&along, 0.0, MIXED_BAND, "ζc"),
            )
        })
        .collect();
    let above = rises(
        rows,
        |r| r.zeta_contractile == strongest && r.zeta_extensile > THRESHOLD,
        |r| r.zeta_extensile,
    );
    parts.push(ClaimPart::of(
        format!("ζc = {strongest}: sorts at some ζe above {THRESHOLD}"),
        some_at_least(&above, MIXED_BAND, "ζe"),
    ));
    parts.push(onset(rows));
    let fluid: Vec<MixtureRow> = rows.iter().filter(|r| r.zeta_extensile > THRESHOLD).cloned().collect();
    parts.extend(prefixed(monotonic_in_contractility(&fluid), "monotonic in |ζc|, "));
    parts.extend(fig1::peaks_in_extensility(rows).into_iter().map(|p| ClaimPart {
        scope: format!("non-monotonic in ζe, {}", p.scope),
        ..p
    }));
    Claim::from_parts(
        "7",
        CLAIM_7,
        format!(
            "with SI's rise SI_end − SI(0) per run from its own start: for every ζe below the threshold {THRESHOLD}, \
             the rise's 95 % interval lies within 0 ± {MIXED_BAND} at every ζc; at the strongest ζc some ζe above \
             the threshold has its rise above {MIXED_BAND} (one-sided lower bound at 2.5 % / points, Bonferroni); \
             the onset of sorting, between the last grid ζe at which no ζc sorts (and none below it does) and the \
             first at which some ζc sorts (its rise's lower bound above {MIXED_BAND}, Bonferroni over ζc), lies \
             within {THRESHOLD} ± {ONSET_TOLERANCE}: PASS when both ends do, FAIL when neither end is within and the \
             threshold is not between them, UNDECIDED when the bracket is wider than that; claim 2's rule \
             ({}) on every ζe above the threshold; claim 3's peak rule ({})",
            fig1::non_decreasing_rule(),
            fig1::peak_rule()
        ),
        parts,
    )
}

/// Where along ζe sorting starts: the last grid ζe at which no ζc sorts (nor at any
/// smaller ζe), and the first at which some ζc does, by the rises' rules (None for either
/// if there is none).
fn onset_ends(rows: &[MixtureRow]) -> (Option<f64>, Option<f64>) {
    let along = |ze: f64| rises(rows, |r| r.zeta_extensile == ze, |r| r.zeta_contractile);
    let mut ascending = distinct(rows, |r| r.zeta_extensile);
    ascending.sort_by(f64::total_cmp);
    let still = |ze: f64| all_within(&along(ze), 0.0, MIXED_BAND, "ζc").holds();
    let sorts = |ze: f64| some_at_least(&along(ze), MIXED_BAND, "ζc").holds();
    let below = ascending.iter().take_while(|&&ze| still(ze)).last().copied();
    let first = ascending.iter().find(|&&ze| sorts(ze)).copied();
    (below, first)
}

/// The onset of sorting along ζe as a bracket of two grid ζe (see [`onset_ends`]).
pub(super) fn onset_bracket(rows: &[MixtureRow]) -> Option<(f64, f64)> {
    match onset_ends(rows) {
        (Some(a), Some(b)) => Some((a, b)),
        _ => None,
    }
}

/// Claim 7's onset part: where along ζe sorting starts, against the threshold.
fn onset(rows: &[MixtureRow]) -> ClaimPart {
    let scope = format!("onset of sorting in ζe vs {THRESHOLD}");
    let (below, first) = onset_ends(rows);
    let (Some(a), Some(b)) = (below, first) else {
        return ClaimPart {
            scope,
            verdict: Verdict::Undecided,
            numbers: format!(
                "undecided: no onset located (last ζe without sorting from ζe = 0 up: {below:?}; first ζe with sorting: {first:?})"
            ),
        };
    };
    let near = |ze: f64| (ze - THRESHOLD).abs() <= ONSET_TOLERANCE + 1e-12;
    let (verdict, reading) = if near(a) && near(b) {
        (Verdict::Pass, "within")
    } else if !(near(a) || near(b) || (a < THRESHOLD && THRESHOLD < b)) {
        (Verdict::Fail, "away from")
    } else {
        (Verdict::Undecided, "undecided: the grid's bracket is wider than")
    };
    ClaimPart {
        scope,
        verdict,
        numbers: format!(
            "onset between ζe = {a} (no ζc sorts there or below) and ζe = {b} (the first ζe at which some ζc sorts); {reading} {THRESHOLD} ± {ONSET_TOLERANCE}"
        ),
    }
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
        let points = if self.on_critical_curves(s) {
            format!(
                "Fig. 1's critical curves ({} points: the largest ζe's over every ζc, the strongest ζc's over every \
                 ζe; fig1-scale's larger arm)",
                self.points(s).len()
            )
        } else {
            let (ze, zc) = (self.grid)(s);
            format!("{} × {} (ζe, ζc) grid", ze.len(), zc.len())
        };
        format!(
            "p0 = {}; {} cells, t_end = {}, {points}, {} replicates per point — {}",
            self.p0,
            p.run.cells(),
            p.run.t_end,
            p.run.replicates,
            why(
                s,
                "Fig. 1's reduced scale, whose scale study is at p0 = 3.95 (module doc)"
            )
        )
    }
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<Planned> {
        self.sweep(s, seeds).runs()
    }
    /// s3's larger check is its whole grid; s2's the critical curves of Fig. 1's grid, which
    /// it compares with fig1-scale's larger arm point by point.
    fn check(&self) -> Check {
        self.check
    }
    fn longer(&self) -> Check {
        self.longer
    }
    /// The first run at the snapshot's point.
    fn drawn(&self, plan: &[Planned]) -> Vec<usize> {
        first_at(plan, self.shown).into_iter().collect()
    }
    fn spot_checks(&self, s: Scale, plan: &[Planned]) -> Vec<usize> {
        // The snapshot's run: both activities on, at the figure's target shape; where the
        // snapshot's point is not run (s2's critical curves), the first run with both on.
        let probe = self.sweep(s, None).run(self.shown, 0);
        let both_on = |p: &Planned| p.config.zeta_first != 0.0 && p.config.zeta_second != 0.0;
        plan.iter()
            .position(|p| p.config == probe)
            .or_else(|| plan.iter().position(both_on))
            .into_iter()
            .collect()
    }
}

impl Figure for TargetShape {
    type Rows = Vec<MixtureRow>;
    fn rows(&self, _: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Self::Rows> {
        Ok(mixture_rows(self.family, plan, index, run))
    }
    fn plot(&self, runs: &[RunData], rows: &Self::Rows, svg: &Path) -> Result<()> {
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
        row.push(Panel::Line(grid_plot(rows, true)));
        row.push(Panel::Line(LinePlot {
            dashed_x: self.threshold.into_iter().collect(),
            ..grid_plot(rows, false)
        }));
        panels(svg, &[row])
    }
    fn compared(&self, rows: &Self::Rows) -> Option<Compared> {
        Some(compared_si(rows))
    }
    fn judge(&self, rows: &Self::Rows, source: &Path) -> Result<Vec<Claim>> {
        Ok(vec![(self.judge)(rows, source)?])
    }
}

static S2: TargetShape = TargetShape {
    name: "s2",
    caption: "p0 = 3.85: the (0.1 / −0.4) mixture at t_end, SI at t_end vs ζc (one curve per ζe) and vs ζe (one \
              curve per ζc)",
    family: "s2",
    p0: 3.85,
    grid: fig1_grid,
    larger_on_critical_curves: true,
    check: Check::Made,
    longer: Check::Made,
    shown: fig1::SHOWCASE,
    threshold: None,
    judge: claims_2_and_3_hold_and_similar,
};

static S3: TargetShape = TargetShape {
    name: "s3",
    caption: "p0 = 1 (solid): the (0.6 / −1.2) mixture at t_end, SI at t_end vs ζc (one curve per ζe) and vs ζe \
              (one curve per ζc; dashed: the fluidisation threshold ζe = 0.37)",
    family: "s3",
    p0: 1.0,
    grid: s3_grid,
    larger_on_critical_curves: false,
    check: Check::Made,
    longer: Check::Made,
    shown: (0.6, -1.2),
    threshold: Some(THRESHOLD),
    judge: sorting_above_the_threshold_from,
};

pub(super) fn experiments() -> Vec<&'static dyn Tabled> {
    vec![&S2, &S3]
}

/// Replicate `replicate` of s2's snapshot point (p0 = 3.85, (0.1, −0.4); Fig. S2(a)).
pub(super) fn s2_shown(s: Scale, replicate: usize) -> RunConfig {
    S2.sweep(s, None).run(S2.shown, replicate)
}

/// Replicate `replicate` of s3's snapshot point (p0 = 1, (0.6, −1.2); Fig. S3(a)).
pub(super) fn s3_shown(s: Scale, replicate: usize) -> RunConfig {
    S3.sweep(s, None).run(S3.shown, replicate)
}

/// Claim 6 as the paper states it (judged by [`claims_2_and_3_hold_and_similar`]).
pub(super) static CLAIM_TEXT_6: ClaimText = ClaimText {
    id: "6",
    title: "sorting at p0 = 3.85",
    words: &[
        Quote {
            place: "Results",
            words: "The sorting remains similar at p0 = 3.85, closer to the originally reported threshold of the \
                    passive vertex model rigidity transition p* = 3.81 (Fig. S2).",
        },
        Quote {
            place: "Fig. S2 caption",
            words: "(a) Model tissue at t = 6×10⁵ with p0 = 3.85 for ζe = 0.1 (blue) and ζc = −0.4 (orange); \
                    segregation index, SI = 0.90.",
        },
    ],
    judged_by: &["s2"],
    reading: "\"Remains similar\" is read two ways, each part reported: claims 2 and 3 hold on s2's own grid \
              under their own rules; and, point by point, SI at t_end at p0 = 3.85 is within ±0.05 of Fig. 1's at \
              the same (ζe, ζc) (Fig. 1's runs from fig1d's committed table; at the larger check, whose 1024-cell \
              runs are Fig. 1's critical curves — the ζe = 0.8 curve over every ζc and the ζc = −0.8 curve over \
              every ζe — from the scale study's runs of those points in 1024 cells, fig1-scale's larger arm, with \
              claim 2 judged on the one whole ζe curve there; one part per ζe curve: PASS when every point's 95 % \
              interval of the difference lies within ±0.05, FAIL when some difference is shown beyond it, \
              Bonferroni over the curve's points, UNDECIDED otherwise). ±0.05 is the tolerance the project \
              reads SI's \"approximately the same\" with (claim 12): a tenth of the way from a random mix to full \
              separation, twice one run's seed-to-seed spread; fixed before the comparison was judged. Where \
              this is stricter than the words: since claims 2 and 3 must hold on s2's grid, claim 2's own FAIL on \
              the ζe = 0.8 curve (SI falls with |ζc| there, as on Fig. 1's) makes this claim FAIL while its \
              similarity parts pass or are undecided; reading \"similar\" as \"like Fig. 1's, its failures \
              included\" would judge the similarity parts alone, and the claim would be UNDECIDED wherever one \
              of them is. The rule stays as it was written before its verdicts were seen; the parts say which \
              reading fails.",
    scale_checks: "The larger check runs Fig. 1's critical curves in 1024 cells at p0 = 3.85 (3 replicates) and \
                   compares them with the scale study's 1024-cell runs of the same points at p0 = 3.95. The longer \
                   check runs the whole grid to 6×10⁴ (5 replicates of seeds of its own): every part of claims 2 and \
                   3 keeps its reduced verdict there; \"similar to Fig. 1\" is undecided at that time, as no run of \
                   Fig. 1's grid is that long (docs/SCALES.md, \"A stiffer target shape\").",
    deviations: "None beyond the scale; the SI the caption prints (0.90) is in the table of the paper's numbers.",
};

/// Claim 7 as the paper states it (judged by [`sorting_above_the_threshold`]).
pub(super) static CLAIM_TEXT_7: ClaimText = ClaimText {
    id: "7",
    title: "sorting in a solid tissue (p0 = 1) above a threshold",
    words: &[
        Quote {
            place: "Results",
            words: "Moreover, the extensile-contractile mixture still separates if p0 is below p* (Fig. S3): the \
                    dependence on contractile activity remains monotonic and the dependence on extensile activity \
                    non-monotonic.",
        },
        Quote {
            place: "Results",
            words: "Correspondingly, sorting only takes place if ζe is sufficiently high, approximately matching the \
                    reported value for active tissue fluidisation.",
        },
        Quote {
            place: "Fig. S3 caption",
            words: "Dashed line on panel (c) shows ζe = 0.37, the reported threshold activity for tissue \
                    fluidisation at p0 = 1",
        },
    ],
    judged_by: &["s3"],
    reading: "\"Sorting only takes place if ζe is sufficiently high\" is read as no sorting at any ζc for every ζe \
              below 0.37 (rise within 0 ± 0.05) and sorting at some ζe above it at the strongest ζc; \"approximately \
              matching\" as the onset of sorting — between the last grid ζe at which nothing sorts and the first at \
              which something does — lying within 0.37 ± 0.1 (UNDECIDED when the grid's bracket is wider than \
              that). \"Monotonic\" and \"non-monotonic\" are claims 2's and 3's rules (on the ζe above the \
              threshold, and on every ζc < 0 curve).",
    scale_checks: "The larger check runs the whole grid in 1024 cells (3 replicates), the longer check to 6×10⁴ (5 \
                   replicates of seeds of its own); the claim is UNDECIDED at all three scales. At ζe = 0.4 the \
                   mixture jams by t ≈ 10⁴ (halving Δt does not change that), and its flat curve is a hair from the \
                   non-decreasing rule's δ either way; the peaks at ζc = −0.8 and −1.2 are resolved only in the longer \
                   check's seeds (docs/SCALES.md, \"A solid target shape\").",
    deviations: "The grid is this project's (ζe to 1.0, ζc to −1.2, as the caption's snapshot point 0.6 / −1.2 \
                 needs); it steps from ζe = 0.2 to 0.4, so it brackets the onset only to 0.2.",
};

#[cfg(test)]
mod tests {
    use super::*;

    fn row(family: &str, (ze, zc): (f64, f64), replicate: usize, n_cells: usize, si_end: f64) -> MixtureRow {
        MixtureRow {
            family: family.into(),
            zeta_extensile: ze,
            zeta_contractile: zc,
            replicate,
            seed: replicate as u64,
            n_cells,
            t_end: 3e4,
            si_start: 0.5,
            si_end,
            si_end_within_std: 0.0,
            final_state_sha256: String::new(),
        }
    }

    /// The (ζe, ζc) points of Fig. 1's grid on its largest ζe's or strongest ζc's curve.
    fn on_critical_curves() -> Vec<(f64, f64)> {
        let (ze, zc) = fig1_grid(Scale::Reduced);
        let (top_e, top_c) = (ze[ze.len() - 1], zc[zc.len() - 1]);
        MixtureSweep::grid(ze, zc)
            .into_iter()
            .filter(|&(e, c)| e == top_e || c == top_c)
            .collect()
    }

    /// s2's larger check: the points of fig1-scale's larger arm, the paper's tissue at
    /// the reduced t_end and p0 = 3.85, three replicates with seeds of s2's own.
    #[test]
    fn s2s_larger_check_runs_fig1_scales_critical_curves_with_seeds_of_its_own() {
        let plan = S2.runs(Scale::Larger, None);
        let mut points: Vec<(f64, f64)> = plan
            .iter()
            .map(|p| (p.config.zeta_first, p.config.zeta_second))
            .collect();
        points.dedup();
        let mut expected = on_critical_curves();
        assert_eq!(expected.len(), 10);
        let key = |a: &(f64, f64), b: &(f64, f64)| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1));
        points.sort_by(key);
        expected.sort_by(key);
        assert_eq!(points, expected);
        assert_eq!(plan.len(), 30);
        for p in &plan {
            assert_eq!((p.config.lattice, p.config.t_end, p.config.p0), ([32, 32], 3e4, 3.85));
        }
        assert_eq!(
            fig1_scale::larger_setup(),
            (plan[0].config.n_cells(), plan[0].config.t_end)
        );
        let fig1_scale_seeds: Vec<u64> = fig1_scale::ScaleStudy
            .runs(Scale::Reduced, None)
            .iter()
            .map(|p| p.config.seed)
            .collect();
        assert!(plan.iter().all(|p| !fig1_scale_seeds.contains(&p.config.seed)));
        // The reduced plan is still the whole grid.
        assert_eq!(S2.runs(Scale::Reduced, None).len(), 150);
    }

    /// At the larger check, s2 is compared with the scale study's larger rows (in the
    /// record that holds checks/), claim 2 is judged on the one whole ζe curve, and
    /// claim 3 on the strongest ζc's.
    #[test]
    fn s2_at_the_larger_check_is_judged_against_fig1_scales_larger_arm() {
        let record = tempfile::tempdir().unwrap();
        let checks = record.path().join("checks");
        std::fs::create_dir(&checks).unwrap();
        let source = checks.join("s2.csv");
        // SI rising with |ζc| and peaking at an interior ζe; the replicates spread by ±0.01.
        // Unsorted (SI(0) = 0.5) without extensile activity.
        let si = |(ze, zc): (f64, f64), r: usize| {
            let noise = 0.01 * (r as f64 - 1.0);
            if ze == 0.0 {
                0.5 + noise
            } else {
                0.55 + 0.2 * zc.abs() + 0.4 * ze * (1.0 - ze) + noise
            }
        };
        let rows_of = |family: &str, n_cells: usize, shift: f64| -> Vec<MixtureRow> {
            on_critical_curves()
                .into_iter()
                .flat_map(|p| (0..3).map(move |r| (p, r)))
                .map(|(p, r)| row(family, p, r, n_cells, si(p, r) + if p.0 == 0.8 { shift } else { 0.0 }))
                .collect()
        };
        let s2 = rows_of("s2", 1024, 0.0);

        let judged = |rows: &[MixtureRow]| claims_2_and_3_hold_and_similar(rows, &source).unwrap();
        let part = |c: &Claim, scope: &str| {
            c.parts
                .iter()
                .find(|p| p.scope == scope)
                .unwrap_or_else(|| panic!("no part {scope}: {:?}", c.parts))
                .clone()
        };
        // Without fig1-scale's table, the comparison is undecided and says what to make.
        let c = judged(&s2);
        let missing = part(&c, "similar to Fig. 1, ζe = 0.8");
        assert_eq!(missing.verdict, Verdict::Undecided);
        assert!(missing.numbers.contains("figure fig1-scale"), "{}", missing.numbers);

        // fig1-scale's table: its reduced rows (256 cells, far from s2's) and its larger arm.
        let mut fig1 = rows_of("fig1", 256, 0.3);
        fig1.extend(rows_of("fig1-scale", 1024, 0.0));
        std::fs::write(record.path().join("fig1-scale.csv"), Table::of(&fig1).to_csv()).unwrap();
        let c = judged(&s2);
        for ze in [0.0, 0.05, 0.1, 0.2, 0.4, 0.8] {
            assert_eq!(
                part(&c, &format!("similar to Fig. 1, ζe = {ze}")).verdict,
                Verdict::Pass
            );
        }
        assert_eq!(part(&c, "claim 2, ζe = 0.8").verdict, Verdict::Pass);
        assert!(c.parts.iter().all(|p| !p.scope.starts_with("claim 2, ζe = 0.1")));
        assert_eq!(part(&c, "claim 3, ζe = 0, ζc = -0.8").verdict, Verdict::Pass);
        // At ζc = −0.8 the peak (ζe = 0.4) stands 0.032 above the ζe = 0.8 end, with a
        // standard error of 0.0082 (3 replicates spread by ±0.01 each side): t = 3.9 on 4
        // degrees of freedom, short of the 2.5 % / 4 interior points' 4.3; and no end stands
        // above every interior point. Undecided.
        assert_eq!(part(&c, "claim 3, peak at ζc = -0.8").verdict, Verdict::Undecided);

        // s2's ζe = 0.8 curve 0.2 below Fig. 1's: that curve is not similar, the others are.
        let c = judged(&rows_of("s2", 1024, -0.2));
        assert_eq!(part(&c, "similar to Fig. 1, ζe = 0.8").verdict, Verdict::Fail);
        assert_eq!(part(&c, "similar to Fig. 1, ζe = 0.1").verdict, Verdict::Pass);
    }

    /// At the longer check, no table of Fig. 1 has runs that long, even one beside s2's
    /// (of the reduced t_end): the comparison is undecided and says why, and claims 2 and 3
    /// are judged on s2's rows alone.
    #[test]
    fn s2_at_the_longer_check_has_no_fig1_rows_to_compare_with() {
        let dir = tempfile::tempdir().unwrap();
        let source = dir.path().join("s2.csv");
        let (ze, zc) = fig1_grid(Scale::Reduced);
        let points = MixtureSweep::grid(ze, zc);
        let rows_at = |t_end: f64| -> Vec<MixtureRow> {
            points
                .iter()
                .flat_map(|&p| (0..3).map(move |r| (p, r)))
                .map(|((e, c), r)| MixtureRow {
                    t_end,
                    ..row(
                        "s2",
                        (e, c),
                        r,
                        256,
                        0.55 + 0.2 * c.abs() + 0.4 * e * (1.0 - e) + 0.01 * r as f64,
                    )
                })
                .collect()
        };
        std::fs::write(dir.path().join("fig1d.csv"), Table::of(&rows_at(3e4)).to_csv()).unwrap();
        let longer = fig1::scale(Scale::Longer).run.t_end;
        let c = claims_2_and_3_hold_and_similar(&rows_at(longer), &source).unwrap();
        let similar: Vec<&ClaimPart> = c.parts.iter().filter(|p| p.scope.starts_with("similar")).collect();
        assert_eq!(similar.len(), ze.len());
        for p in similar {
            assert_eq!(p.verdict, Verdict::Undecided, "{p:?}");
            assert!(p.numbers.contains("makes no longer check"), "{}", p.numbers);
        }
        assert!(c
            .parts
            .iter()
            .any(|p| p.scope.starts_with("claim 2") && p.verdict == Verdict::Pass));
    }
}
