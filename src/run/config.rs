//! The run config: a flat TOML file whose every key has a default (the paper's
//! baseline). Unknown keys are rejected. Documented key by key in docs/SIMULATE.md.

use crate::error::{Error, Result};
use crate::params::ModelParams;
use crate::tissue::LatticeSpec;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One simulation run: tissue, initial condition, model parameters, schedule, seed.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct RunConfig {
    /// [nx, ny]: cells per row and number of rows (even). Default [32, 32].
    #[serde(deserialize_with = "two_numbers")]
    pub lattice: [usize; 2],
    /// Vertex perturbation of the initial lattice, as a fraction of the hexagon side a
    /// (each coordinate uniform in ±perturbation·a). Default 0.05.
    pub perturbation: f64,
    /// Final time (time units; steps = t_end / dt). Default 6×10⁵, the paper's.
    pub t_end: f64,
    /// Interval between recorded samples (time units). Default 1000.
    pub sample_every: f64,
    /// Seed of the random number generator (lattice perturbation, type assignment).
    pub seed: u64,
    /// Δt. Default 0.01.
    pub dt: f64,
    /// k_A. Default 1.
    pub k_area: f64,
    /// k_P. Default 0.02.
    pub k_perimeter: f64,
    /// p₀. Default 3.95.
    pub p0: f64,
    /// ℓ_T1. Default 0.01.
    pub t1_threshold: f64,
    /// ℓ'_T1. Default 0.011.
    pub t1_new_length: f64,
    /// ζ of the first population (`CellType::FIRST`; key `zeta_extensile`): in Fig. 1's
    /// mixtures the extensile half, ζ_e; elsewhere whatever the first population is (a
    /// passive or contractile bulk, a contractile half). Default 0.1.
    #[serde(rename = "zeta_extensile")]
    pub zeta_first: f64,
    /// ζ of the second population (`CellType::SECOND`; key `zeta_contractile`): in Fig. 1's
    /// mixtures the contractile half, ζ_c; elsewhere the cluster, the pair, the stripes or
    /// the other half, of any sign. Default −0.4.
    #[serde(rename = "zeta_contractile")]
    pub zeta_second: f64,
    /// t0 of the mean squared displacement (the paper uses 3×10⁵). Default 0.
    pub msd_t0: f64,
    /// Steps between sanity checks (NaN, inverted cells). Default 10000.
    pub check_every: u64,
    // The initial condition's keys (see `run::initial`). Left out of the canonical
    // JSON at their defaults, so the runs made before they existed keep their keys.
    /// Which cells are of the second population (ζ_c): "mixture" (a random half, the
    /// default), "extensile" (none), "contractile" (all), "cluster" (the
    /// `cluster_cells` cells nearest the box centre), "pair" (two neighbours there),
    /// "stripes" (the half nearest the vertical line through the centre: two stripes).
    #[serde(skip_serializing_if = "Initial::is_mixture")]
    pub initial: Initial,
    /// Cells of the cluster (initial = "cluster"). Default 64.
    #[serde(skip_serializing_if = "is_default_cluster")]
    pub cluster_cells: usize,
    /// α, the polar force of each cell of the second population. Default 0.
    #[serde(skip_serializing_if = "is_zero")]
    pub polar_alpha: f64,
    /// θ of those cells: "random" (uniform, default) or "apart" (the pair's two cells
    /// pointing away from each other).
    #[serde(skip_serializing_if = "PolarAngle::is_random")]
    pub polar_angle: PolarAngle,
    /// End the run at the first sample where the pair (initial = "pair") no longer
    /// shares a junction (the second population's largest cluster is one cell), rather
    /// than at t_end: a scan for the separating force needs no more of it. Default false.
    #[serde(skip_serializing_if = "is_false")]
    pub stop_when_apart: bool,
    /// Interval between recorded tissue states (time units; a whole multiple of
    /// `sample_every`), written as `snapshots/state_NNNNN.json` at t = 0,
    /// snapshot_every, 2·snapshot_every, … for movies and ParaView. Default 0: none.
    /// Recording changes no trajectory.
    #[serde(skip_serializing_if = "is_zero")]
    pub snapshot_every: f64,
}

fn is_false(b: &bool) -> bool {
    !*b
}

pub(super) const DEFAULT_CLUSTER_CELLS: usize = 64;

