//! Reproduces Fig. 1: a random 50:50 mixture of extensile (ζ_e) and contractile (ζ_c)
//! cells sorts. (a) initial condition, (b) the same run at t_end, (c) its SI(t);
//! (d) SI at t_end vs ζ_c, one curve per ζ_e; (e) SI at t_end vs ζ_e, one curve per ζ_c.
//!
//! Runs: one (ζ_e, ζ_c) grid of random mixtures (SPEC §3 gives the grid); panels a–c use
//! its (0.1, −0.4) point, so all five panels share one set of runs.
//!
//! Scales (all parameters in `Fig1Scale` below; nothing else is scale-dependent):
//! - full: 32 × 32 cells, t_end = 6×10⁵ (the paper's), one run per grid point;
//! - reduced: 16 × 16 cells, t_end = 2×10⁴, one run per point: 256-cell tissues sort
//!   about as far by 2×10⁴ as 1024-cell ones by ~10⁵; the whole grid takes minutes;
//! - smoke: 6 × 6 cells, t_end = 50, a 2 × 2 grid: plumbing only.
//!
//! "SI at t_end" is the mean of SI over the final fifth of the run, and its noise σ the
//! standard deviation of SI about a straight-line fit over that window, so that a rise
//! still under way is not counted as noise (pooled with the seed-to-seed spread when
//! there are repeats, see `stats::combine`). Claim rules:
//! - claim 1 (fig1c): SI(0) within 0.05 of 0.5, and SI_end − 2σ ≥ 0.5 + 0.15 ("well
//!   above": at least 30 % of the way to full separation);
//! - claim 2 (fig1d): for every ζ_e > 0, going to the next larger |ζ_c| never lowers SI
//!   by more than 2·sqrt(σ₁² + σ₂²);
//! - claim 3 (fig1e): at the strongest contractility of the grid, the largest SI over ζ_e
//!   is at an interior ζ_e and stands above both ends by more than 2·sqrt(σ₁² + σ₂²); and
//!   at ζ_e = 0, |SI − 0.5| ≤ 0.05 + 2σ for every ζ_c.

use super::stats::{combine, diff_sigma, final_window, Noisy};
use super::{Claim, Experiment, Scale, Verdict};
use crate::error::{Error, Result};
use crate::jobs::{write_atomic, RunData};
use crate::measure::segregation_index;
use crate::plot::{line_plot, tissue_snapshot, LinePlot, Series};
use crate::run::RunConfig;
use crate::tissue::{cell_shape, Tissue};
use std::path::Path;

/// Everything that differs between scales.
struct Fig1Scale {
    lattice: [usize; 2],
    t_end: f64,
    sample_every: f64,
    seeds: usize,
    zeta_extensile: &'static [f64],
    zeta_contractile: &'static [f64],
}

const PAPER_ZETA_E: &[f64] = &[0.0, 0.05, 0.1, 0.2, 0.4, 0.8];
const PAPER_ZETA_C: &[f64] = &[0.0, -0.1, -0.2, -0.4, -0.8];

fn scale(scale: Scale) -> Fig1Scale {
    match scale {
        Scale::Full => Fig1Scale {
            lattice: [32, 32],
            t_end: 6e5,
            sample_every: 2000.0,
            seeds: 1,
            zeta_extensile: PAPER_ZETA_E,
            zeta_contractile: PAPER_ZETA_C,
        },
        Scale::Reduced => Fig1Scale {
            lattice: [16, 16],
            t_end: 2e4,
            sample_every: 250.0,
            seeds: 1,
            zeta_extensile: PAPER_ZETA_E,
            zeta_contractile: PAPER_ZETA_C,
        },
        Scale::Smoke => Fig1Scale {
            lattice: [6, 6],
            t_end: 50.0,
            sample_every: 10.0,
            seeds: 1,
            zeta_extensile: &[0.0, 0.1],
            zeta_contractile: &[0.0, -0.4],
        },
    }
}

