//! Reproduces Fig. S4, same-sign mixtures: 50:50 mixtures of two activities of one sign
//! (or of one activity and passive cells), and the motility of pure extensile tissues.
//! The figure: snapshots at t_end of a contractile–contractile (ζ = −0.1 / −0.4) and an
//! extensile–passive (0.1 / 0) mixture (replicate 0); SI at t_end vs the varied
//! activity for the contractile–passive and contractile–contractile mixtures and for the
//! extensile–passive and extensile–extensile ones (mean ± standard error over
//! replicates); and MSD(t − t0) of pure extensile tissues for several ζe, log–log.
//!
//! The mixtures are Fig. 1's sweep with the activities changed: those with a passive half
//! are points of Fig. 1's own grid (ζe = 0 or ζc = 0), so they are its runs; those with
//! two active halves have seeds of their own. The pure tissues are Fig. 2's (ζ = 0.1 is
//! its run; the other ζe have seeds of their own), with its MSD origin t0 = t_end / 2.
//!
//! Claim 8, "contractile–contractile and contractile–passive mixtures do not sort;
//! extensile–extensile and extensile–passive mixtures sort somewhat; pure extensile MSD
//! grows with ζe", over independent replicates, with SI's rise SI_end − SI(0) taken per
//! run from its own random start (SI at t_end is the mean over the final fifth):
//! - no sorting: at every point of the two contractile curves, the rise's 95 % interval
//!   lies within 0 ± [`MIXED_BAND`] (claim 3's rule at ζe = 0);
//! - sorts somewhat: on each extensile curve, at some point the rise stands above
//!   [`MIXED_BAND`] (one-sided lower bound at 2.5 % / points, Bonferroni over which point);
//! - "a higher activity in a purely extensile system corresponds to a higher diffusion
//!   coefficient": D per run (MSD = 4 D (t − t0), a quarter of the least-squares slope of
//!   MSD against lag over the lags where fig2 finds the motion diffusive), as log₁₀ D,
//!   rises with ζe (stats::rising: the whole-curve trend above 0 and no step
//!   significantly reversed, Holm). Until December 2026 this part read log₁₀ MSD at the last
//!   lag, not a diffusion coefficient.
//!
//! The reduced scale is Fig. 1's and Fig. 2's: 256 cells (16 × 16), t_end = 3×10⁴, 5
//! replicates per point (the paper: 1024 cells, 6×10⁵). Fig. 1's scale study measures
//! that its grid's ranking has settled by then, and Fig. 2's module doc that its MSD
//! verdicts hold on runs twice as long and four times as large. Its own checks run every
//! point in 1024 cells (`larger`, 3 replicates) and to 6×10⁴ (`longer`, 5 replicates),
//! seeds of their own; docs/SCALES.md ("Same-sign mixtures") says what they find.

use super::curves::{mean_and_error, mean_trace, point, traces_of, Trace};
use super::fig1::{self, MIXED_BAND};
use super::fig2;
use super::paper::{ClaimText, Quote};
use super::scales::why;
use super::snapshot::{final_at, first_at, mixture_panel};
use super::stats::{least_squares_slope, rising, some_at_least, within, Point};
use super::sweep::{distinct, points_of, MixtureRow, MixtureSweep};
use super::table::{Rows, Union, NO_NUMBER};
use super::{spot_of, Check, Claim, ClaimPart, Compared, Experiment, Figure, Planned, Scale, Table};
use crate::error::Result;
use crate::jobs::RunData;
use crate::measure::segregation_index;
use crate::plot::{panels, Legend, LinePlot, Panel};
use crate::run::initial::Initial;
use crate::run::RunConfig;
use serde::{Deserialize, Serialize};
use std::path::Path;

const FAMILY: &str = "s4";

const CLAIM_8: &str = "contractile–contractile and contractile–passive mixtures do not sort; extensile–extensile and \
     extensile–passive mixtures sort somewhat; in a pure extensile tissue a higher activity gives a higher diffusion coefficient";

