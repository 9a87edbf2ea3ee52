//! Which instruction set the time step runs in, chosen when the program starts, so that
//! one build runs on every x86-64 machine at that machine's best speed.
//!
//! The step is written once, generic over its lane type (`crate::lanes`), and entered
//! through one function per kernel: [`Kernel::Avx512`] and [`Kernel::Avx2`] enter it
//! through `#[target_feature]` functions into which the whole step is inlined, so the
//! compiler may use those instructions throughout; [`Kernel::Portable`] is the same
//! code for any x86-64 (or other) CPU. Every kernel does the same IEEE operations in the
//! same order (fused multiply-adds are fused everywhere), so all give the same bits:
//! the choice is a matter of speed only, and is not part of a run's cache key.
//!
//! The default is the fastest kernel the CPU has ([`Kernel::best`]); `--kernel` forces
//! one (`cellsort bench --kernel K` compares them).

use crate::error::{Error, Result};
use std::sync::OnceLock;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, clap::ValueEnum)]
pub enum Kernel {
    /// 512-bit vectors: the force pass eight cells to a register; ring edits and slot
    /// updates as permutes and scatters. Needs avx512f and avx512vl (and avx2, fma).
    Avx512,
    /// Eight lanes as two 256-bit registers (`lanes::avx2`) with fused multiply-adds. Needs avx2 and fma.
    Avx2,
    /// The eight-lane code for any CPU (on x86-64 without FMA hardware, the fused
    /// multiply-adds are done in software: correct and slow).
    Portable,
}

impl Kernel {
    /// Fastest first.
    pub const ALL: [Kernel; 3] = [Kernel::Avx512, Kernel::Avx2, Kernel::Portable];

    pub fn name(self) -> &'static str {
        match self {
            Kernel::Avx512 => "avx512",
            Kernel::Avx2 => "avx2",
            Kernel::Portable => "portable",
        }
    }

    /// Whether this CPU can run the kernel.
    pub fn available(self) -> bool {
        match self {
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => {
                // Everything `lanes::run_avx512` enables (a VM may mask any of them).
                is_x86_feature_detected!("avx512f")
                    && is_x86_feature_detected!("avx512vl")
                    && is_x86_feature_detected!("avx2")
                    && is_x86_feature_detected!("fma")
            }
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"),
            Kernel::Portable => true,
            #[allow(unreachable_patterns)]
            _ => false,
        }
    }

    /// The kernels this CPU can run, fastest first.
    pub fn available_here() -> Vec<Kernel> {
        Kernel::ALL.into_iter().filter(|k| k.available()).collect()
    }

    /// Their names, e.g. `avx2, portable`.
    pub fn names_here() -> String {
        let names: Vec<&str> = Kernel::available_here().into_iter().map(Kernel::name).collect();
        names.join(", ")
    }

    /// The fastest kernel this CPU can run.
    pub fn best() -> Kernel {
        Kernel::available_here()[0]
    }

    /// `self` if this CPU can run it, else an error naming what it lacks.
    pub fn check(self) -> Result<Kernel> {
        if self.available() {
            return Ok(self);
        }
        let needs = match self {
            Kernel::Avx512 => "avx512f, avx512vl, avx2 and fma",
            Kernel::Avx2 => "avx2 and fma",
            Kernel::Portable => unreachable!("the portable kernel runs everywhere"),
        };
        Err(Error::invalid(
            "--kernel",
            format!(
                "{} needs a CPU with {needs}; this one can run: {}",
                self.name(),
                Kernel::names_here()
            ),
        ))
    }
}

impl std::fmt::Display for Kernel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

static CHOSEN: OnceLock<Kernel> = OnceLock::new();

/// Makes `kernel` the one every new [`crate::Simulation`] of this process uses. Called
/// once, before any simulation is made (by the CLI's `--kernel`); an error if the CPU
/// cannot run it or another kernel was already chosen.
pub fn choose(kernel: Kernel) -> Result<()> {
    kernel.check()?;
    let chosen = *CHOSEN.get_or_init(|| kernel);
    if chosen != kernel {
        return Err(Error::invalid(
            "--kernel",
            format!("{kernel} asked for after this process chose {chosen}"),
        ));
    }
    Ok(())
}

/// The kernel new simulations use: the one chosen, else the fastest this CPU has.
pub fn chosen() -> Kernel {
    *CHOSEN.get_or_init(Kernel::best)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_portable_kernel_is_always_there_and_a_missing_one_is_named() {
        assert!(Kernel::Portable.available());
        assert_eq!(*Kernel::available_here().last().unwrap(), Kernel::Portable);
        assert!(Kernel::best().available());
        for k in Kernel::ALL {
            match k.check() {
                Ok(_) => assert!(k.available()),
                Err(e) => {
                    assert!(!k.available());
                    assert!(e.to_string().contains(k.name()), "{e}");
                }
            }
        }
    }
}