/// The (ζ_e, ζ_c) of panels a–c.
const SHOWCASE: (f64, f64) = (0.1, -0.4);
/// SI at t_end is averaged over this final fraction of the run.
const FINAL_WINDOW: f64 = 0.2;
/// "≈ 0.5": a random mixture's SI lies within this of 0.5.
const MIXED_BAND: f64 = 0.05;
/// "Well above 0.5": at least this far above.
const WELL_ABOVE: f64 = 0.15;
/// Differences count when they exceed this many σ.
const SIGMAS: f64 = 2.0;

fn note(s: Scale) -> String {
    let p = scale(s);
    let cells = p.lattice[0] * p.lattice[1];
    format!(
        "{} cells, t_end = {}, {} × {} (ζe, ζc) grid, {} seed(s){}",
        cells,
        p.t_end,
        p.zeta_extensile.len(),
        p.zeta_contractile.len(),
        p.seeds,
        match s {
            Scale::Full => " — the paper's",
            Scale::Reduced => " — 1/4 the cells, 1/30 the time",
            Scale::Smoke => " — plumbing only",
        }
    )
}

fn grid(s: Scale, seeds: Option<usize>) -> Vec<RunConfig> {
    let p = scale(s);
    let mut runs = Vec::new();
    for &ze in p.zeta_extensile {
        for &zc in p.zeta_contractile {
            for seed in 1..=seeds.unwrap_or(p.seeds) as u64 {
                runs.push(RunConfig {
                    lattice: p.lattice,
                    t_end: p.t_end,
                    sample_every: p.sample_every,
                    seed,
                    zeta_extensile: ze,
                    zeta_contractile: zc,
                    ..RunConfig::default()
                });
            }
        }
    }
    runs
}

/// The first seed's run of the showcase point.
fn showcase(s: Scale, seeds: Option<usize>) -> Vec<RunConfig> {
    let all = grid(s, seeds);
    let p = scale(s);
    let (ze, zc) = if p.zeta_extensile.contains(&SHOWCASE.0) {
        SHOWCASE
    } else {
        (p.zeta_extensile[1], p.zeta_contractile[1])
    };
    all.into_iter()
        .filter(|c| c.zeta_extensile == ze && c.zeta_contractile == zc && c.seed == 1)
        .collect()
}

fn tissue_of(run: &RunData, state: &crate::run::TissueState) -> Result<Tissue> {
    state.to_tissue().map_err(|e| Error::BadData {
        path: run.key.clone().into(),
        message: e.to_string(),
    })
}

/// Writes one row per cell of a snapshot.
fn snapshot_csv(path: &Path, tissue: &Tissue, t: f64) -> Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "t",
        "cell",
        "type",
        "zeta",
        "centre_x",
        "centre_y",
        "area",
        "perimeter",
        "director_angle",
        "q_magnitude",
    ])
    .map_err(|e| Error::io(path, e.into()))?;
    for c in 0..tissue.n_cells() {
        let s = cell_shape(tissue, c);
        let centre = crate::tissue::cell_centre(tissue, c);
        let row = [
            t,
            c as f64,
            tissue.cell_types()[c].0 as f64,
            tissue.activities()[c],
            centre.x.rem_euclid(tissue.periodic_box().lx),
            centre.y.rem_euclid(tissue.periodic_box().ly),
            s.area,
            s.perimeter,
            s.director_angle(),
            s.q_magnitude(),
        ];
        w.write_record(row.iter().map(|v| v.to_string()))
            .map_err(|e| Error::io(path, e.into()))?;
    }
    write_atomic(path, &w.into_inner().expect("in memory"))
}

struct Snapshot {
    name: &'static str,
    caption: &'static str,
    at_end: bool,
}

impl Experiment for Snapshot {
    fn name(&self) -> &'static str {
        self.name
    }
    fn caption(&self) -> &'static str {
        self.caption
    }
    fn scale_note(&self, s: Scale) -> String {
        let p = scale(s);
        format!(
            "the (ζe, ζc) = (0.1, −0.4) run of fig1d: {} cells, t_end = {}",
            p.lattice[0] * p.lattice[1],
            p.t_end
        )
    }
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<RunConfig> {
        showcase(s, seeds)
    }
    fn render(&self, _: Scale, runs: &[RunData], out: &Path) -> Result<Vec<Claim>> {
        let run = &runs[0];
        let state = if self.at_end {
            &run.final_state
        } else {
            &run.initial_state
        };
        let (tissue, t) = (tissue_of(run, state)?, state.time);
        let c = run.config();
        let title = format!(
            "ζe = {}, ζc = {}, t = {t}, SI = {:.3}",
            c.zeta_extensile,
            c.zeta_contractile,
            segregation_index(&tissue)
        );
        tissue_snapshot(&out.join(format!("{}.svg", self.name)), &tissue, &title)?;
        snapshot_csv(&out.join(format!("{}.csv", self.name)), &tissue, t)?;
        Ok(vec![])
    }
}

