//! Reproduces Fig. S6, the pair pulled apart: two adjacent contractile cells (ζc; the
//! cell nearest the box centre and its neighbour nearest it) in a passive tissue, each
//! with a polar force α pointing away from the other along the line through their
//! centres (`polar_angle = "apart"`). α* is the lowest α of 0, 0.01, 0.02, … that
//! separates them by t_end — at some sample they no longer share a junction (their
//! largest cluster is one cell). Every run ends there (`stop_when_apart`): what comes
//! after is not needed, and in a small box a separated cell pulled on is stretched
//! until the run's sanity check stops it. The figure: α* vs |ζc| (mean ± s.e. over
//! replicates, pale: each replicate's scan) with the least-squares line; and the pair
//! (α = 0.1, ζc = −0.2) at t_end with the polar (red) and the contractile (blue) forces
//! on its vertices as arrows.
//!
//! The scan: every (ζc, replicate) starts at α = 0 and, stage by stage
//! (`Figure::more_runs`), adds the next α until its pair separates (or α reaches
//! the scale's `max_alpha`, reported as not separated). A replicate is its own tissue
//! (seed); every α of its scan starts from that same tissue.
//!
//! Claim 10, "the separating polar activity α* grows roughly linearly with |ζc|": over
//! the replicates' α*, the least-squares slope of α* against |ζc| has its 95 % interval
//! above 0, and the line explains at least 90 % of the variance of the per-ζc means
//! (R² ≥ 0.9; "roughly linear": no curvature the line misses by much). A replicate
//! whose scan reaches the scale's `max_alpha` unseparated makes the verdict FAIL,
//! "undecided", with the α* of the points that did separate.
//!
//! The reduced scale: 256 cells (16 × 16), t_end = 10⁴ (the paper: 1024 cells,
//! 5×10⁴), 3 replicate scans per ζc, α up to 1 (as at the full scale). Scans are many
//! short runs (one per α step), so the time is cut further than in the cluster
//! figures. Its larger check (`--scale larger`: the same scans from α = 0 in 1024
//! cells, 3 replicates of seeds of their own) passes as the reduced scale does, with the
//! same α* at ζc = 0 and −0.1, within a step or two at −0.2 and −0.4, and 0.62–0.67
//! against 0.58–0.64 at −0.8 (docs/SCALES.md, "The cluster figures"). Its longer check
//! (`--scale longer`: 256 cells to 2×10⁴) passes too, with the same thresholds where they
//! are sharp and, at −0.8, 0.64, 0.65 and 0.79: twice the time does not lower α*. At
//! ζc = −0.8 separation is sporadic in α at every size: above α* most α's pairs hold,
//! stretched, so α* there is the first α whose pair separates, not a threshold above
//! which all do.

use super::curves::mean_and_error;
use super::paper::{ClaimText, Quote};
use super::scales::{why, PerScale, RunScale};
use super::stats::{least_squares_slope, mean, t_quantile, Point};
use super::sweep::mixture_point;
use super::table::Record;
use super::{Check, Claim, ClaimPart, Compared, Experiment, Figure, Planned, Scale};
use crate::error::Result;
use crate::jobs::RunData;
use crate::measure::active_forces_on;
use crate::plot::{panels, Arrow, Legend, LinePlot, Panel, Series, Snapshot, FORCE_BLUE, MARK_RED};
use crate::run::initial::{Initial, PolarAngle};
use crate::run::RunConfig;
use serde::{Deserialize, Serialize};
use std::path::Path;

use super::snapshot::tissue_of;

const FAMILY: &str = "s6";
/// The contractile activities scanned.
const ZETA_C: &[f64] = &[0.0, -0.1, -0.2, -0.4, -0.8];
/// α steps of the scan (α = k / STEPS_PER_UNIT).
const STEPS_PER_UNIT: f64 = 100.0;
/// The snapshot's (α, ζc).
const SNAPSHOT: (f64, f64) = (0.1, -0.2);
/// "Roughly linear": the line explains at least this share of the means' variance.
const MIN_R2: f64 = 0.9;
/// Drawn length of the largest force arrow (a cell is about 1.1 across).
const LONGEST_ARROW: f64 = 0.8;

pub(super) const CLAIM_10: &str = "the separating polar activity α* grows roughly linearly with |ζc|";

/// The pair's runs at each scale, and the α a scan that has not separated stops at.
#[derive(Clone, Copy)]
struct S6Scale {
    run: RunScale,
    max_alpha: f64,
}