fn is_default_cluster(n: &usize) -> bool {
    *n == DEFAULT_CLUSTER_CELLS
}

/// 0 or −0 (both mean no polar force, and both leave the key out).
fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

impl Default for RunConfig {
    fn default() -> Self {
        let m = ModelParams::default();
        RunConfig {
            lattice: [32, 32],
            perturbation: 0.05,
            t_end: 6e5,
            sample_every: 1000.0,
            seed: 1,
            dt: m.dt,
            k_area: m.k_area,
            k_perimeter: m.k_perimeter,
            p0: m.target_perimeter,
            t1_threshold: m.t1_threshold,
            t1_new_length: m.t1_new_length,
            zeta_first: 0.1,
            zeta_second: -0.4,
            msd_t0: 0.0,
            check_every: 10_000,
            initial: Initial::Mixture,
            cluster_cells: DEFAULT_CLUSTER_CELLS,
            polar_alpha: 0.0,
            polar_angle: PolarAngle::Random,
            stop_when_apart: false,
            snapshot_every: 0.0,
        }
    }
}

impl RunConfig {
    /// Reads and validates a config file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Config {
            path: path.into(),
            message: format!("cannot read it: {e}"),
        })?;
        let config: RunConfig = toml::from_str(&text).map_err(|e| Error::Config {
            path: path.into(),
            message: one_line(&text, &e),
        })?;
        config.validate()?;
        Ok(config)
    }

    pub fn model(&self) -> ModelParams {
        ModelParams {
            k_area: self.k_area,
            k_perimeter: self.k_perimeter,
            target_perimeter: self.p0,
            dt: self.dt,
            t1_threshold: self.t1_threshold,
            t1_new_length: self.t1_new_length,
        }
    }

    pub fn lattice_spec(&self) -> LatticeSpec {
        LatticeSpec {
            nx: self.lattice[0],
            ny: self.lattice[1],
            perturbation: self.perturbation,
        }
    }

    /// The tissue's number of cells.
    pub fn n_cells(&self) -> usize {
        self.lattice[0] * self.lattice[1]
    }

    /// Total number of steps.
    pub fn total_steps(&self) -> u64 {
        (self.t_end / self.dt).round() as u64
    }

    /// Cells × steps: what a run costs.
    pub fn cell_steps(&self) -> f64 {
        self.n_cells() as f64 * self.total_steps() as f64
    }

    /// Steps between samples.
    pub fn sample_steps(&self) -> u64 {
        ((self.sample_every / self.dt).round() as u64).max(1)
    }

    /// Steps between recorded tissue states, or None (`snapshot_every` = 0).
    pub fn snapshot_steps(&self) -> Option<u64> {
        (self.snapshot_every > 0.0)
            .then(|| self.sample_steps() * (self.snapshot_every / self.sample_every).round() as u64)
    }

    pub fn validate(&self) -> Result<()> {
        self.model().validate()?;
        self.lattice_spec().validate()?;
        if !(self.t_end.is_finite() && self.t_end >= 0.0) {
            return Err(Error::invalid(
                "t_end",
                format!("{} must be a non-negative number", self.t_end),
            ));
        }
        let steps = self.t_end / self.dt;
        if steps >= MAX_STEPS {
            return Err(Error::invalid(
                "t_end",
                format!(
                    "t_end / dt = {} / {} = {steps:e} steps, more than a run can count exactly (2⁵³)",
                    self.t_end, self.dt
                ),
            ));
        }
        if !(self.sample_every.is_finite() && self.sample_every >= self.dt) {
            return Err(Error::invalid(
                "sample_every",
                format!("{} must be at least dt = {}", self.sample_every, self.dt),
            ));
        }
        for (name, v) in [
            ("zeta_extensile", self.zeta_first),
            ("zeta_contractile", self.zeta_second),
        ] {
            if !v.is_finite() {
                return Err(Error::invalid(name, format!("{v} is not a finite number")));
            }
        }
        if !(self.msd_t0.is_finite() && self.msd_t0 >= 0.0) {
            return Err(Error::invalid(
                "msd_t0",
                format!("{} must be a non-negative number", self.msd_t0),
            ));
        }
        if !(self.snapshot_every.is_finite() && self.snapshot_every >= 0.0) {
            return Err(Error::invalid(
                "snapshot_every",
                format!(
                    "{} must be a non-negative number (0: no snapshots)",
                    self.snapshot_every
                ),
            ));
        }
        let per_sample = self.snapshot_every / self.sample_every;
        if self.snapshot_every > 0.0 && (per_sample < 0.5 || (per_sample - per_sample.round()).abs() > 1e-9) {
            return Err(Error::invalid(
                "snapshot_every",
                format!(
                    "{} must be a whole multiple of sample_every = {} (snapshots are taken at samples)",
                    self.snapshot_every, self.sample_every
                ),
            ));
        }
        validate_initial(self)
    }

    /// The resolved config as canonical JSON (fixed key order), the input of the run's hash.
    pub fn canonical_json(&self) -> String {
        serde_json::to_string(self).expect("config serialises")
    }
}