struct SiTrace;

impl Experiment for SiTrace {
    fn name(&self) -> &'static str {
        "fig1c"
    }
    fn caption(&self) -> &'static str {
        "SI(t) of the fig1a/b run (ζe = 0.1, ζc = −0.4)"
    }
    fn scale_note(&self, s: Scale) -> String {
        Snapshot {
            name: "",
            caption: "",
            at_end: false,
        }
        .scale_note(s)
    }
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<RunConfig> {
        showcase(s, seeds)
    }
    fn render(&self, _: Scale, runs: &[RunData], out: &Path) -> Result<Vec<Claim>> {
        let run = &runs[0];
        let c = run.config();
        let mut w = csv::Writer::from_writer(Vec::new());
        let csv_path = out.join("fig1c.csv");
        w.write_record(["t", "si", "zeta_extensile", "zeta_contractile", "seed"])
            .map_err(|e| Error::io(&csv_path, e.into()))?;
        for s in &run.samples {
            w.write_record([
                s.t.to_string(),
                s.si.to_string(),
                c.zeta_extensile.to_string(),
                c.zeta_contractile.to_string(),
                c.seed.to_string(),
            ])
            .map_err(|e| Error::io(&csv_path, e.into()))?;
        }
        write_atomic(&csv_path, &w.into_inner().expect("in memory"))?;
        line_plot(
            &out.join("fig1c.svg"),
            &LinePlot {
                title: format!("SI(t), ζe = {}, ζc = {}", c.zeta_extensile, c.zeta_contractile),
                x_label: "t".into(),
                y_label: "SI".into(),
                series: vec![Series {
                    label: String::new(),
                    points: run.samples.iter().map(|s| (s.t, s.si)).collect(),
                }],
                dotted_y: vec![0.5],
                y_range: Some((0.4, 1.0)),
            },
        )?;
        let start = run.samples[0].si;
        let end = final_window(&run.samples, FINAL_WINDOW, |s| s.si);
        let ok = (start - 0.5).abs() <= MIXED_BAND && end.value - SIGMAS * end.sigma >= 0.5 + WELL_ABOVE;
        Ok(vec![Claim {
            id: "1".into(),
            statement: "a 50:50 mix with ζe = 0.1, ζc = −0.4 sorts: SI rises from ≈ 0.5 well above it".into(),
            rule: format!(
                "|SI(0) − 0.5| ≤ {MIXED_BAND} and SI_end − {SIGMAS}σ ≥ {}",
                0.5 + WELL_ABOVE
            ),
            verdict: Verdict::from_bool(ok),
            numbers: format!(
                "SI(0) = {start:.3}; SI_end = {:.3} ± {:.3} (mean ± σ over t ≥ {}); need SI_end − 2σ ≥ {:.2}",
                end.value,
                end.sigma,
                (1.0 - FINAL_WINDOW) * c.t_end,
                0.5 + WELL_ABOVE
            ),
        }])
    }
}

/// SI at t_end of every grid point (repeats combined).
struct GridPoint {
    zeta_e: f64,
    zeta_c: f64,
    si: Noisy,
}

fn grid_points(runs: &[RunData]) -> Vec<GridPoint> {
    let mut points: Vec<GridPoint> = Vec::new();
    let mut seen: Vec<(f64, f64)> = Vec::new();
    for r in runs {
        let key = (r.config().zeta_extensile, r.config().zeta_contractile);
        if seen.contains(&key) {
            continue;
        }
        seen.push(key);
        let repeats: Vec<Noisy> = runs
            .iter()
            .filter(|q| (q.config().zeta_extensile, q.config().zeta_contractile) == key)
            .map(|q| final_window(&q.samples, FINAL_WINDOW, |s| s.si))
            .collect();
        points.push(GridPoint {
            zeta_e: key.0,
            zeta_c: key.1,
            si: combine(&repeats),
        });
    }
    points
}

