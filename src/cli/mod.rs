//! The command line: clap parses raw flags, each command validates them into a config
//! and calls the library. Errors print once, on one line, with their chain. Exit
//! status: 0 done; 2 invalid input (the command line, or a config or parameter the
//! program cannot run with: nothing was done); 1 a failure doing what was asked (a
//! file, a run, the cache, a refusal to overwrite); 75 a run stopped with a checkpoint
//! before its time limit (`run-one`, for Slurm's requeue).

use crate::bench::{self, BenchOptions};
use crate::error::{Error, Result};
use crate::experiments::{self, FigureOptions, Scale};
use crate::jobs::slurm;
use crate::kernel::{self, Kernel};
use crate::run::{self, RunConfig};
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Debug, Parser)]
#[command(
    name = "cellsort",
    version,
    arg_required_else_help = true,
    about = "Active nematic vertex model: cell sorting (Rozman & Yeomans)",
    after_help = "Start with `cellsort list`, then `cellsort figure fig1d --scale smoke` (seconds) and `cellsort figure fig1d` (the reduced main job, about an hour on 2 cores).\nExit status: 0 done, 2 invalid input (nothing done), 1 a failure, 75 a run stopped for requeue."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Instruction set of the time steps: avx512, avx2 or portable [default: the
    /// fastest this CPU has]; all give the same bits.
    #[arg(long, global = true, value_enum, hide_possible_values = true)]
    kernel: Option<Kernel>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// List every experiment (figure panel) with its caption and scales.
    List,
    /// Make a figure: run (or reuse) its simulations, write NAME.svg, NAME.csv and
    /// NAME.claims.json, and print each claim's verdict.
    Figure {
        /// Experiment name (see `cellsort list`), or `all`.
        name: Option<String>,
        #[command(flatten)]
        opts: FigureArgs,
        /// Say what it would compute — the distinct runs, how many the cache has, the
        /// estimated CPU-hours of the rest — and stop.
        #[arg(long)]
        dry_run: bool,
    },
    /// Check every claim at a scale against the committed verdicts in expected/; exits
    /// non-zero if any verdict differs.
    Validate {
        #[command(flatten)]
        opts: FigureArgs,
        /// The verdict snapshot to compare with [default: expected/claims-SCALE.snap].
        #[arg(long)]
        expected: Option<PathBuf>,
        /// Write the snapshot instead of comparing.
        #[arg(long)]
        update: bool,
    },
    /// Judge the committed figures (figures/NAME.csv) and prove they come from this code:
    /// their runs are the ones the experiments ask for, their claims are what their
    /// tables give, and a sample of their runs, simulated afresh, gives the same rows and
    /// final states bit for bit. What CI runs.
    Verify {
        #[command(flatten)]
        committed: CommittedArgs,
        /// Simulations run in parallel [default: the number of cores].
        #[arg(long)]
        jobs: Option<usize>,
        /// Re-simulate each spot check only to its recorded prefix, a fiftieth of the run
        /// (the start of the same trajectory: seconds for a 1024-cell run, not minutes),
        /// instead of to its end.
        #[arg(long)]
        prefixes: bool,
    },
    /// Export a finished run's recorded tissue states for ParaView: one VTK XML PolyData
    /// file (.vtp) per state and a .pvd time series of them.
    Export {
        /// A finished run's directory (`simulate --out`, or an entry of the run cache).
        run_dir: PathBuf,
        /// Write VTK XML PolyData (the one format so far, and the default).
        #[arg(long)]
        vtp: bool,
        /// Where the files go [default: RUN_DIR/vtk].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Write the review page, `<figures>/README.md`, and the claims document, `<docs>/CLAIMS.md`:
    /// every claim with the paper's words and each part's verdict and numbers, the paper's
    /// numbers beside ours, and every figure, from the committed claims files and tables.
    Report {
        /// The figures' directory.
        #[arg(long, default_value = "figures")]
        figures: PathBuf,
        /// Where the claims document CLAIMS.md goes [default: `docs/` beside the figures'
        /// directory, if there is one].
        #[arg(long)]
        docs: Option<PathBuf>,
    },
    /// Re-judge committed figures' claims from their committed tables under the current
    /// rules and rewrite their claims files (and the plots drawn from the table alone),
    /// simulating nothing but the prefix (a fiftieth) of a run whose entry lacks one;
    /// refuses if a figure's runs are not the current code's.
    Rejudge {
        #[command(flatten)]
        committed: CommittedArgs,
        /// Also draw again the plots that read runs, from the runs they read (for a
        /// snapshot, the run shown; for some plots, every run), taken from the cache or
        /// simulated into it.
        #[arg(long)]
        redraw: bool,
        /// The run cache for --redraw [default: $CELLSORT_CACHE, else ./cache].
        #[arg(long, requires = "redraw")]
        cache: Option<PathBuf>,
        /// Simulations run in parallel for --redraw [default: the number of cores].
        #[arg(long, requires = "redraw")]
        jobs: Option<usize>,
    },
    /// Run one simulation from a TOML config; writes timeseries.csv, final_state.json, run.json.
    Simulate {
        /// The run config (TOML). Every key has a default, so an empty file runs the
        /// paper's baseline (1024 cells to t = 6×10⁵, about 50 CPU-minutes).
        #[arg(long)]
        config: Option<PathBuf>,
        /// Output directory. It must not hold a finished run; if it holds an unfinished
        /// run of the same config, the run continues from its last checkpoint.
        #[arg(long)]
        out: PathBuf,
        /// Steps between checkpoints [default: a hundredth of the run, at least 10⁴].
        #[arg(long)]
        checkpoint_every: Option<u64>,
    },
    /// Send an experiment's runs to a Slurm cluster as a job array: writes a manifest
    /// and an sbatch script under CACHE/slurm/, then submits it with sbatch (prints the
    /// job id). Each task runs one run into the shared cache with `run-one`.
    Slurm {
        /// The runs, and the shared cache (on a filesystem every node sees).
        #[command(flatten)]
        plan: PlanArgs,
        /// The scale [default: full, the paper's: what a cluster is for].
        #[arg(long, value_enum, default_value_t = Scale::Full)]
        scale: Scale,
        /// Slurm partition [default: the cluster's].
        #[arg(long)]
        partition: Option<String>,
        /// Time limit per task, in Slurm's format (e.g. 12:00:00, 1-00:00:00). A task
        /// checkpoints and stops before it, and is requeued [default: the partition's,
        /// and then a task hitting it is killed, resuming only if resubmitted].
        #[arg(long)]
        time: Option<String>,
        /// Memory per task, in Slurm's format (e.g. 500M) [default: the cluster's].
        #[arg(long)]
        mem: Option<String>,
        /// At most this many tasks running at once.
        #[arg(long)]
        throttle: Option<usize>,
        /// Steps between the checkpoints of each run [default: a hundredth of the run,
        /// at least 10⁴].
        #[arg(long)]
        checkpoint_every: Option<u64>,
        /// Write the manifest and the script and print the script, but do not submit.
        #[arg(long)]
        dry_run: bool,
    },
    /// One task of a job array written by `cellsort slurm`: run INDEX of the manifest,
    /// into its cache (skipped if finished, resumed if interrupted). Exits 75 when it
    /// stopped with a checkpoint before its time limit.
    RunOne {
        /// The manifest `cellsort slurm` wrote (CACHE/slurm/NAME-SCALE-TIME/manifest.json): the runs
        /// of the array, in task order, and their cache.
        #[arg(long)]
        manifest: PathBuf,
        /// Which run of the manifest (the array task's index, from 0).
        #[arg(long)]
        index: usize,
    },
    /// How an experiment's runs stand in a cache: finished, running (with their
    /// progress), interrupted and missing (at a check scale, also a check declared and not
    /// made yet).
    Status {
        #[command(flatten)]
        plan: PlanArgs,
        /// The scale [default: reduced, as for `figure` and `verify`].
        #[arg(long, value_enum, default_value_t = Scale::Reduced)]
        scale: Scale,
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
        /// Times the timed steps are repeated, each from the same warmed-up state; the
        /// fastest counts (the others show the machine's noise).
        #[arg(long, default_value_t = 3)]
        repeats: u32,
        /// Seed of the benchmark tissue.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// ℓ_T1, the junction length below which a T1 is made [default: the model's, 0.01].
        #[arg(long)]
        t1_threshold: Option<f64>,
        /// ℓ'_T1, the new junction's length [default: the model's, 0.011]. Equal to ℓ_T1
        /// (Fig. S10's pairs without hysteresis) it times the T1-bound regime: a junction
        /// made at the threshold length often flips back.
        #[arg(long)]
        t1_new_length: Option<f64>,
    },
}

/// Committed figures: which, made at what scale, where (for `verify` and `rejudge`).
#[derive(Debug, clap::Args)]
struct CommittedArgs {
    /// Experiment name (see `cellsort list`), or `all`.
    #[arg(default_value = "all")]
    name: String,
    /// The scale the committed figures were made at.
    #[arg(long, value_enum, default_value_t = Scale::Reduced)]
    scale: Scale,
    /// The repeats per point they were made with (`figure --seeds K`) [default: the
    /// experiment's own at that scale].
    #[arg(long)]
    seeds: Option<usize>,
    /// Where the committed figures are [default: where `figure` writes at that scale,
    /// with those seeds].
    #[arg(long)]
    figures: Option<PathBuf>,
}

impl CommittedArgs {
    fn figures(&self) -> PathBuf {
        self.figures
            .clone()
            .unwrap_or_else(|| figures_dir(self.scale, self.seeds))
    }

    /// The experiments named, as [`chosen`]; but with `--seeds`, `all` means those whose
    /// claims file is in the directory (a replicate override is made one figure at a time).
    fn chosen(&self) -> Result<Vec<&'static dyn experiments::Tabled>> {
        let every = chosen(&self.name, self.scale)?;
        if self.seeds.is_none() || self.name != "all" {
            return Ok(every);
        }
        let figures = self.figures();
        let here: Vec<_> = every
            .into_iter()
            .filter(|e| figures.join(format!("{}.claims.json", e.name())).is_file())
            .collect();
        if here.is_empty() {
            return Err(Error::invalid(
                "--seeds",
                format!("{} holds no claims file of any experiment", figures.display()),
            ));
        }
        Ok(here)
    }
}

