//! `cellsort bench`: the project's speed benchmark. A 50:50 mix (ζ_e = 0.1,
//! ζ_c = −0.4) is warmed up into the T1-heavy sorted steady state, then a fixed number
//! of steps is timed on one thread, a few times over from the same warmed-up state;
//! the fastest repeat counts. The last printed line is `ns_per_cell_step=<x>`.
//! `--t1-threshold` and `--t1-new-length` set the T1 pair (Fig. S10's): with ℓ'_T1 = ℓ_T1
//! about half of each step is its T1s, whose cost the T1 stage's ns per T1 made measures.
//!
//! It runs in the process's kernel (`--kernel`, see `crate::kernel`) and prints the
//! sha256 of the state the timed steps end in, which is the same whichever kernel ran
//! them; and the process's peak memory, for the scale table in docs/SPEED.md.

use crate::error::Result;
use crate::kernel::Kernel;
use crate::run::{progress_bar, random_mixture, RunConfig};
use crate::sim::Simulation;
use rand::SeedableRng;
use rand_pcg::Pcg64;
use std::time::Instant;

#[derive(Debug, Clone, Copy)]
pub struct BenchOptions {
    /// Lattice side (cells = side²).
    pub side: usize,
    /// Warm-up time (time units).
    pub warmup: f64,
    /// Timed steps.
    pub steps: u64,
    /// Repeats of the timed steps from the same warmed-up state (the fastest counts).
    pub repeats: u32,
    pub seed: u64,
    /// ℓ_T1 and ℓ'_T1.
    pub t1_threshold: f64,
    pub t1_new_length: f64,
}

pub fn run(opts: BenchOptions) -> Result<f64> {
    let config = RunConfig {
        lattice: [opts.side, opts.side],
        seed: opts.seed,
        t1_threshold: opts.t1_threshold,
        t1_new_length: opts.t1_new_length,
        ..RunConfig::default()
    };
    config.validate()?;
    let mut rng = Pcg64::seed_from_u64(config.seed);
    let mut sim = Simulation::new(random_mixture(&config, &mut rng)?, config.model())?;
    eprintln!("kernel {} (this CPU can run: {})", sim.kernel(), Kernel::names_here());
    let warm_steps = (opts.warmup / config.dt).round() as u64;
    eprintln!("warming up: {warm_steps} steps (t = {})", opts.warmup);
    let bar = progress_bar(warm_steps);
    let t_warm = Instant::now();
    let mut done = 0;
    while done < warm_steps {
        let n = (warm_steps - done).min(10_000);
        sim.advance(n, 0)?;
        done += n;
        bar.inc(n);
    }
    bar.finish_and_clear();
    let warm_secs = t_warm.elapsed().as_secs_f64();
    let t1_before = sim.t1_stats();
    // Every repeat does the same work (same state, deterministic), so the spread of
    // their times is the machine's noise, and the fastest is the code's speed.
    let warm = sim.clone();
    let mut times = Vec::new();
    for _ in 0..opts.repeats {
        sim = warm.clone();
        let start = Instant::now();
        sim.advance(opts.steps, 0)?;
        times.push(start.elapsed().as_secs_f64());
    }
    let secs = times.iter().copied().fold(f64::INFINITY, f64::min);
    let t1_after = sim.t1_stats();
    let end_digest = crate::run::tissue_digest(sim.tissue());
    let si = crate::measure::segregation_index(warm.tissue());
    sim = warm;
    // A second pass, timing each stage (the clock reads cost a little; the headline
    // number above is taken without them).
    let mut stage_secs = [0.0; 3];
    let mut last = Instant::now();
    for _ in 0..opts.steps {
        sim.step_marked(|stage| {
            let now = Instant::now();
            stage_secs[stage as usize] += (now - last).as_secs_f64();
            last = now;
        });
    }
    let cells = sim.tissue().n_cells();
    let ns = secs * 1e9 / (opts.steps as f64 * cells as f64);
    println!("{:<28} {}", "kernel", sim.kernel());
    println!("{:<28} {}", "cells", cells);
    println!("{:<28} {}", "vertices", sim.tissue().n_vertices());
    println!(
        "{:<28} ℓ_T1 = {}, ℓ'_T1 = {}",
        "T1 thresholds", opts.t1_threshold, opts.t1_new_length
    );
    println!(
        "{:<28} {:.1} s ({:.1} ns/cell-step)",
        "warm-up",
        warm_secs,
        warm_secs * 1e9 / (warm_steps.max(1) as f64 * cells as f64)
    );
    println!("{:<28} {si:.3}", "SI after warm-up");
    println!("{:<28} {}", "timed steps", opts.steps);
    println!("{:<28} {}", "T1s during timed steps", t1_after.made - t1_before.made);
    println!(
        "{:<28} {}",
        "T1 full scans (timed)",
        t1_after.full_scans - t1_before.full_scans
    );
    let per_step = |a: u64, b: u64| (a - b) as f64 / opts.steps as f64;
    println!(
        "{:<28} {:.1} listed, {:.1} short, {:.1} made",
        "T1 candidates per step",
        per_step(t1_after.candidates, t1_before.candidates),
        per_step(t1_after.short, t1_before.short),
        per_step(t1_after.made, t1_before.made)
    );
    let list: Vec<String> = times
        .iter()
        .map(|t| format!("{:.2}", t * 1e9 / (opts.steps as f64 * cells as f64)))
        .collect();
    println!(
        "{:<28} {} (the fastest counts)",
        "repeats (ns/cell-step)",
        list.join(", ")
    );
    println!("{:<28} {:.3} s", "wall time (fastest)", secs);
    println!("{:<28} {:.2}", "µs per step", secs * 1e6 / opts.steps as f64);
    let per = |s: f64| s * 1e9 / (opts.steps as f64 * cells as f64);
    println!(
        "{:<28} forces {:.2}, move {:.2}, T1s {:.2}",
        "stages (ns per cell-step)",
        per(stage_secs[0]),
        per(stage_secs[1]),
        per(stage_secs[2])
    );
    // The staged pass makes the same T1s as each timed repeat (same state, deterministic).
    let made = t1_after.made - t1_before.made;
    if made > 0 {
        println!(
            "{:<28} {:.0}",
            "T1 stage ns per T1 made",
            stage_secs[2] * 1e9 / made as f64
        );
    }
    println!("{:<28} {end_digest}", "final state sha256");
    match peak_memory_bytes() {
        Some(bytes) => println!(
            "{:<28} {:.1} MiB",
            "peak memory (VmHWM)",
            bytes as f64 / (1024.0 * 1024.0)
        ),
        None => println!("{:<28} unknown (no /proc/self/status)", "peak memory"),
    }
    println!("ns_per_cell_step={ns:.2}");
    Ok(ns)
}

/// The process's peak resident memory, from Linux's /proc/self/status (`VmHWM`).
fn peak_memory_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}
