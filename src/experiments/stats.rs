//! The statistics every claim is judged with. A curve is a list of [`Point`]s, each with
//! the values of its independent replicates (distinct seeds, distinct starting tissues);
//! a point's value is the mean of its replicates and its uncertainty the standard error
//! over them. Within-run scatter is never an error bar here.
//!
//! The rules (all at 95 % confidence; one-sided tests at 2.5 %):
//! - [`rising`]: the whole-curve trend (least-squares slope of the replicate values
//!   against the points' rank, with a Welch–Satterthwaite t interval) lies above zero,
//!   and no step from one point to the next is significantly reversed (one-sided Welch
//!   t tests, Holm-corrected over the curve's steps).
//! - [`non_decreasing`] ("better (or equal)"): fails only on evidence of a decrease (the
//!   trend's interval below zero, or a significantly reversed step); holds when no step
//!   is reversed and the trend's interval excludes a decline of δ per step, the smallest
//!   that would matter (the caller fixes δ and says why); undecided otherwise, since then
//!   the data could not have seen a decline that matters.
//! - [`interior_maximum`]: some interior point stands significantly above both ends
//!   (Bonferroni-corrected over the interior points it could have been); fails only when
//!   an end stands significantly above every interior point (the curve peaks at an end);
//!   undecided otherwise.
//! - [`within`]: a point's 95 % interval lies inside target ± tolerance.
//! - [`at_least`], [`at_most`]: a point's 95 % interval lies above (below) a threshold.
//!
//! Each rule first checks that every point has at least [`MIN_REPLICATES`] replicates and
//! otherwise answers [`Outcome::Undecided`], saying so, rather than guessing.

/// Fewer replicates than this give no usable estimate of the seed-to-seed spread.
pub const MIN_REPLICATES: usize = 3;
/// Confidence of every interval.
pub const CONFIDENCE: f64 = 0.95;
/// Level of every one-sided test, (1 − CONFIDENCE) / 2.
const ONE_SIDED: f64 = (1.0 - CONFIDENCE) / 2.0;

pub fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Sample standard deviation (n − 1 in the denominator; 0 for fewer than two values).
pub fn sample_std(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return 0.0;
    }
    let m = mean(v);
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
}

/// A value with its within-run scatter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noisy {
    pub value: f64,
    pub sigma: f64,
}

/// The end-of-run value of a sampled quantity `v(t)` over the samples in the final
/// `fraction` of the run (t ≥ (1 − fraction) t_end): their mean, and as `sigma` the
/// standard deviation of the samples about a straight-line fit in t (within-run scatter,
/// for reporting only: successive samples are correlated).
pub fn final_window(t: &[f64], v: &[f64], fraction: f64) -> Noisy {
    let t_end = t.last().copied().unwrap_or(0.0);
    let from = (1.0 - fraction) * t_end;
    let (t, v): (Vec<f64>, Vec<f64>) = t
        .iter()
        .zip(v)
        .filter(|(t, _)| **t >= from)
        .map(|(t, v)| (*t, *v))
        .unzip();
    Noisy {
        value: mean(&v),
        sigma: detrended_std(&t, &v),
    }
}

/// The slope of the least-squares line of `v` against `t` (None when `t` has no spread).
pub fn least_squares_slope(t: &[f64], v: &[f64]) -> Option<f64> {
    let (mt, mv) = (mean(t), mean(v));
    let stt: f64 = t.iter().map(|x| (x - mt).powi(2)).sum();
    let stv: f64 = t.iter().zip(v).map(|(x, y)| (x - mt) * (y - mv)).sum();
    (stt > 0.0).then(|| stv / stt)
}

/// Standard deviation of `v` about its least-squares line in `t` (0 for fewer than
/// three points).
pub fn detrended_std(t: &[f64], v: &[f64]) -> f64 {
    if v.len() < 3 {
        return 0.0;
    }
    let (mt, mv) = (mean(t), mean(v));
    let slope = least_squares_slope(t, v).unwrap_or(0.0);
    let residuals: Vec<f64> = t.iter().zip(v).map(|(x, y)| y - mv - slope * (x - mt)).collect();
    (residuals.iter().map(|r| r * r).sum::<f64>() / residuals.len() as f64).sqrt()
}

/// One point of a curve: its abscissa and the values of its independent replicates.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub x: f64,
    pub values: Vec<f64>,
}

impl Point {
    pub fn n(&self) -> usize {
        self.values.len()
    }
    pub fn mean(&self) -> f64 {
        mean(&self.values)
    }
    /// Standard error of the mean over the replicates.
    pub fn se(&self) -> f64 {
        sample_std(&self.values) / (self.n() as f64).sqrt()
    }
    /// The 95 % interval of the mean (Student t, n − 1 degrees of freedom).
    pub fn interval(&self) -> (f64, f64) {
        let half = t_quantile(1.0 - ONE_SIDED, self.n().saturating_sub(1) as f64) * self.se();
        (self.mean() - half, self.mean() + half)
    }
    /// "0.712 ± 0.008 (n = 5)": mean ± standard error.
    pub fn describe(&self) -> String {
        // "-0.000" is a rounding residue of zero.
        let m = if self.mean().abs() < 5e-4 { 0.0 } else { self.mean() };
        if self.n() > 1 && self.se() <= 1e-12 {
            // Frozen runs (no T1s) give equal replicates, up to rounding: no spread.
            return format!("{m:.3} in all {} replicates", self.n());
        }
        format!("{m:.3} ± {:.3} (n = {})", self.se(), self.n())
    }
}

/// A linear combination Σ c_k · mean_k of independent point means, with its standard
/// error and Welch–Satterthwaite degrees of freedom.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contrast {
    pub estimate: f64,
    pub se: f64,
    pub df: f64,
}

impl Contrast {
    pub fn of(points: &[&Point], coefficients: &[f64]) -> Contrast {
        let terms: Vec<(f64, f64)> = points
            .iter()
            .zip(coefficients)
            .map(|(p, c)| (c * c * p.se().powi(2), p.n().saturating_sub(1) as f64))
            .collect();
        let too_few = terms.iter().any(|t| t.1 < 1.0);
        let var: f64 = terms.iter().map(|t| t.0).sum();
        let denominator: f64 = terms.iter().map(|(v, df)| v * v / df).sum();
        Contrast {
            estimate: points.iter().zip(coefficients).map(|(p, c)| c * p.mean()).sum(),
            se: var.sqrt(),
            df: if too_few {
                // A point of one replicate has no spread to estimate.
                f64::NAN
            } else if denominator > 0.0 {
                var * var / denominator
            } else {
                // No spread at all (every replicate equal): the estimate is exact.
                f64::INFINITY
            },
        }
    }

    /// b − a.
    pub fn difference(a: &Point, b: &Point) -> Contrast {
        Contrast::of(&[a, b], &[-1.0, 1.0])
    }

    /// The 95 % interval.
    pub fn interval(&self) -> (f64, f64) {
        let half = t_quantile(1.0 - ONE_SIDED, self.df) * self.se;
        (self.estimate - half, self.estimate + half)
    }

