//! The saved state of a tissue (final_state.json): enough to re-render or resume, and
//! its sha256 digest (of the exact bits, for determinism checks).

use crate::error::{Error, Result};
use crate::sim::Simulation;
use crate::tissue::{CellType, PeriodicBox, Tissue, Vec2};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::Path;

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TissueState {
    pub time: f64,
    pub step: u64,
    #[serde(rename = "box")]
    pub bbox: PeriodicBox,
    /// Vertex positions [x, y].
    pub vertices: Vec<[f64; 2]>,
    /// Each cell's vertex indices, counter-clockwise.
    pub cells: Vec<Vec<u32>>,
    /// Each cell's type id (0 = the ζ_e population, 1 = the ζ_c population).
    pub types: Vec<u8>,
    /// ζ per cell.
    pub activity: Vec<f64>,
    /// α per cell.
    pub polar_activity: Vec<f64>,
    /// θ per cell.
    pub polar_angle: Vec<f64>,
}

impl TissueState {
    pub fn of(sim: &Simulation) -> Self {
        let t = sim.tissue();
        TissueState {
            time: sim.time(),
            step: sim.step_count(),
            bbox: t.periodic_box(),
            vertices: t.positions().iter().map(|r| [r.x, r.y]).collect(),
            cells: (0..t.n_cells()).map(|c| t.cell_vertices(c).to_vec()).collect(),
            types: t.cell_types().iter().map(|k| k.0).collect(),
            activity: t.activities().to_vec(),
            polar_activity: t.polar_activities().to_vec(),
            polar_angle: t.polar_angles().to_vec(),
        }
    }

    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        serde_json::from_str(&text).map_err(|e| Error::BadData {
            path: path.into(),
            message: e.to_string(),
        })
    }

    /// Rebuilds the tissue, checking its topology.
    pub fn to_tissue(&self) -> std::result::Result<Tissue, crate::tissue::TopologyError> {
        let mut t = Tissue::from_parts(
            self.bbox,
            self.vertices.iter().map(|v| Vec2::new(v[0], v[1])).collect(),
            self.cells.clone(),
            self.types.iter().map(|&k| CellType(k)).collect(),
            self.activity.clone(),
        )?;
        for (c, (&a, &th)) in self.polar_activity.iter().zip(&self.polar_angle).enumerate() {
            t.set_polarity(c, a, th);
        }
        Ok(t)
    }
}

/// sha256 over the exact bits of the tissue's state (positions, topology, attributes).
pub fn tissue_digest(t: &Tissue) -> String {
    let mut h = Sha256::new();
    h.update(t.periodic_box().lx.to_le_bytes());
    h.update(t.periodic_box().ly.to_le_bytes());
    for r in t.positions() {
        h.update(r.x.to_le_bytes());
        h.update(r.y.to_le_bytes());
    }
    for c in 0..t.n_cells() {
        h.update((t.cell_vertices(c).len() as u32).to_le_bytes());
        for v in t.cell_vertices(c) {
            h.update(v.to_le_bytes());
        }
        h.update([t.cell_types()[c].0]);
        h.update(t.activities()[c].to_le_bytes());
        h.update(t.polar_activities()[c].to_le_bytes());
        h.update(t.polar_angles()[c].to_le_bytes());
    }
    format!("{:x}", h.finalize())
}

/// A sha256 digest in lower-case hex (how every digest is written).
pub fn sha256_hex(bytes: &[u8]) -> String {
    format!("{:x}", Sha256::digest(bytes))
}
