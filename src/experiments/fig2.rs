//! Reproduces Fig. 2, motility. fig2a: the mean squared displacement MSD(t − t0) of a pure
//! extensile (ζ = 0.1) and a pure contractile (ζ = −0.4) tissue; fig2b: of the
//! extensile and of the contractile cells of the 50:50 mixture (0.1 / −0.4). Both come
//! from the same runs — REPLICATES independent runs of each of the three tissues, MSD
//! from t0 = t_end / 2 (the paper: 3×10⁵ of 6×10⁵) — and judge claim 4: fig2a its
//! pure-tissue parts, fig2b its mixture parts.
//!
//! The rules, each over independent replicates (distinct seeds, distinct tissues), on
//! the MSD at the last lag, t_end − t0, in log₁₀:
//! - "far more motile": the pure extensile tissue's log₁₀ MSD exceeds the pure
//!   contractile one's by more than one decade (95 % interval of the difference);
//! - "diffusive": the slope of log MSD against log lag, fitted per run over the lags from
//!   a tenth of the window to all of it, has its 95 % interval within 1 ± 0.25;
//! - in the mixture, contractile cells move more than in the pure contractile tissue
//!   (difference of log₁₀ MSD > 0) and less than the mixture's extensile cells (the
//!   per-run difference, paired, has its 95 % interval at or above 0).
//!
//! The reduced scale (256 cells to t = 3×10⁴, MSD from 1.5×10⁴) is 1/4 of the paper's
//! cells and 1/20 of its time, Fig. 1's reduction. Its two checks, each with 5 replicates
//! of seeds of their own (with 3, the slope's interval is too wide to pass at either
//! size), pass every part of claim 4 as the reduced scale does (figures/checks/README.md):
//! `--scale larger` (1024 cells to 3×10⁴) and `--scale longer` (256 cells to 6×10⁴, the
//! MSD from 3×10⁴). The slope rises a little with the tissue's size (1.06 → 1.10): at
//! 1024 cells the extensile tissue moves slightly super-diffusively over this window.

use super::curves::{mean_and_error, mean_trace, traces_of, Trace};
use super::paper::{ClaimText, Quote};
use super::scales::{why, PerScale, RunScale};
use super::stats::{at_least, exceeds, least_squares_slope, mean, within, Point};
use super::table::Record;
use super::{Check, Claim, ClaimPart, Experiment, Figure, Planned, Scale, Tabled};
use crate::error::Result;
use crate::jobs::RunData;
use crate::plot::{line_plot, Legend, LinePlot, Series};
use crate::run::initial::Initial;
use crate::run::RunConfig;
use serde::{Deserialize, Serialize};
use std::path::Path;

const ZETA_E: f64 = 0.1;
const ZETA_C: f64 = -0.4;
const FAMILY: &str = "fig2";
/// The slope is fitted over the lags from this fraction of the window on.
pub(super) const FIT_FROM: f64 = 0.1;
/// "≈ 1": the slope's interval within 1 ± this.
const SLOPE_TOLERANCE: f64 = 0.25;
/// "Far more motile": at least this many decades more MSD.
const FAR_MORE_DECADES: f64 = 1.0;

pub(super) const CLAIM_4: &str = "pure extensile cells are far more motile than pure contractile ones and move \
     diffusively (MSD slope ≈ 1 on log–log); in the mixture contractile cells move more than in a pure \
     contractile tissue but less than the extensile cells";

/// The three tissues, in the order of the run list.
pub(super) const TISSUES: [(&str, Initial); 3] = [
    ("pure extensile", Initial::PureFirst),
    ("pure contractile", Initial::PureSecond),
    ("mixture", Initial::Mixture),
];

const REDUCED: RunScale = RunScale {
    lattice: [16, 16],
    t_end: 3e4,
    sample_every: 250.0,
    replicates: 5,
    first_replicate: 0,
};

/// The tissues' runs at each scale.
const SCALES: PerScale<RunScale> = PerScale {
    smoke: RunScale {
        lattice: [6, 6],
        t_end: 50.0,
        sample_every: 5.0,
        replicates: 3,
        first_replicate: 0,
    },
    reduced: REDUCED,
    full: RunScale {
        lattice: [32, 32],
        t_end: 6e5,
        sample_every: 1000.0,
        replicates: 5,
        first_replicate: 0,
    },
    // 5 replicates, as at the reduced scale: with 3 the slope's interval is too wide to
    // pass at either size (module doc).
    larger: RunScale {
        replicates: 5,
        ..REDUCED.larger()
    },
    // The reduced tissues to 6×10⁴, the MSD from 3×10⁴ (t0 = t_end / 2 at every scale).
    longer: REDUCED.longer(),
};

fn scale(s: Scale) -> RunScale {
    SCALES.at(s)
}