fn grid_csv(path: &Path, runs: &[RunData]) -> Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let io = |e: csv::Error| Error::io(path, e.into());
    w.write_record([
        "zeta_extensile",
        "zeta_contractile",
        "seed",
        "n_cells",
        "t_end",
        "si_start",
        "si_end",
        "si_end_std",
    ])
    .map_err(io)?;
    for r in runs {
        let c = r.config();
        let end = final_window(&r.samples, FINAL_WINDOW, |s| s.si);
        w.write_record([
            c.zeta_extensile.to_string(),
            c.zeta_contractile.to_string(),
            c.seed.to_string(),
            (c.lattice[0] * c.lattice[1]).to_string(),
            c.t_end.to_string(),
            r.samples[0].si.to_string(),
            end.value.to_string(),
            end.sigma.to_string(),
        ])
        .map_err(io)?;
    }
    write_atomic(path, &w.into_inner().expect("in memory"))
}

fn sorted_unique(v: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = v.collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

fn point(points: &[GridPoint], ze: f64, zc: f64) -> Noisy {
    points
        .iter()
        .find(|p| p.zeta_e == ze && p.zeta_c == zc)
        .expect("grid point")
        .si
}

/// fig1d (SI vs ζ_c per ζ_e) or fig1e (SI vs ζ_e per ζ_c).
struct SiGrid {
    versus_contractile: bool,
}

impl Experiment for SiGrid {
    fn name(&self) -> &'static str {
        if self.versus_contractile {
            "fig1d"
        } else {
            "fig1e"
        }
    }
    fn caption(&self) -> &'static str {
        if self.versus_contractile {
            "SI at t_end vs ζc, one curve per ζe"
        } else {
            "SI at t_end vs ζe, one curve per ζc"
        }
    }
    fn scale_note(&self, s: Scale) -> String {
        note(s)
    }
    fn runs(&self, s: Scale, seeds: Option<usize>) -> Vec<RunConfig> {
        grid(s, seeds)
    }
    fn render(&self, _: Scale, runs: &[RunData], out: &Path) -> Result<Vec<Claim>> {
        let name = self.name();
        grid_csv(&out.join(format!("{name}.csv")), runs)?;
        let points = grid_points(runs);
        let zes = sorted_unique(points.iter().map(|p| p.zeta_e));
        let zcs = sorted_unique(points.iter().map(|p| p.zeta_c)); // most contractile first
        let series = if self.versus_contractile {
            zes.iter()
                .map(|&ze| Series {
                    label: format!("ζe = {ze}"),
                    points: zcs.iter().map(|&zc| (zc, point(&points, ze, zc).value)).collect(),
                })
                .collect()
        } else {
            zcs.iter()
                .map(|&zc| Series {
                    label: format!("ζc = {zc}"),
                    points: zes.iter().map(|&ze| (ze, point(&points, ze, zc).value)).collect(),
                })
                .collect()
        };
        line_plot(
            &out.join(format!("{name}.svg")),
            &LinePlot {
                title: format!("SI at t_end = {}", runs[0].config().t_end),
                x_label: if self.versus_contractile {
                    "ζc".into()
                } else {
                    "ζe".into()
                },
                y_label: "SI".into(),
                series,
                dotted_y: vec![0.5],
                y_range: Some((0.4, 1.0)),
            },
        )?;
        Ok(vec![if self.versus_contractile {
            monotonic_in_contractility(&points, &zes, &zcs)
        } else {
            interior_maximum(&points, &zes, &zcs)
        }])
    }
}