/// An experiment's runs at a scale, in a cache (for `slurm` and `status`).
#[derive(Debug, clap::Args)]
struct PlanArgs {
    /// Experiment name (see `cellsort list`), or `all`.
    name: String,
    /// Repeats per parameter point (default: the experiment's, per scale).
    #[arg(long)]
    seeds: Option<usize>,
    /// The run cache [default: $CELLSORT_CACHE, else ./cache].
    #[arg(long)]
    cache: Option<PathBuf>,
}

impl PlanArgs {
    /// For `status`, which only reads: as [`PlanArgs::resolve`], but one experiment whose
    /// check is declared and not made counts at a check scale (`larger`, `longer`) with the runs it declares, so the
    /// progress of a check being made can be followed. Whether it was such a one, the
    /// runs, and the cache.
    fn resolve_declared(&self, scale: Scale) -> Result<(bool, Vec<RunConfig>, PathBuf)> {
        if self.name != "all" && scale.is_check() {
            let e = experiments::find(&self.name)?;
            if matches!(e.check_at(scale), Some(experiments::Check::Declared)) {
                no_zero_seeds(self.seeds)?;
                let runs = experiments::distinct_configs(e.runs(scale, self.seeds));
                return Ok((true, runs, self.cache_dir()));
            }
        }
        let (_, runs, cache) = self.resolve(scale)?;
        Ok((false, runs, cache))
    }

