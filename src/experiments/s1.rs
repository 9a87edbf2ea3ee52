//! Reproduces Fig. S1, the T1 schematic: a patch of the regular hexagonal lattice before
//! and after one neighbour exchange made by the simulator's own T1 (`tissue::T1Demo`,
//! the junction nearest the box centre), numbered as the paper's caption numbers them:
//! cells 1 and 2, at the junction's ends, were not in contact and become neighbours
//! across the new junction; cells 3 and 4 shared the junction (red) and are now
//! separated.
//! The new junction is drawn NEW_LENGTH long; the model's ℓ'_T1 (0.011) would be
//! invisible at this scale. The table holds the four cells' vertices before and after.
//! One "run" of no steps gives the lattice (so the schematic's tissue is the project's
//! own lattice, cached and verified like any run); nothing is judged.

use super::scales::NO_CLAIM;
use super::snapshot::tissue_of;
use super::table::Record;
use super::{Check, Claim, Experiment, Figure, Planned, Scale};
use crate::error::{Error, Result};
use crate::jobs::RunData;
use crate::plot::{panels, Panel, Snapshot, MARK_RED};
use crate::run::initial::Initial;
use crate::run::RunConfig;
use crate::tissue::{cell_centre, T1Demo, Tissue};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The drawn length of the new junction.
const NEW_LENGTH: f64 = 0.4;

/// One vertex of one of the four cells, before or after.
#[derive(Debug, Serialize, Deserialize)]
pub(super) struct VertexRow {
    /// `before` or `after`.
    stage: String,
    /// The schematic's label, 1–4.
    label: usize,
    cell: u32,
    vertex: u32,
    x: f64,
    y: f64,
}

impl Record for VertexRow {}

fn demo(run: &RunData) -> Result<T1Demo> {
    let tissue = tissue_of(run, &run.initial_state)?;
    T1Demo::of(&tissue, NEW_LENGTH).map_err(|e| Error::BadData {
        path: run.key.clone().into(),
        message: format!("the schematic's T1 was refused: {e:?}"),
    })
}

/// The four cells, in label order 1–4, as the paper's caption numbers them: "the two
/// previously unconnected cells [1 and 2 on panel (a)] come into contact, whereas the
/// two previously connected cells [3 and 4 on panel (a)] are now separated" (Fig. S1).
fn labelled(d: &T1Demo) -> [u32; 4] {
    [d.joined[0], d.joined[1], d.parted[0], d.parted[1]]
}

/// One panel: the four cells in full colour and labelled, the junction in red.
fn panel<'a>(d: &T1Demo, tissue: &'a Tissue, title: &str) -> Snapshot<'a> {
    let b = tissue.periodic_box();
    let cells = labelled(d);
    let [u, v] = d.junction.map(|x| tissue.positions()[x as usize]);
    Snapshot {
        highlight: Some(cells.iter().map(|&c| c as usize).collect()),
        directors: false,
        segments: vec![(u, u + b.minimum_image(v - u), MARK_RED)],
        labels: cells
            .iter()
            .enumerate()
            .map(|(k, &c)| (cell_centre(tissue, c as usize), (k + 1).to_string()))
            .collect(),
        ..Snapshot::plain(tissue, title)
    }
}

/// Fig. S1.
pub(super) struct T1Schematic;

impl Experiment for T1Schematic {
    fn name(&self) -> &'static str {
        "s1"
    }
    fn caption(&self) -> &'static str {
        "the T1 schematic: a patch before and after one neighbour exchange made by the simulator's T1 (cells 1–4 \
         labelled, the junction in red)"
    }
    fn scale_note(&self, _: Scale) -> String {
        format!(
            "a 6 × 6 regular hexagonal lattice (no perturbation, no steps), the same at every scale; the new junction \
             drawn {NEW_LENGTH} long"
        )
    }
    fn runs(&self, _: Scale, _: Option<usize>) -> Vec<Planned> {
        let config = RunConfig {
            lattice: [6, 6],
            perturbation: 0.0,
            t_end: 0.0,
            initial: Initial::PureFirst,
            ..RunConfig::default()
        };
        vec![Planned::new(config, 0)]
    }
    fn check(&self) -> Check {
        Check::None(NO_CLAIM)
    }
}

impl Figure for T1Schematic {
    type Rows = Vec<VertexRow>;
    fn rows(&self, _: Scale, _: &[Planned], _: usize, run: &RunData) -> Result<Self::Rows> {
        let d = demo(run)?;
        let mut rows = Vec::new();
        for (stage, tissue) in [("before", &d.before), ("after", &d.after)] {
            for (k, &cell) in labelled(&d).iter().enumerate() {
                for &vertex in tissue.cell_vertices(cell as usize) {
                    let r = tissue.positions()[vertex as usize];
                    rows.push(VertexRow {
                        stage: stage.into(),
                        label: k + 1,
                        cell,
                        vertex,
                        x: r.x,
                        y: r.y,
                    });
                }
            }
        }
        Ok(rows)
    }
    fn plot(&self, runs: &[RunData], _: &Self::Rows, svg: &Path) -> Result<()> {
        let d = demo(&runs[0])?;
        let row = vec![
            Panel::Tissue(panel(&d, &d.before, "before: cells 3 and 4 share the junction")),
            Panel::Tissue(panel(&d, &d.after, "after the T1: cells 1 and 2 share the new one")),
        ];
        panels(svg, &[row])
    }
    fn judge(&self, _: &Self::Rows, _: &Path) -> Result<Vec<Claim>> {
        Ok(vec![])
    }
}