fn monotonic_in_contractility(points: &[GridPoint], zes: &[f64], zcs: &[f64]) -> Claim {
    // |ζc| ascending
    let by_strength: Vec<f64> = zcs.iter().rev().copied().collect();
    let mut worst = f64::INFINITY;
    let mut worst_at = String::new();
    for &ze in zes.iter().filter(|&&z| z > 0.0) {
        for pair in by_strength.windows(2) {
            let (a, b) = (point(points, ze, pair[0]), point(points, ze, pair[1]));
            let margin = SIGMAS * diff_sigma(a, b) - (a.value - b.value);
            if margin < worst {
                worst = margin;
                worst_at = format!(
                    "ζe = {ze}: SI {:.3} ± {:.3} at ζc = {} → {:.3} ± {:.3} at ζc = {}",
                    a.value, a.sigma, pair[0], b.value, b.sigma, pair[1]
                );
            }
        }
    }
    Claim {
        id: "2".into(),
        statement: "at each ζe > 0, SI at t_end does not decrease as |ζc| grows (within noise)".into(),
        rule: format!("every step to larger |ζc| lowers SI by at most {SIGMAS}·sqrt(σ₁² + σ₂²)"),
        verdict: Verdict::from_bool(worst >= 0.0),
        numbers: format!("smallest margin {worst:.3} ({worst_at})"),
    }
}

fn interior_maximum(points: &[GridPoint], zes: &[f64], zcs: &[f64]) -> Claim {
    let strongest = zcs[0];
    let curve: Vec<Noisy> = zes.iter().map(|&ze| point(points, ze, strongest)).collect();
    let (peak, best) = curve.iter().enumerate().fold(
        (0, curve[0]),
        |acc, (i, &p)| if p.value > acc.1.value { (i, p) } else { acc },
    );
    let (first, last) = (curve[0], curve[curve.len() - 1]);
    let interior = peak != 0 && peak != curve.len() - 1;
    let above = |end: Noisy| best.value - end.value - SIGMAS * diff_sigma(best, end);
    let (above_first, above_last) = (above(first), above(last));
    let peak_ok = interior && above_first > 0.0 && above_last > 0.0;
    let no_sorting: Vec<(f64, Noisy)> = zcs.iter().map(|&zc| (zc, point(points, 0.0, zc))).collect();
    let worst_zero = no_sorting
        .iter()
        .map(|(zc, p)| (*zc, (p.value - 0.5).abs() - (MIXED_BAND + SIGMAS * p.sigma), p.value))
        .fold(
            (0.0, f64::NEG_INFINITY, 0.0),
            |acc, x| if x.1 > acc.1 { x } else { acc },
        );
    let zero_ok = worst_zero.1 <= 0.0;
    Claim {
        id: "3".into(),
        statement: "at strong contractility SI vs ζe has an interior maximum; with ζe = 0 there is no sorting".into(),
        rule: format!(
            "at the strongest ζc the peak over ζe is interior and exceeds both ends by > {SIGMAS}·sqrt(σ₁² + σ₂²); at ζe = 0, |SI − 0.5| ≤ {MIXED_BAND} + {SIGMAS}σ for every ζc"
        ),
        verdict: Verdict::from_bool(peak_ok && zero_ok),
        numbers: format!(
            "ζc = {strongest}: peak SI {:.3} ± {:.3} at ζe = {} ({}); ends {:.3} (ζe = {}) and {:.3} (ζe = {}); margins {:.3}, {:.3}. ζe = 0: worst SI {:.3} at ζc = {} (margin {:.3})",
            best.value,
            best.sigma,
            zes[peak],
            if interior { "interior" } else { "at an end" },
            first.value,
            zes[0],
            last.value,
            zes[zes.len() - 1],
            above_first,
            above_last,
            worst_zero.2,
            worst_zero.0,
            -worst_zero.1
        ),
    }
}

static FIG1A: Snapshot = Snapshot {
    name: "fig1a",
    caption: "initial condition: random 50:50 mix, ζe = 0.1 (blue), ζc = −0.4 (orange), directors",
    at_end: false,
};
static FIG1B: Snapshot = Snapshot {
    name: "fig1b",
    caption: "the fig1a run at t_end",
    at_end: true,
};
static FIG1C: SiTrace = SiTrace;
static FIG1D: SiGrid = SiGrid {
    versus_contractile: true,
};
static FIG1E: SiGrid = SiGrid {
    versus_contractile: false,
};

pub(super) fn experiments() -> Vec<&'static dyn Experiment> {
    vec![&FIG1A, &FIG1B, &FIG1C, &FIG1D, &FIG1E]
}
