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

/// The end-of-run value of a sampled quantity over the samples in the final `fraction`
/// of the run (t ≥ (1 − fraction) t_end): their mean, and as its noise the standard
/// deviation of the samples about a straight-line fit in t, so that a drift still under
/// way does not count as noise.
pub fn final_window(samples: &[Sample], fraction: f64, value: impl Fn(&Sample) -> f64) -> Noisy {
    let t_end = samples.last().map_or(0.0, |s| s.t);
    let from = (1.0 - fraction) * t_end;
    let (t, v): (Vec<f64>, Vec<f64>) = samples.iter().filter(|s| s.t >= from).map(|s| (s.t, value(s))).unzip();
    Noisy {
        value: mean(&v),
        sigma: detrended_std(&t, &v),
    }
}

/// Standard deviation of `v` about its least-squares line in `t` (0 for fewer than
/// three points).
pub fn detrended_std(t: &[f64], v: &[f64]) -> f64 {
    if v.len() < 3 {
        return 0.0;
    }
    let (mt, mv) = (mean(t), mean(v));
    let stt: f64 = t.iter().map(|x| (x - mt).powi(2)).sum();
    let stv: f64 = t.iter().zip(v).map(|(x, y)| (x - mt) * (y - mv)).sum();
    let slope = if stt > 0.0 { stv / stt } else { 0.0 };
    let residuals: Vec<f64> = t.iter().zip(v).map(|(x, y)| y - mv - slope * (x - mt)).collect();
    (residuals.iter().map(|r| r * r).sum::<f64>() / residuals.len() as f64).sqrt()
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pure_trend_has_no_noise_and_noise_about_it_is_measured() {
        let t: Vec<f64> = (0..10).map(f64::from).collect();
        let line: Vec<f64> = t.iter().map(|x| 0.5 + 0.01 * x).collect();
        assert!(detrended_std(&t, &line) < 1e-15);
        let zigzag: Vec<f64> = line
            .iter()
            .enumerate()
            .map(|(i, y)| y + if i % 2 == 0 { 0.1 } else { -0.1 })
            .collect();
        let s = detrended_std(&t, &zigzag);
        assert!((s - 0.1).abs() < 0.01, "{s}");
    }
}
