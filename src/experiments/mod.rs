//! Experiments: one per panel of the paper, by name (SPEC §3). An experiment module only
//! *describes*: the runs (initial condition, parameters per scale), how the recorded
//! data become its plot and table, and which claims (SPEC §4) it checks. Running and
//! caching is `jobs`; drawing is `plot`; physics is the simulator's.
//!
//! **Invariant:** an experiment module never computes forces or steps a tissue.

mod fig1;
mod stats;

use crate::error::{Error, Result};
use crate::jobs::{write_atomic, Cache, RunData};
use crate::run::RunConfig;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// How big a run is (SPEC §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Scale {
    /// Seconds; for testing the plumbing, never for judging a claim.
    Smoke,
    /// The default: smaller and shorter, chosen so the claims can still be judged.
    Reduced,
    /// The paper's sizes, times and repeats (a cluster job).
    Full,
}

impl Scale {
    pub const ALL: [Scale; 3] = [Scale::Smoke, Scale::Reduced, Scale::Full];

    pub fn name(self) -> &'static str {
        match self {
            Scale::Smoke => "smoke",
            Scale::Reduced => "reduced",
            Scale::Full => "full",
        }
    }
}

/// PASS or FAIL.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum Verdict {
    Pass,
    Fail,
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Verdict::Pass => "PASS",
            Verdict::Fail => "FAIL",
        })
    }
}

impl Verdict {
    pub fn from_bool(ok: bool) -> Self {
        if ok {
            Verdict::Pass
        } else {
            Verdict::Fail
        }
    }
}

/// One claim of the paper, checked on this experiment's data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Claim {
    /// The claim's number in SPEC §4.
    pub id: String,
    pub statement: String,
    /// The rule applied, with its tolerances, in words.
    pub rule: String,
    pub verdict: Verdict,
    /// The numbers behind the verdict, in one line.
    pub numbers: String,
}

/// A figure panel of the paper as a named, runnable description.
pub trait Experiment: Sync {
    /// The experiment's name (e.g. `fig1d`).
    fn name(&self) -> &'static str;
    /// The panel's caption in a line.
    fn caption(&self) -> &'static str;
    /// What a scale runs, and how it is reduced from the paper.
    fn scale_note(&self, scale: Scale) -> String;
    /// The runs at a scale; `seeds` overrides the number of repeats.
    fn runs(&self, scale: Scale, seeds: Option<usize>) -> Vec<RunConfig>;
    /// From finished runs (in the order of `runs`), writes `NAME.svg` and `NAME.csv` into
    /// `out` and checks the claims.
    fn render(&self, scale: Scale, runs: &[RunData], out: &Path) -> Result<Vec<Claim>>;
}

/// Every experiment, in the paper's order.
pub fn registry() -> Vec<&'static dyn Experiment> {
    fig1::experiments()
}

/// The experiment of that name, or an error listing the known names.
pub fn find(name: &str) -> Result<&'static dyn Experiment> {
    registry().into_iter().find(|e| e.name() == name).ok_or_else(|| {
        let known: Vec<&str> = registry().iter().map(|e| e.name()).collect();
        Error::invalid(
            "experiment",
            format!("unknown experiment `{name}`; known: {}, all", known.join(", ")),
        )
    })
}

/// How to make figures.
#[derive(Debug, Clone)]
pub struct FigureOptions {
    pub scale: Scale,
    pub seeds: Option<usize>,
    pub jobs: usize,
    pub out: PathBuf,
    pub cache: PathBuf,
    pub progress: bool,
}

/// The claims file written beside a figure.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ClaimsFile {
    pub experiment: String,
    pub caption: String,
    pub scale: Scale,
    pub scale_note: String,
    pub claims: Vec<Claim>,
    /// Cache keys of the runs behind the figure.
    pub runs: Vec<String>,
}

/// Runs (or reuses) what the experiments need — all their runs at once, in parallel —
/// then renders each one. Returns each experiment's claims file.
pub fn make_figures(experiments: &[&dyn Experiment], opts: &FigureOptions) -> Result<Vec<ClaimsFile>> {
    if opts.seeds == Some(0) {
        return Err(Error::invalid("--seeds", "must be at least 1"));
    }
    let plans: Vec<Vec<RunConfig>> = experiments.iter().map(|e| e.runs(opts.scale, opts.seeds)).collect();
    let all: Vec<RunConfig> = plans.iter().flatten().cloned().collect();
    let cache = Cache::new(&opts.cache);
    let data = cache.ensure(&all, opts.jobs, opts.progress)?;
    std::fs::create_dir_all(&opts.out).map_err(|e| Error::io(&opts.out, e))?;
    let mut offset = 0;
    let mut files = Vec::new();
    for (exp, plan) in experiments.iter().zip(&plans) {
        let runs = &data[offset..offset + plan.len()];
        offset += plan.len();
        let claims = exp.render(opts.scale, runs, &opts.out)?;
        let file = ClaimsFile {
            experiment: exp.name().into(),
            caption: exp.caption().into(),
            scale: opts.scale,
            scale_note: exp.scale_note(opts.scale),
            claims,
            runs: runs.iter().map(|r| r.key.clone()).collect(),
        };
        let path = opts.out.join(format!("{}.claims.json", exp.name()));
        write_atomic(
            &path,
            serde_json::to_string_pretty(&file).expect("serialisable").as_bytes(),
        )?;
        files.push(file);
    }
    Ok(files)
}

/// The claims as a table, for the terminal.
pub fn claims_table(files: &[ClaimsFile]) -> String {
    let mut s = String::new();
    for f in files.iter().filter(|f| !f.claims.is_empty()) {
        for c in &f.claims {
            s += &format!(
                "{:<7} claim {:<3} {:<5} {}\n",
                f.experiment, c.id, c.verdict, c.statement
            );
            s += &format!("{:<19}{}\n", "", c.numbers);
        }
    }
    if s.is_empty() {
        s = "(no claims checked by these experiments)\n".into();
    }
    if files.iter().any(|f| f.scale == Scale::Smoke) {
        s += "(smoke scale: plumbing only; these verdicts judge nothing)\n";
    }
    s
}

/// `cellsort list`: every experiment with its caption and scales.
pub fn list() -> String {
    let mut s = String::new();
    for e in registry() {
        s += &format!("{:<8} {}\n", e.name(), e.caption());
        for scale in Scale::ALL {
            s += &format!("{:<8}   {:<8} {}\n", "", scale.name(), e.scale_note(scale));
        }
    }
    s
}

/// Verdicts as `experiment/claim → verdict` lines, sorted: what `validate` compares.
pub fn verdict_lines(files: &[ClaimsFile]) -> Vec<String> {
    let mut v: Vec<String> = files
        .iter()
        .flat_map(|f| {
            f.claims
                .iter()
                .map(move |c| format!("{} claim {}: {}", f.experiment, c.id, c.verdict))
        })
        .collect();
    v.sort();
    v
}

/// The verdict lines in insta's snapshot format (so `cargo insta` can review them too).
pub fn verdict_snapshot(lines: &[String]) -> String {
    format!(
        "---\nsource: cellsort validate\nexpression: verdicts\n---\n{}\n",
        lines.join("\n")
    )
}

/// The verdict lines of a snapshot file (the part after insta's header).
pub fn parse_verdict_snapshot(text: &str) -> Vec<String> {
    let body = match text.strip_prefix("---\n").and_then(|rest| rest.split_once("\n---\n")) {
        Some((_, body)) => body,
        None => text,
    };
    body.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(String::from)
        .collect()
}