fn plan(s: Scale, seeds: Option<usize>) -> Vec<Planned> {
    let n = scale(s).replicates(seeds);
    (0..TISSUES.len())
        .flat_map(|k| Planned::replicates(n, move |r| run(s, k, r)))
        .collect()
}

/// Replicate `replicate` of the tissue `TISSUES[tissue]` at a scale.
pub(super) fn run(s: Scale, tissue: usize, replicate: usize) -> RunConfig {
    let p = scale(s);
    let (name, initial) = TISSUES[tissue];
    RunConfig {
        msd_t0: p.t_end / 2.0,
        initial,
        zeta_first: ZETA_E,
        zeta_second: ZETA_C,
        seed: p.seed(FAMILY, name, replicate),
        ..p.config()
    }
}

/// Replicate `replicate` of the pure extensile tissue (ζ = 0.1) at a scale, with its
/// MSD schedule: the run other experiments vary the activity of.
pub(super) fn pure_extensile(s: Scale, replicate: usize) -> RunConfig {
    run(s, 0, replicate)
}

/// One sample of one population's MSD.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct MsdRow {
    tissue: String,
    /// `extensile` or `contractile`: which cells (in a pure tissue, all of them).
    population: String,
    replicate: usize,
    seed: u64,
    n_cells: usize,
    zeta_extensile: f64,
    zeta_contractile: f64,
    t0: f64,
    /// t − t0.
    lag: f64,
    msd: f64,
    final_state_sha256: String,
}

impl Record for MsdRow {}

/// A run's MSD from its t0 on: (population, t − t0, MSD) per sample after t0 — in a pure
/// tissue all cells (`extensile` or `contractile`), in a mixture each type, extensile first.
pub(super) fn msd_samples(run: &RunData) -> Vec<(&'static str, f64, f64)> {
    let c = run.config();
    let mut out = Vec::new();
    for s in run.samples.iter().filter(|s| s.t > c.msd_t0) {
        let lag = s.t - c.msd_t0;
        match c.initial {
            Initial::PureFirst => out.push(("extensile", lag, s.msd)),
            Initial::PureSecond => out.push(("contractile", lag, s.msd)),
            _ => {
                out.push(("extensile", lag, s.msd_first));
                out.push(("contractile", lag, s.msd_second));
            }
        }
    }
    out
}

fn rows(plan: &[Planned], index: usize, run: &RunData) -> Vec<MsdRow> {
    let c = run.config();
    let tissue = TISSUES
        .iter()
        .find(|(_, initial)| *initial == c.initial)
        .map_or("?", |(name, _)| name);
    let row = |population: &str, lag: f64, msd: f64| MsdRow {
        tissue: tissue.into(),
        population: population.into(),
        replicate: plan[index].replicate,
        seed: c.seed,
        n_cells: c.n_cells(),
        zeta_extensile: c.zeta_first,
        zeta_contractile: c.zeta_second,
        t0: c.msd_t0,
        lag,
        msd,
        final_state_sha256: run.record.final_state_sha256.clone(),
    };
    msd_samples(run)
        .into_iter()
        .map(|(population, lag, msd)| row(population, lag, msd))
        .collect()
}

/// A run's MSD at its last lag.
fn last(c: &Trace) -> f64 {
    c.points.last().map_or(f64::NAN, |p| p.1)
}

/// The least-squares slope of log MSD against log lag over the lags from FIT_FROM of
/// the window on.
fn slope(c: &Trace) -> f64 {
    let window = c.points.last().map_or(0.0, |p| p.0);
    let (x, y): (Vec<f64>, Vec<f64>) = c
        .points
        .iter()
        .filter(|p| p.0 >= FIT_FROM * window && p.1 > 0.0)
        .map(|p| (p.0.log10(), p.1.log10()))
        .unzip();
    least_squares_slope(&x, &y).unwrap_or(f64::NAN)
}

/// The MSD curves of one tissue's population, one per replicate: (lag, msd), lag
/// ascending.
fn curves(rows: &[MsdRow], tissue: &str, population: &str) -> Vec<Trace> {
    traces_of(
        rows.iter().filter(|r| r.tissue == tissue && r.population == population),
        |r| r.replicate,
        |r| (r.lag, r.msd),
    )
}

/// The replicates' log₁₀ MSD at the last lag.
fn final_log(curves: &[Trace]) -> Point {
    Point {
        x: 0.0,
        values: curves.iter().map(|c| last(c).log10()).collect(),
    }
}