const REDUCED: S6Scale = S6Scale {
    run: RunScale {
        lattice: [16, 16],
        t_end: 1e4,
        sample_every: 50.0,
        replicates: 3,
        first_replicate: 0,
    },
    max_alpha: 1.0,
};

const SCALES: PerScale<S6Scale> = PerScale {
    smoke: S6Scale {
        run: RunScale {
            lattice: [8, 8],
            t_end: 10.0,
            sample_every: 1.0,
            replicates: 3,
            first_replicate: 0,
        },
        max_alpha: 0.02,
    },
    reduced: REDUCED,
    full: S6Scale {
        run: RunScale {
            lattice: [32, 32],
            t_end: 5e4,
            sample_every: 100.0,
            replicates: 3,
            first_replicate: 0,
        },
        max_alpha: 1.0,
    },
    larger: S6Scale {
        run: REDUCED.run.larger(),
        ..REDUCED
    },
    longer: S6Scale {
        run: REDUCED.run.longer(),
        ..REDUCED
    },
};

/// The `larger` note: a scan's cost is counted from its first stage only.
const LARGER_SCAN_NOTE: &str = "the check of the reduced scale: the paper's 32 × 32 tissue at the reduced t_end, \
     replicates of seeds of their own; the runs counted are the scans' first stage (α = 0), more follow until each pair \
     separates";

fn scale(s: Scale) -> S6Scale {
    SCALES.at(s)
}

/// Replicate `replicate` of ζc with polar activity α.
fn run(s: Scale, zc: f64, alpha: f64, replicate: usize) -> Planned {
    let p = scale(s).run;
    let config = RunConfig {
        initial: Initial::Pair,
        zeta_first: 0.0,
        zeta_second: zc,
        polar_alpha: alpha,
        // "apart" needs a polar force: α = 0 keeps the default.
        polar_angle: if alpha == 0.0 {
            PolarAngle::Random
        } else {
            PolarAngle::Apart
        },
        seed: p.seed(FAMILY, &mixture_point(0.0, zc), replicate),
        stop_when_apart: true,
        ..p.config()
    };
    Planned::new(config, replicate)
}

/// The α of scan step k.
fn alpha(k: u32) -> f64 {
    k as f64 / STEPS_PER_UNIT
}

/// What a run is for (the table's `role` column: `snapshot` or `scan`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
enum Role {
    /// The figure's snapshot run (row 0).
    Snapshot,
    /// A step of a scan.
    Scan,
}

/// One run: the snapshot run or a step of a scan.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct PairRow {
    role: Role,
    zeta_contractile: f64,
    polar_alpha: f64,
    replicate: usize,
    seed: u64,
    n_cells: usize,
    /// The first sample at which the two no longer share a junction (NaN: never).
    separated_at: f64,
    final_state_sha256: String,
}

impl Record for PairRow {}

impl PairRow {
    fn separated(&self) -> bool {
        self.separated_at.is_finite()
    }
}

/// One (ζc, replicate)'s scan so far.
struct Scan {
    zeta_contractile: f64,
    replicate: usize,
    /// The highest α run so far.
    highest: f64,
    /// α*: the α of its first separating run (NaN: none yet).
    alpha_star: f64,
}

/// Every scan in the table, in plan order (ζc as in ZETA_C, then replicate).
fn scans(rows: &[PairRow]) -> Vec<Scan> {
    let mut out = Vec::new();
    for &zc in ZETA_C {
        let steps: Vec<&PairRow> = rows
            .iter()
            .filter(|r| r.role == Role::Scan && r.zeta_contractile == zc)
            .collect();
        let mut replicates: Vec<usize> = steps.iter().map(|r| r.replicate).collect();
        replicates.sort_unstable();
        replicates.dedup();
        for rep in replicates {
            let mine = steps.iter().filter(|r| r.replicate == rep);
            out.push(Scan {
                zeta_contractile: zc,
                replicate: rep,
                highest: mine.clone().map(|r| r.polar_alpha).fold(f64::NEG_INFINITY, f64::max),
                alpha_star: mine
                    .filter(|r| r.separated())
                    .map(|r| r.polar_alpha)
                    .fold(f64::NAN, f64::min),
            });
        }
    }
    out
}

/// The highest α any scan has reached.
fn highest_alpha(scans: &[Scan]) -> f64 {
    scans.iter().map(|s| s.highest).fold(0.0, f64::max)
}