    /// P(estimate this low or lower | true value 0): the one-sided p of "it is negative".
    pub fn p_below_zero(&self) -> f64 {
        if self.se == 0.0 {
            return if self.estimate < 0.0 { 0.0 } else { 1.0 };
        }
        t_cdf(self.estimate / self.se, self.df)
    }
}

/// What a rule concluded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    Holds,
    Fails,
    /// The data cannot decide (too few replicates, or too much spread to tell); a claim
    /// reports this as UNDECIDED, never as PASS.
    Undecided,
}

/// A rule's outcome with the numbers behind it, in one line.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    pub outcome: Outcome,
    pub numbers: String,
}

impl Finding {
    fn new(holds: bool, numbers: String) -> Finding {
        Finding {
            outcome: if holds { Outcome::Holds } else { Outcome::Fails },
            numbers,
        }
    }
    fn three_way(holds: bool, fails: bool, numbers: String) -> Finding {
        let outcome = match (holds, fails) {
            (true, _) => Outcome::Holds,
            (false, true) => Outcome::Fails,
            (false, false) => Outcome::Undecided,
        };
        Finding { outcome, numbers }
    }
    pub fn holds(&self) -> bool {
        self.outcome == Outcome::Holds
    }
}

/// Undecided when some point has too few replicates (or the curve too few points).
fn too_few(points: &[&Point], min_points: usize) -> Option<Finding> {
    if points.len() < min_points {
        return Some(Finding {
            outcome: Outcome::Undecided,
            numbers: format!(
                "undecided: {} point(s), the rule needs at least {min_points}",
                points.len()
            ),
        });
    }
    if let Some(p) = points.iter().find(|p| p.values.iter().any(|v| !v.is_finite())) {
        return Some(Finding {
            outcome: Outcome::Undecided,
            numbers: format!("undecided: a non-finite value at {}", p.x),
        });
    }
    let short: Vec<String> = points
        .iter()
        .filter(|p| p.n() < MIN_REPLICATES)
        .map(|p| format!("n = {} at {}", p.n(), p.x))
        .collect();
    (!short.is_empty()).then(|| Finding {
        outcome: Outcome::Undecided,
        numbers: format!(
            "undecided: too few replicates ({}); need at least {MIN_REPLICATES} per point",
            short.join(", ")
        ),
    })
}

/// The whole-curve trend: the least-squares slope of every replicate value against its
/// point's rank (0, 1, …, so that the grid's spacing does not weigh the points), i.e.
/// the average change per step of the curve, as a contrast of the point means.
pub fn trend(curve: &[Point]) -> Contrast {
    let n: Vec<f64> = curve.iter().map(|p| p.n() as f64).collect();
    let total: f64 = n.iter().sum();
    let mean_rank = n.iter().enumerate().map(|(k, w)| k as f64 * w).sum::<f64>() / total;
    let sxx: f64 = n
        .iter()
        .enumerate()
        .map(|(k, w)| w * (k as f64 - mean_rank).powi(2))
        .sum();
    let c: Vec<f64> = n
        .iter()
        .enumerate()
        .map(|(k, w)| w * (k as f64 - mean_rank) / sxx)
        .collect();
    Contrast::of(&curve.iter().collect::<Vec<_>>(), &c)
}

/// A pair of points whose order goes against the claimed direction.
#[derive(Debug, Clone, PartialEq)]
pub struct Reversal {
    /// The earlier point (in the claimed direction) and the later one.
    pub from: usize,
    pub to: usize,
    /// later − earlier, signed so that a reversal is negative.
    pub change: Contrast,
    /// One-sided p of "the later point is lower".
    pub p: f64,
}

/// Every step of the curve (each point to the next) with its change (negative =
/// reversed against a rising claim), most reversed first. A fall spread over several
/// steps shows in the trend; a fall at one step shows here.
pub fn steps(curve: &[Point]) -> Vec<Reversal> {
    let mut all: Vec<Reversal> = (1..curve.len())
        .map(|j| {
            let d = Contrast::difference(&curve[j - 1], &curve[j]);
            Reversal {
                from: j - 1,
                to: j,
                change: d,
                p: d.p_below_zero(),
            }
        })
        .collect();
    all.sort_by(|a, b| a.p.total_cmp(&b.p));
    all
}

/// The reversals significant at familywise level 2.5 % (one-sided), by Holm's step-down
/// procedure over all the steps. `steps` must be sorted by p (as [`steps`] gives).
pub fn significant_reversals(steps: &[Reversal]) -> Vec<&Reversal> {
    let m = steps.len();
    steps
        .iter()
        .enumerate()
        .take_while(|(rank, r)| r.p <= ONE_SIDED / (m - rank) as f64)
        .map(|(_, r)| r)
        .collect()
}

/// "The curve rises over its whole length and never significantly falls back": the
/// trend's 95 % interval lies above zero, and no step from a point to the next falls
/// significantly (Holm over the steps). A flat curve is not monotone. (A claim that a
/// curve falls is this rule on the negated values.)
pub fn rising(curve: &[Point], x_name: &str) -> Finding {
    let refs: Vec<&Point> = curve.iter().collect();
    if let Some(f) = too_few(&refs, 3) {
        return f;
    }
    let t = trend(curve);
    let (lo, hi) = t.interval();
    let rises = lo > 0.0;
    let steps = steps(curve);
    let reversed = significant_reversals(&steps);
    let trend_text = format!("trend {:+.4} per step [{lo:+.4}, {hi:+.4}]", t.estimate);
    let pair_text = steps_text(curve, &steps, &reversed, x_name);
    Finding::new(rises && reversed.is_empty(), format!("{trend_text}; {pair_text}"))
}

/// The steps' verdict in words: the weakest step when none is significantly reversed
/// (with Holm's threshold), else how many are and the worst.
fn steps_text(curve: &[Point], steps: &[Reversal], reversed: &[&Reversal], x_name: &str) -> String {
    let describe = |r: &Reversal| {
        format!(
            "{} ({x_name} = {}) → {} ({x_name} = {}), one-sided p = {:.3}",
            curve[r.from].describe(),
            curve[r.from].x,
            curve[r.to].describe(),
            curve[r.to].x,
            r.p
        )
    };
    if reversed.is_empty() {
        format!(
            "no significant reversal (weakest step: {}; Holm threshold {:.4})",
            describe(&steps[0]),
            ONE_SIDED / steps.len() as f64
        )
    } else {
        format!(
            "{} significant reversal(s), worst {}",
            reversed.len(),
            describe(reversed[0])
        )
    }
}