fn pure_parts(rows: &[MsdRow]) -> Vec<ClaimPart> {
    let ext = curves(rows, "pure extensile", "extensile");
    let con = curves(rows, "pure contractile", "contractile");
    let slope = Point {
        x: 0.0,
        values: ext.iter().map(slope).collect(),
    };
    vec![
        ClaimPart::of(
            "pure extensile vs pure contractile",
            exceeds(
                &final_log(&con),
                &final_log(&ext),
                FAR_MORE_DECADES,
                "log₁₀ MSD(extensile) − log₁₀ MSD(contractile) at the last lag",
            ),
        ),
        ClaimPart::of("pure extensile slope", within(&slope, 1.0, SLOPE_TOLERANCE)),
    ]
}

fn mixture_parts(rows: &[MsdRow]) -> Vec<ClaimPart> {
    let mix_con = curves(rows, "mixture", "contractile");
    let mix_ext = curves(rows, "mixture", "extensile");
    let pure_con = curves(rows, "pure contractile", "contractile");
    // Paired within each mixture run.
    let less = Point {
        x: 0.0,
        values: mix_ext
            .iter()
            .filter_map(|e| {
                let c = mix_con.iter().find(|c| c.replicate == e.replicate)?;
                Some(last(e).log10() - last(c).log10())
            })
            .collect(),
    };
    vec![
        ClaimPart::of(
            "mixture contractile vs pure contractile",
            exceeds(
                &final_log(&pure_con),
                &final_log(&mix_con),
                0.0,
                "log₁₀ MSD(mixture's contractile) − log₁₀ MSD(pure contractile) at the last lag",
            ),
        ),
        ClaimPart::of("mixture extensile vs mixture contractile", at_least(&less, 0.0)),
    ]
}

fn rule(pure: bool) -> String {
    let common = "over independent replicates, MSD at the last lag t_end − t0 in log₁₀";
    if pure {
        format!(
            "{common}: the pure extensile tissue's exceeds the pure contractile one's by more than {FAR_MORE_DECADES} \
             decade (95 % interval of the difference), and the slope of log MSD vs log lag (each run, lags from \
             {FIT_FROM} of the window on) has its 95 % interval within 1 ± {SLOPE_TOLERANCE} (this panel's parts; \
             fig2b judges the mixture's)"
        )
    } else {
        format!(
            "{common}: the mixture's contractile cells' exceeds the pure contractile tissue's (95 % interval of the \
             difference above 0), and the mixture's extensile cells' exceeds its contractile cells' (per run, paired; \
             95 % interval ≥ 0) (this panel's parts; fig2a judges the pure tissues')"
        )
    }
}

/// fig2a (pure tissues) or fig2b (the mixture's two populations).
struct Motility {
    pure: bool,
}

const FIG2A: Motility = Motility { pure: true };
const FIG2B: Motility = Motility { pure: false };

pub(super) fn experiments() -> Vec<&'static dyn Tabled> {
    vec![&FIG2A, &FIG2B]
}

impl Experiment for Motility {
    fn name(&self) -> &'static str {
        if self.pure {
            "fig2a"
        } else {
            "fig2b"
        }
    }
    fn caption(&self) -> &'static str {
        if self.pure {
            "MSD(t − t0) of a pure extensile (ζ = 0.1) and a pure contractile (ζ = −0.4) tissue, log–log"
        } else {
            "MSD(t − t0) of the extensile and the contractile cells of the 50:50 mixture (0.1 / −0.4), log–log"
        }
    }
    fn scale_note(&self, s: Scale) -> String {
        let p = scale(s);
        let why = why(
            s,
            "Fig. 1's reduction: 1/4 the cells, 1/20 the time; claim 4's parts pass alike on runs twice as long \
             and on 1024-cell runs (module doc)",
        );
        format!(
            "{} cells, t_end = {}, MSD from t0 = {}, {} replicates of each of the pure extensile, pure contractile \
             and mixed tissues — {why}",
            p.cells(),
            p.t_end,
            p.t_end / 2.0,
            p.replicates
        )
    }
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<Planned> {
        plan(s, seeds)
    }
    /// Time matters here: the MSD's slope is read over the second half of the run.
    fn longer(&self) -> Check {
        Check::Made
    }
    fn drawn(&self, _: &[Planned]) -> Vec<usize> {
        Vec::new()
    }
    /// The first pure extensile run (fig2a; s4's plan holds it too, so one
    /// re-simulation checks both tables) or the last mixture run (fig2b).
    fn spot_checks(&self, _: Scale, plan: &[Planned]) -> Vec<usize> {
        vec![if self.pure { 0 } else { plan.len() - 1 }]
    }
}