/// Each scan's α* (NaN: none, up to the α it reached), as points over |ζc|, ascending.
fn thresholds(scans: &[Scan]) -> Vec<Point> {
    let mut points: Vec<Point> = Vec::new();
    for s in scans {
        match points.last_mut() {
            Some(p) if p.x == s.zeta_contractile.abs() => p.values.push(s.alpha_star),
            _ => points.push(Point {
                x: s.zeta_contractile.abs(),
                values: vec![s.alpha_star],
            }),
        }
    }
    points
}

/// The least-squares line α* = a + b |ζc| through every replicate's α*: (a, b), their
/// 95 % half-widths, and R² of the line against the points' means.
struct Fit {
    intercept: f64,
    slope: f64,
    intercept_half: f64,
    slope_half: f64,
    r2_of_means: f64,
}

fn fit(points: &[Point]) -> Option<Fit> {
    let (x, y): (Vec<f64>, Vec<f64>) = points
        .iter()
        .flat_map(|p| p.values.iter().map(move |&v| (p.x, v)))
        .unzip();
    let n = x.len() as f64;
    if x.len() < 3 || y.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let slope = least_squares_slope(&x, &y)?;
    let (mx, my) = (mean(&x), mean(&y));
    let intercept = my - slope * mx;
    let sxx: f64 = x.iter().map(|v| (v - mx).powi(2)).sum();
    let ssr: f64 = x.iter().zip(&y).map(|(a, b)| (b - intercept - slope * a).powi(2)).sum();
    let s = (ssr / (n - 2.0)).sqrt();
    let t = t_quantile(0.975, n - 2.0);
    let means: Vec<f64> = points.iter().map(Point::mean).collect();
    let m = mean(&means);
    let total: f64 = means.iter().map(|v| (v - m).powi(2)).sum();
    let missed: f64 = points
        .iter()
        .map(|p| (p.mean() - intercept - slope * p.x).powi(2))
        .sum();
    Some(Fit {
        intercept,
        slope,
        intercept_half: t * s * (1.0 / n + mx * mx / sxx).sqrt(),
        slope_half: t * s / sxx.sqrt(),
        r2_of_means: if total > 0.0 { 1.0 - missed / total } else { f64::NAN },
    })
}

fn judge_rows(rows: &[PairRow]) -> ClaimPart {
    let scans = scans(rows);
    let max_alpha = highest_alpha(&scans);
    let points = thresholds(&scans);
    let unseparated: Vec<String> = points
        .iter()
        .filter(|p| p.values.iter().any(|v| !v.is_finite()))
        .map(|p| format!("|ζc| = {}", p.x))
        .collect();
    let scope = "α* vs |ζc|";
    let described: Vec<String> = points
        .iter()
        .filter(|p| p.values.iter().all(|v| v.is_finite()))
        .map(|p| format!("{}: {}", p.x, p.describe()))
        .collect();
    if !unseparated.is_empty() {
        return ClaimPart {
            scope: scope.into(),
            verdict: super::Verdict::Undecided,
            numbers: format!(
                "undecided: some replicate's pair did not separate up to α = {max_alpha} at {}; α* where every \
                 replicate separated, by |ζc|: {}",
                unseparated.join(", "),
                described.join("; ")
            ),
        };
    }
    match fit(&points) {
        None => ClaimPart {
            scope: scope.into(),
            verdict: super::Verdict::Undecided,
            numbers: "undecided: fewer than three α* to fit".into(),
        },
        Some(f) => ClaimPart {
            scope: scope.into(),
            verdict: super::Verdict::from_bool(f.slope - f.slope_half > 0.0 && f.r2_of_means >= MIN_R2),
            numbers: format!(
                "α* = {:.3} ± {:.3} + ({:.3} ± {:.3}) |ζc| (95 % intervals), R² of the means {:.3} vs ≥ {MIN_R2}; α* \
                 by |ζc|: {}",
                f.intercept,
                f.intercept_half,
                f.slope,
                f.slope_half,
                f.r2_of_means,
                described.join("; ")
            ),
        },
    }
}

/// Fig. S6.
pub(super) struct PairApart;