/// "The curve does not fall" (the paper's "better (or equal)"): a FAIL needs evidence of
/// a decrease — the trend's 95 % interval lies below zero, or some step to the next point
/// falls significantly (Holm over the steps, as in [`rising`]); a PASS needs the power to
/// have seen one — no step significantly reversed and the trend's interval above
/// −`delta`, the smallest decline per step that would matter; anything else is
/// undecided. A flat curve with a tight interval passes; a flat curve with a wide one is
/// undecided.
pub fn non_decreasing(curve: &[Point], delta: f64, x_name: &str) -> Finding {
    let refs: Vec<&Point> = curve.iter().collect();
    if let Some(f) = too_few(&refs, 3) {
        return f;
    }
    let t = trend(curve);
    let (lo, hi) = t.interval();
    let steps = steps(curve);
    let reversed = significant_reversals(&steps);
    let pair_text = steps_text(curve, &steps, &reversed, x_name);
    let decrease = hi < 0.0 || !reversed.is_empty();
    let excluded = lo > -delta && reversed.is_empty();
    let verdict_text = if decrease {
        "a decrease is shown"
    } else if excluded {
        "a decline of δ per step is excluded"
    } else {
        "undecided: no decrease shown, but a decline of δ per step is not excluded"
    };
    Finding::three_way(
        excluded,
        decrease,
        format!(
            "{verdict_text}: trend {:+.4} per step [{lo:+.4}, {hi:+.4}] vs δ = {delta}; {pair_text}",
            t.estimate
        ),
    )
}

/// "The curve stays about level": the change over its whole length that its trend
/// gives (the trend per step times the steps, first point to last) has its 95 %
/// interval inside ±tolerance. (Too few replicates to pin the trend down fails it too:
/// "the same" must be shown, not merely not refuted.)
pub fn level(curve: &[Point], tolerance: f64, x_name: &str) -> Finding {
    let refs: Vec<&Point> = curve.iter().collect();
    if let Some(f) = too_few(&refs, 3) {
        return f;
    }
    let steps = (curve.len() - 1) as f64;
    let t = trend(curve);
    let (lo, hi) = t.interval();
    let (lo, hi) = (lo * steps, hi * steps);
    let means: Vec<String> = curve
        .iter()
        .map(|p| format!("{} at {x_name} = {}", p.describe(), p.x))
        .collect();
    Finding::new(
        lo >= -tolerance && hi <= tolerance,
        format!(
            "change over the curve by its trend {:+.4} [{lo:+.4}, {hi:+.4}] vs within ±{tolerance}; {}",
            t.estimate * steps,
            means.join("; ")
        ),
    )
}

/// "The curve has an interior maximum": some interior point stands above both ends, each
/// difference's one-sided test at 2.5 % / (number of interior points) (Bonferroni over
/// which interior point it is). Reports the interior point that comes closest to (or
/// best) passing: the largest of the smaller of its two lower bounds. It fails only on
/// evidence against a peak: the higher end stands above every interior point, each
/// one-sided test at 2.5 % / 2 (Bonferroni over which end), i.e. the curve's maximum is
/// at an end; otherwise it is undecided.
pub fn interior_maximum(curve: &[Point], x_name: &str) -> Finding {
    let refs: Vec<&Point> = curve.iter().collect();
    if let Some(f) = too_few(&refs, 3) {
        return f;
    }
    let (first, last) = (&curve[0], &curve[curve.len() - 1]);
    let interior = &curve[1..curve.len() - 1];
    let level = ONE_SIDED / interior.len() as f64;
    // Lower one-sided bound of (peak − end) at the corrected level.
    let lower = |peak: &Point, end: &Point| {
        let d = Contrast::difference(end, peak);
        (d, d.estimate - t_quantile(1.0 - level, d.df) * d.se)
    };
    // The interior point whose worse margin over the two ends is largest: the one that
    // decides the verdict.
    let margin = |p: &Point| lower(p, first).1.min(lower(p, last).1);
    let best = interior
        .iter()
        .max_by(|a, b| margin(a).total_cmp(&margin(b)))
        .expect("at least one interior point");
    let significant = margin(best) > 0.0;
    let top = curve
        .iter()
        .max_by(|a, b| a.mean().total_cmp(&b.mean()))
        .expect("points");
    let (d_first, lo_first) = lower(best, first);
    let (d_last, lo_last) = lower(best, last);
    // Evidence against a peak: the higher end above every interior point.
    let end = if first.mean() >= last.mean() { first } else { last };
    let end_level = ONE_SIDED / 2.0;
    let end_margin = interior
        .iter()
        .map(|p| {
            let d = Contrast::difference(p, end);
            d.estimate - t_quantile(1.0 - end_level, d.df) * d.se
        })
        .fold(f64::INFINITY, f64::min);
    let at_an_end = end_margin > 0.0;
    let conclusion = if significant {
        "an interior maximum"
    } else if at_an_end {
        "the maximum is at an end"
    } else {
        "undecided: no interior point significantly above both ends, no end significantly above every interior point"
    };
    Finding::three_way(
        significant,
        at_an_end,
        format!(
            "{conclusion} (the end {x_name} = {} above every interior point by lower bound {end_margin:+.3}); highest mean at {x_name} = {} ({}); best interior point {} at {x_name} = {}: above {x_name} = {} ({}) by {:+.3} (lower bound {:+.3}), above {x_name} = {} ({}) by {:+.3} (lower bound {:+.3})",
            end.x,
            top.x,
            if std::ptr::eq(top, first) || std::ptr::eq(top, last) { "an end" } else { "interior" },
            best.describe(),
            best.x,
            first.x,
            first.describe(),
            d_first.estimate,
            lo_first,
            last.x,
            last.describe(),
            d_last.estimate,
            lo_last
        ),
    )
}

/// "≈ target": the point's 95 % interval lies inside target ± tolerance.
pub fn within(point: &Point, target: f64, tolerance: f64) -> Finding {
    if let Some(f) = too_few(&[point], 1) {
        return f;
    }
    let (lo, hi) = point.interval();
    Finding::new(
        lo >= target - tolerance && hi <= target + tolerance,
        format!(
            "{}, 95 % interval [{lo:.3}, {hi:.3}] vs {target} ± {tolerance}",
            point.describe()
        ),
    )
}

/// "≈ target all along the curve": every point's 95 % interval lies inside target ±
/// tolerance (each must hold, so no correction for their number is needed). Reports
/// the point whose interval reaches farthest from the target.
pub fn all_within(curve: &[Point], target: f64, tolerance: f64, x_name: &str) -> Finding {
    let refs: Vec<&Point> = curve.iter().collect();
    if let Some(f) = too_few(&refs, 1) {
        return f;
    }
    let reach = |p: &Point| {
        let (lo, hi) = p.interval();
        (target - lo).max(hi - target)
    };
    let worst = curve
        .iter()
        .max_by(|a, b| reach(a).total_cmp(&reach(b)))
        .expect("at least one point");
    let (lo, hi) = worst.interval();
    Finding::new(
        reach(worst) <= tolerance,
        format!(
            "farthest at {x_name} = {}: {}, 95 % interval [{lo:.3}, {hi:.3}] vs {target} ± {tolerance} ({} points)",
            worst.x,
            worst.describe(),
            curve.len()
        ),
    )
}

/// "≥ threshold": the point's 95 % interval lies above the threshold.
pub fn at_least(point: &Point, threshold: f64) -> Finding {
    if let Some(f) = too_few(&[point], 1) {
        return f;
    }
    let (lo, hi) = point.interval();
    Finding::new(
        lo >= threshold,
        format!(
            "{}, 95 % interval [{lo:.3}, {hi:.3}] vs ≥ {threshold}",
            point.describe()
        ),
    )
}

