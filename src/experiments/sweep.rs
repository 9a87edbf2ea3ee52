//! Sweeps of random 50:50 mixtures over (ζe, ζc) with independent replicates: the runs
//! of Fig. 1 and of every experiment built on them (the scale study, the SI map, and the
//! supplement's variants of Fig. 1). This module owns the seeds of every run a sweep
//! makes and the per-run record those experiments tabulate; it never steps a tissue.

use super::stats::{final_window, Point};
use super::table::Record;
use super::Planned;
use crate::jobs::RunData;
use crate::run::RunConfig;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// The seed of one run: replicate `replicate` (0, 1, …) of the parameter point `point`
/// (a canonical text such as `zeta_extensile=0.1 zeta_contractile=-0.4`) of the sweep
/// `family` (`fig1`, `fig1-scale`, …).
///
/// It is the first eight bytes of sha256("cellsort replicate seed\n{family}\n{point}\n
/// {replicate}"), little-endian, kept to 53 bits so that it survives any tool that reads
/// numbers as doubles. So every (family, point, replicate) starts from its own random
/// tissue (perturbation and type assignment), a point keeps its replicates when the grid
/// around it changes, and two experiments of one family share a run exactly where they
/// share a point (fig1d, fig1e and fig1-map share the fig1 grid's runs).
pub fn replicate_seed(family: &str, point: &str, replicate: usize) -> u64 {
    let digest = Sha256::digest(format!("cellsort replicate seed\n{family}\n{point}\n{replicate}"));
    let bytes: [u8; 8] = digest[..8].try_into().expect("a sha256 has 32 bytes");
    u64::from_le_bytes(bytes) & ((1 << 53) - 1)
}

/// The canonical text of a (ζe, ζc) point, the `point` of [`replicate_seed`].
pub fn mixture_point(zeta_extensile: f64, zeta_contractile: f64) -> String {
    format!("zeta_extensile={zeta_extensile} zeta_contractile={zeta_contractile}")
}

/// The runs of a sweep: `replicates` independent random mixtures at each (ζe, ζc).
#[derive(Debug, Clone)]
pub struct MixtureSweep {
    /// The seed family (see [`replicate_seed`]).
    pub family: &'static str,
    /// Everything but the activities and the seed: lattice, times, model parameters.
    pub base: RunConfig,
    /// The (ζe, ζc) points, in the order of the run list.
    pub points: Vec<(f64, f64)>,
    pub replicates: usize,
    /// The seed index of replicate 0 (`RunScale::first_replicate`).
    pub first_replicate: usize,
}

impl MixtureSweep {
    /// Every (ζe, ζc) of two axes, ζe outermost.
    pub fn grid(zeta_extensile: &[f64], zeta_contractile: &[f64]) -> Vec<(f64, f64)> {
        zeta_extensile
            .iter()
            .flat_map(|&ze| zeta_contractile.iter().map(move |&zc| (ze, zc)))
            .collect()
    }

    /// The config of one replicate (0, 1, …) of one point.
    pub fn run(&self, (ze, zc): (f64, f64), replicate: usize) -> RunConfig {
        RunConfig {
            seed: replicate_seed(self.family, &mixture_point(ze, zc), self.first_replicate + replicate),
            zeta_first: ze,
            zeta_second: zc,
            ..self.base.clone()
        }
    }

    /// Replicate `replicate` of one point, as a planned run.
    pub fn planned(&self, point: (f64, f64), replicate: usize) -> Planned {
        Planned::new(self.run(point, replicate), replicate)
    }

    /// Every run: the points in order, each with its replicates 0, 1, … in order, declared
    /// as point k (its index in `points`) of series `series`.
    pub fn runs_in(&self, series: usize) -> Vec<Planned> {
        self.points
            .iter()
            .enumerate()
            .flat_map(|(k, &p)| (0..self.replicates).map(move |r| self.planned(p, r).at(series, k)))
            .collect()
    }

    /// Every run, as [`MixtureSweep::runs_in`] series 0.
    pub fn runs(&self) -> Vec<Planned> {
        self.runs_in(0)
    }
}

/// SI at t_end is the mean SI over this final fraction of a run.
pub const FINAL_WINDOW: f64 = 0.2;

/// One run of a mixture sweep as a row of its experiment's table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MixtureRow {
    /// The seed family: seed = `replicate_seed(family, point, replicate)`.
    pub family: String,
    pub zeta_extensile: f64,
    pub zeta_contractile: f64,
    pub replicate: usize,
    pub seed: u64,
    pub n_cells: usize,
    pub t_end: f64,
    /// SI of the initial tissue.
    pub si_start: f64,
    /// The run's SI at t_end: its mean over the final fifth of the run.
    pub si_end: f64,
    /// The scatter of SI about a line over that window (within one run; reported, never
    /// used as the error bar of a difference between points).
    pub si_end_within_std: f64,
    /// sha256 of the final tissue's exact bits.
    pub final_state_sha256: String,
}

impl Record for MixtureRow {}