/// `[nx, ny]`, refusing a list of another length (which serde's array would read from
/// its first two numbers, dropping the rest).
fn two_numbers<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<[usize; 2], D::Error> {
    let v = Vec::<usize>::deserialize(d)?;
    <[usize; 2]>::try_from(v.as_slice())
        .map_err(|_| serde::de::Error::custom(format!("expected [nx, ny], two numbers, not {} of them", v.len())))
}

/// Steps a run may take: t = step · Δt stays exact in f64 below 2⁵³.
const MAX_STEPS: f64 = (1u64 << 53) as f64;

/// A TOML error on one line: where (line and column) and what.
fn one_line(text: &str, e: &toml::de::Error) -> String {
    let what = e.message().trim().replace('\n', "; ");
    match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            let source = text.lines().nth(line - 1).unwrap_or("").trim();
            format!("line {line}, column {column} (`{source}`): {what}")
        }
        None => what,
    }
}

/// Which cells are of the second population.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Initial {
    /// A random half (the paper's 50:50 mixture).
    #[default]
    Mixture,
    /// None: a pure tissue of the first population. Written `"extensile"` (Fig. 2's
    /// pure extensile tissue; the name the cache keys and seeds hash).
    #[serde(rename = "extensile")]
    PureFirst,
    /// All: a pure tissue of the second population, written `"contractile"`.
    #[serde(rename = "contractile")]
    PureSecond,
    /// The `cluster_cells` cells nearest the box centre: a roughly circular cluster.
    Cluster,
    /// The cell nearest the box centre and its neighbour nearest the centre.
    Pair,
    /// The half of the cells (n/2) whose centres are nearest the vertical line through
    /// the box centre: a stripe across the box, which with the rest makes two parallel
    /// stripes of equal width (the periodic box joins the rest across its edge).
    Stripes,
}

/// How the second population's polar forces point.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PolarAngle {
    /// θ uniform in [0, 2π), drawn per cell from the run's seed.
    #[default]
    Random,
    /// (`pair` only) each cell of the pair away from the other, along the line through
    /// their centres.
    Apart,
}

impl Initial {
    pub fn is_mixture(&self) -> bool {
        *self == Initial::Mixture
    }
}

impl PolarAngle {
    pub fn is_random(&self) -> bool {
        *self == PolarAngle::Random
    }
}