impl Experiment for PairApart {
    fn name(&self) -> &'static str {
        "s6"
    }
    fn caption(&self) -> &'static str {
        "a pair of contractile cells in a passive tissue pulled apart by opposite polar forces: the lowest separating \
         α (scanned in steps of 0.01) vs ζc, with a linear fit; the pair at α = 0.1, ζc = −0.2 with its polar (red) \
         and contractile (blue) vertex forces"
    }
    fn scale_note(&self, s: Scale) -> String {
        let S6Scale { run: p, max_alpha } = scale(s);
        format!(
            "{} cells, t_end = {}, samples every {}, ζc ∈ {ZETA_C:?}, {} replicate scans per ζc, α up to {} — {}",
            p.cells(),
            p.t_end,
            p.sample_every,
            p.replicates,
            max_alpha,
            match s {
                Scale::Larger => LARGER_SCAN_NOTE,
                _ => why(s, "1/4 the cells, 1/5 the time (docs/SCALES.md: the cluster figures)"),
            }
        )
    }
    /// The snapshot run, then every scan's first step (α = 0).
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<Planned> {
        let n = scale(s).run.replicates(seeds);
        std::iter::once(run(s, SNAPSHOT.1, SNAPSHOT.0, 0))
            .chain(ZETA_C.iter().flat_map(|&zc| (0..n).map(move |r| run(s, zc, 0.0, r))))
            .collect()
    }
    fn scans(&self) -> bool {
        true
    }
    /// Time matters here: a pair given longer may separate at a lower α.
    fn longer(&self) -> Check {
        Check::Made
    }
    /// The first run (the pair shown).
    fn drawn(&self, plan: &[Planned]) -> Vec<usize> {
        (0..plan.len().min(1)).collect()
    }
    /// The snapshot run.
    fn spot_checks(&self, _: Scale, _: &[Planned]) -> Vec<usize> {
        vec![0]
    }
}

impl Figure for PairApart {
    type Rows = Vec<PairRow>;
    fn more_runs(&self, s: Scale, _: Option<usize>, plan: &[Planned], rows: &Self::Rows) -> Vec<Planned> {
        if rows.len() != plan.len() {
            return Vec::new();
        }
        // A scan that has separated is done; else it runs the next α.
        scans(rows)
            .iter()
            .filter(|l| l.alpha_star.is_nan() && l.highest < scale(s).max_alpha)
            .map(|l| {
                let k = (l.highest * STEPS_PER_UNIT).round() as u32 + 1;
                run(s, l.zeta_contractile, alpha(k), l.replicate)
            })
            .collect()
    }
    fn compared(&self, rows: &Self::Rows) -> Option<Compared> {
        Some(Compared::of(
            "α*",
            scans(rows)
                .iter()
                .map(|s| (format!("|ζc| = {}", s.zeta_contractile.abs()), s.alpha_star)),
        ))
    }
    fn rows(&self, _: Scale, plan: &[Planned], index: usize, run: &RunData) -> Result<Self::Rows> {
        let c = run.config();
        Ok(vec![PairRow {
            role: if index == 0 { Role::Snapshot } else { Role::Scan },
            zeta_contractile: c.zeta_second,
            polar_alpha: c.polar_alpha,
            replicate: plan[index].replicate,
            seed: c.seed,
            n_cells: c.n_cells(),
            separated_at: run
                .samples
                .iter()
                .find(|x| x.largest_cluster_second <= 1)
                .map_or(f64::NAN, |x| x.t),
            final_state_sha256: run.record.final_state_sha256.clone(),
        }])
    }
    fn plot(&self, runs: &[RunData], rows: &Self::Rows, svg: &Path) -> Result<()> {
        let scans = scans(rows);
        let points = thresholds(&scans);
        let mut series: Vec<Series> = Vec::new();
        let replicates = points.iter().map(|p| p.n()).max().unwrap_or(0);
        for k in 0..replicates {
            series.push(Series {
                points: points
                    .iter()
                    .filter_map(|p| p.values.get(k).map(|&v| (p.x, v)))
                    .collect(),
                faint: true,
                ..Series::default()
            });
        }
        series.push(mean_and_error(
            format!("α*, mean ± s.e. of {replicates} scans"),
            points.clone(),
        ));
        let max_alpha = highest_alpha(&scans);
        let censored: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.values.iter().any(|v| !v.is_finite()))
            .map(|p| (p.x, max_alpha))
            .collect();
        if !censored.is_empty() {
            series.push(Series {
                label: format!("not separated by α = {max_alpha}: α* higher"),
                points: censored,
                ..Series::default()
            });
        }
        if let Some(f) = fit(&points) {
            let top = points.iter().map(|p| p.x).fold(0.0, f64::max);
            series.push(Series {
                label: format!("least squares: {:.3} + {:.3} |ζc|", f.intercept, f.slope),
                points: vec![(0.0, f.intercept), (top, f.intercept + f.slope * top)],
                ..Series::default()
            });
        }
        let curve = LinePlot {
            title: format!("separating polar activity, {} cells", rows[0].n_cells),
            x_label: "|ζc|".into(),
            y_label: "α*".into(),
            series,
            dotted_y: Vec::new(),
            dashed_x: Vec::new(),
            y_range: None,
            log_axes: false,
            legend: Legend::UpperLeft,
        };
        let shown = &runs[0];
        let tissue = tissue_of(shown, &shown.final_state)?;
        let pair: Vec<usize> = (0..tissue.n_cells())
            .filter(|&c| tissue.polar_activities()[c] != 0.0)
            .collect();
        let forces = active_forces_on(&tissue, &shown.config().model(), &pair);
        let longest = forces
            .iter()
            .flat_map(|f| [f.polar.norm(), f.nematic.norm()])
            .fold(0.0, f64::max);
        let scale_to = if longest > 0.0 { LONGEST_ARROW / longest } else { 0.0 };
        let arrows = forces
            .iter()
            .flat_map(|f| {
                [
                    Arrow {
                        from: f.at,
                        vector: scale_to * f.polar,
                        colour: MARK_RED,
                    },
                    Arrow {
                        from: f.at,
                        vector: scale_to * f.nematic,
                        colour: FORCE_BLUE,
                    },
                ]
            })
            .collect();
        let c = shown.config();
        let snapshot = Snapshot {
            highlight: Some(pair),
            directors: false,
            arrows,
            ..Snapshot::plain(
                &tissue,
                format!(
                    "α = {}, ζc = {}, t = {}: polar (red), contractile (blue) vertex forces",
                    c.polar_alpha, c.zeta_second, shown.final_state.time
                ),
            )
        };
        panels(svg, &[vec![Panel::Line(curve), Panel::Tissue(snapshot)]])
    }
    fn judge(&self, rows: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
        Ok(vec![Claim::from_parts(
            "10",
            CLAIM_10,
            format!(
                "over every replicate's α* (the first α of 0, 0.01, … whose pair stops sharing a junction by t_end): \
                 the least-squares slope of α* vs |ζc| has its 95 % interval above 0 and the line explains at least \
                 {MIN_R2} of the variance of the per-ζc means"
            ),
            vec![judge_rows(rows)],
        )])
    }
}

