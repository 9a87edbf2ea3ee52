//! What an experiment's runs are at each scale, declared as data beside each other
//! rather than as a `match` in every module: the tissue, the length, the sampling and
//! the replicates per point ([`RunScale`]), one per scale ([`PerScale`]). The check
//! scale `larger` is declared from the reduced one ([`RunScale::larger`]).

use super::sweep::replicate_seed;
use super::Scale;
use crate::run::RunConfig;

/// One value per scale, declared side by side.
#[derive(Debug, Clone, Copy)]
pub(super) struct PerScale<T> {
    pub smoke: T,
    pub reduced: T,
    pub full: T,
    /// The check of the reduced scale (`Scale::Larger`): usually the reduced value with
    /// [`RunScale::larger`] runs, on the points that decide the claims.
    pub larger: T,
    /// The check of the reduced scale's time (`Scale::Longer`): usually the reduced value
    /// with [`RunScale::longer`] runs.
    pub longer: T,
}

impl<T: Copy> PerScale<T> {
    pub const fn at(&self, scale: Scale) -> T {
        match scale {
            Scale::Smoke => self.smoke,
            Scale::Reduced => self.reduced,
            Scale::Full => self.full,
            Scale::Larger => self.larger,
            Scale::Longer => self.longer,
        }
    }
}

/// What every run of an experiment shares at a scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct RunScale {
    /// Cells across and along (the tissue has their product).
    pub lattice: [usize; 2],
    pub t_end: f64,
    pub sample_every: f64,
    /// Independent replicates of each point (`--seeds` overrides them).
    pub replicates: usize,
    /// The index of the first replicate's seed: a scale's replicates r = 0, 1, … have the
    /// seeds of replicates `first_replicate + r` of their point, so a check draws seeds
    /// of its own ([`LARGER_FIRST_REPLICATE`]) and the other scales share theirs (0).
    pub first_replicate: usize,
}

/// The seeds of the `larger` check: replicates 100, 101, … of each point, so none
/// shares a seed (or, at the same tissue size, a trajectory) with the other scales' runs.
pub(super) const LARGER_FIRST_REPLICATE: usize = 100;
/// What the `larger` check is, for the scale notes.
pub(super) const LARGER_NOTE: &str =
    "the check of the reduced scale: the paper's 32 × 32 tissue at the reduced t_end, replicates of seeds of their own";
/// The seeds of the `longer` check: replicates 200, 201, … of each point, so none
/// shares a seed, or a trajectory, with the reduced scale's runs of the same tissue.
pub(super) const LONGER_FIRST_REPLICATE: usize = 200;
/// What the `longer` check is, for the scale notes.
pub(super) const LONGER_NOTE: &str =
    "the check of the reduced scale's time: the reduced tissue to twice the reduced t_end, replicates of seeds of their own";
/// Why an experiment that judges no claim has no check ([`super::Check::None`]).
pub(super) const NO_CLAIM: &str = "it judges no claim";
/// The `larger` check's replicates per point (`--seeds` overrides them).
pub(super) const LARGER_REPLICATES: usize = 3;

