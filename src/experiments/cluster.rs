//! Runs that start from a cluster of the second population in a bulk of the first
//! (`initial = "cluster"`): the runs of Fig. 3 and of the supplement's cluster figures
//! (s5, s9). The first population's ζ (`zeta_first`) is the bulk's, the second's
//! (`zeta_second`) the cluster's, whatever their signs; the table keeps Fig. 1's column
//! names for them (`zeta_extensile`, `zeta_contractile`). This module holds the
//! per-sample record those experiments tabulate — the size of the largest connected
//! cluster of the cluster's population — and what they read from it; it never steps a
//! tissue.

use super::curves::{point, traces_of, Trace};
use super::stats::Point;
use super::table::Record;
use super::Planned;
use crate::jobs::RunData;
use crate::plot::{Legend, LinePlot, Series};
use serde::{Deserialize, Serialize};

/// One sample of one cluster run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClusterRow {
    /// ζ of the bulk (the first population).
    #[serde(rename = "zeta_extensile")]
    pub zeta_bulk: f64,
    /// ζ of the cluster (the second population).
    #[serde(rename = "zeta_contractile")]
    pub zeta_cluster: f64,
    /// α of the cluster's cells.
    pub polar_alpha: f64,
    pub replicate: usize,
    pub seed: u64,
    pub n_cells: usize,
    /// Cells of the initial cluster.
    pub cluster_cells: usize,
    pub t: f64,
    /// Cells in the largest connected cluster of the cluster's population.
    pub largest_cluster: usize,
    /// sha256 of the final tissue's exact bits.
    pub final_state_sha256: String,
}

impl Record for ClusterRow {}

/// The table rows of run `index` of a plan of cluster runs: one per sample.
pub fn cluster_rows(plan: &[Planned], index: usize, run: &RunData) -> Vec<ClusterRow> {
    let c = run.config();
    let replicate = plan[index].replicate;
    run.samples
        .iter()
        .map(|s| ClusterRow {
            zeta_bulk: c.zeta_first,
            zeta_cluster: c.zeta_second,
            polar_alpha: c.polar_alpha,
            replicate,
            seed: c.seed,
            n_cells: c.n_cells(),
            cluster_cells: c.cluster_cells,
            t: s.t,
            largest_cluster: s.largest_cluster_second,
            final_state_sha256: run.record.final_state_sha256.clone(),
        })
        .collect()
}

/// The traces of the runs at one (bulk ζ, cluster ζ) point, one per replicate, in
/// replicate order.
pub fn traces(rows: &[ClusterRow], zeta_bulk: f64, zeta_cluster: f64) -> Vec<Trace> {
    traces_of(
        rows.iter()
            .filter(|r| r.zeta_bulk == zeta_bulk && r.zeta_cluster == zeta_cluster),
        |r| r.replicate,
        |r| (r.t, r.largest_cluster as f64),
    )
}

/// The size-at-t_end curve of the bulk ζ `zeta_bulk` over the cluster's |ζ|, one point
/// per cluster ζ of `zeta_clusters` that has runs.
pub fn final_curve(rows: &[ClusterRow], zeta_bulk: f64, zeta_clusters: &[f64]) -> Vec<Point> {
    let mut curve: Vec<Point> = zeta_clusters
        .iter()
        .map(|&zc| point(&traces(rows, zeta_bulk, zc), zc.abs(), Trace::final_mean))
        .filter(|p| p.n() > 0)
        .collect();
    curve.sort_by(|a, b| a.x.total_cmp(&b.x));
    curve
}

/// The size at t_end of every (bulk ζ, cluster ζ) point with replicates, for the checks
/// page's comparison of scales.
pub fn compared_sizes(rows: &[ClusterRow]) -> super::Compared {
    // Each point once, in first-seen order (a plan may return to a point later).
    let mut points: Vec<(f64, f64)> = Vec::new();
    for r in rows {
        if !points.contains(&(r.zeta_bulk, r.zeta_cluster)) {
            points.push((r.zeta_bulk, r.zeta_cluster));
        }
    }
    super::Compared::of(
        "the size at t_end",
        points.into_iter().flat_map(|(b, c)| {
            traces(rows, b, c)
                .into_iter()
                .map(move |t| (format!("({b}, {c})"), t.final_mean()))
        }),
    )
}

/// The plot of largest-cluster size vs t, from 0 to a little above the cluster's cells;
/// the legend in the lower left, which curves that start whole leave free.
pub fn size_plot(title: String, series: Vec<Series>, cluster_cells: usize) -> LinePlot {
    LinePlot {
        title,
        x_label: "t".into(),
        y_label: "largest cluster (cells)".into(),
        series,
        dotted_y: Vec::new(),
        dashed_x: Vec::new(),
        y_range: Some((0.0, cluster_cells as f64 * 1.05)),
        log_axes: false,
        legend: Legend::LowerLeft,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::curves::mean_trace;

    fn row(zc: f64, replicate: usize, t: f64, size: usize) -> ClusterRow {
        ClusterRow {
            zeta_bulk: 0.2,
            zeta_cluster: zc,
            polar_alpha: 0.0,
            replicate,
            seed: replicate as u64,
            n_cells: 256,
            cluster_cells: 64,
            t,
            largest_cluster: size,
            final_state_sha256: String::new(),
        }
    }

    #[test]
    fn a_trace_s_final_mean_is_its_last_fifth_and_its_run_mean_the_whole_run() {
        // t = 0, 10, …, 100; size 64 until t = 50, then 10: the final fifth is t ≥ 80.
        let rows: Vec<ClusterRow> = (0..=10)
            .map(|k| row(-0.1, 0, 10.0 * k as f64, if k <= 5 { 64 } else { 10 }))
            .collect();
        let t = &traces(&rows, 0.2, -0.1)[0];
        assert_eq!(t.final_mean(), 10.0);
        assert!((t.run_mean() - (6.0 * 64.0 + 5.0 * 10.0) / 11.0).abs() < 1e-12);
    }

    #[test]
    fn traces_group_by_point_and_replicate_and_the_mean_trace_averages_them() {
        let mut rows = Vec::new();
        for r in [1, 0] {
            for k in 0..3 {
                rows.push(row(-0.4, r, k as f64, 60 + r + k));
            }
        }
        rows.push(row(-0.8, 0, 0.0, 64));
        let ts = traces(&rows, 0.2, -0.4);
        assert_eq!(ts.iter().map(|t| t.replicate).collect::<Vec<_>>(), vec![0, 1]);
        let m = mean_trace(&ts);
        assert_eq!(m.len(), 3);
        assert_eq!(m[2].x, 2.0);
        assert_eq!(m[2].values, vec![62.0, 63.0]);
        assert_eq!(point(&ts, -0.4, Trace::run_mean).values, vec![61.0, 62.0]);
    }

    /// A plan that returns to a point later (s9: the map, then the claim points' other
    /// replicates) gives each point its replicates once.
    #[test]
    fn compared_sizes_count_each_replicate_of_a_revisited_point_once() {
        let rows = [row(-0.1, 0, 0.0, 64), row(-0.4, 0, 0.0, 60), row(-0.1, 1, 0.0, 50)];
        let c = compared_sizes(&rows);
        assert_eq!(c.points.len(), 1, "ζc = −0.4 has one run only");
        assert_eq!(
            (c.points[0].0.as_str(), c.points[0].1.values.clone()),
            ("(0.2, -0.1)", vec![64.0, 50.0])
        );
    }
}