/// A curve of mixtures: one population at `partner`, the other at each of `varied`.
struct Mixtures {
    name: &'static str,
    partner: f64,
    varied: &'static [f64],
    /// Whether the mixtures should sort somewhat (extensile) or not at all (contractile).
    sorts: bool,
}

impl Mixtures {
    /// The (ζe, ζc) config point: the passive or weaker partner is the first population
    /// of a contractile curve and the second of an extensile one, so that a mixture with
    /// passive cells is Fig. 1's grid point (0, ζc) or (ζe, 0).
    fn point(&self, zeta: f64) -> (f64, f64) {
        if self.sorts {
            (zeta, self.partner)
        } else {
            (self.partner, zeta)
        }
    }
}

const CURVES: [Mixtures; 4] = [
    Mixtures {
        name: "contractile–passive",
        partner: 0.0,
        varied: &[-0.1, -0.4, -0.8],
        sorts: false,
    },
    Mixtures {
        name: "contractile–contractile",
        partner: -0.1,
        varied: &[-0.4, -0.8],
        sorts: false,
    },
    Mixtures {
        name: "extensile–passive",
        partner: 0.0,
        varied: &[0.1, 0.4, 0.8],
        sorts: true,
    },
    Mixtures {
        name: "extensile–extensile",
        partner: 0.1,
        varied: &[0.4, 0.8],
        sorts: true,
    },
];
/// The snapshots: (curve, varied ζ).
const SHOWN: [(usize, f64); 2] = [(1, -0.4), (2, 0.1)];
/// The pure extensile tissues' activities (0.1 is Fig. 2's).
const PURE_ZETA: &[f64] = &[0.05, 0.1, 0.2, 0.4];

fn replicates(s: Scale) -> usize {
    fig1::scale(s).run.replicates
}

/// The activities a curve's runs take at a scale. At smoke only the weakest of each
/// curve, and none of the extensile–extensile one: the 36-cell box cannot hold the
/// cells that stronger activities elongate (a (0.4 / 0.1) mixture stretches one over
/// 0.4 of the box by t = 50, which the run's sanity check stops).
fn varied(s: Scale, curve: &Mixtures) -> &'static [f64] {
    match s {
        Scale::Smoke if curve.sorts && curve.partner != 0.0 => &[],
        Scale::Smoke => &curve.varied[..1],
        _ => curve.varied,
    }
}

fn pure_zeta(s: Scale) -> &'static [f64] {
    match s {
        Scale::Smoke => &PURE_ZETA[..2],
        _ => PURE_ZETA,
    }
}

/// Replicate `replicate` of the mixture of curve `curve` at `zeta`.
fn mixture_run(s: Scale, curve: &Mixtures, zeta: f64, replicate: usize) -> RunConfig {
    let point = curve.point(zeta);
    let fig1 = fig1::sweep_over(s, None, vec![point]);
    if point.0 == 0.0 || point.1 == 0.0 {
        return fig1.run(point, replicate);
    }
    MixtureSweep { family: FAMILY, ..fig1 }.run(point, replicate)
}

/// Replicate `replicate` of the mixture of snapshot `which` (0: contractile–contractile
/// −0.1 / −0.4, Fig. S4(a); 1: extensile–passive 0.1 / 0, Fig. S4(b)).
pub(super) fn shown_run(s: Scale, which: usize, replicate: usize) -> RunConfig {
    let (curve, zeta) = SHOWN[which];
    mixture_run(s, &CURVES[curve], zeta, replicate)
}

/// Replicate `replicate` of the pure extensile tissue at `zeta`.
fn pure_run(s: Scale, zeta: f64, replicate: usize) -> RunConfig {
    let fig2 = fig2::pure_extensile(s, replicate);
    if zeta == fig2.zeta_first {
        return fig2;
    }
    RunConfig {
        zeta_first: zeta,
        seed: fig1::scale(s)
            .run
            .seed(FAMILY, &format!("pure extensile zeta_extensile={zeta}"), replicate),
        ..fig2
    }
}