/// Why an experiment's scale is what it is, for its scale note: `reduced` says why the
/// reduced scale judges its claims; what the others are is the same for most
/// experiments.
pub(super) fn why(s: Scale, reduced: &'static str) -> &'static str {
    match s {
        Scale::Full => "the paper's sizes and times",
        Scale::Reduced => reduced,
        Scale::Smoke => "plumbing only",
        Scale::Larger => LARGER_NOTE,
        Scale::Longer => LONGER_NOTE,
    }
}

/// The smoke scale of the cluster figures: 144 cells, room for a 64-cell cluster with
/// a bulk around it, to t = 20.
pub(super) const CLUSTER_SMOKE: RunScale = RunScale {
    lattice: [12, 12],
    t_end: 20.0,
    sample_every: 5.0,
    replicates: 3,
    first_replicate: 0,
};

/// The reduced scale of the cluster figures that break a cluster up over 5×10⁴ (fig3b–d,
/// s9): the paper's 64-cell cluster in 256 cells (a quarter of its tissue) to half its
/// time, 4 replicates (docs/SCALES.md says what this judges and its checks).
pub(super) const CLUSTER_REDUCED: RunScale = RunScale {
    lattice: [16, 16],
    t_end: 5e4,
    sample_every: 500.0,
    replicates: 4,
    first_replicate: 0,
};

impl RunScale {
    pub fn cells(&self) -> usize {
        self.lattice[0] * self.lattice[1]
    }

    /// The `larger` check of this (reduced) scale: the paper's 32 × 32 tissue at the same
    /// t_end and sampling, [`LARGER_REPLICATES`] replicates of its own seeds.
    pub const fn larger(self) -> RunScale {
        RunScale {
            lattice: [32, 32],
            replicates: LARGER_REPLICATES,
            first_replicate: LARGER_FIRST_REPLICATE,
            ..self
        }
    }

    /// The `longer` check of this (reduced) scale: the same tissue to twice the t_end,
    /// sampled half as often (as many samples per run), the same number of replicates,
    /// of seeds of its own.
    pub const fn longer(self) -> RunScale {
        RunScale {
            t_end: 2.0 * self.t_end,
            sample_every: 2.0 * self.sample_every,
            first_replicate: LONGER_FIRST_REPLICATE,
            ..self
        }
    }

    /// The seed of replicate `replicate` (0, 1, …) of `point` of the seed family `family`
    /// at this scale: [`replicate_seed`] of its replicate `first_replicate + replicate`.
    pub fn seed(&self, family: &str, point: &str, replicate: usize) -> u64 {
        replicate_seed(family, point, self.first_replicate + replicate)
    }

    /// The replicates per point: `seeds` (the `--seeds` override) or the declared ones.
    pub fn replicates(&self, seeds: Option<usize>) -> usize {
        seeds.unwrap_or(self.replicates)
    }

    /// The default run config with this scale's tissue, length and sampling, for an
    /// experiment to fill in the rest (`RunConfig { …, ..scale.config() }`).
    pub fn config(&self) -> RunConfig {
        RunConfig {
            lattice: self.lattice,
            t_end: self.t_end,
            sample_every: self.sample_every,
            ..RunConfig::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scale_sets_the_tissue_length_and_sampling_and_nothing_else() {
        let s = RunScale {
            lattice: [4, 6],
            t_end: 120.0,
            sample_every: 7.5,
            replicates: 3,
            first_replicate: 0,
        };
        let c = s.config();
        assert_eq!((c.lattice, c.t_end, c.sample_every), ([4, 6], 120.0, 7.5));
        let d = RunConfig::default();
        assert_eq!(
            RunConfig {
                lattice: d.lattice,
                t_end: d.t_end,
                sample_every: d.sample_every,
                ..c
            },
            d
        );
        assert_eq!((s.cells(), s.replicates(None), s.replicates(Some(8))), (24, 3, 8));
        let per = PerScale {
            smoke: 1,
            reduced: 2,
            full: 3,
            larger: 4,
            longer: 5,
        };
        assert_eq!(Scale::ALL.map(|s| per.at(s)), [1, 2, 3, 4, 5]);
        let l = s.larger();
        assert_eq!(
            (l.lattice, l.t_end, l.sample_every, l.replicates, l.first_replicate),
            ([32, 32], 120.0, 7.5, LARGER_REPLICATES, LARGER_FIRST_REPLICATE)
        );
        let l = s.longer();
        assert_eq!(
            (l.lattice, l.t_end, l.sample_every, l.replicates, l.first_replicate),
            ([4, 6], 240.0, 15.0, 3, LONGER_FIRST_REPLICATE)
        );
    }
}