/// The checks of the initial condition's keys that need no tissue.
fn validate_initial(c: &RunConfig) -> Result<()> {
    let cells = c.n_cells();
    if c.initial == Initial::Cluster && !(1..cells).contains(&c.cluster_cells) {
        return Err(Error::invalid(
            "cluster_cells",
            format!(
                "{} must be between 1 and the tissue's {cells} cells less one",
                c.cluster_cells
            ),
        ));
    }
    if !c.polar_alpha.is_finite() {
        return Err(Error::invalid(
            "polar_alpha",
            format!("{} is not a finite number", c.polar_alpha),
        ));
    }
    if c.polar_alpha != 0.0 && c.initial == Initial::PureFirst {
        return Err(Error::invalid(
            "polar_alpha",
            "acts on the second population, and initial = \"extensile\" has none",
        ));
    }
    if c.polar_angle == PolarAngle::Apart && c.initial != Initial::Pair {
        return Err(Error::invalid("polar_angle", "\"apart\" needs initial = \"pair\""));
    }
    // Keys that would change nothing are refused, so that one run has one cache key.
    if c.polar_angle != PolarAngle::Random && c.polar_alpha == 0.0 {
        return Err(Error::invalid(
            "polar_angle",
            "sets the direction of a polar force, and polar_alpha is 0",
        ));
    }
    if c.stop_when_apart && c.initial != Initial::Pair {
        return Err(Error::invalid(
            "stop_when_apart",
            "watches a pair: it needs initial = \"pair\"",
        ));
    }
    if c.cluster_cells != DEFAULT_CLUSTER_CELLS && c.initial != Initial::Cluster {
        return Err(Error::invalid("cluster_cells", "needs initial = \"cluster\""));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_file_gives_paper_defaults_and_unknown_keys_are_rejected() {
        let c: RunConfig = toml::from_str("").unwrap();
        assert_eq!(c, RunConfig::default());
        assert_eq!(c.lattice, [32, 32]);
        assert_eq!((c.k_area, c.k_perimeter, c.p0, c.dt), (1.0, 0.02, 3.95, 0.01));
        assert_eq!((c.t1_threshold, c.t1_new_length), (0.01, 0.011));
        let err = toml::from_str::<RunConfig>("zeta_extensil = 0.2")
            .unwrap_err()
            .to_string();
        assert!(err.contains("zeta_extensil"), "{err}");
    }

    #[test]
    fn the_initial_condition_keys_parse_and_stay_out_of_old_configs_canonical_json() {
        let c: RunConfig = toml::from_str("initial = \"pair\"\npolar_alpha = 0.1\npolar_angle = \"apart\"").unwrap();
        assert_eq!(
            (c.initial, c.polar_alpha, c.polar_angle),
            (Initial::Pair, 0.1, PolarAngle::Apart)
        );
        let json = c.canonical_json();
        assert!(
            json.contains("\"initial\":\"pair\"") && json.contains("\"polar_angle\":\"apart\""),
            "{json}"
        );
        let old = RunConfig::default().canonical_json();
        for key in [
            "initial",
            "cluster_cells",
            "polar_alpha",
            "polar_angle",
            "stop_when_apart",
            "snapshot_every",
        ] {
            assert!(!old.contains(key), "{old}");
        }
        // Read back, the canonical JSON gives the same config (and so the same key).
        let back: RunConfig = serde_json::from_str(&json).unwrap();
        assert_eq!(back, c);
        let stop: RunConfig = toml::from_str("initial = \"pair\"\nstop_when_apart = true").unwrap();
        assert!(stop.canonical_json().contains("\"stop_when_apart\":true"));
        stop.validate().unwrap();
        let err = RunConfig {
            stop_when_apart: true,
            ..Default::default()
        }
        .validate()
        .unwrap_err()
        .to_string();
        assert!(err.contains("`stop_when_apart`") && err.contains("pair"), "{err}");
        let err = toml::from_str::<RunConfig>("initial = \"ring\"")
            .unwrap_err()
            .to_string();
        assert!(err.contains("ring") && err.contains("cluster"), "{err}");
    }

    #[test]
    fn snapshots_are_taken_at_samples_and_only_a_whole_multiple_of_their_interval_is_accepted() {
        let c: RunConfig = toml::from_str("sample_every = 250.0\nsnapshot_every = 500.0").unwrap();
        c.validate().unwrap();
        assert_eq!((c.sample_steps(), c.snapshot_steps()), (25_000, Some(50_000)));
        assert!(c.canonical_json().contains("\"snapshot_every\":500.0"));
        assert_eq!(RunConfig::default().snapshot_steps(), None);
        for (bad, why) in [
            (-250.0, "non-negative"),
            (f64::NAN, "non-negative"),
            (375.0, "whole multiple"),
            (100.0, "whole multiple"),
        ] {
            let err = RunConfig {
                sample_every: 250.0,
                snapshot_every: bad,
                ..Default::default()
            }
            .validate()
            .unwrap_err()
            .to_string();
            assert!(err.contains("`snapshot_every`") && err.contains(why), "{bad}: {err}");
        }
    }

    #[test]
    fn bad_values_name_the_key() {
        let c = RunConfig {
            dt: -1.0,
            ..Default::default()
        };
        assert!(c.validate().unwrap_err().to_string().contains("`dt`"));
        let c = RunConfig {
            lattice: [8, 7],
            ..Default::default()
        };
        assert!(c.validate().unwrap_err().to_string().contains("even"));
    }
}