/// A mixture run's row: SI at its start and at t_end.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct SiRow {
    /// The curve's name.
    curve: String,
    #[serde(rename = "zeta_extensile")]
    zeta_first: f64,
    #[serde(rename = "zeta_contractile")]
    zeta_second: f64,
    /// The curve's abscissa: the varied activity.
    zeta: f64,
    replicate: usize,
    seed: u64,
    n_cells: usize,
    t_end: f64,
    si_start: f64,
    si_end: f64,
    final_state_sha256: String,
}

/// One sample of a pure extensile run's MSD.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct MsdRow {
    /// `pure extensile`.
    curve: String,
    #[serde(rename = "zeta_extensile")]
    zeta_first: f64,
    #[serde(rename = "zeta_contractile")]
    zeta_second: f64,
    /// The tissue's ζe.
    zeta: f64,
    replicate: usize,
    seed: u64,
    n_cells: usize,
    t_end: f64,
    /// t − t0.
    lag: f64,
    msd: f64,
    final_state_sha256: String,
}

/// `s4.csv`: the mixture runs' rows and the pure runs' (`lag`, `msd` NaN in the one,
/// `si_start`, `si_end` in the other).
const COLUMNS: Union = Union {
    columns: &[
        "curve",
        "zeta_extensile",
        "zeta_contractile",
        "zeta",
        "replicate",
        "seed",
        "n_cells",
        "t_end",
        "si_start",
        "si_end",
        "lag",
        "msd",
        "final_state_sha256",
    ],
    fills: &[
        ("si_start", NO_NUMBER),
        ("si_end", NO_NUMBER),
        ("lag", NO_NUMBER),
        ("msd", NO_NUMBER),
    ],
};

const PURE: &str = "pure extensile";

/// s4's rows: the mixture runs' (one each) and the pure runs' (one per MSD sample), in
/// one table of [`COLUMNS`].
#[derive(Debug, Default)]
pub(super) struct SameSignRows {
    mixtures: Vec<SiRow>,
    pure: Vec<MsdRow>,
}

impl Rows for SameSignRows {
    fn to_table(&self) -> Table {
        Table::of_kinds(&COLUMNS, &self.mixtures, &self.pure)
    }
    fn from_table(table: &Table, source: &Path) -> Result<Self> {
        let (mixtures, pure) = table.kinds("curve", |c| c != PURE, source)?;
        Ok(SameSignRows { mixtures, pure })
    }
}

/// One value per run along one curve: a point per varied ζ (ascending) with its
/// replicates.
fn along(rows: &[SiRow], curve: &Mixtures, value: fn(&SiRow) -> f64) -> Vec<Point> {
    points_of(rows.iter().filter(|r| r.curve == curve.name), |r| r.zeta, |r| value(r))
}

/// The rise SI_end − SI(0) along one curve.
fn rises(rows: &[SiRow], curve: &Mixtures) -> Vec<Point> {
    along(rows, curve, |r| r.si_end - r.si_start)
}

/// SI at t_end along one curve.
fn si_curve(rows: &[SiRow], curve: &Mixtures) -> Vec<Point> {
    along(rows, curve, |r| r.si_end)
}

/// The pure tissues' MSD curves at `zeta`, one per replicate: (lag, msd).
/// A run's diffusion coefficient D: MSD = 4 D (t − t0) in two dimensions, so a quarter
/// of the least-squares slope of MSD against lag, over the lags from `fig2::FIT_FROM` of
/// the window on (where fig2 finds MSD ∝ lag).
fn diffusion_coefficient(c: &Trace) -> f64 {
    let window = c.points.last().map_or(0.0, |p| p.0);
    let (lag, msd): (Vec<f64>, Vec<f64>) = c
        .points
        .iter()
        .filter(|p| p.0 >= fig2::FIT_FROM * window)
        .copied()
        .unzip();
    least_squares_slope(&lag, &msd).map_or(f64::NAN, |s| s / 4.0)
}

