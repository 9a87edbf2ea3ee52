//! Curves over time and over parameters, averaged over independent replicates, as the
//! plots draw them (shared by every experiment that plots a mean curve). A point's
//! value is the mean of its replicates and its error bar their standard error.

use super::stats::{mean, Point};
use super::sweep::FINAL_WINDOW;
use crate::plot::Series;

/// One run's measure over time: (t, value), t ascending.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    pub replicate: usize,
    pub points: Vec<(f64, f64)>,
}

impl Trace {
    /// The value at t_end: its mean over the run's final fifth (a largest cluster
    /// jumps as fragments touch and part; the window averages that out within the run).
    pub fn final_mean(&self) -> f64 {
        self.window_mean(1.0 - FINAL_WINDOW, 1.0)
    }

    /// Its mean over the samples with `from` ≤ t / t_end ≤ `to` (t_end: the last sample's t).
    pub fn window_mean(&self, from: f64, to: f64) -> f64 {
        let t_end = self.points.last().map_or(0.0, |p| p.0);
        let v: Vec<f64> = self
            .points
            .iter()
            .filter(|p| p.0 >= from * t_end && p.0 <= to * t_end)
            .map(|p| p.1)
            .collect();
        mean(&v)
    }

    /// The value averaged over the whole run (the area under its curve over t_end): for
    /// a cluster's size, the sooner it breaks up, the smaller.
    pub fn run_mean(&self) -> f64 {
        mean(&self.points.iter().map(|p| p.1).collect::<Vec<_>>())
    }
}

/// The traces of per-sample rows, one per replicate (in replicate order), each holding
/// its rows' `sample(row)` = (t, value) in row order.
pub fn traces_of<R>(
    rows: impl IntoIterator<Item = R>,
    replicate: impl Fn(&R) -> usize,
    sample: impl Fn(&R) -> (f64, f64),
) -> Vec<Trace> {
    let mut out: Vec<Trace> = Vec::new();
    for r in rows {
        let (k, p) = (replicate(&r), sample(&r));
        match out.iter_mut().find(|t| t.replicate == k) {
            Some(t) => t.points.push(p),
            None => out.push(Trace {
                replicate: k,
                points: vec![p],
            }),
        }
    }
    out.sort_by_key(|t| t.replicate);
    out
}

/// The replicates' values of one measure of their traces, as a point at `x`.
pub fn point(traces: &[Trace], x: f64, measure: fn(&Trace) -> f64) -> Point {
    Point {
        x,
        values: traces.iter().map(measure).collect(),
    }
}

/// The mean trace of a point's replicates with its standard error at each sample
/// (every replicate has the same schedule): (t, mean) and the errors.
pub fn mean_trace(traces: &[Trace]) -> Vec<Point> {
    let Some(first) = traces.first() else {
        return Vec::new();
    };
    first
        .points
        .iter()
        .enumerate()
        .map(|(k, &(t, _))| Point {
            x: t,
            values: traces.iter().filter_map(|tr| tr.points.get(k).map(|p| p.1)).collect(),
        })
        .collect()
}

/// A point's mean trace as a plotted curve, with standard-error bars on every tenth
/// sample (so that several curves stay readable).
pub fn mean_series(label: String, traces: &[Trace]) -> Series {
    let mean = mean_trace(traces);
    Series {
        label,
        points: mean.iter().map(|p| (p.x, p.mean())).collect(),
        errors: mean
            .iter()
            .enumerate()
            .map(|(k, p)| if k % 10 == 5 { p.se() } else { f64::NAN })
            .collect(),
        ..Series::default()
    }
}

/// A curve drawn as its points' means with standard-error bars.
pub fn mean_and_error(label: String, points: Vec<Point>) -> Series {
    Series {
        label,
        points: points.iter().map(|p| (p.x, p.mean())).collect(),
        errors: points.iter().map(Point::se).collect(),
        ..Series::default()
    }
}