impl Figure for Motility {
    type Rows = Vec<MsdRow>;
    fn rows(&self, _: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Self::Rows> {
        Ok(rows(plan, index, run))
    }
    fn plot(&self, _: &[RunData], rows: &Self::Rows, svg: &Path) -> Result<()> {
        let shown: &[(&str, &str, &str)] = if self.pure {
            &[
                ("pure extensile", "extensile", "pure extensile (ζ = 0.1)"),
                ("pure contractile", "contractile", "pure contractile (ζ = −0.4)"),
            ]
        } else {
            &[
                ("mixture", "extensile", "extensile cells of the mixture"),
                ("mixture", "contractile", "contractile cells of the mixture"),
            ]
        };
        let mut series = Vec::new();
        let mut all: Vec<(f64, f64)> = Vec::new();
        for &(tissue, population, label) in shown {
            let cs = curves(rows, tissue, population);
            for c in &cs {
                series.push(Series {
                    points: c.points.clone(),
                    faint: true,
                    ..Series::default()
                });
            }
            let points = mean_trace(&cs);
            all.extend(points.iter().map(|p| (p.x, p.mean())));
            series.push(mean_and_error(format!("{label}, mean ± s.e. of {}", cs.len()), points));
        }
        // The slope-1 reference through the geometric middle of the data.
        let positive: Vec<&(f64, f64)> = all.iter().filter(|p| p.0 > 0.0 && p.1 > 0.0).collect();
        if let (Some(first), Some(last)) = (positive.first(), positive.last()) {
            let (x0, x1) = (first.0, last.0);
            let y_mid = 10f64.powf(mean(&positive.iter().map(|p| p.1.log10()).collect::<Vec<_>>()));
            let x_mid = (x0 * x1).sqrt();
            series.push(Series {
                label: "slope 1 (diffusive)".into(),
                points: vec![(x0, y_mid * x0 / x_mid), (x1, y_mid * x1 / x_mid)],
                ..Series::default()
            });
        }
        let r = &rows[0];
        line_plot(
            svg,
            &LinePlot {
                title: format!("MSD, {} cells, t0 = {} (pale: single runs)", r.n_cells, r.t0),
                x_label: "t − t0".into(),
                y_label: "MSD".into(),
                series,
                dotted_y: Vec::new(),
                dashed_x: Vec::new(),
                y_range: None,
                log_axes: true,
                legend: Legend::UpperLeft,
            },
        )
    }
    fn judge(&self, rows: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
        let parts = if self.pure {
            pure_parts(rows)
        } else {
            mixture_parts(rows)
        };
        Ok(vec![Claim::from_parts("4", CLAIM_4, rule(self.pure), parts)])
    }
}

/// Claim 4 as the paper states it (judged in fig2a and fig2b).
pub(super) static CLAIM_TEXT_4: ClaimText = ClaimText {
    id: "4",
    title: "extensile cells are the motile ones",
    words: &[Quote {
        place: "Results",
        words: "As expected, cells in a purely extensile system move diffusively and are much more motile than \
                    cells in a purely contractile system [Fig. 2(a)]. In a mixture, contractile cells become more \
                    motile, but still move less than their extensile counterparts [Fig. 2(b)].",
    }],
    judged_by: &["fig2a", "fig2b"],
    reading: "\"Much more motile\" is read as more than one decade more MSD at the last lag (log₁₀ MSD, pure \
              extensile minus pure contractile, 95 % interval above 1); \"diffusively\" as the log–log slope of MSD \
              against lag within 1 ± 0.25; \"become more motile\" as the mixture's contractile cells' log₁₀ MSD \
              above the pure contractile tissue's; \"still move less\" as below the mixture's extensile cells' \
              (paired per run). The paper's MSD starts at t0 = 3×10⁵ of 6×10⁵; here at half the run too.",
    scale_checks: "Both checks use 5 replicates, as the reduced scale does (with 3 the slope's interval is too wide \
                   to pass at any size); docs/SCALES.md, \"Fig. 2\", compares their numbers.",
    deviations: "None beyond the scale.",
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_power_law_curve_has_its_exponent_as_slope() {
        let c = Trace {
            replicate: 0,
            points: (1..=60)
                .map(|k| (250.0 * k as f64, 0.3 * (250.0 * k as f64).powf(0.8)))
                .collect(),
        };
        assert!((slope(&c) - 0.8).abs() < 1e-12, "{}", slope(&c));
        assert_eq!(last(&c), 0.3 * 15000f64.powf(0.8));
    }

    #[test]
    fn the_plan_has_each_tissue_with_its_own_replicates_and_msd_from_half_time() {
        let p = super::super::configs(&plan(Scale::Reduced, None));
        assert_eq!(p.len(), 15);
        let mut seeds: Vec<u64> = p.iter().map(|c| c.seed).collect();
        seeds.sort_unstable();
        seeds.dedup();
        assert_eq!(seeds.len(), 15, "distinct seeds");
        assert!(p.iter().all(|c| c.msd_t0 == c.t_end / 2.0));
        assert_eq!(p[0].initial, Initial::PureFirst);
        assert_eq!(p[5].initial, Initial::PureSecond);
        assert_eq!(p[10].initial, Initial::Mixture);
    }
}
