//! Topology bookkeeping and the mesh invariants every test and loader relies on.

use super::{Ring, Tissue};
use std::collections::HashMap;
use std::fmt;

/// A broken mesh invariant, described.
#[derive(Debug, Clone, PartialEq)]
pub struct TopologyError(pub String);

impl TopologyError {
    pub fn new(s: impl Into<String>) -> Self {
        TopologyError(s.into())
    }
}

impl fmt::Display for TopologyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for TopologyError {}

/// The three cells of each vertex, or an error if a vertex is not three-fold.
pub(super) fn vertex_cells(n_vertices: usize, rings: &[Ring]) -> Result<Vec<[u32; 3]>, TopologyError> {
    let mut out = vec![[u32::MAX; 3]; n_vertices];
    let mut count = vec![0usize; n_vertices];
    for (c, ring) in rings.iter().enumerate() {
        for &v in ring.as_slice() {
            let k = count[v as usize];
            if k >= 3 {
                return Err(TopologyError::new(format!(
                    "vertex {v} belongs to more than three cells"
                )));
            }
            out[v as usize][k] = c as u32;
            count[v as usize] += 1;
        }
    }
    if let Some(v) = count.iter().position(|&k| k != 3) {
        return Err(TopologyError::new(format!(
            "vertex {v} belongs to {} cells, not three",
            count[v]
        )));
    }
    // Cells were taken in increasing order, so a repeat is next to itself.
    if let Some(v) = out.iter().position(|c| c[0] == c[1] || c[1] == c[2]) {
        return Err(TopologyError::new(format!(
            "vertex {v} appears more than once in one cell (cells {:?})",
            out[v]
        )));
    }
    Ok(out)
}

impl Tissue {
    /// The slot batches hold each cell once, at its place, with its ring (padded with
    /// its first vertex) and its activity; empty lanes are empty.
    fn check_batches(&self) -> Result<(), TopologyError> {
        let mut seen = vec![false; self.n_cells()];
        for (b, batch) in self.slot_batches.iter().enumerate() {
            for lane in 0..8 {
                let c = batch.cells[lane];
                let column: Vec<u32> = batch.slots.iter().map(|row| row[lane]).collect();
                if c == super::NO_CELL {
                    if batch.sides[lane] != 0 || batch.activity[lane] != 0.0 || column.iter().any(|&v| v != 0) {
                        return Err(TopologyError::new(format!(
                            "batch {b} lane {lane}: empty lane not empty"
                        )));
                    }
                    continue;
                }
                if c as usize >= seen.len() {
                    return Err(TopologyError::new(format!("batch {b} lane {lane}: no cell {c}")));
                }
                let ring = &self.rings[c as usize];
                let padded: Vec<u32> = (0..=super::MAX_SIDES).map(|k| ring.padded(k)).collect();
                let ok = !std::mem::replace(&mut seen[c as usize], true)
                    && self.place[c as usize] as usize == 8 * b + lane
                    && batch.sides[lane] as usize == ring.len()
                    && batch.activity[lane].to_bits() == self.activity[c as usize].to_bits()
                    && column == padded
                    && (0..ring.len()).all(|k| {
                        let v = ring.padded(k) as usize;
                        self.vertex_cells[v].get(ring.rank(k) as usize) == Some(&c)
                    });
                if !ok {
                    return Err(TopologyError::new(format!(
                        "batch {b} lane {lane}: out of date for cell {c}"
                    )));
                }
            }
        }
        if let Some(c) = seen.iter().position(|&s| !s) {
            return Err(TopologyError::new(format!("cell {c} is in no batch")));
        }
        Ok(())
    }

    /// Checks every mesh invariant: three cells per vertex (and the vertex→cell and
    /// vertex→slot tables, the rings' ranks and the slot batches agree with the rings),
    /// every junction shared by exactly two cells traversing it in opposite directions,
    /// V − E + F = 0 (torus), every cell counter-clockwise with positive area, and the
    /// cell areas summing to the box area.
    pub fn check_topology(&self) -> Result<(), TopologyError> {
        self.check_tables()?;
        self.check_mesh()
    }

    /// The derived tables agree with the rings: the vertex→cell table (three cells per
    /// vertex, in order), the vertex→slot table, the rings' ranks and the slot batches.
    pub(crate) fn check_tables(&self) -> Result<(), TopologyError> {
        let fresh = vertex_cells(self.positions.len(), &self.rings)?;
        for (v, (a, b)) in fresh.iter().zip(&self.vertex_cells).enumerate() {
            let (mut a, mut b) = (*a, *b);
            a.sort_unstable();
            b.sort_unstable();
            if a != b {
                return Err(TopologyError::new(format!(
                    "vertex {v}: cell table {b:?} but rings say {a:?}"
                )));
            }
        }
        for v in 0..self.positions.len() {
            let cells = self.vertex_cells[v];
            if !(cells[0] < cells[1] && cells[1] < cells[2]) {
                return Err(TopologyError::new(format!("vertex {v}: cells {cells:?} out of order")));
            }
            for (m, &c) in cells.iter().enumerate() {
                let k = self.rings[c as usize].position(v as u32);
                let place = self.place[c as usize] as usize;
                if k.map(|k| super::slot_index(place, k)) != Some(self.vertex_slots[m * self.positions.len() + v]) {
                    return Err(TopologyError::new(format!(
                        "vertex {v}: slot table disagrees with cell {c}"
                    )));
                }
            }
        }
        self.check_batches()
    }

    /// Every junction shared by two cells in opposite directions, V − E + F = 0, every
    /// cell counter-clockwise with positive area, and the areas summing to the box's.
    fn check_mesh(&self) -> Result<(), TopologyError> {
        let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
        for (c, ring) in self.rings.iter().enumerate() {
            let vs = ring.as_slice();
            for k in 0..vs.len() {
                let e = (vs[k], vs[(k + 1) % vs.len()]);
                if e.0 == e.1 {
                    return Err(TopologyError::new(format!("cell {c} repeats vertex {}", e.0)));
                }
                if directed.insert(e, c).is_some() {
                    return Err(TopologyError::new(format!(
                        "junction {e:?} traversed twice in the same direction"
                    )));
                }
            }
        }
        for (&(a, b), &c) in &directed {
            match directed.get(&(b, a)) {
                None => {
                    return Err(TopologyError::new(format!(
                        "junction ({a}, {b}) of cell {c} has no cell on its other side"
                    )))
                }
                Some(&d) if d == c => {
                    return Err(TopologyError::new(format!(
                        "cell {c} lies on both sides of junction ({a}, {b})"
                    )))
                }
                _ => {}
            }
        }
        let (v, e, f) = (
            self.n_vertices() as i64,
            directed.len() as i64 / 2,
            self.n_cells() as i64,
        );
        if v - e + f != 0 {
            return Err(TopologyError::new(format!(
                "Euler characteristic V - E + F = {v} - {e} + {f} = {} (torus needs 0)",
                v - e + f
            )));
        }
        let mut total = 0.0;
        for c in 0..self.n_cells() {
            let area = crate::tissue::cell_shape(self, c).area;
            if area <= 0.0 || !area.is_finite() {
                return Err(TopologyError::new(format!(
                    "cell {c} has area {area} (inverted or collapsed)"
                )));
            }
            total += area;
        }
        let box_area = self.bbox.area();
        if (total - box_area).abs() > 1e-9 * box_area {
            return Err(TopologyError::new(format!(
                "cell areas sum to {total}, the box area is {box_area}"
            )));
        }
        Ok(())
    }
}