fn msd_traces(rows: &[MsdRow], zeta: f64) -> Vec<Trace> {
    traces_of(
        rows.iter().filter(|r| r.zeta == zeta),
        |r| r.replicate,
        |r| (r.lag, r.msd),
    )
}

/// Fig. S4.
pub(super) struct SameSign;

impl Experiment for SameSign {
    fn name(&self) -> &'static str {
        "s4"
    }
    fn caption(&self) -> &'static str {
        "same-sign mixtures: snapshots of (−0.1 / −0.4) and (0.1 / 0), SI at t_end of contractile–passive, \
         contractile–contractile, extensile–passive and extensile–extensile mixtures, and the MSD of pure \
         extensile tissues for several ζe"
    }
    fn scale_note(&self, s: Scale) -> String {
        let f = fig1::scale(s);
        format!(
            "{} cells, t_end = {}, {} replicates per point; pure tissues with MSD from t0 = t_end / 2 — {}",
            f.run.cells(),
            f.run.t_end,
            replicates(s),
            why(s, "Fig. 1's and Fig. 2's reduced scale (module doc)")
        )
    }
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<Planned> {
        let n = seeds.unwrap_or(replicates(s));
        let mixtures = CURVES.iter().enumerate().flat_map(|(k, c)| {
            varied(s, c).iter().enumerate().flat_map(move |(i, &z)| {
                Planned::replicates(n, move |r| mixture_run(s, c, z, r)).map(move |p| p.at(k, i))
            })
        });
        let pure = pure_zeta(s)
            .iter()
            .flat_map(|&z| Planned::replicates(n, move |r| pure_run(s, z, r)));
        mixtures.chain(pure).collect()
    }
    /// Time matters here: SI's rise is read at t_end, and a mixture that sorts "somewhat"
    /// may sort further.
    fn longer(&self) -> Check {
        Check::Made
    }
    /// The first run at each shown point.
    fn drawn(&self, plan: &[Planned]) -> Vec<usize> {
        SHOWN
            .iter()
            .filter_map(|&(k, z)| first_at(plan, CURVES[k].point(z)))
            .collect()
    }
    /// Replicate 0 of the pure extensile tissue at ζe = 0.1: Fig. 2's run, which fig2a
    /// re-simulates too (one run checks both tables; the other runs' configs are checked
    /// by their sha256, and any change to the physics changes every trajectory).
    fn spot_checks(&self, s: Scale, plan: &[Planned]) -> Vec<usize> {
        let probe = fig2::pure_extensile(s, 0);
        spot_of(plan, &probe)
    }
}