/// "Some point ≥ threshold": the one-sided lower bound of at least one point's mean, at
/// level 2.5 % / (number of points) (Bonferroni over which point it is), lies above
/// the threshold. Reports the point with the largest such bound.
pub fn some_at_least(curve: &[Point], threshold: f64, x_name: &str) -> Finding {
    let named: Vec<(String, &Point)> = curve.iter().map(|p| (format!("{x_name} = {}", p.x), p)).collect();
    some_named_at_least(&named, threshold)
}

/// [`some_at_least`] over points named by the caller (e.g. the points of two cuts
/// through a grid, which share no abscissa).
pub fn some_named_at_least(points: &[(String, &Point)], threshold: f64) -> Finding {
    let refs: Vec<&Point> = points.iter().map(|(_, p)| *p).collect();
    if let Some(f) = too_few(&refs, 1) {
        return f;
    }
    let level = ONE_SIDED / points.len() as f64;
    let lower = |p: &Point| p.mean() - t_quantile(1.0 - level, (p.n() - 1) as f64) * p.se();
    let (name, best) = points
        .iter()
        .max_by(|a, b| lower(a.1).total_cmp(&lower(b.1)))
        .expect("at least one point");
    Finding::new(
        lower(best) >= threshold,
        format!(
            "best at {name}: {}, lower bound {:.3} (Bonferroni over {} points) vs ≥ {threshold}",
            best.describe(),
            lower(best),
            points.len()
        ),
    )
}

/// "≤ threshold": the point's 95 % interval lies below the threshold.
pub fn at_most(point: &Point, threshold: f64) -> Finding {
    if let Some(f) = too_few(&[point], 1) {
        return f;
    }
    let (lo, hi) = point.interval();
    Finding::new(
        hi <= threshold,
        format!(
            "{}, 95 % interval [{lo:.3}, {hi:.3}] vs ≤ {threshold}",
            point.describe()
        ),
    )
}

/// "b − a > threshold" for two independent points: the 95 % interval of the difference
/// of their means (Welch) lies above the threshold.
pub fn exceeds(a: &Point, b: &Point, threshold: f64, what: &str) -> Finding {
    if let Some(f) = too_few(&[a, b], 2) {
        return f;
    }
    let c = Contrast::difference(a, b);
    let (lo, hi) = c.interval();
    Finding::new(
        lo > threshold,
        format!(
            "{what} = {:.3} ± {:.3}, 95 % interval [{lo:.3}, {hi:.3}] vs > {threshold}",
            c.estimate, c.se
        ),
    )
}

/// "b ≈ a at every x" for pairs of independent points (a curve `b` against a reference
/// curve `a` at the same x): PASS when every difference's 95 % interval (Welch) lies
/// within ± tolerance (an equivalence test per point; each must hold, so no correction
/// for their number); FAIL when some difference lies beyond ± tolerance, one-sided at
/// 2.5 % with Bonferroni over the points; UNDECIDED otherwise. Reports the point whose
/// interval reaches farthest from zero.
pub fn similar(pairs: &[(&Point, &Point)], tolerance: f64, x_name: &str) -> Finding {
    let all: Vec<&Point> = pairs.iter().flat_map(|(a, b)| [*a, *b]).collect();
    if let Some(f) = too_few(&all, 2) {
        return f;
    }
    let m = pairs.len() as f64;
    let diffs: Vec<(f64, Contrast)> = pairs.iter().map(|(a, b)| (b.x, Contrast::difference(a, b))).collect();
    let reach = |c: &Contrast| {
        let (lo, hi) = c.interval();
        lo.abs().max(hi.abs())
    };
    let (x, worst) = diffs
        .iter()
        .max_by(|p, q| reach(&p.1).total_cmp(&reach(&q.1)))
        .expect("at least one pair");
    let (lo, hi) = worst.interval();
    // Beyond the tolerance: the one-sided bound at 2.5 % / m excludes it.
    let beyond = |c: &Contrast| {
        let half = t_quantile(1.0 - ONE_SIDED / m, c.df) * c.se;
        c.estimate - half > tolerance || c.estimate + half < -tolerance
    };
    let shown: Vec<String> = diffs
        .iter()
        .filter(|(_, c)| beyond(c))
        .map(|(x, _)| format!("{x}"))
        .collect();
    Finding::three_way(
        diffs.iter().all(|(_, c)| reach(c) <= tolerance),
        !shown.is_empty(),
        format!(
            "{}farthest at {x_name} = {x}: {:+.3} ± {:.3}, 95 % interval [{lo:+.3}, {hi:+.3}] vs ± {tolerance} ({} \
             points){}",
            if shown.is_empty() {
                ""
            } else {
                "a difference beyond the tolerance is shown; "
            },
            worst.estimate,
            worst.se,
            pairs.len(),
            if shown.is_empty() {
                String::new()
            } else {
                format!(
                    "; beyond ± {tolerance} at {x_name} = {} (Bonferroni over {} points)",
                    shown.join(", "),
                    pairs.len()
                )
            }
        ),
    )
}

/// ln C(n, k), exactly summed (n is a count of runs: small).
fn ln_choose(n: u64, k: u64) -> f64 {
    (0..k).map(|i| ((n - i) as f64).ln() - ((i + 1) as f64).ln()).sum()
}

/// Fisher's exact test, one-sided: of two groups of runs with `hits_a` of `n_a` and
/// `hits_b` of `n_b` showing something, the probability, with the hits placed at random
/// among all the runs, that group a gets `hits_a` or more.
pub fn fisher_at_least(hits_a: u64, n_a: u64, hits_b: u64, n_b: u64) -> f64 {
    let (n, k) = (n_a + n_b, hits_a + hits_b);
    let total = ln_choose(n, n_a);
    (hits_a..=k.min(n_a))
        .filter(|&x| k - x <= n_b)
        .map(|x| (ln_choose(k, x) + ln_choose(n - k, n_a - x) - total).exp())
        .sum::<f64>()
        .min(1.0)
}

/// "Group a shows it more often than group b" on counts of runs: PASS when Fisher's
/// one-sided test says so at 2.5 %, FAIL when it says the reverse at 2.5 %, undecided
/// otherwise.
pub fn more_often(hits_a: u64, n_a: u64, hits_b: u64, n_b: u64, a: &str, b: &str) -> Finding {
    if n_a == 0 || n_b == 0 {
        return Finding {
            outcome: Outcome::Undecided,
            numbers: format!("undecided: no runs ({a}: {n_a}, {b}: {n_b})"),
        };
    }
    let (more, less) = (
        fisher_at_least(hits_a, n_a, hits_b, n_b),
        fisher_at_least(hits_b, n_b, hits_a, n_a),
    );
    let conclusion = if more <= ONE_SIDED {
        "more often"
    } else if less <= ONE_SIDED {
        "less often"
    } else {
        "undecided: neither more nor less often at 2.5 %"
    };
    Finding::three_way(
        more <= ONE_SIDED,
        less <= ONE_SIDED,
        format!(
            "{conclusion}: {a} {hits_a} of {n_a} runs, {b} {hits_b} of {n_b}; Fisher one-sided p = {more:.3} (more), {less:.3} (less)"
        ),
    )
}