/// Claim 10 as the paper states it (judged by [`judge_rows`]).
pub(super) static CLAIM_TEXT_10: ClaimText = ClaimText {
    id: "10",
    title: "the force that separates a contractile pair grows linearly with |ζc|",
    words: &[
        Quote {
            place: "Results",
            words: "To quantify the effective attraction, we measure the threshold force necessary to pull apart a \
                    pair of adjacent contractile cells in an otherwise passive tissue. This force increases \
                    approximately linearly with the magnitude of contractile activity.",
        },
        Quote {
            place: "Supplement, Sec. IV",
            words: "Simulations run until t = 5×10⁴, and we scan over polar activities in increments of 0.01 from 0. \
                    Figure S6(a) shows the lowest polar activity α* at which the two cells are separated by the end \
                    of the simulation for different ζc.",
        },
    ],
    judged_by: &["s6"],
    reading: "\"Increases\" is read as the least-squares slope of α* against |ζc| above 0 (95 % interval); \
              \"approximately linearly\" as the line explaining at least 90 % of the variance of the per-ζc means \
              (R² ≥ 0.9). Where this is weaker than the words: R² over five means is a loose test of \
              \"approximately linearly\" — a curve that bends can pass it.",
    scale_checks: "The same scans in the paper's 1024 cells (the larger check) give the same verdict, with α* the \
                   same at ζc = 0 and −0.1, within a step or two at −0.2 and −0.4, and 0.62–0.67 against 0.58–0.64 \
                   at −0.8 (docs/SCALES.md, \"The cluster figures\"). Scans twice as long (the longer check, 256 \
                   cells to 2×10⁴) give the same verdict and the same thresholds where they are sharp; at −0.8 they \
                   separate first at 0.64–0.79, so the time does not lower α* there. At ζc = −0.8 separation is \
                   sporadic in α at every size.",
    deviations: "The reduced scans run to t = 10⁴, a fifth of the paper's time.",
};