impl MixtureRow {
    /// The row of one finished run, with SI at t_end taken at `horizon` (≤ the run's
    /// t_end: the run as if it had stopped there, for the scale study's time horizons).
    pub fn of(family: &str, run: &RunData, replicate: usize, horizon: f64) -> MixtureRow {
        let c = run.config();
        let (t, si): (Vec<f64>, Vec<f64>) = run
            .samples
            .iter()
            .filter(|s| s.t <= horizon)
            .map(|s| (s.t, s.si))
            .unzip();
        let end = final_window(&t, &si, FINAL_WINDOW);
        MixtureRow {
            family: family.into(),
            zeta_extensile: c.zeta_first,
            zeta_contractile: c.zeta_second,
            replicate,
            seed: c.seed,
            n_cells: c.n_cells(),
            t_end: horizon,
            si_start: run.samples[0].si,
            si_end: end.value,
            si_end_within_std: end.sigma,
            final_state_sha256: run.record.final_state_sha256.clone(),
        }
    }
}

/// SI at t_end of every (ζe, ζc) point with replicates, for the checks page's
/// comparison of scales.
pub fn compared_si(rows: &[MixtureRow]) -> super::Compared {
    super::Compared::of(
        "SI at t_end",
        rows.iter()
            .map(|r| (format!("({}, {})", r.zeta_extensile, r.zeta_contractile), r.si_end)),
    )
}

/// The table rows of run `index` of a sweep's plan: its one row at its t_end.
pub fn mixture_rows(family: &str, plan: &[Planned], index: usize, run: &RunData) -> Vec<MixtureRow> {
    vec![MixtureRow::of(family, run, plan[index].replicate, run.config().t_end)]
}

/// The curve of SI at t_end along one axis: the rows with `fixed(row)` true, one point
/// per distinct `x(row)` (ascending), each holding its replicates' values.
pub fn curve(rows: &[MixtureRow], fixed: impl Fn(&MixtureRow) -> bool, x: impl Fn(&MixtureRow) -> f64) -> Vec<Point> {
    points_of(rows.iter().filter(|r| fixed(r)), |r| x(r), |r| r.si_end)
}

/// Any table's rows as a curve: one point per distinct `x(row)` (ascending), holding the
/// `value(row)` of each of its rows, in row order.
pub fn points_of<R>(rows: impl IntoIterator<Item = R>, x: impl Fn(&R) -> f64, value: impl Fn(&R) -> f64) -> Vec<Point> {
    let mut points: Vec<Point> = Vec::new();
    for row in rows {
        let (at, v) = (x(&row), value(&row));
        match points.iter_mut().find(|p| p.x == at) {
            Some(p) => p.values.push(v),
            None => points.push(Point { x: at, values: vec![v] }),
        }
    }
    points.sort_by(|a, b| a.x.total_cmp(&b.x));
    points
}

/// The distinct values of a column of any table's rows, ascending.
pub fn distinct<R>(rows: &[R], value: impl Fn(&R) -> f64) -> Vec<f64> {
    let mut v: Vec<f64> = rows.iter().map(value).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_are_distinct_per_family_point_and_replicate_and_fit_53_bits() {
        let mut seen = std::collections::HashSet::new();
        for family in ["fig1", "fig1-scale"] {
            for ze in [0.0, 0.05, 0.1] {
                for zc in [0.0, -0.4] {
                    for r in 0..5 {
                        let s = replicate_seed(family, &mixture_point(ze, zc), r);
                        assert!(s < 1 << 53);
                        assert!(seen.insert(s), "seed {s} repeated");
                    }
                }
            }
        }
        // The function is fixed: a seed is part of every run's identity.
        assert_eq!(
            replicate_seed("fig1", &mixture_point(0.1, -0.4), 0),
            replicate_seed("fig1", "zeta_extensile=0.1 zeta_contractile=-0.4", 0)
        );
    }

    #[test]
    fn a_sweep_lists_points_then_replicates_with_their_own_seeds() {
        let sweep = MixtureSweep {
            family: "fig1",
            base: RunConfig::default(),
            points: MixtureSweep::grid(&[0.0, 0.1], &[0.0, -0.4]),
            replicates: 3,
            first_replicate: 0,
        };
        let runs = sweep.runs();
        assert_eq!(runs.len(), 12);
        let c = &runs[3].config;
        assert_eq!((c.zeta_first, c.zeta_second), (0.0, -0.4));
        let seeds: std::collections::HashSet<u64> = runs.iter().map(|p| p.config.seed).collect();
        assert_eq!(seeds.len(), 12);
        assert_eq!(runs[4].config, sweep.run((0.0, -0.4), 1));
        // Each run carries its replicate: 0, 1, 2 at every point.
        let replicates: Vec<usize> = runs.iter().map(|p| p.replicate).collect();
        assert_eq!(replicates, [0, 1, 2].repeat(4));
    }

    /// A sweep from replicate 100 on has replicate 100's seeds: the same family and
    /// points, none of the first sweep's seeds.
    #[test]
    fn a_sweep_from_a_later_replicate_has_that_replicates_seeds() {
        let first = MixtureSweep {
            family: "fig1",
            base: RunConfig::default(),
            points: vec![(0.1, -0.4)],
            replicates: 3,
            first_replicate: 0,
        };
        let later = MixtureSweep {
            first_replicate: 100,
            ..first.clone()
        };
        assert_eq!(
            later.run((0.1, -0.4), 0).seed,
            replicate_seed("fig1", &mixture_point(0.1, -0.4), 100)
        );
        let seeds =
            |s: &MixtureSweep| -> std::collections::HashSet<u64> { s.runs().iter().map(|p| p.config.seed).collect() };
        assert!(seeds(&first).is_disjoint(&seeds(&later)));
    }
}