/// How one set of points keeps another's order: over the points both have (by key),
/// each pair ordered significantly in the reference (the 95 % Welch interval of the
/// difference excluding 0) is *reversed* here if significantly ordered the other way,
/// *unresolved* if not significantly ordered; with Kendall's τ of the two sets' means.
#[derive(Debug, Clone, PartialEq)]
pub struct Ranking<K> {
    pub common: usize,
    pub ordered: usize,
    pub reversed: usize,
    pub unresolved: usize,
    pub tau: f64,
    /// The reversed pairs, each as (higher, lower) in the reference.
    pub reversed_pairs: Vec<(K, K)>,
}

/// [`Ranking`] of `here` against `reference`.
pub fn ranking<K: PartialEq + Clone>(reference: &[(K, Point)], here: &[(K, Point)]) -> Ranking<K> {
    let common: Vec<(&K, &Point, &Point)> = reference
        .iter()
        .filter_map(|(k, a)| here.iter().find(|(q, _)| q == k).map(|(_, b)| (k, a, b)))
        .collect();
    let sign = |a: &Point, b: &Point| {
        let (lo, hi) = Contrast::difference(a, b).interval();
        (lo > 0.0) as i32 - (hi < 0.0) as i32
    };
    let (mut ordered, mut unresolved, mut reversed_pairs) = (0, 0, Vec::new());
    for i in 0..common.len() {
        for j in i + 1..common.len() {
            let (r, h) = (sign(common[i].1, common[j].1), sign(common[i].2, common[j].2));
            ordered += (r != 0) as usize;
            unresolved += (r != 0 && h == 0) as usize;
            if r != 0 && h == -r {
                // The difference is the second's less the first's: r > 0 has j higher.
                let (hi, lo) = if r > 0 { (j, i) } else { (i, j) };
                reversed_pairs.push((common[hi].0.clone(), common[lo].0.clone()));
            }
        }
    }
    let (a, b): (Vec<f64>, Vec<f64>) = common.iter().map(|(_, a, b)| (a.mean(), b.mean())).unzip();
    Ranking {
        common: common.len(),
        ordered,
        reversed: reversed_pairs.len(),
        unresolved,
        tau: kendall_tau(&a, &b),
        reversed_pairs,
    }
}

/// Kendall's rank correlation τ-a of two equally long lists (1: same order, −1: reversed).
/// Ties count 0; NaN for fewer than two entries.
pub fn kendall_tau(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len();
    let sign = |x: f64| (x > 0.0) as i32 - (x < 0.0) as i32;
    let mut score = 0;
    for i in 0..n {
        for j in i + 1..n {
            score += sign(a[i] - a[j]) * sign(b[i] - b[j]);
        }
    }
    if n < 2 {
        return f64::NAN;
    }
    score as f64 / (n * (n - 1) / 2) as f64
}

// ---- Student's t distribution (statrs) ----

/// P(T ≤ t) for Student's t with `df` degrees of freedom (the normal for df = ∞); NaN
/// unless df > 0.
pub fn t_cdf(t: f64, df: f64) -> f64 {
    use statrs::distribution::{ContinuousCDF, Normal, StudentsT};
    if df.is_infinite() && df > 0.0 {
        return Normal::standard().cdf(t);
    }
    StudentsT::new(0.0, 1.0, df).map_or(f64::NAN, |d| d.cdf(t))
}