impl Figure for SameSign {
    type Rows = SameSignRows;
    fn rows(&self, s: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Self::Rows> {
        let c = run.config();
        let replicate = plan[index].replicate;
        if c.initial == Initial::PureFirst {
            let pure = run
                .samples
                .iter()
                .filter(|s| s.t > c.msd_t0)
                .map(|s| MsdRow {
                    curve: PURE.into(),
                    zeta_first: c.zeta_first,
                    zeta_second: c.zeta_second,
                    zeta: c.zeta_first,
                    replicate,
                    seed: c.seed,
                    n_cells: c.n_cells(),
                    t_end: c.t_end,
                    lag: s.t - c.msd_t0,
                    msd: s.msd,
                    final_state_sha256: run.record.final_state_sha256.clone(),
                })
                .collect();
            return Ok(SameSignRows {
                pure,
                ..SameSignRows::default()
            });
        }
        let curve = &CURVES[plan[index].series];
        let zeta = varied(s, curve)[plan[index].point];
        let si = MixtureRow::of(FAMILY, run, replicate, c.t_end);
        Ok(SameSignRows {
            mixtures: vec![SiRow {
                curve: curve.name.into(),
                zeta_first: c.zeta_first,
                zeta_second: c.zeta_second,
                zeta,
                replicate,
                seed: c.seed,
                n_cells: c.n_cells(),
                t_end: c.t_end,
                si_start: si.si_start,
                si_end: si.si_end,
                final_state_sha256: run.record.final_state_sha256.clone(),
            }],
            ..SameSignRows::default()
        })
    }
    fn plot(&self, runs: &[RunData], rows: &Self::Rows, svg: &Path) -> Result<()> {
        let (si, msd_rows) = (&rows.mixtures, &rows.pure);
        let mut shown = Vec::new();
        for (k, z) in SHOWN {
            shown.extend(final_at(runs, CURVES[k].point(z))?);
        }
        let snapshots: Vec<Panel> = shown
            .iter()
            .map(|(t, r)| {
                let c = r.config();
                let title = format!(
                    "{} / {}, t = {}, SI = {:.3}",
                    c.zeta_first,
                    c.zeta_second,
                    r.final_state.time,
                    segregation_index(t)
                );
                Panel::Tissue(mixture_panel(t, c, title))
            })
            .collect();
        let replicates: Vec<usize> = si
            .iter()
            .map(|r| r.replicate)
            .chain(msd_rows.iter().map(|r| r.replicate))
            .collect();
        let n = distinct(&replicates, |&r| r as f64).len();
        let si_plot = |sorts: bool, x_label: &str| LinePlot {
            title: format!("SI at t_end = {} (± s.e. of {n})", si[0].t_end),
            x_label: x_label.into(),
            y_label: "SI".into(),
            series: CURVES
                .iter()
                .filter(|c| c.sorts == sorts)
                .map(|c| mean_and_error(format!("{} (partner ζ = {})", c.name, c.partner), si_curve(si, c)))
                .collect(),
            dotted_y: vec![0.5],
            dashed_x: Vec::new(),
            y_range: Some((0.4, 1.0)),
            log_axes: false,
            legend: Legend::UpperRight,
        };
        let msd = LinePlot {
            title: format!("MSD of pure extensile tissues, t0 = t_end / 2 (± s.e. of {n})"),
            x_label: "t − t0".into(),
            y_label: "MSD".into(),
            series: pure_present(msd_rows)
                .into_iter()
                .map(|z| mean_and_error(format!("ζe = {z}"), mean_trace(&msd_traces(msd_rows, z))))
                .collect(),
            dotted_y: Vec::new(),
            dashed_x: Vec::new(),
            y_range: None,
            log_axes: true,
            legend: Legend::UpperLeft,
        };
        let mut row = snapshots;
        row.extend([
            Panel::Line(si_plot(false, "ζ of the varied contractile half")),
            Panel::Line(si_plot(true, "ζ of the varied extensile half")),
            Panel::Line(msd),
        ]);
        panels(svg, &[row])
    }
    /// The mixtures' rise of SI (the pure tissues' MSD rows left out).
    fn compared(&self, rows: &Self::Rows) -> Option<Compared> {
        let values = rows
            .mixtures
            .iter()
            .map(|r| (format!("{} {}", r.curve, r.zeta), r.si_end - r.si_start));
        Some(Compared::of("SI's rise SI_end − SI(0)", values))
    }
    fn judge(&self, rows: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
        let (rows, msd_rows) = (&rows.mixtures, &rows.pure);
        let mut parts = Vec::new();
        for c in &CURVES {
            let rise = rises(rows, c);
            if c.sorts {
                parts.push(ClaimPart::of(
                    format!("{}: sorts somewhat", c.name),
                    some_at_least(&rise, MIXED_BAND, "ζ"),
                ));
            } else {
                for p in &rise {
                    parts.push(ClaimPart::of(
                        format!("{}, ζ = {}: no sorting", c.name, p.x),
                        within(p, 0.0, MIXED_BAND),
                    ));
                }
            }
        }
        let diffusion: Vec<Point> = pure_present(msd_rows)
            .into_iter()
            .map(|z| point(&msd_traces(msd_rows, z), z, |t| diffusion_coefficient(t).log10()))
            .collect();
        parts.push(ClaimPart::of(
            "pure extensile: log₁₀ D grows with ζe",
            rising(&diffusion, "ζe"),
        ));
        Ok(vec![Claim::from_parts(
            "8",
            CLAIM_8,
            format!(
                "over independent replicates, SI's rise SI_end − SI(0) per run from its own random start: at every \
                 point of the contractile–passive and contractile–contractile curves its 95 % interval lies within \
                 0 ± {MIXED_BAND}; on each of the extensile–passive and extensile–extensile curves some point's rise \
                 has its one-sided lower bound (2.5 % / points, Bonferroni) at least {MIXED_BAND}; and the pure \
                 extensile tissues' diffusion coefficient D (per run, a quarter of the least-squares slope of MSD \
                 against lag over the lags from {} of the window on, where fig2 finds the motion diffusive), as \
                 log₁₀ D, rises with ζe (whole-curve trend above 0, no step significantly reversed, Holm)",
                fig2::FIT_FROM
            ),
            parts,
        )])
    }
}

/// The pure tissues' activities in the table, ascending.
fn pure_present(rows: &[MsdRow]) -> Vec<f64> {
    distinct(rows, |r| r.zeta)
}

/// Claim 8 as the paper states it (judged in [`SameSign`]'s `judge`).
pub(super) static CLAIM_TEXT_8: ClaimText = ClaimText {
    id: "8",
    title: "same-sign mixtures",
    words: &[
        Quote {
            place: "Results",
            words: "Moreover, an extensile-passive or extensile-extensile mixture also features some phase \
                    separation, whereas a contractile-passive or contractile-contractile one does not (Fig. S4).",
        },
        Quote {
            place: "Results",
            words: "noting that a higher activity in a purely extensile system corresponds to a higher diffusion \
                    coefficient [Fig. S4(e)].",
        },
    ],
    judged_by: &["s4"],
    reading: "\"Does not\" phase separate is read as the rise SI_end − SI(0) within 0 ± 0.05 at every point of the \
              two contractile curves; \"some phase separation\" as a rise above 0.05 at some point of each extensile \
              curve (Bonferroni over its points); \"a higher diffusion coefficient\" as log₁₀ D rising with ζe, D a \
              quarter of the slope of MSD against lag over the lags where Fig. 2's motion is diffusive. Until \
              December 2026 the last part read the MSD at the last lag instead of a diffusion coefficient.",
    scale_checks: "The mixtures with a passive half are Fig. 1's runs, whose ranking the scale study checks. The \
                   larger check runs every point in 1024 cells (3 replicates of seeds of its own), the longer check \
                   every point to 6×10⁴ (5 replicates). On the longer runs \"extensile–extensile: sorts somewhat\" \
                   FAILs: the rises do not shrink, but they differ more from seed to seed than at 3×10⁴, and the best \
                   point's lower bound falls below the band (docs/SCALES.md, \"Same-sign mixtures\").",
    deviations: "None beyond the scale; the SI the captions print for S4(a) and (b) are in the table of the \
                 paper's numbers.",
};

#[cfg(test)]
mod tests {
    use super::super::Tabled;
    use super::super::Verdict::{Fail, Pass};
    use super::*;

