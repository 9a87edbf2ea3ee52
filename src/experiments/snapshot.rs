//! What a snapshot panel tabulates: one row per cell of a saved tissue (shared by every
//! experiment that draws tissues: fig1a/b, fig3a, the supplement's snapshots).

use super::table::Record;
use super::Planned;
use crate::error::{Error, Result};
use crate::jobs::RunData;
use crate::measure::largest_cluster_cells;
use crate::plot::{Arrow, Panel, RGBColor, Snapshot};
use crate::run::{RunConfig, TissueState};
use crate::tissue::{cell_centre, cell_shape, CellType, Tissue, Vec2};
use serde::{Deserialize, Serialize};

/// The first of `runs` at (ζe, ζc) = `point` (in plan order, its replicate 0), with its
/// final tissue rebuilt; None if no run is there (e.g. at a scale that leaves it out).
pub fn final_at(runs: &[RunData], point: (f64, f64)) -> Result<Option<(Tissue, &RunData)>> {
    runs.iter()
        .find(|r| (r.config().zeta_first, r.config().zeta_second) == point)
        .map(|r| Ok((tissue_of(r, &r.final_state)?, r)))
        .transpose()
}

/// The first run of `plan` (its replicate 0 at a point) whose config `at` picks, if any:
/// what [`final_at`] finds, as an index for [`Experiment::drawn`](super::Experiment::drawn).
pub fn first_where(plan: &[Planned], at: impl Fn(&RunConfig) -> bool) -> Option<usize> {
    plan.iter().position(|p| at(&p.config))
}

/// The first run of `plan` at (ζe, ζc) = `point`, the one [`final_at`] finds, as an index.
pub fn first_at(plan: &[Planned], point: (f64, f64)) -> Option<usize> {
    first_where(plan, |c| (c.zeta_first, c.zeta_second) == point)
}

/// A saved tissue of a run, rebuilt (its topology checked).
pub fn tissue_of(run: &RunData, state: &TissueState) -> Result<Tissue> {
    state.to_tissue().map_err(|e| Error::BadData {
        path: run.key.clone().into(),
        message: e.to_string(),
    })
}

/// One cell of a snapshot.
#[derive(Debug, Serialize, Deserialize)]
pub struct CellRow {
    pub t: f64,
    pub cell: usize,
    #[serde(rename = "type")]
    pub kind: u8,
    pub zeta: f64,
    pub centre_x: f64,
    pub centre_y: f64,
    pub area: f64,
    pub perimeter: f64,
    pub director_angle: f64,
    pub q_magnitude: f64,
    /// α and θ of its polar force (columns only where some cell has one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polar_alpha: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polar_angle: Option<f64>,
    /// Whether it is in the largest cluster of its population (a column only where
    /// the panel marks that cluster).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub in_largest_cluster: Option<bool>,
}

impl Record for CellRow {}

/// The rows of a tissue at time `t`: every cell, centres wrapped into the box; the
/// polar columns where some cell has a polar force, and the cluster column where
/// `cluster` (its cells) is given.
pub fn cell_rows(tissue: &Tissue, t: f64, cluster: Option<&[usize]>) -> Vec<CellRow> {
    let b = tissue.periodic_box();
    let polar = tissue.polar_activities().iter().any(|&a| a != 0.0);
    (0..tissue.n_cells())
        .map(|c| {
            let s = cell_shape(tissue, c);
            let centre = cell_centre(tissue, c);
            CellRow {
                t,
                cell: c,
                kind: tissue.cell_types()[c].0,
                zeta: tissue.activities()[c],
                centre_x: centre.x.rem_euclid(b.lx),
                centre_y: centre.y.rem_euclid(b.ly),
                area: s.area,
                perimeter: s.perimeter,
                director_angle: s.director_angle(),
                q_magnitude: s.q_magnitude(),
                polar_alpha: polar.then(|| tissue.polar_activities()[c]),
                polar_angle: polar.then(|| tissue.polar_angles()[c]),
                in_largest_cluster: cluster.map(|cells| cells.binary_search(&c).is_ok()),
            }
        })
        .collect()
}

/// A panel of a tissue with the largest cluster of the second population (the
/// cluster's, in the cluster runs) in full colour and every other cell pale; its title
/// ends with the cluster's size.
pub fn cluster_panel<'a>(tissue: &'a Tissue, title: &str) -> Snapshot<'a> {
    let cluster = largest_cluster_cells(tissue, CellType::SECOND);
    Snapshot {
        title: format!("{title}: largest cluster {} cells", cluster.len()),
        highlight: Some(cluster),
        directors: false,
        ..Snapshot::plain(tissue, "")
    }
}

/// [`cluster_panel`] of a run's final tissue, titled with the run's two activities (named
/// `names`, e.g. `["ζe", "ζc"]`) and its time.
pub fn final_cluster_panel<'a>(tissue: &'a Tissue, run: &RunData, names: [&str; 2]) -> Panel<'a> {
    let (c, t) = (run.config(), run.final_state.time);
    let title = format!(
        "{} = {}, {} = {}, t = {t}",
        names[0], c.zeta_first, names[1], c.zeta_second
    );
    Panel::Tissue(cluster_panel(tissue, &title))
}

/// A panel of a two-population tissue, every cell in its activity's colour; but where
/// both activities have one sign, and so one colour, the second population
/// (`zeta_contractile`'s) in full colour and the first pale, the title saying so.
pub fn mixture_panel<'a>(tissue: &'a Tissue, config: &RunConfig, title: String) -> Snapshot<'a> {
    if config.zeta_first * config.zeta_second <= 0.0 {
        return Snapshot::plain(tissue, title);
    }
    let second = (0..tissue.n_cells())
        .filter(|&k| tissue.cell_types()[k] == CellType::SECOND)
        .collect();
    Snapshot {
        highlight: Some(second),
        ..Snapshot::plain(tissue, format!("{title} (full colour: ζ = {})", config.zeta_second))
    }
}

/// Drawn length of a polar arrow, per unit of the largest α in the tissue (a cell is
/// about 1.1 across).
const POLAR_ARROW: f64 = 0.9;

/// An arrow on every cell with a polar force, from its centre along its fixed θ, as
/// long for every cell of the largest α (the direction is what a snapshot shows).
pub fn polar_arrows(tissue: &Tissue, colour: RGBColor) -> Vec<Arrow> {
    let alpha = tissue.polar_activities();
    let top = alpha.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    (0..tissue.n_cells())
        .filter(|&c| alpha[c] != 0.0)
        .map(|c| {
            let th = tissue.polar_angles()[c];
            Arrow {
                from: cell_centre(tissue, c),
                vector: POLAR_ARROW * alpha[c] / top * Vec2::new(th.cos(), th.sin()),
                colour,
            }
        })
        .collect()
}