/// The p-quantile of Student's t with `df` degrees of freedom (the normal's for
/// df = ∞); NaN unless 0 < p < 1 and df ≥ 1 (every rule needs at least three
/// replicates, so df ≥ 2 there).
pub fn t_quantile(p: f64, df: f64) -> f64 {
    use statrs::distribution::{ContinuousCDF, Normal, StudentsT};
    if !(p > 0.0 && p < 1.0 && df >= 1.0) {
        return f64::NAN;
    }
    if df.is_infinite() {
        return Normal::standard().inverse_cdf(p);
    }
    StudentsT::new(0.0, 1.0, df).map_or(f64::NAN, |d| d.inverse_cdf(p))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn some_at_least_needs_one_point_clear_of_the_threshold_after_bonferroni() {
        let p = |x: f64, m: f64| Point {
            x,
            values: vec![m - 0.01, m, m + 0.01],
        };
        // se = 0.01/√3; t(1 − 0.025/2, 2) ≈ 6.2: a bound ≈ 0.036 below the mean.
        assert!(some_at_least(&[p(1.0, 0.0), p(2.0, 0.1)], 0.05, "x").holds());
        assert!(!some_at_least(&[p(1.0, 0.0), p(2.0, 0.08)], 0.05, "x").holds());
        // One point alone is tested at the plain 2.5 % (t(0.975, 2) ≈ 4.3: 0.025 below).
        assert!(some_at_least(&[p(2.0, 0.08)], 0.05, "x").holds());
        let f = some_at_least(&[p(1.0, 0.0), p(2.0, 0.1)], 0.05, "x");
        assert!(f.numbers.contains("best at x = 2"), "{}", f.numbers);
    }

    #[test]
    fn all_within_needs_every_interval_inside_and_names_the_farthest() {
        let p = |x: f64, m: f64| Point {
            x,
            values: vec![m - 0.01, m, m + 0.01],
        };
        // se = 0.01/√3; t(0.975, 2) ≈ 4.30: each interval is mean ± 0.0248.
        let flat = [p(0.0, 0.0), p(1.0, 0.02), p(2.0, -0.02)];
        assert!(all_within(&flat, 0.0, 0.05, "x").holds());
        let f = all_within(&[p(0.0, 0.0), p(1.0, 0.03), p(2.0, -0.02)], 0.0, 0.05, "x");
        assert!(!f.holds() && f.numbers.contains("farthest at x = 1"), "{}", f.numbers);
        assert!(!all_within(&[p(0.0, -0.03)], 0.0, 0.05, "x").holds());
        let few = Point {
            x: 0.0,
            values: vec![0.0, 0.0],
        };
        assert_eq!(all_within(&[few], 0.0, 0.05, "x").outcome, Outcome::Undecided);
    }

    #[test]
    fn similar_passes_close_curves_fails_a_shown_gap_and_corrects_for_the_points() {
        // Five replicates m − 2s … m + 2s: se = s/√2 each, a difference's se = s, df = 8,
        // t(0.975, 8) = 2.306, t(1 − 0.025/2, 8) ≈ 2.75, t(1 − 0.025/10, 8) ≈ 3.83.
        let p = |x: f64, m: f64, s: f64| Point {
            x,
            values: (-2..=2).map(|k| m + k as f64 * s).collect(),
        };
        let verdict = |pairs: &[(Point, Point)]| {
            let refs: Vec<(&Point, &Point)> = pairs.iter().map(|(a, b)| (a, b)).collect();
            similar(&refs, 0.05, "x")
        };
        let close = [
            (p(0.0, 0.7, 0.01), p(0.0, 0.7, 0.01)),
            (p(1.0, 0.7, 0.01), p(1.0, 0.72, 0.01)),
        ];
        let f = verdict(&close);
        assert_eq!(f.outcome, Outcome::Holds, "{}", f.numbers);
        assert!(f.numbers.contains("farthest at x = 1: +0.020"), "{}", f.numbers);
        // 0.04 ± 0.023: neither inside ± 0.05 nor shown beyond it.
        let near = [
            (p(0.0, 0.7, 0.01), p(0.0, 0.7, 0.01)),
            (p(1.0, 0.7, 0.01), p(1.0, 0.74, 0.01)),
        ];
        assert_eq!(verdict(&near).outcome, Outcome::Undecided);
        // A wide spread cannot show similarity, however close the means.
        assert_eq!(
            verdict(&[(p(0.0, 0.7, 0.05), p(0.0, 0.7, 0.05))]).outcome,
            Outcome::Undecided
        );
        // A gap of 0.12: shown beyond 0.05 even after the correction.
        let apart = [
            (p(0.0, 0.7, 0.01), p(0.0, 0.7, 0.01)),
            (p(1.0, 0.7, 0.01), p(1.0, 0.58, 0.01)),
        ];
        let f = verdict(&apart);
        assert_eq!(f.outcome, Outcome::Fails, "{}", f.numbers);
        assert!(f.numbers.contains("beyond ± 0.05 at x = 1"), "{}", f.numbers);
        // A gap of 0.08 alone is shown (0.08 − 0.023 > 0.05); among ten points it is not
        // (0.08 − 0.038 < 0.05).
        let gap = (p(0.0, 0.7, 0.01), p(0.0, 0.78, 0.01));
        assert_eq!(verdict(std::slice::from_ref(&gap)).outcome, Outcome::Fails);
        let mut ten: Vec<(Point, Point)> = (1..10)
            .map(|k| (p(k as f64, 0.7, 0.01), p(k as f64, 0.7, 0.01)))
            .collect();
        ten.push(gap);
        assert_eq!(verdict(&ten).outcome, Outcome::Undecided);
    }

    #[test]
    fn a_contrast_exceeds_a_threshold_only_when_its_interval_does() {
        let p = |values: &[f64]| Point {
            x: 0.0,
            values: values.to_vec(),
        };
        // Means 3 and 1, each with sd 0.1 over 4 replicates: difference 2, se ≈ 0.071.
        let (a, b) = (p(&[0.9, 1.0, 1.1, 1.0]), p(&[2.9, 3.0, 3.1, 3.0]));
        assert!((Contrast::difference(&a, &b).estimate - 2.0).abs() < 1e-12);
        assert!(exceeds(&a, &b, 1.5, "d").holds());
        assert!(!exceeds(&a, &b, 2.0, "d").holds());
        assert!(!exceeds(&b, &a, 0.0, "d").holds());
        let (few, infinite) = (p(&[1.0, 1.1]), p(&[f64::NEG_INFINITY, 1.0, 1.2]));
        assert_eq!(exceeds(&few, &b, 0.0, "d").outcome, Outcome::Undecided);
        assert_eq!(exceeds(&infinite, &b, 0.0, "d").outcome, Outcome::Undecided);
    }
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    #[test]
    fn a_ranking_counts_pairs_ordered_reversed_and_unresolved() {
        let p = |m: f64, spread: f64| Point {
            x: 0.0,
            values: vec![m - spread, m, m + spread],
        };
        // Reference: a < b < c, every pair clearly ordered; d only here.
        let reference = [("a", p(0.0, 0.1)), ("b", p(1.0, 0.1)), ("c", p(2.0, 0.1))];
        // Here: b and c swapped clearly; a so wide that neither of its pairs is resolved.
        let here = [
            ("d", p(9.0, 0.1)),
            ("a", p(0.0, 3.0)),
            ("b", p(2.0, 0.1)),
            ("c", p(1.0, 0.1)),
        ];
        let r = ranking(&reference, &here);
        assert_eq!((r.common, r.ordered, r.reversed, r.unresolved), (3, 3, 1, 2));
        assert_eq!(r.reversed_pairs, [("c", "b")]);
        // τ of (0, 1, 2) against (0, 2, 1): one discordant pair of three.
        assert!((r.tau - 1.0 / 3.0).abs() < 1e-12);
        let same = ranking(&reference, &reference);
        assert_eq!((same.reversed, same.unresolved, same.tau), (0, 0, 1.0));
    }

    #[test]
    fn t_quantiles_match_the_tables() {
        // Two-sided 95 % critical values, from any table of Student's t.
        for (df, value) in [
            (1.0, 12.706),
            (2.0, 4.303),
            (3.0, 3.182),
            (4.0, 2.776),
            (10.0, 2.228),
            (30.0, 2.042),
            (f64::INFINITY, 1.960),
        ] {
            let q = t_quantile(0.975, df);
            assert!((q - value).abs() < 1e-3, "df = {df}: {q} vs {value}");
        }
        assert!((t_quantile(0.995, 8.0) - 3.355).abs() < 1e-3);
        // Fractional df (Welch), against high-precision values.
        assert!((t_quantile(0.975, 2.5) - 3.5747).abs() < 1e-3);
        assert!((t_quantile(1.0 - 0.025 / 4.0, 2.0) - 8.8602).abs() < 1e-3);
        assert!(t_quantile(0.975, 0.5).is_nan() && t_quantile(0.975, f64::NAN).is_nan());
        assert!((t_cdf(0.0, 5.0) - 0.5).abs() < 1e-12);
        assert!((t_cdf(-2.015, 5.0) - 0.05).abs() < 1e-4);
    }

    /// A curve of `n` replicates per point: mean `f(k)` at point k, Gaussian noise `sd`.
    fn curve(means: &[f64], n: usize, sd: f64, seed: u64) -> Vec<Point> {
        let mut rng = Pcg64::seed_from_u64(seed);
        means
            .iter()
            .enumerate()
            .map(|(k, &m)| Point {
                x: k as f64 / 10.0,
                values: (0..n)
                    .map(|_| {
                        // Box–Muller.
                        let (u, v): (f64, f64) = (rng.random(), rng.random());
                        m + sd * (-2.0 * (1.0 - u).ln()).sqrt() * (std::f64::consts::TAU * v).cos()
                    })
                    .collect(),
            })
            .collect()
    }

    /// How often `rule` holds over 200 synthetic curves.
    fn holds_rate(rule: impl Fn(&[Point]) -> Finding, means: &[f64], n: usize, sd: f64) -> f64 {
        (0..200).filter(|&s| rule(&curve(means, n, sd, s)).holds()).count() as f64 / 200.0
    }

    fn rises(c: &[Point]) -> Finding {
        rising(c, "x")
    }

    #[test]
    fn a_flat_noisy_curve_is_not_called_monotone() {
        let rate = holds_rate(rises, &[0.6; 5], 5, 0.03);
        // A one-sided 2.5 % trend test: about 2.5 % false calls.
        assert!(
            rate < 0.06,
            "flat curve called rising in {:.0} % of cases",
            100.0 * rate
        );
    }

    #[test]
    fn a_clear_rise_is_monotone_and_a_clear_decline_or_a_reversal_is_not() {
        let rise = [0.5, 0.55, 0.6, 0.65, 0.7];
        assert!(holds_rate(rises, &rise, 5, 0.02) > 0.95);
        let decline = [0.7, 0.65, 0.6, 0.55, 0.5];
        assert_eq!(holds_rate(rises, &decline, 5, 0.02), 0.0);
        // A steady fall of 0.02 per step, neighbours within noise: the whole curve fails.
        let slow = [0.68, 0.66, 0.64, 0.62, 0.60];
        assert!(holds_rate(rises, &slow, 5, 0.01) < 0.01);
        // Rising overall, but the last point drops far below the one before it.
        let dip = [0.5, 0.6, 0.7, 0.8, 0.55];
        let c = curve(&dip, 5, 0.01, 1);
        let f = rises(&c);
        assert_eq!(f.outcome, Outcome::Fails);
        assert!(f.numbers.contains("significant reversal"), "{}", f.numbers);
        // A rise that saturates (flat tail within noise) is still monotone.
        let saturating = [0.5, 0.65, 0.7, 0.7, 0.7];
        assert!(holds_rate(rises, &saturating, 5, 0.02) > 0.9);
    }

    #[test]
    fn a_peaked_curve_has_an_interior_maximum_and_a_monotone_one_does_not() {
        let peak = |c: &[Point]| interior_maximum(c, "x");
        assert!(holds_rate(peak, &[0.5, 0.7, 0.8, 0.7, 0.55], 3, 0.03) > 0.95);
        assert!(holds_rate(peak, &[0.5, 0.55, 0.6, 0.65, 0.7], 5, 0.02) < 0.01);
        assert!(holds_rate(peak, &[0.6; 5], 5, 0.03) < 0.03);
        // A peak that rises above only one end is not an interior maximum.
        assert!(holds_rate(peak, &[0.5, 0.7, 0.75, 0.78, 0.8], 5, 0.02) < 0.03);
    }

    /// How often `rule` reaches `outcome` over 200 synthetic curves.
    fn outcome_rate(rule: impl Fn(&[Point]) -> Finding, outcome: Outcome, means: &[f64], n: usize, sd: f64) -> f64 {
        (0..200)
            .filter(|&s| rule(&curve(means, n, sd, s)).outcome == outcome)
            .count() as f64
            / 200.0
    }

    #[test]
    fn non_decreasing_passes_a_tight_flat_curve_leaves_a_wide_one_undecided_and_fails_a_decline() {
        let nd = |c: &[Point]| non_decreasing(c, 0.01, "x");
        // Flat, 5 replicates, spread 0.005: the trend's half-width (≈ 0.0015) is far
        // inside δ = 0.01, so a decline that matters is excluded.
        assert!(outcome_rate(nd, Outcome::Holds, &[0.6; 5], 5, 0.005) > 0.9);
        // Flat, spread 0.1: the trend's se is 0.1/√50 ≈ 0.014, its half-width ≈ 0.029
        // reaches past −δ unless the estimate happens to exceed +0.019 (≈ 9 % of curves),
        // and a decrease is shown in ≈ 5 % (trend and steps at 2.5 % each): undecided in
        // ≈ 85 % (± 2.5 % over 200 curves).
        assert!(outcome_rate(nd, Outcome::Undecided, &[0.6; 5], 5, 0.1) > 0.75);
        assert!(outcome_rate(nd, Outcome::Holds, &[0.6; 5], 5, 0.1) < 0.2);
        // A decline of 0.05 per step, spread 0.01: a decrease is shown.
        let decline = [0.8, 0.75, 0.7, 0.65, 0.6];
        assert!(outcome_rate(nd, Outcome::Fails, &decline, 5, 0.01) > 0.99);
        // A clear rise passes, as "rising" would.
        assert!(outcome_rate(nd, Outcome::Holds, &[0.5, 0.55, 0.6, 0.65, 0.7], 5, 0.02) > 0.95);
        // Rising overall, but one step falls far: a decrease is shown.
        let f = nd(&curve(&[0.5, 0.6, 0.7, 0.8, 0.55], 5, 0.01, 1));
        assert_eq!(f.outcome, Outcome::Fails);
        assert!(f.numbers.contains("significant reversal"), "{}", f.numbers);
        // A flat curve, whatever its spread, is seldom called a decrease: the trend's and
        // the steps' tests are at 2.5 % each, so ≈ 5 % (over 2000 curves, ± 0.5 %).
        let fails = (0..2000)
            .filter(|&s| nd(&curve(&[0.6; 5], 5, 0.03, s)).outcome == Outcome::Fails)
            .count();
        assert!(fails < 130, "{fails} of 2000 flat curves called a decrease");
    }

    #[test]
    fn interior_maximum_fails_only_when_the_maximum_is_at_an_end() {
        let peak = |c: &[Point]| interior_maximum(c, "x");
        // Rising to the last point: the end is above every interior point.
        assert!(outcome_rate(peak, Outcome::Fails, &[0.5, 0.55, 0.6, 0.65, 0.7], 5, 0.01) > 0.95);
        // Flat and noisy: neither a peak nor an end above the rest.
        assert!(outcome_rate(peak, Outcome::Undecided, &[0.6; 5], 5, 0.03) > 0.9);
        // A plateau at the top (the last two points equal): not an interior maximum,
        // but not evidence against one either.
        assert!(outcome_rate(peak, Outcome::Undecided, &[0.5, 0.6, 0.7, 0.8, 0.8], 5, 0.01) > 0.9);
        assert!(outcome_rate(peak, Outcome::Holds, &[0.5, 0.7, 0.8, 0.7, 0.55], 3, 0.03) > 0.95);
    }

    #[test]
    fn fisher_matches_the_tea_tasting_table_and_more_often_reads_both_tails() {
        // Fisher's lady tasting tea: 3 of 4 right against 1 of 4, p = 17/70.
        assert!((fisher_at_least(3, 4, 1, 4) - 17.0 / 70.0).abs() < 1e-12);
        // All of one group against none of the other: 1 / C(8, 4).
        assert!((fisher_at_least(4, 4, 0, 4) - 1.0 / 70.0).abs() < 1e-12);
        assert!((fisher_at_least(0, 4, 4, 4) - 1.0).abs() < 1e-12);
        assert_eq!(more_often(12, 20, 2, 20, "a", "b").outcome, Outcome::Holds);
        assert_eq!(more_often(2, 20, 12, 20, "a", "b").outcome, Outcome::Fails);
        assert_eq!(more_often(5, 20, 4, 20, "a", "b").outcome, Outcome::Undecided);
        assert_eq!(more_often(0, 0, 4, 20, "a", "b").outcome, Outcome::Undecided);
    }

    #[test]
    fn a_rule_with_too_few_replicates_says_so() {
        let c = curve(&[0.5, 0.6, 0.7], 2, 0.01, 3);
        for f in [rises(&c), interior_maximum(&c, "x"), within(&c[0], 0.5, 0.05)] {
            assert_eq!(f.outcome, Outcome::Undecided);
            assert!(f.numbers.contains("too few replicates"), "{}", f.numbers);
        }
        let short = curve(&[0.5, 0.6], 5, 0.01, 3);
        assert_eq!(rises(&short).outcome, Outcome::Undecided);
    }

    #[test]
    fn non_finite_values_and_frozen_replicates_are_named() {
        let nan = Point {
            x: 0.2,
            values: vec![0.5, f64::NAN, 0.6],
        };
        let f = within(&nan, 0.5, 0.05);
        assert_eq!(f.outcome, Outcome::Undecided);
        assert!(f.numbers.contains("non-finite value at 0.2"), "{}", f.numbers);
        // Runs without T1s never change SI: their rise is exactly 0 in every replicate.
        let frozen = Point {
            x: 0.0,
            values: vec![0.0; 5],
        };
        let f = within(&frozen, 0.0, 0.05);
        assert!(f.holds() && f.numbers.contains("in all 5 replicates"), "{}", f.numbers);
    }

    #[test]
    fn within_and_at_least_use_the_interval_not_the_mean() {
        let tight = curve(&[0.51], 5, 0.005, 4);
        assert!(within(&tight[0], 0.5, 0.05).holds());
        // Mean inside the band, but too noisy to say it is.
        let loose = Point {
            x: 0.0,
            values: vec![0.40, 0.60, 0.52],
        };
        assert!(!within(&loose, 0.5, 0.05).holds());
        assert!(at_least(&curve(&[0.72], 5, 0.01, 5)[0], 0.65).holds());
        assert!(!at_least(&loose, 0.45).holds());
        // Mean 0.507, se 0.058: interval [0.257, 0.757] (t = 4.303, 2 degrees of freedom).
        assert!(at_most(&loose, 0.76).holds());
        assert!(!at_most(&loose, 0.6).holds(), "the mean is below, the interval is not");
    }

    #[test]
    fn kendall_tau_counts_concordant_pairs() {
        assert_eq!(kendall_tau(&[1.0, 2.0, 3.0], &[10.0, 20.0, 30.0]), 1.0);
        assert_eq!(kendall_tau(&[1.0, 2.0, 3.0], &[3.0, 2.0, 1.0]), -1.0);
        // One swapped neighbour pair of four: (6 − 2·1) / 6.
        assert!((kendall_tau(&[1.0, 2.0, 3.0, 4.0], &[1.0, 3.0, 2.0, 4.0]) - 4.0 / 6.0).abs() < 1e-12);
        // A tie counts neither way.
        assert_eq!(kendall_tau(&[1.0, 1.0, 2.0], &[1.0, 2.0, 3.0]), 2.0 / 3.0);
        assert!(kendall_tau(&[1.0], &[1.0]).is_nan());
    }

    #[test]
    fn holm_and_the_contrast_arithmetic() {
        // A difference of two points: estimate b − a, se = sqrt(se_a² + se_b²).
        let a = Point {
            x: 0.0,
            values: vec![1.0, 2.0, 3.0],
        };
        let b = Point {
            x: 1.0,
            values: vec![2.0, 4.0, 6.0],
        };
        let d = Contrast::difference(&a, &b);
        assert!((d.estimate - 2.0).abs() < 1e-12);
        assert!((d.se - (1.0f64 / 3.0 + 4.0 / 3.0).sqrt()).abs() < 1e-12);
        // Welch–Satterthwaite: (1/3 + 4/3)² / ((1/3)²/2 + (4/3)²/2).
        let df = (5.0f64 / 3.0).powi(2) / ((1.0f64 / 9.0 + 16.0 / 9.0) / 2.0);
        assert!((d.df - df).abs() < 1e-12);
        // The trend of an exact line is its slope per step, with no spread.
        let line: Vec<Point> = (0..4)
            .map(|k| Point {
                x: k as f64,
                values: vec![0.1 * k as f64; 3],
            })
            .collect();
        let t = trend(&line);
        assert!((t.estimate - 0.1).abs() < 1e-12 && t.se < 1e-12);
        // Holm stops at the first p above its threshold.
        let mk = |p: f64| Reversal {
            from: 0,
            to: 1,
            change: d,
            p,
        };
        let ps = [mk(0.001), mk(0.013), mk(0.02)];
        assert_eq!(significant_reversals(&ps).len(), 1); // 0.001 ≤ 0.025/3; 0.013 > 0.025/2
        let ps = [mk(0.001), mk(0.012), mk(0.02)];
        assert_eq!(significant_reversals(&ps).len(), 3); // 0.012 ≤ 0.025/2, 0.02 ≤ 0.025/1
    }

    #[test]
    fn a_level_curve_is_told_from_a_sloped_or_a_noisy_one() {
        // Replicates ±0.01 about a mean that moves by `slope` per step.
        let curve = |slope: f64, spread: f64| -> Vec<Point> {
            (0..5)
                .map(|k| Point {
                    x: k as f64,
                    values: vec![
                        0.6 + slope * k as f64 - spread,
                        0.6 + slope * k as f64,
                        0.6 + slope * k as f64 + spread,
                    ],
                })
                .collect()
        };
        assert!(level(&curve(0.0, 0.01), 0.05, "k").holds());
        // 0.02 per step is 0.08 over the curve's four steps.
        assert!(!level(&curve(0.02, 0.01), 0.05, "k").holds());
        assert!(level(&curve(-0.005, 0.01), 0.05, "k").holds());
        // Level on average but too noisy to show it within ±0.05.
        assert!(!level(&curve(0.0, 0.2), 0.05, "k").holds());
        assert_eq!(level(&curve(0.0, 0.01)[..2], 0.05, "k").outcome, Outcome::Undecided);
    }

    #[test]
    fn a_pure_trend_has_no_within_run_scatter_and_scatter_about_it_is_measured() {
        let t: Vec<f64> = (0..10).map(f64::from).collect();
        let line: Vec<f64> = t.iter().map(|x| 0.5 + 0.01 * x).collect();
        assert!(detrended_std(&t, &line) < 1e-15);
        let zigzag: Vec<f64> = line
            .iter()
            .enumerate()
            .map(|(i, y)| y + if i % 2 == 0 { 0.1 } else { -0.1 })
            .collect();
        // By hand: the zigzag's slope on t is Σ(t − 4.5)z / Σ(t − 4.5)² = −0.5 / 82.5, so
        // the residuals' sum of squares is 0.1 − 0.5² / 82.5, over n = 10 points.
        let s = detrended_std(&t, &zigzag);
        let exact = ((0.1 - 0.25 / 82.5) / 10.0f64).sqrt();
        assert!((s - exact).abs() < 1e-12, "{s} vs {exact}");
    }
}