    #[test]
    fn mixtures_with_a_passive_half_are_fig1s_runs_and_the_rest_have_seeds_of_their_own() {
        let plan = super::super::configs(&SameSign.runs(Scale::Reduced, None));
        assert_eq!(plan.len(), (3 + 2 + 3 + 2 + 4) * 5);
        let fig1e = super::super::configs(&fig1::experiments()[4].runs(Scale::Reduced, None));
        let fig2a = super::super::configs(&fig2::experiments()[0].runs(Scale::Reduced, None));
        let seeds: std::collections::HashSet<u64> = plan.iter().map(|c| c.seed).collect();
        assert_eq!(seeds.len(), plan.len(), "distinct seeds");
        for c in &plan {
            c.validate().unwrap();
            let passive_half = c.initial == Initial::Mixture && (c.zeta_first == 0.0 || c.zeta_second == 0.0);
            assert_eq!(fig1e.contains(c), passive_half, "{c:?}");
            let fig2s = c.initial == Initial::PureFirst && c.zeta_first == 0.1;
            assert_eq!(fig2a.contains(c), fig2s, "{c:?}");
            if c.initial == Initial::Mixture {
                assert!(c.zeta_first * c.zeta_second >= 0.0, "same sign: {c:?}");
            }
        }
        assert!(plan.iter().any(|c| (c.zeta_first, c.zeta_second) == (-0.1, -0.4)));
        assert_eq!(plan.iter().filter(|c| c.initial == Initial::PureFirst).count(), 4 * 5);
    }