    /// The experiments' names, their distinct runs at `scale` and the cache.
    fn resolve(&self, scale: Scale) -> Result<(Vec<String>, Vec<RunConfig>, PathBuf)> {
        let chosen = chosen(&self.name, scale)?;
        no_zero_seeds(self.seeds)?;
        let names = chosen.iter().map(|e| e.name().to_string()).collect();
        let runs = experiments::distinct_runs(&chosen, scale, self.seeds);
        Ok((names, runs, self.cache_dir()))
    }

    fn cache_dir(&self) -> PathBuf {
        self.cache.clone().unwrap_or_else(crate::jobs::default_cache_dir)
    }
}

#[derive(Debug, clap::Args)]
struct FigureArgs {
    /// smoke (seconds, plumbing only), reduced (claims judged; CPU-hours: `cellsort list`), full (the paper's),
    /// larger (the reduced scale's check: the paper's 32 × 32 tissue at the reduced t_end, seeds of its own),
    /// longer (its check where time matters: the reduced tissue to twice the reduced t_end, seeds of its own).
    #[arg(long, value_enum, default_value_t = Scale::Reduced)]
    scale: Scale,
    /// Repeats per parameter point (default: the experiment's, per scale).
    #[arg(long)]
    seeds: Option<usize>,
    /// Simulations run in parallel [default: the number of cores].
    #[arg(long)]
    jobs: Option<usize>,
    /// Where the figure files go [default: figures/ at the reduced scale and
    /// figures/checks/ at larger and figures/checks/longer/ at longer, with the experiments' own replicates, the committed
    /// record; else figures/smoke/, figures/full/ or figures/SCALE-seeds-K/, so that
    /// they never replace it]. A
    /// directory given here that already holds figure results is refused unless
    /// --replace.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Let --out replace the figure results already in it.
    #[arg(long)]
    replace: bool,
    /// The run cache [default: $CELLSORT_CACHE, else ./cache].
    #[arg(long)]
    cache: Option<PathBuf>,
    /// Steps between the checkpoints of each run [default: a hundredth of the run, at
    /// least 10⁴].
    #[arg(long)]
    checkpoint_every: Option<u64>,
    /// At the full scale, compute missing runs on this machine [default: stop, naming
    /// them and the `cellsort slurm` command that submits them].
    #[arg(long)]
    local: bool,
}

