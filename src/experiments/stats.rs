//! Small statistics shared by the figure modules' claim rules.

use crate::run::Sample;

pub fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Population standard deviation (0 for fewer than two values).
pub fn std(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return 0.0;
    }
    let m = mean(v);
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
}

/// A value with its noise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noisy {
    pub value: f64,
    pub sigma: f64,
}

/// The end-of-run value of a sampled quantity: mean and standard deviation over the
/// samples in the final `fraction` of the run (t ≥ (1 − fraction) t_end).
pub fn final_window(samples: &[Sample], fraction: f64, value: impl Fn(&Sample) -> f64) -> Noisy {
    let t_end = samples.last().map_or(0.0, |s| s.t);
    let from = (1.0 - fraction) * t_end;
    let v: Vec<f64> = samples.iter().filter(|s| s.t >= from).map(value).collect();
    Noisy {
        value: mean(&v),
        sigma: std(&v),
    }
}

/// Combines repeats of one point: the mean of their values, with noise
/// σ² = mean(σ_i²) + var(values)/n (within-run fluctuation plus seed-to-seed spread of
/// the mean).
pub fn combine(points: &[Noisy]) -> Noisy {
    let values: Vec<f64> = points.iter().map(|p| p.value).collect();
    let within = mean(&points.iter().map(|p| p.sigma * p.sigma).collect::<Vec<_>>());
    let between = std(&values).powi(2) / points.len() as f64;
    Noisy {
        value: mean(&values),
        sigma: (within + between).sqrt(),
    }
}

/// The noise of a difference of two noisy values: sqrt(σ_a² + σ_b²).
pub fn diff_sigma(a: Noisy, b: Noisy) -> f64 {
    a.sigma.hypot(b.sigma)
}