    /// Rows of five replicates: every mixture point rising by `contractile` (the
    /// contractile curves) or `extensile`, and pure MSD at the last lag 10^(ζe · `msd`).
    fn table(contractile: f64, extensile: f64, msd: f64) -> Table {
        let mut mixtures = Vec::new();
        for c in &CURVES {
            for &z in c.varied {
                for r in 0..5 {
                    let noise = 0.01 * (r as f64 - 2.0);
                    let rise = if c.sorts { extensile } else { contractile };
                    let (ze, zc) = c.point(z);
                    mixtures.push(SiRow {
                        curve: c.name.into(),
                        zeta_first: ze,
                        zeta_second: zc,
                        zeta: z,
                        replicate: r,
                        seed: r as u64,
                        n_cells: 256,
                        t_end: 3e4,
                        si_start: 0.5 + noise,
                        si_end: 0.5 + rise + 2.0 * noise,
                        final_state_sha256: String::new(),
                    });
                }
            }
        }
        let mut pure = Vec::new();
        for &z in PURE_ZETA {
            for r in 0..5 {
                for lag in [100.0, 200.0] {
                    pure.push(MsdRow {
                        curve: PURE.into(),
                        zeta_first: z,
                        zeta_second: -0.4,
                        zeta: z,
                        replicate: r,
                        seed: r as u64,
                        n_cells: 256,
                        t_end: 3e4,
                        lag,
                        msd: 10f64.powf(z * msd + 0.05 * (r as f64 - 2.0)) * lag / 200.0,
                        final_state_sha256: String::new(),
                    });
                }
            }
        }
        Table::of_kinds(&COLUMNS, &mixtures, &pure)
    }

    fn verdicts(t: &Table) -> Vec<super::super::Verdict> {
        let claim = SameSign.judge_table(t, Path::new("(test)")).unwrap().remove(0);
        claim.parts.iter().map(|p| p.verdict).collect()
    }

    #[test]
    fn contractile_mixtures_must_stay_mixed_extensile_ones_sort_and_msd_grow() {
        // 3 + 2 no-sorting parts, 2 sorting parts, 1 MSD part.
        assert_eq!(verdicts(&table(0.0, 0.2, 5.0)), [Pass; 8]);
        let v = verdicts(&table(0.15, 0.2, 5.0));
        assert_eq!(v[..5], [Fail; 5]);
        assert_eq!(v[5..], [Pass; 3]);
        assert_eq!(verdicts(&table(0.0, 0.0, 5.0))[5..7], [Fail; 2]);
        assert_eq!(verdicts(&table(0.0, 0.2, 0.0))[7], Fail);
        // The table round-trips through its CSV text, each kind's missing columns NaN.
        let t = table(0.0, 0.2, 5.0);
        let source = Path::new("(test)");
        let text = String::from_utf8(t.to_csv()).unwrap();
        let back = Table::parse(&text, source).unwrap();
        let rows = SameSignRows::from_table(&back, source).unwrap();
        assert_eq!(rows.mixtures.len() + rows.pure.len(), t.len());
        assert_eq!(rows.to_table(), t);
        assert_eq!(
            (back.value(0, "msd"), back.value(t.len() - 1, "si_end")),
            (Some("NaN"), Some("NaN"))
        );
    }
}