impl FigureArgs {
    fn resolve(self) -> Result<FigureOptions> {
        let jobs = jobs_or_cores(self.jobs)?;
        if self.checkpoint_every == Some(0) {
            return Err(Error::invalid("--checkpoint-every", "must be at least 1 step"));
        }
        if self.replace && self.out.is_none() {
            return Err(Error::invalid(
                "--replace",
                "needs --out DIR: the default directories (the committed record among them) are never replaced",
            ));
        }
        let cache = self.cache.unwrap_or_else(crate::jobs::default_cache_dir);
        a_directory_or_nothing("--cache", &cache)?;
        let out = match self.out {
            Some(out) => {
                a_directory_or_nothing("--out", &out)?;
                if !self.replace {
                    refuse_figure_results_in(&out)?;
                }
                out
            }
            None => figures_dir(self.scale, self.seeds),
        };
        Ok(FigureOptions {
            scale: self.scale,
            seeds: self.seeds,
            jobs,
            out,
            cache,
            progress: true,
            checkpoint_every: self.checkpoint_every,
            local: self.local,
        })
    }
}

/// `path` is a directory, or nothing yet (to be made): not a file.
fn a_directory_or_nothing(flag: &'static str, path: &std::path::Path) -> Result<()> {
    if path.exists() && !path.is_dir() {
        return Err(Error::invalid(
            flag,
            format!("{} is a file, not a directory", path.display()),
        ));
    }
    Ok(())
}

/// An error unless `out` holds no figure results (`*.claims.json`).
fn refuse_figure_results_in(out: &std::path::Path) -> Result<()> {
    let Ok(entries) = std::fs::read_dir(out) else {
        return Ok(());
    };
    let mut held: Vec<String> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".claims.json"))
        .collect();
    if held.is_empty() {
        return Ok(());
    }
    held.sort();
    let more = if held.len() > 1 {
        format!(" and {} more", held.len() - 1)
    } else {
        String::new()
    };
    Err(Error::invalid(
        "--out",
        format!(
            "{} already holds figure results ({}{more}); choose another directory, or add --replace to replace them",
            out.display(),
            held[0]
        ),
    ))
}

/// Exit status 2: what was asked cannot be done as asked (nothing was done).
const EXIT_INVALID_INPUT: u8 = 2;

pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help, --version.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) if e.kind() == clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            // A bare `cellsort`: the usage, not one line.
            let _ = e.print();
            return ExitCode::from(EXIT_INVALID_INPUT);
        }
        Err(e) => {
            eprintln!("{}", one_line(&e.to_string()));
            return ExitCode::from(EXIT_INVALID_INPUT);
        }
    };
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e @ Error::Stopped { .. }) => {
            eprintln!("{e}");
            ExitCode::from(slurm::EXIT_REQUEUE)
        }
        Err(e) => {
            // Every error's text already includes its cause.
            eprintln!("error: {e}");
            match e {
                // Refused before anything was done: invalid input too.
                Error::InvalidParameter { .. } | Error::Config { .. } | Error::WouldOverwrite { .. } => {
                    ExitCode::from(EXIT_INVALID_INPUT)
                }
                _ => ExitCode::FAILURE,
            }
        }
    }
}

