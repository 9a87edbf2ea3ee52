//! Reproduces Movie S1: the Fig. 1 run (fig1a/b, replicate 0 of the (ζe, ζc) =
//! (0.1, −0.4) mixture) as an animation, `movie-s1.gif`, one frame per recorded tissue
//! state with its time and SI on the frame; `movie-s1.svg` shows four of its frames
//! (t = 0, ⅓, ⅔ and all of t_end) for the pages that cannot play a GIF.
//!
//! The run is fig1a/b's config with a snapshot schedule (`snapshot_every`), so it is
//! the same trajectory (recording changes nothing else, tested in `run`), cached apart
//! because its files differ; `verify` re-simulates it, frames and all. Frames: 121 at
//! the reduced scale (every 250), 101 at full (every 6000), 6 at smoke. The table has
//! one row per frame (its time, SI and digest); there is no claim.

use super::fig1::{self, SHOWCASE};
use super::scales::NO_CLAIM;
use super::table::Record;
use super::{Check, Claim, Experiment, Figure, Planned, Scale};
use crate::error::Result;
use crate::jobs::RunData;
use crate::measure::segregation_index;
use crate::plot::{panels, tissue_movie, Panel, Snapshot};
use crate::run::{tissue_digest, RunConfig, TissueState};
use crate::tissue::Tissue;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// About this many frames after the first (the interval is a whole number of samples).
const INTERVALS: f64 = 120.0;
/// Pixels across a frame, and the time each is shown.
const FRAME_WIDTH: u32 = 480;
const FRAME_MS: u32 = 100;

/// fig1a/b's run with a snapshot about every t_end / [`INTERVALS`]: the whole number of
/// samples nearest it (at least one).
fn run(s: Scale) -> RunConfig {
    let fig1 = fig1::showcase_run(s, 0);
    let samples = (fig1.t_end / INTERVALS / fig1.sample_every).round().max(1.0);
    RunConfig {
        snapshot_every: samples * fig1.sample_every,
        ..fig1
    }
}

/// One frame.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct FrameRow {
    frame: usize,
    t: f64,
    si: f64,
    /// sha256 of the frame's tissue's exact bits (as `final_state_sha256` of a run).
    tissue_sha256: String,
}

impl Record for FrameRow {}

/// The tissues of a run's frames.
fn frames(run: &RunData) -> Result<Vec<(Tissue, &TissueState)>> {
    run.snapshots
        .iter()
        .map(|s| Ok((super::snapshot::tissue_of(run, s)?, s)))
        .collect()
}

fn title(tissue: &Tissue, state: &TissueState) -> String {
    format!(
        "ζe = {}, ζc = {}, t = {}, SI = {:.3}",
        SHOWCASE.0,
        SHOWCASE.1,
        state.time,
        segregation_index(tissue)
    )
}

/// Movie S1.
pub(super) struct Movie;

impl Experiment for Movie {
    fn name(&self) -> &'static str {
        "movie-s1"
    }
    fn caption(&self) -> &'static str {
        "the fig1a/b run as an animation (movie-s1.gif), with four of its frames"
    }
    fn scale_note(&self, s: Scale) -> String {
        let c = run(s);
        format!(
            "the fig1a/b run ({} cells, t_end = {}) with a frame every {}",
            c.n_cells(),
            c.t_end,
            c.snapshot_every
        )
    }
    fn runs(&self, s: Scale, _: Option<usize>) -> Vec<Planned> {
        vec![Planned::new(run(s), 0)]
    }
    fn check(&self) -> Check {
        Check::None(NO_CLAIM)
    }
}

impl Figure for Movie {
    type Rows = Vec<FrameRow>;
    fn rows(&self, _: Scale, _: &[Planned], _: usize, run: &RunData) -> Result<Self::Rows> {
        Ok(frames(run)?
            .iter()
            .enumerate()
            .map(|(frame, (tissue, state))| FrameRow {
                frame,
                t: state.time,
                si: segregation_index(tissue),
                tissue_sha256: tissue_digest(tissue),
            })
            .collect())
    }
    fn plot(&self, runs: &[RunData], _: &Self::Rows, svg: &Path) -> Result<()> {
        let frames = frames(&runs[0])?;
        let snapshots: Vec<Snapshot> = frames.iter().map(|(t, s)| Snapshot::plain(t, title(t, s))).collect();
        tissue_movie(&svg.with_extension("gif"), &snapshots, FRAME_WIDTH, FRAME_MS)?;
        let last = frames.len() - 1;
        let shown: Vec<Panel> = [0, last / 3, 2 * last / 3, last]
            .iter()
            .map(|&k| Panel::Tissue(snapshots[k].clone()))
            .collect();
        panels(svg, &[shown])
    }
    fn judge(&self, _: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
        Ok(vec![])
    }
}
