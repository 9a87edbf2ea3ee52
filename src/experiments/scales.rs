//! What an experiment's runs are at each scale, declared as data beside each other
//! rather than as a `match` in every module: the tissue, the length, the sampling and
//! the replicates per point ([`RunScale`]), one per scale ([`PerScale`]).

use super::Scale;
use crate::run::RunConfig;

/// One value per scale, declared side by side.
#[derive(Debug, Clone, Copy)]
pub(super) struct PerScale<T> {
    pub smoke: T,
    pub reduced: T,
    pub full: T,
}

impl<T: Copy> PerScale<T> {
    pub const fn at(&self, scale: Scale) -> T {
        match scale {
            Scale::Smoke => self.smoke,
            Scale::Reduced => self.reduced,
            Scale::Full => self.full,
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
}

/// The smoke scale of the cluster figures: 144 cells, room for a 64-cell cluster with
/// a bulk around it, to t = 20.
pub(super) const CLUSTER_SMOKE: RunScale = RunScale {
    lattice: [12, 12],
    t_end: 20.0,
    sample_every: 5.0,
    replicates: 3,
};

impl RunScale {
    pub fn cells(&self) -> usize {
        self.lattice[0] * self.lattice[1]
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
        };
        assert_eq!(Scale::ALL.map(|s| per.at(s)), [1, 2, 3]);
    }
}