/// A clap error on one line: its message and the hints under it, without the usage.
fn one_line(message: &str) -> String {
    message
        .lines()
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

fn dispatch(cli: Cli) -> Result<()> {
    if let Some(kernel) = cli.kernel {
        kernel::choose(kernel)?;
    }
    match cli.command {
        Command::List => {
            print!("{}", experiments::list());
            Ok(())
        }
        Command::Figure { name, opts, dry_run } => {
            let name = name.ok_or_else(|| {
                Error::invalid(
                    "experiment",
                    "name the figure to make, e.g. `cellsort figure fig1d`, or `all`; `cellsort list` shows every experiment",
                )
            })?;
            match dry_run {
                true => figure_dry_run(&name, &opts.resolve()?),
                false => figure(&name, opts.resolve()?),
            }
        }
        Command::Export { run_dir, vtp: _, out } => {
            let out = out.unwrap_or_else(|| run_dir.join("vtk"));
            a_directory_or_nothing("--out", &out)?;
            for path in run::vtk::export_run(&run_dir, &out)? {
                eprintln!("wrote {}", path.display());
            }
            Ok(())
        }
        Command::Report { figures, docs } => {
            if !figures.is_dir() {
                return Err(Error::invalid(
                    "--figures",
                    format!("{} is not a directory", figures.display()),
                ));
            }
            if let Some(d) = docs.as_ref().filter(|d| !d.is_dir()) {
                return Err(Error::invalid("--docs", format!("{} is not a directory", d.display())));
            }
            // Both pages are made before either is written, so an error leaves neither half-new.
            let page = experiments::review_page(&figures)?;
            let beside = figures.parent().map(|p| p.join("docs")).filter(|d| d.is_dir());
            let document = match docs.or(beside) {
                Some(docs) => Some((docs.join("CLAIMS.md"), experiments::claims_document(&figures)?)),
                None => None,
            };
            let checks = figures.join("checks");
            let checks = match checks.is_dir() {
                true => Some((checks.join("README.md"), experiments::checks_page(&figures)?)),
                false => None,
            };
            // The project's README, if beside the figures, gets its table of experiments.
            let readme = figures.parent().map(|p| p.join("README.md")).filter(|r| r.is_file());
            let readme = match readme {
                Some(path) => {
                    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
                    experiments::with_experiments_table(&text, &figures)?.map(|t| (path, t))
                }
                None => None,
            };
            let pages = [Some((figures.join("README.md"), page)), document, checks, readme];
            for (path, text) in pages.into_iter().flatten() {
                run::write_atomic(&path, text.as_bytes())?;
                eprintln!("wrote {}", path.display());
            }
            Ok(())
        }
        Command::Rejudge {
            committed,
            redraw,
            cache,
            jobs,
        } => {
            let figures = committed.figures();
            let redraw = match redraw {
                true => Some(experiments::Redraw {
                    cache: cache.unwrap_or_else(crate::jobs::default_cache_dir),
                    jobs: jobs_or_cores(jobs)?,
                    progress: true,
                }),
                false => None,
            };
            let seeds = no_zero_seeds(committed.seeds)?;
            let done = experiments::rejudge_committed(
                &committed.chosen()?,
                committed.scale,
                seeds,
                &figures,
                redraw.as_ref(),
            )?;
            print!("{}", experiments::claims_table(&done.files));
            let simulated = match done.prefixes {
                0 => "no run simulated for its prefix".to_string(),
                n => format!(
                    "the first fiftieth of {} simulated for its prefix",
                    crate::jobs::counted(n, "run")
                ),
            };
            eprintln!(
                "rejudged {} figure(s) in {} from their tables; {simulated}",
                done.files.len(),
                figures.display()
            );
            if let Some(r) = &redraw {
                eprintln!(
                    "drew every plot again, from {} of the cache {}",
                    crate::jobs::counted(done.drawn_runs, "run"),
                    r.cache.display()
                );
            } else if !done.not_redrawn.is_empty() {
                eprintln!(
                    "left as they were, since they read runs: the plots of {} (draw them again with --redraw)",
                    done.not_redrawn.join(", ")
                );
            }
            Ok(())
        }
        Command::Validate { opts, expected, update } => validate(opts.resolve()?, expected, update),
        Command::Simulate {
            config,
            out,
            checkpoint_every,
        } => simulate(config, out, checkpoint_every),
        Command::Verify {
            committed,
            jobs,
            prefixes,
        } => verify(&committed, jobs, prefixes),
        Command::Slurm {
            plan,
            scale,
            partition,
            time,
            mem,
            throttle,
            checkpoint_every,
            dry_run,
        } => {
            let opts = slurm::SlurmOptions {
                partition,
                time,
                mem,
                throttle,
                checkpoint_every,
            };
            submit(&plan, scale, &opts, dry_run)
        }
        Command::RunOne { manifest, index } => slurm::run_one(&manifest, index).map(|_| ()),
        Command::Status { plan, scale } => {
            let (declared, runs, cache) = plan.resolve_declared(scale)?;
            if !cache.is_dir() {
                let said = if plan.cache.is_some() {
                    "--cache"
                } else if std::env::var_os("CELLSORT_CACHE").is_some() {
                    "$CELLSORT_CACHE"
                } else {
                    "the default ./cache"
                };
                return Err(Error::invalid(
                    "--cache",
                    format!(
                        "{}: no run cache here ({said}); give the cache with --cache DIR",
                        cache.display()
                    ),
                ));
            }
            let standing = slurm::Standing::of(&cache, &runs);
            let declared = if declared {
                " (its check: declared, not made)"
            } else {
                ""
            };
            print!(
                "{}",
                standing.report(&format!("{} at scale {}{declared}", plan.name, scale.name()), &cache)
            );
            Ok(())
        }
        Command::Bench {
            side,
            warmup,
            steps,
            repeats,
            seed,
            t1_threshold,
            t1_new_length,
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
            if repeats == 0 {
                return Err(Error::invalid("--repeats", "must be at least 1"));
            }
            let model = RunConfig::default();
            bench::run(BenchOptions {
                side,
                warmup,
                steps,
                repeats,
                seed,
                t1_threshold: t1_threshold.unwrap_or(model.t1_threshold),
                t1_new_length: t1_new_length.unwrap_or(model.t1_new_length),
            })
            .map(|_| ())
        }
    }
}

fn figure(name: &str, opts: FigureOptions) -> Result<()> {
    let chosen = chosen(name, opts.scale)?;
    let start = Instant::now();
    let files = experiments::make_figures(&chosen, &opts)?;
    print!("{}", experiments::claims_table(&files));
    let names: Vec<&str> = chosen.iter().map(|e| e.name()).collect();
    eprintln!(
        "wrote {} ({}.svg, .csv, .claims.json) at scale {} in {:.1} s",
        opts.out.display(),
        names.join(", "),
        opts.scale.name(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// `figure --dry-run`: the runs a figure needs and how many of them the cache has (of a
/// scan, its first stage only), nothing run or written.
fn figure_dry_run(name: &str, opts: &FigureOptions) -> Result<()> {
    no_zero_seeds(opts.seeds)?;
    let chosen = chosen(name, opts.scale)?;
    let runs = experiments::distinct_runs(&chosen, opts.scale, opts.seeds);
    let standing = slurm::Standing::of(&opts.cache, &runs);
    let missing: Vec<RunConfig> = standing.not_finished().into_iter().cloned().collect();
    let scans: Vec<&str> = chosen.iter().filter(|e| e.scans()).map(|e| e.name()).collect();
    let scans = match scans.is_empty() {
        true => String::new(),
        false => format!(" (of the scans {}, the first stage only)", scans.join(", ")),
    };
    eprintln!(
        "{name} at scale {}: {} distinct runs, {} finished in the cache {}; to compute: {}{scans}; it would write \
         {}. Nothing run (drop --dry-run to make it)",
        opts.scale.name(),
        runs.len(),
        runs.len() - missing.len(),
        opts.cache.display(),
        experiments::run_cost(&missing),
        opts.out.display()
    );
    Ok(())
}

fn validate(opts: FigureOptions, expected: Option<PathBuf>, update: bool) -> Result<()> {
    let path = expected.unwrap_or_else(|| PathBuf::from(format!("expected/claims-{}.snap", opts.scale.name())));
    eprintln!(
        "validate re-makes every experiment at scale {} ({} from an empty cache; cached runs are reused)",
        opts.scale.name(),
        experiments::plan_cost(&chosen("all", opts.scale)?, opts.scale)
    );
    let files = experiments::make_figures(&chosen("all", opts.scale)?, &opts)?;
    print!("{}", experiments::claims_table(&files));
    let now = experiments::verdict_lines(&files);
    if update {
        run::write_atomic(&path, experiments::verdict_snapshot(&now).as_bytes())?;
        eprintln!("wrote {}", path.display());
        return Ok(());
    }
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    let committed = experiments::parse_verdict_snapshot(&text);
    if committed == now {
        eprintln!("all {} verdicts match {}", now.len(), path.display());
        return Ok(());
    }
    for line in committed.iter().filter(|l| !now.contains(l)) {
        eprintln!("- {line}");
    }
    for line in now.iter().filter(|l| !committed.contains(l)) {
        eprintln!("+ {line}");
    }
    Err(Error::BadData {
        path,
        message: "claim verdicts differ from the committed snapshot (- committed, + now)".into(),
    })
}

/// Where `figure` writes at a scale by default: [`default_figures`], or with a replicate
/// override K, `figures/SCALE-seeds-K/` (never the record).
fn figures_dir(scale: Scale, seeds: Option<usize>) -> PathBuf {
    match seeds {
        Some(k) => PathBuf::from("figures").join(format!("{}-seeds-{k}", scale.name())),
        None => default_figures(scale),
    }
}

/// Where figures go by default: `figures/` at the reduced scale, `figures/checks/` at
/// its check `larger` and `figures/checks/longer/` at `longer` (the committed record),
/// `figures/SCALE/` at the others, so that they never replace it.
fn default_figures(scale: Scale) -> PathBuf {
    match (scale, scale.check_dir()) {
        (Scale::Reduced, _) => PathBuf::from("figures"),
        (_, Some(dir)) => PathBuf::from("figures").join(dir),
        (other, None) => PathBuf::from("figures").join(other.name()),
    }
}

/// The experiments `name` means at `scale`: one, or with `all` every one that asks for
/// runs there (at a check scale, only those whose check there is made; naming
/// one that is not is an error saying so).
fn chosen(name: &str, scale: Scale) -> Result<Vec<&'static dyn experiments::Tabled>> {
    let has_runs = |e: &&dyn experiments::Tabled| !e.plan(scale, None).is_empty();
    if name == "all" {
        return Ok(experiments::registry().into_iter().filter(has_runs).collect());
    }
    let e = experiments::find(name)?;
    if !has_runs(&e) {
        return Err(Error::invalid(
            "experiment",
            format!(
                "{name} has no runs at scale {}: {} (see `cellsort list`)",
                scale.name(),
                e.note(scale)
            ),
        ));
    }
    Ok(vec![e])
}

/// `--seeds` as given, refusing 0.
fn no_zero_seeds(seeds: Option<usize>) -> Result<Option<usize>> {
    match seeds {
        Some(0) => Err(Error::invalid("--seeds", "must be at least 1")),
        k => Ok(k),
    }
}

fn jobs_or_cores(jobs: Option<usize>) -> Result<usize> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    match jobs {
        Some(0) => Err(Error::invalid("--jobs", "must be at least 1")),
        Some(j) => Ok(j),
        None => Ok(cores),
    }
}

fn submit(plan: &PlanArgs, scale: Scale, opts: &slurm::SlurmOptions, dry_run: bool) -> Result<()> {
    let (names, runs, cache) = plan.resolve(scale)?;
    let dir = slurm::write_job(&plan.name, names, (scale.name(), plan.seeds), &runs, &cache, opts)?;
    let script = dir.join("job.sbatch");
    let follow = experiments::plan_command(
        "status",
        &plan.name,
        scale,
        plan.seeds,
        dir.parent().and_then(|d| d.parent()).unwrap_or(&dir),
    );
    if dry_run {
        print!(
            "{}",
            std::fs::read_to_string(&script).map_err(|e| Error::io(&script, e))?
        );
        eprintln!(
            "dry run: wrote {} ({}) and its manifest; submit with `sbatch {}`, follow with `{follow}`",
            script.display(),
            crate::jobs::counted(runs.len(), "task"),
            script.display()
        );
        return Ok(());
    }
    let id = slurm::submit(&script)?;
    println!("{id}");
    eprintln!(
        "submitted job {id}: {} ({}); logs in {}; follow with `{follow}`",
        crate::jobs::counted(runs.len(), "task"),
        script.display(),
        dir.join("logs").display()
    );
    Ok(())
}

fn verify(committed: &CommittedArgs, jobs: Option<usize>, prefixes: bool) -> Result<()> {
    let (scale, figures) = (committed.scale, &committed.figures());
    let seeds = no_zero_seeds(committed.seeds)?;
    let chosen = committed.chosen()?;
    let start = Instant::now();
    let (resimulate, what) = if prefixes {
        (
            experiments::Resimulate::Prefixes,
            "re-simulated to their prefixes reached the recorded states bit for bit",
        )
    } else {
        (
            experiments::Resimulate::SpotChecks,
            "re-simulated gave the committed rows and final states bit for bit",
        )
    };
    let (files, rerun) =
        experiments::verify_committed(&chosen, scale, seeds, figures, jobs_or_cores(jobs)?, true, resimulate)?;
    print!("{}", experiments::claims_table(&files));
    eprintln!(
        "verified {} experiment(s) in {}: runs and claims are the current code's, and {} {what} ({:.1} s)",
        files.len(),
        figures.display(),
        crate::jobs::counted(rerun, "run"),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

fn simulate(config: Option<PathBuf>, out: PathBuf, checkpoint_every: Option<u64>) -> Result<()> {
    let Some(path) = config else {
        return Err(Error::invalid(
            "--config",
            "simulate needs a run config: --config FILE (TOML; every key has a default, so an empty file runs the paper's baseline, 1024 cells to t = 6×10⁵, about 50 CPU-minutes)",
        ));
    };
    let config = RunConfig::load(&path)?;
    config.validate()?;
    if checkpoint_every == Some(0) {
        return Err(Error::invalid("--checkpoint-every", "must be at least 1 step"));
    }
    a_directory_or_nothing("--out", &out)?;
    run::ensure_fresh(&out)?;
    let bar = run::progress_bar(config.total_steps());
    let record = run::run_in_dir(
        &out,
        &config,
        run::RunOptions {
            checkpoint_every,
            ..Default::default()
        },
        &bar,
    )?;
    bar.finish_and_clear();
    let samples = run::read_samples(&out.join("timeseries.csv"))?;
    let last = samples.last().expect("at least the initial sample");
    eprintln!(
        "done: t = {}, SI = {:.3}, T1s = {}, {:.1} s; wrote {}",
        last.t,
        last.si,
        last.t1_count,
        record.wall_seconds,
        out.display()
    );
    let seen = record.self_intersections;
    if seen.samples_with_any > 0 {
        eprintln!(
            "note: {} of {} samples had self-intersecting (bow-tie) cells, at most {} at once (see ARCHITECTURE.md)",
            seen.samples_with_any, seen.samples, seen.most_cells
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(scale: Scale, seeds: Option<usize>, out: Option<&str>) -> FigureArgs {
        FigureArgs {
            scale,
            seeds,
            jobs: Some(1),
            out: out.map(PathBuf::from),
            replace: false,
            cache: None,
            checkpoint_every: None,
            local: false,
        }
    }

    #[test]
    fn only_the_experiments_own_plan_at_the_reduced_scale_writes_the_committed_record() {
        let out = |scale, seeds| args(scale, seeds, None).resolve().unwrap().out;
        assert_eq!(out(Scale::Reduced, None), PathBuf::from("figures"));
        assert_eq!(out(Scale::Reduced, Some(3)), PathBuf::from("figures/reduced-seeds-3"));
        assert_eq!(out(Scale::Smoke, None), PathBuf::from("figures/smoke"));
        assert_eq!(out(Scale::Larger, None), PathBuf::from("figures/checks"));
        assert_eq!(out(Scale::Longer, None), PathBuf::from("figures/checks/longer"));
        assert_eq!(out(Scale::Larger, Some(5)), PathBuf::from("figures/larger-seeds-5"));
        assert_eq!(out(Scale::Full, Some(2)), PathBuf::from("figures/full-seeds-2"));
    }

    #[test]
    fn an_out_directory_holding_figure_results_is_refused_unless_replace() {
        let scratch = tempfile::tempdir().unwrap();
        let dir = scratch.path();
        let given = || args(Scale::Smoke, None, Some(dir.to_str().unwrap()));
        assert!(given().resolve().is_ok(), "an empty directory is fine");
        std::fs::write(dir.join("fig1d.claims.json"), "{}").unwrap();
        let err = given().resolve().unwrap_err().to_string();
        assert!(err.contains("fig1d.claims.json") && err.contains("--replace"), "{err}");
        assert!(FigureArgs {
            replace: true,
            ..given()
        }
        .resolve()
        .is_ok());
    }
}
