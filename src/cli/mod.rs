//! The command line: clap parses raw flags, each command validates them into a config
//! and calls the library. Errors print once, with their chain, and exit non-zero.

use crate::bench::{self, BenchOptions};
use crate::error::{Error, Result};
use crate::run::{self, RunConfig};
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Debug, Parser)]
#[command(
    name = "cellsort",
    version,
    about = "Active nematic vertex model: cell sorting (Rozman & Yeomans)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run one simulation from a TOML config; writes timeseries.csv, final_state.json, run.json.
    Simulate {
        /// The run config (TOML). Every key has a default; omit to run the paper's baseline.
        #[arg(long)]
        config: Option<PathBuf>,
        /// Output directory (must not already hold a finished run).
        #[arg(long)]
        out: PathBuf,
    },
    /// Measure the simulator's speed in ns per cell-step (single thread).
    Bench {
        /// Lattice side: the tissue has side × side cells.
        #[arg(long, default_value_t = 32)]
        side: usize,
        /// Warm-up time before timing (time units).
        #[arg(long, default_value_t = 10_000.0)]
        warmup: f64,
        /// Number of timed steps.
        #[arg(long, default_value_t = 20_000)]
        steps: u64,
        /// Seed of the benchmark tissue.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
}

pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            let mut source = std::error::Error::source(&e);
            while let Some(s) = source {
                eprintln!("  caused by: {s}");
                source = s.source();
            }
            ExitCode::FAILURE
        }
    }
}

fn dispatch(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Simulate { config, out } => simulate(config, out),
        Command::Bench {
            side,
            warmup,
            steps,
            seed,
        } => {
            if !(warmup.is_finite() && warmup >= 0.0) {
                return Err(Error::invalid(
                    "--warmup",
                    format!("{warmup} must be a non-negative time"),
                ));
            }
            if steps == 0 {
                return Err(Error::invalid("--steps", "must be at least 1"));
            }
            bench::run(BenchOptions {
                side,
                warmup,
                steps,
                seed,
            })
            .map(|_| ())
        }
    }
}

fn simulate(config: Option<PathBuf>, out: PathBuf) -> Result<()> {
    let config = match config {
        Some(path) => RunConfig::load(&path)?,
        None => RunConfig::default(),
    };
    config.validate()?;
    run::ensure_fresh(&out)?;
    let start = Instant::now();
    let bar = run::progress_bar(config.total_steps());
    let output = run::execute(&config, &bar)?;
    let secs = start.elapsed().as_secs_f64();
    run::write_outputs(&out, &config, &output, secs)?;
    let last = output.samples.last().expect("at least the initial sample");
    eprintln!(
        "done: t = {}, SI = {:.3}, T1s = {}, {:.1} s; wrote {}",
        last.t,
        last.si,
        last.t1_count,
        secs,
        out.display()
    );
    Ok(())
}
